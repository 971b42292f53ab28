"""Properties of J, J_eps, the PV gradient and the finite-part Hessian (sections 2-3).

These are consistency properties between numerics' own functions (difference quotients,
the J <= J_eps inequality, Theorem 3.3's decomposition); the accuracy against an
independent mpmath reference is tests/test_accuracy.py.
"""

import numpy as np
import pytest
from hypothesis import given, strategies as st

import numerics
from strategies import channels, inside_gains, outside_gains

#: one-sided quotient (J(K+h) - J(K))/h, Richardson-extrapolated: O(h^2) = 1e-8 at h = 1e-4,
#: scaled by the size of J'' and J''' (large near an endpoint)
DQ_RTOL = 1e-6
#: central quotient of grad with h = 1e-5: truncation h^2 J''''/6 plus rounding 1e-16 |J'|/h
HESS_DQ_RTOL = 1e-5


def one_sided(rho, K, h):
    d1 = (numerics.cost(rho, K + h) - numerics.cost(rho, K)) / h
    d2 = (numerics.cost(rho, K + h / 2) - numerics.cost(rho, K)) / (h / 2)
    return 2 * d2 - d1


@given(st.data())
def test_j_le_j_eps(data):
    rho = data.draw(channels())
    K = data.draw(st.one_of(inside_gains(rho), outside_gains(rho)))
    eps = data.draw(st.floats(1e-10, 1.0))
    assert numerics.cost(rho, K) <= numerics.cost(rho, K, eps)


@given(st.data())
def test_grad_equals_both_one_sided_derivatives(data):
    """prop:non-lebesgue-gradient(b): the PV equals lim_{h->0+} and lim_{h->0-} of the quotient."""
    rho = data.draw(channels())
    K = data.draw(inside_gains(rho, margin=0.05))
    g = numerics.grad(rho, K)
    h = 1e-4 * abs(K)
    H = abs(numerics.hessian(rho, K)) + 1.0
    right, left = one_sided(rho, K, h), one_sided(rho, K, -h)
    assert abs(right - g) <= DQ_RTOL * H, (rho.name, K, g, right)
    assert abs(left - g) <= DQ_RTOL * H, (rho.name, K, g, left)


@given(st.data())
def test_hessian_is_derivative_of_grad(data):
    rho = data.draw(channels())
    K = data.draw(st.one_of(inside_gains(rho, margin=0.05), outside_gains(rho)))
    eps = data.draw(st.sampled_from([0.0, 1e-6, 1e-2, 0.5]))
    h = 1e-5 * abs(K)
    H = numerics.hessian(rho, K, eps)
    dq = (numerics.grad(rho, K + h, eps) - numerics.grad(rho, K - h, eps)) / (2 * h)
    assert abs(dq - H) <= HESS_DQ_RTOL * (abs(H) + abs(numerics.grad(rho, K, eps)) + 1.0), (rho.name, K, eps, H, dq)


@given(st.data())
def test_decomposition_equals_raw_form(data):
    """Theorem 3.3: B_eps + I_eps = eq. (hess_raw); the raw form loses ~1e-16/eps (see HessianParts)."""
    rho = data.draw(channels())
    K = data.draw(st.one_of(inside_gains(rho), outside_gains(rho)))
    eps = data.draw(st.floats(1e-4, 1.0))
    p = numerics.hessian_parts(rho, K, eps)
    scale = abs(p.boundary) + abs(p.integral) + 1.0
    assert abs(p.total - p.raw) <= 1e-11 * scale / eps, (rho.name, K, eps, p)


@given(st.data())
def test_hessian_continuous_at_eps_zero(data):
    """lem:uniform-PL-constant(b): the finite-part value is the eps -> 0 limit."""
    rho = data.draw(channels())
    K = data.draw(inside_gains(rho, margin=0.05))
    h0 = numerics.hessian(rho, K)
    h1 = numerics.hessian(rho, K, 1e-9)
    assert abs(h1 - h0) <= 1e-5 * (abs(h0) + 1), (rho.name, K, h0, h1)


@pytest.mark.parametrize("name", ["D1", "D2", "D3", "D4", "SM5"])
def test_k_star_pole_inside_and_sign_change(name):
    rho = numerics.paper_density(name)
    ks = numerics.k_star(rho)
    assert rho.lo < ks.b_sing < rho.hi  # lem:strict-cusp-optimum
    d = 1e-6 * abs(ks.k_star)
    assert numerics.grad(rho, ks.k_star - d) < 0 < numerics.grad(rho, ks.k_star + d)
    assert ks.residual < 1e-13
    assert ks.hessian > 0


def test_newton_converges_quadratically_on_sm5():
    rho = numerics.paper_density("SM5")
    res = numerics.newton_pv(rho, -1 / 1.05)
    assert res.converged
    r = np.array(res.residuals)
    # quadratic: once below 1e-3 the residual at least squares (up to a constant) per step
    big = np.flatnonzero((r > 1e-12) & (r < 1e-3))
    for i in big[:-1]:
        assert r[i + 1] <= 1e3 * r[i] ** 2


def test_vectorized_equals_scalar():
    rho = numerics.paper_density("D3")
    K = np.array([-1.9, -1.2, -0.9, -0.7, 0.3, -3.0])
    for fn in (numerics.cost, numerics.grad, numerics.hessian):
        for eps in (0.0, 1e-3):
            vec = fn(rho, K, eps)
            assert vec.shape == K.shape
            # a batch shares one node layout (panel counts from its widest row): rounding-level differences only
            np.testing.assert_allclose(vec, [fn(rho, k, eps) for k in K], rtol=1e-14, atol=1e-15)
    assert isinstance(numerics.grad(rho, -1.0), float)
    assert numerics.grad(rho, K.reshape(2, 3)).shape == (2, 3)


def test_pole_on_endpoint_where_quantity_exists():
    d1, d2 = numerics.paper_density("D1"), numerics.paper_density("D2")
    # D2 vanishes at b = 0.5: dJ/dK exists with the pole there; compare with the limit from inside
    g_edge = numerics.grad(d2, -2.0)
    g_near = numerics.grad(d2, -1 / (0.5 + 1e-9))
    assert abs(g_edge - g_near) < 1e-6
    # D1 does not vanish there: the PV diverges
    with pytest.raises(ValueError, match="endpoint"):
        numerics.grad(d1, -2.0)
    with pytest.raises(ValueError, match="endpoint"):
        numerics.hessian(d1, -2.0)
    with pytest.raises(ValueError, match="endpoint"):
        numerics.hessian(d2, -2.0)  # g(0.5) = 0.25 rho'(0.5) != 0
    assert np.isfinite(numerics.cost(d1, -2.0))  # log singularity is integrable
    assert np.isfinite(numerics.hessian(d1, -2.0, eps=1e-3))


def test_pole_on_kink():
    d4 = numerics.paper_density("D4")
    with pytest.raises(ValueError, match="kink"):
        numerics.hessian(d4, -1.0)
    assert np.isfinite(numerics.grad(d4, -1.0))


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda r: numerics.grad(r, 0.0), "K = 0"),
        (lambda r: numerics.cost(r, np.array([-1.0, 0.0])), "K = 0"),
        (lambda r: numerics.grad(r, float("nan")), "finite"),
        (lambda r: numerics.hessian(r, float("inf")), "finite"),
        (lambda r: numerics.cost(r, -1.0, eps=-1e-3), r"eps must lie in \[0, inf\)"),
        (lambda r: numerics.grad(r, -1.0, eps=float("nan")), "eps must be finite"),
        (lambda r: numerics.hessian_parts(r, -1.0, eps=-1.0), "eps"),
        (lambda r: numerics.local_constants(r, 0.9), "delta must lie in"),
        (lambda r: numerics.local_constants(r, -0.1), "delta"),
        (lambda r: numerics.grad("D1", -1.0), "numerics.Density"),
    ],
)
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call(numerics.paper_density("D1"))


def test_local_constants_d2_basin():
    c = numerics.local_constants(numerics.paper_density("D2"), 0.14)
    assert c.pl_holds and 0 < c.mu0 < c.L0
    Kg = np.linspace(c.k_star - 0.14, c.k_star + 0.14, 41)
    H = numerics.hessian(numerics.paper_density("D2"), Kg)
    assert c.mu0 <= H.min() + 1e-12 and c.L0 >= H.max() - 1e-12
    assert c.tau_basin < c.tau_kstar
    assert c.cb_bar_sup >= c.cb_bar_kstar


def test_local_constants_kink_in_basin_gives_infinite_L0():
    c = numerics.local_constants(numerics.paper_density("D4"), 0.14)
    assert c.L0 == np.inf
