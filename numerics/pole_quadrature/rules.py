"""The quadrature rules of the parity shell: Gauss--Legendre panels, geometric grading, rule sizes.

* :func:`gauss_legendre`: m-point Gauss--Legendre on [0, 1];
* :func:`composite_rule`: equal panels on [0, 1], optionally graded geometrically toward an
  endpoint where the integrand is not analytic;
* :class:`Rule`: the sizes one evaluation of :func:`~numerics.pole_quadrature.pole_integral`
  uses (nodes per panel, nodes per far slot, logarithmic panel length).  :data:`DEFAULT_RULE`
  is the one every caller gets; :data:`REFINED_RULE` is of higher degree on finer panels, and
  the difference of the two is the error estimate of ``pole_integral(..., error=True)``.

Example
-------
>>> from numerics.pole_quadrature.rules import composite_rule
>>> x, w = composite_rule(2, 3)
>>> x.shape, round(float(w.sum()), 15), round(float((w * x**5).sum()), 15)   # exact for degree 5
((6,), 1.0, 0.166666666666667)
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

__all__ = [
    "gauss_legendre",
    "composite_rule",
    "Rule",
    "DEFAULT_RULE",
    "REFINED_RULE",
    "PANEL_NODES",
    "FAR_SLOT_NODES",
    "LOG_PANEL",
    "T_FLOOR",
    "GRADE_RATIO",
    "GRADE_LEVELS",
]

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


@dataclass(frozen=True)
class Rule:
    """Sizes of one parity-shell evaluation.

    panel_nodes: Gauss--Legendre nodes per panel; far_slot_nodes: nodes on a remainder slot
    [a, b] with b <= 2a; log_panel: panel length in u = log t; exact_polynomials: use the
    ceil(degree/2)-node rule that is exact for a polynomial density (``poly_degree``).
    """

    panel_nodes: int = PANEL_NODES
    far_slot_nodes: int = FAR_SLOT_NODES
    log_panel: float = LOG_PANEL
    exact_polynomials: bool = True


#: the rule of every ordinary call
DEFAULT_RULE = Rule()
#: about twice the degree on panels half as long in log t, no polynomial shortcut: the reference
#: against which the default rule's error is estimated
REFINED_RULE = Rule(panel_nodes=24, far_slot_nodes=20, log_panel=0.5, exact_polynomials=False)


@lru_cache(maxsize=None)
def gauss_legendre(m: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss--Legendre nodes and weights on [0, 1].

    >>> x, w = gauss_legendre(2)
    >>> [round(float(v), 12) for v in x], [float(v) for v in w]
    ([0.211324865405, 0.788675134595], [0.5, 0.5])
    """
    x, w = np.polynomial.legendre.leggauss(m)
    return 0.5 * (x + 1.0), 0.5 * w


def _graded_pieces(a: float, b: float, toward_left: bool, both: bool) -> list[tuple[float, float]]:
    """[a, b] cut geometrically (ratio GRADE_RATIO, GRADE_LEVELS levels) toward a (or b), or both ends."""
    cuts = [GRADE_RATIO**k for k in range(GRADE_LEVELS + 1)]  # 1, q, q^2, ...
    pieces = [(cuts[k + 1], cuts[k]) for k in range(GRADE_LEVELS)] + [(0.0, cuts[-1])]
    if toward_left:
        sub = [(a + (b - a) * lo, a + (b - a) * hi) for lo, hi in pieces]
    else:
        sub = [(b - (b - a) * hi, b - (b - a) * lo) for lo, hi in pieces]
    if both:
        # grade toward both ends: split the single panel in half
        half = [(0.5 * lo, 0.5 * hi) for lo, hi in pieces]
        sub = [(a + (b - a) * lo, a + (b - a) * hi) for lo, hi in half] + [
            (b - (b - a) * hi, b - (b - a) * lo) for lo, hi in half
        ]
    return sub


@lru_cache(maxsize=None)
def composite_rule(panels: int, m: int = PANEL_NODES, grade_left: bool = False, grade_right: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss--Legendre on [0, 1]: ``panels`` equal panels of ``m`` nodes.

    With ``grade_left`` (``grade_right``) the first (last) panel is replaced by
    geometrically shrinking panels toward 0 (1), ratio ``GRADE_RATIO`` and
    ``GRADE_LEVELS`` levels: exponential convergence for integrands with an
    algebraic endpoint singularity such as (x - lo)^(a - 1).

    >>> x, w = composite_rule(1, 8, grade_left=True)
    >>> round(float(np.sum(w / np.sqrt(x))), 12)           # int_0^1 x^(-1/2) dx = 2
    2.0
    """
    x0, w0 = gauss_legendre(m)
    edges = np.linspace(0.0, 1.0, panels + 1)
    xs, ws = [], []
    for j in range(panels):
        a, b = edges[j], edges[j + 1]
        first, last = grade_left and j == 0, grade_right and j == panels - 1
        both = grade_left and grade_right and panels == 1
        sub = _graded_pieces(a, b, first, both) if (first or last) else [(a, b)]
        for lo, hi in sub:
            xs.append(lo + (hi - lo) * x0)
            ws.append((hi - lo) * w0)
    return np.concatenate(xs), np.concatenate(ws)
