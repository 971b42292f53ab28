"""Error-free distances of the moving pole b_sing(K) = -1/K from a support point (eq. bsing).

The distance of the pole from a point c is (1 + cK)/K.  Forming it as ``-1/K - c`` would lose
every digit of a pole 1e-9 from an endpoint; :func:`one_plus_cK` forms 1 + cK with an
error-free (Dekker) product and a two-sum instead, accurate to about 1 ulp even when 1 + cK ~ 0.

Example
-------
>>> import numpy as np
>>> from numerics.pole_quadrature.distance import one_plus_cK, pole_distances
>>> K = np.array([-1.0 / 0.7])
>>> d_lo, d_hi = pole_distances(0.5, 1.5, K)       # pole at b = 0.7
>>> round(float(d_lo[0]), 15), round(float(d_hi[0]), 15)
(0.2, 0.8)
"""

from __future__ import annotations

import numpy as np

__all__ = ["one_plus_cK", "pole_distances"]


def _split(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = 134217729.0 * a  # 2^27 + 1 (Veltkamp)
    hi = c - (c - a)
    return hi, a - hi


def one_plus_cK(c: float, K: np.ndarray) -> np.ndarray:
    """v(c, K) = 1 + cK with an error-free product (Dekker): accurate to ~1 ulp even when 1 + cK ~ 0.

    The distance of the pole from a support point is (1 + cK)/K; forming it
    as ``-1/K - c`` would lose every digit of a pole 1e-9 from an endpoint.

    >>> K = np.array([-1.0 / 0.7])                  # the float nearest -1/0.7: the pole is 4e-17/|K| off 0.7
    >>> float(1.0 + 0.7 * K[0])                     # Bad: the rounded product says "on the pole"
    0.0
    >>> float(one_plus_cK(0.7, K)[0])               # Good: the exact 1 + 0.7 K, correctly rounded
    4.123685520036296e-17
    """
    K = np.asarray(K, dtype=float)
    p = c * K
    ah, al = _split(np.asarray(c, dtype=float))
    bh, bl = _split(K)
    err = ((ah * bh - p) + ah * bl + al * bh) + al * bl
    s = 1.0 + p
    e = (1.0 - s) + p  # exact remainder of the sum when |p| <= 1 (two-sum)
    return s + (e + err)


def pole_distances(lo: float, hi: float, K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed distances (b_sing - lo, hi - b_sing) of the pole from the endpoints, accurate near 0.

    Both are positive exactly when the pole is inside (lo, hi); one is 0 when it sits on an endpoint.
    """
    d_lo = -one_plus_cK(lo, K) / K  # b_sing - lo
    d_hi = one_plus_cK(hi, K) / K  # b_max - b_sing
    return d_lo, d_hi
