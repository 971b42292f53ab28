"""Statistics shared by the experiments: log-log slopes with bootstrap intervals, IQR bands.

* :func:`loglog_slope` -- ordinary least squares of log10 y on log10 x (the paper's "empirical
  slope" of a log-log plot), optionally restricted to a closed x-range;
* :func:`bootstrap_slope` -- the slope of an aggregate (median or mean over seeds) of per-seed
  curves, with a 95% interval over seeds (whole seeds are left out or resampled, so the
  within-seed correlation of a trajectory is kept): for the mean, the jackknife t-interval
  (:func:`jackknife_t_ci`); for the median (not smooth: the jackknife is inconsistent for it), the
  percentile bootstrap (``scipy.stats.bootstrap``);
* :func:`jackknife_t_ci` -- est +- t_{n-1, 0.975} * (leave-one-seed-out jackknife standard error).
  Measured coverage (tests/test_interval_coverage.py, the naive-variance design: 7 eps points on
  [1e-5, 1e-2], 8 seeds, M = 5e4, gamma-distributed per-seed variances with the exact mean, 400
  replications): 93%, against 78% for the 8-seed percentile bootstrap it replaces (its interval ignores the
  Jensen bias of log(mean) and the small-sample narrowness of the bootstrap distribution);
* :func:`bootstrap_statistic` -- the same for any scalar statistic of per-seed data;
* :func:`mean_interval` -- the mean of independent runs with its 95% BCa bootstrap interval
  (percentile fallback), the interval of a guarantee ratio E[J(K_hat) - J*]/eta;
* :func:`iqr_band` -- the median and inter-quartile range over seeds (the paper's bands).

Every resampling is driven by a ``numpy.random.SeedSequence`` -> same seed, same interval.

Example
-------
>>> import numpy as np
>>> x = np.geomspace(1.0, 100.0, 9)
>>> fit = loglog_slope(x, 3.0 * x ** -1.0)
>>> round(fit.slope, 12)
-1.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Optional

import numpy as np
import scipy  # scipy.stats: loaded on first use (scipy's lazy submodules), its import costs 0.3 s

from numerics.validation import check_int_at_least

__all__ = [
    "CONFIDENCE",
    "N_BOOTSTRAP",
    "LogLogFit",
    "SlopeEstimate",
    "ScalarEstimate",
    "loglog_slope",
    "bootstrap_slope",
    "bootstrap_statistic",
    "MEAN_INTERVAL_RESAMPLES",
    "mean_interval",
    "iqr_band",
    "seed_sequence",
    "jackknife_t_ci",
    "batch_slopes",
    "resampled_median",
]

#: the interval level the brief and the registry ask for
CONFIDENCE = 0.95
#: bootstrap resamples: the percentile interval's Monte-Carlo error at 2000 resamples is a few
#: percent of its width, far below the sampling error it describes
N_BOOTSTRAP = 2000
#: resamples of :func:`mean_interval`: BCa's acceleration and bias corrections are themselves
#: estimated from the resamples, so it takes more of them than the percentile interval
MEAN_INTERVAL_RESAMPLES = 4000


@dataclass(frozen=True)
class LogLogFit:
    """Least-squares line log10 y = slope * log10 x + intercept on ``n_points`` points in ``x_range``."""

    slope: float
    intercept: float
    x_range: tuple[float, float]
    n_points: int


@dataclass(frozen=True)
class SlopeEstimate:
    """A fitted slope (of the aggregate curve) and its 95% bootstrap interval over seeds."""

    slope: float
    ci: tuple[float, float]
    x_range: tuple[float, float]
    n_points: int
    n_seeds: int
    aggregate: str


@dataclass(frozen=True)
class ScalarEstimate:
    """A statistic of per-seed data and its 95% bootstrap interval over seeds."""

    value: float
    ci: tuple[float, float]
    n_seeds: int


def seed_sequence(seed: int, *keys: int) -> np.random.SeedSequence:
    """SeedSequence(seed) specialised by integer ``keys`` (one stream per experiment/density/use)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a nonnegative integer, got {seed!r}")
    return np.random.SeedSequence(int(seed), spawn_key=tuple(int(k) for k in keys))


def _select(x: np.ndarray, x_range: Optional[tuple[float, float]]) -> np.ndarray:
    if x_range is None:
        return np.ones(x.shape, dtype=bool)
    lo, hi = (float(v) for v in x_range)
    if not (0.0 < lo <= hi):
        raise ValueError(f"x_range must satisfy 0 < lo <= hi, got {x_range!r}")
    rel = 1e-9  # grid points computed as 10**k must count as inside [10**a, 10**b]
    return (x >= lo * (1 - rel)) & (x <= hi * (1 + rel))


def loglog_slope(x: np.ndarray, y: np.ndarray, x_range: Optional[tuple[float, float]] = None) -> LogLogFit:
    """OLS slope of log10 y against log10 x over the points with x in ``x_range`` (all if None).

    ValueError if fewer than two usable points, or a selected y is not finite and positive.
    """
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if x.shape != y.shape:
        raise ValueError(f"x and y must have the same length, got {x.size} and {y.size}")
    if np.any(~np.isfinite(x)) or np.any(x <= 0):
        raise ValueError("x must be finite and positive (valid range: (0, inf))")
    m = _select(x, x_range)
    if np.count_nonzero(m) < 2:
        raise ValueError(f"need at least 2 points with x in {x_range!r}, got {int(np.count_nonzero(m))}")
    ys = y[m]
    if np.any(~np.isfinite(ys)) or np.any(ys <= 0):
        raise ValueError(f"y must be finite and positive on the fit range (valid range: (0, inf)), got min {float(np.min(ys))!r}")
    lx, ly = np.log10(x[m]), np.log10(ys)
    slope, intercept = np.polyfit(lx, ly, 1)
    xs = x[m]
    return LogLogFit(float(slope), float(intercept), (float(xs.min()), float(xs.max())), int(m.sum()))


_AGGREGATES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "median": lambda a: np.median(a, axis=0),
    "mean": lambda a: np.mean(a, axis=0),
}


def resampled_median(Y: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``np.median(Y[idx], axis=-2)`` -- the median over the resampled seeds ``idx`` (shape (..., n)) of
    ``Y`` (n_seeds, p), shape (..., p) -- by one in-place sort of the resampled block (the same bits,
    about 2.5x faster than np.median's partition along a strided axis).

    >>> import numpy as np
    >>> Y = np.arange(12.0).reshape(4, 3); idx = np.array([[0, 1, 1, 3], [2, 2, 2, 0]])
    >>> bool(np.array_equal(resampled_median(Y, idx), np.median(Y[idx], axis=-2)))
    True
    """
    X = np.asarray(Y, dtype=float)[idx]
    X.sort(axis=-2)
    n = X.shape[-2]
    if n % 2:
        return X[..., n // 2, :]
    return 0.5 * (X[..., n // 2 - 1, :] + X[..., n // 2, :])


def batch_slopes(lx: np.ndarray, ly: np.ndarray) -> np.ndarray:
    """Least-squares slopes of ``ly`` (shape (..., p); NaN marks a missing point) against ``lx`` (p,),
    one per leading index: sum w (lx - mx)(ly - my) / sum w (lx - mx)^2 over the finite points
    (w = 1), NaN where fewer than 2 remain -- ``np.polyfit(lx[ok], ly[ok], 1)[0]`` of every row at once.

    >>> import numpy as np
    >>> batch_slopes(np.array([0.0, 1.0, 2.0]), np.array([[1.0, 3.0, 5.0], [np.nan, 1.0, 0.0], [np.nan, np.nan, 1.0]]))
    array([ 2., -1., nan])
    """
    lx = np.asarray(lx, dtype=float)
    ly = np.asarray(ly, dtype=float)
    w = np.isfinite(ly)
    cnt = w.sum(axis=-1)
    y = np.where(w, ly, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mx = (w * lx).sum(axis=-1) / cnt
        my = y.sum(axis=-1) / cnt
        dx = np.where(w, lx - mx[..., None], 0.0)
        out = (dx * (y - my[..., None])).sum(axis=-1) / (dx * dx).sum(axis=-1)
    return np.where(cnt >= 2, out, np.nan)


def _bootstrap_ci(n: int, stat: Callable[[np.ndarray], Any], seed: np.random.SeedSequence, n_resamples: int,
                  vectorized: bool = False) -> tuple[float, float]:
    """Percentile interval of ``stat(idx)`` over seed-index resamples (scipy.stats.bootstrap).

    ``vectorized``: ``stat`` takes a batch of index vectors, shape (..., n), and returns shape (...);
    scipy draws the same resamples either way (the same ``rng`` stream), so only the speed differs."""
    if n < 2:
        return (math.nan, math.nan)
    rng = np.random.Generator(np.random.PCG64(seed))
    res = scipy.stats.bootstrap(
        (np.arange(n),),
        (lambda idx: stat(np.asarray(idx, dtype=int))) if not vectorized else (lambda idx, axis=-1: stat(np.asarray(idx, dtype=int))),
        vectorized=vectorized,
        n_resamples=n_resamples,
        confidence_level=CONFIDENCE,
        method="percentile",
        rng=rng,
    )
    return (float(res.confidence_interval.low), float(res.confidence_interval.high))


def jackknife_t_ci(n: int, stat: Callable[[np.ndarray], float], estimate: float) -> tuple[float, float]:
    """95% jackknife t-interval over ``n`` seeds: estimate +- t_{n-1,0.975} * SE_jack, with
    SE_jack^2 = (n-1)/n * sum_i (stat(all but seed i) - mean_i)^2 (Tukey; Efron & Tibshirani ch. 11).
    ``stat(idx)`` evaluates the statistic on the seeds ``idx``.  Fewer than 3 seeds: (nan, nan).

    >>> import numpy as np
    >>> x = np.array([1.0, 2.0, 3.0, 4.0])
    >>> lo, hi = jackknife_t_ci(4, lambda idx: float(np.mean(x[idx])), 2.5)
    >>> bool(np.isclose(hi - 2.5, 3.182446305284263 * np.std(x, ddof=1) / 2))
    True
    """
    if n < 3:
        return (math.nan, math.nan)
    allidx = np.arange(n)
    jk = np.array([stat(np.delete(allidx, i)) for i in range(n)], dtype=float)
    if not np.all(np.isfinite(jk)):
        return (math.nan, math.nan)
    se = math.sqrt((n - 1) / n * float(np.sum((jk - jk.mean()) ** 2)))
    q = float(scipy.stats.t.ppf(0.5 + CONFIDENCE / 2, n - 1))
    return (float(estimate - q * se), float(estimate + q * se))


def bootstrap_slope(
    x: np.ndarray,
    Y: np.ndarray,
    x_range: Optional[tuple[float, float]] = None,
    *,
    aggregate: str = "median",
    seed: Optional[np.random.SeedSequence] = None,
    n_resamples: int = N_BOOTSTRAP,
) -> SlopeEstimate:
    """Slope of log10(aggregate over seeds of Y) vs log10 x, with a 95% interval over seeds.

    ``Y`` has shape (n_seeds, len(x)); ``aggregate`` is "median" or "mean".  Mean: the jackknife
    t-interval (:func:`jackknife_t_ci`); median: the percentile bootstrap over seeds
    (``n_resamples`` resamples).

    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> x = np.geomspace(1, 1e3, 10)
    >>> Y = x ** -0.5 * np.exp(0.05 * rng.standard_normal((20, 10)))
    >>> est = bootstrap_slope(x, Y, seed=np.random.SeedSequence(1))
    >>> est.ci[0] < -0.5 < est.ci[1]
    True
    """
    if aggregate not in _AGGREGATES:
        raise ValueError(f"aggregate must be one of {sorted(_AGGREGATES)}, got {aggregate!r}")
    Y = np.asarray(Y, dtype=float)
    x = np.asarray(x, dtype=float).ravel()
    if Y.ndim != 2 or Y.shape[1] != x.size:
        raise ValueError(f"Y must have shape (n_seeds, {x.size}), got {Y.shape}")
    n_resamples = check_int_at_least("n_resamples", n_resamples, 10)
    agg = _AGGREGATES[aggregate]
    m = _select(x, x_range)
    xm, Ym = x[m], Y[:, m]
    fit = loglog_slope(xm, agg(Ym))

    def stat(idx: np.ndarray) -> float:
        a = agg(Ym[idx])
        if np.any(a <= 0) or np.any(~np.isfinite(a)):
            return math.nan
        return float(np.polyfit(np.log10(xm), np.log10(a), 1)[0])

    if aggregate == "mean":
        ci = jackknife_t_ci(Y.shape[0], stat, fit.slope)
    else:  # every resample at once: the median over the resampled seeds, then the least-squares slope
        lxc = np.log10(xm) - np.mean(np.log10(xm))

        def slopes(idx: np.ndarray) -> np.ndarray:
            a = resampled_median(Ym, idx)
            ly = np.where((a > 0) & np.isfinite(a), np.log10(np.where(a > 0, a, 1.0)), np.nan)  # any invalid point: NaN slope
            return (ly - np.mean(ly, axis=-1, keepdims=True)) @ lxc / (lxc @ lxc)

        ci = _bootstrap_ci(Y.shape[0], slopes, seed or np.random.SeedSequence(0), n_resamples, vectorized=True)
    return SlopeEstimate(fit.slope, ci, fit.x_range, fit.n_points, int(Y.shape[0]), aggregate)


def bootstrap_statistic(
    data: np.ndarray,
    statistic: Callable[[np.ndarray], float],
    *,
    seed: Optional[np.random.SeedSequence] = None,
    n_resamples: int = N_BOOTSTRAP,
    method: str = "percentile",
) -> ScalarEstimate:
    """``statistic(data)`` (data indexed by seed along axis 0) with a 95% interval over seeds:
    ``method`` "percentile" (bootstrap) or "jackknife-t" (:func:`jackknife_t_ci`, for smooth statistics).

    >>> import numpy as np
    >>> est = bootstrap_statistic(np.arange(10.0), lambda d: float(np.mean(d)), seed=np.random.SeedSequence(0))
    >>> est.value, est.ci[0] < 4.5 < est.ci[1]
    (4.5, True)
    """
    data = np.asarray(data)
    if data.ndim < 1 or data.shape[0] < 1:
        raise ValueError(f"data must have at least one seed along axis 0, got shape {data.shape}")
    n_resamples = check_int_at_least("n_resamples", n_resamples, 10)
    if method not in ("percentile", "jackknife-t"):
        raise ValueError(f"method must be 'percentile' or 'jackknife-t', got {method!r}")
    value = float(statistic(data))
    if method == "jackknife-t":
        return ScalarEstimate(value, jackknife_t_ci(data.shape[0], lambda idx: float(statistic(data[idx])), value), int(data.shape[0]))
    ci = _bootstrap_ci(data.shape[0], lambda idx: float(statistic(data[idx])), seed or np.random.SeedSequence(0), n_resamples)
    return ScalarEstimate(value, ci, int(data.shape[0]))


def mean_interval(x: np.ndarray, seed: int, *, n_resamples: int = MEAN_INTERVAL_RESAMPLES) -> tuple[float, float, float]:
    """(mean, lo, hi): the mean of independent runs ``x`` and its 95% BCa bootstrap interval.

    ``scipy.stats.bootstrap(method="BCa")`` driven by ``numpy.random.default_rng(seed)``; when BCa
    is degenerate (a non-finite end) the percentile interval of the same resampling replaces it.
    Fewer than two runs: (mean, nan, nan) (no interval); all runs equal: (mean, mean, mean).

    >>> import numpy as np
    >>> m, lo, hi = mean_interval(np.arange(10.0), seed=0)
    >>> m, lo < 4.5 < hi
    (4.5, True)
    >>> mean_interval(np.array([2.0]), seed=0)
    (2.0, nan, nan)
    """
    x = np.asarray(x)
    m = float(np.mean(x))
    if x.size < 2:
        return m, math.nan, math.nan
    if not np.ptp(x) > 0:
        return m, m, m
    r = scipy.stats.bootstrap((x,), np.mean, confidence_level=CONFIDENCE, n_resamples=n_resamples, method="BCa",
                              random_state=np.random.default_rng(seed))
    lo, hi = float(r.confidence_interval.low), float(r.confidence_interval.high)
    if not (math.isfinite(lo) and math.isfinite(hi)):  # BCa degenerate: fall back to the percentile interval
        r = scipy.stats.bootstrap((x,), np.mean, confidence_level=CONFIDENCE, n_resamples=n_resamples, method="percentile",
                                  random_state=np.random.default_rng(seed))
        lo, hi = float(r.confidence_interval.low), float(r.confidence_interval.high)
    return m, lo, hi


def iqr_band(Y: np.ndarray, axis: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(25th percentile, median, 75th percentile) over seeds (``axis``): the paper's bands."""
    Y = np.asarray(Y, dtype=float)
    q = np.percentile(Y, [25.0, 50.0, 75.0], axis=axis)
    return q[0], q[1], q[2]
