"""``make mutate``'s report (``benchmarks/mutation.py``) on a hand-made mutmut result: the
counts by mutmut's own exit-code statuses, the score, and the survivors' verdicts; and its
test selection in ``pyproject.toml``."""

import json
import os
import subprocess
import sys
import tomllib

import pytest

from benchmarks import mutation

ROOT = mutation.ROOT


def test_counts_score_and_verdicts_of_a_hand_made_result(tmp_path, monkeypatch):
    mutants = tmp_path / "mutants"
    (mutants / "wbr_dyn" / "estimation").mkdir(parents=True)
    codes = {f"m{k}": 1 for k in range(6)} | {"m6": 36, "m7": 0, "m8": 33, "m9": 34}
    (mutants / "wbr_dyn" / "estimation" / "ground_speed.py.meta").write_text(
        json.dumps({"exit_code_by_key": codes})
    )
    verdicts = tmp_path / "verdicts.toml"
    verdicts.write_text('[m7]\nverdict = "equivalent"\nwhy = "a float never equals it"\n')
    monkeypatch.setattr(mutation, "MUTANTS", mutants)
    monkeypatch.setattr(mutation, "VERDICTS", verdicts)
    monkeypatch.setattr(mutation, "_change", lambda name: f"-a\n+{name}")
    record = mutation.collect()
    entry = record["modules"]["wbr_dyn.estimation.ground_speed"]
    # 6 killed (exit 1), 1 timeout (36), 1 survived (0), 1 no tests (33), 1 skipped (34)
    assert (entry["killed"], entry["timeout"], entry["survived"], entry["no tests"]) == (6, 1, 1, 1)
    assert entry["mutants"] == 10
    assert entry["score"] == pytest.approx(7 / 9)
    survivors = {s["name"]: s for s in record["survivors"]}
    assert set(survivors) == {"m7", "m8"}
    assert survivors["m7"]["verdict"] == "equivalent" and survivors["m8"]["verdict"] == ""
    assert survivors["m8"]["status"] == "no tests"


def test_a_partial_run_reports_only_the_modules_its_patterns_name(tmp_path, monkeypatch):
    mutants = tmp_path / "mutants" / "wbr_dyn" / "model"
    mutants.mkdir(parents=True)
    for name in ("planar_leg", "wsdip"):
        codes = {f"wbr_dyn.model.{name}.x_f__mutmut_{k}": 1 for k in range(3)}
        (mutants / f"{name}.py.meta").write_text(json.dumps({"exit_code_by_key": codes}))
    monkeypatch.setattr(mutation, "MUTANTS", tmp_path / "mutants")
    monkeypatch.setattr(mutation, "VERDICTS", tmp_path / "none.toml")
    assert set(mutation.collect()["modules"]) == {"wbr_dyn.model.planar_leg", "wbr_dyn.model.wsdip"}
    only = mutation.collect(("wbr_dyn.model.wsdip*",))["modules"]
    assert set(only) == {"wbr_dyn.model.wsdip"}


def test_a_partial_run_replaces_its_modules_keeps_the_others_and_drops_the_gone():
    x, y, gone = "wbr_dyn.estimation.ground_speed", "sim.run_status", "analysis.metrics"
    previous = {
        "date": "2026-12-18T19:09:46+00:00",
        "tool": "mutmut 3.10.0",
        "modules": {x: {"score": 0.8}, y: {"score": 0.7}, gone: {"score": 0.75}},
        "survivors": [
            {"name": f"{x}.f__mutmut_1"},
            {"name": f"{y}.g__mutmut_2"},
            {"name": f"{gone}.h__mutmut_3"},
        ],
    }
    record = {
        "modules": {x: {"score": 0.95, "date": "2026-12-22T03:00:00+00:00", "tool": "t"}},
        "survivors": [{"name": f"{x}.f__mutmut_9"}],
    }
    out = mutation.merged(previous, record)
    assert out["modules"][x]["score"] == 0.95  # re-run: the new entry
    # not re-run: kept, dated by the file it came from
    assert out["modules"][y] == {"score": 0.7, "date": previous["date"], "tool": "mutmut 3.10.0"}
    assert gone not in out["modules"]  # no longer in the source tree (moved to analysis.measure)
    assert [s["name"] for s in out["survivors"]] == [f"{y}.g__mutmut_2", f"{x}.f__mutmut_9"]


def test_each_run_is_logged_after_the_earlier_ones():
    """A run's log entry (its patterns, time and count) is appended, never replaces one."""
    first = {"patterns": ["wbr_dyn.model.*"], "seconds": 60.0, "checked": 10}
    second = {"patterns": ["sim.*"], "seconds": 30.0, "checked": 5}
    previous = {"runs": [first], "modules": {}, "survivors": []}
    out = mutation.merged(previous, {"runs": [second], "modules": {}, "survivors": []})
    assert out["runs"] == [first, second]
    assert mutation.merged({}, {"runs": [], "modules": {}, "survivors": []})["runs"] == []


def test_every_committed_verdict_is_equivalent_or_gap_and_says_why():
    """The verdicts file parses (TOML refuses a mutant judged twice), and each verdict
    is one of the two, with its reason."""
    import tomllib

    verdicts = tomllib.loads(mutation.VERDICTS.read_text())
    assert verdicts
    for name, verdict in verdicts.items():
        assert verdict["verdict"] in ("equivalent", "gap"), name
        assert len(verdict["why"]) > 10, name
        assert "__mutmut_" in name, name


def test_make_mutate_runs_every_test_file_of_the_packages_it_mutates():
    """mutmut runs only the test files ``[tool.mutmut]`` selects: a test file of a mutated
    package left out of the selection kills nothing, and its module's survivors are wrong."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["mutmut"]
    selected = set(config["pytest_add_cli_args_test_selection"])
    packages = {pattern.removesuffix("/*") for pattern in config["only_mutate"] if "*" in pattern}
    for package in sorted(packages):
        for path in sorted((ROOT / "tests" / package).glob("test_*.py")):
            assert str(path.relative_to(ROOT)) in selected


@pytest.mark.parametrize(("mutant", "per_test"), [("stats", True), ("", False)])
def test_the_model_tests_build_their_robot_per_test_only_in_mutmuts_mapping_pass(mutant, per_test):
    """mutmut credits what a fixture calls to the first test that builds it: in its pass
    that maps tests to functions (``MUTANT_UNDER_TEST=stats``) each model test builds the
    robot (pytest's setup plan shows scope F, function), elsewhere they share one (S),
    and the other packages' tests share one in both."""
    plan = [sys.executable, "-m", "pytest", "-q", "-p", "no:xdist", "--setup-plan"]
    model, control = (
        "tests/wbr_dyn/model/test_parallelogram.py",
        "tests/wbr_dyn/control/test_travel_guard.py",
    )
    shown = subprocess.run(
        [*plan, model, control],
        cwd=ROOT,
        env={**os.environ, "MUTANT_UNDER_TEST": mutant},
        capture_output=True,
        text=True,
        check=True,
    ).stdout.splitlines()
    built = [
        line.split()[1]
        for line in shown
        if line.split()[:1] == ["SETUP"] and line.split()[2] == "robot"
    ]
    tests = sum("test_parallelogram.py::" in line for line in shown)
    assert tests >= 2 and any("test_travel_guard.py::" in line for line in shown)
    assert built == (["F"] * tests if per_test else ["S"]) + ["S"]  # the second: the others


def test_under_a_mutant_the_tests_run_fastest_first_by_mutmuts_timing(tmp_path):
    """With mutmut's stats beside the run's config (its mutants/ folder) and a mutant
    under test, the collected tests are sorted by their mapped time; without a mutant
    (or in the mapping pass) they keep their order."""
    (tmp_path / "pyproject.toml").write_text("[tool.pytest.ini_options]\n")
    files = [str(ROOT / "tests/wbr_dyn/model/test_planar_leg.py")]

    config = ["--rootdir", str(tmp_path), "-c", str(tmp_path / "pyproject.toml")]

    def collected(mutant: str) -> list[str]:
        shown = subprocess.run(
            [
                sys.executable,
                "-m",
                "pytest",
                "--collect-only",
                "-q",
                "-p",
                "no:xdist",
                *config,
                *files,
            ],
            env={**os.environ, "MUTANT_UNDER_TEST": mutant},
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        return [line for line in shown.splitlines() if "::" in line]

    order = collected("")
    assert len(order) >= 3
    durations = {nodeid: float(len(order) - k) for k, nodeid in enumerate(order)}
    stats = {"duration_by_test": durations}
    (tmp_path / "mutmut-stats.json").write_text(json.dumps(stats))
    assert collected("wbr_dyn.model.orientation.x_f__mutmut_1") == order[::-1]
    assert collected("stats") == collected("") == order


def test_kept_survivors_take_the_verdicts_as_the_file_gives_them_now(tmp_path, monkeypatch):
    verdicts = tmp_path / "verdicts.toml"
    verdicts.write_text('["a.b.x_f__mutmut_1"]\nverdict = "gap"\nwhy = "owed"\n')
    monkeypatch.setattr(mutation, "VERDICTS", verdicts)
    record = {"survivors": [{"name": "a.b.x_f__mutmut_1", "verdict": "", "why": ""}]}
    record["survivors"].append({"name": "a.b.x_f__mutmut_2", "verdict": "gap", "why": "old"})
    mutation.with_verdicts(record)
    assert [(s["verdict"], s["why"]) for s in record["survivors"]] == [("gap", "owed"), ("", "")]
