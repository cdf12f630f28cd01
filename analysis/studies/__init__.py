"""Studies' reports.

Their tables and claims; the stress matrix's cells, envelope, maps and summary; the mobility map.
"""
