"""Single-sample gradient estimators of dJ_eps/dK: naive, symmetric-pairing, plug-in (section 4).

* naive (section 4.1):          psi(B; K, eps) = B (1+BK) / ((1+BK)^2 + eps^2)
* density-aware pairing (def:symmetric-pairing-estimator), b_s = b_sing(K) = -1/K:
  Case 1 (b_s in (b_min, b_max)): delta_K = min(b_s - b_min, b_max - b_s), S_K = [b_s - delta_K, b_s + delta_K],
  B_bar = 2 b_s - B and
        psi~(B) = (rho(B) psi(B) + rho(B_bar) psi(B_bar)) / (rho(B) + rho(B_bar))   on S_K,
        psi~(B) = psi(B)                                                             on A_K = supp \\ S_K;
  Case 2 (b_s not in the open support): psi~ = psi.
* plug-in (def:plug-in-symmetric-pairing-estimator): rho -> any density estimate rho_hat and
  delta_K -> a pairing radius R in (0, tau/2]:  S_K(R) = [b_s - R, b_s + R].

How psi~ is evaluated (numerically stable, algebraically identical to the definition)
------------------------------------------------------------------------------------
With B = b_s + s (so 1 + BK = Ks and B_bar = b_s - s) the definition equals eq. (tildepsi_s),
which we evaluate as the even part of psi plus the odd part times an O(s) weight difference:

    psi~ = psi_e(s) + D(s) psi_o(s),   psi_e = K s^2/(K^2 s^2 + eps^2),   psi_o = -s/(K^2 s^2 + eps^2),
    D(s) = (rho(b_s+s) - rho(b_s-s)) / (rho(b_s+s) + rho(b_s-s)) = 2 w_rho(B) - 1

(psi_e, psi_o are the parts used in the proof of prop:uniform-bias-bound).  The literal formula
adds two O(1/eps) terms that cancel to O(1): a rounding of 1e-16 in 1 + BK then costs an absolute
error ~ 1e-16 |B| / (1+BK)^2, i.e. O(1) at eps = 1e-8.  The form above has absolute error
~ 1e-16 / eps at worst (from D) and is exact when rho is symmetric about b_s.  The pole is the
float ``b_s = -1/K``; ``1 + BK`` is taken as ``K (B - b_s)`` so that B and B_bar see the same pole.

Zero denominators.  Where rho(B) + rho(B_bar) = 0 (both zero: e.g. D2 with b_s at the midpoint, at
the two edges of S_K -- a null set) we set D = 1, i.e. psi~(B) = psi(B); where only rho(B_bar) = 0
the formula itself gives psi(B).  The reflected point b_s - s is clipped to the support: rounding
can push it a few ulp past b_min/b_max when B sits on the far edge of S_K.

Plug-in radius outside the support.  def:plug-in-symmetric-pairing-estimator presumes
R <= tau/2 <= delta_K, so S_K(R) lies in the support.  If R > delta_K (or the pole is outside the
support) we pair on S_K(min(R, delta_K)) (and use psi when the pole is outside); with rho_hat = rho
this keeps the estimator unbiased (the unbiasedness proof of prop:unbiased-variance-psi-tilde(a)
works for any interval symmetric about b_s inside the support).

Example
-------
>>> import numerics
>>> from numerics.estimators import paired_psi, naive_psi
>>> d1 = numerics.paper_density("D1")
>>> round(float(paired_psi(1.0 + 1e-9, -1.0, 1e-8, d1)), 6)    # bounded at the pole ...
-0.009901
>>> bool(abs(naive_psi(1.0 + 1e-9, -1.0, 1e-8)) > 1e6)         # ... where psi is O(1/eps)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable, Optional, Sequence, Union

import numpy as np

from numerics.validation import check_eps, check_finite_array, check_gain, check_int_at_least, check_positive

if TYPE_CHECKING:  # pragma: no cover
    from numerics.channel import Density

__all__ = [
    "SUPPORT_SLACK",
    "naive_psi",
    "paired_psi",
    "plugin_paired_psi",
    "pairing_zone",
    "pairing_weight",
    "weight_discrepancy",
    "PairedBounds",
    "paired_bounds",
    "EstimatorMoments",
    "estimator_moments",
]

#: samples may exceed the support by this fraction of (b_max - b_min): gains recovered from
#: closed-loop transitions carry a relative rounding error of a few 1e-16 (numerics.closed_loop).
SUPPORT_SLACK = 1e-12

DensityLike = Union["Density", Callable[[np.ndarray], Any]]


# ---------------------------------------------------------------- validation
def _support_of(rho: Any) -> tuple[float, float]:
    if hasattr(rho, "support"):
        return float(rho.lo), float(rho.hi)
    raise ValueError(f"rho must be a numerics Density (with .support), got {type(rho).__name__}")


def _check_support_pair(support: Any) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in support)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"support must be a pair (b_min, b_max), got {support!r}") from exc
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
        raise ValueError(f"support must satisfy 0 < b_min < b_max (Assumption 1), got ({lo!r}, {hi!r})")
    return lo, hi


def _check_samples(B: Any, support: Optional[tuple[float, float]]) -> np.ndarray:
    b = check_finite_array("B (samples)", B)
    if support is not None:
        lo, hi = support
        slack = SUPPORT_SLACK * (hi - lo)
        bad = (b < lo - slack) | (b > hi + slack)
        if np.any(bad):
            v = float(b[bad].ravel()[0])
            raise ValueError(f"B (samples) must lie in the support [b_min, b_max] = [{lo!r}, {hi!r}], got {v!r}")
    return b


def _density_fn(dens: Any, name: str) -> Callable[[np.ndarray], np.ndarray]:
    """A vectorized, validated evaluator b -> density(b) (finite, >= 0)."""
    f = dens.pdf if hasattr(dens, "pdf") else dens
    if not callable(f):
        raise ValueError(f"{name} must be a Density or a callable b -> density(b), got {type(dens).__name__}")

    def ev(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        y = np.asarray(f(x.ravel()), dtype=float)
        try:
            y = np.broadcast_to(y, (x.size,)).reshape(x.shape)
        except ValueError as exc:
            raise ValueError(f"{name} must return one value per point, got shape {np.shape(y)} for {x.size} points") from exc
        if not np.all(np.isfinite(y)):
            raise ValueError(f"{name} returned a non-finite value (valid range: [0, inf))")
        if np.any(y < 0.0):
            v = float(x[y < 0.0].ravel()[0])
            raise ValueError(
                f"{name} must be nonnegative where the pairing evaluates it (valid range: [0, inf)); "
                f"it is negative at b = {v!r} (clip a higher-order KDE: max(rho_hat, 0))"
            )
        return y

    return ev


def _check_R(R: Any, tau: Any) -> float:
    r = check_positive("R (pairing radius)", R)
    if tau is not None:
        t = check_positive("tau", tau)
        if r > 0.5 * t:
            raise ValueError(f"R must lie in (0, tau/2] = (0, {0.5 * t!r}], got R = {r!r}")
    return r


# ---------------------------------------------------------------- geometry
def pairing_zone(K: Any, support: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(b_sing, delta_K, case1) of def:symmetric-pairing-estimator, elementwise in K.

    ``case1`` is True where b_sing(K) = -1/K lies in the open support; delta_K is 0 elsewhere.
    ``support`` is a Density or a pair (b_min, b_max).
    """
    lo, hi = _support_of(support) if hasattr(support, "support") else _check_support_pair(support)
    k = check_gain(K)
    bs = -1.0 / k
    case1 = (bs > lo) & (bs < hi)
    delta = np.where(case1, np.minimum(bs - lo, hi - bs), 0.0)
    return bs, delta, case1


def _psi_s(s: np.ndarray, bs: np.ndarray, K: np.ndarray, eps: float) -> np.ndarray:
    """psi at B = b_s + s, with 1 + BK = K s."""
    u = K * s
    return (bs + s) * u / (u * u + eps * eps)


def _paired_s(
    s: np.ndarray, bs: np.ndarray, K: np.ndarray, eps: float, dens: Callable[[np.ndarray], np.ndarray],
    radius: np.ndarray, lo: float, hi: float,
) -> np.ndarray:
    """psi~ at B = b_s + s, pairing on |s| <= radius (radius 0 = no pairing); shapes broadcast."""
    shape = np.broadcast_shapes(np.shape(s), np.shape(bs), np.shape(K), np.shape(radius))
    s, bs, K, radius = (np.atleast_1d(x) for x in np.broadcast_arrays(s, bs, K, radius))
    u = K * s
    den = u * u + eps * eps
    out = (bs + s) * u / den
    pair = (radius > 0.0) & (np.abs(s) <= radius)
    if np.any(pair):
        sp, bp, kp, dp = s[pair], bs[pair], K[pair], den[pair]
        rp = dens(np.clip(bp + sp, lo, hi))
        rm = dens(np.clip(bp - sp, lo, hi))
        tot = rp + rm
        with np.errstate(invalid="ignore", divide="ignore"):
            D = np.where(tot > 0.0, (rp - rm) / tot, 1.0)
        out[pair] = (kp * sp * sp - sp * D) / dp
    return out.reshape(shape)


# ---------------------------------------------------------------- estimators
def naive_psi(B: Any, K: Any, eps: Any, support: Any = None) -> np.ndarray:
    """psi(B; K, eps) = B(1+BK)/((1+BK)^2 + eps^2) (section 4.1), elementwise; K broadcasts against B.

    ``support`` (a Density or (b_min, b_max)), if given, validates the samples.

    >>> round(float(naive_psi(1.0, -0.5, 0.1)), 12)    # 0.5 / (0.25 + 0.01)
    1.923076923077
    """
    e = check_eps(eps, allow_zero=False)
    k = check_gain(K)
    sup = None if support is None else (_support_of(support) if hasattr(support, "support") else _check_support_pair(support))
    b = _check_samples(B, sup)
    u = 1.0 + b * k
    return b * u / (u * u + e * e)


def paired_psi(B: Any, K: Any, eps: Any, rho: "Density") -> np.ndarray:
    """The density-aware symmetric-pairing estimator psi~(B; K, eps) of def:symmetric-pairing-estimator.

    ``B`` samples (any shape), ``K`` broadcastable against ``B`` (e.g. ``(n_seeds, 1)`` against
    ``(n_seeds, N)``), ``eps > 0``, ``rho`` the (known) density.  See the module docstring for the
    evaluation and the zero-denominator convention.
    """
    e = check_eps(eps, allow_zero=False)
    k = check_gain(K)
    lo, hi = _support_of(rho)
    b = _check_samples(B, (lo, hi))
    bs, delta, _ = pairing_zone(k, (lo, hi))
    return _paired_s(b - bs, bs, k, e, _density_fn(rho, "rho"), delta, lo, hi)


def plugin_paired_psi(
    B: Any, K: Any, eps: Any, rho_hat: DensityLike, R: Any, support: Any, tau: Any = None,
) -> np.ndarray:
    """The plug-in estimator psi~_{rho_hat, R}(B; K, eps) of def:plug-in-symmetric-pairing-estimator.

    ``rho_hat`` is any density estimate (a callable b -> rho_hat(b), e.g. a KDE's ``pdf``, or a
    Density); it must be finite and nonnegative where evaluated.  ``R > 0`` is the pairing radius,
    validated against ``R in (0, tau/2]`` when ``tau`` (lem:uniform-PL-constant(a)) is given.
    ``support`` is the known support (a Density or (b_min, b_max)).  Pairing uses
    S_K(min(R, delta_K)) (see the module docstring).  With rho_hat = rho and R = delta_K this is
    :func:`paired_psi`.
    """
    e = check_eps(eps, allow_zero=False)
    k = check_gain(K)
    r = _check_R(R, tau)
    lo, hi = _support_of(support) if hasattr(support, "support") else _check_support_pair(support)
    b = _check_samples(B, (lo, hi))
    bs, delta, _ = pairing_zone(k, (lo, hi))
    return _paired_s(b - bs, bs, k, e, _density_fn(rho_hat, "rho_hat"), np.minimum(r, delta), lo, hi)


# ---------------------------------------------------------------- weights (section 4.5)
def pairing_weight(b: Any, K: Any, density: DensityLike) -> np.ndarray:
    """w(b) = density(b) / (density(b) + density(2 b_s - b)) (section 4.5); 1 where both vanish.

    ``density`` is rho (a Density) or rho_hat (any callable); meaningful on S_K(R).
    """
    k = check_gain(K)
    x = check_finite_array("b", b)
    f = _density_fn(density, "density")
    bs = -1.0 / k
    s = x - bs
    p, m = f(np.broadcast_to(x, np.broadcast_shapes(x.shape, bs.shape))), f(bs - s)
    tot = p + m
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(tot > 0.0, p / tot, 1.0)


def weight_discrepancy(b: Any, K: Any, rho: DensityLike, rho_hat: DensityLike) -> np.ndarray:
    """Delta(b) = w_rho_hat(b) - w_rho(b) (section 4.5), evaluated as in lem:parity-weight-discrepancy:

        Delta = (rho_hat(b) rho(b_bar) - rho(b) rho_hat(b_bar)) / ([rho_hat(b) + rho_hat(b_bar)] [rho(b) + rho(b_bar)]),

    b_bar = 2 b_s - b; the numerator is antisymmetric and the denominator symmetric under
    b <-> b_bar, so Delta is odd through b_sing to rounding.  0 where a denominator factor vanishes.
    """
    k = check_gain(K)
    x = check_finite_array("b", b)
    f, g = _density_fn(rho, "rho"), _density_fn(rho_hat, "rho_hat")
    bs = -1.0 / k
    xb = np.broadcast_to(x, np.broadcast_shapes(x.shape, bs.shape))
    xr = bs - (xb - bs)
    rp, rm, hp, hm = f(xb), f(xr), g(xb), g(xr)
    den = (hp + hm) * (rp + rm)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0.0, (hp * rm - rp * hm) / den, 0.0)


# ---------------------------------------------------------------- bounds (prop 4.2(c),(d))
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
    lo, hi = _support_of(rho)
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


# ---------------------------------------------------------------- population moments
@dataclass(frozen=True)
class EstimatorMoments:
    """E[est], E[est^2], Var[est] under B ~ rho, by deterministic quadrature (float or array in K).

    ``error_estimate`` = max(|mean - mean_coarse|, |second - second_coarse| / max(1, |second|))
    against a rule with fewer Gauss nodes per panel; ``n_nodes`` nodes per gain.
    """

    kind: str
    K: Union[float, np.ndarray]
    eps: float
    mean: Union[float, np.ndarray]
    second_moment: Union[float, np.ndarray]
    variance: Union[float, np.ndarray]
    error_estimate: Union[float, np.ndarray]
    n_nodes: int


#: Gauss-Legendre nodes per panel; geometric panels with ratio 1/2 keep the nearest pole of the
#: eps-scale rational integrand >= 1 panel-width away, so 20 nodes give ~1e-20 per panel.
_N_GL = 20
_GRADE_Q = 0.5
#: the support is also cut into this many equal pieces, so that no panel is wider than 1/16 of it
#: (narrow densities, e.g. a truncated normal with small sigma, need it far from the pole).
_N_UNIFORM = 16


def _panel_nodes(
    bs: np.ndarray, K: np.ndarray, eps: float, lo: float, hi: float, radius: np.ndarray,
    breaks_b: Sequence[float], grade_ends: tuple[bool, bool], n_gl: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Quadrature nodes s (offsets from b_s) and weights, shape (nK, n_panels * n_gl).

    Panels split at the support ends, at 16 equally spaced points, at b_s, at +-radius, at every
    kink b and its reflection 2 b_s - b, and at +-scale*q^j, j = 1..L, graded geometrically toward b_s down to
    eps/(4|K|) (the width of the eps-scale peak), padded to a common count across gains.
    """
    s_lo, s_hi = lo - bs, hi - bs
    scale = np.maximum(np.abs(s_lo), np.abs(s_hi))
    floor = eps / (4.0 * np.abs(K))
    L = int(max(0, math.ceil(math.log(float(np.max(scale / floor))) / math.log(1.0 / _GRADE_Q))))
    L = min(L, 1100)  # q^1100 < 1e-300: below that the panels are empty anyway
    g = scale[:, None] * _GRADE_Q ** np.arange(1, L + 1)[None, :]
    cols = [s_lo[:, None], s_hi[:, None], np.zeros_like(bs)[:, None], radius[:, None], -radius[:, None], g, -g]
    for x in breaks_b:
        cols.append((x - bs)[:, None])
        cols.append((bs - x)[:, None])
    width = hi - lo
    cols.append(s_lo[:, None] + width * np.arange(1, _N_UNIFORM)[None, :] / _N_UNIFORM)  # cap panel widths
    if grade_ends[0]:
        cols.append(s_lo[:, None] + width * _GRADE_Q ** np.arange(1, 60)[None, :])
    if grade_ends[1]:
        cols.append(s_hi[:, None] - width * _GRADE_Q ** np.arange(1, 60)[None, :])
    pts = np.sort(np.clip(np.concatenate(cols, axis=1), s_lo[:, None], s_hi[:, None]), axis=1)
    a, b = pts[:, :-1], pts[:, 1:]
    x0, w0 = np.polynomial.legendre.leggauss(n_gl)
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    nodes = (mid[:, :, None] + half[:, :, None] * x0).reshape(len(bs), -1)
    weights = (half[:, :, None] * w0).reshape(len(bs), -1)
    return nodes, weights


def estimator_moments(
    kind: str,
    rho: "Density",
    K: Any,
    eps: Any,
    *,
    rho_hat: Optional[DensityLike] = None,
    R: Any = None,
    tau: Any = None,
    extra_breakpoints: Sequence[float] = (),
    n_gl: int = _N_GL,
) -> EstimatorMoments:
    """Mean, second moment and variance of an estimator under B ~ rho, by graded Gauss-Legendre.

    ``kind``: ``"naive"`` (psi), ``"paired"`` (psi~ of def:symmetric-pairing-estimator) or
    ``"plugin"`` (psi~_{rho_hat, R}; needs ``rho_hat`` and ``R``).  ``extra_breakpoints``: points
    where ``rho_hat`` is not smooth (added with their reflections).  Vectorized over K (the panel
    layout is built per gain).  Measured: within 4e-14 of numerics.grad for eps in [1e-12, 1] on piecewise-smooth
    rho (the tests compare with scipy.integrate.quad and with numerics.grad).

    >>> import numerics
    >>> m = estimator_moments("naive", numerics.paper_density("D1"), -1.0, 1e-6)
    >>> round(float(m.variance * 1e-6), 4)     # ~ pi rho(b_s) / (2 |K|^3) = 1.5708
    1.5708
    """
    if kind not in ("naive", "paired", "plugin"):
        raise ValueError(f"kind must be 'naive', 'paired' or 'plugin', got {kind!r}")
    e = check_eps(eps, allow_zero=False)
    k_in = check_gain(K)
    n_gl = check_int_at_least("n_gl", n_gl, 8)
    k = np.atleast_1d(k_in).ravel()
    lo, hi = _support_of(rho)
    bs, delta, _ = pairing_zone(k, (lo, hi))
    breaks = list(rho.kinks)
    if kind == "naive":
        radius = np.zeros_like(k)
        dens = _density_fn(rho, "rho")
    elif kind == "paired":
        radius = delta
        dens = _density_fn(rho, "rho")
    else:
        if rho_hat is None or R is None:
            raise ValueError("kind='plugin' needs rho_hat (a density estimate) and R (the pairing radius)")
        radius = np.minimum(_check_R(R, tau), delta)
        dens = _density_fn(rho_hat, "rho_hat")
        breaks += [float(x) for x in extra_breakpoints]
    ends = tuple(bool(v) for v in getattr(rho, "endpoint_singular", (False, False)))
    pdf = _density_fn(rho, "rho")

    def integrate(m: int) -> tuple[np.ndarray, np.ndarray]:
        s, w = _panel_nodes(bs, k, e, lo, hi, radius, breaks, ends, m)
        kk, bb, rr = k[:, None], bs[:, None], radius[:, None]
        est = _psi_s(s, bb, kk, e) if kind == "naive" else _paired_s(s, bb, kk, e, dens, rr, lo, hi)
        wr = w * pdf(np.clip(bb + s, lo, hi))
        return np.sum(wr * est, axis=1), np.sum(wr * est * est, axis=1)

    mean, second = integrate(n_gl)
    mean_c, second_c = integrate(max(8, n_gl - 6))
    err = np.maximum(np.abs(mean - mean_c), np.abs(second - second_c) / np.maximum(1.0, np.abs(second)))
    var = second - mean**2
    n_nodes = int(_panel_nodes(bs[:1], k[:1], e, lo, hi, radius[:1], breaks, ends, n_gl)[0].shape[1])

    def out(x: np.ndarray) -> Union[float, np.ndarray]:
        return float(x[0]) if k_in.ndim == 0 else x.reshape(k_in.shape)

    return EstimatorMoments(kind, out(k), e, out(mean), out(second), out(var), out(err), n_nodes)
