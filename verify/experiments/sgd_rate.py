r"""fig:sgd-rate: density-known projected Robbins--Monro SGD with psi~ (section 6; SM6 raw iterate).

Setup (fig:sgd-rate caption): K_{n+1} = Pi_{N_delta}[K_n - alpha_n psi~(B_n; K_n, eps)],
alpha_n = 2/(mu0 (n + 50)), eps = 1e-5, K_0 = K* + 0.05, one fresh sample per step, Polyak--Ruppert
tail average K_bar_n = (2/n) sum_{k=n/2+1}^n K_k, 60 seeds, n up to 1.2e5, D1-D4.  The driver is
numerics.algorithms.robbins_monro (all seeds at once) with numerics.algorithms.paired_estimator.

Choices the paper leaves open (recorded in :class:`SGDSettings`):

* N_delta and mu0: the paper gives mu0 only for D2 on N_0.14; we use delta = 0.14 and
  mu0 = numerics.local_constants(rho, 0.14).mu0 for every density (D4: L0 is infinite there --
  the pole of K = -1 sits on the kink -- but only mu0 enters the step rule);
* the gap: the paper reports (H/2)(K - K*)^2 ("gap_quadratic"); we also compute the exact
  J(K) - J* with numerics.cost ("gap_exact");
* N(eta) ("running-envelope estimator", not defined in the paper): with G(n) the median over seeds
  of the tail-averaged gap, N(eta) = min{n : G(m) <= eta for every m >= n}; eta on a geometric
  grid of :data:`N_ETA` points spanning :data:`ETA_DECADES` decades, from G's envelope at
  n_iter/2 upward (so every N(eta) is resolved inside the run).  :func:`sample_complexity_slope`
  shows the sensitivity to the aggregate (median/mean), the envelope (vs first passage) and the span.

The recomputes of the claims of fig:sgd-rate and SM6 from a run are in
:mod:`verify.experiments.sgd_rate_claims`.

Example
-------
>>> r = run_sgd("quick", seed=0, densities=("D2",))        # doctest: +SKIP
>>> gap_slope(r, "D2").slope < 0                           # doctest: +SKIP
True
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Optional

import numpy as np

import numerics
from numerics.algorithms import paired_estimator, robbins_monro
from numerics.streams import DirectStream
from verify.experiments.stats import (
    ScalarEstimate,
    SlopeEstimate,
    batch_slopes,
    bootstrap_slope,
    bootstrap_statistic,
    loglog_slope,
    resampled_median,
    seed_sequence,
)

__all__ = [
    "DENSITIES",
    "SGD_EPS",
    "WARM_START",
    "DELTA",
    "ETA_DECADES",
    "N_ETA",
    "SGDSettings",
    "SGDResult",
    "sgd_settings",
    "run_sgd",
    "gap_slope",
    "n_of_eta",
    "sample_complexity_slope",
    "sample_complexity_sensitivity",
    "tail_vs_raw_factor",
    "gap_definition_agreement",
    "SENSITIVITY_VARIANTS",
    "median_over_densities",
    "median_slope_by_definition",
]

DENSITIES = ("D1", "D2", "D3", "D4")
EXPERIMENT_KEY = 2
SGD_EPS = 1e-5  # fig:sgd-rate caption
WARM_START = 0.05  # K_0 = K* + 0.05 (caption)
DELTA = 0.14  # N_delta of section 6 (D2); used for every density (see module docstring)
STEP_OFFSET = 50  # alpha_n = 2/(mu0 (n + 50))
ETA_DECADES = 2.5  # "two and a half decades of tolerance"
N_ETA = 11  # eta grid points (4 per decade)
CHECKPOINTS_PER_DECADE = 10
#: N(eta) is read off the median gap on this many log-spaced n (N resolved to ~0.5%); the
#: envelope sup_{m >= n} G(m) is taken over these points
DENSE_POINTS = 2000


@dataclass(frozen=True)
class SGDSettings:
    mode: str
    n_seeds: int
    n_iter: int
    fit_range: tuple[float, float]
    delta: float
    eps: float
    warm_start: float
    note: str


def sgd_settings(mode: str) -> SGDSettings:
    """Full: 60 seeds, n_iter = 1.2e5, last decade [1.2e4, 1.2e5] (the paper's).
    Quick: 12 seeds, n_iter = 1.2e4, the last decade [1.2e3, 1.2e4] of that shorter run."""
    if mode == "full":
        return SGDSettings(mode, 60, 120_000, (1.2e4, 1.2e5), DELTA, SGD_EPS, WARM_START, "paper scale: 60 seeds, n <= 1.2e5")
    if mode == "quick":
        return SGDSettings(mode, 12, 12_000, (1.2e3, 1.2e4), DELTA, SGD_EPS, WARM_START,
                           "quick: 12 seeds, n <= 1.2e4; slopes on the last decade [1.2e3, 1.2e4] of this run")
    raise ValueError(f"mode must be 'quick' or 'full', got {mode!r}")


@dataclass(frozen=True)
class SGDResult:
    """Per density (axis 0): checkpoints n (shared), tail-averaged and raw iterates at the checkpoints
    (n_dens, n_seeds, n_ck), gaps (quadratic and exact) of both, and the median tail-averaged gap at
    EVERY n (n_dens, n_iter) for N(eta)."""

    settings: SGDSettings
    densities: tuple[str, ...]
    seed: int
    k_star: np.ndarray
    j_star: np.ndarray
    hessian: np.ndarray
    mu0: np.ndarray
    checkpoints: np.ndarray
    k_tail: np.ndarray
    k_raw: np.ndarray
    gap_tail: np.ndarray
    gap_tail_exact: np.ndarray
    gap_raw: np.ndarray
    gap_raw_exact: np.ndarray
    dense: np.ndarray  # the log-spaced n at which tail_dense is stored
    tail_dense: np.ndarray  # (n_dens, n_seeds, n_dense) quadratic gaps of K_bar_n at n in dense
    samples_used: np.ndarray
    seconds: float
    #: (n_dens, n_seeds, n_dense) the tail-averaged gains K_bar_n behind ``tail_dense`` (for an independent gap)
    tail_dense_k: Optional[np.ndarray] = None

    def index(self, density: str) -> int:
        if density not in self.densities:
            raise ValueError(f"density must be one of {self.densities}, got {density!r}")
        return self.densities.index(density)

    @property
    def n_seeds(self) -> int:
        return int(self.k_tail.shape[1])


def _checkpoints(n_iter: int) -> np.ndarray:
    k = int(math.ceil(math.log10(n_iter) * CHECKPOINTS_PER_DECADE))
    c = np.unique(np.round(np.geomspace(1.0, n_iter, k + 1)).astype(np.int64))
    return c[c >= 1]


def run_sgd(mode: str = "quick", seed: int = 0, *, densities: tuple[str, ...] = DENSITIES, n_seeds: Optional[int] = None,
            n_iter: Optional[int] = None, vectorized: bool = True) -> SGDResult:
    """Run the fig:sgd-rate experiment.  Density i uses SeedSequence(seed, spawn_key=(2, i)); run j its
    j-th child.  ``vectorized=False`` runs one seed at a time (benchmark only; identical numbers)."""
    st = sgd_settings(mode)
    ns = st.n_seeds if n_seeds is None else int(n_seeds)
    ni = st.n_iter if n_iter is None else int(n_iter)
    if ns < 1 or ni < 10:
        raise ValueError(f"need n_seeds >= 1 and n_iter >= 10, got {ns}, {ni}")
    st = SGDSettings(st.mode, ns, ni, st.fit_range, st.delta, st.eps, st.warm_start, st.note)
    t0 = time.perf_counter()
    ck = _checkpoints(ni)
    nd = len(densities)
    shp = (nd, ns, ck.size)
    out = {k: np.empty(shp) for k in ("k_tail", "k_raw", "gap_tail", "gap_tail_exact", "gap_raw", "gap_raw_exact")}
    dense = np.unique(np.round(np.geomspace(1.0, ni, DENSE_POINTS)).astype(np.int64))
    tail_dense = np.empty((nd, ns, dense.size))
    tail_dense_k = np.empty((nd, ns, dense.size))
    ks, js, hs, mus, used = (np.empty(nd) for _ in range(5))
    all_n = np.unique(np.concatenate([ck, dense]))
    for i, name in enumerate(densities):
        rho = numerics.paper_density(name)
        kr = numerics.k_star(rho)
        k = kr.k_star
        mu0 = numerics.local_constants(rho, st.delta).mu0
        ks[i], js[i], hs[i], mus[i] = k, kr.j_star, kr.hessian, mu0
        est = paired_estimator(rho, st.eps)
        ss = seed_sequence(seed, EXPERIMENT_KEY, i)
        if vectorized:
            res = robbins_monro(DirectStream(rho, ss, n_seeds=ns), est, k + st.warm_start, mu0, st.delta, k, ni,
                                step_offset=STEP_OFFSET)
            its = res.iterates
            path = res.tail_average_path(all_n)
            used[i] = res.samples_used
        else:
            rows, paths = [], []
            for child in np.random.SeedSequence(ss.entropy, spawn_key=ss.spawn_key).spawn(ns):
                res = robbins_monro(DirectStream(rho, child), est, k + st.warm_start, mu0, st.delta, k, ni, step_offset=STEP_OFFSET)
                rows.append(res.iterates[0])
                paths.append(res.tail_average_path(all_n)[0])
            its, path = np.stack(rows), np.stack(paths)
            used[i] = res.samples_used
        out["k_tail"][i] = path[:, np.searchsorted(all_n, ck)]
        out["k_raw"][i] = its[:, ck]
        tail_dense_k[i] = path[:, np.searchsorted(all_n, dense)]
        tail_dense[i] = kr.hessian / 2 * (tail_dense_k[i] - k) ** 2
        for key, K in (("tail", out["k_tail"][i]), ("raw", out["k_raw"][i])):
            out[f"gap_{key}"][i] = kr.hessian / 2 * (K - k) ** 2
            out[f"gap_{key}_exact"][i] = np.asarray(numerics.cost(rho, K)) - kr.j_star
        del its, path
    return SGDResult(st, tuple(densities), int(seed), ks, js, hs, mus, ck, out["k_tail"], out["k_raw"], out["gap_tail"],
                     out["gap_tail_exact"], out["gap_raw"], out["gap_raw_exact"], dense, tail_dense, used, time.perf_counter() - t0,
                     tail_dense_k)


# ------------------------------------------------------------------ derived numbers
def _gaps(r: SGDResult, density: str, averaging: str, gap: str) -> np.ndarray:
    i = r.index(density)
    if averaging not in ("tail", "raw"):
        raise ValueError(f"averaging must be 'tail' or 'raw', got {averaging!r}")
    if gap not in ("quadratic", "exact"):
        raise ValueError(f"gap must be 'quadratic' or 'exact', got {gap!r}")
    a = {"tail": r.gap_tail, "raw": r.gap_raw}[averaging] if gap == "quadratic" else {"tail": r.gap_tail_exact, "raw": r.gap_raw_exact}[averaging]
    return a[i]


def gap_slope(r: SGDResult, density: str, averaging: str = "tail", gap: str = "quadratic",
              fit_range: Optional[tuple[float, float]] = None) -> SlopeEstimate:
    """Last-decade slope of the median gap (95% bootstrap CI over seeds)."""
    i = r.index(density)
    return bootstrap_slope(r.checkpoints, _gaps(r, density, averaging, gap), fit_range or r.settings.fit_range, aggregate="median",
                           seed=seed_sequence(r.seed, EXPERIMENT_KEY, 100 + i, 0 if averaging == "tail" else 1))


def _envelope_n(G: np.ndarray, etas: np.ndarray, n: np.ndarray, envelope: bool = True) -> np.ndarray:
    """N(eta) = min{n: G(m) <= eta for all m >= n} (envelope) or min{n: G(n) <= eta} (first passage);
    G[..., j] is the gap at n[j] (leading axes: curves, e.g. bootstrap resamples).  nan where never
    reached.  Shape (..., len(etas))."""
    G = np.asarray(G, dtype=float)
    p = G.shape[-1]
    if envelope:
        env = np.maximum.accumulate(G[..., ::-1], axis=-1)[..., ::-1]  # sup_{m >= n} G(m), nonincreasing
        idx = np.sum(env[..., None, :] > etas[:, None], axis=-1)  # first n with env <= eta
        ok = idx < p
    else:
        below = G[..., None, :] <= etas[:, None]
        ok = below.any(axis=-1)
        idx = below.argmax(axis=-1)
    return np.where(ok, n[np.minimum(idx, p - 1)].astype(float), np.nan)


def eta_grid(r: SGDResult, density: str, decades: float = ETA_DECADES, n_eta: int = N_ETA, aggregate: str = "median") -> np.ndarray:
    """The eta grid of N(eta): from the envelope of the aggregate gap at n_iter/2, ``decades`` upward."""
    G = _aggregate(r.tail_dense[r.index(density)], aggregate)
    env = np.maximum.accumulate(G[::-1])[::-1]
    eta_min = float(env[int(np.searchsorted(r.dense, r.settings.n_iter // 2))])
    return eta_min * np.logspace(0.0, decades, n_eta)


def _aggregate(A: np.ndarray, aggregate: str) -> np.ndarray:
    A = np.asarray(A, dtype=float)
    if aggregate == "median":
        return np.median(A, axis=0)
    if aggregate == "mean":
        return np.mean(A, axis=0)
    raise ValueError(f"aggregate must be 'median' or 'mean', got {aggregate!r}")


def n_of_eta(r: SGDResult, density: str, etas: Optional[np.ndarray] = None, aggregate: str = "median", envelope: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(eta grid, N(eta)) from the aggregate tail-averaged gap curve."""
    e = eta_grid(r, density, aggregate=aggregate) if etas is None else np.asarray(etas, dtype=float)
    return e, _envelope_n(_aggregate(r.tail_dense[r.index(density)], aggregate), e, r.dense, envelope)


def sample_complexity_slope(r: SGDResult, density: str, *, aggregate: str = "median", envelope: bool = True,
                            decades: float = ETA_DECADES, n_resamples: int = 1000) -> SlopeEstimate:
    """Slope of log N(eta) vs log eta with a 95% bootstrap interval over seeds (eta grid fixed)."""
    i = r.index(density)
    A = r.tail_dense[i]
    etas = eta_grid(r, density, decades, aggregate=aggregate)
    Ns = _envelope_n(_aggregate(A, aggregate), etas, r.dense, envelope)
    ok = np.isfinite(Ns)
    fit = loglog_slope(etas[ok], Ns[ok])

    le = np.log10(etas)

    def stat(idx: np.ndarray) -> np.ndarray:  # every resample at once: idx (..., n_seeds)
        agg = resampled_median(A, idx) if aggregate == "median" else np.mean(A[idx], axis=-2)
        return batch_slopes(le, np.log10(_envelope_n(agg, etas, r.dense, envelope)))

    from verify.experiments.stats import _bootstrap_ci  # one implementation of the seed bootstrap

    ci = _bootstrap_ci(A.shape[0], stat, seed_sequence(r.seed, EXPERIMENT_KEY, 200 + i), n_resamples, vectorized=True)
    return SlopeEstimate(fit.slope, ci, (float(etas[ok].min()), float(etas[ok].max())), int(ok.sum()), A.shape[0], aggregate)


SENSITIVITY_VARIANTS = tuple((agg, env, dec) for agg in ("median", "mean") for env in (True, False) for dec in (2.0, 2.5, 3.0))


def sample_complexity_sensitivity(r: SGDResult, density: str, n_resamples: int = 300) -> dict[str, SlopeEstimate]:
    """N(eta) slope (with its bootstrap CI) under alternative definitions: aggregate median/mean,
    running envelope / first passage, eta spanning 2, 2.5 or 3 decades."""
    return {f"{agg}/{'envelope' if env else 'first-passage'}/{dec:g} decades":
            sample_complexity_slope(r, density, aggregate=agg, envelope=env, decades=dec, n_resamples=n_resamples)
            for agg, env, dec in SENSITIVITY_VARIANTS}


def tail_vs_raw_factor(r: SGDResult, density: str, fit_range: Optional[tuple[float, float]] = None) -> ScalarEstimate:
    """Geometric mean over the checkpoints in ``fit_range`` (default: the last decade) of
    median raw gap / median tail-averaged gap, with a 95% bootstrap CI over seeds."""
    i = r.index(density)
    lo, hi = fit_range or r.settings.fit_range
    m = (r.checkpoints >= lo * (1 - 1e-9)) & (r.checkpoints <= hi * (1 + 1e-9))
    data = np.stack([r.gap_raw[i][:, m], r.gap_tail[i][:, m]], axis=1)  # (seeds, 2, n_ck)

    def stat(d: np.ndarray) -> float:
        return float(np.exp(np.mean(np.log(np.median(d[:, 0], axis=0) / np.median(d[:, 1], axis=0)))))

    return bootstrap_statistic(data, stat, seed=seed_sequence(r.seed, EXPERIMENT_KEY, 300 + i))


def gap_definition_agreement(r: SGDResult, density: str) -> dict[str, float]:
    """max over checkpoints n >= 100 of |median quadratic / median exact - 1| (tail and raw), and at n = 1."""
    i = r.index(density)
    m = r.checkpoints >= 100
    out = {}
    for key, q, e in (("tail", r.gap_tail[i], r.gap_tail_exact[i]), ("raw", r.gap_raw[i], r.gap_raw_exact[i])):
        rel = np.abs(np.median(q, axis=0) / np.median(e, axis=0) - 1.0)
        out[key] = float(np.max(rel[m]))
        out[f"{key}_n1"] = float(rel[0])
    return out


# ------------------------------------------------------------------ median over densities
def _slope_stat(r: SGDResult, density: str, which: str):
    """idx -> slope of the resampled seeds for one density ('gap' or 'N'); idx has shape (..., n_seeds)
    (a batch of resamples) and the result shape (...)."""
    i = r.index(density)
    if which == "gap":
        lo, hi = r.settings.fit_range
        m = (r.checkpoints >= lo * (1 - 1e-9)) & (r.checkpoints <= hi * (1 + 1e-9))
        x = np.log10(r.checkpoints[m])
        Y = r.gap_tail[i][:, m]
        return lambda idx: batch_slopes(x, np.log10(resampled_median(Y, idx)))
    A = r.tail_dense[i]
    etas = eta_grid(r, density)
    le = np.log10(etas)
    return lambda idx: batch_slopes(le, np.log10(_envelope_n(resampled_median(A, idx), etas, r.dense, True)))


def median_over_densities(r: SGDResult, which: str, n_resamples: int = 1000) -> ScalarEstimate:
    """Median over the densities of the gap slopes (which='gap') or N(eta) slopes (which='N'), with a
    95% bootstrap interval resampling the seeds of every density independently (scipy.stats.bootstrap,
    one sample per density, paired=False)."""
    import scipy.stats

    if which not in ("gap", "N"):
        raise ValueError(f"which must be 'gap' or 'N', got {which!r}")
    stats = [_slope_stat(r, d, which) for d in r.densities]
    full = np.arange(r.n_seeds)
    value = float(np.median([s(full) for s in stats]))
    rng = np.random.Generator(np.random.PCG64(seed_sequence(r.seed, EXPERIMENT_KEY, 500 + (which == "N"))))

    def stat(*idx: np.ndarray, axis: int = -1) -> np.ndarray:  # every resample at once (the same draws as one by one)
        return np.median(np.stack([s(np.asarray(j, dtype=int)) for s, j in zip(stats, idx)]), axis=0)

    res = scipy.stats.bootstrap(tuple(full for _ in stats), stat, vectorized=True, paired=False, n_resamples=n_resamples,
                                confidence_level=0.95, method="percentile", rng=rng)
    return ScalarEstimate(value, (float(res.confidence_interval.low), float(res.confidence_interval.high)), r.n_seeds)


def median_slope_by_definition(r: SGDResult) -> dict[str, float]:
    """Median over the densities of the N(eta) slope, for each definition of N(eta) in
    :data:`SENSITIVITY_VARIANTS` (aggregate / envelope or first passage / decades of eta)."""
    variants = {}
    for agg, env, dec in SENSITIVITY_VARIANTS:
        vals = []
        for d in r.densities:
            etas = eta_grid(r, d, dec, aggregate=agg)
            n = _envelope_n(_aggregate(r.tail_dense[r.index(d)], agg), etas, r.dense, env)
            m = np.isfinite(n)
            vals.append(loglog_slope(etas[m], n[m]).slope)
        variants[f"{agg}/{'envelope' if env else 'first-passage'}/{dec:g} decades"] = float(np.median(vals))
    return variants
