r"""Quotes for the coverage claims: the paper's words, and the printed value read from them.

Every claim of the ``coverage_*`` modules carries ``quote=`` (a verbatim, whitespace-normalized
substring of the paper's LaTeX source, unique in it) and ``quote_pick=``.  A claim whose paper value
is a number printed in its quote is built with ``printed=FROM_QUOTE`` (or ``paper_value=FROM_QUOTE``
for a bound), so :mod:`verify.anchors` reads it from the audited paper (``verify --paper``) with the
grammar of :mod:`verify.paper`; :func:`claim` finds that token from the value this module's grammar
(below) reads at ``pick``.  A value the paper's grammar does not hold as one token (an exponent
written as a formula, ``(\log n_1/n_1)^{2/5}``) is derived here from the quote and kept.

Number grammar (what a "number token" of a quote is)
----------------------------------------------------
A token is an optional sign (``-`` or the Unicode minus), digits, an optional decimal part and an
optional ``/digits`` denominator: ``-0.80``, ``1.3``, ``-1/2``, ``2``.  A mantissa followed by
``\cdot 10^{k}`` or ``\times 10^{k}`` (LaTeX spacing commands ``\!`` and ``\,`` allowed) is one token
(``2.6 \cdot 10^{-14}`` -> ``2.6e-14``).  Digits inside a LaTeX command name or label (``\cref{...}``,
``eq:...``) are still tokens: choose ``quote_pick`` by counting them (0 = the first).  A percentage
``1\%`` is the token ``1`` (the claim says what unit it is in).

Example
-------
>>> number_tokens(r"slope $-0.79$, matching $-0.80$ to within $1\%$")
['-0.79', '-0.80', '1']
>>> printed_token(r"reaching residual $2.6 \cdot 10^{-14}$ by", 0)
(2.6e-14, '2.6e-14')
>>> printed_token(r"$O_p(n_1^{-1/2})$", 1)
(-0.5, '-0.5')
"""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Any, Optional

from verify.model import FROM_QUOTE, Claim
from verify.paper import count_quote, normalize, shipped_paper
from verify.paper import number_tokens as paper_number_tokens

__all__ = ["normalize", "number_tokens", "printed_token", "occurrences", "claim"]

_TOKEN = re.compile(
    r"(?P<m>[-\u2212]?\d+(?:\.\d+)?(?:/\d+)?)"
    r"(?:\s*(?:\\[!,])?\s*\\(?:cdot|times)\s*(?:\\[!,])?\s*10\^\{?(?P<e>[-\u2212]?\d+)\}?)?"
)


def number_tokens(quote: str) -> list[str]:
    """The number tokens of ``quote`` in order, as decimal literals (see the module grammar)."""
    out = []
    for m in _TOKEN.finditer(quote):
        mant = m.group("m").replace("\u2212", "-")
        if m.group("e") is not None:
            mant = f"{mant}e{int(m.group('e').replace(chr(0x2212), '-'))}"
        out.append(mant)
    return out


def printed_token(quote: str, pick: int) -> tuple[float, str]:
    """(value, printed literal) of the ``pick``-th number token of ``quote``; a fraction ``p/q`` is
    returned as its decimal value and literal (``-1/2`` -> ``-0.5``)."""
    toks = number_tokens(quote)
    if not 0 <= pick < len(toks):
        raise ValueError(f"quote_pick must be in [0, {len(toks) - 1}] for the quote {quote!r}; got {pick!r}")
    tok = toks[pick]
    if "/" in tok:
        f = Fraction(tok)
        return float(f), repr(float(f))
    return float(tok), tok


def occurrences(quote: str) -> int:
    """How many times ``quote`` occurs in the shipped paper (its numbers as wildcards, :func:`verify.paper.count_quote`)."""
    return count_quote(quote, shipped_paper())


def _paper_pick(quote: str, value: float) -> Optional[int]:
    """The index of the token of :func:`verify.paper.number_tokens` that reads ``value``, if one does."""
    for i, t in enumerate(paper_number_tokens(quote)):
        if t.value == value:
            return i
    return None


_PRINTED_RULES = ("value", "value.approx", "value.monte_carlo")


def claim(*, quote: str, pick: int = 0, value_from_quote: bool = False, **fields: Any) -> Claim:
    """A :class:`~verify.model.Claim` with ``quote``/``quote_pick``; with ``value_from_quote`` its
    paper value is the ``pick``-th number token of the quote (never typed twice): read from the audited
    paper (``FROM_QUOTE``) when the paper's grammar holds it as one token, else derived here.

    >>> c = claim(id="x", ref="r", statement="s", kind="rate", section="sec6", quote="slope $-0.79$",
    ...           value_from_quote=True, recompute=lambda ctx: None)
    >>> (c.printed is FROM_QUOTE, c.quote_pick)
    (True, 0)
    """
    q = normalize(quote)
    if value_from_quote:
        val, lit = printed_token(q, pick)
        printed_rule = fields.get("rule", fields.get("kind")) in _PRINTED_RULES or fields.get("kind") == "rate"
        qp = _paper_pick(q, val)
        if qp is not None:
            pick = qp
            if printed_rule:
                fields["printed"] = FROM_QUOTE
            else:
                fields["paper_value"] = FROM_QUOTE
        else:
            fields["paper_value"] = val
            if printed_rule:
                fields.setdefault("printed", lit)
    return Claim(quote=q, quote_pick=pick, **fields)
