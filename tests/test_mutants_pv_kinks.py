"""The eps = 0 principal value of f/(1 + bK) for an f with a kink, by the generic fast path
(numerics.pole_quadrature.pv_fast, reached through pole_integral with no polynomial degree given --
the path of a user's density with kinks, numerics.from_callable) against an mpmath reference, pole
by pole, with the kink on either side of the pole, inside the paired shell or beyond it, and exactly
at the pole.  (For the paper's triangular laws numerics.grad takes the closed-form polynomial path.)

Reference (mpmath, 30 digits): with f(b) = b rho(b) and b_s = -1/K,
PV int f/(1 + bK) db = (1/K) [int (f(b) - f(b_s))/(b - b_s) db + f(b_s) log((b_max - b_s)/(b_s - b_min))],
a bounded integrand, split at b_s and at the kink.  Also: a vector of gains gives, row by row, the
same values, to the same accuracy, as one gain at a time (rows take different slot rules in one call).
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

import numerics
from numerics import triangular
from numerics.pole_quadrature import pole_integral

#: the PV gradient's accuracy target (issue 14: agreement with QUADPACK's cauchy weight <= 1e-13)
TOL = 1e-13
LAWS = [(0.5, 1.0, 2.0), (0.5, 1.2, 1.5), (0.5, 0.6, 1.5), (0.5, 0.8, 1.5)]


def _reference(lo: float, apex: float, hi: float, K: float) -> float:
    with mpmath.workdps(30):
        lo_, ap, hi_, k = (mpmath.mpf(x) for x in (lo, apex, hi, K))
        L = hi_ - lo_

        def f(b):
            rho = 2 * (b - lo_) / (L * (ap - lo_)) if b <= ap else 2 * (hi_ - b) / (L * (hi_ - ap))
            return b * rho

        bs = -1 / k
        fs = f(bs)
        g = lambda b: (f(b) - fs) / (b - bs) if b != bs else mpmath.mpf(0)  # noqa: E731 (a node on b_s: weight ~0)
        val = mpmath.quad(g, sorted({lo_, ap, bs, hi_})) + fs * mpmath.log((hi_ - bs) / (bs - lo_))
        return float(val / k)


@pytest.mark.parametrize("law", LAWS, ids=[f"tri{a}" for _, a, _ in LAWS])
def test_pv_gradient_with_a_kink_against_mpmath(law) -> None:
    lo, apex, hi = law
    rho = triangular(lo, apex, hi)
    K = np.append(-1.0 / np.linspace(lo + 0.02, hi - 0.02, 37), -1.0 / apex)  # the last pole on the kink
    f = lambda b: b * rho.pdf_inside(b)  # noqa: E731 -- f = b rho(b): piecewise linear x b, no degree given
    got = pole_integral(f, K, lo, hi, (apex,), "pv")
    ref = np.array([_reference(lo, apex, hi, k) for k in K])
    assert np.max(np.abs(got - ref) / np.maximum(1.0, np.abs(ref))) <= TOL
    one = np.array([float(pole_integral(f, np.array([k]), lo, hi, (apex,), "pv")[0]) for k in K])
    assert np.max(np.abs(one - ref) / np.maximum(1.0, np.abs(ref))) <= TOL  # one gain at a time: each row its own rule
    assert np.max(np.abs(np.asarray(numerics.grad(rho, K)) - ref) / np.maximum(1.0, np.abs(ref))) <= TOL  # the closed form too
