"""References and metrics against hand-derived cases."""

import math

import numpy as np
import pytest

from analysis.measure.metrics import (
    WINDOW_MARGIN,
    error_metrics,
    head_metrics,
    improvement,
    measured_window,
)
from analysis.measure.references import (
    drive_start,
    head_reference,
    settled_head_height,
    wheel_contact,
    wheel_envelope,
)
from wbr_dyn.exceptions import ParameterError
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import (
    FlatTerrain,
    GridTerrain,
    SampledTerrain,
    SineTerrain,
    SlopeTerrain,
    StepTerrain,
)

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


def test_the_settled_height_is_the_mean_over_the_last_fifth_of_a_second_before_the_drive():
    """The head rises 1 cm/s while the robot stands, the drive starts at 1 s: the mean
    over [0.8, 1.0] s is 0.3 + 0.01 x 0.9 m (and over any other window it differs)."""
    count = 2000
    time = np.arange(count) * 0.001
    heights = 0.3 + 0.01 * np.minimum(time, 1.0)
    command = np.where(time >= 1.0, 0.5, 0.0)
    log = synthetic_log(heights, np.zeros(count), np.zeros(count), command)
    assert settled_head_height(log) == pytest.approx(0.309, abs=1e-6)


def test_the_terrain_reference_starts_at_the_settled_height_where_the_drive_starts():
    """The axle rolled 0.2 m up a ramp while settling: the reference is the settled
    height at the drive's start, not at the log's first sample."""
    slope = SlopeTerrain(start=0.0, ramp_length=3.0)
    count = 3000
    x = np.concatenate([np.linspace(0.3, 0.5, 1000), np.linspace(0.5, 1.5, 2000)])
    command = np.concatenate([np.zeros(1000), np.full(2000, 0.5)])
    log = synthetic_log(np.full(count, 0.3), np.zeros(count), x, command)
    start = drive_start(log)
    rigid = head_reference(log, slope, R, "terrain")
    assert rigid.height[start] == pytest.approx(0.3, abs=1e-12)
    ends = wheel_envelope(slope, np.array([0.5, 1.5]), R)
    assert rigid.height[-1] - 0.3 == pytest.approx(ends[1] - ends[0], abs=1e-9)


def test_the_lowpass_reference_is_zero_phase_with_the_squared_butterworth_gain():
    """A sine terrain under the wheel at f0 = 0.25 Hz, half the cutoff: the low-pass
    reference is in phase with the rigid one (a forward-backward filter) and its
    amplitude is the squared gain of the second-order Butterworth filter,
    |H(f0)|^2 = 1 / (1 + (f0 / fc)^4) = 16 / 17."""
    wave = SineTerrain(amplitude=0.01, wavelength=2.0, cycles=10, start=1.0)
    speed = 0.5  # [m/s]: f0 = 0.25 Hz
    rate = 1000.0  # [Hz]
    time = np.arange(0.0, 46.0, 1.0 / rate)
    x = speed * np.maximum(time - 1.0, 0.0)
    command = np.where(time >= 1.0, speed, 0.0)
    log = synthetic_log(np.full(len(time), 0.3), np.zeros(len(time)), x, command)
    rigid = head_reference(log, wave, R, "terrain").height
    smooth = head_reference(log, wave, R, "lowpass").height
    middle = (x > wave.start + 3 * wave.wavelength) & (x < wave.start + 7 * wave.wavelength)
    f0 = speed / wave.wavelength
    basis = np.column_stack(
        [np.cos(2 * np.pi * f0 * time[middle]), np.sin(2 * np.pi * f0 * time[middle]),
         np.ones(middle.sum())]
    )  # fmt: skip
    (a_in, b_in, _), *_ = np.linalg.lstsq(basis, rigid[middle], rcond=None)
    (a_out, b_out, _), *_ = np.linalg.lstsq(basis, smooth[middle], rcond=None)
    gain = math.hypot(a_out, b_out) / math.hypot(a_in, b_in)
    lag = math.atan2(b_out, a_out) - math.atan2(b_in, a_in)
    assert gain == pytest.approx(16 / 17, abs=2e-3)
    assert abs(lag) < 2e-3  # [rad]; a one-way filter lags 0.75 rad here


def _slope_drive(speed=0.5):
    """A rigid robot (head 0.3 m over a still axle for 1 s, then ``speed``) over the
    default slope, its head following the terrain reference exactly."""
    slope = SlopeTerrain()
    time = np.arange(0.0, 8.0, 0.001)
    x = speed * np.maximum(time - 1.0, 0.0)
    command = np.where(time >= 1.0, speed, 0.0)
    flat = synthetic_log(np.full(len(time), 0.3), np.zeros(len(time)), x, command)
    rigid = head_reference(flat, slope, R, "terrain")
    return slope, synthetic_log(rigid.height, rigid.velocity, x, command), time, x


@pytest.mark.parametrize("name", ["world", "terrain", "lowpass"])
def test_each_reference_is_named_and_its_velocity_integrates_to_its_height(name):
    """The velocity is the height's time derivative: its integral over the run is the
    height's change (trapezoid rule, to its error on a 1 ms grid)."""
    slope, log, time, _ = _slope_drive()
    reference = head_reference(log, slope, R, name)
    assert reference.name == name
    change = reference.height - reference.height[0]
    integral = np.concatenate([[0.0], np.cumsum(np.diff(time) * 0.5 * (
        reference.velocity[1:] + reference.velocity[:-1]))])  # fmt: skip
    np.testing.assert_allclose(integral, change, atol=2e-4)


def test_the_terrain_reference_rises_at_the_speed_times_the_ramps_slope():
    slope, log, _, x = _slope_drive(speed=0.5)
    reference = head_reference(log, slope, R, "terrain")
    on_ramp = (x > slope.start + 0.1) & (x < slope.start + slope.ramp_length - 0.1)
    np.testing.assert_allclose(reference.velocity[on_ramp], 0.5 * math.tan(slope.angle), rtol=1e-3)


def test_a_head_that_follows_a_reference_has_no_error_against_it_and_some_against_others():
    """The head follows the terrain reference: zero z and v_z errors against it; against
    the world (a constant) its z error peaks at the slope's rise."""
    slope, log, _, _ = _slope_drive()
    own = head_metrics(log, slope, R, "terrain")
    assert own.reference == "terrain"
    assert max(own.z.values()) == pytest.approx(0.0, abs=1e-12)
    assert max(own.v_z.values()) == pytest.approx(0.0, abs=1e-12)
    world = head_metrics(log, slope, R, "world")
    assert world.reference == "world"
    assert world.z["P2P"] == pytest.approx(slope.rise, rel=1e-3)
    assert head_metrics(log, slope, R).reference == "lowpass"


def test_the_metrics_window_runs_from_the_first_to_the_last_measured_sample():
    slope, log, time, x = _slope_drive()
    inside = (x >= slope.start - 0.3) & (x <= slope.length + 0.3)
    window = head_metrics(log, slope, R, "world").window
    assert window == (time[inside][0], time[inside][-1])


def test_the_window_holds_the_samples_exactly_at_its_margins():
    """Axle positions exactly at start - margin and at end + margin are inside."""
    terrain = FlatTerrain(start=1.0)
    edges = [terrain.start - WINDOW_MARGIN, terrain.length + WINDOW_MARGIN]
    x = np.array([0.0, edges[0], 1.0, edges[1], 5.0])
    log = synthetic_log(np.full(5, 0.3), np.zeros(5), x, np.full(5, 0.5))
    assert measured_window(log, terrain).tolist() == [False, True, True, True, False]


@pytest.mark.parametrize(
    "terrain",
    [
        SampledTerrain(x=(0.0, 2.0), z=(0.0, 0.1), start=1.5),
        GridTerrain(heights=((0.0, 0.1), (0.0, 0.1)), spacing=(2.0, 2.0), start=1.5),
    ],
    ids=["sampled", "grid"],
)
def test_a_users_terrain_is_measured_from_its_first_sample_whatever_its_start(terrain):
    """A sampled or grid terrain's ``start`` is unused: the window opens at x = -margin."""
    x = np.array([-0.4, -0.2, 1.0])
    log = synthetic_log(np.full(3, 0.3), np.zeros(3), x, np.full(3, 0.5))
    assert measured_window(log, terrain).tolist() == [False, True, True]


def test_the_improvement_over_a_zero_baseline_is_not_a_number():
    assert math.isnan(improvement(0.0, 0.01))
    assert improvement(0.02, 0.03) == pytest.approx(-50.0)


def test_a_log_never_driven_starts_its_drive_at_its_last_sample():
    log = synthetic_log(np.full(7, 0.3), np.zeros(7), np.zeros(7), np.zeros(7))
    assert drive_start(log) == 6


def test_an_unknown_reference_or_a_cutoff_not_above_zero_is_refused():
    slope, log, _, _ = _slope_drive()
    allowed = r"unknown reference 'ground'; allowed: lowpass, world, terrain$"
    with pytest.raises(ParameterError, match=allowed):
        head_reference(log, slope, R, "ground")
    for cutoff in (0.0, -1.0):
        with pytest.raises(ParameterError, match=f"cutoff must be > 0 Hz, got {cutoff}"):
            head_reference(log, slope, R, "lowpass", cutoff)


def test_a_lower_cutoff_smooths_the_lowpass_reference_further():
    """The slope's rise through 0.1 Hz rather than the default 0.5 Hz: a slower rise."""
    slope, log, _, _ = _slope_drive()
    default = head_reference(log, slope, R, "lowpass")
    slower = head_reference(log, slope, R, "lowpass", 0.1)
    assert np.max(np.abs(slower.velocity)) < 0.5 * np.max(np.abs(default.velocity))


def test_a_step_under_the_left_wheel_only_lifts_the_envelope_on_the_left():
    """At the centre line (the default y) a one-side step is flat ground (radius); under
    the left wheel (y = 0.2 m) the envelope is on the curb."""
    step = StepTerrain(step_height=0.03, side="left")
    x = np.array([step.start + 0.3])
    assert wheel_envelope(step, x, R)[0] == pytest.approx(R, abs=1e-12)
    assert wheel_envelope(step, x, R, 0.2)[0] == pytest.approx(0.03 + R, abs=1e-9)
    near = np.array([step.start + step.edge_width - 0.03])  # the left wheel: on the corner
    assert wheel_contact(step, near, R)[0] == pytest.approx(0.0, abs=2 * R / 1000)
    assert wheel_contact(step, near, R, 0.2)[0] == pytest.approx(0.03, abs=2 * R / 1000)
    assert wheel_envelope(step, x, R, -0.2)[0] == pytest.approx(R, abs=1e-12)


def test_the_envelope_holds_behind_the_start_point_too():
    """Axle positions all behind x = 0 (a negative grid): a user's curb there has the
    envelope of the same curb ahead, at the same offsets."""
    edge = (0.0, 1.0, 1.01, 3.0)
    behind = SampledTerrain(x=tuple(e - 3.0 for e in edge), z=(0.0, 0.0, 0.03, 0.03))
    ahead = SampledTerrain(x=tuple(e + 1.0 for e in edge), z=(0.0, 0.0, 0.03, 0.03))
    offsets = np.linspace(-0.2, 0.2, 41)
    np.testing.assert_allclose(
        wheel_envelope(behind, -2.0 + offsets, R), wheel_envelope(ahead, 2.0 + offsets, R),
        atol=1e-9,
    )  # fmt: skip


def test_the_contact_moves_from_under_the_axle_to_the_curbs_corner_and_back():
    """A wheel rolling up to a 3 cm curb, 5000 axle positions (more than one chunk of
    the search): flat ground, contact under the axle (d = 0); within
    sqrt(r^2 - (r - h)^2) of the curb's top corner, the contact is the corner
    (d = x_corner - x); on the top, under the axle again. To the offsets' spacing."""
    step = StepTerrain(step_height=0.03, top_length=0.8)
    corner = step.start + step.edge_width
    reach = math.sqrt(R**2 - (R - 0.03) ** 2)
    x = np.linspace(step.start - 0.3, step.start + 0.5, 5000)
    contact = wheel_contact(step, x, R)
    spacing = 2 * R / 1000
    flat = x < corner - reach - 0.005
    on_corner = (x > corner - reach + 0.005) & (x < corner - 0.005)
    on_top = x > corner + 0.005
    assert flat.sum() > 2048 // 4 and on_corner.sum() > 100 and on_top.sum() > 2048
    np.testing.assert_allclose(contact[flat], 0.0, atol=spacing)
    np.testing.assert_allclose(contact[on_corner], corner - x[on_corner], atol=spacing)
    np.testing.assert_allclose(contact[on_top], 0.0, atol=spacing)
    # every one of 5000 positions against the corner, the chunks' edges among them
    against = np.linspace(corner - reach + 0.006, corner - 0.006, 5000)
    np.testing.assert_allclose(wheel_contact(step, against, R), corner - against, atol=spacing)
