"""Constants of the variance bound of prop:unbiased-variance-psi-tilde(c),(d): M_S, rho_min, sigma^2 bound.

    M_S(K) = ||h'||_inf / (|K| rho_min(K)),  h = b rho,  rho_min = min_{|s|<=delta_K} (rho(b_s+s) + rho(b_s-s))/2,
    sigma^2(K) <= M_S^2 Pr(B in S_K) + sup_{A_K} |b/(1+bK)|^2           (eq. tildepsi_bound, eq. sigma2_bound).

Sup/min by a grid (plus the kinks and their reflections) refined by golden section
(:func:`paired_bounds`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable, Sequence

import numpy as np

from numerics.estimators.checks import support_of
from numerics.estimators.pairing import pairing_zone
from numerics.validation import check_gain

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density

__all__ = ["PairedBounds", "paired_bounds"]


@dataclass(frozen=True)
class PairedBounds:
    """Constants of prop:unbiased-variance-psi-tilde(c),(d) at one gain K.

    ``h_prime_sup`` = ||h'||_inf with h = b rho, over the support (``h_prime_over="support"``, the
    paper's ||h'||_inf) or over S_K (the sharper value the mean-value argument needs);
    ``rho_min`` = min_{|s|<=delta_K} (rho(b_s+s) + rho(b_s-s))/2; ``M_S`` = h_prime_sup/(|K| rho_min)
    (eq. tildepsi_bound; inf if rho_min = 0); ``prob_S`` = Pr(B in S_K); ``sup_A`` =
    sup_{A_K} |b/(1+bK)| (0 if A_K is empty); ``sigma2_bound`` = M_S^2 prob_S + sup_A^2 (eq. sigma2_bound).
    Case 2 (pole outside the open support): M_S, rho_min = nan, prob_S = 0 and
    sigma2_bound = sup_supp |b/(1+bK)|^2.

    Note: sup_A jumps to 0 when the pole reaches the midpoint of the support (A_K becomes empty,
    while the sup over a shrinking A_K stays near b/(|K| delta_K)); so eq. (sigma2_bound) is not
    continuous in K there, contrary to the continuity invoked in the proof of part (e) (its
    conclusion, a finite sup over N_delta, is unaffected).  A_K narrower than 1e-14 (b_max - b_min)
    is treated as empty.
    """

    K: float
    b_sing: float
    delta_K: float
    case: int
    h_prime_over: str
    h_prime_sup: float
    rho_min: float
    M_S: float
    prob_S: float
    sup_A: float
    sigma2_bound: float


_EMPTY_A = 1e-14  # A_K of width <= this fraction of the support is treated as empty (rounding of -1/K)
_GRID = 4001  # grid points for sup/min searches before golden-section refinement
_GOLDEN_ITERS = 80  # golden-section steps: bracket shrinks by 0.618^80 ~ 1e-17


def _refined_extreme(f: Callable[[np.ndarray], np.ndarray], a: float, b: float, special: Sequence[float], maximize: bool) -> float:
    """max (or min) of a piecewise-smooth f on [a, b]: grid + listed points + golden refinement."""
    if not b > a:
        return float(f(np.array([a]))[0])
    x = np.unique(np.concatenate([np.linspace(a, b, _GRID), [p for p in special if a <= p <= b]]))
    y = f(x)
    sgn = 1.0 if maximize else -1.0
    i = int(np.argmax(sgn * y))
    best = float(y[i])
    lo_, hi_ = x[max(i - 1, 0)], x[min(i + 1, x.size - 1)]
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = hi_ - g * (hi_ - lo_), lo_ + g * (hi_ - lo_)
    fc, fd = sgn * float(f(np.array([c]))[0]), sgn * float(f(np.array([d]))[0])
    for _ in range(_GOLDEN_ITERS):
        if fc > fd:
            hi_, d, fd = d, c, fc
            c = hi_ - g * (hi_ - lo_)
            fc = sgn * float(f(np.array([c]))[0])
        else:
            lo_, c, fc = c, d, fd
            d = lo_ + g * (hi_ - lo_)
            fd = sgn * float(f(np.array([d]))[0])
    cand = sgn * max(fc, fd)
    return max(best, cand) if maximize else min(best, cand)


def _abs_h_prime(rho: "Density") -> Callable[[np.ndarray], np.ndarray]:
    """|h'| = |rho + b rho'| with the larger one-sided value at each kink."""
    kinks = np.asarray(rho.kinks, dtype=float)
    nudge = 1e-12 * (rho.hi - rho.lo)

    def f(x: np.ndarray) -> np.ndarray:
        val = np.abs(rho.pdf(x) + x * rho.dpdf(x))
        if kinks.size:
            at = np.isin(x, kinks)
            if np.any(at):
                xl = x[at] - nudge
                val[at] = np.maximum(val[at], np.abs(rho.pdf(xl) + xl * rho.dpdf(xl)))
        return val

    return f


def paired_bounds(rho: "Density", K: Any, h_prime_over: str = "support") -> PairedBounds:
    """M_S(K), rho_min(K) and the variance bound eq. (sigma2_bound) of prop:unbiased-variance-psi-tilde.

    Sup/min by a 4001-point grid (plus kinks and their reflections) refined by golden section.

    >>> import numerics
    >>> pb = paired_bounds(numerics.paper_density("D1"), -1.0)
    >>> pb.M_S, pb.rho_min, pb.delta_K
    (1.0, 1.0, 0.5)
    """
    if h_prime_over not in ("support", "S_K"):
        raise ValueError(f"h_prime_over must be 'support' or 'S_K', got {h_prime_over!r}")
    k_arr = check_gain(K)
    if k_arr.size != 1:
        raise ValueError(f"paired_bounds takes one gain K (a float), got an array of shape {k_arr.shape}")
    k = float(k_arr.ravel()[0])
    lo, hi = support_of(rho)
    bs, delta, case1 = (float(v) for v in pairing_zone(k, (lo, hi)))
    kinks = list(rho.kinks)
    if not case1:
        with np.errstate(divide="ignore"):
            ends = np.abs(np.array([lo, hi]) / (1.0 + np.array([lo, hi]) * k))
        sup = float(np.max(ends))  # b/(1+bK) is monotone on the support (derivative 1/(1+bK)^2)
        return PairedBounds(k, bs, 0.0, 2, h_prime_over, math.nan, math.nan, math.nan, 0.0, sup, sup**2)
    hp = _abs_h_prime(rho)
    a_, b_ = (lo, hi) if h_prime_over == "support" else (bs - delta, bs + delta)
    h_sup = _refined_extreme(hp, a_, b_, [lo, hi, *kinks], maximize=True)

    def avg(s: np.ndarray) -> np.ndarray:
        return 0.5 * (rho.pdf(np.clip(bs + s, lo, hi)) + rho.pdf(np.clip(bs - s, lo, hi)))

    special = [0.0, delta] + [abs(x - bs) for x in kinks]
    r_min = max(_refined_extreme(avg, 0.0, delta, special, maximize=False), 0.0)
    m_s = math.inf if r_min == 0.0 else h_sup / (abs(k) * r_min)
    prob = float(rho.cdf(bs + delta) - rho.cdf(bs - delta))
    # A_K is the longer side; |b/(1+bK)| = (b_s + s)/(|K| |s|) decreases away from the pole.
    # A_K narrower than _EMPTY_A (pole at the midpoint up to the rounding of -1/K) counts as empty:
    # the sup over a sliver of A_K does not tend to 0 as the sliver closes (see PairedBounds).
    gap = (hi - bs) - (bs - lo)
    if abs(gap) <= _EMPTY_A * (hi - lo):
        edge = None
    else:
        edge = bs + delta if gap > 0 else bs - delta
    sup_a = 0.0 if edge is None else abs(edge / (abs(k) * delta))
    return PairedBounds(k, bs, delta, 1, h_prime_over, h_sup, r_min, m_s, prob, sup_a, m_s**2 * prob + sup_a**2)


