r"""The truncated normal (D3) in Arb: PV and log integrals by ``acb.integral`` on a contour below the pole.

*Truncated normal* (D3, :math:`\rho` entire): with :math:`F = b\rho` or :math:`F = g`,

.. math:: \mathrm{PV}\!\int \frac{F(b)}{b-s}\,db = \int_\gamma \frac{F(b)-F(s)}{b-s}\,db
          + F(s)\log\frac{b_{\max}-s}{s-b_{\min}},

where the subtracted integrand is *entire* in :math:`b` (removable singularity), so by
Cauchy's theorem its real-axis integral equals the integral along the polygon
:math:`\gamma: b_{\min} \to s_0 - i d \to b_{\max}` (:math:`s_0` = midpoint of the ball
:math:`s`, :math:`d` = :data:`CONTOUR_DEPTH`), which stays a distance :math:`\ge 0.18`
from the pole. ``acb.integral`` then gives a rigorous enclosure (the integrand is
meromorphic, so any box touching the pole yields a non-finite ball and is bisected).
Cross-check (:meth:`TruncatedNormalDensity.pv_contour_residue`): for a path passing *below* the pole, the small
semicircle is traversed counter-clockwise through angle :math:`\pi`, so
:math:`\int_\gamma F/(b-s)\,db = \mathrm{PV} + i\pi F(s)`
(e.g. :math:`F = 1`: :math:`\int_\gamma db/(b-s) = \log\frac{b_{\max}-s}{s-b_{\min}} + i\pi`).
For :math:`J`: :math:`\ell(b) = \log(i(b-s)) - i\pi/2` is analytic off the upward ray
:math:`s + i[0, \infty)`, equals :math:`\log|b-s|` for real :math:`b > s` and
:math:`\log|b-s| - i\pi` for real :math:`b < s`; the singularity at :math:`s` is integrable,
so :math:`\int_{b_{\min}}^{b_{\max}}\rho\log|b-s|\,db = \mathrm{Re}\int_\gamma \rho\,\ell\,db`
(and :math:`\mathrm{Im} = -\pi\int_{b_{\min}}^{s}\rho`, checked in the tests). The log is
called with ``analytic=`` forwarded, as ``acb.integral`` requires for branch cuts.

>>> import flint
>>> from flint import arb, fmpq
>>> d3 = TruncatedNormalDensity("D3", fmpq(1), fmpq(3, 10), fmpq(1, 2), fmpq(3, 2))
>>> with flint.ctx.workprec(64):
...     sub, res = d3.pv_cauchy("f", arb(1)), d3.pv_contour_residue("f", arb(1))
>>> sub.overlaps(res)                                 # subtraction and residue routes agree
True
"""

from __future__ import annotations

from typing import Callable

from flint import acb, arb, fmpq

from proofs_checks.references.arb.densities import ArbDensity

__all__ = ["CONTOUR_DEPTH", "TruncatedNormalDensity"]

CONTOUR_DEPTH = fmpq(1, 4)
"""Depth d of the vertex s0 - i d of the D3 contour: keeps the path >= 0.18 from the pole."""


class TruncatedNormalDensity(ArbDensity):
    """rho = exp(-(b - mu)^2/(2 sigma^2))/Z on [lo, hi]; Z by arb erf; PV and log by contours."""

    def __init__(self, name: str, mu: fmpq, sigma: fmpq, lo: fmpq, hi: fmpq, depth: fmpq = CONTOUR_DEPTH):
        self.name, self.mu, self.sigma, self.lo, self.hi = name, mu, sigma, lo, hi
        self.depth = depth

    def _consts(self) -> tuple[arb, arb, arb]:
        mu, sig = arb(self.mu), arb(self.sigma)
        root2s = sig * arb(2).sqrt()
        z = sig * (arb.pi() / 2).sqrt() * (((arb(self.hi) - mu) / root2s).erf() - ((arb(self.lo) - mu) / root2s).erf())
        return mu, sig, z

    def _rho(self, b):
        mu, sig, z = self._consts()
        return (-((b - mu) ** 2) / (2 * sig * sig)).exp() / z

    def _F(self, which: str) -> Callable:
        mu, sig, z = self._consts()
        two_sig2 = 2 * sig * sig

        def rho(b):
            return (-((b - mu) ** 2) / two_sig2).exp() / z

        if which == "f":
            return lambda b: b * rho(b)
        # g = 2 b rho + b^2 rho',  rho' = -(b - mu)/sigma^2 rho
        return lambda b: rho(b) * (2 * b - b * b * (b - mu) / (sig * sig))

    def _contour_vertex(self, s: arb) -> acb:
        return acb(s.mid(), -arb(self.depth))

    def _path_integral(self, integrand: Callable, s: arb) -> acb:
        v = self._contour_vertex(s)
        lo, hi = acb(arb(self.lo)), acb(arb(self.hi))
        return acb.integral(integrand, lo, v) + acb.integral(integrand, v, hi)

    def pv_cauchy(self, which: str, s: arb) -> arb:
        F = self._F(which)
        s_c = acb(s)
        Fs = F(s_c)
        total = self._path_integral(lambda b, analytic: (F(b) - Fs) / (b - s_c), s)
        if not total.imag.contains(0):
            raise ArithmeticError(f"imaginary part of an entire real integrand is {total.imag}, not 0")
        lo, hi = arb(self.lo), arb(self.hi)
        return total.real + Fs.real * ((hi - s) / (s - lo)).log()

    def pv_contour_residue(self, which: str, s: arb) -> arb:
        """Cross-check: PV int F/(b - s) = int_gamma F/(b - s) db - i pi F(s), path below the pole."""
        F = self._F(which)
        s_c = acb(s)
        total = self._path_integral(lambda b, analytic: F(b) / (b - s_c), s) - acb(0, 1) * arb.pi() * F(s_c)
        if not total.imag.contains(0):
            raise ArithmeticError(f"residue-corrected contour integral has imaginary part {total.imag}")
        return total.real

    def log_moment_complex(self, s: arb) -> acb:
        """int_gamma rho(b) [log(i(b - s)) - i pi/2] db; Re = int rho log|b - s|, Im = -pi P(B < s)."""
        s_c = acb(s)
        shift = acb(0, 1) * arb.pi() / 2
        i = acb(0, 1)
        return self._path_integral(lambda b, analytic: self._rho(b) * ((i * (b - s_c)).log(analytic=analytic) - shift), s)

    def log_moment(self, s: arb) -> arb:
        return self.log_moment_complex(s).real

    def mass(self) -> arb:
        return arb(1)  # Z is the exact normalizer (erf formula), so int rho = 1 identically

    def rho_at(self, b: arb) -> arb:
        return self._rho(b)
