"""wbr-dyn simulation: the PyBullet world, terrains, sensors and runner.

Builds on ``wbr_dyn``; controllers and estimators stay in ``wbr_dyn`` and
never call the simulator.
"""

import time

# When this process started its work (the ``wbr`` command imports this first):
# reports give the wall time of the whole job from here.
STARTED = time.perf_counter()
