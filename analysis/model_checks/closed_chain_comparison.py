"""The serial URDF's joint torques against DIABLO's parallelogram legs, along a run.

At each logged state (q, v from the log's truth; accelerations from the
velocities through the same zero-phase low-pass as ``full_model_comparison``),
the hip, knee and wheel torques that the serial URDF's rigid-body dynamics
(RNEA) and the closed chain's (``wbr_dyn.model.parallelogram``) give for the
same motion. The contact forces act on the same wheels in both models and
cancel out of the difference, which is what the serial equivalent's mass
lumping changes; it is stated against the torques the run applied.
"""

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from wbr_dyn.model.parallelogram import ClosedChain
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.run_log import RunLog

from ..output.result_files import write_atomically
from .full_model_comparison import ACCELERATION_CUTOFF, configurations, lowpass

JOINTS = ("hip", "knee", "wheel")


@dataclass(frozen=True)
class ChainComparison:
    """One run: per joint kind (both legs), the models' torque difference."""

    run: str
    joint: str
    difference_rms: float  # [N m] closed chain - serial, RMS over the run
    difference_max: float  # [N m] largest |difference|
    applied_rms: float  # [N m] RMS of the torque the run applied at that joint
    relative: float  # [-] difference_rms / applied_rms


def compare_run(
    name: str, log: RunLog, robot: RobotModel, stride: int = 5
) -> list[ChainComparison]:
    """The comparison on every ``stride``-th sample of ``log``."""
    chain = ClosedChain(robot)
    model, data = robot.model, robot.model.createData()
    q, v = configurations(log, robot)
    rate = 1.0 / float(np.median(np.diff(log.time)))
    a = np.gradient(lowpass(v, ACCELERATION_CUTOFF, rate), log.time, axis=0)
    samples = np.arange(0, len(log), stride)
    names = robot.joint_names()
    columns = {
        kind: [
            model.joints[model.getJointId(getattr(robot.description.legs[side], kind))].idx_v
            for side in robot.legs
        ]
        for kind in JOINTS
    }
    differences = {kind: [] for kind in JOINTS}
    for k in samples:
        serial = pin.rnea(model, data, q[k], v[k], a[k])
        closed = chain.generalized_forces(q[k], v[k], a[k])
        for kind, indices in columns.items():
            differences[kind].extend(closed[indices] - serial[indices])
    results = []
    for kind in JOINTS:
        logged = [names.index(getattr(robot.description.legs[side], kind)) for side in robot.legs]
        applied = log["joint_torques"][samples][:, logged]
        diff = np.asarray(differences[kind])
        rms, applied_rms = float(np.sqrt(np.mean(diff**2))), float(np.sqrt(np.mean(applied**2)))
        results.append(
            ChainComparison(
                name, kind, rms, float(np.abs(diff).max()), applied_rms, rms / applied_rms
            )
        )
    return results


def write_comparisons(comparisons: list[ChainComparison], path: Path) -> Path:
    """The comparisons as JSON, atomically."""
    rows = [asdict(c) for c in comparisons]
    return write_atomically(Path(path), lambda handle: json.dump(rows, handle, indent=1))


def read_comparisons(path: Path) -> list[ChainComparison]:
    """The comparisons :func:`write_comparisons` wrote to ``path``."""
    return [ChainComparison(**row) for row in json.loads(Path(path).read_text(encoding="utf-8"))]
