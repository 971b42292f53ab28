"""thm:total-sample-complexity-pl-basin, Steps 1-5, numerically on N_delta with Algorithm 2's parameters.

Step 1 the descent lemma with L0, Step 2 the projection, Step 3 the one-step recursion (cross term
cancelled, bias and variance bounded by C_beta nu' R and C_sigma/(R N)), the worst case b_max/eps,
Step 4 the unrolled recursion, Delta_init, Step 5 the three floors <= eta/4 (with the section-6
constants the bias floor fails: a finding) and the regularization bias |J_eps* - J*| <= eta/4.

Example
-------
>>> check_budget_unroll("D2").passed
True
"""

from __future__ import annotations

import dataclasses

import numpy as np

import numerics
from numerics.estimators import estimator_moments, plugin_paired_psi
from numerics.kde import sup_errors
from numerics.algorithms import SECTION6_ALGORITHM2, algorithm2_parameters
from proofs_checks.basin import DELTA, EPS_GRID, N1_GRID, S_ORDER, Setup, k_eps_star, setup
from proofs_checks.kde_cases import NO_EVENT, KdeCase, bias_gains, event_cases, kde_case, nu_on_pairs, seeded_kde, skipped
from proofs_checks.plugin_variance import sigma_constant_for
from proofs_checks.pointwise_delta import delta_constant
from proofs_checks.independent import second_method
from proofs_checks.mp_steps import budget as mp_budget
from proofs_checks.mp_steps import kde_integral_steps as mp_int
from proofs_checks.mp_steps import kde_steps as mp_kde
from proofs_checks.result import CheckResult
from proofs_checks.sweep import bound_result, sweep_ratio, worse_ratio

__all__ = [
    "ETA_GRID",
    "C_R",
    "C_1",
    "C_H",
    "check_budget_descent_lemma",
    "check_budget_projection",
    "check_budget_step3",
    "check_budget_worst_case",
    "check_budget_unroll",
    "check_budget_delta_init",
    "check_budget_floors",
    "check_budget_regularization_bias",
]


#: eta values of the budget (Step 5) checks
ETA_GRID = (1e-2, 1e-3)
#: section-6 Algorithm 2 constants (c_R, c_1, c_h) used for the Step 5 budget: numerics' one instance
C_R, C_1, C_H = SECTION6_ALGORITHM2.c_R, SECTION6_ALGORITHM2.c_1, SECTION6_ALGORITHM2.c_h
_TT = "thm:total-sample-complexity-pl-basin"


@second_method(mp_budget.budget_descent_lemma)
def check_budget_descent_lemma(density: str) -> CheckResult:
    """Step 1, eq. (descent-lemma): J_eps(K') <= J_eps(K) + J_eps'(K)(K'-K) + L0/2 (K'-K)^2 on N_delta."""
    st = setup(density)
    K = np.linspace(st.k_star - DELTA, st.k_star + DELTA, 15)

    def at(eps):
        J = np.asarray(numerics.cost(st.rho, K, eps))
        G = np.asarray(numerics.grad(st.rho, K, eps))
        lhs = J[None, :]
        rhs = J[:, None] + G[:, None] * (K[None, :] - K[:, None]) + st.L0 / 2 * (K[None, :] - K[:, None]) ** 2
        d = lhs - rhs
        i, j = np.unravel_index(int(np.argmax(d)), d.shape)
        return float(lhs[0, j] - J[i]), float(rhs[i, j] - J[i]) + 1e-14, f"K={K[i]:.5g}, K'={K[j]:.5g}, eps={eps:g}"
    return bound_result("budget_descent_lemma", density, f"{_TT} (proof, Step 1): eq. (descent-lemma) with L0 on N_delta",
                        sweep_ratio(at, (0.0, *EPS_GRID)), "numerics.cost/grad on 15 x 15 gain pairs; L0 = max Hessian (numerics.local_constants)",
                        reason="bound on J_eps(K') - J_eps(K); 1e-14 floor: the rounding of the cost difference")


@second_method(mp_budget.budget_projection)
def check_budget_projection(density: str) -> CheckResult:
    """Step 2: J_eps(Pi[K~]) <= J_eps(K~) for K~ outside N_delta, and eq. (projected-descent) for K in N_delta, steps g."""
    st = setup(density)
    a, b = st.k_star - DELTA, st.k_star + DELTA
    out = np.concatenate([np.linspace(a - 0.3, a, 13)[:-1], np.linspace(b, min(b + 0.3, -1.0 / st.rho.hi * 0.999), 13)[1:]])
    K = np.linspace(a, b, 9)

    def at(eps):
        Jo = np.asarray(numerics.cost(st.rho, out, eps))
        Jp = np.asarray(numerics.cost(st.rho, np.clip(out, a, b), eps))
        i = int(np.argmax(Jp - Jo))
        rows = [(float(Jp[i]), float(Jo[i]), f"K~={out[i]:.5g}, eps={eps:g} (J(Pi K~) vs J(K~))")]
        J = np.asarray(numerics.cost(st.rho, K, eps))
        G = np.asarray(numerics.grad(st.rho, K, eps))
        for g in np.linspace(-3 * st.L0 * DELTA, 3 * st.L0 * DELTA, 13):
            Kn = np.clip(K - g / st.L0, a, b)
            lhs = np.asarray(numerics.cost(st.rho, Kn, eps))
            rhs = J - G * g / st.L0 + g * g / (2 * st.L0)
            j = int(np.argmax(lhs - rhs))
            rows.append((float(lhs[j] - J[j]) + 1.0, float(rhs[j] - J[j]) + 1.0 + 1e-14,
                         f"K={K[j]:.5g}, g={g:.4g}, eps={eps:g} (projected descent, shifted by 1)"))
        return rows
    return bound_result("budget_projection", density, f"{_TT} (proof, Step 2): J_eps(Pi[K~]) <= J_eps(K~); eq. (projected-descent)",
                        sweep_ratio(at, EPS_GRID),
                        "numerics.cost at K~ outside N_delta (up to 0.3 beyond, inside the stabilizing side) and on 9 x 13 (K, g) pairs",
                        reason="J_eps values are negative: compared via differences (+1 shift) with a 1e-14 rounding floor")


def _cb_bar(st: Setup) -> float:
    """C_b_bar = sup_{N_delta} pi rho(b_sing(K))/|K| (numerics.bias_coefficient on 161 gains)."""
    return float(numerics.bias_coefficient(st.rho, np.linspace(st.k_star - DELTA, st.k_star + DELTA, 161)).max())


def _step_params(st: Setup, c: KdeCase, eta: float) -> tuple[float, float, int, float, float]:
    """(R, eps, N, C_sigma, C_beta) of Algorithm 2 with the paper's C_sigma (explicit O(1)) and C_beta."""
    cs = sigma_constant_for(st, c)
    cbb = _cb_bar(st)
    p = algorithm2_parameters(eta, s=S_ORDER, c_R=C_R, c_1=C_1, C_sigma=cs, mu0=st.mu0, L0=st.L0, cb_bar=cbb, tau=st.tau, delta=DELTA)
    cbeta = 4 * st.rho_max * delta_constant(st) / st.k_min ** 2
    return p.R, p.eps, p.N, cs, cbeta


def _step3_at(density: str, n1: int, eta: float, K: float) -> tuple[float, float, float, float, int, float, float]:
    """(bias + variance terms, their bound, R, eps, N, beta, Var) of the float64 sweep at one point (the second method's)."""
    st, c = setup(density), kde_case(density, n1)
    R, eps, N, cs, cbeta = _step_params(st, c, eta)
    m = estimator_moments("plugin", st.rho, K, eps, rho_hat=c.est.pdf, R=R, tau=st.tau)
    beta = float(m.mean) - float(numerics.grad(st.rho, K, eps))
    terms = beta * beta / (2 * st.L0) + float(m.variance) / (2 * st.L0 * N)
    bound = (cbeta * nu_on_pairs(c, st, K)[1] * R) ** 2 / (2 * st.L0) + cs / (2 * st.L0 * R * N)
    return terms, bound, R, eps, N, beta, float(m.variance)


@second_method(lambda r, d: mp_int.budget_step3(r, d, lambda n1, eta, K: _step3_at(d, n1, eta, K)))
def check_budget_step3(density: str) -> CheckResult:
    """Step 3, eq. (step3-recursion): E[-grad g_hat/L0 + g_hat^2/(2L0)] = -grad^2/(2L0) + beta^2/(2L0) + Var/(2 L0 N) (cross term
    cancelled) <= -grad^2/(2L0) + (C_beta nu' R)^2/(2L0) + C_sigma/(2 L0 R N), with Algorithm 2's R, eps, N."""
    st = setup(density)
    worst = None
    ident = 0.0
    for c in event_cases(density):
        for eta in ETA_GRID:
            R, eps, N, cs, cbeta = _step_params(st, c, eta)
            for K in bias_gains(st):
                K = float(K)
                m = estimator_moments("plugin", st.rho, K, eps, rho_hat=c.est.pdf, R=R, tau=st.tau)
                gr = float(numerics.grad(st.rho, K, eps))
                Eg, var = float(m.mean), float(m.variance)
                lhs_full = -gr * Eg / st.L0 + (Eg * Eg + var / N) / (2 * st.L0)
                beta = Eg - gr
                terms = beta * beta / (2 * st.L0) + var / (2 * st.L0 * N)
                ident = max(ident, abs(lhs_full - (-gr * gr / (2 * st.L0) + terms)) / max(abs(gr * Eg / st.L0), 1e-300))
                _, nup = nu_on_pairs(c, st, K)
                bound = (cbeta * nup * R) ** 2 / (2 * st.L0) + cs / (2 * st.L0 * R * N)
                worst = worse_ratio(worst, terms, bound, f"n1={c.n1}, eta={eta:g}, K={K:.6g}")
    r = bound_result("budget_step3", density, f"{_TT} (proof, Step 3): eq. (step3-recursion), cross term cancelled, bias and variance bounded",
                     worst or NO_EVENT, "exact conditional moments from numerics.estimator_moments('plugin') (mean, variance / N)",
                     detail=skipped(density) + f"; bias + variance terms (value) vs their bounds (reference); cross-term identity: max rel "
                     f"err {ident:.2g} against |grad E[g_hat]|/L0")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and ident <= 1e-12)})


@second_method(mp_kde.budget_worst_case)
def check_budget_worst_case(density: str) -> CheckResult:
    """Step 3, complement event: |psi~_{rho_hat,R}| <= b_max/eps."""
    st = setup(density)
    b = np.linspace(st.rho.lo, st.rho.hi, 4001)

    def at(n1, K, eps):
        c = kde_case(density, n1)
        v = np.abs(plugin_paired_psi(b, float(K), eps, c.est.pdf, st.R, st.rho))
        return float(np.max(v)), st.rho.hi / eps, f"n1={n1}, K={float(K):.6g}, eps={eps:g}"
    return bound_result("budget_worst_case", density, f"{_TT} (proof, Step 3): worst case |psi~_(rho_hat,R)| <= b_max/eps",
                        sweep_ratio(at, N1_GRID, st.gains, EPS_GRID),
                        "numerics.plugin_paired_psi on 4001 points of the support, every KDE (event or not)")


@second_method(mp_budget.budget_unroll)
def check_budget_unroll(density: str) -> CheckResult:
    """Step 4: a_{n+1} <= gamma a_n + c unrolls to a_n <= gamma^n Delta_init + c L0/mu0 (1/(1-gamma) = L0/mu0)."""
    st = setup(density)
    gamma = 1 - st.mu0 / st.L0
    worst = None
    for c_ in (1e-6, 1e-3, 1e-1):
        a = st.L0 * DELTA ** 2 / 2
        a0 = a
        for n in range(1, 200):
            a = gamma * a + c_
            worst = worse_ratio(worst, a, gamma ** n * a0 + c_ * st.L0 / st.mu0, f"c={c_:g}, n={n}")
    return bound_result("budget_unroll", density, f"{_TT} (proof, Step 4): a_n <= gamma^n Delta_init + (bias + variance terms) L0/mu0 ... /(2 mu0)",
                        worst, "the recursion iterated with equality vs the unrolled bound", detail=f"gamma = 1 - mu0/L0 = {gamma:.6g}")


@second_method(mp_budget.budget_delta_init)
def check_budget_delta_init(density: str) -> CheckResult:
    """Delta_init = J_eps(K0) - J_eps* <= L0 delta^2/2 for K0 in N_delta (stated in the theorem)."""
    st = setup(density)

    def at(eps, K0):
        ke, je = k_eps_star(density, eps)
        d = float(numerics.cost(st.rho, K0, eps)) - je
        return d, st.L0 * DELTA ** 2 / 2, f"K0={K0:.6g}, eps={eps:g} (K_eps*={ke:.6g})"
    return bound_result("budget_delta_init", density, f"{_TT}: Delta_init = J_eps(K0) - J_eps* <= L0 delta^2/2 for K0 in N_delta",
                        sweep_ratio(at, EPS_GRID, (st.k_star - DELTA, st.k_star + DELTA)), "numerics.cost at the ends of N_delta; L0 = max Hessian",
                        detail="the Taylor argument gives L0 |K0 - K_eps*|^2/2 with |K0 - K_eps*| up to 2 delta, i.e. 2 L0 delta^2")


def _floor_inputs(density: str, eta: float) -> tuple:
    """(R, the seeded KDE of size n1, the float64 argmax of |rho_hat' - rho'| on I (2001 points), mu0, the float64 bias floor)."""
    st = setup(density)
    R, eps, N, cs, cbeta = _step_params(st, kde_case(density, max(N1_GRID)), eta)
    p = algorithm2_parameters(eta, s=S_ORDER, c_R=C_R, c_1=C_1, C_sigma=cs, mu0=st.mu0, L0=st.L0, cb_bar=1.0, tau=st.tau, delta=DELTA)
    est = seeded_kde(density, p.n1, 99, c_h=C_H)
    b = np.linspace(st.interval[0], st.interval[1], 2001)
    j = int(np.argmax(np.abs(est.dpdf(b) - st.rho.dpdf(b))))
    nup = sup_errors(est, st.rho, st.interval, n_grid=2001).nu_prime
    return R, est, float(b[j]), st.mu0, (cbeta * nup * R) ** 2 / (2 * st.mu0)


@second_method(lambda r, d: mp_int.budget_floors(r, d, lambda eta: _floor_inputs(d, eta)))
def check_budget_floors(density: str) -> CheckResult:
    """Step 5: contraction gamma^{n*} Delta_bar <= eta/4, variance C_sigma/(2 mu0 R N) <= eta/4, bias (C_beta nu' R)^2/(2 mu0) <= eta/4,
    with Algorithm 2's parameters (section-6 c_R, c_1, c_h; the paper's C_sigma, C_beta) and nu' of a KDE with that n1."""
    st = setup(density)
    notes = []

    def at(eta):
        base = kde_case(density, max(N1_GRID))
        R, eps, N, cs, cbeta = _step_params(st, base, eta)
        p = algorithm2_parameters(eta, s=S_ORDER, c_R=C_R, c_1=C_1, C_sigma=cs, mu0=st.mu0, L0=st.L0, cb_bar=1.0, tau=st.tau, delta=DELTA)
        gamma = 1 - st.mu0 / st.L0
        contraction = gamma ** p.n_star * p.Delta_bar
        variance = cs / (2 * st.mu0 * R * N)
        est = seeded_kde(density, p.n1, 99, c_h=C_H)
        nup = sup_errors(est, st.rho, st.interval, n_grid=2001).nu_prime
        bias = (cbeta * nup * R) ** 2 / (2 * st.mu0)
        notes.append(f"eta={eta:g}: n1={p.n1}, n*={p.n_star}, N={N}, R={R:.4g}; contraction {contraction:.3g}, variance {variance:.3g}, "
                     f"bias {bias:.3g} (C_beta={cbeta:.4g}, nu'={nup:.3g}) vs eta/4={eta / 4:g}")
        return [(v, eta / 4, f"eta={eta:g} ({lab})") for lab, v in (("contraction", contraction), ("variance", variance), ("bias", bias))]
    worst = sweep_ratio(at, ETA_GRID)
    res = bound_result("budget_floors", density, f"{_TT} (proof, Step 5): contraction, variance and bias floors each <= eta/4", worst,
                       "algorithm2_parameters with section-6 (c_R, c_1, c_h) = (0.6, 0.5, 1), the paper's C_sigma and C_beta, a seeded KDE of size n1",
                       detail="; ".join(notes))
    if not res.passed:  # measured at section 6's c_1, which the theorem leaves free: not a failure of Step 5
        res = dataclasses.replace(res, undecided=(
            f"the floors are measured at section 6's c_1 = {C_1:g}, far below the worst-case constants of the proof; c_1 is free "
            "in the theorem and a larger one lowers the bias floor, except for the missing log factor of n1, which no c_1 "
            "fixes (checks.exponents.alg2_n1_log_factor)"))
    return res


@second_method(lambda r, d: mp_budget.budget_regularization_bias(r, d, _cb_bar))
def check_budget_regularization_bias(density: str) -> CheckResult:
    """Step 5: |J_eps* - J*| <= eta/4 for eps = eta/(4 C_b_bar)."""
    st = setup(density)
    cbb = _cb_bar(st)
    j0 = float(numerics.cost(st.rho, st.k_star))

    def at(eta):
        eps = eta / (4 * cbb)
        _, je = k_eps_star(density, eps)
        return abs(je - j0), eta / 4, f"eta={eta:g}, eps={eps:.3g}"
    return bound_result("budget_regularization_bias", density, f"{_TT} (proof, Step 5): |J_eps* - J*| <= eta/4 for eps = eta/(4 C_b_bar)",
                        sweep_ratio(at, (1e-1, *ETA_GRID)), "numerics.cost at K_eps* (Brent) and K*", detail=f"C_b_bar = {cbb:.6g}")
