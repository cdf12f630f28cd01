"""Result files (``result_files``): records written and read back, old files without a field."""

import math
from dataclasses import dataclass

import pytest

from analysis.output.result_files import read_records, write_records


@dataclass(frozen=True)
class _Old:
    name: str
    count: int
    value: float
    flag: bool


@dataclass(frozen=True)
class _New:
    name: str
    count: int
    value: float
    flag: bool
    added: float = math.nan


def test_records_round_trip_with_each_fields_type(tmp_path):
    records = [_New("a", 3, 0.25, True, 1.5), _New("b", -1, -2e-9, False, math.inf)]
    path = write_records(tmp_path / "r.csv", records, _New)
    assert read_records(path, _New) == records


def test_a_field_with_a_default_missing_from_an_older_file_reads_as_the_default(tmp_path):
    path = write_records(tmp_path / "r.csv", [_Old("a", 3, 0.25, True)], _Old)
    (record,) = read_records(path, _New)
    assert (record.name, record.count, record.value, record.flag) == ("a", 3, 0.25, True)
    assert math.isnan(record.added)


def test_a_field_without_a_default_missing_from_the_file_is_refused(tmp_path):
    path = write_records(tmp_path / "r.csv", [_Old("a", 3, 0.25, True)], _Old)

    @dataclass(frozen=True)
    class Needs:
        name: str
        needed: float

    with pytest.raises(ValueError, match="lacks column 'needed' of Needs"):
        read_records(path, Needs)
