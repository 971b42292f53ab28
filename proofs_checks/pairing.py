r"""def:symmetric-pairing-estimator and prop:unbiased-variance-psi-tilde: the paired estimator psi~.

On the symmetric zone S_K = {|b - b_s| <= delta_K} the estimator pairs B with its reflection
B_bar = 2 b_s - B: psi~ = [rho(B) psi(B) + rho(B_bar) psi(B_bar)]/(rho(B) + rho(B_bar)), psi on A_K.
(a) E[psi~] = dJ_eps/dK; (b) eq. tildepsi_s: psi~(b_s + s) = K s [h(b_s+s) - h(b_s-s)]/((K^2 s^2 + eps^2)(rho + rho_bar)),
h = b rho; (c) |psi~| <= M_S(K) = ||h'||/(|K| rho_min(K)) (eq. tildepsi_bound); (d) the variance bound
eq. sigma2_bound; (e) its sup over N_delta is finite.  Checked exactly (sympy, generic rho) and step by
step on the N_delta grid (graded Gauss-Legendre, numerics.paired_psi, estimator_moments).

Example
-------
>>> check_tildepsi_closed_form().passed
True
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np
import sympy as sp

import numerics
from numerics.estimators import estimator_moments, paired_psi
from proofs_checks.basin import BOUND_RTOL, EPS_GRID, INTEGRAL_RTOL, POINT_RTOL, Setup, psi, psi_s, rho_min_K, setup, zone
from proofs_checks.independent import second_method
from proofs_checks.mp_steps import pairing as mp2
from proofs_checks.references.graded_gl import one_sided, quad_pieces, sym_integral
from proofs_checks.result import CheckResult
from proofs_checks.sweep import bound_result, check_name, equality_result, sweep_error, sweep_ratio, worse_ratio
from proofs_checks.symbolic import (METHOD_SIMPLIFY, Kreal, eps, exact_check, is_identically_zero, make_result, psi_expr, rho,
                                    s, symmetrize)

__all__ = [
    "check_pole_factorization",
    "check_tildepsi_closed_form",
    "check_unbiasedness_symmetrization",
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
]


def check_pole_factorization() -> CheckResult:
    """``1 + (b_sing +- s) K = +- K s`` with ``b_sing = -1/K``."""
    bs = -1 / Kreal
    e_plus = 1 + (bs + s) * Kreal - Kreal * s
    e_minus = 1 + (bs - s) * Kreal + Kreal * s
    ok = is_identically_zero(e_plus) and is_identically_zero(e_minus)
    return make_result("identity.pole_factorization", "prop:unbiased-variance-psi-tilde (b) proof; prop:non-lebesgue-gradient",
                   "1 + (b_sing +- s)K = +-Ks", f"residuals {sp.simplify(e_plus)}, {sp.simplify(e_minus)}",
                   ok, METHOD_SIMPLIFY, "")


def check_tildepsi_closed_form() -> CheckResult:
    """eq. (tildepsi_s): the paired estimator on the symmetric zone, generic rho (sympy Function)."""
    bs = -1 / Kreal
    bp, bm = bs + s, bs - s
    paired = (rho(bp) * psi_expr(bp) + rho(bm) * psi_expr(bm)) / (rho(bp) + rho(bm))
    hfun = lambda x: x * rho(x)  # noqa: E731  h(b) := b rho(b)
    printed = Kreal * s * (hfun(bp) - hfun(bm)) / ((Kreal**2 * s**2 + eps**2) * (rho(bp) + rho(bm)))
    return exact_check("identity.tildepsi_closed_form", "eq. (tildepsi_s), prop:unbiased-variance-psi-tilde (b)",
                       printed, paired, detail_pass="closed form holds for arbitrary rho")


def check_unbiasedness_symmetrization() -> CheckResult:
    """prop:unbiased-variance-psi-tilde (a): ``int_S N rho = int_S rho psi`` via the reflection ``b -> 2b_s - b``."""
    bs = -1 / Kreal
    B = bs + s
    Bbar = bs - s
    N = (rho(B) * psi_expr(B) + rho(Bbar) * psi_expr(Bbar)) / (rho(B) + rho(Bbar))
    e = symmetrize(N * rho(B)) - symmetrize(rho(B) * psi_expr(B))
    return exact_check("identity.unbiasedness_symmetrization", "prop:unbiased-variance-psi-tilde (a)",
                       sp.Integer(0), e, method="sympy: symmetrized integrands agree (integrals over S_K equal)",
                       detail_pass="E[tilde psi] = E[psi] on the symmetric zone for arbitrary rho")


_P = "prop:unbiased-variance-psi-tilde"


def _N_of(st: Setup, K: float, eps: float) -> Callable[[np.ndarray], np.ndarray]:
    """N(b_s + s) = [rho psi + rho_bar psi_bar]/(rho + rho_bar), literal, in the s variable."""
    rho = st.rho
    bs = -1.0 / K

    def N(s: np.ndarray) -> np.ndarray:
        rp, rm = rho.pdf(bs + s), rho.pdf(bs - s)
        tot = rp + rm
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(tot > 0, (rp * psi_s(s, K, eps) + rm * psi_s(-s, K, eps)) / np.where(tot > 0, tot, 1.0),
                            psi_s(s, K, eps))
    return N


def _m_s(st: Setup, K: float) -> tuple[float, float]:
    """(rho_min(K), M_S(K) = ||h'||_inf/(|K| rho_min(K))), M_S = inf where rho_min(K) = 0 (prop (c))."""
    rmin = rho_min_K(st.rho, K)
    return rmin, (math.inf if rmin == 0 else st.h_prime_sup / (abs(K) * rmin))


def _paired_integral(st: Setup, K: float, eps: float) -> tuple[Callable[[np.ndarray], np.ndarray], float]:
    """(N, int_{S_K} N rho db) by graded Gauss-Legendre, N of :func:`_N_of`."""
    bs, dk, _, _ = zone(st, float(K))
    N = _N_of(st, float(K), eps)
    return N, sym_integral(lambda s: N(s) * st.rho.pdf(bs + s), 0.0, dk, eps / abs(K))


@second_method(mp2.unbiased_split)
def check_unbiased_split(density: str) -> CheckResult:
    """(a) E[psi~] = int_S N rho db + int_A psi rho db, against numerics.estimator_moments("paired").mean."""
    st = setup(density)

    def at(K, eps):
        bs, dk, sm, sp = zone(st, float(K))
        sc = eps / abs(K)
        N, iS = _paired_integral(st, K, eps)
        iA = one_sided(lambda s: psi_s(s, float(K), eps) * st.rho.pdf(bs + s), dk, sp, sc, 1.0) if sp > dk else 0.0
        iA += one_sided(lambda s: psi_s(s, float(K), eps) * st.rho.pdf(bs + s), dk, sm, sc, -1.0) if sm > dk else 0.0
        m = estimator_moments("paired", st.rho, float(K), eps).mean
        return float(m), iS + iA, max(1.0, abs(iS + iA)), f"K={K:.6g}, eps={eps:g}"
    return equality_result("unbiased_split", density, f"{_P} (a) proof: E[psi~] = int_S N rho db + int_A psi rho db",
                           sweep_error(at, st.gains, EPS_GRID), INTEGRAL_RTOL,
                           "graded Gauss-Legendre of the literal split vs numerics.estimator_moments mean",
                           "two quadratures of bounded integrands, ~1e-13 each", detail="error relative to max(1, |E|)")


@second_method(mp2.unbiased_involution)
def check_unbiased_involution(density: str) -> CheckResult:
    """(a) int_S N(b) rho(b) db = int_S N(b) rho(2 b_s - b) db (N symmetric, b -> 2b_s - b has Jacobian 1)."""
    st = setup(density)

    def at(K, eps):
        bs, dk, _, _ = zone(st, float(K))
        N, a = _paired_integral(st, K, eps)
        b = sym_integral(lambda s: N(s) * st.rho.pdf(bs - s), 0.0, dk, eps / abs(K))
        return a, b, max(1.0, abs(b)), f"K={K:.6g}, eps={eps:g}"
    return equality_result("unbiased_involution", density, f"{_P} (a) proof: int_S N rho db = int_S N rho(2b_sing - b) db",
                           sweep_error(at, st.gains, EPS_GRID), INTEGRAL_RTOL, "graded Gauss-Legendre, both sides",
                           "bounded integrands (N is O(1))")


@second_method(mp2.unbiased_half_sum)
def check_unbiased_half_sum(density: str) -> CheckResult:
    """(a) int_S N rho = 1/2 int_S [rho psi + rho_bar psi_bar] db."""
    st = setup(density)

    def at(K, eps):
        bs, dk, _, _ = zone(st, float(K))
        _, a = _paired_integral(st, K, eps)
        # the half sum, integrated on each half-line separately (each piece is O(log(1/eps)))
        f = lambda s: 0.5 * (st.rho.pdf(bs + s) * psi_s(s, float(K), eps) + st.rho.pdf(bs - s) * psi_s(-s, float(K), eps))  # noqa: E731
        b = sym_integral(f, 0.0, dk, eps / abs(K))
        return a, b, max(1.0, abs(b)), f"K={K:.6g}, eps={eps:g}"
    return equality_result("unbiased_half_sum", density, f"{_P} (a) proof: int_S N rho db = 1/2 int_S [rho psi + rho_bar psi_bar] db",
                           sweep_error(at, st.gains, EPS_GRID), INTEGRAL_RTOL, "graded Gauss-Legendre, both sides",
                           "the right side cancels O(1/eps) peaks to O(1)")


@second_method(mp2.unbiased_reflection)
def check_unbiased_reflection(density: str) -> CheckResult:
    """(a) 1/2 int_S rho psi + 1/2 int_S rho(b') psi(b') db' = int_S rho psi db, and the conclusion E[psi~] = dJ_eps/dK."""
    st = setup(density)

    def at(K, eps):
        bs, dk, _, _ = zone(st, float(K))
        sc = eps / abs(K)
        f = lambda s: st.rho.pdf(bs + s) * psi_s(s, float(K), eps)  # noqa: E731
        lhs = sym_integral(lambda s: 0.5 * (f(s) + f(-s)), 0.0, dk, sc)
        rhs = quad_pieces(lambda b: float(st.rho.pdf(np.array(b)) * psi(np.array(b), float(K), eps)), bs, bs - dk, bs + dk, sc)
        return lhs, rhs, max(1.0, abs(rhs)), f"K={K:.6g}, eps={eps:g}"
    worst = sweep_error(at, st.gains, EPS_GRID)
    K = st.k_star
    concl = max(abs(float(estimator_moments("paired", st.rho, K, e).mean) - float(numerics.grad(st.rho, K, e))) for e in EPS_GRID)
    return equality_result("unbiased_reflection", density, f"{_P} (a) proof: 1/2 int_S rho psi + 1/2 int_S rho(b') psi(b') db' = int_S rho psi db",
                           worst, 1e-9, "graded Gauss-Legendre (reflected) vs scipy.integrate.quad (direct, split at b_s +- (eps/|K|) 4^k)",
                           "quad of an O(1/eps) peak split into pieces: ~1e-11 absolute per piece",
                           detail=f"conclusion (a) at K*: max_eps |E[psi~] - dJ_eps/dK| = {concl:.3g} (estimator_moments vs numerics.grad)")


@second_method(mp2.closed_form_sum)
def check_closed_form_sum(density: str) -> CheckResult:
    """(b) rho(b_s+s) psi(b_s+s) + rho(b_s-s) psi(b_s-s) = K s [h(b_s+s) - h(b_s-s)]/(K^2 s^2 + eps^2)."""
    st = setup(density)
    h = lambda b: b * st.rho.pdf(b)  # noqa: E731

    def at(K, eps):
        K = float(K)
        bs, dk, _, _ = zone(st, K)
        s = np.linspace(-dk, dk, 401)
        lhs = st.rho.pdf(bs + s) * psi_s(s, K, eps) + st.rho.pdf(bs - s) * psi_s(-s, K, eps)
        rhs = K * s * (h(bs + s) - h(bs - s)) / (K * K * s * s + eps * eps)
        # the left side adds two O(|b|/(|K||s|)) terms: its rounding is ~1e-16 times their size
        size = np.abs(st.rho.pdf(bs + s) * psi_s(s, K, eps)) + np.abs(st.rho.pdf(bs - s) * psi_s(-s, K, eps)) + 1.0
        i = int(np.argmax(np.abs(lhs - rhs) / size))
        return float(lhs[i]), float(rhs[i]), float(size[i]), f"K={K:.6g}, eps={eps:g}, s={s[i]:.4g}"
    return equality_result("closed_form_sum", density, f"{_P} (b) proof: rho psi + rho_bar psi_bar = K s [h(b_s+s) - h(b_s-s)]/(K^2 s^2 + eps^2)",
                           sweep_error(at, st.gains, EPS_GRID), POINT_RTOL,
                           "psi with 1 + (b_s +- s)K = +-Ks (as in the proof) vs the closed form", "float64 sums of O(1/eps) terms",
                           detail="error relative to |rho psi| + |rho_bar psi_bar| + 1")


@second_method(mp2.closed_form_tildepsi)
def check_closed_form_tildepsi(density: str) -> CheckResult:
    """(b) eq. (tildepsi_s): numerics.paired_psi against the closed form (evaluated here)."""
    st = setup(density)
    h = lambda b: b * st.rho.pdf(b)  # noqa: E731

    def at(K, eps):
        K = float(K)
        bs, dk, _, _ = zone(st, K)
        s = np.linspace(-dk, dk, 401)[1:-1]
        ref = K * s * (h(bs + s) - h(bs - s)) / ((K * K * s * s + eps * eps) * (st.rho.pdf(bs + s) + st.rho.pdf(bs - s)))
        val = paired_psi(bs + s, K, eps, st.rho)
        i = int(np.argmax(np.abs(val - ref) / np.maximum(1.0, np.abs(ref))))
        return float(val[i]), float(ref[i]), max(1.0, abs(float(ref[i]))), f"K={K:.6g}, eps={eps:g}, s={s[i]:.4g}"
    return equality_result("closed_form_tildepsi", density, f"{_P} (b): eq. (tildepsi_s) closed form of psi~ on S_K",
                           sweep_error(at, st.gains, EPS_GRID), 1e-9, "numerics.paired_psi vs eq. (tildepsi_s) written out here",
                           "paired_psi uses 1 + BK = K(B - b_s) with b_s = -1/K rounded: a relative 1e-16 in b_s moves s by ~1e-16 and "
                           "psi~ by ~1e-16/eps^2 * s^2 ~ 1e-10 near |s| ~ eps")


@second_method(mp2.pointwise_mvt)
def check_pointwise_mvt(density: str) -> CheckResult:
    """(c) |h(b_s+s) - h(b_s-s)| <= 2|s| ||h'||_inf (mean value theorem)."""
    st = setup(density)

    def at(K):
        bs, dk, _, _ = zone(st, float(K))
        s = np.linspace(dk / 400, dk, 400)
        lhs = np.abs((bs + s) * st.rho.pdf(bs + s) - (bs - s) * st.rho.pdf(bs - s))
        rhs = 2 * s * st.h_prime_sup
        i = int(np.argmax(lhs / rhs))
        return lhs[i], rhs[i], f"K={K:.6g}, s={s[i]:.4g}"
    return bound_result("pointwise_mvt", density, f"{_P} (c) proof: |h(b_s+s) - h(b_s-s)| <= 2|s| ||h'||_inf", sweep_ratio(at, st.gains),
                        "grid of s in (0, delta_K]; ||h'||_inf over the support (20001 points)",
                        detail=f"||h'||_inf = {st.h_prime_sup:.6g}")


@second_method(mp2.pointwise_ms_bound)
def check_pointwise_ms_bound(density: str) -> CheckResult:
    """(c) eq. (tildepsi_bound): |psi~(B)| <= |K| s^2/(K^2 s^2 + eps^2) ||h'||/rho_min(K) <= M_S(K) = ||h'||/(|K| rho_min(K))."""
    st = setup(density)
    worst, worst_mid, infs = None, None, []
    for K in st.gains:
        K = float(K)
        bs, dk, _, _ = zone(st, K)
        rmin, ms = _m_s(st, K)
        if ms == math.inf:
            infs.append(f"K={K:.6g} (b_s={bs:.6g}): rho_min(K) = 0, M_S = inf")
        s = np.linspace(-dk, dk, 801)[1:-1]
        for eps in EPS_GRID:
            val = np.abs(paired_psi(bs + s, K, eps, st.rho))
            with np.errstate(divide="ignore", invalid="ignore"):
                mid = np.abs(K) * s * s / (K * K * s * s + eps * eps) * (st.h_prime_sup / rmin if rmin > 0 else math.inf)
            with np.errstate(divide="ignore", invalid="ignore"):
                i = int(np.argmax(np.nan_to_num(val / mid)))
            worst_mid = worse_ratio(worst_mid, val[i], mid[i], f"K={K:.6g}, eps={eps:g}, s={s[i]:.4g}")
            j = int(np.argmax(mid)) if np.all(np.isfinite(mid)) else 0
            worst = worse_ratio(worst, float(mid[j]), ms, f"K={K:.6g}, eps={eps:g}")
            worst = worse_ratio(worst, float(np.max(val)), ms, f"K={K:.6g}, eps={eps:g} (|psi~| vs M_S)")
    r = bound_result("pointwise_ms_bound", density, f"{_P} (c) proof: |psi~| <= |K| s^2/(K^2 s^2+eps^2) ||h'||/rho_min(K) <= ||h'||/(|K| rho_min(K)) = M_S(K)",
                     worst, "numerics.paired_psi on 799 points of S_K per (K, eps); M_S from its definition",
                     detail=f"first inequality: worst ratio {worst_mid[0] / worst_mid[1] if worst_mid[1] else 0:.6g} at {worst_mid[2]}; "
                     + ("; ".join(infs) if infs else "M_S finite on the grid"))
    ok = r.passed and worst_mid[0] <= worst_mid[1] * (1 + BOUND_RTOL)
    return CheckResult(**{**r.as_dict(), "passed": bool(ok)})


def _second_moment_parts(st: Setup, K: float, eps: float) -> tuple[float, float, float]:
    """(int_S psi~^2 rho, int_A psi^2 rho, Pr(S)) by graded Gauss-Legendre."""
    bs, dk, sm, sp = zone(st, K)
    sc = eps / abs(K)
    tp = lambda s: paired_psi(np.clip(bs + s, st.rho.lo, st.rho.hi), K, eps, st.rho) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
    iS = sym_integral(tp, 0.0, dk, sc)
    f = lambda s: psi_s(s, K, eps) ** 2 * st.rho.pdf(bs + s)  # noqa: E731
    iA = (one_sided(f, dk, sp, sc, 1.0) if sp > dk else 0.0) + (one_sided(f, dk, sm, sc, -1.0) if sm > dk else 0.0)
    pS = float(st.rho.cdf(bs + dk) - st.rho.cdf(bs - dk))
    return iS, iA, pS


@second_method(mp2.variance_paired_zone)
def check_variance_paired_zone(density: str) -> CheckResult:
    """(d) int_S psi~^2 rho db <= M_S(K)^2 Pr(B in S_K)."""
    st = setup(density)

    def at(K, eps):
        K = float(K)
        _, ms = _m_s(st, K)
        iS, _, pS = _second_moment_parts(st, K, eps)
        return iS, ms * ms * pS, f"K={K:.6g}, eps={eps:g}"
    return bound_result("variance_paired_zone", density, f"{_P} (d) proof: int_S psi~^2 rho db <= M_S(K)^2 Pr(B in S_K)",
                        sweep_ratio(at, st.gains, EPS_GRID),
                        "graded Gauss-Legendre of psi~^2 rho on S_K (numerics.paired_psi) vs the paper's constant")


@second_method(mp2.variance_unpaired_zone)
def check_variance_unpaired_zone(density: str) -> CheckResult:
    """(d) on A_K: inf |1+bK| >= |K| delta_K, |psi| <= |b|/|1+bK| <= sup_A |b/(1+bK)|; int_A psi^2 rho <= sup_A^2."""
    st = setup(density)

    def at(K):
        K = float(K)
        bs, dk, sm, sp = zone(st, K)
        far = sp if sp > dk else -sm
        if abs(abs(far) - dk) < 1e-14:
            return None  # A_K empty (pole at the midpoint)
        s = np.linspace(dk, abs(far), 400) * np.sign(far)
        b = bs + s
        v = np.abs(1 + b * K)
        rows = [(abs(K) * dk, float(np.min(v)) * (1 + 1e-15), f"K={K:.6g} (|K| delta_K vs inf_A |1+bK|)")]
        supA = float(np.max(np.abs(b) / v))
        for eps in EPS_GRID:
            ps = np.abs(psi(b, K, eps))
            i = int(np.argmax(ps / (np.abs(b) / v)))
            rows.append((ps[i], float(np.abs(b[i]) / v[i]), f"K={K:.6g}, eps={eps:g}, b={b[i]:.4g}"))
            _, iA, _ = _second_moment_parts(st, K, eps)
            rows.append((iA, supA ** 2, f"K={K:.6g}, eps={eps:g} (int_A psi^2 rho vs sup_A^2)"))
        return rows
    return bound_result("variance_unpaired_zone", density, f"{_P} (d) proof: |psi| <= |b|/|1+bK| <= sup_A |b/(1+bK)| on A_K (inf_A |1+bK| >= |K| delta_K)",
                        sweep_ratio(at, st.gains), "grid of A_K; int_A psi^2 rho by graded Gauss-Legendre")


@second_method(mp2.variance_sigma2_bound)
def check_variance_sigma2_bound(density: str) -> CheckResult:
    """(d) Var[psi~] <= E[psi~^2] <= M_S^2 Pr(S_K) + sup_A |b/(1+bK)|^2 = eq. (sigma2_bound)."""
    st = setup(density)

    def at(K, eps):
        K = float(K)
        bs, dk, sm, sp = zone(st, K)
        _, ms = _m_s(st, K)
        far = sp if sp > dk else -sm
        supA = 0.0 if abs(abs(far) - dk) < 1e-14 else abs((bs + far - np.sign(far) * (abs(far) - dk)) / (K * dk))
        m = estimator_moments("paired", st.rho, K, eps)
        return [(float(m.variance), float(m.second_moment) * (1 + 1e-15), f"K={K:.6g}, eps={eps:g} (Var vs E[psi~^2])"),
                (float(m.second_moment), ms * ms * float(st.rho.cdf(bs + dk) - st.rho.cdf(bs - dk)) + supA ** 2, f"K={K:.6g}, eps={eps:g}")]
    return bound_result("variance_sigma2_bound", density, f"{_P} (d): Var[psi~] <= M_S(K)^2 Pr(B in S_K) + sup_A |b/(1+bK)|^2 (eq. sigma2_bound)",
                        sweep_ratio(at, st.gains, EPS_GRID), "numerics.estimator_moments('paired') vs the bound from its definition")


@second_method(mp2.sigma_star_sup)
def check_sigma_star_sup(density: str) -> CheckResult:
    """(e) sigma_star^2(N_delta) = sup_{N_delta} of eq. (sigma2_bound) < inf (continuity of M_S, sup_A on N_delta)."""
    st = setup(density)
    vals = []
    for K in st.gains:
        K = float(K)
        bs, dk, sm, sp = zone(st, K)
        _, ms = _m_s(st, K)
        far = sp if sp > dk else -sm
        supA = 0.0 if abs(abs(far) - dk) < 1e-14 else abs((bs + np.sign(far) * dk) / (K * dk))
        vals.append(ms * ms * float(st.rho.cdf(bs + dk) - st.rho.cdf(bs - dk)) + supA ** 2)
    sup = max(vals)
    at = float(st.gains[int(np.argmax(vals))])
    return CheckResult(name=check_name("sigma_star_sup", density), ref=f"{_P} (e): sigma_star^2(N_delta) = sup_{{N_delta}} sigma_star^2(K) < inf",
                       reference="finite", value=sup, error=None, tolerance=None, passed=bool(math.isfinite(sup)),
                       method="eq. (sigma2_bound) on the N_delta grid (with the midpoint gain when inside)",
                       reason="(e) asserts finiteness", error_kind="abs",
                       detail=f"sup at K={at:.6g}; rho_min literal inf over N_delta = {st.rho_min_literal:.3g}"
                       + ("; rho_min(K) = 0 there: M_S = inf (D2 has rho(b_min) = rho(b_max) = 0, outside asm:regularity)" if not math.isfinite(sup) else ""))
