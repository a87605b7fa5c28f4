"""Task-space interface: paths along the constraint and the contact force in newtons.

The controllers of :mod:`sliding` work in joint space: they read a
:class:`~sliding.reference.ReferencePoint` with ``q_d, q_d', q_d''`` (their independent
coordinates ``q1_d, ...``) and the multiplier ``lambda_d``.  This module lets the reference
be stated where a robotics engineer states it:

* the motion as a **path along the constraint** -- a point ``p(s)`` of the end effector on
  the constraint surface, ``s(t)`` its arc length (:class:`LinePath`, :class:`CirclePath`,
  or :func:`arc_length_path`, the line or circle of the robot's own constraint);
  :class:`PathReference` solves the inverse kinematics on the constraint and returns the
  joint-space reference of the controllers;
* the force as the **Cartesian normal force** in N (:func:`normal_force`,
  :func:`lambda_from_normal_force`, :func:`contact_force`), which does not depend on how
  ``psi`` is scaled;
* the **independent coordinates** chosen at the path's initial configuration by the rule of
  :class:`~sliding.model.ConstrainedRobot` (:func:`choose_independent`).

Sign convention (:mod:`sliding.model`): ``D q'' + B q' + G = u + J^T lambda`` with
``psi(q) = phi(H(q))``, ``p = H(q)`` the end effector.  By the chain rule ``J = grad phi^T
J_H`` (``J_H = dH/dq``), so ``J^T lambda = J_H^T (grad phi lambda)``: the constraint acts on
the robot as the Cartesian force

.. math::

    F = \\nabla_p \\phi(p)\\, \\lambda = \\sum_i f_i\\, n_i, \\qquad
    n_i = \\frac{\\nabla_p \\phi_i}{|\\nabla_p \\phi_i|}, \\qquad
    f_i = |\\nabla_p \\phi_i|\\, \\lambda_i ,

applied at the end effector by the environment (the generalized force of a tip force ``F``
is ``J_H^T F``, virtual work; ``F`` is unique when ``J_H`` has full row rank).  ``f_i`` (N
for lengths in m) is the normal force of constraint ``i`` along ``n_i``, the normal that
points towards ``phi_i > 0``: ``f > 0`` means the environment pushes the tip towards
``phi > 0`` (the tip pushes the environment with ``-F``).  Replacing ``psi`` by ``c psi``
divides ``lambda`` by ``c`` and multiplies ``grad phi`` by ``c``: ``F`` does not change for
any ``c != 0``, ``f`` does not change for ``c > 0`` (``c < 0`` flips ``n`` and with it the
sign of ``f``).  For the paper's circle ``phi = x^2 + y^2 - r^2``: ``n`` points outward,
``|grad phi| = 2 r`` and ``f = 2 r lambda`` (27.7 N for ``lambda_d = 10``); the joint-space
force ``J^T lambda = (0, -2 l1 l2 sin q2* lambda)`` is (33) of the paper (erratum 16).

``grad phi`` is not formed symbolically: it is ``J_H^{+T} J^T`` (the unique solution of
``J_H^T g = J^T`` when ``J_H`` has full row rank), from the compiled ``J`` of the model and
the kinematic Jacobian ``J_H`` compiled here once per symbolic model.
"""

import math
import weakref
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import sympy as sp

from ._numerics import as_positive, as_real, as_vector, rank_threshold
from .exceptions import ArgumentError, DimensionError, OffManifoldError, SingularPartitionError
from .model import require_robot
from .reference import ReferencePoint

__all__ = [
    "LinePath",
    "CirclePath",
    "arc_length_path",
    "PathPoint",
    "PathReference",
    "choose_independent",
    "constraint_normals",
    "contact_force",
    "normal_force",
    "lambda_from_normal_force",
]

_EPS = np.finfo(float).eps
#: Largest distance (relative to the arm's length scale) of a path point from the
#: constraint surface: rounding is ~1e-15, a path off the surface is far above.
_ON_SURFACE_RTOL = math.sqrt(_EPS)
#: Most continuation steps of length ``l / 20`` between two calls of a PathReference.
_MAX_CONTINUATION_STEPS = 10_000


# --------------------------------------------------------------------------- kinematics

#: Compiled ``(H, J_H, J_H')`` per symbolic model (shared by robots of one description).
_KIN_CACHE = weakref.WeakKeyDictionary()


def _kinematics(robot):
    """``f(q, dq) -> (H, J_H, J_H')`` of ``robot`` (compiled once per symbolic model)."""
    sym = robot.symbolic
    if sym.H is None:
        raise ArgumentError(
            f"{robot.name} was built without forward kinematics: it has no task space "
            "(build it with kinematics=... and position=...)"
        )
    f = _KIN_CACHE.get(sym)
    if f is None:
        q, dq = sp.Matrix(sym.q), sp.Matrix(sym.dq)
        H = sp.Matrix(sym.H)
        JH = H.jacobian(q)
        JHd = sp.zeros(*JH.shape)
        for qk, dqk in zip(q, dq, strict=True):  # J_H' = sum_k dJ_H/dq_k q_k'
            JHd += JH.diff(qk) * dqk
        raw = sp.lambdify([list(sym.q), list(sym.dq), list(sym.constants)], (H, JH, JHd), cse=True)

        def f(qv, dqv, c, raw=raw):
            h, jh, jhd = raw(qv, dqv, c)
            return (
                np.asarray(h, dtype=float).reshape(-1),
                np.asarray(jh, dtype=float),
                np.asarray(jhd, dtype=float),
            )

        _KIN_CACHE[sym] = f
    return f


def _constants(robot):
    values = robot.constants
    return [values[s] for s in robot.symbolic.constants]


def _length_scale(JH):
    """The arm's length scale at a configuration: ``||J_H||_2`` (length per radian)."""
    return float(np.linalg.norm(JH, 2))


# --------------------------------------------------------------------------- forces


def constraint_normals(robot, q):
    """The task-space gradients ``grad_p phi_i`` of the constraints at ``p = H(q)``.

    Parameters
    ----------
    robot : ConstrainedRobot
        Built with forward kinematics ``p = H(q)``.
    q : sequence of float, length n
        Joint configuration.

    Returns
    -------
    ndarray, (m, d)
        Row ``i`` is ``grad_p phi_i`` (``d`` the dimension of ``p``); ``J(q) = N J_H(q)``.

    Raises
    ------
    ArgumentError
        ``robot`` is not a :class:`~sliding.model.ConstrainedRobot` or has no kinematics.
    DimensionError, NonFiniteError
        ``q`` of the wrong length or not finite.
    SingularPartitionError
        ``J_H(q)`` has not full row rank ``d`` (a kinematic singularity, or fewer joints
        than task coordinates): the tip force is not determined by the joint torques.

    Notes
    -----
    By the chain rule ``J = N J_H``; when ``J_H`` (``d x n``) has full row rank, ``N^T`` is
    the unique solution of ``J_H^T N^T = J^T``, computed by least squares (an SVD) and exact
    to rounding.  The rank decision uses the toolbox tolerance policy on ``J_H``.

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006,
    Sec. 4.10 (the Jacobian transpose maps a tip force to joint torques).

    Examples
    --------
    The paper's circle ``x^2 + y^2 - r^2``: the gradient is ``2 p``.

    >>> import numpy as np
    >>> from sliding import paper
    >>> from sliding.task_space import constraint_normals
    >>> robot = paper.robot()
    >>> q = robot.operating_point
    >>> N = constraint_normals(robot, q)
    >>> bool(np.allclose(N[0], 2 * robot.forward_kinematics(q), rtol=1e-13, atol=0))
    True
    """
    require_robot(robot)
    q = as_vector(q, robot.n, "q")
    _, JH, _ = _kinematics(robot)(q.tolist(), [0.0] * robot.n, _constants(robot))
    return _normals(robot, q, JH)


def _normals(robot, q, JH):
    d = JH.shape[0]
    U, sv, Vt = sla.svd(JH, full_matrices=False)
    tol = rank_threshold(JH)
    if sv.size < d or sv[-1] <= tol:
        raise SingularPartitionError(
            f"the kinematic Jacobian dH/dq has rank < {d} at q = {q.tolist()}: the tip force "
            "is not determined by the joint torques there (kinematic singularity)"
        )
    J = robot.jacobian(q)
    # J_H^T N^T = J^T with J_H = U S Vt: N^T = U S^-1 Vt J^T
    return ((U / sv) @ (Vt @ J.T)).T


def contact_force(robot, q, lam):
    """The Cartesian force ``F = grad_p phi(H(q)) lambda`` of the constraint on the tip.

    Parameters
    ----------
    robot : ConstrainedRobot
        Built with forward kinematics.
    q : sequence of float, length n
    lam : float or sequence of float, length m
        The multiplier (a float when ``m = 1``).

    Returns
    -------
    ndarray, (d,)
        The force the environment applies at the end effector, in the frame of ``p``
        (N for lengths in m); ``J_H(q)^T F = J(q)^T lambda``.

    Raises
    ------
    ArgumentError, DimensionError, NonFiniteError, SingularPartitionError
        As :func:`constraint_normals`; ``lam`` of the wrong length.

    Notes
    -----
    ``F`` does not depend on the scaling of ``psi`` (``c psi``, ``lambda / c``: any
    ``c != 0``).  See the module notes for the derivation and the sign.

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006,
    Sec. 4.10.

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.task_space import contact_force
    >>> robot = paper.robot()
    >>> [round(float(v), 6) for v in contact_force(robot, robot.operating_point, 10.0)]
    [15.756924, -22.778371]
    """
    N = constraint_normals(robot, q)
    return as_vector(lam, robot.m, "lam") @ N


def normal_force(robot, q, lam):
    """The normal contact force in N, ``f_i = |grad_p phi_i| lambda_i``, from the multiplier.

    Parameters
    ----------
    robot : ConstrainedRobot
        Built with forward kinematics.
    q : sequence of float, length n
        The configuration (the measured or the desired one).
    lam : float or sequence of float, length m
        The multiplier ``lambda`` (a float when ``m = 1``).

    Returns
    -------
    ndarray, (m,)
        ``f_i``, the force of constraint ``i`` on the tip along its unit normal
        ``n_i = grad phi_i / |grad phi_i|`` (towards ``phi_i > 0``); ``F = sum_i f_i n_i``.

    Raises
    ------
    ArgumentError, DimensionError, NonFiniteError, SingularPartitionError
        As :func:`constraint_normals`; ``lam`` of the wrong length.

    Notes
    -----
    Invariant under ``psi -> c psi`` for ``c > 0`` (``c < 0`` reverses ``n_i`` and the
    sign of ``f_i``; the vector :func:`contact_force` is invariant for every ``c``).
    Inverse: :func:`lambda_from_normal_force`.

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006,
    Sec. 4.10; the sign convention of :mod:`sliding.model` ((7) of the seed paper).

    Examples
    --------
    The paper's ``lambda_d = 10`` on its circle (``|grad phi| = 2 r``):

    >>> from sliding import paper
    >>> from sliding.task_space import normal_force
    >>> robot = paper.robot()
    >>> round(float(normal_force(robot, robot.operating_point, paper.LAMBDA_D)[0]), 6)
    27.697199
    """
    N = constraint_normals(robot, q)
    return as_vector(lam, robot.m, "lam") * np.linalg.norm(N, axis=1)


def lambda_from_normal_force(robot, q, force):
    """The multiplier ``lambda_i = f_i / |grad_p phi_i|`` of a normal force in N.

    Parameters
    ----------
    robot : ConstrainedRobot
        Built with forward kinematics.
    q : sequence of float, length n
    force : float or sequence of float, length m
        Desired normal forces ``f_i`` along ``n_i`` (a float when ``m = 1``).

    Returns
    -------
    ndarray, (m,)
        ``lambda`` with :func:`normal_force` ``(robot, q, lambda) == force``.

    Raises
    ------
    ArgumentError, DimensionError, NonFiniteError, SingularPartitionError
        As :func:`constraint_normals`; ``force`` of the wrong length.

    Notes
    -----
    ``|grad phi_i| > 0`` on a regular constraint (``J`` of full row rank).

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006,
    Sec. 4.10.

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.task_space import lambda_from_normal_force
    >>> robot = paper.robot()
    >>> lam = lambda_from_normal_force(robot, robot.operating_point, 20.0)   # 20 N
    >>> round(float(lam[0]), 6)                                            # 20 / (2 r)
    7.220947
    """
    N = constraint_normals(robot, q)
    return as_vector(force, robot.m, "force") / np.linalg.norm(N, axis=1)


# --------------------------------------------------------------------------- partition


def choose_independent(robot, q, *, atol=None, rtol=None):
    """The independent coordinates the model's rule picks at the configuration ``q``.

    Parameters
    ----------
    robot : ConstrainedRobot
    q : sequence of float, length n
        The configuration (e.g. the start of a path).
    atol, rtol : float, optional
        Tolerances of the rank decision on ``J(q)`` (the toolbox policy,
        :mod:`descriptor.tolerance`).

    Returns
    -------
    tuple of int
        ``n - m`` indices: all but the ``m`` columns chosen first by a QR factorization
        with column pivoting of ``J(q)`` (the best-conditioned ``J2``), the rule
        :class:`~sliding.model.ConstrainedRobot` applies at its operating point.  Use
        ``robot.with_partition(...)`` to get the robot with these (it shares the compiled
        code and the cached reduced model).

    Raises
    ------
    ArgumentError, DimensionError, NonFiniteError
        Bad ``robot`` or ``q``, negative tolerances.
    SingularPartitionError
        ``J(q)`` has rank < ``m``.

    References
    ----------
    G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., Johns Hopkins, 2013,
    Sec. 5.4.2 (QR with column pivoting as a subset selection).

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.task_space import choose_independent
    >>> robot = paper.robot()
    >>> choose_independent(robot, robot.operating_point)
    (0,)
    """
    require_robot(robot)
    q = as_vector(q, robot.n, "q")
    J = robot.jacobian(q)
    _, R, piv = sla.qr(J, pivoting=True)
    tol = rank_threshold(J, atol, rtol)
    rank = int(np.sum(np.abs(np.diag(R)) > tol))
    if rank < robot.m:
        raise SingularPartitionError(
            f"the constraint Jacobian has rank {rank} < m = {robot.m} at q = {q.tolist()}"
        )
    dependent = {int(i) for i in piv[: robot.m]}
    return tuple(i for i in range(robot.n) if i not in dependent)


# --------------------------------------------------------------------------- paths


def _point(value, name, dim=None):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be a real vector, got {value!r}") from None
    if arr.ndim != 1 or arr.size == 0 or (dim is not None and arr.size != dim):
        want = f"length {dim}" if dim is not None else "a 1-D vector"
        raise DimensionError(f"{name} must be {want}, got shape {arr.shape}")
    return as_vector(arr, arr.size, name)


@dataclass(frozen=True, eq=False)
class LinePath:
    """The straight line ``p(s) = point + s u`` (``u`` the unit ``direction``).

    Attributes
    ----------
    point : ndarray, (d,)
        ``p(0)``.
    direction : ndarray, (d,)
        The unit tangent ``u`` (normalized on construction); ``s`` is the arc length.

    Examples
    --------
    >>> from sliding.task_space import LinePath
    >>> path = LinePath([1.0, 0.0], [0.0, 2.0])
    >>> [v.tolist() for v in path(0.5)]
    [[1.0, 0.5], [0.0, 1.0], [0.0, 0.0]]
    """

    point: np.ndarray
    direction: np.ndarray

    def __post_init__(self):
        p = _point(self.point, "point")
        u = _point(self.direction, "direction", p.size)
        norm = float(np.linalg.norm(u))
        if norm == 0.0:
            raise ArgumentError("direction must be a nonzero vector")
        object.__setattr__(self, "point", p)
        object.__setattr__(self, "direction", u / norm)

    def __call__(self, s):
        """``(p(s), dp/ds, d^2p/ds^2)``."""
        s = as_real(s, "s")
        return self.point + s * self.direction, self.direction.copy(), np.zeros_like(self.point)


@dataclass(frozen=True, eq=False)
class CirclePath:
    """The planar circle ``p(s) = c + r (cos theta, sin theta)``, ``theta = theta0 +- s / r``.

    Attributes
    ----------
    center : ndarray, (2,)
        ``c``.
    radius : float
        ``r > 0``.
    start_angle : float
        ``theta0`` (rad): ``p(0) = c + r (cos theta0, sin theta0)``.
    clockwise : bool
        ``False`` (default): ``s`` grows counter-clockwise.

    Examples
    --------
    >>> from sliding.task_space import CirclePath
    >>> path = CirclePath([0.0, 0.0], 2.0)
    >>> [[round(float(x), 12) for x in v] for v in path(0.0)]
    [[2.0, 0.0], [0.0, 1.0], [-0.5, 0.0]]
    """

    center: np.ndarray
    radius: float
    start_angle: float = 0.0
    clockwise: bool = False

    def __post_init__(self):
        object.__setattr__(self, "center", _point(self.center, "center", 2))
        object.__setattr__(self, "radius", as_positive(self.radius, "radius"))
        object.__setattr__(self, "start_angle", as_real(self.start_angle, "start_angle"))
        object.__setattr__(self, "clockwise", bool(self.clockwise))

    def __call__(self, s):
        """``(p(s), dp/ds, d^2p/ds^2)``."""
        s = as_real(s, "s")
        r = self.radius
        sign = -1.0 if self.clockwise else 1.0
        th = self.start_angle + sign * s / r
        c, sn = math.cos(th), math.sin(th)
        return (
            self.center + r * np.array([c, sn]),
            sign * np.array([-sn, c]),
            -np.array([c, sn]) / r,
        )


def arc_length_path(robot, q0=None, *, atol=None, rtol=None):
    """The line or circle of the robot's constraint through the tip at ``q0``, by arc length.

    Parameters
    ----------
    robot : ConstrainedRobot
        Built with forward kinematics; its constraint surface must be a curve (``d - m =
        1``: one constraint in the plane) that is a straight line or a circle.
    q0 : sequence of float, optional
        Configuration on the constraint where ``s = 0`` (default: the operating point).
    atol, rtol : float, optional
        Tolerance of the decision "the curvature is zero" (``|kappa| l <= max(atol, rtol)``
        with ``l = ||J_H(q0)||_2`` the arm's length scale; default ``rtol =
        descriptor.tolerance.default_rtol(d)``).

    Returns
    -------
    LinePath or CirclePath
        ``s = 0`` at ``H(q0)``; ``s`` grows along ``n^T`` rotated by +90 degrees
        (counter-clockwise about the outward normal ``n`` of :func:`normal_force`).

    Raises
    ------
    ArgumentError
        No kinematics, a constraint set that is not a curve (``d - m != 1``), a surface
        that is neither a line nor a circle near ``H(q0)``, or no ``q0`` and no operating
        point.
    OffManifoldError
        ``q0`` is off the constraint.
    SingularPartitionError
        ``J_H(q0)`` or ``J(q0)`` rank-deficient.

    Notes
    -----
    At ``p0 = H(q0)`` the unit normal ``n`` comes from :func:`constraint_normals` and the
    tangent is ``t = (-n_y, n_x)``.  A joint motion ``q' = J_H^+ t`` moves the tip along
    ``t`` on the constraint (``J q' = n^T t |grad phi| = 0``); any ``q''`` with ``J q'' =
    -J' q'`` keeps it there, and the normal part of ``p'' = J_H q'' + J_H' q'`` is the
    curvature ``kappa n`` (it equals ``-t^T Hess(phi) t / |grad phi|``, whatever the
    tangential part).  ``kappa = 0``: the line through ``p0`` along ``t``; otherwise the
    circle of radius ``1 / |kappa|`` about ``p0 + n / kappa``.  The result is checked at
    two more points (``s = +-l / 4``): their inverse kinematics must land on ``psi = 0``
    to within ``sqrt(eps) l`` (distance ``|psi| / |J|``), otherwise the surface is not a
    line or a circle and :class:`ArgumentError` is raised.

    References
    ----------
    M. P. do Carmo, *Differential Geometry of Curves and Surfaces*, Prentice-Hall, 1976,
    Sec. 1-5 (curvature of a plane curve, the osculating circle).

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.task_space import arc_length_path
    >>> path = arc_length_path(paper.robot())
    >>> type(path).__name__, round(path.radius, 4), [round(float(c), 12) for c in path.center]
    ('CirclePath', 1.3849, [0.0, 0.0])
    """
    require_robot(robot)
    kin = _kinematics(robot)
    c = _constants(robot)
    if q0 is None:
        if robot.operating_point is None:
            raise ArgumentError("arc_length_path needs q0 (the robot has no operating point)")
        q0 = robot.operating_point
    q0 = as_vector(q0, robot.n, "q0")
    robot.check_on_manifold(q0)
    n = robot.n
    p0, JH, _ = kin(q0.tolist(), [0.0] * n, c)
    d = p0.size
    if d - robot.m != 1 or d != 2:
        raise ArgumentError(
            f"arc_length_path needs one constraint in the plane (d = 2, m = 1); {robot.name} "
            f"has d = {d} task coordinates and m = {robot.m} constraints"
        )
    N = _normals(robot, q0, JH)
    nrm = N[0] / np.linalg.norm(N[0])
    t = np.array([-nrm[1], nrm[0]])
    dq = np.linalg.lstsq(JH, t, rcond=None)[0]
    J = robot.jacobian(q0)
    Jd = robot.jacobian_dot(q0, dq)
    ddq = np.linalg.lstsq(J, -(Jd @ dq), rcond=None)[0]
    _, _, JHd = kin(q0.tolist(), dq.tolist(), c)
    kappa = float(nrm @ (JH @ ddq + JHd @ dq))
    ell = _length_scale(JH)
    tol = rank_threshold(np.eye(d), atol, rtol)  # max(atol, rtol * 1): a relative number
    if abs(kappa) * ell <= tol:
        path = LinePath(p0, t)
    else:
        center = p0 + nrm / kappa
        rel = p0 - center
        start = math.atan2(rel[1], rel[0])
        # s grows along t: counter-clockwise when t is the +90 degree turn of (p0 - c) / r
        ccw = rel[0] * t[1] - rel[1] * t[0] > 0
        path = CirclePath(center, 1.0 / abs(kappa), start, clockwise=not ccw)
    solver = _TipSolver(robot, q0)
    for s in (0.25 * ell, -0.25 * ell):
        try:
            q = solver.position(path(s)[0], q0.copy())
        except OffManifoldError:
            q = None
        if q is None or _surface_distance(robot, q) > _ON_SURFACE_RTOL * ell:
            raise ArgumentError(
                f"the constraint of {robot.name} is neither a line nor a circle near "
                f"H(q0) = {p0.tolist()} (its osculating {type(path).__name__} leaves it)"
            )
    return path


def _surface_distance(robot, q):
    """First-order distance ``|psi(q)| / |J(q)|`` of the tip from the constraint surface."""
    psi = robot.constraint(q)
    J = robot.jacobian(q)
    return float(np.max(np.abs(psi) / np.linalg.norm(J, axis=1)))


class _TipSolver:
    """Inverse kinematics ``H(q) = p`` by Newton's method on the non-held joints.

    With ``n > d`` joints the ``n - d`` joints chosen last by a QR factorization with
    column pivoting of ``J_H(q0)`` are held at their values in ``q0`` (``held``); the other
    ``d`` (``free``) give a square, best-conditioned ``J_H[:, free]``.
    """

    def __init__(self, robot, q0, held="auto"):
        self.robot = robot
        self.kin = _kinematics(robot)
        self.c = _constants(robot)
        n = robot.n
        _, JH, _ = self.kin(q0.tolist(), [0.0] * n, self.c)
        d = JH.shape[0]
        if d > n:
            raise ArgumentError(
                f"{robot.name} has fewer joints (n = {n}) than task coordinates (d = {d})"
            )
        if held == "auto":
            _, _, piv = sla.qr(JH, pivoting=True)
            free = sorted(int(i) for i in piv[:d])
        else:
            try:
                held_t = tuple(int(i) for i in held)
            except (TypeError, ValueError):
                raise ArgumentError(f"held must be 'auto' or joint indices, got {held!r}") from None
            if len(held_t) != n - d or len(set(held_t)) != len(held_t):
                raise DimensionError(f"held must list n - d = {n - d} distinct joints")
            if any(not 0 <= i < n for i in held_t):
                raise ArgumentError(f"held must be joint indices in 0..{n - 1}, got {held_t}")
            free = [i for i in range(n) if i not in held_t]
        self.free = np.array(free, dtype=int)
        self.held = tuple(i for i in range(n) if i not in free)
        self.ell = _length_scale(JH)
        self._zeros = [0.0] * n
        sv = sla.svdvals(JH[:, self.free])
        if sv[-1] <= rank_threshold(JH):
            raise SingularPartitionError(
                f"dH/dq is singular on the joints {free} at q0 = {q0.tolist()} "
                "(kinematic singularity)"
            )

    def position(self, p, q, maxiter=50):
        """Solve ``H(q) = p`` for ``q[free]`` from ``q`` (changed in place and returned).

        Newton stops when ``|H(q) - p|_inf <= 8 eps max(l, |p|_inf)`` (the rounding of the
        tip position), or when the residual no longer halves and is below ``8 eps
        (max(l, |p|_inf) + sum_i |J_H[:, i]|_inf |q_i|)``: the rounding of the joint values
        fed to ``sin`` and ``cos`` (a relative error ``eps`` in ``q_i`` moves the tip by
        ``eps |q_i|`` times that joint's column of ``J_H``) grows with the number of
        turns a revolute joint has made, and no Newton step gets below it.
        """
        tol_p = 8.0 * _EPS * max(self.ell, float(np.max(np.abs(p))))
        res = np.inf
        for _ in range(maxiter):
            h, JH, _ = self.kin(q.tolist(), self._zeros, self.c)
            r = h - p
            res, prev = float(np.max(np.abs(r))), res
            if res <= tol_p:
                return q
            if 2.0 * res > prev:  # stalled: at the rounding level of the angles?
                floor = 8.0 * _EPS * float(np.abs(JH).max(axis=0) @ np.abs(q))
                if res <= tol_p + floor:
                    return q
            step = np.linalg.solve(JH[:, self.free], r)
            q[self.free] -= step
            if float(np.max(np.abs(step))) * self.ell <= tol_p:
                return q
        raise OffManifoldError(
            f"no joint configuration reaches the path point {p.tolist()} near {q.tolist()} "
            f"(|H(q) - p| = {res:.3g})",
            residual=res,
        )

    def rates(self, q, v, a):
        """Joint velocity and acceleration of a tip velocity ``v`` and acceleration ``a``."""
        n = self.robot.n
        _, JH, _ = self.kin(q.tolist(), self._zeros, self.c)
        JHf = JH[:, self.free]
        dq = np.zeros(n)
        dq[self.free] = np.linalg.solve(JHf, v)
        _, _, JHd = self.kin(q.tolist(), dq.tolist(), self.c)
        ddq = np.zeros(n)
        ddq[self.free] = np.linalg.solve(JHf, a - JHd @ dq)
        return dq, ddq, JH


# --------------------------------------------------------------------------- reference


@dataclass(frozen=True, eq=False)
class PathPoint(ReferencePoint):
    """A :class:`~sliding.reference.ReferencePoint` with its task-space values.

    Attributes
    ----------
    t, q, dq, ddq, lam, f, q1, dq1, ddq1
        As :class:`~sliding.reference.ReferencePoint`.
    s, ds, dds : float
        Arc length along the path and its first two time derivatives.
    p : ndarray, (d,)
        Desired tip position ``p(s)``.
    force : ndarray, (m,)
        Desired normal force in N (:func:`normal_force` of ``lam`` at ``q``).
    """

    s: float
    ds: float
    dds: float
    p: np.ndarray
    force: np.ndarray

    def __repr__(self):
        return (
            f"PathPoint(t={self.t:g}, s={self.s:g}, q={np.round(self.q, 6).tolist()}, "
            f"force={np.round(self.force, 6).tolist()})"
        )


def _scalar_triplet(value, t):
    """``(s, s', s'')`` from ``s(t)``: a triplet of numbers (or of length-1 sequences)."""
    try:
        vals = [float(np.asarray(v, dtype=float).reshape(())) for v in value]
    except (TypeError, ValueError):
        vals = None
    if vals is None or len(vals) != 3:
        raise DimensionError(
            f"s(t) must return (s, s', s'') (three numbers), got {value!r} at t = {t:g}"
        )
    if not all(math.isfinite(v) for v in vals):
        raise ArgumentError(f"s(t) contains NaN or Inf at t = {t:g}")
    return vals


class PathReference:
    """Joint-space reference from a path along the constraint and a normal force in N.

    Parameters
    ----------
    robot : ConstrainedRobot
        Built with forward kinematics ``p = H(q)``.
    path : LinePath, CirclePath or callable
        ``path(s) -> (p(s), dp/ds, d^2p/ds^2)`` on the constraint surface (``s`` the arc
        length, or any parameter); e.g. :func:`arc_length_path` ``(robot)``.
    s : callable or float
        ``s(t) -> (s, s', s'')`` (three numbers), or a constant ``s`` (at rest).
    force : float, sequence or callable, optional
        Desired normal force in N (:func:`normal_force`), constant or ``force(t)``;
        ``lambda_d = force / |grad phi(H(q_d))|`` (:func:`lambda_from_normal_force`).
        Any sign is accepted, deliberately: the rigid constraint of :mod:`sliding.plant`
        is bilateral (see the Notes), and ``force < 0`` is a pull along ``n``.
    lam : float, sequence or callable, optional
        The desired multiplier itself (give ``force`` or ``lam``, not both; a float when
        ``m = 1``).
    q0 : sequence of float, optional
        Starting guess of the inverse kinematics at ``t0`` (default: the operating point):
        it picks the branch (elbow up or down); later calls start from the previous
        solution.
    t0 : float
        The initial time (default 0): the partition is chosen at ``q_d(t0)``.
    independent : "auto", None or sequence of int
        ``"auto"`` (default): :func:`choose_independent` at ``q_d(t0)``; ``None``: the
        robot's partition; or the indices.  :attr:`robot` is the robot with this
        partition (``robot`` itself when it already has it, else
        ``robot.with_partition(...)``, shared compiled code): **build the controller
        and the simulation with** ``reference.robot``.
    held : "auto" or sequence of int
        For an arm with more joints than task coordinates (``n > d``): the ``n - d``
        joints held at their value in ``q_d(t0)`` (``"auto"``: the columns of
        ``J_H(q_d(t0))`` chosen last by QR with column pivoting).

    Raises
    ------
    ArgumentError
        Bad ``robot`` (no kinematics), ``path`` or ``s`` not callable, both or neither of
        ``force`` and ``lam``, bad ``independent`` or ``held``.  When called: a jump
        along the path since the previous call longer than 10 000 continuation steps of
        ``l / 20`` (evaluate intermediate times first).
    DimensionError, NonFiniteError
        Constants of the wrong length or not finite.  When called: ``s(t)``, ``force(t)``
        or ``lam(t)`` of the wrong shape.
    OffManifoldError
        The path point is out of reach, or not on the constraint (farther than
        ``sqrt(eps) l`` from ``psi = 0``, ``l = ||J_H||_2``).
    SingularPartitionError
        A kinematic singularity or a singular ``J2`` on the way.

    Notes
    -----
    At time ``t``: ``p = p(s)``, ``p' = p_s s'``, ``p'' = p_ss s'^2 + p_s s''``.  The
    inverse kinematics solves ``H(q) = p`` by Newton's method on the ``d`` free joints
    (``J_H[:, free]`` square), then ``J_H q' = p'`` and ``J_H q'' = p'' - J_H' q'``.  Of
    these only the independent coordinates ``q1_d, q1_d', q1_d''`` are kept; the returned
    ``q_d`` completes ``q1_d`` on ``psi = 0`` (Newton on ``J2``, as
    :class:`~sliding.reference.Reference`) and ``q_d' = L q1_d'``, ``q_d'' = L q1_d'' + L'
    q1_d'``, so ``psi(q_d) = 0``, ``J q_d' = 0`` and ``J q_d'' + J' q_d' = 0`` hold to
    rounding whatever the path; for a path on the constraint the joint values equal those
    of the inverse kinematics (the tests check both).

    One-sided or bilateral contact: the reference does not know which side of the surface
    the environment is on, and the rigid plant of :mod:`sliding.plant` holds the tip on
    ``psi = 0`` with a multiplier of either sign (a slot, a pinned tip, or a surface the
    tip is glued to), so ``force`` and ``lam`` are not restricted in sign (as in
    :class:`~sliding.reference.Reference`).  ``f > 0`` is a push of the environment on the
    tip along ``n`` (towards ``phi > 0``; the paper's disc pushing the tip outwards with
    ``lambda_d = 10``), ``f < 0`` a pull.  A one-sided contact can exert only one sign:
    the compliant contact :class:`~sliding.contact.Compliant` (environment in ``psi <
    0``) only pushes, ``lambda >= 0``, so with it a negative ``force`` is not reachable
    (the tip leaves the surface; :meth:`~sliding.contact.Compliant.pressed_configuration`
    refuses a negative ``lam`` with :class:`~sliding.exceptions.ArgumentError`).

    References
    ----------
    N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
    robots", IEEE Trans. Autom. Control 33 (1988) 419-426 (the reduced coordinates).
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006
    (inverse kinematics, the Jacobian and the tip force).

    Examples
    --------
    The paper's arm sliding 0.1 m along its circle in 1 s while pressing with 20 N:

    >>> from sliding import paper
    >>> from sliding.task_space import PathReference, arc_length_path
    >>> robot = paper.robot()
    >>> ref = PathReference(robot, arc_length_path(robot), lambda t: (0.1 * t, 0.1, 0.0),
    ...                     force=20.0)
    >>> p = ref(1.0)
    >>> round(p.s, 12), [round(float(v), 6) for v in p.force], ref.robot.independent
    (0.1, [20.0], (0,))
    >>> round(float(ref.robot.constraint(p.q)[0]), 12)
    0.0

    A pull of 5 N on the bilateral rigid contact (a negative multiplier):

    >>> pull = PathReference(robot, arc_length_path(robot), 0.0, force=-5.0)
    >>> bool(pull(0.0).lam[0] < 0.0)
    True
    """

    def __init__(
        self,
        robot,
        path,
        s,
        *,
        force=None,
        lam=None,
        q0=None,
        t0=0.0,
        independent="auto",
        held="auto",
    ):
        require_robot(robot)
        if not callable(path):
            raise ArgumentError("path must be a callable s -> (p, dp/ds, d^2p/ds^2)")
        if callable(s):
            self._s = s
        else:
            s_c = as_real(s, "s")
            self._s = lambda t: (s_c, 0.0, 0.0)
        if (force is None) == (lam is None):
            raise ArgumentError("give exactly one of force (normal force in N) and lam")
        m = robot.m
        self._use_force = force is not None
        target = force if self._use_force else lam
        tname = "force" if self._use_force else "lam"
        if callable(target):
            self._target, self._target_c = target, None
        else:
            self._target, self._target_c = None, as_vector(target, m, tname)
        self._tname = tname
        self.path = path
        self.base = robot
        self.t0 = as_real(t0, "t0")
        if q0 is None:
            if robot.operating_point is None:
                raise ArgumentError("PathReference needs q0 (the robot has no operating point)")
            q0 = robot.operating_point
        q0 = as_vector(q0, robot.n, "q0").copy()
        # the start of the path: the inverse kinematics from the guess, then the partition
        self._solver = _TipSolver(robot, q0, held)
        s0, _, _ = _scalar_triplet(self._s(self.t0), self.t0)
        p0 = _point(path(s0)[0], "path(s)")
        q_start = self._solver.position(p0, q0)
        self._check_surface(robot, q_start, self.t0)
        if isinstance(independent, str):
            if independent != "auto":
                raise ArgumentError(
                    f"independent must be 'auto', None or indices, got {independent!r}"
                )
            indep = choose_independent(robot, q_start)
        elif independent is None:
            indep = tuple(robot.independent)
        else:
            indep = independent
        self.robot = (
            robot if tuple(indep) == tuple(robot.independent) else robot.with_partition(indep)
        )
        self.held = self._solver.held
        self._i1 = np.array(self.robot.independent, dtype=int)
        self._last = q_start
        self._last_s, self._last_p = s0, p0
        self._cache_t = None
        self._cache = None

    def _check_surface(self, robot, q, t):
        dist = _surface_distance(robot, q)
        if dist > _ON_SURFACE_RTOL * self._solver.ell:
            raise OffManifoldError(
                f"the path point at t = {t:g} is off the constraint surface (distance "
                f"{dist:.3g} at q = {q.tolist()})",
                residual=dist,
            )

    def _continue(self, s, p, ps):
        """The inverse kinematics at ``p = p(s)``, marching from the previous solution.

        A jump of more than ``l / 20`` along the path (``l = ||J_H||_2``) is split into
        steps of at most that length, so that Newton's method stays on the branch of the
        previous instant (no jump to another elbow posture or a turn by ``2 pi``).  A jump
        that would need more than ``_MAX_CONTINUATION_STEPS`` such steps raises
        :class:`~sliding.exceptions.ArgumentError` (longer steps could land on the other
        branch without notice).
        """
        q = self._last.copy()
        s_last = self._last_s
        span = max(
            float(np.linalg.norm(p - self._last_p)),
            abs(s - s_last) * float(np.linalg.norm(ps)),
        )
        steps = int(math.ceil(span / (0.05 * self._solver.ell)))
        if steps > _MAX_CONTINUATION_STEPS:
            raise ArgumentError(
                f"the path parameter jumped from s = {s_last:g} to s = {s:g} since the "
                f"previous call ({steps} continuation steps of l / 20 = "
                f"{0.05 * self._solver.ell:.3g}, more than {_MAX_CONTINUATION_STEPS}): "
                "evaluate the reference at intermediate times first"
            )
        for k in range(1, steps):
            s_k = s_last + (s - s_last) * k / steps
            q = self._solver.position(np.asarray(self.path(s_k)[0], dtype=float), q)
        return self._solver.position(p, q)

    def _target_at(self, t):
        if self._target_c is not None:
            return self._target_c
        value = self._target(t)
        try:
            return as_vector(value, self.robot.m, self._tname)
        except DimensionError:
            raise DimensionError(
                f"{self._tname}(t) must return {self.robot.m} values, got {value!r} at t = {t:g}"
            ) from None

    def __call__(self, t):
        """The :class:`PathPoint` at time ``t``."""
        t = float(t)
        if self._cache_t == t:
            return self._cache
        robot = self.robot
        s, ds, dds = _scalar_triplet(self._s(t), t)
        p, ps, pss = (np.asarray(v, dtype=float) for v in self.path(s))
        v = ps * ds
        a = pss * (ds * ds) + ps * dds
        q_ik = self._continue(s, p, ps)
        dq_ik, ddq_ik, JH = self._solver.rates(q_ik, v, a)
        i1 = self._i1
        q1, dq1, ddq1 = q_ik[i1], dq_ik[i1], ddq_ik[i1]
        q = robot.complete(q1, q_ik)
        # a path off the constraint: completing q1 on psi = 0 moves the tip off p
        dist = float(np.linalg.norm(JH @ (q - q_ik)))
        if dist > _ON_SURFACE_RTOL * self._solver.ell:
            raise OffManifoldError(
                f"the path point at t = {t:g} is off the constraint surface (distance about "
                f"{dist:.3g} at q = {q_ik.tolist()})",
                residual=dist,
            )
        self._last, self._last_s, self._last_p = q, s, p
        L = robot.L(q)
        dq = L.dot(dq1)
        ddq = L.dot(ddq1) + robot.L_dot(q, dq).dot(dq1)
        J = robot.jacobian(q)
        # J = N J_H column by column: N = J[:, free] J_H[:, free]^-1 (J_H[:, free] square)
        free = self._solver.free
        N = np.linalg.solve(JH[:, free].T, J[:, free].T).T
        gnorm = np.sqrt(np.einsum("ij,ij->i", N, N))
        if self._use_force:
            force = self._target_at(t)
            lam = force / gnorm
        else:
            lam = self._target_at(t)
            force = lam * gnorm
        point = PathPoint(
            t=t, q=q, dq=dq, ddq=ddq, lam=lam, f=lam @ J, q1=q[i1], dq1=dq1, ddq1=ddq1,
            s=s, ds=ds, dds=dds, p=p, force=force,
        )  # fmt: skip
        self._cache_t, self._cache = t, point
        return point

    def __repr__(self):
        return (
            f"PathReference(robot={self.robot.name!r}, path={type(self.path).__name__}, "
            f"independent={self.robot.independent})"
        )
