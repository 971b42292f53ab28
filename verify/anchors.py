"""Every claim anchored in the paper's text: its quote, and its printed value read from the quote.

The table ``verify/data/anchors.toml`` gives each claim id its ``quote`` (a verbatim,
whitespace-normalized substring of the paper source, unique in it -- see :mod:`verify.paper`), the
``pick`` (which number token of the quote is the printed value, for claims built with
``printed=FROM_QUOTE``, or ``paper_value=FROM_QUOTE`` for a bound that keeps ``printed=None``) and a ``note`` (set when the quote is the nearest sentence rather than the
claim's own words, e.g. a proof step the paper leaves implicit).  :func:`attach` puts them on the
claims (``Claim.quote``, ``quote_pick``, ``quote_note``); :func:`resolve` looks a claim's quote up in a
version of the paper and, for a ``FROM_QUOTE`` claim, sets ``printed`` and ``paper_value`` from the
number the paper prints there (a revised number is judged as the new number).  A quote that is not
found makes the claim *stale*, with the closest passage of the text as its detail.

Example
-------
>>> from verify.model import FROM_QUOTE, Claim, Recomputed
>>> from verify.paper import Paper
>>> c = Claim(id="demo", ref="r", statement="K* = {printed}", kind="value", printed=FROM_QUOTE,
...           quote="For D2 with $K^* = -0.928$,", quote_pick=0, recompute=lambda ctx: Recomputed())
>>> r, stale = resolve(c, Paper("v2", "For D2 with $K^* = -0.930$, we swept."))
>>> r.printed, r.paper_value, r.statement, stale
('-0.930', -0.93, 'K* = -0.930', None)
>>> resolve(c, Paper("v3", "For D3 with a margin we swept."))[1][:40]
'quote not found in v3; closest passage ('
"""

from __future__ import annotations

import dataclasses
import functools
import tomllib
from dataclasses import dataclass
from importlib import resources
from typing import Mapping, Optional, Sequence

from verify.model import FROM_QUOTE, Claim
from verify.paper import Paper, closest_passage, find_quote, normalize, shipped_paper

__all__ = ["Anchor", "ANCHORS_FILE", "anchors", "attach", "resolve", "resolve_all"]

ANCHORS_FILE = "data/anchors.toml"


@dataclass(frozen=True)
class Anchor:
    """A claim's quote, its pick (None: the quote holds no value the claim reads) and note."""

    quote: str
    pick: Optional[int] = None
    note: str = ""


@functools.lru_cache(maxsize=1)
def anchors() -> Mapping[str, Anchor]:
    """The table of ``verify/data/anchors.toml``: claim id -> :class:`Anchor`."""
    raw = tomllib.loads(resources.files("verify").joinpath(ANCHORS_FILE).read_text(encoding="utf-8"))
    return {cid: Anchor(normalize(a["quote"]), a.get("pick"), a.get("note", "")) for cid, a in raw.items()}


def attach(claims: Sequence[Claim], table: Optional[Mapping[str, Anchor]] = None) -> list[Claim]:
    """``claims`` with the quote, pick and note of the table (a claim that has a quote keeps it)."""
    table = anchors() if table is None else table
    out = []
    for c in claims:
        a = table.get(c.id)
        if c.quote is None and a is not None:
            c = dataclasses.replace(c, quote=a.quote, quote_pick=a.pick if a.pick is not None else 0, quote_note=a.note)
        out.append(c)
    return out


def _with_paper_value(recompute, value, printed=None):
    """A ``functools.partial`` hook that takes the paper's number (``paper_value=``) gets the resolved one;
    a hook that takes the number as printed (``printed=``) gets the printed string."""
    if isinstance(recompute, functools.partial):
        kw = dict(recompute.keywords)
        if "paper_value" in kw:
            kw["paper_value"] = value
        if "printed" in kw and printed is not None:
            kw["printed"] = printed
        if kw != recompute.keywords:
            return functools.partial(recompute.func, *recompute.args, **kw)
    return recompute


def resolve(claim: Claim, paper: Paper) -> tuple[Claim, Optional[str]]:
    """(the claim as ``paper`` states it, None) or (the claim, stale detail) when its quote is not in
    ``paper`` exactly once.  A claim without a quote is returned as it is."""
    if claim.quote is None:
        return claim, None
    m = find_quote(claim.quote, paper)
    if m is None:
        passage, ratio = closest_passage(claim.quote, paper)
        short = passage if len(passage) <= 300 else passage[:297] + "..."
        return claim, (f"quote not found in {paper.source}; closest passage (similarity {ratio:.2f}): "
                       f"'{short}'" if passage else f"quote not found in {paper.source}; no similar passage")
    if FROM_QUOTE not in (claim.printed, claim.paper_value):
        return claim, None
    toks = m.tokens()
    if not 0 <= claim.quote_pick < len(toks):
        return claim, f"quote found in {paper.source}, but it holds {len(toks)} number(s), not a number #{claim.quote_pick}: '{m.text[:200]}'"
    printed, value = toks[claim.quote_pick].printed, toks[claim.quote_pick].value
    if claim.printed != FROM_QUOTE:  # paper_value=FROM_QUOTE: a bound the paper prints (the claim keeps printed=None)
        return dataclasses.replace(claim, paper_value=value, recompute=_with_paper_value(claim.recompute, value)), None
    return dataclasses.replace(claim, printed=printed, paper_value=value, statement=claim.statement.replace("{printed}", printed),
                               recompute=_with_paper_value(claim.recompute, value, printed)), None


def resolve_all(claims: Sequence[Claim], paper: Optional[Paper] = None) -> tuple[list[Claim], dict[str, str]]:
    """Every claim resolved against ``paper`` (default: the shipped one), and {id: stale detail}."""
    paper = shipped_paper() if paper is None else paper
    out, stale = [], {}
    for c in claims:
        r, detail = resolve(c, paper)
        if detail is not None:
            stale[c.id] = detail
            if FROM_QUOTE in (r.printed, r.paper_value) and paper is not shipped_paper():  # reported with the shipped paper's number
                r = resolve(c, shipped_paper())[0]
        out.append(r)
    return out, stale
