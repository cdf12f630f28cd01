"""Memory stays bounded for every terrain: each kind at the size limit of its ground
(``world.max_ground_samples``) runs in a fresh process whose peak RSS is measured,
and one past it is refused before any ground is built. The short form (CI) runs the
two height-field cases, a profile and a grid; the slow form every kind.
"""

import json
import re
import subprocess
import sys

import pytest

from sim.backends.ground import check_ground_size, ground_samples
from sim.world_parameters import WorldParameters
from wbr_dyn.exceptions import ParameterError, TerrainError
from wbr_dyn.terrain.files import terrain_from_record
from wbr_dyn.terrain.kinds import MAX_LENGTH, MAX_SAMPLES

LIMIT = WorldParameters().max_ground_samples
RSS_LIMIT = 1.2 * 2**30  # [B] stated in world_parameters.py: PyBullet's ~1.4 kB a height
GRID_COLUMNS = LIMIT // 25 - 500  # 25 rows 5 cm apart across the 1.2 m ground


def _largest(record, field, ceiling):
    """``record`` with ``field`` the largest value whose ground fits the limit."""
    low, high = 1, ceiling
    while low < high:  # bisection on the ground's size, which grows with the field
        middle = (low + high + 1) // 2
        terrain = terrain_from_record({**record, field: middle})
        if ground_samples(terrain, WorldParameters()) <= LIMIT:
            low = middle
        else:
            high = middle - 1
    return {**record, field: low}


AT_LIMIT = {
    "sine": lambda: _largest({"kind": "sine"}, "cycles", 10_000),
    "rugged": lambda: _largest({"kind": "rugged"}, "extent", 10_000),
    "slope": lambda: _largest({"kind": "slope"}, "top_length", 10_000),
    "step": lambda: _largest({"kind": "step", "step_height": 0.02}, "top_length", 10_000),
    "ledge": lambda: _largest({"kind": "ledge", "ledge_height": 0.02}, "run_out", 10_000),
}
SHORT = ("sine", "grid")
SCRIPT = """
import json, resource, sys
import numpy as np
from sim.runner import run
from wbr_dyn.terrain.files import terrain_from_record
from wbr_dyn.terrain.kinds import GridTerrain
record = json.loads(sys.argv[1])
if record["kind"] == "grid":
    rng = np.random.default_rng(0)
    heights = rng.uniform(0.0, 0.02, (2, record["columns"]))
    rows = tuple(map(tuple, heights))
    terrain = GridTerrain(heights=rows, spacing=(0.01, 1.2), origin=(0.0, -0.6))
else:
    terrain = terrain_from_record(record)
log = run(terrain, "baseline", {"scenario.duration": 0.05, "world.simulator": sys.argv[2]})
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
"""


def _peak_rss(record, simulator="pybullet"):
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT, json.dumps(record), simulator],
        check=True,
        capture_output=True,
        text=True,
    )
    return int(done.stdout.split()[-1])


def _record(kind):
    return {"kind": "grid", "columns": GRID_COLUMNS} if kind == "grid" else AT_LIMIT[kind]()


@pytest.mark.parametrize(
    "kind",
    [pytest.param(k, marks=() if k in SHORT else pytest.mark.slow) for k in (*AT_LIMIT, "grid")],
)
def test_a_terrain_at_its_grounds_limit_runs_within_the_stated_memory(kind):
    record = _record(kind)
    assert _peak_rss(record) < RSS_LIMIT, record


def test_one_sample_past_the_limit_is_refused_before_any_ground_is_built():
    record = AT_LIMIT["sine"]()
    longer = terrain_from_record({**record, "cycles": record["cycles"] + 1})
    with pytest.raises(ParameterError, match=r"world\.max_ground_samples = 500000"):
        check_ground_size(longer, WorldParameters())


@pytest.mark.parametrize(
    ("record", "message"),
    [
        ({"kind": "rugged", "extent": 1e7}, f"at most MAX_LENGTH = {MAX_LENGTH:g} m"),
        ({"kind": "sine", "cycles": 100_000_000}, "more than a run can drive"),
        ({"kind": "rugged", "spacing": 1e-9}, f"more than MAX_SAMPLES = {MAX_SAMPLES}"),
    ],
    ids=["rugged extent 1e7", "sine cycles 1e8", "rugged spacing 1 nm"],
)
def test_a_terrain_too_long_or_too_fine_is_refused_on_construction(record, message):
    with pytest.raises(TerrainError, match=re.escape(message)):
        terrain_from_record(record)
