"""The ODE integrators of the simulator and its checks of a failing run (not public).

:func:`sliding.simulate` integrates the constrained dynamics between samples with the
solvers of :mod:`scipy.integrate` (``solve_ivp`` methods, or the ``ode`` codes for long
runs), turns their failures into :mod:`sliding.exceptions` errors with the time of the
failure, and stops a diverging run (:class:`~sliding.exceptions.DivergenceError`) when a
signal leaves its limit.  The choices are described in the module notes of
:mod:`sliding.plant`.
"""

import math

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, Radau, ode

from .exceptions import (
    DivergenceError,
    SimulationError,
    SlidingError,
)

__all__ = []


#: ``solve_ivp`` solver classes (driven directly, one object per sample interval).
_IVP_SOLVERS = {
    "RK23": RK23,
    "RK45": RK45,
    "DOP853": DOP853,
    "Radau": Radau,
    "BDF": BDF,
    "LSODA": LSODA,
}
#: Integrators of ``scipy.integrate.ode`` (Fortran codes, restarted at every sample).
_ODE_SOLVERS = ("dopri5", "dop853", "lsoda", "vode")


class _Guarded:
    """The failure protocol of the integrators: a right-hand side that must not raise
    (inside Fortran code) stores ``(t, exc)`` in :attr:`failure` and returns zeros; the
    integrator raises the stored exception, typed, once the call returns."""

    failure = None

    def _raise_failure(self):
        if self.failure is not None:
            t, exc = self.failure
            self.failure = None
            _reraise(exc, t, "the plant's equations")


class _IntervalIntegrator(_Guarded):
    """Integrate ``y' = fun(t, y, u)`` over one sample interval with a scipy solver.

    ``scipy.integrate.ode`` integrators are restarted at every sample with
    ``set_initial_value`` (the torque changes there); ``solve_ivp``'s ``OdeSolver``
    classes are constructed per interval and stepped directly.  In both cases the first
    step is the whole interval and the error control subdivides it when needed.

    An exception raised by ``fun`` cannot cross the Fortran codes of ``scipy.integrate.ode``
    (``dopri5``, ``dop853`` and ``vode`` keep calling back and finally report a misleading
    ``ValueError("Function to integrate must not return a tuple")``).  So ``fun`` must be
    guarded: it catches its first exception, stores ``(t, exception)`` in
    :attr:`failure` and returns zeros from then on (the code then finishes the interval at
    once); the stored exception is raised when the integrator returns, as a
    :class:`~sliding.exceptions.SimulationError` for an arithmetic error
    (:func:`_simulation_error`) and unchanged otherwise.  (The guard lives in ``fun``
    itself: a wrapper would cost one more Python call per evaluation.)
    """

    def __init__(self, fun, method, rtol, atol, Ts):
        self.fun = fun
        self.method = method
        self.rtol, self.atol = rtol, atol
        self.failure = None
        if method in _ODE_SOLVERS:
            self._ode = ode(fun).set_integrator(
                method, rtol=rtol, atol=atol, first_step=Ts, nsteps=100000
            )
        else:
            self._cls = _IVP_SOLVERS[method]

    def __call__(self, t0, t1, y0, u):
        if self.method in _ODE_SOLVERS:
            r = self._ode
            r.set_initial_value(y0, t0).set_f_params(u)
            y = r.integrate(t1)
            self._raise_failure()
            if not r.successful():
                raise SimulationError(
                    f"the integrator {self.method} failed at t = {r.t:.6g} s (return code "
                    f"{r.get_return_code()}: {_ODE_CODES.get(r.get_return_code(), 'failure')})",
                    t=float(r.t),
                    reason="integrator",
                )
            return y
        solver = self._cls(
            lambda t, y: self.fun(t, y, u),
            t0,
            y0,
            t1,
            rtol=self.rtol,
            atol=self.atol,
            first_step=t1 - t0,
        )
        while solver.status == "running" and self.failure is None:
            solver.step()
        self._raise_failure()
        if solver.status == "failed":
            raise SimulationError(
                f"the integrator {self.method} failed at t = {solver.t:.6g} s "
                f"({solver.message if hasattr(solver, 'message') else 'step failure'})",
                t=float(solver.t),
                reason="integrator",
            )
        return solver.y


#: Every ``RK4_CHECK_EVERY``-th sample interval of a fixed-step ``"rk4"`` run is also
#: integrated with two half steps (step halving) for the error estimate of ``result.info``.
RK4_CHECK_EVERY = 50


def lag_substeps(Ts, tau):
    """RK4 steps per sample interval ``Ts`` for a first-order lag ``tau`` (None: one):
    ``h <= tau / 4``, where RK4's damping of ``exp(-h / tau)`` is right to about 1e-5."""
    if tau is None or not tau > 0:
        return 1
    return max(1, math.ceil(4.0 * Ts / tau - 1e-9))


class _RK4Integrator(_Guarded):
    """Classical fourth-order Runge-Kutta steps over a sample interval, on Python lists.

    ``substeps`` equal steps per interval (default one; the simulator takes enough steps
    that a first-order sensor lag ``tau`` is stepped with ``h <= tau / 4``, where one step
    of ``h = tau`` would damp the filter 2 % wrong per sample).

    ``fun(t, y, u) -> y'`` takes and returns lists of floats (for the small states of
    these robots list arithmetic costs less than numpy's per-call overhead).  There is no
    error control: every :data:`RK4_CHECK_EVERY`-th interval (the first included) is
    integrated again with two steps of half the length, and the difference of the two
    results, times 16/15, estimates the local error of the full step (Richardson
    extrapolation: for a fourth-order method ``y_h - y(t_1) ~ 16/15 (y_h - y_h/2)``).  The
    largest estimate over the checked intervals is kept per state entry in
    :attr:`local_error` (the local error of one interval; the global error of the sampled
    closed loop is of the order of this estimate times the number of intervals when the
    loop does not damp it, usually much less).

    ``fun`` may raise: the exception propagates (no Fortran code in between).  A ``fun``
    written for the guarded integrators (storing ``(t, exc)`` in :attr:`failure` and
    returning zeros) works too: the stored exception is raised after the step.

    References
    ----------
    E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd
    ed., Springer, 1993, Sec. II.1 (the method) and II.4 (step halving).
    """

    method = "rk4"

    def __init__(self, fun, size, check_every=RK4_CHECK_EVERY, substeps=1):
        self.fun = fun
        self.substeps = max(1, int(substeps))
        self.failure = None
        self.check_every = int(check_every)
        self.local_error = [0.0] * size
        self.n_checks = 0
        self._count = 0

    def _step(self, t, y, u, h, k1=None):
        f = self.fun
        h2 = 0.5 * h
        if k1 is None:
            k1 = f(t, y, u)
        k2 = f(t + h2, [a + h2 * b for a, b in zip(y, k1, strict=True)], u)
        k3 = f(t + h2, [a + h2 * b for a, b in zip(y, k2, strict=True)], u)
        k4 = f(t + h, [a + h * b for a, b in zip(y, k3, strict=True)], u)
        h6 = h / 6.0
        return [
            a + h6 * (b1 + 2.0 * (b2 + b3) + b4)
            for a, b1, b2, b3, b4 in zip(y, k1, k2, k3, k4, strict=True)
        ], k1

    def __call__(self, t0, t1, y0, u):
        """``y(t1)`` from ``y(t0) = y0`` with the input ``u`` held (a list for a list ``y0``,
        an array for an array)."""
        if type(y0) is not list:
            return np.array(self(t0, t1, y0.tolist(), u))
        m = self.substeps
        h = (t1 - t0) / m
        y, k1 = self._step(t0, y0, u, h)
        for j in range(1, m):
            y, _ = self._step(t0 + j * h, y, u, h)
        if self._count % self.check_every == 0 and self.failure is None:
            y_fine, _ = self._step(t0, y0, u, 0.5 * h, k1)  # k1 = f(t0, y0) is shared
            for j in range(1, 2 * m):
                y_fine, _ = self._step(t0 + 0.5 * j * h, y_fine, u, 0.5 * h)
            _record_halving_error(self.local_error, y, y_fine)
            self.n_checks += 1
        self._count += 1
        self._raise_failure()
        return y


def _record_halving_error(err, coarse, fine):
    """Raise ``err[i]`` to the step-halving estimate ``16/15 |coarse_i - fine_i|`` of the
    local error of RK4 (order 4) where it is larger; a NaN propagates to the report."""
    for i, (a, b) in enumerate(zip(coarse, fine, strict=True)):
        e = abs(a - b) * (16.0 / 15.0)
        if not e <= err[i]:
            err[i] = e


class _RK4Mechanical:
    """The steps of :class:`_RK4Integrator` for ``q'' = a(t, q, q', u)``, on Python lists.

    ``solve(q, dq, u, t) -> [q''..., lambda...]`` (lists; the multipliers after the ``n``
    accelerations are ignored here).  The same classical Runge-Kutta method and the same
    arithmetic on the state ``(q, q')`` as :class:`_RK4Integrator` (its results are
    identical), with the stages written out for the second-order form: no right-hand-side
    wrapper and no concatenated state per stage (on these small states the Python calls
    and lists cost more than the plant's kernel).  The first stage ``solve(q0, dq0, u,
    t0)`` is given by the caller, who reads the multipliers ``lambda(t_k^+)`` from it.
    The step-halving estimate of every :data:`RK4_CHECK_EVERY`-th interval and the
    attributes :attr:`local_error` (``q`` entries, then ``q'``) and :attr:`n_checks` are
    those of :class:`_RK4Integrator`.

    References
    ----------
    E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd
    ed., Springer, 1993, Sec. II.1 (the method) and II.4 (step halving).
    """

    method = "rk4"

    def __init__(self, solve, n, check_every=RK4_CHECK_EVERY):
        self.solve = solve
        self.check_every = int(check_every)
        self.local_error = [0.0] * (2 * n)
        self.n_checks = 0
        self._count = 0

    def _step(self, t, q, dq, u, h, s1):
        solve = self.solve
        h2 = 0.5 * h
        # the stages k_i = (v_i, a_i): v_1 = dq, a_i = solve(...)[:n] (zip stops at n)
        q2 = [a + h2 * b for a, b in zip(q, dq, strict=True)]
        v2 = [a + h2 * b for a, b in zip(dq, s1, strict=False)]
        s2 = solve(q2, v2, u, t + h2)
        q3 = [a + h2 * b for a, b in zip(q, v2, strict=True)]
        v3 = [a + h2 * b for a, b in zip(dq, s2, strict=False)]
        s3 = solve(q3, v3, u, t + h2)
        q4 = [a + h * b for a, b in zip(q, v3, strict=True)]
        v4 = [a + h * b for a, b in zip(dq, s3, strict=False)]
        s4 = solve(q4, v4, u, t + h)
        h6 = h / 6.0
        q_new = [
            a + h6 * (b1 + 2.0 * (b2 + b3) + b4)
            for a, b1, b2, b3, b4 in zip(q, dq, v2, v3, v4, strict=True)
        ]
        dq_new = [
            a + h6 * (b1 + 2.0 * (b2 + b3) + b4)
            for a, b1, b2, b3, b4 in zip(dq, s1, s2, s3, s4, strict=False)
        ]
        return q_new, dq_new

    def __call__(self, t0, t1, q0, dq0, u, s1):
        """``(q(t1), q'(t1))`` from ``q(t0) = q0, q'(t0) = dq0`` with ``u`` held;
        ``s1 = solve(q0, dq0, u, t0)``."""
        h = t1 - t0
        q, dq = self._step(t0, q0, dq0, u, h, s1)
        if self._count % self.check_every == 0:
            h2 = 0.5 * h
            qf, dqf = self._step(t0, q0, dq0, u, h2, s1)
            qf, dqf = self._step(t0 + h2, qf, dqf, u, h2, self.solve(qf, dqf, u, t0 + h2))
            _record_halving_error(self.local_error, q + dq, qf + dqf)
            self.n_checks += 1
        self._count += 1
        return q, dq


#: Meaning of the negative return codes of the ``scipy.integrate.ode`` integrators.
_ODE_CODES = {
    -1: "too many steps (or, for vode, excess work)",
    -2: "tolerances too small (or excess accuracy requested)",
    -3: "step size became too small",
    -4: "the problem is probably stiff (or repeated error-test failures)",
    -5: "repeated convergence failures",
    -6: "an error weight became zero",
}


def _is_arithmetic(exc):
    """An exception of a numerical evaluation gone out of range (not a bug, not a typed
    error): an ``ArithmeticError`` (overflow, division by zero) or :mod:`math`'s
    ``ValueError("math domain error")``."""
    if isinstance(exc, SlidingError):
        return False
    if isinstance(exc, ArithmeticError):
        return True
    return isinstance(exc, ValueError) and "math domain error" in str(exc)


def _simulation_error(exc, t, where):
    """The exception to raise for ``exc`` caught at time ``t`` while evaluating ``where``.

    Arithmetic errors become a :class:`SimulationError` (``reason="arithmetic"``); typed
    errors of :mod:`sliding`, interrupts and other exceptions (bugs) are returned as they
    are.
    """
    if _is_arithmetic(exc):
        return SimulationError(
            f"{where} could not be evaluated at t = {t:.6g} s ({type(exc).__name__}: {exc}): "
            "the state has diverged or left the domain of the model",
            t=t,
            reason="arithmetic",
        )
    return exc


def _reraise(exc, t, where):
    """Raise :func:`_simulation_error` of ``exc`` (chained to it when it is a new error)."""
    err = _simulation_error(exc, t, where)
    if err is exc:
        raise exc
    raise err from exc


#: Torques (N m) and multipliers beyond ``FORCE_LIMIT_FACTOR * divergence_limit`` stop a
#: sampled run as diverged (1e12 by default).
FORCE_LIMIT_FACTOR = 1e6


def _check_finite_limit(t, limit, **signals):
    """Raise :class:`DivergenceError` if a signal is not finite or, for ``q`` and ``dq``,
    beyond ``limit`` (for ``u`` and ``lambda`` beyond ``FORCE_LIMIT_FACTOR * limit``;
    ``None``: no limit)."""
    for name, v in signals.items():
        v = np.asarray(v)
        if not v.size:
            continue
        big = float(np.max(np.abs(v)))
        if not math.isfinite(big):
            raise DivergenceError(
                f"the closed loop diverged at t = {t:.6g} s: {name} is not finite "
                f"({np.asarray(v).tolist()})",
                t=t,
                reason="non_finite",
                signal=name,
                value=big,
            )
        if limit is None or name not in _LIMITED:
            continue
        # a force loop can diverge without moving the robot (torques along J^T only change
        # the multiplier): torques and multipliers have their own, larger bound
        unit, factor = _LIMITED[name]
        if big > factor * limit:
            bound = "divergence_limit" if factor == 1.0 else f"{factor:g} * divergence_limit"
            raise DivergenceError(
                f"the closed loop diverged at t = {t:.6g} s: max |{name}| = {big:.3g}{unit} "
                f"exceeds {bound} = {factor * limit:g}",
                t=t,
                reason="limit",
                signal=name,
                value=big,
            )


#: The signals with a divergence bound: unit in messages, multiple of ``divergence_limit``.
_LIMITED = {
    "q": (" rad", 1.0),
    "dq": (" rad/s", 1.0),
    "u": ("", FORCE_LIMIT_FACTOR),
    "lambda": ("", FORCE_LIMIT_FACTOR),
}


#: Mode switches of the compliant contact located within one sample interval before the
#: integrator stops locating them (a grazing contact could switch without end).
_MAX_SWITCHES = 64


class _SwitchedIntegrator(_Guarded):
    """Integrate ``y' = fun(t, y, u, mode)`` over one interval with contact-mode events.

    ``mode`` is an array of 1.0 and 0.0 (one entry per contact: pushing or not), held fixed within
    a step so that ``fun`` is smooth there; ``guard(y)`` is the continuous switching
    function whose sign is the mode (``> 0``: pushing).  After every step of a
    ``solve_ivp`` solver class the guard is checked at the new point; when an entry has
    changed sign the first crossing is located on the step's dense output with Brent's
    method (``scipy.optimize.brentq``), the state there is taken from the dense output,
    the mode of the crossing entries flips, and a new solver starts from that point.  The
    failure guard of ``fun`` is that of :class:`_IntervalIntegrator`.
    """

    def __init__(self, fun, guard, method, rtol, atol):
        if method not in _IVP_SOLVERS:
            raise ValueError(method)
        self.fun, self.guard = fun, guard
        self._cls = _IVP_SOLVERS[method]
        self.method = method
        self.rtol, self.atol = rtol, atol
        self.failure = None
        self.mode = None
        self.n_switches = 0

    def _crossing(self, dense, ta, tb, sign):
        """Earliest ``t`` in ``[ta, tb]`` where an entry of ``sign * guard`` reaches 0."""
        from scipy.optimize import brentq

        best, rows = tb, []
        g_a = sign * self.guard(dense(ta))
        g_b = sign * self.guard(dense(tb))
        for i in np.flatnonzero(g_b < 0.0).tolist():
            if g_a[i] <= 0.0:
                ti = ta
            else:
                ti = brentq(
                    lambda s, i=i: sign[i] * self.guard(dense(s))[i],
                    ta,
                    tb,
                    xtol=1e-15 * max(1.0, abs(tb)),
                    rtol=1e-15,
                )
            if ti < best - 1e-15 * max(1.0, abs(tb)):
                best, rows = ti, [i]
            elif abs(ti - best) <= 1e-15 * max(1.0, abs(tb)):
                rows.append(i)
        return best, rows

    def __call__(self, t0, t1, y0, u):
        if self.mode is None:
            self.mode = self.guard(y0) > 0.0
        t, y = t0, y0
        switches = 0
        tiny = 1e-12 * max(1.0, abs(t1))
        while t1 - t > tiny:
            mode = self.mode.astype(float)  # 1.0 pushing, 0.0 not
            solver = self._cls(
                lambda tt, yy, mode=mode: self.fun(tt, yy, u, mode),
                t,
                y,
                t1,
                rtol=self.rtol,
                atol=self.atol,
                first_step=t1 - t,
            )
            restarted = False
            while solver.status == "running" and self.failure is None:
                ta = solver.t
                solver.step()
                if solver.status == "failed":
                    break
                sign = 2.0 * mode - 1.0
                if not np.any(sign * self.guard(solver.y) < 0.0):
                    continue
                if switches >= _MAX_SWITCHES:  # grazing: take the mode of the state
                    self.mode = self.guard(solver.y) > 0.0
                    t, y = solver.t, solver.y
                else:
                    ts, rows = self._crossing(solver.dense_output(), ta, solver.t, sign)
                    y = solver.dense_output()(ts) if ts < solver.t else solver.y
                    t = ts
                    self.mode[rows] = ~self.mode[rows]
                    switches += 1
                    self.n_switches += 1
                restarted = True
                break
            self._raise_failure()
            if solver.status == "failed":
                raise SimulationError(
                    f"the integrator {self.method} failed at t = {solver.t:.6g} s "
                    f"({getattr(solver, 'message', 'step failure')})",
                    t=float(solver.t),
                    reason="integrator",
                )
            if not restarted:
                return solver.y
        return y
