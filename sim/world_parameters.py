"""Physics settings of the simulated world (see ``world`` for the reasons)."""

from dataclasses import dataclass

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.validation import require_nonnegative, require_positive


@dataclass(frozen=True)
class WorldParameters:
    """Physics settings of the simulated world."""

    time_step: float = 0.001  # [s] physics and control period (1 kHz)
    gravity: float = 9.81  # [m/s^2]
    wheel_shape: str = "sphere"  # "sphere" or "cylinder" (the URDF's)
    tyre_stiffness: float = 1.0e5  # [N/m] wheel contact stiffness
    tyre_damping: float = 2.0e3  # [N s/m] wheel contact damping
    friction: float = 1.0  # [-] lateral friction, wheels and ground
    heightfield_spacing: float = 0.01  # [m] along x
    heightfield_width: float = 1.2  # [m] across y, centred on the path
    solver_iterations: int = 50

    def __post_init__(self) -> None:
        require_positive("time_step", self.time_step)
        require_positive("gravity", self.gravity)
        if self.wheel_shape not in ("sphere", "cylinder"):
            raise ParameterError(
                f"wheel_shape must be 'sphere' or 'cylinder', got {self.wheel_shape!r}"
            )
        require_positive("tyre_stiffness", self.tyre_stiffness)
        require_nonnegative("tyre_damping", self.tyre_damping)
        require_positive("friction", self.friction)
        require_positive("heightfield_spacing", self.heightfield_spacing)
        require_positive("heightfield_width", self.heightfield_width)
        if not isinstance(self.solver_iterations, int) or self.solver_iterations < 1:
            raise ParameterError(
                f"solver_iterations must be an integer >= 1, got {self.solver_iterations!r}"
            )
