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

from ._numerics import as_vector
from .exceptions import ArgumentError, DimensionError, NonFiniteError
from .model import require_robot

__all__ = ["Reference", "ReferencePoint"]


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
        self._last = as_vector(guess, robot.n, "guess").copy()
        self._cache_t = None
        self._cache = None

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

    def __call__(self, t):
        """The :class:`ReferencePoint` at time ``t``."""
        t = float(t)
        if self._cache_t == t:
            return self._cache
        robot = self.robot
        arr = self._motion_at(t)
        q1, dq1, ddq1 = arr[0], arr[1], arr[2]
        q = self._last.copy()
        q[robot._i1] = q1
        q, J = robot._newton_dependent(q, return_jacobian=True)
        self._last = q
        _, L, Ld = robot._k_L_Ldot_on(q, dq1)
        # ndarray.dot rather than @: half the dispatch cost on these tiny operands
        dq = L.dot(dq1)
        ddq = L.dot(ddq1) + Ld.dot(dq1)
        if self._lam_const is not None:
            lam = self._lam_const
        else:
            try:
                lam = np.asarray(self._lam(t), dtype=float).reshape(robot.m)
            except (TypeError, ValueError):
                raise DimensionError(
                    f"lam(t) must return {robot.m} multipliers, got {self._lam(t)!r} at t = {t:g}"
                ) from None
        f = lam.dot(J)  # J^T lambda_d
        # q1 is the motion's q1_d itself: Newton's method changes only the dependent entries
        point = ReferencePoint(t=t, q=q, dq=dq, ddq=ddq, lam=lam, f=f, q1=q1, dq1=dq1, ddq1=ddq1)
        self._cache_t, self._cache = t, point
        return point

    def __repr__(self):
        return f"Reference(robot={self.robot.name!r})"
