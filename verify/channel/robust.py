r"""Parameters that hold over the uncertainty of a channel estimated from data (``verify channel --gains-file``).

:func:`robust_choice` takes the estimate's answer (K*, H(K*), the recommended delta and the local
constants of :func:`verify.channel.analysis.recommend_delta`) and the 95% intervals of
:mod:`verify.channel.uncertainty`, and applies :data:`ROBUST_RULE`:

1. the basin N_delta = [K_hat - delta, K_hat + delta] is widened until it contains the whole 95%
   bootstrap interval of K* (delta = max(delta_rule, largest distance from K_hat to an end of the
   interval)), so the learner's start and the true K* are both in it whenever the interval covers K*;
2. the local constants on that basin are taken at the conservative end of their 95% intervals
   (same resamples): mu0 -> min(mu0 of the estimate, lower end), L0 and C_b -> max(estimate, upper end);
   Algorithms 1 and 2 are parametrised with these;
3. a warning is raised when the interval is too wide for the parameters to mean anything:
   the lower end of mu0 is <= 0 (no PL constant over the interval: the estimate's mu0 is used and the
   parameters do **not** hold over the interval), the H(K*) interval spans more than a factor
   :data:`MAX_H_RATIO`, or the K* interval reaches half-way to a pole limit (d_max/2).

Example
-------
>>> ROBUST_RULE.startswith("delta = max(")
True
"""

from __future__ import annotations

import dataclasses
from typing import Any

from verify.channel.uncertainty import QuantityInterval, basin_intervals, bootstrap_uncertainty

__all__ = ["ROBUST_RULE", "MAX_H_RATIO", "robust_choice"]

MAX_H_RATIO = 4.0
ROBUST_RULE = ("delta = max(delta of the rule on the estimate, max |K_hat - end of the 95% K* interval|) so N_delta contains "
               "the K* interval; mu0 = min(estimate, 95% lower end), L0 and C_b = max(estimate, 95% upper end) over that N_delta")


def _q(q: QuantityInterval) -> dict:
    return {"estimate": q.estimate, "bootstrap": list(q.bootstrap), "asymptotic": list(q.asymptotic),
            "bootstrap_sd": q.bootstrap_sd, "asymptotic_sd": q.asymptotic_sd}


def robust_choice(rho: Any, ks: Any, dchoice: Any, c: Any, *, seed: int, n_resamples: int, given: bool) -> tuple[Any, Any, dict]:
    """(DeltaChoice, constants, uncertainty dict) by :data:`ROBUST_RULE`; ``given``: delta came from --delta (kept).
    ``dchoice`` is the estimate's :class:`~verify.channel.analysis.DeltaChoice`; the result is a copy with the new delta."""
    import numerics

    u = bootstrap_uncertainty(rho, estimates=(ks.k_star, ks.hessian, ks.j_star), seed=seed, n_resamples=n_resamples)
    k0, (klo, khi) = ks.k_star, u.k_star.bootstrap
    half = max(k0 - klo, khi - k0)
    d_max = dchoice.d_max
    warnings = []
    delta = dchoice.delta
    if not given and half > delta:
        delta = min(half, 0.95 * d_max)
        warnings.append(f"the 95% K* interval is wider than the recommended basin: delta widened from {dchoice.delta:.4g} "
                        f"to {delta:.4g} so that N_delta contains it")
    if half >= 0.5 * d_max:
        warnings.append(f"the 95% K* interval reaches half-way to the pole limits (d_max = {d_max:.4g}): more data is needed")
    c_est = numerics.local_constants(rho, delta) if delta != c.delta else c
    b = basin_intervals(u, delta)
    mu0 = min(c_est.mu0, b["mu0"][0])
    L0 = max(c_est.L0, b["L0"][1])
    cb = max(c_est.cb_bar_sup, b["cb_bar_sup"][1])
    hold = True
    if not mu0 > 0:
        warnings.append(f"the 95% lower end of mu0 over N_delta is {b['mu0'][0]:.3g} <= 0: no PL constant holds over the interval; "
                        f"the parameters below use the estimate's mu0 = {c_est.mu0:.4g} and do NOT hold over it")
        mu0, hold = c_est.mu0, False
    hlo, hhi = u.hessian.bootstrap
    if not (hlo > 0 and hhi / hlo <= MAX_H_RATIO):
        warnings.append(f"the 95% interval of H(K*) is [{hlo:.3g}, {hhi:.3g}], wider than a factor {MAX_H_RATIO:g}: "
                        "the step 1/L0 and the iteration counts are set by its worst end")
    if u.no_root:
        warnings.append(f"{u.no_root} of {u.n_resamples} resamples have no PV root near K_hat (dropped from the intervals)")
    c_used = dataclasses.replace(c_est, mu0=float(mu0), L0=float(L0), cb_bar_sup=float(cb), pl_holds=bool(mu0 > 0))
    rule = dchoice.rule if given else ROBUST_RULE
    choice = dataclasses.replace(dchoice, delta=float(delta), rule=rule)
    info = {"level": u.level, "method": u.method, "n_resamples": u.n_resamples, "seed": u.seed, "no_root": u.no_root,
            "held_fixed": "bandwidth h and support at their full-sample values",
            "asymptotic_method": "delta method of eq. plug-and-solve-ift: sd(K_hat) = sd(phi_{K*,h}(B))/(Z H sqrt(n))",
            "k_star": _q(u.k_star), "hessian": _q(u.hessian), "j_star": _q(u.j_star),
            "basin": {"delta": float(delta), **{k: list(v) for k, v in b.items()}},
            "delta_rule_on_estimate": dchoice.delta, "delta_used": float(delta), "rule": ROBUST_RULE,
            "constants_estimate": {"mu0": c_est.mu0, "L0": c_est.L0, "cb_bar_sup": c_est.cb_bar_sup},
            "constants_used": {"mu0": float(mu0), "L0": float(L0), "cb_bar_sup": float(cb)},
            "parameters_hold_over_interval": hold, "meaningful": not any(w.startswith(("the 95% lower", "the 95% interval of H",
                                                                                       "the 95% K* interval reaches")) for w in warnings),
            "warnings": warnings, "_u": u}
    return choice, c_used, info
