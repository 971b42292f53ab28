"""The paper densities in closed form at mpmath precision, fast enough for pointwise sweeps.

:class:`Rho` reads the exact parameters and the normalizing constant of an
:class:`~proofs_checks.references.mp.MpDensity` once (at :data:`DPS` digits) and evaluates rho, rho',
rho'', rho^(3) and the cdf in closed form per family (uniform, beta by Leibniz's rule, truncated normal,
triangular).  Zero outside the support.

Example
-------
>>> import mpmath
>>> d2 = rho("D2")                       # 6 (b - 1/2)(3/2 - b) on [1/2, 3/2]
>>> with mpmath.workdps(DPS):
...     print(d2.pdf(1), mpmath.nstr(d2.cdf(1), 10), mpmath.nstr(d2.d2pdf(mpmath.mpf("1.2")), 10))
1.5 0.5 -12.0
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import mpmath
from mpmath import mpf

from proofs_checks.references import mp as mpr
from proofs_checks.references.mp.precision import to_mpf

__all__ = ["DPS", "Rho", "rho"]

#: digits of the pointwise re-evaluations
DPS = 30


class Rho:
    """rho, rho', rho'' and the cdf of an MpDensity, in closed form."""

    def __init__(self, d: mpr.MpDensity) -> None:
        with mpmath.workdps(DPS):
            self.family = d.family
            self.lo, self.hi = mpf(d.lo), mpf(d.hi)
            self.c = d._const()
            self.p = tuple(to_mpf(x) for x in d.params)
        self._by_prec: dict = {}

    def _beta_terms(self) -> tuple:
        """(b_max - b_min, a - 1, b - 1) at the precision in force, an integral exponent as an int: the same
        digits as computed at each call (``x ** int`` is what ``x ** mpf`` does for an integral mpf)."""
        v = self._by_prec.get(mpmath.mp.prec)
        if v is None:
            e = (self.p[0] - 1, self.p[1] - 1)
            v = (self.hi - self.lo, *(int(x) if x == int(x) else x for x in e))
            self._by_prec[mpmath.mp.prec] = v
        return v

    def _t(self, b: mpf) -> mpf:
        return (b - self.lo) / (self.hi - self.lo)

    def pdf(self, b: Any) -> mpf:
        b = mpf(b)
        if b < self.lo or b > self.hi:
            return mpf(0)
        f = self.family
        if f == "uniform":
            return self.c
        if f == "beta":
            L, e1, e2 = self._beta_terms()
            t = (b - self.lo) / L
            return self.c * (t if e1 == 1 else t**e1) * ((1 - t) if e2 == 1 else (1 - t) ** e2)
        if f == "truncnorm":
            return self.c * mpmath.exp(-((b - self.p[0]) / self.p[1]) ** 2 / 2)
        apex = self.p[0]
        if b < apex:
            return self.c * (b - self.lo) / (apex - self.lo)
        return self.c * (self.hi - b) / (self.hi - apex) if apex < self.hi else self.c

    def dpdf(self, b: Any) -> mpf:
        b = mpf(b)
        if b < self.lo or b > self.hi:
            return mpf(0)
        f = self.family
        if f == "uniform":
            return mpf(0)
        if f == "beta":
            a, bb, L, t = self.p[0], self.p[1], self.hi - self.lo, self._t(b)
            left = 0 if a == 1 else (a - 1) * t ** (a - 2) * (1 - t) ** (bb - 1)
            right = 0 if bb == 1 else (bb - 1) * t ** (a - 1) * (1 - t) ** (bb - 2)
            return self.c * (left - right) / L
        if f == "truncnorm":
            return -(b - self.p[0]) / self.p[1] ** 2 * self.pdf(b)
        apex = self.p[0]
        return self.c / (apex - self.lo) if b < apex else -self.c / (self.hi - apex)

    def d2pdf(self, b: Any) -> mpf:
        b = mpf(b)
        if self.family in ("uniform", "triangular") or b < self.lo or b > self.hi:
            return mpf(0)
        if self.family == "truncnorm":
            u, sg = (b - self.p[0]) / self.p[1], self.p[1]
            return (u * u - 1) / sg ** 2 * self.pdf(b)
        return self._beta_derivative(b, 2)

    def d3pdf(self, b: Any) -> mpf:
        """rho^(3) in closed form (0 for the piecewise-linear families)."""
        b = mpf(b)
        if self.family in ("uniform", "triangular") or b < self.lo or b > self.hi:
            return mpf(0)
        if self.family == "truncnorm":
            u, sg = (b - self.p[0]) / self.p[1], self.p[1]
            return (3 * u - u ** 3) / sg ** 3 * self.pdf(b)
        return self._beta_derivative(b, 3)

    def _beta_derivative(self, b: mpf, n: int) -> mpf:
        """d^n/db^n of c t^(a-1) (1-t)^(b-1), t = (b - lo)/L, by Leibniz's rule (a term with a zero coefficient is skipped,
        so an integer exponent never meets 0^(negative))."""
        a, bb, L, t = self.p[0], self.p[1], self.hi - self.lo, self._t(b)
        out = mpf(0)
        for k in range(n + 1):
            ca = mpmath.ff(a - 1, k)  # d^k t^(a-1) = (a-1)_k t^(a-1-k)
            cb = (-1) ** (n - k) * mpmath.ff(bb - 1, n - k)
            coef = mpmath.binomial(n, k) * ca * cb
            if coef != 0:
                out += coef * t ** (a - 1 - k) * (1 - t) ** (bb - 1 - (n - k))
        return self.c * out / L ** n

    def cdf(self, b: Any) -> mpf:
        b = min(max(mpf(b), self.lo), self.hi)
        f = self.family
        if f == "uniform":
            return self._t(b)
        if f == "beta":
            return mpmath.betainc(self.p[0], self.p[1], 0, self._t(b), regularized=True)
        if f == "truncnorm":
            mu, sg = self.p
            return (mpmath.ncdf((b - mu) / sg) - mpmath.ncdf((self.lo - mu) / sg)) * self.c * sg * mpmath.sqrt(2 * mpmath.pi)
        return mpmath.quad(self.pdf, sorted({self.lo, min(max(self.p[0], self.lo), b), b})) if b > self.lo else mpf(0)


@lru_cache(maxsize=None)
def rho(name: str) -> Rho:
    """The paper density ``name`` (exact parameters of :func:`proofs_checks.references.mp.mp_density`)."""
    return Rho(mpr.mp_density(name))
