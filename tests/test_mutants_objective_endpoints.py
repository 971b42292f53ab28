"""numerics.objective with the pole exactly on a support endpoint or a kink (eq. pv_foc, Theorem 3.3).

The gains are chosen so that the pole lands exactly (b_sing = -1/K representable: b in {0.5, 1, 2})
and the laws make the integrands elementary, so every reference is a closed form:

* triangular(0.5, 2, 2), rho = 2 (b - 1/2)/L^2 (L = 3/2): with the pole on b_min (K = -2),
  b rho(b)/(1 + bK) = -b/L^2, so dJ/dK = -(2^2 - 1/2^2)/(2 L^2) = -5/6; with the pole on b_max
  (rho(b_max) > 0) dJ/dK diverges: ValueError.  Mirrored, triangular(0.5, 0.5, 2) at K = -1/2:
  b rho/(1 - b/2) = 4b/L^2, dJ/dK = 4 (2^2 - 1/2^2)/(2 L^2) = 10/3.
* Beta(3, 1) on [0.5, 2], rho = 3 t^2/L (t = (b - 1/2)/L): rho and rho' vanish at b_min, so the
  Hessian with the pole there exists and is the proper integral -int b^2 rho/(1 + bK)^2 = -7/12
  (the integrand is -b^2/(4 L^3/3)); its boundary term B_0 = rho(b_max) b_max^2/((1 + b_max K) K) = 4/3.
  Mirrored, Beta(1, 3) at K = -1/2: -int b^2 rho/(1 - b/2)^2 = -(4/L^3) int b^2 = -28/3.
"""

from __future__ import annotations

import numpy as np
import pytest

import numerics
from numerics import beta, triangular

#: the pole quadrature's accuracy with the pole on an endpoint (endpoint-graded rules): ~1e-14 observed
TOL = 1e-12


def test_gradient_with_the_pole_on_an_endpoint() -> None:
    rising = triangular(0.5, 2.0, 2.0)  # rho(b_min) = 0 < rho(b_max)
    falling = triangular(0.5, 0.5, 2.0)  # rho(b_min) > 0 = rho(b_max)
    assert float(numerics.grad(rising, -2.0)) == pytest.approx(-5.0 / 6.0, abs=TOL)
    assert float(numerics.grad(falling, -0.5)) == pytest.approx(10.0 / 3.0, abs=TOL)
    g = numerics.grad(rising, np.array([-2.0, -1.0]))  # with a gain whose pole is inside, in one call
    assert g.shape == (2,) and float(g[0]) == pytest.approx(-5.0 / 6.0, abs=TOL)
    with pytest.raises(ValueError, match=r"support endpoint 2\.0 where rho > 0"):
        numerics.grad(rising, -0.5)
    with pytest.raises(ValueError, match=r"support endpoint 0\.5 where rho > 0"):
        numerics.grad(falling, -2.0)


def test_hessian_with_the_pole_on_an_endpoint() -> None:
    up = beta(3, 1, 0.5, 2.0)  # rho, rho' vanish at b_min only
    down = beta(1, 3, 0.5, 2.0)  # ... at b_max only
    assert float(numerics.hessian(up, -2.0)) == pytest.approx(-7.0 / 12.0, abs=TOL)
    assert float(numerics.hessian(down, -0.5)) == pytest.approx(-28.0 / 3.0, abs=10 * TOL)
    parts = numerics.hessian_parts(up, -2.0, 0.0)
    assert float(parts.boundary) == pytest.approx(4.0 / 3.0, rel=1e-15, abs=0.0)  # the b_min term is the limit 0
    assert float(parts.total) == pytest.approx(-7.0 / 12.0, abs=TOL)
    assert parts.raw is None  # the pole is on the support: no raw form at eps = 0
    with_eps = numerics.hessian_parts(up, -2.0, 1e-3)
    assert with_eps.raw is not None and np.isfinite(float(with_eps.boundary))
    with pytest.raises(ValueError, match=r"support endpoint 2\.0: the finite-part Hessian"):
        numerics.hessian(up, -0.5)
    with pytest.raises(ValueError, match=r"support endpoint 0\.5: the finite-part Hessian"):
        numerics.hessian(down, -2.0)


def test_hessian_with_the_pole_on_a_kink_names_the_kink() -> None:
    tri = triangular(0.5, 1.0, 2.0)
    with pytest.raises(ValueError, match=r"K = -1\.0 puts the pole on a kink of rho \(b = 1\.0\)"):
        numerics.hessian(tri, -1.0)
