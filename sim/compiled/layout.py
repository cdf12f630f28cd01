"""Where each number of the compiled controller lives in its three arrays.

The kernel (:mod:`.controller_kernel`) owns its parameters and state as flat arrays:

- ``params`` (float64, the ``P_*`` offsets): parameters and the constants the Python
  controller derives from them at construction (gains, the LQR schedule, the carried
  CoM's coefficients);
- ``state`` (float64, ``S_*``): what every ``reset()`` of the Python classes sets, flags
  as 0/1;
- ``indices`` (int64, ``I_*``): joint indices and where the variable-length blocks of
  ``params`` start.

Each name below is an offset (a module-level int: numba compiles it as a constant).
Each component's block is contiguous, in the order written (a reset zeroes it as a
slice). Per-leg blocks hold the left leg at their offset and the right one ``*_WIDTH`` after.
"""

_cursor = {"P": 0, "S": 0, "I": 0}


def _at(array: str, width: int = 1) -> int:
    """The next free offset of ``array``, and ``width`` slots taken from it."""
    offset = _cursor[array]
    _cursor[array] = offset + width
    return offset


# -- I: indices --------------------------------------------------------------------------
I_JOINTS = _at("I")  # n, the robot's actuated joints
I_LEFT = _at("I", 3)  # hip, knee, wheel indices of the left leg in the joint order
I_RIGHT = _at("I", 3)
I_SCHEDULE = _at("I")  # where the LQR schedule's rows start in P
I_SCHEDULE_LAST = _at("I")  # the schedule's last interval's index (rows - 2)
I_MOTORS = _at("I")  # where the motors' (peak, cap, 1 / no-load speed) start in P
I_COUPLED = _at("I")  # how many legs have a coupled wheel motor
I_COUPLINGS = _at("I")  # where their (knee, wheel, coupling) start in P
I_TAPS = _at("I")  # where the target's filter taps start in params
I_TAP_COUNT = _at("I")  # how many
I_HISTORY = _at("I")  # where the target's history (twice the taps) starts in state
I_WIDTH = _cursor["I"]

# -- P: the controller ----------------------------------------------------------------------
P_LEG_SIGNS = _at("P", 10)  # per leg: hip sign, knee sign, hip offset, knee offset, wheel sign
P_THIGH = _at("P")  # [m] L1
P_SHANK = _at("P")  # [m] L2
# balance
P_SCHEDULE_FIRST = _at("P")  # [m] the schedule's first leg length
P_SCHEDULE_STEP = _at("P")  # [m] its spacing
P_COM_X = _at("P", 9)  # the carried CoM's x coefficients
P_COM_Z = _at("P", 9)
P_BODY_MASS = _at("P")  # [kg]
P_BODY_COM = _at("P", 2)  # [m] from the hips' axis (x, z)
P_IMU = _at("P", 2)  # [m] from the hips (x, z)
P_GRAVITY = _at("P")  # [m/s^2]
P_WHEEL_RADIUS = _at("P")  # [m]
P_HALF_TRACK = _at("P")  # [m]
P_BLOCKED_INERTIA = _at("P")  # [kg m^2]
P_PITCH_GAINS = _at("P", 2)  # [N m/rad], [N m s/rad]
P_SPLIT_GAINS = _at("P", 2)
P_YAW_GAINS = _at("P", 2)
P_POSITION_ERROR_LIMIT = _at("P")  # [m]
P_MAX_LEAN = _at("P")  # [rad]
P_ROLL_GAIN = _at("P")  # [-]
# ground speed
P_GS_TIME_CONSTANT = _at("P")  # [s]
P_GS_SLIP_SPEED = _at("P")  # [m/s]
P_GS_MAX_SLIP_TIME = _at("P")  # [s]
# push
P_PUSH_ENABLED = _at("P")
P_PUSH_THRESHOLD = _at("P")  # [m]
P_PUSH_STOPPED_SPEED = _at("P")  # [m/s]
P_PUSH_LAG_THRESHOLD = _at("P")  # [m]
P_PUSH_RATE = _at("P")  # [N m/s]
P_PUSH_DECAY_TIME = _at("P")  # [s]
P_PUSH_MAX_TORQUE = _at("P")  # [N m]
P_PUSH_MAX_LEAN = _at("P")  # [rad]
P_PUSH_FRICTION_TORQUE = _at("P")  # [N m]
P_PUSH_SIN_LEAN = _at("P")  # [-]
P_PUSH_GIVE_UP_TIME = _at("P")  # [s]
P_PUSH_SLIP_SPEED = _at("P")  # [m/s]
P_PUSH_SLIP_TIME = _at("P")  # [s]
P_PUSH_STOP_DECELERATION = _at("P")  # [m/s^2]
P_PUSH_BLOCKED_FREQUENCY = _at("P")  # [rad/s]
P_PUSH_BLOCKED_DAMPING = _at("P")  # [-]
# ground resistance
P_GR_TIME_CONSTANT = _at("P")  # [s]
P_GR_ROLLING_MASS = _at("P")  # [kg]
# airborne
P_AIR_ENABLED = _at("P")
P_AIR_LIFT_OFF_TIME = _at("P")  # [s]
P_AIR_WHEEL_DAMPING = _at("P")  # [N m s/rad]
# head stabilizer
P_HS_PERIOD = _at("P")  # [s] the admittance's T
P_HS_START_DELAY = _at("P")  # [s]
P_HS_TOUCHDOWN_HOLD = _at("P")  # [s]
P_HS_ADMITTANCE_ENABLED = _at("P")
P_HS_GROUND_SOURCE = _at("P")  # 1: the normal force drives the admittance, 0: eq. (9)
P_HS_HANGING_FORCE = _at("P")  # [N]
P_HS_WHEEL_MASS = _at("P")  # [kg]
P_HS_HEAD_MASS = _at("P")  # [kg] eq. (9)'s m
# admittance
P_AD_A0 = _at("P")
P_AD_A1 = _at("P")
P_AD_A2 = _at("P")
P_AD_INPUT_GAIN = _at("P")  # k_ad T^2
P_AD_MIN_LENGTH = _at("P")  # [m]
P_AD_MAX_LENGTH = _at("P")  # [m]
# the height controller of both legs: the paper's, or a suspension's soft one
P_HC_FEEDFORWARD_MASS = _at("P")  # [kg]
P_HC_STIFFNESS = _at("P")  # [N/m]
P_HC_DAMPING = _at("P")  # [N s/m]
P_HC_GRAVITY_MASS = _at("P")  # [kg]
P_HC_GRAVITY = _at("P")  # [m/s^2]
P_HC_KNEE_LIMIT = _at("P")  # [N m]
# leg sensing: detectors and estimator
P_LS_USE_FORCE = _at("P")  # 1: the force detector gates the admittance
P_CD_HEAD_BAND = _at("P")  # [m/s^2]
P_CD_WHEEL_BAND = _at("P")  # [m/s^2]
P_CD_TIME_CONSTANT = _at("P")  # [s] the filters' tau, 0: off
P_CD_OFF_CONFIRM = _at("P")  # [s]
P_CD_ON_CONFIRM = _at("P")  # [s]
P_CD_GRAVITY = _at("P")  # [m/s^2]
P_FD_TIME_CONSTANT = _at("P")  # [s]
P_FD_OFF_FORCE = _at("P")  # [N]
P_FD_ON_FORCE = _at("P")  # [N]
P_FD_OFF_CONFIRM = _at("P")  # [s]
P_FD_ON_CONFIRM = _at("P")  # [s]
P_FE_HALF_MASS = _at("P")  # [kg] m / 2
P_FE_K1 = _at("P")
P_FE_K2 = _at("P")
P_FE_MIN_MEASURE = _at("P")  # [-] |sin q2|
P_FE_MAX_FORCE = _at("P")  # [N]
P_FE_SUBTRACT_LINKS = _at("P")  # 1: the paper's F_z has the links' weight off
P_FE_HAS_LINKS = _at("P")  # 1: the legs' links are given (links_support_force_z)
LINKS_WIDTH = 9  # per leg: p11x, p11z, p12x, p12z, p21x, p21z, p22x, p22z, M g
P_LINKS = _at("P", 2 * LINKS_WIDTH)
# the height channel: 0 the paper's (head_stabilizer), 1 a suspension (suspension),
# 2 the target stabilizer (target_stabilizer, on the paper's channel without admittance)
P_CHANNEL = _at("P")
# the target stabilizer
P_TA_FOLLOW = _at("P")  # 1: intent "follow", 0: "hold"
P_TA_HOLD_TIME = _at("P")  # [s] T_h
P_TA_CALIBRATION_START = _at("P")  # [s]
P_TA_IMPACT_TIME = _at("P")  # [s]
P_TA_IMPACT_FORCE = _at("P")  # [N] impact_share times a wheel's static load
P_TA_RETURN_TIME = _at("P")  # [s]
P_TA_LOWEST = _at("P")  # [m] the shortest leg plus the travel margin
P_TA_HIGHEST = _at("P")  # [m] the longest leg less the travel margin
P_TA_START_DELAY = _at("P")  # [s]
P_WP_TIME_CONSTANT = _at("P")  # [s] the wheel path velocity's washout
P_WP_GRAVITY = _at("P")  # [m/s^2]
# suspension (the law both legs together, the settings)
P_SU_SKY_DAMPING = _at("P")  # [N s/m] c_sky
P_SU_INTEGRAL = _at("P")  # [N/(m s)] k_i
P_SU_INTEGRAL_LIMIT = _at("P")  # [N] both legs
P_SU_STIFFNESS_DIFFERENCE = _at("P")  # [N/m] per leg, DIABLO's legs' over the spring's
P_SU_DAMPING_DIFFERENCE = _at("P")  # [N s/m] per leg
P_SU_COMPENSATE = _at("P")  # 1: the wheels' reaction along the legs is taken out
P_SU_K1 = _at("P")  # [-] the estimator's, for the reaction
P_SU_K2 = _at("P")
P_SU_MIN_MEASURE = _at("P")  # [-] |sin q2| below which a leg feels no reaction
P_VF_TIME_CONSTANT = _at("P")  # [s] the head velocity filter's tau
P_VF_GRAVITY = _at("P")  # [m/s^2]
# the travel guard
P_TG_PRESENT = _at("P")  # 1: the channel has one
P_TG_ENABLED = _at("P")
P_TG_SOFT_MARGIN = _at("P")  # [m]
P_TG_HARD_MARGIN = _at("P")  # [m]
P_TG_PREVIEW = _at("P")  # [s]
P_TG_IMPACT_DAMPING = _at("P")
P_TG_IMPACT_FORCE = _at("P")  # [N] impact_share times a wheel's static load
P_TG_HOLD = _at("P")  # [s]
P_TG_ENGAGE = _at("P")  # [s]
P_TG_RELEASE = _at("P")  # [s]
P_TG_SHORTEST = _at("P")  # [m] the leg between its end stops
P_TG_LONGEST = _at("P")  # [m]
P_FIXED = _cursor["P"]  # the variable-length blocks (schedule, motors) follow

# -- S: state -------------------------------------------------------------------------------
# balance
S_X_ORIGIN_SET = _at("S")
S_X_ORIGIN = _at("S")  # [m]
S_POSITION_REFERENCE = _at("S")  # [m]
S_HEADING_REFERENCE = _at("S")  # [rad]
S_SPEED_COMMAND_SET = _at("S")
S_SPEED_COMMAND = _at("S")  # [m/s] the last period's
S_FOLLOWED = _at("S")  # [m/s]
S_CATCHING_UP = _at("S")
S_SLIP_DISTANCE = _at("S")  # [m]
# the balance's last output: hips (2), wheels (2), offsets (2), lean, pitch, speed,
# lean rate, push torque, resistance, refusal, position, speed command
S_LAST = _at("S", 15)
# push
S_PUSH_TORQUE = _at("S")  # [N m]
S_PUSH_REFUSED = _at("S")  # REFUSALS' code, 0: not refused
S_PUSH_HOLDING = _at("S")
S_PUSH_ROLLING = _at("S")
S_PUSH_PACE = _at("S")
S_PUSH_AT_LIMIT = _at("S")  # [s]
S_PUSH_SLIPPING = _at("S")  # [s]
# ground speed
S_GS_SET = _at("S")
S_GS_SPEED = _at("S")  # [m/s]
S_GS_SLIPPING = _at("S")
S_GS_SLIP_TIME = _at("S")  # [s]
S_GS_SLIP = _at("S")  # [m/s]
# ground resistance
S_GR_SET = _at("S")
S_GR_FORCE = _at("S")  # [N]
S_GR_SPEED = _at("S")  # [m/s]
S_GR_LEAN_RATE = _at("S")  # [rad/s]
S_GR_TORQUE = _at("S")  # [N m]
# airborne
S_AIRBORNE = _at("S")
S_OFF_TIME = _at("S")  # [s]
# head stabilizer
S_HS_TIME = _at("S")  # [s] since reset
S_HS_SINCE_TOUCHDOWN = _at("S")  # [s]
S_AD_DELTA = _at("S")  # [m]
S_AD_DELTA_PREVIOUS = _at("S")  # [m]
S_AD_RATE = _at("S")  # [m/s]
S_AD_ACCELERATION = _at("S")  # [m/s^2]
S_STANDING = _at("S")  # the robot stands as it has since reset
# the target stabilizer
S_TA_TIME = _at("S")  # [s] since reset
S_TA_ADJUSTMENT = _at("S")  # [m] Delta L
S_TA_OUTPUT = _at("S")  # [m] the follow filter's G V_hat
S_TA_SHARE = _at("S")  # [-] kappa
S_TA_INDEX = _at("S")  # the history's last index
S_TA_STARTED = _at("S")
S_TA_SINCE_IMPACT = _at("S")  # [s]
S_WP_HIGH = _at("S")  # [m/s] the wheel path velocity's leaky integral
S_WP_LOW = _at("S")  # [m/s]
S_WP_PREVIOUS = _at("S")  # [m/s]
S_WP_VELOCITY = _at("S")  # [m/s] V_hat
S_WP_INTEGRAL = _at("S")  # [m/s] of s_z - g over the calibration
S_WP_CLOCK = _at("S")  # [s]
S_WP_SUMS = _at("S", 5)  # n, sum t, sum t^2, sum y, sum t y
S_WP_BIAS = _at("S")  # [m/s^2]
# suspension
S_SU_TIME = _at("S")  # [s] since reset
S_SU_INTEGRAL = _at("S")  # [N] per leg
S_VF_HIGH = _at("S")  # [m/s] the velocity filter's leaky integral of s_z - g
S_VF_LOW = _at("S")  # [m/s] its low-passed leg rate
S_TG_BLEND = _at("S")  # [-] beta_s
S_TG_DAMPING_BLEND = _at("S")  # [-] beta_d
S_TG_SINCE_IMPACT = _at("S")  # [s]
# per leg
LEG_WIDTH = 21
S_LEGS = _at("S", 2 * LEG_WIDTH)
# offsets inside a leg's block (what the Python classes keep and read back; their
# records nothing reads, a leg's force and Table I's raw verdict, are not kept)
L_HC_HIP = 0  # [N m] the height controller's last torques
L_HC_KNEE = 1
L_PREVIOUS_SET = 2
L_PREVIOUS_DQ1 = 3  # [rad/s]
L_PREVIOUS_DQ2 = 4
L_NORMAL_FORCE = 5  # [N]
L_FORCE_ON_GROUND = 6
L_CD_HEAD_SET = 7
L_CD_HEAD = 8  # [m/s^2] filtered
L_CD_WHEEL_SET = 9
L_CD_WHEEL = 10
L_CD_PENDING = 11  # [s]
L_CD_ON_GROUND = 12
L_FD_SET = 13
L_FD_FORCE = 14  # [N] filtered
L_FD_PENDING = 15  # [s]
L_FD_ON_GROUND = 16
L_FE_SUPPORT = 17  # [N]
L_FE_LINKS_SUPPORT = 18  # [N]
L_FE_CONTACT = 19  # [N] F_z
L_FE_VALID = 20
S_WIDTH = _cursor["S"]  # the target's history follows

# -- the log the kernel writes (DiabloController.LOG_CHANNELS' order) ---------------------
LOG_WIDTH = 19
