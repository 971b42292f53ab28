"""The channel: a :class:`numerics.Density` built from a SPEC (or a KDE of observed gains) and its Arb twin.

:func:`build_channel` turns what the user typed into a :class:`Channel`: a named family with its
parameters exactly as typed (and, when rho is analytic on its pieces with exact rational
parameters, its Arb density for :func:`proofs_checks.references.arb.enclosures_for`), a paper
density, a ``MODULE:FUNCTION`` (a Density factory, or a pdf validated by
:func:`numerics.from_callable`), or the KDE of section 4.3 (s = 2, Algorithm 2's bandwidth) of a
file of observed gains.  Every bad input is a one-line :class:`~verify.channel.spec.SpecError`.

Example
-------
>>> ch = build_channel("uniform:0.5,1.5")
>>> ch.density.support, ch.arb is not None
((0.5, 1.5), True)
"""

from __future__ import annotations

import importlib
import inspect
import os
import re
import sys
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Sequence

import numpy as np

from verify.channel.spec import GENERIC_FORMS, ChannelSpec, SpecError, load_gains, parse_spec, parse_support

__all__ = ["Channel", "KDE_S", "build_channel"]

#: smoothness exponent / kernel order used for a KDE channel and for Algorithm 2 (s = 2, the paper's D2 setting)
KDE_S = 2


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
    from proofs_checks.references import arb as ae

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


_NUMPY_REPR = re.compile(r"np\.(?:float|int|bool_?)\w*\(([^()]*)\)")


def plain_numbers(msg: str) -> str:
    """A message with numpy reprs replaced by the numbers: 'np.float64(0.3035)' -> '0.3035'.

    >>> plain_numbers("got np.float64(-0.5) at b = np.float64(0.75)")
    'got -0.5 at b = 0.75'
    """
    return _NUMPY_REPR.sub(r"\1", msg)


def _value_error(spec: str, exc: Exception) -> SpecError:
    msg = plain_numbers(" ".join(str(exc).split()))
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
        raise SpecError(f"cannot import module {mod_name!r} for {target!r} ({exc}); {GENERIC_FORMS}") from None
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

    if support is not None and (x.min() < support[0] or x.max() > support[1]):
        raise SpecError(f"--support [{support[0]}, {support[1]}] does not contain the gains (range [{x.min():.6g}, {x.max():.6g}])")
    lo, hi = support if support is not None else (float(x.min()), float(x.max()))
    if not 0.0 < lo < hi:
        raise SpecError(f"expected a support 0 < LO < HI, got [{lo:.6g}, {hi:.6g}]")
    try:
        dens = numerics.from_samples(x, support=support, order=KDE_S, draws="bootstrap",
                                     name=f"KDE[{Path(path).name}, n={x.size}, s={KDE_S}]")
    except ValueError as exc:
        raise _value_error(path, exc) from None
    h, Z = dens.h, dens.mass
    sup_src = "--support" if support is not None else "[min, max] of the data"
    notes = (
        f"DENSITY ESTIMATED FROM DATA: rho is the order-{KDE_S} KDE (section 4.3, numerics.from_samples) of {x.size} "
        f"observed gains, h = stdev (log n/n)^(1/{2 * KDE_S + 1}) = {h:.4g} (Algorithm 2's rule, c_h = 1), on {sup_src} "
        f"= [{lo:.6g}, {hi:.6g}] (mass there {Z:.4f}, renormalised). Every number below is computed from this estimate; "
        "the 95% intervals say how far the data pin it down.",
    )
    info = {"n": int(x.size), "s": KDE_S, "h": h, "bandwidth_rule": dens.bandwidth_rule,
            "support": [lo, hi], "support_source": sup_src, "mass_on_support": Z, "pdf_error_bound": dens.estimate.pdf_error_bound,
            "path": str(path)}
    return Channel(spec, dens, None, "no certified enclosure (not analytic / not representable): a KDE of observed gains",
                   f"KDE of {x.size} observed gains ({path})", notes, x, info)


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
            from proofs_checks.references.arb import arb_density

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
