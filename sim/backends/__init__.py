"""Physics engines behind one interface (``backend``): PyBullet and MuJoCo.

:func:`create_backend` builds the engine that ``world.simulator`` names; an
engine's module is imported only when it is asked for.
"""

from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.terrain.kinds import Terrain

from ..world_parameters import WorldParameters
from .backend import SimulatorBackend, TrueState, WheelContacts

__all__ = ["SimulatorBackend", "TrueState", "WheelContacts", "create_backend"]


def create_backend(
    robot: RobotModel, terrain: Terrain, params: WorldParameters, gui: bool = False
) -> SimulatorBackend:
    """The world of ``params.simulator`` with ``robot`` on the ground of ``terrain``."""
    if params.simulator == "mujoco":
        from .mujoco_backend import MujocoBackend

        return MujocoBackend(robot, terrain, params, gui=gui)
    from .pybullet_backend import PyBulletBackend

    return PyBulletBackend(robot, terrain, params, gui=gui)
