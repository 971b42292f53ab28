r"""fig:variance: Var[psi] and Var[psi~] at K* across D1-D4 (section 6, "Variance reduction").

What is computed, for each density D1-D4 at its K* (numerics.k_star) and every eps of a
geometric grid:

* Monte Carlo: ``n_seeds`` independent runs of ``M`` i.i.d. draws B ~ rho (the paper: M = 4e5
  over 12 seeds); per run the sample variance (ddof = 1) of the naive psi(B; K*, eps)
  (numerics.estimators.naive_psi) and of the density-aware paired psi~(B; K*, eps)
  (numerics.estimators.paired_psi) on the SAME draws; the estimate is the mean over runs.
  One draw of shape (n_seeds, M) per density serves every eps: the eps-free parts of both
  estimators (1 + BK, the pairing weights rho(B), rho(B_bar)) are computed once per draw and every
  eps of the grid is evaluated on cache-sized blocks of samples whose moments are merged exactly
  (:func:`mc_moments`; the values of naive_psi / paired_psi eps by eps, to rounding).
* Quadrature: the exact variances by graded Gauss-Legendre (numerics.estimators.estimator_moments),
  a deterministic second method.
* Theory: the leading term pi rho(b_sing(K*)) / (2 |K*|^3 eps) of thm:variance-scaling-naive-estimator.

Derived (functions below): the log-log slope of Var[psi] on a fit range (default [1e-5, 1e-2],
the paper names none -- :data:`ALT_FIT_RANGES` shows the dependence), eps Var[psi] at eps = 1e-5
against the leading term, the plateau Var[psi~](1e-5) and the reduction factor Var[psi]/Var[psi~]
at eps = 1e-5, each with a 95% jackknife t-interval over seeds (:func:`~verify.experiments.stats.jackknife_t_ci`).

Judging (issue 11, exact before Monte Carlo): every one of these is an exact integral, so the hooks
judge the exact (quadrature) value; the paper's printed figure is a Monte-Carlo estimate at its own
scale (12 seeds of M = 4e5), so a printed value is compared with the band exact +- the half-width of
the Monte-Carlo interval rescaled to that scale (:func:`paper_scale_band`).  The Monte-Carlo run
stays as the reproduction and second method.  The fit range of the slope is an open setting
(:data:`FIT_RANGE_FAMILY`, the rule of :mod:`verify.readings`).

Why the Monte-Carlo error of Var[psi] is large at small eps: psi^2 ~ 1/eps^2 on a window of
probability ~ eps rho(b*)/|K*|, so the relative standard error of a variance estimate from M
draws is ~ (eps M)^(-1/2) -- about 50% per run of M = 4e5 at eps = 1e-5 (15% pooled over 12).

Example
-------
>>> r = run_variance("quick", seed=0)          # doctest: +SKIP
>>> r.mc_naive.shape == (4, r.n_seeds, r.eps.size)   # doctest: +SKIP
True
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

import numerics
from numerics.estimators import estimator_moments
from numerics.streams import DirectStream
from verify.experiments.mp_gaps import disagreement
from verify.experiments.variance_mc import mc_moments
from verify.experiments.variance_reference import EXACT_AGREEMENT, leading_constant, naive_variances, paired_variances
from verify.experiments.stats import ScalarEstimate, SlopeEstimate, bootstrap_slope, bootstrap_statistic, loglog_slope, seed_sequence
from verify.readings import ReadingFamily, judge_family, reproduced

__all__ = [
    "DENSITIES",
    "EPS_REF",
    "FIT_RANGE",
    "ALT_FIT_RANGES",
    "VarianceSettings",
    "VarianceResult",
    "variance_settings",
    "run_variance",
    "naive_slope",
    "quadrature_slope",
    "leading_constant_deviation",
    "paired_plateau",
    "reduction_factor",
    "paired_unbiasedness",
    "mc_moments",
    "FIT_RANGE_FAMILY",
    "PAPER_SCALE",
    "paper_scale_band",
]

DENSITIES = ("D1", "D2", "D3", "D4")
EXPERIMENT_KEY = 1  # SeedSequence spawn key of this experiment
#: eps at which the paper reads the leading constant, the plateau and the reduction factor
EPS_REF = 1e-5
#: the paper names no fit range for the naive-variance slope: [1e-5, 1e-2] spans the three decades
#: where the 1/eps term dominates (its O(eps) relative correction is < 5% there) and the Monte
#: Carlo still resolves the eps-window (eps M >~ 1 per run)
FIT_RANGE = (1e-5, 1e-2)
#: ranges shown to document how the fitted slope depends on the (unstated) range
ALT_FIT_RANGES = ((1e-5, 1e-2), (1e-5, 1e-1), (1e-4, 1e-1), (1e-7, 1e-1), (1e-7, 1e-4), (1e-6, 1e-3))


def _range_label(fr: tuple[float, float]) -> str:
    return f"[{fr[0]:g}, {fr[1]:g}]"


#: the open setting "fit range" of the naive-variance slope, shared by fig:variance.naive_slope.*
#: and sm6.d4.variance_slope (issue 11, one rule for open settings: :mod:`verify.readings`)
FIT_RANGE_FAMILY = ReadingFamily(
    "the eps range of the naive-variance slope fit", tuple(_range_label(fr) for fr in ALT_FIT_RANGES), _range_label(FIT_RANGE),
    "natural: the three decades where the 1/eps term of thm:variance-scaling-naive-estimator dominates (O(eps) correction < 5%) "
    "and the paper-scale Monte Carlo resolves the eps-window; the others shift the range towards eps = 1e-1 or 1e-7")
#: the paper's Monte-Carlo scale (n_seeds, M) of fig:variance: 12 seeds of M = 4e5
PAPER_SCALE = (12, 400_000)


@dataclass(frozen=True)
class VarianceSettings:
    """Every choice of the run (mode-dependent sizes and the eps grids)."""

    mode: str
    n_seeds: int
    M: int
    eps: tuple[float, ...]
    eps_paired: tuple[float, ...]
    note: str


def variance_settings(mode: str) -> VarianceSettings:
    """Full: the paper's M = 4e5 over 12 seeds, eps = 10^(-1 ... -7) in half decades (naive),
    whole decades (paired: its variance is flat below 1e-3, and each eps costs a full pass).
    Quick (the default audit): M = 5e4 over 8 seeds, paired at eps in {1e-1, 1e-3, 1e-5} --
    the naive Var at 1e-5 then has ~40% Monte-Carlo error (the intervals say so)."""
    if mode not in ("quick", "full"):
        raise ValueError(f"mode must be 'quick' or 'full', got {mode!r}")
    eps = tuple(float(10.0 ** (-k / 2)) for k in range(2, 15))  # 1e-1 ... 1e-7
    if mode == "full":
        return VarianceSettings(mode, 12, 400_000, eps, tuple(float(10.0 ** -k) for k in range(1, 8)),
                                "paper scale: M = 4e5 samples per seed, 12 seeds; one set of draws per seed serves every eps of the grid")
    return VarianceSettings(mode, 8, 50_000, eps, (1e-1, 1e-3, 1e-5),
                            "quick: M = 5e4 per seed, 8 seeds, paired at 3 eps values; one set of draws per seed serves every eps of the grid")


@dataclass(frozen=True)
class VarianceResult:
    """Per-density arrays (axis 0 = DENSITIES).

    mc_naive (n_dens, n_seeds, n_eps), mc_paired (n_dens, n_seeds, n_eps_paired): per-seed sample
    variances; mc_paired_mean: per-seed sample means of psi~ (unbiasedness check);
    quad_naive (n_dens, n_eps), quad_paired (n_dens, n_eps): exact variances by quadrature;
    grad_eps (n_dens, n_eps_paired): dJ_eps/dK(K*) = E[psi~] (numerics.grad);
    leading (n_dens,): pi rho(b*)/(2|K*|^3); k_star (n_dens,).
    """

    settings: VarianceSettings
    densities: tuple[str, ...]
    seed: int
    eps: np.ndarray
    eps_paired: np.ndarray
    k_star: np.ndarray
    leading: np.ndarray
    mc_naive: np.ndarray
    mc_paired: np.ndarray
    mc_paired_mean: np.ndarray
    quad_naive: np.ndarray
    quad_paired: np.ndarray
    quad_paired_on_grid: np.ndarray
    grad_eps: np.ndarray
    seconds: float
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def n_seeds(self) -> int:
        return int(self.mc_naive.shape[1])

    def index(self, density: str) -> int:
        if density not in self.densities:
            raise ValueError(f"density must be one of {self.densities}, got {density!r}")
        return self.densities.index(density)


def _eps_index(grid: np.ndarray, eps: float) -> int:
    i = int(np.argmin(np.abs(np.log10(grid) - math.log10(eps))))
    if not math.isclose(grid[i], eps, rel_tol=1e-9):
        raise ValueError(f"eps = {eps!r} is not on the grid {grid.tolist()}")
    return i


def run_variance(mode: str = "quick", seed: int = 0, *, n_seeds: int | None = None, M: int | None = None,
                 densities: tuple[str, ...] = DENSITIES, vectorized: bool = True) -> VarianceResult:
    """Run the fig:variance experiment; ``n_seeds``/``M`` override the mode's sizes.

    ``vectorized=False`` evaluates one seed at a time (benchmark comparison only; same numbers).
    Seeds: density i uses SeedSequence(seed, spawn_key=(1, i)); run j is its j-th spawned child.
    """
    st = variance_settings(mode)
    ns = st.n_seeds if n_seeds is None else int(n_seeds)
    m = st.M if M is None else int(M)
    if ns < 1 or m < 2:
        raise ValueError(f"need n_seeds >= 1 and M >= 2, got n_seeds = {ns}, M = {m}")
    st = VarianceSettings(st.mode, ns, m, st.eps, st.eps_paired, st.note)
    eps, eps_p = np.array(st.eps), np.array(st.eps_paired)
    t0 = time.perf_counter()
    nd = len(densities)
    mc_n = np.empty((nd, ns, eps.size))
    mc_p = np.empty((nd, ns, eps_p.size))
    mc_pm = np.empty((nd, ns, eps_p.size))
    q_n = np.empty((nd, eps.size))
    q_p = np.empty((nd, eps.size))
    q_pg = np.empty((nd, eps_p.size))
    g_e = np.empty((nd, eps_p.size))
    ks = np.empty(nd)
    lead = np.empty(nd)
    rows = ns if vectorized else 1
    for i, name in enumerate(densities):
        rho = numerics.paper_density(name)
        kr = numerics.k_star(rho)
        k = kr.k_star
        ks[i] = k
        lead[i] = math.pi * float(rho.pdf(kr.b_sing)) / (2.0 * abs(k) ** 3)
        B = DirectStream(rho, seed_sequence(seed, EXPERIMENT_KEY, i), n_seeds=ns).draw(m)
        for r0 in range(0, ns, rows):  # every seed in one call (vectorized) or one at a time
            sl = slice(r0, r0 + rows)
            mc_n[i, sl], mc_p[i, sl], mc_pm[i, sl] = mc_moments(B[sl], k, eps, eps_p, rho)
        del B
        for j, e in enumerate(eps):
            q_n[i, j] = estimator_moments("naive", rho, k, e).variance
            q_p[i, j] = estimator_moments("paired", rho, k, e).variance
        for j, e in enumerate(eps_p):
            q_pg[i, j] = q_p[i, _eps_index(eps, e)]
            g_e[i, j] = float(numerics.grad(rho, k, e))
    return VarianceResult(st, tuple(densities), int(seed), eps, eps_p, ks, lead, mc_n, mc_p, mc_pm, q_n, q_p, q_pg, g_e,
                          time.perf_counter() - t0)


# ------------------------------------------------------------------ derived numbers
def naive_slope(r: VarianceResult, density: str, fit_range: tuple[float, float] = FIT_RANGE) -> SlopeEstimate:
    """Slope of log Var[psi] (mean over seeds of the per-seed variances) vs log eps, 95% bootstrap CI."""
    i = r.index(density)
    return bootstrap_slope(r.eps, r.mc_naive[i], fit_range, aggregate="mean", seed=seed_sequence(r.seed, EXPERIMENT_KEY, 100 + i))


def quadrature_slope(r: VarianceResult, density: str, fit_range: tuple[float, float] = FIT_RANGE) -> float:
    """The same slope from the exact (quadrature) variances."""
    return loglog_slope(r.eps, r.quad_naive[r.index(density)], fit_range).slope


def leading_constant_deviation(r: VarianceResult, density: str, eps: float = EPS_REF) -> tuple[ScalarEstimate, float]:
    """(MC estimate of eps Var[psi]/C - 1 with CI, the same from quadrature); C = pi rho(b*)/(2|K*|^3)."""
    i = r.index(density)
    j = _eps_index(r.eps, eps)
    c = r.leading[i]
    est = bootstrap_statistic(r.mc_naive[i, :, j], lambda v: float(eps * np.mean(v) / c - 1.0),
                              seed=seed_sequence(r.seed, EXPERIMENT_KEY, 200 + i), method="jackknife-t")
    return est, float(eps * r.quad_naive[i, j] / c - 1.0)


def paired_plateau(r: VarianceResult, density: str, eps: float = EPS_REF) -> tuple[ScalarEstimate, float]:
    """(MC Var[psi~](eps) with CI, quadrature value)."""
    i = r.index(density)
    j = _eps_index(r.eps_paired, eps)
    est = bootstrap_statistic(r.mc_paired[i, :, j], lambda v: float(np.mean(v)), seed=seed_sequence(r.seed, EXPERIMENT_KEY, 300 + i),
                              method="jackknife-t")
    return est, float(r.quad_paired_on_grid[i, j])


def reduction_factor(r: VarianceResult, density: str, eps: float = EPS_REF) -> tuple[ScalarEstimate, float]:
    """(MC Var[psi]/Var[psi~] at eps with CI -- seeds resampled jointly --, quadrature ratio)."""
    i = r.index(density)
    jn, jp = _eps_index(r.eps, eps), _eps_index(r.eps_paired, eps)
    data = np.stack([r.mc_naive[i, :, jn], r.mc_paired[i, :, jp]], axis=1)
    est = bootstrap_statistic(data, lambda d: float(np.mean(d[:, 0]) / np.mean(d[:, 1])), seed=seed_sequence(r.seed, EXPERIMENT_KEY, 400 + i),
                              method="jackknife-t")
    return est, float(r.quad_naive[i, jn] / r.quad_paired[i, jn])


def paired_unbiasedness(r: VarianceResult, density: str, eps: float = EPS_REF) -> dict[str, float]:
    """E[psi~] (MC over all seeds, with its standard error, and quadrature) against dJ_eps/dK(K*).

    prop:unbiased-variance-psi-tilde(a): E[psi~] = dJ_eps/dK exactly; ``z`` = (MC mean - grad)/s.e.
    """
    i = r.index(density)
    j = _eps_index(r.eps_paired, eps)
    mean = float(np.mean(r.mc_paired_mean[i, :, j]))
    se = float(math.sqrt(np.mean(r.mc_paired[i, :, j]) / (r.n_seeds * r.settings.M)))
    rho = numerics.paper_density(density)
    qm = float(estimator_moments("paired", rho, r.k_star[i], eps).mean)
    g = float(r.grad_eps[i, j])
    return {"mc_mean": mean, "mc_se": se, "quad_mean": qm, "grad_eps": g, "z": (mean - g) / se, "quad_minus_grad": qm - g}


# ------------------------------------------------------------------ registry hooks
def paper_scale_band(r: VarianceResult, exact: float, ci: tuple[float, float]) -> tuple[float, float]:
    """The exact value +- the half-width of a 95% Monte-Carlo interval at the paper's scale.

    Exact before Monte Carlo (issue 11): the claim is judged from the exact (quadrature) value; the
    paper's printed figure is itself a Monte-Carlo estimate at :data:`PAPER_SCALE`, so it may
    differ from the exact value by its own sampling error.  The half-width of this run's interval
    ``ci`` is rescaled by sqrt(n_seeds M / (12 * 4e5)) (standard errors ~ (n_seeds M)^(-1/2));
    in full mode the run IS at the paper's scale and the factor is 1.
    """
    ns, m = PAPER_SCALE
    hw = 0.5 * (ci[1] - ci[0]) * math.sqrt(r.n_seeds * r.settings.M / (ns * m))
    return (float(exact - hw), float(exact + hw))


def _settings(r: VarianceResult, **more: Any) -> dict[str, Any]:
    st = r.settings
    out: dict[str, Any] = {"mode": st.mode, "n_seeds": st.n_seeds, "M (samples per seed)": st.M,
                           "eps grid (naive)": [f"{e:.3g}" for e in st.eps], "eps grid (paired)": [f"{e:.3g}" for e in st.eps_paired],
                           "K*": "numerics.k_star", "variance per seed": "sample variance, ddof = 1; estimate = mean over seeds",
                           "judged": "the exact (quadrature) value; interval: exact +- the paper-scale (12 x 4e5) Monte-Carlo half-width",
                           "interval": "95% jackknife t-interval over seeds (Monte Carlo)", "note": st.note}
    out.update(more)
    return out


def hook_naive_slope(ctx: Any, density: str, paper_value: Optional[float] = None) -> Any:
    """fig:variance(a): the slope of log Var[psi] vs log eps, judged from the EXACT (quadrature) slope on
    the natural fit range +- the paper-scale Monte-Carlo error; the fit range is an open setting
    (:data:`FIT_RANGE_FAMILY`, rule of :func:`verify.readings.judge_family`)."""
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "variance")
    alt, ok, vals, bands = {}, {}, {}, {}
    for fr, lab in zip(ALT_FIT_RANGES, FIT_RANGE_FAMILY.readings):
        e = naive_slope(r, density, fr)
        qs = quadrature_slope(r, density, fr)
        band = paper_scale_band(r, qs, e.ci)
        bands[lab] = (qs, band, e)
        alt[lab] = f"exact {qs:.4f}, paper-scale band [{band[0]:.4f}, {band[1]:.4f}]; MC {e.slope:.4f} [{e.ci[0]:.4f}, {e.ci[1]:.4f}]"
        vals[lab] = f"exact {qs:.4f} +- {0.5 * (band[1] - band[0]):.4f}"
        ok[lab] = paper_value is not None and reproduced("rate", paper_value, Recomputed(value=qs, interval=band))
    fam = judge_family(FIT_RANGE_FAMILY, ok, vals)
    q, band, est = bands[FIT_RANGE_FAMILY.natural]
    grid = r.eps[(r.eps >= FIT_RANGE[0] * (1 - 1e-9)) & (r.eps <= FIT_RANGE[1] * (1 + 1e-9))]
    ref, how = naive_variances(ctx, density, grid)  # the same exact slope from an independent reference
    qi = loglog_slope(grid, ref).slope
    bad = disagreement("exact slope", "estimator_moments", q, "independent reference", qi, EXACT_AGREEMENT)
    return Recomputed(value=q, interval=band,
                      methods={"quadrature (estimator_moments, exact)": q, "Monte Carlo (mean over seeds)": est.slope, f"exact: {how}": qi},
                      settings=_settings(r, **{"fit range (natural reading)": FIT_RANGE_FAMILY.natural, "slopes by fit range": alt,
                                               "readings reproducing the printed value": list(fam.reproducing)}),
                      detail=f"Fit over eps in {FIT_RANGE_FAMILY.natural} ({est.n_points} points): exact {q:.4f}, paper-scale band "
                             f"[{band[0]:.4f}, {band[1]:.4f}]; this run's Monte Carlo {est.slope:.4f} [{est.ci[0]:.4f}, {est.ci[1]:.4f}].",
                      inconclusive_reason=bad or fam.reason)


def hook_leading_constant(ctx: Any, density: str) -> Any:
    """eps Var[psi]/C - 1 at eps = 1e-5, judged from the exact (quadrature) variance; the Monte Carlo
    (which cannot resolve 0.1% at this eps) is the second method."""
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "variance")
    est, q = leading_constant_deviation(r, density)
    lo, hi = est.ci
    i = r.index(density)
    ref, how = naive_variances(ctx, density, (EPS_REF,))
    qi = abs(EPS_REF * float(ref[0]) / leading_constant(ctx, density) - 1.0)
    bad = disagreement("|eps Var/C - 1|", "estimator_moments", abs(q), "independent reference", qi, EXACT_AGREEMENT)
    return Recomputed(value=abs(q), inconclusive_reason=bad,
                      methods={"quadrature |eps Var/C - 1| (exact)": abs(q), "Monte Carlo |eps Var/C - 1|": abs(est.value),
                               f"exact: {how}, C from mpmath": qi},
                      settings=_settings(r, eps=EPS_REF, C="pi rho(b_sing(K*))/(2|K*|^3)"),
                      detail=f"C = {r.leading[i]:.6g}; the exact variance (quadrature) deviates by {q:+.2e}. Monte Carlo: {est.value:+.3g} "
                             f"(95% CI [{lo:+.3g}, {hi:+.3g}]) -- it cannot resolve 0.1% at eps = 1e-5 (relative s.e. ~ (eps M n_seeds)^(-1/2)).")


def hook_plateau(ctx: Any, density: str) -> Any:
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "variance")
    est, q = paired_plateau(r, density)
    u = paired_unbiasedness(r, density)
    band = paper_scale_band(r, q, est.ci)
    ref, how = paired_variances(ctx, density, (EPS_REF,))
    bad = disagreement("Var[psi~]", "estimator_moments", q, "independent reference", float(ref[0]), EXACT_AGREEMENT, relative=True)
    return Recomputed(value=q, interval=band, methods={"quadrature (estimator_moments, exact)": q, "Monte Carlo": est.value,
                                                       f"exact: {how}": float(ref[0])}, inconclusive_reason=bad,
                      settings=_settings(r, eps=EPS_REF),
                      detail=f"Var[psi~](1e-5) = {q:.5f} (exact; paper-scale band [{band[0]:.4f}, {band[1]:.4f}]), Monte Carlo {est.value:.4f} "
                             f"[{est.ci[0]:.4f}, {est.ci[1]:.4f}]. Unbiasedness: MC mean {u['mc_mean']:.3g} +- {u['mc_se']:.2g} vs dJ_eps/dK = "
                             f"{u['grad_eps']:.3g} (z = {u['z']:.2f}).")


def hook_reduction(ctx: Any, density: str) -> Any:
    from verify.experiments import cached_run
    from verify.model import Recomputed

    r = cached_run(ctx, "variance")
    est, q = reduction_factor(r, density)
    band = paper_scale_band(r, q, est.ci)
    (vn, hn), (vp, hp) = naive_variances(ctx, density, (EPS_REF,)), paired_variances(ctx, density, (EPS_REF,))
    qi = float(vn[0] / vp[0])
    bad = disagreement("Var[psi]/Var[psi~]", "estimator_moments", q, "independent references", qi, EXACT_AGREEMENT, relative=True)
    return Recomputed(value=q, interval=band, methods={"quadrature (exact)": q, "Monte Carlo": est.value, f"exact: {hn} / {hp}": qi},
                      inconclusive_reason=bad,
                      settings=_settings(r, eps=EPS_REF),
                      detail=f"Var[psi]/Var[psi~] at eps = 1e-5: exact {q:.4g} (paper-scale band [{band[0]:.3g}, {band[1]:.3g}]), "
                             f"Monte Carlo {est.value:.3g} [{est.ci[0]:.3g}, {est.ci[1]:.3g}].")
