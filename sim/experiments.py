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
from wbr_dyn.model.robot_model import load_robot_model
from wbr_dyn.paths import default_urdf_path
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

    @property
    def key(self) -> str:
        suffix = f"/{self.variant}" if self.variant else ""
        name = self.terrain.kind if isinstance(self.terrain, Terrain) else self.terrain
        return f"{name}/{self.controller}{suffix}"


def controller_experiments(
    overrides: dict[str, object] | None = None,
    terrains: tuple[str, ...] = PAPER_TERRAINS,
    controllers: tuple[str, ...] | None = None,
) -> list[Experiment]:
    """Each controller (default: every registered one) on each terrain."""
    controllers = controllers or controller_names()
    return [
        Experiment(terrain, controller, dict(overrides or {}))
        for terrain in terrains
        for controller in controllers
    ]


def sweep_experiments(
    overrides: dict[str, object] | None = None, terrains: tuple[str, ...] = PAPER_TERRAINS
) -> list[Experiment]:
    """The admittance with m = ratio x carried mass, and with k1 = k2 = 0."""
    carried = load_robot_model(default_urdf_path()).parameters.supported_mass
    base = dict(overrides or {})
    experiments = []
    for terrain in terrains:
        for ratio in SWEEP_MASS_RATIOS:
            mass = {"controller.stabilizer.estimator.mass": ratio * carried}
            experiments.append(Experiment(terrain, "admittance", {**base, **mass}, f"m={ratio:g}"))
        uncoupled = {
            "controller.stabilizer.estimator.k1": 0.0,
            "controller.stabilizer.estimator.k2": 0.0,
        }
        experiments.append(Experiment(terrain, "admittance", {**base, **uncoupled}, "k=0"))
        never_off = {
            "controller.stabilizer.contact.head_acceleration_band": 1e3,
            "controller.stabilizer.contact.wheel_acceleration_band": 1e3,
        }
        experiments.append(Experiment(terrain, "admittance", {**base, **never_off}, "no-detection"))
        force = {"controller.stabilizer.contact_method": "force"}
        experiments.append(Experiment(terrain, "admittance", {**base, **force}, "force-detection"))
    return experiments


def _run_one(experiment: Experiment) -> tuple[str, RunLog]:
    from .runner import run

    return experiment.key, run(experiment.terrain, experiment.controller, experiment.overrides)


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
