r"""Integration over one slot [a, b] of the distance t from the pole, for every gain at once.

The parity shell cuts the distance from the pole into slots (at the support endpoints and the
kinks' distances); each slot is integrated here by composite Gauss--Legendre, either in t
(:func:`plain_rows`, ``segment(mode="plain")``) or in u = log t (:func:`log_rows`,
``segment(mode="log")``), which is exact for the 1/t behaviour near the pole.  Every function
takes ``phi_for(rows)``, which returns the integrand phi(t) of the selected gains, and a
:class:`~numerics.pole_quadrature.rules.Rule`.

Example
-------
>>> import numpy as np
>>> from numerics.pole_quadrature.slots import log_rows
>>> from numerics.pole_quadrature.rules import DEFAULT_RULE
>>> inv = lambda rows: (lambda t: 1.0 / t)                   # int_a^b dt/t = log(b/a)
>>> val = log_rows(inv, np.array([1e-9]), np.array([1.0]), DEFAULT_RULE.log_panel, DEFAULT_RULE)
>>> bool(abs(val[0] - 9 * np.log(10.0)) < 1e-13)
True
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from numerics.pole_quadrature.kernels import NONANALYTIC_AT_POLE
from numerics.pole_quadrature.rules import T_FLOOR, Rule, composite_rule

__all__ = ["integrand", "segment", "plain_rows", "log_rows", "near_cut", "PhiFor"]

Phi = Callable[[np.ndarray], np.ndarray]
#: ``phi_for(rows)`` gives the integrand phi(t) of the gains selected by ``rows`` (a mask, an index or a slice)
PhiFor = Callable[..., Phi]


def integrand(f: Phi, kern: Callable[[np.ndarray, float], np.ndarray], eps: float,
              paired: bool, K: np.ndarray, b0: np.ndarray, sig: np.ndarray) -> Phi:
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


def _plain_piece(phi: Phi, a: np.ndarray, b: np.ndarray, lam: float, gl: bool, gr: bool, rule: Rule) -> np.ndarray:
    """int_a^b phi dt, composite Gauss--Legendre in t, at least 2 panels, none longer than lam."""
    length = b - a
    panels = max(2, int(math.ceil(float(np.max(length)) / lam))) if math.isfinite(lam) else 2
    x, w = composite_rule(panels, rule.panel_nodes, gl, gr)
    t = a[:, None] + length[:, None] * x[None, :]
    return length * (phi(t) @ w)


def segment(mode: str, phi_for: PhiFor, a: np.ndarray, b: np.ndarray, gl: bool = False, gr: bool = False,
            lam: float = math.inf, *, rule: Rule) -> np.ndarray:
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
        res[rows] = _plain_piece(phi, a_r, b_r, lam, gl, gr, rule)
        return res
    c = np.clip(lam, a_r, b_r) if math.isfinite(lam) else b_r
    m_log = c > a_r
    if np.any(m_log):
        u0, u1 = np.log(a_r), np.log(c)
        length = u1 - u0
        panels = max(1, int(math.ceil(float(np.max(length)) / rule.log_panel)))
        x, w = composite_rule(panels, rule.panel_nodes, gl, gr)
        t = np.exp(u0[:, None] + length[:, None] * x[None, :])
        res[rows] += length * ((phi(t) * t) @ w)
    m_pl = b_r > c
    if np.any(m_pl):
        res[rows] += _plain_piece(phi, c, b_r, lam, False, gr, rule)
    return res


def plain_rows(phi_for: PhiFor, a: np.ndarray, b: np.ndarray, lam: float, m: int) -> np.ndarray:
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


def log_rows(phi_for: PhiFor, a: np.ndarray, b: np.ndarray, log_panel: float, rule: Rule) -> np.ndarray:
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
        x, w = composite_rule(int(P), rule.panel_nodes)
        # t e^... : exp(u) = a * exp(length * x); one exp per node row
        t = np.exp(la[sel][:, None] + length[sel][:, None] * x[None, :])
        res[rows] = length[sel] * ((phi_for(rows)(t) * t) @ w)
    return res


def near_cut(kernel: str, eps: float, K: np.ndarray, b: np.ndarray) -> np.ndarray:
    """End of the plain panel at the pole: the rest of the slot gets logarithmic panels."""
    if kernel == "pv" and eps == 0.0:
        return b  # the paired Cauchy integrand is smooth at s = 0
    if eps == 0.0 or kernel in NONANALYTIC_AT_POLE:
        cut = b * T_FLOOR  # log singularity: logarithmic panels down to T_FLOOR
    else:
        cut = np.minimum(b, 0.5 * eps / np.abs(K))  # analytic on |s| < eps/|K|
    return np.maximum(cut, b * T_FLOOR)
