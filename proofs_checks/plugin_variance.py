"""prop:uniform-variance-bound: Var[psi~_{rho_hat,R}] <= C_sigma/R.

Var <= E[psi~^2] = I_S + I_A (paired zone S_K(R), unpaired zone A_K(R)); I_S <= M_S^2 Pr(S_K(R)) with
M_S = (2||h||_{C^1} + O(nu'))/(|K| rho_min) (the O(nu') made explicit: 2(nu + b_max nu'), :func:`ms_hat`);
I_A <= 2 b_max^2 ||rho||/(K_min^2 R) by int_{R<=|s|<=d} ds/(K^2 s^2) = (2/K^2)(1/R - 1/d) (exact, sympy);
C_sigma = 2 b_max^2 ||rho||/K_min^2 + 2 R^2 ||rho|| M_S^2 (:func:`sigma_constant`).  The printed domain
"|s| in [R, delta_K]" of A_K(R) is a finding (A_K(R) reaches the far endpoint).

Example
-------
>>> check_unpaired_variance_integral().passed
True
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Optional

import numpy as np
import sympy as sp

from numerics.estimators import plugin_paired_psi
from proofs_checks.basin import BOUND_RTOL, EPS_GRID, KDE_PANELS, MOMENTS_KDE_RTOL, Setup, psi_s, setup, zone
from proofs_checks.kde_cases import (NO_EVENT, KdeCase, bias_gains, event_cases, kde_case, nu_at, nu_on_pairs, plugin_moments,
                                     sk_points, skipped)
from proofs_checks.references.graded_gl import one_sided, sym_integral
from proofs_checks.independent import second_method
from proofs_checks.mp_steps import kde_integral_steps as mp_int
from proofs_checks.mp_steps import kde_steps as mp_kde
from proofs_checks.result import CheckResult
from proofs_checks.sweep import bound_result, equality_result, sweep_ratio, worse_error, worse_ratio
from proofs_checks.symbolic import R, Kneg, definite, exact_check, s

__all__ = [
    "check_unpaired_variance_integral",
    "check_pvar_second_moment_split",
    "check_pvar_ms_hat",
    "check_pvar_paired_zone",
    "check_pvar_unpaired_domain",
    "check_pvar_unpaired_bound",
    "check_pvar_conclusion",
    "ms_hat",
    "sigma_constant",
    "sigma_constant_for",
]


def check_unpaired_variance_integral() -> CheckResult:
    """prop:uniform-variance-bound: ``int_{R<=|s|<=d} ds/(K^2 s^2) = (2/K^2)(1/R - 1/d)``."""
    K = Kneg
    d = sp.Symbol("delta_K", positive=True)
    val = 2 * definite(1 / (K**2 * s**2), s, R, R + d)  # delta_K = R + d > R
    return exact_check("identity.unpaired_variance_integral", "prop:uniform-variance-bound proof (I_A)",
                       2 / K**2 * (1 / R - 1 / (R + d)), val)


_V = "prop:uniform-variance-bound"


def ms_hat(st: Setup, K: float, nu: float, nup: float) -> float:
    """M_S^hat(K) = 2(||h||_{C^1(I)} + nu + b_max nu')/(|K| rho_min): the bound on |psi~_{rho_hat,R}| on S_K(R)."""
    return 2 * (st.h_c1_I + nu + st.rho.hi * nup) / (abs(K) * st.rho_min_I)


def sigma_constant(st: Setup, ms_hat_sup: float) -> float:
    """C_sigma = 2 b_max^2 ||rho||/K_min^2 + 2 R^2 ||rho|| M_S^2 (the proposition's '+ O(1)' made explicit)."""
    return 2 * st.rho.hi ** 2 * st.rho_max / st.k_min ** 2 + 2 * st.R ** 2 * st.rho_max * ms_hat_sup ** 2


def _unpaired_second_moment(st: Setup, K: float, eps: float) -> float:
    """I_A = int_{A_K(R)} psi^2 rho db (both sides of S_K(R)) by graded Gauss-Legendre."""
    bs, _, sm, sp = zone(st, K)
    f = lambda s: psi_s(s, K, eps) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
    return one_sided(f, st.R, sp, eps / abs(K), 1.0) + one_sided(f, st.R, sm, eps / abs(K), -1.0)


@second_method(lambda r, d: mp_int.pvar_second_moment_split(r, d, lambda n1, K, e: float(plugin_moments(setup(d), kde_case(d, n1), K, e).second_moment)))
def check_pvar_second_moment_split(density: str) -> CheckResult:
    """Var <= E[psi~^2] = I_S + I_A (int_{S_K(R)} psi~^2 rho + int_{A_K(R)} psi^2 rho)."""
    st = setup(density)
    worst = None
    for c in event_cases(density):
        for K in bias_gains(st):
            K = float(K)
            bs = -1.0 / K
            for eps in EPS_GRID:
                m = plugin_moments(st, c, K, eps)
                tp = lambda s: plugin_paired_psi(bs + s, K, eps, c.est.pdf, st.R, st.rho) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
                iS = sym_integral(tp, 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS)
                iA = _unpaired_second_moment(st, K, eps)
                worst = worse_error(worst, float(m.second_moment), iS + iA, iS + iA, f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
                if float(m.variance) > float(m.second_moment):  # pinned: no later point can replace an infinite error
                    worst = (float(m.variance), float(m.second_moment), math.inf, f"Var > E[psi~^2] at n1={c.n1}, K={K:.6g}")
    return equality_result("pvar_second_moment_split", density, f"{_V} (proof): Var <= E[psi~^2] = I_S + I_A",
                           worst or (0.0, 0.0, 0.0, "no n1 in the event"), MOMENTS_KDE_RTOL,
                           "numerics.estimator_moments('plugin') vs graded Gauss-Legendre of I_S + I_A (panels <= h/32 on S_K(R))",
                           "relative; MOMENTS_KDE_RTOL: estimator_moments does not resolve the KDE's kinks", detail=skipped(density))


@second_method(mp_kde.pvar_ms_hat)
def check_pvar_ms_hat(density: str) -> CheckResult:
    """|psi~_{rho_hat,R}| <= M_S = (2||h||_{C^1} + O(nu'))/(|K| rho_min) on S_K(R), O(nu') = 2(nu + b_max nu')."""
    st = setup(density)

    def at(c, K):
        K = float(K)
        b, _ = sk_points(st, K, 801)
        b = b[1:-1]  # the closed S_K(R) minus its two edges, where the rounding of b - b_s may leave the pairing zone
        nu, nup = nu_at(c, st, np.concatenate([b, -2.0 / K - b]))
        ms = ms_hat(st, K, nu, nup)
        return [(float(np.max(np.abs(plugin_paired_psi(b, K, eps, c.est.pdf, st.R, st.rho)))), ms, f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
                for eps in EPS_GRID]
    return bound_result("pvar_ms_hat", density, f"{_V} (proof): |psi~_(rho_hat,R)| <= (2||h||_C1 + O(nu'))/(|K| rho_min) =: M_S",
                        sweep_ratio(at, event_cases(density), st.gains, empty=NO_EVENT), "numerics.plugin_paired_psi on 801 points of S_K(R)",
                        detail=skipped(density) + f"; ||h||_C1(I) = max(||h||, ||h'||) = {st.h_c1_I:.4g}; O(nu') taken as 2(nu + b_max nu')")


def _paired_zone_at(density: str, n1: int, K: float, eps: float) -> tuple[float, float]:
    """(I_S, M_S^2 Pr(S)) of the float64 sweep at one point (the second method's)."""
    st, c = setup(density), kde_case(density, n1)
    bs = -1.0 / K
    ms = ms_hat(st, K, *nu_on_pairs(c, st, K, 801))
    tp = lambda s: plugin_paired_psi(bs + s, K, eps, c.est.pdf, st.R, st.rho) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
    return sym_integral(tp, 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS), ms ** 2 * float(st.rho.cdf(bs + st.R) - st.rho.cdf(bs - st.R))


@second_method(lambda r, d: mp_int.pvar_paired_zone(r, d, lambda n1, K, e: _paired_zone_at(d, n1, K, e)))
def check_pvar_paired_zone(density: str) -> CheckResult:
    """I_S <= M_S^2 Pr(B in S_K(R)) <= M_S^2 2R ||rho||_inf."""
    st = setup(density)

    def at(c, K):
        K = float(K)
        bs = -1.0 / K
        ms = ms_hat(st, K, *nu_on_pairs(c, st, K, 801))
        pS = float(st.rho.cdf(bs + st.R) - st.rho.cdf(bs - st.R))
        rows = [(pS, 2 * st.R * st.rho_max, f"K={K:.6g} (Pr(S) vs 2R||rho||)")]
        for eps in EPS_GRID:
            tp = lambda s: plugin_paired_psi(bs + s, K, eps, c.est.pdf, st.R, st.rho) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
            iS = sym_integral(tp, 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS)
            rows.append((iS, ms ** 2 * pS, f"n1={c.n1}, K={K:.6g}, eps={eps:g}"))
        return rows
    return bound_result("pvar_paired_zone", density, f"{_V} (proof): I_S <= M_S^2 Pr(B in S_K(R)) <= M_S^2 2R ||rho||_inf",
                        sweep_ratio(at, event_cases(density), bias_gains(st), empty=NO_EVENT), "graded Gauss-Legendre", detail=skipped(density))


@second_method(mp_kde.pvar_unpaired_domain)
def check_pvar_unpaired_domain(density: str) -> CheckResult:
    """"For b in A_K(R), |s| in [R, delta_K]": the largest |s| on A_K(R) against delta_K."""
    st = setup(density)

    def at(K):
        bs, dk, sm, sp = zone(st, float(K))
        return max(sm, sp), dk, f"K={float(K):.6g} (max |s| on A_K(R) vs delta_K)"
    return bound_result("pvar_unpaired_domain", density, f"{_V} (proof): for b in A_K(R), |s| in [R, delta_K]", sweep_ratio(at, st.gains),
                        "geometry of A_K(R) = [b_min, b_max] minus S_K(R)",
                        detail="A_K(R) reaches the far endpoint, |s| up to max(b_s - b_min, b_max - b_s) > delta_K unless b_s is the midpoint")


@second_method(mp_kde.pvar_unpaired_bound)
def check_pvar_unpaired_bound(density: str) -> CheckResult:
    """|psi|^2 <= b^2/(K^2 s^2); I_A <= 2 b_max^2 ||rho||/K_min^2 (1/R - 1/delta_K) <= 2 b_max^2 ||rho||/(K_min^2 R)."""
    st = setup(density)
    worst, worst_mid = None, None
    for K in st.gains:
        K = float(K)
        bs, dk, sm, sp = zone(st, K)
        s = np.concatenate([np.linspace(st.R, sp, 200), -np.linspace(st.R, sm, 200)])
        for eps in EPS_GRID:
            ps2 = psi_s(s, K, eps) ** 2
            rhs = (bs + s) ** 2 / (K * K * s * s)
            i = int(np.argmax(ps2 / rhs))
            worst = worse_ratio(worst, ps2[i], rhs[i], f"K={K:.6g}, eps={eps:g}, s={s[i]:.4g} (|psi|^2 vs b^2/(K^2 s^2))")
            iA = _unpaired_second_moment(st, K, eps)
            mid = 2 * st.rho.hi ** 2 * st.rho_max / st.k_min ** 2 * (1 / st.R - 1 / dk)
            worst_mid = worse_ratio(worst_mid, iA, mid, f"K={K:.6g}, eps={eps:g}")
            worst = worse_ratio(worst, iA, 2 * st.rho.hi ** 2 * st.rho_max / (st.k_min ** 2 * st.R), f"K={K:.6g}, eps={eps:g} (I_A vs final bound)")
    mid_ok = worst_mid[0] <= worst_mid[1] * (1 + BOUND_RTOL)
    r = bound_result("pvar_unpaired_bound", density, f"{_V} (proof): I_A <= 2 b_max^2 ||rho||/K_min^2 (1/R - 1/delta_K) <= 2 b_max^2 ||rho||/(K_min^2 R)",
                     worst, "graded Gauss-Legendre of I_A over the whole A_K(R)",
                     detail=f"middle expression (1/R - 1/delta_K): {'holds' if mid_ok else 'FAILS'}, worst ratio {worst_mid[0] / worst_mid[1]:.4g} at {worst_mid[2]}")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and mid_ok)})


def sigma_constant_for(st: Setup, c: KdeCase) -> float:
    """C_sigma (:func:`sigma_constant`) with sup_{N_delta} M_S^hat for the KDE of case ``c``."""
    ms = 0.0
    for K in st.gains:
        ms = max(ms, ms_hat(st, float(K), *nu_on_pairs(c, st, float(K), 801)))
    return sigma_constant(st, ms)


@lru_cache(maxsize=None)
def _sigma_of(density: str, n1: int) -> float:
    """sigma_constant_for the seeded KDE case (density, n1) (shared by the check and its second method)."""
    return sigma_constant_for(setup(density), kde_case(density, n1))


def _conclusion_at(density: str, n1: int, K: float, eps: float) -> tuple[float, float]:
    st, c = setup(density), kde_case(density, n1)
    return float(plugin_moments(st, c, K, eps).variance), _sigma_of(density, n1) / st.R


@second_method(lambda r, d: mp_int.pvar_conclusion(r, d, lambda n1, K, e: _conclusion_at(d, n1, K, e)))
def check_pvar_conclusion(density: str, C_sigma: Optional[float] = None) -> CheckResult:
    """Var[psi~_{rho_hat,R}] <= C_sigma/R, C_sigma = 2 b_max^2 ||rho||/K_min^2 + O(1) (O(1) = 2 R^2 ||rho|| M_S^2)."""
    st = setup(density)
    worst = None
    cs_used = []
    for c in event_cases(density):
        cs = _sigma_of(density, c.n1) if C_sigma is None else C_sigma
        cs_used.append(f"n1={c.n1}: {cs:.4g}")

        def at(K, eps):
            K = float(K)
            if eps > abs(K) * st.R:
                return None
            return float(plugin_moments(st, c, K, eps).variance), cs / st.R, f"n1={c.n1}, K={K:.6g}, eps={eps:g}"
        worst = sweep_ratio(at, bias_gains(st), EPS_GRID, start=worst)
    return bound_result("pvar_conclusion", density, f"{_V}: Var[psi~_(rho_hat,R)] <= C_sigma/R, C_sigma = 2 b_max^2||rho||/K_min^2 + O(1)",
                        worst or NO_EVENT, "numerics.estimator_moments('plugin').variance vs C_sigma/R",
                        detail=skipped(density) + "; C_sigma " + ", ".join(cs_used))
