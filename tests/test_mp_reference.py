"""Self-tests of the mpmath reference (proofs_checks/references/mp).

Known answers, each from a method other than the reference's own:
* sympy closed forms of J, J', J'' and J_eps, J_eps', J_eps'' for the
  piecewise-polynomial densities (D1, D2, D4, SM5, a skew triangular): the
  exact antiderivative of P((u-1)/K) log|u| (resp. (1/2)log(u^2+e^2)) in
  u = 1+bK, differentiated symbolically in K -- no principal value, no
  finite part, no quadrature;
* the symmetric-cutoff limit of the principal value, Richardson-extrapolated in h;
* mpmath.diff of the PV gradient (and of J) against the B_0 + I_0 finite-part form;
* normalization and rho' = d rho/db by mpmath.diff.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import mpmath
import numpy as np
import pytest
import sympy as sp

import numerics  # the code under test, for the cross-checks at the end (the reference never imports it)
from proofs_checks.references import mp as mpr

#: precision of the reference in these tests, and the digits demanded of it.
DPS = 32
#: 30 significant digits: the brief's accuracy for the mpmath reference (2 guard digits of DPS).
DIGITS_TOL = mpmath.mpf(10) ** -30
#: symmetric-cutoff Richardson: 8 levels of h = 1e-2 * 2^-k, odd powers; truncation ~ h^17.
CUTOFF_TOL = mpmath.mpf(10) ** -25
#: mpmath.diff (central difference at doubled precision) of a 32-digit PV gradient.
DIFF_TOL = mpmath.mpf(10) ** -26

Q = sp.Rational
b_, K_, u_ = sp.symbols("b K u", real=True)
e_ = sp.Symbol("e", positive=True)

# piecewise-polynomial densities: [(p, q, P(b))] with exact rationals
POLY = {
    "D1": [(Q(1, 2), Q(3, 2), sp.Integer(1))],
    "D2": [(Q(1, 2), Q(3, 2), 6 * (b_ - Q(1, 2)) * (Q(3, 2) - b_))],
    "D4": [(Q(1, 2), sp.Integer(1), 4 * (b_ - Q(1, 2))), (sp.Integer(1), Q(3, 2), 4 * (Q(3, 2) - b_))],
    "SM5": [(Q(23, 25), Q(27, 25), Q(25, 4))],
    # skew triangular on [1/4, 2], apex 3/2 (height 2/(7/4) = 8/7)
    "TRI": [
        (Q(1, 4), Q(3, 2), Q(8, 7) * (b_ - Q(1, 4)) / Q(5, 4)),
        (Q(3, 2), sp.Integer(2), Q(8, 7) * (2 - b_) / Q(1, 2)),
    ],
}


def mp_rho(name: str) -> mpr.MpDensity:
    if name == "TRI":
        return mpr.triangular(Fraction(1, 4), Fraction(3, 2), 2, name="TRI")
    return mpr.mp_density(name)


def _closed_J(name: str, K0: sp.Rational, eps: sp.Expr | None) -> sp.Expr:
    """J(K) (eps None) or J_eps(K) as an explicit function of K, valid near K0."""
    total = sp.Integer(0)
    for p, q, P in POLY[name]:
        poly = sp.Poly(sp.expand(P.subs(b_, (u_ - 1) / K_)), u_)
        F = sp.Integer(0)
        for (m,), c in poly.terms():
            if eps is None:
                # int_0^v u^m log|u| du = v^{m+1}(log|v|/(m+1) - 1/(m+1)^2), continuous through v = 0
                F += c * (u_ ** (m + 1) * (sp.Symbol("LOG") / (m + 1) - sp.Rational(1, (m + 1) ** 2)))
            else:
                F += c * sp.integrate(u_**m * sp.log(u_**2 + e_**2) / 2, u_)

        def at(v: sp.Expr) -> sp.Expr:
            expr = F.subs(u_, v)
            if eps is None:
                sign = 1 if (v.subs(K_, K0)) > 0 else -1
                expr = expr.subs(sp.Symbol("LOG"), sp.log(sign * v))
            return expr

        total += (at(1 + q * K_) - at(1 + p * K_)) / K_
    return total if eps is None else total.subs(e_, eps)


def _sympy_value(expr: sp.Expr, K0: sp.Rational, order: int) -> mpmath.mpf:
    d = sp.diff(expr, K_, order) if order else expr
    with mpmath.workdps(DPS + 10):
        return mpmath.mpf(str(sp.N(d.subs(K_, K0), DPS + 10)))


def _assert_close(ref, val, tol, what):
    with mpmath.workdps(DPS + 10):
        err = abs(mpmath.mpf(val) - mpmath.mpf(ref)) / max(1, abs(mpmath.mpf(ref)))
        assert err <= tol, f"{what}: reference {mpmath.nstr(ref, 35)}, got {mpmath.nstr(val, 35)}, rel err {mpmath.nstr(err, 3)}"


# gains: pole inside the support (mid, off-centre, near an end) and outside
K_CASES = {
    "D1": [Q(-5, 6), Q(-1, 1), Q(-19, 10), Q(-1, 2)],
    "D2": [Q(-12, 13), Q(-7, 10), Q(-3, 1)],
    "D4": [Q(-31, 32), Q(-4, 5), Q(-6, 5), Q(-1, 3)],  # poles 1.032, 1.25, 0.833, 3 (outside)
    "SM5": [Q(-1, 1), Q(-25, 26), Q(-2, 1)],
    "TRI": [Q(-3, 4), Q(-1, 1), Q(-3, 1)],  # poles 4/3, 1, 1/3 (outside)
}
CASES = [(n, k) for n, ks in K_CASES.items() for k in ks]


@pytest.mark.highprec
@pytest.mark.parametrize("name,K0", CASES, ids=[f"{n}-K={k}" for n, k in CASES])
def test_J_and_derivatives_match_sympy_closed_form(name, K0):
    rho = mp_rho(name)
    expr = _closed_J(name, K0, None)
    K = Fraction(int(K0.p), int(K0.q))
    _assert_close(_sympy_value(expr, K0, 0), mpr.cost(rho, K, dps=DPS), DIGITS_TOL, f"J {name} K={K0}")
    _assert_close(_sympy_value(expr, K0, 1), mpr.grad(rho, K, dps=DPS), DIGITS_TOL, f"J' (PV) {name} K={K0}")
    _assert_close(_sympy_value(expr, K0, 2), mpr.hessian(rho, K, dps=DPS), DIGITS_TOL, f"J'' (B0+I0) {name} K={K0}")


EPS_CASES = [("D1", Q(-5, 6), Q(1, 10)), ("D1", Q(-5, 6), Q(1, 10**6)), ("D2", Q(-12, 13), Q(1, 1000)),
             ("D4", Q(-31, 32), Q(1, 10**4)), ("D1", Q(-1, 2), Q(1, 100))]


@pytest.mark.slow
@pytest.mark.highprec
@pytest.mark.parametrize("name,K0,eps", EPS_CASES, ids=[f"{n}-K={k}-eps={e}" for n, k, e in EPS_CASES])
def test_J_eps_and_derivatives_match_sympy_closed_form(name, K0, eps):
    rho = mp_rho(name)
    expr = _closed_J(name, K0, eps)
    K, E = Fraction(int(K0.p), int(K0.q)), Fraction(int(eps.p), int(eps.q))
    _assert_close(_sympy_value(expr, K0, 0), mpr.cost(rho, K, E, dps=DPS), DIGITS_TOL, "J_eps")
    _assert_close(_sympy_value(expr, K0, 1), mpr.grad(rho, K, E, dps=DPS), DIGITS_TOL, "dJ_eps/dK")
    h2 = _sympy_value(expr, K0, 2)
    _assert_close(h2, mpr.hessian(rho, K, E, dps=DPS), DIGITS_TOL, "d2J_eps/dK2 raw")
    parts = mpr.hessian_parts(rho, K, E, dps=DPS)
    _assert_close(h2, parts.total, DIGITS_TOL, "B_eps + I_eps")


def _cutoff(rho, f, K, h):
    """Symmetric-cutoff integral of f/(1+bK) outside (b_s - h, b_s + h)."""
    k = mpmath.mpf(K)
    bs = -1 / k
    pts_l = sorted({rho.lo, bs - h, *[q for q in rho.kinks if q < bs - h]})
    pts_r = sorted({bs + h, rho.hi, *[q for q in rho.kinks if q > bs + h]})
    g = lambda b: f(b) / (1 + b * k)  # noqa: E731
    return mpmath.quad(g, pts_l) + mpmath.quad(g, pts_r)


@pytest.mark.highprec
@pytest.mark.parametrize("name,K", [("D1", "-0.8"), ("D3", "-0.93"), ("D4", "-0.85"), ("D2", "-1.9")])
def test_pv_by_subtraction_equals_symmetric_cutoff_limit(name, K):
    rho = mp_rho(name)
    with mpmath.workdps(DPS + 15):
        f = lambda b: b * rho.pdf(b)  # noqa: E731
        hs = [mpmath.mpf("1e-2") / 2**j for j in range(8)]
        seq = [_cutoff(rho, f, K, h) for h in hs]
    # S(h) = PV - 2 f'(b_s) h / K + O(h^3): odd powers only
    lim, err, _ = mpr.richardson(seq, 2, powers=[1, 3, 5, 7, 9, 11, 13], dps=DPS + 5)
    _assert_close(lim, mpr.grad(rho, K, dps=DPS), CUTOFF_TOL, f"PV {name} K={K}")


HESS_DIFF_CASES = [("D1", None), ("D2", None), ("D3", None), ("D4", None), ("SM5", None),
                   ("D3", "-0.75"), ("D4", "-1.2"), ("D2", "-1.99"), ("D3", "-0.6"), ("D1", "-0.4")]


@pytest.mark.highprec
@pytest.mark.parametrize("name,K", HESS_DIFF_CASES)
def test_finite_part_hessian_equals_mpmath_diff_of_pv_gradient(name, K):
    rho = mp_rho(name)
    K = K if K is not None else mpr.k_star(rho, dps=DPS).k_star
    _assert_close(mpr.hessian_by_diff(rho, K, dps=DPS), mpr.hessian(rho, K, dps=DPS), DIFF_TOL, f"H {name} K={K}")


@pytest.mark.highprec
def test_hessian_pole_outside_is_classical_second_derivative():
    rho = mp_rho("D3")
    K = "-0.4"  # b_s = 2.5 > b_max
    with mpmath.workdps(DPS + 10):
        k = mpmath.mpf(K)
        direct = -mpmath.quad(lambda b: rho.pdf(b) * b * b / (1 + b * k) ** 2, [rho.lo, rho.hi])
    _assert_close(direct, mpr.hessian(rho, K, dps=DPS), DIGITS_TOL, "H outside")


@pytest.mark.highprec
@pytest.mark.parametrize("spec", [("beta", (2, 5), "0.3", "1.8"), ("beta", (1.5, 2.5), "0.2", "1.1"),
                                  ("truncnorm", (1, "0.3"), "0.5", "1.5"), ("triangular", ("0.7",), "0.5", "2"),
                                  ("uniform", (), "0.2", "3")])
def test_density_normalized_and_derivative_consistent(spec):
    rho = mpr.mp_density_from_spec(*spec)
    with mpmath.workdps(DPS):
        total = mpmath.quad(rho.pdf, list(rho.breakpoints))
        assert abs(total - 1) < DIGITS_TOL, f"{rho.name}: integral {total}"
        pts = [rho.lo + (rho.hi - rho.lo) * mpmath.mpf(j) / 7 for j in range(1, 7)]
        for b in pts:
            d = mpmath.diff(rho.pdf, b)
            assert abs(d - rho.dpdf(b)) < mpmath.mpf(10) ** -20 * max(1, abs(d)), (rho.name, b)


#: mp pdf (exact params) vs numerics' float64 closed forms: double-precision rounding.
PDF_VS_NUMERICS_RTOL = 1e-13


@pytest.mark.parametrize("name", ["D1", "D2", "D3", "D4", "SM5"])
def test_paper_densities_match_numerics_definitions(name):
    nd, md = numerics.paper_density(name), mpr.mp_density(name)
    xs = np.linspace(nd.lo, nd.hi, 23)[1:-1]
    with mpmath.workdps(30):
        ref = np.array([float(md.pdf(mpmath.mpf(float(x)))) for x in xs])
        dref = np.array([float(md.dpdf(mpmath.mpf(float(x)))) for x in xs])
    np.testing.assert_allclose(nd.pdf(xs), ref, rtol=PDF_VS_NUMERICS_RTOL, atol=1e-15)
    np.testing.assert_allclose(nd.dpdf(xs), dref, rtol=PDF_VS_NUMERICS_RTOL, atol=1e-13)


def test_bad_input_raises():
    d1 = mpr.mp_density("D1")
    with pytest.raises(ValueError, match="K = 0"):
        mpr.grad(d1, 0)
    with pytest.raises(ValueError, match="eps must lie"):
        mpr.cost(d1, -1, "-0.1")
    with pytest.raises(ValueError, match="endpoint"):
        mpr.grad(d1, Fraction(-2, 3))  # b_s = 1.5 = b_max
    with pytest.raises(ValueError, match="kink"):
        mpr.hessian(mpr.mp_density("D4"), -1)  # b_s = 1 = apex
    with pytest.raises(ValueError, match="name must be one of"):
        mpr.mp_density("D7")
    with pytest.raises(ValueError, match="lo < hi"):
        mpr.uniform(2, 1)
    with pytest.raises(ValueError, match="a >= 1"):
        mpr.beta("0.5", 2, 1, 2)
    with pytest.raises(ValueError, match="apex"):
        mpr.triangular(1, 3, 2)
    with pytest.raises(ValueError, match="family"):
        mpr.mp_density_from_spec("cauchy", (), 1, 2)


def test_richardson_recovers_known_limit():
    # a(x) = 1/3 + x + x^2 + ...  = 1/3 + x/(1-x)
    xs = [mpmath.mpf(1) / 10 / 2**k for k in range(13)]
    with mpmath.workdps(40):
        lim, err, _ = mpr.richardson([mpmath.mpf(1) / 3 + x / (1 - x) for x in xs], 2, dps=40)
        assert abs(lim - mpmath.mpf(1) / 3) < mpmath.mpf(10) ** -25


# ----------------------------------------------------------------------------------------
# numerics (float64) against the mpmath reference: declarative cross-checks
# ----------------------------------------------------------------------------------------
#: reference digits: 5 more than a float64 result can hold.
CROSS_DPS = 20
#: relative errors are measured against max(1, |reference|): J, J', J'' are O(1) on [1/2, 3/2].
CROSS_SCALE_FLOOR = 1.0
#: poles b_s = -1/K drawn per case, uniformly in the support less CROSS_EDGE of its length at each end.
CROSS_SAMPLES = 3
#: keeps the pole off the endpoints, where the PV gradient diverges (a rho(end) > 0 log singularity).
CROSS_EDGE = 1e-3
#: keeps the pole this far from D4's kink b = 1, where I_0 has no symmetric limit (ValueError).
CROSS_KINK_MARGIN = 1e-2
#: gains with the pole outside the support (the integrals are classical there).
CROSS_OUTSIDE = (-0.3, -3.0)


@dataclass(frozen=True)
class CrossCheck:
    """``numerics.<name>(rho, K, eps)`` against ``mpr.<name>(mp_rho, K, eps, dps=CROSS_DPS)``."""

    name: str
    eps: float
    rtol: float


CROSS_CHECKS = (
    # J: float64 tanh-sinh / Gauss sums of a log-singular integrand; measured <= 3e-15, 30x slack
    CrossCheck("cost", 0.0, 1e-13),
    # PV gradient: the parity shell cancels O(1/h) terms; measured <= 3e-15, 30x slack
    CrossCheck("grad", 0.0, 1e-13),
    # finite-part Hessian B_0 + I_0: a second PV and the boundary term; measured <= 5e-15, 20x slack
    CrossCheck("hessian", 0.0, 1e-13),
    # eps = 1e-3: the peak of width eps/|K| is resolved by both; measured <= 5e-15, 20x slack
    CrossCheck("cost", 1e-3, 1e-13),
    CrossCheck("grad", 1e-3, 1e-13),
    CrossCheck("hessian", 1e-3, 1e-13),
    # eps = 0.1: a smooth integrand; float64 rounding only
    CrossCheck("grad", 0.1, 1e-13),
)
CROSS_DENSITIES = ("D1", "D2", "D3", "D4", "SM5")


def _cross_gains(nd: "numerics.Density", seed: int) -> list[float]:
    """Seeded gains: CROSS_SAMPLES interior poles (off D4's kink by construction) and CROSS_OUTSIDE."""
    g = np.random.default_rng(np.random.SeedSequence(seed))
    width = nd.hi - nd.lo
    poles = g.uniform(nd.lo + CROSS_EDGE * width, nd.hi - CROSS_EDGE * width, CROSS_SAMPLES)
    for kink in nd.kinks:
        poles = np.where(np.abs(poles - kink) < CROSS_KINK_MARGIN, kink + CROSS_KINK_MARGIN, poles)
    return [float(-1 / p) for p in poles] + list(CROSS_OUTSIDE)


@pytest.mark.highprec
@pytest.mark.parametrize("name", CROSS_DENSITIES)
@pytest.mark.parametrize("check", CROSS_CHECKS, ids=[f"{c.name}-eps={c.eps:g}" for c in CROSS_CHECKS])
def test_numerics_matches_mp_reference(check: CrossCheck, name: str) -> None:
    nd = numerics.paper_density(name)
    # the same floats, taken at their exact binary value: the same channel bit for bit
    md = mpr.mp_density_from_spec(nd.family, nd.params, nd.lo, nd.hi, name=name)
    seed = CROSS_DENSITIES.index(name) * 100 + CROSS_CHECKS.index(check)
    bad = []
    for K in _cross_gains(nd, seed):
        value = float(getattr(numerics, check.name)(nd, K, check.eps))
        ref = getattr(mpr, check.name)(md, K, check.eps, dps=CROSS_DPS)
        with mpmath.workdps(CROSS_DPS):
            rel = float(abs(mpmath.mpf(value) - ref) / max(CROSS_SCALE_FLOOR, abs(ref)))
        if not rel <= check.rtol:
            bad.append(f"K={K!r}: numerics {value!r}, mpmath {mpmath.nstr(ref, 20)}, rel err {rel:.3g}")
    assert not bad, f"numerics.{check.name} vs mpmath ({name}, eps={check.eps}, rtol {check.rtol}): " + "; ".join(bad)


def test_mp_density_formulas_digit_for_digit():
    """MpDensity keeps per-precision constants (L, the Beta exponents as ints, sigma^2, the triangle's legs):
    pdf and rho' give the digits of the plain formulas evaluated at each call."""
    import mpmath
    from mpmath import mpf

    from proofs_checks.references.mp.densities import mp_density_from_spec

    cases = [("beta", (2, 5), "0.3", "1.8"), ("beta", ("3.5", "1.5"), "0.4", "1.2"), ("beta", (1, 3), "0.5", "2"),
             ("truncnorm", (1, "0.3"), "0.5", "1.5"), ("triangular", ("0.8",), "0.5", "1.5")]
    for fam, params, lo_, hi_ in cases:
        d = mp_density_from_spec(fam, params, lo_, hi_)
        with mpmath.workdps(41):
            lo, hi, P = mpf(lo_), mpf(hi_), [mpf(p) for p in params]
            c = d._const()
            for x in [lo + (hi - lo) * mpf(k) / 7 for k in range(8)]:
                if fam == "beta":
                    a, bb = P
                    t = (x - lo) / (hi - lo)

                    def pw(y, e):  # y^e with 0^0 = 1 and 0^e = 0 (rho' of a shape in (1, 2) at its endpoint)
                        return mpf(1) if e == 0 else (mpf(0) if y == 0 else y**e)

                    p = c * pw(t, a - 1) * pw(1 - t, bb - 1)
                    left = 0 if a == 1 else (a - 1) * pw(t, a - 2) * pw(1 - t, bb - 1)
                    right = 0 if bb == 1 else (bb - 1) * pw(t, a - 1) * pw(1 - t, bb - 2)
                    dp = c * (left - right) / (hi - lo)
                elif fam == "truncnorm":
                    mu, sg = P
                    p = c * mpmath.exp(-((x - mu) / sg) ** 2 / 2)
                    dp = -(x - mu) / sg**2 * p
                else:
                    (apex,) = P
                    p = c * (x - lo) / (apex - lo) if x < apex else c * (hi - x) / (hi - apex)
                    dp = c / (apex - lo) if x < apex else -c / (hi - apex)
                assert (d.pdf(x), d.dpdf(x)) == (p, dp), (fam, x)
