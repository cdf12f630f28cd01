"""The paper's evaluation in two engines, side by side, and where they disagree.

From two reproductions (``wbr reproduce`` in PyBullet and in MuJoCo), all
tables against the primary reference:

- per terrain and controller, each metric's value and improvement over the
  baseline in each engine, and the paper's improvement for its admittance;
- the paper's claims per engine;
- the admittance's contact detection (Table I's false lift-offs: samples the
  detector calls off the ground while both wheels touch) and the
  estimator's F_z error against each engine's own contact force;
- every improvement on which the engines disagree by more than
  ``DISAGREEMENT`` points, beside what differs in the runs: the contact's
  noise, the false lift-offs, the estimator's error, the leg travel.
"""

from ..measure.metrics import METRICS, QUANTITIES, improvement
from ..measure.references import PRIMARY_REFERENCE
from ..reproduction.paper_tables import CLAIMS, PAPER
from ..reproduction.reproduction_report import claim_rows
from ..reproduction.reproduction_results import Reproduction, RunRecord

DISAGREEMENT = 5.0  # [points] of improvement over the baseline

SIDE_HEADERS = (
    "controller",
    "metric",
    "PyBullet",
    "MuJoCo",
    "PyBullet vs baseline",
    "MuJoCo vs baseline",
    "paper vs baseline",
)
CLAIMS_HEADERS = ("terrain", "reference", "PyBullet", "MuJoCo")
CONTACT_HEADERS = (
    "terrain",
    "false lift-offs PyBullet",
    "false lift-offs MuJoCo",
    "F_z error PyBullet [N]",
    "F_z error MuJoCo [N]",
    "contact noise PyBullet [N]",
    "contact noise MuJoCo [N]",
)
DISAGREEMENT_HEADERS = (
    "terrain",
    "controller",
    "metric",
    "PyBullet",
    "MuJoCo",
    "difference [points]",
    "leg travel PyBullet / MuJoCo [mm]",
    "contact noise PyBullet / MuJoCo [N]",
    "without contact detection PyBullet / MuJoCo",
)
UNDETECTED = "no-detection"  # the sweep's admittance whose detector never calls lift-off


def _gains(reproduction: Reproduction, terrain: str, controller: str) -> dict[str, float]:
    """Improvement [%] over the baseline per "quantity metric".

    ``controller`` may name a variant: ``admittance/no-detection``.
    """
    result = reproduction.experiments[terrain]
    baseline = result.metrics[f"{terrain}/baseline"][PRIMARY_REFERENCE]
    mine = result.metrics[f"{terrain}/{controller}"][PRIMARY_REFERENCE]
    return {
        f"{quantity} {metric}": improvement(
            baseline.value(quantity, metric), mine.value(quantity, metric)
        )
        for quantity in QUANTITIES
        for metric in METRICS
    }


def shared_controllers(a: Reproduction, b: Reproduction, terrain: str) -> list[str]:
    """The paper-run controllers (no variants) both reproductions ran on ``terrain``."""

    def names(reproduction: Reproduction) -> list[str]:
        keys = reproduction.experiments[terrain].metrics
        return [key.split("/")[1] for key in keys if key.count("/") == 1]

    theirs = set(names(b))
    return [name for name in names(a) if name in theirs]


def side_by_side_rows(
    pybullet: Reproduction, mujoco: Reproduction, terrain: str
) -> list[tuple[str, ...]]:
    """Per controller and metric: both engines' values and improvements, the paper's."""
    rows = []
    paper = PAPER.get(terrain, {})
    for controller in shared_controllers(pybullet, mujoco, terrain):
        values = [
            r.experiments[terrain].metrics[f"{terrain}/{controller}"][PRIMARY_REFERENCE]
            for r in (pybullet, mujoco)
        ]
        gains = [_gains(r, terrain, controller) for r in (pybullet, mujoco)]
        for quantity, unit in QUANTITIES.items():
            for metric in METRICS:
                name = f"{quantity} {metric}"
                theirs = paper.get((quantity, metric)) if controller == "admittance" else None
                rows.append(
                    (
                        controller,
                        f"{name} [{unit}]",
                        *(f"{v.value(quantity, metric):.4f}" for v in values),
                        *("" if controller == "baseline" else f"{g[name]:+.1f}%" for g in gains),
                        f"{theirs[2]:+.1f}%" if theirs else "",
                    )
                )
    return rows


def claims_by_engine(pybullet: Reproduction, mujoco: Reproduction) -> list[tuple[str, ...]]:
    """Per terrain and reference: "met" or "NOT met" in each engine."""
    a = claim_rows(pybullet.experiments)
    b = {row[:2]: row[-1] for row in claim_rows(mujoco.experiments)}
    return [(*row[:2], row[-1], b.get(row[:2], "-")) for row in a]


def claims_met(reproduction: Reproduction) -> tuple[int, int]:
    """(pairs met, pairs) of terrain and reference."""
    rows = claim_rows(reproduction.experiments)
    return sum(row[-1] == "met" for row in rows), len(rows)


def _run(reproduction: Reproduction, key: str) -> RunRecord | None:
    return next((run for run in reproduction.runs if run.key == key), None)


def false_lift_offs(run: RunRecord) -> float:
    """[-] share of the samples the detector called off the ground while both wheels touched.

    With d the share detected on the ground, t the share truly on it and a the share where
    the two agree, that is P(detected off, truly on) = ((1 - a) + (t - d)) / 2: 1 - a holds
    both kinds of disagreement, t - d their difference.
    """
    return 0.5 * ((1.0 - run.agreement) + (run.true_contact - run.detected_on_ground))


def contact_rows(pybullet: Reproduction, mujoco: Reproduction) -> list[tuple[str, ...]]:
    """Per terrain, the admittance's runs: false lift-offs, F_z error, contact noise."""
    rows = []
    for terrain in pybullet.experiments:
        runs = [_run(r, f"{terrain}/admittance") for r in (pybullet, mujoco)]
        if None in runs:
            continue
        rows.append(
            (
                terrain,
                *(f"{100 * false_lift_offs(run):.1f}%" for run in runs),
                *(f"{run.force_error_rms:.1f}" for run in runs),
                *(f"{run.contact_noise_rms:.1f}" for run in runs),
            )
        )
    return rows


def _undetected(
    pybullet: Reproduction, mujoco: Reproduction, terrain: str, controller: str
) -> tuple[dict[str, float], dict[str, float]] | None:
    """Both engines' improvements of ``controller`` run without contact detection.

    If the reproductions ran it (the sweep's admittance variant).
    """
    key = f"{controller}/{UNDETECTED}"
    if any(f"{terrain}/{key}" not in r.experiments[terrain].metrics for r in (pybullet, mujoco)):
        return None
    return _gains(pybullet, terrain, key), _gains(mujoco, terrain, key)


def disagreement_rows(
    pybullet: Reproduction, mujoco: Reproduction, threshold: float = DISAGREEMENT
) -> list[tuple[str, ...]]:
    """Every improvement over the baseline on which the engines differ by more than ``threshold``.

    With the runs' leg travel and contact noise in each engine, and the same improvement
    without contact detection where it was run.
    """
    rows = []
    for terrain in pybullet.experiments:
        if terrain not in mujoco.experiments:
            continue
        for controller in shared_controllers(pybullet, mujoco, terrain):
            if controller == "baseline":
                continue
            a, b = (_gains(r, terrain, controller) for r in (pybullet, mujoco))
            runs = [_run(r, f"{terrain}/{controller}") for r in (pybullet, mujoco)]
            undetected = _undetected(pybullet, mujoco, terrain, controller)
            for name in a:
                if abs(a[name] - b[name]) <= threshold:
                    continue
                without = " / ".join(f"{g[name]:+.1f}%" for g in undetected) if undetected else "-"
                rows.append(
                    (
                        terrain,
                        controller,
                        name,
                        f"{a[name]:+.1f}%",
                        f"{b[name]:+.1f}%",
                        f"{b[name] - a[name]:+.1f}",
                        " / ".join(f"{1000 * run.travel:.1f}" for run in runs),
                        " / ".join(f"{run.contact_noise_rms:.1f}" for run in runs),
                        without,
                    )
                )
    return rows


def explained_by_detection(
    pybullet: Reproduction, mujoco: Reproduction, threshold: float = DISAGREEMENT
) -> tuple[int, int]:
    """The disagreements that contact detection explains.

    Returns:
        (disagreements that vanish without contact detection, disagreements of controllers
        that were also run without it): the engines agree within ``threshold`` there.
    """
    vanish = total = 0
    for terrain in pybullet.experiments:
        for controller in shared_controllers(pybullet, mujoco, terrain):
            undetected = _undetected(pybullet, mujoco, terrain, controller)
            if controller == "baseline" or undetected is None:
                continue
            a, b = (_gains(r, terrain, controller) for r in (pybullet, mujoco))
            for name in a:
                if abs(a[name] - b[name]) > threshold:
                    total += 1
                    vanish += abs(undetected[0][name] - undetected[1][name]) <= threshold
    return vanish, total


def claim_metrics() -> str:
    """The claimed metrics, for sentences."""
    return ", ".join(f"{q} {m}" for q, m in CLAIMS)
