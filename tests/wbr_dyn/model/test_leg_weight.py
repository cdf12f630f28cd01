"""The leg links' weight held at the joints (eq. 3's Jacobian) against Pinocchio's gravity."""

import math

import numpy as np
import pinocchio as pin

from wbr_dyn.model.leg_weight import LegWeight


def test_leg_weight_is_pinocchios_gravity_on_the_leg_links(robot_layout):
    """tau_g against Pinocchio's generalized gravity with the wheels made massless."""
    robot = robot_layout
    model = robot.model.copy()
    for leg in robot.legs.values():
        model.inertias[leg.wheel_joint_id] = pin.Inertia.Zero()
    data = model.createData()
    weights = {side: LegWeight(robot, side) for side in robot.legs}
    rng = np.random.default_rng(5)
    low, high = robot.knee_range()
    for _ in range(10):
        q = pin.neutral(model)
        pitch = rng.uniform(-0.5, 0.5)
        q[3:7] = [0.0, math.sin(pitch / 2), 0.0, math.cos(pitch / 2)]
        angles = {}
        for side in robot.legs:
            angles[side] = (rng.uniform(-1.0, 1.0), rng.uniform(low, high))
            robot.set_leg_configuration(q, side, *angles[side])
        gravity = pin.computeGeneralizedGravity(model, data, q)
        rotation = pin.Quaternion(q[3:7]).toRotationMatrix()
        for side, leg in robot.legs.items():
            expected = (
                leg.hip_sign * gravity[leg.hip_v_index],
                leg.knee_sign * gravity[leg.knee_v_index],
            )
            got = weights[side].torques(*angles[side], rotation[2, 0], rotation[2, 2])
            np.testing.assert_allclose(got, expected, atol=1e-12)
