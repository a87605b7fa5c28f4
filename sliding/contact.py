"""A compliant, one-sided contact in place of the rigid constraint ``psi(q) = 0``.

The rigid model of :mod:`sliding.plant` holds the tip on the surface with a multiplier
``lambda`` of any sign.  A real environment only pushes, and it yields: with
:class:`Compliant` the plant is the unconstrained ODE

.. math::

    D(q)\\,\\ddot q + B(q,\\dot q)\\,\\dot q + G(q) = u + J(q)^T \\lambda, \\qquad
    \\lambda_i = \\begin{cases} \\max(0,\\; k_i \\delta_i + d_i \\dot\\delta_i) & \\delta_i > 0
    \\\\ 0 & \\delta_i \\le 0 \\end{cases}, \\qquad \\delta = -\\psi(q),

a linear spring-damper (Kelvin-Voigt) along each constraint normal that can only push.

Sign convention (:mod:`sliding.model`): the generalized contact force is ``J^T lambda``
with ``J = d psi / dq``, so ``lambda > 0`` pushes the robot towards ``psi > 0``; the
environment therefore occupies ``psi < 0`` and the penetration is ``delta = -psi``.  In
the paper's example ``psi = x^2 + y^2 - r^2`` (the tip pressed onto a disc of radius
``r``) and ``lambda_d = 10 > 0`` is a push of the disc on the tip, as in the rigid model.

Units: ``k`` is in units of ``lambda`` per unit of ``psi`` and ``d`` per unit of ``psi'``
(not N/m: ``psi`` is whatever the constraint's expression measures).  With a Cartesian
surface ``phi(x) = 0`` and the normal force ``F_n = |grad phi| lambda``, a penetration of
``delta_x`` m is ``psi = -|grad phi| delta_x``, so the Cartesian stiffness is
``k_x = |grad phi|^2 k`` N/m (``4 r^2 k`` for the paper's circle).  The normal direction
has the effective mass ``m_eff = 1 / (J D^-1 J^T)`` (in the same units), the contact
frequency is ``sqrt(k / m_eff)`` and ``d = 2 zeta sqrt(k m_eff)`` gives the damping ratio
``zeta`` (:meth:`Compliant.critically_damped`).

Loss and re-establishment of contact are events: the integrator holds the contact mode
(pushing or not) fixed within a step, so the right-hand side is smooth, and when the
guard ``h_i = min(delta_i, k_i delta_i + d_i delta_i')`` changes sign it locates the
switch on the step's dense output (Brent's method) and restarts there.  The controllers
run unchanged: they read ``lambda(t_k)`` (a function of the state, no algebraic loop) as
their measured force.  As ``k`` grows the solution tends to the rigid one (the stiff
limit; tests/sliding/test_contact.py measures the order).

The law itself is the pure function :func:`compliant_multiplier` (and its switching
function :func:`compliant_guard`), written for arrays of any shape: the per-sample
simulation and the batched engine (:mod:`sliding.batch`, one stiffness and damping per
sample) evaluate the same formulas.

``simulate(..., contact=Compliant(stiffness=k, damping=d))``, sampled controllers only;
the contact makes the plant stiff (``sqrt(k / m_eff)`` up to 10^4 1/s), so the default
integrator is then ``"LSODA"`` (any ``solve_ivp`` method may be given; ``"Radau"`` and
``"BDF"`` cost 1.5-3 times more on the paper's example).
"""

import math
from dataclasses import dataclass

import numpy as np

from ._numerics import as_positive, solve_small
from .exceptions import ArgumentError, DimensionError
from .model import require_robot

__all__ = ["Compliant", "compliant_multiplier", "compliant_guard"]


def _rows(value, name, allow_zero):
    if isinstance(value, str | bytes):
        raise ArgumentError(f"{name} must be a real number, got {value!r}")
    if np.ndim(value) == 0:
        return as_positive(value, name, allow_zero=allow_zero)
    if np.ndim(value) != 1 or len(value) == 0:
        raise ArgumentError(f"{name} must be a number or a flat sequence, got {value!r}")
    return tuple(as_positive(v, name, allow_zero=allow_zero) for v in value)


@dataclass(frozen=True)
class Compliant:
    """A one-sided spring-damper contact along each constraint normal (see the module notes).

    Parameters
    ----------
    stiffness : float or sequence of float
        ``k`` per constraint (positive; units of ``lambda`` per unit of ``psi``).
    damping : float or sequence of float, optional
        ``d`` per constraint (``>= 0``, default 0; units of ``lambda`` per unit of
        ``psi'``).

    Raises
    ------
    ArgumentError
        A nonpositive stiffness or a negative damping (or not a number).
    DimensionError
        (when simulated) per-constraint sequences whose length is not the robot's ``m``.

    Notes
    -----
    ``lambda = max(0, k delta + d delta')`` while ``delta = -psi > 0``, zero otherwise
    (a surface that pulls is not a surface): ``lambda >= 0`` always.  The damper makes
    the force jump to ``d delta'`` at an impact with approach speed ``delta'``; it drops
    to zero, without sticking, when the tip leaves faster than the spring relaxes.  The
    rigid constraint of :mod:`sliding.plant` is the limit ``k -> infinity`` (with the
    damping ratio held).

    References
    ----------
    K. H. Hunt, F. R. E. Crossley, "Coefficient of restitution interpreted as damping in
    vibroimpact", J. Appl. Mech. 42 (1975) 440-445 (the spring-damper contact and its
    force jump at impact).
    G. Gilardi, I. Sharf, "Literature survey of contact dynamics modelling", Mech. Mach.
    Theory 37 (2002) 1213-1239.

    Examples
    --------
    >>> from sliding.contact import Compliant
    >>> c = Compliant(stiffness=1e4, damping=10.0)
    >>> c.force([-1e-3], [0.0]).tolist(), c.force([1e-3], [0.0]).tolist()
    ([10.0], [0.0])
    >>> c.force([-1e-3], [2.0]).tolist()           # leaving fast: no pull
    [0.0]
    """

    stiffness: object
    damping: object = 0.0

    def __post_init__(self):
        object.__setattr__(self, "stiffness", _rows(self.stiffness, "stiffness", False))
        object.__setattr__(self, "damping", _rows(self.damping, "damping", True))

    def coefficients(self, m):
        """``(k, d)`` as arrays of ``m`` entries.

        Parameters
        ----------
        m : int
            Number of constraints.

        Returns
        -------
        tuple of ndarray

        Raises
        ------
        DimensionError
            A per-constraint sequence of another length.

        Examples
        --------
        >>> from sliding.contact import Compliant
        >>> [v.tolist() for v in Compliant(stiffness=2.0).coefficients(1)]
        [[2.0], [0.0]]
        """
        out = []
        for name in ("stiffness", "damping"):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.ndim == 0:
                arr = np.full(m, float(arr))
            elif arr.shape != (m,):
                raise DimensionError(
                    f"{name} has {arr.size} entries; the robot has {m} constraints"
                )
            out.append(arr)
        return tuple(out)

    def force(self, psi, dpsi):
        """The contact multiplier ``lambda`` for the residual ``psi`` and its rate ``psi'``.

        Parameters
        ----------
        psi, dpsi : sequence of float, (m,)
            ``psi(q)`` and ``psi' = J(q) q'``.

        Returns
        -------
        ndarray, (m,)
            ``max(0, -k psi - d psi')`` where ``psi < 0``, 0 elsewhere.

        Raises
        ------
        DimensionError
            Per-constraint coefficients of another length.

        Examples
        --------
        >>> from sliding.contact import Compliant
        >>> Compliant(stiffness=100.0).force([-0.1], [0.0]).tolist()
        [10.0]
        """
        psi = np.asarray(psi, dtype=float)
        dpsi = np.asarray(dpsi, dtype=float)
        k, d = self.coefficients(psi.size)
        return compliant_multiplier(psi, dpsi, k, d)

    def guard(self, psi, dpsi):
        """The switching function ``h = min(delta, k delta + d delta')``: pushing iff ``h > 0``.

        Parameters
        ----------
        psi, dpsi : sequence of float, (m,)

        Returns
        -------
        ndarray, (m,)

        Raises
        ------
        DimensionError
            Per-constraint coefficients of another length.

        Examples
        --------
        >>> from sliding.contact import Compliant
        >>> Compliant(stiffness=100.0, damping=1.0).guard([-0.1], [20.0]).tolist()
        [-10.0]
        """
        psi = np.asarray(psi, dtype=float)
        dpsi = np.asarray(dpsi, dtype=float)
        k, d = self.coefficients(psi.size)
        return compliant_guard(psi, dpsi, k, d)

    def pressed_configuration(self, robot, q, lam, *, alpha=None, maxiter=20):
        """The configuration near ``q`` pressed into the surface with the force ``lam`` at rest.

        Parameters
        ----------
        robot : ConstrainedRobot
        q : sequence of float
            A configuration on (or near) the surface.
        lam : float or sequence of float
            The contact force ``lambda >= 0`` per constraint.
        alpha : sequence of float, optional
            Parameters of ``D`` (the metric of the correction; default ``robot.nominal``).
        maxiter : int, optional
            Newton steps at most.

        Returns
        -------
        ndarray, (n,)
            ``q - D^-1 J^T mu`` with ``psi = -lam / k`` (Hooke's law at rest, ``delta' =
            0``): the ``D``-weighted smallest move of ``q`` to that penetration (Newton's
            method on ``psi``, to a residual of ``1e-12`` of ``lam / k``).

        Raises
        ------
        ArgumentError
            A negative ``lam`` (a surface does not pull).
        DimensionError
            Coefficients or ``lam`` of another length.

        Examples
        --------
        >>> from sliding import paper
        >>> from sliding.contact import Compliant
        >>> robot = paper.robot()
        >>> c = Compliant(stiffness=1e4)
        >>> q = c.pressed_configuration(robot, robot.operating_point, 10.0)
        >>> round(float(robot.constraint(q)[0]), 12), c.force(robot.constraint(q), [0.0]).tolist()
        (-0.001, [10.0])
        """
        robot = require_robot(robot)
        k, _ = self.coefficients(robot.m)
        lam = np.broadcast_to(np.asarray(lam, dtype=float), (robot.m,))
        if np.any(lam < 0):
            raise ArgumentError(f"lam must be >= 0 (the surface only pushes), got {lam}")
        target = -lam / k
        q = robot._q(q).copy()
        scale = float(np.max(np.abs(target))) or 1.0
        for _ in range(int(maxiter)):
            r = robot.constraint(q) - target
            if np.max(np.abs(r)) <= 1e-12 * scale:
                break
            D, J = robot.inertia(q, alpha), robot.jacobian(q)
            X = solve_small(D, J.T)
            q = q - X @ solve_small(J @ X, r)
        return q

    @classmethod
    def critically_damped(cls, robot, stiffness, *, q=None, alpha=None, ratio=1.0):
        """The contact with damping ratio ``ratio`` along each normal at the configuration ``q``.

        Parameters
        ----------
        robot : ConstrainedRobot
            Gives ``D(q)`` and ``J(q)``.
        stiffness : float or sequence of float
            ``k`` per constraint (positive).
        q : sequence of float, optional
            Configuration (default the robot's operating point).
        alpha : sequence of float, optional
            Parameters of ``D`` (default ``robot.nominal``).
        ratio : float, optional
            Damping ratio ``zeta`` (positive, default 1: critical damping).

        Returns
        -------
        Compliant
            ``d_i = 2 zeta sqrt(k_i m_i)`` with ``m_i = 1 / (J D^-1 J^T)_ii``.

        Raises
        ------
        ArgumentError
            Not a robot, no ``q`` and no operating point, bad ``stiffness`` or ``ratio``.
        DimensionError, NonFiniteError
            ``q`` or ``alpha`` of the wrong length or not finite.

        References
        ----------
        Gilardi and Sharf, Mech. Mach. Theory 37 (2002) 1213-1239 (spring-damper contact
        and its damping ratio).

        Examples
        --------
        >>> from sliding import paper
        >>> from sliding.contact import Compliant
        >>> c = Compliant.critically_damped(paper.robot(), 1e5)
        >>> round(c.damping, 3)
        179.287
        """
        robot = require_robot(robot)
        ratio = as_positive(ratio, "ratio")
        q = robot.operating_point if q is None else q
        if q is None:
            raise ArgumentError("give q (the robot has no operating point)")
        q = robot._q(q)
        D = robot.inertia(q, alpha)
        J = robot.jacobian(q)
        k = np.asarray(cls(stiffness).coefficients(robot.m)[0])
        inv_m = np.diag(J @ solve_small(D, J.T))
        d = [
            2.0 * ratio * math.sqrt(ki / im)
            for ki, im in zip(k.tolist(), inv_m.tolist(), strict=True)
        ]
        stiff = stiffness if np.ndim(stiffness) == 0 else tuple(k.tolist())
        return cls(
            stiffness=stiff, damping=d[0] if np.ndim(stiffness) == 0 and robot.m == 1 else tuple(d)
        )


def compliant_multiplier(psi, dpsi, stiffness, damping):
    """The one-sided spring-damper law ``lambda = max(0, -k psi - d psi')`` for ``psi < 0``.

    Parameters
    ----------
    psi, dpsi : array_like
        Constraint residual ``psi(q)`` and its rate ``psi' = J(q) q'`` (any shape).
    stiffness, damping : array_like
        ``k > 0`` and ``d >= 0``, broadcastable to ``psi`` (one value per constraint, per
        sample, or shared).

    Returns
    -------
    ndarray
        ``lambda``, the broadcast shape: ``max(0, k delta + d delta')`` where the
        penetration ``delta = -psi`` is positive, 0 elsewhere (never negative).

    Raises
    ------
    ValueError
        Arguments whose shapes do not broadcast (numpy's error; no other validation).

    Notes
    -----
    The formula of :class:`Compliant` (module notes), shared by
    :meth:`Compliant.force` and the batched engine of :mod:`sliding.batch`; no validation
    (the callers validate ``k`` and ``d`` once).

    References
    ----------
    K. H. Hunt, F. R. E. Crossley, J. Appl. Mech. 42 (1975) 440-445.

    Examples
    --------
    >>> import numpy as np
    >>> from sliding.contact import compliant_multiplier
    >>> compliant_multiplier(np.array([-1e-3, -1e-3, 1e-3]), 0.0, 1e4, 0.0).tolist()
    [10.0, 10.0, 0.0]
    """
    psi = np.asarray(psi, dtype=float)
    return np.where(psi < 0.0, np.maximum(0.0, -stiffness * psi - damping * dpsi), 0.0)


def compliant_guard(psi, dpsi, stiffness, damping):
    """The switching function ``h = min(delta, k delta + d delta')``: pushing iff ``h > 0``.

    Parameters
    ----------
    psi, dpsi, stiffness, damping : array_like
        As :func:`compliant_multiplier`.

    Returns
    -------
    ndarray
        ``h`` (the broadcast shape); :func:`compliant_multiplier` is positive exactly
        where ``h > 0``, and ``h`` is continuous in the state, so its sign changes are the
        losses and re-establishments of contact.

    Raises
    ------
    ValueError
        Arguments whose shapes do not broadcast (numpy's error; no other validation).

    References
    ----------
    The switching function of the contact's events in the per-sample integrator
    (:mod:`sliding.contact`, module notes); Gilardi and Sharf, Mech. Mach. Theory 37
    (2002) 1213-1239.

    Examples
    --------
    >>> from sliding.contact import compliant_guard
    >>> compliant_guard(-0.1, 20.0, 100.0, 1.0).tolist()     # leaving faster than k/d
    -10.0
    """
    psi = np.asarray(psi, dtype=float)
    return np.minimum(-psi, -stiffness * psi - damping * dpsi)
