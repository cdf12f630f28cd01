"""DIABLO's parallelogram legs as a closed chain, against Pinocchio's own quantities."""

import numpy as np
import pinocchio as pin
import pytest

from wbr_dyn.model.leg_validation import random_configuration
from wbr_dyn.model.parallelogram import ClosedChain, ParallelogramParts


@pytest.fixture
def chain(robot):
    return ClosedChain(robot)


def test_the_loop_closes_and_the_wheels_sit_where_the_serial_legs_put_them(robot, chain):
    """At random serial configurations: the cut pivot's halves coincide, and each wheel's
    pose is the serial URDF's (the wheel turned by qw + c q2 on link 2 is the serial wheel
    turned by qw on the shank)."""
    rng = np.random.default_rng(2)
    serial_data = robot.model.createData()
    for _ in range(30):
        q = random_configuration(robot, rng)
        assert chain.loop_gap(q) < 1e-12
        pin.forwardKinematics(robot.model, serial_data, q)
        for side, roles in robot.description.legs.items():
            serial = serial_data.oMi[robot.model.getJointId(roles.wheel)]
            closed = chain.data.oMi[chain.model.getJointId(f"{side}_j3")]
            np.testing.assert_allclose(closed.translation, serial.translation, atol=1e-12)
            np.testing.assert_allclose(closed.rotation, serial.rotation, atol=1e-12)


def test_the_parts_weigh_what_the_urdf_lumps(robot, chain):
    parts = ParallelogramParts()
    legs = parts.housing.mass + parts.link1.mass + parts.link2.mass + parts.link3.mass
    urdf = robot.model
    thigh, shank = (
        urdf.inertias[urdf.getJointId(n)].mass for n in ("left_hip_joint", "left_knee_joint")
    )
    assert legs == pytest.approx(thigh + shank, abs=1e-6)
    assert pin.computeTotalMass(chain.model) == pytest.approx(pin.computeTotalMass(urdf), abs=1e-9)


def test_projected_gravity_torques_are_the_potential_energys_gradient(robot, chain):
    """Virtual work at rest: G^T RNEA(q, 0, 0) = dU/dq_serial, U the closed chain's
    potential energy (Pinocchio's), by central differences along each serial direction."""
    rng = np.random.default_rng(3)
    data = chain.model.createData()
    zero = np.zeros(robot.model.nv)
    for _ in range(5):
        q = random_configuration(robot, rng)
        forces = chain.generalized_forces(q, zero, zero)
        gradient = np.zeros(robot.model.nv)
        for i in range(robot.model.nv):
            step = np.zeros(robot.model.nv)
            step[i] = 1e-6
            up, down = (
                pin.computePotentialEnergy(
                    chain.model, data, chain.configuration(pin.integrate(robot.model, q, d))
                )
                for d in (step, -step)
            )
            gradient[i] = (up - down) / 2e-6
        np.testing.assert_allclose(forces, gradient, atol=1e-5)


def test_projected_inertia_is_the_kinetic_energys(robot, chain):
    """The projected mass matrix G^T M G (tau(q, 0, a) - tau(q, 0, 0) at a = v) gives the
    closed chain's kinetic energy at (q, G v): 1/2 v^T G^T M G v."""
    rng = np.random.default_rng(5)
    zero = np.zeros(robot.model.nv)
    data = chain.model.createData()
    for _ in range(5):
        q = random_configuration(robot, rng)
        v = rng.normal(0.0, 1.0, robot.model.nv)
        mass_v = chain.generalized_forces(q, zero, v) - chain.generalized_forces(q, zero, zero)
        energy = pin.computeKineticEnergy(
            chain.model, data, chain.configuration(q), chain.velocity_map @ v
        )
        assert 0.5 * v @ mass_v == pytest.approx(energy, rel=1e-9)


def test_the_velocity_map_is_the_configuration_maps_derivative(robot, chain):
    """G v = d/dt configuration(q + t v) at t = 0, by central differences in each
    model's tangent space (pin.integrate on the serial legs, pin.difference on the tree),
    at random configurations and velocities."""
    rng = np.random.default_rng(8)
    step = 1e-6
    for _ in range(10):
        q = random_configuration(robot, rng)
        v = rng.uniform(-1.0, 1.0, robot.model.nv)
        ahead = chain.configuration(pin.integrate(robot.model, q, step * v))
        behind = chain.configuration(pin.integrate(robot.model, q, -step * v))
        expected = pin.difference(chain.model, behind, ahead) / (2 * step)
        np.testing.assert_allclose(chain.velocity_map @ v, expected, atol=1e-7)
