"""The one-dimensional closed forms behind the claims of :mod:`verify.claims.theory`: SM1's
I_0, I_1, SM3's Frullani integral, SM4's kernels, the arctan integrals of appendix A and
prop:uniform-bias-bound, evaluated by mpmath quadrature against the paper's closed form / sympy.

Each function returns (lhs by one method, rhs by the other, detail) for :func:`exact`, which turns
it into a recompute passing when the two agree to a relative tolerance.

Example
-------
>>> from verify.model import AuditContext
>>> exact(frullani)(AuditContext(parallel=False)).passed
True
"""

from __future__ import annotations

from typing import Callable

import mpmath
import sympy

from verify.model import AuditContext, Recomputed

__all__ = ["EXACT_RTOL", "EXACT_LABELS", "exact", "frullani", "frullani_tail", "sm4_kernel", "sm4_tail", "sm4_antiderivative", "sm1_I",
           "arctan_integral", "cauchy_parity", "delta_kernel", "ck_consistency"]

EXACT_RTOL = 1e-12  # mpmath quadrature of an analytic integrand at >= 15 digits vs its closed form


#: method labels of :func:`exact` when ``fn`` names none: the closed forms of this module evaluate the
#: paper's integral or expression in mpmath (or sympy) on the left and its closed form on the right
EXACT_LABELS = ("mpmath/sympy: the paper's integral or expression (lhs)", "closed form (rhs)")


def exact(fn: Callable[[AuditContext], tuple], rtol: float = EXACT_RTOL):
    """recompute from fn -> (lhs by method A, rhs by method B, detail[, (label A, label B)]); passed if
    they agree to rtol.  The labels say where each side comes from (default :data:`EXACT_LABELS`)."""

    def recompute(ctx: AuditContext) -> Recomputed:
        with mpmath.workdps(ctx.mp_dps):
            out = fn(ctx)
        a, b, det = out[:3]
        la, lb = out[3] if len(out) > 3 else EXACT_LABELS
        a, b = float(a), float(b)
        err = abs(a - b) / max(1e-300, abs(b), 1e-12 if b == 0 else abs(b))
        if b == 0:
            err = abs(a)
        return Recomputed(value=a, methods={la: a, lb: b}, passed=bool(err <= rtol),
                          detail=f"{det} lhs = {a:.15g}, rhs = {b:.15g}, relative difference {err:.2g} (tolerance {rtol:g}).")

    return recompute


# ------------------------------------------------------------------ SM3, SM4, SM1 integrals
def frullani(ctx):
    v = mpmath.quad(lambda t: mpmath.log(1 + 1 / t ** 2) / 2, [-mpmath.inf, -1, 0, 1, mpmath.inf])
    return v, mpmath.pi, "mpmath tanh-sinh of (1/2)log(1+1/t^2) on R vs pi."


def frullani_tail(ctx):
    T = mpmath.mpf(10) ** 5
    tail = 2 * mpmath.quad(lambda t: mpmath.log(1 + 1 / t ** 2) / 2, [T, 10 * T, mpmath.inf])
    return T * tail, 1, "T * int_{|t|>T} (1/2)log(1+1/t^2) dt at T = 1e5 vs 1 (tail = 1/T + O(T^-3))."


def sm4_kernel(ctx):
    v = mpmath.quad(lambda t: t ** 2 / (1 + t ** 2) ** 2, [-mpmath.inf, 0, mpmath.inf])
    return v, mpmath.pi / 2, "int t^2/(1+t^2)^2 over R vs pi/2."


def sm4_tail(ctx):
    T = mpmath.mpf(10) ** 5
    tail = 2 * mpmath.quad(lambda t: t ** 2 / (1 + t ** 2) ** 2, [T, 10 * T, mpmath.inf])
    return T * tail, 2, "T * int_{|t|>T} t^2/(1+t^2)^2 dt at T = 1e5 vs 2 (tail = 2/T + O(T^-3))."


def sm4_antiderivative(ctx):
    t = sympy.Symbol("t", real=True)
    F = (sympy.log(1 + t ** 2) + 1 / (1 + t ** 2)) / 2
    d = sympy.simplify(sympy.diff(F, t) - t ** 3 / (1 + t ** 2) ** 2)
    return float(d == 0), 1.0, "sympy: d/dt (1/2)[log(1+t^2) + 1/(1+t^2)] - t^3/(1+t^2)^2 simplifies to 0:"


def sm1_I(which: str, deriv: bool = False):
    def fn(ctx):
        d, c = mpmath.mpf("0.3"), mpmath.mpf("0.05")
        if which == "I0":
            closed = lambda cc: (d - cc) * mpmath.log(d - cc) + (d + cc) * mpmath.log(d + cc) - 2 * d * mpmath.log(d)
            integ = lambda cc: mpmath.quad(lambda y: mpmath.log(abs(1 - cc / y)), [-d, 0, cc, d])
            want_d = 0
        else:
            closed = lambda cc: (d * d - cc * cc) / 2 * mpmath.log((d - cc) / (d + cc)) - cc * d
            integ = lambda cc: mpmath.quad(lambda y: y * mpmath.log(abs(1 - cc / y)), [-d, 0, cc, d])
            want_d = -2 * d
        if deriv:
            return mpmath.diff(closed, 0), want_d, f"d/dc of the closed form of {which} at c = 0 (delta = 0.3) vs {'0' if which == 'I0' else '-2 delta'}."
        return integ(c), closed(c), f"{which}(c) at delta = 0.3, c = 0.05: mpmath quadrature (split at 0 and c) vs the closed form."

    return fn


def arctan_integral(form: str):
    def fn(ctx):
        K, R, e = mpmath.mpf("-0.93"), mpmath.mpf("0.2"), mpmath.mpf("1e-3")
        if form == "linear":  # Appendix A / lem:persistence (b.1)
            integ = mpmath.quad(lambda s: K * s ** 2 / (K ** 2 * s ** 2 + e ** 2), [-R, 0, R])
            closed = (2 * R - 2 * e / abs(K) * mpmath.atan(abs(K) * R / e)) / K
        else:  # prop:uniform-bias-bound
            integ = mpmath.quad(lambda s: s ** 2 / (K ** 2 * s ** 2 + e ** 2), [-R, 0, R])
            closed = 2 * R / K ** 2 - 2 * e / abs(K) ** 3 * mpmath.atan(abs(K) * R / e)
        return integ, closed, "K = -0.93, R = 0.2, eps = 1e-3: mpmath quadrature vs closed form."

    return fn


def cauchy_parity(ctx):
    K, R, e = mpmath.mpf("-0.93"), mpmath.mpf("0.2"), mpmath.mpf("1e-3")
    v = mpmath.quad(lambda s: K * s / (K ** 2 * s ** 2 + e ** 2), [-R, 0, R])
    return v, 0, "int_{-R}^{R} Ks/(K^2 s^2 + eps^2) ds (K = -0.93, R = 0.2, eps = 1e-3) vs 0."


def delta_kernel(ctx):
    K, e = mpmath.mpf("-0.93"), mpmath.mpf("1e-3")
    v = mpmath.quad(lambda s: K ** 2 * s ** 2 / (K ** 2 * s ** 2 + e ** 2) ** 2, [-mpmath.inf, -e, 0, e, mpmath.inf])
    return v, mpmath.pi / (2 * e * abs(K)), "int_R K^2 s^2/(K^2 s^2 + eps^2)^2 ds vs pi/(2 eps |K|)."


def ck_consistency(ctx):
    r, rp, b, mu, k = sympy.symbols("rho rhop b mu K", positive=True)
    C1 = sympy.pi * (rp * b + r) / k ** 2
    CK = 2 * sympy.pi * (rp * b + r) / (mu * k ** 2)
    return float(sympy.simplify(CK - 2 * C1 / mu) == 0), 1.0, "sympy: C_K - 2 C_1/mu0 simplifies to 0:"
