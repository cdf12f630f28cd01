"""Measured terrain-to-head ratios against the W-SDIP model, and the fit itself."""

import numpy as np
import pytest
from click.testing import CliRunner

from analysis.references import wheel_envelope
from analysis.transmissibility import measured_ratio
from sim.cli import main
from sim.transmissibility import transmissibility
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import SineTerrain


def test_ratio_of_a_known_head_motion():
    """A head moving 0.6 times the wheel's path, with a phase lag, gives 0.6."""
    terrain = SineTerrain(amplitude=0.02, wavelength=0.5, cycles=6)
    x = np.linspace(0.0, terrain.length + 0.5, 8000)
    path = wheel_envelope(terrain, x, 0.0935)
    path_amplitude = (path[(x > 2) & (x < 3)].max() - path[(x > 2) & (x < 3)].min()) / 2
    phase = 2 * np.pi * (x - terrain.start) / terrain.wavelength
    head = 0.3 + 0.6 * path_amplitude * np.sin(phase - 0.7)
    wheels = np.zeros((len(x), 6))
    wheels[:, 0] = wheels[:, 3] = x
    position = np.column_stack([x, np.zeros_like(x), head])
    log = RunLog(
        {"time": np.arange(len(x)) * 1e-3, "wheel_position": wheels, "head_position": position}
    )
    assert measured_ratio(log, terrain, 0.0935) == pytest.approx(0.6, rel=0.02)


def test_baseline_follows_the_wsdip_model_at_low_frequencies(tmp_path):
    figure, text = transmissibility(
        ("baseline",), (0.5, 1.0), 0.5, 0.02, tmp_path, show_progress=False
    )
    assert figure.is_file()
    rows = [line.split() for line in text.splitlines()[2:]]
    for _, frequency, status, measured, model in rows:
        assert status == "completed"
        assert float(measured) == pytest.approx(float(model), rel=0.05), (
            frequency,
            measured,
            model,
        )


@pytest.mark.parametrize("controller", ["hybrid-suspension", "lqr-suspension"])
def test_suspensions_follow_their_model_in_pybullet(tmp_path, controller):
    """The whole robot against the law's two-mass response: the wheel motor's
    reaction along the legs taken out (without it: 0.43 and 0.22 at 2 Hz)."""
    _, text = transmissibility((controller,), (0.5, 2.0), 0.5, 0.02, tmp_path, show_progress=False)
    for _, frequency, status, measured, model in (line.split() for line in text.splitlines()[2:]):
        assert status == "completed"
        assert float(measured) == pytest.approx(float(model), abs=0.06), (frequency, measured)


def test_cli_rejects_bad_input(tmp_path):
    runner = CliRunner()
    result = runner.invoke(
        main, ["transmissibility", "--controllers", "magic", "--out", str(tmp_path)]
    )
    assert result.exit_code == 2 and "unknown controller 'magic'" in result.output
    result = runner.invoke(
        main, ["transmissibility", "--frequencies", "1,-2", "--out", str(tmp_path)]
    )
    assert result.exit_code == 2 and "positive numbers" in result.output
