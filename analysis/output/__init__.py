"""Writing results.

Tables, result files written atomically, output paths checked before a run, figure helpers.
"""
