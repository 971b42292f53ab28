"""The parity-shell quadrature against closed forms, and its error estimate (``error=True``).

Reference problems as data: each carries the integrand, the kernel, the support, the gains and
the exact value (a closed form evaluated in mpmath at REF_DPS digits from the same floats, or
mpmath.quad with the pole subtracted).  One helper, :func:`assert_quad`, checks both that the
value is accurate and that the true error lies below the reported estimate ("the true error is
below the reported error", as scipy's ``assert_quad`` does).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import mpmath
import numpy as np
import pytest

import numerics
from numerics.pole_quadrature import pole_integral

#: digits of the mpmath references (well beyond float64)
REF_DPS = 40
#: every problem below has an analytic integrand on each declared piece: the default rule must
#: reach this relative accuracy (a few ulp of the O(1) partial integrals)
VALUE_RTOL = 1e-13
#: the estimate must not be vacuous on the same problems: below this, relative to max(|I|, 1)
ESTIMATE_RTOL_MAX = 1e-12


@dataclass(frozen=True)
class Problem:
    """One reference problem: int f(b) k(1 + bK) db on [lo, hi] for each gain, with its exact value."""

    name: str
    f: Callable[[np.ndarray], np.ndarray]
    kernel: str
    lo: float
    hi: float
    gains: tuple[float, ...]
    exact: Callable[[mpmath.mpf], mpmath.mpf]  # K (an exact float) -> the integral
    eps: float = 0.0
    kinks: tuple[float, ...] = ()
    endpoint_singular: tuple[bool, bool] = (False, False)
    poly_degree: int | None = None
    source: str = ""


def _antiderivative_difference(F: Callable[[mpmath.mpf, mpmath.mpf], mpmath.mpf], lo: float, hi: float):
    """K -> F(hi, K) - F(lo, K), F an antiderivative in b."""
    return lambda K: F(mpmath.mpf(hi), K) - F(mpmath.mpf(lo), K)


def _pv_by_subtraction(g: Callable[[mpmath.mpf], mpmath.mpf], lo: float, hi: float, breaks: tuple[float, ...] = ()):
    """K -> PV int g(b)/(1 + bK) db = (1/K)[int (g(b) - g(b_s))/(b - b_s) db + g(b_s) log((hi - b_s)/(b_s - lo))]."""

    def exact(K: mpmath.mpf) -> mpmath.mpf:
        bs = -1 / K
        a, c = mpmath.mpf(lo), mpmath.mpf(hi)
        pts = sorted({a, c, bs, *[mpmath.mpf(x) for x in breaks]})
        smooth = mpmath.quad(lambda b: (g(b) - g(bs)) / (b - bs), pts)
        return (smooth + g(bs) * mpmath.log((c - bs) / (bs - a))) / K

    return exact


def _mp_quad(g: Callable[[mpmath.mpf], mpmath.mpf], kern: Callable[[mpmath.mpf], mpmath.mpf], lo: float, hi: float,
             breaks: tuple[float, ...] = ()):
    """K -> int g(b) kern(1 + bK) db by tanh-sinh, split at the breaks (pole outside [lo, hi])."""
    return lambda K: mpmath.quad(lambda b: g(b) * kern(1 + b * K), sorted({mpmath.mpf(lo), mpmath.mpf(hi), *map(mpmath.mpf, breaks)}))


def _beta_pdf_mp(a: float, b: float, lo: float, hi: float) -> Callable[[mpmath.mpf], mpmath.mpf]:
    L = mpmath.mpf(hi) - mpmath.mpf(lo)
    c = 1 / (L * mpmath.beta(a, b))
    return lambda x: c * ((x - lo) / L) ** (a - 1) * (1 - (x - lo) / L) ** (b - 1)


def _tent_mp(x: mpmath.mpf) -> mpmath.mpf:
    return 2 - 4 * abs(x - 1)  # D4: triangular on [0.5, 1.5], apex 1


def _one(b: np.ndarray) -> np.ndarray:
    return np.ones_like(b)


_D4 = numerics.paper_density("D4")
_B = numerics.beta(2.5, 1.5, 0.5, 1.5)
_beta_mp = _beta_pdf_mp(2.5, 1.5, 0.5, 1.5)
_EPS = 1e-3

PROBLEMS = [
    Problem("pv, f = 1, pole inside (fast path)", _one, "pv", 0.5, 1.5, (-1.0 / 0.6, -1.0 / 0.8, -1.0 / 1.4999),
            _antiderivative_difference(lambda b, K: mpmath.log(abs(1 + b * K)) / K, 0.5, 1.5), poly_degree=0,
            source="PV int db/(1 + bK) = log|v(hi)/v(lo)|/K"),
    Problem("pv, f = b, pole inside, no polynomial shortcut", lambda b: b, "pv", 0.5, 1.5, (-1.0 / 0.55, -1.0 / 1.3),
            _antiderivative_difference(lambda b, K: (b - mpmath.log(abs(1 + b * K)) / K) / K, 0.5, 1.5),
            source="b/(1 + bK) = (1 - 1/v)/K"),
    Problem("pv, f = 1, pole near outside", _one, "pv", 0.5, 1.5, (-1.0 / 0.45, -1.0 / 1.7),
            _antiderivative_difference(lambda b, K: mpmath.log(abs(1 + b * K)) / K, 0.5, 1.5), source="closed form"),
    Problem("pv, f = 1, pole far outside", _one, "pv", 0.5, 1.5, (-0.1, 2.0),
            _antiderivative_difference(lambda b, K: mpmath.log(abs(1 + b * K)) / K, 0.5, 1.5), source="closed form"),
    Problem("log, f = 1, pole inside", _one, "log", 0.5, 1.5, (-1.0 / 0.7, -1.0 / 1.2),
            _antiderivative_difference(lambda b, K: ((1 + b * K) * mpmath.log(abs(1 + b * K)) - (1 + b * K)) / K, 0.5, 1.5),
            source="int log|v| db = (v log|v| - v)/K"),
    Problem("log, f = 1, pole on the endpoint b_min", _one, "log", 0.5, 1.5, (-2.0,),
            lambda K: ((1 + mpmath.mpf(1.5) * K) * mpmath.log(abs(1 + mpmath.mpf(1.5) * K)) - (1 + mpmath.mpf(1.5) * K)) / K,
            source="(v log|v| - v)/K with v(b_min) = 0"),
    Problem("reg, f = 1, eps = 1e-3, pole inside", _one, "reg", 0.5, 1.5, (-1.0 / 0.9, -1.0 / 1.35),
            _antiderivative_difference(lambda b, K: mpmath.log((1 + b * K) ** 2 + _EPS**2) / (2 * K), 0.5, 1.5), eps=_EPS,
            source="int v/(v^2 + eps^2) db = log(v^2 + eps^2)/(2K)"),
    Problem("reglog, f = 1, eps = 1e-3, pole inside", _one, "reglog", 0.5, 1.5, (-1.0 / 0.9,),
            _antiderivative_difference(
                lambda b, K: ((1 + b * K) * mpmath.log((1 + b * K) ** 2 + _EPS**2) / 2 - (1 + b * K) + _EPS * mpmath.atan((1 + b * K) / _EPS)) / K,
                0.5, 1.5), eps=_EPS, source="int log(v^2 + eps^2)/2 dv = v log(v^2 + eps^2)/2 - v + eps atan(v/eps)"),
    Problem("raw, f = 1, eps = 1e-3, pole inside", _one, "raw", 0.5, 1.5, (-1.0 / 1.1,),
            _antiderivative_difference(lambda b, K: (1 + b * K) / ((1 + b * K) ** 2 + _EPS**2) / K, 0.5, 1.5), eps=_EPS,
            source="d/dv v/(v^2 + eps^2) = (eps^2 - v^2)/(v^2 + eps^2)^2"),
    Problem("pv, D4 (kink at 1), pole inside", _D4.pdf_inside, "pv", 0.5, 1.5, (-1.0 / 0.7, -1.0 / 1.25),
            _pv_by_subtraction(_tent_mp, 0.5, 1.5, (1.0,)), kinks=(1.0,), poly_degree=1,
            source="mpmath.quad with the pole subtracted, split at the kink"),
    Problem("pv, Beta(2.5, 1.5) (endpoint singular), pole inside", _B.pdf_inside, "pv", 0.5, 1.5, (-1.0 / 0.8, -1.0 / 1.3),
            _pv_by_subtraction(_beta_mp, 0.5, 1.5), endpoint_singular=(True, True),
            source="mpmath.quad (tanh-sinh handles the endpoint powers) with the pole subtracted"),
    Problem("pv, Beta(2.5, 1.5), pole near outside", _B.pdf_inside, "pv", 0.5, 1.5, (-1.0 / 0.45, -1.0 / 1.6),
            _mp_quad(_beta_mp, lambda v: 1 / v, 0.5, 1.5), endpoint_singular=(True, True), source="mpmath.quad"),
]


def assert_quad(problem: Problem) -> None:
    """Value within VALUE_RTOL of the reference, and |true error| <= the reported estimate (all gains)."""
    K = np.array(problem.gains)
    value, err = pole_integral(problem.f, K, problem.lo, problem.hi, problem.kinks, problem.kernel, problem.eps,
                               problem.endpoint_singular, math.inf, problem.poly_degree, error=True)
    with mpmath.workdps(REF_DPS):
        exact = np.array([float(problem.exact(mpmath.mpf(k))) for k in problem.gains])
    true_err = np.abs(value - exact)
    scale = np.maximum(np.abs(exact), 1.0)
    bad = [(k, v, x, t, e) for k, v, x, t, e in zip(problem.gains, value, exact, true_err, err)
           if not (t <= e and t <= VALUE_RTOL * max(abs(x), 1.0))]
    assert not bad, "; ".join(
        f"{problem.name} at K = {k!r}: value {v!r}, exact {x!r}, true error {t:.3g}, estimate {e:.3g}" for k, v, x, t, e in bad
    )
    loose = err > ESTIMATE_RTOL_MAX * scale
    assert not np.any(loose), f"{problem.name}: estimate {err[loose]} not below {ESTIMATE_RTOL_MAX:g} at K = {K[loose]}"


@pytest.mark.parametrize("problem", PROBLEMS, ids=lambda p: p.name)
def test_value_and_error_estimate(problem: Problem) -> None:
    assert_quad(problem)


@pytest.mark.parametrize("problem", PROBLEMS, ids=lambda p: p.name)
def test_error_option_leaves_value_bit_identical(problem: Problem) -> None:
    K = np.array(problem.gains)
    args = (problem.f, K, problem.lo, problem.hi, problem.kinks, problem.kernel, problem.eps, problem.endpoint_singular,
            math.inf, problem.poly_degree)
    plain = pole_integral(*args)
    value, _ = pole_integral(*args, error=True)
    assert plain.tobytes() == value.tobytes()


def test_undeclared_kink_is_flagged_by_the_estimate() -> None:
    """A kink the rule does not know of: algebraic convergence, and an estimate of the error's size."""
    tent = lambda b: 1.0 - np.abs(b - 1.7)  # noqa: E731
    K = np.array([-0.1])
    with mpmath.workdps(REF_DPS):
        exact = float(mpmath.quad(lambda b: (1 - abs(b - mpmath.mpf(1.7))) / (1 + b * mpmath.mpf(-0.1)), [1, mpmath.mpf(1.7), 3]))
    value, err = pole_integral(tent, K, 1.0, 3.0, (), "pv", error=True)
    true_err = abs(value[0] - exact)
    # both rules converge like h^2 at the kink: the estimate is of the error's order (here 0.8x),
    # not above it; what matters is that it is far above the 1e-14 of a smooth integrand
    assert 0.25 * true_err < err[0] < 4.0 * true_err, (true_err, err[0])
    value, err = pole_integral(tent, K, 1.0, 3.0, (1.7,), "pv", error=True)
    assert abs(value[0] - exact) <= err[0] < ESTIMATE_RTOL_MAX


def test_unknown_kernel_is_rejected() -> None:
    with pytest.raises(ValueError, match=r"kernel must be one of \[.*'pv'.*\], got 'cauchy'"):
        pole_integral(_one, np.array([-1.0]), 0.5, 1.5, (), "cauchy")  # type: ignore[arg-type]
