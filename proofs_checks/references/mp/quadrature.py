r"""mpmath quadrature near the pole b_sing = -1/K: split points, guard digits, PV by subtraction.

Every integral of the reference is ``mpmath.quad`` (tanh-sinh) over the support of rho,
split so that each piece is a mild problem:

* at the kinks of rho and at the pole b_s = -1/K (:func:`split_points`): tanh-sinh absorbs an
  integrable log singularity at an endpoint of a piece;
* for the eps-regularized integrands, also at b_s +- 10^j eps/|K| (:func:`peak_points`), so
  the O(eps) peak is resolved;
* the principal value by **subtraction of the pole** (:func:`pv_over_pole`, :func:`pv_gain`)::

      PV int f(b)/(1+bK) db = (1/K) [ int (f(b)-f(b_s))/(b-b_s) db
                                      + f(b_s) log((hi-b_s)/(b_s-lo)) ],

  a different method from the parity shell or the symmetric cutoff of :mod:`numerics`.

Working digits: :func:`working_dps` (GUARD_DPS more than asked, doubled for a Beta with a
non-integer shape) and :func:`eps_guard` (log10(1/eps) more for the eps-peak).

>>> import mpmath
>>> from proofs_checks.references.mp.densities import mp_density
>>> d1 = mp_density("D1")
>>> with mpmath.workdps(30):                     # PV int_{1/2}^{3/2} b/(1-b) db = -1
...     print(mpmath.nstr(pv_gain(d1, lambda b: b, mpmath.mpf(-1)), 20))
-1.0
"""

from __future__ import annotations

from typing import Callable

import mpmath
from mpmath import mpf
from mpmath.calculus.quadrature import TanhSinh
from mpmath.libmp import mpf_add, mpf_div, mpf_mul, mpf_sub, mpf_sum

from proofs_checks.references.mp.densities import MpDensity
from proofs_checks.references.mp.lowlevel import make_mpf
from proofs_checks.references.mp.precision import DEFAULT_DPS, GUARD_DPS, Exact, to_mpf

__all__ = [
    "SPLIT_RATIO",
    "b_sing",
    "gain",
    "eps_value",
    "require_positive_eps",
    "split_points",
    "peak_points",
    "eps_split_points",
    "quad",
    "working_dps",
    "eps_guard",
    "eps_inputs",
    "pv_over_pole",
    "pv_gain",
]

#: the eps-peak splitting uses b_s +- eps/|K| * SPLIT_RATIO**j (ratio 10 keeps every
#: piece a mild, well-resolved tanh-sinh problem).
SPLIT_RATIO = 10


def b_sing(K: Exact, dps: int = DEFAULT_DPS) -> mpf:
    """b_sing(K) = -1/K (eq. bsing).

    >>> b_sing("-0.8", dps=10)
    mpf('1.25')
    """
    with mpmath.workdps(dps):
        k = gain(K)
        return -1 / k


def gain(K: Exact) -> mpf:
    """K as an mpf; ValueError at K = 0."""
    k = to_mpf(K)
    if k == 0:
        raise ValueError("K = 0 is not allowed (b_sing = -1/K and the 1/K of Theorem 3.3 need K != 0)")
    return k


def eps_value(eps: Exact) -> mpf:
    """eps as an mpf; ValueError for eps < 0."""
    e = to_mpf(eps)
    if e < 0:
        raise ValueError(f"eps must lie in [0, inf), got {eps!r}")
    return e


def require_positive_eps(eps: Exact, where: str = "") -> None:
    """ValueError unless eps > 0 (checked at 30 digits); ``where`` names the caller in the message.

    >>> require_positive_eps(0, " for grad_eps")
    Traceback (most recent call last):
    ...
    ValueError: eps must lie in (0, inf) for grad_eps, got 0
    """
    with mpmath.workdps(30):
        if not eps_value(eps) > 0:
            raise ValueError(f"eps must lie in (0, inf){where}, got {eps!r}")


def split_points(rho: MpDensity, extra: tuple = ()) -> list:
    """lo, hi, the kinks of rho and the points of ``extra`` inside (lo, hi), sorted."""
    lo, hi = rho.lo, rho.hi
    pts = {lo, hi, *rho.kinks}
    for p in extra:
        if lo < p < hi:
            pts.add(p)
    return sorted(pts)


def peak_points(rho: MpDensity, bs: mpf, width: mpf) -> tuple:
    """b_s and b_s +- width * SPLIT_RATIO**j inside the support."""
    lo, hi = rho.lo, rho.hi
    pts = [bs]
    if width > 0:
        span = hi - lo
        w = width
        while w < 2 * span:
            pts += [bs - w, bs + w]
            w *= SPLIT_RATIO
    return tuple(p for p in pts if lo < p < hi)


def eps_split_points(rho: MpDensity, k: mpf, e: mpf) -> list:
    """Split points of an eps-regularized integrand at gain k: the kinks, b_s = -1/k and
    b_s +- (e/|k|) SPLIT_RATIO^j (:func:`peak_points`)."""
    bs = -1 / k
    return split_points(rho, peak_points(rho, bs, e / abs(k)))


class _TanhSinh(TanhSinh):
    """mpmath's tanh-sinh rule with its two per-node loops in mpmath's low-level arithmetic (:mod:`.lowlevel`):
    the map of the nodes onto a finite [a, b] (x -> D + C x, w -> C w, C = (b - a)/2, D = (b + a)/2) and the step
    sum (fdot: the exact products w f(x), summed once at the precision in force).  The same operations, so the
    same nodes, sums and digits as ``mpmath.quad(f, pts)``; about a tenth of a reference integral's time less."""

    def transform_nodes(self, nodes: list, a, b, verbose: bool = False) -> list:
        ctx = self.ctx
        a, b = ctx.convert(a), ctx.convert(b)
        if ctx.isinf(a) or ctx.isinf(b) or (a, b) == (-ctx.one, ctx.one):
            return super().transform_nodes(nodes, a, b, verbose)
        C, D = (b - a) / 2, (b + a) / 2
        prec, rnd = ctx._prec_rounding
        c, d, make = C._mpf_, D._mpf_, ctx.make_mpf
        return [(make(mpf_add(d, mpf_mul(c, x._mpf_, prec, rnd), prec, rnd)), make(mpf_mul(c, w._mpf_, prec, rnd))) for x, w in nodes]

    def sum_next(self, f, nodes: list, degree: int, prec: int, previous: list, verbose: bool = False):
        ctx = self.ctx
        h = ctx.mpf(2) ** (-degree)
        S = previous[-1] / (h * 2) if previous else ctx.zero
        ys = [f(x) for x, _ in nodes]
        if all(type(y) is mpf for y in ys):
            wp, rnd = ctx._prec_rounding
            S += ctx.make_mpf(mpf_sum([mpf_mul(w._mpf_, y._mpf_) for (_, w), y in zip(nodes, ys)], wp, rnd))
        else:  # an integrand returning ints or mpc: mpmath's own fdot
            S += ctx.fdot((w, y) for (_, w), y in zip(nodes, ys))
        return h * S


_RULE = _TanhSinh(mpmath.mp)


def quad(f: Callable[[mpf], mpf], pts: list) -> mpf:
    """Tanh-sinh quadrature of ``f`` over the pieces between consecutive ``pts`` (``mpmath.quad(f, pts)``, the
    same digits, with :class:`_TanhSinh`'s low-level loops)."""
    return mpmath.quad(f, pts, method=lambda ctx: _RULE)


def working_dps(rho: MpDensity, dps: int) -> int:
    """Working digits for ``dps`` output digits: GUARD_DPS more, and doubled for a density with an
    algebraic endpoint singularity of rho' (Beta with a or b non-integer), where tanh-sinh nodes that
    round onto the endpoint cost about half the working digits."""
    return (2 * dps if rho.endpoint_singular else dps) + GUARD_DPS


def eps_guard(eps: mpf) -> int:
    """Extra digits for the eps-peak: floor(log10(1/eps)) for 0 < eps < 1, else 0."""
    if eps == 0:
        return 0
    return max(0, int(-mpmath.log10(eps))) if eps < 1 else 0


def eps_inputs(rho: MpDensity, K: Exact, eps: Exact, dps: int, *, positive: bool = False, where: str = "",
               peak_factor: int = 1) -> tuple[mpf, mpf, int]:
    """(k, e, working digits) for an eps-integrand: K and eps read at :func:`working_dps`, then
    ``peak_factor`` times :func:`eps_guard` more digits for the eps-peak (2 for a squared peak).

    ``positive`` requires eps > 0 (``where`` names the caller in the message).

    >>> from proofs_checks.references.mp.densities import mp_density
    >>> k, e, wdps = eps_inputs(mp_density("D1"), -1, "1e-3", 20, peak_factor=2)
    >>> wdps - working_dps(mp_density("D1"), 20)      # 2 x log10(1/eps) guard digits
    6
    >>> eps_inputs(mp_density("D1"), -1, 0, 20, positive=True, where=" for the raw Hessian")
    Traceback (most recent call last):
    ...
    ValueError: eps must lie in (0, inf) for the raw Hessian, got 0
    """
    with mpmath.workdps(working_dps(rho, dps)):
        k, e = gain(K), eps_value(eps)
        if positive and not e > 0:
            raise ValueError(f"eps must lie in (0, inf){where}, got {eps!r}")
    return k, e, working_dps(rho, dps) + peak_factor * eps_guard(e)


def pv_over_pole(rho: MpDensity, f: Callable[[mpf], mpf], c: mpf) -> mpf:
    """PV int_lo^hi f(b)/(b - c) db for c strictly inside (lo, hi), by subtraction of f(c).

    Requires f continuous at c (else the symmetric limit diverges).
    """
    lo, hi = rho.lo, rho.hi
    fc = f(c)
    ctx = mpmath.mp

    def q(b: mpf) -> mpf:
        if b == c:  # a tanh-sinh node within one ulp of c: its weight is below the working precision
            return mpf(0)
        fb = f(b)
        if type(fb) is not mpf or type(fc) is not mpf:
            return (fb - fc) / (b - c)
        # (f(b) - fc) / (b - c) in mpmath's low-level arithmetic (the same digits, :mod:`.lowlevel`)
        prec, rnd = ctx._prec_rounding
        return make_mpf(mpf_div(mpf_sub(fb._mpf_, fc._mpf_, prec, rnd), mpf_sub(b._mpf_, c._mpf_, prec, rnd), prec, rnd))

    return quad(q, split_points(rho, (c,))) + fc * mpmath.log((hi - c) / (c - lo))


def pv_gain(rho: MpDensity, f: Callable[[mpf], mpf], k: mpf) -> mpf:
    """PV int_lo^hi f(b)/(1+bk) db on the support of ``rho``, split at its kinks.

    Pole b_s = -1/k inside (lo, hi): subtraction, ``pv_over_pole(rho, f, b_s) / k``;
    pole outside [lo, hi]: the ordinary integral; pole at an endpoint: ValueError
    (the integral diverges logarithmically).  ``f`` must accept mpf and be
    continuous at b_s.
    """
    lo, hi = rho.lo, rho.hi
    bs = -1 / k
    if lo < bs < hi:
        return pv_over_pole(rho, f, bs) / k
    if bs == lo or bs == hi:
        raise ValueError(
            f"the pole b_sing = -1/K = {mpmath.nstr(bs, 15)} sits at a support endpoint "
            f"[{mpmath.nstr(lo, 15)}, {mpmath.nstr(hi, 15)}]: the principal value diverges"
        )
    return quad(lambda b: f(b) / (1 + b * k), split_points(rho))
