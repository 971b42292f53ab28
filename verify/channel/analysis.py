"""The analysis of a channel: K*, its certified enclosure, a recommended basin N_delta, its local
constants, and the parameters of Algorithms 1 and 2 for a target accuracy eta.

* K* (eq. pv_foc), J* and the Hadamard Hessian H(K*) (eq. hess_Kstar) from :func:`numerics.k_star`,
  with a certified Arb enclosure (:func:`proofs_checks.references.arb.enclosures_for`) when the
  channel has an Arb twin; A3 = H(K*) > 0;
* a recommended basin N_delta = [K* - delta, K* + delta] (rule :data:`DELTA_RULE`) and its local
  constants mu0, L0, tau, C_b, sigma_star^2 (:func:`numerics.local_constants`, sections 3.3, 4.2, 5.2);
* the parameters of Algorithm 1 (alg:density-known-pg, section 5.2) and Algorithm 2
  (alg:density-unknown-pg, section 5.3) for the target ``eta``.

Example
-------
>>> from verify.channel.source import build_channel
>>> rep = analyze(build_channel("D2"), 1e-2)
>>> round(rep.k_star.k_star, 3), rep.delta.met, rep.alg1["available"]
(-0.928, True, True)
"""

from __future__ import annotations

from verify.channel.defaults import DEFAULT_ETA

import math
import time
from dataclasses import dataclass
from typing import Any, Optional, Sequence

import numpy as np

from verify.channel.source import KDE_S, Channel
from verify.channel.spec import SpecError
from verify.channel.uncertainty import DEFAULT_RESAMPLES

__all__ = ["DELTA_GRID_FRACTIONS", "MU0_FRACTION", "TAU_FRACTION", "DELTA_RULE", "DEFAULT_ETA", "VARIANCE_GRID",
           "DeltaChoice", "ChannelReport", "recommend_delta", "analyze"]

#: delta grid, as fractions j/20 of d_max = distance from K* to the nearer end of (-1/b_min, -1/b_max)
DELTA_GRID_FRACTIONS = tuple(j / 20 for j in range(1, 20))
#: rule (i): the PL constant on N_delta keeps at least half the curvature at K*
MU0_FRACTION = 0.5
#: rule (ii): the poles of N_delta stay at least a quarter of the K* pole margin from the support edges
TAU_FRACTION = 0.25
DELTA_RULE = (
    "largest delta = j d_max/20 (j = 1..19, d_max = distance from K* to the nearer end of (-1/b_min, -1/b_max)) with "
    "(i) mu0(delta) >= H(K*)/2, (ii) tau over N_delta >= 0.25 tau(K*) and (iii) L0(delta) finite "
    "(no pole of N_delta on a kink of rho)"
)
#: K-grid points over N_delta for the sup of Var[psi~] (as verify.experiments.guarantee_ratios)
VARIANCE_GRID = 33


@dataclass(frozen=True)
class DeltaChoice:
    """The recommended delta (:data:`DELTA_RULE`): ``delta``, ``d_max``, ``met`` (False: no grid delta met
    the rule, the smallest grid delta is used), ``candidates``: (delta, mu0 or None, tau_basin, L0 finite, ok)."""

    delta: float
    d_max: float
    met: bool
    rule: str
    candidates: tuple[tuple[float, Optional[float], float, bool, bool], ...]


def recommend_delta(rho: Any, ks: Any) -> tuple[DeltaChoice, Any]:
    """Largest grid delta meeting :data:`DELTA_RULE`; returns (choice, numerics.local_constants at it).

    mu0, tau and L0 are monotone in delta (nested intervals), so the grid is scanned from the top
    and stops at the first delta that passes; (ii) and (iii) are closed-form and checked first.
    """
    import numerics

    K0, H, tau_k = float(ks.k_star), float(ks.hessian), float(numerics.pole_margin(rho, ks.k_star))
    d_max = min(K0 + 1.0 / rho.lo, -1.0 / rho.hi - K0)
    cands = []
    chosen = None
    for f in reversed(DELTA_GRID_FRACTIONS):
        delta = f * d_max
        tau_b = float(min(numerics.pole_margin(rho, K0 - delta), numerics.pole_margin(rho, K0 + delta)))
        l0_finite = not any(K0 - delta <= -1.0 / c <= K0 + delta for c in rho.kinks)
        mu0 = None
        ok = tau_b >= TAU_FRACTION * tau_k and l0_finite
        if ok:
            c = numerics.local_constants(rho, delta)
            mu0 = float(c.mu0)
            ok = mu0 >= MU0_FRACTION * H and math.isfinite(c.L0)
        cands.append((delta, mu0, tau_b, l0_finite, bool(ok)))
        if ok:
            chosen = (delta, c)
            break
    if chosen is None:
        delta = DELTA_GRID_FRACTIONS[0] * d_max
        return DeltaChoice(delta, d_max, False, DELTA_RULE, tuple(cands)), numerics.local_constants(rho, delta)
    return DeltaChoice(chosen[0], d_max, True, DELTA_RULE, tuple(cands)), chosen[1]

@dataclass(frozen=True, eq=False)
class ChannelReport:
    """Everything ``verify channel`` prints; :func:`to_json_dict` is its JSON form."""

    channel: Channel
    eta: float
    k_star: Any
    enclosure: Optional[dict]
    delta: DeltaChoice
    constants: Any
    alg1: dict
    alg2: dict
    learn: Optional[dict]
    seconds: float
    settings: dict
    uncertainty: Optional[dict] = None


def _enclosure(ch: Channel, ks: Any) -> dict:
    from proofs_checks.references.arb import ULP_TOLERANCE, ball_distance_ulp, enclosures_for

    if ch.arb is None:
        return {"certified": False, "reason": ch.arb_reason}
    try:
        try:
            e = enclosures_for(ch.arb)
        except ArithmeticError as exc:
            if "several" not in str(exc):
                raise
            # several local minima: certify the one numerics picked (smallest J), bracketed around it
            w = 1e-3 * abs(ks.k_star)
            e = enclosures_for(ch.arb, bracket=(repr(ks.k_star - w), repr(ks.k_star + w)))
    except (ArithmeticError, ValueError) as exc:
        return {"certified": False, "reason": f"certification failed: {exc}"}
    dist = {q: ball_distance_ulp(float(getattr(ks, a)), getattr(e, q)) for q, a in
            (("k_star", "k_star"), ("hessian", "hessian"), ("j_star", "j_star"))}
    return {"certified": True, "k_star_mid": e.k_star_mid, "k_star_rad": e.k_star_rad, "hessian_mid": e.hessian_mid,
            "hessian_rad": e.hessian_rad, "j_star_mid": e.j_star_mid, "j_star_rad": e.j_star_rad,
            "bracket": list(e.bracket), "method": e.method, "prec_bits": e.prec,
            "numerics_ulp_distance": dist, "ulp_tolerance": ULP_TOLERANCE,
            "numerics_agrees": bool(all(v <= ULP_TOLERANCE for v in dist.values())), "_ball": e}


def _sigma_sq_variance(rho: Any, k0: float, delta: float, eps: float) -> tuple[float, str]:
    from numerics.estimators import sup_paired_variance

    sv = sup_paired_variance(rho, k0, delta, eps, VARIANCE_GRID)
    return sv.value, (f"sup over a {VARIANCE_GRID}-point grid of N_delta of Var[psi~] at eps = eta/(3 C_b) "
                      f"(estimator_moments quadrature), attained at K = {sv.k_argmax:.6g}")


def _c_sigma_variance(rho: Any, k0: float, delta: float, eps: float, R: float, tau: float) -> tuple[float, str]:
    from numerics.estimators import sup_paired_variance

    sv = sup_paired_variance(rho, k0, delta, eps, VARIANCE_GRID, kind="plugin", rho_hat=rho, R=R, tau=tau)
    return float(R * sv.value), (f"sup over a {VARIANCE_GRID}-point grid of N_delta of R Var[psi~_(rho,R)] at Algorithm 2's "
                                 f"eps and R with the true rho as weight (prop:uniform-variance-bound), at K = {sv.k_argmax:.6g}")


def _params_dict(p: Any) -> dict:
    return {k: getattr(p, k) for k in p.__dataclass_fields__}


def _algorithm1(rho: Any, ks: Any, c: Any, d: float, eta: float, sigma_sq: str) -> dict:
    """Algorithm 1's parameters (numerics.algorithms.algorithm1_parameters) with both sigma^2, the ``sigma_sq`` one used."""
    from numerics.algorithms import algorithm1_parameters

    try:
        p_bound = algorithm1_parameters(eta, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=c.sigma_star_sq, delta=d,
                                        sigma_sq_source="sigma_star^2(N_delta): sup of eq. sigma2_bound")
        var, src = _sigma_sq_variance(rho, ks.k_star, d, p_bound.eps)
        p_var = algorithm1_parameters(eta, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=var, delta=d, sigma_sq_source=src)
        used = p_var if sigma_sq == "variance" else p_bound
        return {"available": True, "used": sigma_sq, "with_bound": _params_dict(p_bound), "with_variance": _params_dict(p_var),
                "eps": used.eps, "N": used.N, "n_star": used.n_star, "step": used.step, "total_samples": used.total_samples,
                "sigma_sq": used.sigma_sq, "sigma_sq_source": used.sigma_sq_source,
                "rules": "eps = eta/(3 C_b), N = ceil(3 sigma^2/(2 mu0 eta)), n* = ceil((L0/mu0) log(3 L0 delta^2/(2 eta))), step 1/L0"}
    except ValueError as exc:
        return {"available": False, "reason": " ".join(str(exc).split())}


def _algorithm2(rho: Any, ks: Any, c: Any, d: float, eta: float, c_sigma: str, alg2_constants: Optional[Sequence[float]]) -> dict:
    """Algorithm 2's parameters (numerics.algorithms.algorithm2_parameters) with the ``c_sigma`` choice of C_sigma."""
    from numerics.algorithms import SECTION6_ALG2_CONSTANTS, algorithm2_parameters

    sec6 = tuple(float(v) for v in SECTION6_ALG2_CONSTANTS)
    cR, c1, ch_ = (tuple(alg2_constants) if alg2_constants is not None else sec6[:3])
    try:
        tau = c.tau_basin
        R = min(cR * eta ** (1.0 / (2 * KDE_S)), tau / 2.0)
        eps2 = eta / (4.0 * c.cb_bar_sup)
        K_min = abs(ks.k_star) - d
        b = np.linspace(rho.lo, rho.hi, 4001)
        formula = 2.0 * rho.hi**2 * float(np.max(rho.pdf(b))) / K_min**2
        measured, msrc = _c_sigma_variance(rho, ks.k_star, d, eps2, R, tau)
        options = {"variance": (measured, msrc), "formula": (formula, "2 b_max^2 ||rho||_inf / K_min^2 (leading term of prop:uniform-variance-bound)"),
                   "section6": (sec6[3], "C_sigma of section 6 (calibrated on D2)")}
        Cs, csrc = options[c_sigma]
        p2 = algorithm2_parameters(eta, s=KDE_S, c_R=cR, c_1=c1, C_sigma=Cs, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, tau=tau,
                                   delta=d, k_center=ks.k_star)
        sd = float(rho.std())
        h_pred = ch_ * sd * (math.log(p2.n1) / p2.n1) ** (1.0 / (2 * KDE_S + 1))
        return {"available": True, **_params_dict(p2), "c_h": ch_, "C_sigma_source": csrc,
                "C_sigma_options": {k: v[0] for k, v in options.items()},
                "constants_source": "c_R, c_1, c_h " + ("given" if alg2_constants is not None else "of section 6 (calibrated on D2)"),
                "tau_source": "tau over N_delta (lem:uniform-PL-constant(a))", "cb_bar_source": "sup over N_delta (section 5.2)",
                "h_rule": f"h = c_h * stdev(B_1..B_n1) * (log n1/n1)^(1/{2 * KDE_S + 1})", "h_at_population_stdev": h_pred,
                "rules": "R = min(c_R eta^(1/2s), tau/2), eps = eta/(4 C_b), n1 = ceil(c_1 eta^(-(2s+1)/2s)), "
                         "N = ceil(2 C_sigma/(mu0 R eta)), n* = ceil((L0/mu0) log(4 Delta_bar/eta)), Delta_bar = L0 delta^2/2"}
    except ValueError as exc:
        return {"available": False, "reason": " ".join(str(exc).split())}


def analyze(ch: Channel, eta: float = DEFAULT_ETA, *, delta: Optional[float] = None, sigma_sq: str = "variance",
            c_sigma: str = "variance", alg2_constants: Optional[Sequence[float]] = None, seed: int = 0,
            n_resamples: int = DEFAULT_RESAMPLES) -> ChannelReport:
    """K*, its enclosure, the recommended delta, the local constants and both algorithms' parameters.

    ``sigma_sq``: "variance" (sup over N_delta of the exact Var[psi~], a valid sigma^2 in the proof of
    thm:sample-complexity-density-known) or "bound" (the literal sigma_star^2 of eq. sigma2_bound);
    both parameter sets are reported, this one is the one ``learn`` runs.  ``c_sigma``: "variance"
    (measured, see _c_sigma_variance), "formula" (the leading term 2 b_max^2 ||rho||_inf / K_min^2 of
    prop:uniform-variance-bound) or "section6" (the calibrated value of section 6).
    ``alg2_constants``: (c_R, c_1, c_h); default: section 6's.  A channel estimated from data
    (``ch.gains``) gets 95% intervals (:mod:`verify.channel.robust`, ``n_resamples`` bootstrap
    resamples from ``seed``) and parameters chosen to hold over them (:data:`~verify.channel.robust.ROBUST_RULE`).
    """
    import numerics
    from numerics.validation import check_eta as _check_eta

    t0 = time.perf_counter()
    eta = _check_eta(eta)
    rho = ch.density
    try:
        ks = numerics.k_star(rho)
    except ValueError as exc:
        raise SpecError(f"channel {rho.name!r} has no principal-value optimum K*: {exc}") from None
    enc = _enclosure(ch, ks)
    if delta is None:
        dchoice, c = recommend_delta(rho, ks)
    else:
        d_max = min(ks.k_star + 1.0 / rho.lo, -1.0 / rho.hi - ks.k_star)
        try:
            c = numerics.local_constants(rho, delta)
        except ValueError as exc:
            raise SpecError(f"--delta: {exc}") from None
        dchoice = DeltaChoice(float(delta), d_max, True, "given by --delta", ())
    unc = None
    if ch.gains is not None:
        from verify.channel.robust import robust_choice

        dchoice, c, unc = robust_choice(rho, ks, dchoice, c, seed=seed, n_resamples=n_resamples, given=delta is not None)
    d = dchoice.delta
    alg1 = _algorithm1(rho, ks, c, d, eta, sigma_sq)
    alg2 = _algorithm2(rho, ks, c, d, eta, c_sigma, alg2_constants)
    settings = {"eta": eta, "sigma_sq": sigma_sq, "c_sigma": c_sigma, "s": KDE_S}
    if unc is not None:
        settings = {**settings, "bootstrap_seed": seed, "n_resamples": n_resamples}
    return ChannelReport(ch, eta, ks, enc, dchoice, c, alg1, alg2, None, time.perf_counter() - t0, settings, unc)
