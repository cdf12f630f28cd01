"""Measured terrain-to-head ratios against the W-SDIP model, and the fit itself."""

import numpy as np
import pytest
from click.testing import CliRunner

from analysis.measure.references import wheel_envelope
from analysis.model_checks.transmissibility import measured_ratio, read_transmissibility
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
    figure, _ = transmissibility(
        ("baseline",), (0.5, 1.0), 0.5, 0.02, tmp_path, workers=1, show_progress=False
    )
    assert figure.is_file()
    records = read_transmissibility(tmp_path / "transmissibility.csv")
    assert [(r.controller, r.frequency) for r in records] == [("baseline", 0.5), ("baseline", 1.0)]
    for record in records:
        assert record.status == "completed"
        assert record.measured == pytest.approx(record.model, rel=0.05), record


# CI's short form: the recommended hybrid suspension; make test-slow runs the other two.
SUSPENSIONS = [
    pytest.param("skyhook", marks=pytest.mark.slow),
    pytest.param("lqr-suspension", marks=pytest.mark.slow),
    "hybrid-suspension",
]


@pytest.mark.parametrize("controller", SUSPENSIONS)
def test_every_suspension_follows_its_model_within_0_08_in_pybullet(tmp_path, controller):
    """The whole robot against the law's rigid-tyre response at 0.5 and 2 Hz: the wheel
    motor's reaction along the legs taken out. The W-SDIP leaves out the balance's
    fore-aft and pitch motion, which moves the skyhook's 0.5 Hz peak (1.36) by up to
    0.08."""
    transmissibility((controller,), (0.5, 2.0), 0.5, 0.02, tmp_path, workers=1, show_progress=False)
    for record in read_transmissibility(tmp_path / "transmissibility.csv"):
        assert record.status == "completed"
        assert record.measured == pytest.approx(record.model, abs=0.08), record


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
