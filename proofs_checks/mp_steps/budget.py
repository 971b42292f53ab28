"""mpmath / exact-rational second methods of the steps built on J_eps: the persistence steps (prop:persistence-minimizer),
thm:total-sample-complexity-pl-basin Steps 1, 2, 4, 5 and the gap bounds of prop:plug-and-solve-rate.

Each function takes a float64 check of :mod:`proofs_checks.persistence` or :mod:`proofs_checks.budgets.steps`
and its density, re-evaluates the step at the sweep's worst point with :mod:`~.refs` (mpmath J_eps,
dJ_eps/dK, K*; the float64 K_eps* certified as a root of the mpmath gradient) and attaches it; the
unrolled recursion of Step 4 is redone in exact rationals.  mu0, L0 are the setup's (numerics.local_constants,
certified by Arb on sm6.basin.*): the second method re-evaluates the step, not the constants.

Example
-------
>>> from proofs_checks.budgets.steps import check_budget_unroll
>>> r = check_budget_unroll("D2")
>>> r.passed, r.independent[0][0].startswith("exact rationals")
(True, True)
"""

from __future__ import annotations

from fractions import Fraction
from typing import Callable

import mpmath
import numpy as np
from mpmath import mpf

from proofs_checks.basin import DELTA, EPS_GRID, k_eps_star, setup
from proofs_checks.independent import attach, worst_where
from proofs_checks.mp_steps import core, refs
from proofs_checks.references import mp as mpr
from proofs_checks.result import CheckResult

__all__ = ["persistence_sign_change", "persistence_far_identity", "persistence_linear_term", "persistence_quadratic_term",
           "persistence_ck", "persistence_gap_bound", "budget_descent_lemma", "budget_projection", "budget_unroll",
           "budget_delta_init", "budget_regularization_bias", "pas_J_bound", "pas_mse"]


def _eps(w: dict, grid=EPS_GRID) -> float:
    return core.nearest(grid, w["eps"])


def _root_note(out: CheckResult, name: str, ke: float, e: float) -> CheckResult:
    if refs.is_root(name, ke, e):
        return out
    return attach(out, "mpmath: dJ_eps/dK at the float64 K_eps*", float(refs.grad(name, ke, e)), False, "K_eps* is not a root in mpmath")


def persistence_sign_change(r: CheckResult, name: str) -> CheckResult:
    import numerics  # locates the gain of the float64 sup only

    st = setup(name)
    e = min(EPS_GRID)
    gl, gr = refs.grad(name, st.k_star - DELTA, 0.0), refs.grad(name, st.k_star + DELTA, 0.0)
    d = np.abs(np.asarray(numerics.grad(st.rho, st.gains, e)) - np.asarray(numerics.grad(st.rho, st.gains)))
    K = float(st.gains[int(np.argmax(d))])
    sup = abs(refs.grad(name, K, e) - refs.grad(name, K, 0.0))
    ok = gl < 0 < gr and abs(float(sup) - float(r.value)) <= 1e-4 * abs(float(r.value)) + 1e-12
    return attach(r, "mp_reference.grad (mpmath, subtracted PV): signs at K* -+ delta and |J'_eps - J'| at the float64 sup's gain",
                  float(sup), bool(ok), f"mpmath J'(K*-delta) = {float(gl):.6g}, J'(K*+delta) = {float(gr):.6g}, sup diff {float(sup):.6g}")


def persistence_far_identity(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    st, rr = setup(name), core.rho(name)
    e = _eps(w)
    b_grid = np.concatenate([np.linspace(st.rho.lo, st.b_star - st.R, 200), np.linspace(st.b_star + st.R, st.rho.hi, 200)])
    with mpmath.workdps(core.DPS):
        b, k, e2 = mpf(core.nearest(b_grid, w["b"])), mpf(st.k_star), mpf(e) ** 2
        v = 1 + b * k
        lhs = rr.pdf(b) * b * v / (v * v + e2) - rr.pdf(b) * b / v
        rhs = -e2 * rr.pdf(b) * b / (v * (v * v + e2))
        return core.identity_result(r, "mpmath: both sides of the far-region identity at the worst (eps, b), 30 digits", lhs, rhs,
                                    abs(rr.pdf(b) * b / v), float(r.tolerance))


def persistence_linear_term(r: CheckResult, name: str) -> CheckResult:
    st, rr = setup(name), core.rho(name)
    e = _eps(worst_where(r))
    with mpmath.workdps(core.QUAD_DPS):
        k, R = mpf(st.k_star), mpf(st.R)
        q = core.h_prime(rr, -1 / k) * core.quad_split(lambda s: k * s * s / (k * k * s * s + mpf(e) ** 2), -R, R, 0, mpf(e) / abs(k))
    return core.identity_result(r, "mpmath: f'(0) int_{-R}^R K* s^2/(K*^2 s^2+eps^2) ds (tanh-sinh) vs the float64 closed form", r.reference, q,
                                max(1, abs(q)), float(r.tolerance))


def persistence_quadratic_term(r: CheckResult, name: str) -> CheckResult:
    st, rr = setup(name), core.rho(name)
    e = _eps(worst_where(r))
    with mpmath.workdps(core.QUAD_DPS):
        k, R, b0 = mpf(st.k_star), mpf(st.R), mpf(st.b_star)
        f0, f1 = core.h(rr, b0), core.h_prime(rr, b0)
        q = core.quad_split(lambda s: (core.h(rr, b0 + s) - f0 - s * f1) * k * s / (k * k * s * s + mpf(e) ** 2), -R, R, 0, mpf(e) / abs(k))
        f2 = core.sup_abs(lambda b: 2 * rr.dpdf(b) + b * rr.d2pdf(b), rr.lo, rr.hi, n=200)
        printed = f2 * R * R / (2 * k * k)
    ok = abs(q) <= printed * (1 + 1e-9) + 1e-11 or not r.passed
    return attach(r, "mpmath: |quadratic remainder| (tanh-sinh) <= ||f''|| R^2/(2 K*^2) (mpmath sup) at the worst eps",
                  float(abs(q) / (printed + mpf(10) ** -11)), bool(ok), "compared as a bound: the remainder is at rounding level on D1 (f'' = 0)")


def _c_k(name: str) -> mpf:
    rr, st = core.rho(name), setup(name)
    with mpmath.workdps(core.DPS):
        ks = refs.k_star(name)
        b = -1 / ks
        return 2 * mpmath.pi * abs(rr.dpdf(b) * b + rr.pdf(b)) / ks ** 2 / st.mu0


def persistence_ck(r: CheckResult, name: str) -> CheckResult:
    e = _eps(worst_where(r))
    ke, _ = k_eps_star(name, e)
    out = core.ratio_result(r, "mpmath: |K_eps* - K*| / (C_K eps), K* a Newton step on mp_reference.grad from the float K*, C_K in mpmath, at the worst eps", abs(mpf(ke) - refs.k_star(name)),
                            _c_k(name) * e, rtol=1e-6)
    return _root_note(out, name, ke, e)


def persistence_gap_bound(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    st = setup(name)
    e = _eps(w)
    ke, _ = k_eps_star(name, e)
    # the gap is O(L0 eps^2) ~ 1e-13 at eps = 1e-6 (the float64 difference carries ~1e-16 |J| of rounding): in mpmath it is
    # int_{K_eps*}^{K*} J_eps'(k) dk by 2-point Gauss-Legendre on the mpmath gradient (J_eps' is smooth and nearly linear on that
    # O(eps) segment: the rule's error is O(|K* - K_eps*|^5), far below the gap's O(|K* - K_eps*|^2))
    with mpmath.workdps(20):
        a, b = mpf(ke), mpf(st.k_star)
        x = 1 / mpmath.sqrt(3)
        gap = (b - a) / 2 * sum(mpr.grad(refs.density(name), (a + b) / 2 + (b - a) / 2 * xi, e, dps=refs.REF_DPS) for xi in (-x, x))
    j0 = refs.j_star(name)  # only the scale of the float64 rounding
    if "vs L0 C_K^2" in (r.detail or "").split(";")[0]:
        out = core.ratio_result(r, "mpmath: L0/2 (K_eps* - K*)^2 / (L0 C_K^2 eps^2/2), mp_reference K* and C_K, at the worst eps",
                                (mpf(ke) - refs.k_star(name)) ** 2, _c_k(name) ** 2 * mpf(e) ** 2, rtol=1e-5)
    else:
        rhs = st.L0 / 2 * (ke - st.k_star) ** 2 + 1e-16
        rounding = 4.5e-16 * float(abs(j0)) / rhs  # the float64 ratio's own uncertainty
        out = core.ratio_result(r, "mpmath: (J_eps(K*) - J_eps(K_eps*)) = int J_eps' (Gauss-Legendre on mp_reference.grad) / (L0/2 (K_eps*-K*)^2) at the worst eps", gap,
                                rhs, rtol=1e-4 + rounding, note=f"float64 rounding of the gap: {rounding:.2g} of the ratio")
    ok = gap >= -1e-15 or not r.passed
    return _root_note(out if ok else attach(out, "mpmath: the gap J_eps(K*) - J_eps*", float(gap), False, "negative in mpmath"), name, ke, e)


def budget_descent_lemma(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    st = setup(name)
    grid = np.linspace(st.k_star - DELTA, st.k_star + DELTA, 15)
    K, K2, e = core.nearest(grid, w["K"]), core.nearest(grid, w["K'"]), core.nearest((0.0, *EPS_GRID), w["eps"])
    J, J2, G = refs.cost(name, K, e), refs.cost(name, K2, e), refs.grad(name, K, e)
    d = mpf(K2) - mpf(K)
    return core.ratio_result(r, "mpmath: (J_eps(K') - J_eps(K)) / (J_eps'(K)(K'-K) + L0/2 (K'-K)^2) (mp_reference) at the worst (K, K', eps)",
                             J2 - J, G * d + st.L0 / 2 * d * d + 1e-14, rtol=1e-5)


def budget_projection(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    st = setup(name)
    e = _eps(w)
    a, b = st.k_star - DELTA, st.k_star + DELTA
    if "K~" in w:
        out = np.concatenate([np.linspace(a - 0.3, a, 13)[:-1], np.linspace(b, min(b + 0.3, -1.0 / st.rho.hi * 0.999), 13)[1:]])
        Kt = core.nearest(out, w["K~"])
        Jp, Jo = refs.cost(name, float(np.clip(Kt, a, b)), e), refs.cost(name, Kt, e)
        return core.ratio_result(r, "mpmath: J_eps(Pi K~) / J_eps(K~) (mp_reference.cost, both negative) at the worst (K~, eps)", Jp, Jo, rtol=1e-6)
    K = core.nearest(np.linspace(a, b, 9), w["K"])
    g = core.nearest(np.linspace(-3 * st.L0 * DELTA, 3 * st.L0 * DELTA, 13), w["g"])
    Kn = float(np.clip(K - g / st.L0, a, b))
    J, Jn, G = refs.cost(name, K, e), refs.cost(name, Kn, e), refs.grad(name, K, e)
    return core.ratio_result(r, "mpmath: eq. (projected-descent) sides (+1) with mp_reference J_eps, J_eps' at the worst (K, g, eps)",
                             Jn - J + 1, -G * g / st.L0 + g * g / (2 * st.L0) + 1 + 1e-14, rtol=1e-9)


def budget_unroll(r: CheckResult, name: str) -> CheckResult:
    """Step 4 in exact rationals: a_n = gamma a_(n-1) + c from a_0 = L0 delta^2/2, against gamma^n a_0 + c L0/mu0."""
    st = setup(name)
    mu0, L0 = Fraction(st.mu0), Fraction(st.L0)
    gamma = 1 - mu0 / L0
    worst = Fraction(0)
    for c in (Fraction(1, 10 ** 6), Fraction(1, 10 ** 3), Fraction(1, 10)):
        a0 = L0 * Fraction(DELTA) ** 2 / 2
        # a_n = gamma^n a0 + c (1 - gamma^n)/(1 - gamma) exactly; the ratio a_n / (gamma^n a0 + c/(1 - gamma)) increases with n
        # (the numerator's deficit c gamma^n/(1 - gamma) shrinks), so its sup over n <= 199 is at n = 199
        gn = gamma ** 199
        worst = max(worst, (gn * a0 + c * (1 - gn) / (1 - gamma)) / (gn * a0 + c * L0 / mu0))
    ok = abs(float(worst) - float(r.error)) <= 1e-9 and (worst <= 1 or not r.passed)
    return attach(r, "exact rationals: max_n a_n / (gamma^n Delta_init + c L0/mu0), a_n of the recursion in closed form", float(worst), bool(ok),
                  f"exact worst ratio {float(worst):.15g} (mu0, L0 and delta at their binary values; c = 1e-6, 1e-3, 1e-1 exactly)")


def budget_delta_init(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    st = setup(name)
    e = _eps(w)
    K0 = core.nearest((st.k_star - DELTA, st.k_star + DELTA), w["K0"])
    ke, _ = k_eps_star(name, e)
    out = core.ratio_result(r, "mpmath: (J_eps(K0) - J_eps(K_eps*)) / (L0 delta^2/2) (mp_reference.cost) at the worst (K0, eps)",
                            refs.cost(name, K0, e) - refs.cost(name, ke, e), st.L0 * DELTA ** 2 / 2, rtol=1e-6)
    return _root_note(out, name, ke, e)


def budget_regularization_bias(r: CheckResult, name: str, cb_bar: Callable[..., float]) -> CheckResult:
    """``cb_bar(setup)``: the float64 side's C_b_bar, which fixes the eps of each eta (eps = eta/(4 C_b_bar))."""
    w = worst_where(r)
    eta = core.nearest((1e-1, 1e-2, 1e-3), w["eta"])
    st = setup(name)
    e = eta / (4 * cb_bar(st))
    ke, _ = k_eps_star(name, e)
    out = core.ratio_result(r, "mpmath: |J_eps(K_eps*) - J*| / (eta/4), mp_reference J_eps and J* at the worst eta",
                            abs(refs.cost(name, ke, e) - refs.j_star(name)), mpf(eta) / 4, rtol=1e-6)
    return _root_note(out, name, ke, e)


def pas_J_bound(r: CheckResult, name: str, pas: Callable[..., tuple]) -> CheckResult:
    """eq. (plug-and-solve-J) at the worst n1: the gap J(K_hat) - J* by mp_reference.cost (K_hat, F(K*, rho_hat) of the float64
    run ``pas(name, n1, seed)``)."""
    w = worst_where(r)
    if "n1" not in w:
        return attach(r, "mpmath: no n1 in the event", 0.0, True, "nothing to re-evaluate")
    st = setup(name)
    kh, F0, *_ = pas(name, int(w["n1"]), 0)
    gap = refs.cost(name, kh, 0.0) - refs.cost(name, st.k_star, 0.0)
    if "Taylor" in (r.detail or "").split(";")[0]:
        rhs = st.L0 / 2 * (kh - st.k_star) ** 2 + 1e-16
    else:
        rhs = st.L0 / (2 * st.mu0 ** 2 / 4) * F0 ** 2
    return core.ratio_result(r, "mpmath: (J(K_hat) - J*) (mp_reference.cost, PV) over the step's bound at the worst n1", gap, rhs, rtol=1e-5)


def pas_mse(r: CheckResult, name: str, pas: Callable[..., tuple], seeds: int) -> CheckResult:
    """eq. (plug-and-solve-MSE) at the worst n1: the mean gap over the ``seeds`` seeded KDEs (``pas(name, n1, seed)``) by mp_reference.cost."""
    w = worst_where(r)
    if "n1" not in w:
        return attach(r, "mpmath: no seed in the event", 0.0, True, "nothing to re-evaluate")
    st = setup(name)
    ok_runs = [x for x in (pas(name, int(w["n1"]), sd) for sd in range(seeds)) if x[5] and not np.isnan(x[0])]
    j0 = refs.cost(name, st.k_star, 0.0)
    mg = sum(refs.cost(name, x[0], 0.0) - j0 for x in ok_runs) / len(ok_runs)
    mf = float(np.mean([x[1] ** 2 for x in ok_runs]))
    return core.ratio_result(r, "mpmath: mean (J(K_hat) - J*) (mp_reference.cost) / (2 L0/mu0^2 mean F^2) at the worst n1", mg,
                             2 * st.L0 / st.mu0 ** 2 * mf, rtol=1e-5)
