"""prop:plug-and-solve-rate and rem:supnorm-suboptimal: solve F(K, rho_hat) = 0, K_hat - K* = O(n1^(-s/(2s+1))).

eq. (plug-and-solve-ift) K_hat - K* = -(F(K*, rho_hat) - F(K*, rho))/dF/dK(xi, rho_hat) with |dF/dK| >= mu0/2;
eq. (plug-and-solve-J) J(K_hat) - J* <= L0/(2 mu0^2/4) |F(K*, rho_hat)|^2; eq. (plug-and-solve-MSE).  Checked:
the exponent balance h^(2s) ~ 1/(n1 h) (sympy), the functional variance (a finding: Var[F] = Theta(1/(n1 h)),
not O(1/n1); sympy closed form of the kernel's Hilbert transform + mpmath Plancherel constant), and each
step with seeded KDEs (numerics.plugin_pv_gradient, plugin_pv_hessian).

Example
-------
>>> check_supnorm_remark().passed
True
"""

from __future__ import annotations

import math
from functools import lru_cache

import mpmath
import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start
import sympy as sp

import numerics
from numerics.kde import sup_errors
from numerics.algorithms import plugin_pv_gradient, plugin_pv_hessian
from proofs_checks.basin import DELTA, N1_GRID, setup
from proofs_checks.exponent_algebra import METHOD_EXP, k, s, x
from proofs_checks.kde_cases import NO_EVENT, kde_case, seeded_kde, skipped
from proofs_checks.independent import second_method
from proofs_checks.mp_steps import budget as mp_budget
from proofs_checks.mp_steps import plugin_pv as mp_pv
from proofs_checks.result import CheckResult
from proofs_checks.sweep import bound_result, sweep_ratio
from proofs_checks.symbolic import MPMATH_DPS, MPMATH_RTOL, exact_check, is_identically_zero, make_result, u, verified_antiderivative

__all__ = [
    "SERIES_TERMS",
    "check_plug_and_solve_functional_variance",
    "check_plug_and_solve_rates",
    "check_supnorm_remark",
    "PAS_SEEDS",
    "check_pas_ift",
    "check_pas_derivative_floor",
    "check_pas_J_bound",
    "check_pas_mse",
]


# Terms of the moment series of the kernel's Hilbert transform used for |z| >= 2:
# the k-th term is <= 2^-k, so 60 terms give ~1e-18, below MPMATH_RTOL.
SERIES_TERMS = 60


def check_plug_and_solve_functional_variance() -> CheckResult:
    """prop:plug-and-solve-rate, '(Variance) Var[F(K*, rho_hat)] = O(1/n1)' with a bounded phi_{K*,h}.

    For ``w(b) = b/(1+bK)`` and a kernel ``kappa`` on [-1, 1]:
    ``phi_h(B) = PV int w(B + h u) kappa(u) du = 1/K + (b_s/(K h)) H((B - b_s)/h)``,
    ``H(z) = PV int kappa(u)/(z+u) du``.  By Plancherel ``int H^2 = pi^2 ||kappa||_2^2``, so
    ``h E[phi_h(B)^2] -> pi^2 ||kappa||^2 rho(b_s) b_s^2/K^2 > 0``: ``phi_h`` is unbounded as
    ``h -> 0`` and ``Var[F] = Var[phi_h]/n1 = Theta(1/(n1 h))``.  Checked for the C^1 biweight
    kernel ``(15/16)(1-u^2)^2``: sympy closed form of H (verified antiderivative), mpmath for
    ``int_R H^2``.
    """
    z = sp.Symbol("z", real=True)
    kappa = sp.Rational(15, 16) * (1 - u**2) ** 2
    # kappa(u)/(z+u) = q(u) + kappa(-z)/(z+u); PV of the second part gives kappa(-z) log|(z+1)/(z-1)|
    q, r_ = sp.div(sp.Poly(kappa, u), sp.Poly(u + z, u))
    Q = verified_antiderivative(q.as_expr(), u)
    H = sp.expand(Q.subs(u, 1) - Q.subs(u, -1)) + r_.as_expr() * sp.log(sp.Abs((z + 1) / (z - 1)))
    # check the decomposition (polynomial division) exactly
    e_div = sp.simplify(q.as_expr() + r_.as_expr() / (z + u) - kappa / (z + u))
    H_f = sp.lambdify(z, H, "mpmath")
    # |z| > 2: the closed form cancels catastrophically; use the moment series
    # H(z) = sum_k (-1)^k m_k z^(-k-1) (m_k = int u^k kappa), which converges like 2^-k there.
    moments = [sp.integrate(u**k * kappa, (u, -1, 1)) for k in range(SERIES_TERMS)]
    with mpmath.workdps(MPMATH_DPS):
        mom = [mpmath.mpf(sp.Rational(m_).p) / sp.Rational(m_).q for m_ in moments]
        H_far = lambda x: mpmath.fsum((-1) ** k * mom[k] * x ** (-k - 1) for k in range(SERIES_TERMS))  # noqa: E731
        norm_H = (mpmath.quad(lambda x: H_f(x) ** 2, [-2, -1, 0, 1, 2])
                  + 2 * mpmath.quad(lambda x: H_far(x) ** 2, [2, mpmath.inf]))
        kappa_sq = mpmath.mpf(sp.Rational(sp.integrate(kappa**2, (u, -1, 1))).p) / sp.Rational(
            sp.integrate(kappa**2, (u, -1, 1))).q
        plancherel = mpmath.pi**2 * kappa_sq
        rel = float(abs(norm_H - plancherel) / plancherel)
        # the series and the closed form must agree where both are valid (guards the series)
        agree = float(abs(H_f(mpmath.mpf(3)) - H_far(mpmath.mpf(3))))
    ok_numeric = rel <= MPMATH_RTOL and e_div == 0 and agree <= MPMATH_RTOL
    passed = False  # the printed claim (bounded phi, Var = O(1/n1)) is contradicted when ok_numeric
    detail = (
        "FINDING: phi_{K*,h} is not bounded uniformly in h and Var[F(K*, rho_hat)] = Theta(1/(n1 h)), not O(1/n1): "
        f"int_R H(z)^2 dz = {mpmath.nstr(norm_H, 15)} = pi^2 ||kappa||_2^2 = {mpmath.nstr(plancherel, 15)} "
        f"(rel. diff {rel:.1e}), hence h * Var[phi_h] -> pi^2 ||kappa||^2 rho(b_s)/K*^4 > 0. The rate stated in the "
        "proposition is unaffected: with the corrected variance the MSE is O(h^{2s} + 1/(n1 h)), which is exactly the "
        "balance h^{2s} ~ 1/(n1 h) the proof then invokes, giving n1^{-2s/(2s+1)}. (Taken literally, the printed "
        "O(h^{2s} + 1/n1) would be minimized by h -> 0 and give the parametric 1/n1, inconsistent with the stated rate.)"
    ) if ok_numeric else "machinery failure: Plancherel cross-check did not reproduce"
    return make_result("identity.plug_and_solve_functional_variance", "prop:plug-and-solve-rate proof, (Variance)",
                   "phi_{K*,h} bounded; Var[F] = O(1/n1)",
                   f"int H^2 = {mpmath.nstr(norm_H, 15)}; Var[F] ~ pi^2||kappa||^2 rho b_s^2/(K^2 n1 h)",
                   passed, "sympy closed form of H + mpmath quadrature (Plancherel constant)", detail,
                   error=rel, tolerance=MPMATH_RTOL, reason="mpmath cross-check of the Plancherel constant",
                   error_kind="rel")


def check_plug_and_solve_rates() -> CheckResult:
    """prop:plug-and-solve-rate: balance ``h^(2s) ~ 1/(n1 h)`` => ``h ~ n1^(-1/(2s+1))``; then
    ``h^(2s) + 1/n1 = O(n1^(-2s/(2s+1)))`` (1/n1 is smaller) and ``n1 = eta^(-(2s+1)/(2s))``."""
    hx = sp.solve(sp.Eq(2 * s * x, -1 - x), x)[0]  # h = n1^x: exponents of h^(2s) and 1/(n1 h)
    mse_terms = (2 * s * hx, sp.Integer(-1))  # n1-exponents of h^(2s) and 1/n1
    dominant = sp.simplify(mse_terms[0])
    smaller = sp.simplify(mse_terms[1] - mse_terms[0])  # < 0 means 1/n1 is negligible
    q = sp.solve(sp.Eq(dominant * x, 1), x)[0]  # n1 = eta^x with n1^dominant = eta
    ok = (is_identically_zero(hx + 1 / (2 * s + 1)) and is_identically_zero(dominant + 2 * s / (2 * s + 1))
          and smaller.subs(k, 0) < 0 and is_identically_zero(sp.simplify(smaller + 1 / (2 * s + 1)))
          and is_identically_zero(q + (2 * s + 1) / (2 * s)))
    return make_result("exponent.plug_and_solve_rates", "prop:plug-and-solve-rate proof",
                       "h ~ n1^(-1/(2s+1)); MSE = O(n1^(-2s/(2s+1))); n1 = eta^(-(2s+1)/(2s))",
                       f"h exponent {hx}; MSE exponent {dominant}; 1/n1 smaller by n1^{smaller}; n1 = eta^{q}",
                       ok, METHOD_EXP,
                       "exponents hold; note the balance h^(2s) ~ 1/(n1 h) needs Var = O(1/(n1 h)) -- see "
                       "identity.plug_and_solve_functional_variance (the printed Var = O(1/n1) is wrong)")


def check_supnorm_remark(claimed: sp.Expr = -(2 * s + 1) / (2 * (s - 1))) -> CheckResult:
    """rem:supnorm-suboptimal: ``|K-K*| ~ n1^(-(s-1)/(2s+1))``, gap ``~ |K-K*|^2 <= eta`` => ``n1 ~ eta^(-(2s+1)/(2(s-1)))``."""
    q = sp.Symbol("q", real=True)  # n1 = eta^q
    gap_exponent = 2 * (-(s - 1) / (2 * s + 1)) * q  # eta-exponent of |K-K*|^2
    sol = sp.solve(sp.Eq(gap_exponent, 1), q)
    return exact_check("exponent.supnorm_remark", "rem:supnorm-suboptimal", claimed, sp.simplify(sol[0]),
                       method=METHOD_EXP + " (sympy.solve)")


#: Monte-Carlo-free expectations in the plug-and-solve MSE check: seeds per n1
PAS_SEEDS = 6
_S = "prop:plug-and-solve-rate"


@lru_cache(maxsize=None)
def _pas(name: str, n1: int, seed: int) -> tuple[float, float, float, float, float, bool]:
    """(K_hat, F(K*, rho_hat), J(K_hat) - J*, min dF/dK on [K*, K_hat], max dF/dK there, event) for one seeded KDE."""
    st = setup(name)
    if seed == 0:
        c = kde_case(name, n1)
        est, ev = c.est, c.event
    else:
        est = seeded_kde(name, n1, seed)
        se = sup_errors(est, st.rho, st.interval, n_grid=2001)
        ev = bool(se.nu <= st.rho_min_I / 4 and se.nu <= se.nu_prime)
    dom = est.estimate_support
    Kg = np.linspace(st.k_star - DELTA, st.k_star + DELTA, 17)
    F = plugin_pv_gradient(est, Kg, dom)
    roots = []
    for j in np.flatnonzero(np.sign(F[:-1]) * np.sign(F[1:]) < 0):
        roots.append(scipy.optimize.brentq(lambda k: float(plugin_pv_gradient(est, k, dom)[0]), Kg[j], Kg[j + 1], xtol=1e-14, rtol=1e-15))
    kh = min(roots, key=lambda r: abs(r - st.k_star)) if roots else math.nan
    F0 = float(plugin_pv_gradient(est, st.k_star, dom)[0])
    if math.isnan(kh):
        return kh, F0, math.nan, math.nan, math.nan, ev
    seg = np.linspace(min(st.k_star, kh), max(st.k_star, kh), 9)
    H = plugin_pv_hessian(est, seg, dom)
    gap = float(numerics.cost(st.rho, kh)) - float(numerics.cost(st.rho, st.k_star))
    return float(kh), F0, gap, float(np.min(H)), float(np.max(H)), ev


def _pas_cases(name: str) -> list[tuple[int, tuple]]:
    return [(n1, _pas(name, n1, 0)) for n1 in N1_GRID]


@second_method(lambda r, d: mp_pv.pas_ift(r, d, _pas))
def check_pas_ift(density: str) -> CheckResult:
    """eq. (plug-and-solve-ift): K_hat - K* = -(F(K*,rho_hat) - F(K*,rho))/dF/dK(xi, rho_hat), xi in [K*, K_hat] (MVT)."""
    st = setup(density)
    notes = []

    def at(case):
        n1, (kh, F0, gap, hmin, hmax, ev) = case
        if math.isnan(kh):
            notes.append(f"n1={n1}: no root in N_delta")
            return math.inf, 1.0, f"n1={n1}: no plug-in root"
        q = -F0 / (kh - st.k_star)  # the dF/dK(xi) the identity requires
        notes.append(f"n1={n1}: K_hat={kh:.8g}, required dF/dK(xi)={q:.6g} in [{hmin:.6g}, {hmax:.6g}]")
        # q must lie in the range of dF/dK on [K*, K_hat] (9-point grid: widen by 1e-6 relative for the grid)
        return max(hmin - q, q - hmax, 0.0) + 1.0, 1.0 + 1e-6 * abs(q), f"n1={n1}"
    worst = sweep_ratio(at, _pas_cases(density))
    return bound_result("pas_ift", density, f"{_S} (proof): eq. (plug-and-solve-ift) K_hat - K* = -(F(K*,rho_hat) - F(K*,rho))/dF/dK(xi,rho_hat)",
                        worst, "numerics.plugin_pv_gradient root (Brent) and plugin_pv_hessian on [K*, K_hat] (KDE support domain)",
                        reason="MVT: the required derivative lies within the derivative's range on the segment (grid of 9, 1e-6 slack)",
                        detail="; ".join(notes))


@second_method(lambda r, d: mp_pv.pas_derivative_floor(r, d, _pas))
def check_pas_derivative_floor(density: str) -> CheckResult:
    """|dF/dK(xi, rho_hat)| >= mu0/2 on [K*, K_hat] "for nu + nu' small enough"."""
    st = setup(density)
    notes = []

    def at(case):
        n1, (kh, F0, gap, hmin, hmax, ev) = case
        c = kde_case(density, n1)
        notes.append(f"n1={n1}: min dF/dK={hmin:.4g} (nu+nu'={c.nu + c.nu_prime:.3g}, event {ev})")
        if not ev or math.isnan(kh):
            return None
        return st.mu0 / 2, abs(hmin), f"n1={n1}"
    worst = sweep_ratio(at, _pas_cases(density), empty=NO_EVENT)
    return bound_result("pas_derivative_floor", density, f"{_S} (proof): |dF/dK(xi, rho_hat)| >= mu0/2", worst,
                        "numerics.plugin_pv_hessian on [K*, K_hat]", detail=f"mu0 = {st.mu0:.4g}; " + "; ".join(notes)
                        + "; reported as mu0/2 (value) vs min |dF/dK| (reference)")


@second_method(lambda r, d: mp_budget.pas_J_bound(r, d, _pas))
def check_pas_J_bound(density: str) -> CheckResult:
    """eq. (plug-and-solve-J): J(K_hat) - J* = 1/2 H(xi') (K_hat-K*)^2 <= L0/(2 mu0^2/4) |F(K*,rho_hat) - F(K*,rho)|^2."""
    st = setup(density)

    def at(case):
        n1, (kh, F0, gap, hmin, hmax, ev) = case
        if not ev or math.isnan(kh):
            return None
        return [(gap, st.L0 / (2 * st.mu0 ** 2 / 4) * F0 ** 2, f"n1={n1}"),
                (gap, st.L0 / 2 * (kh - st.k_star) ** 2 + 1e-16, f"n1={n1} (Taylor with d2J/dK2 <= L0)")]
    return bound_result("pas_J_bound", density, f"{_S} (proof): eq. (plug-and-solve-J) J(K_hat) - J* <= L0/(2 mu0^2/4) |F(K*,rho_hat) - F(K*,rho)|^2",
                        sweep_ratio(at, _pas_cases(density), empty=NO_EVENT), "numerics.cost at K_hat and K*; F(K*, rho) = 0 (K* is the PV root)",
                        detail=skipped(density))


@second_method(lambda r, d: mp_budget.pas_mse(r, d, _pas, PAS_SEEDS))
def check_pas_mse(density: str) -> CheckResult:
    """eq. (plug-and-solve-MSE): mean over seeds of J(K_hat) - J* <= 2 L0/mu0^2 mean |F(K*,rho_hat) - F(K*,rho)|^2."""
    st = setup(density)
    notes = []

    def at(n1):
        runs = [_pas(density, n1, sd) for sd in range(PAS_SEEDS)]
        ok = [r for r in runs if r[5] and not math.isnan(r[0])]
        if not ok:
            notes.append(f"n1={n1}: no seed in the event")
            return None
        mg = float(np.mean([r[2] for r in ok]))
        mf = float(np.mean([r[1] ** 2 for r in ok]))
        notes.append(f"n1={n1}: E[J(K_hat)-J*] = {mg:.3g}, 2L0/mu0^2 E|F|^2 = {2 * st.L0 / st.mu0 ** 2 * mf:.3g} ({len(ok)}/{PAS_SEEDS} seeds in the event)")
        return mg, 2 * st.L0 / st.mu0 ** 2 * mf, f"n1={n1}"
    worst = sweep_ratio(at, N1_GRID[:2], empty=(0.0, 1.0, "no seed in the event"))
    return bound_result("pas_mse", density, f"{_S} (proof): eq. (plug-and-solve-MSE) E[J(K_hat) - J*] <= 2L0/mu0^2 E|F(K*,rho_hat) - F(K*,rho)|^2",
                        worst, f"sample means over {PAS_SEEDS} seeded KDEs on the event (n1 = 1e3, 1e4)", detail="; ".join(notes))
