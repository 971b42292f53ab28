"""The seeded KDEs of the KDE-dependent proof steps (lem:pointwise-bound-delta, prop:uniform-bias-bound,
prop:uniform-variance-bound, thm:total-sample-complexity-pl-basin).

rho_hat = order-2 (biweight) KDE with Algorithm 2's bandwidth from seeded samples
(SeedSequence([KDE_SEED, density index, n1])) of n1 in N1_GRID; nu, nu' = sup_I |rho_hat - rho|,
|rho_hat' - rho'| (numerics.kde.sup_errors on 8001 points), raised by :func:`nu_at` to the largest
error at every point where a step evaluates rho_hat, so a bound in nu, nu' is never undercut by the
grid.  A step is checked at the n1 where the event hypotheses (nu <= rho_min/4, nu <= nu') hold
(:func:`event_cases`); :func:`skipped` says where they fail.

Example
-------
>>> kde_case("D2", 100000).event
True
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from numerics.estimators import estimator_moments
from numerics.kde import KDE, algorithm2_bandwidth, kde, sup_errors
from proofs_checks.basin import DENSITY_INDEX, KDE_SEED, N1_GRID, S_ORDER, Setup, setup

__all__ = [
    "NO_EVENT",
    "seeded_kde",
    "KdeCase",
    "kde_case",
    "nu_at",
    "nu_on_pairs",
    "event_note",
    "event_cases",
    "skipped",
    "sk_points",
    "bias_gains",
    "plugin_moments",
]

#: the worst point reported by a KDE step when no n1 satisfies the event hypotheses (nothing to check)
NO_EVENT = (0.0, 1.0, "no n1 in the event")


@dataclass(frozen=True)
class KdeCase:
    n1: int
    est: KDE
    nu: float
    nu_prime: float
    event_rho_min: bool
    event_nu_le_nup: bool

    @property
    def event(self) -> bool:
        return self.event_rho_min and self.event_nu_le_nup


def seeded_kde(name: str, n1: int, *stream: int, c_h: float = 1.0) -> KDE:
    """The biweight KDE (order S_ORDER, Algorithm 2's bandwidth with constant c_h) of n1 samples of density ``name``
    drawn with SeedSequence([KDE_SEED, density index, n1, *stream])."""
    st = setup(name)
    rng = np.random.default_rng(np.random.SeedSequence([KDE_SEED, DENSITY_INDEX[name], n1, *stream]))
    x = st.rho.sample(rng, n1)
    return kde(x, algorithm2_bandwidth(x, S_ORDER, c_h), S_ORDER, support=st.rho.support)


@lru_cache(maxsize=None)
def kde_case(name: str, n1: int) -> KdeCase:
    st = setup(name)
    est = seeded_kde(name, n1)
    se = sup_errors(est, st.rho, st.interval, n_grid=8001)
    return KdeCase(n1, est, se.nu, se.nu_prime, bool(se.nu <= st.rho_min_I / 4), bool(se.nu <= se.nu_prime))


def nu_at(case: KdeCase, st: Setup, pts: np.ndarray) -> tuple[float, float]:
    """nu, nu' raised to the errors at the points a step evaluates (all in I)."""
    return (max(case.nu, float(np.max(np.abs(case.est.pdf(pts) - st.rho.pdf(pts))))),
            max(case.nu_prime, float(np.max(np.abs(case.est.dpdf(pts) - st.rho.dpdf(pts))))))


def nu_on_pairs(c: KdeCase, st: Setup, K: float, n: int = 401) -> tuple[float, float]:
    """nu, nu' raised (:func:`nu_at`) to the n points of S_K(R) (:func:`sk_points`) and their reflections 2 b_s - b."""
    b, _ = sk_points(st, K, n)
    return nu_at(c, st, np.concatenate([b, -2.0 / K - b]))


def event_note(name: str) -> str:
    st = setup(name)
    parts = []
    for n1 in N1_GRID:
        c = kde_case(name, n1)
        parts.append(f"n1={n1}: nu={c.nu:.3g} (<= rho_min/4={st.rho_min_I / 4:.3g}: {c.event_rho_min}), nu'={c.nu_prime:.3g} (nu <= nu': {c.event_nu_le_nup})")
    return "; ".join(parts)


def event_cases(name: str) -> list[KdeCase]:
    return [c for c in (kde_case(name, n1) for n1 in N1_GRID) if c.event]


def skipped(name: str) -> str:
    off = [n1 for n1 in N1_GRID if not kde_case(name, n1).event]
    return f"event fails (step not applicable) at n1 = {off}" if off else "event holds at every n1"


def sk_points(st: Setup, K: float, n: int = 201) -> tuple[np.ndarray, np.ndarray]:
    bs = -1.0 / K
    s = np.linspace(-st.R, st.R, n)
    return bs + s, s


def bias_gains(st: Setup) -> np.ndarray:
    return st.gains[:: max(1, len(st.gains) // 4)]


def plugin_moments(st: Setup, c: KdeCase, K: float, eps: float):
    return estimator_moments("plugin", st.rho, K, eps, rho_hat=c.est.pdf, R=st.R, tau=st.tau)
