"""PNG reproductions of fig:variance, fig:sgd-rate, fig:plugin and fig:SM-quadrature (matplotlib, Agg).

Each ``plot_*`` takes an experiment result and a path; :func:`write_all` runs (or reuses, through
the AuditContext cache) the experiments and writes every figure; it is the ``"experiments"``
entry of :data:`verify.figures.FIGURES`, which ``verify --figures DIR`` calls.  Log-log axes, IQR bands over seeds, theory slopes as dashed
reference lines, legends.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from verify.experiments.stats import iqr_band  # noqa: E402

__all__ = ["finish_figure", "plot_variance", "plot_sgd_rate", "plot_plugin", "plot_sm_quadrature", "write_all", "writer", "FIGURE_NAMES",
           "FIGURE_CLAIMS"]

FIGURE_NAMES = ("fig_variance.png", "fig_sgd_rate.png", "fig_plugin.png", "fig_SM_quadrature.png")
COLORS = {"D1": "tab:blue", "D2": "tab:orange", "D3": "tab:green", "D4": "tab:red"}
DPI = 130


def _ref_line(ax: Any, x: np.ndarray, x0: float, y0: float, slope: float, label: str) -> None:
    xs = np.array([x.min(), x.max()])
    ax.plot(xs, y0 * (xs / x0) ** slope, "k--", lw=1, alpha=0.7, label=label)


def finish_figure(fig: Any, path: Path, axes: tuple[Any, ...], suptitle: str | None = None, loglog: bool = True, dpi: int = DPI) -> Path:
    """Log-log axes (unless ``loglog`` is False) with a grid and a legend, the suptitle; save at ``dpi`` and close."""
    for ax in axes:
        if loglog:
            ax.set_xscale("log")
            ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    if suptitle is not None:
        fig.suptitle(suptitle, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def plot_variance(r: Any, path: Path) -> Path:
    """fig:variance: (a) Var[psi] vs eps with the 1/eps theory line, (b) Var[psi~] vs eps."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.3))
    for i, d in enumerate(r.densities):
        c = COLORS.get(d, None)
        lo, med, hi = iqr_band(r.mc_naive[i])
        a.errorbar(r.eps, np.mean(r.mc_naive[i], axis=0), yerr=[np.maximum(np.mean(r.mc_naive[i], 0) - lo, 0), np.maximum(hi - np.mean(r.mc_naive[i], 0), 0)],
                   fmt="o", ms=4, color=c, capsize=2, label=f"{d} Monte Carlo (IQR over {r.n_seeds} seeds)")
        a.plot(r.eps, r.quad_naive[i], "-", color=c, lw=1, alpha=0.8)
        lo, med, hi = iqr_band(r.mc_paired[i])
        b.fill_between(r.eps_paired, lo, hi, color=c, alpha=0.25)
        b.plot(r.eps_paired, np.mean(r.mc_paired[i], axis=0), "o", ms=4, color=c, label=f"{d} Monte Carlo")
        b.plot(r.eps, r.quad_paired[i], "-", color=c, lw=1, alpha=0.8)
    _ref_line(a, r.eps, r.eps[-1], float(np.max(r.leading)) / r.eps[-1], -1.0, "theory slope -1")
    a.plot([], [], "k-", lw=1, label="quadrature (exact)")
    b.plot([], [], "k-", lw=1, label="quadrature (exact)")
    for ax, t in ((a, r"(a) naive $\psi$: Var $=\Theta(1/\varepsilon)$"), (b, r"(b) paired $\tilde\psi$: Var $=O(1)$ (band: IQR)")):
        ax.set_xlabel(r"$\varepsilon$")
        ax.set_ylabel(r"Var at $K^*$")
        ax.set_title(t, fontsize=10)
    return finish_figure(fig, path, (a, b), f"fig:variance ({r.settings.mode}: M = {r.settings.M:.0e} per seed, {r.n_seeds} seeds)")


def plot_sgd_rate(r: Any, path: Path) -> Path:
    """fig:sgd-rate: (a) median tail-averaged gap vs n with IQR bands and the 1/n line; (b) N(eta)."""
    from verify.experiments.sgd_rate import n_of_eta

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.3))
    n = r.checkpoints
    for i, d in enumerate(r.densities):
        c = COLORS.get(d, None)
        lo, med, hi = iqr_band(r.gap_tail[i])
        a.fill_between(n, lo, hi, color=c, alpha=0.2)
        a.plot(n, med, "-", color=c, lw=1.5, label=f"{d} tail-averaged (median, IQR)")
        a.plot(n, np.median(r.gap_raw[i], axis=0), ":", color=c, lw=1)
        e, N = n_of_eta(r, d)
        b.plot(e, N, "o-", color=c, ms=4, label=d)
    a.plot([], [], "k:", lw=1, label="raw iterate (median)")
    i2 = r.densities.index("D2") if "D2" in r.densities else 0
    _ref_line(a, n[n >= 10], float(n[-1]), float(np.median(r.gap_tail[i2][:, -1])), -1.0, "theory slope -1")
    lo_fit, hi_fit = r.settings.fit_range
    a.axvspan(lo_fit, hi_fit, color="grey", alpha=0.08, label="last-decade fit range")
    e, N = n_of_eta(r, r.densities[i2])
    ok = np.isfinite(N)
    _ref_line(b, e[ok], float(e[ok][0]), float(N[ok][0]), -1.0, "theory slope -1")
    a.set_xlabel("iteration n (= samples)")
    a.set_ylabel(r"gap $(H/2)(\bar K_n - K^*)^2$")
    a.set_title(r"(a) tail-averaged gap $\Theta(1/n)$", fontsize=10)
    b.set_xlabel(r"tolerance $\eta$")
    b.set_ylabel(r"$N(\eta)$ (running envelope of the median gap)")
    b.set_title(r"(b) sample complexity $N(\eta)=\Theta(1/\eta)$", fontsize=10)
    return finish_figure(fig, path, (a, b), f"fig:sgd-rate ({r.settings.mode}: {r.n_seeds} seeds, n <= {r.settings.n_iter:.1e}, eps = {r.settings.eps:g})")


def plot_plugin(r: Any, path: Path) -> Path:
    """fig:plugin: E[J - J*] vs sample budget for the four schemes, IQR bands, -1 and -0.8 lines."""
    from verify.experiments.plugin_rates import THEORY_SLOPES

    fig, ax = plt.subplots(figsize=(7, 5))
    style = {"naive": ("k", ":", None, r"naive $\psi$"), "oracle": ("tab:blue", "-", "o", r"oracle paired $\tilde\psi$"),
             "alg2": ("tab:red", "--", "^", "Algorithm 2 (exact scalings)"), "plug_and_solve": ("tab:green", "-.", "s", "plug-and-solve PV root")}
    for s, (c, ls, mk, lab) in style.items():
        if s not in r.gap:
            continue
        x = r.budget[s]
        G = r.gap[s]
        lo, med, hi = iqr_band(np.maximum(G, 1e-300), axis=1)
        ax.fill_between(x, lo, hi, color=c, alpha=0.15)
        ax.plot(x, G.mean(axis=1), ls=ls, marker=mk, color=c, ms=5, label=f"{lab} (mean; IQR band)")
        if s in THEORY_SLOPES:
            ax.plot([x[0], x[-1]], G.mean(axis=1)[-1] * (np.array([x[0], x[-1]]) / x[-1]) ** THEORY_SLOPES[s], color=c, lw=0.8, alpha=0.6,
                    ls=(0, (1, 3)))
    ax.plot([], [], color="grey", lw=0.8, ls=(0, (1, 3)), label="theory slopes (-1 oracle, -0.8 Alg. 2 / plug-and-solve)")
    ax.set_xlabel("samples per run (budget)")
    ax.set_ylabel(r"$E[J(\hat K) - J^*]$")
    ax.set_title(f"fig:plugin: density-unknown rates on D2, s = 2 ({r.settings.mode}, {r.n_seeds} seeds)", fontsize=10)
    return finish_figure(fig, path, (ax,))


def plot_sm_quadrature(r: Any, path: Path) -> Path:
    """fig:SM-quadrature: (a) |error in dJ/dK| along the D2 pole sweep; (b) Newton residuals on SM5."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.3))
    s = r.sweep
    lab = {"quadpack": "black-box QUADPACK", "cutoff": "symmetric cutoff h = 1e-3", "parity_shell": "parity shell (numerics.grad)",
           "cauchy": "QUADPACK Cauchy weight (not in paper)"}
    floor = 1e-17  # exact zeros drawn at this floor on the log axis
    for k, mk in (("quadpack", "o"), ("cutoff", "s"), ("parity_shell", "^"), ("cauchy", "x")):
        a.plot(s.b_sing, np.maximum(s.errors[k], floor), marker=mk, ms=4, lw=1, label=lab[k])
    a.set_yscale("log")
    a.set_xlabel(r"pole $b_{\rm sing}(K) = -1/K$ (D2, support [0.5, 1.5])")
    a.set_ylabel(r"|error in $dJ/dK$| vs mpmath")
    a.set_title("(a) pole sweep", fontsize=10)
    for run in r.newton:
        if run.start_pole != r.newton[0].start_pole and run.scheme == "parity_shell":
            continue
        c = "tab:red" if run.scheme == "naive" else "tab:blue"
        it = np.arange(run.residuals_own.size)
        res = np.where(np.isfinite(run.residuals_own), np.maximum(run.residuals_own, floor), np.nan)
        b.plot(it, res, marker="o" if run.scheme == "parity_shell" else ".", color=c, lw=1, alpha=0.9 if run.scheme == "parity_shell" else 0.5,
               label=None)
    b.plot([], [], "o-", color="tab:blue", label="parity shell + closed-form Hessian (pole start 1.0)")
    b.plot([], [], ".-", color="tab:red", label="black-box quad + finite-difference Hessian (all starts)")
    b.set_yscale("log")
    b.set_xlabel("Newton iteration")
    b.set_ylabel(r"residual $|dJ/dK(K_n)|$")
    b.set_title("(b) Newton on the PV condition, uniform[0.92, 1.08]", fontsize=10)
    return finish_figure(fig, path, (a, b), f"fig:SM-quadrature ({r.mode})", loglog=False)


def write_all(ctx: Any, outdir: Path) -> list[Path]:
    """Run (or reuse) the experiments for ``ctx`` and write the four PNGs into ``outdir``."""
    from verify.experiments import cached_run

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    return [plot_variance(cached_run(ctx, "variance"), out / FIGURE_NAMES[0]),
            plot_sgd_rate(cached_run(ctx, "sgd"), out / FIGURE_NAMES[1]),
            plot_plugin(cached_run(ctx, "plugin"), out / FIGURE_NAMES[2]),
            plot_sm_quadrature(cached_run(ctx, "sm5"), out / FIGURE_NAMES[3])]


#: figure key -> (file name, experiment, plot function)
_WRITERS = {"variance": (FIGURE_NAMES[0], "variance", plot_variance), "sgd_rate": (FIGURE_NAMES[1], "sgd", plot_sgd_rate),
            "plugin": (FIGURE_NAMES[2], "plugin", plot_plugin), "sm_quadrature": (FIGURE_NAMES[3], "sm5", plot_sm_quadrature)}
#: figure key -> the claim-id patterns it illustrates (``verify --figures`` with ``--claim``)
FIGURE_CLAIMS = {"variance": ("fig:variance*", "sec6.variance*"), "sgd_rate": ("fig:sgd-rate*",), "plugin": ("fig:plugin*",),
                 "sm_quadrature": ("sm5.*",)}


def writer(key: str) -> Any:
    """fn(ctx, outdir) writing the one figure ``key`` of :data:`FIGURE_CLAIMS` (running or reusing its experiment)."""
    from verify.experiments import cached_run

    name, exp, plot = _WRITERS[key]

    def write(ctx: Any, outdir: Path) -> list[Path]:
        out = Path(outdir)
        out.mkdir(parents=True, exist_ok=True)
        return [plot(cached_run(ctx, exp), out / name)]

    return write
