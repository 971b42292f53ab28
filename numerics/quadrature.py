r"""Integrals against kernels with a moving pole: the parity-shell quadrature.

Every population quantity of the paper is an integral

.. math:: \int_{b_{\min}}^{b_{\max}} f(b)\, k\bigl(v(b,K)\bigr)\,db, \qquad v(b,K) = 1 + bK,

whose kernel ``k`` is singular (``1/v``, ``log|v|``) or sharply peaked
(``v/(v^2+eps^2)``, ``log(v^2+eps^2)/2``) at the moving pole
``b_sing(K) = -1/K``.  With ``s = b - b_sing`` one has ``v = K s`` exactly, and
the *parity shell* of section 3 (proof of Theorem 3.3, Appendix A) pairs the
points ``b_sing + s`` and ``b_sing - s``:

.. math::
   \int f\,k\,db = \underbrace{\int_0^{r} \bigl[f(b_s+s)\,k(Ks) + f(b_s-s)\,k(-Ks)\bigr]ds}_{\text{paired shell}}
   \;+\; \underbrace{\int_r^{D} f(b_s \pm t)\,k(\pm K t)\,dt}_{\text{unpaired remainder}},

with ``r = min(b_s - b_min, b_max - b_s)`` the pole-to-edge margin and ``D`` the
larger distance.  For the Cauchy kernel ``k = 1/v`` the paired integrand is
``[f(b_s+s) - f(b_s-s)]/(Ks)``: the ``1/s`` parts cancel *before* integration,
so the principal value is an ordinary integral of a bounded function.  The
remainder is integrated in ``u = log t``, which is exact for the ``1/t``
behaviour however close the pole sits to an endpoint (1e-9 or closer).

Nodes: composite Gauss--Legendre, split at every kink of ``f`` (mapped to its
distance from the pole), with panels of unit length in ``u`` on the
logarithmic pieces; near ``s = 0`` a Gauss--Legendre panel of width
``eps/(2|K|)`` followed by logarithmic panels resolves the ``eps``-scale peak
of the regularized kernels.  Endpoints where ``f`` is not analytic
(``Density.endpoint_singular``) get geometrically graded panels.

Everything is vectorized over gains: the node layout is the same for every
gain, only its affine/logarithmic map differs.

Example
-------
PV of 1/(1+bK) against the uniform density on [0.5, 1.5] at K = -1
(pole at b = 1, symmetric): the principal value is log(0.5/0.5)/K = 0.

>>> import numpy as np
>>> from numerics.quadrature import pole_integral
>>> one = lambda b: np.ones_like(b)
>>> float(abs(pole_integral(one, np.array([-1.0]), 0.5, 1.5, (), "pv")[0])) < 1e-15
True
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Callable, Literal, Sequence

import numpy as np

__all__ = ["pole_integral", "KERNELS", "gauss_legendre", "composite_rule", "one_plus_cK"]

KernelName = Literal["pv", "reg", "log", "reglog", "raw"]

#: Gauss--Legendre order of one panel.
PANEL_NODES = 14
#: Gauss-Legendre nodes on a remainder slot [a, b] with b <= 2a (error ~ 5.8^(-2m) for the 1/t factor).
FAR_SLOT_NODES = 12
#: length of one panel in u = log(t) on the logarithmic pieces.
LOG_PANEL = 1.0
#: below this fraction of the slot length the paired/log integrand is neglected (log kernel at eps = 0).
T_FLOOR = 1e-20
#: geometric grading toward an endpoint where f is not analytic: ratio and levels.
GRADE_RATIO = 0.5
GRADE_LEVELS = 100  # 2^-100: an x^(-1/2) endpoint singularity (rho' of Beta(a, 1.5)) leaves < 2e-15


def _k_pv(v: np.ndarray, eps: float) -> np.ndarray:
    return 1.0 / v


def _k_reg(v: np.ndarray, eps: float) -> np.ndarray:
    return v / (v * v + eps * eps)


def _k_log(v: np.ndarray, eps: float) -> np.ndarray:
    return np.log(np.abs(v))


def _k_reglog(v: np.ndarray, eps: float) -> np.ndarray:
    return 0.5 * np.log(v * v + eps * eps)


def _k_raw(v: np.ndarray, eps: float) -> np.ndarray:
    d = v * v + eps * eps
    return (eps * eps - v * v) / (d * d)


#: kernels as functions of v = 1 + bK: "pv" 1/v (principal value), "reg" v/(v^2+eps^2),
#: "log" log|v|, "reglog" log(v^2+eps^2)/2, "raw" (eps^2 - v^2)/(v^2+eps^2)^2 (eq. hess_raw).
KERNELS: dict[str, Callable[[np.ndarray, float], np.ndarray]] = {
    "pv": _k_pv,
    "reg": _k_reg,
    "log": _k_log,
    "reglog": _k_reglog,
    "raw": _k_raw,
    # power kernels: the parameter p travels in the ``eps`` argument
    "abspow": lambda v, p: np.abs(v) ** p,
    "sgnpow": lambda v, p: np.sign(v) * np.abs(v) ** p,
}

#: kernels that are not analytic at v = 0 whatever their parameter: logarithmic panels down to T_FLOOR
NONANALYTIC_AT_POLE = frozenset({"log", "abspow", "sgnpow"})


@lru_cache(maxsize=None)
def gauss_legendre(m: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss--Legendre nodes and weights on [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(m)
    return 0.5 * (x + 1.0), 0.5 * w


@lru_cache(maxsize=None)
def composite_rule(panels: int, m: int = PANEL_NODES, grade_left: bool = False, grade_right: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss--Legendre on [0, 1]: ``panels`` equal panels of ``m`` nodes.

    With ``grade_left`` (``grade_right``) the first (last) panel is replaced by
    geometrically shrinking panels toward 0 (1), ratio ``GRADE_RATIO`` and
    ``GRADE_LEVELS`` levels: exponential convergence for integrands with an
    algebraic endpoint singularity such as (x - lo)^(a - 1).
    """
    x0, w0 = gauss_legendre(m)
    edges = np.linspace(0.0, 1.0, panels + 1)
    xs, ws = [], []
    for j in range(panels):
        a, b = edges[j], edges[j + 1]
        sub: list[tuple[float, float]]
        if (grade_left and j == 0) or (grade_right and j == panels - 1):
            cuts = [GRADE_RATIO**k for k in range(GRADE_LEVELS + 1)]  # 1, q, q^2, ...
            pieces = [(cuts[k + 1], cuts[k]) for k in range(GRADE_LEVELS)] + [(0.0, cuts[-1])]
            if grade_left and j == 0:
                sub = [(a + (b - a) * lo, a + (b - a) * hi) for lo, hi in pieces]
            else:
                sub = [(b - (b - a) * hi, b - (b - a) * lo) for lo, hi in pieces]
            if grade_left and grade_right and panels == 1:
                # grade toward both ends: split the single panel in half
                half = [(0.5 * lo, 0.5 * hi) for lo, hi in pieces]
                sub = [(a + (b - a) * lo, a + (b - a) * hi) for lo, hi in half] + [
                    (b - (b - a) * hi, b - (b - a) * lo) for lo, hi in half
                ]
        else:
            sub = [(a, b)]
        for lo, hi in sub:
            xs.append(lo + (hi - lo) * x0)
            ws.append((hi - lo) * w0)
    return np.concatenate(xs), np.concatenate(ws)


def _split(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = 134217729.0 * a  # 2^27 + 1 (Veltkamp)
    hi = c - (c - a)
    return hi, a - hi


def one_plus_cK(c: float, K: np.ndarray) -> np.ndarray:
    """v(c, K) = 1 + cK with an error-free product (Dekker): accurate to ~1 ulp even when 1 + cK ~ 0.

    The distance of the pole from a support point is (1 + cK)/K; forming it
    as ``-1/K - c`` would lose every digit of a pole 1e-9 from an endpoint.
    """
    K = np.asarray(K, dtype=float)
    p = c * K
    ah, al = _split(np.asarray(c, dtype=float))
    bh, bl = _split(K)
    err = ((ah * bh - p) + ah * bl + al * bh) + al * bl
    s = 1.0 + p
    e = (1.0 - s) + p  # exact remainder of the sum when |p| <= 1 (two-sum)
    return s + (e + err)


def _integrand(f: Callable[[np.ndarray], np.ndarray], kern: Callable[[np.ndarray, float], np.ndarray], eps: float,
               paired: bool, K: np.ndarray, b0: np.ndarray, sig: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """phi(t) for rows with gain K, pole b0 and direction sig (column arrays built here).

    paired:   f(b0 + t) k(K t) + f(b0 - t) k(-K t)   (the parity shell)
    one-sided: f(b0 + sig t) k(sig K t)
    v = K * (b - b0) is formed from the offset t, never as 1 + bK, so it is exact near the pole.
    """
    kc, bc, sc = K[:, None], b0[:, None], sig[:, None]
    if paired:
        def phi(t: np.ndarray) -> np.ndarray:
            v = kc * t
            return f(bc + t) * kern(v, eps) + f(bc - t) * kern(-v, eps)
    else:
        def phi(t: np.ndarray) -> np.ndarray:
            return f(bc + sc * t) * kern(kc * sc * t, eps)
    return phi


def _segment(mode: str, phi_for: Callable[[np.ndarray], Callable[[np.ndarray], np.ndarray]],
             a: np.ndarray, b: np.ndarray, gl: bool = False, gr: bool = False, lam: float = math.inf) -> np.ndarray:
    """int_a^b phi dt for the rows with b > a (others contribute 0).

    mode 'plain': composite Gauss--Legendre in t with panels no longer than ``lam`` (the length
    scale on which f varies).  mode 'log': u = log t with unit panels on [a, min(b, lam)] (the
    1/t-type behaviour near the pole), then plain panels of length <= lam up to b.
    """
    res = np.zeros(a.shape)
    rows = b > a
    if not np.any(rows):
        return res
    phi = phi_for(rows)
    a_r, b_r = a[rows], b[rows]
    if mode == "plain":
        length = b_r - a_r
        panels = max(2, int(math.ceil(float(np.max(length)) / lam))) if math.isfinite(lam) else 2
        x, w = composite_rule(panels, PANEL_NODES, gl, gr)
        t = a_r[:, None] + length[:, None] * x[None, :]
        res[rows] = length * (phi(t) @ w)
        return res
    c = np.clip(lam, a_r, b_r) if math.isfinite(lam) else b_r
    m_log = c > a_r
    if np.any(m_log):
        u0, u1 = np.log(a_r), np.log(c)
        length = u1 - u0
        panels = max(1, int(math.ceil(float(np.max(length)) / LOG_PANEL)))
        x, w = composite_rule(panels, PANEL_NODES, gl, gr)
        t = np.exp(u0[:, None] + length[:, None] * x[None, :])
        res[rows] += length * ((phi(t) * t) @ w)
    m_pl = b_r > c
    if np.any(m_pl):
        length = b_r - c
        panels = max(2, int(math.ceil(float(np.max(length)) / lam)))
        x, w = composite_rule(panels, PANEL_NODES, False, gr)
        t = c[:, None] + length[:, None] * x[None, :]
        res[rows] += length * (phi(t) @ w)
    return res


def _plain_bucketed(phi_for, a: np.ndarray, b: np.ndarray, lam: float, m: int) -> np.ndarray:
    """int_a^b phi with m-node Gauss--Legendre panels no longer than lam, rows grouped by panel count."""
    res = np.zeros(a.shape)
    length = b - a
    live = length > 0
    if not np.any(live):
        return res
    counts = np.ones(a.shape, dtype=int) if not math.isfinite(lam) else np.maximum(1, np.ceil(length / lam).astype(int))
    uniq = np.unique(counts[live])
    if uniq.size == 1 and bool(np.all(live)):
        # one bucket holding every row: no fancy indexing
        x, w = composite_rule(int(uniq[0]), m)
        return length * (phi_for(slice(None))(a[:, None] + length[:, None] * x[None, :]) @ w)
    for P in uniq:
        rows = live & (counts == P)
        phi = phi_for(rows)
        x, w = composite_rule(int(P), m)
        t = a[rows][:, None] + length[rows][:, None] * x[None, :]
        res[rows] = length[rows] * (phi(t) @ w)
    return res


def _pv_inside_fast(f, K: np.ndarray, bs: np.ndarray, r: np.ndarray, D: np.ndarray, side: np.ndarray,
                    kinks: tuple[float, ...], lam: float, m: int, log_panel: float) -> np.ndarray:
    r"""PV of f/(1+bK) with the pole inside, for f smooth between its kinks (eps = 0 fast path).

    Paired shell [0, r]:  (1/K) ∫ [f(b_s+s) - f(b_s-s)]/s ds   (bounded integrand: Gauss--Legendre).
    Remainder [r, D] on side σ, when no kink separates it from the pole: the subtraction
    (σ/K)[f(b_s) log(t1/r) + ∫_r^{t1} (f(b_s+σt) - f(b_s))/t dt], again a bounded integrand.
    Slots beyond a kink keep the logarithmic map (their integrand has a δ/s term).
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
    pb = np.stack([np.zeros_like(r), *[np.clip(np.abs(x), 0.0, r) for x in kd], r], axis=1)
    if kinks:
        pb = np.sort(pb, axis=1)
    total += _plain_bucketed(pair_for, pb[:, 0], pb[:, 1], lam, m)
    for j in range(1, pb.shape[1] - 1):
        a, b = pb[:, j], pb[:, j + 1]
        at_pole = a == 0.0  # a kink exactly at the pole: this slot touches s = 0 (bounded integrand)
        if np.any(at_pole):
            total += _plain_bucketed(pair_for, np.where(at_pole, a, b), b, lam, max(m, PANEL_NODES))
        total += _log_rule_rows(pair_for, a, b, log_panel)
    ub = np.stack([r, *[np.clip(np.abs(x), r, D) for x in kd], D], axis=1)
    if kinks:
        ub = np.sort(ub, axis=1)
    # is there a kink strictly between the pole and b_s + side * r ?
    blocked = np.zeros(K.shape, dtype=bool)
    for x in kd:
        off = x * side
        blocked |= (off > 0) & (off <= r)
    free = ~blocked
    if np.any(free):
        f0 = f(bs)

        def sub_for(rows):
            b_, s_, f_ = bc[rows], sc[rows], f0[rows][:, None]
            return lambda t: (f(b_ + s_ * t) - f_) / t

        t1 = np.where(free, ub[:, 1], r) if kinks else ub[:, 1]
        part = _plain_bucketed(sub_for, r, t1, lam, m)
        with np.errstate(divide="ignore"):
            part = part + (np.where(free, f0 * np.log(t1 / r), 0.0) if kinks else f0 * np.log(t1 / r))
        total += side * part / K
    for j in range(ub.shape[1] - 1):
        a, b = ub[:, j], ub[:, j + 1]
        use = blocked if j == 0 else np.ones(K.shape, dtype=bool)
        # a slot with b <= 2a keeps its distance from the pole: 1/t is analytic well beyond it (Bernstein
        # ellipse parameter >= 3 + sqrt 8), so plain Gauss-Legendre of f/(K sigma t) converges fast
        near = use & (b > 2.0 * a)
        far = use & ~near & (b > a)
        if np.any(far):
            total += _plain_bucketed(one_for, np.where(far, a, 0.0), np.where(far, b, 0.0), lam, FAR_SLOT_NODES)
        if np.any(near):
            total += _log_rule_rows(one_for, np.where(near, a, 0.0), np.where(near, b, 0.0), log_panel)
    return total


def _log_rule_rows(phi_for, a: np.ndarray, b: np.ndarray, log_panel: float) -> np.ndarray:
    """int_a^b phi dt in u = log t (rows with b > a > 0), panels of length log_panel, grouped by count."""
    res = np.zeros(a.shape)
    live = (b > a) & (a > 0)
    idx = np.flatnonzero(live)
    if idx.size == 0:
        return res
    la = np.log(a[idx])
    length = np.log(b[idx]) - la
    counts = np.maximum(1, np.ceil(length / log_panel).astype(int))
    for P in np.unique(counts):
        sel = counts == P
        rows = idx[sel]
        x, w = composite_rule(int(P), PANEL_NODES)
        # t e^... : exp(u) = a * exp(length * x); one exp per node row
        t = np.exp(la[sel][:, None] + length[sel][:, None] * x[None, :])
        res[rows] = length[sel] * ((phi_for(rows)(t) * t) @ w)
    return res


def _near_cut(kernel: str, eps: float, K: np.ndarray, b: np.ndarray) -> np.ndarray:
    """End of the plain panel at the pole: the rest of the slot gets logarithmic panels."""
    if kernel == "pv" and eps == 0.0:
        return b  # the paired Cauchy integrand is smooth at s = 0
    if eps == 0.0 or kernel in NONANALYTIC_AT_POLE:
        cut = b * T_FLOOR  # log singularity: logarithmic panels down to T_FLOOR
    else:
        cut = np.minimum(b, 0.5 * eps / np.abs(K))  # analytic on |s| < eps/|K|
    return np.maximum(cut, b * T_FLOOR)


def pole_integral(
    f: Callable[[np.ndarray], np.ndarray],
    K: np.ndarray,
    lo: float,
    hi: float,
    kinks: Sequence[float],
    kernel: KernelName,
    eps: float = 0.0,
    endpoint_singular: tuple[bool, bool] = (False, False),
    scale: float = math.inf,
    poly_degree: int | None = None,
) -> np.ndarray:
    r"""Integrate ``f(b) * k(1 + bK)`` over ``[lo, hi]`` for every gain in ``K`` (1-d array, K != 0).

    ``kernel`` is one of :data:`KERNELS`.  For ``"pv"`` the result is the Cauchy
    principal value when the pole ``-1/K`` is inside ``(lo, hi)``.  A pole
    exactly on an endpoint is integrated as an improper integral from the pole
    (the caller decides whether it exists).  ``kinks`` are interior points
    where ``f`` is not smooth; ``endpoint_singular`` flags endpoints where
    ``f`` is not analytic; ``scale`` is the length on which ``f`` varies (panels are no longer);
    ``poly_degree``: ``f`` is a polynomial of this degree between its kinks (Gauss--Legendre is
    then exact with ceil(degree/2) nodes on the bounded pieces of the principal value).
    """
    K = np.asarray(K, dtype=float)
    lam = float(scale)
    out = np.zeros(K.shape)
    kern = KERNELS[kernel]
    bs = -1.0 / K
    L = hi - lo
    kinks = tuple(float(c) for c in kinks)
    any_sing = bool(endpoint_singular[0] or endpoint_singular[1])
    # signed distances of the pole from the endpoints, accurate near 0
    d_lo = -one_plus_cK(lo, K) / K  # b_sing - lo
    d_hi = one_plus_cK(hi, K) / K  # b_max - b_sing
    inside = (d_lo > 0) & (d_hi > 0)
    on_edge = (d_lo == 0) | (d_hi == 0)
    outside = ~(inside | on_edge)

    def family(paired: bool, Kx: np.ndarray, b0: np.ndarray, sig: np.ndarray):
        return lambda rows: _integrand(f, kern, eps, paired, Kx[rows], b0[rows], sig[rows])

    # ------------------------------------------------------------ pole inside
    if np.any(inside):
        Ki, bi = K[inside], bs[inside]
        left, right = d_lo[inside], d_hi[inside]
        r = np.minimum(left, right)
        D = np.maximum(left, right)
        side = np.where(left <= right, 1.0, -1.0)  # direction of the unpaired remainder
        if kernel == "pv" and eps == 0.0 and not any_sing:
            if poly_degree is None:
                m_fast, log_panel = PANEL_NODES, LOG_PANEL
            else:
                m_fast = max(2, (poly_degree + 1) // 2)  # exact: the bounded integrands have degree deg - 1 <= 2m - 1
                log_panel = min(4.0, 8.0 / max(poly_degree, 1))
            out[inside] = _pv_inside_fast(f, Ki, bi, r, D, side, kinks, lam, m_fast, log_panel)
            inside = np.zeros_like(inside)
    if np.any(inside):
        Ki, bi = K[inside], bs[inside]
        left, right = d_lo[inside], d_hi[inside]
        r = np.minimum(left, right)
        D = np.maximum(left, right)
        side = np.where(left <= right, 1.0, -1.0)
        pair = family(True, Ki, bi, side)
        # paired shell [0, r], split at the kinks' distances from the pole
        pb = np.sort(np.stack([np.zeros_like(r), *[np.clip(np.abs(one_plus_cK(c, Ki) / Ki), 0.0, r) for c in kinks], r], axis=1), axis=1)
        total = np.zeros_like(r)
        nslot = pb.shape[1] - 1
        for j in range(nslot):
            a, b = pb[:, j], pb[:, j + 1]
            gr = any_sing and j == nslot - 1  # f(b_s - r) or f(b_s + r) is a support endpoint
            if j == 0:
                cut = _near_cut(kernel, eps, Ki, b)
                total += _segment("plain", pair, np.zeros_like(cut), cut, False, gr and kernel == "pv" and eps == 0.0, lam=lam)
                total += _segment("log", pair, cut, b, False, gr, lam=lam)
            else:
                total += _segment("log", pair, np.maximum(a, b * T_FLOOR), b, False, gr, lam=lam)
        # unpaired remainder t in [r, D] on side `side`
        one = family(False, Ki, bi, side)
        ub = np.sort(np.stack([r, *[np.clip(np.abs(one_plus_cK(c, Ki) / Ki), r, D) for c in kinks], D], axis=1), axis=1)
        nslot = ub.shape[1] - 1
        for j in range(nslot):
            total += _segment("log", one, ub[:, j], ub[:, j + 1], False, any_sing and j == nslot - 1, lam=lam)
        out[inside] = total

    # --------------------------------------------------------- pole outside
    if np.any(outside):
        Ko, bo = K[outside], bs[outside]
        near = np.minimum(np.abs(bo - lo), np.abs(bo - hi)) < L
        res = np.zeros_like(Ko)
        if np.any(near):
            Kn, bn = Ko[near], bo[near]
            side = np.where(bn < lo, 1.0, -1.0)
            dmin = np.where(side > 0, -d_lo[outside][near], -d_hi[outside][near])
            one = family(False, Kn, bn, side)
            br = np.sort(np.stack([dmin, *[np.abs(one_plus_cK(c, Kn) / Kn) for c in kinks], dmin + L], axis=1), axis=1)
            acc = np.zeros_like(Kn)
            nslot = br.shape[1] - 1
            for j in range(nslot):
                acc += _segment("log", one, br[:, j], br[:, j + 1], any_sing and j == 0, any_sing and j == nslot - 1, lam=lam)
            res[near] = acc
        if np.any(~near):
            kc = Ko[~near][:, None]
            pts = (lo, *kinks, hi)
            acc = np.zeros(kc.shape[0])
            for j, (a, b) in enumerate(zip(pts[:-1], pts[1:])):
                npan = max(2, int(math.ceil((b - a) / lam))) if math.isfinite(lam) else 2
                x, w = composite_rule(npan, PANEL_NODES, endpoint_singular[0] and j == 0, endpoint_singular[1] and j == len(pts) - 2)
                bb = a + (b - a) * x
                acc += (b - a) * ((f(bb)[None, :] * kern(1.0 + kc * bb[None, :], eps)) @ w)
            res[~near] = acc
        out[outside] = res

    # ------------------------------------------------------ pole on an endpoint
    if np.any(on_edge):
        Ke, be = K[on_edge], bs[on_edge]
        side = np.where(d_lo[on_edge] == 0, 1.0, -1.0)
        one = family(False, Ke, be, side)
        br = np.sort(np.stack([np.zeros_like(Ke), *[np.abs(one_plus_cK(c, Ke) / Ke) for c in kinks], np.full_like(Ke, L)], axis=1), axis=1)
        acc = np.zeros_like(Ke)
        nslot = br.shape[1] - 1
        for j in range(nslot):
            a, b = br[:, j], br[:, j + 1]
            gr = any_sing and j == nslot - 1
            if j == 0:
                cut = _near_cut(kernel, eps, Ke, b) if kernel != "pv" else b * T_FLOOR
                acc += _segment("plain", one, np.zeros_like(cut), cut, lam=lam)
                a = cut
            acc += _segment("log", one, np.maximum(a, b * T_FLOOR), b, False, gr, lam=lam)
        out[on_edge] = acc
    return out
