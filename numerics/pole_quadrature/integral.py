r"""``pole_integral``: the parity-shell integral of f(b) k(1 + bK) over [lo, hi], with an error estimate.

The dispatch by where the pole b_sing = -1/K sits (the geometry of the parity shell is in
:mod:`numerics.pole_quadrature`'s docstring):

* inside, Cauchy kernel at eps = 0, f analytic up to the endpoints: :func:`~numerics.pole_quadrature.pv_fast.pv_inside_fast`;
* inside otherwise: the paired shell [0, r] (a plain panel at the pole, then logarithmic panels)
  and the unpaired remainder [r, D] in u = log t;
* outside, within one support length of an endpoint: logarithmic panels in the distance from the pole;
* outside, farther: composite Gauss--Legendre in b on each piece between the kinks;
* on an endpoint: an improper integral from the pole (the caller decides whether it exists).

Error estimate (``error=True``), as mpmath's ``quad`` makes it (the difference of two levels):
the same integral is evaluated again with :data:`~numerics.pole_quadrature.rules.REFINED_RULE`
(24 instead of 14 nodes per panel, 20 instead of 12 on far slots, panels half as long in log t,
no polynomial shortcut), and

    err = |I_default - I_refined| + ROUNDING_ULPS * 2^-52 * |I_refined|.

The refined rule converges much faster, so the difference is a (usually generous) estimate of
the error of the default value; the second term accounts for the rounding of the default value
when both rules agree to the last bits.  It is an estimate, not a bound: for an integrand that
is not smooth where the rule assumes it is (an undeclared kink, below) both rules converge
algebraically and the difference is only of the size of the error; and a value much smaller
than its partial integrals (a principal value near a root) carries a rounding error of their
size, which the relative term does not see.  The value returned is always the default rule's,
bit for bit what ``error=False`` returns.

Example
-------
A kink of f that is not declared ruins the rule (algebraic instead of exponential convergence);
the estimate says so, and declaring the kink fixes both.

>>> import numpy as np
>>> from numerics.pole_quadrature.integral import pole_integral
>>> tent = lambda b: 1.0 - np.abs(b - 1.7)                       # kink at b = 1.7
>>> K = np.array([-0.1])                                          # pole at b = 10, outside [1, 3]
>>> exact = 1.0949111160826022              # int_1^3 tent(b)/(1 - b/10) db, mpmath.quad split at 1.7
>>> # Bad: the kink is not declared
>>> val, err = pole_integral(tent, K, 1.0, 3.0, (), "pv", error=True)
>>> bool(abs(val[0] - exact) > 1e-4), bool(err[0] > 1e-4)
(True, True)
>>> # Good: declare it
>>> val, err = pole_integral(tent, K, 1.0, 3.0, (1.7,), "pv", error=True)
>>> bool(abs(val[0] - exact) <= err[0] < 1e-14)
True
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Callable, Sequence, Union

import numpy as np

from numerics.pole_quadrature.distance import one_plus_cK, pole_distances
from numerics.pole_quadrature.kernels import KERNELS, KernelName
from numerics.pole_quadrature.pv_fast import pv_inside_fast
from numerics.pole_quadrature.pv_poly import MAX_DEGREE, pv_inside_poly
from numerics.pole_quadrature.rules import DEFAULT_RULE, REFINED_RULE, T_FLOOR, Rule, composite_rule
from numerics.pole_quadrature.slots import Phi, PhiFor, integrand, near_cut, segment

__all__ = ["pole_integral", "ROUNDING_ULPS"]

#: ulps of the refined value added to the error estimate for the rounding of the default value
ROUNDING_ULPS = 8.0


@dataclass(frozen=True)
class _Problem:
    """Everything about one call of pole_integral except the gains: f, kernel, support, rule."""

    f: Phi
    kernel: str
    eps: float
    lo: float
    hi: float
    kinks: tuple[float, ...]
    endpoint_singular: tuple[bool, bool]
    lam: float
    poly_degree: int | None
    rule: Rule

    @property
    def kern(self) -> Callable[[np.ndarray, float], np.ndarray]:
        return KERNELS[self.kernel]

    @property
    def any_sing(self) -> bool:
        return bool(self.endpoint_singular[0] or self.endpoint_singular[1])

    def family(self, paired: bool, K: np.ndarray, b0: np.ndarray, sig: np.ndarray) -> PhiFor:
        """phi_for(rows): the paired or one-sided integrand of the selected gains."""
        kern = self.kern
        return lambda rows: integrand(self.f, kern, self.eps, paired, K[rows], b0[rows], sig[rows])

    def kink_distances(self, K: np.ndarray) -> list[np.ndarray]:
        """|c - b_sing| for every kink c, error-free."""
        return [np.abs(one_plus_cK(c, K) / K) for c in self.kinks]


def _shell_geometry(d_lo: np.ndarray, d_hi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(r, D, side): the nearer and farther endpoint distance, and the direction of the remainder."""
    r = np.minimum(d_lo, d_hi)
    D = np.maximum(d_lo, d_hi)
    side = np.where(d_lo <= d_hi, 1.0, -1.0)  # direction of the unpaired remainder
    return r, D, side


def _inside_fast(p: _Problem, K: np.ndarray, bs: np.ndarray, d_lo: np.ndarray, d_hi: np.ndarray) -> np.ndarray:
    """Pole inside, Cauchy kernel, eps = 0, f analytic up to the endpoints (closed form for a low-degree
    polynomial with the default rule)."""
    if p.poly_degree is not None and p.poly_degree <= MAX_DEGREE and p.rule is DEFAULT_RULE:
        return pv_inside_poly(p.f, K, p.lo, p.hi, p.kinks, p.poly_degree, d_lo, d_hi)
    r, D, side = _shell_geometry(d_lo, d_hi)
    if p.poly_degree is None or not p.rule.exact_polynomials:
        m_fast, log_panel = p.rule.panel_nodes, p.rule.log_panel
    else:
        m_fast = max(2, (p.poly_degree + 1) // 2)  # exact: the bounded integrands have degree deg - 1 <= 2m - 1
        log_panel = min(4.0, 8.0 / max(p.poly_degree, 1))
    return pv_inside_fast(p.f, K, bs, r, D, side, p.kinks, p.lam, m_fast, log_panel, p.rule)


def _general_shell(p: _Problem, K: np.ndarray, bs: np.ndarray, r: np.ndarray, side: np.ndarray, total: np.ndarray) -> None:
    """total += the paired shell [0, r], split at the kinks' distances from the pole."""
    pair = p.family(True, K, bs, side)
    pb = np.sort(np.stack([np.zeros_like(r), *[np.clip(x, 0.0, r) for x in p.kink_distances(K)], r], axis=1), axis=1)
    nslot = pb.shape[1] - 1
    cauchy = p.kernel == "pv" and p.eps == 0.0
    for j in range(nslot):
        a, b = pb[:, j], pb[:, j + 1]
        gr = p.any_sing and j == nslot - 1  # f(b_s - r) or f(b_s + r) is a support endpoint
        if j == 0:
            cut = near_cut(p.kernel, p.eps, K, b)
            total += segment("plain", pair, np.zeros_like(cut), cut, False, gr and cauchy, lam=p.lam, rule=p.rule)
            total += segment("log", pair, cut, b, False, gr, lam=p.lam, rule=p.rule)
        else:
            total += segment("log", pair, np.maximum(a, b * T_FLOOR), b, False, gr, lam=p.lam, rule=p.rule)


def _general_remainder(p: _Problem, K: np.ndarray, bs: np.ndarray, r: np.ndarray, D: np.ndarray, side: np.ndarray,
                       total: np.ndarray) -> None:
    """total += the unpaired remainder t in [r, D] on side ``side``, logarithmic panels."""
    one = p.family(False, K, bs, side)
    ub = np.sort(np.stack([r, *[np.clip(x, r, D) for x in p.kink_distances(K)], D], axis=1), axis=1)
    nslot = ub.shape[1] - 1
    for j in range(nslot):
        total += segment("log", one, ub[:, j], ub[:, j + 1], False, p.any_sing and j == nslot - 1, lam=p.lam, rule=p.rule)


def _inside_general(p: _Problem, K: np.ndarray, bs: np.ndarray, d_lo: np.ndarray, d_hi: np.ndarray) -> np.ndarray:
    """Pole inside, any kernel: paired shell plus unpaired remainder."""
    r, D, side = _shell_geometry(d_lo, d_hi)
    total = np.zeros_like(r)
    _general_shell(p, K, bs, r, side, total)
    _general_remainder(p, K, bs, r, D, side, total)
    return total


def _outside_near(p: _Problem, K: np.ndarray, bs: np.ndarray, dmin: np.ndarray, left: np.ndarray) -> np.ndarray:
    """Pole outside, within one support length: logarithmic panels in the distance from the pole
    (``left``: the pole is below lo, so the support lies on the + side)."""
    L = p.hi - p.lo
    side = np.where(left, 1.0, -1.0)
    one = p.family(False, K, bs, side)
    br = np.sort(np.stack([dmin, *p.kink_distances(K), dmin + L], axis=1), axis=1)
    acc = np.zeros_like(K)
    nslot = br.shape[1] - 1
    for j in range(nslot):
        acc += segment("log", one, br[:, j], br[:, j + 1], p.any_sing and j == 0, p.any_sing and j == nslot - 1,
                       lam=p.lam, rule=p.rule)
    return acc


def _outside_far(p: _Problem, K: np.ndarray) -> np.ndarray:
    """Pole far outside: composite Gauss--Legendre in b on each piece between the kinks."""
    kc = K[:, None]
    pts = (p.lo, *p.kinks, p.hi)
    acc = np.zeros(kc.shape[0])
    for j, (a, b) in enumerate(zip(pts[:-1], pts[1:])):
        npan = max(2, int(math.ceil((b - a) / p.lam))) if math.isfinite(p.lam) else 2
        gl, gr = p.endpoint_singular[0] and j == 0, p.endpoint_singular[1] and j == len(pts) - 2
        x, w = composite_rule(npan, p.rule.panel_nodes, gl, gr)
        bb = a + (b - a) * x
        acc += (b - a) * ((p.f(bb)[None, :] * p.kern(1.0 + kc * bb[None, :], p.eps)) @ w)
    return acc


def _outside(p: _Problem, K: np.ndarray, bs: np.ndarray, d_lo: np.ndarray, d_hi: np.ndarray) -> np.ndarray:
    """Pole outside [lo, hi]: near or far from the support."""
    near = np.minimum(np.abs(bs - p.lo), np.abs(bs - p.hi)) < p.hi - p.lo
    # which side, from the error-free distances: the rounded -1/K of a pole within an ulp of lo can equal lo
    left = d_lo < 0
    res = np.zeros_like(K)
    if np.any(near):
        dmin = np.where(left[near], -d_lo[near], -d_hi[near])
        res[near] = _outside_near(p, K[near], bs[near], dmin, left[near])
    if np.any(~near):
        res[~near] = _outside_far(p, K[~near])
    return res


def _on_edge(p: _Problem, K: np.ndarray, bs: np.ndarray, d_lo: np.ndarray) -> np.ndarray:
    """Pole exactly on an endpoint: an improper integral from the pole."""
    side = np.where(d_lo == 0, 1.0, -1.0)
    one = p.family(False, K, bs, side)
    br = np.sort(np.stack([np.zeros_like(K), *p.kink_distances(K), np.full_like(K, p.hi - p.lo)], axis=1), axis=1)
    acc = np.zeros_like(K)
    nslot = br.shape[1] - 1
    for j in range(nslot):
        a, b = br[:, j], br[:, j + 1]
        gr = p.any_sing and j == nslot - 1
        if j == 0:
            cut = near_cut(p.kernel, p.eps, K, b) if p.kernel != "pv" else b * T_FLOOR
            acc += segment("plain", one, np.zeros_like(cut), cut, lam=p.lam, rule=p.rule)
            a = cut
        acc += segment("log", one, np.maximum(a, b * T_FLOOR), b, False, gr, lam=p.lam, rule=p.rule)
    return acc


def _evaluate(p: _Problem, K: np.ndarray) -> np.ndarray:
    """The integral for every gain, each branch on the gains whose pole sits there."""
    out = np.zeros(K.shape)
    bs = -1.0 / K
    d_lo, d_hi = pole_distances(p.lo, p.hi, K)  # signed distances of the pole from the endpoints, accurate near 0
    inside = (d_lo > 0) & (d_hi > 0)
    on_edge = (d_lo == 0) | (d_hi == 0)
    outside = ~(inside | on_edge)
    if np.any(inside):
        fast = p.kernel == "pv" and p.eps == 0.0 and not p.any_sing
        branch = _inside_fast if fast else _inside_general
        out[inside] = branch(p, K[inside], bs[inside], d_lo[inside], d_hi[inside])
    if np.any(outside):
        out[outside] = _outside(p, K[outside], bs[outside], d_lo[outside], d_hi[outside])
    if np.any(on_edge):
        out[on_edge] = _on_edge(p, K[on_edge], bs[on_edge], d_lo[on_edge])
    return out


def pole_integral(
    f: Callable[[np.ndarray], np.ndarray],
    K: np.ndarray,
    lo: float,
    hi: float,
    kinks: Sequence[float],
    kernel: KernelName,
    eps: float = 0.0,
    endpoint_singular: tuple[bool, bool] = (False, False),
    scale: float = math.inf,
    poly_degree: int | None = None,
    *,
    error: bool = False,
) -> Union[np.ndarray, tuple[np.ndarray, np.ndarray]]:
    r"""Integrate ``f(b) * k(1 + bK)`` over ``[lo, hi]`` for every gain in ``K`` (1-d array, K != 0).

    ``kernel`` is one of :data:`~numerics.pole_quadrature.kernels.KERNELS`.  For ``"pv"`` the result
    is the Cauchy principal value when the pole ``-1/K`` is inside ``(lo, hi)``.  A pole
    exactly on an endpoint is integrated as an improper integral from the pole
    (the caller decides whether it exists).  ``kinks`` are interior points
    where ``f`` is not smooth; ``endpoint_singular`` flags endpoints where
    ``f`` is not analytic; ``scale`` is the length on which ``f`` varies (panels are no longer);
    ``poly_degree``: ``f`` is a polynomial of this degree between its kinks (Gauss--Legendre is
    then exact with ceil(degree/2) nodes on the bounded pieces of the principal value).
    With ``error=True`` the result is ``(value, err)``, ``err`` the estimate of the module docstring.

    >>> import numpy as np
    >>> one = lambda b: np.ones_like(b)
    >>> val, err = pole_integral(one, np.array([-1.25]), 0.5, 1.5, (), "pv", error=True)
    >>> exact = np.log(0.875 / 0.375) / -1.25                      # PV: log|v(hi)/v(lo)|/K
    >>> bool(abs(val[0] - exact) <= err[0] < 1e-14)
    True
    >>> pole_integral(one, np.array([-1.25]), 0.5, 1.5, (), "cauchy")
    Traceback (most recent call last):
    ...
    ValueError: kernel must be one of ['pv', 'reg', 'log', 'reglog', 'raw', 'abspow', 'sgnpow'], got 'cauchy'
    """
    if kernel not in KERNELS:
        raise ValueError(f"kernel must be one of {list(KERNELS)}, got {kernel!r}")
    K = np.asarray(K, dtype=float)
    problem = _Problem(f, kernel, eps, lo, hi, tuple(float(c) for c in kinks), endpoint_singular, float(scale),
                       poly_degree, DEFAULT_RULE)
    value = _evaluate(problem, K)
    if not error:
        return value
    refined = _evaluate(dataclasses.replace(problem, rule=REFINED_RULE), K)
    err = np.abs(value - refined) + ROUNDING_ULPS * 2.0**-52 * np.abs(refined)
    return value, err
