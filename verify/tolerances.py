"""The tolerance rules: how close a recomputed value must come to what the paper says.

One :class:`Tolerance` per kind of claim (plus the two value variants the paper's wording
forces: "~"-numbers and Monte-Carlo figures), each with its criterion and its reason.  A claim
names its rule (:attr:`verify.model.Claim.rule`, default: its kind); the judge of each rule is in
:mod:`verify.judges`.

Example
-------
>>> TOLERANCES["value.approx"].kind
'value'
>>> printed_half_unit("-0.928")
0.0005
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Mapping

__all__ = [
    "Tolerance",
    "TOLERANCES",
    "METHOD_SPREAD_FRACTION",
    "IDENTITY_RTOL",
    "APPROX_FACTOR",
    "ONE_SIDED_RTOL",
    "EXPONENT_FIT_ATOL",
    "printed_half_unit",
]

#: Independent methods must agree to within this fraction of the printed half-unit
#: (e.g. 0.0005 for a number printed to 3 decimals): rounding, not method noise, must decide.
METHOD_SPREAD_FRACTION = 0.1
#: Relative agreement demanded of an exact identity evaluated in float64 / mpmath: a smooth
#: quadrature reaches 1e-12; 1e-9 leaves room for conditioning and is far below any printed digit.
IDENTITY_RTOL = 1e-9
#: "~", "approximately", "roughly", "near", "one decade": the paper prints such numbers with one
#: significant digit and asserts them only loosely, so the recomputed value must lie within a factor
#: APPROX_FACTOR of it, 1/2 <= x/p <= 2 (a relative criterion).  Two is the usual reading of
#: "approximately" for a one-digit number; the earlier half-decade rule (a factor 3.16) accepted 4.2
#: for "one decade" (10), which no reader would call approximately ten.
APPROX_FACTOR = 2.0
#: A one-sided difference quotient (J(K+h) - J(K))/h, Richardson-extrapolated from h and h/2
#: (h = 1e-7, mpmath at >= 20 digits), has truncation error O(h^2 J''') ~ 1e-14 relative and rounding
#: ~ 1e-13 (measured: 3e-14 for D1, D2 at K = -1.05); 1e-10 leaves a factor > 1000 above both, and a
#: one-sided limit that differed from the PV gradient would differ at O(1).
ONE_SIDED_RTOL = 1e-10
#: An exponent measured from an implemented rule (numerics' Algorithm 1/2 parameter functions, its
#: KDE bandwidth rule) by the exact log-ratio of its values at eta = 1e-100 and 1e-120: a ceiling
#: changes nothing at float precision there, and a log(1/eta) factor (n*) shifts the log-ratio by
#: ln(120/100)/ln(1e20) = 0.004 (measured: 1.00396 for Algorithm 1's n* N); a variance measured at
#: R = 1e-4, 1e-5 deviates from its power by the O(1) paired part, 2e-4.  0.02 is 5x above both and
#: below half the smallest gap between distinct exponents the paper states (7/6 - 9/8 = 1/24).
EXPONENT_FIT_ATOL = 0.02


@dataclass(frozen=True)
class Tolerance:
    """The tolerance rule of one kind of claim, stated once, with its reason."""

    rule: str
    kind: str
    criterion: str
    reason: str


#: The tolerance table: one rule per kind (plus the two value variants the paper's wording
#: forces: "~"-numbers and Monte-Carlo figures).  A claim names its rule; the default is its kind.
TOLERANCES: Mapping[str, Tolerance] = {
    "value": Tolerance(
        "value",
        "value",
        "the recomputed value rounds to the printed number at its printed digits "
        "(|x - p| <= half a unit of the last printed digit) AND the independent methods "
        f"agree with each other to within {METHOD_SPREAD_FRACTION} of that half-unit",
        "a printed number states its own precision; the methods must agree far better than it "
        "so that the comparison is decided by the paper's rounding, not by numerical noise",
    ),
    "value.approx": Tolerance(
        "value.approx",
        "value",
        f"1/{APPROX_FACTOR:g} <= x/p <= {APPROX_FACTOR:g} (within a factor {APPROX_FACTOR:g}, same sign), "
        "the methods agreeing with each other to the same factor",
        "the paper writes '~', 'approximately', 'roughly', 'near' or 'one decade' before a one-digit "
        "number: a loose relative statement, read as a factor of two either way",
    ),
    "value.monte_carlo": Tolerance(
        "value.monte_carlo",
        "value",
        "the paper's number lies inside the recomputed 95% interval (over seeds), or, for a number "
        "printed to few digits, the interval meets the set of values that round to it",
        "a Monte-Carlo figure is a random variable; a printed realization is confirmed when it is "
        "a plausible draw of the same experiment",
    ),
    "identity": Tolerance(
        "identity",
        "identity",
        f"the underlying check passed and, when the paper gives a number, |x - p| <= {IDENTITY_RTOL:g}*max(1,|p|)",
        "an identity is exact; float64/mpmath evaluation error of a well-conditioned quadrature is "
        "orders of magnitude below this",
    ),
    "inequality": Tolerance(
        "inequality",
        "inequality",
        "the stated relation holds for the recomputed value against the paper's bound (for a "
        "Monte-Carlo interval: the whole interval on the claimed side; straddling = inconclusive)",
        "an inequality is a yes/no statement: no slack is granted; the margin is reported",
    ),
    "rate": Tolerance(
        "rate",
        "rate",
        "a theoretical exponent equals the paper's exactly (rational arithmetic); an empirical "
        "slope is confirmed when the paper's slope lies in the recomputed 95% interval",
        "exponents are exact rationals; fitted slopes carry sampling error, so slopes are compared "
        "through intervals",
    ),
    "assumption": Tolerance(
        "assumption",
        "assumption",
        "the property the paper asserts (holds / fails) is the one the density reports",
        "an assumption is a yes/no property of the density",
    ),
    "algorithm": Tolerance(
        "algorithm",
        "algorithm",
        "the implemented parameter rule / step agrees with the paper's formula exactly "
        "(integers) or to IDENTITY_RTOL (reals), and the underlying check passed",
        "an algorithm is a specification: any deviation is a different algorithm",
    ),
}


def printed_half_unit(printed: str) -> float:
    """Half a unit of the last printed digit of ``printed`` (e.g. "-0.928" -> 5e-4, "1.1e5" -> 5e3).

    >>> printed_half_unit("-0.928")
    0.0005
    >>> printed_half_unit("31.30")
    0.005
    >>> printed_half_unit("1.1e5")
    5000.0
    >>> printed_half_unit("4")
    0.5
    """
    s = printed.strip().lower().replace("\u2212", "-")
    m = re.fullmatch(r"[-+]?(\d*)(?:\.(\d*))?(?:e([-+]?\d+))?%?", s)
    if not m or (m.group(1) == "" and not m.group(2)):
        raise ValueError(f"printed must be a decimal literal like '-0.928' or '1.1e5'; got {printed!r}")
    decimals = len(m.group(2) or "")
    exp = int(m.group(3) or 0)
    return 0.5 * 10.0 ** (exp - decimals)


