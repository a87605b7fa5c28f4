"""The protocol sections of the study's report (``report.md``): the comparison protocol
and the comparison under it (tables of both information tiers, realistic and ideal
hardware, the compliant contact), their conclusions generated from ``metrics.json``.
"""

import numpy as np

from ._format import c as _c
from ._format import g as _g
from ._format import img as _img

__all__ = ["section_protocol", "section_protocol_comparison"]

# --------------------------------------------------------------------------- the protocol

_CMP_COLS = (
    ("max tracking error (rad)", "max_tracking_error_rad"),
    ("final force error (N/m)", "final_force_error"),
    ("peak force λ (N/m)", "peak_force"),
    ("max torque (N m)", "max_torque"),
    ("chattering TV(u)/T (N m/s)", "chattering"),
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
        "through its boundary layer: inside the layer the paper's law with ε = 0.05 has "
        "the poles "
        f"{', '.join(_c(z) for z in c['smc_paper_epsilon']['poles'])} 1/s "
        f"(Ts·|p| = {_g(c['smc_paper_epsilon']['Ts_times_fastest'])}), so the paper's "
        "ε was not tuned for 1 kHz; that, not the law, causes the chattering blow-ups of the "
        "sweep (section 7).  The SMC's ε under the rule is given per tier below.  The sweep "
        "(section 7) keeps the paper's gains: it measures the published design's robustness, "
        "not the protocol's.\n"
    )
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
                "sensor, delay, friction and velocity estimate for all)")  # fmt: skip
        if over:
            text += ("; bandwidth **not** matched for " + ", ".join(
                f"{n} (Ts·|p| = {_g(v)} > r = {_g(r)})" for n, v in over.items()))  # fmt: skip
        else:
            text += f"; every fastest pole meets Ts·|p| ≤ {_g(r)} (within 5 %)"
        if missing:
            text += "; not run: " + "; ".join(f"{n} ({why})" for n, why in missing.items())
        out.append(text + ".")
    return out


def _tier_table(a, recs, tier, what):
    """The table of one tier and its generated conclusions."""
    a(f"### Tier `{tier}`, {what}\n")
    a("| design | " + " | ".join(h for h, _ in _CMP_COLS)
      + " | dominant poles (1/s) | Ts·\\|p_fast\\| | ε |")  # fmt: skip
    a("|---|" + "---|" * (len(_CMP_COLS) + 3))
    for name, d in recs.items():
        if not d.get("available"):
            a(f"| {d['label']} (`{name}`) | " + " | ".join("—" for _ in _CMP_COLS)
              + f" | {d['reason']} | — | — |")  # fmt: skip
            continue
        if d.get("failed"):
            a(f"| {d['label']} (`{name}`) | failed at t = {_g(d.get('failed_at_s'))} s: "
              f"{d['error']} |" + " |" * (len(_CMP_COLS) + 2))  # fmt: skip
            continue
        a(f"| {d['label']} (`{name}`) | " + " | ".join(_g(d[k]) for _, k in _CMP_COLS)
          + f" | {_poles_text(d)} | {_g(d.get('Ts_times_fastest'))} | "
          f"{_g(d.get('epsilon'))} |")  # fmt: skip
    a("")
    ran = {n: d for n, d in recs.items() if d.get("available") and not d.get("failed")}
    if ran:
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


def _compliant_table(a, comp):
    a(f"### Compliant contact (tier `{comp['tier']}`, {comp['hardware']} hardware, "
      f"{_g(comp['t_final'])} s)\n")  # fmt: skip
    a(f"Environment: Cartesian stiffness {_g(comp['stiffness_N_per_m'])} N/m (k = "
      f"{_g(comp['stiffness_psi'])} per unit of ψ, ψ = x² + y² − r², |∇ψ| = 2r), damping "
      f"ratio {_g(comp['damping_ratio'])} at the final set point (d = {_g(comp['damping_psi'])}); "
      "one-sided: λ ≥ 0, loss of contact counted (samples with λ = 0).\n")  # fmt: skip
    a("| design | max\\|e\\| (rad) | \\|λ(T) − λ_d\\| | peak torque (N m) | TV(u)/T "
      "(N m/s) | contact lost (fraction of samples) | contact switches |")  # fmt: skip
    a("|---|---|---|---|---|---|---|")
    for name, d in comp["designs"].items():
        if not d.get("available") or d.get("failed"):
            why = d.get("reason", d.get("error", ""))
            a(f"| {d['label']} (`{name}`) | {why} | | | | | |")
            continue
        a(f"| {d['label']} (`{name}`) | {_g(d['max_tracking_error_rad'])} | "
          f"{_g(d['final_force_error'])} | {_g(d['max_torque'])} | {_g(d['chattering'])} | "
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
        f"{_g(ratio)}× below the median of the others — a property of the design that "
        "the others could buy only with a slower velocity filter (less accuracy)"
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
        _tier_table(a, c[tier], tier, "realistic hardware")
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
      "signals they filter), which is what is being compared.  What is *not* equalized: "
      "the velocity estimate is one filter for all (τ = "
      f"{_g(c.get('hardware', {}).get('velocity_filter_tau_s'))} s), not re-tuned per "
      "design, and its noise is what the chattering column measures for every design "
      "that reads a velocity; the LQG reads none (its Kalman estimate of q1' from q1 and "
      f"λ){_lqg_note(c)}.\n")  # fmt: skip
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
        text += (f"; here its final force error is {_g(pdi['final_force_error'])} N/m on the "
                 "paper's trajectory")  # fmt: skip
        if "pd" in dist:
            text += (f", against the PD's {_g(dist['pd']['final_force_error'])} N/m after the "
                     "input-disturbance step of section 5")  # fmt: skip
    a(text + ".\n")
    return L
