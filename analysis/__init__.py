"""wbr-dyn analysis: metrics, tables, plots and replay of recorded runs.

Builds on ``wbr_dyn`` and never imports PyBullet: everything here works from
a model and a run log alone.
"""
