"""The W-SDIP model against scipy, its limits, and the real components."""

import numpy as np
import pytest
from point_mass import head_gain
from scipy import signal

from wbr_dyn import ParameterError
from wbr_dyn.control.admittance import AdmittanceParameters
from wbr_dyn.control.head_stabilizer import (
    HeadStabilizer,
    HeadStabilizerParameters,
)
from wbr_dyn.estimation.contact_detection import ContactDetectionParameters
from wbr_dyn.model.wsdip import WsdipModel, second_order_mode

FREQUENCIES = np.logspace(-1, 2, 40)  # [Hz]
ADMITTANCE = AdmittanceParameters()
MODEL = WsdipModel(15.4, 6000.0, 400.0, 15.4, ADMITTANCE, 11.9)


# scipy converts each single-input system to a transfer function whose
# leading numerator coefficients are zero, and warns about it.
@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")
def test_transfer_function_matches_the_state_space_in_scipy():
    """The closed-form Z_h / Z_g against scipy's response of the state space, one
    input column at a time: z_g and zd_g enter as [1, s] Z_g."""
    a, b, c, d = MODEL.state_space()
    assert (a.shape, b.shape, c.shape, d.shape) == ((4, 4), (4, 2), (1, 4), (1, 2))
    assert not np.any(d)  # no direct feedthrough: a strictly proper response
    w = 2 * np.pi * FREQUENCIES
    _, height = signal.freqresp(signal.StateSpace(a, b[:, [0]], c, d[:, [0]]), w)
    _, rate = signal.freqresp(signal.StateSpace(a, b[:, [1]], c, d[:, [1]]), w)
    np.testing.assert_allclose(
        MODEL.frequency_response(FREQUENCIES), height + 1j * w * rate, rtol=1e-9
    )


def test_baseline_is_a_spring_damper_on_the_terrain():
    baseline = WsdipModel(15.4, 6000.0, 400.0)
    _, expected = signal.freqs([400.0, 6000.0], [15.4, 400.0, 6000.0], 2 * np.pi * FREQUENCIES)
    np.testing.assert_allclose(baseline.frequency_response(FREQUENCIES), expected, rtol=1e-9)
    omega, zeta = second_order_mode(15.4, 6000.0, 400.0)
    assert baseline.modes()[0] == pytest.approx((omega, zeta), rel=1e-9)


def test_no_acceleration_feedback_gives_the_baseline():
    """m_e = m: F_z vanishes by Newton's law and the admittance does nothing."""
    neutral = WsdipModel(15.4, 6000.0, 400.0, 15.4, ADMITTANCE, estimator_mass=15.4)
    assert neutral.acceleration_feedback == 0.0
    baseline = WsdipModel(15.4, 6000.0, 400.0)
    np.testing.assert_allclose(
        neutral.frequency_response(FREQUENCIES), baseline.frequency_response(FREQUENCIES), rtol=1e-9
    )


def test_unit_gain_at_low_frequency_and_attenuation_at_high():
    response = np.abs(MODEL.frequency_response(np.array([1e-3, 30.0])))
    baseline = np.abs(WsdipModel(15.4, 6000.0, 400.0).frequency_response(np.array([30.0])))
    assert response[0] == pytest.approx(1.0, abs=1e-4)
    assert response[1] < baseline[0]


def test_stiff_height_loop_gives_the_virtual_mass_filter():
    """With a stiff leg, Z_h/Z_g -> A / (A + c s^2): a virtual suspension mass c."""
    stiff = WsdipModel(15.4, 1e9, 2e5, 15.4, ADMITTANCE, 11.9)
    s = 2j * np.pi * FREQUENCIES[:25]
    a = ADMITTANCE.inertia * s**2 + ADMITTANCE.damping * s + ADMITTANCE.stiffness
    expected = a / (a + stiff.acceleration_feedback * s**2)
    np.testing.assert_allclose(stiff.frequency_response(FREQUENCIES[:25]), expected, rtol=1e-3)


def _pipeline_parameters(robot):
    """Defaults, with contact detection that cannot leave the ground.

    The W-SDIP describes the loop on the ground; here the head's 1-3 g swings
    would trip Table I's bands and reset the admittance.
    """
    wide = ContactDetectionParameters(head_acceleration_band=1e3, wheel_acceleration_band=1e3)
    return HeadStabilizerParameters.for_robot(robot, contact=wide, start_delay=0.0)


@pytest.mark.parametrize("frequency", [0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0])
def test_real_components_follow_the_wsdip_prediction_within_1_percent(robot, frequency):
    """The real HeadStabilizer (admittance on) on the point-mass bench, 0.5 to 12 Hz."""
    params = _pipeline_parameters(robot)
    model = WsdipModel.for_stabilizer(params, robot.parameters.supported_mass)
    predicted = abs(model.frequency_response(np.array([frequency]))[0])
    stabilizer = HeadStabilizer(robot.planar_leg, params)
    slow = frequency < 1.0  # two cycles settle, two are measured
    gain = head_gain(
        stabilizer, robot, frequency, amplitude=0.005, seconds=12.0 if slow else 6.0,
        settle=4.0 if slow else 2.0,
    )  # fmt: skip
    assert gain == pytest.approx(predicted, rel=0.01)


@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")
def test_the_baselines_state_space_is_the_spring_damper_in_scipy():
    """Without the admittance the state space (z_h, zd_h) is m zdd_h = kp (z_g - z_h) +
    kd (zd_g - zd_h): scipy's response of each input column, z_g and zd_g entering as
    [1, s] Z_g, is (kd s + kp) / (m s^2 + kd s + kp) by hand."""
    a, b, c, d = WsdipModel(15.4, 6000.0, 400.0).state_space()
    assert b.shape == (2, 2) and c.shape == (1, 2) and d.shape == (1, 2)
    w = 2 * np.pi * FREQUENCIES
    _, height = signal.freqresp(signal.StateSpace(a, b[:, [0]], c, d[:, [0]]), w)
    _, rate = signal.freqresp(signal.StateSpace(a, b[:, [1]], c, d[:, [1]]), w)
    _, expected = signal.freqs([400.0, 6000.0], [15.4, 400.0, 6000.0], w)
    np.testing.assert_allclose(height + 1j * w * rate, expected, rtol=1e-9)
    assert not np.any(d)


def test_an_overdamped_baseline_has_two_real_modes():
    """kd^2 > 4 m kp: two real poles, each a mode of damping ratio 1, -(kd +- sqrt(kd^2 -
    4 m kp)) / (2 m) by hand."""
    m, kp, kd = 1.0, 4.0, 5.0  # poles -1 and -4
    np.testing.assert_allclose(WsdipModel(m, kp, kd).modes(), [(1.0, 1.0), (4.0, 1.0)], rtol=1e-9)


def test_an_improper_model_is_refused_at_zero_determinant():
    """m M + c m_ff with m = 2 kg, M = 2 kg, c = k_ad (m - m_e) = -1 kg: m_ff = 3 kg
    leaves 1 (proper), m_ff = 4 kg exactly 0 and 5 kg -1 (refused)."""
    admittance = AdmittanceParameters(inertia=2.0, gain=1.0)

    def model(feedforward_mass):
        return WsdipModel(2.0, 6000.0, 400.0, feedforward_mass, admittance, estimator_mass=3.0)

    assert model(3.0).acceleration_feedback == -1.0
    assert model(3.0).state_space()[0].shape == (4, 4)
    for feedforward_mass in (4.0, 5.0):
        with pytest.raises(ValueError, match="must be > 0"):
            model(feedforward_mass).state_space()


@pytest.mark.parametrize(
    ("name", "args"), [("mass", (0.0, 1.0, 1.0)), ("stiffness", (1.0, 0.0, 1.0))]
)
def test_a_mode_refuses_a_non_positive_mass_or_stiffness_by_its_name(name, args):
    with pytest.raises(ParameterError, match=f"^{name} must be"):
        second_order_mode(*args)


def test_the_baseline_stabilizers_model_is_both_legs_spring_damper_by_hand(robot):
    """Admittance off (DIABLO's baseline): the W-SDIP of for_stabilizer is the carried mass
    on both legs' PD, Z_h / Z_g = (2 kd s + 2 kp) / (m s^2 + 2 kd s + 2 kp), no
    feedforward acting (the leg length command is constant)."""
    params = HeadStabilizerParameters.for_robot(robot, admittance_enabled=False)
    mass = robot.parameters.supported_mass
    model = WsdipModel.for_stabilizer(params, mass)
    assert model.admittance is None
    kp, kd = 2.0 * params.height.stiffness, 2.0 * params.height.damping
    w = 2 * np.pi * FREQUENCIES
    _, expected = signal.freqs([kd, kp], [mass, kd, kp], w)
    np.testing.assert_allclose(model.frequency_response(FREQUENCIES), expected, rtol=1e-9)
