"""The pipeline of the comparison study: :func:`run_study` (see :mod:`sliding.study`)."""

import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import paper
from .._numerics import as_real
from ..exceptions import ArgumentError, DimensionError, SlidingError
from ..linearization import FORMS, feedback_analysis, linearize
from ..models import PAPER_PHYSICAL
from ..pd import PDController, design_pd, filtered_loop_poles, sampled_force_loop_gain
from ..plant import simulate
from ..reference import Reference
from ._sweep import (
    SweepConfig,
    _MemoReference,
    make_controller,
    run_sweep,
    simulate_design,
)
from .config import (
    DEFAULT_SAMPLES,
    DESIGN_LABELS,
    DESIGN_Q1_DEG,
    FORCE_LOOP_GAIN,
    FORCE_POLES,
    MOTION_POLES,
    PD_FILTER_TAU,
    QUICK_SAMPLES,
    REALIZATION_CHECKS,
    SCALE_RANGE,
)
from .config import REALIZATIONS as _REALIZATIONS
from .config import RUN_DESIGNS as _RUN_DESIGNS

__all__ = ["StudyResult", "run_study", "design_metrics"]

_RANDOM_ERRORS = (0.01, 0.05, 0.10)
_RANDOM_DRAWS = 200
_DISTURBANCE = (1.0, 1.0)
_DISTURBANCE_T = (0.25, 0.75)
_FILTER_SCAN = (0.01, 0.015, 0.025, 0.04, 0.08)


@dataclass(frozen=True, eq=False)
class StudyResult:
    """Everything :func:`run_study` computed.

    Attributes
    ----------
    out_dir : pathlib.Path
    metrics : dict
        The content of ``metrics.json``.
    files : tuple of pathlib.Path
        The files written.
    results : dict of str to SimulationResult
        The runs on the paper's trajectory (``smc``, ``smc_joint``, ``smc_force_loop``,
        ``pd``, ``pd_exact``, ``pd_toolbox_exact``).
    sweep : SweepResult
    pd : ForceMotionPD
        The headline PD design (force-rate derivative gain).
    pd_toolbox : ForceMotionPD
        The same poles with :func:`descriptor.place_pd`'s default derivative gain.
    analysis : dict of str to FeedbackAnalysis
        The two linearized forms.
    wall_time : float
        Seconds.
    """

    out_dir: Path
    metrics: dict
    files: tuple
    results: dict
    sweep: object
    pd: object
    analysis: dict
    wall_time: float
    pd_toolbox: object = None

    def __repr__(self):
        return (
            f"StudyResult(out_dir={str(self.out_dir)!r}, files={len(self.files)}, "
            f"samples={self.metrics['robustness']['samples']}, wall_time={self.wall_time:.1f} s)"
        )


# --------------------------------------------------------------------------- progress


class _Progress:
    """Stage messages and a text progress bar on standard error."""

    def __init__(self, enabled, stream=None):
        self.enabled = bool(enabled)
        self.stream = sys.stderr if stream is None else stream
        self.t0 = time.perf_counter()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last_pct = -1
        self._bar_t0 = None

    def stage(self, text):
        if self.enabled:
            elapsed = time.perf_counter() - self.t0
            print(f"[study {elapsed:6.1f} s] {text}", file=self.stream, flush=True)

    def bar(self, done, total):
        if not self.enabled or total <= 0:
            return
        if done == 0 or self._bar_t0 is None:
            self._bar_t0 = time.perf_counter()
        frac = done / total
        pct = int(100 * frac)
        if not self._tty and pct < 100 and pct - self._last_pct < 10:
            return
        self._last_pct = pct
        elapsed = time.perf_counter() - self._bar_t0
        eta = elapsed * (1 - frac) / frac if frac > 0 else float("nan")
        width = 30
        filled = int(width * frac)
        line = (
            f"  sweep [{'#' * filled}{'.' * (width - filled)}] {done}/{total} samples, "
            f"{elapsed:5.0f} s elapsed" + (f", ETA {eta:4.0f} s" if 0 < frac < 1 else "")
        )
        end = "\r" if self._tty and done < total else "\n"
        print(line, end=end, file=self.stream, flush=True)


# --------------------------------------------------------------------------- metrics


def _finite(x):
    x = float(x)
    return x if math.isfinite(x) else None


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
        ``max_constraint_drift`` (``max |psi(q)|``), ``max_velocity_drift``, ``wall_time_s``.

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
    return out


def _save_timeseries(path, result, name):
    info = {"design": name, "label": DESIGN_LABELS.get(name, name)}
    info.update({k: v for k, v in result.info.items() if isinstance(v, (int, float, str))})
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


# --------------------------------------------------------------------------- experiments


class _InputDisturbance:
    """A controller whose output has the input disturbance ``d(t)`` added (an experiment)."""

    def __init__(self, ctrl, d):
        self.ctrl = ctrl
        self.d = d
        self.n_states = ctrl.n_states
        self.feedthrough = ctrl.feedthrough
        self.reference = ctrl.reference
        self.robot = getattr(ctrl, "robot", None)

    def initial_state(self, t0, q0, dq0):
        return self.ctrl.initial_state(t0, q0, dq0)

    def update(self, t, q, dq, lam, z, ddq=None):
        upd = getattr(self.ctrl, "update", None)
        if upd is not None:
            u, dz, diag = upd(t, q, dq, lam, z, ddq)
        else:  # pragma: no cover - every controller of the study has update()
            u = self.ctrl.output(t, q, dq, lam, z, ddq)
            dz = self.ctrl.state_derivative(t, q, dq, lam, z, ddq)
            diag = {}
        return np.asarray(u, dtype=float) + self.d(t), dz, diag

    def output(self, t, q, dq, lam, z, ddq=None):
        return self.update(t, q, dq, lam, z, ddq)[0]

    def state_derivative(self, t, q, dq, lam, z, ddq=None):
        return self.update(t, q, dq, lam, z, ddq)[1]


def _settling_time(t, y, t_step, fraction=0.05):
    """Time after ``t_step`` from which ``y`` stays within ``fraction`` of its largest
    excursion from its final value (``y_end``): ``|y - y_end| <= fraction * max |y - y_end|``.

    For a first-order response of time constant ``T`` this is ``T ln(1/fraction)``
    (``3 T`` at 5 %) whether it rises or decays.  ``None`` when the window is too short.
    """
    sel = t > t_step + 1e-12
    ts, ys = t[sel], y[sel]
    if ts.size < 2:
        return None
    dev = np.abs(ys - ys[-1])
    band = fraction * float(np.max(dev))
    if band == 0.0:
        return 0.0
    bad = np.nonzero(dev > band)[0]
    k = 0 if bad.size == 0 else int(bad[-1]) + 1
    return float(ts[min(k, ts.size - 1)] - t_step)


def _disturbance_run(name, robot, config, q_set, ref, d, *, tau=None, t_final):
    from ._sweep import _Gains

    alpha = np.asarray(paper.ALPHA_TRUE)
    lam_d0 = np.asarray(ref(0.0).lam, dtype=float)
    if name in ("pd_exact", "pd_toolbox_exact"):
        toolbox = name == "pd_toolbox_exact"
        gains = _Gains(
            np.asarray(config.pd_toolbox_Kp if toolbox else config.pd_Kp),
            np.asarray(config.pd_toolbox_Kd if toolbox else config.pd_Kd),
            robot.independent,
        )
        ctrl = PDController(
            gains, robot, ref, derivatives="exact", alpha_hat=config.alpha_nominal,
            plant_alpha=alpha, disturbance=d,
        )  # fmt: skip
        kw = {"sample_time": None}
    elif name == "pd" and tau is not None:
        gains = _Gains(np.asarray(config.pd_Kp), np.asarray(config.pd_Kd), robot.independent)
        ctrl = PDController(
            gains, robot, ref, derivatives="filter", alpha_hat=config.alpha_nominal,
            filter_tau=tau,
        )  # fmt: skip
        kw = {"sample_time": 1e-3}
    else:
        ctrl, kw = make_controller(name, config, alpha, robot=robot, reference=ref)
    kw = dict(kw)
    if kw.get("sample_time") is not None:
        kw["lam0_measured"] = lam_d0
    return simulate(
        robot, _InputDisturbance(ctrl, d), t_final=t_final, alpha=alpha, q0=q_set,
        dq0=np.zeros(robot.n), **kw,
    )  # fmt: skip


def _disturbance_metrics(res, t_step):
    t = res.t
    ef = res.force_error[:, 0]
    em = res.motion_error[:, 0]
    before = t < t_step - 1e-12
    after = ~before
    return {
        "force_error_before_step": float(ef[before][-1]),
        "peak_force_error_after_step": float(np.max(np.abs(ef[after]))),
        "final_force_error": float(abs(ef[-1])),
        "force_settling_time_s": _settling_time(t, ef, t_step),
        "peak_motion_error_after_step_rad": float(np.max(np.abs(em[after]))),
        "final_motion_error_rad": float(abs(em[-1])),
    }


def _disturbance_experiment(robot, config, q_set, designs, progress):
    """A step input disturbance at rest on the final set point, and the PD filter scan."""
    t_step, t_final = _DISTURBANCE_T
    d_vec = np.asarray(_DISTURBANCE, dtype=float)

    def d(t):
        return d_vec if t >= t_step - 1e-12 else np.zeros_like(d_vec)

    q1s = float(q_set[robot._i1][0])
    ref = Reference(robot, lambda t: ([q1s], [0.0], [0.0]), lam=paper.LAMBDA_D, guess=q_set)
    runs, out = {}, {"disturbance_Nm": d_vec.tolist(), "t_step_s": t_step,
                     "t_final_s": t_final, "designs": {}, "filter_scan": []}  # fmt: skip
    for name in designs:
        res = _disturbance_run(name, robot, config, q_set, ref, d, t_final=t_final)
        runs[name] = res
        out["designs"][name] = _disturbance_metrics(res, t_step)
    progress.stage("filter scan of the 1 kHz PD realization")
    scan_runs = {}
    for tau in _FILTER_SCAN:
        entry = {"tau_s": tau, "sampled_loop_gain": None, "predicted_force_pole": None}
        try:
            import warnings

            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                res = _disturbance_run(name="pd", robot=robot, config=config, q_set=q_set,
                                       ref=ref, d=d, tau=tau, t_final=t_final)  # fmt: skip
            ok = bool(np.all(np.isfinite(res.lam)) and np.max(np.abs(res.force_error)) < 100)
        except (SlidingError, ArithmeticError, np.linalg.LinAlgError):
            res, ok = None, False  # the fast filters diverge (DivergenceError)
        entry["stable_in_simulation"] = ok
        if ok:
            entry.update(_disturbance_metrics(res, t_step))
            scan_runs[tau] = res
        out["filter_scan"].append(entry)
    return runs, scan_runs, out


def _stable_scale_range(pd, robot, q0, lam0, lo, hi):
    """Largest interval of uniform parameter scalings around 1 with a stable linear loop."""
    grid = np.unique(
        np.concatenate(
            [
                np.linspace(lo, hi, 151),
                1.0 - np.geomspace(1e-4, 1.0 - lo, 40),
                1.0 + np.geomspace(1e-4, hi - 1.0, 40),
                [1.0],
            ]
        )
    )
    nom = np.asarray(paper.ALPHA_TRUE)
    mre = np.array(
        [
            float(np.max(np.real(pd.closed_loop_poles(
                linearize(robot, q0, lam0, form="reduced", alpha=s * nom)))))
            for s in grid
        ]
    )  # fmt: skip
    stable = mre < 0
    i1 = int(np.argmin(np.abs(grid - 1.0)))
    a = b = i1
    while a > 0 and stable[a - 1]:
        a -= 1
    while b < grid.size - 1 and stable[b + 1]:
        b += 1
    rng = [float(grid[a]), float(grid[b])] if stable[i1] else None
    return grid, mre, rng


def _boundary_layer_rate(robot, reference, t_final, n=501):
    """``max_t [sum_i bar alpha_i (L^T Y1)_i^2 / epsilon + L^T L]`` along the reference.

    Inside the boundary layer the law gives ``L^T du/ds1 = -(sum_i bar alpha_i
    (L^T Y1)_i^2 / epsilon + L^T L)``, so the surface obeys ``A s1' ~ -S s1`` with
    ``A = L^T D L`` the true reduced inertia: the rate ``S / A``.  A zero-order hold with
    period ``Ts`` keeps that loop stable only while ``Ts S / A < 2`` (forward Euler
    stability); past it the boundary layer turns into a limit cycle at the sampling rate.
    """
    bar = np.asarray(paper.ALPHA_BOUND, dtype=float)
    best = 0.0
    for t in np.linspace(0.0, t_final, n):
        p = reference(float(t))
        L = robot.L(p.q)
        ly = (L.T @ robot.reduced_regressor(p.q, p.dq, p.dq1, p.ddq1)).ravel()
        best = max(best, float(np.sum(bar * ly**2)) / paper.EPSILON + float((L.T @ L)[0, 0]))
    return best


def _boundary_layer_gains(robot, S, alphas, Ts=1e-3):
    """``Ts S / A(alpha)`` per plant (``A = L^T D L`` at the operating point: on the circle
    it depends on ``q2*`` only)."""
    q = robot.operating_point
    L = robot.L(q)
    return np.array([Ts * S / float((L.T @ robot.inertia(q, a) @ L)[0, 0]) for a in alphas])


def _alpha_critical(robot, S, alpha_nom, Ts=1e-3):
    """The ``alpha`` at which ``Ts S / A = 2`` with ``beta, eta`` nominal (``A`` is affine
    in the parameters)."""
    q = robot.operating_point
    L = robot.L(q)
    a0 = float((L.T @ robot.inertia(q, [0.0, *alpha_nom[1:]]) @ L)[0, 0])
    a1 = float((L.T @ robot.inertia(q, [1.0, 0.0, 0.0]) @ L)[0, 0])
    return (Ts * S / 2.0 - a0) / a1


def _chattering_blowups(sweep, name, nominal, gains):
    cols = sweep.config.columns()
    ch = sweep.table[:, cols.index(f"{name}.chattering")]
    within = sweep.table[:, cols.index("within_bounds")] == 1
    bad = ch > 10.0 * nominal
    good = np.isfinite(ch) & ~bad
    return {
        "threshold": 10.0 * nominal,
        "count": int(np.sum(bad)),
        "count_within_bounds": int(np.sum(bad & within)),
        "min_gain_of_blowups": float(np.min(gains[bad])) if np.any(bad) else None,
        "max_gain_without_blowup": float(np.max(gains[good])) if np.any(good) else None,
    }


def _linear_sweep_stability(pd, robot, q0, lam0, alphas):
    unstable = 0
    for a in alphas:
        w = pd.closed_loop_poles(linearize(robot, q0, lam0, form="reduced", alpha=a))
        unstable += int(np.max(np.real(w)) >= 0)
    return unstable


def _random_error_stability(pds, robot, q0, lam0, seed):
    """Linear closed loops of each design under random relative parameter errors.

    For each level ``r`` of :data:`_RANDOM_ERRORS`, :data:`_RANDOM_DRAWS` plants with
    ``alpha_i = (1 + e_i) alpha_nom,i``, ``e_i`` independent and uniform in ``[-r, r]``
    (the same draws for every design).
    """
    nom = np.asarray(paper.ALPHA_TRUE, dtype=float)
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(2**32 - 1,)))
    out = {name: {"draws": _RANDOM_DRAWS, "levels": {}} for name in pds}
    for r in _RANDOM_ERRORS:
        worst = {name: -np.inf for name in pds}
        unstable = dict.fromkeys(pds, 0)
        for e in rng.uniform(-r, r, size=(_RANDOM_DRAWS, nom.size)):
            sys_ = linearize(robot, q0, lam0, form="reduced", alpha=(1.0 + e) * nom)
            for name, pd_ in pds.items():
                w = float(np.max(np.real(pd_.closed_loop_poles(sys_))))
                worst[name] = max(worst[name], w)
                unstable[name] += int(w >= 0)
        for name in pds:
            out[name]["levels"][f"{r:g}"] = {
                "relative_error": r,
                "unstable": unstable[name],
                "worst_max_real_pole": worst[name],
            }
    return out


def _force_channel(pd):
    """Gains of the contact-force channel of a design, from its linear model.

    ``static_force_loop_gain``: spectral radius of ``Lambda_u Kp_lambda``, the loop
    ``lambda -> u -> lambda`` closed by the proportional force gain (the limit of
    :func:`sliding.sampled_force_loop_gain` as ``tau -> inf``);
    ``static_force_loop_transfer``: the eigenvalues of the loop transfer
    ``-Lambda_u Kp_lambda`` (``u = -Kp_lambda lambda``), positive real ones meaning positive
    feedback of the force reading.
    ``disturbance_to_force_dc_gain``: ``||S_lambda (A - B Kp)^-1 B||``, the steady force
    error per unit constant input disturbance (or torque error of the feedforward), and
    ``open_loop_force_sensitivity`` ``||Lambda_u||``, the same without feedback.
    ``motion_stiffness_reference``: ``|p_1 p_2| ||D0 L0||``, the stiffness that the motion
    poles ask for on this inertia (the order of ``||Kp||``).
    """
    from ..pd import _force_sensitivity

    sys_ = pd.system
    A, B = np.asarray(sys_.A), np.asarray(sys_.B)
    k = pd.k
    Lu = _force_sensitivity(sys_, k)
    G = Lu @ np.asarray(pd.Kp)[:, 2 * k :]
    dc = -np.linalg.solve(A - B @ np.asarray(pd.Kp), B)[2 * k :, :]
    DL = np.asarray(sys_.E)[k:, k : 2 * k]
    mp = np.asarray(pd.motion_poles)
    return {
        "static_force_loop_gain": float(np.max(np.abs(np.linalg.eigvals(G)))),
        "static_force_loop_transfer": _complex_list(np.linalg.eigvals(-G)),
        "disturbance_to_force_dc_gain": float(np.linalg.norm(dc, 2)),
        "open_loop_force_sensitivity": float(np.linalg.norm(Lu, 2)),
        "motion_stiffness_reference": float(abs(np.prod(mp)) * np.linalg.norm(DL, 2)),
    }


_REALIZATION_CHECKS = REALIZATION_CHECKS
#: Length of the realization check on the paper's trajectory (s).
_REALIZATION_T = 0.5


def _realization_check(pd, robot, reference, alpha):
    """Run ``pd`` in each realization of :data:`_REALIZATION_CHECKS` on the first
    :data:`_REALIZATION_T` seconds of the paper's trajectory (nominal plant)."""
    import warnings

    rows = []
    lam_d0 = np.asarray(reference(0.0).lam, dtype=float)
    for key, text, derivatives, kw in _REALIZATION_CHECKS:
        kw = dict(kw)
        if derivatives == "exact":
            ctrl = PDController(pd, robot, reference, derivatives="exact", alpha_hat=alpha,
                                plant_alpha=alpha)  # fmt: skip
        else:
            ctrl = PDController(pd, robot, reference, derivatives="filter", alpha_hat=alpha,
                                filter_tau=PD_FILTER_TAU)  # fmt: skip
            kw["lam0_measured"] = lam_d0
        row = {"key": key, "realization": text, "stable": False, "diverged_at_s": None,
               "max_tracking_error_rad": None, "max_force_error": None}  # fmt: skip
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the loop-gain warning of the Newton solve
                res = simulate(robot, ctrl, t_final=_REALIZATION_T, alpha=alpha, q0=paper.Q0,
                               dq0=np.zeros(robot.n), **kw)  # fmt: skip
        except (SlidingError, ArithmeticError, np.linalg.LinAlgError) as exc:
            t_fail = getattr(exc, "t", float("nan"))
            row["diverged_at_s"] = _finite(t_fail)
            row["error"] = f"{type(exc).__name__}: {exc}"
        else:
            fe = float(np.max(np.abs(res.force_error)))
            row["stable"] = bool(np.all(np.isfinite(res.lam)) and fe < 100.0)
            row["max_tracking_error_rad"] = float(np.max(np.abs(res.q - res.q_d)))
            row["max_force_error"] = fe
            if "max_loop_gain" in res.info:
                row["max_loop_gain"] = _finite(res.info["max_loop_gain"])
        rows.append(row)
    return rows


def _complex_list(w):
    return [[float(np.real(v)), float(np.imag(v))] for v in np.asarray(w)]


# --------------------------------------------------------------------------- the study


def run_study(
    *,
    quick=False,
    out_dir="study-output",
    samples=None,
    executor=None,
    client=None,
    scheduler=None,
    seed=0,
    progress=True,
):
    """Run the comparison study on the paper's example and write the output folder.

    Parameters
    ----------
    quick : bool, optional
        Keep every 5 s simulation of the paper's set-up but run only
        :data:`QUICK_SAMPLES` robustness samples (instead of :data:`DEFAULT_SAMPLES`).
    out_dir : str or path-like, optional
        Output folder (created; existing files are overwritten).
    samples : int, optional
        Number of Monte Carlo samples (overrides ``quick``).
    executor : concurrent.futures.Executor or "serial", optional
        Where the sweep runs (default: a process pool over all cores).
    client : dask.distributed.Client, optional
        Run the sweep on this Dask cluster.
    scheduler : str, optional
        Address of a Dask scheduler (a client is created for the sweep).
    seed : int, optional
        Seed of the sweep (sample ``i`` uses ``SeedSequence(seed, spawn_key=(i,))``).
    progress : bool, optional
        Stage messages and a progress bar on standard error.

    Returns
    -------
    StudyResult

    Raises
    ------
    ArgumentError
        ``samples`` not a nonnegative integer, ``seed`` not an integer; ``dask`` missing
        for ``client``/``scheduler``.
    SimulationError
        A run on the paper's trajectory fails (none does with the study's designs).
    OSError
        ``out_dir`` cannot be created or written.

    Notes
    -----
    See the module notes for the steps, the choices and the files.  The default run takes
    about three minutes of two cores (the sweep: 200 plants x 3 designs x 5 s simulated at
    1 kHz), ``quick=True`` about 20 s.  A sweep sample whose simulation fails (most often
    a :class:`~sliding.exceptions.DivergenceError` beyond the bounds) is counted as a
    failure of that design, not raised.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Sections III-IV (the sliding-mode law and the example).
    "Synthesis of Proportional-Plus-Derivative Feedbacks for Descriptor Systems" (the seed
    paper of :func:`descriptor.place_pd`) and A. Bunse-Gerstner, V. Mehrmann, N. K.
    Nichols, SIAM J. Matrix Anal. Appl. 13 (1992) 46-67 (the PD design).
    N. H. McClamroch, D. Wang, IEEE Trans. Autom. Control 33 (1988) 419-426 (the
    reduced model that is linearized).

    Examples
    --------
    >>> from sliding.study import run_study
    >>> res = run_study(quick=True, samples=2, out_dir="study-quick",
    ...                 progress=False)  # doctest: +SKIP
    >>> res.metrics["linearization"]["full"]["index"]  # doctest: +SKIP
    3
    """
    t_start = time.perf_counter()
    if samples is not None and (
        isinstance(samples, bool) or not isinstance(samples, int | np.integer) or samples < 0
    ):
        raise ArgumentError(f"samples must be a nonnegative integer, got {samples!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ArgumentError(f"seed must be a nonnegative integer, got {seed!r}")
    n_samples = (
        int(samples) if samples is not None else (QUICK_SAMPLES if quick else DEFAULT_SAMPLES)
    )
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    prog = _Progress(progress)
    robot = paper.robot()
    reference = _MemoReference(paper.reference(robot))
    alpha_nom = np.asarray(paper.ALPHA_TRUE, dtype=float)

    # ------------------------------------------------------------ linearization
    prog.stage("linearization and analysis of both descriptor forms")
    q_design = robot.complete([math.radians(DESIGN_Q1_DEG)])
    lam0 = paper.LAMBDA_D
    systems = {f: linearize(robot, q_design, lam0, form=f) for f in FORMS}
    analysis = {
        f: feedback_analysis(systems[f], name=f"{f} form", random_trials=20, seed=seed)
        for f in FORMS
    }

    # ------------------------------------------------------------ PD design
    prog.stage("PD design by descriptor pole placement")
    pd = design_pd(robot, q0=q_design, force=lam0, motion_poles=MOTION_POLES,
                   force_poles=FORCE_POLES, derivative="force_rate")  # fmt: skip
    pd_tb = design_pd(robot, q0=q_design, force=lam0, motion_poles=MOTION_POLES,
                      force_poles=FORCE_POLES, derivative="toolbox")  # fmt: skip
    grid, mre_fr, rng_fr = _stable_scale_range(pd, robot, q_design, lam0, *SCALE_RANGE)
    _, mre_tb, rng_tb = _stable_scale_range(pd_tb, robot, q_design, lam0, *SCALE_RANGE)
    pds = {"force_rate": pd, "toolbox": pd_tb}
    prog.stage("linear robustness to random parameter errors; the realizations of both PD gains")
    random_errors = _random_error_stability(pds, robot, q_design, lam0, seed)
    force_channel = {name: _force_channel(d) for name, d in pds.items()}
    realizations = {
        name: _realization_check(d, robot, reference, alpha_nom) for name, d in pds.items()
    }
    config = SweepConfig(
        seed=int(seed),
        designs=("smc", "smc_force_loop", "pd", "pd_toolbox", "pd_toolbox_exact"),
        alpha_nominal=tuple(map(float, alpha_nom)),
        alpha_bound=tuple(map(float, paper.ALPHA_BOUND)),
        scale_low=SCALE_RANGE[0],
        scale_high=SCALE_RANGE[1],
        pd_Kp=tuple(tuple(map(float, r)) for r in pd.Kp),
        pd_Kd=tuple(tuple(map(float, r)) for r in pd.Kd),
        pd_filter_tau=PD_FILTER_TAU,
        k_f=FORCE_LOOP_GAIN,
        t_final=paper.T_FINAL,
        pd_toolbox_Kp=tuple(tuple(map(float, r)) for r in pd_tb.Kp),
        pd_toolbox_Kd=tuple(tuple(map(float, r)) for r in pd_tb.Kd),
    )

    # ------------------------------------------------------------ paper trajectory runs
    results = {}
    for name in _RUN_DESIGNS:
        prog.stage(f"simulating {DESIGN_LABELS[name]} on the paper's trajectory (5 s)")
        results[name] = simulate_design(name, config, alpha_nom, robot=robot, reference=reference)
    prog.stage(f"simulating {DESIGN_LABELS['pd_toolbox']} on the paper's trajectory (5 s)")
    toolbox_1khz = _try_design("pd_toolbox", config, alpha_nom, robot, reference)
    if not isinstance(toolbox_1khz, dict):
        results["pd_toolbox"] = toolbox_1khz
    prog.stage("the paper's joint-space reading of (16) and the slow modes (erratum 9)")
    results["smc_joint"] = paper.run(force_error="joint")
    comparison = paper.comparison(
        {"multiplier": results["smc"], "joint": results["smc_joint"]}, with_slow_mode=False
    )
    slow = {fe: paper.slow_mode(fe) for fe in ("multiplier", "joint")}

    # ------------------------------------------------------------ disturbance, filter
    prog.stage("force-disturbance experiment at the final set point")
    dist_runs, scan_runs, dist = _disturbance_experiment(
        robot,
        config,
        q_design,
        ("smc", "smc_force_loop", "pd", "pd_exact", "pd_toolbox_exact"),
        prog,
    )
    for entry in dist["filter_scan"]:
        tau = entry["tau_s"]
        entry["sampled_loop_gain"] = sampled_force_loop_gain(pd, tau)
        poles = filtered_loop_poles(pd, tau)
        entry["linear_poles_with_filter"] = _complex_list(poles)
        slow_pole = float(np.real(poles[0]))
        entry["predicted_force_settling_time_s"] = 3.0 / abs(slow_pole) if slow_pole < 0 else None

    # ------------------------------------------------------------ sweep
    prog.stage(
        f"robustness sweep: {n_samples} samples x {len(config.designs)} designs "
        f"({'Dask' if client is not None or scheduler is not None else 'local processes'})"
    )
    sweep = run_sweep(config, n_samples, executor=executor, client=client,
                      scheduler=scheduler, progress=prog.bar)  # fmt: skip
    alphas = sweep.table[:, 3:6]
    S_bl = _boundary_layer_rate(robot, reference, paper.T_FINAL)
    bl_gains = _boundary_layer_gains(robot, S_bl, alphas)
    bl_nominal = float(_boundary_layer_gains(robot, S_bl, [alpha_nom])[0])
    lin_unstable = {
        "force_rate": _linear_sweep_stability(pd, robot, q_design, lam0, alphas),
        "toolbox": _linear_sweep_stability(pd_tb, robot, q_design, lam0, alphas),
    }

    # ------------------------------------------------------------ metrics
    prog.stage("writing metrics, time series, figures and the report")
    m = {
        "schema": (
            "nested dicts: a dotted name such as smc.max_tracking_error_rad means "
            "metrics['smc']['max_tracking_error_rad']; tracking errors in rad (max over the "
            "joints), force errors in multiplier units lambda (f2 = -2 l1 l2 sin(q2*) lambda)"
        ),
        "model": {
            **{k: float(v) for k, v in PAPER_PHYSICAL.items()},
            "r": float({sym.name: v for sym, v in robot.constants.items()}["r"]),
            "alpha": float(alpha_nom[0]),
            "beta": float(alpha_nom[1]),
            "eta": float(alpha_nom[2]),
            "q2_star_deg": math.degrees(paper.Q0[1]),
            "lambda_d": paper.LAMBDA_D,
            "alpha_bound": list(paper.ALPHA_BOUND),
            "t_final_s": paper.T_FINAL,
        },
    }
    for name in (*_RUN_DESIGNS, "pd_toolbox"):
        if name in results:
            m[name] = design_metrics(
                results[name], robot, label=DESIGN_LABELS[name], realization=_REALIZATIONS[name]
            )
    if "pd_toolbox" not in results:
        m["pd_toolbox"] = {"label": DESIGN_LABELS["pd_toolbox"],
                           "realization": _REALIZATIONS["pd_toolbox"], **toolbox_1khz}  # fmt: skip
    m["smc_joint_reading"] = design_metrics(
        results["smc_joint"], robot, label="SMC, joint-space reading of (16)",
        realization="sampled 1 kHz",
    )  # fmt: skip
    m["paper_comparison"] = {
        "max_tracking_error_joint1_rad": {
            "paper": paper.PAPER_NUMBERS["max_tracking_error_joint1"],
            "ours": comparison["max_tracking_error_joint1"]["ours"],
            "ours_joint_reading": comparison["max_tracking_error_joint1"]["ours_joint_reading"],
        },
        "final_force_error": {
            "paper": paper.PAPER_NUMBERS["final_force_error"],
            "ours": comparison["final_force_error"]["ours"],
            "ours_joint_reading": comparison["final_force_error"]["ours_joint_reading"],
        },
    }
    smc = results["smc"]
    i_last = smc.t >= smc.t[-1] - 1.0
    s_final = float(smc.s[-1, 0])
    e_m_final = float(smc.motion_error[-1, 0])
    e_f_final = float(smc.e_f[-1, 0])
    fl = results["smc_force_loop"]
    m["erratum9"] = {
        "smc": {
            "final_sliding_surface": s_final,
            "max_abs_sliding_surface_last_second": float(np.max(np.abs(smc.s[i_last, 0]))),
            "final_motion_error_rad": e_m_final,
            "final_accumulated_force_error": e_f_final,
            "minus_lambda2_e_f_over_lambda1_rad": -paper.LAMBDA2 * e_f_final / paper.LAMBDA1,
            "final_force_error": float(smc.force_error[-1, 0]),
            "slow_mode_eigenvalue": slow["multiplier"].slow_eigenvalue,
            "slow_mode_time_constant_s": 1.0 / abs(slow["multiplier"].slow_eigenvalue),
            "equilibrium_q1_deg": float(math.degrees(slow["multiplier"].q[0])),
            "desired_q1_deg": DESIGN_Q1_DEG,
            "joint_reading_slow_mode_eigenvalue": slow["joint"].slow_eigenvalue,
        },
        "smc_force_loop": {
            "final_motion_error_rad": float(fl.motion_error[-1, 0]),
            "final_force_error": float(fl.force_error[-1, 0]),
            "k_f": FORCE_LOOP_GAIN,
        },
    }
    lin = {}
    for f in FORMS:
        d_ = analysis[f].to_dict()
        d_["state"] = list(systems[f].state_labels)
        lin[f] = d_
    m["linearization"] = {
        "design_point": {
            "q_deg": [math.degrees(v) for v in q_design],
            "lambda0": lam0,
            "u0": pd.equilibrium.u.tolist(),
        },
        **lin,
    }
    m["pd_design"] = {
        **pd.to_dict(),
        "force_share": pd.force_share.tolist(),
        "filter_tau_s": PD_FILTER_TAU,
        "sampled_force_loop_gain": sampled_force_loop_gain(pd, PD_FILTER_TAU),
        "linear_poles_with_filter": _complex_list(filtered_loop_poles(pd, PD_FILTER_TAU)),
        "inertia_left_by_acceleration_feedback": _inertia_left(pd),
        "stable_uniform_scale_range": rng_fr,
        "linear_unstable_sweep_samples": lin_unstable["force_rate"],
        "random_relative_errors": random_errors["force_rate"],
        **force_channel["force_rate"],
        "realizations": realizations["force_rate"],
        "realization_window_s": _REALIZATION_T,
        "sample_time_s": 1e-3,
        "toolbox_default_kd": {
            **pd_tb.to_dict(),
            "force_share": pd_tb.force_share.tolist(),
            "sampled_force_loop_gain": sampled_force_loop_gain(pd_tb, PD_FILTER_TAU),
            "linear_poles_with_filter": _complex_list(filtered_loop_poles(pd_tb, PD_FILTER_TAU)),
            "inertia_left_by_acceleration_feedback": _inertia_left(pd_tb),
            "stable_uniform_scale_range": rng_tb,
            "linear_unstable_sweep_samples": lin_unstable["toolbox"],
            "random_relative_errors": random_errors["toolbox"],
            **force_channel["toolbox"],
            "realizations": realizations["toolbox"],
        },
    }
    m["disturbance"] = dist
    sw = sweep.summary
    m["robustness"] = {
        "samples": sw["samples"],
        "seed": int(seed),
        "within_bounds": sw["within_bounds"],
        "beyond_bounds": sw["beyond_bounds"],
        "scale_range": list(SCALE_RANGE),
        "bound_ratio_range": sw["bound_ratio_range"],
        "backend": sweep.backend,
        "wall_time_s": sweep.wall_time,
        **{d: sw[d] for d in config.designs},
        "boundary_layer": {
            "rate_S": S_bl,
            "sampled_gain_nominal": bl_nominal,
            "alpha_critical": _alpha_critical(robot, S_bl, alpha_nom),
            "inertia_critical": 1e-3 * S_bl / 2.0,
            "stability_limit": 2.0,
            "chattering_blowups": {
                d: _chattering_blowups(sweep, d, m[d]["chattering_total"], bl_gains)
                for d in config.designs
                if "chattering_total" in m.get(d, {})
            },
        },
    }
    files = []
    # time series
    for name in (*_RUN_DESIGNS, "pd_toolbox"):
        if name not in results:
            continue
        p = out / f"{name}_timeseries.npz"
        _save_timeseries(p, results[name], name)
        files.append(p)
    p = out / "robustness_samples.npz"
    np.savez_compressed(p, table=sweep.table, columns=np.array(config.columns()))
    files.append(p)
    # figures and report
    from . import report as _report

    figs = _report.write_figures(
        out,
        robot=robot,
        results=results,
        dist_runs=dist_runs,
        scan_runs=scan_runs,
        sweep=sweep,
        grid=grid,
        mre={"force_rate": mre_fr, "toolbox": mre_tb},
        t_step=_DISTURBANCE_T[0],
        bl_gains=bl_gains,
    )
    files += figs
    m["timing"] = {"wall_time_s": None, "quick": bool(quick)}
    wall = time.perf_counter() - t_start
    m["timing"]["wall_time_s"] = wall
    p = out / "report.md"
    p.write_text(_report.markdown(m, figs, out), encoding="utf-8")
    files.append(p)
    p = out / "metrics.json"
    p.write_text(json.dumps(m, indent=2, default=_json_default), encoding="utf-8")
    files.append(p)
    prog.stage(f"done in {wall:.1f} s: {out}")
    return StudyResult(
        out_dir=out,
        metrics=m,
        files=tuple(files),
        results=results,
        sweep=sweep,
        pd=pd,
        analysis=analysis,
        wall_time=wall,
        pd_toolbox=pd_tb,
    )


def _try_design(name, config, alpha, robot, reference):
    """The 5 s run of ``name``, or a record of its failure (``failed``, ``failed_at_s``,
    ``error``) when the simulation diverges or fails."""
    import warnings

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return simulate_design(name, config, alpha, robot=robot, reference=reference)
    except (SlidingError, ArithmeticError, np.linalg.LinAlgError) as exc:
        return {
            "failed": True,
            "failed_at_s": _finite(getattr(exc, "t", float("nan"))),
            "error": f"{type(exc).__name__}: {exc}",
        }


def _inertia_left(pd):
    """``||D L + Kd_v|| / ||D L||``: how much inertia the acceleration feedback leaves."""
    k = pd.k
    E = np.asarray(pd.system.E)
    B = np.asarray(pd.system.B)
    DL = E[k:, k : 2 * k]
    EK = E + B @ np.asarray(pd.Kd)
    return float(np.linalg.norm(EK[k:, k : 2 * k]) / np.linalg.norm(DL))


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, complex):
        return [o.real, o.imag]
    raise TypeError(f"not JSON serializable: {type(o).__name__}")
