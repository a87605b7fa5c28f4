"""The comparison study (sliding.study) and the sliding-mode variant with a force loop.

References: the study's contract (files, keys, metrics recomputable from the saved time
series); the paper's Section IV set-up and (29) for the radius; the algebra of the
constraint-force channel (lambda(u + J^T v) = lambda(u) - v for any inertia, since
-(J D^-1 J^T)^-1 J D^-1 J^T = -I) and erratum 9 for the variant.
"""

import argparse
import json
import math
import re

import numpy as np
import pytest

from sliding import ForceLoopSlidingController, paper
from sliding.exceptions import ArgumentError
from sliding.models import PAPER_PHYSICAL
from sliding.plant import simulate
from sliding.study import (
    DEFAULT_CONFIG,
    StudyConfig,
    add_study_arguments,
    main,
    run_study,
    run_study_cli,
)
from sliding.study.config import QUICK_CHANGES
from sliding.study.report import SECTIONS, markdown

DESIGNS = ("smc", "smc_force_loop", "pd", "pd_exact", "pd_toolbox_exact")
REQUIRED = (
    "smc.max_tracking_error_rad",
    "smc.final_force_error",
    "smc.max_constraint_drift",
    "pd.max_tracking_error_rad",
    "pd.final_force_error",
    "pd.max_constraint_drift",
    "linearization.full.index",
    "linearization.reduced.index",
    "robustness.samples",
    "robustness.smc.worst_tracking_error_rad",
    "robustness.pd.worst_tracking_error_rad",
    "model",
    "comparison.protocol",
)
#: Reference: issue 16's contract for the protocol comparison.
COMPARISON_DESIGNS = ("smc", "smc_force_loop", "pd", "pd_integral", "lqr",
                      "computed_torque_force_pi", "lqg")  # fmt: skip
COMPARISON_KEYS = ("max_tracking_error_rad", "final_force_error", "max_torque", "chattering")


def _check_tier(c, recs):
    for name in COMPARISON_DESIGNS:
        rec = recs[name]
        if rec["available"] and not rec.get("failed"):
            for key in COMPARISON_KEYS:
                assert math.isfinite(rec[key])
            # the protocol's rule: fastest pole within Ts |p| <= r (5 % slack)
            assert rec["Ts_times_fastest"] <= 1.05 * c["rate_rule"]
        else:
            assert len(rec.get("reason", rec.get("error", ""))) > 10


def test_comparison_section_has_every_design_in_both_tiers(metrics):
    c = metrics["comparison"]
    assert "bounds_only" in c["protocol"] and "nominal_model" in c["protocol"]
    for tier in ("bounds_only", "nominal_model"):
        _check_tier(c, c[tier])  # the headline: realistic hardware
        _check_tier(c, c["ideal"][tier])
        assert {c[tier][n]["hardware"] for n in COMPARISON_DESIGNS} == {"realistic"}
        assert {c["ideal"][tier][n]["hardware"] for n in COMPARISON_DESIGNS} == {"ideal"}
        # LQR and LQG are registered and run in both tiers
        assert c[tier]["lqr"]["available"] and c[tier]["lqg"]["available"]
    # --quick shortens the comparison's runs (a smoke test; the report says so)
    assert c["t_final_s"] == 1.0
    assert c["compliant"]["t_final"] == QUICK_CHANGES["comparison_compliant_t_final"] == 0.25
    # ideal sensors, the full 5 s runs (not in the quick fixture): below
    # the rk4 runs of the ideal variant carry their step-halving estimate
    for tier in ("bounds_only", "nominal_model"):
        for name in COMPARISON_DESIGNS:
            rec = c["ideal"][tier][name]
            if rec["available"] and not rec.get("failed"):
                assert rec["integrator"] == "rk4" and rec["rk4_local_error_q"] < 1e-10
                assert c[tier][name]["integrator"] == "dopri5"
    # realistic hardware: the actuator's 30 N m limit holds for every design
    for tier in ("bounds_only", "nominal_model"):
        for name in COMPARISON_DESIGNS:
            rec = c[tier][name]
            if rec["available"] and not rec.get("failed"):
                assert rec["max_torque"] <= 30.0 * (1 + 1e-12)
    # the compliant-contact run: every design, loss of contact counted
    comp = c["compliant"]
    assert comp["stiffness_N_per_m"] > 0 and set(comp["designs"]) == set(COMPARISON_DESIGNS)
    for rec in comp["designs"].values():
        if rec["available"] and not rec.get("failed"):
            assert 0.0 <= rec["contact_lost_fraction"] <= 1.0


def test_comparison_reports_window_force_error_normal_force_and_hardware_poles(metrics):
    """Issue 16 review (D1, D2, D6).  References: |grad psi| = 2r for psi = x^2 + y^2 - r^2
    on the circle (so f = 2r lambda); the hardware's own poles from their definitions
    (velocity filter s/(tau s + 1): pole -1/tau; the REALISTIC preset's documented one
    sample of delay and 0.05 N/m force bias); RMS >= mean |.| (Jensen) and both <= max."""
    from sliding.study.comparison import FORCE_WINDOW_S, VELOCITY_FILTER_TAU

    c = metrics["comparison"]
    two_r = 2.0 * metrics["model"]["r"]
    Ts = 1e-3  # the protocol's 1 kHz zero-order hold
    for recs in (*(c[t] for t in ("bounds_only", "nominal_model")),
                 *(c["ideal"][t] for t in ("bounds_only", "nominal_model"))):  # fmt: skip
        for rec in recs.values():
            if not rec["available"] or rec.get("failed"):
                continue
            assert rec["force_window_s"] == FORCE_WINDOW_S
            rms, mean = rec["force_error_window_rms"], rec["force_error_window_mean_abs"]
            assert mean <= rms * (1 + 1e-12) and rms <= rec["max_force_error"] * (1 + 1e-12)
            assert rec["normal_force_per_lambda_m"] == pytest.approx(two_r, rel=1e-6)
            assert rec["final_normal_force_error_N"] == pytest.approx(
                two_r * rec["final_force_error"], rel=1e-6, abs=1e-12)  # fmt: skip
            assert rec["force_error_window_rms_N"] == pytest.approx(two_r * rms, rel=1e-6)
            assert rec["peak_normal_force_N"] == pytest.approx(two_r * rec["peak_force"],
                                                               rel=1e-6)  # fmt: skip
            if rec["hardware"] == "ideal":
                assert "hardware_poles" not in rec
                continue
            hw = rec["hardware_poles"]
            assert hw["delay_samples"] == 1 and hw["force_bias"] == pytest.approx(0.05)
            assert rec["loop_Ts_times_fastest"] >= rec["Ts_times_fastest"]
            filt = [p for p in hw["poles"] if p["what"] == "velocity filter"]
            if rec["velocity_filter_s"] is None:  # the LQG reads no velocity: no filter
                assert not filt
                continue
            # the run's filter is the record's own (by the rule in the headline tables)
            tau = rec["velocity_filter_s"]
            assert filt[0]["pole"] == pytest.approx(-1.0 / tau)
            assert filt[0]["Ts_times_pole"] == pytest.approx(Ts / tau)
            assert rec["loop_Ts_times_fastest"] >= filt[0]["Ts_times_pole"]
    for tier in ("bounds_only", "nominal_model"):  # the shared-filter tables: 4 ms for all
        for rec in c["shared_filter"][tier].values():
            if rec["available"] and rec["velocity_filter_s"] is not None:
                filt = next(p for p in rec["hardware_poles"]["poles"]
                            if p["what"] == "velocity filter")  # fmt: skip
                assert rec["velocity_filter_s"] == VELOCITY_FILTER_TAU
                assert filt["pole"] == pytest.approx(-1.0 / VELOCITY_FILTER_TAU)
    for name in ("smc", "pd"):  # the top-level (paper reproduction) runs: new keys
        d = metrics[name]
        assert d["final_normal_force_error_N"] == pytest.approx(
            two_r * d["final_force_error"], rel=1e-6, abs=1e-12)  # fmt: skip
        assert d["rms_normal_force_error_N"] == pytest.approx(two_r * d["rms_force_error"],
                                                              rel=1e-6)  # fmt: skip


def test_report_labels_and_caveats_of_the_review(study_dir, metrics):
    """Issue 16 review (D1, D3, D4, D5): the two SMCs are labelled by their eps, the
    section of the published designs says it is outside the protocol (with the sweep's
    Ts |p| mismatch generated), the realistic tables name the hardware's own poles, the
    protocol lists LQR and LQG among the model-based designs, no unsupported filter claim."""
    text = (study_dir / "report.md").read_text(encoding="utf-8")
    c = metrics["comparison"]
    assert "SMC (paper eps = 0.05" in text and "SMC (eps by the rate rule" in text
    assert c["bounds_only"]["smc"]["label"].startswith("SMC (eps by the rate rule")
    assert metrics["smc"]["label"].startswith("SMC (paper eps = 0.05")
    assert "outside the protocol" in text and "**Not the protocol comparison.**" in text
    smc_rate = c["smc_paper_epsilon"]["Ts_times_fastest"]
    assert f"at 1 kHz its boundary layer has Ts·|p_fast| = {smc_rate:.3g}" in text
    # the sweep's tables say what the sweep draws (review: they said "eps = 0.05, 1 kHz"
    # while epsilon and Ts are drawn per sample, sliding.study.physical.DEFAULT_RANGES)
    rng = metrics["robustness"]["ranges"]
    assert rng["epsilon"][0] < rng["epsilon"][1] and rng["sample_time"][0] < rng["sample_time"][1]
    sweep_part = text[text.index("## 7. Robustness") :]
    assert "| SMC (paper gains; ε drawn in" in sweep_part
    assert "| SMC (paper eps = 0.05" not in sweep_part and "| PD (1 kHz" not in sweep_part
    # the ranking of PD against SMC states the information asymmetry
    assert "the PD has the nominal model α_nom as feedforward, the SMC α̂ = 0" in text
    # the reproduction states its first force reading (erratum 11 / paper.run() use 0)
    assert "first force reading here is λ_d = 10" in text
    assert "velocity filter (pole -250 1/s, τ = 4 ms, the same for every design" in text
    assert "RMS force error λ, last 0.5 s" in text and "[N]" in text
    assert "LQR and LQG" in c["protocol"]
    assert "could buy only with a slower velocity filter" not in text


def test_velocity_filter_is_chosen_per_design_by_the_rule(study_dir, metrics):
    """The protocol's velocity rule, checked on every record against its definition
    (sliding.study.velocity_filter: tau_v = max(Ts, 1/(k |p_fast|)), the slowest filter
    whose pole is at least k times the design's fastest pole; none for a design that
    reads no velocity).  Not shared: designs whose fastest poles differ get filters in
    the inverse ratio (this fails if every design had the same filter)."""
    c = metrics["comparison"]
    vf = c["velocity_filter"]
    k, Ts = vf["separation"], vf["lower_bound_s"]
    assert k > 1 and Ts == 1e-3 and vf["shared_tau_s"] == 4e-3
    distinct = 0
    for tier in ("bounds_only", "nominal_model"):
        ran = {n: d for n, d in c[tier].items() if d["available"] and not d.get("failed")}
        assert set(ran) == set(COMPARISON_DESIGNS)
        assert ran["lqg"]["velocity_filter_s"] is None
        assert "reads no velocity" in ran["lqg"]["velocity_filter"]
        fast = {n: abs(complex(*d["fastest_pole"])) for n, d in ran.items()}
        taus = {n: d["velocity_filter_s"] for n, d in ran.items() if n != "lqg"}
        for n, tau in taus.items():
            assert 1.0 / tau >= k * fast[n] * (1 - 1e-12) or tau == Ts  # k times faster
            assert tau == pytest.approx(max(Ts, 1.0 / (k * fast[n])), rel=1e-12)  # slowest
            assert ran[n]["velocity_filter"].startswith("rule")
        for a in taus:
            for b in taus:
                if fast[a] > 1.01 * fast[b]:
                    distinct += 1
                    assert taus[a] / taus[b] == pytest.approx(fast[b] / fast[a], rel=1e-9)
        # the filter study holds the headline run (the rule's point) and the shared one
        for n, pts in c["velocity_filter_study"][tier].items():
            rule = [p for p in pts if p["chosen_by_rule"]]
            assert len(rule) == 1 and rule[0]["tau_s"] == taus[n]
            assert rule[0]["chattering"] == ran[n]["chattering"]
            assert any(p["shared"] and p["tau_s"] == vf["shared_tau_s"] for p in pts)
            assert [p["tau_s"] for p in pts] == sorted(p["tau_s"] for p in pts)
        for key in COMPARISON_KEYS:  # the shared-filter tables have the table's keys
            for d in c["shared_filter"][tier].values():
                assert math.isfinite(d[key])
    assert distinct > 0  # LQR's slower loop (Bryson weights) gets a slower filter
    for n, d in c["compliant"]["designs"].items():  # the compliant run: the rule's filter
        assert d["velocity_filter_s"] == c["nominal_model"][n]["velocity_filter_s"]
    text = (study_dir / "report.md").read_text(encoding="utf-8")
    assert "**The velocity estimate is part of the protocol.**" in text
    assert "tau_v = max(Ts, 1/(k |p_fast|))" in text and "one shared velocity filter" in text
    assert "### The velocity filter: shared against per design, and the filter study" in text
    assert "no run here varies the velocity filter" not in text
    assert "the velocity-filter study reduced to two points" in text  # the --quick header


def _get(d, dotted):
    for part in dotted.split("."):
        d = d[part]
    return d


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    code = main(["--quick", "--samples", "2", "--out", str(out), "--seed", "3", "--no-progress"])
    assert code == 0
    return out


@pytest.fixture(scope="module")
def metrics(study_dir):
    return json.loads((study_dir / "metrics.json").read_text())


def test_files_exist(study_dir):
    names = {p.name for p in study_dir.iterdir()}
    for k in range(2, 8):
        assert f"paper_fig{k}.png" in names
    for f in ("report.md", "metrics.json", "compare_tracking.png", "compare_force.png",
              "compare_torques.png", "robustness_samples.npz"):  # fmt: skip
        assert f in names
    for d in DESIGNS:
        assert f"{d}_timeseries.npz" in names
    report = (study_dir / "report.md").read_text()
    linked = re.findall(r"\]\(([^)]+\.png)\)", report)
    assert linked and all((study_dir / p).exists() for p in linked)
    assert "not produced" not in report


def test_metrics_have_the_required_keys(metrics):
    for key in REQUIRED:
        _get(metrics, key)
    m = metrics["model"]
    for k in ("l1", "l2", "m1", "m2", "g", "r"):
        assert isinstance(m[k], float)
    for k, v in PAPER_PHYSICAL.items():
        assert m[k] == v
    # (29): r^2 = l1^2 + l2^2 + 2 l1 l2 cos q2*, q2* = 80 deg
    r2 = m["l1"] ** 2 + m["l2"] ** 2 + 2 * m["l1"] * m["l2"] * math.cos(math.radians(80.0))
    assert m["r"] == pytest.approx(math.sqrt(r2), rel=1e-12)
    assert metrics["linearization"]["full"]["index"] == 3
    assert metrics["linearization"]["reduced"]["index"] == 1
    assert metrics["robustness"]["samples"] == 2
    assert metrics["timing"]["quick"] is True


@pytest.mark.parametrize("design", DESIGNS)
def test_metrics_agree_with_the_saved_time_series(study_dir, metrics, design, paper_robot):
    data = np.load(study_dir / f"{design}_timeseries.npz")
    t, q, dq, lam, u = (data[k] for k in ("t", "q", "dq", "lam", "u"))
    N = t.size
    assert q.shape == (N, 2) and dq.shape == (N, 2) and u.shape == (N, 2)
    assert lam.shape == (N, 1)
    assert t[-1] == pytest.approx(paper.T_FINAL)
    # the reference saved with the run is the paper's (34)-(35)
    qd = np.array([paper.desired_q1(tk)[0] for tk in t])
    np.testing.assert_allclose(data["q_d"][:, 0], qd, atol=1e-12)
    np.testing.assert_allclose(data["lam_d"], paper.LAMBDA_D)
    m = metrics[design]
    assert m["max_tracking_error_rad"] == pytest.approx(np.max(np.abs(q - data["q_d"])),
                                                        rel=1e-12, abs=1e-15)  # fmt: skip
    psi = np.array([paper_robot.constraint(qk)[0] for qk in q])
    assert m["max_constraint_drift"] == pytest.approx(np.max(np.abs(psi)), rel=1e-9,
                                                      abs=1e-15)  # fmt: skip
    assert m["final_force_error"] == pytest.approx(abs(lam[-1, 0] - paper.LAMBDA_D), abs=1e-12)
    assert m["chattering"] == pytest.approx(np.sum(np.abs(np.diff(u, axis=0)), axis=0).tolist())
    assert json.loads(str(data["info"]))["design"] == design


def test_both_pd_gains_are_measured_and_reported(study_dir, metrics):
    """The headline pd is the force-rate design; the toolbox default is measured beside it,
    and each realization's outcome agrees with the sampled force-loop gain (the iteration
    lambda_k = G lambda_(k-1) converges iff rho(G) < 1)."""
    pdm = metrics["pd_design"]
    tb = pdm["toolbox_default_kd"]
    assert pdm["derivative"] == "force_rate" and tb["derivative"] == "toolbox"
    # the headline gains are the force-rate Kd = [0, 0, J0^T / p_f] (sign of p_f < 0)
    Kd = np.asarray(pdm["Kd"])
    assert np.all(Kd[:, :2] == 0) and np.any(Kd[:, 2] != 0)
    for d in (pdm, tb):
        rz = {row["key"]: row for row in d["realizations"]}
        assert set(rz) == {"exact", "filter_continuous", "filter_sensor_lag_1ms",
                           "filter_1kHz", "filter_10kHz"}  # fmt: skip
        assert rz["exact"]["stable"]
        for key in ("filter_1kHz", "filter_10kHz"):  # Ts does not enter the loop gain
            assert rz[key]["stable"] == (d["sampled_force_loop_gain"] < 1.0)
            if not rz[key]["stable"]:
                assert 0 < rz[key]["diverged_at_s"] < pdm["realization_window_s"]
        levels = d["random_relative_errors"]["levels"]
        assert [e["relative_error"] for e in levels.values()] == [0.01, 0.05, 0.1]
        for e in levels.values():
            assert 0 <= e["unstable"] <= d["random_relative_errors"]["draws"]
            assert (e["unstable"] == 0) == (e["worst_max_real_pole"] < 0)
        assert 0 < d["singularity_distance"] <= 1
    # the nominal 1 kHz run of the toolbox default agrees with its realization check
    one_khz = {row["key"]: row for row in tb["realizations"]}["filter_1kHz"]["stable"]
    assert metrics["pd_toolbox"].get("failed", False) == (not one_khz)
    r = metrics["robustness"]
    assert "pd" in r  # the toolbox-default PD is no longer in the sweep (cost); its 1 kHz
    # failure is the realization check above, its linear loops on the sweep's plants:
    assert isinstance(tb["linear_unstable_sweep_samples"], int)
    report = (study_dir / "report.md").read_text()
    assert "toolbox default" in report and "force-rate" in report
    assert "cancels the inertia" not in report and "1 % parameter error" not in report
    assert "singularity distance" in report


def test_erratum9_and_the_force_loop_fix(metrics):
    """On s1 ~ 0 the SMC keeps e_m ~ -Lambda2 e_f / Lambda1 != 0 and lambda != lambda_d;
    the J^T force loop (k_f = 50 1/s, 2.5 s of rest after the motion) removes both."""
    e9 = metrics["erratum9"]["smc"]
    lam1, lam2 = paper.LAMBDA1, paper.LAMBDA2
    # the relation on the surface, within the surface value and the residual motion
    assert abs(e9["final_motion_error_rad"] - e9["minus_lambda2_e_f_over_lambda1_rad"]) <= (
        abs(e9["final_sliding_surface"]) / lam1 + 1e-3 * abs(e9["final_motion_error_rad"])
    )
    assert (
        abs(e9["final_accumulated_force_error"]) * lam2 / lam1
        > 10 * abs(e9["final_sliding_surface"]) / lam1
    )
    fl = metrics["erratum9"]["smc_force_loop"]
    assert abs(fl["final_force_error"]) < 1e-6 * paper.LAMBDA_D
    assert abs(fl["final_motion_error_rad"]) < 0.05 * abs(e9["final_motion_error_rad"])


def test_force_channel_sets_the_multiplier_for_any_inertia(paper_robot, states):
    """lambda(u + J^T v) = lambda(u) - v: the identity behind the force loop."""
    rng = np.random.default_rng(0)
    for scale in (0.5, 1.0, 1.7):
        alpha = paper_robot.nominal * scale
        for q, dq in states(paper_robot, 3, seed=1):
            u = rng.standard_normal(2)
            v = rng.standard_normal(1)
            J = paper_robot.jacobian(q)
            a0, l0 = paper_robot.accelerations(q, dq, u, alpha)
            a1, l1 = paper_robot.accelerations(q, dq, u + J.T @ v, alpha)
            np.testing.assert_allclose(l1, l0 - v, atol=1e-12)
            np.testing.assert_allclose(a1, a0, atol=1e-12)


def test_force_loop_controller(paper_robot):
    robot = paper_robot
    with pytest.raises(ArgumentError):
        ForceLoopSlidingController(paper.controller(robot, Lambda2=0.0), k_f=-1.0)
    ctrl = ForceLoopSlidingController(paper.controller(robot, Lambda2=0.0), k_f=50.0)
    res = simulate(robot, ctrl, t_final=0.5, alpha=(0.9, 0.3, 0.45), q0=paper.Q0)
    z = ctrl.initial_state(0.0, robot.operating_point, np.zeros(2))
    assert z.tolist() == [0.0, 0.0]
    assert res.e_f is not None and np.all(np.isfinite(res.u))
    assert "ForceLoopSlidingController" in repr(ctrl)


def test_cli_arguments():
    p = add_study_arguments(argparse.ArgumentParser())
    a = p.parse_args(["--quick", "--out", "x", "--samples", "3", "--seed", "4",
                      "--scheduler", "tcp://h:8786"])  # fmt: skip
    assert (a.quick, a.out, a.samples, a.seed, a.scheduler) == (True, "x", 3, 4, "tcp://h:8786")
    d = p.parse_args([])
    assert (d.quick, d.out, d.samples, d.seed, d.scheduler) == (
        False, "study-output", None, 0, None,
    )  # fmt: skip
    with pytest.raises(SystemExit):
        p.parse_args(["--samples", "-2"])


def test_bad_study_arguments(tmp_path, capsys):
    with pytest.raises(ArgumentError):
        run_study(samples=-1, out_dir=tmp_path)
    args = argparse.Namespace(quick=True, out=str(tmp_path), samples=-1, scheduler=None,
                              seed=0, no_progress=True)  # fmt: skip
    assert run_study_cli(args) == 2
    assert "error" in capsys.readouterr().err


def test_the_report_is_built_from_the_metrics_document(study_dir, metrics):
    """report.md is a function of metrics.json (the serialization of the stages' typed
    results) and the configuration: rebuilt from the saved file, it is the saved report."""
    figs = sorted(study_dir.glob("*.png"))
    config = DEFAULT_CONFIG.replace(samples=2, seed=3, quick=True)
    text = markdown(metrics, figs, config)
    assert text == (study_dir / "report.md").read_text(encoding="utf-8")
    headings = [line for line in text.splitlines() if line.startswith("## ")]
    assert len(headings) == len(SECTIONS) - 1  # the first section has the title (# ...)
    assert headings[0].startswith("## The comparison protocol") and headings[-1] == "## Files"
    assert headings[1].startswith("## The comparison under the protocol")  # protocol first


def test_study_config_is_frozen_and_checked(tmp_path):
    cfg = DEFAULT_CONFIG.replace(motion_poles=(-20.0, -40.0))
    assert cfg.motion_poles == (-20.0, -40.0) and DEFAULT_CONFIG.motion_poles == (-30.0, -60.0)
    assert cfg.design_q1 == pytest.approx(math.radians(cfg.design_q1_deg))
    with pytest.raises(AttributeError):
        cfg.samples = 3
    assert set(cfg.labels) >= set(cfg.run_designs) | set(cfg.sweep_designs)
    assert isinstance(cfg, StudyConfig)
    with pytest.raises(ArgumentError, match="StudyConfig"):
        run_study(config={"samples": 2}, out_dir=tmp_path)


def test_comparison_settled_properties_of_the_smc_over_the_paper_run():
    """Over the paper's 5 s run with ideal sensors (the run of the default study): the
    nominal-model SMC (alpha_hat = alpha_nom) regulates the force (the paper's law with a
    model), the bounds-only one keeps the slow mode of erratum 9; with the same first
    force reading for every design there is no first-sample torque kick for the SMC."""
    from sliding.study import DEFAULT_CONFIG, stages
    from sliding.study.comparison import run_comparison

    ctx = stages.comparison_context(DEFAULT_CONFIG, stages.setup(DEFAULT_CONFIG))
    assert ctx.t_final == paper.T_FINAL
    rec, _ = run_comparison(ctx, designs=("smc", "pd"), hardware=("ideal",), compliant=False)
    nominal, bounds = rec["nominal_model"]["smc"], rec["bounds_only"]["smc"]
    pd_nominal = rec["nominal_model"]["pd"]
    assert nominal["final_force_error"] < 1e-6
    assert bounds["final_force_error"] > 1e-3
    assert nominal["max_torque"] / pd_nominal["max_torque"] < 1.01


def test_report_has_no_template_artefacts(study_dir):
    """Review of the generated report (item 9): no unresolved plurals, no span whose two
    ends print alike, no repeated design in a "loudest" list.  Reference: the review's
    list of artefacts ("read(s)", "1 sample(s)", "between 20.3 and 20.3 N m")."""
    text = (study_dir / "report.md").read_text(encoding="utf-8")
    assert not re.findall(r"\w\(s\)", text)  # "read(s)", "sample(s)"; "time (s)" is a unit
    for lo, hi in re.findall(r"between (\S+) and (\S+)", text):
        assert lo != hi, f"between {lo} and {hi}"
    assert "loudest in turn" not in text
    for line in text.splitlines():
        m = re.search(r"\((\d+) different filters at the printed precision: ([^)]*)\)", line)
        if m:  # the count equals the distinct values listed
            assert int(m.group(1)) == len(set(m.group(2).split(", ")))


def test_span_and_ranking_helpers():
    """The generated conclusions' helpers: equal ends at the printed precision give one
    value; designs within 5 % (or one encoder count) of the best are reported as tied.
    Reference: constructed records whose order is known."""
    from sliding.study.report_comparison import plural, ranked_text, span_text, span_value

    assert span_text(20.31, 20.312, "N m") == "are all 20.3 N m"
    assert span_text(19.8, 22.2, "N m") == "lie between 19.8 and 22.2 N m"
    assert span_value(10.0, 10.0, "N/m") == "10 N/m for every design"
    assert plural(1, "sample") == "1 sample" and plural(2, "sample") == "2 samples"
    ran = {"a": {"e": 1.00e-3}, "b": {"e": 1.04e-3}, "c": {"e": 2.0e-3}}
    text = ranked_text(ran, "e", "tracking error", "rad")
    assert "`a`'s" in text and "`b` (" in text and "`c` (" not in text
    text = ranked_text(ran, "e", "tracking error", "rad", count=1.5e-3)  # one count
    assert "`c` (" in text and "one encoder count" in text
    assert "tied" not in ranked_text({"a": {"e": 1.0}, "c": {"e": 2.0}}, "e", "x", "rad")


def test_force_regulation_is_compared_within_one_tier(study_dir, metrics):
    """Review item 2: the integral-force design is compared with the PD in the same tier
    (same experiment), and the verdict follows the numbers of that tier's records."""
    from sliding.study._format import g

    text = (study_dir / "report.md").read_text(encoding="utf-8")
    para = next(p for p in text.split("\n\n") if "no force feedback at DC" in p)
    assert "after the input-disturbance step of section 5" not in para
    for tier in ("bounds_only", "nominal_model"):
        pdi = metrics["comparison"][tier]["pd_integral"]["force_error_window_rms"]
        pd = metrics["comparison"][tier]["pd"]["force_error_window_rms"]
        piece = para.split(f"in `{tier}` ", 1)[1].split(";")[0]
        assert f"`pd_integral` {g(pdi)} N/m against `pd` {g(pd)} N/m" in piece
        assert ("lowers it" in piece) == (pdi < pd)
        assert ("without integral action is" in piece) == (pdi >= pd)


def test_sweep_sampling_is_generated_from_its_ranges(study_dir, metrics):
    """Review item 1: the sweep's sampling paragraph lists every physical range of the
    sweep's configuration with its unit and names the quantities held fixed; the stale
    alpha-scaling text is gone.  Reference: sliding.study.physical.DEFAULT_RANGES."""
    import dataclasses

    from sliding.study._format import g
    from sliding.study.physical import DEFAULT_RANGES

    r = metrics["robustness"]
    text = (study_dir / "report.md").read_text(encoding="utf-8")
    assert "s_i uniform" not in text
    if r["sampler"] != "physical":
        pytest.skip("the sweep uses the abstract sampler")
    assert "scale_range" not in r
    assert set(r["ranges"]) == {f.name for f in dataclasses.fields(DEFAULT_RANGES)}
    for name, (lo, hi) in r["ranges"].items():
        if lo == hi:
            assert f"{name} = {g(lo)}" in text.split("Held fixed", 1)[1]
        else:
            assert f"{name} in [{g(lo)}, {g(hi)}] {r['range_units'][name]}" in text


def test_actuator_limit_fractions_are_reported(study_dir, metrics):
    """Review item 5d: the fractions of samples at the torque and rate limits are in the
    records (between 0 and 1) and the conclusions say whether the limits bind."""
    text = (study_dir / "report.md").read_text(encoding="utf-8")
    recs = [d for d in metrics["comparison"]["nominal_model"].values()
            if d["available"] and not d.get("failed")]  # fmt: skip
    for d in recs:
        assert 0.0 <= d["torque_limit_fraction"] <= 1.0
        assert 0.0 <= d["rate_limit_fraction"] <= 1.0
        assert d["peak_torque_over_limit"] == pytest.approx(d["max_torque"] / 30.0, rel=1e-9)
    binds = any(d["torque_limit_fraction"] or d["rate_limit_fraction"] for d in recs)
    assert ("neither the torque nor the rate limit binds" in text) != binds


def test_compliant_comparison_starts_pressed_in(study_dir, metrics):
    """Review item 7: the compliant-contact runs start at rest pressed in with
    lambda_d(0), so the true force at t = 0 is the common first reading.  Reference:
    Hooke's law at rest, psi = -lambda / k (sliding.contact.Compliant.pressed_configuration)."""
    text = (study_dir / "report.md").read_text(encoding="utf-8")
    for d in metrics["comparison"]["compliant"]["designs"].values():
        if d["available"] and not d.get("failed"):
            assert d["initial_force"] == pytest.approx(d["initial_force_desired"], rel=1e-6)
    assert "pressed into the surface with λ_d(0)" in text and "*undeformed*" not in text


def test_the_sampled_layer_uses_the_inertia_of_the_sweeps_contact(metrics):
    """Review: the chattering blow-ups were explained with the rigid reduced inertia
    L^T D L = alpha + beta + 2 eta cos q2* (1.259), while on the sweep's compliant contact
    the elbow is free at the sampling rate: A = D11 - D12^2 / D22 (Sec. IV inertia,
    D12 = beta + eta cos q2*, D22 = beta; 0.785), Ts S / A = 2.29 > 2 at eps = 0.05."""
    bl = metrics["robustness"]["boundary_layer"]
    a, b, e = paper.ALPHA_TRUE
    c = math.cos(paper.Q0[1])
    rigid = a + b + 2 * e * c
    free = rigid - (b + e * c) ** 2 / b
    assert bl["sampled_gain_nominal"] == pytest.approx(1e-3 * bl["rate_S"] / rigid, rel=1e-12)
    if bl["contact_model"] == "compliant":
        assert bl["inertia_nominal_contact"] == pytest.approx(free, rel=1e-12)
        assert bl["sampled_gain_nominal_contact"] == pytest.approx(
            1e-3 * bl["rate_S"] / free, rel=1e-12
        )
        assert bl["inertia_nominal_contact"] < bl["inertia_critical"] < rigid
