"""The target stabilizer's own prediction on each terrain, and what holds it from the bound.

The design (:mod:`wbr_dyn.control.wiener_target`) is a linear model of the
head: the wheels' path W through the estimator's washouts E, the designed
filter G, the leg servo T. Run on the wheels' path the baseline's run met
(the ``terrain`` reference), it predicts the head's z and v_z RMSE against
the primary reference, with no simulator. Redesigned and run again without
one part at a time, it measures what that part costs:

- ``ideal_servo``: legs that follow their reference exactly (T = 1; the
  actuators' and the leg servo's bandwidth removed);
- ``ideal_estimator``: the wheels' path velocity known exactly (E = 1; the
  washouts that keep the estimate free of drift removed);
- ``ideal_both``: neither, which leaves the design spectrum's own limit:
  the terrain is not the one the filter was designed for.

What the model leaves out (the sensors' noise on the terrain, the wheel's
mass and the rigid tyre's contact, the pitch and balance loop, and the
stabilizer's returns of Delta L at impacts and near the end stops) shows as
the gap between the prediction and the simulator's measurement.
"""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from wbr_dyn.control.head_stabilizer import HeadStabilizerParameters
from wbr_dyn.control.registry import default_parameters
from wbr_dyn.control.target_stabilizer import TargetParameters
from wbr_dyn.control.wiener_target import LegServo, TargetDesign, design_taps
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.model.standing_range import standing_leg_range
from wbr_dyn.overrides import apply_overrides
from wbr_dyn.run_log import RunLog

from ..measure.references import HeadReference

CONTROLLER = "wiener-target"  # the run whose parameters the prediction takes
VARIANTS = ("design", "ideal_servo", "ideal_estimator", "ideal_both")
_IDEAL_WASHOUT = 1e6  # [s] a washout that passes every frequency of a run
_IDEAL_STIFFNESS = 1e9  # [N/m] a servo far faster than the terrain


@dataclass(frozen=True)
class PredictionRecord:
    """The model's z RMSE [m] and v_z RMSE [m/s] on one terrain, for each variant."""

    name: str
    variant: str
    z_rmse: float
    v_z_rmse: float


def target_parameters(
    log: RunLog, robot: RobotModel
) -> tuple[TargetParameters, HeadStabilizerParameters]:
    """The run's target design and height parameters: the defaults with its overrides."""
    tree = default_parameters(CONTROLLER, robot)
    overrides = {
        name.removeprefix("controller."): value
        for name, value in log.metadata.get("overrides", {}).items()
        if name.startswith("controller.")
    }
    tree = apply_overrides(tree, overrides)
    return tree.target, tree.stabilizer


def ideal_variant(
    design: TargetDesign, servo: LegServo, variant: str
) -> tuple[TargetDesign, LegServo]:
    """``design`` and ``servo`` with the parts ``variant`` of ``VARIANTS`` removes made ideal."""
    if variant in ("ideal_estimator", "ideal_both"):
        design = dataclasses.replace(design, washout_time=_IDEAL_WASHOUT)
    if variant in ("ideal_servo", "ideal_both"):
        damping = 2.0 * math.sqrt(_IDEAL_STIFFNESS * servo.mass)
        servo = LegServo(servo.mass, _IDEAL_STIFFNESS, damping)
    return design, servo


def predicted_head(
    design: TargetDesign,
    servo: LegServo,
    time: np.ndarray,
    wheel_path: np.ndarray,
    travel: tuple[float, float] = (-math.inf, math.inf),
) -> tuple[np.ndarray, np.ndarray]:
    """(grid [s], head height [m]) of the model over ``wheel_path`` [m] sampled at ``time``.

    On a grid of the design's sampling time; Delta L clipped to ``travel`` [m].
    """
    step = design.sampling_time
    grid = np.arange(time[0], time[-1], step)
    path = np.interp(grid, time, wheel_path)
    start = path[0]
    velocity = np.gradient(path, step)
    tau = design.washout_time
    washouts = signal.bilinear(
        [tau * tau, 0.0, 0.0], np.polymul([tau, 1.0], [tau, 1.0]), 1.0 / step
    )
    estimate = signal.lfilter(*washouts, velocity)
    adjustment = np.clip(signal.lfilter(design_taps(design, servo), [1.0], estimate), *travel)
    legs = signal.bilinear(*servo.transfer_function(), 1.0 / step)
    head = signal.lfilter(*legs, path - start + adjustment) + start
    return grid, head


def prediction_setting(
    target_log: RunLog, robot: RobotModel
) -> tuple[TargetParameters, LegServo, tuple[float, float]]:
    """The ``wiener-target`` run's design parameters, its leg servo, and the travel [m].

    The travel is what Delta L may use around the legs' median command, inside the travel
    margin.
    """
    parameters, paper = target_parameters(target_log, robot)
    travel = travel_around(target_log, robot, parameters.travel_margin)
    return parameters, parameters.servo(paper), travel


def travel_around(log: RunLog, robot: RobotModel, margin: float) -> tuple[float, float]:
    """(least, most) Delta L [m] around the median of the run's leg length command.

    They keep the legs ``margin`` [m] inside their range.
    """
    shortest, longest = standing_leg_range(robot)
    nominal = float(np.median(log["leg_length_command"][:, 0]))
    return shortest + margin - nominal, longest - margin - nominal


def head_rmse(
    design: TargetDesign,
    servo: LegServo,
    time: np.ndarray,
    paths: dict[str, HeadReference],
    primary: str,
    window: np.ndarray,
    travel: tuple[float, float],
) -> tuple[float, float]:
    """The model's (z [m], v_z [m/s]) RMSE against reference ``primary`` over ``window``.

    On the ``terrain`` reference's wheel path, both of ``paths`` sampled at ``time``.
    """
    grid, head = predicted_head(design, servo, time, paths["terrain"].height, travel)
    reference = np.interp(grid, time, paths[primary].height)
    reference_rate = np.interp(grid, time, paths[primary].velocity)
    inside = np.interp(grid, time, window.astype(float)) > 0.5
    rate = np.gradient(head, grid)
    return (
        float(np.sqrt(np.mean((head - reference)[inside] ** 2))),
        float(np.sqrt(np.mean((rate - reference_rate)[inside] ** 2))),
    )


@dataclass(frozen=True)
class PredictionInputs:
    """What the model takes of one terrain's runs.

    Its ``wiener-target`` run (for its parameters and leg command), the baseline's run with its
    ``terrain`` and ``primary`` references (``paths``) and its measured samples (``window``).
    """

    target_log: RunLog
    baseline_log: RunLog
    paths: dict[str, HeadReference]
    window: np.ndarray
    robot: RobotModel
    primary: str

    def rmse(
        self, design: TargetDesign, servo: LegServo, travel: tuple[float, float]
    ) -> tuple[float, float]:
        """:func:`head_rmse` of ``design`` and ``servo`` on the baseline run's path."""
        return head_rmse(
            design, servo, self.baseline_log.time, self.paths, self.primary, self.window, travel
        )


def prediction_records(name: str, inputs: PredictionInputs) -> list[PredictionRecord]:
    """The four variants' RMSE on terrain ``name``."""
    parameters, servo, travel = prediction_setting(inputs.target_log, inputs.robot)
    records = []
    for variant in VARIANTS:
        design, variant_servo = ideal_variant(parameters.design, servo, variant)
        records.append(PredictionRecord(name, variant, *inputs.rmse(design, variant_servo, travel)))
    return records
