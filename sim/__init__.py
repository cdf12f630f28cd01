"""wbr-dyn simulation: the PyBullet world, terrains, sensors and runner.

Builds on ``wbr_dyn``; controllers and estimators stay in ``wbr_dyn`` and
never call the simulator.
"""
