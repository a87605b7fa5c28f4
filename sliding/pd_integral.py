"""A force/motion PD with integral force action, designed on the reduced descriptor model.

Why the PD of :mod:`sliding.pd` does not regulate the force at DC
------------------------------------------------------------------
:func:`sliding.design_pd` (force-rate gain) has ``Kp = [K_m, 0]``: no proportional action
on ``lambda``, only ``Kd_lambda = J0^T / p_f`` on its rate.  At DC the derivative term
vanishes, so a constant torque disturbance ``d`` moves the multiplier by exactly the open
loop's static sensitivity: the force error it leaves is that of no force feedback at all.

The augmented model
-------------------
Add the integral of the force error ``xi = int (lambda - lambda_d) dt`` to the reduced
linearization (state ``x = (dq1, dq1', dlambda)``, :func:`sliding.linearize`,
``form="reduced"``):

.. math::

    \\begin{bmatrix} E & 0 \\\\ 0 & I_m \\end{bmatrix}
    \\begin{bmatrix} \\dot x \\\\ \\dot\\xi \\end{bmatrix} =
    \\begin{bmatrix} A & 0 \\\\ S_\\lambda & 0 \\end{bmatrix}
    \\begin{bmatrix} x \\\\ \\xi \\end{bmatrix} +
    \\begin{bmatrix} B \\\\ 0 \\end{bmatrix} u ,

``2k + 2m`` states, ``rank [E_a, B_a] = 2k + 2m``: PD feedback ``u = -K_p X - K_d X'`` can
place every mode (C-controllability, Bunse-Gerstner, Mehrmann and Nichols 1992).

The gains
---------
Torques along ``J^T`` do not move the robot on the manifold (``L^T J^T = 0``) and shift the
multiplier by exactly ``-w`` (``u = J^T w``), whatever the inertia.  With the force part of
the feedback ``u_f = -J_0^T (a\\,\\dot\\lambda + c\\,\\xi)`` (diagonal ``a``, ``c``) the force
obeys ``lambda = lambda_bar + a lambda' + c xi`` with ``xi' = lambda``, i.e.

.. math::

    a\\,\\ddot\\xi - \\dot\\xi + c\\,\\xi = -\\bar\\lambda
    \\quad\\Longrightarrow\\quad
    s^2 - \\frac{1}{a} s + \\frac{c}{a} = (s - p_f)(s - p_i),
    \\qquad a = \\frac{1}{p_f + p_i}, \\quad c = \\frac{p_f p_i}{p_f + p_i},

per constraint, with ``p_f`` the force pole and ``p_i`` the integral pole (real negative, or
a complex-conjugate pair).  ``a = 1 / (p_f + p_i)`` is the force-rate derivative gain of
:func:`sliding.design_pd` for the single force pole ``p_f + p_i``, and its motion gain
``K_m`` acts on rows that contain neither ``lambda`` nor ``xi``, so

.. math::

    K_d = [0,\\ 0,\\ J_0^T\\,\\mathrm{diag}(a),\\ 0], \\qquad
    K_p = [K_m,\\ 0,\\ J_0^T\\,\\mathrm{diag}(c)]

give a closed-loop pencil ``(E_a + B_a K_d, A_a - B_a K_p)`` that is block triangular with
exactly the motion poles and the pairs ``{p_f, p_i}``; the gains are verified on the
augmented model by :func:`descriptor.pd_design_from_gains`.  As ``p_i -> 0`` the design
tends to :func:`sliding.design_pd`'s.  At DC ``xi' = 0`` forces ``lambda = lambda_d`` for
any constant disturbance: integral action.

Realization (:class:`PDIntegralController`)
-------------------------------------------
As ``PDController(derivatives="filter")``: ``lambda'`` from the dirty derivative
``s / (tau s + 1)`` of the measured force, plus the integrator ``xi' = lambda_m - lambda_d``
(forward Euler in the sampled simulation) and the nominal inverse-dynamics feedforward.
The sampled force loop with the last reading has the static gain ``|a| / tau =
1 / (|p_f + p_i| tau)`` (:func:`sliding.sampled_force_loop_gain`'s argument): it must stay
below one.  :meth:`PDIntegralDesign.closed_loop_poles` gives the poles of the linear
loop with and without the filter.

References
----------
A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, "Regularization of descriptor systems by
derivative and proportional state feedback", SIAM J. Matrix Anal. Appl. 13 (1992) 46-67.
N. H. McClamroch, D. Wang, IEEE Trans. Autom. Control 33 (1988) 419-426 (the ``J^T``
channel). K. J. Astrom, R. M. Murray, *Feedback Systems*, Princeton University Press, 2008,
Sec. 7.4 (integral action by state augmentation).
"""

from dataclasses import dataclass

import numpy as np

from ._numerics import as_positive, as_vector
from .controller import _LastEvaluation
from .exceptions import ArgumentError, DimensionError, NonFiniteError
from .model import require_robot
from .pd import design_pd
from .reference import check_reference

__all__ = ["PDIntegralDesign", "design_pd_integral", "PDIntegralController"]


def _pole_array(value, name, m):
    try:
        w = np.atleast_1d(np.asarray(value, dtype=complex)).ravel()
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be numbers, got {value!r}") from None
    if not np.all(np.isfinite(w)):
        raise NonFiniteError(f"{name} contains NaN or Inf")
    if w.size != m:
        raise ArgumentError(f"{m} {name} needed (one per constraint), got {w.size}")
    return w


@dataclass(frozen=True, eq=False)
class PDIntegralDesign:
    """A PD design with integral force action (result of :func:`design_pd_integral`).

    Attributes
    ----------
    pd : ForceMotionPD
        The PD part (motion gain, force-rate gain for the pole ``p_f + p_i``).
    system : DescriptorStateSpace
        The augmented model, state ``(dq1, dq1', dlambda, xi)``.
    design : descriptor.PDDesign
        The verified augmented closed loop.
    Kp, Kd : ndarray, (n, 2k + 2m)
        Augmented gains, ``u = -Kp X - Kd X'``.
    Ki : ndarray, (n, m)
        The integral gain (the last ``m`` columns of ``Kp``).
    requested_poles, poles : ndarray of complex
        Requested and achieved closed-loop poles.
    motion_poles, force_poles, integral_poles : ndarray of complex
        The requested poles by role.
    independent : tuple of int
        The independent coordinates.
    """

    pd: object
    system: object
    design: object
    Kp: np.ndarray
    Kd: np.ndarray
    Ki: np.ndarray
    requested_poles: np.ndarray
    poles: np.ndarray
    motion_poles: np.ndarray
    force_poles: np.ndarray
    integral_poles: np.ndarray
    independent: tuple

    @property
    def equilibrium(self):
        """The design point (of the PD part)."""
        return self.pd.equilibrium

    def closed_loop_poles(self, filter_tau=None, system=None):
        """Finite poles of the linear closed loop.

        ``filter_tau=None``: ideal ``lambda'``, the pencil
        ``(E_a + B_a Kd, A_a - B_a Kp)`` on ``system`` (default the design model; another
        reduced linearization of the same robot, e.g. with the true parameters, is
        augmented the same way).  ``filter_tau``: the realization of
        :class:`PDIntegralController`, with the filter state ``w`` (``tau w' = lambda - w``)
        and ``lambda'`` replaced by ``(lambda - w) / tau``.
        """
        import descriptor as ds

        base = self.pd.system if system is None else system
        A, B, E = (np.asarray(M, dtype=float) for M in (base.A, base.B, base.E))
        N, n = A.shape[0], B.shape[1]
        m = self.Ki.shape[1]
        if A.shape != (self.Kp.shape[1] - m,) * 2 or n != self.Kp.shape[0]:
            raise DimensionError("system is not a reduced linearization of the design's robot")
        Sl = np.zeros((m, N))
        Sl[:, N - m :] = np.eye(m)
        Kx, Ki = self.Kp[:, :N], self.Ki
        Kdl = self.Kd[:, N - m : N]
        if filter_tau is None:
            Ea = np.block(
                [[E + B @ self.Kd[:, :N], np.zeros((N, m))], [np.zeros((m, N)), np.eye(m)]]
            )
            Aa = np.block([[A - B @ Kx, -B @ Ki], [Sl, np.zeros((m, m))]])
            nn = N + m
        else:
            tau = as_positive(filter_tau, "filter_tau")
            Z = np.zeros
            Ea = np.block(
                [[E, Z((N, m)), Z((N, m))], [Z((m, N)), np.eye(m), Z((m, m))],
                 [Z((m, N)), Z((m, m)), tau * np.eye(m)]]
            )  # fmt: skip
            Aa = np.block(
                [[A - B @ Kx - B @ Kdl @ Sl / tau, -B @ Ki, B @ Kdl / tau],
                 [Sl, Z((m, m)), Z((m, m))], [Sl, Z((m, m)), -np.eye(m)]]
            )  # fmt: skip
            nn = N + 2 * m
        poles = ds.dss(Aa, np.zeros((nn, 1)), np.zeros((1, nn)), 0, Ea).poles()
        return poles[np.argsort(-np.real(poles), kind="stable")]

    def __repr__(self):
        def fmt(w):
            return "[" + ", ".join(f"{complex(v):.4g}" for v in w) + "]"

        return (
            f"PDIntegralDesign(motion_poles={fmt(self.motion_poles)}, "
            f"force_poles={fmt(self.force_poles)}, integral_poles={fmt(self.integral_poles)})"
        )


def design_pd_integral(
    robot,
    *,
    q0=None,
    force,
    motion_poles,
    force_poles,
    integral_poles,
    alpha=None,
    method="auto",
):
    """PD force/motion gains with integral force action, by descriptor pole placement.

    Parameters
    ----------
    robot : ConstrainedRobot
    q0 : sequence of float, optional
        Design configuration (default: the operating point).
    force : float or sequence of float
        Multipliers ``lambda0`` held at the design point.
    motion_poles : sequence of complex
        ``2 (n - m)`` motion poles (as :func:`sliding.design_pd`).
    force_poles, integral_poles : sequence of complex
        ``m`` force poles ``p_f`` and ``m`` integral poles ``p_i``; each pair
        ``(p_f,i, p_i,i)`` real negative or complex conjugate with negative real part.
    alpha : sequence of float, optional
        The model of the design (default ``robot.nominal``).
    method : str, optional
        Passed to :func:`sliding.design_pd` (the motion placement).

    Returns
    -------
    PDIntegralDesign

    Raises
    ------
    ArgumentError
        A pole pair that is not a stable self-conjugate pair; wrong numbers of poles;
        ``robot`` not a robot.
    DimensionError, NonFiniteError
        Poles with NaN or Inf.
    descriptor.InfeasiblePlacementError
        The augmented verification fails.
    OffManifoldError, SingularPartitionError
        As :func:`sliding.linearize`.

    Notes
    -----
    The gains and the proof that the closed loop has exactly the requested poles are in
    the module notes.  The design is verified on the augmented descriptor model by
    :func:`descriptor.pd_design_from_gains` (all ``2k + 2m`` poles finite, residuals).

    References
    ----------
    A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, SIAM J. Matrix Anal. Appl. 13 (1992)
    46-67 (PD feedback of descriptor systems).  K. J. Astrom, R. M. Murray, *Feedback
    Systems*, Princeton University Press, 2008, Sec. 7.4 (integral action).

    Examples
    --------
    >>> from sliding import paper, design_pd_integral
    >>> d = design_pd_integral(paper.robot(), force=10.0, motion_poles=[-30, -60],
    ...                        force_poles=[-50], integral_poles=[-10])
    >>> sorted(round(float(p.real), 6) for p in d.poles)
    [-60.0, -50.0, -30.0, -10.0]
    """
    import descriptor as ds

    n, m = require_robot(robot).n, robot.m
    pf = _pole_array(force_poles, "force_poles", m)
    pi = _pole_array(integral_poles, "integral_poles", m)
    s, prod = pf + pi, pf * pi
    scale = np.abs(pf) + np.abs(pi)
    if np.any(np.abs(s.imag) > 1e-12 * scale) or np.any(np.abs(prod.imag) > 1e-12 * scale**2):
        raise ArgumentError("each (force pole, integral pole) pair must be self-conjugate")
    if np.any(pf.real >= 0) or np.any(pi.real >= 0):
        raise ArgumentError("force and integral poles must have negative real parts")
    s, prod = s.real, prod.real
    pd = design_pd(
        robot, q0=q0, force=force, motion_poles=motion_poles, force_poles=s.tolist(),
        derivative="force_rate", alpha=alpha, method=method,
    )  # fmt: skip
    sys = pd.system
    A, B, E = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.E))
    N = A.shape[0]
    J0 = robot.jacobian(pd.equilibrium.q)
    Ki = J0.T @ np.diag(prod / s)  # c = p_f p_i / (p_f + p_i)
    Kp = np.hstack([np.asarray(pd.Kp), Ki])
    Kd = np.hstack([np.asarray(pd.Kd), np.zeros((n, m))])
    Sl = np.hstack([np.zeros((m, N - m)), np.eye(m)])
    Ea = np.block([[E, np.zeros((N, m))], [np.zeros((m, N)), np.eye(m)]])
    Aa = np.block([[A, np.zeros((N, m))], [Sl, np.zeros((m, m))]])
    Ba = np.vstack([B, np.zeros((m, n))])
    labels = list(sys.state_labels) + [f"xi{i + 1}" for i in range(m)]
    aug = ds.dss(Aa, Ba, np.eye(N + m), np.zeros((N + m, n)), Ea, states=labels)
    mp = np.asarray(pd.motion_poles, dtype=complex)
    requested = np.concatenate([np.asarray(motion_poles, dtype=complex).ravel(), pf, pi])
    design = ds.pd_design_from_gains(aug, Kp, Kd, requested)
    return PDIntegralDesign(
        pd=pd,
        system=aug,
        design=design,
        Kp=Kp,
        Kd=Kd,
        Ki=Ki,
        requested_poles=requested,
        poles=np.asarray(design.poles),
        motion_poles=mp,
        force_poles=pf,
        integral_poles=pi,
        independent=tuple(robot.independent),
    )


class PDIntegralController(_LastEvaluation):
    """The PD-with-integral-force law of a :class:`PDIntegralDesign` on the nonlinear plant.

    Parameters
    ----------
    design : PDIntegralDesign
    robot : ConstrainedRobot
        The controller's model (kinematics, partition).
    reference : Reference
        Desired motion and multipliers.
    alpha_hat : sequence of float, optional
        Parameters of the inverse-dynamics feedforward (default ``robot.nominal``); all
        zeros: no model, the feedforward is ``-J(q_d)^T lambda_d`` alone.
    feedforward : bool, optional
        Use the inverse-dynamics feedforward (default True).
    filter_tau : float, optional
        Time constant of the force-rate filter (default 0.04 s, as the study's PD).
    lam0_measured : sequence of float, optional
        The first force reading (default ``lambda_d(0)``); starts the filter state and is
        exposed as the attribute ``lam0_measured`` for :func:`sliding.plant.simulate`.

    Raises
    ------
    ArgumentError
        ``design`` not a :class:`PDIntegralDesign`; nonpositive ``filter_tau``.
    DimensionError, NonFiniteError
        A design of another robot or partition; bad ``alpha_hat`` or ``lam0_measured``.

    Notes
    -----
    ``u = u_ff - Kp_x x - Kd_lambda (lambda_m - w) / tau - Ki xi`` with
    ``x = (q1 - q1_d, q1' - q1_d', lambda_m - lambda_d)``, ``tau w' = lambda_m - w`` and
    ``xi' = lambda_m - lambda_d`` (states ``(w, xi)``, ``w(0) = lam0_measured``,
    ``xi(0) = 0``); ``u_ff = hat D(q_d) q_d'' + hat h(q_d, q_d') - J(q_d)^T lambda_d``.
    The output uses the current force reading (``feedthrough = {"force"}``).

    References
    ----------
    K. J. Astrom, T. Hagglund, *PID Controllers: Theory, Design, and Tuning*, 2nd ed.,
    Instrument Society of America, 1995 (the filtered derivative, integral action).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper, design_pd_integral, PDIntegralController
    >>> robot = paper.robot()
    >>> d = design_pd_integral(robot, force=10.0, motion_poles=[-30, -60],
    ...                        force_poles=[-50], integral_poles=[-10])
    >>> ctrl = PDIntegralController(d, robot, paper.reference(robot))
    >>> z0 = ctrl.initial_state(0.0, robot.operating_point, np.zeros(2))
    >>> ctrl.output(0.0, robot.operating_point, np.zeros(2), [10.0], z0).shape, ctrl.n_states
    ((2,), 2)
    """

    def __init__(
        self,
        design,
        robot,
        reference,
        *,
        alpha_hat=None,
        feedforward=True,
        filter_tau=0.04,
        lam0_measured=None,
    ):
        if not isinstance(design, PDIntegralDesign):
            raise ArgumentError(
                "design must be a PDIntegralDesign (design_pd_integral), got "
                f"{type(design).__name__}"
            )
        n, m = require_robot(robot).n, robot.m
        k = n - m
        if design.Kp.shape != (n, 2 * k + 2 * m) or tuple(robot.independent) != design.independent:
            raise DimensionError("the design does not belong to this robot or partition")
        check_reference(robot, reference)
        self.design, self.robot, self.reference = design, robot, reference
        self.alpha_hat = robot._alpha(alpha_hat)
        self.feedforward = bool(feedforward)
        self._model = self.feedforward and bool(np.any(self.alpha_hat))
        self._ph = self.alpha_hat.tolist()
        N = 2 * k + m
        self._Kx = design.Kp[:, :N]
        self._Ki = design.Ki
        self._Kdl = design.Kd[:, 2 * k : N]
        if np.any(design.Kd[:, : 2 * k]):
            raise ArgumentError("the realization needs a Kd on the force rate only")
        self.tau = as_positive(filter_tau, "filter_tau")
        lam_d0 = np.asarray(reference(0.0).lam, dtype=float)
        self.lam0_measured = (
            lam_d0 if lam0_measured is None else as_vector(lam0_measured, m, "lam0_measured")
        )
        self._i1, self._m = robot._i1, m
        self.n_states = 2 * m
        self.feedthrough = frozenset({"force"})

    def initial_state(self, t0, q0, dq0):
        """``(w(0), xi(0)) = (lam0_measured, 0)``."""
        return np.concatenate((self.lam0_measured, np.zeros(self._m)))

    def _feedforward(self, ref):
        if not self._model:
            J = self.robot._k_psiJ(ref.q)[1]
            return -J.T @ ref.lam
        D, h, J, _, _ = self.robot._k_plant(ref.q, ref.dq, self._ph)
        return D @ ref.ddq + h - J.T @ ref.lam

    def _compute(self, t, q, dq, lam, z):
        ref = self.reference(t)
        i1, m = self._i1, self._m
        lam_m = np.asarray(lam, dtype=float)
        w, xi = z[:m], z[m:]
        dlam = (lam_m - w) / self.tau
        x = np.concatenate((q[i1] - ref.q1, dq[i1] - ref.dq1, lam_m - ref.lam))
        u = self._feedforward(ref) - self._Kx @ x - self._Kdl @ dlam - self._Ki @ xi
        return u, np.concatenate((dlam, lam_m - ref.lam)), {"e_m": x[: len(i1)], "e_f": xi.copy()}

    def __repr__(self):
        return f"PDIntegralController(filter_tau={self.tau:g}, design={self.design!r})"
