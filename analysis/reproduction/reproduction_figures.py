"""A reproduction's figures and replays: one task per terrain and part, on any mapper.

Each task (:func:`terrain_output`) reads its runs' logs from the files the
runs saved and writes one figure or replay, so that a set of runs on the
study engine's executor draws them side by side (``sim.reproduce`` hands
its executor's map), and serially here otherwise (:func:`serial_map`).
"""

from collections.abc import Callable
from pathlib import Path

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.robot_source import RobotSource
from wbr_dyn.run_log import RunLog, log_file_name
from wbr_dyn.terrain.files import terrain_from_record

from ..output.figures import plot_controllers, plot_experiment, plot_terrain_path
from ..replay.replay import ReplayOptions, write_html
from .paper_tables import EXPERIMENTS

Mapper = Callable[[Callable[..., str], list[tuple]], list[str]]
FIGURE_PARTS = ("experiment", "path", "replay", "controllers")


def serial_map(function: Callable[..., str], tasks: list[tuple]) -> list[str]:
    """Each task here, in order (the default :data:`Mapper`)."""
    return [function(*task) for task in tasks]


def terrain_output(part: str, terrain: str, paths: dict[str, str], out: str) -> str:
    """One of ``FIGURE_PARTS`` for a terrain, from its runs' logs (``paths``.

    Controller -> log file), written below ``out``: the file's name.
    """
    logs = {controller: RunLog.load(path) for controller, path in paths.items()}
    baseline = logs["baseline"]
    robot = RobotSource.of_log(baseline.metadata).load()
    params = robot.parameters
    radius, wheel_weight = params.wheel_radius, 2.0 * params.wheel_mass * params.gravity
    record = terrain_from_record(baseline.metadata["terrain"])
    title = EXPERIMENTS.get(terrain, f"Terrain {terrain}")
    figures = Path(out) / "figures"
    pair = {"baseline": baseline, "admittance": logs["admittance"]}
    if part == "experiment":
        path = plot_experiment(
            pair, record, radius, wheel_weight, figures / f"{terrain}.png", title
        )
    elif part == "path":
        path = plot_terrain_path(
            baseline, record, radius, figures / f"{terrain}_path.png", f"{title}: path (baseline)"
        )
    elif part == "replay":
        path = write_html(robot, pair, Path(out) / "replays" / f"{terrain}.html", ReplayOptions())
    elif part == "controllers":
        path = plot_controllers(
            logs,
            record,
            radius,
            figures / f"{terrain}_controllers.png",
            f"{terrain}: every controller",
        )
    else:
        raise ParameterError(f"unknown figure part {part!r}; allowed: {', '.join(FIGURE_PARTS)}")
    return path.name


def terrain_figures(logs: dict[str, RunLog], out: Path, mapper: Mapper) -> dict[str, list[str]]:
    """Per terrain, the figures and the replay (Markdown lines linking them)."""
    tasks = []
    for terrain in dict.fromkeys(key.split("/")[0] for key in logs):
        every = {
            key.split("/")[1]: str(out / "logs" / log_file_name(key))
            for key in logs
            if key.count("/") == 1 and key.startswith(f"{terrain}/")
        }
        pair = {name: every[name] for name in ("baseline", "admittance")}
        tasks += [(part, terrain, pair, str(out)) for part in FIGURE_PARTS[:3]]
        if len(every) > len(pair):
            tasks.append(("controllers", terrain, every, str(out)))
    made = mapper(terrain_output, tasks)
    names = dict(zip(((task[0], task[1]) for task in tasks), made, strict=True))
    links: dict[str, list[str]] = {}
    for terrain in dict.fromkeys(task[1] for task in tasks):
        replay = names[("replay", terrain)]
        links[terrain] = [
            f"![{terrain}](figures/{names[('experiment', terrain)]})",
            "",
            f"![{terrain} path](figures/{names[('path', terrain)]})",
            "",
            f"3-D replay, baseline and (tinted) admittance: [replays/{replay}](replays/{replay})",
            "",
        ]
    return links
