r"""Asymptotic constants of sections 2-4 at 25-30+ digits, with mpmath (issue item
"Asymptotic constants at 30 digits or more").

Each check is a plain function ``check_xxx(density) -> CheckResult`` where ``density``
is a paper name (``"D1"``...), a :class:`numerics.Density` or an
:class:`~proofs_checks.mp_reference.MpDensity`.  The limits are measured on the
geometric sequence eps_k = 1e-5 * 2^-k (k = 0..5) of mpmath quadratures at 36
digits and extrapolated by Richardson (every expansion here is in integer powers
of eps: the log eps terms that a near/far matching could produce cancel by the
parity of the kernels), then compared with the constant the paper (or a
derivation written in the docstring) predicts:

* Prop 3.2(c): (J_eps(K*) - J(K*))/eps and (J_eps* - J*)/eps -> pi rho(b*)/|K*|.
* Theorem 4.1: eps Var[psi] -> pi rho(b_s)/(2|K|^3); the remainder
  R(K) = lim (Var - pi rho/(2|K|^3 eps)) against the derived closed form
  R = K^-2 [ -F(b_s)(1/s+ - 1/s-) + F'(b_s) log|s+/s-| + int (F(b)-F(b_s)-F'(b_s)s)/s^2 db ] - G(K)^2,
  F = rho b^2, F' = f1; the paper's named term sgn(K) f1/K^2 log|s+/s-| measured
  from its own definition (step (ii) of SM4); the growth of |R| at the endpoints.
* lem:persistence-regularized-minimizer: dJ_eps/dK(K*)/eps -> -sgn(K*) pi f'(b*)/K*^2
  (f = b rho; the paper's C_1 is its modulus), (K_eps* - K*)/eps -> -limit/H,
  (J_eps(K*) - J_eps*)/eps^2 -> limit^2/(2H); the bounds with C_K, L_0.
* Theorem 3.3: B_eps + I_eps = raw form (25 digits), and
  (d2J_eps/dK2 - H_0)/eps -> pi g'(b_s)/|K|^3 (order-1 rate; derived).
* prop:non-lebesgue-gradient: d/dlog(1/h) int_{|s|>h} |phi_K| -> 2 rho(b_s)|b_s|/|K|;
  PV = both one-sided limits of (J(K+h) - J(K))/h.

Every ``*_numerics`` check evaluates the float64 counterpart in :mod:`numerics` at
the same float K and eps and states the agreement it demands.
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import lru_cache
from typing import Callable, Optional, Sequence, Union

import mpmath
from mpmath import mpf

import numerics
from proofs_checks.references import mp as mpr
from proofs_checks.result import CheckResult

__all__ = [
    "ALL_CHECKS",
    "run_all",
    "channel",
    "check_bias_at_kstar",
    "check_bias_at_optimum",
    "check_bias_numerics",
    "check_variance_leading",
    "check_variance_remainder",
    "check_variance_named_term",
    "check_variance_endpoint_growth",
    "check_persistence_gradient",
    "check_persistence_k_shift",
    "check_persistence_ck_bound",
    "check_persistence_gap",
    "check_persistence_numerics",
    "check_hessian_identity",
    "check_hessian_eps_rate",
    "check_hessian_parts_numerics",
    "check_nonlebesgue_log_slope",
    "check_pv_directional_derivative",
    "check_pv_numerics",
]

#: working digits of every sequence element (36 + the reference's guard digits).
ASYM_DPS = 36
#: digits for the Theorem 3.3 identity (the brief: dps >= 40).
IDENTITY_DPS = 40
#: eps_k = EPS0 / 2^k, k < LEVELS.
EPS0 = Fraction(1, 10**5)
LEVELS = 6
#: a Richardson limit from 6 levels of eps <= 1e-5 (5 powers eliminated, truncation
#: ~ (eps0/(|K| dist))^6 2^-15 < 1e-30) at 36-digit data: 25 digits demanded.
LIMIT_RTOL = 1e-25
#: the same for a *derived correction coefficient* (one more division by eps: one level fewer).
COEFF_RTOL = 1e-18
#: Theorem 3.3 identity B_eps + I_eps = raw (the brief: 25 digits at dps >= 40).
IDENTITY_RTOL = 1e-25
#: float64 quadrature: 1e-14 absolute on cost and grad (the eps = 0 contract's absolute part);
#: a quotient by eps is held to NUM_ABS / eps.
NUM_ABS = 1e-14
#: numerics' Hessian parts for eps > 0 (the issue's contract, relative).
NUM_EPS_RTOL = 1e-12
#: the eps at which float64 counterparts are compared.
NUM_EPS = 1e-3

Channel = Union[str, "numerics.Density", mpr.MpDensity]


def channel(density: Channel) -> tuple[mpr.MpDensity, Optional["numerics.Density"], str]:
    """(mpmath density, numerics density or None, label) for a name / Density / MpDensity."""
    if isinstance(density, str):
        return mpr.mp_density(density), numerics.paper_density(density), density
    if isinstance(density, mpr.MpDensity):
        return density, None, density.name
    if isinstance(density, numerics.Density):
        md = mpr.mp_density_from_spec(density.family, density.params, density.lo, density.hi, name=density.name)
        return md, density, density.name
    raise ValueError(f"density must be a paper name, numerics.Density or MpDensity, got {type(density).__name__}")


def _eps_list() -> list[Fraction]:
    return [EPS0 / 2**k for k in range(LEVELS)]


def _s(x: mpf, n: int = 32) -> str:
    return mpmath.nstr(x, n)


def _rel(a: mpf, b: mpf) -> float:
    with mpmath.workdps(ASYM_DPS):
        return float(abs(a - b) / abs(b)) if b != 0 else float(abs(a - b))


def _digits(err: float) -> float:
    return float("inf") if err == 0 else -math.log10(err)


# ------------------------------------------------------------------ cached sequences
@lru_cache(maxsize=None)
def _kstar(md: mpr.MpDensity) -> mpr.MpKStar:
    return mpr.k_star(md, dps=ASYM_DPS)


def _f1(md: mpr.MpDensity, b: mpf) -> mpf:
    """f'(b) for f = b rho:  rho + b rho'."""
    return md.pdf(b) + b * md.dpdf(b)


def _richardson(values: Sequence[mpf], powers: Optional[list[int]] = None) -> tuple[mpf, mpf]:
    lim, err, _ = mpr.richardson(list(values), 2, powers=powers, dps=ASYM_DPS)
    return lim, err


@lru_cache(maxsize=None)
def _bias_seq(md: mpr.MpDensity) -> tuple:
    ks = _kstar(md)
    out = []
    for e in _eps_list():
        je = mpr.cost(md, ks.k_star, e, ASYM_DPS + 5)
        with mpmath.workdps(ASYM_DPS + 5):
            out.append((je - ks.j_star) / mpf(e.numerator) * e.denominator)
    return tuple(out)


@lru_cache(maxsize=None)
def _keps_seq(md: mpr.MpDensity) -> tuple:
    return tuple(mpr.k_eps_star(md, e, ASYM_DPS + 5) for e in _eps_list())


@lru_cache(maxsize=None)
def _pers_seq(md: mpr.MpDensity) -> tuple:
    ks = _kstar(md)
    out = []
    for e in _eps_list():
        g = mpr.grad(md, ks.k_star, e, ASYM_DPS + 5)
        with mpmath.workdps(ASYM_DPS + 5):
            out.append(g * e.denominator / e.numerator)
    return tuple(out)


def _prediction_bias(md: mpr.MpDensity) -> mpf:
    ks = _kstar(md)
    with mpmath.workdps(ASYM_DPS):
        return mpmath.pi * md.pdf(ks.b_sing) / abs(ks.k_star)


def _prediction_persistence(md: mpr.MpDensity) -> tuple[mpf, mpf]:
    """(signed limit -sgn(K*) pi f'(b*)/K*^2, paper's C_1 = pi |f'(b*)|/K*^2)."""
    ks = _kstar(md)
    with mpmath.workdps(ASYM_DPS):
        fp = _f1(md, ks.b_sing)
        c1 = mpmath.pi * abs(fp) / ks.k_star**2
        return -mpmath.sign(ks.k_star) * mpmath.pi * fp / ks.k_star**2, c1


# ------------------------------------------------------------------ Prop 3.2(c)
def check_bias_at_kstar(density: Channel) -> CheckResult:
    """(J_eps(K*) - J(K*))/eps -> pi rho(b*)/|K*| (Prop 3.2(c), eq. Jeps_bias_at_Kstar)."""
    md, _, label = channel(density)
    seq = _bias_seq(md)
    lim, est = _richardson(seq)
    pred = _prediction_bias(md)
    with mpmath.workdps(ASYM_DPS):
        corr = [(a - lim) / (mpf(e.numerator) / e.denominator) for a, e in zip(seq, _eps_list())]
    c2, _ = _richardson(corr[:-1])
    err = _rel(lim, pred)
    return CheckResult(
        name=f"asymptotics.bias_at_kstar[{label}]", ref="prop:properties-J-epsilon(c); App. B.1 eq. (Jeps_bias_at_Kstar)",
        reference=_s(pred), value=_s(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method=f"Richardson over eps = 1e-5*2^-k (k<{LEVELS}) of mpmath (J_eps(K*)-J(K*))/eps at {ASYM_DPS} digits",
        reason="6-level Richardson on 36-digit data: truncation < 1e-30", error_kind="rel",
        detail=f"digits of agreement {_digits(err):.1f}; Richardson error estimate {_s(est, 3)}; "
        f"measured O(eps) correction coefficient c2 = {_s(c2, 20)}",
    )


def check_bias_at_optimum(density: Channel) -> CheckResult:
    """(J_eps* - J*)/eps -> pi rho(b*)/|K*| with J_eps* = J_eps(K_eps*) (Prop 3.2(c), eq. Jeps_bias)."""
    md, _, label = channel(density)
    ks = _kstar(md)
    seq = []
    for r, e in zip(_keps_seq(md), _eps_list()):
        with mpmath.workdps(ASYM_DPS + 5):
            seq.append((r.j_eps_star - ks.j_star) * e.denominator / e.numerator)
    lim, est = _richardson(seq)
    pred = _prediction_bias(md)
    with mpmath.workdps(ASYM_DPS):
        corr = [(a - lim) * e.denominator / e.numerator for a, e in zip(seq, _eps_list())]
    c2, _ = _richardson(corr[:-1])
    lp, _ = _prediction_persistence(md)
    c2_k, _ = _richardson([(a - lim) * e.denominator / e.numerator for a, e in zip(_bias_seq(md), _eps_list())][:-1])
    with mpmath.workdps(ASYM_DPS):
        c2_pred = c2_k - lp**2 / (2 * ks.hessian)
    err = _rel(lim, pred)
    return CheckResult(
        name=f"asymptotics.bias_at_optimum[{label}]", ref="prop:properties-J-epsilon(c), eq. (Jeps_bias); SM3",
        reference=_s(pred), value=_s(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="Richardson of (J_eps(K_eps*)-J(K*))/eps; K_eps* by the secant method on the mpmath dJ_eps/dK",
        reason="6-level Richardson on 36-digit data", error_kind="rel",
        detail=f"digits {_digits(err):.1f}; estimate {_s(est, 3)}; O(eps) coefficient {_s(c2, 20)} "
        f"(= c2 at K* - limit_pers^2/(2H) = {_s(c2_pred, 20)})",
    )


def check_bias_numerics(density: Channel) -> CheckResult:
    """numerics (cost(K*, eps) - cost(K*))/eps at eps = NUM_EPS vs mpmath at the same float K*."""
    md, nd, label = channel(density)
    if nd is None:
        raise ValueError("check_bias_numerics needs a numerics density")
    kf = float(_kstar(md).k_star)
    val = (numerics.cost(nd, kf, NUM_EPS) - numerics.cost(nd, kf)) / NUM_EPS
    with mpmath.workdps(ASYM_DPS):
        ref = (mpr.cost(md, kf, NUM_EPS, 30) - mpr.cost(md, kf, 0, 30)) / mpf(NUM_EPS)
    err = abs(val - float(ref))
    tol = 2 * NUM_ABS / NUM_EPS
    return CheckResult(
        name=f"asymptotics.bias_numerics[{label}]", ref="prop:properties-J-epsilon(c)", reference=_s(ref, 17),
        value=repr(val), error=err, tolerance=tol, passed=err <= tol, method="numerics.cost vs mpmath at float K*, eps = 1e-3",
        reason="two float64 costs, each 1e-14 absolute, divided by eps", error_kind="abs",
        detail=f"numerics.bias_coefficient(K*) = {float(numerics.bias_coefficient(nd, kf))!r} vs mpmath "
        f"pi rho(b*)/|K*| = {_s(_prediction_bias(md), 20)}",
    )


# ------------------------------------------------------------------ Theorem 4.1
@lru_cache(maxsize=None)
def _var_seq(md: mpr.MpDensity) -> tuple:
    ks = _kstar(md)
    return tuple(mpr.variance_psi(md, ks.k_star, e, ASYM_DPS + 5) for e in _eps_list())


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
    ks = _kstar(md)
    with mpmath.workdps(ASYM_DPS + 5):
        seq = [v * e.numerator / e.denominator for v, e in zip(_var_seq(md), _eps_list())]
    lim, est = _richardson(seq)
    pred = _leading_var(md, ks.k_star)
    err = _rel(lim, pred)
    return CheckResult(
        name=f"asymptotics.variance_leading[{label}]", ref="thm:variance-scaling-naive-estimator, eq. (variance_scaling)",
        reference=_s(pred), value=_s(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="Richardson of eps*(E[psi^2]-E[psi]^2), mpmath quadrature, K = K*",
        reason="6-level Richardson on 36-digit data", error_kind="rel", detail=f"digits {_digits(err):.1f}; estimate {_s(est, 3)}",
    )


def _measured_remainder(md: mpr.MpDensity) -> tuple[mpf, mpf]:
    ks = _kstar(md)
    A = _leading_var(md, ks.k_star)
    with mpmath.workdps(ASYM_DPS + 5):
        seq = [v - A * e.denominator / e.numerator for v, e in zip(_var_seq(md), _eps_list())]
    return _richardson(seq)


def check_variance_remainder(density: Channel) -> CheckResult:
    """R(K*) = lim (Var - pi rho/(2|K|^3 eps)) exists and equals the derived closed form
    (see :func:`remainder_closed_form`); reports the paper's named term and what is left."""
    md, _, label = channel(density)
    ks = _kstar(md)
    R, est = _measured_remainder(md)
    cf = remainder_closed_form(md, ks.k_star)
    err = _rel(R, cf["R"])
    with mpmath.workdps(ASYM_DPS):
        left = R - cf["paper_named"]
    return CheckResult(
        name=f"asymptotics.variance_remainder[{label}]", ref="thm:variance-scaling-naive-estimator eq. (R-form); App. B.2; SM4",
        reference=_s(cf["R"]), value=_s(R), error=err, tolerance=COEFF_RTOL, passed=err <= COEFF_RTOL,
        method="Richardson of Var - pi rho/(2|K|^3 eps) vs derived closed form (quadrature of the regular part)",
        reason="a remainder after removing the 1/eps term: one power of eps less accuracy than a limit", error_kind="rel",
        detail=f"b* = {_s(cf['b_sing'], 12)}, s+ = {_s(cf['s_plus'], 12)}, s- = {_s(cf['s_minus'], 12)}; "
        f"paper's named term sgn(K) f1/K^2 log|s+/s-| = {_s(cf['paper_named'], 16)}; "
        f"without sgn(K) = {_s(cf['named_without_sgn'], 16)}; R - paper's named term (its 'O(1)') = {_s(left, 16)}; "
        f"endpoint tail -F(b_s)(1/s+ - 1/s-)/K^2 = {_s(cf['tail'], 16)}; regular integral/K^2 = {_s(cf['regular'], 16)}; "
        f"-G^2 = {_s(-cf['G2'], 5)}; Richardson estimate {_s(est, 3)}",
    )


def check_variance_named_term(density: Channel) -> CheckResult:
    """Step (ii) of SM4 measured from its own definition: the linear Taylor term of F contributes
    T(eps) = f1 int_{s-}^{s+} s K^2 s^2/(K^2 s^2+eps^2)^2 ds -> ? ; the paper says sgn(K) f1/K^2 log|s+/s-|.

    The b-integral needs no substitution (so no orientation slip): T -> f1/K^2 log|s+/s-| for either
    sign of K.  ``passed`` is whether the paper's signed form holds.
    """
    md, _, label = channel(density)
    ks = _kstar(md)
    vals = []
    with mpmath.workdps(ASYM_DPS + 10):
        k, bs = ks.k_star, ks.b_sing
        f1 = md.dpdf(bs) * bs**2 + 2 * bs * md.pdf(bs)
        sp, sm = md.hi - bs, md.lo - bs
        for e in _eps_list():
            ee = mpf(e.numerator) / e.denominator
            w = ee / abs(k)
            pts = sorted({sm, sp, 0, *[x for j in range(12) for x in (-w * 10**j, w * 10**j) if sm < x < sp]})
            vals.append(f1 * mpmath.quad(lambda s: s * k * k * s * s / (k * k * s * s + ee * ee) ** 2, pts))
    lim, est = _richardson(vals)
    with mpmath.workdps(ASYM_DPS):
        paper = mpmath.sign(k) * f1 / k**2 * mpmath.log(abs(sp / sm))
    err = _rel(lim, paper)
    return CheckResult(
        name=f"asymptotics.variance_named_term[{label}]", ref="thm:variance-scaling-naive-estimator eq. (R-form); SM4 'Linear-in-t term'",
        reference=_s(paper, 20), value=_s(lim, 20), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="Richardson of the linear-term integral computed in b (no t-substitution)", error_kind="rel",
        reason="6-level Richardson on 46-digit data",
        detail=f"K* = {_s(k, 12)} < 0: measured limit = {_s(lim, 16)} = f1/K^2 log|s+/s-| (no sgn(K)); the paper's "
        "sgn(K) comes from ds = eps dt/|K| with the limits T+- = K s+-/eps kept in order, which reverses "
        f"orientation for K < 0; estimate {_s(est, 3)}",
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
        method="closed-form R at b_s = b_max - d, d = 1e-3, 1e-4; exponent log(R2/R1)/log(d1/d2)", error_kind="abs",
        reason="logarithmic growth has exponent 0; 1/d growth has exponent 1",
        detail=f"R(d=1e-3) = {_s(Rs[0], 10)}, R(d=1e-4) = {_s(Rs[1], 10)}; d*R = {_s(coef, 8)} vs -F(b_max)/K^2 = {_s(pred, 8)}",
    )


# ------------------------------------------------------------------ lem:persistence-regularized-minimizer
def check_persistence_gradient(density: Channel) -> CheckResult:
    """dJ_eps/dK(K*)/eps -> -sgn(K*) pi f'(b*)/K*^2; the paper's C_1 = pi|f'(b*)|/K*^2 is its modulus (b.1)."""
    md, _, label = channel(density)
    lim, est = _richardson(_pers_seq(md))
    signed, c1 = _prediction_persistence(md)
    with mpmath.workdps(ASYM_DPS):
        err = _rel(abs(lim), c1)
        sign_err = _rel(lim, signed)
    ks = _kstar(md)
    return CheckResult(
        name=f"asymptotics.persistence_gradient[{label}]", ref="lem:persistence-regularized-minimizer (b.1), constant C_1",
        reference=_s(c1), value=_s(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="Richardson of mpmath dJ_eps/dK(K*)/eps", reason="6-level Richardson on 36-digit data", error_kind="rel",
        detail=f"|limit| vs C_1: {_digits(err):.1f} digits; signed limit vs -sgn(K*) pi f'(b*)/K*^2 = {_s(signed, 20)}: "
        f"rel err {sign_err:.2g}; f'(b*) = rho + b rho' = {_s(_f1(md, ks.b_sing), 12)}; estimate {_s(est, 3)}",
    )


def check_persistence_k_shift(density: Channel) -> CheckResult:
    """(K_eps* - K*)/eps -> -limit/H (H = finite-part Hessian at K*)."""
    md, _, label = channel(density)
    ks = _kstar(md)
    with mpmath.workdps(ASYM_DPS + 5):
        seq = [(r.k_eps_star - ks.k_star) * e.denominator / e.numerator for r, e in zip(_keps_seq(md), _eps_list())]
    lim, est = _richardson(seq)
    pers, _ = _richardson(_pers_seq(md))
    with mpmath.workdps(ASYM_DPS):
        pred = -pers / ks.hessian
    err = _rel(lim, pred)
    return CheckResult(
        name=f"asymptotics.persistence_k_shift[{label}]", ref="lem:persistence-regularized-minimizer (b.2)",
        reference=_s(pred), value=_s(lim), error=err, tolerance=COEFF_RTOL, passed=err <= COEFF_RTOL,
        method="Richardson of (K_eps* - K*)/eps; K_eps* by the secant method to 41 digits", error_kind="rel",
        reason="K_eps* is a root to 41 digits; quotient by eps", detail=f"estimate {_s(est, 3)}",
    )


def check_persistence_ck_bound(density: Channel) -> CheckResult:
    """|K_eps* - K*| <= C_K eps, C_K = 2 C_1/mu_0 (b): checked with mu_0 = H(K*), the largest admissible mu_0
    (mu_0 is an infimum over N_delta x [0, eps_0] containing (K*, 0)), i.e. the tightest C_K; and (c) with L_0 = H."""
    md, _, label = channel(density)
    ks = _kstar(md)
    _, c1 = _prediction_persistence(md)
    with mpmath.workdps(ASYM_DPS):
        ck = 2 * c1 / ks.hessian
        ratios = [abs(r.k_eps_star - ks.k_star) * e.denominator / e.numerator for r, e in zip(_keps_seq(md), _eps_list())]
        worst = max(ratios)
        gaps = []
        for r, e in zip(_keps_seq(md), _eps_list()):
            je = mpr.cost(md, ks.k_star, e, ASYM_DPS)
            gaps.append((je - r.j_eps_star) * (mpf(e.denominator) / e.numerator) ** 2)
        gap_bound = ks.hessian / 2 * ck**2
        ok = worst <= ck and max(gaps) <= gap_bound
    return CheckResult(
        name=f"asymptotics.persistence_ck_bound[{label}]", ref="lem:persistence-regularized-minimizer (b), (c)",
        reference=_s(ck, 20), value=_s(worst, 20), error=float(worst / ck), tolerance=1.0, passed=bool(ok),
        method="max over eps_k of |K_eps*-K*|/eps against C_K with mu_0 = H; gap/eps^2 against L_0 C_K^2/2 with L_0 = H",
        error_kind="ratio", reason="a bound: ratio <= 1",
        detail=f"ratio |K_eps*-K*|/(C_K eps) = {float(worst / ck):.6f} (asymptotically 1/2); max gap/eps^2 = {_s(max(gaps), 12)} "
        f"<= L_0 C_K^2/2 = {_s(gap_bound, 12)}",
    )


def check_persistence_gap(density: Channel) -> CheckResult:
    """(J_eps(K*) - J_eps(K_eps*))/eps^2 -> limit^2/(2H) (lem:persistence (c): O(eps^2))."""
    md, _, label = channel(density)
    ks = _kstar(md)
    seq = []
    for r, e in zip(_keps_seq(md), _eps_list()):
        je = mpr.cost(md, ks.k_star, e, ASYM_DPS + 5)
        with mpmath.workdps(ASYM_DPS + 5):
            seq.append((je - r.j_eps_star) * (mpf(e.denominator) / e.numerator) ** 2)
    lim, est = _richardson(seq)
    pers, _ = _richardson(_pers_seq(md))
    with mpmath.workdps(ASYM_DPS):
        pred = pers**2 / (2 * ks.hessian)
    err = _rel(lim, pred)
    return CheckResult(
        name=f"asymptotics.persistence_gap[{label}]", ref="lem:persistence-regularized-minimizer (c)",
        reference=_s(pred), value=_s(lim), error=err, tolerance=COEFF_RTOL, passed=err <= COEFF_RTOL,
        method="Richardson of (J_eps(K*)-J_eps*)/eps^2", error_kind="rel",
        reason="a difference of two O(1) costs divided by eps^2 (~1e-10 .. 1e-13): ~28 of 41 digits survive",
        detail=f"estimate {_s(est, 3)}",
    )


def check_persistence_numerics(density: Channel) -> CheckResult:
    """numerics.grad(rho, K*, eps)/eps vs the mpmath value at the same float K*, eps = NUM_EPS."""
    md, nd, label = channel(density)
    if nd is None:
        raise ValueError("check_persistence_numerics needs a numerics density")
    kf = float(_kstar(md).k_star)
    val = numerics.grad(nd, kf, NUM_EPS) / NUM_EPS
    ref = float(mpr.grad(md, kf, NUM_EPS, 30)) / NUM_EPS
    err = abs(val - ref)
    tol = NUM_ABS / NUM_EPS
    return CheckResult(
        name=f"asymptotics.persistence_numerics[{label}]", ref="lem:persistence-regularized-minimizer (b.1)",
        reference=repr(ref), value=repr(val), error=err, tolerance=tol, passed=err <= tol,
        method="numerics.grad vs mpmath at float K*, eps = 1e-3", error_kind="abs",
        reason="a float64 gradient is good to 1e-14 absolute; the quotient by eps to 1e-14/eps",
    )


# ------------------------------------------------------------------ Theorem 3.3
IDENTITY_EPS = ("1e-1", "1e-3", "1e-6")


def check_hessian_identity(density: Channel) -> CheckResult:
    """B_eps + I_eps = int rho b^2 (eps^2 - v^2)/(v^2+eps^2)^2 db (Theorem 3.3, eqs. hess_decomp, hess_raw)."""
    md, _, label = channel(density)
    ks = _kstar(md)
    worst, at = 0.0, None
    for e in IDENTITY_EPS:
        p = mpr.hessian_parts(md, ks.k_star, e, IDENTITY_DPS)
        r = _rel(p.total, p.raw)
        if r >= worst:
            worst, at = r, (e, p)
    return CheckResult(
        name=f"asymptotics.hessian_identity[{label}]", ref="thm:hessian-decomposition, eqs. (hess_decomp)-(hess_I), (hess_raw)",
        reference=_s(at[1].raw), value=_s(at[1].total), error=worst, tolerance=IDENTITY_RTOL, passed=worst <= IDENTITY_RTOL,
        method=f"mpmath: B_eps + I_eps vs raw integral at K*, eps = 1e-1, 1e-3, 1e-6, {IDENTITY_DPS} digits", error_kind="rel",
        reason="the brief: 25 digits at dps >= 40", detail=f"worst at eps = {at[0]}",
    )


@lru_cache(maxsize=None)
def _hess_seq(md: mpr.MpDensity) -> tuple:
    ks = _kstar(md)
    out = []
    for e in _eps_list():
        h = mpr.hessian(md, ks.k_star, e, ASYM_DPS + 5)
        with mpmath.workdps(ASYM_DPS + 5):
            out.append((h - ks.hessian) * e.denominator / e.numerator)
    return tuple(out)


def check_hessian_eps_rate(density: Channel) -> CheckResult:
    """d2J_eps/dK2(K*) -> H_0 at rate O(eps) with (H_eps - H_0)/eps -> pi g'(b*)/|K*|^3.

    Derivation: I_eps - I_0 = (eps^2/K) int g/(v (v^2+eps^2)) db; the g(b_s) part is odd, the
    linear part g'(b_s) s gives (eps^2/K) g' int ds/(K (K^2s^2+eps^2)) = pi g' eps/|K|^3; B_eps - B_0 = O(eps^2).
    """
    md, _, label = channel(density)
    ks = _kstar(md)
    seq = _hess_seq(md)
    lim, est = _richardson(seq)
    with mpmath.workdps(ASYM_DPS + 10):
        b = ks.b_sing
        rpp = mpmath.diff(md.dpdf, b)
        gp = 2 * md.pdf(b) + 4 * b * md.dpdf(b) + b * b * rpp
        pred = mpmath.pi * gp / abs(ks.k_star) ** 3
    err = _rel(lim, pred)
    return CheckResult(
        name=f"asymptotics.hessian_eps_rate[{label}]", ref="thm:hessian-decomposition (limit eps -> 0 to eq. hess_Kstar)",
        reference=_s(pred), value=_s(lim), error=err, tolerance=COEFF_RTOL, passed=err <= COEFF_RTOL,
        method="Richardson of (raw d2J_eps/dK2(K*) - (B_0+I_0))/eps", error_kind="rel",
        reason="a rate coefficient: one division by eps", detail=f"rate: H_eps - H_0 = O(eps^1) (coefficient {_s(lim, 16)}); "
        f"estimate {_s(est, 3)}; rho''(b*) by mpmath.diff",
    )


#: unit roundoff of float64: the raw form's cancellation error is ~ RAW_COND_U / eps relative
RAW_COND_U = 2.2e-16


def check_hessian_parts_numerics(density: Channel) -> CheckResult:
    """numerics.hessian_parts (B_eps, I_eps, raw) vs mpmath at float K*, eps = 1e-1, 1e-3, 1e-6 (1e-12 of |B_eps|+|I_eps|)."""
    md, nd, label = channel(density)
    if nd is None:
        raise ValueError("check_hessian_parts_numerics needs a numerics density")
    kf = float(_kstar(md).k_star)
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
                worst, where = r, f"{nm} at eps = {e}: {float(a)!r} vs {_s(b, 17)}"
    return CheckResult(
        name=f"asymptotics.hessian_parts_numerics[{label}]", ref="thm:hessian-decomposition", reference="mpmath B_eps, I_eps, raw",
        value=where, error=worst, tolerance=NUM_EPS_RTOL, passed=worst <= NUM_EPS_RTOL,
        method="numerics.hessian_parts vs mp_reference.hessian_parts", error_kind="rel to |B_eps|+|I_eps|",
        reason="the issue's eps > 0 Hessian contract (1e-12 relative), each part measured against the Hessian's "
        "scale |B|+|I| (I_0(K*) = 0 exactly for a uniform rho, so I_eps alone has no relative scale); the raw "
        "form additionally gets its conditioning allowance u/eps (error reported normalized to 1e-12)",
    )


# ------------------------------------------------------------------ prop:non-lebesgue-gradient
def _interior_gain(md: mpr.MpDensity) -> mpf:
    with mpmath.workdps(ASYM_DPS + 10):
        return -1 / (md.lo + (md.hi - md.lo) * mpf("0.3"))


def check_nonlebesgue_log_slope(density: Channel) -> CheckResult:
    """int_{|b-b_s|>h} |phi_K| db grows like c log(1/h), c = 2 rho(b_s)|b_s|/|K| (prop:non-lebesgue-gradient(a)).

    |phi_K(b_s+s)| = rho(b_s+s)|b_s+s|/(|K||s|) -> rho(b_s)|b_s|/(|K||s|) on both sides.
    Measured: S_k = (A(h_{k+1}) - A(h_k))/log 2 for h_k = 1e-5 2^-k, Richardson in h.  K = K*.
    """
    md, _, label = channel(density)
    ks = _kstar(md)
    hs = [Fraction(1, 10**5 * 2**k) for k in range(LEVELS + 1)]
    A = [mpr.abs_gradient_truncated(md, ks.k_star, h, ASYM_DPS + 5) for h in hs]
    with mpmath.workdps(ASYM_DPS + 5):
        S = [(A[i + 1] - A[i]) / mpmath.log(2) for i in range(LEVELS)]
        pred = 2 * md.pdf(ks.b_sing) * abs(ks.b_sing) / abs(ks.k_star)
    lim, est = _richardson(S)
    err = _rel(lim, pred)
    return CheckResult(
        name=f"asymptotics.nonlebesgue_log_slope[{label}]", ref="prop:non-lebesgue-gradient(a), eq. (phi_limit)",
        reference=_s(pred), value=_s(lim), error=err, tolerance=LIMIT_RTOL, passed=err <= LIMIT_RTOL,
        method="Richardson of the slope of int_{|s|>h}|phi_K| against log(1/h), h = 1e-5*2^-k", error_kind="rel",
        reason="6-level Richardson on 41-digit data", detail=f"estimate {_s(est, 3)}; A(1e-3) = {_s(A[0], 12)}",
    )


def check_pv_directional_derivative(density: Channel) -> CheckResult:
    """PV int phi_K = lim_{h↓0} (J(K+h)-J(K))/h = lim_{h↑0} (prop:non-lebesgue-gradient(b), Lemma SM1.1).

    K with b_s = b_min + 0.3 (b_max - b_min) (not stationary); h = +-1e-4 2^-k, Richardson in h.
    """
    md, _, label = channel(density)
    k = _interior_gain(md)
    pv = mpr.grad(md, k, 0, ASYM_DPS)
    j0 = mpr.cost(md, k, 0, ASYM_DPS + 10)
    lims = {}
    for sgn in (+1, -1):
        seq = []
        for j in range(LEVELS):
            with mpmath.workdps(ASYM_DPS + 10):
                h = sgn * mpf(1) / (10**4 * 2**j)
                kh = k + h
            jh = mpr.cost(md, kh, 0, ASYM_DPS + 10)
            with mpmath.workdps(ASYM_DPS + 10):
                seq.append((jh - j0) / h)
        lims[sgn] = _richardson(seq)[0]
    err = max(_rel(lims[1], pv), _rel(lims[-1], pv))
    return CheckResult(
        name=f"asymptotics.pv_directional_derivative[{label}]", ref="prop:non-lebesgue-gradient(b); Lemma SM1.1",
        reference=_s(pv), value=f"h>0: {_s(lims[1])}; h<0: {_s(lims[-1])}", error=err, tolerance=LIMIT_RTOL,
        passed=err <= LIMIT_RTOL, method="Richardson of mpmath difference quotients of J (no PV in them)", error_kind="rel",
        reason="6-level Richardson on 42-digit J values", detail=f"K = {_s(k, 16)}",
    )


def check_pv_numerics(density: Channel) -> CheckResult:
    """numerics.grad at eps = 0 (PV) vs the mpmath subtraction PV at K* and at the interior gain (contract)."""
    md, nd, label = channel(density)
    if nd is None:
        raise ValueError("check_pv_numerics needs a numerics density")
    worst, where = 0.0, ""
    for k in (float(_kstar(md).k_star), float(_interior_gain(md))):
        a, b = numerics.grad(nd, k), float(mpr.grad(md, k, 0, 30))
        e = abs(a - b)
        scaled = min(e / 1e-14, e / (1e-13 * abs(b)) if b else float("inf"))
        if scaled >= worst:
            worst, where = scaled, f"K = {k!r}: {a!r} vs {b!r} (abs err {e:.3g})"
    return CheckResult(
        name=f"asymptotics.pv_numerics[{label}]", ref="prop:non-lebesgue-gradient(b)", reference="mpmath PV by subtraction",
        value=where, error=worst, tolerance=1.0, passed=worst <= 1.0, method="numerics.grad(rho, K) vs mp_reference.grad",
        error_kind="contract ratio (err / max(1e-14, 1e-13 |ref|))", reason="the issue's eps = 0 gradient contract",
    )


ALL_CHECKS: tuple[Callable[[Channel], CheckResult], ...] = (
    check_bias_at_kstar,
    check_bias_at_optimum,
    check_bias_numerics,
    check_variance_leading,
    check_variance_remainder,
    check_variance_named_term,
    check_variance_endpoint_growth,
    check_persistence_gradient,
    check_persistence_k_shift,
    check_persistence_ck_bound,
    check_persistence_gap,
    check_persistence_numerics,
    check_hessian_identity,
    check_hessian_eps_rate,
    check_hessian_parts_numerics,
    check_nonlebesgue_log_slope,
    check_pv_directional_derivative,
    check_pv_numerics,
)


def run_all(density_names: Sequence[str] = ("D1", "D2", "D3")) -> list[CheckResult]:
    """Every check of :data:`ALL_CHECKS` for every density."""
    return [chk(name) for name in density_names for chk in ALL_CHECKS]
