"""mpmath second methods of the paired estimator's proof steps (prop:unbiased-variance-psi-tilde (a)-(e)).

Each function takes the float64 check of :mod:`proofs_checks.pairing` and its density, re-evaluates the
step in mpmath at the worst (K, eps[, s]) of the sweep (the exact grid point: :func:`~.core.nearest`)
and attaches it (:mod:`proofs_checks.independent`):

* the zone S_K = [b_s - delta_K, b_s + delta_K], the literal paired estimator
  psi~ = (rho psi + rho_bar psi_bar)/(rho + rho_bar) and rho_min(K) = inf_{|s| <= delta_K} (rho(b_s+s) + rho(b_s-s))/2
  (golden-section refined), M_S(K) = ||h'||_inf/(|K| rho_min(K)), all in mpmath;
* integrals over S_K and A_K by tanh-sinh split at the pole and the eps-peak.

Example
-------
>>> from proofs_checks.pairing import check_closed_form_sum
>>> r = check_closed_form_sum("D1")
>>> r.passed, r.independent[0][0].startswith("mpmath")
(True, True)
"""

from __future__ import annotations

from functools import lru_cache

import mpmath
from mpmath import mpf

from proofs_checks.basin import EPS_GRID, setup
from proofs_checks.independent import attach, worst_where
from proofs_checks.mp_steps import core
from proofs_checks.result import CheckResult

__all__ = ["zone", "paired", "rho_min", "m_s", "mean_paired", "second_moment_parts", "unbiased_split", "unbiased_involution",
           "unbiased_half_sum", "unbiased_reflection", "closed_form_sum", "closed_form_tildepsi", "pointwise_mvt",
           "pointwise_ms_bound", "variance_paired_zone", "variance_unpaired_zone", "variance_sigma2_bound", "sigma_star_sup"]

_L = "mpmath"


def zone(name: str, K: float) -> tuple[mpf, mpf, mpf, mpf]:
    """(b_s, delta_K, b_s - b_min, b_max - b_s) in mpmath."""
    r = core.rho(name)
    bs = -1 / mpf(K)
    return bs, min(bs - r.lo, r.hi - bs), bs - r.lo, r.hi - bs


def paired(name: str, K: float, e: float, s: mpf) -> mpf:
    """psi~(b_s + s), the literal definition (psi where rho + rho_bar = 0)."""
    r = core.rho(name)
    bs = -1 / mpf(K)
    rp, rm = r.pdf(bs + s), r.pdf(bs - s)
    if rp + rm == 0:
        return core.psi_s(s, K, e)
    return (rp * core.psi_s(s, K, e) + rm * core.psi_s(-s, K, e)) / (rp + rm)


@lru_cache(maxsize=None)
def h_prime_sup(name: str) -> mpf:
    r = core.rho(name)
    return core.sup_abs(lambda b: core.h_prime(r, b), r.lo, r.hi, n=200)


@lru_cache(maxsize=None)
def rho_min(name: str, K: float) -> mpf:
    r = core.rho(name)
    with mpmath.workdps(core.DPS):
        bs, dk, _, _ = zone(name, K)
        return core.inf_of(lambda s: (r.pdf(bs + s) + r.pdf(bs - s)) / 2, 0, dk)


def m_s(name: str, K: float) -> mpf:
    rm = rho_min(name, K)
    return mpmath.inf if rm == 0 else h_prime_sup(name) / (abs(mpf(K)) * rm)


def _point(r: CheckResult, name: str) -> tuple[float, float]:
    w = worst_where(r)
    return core.nearest(setup(name).gains, w["K"]), core.nearest(EPS_GRID, w["eps"])


def _peak(K: float, e: float) -> mpf:
    return mpf(e) / abs(mpf(K))


@lru_cache(maxsize=None)
def mean_paired(name: str, K: float, e: float, dps: int = 12) -> tuple[mpf, mpf]:
    """(int_S N rho, int_A psi rho): E[psi~] = their sum (prop (a)), at ``dps`` digits."""
    r = core.rho(name)
    with mpmath.workdps(dps):
        bs, dk, sm, sp = zone(name, K)
        iS = core.quad_split(lambda s: paired(name, K, e, s) * r.pdf(bs + s), -dk, dk, 0, _peak(K, e), dps=dps)
        iA = core.quad_split(lambda b: core.psi(b, K, e) * r.pdf(b), r.lo, bs - dk, dps=dps) if sm > dk else mpf(0)
        iA += core.quad_split(lambda b: core.psi(b, K, e) * r.pdf(b), bs + dk, r.hi, dps=dps) if sp > dk else 0
        return iS, iA


@lru_cache(maxsize=None)
def second_moment_parts(name: str, K: float, e: float) -> tuple[mpf, mpf, mpf]:
    """(int_S psi~^2 rho, int_A psi^2 rho, Pr(S_K)) at 9 digits (the bounds using them are compared to 1e-6)."""
    r = core.rho(name)
    with mpmath.workdps(9):
        bs, dk, sm, sp = zone(name, K)
        iS = core.quad_split(lambda s: paired(name, K, e, s) ** 2 * r.pdf(bs + s), -dk, dk, 0, _peak(K, e), dps=9)
        f = lambda b: core.psi(b, K, e) ** 2 * r.pdf(b)  # noqa: E731
        iA = (core.quad_split(f, r.lo, bs - dk, dps=9) if sm > dk else mpf(0)) + (core.quad_split(f, bs + dk, r.hi, dps=9) if sp > dk else 0)
        pS = r.cdf(bs + dk) - r.cdf(bs - dk)
        return iS, iA, pS


def unbiased_split(r: CheckResult, name: str) -> CheckResult:
    K, e = _point(r, name)
    iS, iA = mean_paired(name, K, e)
    return core.identity_result(r, "mpmath: int_S N rho + int_A psi rho (tanh-sinh, 12 digits) vs numerics' mean at the worst (K, eps)",
                                r.value, iS + iA, max(1, abs(iS + iA)), float(r.tolerance))


def unbiased_involution(r: CheckResult, name: str) -> CheckResult:
    K, e = _point(r, name)
    rr = core.rho(name)
    with mpmath.workdps(core.QUAD_DPS):
        bs, dk, _, _ = zone(name, K)
        b = core.quad_split(lambda s: paired(name, K, e, s) * rr.pdf(bs - s), -dk, dk, 0, _peak(K, e))
    return core.identity_result(r, "mpmath: int_S N rho(2 b_s - b) (tanh-sinh) vs the float64 int_S N rho at the worst (K, eps)",
                                r.value, b, max(1, abs(b)), float(r.tolerance))


def unbiased_half_sum(r: CheckResult, name: str) -> CheckResult:
    K, e = _point(r, name)
    rr = core.rho(name)
    with mpmath.workdps(core.QUAD_DPS):
        bs, dk, _, _ = zone(name, K)
        b = core.quad_split(lambda s: rr.pdf(bs + s) * core.psi_s(s, K, e), -dk, dk, 0, _peak(K, e))
    return core.identity_result(r, "mpmath: 1/2 int_S [rho psi + rho_bar psi_bar] = int_S rho psi (tanh-sinh) vs the float64 int_S N rho",
                                r.value, b, max(1, abs(b)), float(r.tolerance))


def unbiased_reflection(r: CheckResult, name: str) -> CheckResult:
    K, e = _point(r, name)
    rr = core.rho(name)
    with mpmath.workdps(core.QUAD_DPS):
        bs, dk, _, _ = zone(name, K)
        b = core.quad_split(lambda x: rr.pdf(x) * core.psi(x, K, e), bs - dk, bs + dk, bs, _peak(K, e))
    return core.identity_result(r, "mpmath: int_S rho psi db (tanh-sinh, direct) vs the float64 reflected half sums",
                                r.value, b, max(1, abs(b)), float(r.tolerance))


def closed_form_sum(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    K, e, s = core.nearest(setup(name).gains, w["K"]), core.nearest(EPS_GRID, w["eps"]), w["s"]
    rr = core.rho(name)
    with mpmath.workdps(core.DPS):
        bs, k, s = -1 / mpf(K), mpf(K), mpf(s)
        lhs = rr.pdf(bs + s) * core.psi_s(s, K, e) + rr.pdf(bs - s) * core.psi_s(-s, K, e)
        rhs = k * s * (core.h(rr, bs + s) - core.h(rr, bs - s)) / (k * k * s * s + mpf(e) ** 2)
        size = abs(rr.pdf(bs + s) * core.psi_s(s, K, e)) + abs(rr.pdf(bs - s) * core.psi_s(-s, K, e)) + 1
        return core.identity_result(r, "mpmath: both sides at the worst (K, eps, s), 30 digits", lhs, rhs, size, float(r.tolerance))


def closed_form_tildepsi(r: CheckResult, name: str) -> CheckResult:
    from numerics.estimators import paired_psi  # the code under test, evaluated at one point
    w = worst_where(r)
    st = setup(name)
    K, e, s = core.nearest(st.gains, w["K"]), core.nearest(EPS_GRID, w["eps"]), w["s"]
    B = -1.0 / K + s  # the float point numerics sees; mpmath takes it exactly
    with mpmath.workdps(core.DPS):
        ref = paired(name, K, e, mpf(B) + 1 / mpf(K))
        val = float(paired_psi(B, K, e, st.rho))
        return core.identity_result(r, "mpmath: the literal (rho psi + rho_bar psi_bar)/(rho + rho_bar) vs numerics.paired_psi at the worst point",
                                    val, ref, max(1, abs(ref)), float(r.tolerance))


def pointwise_mvt(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    K = core.nearest(setup(name).gains, w["K"])
    rr = core.rho(name)
    with mpmath.workdps(core.DPS):
        bs, dk, _, _ = zone(name, K)
        s = core.nearest([dk * i / 400 for i in range(1, 401)], w["s"])
        s = mpf(s)
        lhs = abs(core.h(rr, bs + s) - core.h(rr, bs - s))
        return core.ratio_result(r, "mpmath: |h(b_s+s) - h(b_s-s)| / (2 s ||h'||_inf) (sup refined) at the worst (K, s)",
                                 lhs, 2 * s * h_prime_sup(name), rtol=1e-4, note="s read at 4 digits")


def pointwise_ms_bound(r: CheckResult, name: str) -> CheckResult:
    """The bound |psi~| <= M_S(K) at the worst (K, eps): sup_S |psi~| (mpmath, refined) vs M_S (mpmath)."""
    w = worst_where(r)
    K, e = core.nearest(setup(name).gains, w["K"]), core.nearest(EPS_GRID, w["eps"])
    with mpmath.workdps(core.DPS):
        _, dk, _, _ = zone(name, K)
        ms = m_s(name, K)
        if ms == mpmath.inf:
            return attach(r, "mpmath: M_S(K) at the worst K", "inf", r.error == 0.0 or not r.passed, "rho_min(K) = 0 in mpmath too")
        if "(|psi~| vs M_S)" in (r.detail or "").split(";")[0]:
            top = core.sup_abs(lambda s: paired(name, K, e, s), -dk, dk, n=200)
            return core.ratio_result(r, "mpmath: sup_S |psi~| / M_S(K) (golden-refined sup and rho_min) at the worst (K, eps)", top, ms,
                                     rtol=1e-3, note="the float64 sweep is a 799-point grid")
        s, k = dk * 399 / 400, abs(mpf(K))  # the grid's largest |s|: the middle bound's maximum
        mid = k * s * s / (k * k * s * s + mpf(e) ** 2) * h_prime_sup(name) / rho_min(name, K)
        return core.ratio_result(r, "mpmath: |K| s^2/(K^2 s^2+eps^2) ||h'||/rho_min(K) / M_S(K) (refined sup, rho_min) at the worst (K, eps)",
                                 mid, ms, rtol=1e-6)


def variance_paired_zone(r: CheckResult, name: str) -> CheckResult:
    K, e = _point(r, name)
    iS, _, pS = second_moment_parts(name, K, e)
    ms = m_s(name, K)
    return core.ratio_result(r, "mpmath: int_S psi~^2 rho / (M_S^2 Pr(S_K)) (tanh-sinh, refined M_S) at the worst (K, eps)", iS, ms * ms * pS)


def variance_unpaired_zone(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    K = core.nearest(setup(name).gains, w["K"])
    rr = core.rho(name)
    with mpmath.workdps(core.DPS):
        bs, dk, sm, sp = zone(name, K)
        a, b = (bs + dk, rr.hi) if sp > dk else (rr.lo, bs - dk)
        sup_a = core.sup_abs(lambda x: x / (1 + x * K), a, b)
        if "eps" not in w:  # |K| delta_K vs inf_A |1 + bK|
            low = core.inf_of(lambda x: abs(1 + x * K), a, b)
            return core.ratio_result(r, "mpmath: |K| delta_K / inf_A |1+bK| at the worst K", abs(mpf(K)) * dk, low, rtol=1e-9)
        e = core.nearest(EPS_GRID, w["eps"])
        if "b" in w:  # |psi| <= |b|/|1+bK| at a point: the ratio |v|^2/(v^2 + eps^2) <= 1 exactly
            x = mpf(w["b"])
            return core.ratio_result(r, "mpmath: |psi(b)| / (|b|/|1+bK|) at the worst (K, eps, b)", abs(core.psi(x, K, e)), abs(x / (1 + x * K)),
                                     rtol=1e-3, note="b read at 4 digits")
        _, iA, _ = second_moment_parts(name, K, e)
        return core.ratio_result(r, "mpmath: int_A psi^2 rho / sup_A |b/(1+bK)|^2 (tanh-sinh, refined sup) at the worst (K, eps)", iA, sup_a ** 2)


def variance_sigma2_bound(r: CheckResult, name: str) -> CheckResult:
    K, e = _point(r, name)
    iS, iA, pS = second_moment_parts(name, K, e)
    m1 = sum(mean_paired(name, K, e, 9))
    second = iS + iA
    if "Var vs" in (r.detail or ""):
        return core.ratio_result(r, "mpmath: Var[psi~] / E[psi~^2] (tanh-sinh) at the worst (K, eps)", second - m1 * m1, second, rtol=1e-6)
    rr = core.rho(name)
    with mpmath.workdps(core.DPS):
        bs, dk, sm, sp = zone(name, K)
        a, b = (bs + dk, rr.hi) if sp > dk else (rr.lo, bs - dk)
        sup_a = mpf(0) if b - a < mpf(10) ** -14 else core.sup_abs(lambda x: x / (1 + x * K), a, b)
        ms = m_s(name, K)
        return core.ratio_result(r, "mpmath: E[psi~^2] / (M_S^2 Pr(S_K) + sup_A|b/(1+bK)|^2) at the worst (K, eps)", second, ms * ms * pS + sup_a ** 2)


def sigma_star_sup(r: CheckResult, name: str) -> CheckResult:
    """sup over the N_delta grid of eq. (sigma2_bound) in mpmath: finite iff the float64 value is, and equal to 1e-6."""
    st = setup(name)
    rr = core.rho(name)
    vals = []
    with mpmath.workdps(core.DPS):
        mid = -2 / (rr.lo + rr.hi)
        for K in st.gains:
            # the grid's midpoint gain is float(-2/(b_min+b_max)): mpmath takes the exact midpoint (there rho_min(K) = 0 for D2)
            K = mid if float(K) == float(mid) else float(K)
            bs, dk, sm, sp = zone(name, K)
            ms = m_s(name, K)
            far = sp if sp > dk else -sm
            sup_a = mpf(0) if abs(abs(far) - dk) < mpf(10) ** -14 else abs((bs + mpmath.sign(far) * dk) / (mpf(K) * dk))
            p = rr.cdf(bs + dk) - rr.cdf(bs - dk)
            vals.append(ms * ms * p + sup_a ** 2)
        top = max(vals)
    fl = float(r.value)
    same = (top == mpmath.inf and fl == float("inf")) or (top != mpmath.inf and abs(float(top) - fl) <= 1e-6 * abs(fl))
    return attach(r, "mpmath: sup_{N_delta grid} of eq. (sigma2_bound) (refined rho_min, closed-form Pr(S_K))",
                  "inf" if top == mpmath.inf else float(top), bool(same), "finite and within 1e-6 of float64, or infinite in both")
