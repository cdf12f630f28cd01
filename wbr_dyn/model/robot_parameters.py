"""Physical parameters of a wheeled biped, read off its model."""

from dataclasses import dataclass, fields

from ..validation import require_finite, require_interval, require_positive


@dataclass(frozen=True)
class RobotParameters:
    """What the controllers and estimators need to know of the robot.

    Built by :func:`wbr_dyn.model.robot_model.load_robot_model` from the URDF, never
    typed in by hand. Masses are per part; the leg values hold for each leg.
    """

    thigh_length: float  # [m] L1, hip axis to knee axis in the leg's plane
    shank_length: float  # [m] L2, knee axis to wheel axle
    wheel_radius: float  # [m]
    head_mass: float  # [kg] the body (head) link alone
    leg_mass: float  # [kg] thigh + shank of one leg (wheel excluded)
    wheel_mass: float  # [kg] one wheel
    total_mass: float  # [kg] whole robot
    wheel_axial_inertia: float  # [kg m^2] one wheel, about its axle
    hip_lateral_offset: float  # [m] |y| of each hip joint in the body frame
    wheel_lateral_offset: float  # [m] wheel centre outward of the hip (negative: inward)
    hip_lower: float  # [rad] paper convention
    hip_upper: float  # [rad]
    knee_lower: float  # [rad]
    knee_upper: float  # [rad]
    hip_effort_limit: float  # [N m]
    knee_effort_limit: float  # [N m]
    wheel_effort_limit: float  # [N m]
    hip_velocity_limit: float  # [rad/s]
    knee_velocity_limit: float  # [rad/s]
    wheel_velocity_limit: float  # [rad/s]
    gravity: float  # [m/s^2] magnitude

    def __post_init__(self) -> None:
        signed = {"hip_lower", "hip_upper", "knee_lower", "knee_upper", "wheel_lateral_offset"}
        for field in fields(self):
            if field.name in signed:
                require_finite(field.name, getattr(self, field.name))
            else:
                require_positive(field.name, getattr(self, field.name))
        require_interval("hip_lower", self.hip_lower, "hip_upper", self.hip_upper)
        require_interval("knee_lower", self.knee_lower, "knee_upper", self.knee_upper)

    @property
    def weight(self) -> float:
        """Total weight [N]."""
        return self.total_mass * self.gravity

    @property
    def supported_mass(self) -> float:
        """Mass the legs carry above the wheel axles [kg]: all but the wheels.

        The W-SDIP's point mass at the hip (body, hip housings, leg links).
        """
        return self.total_mass - 2.0 * self.wheel_mass

    @property
    def half_track(self) -> float:
        """|y| of each wheel centre in the body frame [m]: half the distance between them."""
        return self.hip_lateral_offset + self.wheel_lateral_offset
