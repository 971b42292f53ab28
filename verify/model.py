"""The claim model: what the paper says, how the suite recomputes it, and the verdict.

A :class:`Claim` is one atomic statement of the paper (a closed form, an inequality, a printed
number, an assumption it says its test densities satisfy, a step of an algorithm).
``paper_value`` holds what the PAPER says (paper numbers appear only in the claim modules of
:mod:`verify.claims`); ``recompute`` returns a :class:`Recomputed` from an :class:`AuditContext`.
The verdict (:class:`Outcome`) is decided by :func:`verify.judges.judge` from the tolerance rule
of the claim (:data:`verify.tolerances.TOLERANCES`, stated once, each with its reason).

This module depends only on :mod:`verify.tolerances`: the claims (:mod:`verify.claims`) and
their selection (:mod:`verify.selection`) sit above it.

Example
-------
>>> c = Claim(id="demo.pi", ref="SM3", statement="I_inf = pi", kind="identity",
...           paper_value=3.141592653589793, section="SM3",
...           recompute=lambda ctx: Recomputed(value=3.141592653589793, methods={"a": 3.141592653589793, "b": 3.141592653589793}))
>>> c.rule
'identity'
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Literal, Mapping, Optional, Union

from verify.tolerances import TOLERANCES, Tolerance, printed_half_unit

__all__ = [
    "KINDS",
    "VERDICTS",
    "FROM_QUOTE",
    "Kind",
    "Verdict",
    "Recomputed",
    "AuditContext",
    "Claim",
    "Outcome",
    "CheckNotFound",
    "RecomputeFn",
    "SECTION_ORDER",
]

Kind = Literal["identity", "value", "inequality", "rate", "assumption", "algorithm"]
Verdict = Literal["confirmed", "discrepancy", "inconclusive", "stale", "error"]
KINDS: tuple[str, ...] = ("identity", "value", "inequality", "rate", "assumption", "algorithm")
#: "stale": the claim's quote is not in the audited version of the paper (``verify --paper``)
VERDICTS: tuple[str, ...] = ("confirmed", "discrepancy", "inconclusive", "stale", "error")
#: ``printed=FROM_QUOTE``: the printed value (and paper_value) is read from the claim's quote at audit
#: time (:func:`verify.anchors.resolve`), never typed a second time
FROM_QUOTE = "<from quote>"

#: the paper's order of section groups (a claim's ``section``); claims are reported in this order
SECTION_ORDER: tuple[str, ...] = (
    "sec1", "tab", "sec2", "sec3", "sec4", "sec5", "sec6", "appA", "appB",
    "SM1", "SM2", "SM3", "SM4", "SM5", "SM6", "checks",
)



class CheckNotFound(LookupError):
    """A claim names a check that does not exist (a misspelled proofs_checks check name or ref):
    :func:`verify.audit.run_claim` gives verdict "error" with this message, which names it, and no traceback."""


PaperValue = Union[float, str, None]
MethodValue = Union[float, str]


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

    def started(self, key: Any) -> bool:
        """Whether ``key`` is being computed by a background worker (:meth:`background`)."""
        return key in self._futures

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
    paper_value: what the PAPER says (float, "holds"/"fails", or None when it gives no number);
        FROM_QUOTE: a bound the paper prints, read from the quote (``printed`` stays None).
    printed: the number exactly as printed ("-0.928"), which fixes the printed digits; FROM_QUOTE:
        read from the quote (its ``quote_pick``-th number token) when the claim is resolved against
        a version of the paper (:func:`verify.anchors.resolve`), paper_value then its value.
    relation: for inequalities: the claimed relation of the recomputed value to paper_value
        ("<", "<=", ">", ">=").
    rule: key into :data:`TOLERANCES` (default: the kind).
    prefetch: proofs_checks suites this claim reads (started in a background process by the audit).
    section: the paper section group ("sec2", ..., "sec6", "appA", "appB", "SM1", ..., "tab").
    quote: a verbatim (whitespace-normalized) substring of the paper's source, unique in it, holding
        the printed value or the stated property this claim judges (see :mod:`verify.paper`).
    quote_pick: which number of the quote is the printed value (0 = the first).
    quote_note: set when the quote is the nearest sentence rather than the claim's own words.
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
    quote: Optional[str] = None
    quote_pick: int = 0
    quote_note: str = ""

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
        if self.printed == FROM_QUOTE:
            return  # validated when resolved against the paper's text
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



@dataclass(frozen=True)
class Outcome:
    """The verdict on one claim: ``verdict`` in :data:`VERDICTS`, a referee-ready ``detail``, the
    :class:`Recomputed` it was judged from (None when the check could not run), the ``difference``
    recomputed - paper, the wall time and, for a check that raised, its traceback.

    For a discrepancy, :mod:`verify.findings` sets ``severity`` (one of
    :data:`verify.findings.SEVERITIES`), ``correction`` (what a referee can paste) and ``cause`` (an id
    shared by every claim that follows from the same error of the paper); ``certified`` and
    ``enclosure`` carry a rigorous Arb enclosure of the recomputed value where one exists, and
    ``certified_reason`` says what it was compared with or why there is none (:mod:`verify.certify`)."""

    claim: Claim
    verdict: str
    detail: str
    recomputed: Optional[Recomputed] = None
    difference: Optional[float] = None
    seconds: float = 0.0
    traceback: str = ""
    severity: Optional[str] = None
    correction: Optional[str] = None
    cause: Optional[str] = None
    certified: Optional[bool] = None
    enclosure: Optional[tuple[float, float]] = None
    certified_reason: Optional[str] = None
