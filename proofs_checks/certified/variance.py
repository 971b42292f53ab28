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

:func:`paired_variance` encloses Var[psi~] of the symmetric-pairing estimator
(def:symmetric-pairing-estimator; fig:variance(b)): with :math:`b_s = -1/K`,
:math:`\delta_K = \min(b_s - b_{\min}, b_{\max} - b_s)`, :math:`\rho_\pm = \rho(b_s \pm s)`,
:math:`\psi_\pm = \psi(b_s \pm s)`, the estimator is :math:`\psi` off :math:`S_K = [b_s - \delta_K, b_s + \delta_K]`
and :math:`(\rho_+\psi_+ + \rho_-\psi_-)/(\rho_+ + \rho_-)` (the same at :math:`b_s \pm s`) on it, so
:math:`E\tilde\psi = E\psi` exactly and

.. math:: E\tilde\psi^2 = \int_{A_K}\rho\,\psi^2\,db + \int_0^{\delta_K}
          \frac{(\rho_+\psi_+ + \rho_-\psi_-)^2}{\rho_+ + \rho_-}\,ds ,

the first in closed form (the pieces cut to :math:`A_K`), the second by ``acb.integral`` (a rational
integrand, analytic on a neighbourhood of the segment except at the complex poles
:math:`s = \pm i\varepsilon/|K|`, which the adaptive bisection resolves; split at a kink).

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

__all__ = ["naive_moments", "naive_variance", "paired_variance", "loglog_slope"]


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


def _second_on(dens: PiecewisePolynomialDensity, z: acb, K: arb, eps: arb, lo: arb, hi: arb) -> arb:
    """int_lo^hi rho psi^2 db (closed form on the pieces cut to [lo, hi]; the cuts must be certified)."""
    s1, s2 = acb(0), acb(0)
    for a, c, p in dens.pieces:
        aa, cc = arb(a), arb(c)
        if not (cc > lo and aa < hi):
            if cc <= lo or aa >= hi:
                continue
            raise ArithmeticError(f"cannot place the piece [{a}, {c}] against [{lo}, {hi}]")
        u = lo if lo > aa else (aa if aa >= lo else None)
        v = hi if hi < cc else (cc if cc <= hi else None)
        if u is None or v is None:
            raise ArithmeticError(f"cannot cut the piece [{a}, {c}] to [{lo}, {hi}]")
        s1 += _int_over(_times_b(p, 2), u, v, z)
        s2 += _int_over_sq(_times_b(p, 2), u, v, z)
    return (s2 / (K * K)).real / 2 + (s1 / K).imag / (2 * eps)


def _piece_poly(dens: PiecewisePolynomialDensity, b: arb) -> tuple:
    for a, c, p in dens.pieces:
        if b > arb(a) and b < arb(c):
            return p
    raise ArithmeticError(f"point {b} is not certified inside one piece of {dens.name}")


def paired_variance(dens: PiecewisePolynomialDensity, K: arb, eps: arb) -> arb:
    """Var[psi~] of def:symmetric-pairing-estimator under B ~ rho (K < 0 with the pole inside the support)."""
    mean, _ = naive_moments(dens, K, eps)
    lo, hi = arb(dens.lo), arb(dens.hi)
    bs = -1 / K
    if not (bs > lo and bs < hi):
        raise ValueError(f"the pole b_s = {bs} must lie inside ({dens.lo}, {dens.hi})")
    if bs - lo < hi - bs:
        delta, a_lo, a_hi = bs - lo, 2 * bs - lo, hi
    elif hi - bs < bs - lo:
        delta, a_lo, a_hi = hi - bs, lo, 2 * bs - hi
    else:
        raise ArithmeticError("the pole is not certified off the support's midpoint")
    z = acb(-1, eps) / acb(K)
    outside = _second_on(dens, z, K, eps, a_lo, a_hi)
    # s-breaks where b_s + s or b_s - s crosses a kink: a ball beta; [beta.lower, beta.upper] is a sliver
    # on which either piece may hold, bounded by (width) x (the union of both integrands on the sliver)
    betas = [abs(arb(a) - bs) for a, _, _ in dens.pieces[1:]]
    betas = sorted((b for b in betas if b > 0 and b < delta), key=lambda b: float(b.mid()))
    kc, ec = acb(K), acb(eps) ** 2

    def integrand(pp: tuple, pm: tuple):
        def f(s, analytic):
            bp, bm = acb(bs) + s, acb(bs) - s
            rp = sum((acb(arb(c)) * bp ** k for k, c in enumerate(pp)), acb(0))
            rm = sum((acb(arb(c)) * bm ** k for k, c in enumerate(pm)), acb(0))
            den = kc * kc * s * s + ec
            return (rp * bp - rm * bm) ** 2 * (kc * s / den) ** 2 / (rp + rm)

        return f

    cuts = [arb(0)]
    for b in betas:
        cuts += [b.lower(), b.upper()]
    cuts.append(delta)
    inner = arb(0)
    for j, (u, v) in enumerate(zip(cuts[:-1], cuts[1:])):
        if j % 2 == 1:  # a sliver around a kink
            sl = u.union(v)
            f_lo = integrand(_piece_poly(dens, bs + (cuts[j - 1] + u) / 2), _piece_poly(dens, bs - (cuts[j - 1] + u) / 2))
            nxt = cuts[j + 2]
            f_hi = integrand(_piece_poly(dens, bs + (v + nxt) / 2), _piece_poly(dens, bs - (v + nxt) / 2))
            val = f_lo(acb(sl), False).real.union(f_hi(acb(sl), False).real)
            inner += val * (v - u)
            continue
        m = (u + v) / 2
        f = integrand(_piece_poly(dens, bs + m), _piece_poly(dens, bs - m))
        inner += acb.integral(f, acb(u), acb(v)).real
    return outside + inner - mean * mean
