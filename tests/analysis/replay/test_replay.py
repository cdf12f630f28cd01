"""Replays: the HTML scene, bad logs, the live server, and a real browser."""

import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from matplotlib import image

from analysis.replay.replay import ReplayOptions, scene_geometry, serve, write_html
from sim.cli import main
from sim.runner import run
from wbr_dyn.exceptions import ParameterError, RunLogError
from wbr_dyn.run_log import RunLog

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _default_sigint():
    """In the child: Ctrl-C as in a terminal, even where this test runs with SIGINT
    ignored (a shell's background job), which the child would inherit."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("runs")
    paths = {}
    for controller in ("baseline", "admittance"):
        log = run("slope", controller, {"scenario.duration": 3.0})
        paths[controller] = log.save(folder / f"{controller}.npz")
    return paths


def test_html_is_self_contained(robot, logs, tmp_path):
    """Nothing in the whole file is fetched from elsewhere: no remote src or href, only
    data: URLs in styles, and the only web address is XHTML's namespace name."""
    out = write_html(
        robot, {"a": RunLog.load(logs["baseline"])}, tmp_path / "replay.html", ReplayOptions()
    )
    text = out.read_text()
    assert "<script" in text and out.stat().st_size > 100_000  # the viewer's JavaScript
    assert re.findall(r"https?://[^\s\"')]*", text) == ["http://www.w3.org/1999/xhtml"] * len(
        re.findall(r"https?://", text)
    )
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", text)
    assert all(url.startswith("data:") for url in re.findall(r"url\(\s*['\"]?([^)'\"]*)", text))
    assert not list(tmp_path.glob(".*.tmp"))


def test_cli_html_with_compare_and_range(logs, tmp_path):
    out = tmp_path / "both.html"
    window = ["--start", "0.5", "--end", "2.5", "--speed", "0.5"]
    compare = ["--compare", str(logs["admittance"])]
    result = CliRunner().invoke(
        main, ["replay", str(logs["baseline"]), *compare, "--html", str(out), *window]
    )
    assert result.exit_code == 0, result.output
    single = tmp_path / "single.html"
    result = CliRunner().invoke(
        main, ["replay", str(logs["baseline"]), "--html", str(single), *window]
    )
    assert result.exit_code == 0, result.output
    # The second, tinted robot and its animation make the scene larger.
    assert out.stat().st_size > single.stat().st_size + 20_000


def test_cli_replays_a_log_whose_urdf_moved_with_the_urdf_given(logs, tmp_path):
    """A log recorded where its URDF lived elsewhere: --urdf names a copy; a robot
    with other joints is refused in one line."""
    import shutil as copier

    from wbr_dyn import default_urdf_path

    log = RunLog.load(logs["baseline"])
    log.metadata["robot"]["urdf"] = str(tmp_path / "gone" / "diablo.urdf")
    log.metadata["urdf"] = str(tmp_path / "gone" / "diablo.urdf")
    moved = log.save(tmp_path / "moved.npz")
    copy = tmp_path / "copy" / "diablo.urdf"
    copy.parent.mkdir()
    copier.copyfile(default_urdf_path(), copy)
    out = tmp_path / "moved.html"
    result = CliRunner().invoke(main, ["replay", str(moved), "--html", str(out)])
    assert result.exit_code == 2 and "not found" in result.output
    result = CliRunner().invoke(
        main, ["replay", str(moved), "--urdf", str(copy), "--html", str(out), "--end", "1"]
    )
    assert result.exit_code == 0, result.output
    assert out.is_file()
    short = RunLog(
        {
            key: value[:, :4] if key == "joint_positions" else value
            for key, value in log.channels.items()
        },
        log.metadata,
        log.status,
    ).save(tmp_path / "four_joints.npz")
    result = CliRunner().invoke(
        main, ["replay", str(short), "--robot", "diablo", "--html", str(out)]
    )
    assert result.exit_code == 2
    assert "logs 4 joints" in result.output and "has 6" in result.output


@pytest.mark.parametrize(
    ("content", "message"),
    [(b"not a zip", "corrupt or not an .npz"), (None, "not found")],
)
def test_bad_logs_are_refused(tmp_path, content, message):
    path = tmp_path / "bad.npz"
    if content is not None:
        path.write_bytes(content)
    result = CliRunner().invoke(main, ["replay", str(path), "--html", str(tmp_path / "x.html")])
    assert result.exit_code == 2 and message in result.output
    assert not (tmp_path / "x.html").exists()


def test_foreign_log_without_replay_channels(tmp_path, robot):
    log = RunLog({"time": np.arange(3) * 0.1}, {"terrain": {"kind": "flat"}})
    with pytest.raises(RunLogError, match="cannot be replayed"):
        write_html(robot, {"x": log}, tmp_path / "x.html", ReplayOptions())


def test_bad_options():
    with pytest.raises(ParameterError, match="speed"):
        ReplayOptions(speed=0.0)
    with pytest.raises(ParameterError, match="time range"):
        ReplayOptions(start=2.0, end=1.0)


def test_a_fallen_run_replays_up_to_the_fall(robot, tmp_path):
    shove = {"scenario.push_force": "0,400,0", "scenario.push_start": 1.0}
    fallen = run(
        "flat", "baseline", {"scenario.duration": 3.0, "scenario.push_duration": 0.3, **shove}
    )
    assert fallen.status == "fell"
    out = write_html(robot, {"fell": fallen}, tmp_path / "fell.html", ReplayOptions())
    assert out.is_file()


def test_live_server_starts_and_stops(robot, logs):
    messages = []
    serve(
        robot,
        {"a": RunLog.load(logs["baseline"])},
        ReplayOptions(),
        announce=messages.append,
        duration=0.5,
    )
    assert messages[0].startswith("meshcat replay at http://127.0.0.1:")
    leftover = subprocess.run(["pgrep", "-f", "meshcat-server"], capture_output=True, text=True)
    assert leftover.stdout.strip() == ""


def _screenshot(html, path, profile, milliseconds):
    """Headless Chromium's picture of ``html`` after ``milliseconds`` of page time."""
    subprocess.run(
        [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--enable-unsafe-swiftshader",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            f"--user-data-dir={profile}",
            f"--virtual-time-budget={milliseconds}",
            "--window-size=800,600",
            f"--screenshot={path}",
            Path(html).as_uri(),
        ],
        capture_output=True,
        timeout=120,
        check=True,
    )
    pixels = image.imread(path)[:, :, :3]
    red, green, blue = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    terrain = (red - blue > 0.12) & (red > green)  # the brown ground and the robot's parts
    body = (red > 0.85) & (green > 0.85) & (blue > 0.8)  # the white body
    return terrain, body


chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="no Chromium installed (make install-browser installs Debian's)"
)


@chromium
def test_chromium_opens_on_the_robot_and_the_terrain(robot, logs, tmp_path):
    """The first view frames the robot: its body a visible share of the picture, in
    the middle half across, and the terrain around it."""
    html = write_html(
        robot, {"a": RunLog.load(logs["baseline"])}, tmp_path / "replay.html", ReplayOptions()
    )
    terrain, body = _screenshot(html, tmp_path / "shot.png", tmp_path / "profile", 300)
    assert terrain.mean() > 0.1, "too little terrain in view"
    assert body.mean() > 0.01, f"the body covers {body.mean():.2%} of the picture"
    columns = np.flatnonzero(body.any(axis=0)) / body.shape[1]
    assert 0.25 < columns.mean() < 0.75, "the body is not in the middle of the view"


@chromium
@pytest.mark.slow  # about 11 s; CI runs the first view's test above
def test_chromium_camera_follows_the_robot_when_asked(robot, tmp_path):
    """6 s into a drive at 0.5 m/s the robot is 2 m on: leaving the still camera's
    view at its edge, whole in the middle of the following one."""
    log = run("flat", "baseline", {"scenario.duration": 9.0, "scenario.stand_time": 0.5})
    seen = {}
    for follow in (False, True):
        html = write_html(
            robot, {"a": log}, tmp_path / f"{follow}.html", ReplayOptions(follow=follow)
        )
        _, body = _screenshot(html, tmp_path / f"{follow}.png", tmp_path / "profile", 6500)
        seen[follow] = body
    assert seen[True].mean() > 0.01, "the following camera lost the robot"
    columns = np.flatnonzero(seen[True].any(axis=0)) / seen[True].shape[1]
    assert 0.25 < columns.mean() < 0.75, "the following camera does not centre the robot"
    assert seen[False].mean() < 0.3 * seen[True].mean(), "the still camera kept the robot"


def test_ctrl_c_stops_the_live_viewer_and_its_server(logs):
    """The installed command, interrupted as a user would."""
    wbr = Path(sys.executable).with_name("wbr")
    process = subprocess.Popen(
        [str(wbr), "replay", str(logs["baseline"])],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_default_sigint,
    )
    try:
        line = process.stdout.readline()
        assert "meshcat replay at http://127.0.0.1:" in line
        process.send_signal(signal.SIGINT)
        assert process.wait(timeout=30) == 0
        assert "stopped" in process.stdout.read()
    finally:
        if process.poll() is None:
            process.kill()
    leftover = subprocess.run(["pgrep", "-f", "meshcat-server"], capture_output=True, text=True)
    assert leftover.stdout.strip() == ""


def test_upkie_replays_with_its_collision_shapes_its_meshes_being_heavy(
    upkie, upkie_urdf, tmp_path
):
    """Upkie's visuals are STL files under package:// paths, 25 MB of them: each
    becomes a meshcat mesh of the file Pinocchio resolved, but a replay draws its
    collision primitives instead and stays small."""
    import meshcat.geometry as mg
    import pinocchio as pin

    from analysis.replay.replay import MESH_BYTES_LIMIT, ReplayScene, _geometry

    folders = [str(folder) for folder in upkie_urdf.resolve().parents]
    visual = pin.buildGeomFromUrdf(
        upkie.model, str(upkie_urdf), pin.GeometryType.VISUAL, package_dirs=folders
    )
    size, meshes = 0, 0
    for obj in visual.geometryObjects:
        if obj.meshPath.endswith(".stl"):
            geometry, _ = _geometry(obj)
            assert isinstance(geometry, mg.MeshGeometry) and geometry.mesh_format == "stl"
            assert Path(obj.meshPath).is_relative_to(upkie_urdf.parents[1])
            assert geometry.contents.data == Path(obj.meshPath).read_bytes()
            size += len(geometry.contents.data)
            meshes += 1
    assert meshes >= 10 and size > MESH_BYTES_LIMIT
    shapes, source = scene_geometry(upkie)
    assert source == "collision"
    assert {type(obj.geometry).__name__ for obj in shapes.geometryObjects} <= {
        "Box",
        "Cylinder",
        "Sphere",
    }
    log = run("flat", "baseline", {"scenario.duration": 1.0}, upkie)
    assert ReplayScene(upkie, {"a": log}).shapes_from == "collision"
    out = write_html(upkie, {"a": log}, tmp_path / "upkie.html", ReplayOptions())
    assert out.stat().st_size < 5_000_000


def test_diablo_replays_with_its_visual_shapes(robot):
    """DIABLO's URDF draws primitives only: its visuals are the replay's."""
    shapes, source = scene_geometry(robot)
    assert source == "visual" and len(shapes.geometryObjects) > 0
