"""The findings: what each discrepancy means for the paper, graded by severity, with its correction.

A discrepancy alone does not tell a referee what to do.  This module holds, for every error of the
paper the audit can find, one :class:`Cause`: an id shared by every claim that follows from the same
error (the D4 Hessian appears in four claims, the remainder's sign in five), its ``severity``, the
``correction`` a referee can paste, and the claims it explains (fnmatch patterns on claim ids).
:func:`classify` attaches severity, correction and cause to a discrepancy; claims a cause explains
may carry their own severity or correction (``severity_of``, ``correction_of``: pattern -> text).

Severities (:data:`SEVERITIES`, most serious first):

* ``value`` -- a number the paper prints is wrong;
* ``statement`` -- a theorem, lemma, proposition, assumption or stated property is false for a case it covers;
* ``proof`` -- a proof step is wrong but the statement survives (the correction gives the repair);
* ``interpretation`` -- the text's explanation of a result is wrong;
* ``typo`` -- a sign, factor, strictness or label with no consequence for any conclusion.

A discrepancy no cause explains (a new one, or one from a revised paper: ``verify --paper``) gets
the cause ``unclassified``, a severity from its kind (:func:`fallback_severity`) and the recomputed
value as its correction; the audit counts them, and a test requires none in the shipped registry.

The correction may use ``{value}`` (the recomputed headline value) and ``{interval}`` (its 95 %
interval), filled in by :func:`classify`.

Example
-------
>>> cause_of("sm6.kink.g_left").id
'd4-kink'
>>> cause_of("sm6.kink.g_left").severity
'value'
>>> cause_of("no.such.claim") is None
True
"""

from __future__ import annotations

import dataclasses
from typing import Optional

from verify.model import Claim, Outcome
from verify.text import short

__all__ = ["SEVERITIES", "Cause", "CAUSES", "UNCLASSIFIED", "cause_of", "severity_of", "fallback_severity", "classify"]

from verify.causes import CAUSES, SEVERITIES, UNCLASSIFIED, Cause



def cause_of(claim_id: str) -> Optional[Cause]:
    """The cause that explains ``claim_id`` (the first in :data:`CAUSES`), or None."""
    for c in CAUSES:
        if c.explains(claim_id):
            return c
    return None


def fallback_severity(claim: Claim) -> str:
    """Severity of a discrepancy no cause explains: a printed number -> value; a proofs_checks step
    (``checks.*``) -> proof; anything else the paper states -> statement."""
    if claim.rule == "value" or claim.printed is not None:
        return "value"
    if claim.id.startswith("checks."):
        return "proof"
    return "statement"


def severity_of(claim_id: str) -> Optional[str]:
    c = cause_of(claim_id)
    return None if c is None else c.severity_for(claim_id)


def classify(o: Outcome) -> Outcome:
    """``o`` with severity, correction and cause set when it is a discrepancy (unchanged otherwise)."""
    if o.verdict != "discrepancy":
        return o
    rec = o.recomputed
    value = short(rec.value, 4) if rec is not None else "?"
    interval = (f"[{short(rec.interval[0], 4)}, {short(rec.interval[1], 4)}]" if rec is not None and rec.interval is not None else "-")
    c = cause_of(o.claim.id)
    if c is None:
        return dataclasses.replace(o, severity=fallback_severity(o.claim), cause=UNCLASSIFIED,
                                   correction=f"Not classified yet: the suite recomputes {value} (see the evidence).")
    text = c.correction_for(o.claim.id).format(value=value, interval=interval)
    return dataclasses.replace(o, severity=c.severity_for(o.claim.id), correction=text, cause=c.id)
