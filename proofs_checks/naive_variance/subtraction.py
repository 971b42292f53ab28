r"""Var[psi] of the naive estimator (Theorem 4.1, fig:variance(a)) by complex pole subtraction, in mpmath.

For a density rho analytic on its support (the uniform, beta and truncated-normal families: D1, D2, D3),
with u = 1 + bK, z = (i eps - 1)/K (so u - i eps = K (b - z), Im z = eps/K != 0) and g_m(b) = rho(b) b^m,

.. math:: E\psi = \mathrm{Re}\,\tfrac1K I_1(g_1),\qquad
          E\psi^2 = \tfrac12\mathrm{Re}\,\tfrac1{K^2} I_2(g_2) + \tfrac1{2\varepsilon}\mathrm{Im}\,\tfrac1K I_1(g_2),

.. math:: I_1(g) = \int\frac{g(b) - g(z)}{b - z}db + g(z)\log\frac{b_{\max} - z}{b_{\min} - z},\quad
          I_2(g) = \int\frac{g(b) - g(z) - g'(z)(b - z)}{(b - z)^2}db + \frac{g(z)}{b_{\min} - z} - \frac{g(z)}{b_{\max} - z}
                   + g'(z)\log\frac{b_{\max} - z}{b_{\min} - z}

(both logarithms share the imaginary part -Im z > 0 of their arguments: the principal branch is continuous).
The subtracted integrands are entire in b, so mpmath's tanh-sinh converges without the eps-scale split
points the direct quadrature needs (:func:`proofs_checks.references.mp.variance_psi`); the cancellation
near b = Re z costs ~2 log10(1/eps) digits, which the working precision adds.  Another method than
numerics' graded Gauss-Legendre (numerics.estimators.estimator_moments) and than the direct mpmath
quadrature; the Arb closed forms of :mod:`proofs_checks.certified.variance` cover only piecewise
polynomials (not D3).

>>> from proofs_checks.references.mp import mp_density
>>> v = naive_variance_subtracted(mp_density("D1"), -1, "1e-6", dps=12)
>>> round(float(v * mpmath.mpf("1e-6")), 4)          # ~ pi rho(b_s)/(2|K|^3) = 1.5708
1.5708
"""

from __future__ import annotations

from typing import Callable

import mpmath
from mpmath import mpc, mpf

from proofs_checks.references.mp.densities import MpDensity
from proofs_checks.references.mp.precision import Exact, round_to, to_mpf

__all__ = ["naive_moments_subtracted", "naive_variance_subtracted"]


def _analytic_pdf(rho: MpDensity) -> Callable[[mpc], mpc]:
    """rho continued off the real axis (one analytic piece on the support)."""
    lo, hi, c = rho.lo, rho.hi, rho.pdf((rho.lo + rho.hi) / 2)
    if rho.family == "uniform":
        return lambda z: mpc(c)
    if rho.family == "truncnorm":
        mu, sg = to_mpf(rho.params[0]), to_mpf(rho.params[1])
        c0 = c / mpmath.exp(-(((lo + hi) / 2 - mu) / sg) ** 2 / 2)
        return lambda z: c0 * mpmath.exp(-((z - mu) / sg) ** 2 / 2)
    if rho.family == "beta" and all(int(to_mpf(p)) == to_mpf(p) for p in rho.params):  # a polynomial
        a, b = (int(to_mpf(p)) for p in rho.params)
        t0 = mpf(1) / 2
        c0 = c / (t0 ** (a - 1) * (1 - t0) ** (b - 1))
        return lambda z: c0 * ((z - lo) / (hi - lo)) ** (a - 1) * (1 - (z - lo) / (hi - lo)) ** (b - 1)
    raise ValueError(f"rho must be uniform, integer beta or truncated normal (one analytic piece), got {rho.family!r} ({rho.name})")


def naive_moments_subtracted(rho: MpDensity, K: Exact, eps: Exact, dps: int = 15) -> tuple[mpf, mpf]:
    """(E psi, E psi^2) for psi = B(1+BK)/((1+BK)^2+eps^2), K < 0, eps > 0 (see the module)."""
    k, e = to_mpf(K), to_mpf(eps)
    if not (k < 0 and e > 0):
        raise ValueError(f"need K < 0 and eps > 0, got K = {K!r}, eps = {eps!r}")
    guard = 2 * max(0, int(-mpmath.log10(e))) + 10
    with mpmath.workdps(dps + guard):
        k, e = to_mpf(K), to_mpf(eps)
        z = mpc(-1, e) / k
        lo, hi = rho.lo, rho.hi
        pdf = _analytic_pdf(rho)
        lg = mpmath.log(hi - z) - mpmath.log(lo - z)

        def i1(m: int) -> mpc:
            g = lambda b: pdf(b) * b**m  # noqa: E731
            gz = g(z)
            return mpmath.quad(lambda b: (g(b) - gz) / (b - z), [lo, z.real, hi]) + gz * lg

        def i2(m: int) -> mpc:
            g = lambda b: pdf(b) * b**m  # noqa: E731
            gz, dz = g(z), mpmath.diff(g, z)
            rest = mpmath.quad(lambda b: (g(b) - gz - dz * (b - z)) / (b - z) ** 2, [lo, z.real, hi])
            return rest + gz / (lo - z) - gz / (hi - z) + dz * lg

        mean = (i1(1) / k).real
        second = (i2(2) / (k * k)).real / 2 + (i1(2) / k).imag / (2 * e)
    return round_to(mean, dps), round_to(second, dps)


def naive_variance_subtracted(rho: MpDensity, K: Exact, eps: Exact, dps: int = 15) -> mpf:
    """Var[psi] = E psi^2 - (E psi)^2 by complex pole subtraction (Theorem 4.1)."""
    m1, m2 = naive_moments_subtracted(rho, K, eps, dps + 5)
    return round_to(m2 - m1 * m1, dps)
