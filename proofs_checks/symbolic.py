"""The sympy toolkit of the exact checks: proofs only, never a numeric near-zero.

:func:`is_identically_zero` decides ``expr == 0`` by simplify / log-expansion / cancel;
:func:`exact_check` turns ``simplify(value - reference) == 0`` into a
:class:`~proofs_checks.result.CheckResult`; :func:`verified_antiderivative` differentiates every
antiderivative back before use (sympy 1.14 silently drops the log/arctan part of
``integrate(b**3*(e**2-(1-b)**2)/((1-b)**2+e**2)**2, b)`` when ``e`` is declared positive, so
integrals of the Cauchy kernel are taken in ``u = 1 + bK``, :func:`cauchy_integral_in_b`).

Symbols carry assumptions.  The gain is negative at every gain the paper cares about
(``b_sing = -1/K`` lies in a support inside ``(0, inf)``), so sign-sensitive checks use
``Kneg``; sign-agnostic ones run for ``Kpos`` and ``Kneg`` (:func:`both_signs`).  The sympy forms
of the paper's objects used by several results live here too: ``pole_factor`` = 1 + bK,
``psi_expr`` = psi(B; K, eps) of section 4.1, ``delta_expr`` = Delta of section 4.5.

Example
-------
>>> is_identically_zero(sp.sin(t)**2 + sp.cos(t)**2 - 1)
True
>>> definite(t**2, t, 0, 1)
1/3
"""

from __future__ import annotations

import functools
from typing import Callable, Optional

import sympy as sp

from proofs_checks.result import CheckResult

__all__ = [
    "METHOD_SIMPLIFY",
    "METHOD_LIMIT",
    "MPMATH_DPS",
    "MPMATH_RTOL",
    "t",
    "s",
    "b",
    "u",
    "y",
    "T",
    "eps",
    "R",
    "h",
    "delta",
    "c",
    "Kpos",
    "Kneg",
    "Kreal",
    "s_plus",
    "s_minus_abs",
    "s_minus",
    "b_min",
    "b_max",
    "rho",
    "rho_hat",
    "is_identically_zero",
    "exact_check",
    "verified_antiderivative",
    "make_result",
    "definite",
    "cauchy_integral_in_b",
    "both_signs",
    "atan_term",
    "pole_factor",
    "psi_expr",
    "symmetrize",
    "delta_expr",
]


METHOD_SIMPLIFY = "sympy: simplify(value - reference) == 0"
METHOD_LIMIT = "sympy: exact closed form, then limit/series"


# Numeric cross-checks (mpmath) are smoke tests of an exact result; 1e-10 relative
# is far above the quadrature error at 30 digits and far below any real discrepancy.
MPMATH_DPS = 30
MPMATH_RTOL = 1e-10

# symbols, with their assumptions declared once
t = sp.Symbol("t", real=True)
s = sp.Symbol("s", real=True)
b = sp.Symbol("b", real=True)
u = sp.Symbol("u", real=True)
y = sp.Symbol("y", real=True)
T = sp.Symbol("T", positive=True)
eps = sp.Symbol("epsilon", positive=True)
R = sp.Symbol("R", positive=True)
h = sp.Symbol("h", real=True)
delta = sp.Symbol("delta", positive=True)
c = sp.Symbol("c", positive=True)
Kpos = sp.Symbol("K", positive=True)
Kneg = sp.Symbol("K", negative=True)
Kreal = sp.Symbol("K", real=True, nonzero=True)
s_plus = sp.Symbol("s_plus", positive=True)
s_minus_abs = sp.Symbol("m", positive=True)  # |s_-|
s_minus = -s_minus_abs
b_min = sp.Symbol("b_min", positive=True)
b_max = sp.Symbol("b_max", positive=True)
rho = sp.Function("rho")
rho_hat = sp.Function("rho_hat")


def is_identically_zero(expr: sp.Expr) -> bool:
    """True iff sympy proves ``expr == 0`` (simplify, then log-expansion, then cancel).

    Only proofs count: a numeric near-zero is never accepted here.
    """
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    for transform in (
        lambda e: sp.cancel(sp.together(e)),
        sp.simplify,
        lambda e: sp.simplify(sp.expand(sp.expand_log(e))),
    ):
        try:
            if transform(expr) == 0:
                return True
        except (TypeError, NotImplementedError, ValueError):  # pragma: no cover
            continue
    return False


def exact_check(
    name: str,
    ref: str,
    reference: sp.Expr,
    value: sp.Expr,
    *,
    method: str = METHOD_SIMPLIFY,
    detail_pass: str = "",
    detail_fail: str = "",
) -> CheckResult:
    """Compare two exact expressions: passed iff ``simplify(value - reference) == 0``.

    ``reference`` is what the paper states, ``value`` what sympy derived.
    ``detail_fail`` (the finding) is reported when the identity does not hold.
    """
    passed = is_identically_zero(sp.sympify(value) - sp.sympify(reference))
    detail = detail_pass if passed else (
        detail_fail or f"value - reference = {sp.simplify(value - reference)} != 0"
    )
    return CheckResult(
        name=name,
        ref=ref,
        reference=str(reference),
        value=str(value),
        error=None,
        tolerance=None,
        passed=passed,
        method=method,
        reason="exact symbolic identity",
        error_kind="exact",
        detail=detail,
    )


def verified_antiderivative(f: sp.Expr, x: sp.Symbol) -> sp.Expr:
    """An antiderivative of ``f`` in ``x``, proven by differentiating back.

    Rational integrands are split by partial fractions first.  Raises
    ``ArithmeticError`` if sympy's antiderivative does not differentiate back to
    ``f`` (see the module docstring for the sympy 1.14 failure this guards).
    """
    f = sp.sympify(f)
    if f.is_rational_function(x):
        terms = sp.Add.make_args(sp.expand(sp.apart(sp.together(f), x)))
    else:
        terms = (f,)
    F = sp.Add(*[_integrate_term(term, x) for term in terms])
    if F.has(sp.Integral) or not is_identically_zero(sp.diff(F, x) - f):
        raise ArithmeticError(f"sympy antiderivative of {f} in {x} does not differentiate back")
    return F


def _endpoint(F: sp.Expr, x: sp.Symbol, at: sp.Expr, side: str) -> sp.Expr:
    val = F.subs(x, at)
    if val.has(sp.nan, sp.zoo, sp.oo, -sp.oo):  # e.g. (c - y) log(c - y) at y = c: take the one-sided limit
        val = sp.limit(F, x, at, side)
    return val


@functools.lru_cache(maxsize=None)
def _integrate_factor(factor: sp.Expr, x: sp.Symbol) -> sp.Expr:
    return sp.integrate(factor, x)


def _integrate_term(term: sp.Expr, x: sp.Symbol) -> sp.Expr:
    """Integrate one term, pulling out the x-independent coefficient (much faster for sympy)."""
    coeff, factor = term.as_independent(x, as_Add=False)
    return coeff * _integrate_factor(factor, x)


def definite(f: sp.Expr, x: sp.Symbol, lo: sp.Expr, hi: sp.Expr) -> sp.Expr:
    """``int_lo^hi f dx`` from a verified antiderivative (one-sided limits at integrable endpoint singularities)."""
    F = verified_antiderivative(f, x)
    return _endpoint(F, x, hi, "-") - _endpoint(F, x, lo, "+")


def cauchy_integral_in_b(f_b: sp.Expr, K: sp.Symbol, lo: sp.Expr, hi: sp.Expr) -> sp.Expr:
    """``int_lo^hi f(b) db`` for ``f`` rational in ``v = 1 + bK``: integrate in ``u = v``."""
    f_u = sp.together(f_b.subs(b, (u - 1) / K) / K)
    return definite(f_u, u, 1 + lo * K, 1 + hi * K)


def make_result(
    name: str,
    ref: str,
    reference: object,
    value: object,
    passed: bool,
    method: str,
    detail: str,
    *,
    error: Optional[float] = None,
    tolerance: Optional[float] = None,
    reason: str = "exact symbolic identity",
    error_kind: str = "exact",
) -> CheckResult:
    """Build a :class:`CheckResult` (expressions stringified); ``passed`` is coerced to bool."""
    return CheckResult(
        name=name,
        ref=ref,
        reference=str(reference),
        value=str(value),
        error=error,
        tolerance=tolerance,
        passed=bool(passed),
        method=method,
        reason=reason,
        error_kind=error_kind,
        detail=detail,
    )


def both_signs(name: str, ref: str, build: Callable[[sp.Symbol], tuple[sp.Expr, sp.Expr]],
               detail: str) -> CheckResult:
    """Run an identity for K > 0 and K < 0; ``build(K) -> (reference, value)``."""
    refs, vals, ok = [], [], True
    for K in (Kpos, Kneg):
        r_, v_ = build(K)
        refs.append(f"K>0: {r_}" if K is Kpos else f"K<0: {r_}")
        vals.append(f"K>0: {v_}" if K is Kpos else f"K<0: {v_}")
        ok = ok and is_identically_zero(v_ - r_)
    return make_result(name, ref, "; ".join(refs), "; ".join(vals), ok, METHOD_SIMPLIFY,
                   detail if ok else "identity fails for at least one sign of K")


def atan_term(K: sp.Symbol) -> sp.Expr:
    return sp.atan(sp.Abs(K) * R / eps)


def pole_factor(K: sp.Expr = Kreal) -> sp.Expr:
    return 1 + b * K


def psi_expr(B: sp.Expr, K: sp.Expr = Kreal) -> sp.Expr:
    """psi(B;K,eps) = B(1+BK)/((1+BK)^2+eps^2) (section 4.1)."""
    return B * (1 + B * K) / ((1 + B * K) ** 2 + eps**2)


def symmetrize(expr: sp.Expr) -> sp.Expr:
    """Symmetrization in s: ``F(s) + F(-s)``; equal symmetrizations => equal integrals over [-R, R]."""
    return expr + expr.subs(s, -s, simultaneous=True)


def delta_expr(x: sp.Expr, xbar: sp.Expr) -> sp.Expr:
    """Delta = w_rho_hat - w_rho at x (section 4.5)."""
    return rho_hat(x) / (rho_hat(x) + rho_hat(xbar)) - rho(x) / (rho(x) + rho(xbar))
