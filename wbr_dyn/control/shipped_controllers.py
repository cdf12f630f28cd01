"""The controllers wbr-dyn ships, by name (the registry registers ``SHIPPED`` first).

- ``baseline``: DIABLO's own: balance plus the height controller holding
  the nominal leg length (the paper's baseline);
- ``admittance``: the paper's method, the admittance on the estimated
  contact force in front of the height controller;
- ``skyhook``: Karnopp's skyhook suspension;
- ``lqr-suspension``: the LQR of the two-mass W-SDIP as a suspension;
- ``hybrid-suspension``: the skyhook's law with passive and skyhook damping
  mixed (:meth:`~wbr_dyn.control.skyhook.SkyhookParameters.hybrid`);
- ``wiener-target``: the legs follow a head target designed from a terrain
  spectrum against the causal limit (:mod:`~wbr_dyn.control.target_stabilizer`,
  intent ``follow``);
- ``wiener-hold``: the same stabilizer with intent ``hold``: the head keeps
  its world height while the legs' travel allows.

``RECOMMENDED`` names the one the docs recommend for head stabilization:
the robustness report holds it to the do-no-harm rule against the baseline.

All seven are :class:`~wbr_dyn.control.diablo_controller.DiabloController`
with the same balance; their parameters are one
:class:`~wbr_dyn.control.diablo_controller.DiabloControllerParameters` tree.
"""

from .diablo_controller import DiabloController, DiabloControllerParameters
from .skyhook import SkyhookParameters
from .suspension import SuspensionSettings
from .target_stabilizer import TargetParameters

RECOMMENDED = "hybrid-suspension"

# (name, build, default parameters of a robot, description) per shipped controller
SHIPPED = (
    (
        "baseline",
        DiabloController,
        lambda robot: DiabloControllerParameters.for_robot(robot),
        "DIABLO's balance and height controller, nominal leg length (the paper's baseline)",
    ),
    (
        "admittance",
        DiabloController,
        lambda robot: DiabloControllerParameters.for_robot(robot, admittance_enabled=True),
        "the paper's method: admittance on the estimated contact force (eqs. 5-17)",
    ),
    (
        "skyhook",
        DiabloController,
        lambda robot: DiabloControllerParameters.for_robot(robot, height_channel="skyhook"),
        "Karnopp's skyhook suspension on the legs",
    ),
    (
        "lqr-suspension",
        DiabloController,
        lambda robot: DiabloControllerParameters.for_robot(robot, height_channel="lqr-suspension"),
        "LQR of the two-mass W-SDIP as a leg suspension",
    ),
    (
        "hybrid-suspension",
        DiabloController,
        lambda robot: DiabloControllerParameters.for_robot(
            robot,
            height_channel="skyhook",
            skyhook=SkyhookParameters.hybrid(SuspensionSettings.for_robot(robot)),
        ),
        "the skyhook's law with passive and skyhook damping mixed",
    ),
    (
        "wiener-target",
        DiabloController,
        lambda robot: DiabloControllerParameters.for_robot(robot, height_channel="target"),
        "the legs follow a head target, the best causal filter of the wheels' path for a "
        "terrain spectrum (intent follow)",
    ),
    (
        "wiener-hold",
        DiabloController,
        lambda robot: DiabloControllerParameters.for_robot(
            robot, height_channel="target", target=TargetParameters.for_robot(robot, intent="hold")
        ),
        "the target stabilizer with intent hold: the head keeps its world height",
    ),
)
