"""mpmath / exact-rational second methods of lem:uniform-PL-constant (Appendix A) and thm:uniform-epsilon-pl-inequality.

Each function takes a float64 check of :mod:`proofs_checks.pl_constant` or :mod:`proofs_checks.pl_inequality`
and its density, re-evaluates the step at the sweep's worst (K, eps) and attaches the result:

* the paper's constants C_B, C_I^near (linear and quadratic), C_I^far and L0 with the sup norms of rho, g, g', g''
  taken in mpmath (golden-refined) instead of numpy grids, tau = min(b_s - b_min, b_max - b_s) at K* +- delta;
* B_eps, I_eps, d2J_eps/dK2, J_eps, dJ_eps/dK from :mod:`proofs_checks.references.mp` (tanh-sinh, subtracted PV);
* the edge distances in exact rationals (:class:`fractions.Fraction` of the float gains).

Example
-------
>>> from proofs_checks.pl_constant import check_pl_edge_distance
>>> r = check_pl_edge_distance("D2")
>>> r.passed, r.independent[0][0].startswith("exact rationals")
(True, True)
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import mpmath
import numpy as np
from mpmath import mpf

from proofs_checks.basin import DELTA, EPS_GRID, setup
from proofs_checks.independent import attach, worst_where
from proofs_checks.mp_steps import core, refs
from proofs_checks.references import mp as mpr
from proofs_checks.result import CheckResult

__all__ = ["constants", "pl_edge_distance", "pl_boundary_bound", "pl_far_bound", "pl_constant_term", "pl_linear_term",
           "pl_quadratic_term", "pl_near_decomposition", "pl_L0_bound", "pl_joint_continuity", "pl_mu0_positive",
           "plineq_taylor", "plineq_mvt", "plineq_chain", "plineq_conclusion"]

@lru_cache(maxsize=None)
def constants(name: str) -> dict[str, mpf]:
    """tau, K_min, R and the paper's C_B, C_lin, C_quad, C_far, L0 with mpmath sup norms."""
    st, r = setup(name), core.rho(name)
    with mpmath.workdps(core.DPS):
        tau = min(min(-1 / mpf(k) - r.lo, r.hi + 1 / mpf(k)) for k in (st.k_star - DELTA, st.k_star + DELTA))
        kmin, R = abs(mpf(st.k_star)) - mpf(DELTA), tau / 2
        sup = {n: core.sup_abs(f, r.lo, r.hi, n=100) for n, f in (("rho", r.pdf), ("g", lambda b: core.g(r, b)),
                                                                   ("g1", lambda b: core.g1(r, b)), ("g2", lambda b: core.g2(r, b)))}
        out = {"tau": tau, "kmin": kmin, "R": R, "C_B": sup["rho"] * (r.hi ** 2 + r.lo ** 2) / (tau * kmin ** 2),
               "C_far": (r.hi - r.lo) * sup["g"] / (kmin * kmin * tau / 2), "C_lin": 2 * sup["g1"] * R / kmin ** 2,
               "C_quad": sup["g2"] * R ** 2 / (2 * kmin ** 2)}
        out["L0"] = out["C_B"] + out["C_lin"] + out["C_quad"] + out["C_far"]
        return out


def _ke(r: CheckResult, name: str) -> tuple[float, float]:
    w = worst_where(r)
    return core.nearest(setup(name).gains, w["K"]), core.nearest((0.0, *EPS_GRID, 1.0), w.get("eps", 0.0))


def pl_edge_distance(r: CheckResult, name: str) -> CheckResult:
    st = setup(name)
    lo, hi = Fraction(str(st.rho.lo)), Fraction(str(st.rho.hi))
    ks = [Fraction(float(k)) for k in np.linspace(st.k_star - DELTA, st.k_star + DELTA, 201)]
    tau = min(min(-1 / k - lo, hi + 1 / k) for k in (ks[0], ks[-1]))
    lhs = tau * (abs(Fraction(st.k_star)) - Fraction(DELTA))
    low = min(abs(1 + e * k) for k in ks for e in (lo, hi))
    ratio = lhs / low
    ok = abs(float(ratio) - float(r.error)) <= 1e-12 and (ratio <= 1 or not r.passed)
    return attach(r, "exact rationals: tau (|K*| - delta) / min |1 + b K| over the 201 gains and b in {b_min, b_max}", float(ratio), ok,
                  f"exact ratio {float(ratio):.15g} (the float64 side adds a 1e-15 rounding slack)")


def pl_boundary_bound(r: CheckResult, name: str) -> CheckResult:
    K, e = _ke(r, name)
    rr, c = core.rho(name), constants(name)
    with mpmath.workdps(core.DPS):
        k, e2 = mpf(K), mpf(e) ** 2
        own = sum(sg * rr.pdf(b) * b * b * (1 + b * k) / ((1 + b * k) ** 2 + e2) for b, sg in ((rr.hi, 1), (rr.lo, -1))) / k
        return core.ratio_result(r, "mpmath: |B_eps(K)| / C_B (eq. hess_B, mpmath sup rho) at the worst (K, eps)", abs(own), c["C_B"], rtol=1e-9)


def pl_far_bound(r: CheckResult, name: str) -> CheckResult:
    K, e = _ke(r, name)
    rr, c = core.rho(name), constants(name)
    with mpmath.workdps(core.QUAD_DPS):
        bs, k = -1 / mpf(K), mpf(K)
        f = lambda b: core.g(rr, b) * (1 + b * k) / ((1 + b * k) ** 2 + mpf(e) ** 2)  # noqa: E731
        R = mpf(setup(name).R)
        val = (mpmath.quad(f, [rr.lo, bs - R]) if bs - R > rr.lo else 0) + (mpmath.quad(f, [bs + R, rr.hi]) if bs + R < rr.hi else 0)
        return core.ratio_result(r, "mpmath: |I_eps^far(K)| (tanh-sinh) / C_I^far (mpmath sup|g|) at the worst (K, eps)", abs(val / k), c["C_far"],
                                 rtol=1e-6)


def pl_constant_term(r: CheckResult, name: str) -> CheckResult:
    K, e = _ke(r, name)
    with mpmath.workdps(core.DPS):
        k, R = mpf(K), mpf(setup(name).R)
        F = lambda s: mpmath.log(k * k * s * s + mpf(e) ** 2) / (2 * k)  # noqa: E731  an antiderivative of K s/(K^2 s^2 + eps^2)
        pos, neg = F(R) - F(0), F(0) - F(-R)
        return core.identity_result(r, "mpmath: the two halves from the antiderivative log(K^2 s^2 + eps^2)/(2K), at the worst (K, eps)",
                                    pos + neg, 0, pos, float(r.tolerance))


def pl_linear_term(r: CheckResult, name: str) -> CheckResult:
    K, e = _ke(r, name)
    rr, c = core.rho(name), constants(name)
    with mpmath.workdps(core.QUAD_DPS):
        k, R = mpf(K), mpf(setup(name).R)
        q = core.quad_split(lambda s: s * s / (k * k * s * s + mpf(e) ** 2), -R, R, 0, mpf(e) / abs(k))
        lin = -core.g1(rr, -1 / k) * q
        return core.ratio_result(r, "mpmath: |linear term| (tanh-sinh) / (2 sup|g'| R/K_min^2) (mpmath sup) at the worst (K, eps)", abs(lin), c["C_lin"],
                                 rtol=1e-2, note="the float64 sup|g'| is a finite-difference grid inside [b_min + 2e-3, b_max - 2e-3] (0.5% low on D2)")


def pl_quadratic_term(r: CheckResult, name: str) -> CheckResult:
    K, e = _ke(r, name)
    rr, c = core.rho(name), constants(name)
    with mpmath.workdps(core.QUAD_DPS):
        k, R, bs = mpf(K), mpf(setup(name).R), -1 / mpf(K)
        g0, g1 = core.g(rr, bs), core.g1(rr, bs)
        q = core.quad_split(lambda s: (core.g(rr, bs + s) - g0 - s * g1) * s / (k * k * s * s + mpf(e) ** 2), -R, R, 0, mpf(e) / abs(k))
        ok_side = abs(q) <= c["C_quad"] * (1 + 1e-9) + 1e-11
    return attach(r, "mpmath: |quadratic remainder| (tanh-sinh) <= ||g''|| R^2/(2 K_min^2) (mpmath sup) at the worst (K, eps)",
                  float(abs(q) / c["C_quad"]) if c["C_quad"] else float(abs(q)), bool(ok_side or not r.passed),
                  "the remainder is O(eps)-small against its bound: compared as a bound, not a ratio")


def pl_near_decomposition(r: CheckResult, name: str) -> CheckResult:
    from numerics import hessian_parts  # the code under test at the worst point
    K, e = _ke(r, name)
    ref = mpr.integral_term(refs.density(name), K, e, dps=12)
    val = float(hessian_parts(setup(name).rho, K, e).integral)
    return core.identity_result(r, "mp_reference.integral_term (mpmath, subtracted PV / tanh-sinh) vs numerics I_eps at the worst (K, eps)",
                                val, ref, max(1, abs(ref)), float(r.tolerance))


def pl_L0_bound(r: CheckResult, name: str) -> CheckResult:
    K, e = _ke(r, name)
    H = refs.hessian(name, K, e)
    return core.ratio_result(r, "mp_reference.hessian (mpmath) / L0 (mpmath sup norms) at the worst (K, eps)", abs(H), constants(name)["L0"],
                             rtol=1e-2, note="the float64 L0 takes sup|g'|, sup|g''| on finite-difference grids")


def _argext(name: str, eps: float, which: str) -> float:
    import numerics  # locates the grid point only; the value there is recomputed in mpmath

    st = setup(name)
    H = np.asarray(numerics.hessian(st.rho, st.gains, eps))
    if which == "diff":
        H = np.abs(H - np.asarray(numerics.hessian(st.rho, st.gains, 0.0)))
        return float(st.gains[int(np.argmax(H))])
    return float(st.gains[int(np.argmin(H))])


def pl_joint_continuity(r: CheckResult, name: str) -> CheckResult:
    e = min(EPS_GRID)
    K = _argext(name, e, "diff")
    d = abs(refs.hessian(name, K, e) - refs.hessian(name, K, 0.0))
    ok = abs(float(d) - float(r.value)) <= 1e-4 * float(r.value) + 1e-11 and (float(d) <= float(r.tolerance) or not r.passed)
    return attach(r, "mp_reference.hessian (mpmath): |H(K, 1e-6) - H(K, 0)| at the float64 sup's gain", float(d), bool(ok),
                  f"mpmath {float(d):.6g} vs float64 {float(r.value):.6g}")


def pl_mu0_positive(r: CheckResult, name: str) -> CheckResult:
    import numerics

    st = setup(name)
    mins = [(float(np.min(np.asarray(numerics.hessian(st.rho, st.gains, e)))), e) for e in (0.0, *EPS_GRID)]
    _, e = min(mins)
    K = _argext(name, e, "min")
    H = refs.hessian(name, K, e)
    ok = abs(float(H) - float(r.value)) <= 1e-9 * abs(float(r.value)) and (H >= st.mu0 * (1 - 1e-9) or not r.passed)
    return attach(r, "mp_reference.hessian (mpmath) at the grid minimum's (K, eps), against mu0", float(H), bool(ok),
                  f"mpmath H = {float(H):.10g} vs float64 grid minimum {float(r.value):.10g}; mu0 = {st.mu0:.10g}")


def _pl_point(r: CheckResult, name: str) -> tuple[float, float, float, mpf, mpf, mpf]:
    """(K, eps, K_eps*) and mpmath J_eps(K), J_eps(K_eps*), dJ_eps/dK(K) at the worst point (K_eps* of the float64
    side is certified as a root below: |dJ_eps/dK(K_eps*)| in mpmath is part of the agreement)."""
    from proofs_checks.basin import k_eps_star

    w = worst_where(r)
    st = setup(name)
    K = core.nearest(np.linspace(st.k_star - DELTA, st.k_star + DELTA, 41), w["K"])
    e = core.nearest(EPS_GRID, w["eps"])
    ke, _ = k_eps_star(name, e)
    return K, e, ke, *_mp_j(name, K, e), _mp_j(name, ke, e)[0]


def _mp_j(name: str, K: float, e: float) -> tuple[mpf, mpf]:
    return refs.cost(name, K, e), refs.grad(name, K, e)


def _root_ok(name: str, ke: float, e: float) -> bool:
    return refs.is_root(name, ke, e)


def _pl_attach(r: CheckResult, name: str, label: str, lhs: mpf, rhs: mpf, ke: float, e: float, floor: float = 1e-15) -> CheckResult:
    ok_root = _root_ok(name, ke, e)
    out = core.ratio_result(r, label, lhs, rhs + floor, rtol=1e-6)
    return out if ok_root else attach(out, "mpmath: J'_eps(K_eps*)", float(_mp_j(name, ke, e)[1]), False, "K_eps* is not a root in mpmath")


def plineq_taylor(r: CheckResult, name: str) -> CheckResult:
    K, e, ke, J, G, je = _pl_point(r, name)
    mu0 = setup(name).mu0
    return _pl_attach(r, name, "mpmath: mu0/2 (K - K_eps*)^2 / (J_eps(K) - J_eps*) (mp_reference.cost) at the worst (K, eps)",
                      mu0 / 2 * (mpf(K) - ke) ** 2, max(J - je, 0), ke, e)


def plineq_mvt(r: CheckResult, name: str) -> CheckResult:
    K, e, ke, J, G, je = _pl_point(r, name)
    return _pl_attach(r, name, "mpmath: mu0 |K - K_eps*| / |J'_eps(K)| (mp_reference.grad) at the worst (K, eps)",
                      setup(name).mu0 * abs(mpf(K) - ke), abs(G), ke, e)


def plineq_chain(r: CheckResult, name: str) -> CheckResult:
    K, e, ke, J, G, je = _pl_point(r, name)
    mu0 = setup(name).mu0
    return _pl_attach(r, name, "mpmath: mu0 (J_eps(K) - J_eps*) / (mu0^2/2 (K - K_eps*)^2) (mp_reference.cost) at the worst (K, eps)",
                      mu0 * (J - je), mu0 ** 2 / 2 * (mpf(K) - ke) ** 2, ke, e)


def plineq_conclusion(r: CheckResult, name: str) -> CheckResult:
    K, e, ke, J, G, je = _pl_point(r, name)
    return _pl_attach(r, name, "mpmath: mu0 (J_eps(K) - J_eps*) / (1/2 J'_eps(K)^2) (mp_reference.cost, grad) at the worst (K, eps)",
                      setup(name).mu0 * (J - je), G * G / 2, ke, e)

