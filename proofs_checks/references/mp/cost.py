r"""The population cost J(K) (eq. cost_param) and its regularization J_eps(K) (eq. reg_cost) in mpmath.

.. math:: J(K) = \int \rho(b)\log|1+bK|\,db, \qquad
          J_\varepsilon(K) = \int \rho(b)\,\tfrac12\log\big((1+bK)^2+\varepsilon^2\big)\,db,

by tanh-sinh split at the pole b_sing = -1/K (an integrable log singularity at the end of a
piece) and at the kinks of rho; for eps > 0 also at b_s +- 10^j eps/|K|.

>>> from proofs_checks.references.mp.densities import mp_density
>>> print(cost(mp_density("D1"), -1, dps=15))          # int_{1/2}^{3/2} log|1 - b| db = -1 - log 2
-1.69314718055995
"""

from __future__ import annotations

from typing import Callable

import mpmath
from mpmath import mpf
from mpmath.libmp import mpf_abs, mpf_add, mpf_div, mpf_log, mpf_mul, mpf_pow_int

from proofs_checks.references.mp.densities import MpDensity
from proofs_checks.references.mp.lowlevel import TWO, make_mpf, one_plus_product
from proofs_checks.references.mp.precision import DEFAULT_DPS, Exact, round_to
from proofs_checks.references.mp.quadrature import (
    eps_split_points,
    eps_value,
    gain,
    quad,
    require_positive_eps,
    split_points,
    working_dps,
)

__all__ = ["cost", "cost_eps", "cost_at", "cost_eps_at", "cost_integrand", "cost_eps_integrand"]


def cost_integrand(rho: MpDensity, k: mpf) -> Callable[[mpf], mpf]:
    """b -> rho(b) * log(abs(1 + b * k)) in that order of operations (:mod:`~proofs_checks.references.mp.lowlevel`);
    ``b`` an mpf (a quadrature node)."""
    kv, pdf, ctx = k._mpf_, rho.pdf_raw, mpmath.mp

    def f(b: mpf) -> mpf:
        prec, rnd = ctx._prec_rounding
        bv = b._mpf_
        v = mpf_abs(one_plus_product(bv, kv, prec, rnd), prec, rnd)
        return make_mpf(mpf_mul(pdf(bv, prec, rnd), mpf_log(v, prec, rnd), prec, rnd))

    return f


def cost_eps_integrand(rho: MpDensity, k: mpf, e2: mpf) -> Callable[[mpf], mpf]:
    """b -> rho(b) * log((1 + b * k) ** 2 + e2) / 2, e2 = eps^2, in that order of operations
    (:mod:`~proofs_checks.references.mp.lowlevel`); ``b`` an mpf (a quadrature node)."""
    kv, e2v, pdf, ctx = k._mpf_, e2._mpf_, rho.pdf_raw, mpmath.mp

    def f(b: mpf) -> mpf:
        prec, rnd = ctx._prec_rounding
        bv = b._mpf_
        v2 = mpf_pow_int(one_plus_product(bv, kv, prec, rnd), 2, prec, rnd)
        lg = mpf_log(mpf_add(v2, e2v, prec, rnd), prec, rnd)
        return make_mpf(mpf_div(mpf_mul(pdf(bv, prec, rnd), lg, prec, rnd), TWO, prec, rnd))

    return f


def cost_at(rho: MpDensity, k: mpf) -> mpf:
    """J(k) at the working precision (no rounding)."""
    bs = -1 / k
    return quad(cost_integrand(rho, k), split_points(rho, (bs,)))


def cost_eps_at(rho: MpDensity, k: mpf, e: mpf) -> mpf:
    """J_eps(k) at the working precision (no rounding)."""
    pts = eps_split_points(rho, k, e)
    return quad(cost_eps_integrand(rho, k, e * e), pts)


def cost(rho: MpDensity, K: Exact, eps: Exact = 0, dps: int = DEFAULT_DPS) -> mpf:
    """J(K) (eq. cost_param) at ``eps = 0``, J_eps(K) (eq. reg_cost) otherwise."""
    with mpmath.workdps(working_dps(rho, dps)):
        k, e = gain(K), eps_value(eps)
        val = cost_at(rho, k) if e == 0 else cost_eps_at(rho, k, e)
    return round_to(val, dps)


def cost_eps(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """J_eps(K) = int rho(b) (1/2) log((1+bK)^2 + eps^2) db, eq. (reg_cost); ``eps > 0``."""
    require_positive_eps(eps, " for cost_eps")
    return cost(rho, K, eps, dps)
