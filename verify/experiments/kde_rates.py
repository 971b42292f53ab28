"""lem:uniform-kde-rates measured: the sup-norm KDE errors nu_{n1}, nu'_{n1} over n1 and seeds.

lem:uniform-kde-rates predicts, on an interior interval I and at the bandwidth
h = c_h (log n1/n1)^{1/(2s+1)},

    nu_{n1}  = sup_I |rho_hat - rho|   = O((log n1/n1)^{s/(2s+1)}),
    nu'_{n1} = sup_I |rho_hat' - rho'| = O((log n1/n1)^{(s-1)/(2s+1)}).

:func:`measure_kde_rates` draws, for each n1 and replication, a sample from rho, builds the KDE
(:func:`numerics.kde.kde`, Algorithm 2's or the lemma's bandwidth), measures both errors on a grid
of I (:func:`numerics.kde.sup_errors`) and fits the log-log slopes of their medians against
log(log n1/n1).  The slopes are measured and reported, never asserted.

Example
-------
>>> from numerics import paper_density
>>> r = measure_kde_rates(paper_density("D2"), 2, [200, 2000], seeds=2, n_grid=101)
>>> r.nu.shape, r.predicted_nu
((2, 2), 0.4)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional, Sequence

import numpy as np

from numerics.kde import DEFAULT_RTOL, algorithm2_bandwidth, kde, lemma_bandwidth, sup_errors
from numerics.kde.inputs import check_interval
from numerics.kde.kernels import check_kernel_order
from numerics.validation import check_int_at_least, check_positive

__all__ = ["KDERates", "measure_kde_rates"]


@dataclass(frozen=True, eq=False)
class KDERates:
    """Measured sup-norm KDE errors per n1 (quantiles over seeds) and fitted log-log slopes.

    ``slope_nu`` / ``slope_nu_prime``: least-squares slope of log(median nu) against
    log(log n1 / n1); the predictions of lem:uniform-kde-rates are
    ``predicted_nu = s/(2s+1)`` and ``predicted_nu_prime = (s-1)/(2s+1)``.
    ``nu[i, r]``: seed r at n1_values[i].  ``quantiles`` are the levels of
    ``nu_quantiles`` / ``nu_prime_quantiles`` (rows: n1, columns: levels).
    ``max_h_over_margin`` > 1 means the largest bandwidth reached the endpoint
    zone (the KDE's boundary bias can then enter I).
    """

    s: int
    c_h: float
    bandwidth: str
    interval: tuple[float, float]
    n1_values: tuple[int, ...]
    n_seeds: int
    h_median: np.ndarray
    nu: np.ndarray
    nu_prime: np.ndarray
    quantiles: tuple[float, ...]
    nu_median: np.ndarray
    nu_prime_median: np.ndarray
    nu_quantiles: np.ndarray
    nu_prime_quantiles: np.ndarray
    slope_nu: float
    slope_nu_prime: float
    predicted_nu: float
    predicted_nu_prime: float
    max_h_over_margin: float


def _replications(seeds: Any, seed: int) -> list[np.random.SeedSequence]:
    """One SeedSequence per replication: ``SeedSequence(seed).spawn(R)`` for a count R, else one per given seed."""
    if isinstance(seeds, (int, np.integer)) and not isinstance(seeds, bool):
        R = check_int_at_least("seeds", seeds, 1)
        return np.random.SeedSequence(seed).spawn(R)
    reps = [np.random.SeedSequence(check_int_at_least("seeds entry", v, 0)) for v in seeds]
    if not reps:
        raise ValueError("seeds must be a positive count or a non-empty sequence of seeds")
    return reps


def _interior_interval(rho: Any, interval: Optional[tuple[float, float]]) -> tuple[tuple[float, float], float]:
    """I (default: the middle half of rho's support) and its margin min(I_lo - lo, hi - I_hi) to the support's ends."""
    lo, hi = rho.support
    if interval is None:
        w = hi - lo
        interval = (lo + 0.25 * w, hi - 0.25 * w)
    I = check_interval(interval)
    if not (lo <= I[0] and I[1] <= hi):
        raise ValueError(f"interval {I} must lie inside rho's support [{lo}, {hi}]")
    return I, min(I[0] - lo, hi - I[1])


def _measure(
    rho: Any, s: int, c_h: float, bandwidth: str, ns: tuple[int, ...], reps: list[np.random.SeedSequence],
    I: tuple[float, float], n_grid: int, rtol: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(nu, nu', h) per (n1, replication); replication r's SeedSequence spawns one child per n1."""
    children = [r.spawn(len(ns)) for r in reps]
    nu = np.empty((len(ns), len(reps)))
    nup = np.empty_like(nu)
    hs = np.empty_like(nu)
    for i, n in enumerate(ns):
        for r in range(len(reps)):
            x = rho.sample(np.random.default_rng(children[r][i]), n)
            h = algorithm2_bandwidth(x, s, c_h) if bandwidth == "algorithm2" else lemma_bandwidth(n, s, c_h)
            est = kde(x, h, s, rtol=rtol)
            e = sup_errors(est, rho, I, n_grid=n_grid)
            nu[i, r], nup[i, r], hs[i, r] = e.nu, e.nu_prime, h
    return nu, nup, hs


def measure_kde_rates(
    rho: Any,
    s: int,
    n1_values: Sequence[int],
    seeds: int | Sequence[int],
    c_h: float = 1.0,
    interval: Optional[tuple[float, float]] = None,
    *,
    seed: int = 0,
    bandwidth: str = "algorithm2",
    quantiles: tuple[float, ...] = (0.1, 0.5, 0.9),
    n_grid: int = 2001,
    rtol: float = DEFAULT_RTOL,
) -> KDERates:
    """nu_{n1}, nu'_{n1} of lem:uniform-kde-rates over seeds and their log-log slopes.

    For each n1 and replication r, draws B_1..B_n1 ~ rho with the Generator of
    ``SeedSequence(.).spawn``: ``seeds`` an int R means R replications spawned from
    ``SeedSequence(seed)``; a sequence of ints uses ``SeedSequence(seed_r)``.  Each
    replication's SeedSequence is spawned once more into one child per n1.  The
    bandwidth is ``algorithm2_bandwidth`` (default) or ``lemma_bandwidth``.
    Default I: the middle half of rho's support, [lo + w/4, hi - w/4] (w = hi - lo),
    a fixed interior interval (pass I = [b_min + tau/2, b_max - tau/2] for the paper's).
    Nothing is asserted about the slopes: they are measured and reported.
    """
    s_k = check_kernel_order(s)
    c_h = check_positive("c_h", c_h)
    if bandwidth not in ("algorithm2", "lemma"):
        raise ValueError(f"bandwidth must be 'algorithm2' or 'lemma', got {bandwidth!r}")
    ns = tuple(check_int_at_least("n1_values entry", n, 2) for n in n1_values)
    if len(ns) < 2:
        raise ValueError(f"n1_values needs at least 2 sample sizes to fit a slope, got {list(n1_values)!r}")
    reps = _replications(seeds, seed)
    I, margin = _interior_interval(rho, interval)
    nu, nup, hs = _measure(rho, s_k, c_h, bandwidth, ns, reps, I, n_grid, rtol)
    xlog = np.log(np.log(np.array(ns, dtype=float)) / np.array(ns, dtype=float))
    med0 = np.median(nu, axis=1)
    med1 = np.median(nup, axis=1)
    slope0 = float(np.polyfit(xlog, np.log(med0), 1)[0])
    slope1 = float(np.polyfit(xlog, np.log(med1), 1)[0])
    q = tuple(float(v) for v in quantiles)
    return KDERates(
        s=s_k,
        c_h=c_h,
        bandwidth=bandwidth,
        interval=I,
        n1_values=ns,
        n_seeds=len(reps),
        h_median=np.median(hs, axis=1),
        nu=nu,
        nu_prime=nup,
        quantiles=q,
        nu_median=med0,
        nu_prime_median=med1,
        nu_quantiles=np.quantile(nu, q, axis=1).T,
        nu_prime_quantiles=np.quantile(nup, q, axis=1).T,
        slope_nu=slope0,
        slope_nu_prime=slope1,
        predicted_nu=s_k / (2 * s_k + 1),
        predicted_nu_prime=(s_k - 1) / (2 * s_k + 1),
        max_h_over_margin=float(np.max(hs)) / margin if margin > 0 else math.inf,
    )
