"""Table I contact detection: the nine cases, band edges, debounce, noise."""

import math

import numpy as np
import pytest

from wbr_dyn import ParameterError
from wbr_dyn.estimation.contact_detection import (
    ABOVE,
    BELOW,
    EQUAL,
    ContactDetectionParameters,
    ContactDetector,
    classify,
    table_i_on_ground,
)

G = 9.81
RAW = ContactDetectionParameters(
    filter_cutoff=0.0, off_ground_confirm_time=0.0, touchdown_confirm_time=0.0
)
DT = 0.001

# The paper's bullet rules, written out case by case: (zdd, a_z) -> on the ground.
BULLET_RULES = [
    (G + 5.0, 5.0, False),  # zdd > g, a_z > 0: picked up
    (G + 5.0, -5.0, True),  # zdd > g, a_z < 0: "Required" (the status column's "off" is a slip)
    (G + 5.0, 0.0, False),  # zdd > g, a_z = 0: picked up, static posture
    (G - 5.0, 5.0, True),  # zdd < g, a_z > 0
    (G - 5.0, -5.0, False),  # zdd < g, a_z < 0: free fall
    (G - 5.0, 0.0, False),  # zdd < g, a_z = 0: free fall (a_z <= 0)
    (G, 5.0, False),  # placed on a platform
    (G, -5.0, False),  # passively supported
    (G, 0.0, True),  # standing or driving
]


@pytest.mark.parametrize(("zdd", "a_z", "on_ground"), BULLET_RULES)
def test_the_nine_cases_follow_the_bullet_rules(zdd, a_z, on_ground):
    assert table_i_on_ground(zdd, a_z, RAW) is on_ground
    detector = ContactDetector(RAW)
    assert detector.step(zdd, a_z, DT) is on_ground


def test_exactly_three_cases_are_on_the_ground():
    assert sum(case[2] for case in BULLET_RULES) == 3


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (G + 2.0, EQUAL),
        (G - 2.0, EQUAL),
        (G + 2.0 + 1e-9, ABOVE),
        (G - 2.0 - 1e-9, BELOW),
        (G, EQUAL),
    ],
)
def test_band_edges_count_as_equal(value, expected):
    assert classify(value, G, 2.0) == expected


def test_band_edge_decides_between_stance_and_platform():
    band = RAW.wheel_acceleration_band
    assert table_i_on_ground(G, band, RAW)
    assert not table_i_on_ground(G, band + 1e-6, RAW)


def test_the_default_head_band_is_standard_gravity_plus_or_minus_2():
    """With the defaults (g = 9.81 m/s^2, band 2 m/s^2) a still wheel is on the ground
    with the head's specific force just inside [7.81, 11.81] and off just outside."""
    defaults = ContactDetectionParameters()
    for edge in (9.81 - 2.0, 9.81 + 2.0):
        inward = 1e-6 if edge < 9.81 else -1e-6
        assert table_i_on_ground(edge + inward, 0.0, defaults)
        assert not table_i_on_ground(edge - inward, 0.0, defaults)


def test_off_ground_is_confirmed_after_the_confirm_time():
    params = ContactDetectionParameters(filter_cutoff=0.0, off_ground_confirm_time=0.010)
    detector = ContactDetector(params)
    states = [detector.step(G + 5.0, 5.0, DT) for _ in range(12)]
    assert states[:9] == [True] * 9  # raw "off" for 9 ms: still on the ground
    assert states[9:] == [False] * 3  # switched at the 10th sample
    assert not detector.raw_on_ground


def test_short_excursions_do_not_flip_the_decision():
    params = ContactDetectionParameters(filter_cutoff=0.0, off_ground_confirm_time=0.010)
    detector = ContactDetector(params)
    for _ in range(20):
        for _ in range(5):
            assert detector.step(G + 5.0, 5.0, DT)
        for _ in range(5):
            assert detector.step(G, 0.0, DT)


def test_touchdown_is_confirmed_after_its_own_time():
    params = ContactDetectionParameters(
        filter_cutoff=0.0, off_ground_confirm_time=0.0, touchdown_confirm_time=0.020
    )
    detector = ContactDetector(params)
    assert not detector.step(G - 5.0, 0.0, DT)
    states = [detector.step(G, 0.0, DT) for _ in range(21)]
    assert states[:19] == [False] * 19 and states[19:] == [True, True]


def test_noisy_stance_gives_no_false_off_ground_with_the_default_filter():
    rng = np.random.default_rng(0)
    samples = 10_000  # 10 s at 1 kHz
    zdd = G + rng.normal(0.0, 1.5, samples)
    a_z = rng.normal(0.0, 1.5, samples)
    filtered = ContactDetector()
    assert all(filtered.step(z, a, DT) for z, a in zip(zdd, a_z, strict=True))
    # The same noise through the raw rules flips to "off" many times.
    raw = ContactDetector(RAW)
    raw_states = [raw.step(z, a, DT) for z, a in zip(zdd, a_z, strict=True)]
    assert raw_states.count(False) > 0.3 * samples


def test_noisy_lift_is_detected_within_30_ms():
    rng = np.random.default_rng(1)
    detector = ContactDetector()
    for _ in range(500):
        assert detector.step(G + rng.normal(0, 1.0), rng.normal(0, 1.0), DT)
    steps = 1
    while detector.step(G + 6.0 + rng.normal(0, 1.0), rng.normal(0, 1.0), DT) and steps < 200:
        steps += 1
    assert steps * DT <= 0.030


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_samples_hold_the_decision(bad):
    detector = ContactDetector(RAW)
    assert detector.step(G, 0.0, DT)
    assert detector.step(bad, 0.0, DT) and detector.step(G, bad, DT)
    assert not detector.last_sample_valid
    assert not detector.step(G + 5.0, 5.0, DT)
    assert not detector.step(bad, bad, DT)
    assert detector.last_sample_valid is False


def test_reset_returns_to_the_ground():
    detector = ContactDetector(RAW)
    detector.step(G - 5.0, 0.0, DT)
    assert detector.raw_on_ground is False
    detector.step(math.nan, 0.0, DT)
    detector.reset()
    assert detector.on_ground is True and detector.raw_on_ground is True
    assert detector.last_sample_valid is True
    assert detector.on_ground and detector.step(G, 0.0, DT)


def test_a_finite_sample_after_a_non_finite_one_is_valid_again():
    detector = ContactDetector(RAW)
    detector.step(math.nan, 0.0, DT)
    assert detector.last_sample_valid is False
    detector.step(G, 0.0, DT)
    assert detector.last_sample_valid is True


@pytest.mark.parametrize(
    "field",
    [
        "head_acceleration_band",
        "wheel_acceleration_band",
        "filter_cutoff",
        "off_ground_confirm_time",
        "gravity",
    ],
)
def test_bad_parameters_are_rejected(field):
    with pytest.raises(ParameterError, match=field):
        ContactDetectionParameters(**{field: -1.0})
    with pytest.raises(ParameterError, match=field):
        ContactDetectionParameters(**{field: math.nan})
