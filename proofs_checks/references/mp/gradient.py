r"""The gradient dJ/dK as a principal value (eq. pv_foc) and dJ_eps/dK (Prop 3.2(a)) in mpmath.

.. math:: J'(K) = \mathrm{PV}\!\int \frac{b\rho(b)}{1+bK}\,db, \qquad
          J_\varepsilon'(K) = \int \rho(b)\,\frac{b(1+bK)}{(1+bK)^2+\varepsilon^2}\,db,

the PV by subtraction of the pole (:func:`~proofs_checks.references.mp.quadrature.pv_gain`).
:func:`abs_gradient_truncated` measures the non-Lebesgue integrability of phi_K = rho b/(1+bK)
(Prop 2.4(a)): int_{|b - b_s| > h} |phi_K| grows like log(1/h).

>>> from proofs_checks.references.mp.densities import mp_density
>>> print(grad(mp_density("D1"), -1, dps=15))          # PV int_{1/2}^{3/2} b/(1-b) db = -1
-1.0
"""

from __future__ import annotations

from typing import Callable

import mpmath
from mpmath import mpf
from mpmath.libmp import mpf_add, mpf_div, mpf_mul

from proofs_checks.references.mp.densities import MpDensity
from proofs_checks.references.mp.lowlevel import make_mpf, one_plus_product
from proofs_checks.references.mp.precision import DEFAULT_DPS, Exact, round_to, to_mpf
from proofs_checks.references.mp.quadrature import (
    SPLIT_RATIO,
    eps_inputs,
    eps_split_points,
    gain,
    pv_gain,
    quad,
    require_positive_eps,
    working_dps,
)

__all__ = ["grad", "grad_eps", "abs_gradient_truncated", "grad_at", "grad_eps_at", "b_rho", "grad_eps_integrand"]


def b_rho(rho: MpDensity) -> Callable[[mpf], mpf]:
    """The numerator of the PV gradient, b -> b * rho(b) (:mod:`~proofs_checks.references.mp.lowlevel`)."""
    pdf, ctx = rho.pdf_raw, mpmath.mp

    def f(b: mpf) -> mpf:
        if type(b) is not mpf:
            return b * rho.pdf(b)
        prec, rnd = ctx._prec_rounding
        bv = b._mpf_
        return make_mpf(mpf_mul(bv, pdf(bv, prec, rnd), prec, rnd))

    return f


def grad_eps_integrand(rho: MpDensity, k: mpf, e2: mpf) -> Callable[[mpf], mpf]:
    """b -> rho(b) * b * v / (v * v + e2), v = 1 + b * k, e2 = eps^2 (Prop 3.2(a)), in that order of operations
    (:mod:`~proofs_checks.references.mp.lowlevel`); ``b`` an mpf (a quadrature node)."""
    kv, e2v, pdf, ctx = k._mpf_, e2._mpf_, rho.pdf_raw, mpmath.mp

    def f(b: mpf) -> mpf:
        prec, rnd = ctx._prec_rounding
        bv = b._mpf_
        v = one_plus_product(bv, kv, prec, rnd)
        num = mpf_mul(mpf_mul(pdf(bv, prec, rnd), bv, prec, rnd), v, prec, rnd)
        return make_mpf(mpf_div(num, mpf_add(mpf_mul(v, v, prec, rnd), e2v, prec, rnd), prec, rnd))

    return f


def grad_at(rho: MpDensity, k: mpf) -> mpf:
    """PV dJ/dK at k, at the working precision (no rounding)."""
    return pv_gain(rho, b_rho(rho), k)


def grad_eps_at(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    """dJ_eps/dK at k, at the working precision (no rounding)."""
    pts = eps_split_points(rho, k, e)
    return quad(grad_eps_integrand(rho, k, e * e), pts)


def grad(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """dJ/dK as the principal value (eq. pv_foc, by subtraction) at ``eps = 0``;
    dJ_eps/dK = int rho b (1+bK)/((1+bK)^2+eps^2) db (Prop 3.2(a)) for ``eps > 0``."""
    k, e, wdps = eps_inputs(rho, K, eps, dps)
    with mpmath.workdps(wdps):
        val = grad_at(rho, k) if e == 0 else grad_eps_at(rho, k, e)
    return round_to(val, dps)


def grad_eps(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """dJ_eps/dK of Prop 3.2(a) for ``eps > 0``."""
    require_positive_eps(eps, " for grad_eps")
    return grad(rho, K, eps, dps)


def _outside_points(rho: MpDensity, bs: mpf, hh: mpf) -> tuple[list, list]:
    """Split points of [lo, b_s - h] and [b_s + h, hi]: b_s -+ h SPLIT_RATIO^j and the kinks."""
    lo, hi = rho.lo, rho.hi
    left, right = [lo], [bs + hh]
    w = hh * SPLIT_RATIO
    while w < 2 * (hi - lo):
        if lo < bs - w:
            left.append(bs - w)
        if bs + w < hi:
            right.append(bs + w)
        w *= SPLIT_RATIO
    kinks = list(rho.kinks)
    lp = sorted({*left, bs - hh, *[q for q in kinks if lo < q < bs - hh]})
    rp = sorted({*right, hi, *[q for q in kinks if bs + hh < q < hi]})
    return lp, rp


def abs_gradient_truncated(rho: MpDensity, K: Exact, h: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """int_{|b - b_s| > h} |phi_K(b)| db, phi_K = rho b/(1+bK) (Prop 2.4(a)); b_s must be interior."""
    with mpmath.workdps(working_dps(rho, dps)):
        k, hh = gain(K), to_mpf(h)
        bs = -1 / k
        lo, hi = rho.lo, rho.hi
        if not (lo < bs - hh and bs + hh < hi and hh > 0):
            raise ValueError(f"need b_min < b_s - h < b_s + h < b_max, got b_s = {mpmath.nstr(bs, 10)}, h = {h!r}")

        def f(b: mpf) -> mpf:
            return abs(rho.pdf(b) * b / (1 + b * k))

        lp, rp = _outside_points(rho, bs, hh)
        val = quad(f, lp) + quad(f, rp)
    return round_to(val, dps)
