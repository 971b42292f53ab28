"""Every claim anchored in the shipped paper: its quote found exactly once, printed values read from it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from verify import anchors
from verify.model import FROM_QUOTE
from verify.paper import Paper, closest_passage, count_quote, find_quote, load_paper, number_tokens, printed_from_quote, shipped_paper
from verify.selection import all_claims

BASELINE = Path("/work/baseline/quick_merged.json")


def test_every_claim_has_a_quote_found_exactly_once():
    paper = shipped_paper()
    claims = all_claims(resolve=False)
    missing = [c.id for c in claims if not c.quote]
    assert not missing
    bad = [(c.id, count_quote(c.quote, paper)) for c in claims if count_quote(c.quote, paper) != 1]
    assert not bad, bad
    assert set(anchors.anchors()) <= {c.id for c in claims}  # no anchor for a claim that does not exist (newer claims carry quote= inline)


def test_printed_values_come_from_the_quote_and_equal_the_registry_values():
    raw = {c.id: c for c in all_claims(resolve=False)}
    resolved = {c.id: c for c in all_claims()}
    from_quote = [cid for cid, c in raw.items() if c.printed == FROM_QUOTE]
    bounds = [cid for cid, c in raw.items() if c.paper_value == FROM_QUOTE and c.printed is None]
    assert len(from_quote) >= 59 and len(bounds) >= 5
    for cid in from_quote + bounds:
        c = resolved[cid]
        printed, value = printed_from_quote(c.quote, c.quote_pick)
        assert c.paper_value == value and "{printed}" not in c.statement, cid
        assert c.printed == (printed if cid in from_quote else None), cid
    if BASELINE.exists():  # the printed numbers of the registry before the quotes: unchanged
        old = {d["id"]: d for d in json.loads(BASELINE.read_text())["claims"]}
        diff = [cid for cid, c in resolved.items() if cid in old and (old[cid]["printed"], old[cid]["paper_value"]) != (c.printed, c.paper_value)]
        assert not diff, diff


@pytest.mark.parametrize("text, printed", [
    (r"$K^* = -0.928$", ["-0.928"]), (r"$\{-0.835, 12.96\}$", ["-0.835", "12.96"]), (r"$1.1\!\times\!10^5$", ["1.1e5"]),
    (r"$4.3\!\cdot\!10^{2}$ and $2.6 \cdot 10^{-14}$", ["4.3e2", "2.6e-14"]), (r"near $10^{1}$, h = 10^{-3}", ["1e1", "1e-3"]),
    (r"within $0.2\%$", ["0.2%"]), (r"$\mu_0 = 6.96$, D1--D3, SM6, \cref{eq:a2}", ["6.96"]), (r"$L_0 = 31.30$", ["31.30"]),
    (r"$[K^* - 0.14, K^* + 0.14]$", ["0.14", "0.14"]), (r"O(\varepsilon^{-1})", ["-1"]),
])
def test_number_token_grammar(text, printed):
    assert [t.printed for t in number_tokens(text)] == printed


def test_percent_value_and_pick_range():
    assert printed_from_quote(r"to within $0.2\%$", 0) == ("0.2%", 0.002)
    with pytest.raises(IndexError):
        printed_from_quote("no numbers here", 0)


def test_revised_number_is_read_and_missing_quote_is_stale():
    c = next(c for c in all_claims(resolve=False) if c.id == "sec6.setup.kstar.D2")
    text = shipped_paper().text.replace("-0.835, -0.928, -0.930", "-0.835, -0.950, -0.930")
    r, stale = anchors.resolve(c, Paper("v2", text))
    assert stale is None and r.printed == "-0.950" and r.paper_value == -0.95 and r.statement.endswith("K* = -0.950.")
    gone = Paper("v3", text.replace(c.quote.replace("-0.928", "-0.950"), "The critical points are listed in the table."))
    r, stale = anchors.resolve(c, gone)
    assert stale is not None and stale.startswith("quote not found in v3; closest passage")


def test_find_quote_requires_uniqueness_and_closest_passage_is_fast():
    p = Paper("x", "a $K = 1.5$ b. a $K = 2.5$ b.")
    assert find_quote("a $K = 1.5$ b.", p) is None  # numbers are wildcards: twice
    passage, ratio = closest_passage(r"finite-part Hessians $H \in \{11.18, 16.97\}$ via", shipped_paper())
    assert "finite-part Hessians" in passage and ratio > 0.6


def test_load_paper_bad_input(tmp_path):
    with pytest.raises(ValueError, match="no such file"):
        load_paper(tmp_path / "none.tex")
    (tmp_path / "bin").write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(ValueError, match="not a UTF-8 text"):
        load_paper(tmp_path / "bin")
    with pytest.raises(ValueError, match="not a file"):
        load_paper(tmp_path)
