"""The markdown report of the comparison study (``report.md``), built section by section.

Each ``_section_*`` function returns the lines of one section from the metrics document
(written once from the stages' typed results, :mod:`sliding.study.metrics`) and the
:class:`~sliding.study.StudyConfig`; :data:`SECTIONS` lists them in order.
"""

from .. import paper
from ._format import c as _c
from ._format import g as _g
from ._format import img as _img
from .report_comparison import ranked_text, section_protocol, section_protocol_comparison

__all__ = ["markdown", "SECTIONS"]

#: The designs of the comparison tables: the four of the headline and the toolbox-default PD.
_ALL = ("smc", "smc_force_loop", "pd", "pd_exact", "pd_toolbox", "pd_toolbox_exact")

# --------------------------------------------------------------------------- markdown


# --------------------------------------------------------------------------- the two PD gains


def _quick_filter_study(qc):
    """What ``--quick`` keeps of the velocity-filter study (its header)."""
    n = len(qc.get("velocity_filter_grid", ()))
    if n == 0:
        return ("the velocity-filter study reduced to two points per design (the rule's "
                "filter and the shared one, no grid)")  # fmt: skip
    return f"a velocity-filter study of {n} grid point(s) besides the rule's and the shared"


def _by_key(rows):
    return {row["key"]: row for row in rows}


def _levels(d):
    """The random-error levels of a design entry, sorted by size."""
    return sorted(d["random_relative_errors"]["levels"].values(), key=lambda e: e["relative_error"])


def _pct(r):
    return f"±{100 * r:g} %"


def _outcome(row):
    if row["stable"]:
        return (f"stable (max \\|e\\| {_g(row['max_tracking_error_rad'])} rad, max \\|λ − λ_d\\| "
                f"{_g(row['max_force_error'])})")  # fmt: skip
    if row.get("diverged_at_s") is not None:
        return f"**diverged** after {_g(row['diverged_at_s'])} s"
    return "**unstable**"


def _failed_realizations(rows):
    return [row for row in rows if not row["stable"]]


def _two_gains_finding(m):
    """The findings bullet on the two derivative gains (wording follows the numbers)."""
    pdm = m["pd_design"]
    tb = pdm["toolbox_default_kd"]
    r = m["robustness"]
    lf, lt = _levels(pdm)[-1], _levels(tb)[-1]
    draws = pdm["random_relative_errors"]["draws"]
    text = (
        "Two derivative gains, the force-rate Kd = [0, 0, J0ᵀ/p_f] and `place_pd`'s default "
        f"(`kd='search'`), place the same poles with ||Kp|| = {_g(pdm['Kp_norm'])} and "
        f"{_g(tb['Kp_norm'])}.  Their linear closed loops tolerate parameter errors alike: "
        f"unstable for {_pct(lf['relative_error'])} random errors {lf['unstable']}/{draws} "
        f"(force-rate) and {lt['unstable']}/{draws} (default), on the sweep's {r['samples']} "
        f"plants {pdm['linear_unstable_sweep_samples']} and {tb['linear_unstable_sweep_samples']}"
        f"; stable for uniform scalings in {_g(pdm['stable_uniform_scale_range'], 4)} and "
        f"{_g(tb['stable_uniform_scale_range'], 4)}.  They differ in the force channel: the "
        f"default's proportional force gain closes the loop λ → u → λ with gain "
        f"{_g(tb['static_force_loop_gain'])} (force-rate: {_g(pdm['static_force_loop_gain'])}), "
        f"which divides the steady force error per unit input disturbance from "
        f"{_g(pdm['disturbance_to_force_dc_gain'])} to {_g(tb['disturbance_to_force_dc_gain'])}"
    )
    if "pd_toolbox_exact" in r:
        text += (
            f" (worst final force error over the sweep with ideal sensors "
            f"{_g(r['pd_toolbox_exact']['worst_final_force_error'])}, against "
            f"{_g(r['pd']['worst_final_force_error'])} for the headline PD)"
        )
    bad_tb = _failed_realizations(tb["realizations"])
    bad_fr = _failed_realizations(pdm["realizations"])
    one_khz_tb = _by_key(tb["realizations"])["filter_1kHz"]["stable"]
    one_khz_fr = _by_key(pdm["realizations"])["filter_1kHz"]["stable"]
    if bad_tb:
        text += (
            ".  That loop must not see a sampled or lagged force reading: the default "
            + "; ".join(f"{_outcome(row)} with the {row['realization']}" for row in bad_tb)
        )
        if "pd_toolbox" in r:
            text += f" ({r['pd_toolbox']['failures']} of {r['samples']} sweep plants fail at 1 kHz)"
    if one_khz_fr and not one_khz_tb:
        text += (
            ".  The force-rate gain "
            + ("runs in every realization tested" if not bad_fr else "runs at 1 kHz")
            + ", so the headline `pd` uses it; the default is reported beside it."
        )
    elif one_khz_fr and one_khz_tb:
        text += (
            ".  Both run at 1 kHz; the headline `pd` keeps the force-rate gain and the default "
            "is reported beside it (`pd_toolbox`, `pd_toolbox_exact`)."
        )
    else:
        text += ".  See section 5 for the realizations of both."
    return text


def _design_table(pdm, tb, samples, tau):
    """The side-by-side table of the two PD designs (``tau``: the filter time constant)."""

    def key(name, digits=3):
        return lambda d: _g(d[name], digits)

    def poles(d):
        return (", ".join(_c(z) for z in d["force_poles"]) + "; "
                + ", ".join(_c(z) for z in d["motion_poles"]))  # fmt: skip

    rows = [
        ("Kp (N m per unit of x)", key("Kp", 4)),
        ("Kd", key("Kd", 4)),
        ("‖Kp‖, ‖Kd‖", lambda d: f"{_g(d['Kp_norm'])}, {_g(d['Kd_norm'])}"),
        ("achieved force pole; motion poles", poles),
        ("force share of the eigenvectors", key("force_share")),
        ("pole error", key("pole_error")),
        ("largest eigenvalue condition number", key("max_eigenvalue_condition")),
        ("cond(E + B Kd)", key("cond_E_plus_BKd")),
        ("componentwise singularity distance of E + B Kd", key("singularity_distance")),
        ("inertia kept, ‖D L + Kd_v‖ / ‖D L‖", key("inertia_left_by_acceleration_feedback")),
        ("static force-loop gain ρ(Λ_u Kp_λ)", key("static_force_loop_gain")),
        ("its loop transfer −Λ_u Kp_λ",
         lambda d: ", ".join(_c(z) for z in d["static_force_loop_transfer"])),
        (f"sampled force-loop gain, τ = {tau * 1e3:g} ms",
         key("sampled_force_loop_gain")),
        ("steady force error per unit input disturbance", key("disturbance_to_force_dc_gain")),
        ("linear loop stable for uniform scalings s ∈", key("stable_uniform_scale_range", 4)),
    ]  # fmt: skip
    out = ["| | force-rate Kd (`pd`, `pd_exact`) | toolbox default Kd (`pd_toolbox*`) |",
           "|---|---|---|"]  # fmt: skip
    for label, f in rows:
        out.append(f"| {label} | {f(pdm)} | {f(tb)} |")
    draws = pdm["random_relative_errors"]["draws"]
    for lf, lt in zip(_levels(pdm), _levels(tb), strict=True):
        out.append(
            f"| unstable linear loops, {_pct(lf['relative_error'])} random errors (of {draws}) | "
            f"{lf['unstable']} (worst max Re {_g(lf['worst_max_real_pole'])}) | "
            f"{lt['unstable']} (worst max Re {_g(lt['worst_max_real_pole'])}) |"
        )
    out.append(
        f"| unstable linear loops on the sweep's plants (of {samples}) | "
        f"{pdm['linear_unstable_sweep_samples']} | {tb['linear_unstable_sweep_samples']} |"
    )
    return "\n".join(out) + "\n"


def _design_notes(pdm, tb):
    poles = [complex(*z) for z in pdm["poles"]]
    fastest = max(abs(z) for z in poles)
    return (
        "How to read it.  The linear closed loops under parameter errors keep the nominal "
        "gains and linearize the plant with the true parameters; the random errors are "
        "independent and uniform in ±r on α, β, η (the same draws for both designs).  "
        f"‖Kp‖ is set by the motion poles: the stiffness they ask for on this inertia, "
        f"|p1 p2| ‖D0 L0‖ = {_g(pdm['motion_stiffness_reference'])}, is of the order of both "
        f"designs' ‖Kp‖; at the 1 kHz sampling the fastest placed pole gives Ts |p| = "
        f"{_g(pdm['sample_time_s'] * fastest)} ≪ 1, far from the sampling limit of the motion "
        "loop (the realizations below measure it).  The singularity distance bounds from below "
        "the relative componentwise change of E and B that makes E + B Kd singular (a pole "
        "through infinity); the inertia ratio is 1 when the acceleration feedback leaves the "
        "inertia alone.  The sampled and static force-loop gains are those of the loop "
        "λ → u → λ that a measured force closes (section 5)."
    )


def _realization_table(pdm, tb):
    fr, tt = _by_key(pdm["realizations"]), _by_key(tb["realizations"])
    out = [
        f"Both PD gains in five realizations, on the first {_g(pdm['realization_window_s'])} s "
        "of the paper's trajectory (nominal plant, nominal feedforward):\n",
        "| realization | force-rate Kd | toolbox default Kd |",
        "|---|---|---|",
    ]
    for key, row in fr.items():
        out.append(f"| {row['realization']} | {_outcome(row)} | {_outcome(tt[key])} |")
    return "\n".join(out) + "\n"


def _realization_notes(m):
    pdm = m["pd_design"]
    tb = pdm["toolbox_default_kd"]
    text = (
        "With the last measured force λ(t_k⁻) the loop λ → u → λ becomes the iteration "
        "λ_k = −Λ_u (Kp_λ + Kd_λ/τ) λ_(k−1) + …, which converges only when its spectral "
        f"radius is below one: {_g(pdm['sampled_force_loop_gain'])} for the force-rate gain, "
        f"{_g(tb['sampled_force_loop_gain'])} for the default; as τ grows it tends to "
        f"ρ(Λ_u Kp_λ) ({_g(pdm['static_force_loop_gain'])} and "
        f"{_g(tb['static_force_loop_gain'])}), and the sampling rate does not enter."
    )
    bad = _failed_realizations(tb["realizations"])
    if bad:
        transfer = max(z[0] for z in tb["static_force_loop_transfer"])
        if transfer > 1:
            text += (
                f"  The default feeds the force reading back positively, loop transfer "
                f"−Λ_u Kp_λ = {_g(transfer)} > 1; its force mode is stable only because the "
                "exact derivative term closes the same loop instantly."
            )
        text += (
            "  It survives only the realizations with an instantaneous force reading: "
            "`pd_toolbox_exact` (ideal sensors) shows what it would give, `pd_toolbox` what "
            "happens at 1 kHz."
        )
    else:
        text += "  Both designs survive every realization tested."
    return text


def _section_intro(m, figs, config):
    """The title and the opening paragraph."""
    L = []
    a = L.append
    a("# Sliding mode versus PD descriptor feedback on the paper's constrained arm\n")
    a(
        "Study of *Force/Motion Control of Constrained Robots Using Sliding Mode* (Section IV "
        "example) with the `descriptor` toolbox: reproduction of the sliding-mode controller "
        "(SMC), linearization of the constrained robot into descriptor systems and their "
        "analysis, a PD design by descriptor pole placement, its implementation on the "
        "nonlinear plant, a sliding-mode variant that fixes the force regulation, a "
        "comparison protocol (equal information in two tiers, realistic hardware, one "
        "sampling-rate rule) under which "
        + _design_list(m)
        + " are compared, and a Monte Carlo robustness sweep over physical plants.  "
        "Every number below is in `metrics.json` (nested: "
        '`smc.max_tracking_error_rad` means `metrics["smc"]["max_tracking_error_rad"]`); '
        "the time series of each design are in `<design>_timeseries.npz` and, for the "
        "protocol's runs, `comparison_<tier>_<design>_timeseries.npz`.\n"
    )
    qc = m["timing"].get("quick_changes")
    if m["timing"].get("quick") and qc:
        a(
            "**Quick run (`--quick`): a smoke test of the whole pipeline, not the study's "
            "numbers.**  Every stage ran and every section below is present, but shortened: "
            f"{m['robustness']['samples']} robustness samples, protocol-comparison runs of "
            f"{qc['comparison_t_final']:g} s instead of 5 s (the motion ends at 2.49 s), "
            f"compliant-contact runs of {qc.get('comparison_compliant_t_final', 1.5):g} s "
            "instead of 1.5 s, "
            f"disturbance runs of at most {qc['disturbance_max_t_final']:g} s (the SMC's "
            f"12 s slow mode not settled), {qc['random_draws']} random parameter draws per "
            f"error level, figures at {qc['figure_dpi']} dpi, "
            + _quick_filter_study(qc)
            + ".  Run without `--quick` for the numbers of the study.\n"
        )
    a(f"Wall time of this run: {m['timing']['wall_time_s']:.1f} s "
      f"({m['robustness']['samples']} robustness samples, backend "
      f"{m['robustness']['backend']}).\n")  # fmt: skip
    return L


def _design_list(m):
    """The protocol's designs, from the records (their labels)."""
    recs = m.get("comparison", {}).get("nominal_model", {})
    names = [f"{d['label']} (`{n}`)" for n, d in recs.items()]
    if not names:
        return "the designs"
    return ", ".join(names[:-1]) + " and " + names[-1] if len(names) > 1 else names[0]


def _headline_pointer(m):
    """Where the headline numbers are: the protocol's realistic tables (generated)."""
    c = m.get("comparison", {})
    ran = {n: d for n, d in c.get("nominal_model", {}).items()
           if d.get("available") and not d.get("failed")}  # fmt: skip
    text = (
        "The headline numbers of the study are the protocol's realistic-hardware tables "
        "above (`comparison.<tier>`).  This section records the paper's designs as "
        "published, with ideal sensors (the top-level keys `smc`, `smc_force_loop`, `pd`, "
        "`pd_exact` of `metrics.json`); the SMC here is the paper's ε = 0.05"
    )
    if ran:
        step = next((d["hardware_poles"].get("encoder_step_rad") for d in ran.values()
                     if d.get("hardware_poles")), None)  # fmt: skip
        text += (".  For comparison, in the protocol's `nominal_model` tier with realistic "
                 "hardware " + ranked_text(ran, "max_tracking_error_rad", "tracking error",
                                           "rad", count=step))  # fmt: skip
    return text + ".\n"


def _sweep_caveat(m):
    """The sweep is not the protocol comparison: its SMC's Ts·|p| against the PD's."""
    c = m.get("comparison", {})
    smc = c.get("smc_paper_epsilon", {}).get("Ts_times_fastest")
    r = c.get("rate_rule")
    return (
        "**Not the protocol comparison.**  The sweep runs the paper's SMC with its published "
        f"gains and {_sweep_draws(m.get('robustness', {}))}; with the paper's ε = 0.05 at "
        f"1 kHz its boundary layer has Ts·|p_fast| = {_g(smc)} (it scales as Ts/ε over the "
        f"sweep's draws), against the PD at Ts·|p_fast| = {_g(r)} at 1 kHz: the "
        "bandwidth mismatch the protocol rules out.  Its chattering and robustness findings "
        "below are about the published gains, not about the methods; the comparison at "
        "matched bandwidth is the protocol's tables."
    )


def _layer_limit_text(bl):
    """The sampled-layer limit in words, with the inertia the sweep's contact gives."""
    gain = _g(bl["sampled_gain_nominal"])
    text = (f"(the scalar analysis puts the limit at an inertia A < "
            f"{_g(bl['inertia_critical'])} kg m² at 1 kHz, ε = 0.05: the rigid contact's "
            f"LᵀDL gives the nominal plant Ts S / A = {gain}")  # fmt: skip
    if bl.get("contact_model") == "compliant":
        text += (f", the sweep's compliant contact 1/(Lᵀ D⁻¹ L) = "
                 f"{_g(bl['inertia_nominal_contact'])} kg m², Ts S / A = "
                 f"{_g(bl['sampled_gain_nominal_contact'])}: the nominal plant itself is past "
                 "the limit there")  # fmt: skip
    return text


def _sweep_draws(r):
    """What the sweep draws for ε and Ts, in words (from ``robustness.ranges``)."""
    rng = r.get("ranges") or {}
    eps, ts = rng.get("epsilon"), rng.get("sample_time")
    parts = []
    if eps:
        parts.append(f"ε = {_g(eps[0])}" if eps[0] == eps[1]
                     else f"ε drawn in {_g(eps[0])}–{_g(eps[1])}")  # fmt: skip
    else:
        parts.append("the paper's ε = 0.05")
    if ts:
        parts.append(f"Ts = {_g(1e3 * ts[0])} ms" if ts[0] == ts[1]
                     else f"Ts between {_g(1e3 * ts[0])} and {_g(1e3 * ts[1])} ms")  # fmt: skip
    else:
        parts.append("Ts = 1 ms")
    return ", ".join(parts)


def _sweep_labels(r, labels):
    """The report's design labels, with what the sweep draws in place of "eps = 0.05, 1
    kHz" (the sweep runs every design at the sample's ε and period)."""
    draws = _sweep_draws(r)
    out = dict(labels)
    out["smc"] = f"SMC (paper gains; {draws})"
    out["smc_force_loop"] = f"SMC + J^T force loop (paper gains; {draws})"
    ts = draws.split(", ")[-1]
    out["pd"] = f"PD (filtered derivative; {ts})"
    out["pd_toolbox"] = f"PD, toolbox-default Kd (filtered derivative; {ts})"
    return out


def _section_headline(m, figs, config):
    """Headline numbers and the findings."""
    L = []
    a = L.append
    r = m["robustness"]
    bu = r["boundary_layer"]["chattering_blowups"]
    pdm = m["pd_design"]
    labels = config.labels
    a("## The paper's designs as published (ideal sensors, paper's trajectory, nominal "
      "plant; outside the protocol)\n")  # fmt: skip
    a(_headline_pointer(m))
    a("| design | max tracking error (rad) | final force error λ (N/m) | RMS force error λ "
      "(N/m) | control energy ∫uᵀu dt (N² m² s) | total variation TV(u) (N m) | max "
      "constraint drift \\|ψ\\| (m²) |")  # fmt: skip
    a("|---|---|---|---|---|---|---|")
    for name in ("smc", "smc_force_loop", "pd", "pd_exact"):
        d = m[name]
        a(f"| {labels[name]} | {_g(d['max_tracking_error_rad'])} | "
          f"{_g(d['final_force_error'])} | {_g(d['rms_force_error'])} | "
          f"{_g(d['control_energy'])} | {_g(d['chattering_total'])} | "
          f"{_g(d['max_constraint_drift'])} |")  # fmt: skip
    r = m["robustness"]
    a("")
    a(f"Robustness ({r['samples']} plants, {r['within_bounds']} within the SMC bounds, "
      f"{r['beyond_bounds']} beyond): worst tracking error SMC "
      f"{_g(r['smc']['worst_tracking_error_rad'])} rad, SMC + force loop "
      f"{_g(r['smc_force_loop']['worst_tracking_error_rad'])} rad, PD "
      f"{_g(r['pd']['worst_tracking_error_rad'])} rad; worst final force error SMC "
      f"{_g(r['smc']['worst_final_force_error'])}, SMC + force loop "
      f"{_g(r['smc_force_loop']['worst_final_force_error'])}, PD "
      f"{_g(r['pd']['worst_final_force_error'])} N/m.\n")  # fmt: skip

    bu = r["boundary_layer"]["chattering_blowups"]
    e9 = m["erratum9"]["smc"]
    pdm = m["pd_design"]
    a("Findings on the designs as published (this table and the sweep of section 7, not "
      "the protocol comparison):\n")  # fmt: skip
    a("- " + _sweep_caveat(m))
    a(
        f"- The paper's SMC tracks within {_g(r['smc']['worst_tracking_error_rad_within_bounds'])} "
        "rad on every plant inside its bounds, but it does not regulate the force: on its "
        f"surface the force error is traded against the position (erratum 9; final "
        f"λ − λ_d = {_g(e9['final_force_error'])} N/m, slow mode {_g(e9['slow_mode_eigenvalue'])} "
        "1/s), and its sampled boundary layer turns into a limit cycle where Ts S / A ≥ 2 "
        + _layer_limit_text(r["boundary_layer"])
        + f"; the sweep's blow-ups begin at Ts S / A = {_g(bu['smc']['min_gain_of_blowups'])}; "
        f"TV(u) above 10× the nominal on {bu['smc']['count']} of {r['samples']} plants here, "
        f"{bu['smc']['count_within_bounds']} of them inside the bounds, section 7)."
    )
    a(
        "- A separate integral force loop through the constraint-force channel Jᵀ fixes the "
        f"force (final error {_g(m['smc_force_loop']['final_force_error'])} N/m nominal, median "
        f"{_g(r['smc_force_loop']['final_force_error']['all']['median'])} N/m over the sweep) and, "
        "with the force removed from the surface, the motion too "
        f"({_g(m['smc_force_loop']['max_tracking_error_rad'])} rad nominal).  It keeps the "
        "sampled boundary layer of the paper's law, so on the plants where that layer "
        f"chatters ({bu['smc_force_loop']['count']} of {r['samples']}) the force error stays "
        f"large: worst final force error {_g(r['smc_force_loop']['worst_final_force_error'])} N/m."
    )
    a(
        "- The linearized constrained robot is an index-3 descriptor system on which no P or "
        "PD state feedback can even make the loop impulse-free (it is not impulse "
        "controllable, and rank [E, B, A S_EB] < n for PD); the "
        "reduced model (14) is index 1 and C-controllable, and PD feedback places all three "
        "poles, the contact force becoming a dynamic mode."
    )
    fl_in = r["smc_force_loop"]["worst_tracking_error_rad_within_bounds"]
    pd_in = r["pd"]["worst_tracking_error_rad_within_bounds"]
    within_note = (
        f"; inside the bounds the force-loop SMC does better, worst {_g(fl_in)} against {_g(pd_in)}"
        if fl_in < pd_in
        else ""
    )
    a(
        f"- The PD (poles {list(config.motion_poles)} motion, {list(config.force_poles)} force, "
        "force-rate "
        "derivative gain) with inverse-dynamics feedforward has a worst-case tracking error "
        f"over the sweep of {_g(r['pd']['worst_tracking_error_rad'])} rad (SMC "
        f"{_g(r['smc']['worst_tracking_error_rad'])}, SMC + force loop "
        f"{_g(r['smc_force_loop']['worst_tracking_error_rad'])}"
        f"{within_note}) and a worst-case total variation TV(u) of "
        f"{_g(r['pd']['chattering']['all']['worst'])} N m "
        f"(SMC {_g(r['smc']['chattering']['all']['worst'])}, force loop "
        f"{_g(r['smc_force_loop']['chattering']['all']['worst'])}; the information is not "
        "the same: the PD has the nominal model α_nom as feedforward, the SMC α̂ = 0 with "
        "the bounds ᾱ), but has no "
        "integral action on the force: its force error is the feedforward's "
        f"(worst {_g(r['pd']['worst_final_force_error'])} N/m).  Measuring λ' at 1 kHz requires a "
        f"filter slower than the force pole (sampled loop gain "
        f"{_g(pdm['sampled_force_loop_gain'])}), which slows the force mode to about "
        "−1/(τ + 1/|p_f|)."
    )
    a("- " + _two_gains_finding(m))
    a("")
    return L


def _section_setup(m, figs, config):
    """The set-up: the model, the trajectory and the designs."""
    L = []
    a = L.append
    mo = m["model"]
    labels = config.labels
    a("## Set-up\n")
    a(
        f"Two-link arm on the circle x² + y² = r² (Section IV; errata 2, 3, 10): l1 = {mo['l1']}, "
        f"l2 = {mo['l2']}, m1 = {mo['m1']}, m2 = {mo['m2']}, g = {mo['g']}, r = {mo['r']:.6g} "
        f"(from q2* = {mo['q2_star_deg']:.0f}°), hence α = {mo['alpha']}, β = {mo['beta']}, "
        f"η = {mo['eta']}.  Trajectory (34) q1_d = −90 + 52.5 (1 − cos 1.26 t) degrees until "
        f"t = π/1.26 and 15° after, λ_d = {mo['lambda_d']}, {mo['t_final_s']} s, "
        f"q(0) = (−90°, 80°), q'(0) = 0.  SMC gains Λ1 = {paper.LAMBDA1}, Λ2 = {paper.LAMBDA2}, "
        f"ᾱ = {mo['alpha_bound']}, ε = {paper.EPSILON} (multiplier reading of (16), erratum 8).  "
        "The plant is the full constrained dynamics with the true parameters "
        "(`sliding.plant.simulate`, KKT solve with Baumgarte stabilisation and projection).\n"
    )
    a("| design | realization |")
    a("|---|---|")
    for name in ("smc", "smc_force_loop", "pd", "pd_exact"):
        a(f"| {labels[name]} | {m[name]['realization']} |")
    a("")
    return L


def _section_reproduction(m, figs, config):
    """Section 1: the sliding-mode reproduction of the paper."""
    L = []
    a = L.append
    pc = m["paper_comparison"]
    a("## 1. Sliding-mode reproduction\n")
    a(f"Maximum tracking error of joint 1: paper {pc['max_tracking_error_joint1_rad']['paper']} "
      f"rad, ours {_g(pc['max_tracking_error_joint1_rad']['ours'])} rad (joint-space reading "
      f"of (16): {_g(pc['max_tracking_error_joint1_rad']['ours_joint_reading'])} rad).  Final "
      f"force error |λ(5) − λ_d|: paper {pc['final_force_error']['paper']}, ours "
      f"{_g(pc['final_force_error']['ours'])} (joint reading "
      f"{_g(pc['final_force_error']['ours_joint_reading'])}).  The physical parameter set is "
      "not given in the paper (erratum 10), so the match can only be in magnitude.  The "
      "controller's first force reading here is λ_d = "
      f"{_g(m['model']['lambda_d'])} (the study's runs start pressed with the desired "
      "force), not the 0 of erratum 11 that `sliding.paper.run()` and notebook 03 use; "
      "the early force transient differs accordingly.\n")  # fmt: skip
    for k in range(2, 8):
        a(_img(f"paper_fig{k}.png", figs, f"paper Fig. {k}"))
    a("")
    return L


def _section_erratum9(m, figs, config):
    """Section 2: erratum 9 (the slow mode of the paper's law) and the fix."""
    L = []
    a = L.append
    e9 = m["erratum9"]["smc"]
    fl = m["erratum9"]["smc_force_loop"]
    a("## 2. Erratum 9: one surface cannot drive both errors to zero, and the fix\n")
    a(f"At t = 5 s the SMC is on its surface (s1 = {_g(e9['final_sliding_surface'])}, "
      f"max |s1| over the last second {_g(e9['max_abs_sliding_surface_last_second'])}) yet "
      f"e_m = {_g(e9['final_motion_error_rad'])} rad and λ − λ_d = "
      f"{_g(e9['final_force_error'])} N/m: on s1 = 0 the relation e_m' + Λ1 e_m + Λ2 e_f = 0 "
      f"only trades one error for the other (here −Λ2 e_f / Λ1 = "
      f"{_g(e9['minus_lambda2_e_f_over_lambda1_rad'])} rad with the accumulated force error "
      f"e_f = ∫(λ − λ_d) dt = {_g(e9['final_accumulated_force_error'])} N s/m of (16), not "
      "the force error λ − λ_d itself).  The closed loop linearized at the final "
      f"set point has the slow real eigenvalue {_g(e9['slow_mode_eigenvalue'])} 1/s (time "
      f"constant {_g(e9['slow_mode_time_constant_s'])} s) and its equilibrium is at q1 = "
      f"{_g(e9['equilibrium_q1_deg'])}° instead of {e9['desired_q1_deg']}°: λ reaches λ_d only "
      "by moving the arm away from q1_d, through gravity (`sliding.paper.slow_mode`).  With "
      f"the joint-space reading the slow eigenvalue is "
      f"{_g(e9['joint_reading_slow_mode_eigenvalue'])} 1/s (unstable).\n")  # fmt: skip
    a("**The fix** (`sliding.ForceLoopSlidingController`).  Write u = ū + Jᵀ v.  In (14) "
      "Jᵀ v adds to Jᵀ λ, so the motion on the manifold is that of ū alone "
      "(Lᵀ Jᵀ = 0, Property 5) and the multiplier is λ = λ(ū) − v exactly, for any "
      "inertia, because −(J D⁻¹ Jᵀ)⁻¹ J D⁻¹ Jᵀ = −I.  With ū the paper's law with Λ2 = 0 "
      "(a pure motion surface s1 = e_m' + Λ1 e_m) and v = k_f ξ, ξ' = λ − λ_d, the force "
      "error e = ξ' = λ(ū) − λ_d − k_f ξ obeys e' = −k_f e + d/dt λ(ū): it decays at the "
      f"rate k_f = {config.force_loop_gain:g} 1/s whatever the motion torques do, a constant "
      "offset of λ(ū) leaves no steady error, and the motion is untouched.  In torque terms "
      "u = ū − Jᵀ(λ_d − k_f ∫(λ − λ_d) dt) with ū without its −Jᵀλ_d: the sign matters, "
      "u = ū − Jᵀ(λ_d + k_f ∫(λ − λ_d) dt) gives e' = +k_f e + … and diverges.  "
      "Result on the paper's "
      f"trajectory: final e_m = {_g(fl['final_motion_error_rad'])} rad and λ − λ_d = "
      f"{_g(fl['final_force_error'])}, against {_g(e9['final_motion_error_rad'])} rad and "
      f"{_g(e9['final_force_error'])} for the original law.\n")  # fmt: skip
    return L


def _section_linearization(m, figs, config):
    """Section 3: linearization and analysis."""
    L = []
    a = L.append
    lz = m["linearization"]
    a("## 3. Linearization and analysis\n")
    dp = lz["design_point"]
    a(f"Equilibrium at rest at the final set point q = ({dp['q_deg'][0]:.4g}°, "
      f"{dp['q_deg'][1]:.4g}°) holding λ0 = {dp['lambda0']} (joint-space force "
      f"f = Jᵀ λ0), holding torques u0 = G(q0) − J(q0)ᵀ λ0 = {_g(dp['u0'], 5)} N m.  Exact "
      "Jacobians (sympy), `sliding.linearization.linearize`.\n")  # fmt: skip
    a("| | full form | reduced form (14) |")
    a("|---|---|---|")
    rows = (
        ("state", "state", lambda v: ", ".join(v)),
        ("n", "n_states", str),
        ("index", "index", str),
        ("finite poles", "finite_poles", lambda v: ", ".join(_c(z) for z in v) or "none"),
        ("Jordan blocks at infinity", "infinite_divisors", str),
        ("impulsive / non-dynamic modes", None, None),
        ("rank E", "rank_E", str),
        ("rank [E, B]", "rank_EB", str),
        ("R-controllable", "r_controllable", _g),
        ("impulse controllable", "impulse_controllable", _g),
        ("controllable at infinity", "controllable_at_infinity", _g),
        ("C-controllable", "c_controllable", _g),
        ("stabilizable", "stabilizable", _g),
        ("R- / impulse / C-observable", None, None),
    )
    fu, re_ = lz["full"], lz["reduced"]
    for label, key, fmt in rows:
        if label.startswith("impulsive"):
            a(f"| {label} | {fu['n_impulsive']} / {fu['n_nondynamic']} | "
              f"{re_['n_impulsive']} / {re_['n_nondynamic']} |")  # fmt: skip
        elif label.startswith("R- /"):
            a(f"| {label} | {_g(fu['r_observable'])} / {_g(fu['impulse_observable'])} / "
              f"{_g(fu['c_observable'])} | {_g(re_['r_observable'])} / "
              f"{_g(re_['impulse_observable'])} / {_g(re_['c_observable'])} |")  # fmt: skip
        else:
            a(f"| {label} | {fmt(fu[key])} | {fmt(re_[key])} |")
    a("")
    a("What the toolbox's design functions say (trial poles −1, −2, …):\n")
    for form, d in (("full", fu), ("reduced", re_)):
        for fb, v in d["feedback"].items():
            verdict = "possible" if v["possible"] else f"**impossible** (`{v['reason']}`)"
            a(f"- {form} form, {fb} ({v['n_poles']} poles): {verdict}: {v['message']}")
    a("")
    a("**Full form (index 3).**  The position constraint J δq = 0 is an algebraic equation "
      "on differential variables; B has zero rows there and in the kinematic rows, so the "
      "constraint row of E + B Kd stays zero and that of A − B Kp stays [J0, 0, 0] for "
      "every gain.  Hence, with k joints and m constraints (n = 2k + m states), "
      "rank [E, B] = rank E = 2k < n: proportional feedback cannot "
      "remove the impulsive modes (not impulse controllable), PD feedback cannot make all "
      "poles finite (rank [E, B] < n) and not even the 2k allowed ones impulse-free "
      "(rank [E, B, A S_EB] < n).  Differentiating the constraint gives J δq' = 0, which "
      "ties differential variables: the index stays ≥ 2 under any P or PD state feedback "
      f"(the smallest closed-loop index over 20 random PD gains was "
      f"{fu['random_pd_min_index']}).  The {fu['n_finite']} finite (motion) modes are "
      "R-controllable: the obstruction is entirely at infinity.\n")  # fmt: skip
    a("**Reduced form (index 1).**  The constraint is embedded, λ is fixed by the torques "
      "through the nonsingular [D L, −Jᵀ]; the state is (δq¹, δq¹', δλ), n = 2(k − m) + m, "
      "and B = [0; I_k] (one torque per joint) covers the k dynamic rows while E covers the "
      "k − m kinematic ones, so rank [E, B] = (k − m) + k = n and the form is C-controllable.  "
      "Proportional feedback assigns the "
      f"{re_['rank_E']} motion poles (λ stays algebraic, index 1); PD feedback assigns all "
      f"{re_['n_states']}: the derivative of λ in the feedback makes the contact force a "
      "dynamic mode with its own pole.\n")  # fmt: skip
    return L


def _section_pd_design(m, figs, config):
    """Section 4: the PD design."""
    L = []
    a = L.append
    r = m["robustness"]
    pdm = m["pd_design"]
    tb = pdm["toolbox_default_kd"]
    pdm = m["pd_design"]
    tb = pdm["toolbox_default_kd"]
    a("## 4. PD design (`sliding.design_pd`, `descriptor.place_pd`)\n")
    a(f"Poles: motion {list(config.motion_poles)}, force {list(config.force_poles)} (1/s).  "
      "The dominant "
      f"motion pole −30 equals the SMC's surface gain Λ1 = {paper.LAMBDA1}, but that does not "
      "give the two designs the same bandwidth: inside its boundary layer the paper's SMC "
      "(ε = 0.05) has the poles "
      + ", ".join(_c(z) for z in m.get("comparison", {}).get("smc_paper_epsilon", {})
                  .get("poles", []))
      + " 1/s (the protocol section); −60 keeps the second motion mode well separated "
      "and the gains moderate.  The force pole −50 (time constant 20 ms) lies between them, "
      "far below the 1 kHz sampling and far above the trajectory's 1.26 rad/s.  Which mode "
      "takes which pole is decided by the eigenvectors; the design checks it: achieved "
      f"force mode {', '.join(_c(z) for z in pdm['force_poles'])}, motion modes "
      f"{', '.join(_c(z) for z in pdm['motion_poles'])} (force share of the eigenvectors "
      f"{_g(pdm['force_share'])}).\n")  # fmt: skip
    a(
        "Two derivative gains place these poles.  The *force-rate gain* Kd = [0, 0, J0ᵀ/p_f] "
        "acts only on λ' and only through the force channel Jᵀ, which moves λ by a "
        "model-independent amount and not the motion (E + B Kd is nonsingular since "
        "[D L, Jᵀ] is); it alone puts the force mode at p_f, so Kp = [K_m, 0] only assigns "
        "the motion poles, with torques along D L that do not move λ "
        "(`descriptor.place` on the rows free of λ; gains verified by "
        "`descriptor.pd_design_from_gains`), and each force pole stays on the force mode.  The "
        "*toolbox default* is `place_pd`'s own search (`kd='search'`: the scale of E + B Kd "
        "that minimises the componentwise relative sensitivity of the poles, the reciprocal "
        "componentwise distance of E + B Kd to singularity and the gain norm).  The headline "
        "`pd` and `pd_exact` use the force-rate gain; `pd_toolbox` and `pd_toolbox_exact` "
        "the default.\n"
    )
    a(_design_table(pdm, tb, r["samples"], config.pd_filter_tau))
    a(_design_notes(pdm, tb))
    a("")
    a(_img("pd_linear_robustness.png", figs, "linear robustness of the two PD gains"))
    a("")
    return L


def _section_implementation(m, figs, config):
    """Section 5: the implementation on the nonlinear plant."""
    L = []
    a = L.append
    pdm = m["pd_design"]
    tb = pdm["toolbox_default_kd"]
    labels = config.labels
    dist = m["disturbance"]
    a("## 5. Implementation on the nonlinear plant\n")
    a(
        "Law: u = u_ff − Kp x − Kd x' with x = (q1 − q1_d, q1' − q1_d', λ − λ_d) and the "
        "feedforward u_ff = D̂(q_d) q_d'' + B̂(q_d, q_d') q_d' + Ĝ(q_d) − J(q_d)ᵀ λ_d "
        "(inverse dynamics along the reference with the controller's nominal parameters; at "
        "the design point u_ff = u0).  x' contains λ', which depends on u: an algebraic "
        "loop.\n"
    )
    a(
        "- *Exact loop* (ideal sensors of q'' and λ'): at every evaluation the plant equations "
        "and the law are solved together, [[D + Kd_v S1, Kd_λ], [J, 0]] [q''; λ'] = [r + Jᵀλ − h; "
        "γ], regular because E + B Kd is; λ becomes a state of the closed loop.  Continuous "
        "time."
    )
    a("- *1 kHz with a dirty-derivative filter* s/(τ s + 1), "
      f"τ = {config.pd_filter_tau * 1e3:g} ms, "
      "on the measured force (the last sample, λ(t_k⁻)).  The sampled force loop then has "
      f"the static gain |Λ_u (Kp_λ + Kd_λ/τ)| = {_g(pdm['sampled_force_loop_gain'])} "
      "(≈ 1/(|p_f| τ)); it must stay below one, so the filter must be slower than the force "
      "time constant.  With the filter the linear closed loop has the poles "
      f"{', '.join(_c(z) for z in pdm['linear_poles_with_filter'])}: the force pole moves "
      "from −50 to about −1/(τ + 1/|p_f|).  That is the cost of measuring x'.\n")  # fmt: skip
    a(_realization_table(pdm, tb))
    a(_realization_notes(m))
    a("")
    a(
        f"Step input disturbance {dist['disturbance_Nm']} N m at t = {dist['t_step_s']} s, at "
        'rest on the final set point.  "Final" values are taken at the end of each run, '
        f"at least {_g(dist['t_final_s'])} s; a design with a known slow closed-loop mode "
        f"runs until {_g(config.disturbance_time_constants)} time constants of it have "
        "passed after the step (the SMC: its erratum-9 mode, section 2), so that the final "
        "values are settled ones and not a snapshot inside that mode:\n"
    )
    a("| design | peak force error λ − λ_d (N/m) | final force error (N/m) | 5 % settling "
      "time of the force error (s) | peak motion error (rad) | run length (s) | "
      "time constants of the slowest mode after the step |")  # fmt: skip
    a("|---|---|---|---|---|---|---|")
    for name, d in dist["designs"].items():
        a(f"| {labels[name]} | {_g(d['peak_force_error_after_step'])} | "
          f"{_g(d['final_force_error'])} | {_g(d['force_settling_time_s'])} | "
          f"{_g(d['peak_motion_error_after_step_rad'])} | {_g(d.get('t_final_s'))} | "
          f"{_g(d.get('time_constants_after_step'))} |")  # fmt: skip
    a("")
    a("Filter scan of the 1 kHz PD (same experiment):\n")
    a("| τ (ms) | sampled loop gain | stable in simulation | 3 / \\|slowest pole\\| of the "
      "linear loop with the filter (s) | measured 5 % settling time (s) |")  # fmt: skip
    a("|---|---|---|---|---|")
    for e in dist["filter_scan"]:
        a(f"| {e['tau_s'] * 1e3:g} | {_g(e['sampled_loop_gain'])} | "
          f"{_g(e['stable_in_simulation'])} | {_g(e['predicted_force_settling_time_s'])} | "
          f"{_g(e.get('force_settling_time_s'))} |")  # fmt: skip
    a("")
    text = (
        "The PD has no integral action on the force: its steady force error is that of the "
        "feedforward, only delayed by the force pole, whereas the J^T force loop of the SMC "
        "variant removes it."
    )
    if "pd_toolbox_exact" in dist["designs"]:
        ratio = pdm["disturbance_to_force_dc_gain"] / tb["disturbance_to_force_dc_gain"]
        text += (
            f"  The toolbox default's proportional force gain divides it by {_g(ratio)} with "
            "ideal sensors (the disturbance-to-force gains of section 4)"
        )
        bad = _failed_realizations(tb["realizations"])
        if bad:
            text += (
                f", but that design diverges in {len(bad)} of the {len(tb['realizations'])} "
                "realizations above"
            )
        text += "."
    a(text + "\n")
    a(_img("disturbance.png", figs, "disturbance experiment"))
    a(_img("pd_filter_scan.png", figs, "filter scan"))
    a("")
    return L


def _section_comparison(m, figs, config):
    """Section 6: the comparison on the paper's trajectory."""
    L = []
    a = L.append
    labels = config.labels
    a("## 6. Comparison on the paper's trajectory\n")
    keys = (
        ("max tracking error (rad)", "max_tracking_error_rad"),
        ("RMS tracking error (rad)", "rms_tracking_error_rad"),
        ("final tracking error (rad)", "final_tracking_error_rad"),
        ("final force error λ (N/m)", "final_force_error"),
        ("max force error λ, whole run (N/m)", "max_force_error"),
        ("max force error λ after 0.1 s (N/m)", "max_force_error_after"),
        ("RMS force error λ (N/m)", "rms_force_error"),
        ("control energy ∫uᵀu dt (N² m² s)", "control_energy"),
        ("RMS torque (N m)", "rms_torque"),
        (
            "total variation TV(u1), TV(u2) over the run (N m; not the protocol's TV(u)/T)",
            "chattering",
        ),
        ("max constraint drift \\|ψ\\| (m²)", "max_constraint_drift"),
        ("wall time (s)", "wall_time_s"),
    )
    names = tuple(n for n in _ALL if "max_tracking_error_rad" in m.get(n, {}))
    a("| metric | " + " | ".join(labels[n] for n in names) + " |")
    a("|---|" + "---|" * len(names))
    for label, key in keys:
        a(f"| {label} | " + " | ".join(_g(m[n][key]) for n in names) + " |")
    a("")
    if m.get("pd_toolbox", {}).get("failed"):
        a(f"({labels['pd_toolbox']}: the run failed after "
          f"{_g(m['pd_toolbox']['failed_at_s'])} s, `{m['pd_toolbox']['error']}`.)\n")  # fmt: skip
    a(
        "On the nominal plant the PD's feedforward is exact, so its errors are those of "
        "the integration and the sampling.  This table is outside the protocol (the paper's "
        "ε, ideal sensors); the comparison of the methods is the protocol's tables, and the "
        "sweep below measures the published designs' robustness.  "
        "The SMC's largest tracking error is reached at the end of the run, not during the "
        "motion: the slow mode of erratum 9.\n"
    )
    for f, alt in (("compare_tracking.png", "tracking"), ("compare_force.png", "force"),
                   ("compare_torques.png", "torques")):  # fmt: skip
        a(_img(f, figs, alt))
    a("")
    return L


def sweep_sampling_text(r):
    """How the sweep drew its plants, generated from ``metrics['robustness']`` (its
    ranges with their units, the quantities held fixed, the derived parameters)."""
    n_in, n_out = r["within_bounds"], r["beyond_bounds"]
    split = (f"even samples are redrawn until α_i < ᾱ_i for every i (within the SMC "
             f"bounds, the theorem's hypothesis: {n_in}), odd samples until at least one "
             f"bound is violated ({n_out}; bound ratio max_i α_i/ᾱ_i up to "
             f"{_g(r['bound_ratio_range'][1])})")  # fmt: skip
    if "ranges" not in r:
        return (f"Sampler `{r.get('sampler', 'scale')}` (abstract): α_i = s_i α_nom,i with s_i "
                f"uniform in {_g(r.get('scale_range'))}; {split}.")  # fmt: skip
    units = r.get("range_units", {})
    drawn, fixed = [], []
    for name, (lo, hi) in r["ranges"].items():
        unit = units.get(name, "")
        if lo == hi:
            fixed.append(f"{name} = {_g(lo)} {unit}".rstrip())
        else:
            drawn.append(f"{name} in [{_g(lo)}, {_g(hi)}] {unit}".rstrip())
    text = ("Each plant is drawn in physical quantities (sampler "
            f"`{r.get('sampler')}`, `sliding.study.physical.PhysicalRanges`, uniform unless "
            "said otherwise): " + "; ".join(drawn) + "; α, β, η are derived from them "
            "(`grouped_parameters`)")  # fmt: skip
    g = r.get("grouped_over_nominal")
    if g:
        text += (" and span " + ", ".join(f"{k}/{k}_nom {_g(v[0])} to {_g(v[1])}"
                                          for k, v in g.items()))  # fmt: skip
    text += f"; {split}."
    if fixed:
        text += ("  Held fixed (equal ends of their ranges, not sampled in this sweep): "
                 + "; ".join(fixed) + ".")  # fmt: skip
    text += (
        "  The sweep's runs have no encoder quantization, force-sensor noise, bias or "
        "computation delay (those are the protocol's realistic hardware)."
    )
    return text


def _sweep_contact(r, labels):
    """The sweep's environment in one paragraph (compliant: stiffness, losses of contact)."""
    c = r.get("contact") or {}
    if c.get("model") != "compliant":
        return "The contact of the sweep's plants is rigid.\n"
    lo, hi = c["stiffness_N_per_m_range"]
    lost = [f"{labels[d]} {r[d].get('contact_loss_samples', 0)}" for d in _ALL if d in r]
    return (
        "The contact is compliant and one-sided: each plant has its own environment "
        f"stiffness (log-uniform, {_g(lo)} to {_g(hi)} N/m drawn) with damping ratio "
        f"{_g(c['damping_ratio'])}, and every run starts at rest, pressed in with λ_d(0).  "
        "Plants that lost contact at least once (per design, of "
        f"{r['samples']}): {', '.join(lost)}; the counts per sample are the table's "
        "`<design>.contact_losses` (`robustness_samples.npz`).\n"
    )


def _section_robustness(m, figs, config):
    """Section 7: the Monte Carlo sweep."""
    L = []
    a = L.append
    r = m["robustness"]
    bu = r["boundary_layer"]["chattering_blowups"]
    labels = _sweep_labels(r, config.labels)
    a("## 7. Robustness: Monte Carlo over the true parameters\n")
    a(f"{r['samples']} plants (seed {r['seed']}; sample i from SeedSequence(seed, "
      "spawn_key=(i,)), so the numbers do not depend on the number of workers).  "
      + sweep_sampling_text(r)
      + "  The PD keeps its nominal feedforward and gains, the SMC its bounds; each run is "
      "the full 5 s paper trajectory.  "
      f"Backend: {r['backend']}, {_g(r['wall_time_s'])} s.\n")  # fmt: skip
    a(_sweep_contact(r, labels))
    a("| design | set | worst max tracking error (rad) | median | 95 % | worst final force "
      "error λ (N/m) | median | 95 % | worst TV(u) (N m) | worst control energy "
      "(N² m² s) | failures |")  # fmt: skip
    a("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in (n for n in _ALL if n in r):
        d = r[name]
        for part in ("within", "beyond", "all"):
            te = d["max_tracking_error_rad"][part]
            fe = d["final_force_error"][part]
            ch = d["chattering"][part]
            ce = d["control_energy"][part]
            fails = d["failures_within_bounds"] if part == "within" else (
                d["failures"] - d["failures_within_bounds"] if part == "beyond" else d["failures"]
            )  # fmt: skip
            a(f"| {labels[name]} | {part} | {_g(te['worst'])} | {_g(te['median'])} | "
              f"{_g(te['p95'])} | {_g(fe['worst'])} | {_g(fe['median'])} | {_g(fe['p95'])} | "
              f"{_g(ch['worst'])} | {_g(ce['worst'])} | {fails} |")  # fmt: skip
    a("")
    zeros = {d: k for d, k in r.get("exact_zero_final_force_error", {}).items() if k}
    if zeros:
        other = [d for d in zeros if d != "smc_force_loop"]
        a("Exact zeros: the final force error is exactly 0 on " + ", ".join(
            f"{k} {'plant' if k == 1 else 'plants'} for {labels.get(d, d)}"
            for d, k in zeros.items())
          + ".  The metric reads the plant's true multiplier λ(T) (the compliant contact's "
          "force, not a sensor reading); the sweep's sensors are ideal (no noise, bias or "
          "quantization) and the arm rests on the final set point for the last part of the "
          "run, so the integral force loop of the force-loop SMC (k_f = "
          f"{_g(r.get('force_loop_gain'))} 1/s) converges there to the rounding of λ_d: "
          "its zeros are converged runs, not a missing signal"
          + (" (the zeros of " + ", ".join(labels.get(d, d) for d in other)
             + ", which have no integral force loop, are not explained by this)" if other
             else "")
          + ".\n")  # fmt: skip
    bl = r["boundary_layer"]
    bu = bl["chattering_blowups"]
    worst_ch = r["smc"]["chattering"]["all"]["worst"]
    text = (
        "**Where the SMC breaks first: the sampled boundary layer.**  Inside the layer the "
        "law gives Lᵀ du/ds1 = −(Σ ᾱ_i (LᵀY1)_i²/ε + LᵀL) =: −S, so the surface obeys "
        "A s1' ≈ −S s1 with A = LᵀDL the *true* reduced inertia (A = α + β + 2η cos q2* "
        "here); for this scalar rigid model a zero-order hold at Ts = 1 ms keeps the loop "
        f"stable while Ts S / A < {_g(bl['stability_limit'])}.  Along the paper's trajectory "
        f"S = {_g(bl['rate_S'])} N m/(rad/s), so the nominal plant sits at Ts S / A = "
        f"{_g(bl['sampled_gain_nominal'])} and that analysis puts the limit at A < "
        f"{_g(bl['inertia_critical'])} kg m² (for instance α < {_g(bl['alpha_critical'])} "
        "with β, η nominal).  "
    )
    if bl.get("contact_model") == "compliant":
        text += (
            "The sweep's contact is compliant: at the sampling rate the elbow is not held "
            "by the surface, so the inertia the layer drives is the free arm's 1/(Lᵀ D⁻¹ L) "
            f"(D11 − D12²/D22 here), {_g(bl['inertia_nominal_contact'])} kg m² for the "
            "nominal plant, below the limit: the nominal plant itself sits at Ts S / A = "
            f"{_g(bl['sampled_gain_nominal_contact'])} with a compliant contact (at 1 kHz, "
            "ε = 0.05), and the gains of the sweep's plants below use this inertia, each "
            "with its own ε and Ts.  "
        )
    if bu["smc"]["count"]:
        s_ = bu["smc"]
        above = s_.get("count_gain_at_or_above_limit")
        text += (
            "The sweep's chattering blow-ups (TV(u) above 10× the nominal, N m): SMC "
            f"{s_['count']} ({s_['count_within_bounds']} within the bounds), SMC + force loop "
            f"{bu['smc_force_loop']['count']}, PD {bu['pd']['count']}; chattering up to "
            f"{_g(worst_ch / m['smc']['chattering_total'])} times the nominal.  Empirically "
            f"the SMC's blow-ups begin at Ts S / A = {_g(s_['min_gain_of_blowups'])} (the "
            "smallest gain among them) and the largest gain of a plant without one is "
            f"{_g(s_['max_gain_without_blowup'])}"
        )
        if above is not None:
            text += (f"; {above} of the {s_['count']} have Ts S / A ≥ "
                     f"{_g(bl['stability_limit'])} as the scalar analysis predicts, "
                     f"{s_['count_gain_below_limit']} lie below it")  # fmt: skip
        lo, lim = s_["min_gain_of_blowups"], bl["stability_limit"]
        nom = bl.get("sampled_gain_nominal_contact", bl["sampled_gain_nominal"])
        if lo is not None and nom >= lo:
            text += (f"; the nominal plant's own gain ({_g(nom)}) lies above the smallest "
                     "gain of a blow-up")  # fmt: skip
        if lo is not None and lo < lim:
            text += (".  Some blow-ups lie below the scalar limit (the analysis leaves out "
                     "the contact's own dynamics, friction, the sensor lag and the "
                     "coupling of the two joints)")  # fmt: skip
        eps = m["robustness"].get("ranges", {}).get("epsilon")
        drawn = (f"draws ε in [{_g(eps[0])}, {_g(eps[1])}] (each plant's gain uses its own ε "
                 "and Ts), not by the rate rule" if eps and eps[0] != eps[1]
                 else "runs the paper's ε only")  # fmt: skip
        text += (f".  The sweep {drawn}, so it does not test whether a boundary layer "
                 "chosen by the rate rule removes the blow-ups.\n")  # fmt: skip
    else:
        text += (
            "None of these plants blew up (largest gain "
            f"{_g(bu['smc']['max_gain_without_blowup'])}).\n"
        )
    a(text)
    a(_img("robustness_tracking.png", figs, "robustness: tracking"))
    a(_img("robustness_force.png", figs, "robustness: force"))
    a(_img("robustness_chattering.png", figs, "robustness: chattering"))
    a("")
    return L


def _section_files(m, figs, config):
    """The files of the output folder."""
    L = []
    a = L.append
    a("## Files\n")
    a("- `metrics.json`: every number of this report (nested dicts).")
    a(
        "- `<design>_timeseries.npz` for smc, smc_force_loop, pd, pd_exact, pd_toolbox_exact "
        "(and pd_toolbox when its run completes): arrays `t` (N,), "
        "`q`, `dq`, `u` (N, 2), `lam`, `lam_d`, `psi` (N, 1), `q_d` (N, 2), `info` (JSON "
        "string).  For the 1 kHz designs row k is the state at t_k, the torque u_k held from "
        "t_k on, and λ(t_k⁺) (the multiplier with u_k applied), so D(q) q'' + B q' + G = "
        "u + Jᵀ λ can be checked row by row (q'' from dq)."
    )
    a("- `robustness_samples.npz`: the sweep table (`table`, `columns`).")
    a("- The figures linked above.")
    a("")
    return L


#: The sections of ``report.md``, in order: each builds its lines from the metrics (the
#: document written from the typed results of the stages) and the configuration.
SECTIONS = (
    _section_intro,
    section_protocol,
    section_protocol_comparison,
    _section_headline,
    _section_setup,
    _section_reproduction,
    _section_erratum9,
    _section_linearization,
    _section_pd_design,
    _section_implementation,
    _section_comparison,
    _section_robustness,
    _section_files,
)


def markdown(m, figs, config):
    """The text of ``report.md``: the :data:`SECTIONS` from the metrics ``m`` (the
    ``metrics.json`` document), the figures written ``figs`` and the configuration."""
    L = []
    for section in SECTIONS:
        L.extend(section(m, figs, config))
    return "\n".join(L) + "\n"
