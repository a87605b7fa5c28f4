"""The velocity-estimate parts of the report's protocol sections: the rule and the filter
each design got, the filter study (a table per tier) and its conclusions, all generated
from ``metrics.json`` (``comparison.velocity_filter``, ``comparison.<tier>.<design>.
velocity_filter_s``, ``comparison.shared_filter`` and ``comparison.velocity_filter_study``).
"""

import numpy as np

from ._format import g as _g

__all__ = ["velocity_rule_text", "filter_study_text", "filter_fairness_text"]

_TIERS = ("bounds_only", "nominal_model")


def _ran(d):
    return bool(d.get("available")) and not d.get("failed")


def _ms(tau):
    return "—" if tau is None else _g(1e3 * float(tau))


def velocity_rule_text(c):
    """The velocity rule and the filter of every design per tier (protocol section)."""
    vf = c.get("velocity_filter")
    if not vf:
        return []
    L = [
        "**The velocity estimate is part of the protocol.**  "
        f"{vf['rule']}  The filters this gives (`comparison.<tier>.<design>.velocity_filter_s`"
        "; the rule's only input is the design's fastest pole, so designs of equal "
        "bandwidth get equal filters and a slower design a slower one):\n",
        "| design | tier | fastest pole \\|p_fast\\| (1/s) | τ_v (ms) | filter pole (1/s) | "
        "k·\\|p_fast\\| (1/s) |",
        "|---|---|---|---|---|---|",
    ]
    k = float(vf["separation"])
    for tier in _TIERS:
        for name, d in c.get(tier, {}).items():
            if not d.get("available"):
                continue
            fast = d.get("fastest_pole")
            p = None if fast is None else abs(complex(*fast))
            tau = d.get("velocity_filter_s")
            pole = "—" if tau is None else _g(-1.0 / tau)
            kp = "—" if p is None or tau is None else _g(k * p)
            note = "" if tau is not None else f" ({d.get('velocity_filter', '')})"
            L.append(f"| `{name}`{note} | {tier} | {_g(p)} | {_ms(tau)} | {pole} | {kp} |")
    L.append("")
    return L


def _key(tau):
    """A time constant as a table key (equal to 6 digits: the rule's 1/(k|p|) of equal
    poles differs in the last bits)."""
    return float(f"{float(tau):.6g}")


def _study_rows(pts):
    return {_key(p["tau_s"]): p for p in pts if not p.get("failed")}


def _cell(p):
    """``max tracking error / chattering`` of a point of the filter study."""
    if p.get("failed"):
        return "failed"
    return f"{_g(p['max_tracking_error_rad'])} / {_g(p['chattering'])}"


#: A change of the tracking error below this fraction is "no growth" in the conclusions.
_GROWS = 0.05


def _ratio(a, b):
    return float(a) / max(float(b), 1e-300)


def _equal_filter(study):
    """At every time constant all designs of the study share: ``(tau, quietest, loudest,
    max/min chattering)``."""
    rows = {n: _study_rows(p) for n, p in study.items()}
    if len(rows) < 2:
        return []
    out = []
    for t in sorted(set.intersection(*(set(r) for r in rows.values()))):
        tv = {n: r[t]["chattering"] for n, r in rows.items()}
        lo, hi = min(tv, key=tv.get), max(tv, key=tv.get)
        out.append((t, lo, hi, _ratio(tv[hi], tv[lo])))
    return out


def filter_study_text(c):
    """The filter study: a table per tier (tracking error and chattering per ``tau_v``)
    and the conclusions generated from it."""
    fs = c.get("velocity_filter_study")
    vf = c.get("velocity_filter", {})
    if not fs:
        return []
    L = ["### The velocity filter: shared against per design, and the filter study\n"]
    L.append(
        "The headline tables above give each design its own filter by the rule; the "
        f"*shared-filter* tables (after them) run the same designs with one filter for all "
        f'(τ = {_ms(vf.get("shared_tau_s"))} ms: the "same sensors" reading).  The filter '
        "study runs every design that reads a velocity over a grid of τ_v (grid "
        + (
            ", ".join(_ms(t) for t in vf.get("grid_s", [])) + " ms"
            if vf.get("grid_s")
            else "empty in this run"
        )  # fmt: skip
        + ", plus the rule's and the shared τ): each cell is max tracking error e (rad) / "
        "chattering TV (TV(u)/T, N m/s), the rule's choice in **bold** (its τ_v first), the "
        "shared filter in *italic* "
        "(`comparison.velocity_filter_study.<tier>.<design>`).\n"
    )
    for tier in _TIERS:
        study = fs.get(tier, {})
        if not study:
            continue
        grid = [_key(t) for t in vf.get("grid_s", [])]
        L.append(f"Tier `{tier}`, realistic hardware:\n")
        L.append("| design | rule: τ_v (ms), e / TV | shared τ = "
                 f"{_ms(vf.get('shared_tau_s'))} ms |"
                 + "".join(f" τ_v = {_ms(t)} ms |" for t in grid))  # fmt: skip
        L.append("|---|---|---|" + "---|" * len(grid))
        for name, pts in study.items():
            by = {_key(p["tau_s"]): p for p in pts}
            rule = next((p for p in pts if p.get("chosen_by_rule")), None)
            shared = next((p for p in pts if p.get("shared")), None)
            cells = [
                "" if rule is None else f"{_ms(rule['tau_s'])}: **{_cell(rule)}**",
                "" if shared is None else f"*{_cell(shared)}*",
                *(_cell(by[t]) if t in by else "" for t in grid),
            ]
            L.append(f"| `{name}` | " + " | ".join(cells) + " |")
        L.append("")
        L.append(_study_conclusions(c, tier, study))
    return L


def _study_conclusions(c, tier, study):
    """What the filter study of one tier shows (generated)."""
    parts = []
    falls, grows = [], []
    for name, pts in study.items():
        ok = [p for p in pts if not p.get("failed")]
        if len(ok) >= 2:
            lo, hi = ok[0], ok[-1]
            falls.append(_ratio(lo["chattering"], hi["chattering"]))
            grows.append((name, _ratio(hi["max_tracking_error_rad"],
                                       lo["max_tracking_error_rad"])))  # fmt: skip
    if falls:
        up = [n for n, r in grows if r > 1.0 + _GROWS]
        down = [n for n, r in grows if r <= 1.0 + _GROWS]
        t0 = min(p["tau_s"] for pts in study.values() for p in pts)
        t1 = max(p["tau_s"] for pts in study.values() for p in pts)
        parts.append(
            "from each design's fastest to its slowest filter of the study (τ_v between "
            f"{_ms(t0)} and {_ms(t1)} ms) the chattering falls {_g(min(falls))}× to "
            f"{_g(max(falls))}×"
            + (
                f"; the max tracking error grows (by more than {_GROWS:.0%}) for "
                + ", ".join(f"`{n}` ({_g(r)}×)" for n, r in grows if n in up)
                if up
                else ""
            )
            + (
                "; it does not grow for "
                + ", ".join(f"`{n}` ({_g(r)}×)" for n, r in grows if n in down)  # fmt: skip
                if down
                else ""
            )
            + (
                ": a slower filter trades accuracy for quiet torque along each design's curve"
                if up
                else ": over this range the slower filter costs no accuracy"
            )
        )
    eq = _equal_filter(study)
    if eq:
        quiet = {lo for _, lo, _, _ in eq}
        loud = {hi for _, _, hi, _ in eq}
        parts.append(
            "with an equal filter for all ("
            + ", ".join(f"τ_v = {_ms(t)} ms: {_g(r)}×" for t, _, _, r in eq)
            + ") the designs' chattering spans the factor given, "
            + (
                f"quietest `{next(iter(quiet))}`" if len(quiet) == 1
                else "quietest " + ", ".join(f"`{lo}` at τ_v = {_ms(t)} ms" for t, lo, _, _ in eq)
            )
            + (
                f", loudest `{next(iter(loud))}`" if len(loud) == 1
                else ", loudest " + ", ".join(f"`{hi}` at τ_v = {_ms(t)} ms" for t, _, hi, _ in eq)
            )
            + (" at every one" if len(eq) > 1 and len(quiet) == len(loud) == 1 else "")
        )  # fmt: skip
    lqg = c.get(tier, {}).get("lqg", {})
    if _ran(lqg):
        best = None
        for name, pts in study.items():
            for p in pts:
                quieter = best is None or p["chattering"] < best[1]["chattering"]
                if not p.get("failed") and quieter:
                    best = (name, p)
        if best is not None:
            n, p = best
            parts.append(
                f"the quietest velocity-reading run of the study (`{n}` at τ_v = "
                f"{_ms(p['tau_s'])} ms: {_g(p['chattering'])} N m/s, max tracking error "
                f"{_g(p['max_tracking_error_rad'])} rad) still chatters "
                f"{_g(_ratio(p['chattering'], lqg['chattering']))}× more than the LQG "
                f"({_g(lqg['chattering'])} N m/s, {_g(lqg['max_tracking_error_rad'])} rad), "
                "which reads no velocity"
            )
    if not parts:
        return ""
    return f"Conclusions of the filter study, `{tier}` (generated): " + "; ".join(parts) + ".\n"


def filter_fairness_text(c):
    """The velocity estimate in the answer to "is it fair?" (generated from the records)."""
    shared = c.get("shared_filter", {})
    vf = c.get("velocity_filter")
    if not vf or not shared:
        return (
            "The velocity estimate is one filter for every design (no per-design rule in "
            "these metrics)."
        )
    out = []
    for tier in _TIERS:
        recs, sh = c.get(tier, {}), shared.get(tier, {})
        rows = []
        for name, d in recs.items():
            s = sh.get(name, {})
            if not (_ran(d) and _ran(s)) or d.get("velocity_filter_s") is None:
                continue
            rows.append(
                f"`{name}` τ_v = {_ms(d['velocity_filter_s'])} ms, chattering "
                f"{_g(d['chattering'])} against {_g(s['chattering'])} N m/s with the shared "
                f"filter (max tracking error {_g(d['max_tracking_error_rad'])} against "
                f"{_g(s['max_tracking_error_rad'])} rad)"
            )
        taus = {_ms(d["velocity_filter_s"]) for d in recs.values()
                if _ran(d) and d.get("velocity_filter_s") is not None}  # fmt: skip
        if rows:
            out.append(
                f"*{tier}*: "
                + "; ".join(rows)
                + (
                    f" ({len(taus)} different filters at the printed precision: "
                    + ", ".join(f"{t} ms" for t in sorted(taus, key=float))
                    + ")"
                    if len(taus) > 1
                    else " (one filter: equal bandwidths give equal filters)"
                )
            )
    chat = [
        _ratio(d["chattering"], shared[t][n]["chattering"])
        for t in _TIERS
        for n, d in c.get(t, {}).items()
        if _ran(d)
        and n in shared.get(t, {})
        and _ran(shared[t][n])
        and d.get("velocity_filter_s") is not None
    ]
    head = (
        "The velocity estimate is part of the protocol: every design that reads q' gets "
        f"its own filter by one rule (τ_v = max(Ts, 1/(k·|p_fast|)), k = {_g(vf['separation'])}, "
        "from its own poles, chosen before any run)"
    )
    if chat:
        head += (
            f"; against one shared filter the chattering changes by a factor "
            f"{_g(float(np.min(chat)))} to {_g(float(np.max(chat)))}"
        )
    return head + ".  " + ".  ".join(out) + "." + _filter_against_design(c)


def _filter_against_design(c):
    """Which moves the chattering more in the filter study: the filter or the design."""
    fs = c.get("velocity_filter_study", {})
    spread, swing = [], []
    for tier in _TIERS:
        study = fs.get(tier, {})
        spread += [r for _, _, _, r in _equal_filter(study)]
        for pts in study.values():
            ok = [p for p in pts if not p.get("failed")]
            if len(ok) >= 2:
                swing.append(_ratio(ok[0]["chattering"], ok[-1]["chattering"]))
    if not spread or not swing:
        return ""
    lo, hi = min(swing), max(spread)
    verdict = (
        "the velocity filter moves the chattering more than the choice of design does: "
        "the chattering column measures the velocity estimate at least as much as the law, "
        "and the designs are compared at the filter the rule gives each"
        if lo > hi
        else "the choice of design moves the chattering at least as much as the filter does"
    )
    return (
        f"  In the filter study one design's chattering changes {_g(lo)}× or more over the "
        f"filters studied, while at an equal filter the designs that read q' differ by at most "
        f"{_g(hi)}× (the LQG, which reads none, is outside this span: below): " + verdict + "."
    )
