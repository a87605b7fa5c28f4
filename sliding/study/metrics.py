"""The metrics of the comparison study: ``metrics.json`` written once from the typed results.

:func:`study_metrics` builds the document section by section (``model``, the designs'
runs, ``paper_comparison``, ``erratum9``, ``linearization``, ``pd_design``,
``disturbance``, ``robustness``, ``timing``) from the results of the stages
(:mod:`sliding.study.stages`); :func:`write_metrics` writes it.  A dotted name such as
``smc.max_tracking_error_rad`` means ``metrics["smc"]["max_tracking_error_rad"]``.
"""

import json
import math

import numpy as np

from .. import paper
from .._numerics import as_real
from ..exceptions import ArgumentError, DimensionError
from ..linearization import FORMS
from ..models import PAPER_PHYSICAL
from .experiments import _chattering_blowups, _finite, _inertia_left

__all__ = [
    "design_metrics",
    "study_metrics",
    "write_metrics",
    "save_timeseries",
    "sweep_sampling_metrics",
    "RANGE_UNITS",
]

SCHEMA = (
    "nested dicts: a dotted name such as smc.max_tracking_error_rad means "
    "metrics['smc']['max_tracking_error_rad']; tracking errors in rad (max over the "
    "joints), force errors in multiplier units lambda (f2 = -2 l1 l2 sin(q2*) lambda)"
)


def design_metrics(result, robot, *, label=None, realization=None, after=0.1):
    """The metrics of one run, recomputed from its time series.

    Parameters
    ----------
    result : SimulationResult
    robot : ConstrainedRobot
        For the constraint residual ``psi(q)``.
    label, realization : str, optional
    after : float, optional
        ``max_force_error_after`` ignores the first ``after`` seconds (the initial force
        transient of a controller that starts with a zero force reading).

    Returns
    -------
    dict
        ``max_tracking_error_rad`` (``max_t max_i |q_i - q_d,i|``), ``rms_tracking_error_rad``,
        ``final_tracking_error_rad``, ``final_force_error`` (``|lambda(T) - lambda_d|``),
        ``max_force_error``, ``max_force_error_after``, ``rms_force_error``,
        ``control_energy`` (``int u^T u dt``), ``rms_torque``, ``max_torque``,
        ``chattering`` (total variation of each ``u_i``), ``chattering_total``,
        ``max_constraint_drift`` (``max |psi(q)|``), ``max_velocity_drift``, ``wall_time_s``;
        the Cartesian normal force ``f = |grad psi| lambda`` (N, :func:`sliding.normal_force`;
        ``|grad psi| = 2r`` on the paper's circle): ``normal_force_per_lambda_m`` (at the end),
        ``final_normal_force_error_N``, ``rms_normal_force_error_N`` (the RMS force error
        times that factor, constant on the circle).

    Raises
    ------
    ArgumentError
        ``result`` is not a :class:`~sliding.results.SimulationResult`, ``after`` is not a
        finite number.
    DimensionError
        ``robot`` has another number of joints than the run.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV (the tracking and force errors it reports); the chattering measure (total
    variation of the torque) as in J.-J. E. Slotine, W. Li, *Applied Nonlinear Control*,
    Prentice Hall, 1991, Ch. 7.

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.study import design_metrics
    >>> d = design_metrics(paper.run(t_final=0.1), paper.robot(), label="SMC")
    >>> d["label"], d["samples"], bool(d["max_constraint_drift"] < 1e-9)
    ('SMC', 101, True)
    """
    from ..results import SimulationResult

    if not isinstance(result, SimulationResult):
        raise ArgumentError(f"result must be a SimulationResult, got {type(result).__name__}")
    if robot.n != result.q.shape[1]:
        raise DimensionError(
            f"the run has {result.q.shape[1]} joints, the robot {robot.n}: not its robot"
        )
    after = as_real(after, "after")
    t, q, lam, u = result.t, result.q, result.lam, result.u
    e = q - result.q_d
    ef = lam - result.lam_d
    m = result.metrics
    psi = np.array([robot.constraint(qk) for qk in q])
    sel = t >= after
    out = {
        "label": label,
        "realization": realization,
        "max_tracking_error_rad": float(np.max(np.abs(e))),
        "max_tracking_error_joint1_rad": float(np.max(np.abs(e[:, 0]))),
        "rms_tracking_error_rad": float(np.sqrt(np.sum(m.rms_tracking_error**2))),
        "final_tracking_error_rad": float(np.max(np.abs(e[-1]))),
        "final_force_error": float(np.max(np.abs(ef[-1]))),
        "max_force_error": float(np.max(np.abs(ef))),
        "max_force_error_after": float(np.max(np.abs(ef[sel]))) if np.any(sel) else None,
        "max_force_error_after_s": float(after),
        "rms_force_error": float(np.sqrt(np.sum(m.rms_force_error**2))),
        "control_energy": float(m.control_energy),
        "rms_torque": [float(v) for v in m.rms_torque],
        "max_torque": [float(v) for v in np.max(np.abs(u), axis=0)],
        "chattering": [float(v) for v in m.chattering],
        "chattering_total": float(np.sum(m.chattering)),
        "max_constraint_drift": float(np.max(np.abs(psi))),
        "max_velocity_drift": float(m.velocity_drift),
        "samples": int(t.size),
        "wall_time_s": _finite(result.info.get("wall_time", float("nan"))),
    }
    from ..task_space import normal_force

    per = float(np.max(np.abs(normal_force(robot, q[-1], np.ones(lam.shape[1])))))
    out["normal_force_per_lambda_m"] = per
    out["final_normal_force_error_N"] = float(np.max(np.abs(normal_force(robot, q[-1], ef[-1]))))
    out["rms_normal_force_error_N"] = out["rms_force_error"] * per
    return out


def model_metrics(s):
    """The ``model`` section: the paper's physical set and parameters."""
    robot, alpha_nom = s.robot, s.alpha_nominal
    return {
        **{k: float(v) for k, v in PAPER_PHYSICAL.items()},
        "r": float({sym.name: v for sym, v in robot.constants.items()}["r"]),
        "alpha": float(alpha_nom[0]),
        "beta": float(alpha_nom[1]),
        "eta": float(alpha_nom[2]),
        "q2_star_deg": math.degrees(paper.Q0[1]),
        "lambda_d": paper.LAMBDA_D,
        "alpha_bound": list(paper.ALPHA_BOUND),
        "t_final_s": paper.T_FINAL,
    }


def run_metrics(config, s, runs):
    """The sections of the designs' runs on the paper's trajectory (one per design)."""
    out = {}
    for name in (*config.run_designs, "pd_toolbox"):
        if name in runs.results:
            out[name] = design_metrics(
                runs.results[name],
                s.robot,
                label=config.labels[name],
                realization=config.realizations[name],
            )
    if "pd_toolbox" not in runs.results:
        out["pd_toolbox"] = {
            "label": config.labels["pd_toolbox"],
            "realization": config.realizations["pd_toolbox"],
            **runs.toolbox_failure,
        }
    out["smc_joint_reading"] = design_metrics(
        runs.results["smc_joint"],
        s.robot,
        label="SMC, joint-space reading of (16)",
        realization="sampled 1 kHz",
    )
    return out


def paper_comparison_metrics(runs):
    """The ``paper_comparison`` section: the paper's two numbers next to ours."""
    c = runs.comparison
    return {
        key: {
            "paper": paper.PAPER_NUMBERS[number],
            "ours": c[number]["ours"],
            "ours_joint_reading": c[number]["ours_joint_reading"],
        }
        for key, number in (
            ("max_tracking_error_joint1_rad", "max_tracking_error_joint1"),
            ("final_force_error", "final_force_error"),
        )
    }


def erratum9_metrics(config, runs):
    """The ``erratum9`` section: the slow mode of the paper's law and the force-loop fix."""
    smc = runs.results["smc"]
    slow = runs.slow_modes
    i_last = smc.t >= smc.t[-1] - 1.0
    e_f_final = float(smc.e_f[-1, 0])
    fl = runs.results["smc_force_loop"]
    return {
        "smc": {
            "final_sliding_surface": float(smc.s[-1, 0]),
            "max_abs_sliding_surface_last_second": float(np.max(np.abs(smc.s[i_last, 0]))),
            "final_motion_error_rad": float(smc.motion_error[-1, 0]),
            "final_accumulated_force_error": e_f_final,
            "minus_lambda2_e_f_over_lambda1_rad": -paper.LAMBDA2 * e_f_final / paper.LAMBDA1,
            "final_force_error": float(smc.force_error[-1, 0]),
            "slow_mode_eigenvalue": slow["multiplier"].slow_eigenvalue,
            "slow_mode_time_constant_s": 1.0 / abs(slow["multiplier"].slow_eigenvalue),
            "equilibrium_q1_deg": float(math.degrees(slow["multiplier"].q[0])),
            "desired_q1_deg": config.design_q1_deg,
            "joint_reading_slow_mode_eigenvalue": slow["joint"].slow_eigenvalue,
        },
        "smc_force_loop": {
            "final_motion_error_rad": float(fl.motion_error[-1, 0]),
            "final_force_error": float(fl.force_error[-1, 0]),
            "k_f": config.force_loop_gain,
        },
    }


def linearization_metrics(s, lin, design):
    """The ``linearization`` section: the design point and both forms' analysis."""
    forms = {}
    for f in FORMS:
        d_ = lin.analysis[f].to_dict()
        d_["state"] = list(lin.systems[f].state_labels)
        forms[f] = d_
    return {
        "design_point": {
            "q_deg": [math.degrees(v) for v in s.q_design],
            "lambda0": s.lam0,
            "u0": design.pd.equilibrium.u.tolist(),
        },
        **forms,
    }


def _pd_entry(config, design, sweep, gain, *, headline):
    d = design.designs[gain]
    out = {**d.to_dict(), "force_share": d.force_share.tolist()}
    if headline:
        out["filter_tau_s"] = config.pd_filter_tau
    out.update(
        {
            "sampled_force_loop_gain": design.sampled_force_loop_gain[gain],
            "linear_poles_with_filter": design.linear_poles_with_filter[gain],
            "inertia_left_by_acceleration_feedback": _inertia_left(d),
            "stable_uniform_scale_range": design.stable_scale_range[gain],
            "linear_unstable_sweep_samples": sweep.linear_unstable[gain],
            "random_relative_errors": design.random_errors[gain],
            **design.force_channel[gain],
            "realizations": design.realizations[gain],
        }
    )
    return out


def pd_design_metrics(config, design, sweep):
    """The ``pd_design`` section: the headline design, with the toolbox default inside."""
    return {
        **_pd_entry(config, design, sweep, "force_rate", headline=True),
        "realization_window_s": config.realization_window,
        "sample_time_s": config.sample_time,
        "toolbox_default_kd": _pd_entry(config, design, sweep, "toolbox", headline=False),
    }


#: Units of the sweep's ranges (:class:`sliding.study.physical.PhysicalRanges`), for the
#: report; a range not listed here is reported without a unit.
RANGE_UNITS = {
    "l1": "m", "l2": "m", "m1": "kg", "m2": "kg",
    "lc1_ratio": "of l1 (centre of mass of link 1)",
    "lc2_ratio": "of l2 (centre of mass of link 2)",
    "k2_ratio": "of l2 (radius of gyration of link 2 about its centre of mass)",
    "payload": "kg (point mass at the tip)",
    "viscous_friction": "N m s/rad", "coulomb_friction": "N m",
    "contact_stiffness": "N/m (Cartesian, log-uniform)",
    "sample_time": "s", "epsilon": "(boundary layer of the SMC, units of s1)",
    "sensor_tau": "s (force-sensor lag)",
}  # fmt: skip


def sweep_sampling_metrics(sweep_config, table=None, columns=None):
    """How the sweep drew its plants: ``sampler``; with the ``"physical"`` sampler its
    ``ranges`` (``{name: [low, high]}``, equal ends: held fixed) and ``range_units``;
    with the ``"scale"`` sampler its ``scale_range``; and from the table, the spread of
    the derived ``alpha, beta, eta`` relative to the nominal (``grouped_over_nominal``)."""
    import dataclasses

    out = {"sampler": getattr(sweep_config, "sampler", "scale")}
    ranges = getattr(sweep_config, "ranges", None)
    if out["sampler"] == "physical" and ranges is not None:
        out["ranges"] = {f.name: [float(v) for v in getattr(ranges, f.name)]
                         for f in dataclasses.fields(ranges)}  # fmt: skip
        out["range_units"] = {k: RANGE_UNITS.get(k, "") for k in out["ranges"]}
    else:
        out["scale_range"] = [float(sweep_config.scale_low), float(sweep_config.scale_high)]
    if table is not None and columns is not None:
        nom = np.asarray(sweep_config.alpha_nominal, dtype=float)
        out["grouped_over_nominal"] = {
            k: [float(np.min(table[:, columns.index(k)]) / nom[i]),
                float(np.max(table[:, columns.index(k)]) / nom[i])]
            for i, k in enumerate(("alpha", "beta", "eta")) if k in columns
        }  # fmt: skip
    return out


def _blowups_against_limit(sweep, name, nominal, gains, limit=2.0):
    """How many chattering blow-ups of design ``name`` the sampled-layer analysis
    (``Ts S / A >= limit``) predicts: ``count_gain_at_or_above_limit`` and
    ``count_gain_below_limit`` (the blow-ups it does not explain)."""
    cols = sweep.config.columns()
    ch = sweep.table[:, cols.index(f"{name}.chattering")]
    bad = ch > 10.0 * nominal
    g = np.asarray(gains, dtype=float)
    return {"count_gain_at_or_above_limit": int(np.sum(bad & (g >= limit))),
            "count_gain_below_limit": int(np.sum(bad & (g < limit)))}  # fmt: skip


def robustness_metrics(config, sweep, designs_metrics):
    """The ``robustness`` section: the sweep's summary, how it drew its plants
    (:func:`sweep_sampling_metrics`) and the sampled boundary layer."""
    sw = sweep.sweep.summary
    cfg = sweep.sweep.config
    return {
        "samples": sw["samples"],
        "seed": int(config.seed),
        "within_bounds": sw["within_bounds"],
        "beyond_bounds": sw["beyond_bounds"],
        **sweep_sampling_metrics(cfg, sweep.sweep.table, list(cfg.columns())),
        "exact_zero_final_force_error": {
            d: int(
                np.sum(
                    sweep.sweep.table[:, list(cfg.columns()).index(f"{d}.final_force_error")] == 0.0
                )
            )
            for d in cfg.designs
        },
        "force_loop_gain": float(cfg.k_f),
        "bound_ratio_range": sw["bound_ratio_range"],
        "backend": sweep.sweep.backend,
        "wall_time_s": sweep.sweep.wall_time,
        "contact": sw.get("contact"),
        **{d: sw[d] for d in cfg.designs},
        "boundary_layer": {
            "rate_S": sweep.boundary_layer_rate,
            "sampled_gain_nominal": sweep.boundary_layer_nominal,
            "contact_model": getattr(sweep, "boundary_layer_contact", "rigid"),
            "sampled_gain_nominal_contact": getattr(
                sweep, "boundary_layer_nominal_contact", sweep.boundary_layer_nominal
            ),
            "inertia_nominal_contact": getattr(sweep, "layer_inertia_nominal", None),
            "alpha_critical": sweep.alpha_critical,
            "inertia_critical": config.sample_time * sweep.boundary_layer_rate / 2.0,
            "stability_limit": 2.0,
            "chattering_blowups": {
                d: {
                    **_chattering_blowups(
                        sweep.sweep,
                        d,
                        designs_metrics[d]["chattering_total"],
                        sweep.boundary_layer_gains,
                    ),
                    **_blowups_against_limit(
                        sweep.sweep,
                        d,
                        designs_metrics[d]["chattering_total"],
                        sweep.boundary_layer_gains,
                    ),
                }
                for d in cfg.designs
                if "chattering_total" in designs_metrics.get(d, {})
            },
        },
    }


def study_metrics(config, s, lin, design, runs, dist, sweep):
    """The whole ``metrics.json`` document (without ``timing``) from the stages' results."""
    m = {"schema": SCHEMA, "model": model_metrics(s)}
    m.update(run_metrics(config, s, runs))
    m["paper_comparison"] = paper_comparison_metrics(runs)
    m["erratum9"] = erratum9_metrics(config, runs)
    m["linearization"] = linearization_metrics(s, lin, design)
    m["pd_design"] = pd_design_metrics(config, design, sweep)
    m["disturbance"] = dist.summary
    m["robustness"] = robustness_metrics(config, sweep, m)
    return m


def write_metrics(path, metrics):
    """Write ``metrics`` as JSON (numpy scalars and arrays as numbers and lists)."""
    path.write_text(json.dumps(metrics, indent=2, default=_json_default), encoding="utf-8")
    return path


def save_timeseries(path, result, name, labels, extra=None):
    """Write the time series of one run (``<design>_timeseries.npz``); ``extra`` (a dict of
    numbers and strings, e.g. the velocity estimate of a protocol run) joins its ``info``."""
    info = {"design": name, "label": labels.get(name, name)}
    info.update({k: v for k, v in result.info.items() if isinstance(v, (int, float, str))})
    info.update(extra or {})
    np.savez_compressed(
        path,
        t=result.t,
        q=result.q,
        dq=result.dq,
        lam=result.lam,
        u=result.u,
        q_d=result.q_d,
        lam_d=result.lam_d,
        psi=result.psi,
        info=np.array(json.dumps(info)),
    )


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, complex):
        return [o.real, o.imag]
    raise TypeError(f"not JSON serializable: {type(o).__name__}")
