"""Section 5.6 "Why this regularization": the three regularizations measured side by side near K*.

For each regularization and each value of its parameter (eps for Cauchy and Moreau, theta for the
risk-sensitive family) this measures, on one density:

* the bias at the optimum, min_K R_par(K) - J*, with the minimizer found by Brent on the
  regularized gradient over N_delta (Moreau too: Brent on the envelope's gradient (K - prox)/eps,
  so its minimum value -- J* in theory -- is measured, not evaluated at K* where it is J* by definition);
* the variance of its gradient estimator at the regularized optimum:
  Cauchy: Var[psi] (naive) and Var[psi~] (paired), by quadrature (numerics.estimator_moments);
  risk-sensitive: Var of the single-sample numerator |v|^theta B/v (infinite for theta <= 1/2
  with the pole inside), and the Monte-Carlo variance of the mini-batch ratio estimator;
  Moreau: the Monte-Carlo variance of the inner-SGD estimator (n_inner samples per gradient).

The Monte-Carlo parts are seeded (numpy SeedSequence).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

import numerics
from numerics.baselines.regularizations import (
    moreau_envelope,
    moreau_grad,
    moreau_stochastic_grad,
    risk_sensitive_cost,
    risk_sensitive_grad,
    risk_sensitive_numerator_second_moment,
    risk_sensitive_ratio_estimator,
)

__all__ = ["RegularizationComparison", "compare_regularizations", "cached_comparison", "plot_regularizations", "write_figures"]


@dataclass(frozen=True)
class RegularizationComparison:
    density: str
    k_star: float
    j_star: float
    eps: tuple[float, ...]
    cauchy_bias: tuple[float, ...]
    cauchy_var_naive: tuple[float, ...]
    cauchy_var_paired: tuple[float, ...]
    theta: tuple[float, ...]
    rs_bias: tuple[float, ...]
    rs_numerator_var: tuple[float, ...]  # inf where it diverges
    rs_ratio_var: tuple[float, ...]  # batch of RS_BATCH samples, Monte Carlo
    moreau_eps: tuple[float, ...]
    moreau_bias: tuple[float, ...]
    moreau_var: tuple[float, ...]  # inner SGD with MOREAU_INNER samples, Monte Carlo
    rs_batch: int
    moreau_inner: int
    seeds: int
    moreau_kmin: tuple[float, ...] = ()  # argmin of the envelope on N_delta (Brent on its gradient)


RS_BATCH = 64
MOREAU_INNER = 64


def _argmin(fn_grad, lo: float, hi: float) -> float:
    return float(scipy.optimize.brentq(fn_grad, lo, hi, xtol=1e-15, rtol=8.9e-16))


def compare_regularizations(name: str = "D2", *, quick: bool = True, seed: int = 0, delta: float = 0.14) -> RegularizationComparison:
    rho = numerics.paper_density(name)
    ks = numerics.k_star(rho)
    K0, J0 = ks.k_star, ks.j_star
    lo, hi = K0 - delta, K0 + delta
    eps_grid = (1e-1, 1e-2, 1e-3) if quick else (1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 1e-4)
    theta_grid = (1.0, 0.75, 0.5, 0.1, 1e-2) if quick else (2.0, 1.0, 0.75, 0.6, 0.5, 0.25, 0.1, 1e-2, 1e-3)
    n_seeds = 200 if quick else 2000
    ss = np.random.SeedSequence(seed)
    rng_rs, rng_mo = (np.random.Generator(np.random.PCG64(c)) for c in ss.spawn(2))

    cb, vn, vp = [], [], []
    for e in eps_grid:
        k = _argmin(lambda x: float(numerics.grad(rho, x, e)), lo, hi)
        cb.append(float(numerics.cost(rho, k, e)) - J0)
        vn.append(float(numerics.estimator_moments("naive", rho, k, e).variance))
        vp.append(float(numerics.estimator_moments("paired", rho, k, e).variance))

    rb, rn, rr = [], [], []
    B = rho.sample(rng_rs, (n_seeds, RS_BATCH))
    for th in theta_grid:
        k = _argmin(lambda x: float(risk_sensitive_grad(rho, x, th)), lo, hi)
        rb.append(float(risk_sensitive_cost(rho, k, th)) - J0)
        try:
            m2 = float(risk_sensitive_numerator_second_moment(rho, k, th))
            num_mean = float(risk_sensitive_grad(rho, k, th)) * math.exp(th * float(risk_sensitive_cost(rho, k, th)))
            rn.append(m2 - num_mean**2)
        except ValueError:
            rn.append(math.inf)
        rr.append(float(np.var(risk_sensitive_ratio_estimator(B, k, th), ddof=1)))

    mb, mv, mk = [], [], []
    Bm = rho.sample(rng_mo, (n_seeds, MOREAU_INNER))
    for e in eps_grid:
        km = _argmin(lambda x: float(moreau_grad(rho, x, e)), lo, hi)  # the envelope's minimizer, found, not assumed
        mk.append(km)
        mb.append(float(moreau_envelope(rho, km, e)) - J0)
        est = moreau_stochastic_grad(rho, K0, e, Bm)
        mv.append(float(np.var(est, ddof=1)))
    return RegularizationComparison(
        name, K0, J0, eps_grid, tuple(cb), tuple(vn), tuple(vp), theta_grid, tuple(rb), tuple(rn), tuple(rr),
        eps_grid, tuple(mb), tuple(mv), RS_BATCH, MOREAU_INNER, n_seeds, tuple(mk),
    )


def plot_regularizations(data: RegularizationComparison, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.loglog(data.eps, data.cauchy_bias, "o-", label="Cauchy  J_eps* - J*  (vs eps)")
    a.loglog(data.theta, data.rs_bias, "s-", label="risk-sensitive  beta* - J*  (vs theta)")
    a.loglog(data.eps, np.maximum(np.abs(data.moreau_bias), 1e-17), "^-", label="Moreau  J^M* - J*  (= 0; vs eps)")
    a.set_xlabel("regularization parameter")
    a.set_ylabel("bias at the optimum")
    a.set_title(f"{data.density}: bias at the optimum")
    a.legend(fontsize=7)
    b.loglog(data.eps, data.cauchy_var_naive, "o-", label="Cauchy naive psi")
    b.loglog(data.eps, data.cauchy_var_paired, "o--", label="Cauchy paired psi~")
    fin = [(t, v) for t, v in zip(data.theta, data.rs_numerator_var) if math.isfinite(v)]
    if fin:
        b.loglog(*zip(*fin), "s-", label="risk-sens. single-sample numerator (inf for theta<=1/2)")
    b.loglog(data.theta, data.rs_ratio_var, "s--", label=f"risk-sens. ratio, batch {data.rs_batch}")
    b.loglog(data.eps, data.moreau_var, "^-", label=f"Moreau inner SGD, {data.moreau_inner} samples")
    b.set_xlabel("regularization parameter")
    b.set_ylabel("gradient-estimator variance")
    b.set_title("estimator variance at the regularized optimum")
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def cached_comparison(ctx: Any, name: str = "D2") -> RegularizationComparison:
    """One :func:`compare_regularizations` per (density, mode, seed) shared by the claims of an audit."""
    return ctx.cached(("regularization_comparison", name, ctx.mode, ctx.seed),
                      lambda: compare_regularizations(name, quick=ctx.quick, seed=ctx.seed))


def write_figures(ctx: Any, outdir: str) -> list[str]:
    """Figure (``verify --figures DIR``): the comparison of the three regularizations, regularizations.png."""
    import os

    path = os.path.join(outdir, "regularizations.png")
    plot_regularizations(cached_comparison(ctx), path)
    return [path]
