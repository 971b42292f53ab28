"""The proofs_checks modules behind the coverage claims: each can fail on a wrong input."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
import sympy

from proofs_checks import closed_loop as pcl
from proofs_checks import kernels as pk
from proofs_checks import preliminary as ppre
from proofs_checks.references import mp as mpr

BIWEIGHT = [sympy.Rational(15, 16), 0, -sympy.Rational(15, 8), 0, sympy.Rational(15, 16)]


def test_exact_states_and_recovery_roundtrip():
    gains = list(np.random.default_rng(0).uniform(0.5, 1.5, 30))
    xs = pcl.exact_states(gains, 1.3, -0.9)
    assert [float(b) for b in pcl.exact_recovery(xs, 1.3, -0.9)] == gains
    # a wrong gain is recovered as itself, not as the true one: the check can fail
    assert pcl.exact_recovery(xs, 1.3, -0.8)[0] != Fraction(gains[0])


def test_closed_loop_validation():
    with pytest.raises(ValueError, match="a must satisfy"):
        pcl.exact_states([1.0], 0.5, -1.0)
    with pytest.raises(ValueError, match="K must be nonzero"):
        pcl.exact_states([1.0], 1.0, 0.0)


def test_mp_log_states_matches_exact():
    gains = [0.7, 1.2, 0.9]
    xs = pcl.exact_states(gains, 1.3, -1.0)
    logs = pcl.mp_log_states(gains, 1.3, -1.0)
    assert abs(float(logs[-1]) - float(np.log(abs(float(xs[-1]))))) < 1e-14


def test_kernel_moments_detect_a_wrong_order():
    assert pk.order_of(BIWEIGHT) == 2
    uniform_on_pm1 = [sympy.Rational(1, 2)]  # order 2 too, but not C^1 at +-1
    assert pk.order_of(uniform_on_pm1) == 2
    assert pk.c1_defects(uniform_on_pm1)[:2] == [sympy.Rational(1, 2), sympy.Rational(1, 2)]


def test_hessian_j1_agrees_with_a_difference_of_the_gradient():
    d2 = mpr.mp_density("D2")
    h = float(ppre.hessian_j1(d2, -1.0, dps=15))
    g = lambda k: float(mpr.grad_eps(d2, k, 1, dps=15))
    assert abs(h - (g(-1.0 + 1e-4) - g(-1.0 - 1e-4)) / 2e-4) < 1e-6


def test_argmin_j1_is_a_stationary_point():
    d1 = mpr.mp_density("D1")
    k = ppre.argmin_j1(d1, -0.9, dps=15)
    assert abs(float(mpr.grad_eps(d1, k, 1, dps=15))) < 1e-12
