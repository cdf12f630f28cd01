"""Every kind of bad input, as a user meets it: exit code 2, one line, no log left behind.

The library's own exceptions are tested beside each module; this file checks
the command line answers each kind the same way, and that NaN sensor values
at run time take the documented fallback (the controller holds its last
finite torques) instead of reaching the motors.
"""

import math
from pathlib import Path

import click
import numpy as np
import pytest
from click.testing import CliRunner

from sim.cli import main
from sim.runner import Simulation, run
from sim.scenario import prepare_run
from wbr_dyn.paths import default_urdf_path

REPOSITORY = Path(__file__).resolve().parents[2]
DIABLO_ROLES = default_urdf_path().with_suffix(".toml")
GOOD_URDF_FREE = '<robot name="x"><link name="body"/></robot>'


def _write(tmp_path, name, content):
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return str(path)


def _sparse(path, size):
    """A file of ``size`` bytes that takes no room on disk (a hole)."""
    with open(path, "wb") as stream:
        stream.truncate(size)
    return str(path)


def _with_wheel_mesh():
    """DIABLO's URDF whose wheel carries a collision mesh that is not there, as a
    robot's own URDF with its meshes left behind would (cylinder wheels keep it)."""
    mesh = '<collision><geometry><mesh filename="meshes/gone.stl"/></geometry></collision>'
    text = default_urdf_path().read_text()
    return text.replace('<link name="left_wheel">', '<link name="left_wheel">' + mesh, 1)


def _foreign_npz(tmp_path):
    path = tmp_path / "foreign.npz"
    np.savez(path, weights=np.zeros(3))
    return str(path)


# kind -> (command line with {files} filled in, part of the expected message)
CASES = {
    "missing URDF": (["validate", "--urdf", "{tmp}/absent.urdf"], "URDF file not found"),
    "malformed URDF": (["validate", "--urdf", "{bad_xml}"], "malformed URDF XML"),
    "URDF that is not a wheeled biped": (
        ["validate", "--urdf", "{no_joints}"],
        "is not a serial-leg wheeled biped",
    ),
    "negative parameter": (
        ["run", "--set", "controller.stabilizer.admittance.stiffness=-1"],
        "must be > 0",
    ),
    "zero parameter": (["run", "--set", "controller.stabilizer.height.stiffness=0"], "must be > 0"),
    "NaN parameter": (
        ["run", "--set", "controller.stabilizer.height.damping=nan"],
        "expected a finite number",
    ),
    "infinite parameter": (["run", "--set", "scenario.speed=inf"], "expected a finite number"),
    "text for an integer": (["run", "--set", "scenario.seed=x"], "expected an integer"),
    "unknown parameter, misspelt": (
        ["run", "--set", "scenario.sped=1"],
        "did you mean scenario.speed",
    ),
    "unknown config table": (
        ["run", "--config", "{unknown_table}"],
        "unknown parameter 'nothing.at_all'; the top level has: actuators, controller",
    ),
    "NaN parameter in a config file": (["run", "--config", "{nan_toml}"], "damping"),
    "unknown terrain": (["run", "--terrain", "moon"], "unknown terrain 'moon'"),
    "unknown scenario": (["run", "--scenario", "moonwalk"], "moonwalk"),
    "unknown controller": (
        ["run", "--controller", "magic"],
        "unknown controller 'magic'; allowed: baseline",
    ),
    "unknown parameter": (["run", "--set", "scenario.nope=1"], "unknown parameter"),
    "malformed --set": (["run", "--set", "novalue"], "--set needs name=value"),
    "missing config file": (["run", "--config", "{tmp}/absent.toml"], "config file not found"),
    "malformed terrain file (field)": (["run", "--terrain", "{bad_field}"], "angle"),
    "malformed terrain file (TOML)": (["run", "--terrain", "{bad_toml}"], "bad.toml"),
    "malformed terrain file (CSV)": (["run", "--terrain", "{bad_csv}"], "bad.csv"),
    "empty CSV terrain": (["run", "--terrain", "{empty_csv}"], "holds no data rows"),
    "header-only CSV terrain": (["run", "--terrain", "{header_csv}"], "holds no data rows"),
    "oversized terrain file": (
        ["run", "--terrain", "{huge_csv}"],
        "a terrain file may have at most",
    ),
    "missing collision mesh, MuJoCo": (
        ["run", "--simulator", "mujoco", "--urdf", "{mesh_urdf}", "--description", "{mesh_roles}"],
        "Mesh meshes/gone.stl could not be found.); put the mesh where the URDF names it",
    ),
    "out-of-range speed": (["run", "--speed", "5"], "speed must be within"),
    "negative duration": (["run", "--duration", "-1"], "duration"),
    "zero duration": (["run", "--duration", "0"], "'--duration': 0.0 is not in the range x>0"),
    "negative seed": (["run", "--seed", "-5"], "seed must be an integer >= 0, got -5"),
    "a log the memory cannot hold": (["run", "--duration", "100000"], "the log holds at most"),
    "report folder that is a file": (
        ["reproduce", "--no-sweep", "--out", "{existing}"],
        "is a file",
    ),
    "run log that is not .npz": (["run", "--out", "{tmp}/run.txt"], "must name a .npz file"),
    "corrupt log": (["replay", "--html", "{tmp}/out.html", "{corrupt}"], "corrupt or not an .npz"),
    "foreign log": (["replay", "--html", "{tmp}/out.html", "{foreign}"], "not a wbr-dyn run log"),
}
CASES.update(
    {
        "import: missing log": (
            ["import", "{tmp}/absent", "--out", "{tmp}/x.npz"],
            "log not found",
        ),
        "import: a folder that is no bag": (
            ["import", "{tmp}", "--out", "{tmp}/x.npz"],
            "cannot read the ROS 2 bag",
        ),
        "import: unknown mapping": (
            ["import", "{tmp}", "--mapping", "diablo", "--out", "{tmp}/x.npz"],
            "no shipped log mapping 'diablo'",
        ),
        "import: a table without the schema's columns": (
            ["import", "{header_csv}", "--mapping", "table", "--out", "{tmp}/x.npz"],
            "has no column 'time'; it has x, z",
        ),
        "estimate: missing log": (["estimate", "{tmp}/absent.npz"], "run log not found"),
        "estimate: corrupt log": (["estimate", "{corrupt}"], "corrupt"),
        "estimate: k1 without k2": (["estimate", "{corrupt}", "--k1", "1"], "give both --k1"),
        "estimate: stride 0": (["estimate", "{corrupt}", "--stride", "0"], "0 is not in the range"),
        "hold-bound on a missing log": (
            ["research", "hold-bound", "{tmp}/nothere.npz"],
            "no such run log",
        ),
        "harm-bound on a folder that is no study": (
            ["research", "harm-bound", "{tmp}"],
            "no study table",
        ),
        "harm-bound on a study without baseline logs": (
            ["research", "harm-bound", "{logless_study}"],
            "holds no completed baseline run with its log",
        ),
        "harm-front on a study without baseline logs": (
            ["research", "harm-front", "{logless_study}"],
            "holds no completed baseline run with its log",
        ),
        "--gui with no display": (["run", "--gui", "--duration", "1"], "--gui needs a display"),
    }
)
# At least three bad inputs per command (with its output under a file, below): missing
# and malformed inputs, wrong types, unknown names.
CASES.update(
    {
        "validate: unknown robot": (["validate", "--robot", "moon"], "unknown robot 'moon'"),
        "validate: missing description package": (
            ["validate", "--robot", "python:no_such_description"],
            "no Python package 'no_such_description'",
        ),
        "validate: zero samples": (["validate", "--samples", "0"], "'--samples'"),
        "closed-chain: output that is a folder": (["closed-chain", "--out", "{tmp}"], "is a"),
        "closed-chain: unwritable output": (
            ["closed-chain", "--out", "/proc/closed_chain.json"],
            "not writable",
        ),
        "replay: missing log": (["replay", "{tmp}/absent.npz"], "run log not found"),
        "study: missing study file": (["study", "{tmp}/absent.toml"], "absent.toml"),
        "study: malformed study file": (["study", "{bad_toml}"], "bad.toml"),
        "study: zero workers": (["study", "{smoke}", "--workers", "0"], "'--workers'"),
        "compare: unknown controller": (
            ["compare", "--terrain", "slope", "--controllers", "magic"],
            "unknown controller 'magic'",
        ),
        "compare: unknown terrain": (["compare", "--terrain", "moon"], "unknown terrain 'moon'"),
        "compare: NaN speed": (
            ["compare", "--terrain", "slope", "--speed", "nan"],
            "scenario.speed must be a finite number, got nan",
        ),
        "reproduce: unknown controller": (
            ["reproduce", "--controllers", "magic"],
            "unknown controller 'magic'",
        ),
        "reproduce: zero workers": (["reproduce", "--workers", "0"], "'--workers'"),
        "tune-k: missing log": (["tune-k", "{tmp}/absent.npz"], "absent.npz"),
        "tune-k: negative ridge": (["tune-k", "--ridge", "-1"], "'--ridge'"),
        "tune-k: --set beside logs run already": (
            ["tune-k", "{foreign}", "--set", "world.friction=0.5"],
            "were run already",
        ),
        "faults: unknown parameter": (
            ["faults", "--set", "world.nonsense=1"],
            "unknown parameter",
        ),
        "transmissibility: unknown parameter": (
            ["transmissibility", "--set", "controller.nonsense=1"],
            "unknown parameter",
        ),
        "transmissibility: bad frequencies": (
            ["transmissibility", "--frequencies", "a,b"],
            "--frequencies: expected numbers separated by commas",
        ),
        "transmissibility: unknown controller": (
            ["transmissibility", "--controllers", "magic"],
            "unknown controller 'magic'",
        ),
        "engines: zero workers": (["engines", "--workers", "0"], "'--workers'"),
        "engines: text for workers": (["engines", "--workers", "two"], "'--workers'"),
        "faults: unknown controller": (["faults", "--controller", "magic"], "unknown controller"),
        "faults: unknown robot": (["faults", "--robot", "moon"], "unknown robot"),
        "mobility: not a study": (["mobility", "{tmp}"], "is not a study's folder"),
        "mobility: missing folder": (["mobility", "{tmp}/absent"], "absent"),
        "limits: unknown parameter": (["limits", "--set", "world.frction=1"], "did you mean"),
        "limits: NaN friction": (["limits", "--set", "world.friction=nan"], "finite number"),
        "wsdip: missing URDF": (["wsdip", "--urdf", "{tmp}/absent.urdf"], "URDF file not found"),
        "wsdip: unknown robot": (["wsdip", "--robot", "moon"], "unknown robot"),
        "harm-front: missing folder": (["research", "harm-front", "{tmp}/absent"], "absent"),
        "harm-bound: missing folder": (["research", "harm-bound", "{tmp}/absent"], "absent"),
        "hold-bound: a foreign log": (
            ["research", "hold-bound", "{foreign}"],
            "not a wbr-dyn run log",
        ),
        "hold-bound: a corrupt log": (
            ["research", "hold-bound", "{corrupt}"],
            "corrupt or not an .npz",
        ),
        "controllers: missing plugin": (
            ["--plugin", "{tmp}/absent.py", "controllers"],
            "plugin file not found",
        ),
        "controllers: a plugin that exits": (
            ["--plugin", "{exiting_plugin}", "controllers"],
            "called sys.exit(0) while loading",
        ),
        "controllers: a plugin that raises": (
            ["--plugin", "{bad_toml}", "controllers"],
            "failed to load",
        ),
    }
)
# Every command's outputs under a file: refused before any work, in one line.
UNDER_A_FILE = "cannot be created: {existing} is a file"
OUTPUTS = {
    "run": ["run", "--duration", "1", "--out", "{existing}/x.npz"],
    "validate": ["validate", "--out", "{existing}/v.json"],
    "closed-chain": ["closed-chain", "--out", "{existing}/c.json"],
    "replay --html": ["replay", "{foreign}", "--html", "{existing}/r.html"],
    "study": ["study", "{smoke}", "--out", "{existing}/s"],
    "compare": ["compare", "--out", "{existing}/c"],
    "reproduce": ["reproduce", "--out", "{existing}/r"],
    "tune-k --out": ["tune-k", "--out", "{existing}/k.toml"],
    "tune-k --report": ["tune-k", "--report", "{existing}/k"],
    "transmissibility": ["transmissibility", "--out", "{existing}/t"],
    "engines": ["engines", "--out", "{existing}/e"],
    "faults": ["faults", "--out", "{existing}/f"],
    "mobility": ["mobility", "{tmp}", "--out", "{existing}/m"],
    "limits": ["limits", "--out", "{existing}/l.json"],
    "wsdip": ["wsdip", "--out", "{existing}/w.png"],
    "harm-front": ["research", "harm-front", "{tmp}", "--out", "{existing}/h"],
    "harm-bound": ["research", "harm-bound", "{tmp}", "--out", "{existing}/h"],
    "hold-bound": ["research", "hold-bound", "{foreign}", "--out", "{existing}/h.csv"],
}
CASES.update(
    {f"{name}: output under a file": (args, UNDER_A_FILE) for name, args in OUTPUTS.items()}
)


@pytest.fixture
def files(tmp_path):
    return {
        "tmp": str(tmp_path),
        "bad_xml": _write(tmp_path, "bad.urdf", "<robot"),
        "no_joints": _write(tmp_path, "joints.urdf", GOOD_URDF_FREE),
        "exiting_plugin": _write(tmp_path, "exiting.py", "import sys\nsys.exit(0)\n"),
        "empty_csv": _write(tmp_path, "empty.csv", ""),
        "header_csv": _write(tmp_path, "header.csv", "x,z\n"),
        "huge_csv": _sparse(tmp_path / "huge.csv", 65 * 2**20),
        "mesh_urdf": _write(tmp_path, "mesh.urdf", _with_wheel_mesh()),
        "mesh_roles": _write(
            tmp_path, "mesh.toml", "wheel_radius = 0.0935\n" + DIABLO_ROLES.read_text()
        ),
        "unknown_table": _write(tmp_path, "unknown.toml", "[nothing]\nat_all = 1\n"),
        "nan_toml": _write(tmp_path, "nan.toml", "[controller.stabilizer.height]\ndamping = nan\n"),
        "bad_field": _write(tmp_path, "field.toml", 'kind = "slope"\nangle = "steep"\n'),
        "bad_toml": _write(tmp_path, "bad.toml", 'kind = "slope\n'),
        "bad_csv": _write(tmp_path, "bad.csv", "x,z\n0,0\n1,high\n"),
        "corrupt": _write(tmp_path, "corrupt.npz", b"PK\x03\x04 truncated"),
        "foreign": _foreign_npz(tmp_path),
        "existing": _write(tmp_path, "results.md", "# an existing file\n"),
        "smoke": str(REPOSITORY / "studies" / "smoke.toml"),
        # a committed study whose runs kept no logs
        "logless_study": str(REPOSITORY / "docs" / "results" / "studies" / "mobility"),
    }


@pytest.mark.parametrize("kind", list(CASES))
def test_bad_input_exits_2_with_one_line_and_no_log(kind, files, tmp_path):
    args, message = CASES[kind]
    args = [arg.format(**files) for arg in args]
    log = tmp_path / "run.npz"
    if args[0] == "run" and "--out" not in args:
        args += ["--out", str(log)]
    no_display = {"DISPLAY": None, "WAYLAND_DISPLAY": None}
    result = CliRunner(env=no_display).invoke(main, args)
    assert result.exit_code == 2, (kind, result.output)
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1, (kind, result.output)
    assert message.format(**files) in lines[0], (kind, lines[0])
    assert "Traceback" not in result.output
    assert not log.exists() and not list(tmp_path.glob(".*"))  # no hidden temporary


def test_nan_sensor_values_never_reach_the_motors():
    """Encoders and IMU read NaN for 50 ms mid-run: the controller holds its torques."""
    robot, terrain, params = prepare_run("flat", "lqr-suspension", {"scenario.duration": 3.0})
    simulation = Simulation(robot, terrain, params, "lqr-suspension")
    read = simulation.sensors.read

    def faulty(positions, velocities, torques, orientation, gyro, acceleration, *commands):
        if 2000 <= simulation.steps < 2050:
            nan3 = (math.nan,) * 3
            positions, velocities = (math.nan,) * 6, (math.nan,) * 6
            orientation, gyro, acceleration = (math.nan,) * 4, nan3, nan3
        return read(positions, velocities, torques, orientation, gyro, acceleration, *commands)

    simulation.sensors.read = faulty
    applied = []
    for _ in range(3000):
        row = simulation.step()
        assert row is not None, simulation.status
        applied.append(simulation._applied)
    simulation.close()
    torques = np.array(applied)
    assert np.all(np.isfinite(torques))
    # Held, not zeroed: the torques during the fault equal the last ones before it.
    np.testing.assert_array_equal(torques[2001:2049], np.repeat(torques[2000:2001], 48, axis=0))


def test_ctrl_c_keeps_the_run_so_far(tmp_path, monkeypatch):
    calls = {"n": 0}
    step = Simulation.step

    def interrupted(self):
        calls["n"] += 1
        if calls["n"] == 700:
            raise KeyboardInterrupt
        return step(self)

    monkeypatch.setattr(Simulation, "step", interrupted)
    log = run("flat", "baseline", {"scenario.duration": 2.0})
    assert log.status == "interrupted" and len(log) == 699
    out = tmp_path / "run.npz"
    calls["n"] = 0
    result = CliRunner().invoke(main, ["run", "--duration", "2", "--out", str(out)])
    assert result.exit_code == 130
    assert "status: interrupted" in result.output and out.is_file()


def test_every_command_has_at_least_three_bad_inputs_in_the_catalogue():
    """Every command, a group's by its own name (``wbr research harm-bound``)."""

    def command(args):
        words = [arg for arg in args if not arg.startswith("-") and "{" not in arg]
        return words[1] if words[0] in groups else words[0]

    groups = {name: c for name, c in main.commands.items() if isinstance(c, click.Group)}
    counts = {name: 0 for name in main.commands if name not in groups}
    counts.update({name: 0 for group in groups.values() for name in group.commands})
    for args, _ in CASES.values():
        counts[command(args)] += 1
    assert {name: n for name, n in counts.items() if n < 3} == {}
