"""The controllers' defaults from the robot's own model: one design rule per number.

Every gain and threshold the paper leaves open is set by a rule on the
robot's masses, geometry and limits, so that another wheeled biped gets a
controller of the same character as DIABLO's (for which the rules give the
figures in brackets). Lengths and speeds that are not the robot's own scale
with s = r / r_DIABLO (``wbr_dyn.terrain.scaling``), times with sqrt(s).

- Height controller (eqs. 16-17), per leg: the legs' vertical mode on the
  mass each carries at ``VERTICAL_FREQUENCY`` with ``VERTICAL_DAMPING_RATIO``:
  kp = m (2 pi f)^2, kd = 2 zeta m (2 pi f) (2994 N/m, 200 N s/m).
- Admittance (eqs. 10-15), for the head: a virtual mass M of
  ``ADMITTANCE_MASS_SHARE`` of the mass the legs carry, natural frequency
  ``ADMITTANCE_FREQUENCY``, damping ratio ``ADMITTANCE_DAMPING_RATIO``:
  K = M (2 pi f)^2, B = 2 zeta M (2 pi f) (8.0 kg, 1974 N/m, 178 N s/m), so
  the leg's adjustment per unit of the head's acceleration is the same for
  any robot.
- Force contact detector: off below ``CONTACT_OFF_SHARE``, on above
  ``CONTACT_ON_SHARE`` of a wheel's static load (25, 50 N).
- Suspensions: the leg-length integral clamped at ``INTEGRAL_FORCE_SHARE``
  of the carried weight (121 N); the LQR's largest acceptable leg force
  ``LQR_FORCE_SHARE`` of it (100 N), its travel and tyre deflection scaled
  lengths, its tyre stiffness the robot's weight over ``TYRE_DEFLECTION``
  (60 kN/m).
- Balance: Bryson's largest wheel torque the wheels' effort limit (20 N m),
  position and speed errors scaled (0.2 m, 0.3 m/s).
- Airborne: the wheel brake's time constant ``BRAKE_TIME`` on the wheel's
  axial inertia (0.30 N m s/rad).
- Push through obstacles (``curb_push``): at most ``PUSH_TORQUE_SHARE`` of
  both wheels' continuous torque (16 N m), growing at ``PUSH_RATE`` times
  W r a second (9.8 N m/s) while the wheels are held back past a scaled
  threshold (0.05 m).
"""

import math

from ..model.robot_model import RobotModel
from ..terrain.scaling import scale_for

VERTICAL_FREQUENCY = 3.14  # [Hz]
VERTICAL_DAMPING_RATIO = 0.66  # [-]
ADMITTANCE_MASS_SHARE = 0.52  # [-] M over the mass the legs carry
ADMITTANCE_FREQUENCY = 2.5  # [Hz]
ADMITTANCE_DAMPING_RATIO = 0.71  # [-]
CONTACT_OFF_SHARE = 0.24  # [-] of a wheel's static load
CONTACT_ON_SHARE = 0.48  # [-]
INTEGRAL_FORCE_SHARE = 0.8  # [-] of the carried weight
LQR_FORCE_SHARE = 0.66  # [-] of the carried weight
TYRE_DEFLECTION = 0.0035  # [m] the robot's weight on both tyres compresses them this much
BRAKE_TIME = 0.042  # [s] the airborne wheel brake's time constant
PUSH_TORQUE_SHARE = 0.8  # [-] of both wheels' continuous torque
PUSH_RATE = 0.5  # [1/s] of W r


def per_leg_mass(robot: RobotModel) -> float:
    """[kg] the mass each leg carries: half of everything but the wheels."""
    return 0.5 * robot.parameters.supported_mass


def height_gains(robot: RobotModel) -> tuple[float, float]:
    """(kp [N/m], kd [N s/m]) of one leg's height controller."""
    mass, omega = per_leg_mass(robot), 2.0 * math.pi * VERTICAL_FREQUENCY
    return mass * omega * omega, 2.0 * VERTICAL_DAMPING_RATIO * mass * omega


def admittance_gains(robot: RobotModel) -> tuple[float, float, float]:
    """(K [N/m], B [N s/m], M [kg]) of the head's admittance."""
    mass = ADMITTANCE_MASS_SHARE * robot.parameters.supported_mass
    omega = 2.0 * math.pi * ADMITTANCE_FREQUENCY
    return mass * omega * omega, 2.0 * ADMITTANCE_DAMPING_RATIO * mass * omega, mass


def wheel_static_load(robot: RobotModel) -> float:
    """[N] one wheel's share of the weight standing still."""
    return 0.5 * robot.parameters.weight


def contact_thresholds(robot: RobotModel) -> tuple[float, float]:
    """(off, on) [N] of the force contact detector."""
    load = wheel_static_load(robot)
    return CONTACT_OFF_SHARE * load, CONTACT_ON_SHARE * load


def carried_weight(robot: RobotModel) -> float:
    """[N] the weight the legs carry."""
    return robot.parameters.supported_mass * robot.parameters.gravity


def length_scale(robot: RobotModel) -> float:
    """s = r / r_DIABLO [-] for lengths that are not the robot's own."""
    return scale_for(robot.parameters.wheel_radius)


def tyre_stiffness(robot: RobotModel) -> float:
    """[N/m] both tyres together, for the LQR's quarter car."""
    return robot.parameters.weight / TYRE_DEFLECTION


def brake_damping(robot: RobotModel) -> float:
    """[N m s/rad] per wheel, for the airborne mode's brake."""
    return robot.parameters.wheel_axial_inertia / BRAKE_TIME


def wheel_torque(robot: RobotModel) -> float:
    """[N m] both wheels' motors together, continuous (their URDF effort without one)."""
    effort = robot.parameters.wheel_effort_limit
    continuous = robot.description.wheel_continuous_torque
    return 2.0 * (min(continuous, effort) if continuous > 0.0 else effort)


def push_rate(robot: RobotModel) -> float:
    """[N m/s] the push's growth while the wheels are held back."""
    params = robot.parameters
    return PUSH_RATE * params.weight * params.wheel_radius
