"""thm:uniform-epsilon-pl-inequality: (1/2)(dJ_eps/dK)^2 >= mu0 (J_eps(K) - J_eps*) on N_delta (eq. PL_ineq).

The proof's chain: Taylor J_eps - J_eps* >= mu0/2 (K - K_eps*)^2, the MVT |dJ_eps/dK| >= mu0 |K - K_eps*|,
then mu0^2/2 (K - K_eps*)^2 >= mu0 (J_eps - J_eps*) -- which needs the reverse of the Taylor step (a finding:
the conclusion holds by strong convexity, not by the printed chain).  Checked exactly on J = (L/2) x^2
(sympy) and in float64 on 41 gains of N_delta (numerics, K_eps* by Brent).

Example
-------
>>> check_pl_proof_step().passed
False
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import sympy as sp

import numerics
from proofs_checks.basin import DELTA, EPS_GRID, Setup, k_eps_star, setup
from proofs_checks.independent import second_method
from proofs_checks.mp_steps import pl as mp_pl
from proofs_checks.result import CheckResult
from proofs_checks.sweep import bound_result, sweep_ratio
from proofs_checks.symbolic import make_result

__all__ = [
    "check_pl_proof_step",
    "check_plineq_taylor",
    "check_plineq_mvt",
    "check_plineq_chain",
    "check_plineq_conclusion",
]


def check_pl_proof_step() -> CheckResult:
    """thm:uniform-epsilon-pl-inequality proof: last step ``(mu0^2/2)(K-K*)^2 >= mu0 (J - J*)``.

    The proof has only ``J - J* >= (mu0/2)(K-K*)^2`` (a lower bound), which cannot give
    this step.  Test on ``J = (L/2) x^2`` (mu0 = any value <= L is a valid curvature
    lower bound): the step requires ``mu0 >= L``.
    """
    x = sp.Symbol("x", positive=True)
    mu, L = sp.Symbol("mu_0", positive=True), sp.Symbol("L_0", positive=True)
    J = L / 2 * x**2
    step_gap = sp.factor(mu**2 / 2 * x**2 - mu * J)  # must be >= 0 for the printed step
    pl_gap = sp.factor(sp.diff(J, x) ** 2 / 2 - mu * J)  # the theorem's conclusion
    # with mu = L/2: step fails, conclusion holds
    step_at = sp.simplify(step_gap.subs(mu, L / 2))
    pl_at = sp.simplify(pl_gap.subs(mu, L / 2))
    passed = bool((step_at >= 0) == sp.true)
    detail = (
        "" if passed else
        f"FINDING (proof step, conclusion true): for J = (L/2)x^2 and mu0 = L/2, the printed step "
        f"(mu0^2/2)x^2 >= mu0 J has gap {step_at} < 0, while the PL inequality itself has gap {pl_at} >= 0. "
        "The printed chain uses J - J* <= (mu0/2)(K-K*)^2, the reverse of what Taylor gives. Correct argument: "
        "strong convexity J* >= J(K) + J'(K)(K*-K) + (mu0/2)(K*-K)^2 >= J(K) - J'(K)^2/(2 mu0)."
    )
    return make_result("identity.pl_proof_step", "thm:uniform-epsilon-pl-inequality proof (last inequality)",
                   "(mu0^2/2)(K-K*)^2 >= mu0 (J - J*)", f"gap at mu0=L/2: {step_at}", passed,
                   "sympy: exact counterexample J = (L/2) x^2", detail)


_T = "thm:uniform-epsilon-pl-inequality"


def _pl_data(st: Setup, eps: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    K = np.linspace(st.k_star - DELTA, st.k_star + DELTA, 41)
    ke, je = k_eps_star(st.name, eps)
    J = np.asarray(numerics.cost(st.rho, K, eps))
    G = np.asarray(numerics.grad(st.rho, K, eps))
    return K, J, G, ke, je


def _pl_sweep(st: Setup, step: Callable[..., tuple[int, float, float]]) -> tuple[float, float, str]:
    """The worst point of a step over eps in EPS_GRID and the 41 gains of :func:`_pl_data`:
    ``step(K, J, G, K_eps*, J_eps*)`` returns (index of its worst gain, lhs there, rhs there)."""

    def at(eps):
        K, J, G, ke, je = _pl_data(st, eps)
        i, lhs, rhs = step(K, J, G, ke, je)
        return lhs, rhs, f"K={K[i]:.6g}, eps={eps:g}"
    return sweep_ratio(at, EPS_GRID)


@second_method(mp_pl.plineq_taylor)
def check_plineq_taylor(density: str) -> CheckResult:
    """J_eps(K) - J_eps* >= mu0/2 (K - K_eps*)^2 on N_delta."""
    st = setup(density)

    def step(K, J, G, ke, je):
        rhs = J - je
        lhs = st.mu0 / 2 * (K - ke) ** 2
        i = int(np.argmax(lhs - rhs))
        return i, lhs[i], max(rhs[i], 0.0) + 1e-15
    return bound_result("plineq_taylor", density, f"{_T} (proof): J_eps(K) - J_eps* >= mu0/2 (K - K_eps*)^2", _pl_sweep(st, step),
                        "numerics.cost on 41 gains; K_eps* by Brent on numerics.grad; mu0 = numerics.local_constants(eps0=0.1)",
                        detail=f"mu0 = {st.mu0:.6g}; reported as mu0/2 (K-K_eps*)^2 (value) vs J_eps - J_eps* (reference)")


@second_method(mp_pl.plineq_mvt)
def check_plineq_mvt(density: str) -> CheckResult:
    """|dJ_eps/dK(K)| >= mu0 |K - K_eps*| on N_delta."""
    st = setup(density)

    def step(K, J, G, ke, je):
        lhs = st.mu0 * np.abs(K - ke)
        i = int(np.argmax(lhs - np.abs(G)))
        return i, lhs[i], abs(G[i]) + 1e-15
    return bound_result("plineq_mvt", density, f"{_T} (proof): |dJ_eps/dK(K)| >= mu0 |K - K_eps*|", _pl_sweep(st, step),
                        "numerics.grad on 41 gains")


@second_method(mp_pl.plineq_chain)
def check_plineq_chain(density: str) -> CheckResult:
    """The proof's last display, second inequality: mu0^2/2 (K - K_eps*)^2 >= mu0 (J_eps(K) - J_eps*).

    It needs J_eps - J_eps* <= mu0/2 (K - K_eps*)^2, the reverse of the Taylor step just proved
    (J_eps - J_eps* >= mu0/2 (K - K_eps*)^2): it holds only where d2J_eps/dK2 = mu0 between K and K_eps*.
    """
    st = setup(density)

    def step(K, J, G, ke, je):
        mid = st.mu0 ** 2 / 2 * (K - ke) ** 2
        rhs = st.mu0 * (J - je)
        j = int(np.argmax(rhs - mid))
        return j, rhs[j], mid[j] + 1e-15
    return bound_result("plineq_chain", density, f"{_T} (proof): mu0^2/2 (K - K_eps*)^2 >= mu0 (J_eps(K) - J_eps*)", _pl_sweep(st, step),
                        "numerics.cost on 41 gains; K_eps* by Brent; mu0 = numerics.local_constants(eps0=0.1)",
                        detail="reported as mu0 (J_eps - J_eps*) (value) vs mu0^2/2 (K - K_eps*)^2 (reference); the step would need "
                        "d2J_eps/dK2 <= mu0; with L0 in its place the chain gives the PL constant mu0^2/L0")


@second_method(mp_pl.plineq_conclusion)
def check_plineq_conclusion(density: str) -> CheckResult:
    """eq. (PL_ineq): 1/2 (dJ_eps/dK)^2 >= mu0 (J_eps(K) - J_eps*) (the conclusion, checked directly)."""
    st = setup(density)

    def step(K, J, G, ke, je):
        rhs = st.mu0 * (J - je)
        i = int(np.argmax(rhs - 0.5 * G * G))
        return i, rhs[i], 0.5 * G[i] ** 2 + 1e-15
    return bound_result("plineq_conclusion", density, f"{_T}: eq. (PL_ineq) 1/2 (dJ_eps/dK)^2 >= mu0 (J_eps(K) - J_eps*)", _pl_sweep(st, step),
                        "numerics.cost/grad on 41 gains", detail="reported as mu0 (J_eps - J_eps*) (value) vs 1/2 (dJ_eps/dK)^2 (reference)")
