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
    "ORDER_OF_MAGNITUDE_DECADES",
    "printed_half_unit",
]

#: Independent methods must agree to within this fraction of the printed half-unit
#: (e.g. 0.0005 for a number printed to 3 decimals): rounding, not method noise, must decide.
METHOD_SPREAD_FRACTION = 0.1
#: Relative agreement demanded of an exact identity evaluated in float64 / mpmath: a smooth
#: quadrature reaches 1e-12; 1e-9 leaves room for conditioning and is far below any printed digit.
IDENTITY_RTOL = 1e-9
#: "~", "of order", "roughly": only the decade is asserted; half a decade either way.
ORDER_OF_MAGNITUDE_DECADES = 0.5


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
        f"|log10(x / p)| <= {ORDER_OF_MAGNITUDE_DECADES} (the same decade), methods agreeing to "
        "the same rule",
        "the paper writes '~', '≈ order', 'roughly' or prints a round-off-level number: only the "
        "order of magnitude is asserted",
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


