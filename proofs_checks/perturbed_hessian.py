"""H(K*) of a smooth perturbation of a paper density, in mpmath (rem:A3-generic: {H > 0} is open in C^2).

For rho_t = rho + t phi with phi(b) = sin(2 pi (b - b_min)/(b_max - b_min)) (C^inf, integral 0, so rho_t is a
density while it stays >= 0), K*_t is the root of the PV gradient J_t'(K) = PV int rho_t(b) b/(1+bK) db
(mpmath.findroot, secant, from K* of rho) and H_t = B_0 + I_0 (eq. hess_Kstar):

    B_0 = (1/K) [rho_t b^2/(1+bK)]_{b_min}^{b_max},   I_0 = -(1/K) PV int g_t(b)/(1+bK) db,   g_t = 2 b rho_t + b^2 rho_t',

the PV by subtraction of the pole (:func:`proofs_checks.references.mp.quadrature.pv_gain`).  The quotient
(H_t - H_0)/t is the directional derivative of the functional rho -> H(K*(rho); rho) up to O(t).

Example
-------
>>> from proofs_checks.references import mp as mpr
>>> d2 = mpr.mp_density("D2")
>>> abs(perturbed_hessian(d2, 0, dps=15)[1] - mpr.k_star(d2, dps=15).hessian) < 1e-12
True
"""

from __future__ import annotations

from typing import Optional

import mpmath
from mpmath import mpf

from proofs_checks.references import mp as mpr
from proofs_checks.references.mp.quadrature import pv_gain

__all__ = ["perturbed_hessian", "slopes"]


def _parts(rho: mpr.MpDensity, t: mpf):
    L = rho.hi - rho.lo
    w = 2 * mpmath.pi / L

    def pdf(b: mpf) -> mpf:
        return rho.pdf(b) + t * mpmath.sin(w * (b - rho.lo))

    def dpdf(b: mpf) -> mpf:
        return rho.dpdf(b) + t * w * mpmath.cos(w * (b - rho.lo))

    return pdf, dpdf


def perturbed_hessian(rho: mpr.MpDensity, t: float, dps: int = 15, k0: Optional[mpf] = None) -> tuple[mpf, mpf]:
    """(K*_t, H(K*_t)) of rho_t = rho + t sin(2 pi (b - b_min)/(b_max - b_min)), in mpmath at ``dps`` digits; the root search
    starts at ``k0`` (K* of rho by default)."""
    k0 = mpr.k_star(rho, dps=dps).k_star if k0 is None else mpf(k0)
    with mpmath.workdps(dps + 3):
        tt = mpf(t)
        pdf, dpdf = _parts(rho, tt)
        grad = lambda k: pv_gain(rho, lambda b: pdf(b) * b, k)  # noqa: E731
        k = mpmath.findroot(grad, (k0, k0 * (1 + mpf(10) ** -4)), solver="secant", tol=mpf(10) ** (-dps))
        bnd = (pdf(rho.hi) * rho.hi ** 2 / (1 + rho.hi * k) - pdf(rho.lo) * rho.lo ** 2 / (1 + rho.lo * k)) / k
        itg = -pv_gain(rho, lambda b: 2 * b * pdf(b) + b * b * dpdf(b), k) / k
        return +k, bnd + itg


def slopes(rho: mpr.MpDensity, ts: tuple[float, ...], dps: int = 15, k0: Optional[mpf] = None, h0: Optional[mpf] = None) -> dict[float, mpf]:
    """(H_t - H_0)/t for each t of ``ts``; K*, H_0 = H(K*) of rho itself from :func:`proofs_checks.references.mp.k_star` unless given."""
    if k0 is None or h0 is None:
        ks = mpr.k_star(rho, dps=dps)
        k0, h0 = ks.k_star, ks.hessian
    return {t: (perturbed_hessian(rho, t, dps, k0)[1] - h0) / t for t in ts}
