"""The ``wbr`` command line: exit codes and output (bad input: ``test_bad_input``)."""

import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from sim.cli import main
from wbr_dyn.run_log import RunLog

SWAPPED = (
    'imu = "imu"\n'
    '[left]\nhip = "right_hip_joint"\nknee = "right_knee_joint"\nwheel = "right_wheel_joint"\n'
    '[right]\nhip = "left_hip_joint"\nknee = "left_knee_joint"\nwheel = "left_wheel_joint"\n'
)


def run(*args: str):
    return CliRunner().invoke(main, list(args))


def test_validate_passes_on_the_shipped_urdf():
    result = run("validate", "--samples", "50")
    assert result.exit_code == 0, result.output
    assert "nq / nv" in result.output and "15 / 12" in result.output
    # Five kinematic checks per leg, then ten static stances.
    assert sum(line.rstrip().endswith(" pass") for line in result.output.splitlines()) == 20
    assert "all checks passed" in result.output


def test_validate_fails_when_the_planar_model_does_not_hold(modified_urdf, tmp_path):
    """A description that swaps the legs: the planar model's lateral offset is wrong."""
    description = tmp_path / "swapped.toml"
    description.write_text(SWAPPED)
    result = run(
        "validate", "--urdf", str(modified_urdf()), "--description", str(description),
        "--samples", "20",
    )  # fmt: skip
    assert result.exit_code == 1, result.output
    assert "FAIL" in result.output and "some checks FAILED" in result.output


def test_bad_samples_is_a_usage_error():
    result = run("validate", "--samples", "0")
    assert result.exit_code == 2


def test_console_script_reports_bad_input_without_traceback(tmp_path):
    """The installed ``wbr`` entry point, as a user runs it."""
    wbr = Path(sys.executable).with_name("wbr")
    completed = subprocess.run(
        [str(wbr), "validate", "--urdf", str(tmp_path / "absent.urdf")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert completed.returncode == 2
    assert completed.stderr.strip() == f"Error: URDF file not found: {tmp_path / 'absent.urdf'}"
    assert completed.stdout == ""


def test_wsdip_prints_modes_and_writes_the_plot(tmp_path):
    out = tmp_path / "figures" / "wsdip.png"
    result = run("wsdip", "--out", str(out))
    assert result.exit_code == 0, result.output
    assert "baseline" in result.output and "carried mass" in result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_run_writes_a_log_and_a_summary(tmp_path):
    out = tmp_path / "runs" / "flat.npz"
    result = run(
        "run",
        "--terrain",
        "flat",
        "--speed",
        "0",
        "--duration",
        "1.5",
        "--out",
        str(out),
        "--seed",
        "3",
    )
    assert result.exit_code == 0, result.output
    assert "status: completed" in result.output and "max |pitch|" in result.output
    log = RunLog.load(out)
    assert log.metadata["seed"] == 3 and log.time[-1] == pytest.approx(1.5)


def test_run_reads_a_config_file_and_set_overrides_it(tmp_path):
    config = tmp_path / "gains.toml"
    config.write_text("[scenario]\nspeed = 0.3\nduration = 0.5\n")
    out = tmp_path / "run.npz"
    result = run(
        "run", "--config", str(config), "--set", "scenario.duration=0.4", "--out", str(out)
    )
    assert result.exit_code == 0, result.output
    log = RunLog.load(out)
    assert log.metadata["parameters"]["scenario"]["speed"] == 0.3
    assert log.time[-1] == pytest.approx(0.4)


def test_tune_k_on_given_logs_writes_gains_and_figures(tmp_path):
    logs = []
    for terrain in ("slope", "rugged"):
        out = tmp_path / f"{terrain}.npz"
        result = run("run", "--terrain", terrain, "--duration", "3.0", "--out", str(out))
        assert result.exit_code == 0, result.output
        logs.append(str(out))
    gains = tmp_path / "k.toml"
    report = tmp_path / "k_report"
    result = run("tune-k", *logs, "--out", str(gains), "--report", str(report))
    assert result.exit_code == 0, result.output
    assert "k1 = " in result.output and "held out" in result.output
    assert "[controller.stabilizer.estimator]" in gains.read_text()
    assert (report / "k_landscape.png").is_file() and (report / "k_signals.png").is_file()
    # The gains file is a config the runner accepts.
    result = run(
        "run", "--config", str(gains), "--duration", "0.3", "--out", str(tmp_path / "r.npz")
    )
    assert result.exit_code == 0, result.output


def test_tune_k_refuses_a_foreign_log(tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    result = run("tune-k", str(bad))
    assert result.exit_code == 2
    assert "corrupt or not an .npz" in result.output


def test_limits_prints_diablos_friction_limit_and_writes_json(tmp_path):
    import json

    out = tmp_path / "limits.json"
    result = run("limits", "--out", str(out))
    assert result.exit_code == 0, result.output
    assert "2.74" in result.output and "friction" in result.output
    record = json.loads(out.read_text())
    assert record["binding"] == "friction"
    assert record["curb_m"] == pytest.approx(0.0935 * (1.0 - 2.0**-0.5))
    assert f"up to {record['impact_stop_speed_m_s']:.2f} m/s" in result.output


def test_limits_takes_the_worlds_friction():
    # mu = 0.75: h = r (1 - 0.8) = 1.87 cm on DIABLO's 0.0935 m wheels
    result = run("limits", "--set", "world.friction=0.75")
    assert result.exit_code == 0, result.output
    assert "1.87" in result.output
    bad = run("limits", "--set", "world.friction=0")
    assert bad.exit_code == 2 and "friction must be > 0" in bad.output


def test_help_lists_every_command_once_in_its_section():
    """``wbr --help`` shows the commands in sections (``sim.cli.SECTIONS``): each command
    in exactly one, and each section's title in the help."""
    from sim.cli import SECTIONS

    listed = [name for names in SECTIONS.values() for name in names]
    assert sorted(listed) == sorted(main.commands)
    result = CliRunner().invoke(main, ["--help"])
    assert result.exit_code == 0
    for title, names in SECTIONS.items():
        assert f"{title}:" in result.output
        section = result.output.split(f"{title}:")[1]
        for name in names:
            assert f"\n  {name} " in section


@pytest.mark.parametrize("args", [["--help"], ["run", "--help"], ["research", "--help"]])
def test_help_imports_no_numerics_nor_engines(args):
    """The help is quick because it imports only click and light modules: numpy,
    Pinocchio, matplotlib, scipy and the engines stay unloaded (timed in benchmarks/)."""
    heavy = ("numpy", "pinocchio", "matplotlib", "scipy", "pybullet", "mujoco", "meshcat")
    code = (
        "import sys\n"
        "from sim.cli import main\n"
        f"main.main({args!r}, standalone_mode=False)\n"
        f"print(sorted(m for m in {heavy!r} if m in sys.modules))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip().splitlines()[-1] == "[]"
