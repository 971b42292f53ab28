r"""Taylor series in K of the Hessian and of C_b(K) for piecewise-polynomial densities (Arb ``arb_series``).

For a piecewise-polynomial density (D1, D2, D4 of sec. 6 Setup; exact fmpq coefficients) the
Hadamard finite-part Hessian (eq. ``hess_Kstar``, thm:hessian-decomposition) has the closed form
(pole :math:`s = -1/K`, :math:`p(b) = q(b)(b - s) + p(s)` on each piece :math:`[a, c]`, see
:mod:`proofs_checks.references.arb.polynomials`)

.. math:: H(K) = \frac1K\Big[\frac{\rho b^2}{1+bK}\Big]_{b_{\min}}^{b_{\max}}
          - \frac{1}{K^2}\sum_{\text{pieces}}\Big(\int_a^c q_g + g(s)\,\log\frac{|c-s|}{|a-s|}\Big),

a composition of rational functions and one logarithm per piece.  Evaluated with
:math:`K = K_0 + t` as a python-flint ``arb_series`` whose constant term is a *ball* :math:`K_0`,
coefficient :math:`j` of :func:`hessian_series` encloses :math:`H^{(j)}(K)/j!` for **every**
:math:`K` in the ball (Arb arithmetic is inclusion-monotone, series arithmetic included).  That
is the input of the interval extremes of :mod:`proofs_checks.certified.extremes`: a certified
derivative over a sub-interval with no finite-difference or sampling step.  The absolute values
are resolved once from the certified position of the pole relative to each piece (the pole
ball must not touch a piece end; ValueError otherwise).

:func:`cbar_series`: :math:`C_b(K) = \pi\rho(b_{\rm sing}(K))/|K|` (prop:properties-J-epsilon(c),
tab:notation) for :math:`K < 0`.

>>> import flint
>>> from flint import arb
>>> from proofs_checks.references.arb import arb_density
>>> d2 = arb_density("D2")
>>> with flint.ctx.workprec(100):
...     h = hessian_series(d2, arb(-0.9), 3)
...     ok = h.coeffs()[0].overlaps(d2.hessian(arb(-0.9)))
>>> ok
True
"""

from __future__ import annotations

from typing import Sequence

from flint import arb, arb_series

from proofs_checks.references.arb.densities import PiecewisePolynomialDensity

__all__ = ["hessian_series", "hessian_at", "cbar_series", "constant"]


def constant(x: arb_series) -> arb:
    """The constant term of a series (the value at the ball K0)."""
    return x.coeffs()[0] if x.length() else arb(0)


def _require(dens: object) -> PiecewisePolynomialDensity:
    if not isinstance(dens, PiecewisePolynomialDensity):
        raise ValueError(f"dens must be a piecewise-polynomial Arb density (D1, D2, D4), got {type(dens).__name__}")
    return dens


def _k_series(K0: arb, n: int) -> arb_series:
    if not isinstance(n, int) or n < 1:
        raise ValueError(f"n (series length) must be an integer >= 1, got {n!r}")
    return arb_series([K0, 1], prec=n) if n > 1 else arb_series([K0], prec=1)


def _poly_series(p: Sequence, x: arb_series) -> arb_series:
    acc = arb_series([arb(0)], prec=x.prec)
    for coef in reversed(p):
        acc = acc * x + arb(coef)
    return acc


def _pv_piece(p: Sequence, a: object, c: object, s: arb_series) -> arb_series:
    """PV int_a^c p(b)/(b - s) db as a series in t (s = s(t)); the pole position is certified."""
    n = len(p) - 1
    aa, cc = arb(a), arb(c)
    if n == 0:
        r, q = _poly_series(p, s), []
    else:
        q = [None] * n
        q[n - 1] = arb_series([arb(p[n])], prec=s.prec)
        for k in range(n - 1, 0, -1):
            q[k - 1] = q[k] * s + arb(p[k])
        r = q[0] * s + arb(p[0])
    integral_q = arb_series([arb(0)], prec=s.prec)
    for k, qk in enumerate(q):
        integral_q = integral_q + qk * ((cc ** (k + 1) - aa ** (k + 1)) / (k + 1))
    s0 = constant(s)
    if s0 > aa and s0 < cc:
        ratio = (cc - s) / (s - aa)
    elif s0 < aa:
        ratio = (cc - s) / (aa - s)
    elif s0 > cc:
        ratio = (s - cc) / (s - aa)
    else:
        raise ValueError(f"pole s = {s0} touches an end of the piece [{a}, {c}]")
    return integral_q + r * ratio.log()


def hessian_series(dens: PiecewisePolynomialDensity, K0: arb, n: int) -> arb_series:
    """H(K0 + t) to order t^(n-1) (eq. hess_Kstar); coefficient j encloses H^(j)(K)/j! for all K in K0."""
    dens = _require(dens)
    K = _k_series(K0, n)
    s = -1 / K
    s0 = constant(s)
    if not (s0 > arb(dens.lo) and s0 < arb(dens.hi)):
        raise ValueError(f"K must satisfy b_sing(K) = -1/K in ({dens.lo}, {dens.hi}), got K = {K0}")
    lo, hi = arb(dens.lo), arb(dens.hi)
    boundary = (dens.rho_end("hi") * hi ** 2 / (1 + hi * K) - dens.rho_end("lo") * lo ** 2 / (1 + lo * K)) / K
    pv = arb_series([arb(0)], prec=n)
    for (a, c, _), g in zip(dens.pieces, dens._g):
        pv = pv + _pv_piece(g, a, c, s)
    return boundary - pv / (K * K)


def cbar_series(dens: PiecewisePolynomialDensity, K0: arb, n: int) -> arb_series:
    """C_b(K0 + t) = pi rho(-1/K)/|K| for K < 0 (the piece holding the pole is certified)."""
    dens = _require(dens)
    if not K0 < 0:
        raise ValueError(f"K must be certified negative for C_b, got {K0}")
    K = _k_series(K0, n)
    s = -1 / K
    s0 = constant(s)
    for a, c, p in dens.pieces:
        if s0 > arb(a) and s0 < arb(c):
            return arb.pi() * _poly_series(p, s) / (-K)
    raise ValueError(f"pole s = {s0} is not strictly inside one piece of {dens.name}")


def hessian_at(dens: PiecewisePolynomialDensity, K: arb) -> arb:
    """H(K) for a ball K (the constant term of :func:`hessian_series`)."""
    return constant(hessian_series(dens, K, 1))

