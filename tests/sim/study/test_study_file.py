"""Study files, parameter spaces, terrain families, run keys and the objective, checked
against hand-derived cases (no simulation)."""

import json
import math
import re
import textwrap
from pathlib import Path

import numpy as np
import pyarrow
import pyarrow.parquet
import pytest

from analysis.docs.study_blocks import hybrid_best_against_shipped
from analysis.studies.study_report import load_study_files
from sim.study.objective import Objective, objective_from
from sim.study.parameter_space import parameter_spec
from sim.study.run_spec import RunSpec
from sim.study.study_file import load_study, recorded_robot
from sim.study.study_runner import check_study
from sim.study.terrain_cases import terrain_cases
from sim.study.trials import json_trial
from wbr_dyn.control.skyhook import SkyhookParameters
from wbr_dyn.exceptions import ParameterError, TerrainError
from wbr_dyn.model.robot_source import RobotSource

MINIMAL = """
controllers = ["hybrid-suspension"]
[terrains]
train = ["flat"]
"""


def _study(tmp_path, text):
    path = tmp_path / "study.toml"
    path.write_text(textwrap.dedent(text))
    return load_study(path)


def test_a_minimal_study_takes_the_documented_defaults(tmp_path):
    study = _study(tmp_path, MINIMAL)
    assert study.name == "study" and study.mode == "grid"
    assert study.seeds == (0,) and study.speeds == (None,)
    assert study.objective.label == "mean z RMSE (lowpass) / baseline"
    assert study.keep_logs and not study.holdout


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("colour = 1\n" + MINIMAL, "unknown keys ['colour']"),
        ('mode = "sweep"\n' + MINIMAL, "mode 'sweep' is unknown; allowed: grid, random, optimize"),
        (MINIMAL.replace("hybrid-suspension", "nope"), "nope"),
        ('mode = "random"\n' + MINIMAL, "a random study needs [parameters]"),
        ("seeds = [-1]\n" + MINIMAL, "seeds must be >= 0"),
        (MINIMAL + '[objective]\nmetric = "RMS"\n', "objective.metric 'RMS' is unknown"),
        (MINIMAL + '[objective]\nrelative_to = "hybrid-suspension"\n', "is also studied"),
        (MINIMAL + '[search]\nsampler = "cmaes"\n', "search.sampler 'cmaes' is unknown"),
        (MINIMAL.replace('train = ["flat"]', 'test = ["flat"]'), "[terrains] needs train"),
        (MINIMAL.replace('"flat"', '"flat", "flat"'), "names a terrain twice: flat"),
    ],
)
def test_bad_study_files_are_refused_with_what_was_wrong(tmp_path, text, message):
    with pytest.raises(
        ParameterError, match=".*" + message.replace("[", r"\[").replace("]", r"\]")
    ):
        _study(tmp_path, text)


SKYHOOK = "controller.skyhook.passive_damping"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            MINIMAL.replace(
                '"flat"', '{ kind = "rugged", seed = ' + str(list(range(400))) + " }"
            ).replace(
                "[terrains]",
                "[parameters]\n"
                + f'"{SKYHOOK}" = {{ low = 10.0, high = 900.0, count = 300 }}\n[terrains]',
            ),
            "the study asks for 120000 runs; a study may have at most MAX_RUNS = 100000",
        ),
        (
            MINIMAL.replace(
                '"flat"',
                '{ kind = "rugged", seed = [0, 1], extent = '
                + str([3.0 + i for i in range(400)])
                + ", bump_height = "
                + str([0.01 + 0.0001 * i for i in range(300)])
                + " }",
            ),
            "make 240000 terrains; a study may have at most MAX_RUNS = 100000",
        ),
        (
            MINIMAL.replace(
                "[terrains]",
                "[parameters]\n"
                + f'"{SKYHOOK}" = {{ low = 1.0, high = 2.0, count = 1000000000 }}'
                + "\n[terrains]",
            ),
            "count = 1000000000 is more than a study's MAX_RUNS = 100000 runs",
        ),
        (
            'mode = "random"\n' + MINIMAL + "[search]\ntrials = 1000000000000\n"
            f'[parameters]\n"{SKYHOOK}" = [150.0, 300.0]\n',
            "search.trials = 1000000000000 is more than a study's MAX_RUNS = 100000 runs",
        ),
    ],
    ids=["grid of runs", "terrain family", "range count", "search trials"],
)
def test_a_study_too_large_is_refused_before_it_is_expanded(tmp_path, text, message):
    with pytest.raises(ParameterError, match=re.escape(message)):
        _study(tmp_path, text)


def test_a_bad_terrain_family_parameter_is_a_terrain_error(tmp_path):
    with pytest.raises(TerrainError, match="no parameter 'height'"):
        terrain_cases([{"kind": "step", "height": [0.01]}], tmp_path, "here")


def test_families_expand_to_every_combination_with_readable_labels(tmp_path):
    cases = terrain_cases(
        ["slope", {"kind": "sine", "wavelength": [0.5, 2.0], "amplitude": [0.02, 0.04, 0.06]}],
        tmp_path,
        "here",
    )
    assert len(cases) == 1 + 2 * 3
    assert cases[1].label == "sine[wavelength=0.5,amplitude=0.02]"
    built = cases[-1].resolve()
    assert (built.wavelength, built.amplitude) == (2.0, 0.06)
    assert cases[0].resolve() == "slope"
    sided = terrain_cases([{"kind": "step", "side": "left", "step_height": [0.02]}], tmp_path, "h")
    assert sided[0].label == "step[side=left,step_height=0.02]"
    assert sided[0].resolve().varies_across_y


def test_a_grid_range_is_evenly_or_geometrically_spaced():
    assert parameter_spec("a", {"low": 1.0, "high": 3.0, "count": 3}, "f").grid_values() == (
        1.0,
        2.0,
        3.0,
    )
    geometric = parameter_spec("a", {"low": 1.0, "high": 100.0, "count": 3, "log": True}, "f")
    assert geometric.grid_values() == pytest.approx((1.0, 10.0, 100.0))
    whole = parameter_spec("a", {"low": 1, "high": 4, "count": 4, "integer": True}, "f")
    assert whole.grid_values() == (1, 2, 3, 4)


def test_a_distribution_has_no_grid_and_its_draws_follow_it():
    normal = parameter_spec("mass", {"mean": 2.0, "std": 0.5}, "f")
    with pytest.raises(ParameterError, match="a grid needs finite values"):
        normal.grid_values()
    rng = np.random.default_rng(1)
    draws = np.array([normal.sample(rng) for _ in range(20000)])
    # the mean within 4 standard errors (0.5 / sqrt(20000) = 0.0035), the std within 2%
    assert abs(draws.mean() - 2.0) < 0.015 and abs(draws.std() - 0.5) < 0.01
    log_uniform = parameter_spec("k", {"low": 1.0, "high": 100.0, "log": True}, "f")
    logs = np.log10([log_uniform.sample(rng) for _ in range(20000)])
    assert logs.min() >= 0.0 and logs.max() <= 2.0 and abs(np.median(logs) - 1.0) < 0.03


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ([], "empty list"),
        ({"low": 2.0, "high": 1.0}, "needs low < high"),
        ({"low": 0.0, "high": 1.0, "log": True}, "needs low > 0"),
        ({"low": 0.0, "high": 1.0, "count": 1}, "count must be an integer >= 2"),
        ({"mean": 1.0, "std": 0.0}, "std must be > 0"),
        ({"low": 0.0, "high": 1.0, "steps": 3}, "unknown keys"),
        ("fast", "must be a list, a range"),
    ],
)
def test_bad_parameter_values_are_refused(value, message):
    with pytest.raises(ParameterError, match=message):
        parameter_spec("controller.x", value, "study.toml")


def _spec(**changes):
    case = terrain_cases(["rugged"], ".", "here")[0]
    values = {"terrain": case, "controller": "baseline", "parameters": (("a.b", 1.0),), "seed": 0}
    values.update(changes)
    return RunSpec(**values)


def test_a_run_key_changes_with_everything_the_run_depends_on_and_nothing_else():
    base = _spec().key("code")
    assert _spec().key("code") == base
    other_terrain = terrain_cases(["sine"], ".", "here")[0]
    changed = [
        _spec(terrain=other_terrain).key("code"),
        _spec(controller="skyhook").key("code"),
        _spec(parameters=(("a.b", 2.0),)).key("code"),
        _spec(seed=1).key("code"),
        _spec(speed=0.4).key("code"),
        _spec().key("other code"),
    ]
    assert len({base, *changed}) == 1 + len(changed)


def test_a_terrain_file_is_keyed_by_its_content(tmp_path):
    path = tmp_path / "ground.toml"
    path.write_text('kind = "step"\nstep_height = 0.02\n')
    first = RunSpec(terrain_cases([path.name], tmp_path, "here")[0], "baseline").key("c")
    path.write_text('kind = "step"\nstep_height = 0.03\n')
    second = RunSpec(terrain_cases([path.name], tmp_path, "here")[0], "baseline").key("c")
    assert first != second


def _result(value, status="completed", outcome="ok"):
    row = {"quantity": "z", "metric": "RMSE", "reference": "lowpass", "value": value}
    return {"outcome": outcome, "status": status, "rows": [row]}


def test_the_objective_divides_by_the_reference_run_and_aggregates():
    relative = Objective(aggregate="max")
    assert relative.run_value(_result(0.002), _result(0.004)) == pytest.approx(0.5)
    assert relative.combine([0.5, 0.8, 0.6]) == 0.8
    assert Objective(aggregate="median").combine([0.5, 0.8, 0.6]) == 0.6
    absolute = Objective(relative_to="")
    assert absolute.run_value(_result(0.002), None) == 0.002


def test_an_objective_of_two_quantities_is_the_mean_of_their_ratios():
    both = objective_from({"quantity": ["z", "v_z"]}, "here")
    assert both.label == "mean z+v_z RMSE (lowpass) / baseline"
    run, base = _result(0.002), _result(0.004)
    run["rows"].append({**run["rows"][0], "quantity": "v_z", "value": 0.03})
    base["rows"].append({**base["rows"][0], "quantity": "v_z", "value": 0.02})
    assert both.run_value(run, base) == pytest.approx((0.5 + 1.5) / 2)
    assert objective_from({"quantity": ["z"]}, "here") == Objective()
    for bad in (["z", "z"], [], ["z", "travel"]):
        with pytest.raises(ParameterError, match=r"objective\.quantity"):
            objective_from({"quantity": bad}, "here")


def test_a_run_that_fell_or_failed_makes_its_trial_infinite():
    objective = Objective()
    assert objective.run_value(_result(0.001, status="fell"), _result(0.004)) == math.inf
    assert objective.run_value(_result(0.001, outcome="failed"), _result(0.004)) == math.inf
    assert objective.run_value(_result(0.001), _result(0.004, outcome="failed")) == math.inf
    assert objective.combine([0.5, math.inf]) == math.inf


def test_trials_json_writes_an_infinite_objective_as_null_with_why_and_reads_it_back(tmp_path):
    records = [
        json_trial({"set": "train", "objective": v, "runs": [{"key": "a", "value": v}]})
        for v in (math.inf, math.nan, 0.5)
    ]
    text = json.dumps({"trials": records}, allow_nan=False)  # standard JSON: no Infinity
    assert records[0]["objective_status"] == "infinite: a run did not complete"
    run = records[1]["runs"][0]
    assert run["value"] is None and run["value_status"].startswith("undefined")
    (tmp_path / "study.json").write_text("{}")
    (tmp_path / "trials.json").write_text(text)
    pyarrow.parquet.write_table(pyarrow.table({"key": ["a"]}), tmp_path / "table.parquet")
    _, trials, _ = load_study_files(tmp_path)
    assert trials[0]["objective"] == math.inf and trials[0]["runs"][0]["value"] == math.inf
    assert math.isnan(trials[1]["objective"]) and trials[2]["objective"] == 0.5


ROOT = Path(__file__).resolve().parents[3]


@pytest.mark.parametrize("path", sorted((ROOT / "studies").glob("*.toml")), ids=lambda p: p.stem)
def test_every_shipped_study_parses_and_its_parameters_check_before_any_run(path):
    check_study(load_study(path))


def test_the_hybrid_studys_best_is_the_shipped_gains_and_scores_as_its_default():
    """``studies/hybrid_gains.toml`` (its results as `make results` wrote them): the
    grid's best point is ``SkyhookParameters.hybrid()``, and set by name its runs give
    exactly the objective of the default trial's (the same physics through the
    overrides)."""
    folder = ROOT / "docs" / "results" / "studies" / "hybrid_gains"
    trials = json.loads((folder / "trials.json").read_text())["trials"]
    shipped = SkyhookParameters.hybrid()
    train = [trial for trial in trials if trial["set"] == "train"]
    point = [
        trial
        for trial in train
        if trial["parameters"]
        and all(
            math.isclose(value, getattr(shipped, name.removeprefix("controller.skyhook.")))
            for name, value in trial["parameters"].items()
        )
    ]
    default = [trial for trial in train if trial["label"] == "default"]
    assert len(point) == 1 and len(default) == 1
    assert point[0]["objective"] == default[0]["objective"]
    compared = hybrid_best_against_shipped(trials)
    assert len(compared) == 4 and all(equal for *_, equal in compared), compared


def test_a_study_names_an_installed_description_packages_robot(tmp_path):
    upkie_description = pytest.importorskip("upkie_description")
    study = _study(tmp_path, 'robot = "python:upkie_description"\n' + MINIMAL)
    assert Path(study.robot.urdf) == Path(upkie_description.URDF_PATH).resolve()
    assert recorded_robot(study.path.read_text()) == study.robot
    # a URDF path's folder is not recorded, so the study's text alone cannot find it
    assert recorded_robot('robot = "urdf/upkie.urdf"\n' + MINIMAL) is None
    assert recorded_robot(MINIMAL) == RobotSource()


@pytest.mark.parametrize(
    ("robot", "message"),
    [
        ("python:no_such_description", "no Python package 'no_such_description'"),
        ("python:json", "no URDF_PATH naming a file"),
        ("", "robot must be a URDF path or python:MODULE"),
    ],
)
def test_a_bad_python_robot_is_refused_with_what_was_wrong(tmp_path, robot, message):
    with pytest.raises(ParameterError, match=message):
        _study(tmp_path, f'robot = "{robot}"\n' + MINIMAL)
