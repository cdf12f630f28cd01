"""Sets of runs, run in parallel across the machine's cores.

The paper's evaluation is six runs: Experiments 1-3 (``slope``, ``rugged``,
``sine`` at 0.5 m/s, constant desired leg length) for the baseline and the
admittance. The sweep adds the admittance with other values of the open
quantities: eq. (9)'s m as a fraction of the mass the legs carry, the wheel
coupling k1 = k2 = 0, contact detection that never leaves the ground
(bands of 1000 m/s^2), to see what Table I's gating costs, the
force-based detector instead of Table I. Every other registered controller
(the suspensions beyond the paper, and a user's) runs on the same terrains.
"""

import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field

from tqdm import tqdm

from wbr_dyn.control.registry import controller_names, load_plugin, loaded_plugins
from wbr_dyn.model.robot_source import RobotSource
from wbr_dyn.run_log import RunLog
from wbr_dyn.terrain.kinds import Terrain

PAPER_TERRAINS = ("slope", "rugged", "sine")
SWEEP_MASS_RATIOS = (0.5, 1.0)  # m / m_carried beside the default (the head link's mass)


@dataclass(frozen=True)
class Experiment:
    """One run: a terrain, a controller, parameter overrides, and a label."""

    terrain: "str | Terrain"  # a name or file, or a terrain itself
    controller: str
    overrides: dict[str, object] = field(default_factory=dict)
    variant: str = ""  # empty for the paper's own runs
    robot: RobotSource = field(default_factory=RobotSource)

    @property
    def key(self) -> str:
        suffix = f"/{self.variant}" if self.variant else ""
        name = self.terrain.kind if isinstance(self.terrain, Terrain) else self.terrain
        return f"{name}/{self.controller}{suffix}"


def controller_experiments(
    overrides: dict[str, object] | None = None,
    terrains: tuple[str, ...] = PAPER_TERRAINS,
    controllers: tuple[str, ...] | None = None,
    robot: RobotSource | None = None,
) -> list[Experiment]:
    """Each controller (default: every registered one) on each terrain."""
    controllers = controllers or controller_names()
    robot = robot or RobotSource()
    return [
        Experiment(terrain, controller, dict(overrides or {}), robot=robot)
        for terrain in terrains
        for controller in controllers
    ]


def sweep_experiments(
    overrides: dict[str, object] | None = None,
    terrains: tuple[str, ...] = PAPER_TERRAINS,
    robot: RobotSource | None = None,
) -> list[Experiment]:
    """The admittance with m = ratio x carried mass, and with k1 = k2 = 0."""
    robot = robot or RobotSource()
    carried = robot.load().parameters.supported_mass
    base = dict(overrides or {})
    variants = []
    for terrain in terrains:
        for ratio in SWEEP_MASS_RATIOS:
            mass = {"controller.stabilizer.estimator.mass": ratio * carried}
            variants.append((terrain, {**base, **mass}, f"m={ratio:g}"))
        uncoupled = {
            "controller.stabilizer.estimator.k1": 0.0,
            "controller.stabilizer.estimator.k2": 0.0,
        }
        variants.append((terrain, {**base, **uncoupled}, "k=0"))
        never_off = {
            "controller.stabilizer.contact.head_acceleration_band": 1e3,
            "controller.stabilizer.contact.wheel_acceleration_band": 1e3,
        }
        variants.append((terrain, {**base, **never_off}, "no-detection"))
        force = {"controller.stabilizer.contact_method": "force"}
        variants.append((terrain, {**base, **force}, "force-detection"))
    return [
        Experiment(terrain, "admittance", settings, variant, robot)
        for terrain, settings, variant in variants
    ]


def _run_one(experiment: Experiment) -> tuple[str, RunLog]:
    from .runner import run

    return experiment.key, run(
        experiment.terrain, experiment.controller, experiment.overrides, experiment.robot.load()
    )


def _load_plugins(plugins: tuple[str, ...]) -> None:
    """In a worker process: register the controllers the parent's plugins register."""
    for plugin in plugins:
        load_plugin(plugin)


def run_experiments(
    experiments: list[Experiment],
    workers: int | None = None,
    show_progress: bool = True,
    runner: Callable[[Experiment], tuple[str, RunLog]] = _run_one,
) -> dict[str, RunLog]:
    """Run every experiment, ``workers`` at a time (default: one per core)."""
    workers = max(1, min(workers or os.cpu_count() or 1, len(experiments)))
    logs: dict[str, RunLog] = {}
    with tqdm(total=len(experiments), desc="runs", unit="run", disable=not show_progress) as bar:
        if workers == 1:
            for experiment in experiments:
                key, log = runner(experiment)
                logs[key] = log
                bar.update()
        else:
            with ProcessPoolExecutor(
                max_workers=workers, initializer=_load_plugins, initargs=(loaded_plugins(),)
            ) as pool:
                futures = [pool.submit(runner, experiment) for experiment in experiments]
                for future in as_completed(futures):
                    key, log = future.result()
                    logs[key] = log
                    bar.update()
    return {experiment.key: logs[experiment.key] for experiment in experiments}
