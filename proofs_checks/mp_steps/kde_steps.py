"""Second methods of the pointwise KDE proof steps: the exact-rational KDE (:mod:`~.kde`) and mpmath densities.

lem:pointwise-bound-delta (the event, N, N', D, Delta), prop:uniform-variance-bound (M_S^hat, the geometry of A_K(R),
the unpaired bound), prop:uniform-bias-bound (the parity of Delta psi_e rho_tilde, the arctan integral) and the
worst case of Step 3.  The float64 sweep locates the worst grid point; there the step is re-evaluated with rho_hat
summed exactly (rationals), rho, rho' and the norms ||rho||_I, ||rho'||_I, ||h||_C1(I), rho_min = min_I rho in
mpmath (golden-refined), and compared.  nu, nu' are the float64 sweep's measured sup errors (their own second
method is the event check's exact KDE at the worst point).

Example
-------
>>> from proofs_checks.pointwise_delta import check_delta_numerator
>>> r = check_delta_numerator("D2")
>>> r.passed, r.independent[0][0].startswith("exact rationals")
(True, True)
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import mpmath
import numpy as np
from mpmath import mpf

from proofs_checks.basin import EPS_GRID, setup
from proofs_checks.independent import attach, worst_where
from proofs_checks.mp_steps import core
from proofs_checks.mp_steps.kde import exact_kde
from proofs_checks.result import CheckResult

__all__ = ["norms", "kde_event", "delta_numerator", "delta_rho_hat_min", "delta_rho_hat_min_literal", "delta_nprime_bound",
           "delta_nprime_merged", "delta_denominator", "delta_conclusion", "pvar_ms_hat", "pvar_unpaired_domain",
           "pvar_unpaired_bound", "budget_worst_case", "bias_parity", "bias_arctan_integral"]

_EX = "exact rationals (KDE summed exactly) + mpmath rho"


def _m(x: Fraction) -> mpf:
    return mpf(x.numerator) / x.denominator


@lru_cache(maxsize=None)
def norms(name: str) -> dict[str, mpf]:
    """||rho||_I, ||rho'||_I, min_I rho, ||h||_C1(I) = max(sup|h|, sup|h'|) on I and ||rho||_inf, in mpmath."""
    st, r = setup(name), core.rho(name)
    a, b = st.interval
    return {"rho_I": core.sup_abs(r.pdf, a, b, n=200), "drho_I": core.sup_abs(r.dpdf, a, b, n=200),
            "rho_min_I": core.inf_of(r.pdf, a, b, n=200), "rho_max": core.sup_abs(r.pdf, r.lo, r.hi, n=200),
            "h_c1_I": max(core.sup_abs(lambda x: core.h(r, x), a, b, n=200), core.sup_abs(lambda x: core.h_prime(r, x), a, b, n=200))}


def _case(w: dict, name: str):
    from proofs_checks.kde_cases import kde_case

    return kde_case(name, int(w["n1"]))


def _sk(name: str, K: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    from proofs_checks.kde_cases import sk_points

    return sk_points(setup(name), K, n)


def kde_event(r: CheckResult, name: str) -> CheckResult:
    from proofs_checks.basin import N1_GRID
    from proofs_checks.kde_cases import kde_case

    st = setup(name)
    c = kde_case(name, max(N1_GRID))
    b = np.linspace(st.interval[0], st.interval[1], 8001)
    j = int(np.argmax(np.abs(c.est.pdf(b) - st.rho.pdf(b))))
    with mpmath.workdps(core.DPS):
        nu = abs(_m(exact_kde(name, c.n1).pdf(b[j])) - core.rho(name).pdf(b[j]))
        ratio = nu / (norms(name)["rho_min_I"] / 4)
    ok = abs(float(nu) - c.nu) <= 1e-6 * c.nu and ((ratio <= 1) == bool(r.passed))
    return attach(r, f"{_EX}: |rho_hat - rho| at the float64 sup's point / (min_I rho / 4)", float(ratio), bool(ok),
                  f"exact nu there {float(nu):.10g} vs float64 {c.nu:.10g}")


def _k(w: dict, name: str) -> float:
    return core.nearest(setup(name).gains, w["K"])


def delta_numerator(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    K = _k(w, name)
    b, s = _sk(name, K, 201)
    i = int(np.argmin(np.abs(s - w["s"])))
    bb = -2.0 / K - b[i]
    ex, rr = exact_kde(name, int(w["n1"])), core.rho(name)
    with mpmath.workdps(core.DPS):
        rh, rhb, rp, rb = _m(ex.pdf(b[i])), _m(ex.pdf(bb)), rr.pdf(b[i]), rr.pdf(bb)
        return core.identity_result(r, f"{_EX}: both sides of N(b) at the worst (n1, K, s)", rh * rb - rhb * rp, (rh - rp) * rb - (rhb - rb) * rp,
                                    abs(rh * rb) + abs(rhb * rp), float(r.tolerance))


def _half_min(name: str, K: float, n1: int, literal: bool) -> tuple[mpf, mpf]:
    """(rho_min/2 over the zone by mpmath (refined), exact rho_hat half sum at the float64 argmin)."""
    st, rr = setup(name), core.rho(name)
    c = _case({"n1": n1}, name)
    bs = -1.0 / K
    if literal:
        dk = min(bs - st.rho.lo, st.rho.hi - bs)
        s = np.linspace(-dk, dk, 801)
        b, bb = np.clip(bs + s, st.rho.lo, st.rho.hi), np.clip(bs - s, st.rho.lo, st.rho.hi)
    else:
        b, _ = _sk(name, K, 201)
        bb, dk = -2.0 / K - b, st.R
    j = int(np.argmin(0.5 * (c.est.pdf(b) + c.est.pdf(bb))))
    ex = exact_kde(name, n1)
    with mpmath.workdps(core.DPS):
        hat = (_m(ex.pdf(b[j])) + _m(ex.pdf(bb[j]))) / 2
        true = core.inf_of(lambda x: (rr.pdf(-1 / mpf(K) + x) + rr.pdf(-1 / mpf(K) - x)) / 2, 0, dk)
        return true / 2, hat


def delta_rho_hat_min(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    if "K" not in w:
        return attach(r, f"{_EX}: no event case", 0.0, True, "nothing to re-evaluate")
    lhs, rhs = _half_min(name, _k(w, name), int(w["n1"]), False)
    return core.ratio_result(r, f"{_EX}: (rho_min(K)/2, refined) / rho_hat half sum at the float64 argmin, worst (n1, K)", lhs, rhs, rtol=1e-4)


def delta_rho_hat_min_literal(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    if "K" not in w:
        return attach(r, f"{_EX}: no event case", 0.0, True, "nothing to re-evaluate")
    lhs, rhs = _half_min(name, _k(w, name), int(w["n1"]), True)
    return core.ratio_result(r, f"{_EX}: (literal rho_min(K)/2, refined) / rho_hat half sum at the float64 argmin, worst (n1, K)", lhs, rhs, rtol=1e-3)


def _n_prime(name: str, n1: int, K: float, b: float) -> mpf:
    ex, rr = exact_kde(name, n1), core.rho(name)
    bb = -2.0 / K - b
    f, fb = _m(ex.pdf(b)) - rr.pdf(b), _m(ex.pdf(bb)) - rr.pdf(bb)
    fp, fbp = _m(ex.dpdf(b)) - rr.dpdf(b), _m(ex.dpdf(bb)) - rr.dpdf(bb)
    return fp * rr.pdf(bb) - f * rr.dpdf(bb) + fbp * rr.pdf(b) - fb * rr.dpdf(b)


def delta_nprime_bound(r: CheckResult, name: str) -> CheckResult:
    from proofs_checks.kde_cases import nu_at

    w = worst_where(r)
    if "K" not in w:
        return attach(r, f"{_EX}: no event case", 0.0, True, "nothing to re-evaluate")
    K, n1, st = _k(w, name), int(w["n1"]), setup(name)
    c = _case(w, name)
    b, _ = _sk(name, K, 401)
    bb = -2.0 / K - b
    Np = (c.est.dpdf(b) - st.rho.dpdf(b)) * st.rho.pdf(bb) - (c.est.pdf(b) - st.rho.pdf(b)) * st.rho.dpdf(bb) \
        + (c.est.dpdf(bb) - st.rho.dpdf(bb)) * st.rho.pdf(b) - (c.est.pdf(bb) - st.rho.pdf(bb)) * st.rho.dpdf(b)
    j = int(np.argmax(np.abs(Np)))
    nu, nup = nu_at(c, st, np.concatenate([b, bb]))
    nm = norms(name)
    with mpmath.workdps(core.DPS):
        return core.ratio_result(r, f"{_EX}: |N'| at the float64 argmax / (2 nu' ||rho||_I + 2 nu ||rho'||_I) (mpmath norms), worst (n1, K)",
                                 abs(_n_prime(name, n1, K, float(b[j]))), 2 * nup * nm["rho_I"] + 2 * nu * nm["drho_I"], rtol=1e-4)


def delta_nprime_merged(r: CheckResult, name: str) -> CheckResult:
    from proofs_checks.kde_cases import kde_case

    w = worst_where(r)
    if "n1" not in w:
        return attach(r, "mpmath: no n1 with nu <= nu'", 0.0, True, "nothing to re-evaluate")
    c, nm = kde_case(name, int(w["n1"])), norms(name)
    return core.ratio_result(r, "mpmath: (2 nu' ||rho||_I + 2 nu ||rho'||_I) / (2 (||rho||_I + ||rho'||_I) nu') with mpmath norms, worst n1",
                             2 * c.nu_prime * nm["rho_I"] + 2 * c.nu * nm["drho_I"], 2 * (nm["rho_I"] + nm["drho_I"]) * c.nu_prime, rtol=1e-6)


def delta_denominator(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    if "K" not in w:
        return attach(r, f"{_EX}: no event case", 0.0, True, "nothing to re-evaluate")
    K, n1, st = _k(w, name), int(w["n1"]), setup(name)
    c, ex, rr = _case(w, name), exact_kde(name, n1), core.rho(name)
    b, _ = _sk(name, K, 401)
    bb = -2.0 / K - b
    j = int(np.argmin(0.5 * (c.est.pdf(b) + c.est.pdf(bb))))
    i = int(np.argmin((c.est.pdf(b) + c.est.pdf(bb)) * (st.rho.pdf(b) + st.rho.pdf(bb))))
    rmin = norms(name)["rho_min_I"]
    with mpmath.workdps(core.DPS):
        hat_min = (_m(ex.pdf(b[j])) + _m(ex.pdf(bb[j]))) / 2
        if "(4 rho_hat_min rho_min vs min D)" in (r.detail or "").split(";")[0]:
            D = (_m(ex.pdf(b[i])) + _m(ex.pdf(bb[i]))) * (rr.pdf(b[i]) + rr.pdf(bb[i]))
            return core.ratio_result(r, f"{_EX}: 4 rho_hat_min rho_min / min D at the float64 argmins, worst (n1, K)", 4 * hat_min * rmin, D, rtol=1e-4)
        return core.ratio_result(r, f"{_EX}: 2 rho_min^2 / (4 rho_hat_min rho_min), worst (n1, K)", 2 * rmin ** 2, 4 * hat_min * rmin, rtol=1e-4)


def delta_conclusion(r: CheckResult, name: str) -> CheckResult:
    from proofs_checks.kde_cases import nu_at

    w = worst_where(r)
    if "K" not in w:
        return attach(r, f"{_EX}: no event case", 0.0, True, "nothing to re-evaluate")
    K, n1, st = _k(w, name), int(w["n1"]), setup(name)
    b, s = _sk(name, K, 401)
    i = int(np.argmin(np.abs(s - w["s"])))
    _, nup = nu_at(_case(w, name), st, np.concatenate([b, -2.0 / K - b]))
    ex, rr, nm = exact_kde(name, n1), core.rho(name), norms(name)
    with mpmath.workdps(core.DPS):
        x, xb = b[i], -2.0 / K - b[i]
        hp, hm, rp, rm = _m(ex.pdf(x)), _m(ex.pdf(xb)), rr.pdf(x), rr.pdf(xb)
        delta = (hp * rm - rp * hm) / ((hp + hm) * (rp + rm))
        cd = (nm["rho_I"] + nm["drho_I"]) / nm["rho_min_I"] ** 2
        return core.ratio_result(r, f"{_EX}: |Delta(b_s + s)| / (C_Delta nu' |s|) (mpmath C_Delta) at the worst (n1, K, s)", abs(delta),
                                 cd * nup * abs(mpf(s[i])), rtol=1e-4)


def _plugin_psi(name: str, n1: int, K: float, e: float, b: float, radius: float) -> mpf:
    """psi~_{rho_hat,R}(b) of def:plug-in-symmetric-pairing-estimator, literally (psi off the pairing zone)."""
    ex = exact_kde(name, n1)
    bs = -1 / mpf(K)
    s = mpf(b) - bs
    dk = min(bs - core.rho(name).lo, core.rho(name).hi - bs)
    if abs(s) > min(mpf(radius), dk):
        return core.psi(b, K, e)
    bb = float(-2.0 / K - b)
    hp, hm = _m(ex.pdf(b)), _m(ex.pdf(bb))
    return (hp * core.psi(b, K, e) + hm * core.psi(bb, K, e)) / (hp + hm)


def pvar_ms_hat(r: CheckResult, name: str) -> CheckResult:
    from numerics.estimators import plugin_paired_psi  # locates the float64 argmax only

    from proofs_checks.kde_cases import nu_at

    w = worst_where(r)
    if "K" not in w:
        return attach(r, f"{_EX}: no event case", 0.0, True, "nothing to re-evaluate")
    K, n1, st, e = _k(w, name), int(w["n1"]), setup(name), core.nearest(EPS_GRID, w["eps"])
    c = _case(w, name)
    b, _ = _sk(name, K, 801)
    b = b[1:-1]
    j = int(np.argmax(np.abs(plugin_paired_psi(b, K, e, c.est.pdf, st.R, st.rho))))
    nu, nup = nu_at(c, st, np.concatenate([b, -2.0 / K - b]))
    nm = norms(name)
    with mpmath.workdps(core.DPS):
        ms = 2 * (nm["h_c1_I"] + nu + st.rho.hi * nup) / (abs(mpf(K)) * nm["rho_min_I"])
        return core.ratio_result(r, f"{_EX}: |psi~_(rho_hat,R)| at the float64 argmax / M_S^hat (mpmath norms), worst (n1, K, eps)",
                                 abs(_plugin_psi(name, n1, K, e, float(b[j]), st.R)), ms, rtol=1e-4)


def pvar_unpaired_domain(r: CheckResult, name: str) -> CheckResult:
    st = setup(name)
    lo, hi = Fraction(str(st.rho.lo)), Fraction(str(st.rho.hi))
    worst = Fraction(0)
    for K in st.gains:
        bs = -1 / Fraction(float(K))
        sm, sp = bs - lo, hi - bs
        worst = max(worst, max(sm, sp) / min(sm, sp))
    ok = abs(float(worst) - float(r.error)) <= 1e-12 * float(worst) and ((worst <= 1) == bool(r.passed) or not r.passed)
    return attach(r, "exact rationals: max over the gains of (max |s| on A_K(R)) / delta_K", float(worst), bool(ok),
                  "b_s = -1/K exactly for the binary gains, b_min and b_max exact")


def pvar_unpaired_bound(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    st, rr = setup(name), core.rho(name)
    K, e = _k(w, name), core.nearest(EPS_GRID, w["eps"])
    head = (r.detail or "").split(";")[0]
    with mpmath.workdps(core.DPS):
        bs, k = -1 / mpf(K), mpf(K)
        if "|psi|^2 vs" in head:
            s = mpf(w["s"])
            return core.ratio_result(r, "mpmath: |psi|^2 / (b^2/(K^2 s^2)) at the worst (K, eps, s)", core.psi_s(s, K, e) ** 2,
                                     (bs + s) ** 2 / (k * k * s * s), rtol=1e-3, note="s read at 4 digits")
    with mpmath.workdps(core.QUAD_DPS):
        bs, R = -1 / mpf(K), mpf(st.R)
        f = lambda b: core.psi(b, K, e) ** 2 * rr.pdf(b)  # noqa: E731
        iA = (mpmath.quad(f, [rr.lo, bs - R]) if bs - R > rr.lo else 0) + (mpmath.quad(f, [bs + R, rr.hi]) if bs + R < rr.hi else 0)
        kmin = abs(mpf(st.k_star)) - mpf(0.14)
        final = 2 * rr.hi ** 2 * norms(name)["rho_max"] / (kmin ** 2 * mpf(st.R))
        return core.ratio_result(r, "mpmath: I_A (tanh-sinh) / (2 b_max^2 ||rho|| / (K_min^2 R)) at the worst (K, eps)", iA, final, rtol=1e-6)


def budget_worst_case(r: CheckResult, name: str) -> CheckResult:
    from numerics.estimators import plugin_paired_psi  # locates the float64 argmax only

    from proofs_checks.kde_cases import kde_case

    w = worst_where(r)
    st = setup(name)
    K, e, n1 = _k(w, name), core.nearest(EPS_GRID, w["eps"]), int(w["n1"])
    b = np.linspace(st.rho.lo, st.rho.hi, 4001)
    j = int(np.argmax(np.abs(plugin_paired_psi(b, K, e, kde_case(name, n1).est.pdf, st.R, st.rho))))
    with mpmath.workdps(core.DPS):
        return core.ratio_result(r, f"{_EX}: |psi~_(rho_hat,R)| at the float64 argmax / (b_max/eps), worst (n1, K, eps)",
                                 abs(_plugin_psi(name, n1, K, e, float(b[j]), st.R)), core.rho(name).hi / mpf(e), rtol=1e-6)


def bias_parity(r: CheckResult, name: str) -> CheckResult:
    """Delta psi_e rho_tilde is odd in s: f(s) + f(-s) = 0 pointwise (exact KDE, mpmath rho) at 7 points of (0, R]."""
    w = worst_where(r)
    if "K" not in w:
        return attach(r, f"{_EX}: no event case", 0.0, True, "nothing to re-evaluate")
    st, rr = setup(name), core.rho(name)
    K, e, n1 = _k(w, name), core.nearest(EPS_GRID, w["eps"]), int(w["n1"])
    ex = exact_kde(name, n1)
    bs = -1.0 / K
    worst = mpf(0)
    with mpmath.workdps(core.DPS):
        for s in np.linspace(st.R / 7, st.R, 7):
            vals = []
            for x in (float(s), float(-s)):
                b, bb = bs + x, bs - x  # float points: their exact rho_hat; the pairing b <-> 2 b_s - b is exact for these floats
                hp, hm, rp, rm = _m(ex.pdf(b)), _m(ex.pdf(bb)), rr.pdf(b), rr.pdf(bb)
                d = (hp * rm - rp * hm) / ((hp + hm) * (rp + rm))
                xs = mpf(b) - (-1 / mpf(K))
                vals.append(d * mpf(K) * xs * xs / (mpf(K) ** 2 * xs * xs + mpf(e) ** 2) * (rp + rm))
            worst = max(worst, abs(vals[0] + vals[1]) / max(abs(vals[0]), mpf(10) ** -300))
    return attach(r, f"{_EX}: |f(s) + f(-s)| / |f(s)| for f = Delta psi_e rho_tilde at 7 points of (0, R], worst (n1, K, eps)", float(worst),
                  bool(worst <= float(r.tolerance)), "pointwise oddness, so the integral over [-R, R] vanishes")


def bias_arctan_integral(r: CheckResult, name: str) -> CheckResult:
    w = worst_where(r)
    st = setup(name)
    K, e = _k(w, name), core.nearest(EPS_GRID, w["eps"])
    with mpmath.workdps(core.QUAD_DPS):
        k, R = mpf(K), mpf(st.R)
        q = core.quad_split(lambda s: s * s / (k * k * s * s + mpf(e) ** 2), -R, R, 0, mpf(e) / abs(k))
    return core.identity_result(r, "mpmath: int_{-R}^R s^2/(K^2 s^2+eps^2) ds (tanh-sinh) vs the float64 closed form at the worst (K, eps)",
                                r.reference, q, abs(q), float(r.tolerance))
