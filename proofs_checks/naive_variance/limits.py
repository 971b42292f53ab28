r"""thm:variance-scaling-naive-estimator at 25 digits: eps Var[psi] and the remainder R(K) (mpmath).

eps Var[psi(B; K*, eps)] -> pi rho(b_s)/(2|K|^3) (eq. variance_scaling); the remainder
R(K) = lim (Var - pi rho/(2|K|^3 eps)) against the derived closed form (:func:`remainder_closed_form`)
R = K^-2 [ -F(b_s)(1/s+ - 1/s-) + F'(b_s) log|s+/s-| + int (F(b)-F(b_s)-F'(b_s)s)/s^2 db ] - G(K)^2,
F = rho b^2; the paper's named term sgn(K) f1/K^2 log|s+/s-| measured from its own definition (step (ii)
of SM4); and the growth of |R| at the support endpoints (a power law, not logarithmic: a finding).

Example
-------
>>> from proofs_checks.references.mp import mp_density
>>> round(float(remainder_closed_form(mp_density("D2"), -1.2, 15)["b_sing"]), 12)
0.833333333333
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import mpmath
from mpmath import mpf

from proofs_checks.references import mp as mpr
from proofs_checks.eps_limits import (ASYM_DPS, COEFF_RTOL, LIMIT_RTOL, Channel, channel, digits, eps_list, fmt, kstar,
                                      rel_err, richardson)
from proofs_checks.result import CheckResult

__all__ = [
    "remainder_closed_form",
    "check_variance_leading",
    "check_variance_remainder",
    "check_variance_named_term",
    "check_variance_endpoint_growth",
]


@lru_cache(maxsize=None)
def _var_seq(md: mpr.MpDensity) -> tuple:
    ks = kstar(md)
    return tuple(mpr.variance_psi(md, ks.k_star, e, ASYM_DPS + 5) for e in eps_list())


def _leading_var(md: mpr.MpDensity, k: mpf) -> mpf:
    with mpmath.workdps(ASYM_DPS + 5):
        return mpmath.pi * md.pdf(-1 / k) / (2 * abs(k) ** 3)


def remainder_closed_form(md: mpr.MpDensity, K: mpr.Exact, dps: int = ASYM_DPS) -> dict:
    """The derived eps-independent remainder R(K) of Theorem 4.1 and its pieces.

    With F = rho b^2, f1 = F'(b_s) = rho'(b_s) b_s^2 + 2 b_s rho(b_s), s+- = b+- - b_s:
    E[psi^2] = F(b_s) int K^2s^2/(K^2s^2+eps^2)^2 ds + int (F(b)-F(b_s)) K^2s^2/(...)^2 ds, and as eps -> 0
    the first is F(b_s)[pi/(2|K|eps) - K^-2 (1/s+ - 1/s-)] + O(eps), the second
    K^-2 [f1 log|s+/s-| + int (F(b)-F(b_s)-f1 s)/s^2 db] + O(eps); E[psi]^2 -> G(K)^2.
    """
    with mpmath.workdps(dps + 15):
        k = mpf(K) if not isinstance(K, Fraction) else mpf(K.numerator) / K.denominator
        bs = -1 / k
        lo, hi = md.lo, md.hi
        sp, sm = hi - bs, lo - bs
        F = lambda b: md.pdf(b) * b * b  # noqa: E731
        Fs = F(bs)
        f1 = md.dpdf(bs) * bs**2 + 2 * bs * md.pdf(bs)

        # q has a removable 1/s^2 cancellation at b_s: within delta of b_s use its limit F''(b_s)/2
        # (error ~ delta^2 F'''), elsewhere the cancellation costs 10^-(dps+15)/delta^2 per node.
        delta = mpf(10) ** (-(dps + 15) // 3)
        half_f2 = mpmath.diff(F, bs, 2) / 2

        def q(b: mpf) -> mpf:
            s = b - bs
            return half_f2 if abs(s) < delta else (F(b) - Fs - f1 * s) / s**2

        reg = mpmath.quad(q, sorted({lo, bs, hi, *md.kinks}))
        tail = -Fs * (1 / sp - 1 / sm)
        named_correct = f1 * mpmath.log(abs(sp / sm))
        G = mpr.grad(md, k, 0, dps + 10)
        R = (tail + named_correct + reg) / k**2 - G**2
        H = mpr.hessian(md, k, 0, dps + 10)
        paper_named = mpmath.sign(k) * f1 / k**2 * mpmath.log(abs(sp / sm))
        return {"R": R, "paper_named": paper_named, "named_without_sgn": named_correct / k**2,
                "tail": tail / k**2, "regular": reg / k**2, "G2": G**2, "minus_H_minus_G2": -H - G**2, "b_sing": bs, "s_plus": sp, "s_minus": sm, "f1": f1}


def check_variance_leading(density: Channel) -> CheckResult:
    """eps Var[psi(B; K*, eps)] -> pi rho(b_s)/(2|K|^3) (Theorem 4.1, eq. variance_scaling)."""
    md, _, label = channel(density)
    ks = kstar(md)
    with mpmath.workdps(ASYM_DPS + 5):
        seq = [v * e.numerator / e.denominator for v, e in zip(_var_seq(md), eps_list())]
    lim, est = richardson(seq)
    pred = _leading_var(md, ks.k_star)
    err = rel_err(lim, pred)
    return CheckResult(
        name=f"asymptotics.variance_leading[{label}]", ref="thm:variance-scaling-naive-estimator, eq. (variance_scaling)",
        reference=fmt(pred), value=fmt(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="Richardson of eps*(E[psi^2]-E[psi]^2), mpmath quadrature, K = K*",
        reason="6-level Richardson on 36-digit data", error_kind="rel", detail=f"digits {digits(err):.1f}; estimate {fmt(est, 3)}",
    )


def _measured_remainder(md: mpr.MpDensity) -> tuple[mpf, mpf]:
    ks = kstar(md)
    A = _leading_var(md, ks.k_star)
    with mpmath.workdps(ASYM_DPS + 5):
        seq = [v - A * e.denominator / e.numerator for v, e in zip(_var_seq(md), eps_list())]
    return richardson(seq)


def check_variance_remainder(density: Channel) -> CheckResult:
    """R(K*) = lim (Var - pi rho/(2|K|^3 eps)) exists and equals the derived closed form
    (see :func:`remainder_closed_form`); reports the paper's named term and what is left."""
    md, _, label = channel(density)
    ks = kstar(md)
    R, est = _measured_remainder(md)
    cf = remainder_closed_form(md, ks.k_star)
    err = rel_err(R, cf["R"])
    with mpmath.workdps(ASYM_DPS):
        left = R - cf["paper_named"]
    return CheckResult(
        name=f"asymptotics.variance_remainder[{label}]", ref="thm:variance-scaling-naive-estimator eq. (R-form); App. B.2; SM4",
        reference=fmt(cf["R"]), value=fmt(R), error=err, tolerance=COEFF_RTOL, passed=err <= COEFF_RTOL,
        method="mpmath: Richardson of Var - pi rho/(2|K|^3 eps) vs derived closed form (quadrature of the regular part)",
        reason="a remainder after removing the 1/eps term: one power of eps less accuracy than a limit", error_kind="rel",
        detail=f"b* = {fmt(cf['b_sing'], 12)}, s+ = {fmt(cf['s_plus'], 12)}, s- = {fmt(cf['s_minus'], 12)}; "
        f"paper's named term sgn(K) f1/K^2 log|s+/s-| = {fmt(cf['paper_named'], 16)}; "
        f"without sgn(K) = {fmt(cf['named_without_sgn'], 16)}; R - paper's named term (its 'O(1)') = {fmt(left, 16)}; "
        f"endpoint tail -F(b_s)(1/s+ - 1/s-)/K^2 = {fmt(cf['tail'], 16)}; regular integral/K^2 = {fmt(cf['regular'], 16)}; "
        f"-G^2 = {fmt(-cf['G2'], 5)}; Richardson estimate {fmt(est, 3)}",
    )


def check_variance_named_term(density: Channel) -> CheckResult:
    """Step (ii) of SM4 measured from its own definition: the linear Taylor term of F contributes
    T(eps) = f1 int_{s-}^{s+} s K^2 s^2/(K^2 s^2+eps^2)^2 ds -> ? ; the paper says sgn(K) f1/K^2 log|s+/s-|.

    The b-integral needs no substitution (so no orientation slip): T -> f1/K^2 log|s+/s-| for either
    sign of K.  ``passed`` is whether the paper's signed form holds.
    """
    md, _, label = channel(density)
    ks = kstar(md)
    vals = []
    with mpmath.workdps(ASYM_DPS + 10):
        k, bs = ks.k_star, ks.b_sing
        f1 = md.dpdf(bs) * bs**2 + 2 * bs * md.pdf(bs)
        sp, sm = md.hi - bs, md.lo - bs
        for e in eps_list():
            ee = mpf(e.numerator) / e.denominator
            w = ee / abs(k)
            pts = sorted({sm, sp, 0, *[x for j in range(12) for x in (-w * 10**j, w * 10**j) if sm < x < sp]})
            vals.append(f1 * mpmath.quad(lambda s: s * k * k * s * s / (k * k * s * s + ee * ee) ** 2, pts))
    lim, est = richardson(vals)
    with mpmath.workdps(ASYM_DPS):
        paper = mpmath.sign(k) * f1 / k**2 * mpmath.log(abs(sp / sm))
    err = rel_err(lim, paper)
    return CheckResult(
        name=f"asymptotics.variance_named_term[{label}]", ref="thm:variance-scaling-naive-estimator eq. (R-form); SM4 'Linear-in-t term'",
        reference=fmt(paper, 20), value=fmt(lim, 20), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="mpmath: Richardson of the linear-term integral computed in b (no t-substitution)", error_kind="rel",
        reason="6-level Richardson on 46-digit data",
        detail=f"K* = {fmt(k, 12)} < 0: measured limit = {fmt(lim, 16)} = f1/K^2 log|s+/s-| (no sgn(K)); the paper's "
        "sgn(K) comes from ds = eps dt/|K| with the limits T+- = K s+-/eps kept in order, which reverses "
        f"orientation for K < 0; estimate {fmt(est, 3)}",
    )


def check_variance_endpoint_growth(density: Channel) -> CheckResult:
    """How |R(K)| grows as b_sing -> b_max: the paper says logarithmically.

    From the closed form, R ~ -F(b_max)/(K^2 d) with d = b_max - b_s when rho(b_max) > 0: a power law.
    Measures the exponent p in |R| ~ d^-p from d = 1e-3, 1e-4 (R by the closed form, itself checked
    against the Richardson limit in :func:`check_variance_remainder`); ``passed`` = logarithmic (p < 0.5).
    """
    md, _, label = channel(density)
    with mpmath.workdps(30):
        hi = md.hi
        ds = [mpf("1e-3"), mpf("1e-4")]
        Rs = [remainder_closed_form(md, -1 / (hi - d), 25)["R"] for d in ds]
        p = mpmath.log(abs(Rs[1]) / abs(Rs[0])) / mpmath.log(ds[0] / ds[1])
        coef = Rs[1] * ds[1]
        pred = -md.pdf(hi) * hi**2 * hi**2  # -F(b_max)/K^2 with K = -1/b_max
    return CheckResult(
        name=f"asymptotics.variance_endpoint_growth[{label}]", ref="thm:variance-scaling-naive-estimator ('|R(K)| -> inf logarithmically')",
        reference="exponent 0 (logarithmic growth)", value=f"{float(p):.4f}", error=float(p), tolerance=0.5, passed=float(p) < 0.5,
        method="mpmath: closed-form R at b_s = b_max - d, d = 1e-3, 1e-4; exponent log(R2/R1)/log(d1/d2)", error_kind="abs",
        reason="logarithmic growth has exponent 0; 1/d growth has exponent 1",
        detail=f"R(d=1e-3) = {fmt(Rs[0], 10)}, R(d=1e-4) = {fmt(Rs[1], 10)}; d*R = {fmt(coef, 8)} vs -F(b_max)/K^2 = {fmt(pred, 8)}",
    )
