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


def test_moreau_prox_backtracking_halves_a_step_that_would_increase_phi(monkeypatch) -> None:
    """The damped Newton of moreau_prox's docstring, watched through its calls of J': a trial point whose
    |phi| exceeds the current one is retried at exactly half the step, and every accepted Newton
    iterate has |phi| no larger than the one before.  D2 at K = -0.68, eps = 0.1 (next to the channel
    edge -1/b_max = -2/3, where J'' grows fast) needs the halving on the first step."""
    import numerics.baselines.regularizations as reg

    rho = numerics.paper_density("D2")
    K, eps = -0.68, 0.1
    calls: list[float] = []
    real_grad = reg.grad

    def watched(rho_, x):
        calls.append(float(np.ravel(x)[0]))
        return real_grad(rho_, x)

    monkeypatch.setattr(reg, "grad", watched)
    r = reg.moreau_prox(rho, K, eps)
    monkeypatch.undo()
    phi = lambda x: float(numerics.grad(rho, x)) + (x - K) / eps  # noqa: E731
    # replay: each Newton iteration calls J' at its x_n, at the trial point, and at each halved retry
    x, i, accepted, halvings = K, 0, [K], 0
    while i < len(calls):
        assert calls[i] == x  # the iteration starts from the accepted point
        trials, j = [calls[i + 1]], i + 2
        while j < len(calls) and abs(phi(trials[-1])) > abs(phi(x)) and len(trials) <= 30:
            trials.append(calls[j])
            j += 1
        for a, b in zip(trials, trials[1:]):
            assert (b - x) == pytest.approx(0.5 * (a - x), rel=1e-12, abs=0.0)  # exactly half the step
            halvings += 1
        x = trials[-1]
        accepted.append(x)
        i = j
    assert halvings >= 1  # the case exercises the halving
    phis = [abs(phi(a)) for a in accepted]
    assert all(b <= a for a, b in zip(phis, phis[1:]))
    assert float(np.ravel(r.prox)[0]) == pytest.approx(accepted[-1], rel=0, abs=1e-15)
    assert abs(phi(float(np.ravel(r.prox)[0]))) <= 1e-10 * (1 + abs(K) / eps)


def test_moreau_prox_with_no_newton_step_and_one_inner_step() -> None:
    """max_iter = 0 takes no Newton step (prox = K, 0 steps); moreau_stochastic_grad with n_inner = 1 is
    one inner step from K' = K: (K - K'_1)/eps = step_scale * psi~(B_0; K, inner_eps) (its docstring)."""
    from numerics.baselines.regularizations import moreau_stochastic_grad
    from numerics.estimators import paired_psi

    rho = numerics.paper_density("D2")
    r = moreau_prox(rho, -0.9, 0.1, max_iter=0)
    assert r.newton_steps == 0 and float(np.ravel(r.prox)[0]) == -0.9
    B = rho.sample(np.random.default_rng(7), (4, 1))
    g = moreau_stochastic_grad(rho, -0.9, 0.1, B, step_scale=0.5)
    np.testing.assert_allclose(g, 0.5 * paired_psi(B, -0.9, 1e-8, rho)[:, 0], rtol=1e-12, atol=0.0)
