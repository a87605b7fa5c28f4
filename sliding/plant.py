"""Simulation of the constrained plant under a (sampled or continuous) controller.

The plant is the full constrained dynamics, ``n`` coordinates and ``m`` multipliers, built
from a :class:`~sliding.model.ConstrainedRobot` with the *true* parameters; the controller
carries its own model and estimates.  At every evaluation the multipliers are solved from
the constraint at acceleration level with Baumgarte stabilisation,

.. math::

    \\begin{bmatrix} D & -J^T \\\\ J & 0 \\end{bmatrix}
    \\begin{bmatrix} \\ddot q \\\\ \\lambda \\end{bmatrix} =
    \\begin{bmatrix} u - B\\dot q - G \\\\
        -\\dot J \\dot q - 2\\omega J \\dot q - \\omega^2 \\psi \\end{bmatrix},

and (in sampled mode) the state is projected back onto the manifold after every sample
interval (``D``-weighted minimum-norm corrections of ``q`` and ``q'``).

How the algebraic loop is realized (erratum 15)
-----------------------------------------------
A controller whose output uses the current force (``"force"`` in its ``feedthrough``)
forms an algebraic loop with the plant, since ``lambda`` is fixed by ``u``.  Three
realizations are available:

``sample_time=Ts`` (default ``1e-3``, a 1 kHz digital controller)
    ``u`` is computed at ``t_k = k Ts`` and held (zero-order hold).  The force the
    controller sees at ``t_k`` is the one measured at ``t_k`` *before* the new torque
    acts, ``lambda(t_k^-)`` (produced by ``u_{k-1}``): what a real controller reads from
    its force sensor.  Controller states are integrated by forward Euler (emulation).
    The loop becomes the iteration ``lambda_k = Lambda_plant(u(lambda_{k-1}))``, stable
    when the loop gain is below one.
``sensor_tau=tau``
    The force sensor is a first-order low-pass ``lambda_m' = (lambda - lambda_m) / tau``
    integrated with the plant (combinable with either of the other two).
``sample_time=None, sensor_tau=None``
    Continuous-time controller with an ideal sensor: the loop ``lambda = Lambda_plant(u(
    lambda))`` is solved at every evaluation by Newton's method (finite-difference
    Jacobian); :class:`~sliding.exceptions.AlgebraicLoopError` when it has no solution,
    and the largest loop gain met is reported (``>= 1``: uniqueness not guaranteed).

A controller that uses the acceleration (``"acceleration"`` in ``feedthrough``, e.g. a
PD law designed on a descriptor model) is handled the same way with ``q''`` added to the
loop unknowns (sampled: ``q''(t_k^-)``; filter: a low-pass on ``q''`` too).

On the paper's example the choice changes the tracking and force errors by a few per
cent (at most 5 %) and the chattering (total variation of ``u``) by a factor up to 3.5:
the exact loop chatters least, the 1 kHz loop with the last measured force about twice as
much, a 5 ms sensor filter (phase lag) most (:func:`sliding.paper.loop_realizations`).
The exact loop's gain stays below 0.6, so its solution is unique and the sampled iteration
``lambda_k = G(lambda_{k-1})`` converges.

Plugging in another controller
------------------------------
Any object with ``n_states``, ``feedthrough``, ``initial_state``, ``output`` and
``state_derivative`` (see :class:`sliding.controller.Controller`) can be simulated; its
own model (a linearization, other parameter estimates) is its business, the plant always
uses the true parameters.  For example a joint-space PD law around a set point ``q_s``
with gravity compensation and a force feedforward::

    class PD:
        n_states = 0
        feedthrough = frozenset()          # {"force"} / {"acceleration"} if it uses them
        def __init__(self, robot, q_s, lam_s, Kp, Kd):
            ...
        def initial_state(self, t0, q0, dq0):
            return np.zeros(0)
        def output(self, t, q, dq, lam, z, ddq=None):
            return (self.robot.gravity(q, self.alpha_hat) - self.Kp @ (q - self.q_s)
                    - self.Kd @ dq - self.robot.jacobian(q).T @ self.lam_s)
        def state_derivative(self, t, q, dq, lam, z, ddq=None):
            return np.zeros(0)

    simulate(robot, PD(...), t_final=5.0, alpha=true_alpha)

A controller without a ``reference`` attribute gets NaN ``q_d`` / ``lambda_d`` in the result
(give it a :class:`~sliding.reference.Reference` as ``reference`` to get the errors).

Solvers
-------
Between samples the torque is constant and the plant is smooth and non-stiff (the
boundary-layer stiffness lives in the *sampled* feedback, not in the plant), so the default
integrates each sample interval with the Dormand-Prince pair (``"dopri5"`` of
``scipy.integrate.ode``, the Fortran DOPRI5; the same pair as ``RK45`` without its Python
bookkeeping): one step per 1 ms interval meets ``rtol = 1e-8``.  The implicit codes
(Radau, BDF, LSODA) restart at every sample and cost 2-10 times more.  In the
continuous-time realization the boundary layer (``bar alpha_i |L^T Y1|^2 / epsilon``, of
order 10^3 1/s) is inside the right-hand side: explicit ``RK45`` needs about four times
more evaluations than ``LSODA``/``BDF``, so the default there is ``LSODA``.  The benchmark
``benchmarks/bench_sliding.py`` measures the alternatives.

``method="rk4"`` (sampled mode) takes instead one classical fourth-order Runge-Kutta step
per sample interval, on Python floats: five plant evaluations per sample (four stages and
the force ``lambda(t_k^-)`` read by the controller) instead of the seven of ``dopri5``,
and no error control.  Its accuracy is checked by step halving: every 50th interval (the
first included) is also integrated with two half steps, and the largest estimate ``16/15
|y_h - y_h/2|`` of the local error of one interval is reported in ``result.info``
(``rk4_local_error_q`` in rad, ``rk4_local_error_dq`` in rad/s, and the number of
checked intervals ``rk4_checks``).  On the paper's closed loops the estimate is about
1e-15 rad and the 5 s runs agree with ``dopri5`` to about 1e-14 rad (the batch engine
:mod:`sliding.batch` steps the same way); a fast mode of the plant or of a sensor filter
(``sensor_tau`` of the order of the sample time or less) makes the fixed step inaccurate
or unstable, which the estimate shows.  The adaptive ``dopri5`` stays the default (the
reference runs of :mod:`sliding.paper` use it).

``"rk4"`` is the fast path: a 5 s run of the paper's example takes about 0.12 s of one
core (about 40 times faster than real time), the default ``dopri5`` about 0.16 s (about
30 times; ``benchmarks/bench_sliding.py``, goal 2).  Both run the sliding-mode controller
on Python floats (its ``_update_lists``: the law with its saturation and torque is one
compiled kernel), solve the plant with one compiled block elimination per evaluation
(robots of up to three joints) and record flat lists reshaped once at the end; ``"rk4"``
also steps the second-order form ``q'' = a(q, q', u)`` directly, without a right-hand-side
wrapper.  The force reading ``lambda(t_k^-)`` and the first stage at ``t_k`` are two
plant solves at the same state (the reading fixes the new torque, so they cannot be one;
``lambda`` is affine in ``u``, but for two joints forming that map costs as much as the
solve).  The Fortran integrators of ``scipy.integrate.ode`` keep global state: run
concurrent simulations in processes, not threads (or pass a ``solve_ivp`` method such as
``"RK45"``).

When a run fails
----------------
A closed loop that diverges stops with a
:class:`~sliding.exceptions.DivergenceError` (a
:class:`~sliding.exceptions.SimulationError`) that gives the time, the signal and its size:
after every sample interval (sampled mode) or step (continuous mode) the joint positions
and velocities must stay finite and below ``divergence_limit`` (``1e6`` rad, rad/s by
default), the torques and multipliers finite and, in sampled mode, below
``FORCE_LIMIT_FACTOR * divergence_limit`` (a force loop can diverge without moving the
robot), and the controller states finite.  An exception inside
the plant's right-hand side is caught before it reaches the Fortran integrators (which turn
it into ``ValueError("Function to integrate must not return a tuple")``) and re-raised
after the interval: an overflow or a ``math domain error`` of the model's equations as a
:class:`~sliding.exceptions.SimulationError` with ``reason="arithmetic"``, a typed error
of :mod:`sliding` (singular constrained dynamics, say) as it is.  A solver that gives up
gives ``reason="integrator"`` with its return code explained.
"""

import math
import time
import warnings
from operator import mul

import numpy as np
import scipy.linalg as sla
from scipy.integrate import solve_ivp

from ._integration import (
    _IVP_SOLVERS,
    _ODE_SOLVERS,
    _check_finite_limit,
    _reraise,
)
from ._kernels import constraint_residuals, psi_jacobian
from ._numerics import as_positive, as_vector, solve_lists, solve_small
from ._realistic import hardware_options, run_realistic
from ._sampled import (
    _evaluate_controller,
    _new_record,
    _record,
    _record_arrays,
    _reference_of,
    _run_sampled,
)
from .exceptions import (
    AlgebraicLoopError,
    AlgebraicLoopWarning,
    ArgumentError,
    DimensionError,
    DivergenceError,
    NonFiniteError,
    SimulationError,
    SingularPartitionError,
    SlidingWarning,
)
from .model import ConstrainedRobot, require_robot
from .results import SimulationResult, _metrics

__all__ = ["simulate", "ClosedLoop", "OpenLoop"]


class OpenLoop:
    """A controller without feedback: ``u = torque(t)`` (constant or callable).

    The simplest object of the controller interface (:class:`sliding.controller.Controller`):
    no state, no feedthrough.  Useful to check a model (energy conservation with
    ``u = 0``, a free response) or to drive the plant with a precomputed torque.

    Parameters
    ----------
    torque : sequence of float or callable
        A constant torque vector (length ``n`` of the robot it drives; checked by
        :func:`simulate`) or a function ``torque(t) -> u``.

    Raises
    ------
    ArgumentError
        ``torque`` is neither callable nor a real vector.
    NonFiniteError
        A constant ``torque`` contains NaN or Inf (a callable's NaN is caught by
        :func:`simulate` as a :class:`~sliding.exceptions.DivergenceError`).

    References
    ----------
    The controller interface of the seed paper's simulation, "Force/Motion Control of
    Constrained Robots Using Sliding Mode", Section IV (the plant ``D q'' + B q' + G = u + f``
    driven by a torque ``u``).

    Examples
    --------
    >>> from sliding.plant import OpenLoop
    >>> OpenLoop([0.0, 1.0]).output(0.0, None, None, None, None).tolist()
    [0.0, 1.0]
    >>> OpenLoop(lambda t: [t, 0.0])(0.5, None, None, None, None).tolist()
    [0.5, 0.0]
    """

    n_states = 0
    feedthrough = frozenset()

    def __init__(self, torque):
        self._constant = None
        if callable(torque):
            self._torque = torque
        else:
            try:
                tq = np.asarray(torque, dtype=float)
            except (TypeError, ValueError):
                raise ArgumentError(
                    f"torque must be a real vector or a callable t -> u, got {torque!r}"
                ) from None
            if tq.ndim > 1:
                raise ArgumentError(f"torque must be a vector, got an array of shape {tq.shape}")
            if not np.all(np.isfinite(tq)):
                raise NonFiniteError("torque contains NaN or Inf entries")
            tq = tq.ravel()
            self._constant = tq
            self._torque = lambda t, _u=tq: _u

    def __repr__(self):
        if self._constant is None:
            return f"OpenLoop(torque={getattr(self._torque, '__name__', 'callable')})"
        return f"OpenLoop(torque={self._constant.tolist()})"

    def initial_state(self, t0, q0, dq0):
        return np.zeros(0)

    def output(self, t, q, dq, lam, z, ddq=None):
        return np.asarray(self._torque(t), dtype=float).ravel()

    __call__ = output

    def state_derivative(self, t, q, dq, lam, z, ddq=None):
        return np.zeros(0)


class _Plant:
    """The numeric plant: true parameters, stabilisation, KKT solve, projection."""

    def __init__(self, robot, alpha, baumgarte):
        self.robot = robot
        self.n, self.m = robot.n, robot.m
        self.alpha = alpha
        self.pl = alpha.tolist()
        self.w = as_positive(baumgarte, "baumgarte", allow_zero=True)
        self._kkt = robot._f["kkt"]
        self._cl = robot._cl
        self._psiJ = psi_jacobian(robot)
        self._zero_u = [0.0] * robot.n
        self._N = robot.n + robot.m
        self._N2 = self._N**2
        self.n_rhs = 0

    def solve_lists(self, ql, dql, ul, t=float("nan")):
        """``q'' , lambda`` as one list ``[q''..., lambda...]`` (Python-list arguments).

        Lists in and out: this is the simulator's inner kernel (one call per right-hand-side
        evaluation), and for the small KKT systems of these robots numpy arrays cost more
        than the arithmetic (:func:`~sliding._numerics.solve_lists`).
        """
        self.n_rhs += 1
        try:
            return solve_lists(self._kkt(ql, dql, ul, self.pl, self._cl, self.w), self._N)
        except np.linalg.LinAlgError:
            raise SimulationError(
                f"singular constrained dynamics at t = {t:.6g} s (J rank-deficient or D singular)",
                t=t,
                reason="singular_dynamics",
            ) from None

    def solve(self, q, dq, u, t=float("nan")):
        """``(q'', lambda)`` for the torque ``u``."""
        sol = self.solve_lists(q.tolist(), dq.tolist(), np.asarray(u).tolist(), t)
        return np.array(sol[: self.n]), np.array(sol[self.n :])

    def kkt_zero(self, q, dq):
        """KKT matrix and right-hand side for ``u = 0`` (the loop solver adds ``u``)."""
        flat = np.array(self._kkt(q.tolist(), dq.tolist(), self._zero_u, self.pl, self._cl, self.w))
        return flat[: self._N2].reshape(self._N, self._N), flat[self._N2 :]

    def project_lists(self, ql, dql, tol=1e-12):
        """:meth:`project` on lists: ``(q, q')`` as lists (the same ones when on the
        manifold)."""
        n, m = self.n, self.m
        flat = self._psiJ(ql, self._cl)  # [psi..., J row-major...] as floats
        Jf = flat[m:]
        ptol = tol * (1.0 + max(map(abs, ql)))
        if max(map(abs, flat[:m])) <= ptol:
            vtol = tol * (1.0 + max(map(abs, dql))) * (1.0 + max(map(abs, Jf)))
            if m == 1:  # one constraint: J q' is one product
                if abs(sum(map(mul, Jf, dql))) <= vtol:
                    return ql, dql
            elif all(abs(sum(map(mul, Jf[i * n : (i + 1) * n], dql))) <= vtol for i in range(m)):
                return ql, dql
        q, dq, _ = self.project(np.array(ql), np.array(dql), tol)
        return q.tolist(), dq.tolist()

    def project(self, q, dq, tol=1e-12):
        """``D``-weighted projection of ``(q, q')`` onto ``psi = 0``, ``J q' = 0``.

        Returns ``(q, q', changed)``; nothing is done while both residuals are below
        ``tol`` (relative to ``1 + max|q|`` and ``||J|| (1 + max|q'|)``).
        """
        robot = self.robot
        n, m = self.n, self.m
        ql, dql = q.tolist(), dq.tolist()
        flat = self._psiJ(ql, self._cl)  # [psi..., J row-major...] as floats
        Jf = flat[m:]
        qs = 1.0 + max(map(abs, ql))
        vs = (1.0 + max(map(abs, dql))) * (1.0 + max(map(abs, Jf)))
        ptol, vtol = tol * qs, tol * vs
        if max(map(abs, flat[:m])) <= ptol and all(
            abs(sum(map(mul, Jf[i * n : (i + 1) * n], dql))) <= vtol for i in range(m)
        ):
            return q, dq, False
        psi, J = robot._k_psiJ(q)
        for _ in range(10):
            if max(abs(v) for v in psi.tolist()) <= 1e-3 * ptol:
                break
            D = robot._k_D(q, self.pl)
            DiJt = solve_small(D, J.T)
            q = q - DiJt @ solve_small(J @ DiJt, psi)
            psi, J = robot._k_psiJ(q)
        Jdq = J @ dq
        D = robot._k_D(q, self.pl)
        DiJt = solve_small(D, J.T)
        dq = dq - DiJt @ solve_small(J @ DiJt, Jdq)
        return q, dq, True


def _warn_if_other_branch(robot, controller, q0):
    """Warn if ``q0`` and the reference's ``q_d(0)`` have opposite signs of ``det J2``.

    Once per simulation, before the run (not in the right-hand side).  ``J2`` is taken in
    the partition of the reference's robot when it has one (the coordinates the reference
    was completed in), else in ``robot``'s; a configuration where ``J2`` is singular by the
    robot's rank policy (:meth:`~sliding.model.ConstrainedRobot._check_J2`) has no branch
    and is not compared.
    """
    ref = _reference_of(controller)
    if ref is None or not callable(ref):
        return
    q_d = getattr(ref(0.0), "q", None)
    if q_d is None:
        return
    q_d = np.asarray(q_d, dtype=float).ravel()
    if q_d.shape != (robot.n,) or not np.all(np.isfinite(q_d)):
        return
    part = getattr(ref, "robot", None)
    if not isinstance(part, ConstrainedRobot) or (part.n, part.m) != (robot.n, robot.m):
        part = robot
    signs = []
    for q in (q0, q_d):
        J = part.jacobian(q)
        try:
            part._check_J2(J)
        except SingularPartitionError:
            return
        signs.append(float(np.sign(np.linalg.det(J[:, part._i2]))))
    if signs[0] != signs[1]:
        i2 = part._i2
        warnings.warn(
            f"the initial configuration q0 = {np.round(q0, 6).tolist()} is on another branch "
            f"of the constraint than the reference at t = 0 (q_d = {np.round(q_d, 6).tolist()}):"
            f" det J2 of the dependent coordinates {part.dependent} has the opposite sign, so "
            "they cannot reach the reference without crossing a singular J2 (|q2 - q2_d| = "
            f"{np.round(np.abs(q0[i2] - q_d[i2]), 6).tolist()} at t = 0); start on the "
            "reference's branch, e.g. robot.complete(q1, guess=q_d)",
            SlidingWarning,
            stacklevel=3,
        )


def _check_controller(controller, n):
    for name in ("initial_state", "output", "state_derivative"):
        if not callable(getattr(controller, name, None)):
            raise ArgumentError(f"the controller has no method {name}()")
    ns = getattr(controller, "n_states", None)
    if not isinstance(ns, int | np.integer) or ns < 0:
        raise ArgumentError("the controller must define n_states (a nonnegative int)")
    ft = frozenset(getattr(controller, "feedthrough", frozenset()))
    if not ft <= {"force", "acceleration"}:
        raise ArgumentError(f"unknown feedthrough signals {sorted(ft)}")
    return int(ns), ft


# --------------------------------------------------------------------------- simulate


def simulate(
    robot,
    controller,
    *,
    t_final,
    alpha=None,
    q0=None,
    dq0=None,
    sample_time=1e-3,
    sensor_tau=None,
    lam0_measured=None,
    method=None,
    rtol=1e-8,
    atol=1e-10,
    baumgarte=20.0,
    projection=True,
    output_step=1e-3,
    divergence_limit=1e6,
    actuator=None,
    sensors=None,
    friction=None,
    contact=None,
):
    """Simulate the constrained robot in closed loop with ``controller``.

    Parameters
    ----------
    robot : ConstrainedRobot
        The plant model; evaluated with the *true* parameters ``alpha``.
    controller : Controller
        See :mod:`sliding.controller` for the interface.
    t_final : float
        Final time (s, positive; a multiple of ``sample_time`` in sampled mode).
    alpha : sequence of float, optional
        True parameters (default ``robot.nominal``).
    q0, dq0 : sequence of float, optional
        Initial state on the manifold (defaults: the operating point, zero velocity).
    sample_time : float or None, optional
        Controller period with zero-order hold (default 1 ms); ``None`` for a
        continuous-time controller.  A controller with a ``sample_time`` attribute (a
        discrete-time design such as :class:`~sliding.optimal.LQGController`) must be
        simulated at that period.
    sensor_tau : float or None, optional
        Time constant of a first-order force (and acceleration) sensor filter.
    lam0_measured : sequence of float, optional
        The force the controller sees first (default zero: erratum 11).
    method : str, optional
        Integrator: ``"dopri5"`` (default, sampled), ``"dop853"``, ``"lsoda"``, ``"vode"``
        (``scipy.integrate.ode``; sampled mode only), ``"rk4"`` (one fixed fourth-order
        Runge-Kutta step per sample interval with a step-halving error estimate in
        ``result.info``; sampled mode, rigid contact only; see the module notes) or a
        ``solve_ivp`` method ``"RK23"``, ``"RK45"``, ``"DOP853"``, ``"Radau"``, ``"BDF"``,
        ``"LSODA"`` (default of the continuous mode).
    rtol, atol : float, optional
        Solver tolerances (``rtol > 0``, ``atol >= 0``; not used by ``"rk4"``).
    baumgarte : float, optional
        Baumgarte frequency ``omega`` (rad/s, ``>= 0``) of the constraint stabilisation
        (0: none).
    projection : bool, optional
        Project onto the manifold after every sample interval (sampled mode only).
    output_step : float, optional
        Output spacing of the continuous mode.
    divergence_limit : float or None, optional
        Largest joint position (rad) or velocity (rad/s) magnitude taken as a physical
        motion (default ``1e6``); beyond it the run stops with a
        :class:`~sliding.exceptions.DivergenceError`.  ``None``: no limit (non-finite
        signals are still detected).
    actuator, sensors, friction : optional
        :class:`~sliding.hardware.Actuator` (saturation, rate limit),
        :class:`~sliding.hardware.Sensors` (encoders, differenced velocity, force noise,
        bias and lag, computation delay), :class:`~sliding.hardware.Friction` (joint
        friction in the plant).
    contact : sliding.contact.Compliant, optional
        A compliant one-sided contact instead of the rigid constraint (``q0`` may be off
        the surface; default integrator ``"LSODA"``).  These four need a sampled
        controller; all ``None`` (the default): the ideal simulation, unchanged.
        ``result.u`` is the applied torque, ``result.u_commanded`` the controller's
        output, ``result.q_measured``, ``result.dq_measured`` what it read.

    Returns
    -------
    SimulationResult

    Raises
    ------
    OffManifoldError
        The initial state violates ``psi(q0) = 0`` or ``J q0' = 0``.
    DimensionError, NonFiniteError, ArgumentError
        Bad shapes, NaN or Inf in the data, or bad options; ``robot`` not a
        :class:`~sliding.model.ConstrainedRobot`, a controller without the interface;
        an ``alpha`` that is not a physical parameter set (``D(q0)`` not positive
        definite, :meth:`~sliding.model.ConstrainedRobot.check_inertia`; checked once,
        at ``q0``).
    AlgebraicLoopError
        Continuous mode with an ideal sensor: the force loop has no solution.
    DivergenceError
        The closed loop diverged (a :class:`~sliding.exceptions.SimulationError`): a state,
        torque or multiplier became NaN or Inf, a joint passed ``divergence_limit``, or
        (sampled mode) a torque or multiplier passed ``FORCE_LIMIT_FACTOR`` times it;
        ``t``, ``signal`` and ``value`` say when and what.
    SimulationError
        The solver failed (``reason="integrator"``), the constrained dynamics became
        singular (``"singular_dynamics"``) or the model's equations raised an arithmetic
        error such as an overflow (``"arithmetic"``); ``t`` is the time of the failure.

    Warns
    -----
    SlidingWarning
        ``q0`` is on another branch of the constraint than the controller's reference at
        ``t = 0``: ``det J2`` (the block of the dependent coordinates, in the partition of
        the reference's robot) has opposite signs at ``q0`` and at ``q_d(0)``.  The
        dependent coordinates cannot reach ``q2_d`` without crossing a singular ``J2``,
        which the reduced controllers (they regulate ``q1``) do not do: the run tracks
        ``q1_d`` on the mirror branch (the paper's arm with the elbow at ``-q2*`` instead
        of ``+q2*``).  Nothing is checked for a controller without a ``reference``.

    Notes
    -----
    See the module docstring for the realizations of the algebraic loop and the choice
    of solver.  The equations of the plant are the KKT system of the module notes, with
    the constraint stabilised at acceleration level as proposed by Baumgarte (1972); the
    projection onto the manifold after each interval is the ``D``-weighted minimum-norm
    correction of position and velocity.  Divergence is checked after every sample
    interval (sampled mode) or step (continuous mode, through a terminal event of
    ``solve_ivp``); an exception inside the right-hand side is caught before it reaches
    the Fortran integrators (which would mangle it) and re-raised typed, with its time.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper of
    :mod:`sliding`), Sections II and IV.
    J. Baumgarte, "Stabilization of constraints and integrals of motion in dynamical
    systems", Comput. Methods Appl. Mech. Eng. 1 (1972) 1-16.
    J. R. Dormand, P. J. Prince, "A family of embedded Runge-Kutta formulae", J. Comput.
    Appl. Math. 6 (1980) 19-26 (``dopri5``, ``RK45``).
    E. Hairer, S. P. Norsett, G. Wanner, *Solving Ordinary Differential Equations I*, 2nd
    ed., Springer, 1993 (the DOPRI5 and DOP853 codes; Sec. II.1 and II.4, the classical
    Runge-Kutta method and step halving of ``"rk4"``).
    L. R. Petzold, "Automatic selection of methods for solving stiff and nonstiff systems
    of ordinary differential equations", SIAM J. Sci. Stat. Comput. 4 (1983) 136-148
    (LSODA).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding.models import two_link_on_circle
    >>> from sliding.plant import simulate, OpenLoop
    >>> robot = two_link_on_circle(g=0.0)
    >>> res = simulate(robot, OpenLoop([0.1, 0.0]), t_final=0.2)
    >>> bool(res.metrics.constraint_drift < 1e-9), res.q.shape
    (True, (201, 2))

    A diverging closed loop stops with a typed error that says when and why:

    >>> from sliding.exceptions import DivergenceError
    >>> spin = OpenLoop(lambda t: [1e9 * t, 0.0])      # an ever larger torque
    >>> try:
    ...     simulate(robot, spin, t_final=1.0, divergence_limit=1e3)
    ... except DivergenceError as exc:
    ...     print(exc.reason, exc.signal, bool(0.0 < exc.t < 1.0))
    limit dq True
    """
    t0_wall = time.perf_counter()
    n, m = require_robot(robot).n, robot.m
    nz, ft = _check_controller(controller, n)
    alpha = robot._alpha(alpha)
    t_final = as_positive(t_final, "t_final")
    q0 = robot.operating_point if q0 is None else q0
    if q0 is None:
        raise ArgumentError("give q0 (the robot has no operating point)")
    q0 = as_vector(q0, n, "q0")
    dq0 = np.zeros(n) if dq0 is None else as_vector(dq0, n, "dq0")
    hw = hardware_options(actuator, sensors, friction, contact, sample_time, sensor_tau)
    if contact is None:
        robot.check_on_manifold(q0, dq0)
    robot.check_inertia(q0, alpha)  # a physical alpha: D(q0) positive definite
    _warn_if_other_branch(robot, controller, q0)
    if sample_time is not None:
        sample_time = as_positive(sample_time, "sample_time")
        if not sample_time < t_final:
            raise ArgumentError(
                f"sample_time must be in (0, t_final), got {sample_time!r} for t_final = "
                f"{t_final!r}"
            )
    designed = getattr(controller, "sample_time", None)
    if designed is not None and (
        sample_time is None or abs(sample_time - designed) > 1e-12 * designed
    ):
        # a discrete-time design (LQGController) is exact only at its own sample time
        raise ArgumentError(
            f"the controller was designed for sample_time = {designed!r}; simulate it with "
            f"that sample_time (got {sample_time!r})"
        )
    if sensor_tau is not None:
        sensor_tau = as_positive(sensor_tau, "sensor_tau")
    if sample_time is None:
        output_step = as_positive(output_step, "output_step")
        if not output_step <= t_final:
            raise ArgumentError(f"output_step must be in (0, t_final], got {output_step!r}")
    rtol = as_positive(rtol, "rtol")
    atol = as_positive(atol, "atol", allow_zero=True)
    if divergence_limit is not None:
        divergence_limit = as_positive(divergence_limit, "divergence_limit")
    lam0 = np.zeros(m) if lam0_measured is None else as_vector(lam0_measured, m, "lam0_measured")
    if method is None:
        method = "dopri5" if sample_time is not None else "LSODA"
        if contact is not None:
            method = "LSODA"
    allowed = (
        (*_IVP_SOLVERS, *_ODE_SOLVERS, "rk4") if sample_time is not None else tuple(_IVP_SOLVERS)
    )
    if contact is not None:
        allowed = tuple(_IVP_SOLVERS)  # the contact events need a dense output
    if method not in allowed:
        raise ArgumentError(f"method must be one of {allowed}, got {method!r}")
    plant = _Plant(robot, alpha, baumgarte)
    z0 = np.asarray(controller.initial_state(0.0, q0, dq0), dtype=float).ravel()
    if z0.size != nz:
        raise DimensionError(f"controller.initial_state has {z0.size} entries, n_states = {nz}")
    u_test = np.asarray(controller.output(0.0, q0, dq0, lam0, z0, np.zeros(n)), dtype=float)
    if u_test.shape != (n,):
        raise DimensionError(f"the controller output must have shape ({n},), got {u_test.shape}")
    opts = dict(method=method, rtol=rtol, atol=atol)
    if hw is not None:
        rec, info = run_realistic(
            robot, plant, controller, nz, ft, q0, dq0, z0, lam0, lam0_measured is not None,
            t_final, sample_time, sensor_tau, projection, opts, divergence_limit, hw,
        )  # fmt: skip
    elif sample_time is not None:
        rec, info = _run_sampled(
            robot, plant, controller, nz, ft, q0, dq0, z0, lam0, t_final, sample_time,
            sensor_tau, projection, opts, divergence_limit,
        )  # fmt: skip
    else:
        rec, info = _run_continuous(
            robot, plant, controller, nz, ft, q0, dq0, z0, lam0, t_final, sensor_tau,
            output_step, opts, divergence_limit,
        )  # fmt: skip
    info.update(
        sample_time=sample_time,
        sensor_tau=sensor_tau,
        method=method,
        rtol=rtol,
        atol=atol,
        baumgarte=plant.w,
        projection=bool(projection and sample_time is not None and contact is None),
        n_rhs=plant.n_rhs,
    )
    result = _finish(robot, controller, rec, info)
    result.info["wall_time"] = time.perf_counter() - t0_wall
    return result


def _finish(robot, controller, rec, info):
    t = np.asarray(rec["t"])
    q, dq = np.asarray(rec["q"]), np.asarray(rec["dq"])
    lam, lam_meas, u = np.asarray(rec["lam"]), np.asarray(rec["lam_meas"]), np.asarray(rec["u"])
    q_d, lam_d = np.asarray(rec["q_d"]), np.asarray(rec["lam_d"])
    n = robot.n
    psi, Jdq = constraint_residuals(robot)(q.reshape(t.size, n), dq.reshape(t.size, n))
    s, e_f = (None if v is None or not len(v) else np.asarray(v) for v in (rec["s"], rec["e_f"]))
    metrics = _metrics(t, q, dq, lam, u, q_d, lam_d, psi, Jdq)
    return SimulationResult(
        t=t,
        q=q,
        dq=dq,
        lam=lam,
        lam_measured=lam_meas,
        u=u,
        s=s,
        motion_error=q - q_d,
        force_error=lam - lam_d,
        e_f=e_f,
        q_d=q_d,
        lam_d=lam_d,
        psi=psi,
        Jdq=Jdq,
        metrics=metrics,
        info=info,
        u_commanded=np.asarray(rec["u_cmd"]) if "u_cmd" in rec else u,
        q_measured=np.asarray(rec["q_meas"]) if "q_meas" in rec else q,
        dq_measured=np.asarray(rec["dq_meas"]) if "dq_meas" in rec else dq,
    )


def _solve_loop(plant, controller, t, q, dq, z, ft, guess, stats):
    """Solve ``w = G(w)`` with ``w = lambda`` (and ``q''``): the instantaneous loop."""
    n, m = plant.n, plant.m
    use_acc = "acceleration" in ft
    K, b0 = plant.kkt_zero(q, dq)
    try:
        lu = sla.lu_factor(K, check_finite=False)
    except (ValueError, np.linalg.LinAlgError):
        raise SimulationError(
            f"singular constrained dynamics at t = {t:.6g} s", t=t, reason="singular_dynamics"
        ) from None
    rhs2 = b0.copy()

    def G(w):
        lam = w[:m]
        ddq = w[m:] if use_acc else None
        u = np.asarray(controller.output(t, q, dq, lam, z, ddq), dtype=float)
        rhs2[:n] = b0[:n] + u
        sol = sla.lu_solve(lu, rhs2, check_finite=False)
        stats["n_ctrl"] += 1
        plant.n_rhs += 1
        return (np.concatenate((sol[n:], sol[:n])) if use_acc else sol[n:]), sol

    w = guess.copy()
    dim = w.size
    gain = float("nan")
    for _ in range(30):
        g, sol = G(w)
        F = w - g
        scale = 1.0 + np.max(np.abs(w))
        if np.max(np.abs(F)) <= 1e-12 * scale:
            break
        Jg = np.empty((dim, dim))
        for j in range(dim):
            hstep = 1e-7 * (1.0 + abs(w[j]))
            wp = w.copy()
            wp[j] += hstep
            Jg[:, j] = (G(wp)[0] - g) / hstep
        gain = float(np.max(np.abs(np.linalg.eigvals(Jg))))
        JF = np.eye(dim) - Jg
        try:
            step = np.linalg.solve(JF, F)
        except np.linalg.LinAlgError:
            raise AlgebraicLoopError(
                f"the force loop is singular at t = {t:g} (loop gain {gain:.3g})",
                t=t,
                loop_gain=gain,
            ) from None
        w = w - step
    else:
        raise AlgebraicLoopError(
            f"the force loop did not converge at t = {t:g} (loop gain {gain:.3g}); it may "
            "have no solution or several",
            t=t,
            loop_gain=gain,
        )
    if np.isfinite(gain):
        stats["max_gain"] = max(stats["max_gain"], gain)
    ddq, lam = sol[:n], sol[n:]
    return w, ddq, lam


class ClosedLoop:
    """The continuous-time closed loop ``y' = F(t, y)`` of a constrained robot and a controller.

    The state is ``y = (q, q', z[, sensor states])``: joint positions and velocities, the
    controller states and, with ``sensor_tau``, the low-pass filtered force (and
    acceleration).  Without a sensor filter a controller with feedthrough is evaluated with
    the *current* force, the algebraic loop being solved by Newton's method at every call
    (see the module notes).  This is the right-hand side that :func:`simulate` integrates
    in continuous mode; it is public so that closed loops can be linearized or searched for
    equilibria (:func:`sliding.paper.slow_mode` does both).

    Parameters
    ----------
    robot : ConstrainedRobot
    controller : Controller
    alpha : sequence of float, optional
        True parameters (default ``robot.nominal``).
    baumgarte : float, optional
        Baumgarte frequency of the constraint stabilisation.
    sensor_tau : float, optional
        Force-sensor time constant (``None``: ideal sensor, exact loop).
    lam0 : sequence of float, optional
        Starting guess of the loop solve (default zero).

    Raises
    ------
    ArgumentError
        ``robot`` is not a :class:`~sliding.model.ConstrainedRobot`, a controller without
        the interface, a negative ``baumgarte`` or a nonpositive ``sensor_tau``.
    DimensionError, NonFiniteError
        ``alpha`` or ``lam0`` of the wrong length, or with NaN or Inf; when called, a state
        ``y`` of the wrong size.

    Notes
    -----
    ``F`` stacks ``q'``, the accelerations ``q''`` of the stabilised KKT system of the
    module notes (Baumgarte, 1972), the controller's ``z'`` and the sensor filters
    ``(lambda - lambda_m) / tau``.  Calling it raises what the evaluation raises
    (:class:`~sliding.exceptions.AlgebraicLoopError` when the exact loop has no solution,
    :class:`~sliding.exceptions.SimulationError` for singular constrained dynamics); the
    checks for divergence belong to :func:`simulate`.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper), (1),
    (7) and Section IV.
    J. Baumgarte, "Stabilization of constraints and integrals of motion in dynamical
    systems", Comput. Methods Appl. Mech. Eng. 1 (1972) 1-16.

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper
    >>> from sliding.plant import ClosedLoop
    >>> robot = paper.robot()
    >>> loop = ClosedLoop(robot, paper.controller(robot))
    >>> y0 = loop.initial_state(robot.operating_point, np.zeros(2))
    >>> loop(0.0, y0).shape, sorted(loop.signals(0.0, y0))
    ((5,), ['ddq', 'lam', 'lam_measured', 'u'])
    """

    def __init__(
        self, robot, controller, *, alpha=None, baumgarte=20.0, sensor_tau=None, lam0=None
    ):
        self.robot = require_robot(robot)
        self.controller = controller
        self.nz, self.ft = _check_controller(controller, robot.n)
        self.alpha = robot._alpha(alpha)
        self.plant = _Plant(robot, self.alpha, baumgarte)
        if sensor_tau is not None and not (np.isfinite(sensor_tau) and sensor_tau > 0):
            raise ArgumentError(f"sensor_tau must be positive, got {sensor_tau!r}")
        self.tau = sensor_tau
        n, m = robot.n, robot.m
        self._use_acc = "acceleration" in self.ft
        self.exact = sensor_tau is None and bool(self.ft)
        self.nf = (m + (n if self._use_acc else 0)) if sensor_tau is not None else 0
        self.stats = {"n_ctrl": 0, "max_gain": 0.0}
        lam0 = np.zeros(m) if lam0 is None else as_vector(lam0, m, "lam0")
        self._guess = np.concatenate((lam0, np.zeros(n if self._use_acc else 0)))
        self._nan_lam = np.full(m, np.nan)
        self.state_size = 2 * n + self.nz + self.nf

    def initial_state(self, q0, dq0, z0=None, lam0=None):
        """``y0 = (q0, q0', z0[, sensor])`` (``z0`` from the controller by default)."""
        n, m = self.robot.n, self.robot.m
        q0, dq0 = as_vector(q0, n, "q0"), as_vector(dq0, n, "dq0")
        if z0 is None:
            z0 = np.asarray(self.controller.initial_state(0.0, q0, dq0), dtype=float).ravel()
        z0 = as_vector(z0, self.nz, "z0") if self.nz else np.zeros(0)
        lam0 = np.zeros(m) if lam0 is None else as_vector(lam0, m, "lam0")
        filt0 = (
            np.concatenate((lam0, np.zeros(n if self._use_acc else 0))) if self.nf else np.zeros(0)
        )
        return np.concatenate((q0, dq0, z0, filt0))

    def _evaluate(self, t, y):
        robot, controller, plant = self.robot, self.controller, self.plant
        n, m, nz = robot.n, robot.m, self.nz
        q, dq = y[:n], y[n : 2 * n]
        z = y[2 * n : 2 * n + nz]
        if self.exact:
            w, ddq, lam = _solve_loop(
                plant, controller, t, q, dq, z, self.ft, self._guess, self.stats
            )
            self._guess = w
            lam_meas, acc_meas = w[:m], (w[m:] if self._use_acc else None)
            u = np.asarray(controller.output(t, q, dq, lam_meas, z, acc_meas), dtype=float)
        else:
            if self.nf:
                filt = y[2 * n + nz :]
                lam_meas = filt[:m]
                acc_meas = filt[m:] if self._use_acc else None
            else:
                lam_meas, acc_meas = self._nan_lam, None
            u = np.asarray(controller.output(t, q, dq, lam_meas, z, acc_meas), dtype=float)
            ddq, lam = plant.solve(q, dq, u, t)
        self.stats["n_ctrl"] += 1
        dz = np.asarray(controller.state_derivative(t, q, dq, lam_meas, z, acc_meas), dtype=float)
        return q, dq, z, u, dz, ddq, lam, lam_meas, acc_meas

    def _state(self, y):
        y = np.asarray(y, dtype=float)
        if y.shape != (self.state_size,):
            raise DimensionError(
                f"the closed-loop state has {self.state_size} entries (q, q', z"
                f"{', sensor' if self.nf else ''}), got an array of shape {y.shape}"
            )
        return y

    def __call__(self, t, y):
        """``F(t, y)``."""
        y = self._state(y)
        q, dq, z, u, dz, ddq, lam, lam_meas, acc_meas = self._evaluate(t, y)
        parts = [dq, ddq, dz]
        if self.nf:
            sig = np.concatenate((lam, ddq)) if self._use_acc else lam
            parts.append((sig - y[2 * self.robot.n + self.nz :]) / self.tau)
        return np.concatenate(parts)

    def signals(self, t, y):
        """``dict(u, lam, ddq, lam_measured)`` at ``(t, y)``."""
        q, dq, z, u, dz, ddq, lam, lam_meas, acc_meas = self._evaluate(t, self._state(y))
        return {"u": u, "lam": lam, "ddq": ddq, "lam_measured": np.array(lam_meas, dtype=float)}

    @property
    def max_loop_gain(self):
        """Largest loop gain met by the exact loop solve so far (NaN without a loop)."""
        return self.stats["max_gain"] if self.exact else float("nan")

    def __repr__(self):
        return (
            f"ClosedLoop(robot={self.robot.name!r}, state_size={self.state_size}, "
            f"exact_loop={self.exact}, sensor_tau={self.tau})"
        )


def _run_continuous(
    robot, plant, controller, nz, ft, q0, dq0, z0, lam0, t_final, tau, dt, opts, limit
):
    loop = ClosedLoop(
        robot, controller, alpha=plant.alpha, baumgarte=plant.w, sensor_tau=tau, lam0=lam0
    )
    loop.plant = plant  # share the evaluation counter
    y0 = loop.initial_state(q0, dq0, z0, lam0)
    N = int(round(t_final / dt))
    t_eval = np.linspace(0.0, t_final, N + 1)
    n = robot.n
    n2 = 2 * n

    def fun(t, y):
        if not math.isfinite(sum(y.tolist())):
            _check_finite_limit(
                t, None, q=y[:n], dq=y[n:n2], z=y[n2 : n2 + nz], **{"sensor state": y[n2 + nz :]}
            )
        try:
            dy = loop(t, y)
        except (ArithmeticError, ValueError) as exc:
            _reraise(exc, t, "the closed loop's equations")
        if not math.isfinite(sum(dy.tolist())):
            _check_finite_limit(t, None, **{"state derivative": dy})
        return dy

    events = None
    if limit is not None:

        def diverged(t, y):
            return limit - float(np.max(np.abs(y[:n2])))

        diverged.terminal = True
        events = [diverged]
    sol = solve_ivp(fun, (0.0, t_final), y0, t_eval=t_eval, events=events, **opts)
    if sol.status == 1 and sol.t_events[0].size:
        te, ye = float(sol.t_events[0][0]), sol.y_events[0][0]
        big_q, big_dq = float(np.max(np.abs(ye[:n]))), float(np.max(np.abs(ye[n:n2])))
        name, big = ("q", big_q) if big_q >= big_dq else ("dq", big_dq)
        raise DivergenceError(
            f"the closed loop diverged at t = {te:.6g} s: max |{name}| reached "
            f"divergence_limit = {limit:g} {'rad' if name == 'q' else 'rad/s'}",
            t=te,
            reason="limit",
            signal=name,
            value=big,
        )
    if not sol.success:
        raise SimulationError(
            f"the integrator {opts['method']} failed at t = {float(sol.t[-1]):.6g} s: "
            f"{sol.message}",
            t=float(sol.t[-1]),
            reason="integrator",
        )
    rec = _new_record()
    ref = _reference_of(controller)
    for k, t in enumerate(sol.t):
        q, dq, z, u, dz, ddq, lam, lam_meas, acc_meas = loop._evaluate(t, sol.y[:, k])
        _, _, diag = _evaluate_controller(controller, t, q, dq, lam_meas, z, acc_meas)
        _record(rec, ref, t, q, dq, lam, lam_meas, u, diag)
    if loop.exact and loop.stats["max_gain"] >= 1.0:
        warnings.warn(
            f"the force loop gain reached {loop.stats['max_gain']:.3g} >= 1: the instantaneous "
            "loop may have several solutions",
            AlgebraicLoopWarning,
            stacklevel=3,
        )
    info = {
        "mode": "continuous-exact-loop" if loop.exact else "continuous",
        "n_controller": loop.stats["n_ctrl"],
        "max_loop_gain": loop.max_loop_gain,
        "n_steps": int(sol.t.size),
    }
    return _record_arrays(rec), info
