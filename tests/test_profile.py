"""verify --profile (verify/profile.py): the ten slowest claims and each section's share of the wall time."""

from __future__ import annotations

from verify.cli import main
from verify.model import Claim, Outcome
from verify.profile import profile, profile_text


def _outcome(cid: str, section: str, seconds: float) -> Outcome:
    c = Claim(id=cid, ref="", statement="", kind="value", paper_value=1.0, printed="1", section=section, recompute=lambda ctx: None)
    return Outcome(c, "confirmed", "", None, None, seconds)


def test_profile_orders_and_shares():
    outs = [_outcome(f"c{i}", "sec2" if i % 2 else "sec6", float(i)) for i in range(12)]
    p = profile(outs, wall=80.0)
    assert [r[0] for r in p.slowest] == [f"c{i}" for i in range(11, 1, -1)]  # ten, slowest first
    assert dict((s, t) for s, t, _ in p.sections) == {"sec6": 30.0, "sec2": 36.0}
    text = profile_text(outs, wall=80.0)
    assert "45.0%" in text and "37.5%" in text and "(other)" in text and "17.5%" in text


def test_cli_profile_flag(capsys):
    code = main(["--claim", "sm3.frullani", "--quiet", "--profile"])
    out = capsys.readouterr().out
    assert code in (0, 1)
    assert "slowest 1 claims:" in out and "sm3.frullani" in out and "share of the wall time by section:" in out
