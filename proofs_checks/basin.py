r"""The basin N_delta and the paper's constants on it, shared by the numeric proof steps.

For a paper density ("D1", "D2", "D3") :func:`setup` computes K* (numerics.k_star), the grid of
gains on N_delta = [K* - delta, K* + delta] (delta = 0.14, plus the gain whose pole is the support
midpoint when it lies in N_delta: there D2's rho_min(K) = 0), and the norms entering the paper's
constants:

* tau = min_{N_delta} min(b_sing - b_min, b_max - b_sing) (the largest tau of lem:uniform-PL-constant(a)),
  R = tau/2, I = [b_min + tau/2, b_max - tau/2], K_min = |K*| - delta;
* rho_min(K) = min_{|s|<=delta_K} (rho(b_s+s)+rho(b_s-s))/2 (prop:unbiased-variance-psi-tilde(c));
  the KDE lemmas use rho_min := min_I rho (<= min over S_K(R) for every K of N_delta) and report
  the literal inf_{N_delta} rho_min(K) (0 for D2);
* g = 2 b rho + b^2 rho' (Appendix A) and its derivatives, h = b rho, mu0, L0 (numerics.local_constants).

Tolerances shared by the steps are here, each with its reason.

Example
-------
>>> st = setup("D2")
>>> st.gains.size, round(st.R, 6) == round(st.tau / 2, 6)
(10, True)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Optional

import numpy as np
import scipy  # its submodules (optimize, integrate, special, stats) load on first use: 0.3-0.6 s of every start

import numerics
from numerics.basin import pole_margin

__all__ = [
    "DELTA",
    "EPS_GRID",
    "EPS0",
    "N1_GRID",
    "N_GAINS",
    "KDE_SEED",
    "S_ORDER",
    "BOUND_RTOL",
    "INTEGRAL_RTOL",
    "PARITY_RTOL",
    "QUAD_ABS",
    "POINT_RTOL",
    "KDE_PANELS",
    "MOMENTS_KDE_RTOL",
    "Setup",
    "setup",
    "DENSITY_INDEX",
    "rho_dd",
    "rho_ddd",
    "hess_g",
    "hess_g1",
    "hess_g2",
    "rho_min_K",
    "psi",
    "psi_s",
    "zone",
    "k_eps_star",
]


#: half-width of N_delta (the brief; the section 6 basin)
DELTA = 0.14
#: eps values where eps enters a step
EPS_GRID = (1e-1, 1e-3, 1e-6)
#: eps_0 of lem:uniform-PL-constant for mu0/L0: the largest eps of the grid
EPS0 = 0.1
#: KDE sample sizes
N1_GRID = (1000, 10000, 100000)
#: gains per grid of N_delta
N_GAINS = 9
#: root of the KDE seeds (SeedSequence([KDE_SEED, density index, n1]))
KDE_SEED = 20240517
#: kernel order of the KDE (s = 2: the biweight, nonnegative)
S_ORDER = 2
#: a bound LHS <= RHS is accepted up to this relative slack: float64 rounding of both sides (~1e-15) and the
#: 1e-12 relative accuracy of the quadratures entering either side
BOUND_RTOL = 1e-9
#: identities between two quadratures of a bounded integrand (20-point graded Gauss-Legendre vs numerics):
#: both are good to ~1e-13 relative; 1e-10 leaves room for the cancellation in odd integrands
INTEGRAL_RTOL = 1e-10
#: an integral that vanishes by odd parity is compared with the integral of the absolute integrand
PARITY_RTOL = 1e-11
#: absolute floor of a quadrature bound whose right side can be 0 (D1: g'' = f'' = 0): the rule's rounding on
#: integrands of size <= 1/eps cancels to ~1e-12
QUAD_ABS = 1e-11
#: float64 identities evaluated pointwise (products and sums of O(1) numbers; eps-scale cancellations excluded)
POINT_RTOL = 1e-11
#: panels of a KDE integrand: at most h / KDE_PANELS wide (resolves the n1 kinks of rho_hat''; measured converged
#: to ~1e-11 against h/256 at n1 = 1e4)
KDE_PANELS = 32
#: numerics.estimator_moments with a KDE plug-in: its panels do not resolve rho_hat's kinks (measured 2.4e-7 relative
#: on E[psi~^2] and 4e-7 absolute on E[psi~] at n1 = 1e4); used where estimator_moments is the value side
MOMENTS_KDE_RTOL = 1e-5
#: the density index entering the KDE seeds
DENSITY_INDEX = {"D1": 1, "D2": 2, "D3": 3, "D4": 4, "SM5": 5}


@dataclass(frozen=True)
class Setup:
    """Per-density data: K*, N_delta grid, tau, R, I and the norms entering the paper's constants."""

    name: str
    rho: numerics.Density
    k_star: float
    b_star: float
    gains: np.ndarray
    tau: float
    R: float
    interval: tuple[float, float]
    k_min: float
    rho_max: float
    rho_inf_I: float
    drho_inf_I: float
    rho_min_I: float
    rho_min_literal: float
    h_prime_sup: float
    h_c1_I: float
    g_sup: float
    g1_sup: float
    g2_sup: float
    mu0: float
    L0: float
    H_star: float


def rho_dd(rho: numerics.Density, b: np.ndarray, d: float = 1e-5) -> np.ndarray:
    return (rho.dpdf(b + d) - rho.dpdf(b - d)) / (2 * d)


def rho_ddd(rho: numerics.Density, b: np.ndarray, d: float = 1e-3) -> np.ndarray:
    return (rho.dpdf(b + d) - 2 * rho.dpdf(b) + rho.dpdf(b - d)) / (d * d)


def hess_g(rho: numerics.Density, b: np.ndarray) -> np.ndarray:
    return 2 * b * rho.pdf(b) + b * b * rho.dpdf(b)


def hess_g1(rho: numerics.Density, b: np.ndarray) -> np.ndarray:
    return 2 * rho.pdf(b) + 4 * b * rho.dpdf(b) + b * b * rho_dd(rho, b)


def hess_g2(rho: numerics.Density, b: np.ndarray) -> np.ndarray:
    return 6 * rho.dpdf(b) + 6 * b * rho_dd(rho, b) + b * b * rho_ddd(rho, b)


def rho_min_K(rho: numerics.Density, K: float, radius: Optional[float] = None) -> float:
    """min_{|s| <= radius} (rho(b_s+s) + rho(b_s-s))/2; radius = delta_K (prop (c)) by default."""
    bs = -1.0 / K
    dk = min(bs - rho.lo, rho.hi - bs) if radius is None else radius
    s = np.linspace(0.0, dk, 4001)
    return float(np.min(0.5 * (rho.pdf(np.clip(bs + s, rho.lo, rho.hi)) + rho.pdf(np.clip(bs - s, rho.lo, rho.hi)))))


@lru_cache(maxsize=None)
def setup(name: str) -> Setup:
    """Constants of the paper for density ``name`` on N_delta (see the module docstring)."""
    rho = numerics.paper_density(name)
    ks = numerics.k_star(rho)
    K0 = float(ks.k_star)
    gains = np.linspace(K0 - DELTA, K0 + DELTA, N_GAINS)
    kmid = -2.0 / (rho.lo + rho.hi)
    if K0 - DELTA <= kmid <= K0 + DELTA:
        gains = np.sort(np.append(gains, kmid))
    tau = float(min(pole_margin(rho, K0 - DELTA), pole_margin(rho, K0 + DELTA)))
    R = tau / 2
    I = (rho.lo + tau / 2, rho.hi - tau / 2)
    bI = np.linspace(I[0], I[1], 8001)
    bs_ = np.linspace(rho.lo, rho.hi, 20001)
    bin_ = np.linspace(rho.lo + 2e-3, rho.hi - 2e-3, 20001)  # finite differences stay inside
    hp = np.abs(rho.pdf(bs_) + bs_ * rho.dpdf(bs_))
    hI = bI * rho.pdf(bI)
    hpI = rho.pdf(bI) + bI * rho.dpdf(bI)
    lc = numerics.local_constants(rho, DELTA, EPS0)
    return Setup(
        name=name, rho=rho, k_star=K0, b_star=float(ks.b_sing), gains=gains, tau=tau, R=R, interval=I,
        k_min=abs(K0) - DELTA,
        rho_max=float(np.max(rho.pdf(bs_))),
        rho_inf_I=float(np.max(rho.pdf(bI))),
        drho_inf_I=float(np.max(np.abs(rho.dpdf(bI)))),
        rho_min_I=float(np.min(rho.pdf(bI))),
        rho_min_literal=min(rho_min_K(rho, float(k)) for k in gains),
        h_prime_sup=float(np.max(hp)),
        h_c1_I=float(max(np.max(np.abs(hI)), np.max(np.abs(hpI)))),
        g_sup=float(np.max(np.abs(hess_g(rho, bs_)))),
        g1_sup=float(np.max(np.abs(hess_g1(rho, bin_)))),
        g2_sup=float(np.max(np.abs(hess_g2(rho, bin_)))),
        mu0=float(lc.mu0), L0=float(lc.L0), H_star=float(ks.hessian),
    )


def psi(b: np.ndarray, K: float, eps: float) -> np.ndarray:
    v = 1.0 + b * K
    return b * v / (v * v + eps * eps)


def psi_s(s: np.ndarray, K: float, eps: float) -> np.ndarray:
    """psi at b_s + s with 1 + bK = K s exactly."""
    bs = -1.0 / K
    return (bs + s) * K * s / (K * K * s * s + eps * eps)


def zone(st: Setup, K: float) -> tuple[float, float, float, float]:
    """(b_s, delta_K, s_minus, s_plus): the pole, the pairing radius and the distances to b_min, b_max."""
    bs = -1.0 / K
    return bs, min(bs - st.rho.lo, st.rho.hi - bs), bs - st.rho.lo, st.rho.hi - bs


@lru_cache(maxsize=None)
def k_eps_star(name: str, eps: float) -> tuple[float, float]:
    """(K_eps*, J_eps*) on N_delta: the root of dJ_eps/dK by Brent."""
    st = setup(name)
    f = lambda k: float(numerics.grad(st.rho, k, eps))  # noqa: E731
    k = scipy.optimize.brentq(f, st.k_star - DELTA, st.k_star + DELTA, xtol=1e-15, rtol=1e-15)
    return float(k), float(numerics.cost(st.rho, k, eps))
