"""A simulated run's truth as a real robot's sensors would record it: ``run_records(log)``.

The run log's truth (:mod:`sim.runner`'s ``TRUTH``) read as the runner's IMU reads it
(the body's orientation; the gyro R^T omega and the specific force R^T (dv/dt + g) in
the body frame, dv/dt by backward differences of the logged velocity) and the joints
by role, every ``stride``-th step: a 1 kHz run at ``stride`` 20 is the 50 Hz stream of
DIABLO's SDK. The stamps start at ``start`` [s] (a robot's clock, not the run's). The
import's tests and fixtures are written from these records (:mod:`.log_writers`), so
that what an import reads can be checked against the run it came from.
"""

import numpy as np

from wbr_dyn.model.orientation import rotations_from_quaternions
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.run_log import RunLog

from .log_writers import SensorRecords
from .measured_log import role_joints


def run_records(
    log: RunLog, robot: RobotModel, stride: int = 1, start: float = 0.0, gravity: float = 9.81
) -> SensorRecords:
    """The sensors' records of the simulated ``log`` (the module doc)."""
    time = log.time
    dt = float(np.median(np.diff(time)))
    velocity = log["head_velocity"]
    acceleration = np.vstack([np.zeros((1, 3)), np.diff(velocity, axis=0) / dt])
    acceleration[0] = 0.0
    acceleration[:, 2] += gravity
    rotations = rotations_from_quaternions(log["head_orientation"])
    specific_force = np.einsum("nji,nj->ni", rotations, acceleration)  # R^T a
    gyro = np.einsum("nji,nj->ni", rotations, log["head_angular_velocity"])
    columns = {name: index for index, name in enumerate(robot.joint_names())}
    roles = {role: columns[name] for role, name in role_joints(robot).items()}
    keep = slice(None, None, stride)
    return SensorRecords(
        stamps=start + time[keep],
        positions={r: log["joint_positions"][keep, c] for r, c in roles.items()},
        velocities={r: log["joint_velocities"][keep, c] for r, c in roles.items()},
        torques={r: log["joint_torques"][keep, c] for r, c in roles.items()},
        orientation=log["head_orientation"][keep],
        angular_velocity=gyro[keep],
        specific_force=specific_force[keep],
    )
