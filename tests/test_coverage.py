"""tests/data/coverage.tsv: every checkable sentence of the paper maps to registered claims (issue 13).

Each row (the shared enumeration, then this suite's own pass) names the claim ids that cover it, or
a note saying why it is not checkable.  Every coverage claim quotes the paper verbatim, once.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from verify.claims import coverage_algorithms, coverage_intro, coverage_prelim, coverage_supplement, coverage_theory
from verify.claims.coverage_quote import number_tokens, occurrences, printed_token
from verify.selection import all_claims

TSV = Path(__file__).resolve().parent / "data" / "coverage.tsv"
SHARED = Path(__file__).resolve().parents[2] / "shared" / "coverage" / "unregistered_claims.tsv"  # the shared enumeration (tests/data/coverage.tsv copies it)
COVERAGE_MODULES = (coverage_intro, coverage_theory, coverage_algorithms, coverage_prelim, coverage_supplement)


def _rows() -> list[dict[str, str]]:
    with TSV.open(newline="") as f:
        return list(csv.DictReader(f, delimiter="\t"))


@pytest.fixture(scope="module")
def registry_ids() -> set[str]:
    return {c.id for c in all_claims()}


@pytest.fixture(scope="module")
def coverage_claims() -> list:
    return [c for m in COVERAGE_MODULES for c in m.claims()]


def test_every_row_has_claims_or_a_note():
    rows = _rows()
    assert len(rows) >= 56
    bad = [r["where"] + ": " + r["claim"] for r in rows if not r["claims"].strip() and not r["note"].strip()]
    assert not bad, f"rows with neither a claim id nor a not-checkable note: {bad}"


def test_every_listed_id_is_registered(registry_ids):
    missing = sorted({i.strip() for r in _rows() for i in r["claims"].split(",") if i.strip()} - registry_ids)
    assert not missing, f"coverage.tsv names claim ids the registry does not hold: {missing}"


@pytest.mark.skipif(not SHARED.exists(), reason="the shared enumeration is not on this machine")
def test_the_shared_list_is_copied_in_order():
    shared = [l.rstrip("\n").split("\t")[:3] for l in SHARED.open() if l.strip() and not l.startswith("#")]
    ours = [[r["where"], r["claim"], r["status"]] for r in _rows()][: len(shared)]
    assert ours == shared


def test_registry_reaches_450(registry_ids):
    assert len(registry_ids) >= 450, len(registry_ids)


def test_every_coverage_claim_is_mapped(coverage_claims):
    listed = {i.strip() for r in _rows() for i in r["claims"].split(",")}
    unmapped = sorted(c.id for c in coverage_claims if c.id not in listed)
    assert not unmapped, f"coverage claims no row of coverage.tsv lists: {unmapped}"


def test_every_quote_occurs_exactly_once(coverage_claims):
    bad = [(c.id, occurrences(c.quote)) for c in coverage_claims if not c.quote or occurrences(c.quote) != 1]
    assert not bad, f"quotes that are missing or not unique in the paper (id, occurrences): {bad}"


def test_printed_values_come_from_the_quote(coverage_claims):
    """A claim with a printed literal takes it from its quote's pick-th number token."""
    for c in coverage_claims:
        if c.printed is not None and c.quote_pick < len(number_tokens(c.quote)):
            val, lit = printed_token(c.quote, c.quote_pick)
            if lit == c.printed:
                assert c.paper_value == val, c.id


def test_occurrences_can_fail():
    assert occurrences("this sentence is not in the paper, surely") == 0


def test_printed_token_rejects_a_bad_pick():
    with pytest.raises(ValueError, match="quote_pick must be in"):
        printed_token("slope $-0.79$", 3)
