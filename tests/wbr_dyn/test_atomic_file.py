"""Files written whole or not at all (``wbr_dyn.atomic_file``): what a reader sees, the
permissions, and the temporary files a killed writer leaves, removed by the next write
to the folder while a live writer's are kept."""

import os
import signal
import subprocess
import sys

import pytest

from wbr_dyn.atomic_file import atomic_file, host_tag, remove_stale_partials


def test_a_file_appears_whole_with_the_permissions_open_gives(tmp_path):
    target = tmp_path / "result.json"
    with atomic_file(target) as stream:
        stream.write("{}")
        assert not target.exists()  # not until the stream is closed
    assert target.read_text() == "{}"
    umask = os.umask(0)
    os.umask(umask)
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result.json"]


def test_an_error_while_writing_keeps_the_old_file_and_leaves_nothing(tmp_path):
    target = tmp_path / "run.npz"
    target.write_bytes(b"old")
    with pytest.raises(RuntimeError), atomic_file(target, binary=True) as stream:
        stream.write(b"half")
        raise RuntimeError("killed halfway")
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.npz"]


def test_a_dead_writers_partial_is_removed_and_a_live_or_foreign_ones_kept(tmp_path):
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        check=True,
        capture_output=True,
        text=True,
    )
    dead_pid = int(dead.stdout)  # that process has exited
    host = host_tag()
    stale = tmp_path / f".run.npz.{host}.{dead_pid}.abc123.partial"
    live = tmp_path / f".run.npz.{host}.{os.getpid()}.def456.partial"
    foreign = tmp_path / f".run.npz.other-{host}.{dead_pid}.ghi789.partial"
    for path in (stale, live, foreign):
        path.write_bytes(b"x")
    assert remove_stale_partials(tmp_path) == [stale]
    assert live.exists() and foreign.exists()


def test_sigkill_while_saving_leaves_a_partial_that_the_next_write_removes(tmp_path):
    target = tmp_path / "run.npz"
    script = (
        "import os, signal, sys\n"
        "from wbr_dyn.atomic_file import atomic_file\n"
        "with atomic_file(sys.argv[1], binary=True) as stream:\n"
        "    stream.write(b'half a log')\n"
        "    stream.flush()\n"
        "    os.kill(os.getpid(), signal.SIGKILL)\n"
    )
    killed = subprocess.run([sys.executable, "-c", script, str(target)], check=False)
    assert killed.returncode == -signal.SIGKILL
    left = list(tmp_path.glob(".*.partial"))
    assert len(left) == 1 and not target.exists()
    with atomic_file(tmp_path / "next.json") as stream:
        stream.write("{}")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["next.json"]
