"""Run logs: round trip, atomic writes, corrupt and foreign files."""

import json
import zipfile

import numpy as np
import pytest

from wbr_dyn.exceptions import RunLogError
from wbr_dyn.run_log import SCHEMA_VERSION, RunLog


def sample_log(status="completed"):
    time = np.arange(5) * 0.001
    return RunLog(
        {"time": time, "head_position": np.ones((5, 3)), "pitch": np.linspace(0, 1, 5)},
        {"controller": "baseline", "seed": 3, "parameters": {"a": 1.5}},
        status,
    )


def test_round_trip(tmp_path):
    log = sample_log("fell")
    path = log.save(tmp_path / "runs" / "run.npz")
    loaded = RunLog.load(path)
    assert loaded.status == "fell"
    assert loaded.metadata == log.metadata
    for name, values in log.channels.items():
        np.testing.assert_array_equal(loaded[name], values)


def test_save_leaves_no_temporary_file(tmp_path):
    sample_log().save(tmp_path / "run.npz")
    assert [p.name for p in tmp_path.iterdir()] == ["run.npz"]


def test_failed_save_keeps_the_old_file_and_no_partial_one(tmp_path, monkeypatch):
    path = sample_log().save(tmp_path / "run.npz")
    before = path.read_bytes()

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(np, "savez", broken)
    with pytest.raises(OSError, match="disk full"):
        sample_log("fell").save(path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["run.npz"]


def test_missing_channel_is_named(tmp_path):
    with pytest.raises(RunLogError, match="no channel 'speed'"):
        sample_log()["speed"]


def test_mismatched_lengths_are_refused():
    with pytest.raises(RunLogError, match="'pitch' has 4 samples"):
        RunLog({"time": np.zeros(5), "pitch": np.zeros(4)})


def test_unknown_status_is_refused():
    with pytest.raises(RunLogError, match="status"):
        sample_log("exploded")


def test_not_an_npz(tmp_path):
    path = tmp_path / "run.npz"
    path.write_text("hello")
    with pytest.raises(RunLogError, match=r"corrupt or not an \.npz"):
        RunLog.load(path)


def test_truncated_file(tmp_path):
    path = sample_log().save(tmp_path / "run.npz")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(RunLogError, match="cannot read run log"):
        RunLog.load(path)


def test_foreign_npz(tmp_path):
    path = tmp_path / "other.npz"
    np.savez(path, x=np.zeros(3))
    with pytest.raises(RunLogError, match="not a wbr-dyn run log"):
        RunLog.load(path)


def test_future_schema_version(tmp_path):
    path = sample_log().save(tmp_path / "run.npz")
    with zipfile.ZipFile(path) as archive:
        arrays = {name[:-4]: np.load(archive.open(name)) for name in archive.namelist()}
    document = json.loads(str(arrays["__metadata__"]))
    document["schema_version"] = SCHEMA_VERSION + 1
    arrays["__metadata__"] = np.array(json.dumps(document))
    np.savez(path, **arrays)
    with pytest.raises(RunLogError, match="schema version"):
        RunLog.load(path)


def test_missing_file(tmp_path):
    with pytest.raises(RunLogError, match="not found"):
        RunLog.load(tmp_path / "absent.npz")


def test_wrong_suffix(tmp_path):
    with pytest.raises(RunLogError, match=r"\.npz"):
        sample_log().save(tmp_path / "run.csv")
