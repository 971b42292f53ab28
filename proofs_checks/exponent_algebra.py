"""Power-law exponent algebra in the accuracy ``eta`` (sections 4-5, SM2), exactly with sympy.

The smoothness ``s`` is an integer >= 2, encoded as ``s = k + 2`` with ``k`` a nonnegative
integer; exponents are exact rational functions of ``s``.  The exponent of ``C * eta**p`` is
the log-slope ``p = d log(expr) / d log(eta)`` (:func:`log_slope`); with logarithmic factors it
is taken in the limit ``eta -> 0`` (:func:`slope_at_zero`).  The numerals the paper prints for
special cases (2/5, 1/5, 4/9, 3/9, -0.80) live in the claim registry (verify/claims/rates.py).

Example
-------
>>> log_slope(c_R * eta ** (1 / (2 * s)))
1/(2*(k + 2))
>>> slope_at_zero(sp.log(1 / eta) / eta)
-1
"""

from __future__ import annotations

import sympy as sp

__all__ = [
    "METHOD_EXP",
    "k",
    "s",
    "eta",
    "x",
    "c_R",
    "c_1",
    "C",
    "C_beta",
    "C_sigma",
    "mu0",
    "L0",
    "sigma2",
    "Delta",
    "Cb",
    "log_slope",
    "slope_at_zero",
]


METHOD_EXP = "sympy: exact exponent arithmetic (log-slopes in eta)"
k = sp.Symbol("k", integer=True, nonnegative=True)
s = k + 2  # smoothness exponent, an integer >= 2
eta = sp.Symbol("eta", positive=True)
x = sp.Symbol("x", real=True)  # an unknown exponent


# constants of the algorithm / proofs (all positive, eta-independent)
c_R, c_1, C, C_beta, C_sigma, mu0, L0, sigma2, Delta, Cb = sp.symbols(
    "c_R c_1 C C_beta C_sigma mu_0 L_0 sigma2 Delta Cbar_b", positive=True
)


def log_slope(expr: sp.Expr, var: sp.Symbol = eta) -> sp.Expr:
    """``d log(expr)/d log(var)`` -- the exponent ``p`` of ``C var**p`` (exact, simplified)."""
    return sp.simplify(var * sp.diff(sp.expand_log(sp.log(expr), force=True), var))


def slope_at_zero(expr: sp.Expr, var: sp.Symbol = eta) -> sp.Expr:
    """Exponent of ``expr`` as ``var -> 0`` (log factors contribute nothing)."""
    return sp.limit(var * sp.diff(sp.log(expr), var), var, 0, "+")
