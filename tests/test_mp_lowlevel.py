"""The reference's pdf and quadrature integrands in mpmath's low-level arithmetic
(:mod:`proofs_checks.references.mp.lowlevel`) against their formulas in mpf arithmetic, digit for digit."""

from __future__ import annotations

import random

import mpmath
from mpmath import mpf

from proofs_checks.references import mp as mpr
from proofs_checks.references.mp.cost import cost_eps_integrand, cost_integrand
from proofs_checks.references.mp.densities import mp_density_from_spec
from proofs_checks.references.mp.gradient import b_rho, grad_eps_integrand
from proofs_checks.references.mp.hessian import hess_raw_integrand
from proofs_checks.references.mp.variance import psi_square_integrand


def test_low_level_pdf_and_integrands_digit_for_digit():
    """The pdf and the quadrature integrands in mpmath's low-level arithmetic
    (:mod:`proofs_checks.references.mp.lowlevel`) give the digits of their formulas in mpf arithmetic, at
    random points inside the support, at its ends, at the kinks and outside it, at three precisions: an
    operation or an order of operations changed would differ in the last bits at some of these points."""
    cases = [("uniform", (), "0.5", "1.5"), ("beta", (2, 2), "0.5", "1.5"), ("beta", ("3.5", "1.5"), "0.4", "1.2"),
             ("beta", (1, 3), "0.5", "2"), ("truncnorm", (1, "0.3"), "0.5", "1.5"), ("triangular", ("0.8",), "0.5", "1.5"),
             ("triangular", ("1.5",), "0.5", "1.5"), ("triangular", ("0.5",), "0.5", "1.5")]
    rng = random.Random(20261215)
    checked = 0
    for fam, params, lo_, hi_ in cases:
        d = mp_density_from_spec(fam, params, lo_, hi_)
        for dps in (15, 31, 57):
            with mpmath.workdps(dps):
                lo, hi = d.lo, d.hi
                xs = [lo, hi, lo - mpf(1) / 10, hi + mpf(1) / 10, *d.kinks] + [lo + (hi - lo) * mpf(rng.random()) for _ in range(40)]
                k, e2 = -1 / (lo + (hi - lo) * mpf(rng.random())), mpf(rng.choice(["1e-3", "0.2", "1e-9"])) ** 2
                p = d._pdf_formula

                def v(b):
                    return 1 + b * k

                pairs = {
                    "b rho": (b_rho(d), lambda b: b * p(b)),
                    "grad_eps": (grad_eps_integrand(d, k, e2), lambda b: p(b) * b * v(b) / (v(b) * v(b) + e2)),
                    "cost": (cost_integrand(d, k), lambda b: p(b) * mpmath.log(abs(v(b)))),
                    "cost_eps": (cost_eps_integrand(d, k, e2), lambda b: p(b) * mpmath.log(v(b) ** 2 + e2) / 2),
                    "hess_raw": (hess_raw_integrand(d, k, e2), lambda b: p(b) * b * b * (e2 - v(b) ** 2) / (v(b) ** 2 + e2) ** 2),
                    "psi^2": (psi_square_integrand(d, k, e2), lambda b: p(b) * (b * v(b) / (v(b) * v(b) + e2)) ** 2),
                }
                for x in xs:
                    assert d.pdf(x) == p(x), (fam, params, dps, x)
                    for name, (fast, plain) in pairs.items():
                        assert fast(x) == plain(x), (name, fam, params, dps, x)
                        checked += 1
    assert checked == len(cases) * 3 * 6 * 44 + 3 * 6  # and the interior kink of ("triangular", 0.8), at 3 precisions


def test_pdf_of_a_non_mpf_point_is_the_formula():
    """A float or an int point goes through the mpf formula (the low-level path takes an mpf only)."""
    d = mpr.mp_density("D2")
    with mpmath.workdps(25):
        assert d.pdf(1) == d.pdf(mpf(1)) == mpf(3) / 2 and d.pdf(0.75) == d.pdf(mpf(0.75)) and d.pdf(2) == 0


def test_the_quadrature_rule_gives_mpmaths_digits():
    """``quadrature.quad`` (the rule with low-level node map and step sum) against ``mpmath.quad`` itself: the same
    digits on fresh and repeated finite intervals, with an integrand that returns ints (mpmath's fdot path) and on an
    infinite interval (mpmath's own node map)."""
    from proofs_checks.references.mp.quadrature import quad

    d = mpr.mp_density("D3")
    cases = [
        (lambda b: d.pdf(b) * mpmath.log(b), ["0.5", "0.8", "1.5"]),
        (lambda b: d.pdf(b) * mpmath.log(b), ["0.5", "0.8", "1.5"]),  # the same pieces again: mpmath's cached nodes
        (lambda b: 1 if b < mpf("0.7") else b * b, ["0.5", "0.7", "1.1"]),  # ints for part of the nodes
        (lambda b: mpmath.exp(-b * b), ["0", "+inf"]),
    ]
    for dps in (20, 45):
        with mpmath.workdps(dps):
            for f, pts in cases:
                p = [mpf(x) for x in pts]
                assert quad(f, p) == mpmath.quad(f, p), (dps, pts)
