"""The shared pieces of the comparison protocol: information tiers and the velocity estimate.

Equal information (:func:`tier_alpha`)
--------------------------------------
Every design of the comparison takes the model it may use as ``alpha_hat``.  Two tiers:

``"bounds_only"``
    The designs know only the box ``0 < alpha_i <= bar alpha_i`` of the paper's bounds
    (:data:`sliding.paper.ALPHA_BOUND`).  A model-based design uses the centre of the box,
    ``alpha_hat = bar alpha / 2``: the point whose largest relative distance to any
    parameter vector of the box is smallest (the Chebyshev centre in the max-norm), so the
    bound ``|alpha_i - hat alpha_i| <= bar alpha_i / 2`` holds for every plant of the box.
    (The sliding-mode law of the paper uses ``hat alpha = 0`` with the bounds ``bar alpha``,
    the same information.)
``"nominal_model"``
    Every design gets the nominal parameters ``alpha_nom``.

Equal sensors (:class:`EstimatedVelocity`)
------------------------------------------
The plant measures ``q`` and the multiplier ``lambda``.  The joint velocity is, by default,
*available to every design* (the paper's law and the PD of :mod:`sliding.pd` read
``q'``): a tachometer or an encoder differentiated fast enough not to matter.  The
alternative, equal for all, wraps every controller in :class:`EstimatedVelocity`: the
controller sees the dirty derivative ``s / (tau s + 1)`` of the measured ``q`` instead of
``q'``.  The sampling (``sample_time``) and the first force reading (``lam0_measured``)
are arguments of :func:`sliding.plant.simulate`, the same for every design; the new
designs expose the reading they assume as ``controller.lam0_measured`` so that the study
passes exactly that value.

References
----------
K. J. Astrom, T. Hagglund, *PID Controllers: Theory, Design, and Tuning*, 2nd ed., ISA,
1995 (the filtered derivative).  B. Siciliano, L. Sciavicco, L. Villani, G. Oriolo,
*Robotics: Modelling, Planning and Control*, Springer, 2009, Sec. 8.6 and Ch. 9 (velocity
from encoders; force control).
"""

import numpy as np

from ._numerics import as_positive, as_vector
from .exceptions import ArgumentError

__all__ = ["INFORMATION_TIERS", "tier_alpha", "EstimatedVelocity"]

#: The information tiers of the comparison protocol.
INFORMATION_TIERS = ("bounds_only", "nominal_model")


def tier_alpha(tier, *, alpha_bound, alpha_nominal=None):
    """The model ``alpha_hat`` a model-based design may use in an information tier.

    Parameters
    ----------
    tier : {"bounds_only", "nominal_model"}
        The tier (see the module notes).
    alpha_bound : sequence of float
        The bounds ``bar alpha_i > 0`` of the box ``0 < alpha_i <= bar alpha_i``.
    alpha_nominal : sequence of float, optional
        The nominal parameters (required for ``"nominal_model"``).

    Returns
    -------
    ndarray
        ``bar alpha / 2`` (bounds only) or ``alpha_nominal``.

    Raises
    ------
    ArgumentError
        Unknown tier; nonpositive bounds; ``"nominal_model"`` without ``alpha_nominal``.
    DimensionError, NonFiniteError
        ``alpha_nominal`` of another length than ``alpha_bound``, NaN or Inf.

    Notes
    -----
    The centre of the box minimizes ``max_i |alpha_i - hat alpha_i| / bar alpha_i`` over
    the box (value 1/2): the best guaranteed relative error with bounds alone
    (Chebyshev centre of a box, e.g. Boyd and Vandenberghe 2004, Sec. 8.5).

    References
    ----------
    S. Boyd, L. Vandenberghe, *Convex Optimization*, Cambridge University Press, 2004,
    Sec. 8.5 (Chebyshev centre).

    Examples
    --------
    >>> from sliding import paper, tier_alpha
    >>> tier_alpha("bounds_only", alpha_bound=paper.ALPHA_BOUND).tolist()
    [0.5, 0.25, 0.25]
    >>> tier_alpha("nominal_model", alpha_bound=paper.ALPHA_BOUND,
    ...            alpha_nominal=paper.ALPHA_TRUE).tolist()
    [0.8, 0.32, 0.4]
    """
    if tier not in INFORMATION_TIERS:
        raise ArgumentError(f"tier must be one of {INFORMATION_TIERS}, got {tier!r}")
    bound = np.asarray(alpha_bound, dtype=float).ravel()
    bound = as_vector(bound, bound.size, "alpha_bound")
    if bound.size == 0 or np.any(bound <= 0):
        raise ArgumentError(f"alpha_bound must be positive, got {list(alpha_bound)!r}")
    if tier == "bounds_only":
        return bound / 2.0
    if alpha_nominal is None:
        raise ArgumentError("the 'nominal_model' tier needs alpha_nominal")
    return as_vector(alpha_nominal, bound.size, "alpha_nominal")


class EstimatedVelocity:
    """A controller that sees a filtered derivative of ``q`` instead of the velocity ``q'``.

    Parameters
    ----------
    controller : Controller
        Any controller of :mod:`sliding.controller`'s interface.
    tau : float
        Time constant of the filter ``s / (tau s + 1)`` (s, positive).

    Raises
    ------
    ArgumentError
        ``controller`` without the interface or without a ``robot`` attribute; ``tau`` not
        positive.

    Notes
    -----
    State ``(z, w)``, ``w`` of length ``n``: ``tau w' = q - w`` and the estimate
    ``q'_est = (q - w) / tau``, started at ``w(0) = q0 - tau q0'`` (so the estimate starts at
    the true velocity).  The wrapped controller is evaluated with ``q'_est`` in place of
    ``q'``; everything else (force, acceleration, reference) passes through.  In the
    sampled simulation the filter is integrated by forward Euler with the controller's
    states (stable for ``tau > sample_time / 2``).

    References
    ----------
    K. J. Astrom, T. Hagglund, *PID Controllers: Theory, Design, and Tuning*, 2nd ed.,
    Instrument Society of America, 1995 (the filtered derivative).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper, EstimatedVelocity
    >>> robot = paper.robot()
    >>> ctrl = EstimatedVelocity(paper.controller(robot), tau=0.005)
    >>> z0 = ctrl.initial_state(0.0, robot.operating_point, np.zeros(2))
    >>> ctrl.n_states, ctrl.output(0.0, robot.operating_point, np.zeros(2), [0.0], z0).shape
    (3, (2,))
    """

    def __init__(self, controller, *, tau):
        for name in ("initial_state", "output", "state_derivative", "n_states"):
            if not hasattr(controller, name):
                raise ArgumentError(f"controller has no {name}: not a Controller")
        self.controller = controller
        self.tau = as_positive(tau, "tau")
        self.reference = getattr(controller, "reference", None)
        self.robot = getattr(controller, "robot", None)
        self.feedthrough = frozenset(getattr(controller, "feedthrough", frozenset()))
        self._nz = int(controller.n_states)
        if hasattr(controller, "lam0_measured"):
            self.lam0_measured = controller.lam0_measured
        if self.robot is None or not hasattr(self.robot, "n"):
            raise ArgumentError("controller has no robot: the filter needs the number of joints")
        self.n_states = self._nz + int(self.robot.n)

    def initial_state(self, t0, q0, dq0):
        """The wrapped controller's state and ``w(0) = q0 - tau q0'``."""
        q0 = np.asarray(q0, dtype=float)
        dq0 = np.asarray(dq0, dtype=float)
        z = np.asarray(self.controller.initial_state(t0, q0, dq0), dtype=float).ravel()
        return np.concatenate((z, q0 - self.tau * dq0))

    def update(self, t, q, dq, lam, z, ddq=None):
        """``(u, z', diagnostics)`` with the estimated velocity."""
        z = np.asarray(z, dtype=float)
        zc, w = z[: self._nz], z[self._nz :]
        v = (np.asarray(q, dtype=float) - w) / self.tau
        upd = getattr(self.controller, "update", None)
        if upd is not None:
            u, dzc, diag = upd(t, q, v, lam, zc, ddq)
        else:
            u = self.controller.output(t, q, v, lam, zc, ddq)
            dzc = self.controller.state_derivative(t, q, v, lam, zc, ddq)
            diag = {}
        dz = np.concatenate((np.asarray(dzc, dtype=float).ravel(), v))
        return np.asarray(u, dtype=float), dz, dict(diag)

    def output(self, t, q, dq, lam, z, ddq=None):
        """Joint torques of the wrapped controller at the estimated velocity."""
        return self.update(t, q, dq, lam, z, ddq)[0]

    __call__ = output

    def state_derivative(self, t, q, dq, lam, z, ddq=None):
        """``(z', w')``."""
        return self.update(t, q, dq, lam, z, ddq)[1]

    def __repr__(self):
        return f"EstimatedVelocity(tau={self.tau:g}, controller={self.controller!r})"
