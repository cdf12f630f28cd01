"""The paper's experiments reproduced.

Their results, tables, figures and report, and the controllers' comparison.
"""
