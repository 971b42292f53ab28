r"""``verify channel SPEC``: the paper's objects and algorithm parameters for any actuation channel.

Given a gain density rho on [b_min, b_max] (section 2.1), report

* which of the standing assumptions hold (:meth:`numerics.Density.assumptions`; A3 = H(K*) > 0);
* K* (eq. pv_foc), J* and the Hadamard Hessian H(K*) (eq. hess_Kstar) from :func:`numerics.k_star`,
  with a certified Arb enclosure (:func:`proofs_checks.arb_enclosures.enclosures_for`) when rho is
  analytic on its pieces with exact rational parameters (uniform, integer-shape Beta, triangular,
  truncated normal, D1-D4, SM5);
* a recommended basin N_delta = [K* - delta, K* + delta] (rule :data:`DELTA_RULE`) and its local
  constants mu0, L0, tau, C_b, sigma_star^2 (:func:`numerics.local_constants`, sections 3.3, 4.2, 5.2);
* the parameters of Algorithm 1 (alg:density-known-pg, section 5.2) and Algorithm 2
  (alg:density-unknown-pg, section 5.3) for a target ``--eta``;
* with ``--learn``: Algorithm 1, Algorithm 2 and plug-and-solve (prop:plug-and-solve-rate, section
  5.5) run on samples from the channel, and the guarantee ratio E[J(K_hat) - J*]/eta with its 95%
  interval (BCa bootstrap over the independent runs).

SPEC forms (:func:`parse_spec`): ``beta:2,5@0.3,1.8``; ``truncnorm:1.2,0.4@0.5,2`` (mu, sigma @ lo, hi);
``triangular:0.4,0.7,1.9`` (lo, apex, hi); ``uniform:0.5,1.5`` or ``uniform@0.5,1.5``; a paper name
``D1``..``D4``, ``SM5``; ``module:function`` (returns a numerics.Density, or is a vectorized pdf, then
``--support lo,hi`` is required); or ``--gains-file PATH`` (observed gains: the KDE of section 4.3 with
s = 2 and Algorithm 2's bandwidth stands in for rho; ``--learn`` then resamples the data).

Exit status: 0 success, 2 bad input (a one-line message, no traceback) or an internal failure.

Example
-------
>>> from verify.channel import parse_spec
>>> parse_spec("beta:2,5@0.3,1.8").params
('2', '5')
"""

from __future__ import annotations

import argparse
import csv
import importlib
import inspect
import json
import math
import os
import sys
import time
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Sequence

import numpy as np

__all__ = [
    "SpecError",
    "ChannelSpec",
    "Channel",
    "DeltaChoice",
    "ChannelReport",
    "DELTA_RULE",
    "DELTA_GRID_FRACTIONS",
    "MU0_FRACTION",
    "TAU_FRACTION",
    "DEFAULT_ETA",
    "FAMILIES",
    "parse_spec",
    "load_gains",
    "build_channel",
    "recommend_delta",
    "analyze",
    "learn",
    "to_json_dict",
    "summary_text",
    "write_json",
    "write_markdown",
    "build_parser",
    "main",
]

#: delta grid, as fractions j/20 of d_max = distance from K* to the nearer end of (-1/b_min, -1/b_max)
DELTA_GRID_FRACTIONS = tuple(j / 20 for j in range(1, 20))
#: rule (i): the PL constant on N_delta keeps at least half the curvature at K*
MU0_FRACTION = 0.5
#: rule (ii): the poles of N_delta stay at least a quarter of the K* pole margin from the support edges
TAU_FRACTION = 0.25
DELTA_RULE = (
    "largest delta = j d_max/20 (j = 1..19, d_max = distance from K* to the nearer end of (-1/b_min, -1/b_max)) with "
    "(i) mu0(delta) >= H(K*)/2, (ii) tau over N_delta >= 0.25 tau(K*) and (iii) L0(delta) finite "
    "(no pole of N_delta on a kink of rho)"
)
DEFAULT_ETA = 1e-2
#: fewest observed gains accepted from --gains-file (the KDE and its bandwidth need a sample)
MIN_GAINS = 20
#: smoothness exponent / kernel order used for a KDE channel and for Algorithm 2 (s = 2, the paper's D2 setting)
KDE_S = 2
#: K-grid points over N_delta for the sup of Var[psi~] (as numerics.plugin.guarantee_ratios)
VARIANCE_GRID = 33
#: default per-run sample cap for --learn (each of Algorithm 1 and 2)
DEFAULT_MAX_SAMPLES = 10**7
#: the normalisation of a KDE channel on its support is computed on this many Gauss-Legendre cells
_NORM_CELLS = 20000
#: from_callable's normalisation check for the KDE channel: the binned KDE is accurate to 1e-6 (numerics.kde)
_KDE_NORM_TOL = 1e-6

FAMILIES: dict[str, tuple[int, bool, str, str]] = {
    # name: (number of parameters, takes @LO,HI, form, example)
    "beta": (2, True, "beta:A,B@LO,HI", "beta:2,5@0.3,1.8"),
    "truncnorm": (2, True, "truncnorm:MU,SIGMA@LO,HI", "truncnorm:1.2,0.4@0.5,2"),
    "triangular": (3, False, "triangular:LO,APEX,HI", "triangular:0.4,0.7,1.9"),
    "uniform": (2, False, "uniform:LO,HI or uniform@LO,HI", "uniform:0.5,1.5"),
}
_PAPER = ("D1", "D2", "D3", "D4", "SM5")
_GENERIC = ("expected FAMILY:PARAMS@LO,HI such as beta:2,5@0.3,1.8 (families: beta, truncnorm, triangular, uniform), "
            "a paper density D1..D4/SM5, or MODULE:FUNCTION")


class SpecError(ValueError):
    """A bad channel specification; ``str(exc)`` is the one-line message printed by the CLI."""


# =============================================================================
# specification
# =============================================================================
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
        raise SpecError(f"{_GENERIC}, got an empty SPEC")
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
            raise SpecError(f"{_GENERIC}, got {spec!r}")
        return ChannelSpec(s, "callable", target=f"{mod}:{fn}")
    raise SpecError(f"{_GENERIC}, got {spec!r}")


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
        raise SpecError(f"--gains-file {str(p)!r}: all {out.size} gains equal {out[0]!r}; expected a non-degenerate sample")
    return out


def _is_number(x: str) -> bool:
    try:
        float(x)
        return True
    except ValueError:
        return False


# =============================================================================
# the channel: a numerics.Density and (when exact) an Arb density
# =============================================================================
@dataclass(frozen=True, eq=False)
class Channel:
    """``density``: the numerics.Density everything is computed from; ``arb``: its exact Arb twin or
    None with ``arb_reason``; ``source``: how it was built; ``notes``: lines to show prominently;
    ``gains``: the observed sample (gains-file channels) and ``kde``: facts about the KDE."""

    spec: ChannelSpec
    density: Any
    arb: Any
    arb_reason: str
    source: str
    notes: tuple[str, ...] = ()
    gains: Optional[np.ndarray] = field(default=None, repr=False)
    kde: Optional[dict] = None


def _arb_family(family: str, params: Sequence[str], lo: str, hi: str, name: str) -> tuple[Any, str]:
    from proofs_checks import arb_enclosures as ae

    try:
        if family == "uniform":
            return ae.uniform_arb(lo, hi, name=name), ""
        if family == "triangular":
            return ae.triangular_arb(lo, params[0], hi, name=name), ""
        if family == "truncnorm":
            return ae.truncnorm_arb(params[0], params[1], lo, hi, name=name), ""
        if family == "beta":
            return ae.beta_arb(params[0], params[1], lo, hi, name=name), ""
    except ValueError as exc:
        return None, f"no certified enclosure (not analytic / not representable): {exc}"
    return None, f"no certified enclosure (not analytic / not representable): family {family!r}"


def _decimal(x: float) -> str:
    return repr(float(x))  # the shortest decimal that round-trips: the number as written in code


def _arb_from_density(d: Any) -> tuple[Any, str]:
    fam = getattr(d, "family", "callable")
    if fam == "uniform":
        return _arb_family("uniform", (), _decimal(d.lo), _decimal(d.hi), d.name)
    if fam == "triangular":
        return _arb_family("triangular", (_decimal(d.params[0]),), _decimal(d.lo), _decimal(d.hi), d.name)
    if fam in ("beta", "truncnorm"):
        return _arb_family(fam, tuple(_decimal(p) for p in d.params), _decimal(d.lo), _decimal(d.hi), d.name)
    return None, "no certified enclosure (not analytic / not representable): a Python callable pdf"


def _value_error(spec: str, exc: Exception) -> SpecError:
    msg = " ".join(str(exc).split())
    return SpecError(f"invalid channel {spec!r}: {msg}")


def _import_target(target: str) -> Any:
    mod_name, fn_name = target.split(":", 1)
    added = False
    if os.getcwd() not in sys.path and "" not in sys.path:
        sys.path.insert(0, os.getcwd())  # MODULE:FUNCTION is looked up from the working directory too
        added = True
    try:
        mod = importlib.import_module(mod_name)
    except ImportError as exc:
        raise SpecError(f"cannot import module {mod_name!r} for {target!r} ({exc}); {_GENERIC}") from None
    except Exception as exc:  # the user's module failed while importing
        raise SpecError(f"importing module {mod_name!r} for {target!r} raised {type(exc).__name__}: {exc}") from None
    finally:
        if added:
            sys.path.remove(os.getcwd())
    obj: Any = mod
    for part in fn_name.split("."):
        if not hasattr(obj, part):
            raise SpecError(f"module {mod_name!r} has no attribute {fn_name!r} (expected MODULE:FUNCTION)")
        obj = getattr(obj, part)
    if not callable(obj):
        raise SpecError(f"{target!r} is not callable (expected a function returning a numerics.Density, or a pdf)")
    return obj


def _needs_args(fn: Any) -> bool:
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):
        return True
    return any(p.default is inspect.Parameter.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
               for p in sig.parameters.values())


def _kde_channel(spec: ChannelSpec, x: np.ndarray, support: Optional[tuple[float, float]], path: str) -> Channel:
    import numerics
    from numerics.kde import algorithm2_bandwidth, kde

    if support is not None and (x.min() < support[0] or x.max() > support[1]):
        raise SpecError(f"--support [{support[0]}, {support[1]}] does not contain the gains (range [{x.min()!r}, {x.max()!r}])")
    lo, hi = support if support is not None else (float(x.min()), float(x.max()))
    if not 0.0 < lo < hi:
        raise SpecError(f"expected a support 0 < LO < HI, got [{lo!r}, {hi!r}]")
    h = algorithm2_bandwidth(x, KDE_S)
    est = kde(x, h, KDE_S, support=(lo, hi))
    g = np.linspace(lo, hi, _NORM_CELLS + 1)
    x0, w0 = np.polynomial.legendre.leggauss(8)
    mid, half = 0.5 * (g[1:] + g[:-1]), 0.5 * (g[1:] - g[:-1])
    Z = float(np.sum(est.pdf(mid[:, None] + half[:, None] * x0) * w0 * half[:, None]))
    data = np.sort(x)

    def bootstrap(rng: np.random.Generator, n: int) -> np.ndarray:
        return data[rng.integers(0, data.size, size=n)]

    name = f"KDE[{Path(path).name}, n={x.size}, s={KDE_S}, h={h:.4g}]"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # scipy.integrate.quad on a binned piecewise polynomial warns about roundoff
        try:
            dens = numerics.from_callable(lambda b: est.pdf(b) / Z, lo, hi, dpdf=lambda b: est.dpdf(b) / Z, smoothness=1.0,
                                          sampler=bootstrap, name=name, norm_tol=_KDE_NORM_TOL)
        except ValueError as exc:
            raise _value_error(path, exc) from None
    sup_src = "--support" if support is not None else "[min, max] of the data"
    notes = (
        f"DENSITY ESTIMATED FROM DATA: rho is the order-{KDE_S} KDE (section 4.3) of {x.size} observed gains from {path}, "
        f"bandwidth h = stdev (log n/n)^(1/{2 * KDE_S + 1}) = {h:.6g} (Algorithm 2's rule, c_h = 1), "
        f"restricted to {sup_src} = [{lo:.6g}, {hi:.6g}] and renormalised (mass there {Z:.6f}); every number below is "
        "computed from this estimate, not from the unknown true channel.",
        "The KDE with the biweight kernel is only C^1, so Assumption 2 (C^2) is reported as failing for the estimate.",
    )
    info = {"n": int(x.size), "s": KDE_S, "h": h, "bandwidth_rule": "h = c_h * stdev(B) * (log n / n)^(1/(2s+1)), c_h = 1",
            "support": [lo, hi], "support_source": sup_src, "mass_on_support": Z, "pdf_error_bound": est.pdf_error_bound,
            "path": str(path)}
    return Channel(spec, dens, None, "no certified enclosure (not analytic / not representable): a KDE of observed gains",
                   f"KDE of observed gains ({path})", notes, x, info)


def build_channel(spec: Optional[str], *, support: Optional[str] = None, gains_file: Optional[str] = None,
                  column: Optional[str] = None, smoothness: Optional[float] = None) -> Channel:
    """The :class:`Channel` of a SPEC (or of ``gains_file``); SpecError (one line) on any bad input."""
    import numerics

    if (spec is None) == (gains_file is None):
        raise SpecError("expected exactly one of SPEC and --gains-file PATH")
    sup = parse_support(support) if support is not None else None
    if gains_file is not None:
        x = load_gains(gains_file, column)
        cs = ChannelSpec(f"--gains-file {gains_file}", "gains", target=str(gains_file))
        return _kde_channel(cs, x, None if sup is None else (float(sup[0]), float(sup[1])), str(gains_file))
    if column is not None:
        raise SpecError("--column applies only to --gains-file")
    cs = parse_spec(spec)
    if sup is not None and cs.kind != "callable":
        raise SpecError(f"--support applies only to a MODULE:FUNCTION pdf or --gains-file; {spec!r} has its own support")
    if cs.kind == "paper":
        d = numerics.paper_density(cs.family)
        if cs.family in ("D1", "D2", "D3", "D4"):
            from proofs_checks.arb_enclosures import arb_density

            a, why = arb_density(cs.family), ""
        else:
            a, why = _arb_from_density(d)
        return Channel(cs, d, a, why, f"paper density {cs.family} (section 6 / SM5)")
    if cs.kind == "family":
        lo, hi = cs.support
        try:
            if cs.family == "uniform":
                d = numerics.uniform(float(lo), float(hi))
            elif cs.family == "beta":
                d = numerics.beta(float(cs.params[0]), float(cs.params[1]), float(lo), float(hi))
            elif cs.family == "truncnorm":
                d = numerics.truncated_normal(float(cs.params[0]), float(cs.params[1]), float(lo), float(hi))
            else:
                d = numerics.triangular(float(lo), float(cs.params[0]), float(hi))
        except ValueError as exc:
            raise _value_error(spec, exc) from None
        a, why = _arb_family(cs.family, cs.params, lo, hi, d.name)
        return Channel(cs, d, a, why, f"{cs.family} family (parameters exactly as typed)")
    fn = _import_target(cs.target)
    if not _needs_args(fn):
        try:
            d = fn()
        except Exception as exc:
            raise SpecError(f"{cs.target}() raised {type(exc).__name__}: {exc}") from None
        if not isinstance(d, numerics.Density):
            raise SpecError(f"{cs.target}() returned {type(d).__name__}; expected a numerics.Density (or make it a pdf b -> rho(b))")
        if sup is not None:
            raise SpecError(f"--support applies only to a pdf; {cs.target}() returns a Density with support {d.support}")
        a, why = _arb_from_density(d)
        if a is not None:
            why = ""
        note = () if a is None else (f"{cs.target}() returned a {d.family} Density: its Arb twin uses the shortest decimal of each float parameter",)
        return Channel(cs, d, a, why, f"numerics.Density from {cs.target}()", note)
    if sup is None:
        raise SpecError(f"{cs.target} is a pdf: expected --support LO,HI for it")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            d = numerics.from_callable(fn, float(sup[0]), float(sup[1]), name=cs.target, smoothness=smoothness)
        except ValueError as exc:
            raise _value_error(cs.target, exc) from None
    return Channel(cs, d, None, "no certified enclosure (not analytic / not representable): a Python callable pdf",
                   f"pdf {cs.target} validated by numerics.from_callable")


# =============================================================================
# the analysis
# =============================================================================
@dataclass(frozen=True)
class DeltaChoice:
    """The recommended delta (:data:`DELTA_RULE`): ``delta``, ``d_max``, ``met`` (False: no grid delta met
    the rule, the smallest grid delta is used), ``candidates``: (delta, mu0 or None, tau_basin, L0 finite, ok)."""

    delta: float
    d_max: float
    met: bool
    rule: str
    candidates: tuple[tuple[float, Optional[float], float, bool, bool], ...]


def recommend_delta(rho: Any, ks: Any) -> tuple[DeltaChoice, Any]:
    """Largest grid delta meeting :data:`DELTA_RULE`; returns (choice, numerics.local_constants at it).

    mu0, tau and L0 are monotone in delta (nested intervals), so the grid is scanned from the top
    and stops at the first delta that passes; (ii) and (iii) are closed-form and checked first.
    """
    import numerics

    K0, H, tau_k = float(ks.k_star), float(ks.hessian), float(numerics.pole_margin(rho, ks.k_star))
    d_max = min(K0 + 1.0 / rho.lo, -1.0 / rho.hi - K0)
    cands = []
    chosen = None
    for f in reversed(DELTA_GRID_FRACTIONS):
        delta = f * d_max
        tau_b = float(min(numerics.pole_margin(rho, K0 - delta), numerics.pole_margin(rho, K0 + delta)))
        l0_finite = not any(K0 - delta <= -1.0 / c <= K0 + delta for c in rho.kinks)
        mu0 = None
        ok = tau_b >= TAU_FRACTION * tau_k and l0_finite
        if ok:
            c = numerics.local_constants(rho, delta)
            mu0 = float(c.mu0)
            ok = mu0 >= MU0_FRACTION * H and math.isfinite(c.L0)
        cands.append((delta, mu0, tau_b, l0_finite, bool(ok)))
        if ok:
            chosen = (delta, c)
            break
    if chosen is None:
        delta = DELTA_GRID_FRACTIONS[0] * d_max
        return DeltaChoice(delta, d_max, False, DELTA_RULE, tuple(cands)), numerics.local_constants(rho, delta)
    return DeltaChoice(chosen[0], d_max, True, DELTA_RULE, tuple(cands)), chosen[1]


def _alg_funcs() -> tuple[Any, Any, Any, Any]:
    """(algorithm1, algorithm2, plug_and_solve, algorithm2_parameters) wherever the library exports them."""
    import numerics.algorithms as A

    try:
        return A.algorithm1, A.algorithm2, A.plug_and_solve, A.algorithm2_parameters
    except AttributeError:
        import numerics.algorithms as P

        return A.algorithm1, P.algorithm2, P.plug_and_solve, P.algorithm2_parameters


def _section6_constants() -> tuple[float, float, float, float]:
    try:
        from numerics.algorithms import SECTION6_ALG2_CONSTANTS
    except ImportError:  # pragma: no cover - older layout
        from numerics.algorithms import SECTION6_ALG2_CONSTANTS  # type: ignore[attr-defined]
    return tuple(float(v) for v in SECTION6_ALG2_CONSTANTS)  # type: ignore[return-value]


@dataclass(frozen=True, eq=False)
class ChannelReport:
    """Everything ``verify channel`` prints; :func:`to_json_dict` is its JSON form."""

    channel: Channel
    eta: float
    k_star: Any
    enclosure: Optional[dict]
    delta: DeltaChoice
    constants: Any
    alg1: dict
    alg2: dict
    learn: Optional[dict]
    seconds: float
    settings: dict


def _enclosure(ch: Channel, ks: Any) -> dict:
    from proofs_checks.arb_enclosures import ULP_TOLERANCE, ball_distance_ulp, enclosures_for

    if ch.arb is None:
        return {"certified": False, "reason": ch.arb_reason}
    try:
        try:
            e = enclosures_for(ch.arb)
        except ArithmeticError as exc:
            if "several" not in str(exc):
                raise
            # several local minima: certify the one numerics picked (smallest J), bracketed around it
            w = 1e-3 * abs(ks.k_star)
            e = enclosures_for(ch.arb, bracket=(repr(ks.k_star - w), repr(ks.k_star + w)))
    except (ArithmeticError, ValueError) as exc:
        return {"certified": False, "reason": f"certification failed: {exc}"}
    dist = {q: ball_distance_ulp(float(getattr(ks, a)), getattr(e, q)) for q, a in
            (("k_star", "k_star"), ("hessian", "hessian"), ("j_star", "j_star"))}
    return {"certified": True, "k_star_mid": e.k_star_mid, "k_star_rad": e.k_star_rad, "hessian_mid": e.hessian_mid,
            "hessian_rad": e.hessian_rad, "j_star_mid": e.j_star_mid, "j_star_rad": e.j_star_rad,
            "bracket": list(e.bracket), "method": e.method, "prec_bits": e.prec,
            "numerics_ulp_distance": dist, "ulp_tolerance": ULP_TOLERANCE,
            "numerics_agrees": bool(all(v <= ULP_TOLERANCE for v in dist.values())), "_ball": e}


def _sigma_sq_variance(rho: Any, k0: float, delta: float, eps: float) -> tuple[float, str]:
    from numerics.estimators import estimator_moments

    Kg = np.linspace(k0 - delta, k0 + delta, VARIANCE_GRID)
    var = np.asarray(estimator_moments("paired", rho, Kg, eps).variance)
    i = int(np.argmax(var))
    return float(var[i]), (f"sup over a {VARIANCE_GRID}-point grid of N_delta of Var[psi~] at eps = eta/(3 C_b) "
                           f"(estimator_moments quadrature), attained at K = {Kg[i]:.6g}")


def _c_sigma_variance(rho: Any, k0: float, delta: float, eps: float, R: float, tau: float) -> tuple[float, str]:
    from numerics.estimators import estimator_moments

    Kg = np.linspace(k0 - delta, k0 + delta, VARIANCE_GRID)
    var = np.asarray(estimator_moments("plugin", rho, Kg, eps, rho_hat=rho, R=R, tau=tau).variance)
    i = int(np.argmax(var))
    return float(R * var[i]), (f"sup over a {VARIANCE_GRID}-point grid of N_delta of R Var[psi~_(rho,R)] at Algorithm 2's "
                               f"eps and R with the true rho as weight (prop:uniform-variance-bound), at K = {Kg[i]:.6g}")


def _params_dict(p: Any) -> dict:
    return {k: getattr(p, k) for k in p.__dataclass_fields__}


def analyze(ch: Channel, eta: float = DEFAULT_ETA, *, delta: Optional[float] = None, sigma_sq: str = "variance",
            c_sigma: str = "variance", alg2_constants: Optional[Sequence[float]] = None) -> ChannelReport:
    """K*, its enclosure, the recommended delta, the local constants and both algorithms' parameters.

    ``sigma_sq``: "variance" (sup over N_delta of the exact Var[psi~], a valid sigma^2 in the proof of
    thm:sample-complexity-density-known) or "bound" (the literal sigma_star^2 of eq. sigma2_bound);
    both parameter sets are reported, this one is the one ``learn`` runs.  ``c_sigma``: "variance"
    (measured, see _c_sigma_variance), "formula" (the leading term 2 b_max^2 ||rho||_inf / K_min^2 of
    prop:uniform-variance-bound) or "section6" (the calibrated value of section 6).
    ``alg2_constants``: (c_R, c_1, c_h); default: section 6's.
    """
    import numerics
    from numerics.algorithms import algorithm1_parameters
    from numerics.validation import check_eta as _check_eta

    t0 = time.perf_counter()
    eta = _check_eta(eta)
    rho = ch.density
    try:
        ks = numerics.k_star(rho)
    except ValueError as exc:
        raise SpecError(f"channel {rho.name!r} has no principal-value optimum K*: {exc}") from None
    enc = _enclosure(ch, ks)
    if delta is None:
        dchoice, c = recommend_delta(rho, ks)
    else:
        d_max = min(ks.k_star + 1.0 / rho.lo, -1.0 / rho.hi - ks.k_star)
        try:
            c = numerics.local_constants(rho, delta)
        except ValueError as exc:
            raise SpecError(f"--delta: {exc}") from None
        dchoice = DeltaChoice(float(delta), d_max, True, "given by --delta", ())
    d = dchoice.delta
    alg1: dict = {"available": False}
    alg2: dict = {"available": False}
    sec6 = _section6_constants()
    cR, c1, ch_ = (tuple(alg2_constants) if alg2_constants is not None else sec6[:3])
    try:
        p_bound = algorithm1_parameters(eta, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=c.sigma_star_sq, delta=d,
                                        sigma_sq_source="sigma_star^2(N_delta): sup of eq. sigma2_bound")
        var, src = _sigma_sq_variance(rho, ks.k_star, d, p_bound.eps)
        p_var = algorithm1_parameters(eta, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, sigma_sq=var, delta=d, sigma_sq_source=src)
        used = p_var if sigma_sq == "variance" else p_bound
        alg1 = {"available": True, "used": sigma_sq, "with_bound": _params_dict(p_bound), "with_variance": _params_dict(p_var),
                "eps": used.eps, "N": used.N, "n_star": used.n_star, "step": used.step, "total_samples": used.total_samples,
                "sigma_sq": used.sigma_sq, "sigma_sq_source": used.sigma_sq_source,
                "rules": "eps = eta/(3 C_b), N = ceil(3 sigma^2/(2 mu0 eta)), n* = ceil((L0/mu0) log(3 L0 delta^2/(2 eta))), step 1/L0"}
    except ValueError as exc:
        alg1 = {"available": False, "reason": " ".join(str(exc).split())}
    try:
        _, _, _, a2p = _alg_funcs()
        tau = c.tau_basin
        R = min(cR * eta ** (1.0 / (2 * KDE_S)), tau / 2.0)
        eps2 = eta / (4.0 * c.cb_bar_sup)
        K_min = abs(ks.k_star) - d
        b = np.linspace(rho.lo, rho.hi, 4001)
        formula = 2.0 * rho.hi**2 * float(np.max(rho.pdf(b))) / K_min**2
        measured, msrc = _c_sigma_variance(rho, ks.k_star, d, eps2, R, tau)
        options = {"variance": (measured, msrc), "formula": (formula, "2 b_max^2 ||rho||_inf / K_min^2 (leading term of prop:uniform-variance-bound)"),
                   "section6": (sec6[3], "C_sigma of section 6 (calibrated on D2)")}
        Cs, csrc = options[c_sigma]
        p2 = a2p(eta, s=KDE_S, c_R=cR, c_1=c1, C_sigma=Cs, mu0=c.mu0, L0=c.L0, cb_bar=c.cb_bar_sup, tau=tau, delta=d,
                 k_center=ks.k_star)
        sd = float(rho.std())
        h_pred = ch_ * sd * (math.log(p2.n1) / p2.n1) ** (1.0 / (2 * KDE_S + 1))
        alg2 = {"available": True, **_params_dict(p2), "c_h": ch_, "C_sigma_source": csrc,
                "C_sigma_options": {k: v[0] for k, v in options.items()},
                "constants_source": "c_R, c_1, c_h " + ("given" if alg2_constants is not None else "of section 6 (calibrated on D2)"),
                "tau_source": "tau over N_delta (lem:uniform-PL-constant(a))", "cb_bar_source": "sup over N_delta (section 5.2)",
                "h_rule": f"h = c_h * stdev(B_1..B_n1) * (log n1/n1)^(1/{2 * KDE_S + 1})", "h_at_population_stdev": h_pred,
                "rules": "R = min(c_R eta^(1/2s), tau/2), eps = eta/(4 C_b), n1 = ceil(c_1 eta^(-(2s+1)/2s)), "
                         "N = ceil(2 C_sigma/(mu0 R eta)), n* = ceil((L0/mu0) log(4 Delta_bar/eta)), Delta_bar = L0 delta^2/2"}
    except ValueError as exc:
        alg2 = {"available": False, "reason": " ".join(str(exc).split())}
    settings = {"eta": eta, "sigma_sq": sigma_sq, "c_sigma": c_sigma, "s": KDE_S}
    return ChannelReport(ch, eta, ks, enc, dchoice, c, alg1, alg2, None, time.perf_counter() - t0, settings)


def _mean_ci(x: np.ndarray, seed: int) -> tuple[float, Optional[list[float]]]:
    """Mean and 95% BCa bootstrap interval (None with fewer than 2 runs; the point when all runs agree)."""
    import scipy.stats

    m = float(np.mean(x))
    if x.size < 2:
        return m, None
    if not np.ptp(x) > 0:
        return m, [m, m]
    r = scipy.stats.bootstrap((x,), np.mean, confidence_level=0.95, n_resamples=4000, method="BCa",
                              random_state=np.random.default_rng(seed))
    lo, hi = float(r.confidence_interval.low), float(r.confidence_interval.high)
    if not (math.isfinite(lo) and math.isfinite(hi)):  # BCa degenerate: fall back to the percentile interval
        r = scipy.stats.bootstrap((x,), np.mean, confidence_level=0.95, n_resamples=4000, method="percentile",
                                  random_state=np.random.default_rng(seed))
        lo, hi = float(r.confidence_interval.low), float(r.confidence_interval.high)
    return m, [lo, hi]


def _gap_row(rho: Any, eta: float, K: np.ndarray, j_star: float, seed: int) -> dict:
    import numerics

    gap = (np.asarray(numerics.cost(rho, np.asarray(K, dtype=float))) - j_star) / eta
    m, ci = _mean_ci(gap, seed)
    return {"ratio": m, "ratio_ci95": ci, "k_mean": float(np.mean(K)), "k_sd": float(np.std(K)), "ratio_max": float(np.max(gap))}


def _verdict(row: dict, judged: bool) -> str:
    """'holds' if the 95% interval of E[J(K_hat) - J*]/eta lies at or below 1, 'fails' if above, else
    'inconclusive'; plug-and-solve's rate has no explicit constant, so it is reported, not judged."""
    if not judged:
        return "not judged: prop:plug-and-solve-rate gives a rate without explicit constants"
    ci = row["ratio_ci95"]
    if ci is None:
        return "inconclusive (one run: no interval)"
    if ci[1] <= 1.0:
        return "guarantee E[J(K_hat)-J*] <= eta holds (95% CI <= 1)"
    if ci[0] > 1.0:
        return "GUARANTEE FAILS (95% CI > 1)"
    return "inconclusive (95% CI contains 1)"


def learn(rep: ChannelReport, *, seed: int = 0, seeds: int = 20, k0: Optional[float] = None,
          max_samples: int = DEFAULT_MAX_SAMPLES) -> dict:
    """Run Algorithm 1, Algorithm 2 and plug-and-solve on the channel; E[J(K_hat) - J*]/eta with 95% CI.

    Runs are independent: family j in {1, 2, 3} (Alg 1, Alg 2, plug-and-solve) uses
    SeedSequence([seed, j]) spawned into ``seeds`` runs (numerics.streams.DirectStream).  A KDE
    channel's sampler resamples the observed gains (bootstrap).  Warm start K0 = K* + delta/2 unless
    ``k0`` is given.  Gaps J(K) - J* by numerics.cost under the channel's density; "final" is the
    algorithm's output K^(n*), "tail" the mean of the last half of the iterates (what section 6 reports).
    """
    from numerics.algorithms import nbhd
    from numerics.streams import DirectStream

    alg1_fn, alg2_fn, pas_fn, _ = _alg_funcs()
    rho, ks, c, d, eta = rep.channel.density, rep.k_star, rep.constants, rep.delta.delta, rep.eta
    K0 = float(ks.k_star) + 0.5 * d if k0 is None else float(k0)
    interval = nbhd(ks.k_star, d)
    if not interval[0] <= K0 <= interval[1]:
        raise SpecError(f"expected --k0 inside N_delta = [{interval[0]:.6g}, {interval[1]:.6g}], got {K0!r}")
    out: dict = {"seed": seed, "seeds": seeds, "k0": K0, "samples": "bootstrap resampling of the observed gains"
                 if rep.channel.gains is not None else "i.i.d. draws from the channel density (DirectStream)"}
    js = float(ks.j_star)
    if rep.alg1.get("available"):
        t = time.perf_counter()
        try:
            st = DirectStream(rho, np.random.SeedSequence([seed, 1]), n_seeds=seeds)
            r1 = alg1_fn(rho, eta, st, delta=d, k0=K0, constants=c, sigma_sq=rep.alg1["sigma_sq"],
                         sigma_sq_source=rep.alg1["sigma_sq_source"], max_samples=max_samples, record=False)
            out["algorithm1"] = {"final": _gap_row(rho, eta, r1.k_hat, js, seed + 11), "tail": _gap_row(rho, eta, r1.k_tail_average, js, seed + 12),
                                 "samples_per_run": int(r1.samples_used), "seconds": time.perf_counter() - t}
            out["algorithm1"]["verdict"] = _verdict(out["algorithm1"]["final"], True)
        except ValueError as exc:
            out["algorithm1"] = {"skipped": " ".join(str(exc).split())}
    else:
        out["algorithm1"] = {"skipped": rep.alg1.get("reason", "parameters unavailable")}
    if rep.alg2.get("available"):
        a2 = rep.alg2
        t = time.perf_counter()
        try:
            st = DirectStream(rho, np.random.SeedSequence([seed, 2]), n_seeds=seeds)
            r2 = alg2_fn(eta, st, s=KDE_S, support=rho.support, delta=d, k_center=ks.k_star, k0=K0, c_R=a2["c_R"], c_1=a2["c_1"],
                         c_h=a2["c_h"], C_sigma=a2["C_sigma"], mu0=c.mu0, L0=c.L0, cb_bar=a2["cb_bar"], tau=a2["tau"],
                         max_samples=max_samples, record=False)
            out["algorithm2"] = {"final": _gap_row(rho, eta, r2.k_hat, js, seed + 21), "tail": _gap_row(rho, eta, r2.k_tail_average, js, seed + 22),
                                 "samples_per_run": int(r2.samples_used), "h_mean": float(np.mean(r2.h)), "seconds": time.perf_counter() - t}
            out["algorithm2"]["verdict"] = _verdict(out["algorithm2"]["final"], True)
        except ValueError as exc:
            out["algorithm2"] = {"skipped": " ".join(str(exc).split())}
        t = time.perf_counter()
        try:
            st = DirectStream(rho, np.random.SeedSequence([seed, 3]), n_seeds=seeds)
            x = st.draw(int(a2["n1"]))
            r3 = pas_fn(x, KDE_S, rho.support, K0, search_interval=interval, c_h=a2["c_h"])
            out["plug_and_solve"] = {"final": _gap_row(rho, eta, r3.k_hat, js, seed + 31), "n1": int(r3.n1),
                                     "roots_found": int(np.sum(r3.found)), "seconds": time.perf_counter() - t}
            out["plug_and_solve"]["verdict"] = _verdict(out["plug_and_solve"]["final"], False)
        except ValueError as exc:
            out["plug_and_solve"] = {"skipped": " ".join(str(exc).split())}
    else:
        why = rep.alg2.get("reason", "parameters unavailable")
        out["algorithm2"] = {"skipped": why}
        out["plug_and_solve"] = {"skipped": why}
    return out


# =============================================================================
# output
# =============================================================================
def _j(x: Any) -> Any:
    """JSON-safe values: non-finite floats become strings (as verify.reports does), tuples lists."""
    if isinstance(x, dict):
        return {str(k): _j(v) for k, v in x.items() if not str(k).startswith("_")}
    if isinstance(x, (list, tuple)):
        return [_j(v) for v in x]
    if x is None or isinstance(x, (bool, str)):
        return x
    if isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    try:
        f = float(x)
    except (TypeError, ValueError):
        return str(x)
    return f if math.isfinite(f) else str(f)


def to_json_dict(rep: ChannelReport) -> dict:
    """The report as plain JSON data (written with sorted keys by :func:`write_json`)."""
    from verify import __version__
    from verify.reports import package_versions

    ch, rho, ks, c = rep.channel, rep.channel.density, rep.k_star, rep.constants
    a = rho.assumptions()
    return _j({
        "schema": "verify-channel/1",
        "verify_version": __version__,
        "versions": package_versions(),
        "settings": rep.settings,
        "seconds": round(rep.seconds, 3),
        "channel": {"spec": ch.spec.text, "kind": ch.spec.kind, "source": ch.source, "name": rho.name, "family": rho.family,
                    "params": list(rho.params), "support": [rho.lo, rho.hi], "kinks": list(rho.kinks),
                    "smoothness": rho.smoothness, "mean": rho.mean(), "std": rho.std(), "notes": list(ch.notes), "kde": ch.kde},
        "assumptions": {"A1": a.a1, "A2": a.a2, "c2": a.c2, "positive_on_closed_interval": a.positive_on_closed_interval,
                        "min_pdf": a.min_pdf, "argmin_pdf": a.argmin_pdf, "detail": a.detail,
                        "A3": bool(ks.hessian > 0), "A3_detail": f"H(K*) = {ks.hessian:.6g} (eq. hess_Kstar) {'>' if ks.hessian > 0 else '<='} 0"},
        "k_star": {"value": ks.k_star, "b_sing": ks.b_sing, "j_star": ks.j_star, "hessian": ks.hessian, "roots": list(ks.roots),
                   "residual": ks.residual, "method": "numerics.k_star: Brent on the parity-shell PV gradient + Newton polish"},
        "enclosure": rep.enclosure,
        "delta": {"chosen": rep.delta.delta, "d_max": rep.delta.d_max, "rule_met": rep.delta.met, "rule": rep.delta.rule,
                  "candidates": [{"delta": d, "mu0": m, "tau_basin": t, "L0_finite": l, "ok": ok} for d, m, t, l, ok in rep.delta.candidates]},
        "local_constants": {"delta": c.delta, "mu0": c.mu0, "mu0_at": list(c.mu0_at), "L0": c.L0, "L0_at": list(c.L0_at),
                            "tau_kstar": c.tau_kstar, "tau_basin": c.tau_basin, "cb_bar_sup": c.cb_bar_sup,
                            "cb_bar_kstar": c.cb_bar_kstar, "sigma_star_sq": c.sigma_star_sq,
                            "sigma_star_sq_kstar": c.sigma_star_sq_kstar, "pl_holds": c.pl_holds,
                            "condition_number": c.L0 / c.mu0 if c.mu0 > 0 else math.inf,
                            "interval": [ks.k_star - c.delta, ks.k_star + c.delta]},
        "algorithm1": rep.alg1,
        "algorithm2": rep.alg2,
        "learn": rep.learn,
    })


def write_json(rep: ChannelReport, path: str | Path) -> None:
    Path(path).write_text(json.dumps(to_json_dict(rep), sort_keys=True, indent=2) + "\n")


def _g(x: Any, n: int = 6) -> str:
    if x is None:
        return "-"
    if isinstance(x, str):
        return x
    try:
        return f"{float(x):.{n}g}"
    except (TypeError, ValueError):
        return str(x)


def _learn_lines(L: dict, eta: float) -> list[str]:
    out = [f"learning runs ({L['seeds']} independent runs, seed {L['seed']}, K0 = {L['k0']:.6g}; samples: {L['samples']}):"]
    for key, label in (("algorithm1", "Algorithm 1"), ("algorithm2", "Algorithm 2"), ("plug_and_solve", "plug-and-solve")):
        r = L.get(key, {})
        if "skipped" in r:
            out.append(f"  {label:<15} skipped: {r['skipped']}")
            continue
        f = r["final"]
        ci = "n/a" if f["ratio_ci95"] is None else f"[{_g(f['ratio_ci95'][0], 3)}, {_g(f['ratio_ci95'][1], 3)}]"
        extra = f"; tail average {_g(r['tail']['ratio'], 3)}" if "tail" in r else ""
        n = r.get("samples_per_run", r.get("n1"))
        out.append(f"  {label:<15} E[J(K_hat)-J*]/eta = {_g(f['ratio'], 3)}  95% CI {ci}{extra}; {n} samples/run; {r['verdict']}")
    return out


def summary_text(rep: ChannelReport) -> str:
    """The terminal report."""
    d = to_json_dict(rep)
    ch, a, k, e, c = d["channel"], d["assumptions"], d["k_star"], d["enclosure"], d["local_constants"]
    L = [f"verify channel: {ch['spec']}  ->  {ch['name']} on [{_g(ch['support'][0])}, {_g(ch['support'][1])}] ({ch['source']})"]
    for note in ch["notes"]:
        L += ["", "*** " + note]
    L += ["", f"assumptions: A1 {a['A1']}, A2 {a['A2']} ({a['detail']}); A3 {a['A3']} ({a['A3_detail']})",
          f"K* = {k['value']!r}  (b_sing = {_g(k['b_sing'], 10)}, J* = {k['j_star']!r}, H(K*) = {k['hessian']!r}; {len(k['roots'])} PV root(s))"]
    if e["certified"]:
        L.append(f"  certified: K* in {e['k_star_mid']} +/- {_g(e['k_star_rad'], 3)}; H in {e['hessian_mid'][:22]} +/- {_g(e['hessian_rad'], 3)}; "
                 f"J* in {e['j_star_mid'][:22]} +/- {_g(e['j_star_rad'], 3)}")
        u = e["numerics_ulp_distance"]
        L.append(f"  numerics' float64 values lie {_g(u['k_star'], 3)} (K*), {_g(u['hessian'], 3)} (H), {_g(u['j_star'], 3)} (J*) ulp "
                 f"from the balls: {'within' if e['numerics_agrees'] else 'OUTSIDE'} the {_g(e['ulp_tolerance'])}-ulp tolerance")
    else:
        L.append(f"  {e['reason']}")
    dd = d["delta"]
    L += [f"N_delta: delta = {_g(dd['chosen'])} (d_max = {_g(dd['d_max'])}; {'rule met' if dd['rule_met'] else 'RULE NOT MET on the grid: smallest delta used'})",
          f"  rule: {dd['rule']}",
          f"  mu0 = {_g(c['mu0'])}, L0 = {_g(c['L0'])} (L0/mu0 = {_g(c['condition_number'], 4)}), tau(K*) = {_g(c['tau_kstar'])}, "
          f"tau(N_delta) = {_g(c['tau_basin'])}, C_b = {_g(c['cb_bar_sup'])} (sup; {_g(c['cb_bar_kstar'])} at K*), "
          f"sigma_star^2 = {_g(c['sigma_star_sq'])} (bound eq. sigma2_bound)"]
    a1 = d["algorithm1"]
    if a1["available"]:
        wb = a1["with_bound"]
        L += [f"Algorithm 1 (eta = {rep.eta:g}): eps = {_g(a1['eps'])}, N = {a1['N']}, n* = {a1['n_star']}, step 1/L0 = {_g(a1['step'])}, "
              f"n* N = {a1['total_samples']} with sigma^2 = {_g(a1['sigma_sq'])} [{a1['sigma_sq_source']}]",
              f"  with the literal sigma_star^2 = {_g(wb['sigma_sq'])}: N = {wb['N']}, n* = {wb['n_star']}, n* N = {_g(wb['total_samples'])}"]
    else:
        L.append(f"Algorithm 1: parameters unavailable: {a1['reason']}")
    a2 = d["algorithm2"]
    if a2["available"]:
        L += [f"Algorithm 2 (eta = {rep.eta:g}, s = {a2['s']}): R = {_g(a2['R'])}, eps = {_g(a2['eps'])}, n1 = {a2['n1']}, N = {a2['N']}, "
              f"n* = {a2['n_star']}, n1 + n* N = {a2['total_samples']}; {a2['h_rule']} (~{_g(a2['h_at_population_stdev'], 4)} at the channel's stdev)",
              f"  c_R = {a2['c_R']}, c_1 = {a2['c_1']}, c_h = {a2['c_h']} ({a2['constants_source']}); C_sigma = {_g(a2['C_sigma'])} [{a2['C_sigma_source']}]; "
              f"eps <= |K|R on N_delta: {a2['eps_le_KR']}"]
    else:
        L.append(f"Algorithm 2: parameters unavailable: {a2['reason']}")
    if d["learn"] is not None:
        L += [""] + _learn_lines(d["learn"], rep.eta)
    return "\n".join(L)


def write_markdown(rep: ChannelReport, path: str | Path) -> None:
    d = to_json_dict(rep)
    ch, a, k, e, c = d["channel"], d["assumptions"], d["k_star"], d["enclosure"], d["local_constants"]
    out = [f"# Channel report: `{ch['spec']}`", "", f"{ch['name']} on [{_g(ch['support'][0])}, {_g(ch['support'][1])}] -- {ch['source']}.", ""]
    for note in ch["notes"]:
        out += [f"> **{note}**", ""]
    out += ["## Assumptions", "", "| assumption | holds | detail |", "|---|---|---|",
            f"| A1 compact positive support | {a['A1']} | |", f"| A2 C^2 and rho > 0 | {a['A2']} | {a['detail']} |",
            f"| A3 H(K*) > 0 | {a['A3']} | {a['A3_detail']} |", "", "## Optimum", "", "| quantity | numerics | certified ball |", "|---|---|---|"]
    for q, key in (("K*", "k_star"), ("H(K*)", "hessian"), ("J*", "j_star")):
        val = k["value"] if key == "k_star" else k[key]
        ball = f"{e[key + '_mid']} ± {_g(e[key + '_rad'], 3)}" if e["certified"] else "-"
        out.append(f"| {q} | {val!r} | {ball} |")
    if not e["certified"]:
        out += ["", e["reason"]]
    dd = d["delta"]
    out += ["", "## Basin and local constants", "", f"delta = {_g(dd['chosen'])} ({dd['rule']}; rule met: {dd['rule_met']}).", "",
            "| constant | value |", "|---|---|"]
    for key in ("mu0", "L0", "condition_number", "tau_kstar", "tau_basin", "cb_bar_sup", "cb_bar_kstar", "sigma_star_sq", "pl_holds"):
        out.append(f"| {key} | {_g(c[key])} |")
    for name, key in (("Algorithm 1", "algorithm1"), ("Algorithm 2", "algorithm2")):
        p = d[key]
        out += ["", f"## {name} (eta = {rep.eta:g})", ""]
        if not p["available"]:
            out.append(f"unavailable: {p['reason']}")
            continue
        out += [p["rules"] + ".", "", "| parameter | value |", "|---|---|"]
        keys = ("eps", "N", "n_star", "step", "total_samples", "sigma_sq", "sigma_sq_source") if key == "algorithm1" else \
            ("R", "eps", "n1", "N", "n_star", "step", "total_samples", "c_R", "c_1", "c_h", "C_sigma", "C_sigma_source", "h_rule", "eps_le_KR")
        out += [f"| {x} | {_g(p[x])} |" for x in keys]
    if d["learn"] is not None:
        out += ["", "## Learning runs", ""] + ["- " + ln.strip() for ln in _learn_lines(d["learn"], rep.eta)]
    Path(path).write_text("\n".join(out) + "\n")


# =============================================================================
# command line
# =============================================================================
class _OneLineParser(argparse.ArgumentParser):
    """argparse with a one-line usage error (``verify channel: error: ...``) and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        print(f"verify channel: error: {message} (see verify channel --help)", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    p = _OneLineParser(prog="verify channel", description="K*, local constants and algorithm parameters for any actuation channel.")
    p.add_argument("spec", nargs="?", help="beta:2,5@0.3,1.8 | truncnorm:MU,SIGMA@LO,HI | triangular:LO,APEX,HI | uniform:LO,HI | D1..D4, SM5 | MODULE:FUNCTION")
    p.add_argument("--support", metavar="LO,HI", help="support of a MODULE:FUNCTION pdf (required there) or of --gains-file data")
    p.add_argument("--gains-file", metavar="PATH", help="observed gains, one per line (or a CSV with --column)")
    p.add_argument("--column", metavar="NAME|INDEX", help="CSV column of --gains-file (header name or 0-based index)")
    p.add_argument("--smoothness", type=float, default=None, help="declared C^k smoothness of a MODULE:FUNCTION pdf (for Assumption 2)")
    p.add_argument("--eta", type=float, default=DEFAULT_ETA, help=f"target accuracy eta in (0, 1) (default {DEFAULT_ETA:g})")
    p.add_argument("--delta", type=float, default=None, help="use this delta instead of the recommended one")
    p.add_argument("--sigma-sq", choices=("variance", "bound"), default="variance", help="sigma^2 that Algorithm 1 runs with (both are reported)")
    p.add_argument("--c-sigma", choices=("variance", "formula", "section6"), default="variance", help="C_sigma of Algorithm 2")
    p.add_argument("--learn", action="store_true", help="run Algorithm 1, Algorithm 2 and plug-and-solve on samples from the channel")
    p.add_argument("--seed", type=int, default=0, help="root seed (default 0)")
    p.add_argument("--seeds", type=int, default=20, help="independent runs for --learn (default 20)")
    p.add_argument("--k0", type=float, default=None, help="warm start in N_delta (default K* + delta/2)")
    p.add_argument("--max-samples", type=int, default=DEFAULT_MAX_SAMPLES, help="per-run sample cap of each algorithm")
    p.add_argument("--json", metavar="PATH", help="write the report as JSON (sorted keys)")
    p.add_argument("--markdown", metavar="PATH", help="write the report as Markdown")
    return p


def main(argv: Optional[list[str]] = None) -> int:
    """``verify channel ...``: 0 on success, 2 on bad input (one-line message on stderr)."""
    parser = build_parser()

    def fail(msg: str) -> int:
        print(f"verify channel: error: {msg}", file=sys.stderr)
        return 2

    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    if not (0.0 < args.eta < 1.0):
        return fail(f"expected --eta in (0, 1), got {args.eta!r}")
    if args.seed < 0:
        return fail(f"expected --seed >= 0, got {args.seed}")
    if args.seeds < 1:
        return fail(f"expected --seeds >= 1, got {args.seeds}")
    if args.delta is not None and not args.delta > 0:
        return fail(f"expected --delta > 0, got {args.delta!r}")
    try:
        ch = build_channel(args.spec, support=args.support, gains_file=args.gains_file, column=args.column, smoothness=args.smoothness)
        rep = analyze(ch, args.eta, delta=args.delta, sigma_sq=args.sigma_sq, c_sigma=args.c_sigma)
        if args.learn:
            L = learn(rep, seed=args.seed, seeds=args.seeds, k0=args.k0, max_samples=args.max_samples)
            rep = ChannelReport(rep.channel, rep.eta, rep.k_star, rep.enclosure, rep.delta, rep.constants, rep.alg1, rep.alg2, L,
                                rep.seconds, {**rep.settings, "seed": args.seed, "seeds": args.seeds, "max_samples": args.max_samples})
        print(summary_text(rep))
        if args.json:
            write_json(rep, args.json)
        if args.markdown:
            write_markdown(rep, args.markdown)
        return 0
    except SpecError as exc:
        return fail(str(exc))
    except OSError as exc:
        return fail(f"cannot write a report: {exc}")
    except Exception as exc:  # an internal failure: one line (the traceback with VERIFY_DEBUG=1), still exit 2
        if os.environ.get("VERIFY_DEBUG"):
            traceback.print_exc()
        return fail(f"internal error: {type(exc).__name__}: {exc}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
