"""The generated block of ``docs/robot_logs.md``: the estimator at DIABLO's SDK rate."""

import json

from ..output.tables import table
from .blocks import Sources, block

# The runs `make results` estimates (`wbr estimate`), and the rates, as their files name them.
TERRAINS = ("slope", "rugged", "sine")
RATES = (("1khz", "1 kHz"), ("50hz", "50 Hz"))
SOURCE = "`docs/results/estimate/`, `wbr estimate` on MuJoCo runs (`make results`)"


@block("robot_logs.rates", SOURCE)
def _rates(sources: Sources, _: str) -> str:
    rows = []
    worse = []  # terrains where the 50 Hz estimate is further from the engine than 1 kHz's
    for terrain in TERRAINS:
        errors = {}
        for name, label in RATES:
            path = sources.path(sources.results / "estimate" / f"{terrain}_{name}.json")
            result = json.loads(path.read_text(encoding="utf-8"))
            errors[name] = max(result["estimate_vs_truth"]["rms"])
            rows.append(
                (
                    terrain,
                    label,
                    f"{min(result['reference_mean']):.1f}",
                    f"{max(result['estimate_vs_truth']['rms']):.2f}",
                    f"{max(result['reference_vs_truth']['rms']):.2f}",
                    f"{max(result['estimate_vs_reference']['rms']):.2f}",
                    f"{min(result['table_i_on_ground_share']):.1%}",
                    f"{min(result['force_detector_on_ground_share']):.1%}",
                )
            )
        if errors["50hz"] > errors["1khz"]:
            worse.append(terrain)
    headers = (
        "terrain",
        "rate",
        "load [N]",
        "estimate - engine [N RMS]",
        "reference - engine [N RMS]",
        "estimate - reference [N RMS]",
        "Table I on ground",
        "force detector on ground",
    )
    verdict = (
        f"At 50 Hz the estimate is further from the engine's force than at 1 kHz on "
        f"{', '.join(worse)}."
        if worse
        else "At 50 Hz the estimate is as close to the engine's force as at 1 kHz, or closer, "
        "on every terrain."
    )
    return table(rows, headers) + (
        "\n\nThe worse wheel of each run; the load is the smaller wheel's mean reference "
        f"force. The wheels are on the ground all along in these runs. {verdict}"
    )
