"""Integrals of KDE integrands over the pairing zone S_K(R) in mpmath, split exactly at the KDE's kinks.

The biweight KDE is a quartic polynomial between its breakpoints B_i +- h: on each piece
sum (h^2 - (b - B_i)^2)^2 = a0 + a1 b + a2 b^2 + a3 b^3 + a4 b^4 with a0 = h^4 S0 - 2 h^2 S2 + S4, a1 = 4 (h^2 S1 - S3),
a2 = 6 S2 - 2 h^2 S0, a3 = -4 S1, a4 = S0, where S_k = sum B_i^k over the samples active on the piece (exact integers at
the scale of :class:`~.kde.ExactKde`).  :func:`zone_integrals` folds S_K(R) onto s in [0, R] (b = b_s +- s), splits at
every kink of rho_hat(b_s + s) and rho_hat(b_s - s) and at the graded points (eps/|K|) 2^k toward the pole, and
integrates by Gauss-Legendre in mpmath on each piece (2 or 3 nodes on a piece short against its distance to the pole,
10 nodes otherwise): rho_hat is exact there, rho (:mod:`~.density`) and psi in closed form.  The unpaired zone A_K(R)
has no KDE in it: tanh-sinh (:func:`unpaired`).

Second methods evaluate there at the check's smallest setting n1 = N1_GRID[0] (a KDE of 1000 samples: ~600 kinks in
S_K(R); 10^5 samples would take ~100 times longer), at the float64 sweep's worst (K, eps).

Example
-------
>>> from proofs_checks.basin import setup
>>> z = zone_integrals("D2", 1000, -0.9, 1e-3, setup("D2").R)
>>> bool(z.beta < 0 < z.second)
True
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass
from functools import lru_cache

import mpmath
import numpy as np
from mpmath import mpf

from proofs_checks.basin import N1_GRID, setup
from proofs_checks.mp_steps import core
from proofs_checks.mp_steps.kde import exact_kde

__all__ = ["DPS", "N1", "ZoneIntegrals", "zone_integrals", "unpaired", "moments"]

#: digits of the zone integrals (the comparisons are at 1e-5 .. 1e-9 relative)
DPS = 15
#: the KDE size of the second methods: the checks' smallest setting
N1 = int(N1_GRID[0])

#: Gauss-Legendre rules (numpy's nodes and weights, exact in binary to ~1e-16): the integrand is analytic on a disc about
#: the piece as wide as its distance d to the pole (and ~h, ~1 for rho_hat, rho), so the m-node error is ~ f^(2m) w^(2m+1)
#: relative ~ c_m (w/d)^(2m): 2 nodes when w <= d/100 (5.6e-3 (w/d)^4 <= 6e-11), 3 when w <= d/20 (3.6e-4 (w/d)^6 <= 6e-12),
#: 10 otherwise (the graded pieces, w <= d: ~1e-12); the comparisons are at 1e-9 (the identity) and coarser
_GL = {m: tuple(zip(*np.polynomial.legendre.leggauss(m))) for m in (2, 3, 10)}


@dataclass(frozen=True)
class ZoneIntegrals:
    """Over S_K(R') (R' = min(R, delta_K)), with rho_tilde(s) = rho(b_s + s) + rho(b_s - s):
    ``first`` = int psi~ rho db, ``second`` = int psi~^2 rho db, ``beta`` = int Delta psi rho_tilde ds (= int Delta psi_o rho_tilde,
    Delta odd), ``plain`` = int psi rho db (so E[psi~] - dJ_eps/dK = first - plain: the unpaired zone cancels), ``radius`` = R',
    ``pieces`` = number of Gauss-Legendre pieces."""

    first: mpf
    second: mpf
    beta: mpf
    plain: mpf
    radius: float
    pieces: int


class _Side:
    """rho_hat on one side b = b_s + sign s of the pole as quartics in b between consecutive kinks (s in [0, R])."""

    def __init__(self, name: str, n1: int, bs: float, sign: int, R: float) -> None:
        ex = exact_kde(name, n1)
        h = float(ex.h)
        x = ex.x
        lo, hi = (bs, bs + R) if sign > 0 else (bs - R, bs)
        kinks = np.concatenate([x - h, x + h])
        kinks = np.unique(kinks[(kinks > lo) & (kinks < hi)])
        self.s_breaks = sorted(float(sign * (k - bs)) for k in kinks)  # s-values of the kinks, increasing
        b_edges = [lo, *kinks.tolist(), hi]
        hm, c = mpf(h) ** 2, mpf(15) / 16 / (ex.n * mpf(h) ** 5)
        sc = [mpf(1) / mpf(2) ** (64 * k) for k in range(5)]
        polys = []
        for b0, b1 in zip(b_edges[:-1], b_edges[1:]):
            m = 0.5 * (b0 + b1)
            i, j = int(np.searchsorted(x, m - h, side="right")), int(np.searchsorted(x, m + h, side="left"))
            S = [mpf(ex.prefix[k][j] - ex.prefix[k][i]) * sc[k] for k in range(5)]
            polys.append((c * (hm * hm * S[0] - 2 * hm * S[2] + S[4]), c * 4 * (hm * S[1] - S[3]), c * (6 * S[2] - 2 * hm * S[0]), -4 * c * S[1], c * S[0]))
        self.polys = polys if sign > 0 else polys[::-1]  # ordered by increasing s

    def poly_at(self, s_mid: float) -> tuple:
        return self.polys[bisect_right(self.s_breaks, s_mid)]


def _horner(p: tuple, b: mpf) -> mpf:
    return (((p[4] * b + p[3]) * b + p[2]) * b + p[1]) * b + p[0]


@lru_cache(maxsize=None)
def zone_integrals(name: str, n1: int, K: float, eps: float, R: float) -> ZoneIntegrals:
    """The S_K(R) integrals of the plug-in estimator with the seeded KDE of ``n1`` samples (:func:`~.kde.exact_kde`)."""
    rr = core.rho(name)
    bs = -1.0 / K
    Rp = min(float(R), bs - float(rr.lo), float(rr.hi) - bs)
    right, left = _Side(name, n1, bs, 1, Rp), _Side(name, n1, bs, -1, Rp)
    a = eps / abs(K)
    graded = [a * 2.0 ** k for k in range(64) if a * 2.0 ** k < Rp]
    edges = sorted({0.0, Rp, *graded, *right.s_breaks, *left.s_breaks})
    with mpmath.workdps(DPS):
        k, e2, bsm = mpf(K), mpf(eps) ** 2, -1 / mpf(K)
        first = second = beta = plain = mpf(0)
        for s0, s1 in zip(edges[:-1], edges[1:]):
            w = s1 - s0
            if w <= 0:
                continue
            d = max(s0, a)
            rule = _GL[2 if w <= 0.01 * d else 3 if w <= 0.05 * d else 10]
            pr, pl = right.poly_at(0.5 * (s0 + s1)), left.poly_at(0.5 * (s0 + s1))
            half, mid = mpf(w) / 2, (mpf(s0) + mpf(s1)) / 2
            for t, wt in rule:
                s = mid + half * t
                bp, bm = bsm + s, bsm - s
                hp, hm = _horner(pr, bp), _horner(pl, bm)
                rp, rm = rr.pdf(bp), rr.pdf(bm)
                den = k * k * s * s + e2
                psp, psm = bp * k * s / den, -bm * k * s / den  # psi at b_s +- s (1 + bK = +-K s)
                tilde = (hp * psp + hm * psm) / (hp + hm)
                rt = rp + rm
                wq = half * wt
                first += wq * tilde * rt
                second += wq * tilde * tilde * rt
                plain += wq * (psp * rp + psm * rm)
                delta = (hp * rm - rp * hm) / ((hp + hm) * rt)
                beta += wq * 2 * delta * (-s / den) * rt
        return ZoneIntegrals(first, second, beta, plain, Rp, len(edges) - 1)


@lru_cache(maxsize=None)
def unpaired(name: str, K: float, eps: float, R: float) -> tuple[mpf, mpf]:
    """(int_A psi rho, int_A psi^2 rho) over A_K(R') = the support minus S_K(R'), by tanh-sinh (no KDE there)."""
    rr = core.rho(name)
    bs = -1.0 / K
    Rp = min(float(R), bs - float(rr.lo), float(rr.hi) - bs)
    with mpmath.workdps(core.QUAD_DPS + 3):
        parts = [(rr.lo, mpf(bs) - mpf(Rp)), (mpf(bs) + mpf(Rp), rr.hi)]
        one = sum(mpmath.quad(lambda b: core.psi(b, K, eps) * rr.pdf(b), [p, q]) for p, q in parts if q > p)
        two = sum(mpmath.quad(lambda b: core.psi(b, K, eps) ** 2 * rr.pdf(b), [p, q]) for p, q in parts if q > p)
    return mpf(one), mpf(two)


def moments(name: str, n1: int, K: float, eps: float, R: float) -> tuple[mpf, mpf]:
    """(E[psi~_(rho_hat,R)], E[psi~_(rho_hat,R)^2]) under B ~ rho: the zone integrals plus the unpaired zone."""
    z, (a1, a2) = zone_integrals(name, n1, K, eps, R), unpaired(name, K, eps, R)
    return z.first + a1, z.second + a2
