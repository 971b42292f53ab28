"""Tests of the certified Arb enclosures (proofs_checks/references/arb) and their checks
(proofs_checks/certificates.py).

The mpmath references below are written inline, from the paper's text (sec. 6 Setup),
independently of both the Arb module and numerics: PV integrals by subtraction of f(s),
quadrature split at the pole and at D4's kink.
"""

from __future__ import annotations

import functools
import math
from types import SimpleNamespace

import mpmath
import pytest
from hypothesis import given
from hypothesis import strategies as st

import flint
from flint import arb

from proofs_checks.certificates import ALL_CHECKS, check_numerics, check_radii, run_all
from proofs_checks.references.arb import (
    DENSITY_NAMES,
    TARGET_RADIUS,
    ULP_TOLERANCE,
    arb_density,
    ball_distance_ulp,
    enclosures,
    pv_contour_residue,
)

MP_DPS = 30
"""Working digits of the inline mpmath reference."""

MP_ABS_TOL = 1e-25
"""30-digit tanh-sinh quadrature of smooth split integrands is good to ~1e-28; keep 1e3 slack."""

FD_DPS = 40
FD_STEP = "1e-6"
FD_REL_TOL = 1e-8
"""Central second difference: truncation ~ h^2 J''''/12 ~ 1e-11 relative, rounding 1e-40/h^2 = 1e-28."""

PROPERTY_DPS = 20
PROPERTY_REL_TOL = 1e-14
"""Hypothesis comparison at 20 digits: 1e-14 leaves 1e6 slack for quadrature and cancellation."""

SHIFT_REL = 2e-15
"""A deliberate relative error of 2e-15: 9 to 18 ulp, outside the 4-ulp tolerance."""

QUANTITIES = ("k_star", "hessian", "j_star")


# ----------------------------------------------------------------------------------------
# inline mpmath reference (paper sec. 6 Setup)
# ----------------------------------------------------------------------------------------
def _mp_density(name: str):
    """(rho, rho', kinks) as mpmath functions; rho re-encoded from the paper's text."""
    half, three_half = mpmath.mpf(1) / 2, mpmath.mpf(3) / 2
    if name == "D1":
        return (lambda b: mpmath.mpf(1)), (lambda b: mpmath.mpf(0)), ()
    if name == "D2":
        return (lambda b: 6 * (b - half) * (three_half - b)), (lambda b: 12 * (1 - b)), ()
    if name == "D3":
        sig = mpmath.mpf(3) / 10
        z = sig * mpmath.sqrt(2 * mpmath.pi) * mpmath.erf(half / (sig * mpmath.sqrt(2)))

        def rho(b):
            return mpmath.exp(-((b - 1) ** 2) / (2 * sig**2)) / z

        return rho, (lambda b: -(b - 1) / sig**2 * rho(b)), ()
    if name == "D4":
        return (
            (lambda b: 4 * (b - half) if b <= 1 else 4 * (three_half - b)),
            (lambda b: mpmath.mpf(4) if b < 1 else mpmath.mpf(-4)),
            (mpmath.mpf(1),),
        )
    raise AssertionError(name)


def _mp_pv(F, K, kinks):
    """PV int_{1/2}^{3/2} F(b)/(b - s) db = int (F(b) - F(s))/(b - s) + F(s) log((hi - s)/(s - lo))."""
    lo, hi = mpmath.mpf(1) / 2, mpmath.mpf(3) / 2
    s = -1 / K
    Fs = F(s)
    pts = sorted([lo, hi, s, *kinks])
    return mpmath.quad(lambda b: (F(b) - Fs) / (b - s), pts) + Fs * mpmath.log((hi - s) / (s - lo))


def _mp_objects(name: str, K):
    """(G, H, J) at K by the inline mpmath route (caller sets the precision)."""
    rho, drho, kinks = _mp_density(name)
    lo, hi = mpmath.mpf(1) / 2, mpmath.mpf(3) / 2
    s = -1 / K
    G = _mp_pv(lambda b: b * rho(b), K, kinks) / K
    boundary = (rho(hi) * hi**2 / (1 + hi * K) - rho(lo) * lo**2 / (1 + lo * K)) / K
    H = boundary - _mp_pv(lambda b: 2 * b * rho(b) + b * b * drho(b), K, kinks) / K**2
    J = mpmath.quad(lambda b: rho(b) * mpmath.log(abs(1 + b * K)), sorted([lo, hi, s, *kinks]))
    return G, H, J


def _mp_cost(name: str, K):
    rho, _, kinks = _mp_density(name)
    lo, hi = mpmath.mpf(1) / 2, mpmath.mpf(3) / 2
    return mpmath.quad(lambda b: rho(b) * mpmath.log(abs(1 + b * K)), sorted([lo, hi, -1 / K, *kinks]))


@functools.lru_cache(maxsize=None)
def _mp_at_kstar(name: str):
    e = enclosures(name)
    with mpmath.workdps(MP_DPS):
        K = mpmath.mpf(e.k_star_mid)
        G, H, J = _mp_objects(name, K)
        return K, G, H, J


def _mid_mp(ball: arb):
    return mpmath.mpf(ball.mid().str(50, radius=False))


def _rad_f(ball: arb) -> float:
    return float(ball.rad())


# ----------------------------------------------------------------------------------------
# the balls themselves
# ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", DENSITY_NAMES)
@pytest.mark.parametrize("quantity", QUANTITIES)
def test_radius_at_most_target(name: str, quantity: str) -> None:
    e = enclosures(name)
    rad = getattr(e, f"{quantity}_rad")
    assert getattr(e, quantity).is_finite()
    assert rad <= TARGET_RADIUS, f"{name}.{quantity}: radius {rad:.3g} > {TARGET_RADIUS}"


@pytest.mark.parametrize("name", DENSITY_NAMES)
def test_root_is_certified(name: str) -> None:
    e = enclosures(name)
    assert e.grad_lo < 0, f"{name}: G(K_lo) = {e.grad_lo} not certified negative"
    assert e.grad_hi > 0, f"{name}: G(K_hi) = {e.grad_hi} not certified positive"
    assert e.hessian_on_bracket > 0, f"{name}: H on bracket = {e.hessian_on_bracket}"
    with flint.ctx.workprec(200):
        lo, hi = arb(e.bracket[0]), arb(e.bracket[1])
    assert lo < hi and e.k_star.overlaps(lo) and e.k_star.overlaps(hi)
    assert all(r.passed for r in check_radii(name)), check_radii(name)


@pytest.mark.parametrize("name", DENSITY_NAMES)
def test_pole_inside_support_and_off_kink(name: str) -> None:
    """lem:strict-cusp-optimum: b_sing(K*) in (b_min, b_max); for D4 also away from b = 1."""
    e = enclosures(name)
    assert e.b_sing > 0.5 and e.b_sing < 1.5
    assert not e.b_sing.overlaps(arb(1))


# ----------------------------------------------------------------------------------------
# independent mpmath references
# ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", DENSITY_NAMES)
def test_mpmath_kstar_in_ball(name: str) -> None:
    """One mpmath Newton step from the ball midpoint stays within rad + MP_ABS_TOL."""
    e = enclosures(name)
    K, G, H, _ = _mp_at_kstar(name)
    with mpmath.workdps(MP_DPS):
        step = abs(G / H)
    assert step <= _rad_f(e.k_star) + MP_ABS_TOL, f"{name}: mpmath Newton step {mpmath.nstr(step, 5)}"


@pytest.mark.parametrize("name", DENSITY_NAMES)
@pytest.mark.parametrize("quantity", ("hessian", "j_star"))
def test_mpmath_value_in_ball(name: str, quantity: str) -> None:
    e = enclosures(name)
    _, _, H, J = _mp_at_kstar(name)
    ref = H if quantity == "hessian" else J
    ball = getattr(e, quantity)
    # evaluated at the 30-digit midpoint; H and J vary by <= |H'| 1e-30 and 0 to first order
    with mpmath.workdps(MP_DPS):
        gap = abs(ref - _mid_mp(ball))
    assert gap <= _rad_f(ball) + MP_ABS_TOL, f"{name}.{quantity}: mpmath {ref} vs ball {ball}, gap {gap}"


@pytest.mark.parametrize("name", DENSITY_NAMES)
def test_hessian_is_second_difference_of_J(name: str) -> None:
    """eq. hess_Kstar equals the classical d2J/dK2 (central difference of J in mpmath).

    For D4 this gives 25.91..., which is what the certified ball holds (see the report).
    """
    e = enclosures(name)
    with mpmath.workdps(FD_DPS):
        K, h = mpmath.mpf(e.k_star_mid), mpmath.mpf(FD_STEP)
        fd = (_mp_cost(name, K + h) - 2 * _mp_cost(name, K) + _mp_cost(name, K - h)) / h**2
        rel = abs(fd / _mid_mp(e.hessian) - 1)
    assert rel <= FD_REL_TOL, f"{name}: second difference {mpmath.nstr(fd, 12)} vs H {e.hessian_mid}"


@pytest.mark.parametrize("name", DENSITY_NAMES)
@given(K=st.floats(min_value=-1.9, max_value=-0.7))
def test_arb_matches_mpmath_away_from_root(name: str, K: float) -> None:
    """G, H, J agree with the inline mpmath route on the whole bracket (pole off the kink)."""
    if name == "D4" and abs(K + 1.0) < 1e-3:
        K = -1.0 - 1e-3  # keep the pole away from D4's kink, by construction
    dens = arb_density(name)
    with flint.ctx.workprec(200):
        Ka = arb(K)
        vals = (dens.grad(Ka), dens.hessian(Ka), dens.cost(Ka))
    with mpmath.workdps(PROPERTY_DPS):
        refs = _mp_objects(name, mpmath.mpf(K))
        for what, v, r in zip(("G", "H", "J"), vals, refs):
            scale = max(abs(r), mpmath.mpf(1))
            err = abs(_mid_mp(v) - r) / scale
            assert err <= PROPERTY_REL_TOL, f"{name} K={K!r} {what}: arb {v.str(20)} vs mpmath {r}"


# ----------------------------------------------------------------------------------------
# internal consistency of the D3 contour route
# ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("which", ("f", "g"))
def test_d3_contour_residue_matches_subtraction(which: str) -> None:
    """PV = int_gamma F/(b-s) - i pi F(s) (path below the pole) equals the subtracted form."""
    K = "-0.93"
    dens = arb_density("D3")
    with flint.ctx.workprec(200):
        sub = dens.pv_cauchy(which, -1 / arb(K))
    res = pv_contour_residue("D3", which, K)
    assert sub.overlaps(res) and float(sub.rad()) < 1e-50 and float(res.rad()) < 1e-50, (sub, res)
    # a wrong residue sign (+ i pi F(s)) would leave an imaginary part 2 pi F(s) != 0: ruled out
    # inside pv_contour_residue, which raises if the imaginary part does not contain 0.


def test_d3_log_branch_imaginary_part_is_minus_pi_cdf() -> None:
    """Im int_gamma rho [log(i(b-s)) - i pi/2] = -pi P(B < s): checks the branch bookkeeping."""
    dens = arb_density("D3")
    K = "-0.93"
    with flint.ctx.workprec(200):
        val = dens.log_moment_complex(-1 / arb(K))
    with mpmath.workdps(MP_DPS):
        sig, s = mpmath.mpf(3) / 10, -1 / mpmath.mpf(K)
        c = sig * mpmath.sqrt(2)
        cdf = (mpmath.erf((s - 1) / c) + mpmath.erf(mpmath.mpf(1) / 2 / c)) / (2 * mpmath.erf(mpmath.mpf(1) / 2 / c))
        gap = abs(_mid_mp(val.imag) + mpmath.pi * cdf)
    assert gap <= MP_ABS_TOL, (val, cdf)


# ----------------------------------------------------------------------------------------
# comparison with numerics, and that the comparison can fail
# ----------------------------------------------------------------------------------------
def _fake(name: str, rel_shift: float = 0.0, ulps: int = 0) -> SimpleNamespace:
    """float(midpoint) * (1 + rel_shift), then moved by ``ulps`` units in the last place."""
    e = enclosures(name)
    out = {}
    for q in QUANTITIES:
        x = float(getattr(e, q).mid()) * (1 + rel_shift)
        for _ in range(ulps):
            x = math.nextafter(x, math.inf)
        out[q] = x
    return SimpleNamespace(**out)


@pytest.mark.parametrize("name", DENSITY_NAMES)
def test_check_numerics_accepts_rounded_midpoint(name: str) -> None:
    results = check_numerics(name, numerics_result=_fake(name))
    assert all(r.passed and r.error <= 0.5 for r in results), results


@pytest.mark.parametrize("name", DENSITY_NAMES)
def test_check_numerics_detects_shift(name: str) -> None:
    results = check_numerics(name, numerics_result=_fake(name, rel_shift=SHIFT_REL))
    for r in results:
        assert not r.passed, f"{r.name}: shift {SHIFT_REL} not detected (error {r.error} ulp)"
        assert r.error > ULP_TOLERANCE


@pytest.mark.parametrize("name", DENSITY_NAMES)
def test_check_numerics_tolerance_edge(name: str) -> None:
    """3 ulp past the rounded midpoint passes, 6 ulp fails: the 4-ulp line is where it is."""
    assert all(r.passed for r in check_numerics(name, numerics_result=_fake(name, ulps=3)))
    assert not any(r.passed for r in check_numerics(name, numerics_result=_fake(name, ulps=6)))


def test_ball_distance_ulp() -> None:
    x = 0.75
    assert ball_distance_ulp(x, arb(x)) == 0.0
    assert ball_distance_ulp(x + 3 * math.ulp(x), arb(x)) == pytest.approx(3.0)
    assert ball_distance_ulp(math.nan, arb(x)) == math.inf




#: (density, quantity) pairs where numerics misses the 4-ulp demand; none since the
#: polynomial-exact principal-value path (the D4 Hessian was 6.4 ulp off before it)
_NUMERICS_KNOWN_MISSES: dict = {}


@pytest.mark.parametrize(
    ("name", "quantity"),
    [
        pytest.param(n, q, marks=pytest.mark.xfail(strict=True, reason=_NUMERICS_KNOWN_MISSES[(n, q)]))
        if (n, q) in _NUMERICS_KNOWN_MISSES
        else (n, q)
        for n in DENSITY_NAMES
        for q in QUANTITIES
    ],
)
def test_numerics_within_ulp_tolerance(name: str, quantity: str) -> None:
    (r,) = [r for r in check_numerics(name) if r.name == f"arb.{name}.{quantity}.numerics"]
    assert r.passed, f"{r.name}: {r.value!r} is {r.error:.2f} ulp from {r.reference} ({r.detail})"


def test_all_checks_names_fix_the_claim_ids() -> None:
    """verify builds claim ids checks.arb_enclosures.<__name__> and statements from docstrings."""
    assert [c.__name__ for c in ALL_CHECKS] == [f"arb_{n}" for n in DENSITY_NAMES]
    assert all(c.__doc__ is None for c in ALL_CHECKS)


def test_run_all_records() -> None:
    results = run_all()
    assert len(results) == len(DENSITY_NAMES) * (4 + 3)
    assert len({r.name for r in results}) == len(results)


# ----------------------------------------------------------------------------------------
# bad input
# ----------------------------------------------------------------------------------------
def test_unknown_name_raises() -> None:
    with pytest.raises(ValueError, match="name must be one of"):
        arb_density("D9")


def test_pole_outside_support_raises() -> None:
    with flint.ctx.workprec(200), pytest.raises(ValueError, match="K must satisfy"):
        arb_density("D1").grad(arb(-3))


def test_pole_on_d4_kink_raises() -> None:
    with flint.ctx.workprec(200), pytest.raises(ValueError, match="kink"):
        arb_density("D4").grad(arb(-1))
