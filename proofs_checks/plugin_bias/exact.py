"""prop:uniform-bias-bound, exactly (sympy): the parity structure behind |beta(K)| <= C_beta nu' R.

psi(b_s + s) = psi_o + psi_e with psi_o = -s/(K^2 s^2 + eps^2) odd and psi_e = K s^2/(K^2 s^2 + eps^2) even;
Delta is odd and rho~ = rho(b) + rho(b_bar) even, so Delta psi_e rho~ integrates to 0 and
beta(K) = int_{S_K(R)} Delta psi [rho(b) + rho(2 b_s - b)] db = int Delta psi_o rho~ ds, with
int_{-R}^{R} s^2/(K^2 s^2 + eps^2) ds = 2R/K^2 - (2 eps/|K|^3) arctan(|K| R/eps) <= 2R/K^2.

Example
-------
>>> check_psi_odd_even_split().passed
True
"""

from __future__ import annotations

import sympy as sp

from proofs_checks.result import CheckResult
from proofs_checks.symbolic import (METHOD_SIMPLIFY, R, Kreal, atan_term, both_signs, definite, delta_expr, eps,
                                    exact_check, is_identically_zero, make_result, psi_expr, rho, rho_hat, s, symmetrize)

__all__ = [
    "check_parity_s2_integral",
    "check_psi_odd_even_split",
    "check_bias_parity_products",
    "check_bias_representation",
]


def check_parity_s2_integral() -> CheckResult:
    """``int_{-R}^{R} s^2/(K^2 s^2+eps^2) ds = 2R/K^2 - (2 eps/|K|^3) atan(|K|R/eps)`` (prop:uniform-bias-bound)."""
    return both_signs(
        "identity.parity_s2_integral", "prop:uniform-bias-bound proof",
        lambda K: (2 * R / K**2 - 2 * eps / sp.Abs(K) ** 3 * atan_term(K),
                   definite(s**2 / (K**2 * s**2 + eps**2), s, -R, R)),
        "closed form holds for K > 0 and K < 0; it is <= 2R/K^2 since the atan term is >= 0",
    )


def check_psi_odd_even_split() -> CheckResult:
    """prop:uniform-bias-bound: ``psi(b_s+s) = psi_o + psi_e`` with ``psi_o = -s/(K^2s^2+eps^2)``, ``psi_e = K s^2/(...)``."""
    bs = -1 / Kreal
    D = Kreal**2 * s**2 + eps**2
    psi_o, psi_e = -s / D, Kreal * s**2 / D
    e_split = psi_expr(bs + s) - (psi_o + psi_e)
    e_odd = psi_o + psi_o.subs(s, -s)
    e_even = psi_e - psi_e.subs(s, -s)
    # psi_o, psi_e must be the odd/even parts of psi(b_s + s):
    e_oddpart = psi_o - (psi_expr(bs + s) - psi_expr(bs - s)) / 2
    ok = all(is_identically_zero(e) for e in (e_split, e_odd, e_even, e_oddpart))
    return make_result("identity.psi_odd_even_split", "prop:uniform-bias-bound proof (psi = psi_o + psi_e)",
                   "psi(b_s+s) = -s/(K^2s^2+eps^2) + K s^2/(K^2s^2+eps^2)",
                   f"residuals {[sp.simplify(e) for e in (e_split, e_odd, e_even, e_oddpart)]}", ok, METHOD_SIMPLIFY,
                   "exact for either sign of K; psi_o is exactly the odd part, psi_e the even part")


def check_bias_parity_products() -> CheckResult:
    """(odd)(odd)(even) = even and (odd)(even)(even) = odd, with generic odd Delta and even rho-tilde."""
    G, P = sp.Function("G"), sp.Function("P")
    Delta = G(s) - G(-s)  # generic odd function
    rho_t = P(s) + P(-s)  # generic even function
    D = Kreal**2 * s**2 + eps**2
    a = Delta * (-s / D) * rho_t
    bb = Delta * (Kreal * s**2 / D) * rho_t
    e1 = a - a.subs(s, -s)  # even
    e2 = bb + bb.subs(s, -s)  # odd
    ok = is_identically_zero(e1) and is_identically_zero(e2)
    return make_result("identity.bias_parity_products", "prop:uniform-bias-bound proof (parity bullets)",
                   "Delta psi_o rho~ even; Delta psi_e rho~ odd", f"residuals {sp.simplify(e1)}, {sp.simplify(e2)}",
                   ok, METHOD_SIMPLIFY, "both parity claims hold")


def check_bias_representation() -> CheckResult:
    """Bias of the plug-in estimator: ``E[tilde psi_hat] - E[tilde psi] = int_S Delta psi (rho(b)+rho(bbar))`` on S_K(R).

    Checked at the level of symmetrized integrands (equal over every symmetric [-R, R]),
    with ``Delta`` defined from arbitrary ``rho``, ``rho_hat``.
    """
    bs = -1 / Kreal
    B, Bbar = bs + s, bs - s
    w_hat = lambda x, xb: rho_hat(x) / (rho_hat(x) + rho_hat(xb))  # noqa: E731
    w = lambda x, xb: rho(x) / (rho(x) + rho(xb))  # noqa: E731
    est_hat = w_hat(B, Bbar) * psi_expr(B) + w_hat(Bbar, B) * psi_expr(Bbar)
    est = w(B, Bbar) * psi_expr(B) + w(Bbar, B) * psi_expr(Bbar)
    lhs = (est_hat - est) * rho(B)
    rhs = delta_expr(B, Bbar) * psi_expr(B) * (rho(B) + rho(Bbar))
    e = symmetrize(lhs) - symmetrize(rhs)
    return exact_check("identity.bias_representation", "prop:uniform-bias-bound proof (beta(K))",
                       sp.Integer(0), e, method="sympy: symmetrized integrands agree",
                       detail_pass="beta(K) = int_{S_K(R)} Delta psi [rho(b) + rho(2b_s - b)] db holds for arbitrary rho, rho_hat")
