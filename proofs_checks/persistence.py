"""lem:persistence-regularized-minimizer: K_eps* stays in N_delta, |K_eps* - K*| <= C_K eps, gap O(eps^2).

(a) dJ_eps/dK changes sign on N_delta for eps <= eps_1; (b.1) dJ_eps/dK(K*) = O(eps) with the near-region
coefficient C_1 = pi|f'(0)|/K*^2 (f = b rho), the far region O(eps^2); (b) C_K = 2 C_1/mu0; (c)
0 <= J_eps(K*) - J_eps(K_eps*) <= L0 C_K^2 eps^2/2.  Checked:

* exactly (sympy): the far-region identity, C_1 as a signed limit, the quadratic-remainder integral, and the
  printed quadratic bound (a finding: it drops a factor |K*|), the linear-term closed form;
* at 18-25 digits (mpmath, Richardson): dJ_eps/dK(K*)/eps, (K_eps* - K*)/eps, the gap/eps^2, the C_K bound;
* each displayed step in float64 on N_delta (numerics), against the paper's constants.

Example
-------
>>> check_persistence_far_region().passed
True
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start
import sympy as sp
from mpmath import mpf

import numerics
from proofs_checks.references import mp as mpr
from proofs_checks.basin import (BOUND_RTOL, DELTA, EPS_GRID, INTEGRAL_RTOL, POINT_RTOL, QUAD_ABS, Setup, k_eps_star,
                                 rho_dd, setup)
from proofs_checks.eps_limits import (ASYM_DPS, COEFF_RTOL, LIMIT_RTOL, NUM_ABS, NUM_EPS, Channel, channel, digits,
                                      eps_list, f_prime, fmt, keps_seq, kstar, over_eps, pers_seq, prediction_persistence, rel_err,
                                      richardson)
from proofs_checks.references.graded_gl import sym_integral
from proofs_checks.independent import second_method
from proofs_checks.mp_steps import budget as mp_budget
from proofs_checks.result import CheckResult
from proofs_checks.sweep import (bound_result, check_name, equality_result, sweep_error, sweep_ratio, worse_error,
                                 worse_ratio)
from proofs_checks.symbolic import (METHOD_LIMIT, METHOD_SIMPLIFY, R, Kneg, atan_term, b, both_signs, definite, eps,
                                    exact_check, is_identically_zero, make_result, s)

__all__ = [
    "check_persistence_far_region",
    "check_persistence_C1",
    "check_persistence_quadratic_integral",
    "check_persistence_quadratic_bound",
    "check_parity_linear_integral",
    "check_persistence_gradient",
    "check_persistence_k_shift",
    "check_persistence_ck_bound",
    "check_persistence_gap",
    "check_persistence_numerics",
    "check_persistence_sign_change",
    "check_persistence_far_identity",
    "check_persistence_linear_term",
    "check_persistence_quadratic_term",
    "check_persistence_ck",
    "check_persistence_gap_bound",
]


def check_persistence_far_region() -> CheckResult:
    """``rho b v/(v^2+eps^2) - rho b/v = -eps^2 rho b/(v (v^2+eps^2))`` (lem:persistence (b.1))."""
    r_, v = sp.Symbol("rho", positive=True), sp.Symbol("v", real=True, nonzero=True)
    lhs = r_ * b * v / (v**2 + eps**2) - r_ * b / v
    return exact_check("identity.persistence_far_region", "lem:persistence-regularized-minimizer (b.1) far region",
                       -eps**2 * r_ * b / (v * (v**2 + eps**2)), lhs)


def check_persistence_C1() -> CheckResult:
    """Exact O(eps) coefficient of ``dJ_eps/dK(K*)`` from the near region, compared with ``C_1 = pi|f'(0)|/K*^2``.

    For ``f(s) = a0 + a1 s + a2 s^2 + a3 s^3`` on ``[-R, R]``,
    ``int f(s) K s/(K^2 s^2+eps^2) ds - PV int f(s)/(K s) ds = c1 eps + O(eps^2)``.
    """
    K = Kneg
    a = sp.symbols("a0:4", real=True)
    near = sum(a[i] * definite(s**i * K * s / (K**2 * s**2 + eps**2), s, -R, R) for i in range(4))
    # PV at eps = 0: a0 term vanishes by symmetric cutoff, the others are regular
    pv = sum(a[i] * definite(s ** (i - 1) / K, s, -R, R) for i in range(1, 4))
    dev = sp.simplify(near - pv)
    c1 = sp.simplify(sp.limit(dev / eps, eps, 0, "+"))
    c2 = sp.limit((dev - c1 * eps) / eps**2, eps, 0, "+")
    signed_pred = -sp.pi * a[1] / (K * sp.Abs(K))
    ok_signed = is_identically_zero(c1 - signed_pred)
    mag_ok = is_identically_zero(sp.Abs(c1) - sp.pi * sp.Abs(a[1]) / K**2)
    detail = (
        f"exact near-region deviation = c1 eps + O(eps^2) with c1 = {c1} (= -pi f'(0)/(K|K|) = +pi f'(0)/K^2 for K<0), "
        f"eps^2 coefficient finite ({sp.simplify(c2)}). |c1| = pi|f'(0)|/K*^2 = C_1 as printed (correct as a magnitude). "
        "Signed consequence: (K*_eps - K*)/eps -> -c1/H = -pi f'(0)/(K*^2 H) with H = d2J/dK2(K*) (K*<0); "
        "|.| <= C_1/mu0 <= C_K/2, consistent with C_K = 2 C_1/mu0."
    )
    return make_result("identity.persistence_C1", "lem:persistence-regularized-minimizer (b.1), C_1 and C_K",
                   "C_1 = pi |f'(0)| / K*^2", f"c1 = {c1}", ok_signed and mag_ok, METHOD_LIMIT, detail)


def check_persistence_quadratic_integral() -> CheckResult:
    """``int_{-R}^{R} |s|^3/((K*)^2 s^2) ds = R^2/(K*)^2`` exactly (the integral as printed)."""
    K = Kneg
    val = 2 * definite(s**3 / (K**2 * s**2), s, 0, R)
    return exact_check("identity.persistence_quadratic_integral", "lem:persistence (b.1) quadratic remainder",
                       R**2 / K**2, val, detail_pass="the printed integral equals R^2/(K*)^2 exactly")


def check_persistence_quadratic_bound() -> CheckResult:
    """Is ``|int r(s) K s/(K^2 s^2+eps^2) ds| <= ||f''|| R^2 / (2 K^2)`` (as printed) valid?

    ``|r(s) K s| <= (||f''||/2)|K||s|^3``, so the valid bound is ``||f''|| R^2/(2|K|)``.
    Counterexample to the printed bound: ``r(s) = s^3`` (``||f''||_inf = 6R`` on [-R, R]) at eps = 0.
    """
    K = Kneg
    M = sp.Symbol("M", positive=True)
    # |r K s/(K^2 s^2 + eps^2)| <= (M/2)|K||s|^3/(K^2 s^2) (eps = 0 is the largest), integrated:
    correct_bound = 2 * definite((M / 2 * sp.Abs(K) * s**3 / (K**2 * s**2)), s, 0, R)
    printed_bound = M * R**2 / (2 * K**2)
    # counterexample: r(s) = s^3, ||f''|| = 6R; exact integral at eps = 0
    actual = definite(s**3 * K * s / (K**2 * s**2), s, -R, R)
    ratio = sp.simplify(sp.Abs(actual) / printed_bound.subs(M, 6 * R))
    passed = is_identically_zero(correct_bound - printed_bound)
    detail = (
        "" if passed else
        f"FINDING: the printed middle step drops the factor |K*| of the integrand K* s: the valid bound is "
        f"||f''|| R^2/(2|K*|) = {sp.simplify(correct_bound)} (printed ||f''|| R^2/(2 K*^2)). Explicit violation: "
        f"r(s) = s^3 gives |integral| / printed bound = {ratio} > 1 whenever |K*| > 9/2. Harmless for the O(eps) "
        "conclusion (any eps-uniform bound suffices)."
    )
    return make_result("identity.persistence_quadratic_bound", "lem:persistence-regularized-minimizer (b.1) quadratic remainder",
                   str(printed_bound), str(sp.simplify(correct_bound)), passed, METHOD_SIMPLIFY, detail)


def check_parity_linear_integral() -> CheckResult:
    """``int_{-R}^{R} K s^2/(K^2 s^2+eps^2) ds = (1/K)[2R - (2 eps/|K|) atan(|K|R/eps)]`` (App. A, (b.1))."""
    return both_signs(
        "identity.parity_linear_integral", "App. A linear term; lem:persistence-regularized-minimizer (b.1)",
        lambda K: ((2 * R - 2 * eps / sp.Abs(K) * atan_term(K)) / K,
                   definite(K * s**2 / (K**2 * s**2 + eps**2), s, -R, R)),
        "closed form holds for K > 0 and K < 0",
    )


def check_persistence_gradient(density: Channel) -> CheckResult:
    """dJ_eps/dK(K*)/eps -> -sgn(K*) pi f'(b*)/K*^2; the paper's C_1 = pi|f'(b*)|/K*^2 is its modulus (b.1)."""
    md, _, label = channel(density)
    lim, est = richardson(pers_seq(md))
    signed, c1 = prediction_persistence(md)
    with mpmath.workdps(ASYM_DPS):
        err = rel_err(abs(lim), c1)
        sign_err = rel_err(lim, signed)
    ks = kstar(md)
    return CheckResult(
        name=f"asymptotics.persistence_gradient[{label}]", ref="lem:persistence-regularized-minimizer (b.1), constant C_1",
        reference=fmt(c1), value=fmt(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="Richardson of mpmath dJ_eps/dK(K*)/eps", reason="6-level Richardson on 36-digit data", error_kind="rel",
        detail=f"|limit| vs C_1: {digits(err):.1f} digits; signed limit vs -sgn(K*) pi f'(b*)/K*^2 = {fmt(signed, 20)}: "
        f"rel err {sign_err:.2g}; f'(b*) = rho + b rho' = {fmt(f_prime(md, ks.b_sing), 12)}; estimate {fmt(est, 3)}",
    )


def check_persistence_k_shift(density: Channel) -> CheckResult:
    """(K_eps* - K*)/eps -> -limit/H (H = finite-part Hessian at K*)."""
    md, _, label = channel(density)
    ks = kstar(md)
    seq = over_eps([r.k_eps_star for r in keps_seq(md)], ks.k_star)
    lim, est = richardson(seq)
    pers, _ = richardson(pers_seq(md))
    with mpmath.workdps(ASYM_DPS):
        pred = -pers / ks.hessian
    err = rel_err(lim, pred)
    return CheckResult(
        name=f"asymptotics.persistence_k_shift[{label}]", ref="lem:persistence-regularized-minimizer (b.2)",
        reference=fmt(pred), value=fmt(lim), error=err, tolerance=COEFF_RTOL, passed=err <= COEFF_RTOL,
        method="mpmath: Richardson of (K_eps* - K*)/eps; K_eps* by the secant method to 41 digits", error_kind="rel",
        reason="K_eps* is a root to 41 digits; quotient by eps", detail=f"estimate {fmt(est, 3)}",
    )


def check_persistence_ck_bound(density: Channel) -> CheckResult:
    """|K_eps* - K*| <= C_K eps, C_K = 2 C_1/mu_0 (b): checked with mu_0 = H(K*), the largest admissible mu_0
    (mu_0 is an infimum over N_delta x [0, eps_0] containing (K*, 0)), i.e. the tightest C_K; and (c) with L_0 = H."""
    md, _, label = channel(density)
    ks = kstar(md)
    _, c1 = prediction_persistence(md)
    with mpmath.workdps(ASYM_DPS):
        ck = 2 * c1 / ks.hessian
        ratios = [abs(r.k_eps_star - ks.k_star) * e.denominator / e.numerator for r, e in zip(keps_seq(md), eps_list())]
        worst = max(ratios)
        gaps = []
        for r, e in zip(keps_seq(md), eps_list()):
            je = mpr.cost(md, ks.k_star, e, ASYM_DPS)
            gaps.append((je - r.j_eps_star) * (mpf(e.denominator) / e.numerator) ** 2)
        gap_bound = ks.hessian / 2 * ck**2
        ok = worst <= ck and max(gaps) <= gap_bound
    return CheckResult(
        name=f"asymptotics.persistence_ck_bound[{label}]", ref="lem:persistence-regularized-minimizer (b), (c)",
        reference=fmt(ck, 20), value=fmt(worst, 20), error=float(worst / ck), tolerance=1.0, passed=bool(ok),
        method="mpmath: max over eps_k of |K_eps*-K*|/eps against C_K with mu_0 = H; gap/eps^2 against L_0 C_K^2/2 with L_0 = H",
        error_kind="ratio", reason="a bound: ratio <= 1",
        detail=f"ratio |K_eps*-K*|/(C_K eps) = {float(worst / ck):.6f} (asymptotically 1/2); max gap/eps^2 = {fmt(max(gaps), 12)} "
        f"<= L_0 C_K^2/2 = {fmt(gap_bound, 12)}",
    )


def check_persistence_gap(density: Channel) -> CheckResult:
    """(J_eps(K*) - J_eps(K_eps*))/eps^2 -> limit^2/(2H) (lem:persistence (c): O(eps^2))."""
    md, _, label = channel(density)
    ks = kstar(md)
    seq = []
    for r, e in zip(keps_seq(md), eps_list()):
        je = mpr.cost(md, ks.k_star, e, ASYM_DPS + 5)
        with mpmath.workdps(ASYM_DPS + 5):
            seq.append((je - r.j_eps_star) * (mpf(e.denominator) / e.numerator) ** 2)
    lim, est = richardson(seq)
    pers, _ = richardson(pers_seq(md))
    with mpmath.workdps(ASYM_DPS):
        pred = pers**2 / (2 * ks.hessian)
    err = rel_err(lim, pred)
    return CheckResult(
        name=f"asymptotics.persistence_gap[{label}]", ref="lem:persistence-regularized-minimizer (c)",
        reference=fmt(pred), value=fmt(lim), error=err, tolerance=COEFF_RTOL, passed=err <= COEFF_RTOL,
        method="mpmath: Richardson of (J_eps(K*)-J_eps*)/eps^2", error_kind="rel",
        reason="a difference of two O(1) costs divided by eps^2 (~1e-10 .. 1e-13): ~28 of 41 digits survive",
        detail=f"estimate {fmt(est, 3)}",
    )


def check_persistence_numerics(density: Channel) -> CheckResult:
    """numerics.grad(rho, K*, eps)/eps vs the mpmath value at the same float K*, eps = NUM_EPS."""
    md, nd, label = channel(density)
    if nd is None:
        raise ValueError("check_persistence_numerics needs a numerics density")
    kf = float(kstar(md).k_star)
    val = numerics.grad(nd, kf, NUM_EPS) / NUM_EPS
    ref = float(mpr.grad(md, kf, NUM_EPS, 30)) / NUM_EPS
    err = abs(val - ref)
    tol = NUM_ABS / NUM_EPS
    return CheckResult(
        name=f"asymptotics.persistence_numerics[{label}]", ref="lem:persistence-regularized-minimizer (b.1)",
        reference=repr(ref), value=repr(val), error=err, tolerance=tol, passed=err <= tol,
        method="numerics.grad vs mpmath at float K*, eps = 1e-3", error_kind="abs",
        reason="a float64 gradient is good to 1e-14 absolute; the quotient by eps to 1e-14/eps",
    )


_PE = "lem:persistence-regularized-minimizer"


@second_method(mp_budget.persistence_sign_change)
def check_persistence_sign_change(density: str) -> CheckResult:
    """(a) dJ/dK(K*-delta) < 0 < dJ/dK(K*+delta), and sup_{N_delta}|dJ_eps/dK - dJ/dK| < 1/2 min(...) for eps <= eps1."""
    st = setup(density)
    gl = float(numerics.grad(st.rho, st.k_star - DELTA))
    gr = float(numerics.grad(st.rho, st.k_star + DELTA))
    half = 0.5 * min(-gl, gr)
    G0 = np.asarray(numerics.grad(st.rho, st.gains))
    sups = {e: float(np.max(np.abs(np.asarray(numerics.grad(st.rho, st.gains, e)) - G0))) for e in EPS_GRID}
    ok_eps = [e for e in EPS_GRID if sups[e] < half]
    return CheckResult(name=check_name("persistence_sign_change", density),
                       ref=f"{_PE} (a) proof: dJ/dK(K*-delta) < 0 < dJ/dK(K*+delta); sup|dJ_eps/dK - dJ/dK| < 1/2 min(-dJ/dK(K*-delta), dJ/dK(K*+delta))",
                       reference=half, value=sups[min(EPS_GRID)], error=sups[min(EPS_GRID)] / half if half > 0 else math.inf,
                       tolerance=1.0, passed=bool(gl < 0 < gr and min(EPS_GRID) in ok_eps),
                       method="numerics.grad (PV and eps > 0) on the N_delta grid", error_kind="ratio",
                       reason="existence of eps_1: the condition must hold at the smallest eps",
                       detail=f"dJ/dK(K*-delta) = {gl:.6g}, dJ/dK(K*+delta) = {gr:.6g}; sup diffs "
                       + ", ".join(f"{sups[e]:.3g} (eps={e:g})" for e in EPS_GRID) + f"; condition holds for eps in {ok_eps}")


def _f_pers(st: Setup, s: np.ndarray) -> np.ndarray:
    b = st.b_star + s
    return st.rho.pdf(b) * b


@second_method(mp_budget.persistence_far_identity)
def check_persistence_far_identity(density: str) -> CheckResult:
    """(b.1) far region: rho b v/(v^2+eps^2) - rho b/v = -eps^2 rho b/(v (v^2+eps^2)), |v| >= |K*| R, and the far part is O(eps^2)."""
    st = setup(density)
    K = st.k_star
    worst = None
    b = np.concatenate([np.linspace(st.rho.lo, st.b_star - st.R, 200), np.linspace(st.b_star + st.R, st.rho.hi, 200)])
    v = 1 + b * K
    ratios = []
    for eps in EPS_GRID:
        lhs = st.rho.pdf(b) * b * v / (v * v + eps * eps) - st.rho.pdf(b) * b / v
        rhs = -eps * eps * st.rho.pdf(b) * b / (v * (v * v + eps * eps))
        err = np.abs(lhs - rhs) / (np.abs(st.rho.pdf(b) * b / v) + 1e-300)
        i = int(np.argmax(err))
        worst = worse_error(worst, float(lhs[i]), float(rhs[i]), float(abs(st.rho.pdf(b[i]) * b[i] / v[i])), f"eps={eps:g}, b={b[i]:.4g}")
        far = 0.0
        for a_, c_ in ((st.rho.lo, st.b_star - st.R), (st.b_star + st.R, st.rho.hi)):
            far += scipy.integrate.quad(lambda x: float(-eps * eps * st.rho.pdf(np.array(x)) * x / ((1 + x * K) * ((1 + x * K) ** 2 + eps * eps))),
                                        a_, c_, epsabs=1e-16, epsrel=1e-12)[0]
        ratios.append(abs(far) / eps ** 2)
    bound = float(np.max(st.rho.pdf(b) * np.abs(b) / np.abs(v) ** 3)) * (st.rho.hi - st.rho.lo)
    ok_far = max(ratios) <= bound
    r = equality_result("persistence_far_identity", density, f"{_PE} (b.1) proof: far-region difference = -eps^2 rho b/((1+bK*)((1+bK*)^2+eps^2)) = O(eps^2)",
                        worst, POINT_RTOL * 1e3, "pointwise on 400 far-region points; far integral by scipy.integrate.quad",
                        "the left side subtracts two O(1) numbers whose difference is O(eps^2): relative to the terms, ~1e-13",
                        detail="|far part|/eps^2 = " + ", ".join(f"{x:.4g}" for x in ratios) + f" <= majorant (b_max-b_min) sup rho|b|/|v|^3 = {bound:.4g}: {ok_far}")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and ok_far)})


@second_method(mp_budget.persistence_linear_term)
def check_persistence_linear_term(density: str) -> CheckResult:
    """(b.1) f'(0) int_{-R}^R K* s^2/(K*^2 s^2 + eps^2) ds = f'(0)/K* [2R - (2 eps/|K*|) arctan(|K*| R/eps)]."""
    st = setup(density)
    K = st.k_star
    fp = float(st.rho.pdf(np.array(st.b_star)) + st.b_star * st.rho.dpdf(np.array(st.b_star)))

    def at(eps):
        q = fp * sym_integral(lambda s: K * s * s / (K * K * s * s + eps * eps), 0.0, st.R, eps / abs(K))
        closed = fp / K * (2 * st.R - 2 * eps / abs(K) * math.atan(abs(K) * st.R / eps))
        return q, closed, max(1.0, abs(closed)), f"eps={eps:g}"
    return equality_result("persistence_linear_term", density, f"{_PE} (b.1) proof: linear term f'(0) int K* s^2/(K*^2 s^2+eps^2) = f'(0)/K* [2R - 2eps/|K*| arctan(|K*|R/eps)]",
                           sweep_error(at, EPS_GRID), INTEGRAL_RTOL, "graded Gauss-Legendre vs the closed form", "smooth bounded integrand")


@second_method(mp_budget.persistence_quadratic_term)
def check_persistence_quadratic_term(density: str) -> CheckResult:
    """(b.1) |int r(s) K* s/(K*^2 s^2 + eps^2) ds| <= ||f''|| R^2/(2 K*^2) (as printed; the derivation gives ||f''|| R^2/(2|K*|))."""
    st = setup(density)
    K = st.k_star
    bI = np.linspace(st.rho.lo + 2e-3, st.rho.hi - 2e-3, 20001)
    f2 = float(np.max(np.abs(2 * st.rho.dpdf(bI) + bI * rho_dd(st.rho, bI))))  # f = b rho: f'' = 2 rho' + b rho''
    f0 = float(_f_pers(st, np.array(0.0)))
    d = 1e-5
    f1 = float((_f_pers(st, np.array(d)) - _f_pers(st, np.array(-d))) / (2 * d))
    printed = f2 * st.R ** 2 / (2 * K * K)
    derived = f2 * st.R ** 2 / (2 * abs(K))

    def at(eps):
        q = sym_integral(lambda s: (_f_pers(st, s) - f0 - s * f1) * K * s / (K * K * s * s + eps * eps), 0.0, st.R, eps / abs(K))
        return abs(q), printed + QUAD_ABS, f"eps={eps:g}"
    return bound_result("persistence_quadratic_term", density, f"{_PE} (b.1) proof: quadratic remainder <= ||f''|| R^2/(2 (K*)^2)",
                        sweep_ratio(at, EPS_GRID), "graded Gauss-Legendre of r(s) K* s/(K*^2 s^2+eps^2), r = f(s) - f(0) - s f'(0)",
                        detail=f"printed bound {printed:.4g}; the displayed integrand |r||K* s|/(K*^2 s^2) gives ||f''|| R^2/(2|K*|) = {derived:.4g} "
                        f"(the printed 1/K*^2 omits the factor |K*| of the numerator; it is the larger bound here since |K*| = {abs(K):.4g} < 1)")


def _c_k(st: Setup) -> tuple[float, float]:
    """(C_1, C_K) of (b): C_1 = pi |rho'(b*) b* + rho(b*)|/K*^2, C_K = 2 C_1/mu0."""
    c1 = math.pi * abs(float(st.rho.dpdf(np.array(st.b_star))) * st.b_star + float(st.rho.pdf(np.array(st.b_star)))) / st.k_star ** 2
    return c1, 2 * c1 / st.mu0


@second_method(mp_budget.persistence_ck)
def check_persistence_ck(density: str) -> CheckResult:
    """(b) |K_eps* - K*| <= C_K eps, C_K = 2 pi |rho'(b*) b* + rho(b*)|/(mu0 K*^2); (b.2) MVT quotient's Hessian >= mu0."""
    st = setup(density)
    c1, ck = _c_k(st)
    worst = None
    mvt = []
    for eps in EPS_GRID:
        ke, _ = k_eps_star(density, eps)
        worst = worse_ratio(worst, abs(ke - st.k_star), ck * eps, f"eps={eps:g}")
        if ke != st.k_star:
            hq = -float(numerics.grad(st.rho, st.k_star, eps)) / (ke - st.k_star)  # d2J_eps/dK2(xi_eps) by the MVT
            mvt.append(hq / st.mu0)
    ok_mvt = all(x >= 1 - BOUND_RTOL for x in mvt)
    r = bound_result("persistence_ck", density, f"{_PE} (b): |K_eps* - K*| <= C_K eps, C_K = 2 pi|rho'(b*) b* + rho(b*)|/(mu0 K*^2)", worst,
                     "K_eps* by Brent on numerics.grad; mu0 = numerics.local_constants(eps0=0.1)",
                     detail=f"C_1 = {c1:.6g}, C_K = {ck:.6g}; (b.2) MVT Hessian / mu0 = " + ", ".join(f"{x:.4g}" for x in mvt) + f" (>= 1: {ok_mvt})")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and ok_mvt)})


@second_method(mp_budget.persistence_gap_bound)
def check_persistence_gap_bound(density: str) -> CheckResult:
    """(c) 0 <= J_eps(K*) - J_eps(K_eps*) <= L0/2 (K_eps* - K*)^2 <= L0 C_K^2 eps^2/2."""
    st = setup(density)
    c1, ck = _c_k(st)
    worst = None
    neg = []
    for eps in EPS_GRID:
        ke, je = k_eps_star(density, eps)
        gap = float(numerics.cost(st.rho, st.k_star, eps)) - je
        if gap < -1e-15:
            neg.append(eps)
        worst = worse_ratio(worst, gap, st.L0 / 2 * (ke - st.k_star) ** 2 + 1e-16, f"eps={eps:g} (gap vs L0/2 (K_eps*-K*)^2)")
        worst = worse_ratio(worst, st.L0 / 2 * (ke - st.k_star) ** 2, st.L0 * ck ** 2 * eps ** 2 / 2, f"eps={eps:g} (vs L0 C_K^2 eps^2/2)")
    r = bound_result("persistence_gap_bound", density, f"{_PE} (c): 0 <= J_eps(K*) - J_eps(K_eps*) <= L0/2 (K_eps*-K*)^2 <= L0 C_K^2 eps^2/2",
                     worst, "numerics.cost at K* and K_eps*; L0 = max Hessian (numerics.local_constants)",
                     reason="a bound; the 1e-16 floor is the rounding of a difference of two O(1) costs",
                     detail=f"negative gaps at eps = {neg}" if neg else "gaps nonnegative")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and not neg)})
