"""PNG figures of ``verify channel ... --figures DIR`` (matplotlib, Agg backend).

* ``channel_density.png``: rho on its support; for a channel estimated from data, the KDE against a
  histogram of the gains with a pointwise 95% bootstrap band (:data:`BAND_RESAMPLES` resamples of the
  gains, same bandwidth and support);
* ``channel_cost.png``: J(K) and the PV gradient dJ/dK over the stationary interval, with K*, N_delta,
  the 95% K* interval (data) and the pole limits K = -1/b_min, -1/b_max marked;
* ``channel_learning.png`` (``--learn``): J(K^(n)) - J* along the iterations of Algorithms 1 and 2
  (median and interquartile band over the runs) against eta.

Example
-------
>>> FIGURE_NAMES[0]
'channel_density.png'
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from verify.experiments.figures import finish_figure  # noqa: E402

__all__ = ["FIGURE_NAMES", "BAND_RESAMPLES", "write_figures"]

FIGURE_NAMES = ("channel_density.png", "channel_cost.png", "channel_learning.png")
BAND_RESAMPLES = 200
DPI = 120


def _band(rho: Any, b: np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Pointwise 2.5% and 97.5% of the resampled KDEs at b (counts @ kernel matrix, renormalised on the support)."""
    x, h = np.asarray(rho.samples), rho.h
    kern = rho.estimate.kernel
    Kb = np.asarray(kern((b[None, :] - x[:, None]) / h)) / h                  # (n, len(b))
    ta, tc = np.maximum(-1.0, (rho.lo - x) / h), np.minimum(1.0, (rho.hi - x) / h)
    c = kern.poly_derivative(0)
    m = np.arange(1, c.size + 1)
    z = np.sum(c / m * (tc[:, None] ** m - ta[:, None] ** m), axis=1)         # mass of each bump on the support
    rng = np.random.default_rng(np.random.SeedSequence([seed, 16, 1]))
    C = rng.multinomial(x.size, np.full(x.size, 1.0 / x.size), size=BAND_RESAMPLES).astype(float)
    curves = (C @ Kb) / (C @ z)[:, None]
    return np.percentile(curves, 2.5, axis=0), np.percentile(curves, 97.5, axis=0)


def _density(rep: Any, path: Path) -> Path:
    rho = rep.channel.density
    b = np.linspace(rho.lo, rho.hi, 400)
    fig, ax = plt.subplots(figsize=(7, 4.2))
    if rep.channel.gains is not None:
        ax.hist(rep.channel.gains, bins="auto", density=True, color="0.85", edgecolor="0.6", label=f"histogram of the {rho.samples.size} gains")
        lo, hi = _band(rho, b, int(rep.settings.get("bootstrap_seed", 0)))
        ax.fill_between(b, lo, hi, color="tab:blue", alpha=0.25, label=f"95% bootstrap band ({BAND_RESAMPLES} resamples)")
        ax.plot(b, rho.pdf(b), color="tab:blue", lw=1.6, label=f"KDE (s = {rho.order}, h = {rho.h:.3g})")
    else:
        ax.plot(b, rho.pdf(b), color="tab:blue", lw=1.6, label=rho.name)
    ax.axvline(-1.0 / rep.k_star.k_star, color="tab:red", ls="--", lw=1, label=f"b_sing(K*) = {-1.0 / rep.k_star.k_star:.4g}")
    ax.set_xlabel("gain b")
    ax.set_ylabel("density")
    ax.set_title(f"channel density: {rep.channel.spec.text}", fontsize=10)
    return finish_figure(fig, path, (ax,), loglog=False, dpi=DPI)


def _cost(rep: Any, path: Path) -> Path:
    import numerics

    rho, ks, d = rep.channel.density, rep.k_star, rep.delta.delta
    a, b = numerics.stationary_interval(rho)
    m = 0.02 * (b - a)
    K = np.linspace(a + m, b - m, 300)
    fig, (top, bot) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    top.plot(K, numerics.cost(rho, K), color="tab:blue", label="J(K)")
    bot.plot(K, numerics.grad(rho, K), color="tab:green", label="dJ/dK (principal value)")
    bot.axhline(0.0, color="0.5", lw=0.8)
    for ax in (top, bot):
        ax.axvspan(ks.k_star - d, ks.k_star + d, color="tab:orange", alpha=0.15, label=f"N_delta (delta = {d:.3g})")
        if rep.uncertainty is not None:
            lo, hi = rep.uncertainty["k_star"]["bootstrap"]
            ax.axvspan(lo, hi, color="tab:red", alpha=0.15, label="95% K* interval")
        ax.axvline(ks.k_star, color="tab:red", lw=1.2, label=f"K* = {ks.k_star:.5g}")
        for kp, lab in ((a, "pole limit K = -1/b_min"), (b, "pole limit K = -1/b_max")):
            ax.axvline(kp, color="k", ls=":", lw=1, label=lab)
    top.set_ylabel("J(K)")
    bot.set_ylabel("dJ/dK")
    bot.set_xlabel(f"gain K (pole b_sing(K) = -1/K inside the support; b_sing(K*) = {ks.b_sing:.4g})")
    top.set_title(f"cost and PV gradient: {rep.channel.spec.text}", fontsize=10)
    return finish_figure(fig, path, (top, bot), loglog=False, dpi=DPI)


def _learning(rep: Any, path: Path) -> Path:
    cur = rep.learn.get("_curves", {})
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for key, label, col in (("algorithm1", "Algorithm 1", "tab:blue"), ("algorithm2", "Algorithm 2", "tab:red")):
        G = cur.get(key)
        if G is None:
            continue
        G = np.maximum(np.atleast_2d(G), 1e-300)
        n = np.arange(G.shape[1])
        ax.fill_between(n, np.percentile(G, 25, axis=0), np.percentile(G, 75, axis=0), color=col, alpha=0.2)
        ax.plot(n, np.median(G, axis=0), "o-", ms=3, color=col, label=f"{label}: median over {G.shape[0]} runs (IQR band)")
    ax.axhline(rep.eta, color="k", ls="--", lw=1, label=f"eta = {rep.eta:g}")
    ax.set_yscale("log")
    ax.set_xlabel("iteration n")
    ax.set_ylabel("J(K^(n)) - J*")
    ax.set_title("learning curves (verify channel --learn)", fontsize=10)
    return finish_figure(fig, path, (ax,), loglog=False, dpi=DPI)


def write_figures(rep: Any, outdir: str | Path, progress: bool = False) -> list[Path]:
    """Write the figures of ``rep`` (a ChannelReport) into ``outdir``; the learning curves only with ``--learn``."""
    from verify.progress import bar

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    jobs = [(_density, FIGURE_NAMES[0]), (_cost, FIGURE_NAMES[1])]
    if rep.learn is not None:
        jobs.append((_learning, FIGURE_NAMES[2]))
    paths = []
    for fn, name in bar(jobs, desc="verify channel --figures", unit="figure", enabled=progress):
        paths.append(fn(rep, out / name))
    return paths
