"""The report of ``verify channel``: its JSON form (written by :mod:`verify.serialize`, the serializer of
the audit's report too), the terminal summary and the Markdown report.

Example
-------
>>> from verify.channel.analysis import analyze
>>> from verify.channel.source import build_channel
>>> print(summary_text(analyze(build_channel("uniform:0.5,1.5"), 1e-2)).splitlines()[0])
verify channel: uniform:0.5,1.5  ->  uniform@[0.5,1.5] on [0.5, 1.5] (uniform family (parameters exactly as typed))
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from verify import serialize
from verify.channel.analysis import ChannelReport
from verify.serialize import json_tree, package_versions

__all__ = ["to_json_dict", "write_json", "summary_text", "write_markdown"]


def to_json_dict(rep: ChannelReport) -> dict:
    """The report as plain JSON data (written with sorted keys by :func:`write_json`)."""
    from verify import __version__

    ch, rho, ks, c = rep.channel, rep.channel.density, rep.k_star, rep.constants
    a = rho.assumptions()
    return json_tree({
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
    serialize.write_json(to_json_dict(rep), path)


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
