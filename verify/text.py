"""How the reports print a claim: numbers as numbers, the paper's relation, the interval.

Shared by the terminal summary (:mod:`verify.reports`), the Markdown report and the errata.

Example
-------
>>> short(None), short(0.30354712), short(True)
('-', '0.303547', 'yes')
"""

from __future__ import annotations

from typing import Any

from verify.model import Outcome

__all__ = ["short", "paper_text", "recomputed_text"]


def short(x: Any, digits: int = 6) -> str:
    """A number as a number (``digits`` significant digits), never a numpy repr; None as '-'."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    try:
        return f"{float(x):.{digits}g}"
    except (TypeError, ValueError):
        return str(x)


def paper_text(o: Outcome) -> str:
    """What the paper says, with the claim's relation: ``x < 0``, ``-0.928``, ``holds``."""
    c = o.claim
    v = c.printed or short(c.paper_value)
    if c.relation is not None:
        return f"x {c.relation} {v}"
    return v if c.paper_value is not None or c.printed else "(no number: the stated property)"


def recomputed_text(o: Outcome) -> str:
    """The recomputed value with its 95 % interval when it has one."""
    r = o.recomputed
    if r is None:
        return "(not recomputed)"
    v = short(r.value)
    if r.interval is not None:
        v += f" [{short(r.interval[0])}, {short(r.interval[1])}]"
    return v
