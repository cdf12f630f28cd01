"""Fitting the wheel-coupling gains k1, k2 of eq. (6) against a force truth.

The estimate of the support through the leg is linear in (k1, k2):
estimate = e0 + k1 e1 + k2 e2 (``full_model_comparison.estimate_terms``), so
the least-squares fit to a truth y is exact: minimise |A k - (y - e0)|^2 +
ridge |k - k_analytic|^2 over both legs and every sample of every run.
Uncertainty: the ordinary least-squares standard error (too small: the
residuals are correlated in time) and the jackknife over runs (leave one run
out), which is the one to believe. Cross-validation: each run's RMSE with k
fitted on the others.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from wbr_dyn.exceptions import ParameterError

from ..output.figures import save_figure
from .full_model_comparison import ForceSignals

TRUTHS = ("pinocchio", "simulator")
SETTLED_TIME = 0.5  # [s] samples before this (contacts settling) are left out


def _truth(signals: ForceSignals, truth: str) -> np.ndarray:
    if truth == "pinocchio":
        return signals.pinocchio_through_leg
    if truth == "simulator":
        return signals.simulator_through_leg
    raise ParameterError(f"unknown truth {truth!r}; allowed: {', '.join(TRUTHS)}")


def _system(runs: dict[str, ForceSignals], truth: str) -> tuple[np.ndarray, np.ndarray]:
    rows, targets = [], []
    for signals in runs.values():
        keep = signals.time > SETTLED_TIME
        terms = signals.terms[keep]  # (n, 2, 3)
        rows.append(terms[:, :, 1:].reshape(-1, 2))
        targets.append((_truth(signals, truth)[keep] - terms[:, :, 0]).ravel())
    return np.vstack(rows), np.concatenate(targets)


def _solve(a: np.ndarray, y: np.ndarray, ridge: float, prior: tuple[float, float]) -> np.ndarray:
    normal = a.T @ a + ridge * np.eye(2)
    return np.linalg.solve(normal, a.T @ y + ridge * np.asarray(prior))


def rmse(signals: ForceSignals, truth: str, k1: float, k2: float) -> float:
    """[N] of the estimate against the truth through the leg, both legs."""
    keep = signals.time > SETTLED_TIME
    error = signals.estimate(k1, k2)[keep] - _truth(signals, truth)[keep]
    return float(np.sqrt(np.mean(error**2)))


def contact_rmse(signals: ForceSignals, k1: float, k2: float) -> float:
    """[N] of estimate + wheel weight against the engine's low-passed contact force."""
    keep = signals.time > SETTLED_TIME
    error = signals.estimate(k1, k2)[keep] + signals.wheel_weight - signals.simulator_filtered[keep]
    return float(np.sqrt(np.mean(error**2)))


@dataclass(frozen=True)
class KFit:
    """Fitted gains and how well they do."""

    truth: str
    k: tuple[float, float]
    standard_error: tuple[float, float]  # ordinary least squares
    jackknife_error: tuple[float, float]  # leave one run out
    cross_validated: dict[str, tuple[float, float, float]]  # run -> (k1, k2, held-out RMSE [N])
    ridge: float
    leg_weight: bool = False  # fitted for the estimator that subtracts the legs' weight


def fit_k(
    runs: dict[str, ForceSignals],
    truth: str = "pinocchio",
    ridge: float = 0.0,
    prior: tuple[float, float] = (1.0, 1.0),
    leg_weight: bool = False,
) -> KFit:
    """Least-squares k1, k2 over all ``runs`` (module doc).

    ``leg_weight`` says which estimator the runs' terms are of (recorded in the fit and its gains
    file).
    """
    if not runs:
        raise ParameterError("fitting k1, k2 needs at least one run")
    if ridge < 0.0:
        raise ParameterError(f"ridge must be >= 0, got {ridge!r}")
    a, y = _system(runs, truth)
    k = _solve(a, y, ridge, prior)
    residual = y - a @ k
    dof = max(len(y) - 2, 1)
    covariance = np.linalg.inv(a.T @ a + ridge * np.eye(2)) * float(residual @ residual) / dof
    folds: dict[str, tuple[float, float, float]] = {}
    for held in runs:
        others = {name: signals for name, signals in runs.items() if name != held}
        if not others:
            continue
        k_fold = _solve(*_system(others, truth), ridge, prior)
        folds[held] = (float(k_fold[0]), float(k_fold[1]), rmse(runs[held], truth, *k_fold))
    if len(folds) > 1:
        estimates = np.array([fold[:2] for fold in folds.values()])
        spread = np.sqrt(
            (len(folds) - 1) / len(folds) * np.sum((estimates - estimates.mean(0)) ** 2, axis=0)
        )
    else:
        spread = np.full(2, np.nan)
    return KFit(
        truth=truth,
        k=(float(k[0]), float(k[1])),
        standard_error=tuple(float(s) for s in np.sqrt(np.diag(covariance))),
        jackknife_error=(float(spread[0]), float(spread[1])),
        cross_validated=folds,
        ridge=ridge,
        leg_weight=leg_weight,
    )


def write_gains(fit: KFit, path: Path) -> Path:
    """A config file that ``wbr run --config`` and ``wbr reproduce --config`` accept."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(
        f"# k1, k2 fitted by wbr tune-k against the {fit.truth} truth "
        f"(jackknife +/- {fit.jackknife_error[0]:.3f}, {fit.jackknife_error[1]:.3f})\n"
        "[controller.stabilizer.estimator]\n"
        f"k1 = {fit.k[0]:.6f}\n"
        f"k2 = {fit.k[1]:.6f}\n"
        f"leg_weight = {'true' if fit.leg_weight else 'false'}\n",
        encoding="utf-8",
    )
    return path


def plot_landscape(runs: dict[str, ForceSignals], fit: KFit, path: Path, span: float = 2.0) -> Path:
    """RMSE over a (k1, k2) grid around the fit, the optimum and the analytic value marked."""
    grid = np.linspace(-span, span, 41)
    k1, k2 = np.meshgrid(fit.k[0] + grid, fit.k[1] + grid)
    a, y = _system(runs, fit.truth)
    # |A k - y|^2 for every grid point, from the normal equations.
    ata, aty, yty = a.T @ a, a.T @ y, y @ y
    cost = (
        ata[0, 0] * k1**2
        + 2 * ata[0, 1] * k1 * k2
        + ata[1, 1] * k2**2
        - 2 * (aty[0] * k1 + aty[1] * k2)
        + yty
    )
    figure = Figure(figsize=(5.5, 4.5), layout="constrained")
    axes = figure.subplots()
    contour = axes.contourf(
        k1, k2, np.sqrt(np.maximum(cost, 0.0) / len(y)), levels=30, cmap="viridis"
    )
    figure.colorbar(contour, ax=axes, label="RMSE through the leg [N]")
    axes.plot(*fit.k, "r*", markersize=14, label=f"fit ({fit.k[0]:.2f}, {fit.k[1]:.2f})")
    axes.plot(1.0, 1.0, "wo", label="analytic (1, 1)")
    axes.plot(0.0, 0.0, "ws", label="k1 = k2 = 0")
    axes.set_xlabel("k1 [-]")
    axes.set_ylabel("k2 [-]")
    axes.set_title(f"k1, k2 against the {fit.truth} truth")
    axes.legend(fontsize=8)
    return save_figure(figure, path)


def plot_signals(signals: ForceSignals, fit: KFit, path: Path, title: str) -> Path:
    """The three force signals of the left wheel, and the error histograms."""
    figure = Figure(figsize=(8.0, 6.5), layout="constrained")
    top, bottom = figure.subplots(2, 1)
    keep = signals.time > SETTLED_TIME
    time = signals.time[keep]
    weight = signals.wheel_weight
    top.plot(
        time,
        signals.simulator[keep, 0],
        color="0.75",
        linewidth=0.5,
        label="simulator contact (raw)",
    )
    top.plot(
        time,
        signals.simulator_filtered[keep, 0],
        color="tab:gray",
        label="simulator contact (low-passed)",
    )
    top.plot(time, signals.pinocchio[keep, 0], color="tab:green", label="Pinocchio full model")
    top.plot(
        time,
        signals.estimate(0.0, 0.0)[keep, 0] + weight,
        color="tab:red",
        linewidth=0.9,
        label="estimate, k = 0 (+ wheel weight)",
    )
    top.plot(
        time,
        signals.estimate(*fit.k)[keep, 0] + weight,
        color="tab:blue",
        label="estimate, fitted k (+ wheel weight)",
    )
    top.set_ylim(np.percentile(signals.simulator[keep, 0], [0.5, 99.5]))
    top.set_xlabel("time [s]")
    top.set_ylabel("left wheel vertical force [N]")
    top.set_title(title)
    top.legend(fontsize=7)
    truth = _truth(signals, fit.truth)[keep].ravel()
    for k, label, colour in ((0.0, "k = 0", "tab:red"), (fit.k, "fitted k", "tab:blue")):
        gains = (k, k) if isinstance(k, float) else k
        error = signals.estimate(*gains)[keep].ravel() - truth
        bottom.hist(
            error,
            bins=80,
            alpha=0.5,
            color=colour,
            label=f"{label}: RMSE {np.sqrt(np.mean(error**2)):.2f} N",
        )
    bottom.set_xlabel(f"estimate - {fit.truth} truth through the leg [N]")
    bottom.set_ylabel("samples")
    bottom.legend(fontsize=8)
    return save_figure(figure, path)
