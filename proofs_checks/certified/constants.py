r"""Certified Arb enclosures of the paper's local constants: sec. 6 Setup, sec. 5.2 and SM6 'Basin geometry'.

On the basin :math:`N_\delta = [K^* - \delta, K^* + \delta]` (K* the certified ball of
:func:`proofs_checks.references.arb.enclosures`, so the basin's ends are balls too):

* :func:`hessian_extremes` -- :math:`\mu_0(\delta) = \min_{N_\delta} H`, :math:`L_0(\delta) = \max_{N_\delta} H`
  (lem:uniform-PL-constant(c); H of eq. ``hess_Kstar``) and the condition number
  :math:`L_0/\mu_0`, by branch and bound on the Taylor series of H
  (:mod:`~proofs_checks.certified.extremes`, :mod:`~proofs_checks.certified.series`);
* :func:`tau_over_basin` -- the pole-to-edge margin over the basin
  (lem:uniform-PL-constant(a)): :math:`b_{\rm sing}(K) = -1/K` is increasing on :math:`K < 0`,
  so :math:`\tau(N_\delta) = \min(b_{\rm sing}(K^*-\delta) - b_{\min},\ b_{\max} - b_{\rm sing}(K^*+\delta))`;
  :func:`tau_at` gives :math:`\tau(K)` at one gain;
* :func:`cbar_sup` -- :math:`\sup_{N_\delta}\pi\rho(b_{\rm sing}(K))/|K|` (sec. 5.2's C_b);
  :func:`cbar_at` its value at one gain (the notation table's C_b at K*);
* :func:`mu0_zero_crossing` -- where :math:`\mu_0(\delta)` changes sign: a certified
  :math:`[\delta_-, \delta_+]` with :math:`H > 0` on all of :math:`N_{\delta_-}` and a certified
  :math:`H < 0` at an end of :math:`N_{\delta_+}`;
* :func:`kink_g` -- :math:`g(1^\pm) = 2b\rho(b) + b^2\rho'(b^\pm)` at the kink of D4 in exact
  rational arithmetic (SM6 'Kink handling for D4').

Everything is computed at :data:`~proofs_checks.references.arb.balls.PREC` bits and cached per process.

>>> mu0, L0, ratio = hessian_extremes("D2", "0.05")
>>> bool(ratio > 1.7) and bool(ratio < 1.8)
True
>>> kink_g("left"), kink_g("right")
(8, 0)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import flint
from flint import arb, fmpq

from proofs_checks.certified.extremes import extreme, positive_on, sign_change
from proofs_checks.certified.series import cbar_series, hessian_at, hessian_series
from proofs_checks.references.arb import PREC, arb_density, enclosures, rational
from proofs_checks.references.arb.densities import PiecewisePolynomialDensity
from proofs_checks.references.arb.polynomials import poly_deriv

__all__ = ["EXTREME_TOL", "ZeroCrossing", "basin", "hessian_extremes", "tau_at", "tau_over_basin", "cbar_at", "cbar_sup",
           "mu0_zero_crossing", "kink_g", "polynomial_density"]

EXTREME_TOL = 1e-15
"""Width below which a branch-and-bound enclosure of an extreme stops (far below any printed digit)."""


def polynomial_density(name: str) -> PiecewisePolynomialDensity:
    """The paper's density ``name`` as a piecewise polynomial (D1, D2, D4; ValueError for D3)."""
    d = arb_density(name)
    if not isinstance(d, PiecewisePolynomialDensity):
        raise ValueError(f"name must be a piecewise-polynomial density (D1, D2, D4) for interval extremes, got {name!r}")
    return d


def basin(name: str, delta: object) -> tuple[arb, arb]:
    """The ends (balls) of N_delta = [K* - delta, K* + delta], delta exact ('0.14')."""
    dq = rational(delta, "delta")
    if not dq > 0:
        raise ValueError(f"delta must be > 0, got {dq}")
    ks = enclosures(name).k_star
    return ks - arb(dq), ks + arb(dq)


@functools.lru_cache(maxsize=None)
def hessian_extremes(name: str, delta: str) -> tuple[arb, arb, arb]:
    """(mu0, L0, L0/mu0) on N_delta: certified balls of min H, max H and their ratio (mu0 > 0 required
    for the ratio; otherwise the ratio ball is the quotient as computed and may contain anything)."""
    dens = polynomial_density(name)
    f = functools.partial(hessian_series, dens)
    with flint.ctx.workprec(PREC):
        lo, hi = basin(name, delta)
        mu0 = extreme(f, lo, hi, "min", tol=EXTREME_TOL).value
        L0 = extreme(f, lo, hi, "max", tol=EXTREME_TOL).value
        return mu0, L0, L0 / mu0


def tau_at(name: str, K: arb) -> arb:
    """tau(K) = min(b_sing(K) - b_min, b_max - b_sing(K)) for a ball K."""
    d = arb_density(name)
    with flint.ctx.workprec(PREC):
        s = -1 / K
        return _min(s - arb(d.lo), arb(d.hi) - s)


def _min(x: arb, y: arb) -> arb:
    if x < y:
        return x
    if y < x:
        return y
    return x.union(y)  # overlapping balls: the hull contains the minimum


@functools.lru_cache(maxsize=None)
def tau_over_basin(name: str, delta: str) -> arb:
    """min over K in N_delta of tau(K): b_sing = -1/K increases on K < 0, so the worst ends suffice."""
    d = arb_density(name)
    with flint.ctx.workprec(PREC):
        lo, hi = basin(name, delta)
        if not hi < 0:
            raise ValueError(f"N_delta must lie in K < 0, got the end {hi}")
        return _min(-1 / lo - arb(d.lo), arb(d.hi) + 1 / hi)


def cbar_at(name: str, K: arb) -> arb:
    """C_b(K) = pi rho(b_sing(K))/|K| for a ball K < 0."""
    with flint.ctx.workprec(PREC):
        return cbar_series(polynomial_density(name), K, 1).coeffs()[0]


@functools.lru_cache(maxsize=None)
def cbar_sup(name: str, delta: str) -> arb:
    """sup over N_delta of C_b(K) (branch and bound on the Taylor series of C_b)."""
    f = functools.partial(cbar_series, polynomial_density(name))
    with flint.ctx.workprec(PREC):
        lo, hi = basin(name, delta)
        return extreme(f, lo, hi, "max", tol=EXTREME_TOL).value


@dataclass(frozen=True)
class ZeroCrossing:
    """mu0(delta) > 0 for delta <= delta_lo (H > 0 certified on all of N_delta_lo) and mu0(delta) < 0 for
    delta >= delta_hi (H < 0 certified at K* + delta_hi, the right end); ``boxes``: sub-intervals used."""

    delta_lo: arb
    delta_hi: arb
    boxes: int


@functools.lru_cache(maxsize=None)
def mu0_zero_crossing(name: str, delta_max: str = "0.25") -> ZeroCrossing:
    """The sign change of mu0(delta) on (0, delta_max]: H(K*) > 0 and H(K* + delta_max) < 0 must be
    certified; the zero of H on (K*, K* + delta_max] is bracketed and H > 0 proved on N_delta_lo."""
    dens = polynomial_density(name)
    f = functools.partial(hessian_series, dens)
    with flint.ctx.workprec(PREC):
        ks = enclosures(name).k_star
        _, right = basin(name, delta_max)
        a, b = sign_change(f, ks, right, width=1e-25)
        d_lo, d_hi = a - ks, b - ks
        lo_end = ks - d_lo.lower()
        boxes = positive_on(f, lo_end, a)
        if not hessian_at(dens, b) < 0:
            raise ArithmeticError(f"{name}: H(K* + delta_hi) < 0 not certified")
        return ZeroCrossing(arb(d_lo.lower()), arb(d_hi.upper()), boxes)


def kink_g(side: str) -> fmpq:
    """g(1-) or g(1+) of D4, g = (b^2 rho)' = 2 b rho + b^2 rho', exactly (fmpq) from the pieces."""
    if side not in ("left", "right"):
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    d4 = polynomial_density("D4")
    piece = d4.pieces[0] if side == "left" else d4.pieces[1]
    p = piece[2]
    b2p = (fmpq(0), fmpq(0)) + tuple(p)
    g = poly_deriv(b2p)
    return sum((c for c in g), fmpq(0))  # g(1) = sum of the coefficients



