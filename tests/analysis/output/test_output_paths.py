"""Output paths checked before a command starts (``analysis.output.output_paths``), on
hand-built folders: what is refused, why, and that checking leaves nothing behind."""

import os
import sys
from pathlib import Path

import pytest

from analysis.output.output_paths import output_problem


def test_a_new_nested_path_in_a_writable_folder_passes_and_nothing_is_created(tmp_path):
    assert output_problem(tmp_path / "a" / "b" / "run.npz", folder=False) is None
    assert output_problem(tmp_path / "a" / "b", folder=True) is None
    assert list(tmp_path.iterdir()) == []


def test_a_path_below_a_file_cannot_be_created(tmp_path):
    blocker = tmp_path / "somefile.txt"
    blocker.write_text("x")
    assert output_problem(blocker / "x.npz", folder=False) == (
        f"cannot be created: {blocker} is a file"
    )
    assert output_problem(blocker / "deeper" / "out", folder=True) == (
        f"cannot be created: {blocker} is a file"
    )


def test_a_file_is_not_a_folder_and_a_folder_is_not_a_file(tmp_path):
    existing = tmp_path / "results.md"
    existing.write_text("x")
    assert output_problem(existing, folder=True) == "is a file, not a folder"
    assert output_problem(tmp_path, folder=False) == "is a folder, not a file"
    assert output_problem(existing, folder=False) is None  # overwritten, as documented


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux's /proc")
def test_a_folder_that_refuses_new_files_is_found_by_trying_one():
    # /proc grants root every permission bit and still refuses new files
    assert output_problem(Path("/proc/x/run.npz"), folder=False) == (
        "cannot be written: the folder /proc is not writable"
    )


@pytest.mark.skipif(
    sys.platform == "win32" or os.geteuid() == 0, reason="root writes a read-only folder"
)
def test_a_read_only_folder_is_refused(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o555)
    try:
        assert output_problem(locked / "run.npz", folder=False) == (
            f"cannot be written: the folder {locked} is not writable"
        )
    finally:
        locked.chmod(0o755)
