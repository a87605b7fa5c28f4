"""Closed-loop poles of each design linearized at a design point: the bandwidths to match.

Where each design's poles come from
-----------------------------------
======================================  ===============================================
design                                  poles of its linear closed loop
======================================  ===============================================
PD (:func:`sliding.design_pd`)          ``pd.poles``; with the force-rate filter
                                        :func:`sliding.filtered_loop_poles`
PD + integral force                     :meth:`sliding.PDIntegralDesign.closed_loop_poles`
                                        (ideal or with the filter)
LQR                                     :meth:`sliding.LQRDesign.closed_loop_poles`
LQG (sampled)                           :meth:`sliding.LQGDesign.closed_loop_poles`
                                        (``ln(z) / Ts``)
computed torque + force PI              :meth:`sliding.ComputedTorqueForcePI.closed_loop_poles`
any controller, nonlinear plant         :func:`linearized_closed_loop` (numerical)
the paper's SMC in its boundary layer   :func:`linearized_closed_loop`
======================================  ===============================================

The numerical linearization works on the constraint manifold: the state is
``(q1, q1', z)`` (``q = q(q1)`` by :meth:`~sliding.model.ConstrainedRobot.complete`,
``q' = L(q) q1'``), so the Baumgarte modes of the simulator's stabilisation (``-omega``,
double, per constraint), which are not modes of the robot, do not appear.  The closed loop
is the continuous-time one with the exact force loop (:class:`sliding.plant.ClosedLoop`);
its equilibrium at a constant reference is found by least squares and its Jacobian by
central differences with Richardson extrapolation (error ``O(h^4)``).

The sliding-mode law inside its boundary layer
----------------------------------------------
Inside the layer ``|sigma_i| <= epsilon_i`` the switching term is linear,
``phi_i = -bar alpha_i sigma_i / epsilon_i``, so the law is smooth and
:func:`linearized_closed_loop` applies.  On the paper's arm at the final set point
(``q1_d = 15 deg``, ``lambda_d = 10``, the paper's gains, ``hat alpha = 0``) the poles are
-0.0832, -39.4 and -1644 1/s: the slow force/position mode of erratum 9, the motion on the
surface, and the sliding variable's own mode, of the order of
``bar alpha_i |L^T Y1|^2 / (epsilon_i L^T D L)``.  At 1 kHz, ``Ts |p| = 1.64`` for the
fast mode: the sampled boundary layer is not a small-step emulation of the continuous one.

References
----------
J.-J. E. Slotine, W. Li, *Applied Nonlinear Control*, Prentice Hall, 1991, Sec. 7.2 (the
boundary layer and its bandwidth).  H. K. Khalil, *Nonlinear Systems*, 3rd ed., Prentice
Hall, 2002, Sec. 4.3 (linearization).  G. F. Franklin, J. D. Powell, M. L. Workman,
*Digital Control of Dynamic Systems*, 3rd ed., 1998 (``Ts |p|`` and emulation).
"""

from dataclasses import dataclass

import numpy as np

from ._numerics import as_positive, as_real
from .exceptions import ArgumentError
from .model import require_robot

__all__ = [
    "LinearizedLoop",
    "linearized_closed_loop",
    "dominant_poles",
]


@dataclass(frozen=True, eq=False)
class LinearizedLoop:
    """A closed loop linearized at its equilibrium (result of :func:`linearized_closed_loop`).

    Attributes
    ----------
    q, z : ndarray
        The equilibrium configuration and controller state.
    lam : ndarray
        The multiplier there.
    jacobian : ndarray
        ``d(q1', q1'', z') / d(q1, q1', z)``.
    poles : ndarray of complex
        Its eigenvalues, by decreasing real part.
    residual : float
        ``max |F|`` at the equilibrium (relative to the scale of the state).
    """

    q: np.ndarray
    z: np.ndarray
    lam: np.ndarray
    jacobian: np.ndarray
    poles: np.ndarray
    residual: float


def linearized_closed_loop(robot, controller, *, t, alpha=None, q=None, z=None, step=1e-6):
    """Equilibrium and poles of ``controller`` on the nonlinear plant, on the manifold.

    Parameters
    ----------
    robot : ConstrainedRobot
    controller : Controller
        Any controller of the interface; its reference must be constant around ``t``.
    t : float
        The instant of the linearization.
    alpha : sequence of float, optional
        True plant parameters (default ``robot.nominal``).
    q : sequence of float, optional
        Starting guess of the equilibrium configuration (default the reference's ``q_d(t)``).
    z : sequence of float, optional
        Starting guess of the controller state (default ``initial_state``).
    step : float, optional
        Relative step of the central differences (default 1e-6; the Richardson pair
        uses ``step`` and ``step / 2``).  It must keep the perturbed states inside the
        region where the law is smooth: for the sliding-mode law inside the boundary layer
        of the paper's arm, steps of 1e-4 and more cross the layer's edge and give wrong
        poles, 3e-7 to 3e-6 agree to 1e-5.

    Returns
    -------
    LinearizedLoop

    Raises
    ------
    ArgumentError
        A nonpositive ``step``; a controller without ``reference`` when ``q`` is not given.
    SimulationError, AlgebraicLoopError
        The closed loop cannot be evaluated near the point.

    Notes
    -----
    See the module notes.  Central differences with Richardson extrapolation,
    ``(4 D(h/2) - D(h)) / 3``, have a truncation error ``O(h^4)`` (Dahlquist and Bjorck
    1974); the step is relative to ``1 + |w_j|`` of each coordinate.

    References
    ----------
    G. Dahlquist, A. Bjorck, *Numerical Methods*, Prentice Hall, 1974, Sec. 7.2
    (Richardson extrapolation).  H. K. Khalil, *Nonlinear Systems*, 3rd ed., 2002,
    Sec. 4.3.

    Examples
    --------
    >>> from sliding import paper, linearized_closed_loop
    >>> robot = paper.robot()
    >>> lin = linearized_closed_loop(robot, paper.controller(robot), t=4.0,
    ...                              alpha=paper.ALPHA_TRUE)
    >>> [round(float(p.real), 4) for p in lin.poles]
    [-0.0832, -39.3753, -1644.1018]
    """
    from scipy.optimize import least_squares

    from .plant import ClosedLoop

    require_robot(robot)
    t = as_real(t, "t")
    h0 = as_positive(step, "step")
    loop = ClosedLoop(robot, controller, alpha=alpha)
    n, nz = robot.n, loop.nz
    i1 = np.asarray(robot._i1)
    k = i1.size
    if q is None:
        ref = getattr(controller, "reference", None)
        if ref is None:
            raise ArgumentError("give q (the controller has no reference)")
        q = ref(t).q
    q = np.asarray(q, dtype=float)
    z0 = (
        np.asarray(controller.initial_state(t, q, np.zeros(n)), dtype=float).ravel()
        if z is None
        else np.asarray(z, dtype=float).ravel()
    )
    guess = [q.copy()]

    def full_state(w):
        qq = robot.complete(w[:k], guess=guess[0])
        L = robot.L(qq)
        return np.concatenate((qq, L @ w[k : 2 * k], w[2 * k :]))

    def F(w):
        y = full_state(w)
        dy = loop(t, y)
        return np.concatenate((dy[:n][i1], dy[n : 2 * n][i1], dy[2 * n : 2 * n + nz]))

    w0 = np.concatenate((q[i1], np.zeros(k), z0))
    sol = least_squares(F, w0, xtol=1e-15, ftol=1e-15, gtol=1e-15)
    w = sol.x
    guess[0] = full_state(w)[:n]
    dim = w.size

    def central(h):
        Jm = np.empty((dim, dim))
        for j in range(dim):
            hj = h * (1.0 + abs(w[j]))
            wp, wm = w.copy(), w.copy()
            wp[j] += hj
            wm[j] -= hj
            Jm[:, j] = (F(wp) - F(wm)) / (2.0 * hj)
        return Jm

    Jac = (4.0 * central(h0 / 2.0) - central(h0)) / 3.0
    ev = np.linalg.eigvals(Jac)
    ev = ev[np.argsort(-ev.real, kind="stable")]
    y = full_state(w)
    lam = np.asarray(loop.signals(t, y)["lam"], dtype=float)
    res = float(np.max(np.abs(F(w)))) / (1.0 + float(np.max(np.abs(w))))
    return LinearizedLoop(
        q=y[:n].copy(), z=w[2 * k :].copy(), lam=lam, jacobian=Jac, poles=ev, residual=res
    )


def dominant_poles(poles, count=2):
    """The ``count`` poles closest to the imaginary axis (largest real part), slowest first.

    Parameters
    ----------
    poles : sequence of complex
    count : int, optional
        How many (default 2).

    Returns
    -------
    ndarray of complex

    Raises
    ------
    ArgumentError
        ``count`` not a positive integer.

    References
    ----------
    G. F. Franklin, J. D. Powell, A. Emami-Naeini, *Feedback Control of Dynamic Systems*,
    Sec. 3.5 (dominant poles).

    Examples
    --------
    >>> from sliding import dominant_poles
    >>> dominant_poles([-60, -30, -50, -10], 2).real.tolist()
    [-10.0, -30.0]
    """
    if not isinstance(count, int | np.integer) or count < 1:
        raise ArgumentError(f"count must be a positive integer, got {count!r}")
    p = np.asarray(poles, dtype=complex).ravel()
    return p[np.argsort(-p.real, kind="stable")][:count]
