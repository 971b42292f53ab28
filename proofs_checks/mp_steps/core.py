"""mpmath primitives of the proof steps' second methods: the paper's quantities written out in mpmath.

rho, rho', rho'' come from :mod:`~proofs_checks.mp_steps.density` (exact parameters, not numerics'
float64 Density); psi(b) = b v/(v^2 + eps^2), v = 1 + bK (eq. psi_eps), h = b rho,
g = 2 b rho + b^2 rho' (Appendix A) and its derivatives.  Sup norms and infima are a grid extremum
refined by golden-section search, integrals are tanh-sinh (mpmath.quad) split at the pole and the
eps-peak.  Pointwise work runs at :data:`DPS` digits, quadrature at :data:`QUAD_DPS`.

:func:`ratio_result` and :func:`identity_result` attach the mpmath side of a bound or an identity to a
check (:func:`proofs_checks.independent.attach`).

Example
-------
>>> import mpmath
>>> with mpmath.workdps(DPS):
...     print(mpmath.nstr(psi(mpmath.mpf(1), mpmath.mpf(-0.5), mpmath.mpf(0)), 5))
2.0
>>> round(float(sup_abs(lambda x: x * (1 - x), 0, 1)), 12)
0.25
"""

from __future__ import annotations

from typing import Any, Callable

import mpmath
from mpmath import mpf

from proofs_checks.independent import attach
from proofs_checks.mp_steps.density import DPS, Rho, rho
from proofs_checks.result import CheckResult

__all__ = ["DPS", "QUAD_DPS", "rho", "psi", "psi_s", "h", "h_prime", "g", "g1", "g2", "sup_abs", "inf_of", "nearest", "quad_split",
           "ratio_result", "identity_result"]

#: digits of the mpmath quadratures (tanh-sinh; far beyond float64's 1e-13)
QUAD_DPS = 12


def psi(b: Any, K: Any, e: Any) -> mpf:
    """psi_eps(b) = b v/(v^2 + eps^2), v = 1 + bK."""
    b, K, e = mpf(b), mpf(K), mpf(e)
    v = 1 + b * K
    return b * v / (v * v + e * e)


def psi_s(s: Any, K: Any, e: Any) -> mpf:
    """psi_eps at b_s + s (1 + bK = K s exactly)."""
    s, K, e = mpf(s), mpf(K), mpf(e)
    return (s - 1 / K) * K * s / (K * K * s * s + e * e)


def h(r: Rho, b: Any) -> mpf:
    return mpf(b) * r.pdf(mpf(b))


def h_prime(r: Rho, b: Any) -> mpf:
    b = mpf(b)
    return r.pdf(b) + b * r.dpdf(b)


def g(r: Rho, b: Any) -> mpf:
    """g = 2 b rho + b^2 rho' (Appendix A)."""
    b = mpf(b)
    return 2 * b * r.pdf(b) + b * b * r.dpdf(b)


def g1(r: Rho, b: Any) -> mpf:
    """g' = 2 rho + 4 b rho' + b^2 rho''."""
    b = mpf(b)
    return 2 * r.pdf(b) + 4 * b * r.dpdf(b) + b * b * r.d2pdf(b)


def g2(r: Rho, b: Any) -> mpf:
    """g'' = 6 rho' + 6 b rho'' + b^2 rho''' (rho^(3) of :class:`~.density.Rho`)."""
    b = mpf(b)
    return 6 * r.dpdf(b) + 6 * b * r.d2pdf(b) + b * b * r.d3pdf(b)


def sup_abs(f: Callable[[mpf], Any], a: Any, b: Any, n: int = 64, iters: int = 40) -> mpf:
    """sup_[a, b] |f|: the best of n + 1 grid points, refined by golden-section search on its two neighbour cells."""
    with mpmath.workdps(DPS):
        a, b = mpf(a), mpf(b)
        xs = [a + (b - a) * i / n for i in range(n + 1)]
        vals = [abs(f(x)) for x in xs]
        i = max(range(n + 1), key=lambda j: vals[j])
        lo, hi = xs[max(i - 1, 0)], xs[min(i + 1, n)]
        phi = (mpmath.sqrt(5) - 1) / 2
        best = vals[i]
        for _ in range(iters):
            x1, x2 = hi - phi * (hi - lo), lo + phi * (hi - lo)
            f1, f2 = abs(f(x1)), abs(f(x2))
            best = max(best, f1, f2)
            if f1 >= f2:
                hi = x2
            else:
                lo = x1
        return best


def inf_of(f: Callable[[mpf], Any], a: Any, b: Any, n: int = 64, iters: int = 40) -> mpf:
    """inf_[a, b] f: the best of n + 1 grid points, refined by golden-section search on its two neighbour cells."""
    with mpmath.workdps(DPS):
        a, b = mpf(a), mpf(b)
        xs = [a + (b - a) * i / n for i in range(n + 1)]
        vals = [f(x) for x in xs]
        i = min(range(n + 1), key=lambda j: vals[j])
        lo, hi = xs[max(i - 1, 0)], xs[min(i + 1, n)]
        phi = (mpmath.sqrt(5) - 1) / 2
        best = vals[i]
        for _ in range(iters):
            x1, x2 = hi - phi * (hi - lo), lo + phi * (hi - lo)
            f1, f2 = f(x1), f(x2)
            best = min(best, f1, f2)
            if f1 <= f2:
                hi = x2
            else:
                lo = x1
        return best


def nearest(grid: Any, x: float) -> float:
    """The element of ``grid`` nearest to ``x`` (a sweep's worst point is printed rounded; this is the exact one)."""
    return float(min((float(v) for v in grid), key=lambda v: abs(v - x)))


def quad_split(f: Callable[[mpf], Any], a: Any, b: Any, center: Any = None, width: Any = 0, dps: int = QUAD_DPS) -> mpf:
    """int_a^b f by tanh-sinh at ``dps`` digits, split at ``center`` and center +- width 10^j inside (a, b)."""
    with mpmath.workdps(dps):
        a, b = mpf(a), mpf(b)
        pts = {a, b}
        if center is not None:
            c, w = mpf(center), mpf(width)
            cand = [c]
            while w > 0 and w < 2 * (b - a):
                cand += [c - w, c + w]
                w *= 10
            pts.update(p for p in cand if a < p < b)
        return mpmath.quad(f, sorted(pts))


def ratio_result(r: CheckResult, label: str, lhs: Any, rhs: Any, rtol: float = 1e-6, note: str = "") -> CheckResult:
    """Attach the mpmath ratio LHS/RHS of a bound at the worst point: it agrees when it is within ``rtol``
    (relative to max(1, ratio)) of the float64 ratio ``r.error`` and, if the float64 sweep passed, within
    the check's tolerance too."""
    lhs, rhs = mpf(lhs), mpf(rhs)
    ratio = lhs / rhs if rhs != 0 else (mpf(0) if lhs <= 0 else mpmath.inf)
    fl = float(r.error) if r.error is not None else float("nan")
    tol = float(r.tolerance) if r.tolerance is not None else 1.0
    # the same number, and the same side of the tolerance when the float64 sweep passed
    agrees = bool(abs(float(ratio) - fl) <= rtol * max(1.0, abs(fl)) and (ratio <= tol or not r.passed))
    return attach(r, label, float(ratio), agrees, (note + "; " if note else "") + f"mpmath LHS/RHS = {float(ratio):.10g} vs float64 {fl:.10g} (rtol {rtol:g})")


def identity_result(r: CheckResult, label: str, value: Any, reference: Any, scale: Any, tol: float, note: str = "") -> CheckResult:
    """Attach the mpmath residual |value - reference|/scale of an identity at the worst point; it agrees
    when the residual is <= ``tol`` (the identity holds in mpmath too)."""
    err = abs(mpf(value) - mpf(reference)) / abs(mpf(scale))
    return attach(r, label, float(err), bool(err <= tol), (note + "; " if note else "") + f"mpmath residual {float(err):.3g} (tolerance {tol:g})")
