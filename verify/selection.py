"""The registry of claims in paper order, and the selection of claims by id.

:func:`all_claims` collects every claim of :mod:`verify.claims` and sorts it by paper section
(:data:`SECTION_ORDER`, stable within a section); :func:`select_claims` keeps those whose id
matches fnmatch patterns (``verify --claim GLOB``).

Example
-------
>>> from verify.model import Claim, Recomputed
>>> pool = [Claim(id=f"demo.{i}", ref="r", statement="s", kind="identity", recompute=lambda ctx: Recomputed()) for i in "ab"]
>>> [c.id for c in select_claims(["demo.b"], pool)]
['demo.b']
"""

from __future__ import annotations

import fnmatch
from typing import Optional

from verify.claims import collect
from verify.model import SECTION_ORDER, Claim

__all__ = ["SECTION_ORDER", "all_claims", "select_claims"]

def all_claims(resolve: bool = True) -> list[Claim]:
    """Every claim of the registry, ordered by paper section, with its quote (:mod:`verify.anchors`);
    ids are unique.  ``resolve``: printed values read from the quotes in the shipped paper (False:
    ``printed=FROM_QUOTE`` left for :func:`verify.anchors.resolve_all` against another version)."""
    from verify import anchors

    claims = anchors.attach(collect())
    if resolve:
        claims = anchors.resolve_all(claims)[0]
    seen: dict[str, Claim] = {}
    for c in claims:
        if c.id in seen:
            raise ValueError(f"duplicate claim id {c.id!r}")
        seen[c.id] = c
    order = {s: i for i, s in enumerate(SECTION_ORDER)}
    return sorted(claims, key=lambda c: order.get(c.section, len(order)))


def select_claims(patterns: Optional[list[str]] = None, claims: Optional[list[Claim]] = None, resolve: bool = True) -> list[Claim]:
    """Claims whose id matches any of the fnmatch ``patterns`` (all when None/empty; the pool
    ``claims``, default :func:`all_claims` (``resolve``)).

    Raises ValueError naming a pattern that matches nothing.
    """
    if claims is None and patterns:  # resolve only the chosen claims (a quote's regex costs ~3 ms): the same claims
        from verify import anchors

        chosen = select_claims(patterns, all_claims(resolve=False))
        return anchors.resolve_all(chosen)[0] if resolve else chosen
    pool = all_claims(resolve) if claims is None else claims
    if not patterns:
        return list(pool)
    chosen: list[Claim] = []
    for p in patterns:
        hit = [c for c in pool if fnmatch.fnmatchcase(c.id, p)]
        if not hit:
            raise ValueError(f"--claim {p!r} matches no claim id (see --list)")
        for c in hit:
            if c not in chosen:
                chosen.append(c)
    return [c for c in pool if c in chosen]
