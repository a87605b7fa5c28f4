"""The stages of the comparison study, each a function returning a typed result.

:func:`sliding.study.run_study` calls them in order; every result is a small frozen
dataclass holding what the later stages, the metrics (:mod:`sliding.study.metrics`), the
figures and the report need:

1. :func:`setup` -- the paper's robot, reference and design point (:class:`Setup`);
2. :func:`linearization_stage` -- both descriptor forms and their analysis
   (:class:`LinearizationStage`);
3. :func:`pd_design_stage` -- the two PD designs and their linear checks
   (:class:`PDDesignStage`);
4. :func:`trajectory_stage` -- the runs on the paper's trajectory (:class:`TrajectoryStage`);
5. :func:`disturbance_stage` -- the input-disturbance experiment and the filter scan
   (:class:`DisturbanceStage`);
6. :func:`sweep_stage` -- the Monte Carlo sweep and the boundary-layer analysis
   (:class:`SweepStage`).
"""

from dataclasses import dataclass

import numpy as np

from .. import paper
from ..linearization import FORMS, feedback_analysis, linearize
from ..pd import design_pd, filtered_loop_poles, sampled_force_loop_gain
from ._sweep import SweepConfig, _MemoReference, run_sweep, simulate_design
from .experiments import (
    _alpha_critical,
    _boundary_layer_gains,
    _boundary_layer_rate,
    _complex_list,
    _disturbance_experiment,
    _force_channel,
    _layer_inertia,
    _random_error_stability,
    _realization_check,
    _stable_scale_range,
    _sweep_boundary_layer_gains,
    _sweep_contact_model,
    _sweep_linear_stability,
    _try_design,
)

__all__ = [
    "Setup",
    "LinearizationStage",
    "PDDesignStage",
    "TrajectoryStage",
    "DisturbanceStage",
    "SweepStage",
    "setup",
    "linearization_stage",
    "pd_design_stage",
    "trajectory_stage",
    "disturbance_stage",
    "sweep_stage",
    "ComparisonStage",
    "comparison_stage",
    "comparison_context",
]

#: The two derivative gains of the PD design, by their name in the metrics.
PD_GAINS = ("force_rate", "toolbox")


@dataclass(frozen=True, eq=False)
class Setup:
    """The paper's example at the study's design point.

    Attributes
    ----------
    robot : ConstrainedRobot
    reference : Reference
        The paper's trajectory (memoized).
    alpha_nominal : numpy.ndarray
        The paper's ``(alpha, beta, eta)``.
    q_design : numpy.ndarray
        The design point (``q1 = design_q1_deg`` on the circle).
    lam0 : float
        The force at the design point (``lambda_d``).
    """

    robot: object
    reference: object
    alpha_nominal: np.ndarray
    q_design: np.ndarray
    lam0: float


@dataclass(frozen=True, eq=False)
class LinearizationStage:
    """Both descriptor forms at the design point and their analysis.

    Attributes
    ----------
    systems : dict of str to DescriptorStateSpace
        ``"full"`` and ``"reduced"``.
    analysis : dict of str to FeedbackAnalysis
    """

    systems: dict
    analysis: dict


@dataclass(frozen=True, eq=False)
class PDDesignStage:
    """The two PD designs and their checks on the linear closed loop.

    Attributes
    ----------
    pd, pd_toolbox : ForceMotionPD
        Force-rate derivative gain (the headline) and ``place_pd``'s default.
    scale_grid : numpy.ndarray
        Uniform scalings of the parameters.
    max_real_pole, stable_scale_range : dict
        Per gain (``"force_rate"``, ``"toolbox"``): ``max Re`` of the closed-loop poles on
        ``scale_grid``, and the stable interval around 1 (or ``None``).
    random_errors, force_channel, realizations : dict
        Per gain: the random-parameter-error scan, the force-channel gains and the
        realization checks (records of the metrics).
    sampled_force_loop_gain : dict
        Per gain, at the study's filter time constant.
    linear_poles_with_filter : dict
        Per gain, the poles of the linear loop with the derivative filter.
    """

    pd: object
    pd_toolbox: object
    scale_grid: np.ndarray
    max_real_pole: dict
    stable_scale_range: dict
    random_errors: dict
    force_channel: dict
    realizations: dict
    sampled_force_loop_gain: dict
    linear_poles_with_filter: dict

    @property
    def designs(self):
        """The designs by gain name (``"force_rate"``, ``"toolbox"``)."""
        return {"force_rate": self.pd, "toolbox": self.pd_toolbox}


@dataclass(frozen=True, eq=False)
class TrajectoryStage:
    """The runs on the paper's trajectory.

    Attributes
    ----------
    sweep_config : SweepConfig
        The designs' gains and settings (shared with the sweep).
    results : dict of str to SimulationResult
        By design name, plus ``"smc_joint"`` (the joint-space reading of (16)).
    toolbox_failure : dict or None
        The record of the failed 1 kHz run of ``pd_toolbox`` (``failed``, ``failed_at_s``,
        ``error``), ``None`` when it completed.
    comparison : dict
        :func:`sliding.paper.comparison` of both readings.
    slow_modes : dict of str to SlowMode
        :func:`sliding.paper.slow_mode` of both readings.
    """

    sweep_config: object
    results: dict
    toolbox_failure: object
    comparison: dict
    slow_modes: dict


@dataclass(frozen=True, eq=False)
class DisturbanceStage:
    """The step input disturbance at rest on the design point, and the filter scan.

    Attributes
    ----------
    runs : dict of str to SimulationResult
        By design.
    scan_runs : dict of float to SimulationResult
        The stable runs of the filter scan, by filter time constant.
    summary : dict
        The ``disturbance`` record of the metrics (per-design numbers, the scan).
    t_step : float
        Time of the step (s).
    """

    runs: dict
    scan_runs: dict
    summary: dict
    t_step: float


@dataclass(frozen=True, eq=False)
class SweepStage:
    """The Monte Carlo sweep and the sampled boundary layer of the SMC.

    Attributes
    ----------
    sweep : SweepResult
    boundary_layer_rate : float
        ``S`` along the paper's trajectory.
    boundary_layer_gains : numpy.ndarray
        ``Ts S / A(alpha)`` per sweep plant.
    boundary_layer_nominal : float
        The same on the nominal plant, rigid contact (``A = L^T D L``).
    alpha_critical : float
        The ``alpha`` at which the rigid gain reaches 2 (``beta, eta`` nominal).
    linear_unstable : dict of str to int
        Per PD gain, the sweep plants whose linear closed loop is unstable.
    boundary_layer_contact : str
        The sweep's contact model (``"rigid"`` or ``"compliant"``): the inertia of
        ``boundary_layer_gains`` (``1 / (L^T D^-1 L)`` on a compliant contact).
    boundary_layer_nominal_contact : float
        ``Ts S / A`` of the nominal plant with that contact model.
    layer_inertia_nominal : float
        ``A`` of the nominal plant with that contact model.
    """

    sweep: object
    boundary_layer_rate: float
    boundary_layer_gains: np.ndarray
    boundary_layer_nominal: float
    alpha_critical: float
    linear_unstable: dict
    boundary_layer_contact: str = "rigid"
    boundary_layer_nominal_contact: float = float("nan")
    layer_inertia_nominal: float = float("nan")


@dataclass(frozen=True, eq=False)
class ComparisonStage:
    """The protocol comparison (:mod:`sliding.study.comparison`).

    Attributes
    ----------
    records : dict
        ``records[tier][design]`` (the ``comparison`` section of the metrics) and
        ``records["protocol"]``.
    results : dict
        ``results[tier][design]``: the runs on the paper's trajectory.
    """

    records: dict
    results: dict


def comparison_context(config, s):
    """The :class:`~sliding.study.comparison.ComparisonContext` of ``config`` on the set-up
    ``s`` (what every design of the comparison is given)."""
    from .comparison import ComparisonContext

    return ComparisonContext(
        robot=s.robot,
        reference=s.reference,
        alpha_nominal=tuple(map(float, s.alpha_nominal)),
        alpha_bound=tuple(map(float, paper.ALPHA_BOUND)),
        q_design=s.q_design,
        lam0=s.lam0,
        sample_time=config.sample_time,
        pd_filter_tau=config.pd_filter_tau,
        k_f=config.force_loop_gain,
        motion_poles=tuple(config.motion_poles),
        force_poles=tuple(config.force_poles),
        t_final=paper.T_FINAL if config.comparison_t_final is None else config.comparison_t_final,
        velocity_filter_grid=tuple(config.velocity_filter_grid),
        compliant_t_final=config.comparison_compliant_t_final,
    )


def comparison_task(config, tier, compliant):
    """One tier of the comparison (every design, every hardware variant; the compliant run
    with the ``nominal_model`` tier): an independent task for a worker process (it builds
    its own robot, so it needs only the picklable ``config``)."""
    import dataclasses

    from .comparison import run_comparison

    ctx = comparison_context(config, setup(config))
    records, results = run_comparison(ctx, tiers=(tier,), compliant=compliant)
    plain = {
        key: {n: dataclasses.replace(r, info=_plain(r.info)) for n, r in runs.items()}
        for key, runs in results.items()
    }  # the hardware records of ``info`` hold read-only mappings: sent as plain values
    return records, plain


def _plain(value):
    """``value`` with mappings as dicts and unknown objects as their ``repr`` (picklable)."""
    if isinstance(value, dict) or type(value).__name__ == "mappingproxy":
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if value is None or isinstance(value, bool | int | float | str | np.ndarray | np.generic):
        return value
    return repr(value)


def submit_comparison(config, executor):
    """Submit the comparison's tasks (one per tier) to ``executor``; returns the futures."""
    from .comparison import TIERS

    # the read-only label mappings of the config do not pickle: plain dicts for the workers
    sent = config.replace(labels=dict(config.labels), realizations=dict(config.realizations))
    return [executor.submit(comparison_task, sent, t, t == "nominal_model") for t in TIERS]


def merge_comparison(parts):
    """One :class:`ComparisonStage` from the ``(records, results)`` of the tier tasks."""
    records, results = {}, {}
    for rec, res in parts:
        for key, value in rec.items():
            if key in records and isinstance(value, dict) and isinstance(records[key], dict):
                if key in ("hardware", "smc_paper_epsilon", "velocity_filter"):
                    continue
                records[key] = {**records[key], **value}  # "ideal": tiers side by side
            else:
                records.setdefault(key, value)
        results.update(res)
    return ComparisonStage(records=records, results=results)


def comparison_stage(config, s, progress):
    """Every registered design in both information tiers under the protocol (in this
    process)."""
    from .comparison import run_comparison

    records, results = run_comparison(comparison_context(config, s), progress=progress.stage)
    return ComparisonStage(records=records, results=results)


def setup(config):
    """The paper's robot and reference at the design point of ``config``."""
    robot = paper.robot()
    return Setup(
        robot=robot,
        reference=_MemoReference(paper.reference(robot)),
        alpha_nominal=np.asarray(paper.ALPHA_TRUE, dtype=float),
        q_design=robot.complete([config.design_q1]),
        lam0=paper.LAMBDA_D,
    )


def linearization_stage(config, s):
    """Both descriptor forms at the design point and :func:`sliding.feedback_analysis`."""
    systems = {f: linearize(s.robot, s.q_design, s.lam0, form=f) for f in FORMS}
    analysis = {
        f: feedback_analysis(
            systems[f], name=f"{f} form", random_trials=config.analysis_trials, seed=config.seed
        )
        for f in FORMS
    }
    return LinearizationStage(systems=systems, analysis=analysis)


def pd_design_stage(config, s, progress):
    """The two PD designs, their stable scalings, random errors, force channel and
    realizations."""
    pds = {
        gain: design_pd(
            s.robot,
            q0=s.q_design,
            force=s.lam0,
            motion_poles=config.motion_poles,
            force_poles=config.force_poles,
            derivative=gain,
        )
        for gain in PD_GAINS
    }
    grid = None
    mre, ranges = {}, {}
    for gain, d in pds.items():
        grid, mre[gain], ranges[gain] = _stable_scale_range(
            d, s.robot, s.q_design, s.lam0, *config.scale_range
        )
    progress.stage(
        "linear robustness to random parameter errors; the realizations of both PD gains"
    )
    random_errors = _random_error_stability(
        pds, s.robot, s.q_design, s.lam0, config.seed, config.random_errors, config.random_draws
    )
    return PDDesignStage(
        pd=pds["force_rate"],
        pd_toolbox=pds["toolbox"],
        scale_grid=grid,
        max_real_pole=mre,
        stable_scale_range=ranges,
        random_errors=random_errors,
        force_channel={gain: _force_channel(d) for gain, d in pds.items()},
        realizations={
            gain: _realization_check(
                d,
                s.robot,
                s.reference,
                s.alpha_nominal,
                filter_tau=config.pd_filter_tau,
                window=config.realization_window,
            )
            for gain, d in pds.items()
        },
        sampled_force_loop_gain={
            gain: sampled_force_loop_gain(d, config.pd_filter_tau) for gain, d in pds.items()
        },
        linear_poles_with_filter={
            gain: _complex_list(filtered_loop_poles(d, config.pd_filter_tau))
            for gain, d in pds.items()
        },
    )


def _gains(K):
    return tuple(tuple(map(float, r)) for r in K)


def sweep_config(config, s, design):
    """The :class:`~sliding.study._sweep.SweepConfig` of the study's designs."""
    return SweepConfig(
        seed=int(config.seed),
        designs=tuple(config.sweep_designs),
        alpha_nominal=tuple(map(float, s.alpha_nominal)),
        alpha_bound=tuple(map(float, paper.ALPHA_BOUND)),
        scale_low=config.scale_range[0],
        scale_high=config.scale_range[1],
        pd_Kp=_gains(design.pd.Kp),
        pd_Kd=_gains(design.pd.Kd),
        pd_filter_tau=config.pd_filter_tau,
        k_f=config.force_loop_gain,
        t_final=paper.T_FINAL,
        pd_toolbox_Kp=_gains(design.pd_toolbox.Kp),
        pd_toolbox_Kd=_gains(design.pd_toolbox.Kd),
    )


def trajectory_stage(config, s, design, progress):
    """Every design on the paper's trajectory, the joint-space reading and the slow modes."""
    cfg = sweep_config(config, s, design)
    results = {}
    for name in config.run_designs:
        progress.stage(f"simulating {config.labels[name]} on the paper's trajectory (5 s)")
        results[name] = simulate_design(
            name, cfg, s.alpha_nominal, robot=s.robot, reference=s.reference
        )
    progress.stage(f"simulating {config.labels['pd_toolbox']} on the paper's trajectory (5 s)")
    toolbox_1khz = _try_design("pd_toolbox", cfg, s.alpha_nominal, s.robot, s.reference)
    failure = toolbox_1khz if isinstance(toolbox_1khz, dict) else None
    if failure is None:
        results["pd_toolbox"] = toolbox_1khz
    progress.stage("the paper's joint-space reading of (16) and the slow modes (erratum 9)")
    results["smc_joint"] = paper.run(force_error="joint")
    comparison = paper.comparison(
        {"multiplier": results["smc"], "joint": results["smc_joint"]}, with_slow_mode=False
    )
    slow = {fe: paper.slow_mode(fe) for fe in ("multiplier", "joint")}
    return TrajectoryStage(
        sweep_config=cfg,
        results=results,
        toolbox_failure=failure,
        comparison=comparison,
        slow_modes=slow,
    )


def disturbance_stage(config, s, design, runs, progress):
    """The step input disturbance and the filter scan of the 1 kHz PD."""
    slow_tau = {"smc": 1.0 / abs(runs.slow_modes["multiplier"].slow_eigenvalue)}
    dist_runs, scan_runs, dist = _disturbance_experiment(
        s.robot,
        runs.sweep_config,
        s.q_design,
        config.disturbance_designs,
        progress,
        config,
        slow_tau=slow_tau,
    )
    for entry in dist["filter_scan"]:
        tau = entry["tau_s"]
        entry["sampled_loop_gain"] = sampled_force_loop_gain(design.pd, tau)
        poles = filtered_loop_poles(design.pd, tau)
        entry["linear_poles_with_filter"] = _complex_list(poles)
        slow_pole = float(np.real(poles[0]))
        entry["predicted_force_settling_time_s"] = 3.0 / abs(slow_pole) if slow_pole < 0 else None
    return DisturbanceStage(
        runs=dist_runs, scan_runs=scan_runs, summary=dist, t_step=config.disturbance_t[0]
    )


def sweep_stage(
    config, s, design, runs, progress, *, executor=None, client=None, scheduler=None, sweep=None
):
    """The Monte Carlo sweep, the boundary-layer gains and the linear loops on its plants
    (``sweep``: the :class:`~sliding.study._sweep.SweepResult` when it has already run,
    started early by :func:`sliding.study.run_study` in the shared pool)."""
    cfg = runs.sweep_config
    if sweep is None:
        progress.stage(
            f"robustness sweep: {config.samples} samples x {len(cfg.designs)} designs "
            f"({'Dask' if client is not None or scheduler is not None else 'local processes'})"
        )
        sweep = run_sweep(
            cfg,
            config.samples,
            executor=executor,
            client=client,
            scheduler=scheduler,
            progress=progress.bar,
        )
    S_bl = _boundary_layer_rate(s.robot, s.reference, paper.T_FINAL)
    contact = _sweep_contact_model(sweep)
    return SweepStage(
        sweep=sweep,
        boundary_layer_rate=S_bl,
        boundary_layer_gains=_sweep_boundary_layer_gains(sweep, paper.T_FINAL),
        boundary_layer_nominal=float(_boundary_layer_gains(s.robot, S_bl, [s.alpha_nominal])[0]),
        boundary_layer_contact=contact,
        boundary_layer_nominal_contact=float(
            _boundary_layer_gains(s.robot, S_bl, [s.alpha_nominal], contact=contact)[0]
        ),
        layer_inertia_nominal=_layer_inertia(
            s.robot, s.robot.operating_point, s.alpha_nominal, contact
        ),
        alpha_critical=_alpha_critical(s.robot, S_bl, s.alpha_nominal),
        linear_unstable={
            gain: _sweep_linear_stability(d, config.design_q1, s.lam0, sweep)
            for gain, d in design.designs.items()
        },
    )
