"""prop:uniform-bias-bound step by step: |E[psi~_{rho_hat,R}] - dJ_eps/dK| <= C_beta nu' R.

C_beta = 4 ||rho||_inf C_Delta/K_min^2 (:func:`proofs_checks.pointwise_delta.delta_constant`).  Each
displayed step (the representation of beta, the parity, the Delta bound, the arctan integral, the
conclusion) is checked with seeded KDEs (:mod:`proofs_checks.kde_cases`) on a subgrid of N_delta, with
integrals by the graded Gauss-Legendre rule (panels <= h/32 on KDE integrands).

Example
-------
>>> check_bias_arctan_integral("D2").passed
True
"""

from __future__ import annotations

import math
from typing import Callable, Optional

import numpy as np

import numerics
from numerics.estimators import plugin_paired_psi, weight_discrepancy
from proofs_checks.basin import EPS_GRID, INTEGRAL_RTOL, KDE_PANELS, Setup, psi_s, setup, zone
from proofs_checks.kde_cases import NO_EVENT, KdeCase, bias_gains, event_cases, kde_case, nu_on_pairs, plugin_moments, skipped
from proofs_checks.pointwise_delta import delta_constant
from proofs_checks.references.graded_gl import one_sided, quad_pieces, sym_integral
from proofs_checks.independent import second_method
from proofs_checks.mp_steps import kde_integral_steps as mp_int
from proofs_checks.mp_steps import kde_steps as mp_kde
from proofs_checks.result import CheckResult
from proofs_checks.sweep import bound_result, equality_result, sweep_error, sweep_ratio, worse_error

__all__ = [
    "check_bias_representation",
    "check_bias_parity",
    "check_bias_delta_bound",
    "check_bias_arctan_integral",
    "check_bias_conclusion",
]


_B = "prop:uniform-bias-bound"


def _bias_integrand(st: Setup, c: KdeCase, K: float, eps: float, part: str) -> Callable[[np.ndarray], np.ndarray]:
    bs = -1.0 / K

    def f(s: np.ndarray) -> np.ndarray:
        D = weight_discrepancy(bs + s, K, st.rho, c.est.pdf)
        rt = st.rho.pdf(bs + s) + st.rho.pdf(bs - s)
        if part == "full":
            ps = psi_s(s, K, eps)
        elif part == "odd":
            ps = -s / (K * K * s * s + eps * eps)
        else:
            ps = K * s * s / (K * K * s * s + eps * eps)
        return D * ps * rt
    return f


def _plugin_expectation(st: Setup, c: KdeCase, K: float, eps: float, power: int = 1) -> float:
    """E[psi~_{rho_hat,R}^power] under B ~ rho by this module's graded rule (panels <= h/KDE_PANELS), split at b_s +- R."""
    bs, _, sm, sp = zone(st, K)
    sc, mw = eps / abs(K), c.est.h / KDE_PANELS
    f = lambda s: plugin_paired_psi(np.clip(bs + s, st.rho.lo, st.rho.hi), K, eps, c.est.pdf, st.R, st.rho) ** power * st.rho.pdf(bs + s)  # noqa: E731
    return sym_integral(f, 0.0, st.R, sc, mw) + one_sided(f, st.R, sp, sc, 1.0, mw) + one_sided(f, st.R, sm, sc, -1.0, mw)


def _representation_at(density: str, n1: int, K: float, eps: float) -> tuple[float, float]:
    """(E[psi~] - grad, int Delta psi rho_tilde) of the float64 sweep at one point (the second method's)."""
    st, c = setup(density), kde_case(density, n1)
    val = _plugin_expectation(st, c, K, eps) - float(numerics.grad(st.rho, K, eps))
    return val, sym_integral(_bias_integrand(st, c, K, eps, "full"), 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS)


@second_method(lambda r, d: mp_int.bias_representation(r, d, lambda n1, K, e: _representation_at(d, n1, K, e)))
def check_bias_representation(density: str) -> CheckResult:
    """E[psi~_{rho_hat,R}] - dJ_eps/dK = int_{S_K(R)} Delta psi [rho + rho_bar] db (no radius correction: pairing with rho on any
    symmetric interval is unbiased)."""
    st = setup(density)
    worst = None
    em = 0.0
    for c in event_cases(density):
        for K in bias_gains(st):
            K = float(K)
            for eps in EPS_GRID:
                g = float(numerics.grad(st.rho, K, eps))
                val = _plugin_expectation(st, c, K, eps) - g
                ref = sym_integral(_bias_integrand(st, c, K, eps, "full"), 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS)
                worst = worse_error(worst, val, ref, max(1.0, abs(ref)), f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
                em = max(em, abs(float(plugin_moments(st, c, K, eps).mean) - g - ref))
    if worst is None:
        worst = (0.0, 0.0, 0.0, "no n1 in the event")
    return equality_result("bias_representation", density, f"{_B} (proof): beta(K) = int_{{S_K(R)}} Delta psi [rho + rho(2b_sing - b)] db",
                           worst, 1e-9, "E[psi~_(rho_hat,R)] (graded rule, panels <= h/32) - numerics.grad vs the integral of Delta psi (rho + rho_bar)",
                           "relative to max(1, |beta|); the graded rule is converged to ~1e-11 on the KDE integrands",
                           detail=skipped(density) + f"; numerics.estimator_moments('plugin').mean - grad differs from the integral by up to {em:.2g} "
                           "(its panels do not resolve the KDE's kinks)")


@second_method(mp_kde.bias_parity)
def check_bias_parity(density: str) -> CheckResult:
    """int Delta psi_e rho_tilde ds = 0 (odd), so beta = int_{-R}^R Delta psi_o rho_tilde ds."""
    st = setup(density)

    def at(c, K, eps):
        K = float(K)
        fe = _bias_integrand(st, c, K, eps, "even")
        sc = eps / abs(K)
        pos = one_sided(fe, 0.0, st.R, sc, 1.0, c.est.h / KDE_PANELS)
        neg = one_sided(fe, 0.0, st.R, sc, -1.0, c.est.h / KDE_PANELS)
        return pos + neg, 0.0, max(abs(pos), 1e-300), f"n1={c.n1}, K={K:.6g}, eps={eps:g}"
    worst = sweep_error(at, event_cases(density), bias_gains(st), EPS_GRID, empty=(0.0, 0.0, 0.0, "no n1 in the event"))
    return equality_result("bias_parity", density, f"{_B} (proof): Delta psi_e rho_tilde is odd, integrates to 0; beta = int Delta psi_o rho_tilde ds",
                           worst, 1e-9, "graded Gauss-Legendre on [-R, 0] and [0, R] (same nodes reflected)",
                           "Delta is odd only to rounding: weight_discrepancy evaluates rho_hat at b and at the float 2b_s - b",
                           detail=skipped(density) + "; error relative to the half-line integral")


def _delta_bound_at(density: str, n1: int, K: float, eps: float) -> tuple[float, float]:
    st, c = setup(density), kde_case(density, n1)
    beta = sym_integral(_bias_integrand(st, c, K, eps, "odd"), 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS)
    integ = sym_integral(lambda s: s * s / (K * K * s * s + eps * eps), 0.0, st.R, eps / abs(K))
    return abs(beta), 2 * st.rho_max * delta_constant(st) * nu_on_pairs(c, st, K)[1] * integ


@second_method(lambda r, d: mp_int.bias_delta_bound(r, d, lambda n1, K, e: _delta_bound_at(d, n1, K, e)))
def check_bias_delta_bound(density: str) -> CheckResult:
    """|beta| <= 2 ||rho||_inf C_Delta nu' int_{-R}^R s^2/(K^2 s^2 + eps^2) ds (rho_tilde <= 2||rho||, |Delta| <= C_Delta nu'|s|)."""
    st = setup(density)
    cd = delta_constant(st)

    def at(c, K):
        K = float(K)
        _, nup = nu_on_pairs(c, st, K)
        rows = []
        for eps in EPS_GRID:
            beta = sym_integral(_bias_integrand(st, c, K, eps, "odd"), 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS)
            integ = sym_integral(lambda s: s * s / (K * K * s * s + eps * eps), 0.0, st.R, eps / abs(K))
            rows.append((abs(beta), 2 * st.rho_max * cd * nup * integ, f"n1={c.n1}, K={K:.6g}, eps={eps:g}"))
        return rows
    return bound_result("bias_delta_bound", density, f"{_B} (proof): |beta(K)| <= 2 ||rho||_inf C_Delta nu' int_{{-R}}^R s^2/(K^2 s^2+eps^2) ds",
                        sweep_ratio(at, event_cases(density), bias_gains(st), empty=NO_EVENT), "graded Gauss-Legendre",
                        detail=skipped(density) + f"; C_Delta = {cd:.6g}")


@second_method(mp_kde.bias_arctan_integral)
def check_bias_arctan_integral(density: str) -> CheckResult:
    """int_{-R}^R s^2/(K^2 s^2+eps^2) ds = 2R/K^2 - (2 eps/|K|^3) arctan(|K|R/eps) <= 2R/K^2."""
    st = setup(density)
    worst = None
    ok_le = True
    for K in st.gains:
        K = float(K)
        for eps in EPS_GRID:
            q = quad_pieces(lambda s: s * s / (K * K * s * s + eps * eps), 0.0, -st.R, st.R, eps / abs(K))
            closed = 2 * st.R / K ** 2 - 2 * eps / abs(K) ** 3 * math.atan(abs(K) * st.R / eps)
            ok_le = ok_le and closed <= 2 * st.R / K ** 2
            worst = worse_error(worst, q, closed, closed, f"K={K:.6g}, eps={eps:g}")
    r = equality_result("bias_arctan_integral", density, f"{_B} (proof): int s^2/(K^2 s^2+eps^2) ds = 2R/K^2 - 2eps/|K|^3 arctan(|K|R/eps) <= 2R/K^2",
                        worst, INTEGRAL_RTOL, "scipy.integrate.quad (split at +-(eps/|K|) 4^k) vs the closed form", "smooth integrand")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and ok_le)})


def _conclusion_at(density: str, n1: int, K: float, eps: float) -> tuple[float, float]:
    st, c = setup(density), kde_case(density, n1)
    cb = 4 * st.rho_max * delta_constant(st) / st.k_min ** 2
    beta = float(plugin_moments(st, c, K, eps).mean) - float(numerics.grad(st.rho, K, eps))
    return abs(beta), cb * nu_on_pairs(c, st, K)[1] * st.R


@second_method(lambda r, d: mp_int.bias_conclusion(r, d, lambda n1, K, e: _conclusion_at(d, n1, K, e)))
def check_bias_conclusion(density: str, C_beta: Optional[float] = None) -> CheckResult:
    """|E[psi~_{rho_hat,R}] - dJ_eps/dK| <= C_beta nu' R, C_beta = 4 ||rho||_inf C_Delta/K_min^2, eps <= |K| R."""
    st = setup(density)
    cb = 4 * st.rho_max * delta_constant(st) / st.k_min ** 2 if C_beta is None else C_beta

    def at(c, K):
        K = float(K)
        _, nup = nu_on_pairs(c, st, K)
        rows = []
        for eps in EPS_GRID:
            if eps > abs(K) * st.R:
                continue  # outside the proposition's hypothesis eps <= |K| R
            beta = float(plugin_moments(st, c, K, eps).mean) - float(numerics.grad(st.rho, K, eps))
            rows.append((abs(beta), cb * nup * st.R, f"n1={c.n1}, K={K:.6g}, eps={eps:g}"))
        return rows
    return bound_result("bias_conclusion", density, f"{_B}: |E[psi~_(rho_hat,R)] - dJ_eps/dK| <= C_beta nu' R, C_beta = 4||rho|| C_Delta/K_min^2",
                        sweep_ratio(at, event_cases(density), bias_gains(st), empty=NO_EVENT),
                        "numerics.estimator_moments('plugin') - numerics.grad vs the paper's constant",
                        detail=skipped(density) + f"; C_beta = {cb:.6g}; eps > |K| R skipped (outside the hypothesis)")
