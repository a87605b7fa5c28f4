"""The protocol sections of the study's report (``report.md``): the comparison protocol
and the comparison under it (tables of both information tiers, realistic and ideal
hardware, the compliant contact), their conclusions generated from ``metrics.json``.
"""

import numpy as np

from ._format import c as _c
from ._format import g as _g
from ._format import img as _img
from .report_velocity import filter_fairness_text, filter_study_text, velocity_rule_text

__all__ = ["section_protocol", "section_protocol_comparison"]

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
               + (f"; {', '.join(none)} read(s) no velocity" if none else "")
               + ") and, ") if taus else ""  # fmt: skip
    return (
        "The poles and Ts·|p_fast| columns are each design's own closed loop.  Every "
        f"realistic loop also contains {vel}equally for every design, {poles} and "
        f"{hw['delay_samples']} sample(s) of computation delay (`hardware_poles` of each "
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
        "ε was not tuned for 1 kHz; that, not the law, causes the chattering blow-ups of the "
        "sweep (section 7).  In the protocol tables the SMC is *SMC (eps by the rate rule)*, "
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
                     f"{_g(hwp['Ts_times_fastest'])} and {hwp['delay_samples']} sample(s) of "
                     "delay to every loop alike)")  # fmt: skip
        if missing:
            text += "; not run: " + "; ".join(f"{n} ({why})" for n, why in missing.items())
        out.append(text + ".")
    return out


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
        scale = max(1.0, max(abs(d["final_force_error"]) for d in ran.values()))
        regulated = [n for n, d in ran.items() if d["final_force_error"] <= 1e-6 * scale
                     * 10]  # fmt: skip
        not_reg = [n for n in ran if n not in regulated]
        ratio = ran[worst]["max_tracking_error_rad"] / max(
            ran[best]["max_tracking_error_rad"], 1e-300
        )
        lo = min(d["max_torque"] for d in ran.values())
        hi = max(d["max_torque"] for d in ran.values())
        quiet = min(ran, key=lambda n: ran[n]["chattering"])
        loud = max(ran, key=lambda n: ran[n]["chattering"])
        a(f"Conclusions for `{tier}`, {what} (generated from the table): the smallest "
          f"tracking error is `{best}`'s ({_g(ran[best]['max_tracking_error_rad'])} rad), the "
          f"largest `{worst}`'s ({_g(ran[worst]['max_tracking_error_rad'])} rad, "
          f"{_g(ratio)}"
          "× more); the force error vanishes at the end of the run for "
          + (", ".join(f"`{n}`" for n in regulated) or "no design")
          + (" and stays for " + ", ".join(
              f"`{n}` ({_g(ran[n]['final_force_error'])} N/m)" for n in not_reg)
             if not_reg else "")
          + f"; the peak torques lie between {_g(lo)} and {_g(hi)} N m; the chattering "
          f"TV(u)/T ranges from `{quiet}`'s {_g(ran[quiet]['chattering'])} to `{loud}`'s "
          f"{_g(ran[loud]['chattering'])} N m/s.\n")  # fmt: skip


def _realistic_conclusions(a, ran, tier, what):
    """The generated conclusions of a realistic tier: force errors by the window RMS,
    measured against the sensor bias."""
    best = min(ran, key=lambda n: ran[n]["max_tracking_error_rad"])
    worst = max(ran, key=lambda n: ran[n]["max_tracking_error_rad"])
    bias = next(d["hardware_poles"]["force_bias"] for d in ran.values())
    w = _g(next(iter(ran.values()))["force_window_s"])
    floor = [n for n, d in ran.items() if d["force_error_window_rms"] <= 2.0 * bias]
    above = [n for n in ran if n not in floor]
    lo = min(d["max_torque"] for d in ran.values())
    hi = max(d["max_torque"] for d in ran.values())
    quiet = min(ran, key=lambda n: ran[n]["chattering"])
    loud = max(ran, key=lambda n: ran[n]["chattering"])
    a(f"Conclusions for `{tier}`, {what} (generated from the table): the smallest "
      f"tracking error is `{best}`'s ({_g(ran[best]['max_tracking_error_rad'])} rad), the "
      f"largest `{worst}`'s ({_g(ran[worst]['max_tracking_error_rad'])} rad); the RMS force "
      f"error over the last {w} s is at most twice the sensor bias ({_g(bias)} N/m, the "
      "floor of a regulated measured force) for "
      + (", ".join(f"`{n}` ({_g(ran[n]['force_error_window_rms'])})" for n in floor)
         or "no design")
      + ("; above it for " + ", ".join(
          f"`{n}` ({_g(ran[n]['force_error_window_rms'])} N/m, "
          f"{_g(ran[n].get('force_error_window_rms_N'))} N)" for n in above)
         if above else "")
      + f"; the peak torques lie between {_g(lo)} and {_g(hi)} N m; the chattering "
      f"TV(u)/T ranges from `{quiet}`'s {_g(ran[quiet]['chattering'])} to `{loud}`'s "
      f"{_g(ran[loud]['chattering'])} N m/s.\n")  # fmt: skip


def _compliant_table(a, comp):
    a(f"### Compliant contact (tier `{comp['tier']}`, {comp['hardware']} hardware, "
      f"{_g(comp['t_final'])} s)\n")  # fmt: skip
    a(f"Environment: Cartesian stiffness {_g(comp['stiffness_N_per_m'])} N/m (k = "
      f"{_g(comp['stiffness_psi'])} per unit of ψ, ψ = x² + y² − r², |∇ψ| = 2r), damping "
      f"ratio {_g(comp['damping_ratio'])} at the final set point (d = {_g(comp['damping_psi'])}); "
      "one-sided: λ ≥ 0, loss of contact counted (samples with λ = 0).\n")  # fmt: skip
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
    pdi = c["nominal_model"].get("pd_integral", {})
    text = (
        '**The "force/motion PD" has no force feedback at DC.**  Its force-rate design has '
        "Kp on λ = 0 (only Kd on λ'), so at DC the force is not fed back: the steady force "
        "error per unit constant input disturbance is "
        f"{_g(pdm['disturbance_to_force_dc_gain'])} (N/m)/(N m), the open loop's own force "
        f"sensitivity ({_g(pdm['open_loop_force_sensitivity'])}).  The design that regulates "
        "the force is `pd_integral` (`sliding.design_pd_integral`, integral force action: "
        "λ = λ_d at any rest point)"
    )
    if pdi.get("available") and not pdi.get("failed"):
        dist = m["disturbance"]["designs"]
        text += (f"; here (realistic hardware) its force error on the paper's trajectory is "
                 f"{_g(pdi.get('force_error_window_rms'))} N/m RMS over the last "
                 f"{_g(pdi.get('force_window_s'))} s (final {_g(pdi['final_force_error'])} "
                 "N/m), the force sensor's bias: it regulates the measured force")  # fmt: skip
        if "pd" in dist:
            text += (f", against the PD's {_g(dist['pd']['final_force_error'])} N/m after the "
                     "input-disturbance step of section 5")  # fmt: skip
    a(text + ".\n")
    return L
