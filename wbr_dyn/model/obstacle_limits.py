"""The obstacles a wheeled biped can climb, from its model alone.

Quasi-static, planar, both wheels together: the robot's weight W = m g
(wheels included) rests on the wheels, and the carried mass M (everything
the wheels carry) leans over the axle at distance l (its CoM). A wheel of
radius r touching an edge or a ramp does so at the *contact angle* phi
between the vertical and the line from the contact to the axle:

- a curb of height h (the wheel pressed against its edge): cos phi = (r - h) / r;
- a ramp of angle alpha: phi = alpha.

To roll up, the wheel leaves the lower ground and the contact carries the
whole weight, vertically (the body pushes nothing horizontally on a quasi-static
wheel). Three conditions then follow, each giving a limit:

- **Friction**: the weight lies inside the friction cone at the contact,
  tan phi <= mu, so for a curb h <= r (1 - 1 / sqrt(1 + mu^2)) and for a
  ramp alpha <= atan(mu). DIABLO, mu = 1: 2.74 cm, 45 deg.
- **Torque**: the weight's moment about the axle, W r sin phi, is what the
  wheels' motors must hold together: tau = W sqrt(2 r h - h^2) on a curb,
  W r sin(alpha) on a ramp; at most the motors' continuous torque (their cap
  at every speed, ``wbr_dyn.model.actuators``).
- **Lean**: the wheels' torque reacts on the carried mass, which holds it
  by leaning forward: M g l sin(theta) = tau, at most the lean the balance
  allows.

Every contact angle is below pi / 2, so every limit is below the axle: a
curb at or above it (h >= r) cannot be rolled over by any torque.
**With momentum** at speed v, the kinetic energy of the robot and its
wheels' spin, E = m v^2 / 2 + I_w (v / r)^2 / 2, lifts it at most E / W
higher than it could climb from standstill: an upper bound, since the
impact at the edge loses part of E.

**A blind impact** at speed v with a curb that stops the wheels dead (one
they do not climb): the carried mass keeps its angular momentum about the
axle, M v l = I_a omega_0 with I_a = I_p + M l^2 (I_p about its CoM, the
body's own rotation left out as in the balance's pendulum: the hip loop holds
the body level), and pitches forward over the stopped wheels. The wheels' motors, their torque
tau reacting on it, stop that pitch only if its kinetic energy
(M v l)^2 / (2 I_a) is at most the work they do before gravity's torque
outgrows theirs, at sin theta_m = tau / (M g l) (pi / 2 if tau >= M g l):
E_m = tau theta_m - M g l (1 - cos theta_m). So the fastest impact the
robot survives standing is v_stop = sqrt(2 I_a E_m) / (M l); faster, no
controller that reacts at the curb keeps it up (the wheels may still climb
with momentum, which the bound does not count on).

**A pothole** of depth d and width w: a wheel that spans it rests on both
edges, sunk s = r - sqrt(r^2 - (w / 2)^2) below them; it reaches the bottom
only when w >= 2 sqrt(2 r d - d^2). Its far edge is then a curb of height
min(d, s) (s when the wheel spans the hole, d when it reaches the bottom).
"""

import math
from dataclasses import dataclass

from ..exceptions import ParameterError
from ..validation import require_nonnegative, require_positive
from .actuators import ActuatorParameters, motor_limits
from .robot_model import RobotModel
from .wheeled_inverted_pendulum import pendulum_parameters

# The conditions that limit an obstacle, in the order a tie is reported.
LIMITS = ("friction", "torque", "lean")


def contact_angle(curb_height: float, wheel_radius: float) -> float:
    """phi [rad] of a wheel against a curb: cos phi = (r - h) / r, for 0 <= h <= r."""
    require_positive("wheel_radius", wheel_radius)
    require_nonnegative("curb_height", curb_height)
    if curb_height > wheel_radius:
        raise ParameterError(
            f"a curb of {curb_height} m is above the axle of a {wheel_radius} m wheel; "
            "allowed: 0 <= curb_height <= wheel_radius"
        )
    return math.acos((wheel_radius - curb_height) / wheel_radius)


def curb_height(contact_angle_rad: float, wheel_radius: float) -> float:
    """h [m] of the curb a wheel of radius r meets at contact angle phi: r (1 - cos phi)."""
    return wheel_radius * (1.0 - math.cos(contact_angle_rad))


def friction_angle(friction: float) -> float:
    """The largest contact angle [rad] friction holds: atan(mu)."""
    require_positive("friction", friction)
    return math.atan(friction)


def torque_angle(weight: float, wheel_radius: float, torque: float) -> float:
    """The largest contact angle [rad] a wheel ``torque`` [N m] holds under ``weight`` [N].

    sin phi = tau / (W r), pi / 2 when tau >= W r.
    """
    require_positive("weight", weight)
    require_nonnegative("torque", torque)
    return math.asin(min(torque / (weight * wheel_radius), 1.0))


def climb_torque(weight: float, wheel_radius: float, contact_angle_rad: float) -> float:
    """[N m] both wheels must hold at contact angle phi.

    W r sin(phi) (on a curb of height h, W sqrt(2 r h - h^2)).
    """
    return weight * wheel_radius * math.sin(contact_angle_rad)


def lean_torque(gravity_torque: float, lean: float) -> float:
    """[N m] the carried mass holds leaning by ``lean`` [rad].

    M g l sin(theta), with ``gravity_torque`` = M g l [N m].
    """
    return gravity_torque * math.sin(lean)


def lean_for_torque(gravity_torque: float, torque: float) -> float:
    """[rad] the lean that holds ``torque`` [N m]: asin(tau / (M g l)), NaN beyond M g l."""
    ratio = torque / gravity_torque
    return math.asin(ratio) if abs(ratio) <= 1.0 else math.nan


def momentum_rise(
    mass: float, wheel_inertia: float, wheel_radius: float, speed: float, gravity: float
) -> float:
    """[m] the most the kinetic energy at ``speed`` [m/s] lifts the robot.

    E / (m g), E = m v^2 / 2 + I_w (v / r)^2 / 2 (``wheel_inertia``: both wheels' axial inertia).
    """
    energy = 0.5 * mass * speed**2 + 0.5 * wheel_inertia * (speed / wheel_radius) ** 2
    return energy / (mass * gravity)


def impact_stop_speed(
    gravity_torque: float, gravity: float, com_height: float, axle_inertia: float, torque: float
) -> float:
    """[m/s] v_stop of the module doc.

    The fastest impact with a curb that stops the wheels dead after which the wheels' ``torque`` [N
    m] (both) still stop the carried mass's pitch. ``gravity_torque`` M g l [N m], ``com_height`` l
    [m], ``axle_inertia`` I_a [kg m^2] of the carried mass about the axle.
    """
    require_positive("gravity_torque", gravity_torque)
    require_positive("com_height", com_height)
    require_positive("axle_inertia", axle_inertia)
    require_nonnegative("torque", torque)
    held = math.asin(min(torque / gravity_torque, 1.0))  # theta_m [rad]
    work = torque * held - gravity_torque * (1.0 - math.cos(held))  # E_m [J]
    momentum_arm = gravity_torque / gravity  # M l [kg m]
    return math.sqrt(2.0 * axle_inertia * work) / momentum_arm


def pothole_edge_height(depth: float, width: float, wheel_radius: float) -> float:
    """[m] the curb a pothole's far edge is for a wheel of radius r.

    The sink r - sqrt(r^2 - (w / 2)^2) of a wheel spanning the hole, else the depth.
    """
    require_positive("depth", depth)
    require_positive("width", width)
    require_positive("wheel_radius", wheel_radius)
    if width >= 2.0 * wheel_radius:
        return depth
    sink = wheel_radius - math.sqrt(wheel_radius**2 - 0.25 * width**2)
    return min(depth, sink)


def pothole_reaches_bottom(depth: float, width: float, wheel_radius: float) -> bool:
    """True if a wheel of radius r reaches a pothole's bottom: w >= 2 sqrt(2 r d - d^2)."""
    d, r = min(depth, wheel_radius), wheel_radius
    return width >= 2.0 * math.sqrt(2.0 * r * d - d * d)


@dataclass(frozen=True)
class ObstacleLimits:
    """What a robot can climb from standstill, and which condition limits it.

    Built by :func:`obstacle_limits` from a robot's model; each angle is the
    largest contact angle its condition allows (module doc).
    """

    wheel_radius: float  # r [m]
    weight: float  # W [N], wheels included
    mass: float  # m [kg]
    wheel_inertia: float  # [kg m^2] both wheels, axial
    gravity: float  # [m/s^2]
    friction: float  # mu [-]
    wheel_torque: float  # [N m] both wheels' motors, continuous
    gravity_torque: float  # M g l [N m] of the carried mass
    max_lean: float  # [rad] the lean the balance allows
    com_height: float  # l [m] axle to the carried mass's CoM
    axle_inertia: float  # I_a [kg m^2] the carried mass's pitch inertia about the axle

    def __post_init__(self) -> None:
        for name in (
            "wheel_radius",
            "weight",
            "mass",
            "gravity",
            "friction",
            "gravity_torque",
            "com_height",
            "axle_inertia",
        ):
            require_positive(name, getattr(self, name))
        require_nonnegative("wheel_inertia", self.wheel_inertia)
        require_nonnegative("wheel_torque", self.wheel_torque)
        if not 0.0 < self.max_lean < 0.5 * math.pi:
            raise ParameterError(f"max_lean must be in (0, pi/2) rad, got {self.max_lean!r}")

    def angles(self) -> dict[str, float]:
        """The largest contact angle [rad] each condition allows, by name."""
        lean = lean_torque(self.gravity_torque, self.max_lean)
        return {
            "friction": friction_angle(self.friction),
            "torque": torque_angle(self.weight, self.wheel_radius, self.wheel_torque),
            "lean": torque_angle(self.weight, self.wheel_radius, lean),
        }

    def binding(self) -> str:
        """The condition with the smallest angle: what limits the robot."""
        angles = self.angles()
        return min(LIMITS, key=lambda name: angles[name])

    def contact_angle(self) -> float:
        """[rad] the largest contact angle the robot climbs from standstill."""
        return min(self.angles().values())

    def curb(self) -> float:
        """[m] the highest two-wheel curb the robot climbs from standstill."""
        return curb_height(self.contact_angle(), self.wheel_radius)

    def curbs(self) -> dict[str, float]:
        """[m] the highest curb each condition allows, by name."""
        return {name: curb_height(a, self.wheel_radius) for name, a in self.angles().items()}

    def curb_torque(self, height: float) -> float:
        """[N m] both wheels hold on a curb of ``height`` [m]: W sqrt(2 r h - h^2)."""
        return climb_torque(
            self.weight, self.wheel_radius, contact_angle(height, self.wheel_radius)
        )

    def curb_lean(self, height: float) -> float:
        """[rad] the lean that holds :meth:`curb_torque` (NaN past M g l)."""
        return lean_for_torque(self.gravity_torque, self.curb_torque(height))

    def ramp(self) -> float:
        """[rad] the steepest ramp the robot climbs (at a steady speed)."""
        return self.contact_angle()

    def momentum_curb(self, speed: float) -> float:
        """[m] upper bound of the curb climbed at ``speed`` [m/s].

        The standstill limit plus :func:`momentum_rise`, at most the wheel's radius.
        """
        rise = momentum_rise(self.mass, self.wheel_inertia, self.wheel_radius, speed, self.gravity)
        return min(self.curb() + rise, self.wheel_radius)

    def impact_stop_speed(self) -> float:
        """[m/s] the fastest impact with a curb that stops the wheels that the robot survives.

        :func:`impact_stop_speed` with the robot's figures.
        """
        return impact_stop_speed(
            self.gravity_torque, self.gravity, self.com_height, self.axle_inertia, self.wheel_torque
        )

    def pothole_climbable(self, depth: float, width: float) -> bool:
        """True if the pothole's far edge (:func:`pothole_edge_height`) is within :meth:`curb`."""
        return pothole_edge_height(depth, width, self.wheel_radius) <= self.curb()


def obstacle_limits(
    robot: RobotModel,
    actuators: ActuatorParameters,
    friction: float,
    max_lean: float,
    leg_length: float | None = None,
) -> ObstacleLimits:
    """The obstacle limits of ``robot``.

    Args:
        robot: the robot's model.
        actuators: its motors.
        friction: the ground's friction coefficient [-].
        max_lean: the lean the balance allows [rad].
        leg_length: the leg length it stands at [m] (None: its nominal one).

    Returns:
        The limits, with every input they were computed from.
    """
    length = robot.nominal_leg_length() if leg_length is None else leg_length
    pendulum = pendulum_parameters(robot, length)
    params = robot.parameters
    motors = motor_limits(robot, actuators)
    names = robot.joint_names()
    wheels = [names.index(robot.description.legs[side].wheel) for side in robot.legs]
    return ObstacleLimits(
        wheel_radius=params.wheel_radius,
        weight=params.total_mass * params.gravity,
        mass=params.total_mass,
        wheel_inertia=2.0 * params.wheel_axial_inertia,
        gravity=params.gravity,
        friction=friction,
        wheel_torque=sum(motors[i].continuous_torque for i in wheels),
        gravity_torque=pendulum.pendulum_mass * pendulum.gravity * pendulum.com_height,
        max_lean=max_lean,
        com_height=pendulum.com_height,
        axle_inertia=pendulum.pendulum_inertia + pendulum.pendulum_mass * pendulum.com_height**2,
    )
