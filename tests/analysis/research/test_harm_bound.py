"""The do-no-harm rule's limit against scipy's solver and hand-derived one-tap cases."""

import numpy as np
import pytest
from click.testing import CliRunner
from scipy import optimize

from analysis.research.harm_bound import harm_bound
from analysis.research.harm_held_out import KEYS, held_out_ratios, held_out_schedules
from analysis.research.harm_system import HarmSystem
from analysis.research.quadratic_program import Quadratic, constrained_minimum
from sim.cli import main
from wbr_dyn.exceptions import ParameterError


def _random_quadratic(rng, size: int) -> Quadratic:
    a = rng.normal(size=(3 * size, size))
    target = rng.normal(size=3 * size)
    return Quadratic(a.T @ a, a.T @ target, float(target @ target))


def test_the_constrained_minimum_is_scipys_and_its_dual_bounds_it_from_below():
    """A random convex problem (5 taps, 3 constraints, the origin well inside them): the
    value equals SLSQP's, every constraint holds, the dual's value is below and close."""
    rng = np.random.default_rng(3)
    objective = _random_quadratic(rng, 5)
    constraints = [_random_quadratic(rng, 5) for _ in range(3)]
    cap = 1.2 * max(q(np.zeros(5)) for q in constraints)
    taps, value, lower = constrained_minimum(objective, constraints, cap, np.zeros(5))
    reference = optimize.minimize(
        objective,
        np.zeros(5),
        method="SLSQP",
        constraints=[{"type": "ineq", "fun": lambda h, q=q: cap - q(h)} for q in constraints],
        options={"ftol": 1e-14, "maxiter": 500},
    )
    assert reference.success
    assert value == pytest.approx(reference.fun, rel=1e-5)
    assert max(q(taps) for q in constraints) <= cap
    assert lower <= value + 1e-9
    assert lower == pytest.approx(value, rel=1e-5)


def test_with_many_caps_some_binding_the_minimum_is_scipys():
    """8 taps, 40 caps, the cap at the 90th percentile of the caps' values at the unconstrained
    minimiser: some bind. Against SLSQP on every cap at once."""
    rng = np.random.default_rng(5)
    objective = _random_quadratic(rng, 8)
    constraints = [_random_quadratic(rng, 8) for _ in range(40)]
    free = np.linalg.solve(objective.gram, objective.linear)
    start = np.zeros(8)
    cap = max(np.quantile([q(free) for q in constraints], 0.9), max(q(start) for q in constraints))
    taps, value, lower = constrained_minimum(objective, constraints, cap, start)

    def gradient(q, h):
        return 2.0 * (q.gram @ h - q.linear)

    reference = optimize.minimize(
        objective,
        start,
        jac=lambda h: gradient(objective, h),
        method="SLSQP",
        constraints=[
            {
                "type": "ineq",
                "fun": lambda h, q=q: cap - q(h),
                "jac": lambda h, q=q: -gradient(q, h),
            }
            for q in constraints
        ],
        options={"ftol": 1e-12, "maxiter": 1000},
    )
    assert reference.success, reference.message
    assert sum(q(reference.x) > cap - 1e-6 * cap for q in constraints) >= 1  # some bind
    assert max(q(taps) for q in constraints) <= cap
    assert value == pytest.approx(reference.fun, rel=1e-6)
    assert lower <= value + 1e-9 and lower == pytest.approx(value, rel=1e-6)


def test_a_singular_objective_with_slack_constraints_reaches_its_minimum_hand_derived():
    """min (h_1 - 1)^2 subject to (h_2 - 5)^2 <= 1, from (0, 5): the minimum is 0 at h_1 = 1
    with any h_2 in [4, 6]. The dual's maximum is at mu = 0, where the inner minimiser
    (the least-norm one, h_2 = 0) breaks the constraint; moved towards the start it
    would stop at (0.2, 4), value 0.64."""
    objective = Quadratic(np.diag([1.0, 0.0]), np.array([1.0, 0.0]), 1.0)
    constraint = Quadratic(np.diag([0.0, 1.0]), np.array([0.0, 5.0]), 25.0)
    taps, value, lower = constrained_minimum(objective, [constraint], 1.0, np.array([0.0, 5.0]))
    assert value == pytest.approx(0.0, abs=1e-8)
    assert taps[0] == pytest.approx(1.0, abs=1e-4) and 4.0 - 1e-6 <= taps[1] <= 6.0
    assert constraint(taps) <= 1.0 and lower <= value + 1e-12


def _one_tap(scale: float, target: float, denominator: float) -> Quadratic:
    """(h - target)^2 scale^2 / denominator^2: the squared ratio of a cell whose signal
    has RMS ``scale`` and whose reference is ``target`` times it."""
    weight = (scale / denominator) ** 2
    return Quadratic(np.array([[weight]]), np.array([weight * target]), weight * target**2)


def test_one_tap_cells_where_a_stiff_cell_forbids_the_soft_cells_gain_hand_derived():
    """Cell A wants half its path (v_A = |1 - 2 h|, rigid 1; its z is free); cell B's
    reference is its path and its baseline error tiny, so z_B = |1 - h| / eps' with
    1.1 eps' = eps = 0.05: h >= 0.95. Each cell's limit and the no-harm filter are
    then h = 0.95: v_A = 0.9, above 0.75 (A cannot be 25% better), and
    v_B = 0.05 / 0.5 = 0.1 for B, whose velocity wants h = 1 at a denominator of 0.5.
    In families of their own, A gets the filter it wants."""
    epsilon = 0.05
    free = Quadratic(np.array([[1e-6]]), np.array([0.0]), 0.0)
    cell_a = HarmSystem("a", "soft", 0.5, 1.0, 1.0, free, _one_tap(1.0, 0.5, 0.5))
    cell_b = HarmSystem(
        "b", "stiff", 0.5, 1.0, 1.0, _one_tap(1.0, 1.0, epsilon / 1.1), _one_tap(1.0, 1.0, 0.5)
    )
    cells, summary = harm_bound([cell_a, cell_b])
    a, b = cells
    assert a.rigid_v_z == pytest.approx(1.0)
    assert a.limit_v_z == pytest.approx(1.0 - 2.0 * epsilon, rel=1e-4)
    assert a.reached_v_z == pytest.approx(a.limit_v_z, rel=1e-4)
    assert a.reached_v_z >= a.limit_v_z - 1e-9  # from above and below, to round-off
    assert b.reached_v_z == pytest.approx(0.0, abs=1e-4)  # B alone wants h = 1
    assert a.filter_v_z == pytest.approx(1.0 - 2.0 * epsilon, rel=1e-4)
    assert b.filter_z == pytest.approx(1.1, rel=1e-4) and b.filter_z <= 1.1
    assert b.filter_v_z == pytest.approx(2.0 * epsilon, rel=1e-3)
    assert summary.cells_limited == 1 and summary.cells_reached == 1
    assert summary.filter_better == 0.5
    # Scheduled by family: A's own filter is h = 0.5; B's own (h = 1) makes no more of
    # its cells better than the envelope's, which B keeps.
    assert a.scheduled_v_z == pytest.approx(0.0, abs=1e-4)
    assert b.scheduled_v_z == pytest.approx(b.filter_v_z) and b.scheduled_z <= 1.1
    assert summary.scheduled_better == 1.0 and summary.scheduled_harmless == 1.0
    # Each is alone in its family: nothing to fit a held-out filter on.
    assert np.isnan(a.held_out_v_z)
    assert all(s.cells == 0 and np.isnan(s.better) for s in summary.held_out)
    mean = 0.5 * ((1.0 - 2.0 * epsilon) ** 2 + (2.0 * epsilon) ** 2)
    assert summary.mean_v_z_squared_upper == pytest.approx(mean, rel=1e-4)
    assert summary.mean_v_z_squared_lower <= summary.mean_v_z_squared_upper


def test_one_tap_cells_without_conflict_are_all_better_hand_derived():
    """Both cells want h = 0.5 and allow it (their z ratio there is 0.5 / 1 * 1 = 0.5):
    the no-harm filter is h = 0.5, v_z 0 in both, z 0.5 in both; so is the one fitted
    on the other cell of the family alone."""
    cells_in = [
        HarmSystem(name, "sine", 1.0, 1.0, 1.0, _one_tap(1.0, 0.0, 1.0), _one_tap(1.0, 0.5, 1.0))
        for name in ("x", "y")
    ]
    cells, summary = harm_bound(cells_in)
    for cell in cells:
        assert cell.filter_v_z == pytest.approx(0.0, abs=1e-4)
        assert cell.filter_z == pytest.approx(0.5, rel=1e-4)
        assert cell.rigid_z == pytest.approx(1.0) and cell.rigid_v_z == pytest.approx(0.5)
        assert cell.held_out_v_z == pytest.approx(0.0, abs=1e-4)
        assert cell.held_out_z == pytest.approx(0.5, rel=1e-4)
    assert summary.filter_better == 1.0 and summary.rigid_better == 1.0
    assert summary.cells_limited == 0 and summary.cells_reached == 2
    family = [s for s in summary.held_out if s.key == "family"]
    assert all(s.better == 1.0 and s.harmless == 1.0 and s.cells == 2 for s in family)


def test_rigid_legs_outside_the_margin_are_refused():
    """A cell whose rigid legs are 20% worse than its baseline leaves no feasible start."""
    cell = HarmSystem("c", "curb", 1.0, 1.0, 1.0, _one_tap(1.0, 0.0, 1.0 / 1.2), _one_tap(1, 0, 1))
    with pytest.raises(ParameterError, match="rigid legs"):
        harm_bound([cell])


def test_the_command_answers_a_folder_without_a_study_in_one_line(tmp_path):
    result = CliRunner().invoke(main, ["research", "harm-bound", str(tmp_path)])
    assert result.exit_code != 0
    assert "no study table" in result.output


def test_held_out_schedules_of_three_one_tap_cells_hand_derived():
    """x and y (speed 0.5) want h = 0.5 (v = |h - 0.5|) and allow it (z = |h|); w (speed 1)
    wants h = 1 and its z = |1 - h| / eps' (1.1 eps' = 0.05) forbids h < 0.95. By family,
    x's filter is fitted on y and w: h = 0.95, so z_x = 0.95, v_x = 0.45; w's on x and y:
    h = 0.5, z_w = 11, harmful. By family and speed, x's is y's own h = 0.5 and w has no
    other cell. The rigid legs' worst z is 1 (x and y): capped there, w forbids
    h < 1 - eps', and v_x = 0.5 - eps' = 0.4545."""
    stiff = 0.05 / 1.1
    systems = [
        HarmSystem(name, "f", 0.5, 1.0, 1.0, _one_tap(1.0, 0.0, 1.0), _one_tap(1.0, 0.5, 1.0))
        for name in ("x", "y")
    ]
    systems.append(
        HarmSystem("w", "f", 1.0, 1.0, 1.0, _one_tap(1.0, 1.0, stiff), _one_tap(1.0, 1.0, 1.0))
    )
    rigid = np.ones(1)
    family = held_out_ratios(systems, KEYS["family"], 1.1, rigid)
    assert family[0] == pytest.approx((0.95, 0.45), rel=1e-4)
    assert family[2][0] == pytest.approx(0.5 / stiff, rel=1e-4)
    schedules = {(s.key, round(s.cap, 6)): s for s in held_out_schedules(systems, rigid, family)}
    by_family = schedules["family", 1.1]
    assert (by_family.cells, by_family.better) == (3, 1.0)
    assert by_family.harmless == pytest.approx(2.0 / 3.0)
    by_speed = schedules["family and speed", 1.1]
    assert (by_speed.cells, by_speed.harmless, by_speed.better) == (2, 1.0, 1.0)
    tight = held_out_ratios(systems, KEYS["family"], 1.0, rigid)
    assert tight[0][1] == pytest.approx(1.0 - stiff - 0.5, rel=1e-4)
    assert ("family", 1.0) in schedules
