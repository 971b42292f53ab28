"""The Moreau prox of section 5.6's regularizations (numerics.baselines.regularizations.moreau_prox)
against its defining conditions, computed here from numerics.grad / numerics.cost at the returned
point: prox solves J'(K') + (K' - K)/eps = 0, the envelope is J(prox) + (K - prox)^2/(2 eps), and
its gradient (K - prox)/eps is the envelope's derivative (a central difference of two envelopes)."""

from __future__ import annotations

import numpy as np
import pytest

import numerics
from numerics.baselines.regularizations import moreau_prox


@pytest.mark.parametrize("eps", [0.01, 0.2])
def test_moreau_prox_solves_its_optimality_condition(eps: float) -> None:
    rho = numerics.paper_density("D2")
    K = np.array([-0.95, -0.9, -0.8])
    r = moreau_prox(rho, K, eps)
    x = r.prox
    residual = np.asarray(numerics.grad(rho, x)) + (x - K) / eps
    assert np.max(np.abs(residual)) <= 1e-10 * (1 + np.max(np.abs(x)) / eps)
    assert np.all(x != K)  # J'(K) != 0 off K*: the prox moves
    np.testing.assert_allclose(r.envelope, np.asarray(numerics.cost(rho, x)) + (K - x) ** 2 / (2 * eps), rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.gradient, (K - x) / eps, rtol=0, atol=1e-12)
    h = 1e-5
    up, dn = moreau_prox(rho, K + h, eps).envelope, moreau_prox(rho, K - h, eps).envelope
    np.testing.assert_allclose(r.gradient, (up - dn) / (2 * h), rtol=1e-6, atol=1e-8)
    assert 1 <= r.newton_steps <= 10


def test_moreau_prox_at_the_optimum_and_one_step() -> None:
    rho = numerics.paper_density("D2")
    ks = numerics.k_star(rho).k_star
    first = lambda a: float(np.ravel(a)[0])  # noqa: E731
    r = moreau_prox(rho, ks, 0.1)
    assert abs(first(r.prox) - ks) <= 1e-12 and abs(first(r.gradient)) <= 1e-10  # K* is its own prox
    one = moreau_prox(rho, -0.7, 0.5, max_iter=1)
    full = moreau_prox(rho, -0.7, 0.5)
    assert one.newton_steps == 1 and full.newton_steps > 1
    assert abs(first(one.prox) - first(full.prox)) > 1e-12  # one Newton step does not reach the prox
