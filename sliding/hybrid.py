"""The classical hybrid baseline: computed torque on the manifold plus a force PI through J^T.

The law (McClamroch and Wang, 1988)
-----------------------------------
On the constraint manifold ``q = q(q1)``, ``q' = L q1'``, ``q'' = L q1'' + L' q1'``, the
robot obeys ``D (L q1'' + L' q1') + B q' + G = u + J^T lambda`` (the reduced model (14)).
With the controller's model ``hat alpha`` (``hat D``, ``hat h = hat B q' + hat G``) the
torque

.. math::

    u = \\hat D(q)\\,\\big(L a + \\dot L \\dot q_1\\big) + \\hat h(q, \\dot q) - J(q)^T \\lambda_c,
    \\qquad a = \\ddot q_{1d} - K_v \\dot e - K_p e, \\quad e = q_1 - q_{1d},

    \\lambda_c = \\lambda_d + k_{p,f} (\\lambda_d - \\lambda) + k_{i,f} \\xi, \\qquad
    \\dot\\xi = \\lambda_d - \\lambda,

is computed torque for the motion and a PI loop on the contact force.  With the exact model
the plant's equation becomes ``D L (q1'' - a) = J^T (lambda - lambda_c)``;
premultiplied by ``L^T`` (``L^T J^T = 0``) it gives ``L^T D L (q1'' - a) = 0``, so

.. math::

    \\ddot e + K_v \\dot e + K_p e = 0 \\quad\\text{and then}\\quad \\lambda = \\lambda_c

(``J`` has full row rank): the motion error obeys the designed linear dynamics, whatever
the force loop does, and the force error ``e_f = lambda - lambda_d`` obeys
``(1 + k_pf) e_f = k_if xi``, i.e. ``e_f' = -k_if / (1 + k_pf) e_f``: the force pole is
``p_f = -k_if / (1 + k_pf)``.  Here ``Kp``, ``Kv`` are diagonal, each independent
coordinate with its pair of motion poles (``s^2 + Kv_i s + Kp_i`` with roots
``p_{2i}, p_{2i+1}``), and ``k_if = -p_f (1 + k_pf)``.

With parameter errors the motion equation keeps a residual
``L^T D L (q1'' - a) = L^T (tilde D (L a + L' q1') + tilde h)``, bounded along a bounded
reference: the error stays bounded (uniformly ultimately bounded for gains large against
the model error), it does not vanish.  The force loop keeps its integral action, so a
constant force error is removed at rest.

Sampling.  ``lambda`` is fixed algebraically by the torque: with the force read at
``t_k^-`` (the torque of the previous sample acts) the force loop is the iteration
``e_{k+1} = -k_pf e_k + k_if xi_k``, ``xi_{k+1} = xi_k - Ts e_k``, whose characteristic
polynomial ``z^2 - (1 - k_pf) z + (k_if Ts - k_pf)`` must have its roots inside the unit
circle: the proportional force gain alone must satisfy ``|k_pf| < 1``
(:func:`force_pi_sampled_poles`).

References
----------
N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained robots",
IEEE Trans. Autom. Control 33 (1988) 419-426.
J. K. Mills, A. A. Goldenberg, "Force and position control of manipulators during
constrained motion tasks", IEEE Trans. Robot. Autom. 5 (1989) 30-46.
B. Siciliano, L. Sciavicco, L. Villani, G. Oriolo, *Robotics: Modelling, Planning and
Control*, Springer, 2009, Sec. 8.5 (inverse dynamics control) and Sec. 9.4-9.5
(constrained motion, hybrid force/motion control).
"""

import numpy as np

from ._numerics import as_real, as_vector
from .controller import _LastEvaluation
from .exceptions import ArgumentError, DimensionError
from .reference import check_reference

__all__ = [
    "ComputedTorqueForcePI",
    "motion_gains_from_poles",
    "force_pi_sampled_poles",
]


def motion_gains_from_poles(motion_poles, k):
    """Diagonal gains ``(Kp, Kv)`` of ``e'' + Kv e' + Kp e = 0`` from ``2k`` motion poles.

    Parameters
    ----------
    motion_poles : sequence of complex
        ``2k`` poles, taken in consecutive pairs (one pair per independent coordinate);
        each pair real or complex conjugate, in the open left half plane.
    k : int
        Number of independent coordinates.

    Returns
    -------
    Kp, Kv : ndarray, (k, k)
        ``Kp_i = p_{2i} p_{2i+1}``, ``Kv_i = -(p_{2i} + p_{2i+1})``.

    Raises
    ------
    ArgumentError
        Not ``2k`` poles; a pair that is not self-conjugate or not stable.

    References
    ----------
    B. Siciliano et al., *Robotics: Modelling, Planning and Control*, Springer, 2009,
    Sec. 8.5.2 (the error dynamics of inverse dynamics control).

    Examples
    --------
    >>> from sliding import motion_gains_from_poles
    >>> Kp, Kv = motion_gains_from_poles([-30, -60], 1)
    >>> Kp.tolist(), Kv.tolist()
    ([[1800.0]], [[90.0]])
    """
    try:
        p = np.atleast_1d(np.asarray(motion_poles, dtype=complex)).ravel()
    except (TypeError, ValueError):
        raise ArgumentError(f"motion_poles must be numbers, got {motion_poles!r}") from None
    if p.size != 2 * k:
        raise ArgumentError(f"{2 * k} motion poles needed (two per coordinate), got {p.size}")
    if not np.all(np.isfinite(p)):
        raise ArgumentError("motion_poles contain NaN or Inf")
    kp, kv = np.empty(k), np.empty(k)
    for i in range(k):
        a, b = p[2 * i], p[2 * i + 1]
        s, prod = a + b, a * b
        scale = abs(a) + abs(b)
        if abs(s.imag) > 1e-12 * scale or abs(prod.imag) > 1e-12 * scale**2:
            raise ArgumentError(f"the motion pole pair {a}, {b} is not self-conjugate")
        if a.real >= 0 or b.real >= 0:
            raise ArgumentError(f"the motion poles must be stable, got {a}, {b}")
        kp[i], kv[i] = prod.real, -s.real
    return np.diag(kp), np.diag(kv)


def force_pi_sampled_poles(kp_f, ki_f, sample_time):
    """Roots of the sampled force loop ``z^2 - (1 - k_pf) z + (k_if Ts - k_pf)``.

    Parameters
    ----------
    kp_f, ki_f : float
        Proportional and integral force gains of :class:`ComputedTorqueForcePI`.
    sample_time : float
        The sample time ``Ts`` (s, positive); the force is read at ``t_k^-``.

    Returns
    -------
    ndarray of complex, (2,)
        The two ``z``-plane poles (exact model, rigid contact).

    Raises
    ------
    ArgumentError
        ``sample_time`` not positive; gains not real.

    Notes
    -----
    With the exact model the multiplier over ``[t_k, t_{k+1})`` equals ``lambda_c,k``, so
    ``e_{k+1} = -k_pf e_k + k_if xi_k`` and ``xi_{k+1} = xi_k - Ts e_k`` (forward Euler of
    the integral, as the simulator integrates controller states).  As ``Ts -> 0`` one root
    tends to ``1 - Ts k_if / (1 + k_pf)`` (the continuous force pole) and the other to
    ``-k_pf``: the one-sample algebraic loop (Franklin, Powell and Workman 1998, the
    stability of a sampled loop: roots inside the unit circle).

    References
    ----------
    G. F. Franklin, J. D. Powell, M. L. Workman, *Digital Control of Dynamic Systems*,
    3rd ed., Addison-Wesley, 1998.

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import force_pi_sampled_poles
    >>> z = force_pi_sampled_poles(0.5, 75.0, 1e-3)
    >>> bool(np.all(np.abs(z) < 1)), round(float(max(z.real)), 4)
    (True, 0.9482)
    """
    kp = as_real(kp_f, "kp_f")
    ki = as_real(ki_f, "ki_f")
    Ts = as_real(sample_time, "sample_time")
    if not Ts > 0:
        raise ArgumentError(f"sample_time must be positive, got {sample_time!r}")
    return np.roots([1.0, -(1.0 - kp), ki * Ts - kp]).astype(complex)


class ComputedTorqueForcePI(_LastEvaluation):
    """Computed torque on the constraint manifold with a force PI through ``J^T``.

    Parameters
    ----------
    robot : ConstrainedRobot
        The controller's model (kinematics, partition).
    reference : Reference
        Desired motion and multipliers.
    motion_poles : sequence of complex, optional
        ``2 (n - m)`` poles of the motion error dynamics, paired per coordinate (default
        ``(-30, -60)``, the PD's motion poles of the study).
    force_pole : float, optional
        Continuous-time pole of the force error, ``-k_if / (1 + k_pf)`` (default -50, the
        PD's force pole).
    kp_f : float, optional
        Proportional force gain (default 0.5; ``|kp_f| < 1`` for the sampled loop).
    alpha_hat : sequence of float, optional
        The model of the computed torque (default ``robot.nominal``).  Computed torque
        needs a model: all zeros is refused.
    lam0_measured : sequence of float, optional
        The first force reading the simulation passes (default ``lambda_d(0)``); exposed
        as the attribute ``lam0_measured`` for :func:`sliding.plant.simulate`.

    Raises
    ------
    ArgumentError
        Bad poles (see :func:`motion_gains_from_poles`), ``force_pole >= 0``,
        ``|kp_f| >= 1``, a zero model, ``robot`` not a robot.
    DimensionError, NonFiniteError
        ``alpha_hat`` or ``lam0_measured`` of the wrong length, or with NaN or Inf.

    Notes
    -----
    The law and its error dynamics are in the module notes.  The state is
    ``xi = int (lambda_d - lambda) dt`` (``xi(0) = 0``); the output reads the current force
    (``feedthrough = {"force"}``).

    References
    ----------
    N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
    robots", IEEE Trans. Autom. Control 33 (1988) 419-426.

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper, ComputedTorqueForcePI
    >>> robot = paper.robot()
    >>> ctrl = ComputedTorqueForcePI(robot, paper.reference(robot))
    >>> z0 = ctrl.initial_state(0.0, robot.operating_point, np.zeros(2))
    >>> ctrl.output(0.0, robot.operating_point, np.zeros(2), [10.0], z0).shape, ctrl.ki_f
    ((2,), 75.0)
    """

    def __init__(
        self,
        robot,
        reference,
        *,
        motion_poles=(-30.0, -60.0),
        force_pole=-50.0,
        kp_f=0.5,
        alpha_hat=None,
        lam0_measured=None,
    ):
        if not hasattr(robot, "independent") or not hasattr(robot, "_k_plant"):
            raise ArgumentError(f"robot must be a ConstrainedRobot, got {type(robot).__name__}")
        if getattr(reference, "robot", None) is None or reference.robot.n != robot.n:
            raise DimensionError("reference must be a Reference of a robot of this size")
        n, m = robot.n, robot.m
        k = n - m
        check_reference(robot, reference)
        self.robot, self.reference = robot, reference
        self.Kp, self.Kv = motion_gains_from_poles(motion_poles, k)
        self.motion_poles = np.asarray(motion_poles, dtype=complex).ravel()
        pf = as_real(force_pole, "force_pole")
        if not pf < 0:
            raise ArgumentError(f"force_pole must be negative, got {force_pole!r}")
        kp = as_real(kp_f, "kp_f")
        if not abs(kp) < 1:
            # the sampled force loop z^2 - (1 - kp) z + (ki Ts - kp) has a root near -kp for
            # small Ts (force_pi_sampled_poles): |kp_f| >= 1 is unstable at any sample rate
            raise ArgumentError(
                f"kp_f must satisfy |kp_f| < 1 (the sampled force loop has a root near -kp_f), "
                f"got {kp_f!r}"
            )
        self.force_pole, self.kp_f, self.ki_f = pf, kp, -pf * (1.0 + kp)
        self.alpha_hat = robot._alpha(alpha_hat)
        if not np.any(self.alpha_hat):
            raise ArgumentError(
                "computed torque needs a model: alpha_hat is all zeros (in the bounds-only tier "
                "use the centre of the bound box, sliding.tier_alpha)"
            )
        self._ph = self.alpha_hat.tolist()
        lam_d0 = np.asarray(reference(0.0).lam, dtype=float)
        self.lam0_measured = (
            lam_d0 if lam0_measured is None else as_vector(lam0_measured, m, "lam0_measured")
        )
        self._i1 = robot._i1
        self.n_states = m
        self.feedthrough = frozenset({"force"})

    def initial_state(self, t0, q0, dq0):
        """``xi(0) = 0``."""
        return np.zeros(self.robot.m)

    def _compute(self, t, q, dq, lam, z):
        ref = self.reference(t)
        i1 = self._i1
        dq1 = dq[i1]
        e, de = q[i1] - ref.q1, dq1 - ref.dq1
        a = ref.ddq1 - self.Kv @ de - self.Kp @ e
        D, h, J, _, _ = self.robot._k_plant(q, dq, self._ph)
        _, L, Ld = self.robot._k_L_Ldot(q, dq)
        ef = np.asarray(lam, dtype=float) - ref.lam
        lam_c = ref.lam - self.kp_f * ef + self.ki_f * z
        u = D @ (L @ a + Ld @ dq1) + h - J.T @ lam_c
        return u, -ef, {"e_m": e, "e_f": np.array(z, dtype=float)}

    def closed_loop_poles(self, sample_time=None):
        """Poles of the error dynamics with the exact model: the motion poles and the force
        pole (continuous, ``sample_time=None``) or the sampled force loop's two poles mapped
        to ``s = ln(z) / Ts`` (a negative real ``z``, the one-sample loop, maps to a complex
        ``s`` with imaginary part ``pi / Ts``)."""
        if sample_time is None:
            force = np.array([self.force_pole], dtype=complex)
        else:
            z = force_pi_sampled_poles(self.kp_f, self.ki_f, sample_time)
            force = np.log(z.astype(complex)) / float(sample_time)
        force = np.tile(force, self.robot.m)
        return np.concatenate((self.motion_poles, force))

    def __repr__(self):
        return (
            f"ComputedTorqueForcePI(motion_poles={self.motion_poles.real.tolist()}, "
            f"force_pole={self.force_pole:g}, kp_f={self.kp_f:g}, ki_f={self.ki_f:g})"
        )
