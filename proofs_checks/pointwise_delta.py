"""lem:parity-weight-discrepancy and lem:pointwise-bound-delta: |Delta(b_s + s)| <= C_Delta nu' |s|.

Delta = w_rho_hat - w_rho, w_rho(b) = rho(b)/(rho(b) + rho(b_bar)), is odd under b -> b_bar = 2 b_s - b;
its numerator N = f(b) rho(b_bar) - f(b_bar) rho(b) (f = rho_hat - rho) vanishes at b_s, |N'| <= 2 nu' ||rho||
+ 2 nu ||rho'|| <= 2 (||rho|| + ||rho'||) nu' (nu <= nu'), the denominator is >= 2 rho_min^2 on the event
nu <= rho_min/4, whence C_Delta = (||rho||_I + ||rho'||_I)/rho_min^2 (:func:`delta_constant`).  Checked
exactly (sympy, arbitrary rho, rho_hat) and with seeded KDEs on S_K(R) (:mod:`proofs_checks.kde_cases`).

Example
-------
>>> check_delta_oddness().passed
True
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np
import sympy as sp

from numerics.estimators import weight_discrepancy
from proofs_checks.basin import N1_GRID, POINT_RTOL, Setup, setup, zone
from proofs_checks.kde_cases import NO_EVENT, KdeCase, event_cases, event_note, kde_case, nu_at, sk_points, skipped
from proofs_checks.independent import second_method
from proofs_checks.mp_steps import kde_steps as mp_kde
from proofs_checks.result import CheckResult
from proofs_checks.sweep import bound_result, check_name, equality_result, sweep_error, sweep_ratio, worse_ratio
from proofs_checks.symbolic import METHOD_SIMPLIFY, b, delta_expr, is_identically_zero, make_result, rho, rho_hat, y

__all__ = [
    "check_delta_oddness",
    "check_delta_numerator_derivative",
    "check_kde_event",
    "check_delta_numerator",
    "check_delta_rho_hat_min",
    "check_delta_rho_hat_min_literal",
    "check_delta_nprime_bound",
    "check_delta_nprime_merged",
    "check_delta_denominator",
    "check_delta_conclusion",
    "delta_constant",
]


def check_delta_oddness() -> CheckResult:
    """lem:parity-weight-discrepancy: ``Delta(2 b_s - b) = -Delta(b)`` and its numerator identity."""
    bs = sp.Symbol("b_s", real=True)
    bbar = 2 * bs - b
    e_odd = delta_expr(bbar, 2 * bs - bbar) + delta_expr(b, bbar)
    num_lhs = rho_hat(b) * (rho(b) + rho(bbar)) - rho(b) * (rho_hat(b) + rho_hat(bbar))
    num_rhs = rho_hat(b) * rho(bbar) - rho(b) * rho_hat(bbar)
    ok = is_identically_zero(e_odd) and is_identically_zero(num_lhs - num_rhs)
    return make_result("identity.delta_oddness", "lem:parity-weight-discrepancy",
                   "Delta(bbar) + Delta(b) = 0; numerator = rho_hat(b) rho(bbar) - rho(b) rho_hat(bbar)",
                   f"residuals {sp.simplify(e_odd)}, {sp.simplify(num_lhs - num_rhs)}", ok, METHOD_SIMPLIFY,
                   "exact oddness for arbitrary rho, rho_hat")


def check_delta_numerator_derivative() -> CheckResult:
    """lem:pointwise-bound-delta: ``N'(b)`` of ``N = f(b) rho(bbar) - f(bbar) rho(b)``, ``bbar = 2b_s - b``."""
    bs = sp.Symbol("b_s", real=True)
    f = sp.Function("f")
    bbar = 2 * bs - b
    N = f(b) * rho(bbar) - f(bbar) * rho(b)
    fp = lambda x: sp.Subs(sp.Derivative(f(y), y), y, x).doit()  # noqa: E731
    rp = lambda x: sp.Subs(sp.Derivative(rho(y), y), y, x).doit()  # noqa: E731
    printed = fp(b) * rho(bbar) - f(b) * rp(bbar) + fp(bbar) * rho(b) - f(bbar) * rp(b)
    e = sp.diff(N, b).doit() - printed
    ok = is_identically_zero(e) and is_identically_zero(N.subs(b, bs))
    return make_result("identity.delta_numerator_derivative", "lem:pointwise-bound-delta proof",
                   "N' = f'(b)rho(bbar) - f(b)rho'(bbar) + f'(bbar)rho(b) - f(bbar)rho'(b); N(b_s) = 0",
                   f"residual {sp.simplify(e)}", ok, METHOD_SIMPLIFY, "")


_D = "lem:pointwise-bound-delta"


@second_method(mp_kde.kde_event)
def check_kde_event(density: str) -> CheckResult:
    """The event hypotheses of lem:pointwise-bound-delta: nu <= rho_min/4 and nu <= nu' (at the largest n1)."""
    st = setup(density)
    big = kde_case(density, max(N1_GRID))
    lit = st.rho_min_literal
    return CheckResult(name=check_name("kde_event", density), ref=f"{_D} (hypotheses): event nu_n1 <= rho_min/4 and nu_n1 <= nu'_n1 (n1 >= n0)",
                       reference=st.rho_min_I / 4, value=big.nu, error=big.nu / (st.rho_min_I / 4), tolerance=1.0, passed=bool(big.event),
                       method="numerics.kde.sup_errors on I (8001 points), biweight KDE with Algorithm 2's bandwidth, seeded",
                       reason="the event must hold for n1 large (here n1 = 1e5)", error_kind="ratio",
                       detail=event_note(density) + f"; literal inf_N_delta rho_min(K) (over |s| <= delta_K) = {lit:.3g}"
                       + (" -> event nu <= 0 is empty with the paper's rho_min" if lit == 0 else ""))


@second_method(mp_kde.delta_numerator)
def check_delta_numerator(density: str) -> CheckResult:
    """N(b) = rho_hat(b) rho(b_bar) - rho_hat(b_bar) rho(b) = f(b) rho(b_bar) - f(b_bar) rho(b), f = rho_hat - rho; N(b_s) = 0."""
    st = setup(density)

    def at(c, K):
        b, s = sk_points(st, float(K))
        bb = -2.0 / float(K) - b
        rh, rhb, r, rb = c.est.pdf(b), c.est.pdf(bb), st.rho.pdf(b), st.rho.pdf(bb)
        lhs = rh * rb - rhb * r
        rhs = (rh - r) * rb - (rhb - rb) * r
        scale = np.abs(rh * rb) + np.abs(rhb * r)
        i = int(np.argmax(np.abs(lhs - rhs) / scale))
        return float(lhs[i]), float(rhs[i]), float(scale[i]), f"n1={c.n1}, K={float(K):.6g}, s={s[i]:.4g}"
    return equality_result("delta_numerator", density, f"{_D} (proof): N(b) = rho_hat(b) rho(b_bar) - rho_hat(b_bar) rho(b) = f(b) rho(b_bar) - f(b_bar) rho(b)",
                           sweep_error(at, [kde_case(density, n1) for n1 in N1_GRID], st.gains), POINT_RTOL,
                           "pointwise on S_K(R), the KDE of each n1", "a difference of O(1) products")


@second_method(mp_kde.delta_rho_hat_min)
def check_delta_rho_hat_min(density: str) -> CheckResult:
    """On the event nu <= rho_min/4: rho_hat_min(K) >= rho_min(K)/2 (minima of the half sums over S_K(R) ⊂ I)."""
    st = setup(density)

    def at(c, K):
        b, s = sk_points(st, float(K))
        bb = -2.0 / float(K) - b
        hat = float(np.min(0.5 * (c.est.pdf(b) + c.est.pdf(bb))))
        true = float(np.min(0.5 * (st.rho.pdf(b) + st.rho.pdf(bb))))
        return true / 2, hat, f"n1={c.n1}, K={float(K):.6g}"
    return bound_result("delta_rho_hat_min", density, f"{_D}: on nu <= rho_min/4, rho_hat_min(K) >= rho_min(K)/2 > 0",
                        sweep_ratio(at, event_cases(density), st.gains, empty=NO_EVENT), "half sums of the KDE on S_K(R)",
                        detail=skipped(density) + "; reported as rho_min/2 (value) vs rho_hat_min (reference)")


@second_method(mp_kde.delta_rho_hat_min_literal)
def check_delta_rho_hat_min_literal(density: str) -> CheckResult:
    """The same with the paper's literal rho_min(K) = min over |s| <= delta_K (reaching outside I, where nu says nothing)."""
    st = setup(density)

    def at(c, K):
        bs, dk, _, _ = zone(st, float(K))
        s = np.linspace(-dk, dk, 801)
        b, bb = np.clip(bs + s, st.rho.lo, st.rho.hi), np.clip(bs - s, st.rho.lo, st.rho.hi)
        hat = float(np.min(0.5 * (c.est.pdf(b) + c.est.pdf(bb))))
        true = float(np.min(0.5 * (st.rho.pdf(b) + st.rho.pdf(bb))))
        return true / 2, hat, f"n1={c.n1}, K={float(K):.6g}"
    return bound_result("delta_rho_hat_min_literal", density,
                        f"{_D}: rho_hat_min(K) >= rho_min(K)/2 with rho_min(K) over |s| <= delta_K (prop:unbiased-variance-psi-tilde(c))",
                        sweep_ratio(at, event_cases(density), st.gains, empty=NO_EVENT),
                        "half sums of the KDE on S_K(delta_K) (clipped to the support)",
                        detail=skipped(density) + "; S_K(delta_K) reaches the support edge, outside I where the KDE's boundary bias "
                        "is not controlled by nu")


def _N_parts(c: KdeCase, st: Setup, K: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    """(s, N(b_s+s), N'(b_s+s)) on S_K(R) and nu, nu' raised to these points."""
    b, s = sk_points(st, K, 401)
    bb = -2.0 / K - b
    f, fb = c.est.pdf(b) - st.rho.pdf(b), c.est.pdf(bb) - st.rho.pdf(bb)
    fp, fbp = c.est.dpdf(b) - st.rho.dpdf(b), c.est.dpdf(bb) - st.rho.dpdf(bb)
    N = f * st.rho.pdf(bb) - fb * st.rho.pdf(b)
    Np = fp * st.rho.pdf(bb) - f * st.rho.dpdf(bb) + fbp * st.rho.pdf(b) - fb * st.rho.dpdf(b)
    nu, nup = nu_at(c, st, np.concatenate([b, bb]))
    return s, N, Np, nu, nup


@second_method(mp_kde.delta_nprime_bound)
def check_delta_nprime_bound(density: str) -> CheckResult:
    """|N'(xi)| <= 2 nu' ||rho||_I + 2 nu ||rho'||_I (and |N(b_s+s)/s| <= sup|N'|: the mean value step)."""
    st = setup(density)
    worst = None
    mvt = None
    for c in event_cases(density):
        for K in st.gains:
            s, N, Np, nu, nup = _N_parts(c, st, float(K))
            bound = 2 * nup * st.rho_inf_I + 2 * nu * st.drho_inf_I
            worst = worse_ratio(worst, float(np.max(np.abs(Np))), bound, f"n1={c.n1}, K={float(K):.6g}")
            nz = s != 0
            mvt = worse_ratio(mvt, float(np.max(np.abs(N[nz] / s[nz]))), float(np.max(np.abs(Np))) * (1 + 1e-3), f"n1={c.n1}, K={float(K):.6g}")
    r = bound_result("delta_nprime_bound", density, f"{_D} (proof): |N'(xi)| <= 2 nu' ||rho|| + 2 nu ||rho'||", worst or NO_EVENT,
                     "N' = f' rho_bar - f rho_bar' + f_bar' rho - f_bar rho' on 401 points of S_K(R)",
                     detail=skipped(density) + (f"; MVT |N(b_s+s)/s| <= (1 + 1e-3) max|N'| (401-point grid max, a lower bound of the sup): worst ratio {mvt[0] / mvt[1]:.4g}" if mvt else ""))
    ok = r.passed and (mvt is None or mvt[0] <= mvt[1])
    return CheckResult(**{**r.as_dict(), "passed": bool(ok)})


@second_method(mp_kde.delta_nprime_merged)
def check_delta_nprime_merged(density: str) -> CheckResult:
    """For nu <= nu': 2 nu' ||rho|| + 2 nu ||rho'|| <= 2 (||rho|| + ||rho'||) nu'."""
    st = setup(density)

    def at(n1):
        c = kde_case(density, n1)
        if not c.event_nu_le_nup:
            return None
        return 2 * c.nu_prime * st.rho_inf_I + 2 * c.nu * st.drho_inf_I, 2 * (st.rho_inf_I + st.drho_inf_I) * c.nu_prime, f"n1={n1}"
    return bound_result("delta_nprime_merged", density, f"{_D} (proof): nu <= nu' gives 2 nu' ||rho|| + 2 nu ||rho'|| <= 2(||rho|| + ||rho'||) nu'",
                        sweep_ratio(at, N1_GRID, empty=(0.0, 1.0, "nu > nu' at every n1")), "measured nu, nu' (sup_errors)",
                        detail=event_note(density))


@second_method(mp_kde.delta_denominator)
def check_delta_denominator(density: str) -> CheckResult:
    """D(b) = [rho_hat(b) + rho_hat(b_bar)][rho(b) + rho(b_bar)] >= 4 rho_hat_min rho_min >= 2 rho_min^2."""
    st = setup(density)

    def at(c, K):
        b, s = sk_points(st, float(K), 401)
        bb = -2.0 / float(K) - b
        D = (c.est.pdf(b) + c.est.pdf(bb)) * (st.rho.pdf(b) + st.rho.pdf(bb))
        hat_min = float(np.min(0.5 * (c.est.pdf(b) + c.est.pdf(bb))))
        return [(4 * hat_min * st.rho_min_I, float(np.min(D)), f"n1={c.n1}, K={float(K):.6g} (4 rho_hat_min rho_min vs min D)"),
                (2 * st.rho_min_I ** 2, 4 * hat_min * st.rho_min_I, f"n1={c.n1}, K={float(K):.6g} (2 rho_min^2 vs 4 rho_hat_min rho_min)")]
    return bound_result("delta_denominator", density, f"{_D} (proof): D(b) >= 4 rho_hat_min(K) rho_min(K) >= 2 rho_min(K)^2",
                        sweep_ratio(at, event_cases(density), st.gains, empty=NO_EVENT), "KDE on S_K(R)",
                        detail=skipped(density) + f"; rho_min = min_I rho = {st.rho_min_I:.4g}")


def delta_constant(st: Setup, rho_min: Optional[float] = None) -> float:
    """C_Delta = (||rho||_I + ||rho'||_I)/rho_min^2 of lem:pointwise-bound-delta (rho_min = min_I rho by default; inf if 0)."""
    rm = st.rho_min_I if rho_min is None else rho_min
    return math.inf if rm == 0 else (st.rho_inf_I + st.drho_inf_I) / rm ** 2


@second_method(mp_kde.delta_conclusion)
def check_delta_conclusion(density: str, C_Delta: Optional[float] = None) -> CheckResult:
    """|Delta(b_s + s)| <= C_Delta nu' |s| for |s| <= R, C_Delta = (||rho||_I + ||rho'||_I)/rho_min^2."""
    st = setup(density)
    cd = delta_constant(st) if C_Delta is None else C_Delta

    def at(c, K):
        b, s = sk_points(st, float(K), 401)
        bb = -2.0 / float(K) - b
        nu, nup = nu_at(c, st, np.concatenate([b, bb]))
        d = np.abs(weight_discrepancy(b, float(K), st.rho, c.est.pdf))
        rhs = cd * nup * np.abs(s)
        nz = s != 0
        i = int(np.argmax(d[nz] / rhs[nz]))
        return float(d[nz][i]), float(rhs[nz][i]), f"n1={c.n1}, K={float(K):.6g}, s={s[nz][i]:.4g}"
    return bound_result("delta_conclusion", density, f"{_D}: |Delta(b_sing(K)+s)| <= C_Delta nu' |s|, |s| <= R",
                        sweep_ratio(at, event_cases(density), st.gains, empty=NO_EVENT), "numerics.weight_discrepancy with the KDE on S_K(R)",
                        detail=skipped(density) + f"; C_Delta = {cd:.6g} (rho_min = min_I rho); with the literal rho_min "
                        f"(inf_N_delta rho_min(K) = {st.rho_min_literal:.3g}) C_Delta = {delta_constant(st, st.rho_min_literal):.6g}")
