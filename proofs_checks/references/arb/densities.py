r"""Arb densities on [b_min, b_max]: the interface the certificates use, and piecewise polynomials.

An :class:`ArbDensity` supplies rigorous primitives -- ``pv_cauchy(which, s)`` = PV int F/(b - s)
(F = b rho or g = (b^2 rho)'), ``log_moment(s)`` = int rho log|b - s|, ``mass()``, ``rho_at(b)``
-- and the paper's objects follow from 1 + bK = K(b - s), s = b_sing(K) = -1/K:

.. math:: G(K) = \frac1K\,\mathrm{PV}\!\int \frac{f}{b-s}\ \text{(pv\_foc)},\quad
          H(K) = B_0(K) - \frac{1}{K^2}\,\mathrm{PV}\!\int \frac{g}{b-s}\ \text{(hess\_Kstar)},\quad
          J(K) = \log|K|\int\rho + \int \rho\log|b-s|\ \text{(cost\_param)}.

*Piecewise polynomial* rho (D1, D2, D4; D4 split at its kink b = 1, and s != 1 is checked):
on each piece the closed forms of :mod:`~proofs_checks.references.arb.polynomials` (exact
division by b - s, Taylor shift for the log).  The analytic truncated normal (D3) is in
:mod:`~proofs_checks.references.arb.contour`.

>>> import flint
>>> from flint import arb, fmpq
>>> d1 = PiecewisePolynomialDensity("D1", [(PAPER_LO, PAPER_HI, (fmpq(1),))])
>>> with flint.ctx.workprec(100):
...     g = d1.grad(arb(-1))                         # PV int_{1/2}^{3/2} b/(1 - b) db = -1
>>> g.contains(-1), float(g.rad()) < 1e-25
(True, True)
"""

from __future__ import annotations

from typing import Sequence

from flint import arb, fmpq

from proofs_checks.references.arb.polynomials import (
    Poly,
    log_moment_poly,
    poly_deriv,
    poly_eval,
    poly_integral,
    poly_mul_x,
    pv_cauchy_poly,
)

__all__ = ["PAPER_LO", "PAPER_HI", "ArbDensity", "PiecewisePolynomialDensity"]

PAPER_LO, PAPER_HI = fmpq(1, 2), fmpq(3, 2)
"""The support [b_min, b_max] = [1/2, 3/2] of the paper's test densities (sec. 6 Setup)."""


class ArbDensity:
    """A density on [b_min, b_max] = [1/2, 3/2] with rigorous PV / log-moment primitives.

    Subclasses provide ``pv_cauchy(which, s)`` = PV int F(b)/(b - s) db for
    ``which`` in {"f", "g"} (F = b rho or g = (b^2 rho)'), ``log_moment(s)`` =
    int rho log|b - s| db, ``mass()`` = int rho, and ``rho_at(b)``. The objects of the paper
    then follow from 1 + bK = K (b - s):

    * G(K) = (1/K) PV int f/(b - s)                     (eq. pv_foc)
    * H(K) = B_0(K) - (1/K^2) PV int g/(b - s)          (eq. hess_Kstar)
    * J(K) = log|K| * mass + int rho log|b - s|         (eq. cost_param)
    """

    name: str = ""
    lo: fmpq = PAPER_LO
    hi: fmpq = PAPER_HI

    def pv_cauchy(self, which: str, s: arb) -> arb:  # pragma: no cover - abstract
        raise NotImplementedError

    def log_moment(self, s: arb) -> arb:  # pragma: no cover - abstract
        raise NotImplementedError

    def mass(self) -> arb:  # pragma: no cover - abstract
        raise NotImplementedError

    def rho_at(self, b: arb) -> arb:  # pragma: no cover - abstract
        raise NotImplementedError

    def rho_end(self, which: str) -> arb:
        """rho at b_min (``"lo"``) or b_max (``"hi"``), the one-sided value inside the support."""
        return self.rho_at(arb(self.lo if which == "lo" else self.hi))

    # ---- the paper's objects -----------------------------------------------------
    def _pole(self, K: arb) -> arb:
        s = -1 / K
        if not (s > arb(self.lo) and s < arb(self.hi)):
            raise ValueError(f"K must satisfy b_sing(K) = -1/K in ({self.lo}, {self.hi}), got K = {K}")
        return s

    def grad(self, K: arb) -> arb:
        """G(K) = PV int b rho(b)/(1 + bK) db (eq. pv_foc, prop:non-lebesgue-gradient(b))."""
        s = self._pole(K)
        return self.pv_cauchy("f", s) / K

    def hessian(self, K: arb) -> arb:
        """H(K) = B_0(K) + I_0(K) of eq. (hess_Kstar) (thm:hessian-decomposition)."""
        s = self._pole(K)
        lo, hi = arb(self.lo), arb(self.hi)
        boundary = (self.rho_end("hi") * hi**2 / (1 + hi * K) - self.rho_end("lo") * lo**2 / (1 + lo * K)) / K
        integral = -self.pv_cauchy("g", s) / (K * K)
        return boundary + integral

    def cost(self, K: arb) -> arb:
        """J(K) = int rho log|1 + bK| db (eq. cost_param) = log|K| mass + int rho log|b - s|."""
        s = self._pole(K)
        return abs(K).log() * self.mass() + self.log_moment(s)


class PiecewisePolynomialDensity(ArbDensity):
    """rho = p_i(b) on pieces [a_i, c_i] (exact fmpq coefficients); closed forms in log."""

    def __init__(self, name: str, pieces: Sequence[tuple[fmpq, fmpq, Poly]]):
        self.name = name
        self.pieces = tuple(pieces)
        self.lo, self.hi = self.pieces[0][0], self.pieces[-1][1]
        self._f = tuple(poly_mul_x(p) for _, _, p in self.pieces)
        self._g = tuple(poly_deriv(poly_mul_x(poly_mul_x(p))) for _, _, p in self.pieces)

    def _check_not_at_kink(self, s: arb) -> None:
        for a, _, _ in self.pieces[1:]:
            if s.overlaps(arb(a)):
                raise ValueError(f"pole s = {s} touches the kink b = {a} of {self.name}")

    def pv_cauchy(self, which: str, s: arb) -> arb:
        self._check_not_at_kink(s)
        polys = self._f if which == "f" else self._g
        return sum((pv_cauchy_poly(p, a, c, s) for (a, c, _), p in zip(self.pieces, polys)), arb(0))

    def log_moment(self, s: arb) -> arb:
        self._check_not_at_kink(s)
        return sum((log_moment_poly(p, a, c, s) for a, c, p in self.pieces), arb(0))

    def mass(self) -> arb:
        return sum((poly_integral(p, a, c) for a, c, p in self.pieces), arb(0))

    def rho_end(self, which: str) -> arb:
        # the support ends need not be dyadic (arb(9/5) is a ball): use the end pieces directly
        if which == "lo":
            a, _, p = self.pieces[0]
        else:
            _, a, p = self.pieces[-1]
        return poly_eval(p, arb(a))

    def rho_at(self, b: arb) -> arb:
        # the endpoints are exact, so pick the piece by exact comparison
        for a, c, p in self.pieces:
            if arb(a) <= b and b <= arb(c):
                return poly_eval(p, b)
        raise ValueError(f"b = {b} is not inside a single piece of {self.name}")
