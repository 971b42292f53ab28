"""The paper's source text and the quotes that anchor claims in it.

The LaTeX source (supplement included) ships with the package (``verify/data/paper.tex``);
:func:`load_paper` reads it, or another version of it (``verify --paper PATH``).  Texts are compared
whitespace-normalized (:func:`normalize`: every run of whitespace is one space).

**Number tokens.**  A claim's printed value is the ``pick``-th number token of its quote
(:func:`number_tokens`, 0 = the first).  A token is, in LaTeX source:

* a decimal ``d+[.d+]`` with an optional sign attached (``-``, ``+`` or U+2212 directly before it,
  when that sign does not follow a letter, a digit, ``}``, ``)`` or another ``-``): ``-0.928``,
  ``$-0.835$``, ``12.96``, ``31.30`` (the printed digits are kept);
* a decimal times a power of ten, ``1.1\\!\\times\\!10^5``, ``4.3\\!\\cdot\\!10^{2}``,
  ``2.6 \\cdot 10^{-14}`` (LaTeX spacing ``\\!``, ``\\,``, ``\\;``, ``~`` and spaces around the
  operator allowed), printed as ``1.1e5``, ``4.3e2``, ``2.6e-14``; a bare power ``10^{-3}`` is ``1e-3``;
* followed by ``\\%`` a percentage: ``0.2\\%`` is printed ``0.2%`` with value 0.002.

Digits directly after a letter, a digit or a ``.`` are part of a name (``D1``, ``SM6``), subscripts
are indices (``\\mu_0``, ``H_4``, ``n_{1}`` hold no token), and the arguments of ``\\ref``, ``\\cref``, ``\\eqref``, ``\\label``, ``\\cite`` and friends are never
tokens.  Exponents are tokens (``C^2`` holds the token 2, ``\\varepsilon^{-1}`` the token -1).

**Finding a quote.**  :func:`find_quote` looks the quote up with its number tokens as wildcards
(any number token in their place), the text between them verbatim, so a revised number is read as
the new number; the quote must match exactly once.

Example
-------
>>> [t.printed for t in number_tokens(r"are $\\{-0.835, -0.928\\}$, $1.1\\!\\times\\!10^5$ (D1), 0.2\\%")]
['-0.835', '-0.928', '1.1e5', '0.2%']
>>> printed_from_quote(r"$\\mu_0 = 6.96$, $L_0 = 31.30$", 1)
('31.30', 31.3)
>>> p = Paper("demo", "We find $K^* = -0.930$ for D3. It holds.")
>>> find_quote(r"We find $K^* = -0.928$ for D3.", p).printed(0)
'-0.930'
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Optional

__all__ = ["Paper", "Token", "QuoteMatch", "SHIPPED", "load_paper", "shipped_paper", "normalize", "number_tokens",
           "printed_from_quote", "find_quote", "count_quote", "closest_passage"]

#: the shipped source, package data of :mod:`verify`
SHIPPED = "data/paper.tex"

_WS = re.compile(r"\s+")
_SP = r"(?:\s|\\[!,;: ]|~)*"
_MANT = r"\d+(?:\.\d+)?"
_POW = r"10\^(?:\{\s*(?P<e1>[-+\u2212]?\d+)\s*\}|(?P<e2>\d))"
_NUMBER = re.compile(
    r"(?:(?<![A-Za-z0-9}).\-])(?P<sign>[-+\u2212]))?(?<![A-Za-z0-9._])(?<!_\{)"
    rf"(?:(?P<m>{_MANT}){_SP}\\(?:times|cdot){_SP}{_POW}|(?P<p>{_POW.replace('e1', 'f1').replace('e2', 'f2')})|(?P<d>{_MANT}))"
    r"(?P<pct>\\%)?")
#: a wildcard that matches one number token in the text (used in place of each token of a quote)
_WILD = (r"(?:[-+\u2212])?(?:" + rf"{_MANT}{_SP}\\(?:times|cdot){_SP}10\^(?:\{{\s*[-+\u2212]?\d+\s*\}}|\d)"
         + r"|10\^(?:\{\s*[-+\u2212]?\d+\s*\}|\d)|" + _MANT + r")(?:\\%)?")
_MASK = re.compile(r"\\(?:c?ref|Cref|eqref|label|cite[tp]?|email|url|begin|end|includegraphics|documentclass|usepackage)\*?"
                   r"(?:\[[^\]]*\])?\{[^}]*\}")


@dataclass(frozen=True)
class Token:
    """One number token: its span in the searched string, the printed form and the value."""

    start: int
    end: int
    printed: str
    value: float


@dataclass(frozen=True)
class Paper:
    """A version of the paper's source: where it came from and its whitespace-normalized text."""

    source: str
    text: str

    def __post_init__(self) -> None:
        object.__setattr__(self, "text", normalize(self.text))


def normalize(s: str) -> str:
    """Every run of whitespace as one space, ends stripped.

    >>> normalize("a  b\\n\\tc ")
    'a b c'
    """
    return _WS.sub(" ", s).strip()


def _masked(s: str) -> list[tuple[int, int]]:
    return [(m.start(), m.end()) for m in _MASK.finditer(s)]


def number_tokens(s: str) -> list[Token]:
    """The number tokens of ``s`` in order (grammar in the module docstring)."""
    masks = _masked(s)
    out = []
    for m in _NUMBER.finditer(s):
        if any(a <= m.start() < b for a, b in masks):
            continue
        sign = "-" if m.group("sign") in ("-", "\u2212") else ("+" if m.group("sign") == "+" else "")
        if m.group("d") is not None:
            body, exp = m.group("d"), None
        elif m.group("m") is not None:
            body, exp = m.group("m"), m.group("e1") or m.group("e2")
        else:
            body, exp = "1", m.group("f1") or m.group("f2")
        printed = sign + body + ("" if exp is None else "e" + str(int(exp.replace("\u2212", "-"))))
        num = printed.lstrip("+")
        if m.group("pct"):
            value = float(num + "e-2") if "e" not in num else float(num) / 100
            printed += "%"
        else:
            value = float(num)
        out.append(Token(m.start(), m.end(), printed, value))
    return out


def printed_from_quote(quote: str, pick: int) -> tuple[str, float]:
    """(printed form, value) of the ``pick``-th number token of ``quote``; IndexError names the count."""
    toks = number_tokens(normalize(quote))
    if not 0 <= pick < len(toks):
        raise IndexError(f"quote_pick {pick} out of range: the quote holds {len(toks)} number token(s): {quote[:80]!r}")
    return toks[pick].printed, toks[pick].value


@dataclass(frozen=True)
class QuoteMatch:
    """Where a quote sits in a paper: the span and the matched text (numbers as the paper prints them)."""

    start: int
    end: int
    text: str

    def tokens(self) -> list[Token]:
        return number_tokens(self.text)

    def printed(self, pick: int) -> str:
        return printed_from_quote(self.text, pick)[0]


@lru_cache(maxsize=2048)
def _pattern(quote: str) -> re.Pattern[str]:
    q = normalize(quote)
    parts, last = [], 0
    for t in number_tokens(q):
        parts.append(re.escape(q[last:t.start]))
        parts.append(_WILD)
        last = t.end
    parts.append(re.escape(q[last:]))
    return re.compile("".join(parts))


def _matches(quote: str, paper: Paper, limit: int = 2) -> list[QuoteMatch]:
    out = []
    for m in _pattern(quote).finditer(paper.text):
        out.append(QuoteMatch(m.start(), m.end(), m.group(0)))
        if len(out) >= limit:
            break
    return out


def count_quote(quote: str, paper: Paper) -> int:
    """How often ``quote`` (numbers as wildcards) occurs in ``paper`` (counted up to 2)."""
    return len(_matches(quote, paper))


def find_quote(quote: str, paper: Paper) -> Optional[QuoteMatch]:
    """The unique occurrence of ``quote`` in ``paper`` (its number tokens as wildcards), else None."""
    ms = _matches(quote, paper)
    return ms[0] if len(ms) == 1 else None


_WORD = re.compile(r"[A-Za-z]{4,}")


def closest_passage(quote: str, paper: Paper, max_windows: int = 40) -> tuple[str, float]:
    """The passage of ``paper`` most similar to ``quote`` and its difflib ratio in [0, 1].

    Fast: only windows around the occurrences of the quote's rarest words are compared.

    >>> closest_passage("the margin tau = 0.422 and", Paper("x", "one two. the margin tau = 0.5 and more"))[0]
    'the margin tau = 0.5 and'
    """
    q = normalize(quote)
    text = paper.text
    words = sorted(set(_WORD.findall(q)), key=lambda w: text.count(w))
    starts: list[int] = []
    for w in words:
        if text.count(w) == 0:
            continue
        off = q.find(w)
        starts += [max(0, m.start() - off) for m in re.finditer(re.escape(w), text)][:max_windows]
        if len(starts) >= max_windows:
            break
    if not starts:
        return "", 0.0
    best, best_r = "", -1.0
    n = len(q)
    for s in sorted(set(starts))[:max_windows * 2]:
        for a in (max(0, s - n // 4), s):
            win = text[a:a + n + n // 4]
            sm = difflib.SequenceMatcher(None, q, win, autojunk=False)
            blocks = sm.get_matching_blocks()
            lo = a + (blocks[0].b if blocks and blocks[0].size else 0)
            last = [b for b in blocks if b.size]
            hi = a + (last[-1].b + last[-1].size if last else len(win))
            while lo > 0 and text[lo - 1].isalnum():  # whole words
                lo -= 1
            while hi < len(text) and text[hi].isalnum():
                hi += 1
            cand = text[lo:hi]
            r = difflib.SequenceMatcher(None, q, cand, autojunk=False).ratio()
            if r > best_r:
                best, best_r = cand, r
    return best, round(best_r, 3)


def load_paper(path: Optional[str | Path] = None) -> Paper:
    """The shipped paper (``path`` None) or the source at ``path``; ValueError (one line) when the
    file does not exist, is a directory, or is not UTF-8 text."""
    if path is None:
        return shipped_paper()
    p = Path(path)
    if not p.exists():
        raise ValueError(f"--paper {str(path)!r}: no such file")
    if not p.is_file():
        raise ValueError(f"--paper {str(path)!r}: not a file")
    try:
        raw = p.read_bytes()
        text = raw.decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"--paper {str(path)!r}: not a UTF-8 text file ({type(exc).__name__})") from None
    if "\x00" in text or not text.strip():
        raise ValueError(f"--paper {str(path)!r}: not a text file (empty or binary)")
    return Paper(str(path), text)


@lru_cache(maxsize=1)
def shipped_paper() -> Paper:
    """The paper source shipped with the package (``verify/data/paper.tex``)."""
    return Paper("verify/" + SHIPPED, resources.files("verify").joinpath(SHIPPED).read_text(encoding="utf-8"))
