r"""The principal value of f/(1 + bK) in closed form, for f a polynomial between its kinks.

With c = b_sing = -1/K one has 1 + bK = K (b - c), and on each piece [p, q] of the support
(split at the kinks) with f = f_j there, the Taylor expansion f_j(c + s) = sum_k e_k s^k gives

.. math::
   \mathrm{PV}\!\int_p^q \frac{f_j(b)}{b - c}\,db = e_0 \log\Bigl|\frac{q - c}{p - c}\Bigr|
   + \sum_{k \ge 1} e_k \frac{(q - c)^k - (p - c)^k}{k},

exact for the polynomial; the distances q - c, p - c are the error-free ones
(:func:`~numerics.pole_quadrature.distance.one_plus_cK`).  At an interior breakpoint x the two
log terms combine to (f_j(c) - f_{j+1}(c)) log|x - c|, which vanishes with |x - c| log|x - c|
(f is continuous), so a pole on a kink is no special case.  The coefficients of f_j come from
interpolating f at deg + 1 Chebyshev points of the piece (in the centred variable
t = (b - m)/w), then a Taylor shift to t = (c - m)/w.  Used by
:func:`~numerics.pole_quadrature.pole_integral` for the default rule when f is a polynomial of
degree <= :data:`MAX_DEGREE` (the paper's D1, D2, D4); the refined rule of the error estimate
keeps the quadrature, so the estimate compares the two.

Example
-------
>>> import numpy as np
>>> K = np.array([-1.0 / 0.8])                                  # pole at b = 0.8 in [0.5, 1.5]
>>> val = pv_inside_poly(lambda b: np.ones_like(b), K, 0.5, 1.5, (), 0)
>>> bool(abs(val[0] - np.log(0.7 / 0.3) / K[0]) < 1e-15)        # PV = log(0.7/0.3)/K
True
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from numerics.pole_quadrature.distance import one_plus_cK

__all__ = ["MAX_DEGREE", "pv_inside_poly", "piece_coefficients"]

#: the largest polynomial degree handled in closed form (the Taylor shift stays well conditioned)
MAX_DEGREE = 4


def piece_coefficients(f, p: float, q: float, deg: int) -> np.ndarray:
    """Coefficients a_0..a_deg of f on [p, q] in t = (b - m)/w, m = (p+q)/2, w = (q-p)/2 (interpolation)."""
    n = deg + 1
    t = np.cos(math.pi * (np.arange(n) + 0.5) / n)
    m, w = 0.5 * (p + q), 0.5 * (q - p)
    y = np.asarray(f(m + w * t), dtype=float)
    return np.linalg.solve(np.vander(t, n, increasing=True), y)


def pv_inside_poly(f, K: np.ndarray, lo: float, hi: float, kinks: tuple[float, ...], deg: int,
                   d_lo: Optional[np.ndarray] = None, d_hi: Optional[np.ndarray] = None) -> np.ndarray:
    """PV int_lo^hi f(b)/(1 + bK) db for poles b_sing = -1/K inside (lo, hi), f a polynomial of degree
    ``deg`` on each piece between ``kinks``; ``d_lo``, ``d_hi`` the pole's distances b_sing - lo and
    hi - b_sing if the caller has them (:func:`~numerics.pole_quadrature.distance.pole_distances`)."""
    if not 0 <= deg <= MAX_DEGREE:
        raise ValueError(f"deg must lie in [0, {MAX_DEGREE}], got {deg!r}")
    brk = (lo, *kinks, hi)
    dist = [one_plus_cK(x, K) / K for x in kinks]  # x - b_sing, error-free
    dist = [-d_lo if d_lo is not None else one_plus_cK(lo, K) / K, *dist, d_hi if d_hi is not None else one_plus_cK(hi, K) / K]
    log_coef = [np.zeros(K.shape) for _ in brk]  # coefficient of log|x - b_sing| at every breakpoint
    total = np.zeros(K.shape)
    for j in range(len(brk) - 1):
        p, q = brk[j], brk[j + 1]
        a = piece_coefficients(f, p, q, deg)
        w = 0.5 * (q - p)
        dp, dq = dist[j], dist[j + 1]
        tau = -0.5 * (dp + dq) / w  # (b_sing - m)/w
        # Taylor shift: e[k] w^k = coefficients of F(tau + u) in u (Horner, column-wise over gains)
        e: list = [float(ak) for ak in a]
        for i in range(deg):
            for k in range(deg - 1, i - 1, -1):
                e[k] = e[k] + tau * e[k + 1]
        log_coef[j + 1] += e[0]
        log_coef[j] -= e[0]
        pq, pp = dq / w, dp / w  # distances in units of w
        qk, pk = pq, pp
        for k in range(1, deg + 1):
            if k > 1:
                qk, pk = qk * pq, pk * pp
            total += e[k] * ((qk - pk) / k)
    with np.errstate(divide="ignore", invalid="ignore"):
        for c, d in zip(log_coef, dist):
            total += np.where(d == 0.0, 0.0, c * np.log(np.abs(d)))
    return total / K
