"""Section 5.1: the measured exponents of N against the achieved accuracy, the guarantee
E[J(K_hat) - J*] <= eta, and the figure of the first- against zeroth-order comparison
(:func:`verify.beyond.zeroth_order.run_comparison`).

Slopes.  N is set by each method's parameter rule, so N against the *target* eta is deterministic
(``prescribed`` slope, reported).  The measured slope is that of log10 N against log10 of the
*achieved* accuracy G(eta) = mean over seeds of J(K_hat) - J*, with a 95% percentile-bootstrap
interval resampling seeds (scipy.stats.bootstrap, vectorized); the ``tilde`` slope divides out the
log(1/eta) factor of n*, the ``raw`` slope keeps it (see :mod:`verify.beyond.zeroth_order`).

Example
-------
>>> from verify.beyond.zeroth_order import run_comparison
>>> r = run_comparison("quick", seed=0, densities=("D3",))          # doctest: +SKIP
>>> tilde_slope(r.run("D3", "zeroth_order_literature")).slope < -1.5  # doctest: +SKIP
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy  # scipy.stats: loaded on first use (scipy's lazy submodules), its import costs 0.3 s

from verify.beyond.zeroth_order import (
    DENSITIES,
    EXPERIMENT_KEY,
    METHOD_LABELS,
    METHODS,
    ComparisonResult,
    MethodRun,
    cached_comparison,
)
from verify.experiments.stats import CONFIDENCE, N_BOOTSTRAP, seed_sequence

__all__ = ["SlopeResult", "tilde_slope", "raw_slope", "GuaranteeResult", "guarantee", "plot_comparison", "FIGURE_NAME", "write_figures"]


@dataclass(frozen=True)
class SlopeResult:
    """The exponent p of N ~ G^p (G = mean achieved gap over seeds) with a 95% bootstrap interval over seeds.

    p = 1/b with b the OLS slope of log10 G on log10 N (N is the exact design variable, G the noisy
    response: regressing N on G would attenuate p toward 0).  The percentile interval of p is that of
    b mapped through 1/b; when resamples give b of both signs the interval is unbounded (``informative``
    False: the data cannot fix the exponent).  ``gap_slope`` = b with its interval ``gap_slope_ci``;
    ``prescribed`` = OLS slope of log10 N on log10 eta (deterministic: the parameter rule).
    """

    slope: float
    ci: tuple[float, float]
    gap_slope: float
    gap_slope_ci: tuple[float, float]
    prescribed: float
    n_points: int
    n_seeds: int
    gap_range: tuple[float, float]
    eta_range: tuple[float, float]
    log_corrected: bool

    @property
    def informative(self) -> bool:
        lo, hi = self.gap_slope_ci
        return bool(hi < 0.0 or lo > 0.0)


def _ols_slope(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """OLS slope of y on x along the last axis (vectorized over leading axes)."""
    xc = x - x.mean(axis=-1, keepdims=True)
    yc = y - y.mean(axis=-1, keepdims=True)
    return (xc * yc).sum(axis=-1) / (xc * xc).sum(axis=-1)


def _slope(run: MethodRun, N: np.ndarray, seed: np.random.SeedSequence, log_corrected: bool) -> SlopeResult:
    logN = np.log10(N)
    G = run.gaps
    mean = G.mean(axis=0)
    if np.any(mean <= 0):
        raise ValueError(f"{run.method} on {run.density}: a mean gap is not positive ({mean!r})")
    b = float(_ols_slope(logN, np.log10(mean)))

    def stat(idx: np.ndarray, axis: int = -1) -> np.ndarray:
        m = G[np.asarray(idx, dtype=int)].mean(axis=-2)  # (..., n_eta)
        return _ols_slope(logN, np.log10(np.maximum(m, 1e-300)))

    res = scipy.stats.bootstrap((np.arange(G.shape[0]),), stat, vectorized=True, n_resamples=N_BOOTSTRAP,
                                confidence_level=CONFIDENCE, method="percentile",
                                rng=np.random.Generator(np.random.PCG64(seed)))
    blo, bhi = float(res.confidence_interval.low), float(res.confidence_interval.high)
    if bhi < 0.0 or blo > 0.0:
        ci = (1.0 / blo, 1.0 / bhi) if bhi < 0.0 else (1.0 / bhi, 1.0 / blo)  # 1/b is decreasing on each sign
    else:
        ci = (-math.inf, math.inf)
    pres = float(_ols_slope(np.log10(run.etas), logN))
    return SlopeResult(1.0 / b if b != 0.0 else math.nan, (float(min(ci)), float(max(ci))), b, (blo, bhi), pres, int(N.size),
                       int(G.shape[0]), (float(mean.min()), float(mean.max())), (float(run.etas.min()), float(run.etas.max())),
                       log_corrected)


def _slope_seed(run: MethodRun, seed: int, which: int) -> np.random.SeedSequence:
    return seed_sequence(seed, EXPERIMENT_KEY, 100 + DENSITIES.index(run.density), METHODS.index(run.method), which)


def tilde_slope(run: MethodRun, seed: int = 0) -> SlopeResult:
    """Slope of log N~ (the log factor of n* divided out, :meth:`MethodRun.n_tilde`) against log G."""
    return _slope(run, run.n_tilde(), _slope_seed(run, seed, 0), True)


def raw_slope(run: MethodRun, seed: int = 0) -> SlopeResult:
    """Slope of log N (transitions used, logs included) against log G."""
    return _slope(run, run.samples, _slope_seed(run, seed, 1), False)


@dataclass(frozen=True)
class GuaranteeResult:
    """E[J(K_hat) - J*]/eta per eta: ``ratio[i]`` (mean over seeds), ``ci[i]`` (95% percentile bootstrap);
    ``held[i]``: the whole interval is <= 1; ``worst``: index of the largest ratio."""

    etas: np.ndarray
    ratio: np.ndarray
    ci: np.ndarray
    held: np.ndarray
    worst: int
    n_seeds: int


def guarantee(run: MethodRun, seed: int = 0) -> GuaranteeResult:
    """E[J(K_hat) - J*] <= eta per eta, with bootstrap intervals over seeds (vectorized)."""
    R = run.gaps / run.etas[None, :]
    ratio = R.mean(axis=0)
    res = scipy.stats.bootstrap((R,), np.mean, axis=0, vectorized=True, n_resamples=N_BOOTSTRAP, confidence_level=CONFIDENCE,
                                method="percentile", rng=np.random.Generator(np.random.PCG64(_slope_seed(run, seed, 2))))
    ci = np.stack([np.asarray(res.confidence_interval.low), np.asarray(res.confidence_interval.high)], axis=1)
    return GuaranteeResult(run.etas, ratio, ci, ci[:, 1] <= 1.0, int(np.argmax(ratio)), run.n_seeds)


# ------------------------------------------------------------------ figure
def plot_comparison(result: ComparisonResult, path: Path) -> Path:
    """N against the achieved E[J(K_hat) - J*] (95% intervals) for every method, one log-log axis per
    density; the measured exponents (:func:`tilde_slope`) in the legend; dotted: N against the target eta."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {"first_order": "tab:blue", "algorithm2": "tab:green", "zeroth_order_literature": "tab:red",
              "zeroth_order_c3": "tab:purple"}
    markers = {"first_order": "o", "algorithm2": "^", "zeroth_order_literature": "s", "zeroth_order_c3": "D"}
    nd = len(result.densities)
    fig, axes = plt.subplots(1, nd, figsize=(5.4 * nd, 5.6), squeeze=False)
    for ax, d in zip(axes[0], result.densities):
        for m in result.methods:
            run = result.run(d, m)
            sl = tilde_slope(run, result.seed)
            g = guarantee(run, result.seed)
            lo, hi = g.ci[:, 0] * run.etas, g.ci[:, 1] * run.etas
            G = run.mean_gap
            ax.errorbar(G, run.samples, xerr=[G - lo, hi - G], color=colors[m], marker=markers[m], ms=5, lw=1.4, capsize=2,
                        label=f"{METHOD_LABELS[m]}: {sl.slope:.2f} [{sl.ci[0]:.2f}, {sl.ci[1]:.2f}]")
            ax.plot(run.etas, run.samples, ls=":", color=colors[m], lw=1, alpha=0.6)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("E[J(K_hat) - J*]  (dotted: target eta)")
        ax.set_ylabel("N (transitions per run)")
        ax.set_title(f"{d}: N against accuracy ({result.settings.mode})")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6.5, loc="upper center", bbox_to_anchor=(0.5, -0.16), title_fontsize=6.5,
                  title="exponent of N in G = E[gap] (log of n* removed), 95% CI")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


FIGURE_NAME = "fig_beyond_zeroth_order.png"


def write_figures(ctx: Any, outdir: Path) -> list[Path]:
    """Figure hook: run (or reuse from the AuditContext cache) the comparison and write the PNG."""
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    return [plot_comparison(cached_comparison(ctx), out / FIGURE_NAME)]
