"""What ``wbr tune-k`` found, as plain data (``k_fit.json``) and the tables of it.

The fit (k1, k2 and their errors), per run the estimate's RMSE against the
truth with k = 0, fitted, held out and analytic, and per run the statistics
of the estimate against each force it can be compared with. The console and
the docs render the same tables from the same document.
"""

import json
from pathlib import Path

from .full_model_comparison import ForceSignals, compare
from .k_tuning import KFit, contact_rmse, rmse

RUN_HEADERS = (
    "run",
    "k=0 [N]",
    "fitted [N]",
    "held out [N]",
    "analytic [N]",
    "vs simulator contact, k=0",
    "vs simulator contact, fitted",
)
PAIR_HEADERS = ("run", "pair", "RMSE [N]", "bias [N]", "correlation", "lag [ms]")


def k_document(
    fit: KFit,
    signals: dict[str, ForceSignals],
    analytic: tuple[float, float],
    weight: float,
) -> dict[str, object]:
    """The fit and its checks, run by run."""
    runs = []
    pairs = []
    for name, run in signals.items():
        held_out = fit.cross_validated.get(name, (float("nan"),) * 3)[2]
        runs.append(
            {
                "run": name,
                "uncoupled": rmse(run, fit.truth, 0.0, 0.0),
                "fitted": rmse(run, fit.truth, *fit.k),
                "held_out": held_out,
                "analytic": rmse(run, fit.truth, *analytic),
                "contact_uncoupled": contact_rmse(run, 0.0, 0.0),
                "contact_fitted": contact_rmse(run, *fit.k),
            }
        )
        estimate = run.estimate(*fit.k)
        contact = estimate + run.wheel_weight
        for label, a, b in (
            ("estimate vs Pinocchio through leg", estimate, run.pinocchio_through_leg),
            ("estimate vs simulator through leg", estimate, run.simulator_through_leg),
            ("estimate + m_w g vs simulator low-passed", contact, run.simulator_filtered),
            ("estimate + m_w g vs simulator raw", contact, run.simulator),
            ("Pinocchio vs simulator low-passed", run.pinocchio, run.simulator_filtered),
        ):
            stats = compare(a, b, run.time)
            pairs.append(
                {
                    "run": name,
                    "pair": label,
                    "rmse": stats.rmse,
                    "bias": stats.bias,
                    "correlation": stats.correlation,
                    "lag": stats.lag,
                }
            )
    return {
        "truth": fit.truth,
        "ridge": fit.ridge,
        "leg_weight": fit.leg_weight,
        "k": list(fit.k),
        "standard_error": list(fit.standard_error),
        "jackknife_error": list(fit.jackknife_error),
        "analytic": list(analytic),
        "weight": weight,
        "runs": runs,
        "pairs": pairs,
    }


def write_document(document: dict, path: Path) -> Path:
    """Write ``document`` as JSON to ``path``; the path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(document, indent=1) + "\n", encoding="utf-8")
    return path


def k_sentence(document: dict) -> str:
    """The fit in one line."""
    (k1, k2), (e1, e2) = document["k"], document["jackknife_error"]
    s1, s2 = document["standard_error"]
    a1, a2 = document["analytic"]
    return (
        f"k1 = {k1:.3f} +/- {e1:.3f}, k2 = {k2:.3f} +/- {e2:.3f} (jackknife over runs; "
        f"OLS +/- {s1:.4f}, {s2:.4f}); analytic projection ({a1:g}, {a2:g}); "
        f"truth: {document['truth']}, ridge {document['ridge']:g}"
        + ("; the legs' weight subtracted" if document.get("leg_weight") else "")
    )


def run_rows(document: dict) -> list[tuple[str, ...]]:
    """Per run: RMSE through the leg [N] and as a share of the weight."""
    weight = document["weight"]

    def share(value: float) -> str:
        return f"{value:.2f} ({100 * value / weight:.1f}%)"

    return [
        (
            row["run"],
            share(row["uncoupled"]),
            share(row["fitted"]),
            f"{row['held_out']:.2f}",
            f"{row['analytic']:.2f}",
            share(row["contact_uncoupled"]),
            share(row["contact_fitted"]),
        )
        for row in document["runs"]
    ]


def pair_rows(document: dict) -> list[tuple[str, ...]]:
    """Per run and pair: RMSE, bias, correlation, lag."""
    return [
        (
            row["run"],
            row["pair"],
            f"{row['rmse']:.2f}",
            f"{row['bias']:+.2f}",
            f"{row['correlation']:.3f}",
            f"{1000 * row['lag']:+.0f}",
        )
        for row in document["pairs"]
    ]
