"""The do-no-harm rule's limit for one causal linear filter of the wheels' path.

As for the causal bound (:mod:`.causal_bound`): with perfect actuation and no
terrain preview, the best a head stabilizer can make of the head is a causal
linear filter H of the wheels' path w, here with ``memory`` seconds of past at
``rate``. The rule of :mod:`.robustness_envelope` holds one controller to all
the envelope's cells at once; for a filter with taps h, in cell c (the
reference r_c and its rate r'_c, the path w_c and its rate w'_c over the
measured window of n_c samples, the simulated baseline's RMSEs Z_c and V_c as
the rule's denominators)

    z_c(h) = ||r_c - H w_c|| / (sqrt(n_c) Z_c),   v_c(h) = ||r'_c - H w'_c|| / (sqrt(n_c) V_c),

whose squares are convex quadratics in h (a cell per run: a study of several
seeds gives each seed's run its own). Per cell:

- **rigid**: h = delta, the wheels' path itself (rigid legs, perfectly servoed);
- **the no-harm filter**: one filter for the whole envelope, the least mean of
  v_c^2 subject to z_c <= ``HARM_MARGIN`` in every cell, fitted on the
  envelope itself: the convex problem is solved through its dual, whose value
  bounds its optimum from below, and the dual's filter is moved towards the
  rigid one until every cell is harmless, whose value bounds it from above;
- **the scheduled filters**: one filter per terrain family, for a controller
  that knows which family it is on: each family's own no-harm filter (the
  same problem over its cells alone), or the whole envelope's where that
  makes more of the family's cells better; harmless in every cell too;
- **held out**: the family's no-harm filter fitted on the family's other cells,
  applied to this one (NaN for a family of one cell): whether a family's
  filter carries to terrain of the family it has not seen; the summary adds
  the schedules of :mod:`.harm_held_out` (by family and speed, and with a
  tighter cap);
- **the cell's limit**: the least v_c of any filter whose z_c stays within the
  margin in every cell, from below (the dual's value): no such filter makes
  a cell whose limit is above ``BETTER_RATIO`` 25% better; and the v_c a
  filter harmless in every cell reaches (from above): one that does not
  exceed ``BETTER_RATIO`` shows the cell can be made 25% better.

The rule asks for v_c <= ``BETTER_RATIO`` in ``BETTER_SHARE`` of the cells from
one filter. That count is no convex problem: the no-harm filter's share is
the share one filter fitted to the envelope reaches, not a bound, and the
cells' limits bound the share only one cell at a time. Every filter but the
held-out ones is fitted on the cells it is rated on.
"""

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from wbr_dyn.exceptions import ParameterError
from wbr_dyn.model.robot_model import RobotModel
from wbr_dyn.run_log import RunLog

from ..bounds.causal_bound import DEFAULT_MEMORY, DEFAULT_RATE, _delays
from ..measure.metrics import logged_window
from ..measure.references import PRIMARY_REFERENCE
from ..output.result_files import write_atomically
from ..studies.robustness_cells import BETTER_RATIO, HARM_MARGIN, study_cells
from ..studies.robustness_envelope import BETTER_SHARE, in_envelope
from ..studies.robustness_summary import runs_by_key
from ..studies.study_table import TABLE, read_study_table
from .harm_held_out import KEYS, HeldOutSchedule, held_out_ratios, held_out_schedules
from .harm_system import HarmSystem
from .quadratic_program import Quadratic, constrained_minimum, mean_quadratic, ratio

RUNS = "runs"  # the study's folder of logs (sim.study.run_task)


@dataclass(frozen=True)
class HarmCell:
    """One cell's ratios to the simulated baseline (module doc)."""

    terrain: str
    family: str
    speed: float  # [m/s]
    baseline_z: float  # [m]
    baseline_v_z: float  # [m/s]
    rigid_z: float  # [-]
    rigid_v_z: float  # [-]
    filter_z: float  # [-] the no-harm filter's
    filter_v_z: float  # [-]
    scheduled_z: float  # [-] the scheduled filters'
    scheduled_v_z: float  # [-]
    held_out_z: float  # [-] the family's filter fitted on its other cells (NaN: none)
    held_out_v_z: float  # [-]
    limit_v_z: float  # [-] the least v_z ratio of a filter harmless in every cell (from below)
    reached_v_z: float  # [-] that of one such filter (from above)


@dataclass(frozen=True)
class HarmBound:
    """The no-harm filter's mean v_z^2 ratio, from below and above, and the set-up."""

    cells: int
    memory: float  # [s]
    rate: float  # [Hz]
    mean_v_z_squared_lower: float  # [-] the dual's value
    mean_v_z_squared_upper: float  # [-] a filter harmless in every cell
    filter_harmless: float  # [-] shares of the no-harm filter's cells
    filter_better: float  # [-]
    scheduled_harmless: float  # [-] shares of the scheduled filters' cells
    scheduled_better: float  # [-]
    rigid_better: float  # [-]
    cells_limited: int  # cells whose limit is above BETTER_RATIO
    cells_reached: int  # cells a filter harmless in every cell makes 25% better, one at a time
    held_out: tuple[HeldOutSchedule, ...]  # the schedules of harm_held_out, fitted without the cell


def _quadratic(delays: np.ndarray, target: np.ndarray, scale: float) -> Quadratic:
    count = len(target)
    weight = 1.0 / (count * scale * scale)
    return Quadratic(
        weight * delays.T @ delays, weight * delays.T @ target, weight * float(target @ target)
    )


def harm_signals(
    log: RunLog,
    robot: RobotModel,
    memory: float = DEFAULT_MEMORY,
    rate: float = DEFAULT_RATE,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """The regressors of a run at ``rate`` over its measured window.

    Returns:
        (delays of w, delays of w', r, r'), the wheels' path being the ``terrain``
        reference; None when the run never reached its terrain.
    """
    found = logged_window(log, robot.parameters.wheel_radius, ("terrain", PRIMARY_REFERENCE))
    if found is None:
        return None
    window, paths = found
    time = log.time
    grid = np.arange(time[0], time[-1], 1.0 / rate)
    inside = np.interp(grid, time, window.astype(float)) > 0.5
    wheel = np.interp(grid, time, paths["terrain"].height)
    reference = np.interp(grid, time, paths[PRIMARY_REFERENCE].height)
    taps = max(1, round(memory * rate))
    delays = _delays(wheel, taps)[inside]
    rates = _delays(np.gradient(wheel, grid), taps)[inside]
    return delays, rates, reference[inside], np.gradient(reference, grid)[inside]


def harm_systems(
    folder: Path, robot: RobotModel, memory: float = DEFAULT_MEMORY, rate: float = DEFAULT_RATE
) -> list[HarmSystem]:
    """Every completed baseline run of the study in ``folder`` inside the envelope, as a cell.

    From its table and logs, with the baseline's z and v_z RMSE (primary reference) above zero.
    """
    if not (Path(folder) / TABLE).is_file():
        raise ParameterError(
            f"{folder} holds no study table ({TABLE}); run `wbr study` with a baseline study "
            "whose keep_logs is true (studies/robustness_logs.toml) and give its folder"
        )
    if not (memory > 0.0 and rate > 0.0):
        raise ParameterError(f"memory and rate must be > 0, got {memory!r} s and {rate!r} Hz")
    rows = read_study_table(folder)
    cells = {
        (cell.terrain, cell.speed): cell
        for cell in study_cells(rows)
        if cell.controller == "baseline" and cell.parameters == ""
    }
    systems = []
    for key, run in runs_by_key(rows).items():
        cell = cells.get((run["terrain"], float(run["speed"])))
        path = Path(folder) / RUNS / f"{key}.npz"
        if cell is None or not in_envelope(cell) or not run["completed"] or not path.is_file():
            continue
        values = run["values"]
        base_z = values.get(("z", "RMSE", PRIMARY_REFERENCE), math.nan)
        base_v = values.get(("v_z", "RMSE", PRIMARY_REFERENCE), math.nan)
        if not (base_z > 0.0 and base_v > 0.0):
            continue
        signals = harm_signals(RunLog.load(path), robot, memory, rate)
        if signals is None:
            continue
        delays, rates, reference, reference_rate = signals
        systems.append(
            HarmSystem(
                run["terrain"],
                cell.family,
                cell.speed,
                base_z,
                base_v,
                _quadratic(delays, reference, base_z),
                _quadratic(rates, reference_rate, base_v),
                rate,
            )
        )
    return sorted(systems, key=lambda s: (s.family, s.terrain, s.speed))


def harm_bound(systems: list[HarmSystem]) -> tuple[list[HarmCell], HarmBound]:
    """The module's figures for every cell of ``systems``, and the no-harm filter's.

    One filter length and rate.
    """
    if not systems:
        raise ParameterError("harm_bound needs at least one cell")
    size, rate = len(systems[0].z.linear), systems[0].rate
    if any((len(s.z.linear), s.rate) != (size, rate) for s in systems):
        raise ParameterError("harm_bound needs every cell's filter at one length and rate")
    memory = size / rate
    rigid = np.zeros(size)
    rigid[0] = 1.0
    cap = HARM_MARGIN**2
    constraints = [s.z for s in systems]
    if max(q(rigid) for q in constraints) > cap:
        raise ParameterError(
            "the rigid legs already break the rule's margin in a cell: no feasible start"
        )
    taps, upper, lower = constrained_minimum(
        mean_quadratic([s.v_z for s in systems]), constraints, cap, rigid
    )
    scheduled = _scheduled(systems, taps, cap, rigid)
    held_out = held_out_ratios(systems, KEYS["family"], HARM_MARGIN, rigid)
    cells = []
    for system, (held_z, held_v) in zip(systems, held_out, strict=True):
        _, reached, limit = constrained_minimum(system.v_z, constraints, cap, rigid)
        own = scheduled[system.family]
        cells.append(
            HarmCell(
                system.terrain,
                system.family,
                system.speed,
                system.baseline_z,
                system.baseline_v_z,
                ratio(system.z, rigid),
                ratio(system.v_z, rigid),
                ratio(system.z, taps),
                ratio(system.v_z, taps),
                ratio(system.z, own),
                ratio(system.v_z, own),
                held_z,
                held_v,
                math.sqrt(max(limit, 0.0)),
                math.sqrt(max(reached, 0.0)),
            )
        )
    count = len(cells)
    summary = HarmBound(
        count,
        memory,
        rate,
        lower,
        upper,
        sum(c.filter_z <= HARM_MARGIN for c in cells) / count,
        sum(c.filter_v_z <= BETTER_RATIO for c in cells) / count,
        sum(c.scheduled_z <= HARM_MARGIN for c in cells) / count,
        sum(c.scheduled_v_z <= BETTER_RATIO for c in cells) / count,
        sum(c.rigid_v_z <= BETTER_RATIO for c in cells) / count,
        sum(c.limit_v_z > BETTER_RATIO for c in cells),
        sum(c.reached_v_z <= BETTER_RATIO for c in cells),
        tuple(held_out_schedules(systems, rigid, held_out)),
    )
    return cells, summary


def _scheduled(
    systems: list[HarmSystem], envelope: np.ndarray, cap: float, rigid: np.ndarray
) -> dict[str, np.ndarray]:
    """Per family, its own no-harm filter's taps, or ``envelope``'s if those do better.

    ``envelope``'s where they make more of the family's cells better (the module doc).
    """
    chosen = {}
    for family in dict.fromkeys(s.family for s in systems):
        mine = [s for s in systems if s.family == family]
        own, _, _ = constrained_minimum(
            mean_quadratic([s.v_z for s in mine]), [s.z for s in mine], cap, rigid
        )

        def better(taps: np.ndarray, mine: list[HarmSystem] = mine) -> int:
            return sum(ratio(s.v_z, taps) <= BETTER_RATIO for s in mine)

        chosen[family] = own if better(own) > better(envelope) else envelope
    return chosen


def write_summary(path: Path, summary: HarmBound) -> Path:
    """``summary`` as JSON, with the rule's target shares beside it."""
    record = {**asdict(summary), "better_share_target": BETTER_SHARE}
    return write_atomically(path, lambda out: out.write(json.dumps(record, indent=2) + "\n"))
