r"""The optimality gap J(K) - J(K*) at many gains from a few mpmath evaluations (sec. 6; fig:sgd-rate, fig:plugin).

A run of a stochastic algorithm ends at hundreds of gains K_i near K*; its gap (eq. cost_param)

.. math:: g(K) = J(K) - J(K^*) = q(K)\,(K - K^*)^2,\qquad q(K^*) = H^*/2,

is needed at every K_i.  One mpmath quadrature of J costs ~20 ms, so :func:`mp_gap` evaluates J
(:func:`proofs_checks.references.mp.cost.cost_at`, tanh-sinh split at the pole and the kinks) and K*
(:func:`proofs_checks.references.mp.k_star`, passed in) in mpmath only at ``nodes`` Chebyshev points
of [lo, hi], and interpolates the smooth factor q (barycentric formula, numpy: vectorized); the
small-gap end keeps its relative accuracy because the factor (K - K*)^2 is exact.  A gain at which
the pole -1/K crosses a kink of rho is a singularity of q: [lo, hi] is split there.  The error
estimate is part of the result: J is evaluated in mpmath at two held-out points per piece (between
the outermost nodes, where a singularity beyond the ends shows first) and ``holdout_error`` is the
largest relative error of the interpolated gap there.  Nothing here imports :mod:`numerics`.

Example
-------
>>> from proofs_checks.references import mp as mpr
>>> d1 = mpr.mp_density("D1")
>>> ks = mpr.k_star(d1, dps=20)
>>> g = mp_gap(d1, ks.k_star, float(ks.k_star) - 0.01, float(ks.k_star) + 0.01)
>>> g.holdout_error < 1e-9
True
>>> k = float(ks.k_star) + 1e-3                      # near K*: the gap is (H/2)(K - K*)^2 to O(K - K*)
>>> abs(float(g(k)) / (float(ks.hessian) / 2 * 1e-6) - 1) < 1e-2
True
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath
import numpy as np

from proofs_checks.references.mp.cost import cost_at
from proofs_checks.references.mp.densities import MpDensity
from proofs_checks.references.mp.precision import Exact, to_mpf

__all__ = ["GAP_DPS", "GapPiece", "MpGap", "mp_gap"]

#: working digits of the mpmath J: a gap of 1e-10 next to |J*| ~ 2 keeps 8 digits
GAP_DPS = 18


@dataclass(frozen=True)
class GapPiece:
    """One interpolation interval [lo, hi]: Chebyshev nodes, q(node) and the barycentric weights."""

    lo: float
    hi: float
    nodes: np.ndarray
    q: np.ndarray
    weights: np.ndarray

    def __call__(self, K: np.ndarray) -> np.ndarray:
        d = K[:, None] - self.nodes[None, :]
        hit = d == 0
        d[hit] = 1.0
        t = self.weights[None, :] / d
        out = (t @ self.q) / t.sum(axis=1)
        rows, cols = np.nonzero(hit)
        out[rows] = self.q[cols]
        return out


@dataclass(frozen=True)
class MpGap:
    """g(K) = J(K) - J(K*) on [lo, hi] (call with an array of gains); ``holdout_error``: the largest relative
    error of the interpolated gap against mpmath J at the held-out gains; ``evaluations``: mpmath J calls."""

    density: str
    k_star: float
    lo: float
    hi: float
    pieces: tuple[GapPiece, ...]
    holdout_error: float
    evaluations: int
    dps: int

    def __call__(self, K: object) -> np.ndarray:
        k = np.atleast_1d(np.asarray(K, dtype=float))
        if k.size and (np.min(k) < self.lo or np.max(k) > self.hi):
            raise ValueError(f"K must lie in [{self.lo!r}, {self.hi!r}] (the interpolation range), got [{np.min(k)!r}, {np.max(k)!r}]")
        q = np.empty(k.shape)
        for j, p in enumerate(self.pieces):
            m = (k >= p.lo) & ((k <= p.hi) if j == len(self.pieces) - 1 else (k < p.hi))
            if m.any():
                q[m] = p(k[m])
        out = q * (k - self.k_star) ** 2
        return out if np.ndim(K) else out[0]


def _cheb(lo: float, hi: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """First-kind Chebyshev points of [lo, hi] and their barycentric weights."""
    j = np.arange(n)
    th = (2 * j + 1) * np.pi / (2 * n)
    return 0.5 * (lo + hi) - 0.5 * (hi - lo) * np.cos(th), (-1.0) ** j * np.sin(th)


def mp_gap(rho: MpDensity, k_star: Exact, lo: float, hi: float, nodes: int = 8, dps: int = GAP_DPS) -> MpGap:
    """The gap J(K) - J(K*) on [lo, hi] from mpmath J at ``nodes`` Chebyshev points per piece (see the module).

    ``k_star``: the minimizer (an mpmath K*, e.g. ``proofs_checks.references.mp.k_star(rho).k_star``); the
    pole -1/K must stay inside the support on [lo, hi].
    """
    lo, hi = float(lo), float(hi)
    if not (lo < hi):
        raise ValueError(f"need lo < hi, got lo = {lo!r}, hi = {hi!r}")
    if not (isinstance(nodes, int) and 3 <= nodes <= 40):
        raise ValueError(f"nodes must be an integer in [3, 40], got {nodes!r}")
    with mpmath.workdps(dps):
        ks = to_mpf(k_star)
        edges = sorted({lo, hi} | {float(-1 / b) for b in rho.kinks if lo < float(-1 / b) < hi})
        if not all(rho.lo < -1 / mpmath.mpf(k) < rho.hi for k in (lo, hi)):
            raise ValueError(f"the pole -1/K must lie inside the support ({rho.lo}, {rho.hi}) on [{lo!r}, {hi!r}]")
        j_star = cost_at(rho, ks)
        count = 1

        def q_at(k: float) -> float:
            d = mpmath.mpf(k) - ks
            if abs(d) < mpmath.mpf(10) ** (-dps // 3):  # too close to K* for the difference: shift by a hair
                d = mpmath.mpf(10) ** (-dps // 3)
            return float((cost_at(rho, ks + d) - j_star) / (d * d))

        pieces, err = [], 0.0
        for a, b in zip(edges[:-1], edges[1:]):
            x, w = _cheb(a, b, nodes)
            p = GapPiece(a, b, x, np.array([q_at(float(v)) for v in x]), w)
            count += nodes
            for h in (0.5 * (x[0] + x[1]), 0.5 * (x[-2] + x[-1])):
                exact = q_at(h)
                err = max(err, abs(float(p(np.array([h]))[0]) / exact - 1.0))
                count += 1
            pieces.append(p)
    return MpGap(rho.name, float(ks), lo, hi, tuple(pieces), err, count, dps)
