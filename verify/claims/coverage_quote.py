r"""Quotes for the coverage claims: the paper's words, and the printed value read from them.

Every claim of the ``coverage_*`` modules carries ``quote=`` (a verbatim, whitespace-normalized
substring of the paper's LaTeX source, unique in it) and ``quote_pick=``.  A claim whose paper value
is a number takes it from its quote through :func:`printed_token`, so no printed number is typed
twice.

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
>>> normalize("a  \n b")
'a b'
"""

from __future__ import annotations

import functools
import re
from fractions import Fraction
from pathlib import Path
from typing import Any

from verify.model import Claim

__all__ = ["PAPER_PATH", "normalize", "paper_text", "number_tokens", "printed_token", "occurrences", "claim"]

#: the paper's LaTeX source (main text and supplement), the specification
PAPER_PATH = Path("/work/shared/paper/000_e1962966d6c7504e.txt")

_TOKEN = re.compile(
    r"(?P<m>[-\u2212]?\d+(?:\.\d+)?(?:/\d+)?)"
    r"(?:\s*(?:\\[!,])?\s*\\(?:cdot|times)\s*(?:\\[!,])?\s*10\^\{?(?P<e>[-\u2212]?\d+)\}?)?"
)


def normalize(text: str) -> str:
    """Collapse every run of whitespace to one space and strip the ends."""
    return " ".join(text.split())


@functools.lru_cache(maxsize=1)
def paper_text() -> str:
    """The whitespace-normalized paper source (read once)."""
    return normalize(PAPER_PATH.read_text(encoding="utf-8"))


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
    """How many times the normalized ``quote`` occurs in the normalized paper."""
    q, t = normalize(quote), paper_text()
    n, i = 0, t.find(q)
    while i >= 0:
        n += 1
        i = t.find(q, i + 1)
    return n


def claim(*, quote: str, pick: int = 0, value_from_quote: bool = False, **fields: Any) -> Claim:
    """A :class:`~verify.model.Claim` with ``quote``/``quote_pick``; with ``value_from_quote`` its
    ``paper_value`` and ``printed`` are the ``pick``-th number token of the quote (never typed twice).

    >>> c = claim(id="x", ref="r", statement="s", kind="rate", section="sec6", quote="slope $-0.79$",
    ...           value_from_quote=True, recompute=lambda ctx: None)
    >>> (c.paper_value, c.printed, c.quote_pick)
    (-0.79, '-0.79', 0)
    """
    q = normalize(quote)
    if value_from_quote:
        val, lit = printed_token(q, pick)
        fields["paper_value"] = val
        if fields.get("rule", fields.get("kind")) in ("value", "value.approx", "value.monte_carlo") or fields.get("kind") == "rate":
            fields.setdefault("printed", lit)
    return Claim(quote=q, quote_pick=pick, **fields)
