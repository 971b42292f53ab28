r"""Uncertainty of data-driven answers: 95% intervals for K*, H(K*), J* and the local constants of a KDE channel.

Two intervals for each quantity of a channel estimated from n observed gains
(:func:`numerics.from_samples`, the KDE of section 4.3):

* **bootstrap** (:func:`scipy.stats.bootstrap`, BCa for n <= :data:`BCA_MAX_N`, percentile above):
  the gains are resampled, the KDE of each resample (bandwidth h and support held at the
  full-sample values) gives K*, H(K*), J*.  Vectorized over resamples: each quantity is a ratio of
  sums over the gains of one-gain integrals (:mod:`verify.channel.kde_functionals`), tabulated once
  on a grid of :data:`GRID` gains K, so a resample costs two matrix products; K* is the root of the
  resample's PV gradient closest to the full-sample K* (cubic Hermite on the grid, slopes H), H and
  J* are Hermite-interpolated there.
* **asymptotic** (delta method, the first-order expansion eq. plug-and-solve-ift in the proof of
  prop:plug-and-solve-rate): K_hat - K* = -(1/n) sum_i phi_{K*,h}(B_i) / (Z H) + o_p, so
  sd(K_hat) = sd(phi(B))/(Z H sqrt(n)) with phi the one-gain PV gradient and Z the KDE's mass on
  the support; H(K_hat) and J* by the same expansion of a ratio of means (their influence functions
  in :func:`_asymptotic`).  Both are centred at the estimate: the smoothing bias O(h^s) of the KDE is
  not in either interval (the proof bounds it, it does not estimate it).

:func:`basin_intervals` gives the bootstrap intervals of mu0, L0 and C_b on N_delta = [K* - delta, K* + delta]
(grid nodes in the basin and its two ends; the same resamples, same seed).

Example
-------
>>> import numpy as np, numerics
>>> x = numerics.beta(2.0, 5.0, 0.3, 1.8).sample(np.random.default_rng(1), 400)
>>> u = bootstrap_uncertainty(numerics.from_samples(x, support=(0.3, 1.8)), n_resamples=100, seed=0)
>>> lo, hi = u.k_star.bootstrap
>>> bool(lo < u.k_star.estimate < hi), u.method
(True, 'BCa')
"""

from __future__ import annotations

from verify.channel.defaults import DEFAULT_RESAMPLES

import math
import warnings
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np
import scipy  # scipy.stats: loaded on first use (scipy's lazy submodules), its import costs 0.3 s

from verify.channel.kde_functionals import OneGainIntegrals, one_gain_integrals

__all__ = ["GRID", "BCA_MAX_N", "DEFAULT_RESAMPLES", "QuantityInterval", "Uncertainty", "bootstrap_uncertainty", "basin_intervals"]

#: gains K on which the one-gain integrals are tabulated (over K* +- 0.9 d_max)
GRID = 129
#: BCa needs a jackknife of n statistics of n - 1 gains (O(n^2) memory): percentile above this n
BCA_MAX_N = 4000


@dataclass(frozen=True)
class QuantityInterval:
    """A quantity's estimate (numerics on the KDE), its bootstrap and asymptotic (delta-method) intervals."""

    estimate: float
    bootstrap: tuple[float, float]
    asymptotic: tuple[float, float]
    bootstrap_sd: float
    asymptotic_sd: float


@dataclass(frozen=True, eq=False)
class Uncertainty:
    """Intervals for ``k_star``, ``hessian``, ``j_star``; ``level`` (0.95), ``n_resamples``, ``method``,
    ``seed``, ``no_root`` (resamples whose PV gradient has no root in the grid window: dropped),
    ``window`` (the K grid's range), and the tables behind them (``_table``, ``_rng_seed``)."""

    k_star: QuantityInterval
    hessian: QuantityInterval
    j_star: QuantityInterval
    level: float
    n_resamples: int
    method: str
    seed: int
    no_root: int
    window: tuple[float, float]
    n: int
    _rho: Any
    _table: OneGainIntegrals
    _stacked: np.ndarray


def _counts(idx: np.ndarray, n: int) -> np.ndarray:
    """Row-wise occurrence counts of the resampled indices: (B, m) ints -> (B, n) floats."""
    idx = np.atleast_2d(np.asarray(idx, dtype=np.int64))
    B = idx.shape[0]
    flat = (idx + n * np.arange(B)[:, None]).ravel()
    return np.bincount(flat, minlength=B * n).reshape(B, n).astype(float)


def _hermite(y0, y1, m0, m1, d, s):
    s2, s3 = s * s, s * s * s
    return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * d * m0 + (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * d * m1


def _stacked(t: OneGainIntegrals) -> np.ndarray:
    """(n, 5 nK + 1) contiguous: phi, dphi, d2phi, j, r tables and z, so a resample costs one product."""
    return np.ascontiguousarray(np.concatenate([t.phi, t.dphi, t.d2phi, t.j, t.r, t.z[None, :]], axis=0).T)


def _sums(M: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, ...]:
    """(G, H, H2, J, R, Z): the count-weighted sums of each table (rows: resamples)."""
    S = C @ M
    nK = (M.shape[1] - 1) // 5
    return tuple(S[:, i * nK:(i + 1) * nK] for i in range(5)) + (S[:, -1],)


def _roots(t: OneGainIntegrals, S: tuple[np.ndarray, ...], j_hat: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(K*, H(K*), J*, Z) of each resample (sums S of :func:`_sums`); NaN where no root lies in the window."""
    G, H, H2, J, _, Z = S
    cand = (G[:, :-1] <= 0) & (G[:, 1:] > 0)
    dist = np.where(cand, np.abs(np.arange(cand.shape[1]) - j_hat)[None, :], np.inf)
    j = np.argmin(dist, axis=1)
    ok = np.isfinite(dist[np.arange(len(j)), j])
    r = np.arange(len(j))
    K, d = t.K, t.K[1] - t.K[0]
    g0, g1, m0, m1 = G[r, j], G[r, j + 1], H[r, j], H[r, j + 1]
    s = np.clip(g0 / np.where(g0 != g1, g0 - g1, 1.0), 0.0, 1.0)
    for _ in range(8):  # Newton on the Hermite cubic, kept in the bracket
        val = _hermite(g0, g1, m0, m1, d, s)
        der = ((6 * s * s - 6 * s) * g0 + (3 * s * s - 4 * s + 1) * d * m0 + (-6 * s * s + 6 * s) * g1 + (3 * s * s - 2 * s) * d * m1) / d
        s = np.clip(s - val / np.where(der > 0, der, np.inf), 0.0, 1.0)
    kstar = K[j] + s * d
    hs = _hermite(m0, m1, H2[r, j], H2[r, j + 1], d, s) / Z
    js = _hermite(J[r, j], J[r, j + 1], g0, g1, d, s) / Z
    nan = np.where(ok, 1.0, np.nan)
    return kstar * nan, hs * nan, js * nan, Z


def _asymptotic(rho: Any, k_hat: float) -> tuple[float, tuple[float, float, float], tuple[float, float, float]]:
    """(K_hat on the exact KDE, (sd_K, sd_H, sd_J), (K, H, J)) by the delta method (module docstring).

    With phi_i, h_i = d phi_i/dK, z_i, j_i the one-gain integrals at K_hat, D = mean z, H = mean h / D:
    IF_K = -phi_i/(D H); IF_H = [(h_i - mean h) + mean(d2phi) IF_K - H (z_i - D)]/D;
    IF_J = [(j_i - mean j) - J (z_i - D)]/D (dJ/dK = 0 at the root); sd = std(IF)/sqrt(n).
    """
    f = one_gain_integrals(rho, np.array([k_hat]))
    k = k_hat - f.phi[0].mean() / f.dphi[0].mean()  # one Newton step onto the exact KDE's root
    f = one_gain_integrals(rho, np.array([k]))
    phi, hh, h2, jj, z = f.phi[0], f.dphi[0], f.d2phi[0], f.j[0], f.z
    n, D = z.size, z.mean()
    H, J = hh.mean() / D, jj.mean() / D
    if_k = -phi / (D * H)
    if_h = ((hh - hh.mean()) + h2.mean() * if_k - H * (z - D)) / D
    if_j = ((jj - jj.mean()) - J * (z - D)) / D
    sds = tuple(float(np.std(a, ddof=1) / math.sqrt(n)) for a in (if_k, if_h, if_j))
    return k, sds, (k, H, J)  # type: ignore[return-value]


def _bootstrap(stat, n: int, n_resamples: int, level: float, seed: int, method: str) -> Any:
    rng = np.random.default_rng(np.random.SeedSequence([seed, 16]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # NaN resamples / degenerate BCa are handled by the caller
        return scipy.stats.bootstrap((np.arange(n),), stat, n_resamples=n_resamples, vectorized=True, axis=-1,
                                     confidence_level=level, method=method, rng=rng, batch=200)


def _intervals(res: Any, level: float) -> tuple[np.ndarray, np.ndarray, str]:
    """(low, high) per output; the percentile interval over the finite resamples where BCa gave NaN."""
    lo, hi = np.atleast_1d(res.confidence_interval.low).astype(float), np.atleast_1d(res.confidence_interval.high).astype(float)
    dist = np.atleast_2d(res.bootstrap_distribution)
    bad = ~(np.isfinite(lo) & np.isfinite(hi))
    note = ""
    if np.any(bad):
        a = 100 * (1 - level) / 2
        lo[bad] = np.nanpercentile(dist[bad], a, axis=-1)
        hi[bad] = np.nanpercentile(dist[bad], 100 - a, axis=-1)
        note = " (percentile over the resamples with a root, where BCa was undefined)"
    return lo, hi, note


def bootstrap_uncertainty(rho: Any, *, k_hat: Optional[float] = None, seed: int = 0, n_resamples: int = DEFAULT_RESAMPLES,
                          level: float = 0.95, grid: int = GRID, estimates: Optional[tuple[float, float, float]] = None) -> Uncertainty:
    """Bootstrap and asymptotic intervals of K*, H(K*), J* for a :class:`numerics.KDEDensity` (module docstring).

    ``estimates`` (K*, H, J*): the point estimates (``verify channel`` passes :func:`numerics.k_star`'s);
    default: those of the exact KDE from the tabulated one-gain integrals (a root on a coarse grid first);
    resampling from SeedSequence([seed, 16]).
    """
    from numerics import KDEDensity

    if not isinstance(rho, KDEDensity):
        raise ValueError(f"rho must be a numerics.KDEDensity (numerics.from_samples), got {type(rho).__name__}")
    if not (isinstance(n_resamples, int) and n_resamples >= 20):
        raise ValueError(f"n_resamples must be an integer >= 20, got {n_resamples!r}")
    n = rho.samples.size
    ones = np.ones((1, n))
    if estimates is None and k_hat is None:  # a first root on a coarse grid over the stationary interval
        a, b = -1.0 / rho.lo, -1.0 / rho.hi
        coarse = one_gain_integrals(rho, np.linspace(a + 0.02 * (b - a), b - 0.02 * (b - a), 33))
        k_hat = float(_roots(coarse, _sums(_stacked(coarse), ones), 16)[0][0])
        if not np.isfinite(k_hat):
            raise ValueError(f"the PV gradient of {rho.name} has no root with the pole inside the support")
    k0 = float(estimates[0] if k_hat is None else k_hat)
    d_max = min(k0 + 1.0 / rho.lo, -1.0 / rho.hi - k0)
    Kg = np.linspace(k0 - 0.9 * d_max, k0 + 0.9 * d_max, grid)
    table = one_gain_integrals(rho, Kg)
    j_hat = int(np.searchsorted(Kg, k0)) - 1
    method = "BCa" if n <= BCA_MAX_N else "percentile"
    M = _stacked(table)
    if estimates is None:  # the exact KDE's K*, H, J* from the table (all counts 1)
        estimates = tuple(float(v[0]) for v in _roots(table, _sums(M, ones), j_hat)[:3])  # type: ignore[assignment]

    def stat(idx: np.ndarray, axis: int = -1) -> np.ndarray:
        k, h, j, _ = _roots(table, _sums(M, _counts(idx, n)), j_hat)
        out = np.stack([k, h, j])
        return out[:, 0] if np.ndim(idx) == 1 else out

    res = _bootstrap(stat, n, n_resamples, level, seed, method)
    lo, hi, note = _intervals(res, level)
    dist = np.atleast_2d(res.bootstrap_distribution)
    no_root = int(np.sum(~np.isfinite(dist[0])))
    _, sds, _ = _asymptotic(rho, k0)
    zq = float(scipy.stats.norm.ppf(0.5 + level / 2))
    q = [QuantityInterval(float(e), (float(lo[i]), float(hi[i])), (float(e) - zq * sds[i], float(e) + zq * sds[i]),
                          float(np.nanstd(dist[i], ddof=1)), sds[i]) for i, e in enumerate(estimates)]
    return Uncertainty(q[0], q[1], q[2], level, n_resamples, method + note, seed, no_root, (float(Kg[0]), float(Kg[-1])), n, rho, table, M)


def basin_intervals(u: Uncertainty, delta: float) -> dict[str, tuple[float, float]]:
    """Bootstrap intervals (same resamples) of mu0 = min H, L0 = max H and C_b = sup pi rho(b_sing)/|K| over
    N_delta = [K*_b - delta, K*_b + delta] of each resample b (its grid nodes and both ends)."""
    t, n = u._table, u.n
    K = t.K
    d = K[1] - K[0]
    j_hat = int(np.searchsorted(K, u.k_star.estimate)) - 1

    def stat(idx: np.ndarray, axis: int = -1) -> np.ndarray:
        S = _sums(u._stacked, _counts(idx, n))
        k, _, _, Z = _roots(t, S, j_hat)
        _, H, H2, _, R, _ = S
        Hn, Rn = H / Z[:, None], np.pi * R / Z[:, None] / np.abs(K)[None, :]
        inside = (K[None, :] >= (k - delta)[:, None]) & (K[None, :] <= (k + delta)[:, None])
        mu, L, cb = (np.where(inside, Hn, np.inf).min(1), np.where(inside, Hn, -np.inf).max(1), np.where(inside, Rn, -np.inf).max(1))
        for e in (k - delta, k + delta):  # the basin's ends, interpolated
            e = np.nan_to_num(e, nan=float(K[0]))
            j = np.clip(np.floor((e - K[0]) / d).astype(int), 0, K.size - 2)
            r = np.arange(len(k))
            s = np.clip((e - K[j]) / d, 0.0, 1.0)
            he = _hermite(H[r, j], H[r, j + 1], H2[r, j], H2[r, j + 1], d, s) / Z
            ce = (1 - s) * Rn[r, j] + s * Rn[r, j + 1]
            mu, L, cb = np.minimum(mu, he), np.maximum(L, he), np.maximum(cb, ce)
        bad = ~np.isfinite(k) | (k - delta < K[0]) | (k + delta > K[-1])
        out = np.stack([np.where(bad, np.nan, mu), np.where(bad, np.nan, L), np.where(bad, np.nan, cb)])
        return out[:, 0] if np.ndim(idx) == 1 else out

    res = _bootstrap(stat, n, u.n_resamples, u.level, u.seed, u.method.split(" ")[0])
    lo, hi, _ = _intervals(res, u.level)
    return {name: (float(lo[i]), float(hi[i])) for i, name in enumerate(("mu0", "L0", "cb_bar_sup"))}
