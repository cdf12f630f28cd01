"""DIABLO's published figures, the test reference.

As ``../shared/reference/diablo.md`` (beside the checkout, not part of it) lists
them from DIABLO's public simulation description (DDTRobot's ``diablo-sim-env``:
its URDF, Webots world and controller code) and its SDK documentation.
``test_published_figures_match_the_reference_file`` checks these against that
file when it is there. They are the inputs the URDF was written from; tests
compare the URDF and the Pinocchio model against them, so they are kept apart
from the library.
"""

LINK_LENGTH = 0.14  # [m]
WHEEL_RADIUS = 0.0935  # [m]
WHEEL_WIDTH = 0.052  # [m]
HIP_LATERAL_OFFSET = 0.18755  # [m]
WHEEL_LATERAL_OFFSET = 0.0537  # [m]
CRANK_LENGTH = 0.09  # [m] the parallel link's crank along the hip housing

# (mass [kg], Ixx, Iyy, Izz [kg m^2]) about each part's CoM.
BODY = (11.639, 0.0716, 0.1627, 0.1467)
BODY_COM = (0.0202, 0.0, 0.0093)
BODY_IXZ = -9.7e-4
CASTER_MASS = 0.0659  # [kg] each, four on the body
HIP_HOUSING = (1.3837, 0.00335, 0.00349, 0.00349)
LINK_1 = (0.10382, 3.7e-5, 2.93e-4, 3.25e-4)  # OB, driven
LINK_2 = (0.18218, 4.1e-5, 4.82e-4, 5.04e-4)  # BC, carries the wheel
LINK_3 = (0.071103, 1.67e-5, 1.80e-4, 1.93e-4)  # DE, parallel link
WHEEL_MASS = 2.9494
WHEEL_DIAMETRAL_INERTIA = 0.00693
WHEEL_AXIAL_INERTIA = 0.01257

TOTAL_MASS_WITH_CASTERS = 21.28  # [kg] the reference's sum

PEAK_TORQUE_HIP_KNEE = 90.0  # [N m]
PEAK_TORQUE_WHEEL = 20.0  # [N m]
MAX_SPEED_HIP_KNEE_RPM = 180.0
MAX_SPEED_WHEEL_RPM = 1000.0
