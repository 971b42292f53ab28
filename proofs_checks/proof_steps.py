r"""Proof steps of sections 3-5 and Appendix A, each displayed step checked on its own (issue item "Proof steps").

Every check is ``check_<name>(density) -> CheckResult`` for a paper density name ("D1", "D2", "D3"); its
``ref`` starts with the paper label the step belongs to, followed by the step.  The grid: gains K on
N_delta = [K* - delta, K* + delta] (delta = 0.14, plus the gain whose pole is the support midpoint when it lies
in N_delta: there D2's rho_min(K) = 0), eps in {1e-1, 1e-3, 1e-6}; the constants are the paper's, computed
from their definitions:

* tau = min_{N_delta} min(b_sing - b_min, b_max - b_sing) (the largest tau of lem:uniform-PL-constant(a)),
  R = tau/2, I = [b_min + tau/2, b_max - tau/2], K_min = |K*| - delta;
* M_S(K) = ||h'||_inf / (|K| rho_min(K)), h = b rho, rho_min(K) = min_{|s|<=delta_K} (rho(b_s+s)+rho(b_s-s))/2
  (prop:unbiased-variance-psi-tilde(c)); = inf where rho_min(K) = 0 (D2 at b_s = 1);
* C_B = rho_max (b_max^2 + b_min^2)/(tau (|K*|-delta)^2), C_I^far = (b_max-b_min) sup|g|/((|K*|-delta)^2 tau/2),
  linear-term bound 2 sup|g'| R/(|K*|-delta)^2, quadratic bound ||g''|| R^2/(2(|K*|-delta)^2),
  L0 := C_B + C_I^near + C_I^far (Appendix A, g = 2 b rho + b^2 rho');
* C_Delta = (||rho||_I + ||rho'||_I)/rho_min^2 (lem:pointwise-bound-delta: C/(2 rho_min^2) with
  C = 2(||rho|| + ||rho'||)), C_beta = 4 ||rho||_inf C_Delta / K_min^2 (prop:uniform-bias-bound),
  M_S^hat = 2(||h||_{C^1(I)} + nu + b_max nu')/(|K| rho_min) (the "2||h||_{C^1} + O(nu')" of
  prop:uniform-variance-bound, with the O(nu') made explicit: ||h_hat'|| <= ||h'|| + nu + b_max nu'),
  C_sigma = 2 b_max^2 ||rho||_inf / K_min^2 + 2 R^2 ||rho||_inf M_S^hat^2 (its "+ O(1)" made explicit).

rho_min in the KDE lemmas.  The paper's event "nu <= rho_min/4" uses rho_min(K) of prop (c), a minimum over
|s| <= delta_K; but Delta lives on S_K(R) ⊂ I and nu is a sup over I only.  The checks use
rho_min := min_I rho (<= min over S_K(R) for every K of N_delta, so every step of the proofs goes through with
it) and report the literal inf_{N_delta} rho_min(K) in ``detail`` (0 for D2: with it the event is empty).

KDE-dependent steps use rho_hat = order-2 (biweight) KDE with Algorithm 2's bandwidth from seeded samples
(SeedSequence([KDE_SEED, density index, n1])) of n1 in {1e3, 1e4, 1e5}; nu, nu' = sup_I |rho_hat - rho|,
|rho_hat' - rho'| (numerics.kde.sup_errors on 8001 points, raised to the largest error at every point where a
step evaluates rho_hat, so a step's bound in nu, nu' is never undercut by the grid).  Each step is checked at the
n1 where the event hypotheses (nu <= rho_min/4, nu <= nu') hold; ``detail`` lists the n1 where they fail.

Bounds are reported as ``error = max LHS/RHS`` (``error_kind = "ratio"``) with ``tolerance = 1 + BOUND_RTOL``;
identities as an absolute or relative difference.  Reference sides: integrals by the graded Gauss-Legendre rule
of this module (a different rule from numerics' parity-shell quadrature and estimator moments), closed forms
written out here, or scipy.integrate.quad.

Example
-------
>>> from proofs_checks.proof_steps import check_pl_boundary_bound
>>> r = check_pl_boundary_bound("D2")
>>> r.passed, r.ref.startswith("lem:uniform-PL-constant")
(True, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Optional, Sequence

import numpy as np
import scipy.integrate
import scipy.optimize

import numerics
from numerics.basin import pole_margin
from numerics.estimators import estimator_moments, paired_psi, plugin_paired_psi, weight_discrepancy
from numerics.kde import KDE, algorithm2_bandwidth, kde, sup_errors
from numerics.plugin import algorithm2_parameters, plugin_pv_gradient, plugin_pv_hessian
from proofs_checks.result import CheckResult

__all__ = [
    "ALL_CHECKS",
    "run_all",
    "DELTA",
    "EPS_GRID",
    "N1_GRID",
    "Setup",
    "setup",
    # prop:unbiased-variance-psi-tilde
    "check_unbiased_split",
    "check_unbiased_involution",
    "check_unbiased_half_sum",
    "check_unbiased_reflection",
    "check_closed_form_sum",
    "check_closed_form_tildepsi",
    "check_pointwise_mvt",
    "check_pointwise_ms_bound",
    "check_variance_paired_zone",
    "check_variance_unpaired_zone",
    "check_variance_sigma2_bound",
    "check_sigma_star_sup",
    # lem:uniform-PL-constant (Appendix A)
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
    # thm:uniform-epsilon-pl-inequality
    "check_plineq_taylor",
    "check_plineq_mvt",
    "check_plineq_chain",
    "check_plineq_conclusion",
    # lem:persistence-regularized-minimizer
    "check_persistence_sign_change",
    "check_persistence_far_identity",
    "check_persistence_linear_term",
    "check_persistence_quadratic_term",
    "check_persistence_ck",
    "check_persistence_gap_bound",
    # lem:pointwise-bound-delta
    "check_kde_event",
    "check_delta_numerator",
    "check_delta_rho_hat_min",
    "check_delta_rho_hat_min_literal",
    "check_delta_nprime_bound",
    "check_delta_nprime_merged",
    "check_delta_denominator",
    "check_delta_conclusion",
    # prop:uniform-bias-bound
    "check_bias_representation",
    "check_bias_parity",
    "check_bias_delta_bound",
    "check_bias_arctan_integral",
    "check_bias_conclusion",
    # prop:uniform-variance-bound
    "check_pvar_second_moment_split",
    "check_pvar_ms_hat",
    "check_pvar_paired_zone",
    "check_pvar_unpaired_domain",
    "check_pvar_unpaired_bound",
    "check_pvar_conclusion",
    # prop:plug-and-solve-rate
    "check_pas_ift",
    "check_pas_derivative_floor",
    "check_pas_J_bound",
    "check_pas_mse",
    # thm:total-sample-complexity-pl-basin
    "check_budget_descent_lemma",
    "check_budget_projection",
    "check_budget_step3",
    "check_budget_worst_case",
    "check_budget_unroll",
    "check_budget_delta_init",
    "check_budget_floors",
    "check_budget_regularization_bias",
]

#: half-width of N_delta (the brief; the section 6 basin)
DELTA = 0.14
#: eps values where eps enters a step
EPS_GRID = (1e-1, 1e-3, 1e-6)
#: eps_0 of lem:uniform-PL-constant for mu0/L0: the largest eps of the grid
EPS0 = 0.1
#: KDE sample sizes
N1_GRID = (1000, 10000, 100000)
#: gains per grid of N_delta
N_GAINS = 9
#: root of the KDE seeds (SeedSequence([KDE_SEED, density index, n1]))
KDE_SEED = 20240517
#: kernel order of the KDE (s = 2: the biweight, nonnegative)
S_ORDER = 2
#: a bound LHS <= RHS is accepted up to this relative slack: float64 rounding of both sides (~1e-15) and the
#: 1e-12 relative accuracy of the quadratures entering either side
BOUND_RTOL = 1e-9
#: identities between two quadratures of a bounded integrand (20-point graded Gauss-Legendre vs numerics):
#: both are good to ~1e-13 relative; 1e-10 leaves room for the cancellation in odd integrands
INTEGRAL_RTOL = 1e-10
#: an integral that vanishes by odd parity is compared with the integral of the absolute integrand
PARITY_RTOL = 1e-11
#: absolute floor of a quadrature bound whose right side can be 0 (D1: g'' = f'' = 0): the rule's rounding on
#: integrands of size <= 1/eps cancels to ~1e-12
QUAD_ABS = 1e-11
#: float64 identities evaluated pointwise (products and sums of O(1) numbers; eps-scale cancellations excluded)
POINT_RTOL = 1e-11
#: joint continuity at eps = 0: sup_K |H(K, eps) - H(K, 0)| at the smallest eps may be up to this factor times the
#: leading O(eps) term pi sup|g'| eps / K_min^3 (proofs_checks.asymptotics: (H_eps - H_0)/eps -> pi g'(b_s)/|K|^3)
CONTINUITY_FACTOR = 2.0
#: panels of a KDE integrand: at most h / KDE_PANELS wide (resolves the n1 kinks of rho_hat''; measured converged
#: to ~1e-11 against h/256 at n1 = 1e4)
KDE_PANELS = 32
#: numerics.estimator_moments with a KDE plug-in: its panels do not resolve rho_hat's kinks (measured 2.4e-7 relative
#: on E[psi~^2] and 4e-7 absolute on E[psi~] at n1 = 1e4); used where estimator_moments is the value side
MOMENTS_KDE_RTOL = 1e-5
#: Monte-Carlo-free expectations in the plug-and-solve MSE check: seeds per n1
PAS_SEEDS = 6
#: eta values of the budget (Step 5) checks
ETA_GRID = (1e-2, 1e-3)
#: section-6 Algorithm 2 constants (c_R, c_1, c_h) used for the Step 5 budget (numerics.plugin.SECTION6_ALG2_CONSTANTS)
C_R, C_1, C_H = 0.6, 0.5, 1.0

_DENSITY_INDEX = {"D1": 1, "D2": 2, "D3": 3, "D4": 4, "SM5": 5}


# =============================================================================
# quadrature (the reference rule of this module)
# =============================================================================
_GL_X, _GL_W = np.polynomial.legendre.leggauss(20)


def _graded_nodes(a: float, b: float, scale: float, ratio: float = 0.5, max_width: Optional[float] = None) -> tuple[np.ndarray, np.ndarray]:
    """Nodes/weights of a composite 20-point Gauss-Legendre rule on [a, b] (0 <= a < b) graded geometrically toward
    s = 0 down to ``scale``/1e3 (an eps-scale peak at s ~ scale is resolved by panels of its own width); panels wider
    than ``max_width`` are subdivided (a KDE integrand has n1 kinks of rho_hat'': panels of h/32 resolve them)."""
    floor = max(scale * 1e-3, 1e-300)
    pts = [b]
    x = b
    while x * ratio > max(a, floor):
        x *= ratio
        pts.append(x)
    pts.append(a)
    pts = np.array(sorted(set(pts)))
    if max_width is not None:
        cuts = [pts[:1]]
        for p, q in zip(pts[:-1], pts[1:]):
            m = int(math.ceil((q - p) / max_width))
            cuts.append(p + (q - p) * np.arange(1, m + 1) / m)
        pts = np.concatenate(cuts)
    lo, hi = pts[:-1], pts[1:]
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    return (mid[:, None] + half[:, None] * _GL_X).ravel(), (half[:, None] * _GL_W).ravel()


def _sym_integral(f: Callable[[np.ndarray], np.ndarray], a: float, b: float, scale: float, max_width: Optional[float] = None) -> float:
    """int_{-b}^{-a} f + int_a^b f (s-variable, graded toward 0), f vectorized."""
    x, w = _graded_nodes(a, b, scale, max_width=max_width)
    return float(np.sum(w * f(x)) + np.sum(w * f(-x)))


def _one_sided(f: Callable[[np.ndarray], np.ndarray], a: float, b: float, scale: float, sign: float,
               max_width: Optional[float] = None) -> float:
    x, w = _graded_nodes(a, b, scale, max_width=max_width)
    return float(np.sum(w * f(sign * x)))


def _quad_pieces(f: Callable[[float], float], center: float, a: float, b: float, scale: float) -> float:
    """scipy.integrate.quad of f over [a, b], split at center +- scale * 4^k (an eps-scale peak at center)."""
    cuts = {a, b, center}
    x = scale
    while x < max(center - a, b - center):
        for c in (center - x, center + x):
            if a < c < b:
                cuts.add(c)
        x *= 4.0
    pts = sorted(cuts)
    return float(sum(scipy.integrate.quad(f, p, q, epsabs=1e-13, epsrel=1e-12, limit=200)[0] for p, q in zip(pts[:-1], pts[1:]) if q > p))


# =============================================================================
# setup: density, K*, grids, the paper's constants
# =============================================================================
@dataclass(frozen=True)
class Setup:
    """Per-density data: K*, N_delta grid, tau, R, I and the norms entering the paper's constants."""

    name: str
    rho: numerics.Density
    k_star: float
    b_star: float
    gains: np.ndarray
    tau: float
    R: float
    interval: tuple[float, float]
    k_min: float
    rho_max: float
    rho_inf_I: float
    drho_inf_I: float
    rho_min_I: float
    rho_min_literal: float
    h_prime_sup: float
    h_c1_I: float
    g_sup: float
    g1_sup: float
    g2_sup: float
    mu0: float
    L0: float
    H_star: float


def _rho2(rho: numerics.Density, b: np.ndarray, d: float = 1e-5) -> np.ndarray:
    return (rho.dpdf(b + d) - rho.dpdf(b - d)) / (2 * d)


def _rho3(rho: numerics.Density, b: np.ndarray, d: float = 1e-3) -> np.ndarray:
    return (rho.dpdf(b + d) - 2 * rho.dpdf(b) + rho.dpdf(b - d)) / (d * d)


def _g(rho: numerics.Density, b: np.ndarray) -> np.ndarray:
    return 2 * b * rho.pdf(b) + b * b * rho.dpdf(b)


def _g1(rho: numerics.Density, b: np.ndarray) -> np.ndarray:
    return 2 * rho.pdf(b) + 4 * b * rho.dpdf(b) + b * b * _rho2(rho, b)


def _g2(rho: numerics.Density, b: np.ndarray) -> np.ndarray:
    return 6 * rho.dpdf(b) + 6 * b * _rho2(rho, b) + b * b * _rho3(rho, b)


def _rho_min_K(rho: numerics.Density, K: float, radius: Optional[float] = None) -> float:
    """min_{|s| <= radius} (rho(b_s+s) + rho(b_s-s))/2; radius = delta_K (prop (c)) by default."""
    bs = -1.0 / K
    dk = min(bs - rho.lo, rho.hi - bs) if radius is None else radius
    s = np.linspace(0.0, dk, 4001)
    return float(np.min(0.5 * (rho.pdf(np.clip(bs + s, rho.lo, rho.hi)) + rho.pdf(np.clip(bs - s, rho.lo, rho.hi)))))


@lru_cache(maxsize=None)
def setup(name: str) -> Setup:
    """Constants of the paper for density ``name`` on N_delta (see the module docstring)."""
    rho = numerics.paper_density(name)
    ks = numerics.k_star(rho)
    K0 = float(ks.k_star)
    gains = np.linspace(K0 - DELTA, K0 + DELTA, N_GAINS)
    kmid = -2.0 / (rho.lo + rho.hi)
    if K0 - DELTA <= kmid <= K0 + DELTA:
        gains = np.sort(np.append(gains, kmid))
    tau = float(min(pole_margin(rho, K0 - DELTA), pole_margin(rho, K0 + DELTA)))
    R = tau / 2
    I = (rho.lo + tau / 2, rho.hi - tau / 2)
    bI = np.linspace(I[0], I[1], 8001)
    bs_ = np.linspace(rho.lo, rho.hi, 20001)
    bin_ = np.linspace(rho.lo + 2e-3, rho.hi - 2e-3, 20001)  # finite differences stay inside
    hp = np.abs(rho.pdf(bs_) + bs_ * rho.dpdf(bs_))
    hI = bI * rho.pdf(bI)
    hpI = rho.pdf(bI) + bI * rho.dpdf(bI)
    lc = numerics.local_constants(rho, DELTA, EPS0)
    return Setup(
        name=name, rho=rho, k_star=K0, b_star=float(ks.b_sing), gains=gains, tau=tau, R=R, interval=I,
        k_min=abs(K0) - DELTA,
        rho_max=float(np.max(rho.pdf(bs_))),
        rho_inf_I=float(np.max(rho.pdf(bI))),
        drho_inf_I=float(np.max(np.abs(rho.dpdf(bI)))),
        rho_min_I=float(np.min(rho.pdf(bI))),
        rho_min_literal=min(_rho_min_K(rho, float(k)) for k in gains),
        h_prime_sup=float(np.max(hp)),
        h_c1_I=float(max(np.max(np.abs(hI)), np.max(np.abs(hpI)))),
        g_sup=float(np.max(np.abs(_g(rho, bs_)))),
        g1_sup=float(np.max(np.abs(_g1(rho, bin_)))),
        g2_sup=float(np.max(np.abs(_g2(rho, bin_)))),
        mu0=float(lc.mu0), L0=float(lc.L0), H_star=float(ks.hessian),
    )


def _psi(b: np.ndarray, K: float, eps: float) -> np.ndarray:
    v = 1.0 + b * K
    return b * v / (v * v + eps * eps)


def _psi_s(s: np.ndarray, K: float, eps: float) -> np.ndarray:
    """psi at b_s + s with 1 + bK = K s exactly."""
    bs = -1.0 / K
    return (bs + s) * K * s / (K * K * s * s + eps * eps)


# =============================================================================
# result helpers
# =============================================================================
def _name(short: str, density: str) -> str:
    return f"proof_steps.{short}[{density}]"


def _bound(short: str, density: str, ref: str, worst: tuple[float, float, str], method: str, reason: str = "",
           detail: str = "", tol: float = 1.0 + BOUND_RTOL) -> CheckResult:
    """worst = (lhs, rhs, where) at the largest ratio lhs/rhs."""
    lhs, rhs, where = worst
    ratio = lhs / rhs if rhs not in (0.0, math.inf) else (0.0 if rhs == math.inf or lhs <= 0 else math.inf)
    if math.isnan(ratio):
        ratio = math.inf
    return CheckResult(name=_name(short, density), ref=ref, reference=rhs, value=lhs, error=ratio, tolerance=tol,
                       passed=bool(ratio <= tol), method=method, reason=reason or "a bound: LHS/RHS <= 1 up to rounding",
                       error_kind="ratio", detail=(f"worst at {where}; " + detail).strip("; "))


def _worse(cur: Optional[tuple[float, float, str]], lhs: float, rhs: float, where: str) -> tuple[float, float, str]:
    def r(t: tuple[float, float, str]) -> float:
        if t[1] == math.inf:
            return 0.0
        return t[0] / t[1] if t[1] > 0 else (math.inf if t[0] > 0 else 0.0)

    new = (float(lhs), float(rhs), where)
    return new if cur is None or r(new) > r(cur) else cur


def _equal(short: str, density: str, ref: str, worst: tuple[float, float, float, str], tol: float, method: str,
           reason: str, kind: str = "rel", detail: str = "") -> CheckResult:
    """worst = (value, reference, error, where)."""
    val, refv, err, where = worst
    return CheckResult(name=_name(short, density), ref=ref, reference=refv, value=val, error=err, tolerance=tol,
                       passed=bool(err <= tol), method=method, reason=reason, error_kind=kind,
                       detail=(f"worst at {where}; " + detail).strip("; "))


def _worse_eq(cur, val: float, refv: float, scale: float, where: str, kind: str = "rel"):
    err = abs(val - refv) / (abs(scale) if kind == "rel" and scale != 0 else 1.0)
    new = (float(val), float(refv), float(err), where)
    return new if cur is None or err > cur[2] else cur


# =============================================================================
# prop:unbiased-variance-psi-tilde
# =============================================================================
_P = "prop:unbiased-variance-psi-tilde"


def _zone(st: Setup, K: float) -> tuple[float, float, float, float]:
    """(b_s, delta_K, s_minus, s_plus): the pole, the pairing radius and the distances to b_min, b_max."""
    bs = -1.0 / K
    return bs, min(bs - st.rho.lo, st.rho.hi - bs), bs - st.rho.lo, st.rho.hi - bs


def _N_of(st: Setup, K: float, eps: float) -> Callable[[np.ndarray], np.ndarray]:
    """N(b_s + s) = [rho psi + rho_bar psi_bar]/(rho + rho_bar), literal, in the s variable."""
    rho = st.rho
    bs = -1.0 / K

    def N(s: np.ndarray) -> np.ndarray:
        rp, rm = rho.pdf(bs + s), rho.pdf(bs - s)
        tot = rp + rm
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(tot > 0, (rp * _psi_s(s, K, eps) + rm * _psi_s(-s, K, eps)) / np.where(tot > 0, tot, 1.0),
                            _psi_s(s, K, eps))
    return N


def check_unbiased_split(density: str) -> CheckResult:
    """(a) E[psi~] = int_S N rho db + int_A psi rho db, against numerics.estimator_moments("paired").mean."""
    st = setup(density)
    worst = None
    for K in st.gains:
        bs, dk, sm, sp = _zone(st, float(K))
        for eps in EPS_GRID:
            N = _N_of(st, float(K), eps)
            sc = eps / abs(K)
            iS = _sym_integral(lambda s: N(s) * st.rho.pdf(bs + s), 0.0, dk, sc)
            iA = _one_sided(lambda s: _psi_s(s, float(K), eps) * st.rho.pdf(bs + s), dk, sp, sc, 1.0) if sp > dk else 0.0
            iA += _one_sided(lambda s: _psi_s(s, float(K), eps) * st.rho.pdf(bs + s), dk, sm, sc, -1.0) if sm > dk else 0.0
            m = estimator_moments("paired", st.rho, float(K), eps).mean
            worst = _worse_eq(worst, float(m), iS + iA, max(1.0, abs(iS + iA)), f"K={K:.6g}, eps={eps:g}")
    return _equal("unbiased_split", density, f"{_P} (a) proof: E[psi~] = int_S N rho db + int_A psi rho db", worst,
                  INTEGRAL_RTOL, "graded Gauss-Legendre of the literal split vs numerics.estimator_moments mean",
                  "two quadratures of bounded integrands, ~1e-13 each", detail="error relative to max(1, |E|)")


def check_unbiased_involution(density: str) -> CheckResult:
    """(a) int_S N(b) rho(b) db = int_S N(b) rho(2 b_s - b) db (N symmetric, b -> 2b_s - b has Jacobian 1)."""
    st = setup(density)
    worst = None
    for K in st.gains:
        bs, dk, _, _ = _zone(st, float(K))
        for eps in EPS_GRID:
            N = _N_of(st, float(K), eps)
            sc = eps / abs(K)
            a = _sym_integral(lambda s: N(s) * st.rho.pdf(bs + s), 0.0, dk, sc)
            b = _sym_integral(lambda s: N(s) * st.rho.pdf(bs - s), 0.0, dk, sc)
            worst = _worse_eq(worst, a, b, max(1.0, abs(b)), f"K={K:.6g}, eps={eps:g}")
    return _equal("unbiased_involution", density, f"{_P} (a) proof: int_S N rho db = int_S N rho(2b_sing - b) db", worst,
                  INTEGRAL_RTOL, "graded Gauss-Legendre, both sides", "bounded integrands (N is O(1))")


def check_unbiased_half_sum(density: str) -> CheckResult:
    """(a) int_S N rho = 1/2 int_S [rho psi + rho_bar psi_bar] db."""
    st = setup(density)
    worst = None
    for K in st.gains:
        bs, dk, _, _ = _zone(st, float(K))
        for eps in EPS_GRID:
            N = _N_of(st, float(K), eps)
            sc = eps / abs(K)
            a = _sym_integral(lambda s: N(s) * st.rho.pdf(bs + s), 0.0, dk, sc)
            # the half sum, integrated on each half-line separately (each piece is O(log(1/eps)))
            f = lambda s: 0.5 * (st.rho.pdf(bs + s) * _psi_s(s, float(K), eps) + st.rho.pdf(bs - s) * _psi_s(-s, float(K), eps))  # noqa: E731
            b = _sym_integral(f, 0.0, dk, sc)
            worst = _worse_eq(worst, a, b, max(1.0, abs(b)), f"K={K:.6g}, eps={eps:g}")
    return _equal("unbiased_half_sum", density, f"{_P} (a) proof: int_S N rho db = 1/2 int_S [rho psi + rho_bar psi_bar] db",
                  worst, INTEGRAL_RTOL, "graded Gauss-Legendre, both sides", "the right side cancels O(1/eps) peaks to O(1)")


def check_unbiased_reflection(density: str) -> CheckResult:
    """(a) 1/2 int_S rho psi + 1/2 int_S rho(b') psi(b') db' = int_S rho psi db, and the conclusion E[psi~] = dJ_eps/dK."""
    st = setup(density)
    worst = None
    for K in st.gains:
        bs, dk, _, _ = _zone(st, float(K))
        for eps in EPS_GRID:
            sc = eps / abs(K)
            f = lambda s: st.rho.pdf(bs + s) * _psi_s(s, float(K), eps)  # noqa: E731
            lhs = _sym_integral(lambda s: 0.5 * (f(s) + f(-s)), 0.0, dk, sc)
            rhs = _quad_pieces(lambda b: float(st.rho.pdf(np.array(b)) * _psi(np.array(b), float(K), eps)), bs, bs - dk, bs + dk, sc)
            worst = _worse_eq(worst, lhs, rhs, max(1.0, abs(rhs)), f"K={K:.6g}, eps={eps:g}")
    K = st.k_star
    concl = max(abs(float(estimator_moments("paired", st.rho, K, e).mean) - float(numerics.grad(st.rho, K, e))) for e in EPS_GRID)
    return _equal("unbiased_reflection", density, f"{_P} (a) proof: 1/2 int_S rho psi + 1/2 int_S rho(b') psi(b') db' = int_S rho psi db",
                  worst, 1e-9, "graded Gauss-Legendre (reflected) vs scipy.integrate.quad (direct, split at b_s +- (eps/|K|) 4^k)",
                  "quad of an O(1/eps) peak split into pieces: ~1e-11 absolute per piece",
                  detail=f"conclusion (a) at K*: max_eps |E[psi~] - dJ_eps/dK| = {concl:.3g} (estimator_moments vs numerics.grad)")


def check_closed_form_sum(density: str) -> CheckResult:
    """(b) rho(b_s+s) psi(b_s+s) + rho(b_s-s) psi(b_s-s) = K s [h(b_s+s) - h(b_s-s)]/(K^2 s^2 + eps^2)."""
    st = setup(density)
    worst = None
    for K in st.gains:
        K = float(K)
        bs, dk, _, _ = _zone(st, K)
        s = np.linspace(-dk, dk, 401)
        for eps in EPS_GRID:
            lhs = st.rho.pdf(bs + s) * _psi_s(s, K, eps) + st.rho.pdf(bs - s) * _psi_s(-s, K, eps)
            h = lambda b: b * st.rho.pdf(b)  # noqa: E731
            rhs = K * s * (h(bs + s) - h(bs - s)) / (K * K * s * s + eps * eps)
            # the left side adds two O(|b|/(|K||s|)) terms: its rounding is ~1e-16 times their size
            size = np.abs(st.rho.pdf(bs + s) * _psi_s(s, K, eps)) + np.abs(st.rho.pdf(bs - s) * _psi_s(-s, K, eps)) + 1.0
            err = np.abs(lhs - rhs) / size
            i = int(np.argmax(err))
            worst = _worse_eq(worst, float(lhs[i]), float(rhs[i]), float(size[i]), f"K={K:.6g}, eps={eps:g}, s={s[i]:.4g}")
    return _equal("closed_form_sum", density, f"{_P} (b) proof: rho psi + rho_bar psi_bar = K s [h(b_s+s) - h(b_s-s)]/(K^2 s^2 + eps^2)",
                  worst, POINT_RTOL, "psi with 1 + (b_s +- s)K = +-Ks (as in the proof) vs the closed form", "float64 sums of O(1/eps) terms",
                  detail="error relative to |rho psi| + |rho_bar psi_bar| + 1")


def check_closed_form_tildepsi(density: str) -> CheckResult:
    """(b) eq. (tildepsi_s): numerics.paired_psi against the closed form (evaluated here)."""
    st = setup(density)
    worst = None
    for K in st.gains:
        K = float(K)
        bs, dk, _, _ = _zone(st, K)
        s = np.linspace(-dk, dk, 401)[1:-1]
        for eps in EPS_GRID:
            h = lambda b: b * st.rho.pdf(b)  # noqa: E731
            ref = K * s * (h(bs + s) - h(bs - s)) / ((K * K * s * s + eps * eps) * (st.rho.pdf(bs + s) + st.rho.pdf(bs - s)))
            val = paired_psi(bs + s, K, eps, st.rho)
            err = np.abs(val - ref) / np.maximum(1.0, np.abs(ref))
            i = int(np.argmax(err))
            worst = _worse_eq(worst, float(val[i]), float(ref[i]), max(1.0, abs(float(ref[i]))), f"K={K:.6g}, eps={eps:g}, s={s[i]:.4g}")
    return _equal("closed_form_tildepsi", density, f"{_P} (b): eq. (tildepsi_s) closed form of psi~ on S_K", worst, 1e-9,
                  "numerics.paired_psi vs eq. (tildepsi_s) written out here",
                  "paired_psi uses 1 + BK = K(B - b_s) with b_s = -1/K rounded: a relative 1e-16 in b_s moves s by ~1e-16 and "
                  "psi~ by ~1e-16/eps^2 * s^2 ~ 1e-10 near |s| ~ eps")


def check_pointwise_mvt(density: str) -> CheckResult:
    """(c) |h(b_s+s) - h(b_s-s)| <= 2|s| ||h'||_inf (mean value theorem)."""
    st = setup(density)
    worst = None
    for K in st.gains:
        bs, dk, _, _ = _zone(st, float(K))
        s = np.linspace(dk / 400, dk, 400)
        lhs = np.abs((bs + s) * st.rho.pdf(bs + s) - (bs - s) * st.rho.pdf(bs - s))
        rhs = 2 * s * st.h_prime_sup
        i = int(np.argmax(lhs / rhs))
        worst = _worse(worst, lhs[i], rhs[i], f"K={K:.6g}, s={s[i]:.4g}")
    return _bound("pointwise_mvt", density, f"{_P} (c) proof: |h(b_s+s) - h(b_s-s)| <= 2|s| ||h'||_inf", worst,
                  "grid of s in (0, delta_K]; ||h'||_inf over the support (20001 points)",
                  detail=f"||h'||_inf = {st.h_prime_sup:.6g}")


def check_pointwise_ms_bound(density: str) -> CheckResult:
    """(c) eq. (tildepsi_bound): |psi~(B)| <= |K| s^2/(K^2 s^2 + eps^2) ||h'||/rho_min(K) <= M_S(K) = ||h'||/(|K| rho_min(K))."""
    st = setup(density)
    worst, worst_mid, infs = None, None, []
    for K in st.gains:
        K = float(K)
        bs, dk, _, _ = _zone(st, K)
        rmin = _rho_min_K(st.rho, K)
        ms = math.inf if rmin == 0 else st.h_prime_sup / (abs(K) * rmin)
        if ms == math.inf:
            infs.append(f"K={K:.6g} (b_s={bs:.6g}): rho_min(K) = 0, M_S = inf")
        s = np.linspace(-dk, dk, 801)[1:-1]
        for eps in EPS_GRID:
            val = np.abs(paired_psi(bs + s, K, eps, st.rho))
            with np.errstate(divide="ignore", invalid="ignore"):
                mid = np.abs(K) * s * s / (K * K * s * s + eps * eps) * (st.h_prime_sup / rmin if rmin > 0 else math.inf)
            with np.errstate(divide="ignore", invalid="ignore"):
                i = int(np.argmax(np.nan_to_num(val / mid)))
            worst_mid = _worse(worst_mid, val[i], mid[i], f"K={K:.6g}, eps={eps:g}, s={s[i]:.4g}")
            j = int(np.argmax(mid)) if np.all(np.isfinite(mid)) else 0
            worst = _worse(worst, float(mid[j]), ms, f"K={K:.6g}, eps={eps:g}")
            worst = _worse(worst, float(np.max(val)), ms, f"K={K:.6g}, eps={eps:g} (|psi~| vs M_S)")
    r = _bound("pointwise_ms_bound", density, f"{_P} (c) proof: |psi~| <= |K| s^2/(K^2 s^2+eps^2) ||h'||/rho_min(K) <= ||h'||/(|K| rho_min(K)) = M_S(K)",
               worst, "numerics.paired_psi on 799 points of S_K per (K, eps); M_S from its definition",
               detail=f"first inequality: worst ratio {worst_mid[0] / worst_mid[1] if worst_mid[1] else 0:.6g} at {worst_mid[2]}; "
               + ("; ".join(infs) if infs else "M_S finite on the grid"))
    ok = r.passed and worst_mid[0] <= worst_mid[1] * (1 + BOUND_RTOL)
    return CheckResult(**{**r.as_dict(), "passed": bool(ok)})


def _second_moment_parts(st: Setup, K: float, eps: float) -> tuple[float, float, float]:
    """(int_S psi~^2 rho, int_A psi^2 rho, Pr(S)) by graded Gauss-Legendre."""
    bs, dk, sm, sp = _zone(st, K)
    sc = eps / abs(K)
    tp = lambda s: paired_psi(np.clip(bs + s, st.rho.lo, st.rho.hi), K, eps, st.rho) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
    iS = _sym_integral(tp, 0.0, dk, sc)
    f = lambda s: _psi_s(s, K, eps) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
    iA = (_one_sided(f, dk, sp, sc, 1.0) if sp > dk else 0.0) + (_one_sided(f, dk, sm, sc, -1.0) if sm > dk else 0.0)
    pS = float(st.rho.cdf(bs + dk) - st.rho.cdf(bs - dk))
    return iS, iA, pS


def check_variance_paired_zone(density: str) -> CheckResult:
    """(d) int_S psi~^2 rho db <= M_S(K)^2 Pr(B in S_K)."""
    st = setup(density)
    worst = None
    for K in st.gains:
        K = float(K)
        rmin = _rho_min_K(st.rho, K)
        ms = math.inf if rmin == 0 else st.h_prime_sup / (abs(K) * rmin)
        for eps in EPS_GRID:
            iS, _, pS = _second_moment_parts(st, K, eps)
            worst = _worse(worst, iS, ms * ms * pS, f"K={K:.6g}, eps={eps:g}")
    return _bound("variance_paired_zone", density, f"{_P} (d) proof: int_S psi~^2 rho db <= M_S(K)^2 Pr(B in S_K)", worst,
                  "graded Gauss-Legendre of psi~^2 rho on S_K (numerics.paired_psi) vs the paper's constant")


def check_variance_unpaired_zone(density: str) -> CheckResult:
    """(d) on A_K: inf |1+bK| >= |K| delta_K, |psi| <= |b|/|1+bK| <= sup_A |b/(1+bK)|; int_A psi^2 rho <= sup_A^2."""
    st = setup(density)
    worst = None
    for K in st.gains:
        K = float(K)
        bs, dk, sm, sp = _zone(st, K)
        far = sp if sp > dk else -sm
        if abs(abs(far) - dk) < 1e-14:
            continue  # A_K empty (pole at the midpoint)
        s = np.linspace(dk, abs(far), 400) * np.sign(far)
        b = bs + s
        v = np.abs(1 + b * K)
        worst = _worse(worst, abs(K) * dk, float(np.min(v)) * (1 + 1e-15), f"K={K:.6g} (|K| delta_K vs inf_A |1+bK|)")
        supA = float(np.max(np.abs(b) / v))
        for eps in EPS_GRID:
            ps = np.abs(_psi(b, K, eps))
            i = int(np.argmax(ps / (np.abs(b) / v)))
            worst = _worse(worst, ps[i], float(np.abs(b[i]) / v[i]), f"K={K:.6g}, eps={eps:g}, b={b[i]:.4g}")
            _, iA, _ = _second_moment_parts(st, K, eps)
            worst = _worse(worst, iA, supA ** 2, f"K={K:.6g}, eps={eps:g} (int_A psi^2 rho vs sup_A^2)")
    return _bound("variance_unpaired_zone", density, f"{_P} (d) proof: |psi| <= |b|/|1+bK| <= sup_A |b/(1+bK)| on A_K (inf_A |1+bK| >= |K| delta_K)",
                  worst, "grid of A_K; int_A psi^2 rho by graded Gauss-Legendre")


def check_variance_sigma2_bound(density: str) -> CheckResult:
    """(d) Var[psi~] <= E[psi~^2] <= M_S^2 Pr(S_K) + sup_A |b/(1+bK)|^2 = eq. (sigma2_bound)."""
    st = setup(density)
    worst = None
    for K in st.gains:
        K = float(K)
        bs, dk, sm, sp = _zone(st, K)
        rmin = _rho_min_K(st.rho, K)
        ms = math.inf if rmin == 0 else st.h_prime_sup / (abs(K) * rmin)
        far = sp if sp > dk else -sm
        supA = 0.0 if abs(abs(far) - dk) < 1e-14 else abs((bs + far - np.sign(far) * (abs(far) - dk)) / (K * dk))
        for eps in EPS_GRID:
            m = estimator_moments("paired", st.rho, K, eps)
            worst = _worse(worst, float(m.variance), float(m.second_moment) * (1 + 1e-15), f"K={K:.6g}, eps={eps:g} (Var vs E[psi~^2])")
            worst = _worse(worst, float(m.second_moment), ms * ms * float(st.rho.cdf(bs + dk) - st.rho.cdf(bs - dk)) + supA ** 2,
                           f"K={K:.6g}, eps={eps:g}")
    return _bound("variance_sigma2_bound", density, f"{_P} (d): Var[psi~] <= M_S(K)^2 Pr(B in S_K) + sup_A |b/(1+bK)|^2 (eq. sigma2_bound)",
                  worst, "numerics.estimator_moments('paired') vs the bound from its definition")


def check_sigma_star_sup(density: str) -> CheckResult:
    """(e) sigma_star^2(N_delta) = sup_{N_delta} of eq. (sigma2_bound) < inf (continuity of M_S, sup_A on N_delta)."""
    st = setup(density)
    vals = []
    for K in st.gains:
        K = float(K)
        bs, dk, sm, sp = _zone(st, K)
        rmin = _rho_min_K(st.rho, K)
        ms = math.inf if rmin == 0 else st.h_prime_sup / (abs(K) * rmin)
        far = sp if sp > dk else -sm
        supA = 0.0 if abs(abs(far) - dk) < 1e-14 else abs((bs + np.sign(far) * dk) / (K * dk))
        vals.append(ms * ms * float(st.rho.cdf(bs + dk) - st.rho.cdf(bs - dk)) + supA ** 2)
    sup = max(vals)
    at = float(st.gains[int(np.argmax(vals))])
    return CheckResult(name=_name("sigma_star_sup", density), ref=f"{_P} (e): sigma_star^2(N_delta) = sup_{{N_delta}} sigma_star^2(K) < inf",
                       reference="finite", value=sup, error=None, tolerance=None, passed=bool(math.isfinite(sup)),
                       method="eq. (sigma2_bound) on the N_delta grid (with the midpoint gain when inside)",
                       reason="(e) asserts finiteness", error_kind="abs",
                       detail=f"sup at K={at:.6g}; rho_min literal inf over N_delta = {st.rho_min_literal:.3g}"
                       + ("; rho_min(K) = 0 there: M_S = inf (D2 has rho(b_min) = rho(b_max) = 0, outside asm:regularity)" if not math.isfinite(sup) else ""))


# =============================================================================
# lem:uniform-PL-constant, Appendix A
# =============================================================================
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
    g0 = float(_g(rho, np.array(bs)))
    g1 = float(_g1(rho, np.array(bs)))
    I_near = -_sym_integral(lambda s: _g(rho, bs + s) * kern(s), 0.0, R, sc)
    const = -g0 * _sym_integral(kern, 0.0, R, sc)
    lin = -g1 * _sym_integral(lambda s: s * kern(s), 0.0, R, sc)
    quad = -_sym_integral(lambda s: (_g(rho, bs + s) - g0 - s * g1) * kern(s), 0.0, R, sc)
    return I_near, const, lin, quad


def check_pl_edge_distance(density: str) -> CheckResult:
    """Step 1: |v(b_min,K)|, |v(b_max,K)| >= tau |K| >= tau (|K*| - delta) on N_delta."""
    st = setup(density)
    worst = None
    for K in np.linspace(st.k_star - DELTA, st.k_star + DELTA, 201):
        for e in (st.rho.lo, st.rho.hi):
            worst = _worse(worst, st.tau * st.k_min, abs(1 + e * K) * (1 + 1e-15), f"K={K:.6g}, b={e}")
    return _bound("pl_edge_distance", density, f"{_L} (Appendix A, Step 1): |v(b_min,K)|, |v(b_max,K)| >= tau |K| >= tau(|K*| - delta)",
                  worst, "201 gains of N_delta", detail=f"tau = {st.tau:.6g}")


def check_pl_boundary_bound(density: str, C_B: Optional[float] = None) -> CheckResult:
    """Step 1: |B_eps(K)| <= C_B = rho_max (b_max^2 + b_min^2)/(tau (|K*| - delta)^2), eps in [0, 1]."""
    st = setup(density)
    cb = _C_B(st) if C_B is None else C_B
    worst = None
    for eps in (0.0, *EPS_GRID, 1.0):
        B = np.asarray(numerics.hessian_parts(st.rho, st.gains, eps).boundary)
        own = np.zeros_like(st.gains)
        for e, sg in ((st.rho.hi, 1.0), (st.rho.lo, -1.0)):
            v = 1 + e * st.gains
            own += sg * float(st.rho.pdf(np.array(e))) * e * e * v / (v * v + eps * eps)
        own /= st.gains
        if np.max(np.abs(B - own)) > 1e-12 * max(1.0, np.max(np.abs(own))):
            worst = _worse(worst, math.inf, 1.0, f"eps={eps:g}: numerics boundary term != eq. (hess_B)")
        i = int(np.argmax(np.abs(own)))
        worst = _worse(worst, abs(own[i]), cb, f"K={st.gains[i]:.6g}, eps={eps:g}")
    return _bound("pl_boundary_bound", density, f"{_L} (Appendix A, Step 1): |B_eps(K)| <= C_B = rho_max(b_max^2+b_min^2)/(tau(|K*|-delta)^2)",
                  worst, "eq. (hess_B) written out here (and numerics.hessian_parts.boundary, to 1e-12) vs C_B",
                  detail=f"C_B = {cb:.6g}")


def check_pl_far_bound(density: str) -> CheckResult:
    """Step 1: |I_eps^far(K)| <= C_I^far = (b_max - b_min) sup|g| / ((|K*|-delta)^2 tau/2); |v| >= |K| R on the far region."""
    st = setup(density)
    cf = _C_far(st)
    worst = None
    for K in st.gains:
        K = float(K)
        bs, _, sm, sp = _zone(st, K)
        for eps in (0.0, *EPS_GRID):
            def f(b: float) -> float:
                v = 1 + b * K
                return float(_g(st.rho, np.array(b)) * v / (v * v + eps * eps))
            val = 0.0
            if bs - st.R > st.rho.lo:
                val += scipy.integrate.quad(f, st.rho.lo, bs - st.R, epsabs=1e-13, epsrel=1e-12)[0]
            if bs + st.R < st.rho.hi:
                val += scipy.integrate.quad(f, bs + st.R, st.rho.hi, epsabs=1e-13, epsrel=1e-12)[0]
            worst = _worse(worst, abs(val / K), cf, f"K={K:.6g}, eps={eps:g}")
    return _bound("pl_far_bound", density, f"{_L} (Appendix A, Step 1): |I_eps^far(K)| <= C_I^far = (b_max-b_min) sup|g| / ((|K*|-delta) (|K*|-delta) tau/2)",
                  worst, "scipy.integrate.quad of the far region (R = tau/2)", detail=f"C_I^far = {cf:.6g}")


def check_pl_constant_term(density: str) -> CheckResult:
    """Step 1: -g(b_s)/K int_{-R}^{R} K s/(K^2 s^2 + eps^2) ds = 0 (odd parity), every eps."""
    st = setup(density)
    worst = None
    for K in st.gains:
        K = float(K)
        for eps in EPS_GRID:
            x, w = _graded_nodes(0.0, st.R, eps / abs(K))
            f = K * x / (K * K * x * x + eps * eps)
            pos, neg = float(np.sum(w * f)), float(np.sum(w * (-f)))
            worst = _worse_eq(worst, pos + neg, 0.0, pos, f"K={K:.6g}, eps={eps:g}")
    return _equal("pl_constant_term", density, f"{_L} (Appendix A, Step 1): constant term int_{{-R}}^R K s/(K^2 s^2+eps^2) ds = 0",
                  worst, PARITY_RTOL, "graded Gauss-Legendre on [-R, 0] and [0, R]", "odd parity; error relative to int_0^R",
                  detail="the two half-integrals are exact negatives up to rounding")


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
            g1 = float(_g1(st.rho, np.array(bs)))
            closed = -g1 / K ** 2 * (2 * st.R - 2 * eps / abs(K) * math.atan(abs(K) * st.R / eps))
            worst_eq = _worse_eq(worst_eq, lin, closed, max(1.0, abs(closed)), f"K={K:.6g}, eps={eps:g}")
            worst_b = _worse(worst_b, abs(closed), cl, f"K={K:.6g}, eps={eps:g}")
    r = _bound("pl_linear_term", density, f"{_L} (Appendix A, Step 1): linear term = -g'(b_s)/K^2 [2R - 2 eps/|K| arctan(|K|R/eps)], |.| <= 2 sup|g'| R/(|K*|-delta)^2",
               worst_b, "closed form vs graded Gauss-Legendre; bound from sup|g'| (20001 points)",
               detail=f"closed form vs quadrature: max rel err {worst_eq[2]:.2g} at {worst_eq[3]}; bound = {cl:.6g}")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and worst_eq[2] <= INTEGRAL_RTOL)})


def check_pl_quadratic_term(density: str, bound: Optional[float] = None) -> CheckResult:
    """Step 1: |int_{-R}^R r(s) s/(K^2 s^2 + eps^2) ds| <= ||g''|| R^2/(2 (|K*|-delta)^2)."""
    st = setup(density)
    cq = _C_quad(st) if bound is None else bound
    worst = None
    for K in st.gains:
        for eps in EPS_GRID:
            _, _, _, q = _near_parts(st, float(K), eps)
            worst = _worse(worst, abs(q), cq + QUAD_ABS, f"K={K:.6g}, eps={eps:g}")
    return _bound("pl_quadratic_term", density, f"{_L} (Appendix A, Step 1): quadratic remainder <= ||g''|| R^2/(2(|K*|-delta)^2)",
                  worst, "graded Gauss-Legendre of r(s) s/(K^2 s^2+eps^2), r = g(b_s+s) - g(b_s) - s g'(b_s)",
                  detail=f"bound = {cq:.6g}; ||g''|| = {st.g2_sup:.6g}")


def check_pl_near_decomposition(density: str) -> CheckResult:
    """Step 1: I_near = constant + linear + quadratic (Taylor split), and I_eps = I_near + I_far = numerics' I_eps."""
    st = setup(density)
    worst = None
    for K in st.gains:
        K = float(K)
        bs = -1.0 / K
        for eps in EPS_GRID:
            In, c, l, q = _near_parts(st, K, eps)
            worst = _worse_eq(worst, In, c + l + q, max(1.0, abs(In)), f"K={K:.6g}, eps={eps:g} (Taylor split)")
            far = 0.0
            f = lambda s: _g(st.rho, bs + s) * s / (K * K * s * s + eps * eps)  # noqa: E731
            _, _, sm, sp = _zone(st, K)
            if sp > st.R:
                far -= _one_sided(f, st.R, sp, eps / abs(K), 1.0)
            if sm > st.R:
                far -= _one_sided(f, st.R, sm, eps / abs(K), -1.0)
            Inum = float(numerics.hessian_parts(st.rho, K, eps).integral)
            worst = _worse_eq(worst, In + far, Inum, max(1.0, abs(Inum)), f"K={K:.6g}, eps={eps:g} (I_near + I_far vs numerics I_eps)")
    return _equal("pl_near_decomposition", density, f"{_L} (Appendix A, Step 1): I_eps = I_near + I_far, I_near = constant + linear + quadratic",
                  worst, INTEGRAL_RTOL, "graded Gauss-Legendre pieces vs numerics.hessian_parts.integral", "bounded integrands after the odd pairing")


def check_pl_L0_bound(density: str) -> CheckResult:
    """Step 2: |d2J_eps/dK2| <= L0 := C_B + C_I^near + C_I^far on N_delta x [0, 1]."""
    st = setup(density)
    L0 = _L0_paper(st)
    worst = None
    for eps in (0.0, *EPS_GRID, 1.0):
        H = np.abs(np.asarray(numerics.hessian(st.rho, st.gains, eps)))
        i = int(np.argmax(H))
        worst = _worse(worst, H[i], L0, f"K={st.gains[i]:.6g}, eps={eps:g}")
    return _bound("pl_L0_bound", density, f"{_L} (Appendix A, Step 2): |d2J_eps/dK2| <= L0 := C_B + C_I^near + C_I^far on N_delta x [0,1]",
                  worst, "numerics.hessian on the grid vs the paper's L0",
                  detail=f"L0 (paper) = {L0:.6g} = C_B {_C_B(st):.4g} + lin {_C_lin(st):.4g} + quad {_C_quad(st):.4g} + far {_C_far(st):.4g}; "
                  f"max Hessian (numerics.local_constants) = {st.L0:.6g}")


def check_pl_joint_continuity(density: str) -> CheckResult:
    """Step 2: (K, eps) -> d2J_eps/dK2 jointly continuous at eps = 0: sup_K |H(K, eps) - H(K, 0)| -> 0."""
    st = setup(density)
    H0 = np.asarray(numerics.hessian(st.rho, st.gains, 0.0))
    sups = [float(np.max(np.abs(np.asarray(numerics.hessian(st.rho, st.gains, e)) - H0))) for e in EPS_GRID]
    mono = all(sups[i + 1] <= sups[i] for i in range(len(sups) - 1))
    tol = CONTINUITY_FACTOR * math.pi * st.g1_sup * min(EPS_GRID) / st.k_min ** 3
    return CheckResult(name=_name("pl_joint_continuity", density), ref=f"{_L} (Appendix A, Step 2): joint continuity of d2J_eps/dK2 at eps = 0",
                       reference=0.0, value=sups[-1], error=sups[-1], tolerance=tol, passed=bool(mono and sups[-1] <= tol),
                       method="numerics.hessian at eps in {1e-1, 1e-3, 1e-6} vs the finite part at eps = 0, sup over the N_delta grid",
                       reason="decreasing in eps, and at eps = 1e-6 within 2x the leading O(eps) term pi sup|g'| eps/K_min^3", error_kind="abs",
                       detail="sup_K |H_eps - H_0| = " + ", ".join(f"{s:.3g} (eps={e:g})" for s, e in zip(sups, EPS_GRID)))


def check_pl_mu0_positive(density: str) -> CheckResult:
    """Step 3: mu0 := inf_{N_delta x [0, eps0]} d2J_eps/dK2 > 0 (eps0 = 0.1), and the grid minimum >= mu0."""
    st = setup(density)
    mins = [float(np.min(np.asarray(numerics.hessian(st.rho, st.gains, e)))) for e in (0.0, *EPS_GRID)]
    gmin = min(mins)
    ok = st.mu0 > 0 and gmin >= st.mu0 * (1 - BOUND_RTOL)
    return CheckResult(name=_name("pl_mu0_positive", density), ref=f"{_L} (Appendix A, Step 3): mu0 = inf d2J_eps/dK2 over N_delta x [0, eps0] > 0",
                       reference=st.mu0, value=gmin, error=gmin / st.mu0 if st.mu0 > 0 else math.inf, tolerance=1 - BOUND_RTOL,
                       passed=bool(ok), method="numerics.local_constants(rho, 0.14, eps0=0.1).mu0 (Brent-refined) vs the grid minimum",
                       reason="mu0 > 0, and no grid value below the infimum", error_kind="ratio",
                       detail=f"H(K*) = {st.H_star:.6g}; eps0 = {EPS0}")


# =============================================================================
# thm:uniform-epsilon-pl-inequality and lem:persistence-regularized-minimizer
# =============================================================================
_T = "thm:uniform-epsilon-pl-inequality"
_PE = "lem:persistence-regularized-minimizer"


@lru_cache(maxsize=None)
def _k_eps_star(name: str, eps: float) -> tuple[float, float]:
    """(K_eps*, J_eps*) on N_delta: the root of dJ_eps/dK by Brent."""
    st = setup(name)
    f = lambda k: float(numerics.grad(st.rho, k, eps))  # noqa: E731
    k = scipy.optimize.brentq(f, st.k_star - DELTA, st.k_star + DELTA, xtol=1e-15, rtol=1e-15)
    return float(k), float(numerics.cost(st.rho, k, eps))


def _pl_data(st: Setup, eps: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    K = np.linspace(st.k_star - DELTA, st.k_star + DELTA, 41)
    ke, je = _k_eps_star(st.name, eps)
    J = np.asarray(numerics.cost(st.rho, K, eps))
    G = np.asarray(numerics.grad(st.rho, K, eps))
    return K, J, G, ke, je


def check_plineq_taylor(density: str) -> CheckResult:
    """J_eps(K) - J_eps* >= mu0/2 (K - K_eps*)^2 on N_delta."""
    st = setup(density)
    worst = None
    for eps in EPS_GRID:
        K, J, _, ke, je = _pl_data(st, eps)
        rhs = J - je
        lhs = st.mu0 / 2 * (K - ke) ** 2
        i = int(np.argmax(lhs - rhs))
        worst = _worse(worst, lhs[i], max(rhs[i], 0.0) + 1e-15, f"K={K[i]:.6g}, eps={eps:g}")
    return _bound("plineq_taylor", density, f"{_T} (proof): J_eps(K) - J_eps* >= mu0/2 (K - K_eps*)^2", worst,
                  "numerics.cost on 41 gains; K_eps* by Brent on numerics.grad; mu0 = numerics.local_constants(eps0=0.1)",
                  detail=f"mu0 = {st.mu0:.6g}; reported as mu0/2 (K-K_eps*)^2 (value) vs J_eps - J_eps* (reference)")


def check_plineq_mvt(density: str) -> CheckResult:
    """|dJ_eps/dK(K)| >= mu0 |K - K_eps*| on N_delta."""
    st = setup(density)
    worst = None
    for eps in EPS_GRID:
        K, _, G, ke, _ = _pl_data(st, eps)
        lhs = st.mu0 * np.abs(K - ke)
        i = int(np.argmax(lhs - np.abs(G)))
        worst = _worse(worst, lhs[i], abs(G[i]) + 1e-15, f"K={K[i]:.6g}, eps={eps:g}")
    return _bound("plineq_mvt", density, f"{_T} (proof): |dJ_eps/dK(K)| >= mu0 |K - K_eps*|", worst, "numerics.grad on 41 gains")


def check_plineq_chain(density: str) -> CheckResult:
    """The proof's last display, second inequality: mu0^2/2 (K - K_eps*)^2 >= mu0 (J_eps(K) - J_eps*).

    It needs J_eps - J_eps* <= mu0/2 (K - K_eps*)^2, the reverse of the Taylor step just proved
    (J_eps - J_eps* >= mu0/2 (K - K_eps*)^2): it holds only where d2J_eps/dK2 = mu0 between K and K_eps*.
    """
    st = setup(density)
    worst = None
    for eps in EPS_GRID:
        K, J, G, ke, je = _pl_data(st, eps)
        mid = st.mu0 ** 2 / 2 * (K - ke) ** 2
        rhs = st.mu0 * (J - je)
        j = int(np.argmax(rhs - mid))
        worst = _worse(worst, rhs[j], mid[j] + 1e-15, f"K={K[j]:.6g}, eps={eps:g}")
    return _bound("plineq_chain", density, f"{_T} (proof): mu0^2/2 (K - K_eps*)^2 >= mu0 (J_eps(K) - J_eps*)", worst,
                  "numerics.cost on 41 gains; K_eps* by Brent; mu0 = numerics.local_constants(eps0=0.1)",
                  detail="reported as mu0 (J_eps - J_eps*) (value) vs mu0^2/2 (K - K_eps*)^2 (reference); the step would need "
                  "d2J_eps/dK2 <= mu0; with L0 in its place the chain gives the PL constant mu0^2/L0")


def check_plineq_conclusion(density: str) -> CheckResult:
    """eq. (PL_ineq): 1/2 (dJ_eps/dK)^2 >= mu0 (J_eps(K) - J_eps*) (the conclusion, checked directly)."""
    st = setup(density)
    worst = None
    for eps in EPS_GRID:
        K, J, G, ke, je = _pl_data(st, eps)
        rhs = st.mu0 * (J - je)
        i = int(np.argmax(rhs - 0.5 * G * G))
        worst = _worse(worst, rhs[i], 0.5 * G[i] ** 2 + 1e-15, f"K={K[i]:.6g}, eps={eps:g}")
    return _bound("plineq_conclusion", density, f"{_T}: eq. (PL_ineq) 1/2 (dJ_eps/dK)^2 >= mu0 (J_eps(K) - J_eps*)", worst,
                  "numerics.cost/grad on 41 gains", detail="reported as mu0 (J_eps - J_eps*) (value) vs 1/2 (dJ_eps/dK)^2 (reference)")


def check_persistence_sign_change(density: str) -> CheckResult:
    """(a) dJ/dK(K*-delta) < 0 < dJ/dK(K*+delta), and sup_{N_delta}|dJ_eps/dK - dJ/dK| < 1/2 min(...) for eps <= eps1."""
    st = setup(density)
    gl = float(numerics.grad(st.rho, st.k_star - DELTA))
    gr = float(numerics.grad(st.rho, st.k_star + DELTA))
    half = 0.5 * min(-gl, gr)
    G0 = np.asarray(numerics.grad(st.rho, st.gains))
    sups = {e: float(np.max(np.abs(np.asarray(numerics.grad(st.rho, st.gains, e)) - G0))) for e in EPS_GRID}
    ok_eps = [e for e in EPS_GRID if sups[e] < half]
    return CheckResult(name=_name("persistence_sign_change", density),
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
        worst = _worse_eq(worst, float(lhs[i]), float(rhs[i]), float(abs(st.rho.pdf(b[i]) * b[i] / v[i])), f"eps={eps:g}, b={b[i]:.4g}")
        far = 0.0
        for a_, c_ in ((st.rho.lo, st.b_star - st.R), (st.b_star + st.R, st.rho.hi)):
            far += scipy.integrate.quad(lambda x: float(-eps * eps * st.rho.pdf(np.array(x)) * x / ((1 + x * K) * ((1 + x * K) ** 2 + eps * eps))),
                                        a_, c_, epsabs=1e-16, epsrel=1e-12)[0]
        ratios.append(abs(far) / eps ** 2)
    bound = float(np.max(st.rho.pdf(b) * np.abs(b) / np.abs(v) ** 3)) * (st.rho.hi - st.rho.lo)
    ok_far = max(ratios) <= bound
    r = _equal("persistence_far_identity", density, f"{_PE} (b.1) proof: far-region difference = -eps^2 rho b/((1+bK*)((1+bK*)^2+eps^2)) = O(eps^2)",
               worst, POINT_RTOL * 1e3, "pointwise on 400 far-region points; far integral by scipy.integrate.quad",
               "the left side subtracts two O(1) numbers whose difference is O(eps^2): relative to the terms, ~1e-13",
               detail="|far part|/eps^2 = " + ", ".join(f"{x:.4g}" for x in ratios) + f" <= majorant (b_max-b_min) sup rho|b|/|v|^3 = {bound:.4g}: {ok_far}")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and ok_far)})


def check_persistence_linear_term(density: str) -> CheckResult:
    """(b.1) f'(0) int_{-R}^R K* s^2/(K*^2 s^2 + eps^2) ds = f'(0)/K* [2R - (2 eps/|K*|) arctan(|K*| R/eps)]."""
    st = setup(density)
    K = st.k_star
    worst = None
    fp = float(st.rho.pdf(np.array(st.b_star)) + st.b_star * st.rho.dpdf(np.array(st.b_star)))
    for eps in EPS_GRID:
        q = fp * _sym_integral(lambda s: K * s * s / (K * K * s * s + eps * eps), 0.0, st.R, eps / abs(K))
        closed = fp / K * (2 * st.R - 2 * eps / abs(K) * math.atan(abs(K) * st.R / eps))
        worst = _worse_eq(worst, q, closed, max(1.0, abs(closed)), f"eps={eps:g}")
    return _equal("persistence_linear_term", density, f"{_PE} (b.1) proof: linear term f'(0) int K* s^2/(K*^2 s^2+eps^2) = f'(0)/K* [2R - 2eps/|K*| arctan(|K*|R/eps)]",
                  worst, INTEGRAL_RTOL, "graded Gauss-Legendre vs the closed form", "smooth bounded integrand")


def check_persistence_quadratic_term(density: str) -> CheckResult:
    """(b.1) |int r(s) K* s/(K*^2 s^2 + eps^2) ds| <= ||f''|| R^2/(2 K*^2) (as printed; the derivation gives ||f''|| R^2/(2|K*|))."""
    st = setup(density)
    K = st.k_star
    bI = np.linspace(st.rho.lo + 2e-3, st.rho.hi - 2e-3, 20001)
    f2 = float(np.max(np.abs(2 * st.rho.dpdf(bI) + bI * _rho2(st.rho, bI))))  # f = b rho: f'' = 2 rho' + b rho''
    f0 = float(_f_pers(st, np.array(0.0)))
    d = 1e-5
    f1 = float((_f_pers(st, np.array(d)) - _f_pers(st, np.array(-d))) / (2 * d))
    printed = f2 * st.R ** 2 / (2 * K * K)
    derived = f2 * st.R ** 2 / (2 * abs(K))
    worst = None
    for eps in EPS_GRID:
        q = _sym_integral(lambda s: (_f_pers(st, s) - f0 - s * f1) * K * s / (K * K * s * s + eps * eps), 0.0, st.R, eps / abs(K))
        worst = _worse(worst, abs(q), printed + QUAD_ABS, f"eps={eps:g}")
    return _bound("persistence_quadratic_term", density, f"{_PE} (b.1) proof: quadratic remainder <= ||f''|| R^2/(2 (K*)^2)", worst,
                  "graded Gauss-Legendre of r(s) K* s/(K*^2 s^2+eps^2), r = f(s) - f(0) - s f'(0)",
                  detail=f"printed bound {printed:.4g}; the displayed integrand |r||K* s|/(K*^2 s^2) gives ||f''|| R^2/(2|K*|) = {derived:.4g} "
                  f"(the printed 1/K*^2 omits the factor |K*| of the numerator; it is the larger bound here since |K*| = {abs(K):.4g} < 1)")


def check_persistence_ck(density: str) -> CheckResult:
    """(b) |K_eps* - K*| <= C_K eps, C_K = 2 pi |rho'(b*) b* + rho(b*)|/(mu0 K*^2); (b.2) MVT quotient's Hessian >= mu0."""
    st = setup(density)
    c1 = math.pi * abs(float(st.rho.dpdf(np.array(st.b_star))) * st.b_star + float(st.rho.pdf(np.array(st.b_star)))) / st.k_star ** 2
    ck = 2 * c1 / st.mu0
    worst = None
    mvt = []
    for eps in EPS_GRID:
        ke, _ = _k_eps_star(density, eps)
        worst = _worse(worst, abs(ke - st.k_star), ck * eps, f"eps={eps:g}")
        if ke != st.k_star:
            hq = -float(numerics.grad(st.rho, st.k_star, eps)) / (ke - st.k_star)  # d2J_eps/dK2(xi_eps) by the MVT
            mvt.append(hq / st.mu0)
    ok_mvt = all(x >= 1 - BOUND_RTOL for x in mvt)
    r = _bound("persistence_ck", density, f"{_PE} (b): |K_eps* - K*| <= C_K eps, C_K = 2 pi|rho'(b*) b* + rho(b*)|/(mu0 K*^2)", worst,
               "K_eps* by Brent on numerics.grad; mu0 = numerics.local_constants(eps0=0.1)",
               detail=f"C_1 = {c1:.6g}, C_K = {ck:.6g}; (b.2) MVT Hessian / mu0 = " + ", ".join(f"{x:.4g}" for x in mvt) + f" (>= 1: {ok_mvt})")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and ok_mvt)})


def check_persistence_gap_bound(density: str) -> CheckResult:
    """(c) 0 <= J_eps(K*) - J_eps(K_eps*) <= L0/2 (K_eps* - K*)^2 <= L0 C_K^2 eps^2/2."""
    st = setup(density)
    c1 = math.pi * abs(float(st.rho.dpdf(np.array(st.b_star))) * st.b_star + float(st.rho.pdf(np.array(st.b_star)))) / st.k_star ** 2
    ck = 2 * c1 / st.mu0
    worst = None
    neg = []
    for eps in EPS_GRID:
        ke, je = _k_eps_star(density, eps)
        gap = float(numerics.cost(st.rho, st.k_star, eps)) - je
        if gap < -1e-15:
            neg.append(eps)
        worst = _worse(worst, gap, st.L0 / 2 * (ke - st.k_star) ** 2 + 1e-16, f"eps={eps:g} (gap vs L0/2 (K_eps*-K*)^2)")
        worst = _worse(worst, st.L0 / 2 * (ke - st.k_star) ** 2, st.L0 * ck ** 2 * eps ** 2 / 2, f"eps={eps:g} (vs L0 C_K^2 eps^2/2)")
    r = _bound("persistence_gap_bound", density, f"{_PE} (c): 0 <= J_eps(K*) - J_eps(K_eps*) <= L0/2 (K_eps*-K*)^2 <= L0 C_K^2 eps^2/2",
               worst, "numerics.cost at K* and K_eps*; L0 = max Hessian (numerics.local_constants)",
               reason="a bound; the 1e-16 floor is the rounding of a difference of two O(1) costs",
               detail=f"negative gaps at eps = {neg}" if neg else "gaps nonnegative")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and not neg)})


# =============================================================================
# KDE cases: lem:pointwise-bound-delta, prop:uniform-bias-bound, prop:uniform-variance-bound
# =============================================================================
_D = "lem:pointwise-bound-delta"
_B = "prop:uniform-bias-bound"
_V = "prop:uniform-variance-bound"


@dataclass(frozen=True)
class _KdeCase:
    n1: int
    est: KDE
    nu: float
    nu_prime: float
    event_rho_min: bool
    event_nu_le_nup: bool

    @property
    def event(self) -> bool:
        return self.event_rho_min and self.event_nu_le_nup


@lru_cache(maxsize=None)
def _kde_case(name: str, n1: int) -> _KdeCase:
    st = setup(name)
    rng = np.random.default_rng(np.random.SeedSequence([KDE_SEED, _DENSITY_INDEX[name], n1]))
    x = st.rho.sample(rng, n1)
    est = kde(x, algorithm2_bandwidth(x, S_ORDER), S_ORDER, support=st.rho.support)
    se = sup_errors(est, st.rho, st.interval, n_grid=8001)
    return _KdeCase(n1, est, se.nu, se.nu_prime, bool(se.nu <= st.rho_min_I / 4), bool(se.nu <= se.nu_prime))


def _nu_at(case: _KdeCase, st: Setup, pts: np.ndarray) -> tuple[float, float]:
    """nu, nu' raised to the errors at the points a step evaluates (all in I)."""
    return (max(case.nu, float(np.max(np.abs(case.est.pdf(pts) - st.rho.pdf(pts))))),
            max(case.nu_prime, float(np.max(np.abs(case.est.dpdf(pts) - st.rho.dpdf(pts))))))


def _event_note(name: str) -> str:
    st = setup(name)
    parts = []
    for n1 in N1_GRID:
        c = _kde_case(name, n1)
        parts.append(f"n1={n1}: nu={c.nu:.3g} (<= rho_min/4={st.rho_min_I / 4:.3g}: {c.event_rho_min}), nu'={c.nu_prime:.3g} (nu <= nu': {c.event_nu_le_nup})")
    return "; ".join(parts)


def _event_cases(name: str) -> list[_KdeCase]:
    return [c for c in (_kde_case(name, n1) for n1 in N1_GRID) if c.event]


def _skipped(name: str) -> str:
    off = [n1 for n1 in N1_GRID if not _kde_case(name, n1).event]
    return f"event fails (step not applicable) at n1 = {off}" if off else "event holds at every n1"


def check_kde_event(density: str) -> CheckResult:
    """The event hypotheses of lem:pointwise-bound-delta: nu <= rho_min/4 and nu <= nu' (at the largest n1)."""
    st = setup(density)
    big = _kde_case(density, max(N1_GRID))
    lit = st.rho_min_literal
    return CheckResult(name=_name("kde_event", density), ref=f"{_D} (hypotheses): event nu_n1 <= rho_min/4 and nu_n1 <= nu'_n1 (n1 >= n0)",
                       reference=st.rho_min_I / 4, value=big.nu, error=big.nu / (st.rho_min_I / 4), tolerance=1.0, passed=bool(big.event),
                       method="numerics.kde.sup_errors on I (8001 points), biweight KDE with Algorithm 2's bandwidth, seeded",
                       reason="the event must hold for n1 large (here n1 = 1e5)", error_kind="ratio",
                       detail=_event_note(density) + f"; literal inf_N_delta rho_min(K) (over |s| <= delta_K) = {lit:.3g}"
                       + (" -> event nu <= 0 is empty with the paper's rho_min" if lit == 0 else ""))


def _sk_points(st: Setup, K: float, n: int = 201) -> tuple[np.ndarray, np.ndarray]:
    bs = -1.0 / K
    s = np.linspace(-st.R, st.R, n)
    return bs + s, s


def check_delta_numerator(density: str) -> CheckResult:
    """N(b) = rho_hat(b) rho(b_bar) - rho_hat(b_bar) rho(b) = f(b) rho(b_bar) - f(b_bar) rho(b), f = rho_hat - rho; N(b_s) = 0."""
    st = setup(density)
    worst = None
    for c in (_kde_case(density, n1) for n1 in N1_GRID):
        for K in st.gains:
            b, s = _sk_points(st, float(K))
            bb = -2.0 / float(K) - b
            rh, rhb, r, rb = c.est.pdf(b), c.est.pdf(bb), st.rho.pdf(b), st.rho.pdf(bb)
            lhs = rh * rb - rhb * r
            rhs = (rh - r) * rb - (rhb - rb) * r
            scale = np.abs(rh * rb) + np.abs(rhb * r)
            i = int(np.argmax(np.abs(lhs - rhs) / scale))
            worst = _worse_eq(worst, float(lhs[i]), float(rhs[i]), float(scale[i]), f"n1={c.n1}, K={float(K):.6g}, s={s[i]:.4g}")
    return _equal("delta_numerator", density, f"{_D} (proof): N(b) = rho_hat(b) rho(b_bar) - rho_hat(b_bar) rho(b) = f(b) rho(b_bar) - f(b_bar) rho(b)",
                  worst, POINT_RTOL, "pointwise on S_K(R), the KDE of each n1", "a difference of O(1) products")


def check_delta_rho_hat_min(density: str) -> CheckResult:
    """On the event nu <= rho_min/4: rho_hat_min(K) >= rho_min(K)/2 (minima of the half sums over S_K(R) ⊂ I)."""
    st = setup(density)
    worst = None
    for c in _event_cases(density):
        for K in st.gains:
            b, s = _sk_points(st, float(K))
            bb = -2.0 / float(K) - b
            hat = float(np.min(0.5 * (c.est.pdf(b) + c.est.pdf(bb))))
            true = float(np.min(0.5 * (st.rho.pdf(b) + st.rho.pdf(bb))))
            worst = _worse(worst, true / 2, hat, f"n1={c.n1}, K={float(K):.6g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("delta_rho_hat_min", density, f"{_D}: on nu <= rho_min/4, rho_hat_min(K) >= rho_min(K)/2 > 0", worst,
                  "half sums of the KDE on S_K(R)", detail=_skipped(density) + "; reported as rho_min/2 (value) vs rho_hat_min (reference)")


def check_delta_rho_hat_min_literal(density: str) -> CheckResult:
    """The same with the paper's literal rho_min(K) = min over |s| <= delta_K (reaching outside I, where nu says nothing)."""
    st = setup(density)
    worst = None
    for c in _event_cases(density):
        for K in st.gains:
            bs, dk, _, _ = _zone(st, float(K))
            s = np.linspace(-dk, dk, 801)
            b, bb = np.clip(bs + s, st.rho.lo, st.rho.hi), np.clip(bs - s, st.rho.lo, st.rho.hi)
            hat = float(np.min(0.5 * (c.est.pdf(b) + c.est.pdf(bb))))
            true = float(np.min(0.5 * (st.rho.pdf(b) + st.rho.pdf(bb))))
            worst = _worse(worst, true / 2, hat, f"n1={c.n1}, K={float(K):.6g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("delta_rho_hat_min_literal", density,
                  f"{_D}: rho_hat_min(K) >= rho_min(K)/2 with rho_min(K) over |s| <= delta_K (prop:unbiased-variance-psi-tilde(c))",
                  worst, "half sums of the KDE on S_K(delta_K) (clipped to the support)",
                  detail=_skipped(density) + "; S_K(delta_K) reaches the support edge, outside I where the KDE's boundary bias "
                  "is not controlled by nu")


def _N_parts(c: _KdeCase, st: Setup, K: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    """(s, N(b_s+s), N'(b_s+s)) on S_K(R) and nu, nu' raised to these points."""
    b, s = _sk_points(st, K, 401)
    bb = -2.0 / K - b
    f, fb = c.est.pdf(b) - st.rho.pdf(b), c.est.pdf(bb) - st.rho.pdf(bb)
    fp, fbp = c.est.dpdf(b) - st.rho.dpdf(b), c.est.dpdf(bb) - st.rho.dpdf(bb)
    N = f * st.rho.pdf(bb) - fb * st.rho.pdf(b)
    Np = fp * st.rho.pdf(bb) - f * st.rho.dpdf(bb) + fbp * st.rho.pdf(b) - fb * st.rho.dpdf(b)
    nu, nup = _nu_at(c, st, np.concatenate([b, bb]))
    return s, N, Np, nu, nup


def check_delta_nprime_bound(density: str) -> CheckResult:
    """|N'(xi)| <= 2 nu' ||rho||_I + 2 nu ||rho'||_I (and |N(b_s+s)/s| <= sup|N'|: the mean value step)."""
    st = setup(density)
    worst = None
    mvt = None
    for c in _event_cases(density):
        for K in st.gains:
            s, N, Np, nu, nup = _N_parts(c, st, float(K))
            bound = 2 * nup * st.rho_inf_I + 2 * nu * st.drho_inf_I
            worst = _worse(worst, float(np.max(np.abs(Np))), bound, f"n1={c.n1}, K={float(K):.6g}")
            nz = s != 0
            mvt = _worse(mvt, float(np.max(np.abs(N[nz] / s[nz]))), float(np.max(np.abs(Np))) * (1 + 1e-3), f"n1={c.n1}, K={float(K):.6g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    r = _bound("delta_nprime_bound", density, f"{_D} (proof): |N'(xi)| <= 2 nu' ||rho|| + 2 nu ||rho'||", worst,
               "N' = f' rho_bar - f rho_bar' + f_bar' rho - f_bar rho' on 401 points of S_K(R)",
               detail=_skipped(density) + (f"; MVT |N(b_s+s)/s| <= (1 + 1e-3) max|N'| (401-point grid max, a lower bound of the sup): worst ratio {mvt[0] / mvt[1]:.4g}" if mvt else ""))
    ok = r.passed and (mvt is None or mvt[0] <= mvt[1])
    return CheckResult(**{**r.as_dict(), "passed": bool(ok)})


def check_delta_nprime_merged(density: str) -> CheckResult:
    """For nu <= nu': 2 nu' ||rho|| + 2 nu ||rho'|| <= 2 (||rho|| + ||rho'||) nu'."""
    st = setup(density)
    worst = None
    for n1 in N1_GRID:
        c = _kde_case(density, n1)
        if not c.event_nu_le_nup:
            continue
        worst = _worse(worst, 2 * c.nu_prime * st.rho_inf_I + 2 * c.nu * st.drho_inf_I, 2 * (st.rho_inf_I + st.drho_inf_I) * c.nu_prime, f"n1={n1}")
    if worst is None:
        worst = (0.0, 1.0, "nu > nu' at every n1")
    return _bound("delta_nprime_merged", density, f"{_D} (proof): nu <= nu' gives 2 nu' ||rho|| + 2 nu ||rho'|| <= 2(||rho|| + ||rho'||) nu'",
                  worst, "measured nu, nu' (sup_errors)", detail=_event_note(density))


def check_delta_denominator(density: str) -> CheckResult:
    """D(b) = [rho_hat(b) + rho_hat(b_bar)][rho(b) + rho(b_bar)] >= 4 rho_hat_min rho_min >= 2 rho_min^2."""
    st = setup(density)
    worst = None
    for c in _event_cases(density):
        for K in st.gains:
            b, s = _sk_points(st, float(K), 401)
            bb = -2.0 / float(K) - b
            D = (c.est.pdf(b) + c.est.pdf(bb)) * (st.rho.pdf(b) + st.rho.pdf(bb))
            hat_min = float(np.min(0.5 * (c.est.pdf(b) + c.est.pdf(bb))))
            worst = _worse(worst, 4 * hat_min * st.rho_min_I, float(np.min(D)), f"n1={c.n1}, K={float(K):.6g} (4 rho_hat_min rho_min vs min D)")
            worst = _worse(worst, 2 * st.rho_min_I ** 2, 4 * hat_min * st.rho_min_I, f"n1={c.n1}, K={float(K):.6g} (2 rho_min^2 vs 4 rho_hat_min rho_min)")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("delta_denominator", density, f"{_D} (proof): D(b) >= 4 rho_hat_min(K) rho_min(K) >= 2 rho_min(K)^2", worst,
                  "KDE on S_K(R)", detail=_skipped(density) + f"; rho_min = min_I rho = {st.rho_min_I:.4g}")


def _C_Delta(st: Setup, rho_min: Optional[float] = None) -> float:
    rm = st.rho_min_I if rho_min is None else rho_min
    return math.inf if rm == 0 else (st.rho_inf_I + st.drho_inf_I) / rm ** 2


def check_delta_conclusion(density: str, C_Delta: Optional[float] = None) -> CheckResult:
    """|Delta(b_s + s)| <= C_Delta nu' |s| for |s| <= R, C_Delta = (||rho||_I + ||rho'||_I)/rho_min^2."""
    st = setup(density)
    cd = _C_Delta(st) if C_Delta is None else C_Delta
    worst = None
    for c in _event_cases(density):
        for K in st.gains:
            b, s = _sk_points(st, float(K), 401)
            bb = -2.0 / float(K) - b
            nu, nup = _nu_at(c, st, np.concatenate([b, bb]))
            d = np.abs(weight_discrepancy(b, float(K), st.rho, c.est.pdf))
            rhs = cd * nup * np.abs(s)
            nz = s != 0
            i = int(np.argmax(d[nz] / rhs[nz]))
            worst = _worse(worst, float(d[nz][i]), float(rhs[nz][i]), f"n1={c.n1}, K={float(K):.6g}, s={s[nz][i]:.4g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("delta_conclusion", density, f"{_D}: |Delta(b_sing(K)+s)| <= C_Delta nu' |s|, |s| <= R", worst,
                  "numerics.weight_discrepancy with the KDE on S_K(R)",
                  detail=_skipped(density) + f"; C_Delta = {cd:.6g} (rho_min = min_I rho); with the literal rho_min "
                  f"(inf_N_delta rho_min(K) = {st.rho_min_literal:.3g}) C_Delta = {_C_Delta(st, st.rho_min_literal):.6g}")


def _plugin_mean(st: Setup, c: _KdeCase, K: float, eps: float):
    return estimator_moments("plugin", st.rho, K, eps, rho_hat=c.est.pdf, R=st.R, tau=st.tau)


def _bias_integrand(st: Setup, c: _KdeCase, K: float, eps: float, part: str) -> Callable[[np.ndarray], np.ndarray]:
    bs = -1.0 / K

    def f(s: np.ndarray) -> np.ndarray:
        D = weight_discrepancy(bs + s, K, st.rho, c.est.pdf)
        rt = st.rho.pdf(bs + s) + st.rho.pdf(bs - s)
        if part == "full":
            ps = _psi_s(s, K, eps)
        elif part == "odd":
            ps = -s / (K * K * s * s + eps * eps)
        else:
            ps = K * s * s / (K * K * s * s + eps * eps)
        return D * ps * rt
    return f


def _bias_K(st: Setup) -> np.ndarray:
    return st.gains[:: max(1, len(st.gains) // 4)]


def _plugin_expectation(st: Setup, c: _KdeCase, K: float, eps: float, power: int = 1) -> float:
    """E[psi~_{rho_hat,R}^power] under B ~ rho by this module's graded rule (panels <= h/KDE_PANELS), split at b_s +- R."""
    bs, _, sm, sp = _zone(st, K)
    sc, mw = eps / abs(K), c.est.h / KDE_PANELS
    f = lambda s: plugin_paired_psi(np.clip(bs + s, st.rho.lo, st.rho.hi), K, eps, c.est.pdf, st.R, st.rho) ** power * st.rho.pdf(bs + s)  # noqa: E731
    return _sym_integral(f, 0.0, st.R, sc, mw) + _one_sided(f, st.R, sp, sc, 1.0, mw) + _one_sided(f, st.R, sm, sc, -1.0, mw)


def check_bias_representation(density: str) -> CheckResult:
    """E[psi~_{rho_hat,R}] - dJ_eps/dK = int_{S_K(R)} Delta psi [rho + rho_bar] db (no radius correction: pairing with rho on any
    symmetric interval is unbiased)."""
    st = setup(density)
    worst = None
    em = 0.0
    for c in _event_cases(density):
        for K in _bias_K(st):
            K = float(K)
            for eps in EPS_GRID:
                g = float(numerics.grad(st.rho, K, eps))
                val = _plugin_expectation(st, c, K, eps) - g
                ref = _sym_integral(_bias_integrand(st, c, K, eps, "full"), 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS)
                worst = _worse_eq(worst, val, ref, max(1.0, abs(ref)), f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
                em = max(em, abs(float(_plugin_mean(st, c, K, eps).mean) - g - ref))
    if worst is None:
        worst = (0.0, 0.0, 0.0, "no n1 in the event")
    return _equal("bias_representation", density, f"{_B} (proof): beta(K) = int_{{S_K(R)}} Delta psi [rho + rho(2b_sing - b)] db",
                  worst, 1e-9, "E[psi~_(rho_hat,R)] (graded rule, panels <= h/32) - numerics.grad vs the integral of Delta psi (rho + rho_bar)",
                  "relative to max(1, |beta|); the graded rule is converged to ~1e-11 on the KDE integrands",
                  detail=_skipped(density) + f"; numerics.estimator_moments('plugin').mean - grad differs from the integral by up to {em:.2g} "
                  "(its panels do not resolve the KDE's kinks)")


def check_bias_parity(density: str) -> CheckResult:
    """int Delta psi_e rho_tilde ds = 0 (odd), so beta = int_{-R}^R Delta psi_o rho_tilde ds."""
    st = setup(density)
    worst = None
    for c in _event_cases(density):
        for K in _bias_K(st):
            K = float(K)
            for eps in EPS_GRID:
                fe = _bias_integrand(st, c, K, eps, "even")
                sc = eps / abs(K)
                pos = _one_sided(fe, 0.0, st.R, sc, 1.0, c.est.h / KDE_PANELS)
                neg = _one_sided(fe, 0.0, st.R, sc, -1.0, c.est.h / KDE_PANELS)
                worst = _worse_eq(worst, pos + neg, 0.0, max(abs(pos), 1e-300), f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
    if worst is None:
        worst = (0.0, 0.0, 0.0, "no n1 in the event")
    return _equal("bias_parity", density, f"{_B} (proof): Delta psi_e rho_tilde is odd, integrates to 0; beta = int Delta psi_o rho_tilde ds",
                  worst, 1e-9, "graded Gauss-Legendre on [-R, 0] and [0, R] (same nodes reflected)",
                  "Delta is odd only to rounding: weight_discrepancy evaluates rho_hat at b and at the float 2b_s - b",
                  detail=_skipped(density) + "; error relative to the half-line integral")


def check_bias_delta_bound(density: str) -> CheckResult:
    """|beta| <= 2 ||rho||_inf C_Delta nu' int_{-R}^R s^2/(K^2 s^2 + eps^2) ds (rho_tilde <= 2||rho||, |Delta| <= C_Delta nu'|s|)."""
    st = setup(density)
    cd = _C_Delta(st)
    worst = None
    for c in _event_cases(density):
        for K in _bias_K(st):
            K = float(K)
            b, _ = _sk_points(st, K, 401)
            _, nup = _nu_at(c, st, np.concatenate([b, -2.0 / K - b]))
            for eps in EPS_GRID:
                beta = _sym_integral(_bias_integrand(st, c, K, eps, "odd"), 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS)
                integ = _sym_integral(lambda s: s * s / (K * K * s * s + eps * eps), 0.0, st.R, eps / abs(K))
                worst = _worse(worst, abs(beta), 2 * st.rho_max * cd * nup * integ, f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("bias_delta_bound", density, f"{_B} (proof): |beta(K)| <= 2 ||rho||_inf C_Delta nu' int_{{-R}}^R s^2/(K^2 s^2+eps^2) ds",
                  worst, "graded Gauss-Legendre", detail=_skipped(density) + f"; C_Delta = {cd:.6g}")


def check_bias_arctan_integral(density: str) -> CheckResult:
    """int_{-R}^R s^2/(K^2 s^2+eps^2) ds = 2R/K^2 - (2 eps/|K|^3) arctan(|K|R/eps) <= 2R/K^2."""
    st = setup(density)
    worst = None
    ok_le = True
    for K in st.gains:
        K = float(K)
        for eps in EPS_GRID:
            q = _quad_pieces(lambda s: s * s / (K * K * s * s + eps * eps), 0.0, -st.R, st.R, eps / abs(K))
            closed = 2 * st.R / K ** 2 - 2 * eps / abs(K) ** 3 * math.atan(abs(K) * st.R / eps)
            ok_le = ok_le and closed <= 2 * st.R / K ** 2
            worst = _worse_eq(worst, q, closed, closed, f"K={K:.6g}, eps={eps:g}")
    r = _equal("bias_arctan_integral", density, f"{_B} (proof): int s^2/(K^2 s^2+eps^2) ds = 2R/K^2 - 2eps/|K|^3 arctan(|K|R/eps) <= 2R/K^2",
               worst, INTEGRAL_RTOL, "scipy.integrate.quad (split at +-(eps/|K|) 4^k) vs the closed form", "smooth integrand")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and ok_le)})


def check_bias_conclusion(density: str, C_beta: Optional[float] = None) -> CheckResult:
    """|E[psi~_{rho_hat,R}] - dJ_eps/dK| <= C_beta nu' R, C_beta = 4 ||rho||_inf C_Delta/K_min^2, eps <= |K| R."""
    st = setup(density)
    cb = 4 * st.rho_max * _C_Delta(st) / st.k_min ** 2 if C_beta is None else C_beta
    worst = None
    for c in _event_cases(density):
        for K in _bias_K(st):
            K = float(K)
            b, _ = _sk_points(st, K, 401)
            _, nup = _nu_at(c, st, np.concatenate([b, -2.0 / K - b]))
            for eps in EPS_GRID:
                if eps > abs(K) * st.R:
                    continue  # outside the proposition's hypothesis eps <= |K| R
                beta = float(_plugin_mean(st, c, K, eps).mean) - float(numerics.grad(st.rho, K, eps))
                worst = _worse(worst, abs(beta), cb * nup * st.R, f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("bias_conclusion", density, f"{_B}: |E[psi~_(rho_hat,R)] - dJ_eps/dK| <= C_beta nu' R, C_beta = 4||rho|| C_Delta/K_min^2",
                  worst, "numerics.estimator_moments('plugin') - numerics.grad vs the paper's constant",
                  detail=_skipped(density) + f"; C_beta = {cb:.6g}; eps > |K| R skipped (outside the hypothesis)")


def _ms_hat(st: Setup, K: float, nu: float, nup: float) -> float:
    return 2 * (st.h_c1_I + nu + st.rho.hi * nup) / (abs(K) * st.rho_min_I)


def _C_sigma(st: Setup, ms_hat_sup: float) -> float:
    return 2 * st.rho.hi ** 2 * st.rho_max / st.k_min ** 2 + 2 * st.R ** 2 * st.rho_max * ms_hat_sup ** 2


def check_pvar_second_moment_split(density: str) -> CheckResult:
    """Var <= E[psi~^2] = I_S + I_A (int_{S_K(R)} psi~^2 rho + int_{A_K(R)} psi^2 rho)."""
    st = setup(density)
    worst = None
    for c in _event_cases(density):
        for K in _bias_K(st):
            K = float(K)
            bs, _, sm, sp = _zone(st, K)
            for eps in EPS_GRID:
                m = _plugin_mean(st, c, K, eps)
                sc = eps / abs(K)
                tp = lambda s: plugin_paired_psi(bs + s, K, eps, c.est.pdf, st.R, st.rho) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
                iS = _sym_integral(tp, 0.0, st.R, sc, c.est.h / KDE_PANELS)
                f = lambda s: _psi_s(s, K, eps) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
                iA = _one_sided(f, st.R, sp, sc, 1.0) + _one_sided(f, st.R, sm, sc, -1.0)
                worst = _worse_eq(worst, float(m.second_moment), iS + iA, iS + iA, f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
                if float(m.variance) > float(m.second_moment):
                    worst = (float(m.variance), float(m.second_moment), math.inf, f"Var > E[psi~^2] at n1={c.n1}, K={K:.6g}")
    if worst is None:
        worst = (0.0, 0.0, 0.0, "no n1 in the event")
    return _equal("pvar_second_moment_split", density, f"{_V} (proof): Var <= E[psi~^2] = I_S + I_A", worst, MOMENTS_KDE_RTOL,
                  "numerics.estimator_moments('plugin') vs graded Gauss-Legendre of I_S + I_A (panels <= h/32 on S_K(R))",
                  "relative; MOMENTS_KDE_RTOL: estimator_moments does not resolve the KDE's kinks", detail=_skipped(density))


def check_pvar_ms_hat(density: str) -> CheckResult:
    """|psi~_{rho_hat,R}| <= M_S = (2||h||_{C^1} + O(nu'))/(|K| rho_min) on S_K(R), O(nu') = 2(nu + b_max nu')."""
    st = setup(density)
    worst = None
    for c in _event_cases(density):
        for K in st.gains:
            K = float(K)
            b, _ = _sk_points(st, K, 801)
            b = b[1:-1]  # the closed S_K(R) minus its two edges, where the rounding of b - b_s may leave the pairing zone
            nu, nup = _nu_at(c, st, np.concatenate([b, -2.0 / K - b]))
            ms = _ms_hat(st, K, nu, nup)
            for eps in EPS_GRID:
                v = np.abs(plugin_paired_psi(b, K, eps, c.est.pdf, st.R, st.rho))
                worst = _worse(worst, float(np.max(v)), ms, f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("pvar_ms_hat", density, f"{_V} (proof): |psi~_(rho_hat,R)| <= (2||h||_C1 + O(nu'))/(|K| rho_min) =: M_S", worst,
                  "numerics.plugin_paired_psi on 801 points of S_K(R)",
                  detail=_skipped(density) + f"; ||h||_C1(I) = max(||h||, ||h'||) = {st.h_c1_I:.4g}; O(nu') taken as 2(nu + b_max nu')")


def check_pvar_paired_zone(density: str) -> CheckResult:
    """I_S <= M_S^2 Pr(B in S_K(R)) <= M_S^2 2R ||rho||_inf."""
    st = setup(density)
    worst = None
    for c in _event_cases(density):
        for K in _bias_K(st):
            K = float(K)
            bs = -1.0 / K
            b, _ = _sk_points(st, K, 801)
            nu, nup = _nu_at(c, st, np.concatenate([b, -2.0 / K - b]))
            ms = _ms_hat(st, K, nu, nup)
            pS = float(st.rho.cdf(bs + st.R) - st.rho.cdf(bs - st.R))
            worst = _worse(worst, pS, 2 * st.R * st.rho_max, f"K={K:.6g} (Pr(S) vs 2R||rho||)")
            for eps in EPS_GRID:
                tp = lambda s: plugin_paired_psi(bs + s, K, eps, c.est.pdf, st.R, st.rho) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
                iS = _sym_integral(tp, 0.0, st.R, eps / abs(K), c.est.h / KDE_PANELS)
                worst = _worse(worst, iS, ms ** 2 * pS, f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("pvar_paired_zone", density, f"{_V} (proof): I_S <= M_S^2 Pr(B in S_K(R)) <= M_S^2 2R ||rho||_inf", worst,
                  "graded Gauss-Legendre", detail=_skipped(density))


def check_pvar_unpaired_domain(density: str) -> CheckResult:
    """"For b in A_K(R), |s| in [R, delta_K]": the largest |s| on A_K(R) against delta_K."""
    st = setup(density)
    worst = None
    for K in st.gains:
        bs, dk, sm, sp = _zone(st, float(K))
        worst = _worse(worst, max(sm, sp), dk, f"K={float(K):.6g} (max |s| on A_K(R) vs delta_K)")
    return _bound("pvar_unpaired_domain", density, f"{_V} (proof): for b in A_K(R), |s| in [R, delta_K]", worst,
                  "geometry of A_K(R) = [b_min, b_max] minus S_K(R)",
                  detail="A_K(R) reaches the far endpoint, |s| up to max(b_s - b_min, b_max - b_s) > delta_K unless b_s is the midpoint")


def check_pvar_unpaired_bound(density: str) -> CheckResult:
    """|psi|^2 <= b^2/(K^2 s^2); I_A <= 2 b_max^2 ||rho||/K_min^2 (1/R - 1/delta_K) <= 2 b_max^2 ||rho||/(K_min^2 R)."""
    st = setup(density)
    worst, worst_mid = None, None
    for K in st.gains:
        K = float(K)
        bs, dk, sm, sp = _zone(st, K)
        s = np.concatenate([np.linspace(st.R, sp, 200), -np.linspace(st.R, sm, 200)])
        for eps in EPS_GRID:
            ps2 = _psi_s(s, K, eps) ** 2
            rhs = (bs + s) ** 2 / (K * K * s * s)
            i = int(np.argmax(ps2 / rhs))
            worst = _worse(worst, ps2[i], rhs[i], f"K={K:.6g}, eps={eps:g}, s={s[i]:.4g} (|psi|^2 vs b^2/(K^2 s^2))")
            f = lambda x: _psi_s(x, K, eps) ** 2 * st.rho.pdf(bs + x)  # noqa: E731
            iA = _one_sided(f, st.R, sp, eps / abs(K), 1.0) + _one_sided(f, st.R, sm, eps / abs(K), -1.0)
            mid = 2 * st.rho.hi ** 2 * st.rho_max / st.k_min ** 2 * (1 / st.R - 1 / dk)
            worst_mid = _worse(worst_mid, iA, mid, f"K={K:.6g}, eps={eps:g}")
            worst = _worse(worst, iA, 2 * st.rho.hi ** 2 * st.rho_max / (st.k_min ** 2 * st.R), f"K={K:.6g}, eps={eps:g} (I_A vs final bound)")
    mid_ok = worst_mid[0] <= worst_mid[1] * (1 + BOUND_RTOL)
    r = _bound("pvar_unpaired_bound", density, f"{_V} (proof): I_A <= 2 b_max^2 ||rho||/K_min^2 (1/R - 1/delta_K) <= 2 b_max^2 ||rho||/(K_min^2 R)",
               worst, "graded Gauss-Legendre of I_A over the whole A_K(R)",
               detail=f"middle expression (1/R - 1/delta_K): {'holds' if mid_ok else 'FAILS'}, worst ratio {worst_mid[0] / worst_mid[1]:.4g} at {worst_mid[2]}")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and mid_ok)})


def _cs_for(st: Setup, c: _KdeCase) -> float:
    ms = 0.0
    for K in st.gains:
        b, _ = _sk_points(st, float(K), 801)
        nu, nup = _nu_at(c, st, np.concatenate([b, -2.0 / float(K) - b]))
        ms = max(ms, _ms_hat(st, float(K), nu, nup))
    return _C_sigma(st, ms)


def check_pvar_conclusion(density: str, C_sigma: Optional[float] = None) -> CheckResult:
    """Var[psi~_{rho_hat,R}] <= C_sigma/R, C_sigma = 2 b_max^2 ||rho||/K_min^2 + O(1) (O(1) = 2 R^2 ||rho|| M_S^2)."""
    st = setup(density)
    worst = None
    cs_used = []
    for c in _event_cases(density):
        cs = _cs_for(st, c) if C_sigma is None else C_sigma
        cs_used.append(f"n1={c.n1}: {cs:.4g}")
        for K in _bias_K(st):
            K = float(K)
            for eps in EPS_GRID:
                if eps > abs(K) * st.R:
                    continue
                m = _plugin_mean(st, c, K, eps)
                worst = _worse(worst, float(m.variance), cs / st.R, f"n1={c.n1}, K={K:.6g}, eps={eps:g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("pvar_conclusion", density, f"{_V}: Var[psi~_(rho_hat,R)] <= C_sigma/R, C_sigma = 2 b_max^2||rho||/K_min^2 + O(1)",
                  worst, "numerics.estimator_moments('plugin').variance vs C_sigma/R",
                  detail=_skipped(density) + "; C_sigma " + ", ".join(cs_used))


# =============================================================================
# prop:plug-and-solve-rate
# =============================================================================
_S = "prop:plug-and-solve-rate"


@lru_cache(maxsize=None)
def _pas(name: str, n1: int, seed: int) -> tuple[float, float, float, float, float, bool]:
    """(K_hat, F(K*, rho_hat), J(K_hat) - J*, min dF/dK on [K*, K_hat], max dF/dK there, event) for one seeded KDE."""
    st = setup(name)
    if seed == 0:
        c = _kde_case(name, n1)
        est, ev = c.est, c.event
    else:
        rng = np.random.default_rng(np.random.SeedSequence([KDE_SEED, _DENSITY_INDEX[name], n1, seed]))
        x = st.rho.sample(rng, n1)
        est = kde(x, algorithm2_bandwidth(x, S_ORDER), S_ORDER, support=st.rho.support)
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


def check_pas_ift(density: str) -> CheckResult:
    """eq. (plug-and-solve-ift): K_hat - K* = -(F(K*,rho_hat) - F(K*,rho))/dF/dK(xi, rho_hat), xi in [K*, K_hat] (MVT)."""
    st = setup(density)
    worst = None
    notes = []
    for n1, (kh, F0, gap, hmin, hmax, ev) in _pas_cases(density):
        if math.isnan(kh):
            notes.append(f"n1={n1}: no root in N_delta")
            worst = _worse(worst, math.inf, 1.0, f"n1={n1}: no plug-in root")
            continue
        q = -F0 / (kh - st.k_star)  # the dF/dK(xi) the identity requires
        notes.append(f"n1={n1}: K_hat={kh:.8g}, required dF/dK(xi)={q:.6g} in [{hmin:.6g}, {hmax:.6g}]")
        # q must lie in the range of dF/dK on [K*, K_hat] (9-point grid: widen by 1e-6 relative for the grid)
        worst = _worse(worst, max(hmin - q, q - hmax, 0.0) + 1.0, 1.0 + 1e-6 * abs(q), f"n1={n1}")
    return _bound("pas_ift", density, f"{_S} (proof): eq. (plug-and-solve-ift) K_hat - K* = -(F(K*,rho_hat) - F(K*,rho))/dF/dK(xi,rho_hat)",
                  worst, "numerics.plugin_pv_gradient root (Brent) and plugin_pv_hessian on [K*, K_hat] (KDE support domain)",
                  reason="MVT: the required derivative lies within the derivative's range on the segment (grid of 9, 1e-6 slack)",
                  detail="; ".join(notes))


def check_pas_derivative_floor(density: str) -> CheckResult:
    """|dF/dK(xi, rho_hat)| >= mu0/2 on [K*, K_hat] "for nu + nu' small enough"."""
    st = setup(density)
    worst = None
    notes = []
    for n1, (kh, F0, gap, hmin, hmax, ev) in _pas_cases(density):
        c = _kde_case(density, n1)
        notes.append(f"n1={n1}: min dF/dK={hmin:.4g} (nu+nu'={c.nu + c.nu_prime:.3g}, event {ev})")
        if not ev or math.isnan(kh):
            continue
        worst = _worse(worst, st.mu0 / 2, abs(hmin), f"n1={n1}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("pas_derivative_floor", density, f"{_S} (proof): |dF/dK(xi, rho_hat)| >= mu0/2", worst,
                  "numerics.plugin_pv_hessian on [K*, K_hat]", detail=f"mu0 = {st.mu0:.4g}; " + "; ".join(notes)
                  + "; reported as mu0/2 (value) vs min |dF/dK| (reference)")


def check_pas_J_bound(density: str) -> CheckResult:
    """eq. (plug-and-solve-J): J(K_hat) - J* = 1/2 H(xi') (K_hat-K*)^2 <= L0/(2 mu0^2/4) |F(K*,rho_hat) - F(K*,rho)|^2."""
    st = setup(density)
    worst = None
    for n1, (kh, F0, gap, hmin, hmax, ev) in _pas_cases(density):
        if not ev or math.isnan(kh):
            continue
        worst = _worse(worst, gap, st.L0 / (2 * st.mu0 ** 2 / 4) * F0 ** 2, f"n1={n1}")
        worst = _worse(worst, gap, st.L0 / 2 * (kh - st.k_star) ** 2 + 1e-16, f"n1={n1} (Taylor with d2J/dK2 <= L0)")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    return _bound("pas_J_bound", density, f"{_S} (proof): eq. (plug-and-solve-J) J(K_hat) - J* <= L0/(2 mu0^2/4) |F(K*,rho_hat) - F(K*,rho)|^2",
                  worst, "numerics.cost at K_hat and K*; F(K*, rho) = 0 (K* is the PV root)", detail=_skipped(density))


def check_pas_mse(density: str) -> CheckResult:
    """eq. (plug-and-solve-MSE): mean over seeds of J(K_hat) - J* <= 2 L0/mu0^2 mean |F(K*,rho_hat) - F(K*,rho)|^2."""
    st = setup(density)
    worst = None
    notes = []
    for n1 in N1_GRID[:2]:
        runs = [_pas(density, n1, sd) for sd in range(PAS_SEEDS)]
        ok = [r for r in runs if r[5] and not math.isnan(r[0])]
        if not ok:
            notes.append(f"n1={n1}: no seed in the event")
            continue
        mg = float(np.mean([r[2] for r in ok]))
        mf = float(np.mean([r[1] ** 2 for r in ok]))
        notes.append(f"n1={n1}: E[J(K_hat)-J*] = {mg:.3g}, 2L0/mu0^2 E|F|^2 = {2 * st.L0 / st.mu0 ** 2 * mf:.3g} ({len(ok)}/{PAS_SEEDS} seeds in the event)")
        worst = _worse(worst, mg, 2 * st.L0 / st.mu0 ** 2 * mf, f"n1={n1}")
    if worst is None:
        worst = (0.0, 1.0, "no seed in the event")
    return _bound("pas_mse", density, f"{_S} (proof): eq. (plug-and-solve-MSE) E[J(K_hat) - J*] <= 2L0/mu0^2 E|F(K*,rho_hat) - F(K*,rho)|^2",
                  worst, f"sample means over {PAS_SEEDS} seeded KDEs on the event (n1 = 1e3, 1e4)", detail="; ".join(notes))


# =============================================================================
# thm:total-sample-complexity-pl-basin, Steps 1-5
# =============================================================================
_TT = "thm:total-sample-complexity-pl-basin"


def check_budget_descent_lemma(density: str) -> CheckResult:
    """Step 1, eq. (descent-lemma): J_eps(K') <= J_eps(K) + J_eps'(K)(K'-K) + L0/2 (K'-K)^2 on N_delta."""
    st = setup(density)
    worst = None
    K = np.linspace(st.k_star - DELTA, st.k_star + DELTA, 15)
    for eps in (0.0, *EPS_GRID):
        J = np.asarray(numerics.cost(st.rho, K, eps))
        G = np.asarray(numerics.grad(st.rho, K, eps))
        lhs = J[None, :]
        rhs = J[:, None] + G[:, None] * (K[None, :] - K[:, None]) + st.L0 / 2 * (K[None, :] - K[:, None]) ** 2
        d = lhs - rhs
        i, j = np.unravel_index(int(np.argmax(d)), d.shape)
        worst = _worse(worst, float(lhs[0, j] - J[i]), float(rhs[i, j] - J[i]) + 1e-14, f"K={K[i]:.5g}, K'={K[j]:.5g}, eps={eps:g}")
    return _bound("budget_descent_lemma", density, f"{_TT} (proof, Step 1): eq. (descent-lemma) with L0 on N_delta", worst,
                  "numerics.cost/grad on 15 x 15 gain pairs; L0 = max Hessian (numerics.local_constants)",
                  reason="bound on J_eps(K') - J_eps(K); 1e-14 floor: the rounding of the cost difference")


def check_budget_projection(density: str) -> CheckResult:
    """Step 2: J_eps(Pi[K~]) <= J_eps(K~) for K~ outside N_delta, and eq. (projected-descent) for K in N_delta, steps g."""
    st = setup(density)
    worst = None
    a, b = st.k_star - DELTA, st.k_star + DELTA
    out = np.concatenate([np.linspace(a - 0.3, a, 13)[:-1], np.linspace(b, min(b + 0.3, -1.0 / st.rho.hi * 0.999), 13)[1:]])
    K = np.linspace(a, b, 9)
    for eps in EPS_GRID:
        Jo = np.asarray(numerics.cost(st.rho, out, eps))
        Jp = np.asarray(numerics.cost(st.rho, np.clip(out, a, b), eps))
        i = int(np.argmax(Jp - Jo))
        worst = _worse(worst, float(Jp[i]), float(Jo[i]), f"K~={out[i]:.5g}, eps={eps:g} (J(Pi K~) vs J(K~))")
        J = np.asarray(numerics.cost(st.rho, K, eps))
        G = np.asarray(numerics.grad(st.rho, K, eps))
        for g in np.linspace(-3 * st.L0 * DELTA, 3 * st.L0 * DELTA, 13):
            Kn = np.clip(K - g / st.L0, a, b)
            lhs = np.asarray(numerics.cost(st.rho, Kn, eps))
            rhs = J - G * g / st.L0 + g * g / (2 * st.L0)
            j = int(np.argmax(lhs - rhs))
            worst = _worse(worst, float(lhs[j] - J[j]) + 1.0, float(rhs[j] - J[j]) + 1.0 + 1e-14, f"K={K[j]:.5g}, g={g:.4g}, eps={eps:g} (projected descent, shifted by 1)")
    return _bound("budget_projection", density, f"{_TT} (proof, Step 2): J_eps(Pi[K~]) <= J_eps(K~); eq. (projected-descent)", worst,
                  "numerics.cost at K~ outside N_delta (up to 0.3 beyond, inside the stabilizing side) and on 9 x 13 (K, g) pairs",
                  reason="J_eps values are negative: compared via differences (+1 shift) with a 1e-14 rounding floor")


def _step_params(st: Setup, c: _KdeCase, eta: float) -> tuple[float, float, int, float, float]:
    """(R, eps, N, C_sigma, C_beta) of Algorithm 2 with the paper's C_sigma (explicit O(1)) and C_beta."""
    cs = _cs_for(st, c)
    cbb = float(numerics.bias_coefficient(st.rho, np.linspace(st.k_star - DELTA, st.k_star + DELTA, 161)).max())
    p = algorithm2_parameters(eta, s=S_ORDER, c_R=C_R, c_1=C_1, C_sigma=cs, mu0=st.mu0, L0=st.L0, cb_bar=cbb, tau=st.tau, delta=DELTA)
    cbeta = 4 * st.rho_max * _C_Delta(st) / st.k_min ** 2
    return p.R, p.eps, p.N, cs, cbeta


def check_budget_step3(density: str) -> CheckResult:
    """Step 3, eq. (step3-recursion): E[-grad g_hat/L0 + g_hat^2/(2L0)] = -grad^2/(2L0) + beta^2/(2L0) + Var/(2 L0 N) (cross term
    cancelled) <= -grad^2/(2L0) + (C_beta nu' R)^2/(2L0) + C_sigma/(2 L0 R N), with Algorithm 2's R, eps, N."""
    st = setup(density)
    worst = None
    ident = 0.0
    for c in _event_cases(density):
        for eta in ETA_GRID:
            R, eps, N, cs, cbeta = _step_params(st, c, eta)
            for K in _bias_K(st):
                K = float(K)
                m = estimator_moments("plugin", st.rho, K, eps, rho_hat=c.est.pdf, R=R, tau=st.tau)
                gr = float(numerics.grad(st.rho, K, eps))
                Eg, var = float(m.mean), float(m.variance)
                lhs_full = -gr * Eg / st.L0 + (Eg * Eg + var / N) / (2 * st.L0)
                beta = Eg - gr
                terms = beta * beta / (2 * st.L0) + var / (2 * st.L0 * N)
                ident = max(ident, abs(lhs_full - (-gr * gr / (2 * st.L0) + terms)) / max(abs(gr * Eg / st.L0), 1e-300))
                b, _ = _sk_points(st, K, 401)
                _, nup = _nu_at(c, st, np.concatenate([b, -2.0 / K - b]))
                bound = (cbeta * nup * R) ** 2 / (2 * st.L0) + cs / (2 * st.L0 * R * N)
                worst = _worse(worst, terms, bound, f"n1={c.n1}, eta={eta:g}, K={K:.6g}")
    if worst is None:
        worst = (0.0, 1.0, "no n1 in the event")
    r = _bound("budget_step3", density, f"{_TT} (proof, Step 3): eq. (step3-recursion), cross term cancelled, bias and variance bounded",
               worst, "exact conditional moments from numerics.estimator_moments('plugin') (mean, variance / N)",
               detail=_skipped(density) + f"; bias + variance terms (value) vs their bounds (reference); cross-term identity: max rel "
               f"err {ident:.2g} against |grad E[g_hat]|/L0")
    return CheckResult(**{**r.as_dict(), "passed": bool(r.passed and ident <= 1e-12)})


def check_budget_worst_case(density: str) -> CheckResult:
    """Step 3, complement event: |psi~_{rho_hat,R}| <= b_max/eps."""
    st = setup(density)
    worst = None
    b = np.linspace(st.rho.lo, st.rho.hi, 4001)
    for n1 in N1_GRID:
        c = _kde_case(density, n1)
        for K in st.gains:
            for eps in EPS_GRID:
                v = np.abs(plugin_paired_psi(b, float(K), eps, c.est.pdf, st.R, st.rho))
                worst = _worse(worst, float(np.max(v)), st.rho.hi / eps, f"n1={n1}, K={float(K):.6g}, eps={eps:g}")
    return _bound("budget_worst_case", density, f"{_TT} (proof, Step 3): worst case |psi~_(rho_hat,R)| <= b_max/eps", worst,
                  "numerics.plugin_paired_psi on 4001 points of the support, every KDE (event or not)")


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
            worst = _worse(worst, a, gamma ** n * a0 + c_ * st.L0 / st.mu0, f"c={c_:g}, n={n}")
    return _bound("budget_unroll", density, f"{_TT} (proof, Step 4): a_n <= gamma^n Delta_init + (bias + variance terms) L0/mu0 ... /(2 mu0)",
                  worst, "the recursion iterated with equality vs the unrolled bound", detail=f"gamma = 1 - mu0/L0 = {gamma:.6g}")


def check_budget_delta_init(density: str) -> CheckResult:
    """Delta_init = J_eps(K0) - J_eps* <= L0 delta^2/2 for K0 in N_delta (stated in the theorem)."""
    st = setup(density)
    worst = None
    for eps in EPS_GRID:
        ke, je = _k_eps_star(density, eps)
        for K0 in (st.k_star - DELTA, st.k_star + DELTA):
            d = float(numerics.cost(st.rho, K0, eps)) - je
            worst = _worse(worst, d, st.L0 * DELTA ** 2 / 2, f"K0={K0:.6g}, eps={eps:g} (K_eps*={ke:.6g})")
    return _bound("budget_delta_init", density, f"{_TT}: Delta_init = J_eps(K0) - J_eps* <= L0 delta^2/2 for K0 in N_delta", worst,
                  "numerics.cost at the ends of N_delta; L0 = max Hessian",
                  detail="the Taylor argument gives L0 |K0 - K_eps*|^2/2 with |K0 - K_eps*| up to 2 delta, i.e. 2 L0 delta^2")


def check_budget_floors(density: str) -> CheckResult:
    """Step 5: contraction gamma^{n*} Delta_bar <= eta/4, variance C_sigma/(2 mu0 R N) <= eta/4, bias (C_beta nu' R)^2/(2 mu0) <= eta/4,
    with Algorithm 2's parameters (section-6 c_R, c_1, c_h; the paper's C_sigma, C_beta) and nu' of a KDE with that n1."""
    st = setup(density)
    worst = None
    notes = []
    for eta in ETA_GRID:
        base = _kde_case(density, max(N1_GRID))
        R, eps, N, cs, cbeta = _step_params(st, base, eta)
        p = algorithm2_parameters(eta, s=S_ORDER, c_R=C_R, c_1=C_1, C_sigma=cs, mu0=st.mu0, L0=st.L0, cb_bar=1.0, tau=st.tau, delta=DELTA)
        gamma = 1 - st.mu0 / st.L0
        contraction = gamma ** p.n_star * p.Delta_bar
        variance = cs / (2 * st.mu0 * R * N)
        rng = np.random.default_rng(np.random.SeedSequence([KDE_SEED, _DENSITY_INDEX[density], p.n1, 99]))
        x = st.rho.sample(rng, p.n1)
        est = kde(x, algorithm2_bandwidth(x, S_ORDER, C_H), S_ORDER, support=st.rho.support)
        nup = sup_errors(est, st.rho, st.interval, n_grid=2001).nu_prime
        bias = (cbeta * nup * R) ** 2 / (2 * st.mu0)
        notes.append(f"eta={eta:g}: n1={p.n1}, n*={p.n_star}, N={N}, R={R:.4g}; contraction {contraction:.3g}, variance {variance:.3g}, "
                     f"bias {bias:.3g} (C_beta={cbeta:.4g}, nu'={nup:.3g}) vs eta/4={eta / 4:g}")
        for lab, v in (("contraction", contraction), ("variance", variance), ("bias", bias)):
            worst = _worse(worst, v, eta / 4, f"eta={eta:g} ({lab})")
    return _bound("budget_floors", density, f"{_TT} (proof, Step 5): contraction, variance and bias floors each <= eta/4", worst,
                  "algorithm2_parameters with section-6 (c_R, c_1, c_h) = (0.6, 0.5, 1), the paper's C_sigma and C_beta, a seeded KDE of size n1",
                  detail="; ".join(notes))


def check_budget_regularization_bias(density: str) -> CheckResult:
    """Step 5: |J_eps* - J*| <= eta/4 for eps = eta/(4 C_b_bar)."""
    st = setup(density)
    cbb = float(numerics.bias_coefficient(st.rho, np.linspace(st.k_star - DELTA, st.k_star + DELTA, 161)).max())
    j0 = float(numerics.cost(st.rho, st.k_star))
    worst = None
    for eta in (1e-1, *ETA_GRID):
        eps = eta / (4 * cbb)
        _, je = _k_eps_star(density, eps)
        worst = _worse(worst, abs(je - j0), eta / 4, f"eta={eta:g}, eps={eps:.3g}")
    return _bound("budget_regularization_bias", density, f"{_TT} (proof, Step 5): |J_eps* - J*| <= eta/4 for eps = eta/(4 C_b_bar)", worst,
                  "numerics.cost at K_eps* (Brent) and K*", detail=f"C_b_bar = {cbb:.6g}")


ALL_CHECKS: tuple[Callable[[str], CheckResult], ...] = (
    check_unbiased_split, check_unbiased_involution, check_unbiased_half_sum, check_unbiased_reflection,
    check_closed_form_sum, check_closed_form_tildepsi, check_pointwise_mvt, check_pointwise_ms_bound,
    check_variance_paired_zone, check_variance_unpaired_zone, check_variance_sigma2_bound, check_sigma_star_sup,
    check_pl_edge_distance, check_pl_boundary_bound, check_pl_far_bound, check_pl_constant_term, check_pl_linear_term,
    check_pl_quadratic_term, check_pl_near_decomposition, check_pl_L0_bound, check_pl_joint_continuity, check_pl_mu0_positive,
    check_plineq_taylor, check_plineq_mvt, check_plineq_chain, check_plineq_conclusion,
    check_persistence_sign_change, check_persistence_far_identity, check_persistence_linear_term,
    check_persistence_quadratic_term, check_persistence_ck, check_persistence_gap_bound,
    check_kde_event, check_delta_numerator, check_delta_rho_hat_min, check_delta_rho_hat_min_literal, check_delta_nprime_bound,
    check_delta_nprime_merged, check_delta_denominator, check_delta_conclusion,
    check_bias_representation, check_bias_parity, check_bias_delta_bound, check_bias_arctan_integral, check_bias_conclusion,
    check_pvar_second_moment_split, check_pvar_ms_hat, check_pvar_paired_zone, check_pvar_unpaired_domain,
    check_pvar_unpaired_bound, check_pvar_conclusion,
    check_pas_ift, check_pas_derivative_floor, check_pas_J_bound, check_pas_mse,
    check_budget_descent_lemma, check_budget_projection, check_budget_step3, check_budget_worst_case, check_budget_unroll,
    check_budget_delta_init, check_budget_floors, check_budget_regularization_bias,
)


def run_all(density_names: Sequence[str] = ("D1", "D2", "D3")) -> list[CheckResult]:
    """Every check of :data:`ALL_CHECKS` for every density."""
    return [chk(name) for name in density_names for chk in ALL_CHECKS]
