"""Second methods of the KDE-integral proof steps (prop:uniform-bias-bound, prop:uniform-variance-bound, Steps 3 and 5).

The float64 checks integrate the binned KDE with the graded Gauss-Legendre rule or call numerics.estimator_moments.
Here E[psi~_(rho_hat,R)], E[psi~^2], beta = int Delta psi rho_tilde and I_S are integrated in mpmath with rho_hat exact
and split at its kinks (:mod:`~.kde_integrals`), dJ_eps/dK is mp_reference's (:mod:`~.refs`) (or, where only beta is needed, int_S (psi~ - psi) rho
in the same pass) and the norms in C_Delta,
C_beta, ||rho|| are mpmath's (:func:`~.kde_steps.norms`).  They are evaluated at the check's smallest setting n1 = 1000 and
the float64 sweep's worst (K, eps), against the float64 side recomputed there by the check's own code (``float_at``);
a bound must hold in mpmath too when n1 = 1000 is in the event.  nu, nu' are the float64 measured sup errors.

Example
-------
>>> from proofs_checks.plugin_bias.steps import check_bias_representation
>>> r = check_bias_representation("D1")
>>> r.passed, r.independent[0][0].startswith("mpmath")
(True, True)
"""

from __future__ import annotations

import dataclasses
from typing import Any, Callable

import mpmath
from mpmath import mpf

from proofs_checks.basin import EPS_GRID, MOMENTS_KDE_RTOL, setup
from proofs_checks.independent import attach, worst_where
from proofs_checks.mp_steps import core, refs
from proofs_checks.mp_steps.kde_integrals import N1, moments, unpaired, zone_integrals
from proofs_checks.mp_steps.kde_steps import norms
from proofs_checks.result import CheckResult

__all__ = ["bias_representation", "bias_delta_bound", "bias_conclusion", "pvar_second_moment_split", "pvar_paired_zone",
           "pvar_conclusion", "budget_step3", "budget_floors"]

#: float64 vs mpmath on beta: the float64 side integrates the binned KDE (|pdf - pdf_exact| <= pdf_error_bound ~ 3e-7 of max rho_hat),
#: and beta cancels (measured: 4.4e-7 relative on D3 at n1 = 1000, K = -0.964859)
_BINNED = 1e-5
_AT = f"at n1={N1} (the smallest setting) and the worst (K, eps)"
_L = "mpmath (exact-KDE pieces, Gauss-Legendre)"


def _point(r: CheckResult, name: str) -> tuple[float, float] | None:
    w = worst_where(r)
    if "K" not in w:
        return None
    return core.nearest(setup(name).gains, w["K"]), core.nearest(EPS_GRID, w.get("eps", EPS_GRID[-1]))


def _event() -> Callable[[str], bool]:
    from proofs_checks.kde_cases import kde_case

    return lambda name: kde_case(name, N1).event


def _c_delta(name: str) -> mpf:
    nm = norms(name)
    return (nm["rho_I"] + nm["drho_I"]) / nm["rho_min_I"] ** 2


def _nup(name: str, K: float) -> float:
    from proofs_checks.kde_cases import kde_case, nu_on_pairs

    return nu_on_pairs(kde_case(name, N1), setup(name), K)[1]


def _float(r: CheckResult, float_at: Callable[..., tuple[float, float]], *point: Any) -> tuple[float, float]:
    """The float64 (LHS, RHS) at the second method's point: the sweep's own worst row when that is at n1 = N1 (the where
    string's K and eps are the nearest grid values), else ``float_at(*point)`` recomputes it with the check's code."""
    if int(worst_where(r).get("n1", -1)) == N1:
        return float(r.value), float(r.reference)
    return float_at(*point)


def _bound(r: CheckResult, label: str, lhs: Any, rhs: Any, lhs_f: float, rhs_f: float, rtol: float, event: bool, where: str,
           scale: float = 0.0) -> CheckResult:
    """Agree when LHS matches the float64 side at the same point within ``rtol`` max(|LHS|, ``scale``) (``scale``: the size the
    float64 error goes with, e.g. |E[psi~]| for beta = E[psi~] - J'), the ratio within the same relative amount and, on the event,
    the bound holds in mpmath."""
    lhs, rhs = mpf(lhs), mpf(rhs)
    ratio, ratio_f = float(lhs / rhs), lhs_f / rhs_f
    tol = float(r.tolerance) if r.tolerance is not None else 1.0
    room = rtol * max(abs(float(lhs)), scale, 1e-300)
    ok = (abs(float(lhs) - lhs_f) <= room and abs(ratio - ratio_f) <= room / abs(rhs_f) + rtol * abs(ratio_f)
          and (ratio <= tol or not r.passed or not event))
    return attach(r, label, ratio, bool(ok), f"{where}: mpmath LHS {float(lhs):.10g} vs float64 {lhs_f:.10g}, LHS/RHS {ratio:.10g} vs float64 "
                  f"{ratio_f:.10g} (rtol {rtol:g}){'' if event else '; outside the event there: values compared, the bound not required'}")


def bias_representation(r: CheckResult, name: str, float_at: Callable[..., tuple[float, float]]) -> CheckResult:
    """beta = E[psi~] - dJ_eps/dK = int Delta psi rho_tilde: both sides in mpmath (the identity), and against float64."""
    p = _point(r, name)
    if p is None:
        return attach(r, f"{_L}: no event case", 0.0, True, "nothing to re-evaluate")
    K, e = p
    st = setup(name)
    E1, _ = moments(name, N1, K, e, st.R)
    val, ref = E1 - refs.grad(name, K, e), zone_integrals(name, N1, K, e, st.R).beta
    val_f, ref_f = _float(r, float_at, N1, K, e)
    res = abs(val - ref) / max(1, abs(ref))
    ok = res <= float(r.tolerance) and abs(float(ref) - ref_f) <= 1e-6 * max(1.0, abs(ref_f))
    return attach(r, f"{_L} + mp_reference J_eps': E[psi~] - J_eps' vs int Delta psi rho_tilde {_AT}", float(res), bool(ok),
                  f"K={K:.6g}, eps={e:g}: mpmath residual {float(res):.3g} (tolerance {float(r.tolerance):g}); beta {float(ref):.12g} vs float64 {ref_f:.12g}")


def bias_delta_bound(r: CheckResult, name: str, float_at: Callable[..., tuple[float, float]]) -> CheckResult:
    p = _point(r, name)
    if p is None:
        return attach(r, f"{_L}: no event case", 0.0, True, "nothing to re-evaluate")
    K, e = p
    st = setup(name)
    beta = abs(zone_integrals(name, N1, K, e, st.R).beta)
    with mpmath.workdps(core.DPS):
        k, R = abs(mpf(K)), mpf(st.R)
        integ = 2 * R / k ** 2 - 2 * mpf(e) / k ** 3 * mpmath.atan(k * R / e)
        rhs = 2 * norms(name)["rho_max"] * _c_delta(name) * _nup(name, K) * integ
    return _bound(r, f"{_L}: |beta| / (2 ||rho|| C_Delta nu' int s^2/(K^2 s^2+eps^2)) (mpmath norms, closed-form integral) {_AT}",
                  beta, rhs, *_float(r, float_at, N1, K, e), _BINNED, _event()(name), f"K={K:.6g}, eps={e:g}")


def bias_conclusion(r: CheckResult, name: str, float_at: Callable[..., tuple[float, float]]) -> CheckResult:
    p = _point(r, name)
    if p is None:
        return attach(r, f"{_L}: no event case", 0.0, True, "nothing to re-evaluate")
    K, e = p
    st = setup(name)
    z = zone_integrals(name, N1, K, e, st.R)
    E1 = z.first + unpaired(name, K, e, st.R)[0]
    cb = 4 * norms(name)["rho_max"] * _c_delta(name) / mpf(st.k_min) ** 2
    return _bound(r, f"{_L}: |E[psi~] - J_eps'| = |int_S (psi~ - psi) rho| / (C_beta nu' R) (mpmath C_beta) {_AT}", abs(z.first - z.plain),
                  cb * _nup(name, K) * st.R, *_float(r, float_at, N1, K, e), MOMENTS_KDE_RTOL, _event()(name), f"K={K:.6g}, eps={e:g}",
                  scale=max(1.0, abs(float(E1))))


def pvar_second_moment_split(r: CheckResult, name: str, float_at: Callable[..., float]) -> CheckResult:
    p = _point(r, name)
    if p is None:
        return attach(r, f"{_L}: no event case", 0.0, True, "nothing to re-evaluate")
    K, e = p
    _, E2 = moments(name, N1, K, e, setup(name).R)
    fl = float_at(N1, K, e)
    err = abs(float(E2) - fl) / float(E2)
    return attach(r, f"{_L}: E[psi~^2] = I_S + I_A (exact-KDE pieces + tanh-sinh) vs numerics.estimator_moments {_AT}", float(err),
                  bool(err <= MOMENTS_KDE_RTOL), f"K={K:.6g}, eps={e:g}: mpmath {float(E2):.12g} vs float64 {fl:.12g} (rtol {MOMENTS_KDE_RTOL:g})")


def pvar_paired_zone(r: CheckResult, name: str, float_at: Callable[..., tuple[float, float]]) -> CheckResult:
    w, st, rr = worst_where(r), setup(name), core.rho(name)
    if "K" not in w:
        return attach(r, f"{_L}: no event case", 0.0, True, "nothing to re-evaluate")
    K = core.nearest(st.gains, w["K"])
    if "Pr(S)" in (r.detail or "").split(";")[0]:
        with mpmath.workdps(core.DPS):
            bs, R = -1 / mpf(K), mpf(st.R)
            pS = rr.cdf(bs + R) - rr.cdf(bs - R)
            return core.ratio_result(r, "mpmath: Pr(B in S_K(R)) (closed-form cdf) / (2R ||rho||_inf) (mpmath sup) at the worst K", pS,
                                     2 * R * norms(name)["rho_max"], rtol=1e-4)
    e = core.nearest(EPS_GRID, w["eps"])
    iS = zone_integrals(name, N1, K, e, st.R).second
    return _bound(r, f"{_L}: I_S (exact-KDE pieces) / (M_S^2 Pr(S)) {_AT}", iS, mpf(float_at(N1, K, e)[1]), *float_at(N1, K, e), 1e-6,
                  _event()(name), f"K={K:.6g}, eps={e:g}")


def pvar_conclusion(r: CheckResult, name: str, float_at: Callable[..., tuple[float, float]]) -> CheckResult:
    p = _point(r, name)
    if p is None:
        return attach(r, f"{_L}: no event case", 0.0, True, "nothing to re-evaluate")
    K, e = p
    E1, E2 = moments(name, N1, K, e, setup(name).R)
    lhs_f, rhs_f = _float(r, float_at, N1, K, e)
    return _bound(r, f"{_L}: Var[psi~] = E[psi~^2] - E[psi~]^2 / (C_sigma/R) {_AT}", E2 - E1 * E1, rhs_f, lhs_f, rhs_f, MOMENTS_KDE_RTOL,
                  _event()(name), f"K={K:.6g}, eps={e:g}")


def budget_step3(r: CheckResult, name: str, float_at: Callable[..., tuple]) -> CheckResult:
    """Step 3's bias + variance terms beta^2/(2L0) + Var/(2 L0 N) at Algorithm 2's (R, eps, N) for the worst (eta, K)."""
    w = worst_where(r)
    if "K" not in w:
        return attach(r, f"{_L}: no event case", 0.0, True, "nothing to re-evaluate")
    st = setup(name)
    K = core.nearest(st.gains, w["K"])
    terms_f, bound_f, R, e, N, beta_f, var_f = float_at(N1, w["eta"], K)
    E1, E2 = moments(name, N1, K, e, R)
    z = zone_integrals(name, N1, K, e, R)
    beta, var = z.first - z.plain, E2 - E1 * E1  # E[psi~] - J_eps' = int_S (psi~ - psi) rho: the unpaired zone cancels
    terms = beta * beta / (2 * st.L0) + var / (2 * st.L0 * N)
    ratio, tol = float(terms / mpf(bound_f)), float(r.tolerance)
    # estimator_moments' E[psi~] is accurate to ~MOMENTS_KDE_RTOL |E[psi~]|, and beta^2 amplifies that when beta is small: compare
    # beta and Var themselves, and the bound in mpmath
    ok = (abs(float(beta) - beta_f) <= MOMENTS_KDE_RTOL * max(1.0, abs(float(E1))) and abs(float(var) - var_f) <= MOMENTS_KDE_RTOL * float(var)
          and (ratio <= tol or not r.passed or not _event()(name)))
    return attach(r, f"{_L}: (beta^2/(2L0) + Var/(2 L0 N)) / bound at Algorithm 2's (R, eps, N) {_AT.replace('(K, eps)', '(eta, K)')}", ratio,
                  bool(ok), f"eta={w['eta']:g}, K={K:.6g}, R={R:.4g}, eps={e:.3g}: mpmath beta {float(beta):.10g} vs float64 {beta_f:.10g}, Var "
                  f"{float(var):.10g} vs {var_f:.10g} (rtol {MOMENTS_KDE_RTOL:g}); terms/bound {ratio:.10g} vs float64 {terms_f / bound_f:.10g}")


def budget_floors(r: CheckResult, name: str, inputs: Callable[[float], tuple]) -> CheckResult:
    """Step 5's bias floor (C_beta nu' R)^2/(2 mu0) at the worst eta: C_beta with mpmath norms, nu' = |rho_hat' - rho'| summed exactly
    at the float64 sup's point (``inputs(eta)`` = (R, the seeded KDE, the float64 argmax of |rho_hat' - rho'|, mu0, the float64 floor))."""
    from proofs_checks.mp_steps.kde import ExactKde

    w = worst_where(r)
    head = (r.detail or "").split(";")[0]
    if "(bias)" not in head:
        return attach(r, "mpmath: the worst floor is not the bias floor", float(r.error), True, "re-evaluated only for the bias floor")
    R, est, b_arg, mu0, floor_f = inputs(w["eta"])
    ex, rr = ExactKde(est), core.rho(name)
    st = setup(name)
    with mpmath.workdps(core.DPS):
        d = ex.dpdf(b_arg)
        nup = abs(mpf(d.numerator) / d.denominator - rr.dpdf(b_arg))
        cb = 4 * norms(name)["rho_max"] * _c_delta(name) / mpf(st.k_min) ** 2
        floor = (cb * nup * mpf(R)) ** 2 / (2 * mpf(mu0))
    out = core.ratio_result(r, "exact rationals (rho_hat' summed exactly at the float64 sup's point) + mpmath C_beta: bias floor / (eta/4), worst eta",
                            floor, mpf(w["eta"]) / 4, rtol=1e-4, note=f"float64 floor {floor_f:.10g}")
    if out.independent and "INDEPENDENT METHOD DISAGREES" in (out.detail or "") and r.undecided:
        out = dataclasses.replace(out, undecided="")  # the failure is no longer the measured floor at section 6's c_1
    return out
