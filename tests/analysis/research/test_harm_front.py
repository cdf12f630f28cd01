"""The target design's model over a stress study's cells against PyBullet's runs."""

import textwrap

import pytest
from click.testing import CliRunner

from analysis.research.design_family import design_family
from analysis.research.harm_front import MODEL_BASELINE, harm_front, model_cells
from analysis.studies.robustness_cells import study_cells
from analysis.studies.study_table import read_study_table
from sim.cli import main
from sim.study.study_file import load_study
from sim.study.study_runner import run_study
from wbr_dyn import load_robot_model
from wbr_dyn.control.target_stabilizer import TargetParameters

STUDY = """
name = "front_cells"
description = "Two envelope cells, the baseline and the target stabilizer, logs kept."
mode = "grid"
controllers = ["baseline", "wiener-target"]
speeds = [0.5]
seeds = [0]
keep_logs = true

[terrains]
train = [
    { kind = "rugged", bump_height = [0.01], spacing = [0.05] },
    { kind = "slope", angle = [0.0873], ramp_length = [0.3] },
]

[objective]
quantity = "max_pitch"
aggregate = "max"
relative_to = ""
"""


@pytest.fixture(scope="module")
def cells_study(tmp_path_factory):
    folder = tmp_path_factory.mktemp("front")
    path = folder / "front_cells.toml"
    path.write_text(textwrap.dedent(STUDY), encoding="utf-8")
    out = folder / "out"
    run_study(load_study(path), out, workers=1, show_progress=False)
    return out


@pytest.fixture(scope="module")
def robot():
    return load_robot_model()


def test_the_shipped_designs_model_gives_pybullets_z_ratio_within_15_percent(cells_study, robot):
    """Per cell: the model's z RMSE over its rigid legs' (model against model) against
    wiener-target's over the baseline's, both run in PyBullet on the same cell."""
    shipped = TargetParameters.for_robot(robot).design
    modelled = {
        cell.terrain: cell
        for cell in model_cells(cells_study, robot, {"shipped": shipped})
        if cell.controller == "shipped"
    }
    simulated = {
        cell.terrain: cell
        for cell in study_cells(read_study_table(cells_study))
        if cell.controller == "wiener-target"
    }
    assert sorted(modelled) == sorted(simulated)
    for terrain, cell in modelled.items():
        assert cell.z_ratio == pytest.approx(simulated[terrain].z_ratio, rel=0.15), terrain


def test_the_model_baseline_is_its_own_reference_and_the_front_counts_the_cells(cells_study, robot):
    """The rigid legs' cells have ratio 1; every design of the family is rated on both
    cells, the shipped one marked, and its shares are its cells' ratios against the rule."""
    cells = model_cells(cells_study, robot, {})
    assert {cell.controller for cell in cells} == {MODEL_BASELINE}
    assert all(cell.z_ratio == 1.0 and cell.v_z_ratio == 1.0 for cell in cells)
    points = harm_front(cells_study, robot)
    shipped = TargetParameters.for_robot(robot).design
    assert len(points) == len(design_family(shipped))
    assert [point.shipped for point in points].count(True) == 1
    designs = design_family(shipped)
    family = model_cells(cells_study, robot, designs)
    for point in points:
        mine = [cell for cell in family if cell.controller == point.label]
        assert point.cells == len(mine) == 2
        assert point.harmless == sum(c.z_ratio <= 1.1 for c in mine) / 2
        assert point.better == sum(c.v_z_ratio <= 0.75 for c in mine) / 2


def test_harm_front_without_a_study_is_a_clear_error(tmp_path):
    result = CliRunner().invoke(
        main, ["research", "harm-front", str(tmp_path), "--out", str(tmp_path / "o")]
    )
    assert result.exit_code == 2
    assert "holds no study table" in result.output
