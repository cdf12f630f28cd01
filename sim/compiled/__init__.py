"""The closed loop's per-step stack compiled with numba (``world.compiled``).

A shipped controller's step runs as one call into a kernel that owns its parameters and
state as arrays (:mod:`.layout`), by the same equations as the Python classes, which
stay the readable reference and the path of every other controller.
"""
