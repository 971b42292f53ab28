"""Where an audit spends its time: the slowest claims and each section's share (``verify --profile``).

A claim's ``seconds`` (:func:`verify.audit.run_claim`) include work it computes first and shares
through the audit's cache (e.g. ``fig:variance.naive_slope.D1`` runs every experiment in full
mode); the profile says so rather than splitting that time.  Shares are of the audit's wall time;
what is left is the audit's own overhead and the background suites' wait.

Example
-------
>>> from verify.model import Claim, Outcome
>>> def out(cid, sec, s):
...     c = Claim(id=cid, ref="", statement="", kind="value", paper_value=1.0, printed="1", section=sec, recompute=lambda ctx: None)
...     return Outcome(c, "confirmed", "", None, None, s)
>>> print(profile_text([out("a", "sec2", 3.0), out("b", "sec6", 1.0)], wall=5.0, top=1))
profile: 2 claims, wall 5.0 s
slowest 1 claims:
     3.00 s   60.0%  a  [sec2]
share of the wall time by section:
  sec2       3.00 s   60.0%  (1 claims)
  sec6       1.00 s   20.0%  (1 claims)
  (other)    1.00 s   20.0%  (audit overhead, waiting on background suites)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

__all__ = ["Profile", "profile", "profile_text"]


@dataclass(frozen=True)
class Profile:
    """slowest: (claim id, section, seconds), slowest first; sections: (section, seconds, claims),
    in the paper's order; wall: the audit's wall time."""

    slowest: tuple[tuple[str, str, float], ...]
    sections: tuple[tuple[str, float, int], ...]
    wall: float
    n_claims: int


def profile(outcomes: Sequence, wall: float, top: int = 10) -> Profile:
    """The ``top`` slowest claims and the seconds per section of ``outcomes`` (:class:`verify.model.Outcome`)."""
    if top < 1:
        raise ValueError(f"top must be a positive integer, got {top!r}")
    rows = [(o.claim.id, o.claim.section or "(none)", float(o.seconds)) for o in outcomes]
    slowest = tuple(sorted(rows, key=lambda r: -r[2])[:top])
    order: list[str] = []
    secs: dict[str, list[float]] = {}
    for _, sec, s in rows:
        if sec not in secs:
            order.append(sec)
            secs[sec] = []
        secs[sec].append(s)
    return Profile(slowest, tuple((sec, sum(secs[sec]), len(secs[sec])) for sec in order), float(wall), len(rows))


def profile_text(outcomes: Sequence, wall: float, top: int = 10) -> str:
    """The profile as text: the slowest claims, then every section's seconds and share of ``wall``."""
    p = profile(outcomes, wall, top)
    w = p.wall if p.wall > 0 else 1.0
    lines = [f"profile: {p.n_claims} claims, wall {p.wall:.1f} s", f"slowest {len(p.slowest)} claims:"]
    lines += [f"  {s:7.2f} s  {100 * s / w:5.1f}%  {cid}  [{sec}]" for cid, sec, s in p.slowest]
    lines.append("share of the wall time by section:")
    lines += [f"  {sec:8s} {s:6.2f} s  {100 * s / w:5.1f}%  ({n} claims)" for sec, s, n in p.sections]
    rest = p.wall - sum(s for _, s, _ in p.sections)
    lines.append(f"  {'(other)':8s} {rest:6.2f} s  {100 * rest / w:5.1f}%  (audit overhead, waiting on background suites)")
    return "\n".join(lines)
