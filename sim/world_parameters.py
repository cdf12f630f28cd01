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
    ground_shape: str = "boxes"  # "boxes" or "heightfield", for terrains varying along x only
    max_boxes: int = 1024  # a profile with more straight pieces is a heightfield
    heightfield_spacing: float = 0.01  # [m] along x (the sampling of the box profile too)
    box_tolerance: float = 1e-4  # [m] largest height error of the box pieces off the samples
    heightfield_width: float = 1.2  # [m] across y, centred on the path
    solver_iterations: int = 50

    def __post_init__(self) -> None:
        require_positive("time_step", self.time_step)
        require_positive("gravity", self.gravity)
        if self.wheel_shape not in ("sphere", "cylinder"):
            raise ParameterError(
                f"wheel_shape must be 'sphere' or 'cylinder', got {self.wheel_shape!r}"
            )
        if self.ground_shape not in ("boxes", "heightfield"):
            raise ParameterError(
                f"ground_shape must be 'boxes' or 'heightfield', got {self.ground_shape!r}"
            )
        if not isinstance(self.max_boxes, int) or self.max_boxes < 1:
            raise ParameterError(f"max_boxes must be an integer >= 1, got {self.max_boxes!r}")
        require_positive("tyre_stiffness", self.tyre_stiffness)
        require_nonnegative("tyre_damping", self.tyre_damping)
        require_positive("friction", self.friction)
        require_positive("heightfield_spacing", self.heightfield_spacing)
        require_nonnegative("box_tolerance", self.box_tolerance)
        require_positive("heightfield_width", self.heightfield_width)
        if not isinstance(self.solver_iterations, int) or self.solver_iterations < 1:
            raise ParameterError(
                f"solver_iterations must be an integer >= 1, got {self.solver_iterations!r}"
            )
