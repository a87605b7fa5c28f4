"""A sliding-mode variant with a separate force loop through the constraint-force channel.

Why the paper's law cannot drive both errors to zero (erratum 9)
----------------------------------------------------------------
The surface ``s1 = e_m' + Lambda1 e_m + Lambda2 e_f`` is one relation between the motion
error and the accumulated force error; ``s1 -> 0`` leaves the slow mode
``e_m' = -Lambda1 e_m - Lambda2 e_f`` in which the force error is traded against the
position.  The contact force is fixed algebraically by the torques and nothing in the law
acts on it directly.

The fix: the channel ``J^T``
----------------------------
Write the torque as ``u = u_bar + J(q)^T v``.  In (14) the term ``J^T v`` adds to
``J^T lambda``: the plant sees ``D L q1'' + B1 q1' + G = u_bar + J^T (lambda + v)``, so its
motion is that of ``u_bar`` alone (premultiply by ``L^T``: ``L^T J^T = 0``, Property 5) and
the multiplier is ``lambda = lambda_bar(u_bar) - v`` *exactly*, for any inertia
(``-(J D^-1 J^T)^-1 J D^-1 J^T = -I``).  With the integral force loop

.. math::

    v = k_f \\xi, \\qquad \\dot\\xi = \\lambda - \\lambda_d
    \\quad\\Longrightarrow\\quad
    \\dot\\xi = -k_f \\xi + (\\lambda_{\\bar u} - \\lambda_d),

the force error ``lambda - lambda_d = xi'`` decays with the rate ``k_f`` whatever the
motion torques do (for slowly varying ``lambda_bar - lambda_d``), and the motion is
untouched.  ``u_bar`` is the paper's law with ``Lambda2 = 0`` (the surface is then the pure
motion surface ``s1 = e_m' + Lambda1 e_m``, so ``e_m -> 0`` on it): the motion and the force
are controlled by separate channels.  The loop uses the integrator state, not the current
force, so it adds no algebraic loop.  (The sign matters: ``v = -k_f xi`` would give
``xi' = +k_f xi + ...``, unstable.)

References
----------
N. H. McClamroch and D. Wang, IEEE Trans. Autom. Control 33 (1988) 419-426 (the
decomposition of the torque into a motion part and a ``J^T`` part that sets the force).
"""

import numpy as np

from ._numerics import as_positive, as_vector
from .exceptions import ArgumentError
from .reference import check_reference

__all__ = ["ForceLoopSlidingController"]


class ForceLoopSlidingController:
    """A sliding-mode controller plus an integral force loop through ``J^T``.

    Parameters
    ----------
    smc : SlidingModeController
        The motion part ``u_bar`` (build it with ``Lambda2=0`` for the decoupled law; a
        nonzero ``Lambda2`` is allowed and then keeps the paper's surface).
    k_f : float or sequence of float
        Integral gain(s) of the force loop (1/s, positive): the rate at which the force
        error decays.

    Raises
    ------
    ArgumentError
        ``smc`` is not a :class:`~sliding.controller.SlidingModeController` (or another
        controller with ``update``, ``robot`` and ``reference``); ``k_f`` not positive.
    DimensionError, NonFiniteError
        ``k_f`` of the wrong length (one gain per constraint) or with NaN or Inf.

    Notes
    -----
    ``u = u_bar(t, q, q', lambda, z_smc) + k_f J(q)^T xi``, ``xi' = lambda - lambda_d``; the
    state is ``(z_smc, xi)``, ``xi(0) = 0``.  See the module notes for the derivation.

    References
    ----------
    N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
    robots", IEEE Trans. Autom. Control 33 (1988) 419-426 (a motion part and a ``J^T``
    part that sets the force).
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section III (the motion part) and erratum 9 (why the force needs its own loop).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper, ForceLoopSlidingController
    >>> robot = paper.robot()
    >>> ctrl = ForceLoopSlidingController(paper.controller(robot, Lambda2=0.0), k_f=50.0)
    >>> q0, dq0 = robot.operating_point, np.zeros(2)
    >>> z0 = ctrl.initial_state(0.0, q0, dq0)
    >>> ctrl.output(0.0, q0, dq0, np.zeros(1), z0).shape, ctrl.n_states
    ((2,), 2)
    """

    def __init__(self, smc, *, k_f):
        missing = [a for a in ("update", "robot", "reference", "n_states") if not hasattr(smc, a)]
        if missing:
            raise ArgumentError(
                f"smc must be a SlidingModeController (it has no {', '.join(missing)}), got "
                f"{type(smc).__name__}"
            )
        check_reference(smc.robot, smc.reference)
        self.smc = smc
        self.robot = smc.robot
        self.reference = smc.reference
        m = self.robot.m
        if np.ndim(k_f) == 0:
            kf = np.full(m, as_positive(k_f, "k_f"))
        else:
            kf = as_vector(k_f, m, "k_f")
        if np.any(kf <= 0):
            raise ArgumentError(f"k_f must be positive, got {k_f!r}")
        self.k_f = kf
        self._ns = int(smc.n_states)
        self.n_states = self._ns + m
        self.feedthrough = frozenset(smc.feedthrough)

    def initial_state(self, t0, q0, dq0):
        """The sliding-mode state and ``xi(0) = 0``."""
        z = np.asarray(self.smc.initial_state(t0, q0, dq0), dtype=float).ravel()
        return np.concatenate((z, np.zeros(self.robot.m)))

    def update(self, t, q, dq, lam, z, ddq=None):
        """``(u, z', diagnostics)`` from one evaluation."""
        zs, xi = z[: self._ns], z[self._ns :]
        u, dzs, diag = self.smc.update(t, q, dq, lam, zs, ddq)
        J = self.robot._k_psiJ(q)[1]
        u = u + J.T @ (self.k_f * xi)
        dxi = np.asarray(lam, dtype=float) - self.reference(t).lam
        return u, np.concatenate((np.asarray(dzs, dtype=float), dxi)), dict(diag)

    def output(self, t, q, dq, lam, z, ddq=None):
        """Joint torques ``u``."""
        return self.update(t, q, dq, lam, np.asarray(z, dtype=float), ddq)[0]

    __call__ = output

    def state_derivative(self, t, q, dq, lam, z, ddq=None):
        """``(z_smc', lambda - lambda_d)``."""
        return self.update(t, q, dq, lam, np.asarray(z, dtype=float), ddq)[1]

    def diagnostics(self, t, q, dq, lam, z, ddq=None):
        """The sliding-mode diagnostics (``s``, ``e_m``, ``e_f``)."""
        return self.update(t, q, dq, lam, np.asarray(z, dtype=float), ddq)[2]

    def __repr__(self):
        return f"ForceLoopSlidingController(k_f={self.k_f.tolist()}, smc={self.smc!r})"
