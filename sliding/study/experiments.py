"""The experiments of the comparison study (not public): each one a pure function of its
inputs, called by the stages of :mod:`sliding.study.stages`."""

import math
import warnings

import numpy as np

from .. import paper
from ..exceptions import SlidingError
from ..linearization import linearize
from ..pd import PDController, _force_sensitivity
from ..plant import simulate
from ..reference import Reference
from ._sweep import _Gains, make_controller, simulate_design
from .config import REALIZATION_CHECKS


def _finite(x):
    x = float(x)
    return x if math.isfinite(x) else None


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


def _disturbance_experiment(robot, config, q_set, designs, progress, study, slow_tau=None):
    """A step input disturbance at rest on the final set point, and the PD filter scan
    (``study``: the :class:`~sliding.study.StudyConfig`).

    ``slow_tau`` maps a design to the time constant of its slowest closed-loop mode (s);
    that design runs until ``study.disturbance_time_constants`` of them have passed after
    the step (at least until ``study.disturbance_t[1]``), so that its "final" values are
    values after the slow mode has settled (the SMC's 12 s mode of erratum 9), not
    0.5 s into it."""
    t_step, t_final_base = study.disturbance_t
    slow_tau = dict(slow_tau or {})
    d_vec = np.asarray(study.disturbance, dtype=float)

    def d(t):
        return d_vec if t >= t_step - 1e-12 else np.zeros_like(d_vec)

    q1s = float(q_set[robot._i1][0])
    ref = Reference(robot, lambda t: ([q1s], [0.0], [0.0]), lam=paper.LAMBDA_D, guess=q_set)
    runs, out = {}, {"disturbance_Nm": d_vec.tolist(), "t_step_s": t_step,
                     "t_final_s": t_final_base, "designs": {}, "filter_scan": []}  # fmt: skip
    n_tc = study.disturbance_time_constants
    for name in designs:
        tau_slow = slow_tau.get(name)
        t_final = t_final_base
        if tau_slow is not None and math.isfinite(tau_slow):
            t_final = max(t_final_base, t_step + n_tc * tau_slow)
            if study.disturbance_max_t_final is not None:  # --quick: not settled
                t_final = min(t_final, max(study.disturbance_max_t_final, t_final_base))
            t_final = math.ceil(t_final / study.sample_time - 1e-9) * study.sample_time
        res = _disturbance_run(name, robot, config, q_set, ref, d, t_final=t_final)
        runs[name] = res
        entry = _disturbance_metrics(res, t_step)
        entry["t_final_s"] = float(res.t[-1])
        entry["slowest_time_constant_s"] = tau_slow
        entry["time_constants_after_step"] = (
            (float(res.t[-1]) - t_step) / tau_slow if tau_slow else None
        )
        out["designs"][name] = entry
    progress.stage("filter scan of the 1 kHz PD realization")
    scan_runs = {}
    for tau in study.filter_scan:
        entry = {"tau_s": tau, "sampled_loop_gain": None, "predicted_force_pole": None}
        t_final = t_final_base
        try:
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


def _boundary_layer_rate(robot, reference, t_final, n=501, epsilon=None):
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
        eps = paper.EPSILON if epsilon is None else epsilon
        best = max(best, float(np.sum(bar * ly**2)) / eps + float((L.T @ L)[0, 0]))
    return best


def _layer_inertia(robot, q, alpha, contact="rigid"):
    """The inertia the sampled boundary layer drives: ``L^T D L`` on a rigid contact, and
    ``1 / (L^T D^-1 L)`` on a compliant one (the dependent joints are not held at the
    sampling rate; ``D11 - D12^2 / D22`` for the paper's ``L = [1, 0]^T``)."""
    L = robot.L(q)
    D = robot.inertia(q, alpha)
    if contact == "compliant":
        return 1.0 / float((L.T @ np.linalg.solve(D, L))[0, 0])
    return float((L.T @ D @ L)[0, 0])


def _boundary_layer_gains(robot, S, alphas, Ts=1e-3, contact="rigid"):
    """``Ts S / A(alpha)`` per plant (``A`` of :func:`_layer_inertia` at the operating
    point: on the circle it depends on ``q2*`` only)."""
    q = robot.operating_point
    return np.array([Ts * S / _layer_inertia(robot, q, a, contact) for a in alphas])


def _alpha_critical(robot, S, alpha_nom, Ts=1e-3):
    """The ``alpha`` at which ``Ts S / A = 2`` with ``beta, eta`` nominal (``A`` is affine
    in the parameters)."""
    q = robot.operating_point
    L = robot.L(q)
    a0 = float((L.T @ robot.inertia(q, [0.0, *alpha_nom[1:]]) @ L)[0, 0])
    a1 = float((L.T @ robot.inertia(q, [1.0, 0.0, 0.0]) @ L)[0, 0])
    return (Ts * S / 2.0 - a0) / a1


def _sample_robots(sweep):
    """``(robot, reference, alpha, values)`` of each sweep sample (physical columns)."""
    from ._sweep import _plant_setup

    cols = sweep.config.columns()
    tab = sweep.table
    names = ("l1", "l2", "sample_time", "epsilon")
    for row in tab:
        values = {c: float(row[cols.index(c)]) for c in names}
        robot, ref = _plant_setup(values)
        yield robot, ref, row[3:6], values


def _sweep_contact_model(sweep):
    """``"compliant"`` or ``"rigid"``: the contact of the sweep's plants."""
    c = (getattr(sweep, "summary", None) or {}).get("contact") or {}
    return "compliant" if c.get("model") == "compliant" else "rigid"


def _sweep_boundary_layer_gains(sweep, t_final):
    """``Ts S / A(alpha_true)`` per sweep plant, each with its own robot, epsilon and Ts
    (``A`` for the sweep's contact model, :func:`_layer_inertia`)."""
    contact = _sweep_contact_model(sweep)
    out = []
    for robot, ref, alpha, v in _sample_robots(sweep):
        S = _boundary_layer_rate(robot, ref, t_final, n=101, epsilon=v["epsilon"])
        out.append(
            _boundary_layer_gains(robot, S, [alpha], Ts=v["sample_time"], contact=contact)[0]
        )
    return np.array(out)


def _sweep_linear_stability(pd, q1, lam0, sweep):
    """Unstable linear closed loops of ``pd``'s gains on the sweep's plants."""
    unstable = 0
    for robot, _, alpha, _ in _sample_robots(sweep):
        q0 = robot.complete([q1])
        w = pd.closed_loop_poles(linearize(robot, q0, lam0, form="reduced", alpha=alpha))
        unstable += int(np.max(np.real(w)) >= 0)
    return unstable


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


def _random_error_stability(pds, robot, q0, lam0, seed, levels, draws):
    """Linear closed loops of each design under random relative parameter errors.

    For each level ``r`` of ``levels``, ``draws`` plants with
    ``alpha_i = (1 + e_i) alpha_nom,i``, ``e_i`` independent and uniform in ``[-r, r]``
    (the same draws for every design).
    """
    nom = np.asarray(paper.ALPHA_TRUE, dtype=float)
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(2**32 - 1,)))
    out = {name: {"draws": draws, "levels": {}} for name in pds}
    for r in levels:
        worst = {name: -np.inf for name in pds}
        unstable = dict.fromkeys(pds, 0)
        for e in rng.uniform(-r, r, size=(draws, nom.size)):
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


def _realization_check(pd, robot, reference, alpha, *, filter_tau, window):
    """Run ``pd`` in each realization of :data:`~sliding.study.config.REALIZATION_CHECKS`
    on the first ``window`` seconds of the paper's trajectory (nominal plant)."""
    rows = []
    lam_d0 = np.asarray(reference(0.0).lam, dtype=float)
    for key, text, derivatives, kw in REALIZATION_CHECKS:
        kw = dict(kw)
        if derivatives == "exact":
            ctrl = PDController(pd, robot, reference, derivatives="exact", alpha_hat=alpha,
                                plant_alpha=alpha)  # fmt: skip
        else:
            ctrl = PDController(pd, robot, reference, derivatives="filter", alpha_hat=alpha,
                                filter_tau=filter_tau)  # fmt: skip
            kw["lam0_measured"] = lam_d0
        row = {"key": key, "realization": text, "stable": False, "diverged_at_s": None,
               "max_tracking_error_rad": None, "max_force_error": None}  # fmt: skip
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the loop-gain warning of the Newton solve
                res = simulate(robot, ctrl, t_final=window, alpha=alpha, q0=paper.Q0,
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


def _try_design(name, config, alpha, robot, reference):
    """The 5 s run of ``name``, or a record of its failure (``failed``, ``failed_at_s``,
    ``error``) when the simulation diverges or fails."""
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
