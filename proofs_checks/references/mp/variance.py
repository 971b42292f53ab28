r"""Moments of the per-sample gradient psi (section 4.1, Theorem 4.1) in mpmath.

.. math:: \psi(B; K, \varepsilon) = \frac{B(1+BK)}{(1+BK)^2+\varepsilon^2},\qquad
          \mathbb E[\psi] = J_\varepsilon'(K),\qquad
          \mathrm{Var}[\psi] = \mathbb E[\psi^2] - \mathbb E[\psi]^2,

by quadrature split at b_s +- 10^j eps/|K| (the peak of psi^2 has width eps/|K| and height
~eps^-2, so twice the eps guard digits are used).

>>> from proofs_checks.references.mp.densities import mp_density
>>> m1, m2 = psi_moments(mp_density("D1"), -1, "0.1", dps=15)
>>> bool(m2 > m1 * m1)
True
"""

from __future__ import annotations

from typing import Callable

import mpmath
from mpmath import mpf
from mpmath.libmp import mpf_add, mpf_div, mpf_mul, mpf_pow_int

from proofs_checks.references.mp.densities import MpDensity
from proofs_checks.references.mp.lowlevel import make_mpf, one_plus_product
from proofs_checks.references.mp.gradient import grad_eps_at
from proofs_checks.references.mp.precision import DEFAULT_DPS, Exact, round_to
from proofs_checks.references.mp.quadrature import eps_inputs, eps_split_points, quad

__all__ = ["psi_moments", "variance_psi", "psi_square_integrand"]


def psi_square_integrand(rho: MpDensity, k: mpf, e2: mpf) -> Callable[[mpf], mpf]:
    """b -> rho(b) * (b * v / (v * v + e2)) ** 2, v = 1 + b * k, e2 = eps^2 (rho psi^2), in that order of operations
    (:mod:`~proofs_checks.references.mp.lowlevel`); ``b`` an mpf (a quadrature node)."""
    kv, e2v, pdf, ctx = k._mpf_, e2._mpf_, rho.pdf_raw, mpmath.mp

    def f(b: mpf) -> mpf:
        prec, rnd = ctx._prec_rounding
        bv = b._mpf_
        v = one_plus_product(bv, kv, prec, rnd)
        psi = mpf_div(mpf_mul(bv, v, prec, rnd), mpf_add(mpf_mul(v, v, prec, rnd), e2v, prec, rnd), prec, rnd)
        return make_mpf(mpf_mul(pdf(bv, prec, rnd), mpf_pow_int(psi, 2, prec, rnd), prec, rnd))

    return f


def psi_moments(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> tuple[mpf, mpf]:
    """(E[psi], E[psi^2]) for psi = B(1+BK)/((1+BK)^2+eps^2) (section 4.1), by quadrature."""
    k, e, wdps = eps_inputs(rho, K, eps, dps, positive=True, peak_factor=2)
    with mpmath.workdps(wdps):
        pts = eps_split_points(rho, k, e)
        e2 = e * e

        m1 = grad_eps_at(rho, k, e)
        m2 = quad(psi_square_integrand(rho, k, e2), pts)
    return round_to(m1, dps), round_to(m2, dps)


def variance_psi(rho: MpDensity, K: Exact, eps: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """Var[psi(B; K, eps)] = E[psi^2] - E[psi]^2 (Theorem 4.1), by quadrature."""
    m1, m2 = psi_moments(rho, K, eps, dps + 5)
    return round_to(m2 - m1 * m1, dps)
