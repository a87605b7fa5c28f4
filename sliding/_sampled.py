"""The sampled closed loop of :func:`sliding.simulate` (not public).

At ``t_k = k Ts`` the controller reads ``q, q'`` and the force ``lambda(t_k^-)`` and its
output is held over ``[t_k, t_k+1]`` while the plant is integrated (an adaptive scipy code
or one fixed RK4 step, :mod:`sliding._integration`); the realizations and the solver
choice are described in the module notes of :mod:`sliding.plant`.  Also the recording
helpers shared with the continuous mode.
"""

import math

import numpy as np

from ._integration import (
    FORCE_LIMIT_FACTOR,
    _check_finite_limit,
    _IntervalIntegrator,
    _reraise,
    _RK4Integrator,
    _RK4Mechanical,
    lag_substeps,
)
from ._kernels import plant_solution
from ._numerics import solve_lists
from .exceptions import ArgumentError

__all__ = []


def _reference_of(controller):
    return getattr(controller, "reference", None)


def _evaluate_controller(controller, t, q, dq, lam_meas, z, acc_meas):
    """``(u, z', diagnostics)`` from ``update`` when the controller has it (one evaluation)."""
    upd = getattr(controller, "update", None)
    if upd is not None:
        u, dz, diag = upd(t, q, dq, lam_meas, z, acc_meas)
        return np.asarray(u, dtype=float), np.asarray(dz, dtype=float), diag
    u = np.asarray(controller.output(t, q, dq, lam_meas, z, acc_meas), dtype=float)
    dz = np.asarray(controller.state_derivative(t, q, dq, lam_meas, z, acc_meas), dtype=float)
    diag_fn = getattr(controller, "diagnostics", None)
    diag = diag_fn(t, q, dq, lam_meas, z, acc_meas) if diag_fn is not None else {}
    return u, dz, diag


def _record(rec, ref, t, q, dq, lam, lam_meas, u, diag):
    """Append the signals of one sample to ``rec`` (:func:`_new_record`), flat.

    Every signal is one flat list of floats (``extend``, not a list per sample: turning
    one flat list into an array costs a tenth of a list of short lists);
    :func:`_record_arrays` reshapes them once at the end of the run.
    """
    rec["t"].append(t)
    rec["q"].extend(q if type(q) is list else q.tolist())
    rec["dq"].extend(dq if type(dq) is list else dq.tolist())
    rec["lam"].extend(lam if type(lam) is list else np.asarray(lam, dtype=float).tolist())
    if type(lam_meas) is not list:
        lam_meas = np.array(lam_meas, dtype=float).tolist()
    rec["lam_meas"].extend(lam_meas)
    rec["u"].extend(u if type(u) is list else np.asarray(u, dtype=float).tolist())
    lean = getattr(ref, "_lists", None)
    if lean is not None:  # a Reference: its lists, no ReferencePoint built
        vals = lean(t)
        rec["q_d"].extend(vals[0])
        rec["lam_d"].extend(vals[3])
    elif ref is not None:
        p = ref(t)
        rec["q_d"].extend(np.asarray(p.q, dtype=float).tolist())
        rec["lam_d"].extend(np.asarray(p.lam, dtype=float).tolist())
    else:
        rec["q_d"].extend([math.nan] * len(q))
        rec["lam_d"].extend([math.nan] * len(lam))
    for key in ("s", "e_f"):
        if key in diag:
            v = diag[key]
            rec[key].extend(v if type(v) is list else np.asarray(v, dtype=float).ravel().tolist())
            rec["rows"][key] += 1


_RECORDED = ("t", "q", "dq", "lam", "lam_meas", "u", "q_d", "lam_d", "s", "e_f")


def _new_record():
    """An empty record of :func:`_record`: a flat list per signal and the row counts of the
    optional diagnostics ``s`` and ``e_f``."""
    rec = {k: [] for k in _RECORDED}
    rec["rows"] = {"s": 0, "e_f": 0}
    return rec


def _record_arrays(rec):
    """``rec`` with its flat lists reshaped into arrays, one row per sample (in place).

    ``s`` and ``e_f`` become ``None`` when the controller did not report them.
    """
    rows = rec.pop("rows")
    rec["t"] = np.array(rec["t"], dtype=float)
    N = rec["t"].size
    for key in _RECORDED[1:]:
        n_rows = rows.get(key, N)
        flat = rec[key]
        if key in rows and not n_rows:
            rec[key] = None
            continue
        rec[key] = np.array(flat, dtype=float).reshape(n_rows, len(flat) // n_rows)
    return rec


def _run_sampled(
    robot, plant, controller, nz, ft, q0, dq0, z0, lam0, t_final, Ts, tau, projection, opts,
    limit,
):  # fmt: skip
    n, m = robot.n, robot.m
    use_acc = "acceleration" in ft
    nf = (m + (n if use_acc else 0)) if tau is not None else 0
    N = int(round(t_final / Ts))
    if abs(N * Ts - t_final) > 1e-9 * t_final:
        raise ArgumentError("t_final must be a multiple of sample_time")
    q, dq, z = q0.copy(), dq0.copy(), z0.copy()
    lam_meas = lam0.copy()
    acc_meas = np.zeros(n)
    filt = np.concatenate((lam0, np.zeros(n if use_acc else 0))) if nf else np.zeros(0)
    rec = _new_record()
    n2 = 2 * n
    inv_tau = 0.0 if tau is None else 1.0 / tau

    # The first right-hand-side evaluation of an interval is at (t_k, y_k) with u_k: it gives
    # lambda(t_k^+); the last one of an explicit Runge-Kutta interval is at (t_k+1, y_k+1):
    # it gives lambda(t_k+1^-).  Both are checked before they are reused.
    calls = {"first": None, "last": None}

    rk4 = opts["method"] == "rk4"
    if not nf and not use_acc and hasattr(controller, "_update_lists"):
        return _run_lists(robot, plant, controller, q0, dq0, z0, lam0, N, Ts, projection, opts,
                          limit)  # fmt: skip

    def rhs(t, y, ul):
        # guarded (see _IntervalIntegrator): no exception may reach the Fortran integrators
        if integrate.failure is not None:
            return [0.0] * (n2 + nf) if rk4 else np.zeros(n2 + nf)
        try:
            yl = y if rk4 else y.tolist()  # the fixed-step RK4 works on lists
            sol = plant.solve_lists(yl[:n], yl[n:n2], ul, t)
            entry = (t, yl, sol)
            if calls["first"] is None:
                calls["first"] = entry
            calls["last"] = entry
            out = yl[n:n2] + sol[:n]  # (q', q''): one array from one list is the cheapest
            if nf:
                sig = sol[n:] + sol[:n] if use_acc else sol[n:]
                out += [(s - f) * inv_tau for s, f in zip(sig, yl[n2:], strict=True)]
            return out if rk4 else np.array(out)
        except BaseException as exc:  # noqa: BLE001 - re-raised when the integrator returns
            integrate.failure = (float(t), exc)
            return [0.0] * (n2 + nf) if rk4 else np.zeros(n2 + nf)

    if rk4 and not nf:
        # the lean right-hand side of the fixed step: the KKT kernel and its solve inline
        kkt, solve, N_kkt = plant._kkt, solve_lists, plant._N
        pl, cl, w = plant.pl, plant._cl, plant.w

        def rhs_rk4(t, yl, ul):
            dql = yl[n:]
            try:
                sol = solve(kkt(yl[:n], dql, ul, pl, cl, w), N_kkt)
            except np.linalg.LinAlgError:
                plant.solve_lists(yl[:n], dql, ul, t)  # raises the typed error
                raise  # pragma: no cover
            plant.n_rhs += 1
            if calls["first"] is None:
                calls["first"] = (t, yl, sol)
            return dql + sol[:n]

        integrate = _RK4Integrator(rhs_rk4, n2)
    elif rk4:
        integrate = _RK4Integrator(rhs, n2 + nf, substeps=lag_substeps(Ts, tau))
    else:
        integrate = _IntervalIntegrator(rhs, opts["method"], opts["rtol"], opts["atol"], Ts)
    ref = _reference_of(controller)
    u = ul = None
    pending_minus = None
    for k in range(N + 1):
        t = k * Ts
        try:
            if k:
                changed = False
                if projection:
                    q, dq, changed = plant.project(q, dq)
                if not nf:
                    if pending_minus is not None and not changed:
                        sol = pending_minus
                    else:
                        sol = plant.solve_lists(q.tolist(), dq.tolist(), ul, t)
                    acc_meas, lam_meas = np.array(sol[:n]), np.array(sol[n:])
        except (ArithmeticError, ValueError) as exc:
            _reraise(exc, t, "the plant's equations")
        if nf:
            lam_meas = filt[:m]
            if use_acc:
                acc_meas = filt[m:]
        try:
            u, dz, diag = _evaluate_controller(controller, t, q, dq, lam_meas, z, acc_meas)
        except (ArithmeticError, ValueError) as exc:
            _reraise(exc, t, "the controller")
        ul = u.tolist()
        if not (math.isfinite(sum(ul)) and math.isfinite(sum(dz.tolist()))):
            _check_finite_limit(t, None, u=u, **{"z'": dz})
        if k == N:
            lam_plus = plant.solve_lists(q.tolist(), dq.tolist(), ul, t)[n:]
            _record(rec, ref, t, q, dq, lam_plus, lam_meas, u, diag)
            break
        calls["first"] = calls["last"] = None
        t1 = (k + 1) * Ts
        if rk4:
            y0l = q.tolist() + dq.tolist() + filt.tolist()
            try:
                yl = integrate(t, t1, y0l, ul)
            except (ArithmeticError, ValueError) as exc:
                _reraise(exc, t, "the plant's equations")
        else:
            y0 = np.concatenate((q, dq, filt))
            y = integrate(t, t1, y0, ul)
            y0l = y0.tolist()
            yl = y.tolist()
        first, last = calls["first"], calls["last"]
        if first is not None and first[0] == t and (first[1] is y0l or first[1] == y0l[:n2]):
            lam_plus = first[2][n:]
        else:  # pragma: no cover - every scipy solver starts with f(t0, y0)
            lam_plus = plant.solve_lists(y0l[:n], y0l[n:n2], ul, t)[n:]
        _record(rec, ref, t, q, dq, lam_plus, lam_meas, u, diag)
        if limit is not None and max(map(abs, ul + lam_plus)) > FORCE_LIMIT_FACTOR * limit:
            _check_finite_limit(t, limit, u=u, **{"lambda": np.asarray(lam_plus)})
        if not math.isfinite(sum(yl)) or (limit is not None and max(map(abs, yl[:n2])) > limit):
            y = np.array(yl)
            _check_finite_limit(t1, limit, q=y[:n], dq=y[n:n2], **{"sensor state": y[n2:]})
        if last is not None and last[0] == t1 and last[1] == yl[:n2]:
            pending_minus = last[2]
        else:
            pending_minus = None
        q, dq = np.array(yl[:n]), np.array(yl[n:n2])
        if nf:
            filt = np.array(yl[n2:])
        z = z + Ts * dz
    info = {"mode": "sampled", "n_controller": N + 1, "max_loop_gain": float("nan")}
    if rk4:
        info.update(_rk4_info(integrate, n))
    return _record_arrays(rec), info


def _rk4_info(integrate, n):
    """The step-halving estimates of a fixed-step RK4 run for ``result.info``."""
    err = integrate.local_error
    return {
        "rk4_local_error_q": max(err[:n]),
        "rk4_local_error_dq": max(err[n : 2 * n]),
        "rk4_local_error_sensor": max(err[2 * n :], default=0.0),
        "rk4_checks": integrate.n_checks,
    }


def _run_lists(robot, plant, controller, q0, dq0, z0, lam0, N, Ts, projection, opts, limit):
    """The sampled loop of :func:`_run_sampled` on Python lists.

    For a controller with the list interface ``_update_lists(t, q, dq, lam, z) -> (u, z',
    diagnostics)`` (lists of floats in and out: :class:`~sliding.controller.
    SlidingModeController`), no sensor filter and no acceleration feedthrough: the same
    steps, checks and records as the general loop, without a numpy array per signal and
    sample (on these small vectors their construction costs more than the arithmetic), and
    the plant's solved kernel (:func:`~sliding._kernels.plant_solution`) for the
    accelerations and multipliers.  ``"rk4"`` steps the second-order form directly
    (:class:`~sliding._integration._RK4Mechanical`, whose first stage gives
    ``lambda(t_k^+)``); the adaptive codes integrate ``(q, q')`` as the general loop does,
    with ``lambda(t_k^+)`` from their first evaluation and ``lambda(t_k+1^-)`` from their
    last one (the first-same-as-last stage of the Dormand-Prince pairs) when it is at the
    end point and the projection left the state unchanged.
    """
    n = robot.n
    n2 = 2 * n
    kkt, N_kkt = plant._kkt, plant._N
    pl, cl, w = plant.pl, plant._cl, plant.w
    solved = plant_solution(robot)  # None for a large robot: the KKT kernel and a solve

    def solve(ql, dql, ul, t):
        """``[q''..., lambda...]``: the solved kernel, or the pivoted KKT solve."""
        try:
            if solved is not None:
                sol = solved(ql, dql, ul, pl, cl, w)
            else:
                sol = solve_lists(kkt(ql, dql, ul, pl, cl, w), N_kkt)
        except (ZeroDivisionError, np.linalg.LinAlgError):
            return plant.solve_lists(ql, dql, ul, t)  # pivoted; or the typed error
        plant.n_rhs += 1
        return sol

    rk4 = opts["method"] == "rk4"
    calls = [None, None]  # the first and the last evaluation of an interval (adaptive)
    zeros = np.zeros(n2)

    def rhs(t, y, ul):
        # guarded (see _IntervalIntegrator): no exception may reach the Fortran integrators
        if integrate.failure is not None:
            return zeros
        try:
            yl = y.tolist()
            dql = yl[n:]
            if solved is None:
                sol = solve(yl[:n], dql, ul, t)
            else:  # solve() inline: this is the innermost call of the run
                try:
                    sol = solved(yl[:n], dql, ul, pl, cl, w)
                    plant.n_rhs += 1
                except ZeroDivisionError:
                    sol = plant.solve_lists(yl[:n], dql, ul, t)  # pivoted; or the typed error
            entry = (t, yl, sol)
            if calls[0] is None:
                calls[0] = entry
            calls[1] = entry
            return dql + sol[:n]  # a list: the integrators convert it (cheaper than an array)
        except BaseException as exc:  # noqa: BLE001 - re-raised when the integrator returns
            integrate.failure = (float(t), exc)
            return zeros

    if rk4:
        integrate = _RK4Mechanical(solve, n)
    else:
        integrate = _IntervalIntegrator(rhs, opts["method"], opts["rtol"], opts["atol"], Ts)
    update = controller._update_lists
    ref = _reference_of(controller)
    ql, dql, zl = q0.tolist(), dq0.tolist(), z0.tolist()
    lam_meas = lam0.tolist()
    big_force = None if limit is None else FORCE_LIMIT_FACTOR * limit
    rec = _new_record()
    ul = pending_minus = None
    for k in range(N + 1):
        t = k * Ts
        if k:
            try:
                if projection:
                    qp, dqp = plant.project_lists(ql, dql)
                    if qp is not ql or dqp is not dql:  # moved: lambda(t_k^-) there
                        ql, dql, pending_minus = qp, dqp, None
                if pending_minus is None:
                    pending_minus = solve(ql, dql, ul, t)
                lam_meas = pending_minus[n:]
            except (ArithmeticError, ValueError) as exc:
                _reraise(exc, t, "the plant's equations")
        try:
            ul, dzl, diag = update(t, ql, dql, lam_meas, zl)
        except (ArithmeticError, ValueError) as exc:
            _reraise(exc, t, "the controller")
        if not (math.isfinite(sum(ul)) and math.isfinite(sum(dzl))):
            _check_finite_limit(t, None, u=ul, **{"z'": dzl})
        t1 = (k + 1) * Ts
        try:
            if rk4 or k == N:
                s1 = solve(ql, dql, ul, t)  # the first stage; lambda(t_k^+)
                lam_plus = s1[n:]
            if k == N:
                _record(rec, ref, t, ql, dql, lam_plus, lam_meas, ul, diag)
                break
            if rk4:
                q1, dq1 = integrate(t, t1, ql, dql, ul, s1)
                pending_minus = None
        except (ArithmeticError, ValueError) as exc:
            _reraise(exc, t, "the plant's equations")
        if not rk4:
            calls[0] = calls[1] = None
            y0l = ql + dql
            yl = integrate(t, t1, np.array(y0l), ul).tolist()
            first, last = calls
            if first is not None and first[0] == t and first[1] == y0l:
                lam_plus = first[2][n:]
            else:  # pragma: no cover - every scipy solver starts with f(t0, y0)
                lam_plus = solve(ql, dql, ul, t)[n:]
            pending_minus = (
                last[2] if last is not None and last[0] == t1 and last[1] == yl else None
            )
            q1, dq1 = yl[:n], yl[n:]
        _record(rec, ref, t, ql, dql, lam_plus, lam_meas, ul, diag)
        if big_force is not None and max(map(abs, ul + lam_plus)) > big_force:
            _check_finite_limit(t, limit, u=ul, **{"lambda": lam_plus})
        yl = q1 + dq1
        if not math.isfinite(sum(yl)) or (limit is not None and max(map(abs, yl)) > limit):
            _check_finite_limit(t1, limit, q=q1, dq=dq1)
        ql, dql = q1, dq1
        zl = [a + Ts * b for a, b in zip(zl, dzl, strict=True)]
    info = {"mode": "sampled", "n_controller": N + 1, "max_loop_gain": float("nan")}
    if rk4:
        info.update(_rk4_info(integrate, n))
    return _record_arrays(rec), info
