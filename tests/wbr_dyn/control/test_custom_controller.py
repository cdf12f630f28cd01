"""A controller written outside the package, registered and run through ``wbr``.

The example (``examples/crouching_baseline.py``) is loaded as a
plugin, as a user loads theirs; the registry's refusals are checked beside it.
"""

import textwrap
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sim.cli import main
from wbr_dyn.run_log import RunLog

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "crouching_baseline.py"


def wbr(*args, env=None):
    return CliRunner().invoke(main, [str(arg) for arg in args], env=env)


@pytest.mark.simulation
def test_the_docs_example_is_listed_and_runs_with_its_parameter(tmp_path):
    listed = wbr("--plugin", EXAMPLE, "controllers")
    assert listed.exit_code == 0, listed.output
    assert "crouching-baseline" in listed.output and "baseline" in listed.output
    out = tmp_path / "crouch.npz"
    common = ("--terrain", "flat", "--speed", "0.5", "--duration", "6")
    result = wbr(
        "--plugin", EXAMPLE, "run", "--controller", "crouching-baseline", *common,
        "--set", "controller.crouch=0.04", "--out", out,
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    log = RunLog.load(out)
    assert log.metadata["controller"] == "crouching-baseline"
    assert log.metadata["parameters"]["controller"]["crouch"] == 0.04
    # Its own channel first, then the baseline's, all logged.
    assert log.metadata["controller_channels"]["crouch"] == 1
    assert {"crouch", "lean", "leg_length_reference"} <= set(log.channels)
    driving = log["speed_command"] >= 0.5
    assert log["crouch"][driving] == pytest.approx(0.04)
    # The legs follow: 4 cm shorter than the baseline's at full speed, measured.
    baseline = tmp_path / "baseline.npz"
    assert wbr("run", "--controller", "baseline", *common, "--out", baseline).exit_code == 0
    lengths = (
        log["leg_length"][driving].mean() - RunLog.load(baseline)["leg_length"][driving].mean()
    )
    assert lengths == pytest.approx(-0.04, abs=0.004)


def test_plugins_come_from_the_environment_too(tmp_path):
    result = wbr("controllers", env={"WBR_PLUGINS": str(EXAMPLE)})
    assert result.exit_code == 0 and "crouching-baseline" in result.output


def _plugin(tmp_path, body):
    path = tmp_path / "mine.py"
    path.write_text(textwrap.dedent(body))
    return path


LIMP = """
    from wbr_dyn import Command, register_controller

    class Limp:
        '''Zero torques: the robot falls; it declares no log channels.'''
        log_channels = {}

        def __init__(self, robot, parameters):
            self.joints = len(robot.joint_names())

        def reset(self):
            pass

        def step(self, observation, dt):
            return Command((0.0,) * self.joints)

    register_controller("limp", Limp)
"""


@pytest.mark.simulation
def test_a_controller_with_no_channels_of_its_own_runs_and_replays(tmp_path):
    plugin = _plugin(tmp_path, LIMP)
    out = tmp_path / "limp.npz"
    result = wbr("--plugin", plugin, "run", "--controller", "limp", "--duration", "3", "--out", out)
    assert result.exit_code == 0, result.output
    log = RunLog.load(out)
    assert log.status == "fell" and log.metadata["controller_channels"] == {}
    assert "lean" not in log.channels and "contact_force_true" in log.channels
    html = tmp_path / "limp.html"
    assert wbr("replay", out, "--html", html).exit_code == 0 and html.is_file()


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("raise RuntimeError('broken')\n", "failed to load: RuntimeError: broken"),
        (
            LIMP.replace("(0.0,) * self.joints", "(0.0,)"),
            "returned 1 joint torques and 0 log values; the robot has 6 joints",
        ),
        (LIMP.replace("log_channels = {}", "log_channels = {'time': 1}"), "records itself"),
        (LIMP.replace('register_controller("limp", Limp)', 'register_controller("a b", Limp)'),
         "without spaces"),
    ],
)  # fmt: skip
def test_a_broken_controller_is_refused_in_one_line(tmp_path, body, message):
    plugin = _plugin(tmp_path, body)
    out = tmp_path / "run.npz"
    result = wbr("--plugin", plugin, "run", "--controller", "limp", "--duration", "1", "--out", out)
    assert result.exit_code == 2, result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and message in lines[0], result.output


def test_a_missing_plugin_file_is_refused(tmp_path):
    result = wbr("--plugin", tmp_path / "absent.py", "controllers")
    assert result.exit_code == 2 and "plugin file not found" in result.output


@pytest.mark.simulation
def test_leg_length_columns_are_measured_not_declared(tmp_path):
    """The runner's own truth channels are the same whatever the controller."""
    plugin = _plugin(tmp_path, LIMP)
    out = tmp_path / "limp.npz"
    assert (
        wbr(
            "--plugin", plugin, "run", "--controller", "limp", "--duration", "1", "--out", out
        ).exit_code
        == 0
    )
    log = RunLog.load(out)
    assert np.all(np.isfinite(log["leg_length"]))


@pytest.mark.simulation
def test_a_plugin_controller_runs_in_the_worker_processes_of_compare(tmp_path):
    """``compare`` runs its controllers in parallel processes: the plugin is loaded there
    too, and the report puts its column beside the baseline's and the admittance's."""
    terrain = tmp_path / "hump.toml"
    terrain.write_text('kind = "sine"\namplitude = 0.02\ncycles = 1\n')
    out = tmp_path / "report"
    result = wbr(
        "--plugin", EXAMPLE, "compare", "--terrain", terrain, "--controllers",
        "crouching-baseline", "--workers", "2", "--out", out,
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    text = (out / "report.md").read_text()
    assert "| baseline " in text and "crouching-baseline" in text
    assert (out / "logs" / "hump__crouching-baseline.npz").is_file()
