r"""Local constants on the basin N_delta = [K* - delta, K* + delta] (sections 3.3, 4.2, 5.2).

* mu0, L0: min and max of d²J_eps/dK²(K) over N_delta x [0, eps0] (lem:uniform-PL-constant(c)),
  on a grid refined by bounded Brent minimization;
* tau: the pole-to-edge margin tau(K) = min(b_sing - b_min, b_max - b_sing) at K* and its
  minimum over N_delta (lem:uniform-PL-constant(a): b_sing(N_delta) ⊂ [b_min + tau, b_max - tau]);
* C̄_b: the bias coefficient pi rho(b_sing(K))/|K| — as the sup over N_delta that section 5.2
  defines for Algorithm 1, and at K* (prop:properties-J-epsilon(c), section 6);
* sigma_star²(N_delta): sup over N_delta of the bound eq. (sigma2_bound),
  M_S(K)² Pr(B in S_K) + sup_{A_K} |b/(1+bK)|², with M_S(K) = ||h'||_inf / (|K| rho_min(K))
  (prop:unbiased-variance-psi-tilde(c)-(e)); ||h'||_inf over the whole support, as printed;
* L0 = inf when N_delta contains a gain whose pole sits on a kink of rho (D4: K = -1), where the
  finite-part Hessian diverges logarithmically;
* pl_holds: whether the conclusion of lem:uniform-PL-constant holds there (mu0 > 0).

Example
-------
>>> import numerics
>>> c = numerics.local_constants(numerics.paper_density("D2"), 0.14)
>>> c.tau_basin < c.tau_kstar, c.pl_holds
(True, True)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

from numerics.channel.density import Density, check_density
from numerics.optimum import k_star
from numerics.objective import hessian
from numerics.validation import check_eps, check_positive

__all__ = ["local_constants", "LocalConstants", "pole_margin", "bias_coefficient", "sigma_star_sq_bound"]

#: gains per grid over N_delta (then refined by Brent)
GRID = 161
#: eps values (besides 0) on which mu0, L0 are scanned when eps0 > 0
EPS_GRID = 24


@dataclass(frozen=True)
class LocalConstants:
    """Local constants of N_delta; see the module docstring for each definition."""

    rho_name: str
    k_star: float
    delta: float
    eps0: float
    mu0: float
    mu0_at: tuple[float, float]
    L0: float
    L0_at: tuple[float, float]
    tau_kstar: float
    tau_basin: float
    cb_bar_sup: float
    cb_bar_kstar: float
    sigma_star_sq: float
    sigma_star_sq_kstar: float
    pl_holds: bool

    @property
    def condition_number(self) -> float:
        return self.L0 / self.mu0


def pole_margin(rho: Density, K: np.ndarray | float) -> np.ndarray:
    """tau(K) = min(b_sing(K) - b_min, b_max - b_sing(K)) (SM6 "Basin geometry"); negative if outside."""
    b = -1.0 / np.asarray(K, dtype=float)
    return np.minimum(b - rho.lo, rho.hi - b)


def bias_coefficient(rho: Density, K: np.ndarray | float) -> np.ndarray:
    """pi rho(b_sing(K)) / |K| (prop:properties-J-epsilon(c))."""
    K = np.asarray(K, dtype=float)
    return np.pi * rho.pdf(-1.0 / K) / np.abs(K)


def _h_prime_sup(rho: Density) -> float:
    b = np.unique(np.concatenate([np.linspace(rho.lo, rho.hi, 20001), np.asarray(rho.kinks)]))
    hp = rho.pdf(b) + b * rho.dpdf(b)
    # one-sided values at the kinks
    for c in rho.kinks:
        for x in (c - 1e-12, c + 1e-12):
            hp = np.append(hp, float(rho.pdf(np.array(x)) + x * rho.dpdf(np.array(x))))
    return float(np.max(np.abs(hp)))


def sigma_star_sq_bound(rho: Density, K: np.ndarray | float) -> np.ndarray:
    """The right side of eq. (sigma2_bound) for poles inside: M_S(K)² Pr(S_K) + sup_{A_K} |b/(1+bK)|²."""
    K = np.atleast_1d(np.asarray(K, dtype=float))
    bs = -1.0 / K
    dK = pole_margin(rho, K)
    if np.any(dK <= 0):
        raise ValueError("sigma_star_sq_bound needs poles strictly inside the support (Case 1 of def:symmetric-pairing-estimator)")
    hsup = _h_prime_sup(rho)
    s = np.linspace(0.0, 1.0, 2001)[None, :] * dK[:, None]
    rmin = np.min(0.5 * (rho.pdf(bs[:, None] + s) + rho.pdf(bs[:, None] - s)), axis=1)
    MS = hsup / (np.abs(K) * rmin)
    prob = rho.cdf(bs + dK) - rho.cdf(bs - dK)
    # A_K lies beyond S_K on the far side; |b/(K(b - b_s))| is largest at its inner edge
    left_far = (bs - rho.lo) > (rho.hi - bs)
    edge = np.where(left_far, bs - dK, bs + dK)
    empty = np.isclose(bs - rho.lo, rho.hi - bs, rtol=0, atol=1e-15)
    supA = np.where(empty, 0.0, np.abs(edge) / (np.abs(K) * dK))
    return MS**2 * prob + supA**2


def _safe_hessian(rho: Density, k: float, e: float) -> float:
    """d²J_eps/dK²(k); a pole exactly on a kink has no finite-part Hessian, so nudge k by one ulp."""
    try:
        return float(hessian(rho, k, e))
    except ValueError:
        return float(hessian(rho, np.nextafter(k, 0.0), e))


def _hessian_extremes(rho: Density, Kg: np.ndarray, eps_list: list[float]) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """((min, K, eps), (max, K, eps)) of the Hessian over the grid Kg x eps_list, each grid extreme
    refined by bounded Brent minimization between its grid neighbours."""
    best_min = (np.inf, 0.0, 0.0)
    best_max = (-np.inf, 0.0, 0.0)
    for e in eps_list:
        Hg = np.asarray(hessian(rho, Kg, e))
        i, j = int(np.argmin(Hg)), int(np.argmax(Hg))
        for idx, sign in ((i, 1.0), (j, -1.0)):
            a = Kg[max(idx - 1, 0)]
            b = Kg[min(idx + 1, len(Kg) - 1)]
            if b > a:
                res = scipy.optimize.minimize_scalar(lambda k: sign * _safe_hessian(rho, k, e), bounds=(a, b), method="bounded", options={"xatol": 1e-12})
                val = sign * res.fun
                kk = float(res.x)
            else:
                val, kk = float(Hg[idx]), float(Kg[idx])
            cand = min(val, float(Hg[idx])) if sign > 0 else max(val, float(Hg[idx]))
            kk = kk if cand == val else float(Kg[idx])
            if sign > 0 and cand < best_min[0]:
                best_min = (cand, kk, e)
            if sign < 0 and cand > best_max[0]:
                best_max = (cand, kk, e)
    return best_min, best_max


def _bias_coefficient_sup(rho: Density, Kg: np.ndarray) -> float:
    """sup over the grid of pi rho(b_sing)/|K|, refined by bounded Brent around the grid maximum."""
    cb = np.asarray(bias_coefficient(rho, Kg))
    ic = int(np.argmax(cb))
    a, b = Kg[max(ic - 1, 0)], Kg[min(ic + 1, len(Kg) - 1)]
    res = scipy.optimize.minimize_scalar(lambda k: -float(bias_coefficient(rho, k)), bounds=(a, b), method="bounded", options={"xatol": 1e-12})
    return max(float(cb[ic]), -float(res.fun))


def _check_delta(rho: Density, K0: float, delta: float) -> None:
    """delta must keep every pole of N_delta strictly inside the support."""
    dmax = min(K0 - (-1.0 / rho.lo), (-1.0 / rho.hi) - K0)
    if delta >= dmax:
        raise ValueError(
            f"delta must lie in (0, {dmax:.6g}) for {rho.name}: N_delta = [K* - delta, K* + delta] must keep the "
            f"pole b_sing(K) inside ({rho.lo}, {rho.hi}) (lem:uniform-PL-constant(a)); got delta = {delta!r}"
        )


def local_constants(rho: Density, delta: float, eps0: float = 0.0) -> LocalConstants:
    """mu0, L0, tau, C̄_b, sigma_star² on N_delta = [K* - delta, K* + delta] (and eps in [0, eps0]).

    delta must keep every pole of N_delta strictly inside the support (else ValueError with the
    valid range).  mu0/L0 are the extreme Hessian values over the grid, refined by Brent.
    """
    rho = check_density(rho)
    delta = check_positive("delta", delta)
    eps0 = check_eps(eps0, "eps0")
    K0 = k_star(rho).k_star
    _check_delta(rho, K0, delta)
    lo_k, hi_k = K0 - delta, K0 + delta
    Kg = np.linspace(lo_k, hi_k, GRID)
    Kg = Kg[~np.isin(-1.0 / Kg, rho.kinks)]
    eps_list = [0.0] + (list(np.geomspace(eps0 * 1e-6, eps0, EPS_GRID)) if eps0 > 0 else [])
    best_min, best_max = _hessian_extremes(rho, Kg, eps_list)
    for c in rho.kinks:
        kc = -1.0 / c
        if lo_k <= kc <= hi_k:
            # g = 2b rho + b^2 rho' jumps at the kink: the finite-part Hessian grows like
            # |jump| log(1/|K - kc|) / K^2 as the pole approaches it, so sup = +inf
            best_max = (np.inf, kc, 0.0)
    sig = sigma_star_sq_bound(rho, Kg)
    return LocalConstants(
        rho_name=rho.name,
        k_star=K0,
        delta=delta,
        eps0=eps0,
        mu0=best_min[0],
        mu0_at=(best_min[1], best_min[2]),
        L0=best_max[0],
        L0_at=(best_max[1], best_max[2]),
        tau_kstar=float(pole_margin(rho, K0)),
        tau_basin=float(min(pole_margin(rho, lo_k), pole_margin(rho, hi_k))),
        cb_bar_sup=_bias_coefficient_sup(rho, Kg),
        cb_bar_kstar=float(bias_coefficient(rho, K0)),
        sigma_star_sq=float(np.max(sig)),
        sigma_star_sq_kstar=float(sigma_star_sq_bound(rho, K0)[0]),
        pl_holds=bool(best_min[0] > 0),
    )
