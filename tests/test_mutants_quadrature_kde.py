"""Fast closed-form tests of numerics.kde (issue 17: mutants that survived), through the public API.

A one-point sample B_1 = 1 with bandwidth h = 1/2 has rho_hat(b) = 2 kappa(2 (b - 1)) and
rho_hat'(b) = 4 kappa'(2 (b - 1)), with the biweight kappa(t) = 15/16 (1 - t^2)^2 (s = 2): every
expected value below follows from that by hand.
"""

from __future__ import annotations


import numpy as np
import pytest

import numerics
from numerics.kde import kde
from numerics.kde.sup_norm import sup_errors

D1 = numerics.paper_density("D1")  # uniform on [0.5, 1.5]: pdf 1, pdf' 0 inside


def _biweight(t: float) -> float:
    return 15.0 / 16.0 * (1.0 - t * t) ** 2 if abs(t) < 1 else 0.0


def _biweight_prime(t: float) -> float:
    return -15.0 / 4.0 * t * (1.0 - t * t) if abs(t) < 1 else 0.0


@pytest.mark.parametrize("exact", [True, False])
def test_sup_errors_of_a_one_point_estimate(exact: bool) -> None:
    """rho_hat = 2 kappa(2(b - 1)) against the uniform density on I = [0.8, 1.2]: nu = 15/8 - 1 at
    b = 1, nu' = 4 |kappa'(0.4)| = 5.04 at an end of I; the default grid has 4001 points."""
    est = kde(np.array([1.0]), 0.5)
    res = sup_errors(est, D1, (0.8, 1.2), exact=exact)
    tol = 1e-12 if exact else 2.0 * est.pdf_error_bound + 1e-12
    assert res.n_grid == 4001 and res.interval == (0.8, 1.2)
    assert abs(res.nu - 0.875) <= tol and abs(res.b_nu - 1.0) < 1e-12
    tol1 = 1e-12 if exact else 2.0 * est.dpdf_error_bound + 1e-12
    assert abs(res.nu_prime - 4.0 * abs(_biweight_prime(0.4))) <= tol1
    assert min(abs(res.b_nu_prime - 0.8), abs(res.b_nu_prime - 1.2)) < 1e-12
    nu, nu_prime = res
    assert (nu, nu_prime) == (res.nu, res.nu_prime)


def test_sup_errors_small_grid() -> None:
    """n_grid = 2: the grid is the two ends of I only."""
    est = kde(np.array([1.0]), 0.5)
    res = sup_errors(est, D1, (0.75, 1.0), n_grid=2, exact=True)
    assert res.n_grid == 2
    assert abs(res.nu - (2.0 * _biweight(0.0) - 1.0)) < 1e-14 and res.b_nu == 1.0
    assert abs(res.nu_prime - 4.0 * abs(_biweight_prime(-0.5))) < 1e-14 and res.b_nu_prime == 0.75


def test_one_point_estimate_closed_form_exact_and_binned() -> None:
    """rho_hat(b) = 2 kappa(2(b - 1)), rho_hat'(b) = 4 kappa'(2(b - 1)); 0 beyond [1/2, 3/2]; scalars
    in, floats out; an empty query gives an empty array of its shape."""
    est = kde(np.array([1.0]), 0.5)
    assert est.n1 == 1 and est.estimate_support == (0.5, 1.5)
    b = np.array([0.4, 0.5, 0.75, 1.0, 1.2, 1.5, 1.6])
    want = np.array([2.0 * _biweight(2.0 * (x - 1.0)) for x in b])
    want_d = np.array([4.0 * _biweight_prime(2.0 * (x - 1.0)) for x in b])
    assert np.allclose(est.pdf_exact(b), want, rtol=0, atol=1e-14)
    assert np.allclose(est.dpdf_exact(b), want_d, rtol=0, atol=1e-14)
    assert np.all(np.abs(est.pdf(b) - want) <= est.pdf_error_bound + 1e-15)
    assert np.all(np.abs(est.dpdf(b) - want_d) <= est.dpdf_error_bound + 1e-15)
    assert isinstance(est.pdf_exact(1.0), float) and est.pdf_exact(1.0) == 1.875
    assert isinstance(est.pdf(1.0), float)
    for q in (np.array([]), np.zeros((0, 3))):
        out = est.pdf_exact(q)
        assert isinstance(out, np.ndarray) and out.shape == q.shape
        assert est.dpdf_exact(q).shape == q.shape


def test_default_rtol_and_its_check() -> None:
    """The binned evaluation's default accuracy target is rtol = 1e-6 (module docstring), and
    meets_rtol says whether both stored bounds are within it."""
    est = kde(np.array([0.9, 1.0, 1.3]), 0.25)
    assert est.rtol == 1e-6 and est.meets_rtol
    assert est.pdf_error_bound <= 1e-6 * (est.max_pdf_nodes - est.pdf_error_bound)
    assert est.dpdf_error_bound <= 1e-6 * (est.max_abs_dpdf_nodes - est.dpdf_error_bound)
    coarse = kde(np.array([0.9, 1.0, 1.3]), 0.25, points_per_bandwidth=2)
    assert coarse.points_per_bandwidth == 2 and not coarse.meets_rtol


def test_sup_abs_of_the_top_derivative_is_its_constant() -> None:
    """The biweight 15/16 (1 - t^2)^2 has degree 4: kappa'''' = 15/16 * 24 = 22.5 everywhere on [-1, 1]
    (an upper bound, tight up to its 1e-12 rounding margin), and kappa^(5) = 0."""
    from numerics.kde import order_s_kernel

    k = order_s_kernel(2)
    assert 22.5 <= k.sup_abs(4) <= 22.5 * (1.0 + 1e-11)
    assert k.sup_abs(5) == 0.0
