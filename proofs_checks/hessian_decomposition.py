"""thm:hessian-decomposition: d2J_eps/dK2 = B_eps + I_eps (eqs. hess_decomp, hess_B, hess_I, hess_raw).

The raw form int rho b^2 (eps^2 - v^2)/(v^2 + eps^2)^2 db (v = 1 + bK) equals, by one integration by parts,
the boundary term B_eps plus I_eps = -(1/K) int g v/(v^2 + eps^2) db with g = d/db[rho b^2].  Checked:

* exactly (sympy): the raw integrand, the pointwise product rule for a generic rho, B_eps + I_eps = raw for
  every polynomial rho of degree <= 3, the odd constant term int_{-R}^{R} K s/(K^2 s^2 + eps^2) ds = 0;
* at 25 digits (mpmath, 40 digits): B_eps + I_eps = raw at K*, and the rate
  (d2J_eps/dK2 - H_0)/eps -> pi g'(b*)/|K*|^3 (derived in :func:`check_hessian_eps_rate`);
* numerics.hessian_parts against mpmath (the 1e-12 contract).

Example
-------
>>> check_hess_raw_formula().passed
True
"""

from __future__ import annotations

from functools import lru_cache

import mpmath
import sympy as sp
from mpmath import mpf

import numerics
from proofs_checks.references import mp as mpr
from proofs_checks.eps_limits import (ASYM_DPS, COEFF_RTOL, IDENTITY_DPS, IDENTITY_RTOL, NUM_EPS_RTOL, Channel, channel,
                                      eps_scaled_seq, fmt, kstar, rel_err, richardson)
from proofs_checks.result import CheckResult
from proofs_checks.symbolic import (METHOD_SIMPLIFY, R, Kneg, Kreal, b, b_max, b_min, both_signs, cauchy_integral_in_b,
                                    definite, eps, exact_check, is_identically_zero, make_result, pole_factor, rho, s)

__all__ = [
    "check_hess_raw_formula",
    "check_hess_ibp_pointwise",
    "check_hess_ibp_polynomial",
    "check_parity_odd_integral",
    "IDENTITY_EPS",
    "check_hessian_identity",
    "check_hessian_eps_rate",
    "RAW_COND_U",
    "check_hessian_parts_numerics",
]


def check_hess_raw_formula() -> CheckResult:
    """``d^2/dK^2 (1/2)log(v^2+eps^2) = b^2 (eps^2 - v^2)/(v^2+eps^2)^2`` (eq. hess_raw)."""
    integrand = sp.log(pole_factor() ** 2 + eps**2) / 2
    return exact_check("identity.hess_raw_formula", "eq. (hess_raw)",
                       b**2 * (eps**2 - pole_factor() ** 2) / (pole_factor() ** 2 + eps**2) ** 2, sp.diff(integrand, Kreal, 2))


def check_hess_ibp_pointwise() -> CheckResult:
    """Thm 3.3 proof: raw integrand ``= rho b^2 K^-1 d_b[v/(v^2+eps^2)]`` and the product rule behind B + I = raw.

    With ``g = d/db[rho b^2] = 2 b rho + b^2 rho'``:
    ``d/db[rho b^2 v/(v^2+eps^2)]/K = g v/(v^2+eps^2)/K + rho b^2 (eps^2-v^2)/(v^2+eps^2)^2``,
    so integrating over [b_min, b_max] gives ``raw = B_eps + I_eps`` for every C^1 rho.
    """
    v = pole_factor()
    kern = v / (v**2 + eps**2)
    raw_integrand = rho(b) * b**2 * (eps**2 - v**2) / (v**2 + eps**2) ** 2
    e1 = raw_integrand - rho(b) * b**2 * sp.diff(kern, b) / Kreal
    g = 2 * b * rho(b) + b**2 * sp.diff(rho(b), b)
    e2 = g - sp.diff(rho(b) * b**2, b)  # g is d/db[rho b^2]
    e3 = sp.diff(rho(b) * b**2 * kern, b) / Kreal - (g * kern / Kreal + raw_integrand)
    ok = all(is_identically_zero(e) for e in (e1, e2, e3))
    return make_result("identity.hess_ibp_pointwise", "thm:hessian-decomposition proof (integration by parts)",
                   "rho b^2 (eps^2-v^2)/(v^2+eps^2)^2 = rho b^2 K^-1 d_b[v/(v^2+eps^2)]; product rule",
                   f"residuals: {sp.simplify(e1)}, {sp.simplify(e2)}, {sp.simplify(e3)}", ok, METHOD_SIMPLIFY,
                   "holds for a generic sympy Function rho (hence B_eps + I_eps = raw for every C^1 rho)")


def check_hess_ibp_polynomial(degree: int = 3) -> CheckResult:
    """``B_eps + I_eps == int rho b^2 (eps^2-v^2)/(v^2+eps^2)^2 db`` by exact integration.

    ``rho`` is a monomial basis ``b^k`` (k <= degree; the identity is linear in rho,
    so this covers every polynomial of that degree); ``K < 0``, ``eps > 0``,
    ``b_min, b_max > 0`` all symbolic.  Integrals taken in ``u = 1 + bK``, verified.
    """
    K = Kneg
    v = 1 + b * K
    residuals = []
    for k in range(degree + 1):
        r_b = b**k
        raw = cauchy_integral_in_b(r_b * b**2 * (eps**2 - v**2) / (v**2 + eps**2) ** 2, K, b_min, b_max)
        g = sp.diff(r_b * b**2, b)
        I_eps = -cauchy_integral_in_b(g * v / (v**2 + eps**2), K, b_min, b_max) / K
        bt = r_b * b**2 * v / (v**2 + eps**2) / K
        B_eps = bt.subs(b, b_max) - bt.subs(b, b_min)
        diff = raw - B_eps - I_eps
        residuals.append(sp.Integer(0) if is_identically_zero(diff) else sp.simplify(diff))
    ok = all(r == 0 for r in residuals)
    return make_result("identity.hess_ibp_polynomial", "eqs. (hess_decomp), (hess_B), (hess_I), (hess_raw)",
                   "raw - B_eps - I_eps = 0", f"residuals for b^0..b^{degree}: {residuals}", ok,
                   "sympy exact definite integrals (u = 1 + bK, antiderivatives verified by differentiation)",
                   f"holds for every polynomial rho of degree <= {degree}, symbolic K<0, eps, b_min, b_max")


def check_parity_odd_integral() -> CheckResult:
    """``int_{-R}^{R} K s/(K^2 s^2 + eps^2) ds = 0`` for either sign of K (App. A constant term)."""
    return both_signs(
        "identity.parity_odd_integral", "App. A constant term; thm:hessian-decomposition proof",
        lambda K: (sp.Integer(0), definite(K * s / (K**2 * s**2 + eps**2), s, -R, R)),
        "vanishes identically by odd parity, any eps > 0",
    )


IDENTITY_EPS = ("1e-1", "1e-3", "1e-6")


def check_hessian_identity(density: Channel) -> CheckResult:
    """B_eps + I_eps = int rho b^2 (eps^2 - v^2)/(v^2+eps^2)^2 db (Theorem 3.3, eqs. hess_decomp, hess_raw)."""
    md, _, label = channel(density)
    ks = kstar(md)
    worst, at = 0.0, None
    for e in IDENTITY_EPS:
        p = mpr.hessian_parts(md, ks.k_star, e, IDENTITY_DPS)
        r = rel_err(p.total, p.raw)
        if r >= worst:
            worst, at = r, (e, p)
    return CheckResult(
        name=f"asymptotics.hessian_identity[{label}]", ref="thm:hessian-decomposition, eqs. (hess_decomp)-(hess_I), (hess_raw)",
        reference=fmt(at[1].raw), value=fmt(at[1].total), error=worst, tolerance=IDENTITY_RTOL, passed=worst <= IDENTITY_RTOL,
        method=f"mpmath: B_eps + I_eps vs raw integral at K*, eps = 1e-1, 1e-3, 1e-6, {IDENTITY_DPS} digits", error_kind="rel",
        reason="the brief: 25 digits at dps >= 40", detail=f"worst at eps = {at[0]}",
    )


@lru_cache(maxsize=None)
def _hess_seq(md: mpr.MpDensity) -> tuple:
    return eps_scaled_seq(md, mpr.hessian, kstar(md).hessian)


def check_hessian_eps_rate(density: Channel) -> CheckResult:
    """d2J_eps/dK2(K*) -> H_0 at rate O(eps) with (H_eps - H_0)/eps -> pi g'(b*)/|K*|^3.

    Derivation: I_eps - I_0 = (eps^2/K) int g/(v (v^2+eps^2)) db; the g(b_s) part is odd, the
    linear part g'(b_s) s gives (eps^2/K) g' int ds/(K (K^2s^2+eps^2)) = pi g' eps/|K|^3; B_eps - B_0 = O(eps^2).
    """
    md, _, label = channel(density)
    ks = kstar(md)
    seq = _hess_seq(md)
    lim, est = richardson(seq)
    with mpmath.workdps(ASYM_DPS + 10):
        b = ks.b_sing
        rpp = mpmath.diff(md.dpdf, b)
        gp = 2 * md.pdf(b) + 4 * b * md.dpdf(b) + b * b * rpp
        pred = mpmath.pi * gp / abs(ks.k_star) ** 3
    err = rel_err(lim, pred)
    return CheckResult(
        name=f"asymptotics.hessian_eps_rate[{label}]", ref="thm:hessian-decomposition (limit eps -> 0 to eq. hess_Kstar)",
        reference=fmt(pred), value=fmt(lim), error=err, tolerance=COEFF_RTOL, passed=err <= COEFF_RTOL,
        method="mpmath: Richardson of (raw d2J_eps/dK2(K*) - (B_0+I_0))/eps", error_kind="rel",
        reason="a rate coefficient: one division by eps", detail=f"rate: H_eps - H_0 = O(eps^1) (coefficient {fmt(lim, 16)}); "
        f"estimate {fmt(est, 3)}; rho''(b*) by mpmath.diff",
    )


#: unit roundoff of float64: the raw form's cancellation error is ~ RAW_COND_U / eps relative
RAW_COND_U = 2.2e-16


def check_hessian_parts_numerics(density: Channel) -> CheckResult:
    """numerics.hessian_parts (B_eps, I_eps, raw) vs mpmath at float K*, eps = 1e-1, 1e-3, 1e-6 (1e-12 of |B_eps|+|I_eps|)."""
    md, nd, label = channel(density)
    if nd is None:
        raise ValueError("check_hessian_parts_numerics needs a numerics density")
    kf = float(kstar(md).k_star)
    worst, where = 0.0, ""
    for e in IDENTITY_EPS:
        p = numerics.hessian_parts(nd, kf, float(e))
        m = mpr.hessian_parts(md, kf, e, 25)
        with mpmath.workdps(30):
            scale = abs(m.boundary) + abs(m.integral)
        for nm, a, b in (("boundary", p.boundary, m.boundary), ("integral", p.integral, m.integral), ("raw", p.raw, m.raw)):
            with mpmath.workdps(30):
                r = float(abs(mpf(float(a)) - b) / scale)
            # the raw kernel (eps^2 - v^2)/(v^2+eps^2)^2 carries mass ~1/eps of both signs: its float64
            # evaluation has cancellation error ~ u/eps relative (numerics.HessianParts), so it is held to
            # that conditioning bound; B_eps and I_eps (what numerics.hessian sums) to NUM_EPS_RTOL
            tol = NUM_EPS_RTOL + (RAW_COND_U / float(e) if nm == "raw" else 0.0)
            r = r * NUM_EPS_RTOL / tol  # normalized: passes iff r <= NUM_EPS_RTOL
            if r >= worst:
                worst, where = r, f"{nm} at eps = {e}: {float(a)!r} vs {fmt(b, 17)}"
    return CheckResult(
        name=f"asymptotics.hessian_parts_numerics[{label}]", ref="thm:hessian-decomposition", reference="mpmath B_eps, I_eps, raw",
        value=where, error=worst, tolerance=NUM_EPS_RTOL, passed=worst <= NUM_EPS_RTOL,
        method="numerics.hessian_parts vs mp_reference.hessian_parts", error_kind="rel to |B_eps|+|I_eps|",
        reason="the issue's eps > 0 Hessian contract (1e-12 relative), each part measured against the Hessian's "
        "scale |B|+|I| (I_0(K*) = 0 exactly for a uniform rho, so I_eps alone has no relative scale); the raw "
        "form additionally gets its conditioning allowance u/eps (error reported normalized to 1e-12)",
    )
