"""Fast closed-form tests of numerics/objective.py and numerics/optimum.py (issue 17: survivors).

Every expected value is a closed form, an exact float identity, proofs_checks' mpmath reference or
a documented boundary case, never the output of the code under test.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest

import numerics
import numerics.optimum as optimum
from numerics.optimum import _damped_step, _nearest_float_root, newton_pv

D1 = numerics.paper_density("D1")  # uniform on [0.5, 1.5]: stationary gains (-2, -2/3)


# ----------------------------------------------------------------------------- objective
def test_b_sing_is_minus_one_over_k() -> None:
    assert numerics.b_sing(2.0) == -0.5
    assert numerics.b_sing(-4.0) == 0.25
    assert np.array_equal(numerics.b_sing(np.array([1.0, -0.5])), np.array([-1.0, 2.0]))


def test_pole_position_codes() -> None:
    """-1 left of the support, 0 inside, +1 right, 2 on an endpoint, 3 on a kink (exact poles)."""
    u = numerics.uniform(0.5, 2.0)
    K = np.array([-4.0, -1.0, -2.0, -0.5, -0.25])  # poles 0.25, 1, 0.5, 2, 4
    assert numerics.pole_position(u, K).tolist() == [-1, 0, 2, 2, 1]
    d4 = numerics.paper_density("D4")  # kink at b = 1
    assert numerics.pole_position(d4, np.array([-1.0, -1.0 / 1.2, -0.5])).tolist() == [3, 0, 1]


@pytest.mark.parametrize("a, b", [(1, 2), (2, 1), (3, 2), (2, 2)])
def test_integer_beta_fast_path_against_the_mpmath_reference(a: int, b: int) -> None:
    """The factored closures of b rho and 2 b rho + b^2 rho' for integer-shape Beta (including the
    a = 1 and b = 1 edges, where rho' has a single term): J, J', J'' against proofs_checks' mpmath
    reference, poles inside, near and far outside."""
    from proofs_checks.references import mp as mpr

    d, r = numerics.beta(a, b, 0.5, 1.5), mpr.beta(a, b, 0.5, 1.5)
    for K in (-1.0, -1.0 / 1.3, -0.3):
        for ours, ref in ((numerics.grad(d, K), mpr.grad(r, K, dps=20)), (numerics.hessian(d, K), mpr.hessian(r, K, dps=20)),
                          (numerics.cost(d, K), mpr.cost(r, K, dps=20))):
            assert abs(float(ours) - float(ref)) <= 1e-12 * max(abs(float(ref)), 1.0), (a, b, K, ours, ref)


# ----------------------------------------------------------------------------- optimum
def test_damped_step_halves_until_the_pole_is_inside() -> None:
    """k - step, the step halved until inside (lo_k, hi_k): 10 -> 5 -> 2.5 -> 1.25 -> 0.625."""
    assert _damped_step(0.0, 10.0, -1.0, 1.0) == -0.625
    assert _damped_step(0.0, -10.0, -1.0, 1.0) == 0.625
    assert _damped_step(0.0, 0.5, -1.0, 1.0) == -0.5  # already inside: no halving
    # at most 60 halvings: 1.5 * 2^60 halved 60 times is 1.5, still outside, and returned as is
    assert _damped_step(0.0, 1.5 * 2.0**60, -1.0, 1.0) == -1.5
    assert _damped_step(0.0, 1.5 * 2.0**59, -1.0, 1.0) == -0.75  # 60 halvings land inside


def test_newton_keep_inside_halves_a_step_that_leaves_the_support() -> None:
    """g(K) = K + 1, H = 1/8: the raw step from K = -1.5 is -4 (pole outside); halved 3 times it is
    -0.5 and lands on the root K = -1 of g; the guard-free iteration jumps to K = 2.5."""
    g = lambda k: k + 1.0  # noqa: E731
    H = lambda k: 0.125  # noqa: E731
    res = newton_pv(D1, -1.5, grad_fn=g, hess_fn=H, max_iter=1)
    assert res.iterates == (-1.5, -1.0)
    raw = newton_pv(D1, -1.5, grad_fn=g, hess_fn=H, max_iter=1, keep_inside=False)
    assert raw.iterates == (-1.5, 2.5)


@pytest.mark.parametrize("g0, converged", [(2.0**-10 * 1000.0, True), (1.2, False)])
def test_newton_step_below_rounding_converged_within_1000_tol(g0: float, converged: bool) -> None:
    """From K = -3 (outside the stationary interval) a step pointing away can never land inside:
    the halved step vanishes below rounding, and 'converged' means |g| <= 1000 tol (boundary exact)."""
    tol = 2.0**-10
    res = newton_pv(D1, -3.0, tol=tol, grad_fn=lambda k: g0, hess_fn=lambda k: 1.0)
    assert res.message == "step below rounding"
    assert res.converged is converged
    assert res.iterates == (-3.0,)
    assert res.residuals == (g0,)


def test_newton_residuals_pair_with_iterates() -> None:
    """One residual per iterate, whether the run stops by max_iter or by a break."""
    g = lambda k: k + 1.0  # noqa: E731
    H = lambda k: 2.0  # noqa: E731  (half steps: never exactly on the root)
    res = newton_pv(D1, -1.5, grad_fn=g, hess_fn=H, max_iter=3)
    assert res.iterates == (-1.5, -1.25, -1.125, -1.0625)
    assert res.residuals == (0.5, 0.25, 0.125, 0.0625)
    assert res.message == "max_iter reached" and not res.converged


def test_nearest_float_root_falls_back_to_k(monkeypatch: pytest.MonkeyPatch) -> None:
    """The least-squares root of the gradient on the 17 float neighbours of k; k itself when the
    slope is not positive or the root lies beyond the neighbours (8 floats each side: the docstring's
    "17 values")."""
    k = -1.25
    ulp = float(np.spacing(1.25))
    monkeypatch.setattr(optimum, "grad", lambda rho, Ks: np.full(np.shape(Ks), 1.0))  # slope 0
    assert _nearest_float_root(D1, k) == k
    monkeypatch.setattr(optimum, "grad", lambda rho, Ks: -(Ks - k))  # slope -1 (a maximum of J), root at k
    assert _nearest_float_root(D1, k) == k
    monkeypatch.setattr(optimum, "grad", lambda rho, Ks: -(Ks - k) + 2.0 * ulp)  # slope -1, root 2 ulp away: ignored
    assert _nearest_float_root(D1, k) == k
    monkeypatch.setattr(optimum, "grad", lambda rho, Ks: (Ks - k) - 1.0)  # root one unit away
    assert _nearest_float_root(D1, k) == k
    monkeypatch.setattr(optimum, "grad", lambda rho, Ks: (Ks - k) - 3.0 * ulp)  # root 3 ulp above k
    assert _nearest_float_root(D1, k) == k + 3.0 * ulp
    monkeypatch.setattr(optimum, "grad", lambda rho, Ks: (Ks - k) - 8.0 * ulp)  # on the last neighbour
    assert _nearest_float_root(D1, k) == k + 8.0 * ulp
    monkeypatch.setattr(optimum, "grad", lambda rho, Ks: (Ks - k) - 8.5 * ulp)  # beyond the neighbours
    assert _nearest_float_root(D1, k) == k
    # noise of 34 ulp on the last neighbour only: with x = -8..8 (ulp) the line has intercept
    # -3 + 34/17 = -1 and slope 1 + 8 * 34/408 = 5/3 (sum x^2 = 408), root 0.6 ulp -> the float k + 1 ulp
    monkeypatch.setattr(optimum, "grad", lambda rho, Ks: (Ks - k) - 3.0 * ulp + 34.0 * ulp * (Ks == k + 8.0 * ulp))
    assert _nearest_float_root(D1, k) == k + ulp
    # noise 40 ulp: intercept -3 + 40/17, slope 1 + 320/408, root 0.363 ulp -> k itself
    monkeypatch.setattr(optimum, "grad", lambda rho, Ks: (Ks - k) - 3.0 * ulp + 40.0 * ulp * (Ks == k + 8.0 * ulp))
    assert _nearest_float_root(D1, k) == k


@pytest.mark.parametrize("g0, converged", [(1e-15, True), (1.2e-15, False)])
def test_newton_default_tolerance_is_1e_15_absolute(g0: float, converged: bool) -> None:
    """The default tol = 1e-15 (signature): a residual of exactly 1e-15 has converged, 1.2e-15 not
    (there the infinite Hessian stops the run)."""
    res = newton_pv(D1, -1.0, grad_fn=lambda k: g0, hess_fn=lambda k: math.inf)
    assert res.converged is converged
    assert res.message == ("residual below tol" if converged else "Hessian zero or not finite")


def test_newton_default_max_iter_is_50() -> None:
    """g = K + 1, H = 4: the error shrinks by 3/4 per step, far from 1e-15 after the default 50 steps."""
    res = newton_pv(D1, -1.5, grad_fn=lambda k: k + 1.0, hess_fn=lambda k: 4.0)
    assert res.message == "max_iter reached"
    assert len(res.iterates) == 51 and len(res.residuals) == 51
    assert abs(res.iterates[-1] + 1.0 + 0.5 * 0.75**50) < 1e-15


def test_newton_input_ranges() -> None:
    """max_iter >= 1 (1 is valid: one step), tol > 0; a bad value is a ValueError naming it."""
    assert len(newton_pv(D1, -1.5, grad_fn=lambda k: k + 1.0, hess_fn=lambda k: 2.0, max_iter=1).iterates) == 2
    with pytest.raises(ValueError, match="max_iter"):
        newton_pv(D1, -1.5, max_iter=0)
    with pytest.raises(ValueError, match="tol"):
        newton_pv(D1, -1.5, tol=0.0)


def test_newton_stops_at_a_step_of_four_ulp() -> None:
    """A Newton step of at most 4 ulp of K is at the rounding floor: converged, no new iterate
    (exactly 4 ulp stops; 5 ulp is taken)."""
    ulp = float(np.spacing(1.25))
    res = newton_pv(D1, -1.25, tol=1e-20, grad_fn=lambda k: 4.0 * ulp, hess_fn=lambda k: 1.0)
    assert (res.converged, res.message, res.iterates) == (True, "step at rounding level", (-1.25,))
    res = newton_pv(D1, -1.25, tol=1e-20, max_iter=1, grad_fn=lambda k: 5.0 * ulp, hess_fn=lambda k: 1.0)
    assert res.iterates == (-1.25, -1.25 - 5.0 * ulp) and res.message == "max_iter reached"


def test_k_star_of_a_uniform_density_away_from_one() -> None:
    """Uniform on [2, 3]: the PV condition (1/L) PV int b/(1 + bK) db = 0 reads K = log|(1 + 3K)/(1 + 2K)|
    (closed form of the integral), solved by mpmath with the pole inside (2, 3)."""
    rho = numerics.uniform(2.0, 3.0)
    res = numerics.k_star(rho)
    with mpmath.workdps(30):
        ref = mpmath.findroot(lambda k: k - mpmath.log(abs((1 + 3 * k) / (1 + 2 * k))), (-0.4, -0.35), solver="anderson")
    assert 2.0 < res.b_sing < 3.0 and res.hessian > 0
    assert abs(res.k_star - float(ref)) <= 4e-15 * abs(float(ref))
