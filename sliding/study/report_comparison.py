"""The protocol sections of the study's report (``report.md``): the comparison protocol
and the comparison under it (tables of both information tiers, realistic and ideal
hardware, the compliant contact), their conclusions generated from ``metrics.json``.
"""

import numpy as np

from ._format import c as _c
from ._format import g as _g
from ._format import img as _img
from .report_velocity import filter_fairness_text, filter_study_text, velocity_rule_text

__all__ = [
    "section_protocol",
    "section_protocol_comparison",
    "plural",
    "span_text",
    "span_value",
    "ranked_text",
    "TIE_RELATIVE",
]

# --------------------------------------------------------------------------- the protocol

#: The columns of a tier's table: header, key, key of the same force in N (or None).
_CMP_COLS = (
    ("max tracking error (rad)", "max_tracking_error_rad", None),
    ("final force error λ (N/m) [normal force, N]", "final_force_error",
     "final_normal_force_error_N"),
    ("peak force λ (N/m) [N]", "peak_force", "peak_normal_force_N"),
    ("max torque (N m)", "max_torque", None),
    ("chattering TV(u)/T (N m/s)", "chattering", None),
)  # fmt: skip
#: The realistic tables' first force column: the window statistic (the final sample of a
#: quantized run is not robust).
_WINDOW_COL = ("RMS force error λ, last {w} s (N/m) [N]", "force_error_window_rms",
               "force_error_window_rms_N")  # fmt: skip


def _cols(recs):
    """The columns of a tier's table: the realistic ones lead with the window statistic."""
    ran = [d for d in recs.values() if d.get("available") and not d.get("failed")]
    if any(d.get("hardware") == "realistic" for d in ran) and all(
        "force_error_window_rms" in d for d in ran
    ):
        w = _g(ran[0].get("force_window_s"))
        return (_CMP_COLS[0], (_WINDOW_COL[0].format(w=w), *_WINDOW_COL[1:]), *_CMP_COLS[1:])
    return _CMP_COLS


#: Relative tie of the generated rankings: values within this fraction of the best (or
#: within one encoder count, for the tracking error with realistic hardware) are reported
#: as tied, not ranked.
TIE_RELATIVE = 0.05


def plural(n, one, many=None):
    """``"1 sample"``, ``"2 samples"``: the count and the word in its number."""
    return f"{n} {one if n == 1 else (many or one + 's')}"


def span_text(lo, hi, unit):
    """``"lie between lo and hi unit"``, or ``"are all lo unit"`` when the two agree at the
    printed precision."""
    if _g(lo) == _g(hi):
        return f"are all {_g(lo)} {unit}"
    return f"lie between {_g(lo)} and {_g(hi)} {unit}"


def span_value(lo, hi, unit):
    """``"from lo to hi unit"``, or ``"lo unit for every design"`` when the two agree at
    the printed precision."""
    if _g(lo) == _g(hi):
        return f"{_g(lo)} {unit} for every design"
    return f"from {_g(lo)} to {_g(hi)} {unit}"


def ranked_text(ran, key, what, unit, extreme="smallest", count=None):
    """The best design by ``key`` and the designs tied with it (within
    :data:`TIE_RELATIVE` or within ``count``, one encoder count), generated."""
    pick = min if extreme == "smallest" else max
    best = pick(ran, key=lambda n: ran[n][key])
    v0 = ran[best][key]
    tol = max(TIE_RELATIVE * abs(v0), count or 0.0)
    ties = [n for n in ran if n != best and abs(ran[n][key] - v0) <= tol]
    text = f"the {extreme} {what} is `{best}`'s ({_g(v0)} {unit})"
    if ties:
        why = f"{TIE_RELATIVE:.0%}" + (f" or one encoder count ({_g(count)} {unit})"
                                        if count else "")  # fmt: skip
        text += (f", tied within {why} with " + ", ".join(
            f"`{n}` ({_g(ran[n][key])})" for n in ties)
            + ": no ranking among them at this resolution")  # fmt: skip
    return text


def _cell(d, key, key_n):
    text = _g(d.get(key))
    if key_n and d.get(key_n) is not None:
        text += f" [{_g(d[key_n])}]"
    return text


def _hardware_dynamics(recs):
    """The hardware's own dynamics of a realistic tier (one sentence, from the records)."""
    hw = next((d["hardware_poles"] for d in recs.values() if d.get("hardware_poles")), None)
    if not hw:
        return ""
    poles = ", ".join(f"the {p['what']} (pole {p['pole']:.0f} 1/s, Ts·|p| = "
                      f"{_g(p['Ts_times_pole'])})" for p in hw["poles"]
                      if p["what"] != "velocity filter")  # fmt: skip
    taus = {f"{d['velocity_filter_s']:.6g}" for d in recs.values()
            if d.get("velocity_filter_s") is not None}  # fmt: skip
    if len(taus) == 1:
        vel = (f"the velocity filter (pole {-1.0 / float(next(iter(taus))):.0f} 1/s, "
               f"τ = {_g(1e3 * float(next(iter(taus))))} ms, the same for every design "
               "that reads q'), ")  # fmt: skip
    else:
        none = [f"`{n}`" for n, d in recs.items()
                if d.get("hardware_poles") and d.get("velocity_filter_s") is None]  # fmt: skip
        vel = ("its own velocity filter (pole −1/τ_v, the τ_v column"
               + (f"; {', '.join(none)} {'reads' if len(none) == 1 else 'read'} no velocity"
                  if none else "")
               + ") and, ") if taus else ""  # fmt: skip
    return (
        "The poles and Ts·|p_fast| columns are each design's own closed loop.  Every "
        f"realistic loop also contains {vel}equally for every design, {poles} and "
        f"{plural(hw['delay_samples'], 'sample')} of computation delay (`hardware_poles` of each "
        'record; `loop_Ts_times_fastest` is the larger of the two, column "with '
        "hardware\").  Force floor: the force sensor's bias is "
        f"{_g(hw['force_bias'])} N/m; a design with integral force action drives the "
        "*measured* force to λ_d, so the true force stays off by the bias.\n"
    )


def _poles_text(rec):
    poles = rec.get("dominant_poles") or []
    return ", ".join(_c(z) for z in poles) or "n/a"


def section_protocol(m, figs, config):
    """The comparison protocol, stated before any comparison."""
    L = []
    a = L.append
    c = m["comparison"]
    a("## The comparison protocol (read this first)\n")
    a(
        "Every comparison below is made under one protocol, enforced in code "
        "(`sliding.study.comparison`, its registry of designs) and written into "
        "`metrics.json` as `comparison.protocol`:\n"
    )
    a(f"> {c['protocol']}\n")
    a(
        f"The rule's ratio is r = Ts·max|p| of the PD = {_g(c['rate_rule'])}.  The SMC meets it "
        "through its boundary layer: inside the layer the paper's law with ε = 0.05 (the "
        "design labelled *SMC (paper eps = 0.05)* in the reproduction sections and the "
        "top-level `smc` keys of `metrics.json`) has "
        "the poles "
        f"{', '.join(_c(z) for z in c['smc_paper_epsilon']['poles'])} 1/s "
        f"(Ts·|p| = {_g(c['smc_paper_epsilon']['Ts_times_fastest'])}), so the paper's "
        "ε was not tuned for 1 kHz, and the sweep's chattering blow-ups (section 7) happen "
        "with this ε (the sweep does not run the SMC with ε by the rate rule, so whether "
        "that ε removes them is not tested there).  In the protocol tables the SMC is "
        "*SMC (eps by the rate rule)*, "
        "its ε given per tier.  The sweep "
        "(section 7) keeps the paper's gains: it measures the published design's robustness, "
        "not the protocol's.\n"
    )
    L += velocity_rule_text(c)
    return L


def _fair_answer(m):
    """ "Is it fair?", answered from the records (not prose fixed in advance)."""
    c = m["comparison"]
    r = c["rate_rule"]
    out = []
    for tier in ("bounds_only", "nominal_model"):
        recs = c[tier]
        ran = {n: d for n, d in recs.items() if d.get("available") and not d.get("failed")}
        missing = {n: d.get("reason", d.get("error")) for n, d in recs.items() if n not in ran}
        rates = {n: d.get("Ts_times_fastest") for n, d in ran.items()}
        over = {n: v for n, v in rates.items() if v is not None and v > 1.05 * r}
        hw = {d.get("hardware") for d in recs.values()}
        text = (f"*{tier}*: {len(ran)} of {len(recs)} designs ran with the same information, "
                "sampling, first force reading and hardware (" + ", ".join(
                    sorted(str(h) for h in hw)) + ": the same torque limits, encoder, force "
                "sensor, delay and friction for all, the velocity estimate by one "
                "rule)")  # fmt: skip
        if over:
            text += ("; bandwidth **not** matched for " + ", ".join(
                f"{n} (Ts·|p| = {_g(v)} > r = {_g(r)})" for n, v in over.items()))  # fmt: skip
        else:
            text += f"; every fastest pole meets Ts·|p| ≤ {_g(r)} (within 5 %)"
        hwp = next((d["hardware_poles"] for d in ran.values() if d.get("hardware_poles")), None)
        if hwp:
            text += (" (the designs' own poles; the hardware adds Ts·|p| up to "
                     f"{_g(hwp['Ts_times_fastest'])} and {plural(hwp['delay_samples'], 'sample')}"
                     " of delay to every loop alike)")  # fmt: skip
        if missing:
            text += "; not run: " + "; ".join(f"{n} ({why})" for n, why in missing.items())
        text += _information_text(c, ran) + _bandwidth_text(ran, r)
        out.append(text + ".")
    return out


def _information_text(c, ran):
    """What each design knew against the true plant (from the records)."""
    plant = c.get("plant_alpha")
    if not plant:
        return ""
    plant = np.asarray(plant, dtype=float)
    models = {n: np.asarray(d["alpha_hat"], dtype=float) for n, d in ran.items()
              if d.get("alpha_hat") is not None}  # fmt: skip
    if not models:
        return ""
    err = {n: float(np.max(np.abs(v - plant) / np.abs(plant))) for n, v in models.items()}
    groups = {}
    for n, v in models.items():
        groups.setdefault(tuple(np.round(v, 12)), []).append(n)
    text = "; the true plant is α = (" + ", ".join(_g(v) for v in plant) + ")"
    if len(groups) == 1:
        e = next(iter(err.values()))
        text += (", every design's model is (" + ", ".join(_g(v) for v in models[next(iter(
            models))]) + ")" + (": **no parameter error** in this tier (an exact model), so "
                                "it measures the implementation, not robustness" if e == 0.0
                                else f", largest relative parameter error {_g(e)}"))  # fmt: skip
        return text
    parts = []
    for v, names in groups.items():
        bound = [ran[n].get("alpha_bound") for n in names if ran[n].get("alpha_bound")]
        who = ", ".join(f"`{n}`" for n in names)
        parts.append(f"{who} use α̂ = (" + ", ".join(_g(x) for x in v) + ")"
                     + (f" with the bounds ᾱ = ({', '.join(_g(x) for x in bound[0])})"
                        if bound else "")
                     + f" (largest relative error {_g(err[names[0]])})")  # fmt: skip
    return (
        text
        + "; the information is **not symmetric**: "
        + "; ".join(parts)
        + " (an SMC given the box centre as α̂ with half-width bounds was not run)"
    )


def _bandwidth_text(ran, r):
    """The rule caps the fastest pole; the dominant poles it leaves (from the records)."""
    rates = [d["Ts_times_fastest"] for d in ran.values() if d.get("Ts_times_fastest")]
    slow = {n: min(abs(complex(*z)) for z in d["dominant_poles"]) for n, d in ran.items()
            if d.get("dominant_poles")}  # fmt: skip
    if not rates or not slow:
        return ""
    lo_n, hi_n = min(slow, key=slow.get), max(slow, key=slow.get)
    loops = {round(float(d["loop_Ts_times_fastest"]), 3) for d in ran.values()
             if d.get("loop_Ts_times_fastest") is not None}  # fmt: skip
    text = (
        f"; the rule is a cap, not a match: Ts·|p_fast| runs from {_g(min(rates))} to "
        f"{_g(max(rates))} (≤ r = {_g(r)}) and the slowest dominant pole from "
        f"{_g(-slow[lo_n])} 1/s (`{lo_n}`) to {_g(-slow[hi_n])} 1/s (`{hi_n}`), so the "
        "designs' bandwidths differ (the Pareto figure puts accuracy against effort)"
    )
    if len(loops) == 1:
        text += (
            f'; the "with hardware" column is {_g(next(iter(loops)))} for every design '
            "(the force-sensor lag dominates it), so it does not separate them"
        )
    return text


def _tier_table(a, recs, tier, what):
    """The table of one tier and its generated conclusions."""
    a(f"### Tier `{tier}`, {what}\n")
    cols = _cols(recs)
    hw = _hardware_dynamics(recs)
    if hw:
        a(hw)
    extra = " | with hardware | τ_v (ms)" if hw else ""
    n_extra = 5 if hw else 3
    a("| design | " + " | ".join(h for h, *_ in cols)
      + " | design's dominant poles (1/s) | Ts·\\|p_fast\\| (design)" + extra
      + " | ε |")  # fmt: skip
    a("|---|" + "---|" * (len(cols) + n_extra))
    for name, d in recs.items():
        if not d.get("available"):
            a(f"| {d['label']} (`{name}`) | " + " | ".join("—" for _ in cols)
              + f" | {d['reason']} |" + " — |" * (n_extra - 1))  # fmt: skip
            continue
        if d.get("failed"):
            a(f"| {d['label']} (`{name}`) | failed at t = {_g(d.get('failed_at_s'))} s: "
              f"{d['error']} |" + " |" * (len(cols) + n_extra - 1))  # fmt: skip
            continue
        tau = d.get("velocity_filter_s")
        loop = (f" | {_g(d.get('loop_Ts_times_fastest'))} | "
                f"{'none' if tau is None else _g(1e3 * tau)}") if hw else ""  # fmt: skip
        a(f"| {d['label']} (`{name}`) | " + " | ".join(_cell(d, k, kn) for _, k, kn in cols)
          + f" | {_poles_text(d)} | {_g(d.get('Ts_times_fastest'))}{loop} | "
          f"{_g(d.get('epsilon'))} |")  # fmt: skip
    a("")
    ran = {n: d for n, d in recs.items() if d.get("available") and not d.get("failed")}
    if ran and hw:
        _realistic_conclusions(a, ran, tier, what)
    elif ran:
        best = min(ran, key=lambda n: ran[n]["max_tracking_error_rad"])
        worst = max(ran, key=lambda n: ran[n]["max_tracking_error_rad"])
        rank = ranked_text(ran, "max_tracking_error_rad", "tracking error", "rad")
        scale = max(1.0, max(abs(d["final_force_error"]) for d in ran.values()))
        regulated = [n for n, d in ran.items() if d["final_force_error"] <= 1e-6 * scale
                     * 10]  # fmt: skip
        not_reg = [n for n in ran if n not in regulated]
        ratio = ran[worst]["max_tracking_error_rad"] / max(
            ran[best]["max_tracking_error_rad"], 1e-300
        )
        a(f"Conclusions for `{tier}`, {what} (generated from the table): {rank}; the "
          f"largest `{worst}`'s ({_g(ran[worst]['max_tracking_error_rad'])} rad, "
          f"{_g(ratio)}"
          "× more); the force error vanishes at the end of the run for "
          + (", ".join(f"`{n}`" for n in regulated) or "no design")
          + (" and stays for " + ", ".join(
              f"`{n}` ({_g(ran[n]['final_force_error'])} N/m)" for n in not_reg)
             if not_reg else "")
          + f"; {_torque_and_chattering(ran)}.\n")  # fmt: skip


def _torque_and_chattering(ran, limits=""):
    """The span of the peak torques (with ``limits`` after it) and the quietest and the
    loudest design by TV(u)/T, as one clause of the generated conclusions."""
    lo = min(d["max_torque"] for d in ran.values())
    hi = max(d["max_torque"] for d in ran.values())
    quiet = min(ran, key=lambda n: ran[n]["chattering"])
    loud = max(ran, key=lambda n: ran[n]["chattering"])
    return (f"the peak torques {span_text(lo, hi, 'N m')}{limits}; the chattering TV(u)/T "
            f"ranges from `{quiet}`'s {_g(ran[quiet]['chattering'])} to `{loud}`'s "
            f"{_g(ran[loud]['chattering'])} N m/s")  # fmt: skip


def _realistic_conclusions(a, ran, tier, what):
    """The generated conclusions of a realistic tier: force errors by the window RMS,
    measured against the sensor bias."""
    worst = max(ran, key=lambda n: ran[n]["max_tracking_error_rad"])
    hwp = next(d["hardware_poles"] for d in ran.values())
    bias = hwp["force_bias"]
    rank = ranked_text(ran, "max_tracking_error_rad", "tracking error", "rad",
                       count=hwp.get("encoder_step_rad"))  # fmt: skip
    w = _g(next(iter(ran.values()))["force_window_s"])
    floor = [n for n, d in ran.items() if d["force_error_window_rms"] <= 2.0 * bias]
    above = [n for n in ran if n not in floor]
    a(
        f"Conclusions for `{tier}`, {what} (generated from the table): {rank}; the "
        f"largest `{worst}`'s ({_g(ran[worst]['max_tracking_error_rad'])} rad); the RMS force "
        f"error over the last {w} s is at most twice the sensor bias ({_g(bias)} N/m, the "
        "floor of a regulated measured force) for "
        + (
            ", ".join(f"`{n}` ({_g(ran[n]['force_error_window_rms'])})" for n in floor)
            or "no design"
        )
        + (
            "; above it for "
            + ", ".join(
                f"`{n}` ({_g(ran[n]['force_error_window_rms'])} N/m, "
                f"{_g(ran[n].get('force_error_window_rms_N'))} N)"
                for n in above
            )
            if above
            else ""
        )
        + f"; {_torque_and_chattering(ran, _limits_text(ran))}.{_rest_text(ran, hwp)}\n"
    )


def _rest_text(ran, hwp):
    """The torque at rest over the last window (the limit cycle of the quantized loop),
    from the records."""
    recs = {n: d for n, d in ran.items() if "window_torque_peak_to_peak" in d}
    if not recs:
        return ""
    w = _g(next(iter(recs.values()))["force_window_s"])
    reads = {n: d for n, d in recs.items() if d.get("velocity_filter_s") is not None}
    other = {n: d for n, d in recs.items() if n not in reads}

    def pp(group):
        return [max(d["window_torque_peak_to_peak"]) for d in group.values()]

    def share(group):
        return [d["window_chattering_share"] for d in group.values()]

    if not reads:
        return ""
    p_, s_ = pp(reads), share(reads)
    text = (f"  At rest on the final set point (the last {w} s) the torques of the designs "
            f"that read q' still move: peak-to-peak {span_value(min(p_), max(p_), 'N m')} "
            f"(largest joint), {span_value(100 * min(s_), 100 * max(s_), '%')} of their "
            "TV(u) falls in that window")  # fmt: skip
    if other:
        text += (", against " + ", ".join(
            f"`{n}` {_g(max(d['window_torque_peak_to_peak']))} N m, "
            f"{_g(100 * d['window_chattering_share'])} %" for n, d in other.items())
            + " (no velocity read)")  # fmt: skip
    step = hwp.get("encoder_step_rad")
    text += (
        ": consistent with a limit cycle of the quantized loop (angles read in steps of "
        "one encoder "
        f"count, {_g(step)} rad, differentiated by the velocity filter and multiplied "
        "by the gains), which the chattering column includes"
        if step
        else ""
    )
    return text + "."


def _limits_text(ran):
    """Whether the actuator's torque and rate limits bind (from the records)."""
    recs = [d for d in ran.values() if "torque_limit_fraction" in d]
    if not recs:
        return ""
    tl = recs[0]["torque_limit_Nm"]
    ft = max(d["torque_limit_fraction"] for d in recs)
    fr = max(d.get("rate_limit_fraction", 0.0) for d in recs)
    peak = max(d["peak_torque_over_limit"] for d in recs)
    if ft == 0.0 and fr == 0.0:
        return (f" (at most {_g(100 * peak)} % of the {_g(tl)} N m limit: neither the torque "
                "nor the rate limit binds in any sample)")  # fmt: skip
    return (
        f" (the largest fraction of samples at the {_g(tl)} N m limit is {_g(ft)}, at "
        f"the rate limit {_g(fr)}; `torque_limit_fraction`, `rate_limit_fraction`)"
    )


def _compliant_table(a, comp):
    a(f"### Compliant contact (tier `{comp['tier']}`, {comp['hardware']} hardware, "
      f"{_g(comp['t_final'])} s)\n")  # fmt: skip
    a(f"Environment: Cartesian stiffness {_g(comp['stiffness_N_per_m'])} N/m (k = "
      f"{_g(comp['stiffness_psi'])} N/m³, λ in N/m per m² of ψ, ψ = x² + y² − r², |∇ψ| = "
      f"2r), damping ratio {_g(comp['damping_ratio'])} at the final set point (d = "
      f"{_g(comp['damping_psi'])} N s/m³); "
      "one-sided: λ ≥ 0, loss of contact counted (samples with λ = 0).\n")  # fmt: skip
    ok = [d for d in comp["designs"].values() if _ok(d)]
    if ok:
        mfe = [d["max_force_error"] for d in ok]
        pk = [d["peak_force"] for d in ok]
        f0 = [d["initial_force"] for d in ok if "initial_force" in d]
        fd = next((d["initial_force_desired"] for d in ok if "initial_force_desired" in d), None)
        pressed = bool(f0) and fd is not None and max(abs(v - fd) for v in f0) <= 1e-6 * fd
        if pressed:
            start = ("every run starts at rest pressed into the surface with λ_d(0) = "
                     f"{_g(fd)} N/m (`sliding.contact.Compliant.pressed_configuration`; true "
                     f"force at t = 0 {span_value(min(f0), max(f0), 'N/m')}), the same as "
                     "the controllers' first reading")  # fmt: skip
        else:
            start = ("every run starts at rest at the paper's q(0) on the *undeformed* "
                     "surface (ψ(0) = 0), so the true contact force is "
                     + (span_value(min(f0), max(f0), "N/m") if f0 else "0")
                     + " at t = 0 while each controller's first force reading is λ_d(0): "
                     "the runs begin with a loading transient, not pressed in")  # fmt: skip
        a(f"Initial condition: {start}.  Over the whole run the largest force error runs "
          f"{span_value(min(mfe), max(mfe), 'N/m')} and the peak force "
          f"{span_value(min(pk), max(pk), 'N/m')}.\n")  # fmt: skip
    w = next((d["force_window_s"] for d in comp["designs"].values() if "force_window_s" in d),
             None)  # fmt: skip
    a(f"| design | max\\|e\\| (rad) | RMS λ − λ_d, last {_g(w)} s (N/m) [N] | \\|λ(T) − λ_d\\| "
      "(N/m) [N] | peak torque (N m) | TV(u)/T "
      "(N m/s) | contact lost (fraction of samples) | contact switches |")  # fmt: skip
    a("|---|---|---|---|---|---|---|---|")
    for name, d in comp["designs"].items():
        if not d.get("available") or d.get("failed"):
            why = d.get("reason", d.get("error", ""))
            a(f"| {d['label']} (`{name}`) | {why} | | | | | | |")
            continue
        a(f"| {d['label']} (`{name}`) | {_g(d['max_tracking_error_rad'])} | "
          f"{_cell(d, 'force_error_window_rms', 'force_error_window_rms_N')} | "
          f"{_cell(d, 'final_force_error', 'final_normal_force_error_N')} | "
          f"{_g(d['max_torque'])} | {_g(d['chattering'])} | "
          f"{_g(d['contact_lost_fraction'])} | {d['contact_switches']} |")  # fmt: skip
    lost = [n for n, d in comp["designs"].items() if d.get("contact_lost_fraction")]
    a("")
    a("Loss of contact: " + (", ".join(f"`{n}`" for n in lost) if lost else
      "no design lost contact") + " (generated from the table).\n")  # fmt: skip


def _integral_within_tiers(c):
    """The force error of the designs with and without integral force action, compared
    within each tier (the same experiment), generated from the records."""
    parts = []
    for tier in ("bounds_only", "nominal_model"):
        recs = c.get(tier, {})
        pd, pdi = recs.get("pd", {}), recs.get("pd_integral", {})
        if not (_ok(pd) and _ok(pdi)):
            continue
        bias = (pdi.get("hardware_poles") or {}).get("force_bias")
        key = "force_error_window_rms" if "force_error_window_rms" in pdi else "final_force_error"
        a_, b_ = pdi[key], pd[key]
        if a_ < b_:
            verdict = f"the integral action lowers it {_g(b_ / max(a_, 1e-300))}×"
        else:
            verdict = (f"the PD without integral action is {_g(a_ / max(b_, 1e-300))}× better"
                       + (f": the integral loop drives the *measured* force to λ_d, so the "
                          f"true force keeps the sensor's bias ({_g(bias)} N/m), whereas a "
                          "design without integral action has no such floor when its "
                          "feedforward is right" if bias else ""))  # fmt: skip
        how = ("RMS over the last " + _g(pdi.get("force_window_s")) + " s"
               if key != "final_force_error" else "final")  # fmt: skip
        parts.append(f"in `{tier}` `pd_integral` {_g(a_)} N/m against `pd` {_g(b_)} N/m "
                     f"({how}, realistic hardware): {verdict}")  # fmt: skip
    if not parts:
        return ""
    return "; on the paper's trajectory, within one tier (the same experiment), " + "; ".join(parts)


def _ok(d):
    return bool(d.get("available")) and not d.get("failed")


def _lqg_note(c):
    """The LQG's chattering against the other designs' (realistic, nominal model)."""
    recs = c.get("nominal_model", {})
    ok = {n: d for n, d in recs.items() if d.get("available") and not d.get("failed")}
    if "lqg" not in ok or len(ok) < 2:
        return ""
    others = [d["chattering"] for n, d in ok.items() if n != "lqg"]
    ratio = float(np.median(others)) / max(ok["lqg"]["chattering"], 1e-300)
    return (
        f": in `nominal_model` its TV(u)/T is {_g(ok['lqg']['chattering'])} N m/s, "
        f"{_g(ratio)}× below the median of the others with their filters by the rule (what "
        "slower filters buy them is in the filter study)"
    )


def section_protocol_comparison(m, figs, config):
    """The comparison under the protocol, with conclusions generated from the numbers."""
    L = []
    a = L.append
    c = m["comparison"]
    a("## The comparison under the protocol\n")
    hw = c.get("hardware", {})
    if hw:
        a(f"Realistic hardware (the headline tables, `comparison.<tier>`): {hw['realistic']}.  "
          f"Ideal sensors (`comparison.ideal.<tier>`): {hw['ideal']}.\n")  # fmt: skip
    for tier in ("bounds_only", "nominal_model"):
        _tier_table(a, c[tier], tier, "realistic hardware, the velocity filter of each "
                    "design by the rule")  # fmt: skip
    for tier in ("bounds_only", "nominal_model"):
        if tier in c.get("shared_filter", {}):
            tau = c.get("velocity_filter", {}).get("shared_tau_s")
            _tier_table(a, c["shared_filter"][tier], tier, "realistic hardware, one shared "
                        f"velocity filter (τ = {_g(1e3 * tau)} ms) for every design")  # fmt: skip
    for line in filter_study_text(c):
        a(line)
    if c.get("velocity_filter_study"):
        a(_img("comparison_velocity_filter.png", figs, "velocity filter study") + "\n")
    for tier in ("bounds_only", "nominal_model"):
        if tier in c.get("ideal", {}):
            _tier_table(a, c["ideal"][tier], tier, "ideal sensors")
    if "compliant" in c:
        _compliant_table(a, c["compliant"])
    a(_img("comparison_pareto.png", figs, "Pareto view (realistic hardware)"))
    for key in ("bounds_only", "nominal_model", "ideal_bounds_only", "ideal_nominal_model",
                "compliant"):  # fmt: skip
        a(_img(f"comparison_{key}.png", figs, f"time series, {key}"))
    a("")
    a("**Is it fair?**  " + "  ".join(_fair_answer(m)) + "  Equal information is enforced "
      "by the builders of the registry (each receives only the tier's model); equal "
      "implementation by one simulate call with the same keywords for all; the remaining "
      "differences are the designs' own structure (which states they integrate, which "
      "signals they filter), which is what is being compared.  "
      + filter_fairness_text(c) + "  The LQG reads no velocity (its Kalman estimate of q1' "
      f"from q1 and λ){_lqg_note(c)}.\n")  # fmt: skip
    pdm = m["pd_design"]
    text = (
        '**The "force/motion PD" has no force feedback at DC.**  Its force-rate design has '
        "Kp on λ = 0 (only Kd on λ'), so at DC the force is not fed back: the steady force "
        "error per unit constant input disturbance is "
        f"{_g(pdm['disturbance_to_force_dc_gain'])} (N/m)/(N m), the open loop's own force "
        f"sensitivity ({_g(pdm['open_loop_force_sensitivity'])}).  The design that regulates "
        "the force is `pd_integral` (`sliding.design_pd_integral`, integral force action: "
        "λ = λ_d at any rest point)"
    )
    text += _integral_within_tiers(c)
    dist = m["disturbance"]["designs"]
    if "pd" in dist:
        d_nm = m["disturbance"].get("disturbance_Nm")
        text += (f".  (Section 5 measures the PD's force error after a step input disturbance "
                 f"{_g(d_nm)} N m: {_g(dist['pd']['final_force_error'])} N/m; the gain above is "
                 "the induced 2-norm, the worst direction per N m of ‖d‖₂)")  # fmt: skip
    a(text + ".\n")
    return L
