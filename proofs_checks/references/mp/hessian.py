r"""The Hessian d^2J/dK^2 in mpmath: Hadamard finite part B_0 + I_0 and its eps-regularization.

Theorem 3.3 (thm:hessian-decomposition), with v = 1 + bK and g = 2 b rho + b^2 rho' = (b^2 rho)':

.. math:: B_\varepsilon(K) = \frac1K\Big[\frac{\rho b^2 v}{v^2+\varepsilon^2}\Big]_{b_{\min}}^{b_{\max}}
          \ \text{(hess\_B)},\qquad
          I_\varepsilon(K) = -\frac1K\int \frac{g\,v}{v^2+\varepsilon^2}\,db\ \text{(hess\_I)},

at eps = 0 the PV I_0 by subtraction (eq. hess_Kstar: H = B_0 + I_0), and for eps > 0 also the
raw integral (hess_raw) int rho b^2 (eps^2 - v^2)/(v^2 + eps^2)^2 db.  :func:`hessian_by_diff`
is a second, independent route: ``mpmath.diff`` of the PV gradient, no g and no boundary term.

>>> from proofs_checks.references.mp.densities import mp_density
>>> d1 = mp_density("D1")
>>> print(hessian(d1, -1, dps=15), hessian_by_diff(d1, -1, dps=15))   # -FP int b^2/(1-b)^2 db = 3
3.0 3.0
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

import mpmath
from mpmath import mpf
from mpmath.libmp import mpf_add, mpf_div, mpf_mul, mpf_pow_int, mpf_sub

from proofs_checks.references.mp.densities import MpDensity
from proofs_checks.references.mp.lowlevel import make_mpf, one_plus_product
from proofs_checks.references.mp.gradient import grad_at
from proofs_checks.references.mp.precision import DEFAULT_DPS, Exact, round_to
from proofs_checks.references.mp.quadrature import (
    eps_inputs,
    eps_split_points,
    eps_value,
    gain,
    pv_gain,
    quad,
    working_dps,
)

__all__ = [
    "MpHessianParts",
    "hessian",
    "hessian_parts",
    "hessian_eps_raw",
    "boundary_term",
    "integral_term",
    "hessian_by_diff",
    "hessian_at",
    "hess_raw_integrand",
]


def _g(rho: MpDensity, b: mpf) -> mpf:
    """g(b) = 2 b rho(b) + b^2 rho'(b) = d/db [b^2 rho(b)] (Theorem 3.3)."""
    return 2 * b * rho.pdf(b) + b * b * rho.dpdf(b)


def _boundary(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    lo, hi = rho.lo, rho.hi
    e2 = e * e

    def term(b: mpf) -> mpf:
        # the value of rho at the endpoint from inside the support (rho is zero outside)
        r = rho.pdf(b)
        v = 1 + b * k
        return r * b * b * v / (v * v + e2)

    return (term(hi) - term(lo)) / k


def _check_not_at_kink(rho: MpDensity, bs: mpf) -> None:
    for kk in rho.kinks:
        if bs == kk:
            raise ValueError(
                f"the pole b_sing = {mpmath.nstr(bs, 15)} sits at a kink of rho where g = 2b rho + b^2 rho' jumps: "
                "the finite-part Hessian I_0 has no symmetric limit there"
            )


def _integral0(rho: MpDensity, k: mpf) -> mpf:
    bs = -1 / k
    if rho.lo < bs < rho.hi:
        _check_not_at_kink(rho, bs)  # g is piecewise: g(b_s) must come from one piece
    return -pv_gain(rho, lambda b: _g(rho, b), k) / k


def _integral_eps(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    pts = eps_split_points(rho, k, e)
    e2 = e * e

    def f(b: mpf) -> mpf:
        v = 1 + b * k
        return _g(rho, b) * v / (v * v + e2)

    return -quad(f, pts) / k


def hess_raw_integrand(rho: MpDensity, k: mpf, e2: mpf) -> Callable[[mpf], mpf]:
    """b -> rho(b) * b * b * (e2 - v2) / (v2 + e2) ** 2, v2 = (1 + b * k) ** 2, e2 = eps^2 (eq. hess_raw), in that
    order of operations (:mod:`~proofs_checks.references.mp.lowlevel`); ``b`` an mpf (a quadrature node)."""
    kv, e2v, pdf, ctx = k._mpf_, e2._mpf_, rho.pdf_raw, mpmath.mp

    def f(b: mpf) -> mpf:
        prec, rnd = ctx._prec_rounding
        bv = b._mpf_
        v2 = mpf_pow_int(one_plus_product(bv, kv, prec, rnd), 2, prec, rnd)
        num = mpf_mul(mpf_mul(mpf_mul(pdf(bv, prec, rnd), bv, prec, rnd), bv, prec, rnd), mpf_sub(e2v, v2, prec, rnd), prec, rnd)
        return make_mpf(mpf_div(num, mpf_pow_int(mpf_add(v2, e2v, prec, rnd), 2, prec, rnd), prec, rnd))

    return f


def _hess_raw(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    pts = eps_split_points(rho, k, e)
    return quad(hess_raw_integrand(rho, k, e * e), pts)


def hessian_at(rho: MpDensity, k: mpf) -> mpf:
    """The finite-part Hessian B_0 + I_0 at k, at the working precision (no rounding)."""
    return _boundary(rho, k, mpf(0)) + _integral0(rho, k)


def boundary_term(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """B_eps(K) = (1/K)[rho b^2 v/(v^2+eps^2)]_{b_min}^{b_max}, eq. (hess_B); ``eps = 0`` gives B_0."""
    with mpmath.workdps(working_dps(rho, dps)):
        val = _boundary(rho, gain(K), eps_value(eps))
    return round_to(val, dps)


def integral_term(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """I_eps(K) = -(1/K) int g v/(v^2+eps^2) db, eq. (hess_I); at ``eps = 0`` the PV I_0 (by subtraction)."""
    k, e, wdps = eps_inputs(rho, K, eps, dps)
    with mpmath.workdps(wdps):
        val = _integral0(rho, k) if e == 0 else _integral_eps(rho, k, e)
    return round_to(val, dps)


def hessian_eps_raw(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """d^2J_eps/dK^2 = int rho b^2 (eps^2 - v^2)/(v^2+eps^2)^2 db, eq. (hess_raw); ``eps > 0``."""
    k, e, wdps = eps_inputs(rho, K, eps, dps, positive=True, where=" for the raw Hessian", peak_factor=2)
    with mpmath.workdps(wdps):
        val = _hess_raw(rho, k, e)
    return round_to(val, dps)


def hessian(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """Hadamard finite-part d^2J/dK^2 = B_0 + I_0 (eq. hess_Kstar form) at ``eps = 0``;
    d^2J_eps/dK^2 by the raw integral eq. (hess_raw) for ``eps > 0``."""
    with mpmath.workdps(working_dps(rho, dps)):
        k, e = gain(K), eps_value(eps)
    if e == 0:
        with mpmath.workdps(working_dps(rho, dps)):
            val = hessian_at(rho, k)
        return round_to(val, dps)
    return hessian_eps_raw(rho, K, eps, dps)


@dataclass(frozen=True)
class MpHessianParts:
    """B_eps, I_eps (Theorem 3.3) and the raw integral eq. (hess_raw) (``None`` at eps = 0)."""

    boundary: mpf
    integral: mpf
    raw: Optional[mpf]
    total: mpf  # B_eps + I_eps, summed at the working precision


def hessian_parts(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> MpHessianParts:
    """(B_eps, I_eps, raw) of Theorem 3.3 at one (K, eps)."""
    with mpmath.workdps(30):
        e = eps_value(eps)
    raw = hessian_eps_raw(rho, K, eps, dps) if e > 0 else None
    bnd = boundary_term(rho, K, eps, dps + 5)
    itg = integral_term(rho, K, eps, dps + 5)
    with mpmath.workdps(dps + 5):
        tot = bnd + itg
    return MpHessianParts(round_to(bnd, dps), round_to(itg, dps), raw, round_to(tot, dps))


def hessian_by_diff(rho: MpDensity, K: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """d/dK of the PV gradient by ``mpmath.diff`` (central difference at doubled precision).

    An independent route to the Hadamard finite-part Hessian: no g, no boundary
    term, no integration by parts -- only the PV gradient (by subtraction) at K +- h.
    """
    with mpmath.workdps(working_dps(rho, dps)):
        k = gain(K)
        val = mpmath.diff(lambda x: grad_at(rho, x), k)
    return round_to(val, dps)
