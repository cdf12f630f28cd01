"""The generated blocks of ``docs/engines.md``: PyBullet and MuJoCo side by side."""

from ..engines.engine_side_by_side import (
    CLAIMS_HEADERS,
    CONTACT_HEADERS,
    DISAGREEMENT,
    DISAGREEMENT_HEADERS,
    SIDE_HEADERS,
    claims_by_engine,
    claims_met,
    contact_rows,
    disagreement_rows,
    explained_by_detection,
    shared_controllers,
    side_by_side_rows,
)
from ..output.tables import table
from ..reproduction.paper_tables import EXPERIMENTS
from .blocks import REPRODUCTION, Sources, block

CHECK = "`docs/results/engines.json`, `wbr engines` (`make results`)"
BOTH = (
    f"`docs/results/reproduction/` and `docs/results/mujoco/reproduction/`, {REPRODUCTION} "
    "and `wbr reproduce --simulator mujoco`"
)


def _both(sources: Sources):
    return sources.reproduction, sources.engine("mujoco").reproduction


@block("engines.stance", CHECK)
def _stance(sources: Sources, _: str) -> str:
    rows = [
        (
            check["simulator"],
            f"{check['leg_length']:.3f}",
            f"{check['reference'][2]:.2f}",
            f"{check['measured'][2]:.2f}",
            f"{max(abs(v) for v in check['measured'][0::3]):.3f}",
            f"{check['error']:.3f}",
            f"{1000 * check['sink']:.2f}",
        )
        for check in sources.engines["stance"]
    ]
    headers = (
        "engine",
        "leg length [m]",
        "Pinocchio F_z per wheel [N]",
        "engine F_z, left [N]",
        "engine |F_x| [N]",
        "largest error [N]",
        "tyre sink [mm]",
    )
    return table(rows, headers)


@block("engines.runs", CHECK)
def _runs(sources: Sources, _: str) -> str:
    runs = sources.engines["runs"]
    labels = {
        "touchdown_s": ("drop: both wheels touch", "s", 1.0, ".3f"),
        "peak_normal_force_N": ("drop: peak total normal force", "N", 1.0, ".0f"),
        "lowest_head_z_m": ("drop: lowest head height", "mm", 1000.0, ".1f"),
        "settled_head_z_m": ("drop: settled head height", "mm", 1000.0, ".1f"),
        "top_speed_mps": ("drive and stop: top speed", "m/s", 1.0, ".3f"),
        "stopping_distance_m": ("drive and stop: distance after the stop", "mm", 1000.0, ".1f"),
        "max_pitch_rad": ("drive and stop: largest pitch", "mrad", 1000.0, ".2f"),
    }
    rows = []
    for engines in runs.values():
        for key, (label, unit, scale, spec) in labels.items():
            if key not in engines["pybullet"]:
                continue
            a, b = (scale * engines[e][key] for e in ("pybullet", "mujoco"))
            rows.append((label, unit, format(a, spec), format(b, spec), format(b - a, "+" + spec)))
    titles = {"drop": "drop", "coast": "drive and stop"}
    for name, difference in sources.engines["differences"].items():
        name = titles.get(name, name)
        rows.append(
            (
                f"{name}: head height, sample by sample",
                "mm",
                "",
                "",
                f"{1000 * difference['head_z_rms_m']:.2f} RMS, "
                f"{1000 * difference['head_z_max_m']:.2f} at most",
            )
        )
        rows.append(
            (
                f"{name}: forward speed, sample by sample",
                "m/s",
                "",
                "",
                f"{difference['head_speed_rms_mps']:.4f} RMS, "
                f"{difference['head_speed_max_mps']:.4f} at most",
            )
        )
    versions = sources.engines["engines"]
    return f"PyBullet {versions['pybullet']}, MuJoCo {versions['mujoco']}:\n\n" + table(
        rows, ("quantity", "unit", "PyBullet", "MuJoCo", "MuJoCo - PyBullet")
    )


@block("engines.verdict", BOTH)
def _verdict(sources: Sources, _: str) -> str:
    parts = []
    for name, reproduction in zip(("PyBullet", "MuJoCo"), _both(sources), strict=True):
        met, pairs = claims_met(reproduction)
        verdict = "reproduces" if met == pairs else "does not reproduce"
        parts.append(
            f"in {name} the admittance {verdict} the paper's claims "
            f"(met in {met} of {pairs} terrain and reference pairs)"
        )
    return "Measured: " + "; ".join(parts) + "."


@block("engines.claims", BOTH)
def _claims(sources: Sources, _: str) -> str:
    return table(claims_by_engine(*_both(sources)), CLAIMS_HEADERS)


@block("engines.side", BOTH)
def _side(sources: Sources, terrain: str) -> str:
    title = EXPERIMENTS.get(terrain, f"Terrain {terrain}")
    return f"{title}:\n\n" + table(side_by_side_rows(*_both(sources), terrain), SIDE_HEADERS)


@block("engines.contacts", BOTH)
def _contacts(sources: Sources, _: str) -> str:
    return table(contact_rows(*_both(sources)), CONTACT_HEADERS)


@block("engines.disagreements", BOTH)
def _disagreements(sources: Sources, _: str) -> str:
    rows = disagreement_rows(*_both(sources))
    if not rows:
        return f"No improvement differs between the engines by more than {DISAGREEMENT:g} points."
    vanish, total = explained_by_detection(*_both(sources))
    pybullet, mujoco = _both(sources)
    everyone = {
        name
        for terrain in pybullet.experiments
        for name in shared_controllers(pybullet, mujoco, terrain)
        if name != "baseline"
    }
    disagreeing = sorted({row[1] for row in rows})
    agreeing = sorted(everyone - set(disagreeing))
    return (
        f"{len(rows)} improvements differ between the engines by more than "
        f"{DISAGREEMENT:g} points, all of them of: {', '.join(disagreeing)}; "
        f"{', '.join(agreeing) or 'no other controller'} agree within {DISAGREEMENT:g} "
        f"points on every metric and terrain. Of the {total} disagreements whose controller "
        f"was also run without contact detection, {vanish} agree within "
        f"{DISAGREEMENT:g} points there:\n\n" + table(rows, DISAGREEMENT_HEADERS)
    )
