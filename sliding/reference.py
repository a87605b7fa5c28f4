"""Desired motion on the constraint manifold and desired multipliers.

A :class:`Reference` turns a desired motion of the independent coordinates
``q1_d(t)`` (with its first two derivatives) and a desired multiplier ``lambda_d(t)`` into
a consistent joint-space reference: ``q_d`` on the manifold (``q2_d = sigma(q1_d)`` solved
by Newton's method), ``q_d' = L q1_d'``, ``q_d'' = L q1_d'' + L' q1_d'``, and
``f_d = J(q_d)^T lambda_d`` (the paper requires ``psi(q_d) = 0`` and ``f_d = J^T lambda_d``).
"""

import math
from dataclasses import dataclass

import numpy as np

from ._kernels import check_J2_rows, reference_kernels
from ._numerics import as_vector, solve_small
from .exceptions import ArgumentError, DimensionError, NonFiniteError, OffManifoldError
from .model import require_robot

__all__ = ["Reference", "ReferencePoint", "check_reference"]


@dataclass(frozen=True, eq=False)
class ReferencePoint:
    """The reference at one instant.

    Attributes
    ----------
    t : float
    q, dq, ddq : ndarray, (n,)
        Desired joint positions, velocities, accelerations (on the manifold).
    lam : ndarray, (m,)
        Desired multiplier ``lambda_d``.
    f : ndarray, (n,)
        Desired joint-space constraint force ``J(q_d)^T lambda_d``.
    q1, dq1, ddq1 : ndarray, (n - m,)
        The independent coordinates of ``q, dq, ddq``.
    """

    t: float
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    lam: np.ndarray
    f: np.ndarray
    q1: np.ndarray
    dq1: np.ndarray
    ddq1: np.ndarray

    def __repr__(self):
        return (
            f"ReferencePoint(t={self.t:g}, q={np.round(self.q, 6).tolist()}, "
            f"lam={np.round(self.lam, 6).tolist()})"
        )


class Reference:
    """Consistent reference ``(q_d, q_d', q_d'', lambda_d)`` for a constrained robot.

    Parameters
    ----------
    robot : ConstrainedRobot
    motion : callable
        ``motion(t) -> (q1_d, q1_d', q1_d'')``, each of length ``n - m`` (the independent
        coordinates of ``robot``).
    lam : float, sequence or callable
        Desired multiplier ``lambda_d`` (constant, or ``lam(t)``), length ``m``.
    guess : sequence of float, optional
        Starting point of the Newton solve for ``q2_d`` (default: the robot's operating
        point); later calls start from the previous solution.

    Raises
    ------
    ArgumentError
        ``robot`` is not a :class:`~sliding.model.ConstrainedRobot`, ``motion`` is not
        callable, or no ``guess`` for a robot without operating point.
    DimensionError, NonFiniteError
        ``lam`` or ``guess`` of the wrong length, or with NaN or Inf.  When called: a
        ``motion(t)`` or ``lam(t)`` of the wrong shape.
    OffManifoldError, SingularPartitionError
        When called: no point of the manifold with these independent coordinates near
        the previous one (Newton's method fails), or ``J2`` singular on the way.

    Notes
    -----
    On the manifold ``psi(q) = 0`` the dependent coordinates are a function ``q2 =
    sigma(q1)`` (implicit function theorem, ``J2`` invertible), and ``q' = L q1'`` with
    ``L = P [I; -J2^-1 J1]`` (Property 5: ``J L = 0``), so ``q'' = L q1'' + L' q1'``.
    ``sigma`` is never formed: ``q2_d`` is solved from ``psi(q1_d, q2) = 0`` by Newton's
    method on ``J2`` (quadratic convergence from the previous instant's solution).

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    (10)-(11) and Section IV (the requirements ``psi(q_d) = 0`` and ``f_d = J^T
    lambda_d``).
    N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
    robots", IEEE Trans. Autom. Control 33 (1988) 419-426 (the reduced coordinates).
    J. E. Dennis, R. B. Schnabel, *Numerical Methods for Unconstrained Optimization and
    Nonlinear Equations*, Prentice-Hall, 1983 (Newton's method).

    Examples
    --------
    >>> import math
    >>> from sliding.models import two_link_on_circle
    >>> from sliding.reference import Reference
    >>> robot = two_link_on_circle()
    >>> ref = Reference(robot, lambda t: ([0.1 * t], [0.1], [0.0]), lam=10.0)
    >>> p = ref(1.0)
    >>> round(float(p.q[0]), 12), round(math.degrees(p.q[1]), 9), p.lam.tolist()
    (0.1, 80.0, [10.0])
    """

    def __init__(self, robot, motion, *, lam, guess=None):
        require_robot(robot)
        if not callable(motion):
            raise ArgumentError("motion must be a callable t -> (q1_d, q1_d', q1_d'')")
        self.robot = robot
        self.motion = motion
        k, m = robot.n - robot.m, robot.m
        self._k = k
        if callable(lam):
            self._lam = lam
            self._lam_const = None
        else:
            lam_c = as_vector(lam, m, "lam")
            self._lam = None
            lam_c.setflags(write=False)  # shared by every ReferencePoint
            self._lam_const = lam_c  # validated once here, not at every call
        if guess is None:
            if robot.operating_point is None:
                raise ArgumentError("Reference needs a guess (the robot has no operating point)")
            guess = robot.operating_point
        self._last = as_vector(guess, robot.n, "guess").tolist()
        self._lam_list = None if self._lam_const is None else self._lam_const.tolist()
        self._cache_t = self._cache = None
        self._lists_t = self._lists_val = None
        self._kernels = reference_kernels(robot)

    def _motion_at(self, t):
        """``motion(t)`` as a validated ``(3, n - m)`` float array (rows ``q1, q1', q1''``)."""
        k = self._k
        out = self.motion(t)
        try:  # the usual case, three sequences of length k: one conversion
            arr = np.array(out, dtype=float)
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.shape != (3, k):  # anything else reshapable to length k each
            try:
                q1, dq1, ddq1 = out
                arr = np.array([np.asarray(v, dtype=float).reshape(k) for v in (q1, dq1, ddq1)])
            except (TypeError, ValueError):
                raise DimensionError(
                    f"motion(t) must return (q1_d, q1_d', q1_d''), each of length n - m = {k}; "
                    f"got {out!r} at t = {t:g}"
                ) from None
        # one NaN or Inf makes the sum non-finite (a Python sum: cheaper than arr.sum())
        if not math.isfinite(sum(arr.ravel().tolist())):
            raise NonFiniteError(f"motion(t) contains NaN or Inf at t = {t:g}")
        return arr

    def _motion_lists(self, t):
        """``(q1_d, q1_d', q1_d'')`` as three validated lists of floats."""
        k = self._k
        out = self.motion(t)
        try:  # the usual case, three sequences of k numbers: converted entry by entry
            a, b, c = out
            q1, dq1, ddq1 = [*map(float, a)], [*map(float, b)], [*map(float, c)]
        except (TypeError, ValueError):
            q1 = None
        if q1 is None or len(q1) != k or len(dq1) != k or len(ddq1) != k:
            q1, dq1, ddq1 = self._motion_at(t).tolist()  # scalars, columns; or the error
        # one NaN or Inf makes the sum non-finite
        elif not math.isfinite(sum(q1) + sum(dq1) + sum(ddq1)):
            raise NonFiniteError(f"motion(t) contains NaN or Inf at t = {t:g}")
        return q1, dq1, ddq1

    def _newton(self, q, tol=1e-13, maxiter=50):
        """``q`` on the manifold from ``q`` (its dependent entries solved): the algorithm of
        :meth:`~sliding.model.ConstrainedRobot.complete` on lists."""
        robot = self.robot
        n, m = robot.n, robot.m
        psiJ, cl, i2 = self._kernels[0], robot._cl, robot._i2l
        res = math.inf
        for _ in range(maxiter):
            flat = psiJ(q, cl)
            scale = 1.0 + max(map(abs, q))
            if m == 1:  # one constraint: scalars, no row lists
                res = abs(flat[0])
                if res <= tol * scale:
                    return q
                Jr = [flat[1:]]
                check_J2_rows(robot, Jr)
                d = flat[0] / Jr[0][i2[0]]
                q[i2[0]] -= d
                if abs(d) <= tol * scale:
                    return q
                continue
            psi = flat[:m]
            Jr = [flat[m + i * n : m + (i + 1) * n] for i in range(m)]
            res = max(map(abs, psi))
            if res <= tol * scale:
                return q
            check_J2_rows(robot, Jr)
            J2 = np.array([[row[j] for j in i2] for row in Jr])
            step = solve_small(J2, np.array(psi)).tolist()
            for j, d in zip(i2, step, strict=True):
                q[j] -= d
            if max(map(abs, step)) <= tol * scale:
                return q
        raise OffManifoldError(
            f"no point of the manifold found near {q} (|psi| = {res:.3g})", residual=res
        )

    def _lists(self, t):
        """``(q, dq, ddq, lam, f, q1, dq1, ddq1)`` at ``t`` as lists of floats.

        The lean evaluation behind :meth:`__call__` (and what the sliding-mode law reads):
        on these small vectors Python floats cost less than numpy's per-call overhead.
        """
        if self._lists_t == t:
            return self._lists_val
        robot = self.robot
        n, m = robot.n, robot.m
        q1, dq1, ddq1 = self._motion_lists(t)
        if self._lam_const is not None:
            lam = self._lam_list
        else:
            try:
                lam = np.asarray(self._lam(t), dtype=float).reshape(m).tolist()
            except (TypeError, ValueError):
                raise DimensionError(
                    f"lam(t) must return {m} multipliers, got {self._lam(t)!r} at t = {t:g}"
                ) from None
        prev = self._lists_val
        if (
            prev is not None
            and prev[5] == q1
            and prev[6] == dq1
            and prev[7] == ddq1
            and prev[3] == lam
        ):  # a held set point: the same point (Newton would start at its solution)
            self._lists_t = t
            return prev
        q = self._last[:]
        for i, v in zip(robot._i1l, q1, strict=True):
            q[i] = v
        q = self._newton(q)
        self._last = q
        flat = self._kernels[1](q, dq1, ddq1, lam, robot._cl)
        o = m * n
        check_J2_rows(robot, [flat[i * n : (i + 1) * n] for i in range(m)])
        dq, ddq, f = flat[o : o + n], flat[o + n : o + 2 * n], flat[o + 2 * n :]
        val = (q, dq, ddq, lam, f, q1, dq1, ddq1)
        self._lists_t, self._lists_val = t, val
        return val

    def __call__(self, t):
        """The :class:`ReferencePoint` at time ``t``."""
        t = float(t)
        if self._cache_t == t:
            return self._cache
        q, dq, ddq, lam, f, q1, dq1, ddq1 = self._lists(t)
        arr = np.array
        lam_a = self._lam_const if self._lam_const is not None else arr(lam)
        point = ReferencePoint(
            t=t, q=arr(q), dq=arr(dq), ddq=arr(ddq), lam=lam_a, f=arr(f), q1=arr(q1),
            dq1=arr(dq1), ddq1=arr(ddq1),
        )  # fmt: skip
        self._cache_t, self._cache = t, point
        return point

    def __repr__(self):
        return f"Reference(robot={self.robot.name!r})"


def check_reference(robot, reference):
    """Check that ``reference`` can drive a controller built on ``robot``.

    Every controller of :mod:`sliding` reads the reference in the coordinates of its own
    robot: ``q1_d`` are the independent coordinates of the *reference's* robot, ``e_m =
    q1 - q1_d`` those of the *controller's*.  The two must be the same robot or robots of
    the same size and the same partition of the coordinates; a
    :class:`~sliding.task_space.PathReference` may carry a re-partitioned copy
    ``reference.robot`` (its automatic choice of the independent coordinates), and a
    controller built on the original robot would then compute wrong torques silently.

    Parameters
    ----------
    robot : ConstrainedRobot
        The controller's model.
    reference : Reference
        Or any callable ``t -> ReferencePoint`` with a ``robot`` attribute.

    Returns
    -------
    None

    Raises
    ------
    ArgumentError
        ``robot`` is not a :class:`~sliding.model.ConstrainedRobot`, ``reference`` has no
        ``robot`` or is not callable, or the two robots have other independent coordinates
        (the message says to build the controller with ``reference.robot``).
    DimensionError
        The two robots have other numbers of joints or constraints.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    (10)-(11): the partition ``q = (q1, q2)`` that defines ``q1`` and ``L``.

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.reference import check_reference
    >>> robot = paper.robot()
    >>> check_reference(robot, paper.reference(robot)) is None
    True
    """
    require_robot(robot)
    other = getattr(reference, "robot", None)
    if not callable(reference) or other is None:
        raise ArgumentError(
            "reference must be a Reference (or a callable t -> ReferencePoint with a robot "
            f"attribute), got {type(reference).__name__}"
        )
    if other is robot:
        return
    if other.n != robot.n or other.m != robot.m:
        raise DimensionError(
            f"reference and controller belong to robots of other sizes (reference: n = "
            f"{other.n}, m = {other.m}; controller: n = {robot.n}, m = {robot.m})"
        )
    if tuple(other.independent) != tuple(robot.independent):
        raise ArgumentError(
            f"the reference's robot has the independent coordinates {tuple(other.independent)}"
            f", the controller's robot {tuple(robot.independent)}: build the controller with "
            "reference.robot (the robot with the reference's partition)"
        )
