"""The paper's estimator and both contact detectors on a log's sensors, against full dynamics.

``offline_estimate(log, robot)`` runs, per leg and record, at the log's own rate,
the leg sensing every height channel uses (``wbr_dyn.estimation.leg_sensing``, with the
robot's shipped parameters, ``HeadStabilizerParameters.for_robot``): Table I's verdict,
the force estimate of eqs. (5)-(9), the ground's normal force N the estimate implies,
and the force detector's verdict. Its reference is the vertical contact force full
rigid-body dynamics demands on the measured motion
(``wbr_dyn.model.full_model_forces``), the state taken from the same sensors
(``wbr_dyn.estimation.floating_base_state``: leg odometry, the accelerometer,
Savitzky-Golay derivatives). A measured log (``wbr import``) gives its sensors; a
simulated one its truth read as the sensor model reads it, noise-free
(:mod:`.simulated_records`), and the engine's contact force as a third signal.
"""

from dataclasses import dataclass, replace

import numpy as np

from wbr_dyn.control.head_stabilizer import HeadStabilizerParameters
from wbr_dyn.estimation.floating_base_state import (
    FloatingBaseStateParameters,
    measured_states,
    velocity_columns,
)
from wbr_dyn.estimation.readings import ImuReading, LegSensors
from wbr_dyn.exceptions import RunLogError
from wbr_dyn.model.full_model_forces import ContactForceSolver
from wbr_dyn.model.leg_weight import LegWeight
from wbr_dyn.model.orientation import rotations_from_quaternions
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.model.urdf_structure import LEG_SIDES
from wbr_dyn.run_log import RunLog

from ..model_checks.full_model_comparison import lowpass
from .simulated_records import run_records

TRUTH_CUTOFF = 20.0  # [Hz] the engine's contact force through a zero-phase low-pass


@dataclass(frozen=True)
class OfflineEstimate:
    """Per record and wheel (left, right): the estimator's signals and the references."""

    time: np.ndarray  # (N,) [s]
    rate: float  # [Hz] the log's
    paper_force: np.ndarray  # (N, 2) [N] F_z of eq. (9)
    normal_force: np.ndarray  # (N, 2) [N] N, the ground's force on the wheel the estimate implies
    table_i_on_ground: np.ndarray  # (N, 2) bool
    force_on_ground: np.ndarray  # (N, 2) bool
    reference: np.ndarray  # (N, 2) [N] full dynamics' vertical contact force
    truth: np.ndarray | None  # (N, 2) [N] the engine's, low-passed; None for a measured log


def _sensors(log: RunLog, robot: RobotModel, stride: int) -> tuple[np.ndarray, ...]:
    """(time, joint positions, velocities, torques, orientation, gyro, specific force)."""
    keep = slice(None, None, stride)
    if log.status == "measured":
        return (
            log.time[keep], log["joint_positions"][keep], log["joint_velocities"][keep],
            log["joint_torques"][keep], log["imu_orientation"][keep],
            log["imu_angular_velocity"][keep], log["imu_specific_force"][keep],
        )  # fmt: skip
    if "contact_force_vector_true" not in log.channels:
        raise RunLogError("the log is neither measured (wbr import) nor a simulated run")
    records = run_records(log, robot, stride)
    return (
        records.stamps, log["joint_positions"][keep], log["joint_velocities"][keep],
        log["joint_torques"][keep], records.orientation, records.angular_velocity,
        records.specific_force,
    )  # fmt: skip


def offline_estimate(
    log: RunLog,
    robot: RobotModel,
    stride: int = 1,
    k: tuple[float, float] | None = None,
    state: FloatingBaseStateParameters | None = None,
) -> OfflineEstimate:
    """The module doc's signals for every ``stride``-th record of ``log``.

    ``k``: (k1, k2) of eq. (6), the robot's shipped ones (the analytic coupling) if None.
    """
    time, positions, velocities, torques, orientation, gyro, force = _sensors(log, robot, stride)
    params = HeadStabilizerParameters.for_robot(robot)
    if k is not None:
        params = replace(params, estimator=replace(params.estimator, k1=k[0], k2=k[1]))
    weights = {side: LegWeight(robot, side) for side in LEG_SIDES}
    sensing = [params.leg_sensing(robot.planar_leg, weights[side]) for side in LEG_SIDES]
    count = len(time)
    paper, normal = np.zeros((count, 2)), np.zeros((count, 2))
    table_i, detector = np.zeros((count, 2), bool), np.zeros((count, 2), bool)
    steps = np.diff(time, prepend=time[0] - float(np.median(np.diff(time))))
    world_z = rotations_from_quaternions(orientation)[:, 2, :]  # the body axes' world z
    r20, r22 = world_z[:, 0], world_z[:, 2]
    vertical = np.einsum("ni,ni->n", world_z, force)
    slots = {}
    for side in LEG_SIDES:
        leg = robot.legs[side]
        slots[side] = (*robot.columns(side), leg)
    for k_index in range(count):
        imu = ImuReading(float(vertical[k_index]), float(r20[k_index]), float(r22[k_index]))
        for index, side in enumerate(LEG_SIDES):
            hip, knee, wheel, leg = slots[side]
            readings = LegSensors(
                leg.hip_sign * positions[k_index, hip] + leg.hip_offset,
                leg.knee_sign * positions[k_index, knee] + leg.knee_offset,
                leg.hip_sign * velocities[k_index, hip],
                leg.knee_sign * velocities[k_index, knee],
                leg.hip_sign * torques[k_index, hip],
                leg.knee_sign * torques[k_index, knee],
                leg.wheel_sign * torques[k_index, wheel],
            )
            on_ground, _ = sensing[index].sense(readings, imu, float(steps[k_index]))
            table_i[k_index, index] = on_ground
            detector[k_index, index] = sensing[index].force_on_ground
            paper[k_index, index] = sensing[index].estimator.contact_force_z
            normal[k_index, index] = sensing[index].normal_force_z
    states = measured_states(robot, time, positions, velocities, orientation, gyro, force, state)
    solver = ContactForceSolver(robot)
    joint_torques = np.zeros((count, robot.model.nv - 6))
    joint_torques[:, velocity_columns(robot) - 6] = torques
    reference = np.array(
        [
            solver.solve(
                states.q[i], states.v[i], states.a[i], joint_torques[i], states.contact_points[i]
            ).forces[:, 2]
            for i in range(count)
        ]
    )
    truth = None
    if log.status != "measured":
        engine = log["contact_force_vector_true"].reshape(-1, 2, 3)[:, :, 2]
        rate = 1.0 / float(np.median(np.diff(log.time)))
        truth = lowpass(engine, TRUTH_CUTOFF, rate)[::stride]
    return OfflineEstimate(
        time=time - time[0],
        rate=1.0 / float(np.median(np.diff(time))),
        paper_force=paper,
        normal_force=normal,
        table_i_on_ground=table_i,
        force_on_ground=detector,
        reference=reference,
        truth=truth,
    )


def errors(estimate: OfflineEstimate, start: float = 0.5) -> dict[str, object]:
    """The estimate's N against the reference (and the truth), from ``start`` [s] on.

    Per wheel the bias and the RMS [N]; the reference against the truth beside; the
    share of records each detector finds on the ground.
    """
    later = estimate.time >= start
    if not np.any(later):
        raise RunLogError(f"the log ends before {start} s, where the comparison starts")

    def rms(a: np.ndarray, b: np.ndarray) -> list[float]:
        return [float(v) for v in np.sqrt(np.mean((a[later] - b[later]) ** 2, axis=0))]

    def bias(a: np.ndarray, b: np.ndarray) -> list[float]:
        return [float(v) for v in np.mean(a[later] - b[later], axis=0)]

    result: dict[str, object] = {
        "rate": estimate.rate,
        "records": int(np.count_nonzero(later)),
        "start": start,
        "reference_mean": [float(v) for v in np.mean(estimate.reference[later], axis=0)],
        "estimate_vs_reference": {
            "rms": rms(estimate.normal_force, estimate.reference),
            "bias": bias(estimate.normal_force, estimate.reference),
        },
        "table_i_on_ground_share": [
            float(v) for v in np.mean(estimate.table_i_on_ground[later], 0)
        ],
        "force_detector_on_ground_share": [
            float(v) for v in np.mean(estimate.force_on_ground[later], 0)
        ],
    }
    if estimate.truth is not None:
        result["estimate_vs_truth"] = {
            "rms": rms(estimate.normal_force, estimate.truth),
            "bias": bias(estimate.normal_force, estimate.truth),
        }
        result["reference_vs_truth"] = {
            "rms": rms(estimate.reference, estimate.truth),
            "bias": bias(estimate.reference, estimate.truth),
        }
    return result
