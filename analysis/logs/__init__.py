"""A real robot's logs: their formats' readers and writers, mappings, and the import.

``wbr import`` reads a log (DIABLO's ROS 2 SDK bag, Upkie's mpacklog, a CSV or Parquet
table) through a mapping (``mappings/``) into a run log of status ``measured``
(:mod:`.measured_log`); :mod:`.log_writers` writes the formats, for the import's tests
and fixtures.
"""
