"""lem:uniform-PL-constant (Appendix A): mu0 > 0 and L0 < inf uniformly on N_delta x [0, eps0].

Step 1 bounds the two parts of d2J_eps/dK2 = B_eps + I_eps: |v| >= tau|K| at the support edges gives
|B_eps| <= C_B = rho_max (b_max^2 + b_min^2)/(tau (|K*|-delta)^2); I_eps splits into a far region
(|I_far| <= C_I^far = (b_max-b_min) sup|g| / ((|K*|-delta)^2 tau/2)) and a near region whose Taylor
expansion of g (= 2 b rho + b^2 rho') has an odd constant term (= 0), a closed-form linear term and a
quadratic remainder <= ||g''|| R^2/(2(|K*|-delta)^2).  Step 2: L0 := C_B + C_I^near + C_I^far and joint
continuity at eps = 0; Step 3: mu0 > 0.  Each step is checked on the N_delta grid (numerics, graded
Gauss-Legendre, scipy quad).

Example
-------
>>> r = check_pl_boundary_bound("D2")
>>> r.passed, r.ref.startswith("lem:uniform-PL-constant")
(True, True)
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

import numerics
from proofs_checks.basin import (BOUND_RTOL, DELTA, EPS0, EPS_GRID, INTEGRAL_RTOL, PARITY_RTOL, QUAD_ABS, Setup, hess_g,
                                 hess_g1, setup, zone)
from proofs_checks.references.graded_gl import graded_nodes, one_sided, sym_integral
from proofs_checks.independent import second_method
from proofs_checks.mp_steps import pl as mp_pl
from proofs_checks.result import CheckResult
from proofs_checks.sweep import (bound_result, check_name, equality_result, sweep_error, sweep_ratio, worse_error,
                                 worse_ratio)

__all__ = [
    "CONTINUITY_FACTOR",
    "check_pl_edge_distance",
    "check_pl_boundary_bound",
    "check_pl_far_bound",
    "check_pl_constant_term",
    "check_pl_linear_term",
    "check_pl_quadratic_term",
    "check_pl_near_decomposition",
    "check_pl_L0_bound",
    "check_pl_joint_continuity",
    "check_pl_mu0_positive",
]


#: joint continuity at eps = 0: sup_K |H(K, eps) - H(K, 0)| at the smallest eps may be up to this factor times the
#: leading O(eps) term pi sup|g'| eps / K_min^3 (proofs_checks.hessian_decomposition.check_hessian_eps_rate: (H_eps - H_0)/eps -> pi g'(b_s)/|K|^3)
CONTINUITY_FACTOR = 2.0
_L = "lem:uniform-PL-constant"


def _C_B(st: Setup) -> float:
    return st.rho_max * (st.rho.hi ** 2 + st.rho.lo ** 2) / (st.tau * st.k_min ** 2)


def _C_far(st: Setup) -> float:
    return (st.rho.hi - st.rho.lo) * st.g_sup / (st.k_min * st.k_min * st.tau / 2)


def _C_lin(st: Setup) -> float:
    return 2 * st.g1_sup * st.R / st.k_min ** 2


def _C_quad(st: Setup) -> float:
    return st.g2_sup * st.R ** 2 / (2 * st.k_min ** 2)


def _L0_paper(st: Setup) -> float:
    return _C_B(st) + _C_lin(st) + _C_quad(st) + _C_far(st)


def _near_parts(st: Setup, K: float, eps: float) -> tuple[float, float, float, float]:
    """(I_near, constant, linear, quadratic) of Appendix A Step 1 by graded Gauss-Legendre, s = b - b_s."""
    rho, R = st.rho, st.R
    bs = -1.0 / K
    sc = eps / abs(K)
    kern = lambda s: s / (K * K * s * s + eps * eps)  # noqa: E731  (-(1/K) * K s/(...))
    g0 = float(hess_g(rho, np.array(bs)))
    g1 = float(hess_g1(rho, np.array(bs)))
    I_near = -sym_integral(lambda s: hess_g(rho, bs + s) * kern(s), 0.0, R, sc)
    const = -g0 * sym_integral(kern, 0.0, R, sc)
    lin = -g1 * sym_integral(lambda s: s * kern(s), 0.0, R, sc)
    quad = -sym_integral(lambda s: (hess_g(rho, bs + s) - g0 - s * g1) * kern(s), 0.0, R, sc)
    return I_near, const, lin, quad


@second_method(mp_pl.pl_edge_distance)
def check_pl_edge_distance(density: str) -> CheckResult:
    """Step 1: |v(b_min,K)|, |v(b_max,K)| >= tau |K| >= tau (|K*| - delta) on N_delta."""
    st = setup(density)

    def at(K, e):
        return st.tau * st.k_min, abs(1 + e * K) * (1 + 1e-15), f"K={K:.6g}, b={e}"
    worst = sweep_ratio(at, np.linspace(st.k_star - DELTA, st.k_star + DELTA, 201), (st.rho.lo, st.rho.hi))
    return bound_result("pl_edge_distance", density, f"{_L} (Appendix A, Step 1): |v(b_min,K)|, |v(b_max,K)| >= tau |K| >= tau(|K*| - delta)",
                        worst, "201 gains of N_delta", detail=f"tau = {st.tau:.6g}")


@second_method(mp_pl.pl_boundary_bound)
def check_pl_boundary_bound(density: str, C_B: Optional[float] = None) -> CheckResult:
    """Step 1: |B_eps(K)| <= C_B = rho_max (b_max^2 + b_min^2)/(tau (|K*| - delta)^2), eps in [0, 1]."""
    st = setup(density)
    cb = _C_B(st) if C_B is None else C_B

    def at(eps):
        B = np.asarray(numerics.hessian_parts(st.rho, st.gains, eps).boundary)
        own = np.zeros_like(st.gains)
        for e, sg in ((st.rho.hi, 1.0), (st.rho.lo, -1.0)):
            v = 1 + e * st.gains
            own += sg * float(st.rho.pdf(np.array(e))) * e * e * v / (v * v + eps * eps)
        own /= st.gains
        rows = []
        if np.max(np.abs(B - own)) > 1e-12 * max(1.0, np.max(np.abs(own))):
            rows.append((math.inf, 1.0, f"eps={eps:g}: numerics boundary term != eq. (hess_B)"))
        i = int(np.argmax(np.abs(own)))
        return rows + [(abs(own[i]), cb, f"K={st.gains[i]:.6g}, eps={eps:g}")]
    return bound_result("pl_boundary_bound", density, f"{_L} (Appendix A, Step 1): |B_eps(K)| <= C_B = rho_max(b_max^2+b_min^2)/(tau(|K*|-delta)^2)",
                        sweep_ratio(at, (0.0, *EPS_GRID, 1.0)),
                        "eq. (hess_B) written out here (and numerics.hessian_parts.boundary, to 1e-12) vs C_B", detail=f"C_B = {cb:.6g}")


@second_method(mp_pl.pl_far_bound)
def check_pl_far_bound(density: str) -> CheckResult:
    """Step 1: |I_eps^far(K)| <= C_I^far = (b_max - b_min) sup|g| / ((|K*|-delta)^2 tau/2); |v| >= |K| R on the far region."""
    st = setup(density)
    cf = _C_far(st)

    def at(K, eps):
        K = float(K)
        bs, _, sm, sp = zone(st, K)

        def f(b: float) -> float:
            v = 1 + b * K
            return float(hess_g(st.rho, np.array(b)) * v / (v * v + eps * eps))
        val = 0.0
        if bs - st.R > st.rho.lo:
            val += scipy.integrate.quad(f, st.rho.lo, bs - st.R, epsabs=1e-13, epsrel=1e-12)[0]
        if bs + st.R < st.rho.hi:
            val += scipy.integrate.quad(f, bs + st.R, st.rho.hi, epsabs=1e-13, epsrel=1e-12)[0]
        return abs(val / K), cf, f"K={K:.6g}, eps={eps:g}"
    return bound_result("pl_far_bound", density, f"{_L} (Appendix A, Step 1): |I_eps^far(K)| <= C_I^far = (b_max-b_min) sup|g| / ((|K*|-delta) (|K*|-delta) tau/2)",
                        sweep_ratio(at, st.gains, (0.0, *EPS_GRID)), "scipy.integrate.quad of the far region (R = tau/2)",
                        detail=f"C_I^far = {cf:.6g}")


@second_method(mp_pl.pl_constant_term)
def check_pl_constant_term(density: str) -> CheckResult:
    """Step 1: -g(b_s)/K int_{-R}^{R} K s/(K^2 s^2 + eps^2) ds = 0 (odd parity), every eps."""
    st = setup(density)

    def at(K, eps):
        K = float(K)
        x, w = graded_nodes(0.0, st.R, eps / abs(K))
        f = K * x / (K * K * x * x + eps * eps)
        pos, neg = float(np.sum(w * f)), float(np.sum(w * (-f)))
        return pos + neg, 0.0, pos, f"K={K:.6g}, eps={eps:g}"
    return equality_result("pl_constant_term", density, f"{_L} (Appendix A, Step 1): constant term int_{{-R}}^R K s/(K^2 s^2+eps^2) ds = 0",
                           sweep_error(at, st.gains, EPS_GRID), PARITY_RTOL, "graded Gauss-Legendre on [-R, 0] and [0, R]",
                           "odd parity; error relative to int_0^R", detail="the two half-integrals are exact negatives up to rounding")


@second_method(mp_pl.pl_linear_term)
def check_pl_linear_term(density: str, bound: Optional[float] = None) -> CheckResult:
    """Step 1: linear term = -g'(b_s)/K^2 [2R - (2 eps/|K|) arctan(|K| R/eps)] (closed form), bounded by 2 sup|g'| R/(|K*|-delta)^2."""
    st = setup(density)
    cl = _C_lin(st) if bound is None else bound
    worst_eq, worst_b = None, None
    for K in st.gains:
        K = float(K)
        bs = -1.0 / K
        for eps in EPS_GRID:
            _, _, lin, _ = _near_parts(st, K, eps)
            g1 = float(hess_g1(st.rho, np.array(bs)))
            closed = -g1 / K ** 2 * (2 * st.R - 2 * eps / abs(K) * math.atan(abs(K) * st.R / eps))
            worst_eq = worse_error(worst_eq, lin, closed, max(1.0, abs(closed)), f"K={K:.6g}, eps={eps:g}")
            worst_b = worse_ratio(worst_b, abs(closed), cl, f"K={K:.6g}, eps={eps:g}")
    r = bound_result("pl_linear_term", density, f"{_L} (Appendix A, Step 1): linear term = -g'(b_s)/K^2 [2R - 2 eps/|K| arctan(|K|R/eps)], |.| <= 2 sup|g'| R/(|K*|-delta)^2",
                     worst_b, "closed form vs graded Gauss-Legendre; bound from sup|g'| (20001 points)",
                     detail=f"closed form vs quadrature: max rel err {worst_eq[2]:.2g} at {worst_eq[3]}; bound = {cl:.6g}")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and worst_eq[2] <= INTEGRAL_RTOL)})


@second_method(mp_pl.pl_quadratic_term)
def check_pl_quadratic_term(density: str, bound: Optional[float] = None) -> CheckResult:
    """Step 1: |int_{-R}^R r(s) s/(K^2 s^2 + eps^2) ds| <= ||g''|| R^2/(2 (|K*|-delta)^2)."""
    st = setup(density)
    cq = _C_quad(st) if bound is None else bound

    def at(K, eps):
        _, _, _, q = _near_parts(st, float(K), eps)
        return abs(q), cq + QUAD_ABS, f"K={K:.6g}, eps={eps:g}"
    return bound_result("pl_quadratic_term", density, f"{_L} (Appendix A, Step 1): quadratic remainder <= ||g''|| R^2/(2(|K*|-delta)^2)",
                        sweep_ratio(at, st.gains, EPS_GRID),
                        "graded Gauss-Legendre of r(s) s/(K^2 s^2+eps^2), r = g(b_s+s) - g(b_s) - s g'(b_s)",
                        detail=f"bound = {cq:.6g}; ||g''|| = {st.g2_sup:.6g}")


@second_method(mp_pl.pl_near_decomposition)
def check_pl_near_decomposition(density: str) -> CheckResult:
    """Step 1: I_near = constant + linear + quadratic (Taylor split), and I_eps = I_near + I_far = numerics' I_eps."""
    st = setup(density)

    def at(K, eps):
        K = float(K)
        bs = -1.0 / K
        In, c, l, q = _near_parts(st, K, eps)
        far = 0.0
        f = lambda s: hess_g(st.rho, bs + s) * s / (K * K * s * s + eps * eps)  # noqa: E731
        _, _, sm, sp = zone(st, K)
        if sp > st.R:
            far -= one_sided(f, st.R, sp, eps / abs(K), 1.0)
        if sm > st.R:
            far -= one_sided(f, st.R, sm, eps / abs(K), -1.0)
        Inum = float(numerics.hessian_parts(st.rho, K, eps).integral)
        return [(In, c + l + q, max(1.0, abs(In)), f"K={K:.6g}, eps={eps:g} (Taylor split)"),
                (In + far, Inum, max(1.0, abs(Inum)), f"K={K:.6g}, eps={eps:g} (I_near + I_far vs numerics I_eps)")]
    return equality_result("pl_near_decomposition", density, f"{_L} (Appendix A, Step 1): I_eps = I_near + I_far, I_near = constant + linear + quadratic",
                           sweep_error(at, st.gains, EPS_GRID), INTEGRAL_RTOL, "graded Gauss-Legendre pieces vs numerics.hessian_parts.integral",
                           "bounded integrands after the odd pairing")


@second_method(mp_pl.pl_L0_bound)
def check_pl_L0_bound(density: str) -> CheckResult:
    """Step 2: |d2J_eps/dK2| <= L0 := C_B + C_I^near + C_I^far on N_delta x [0, 1]."""
    st = setup(density)
    L0 = _L0_paper(st)

    def at(eps):
        H = np.abs(np.asarray(numerics.hessian(st.rho, st.gains, eps)))
        i = int(np.argmax(H))
        return H[i], L0, f"K={st.gains[i]:.6g}, eps={eps:g}"
    return bound_result("pl_L0_bound", density, f"{_L} (Appendix A, Step 2): |d2J_eps/dK2| <= L0 := C_B + C_I^near + C_I^far on N_delta x [0,1]",
                        sweep_ratio(at, (0.0, *EPS_GRID, 1.0)), "numerics.hessian on the grid vs the paper's L0",
                        detail=f"L0 (paper) = {L0:.6g} = C_B {_C_B(st):.4g} + lin {_C_lin(st):.4g} + quad {_C_quad(st):.4g} + far {_C_far(st):.4g}; "
                        f"max Hessian (numerics.local_constants) = {st.L0:.6g}")


@second_method(mp_pl.pl_joint_continuity)
def check_pl_joint_continuity(density: str) -> CheckResult:
    """Step 2: (K, eps) -> d2J_eps/dK2 jointly continuous at eps = 0: sup_K |H(K, eps) - H(K, 0)| -> 0."""
    st = setup(density)
    H0 = np.asarray(numerics.hessian(st.rho, st.gains, 0.0))
    sups = [float(np.max(np.abs(np.asarray(numerics.hessian(st.rho, st.gains, e)) - H0))) for e in EPS_GRID]
    mono = all(sups[i + 1] <= sups[i] for i in range(len(sups) - 1))
    tol = CONTINUITY_FACTOR * math.pi * st.g1_sup * min(EPS_GRID) / st.k_min ** 3
    return CheckResult(name=check_name("pl_joint_continuity", density), ref=f"{_L} (Appendix A, Step 2): joint continuity of d2J_eps/dK2 at eps = 0",
                       reference=0.0, value=sups[-1], error=sups[-1], tolerance=tol, passed=bool(mono and sups[-1] <= tol),
                       method="numerics.hessian at eps in {1e-1, 1e-3, 1e-6} vs the finite part at eps = 0, sup over the N_delta grid",
                       reason="decreasing in eps, and at eps = 1e-6 within 2x the leading O(eps) term pi sup|g'| eps/K_min^3", error_kind="abs",
                       detail="sup_K |H_eps - H_0| = " + ", ".join(f"{s:.3g} (eps={e:g})" for s, e in zip(sups, EPS_GRID)))


@second_method(mp_pl.pl_mu0_positive)
def check_pl_mu0_positive(density: str) -> CheckResult:
    """Step 3: mu0 := inf_{N_delta x [0, eps0]} d2J_eps/dK2 > 0 (eps0 = 0.1), and the grid minimum >= mu0."""
    st = setup(density)
    mins = [float(np.min(np.asarray(numerics.hessian(st.rho, st.gains, e)))) for e in (0.0, *EPS_GRID)]
    gmin = min(mins)
    ok = st.mu0 > 0 and gmin >= st.mu0 * (1 - BOUND_RTOL)
    return CheckResult(name=check_name("pl_mu0_positive", density), ref=f"{_L} (Appendix A, Step 3): mu0 = inf d2J_eps/dK2 over N_delta x [0, eps0] > 0",
                       reference=st.mu0, value=gmin, error=gmin / st.mu0 if st.mu0 > 0 else math.inf, tolerance=1 - BOUND_RTOL,
                       passed=bool(ok), method="numerics.local_constants(rho, 0.14, eps0=0.1).mu0 (Brent-refined) vs the grid minimum",
                       reason="mu0 > 0, and no grid value below the infimum", error_kind="ratio",
                       detail=f"H(K*) = {st.H_star:.6g}; eps0 = {EPS0}")
