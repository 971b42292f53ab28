"""Graded composite Gauss-Legendre quadrature: the reference rule of the numeric proof steps.

A 20-point Gauss-Legendre rule on panels graded geometrically (ratio 1/2) toward ``s = 0`` down
to ``scale/1e3``, so an eps-scale peak at ``s ~ scale = eps/|K|`` gets panels of its own width;
``max_width`` subdivides wider panels (a KDE integrand has kinks every ~h/n1: panels of h/32
resolve them).  It is a different rule from numerics' parity-shell quadrature and estimator
moments, hence an independent reference.  :func:`quad_pieces` is the scipy cross-check: adaptive
quad split at ``center +- scale 4^k``.

Example
-------
>>> round(sym_integral(lambda s: s * s, 0.0, 1.0, 1e-3), 14)  # int_{-1}^{1} s^2 ds
0.66666666666667
"""

from __future__ import annotations

import math
from typing import Callable, Optional

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

__all__ = [
    "graded_nodes",
    "sym_integral",
    "one_sided",
    "quad_pieces",
]


_GL_X, _GL_W = np.polynomial.legendre.leggauss(20)


def graded_nodes(a: float, b: float, scale: float, ratio: float = 0.5, max_width: Optional[float] = None) -> tuple[np.ndarray, np.ndarray]:
    """Nodes/weights of a composite 20-point Gauss-Legendre rule on [a, b] (0 <= a < b) graded geometrically toward
    s = 0 down to ``scale``/1e3 (an eps-scale peak at s ~ scale is resolved by panels of its own width); panels wider
    than ``max_width`` are subdivided (a KDE integrand has n1 kinks of rho_hat'': panels of h/32 resolve them)."""
    floor = max(scale * 1e-3, 1e-300)
    pts = [b]
    x = b
    while x * ratio > max(a, floor):
        x *= ratio
        pts.append(x)
    pts.append(a)
    pts = np.array(sorted(set(pts)))
    if max_width is not None:
        cuts = [pts[:1]]
        for p, q in zip(pts[:-1], pts[1:]):
            m = int(math.ceil((q - p) / max_width))
            cuts.append(p + (q - p) * np.arange(1, m + 1) / m)
        pts = np.concatenate(cuts)
    lo, hi = pts[:-1], pts[1:]
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    return (mid[:, None] + half[:, None] * _GL_X).ravel(), (half[:, None] * _GL_W).ravel()


def sym_integral(f: Callable[[np.ndarray], np.ndarray], a: float, b: float, scale: float, max_width: Optional[float] = None) -> float:
    """int_{-b}^{-a} f + int_a^b f (s-variable, graded toward 0), f vectorized."""
    x, w = graded_nodes(a, b, scale, max_width=max_width)
    return float(np.sum(w * f(x)) + np.sum(w * f(-x)))


def one_sided(f: Callable[[np.ndarray], np.ndarray], a: float, b: float, scale: float, sign: float,
              max_width: Optional[float] = None) -> float:
    x, w = graded_nodes(a, b, scale, max_width=max_width)
    return float(np.sum(w * f(sign * x)))


def quad_pieces(f: Callable[[float], float], center: float, a: float, b: float, scale: float) -> float:
    """scipy.integrate.quad of f over [a, b], split at center +- scale * 4^k (an eps-scale peak at center)."""
    cuts = {a, b, center}
    x = scale
    while x < max(center - a, b - center):
        for c in (center - x, center + x):
            if a < c < b:
                cuts.add(c)
        x *= 4.0
    pts = sorted(cuts)
    return float(sum(scipy.integrate.quad(f, p, q, epsabs=1e-13, epsrel=1e-12, limit=200)[0] for p, q in zip(pts[:-1], pts[1:]) if q > p))
