"""One rule for settings the paper leaves open (issue 11, point 3), and the regime reasons (point 5).

Where the paper does not state a setting that the recomputed number depends on (a fit range, a
grid, the definition of N(eta), an integrator), the claim evaluates a documented
:class:`ReadingFamily` of readings of that setting.  The family names its *natural* reading, chosen
from the text and the mathematics alone, without looking at the paper's number.  Then:

* confirmed   if the natural reading reproduces the printed value (the claim's own judge decides,
  from the natural reading's value and interval);
* inconclusive if only another reading of the family reproduces it (:func:`judge_family` returns
  the reason);
* discrepancy  if no reading does (the claim's judge decides, from the natural reading).

So the paper's number never steers the verdict towards "inconclusive" when the natural reading
already decides it.  Claims that share an open setting share its family (module-level constants of
the experiment that owns the setting) and therefore its rule.

Whether one reading "reproduces" the printed value is decided by the claim's own judge
(:func:`reproduced` runs :data:`verify.judges.JUDGES` on that reading's :class:`~verify.model.Recomputed`).

Two fixed reasons (point 5): :data:`QUICK_UNDER_RESOLVED` for a statistical claim whose quick-mode
interval does not decide it, :func:`outside_regime` for an asymptotic claim measured where the
schedule or range is not the paper's.

Example
-------
>>> fam = ReadingFamily("fit range", ("[1e-5, 1e-2]", "[1e-7, 1e-1]"), "[1e-5, 1e-2]", "the eps range of the slope fit")
>>> judge_family(fam, {"[1e-5, 1e-2]": True, "[1e-7, 1e-1]": False}).reason is None
True
>>> judge_family(fam, {"[1e-5, 1e-2]": False, "[1e-7, 1e-1]": True}).status
'other'
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Optional

from verify.model import Claim, Recomputed

__all__ = [
    "QUICK_UNDER_RESOLVED",
    "ReadingFamily",
    "FamilyJudgement",
    "judge_family",
    "reproduced",
    "outside_regime",
]

#: the reason of a statistical claim that quick mode cannot decide (issue 11, point 5)
QUICK_UNDER_RESOLVED = "under-resolved in quick mode; run --full"


@dataclass(frozen=True)
class ReadingFamily:
    """A documented family of readings of one setting the paper leaves open.

    name: the setting ("fit range of the naive-variance slope"); readings: their labels, in a fixed
    order; natural: the label of the natural reading (one of ``readings``); doc: why the natural
    reading is natural and what the others are (written without the paper's number).
    """

    name: str
    readings: tuple[str, ...]
    natural: str
    doc: str

    def __post_init__(self) -> None:
        if len(set(self.readings)) != len(self.readings) or not self.readings:
            raise ValueError(f"readings must be a non-empty tuple of distinct labels, got {self.readings!r}")
        if self.natural not in self.readings:
            raise ValueError(f"natural must be one of {self.readings!r}, got {self.natural!r}")


@dataclass(frozen=True)
class FamilyJudgement:
    """The outcome of the family rule.

    status: "natural" (the natural reading reproduces the printed value), "other" (only other
    readings do: ``reason`` is the inconclusive reason), "none" (no reading does).
    reproducing: the labels that reproduce it.
    """

    family: str
    natural: str
    status: str
    reproducing: tuple[str, ...]
    reason: Optional[str]


def judge_family(family: ReadingFamily, reproduces: Mapping[str, bool], values: Optional[Mapping[str, str]] = None) -> FamilyJudgement:
    """Apply the rule to ``reproduces`` ({reading label: does it reproduce the printed value}).

    ``values`` ({label: short text of that reading's result}) go into the reason.  Every reading of
    the family must be judged (ValueError naming the missing ones otherwise).
    """
    missing = [r for r in family.readings if r not in reproduces]
    if missing:
        raise ValueError(f"reproduces must judge every reading of {family.name!r}; missing {missing!r}")
    ok = tuple(r for r in family.readings if reproduces[r])
    if family.natural in ok:
        return FamilyJudgement(family.name, family.natural, "natural", ok, None)
    if not ok:
        return FamilyJudgement(family.name, family.natural, "none", ok, None)
    vals = values or {}

    def show(r: str) -> str:
        return f"{r} ({vals[r]})" if r in vals else r

    reason = (f"the paper leaves {family.name} open; its printed value is reproduced only by the reading(s) "
              + ", ".join(show(r) for r in ok) + f", not by the natural reading {show(family.natural)} ({family.doc})")
    return FamilyJudgement(family.name, family.natural, "other", ok, reason)


def reproduced(rule: str, paper_value: float, rec: Recomputed, printed: Optional[str] = None, relation: Optional[str] = None) -> bool:
    """Whether ``rec`` (one reading) reproduces ``paper_value`` by the judge of ``rule``.

    >>> reproduced("rate", -1.0, Recomputed(value=-1.01, interval=(-1.05, -0.98)))
    True
    >>> reproduced("rate", -1.2, Recomputed(value=-1.01, interval=(-1.05, -0.98)))
    False
    """
    from verify.judges import JUDGES
    from verify.tolerances import TOLERANCES

    if rule not in TOLERANCES:
        raise ValueError(f"rule must be one of {sorted(TOLERANCES)}, got {rule!r}")
    c = Claim(id="reading", ref="", statement="", kind=TOLERANCES[rule].kind, paper_value=paper_value, printed=printed, relation=relation, rule=rule,
              recompute=lambda ctx: rec)
    return JUDGES[rule](c, rec).verdict == "confirmed"


def outside_regime(what: str) -> str:
    """The inconclusive reason of an asymptotic claim measured outside the paper's regime.

    >>> outside_regime("R = tau/2 at 2 of 3 eta")
    "measured outside the paper's regime (R = tau/2 at 2 of 3 eta), so the claim is not decided there"
    """
    return f"measured outside the paper's regime ({what}), so the claim is not decided there"
