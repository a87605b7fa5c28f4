"""The paper's Section IV example: set-up, runs, figures, comparison, robustness.

Set-up (erratum 10 for the units and the time ranges): the two-link arm of
:func:`sliding.models.two_link_on_circle` with ``alpha, beta, eta = 0.8, 0.32, 0.4``
(physical set ``l1 = 1, l2 = 0.8, m1 = 0.3, m2 = 0.5, g = 9.81``: ``(m1 + m2) l1^2 = 0.8``,
``m2 l2^2 = 0.32``, ``m2 l1 l2 = 0.4``), ``r^2 = l1^2 + l2^2 + 2 l1 l2 cos q2*`` with
``q2* = 80 deg`` (``r = 1.3849``); ``q1_d = -90 + 52.5 (1 - cos 1.26 t)`` degrees until
``t = pi / 1.26`` and 15 degrees after; ``lambda_d = 10``; ``bar alpha = (1, 0.5, 0.5)``,
``Lambda1 = 30``, ``Lambda2 = 1``, ``epsilon = 0.05``; ``q(0) = (-90, 80)`` degrees,
``q'(0) = 0``; 5 s; a 1 kHz sampled controller (see :mod:`sliding.plant`).

The consistent physical sets form a one-parameter family (``l2 = 0.8 l1``,
``m2 = 0.5 / l1^2``, ``m1 = 0.3 / l1^2``); ``l1`` enters the closed loop through
``e1 = g / l1`` and ``J = -1.6 l1^2 sin q2*``, so the paper's two numbers cannot be pinned
down without it (pass ``l1``/``l2`` through ``robot(...)`` to explore).
"""

import math
from dataclasses import dataclass

import numpy as np

from ._numerics import as_positive, as_real
from .controller import SlidingModeController
from .exceptions import ArgumentError, DimensionError
from .models import PAPER_PHYSICAL, two_link_on_circle
from .plant import simulate
from .reference import Reference

__all__ = [
    "LAMBDA_D",
    "ALPHA_TRUE",
    "ALPHA_BOUND",
    "LAMBDA1",
    "LAMBDA2",
    "EPSILON",
    "T_FINAL",
    "Q0",
    "T_SWITCH",
    "PAPER_NUMBERS",
    "desired_q1",
    "robot",
    "reference",
    "controller",
    "run",
    "SlowMode",
    "closed_loop_jacobian",
    "slow_mode",
    "figures",
    "comparison",
    "RobustnessRow",
    "RobustnessTable",
    "robustness",
    "loop_realizations",
]

LAMBDA_D = 10.0
ALPHA_TRUE = (0.8, 0.32, 0.4)
ALPHA_BOUND = (1.0, 0.5, 0.5)
LAMBDA1 = 30.0
LAMBDA2 = 1.0
EPSILON = 0.05
T_FINAL = 5.0
Q0 = (math.radians(-90.0), math.radians(80.0))
T_SWITCH = math.pi / 1.26

#: The two numbers the paper reports (Section IV, text under Figs. 3 and 4).
PAPER_NUMBERS = {"max_tracking_error_joint1": 0.06, "final_force_error": 0.1}


def desired_q1(t):
    """``(q1_d, q1_d', q1_d'')`` in rad, (34) with erratum 10.

    Parameters
    ----------
    t : float
        Time (s).

    Returns
    -------
    tuple of 3 floats
        The desired shoulder angle (rad) and its first two derivatives.

    Raises
    ------
    ArgumentError
        ``t`` is not a finite real number.

    Notes
    -----
    ``q1_d = -90 + 52.5 (1 - cos 1.26 t)`` degrees for ``t < pi / 1.26`` (a half cosine
    from -90 to 15 degrees, at rest at both ends), then 15 degrees.  The acceleration jumps
    at both ends (``+-52.5 * 1.26^2`` deg/s^2 to 0).

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV, (34), read with erratum 10 (degrees; the time range).

    Examples
    --------
    >>> import math
    >>> from sliding.paper import desired_q1, T_SWITCH
    >>> [round(math.degrees(v), 9) for v in desired_q1(0.0)]
    [-90.0, 0.0, 83.349]
    >>> round(math.degrees(desired_q1(T_SWITCH)[0]), 9), desired_q1(4.0)[1:]
    (15.0, (0.0, 0.0))
    """
    t = as_real(t, "t")
    w = 1.26
    a = math.radians(52.5)
    if t < T_SWITCH:
        return (
            math.radians(-90.0) + a * (1.0 - math.cos(w * t)),
            a * w * math.sin(w * t),
            a * w * w * math.cos(w * t),
        )
    return (math.radians(15.0), 0.0, 0.0)


def robot(**kwargs):
    """The paper's robot: the two-link arm of Section IV with its tip on the circle.

    Parameters
    ----------
    **kwargs
        Keywords of :func:`sliding.models.two_link_on_circle` (``l1``, ``l2``, ``g``,
        ``q2_star``, ``q1_0``, ``nominal``, ``independent``); the defaults are the paper's
        set-up: :data:`~sliding.models.PAPER_PHYSICAL`, ``q(0) =`` :data:`Q0` and the
        nominal parameters :data:`ALPHA_TRUE`.

    Returns
    -------
    ConstrainedRobot
        ``n = 2`` joints, ``m = 1`` constraint, parameters ``(alpha, beta, eta)``; ``q1``
        independent.

    Raises
    ------
    TypeError
        An unknown keyword.
    ArgumentError, DimensionError, SingularPartitionError
        As :func:`sliding.models.two_link_on_circle`.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV, (26)-(33), with errata 2, 3 and 10.

    Examples
    --------
    >>> from sliding import paper
    >>> robot = paper.robot()
    >>> robot.n, robot.m, robot.independent, [round(float(v), 3) for v in robot.nominal]
    (2, 1, (0,), [0.8, 0.32, 0.4])
    >>> r = {sym.name: v for sym, v in robot.constants.items()}["r"]   # r of (29)
    >>> round(r, 4)
    1.3849
    """
    kwargs.setdefault("l1", PAPER_PHYSICAL["l1"])
    kwargs.setdefault("l2", PAPER_PHYSICAL["l2"])
    kwargs.setdefault("g", PAPER_PHYSICAL["g"])
    kwargs.setdefault("q2_star", Q0[1])
    kwargs.setdefault("q1_0", Q0[0])
    kwargs.setdefault("nominal", ALPHA_TRUE)
    return two_link_on_circle(**kwargs)


def reference(robot_):
    """The reference (34)-(35) for ``robot_``: ``q1_d`` of :func:`desired_q1`, ``lambda_d = 10``.

    Parameters
    ----------
    robot_ : ConstrainedRobot
        The paper's robot (:func:`robot`) or one with the same coordinates (``n = 2``,
        ``m = 1``).

    Returns
    -------
    Reference
        ``q_d`` on the circle (``q2_d = q2*`` there), ``lambda_d =`` :data:`LAMBDA_D`.

    Raises
    ------
    DimensionError
        A robot that is not a two-joint arm with one constraint.
    ArgumentError
        A robot without operating point (no starting point for ``q2_d``).

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV, (34)-(35).

    Examples
    --------
    >>> import math
    >>> from sliding import paper
    >>> ref = paper.reference(paper.robot())
    >>> p = ref(paper.T_SWITCH + 1.0)
    >>> [round(math.degrees(v), 6) for v in p.q], p.lam.tolist()
    ([15.0, 80.0], [10.0])
    """
    if getattr(robot_, "n", None) != 2 or getattr(robot_, "m", None) != 1:
        raise DimensionError(
            f"the paper's reference is for a two-joint arm with one constraint, got {robot_!r}"
        )
    return Reference(robot_, _desired_motion, lam=LAMBDA_D)


def _desired_motion(t):
    """``desired_q1(t)`` as the three one-entry lists of a :class:`Reference`'s motion."""
    q1, dq1, ddq1 = desired_q1(t)
    return [q1], [dq1], [ddq1]


def controller(robot_, *, force_error="multiplier", switching="sat", **kwargs):
    """The paper's sliding-mode controller (gains of Section IV unless overridden).

    Parameters
    ----------
    robot_ : ConstrainedRobot
        The controller's model (:func:`robot`).
    force_error : {"multiplier", "joint"}, optional
        Reading of (16) (erratum 8; see :mod:`sliding.controller`).
    switching : {"sat", "sgn"}, optional
        Boundary layer ``sat(sigma / epsilon)`` (default) or the discontinuous ``sgn``.
    **kwargs
        Other keywords of :class:`~sliding.controller.SlidingModeController`; the defaults
        are the paper's ``Lambda1 =`` :data:`LAMBDA1`, ``Lambda2 =`` :data:`LAMBDA2`,
        ``alpha_bound =`` :data:`ALPHA_BOUND`, ``epsilon =`` :data:`EPSILON`.

    Returns
    -------
    SlidingModeController
        With the reference of :func:`reference`.

    Raises
    ------
    ArgumentError, DimensionError, NonFiniteError
        As :class:`~sliding.controller.SlidingModeController`.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV (the gains) and Section III (the law).

    Examples
    --------
    >>> from sliding import paper
    >>> ctrl = paper.controller(paper.robot(), force_error="joint")
    >>> ctrl.force_error, ctrl.Lambda2.shape, ctrl.epsilon.tolist()
    ('joint', (1, 2), [0.05, 0.05, 0.05])
    """
    kwargs.setdefault("Lambda1", LAMBDA1)
    kwargs.setdefault("Lambda2", LAMBDA2)
    kwargs.setdefault("alpha_bound", ALPHA_BOUND)
    kwargs.setdefault("epsilon", EPSILON)
    return SlidingModeController(
        robot_,
        reference(robot_),
        force_error=force_error,
        switching=switching,
        **kwargs,
    )


def run(
    *,
    force_error="multiplier",
    switching="sat",
    alpha=None,
    t_final=T_FINAL,
    controller_kwargs=None,
    **sim_kwargs,
):
    """Simulate Section IV; ``alpha`` are the *true* plant parameters (default the paper's).

    Parameters
    ----------
    force_error, switching : str, optional
        As :func:`controller`.
    alpha : sequence of 3 floats, optional
        True ``(alpha, beta, eta)`` of the plant (default :data:`ALPHA_TRUE`); the
        controller keeps its bounds :data:`ALPHA_BOUND`.
    t_final : float, optional
        Length of the run (s; default the paper's 5 s, a multiple of the 1 ms sample time).
    controller_kwargs : dict, optional
        Extra keywords of :func:`controller` (gains, ``epsilon``, ``alpha_nominal``).
    **sim_kwargs
        Keywords of :func:`sliding.plant.simulate` (``sample_time``, ``sensor_tau``,
        ``method``, ``divergence_limit``, ...).

    Returns
    -------
    SimulationResult
        From ``q(0) =`` :data:`Q0` at rest; a 1 kHz sampled controller by default.

    Raises
    ------
    ArgumentError, DimensionError, NonFiniteError
        Bad options of the controller or the simulation.
    TypeError
        A keyword that neither :func:`controller` nor :func:`sliding.plant.simulate`
        takes.
    SimulationError
        The integration fails (a :class:`~sliding.exceptions.DivergenceError` when the
        closed loop diverges, e.g. with parameters far beyond the bounds).

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV and Figs. 2-7, with errata 10 and 11 (set-up, initial force).

    Examples
    --------
    >>> from sliding import paper
    >>> res = paper.run(t_final=0.5)
    >>> bool(res.metrics.max_tracking_error[0] < 0.06)
    True
    """
    rb = robot()
    ctrl = controller(rb, force_error=force_error, switching=switching, **(controller_kwargs or {}))
    alpha = ALPHA_TRUE if alpha is None else alpha
    return simulate(rb, ctrl, t_final=t_final, alpha=alpha, q0=Q0, dq0=(0.0, 0.0), **sim_kwargs)


# --------------------------------------------------------------------------- analysis


@dataclass(frozen=True)
class SlowMode:
    """The closed loop linearized at the final set point (``t > pi / 1.26``).

    Attributes
    ----------
    force_error : str
        Reading of (16) used by the controller.
    q, z : ndarray
        Equilibrium configuration and controller state (accumulated force error).
    lam : float
        Multiplier at the equilibrium (``= lambda_d`` when ``e_f' = 0`` there).
    eigenvalues : ndarray
        Eigenvalues of the Jacobian of the closed loop (exact force loop), sorted by real
        part (descending).
    slow_eigenvalue : float
        The eigenvalue of smallest nonzero magnitude (real): the force/position trade-off
        mode on the sliding surface.
    stable : bool
        ``slow_eigenvalue < 0``.
    """

    force_error: str
    q: np.ndarray
    z: np.ndarray
    lam: float
    eigenvalues: np.ndarray
    slow_eigenvalue: float
    stable: bool

    def __repr__(self):
        return (
            f"SlowMode({self.force_error!r}, q_deg={np.round(np.degrees(self.q), 4).tolist()}, "
            f"lam={self.lam:.6g}, slow_eigenvalue={self.slow_eigenvalue:.4g}, "
            f"stable={self.stable})"
        )


def closed_loop_jacobian(
    robot_, controller_, t, y, *, alpha=None, baumgarte=20.0, evaluation="compiled"
):
    """Exact Jacobian ``dF/dy`` of the continuous closed loop (exact force loop) at ``(t, y)``.

    Parameters
    ----------
    robot_ : ConstrainedRobot
        The plant (and the controller's model).
    controller_ : SlidingModeController
        The sliding-mode law (``switching="sat"``), either reading of (16); its reference
        is evaluated at ``t`` (held there: the Jacobian is that of ``y -> F(t, y)``).
    t : float
        Time (s).
    y : sequence of float
        Closed-loop state ``(q, q', z)`` as in :class:`~sliding.plant.ClosedLoop`.
    alpha : sequence of float, optional
        True plant parameters (default ``robot_.nominal``).
    baumgarte : float, optional
        Baumgarte frequency of the plant's constraint stabilisation (the default of
        :class:`~sliding.plant.ClosedLoop`).
    evaluation : {"compiled", "symbolic"}, optional
        ``"compiled"`` (default): the symbolic partial derivatives are lambdified once per
        model, partition, reading of (16) and law (with or without the force loop), every
        number -- state, reference, gains, bounds, ``epsilon``, parameters, constants --
        an argument, and cached; ``"symbolic"``: the same expressions with the numbers
        substituted and evaluated by sympy at every call (about 0.3 s a call; the
        reference of the compiled path's tests).

    Returns
    -------
    ndarray, (2 n + nz, 2 n + nz)
        ``dF/dy`` with ``F = (q', q'', z')``.

    Raises
    ------
    ArgumentError
        A controller that is not a :class:`~sliding.controller.SlidingModeController` with
        the ``"sat"`` switching, or a state outside the boundary layer (``|sigma_i| >=
        epsilon_i``: the law is not differentiable there), or an unknown ``evaluation``.
    DimensionError
        ``y`` of the wrong size.

    Notes
    -----
    Symbolic, not by differences: the plant residuals ``R1 = D q'' + h - u - J^T lambda``
    and ``R2 = J q'' + J' q' + 2 w J q' + w^2 psi`` and the law (20) with ``sat``
    linear inside the layer are written in sympy from the robot's symbolic model
    (:attr:`~sliding.model.ConstrainedRobot.symbolic` and ``reduced_symbolic``); ``u``
    depends on the current ``lambda`` through ``qr1''`` (erratum 15).  The solution
    ``w = (q'', lambda)`` of ``R(y, w) = 0`` has ``dw/dy = -R_w^{-1} R_y`` (implicit
    function theorem), every partial derivative exact and evaluated at the point; the
    only rounding is that of the evaluation and of one ``(n + m)``-square solve.  A
    finite-difference Jacobian of the same loop is limited by the Newton tolerance of
    the loop solve divided by the step and by the stiffness ratio (about ``10^4`` here),
    which is what made the slow eigenvalue of earlier versions wrong in the second digit.
    The compiled evaluation differentiates the same expressions with the numbers as
    symbols (the derivatives do not depend on their values), so it is exact in the same
    sense and agrees with the symbolic one to rounding.

    References
    ----------
    H. K. Khalil, *Nonlinear Systems*, 3rd ed., Prentice Hall, 2002, Sec. 4.3
    (linearization); the implicit function theorem for ``dw/dy``.

    Examples
    --------
    At the equilibrium of the final set point (:func:`slow_mode`):

    >>> import numpy as np
    >>> from sliding import paper
    >>> rb = paper.robot()
    >>> sm = paper.slow_mode()
    >>> y = np.concatenate((sm.q, np.zeros(2), sm.z))
    >>> A = paper.closed_loop_jacobian(rb, paper.controller(rb), 4.0, y)
    >>> A.shape, sorted(np.round(np.linalg.eigvals(A).real, 1).tolist())
    ((5, 5), [-1644.1, -39.4, -20.0, -20.0, -0.1])
    """
    from ._loop_jacobian import jacobian_kernels, sympy_jacobian
    from .force_loop import ForceLoopSlidingController

    if evaluation not in ("compiled", "symbolic"):
        raise ArgumentError(f"evaluation must be 'compiled' or 'symbolic', got {evaluation!r}")
    k_f = None
    if isinstance(controller_, ForceLoopSlidingController):
        k_f = np.asarray(controller_.k_f, dtype=float)
        controller_ = controller_.smc
    if not isinstance(controller_, SlidingModeController) or controller_.switching != "sat":
        raise ArgumentError(
            "closed_loop_jacobian differentiates the sliding-mode law with switching='sat' "
            f"(optionally in a ForceLoopSlidingController), got {controller_!r}"
        )
    rb = robot_
    n, m, r = rb.n, rb.m, rb.r
    nz_smc = controller_.n_states
    nz = nz_smc + (m if k_f is not None else 0)
    y = np.asarray(y, dtype=float)
    if y.shape != (2 * n + nz,):
        raise DimensionError(f"y must have {2 * n + nz} entries (q, q', z), got {y.shape}")
    a_true = np.asarray(rb.nominal if alpha is None else alpha, dtype=float)
    if a_true.shape != (r,):
        raise DimensionError(f"alpha must have {r} entries, got shape {a_true.shape}")
    if evaluation == "symbolic":
        return sympy_jacobian(rb, controller_, k_f, t, y, a_true, baumgarte)
    law = jacobian_kernels(rb, controller_.force_error, k_f is not None, nz_smc)
    ref = controller_.reference(float(t))
    consts = [float(rb.constants[c]) for c in rb.symbolic.constants]
    gains = [
        np.asarray(ref.q1, dtype=float), np.asarray(ref.dq1, dtype=float),
        np.asarray(ref.ddq1, dtype=float), np.asarray(ref.lam, dtype=float),
        np.asarray(ref.f, dtype=float), np.asarray(controller_.Lambda1, dtype=float),
        np.asarray(controller_.Lambda2, dtype=float), np.asarray(controller_.alpha_bound),
        1.0 / np.asarray(controller_.epsilon, dtype=float),
        np.asarray(controller_.alpha_nominal, dtype=float),
        np.broadcast_to(k_f if k_f is not None else np.zeros(m), (m,)),
        [float(baumgarte)], a_true, consts,
    ]  # fmt: skip
    par = np.concatenate([np.ravel(np.asarray(g, dtype=float)) for g in gains]).tolist()
    yl = y.tolist()
    w_val = np.zeros(n + m)
    for _ in range(50):
        res = np.asarray(law.R(yl, w_val.tolist(), par), dtype=float).ravel()
        step = np.linalg.solve(np.asarray(law.Rw(yl, w_val.tolist(), par), dtype=float), -res)
        w_val = w_val + step
        if np.max(np.abs(step)) <= 1e-15 * max(1.0, float(np.max(np.abs(w_val)))):
            break
    Rw_v, Ry_v, sig_val, dz_y, dz_w = (
        np.asarray(v, dtype=float) for v in law.rest(yl, w_val.tolist(), par)
    )
    sig_val = sig_val.ravel()
    if np.any(np.abs(sig_val) >= controller_.epsilon):
        raise ArgumentError(
            f"the state is outside the boundary layer (sigma = {sig_val.tolist()}): the law "
            "is not differentiable there"
        )
    dw = -np.linalg.solve(Rw_v, Ry_v.reshape(n + m, -1))
    dim = 2 * n + nz
    A = np.zeros((dim, dim))
    A[:n, n : 2 * n] = np.eye(n)
    A[n : 2 * n] = dw[:n]
    A[2 * n :] = dz_y.reshape(nz, -1) + dz_w.reshape(nz, -1) @ dw
    return A


def slow_mode(force_error="multiplier", *, alpha=None, t=4.0, robot_kwargs=None, **ctrl_kwargs):
    """Equilibrium and eigenvalues of the closed loop at the final set point (erratum 9).

    Parameters
    ----------
    force_error : {"multiplier", "joint"}, optional
        Reading of (16) used by the controller.
    alpha : sequence of 3 floats, optional
        True plant parameters (default :data:`ALPHA_TRUE`).
    t : float, optional
        The instant of the linearization (default 4 s); the reference must be constant
        there (``t > pi / 1.26``).
    robot_kwargs : dict, optional
        Keywords of :func:`robot` (other lengths, say).
    **ctrl_kwargs
        Keywords of :func:`controller` (gains).

    Returns
    -------
    SlowMode
        The equilibrium, all eigenvalues and the slow one with its sign.

    Raises
    ------
    ArgumentError
        ``t`` not after the end of the motion, bad controller options.
    SimulationError, AlgebraicLoopError
        The closed loop cannot be evaluated near the set point.

    On the sliding surface ``e_m' = -Lambda1 e_m - Lambda2 e_f`` with ``e_f'`` the force
    error, which on the circle depends on the position only through gravity; the loop can
    only reach ``lambda = lambda_d`` by moving ``q1`` away from ``q1_d`` (the equilibrium
    has ``e_f' = 0``, ``e_m = -Lambda1^-1 Lambda2 e_f != 0``), and whether it gets there
    depends on the sign of the slow eigenvalue.  The closed loop (exact force loop,
    :class:`~sliding.plant.ClosedLoop`) is solved for its equilibrium by least squares and
    linearized exactly (:func:`closed_loop_jacobian`: symbolic partial derivatives and the
    implicit function theorem for the force loop; a central-difference Jacobian is wrong
    in the second digit of this eigenvalue, -0.0787 instead of -0.0832 1/s, because the
    loop's other modes are 10^4 times faster).  By Lyapunov's indirect method the equilibrium
    is locally asymptotically stable when every eigenvalue has a negative real part and
    unstable when one has a positive real part.

    References
    ----------
    H. K. Khalil, *Nonlinear Systems*, 3rd ed., Prentice Hall, 2002, Sec. 4.3 (the
    indirect method).
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Theorem of Section III, read with erratum 9.

    Examples
    --------
    >>> from sliding import paper
    >>> paper.slow_mode("multiplier").stable, paper.slow_mode("joint").stable
    (True, False)
    """
    from scipy.optimize import least_squares

    from .plant import ClosedLoop

    t = as_real(t, "t")
    if t <= T_SWITCH:
        raise ArgumentError(
            f"the set point is constant only for t > pi / 1.26 = {T_SWITCH:.4f} s, got t = {t}"
        )
    rb = robot(**(robot_kwargs or {}))
    ctrl = controller(rb, force_error=force_error, **ctrl_kwargs)
    alpha = ALPHA_TRUE if alpha is None else alpha
    loop = ClosedLoop(rb, ctrl, alpha=alpha)
    n, nz = rb.n, loop.nz
    q_d = np.array([math.radians(15.0), Q0[1]])
    y0 = loop.initial_state(q_d, np.zeros(n))
    scale = np.concatenate((np.ones(2 * n), np.full(nz, 1.0)))
    sol = least_squares(lambda y: loop(t, y) * scale, y0, xtol=1e-14, ftol=1e-14, gtol=1e-14)
    y = sol.x
    A = closed_loop_jacobian(rb, ctrl, t, y, alpha=alpha)
    ev = np.linalg.eigvals(A)
    ev = ev[np.argsort(-ev.real)]
    mags = np.abs(ev)
    cand = ev[mags > 1e-6 * max(1.0, float(np.max(mags)))]
    slow = cand[np.argmin(np.abs(cand))]
    lam = float(loop.signals(t, y)["lam"][0])
    return SlowMode(
        force_error=force_error,
        q=y[:n].copy(),
        z=y[2 * n : 2 * n + nz].copy(),
        lam=lam,
        eigenvalues=ev,
        slow_eigenvalue=float(slow.real),
        stable=bool(slow.real < 0),
    )


def figures(result):
    """The paper's Figs. 2-7 for a :class:`~sliding.results.SimulationResult`.

    Parameters
    ----------
    result : SimulationResult
        A run of the paper's two-joint arm (:func:`run`).

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        ``"fig2"`` desired trajectory ``q1_d``, ``"fig3"`` actual ``q1`` (with ``q1_d``),
        ``"fig4"`` contact force ``lambda`` (with ``lambda_d``; the paper's label,
        erratum 16: ``lambda`` is the multiplier, ``f2 = -2 l1 l2 sin q2* lambda``),
        ``"fig5"`` sliding surface ``s1``, ``"fig6"`` and ``"fig7"`` the torques.  Angles in
        degrees as in the paper.  No pyplot state is touched.

    Raises
    ------
    ArgumentError
        ``result`` is not a :class:`~sliding.results.SimulationResult`.
    DimensionError
        A run of a robot other than a two-joint arm with one constraint.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV, Figs. 2-7 (erratum 16 for the label of Fig. 4).
    J. D. Hunter, "Matplotlib: A 2D graphics environment", Computing in Science &
    Engineering 9 (2007) 90-95.

    Examples
    --------
    >>> from sliding import paper
    >>> figs = paper.figures(paper.run(t_final=0.1))
    >>> sorted(figs)
    ['fig2', 'fig3', 'fig4', 'fig5', 'fig6', 'fig7']
    """
    from matplotlib.figure import Figure

    from .results import SimulationResult

    if not isinstance(result, SimulationResult):
        raise ArgumentError(
            f"figures needs a SimulationResult (see run), got {type(result).__name__}"
        )
    if result.q.shape[1] != 2 or result.lam.shape[1] != 1:
        raise DimensionError(
            "figures draws the paper's two-joint arm with one constraint; this run has "
            f"{result.q.shape[1]} joints and {result.lam.shape[1]} constraints"
        )
    t = result.t

    def new(title, ylabel):
        fig = Figure(figsize=(6.0, 3.2), layout="constrained")
        ax = fig.add_subplot()
        ax.set_title(title)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        return fig, ax

    figs = {}
    fig, ax = new("Fig. 2: desired trajectory", "q1_d (deg)")
    ax.plot(t, np.degrees(result.q_d[:, 0]))
    figs["fig2"] = fig
    fig, ax = new("Fig. 3: actual trajectory of joint 1", "q1 (deg)")
    ax.plot(t, np.degrees(result.q[:, 0]), label="q1")
    ax.plot(t, np.degrees(result.q_d[:, 0]), "--", label="q1_d")
    ax.legend()
    figs["fig3"] = fig
    fig, ax = new("Fig. 4: contact force (multiplier lambda)", "lambda")
    ax.plot(t, result.lam[:, 0], label="lambda")
    ax.plot(t, result.lam_d[:, 0], "--", label="lambda_d")
    ax.legend()
    figs["fig4"] = fig
    fig, ax = new("Fig. 5: sliding surface", "s1 (rad/s)")
    if result.s is not None:
        ax.plot(t, result.s[:, 0])
    figs["fig5"] = fig
    for k, name in ((0, "fig6"), (1, "fig7")):
        fig, ax = new(f"Fig. {6 + k}: torque at joint {k + 1}", f"u{k + 1} (N m)")
        ax.plot(t, result.u[:, k])
        figs[name] = fig
    return figs


def _final_window_max(result, window=1.0):
    sel = result.t >= result.t[-1] - window
    return float(np.max(np.abs(result.force_error[sel, 0])))


def comparison(results=None, *, with_slow_mode=True):
    """Our numbers next to the paper's two numbers, with notes, as data.

    Parameters
    ----------
    results : dict, optional
        ``{"multiplier": SimulationResult, "joint": SimulationResult}`` of the paper's
        set-up (run when missing).
    with_slow_mode : bool, optional
        Add the slow eigenvalue of each reading (:func:`slow_mode`).

    Returns
    -------
    dict
        ``"max_tracking_error_joint1"`` and ``"final_force_error"``, each a dict with
        ``paper``, ``ours`` (the default multiplier reading), ``ours_joint_reading``,
        ``unit`` and ``note``; ``"slow_mode"`` (when asked); ``"setup"``.

    Raises
    ------
    ArgumentError
        ``results`` has keys other than ``"multiplier"`` and ``"joint"`` or values that
        are not :class:`~sliding.results.SimulationResult`.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV (the two numbers, under Figs. 3 and 4), with errata 8, 9 and 10.

    Examples
    --------
    Short runs (the paper's are 5 s, the default when ``results`` is omitted):

    >>> from sliding import paper
    >>> runs = {fe: paper.run(force_error=fe, t_final=0.1) for fe in ("multiplier", "joint")}
    >>> cmp = paper.comparison(runs, with_slow_mode=False)
    >>> cmp["max_tracking_error_joint1"]["paper"], cmp["final_force_error"]["paper"]
    (0.06, 0.1)
    >>> bool(cmp["max_tracking_error_joint1"]["ours"] < 0.06)
    True
    """
    from .results import SimulationResult

    results = dict(results or {})
    bad = sorted(set(results) - {"multiplier", "joint"})
    if bad:
        raise ArgumentError(f"results keys must be 'multiplier' and/or 'joint', got {bad}")
    for key, res in results.items():
        if not isinstance(res, SimulationResult):
            raise ArgumentError(
                f"results[{key!r}] must be a SimulationResult, got {type(res).__name__}"
            )
    for fe in ("multiplier", "joint"):
        if fe not in results:
            results[fe] = run(force_error=fe)
    rm, rj = results["multiplier"], results["joint"]
    out = {
        "max_tracking_error_joint1": {
            "paper": PAPER_NUMBERS["max_tracking_error_joint1"],
            "ours": float(rm.metrics.max_tracking_error[0]),
            "ours_joint_reading": float(rj.metrics.max_tracking_error[0]),
            "unit": "rad",
            "note": (
                "max_t |q1 - q1_d|.  In both readings the maximum is reached at the end of "
                "the run, not during the motion: on s1 = 0 the accumulated force error "
                "drives q1 away from q1_d (e_m' + Lambda1 e_m = -Lambda2 e_f, erratum 9).  "
                "The multiplier reading moves q1 towards the point where gravity gives "
                "lambda = lambda_d, the joint reading (opposite sign of the effective "
                "gain) away from it.  The physical set behind alpha, beta, eta is not "
                "given (erratum 10); the numbers depend on l1 through e1 = g/l1 and "
                "J = -2 l1 l2 sin q2*."
            ),
        },
        "final_force_error": {
            "paper": PAPER_NUMBERS["final_force_error"],
            "ours": float(rm.metrics.final_force_error[0]),
            "ours_joint_reading": float(rj.metrics.final_force_error[0]),
            "ours_max_last_second": _final_window_max(rm),
            "ours_joint_reading_max_last_second": _final_window_max(rj),
            "unit": "multiplier lambda (paper's Fig. 4)",
            "note": (
                "|lambda(5) - lambda_d| (and the max over the last second).  Nothing in the "
                "law drives lambda to lambda_d directly: the torques fix lambda through the "
                "constraint rows, lambda - lambda_d = (J D^-1 J^T)^-1 J D^-1 [Y1 (alpha - "
                "phi) + (B1 + L) s1]; only the slow position/force trade-off on s1 = 0 "
                "reduces it (stable in the multiplier reading, unstable in the joint one)."
            ),
        },
        "setup": {
            "physical": {k: v for k, v in PAPER_PHYSICAL.items()},
            "alpha_beta_eta": ALPHA_TRUE,
            "sample_time": rm.info.get("sample_time"),
            "sensor_tau": rm.info.get("sensor_tau"),
            "mode": rm.info.get("mode"),
        },
    }
    if with_slow_mode:
        sm, sj = slow_mode("multiplier"), slow_mode("joint")
        out["slow_mode"] = {
            "multiplier": sm.slow_eigenvalue,
            "joint": sj.slow_eigenvalue,
            "unit": "1/s",
            "note": (
                "slow real eigenvalue of the closed loop at the final set point; its time "
                "constant (about 1 / |eigenvalue| s) explains why lambda is still away from "
                "lambda_d after 5 s"
            ),
        }
    return out


@dataclass(frozen=True)
class RobustnessRow:
    """One plant of the robustness run (true parameters ``alpha_true``).

    Attributes
    ----------
    scale : tuple of 3 floats
        Relative perturbation of ``(alpha, beta, eta)``: ``alpha_true = ALPHA_TRUE * (1 +
        scale)``.
    alpha_true : tuple of 3 floats
        The plant's parameters.
    bounds_hold : bool
        ``|alpha_true_i| < bar alpha_i`` for every ``i`` (the hypothesis of the theorem).
    max_tracking_error_joint1 : float
        ``max_t |q1 - q1_d|`` (rad).
    final_force_error : float
        ``|lambda(T) - lambda_d|``.
    rms_force_error : float
        RMS of ``lambda - lambda_d`` over the run.
    chattering : tuple of 2 floats
        Total variation of ``u1`` and ``u2`` (N m).
    constraint_drift : float
        ``max_t |psi(q)|``.
    """

    scale: tuple
    alpha_true: tuple
    bounds_hold: bool
    max_tracking_error_joint1: float
    final_force_error: float
    rms_force_error: float
    chattering: tuple
    constraint_drift: float


@dataclass(frozen=True)
class RobustnessTable:
    """Metrics of the paper's controller on perturbed plants.

    Attributes
    ----------
    rows : tuple of RobustnessRow
    force_error : str
    fraction : float
    """

    rows: tuple
    force_error: str
    fraction: float

    def as_dicts(self):
        """The rows as plain dicts."""
        return [dict(r.__dict__) for r in self.rows]

    def to_text(self):
        """A fixed-width text table."""
        head = (
            f"{'scale (a, b, e)':>22} {'alpha_true':>24} {'max|e1|':>9} {'|e_lam|(T)':>10} "
            f"{'rms e_lam':>9} {'TV(u1)':>8} {'TV(u2)':>8}"
        )
        lines = [head]
        for r in self.rows:
            sc = "(" + ", ".join(f"{v:+.2f}" for v in r.scale) + ")"
            at = "(" + ", ".join(f"{v:.3f}" for v in r.alpha_true) + ")"
            lines.append(
                f"{sc:>22} {at:>24} {r.max_tracking_error_joint1:9.4f} "
                f"{r.final_force_error:10.4f} {r.rms_force_error:9.4f} "
                f"{r.chattering[0]:8.2f} {r.chattering[1]:8.2f}"
            )
        return "\n".join(lines)

    def __repr__(self):
        return (
            f"RobustnessTable(force_error={self.force_error!r}, fraction={self.fraction}, "
            f"rows={len(self.rows)})"
        )


def robustness(fraction=0.2, *, force_error="multiplier", t_final=T_FINAL, **sim_kwargs):
    """Run the paper's controller on plants with ``alpha, beta, eta`` perturbed by +-fraction.

    The corners of the box ``alpha_true = ALPHA_TRUE * (1 +- fraction)`` (8 plants) and its
    centre; the controller is unchanged (it uses only the bounds ``bar alpha``).

    Parameters
    ----------
    fraction : float, optional
        Relative size of the box (``0 <= fraction < 1``; default 0.2: every corner within
        the bounds :data:`ALPHA_BOUND`).
    force_error : {"multiplier", "joint"}, optional
        Reading of (16).
    t_final : float, optional
        Length of each run (s).
    **sim_kwargs
        Keywords of :func:`sliding.plant.simulate`.

    Returns
    -------
    RobustnessTable

    Raises
    ------
    ArgumentError
        ``fraction`` outside ``[0, 1)`` or bad simulation options.
    SimulationError
        A run fails (a :class:`~sliding.exceptions.DivergenceError` when it diverges).

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section III (the theorem's hypothesis ``|alpha_i| < bar alpha_i``) and Section IV.

    Examples
    --------
    >>> from sliding import paper
    >>> table = paper.robustness(t_final=0.05)
    >>> len(table.rows), all(r.bounds_hold for r in table.rows)
    (9, True)
    """
    import itertools

    fraction = as_positive(fraction, "fraction", allow_zero=True)
    if fraction >= 1.0:
        raise ArgumentError(f"fraction must be in [0, 1) (positive parameters), got {fraction}")
    scales = [(0.0, 0.0, 0.0)] + [
        tuple(fraction * s for s in signs) for signs in itertools.product((-1, 1), repeat=3)
    ]
    rows = []
    for sc in scales:
        a = tuple(float(v * (1 + d)) for v, d in zip(ALPHA_TRUE, sc, strict=True))
        res = run(force_error=force_error, alpha=a, t_final=t_final, **sim_kwargs)
        m = res.metrics
        rows.append(
            RobustnessRow(
                scale=sc,
                alpha_true=a,
                bounds_hold=bool(np.all(np.abs(a) < np.asarray(ALPHA_BOUND))),
                max_tracking_error_joint1=float(m.max_tracking_error[0]),
                final_force_error=float(m.final_force_error[0]),
                rms_force_error=float(m.rms_force_error[0]),
                chattering=tuple(float(v) for v in m.chattering),
                constraint_drift=float(m.constraint_drift),
            )
        )
    return RobustnessTable(rows=tuple(rows), force_error=force_error, fraction=float(fraction))


def loop_realizations(force_error="multiplier", *, t_final=T_FINAL, fine_sampling=False):
    """The effect of the realization of the algebraic force loop (erratum 15), as data.

    Parameters
    ----------
    force_error : {"multiplier", "joint"}, optional
        Reading of (16).
    t_final : float, optional
        Length of each run (s; default the paper's 5 s).
    fine_sampling : bool, optional
        Add the 10 kHz sampled run (ten times slower).

    Returns
    -------
    dict
        For each realization (``"sampled 1 kHz, last measured force"`` -- the default --,
        ``"sampled 1 kHz, 5 ms sensor filter"``, ``"sampled 10 kHz"`` (only with
        ``fine_sampling=True``: ten times slower), ``"continuous, 1 ms sensor filter"``,
        ``"continuous, exact loop"``) a dict with
        ``max_tracking_error_joint1``, ``final_force_error``, ``chattering`` (total
        variation of ``u1, u2``), ``max_loop_gain`` (exact loop only) and ``wall_time``.

    Raises
    ------
    ArgumentError
        Bad ``force_error`` or ``t_final``.
    SimulationError, AlgebraicLoopError
        A realization fails to integrate or its force loop has no solution.

    Notes
    -----
    See :mod:`sliding.plant` ("How the algebraic loop is realized") for the three
    realizations: the zero-order hold with the last measured force, a first-order sensor
    filter, and the exact loop solved by Newton's method at every evaluation.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    (17)-(20): ``qr1''`` contains the current force error (erratum 15).
    G. F. Franklin, J. D. Powell, M. L. Workman, *Digital Control of Dynamic Systems*,
    3rd ed., Addison-Wesley, 1998 (emulation of a continuous law with a zero-order hold).

    Examples
    --------
    >>> from sliding import paper
    >>> loops = paper.loop_realizations(t_final=0.05)
    >>> len(loops), bool(loops["continuous, exact loop"]["max_loop_gain"] < 1)
    (4, True)
    """
    cases = {
        "sampled 1 kHz, last measured force": {},
        "sampled 1 kHz, 5 ms sensor filter": {"sensor_tau": 5e-3},
        "sampled 10 kHz": {"sample_time": 1e-4},
        "continuous, 1 ms sensor filter": {"sample_time": None, "sensor_tau": 1e-3},
        "continuous, exact loop": {"sample_time": None},
    }
    if not fine_sampling:
        del cases["sampled 10 kHz"]
    out = {}
    for name, kw in cases.items():
        res = run(force_error=force_error, t_final=t_final, **kw)
        m = res.metrics
        out[name] = {
            "max_tracking_error_joint1": float(m.max_tracking_error[0]),
            "final_force_error": float(m.final_force_error[0]),
            "chattering": tuple(float(v) for v in m.chattering),
            "max_loop_gain": float(res.info["max_loop_gain"]),
            "wall_time": float(res.info["wall_time"]),
        }
    return out
