"""Channel specifications: the SPEC strings of ``verify channel`` and files of observed gains.

SPEC forms (:func:`parse_spec`): ``beta:2,5@0.3,1.8``; ``truncnorm:1.2,0.4@0.5,2`` (mu, sigma @ lo, hi);
``triangular:0.4,0.7,1.9`` (lo, apex, hi); ``uniform:0.5,1.5`` or ``uniform@0.5,1.5``; a paper name
``D1``..``D4``, ``SM5``; ``module:function`` (returns a numerics.Density, or is a vectorized pdf, then
``--support lo,hi`` is required).  :func:`load_gains` reads ``--gains-file PATH`` (one gain per line,
or a CSV column).  Parameters are kept as typed (exact decimals for the Arb enclosures).

Example
-------
>>> parse_spec("beta:2,5@0.3,1.8").params
('2', '5')
>>> parse_spec("triangular:0.4,0.7,1.9").support
('0.4', '1.9')
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

import numpy as np

__all__ = ["SpecError", "ChannelSpec", "FAMILIES", "MIN_GAINS", "GENERIC_FORMS", "parse_spec", "parse_support", "load_gains"]

#: fewest observed gains accepted from --gains-file (the KDE and its bandwidth need a sample)
MIN_GAINS = 20

FAMILIES: dict[str, tuple[int, bool, str, str]] = {
    # name: (number of parameters, takes @LO,HI, form, example)
    "beta": (2, True, "beta:A,B@LO,HI", "beta:2,5@0.3,1.8"),
    "truncnorm": (2, True, "truncnorm:MU,SIGMA@LO,HI", "truncnorm:1.2,0.4@0.5,2"),
    "triangular": (3, False, "triangular:LO,APEX,HI", "triangular:0.4,0.7,1.9"),
    "uniform": (2, False, "uniform:LO,HI or uniform@LO,HI", "uniform:0.5,1.5"),
}
_PAPER = ("D1", "D2", "D3", "D4", "SM5")
GENERIC_FORMS = ("expected FAMILY:PARAMS@LO,HI such as beta:2,5@0.3,1.8 (families: beta, truncnorm, triangular, uniform), "
            "a paper density D1..D4/SM5, or MODULE:FUNCTION")


class SpecError(ValueError):
    """A bad channel specification; ``str(exc)`` is the one-line message printed by the CLI."""

@dataclass(frozen=True)
class ChannelSpec:
    """A parsed SPEC: ``kind`` in {"family", "paper", "callable", "gains"}; ``params``/``support`` are the
    text as typed (exact decimals for Arb); ``target`` = module:function or the gains path."""

    text: str
    kind: str
    family: Optional[str] = None
    params: tuple[str, ...] = ()
    support: Optional[tuple[str, str]] = None
    target: Optional[str] = None


def _numbers(text: str, spec: str, what: str) -> tuple[str, ...]:
    parts = tuple(p.strip() for p in text.split(",")) if text.strip() else ()
    for p in parts:
        try:
            v = float(p)
        except ValueError:
            raise SpecError(f"expected numbers for {what}, got {p!r} in {spec!r}") from None
        if not math.isfinite(v):
            raise SpecError(f"expected finite numbers for {what}, got {p!r} in {spec!r}")
    return parts


def parse_support(text: str, what: str = "--support") -> tuple[str, str]:
    """'LO,HI' -> ('LO', 'HI') (two finite numbers)."""
    parts = _numbers(text, text, what)
    if len(parts) != 2:
        raise SpecError(f"expected {what} LO,HI such as 0.5,1.5, got {text!r}")
    return parts[0], parts[1]


def parse_spec(spec: str) -> ChannelSpec:
    """Parse a channel SPEC (module docstring) into a :class:`ChannelSpec`; SpecError on a bad one.

    >>> parse_spec("uniform@0.5,1.5").support
    ('0.5', '1.5')
    >>> parse_spec("D2").kind
    'paper'
    """
    s = spec.strip()
    if not s:
        raise SpecError(f"{GENERIC_FORMS}, got an empty SPEC")
    if s.upper() in _PAPER:
        return ChannelSpec(s, "paper", family=s.upper())
    head = s.split(":", 1)[0].split("@", 1)[0].strip().lower()
    if head in ("truncated_normal", "normal"):
        head = "truncnorm"
    if head in FAMILIES:
        n, at, form, example = FAMILIES[head]
        rest = s[len(s.split(":", 1)[0].split("@", 1)[0]):]
        bad = f"expected {form} such as {example}, got {spec!r}"
        if head == "uniform":
            if rest.startswith(":") and "@" not in rest:
                sup = _numbers(rest[1:], spec, "LO,HI")
            elif rest.startswith("@"):
                sup = _numbers(rest[1:], spec, "LO,HI")
            else:
                raise SpecError(bad)
            if len(sup) != 2:
                raise SpecError(bad)
            return ChannelSpec(s, "family", family="uniform", support=(sup[0], sup[1]))
        if not rest.startswith(":"):
            raise SpecError(bad)
        body = rest[1:]
        if at:
            if body.count("@") != 1:
                raise SpecError(bad)
            ptxt, stxt = body.split("@")
            params, sup = _numbers(ptxt, spec, "the parameters"), _numbers(stxt, spec, "LO,HI")
            if len(params) != n or len(sup) != 2:
                raise SpecError(bad)
            return ChannelSpec(s, "family", family=head, params=params, support=(sup[0], sup[1]))
        if "@" in body:
            raise SpecError(bad)
        params = _numbers(body, spec, "LO,APEX,HI")
        if len(params) != n:
            raise SpecError(bad)
        return ChannelSpec(s, "family", family=head, params=(params[1],), support=(params[0], params[2]))
    if ":" in s:
        mod, fn = (p.strip() for p in s.split(":", 1))
        ident = all(part.isidentifier() for part in mod.split(".")) and all(part.isidentifier() for part in fn.split("."))
        if not (mod and fn and ident):
            raise SpecError(f"{GENERIC_FORMS}, got {spec!r}")
        return ChannelSpec(s, "callable", target=f"{mod}:{fn}")
    raise SpecError(f"{GENERIC_FORMS}, got {spec!r}")


def load_gains(path: str | Path, column: Optional[str] = None) -> np.ndarray:
    """Observed gains from a text file: one number per line, or a CSV column (``column`` = header name
    or 0-based index).  Blank lines and lines starting with '#' are skipped.  SpecError when the file
    is unreadable, a value is not a positive finite number, or fewer than MIN_GAINS values remain."""
    p = Path(path)
    try:
        lines = p.read_text().splitlines()
    except OSError as exc:
        raise SpecError(f"cannot read --gains-file {str(p)!r}: {exc.strerror or exc}") from None
    rows = [(i + 1, ln.strip()) for i, ln in enumerate(lines) if ln.strip() and not ln.strip().startswith("#")]
    if not rows:
        raise SpecError(f"--gains-file {str(p)!r} has no data lines (expected one gain per line)")
    vals: list[tuple[int, str]] = []
    if column is None:
        for lineno, ln in rows:
            cells = next(csv.reader([ln]))
            if len(cells) != 1 or len(ln.split()) != 1:
                raise SpecError(f"--gains-file {str(p)!r} line {lineno} has several columns ({ln!r}); pass --column NAME|INDEX")
            vals.append((lineno, cells[0]))
    else:
        table = [(lineno, [c.strip() for c in next(csv.reader([ln]))]) for lineno, ln in rows]
        header = table[0][1]
        first_numeric = all(_is_number(c) for c in header)
        if column.strip().lstrip("-").isdigit():
            idx = int(column)
            if idx < 0:
                raise SpecError(f"expected --column a header name or a 0-based index >= 0, got {column!r}")
        else:
            if first_numeric or column not in header:
                raise SpecError(f"--column {column!r} is not a header of {str(p)!r} (header: {','.join(header) if not first_numeric else 'none'})")
            idx = header.index(column)
        body = table if first_numeric else table[1:]
        for lineno, cells in body:
            if idx >= len(cells):
                raise SpecError(f"--gains-file {str(p)!r} line {lineno} has {len(cells)} columns, no column index {idx}")
            vals.append((lineno, cells[idx]))
    out = np.empty(len(vals))
    for j, (lineno, v) in enumerate(vals):
        if not _is_number(v) or not math.isfinite(float(v)) or float(v) <= 0.0:
            raise SpecError(f"--gains-file {str(p)!r} line {lineno}: expected a positive finite gain, got {v!r}")
        out[j] = float(v)
    if out.size < MIN_GAINS:
        raise SpecError(f"--gains-file {str(p)!r} has {out.size} gains; expected at least {MIN_GAINS}")
    if not np.ptp(out) > 0:
        raise SpecError(f"--gains-file {str(p)!r}: all {out.size} gains equal {float(out[0])!r}; expected a non-degenerate sample")
    return out


def _is_number(x: str) -> bool:
    try:
        float(x)
        return True
    except ValueError:
        return False
