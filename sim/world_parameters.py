"""Physics settings of the simulated world: shared ones, then each engine's own.

The reasons for the shared ground settings are in ``sim.backends.ground``;
PyBullet's own in ``sim.backends.pybullet_world``, MuJoCo's in
``sim.backends.mujoco_model``.
"""

from dataclasses import dataclass, field

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.validation import require_nonnegative, require_positive

SIMULATORS = ("pybullet", "mujoco")


def _require_choice(name: str, value: object, allowed: tuple[object, ...]) -> None:
    if value not in allowed:
        raise ParameterError(
            f"{name} must be one of {', '.join(repr(a) for a in allowed)}, got {value!r}"
        )


def _require_count(name: str, value: object) -> None:
    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
        raise ParameterError(f"{name} must be an integer >= 1, got {value!r}")


@dataclass(frozen=True)
class PyBulletParameters:
    """PyBullet's own settings (``world.pybullet.*``)."""

    tyre_stiffness: float = 1.0e5  # [N/m] wheel contact stiffness
    tyre_damping: float = 2.0e3  # [N s/m] wheel contact damping
    solver_iterations: int = 50

    def __post_init__(self) -> None:
        require_positive("tyre_stiffness", self.tyre_stiffness)
        require_nonnegative("tyre_damping", self.tyre_damping)
        _require_count("solver_iterations", self.solver_iterations)


@dataclass(frozen=True)
class MujocoParameters:
    """MuJoCo's own settings (``world.mujoco.*``); why these, in ``mujoco_model``."""

    # [s], [-] the wheel contact's reference spring-damper (MuJoCo's solref):
    # 10 ms and critical damping, PyBullet's tyre on a wheel's share of DIABLO
    tyre_time_constant: float = 0.01
    tyre_damping_ratio: float = 1.0
    # MuJoCo's solimp: impedance from d0 to d_width over `width` [m] of penetration
    impedance: tuple[float, float, float] = (0.9, 0.95, 0.001)
    condim: int = 3  # 3: normal force and sliding friction (no torsion, no rolling)
    cone: str = "elliptic"  # friction cone: "elliptic" (exact) or "pyramidal"
    integrator: str = "implicitfast"  # "euler" or "implicitfast" (MuJoCo's names)
    solver_iterations: int = 100
    solver_tolerance: float = 1e-8

    def __post_init__(self) -> None:
        require_positive("tyre_time_constant", self.tyre_time_constant)
        require_positive("tyre_damping_ratio", self.tyre_damping_ratio)
        if len(self.impedance) != 3 or not (
            0.0 < self.impedance[0] < 1.0
            and 0.0 < self.impedance[1] < 1.0
            and self.impedance[2] > 0.0
        ):
            raise ParameterError(
                "impedance needs three values (d0, d_width, width [m]) with 0 < d0, d_width < 1 "
                f"and width > 0, got {self.impedance!r}"
            )
        _require_choice("condim", self.condim, (1, 3))
        _require_choice("cone", self.cone, ("elliptic", "pyramidal"))
        _require_choice("integrator", self.integrator, ("euler", "implicitfast"))
        _require_count("solver_iterations", self.solver_iterations)
        require_positive("solver_tolerance", self.solver_tolerance)


@dataclass(frozen=True)
class WorldParameters:
    """Physics settings of the simulated world."""

    simulator: str = "pybullet"  # the engine: "pybullet" or "mujoco"
    time_step: float = 0.001  # [s] physics and control period (1 kHz)
    gravity: float = 9.81  # [m/s^2]
    wheel_shape: str = "sphere"  # "sphere" or "cylinder" (the URDF's)
    friction: float = 1.0  # [-] sliding friction, wheels and ground
    ground_shape: str = "boxes"  # "boxes" or "heightfield", for terrains varying along x only
    max_boxes: int = 1024  # a profile with more straight pieces is a heightfield
    heightfield_spacing: float = 0.01  # [m] along x (the sampling of the box profile too)
    box_tolerance: float = 1e-4  # [m] largest height error of the box pieces off the samples
    heightfield_width: float = 1.2  # [m] across y, centred on the path
    # [-] the most heights the ground may hold (samples along x times rows across y): a
    # 1.66 km profile at 1 cm on three rows. PyBullet's height field takes about 1.4 kB a
    # height, so this bounds a run's ground below 1 GB
    # (tests/wbr_dyn/terrain/test_terrain_memory.py)
    max_ground_samples: int = 500_000
    # [-] a payload unknown to the controllers, as a share of the body link's mass
    # (negative: lighter); see sim.backends.simulation_urdf
    payload_share: float = 0.0
    # run a shipped controller's step as one compiled call (sim.compiled), and in MuJoCo
    # the whole loop in chunks of steps (sim.compiled.mujoco_loop): the same equations as
    # the Python classes (tests/sim/compiled); a plugin runs on the Python path, as the
    # log's "step" records
    compiled: bool = False
    pybullet: PyBulletParameters = field(default_factory=PyBulletParameters)
    mujoco: MujocoParameters = field(default_factory=MujocoParameters)

    def __post_init__(self) -> None:
        _require_choice("simulator", self.simulator, SIMULATORS)
        require_positive("time_step", self.time_step)
        require_positive("gravity", self.gravity)
        _require_choice("wheel_shape", self.wheel_shape, ("sphere", "cylinder"))
        _require_choice("ground_shape", self.ground_shape, ("boxes", "heightfield"))
        _require_count("max_boxes", self.max_boxes)
        require_positive("friction", self.friction)
        require_positive("heightfield_spacing", self.heightfield_spacing)
        require_nonnegative("box_tolerance", self.box_tolerance)
        require_positive("heightfield_width", self.heightfield_width)
        _require_count("max_ground_samples", self.max_ground_samples)
        if not isinstance(self.compiled, bool):
            raise ParameterError(f"compiled must be true or false, got {self.compiled!r}")
        if not -0.9 <= self.payload_share <= 10.0:
            raise ParameterError(
                f"payload_share must be in [-0.9, 10] (of the body's mass), "
                f"got {self.payload_share!r}"
            )
