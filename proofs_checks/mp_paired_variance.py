r"""Var[psi~] of the symmetric-pairing estimator (def:symmetric-pairing-estimator; fig:variance(b)) in mpmath.

With b_s = -1/K, delta_K = min(b_s - b_min, b_max - b_s), S_K = [b_s - delta_K, b_s + delta_K], A_K the rest of
the support, rho_pm = rho(b_s +- s) and psi_pm = psi(b_s +- s), the estimator is psi off S_K and
(rho_+ psi_+ + rho_- psi_-)/(rho_+ + rho_-) at b_s +- s on it, so E psi~ = E psi and

.. math:: E\tilde\psi^2 = \int_{A_K}\rho\,\psi^2\,db + \int_0^{\delta_K}
          \frac{(\rho_+\psi_+ + \rho_-\psi_-)^2}{\rho_+ + \rho_-}\,ds,\qquad
          \rho_+\psi_+ + \rho_-\psi_- = \frac{sK}{s^2K^2 + \varepsilon^2}\,(\rho_+ b_+ - \rho_- b_-)

(1 + (b_s +- s)K = +-sK), the last form free of the cancellation of the two large terms.  Both integrals by
tanh-sinh, the inner one split at s = 10^j eps/|K| (its scale) and at the kinks of rho seen from b_s.
The same integrals as :func:`proofs_checks.certified.variance.paired_variance` (Arb, piecewise polynomials only)
for any :class:`~proofs_checks.references.mp.MpDensity` (D3 included); another method than numerics'
graded Gauss-Legendre (numerics.estimators.estimator_moments).

>>> from proofs_checks.references.mp import mp_density
>>> v = paired_variance_mp(mp_density("D1"), "-0.8", "1e-5", dps=12)
>>> bool(0 < v < 10)                                  # O(1), unlike Var[psi] ~ 1/eps
True
"""

from __future__ import annotations

import mpmath
from mpmath import mpf

from proofs_checks.references.mp.densities import MpDensity
from proofs_checks.references.mp.gradient import grad_eps_at
from proofs_checks.references.mp.precision import Exact, round_to, to_mpf

__all__ = ["paired_variance_mp"]


def paired_variance_mp(rho: MpDensity, K: Exact, eps: Exact, dps: int = 15) -> mpf:
    """Var[psi~](K, eps) for K < 0 with the pole -1/K inside the support, eps > 0 (see the module)."""
    guard = max(0, int(-mpmath.log10(to_mpf(eps)))) + 5  # E psi~^2 = O(1): only E psi's eps-peak needs the extra digits
    with mpmath.workdps(dps + guard):
        k, e = to_mpf(K), to_mpf(eps)
        if not (k < 0 and e > 0):
            raise ValueError(f"need K < 0 and eps > 0, got K = {K!r}, eps = {eps!r}")
        lo, hi, bs = rho.lo, rho.hi, -1 / k
        if not (lo < bs < hi):
            raise ValueError(f"the pole -1/K = {bs} must lie inside ({lo}, {hi})")
        delta = min(bs - lo, hi - bs)
        e2 = e * e

        def outer(b: mpf) -> mpf:
            u = 1 + b * k
            return rho.pdf(b) * (b * u / (u * u + e2)) ** 2

        a_lo, a_hi = (bs + delta, hi) if bs - lo <= hi - bs else (lo, bs - delta)
        pts = [a_lo, *[c for c in rho.kinks if a_lo < c < a_hi], a_hi]
        out = mpmath.quad(outer, pts) if a_hi > a_lo else mpf(0)

        def inner(s: mpf) -> mpf:
            bp, bm = bs + s, bs - s
            rp, rm = rho.pdf(bp), rho.pdf(bm)
            num = s * k / (s * s * k * k + e2) * (rp * bp - rm * bm)
            return num * num / (rp + rm)

        scale = e / abs(k)
        cuts = {mpf(0), delta} | {scale * mpf(10) ** j for j in range(-2, 8) if scale * mpf(10) ** j < delta}
        cuts |= {abs(c - bs) for c in rho.kinks if 0 < abs(c - bs) < delta}
        second = out + mpmath.quad(inner, sorted(cuts))
        mean = grad_eps_at(rho, k, e)
        val = second - mean * mean
    return round_to(val, dps)
