"""LQR and sampled LQG force/motion control on the reduced (index-1) descriptor model.

The model and the weights (:func:`design_lqr`)
-----------------------------------------------
The reduced linearization (:func:`sliding.linearize`, ``form="reduced"``), state
``x = (dq1, dq1', dlambda)``, is index 1: the multiplier is fixed by the torques through
the algebraic rows.  :func:`descriptor.lqr` minimizes

.. math::

    J = \\int_0^\\infty x^T Q x + u^T R u \\; dt

over the feedbacks ``u = -K x`` whose closed loop ``(E, A - B K)`` is regular, impulse-free
and stable; it has ``rank E = 2k`` finite poles.  The weights follow Bryson's rule, as in
notebook 06: ``Q = diag(1/dq^2 I_k, 1/dv^2 I_k, 1/dlambda^2 I_m)`` (a zero for a scale
given as ``None``), ``R = I / du^2``, with the defaults ``dq = 1 mrad``, ``dv = None``,
``dlambda = 0.1`` and ``du = 2 N m`` (motion poles near the PD's -30).  For index 1 the
gain :func:`descriptor.lqr` returns vanishes on ``ker E``, the multiplier direction:
``K = [K_q, K_v, 0]``; the force weight acts through the algebraic rows (a cross term),
and the law needs no force measurement.

Realization (:class:`LQRController`): ``u = u_ff - K x`` with
``x = (q1 - q1_d, q1' - q1_d', lambda_m - lambda_d)`` and the nominal inverse-dynamics
feedforward ``u_ff`` of :class:`sliding.PDController` (selectable).

Output feedback, sampled (:func:`design_lqg`)
---------------------------------------------
No velocity sensor: ``q1`` and ``lambda`` are measured.  Eliminating the multiplier from
the reduced model (``[D0 L0, -J0^T] [v'; lambda] = A_q q1 + A_v v + u``) gives the
state-space model of the dynamic states ``x_d = (dq1, dq1')``,
``x_d' = A_r x_d + B_r u``, ``lambda = C_l x_d + D_l u``.  The controller is designed
directly in discrete time at the sample time ``Ts`` (an explicit discrete design rather than
a discretized continuous controller):

* zero-order hold: ``x_{k+1} = Phi x_k + Gamma u_k`` (:func:`descriptor.sample_system`);
* regulator: :func:`descriptor.dlqr` with the Bryson weights of :func:`design_lqr`
  integrated over a sample (rectangle rule): ``Ts (x^T Q_x x + lambda^T Q_l lambda + u^T R
  u)`` with ``lambda = C_l x + D_l u``, i.e. ``Q_d = Ts (Q_x + C_l^T Q_l C_l)``,
  ``N_d = Ts C_l^T Q_l D_l``, ``R_d = Ts (R + D_l^T Q_l D_l)``;
* estimator: the force reading at ``t_k`` is ``lambda(t_k^-) = C_l x_k + D_l u_{k-1}``
  (the previous torque still acts, as in :func:`sliding.plant.simulate`), so
  ``y_k = C x_k + D u_{k-1}`` with ``C = [[I_k, 0], C_l]``; the known ``D u_{k-1}`` is
  subtracted and the Kalman gain comes from :func:`descriptor.dlqe` (process noise at the
  torques, covariance ``du^2 I``; measurement noise ``dq_meas^2`` and ``dlambda_meas^2``);
  the current-estimate form ``x_k|k = x_k|k-1 + M (y_k - y_hat_k)``,
  ``M = P C^T (C P C^T + R_N)^{-1}``, feeds ``u_k = u_ff - K x_k|k`` and predicts
  ``x_{k+1|k} = Phi x_k|k + Gamma (u_k - u_ff)``.

Separation: the closed loop on the model has the eigenvalues of ``Phi - Gamma K`` (the
regulator) and of ``Phi - Phi M C`` (the estimator).  The controller's memory
``(x_k|k-1, u_{k-1} - u_ff)`` is advanced exactly by the simulator's forward-Euler step of
the controller states: the controller returns ``z' = (z_{k+1} - z_k) / Ts``.

References
----------
D. J. Cobb, "Descriptor variable systems and optimal state regulation", IEEE Trans.
Automat. Control 28 (1983) 601-611.  D. J. Bender, A. J. Laub, "The linear-quadratic
optimal regulator for descriptor systems", IEEE Trans. Automat. Control 32 (1987) 672-688.
A. E. Bryson, Y.-C. Ho, *Applied Optimal Control*, Hemisphere, 1975 (the weights).
G. F. Franklin, J. D. Powell, M. L. Workman, *Digital Control of Dynamic Systems*, 3rd ed.,
Addison-Wesley, 1998, Ch. 8-9 (current estimator, discrete LQR/LQG).
"""

from dataclasses import dataclass

import numpy as np

from ._numerics import as_positive, as_vector
from .controller import _FromUpdate
from .exceptions import ArgumentError, DimensionError, NonFiniteError
from .linearization import equilibrium, linearize
from .model import require_robot
from .reference import check_reference

__all__ = [
    "LQRDesign",
    "design_lqr",
    "LQRController",
    "LQGDesign",
    "design_lqg",
    "LQGController",
    "bryson_weights",
]


def bryson_weights(k, m, n, *, position_scale=1e-3, velocity_scale=None, force_scale=0.1,
                   torque_scale=2.0):  # fmt: skip
    """Bryson's-rule weights ``Q = diag(1/scale^2)``, ``R = I / du^2`` of the reduced model.

    Parameters
    ----------
    k, m, n : int
        Independent coordinates, constraints, joints.
    position_scale, velocity_scale, force_scale : float or None, optional
        Acceptable deviations of ``q1`` (rad), ``q1'`` (rad/s) and ``lambda``; ``None``
        gives a zero weight.
    torque_scale : float, optional
        Acceptable torque deviation (N m).

    Returns
    -------
    Q : ndarray, (2k + m, 2k + m)
    R : ndarray, (n, n)

    Raises
    ------
    ArgumentError
        A scale that is not positive.

    References
    ----------
    A. E. Bryson, Y.-C. Ho, *Applied Optimal Control*, Hemisphere, 1975, Sec. 5.4.

    Examples
    --------
    >>> from sliding import bryson_weights
    >>> Q, R = bryson_weights(1, 1, 2)
    >>> Q.diagonal().tolist(), R.diagonal().tolist()
    ([1000000.0, 0.0, 100.0], [0.25, 0.25])
    """

    def w(scale, name):
        return 0.0 if scale is None else 1.0 / as_positive(scale, name) ** 2

    q = [w(position_scale, "position_scale")] * k + [w(velocity_scale, "velocity_scale")] * k
    q += [w(force_scale, "force_scale")] * m
    return np.diag(q), np.eye(n) * w(torque_scale, "torque_scale")


@dataclass(frozen=True, eq=False)
class LQRDesign:
    """An LQR design on the reduced descriptor model (result of :func:`design_lqr`).

    Attributes
    ----------
    equilibrium : Equilibrium
        The design point.
    system : DescriptorStateSpace
        The reduced linearization, state ``(dq1, dq1', dlambda)``.
    Q, R : ndarray
        The weights.
    K : ndarray, (n, 2k + m)
        The gain, ``u = -K x``.
    S : ndarray
        The Riccati solution of :func:`descriptor.lqr`.
    poles : ndarray of complex
        The ``2k`` finite closed-loop poles.
    independent : tuple of int
        The independent coordinates.
    """

    equilibrium: object
    system: object
    Q: np.ndarray
    R: np.ndarray
    K: np.ndarray
    S: np.ndarray
    poles: np.ndarray
    independent: tuple

    def closed_loop_poles(self, system=None):
        """Finite poles of ``(E, A - B K)`` on ``system`` (default the design model)."""
        import descriptor as ds

        sys = self.system if system is None else system
        A, B, E = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.E))
        N = A.shape[0]
        p = ds.dss(A - B @ self.K, np.zeros((N, 1)), np.zeros((1, N)), 0, E).poles()
        return p[np.argsort(-np.real(p), kind="stable")]

    def __repr__(self):
        return f"LQRDesign(poles={np.round(self.poles, 4).tolist()})"


def _design_point(robot, q0, force, alpha):
    eq = equilibrium(robot, q0, force, alpha=alpha)
    if not np.any(eq.alpha):
        raise ArgumentError(
            "a model-based design needs a model: alpha is all zeros (bounds-only tier: use the "
            "centre of the bound box, sliding.tier_alpha)"
        )
    return eq, linearize(robot, eq.q, eq.lam, form="reduced", alpha=eq.alpha)


def design_lqr(robot, *, q0=None, force, Q=None, R=None, alpha=None, **scales):
    """LQR gains by :func:`descriptor.lqr` on the robot's reduced (index-1) model.

    Parameters
    ----------
    robot : ConstrainedRobot
    q0 : sequence of float, optional
        Design configuration (default: the operating point).
    force : float or sequence of float
        Multipliers held at the design point.
    Q, R : array_like, optional
        Weights on ``(dq1, dq1', dlambda)`` and on the torques (default: Bryson's rule,
        :func:`bryson_weights` with ``scales``).
    alpha : sequence of float, optional
        The model (default ``robot.nominal``; all zeros is refused).
    **scales
        ``position_scale``, ``velocity_scale``, ``force_scale``, ``torque_scale`` of
        :func:`bryson_weights`.

    Returns
    -------
    LQRDesign

    Raises
    ------
    ArgumentError
        A zero model, bad scales.
    descriptor.RiccatiError
        No stabilizing solution.
    OffManifoldError, SingularPartitionError
        As :func:`sliding.linearize`.

    References
    ----------
    D. J. Cobb, IEEE Trans. Automat. Control 28 (1983) 601-611; D. J. Bender, A. J. Laub,
    IEEE Trans. Automat. Control 32 (1987) 672-688 (descriptor LQR).

    Examples
    --------
    >>> from sliding import paper, design_lqr
    >>> d = design_lqr(paper.robot(), force=10.0)
    >>> bool(all(p.real < 0 for p in d.poles)), d.K.shape
    (True, (2, 3))
    """
    import descriptor as ds

    n, m = require_robot(robot).n, robot.m
    k = n - m
    eq, sys = _design_point(robot, q0, force, alpha)
    Qb, Rb = bryson_weights(k, m, n, **scales)
    Q = Qb if Q is None else _weight(Q, sys.nstates, "Q", definite=False)
    R = Rb if R is None else _weight(R, sys.ninputs, "R", definite=True)
    K, S, poles = ds.lqr(sys, Q, R)
    return LQRDesign(
        equilibrium=eq, system=sys, Q=Q, R=R, K=np.asarray(K), S=np.asarray(S),
        poles=np.asarray(poles), independent=tuple(robot.independent),
    )  # fmt: skip


def _weight(W, size, name, *, definite):
    """``W`` as a symmetric ``size x size`` weight, positive (semi)definite (typed errors)."""
    try:
        W = np.asarray(W, dtype=float)
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be a real matrix, got {W!r}") from None
    if W.shape != (size, size):
        raise DimensionError(f"{name} must be {size} x {size}, got shape {W.shape}")
    if not np.all(np.isfinite(W)):
        raise NonFiniteError(f"{name} contains NaN or Inf entries")
    scale = np.linalg.norm(W, 1)
    if np.linalg.norm(W - W.T, 1) > 1e-12 * scale:
        raise ArgumentError(f"{name} must be symmetric")
    low = np.linalg.eigvalsh((W + W.T) / 2).min() if size else 0.0
    if low <= 0 if definite else low < -1e-12 * scale:
        kind = "positive definite" if definite else "positive semidefinite"
        raise ArgumentError(f"{name} must be {kind} (smallest eigenvalue {low:.3g})")
    return W


class _Feedforward:
    """Inverse dynamics along the reference with the controller's model (or none)."""

    def __init__(self, robot, alpha_hat, enabled):
        self.robot = robot
        self.alpha_hat = robot._alpha(alpha_hat)
        self.model = bool(enabled) and bool(np.any(self.alpha_hat))
        self._ph = self.alpha_hat.tolist()

    def __call__(self, ref):
        if not self.model:
            return -self.robot._k_psiJ(ref.q)[1].T @ ref.lam
        D, h, J, _, _ = self.robot._k_plant(ref.q, ref.dq, self._ph)
        return D @ ref.ddq + h - J.T @ ref.lam


def _check_design(design, cls, robot, name):
    if not isinstance(design, cls):
        raise ArgumentError(
            f"design must be a {cls.__name__} ({name}), got {type(design).__name__}"
        )
    require_robot(robot)
    if tuple(robot.independent) != tuple(design.independent):
        raise DimensionError("the design does not belong to this robot or partition")


class LQRController(_FromUpdate):
    """The LQR state feedback of an :class:`LQRDesign` on the nonlinear plant.

    Parameters
    ----------
    design : LQRDesign
    robot : ConstrainedRobot
        The controller's model (kinematics, partition).
    reference : Reference
        Desired motion and multipliers.
    alpha_hat : sequence of float, optional
        Parameters of the feedforward (default ``robot.nominal``; all zeros: no model,
        the feedforward is ``-J(q_d)^T lambda_d`` alone).
    feedforward : bool, optional
        Use the inverse-dynamics feedforward (default True).
    lam0_measured : sequence of float, optional
        The first force reading (default ``lambda_d(0)``), exposed as ``lam0_measured``.

    Raises
    ------
    ArgumentError
        ``design`` not an :class:`LQRDesign`.
    DimensionError, NonFiniteError
        A design of another robot; bad ``alpha_hat`` or ``lam0_measured``.

    Notes
    -----
    ``u = u_ff - K x``, ``x = (q1 - q1_d, q1' - q1_d', lambda_m - lambda_d)``; no state.
    The force is read only when ``K`` has a force column (``feedthrough = {"force"}``
    then); the gain of :func:`design_lqr` has none (module notes).

    References
    ----------
    J.-J. E. Slotine, W. Li, *Applied Nonlinear Control*, Prentice Hall, 1991, Ch. 9
    (feedforward along the reference); D. J. Cobb, IEEE Trans. Automat. Control 28 (1983)
    601-611 (the gain).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper, design_lqr, LQRController
    >>> robot = paper.robot()
    >>> ctrl = LQRController(design_lqr(robot, force=10.0), robot, paper.reference(robot))
    >>> ctrl.output(0.0, robot.operating_point, np.zeros(2), [10.0], np.zeros(0)).shape
    (2,)
    """

    def __init__(self, design, robot, reference, *, alpha_hat=None, feedforward=True,
                 lam0_measured=None):  # fmt: skip
        _check_design(design, LQRDesign, robot, "design_lqr")
        check_reference(robot, reference)
        self.design, self.robot, self.reference = design, robot, reference
        self._ff = _Feedforward(robot, alpha_hat, feedforward)
        self.alpha_hat = self._ff.alpha_hat
        self.feedforward = bool(feedforward)
        m = robot.m
        lam_d0 = np.asarray(reference(0.0).lam, dtype=float)
        self.lam0_measured = (
            lam_d0 if lam0_measured is None else as_vector(lam0_measured, m, "lam0_measured")
        )
        self.K = np.asarray(design.K, dtype=float)
        k = robot.n - m
        self._k = k
        self._uses_force = bool(np.any(self.K[:, 2 * k :]))
        self._i1 = robot._i1
        self.n_states = 0
        self.feedthrough = frozenset({"force"}) if self._uses_force else frozenset()

    def initial_state(self, t0, q0, dq0):
        """No state."""
        return np.zeros(0)

    def update(self, t, q, dq, lam, z, ddq=None):
        """``(u, [], diagnostics)``."""
        ref = self.reference(t)
        i1 = self._i1
        e = q[i1] - ref.q1
        el = np.asarray(lam, dtype=float) - ref.lam if self._uses_force else np.zeros(ref.lam.size)
        x = np.concatenate((e, dq[i1] - ref.dq1, el))
        return self._ff(ref) - self.K @ x, np.zeros(0), {"e_m": e}

    def state_derivative(self, t, q, dq, lam, z, ddq=None):
        """No state: an empty array."""
        return np.zeros(0)

    def __repr__(self):
        return f"LQRController(feedforward={self.feedforward}, design={self.design!r})"


@dataclass(frozen=True, eq=False)
class LQGDesign:
    """A sampled LQG design on the reduced model (result of :func:`design_lqg`).

    Attributes
    ----------
    equilibrium : Equilibrium
        The design point.
    system : DescriptorStateSpace
        The reduced linearization (descriptor).
    sample_time : float
        ``Ts`` (s).
    Ar, Br, Cl, Dl : ndarray
        The state-space model of the dynamic states ``(dq1, dq1')`` and the multiplier.
    Phi, Gamma : ndarray
        Its zero-order-hold discretization.
    C, D : ndarray
        Measurement ``y_k = C x_k + D u_{k-1}`` (``q1`` and ``lambda(t_k^-)``).
    K : ndarray, (n, 2k)
        Discrete regulator gain (:func:`descriptor.dlqr`).
    L, M : ndarray, (2k, k + m)
        Predictor gain (:func:`descriptor.dlqe`) and current-estimate gain.
    regulator_poles, estimator_poles : ndarray of complex
        ``z``-plane eigenvalues of ``Phi - Gamma K`` and ``Phi - L C``.
    independent : tuple of int
        The independent coordinates.
    """

    equilibrium: object
    system: object
    sample_time: float
    Ar: np.ndarray
    Br: np.ndarray
    Cl: np.ndarray
    Dl: np.ndarray
    Phi: np.ndarray
    Gamma: np.ndarray
    C: np.ndarray
    D: np.ndarray
    K: np.ndarray
    L: np.ndarray
    M: np.ndarray
    regulator_poles: np.ndarray
    estimator_poles: np.ndarray
    independent: tuple

    def closed_loop_matrix(self):
        """The discrete closed loop on the model, state ``(x_k, x_k|k-1, u_{k-1})``."""
        Phi, G, C, K, M = self.Phi, self.Gamma, self.C, self.K, self.M
        nx, nu = Phi.shape[0], G.shape[1]
        # x_k|k = xp + M (C x + D up - C xp - D up) = (I - M C) xp + M C x ; u = -K x_k|k
        Kx, Kp = -K @ M @ C, -K @ (np.eye(nx) - M @ C)
        top = np.hstack([Phi + G @ Kx, G @ Kp, np.zeros((nx, nu))])
        xc_x, xc_p = M @ C, np.eye(nx) - M @ C
        mid = np.hstack([Phi @ xc_x + G @ Kx, Phi @ xc_p + G @ Kp, np.zeros((nx, nu))])
        bot = np.hstack([Kx, Kp, np.zeros((nu, nu))])
        return np.vstack([top, mid, bot])

    def closed_loop_poles(self, continuous=True):
        """Eigenvalues of :meth:`closed_loop_matrix` without the ``n`` zeros of the stored
        torque (which does not act on the model's state), as ``s = ln(z) / Ts``
        (``continuous=True``) or in the ``z`` plane."""
        z = np.concatenate([self.regulator_poles, self.estimator_poles])
        if not continuous:
            return z
        return np.log(z.astype(complex)) / self.sample_time

    def __repr__(self):
        return (
            f"LQGDesign(Ts={self.sample_time:g}, regulator_poles="
            f"{np.round(self.regulator_poles, 4).tolist()}, estimator_poles="
            f"{np.round(self.estimator_poles, 4).tolist()})"
        )


def _eliminate_multiplier(sys, k, m):
    """``x_d' = Ar x_d + Br u``, ``lambda = Cl x_d + Dl u`` from the reduced descriptor model."""
    A, B, E = (np.asarray(M_, dtype=float) for M_ in (sys.A, sys.B, sys.E))
    DL = E[k:, k : 2 * k]
    Jt = A[k:, 2 * k :]
    Mx = np.hstack([DL, -Jt])  # [D L, -J^T] [v'; lambda] = A_dyn x_d + u
    rhs = np.linalg.solve(Mx, np.hstack([A[k:, : 2 * k], B[k:]]))
    vdot, lam = rhs[:k], rhs[k:]
    Ar = np.vstack([np.hstack([np.zeros((k, k)), np.eye(k)]), vdot[:, : 2 * k]])
    Br = np.vstack([np.zeros((k, B.shape[1])), vdot[:, 2 * k :]])
    return Ar, Br, lam[:, : 2 * k], lam[:, 2 * k :]


def design_lqg(
    robot,
    *,
    q0=None,
    force,
    sample_time=1e-3,
    alpha=None,
    position_noise=1e-4,
    force_noise=0.01,
    torque_noise=None,
    **scales,
):
    """Sampled LQG (discrete LQR + Kalman filter) for the measured ``q1`` and ``lambda``.

    Parameters
    ----------
    robot : ConstrainedRobot
    q0 : sequence of float, optional
        Design configuration (default: the operating point).
    force : float or sequence of float
        Multipliers held at the design point.
    sample_time : float, optional
        ``Ts`` of the controller (default 1 ms, the study's).
    alpha : sequence of float, optional
        The model (default ``robot.nominal``; all zeros is refused).
    position_noise, force_noise : float, optional
        Standard deviations of the measurement noise of ``q1`` (rad) and ``lambda``.
    torque_noise : float, optional
        Standard deviation of the process noise at each torque (default the
        ``torque_scale`` of the weights, 2 N m).
    **scales
        The Bryson scales of :func:`bryson_weights`.

    Returns
    -------
    LQGDesign

    Raises
    ------
    ArgumentError
        A zero model; nonpositive noises or sample time.
    descriptor.RiccatiError
        No stabilizing regulator or estimator.
    OffManifoldError, SingularPartitionError
        As :func:`sliding.linearize`.

    Notes
    -----
    See the module notes: the multiplier is eliminated (index 1), the plant sampled by
    zero-order hold (:func:`descriptor.sample_system`), the weights integrated over a
    sample, the regulator and the estimator designed by :func:`descriptor.dlqr` and
    :func:`descriptor.dlqe`.

    References
    ----------
    G. F. Franklin, J. D. Powell, M. L. Workman, *Digital Control of Dynamic Systems*,
    3rd ed., Addison-Wesley, 1998 (discrete LQR, the current estimator).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper, design_lqg
    >>> d = design_lqg(paper.robot(), force=10.0)
    >>> bool(np.all(np.abs(d.regulator_poles) < 1)), bool(np.all(np.abs(d.estimator_poles) < 1))
    (True, True)
    """
    import descriptor as ds

    n, m = require_robot(robot).n, robot.m
    k = n - m
    Ts = as_positive(sample_time, "sample_time")
    eq, sys = _design_point(robot, q0, force, alpha)
    Q, R = bryson_weights(k, m, n, **scales)
    du = scales.get("torque_scale", 2.0) if torque_noise is None else torque_noise
    du = as_positive(du, "torque_noise")
    rq, rl = as_positive(position_noise, "position_noise"), as_positive(force_noise, "force_noise")
    Ar, Br, Cl, Dl = _eliminate_multiplier(sys, k, m)
    C = np.vstack([np.hstack([np.eye(k), np.zeros((k, k))]), Cl])
    D = np.vstack([np.zeros((k, n)), Dl])
    cont = ds.dss(Ar, Br, C, np.zeros((k + m, n)), np.eye(2 * k))
    disc = ds.sample_system(cont, Ts, "zoh")
    Ed = np.asarray(disc.E, dtype=float)
    Phi = np.linalg.solve(Ed, np.asarray(disc.A, dtype=float))
    Gam = np.linalg.solve(Ed, np.asarray(disc.B, dtype=float))
    Qx, Ql = Q[: 2 * k, : 2 * k], Q[2 * k :, 2 * k :]
    Qd = Ts * (Qx + Cl.T @ Ql @ Cl)
    Nd = Ts * (Cl.T @ Ql @ Dl)
    Rd = Ts * (R + Dl.T @ Ql @ Dl)
    K, _, reg = ds.dlqr(Phi, Gam, Qd, Rd, Nd)
    RN = np.diag([rq**2] * k + [rl**2] * m)
    L, P, est = ds.dlqe(Phi, Gam, C, du**2 * np.eye(n), RN)
    P = np.asarray(P, dtype=float)
    Mg = P @ C.T @ np.linalg.inv(C @ P @ C.T + RN)
    return LQGDesign(
        equilibrium=eq, system=sys, sample_time=Ts, Ar=Ar, Br=Br, Cl=Cl, Dl=Dl, Phi=Phi,
        Gamma=Gam, C=C, D=D, K=np.asarray(K), L=np.asarray(L), M=Mg,
        regulator_poles=np.asarray(reg), estimator_poles=np.asarray(est),
        independent=tuple(robot.independent),
    )  # fmt: skip


class LQGController(_FromUpdate):
    """The sampled LQG law of an :class:`LQGDesign` (measured ``q1`` and ``lambda`` only).

    Parameters
    ----------
    design : LQGDesign
    robot : ConstrainedRobot
        The controller's model (kinematics, partition).
    reference : Reference
        Desired motion and multipliers.
    alpha_hat : sequence of float, optional
        Parameters of the feedforward (default ``robot.nominal``; all zeros: no model).
    feedforward : bool, optional
        Use the inverse-dynamics feedforward (default True).
    lam0_measured : sequence of float, optional
        The first force reading (default ``lambda_d(0)``), exposed as ``lam0_measured``.

    Raises
    ------
    ArgumentError
        ``design`` not an :class:`LQGDesign`.
    DimensionError, NonFiniteError
        A design of another robot; bad ``alpha_hat`` or ``lam0_measured``.

    Notes
    -----
    State ``z = (x_k|k-1, du_{k-1})`` (deviations from the reference and from ``u_ff``),
    ``z(0) = (q1(0) - q1_d(0), 0, 0)`` (the position is measured at the start, the
    velocity taken as the reference's).  At each sample (module notes):
    ``x_k|k = x_k|k-1 + M (y_k - C x_k|k-1 - D du_{k-1})``, ``du_k = -K x_k|k``,
    ``u_k = u_ff + du_k`` and ``z_{k+1} = (Phi x_k|k + Gamma du_k, du_k)``, returned as
    ``z' = (z_{k+1} - z_k) / Ts`` so that the simulator's Euler step lands exactly on
    ``z_{k+1}``: simulate with ``sample_time = design.sample_time``.  The velocity is not
    used.

    References
    ----------
    G. F. Franklin, J. D. Powell, M. L. Workman, *Digital Control of Dynamic Systems*,
    3rd ed., Addison-Wesley, 1998, Sec. 8.2 (the current estimator).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper, design_lqg, LQGController
    >>> robot = paper.robot()
    >>> ctrl = LQGController(design_lqg(robot, force=10.0), robot, paper.reference(robot))
    >>> z0 = ctrl.initial_state(0.0, robot.operating_point, np.zeros(2))
    >>> ctrl.output(0.0, robot.operating_point, np.zeros(2), [10.0], z0).shape, ctrl.n_states
    ((2,), 4)
    """

    def __init__(self, design, robot, reference, *, alpha_hat=None, feedforward=True,
                 lam0_measured=None):  # fmt: skip
        _check_design(design, LQGDesign, robot, "design_lqg")
        check_reference(robot, reference)
        self.design, self.robot, self.reference = design, robot, reference
        self._ff = _Feedforward(robot, alpha_hat, feedforward)
        self.alpha_hat = self._ff.alpha_hat
        self.feedforward = bool(feedforward)
        n, m = robot.n, robot.m
        lam_d0 = np.asarray(reference(0.0).lam, dtype=float)
        self.lam0_measured = (
            lam_d0 if lam0_measured is None else as_vector(lam0_measured, m, "lam0_measured")
        )
        self.sample_time = design.sample_time
        self._nx = design.Phi.shape[0]
        self._i1 = robot._i1
        self.n_states = self._nx + n
        self.feedthrough = frozenset({"force"})

    def initial_state(self, t0, q0, dq0):
        """``(q1(0) - q1_d(0), 0, 0)``."""
        ref = self.reference(t0)
        k = self._nx // 2
        z = np.zeros(self.n_states)
        z[:k] = np.asarray(q0, dtype=float)[self._i1] - ref.q1
        return z

    def update(self, t, q, dq, lam, z, ddq=None):
        """``(u, z', diagnostics)`` from one sample."""
        d = self.design
        ref = self.reference(t)
        z = np.asarray(z, dtype=float)
        nx = self._nx
        xp, up = z[:nx], z[nx:]
        e = q[self._i1] - ref.q1
        y = np.concatenate((e, np.asarray(lam, dtype=float) - ref.lam))
        xc = xp + d.M @ (y - d.C @ xp - d.D @ up)
        du = -d.K @ xc
        z_next = np.concatenate((d.Phi @ xc + d.Gamma @ du, du))
        return self._ff(ref) + du, (z_next - z) / self.sample_time, {"e_m": e}

    def __repr__(self):
        return f"LQGController(Ts={self.sample_time:g}, feedforward={self.feedforward})"
