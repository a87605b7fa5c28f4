"""The sampled closed loop with real hardware and a compliant contact (not public).

:func:`sliding.simulate` calls :func:`run_realistic` instead of its ideal sampled loop
when any of ``actuator``, ``sensors``, ``friction`` or ``contact`` is given; the models
are those of :mod:`sliding.hardware` and :mod:`sliding.contact`, the order of the
operations in one sample is in the module notes of :mod:`sliding.hardware`.  The ideal
loop of :mod:`sliding.plant` is left as it is (its speed, its numbers).
"""

import math
from dataclasses import dataclass

import numpy as np

from ._integration import (
    FORCE_LIMIT_FACTOR,
    _check_finite_limit,
    _IntervalIntegrator,
    _reraise,
    _RK4Integrator,
    _SwitchedIntegrator,
    lag_substeps,
)
from ._kernels import plant_solution
from ._numerics import solve_small
from ._sampled import _evaluate_controller
from .contact import Compliant, compliant_guard
from .exceptions import ArgumentError, DimensionError
from .hardware import Actuator, Friction, Sensors

__all__ = ["Hardware", "hardware_options", "run_realistic"]


@dataclass
class Hardware:
    """The validated options of one run (arrays broadcast to the robot)."""

    actuator: object = None
    sensors: object = None
    friction: object = None
    contact: object = None


def hardware_options(actuator, sensors, friction, contact, sample_time, sensor_tau):
    """The validated options of :func:`sliding.simulate` as a :class:`Hardware`, or ``None``
    when all are off (the ideal loop runs)."""
    given = False
    for name, value, cls in (
        ("actuator", actuator, Actuator),
        ("sensors", sensors, Sensors),
        ("friction", friction, Friction),
        ("contact", contact, Compliant),
    ):
        if value is None:
            continue
        if not isinstance(value, cls):
            raise ArgumentError(
                f"{name} must be a sliding.{cls.__module__.split('.')[-1]}.{cls.__name__} "
                f"or None, got {value!r}"
            )
        given = True
    if not given:
        return None
    if sample_time is None:
        raise ArgumentError(
            "actuator, sensors, friction and contact need a sampled controller (sample_time)"
        )
    if sensors is not None and sensors.force_lag is not None and sensor_tau is not None:
        raise ArgumentError("give the force-sensor lag once: Sensors(force_lag=...) or sensor_tau")
    return Hardware(actuator, sensors, friction, contact)


_KEYS = ("t", "q", "dq", "lam", "lam_meas", "u", "q_d", "lam_d", "s", "e_f")


def _record(rec, ref, t, q, dq, lam, lam_meas, u, diag, u_cmd, q_meas, dq_meas):
    rec["t"].append(t)
    rec["q"].append(q.copy())
    rec["dq"].append(dq.copy())
    rec["lam"].append(np.array(lam, dtype=float))
    rec["lam_meas"].append(np.array(lam_meas, dtype=float))
    rec["u"].append(np.array(u, dtype=float))
    rec["u_cmd"].append(np.array(u_cmd, dtype=float))
    rec["q_meas"].append(np.array(q_meas, dtype=float))
    rec["dq_meas"].append(np.array(dq_meas, dtype=float))
    if ref is not None:
        p = ref(t)
        rec["q_d"].append(p.q)
        rec["lam_d"].append(p.lam)
    else:
        rec["q_d"].append(np.full(q.shape, np.nan))
        rec["lam_d"].append(np.full(np.shape(lam), np.nan))
    if "s" in diag:
        rec["s"].append(np.asarray(diag["s"], dtype=float))
    if "e_f" in diag:
        rec["e_f"].append(np.asarray(diag["e_f"], dtype=float))


def run_realistic(
    robot, plant, controller, nz, ft, q0, dq0, z0, lam0, lam0_given, t_final, Ts, tau,
    projection, opts, limit, hw,
):  # fmt: skip
    """The sampled loop with the options ``hw`` (a :class:`Hardware`); ``(record, info)``."""
    n, m = robot.n, robot.m
    N = int(round(t_final / Ts))
    if abs(N * Ts - t_final) > 1e-9 * t_final:
        raise ArgumentError("t_final must be a multiple of sample_time")
    act, sens, fric, contact = hw.actuator, hw.sensors, hw.friction, hw.contact
    # --- the models, broadcast to the robot (DimensionError on a wrong length)
    if act is not None:
        act.limits(n)
    step = sens.encoder_step(n) if sens is not None else None
    vel_exact = sens is None or sens.velocity_mode == "exact"
    if sens is not None:
        for name, v in (("force_noise", sens.force_noise), ("force_bias", sens.force_bias)):
            if np.ndim(v) and np.size(v) != m:
                raise DimensionError(
                    f"{name} has {np.size(v)} entries; the robot has {m} constraints"
                )
        noise = np.broadcast_to(np.asarray(sens.force_noise, dtype=float), (m,))
        bias = np.broadcast_to(np.asarray(sens.force_bias, dtype=float), (m,))
        lag = sens.force_lag if tau is None else tau
        d_samples, r_delay = sens.delay_split(Ts)
        rng = sens.generator() if np.any(noise) else None
    else:
        noise = bias = None
        lag, d_samples, r_delay, rng = tau, 0, 0.0, None
    if fric is not None and not fric.is_zero:
        fc, fv, fw = fric.coefficients(n)
        fcl, fvl, fwl = fc.tolist(), fv.tolist(), fw.tolist()
    else:
        fric = None
    nf = m if lag is not None else 0
    inv_lag = 0.0 if lag is None else 1.0 / lag
    n2 = 2 * n
    tanh = math.tanh
    pl = plant.pl

    def u_eff(ul, dql):
        if fric is None:
            return ul
        return [
            u - c * tanh(v / w) - b * v
            for u, c, b, w, v in zip(ul, fcl, fvl, fwl, dql, strict=True)
        ]

    # --- the plant: rigid (KKT with friction in the torque) or compliant (switched ODE)
    if contact is None:
        solved = plant_solution(robot)  # None for a large robot: the pivoted KKT solve
        cl, w = plant._cl, plant.w
        zeros = [0.0] * (n2 + nf)

        def solve(ql, dql, ul, t):
            """``[q''..., lambda...]``: the solved kernel, or the pivoted KKT solve."""
            if solved is not None:
                try:
                    sol = solved(ql, dql, ul, pl, cl, w)
                    plant.n_rhs += 1
                    return sol
                except ZeroDivisionError:
                    pass
            return plant.solve_lists(ql, dql, ul, t)  # pivoted; or the typed error

        def rhs(t, y, ul):
            # guarded (see _IntervalIntegrator); lists (RK4) or an array (scipy) in, a list out
            if integrate.failure is not None:
                return zeros
            try:
                yl = y if type(y) is list else y.tolist()
                dql = yl[n:n2]
                sol = solve(yl[:n], dql, u_eff(ul, dql), t)
                out = dql + sol[:n]
                if nf:
                    out += [(s - f) * inv_lag for s, f in zip(sol[n:], yl[n2:], strict=True)]
                return out
            except BaseException as exc:  # noqa: BLE001 - re-raised by the integrator
                integrate.failure = (float(t), exc)
                return zeros

        if opts["method"] == "rk4":
            integrate = _RK4Integrator(rhs, n2 + nf, substeps=lag_substeps(Ts, lag))
        else:
            integrate = _IntervalIntegrator(rhs, opts["method"], opts["rtol"], opts["atol"], Ts)

        def signals(q, dq, ul):
            """``(q'', lambda)`` at the state with the torque ``ul`` acting."""
            dql = dq.tolist()
            sol = solve(q.tolist(), dql, u_eff(ul, dql), 0.0)
            return np.array(sol[:n]), np.array(sol[n:])

    else:
        k_c, d_c = contact.coefficients(m)
        kin = robot._f["plant"]
        cl = robot._cl
        ul_zero = np.zeros(n)

        def accel(q, dq, ul, mode):
            # the model's kernel with Python lists (its cheapest call, see sliding.model)
            D, h, J, c, psi = kin(q.tolist(), dq.tolist(), pl, cl)
            psi = psi[0]
            lam = mode * (-k_c * psi - d_c * J.dot(dq))
            f = (ul_zero + u_eff(ul, dq.tolist())) - h[0] + J.T.dot(lam)
            plant.n_rhs += 1
            return solve_small(D, f), lam

        def rhs(t, y, ul, mode):
            if integrate.failure is not None:
                return np.zeros(n2 + nf)
            try:
                q, dq = y[:n], y[n:n2]
                ddq, lam = accel(q, dq, ul, mode)
                out = np.concatenate((dq, ddq))
                if nf:
                    out = np.concatenate((out, (lam - y[n2:]) * inv_lag))
                return out
            except BaseException as exc:  # noqa: BLE001 - re-raised by the integrator
                integrate.failure = (float(t), exc)
                return np.zeros(n2 + nf)

        def guard(y):
            psi, J = robot._k_psiJ(y[:n])
            return compliant_guard(psi, J.dot(y[n:n2]), k_c, d_c)

        integrate = _SwitchedIntegrator(rhs, guard, opts["method"], opts["rtol"], opts["atol"])

        def signals(q, dq, ul):
            psi, J = robot._k_psiJ(q)
            lam = contact.force(psi, J @ dq)
            return accel(q, dq, ul, (lam > 0.0).astype(float))[0], lam

    # --- the loop
    q, dq, z = q0.copy(), dq0.copy(), z0.copy()
    if contact is not None and not lam0_given:
        psi0, J0 = robot._k_psiJ(q0)
        lam0 = contact.force(psi0, J0 @ dq0)
    filt = lam0.copy() if nf else np.zeros(0)
    rec = {k: [] for k in (*_KEYS, "u_cmd", "q_meas", "dq_meas")}
    ref = getattr(controller, "reference", None)
    history = []  # commands u_cmd_0, u_cmd_1, ...
    applied = []  # drive outputs a_0, a_1, ... (a_j answers u_cmd_(j-d))
    a_end = None  # torque at the end of the previous interval
    acc_meas = np.zeros(n)
    lam_true = lam0
    q_meas_prev = None
    for k in range(N + 1):
        t = k * Ts
        try:
            if k:
                if projection and contact is None:
                    q, dq, _ = plant.project(q, dq)
                acc_meas, lam_true = signals(q, dq, a_end.tolist())
        except (ArithmeticError, ValueError) as exc:
            _reraise(exc, t, "the plant's equations")
        # readings
        base = filt[:m] if nf else lam_true
        if sens is not None:
            lam_meas = base + bias
            if rng is not None:
                lam_meas = lam_meas + noise * rng.standard_normal(m)
        else:
            lam_meas = np.array(base, dtype=float)
        q_meas = q.copy() if step is None else step * np.round(q / step)
        if vel_exact:
            dq_meas = dq.copy()
        elif k == 0:
            dq_meas = dq0.copy()
        else:
            dq_meas = (q_meas - q_meas_prev) / Ts
        q_meas_prev = q_meas
        try:
            u_cmd, dz, diag = _evaluate_controller(
                controller, t, q_meas, dq_meas, lam_meas, z, acc_meas
            )
        except (ArithmeticError, ValueError) as exc:
            _reraise(exc, t, "the controller")
        if not (math.isfinite(sum(u_cmd.tolist())) and math.isfinite(sum(dz.tolist()))):
            _check_finite_limit(t, None, u=u_cmd, **{"z'": dz})
        # delay and drive
        history.append(u_cmd.copy())
        target = history[max(0, k - d_samples)]
        prev = applied[-1] if applied else None
        a_k = act.apply(target, prev, Ts) if act is not None else target
        applied.append(a_k)
        a_start = (applied[-2] if k else a_k) if r_delay else a_k
        try:
            _, lam_plus = signals(q, dq, a_start.tolist())
        except (ArithmeticError, ValueError) as exc:
            _reraise(exc, t, "the plant's equations")
        _record(rec, ref, t, q, dq, lam_plus, lam_meas, a_start, diag, u_cmd, q_meas, dq_meas)
        if k == N:
            break
        if limit is not None:
            big = max(map(abs, a_start.tolist() + np.asarray(lam_plus).tolist()))
            if big > FORCE_LIMIT_FACTOR * limit:
                _check_finite_limit(t, limit, u=a_start, **{"lambda": np.asarray(lam_plus)})
        y = np.concatenate((q, dq, filt))
        t1 = (k + 1) * Ts
        if r_delay:
            y = integrate(t, t + r_delay, y, a_start.tolist())
            y = integrate(t + r_delay, t1, y, a_k.tolist())
        else:
            y = integrate(t, t1, y, a_k.tolist())
        a_end = a_k
        yl = y.tolist()
        if not math.isfinite(sum(yl)) or (limit is not None and max(map(abs, yl[:n2])) > limit):
            _check_finite_limit(t1, limit, q=y[:n], dq=y[n:n2], **{"sensor state": y[n2:]})
        q, dq = y[:n].copy(), y[n:n2].copy()
        filt = y[n2:].copy()
        z = z + Ts * dz
    info = {
        "mode": "sampled",
        "n_controller": N + 1,
        "max_loop_gain": float("nan"),
        "contact": "rigid" if contact is None else "compliant",
        "contact_switches": getattr(integrate, "n_switches", 0),
        "actuator": act,
        "sensors": sens,
        "friction": hw.friction,
        "contact_model": contact,
        "delay_samples": d_samples,
        "delay_fraction": r_delay,
    }
    if opts["method"] == "rk4":
        err = integrate.local_error
        info.update(
            rk4_local_error_q=max(err[:n]),
            rk4_local_error_dq=max(err[n:n2]),
            rk4_local_error_sensor=max(err[n2:], default=0.0),
            rk4_checks=integrate.n_checks,
        )
    return rec, info
