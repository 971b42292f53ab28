"""The claim registry: what the paper says, and how the suite recomputes it.

A :class:`Claim` is one atomic statement of the paper (a closed form, an
inequality, a printed number, an assumption it says its test densities
satisfy, a step of an algorithm).  ``paper_value`` holds what the PAPER says
(paper numbers appear only there); ``recompute`` returns a
:class:`Recomputed` from an :class:`AuditContext`.  The verdict is decided by
:func:`verify.audit.judge` from the tolerance rule of the claim's kind
(:data:`TOLERANCES`, stated once, each with its reason).

Example
-------
>>> from verify.registry import Claim, Recomputed
>>> c = Claim(id="demo.pi", ref="SM3", statement="I_inf = pi", kind="identity",
...           paper_value=3.141592653589793, section="SM3",
...           recompute=lambda ctx: Recomputed(value=3.141592653589793, methods={"a": 3.141592653589793, "b": 3.141592653589793}))
>>> c.rule
'identity'
"""

from __future__ import annotations

import fnmatch
import math
import re
from dataclasses import dataclass, field
from typing import Any, Callable, Literal, Mapping, Optional, Union

__all__ = [
    "KINDS",
    "VERDICTS",
    "Kind",
    "Verdict",
    "Tolerance",
    "TOLERANCES",
    "METHOD_SPREAD_FRACTION",
    "IDENTITY_RTOL",
    "ORDER_OF_MAGNITUDE_DECADES",
    "Recomputed",
    "AuditContext",
    "Claim",
    "printed_half_unit",
    "register_figure",
    "figure_hooks",
    "all_claims",
    "select_claims",
    "SECTION_ORDER",
]

Kind = Literal["identity", "value", "inequality", "rate", "assumption", "algorithm"]
Verdict = Literal["confirmed", "discrepancy", "inconclusive", "error"]
KINDS: tuple[str, ...] = ("identity", "value", "inequality", "rate", "assumption", "algorithm")
VERDICTS: tuple[str, ...] = ("confirmed", "discrepancy", "inconclusive", "error")

PaperValue = Union[float, str, None]
MethodValue = Union[float, str]

#: Independent methods must agree to within this fraction of the printed half-unit
#: (e.g. 0.0005 for a number printed to 3 decimals): rounding, not method noise, must decide.
METHOD_SPREAD_FRACTION = 0.1
#: Relative agreement demanded of an exact identity evaluated in float64 / mpmath: a smooth
#: quadrature reaches 1e-12; 1e-9 leaves room for conditioning and is far below any printed digit.
IDENTITY_RTOL = 1e-9
#: "~", "of order", "roughly": only the decade is asserted; half a decade either way.
ORDER_OF_MAGNITUDE_DECADES = 0.5


@dataclass(frozen=True)
class Tolerance:
    """The tolerance rule of one kind of claim, stated once, with its reason."""

    rule: str
    kind: str
    criterion: str
    reason: str


#: The tolerance table: one rule per kind (plus the two value variants the paper's wording
#: forces: "~"-numbers and Monte-Carlo figures).  A claim names its rule; the default is its kind.
TOLERANCES: Mapping[str, Tolerance] = {
    "value": Tolerance(
        "value",
        "value",
        "the recomputed value rounds to the printed number at its printed digits "
        "(|x - p| <= half a unit of the last printed digit) AND the independent methods "
        f"agree with each other to within {METHOD_SPREAD_FRACTION} of that half-unit",
        "a printed number states its own precision; the methods must agree far better than it "
        "so that the comparison is decided by the paper's rounding, not by numerical noise",
    ),
    "value.approx": Tolerance(
        "value.approx",
        "value",
        f"|log10(x / p)| <= {ORDER_OF_MAGNITUDE_DECADES} (the same decade), methods agreeing to "
        "the same rule",
        "the paper writes '~', '≈ order', 'roughly' or prints a round-off-level number: only the "
        "order of magnitude is asserted",
    ),
    "value.monte_carlo": Tolerance(
        "value.monte_carlo",
        "value",
        "the paper's number lies inside the recomputed 95% interval (over seeds), or, for a number "
        "printed to few digits, the interval meets the set of values that round to it",
        "a Monte-Carlo figure is a random variable; a printed realization is confirmed when it is "
        "a plausible draw of the same experiment",
    ),
    "identity": Tolerance(
        "identity",
        "identity",
        f"the underlying check passed and, when the paper gives a number, |x - p| <= {IDENTITY_RTOL:g}*max(1,|p|)",
        "an identity is exact; float64/mpmath evaluation error of a well-conditioned quadrature is "
        "orders of magnitude below this",
    ),
    "inequality": Tolerance(
        "inequality",
        "inequality",
        "the stated relation holds for the recomputed value against the paper's bound (for a "
        "Monte-Carlo interval: the whole interval on the claimed side; straddling = inconclusive)",
        "an inequality is a yes/no statement: no slack is granted; the margin is reported",
    ),
    "rate": Tolerance(
        "rate",
        "rate",
        "a theoretical exponent equals the paper's exactly (rational arithmetic); an empirical "
        "slope is confirmed when the paper's slope lies in the recomputed 95% interval",
        "exponents are exact rationals; fitted slopes carry sampling error, so slopes are compared "
        "through intervals",
    ),
    "assumption": Tolerance(
        "assumption",
        "assumption",
        "the property the paper asserts (holds / fails) is the one the density reports",
        "an assumption is a yes/no property of the density",
    ),
    "algorithm": Tolerance(
        "algorithm",
        "algorithm",
        "the implemented parameter rule / step agrees with the paper's formula exactly "
        "(integers) or to IDENTITY_RTOL (reals), and the underlying check passed",
        "an algorithm is a specification: any deviation is a different algorithm",
    ),
}


def printed_half_unit(printed: str) -> float:
    """Half a unit of the last printed digit of ``printed`` (e.g. "-0.928" -> 5e-4, "1.1e5" -> 5e3).

    >>> printed_half_unit("-0.928")
    0.0005
    >>> printed_half_unit("31.30")
    0.005
    >>> printed_half_unit("1.1e5")
    5000.0
    >>> printed_half_unit("4")
    0.5
    """
    s = printed.strip().lower().replace("\u2212", "-")
    m = re.fullmatch(r"[-+]?(\d*)(?:\.(\d*))?(?:e([-+]?\d+))?%?", s)
    if not m or (m.group(1) == "" and not m.group(2)):
        raise ValueError(f"printed must be a decimal literal like '-0.928' or '1.1e5'; got {printed!r}")
    decimals = len(m.group(2) or "")
    exp = int(m.group(3) or 0)
    return 0.5 * 10.0 ** (exp - decimals)


@dataclass(frozen=True)
class Recomputed:
    """What the suite recomputes for one claim.

    value: the headline recomputed value (float, or bool/str for yes/no claims).
    methods: each independent method's value ({method name: value}); two or more for every
        number the paper prints.
    interval: (lo, hi) 95% interval for Monte-Carlo figures / fitted slopes.
    passed: for identity / inequality / assumption / algorithm checks: whether the
        underlying check passed (None = decided from ``value`` against ``paper_value``).
    detail: one or two sentences a referee could act on.
    settings: choices made where the paper is silent.
    inconclusive_reason: set when the paper leaves unspecified a setting that changes the result.
    """

    value: Any = None
    methods: Mapping[str, MethodValue] = field(default_factory=dict)
    interval: Optional[tuple[float, float]] = None
    passed: Optional[bool] = None
    detail: str = ""
    settings: Mapping[str, Any] = field(default_factory=dict)
    inconclusive_reason: Optional[str] = None


class AuditContext:
    """Run settings and a cache of expensive shared computations.

    mode: "quick" (default audit, <= 60 s on 2 cores) or "full" (paper scale).
    seed: root seed for every stochastic recomputation (numpy SeedSequence).
    dps: decimal digits for the mpmath reference methods (quick mode caps it, see ``mp_dps``).
    """

    QUICK_DPS_CAP = 20  # quick mode: 20 digits is ample for 3-4 printed digits and keeps mpmath fast

    def __init__(self, mode: str = "quick", seed: int = 0, dps: int = 30, parallel: bool = True) -> None:
        if mode not in ("quick", "full"):
            raise ValueError(f"mode must be 'quick' or 'full'; got {mode!r}")
        if not isinstance(seed, int) or seed < 0:
            raise ValueError(f"seed must be a non-negative integer; got {seed!r}")
        if not isinstance(dps, int) or dps < 10:
            raise ValueError(f"dps must be an integer >= 10; got {dps!r}")
        self.mode = mode
        self.seed = seed
        self.dps = dps
        self.cache: dict[Any, Any] = {}
        self.parallel = bool(parallel)
        self._futures: dict[Any, Any] = {}
        self._executor: Any = None

    def background(self, key: Any, fn: Callable[..., Any], *args: Any) -> None:
        """Start ``fn(*args)`` in one of two worker processes (the machine has 2 cores); a later
        ``cached(key, ...)`` waits for it instead of computing inline.  No-op when not parallel."""
        if not self.parallel or key in self.cache or key in self._futures:
            return
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        if self._executor is None:
            try:
                self._executor = ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("fork"))
            except (ValueError, OSError):  # no fork on this platform: compute inline later
                self.parallel = False
                return
        self._futures[key] = self._executor.submit(fn, *args)

    def close(self) -> None:
        """Shut down the background worker (pending work is cancelled)."""
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None
            self._futures.clear()

    @property
    def quick(self) -> bool:
        return self.mode == "quick"

    @property
    def mp_dps(self) -> int:
        """Precision used by the mpmath methods: ``dps`` in full mode, capped in quick mode."""
        return min(self.dps, self.QUICK_DPS_CAP) if self.quick else self.dps

    def cached(self, key: Any, fn: Callable[[], Any]) -> Any:
        """Return ``cache[key]``, computing it with ``fn()`` once; an exception is cached too."""
        if key not in self.cache and key in self._futures:
            try:
                self.cache[key] = ("ok", self._futures.pop(key).result())
            except Exception as exc:
                self.cache[key] = ("exc", exc)
        if key not in self.cache:
            try:
                self.cache[key] = ("ok", fn())
            except Exception as exc:  # re-raised for every claim that needs it
                self.cache[key] = ("exc", exc)
        tag, val = self.cache[key]
        if tag == "exc":
            raise val
        return val

    def settings(self) -> dict[str, Any]:
        return {"mode": self.mode, "seed": self.seed, "dps": self.dps, "mp_dps": self.mp_dps}


RecomputeFn = Callable[[AuditContext], Recomputed]


@dataclass(frozen=True)
class Claim:
    """One atomic claim of the paper.

    id: stable identifier from the paper's label or section ("sec6.setup.kstar.D2").
    ref: where the paper states it (section / label / equation).
    statement: one sentence.
    kind: identity | value | inequality | rate | assumption | algorithm.
    paper_value: what the PAPER says (float, "holds"/"fails", or None when it gives no number).
    printed: the number exactly as printed ("-0.928"), which fixes the printed digits.
    relation: for inequalities: the claimed relation of the recomputed value to paper_value
        ("<", "<=", ">", ">=").
    rule: key into :data:`TOLERANCES` (default: the kind).
    prefetch: proofs_checks suites this claim reads (started in a background process by the audit).
    section: the paper section group ("sec2", ..., "sec6", "appA", "appB", "SM1", ..., "tab").
    """

    id: str
    ref: str
    statement: str
    kind: str
    recompute: RecomputeFn = field(repr=False, compare=False)
    section: str = ""
    paper_value: PaperValue = None
    printed: Optional[str] = None
    relation: Optional[str] = None
    rule: str = ""
    prefetch: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"claim {self.id}: kind must be one of {KINDS}; got {self.kind!r}")
        if not self.rule:
            object.__setattr__(self, "rule", self.kind)
        if self.rule not in TOLERANCES:
            raise ValueError(f"claim {self.id}: rule must be one of {sorted(TOLERANCES)}; got {self.rule!r}")
        if TOLERANCES[self.rule].kind != self.kind:
            raise ValueError(f"claim {self.id}: rule {self.rule!r} belongs to kind {TOLERANCES[self.rule].kind!r}, not {self.kind!r}")
        if self.relation is not None and self.relation not in ("<", "<=", ">", ">="):
            raise ValueError(f"claim {self.id}: relation must be one of <, <=, >, >=; got {self.relation!r}")
        if self.kind == "inequality" and self.relation is None and self.paper_value is not None and not isinstance(self.paper_value, str):
            raise ValueError(f"claim {self.id}: a numeric inequality needs a relation")
        if self.printed is not None:
            printed_half_unit(self.printed)  # validates the literal
        if self.rule == "value" and (self.printed is None or not isinstance(self.paper_value, float)):
            raise ValueError(f"claim {self.id}: a printed value needs printed= and a float paper_value")

    @property
    def tolerance(self) -> Tolerance:
        return TOLERANCES[self.rule]

    def tolerance_text(self) -> str:
        t = self.tolerance
        if self.rule == "value" and self.printed is not None:
            return f"rounds to {self.printed} (|x - p| <= {printed_half_unit(self.printed):g}); {t.criterion}"
        return t.criterion


# ------------------------------------------------------------------ figure hooks
_FIGURE_HOOKS: dict[str, Callable[..., Any]] = {}


def register_figure(name: str, fn: Callable[..., Any]) -> None:
    """Register a figure hook ``fn(ctx: AuditContext, outdir: pathlib.Path) -> list[Path]``.

    Experiment modules call this at import; ``verify --figures DIR`` calls every hook.
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty string; got {name!r}")
    if not callable(fn):
        raise ValueError(f"fn must be callable; got {type(fn).__name__}")
    _FIGURE_HOOKS[name] = fn


def figure_hooks() -> dict[str, Callable[..., Any]]:
    """The registered figure hooks (name -> function), in registration order."""
    return dict(_FIGURE_HOOKS)


# ------------------------------------------------------------------ the registry
SECTION_ORDER: tuple[str, ...] = (
    "sec1", "tab", "sec2", "sec3", "sec4", "sec5", "sec6", "appA", "appB",
    "SM1", "SM2", "SM3", "SM4", "SM5", "SM6", "checks",
)


def all_claims() -> list[Claim]:
    """Every claim of the registry, ordered by paper section; ids are unique."""
    from verify.claims import collect

    claims = collect()
    seen: dict[str, Claim] = {}
    for c in claims:
        if c.id in seen:
            raise ValueError(f"duplicate claim id {c.id!r}")
        seen[c.id] = c
    order = {s: i for i, s in enumerate(SECTION_ORDER)}
    return sorted(claims, key=lambda c: order.get(c.section, len(order)))


def select_claims(patterns: Optional[list[str]] = None, claims: Optional[list[Claim]] = None) -> list[Claim]:
    """Claims whose id matches any of the fnmatch ``patterns`` (all when None/empty).

    Raises ValueError naming a pattern that matches nothing.
    """
    pool = all_claims() if claims is None else claims
    if not patterns:
        return list(pool)
    chosen: list[Claim] = []
    for p in patterns:
        hit = [c for c in pool if fnmatch.fnmatchcase(c.id, p)]
        if not hit:
            raise ValueError(f"--claim {p!r} matches no claim id (see --list)")
        for c in hit:
            if c not in chosen:
                chosen.append(c)
    return [c for c in pool if c in chosen]


def _isfinite(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)
