"""The closed-form principal value for polynomial pieces (numerics.pole_quadrature.pv_poly) against
the parity-shell quadrature it replaces on the default rule and against mpmath."""

from __future__ import annotations

import numpy as np
import pytest

import numerics
from numerics.pole_quadrature import integral
from numerics.pole_quadrature.pv_poly import MAX_DEGREE, pv_inside_poly
from proofs_checks.references import mp as mpr


def _poles(rho, n=400):
    rng = np.random.default_rng(np.random.SeedSequence(14))
    L = rho.hi - rho.lo
    near = np.geomspace(1e-12, 1e-2, 20) * L
    p = np.concatenate([rng.uniform(rho.lo, rho.hi, n), rho.lo + near, rho.hi - near, [c + d for c in rho.kinks for d in (-1e-9, 1e-9)]])
    return p[(p > rho.lo) & (p < rho.hi)]


def _quadrature(fn, rho, K, monkeypatch):
    with monkeypatch.context() as m:
        m.setattr(integral, "MAX_DEGREE", -1)  # force the parity-shell quadrature
        return fn(rho, K)


@pytest.mark.parametrize("name", ["D1", "D2", "D4", "SM5"])
@pytest.mark.parametrize("which", ["grad", "hessian"])
def test_closed_form_matches_quadrature(name, which, monkeypatch):
    rho = numerics.paper_density(name)
    K = -1.0 / _poles(rho)
    fn = getattr(numerics, which)
    closed, quad = fn(rho, K), _quadrature(fn, rho, K, monkeypatch)
    assert np.max(np.abs(closed - quad) / np.maximum(1.0, np.abs(quad))) < 5e-14


@pytest.mark.parametrize("name", ["D2", "D4"])
def test_closed_form_against_mpmath(name):
    rho, md = numerics.paper_density(name), mpr.mp_density(name)
    poles = np.array([0.5 + 1e-9, 0.77, 1.0 + 1e-7, 1.23, 1.5 - 1e-11])
    g = numerics.grad(rho, -1.0 / poles)
    ref = np.array([float(mpr.grad(md, float(k), dps=30)) for k in -1.0 / poles])
    assert np.max(np.abs(g - ref) / np.maximum(1.0, np.abs(ref))) < 2e-14


def test_pole_on_a_kink_and_bad_degree():
    tri = lambda b: np.where(b < 1.0, 4.0 * (b - 0.5), 4.0 * (1.5 - b)) * b   # b rho of D4: continuous, kink at 1
    v = pv_inside_poly(tri, np.array([-1.0]), 0.5, 1.5, (1.0,), 2)
    assert np.isfinite(v[0])
    near = pv_inside_poly(tri, np.array([-1.0 / (1.0 + 1e-10)]), 0.5, 1.5, (1.0,), 2)
    assert abs(v[0] - near[0]) < 1e-7  # continuous in the pole, like |d| log|d| (d = 1e-10: ~2e-8)
    with pytest.raises(ValueError, match="deg"):
        pv_inside_poly(tri, np.array([-1.0]), 0.5, 1.5, (1.0,), MAX_DEGREE + 1)


def test_a_wrong_coefficient_is_caught(monkeypatch):
    """The comparison above can fail: perturbing f by 1e-12 on one piece moves the value past 5e-14."""
    K = np.array([-1.0 / 0.8])
    f = lambda b: b * 1.0
    a = pv_inside_poly(f, K, 0.5, 1.5, (), 1)
    b = pv_inside_poly(lambda x: f(x) + 1e-12, K, 0.5, 1.5, (), 1)
    assert abs(a[0] - b[0]) > 5e-14
