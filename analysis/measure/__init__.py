"""Measuring a run.

The paper's metrics, the head's references, the contact statistics, a run's rows.
"""
