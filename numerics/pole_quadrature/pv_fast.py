r"""The principal value of f/(1 + bK) with the pole inside, for f smooth between its kinks.

This is the eps = 0 Cauchy case of the parity shell (proof of Theorem 3.3, Appendix A) in the
form that needs no logarithmic panels where f is smooth:

* paired shell [0, r]:  (1/K) \int_0^r [f(b_s+s) - f(b_s-s)]/s ds, a bounded integrand
  (Gauss--Legendre; slots beyond a kink's distance keep the logarithmic map);
* remainder [r, D] on side sigma, when no kink separates it from the pole: the subtraction
  (sigma/K)[f(b_s) log(t1/r) + \int_r^{t1} (f(b_s+sigma t) - f(b_s))/t dt], again bounded;
* slots beyond a kink: f/(K sigma t), plain Gauss--Legendre when the slot [a, b] has b <= 2a
  (1/t is analytic well beyond it), logarithmic panels otherwise.

``m`` nodes per panel on the bounded pieces (exact when f is a polynomial of degree <= 2m: the bounded integrands then have degree <= 2m - 1)
and ``log_panel`` come from the caller; the rest of the rule from ``rule``.

Example
-------
>>> import numpy as np
>>> from numerics.pole_quadrature.pv_fast import pv_inside_fast
>>> from numerics.pole_quadrature.rules import DEFAULT_RULE
>>> K = np.array([-1.0 / 0.8])                                  # pole at b = 0.8 in [0.5, 1.5]
>>> r, D, side = np.array([0.3]), np.array([0.7]), np.array([1.0])
>>> one = lambda b: np.ones_like(b)
>>> val = pv_inside_fast(one, K, -1.0 / K, r, D, side, (), np.inf, 14, 1.0, DEFAULT_RULE)
>>> bool(abs(val[0] - np.log(0.7 / 0.3) / K[0]) < 1e-15)        # PV = log(D/r)/K
True
"""

from __future__ import annotations

import numpy as np

from numerics.pole_quadrature.distance import one_plus_cK
from numerics.pole_quadrature.rules import Rule
from numerics.pole_quadrature.slots import Phi, PhiFor, log_rows, plain_rows

__all__ = ["pv_inside_fast"]


def _paired_shell(pair_for: PhiFor, r: np.ndarray, kd: list[np.ndarray], lam: float, m: int,
                  log_panel: float, rule: Rule, total: np.ndarray) -> None:
    """total += (1/K) int_0^r [f(b_s+s) - f(b_s-s)]/s ds, slots cut at the kinks' distances."""
    pb = np.stack([np.zeros_like(r), *[np.clip(np.abs(x), 0.0, r) for x in kd], r], axis=1)
    if kd:
        pb = np.sort(pb, axis=1)
    total += plain_rows(pair_for, pb[:, 0], pb[:, 1], lam, m)
    for j in range(1, pb.shape[1] - 1):
        a, b = pb[:, j], pb[:, j + 1]
        at_pole = a == 0.0  # a kink exactly at the pole: this slot touches s = 0 (bounded integrand)
        if np.any(at_pole):
            total += plain_rows(pair_for, np.where(at_pole, a, b), b, lam, max(m, rule.panel_nodes))
        total += log_rows(pair_for, a, b, log_panel, rule)


def _blocked_by_kink(kd: list[np.ndarray], side: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Rows where a kink lies strictly between the pole and b_s + side * r."""
    blocked = np.zeros(side.shape, dtype=bool)
    for x in kd:
        off = x * side
        blocked |= (off > 0) & (off <= r)
    return blocked


def _subtracted_remainder(f: Phi, K: np.ndarray, bs: np.ndarray, r: np.ndarray, t1: np.ndarray, side: np.ndarray,
                          free: np.ndarray, has_kinks: bool, lam: float, m: int) -> np.ndarray:
    """(sigma/K)[f(b_s) log(t1/r) + int_r^t1 (f(b_s + sigma t) - f(b_s))/t dt] on the free rows."""
    bc, sc = bs[:, None], side[:, None]
    f0 = f(bs)

    def sub_for(rows):
        b_, s_, f_ = bc[rows], sc[rows], f0[rows][:, None]
        return lambda t: (f(b_ + s_ * t) - f_) / t

    part = plain_rows(sub_for, r, t1, lam, m)
    with np.errstate(divide="ignore"):
        part = part + (np.where(free, f0 * np.log(t1 / r), 0.0) if has_kinks else f0 * np.log(t1 / r))
    return side * part / K


def _kink_slots(one_for: PhiFor, ub: np.ndarray, blocked: np.ndarray, lam: float, log_panel: float,
                rule: Rule, total: np.ndarray) -> None:
    """total += int f/(K sigma t) over the remainder slots not covered by the subtraction."""
    for j in range(ub.shape[1] - 1):
        a, b = ub[:, j], ub[:, j + 1]
        use = blocked if j == 0 else np.ones(blocked.shape, dtype=bool)
        # a slot with b <= 2a keeps its distance from the pole: 1/t is analytic well beyond it (Bernstein
        # ellipse parameter >= 3 + sqrt 8), so plain Gauss-Legendre of f/(K sigma t) converges fast
        near = use & (b > 2.0 * a)
        far = use & ~near & (b > a)
        if np.any(far):
            total += plain_rows(one_for, np.where(far, a, 0.0), np.where(far, b, 0.0), lam, rule.far_slot_nodes)
        if np.any(near):
            total += log_rows(one_for, np.where(near, a, 0.0), np.where(near, b, 0.0), log_panel, rule)


def pv_inside_fast(f: Phi, K: np.ndarray, bs: np.ndarray, r: np.ndarray, D: np.ndarray, side: np.ndarray,
                   kinks: tuple[float, ...], lam: float, m: int, log_panel: float, rule: Rule) -> np.ndarray:
    r"""PV of f/(1+bK) with the pole inside, for f smooth between its kinks (eps = 0 fast path).

    ``bs`` the poles, ``r`` / ``D`` the nearer / farther endpoint distance, ``side`` the direction
    of the unpaired remainder; see the module docstring for the three pieces.
    """
    kc, bc, sc = K[:, None], bs[:, None], side[:, None]

    def pair_for(rows):
        k_, b_ = kc[rows], bc[rows]
        return lambda s: (f(b_ + s) - f(b_ - s)) / (k_ * s)

    def one_for(rows):
        k_, b_, s_ = kc[rows], bc[rows], sc[rows]
        return lambda t: f(b_ + s_ * t) / (k_ * s_ * t)

    total = np.zeros(K.shape)
    kd = [one_plus_cK(c, K) / K for c in kinks]  # c - b_sing, error-free (a rounded b_sing would shift the kink)
    _paired_shell(pair_for, r, kd, lam, m, log_panel, rule, total)
    ub = np.stack([r, *[np.clip(np.abs(x), r, D) for x in kd], D], axis=1)
    if kinks:
        ub = np.sort(ub, axis=1)
    blocked = _blocked_by_kink(kd, side, r)
    free = ~blocked
    if np.any(free):
        t1 = np.where(free, ub[:, 1], r) if kinks else ub[:, 1]
        total += _subtracted_remainder(f, K, bs, r, t1, side, free, bool(kinks), lam, m)
    _kink_slots(one_for, ub, blocked, lam, log_panel, rule, total)
    return total
