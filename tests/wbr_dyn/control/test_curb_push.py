"""The balance's push through an obstacle (``curb_push``), on hand-made inputs."""

import math

import numpy as np
import pytest

from wbr_dyn.control.curb_push import (
    REFUSALS,
    CurbPush,
    PushParameters,
    blocked_gains,
    blocked_torque,
)
from wbr_dyn.exceptions import ParameterError

DT = 0.001  # [s]
GRAVITY_TORQUE = 30.0  # M g l [N m]


def _push(**fields):
    # W r mu / sqrt(1 + mu^2) = 100 x 0.1 x 0.6 = 6 N m with mu = 0.75
    params = PushParameters(**{"enabled": True, "friction": 0.75, **fields})
    return CurbPush(params, weight=100.0, wheel_radius=0.1)


def _run(push, seconds, held=True, direction=1.0):
    # the model's robot: held still, the wheels apply tau_p at the lean theta_p
    out = (0.0, 0.0)
    for _ in range(round(seconds / DT)):
        out = push.step(held, direction, GRAVITY_TORQUE, out, 0.0, DT)
    return out


def _run_heavier(push, seconds, gravity_torque, applied=(0.0, 0.0)):
    # a robot whose M' g l is not the model's: held still at the lean the PD settles to,
    # M' g l sin(theta) = tau_p + k (theta - theta_p), the wheels apply M' g l sin(theta)
    k, _ = blocked_gains(GRAVITY_TORQUE, 0.64, 8.0, 0.7)
    torque = push.torque
    for _ in range(round(seconds / DT)):
        torque, lean_p = push.step(True, 1.0, GRAVITY_TORQUE, applied, 0.0, DT)
        lean = lean_p
        for _ in range(50):  # Newton on M' g l sin(theta) - tau_p - k (theta - theta_p)
            residual = gravity_torque * math.sin(lean) - torque - k * (lean - lean_p)
            lean -= residual / (gravity_torque * math.cos(lean) - k)
        applied = (gravity_torque * math.sin(lean), lean)
    return torque, applied


def test_held_only_past_the_threshold_against_the_command_and_stopped():
    assert _push(threshold=0.05).held(-0.06, 0.0, 1.0)
    assert not _push(threshold=0.05).held(-0.04, 0.0, 1.0)
    assert not _push(threshold=0.05).held(-0.06, 0.0, 0.0)  # no command: nothing to push for
    assert _push(threshold=0.05).held(0.06, 0.0, -1.0)  # reversing, held back from behind
    assert not _push(threshold=0.05).held(0.06, 0.0, 1.0)  # ahead of the reference
    # lagging but rolling (a ramp): not held
    assert not _push(threshold=0.05, stopped_speed=0.05).held(-0.06, 0.06, 1.0)
    assert _push(threshold=0.05, stopped_speed=0.05).held(-0.06, 0.04, 1.0)
    off = CurbPush(PushParameters(enabled=False), 100.0, 0.1)
    assert not off.held(-1.0, 0.0, 1.0)


def test_held_until_half_the_threshold_is_made_up():
    push = _push(threshold=0.05)
    assert push.held(-0.06, 0.0, 1.0)
    assert push.held(-0.03, 0.3, 1.0)  # climbing: still held, whatever the speed
    assert not push.held(-0.02, 0.3, 1.0)  # 2.5 cm made up: free
    assert not push.held(-0.03, 0.3, 1.0)
    rolled = _push(threshold=0.05, stopped_speed=0.05)
    assert rolled.held(-0.06, 0.0, 1.0)
    assert not rolled.held(-0.06, -0.06, 1.0)  # rolling back off the obstacle: free


def test_push_ramps_at_its_rate_with_the_lean_that_holds_it():
    torque, lean = _run(_push(rate=5.0, max_torque=100.0, friction=10.0), 1.0)
    assert torque == pytest.approx(5.0)
    assert lean == pytest.approx(math.asin(5.0 / GRAVITY_TORQUE))


def test_clamp_is_the_least_of_motors_lean_and_friction():
    assert _push(max_torque=16.0, max_lean=0.5).limit(GRAVITY_TORQUE) == pytest.approx(
        (6.0, "friction")
    )
    assert _push(max_torque=4.0).limit(GRAVITY_TORQUE) == (4.0, "torque")
    lean = math.asin(0.1)  # 30 N m x 0.1 = 3 N m
    assert _push(max_lean=lean).limit(GRAVITY_TORQUE) == pytest.approx((3.0, "lean"))


def test_push_refuses_after_give_up_time_at_its_limit():
    # rate 10 N m/s to the 6 N m friction clamp: within 90% of it from 0.54 s, refused
    # 1.5 s later
    push = _push(rate=10.0, give_up_time=1.5)
    torque, _ = _run(push, 2.0)
    assert torque == pytest.approx(6.0)
    assert push.refused == ""
    _run(push, 0.1)
    assert push.refused == "friction"
    assert REFUSALS[push.refused] == 3.0
    before = push.torque
    assert 0.0 < before < 6.0  # decaying since the refusal
    torque, _ = _run(push, 0.5)  # refused: it decays, however held
    assert torque == pytest.approx(before * (1.0 - DT / 0.5) ** 500, rel=1e-9)
    _run(push, DT, direction=0.0)  # the operator stops: the refusal is lifted
    assert push.refused == ""


def test_push_decays_once_free():
    push = _push(rate=10.0, decay_time=0.5)
    _run(push, 0.3)
    torque, _ = _run(push, 0.5, held=False)
    assert torque == pytest.approx(3.0 * (1.0 - DT / 0.5) ** 500, rel=1e-9)


def test_slip_refuses_only_while_pushing_past_the_slip_speed_for_the_slip_time():
    push = _push(slip_speed=1.0, slip_time=0.02)
    assert not push.slipped(2.0, 1.0, 0.05)  # no push yet
    _run(push, 0.1)
    assert not push.slipped(0.9, 1.0, 0.05)
    assert not push.slipped(-2.0, 1.0, 0.05)  # behind the command: no spin forward
    assert not push.slipped(1.1, 1.0, 0.015)  # a bounce
    assert not push.slipped(0.5, 1.0, 0.015)  # over: the time starts again
    assert not push.slipped(1.1, 1.0, 0.015)
    assert push.slipped(1.1, 1.0, 0.01)  # 25 ms past the slip speed
    assert push.refused == "friction"


@pytest.mark.parametrize("lean", [0.0, 0.5 * math.pi, 2.0])
def test_a_max_lean_outside_its_open_interval_is_refused(lean):
    with pytest.raises(ParameterError, match=r"max_lean must be in \(0, pi/2\) rad"):
        PushParameters(max_lean=lean)
    assert PushParameters(max_lean=0.5 * math.pi - 1e-9).max_lean < 0.5 * math.pi


def test_parameters_are_validated():
    with pytest.raises(ParameterError, match="enabled"):
        PushParameters(enabled=1)
    with pytest.raises(ParameterError, match="threshold"):
        PushParameters(threshold=0.0)
    with pytest.raises(ParameterError, match="lag_threshold"):
        PushParameters(lag_threshold=-0.1)


def test_blocked_gains_place_the_held_pendulums_mode():
    # I thetadd = M g l theta - tau with tau = k theta + d thetad (tau_p = theta_p = 0):
    # I s^2 + d s + (k - M g l) = 0 must have its roots at w (-zeta +- j sqrt(1 - zeta^2))
    gravity_torque, inertia, frequency, zeta = 30.0, 0.64, 8.0, 0.7
    k, d = blocked_gains(gravity_torque, inertia, frequency, zeta)
    roots = np.roots([inertia, d, k - gravity_torque])
    assert np.abs(roots) == pytest.approx([frequency, frequency])
    assert -roots.real / np.abs(roots) == pytest.approx([zeta, zeta])
    assert blocked_torque(5.0, 0.1, 0.1, 0.0, (k, d)) == pytest.approx(5.0)  # on the lean


def test_blocked_after_a_refusal_until_the_push_has_decayed():
    push = _push(rate=10.0)
    assert push.held(-0.06, 0.0, 1.0) and push.blocked
    _run(push, 0.5)
    push.refused = "lean"
    assert not push.held(-0.06, 0.0, 1.0)  # refused: no longer held
    assert push.blocked  # but the lean is still being let down
    _run(push, 5.0)  # decayed below 0.05 s of its rate
    assert not push.blocked


def test_wheels_that_roll_after_a_refusal_are_not_blocked():
    """The lean's hold reads no wheel speed: past a refusal, wheels rolling faster than
    stopped_speed (the robot got over after all) go back to the LQR, which stops them."""
    push = _push(rate=10.0, stopped_speed=0.05)
    assert push.held(-0.06, 0.0, 1.0)
    _run(push, 0.5)
    push.refused = "friction"
    push.held(-0.06, 0.04, 1.0)  # refused, the wheels still all but stopped
    assert push.blocked
    push.held(-0.06, 0.06, 1.0)  # refused, rolling on
    assert not push.blocked
    push.held(-0.06, -0.06, 1.0)  # rolling back off the obstacle
    assert not push.blocked


def test_a_heavier_robot_stops_the_push_at_the_applied_torque_limit():
    """With M' g l 30% over the model's, the wheels apply more than tau_p; the push stops
    growing where the applied torque reaches the friction torque (6 N m), not tau_p."""
    push = _push(rate=10.0, max_torque=100.0, give_up_time=100.0)
    torque, (applied, _) = _run_heavier(push, 3.0, 1.3 * GRAVITY_TORQUE)
    assert applied == pytest.approx(6.0, abs=0.02)
    assert torque == pytest.approx(6.0 / 1.666, rel=0.02)  # tau_p: 1/1.67 of what is applied
    assert push.applied_limit() == pytest.approx((6.0, "friction"))


def test_a_heavier_robot_at_the_applied_limit_refuses_after_give_up_time():
    push = _push(rate=10.0, max_torque=100.0, give_up_time=1.0)
    # Held still, linearised: 39 theta = tau_p + 70.96 (theta - tau_p / 30), so the wheels
    # apply 39 theta = 1.67 tau_p, 90% of 6 N m at tau_p = 3.24 N m, after 0.324 s.
    _, applied = _run_heavier(push, 1.3, 1.3 * GRAVITY_TORQUE)
    assert push.refused == ""  # 0.976 s at the limit
    _run_heavier(push, 0.05, 1.3 * GRAVITY_TORQUE, applied)
    assert push.refused == "friction"


def test_the_measured_lean_stops_the_push_at_max_lean():
    push = _push(rate=10.0, max_torque=100.0, friction=10.0, max_lean=0.3, give_up_time=0.5)
    torque, _ = push.step(True, 1.0, GRAVITY_TORQUE, (0.0, 0.31), 0.0, DT)
    assert torque == 0.0  # leaning past max_lean: no growth
    torque, _ = push.step(True, 1.0, GRAVITY_TORQUE, (0.0, 0.29), 0.0, DT)
    assert torque == pytest.approx(10.0 * DT)
    for _ in range(round(0.5 / DT)):
        push.step(True, 1.0, GRAVITY_TORQUE, (0.0, 0.28), 0.0, DT)  # 93% of max_lean
    assert push.refused == "lean"


def test_the_applied_torque_limit_is_the_least_of_motors_and_friction():
    assert _push(max_torque=4.0).applied_limit() == (4.0, "torque")
    assert _push(max_torque=16.0).applied_limit() == pytest.approx((6.0, "friction"))


def _free(push, seconds, resistance, direction=1.0):
    torque = push.torque
    for _ in range(round(seconds / DT)):
        torque, _ = push.step(False, direction, GRAVITY_TORQUE, (0.0, 0.0), resistance, DT)
    return torque


def test_standing_still_far_from_the_reference_is_on_pace():
    """0.3 m from its reference (past lag_threshold) at the speed commanded, 0: not
    moving away from it, so on pace, either side."""
    push = _push(lag_threshold=0.25)
    assert push.off_pace(0.3, 0.0, 0.0) == 0.0
    assert push.off_pace(-0.3, 0.0, 0.0) == 0.0
    assert push.off_pace(-0.3, 0.2, 0.2) == 0.0  # at the command's pace


def test_off_pace_past_the_lag_threshold_and_moving_away_from_the_reference():
    push = _push(lag_threshold=0.25)
    assert push.off_pace(-0.26, 0.1, 0.5) == 1.0  # behind and slower: up a ramp
    assert push.off_pace(-0.24, 0.1, 0.5) == 0.0  # within the threshold
    assert push.off_pace(-0.26, 0.6, 0.5) == 0.0  # behind but catching up
    assert push.off_pace(0.26, 0.6, 0.5) == -1.0  # ahead and faster: down a ramp
    assert push.off_pace(0.26, 0.4, 0.5) == 0.0  # ahead, falling back
    assert push.off_pace(0.26, -0.1, -0.5) == -1.0  # reversing, behind and slower
    assert push.pace == -1.0
    push.refused = "torque"
    assert push.off_pace(-0.26, 0.1, 0.5) == 0.0  # refused: the robot stops
    off = CurbPush(PushParameters(enabled=False, lag_threshold=0.25), 100.0, 0.1)
    assert off.off_pace(-0.26, 0.1, 0.5) == 0.0


def test_off_pace_the_push_rises_at_its_rate_to_the_resistance_and_no_further():
    push = _push(rate=10.0, lag_threshold=0.25)
    push.off_pace(-0.3, 0.1, 0.5)
    assert _free(push, 0.2, resistance=3.0) == pytest.approx(2.0, rel=1e-9)  # 10 N m/s
    assert _free(push, 0.5, resistance=3.0) == 3.0  # at the resistance, held there
    # the resistance falls to 1 N m: down to it with decay_time (0.5 s)
    assert _free(push, 0.4, resistance=1.0) == pytest.approx(
        1.0 + 2.0 * (1.0 - DT / 0.5) ** 400, rel=1e-9
    )


def test_off_pace_a_resistance_the_wrong_way_is_not_followed():
    """Behind on a ramp, a resistance that pulls forward (-2 N m) asks for nothing: the
    push stays at zero; ahead down a ramp, the push follows a negative one."""
    push = _push(rate=10.0, lag_threshold=0.25)
    push.off_pace(-0.3, 0.1, 0.5)
    assert _free(push, 0.5, resistance=-2.0) == 0.0
    push.off_pace(0.3, 0.7, 0.5)
    assert _free(push, 0.5, resistance=-2.0) == pytest.approx(-2.0)


def test_a_free_push_decays_to_the_resistance_never_below_nor_above():
    """Free (not held, on pace): tau_p -> floor + (tau_p - floor) (1 - dt / 0.5)^n with the
    floor the resistance within [0, tau_p]."""
    push = _push(rate=10.0, decay_time=0.5)
    _run(push, 0.3)  # 3 N m
    assert _free(push, 1.0, resistance=2.0) == pytest.approx(
        2.0 + 1.0 * (1.0 - DT / 0.5) ** 1000, rel=1e-9
    )
    assert _free(push, 1.0, resistance=5.0) == pytest.approx(
        2.0 + 1.0 * (1.0 - DT / 0.5) ** 1000, rel=1e-9
    )  # more resistance than push: the free push does not grow


def test_a_free_push_backwards_decays_to_the_resistance_the_same_way():
    """Driving backwards the push and the ground's resistance are negative: a -3 N m
    push decays to a -2 N m resistance, and one pulling the other way (+2 N m) lets it
    decay fully, as forwards."""
    push = _push(rate=10.0, decay_time=0.5)
    _run(push, 0.3, direction=-1.0)  # -3 N m
    assert push.torque == pytest.approx(-3.0, rel=1e-9)
    assert _free(push, 1.0, resistance=-2.0, direction=-1.0) == pytest.approx(
        -2.0 - 1.0 * (1.0 - DT / 0.5) ** 1000, rel=1e-9
    )
    push = _push(rate=10.0, decay_time=0.5)
    _run(push, 0.3, direction=-1.0)
    assert _free(push, 0.5, resistance=2.0, direction=-1.0) == pytest.approx(
        -3.0 * (1.0 - DT / 0.5) ** 500, rel=1e-9
    )


def test_a_free_push_meeting_a_resistance_that_pulls_forward_decays_fully():
    push = _push(rate=10.0, decay_time=0.5)
    _run(push, 0.3)  # 3 N m
    assert _free(push, 0.5, resistance=-2.0) == pytest.approx(
        3.0 * (1.0 - DT / 0.5) ** 500, rel=1e-9
    )


def test_a_refused_push_decays_to_zero_whatever_the_resistance():
    push = _push(rate=10.0, decay_time=0.5)
    _run(push, 0.3)
    push.refused = "torque"
    assert _free(push, 0.5, resistance=2.0) == pytest.approx(
        3.0 * (1.0 - DT / 0.5) ** 500, rel=1e-9
    )


def test_a_resistance_near_the_push_limit_is_not_held_on_to():
    """The clamp is 6 N m (friction): a resistance of 5.5 N m is past 90% of it, a face too
    steep to hold for long, and counts as none; 5.3 N m is held."""
    push = _push(rate=10.0, decay_time=0.5)
    _run(push, 0.6)  # 6 N m, at the clamp
    assert _free(push, 0.5, resistance=5.5) == pytest.approx(
        6.0 * (1.0 - DT / 0.5) ** 500, rel=1e-9
    )
    held_on = _push(rate=10.0, decay_time=0.5, lag_threshold=0.25)
    held_on.off_pace(-0.3, 0.1, 0.5)
    assert _free(held_on, 1.0, resistance=5.3) == pytest.approx(5.3)
    assert _free(held_on, 1.0, resistance=5.5) == pytest.approx(
        5.3 * (1.0 - DT / 0.5) ** 1000, rel=1e-9
    )


def test_the_blocked_torque_by_hand():
    """tau = tau_p + k (theta - theta_p) + d thetad: 1 + 10 x (0.2 - 0.1) + 2 x 0.3 = 2.6 N m,
    and each term's sign turned over on its own."""
    assert blocked_torque(1.0, 0.1, 0.2, 0.3, (10.0, 2.0)) == pytest.approx(2.6, abs=1e-12)
    assert blocked_torque(1.0, 0.1, 0.0, -0.3, (10.0, 2.0)) == pytest.approx(-0.6, abs=1e-12)


def test_a_light_robots_push_below_1_n_m_grows_and_holds_without_refusing():
    """W r mu / sqrt(1 + mu^2) = 5 x 0.05 x 0.6 = 0.15 N m of friction: the push grows at
    its rate to that clamp (reached after 1.5 s at 0.1 N m/s), and 2 s in, within
    AT_LIMIT_SHARE of it for less than give_up_time, has not refused."""
    params = PushParameters(friction=0.75, rate=0.1, give_up_time=1.5)
    push = CurbPush(params, weight=5.0, wheel_radius=0.05)
    assert push.applied_limit() == (pytest.approx(0.15), "friction")
    torque, _ = push.step(True, 1.0, GRAVITY_TORQUE, (0.0, 0.0), 0.0, DT)
    assert torque == pytest.approx(0.1 * DT, rel=1e-12)
    for _ in range(1400):
        torque, _ = push.step(True, 1.0, GRAVITY_TORQUE, (torque, 0.0), 0.0, DT)
    assert torque == pytest.approx(0.1 * 1.401, rel=1e-9)
    for _ in range(600):
        torque, _ = push.step(True, 1.0, GRAVITY_TORQUE, (0.0, 0.0), 0.0, DT)
    assert torque == pytest.approx(0.15, rel=1e-9) and not push.refused


def test_a_push_reset_mid_slip_has_forgotten_the_slip():
    """15 ms of a 20 ms slip time, then reset: a new push's slip starts its time again
    (refused 25 ms into it, not at once)."""
    push = _push(slip_speed=1.0, slip_time=0.02)
    _run(push, 0.1)
    assert not push.slipped(1.1, 1.0, 0.015)
    push.reset()
    assert (push.torque, push.refused, push.holding, push.pace) == (0.0, "", False, 0.0)
    _run(push, 0.1)
    assert not push.slipped(1.1, 1.0, 0.015)
    assert push.slipped(1.1, 1.0, 0.01)


def test_a_free_push_below_1_n_m_decays_to_the_resistance():
    """A 0.6 N m push, free, meets a 0.4 N m resistance: it decays to it as a larger one
    does, 0.4 + 0.2 (1 - dt / 0.5)^n."""
    push = _push(rate=10.0, decay_time=0.5)
    _run(push, 0.06)
    assert push.torque == pytest.approx(0.6, rel=1e-9)
    assert _free(push, 1.0, resistance=0.4) == pytest.approx(
        0.4 + 0.2 * (1.0 - DT / 0.5) ** 1000, rel=1e-9
    )
