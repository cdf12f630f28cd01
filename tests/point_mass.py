"""A point mass on two vertical, massless legs, driven by a real height channel.

The test bench for the W-SDIP and skyhook models: the wheels follow a sine of
the terrain rigidly, the controller sees encoder angles and rates from the
leg kinematics, the torques it commanded last step and the head's specific
force; semi-implicit Euler at the control rate.
"""

import math

import numpy as np

from wbr_dyn.control.head_stabilizer import HeadStabilizerObservation
from wbr_dyn.estimation.readings import ImuReading, LegSensors


def head_gain(stabilizer, robot, frequency, amplitude=0.01, seconds=14.0, settle=4.0, dt=0.001):
    """Head amplitude over terrain amplitude over the last ``settle`` seconds."""
    leg = robot.planar_leg
    mass, gravity = robot.parameters.supported_mass, robot.parameters.gravity
    nominal = 0.2
    z, v, acceleration = nominal, 0.0, 0.0
    torques = [(0.0, 0.0), (0.0, 0.0)]
    heights = []
    for k in range(int(seconds / dt)):
        phase = 2 * math.pi * frequency * k * dt
        z_ground = amplitude * math.sin(phase)
        v_ground = amplitude * 2 * math.pi * frequency * math.cos(phase)
        q1, q2 = leg.inverse_kinematics(z - z_ground, 0.0)
        dq2 = (v - v_ground) / (-leg.thigh_length * math.sin(q2 / 2))
        sensors = tuple(LegSensors(q1, q2, -dq2 / 2, dq2, *torques[i], 0.0) for i in range(2))
        imu = ImuReading(vertical_specific_force=acceleration + gravity)
        command = stabilizer.step(HeadStabilizerObservation(sensors, imu, nominal), dt)
        assert all(command.on_ground)
        torques = list(zip(command.hip_torque, command.knee_torque, strict=True))
        # The force these knee torques exert along the vertical legs.
        force = sum(-tau / (leg.thigh_length * math.sin(q2 / 2)) for _, tau in torques)
        acceleration = force / mass - gravity
        v += acceleration * dt
        z += v * dt
        heights.append(z)
    last = np.array(heights[-int(settle / dt) :])
    return (last.max() - last.min()) / 2 / amplitude
