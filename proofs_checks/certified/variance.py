r"""Exact moments of the naive estimator psi for piecewise-polynomial densities, in Arb, and their log-log slope.

:math:`\psi(B; K, \varepsilon) = B u/(u^2 + \varepsilon^2)`, :math:`u = 1 + BK` (sec. 4.1).  With
:math:`z = (i\varepsilon - 1)/K` one has :math:`u - i\varepsilon = K(b - z)` and
:math:`w = 1/(u - i\varepsilon)` has :math:`\mathrm{Re}\,w = u/(u^2+\varepsilon^2)`,
:math:`\mathrm{Im}\,w = \varepsilon/(u^2+\varepsilon^2) = \varepsilon|w|^2`, so

.. math:: E\psi = \mathrm{Re}\,\frac1K\int\frac{\rho(b)\,b}{b-z}\,db,\qquad
          E\psi^2 = \frac12\mathrm{Re}\,\frac{1}{K^2}\int\frac{\rho(b)\,b^2}{(b-z)^2}\,db
                  + \frac{1}{2\varepsilon}\mathrm{Im}\,\frac1K\int\frac{\rho(b)\,b^2}{b-z}\,db

(:math:`(\mathrm{Re}\,w)^2 = (\mathrm{Re}\,w^2 + |w|^2)/2`).  For a polynomial piece these are
closed forms in ``acb``: division by :math:`b - z` and a Taylor shift at :math:`z`, with
:math:`\log(c - z) - \log(a - z)` (both arguments have the same imaginary part
:math:`-\varepsilon/K \ne 0`, so the principal logarithm is continuous along the segment).
:func:`naive_variance` encloses Var[psi]; :func:`loglog_slope` the least-squares slope of
:math:`\log \mathrm{Var}` against :math:`\log\varepsilon` on given grid points (fig:variance(a)).

>>> import flint
>>> from flint import arb
>>> from proofs_checks.references.arb import arb_density
>>> with flint.ctx.workprec(128):
...     v = naive_variance(arb_density("D1"), arb(-1), arb("1e-6"))
>>> round(float((v * arb("1e-6")).mid()), 4)        # ~ pi rho(b_s)/(2|K|^3) = 1.5708
1.5708
"""

from __future__ import annotations

from typing import Sequence

from flint import acb, arb

from proofs_checks.references.arb.densities import PiecewisePolynomialDensity

__all__ = ["naive_moments", "naive_variance", "loglog_slope"]


def _c(x: object) -> acb:
    return x if isinstance(x, acb) else acb(arb(x))


def _divide(p: Sequence, z: acb) -> tuple[list, acb]:
    """p(b) = q(b)(b - z) + p(z), coefficients fmpq / arb / acb."""
    n = len(p) - 1
    if n == 0:
        return [], _c(p[0])
    q = [acb(0)] * n
    q[n - 1] = _c(p[n])
    for k in range(n - 1, 0, -1):
        q[k - 1] = _c(p[k]) + z * q[k]
    return q, _c(p[0]) + z * q[0]


def _int_over(p: Sequence, a: object, c: object, z: acb) -> acb:
    """int_a^c p(b)/(b - z) db for z off the real axis."""
    q, r = _divide(p, z)
    aa, cc = arb(a), arb(c)
    out = acb(0)
    for k, qk in enumerate(q):
        out += qk * ((cc ** (k + 1) - aa ** (k + 1)) / (k + 1))
    return out + r * ((acb(cc) - z).log() - (acb(aa) - z).log())


def _int_over_sq(p: Sequence, a: object, c: object, z: acb) -> acb:
    """int_a^c p(b)/(b - z)^2 db via p(b) = sum_j d_j (b - z)^j."""
    coeffs = [_c(x) for x in p]
    d = []
    while coeffs:
        q, r = _divide(coeffs, z) if len(coeffs) > 1 else ([], coeffs[0])
        d.append(r)
        coeffs = q
    ta, tc = acb(arb(a)) - z, acb(arb(c)) - z
    out = d[0] * (1 / ta - 1 / tc)
    if len(d) > 1:
        out += d[1] * (tc.log() - ta.log())
    for j in range(2, len(d)):
        out += d[j] * (tc ** (j - 1) - ta ** (j - 1)) / (j - 1)
    return out


def _times_b(p: Sequence, k: int) -> tuple:
    return (0,) * k + tuple(p)


def naive_moments(dens: PiecewisePolynomialDensity, K: arb, eps: arb) -> tuple[arb, arb]:
    """(E psi, E psi^2) under B ~ rho for the gain K < 0 and eps > 0 (balls)."""
    if not isinstance(dens, PiecewisePolynomialDensity):
        raise ValueError(f"dens must be a piecewise-polynomial Arb density (D1, D2, D4), got {type(dens).__name__}")
    if not (K < 0 and eps > 0):
        raise ValueError(f"need K < 0 and eps > 0, got K = {K}, eps = {eps}")
    z = acb(-1, eps) / acb(K)
    m1, s1, s2 = acb(0), acb(0), acb(0)
    for a, c, p in dens.pieces:
        m1 += _int_over(_times_b(p, 1), a, c, z)
        s1 += _int_over(_times_b(p, 2), a, c, z)
        s2 += _int_over_sq(_times_b(p, 2), a, c, z)
    mean = (m1 / K).real
    second = (s2 / (K * K)).real / 2 + (s1 / K).imag / (2 * eps)
    return mean, second


def naive_variance(dens: PiecewisePolynomialDensity, K: arb, eps: arb) -> arb:
    """Var[psi] = E psi^2 - (E psi)^2 (ball)."""
    mean, second = naive_moments(dens, K, eps)
    return second - mean * mean


def loglog_slope(xs: Sequence[arb], ys: Sequence[arb]) -> arb:
    """Least-squares slope of log y against log x (any log base: the slope is the same)."""
    if len(xs) != len(ys) or len(xs) < 2:
        raise ValueError(f"need two or more (x, y) pairs of equal length, got {len(xs)} and {len(ys)}")
    lx = [arb(x).log() for x in xs]
    ly = [arb(y).log() for y in ys]
    n = len(lx)
    mx = sum(lx, arb(0)) / n
    my = sum(ly, arb(0)) / n
    num = sum(((x - mx) * (y - my) for x, y in zip(lx, ly)), arb(0))
    den = sum(((x - mx) ** 2 for x in lx), arb(0))
    return num / den
