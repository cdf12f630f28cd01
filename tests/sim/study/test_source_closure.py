"""A study's cache key covers the code a run executes and nothing else: editing a report,
a figure, the CLI or the docs keeps every cached run; editing a controller, an engine's
backend, the rows a run stores or a robot file invalidates them."""

import shutil
from pathlib import Path

import pytest

from sim.study.run_spec import code_version
from sim.study.source_closure import run_sources

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def checkout(tmp_path_factory) -> Path:
    """A copy of the three packages and the robots, to edit."""
    root = tmp_path_factory.mktemp("checkout")
    for name in ("wbr_dyn", "sim", "analysis", "urdf"):
        shutil.copytree(ROOT / name, root / name, ignore=shutil.ignore_patterns("__pycache__"))
    return root


def _edited(root: Path, relative: str) -> str:
    """The code version with ``relative`` edited (a comment appended), then restored."""
    path = root / relative
    original = path.read_bytes()
    path.write_bytes(original + b"\n# an edit\n" if path.suffix == ".py" else original + b" ")
    try:
        return code_version(root)
    finally:
        path.write_bytes(original)


@pytest.mark.parametrize(
    "relative",
    [
        "analysis/docs/blocks.py",
        "analysis/studies/study_report.py",
        "analysis/studies/mobility_map.py",
        "analysis/research/research_cli.py",
        "sim/cli.py",
        "sim/study/study_runner.py",
    ],
)
def test_editing_report_cli_or_docs_code_keeps_the_cache(checkout, relative):
    assert _edited(checkout, relative) == code_version(checkout)


@pytest.mark.parametrize(
    "relative",
    [
        "wbr_dyn/control/skyhook.py",
        "wbr_dyn/control/balance_controller.py",
        "wbr_dyn/estimation/ground_speed.py",
        "sim/backends/mujoco_backend.py",
        "sim/backends/pybullet_backend.py",
        "sim/sensors.py",
        "analysis/measure/run_rows.py",
        "analysis/measure/metrics.py",
        "urdf/diablo.urdf",
    ],
)
def test_editing_what_a_run_executes_invalidates_the_cache(checkout, relative):
    assert _edited(checkout, relative) != code_version(checkout)


def test_the_run_closure_reaches_the_runner_both_engines_and_every_controller():
    names = {str(path.relative_to(ROOT)) for path in run_sources(ROOT)}
    assert {
        "sim/runner.py",
        "sim/backends/pybullet_backend.py",
        "sim/backends/mujoco_backend.py",
        "wbr_dyn/control/shipped_controllers.py",
        "analysis/measure/run_rows.py",
    } <= names
    assert not any(name.startswith("analysis/docs/") for name in names)
