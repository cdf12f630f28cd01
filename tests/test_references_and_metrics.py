"""References and metrics against hand-derived cases."""

import math

import numpy as np
import pytest

from analysis.metrics import error_metrics, head_metrics, improvement, measured_window
from analysis.references import head_reference, wheel_envelope
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import FlatTerrain, SlopeTerrain, StepTerrain

R = 0.0935


def test_envelope_on_flat_ground_is_the_radius():
    x = np.linspace(-1, 3, 50)
    np.testing.assert_allclose(wheel_envelope(FlatTerrain(), x, R), R, atol=1e-12)


def test_envelope_on_a_ramp_is_raised_by_r_over_cos():
    slope = SlopeTerrain(ramp_length=1.0, top_length=1.0)
    x = np.array([slope.start + 0.5])  # mid-ramp, far from the kinks
    expected = slope.height(x) + R / math.cos(slope.angle)
    np.testing.assert_allclose(wheel_envelope(slope, x, R), expected, atol=1e-5)


def test_envelope_climbs_a_curb_along_a_circle():
    """Before the curb the wheel's front touches the edge: z = h + sqrt(r^2 - d^2)."""
    step = StepTerrain(step_height=0.03, edge_width=1e-4)
    d = 0.05  # wheel centre this far before the foot of the edge
    x = np.array([step.start - d])
    corner = d + step.edge_width  # the top corner the wheel rests on
    bound = corner * (2 * R / 1000) / (2 * math.sqrt(R**2 - corner**2))  # the documented error
    expected = 0.03 + math.sqrt(R**2 - corner**2)
    np.testing.assert_allclose(wheel_envelope(step, x, R), expected, atol=bound)
    assert wheel_envelope(step, np.array([step.start - R - 0.01]), R)[0] == pytest.approx(R)


def synthetic_log(heights, velocities, x, speed_command):
    count = len(heights)
    time = np.arange(count) * 0.001
    wheels = np.zeros((count, 6))
    wheels[:, 0] = wheels[:, 3] = x
    position = np.zeros((count, 3))
    position[:, 0], position[:, 2] = x, heights
    velocity = np.zeros((count, 3))
    velocity[:, 2] = velocities
    return RunLog(
        {
            "time": time,
            "speed_command": speed_command,
            "head_position": position,
            "head_velocity": velocity,
            "wheel_position": wheels,
        }
    )


def test_metrics_of_a_known_error():
    error = np.array([0.0, 1.0, -1.0, 2.0])
    metrics = error_metrics(error)
    assert metrics["MAE"] == pytest.approx(1.0)
    assert metrics["RMSE"] == pytest.approx(math.sqrt(6 / 4))
    assert metrics["P2P"] == pytest.approx(3.0)
    assert improvement(2.0, 0.5) == pytest.approx(75.0)


def test_world_reference_and_window_on_flat_ground():
    """A head 0.3 m up with a 1 cm sine on flat ground: world-frame errors of that sine."""
    count = 4000
    x = np.concatenate([np.zeros(1000), np.linspace(0.0, 3.0, 3000)])
    command = np.concatenate([np.zeros(1000), np.full(3000, 0.5)])
    wave = 0.01 * np.sin(2 * np.pi * np.arange(count) / 500.0)
    wave[:1000] = 0.0
    heights = 0.3 + wave
    log = synthetic_log(heights, np.gradient(heights, 0.001), x, command)
    terrain = FlatTerrain(start=1.0)
    mask = measured_window(log, terrain)
    assert x[mask].min() >= 0.7 - 1e-9 and x[mask].max() <= 1.3 + 1e-9
    metrics = head_metrics(log, terrain, R, "world")
    assert metrics.z["P2P"] == pytest.approx(np.ptp(wave[mask]), rel=1e-9)
    assert metrics.z["RMSE"] == pytest.approx(np.sqrt(np.mean(wave[mask] ** 2)), rel=1e-9)
    # On flat ground all three references coincide.
    for name in ("terrain", "lowpass"):
        reference = head_reference(log, terrain, R, name)
        np.testing.assert_allclose(reference.height, 0.3, atol=1e-12)


def test_terrain_reference_follows_the_rise_and_lowpass_smooths_it():
    slope = SlopeTerrain()
    count = 12000
    x = np.concatenate([np.zeros(1000), np.linspace(0.0, 4.0, count - 1000)])
    command = np.concatenate([np.zeros(1000), np.full(count - 1000, 0.5)])
    log = synthetic_log(np.full(count, 0.3), np.zeros(count), x, command)
    rigid = head_reference(log, slope, R, "terrain")
    top = (x > slope.start + slope.ramp_length + 0.2) & (x < slope.start + slope.ramp_length + 0.8)
    np.testing.assert_allclose(rigid.height[top], 0.3 + slope.rise, atol=1e-5)
    smooth = head_reference(log, slope, R, "lowpass")
    assert np.max(np.abs(np.diff(smooth.height))) < np.max(np.abs(np.diff(rigid.height)))
    # Zero phase means non-causal: the filtered reference starts rising a
    # little before the ramp, never more than a millimetre here at the start.
    assert smooth.height[0] == pytest.approx(0.3, abs=1e-3)
