"""Error types of the :mod:`sliding` package.

Every error raised on purpose by :mod:`sliding` is an instance of :class:`SlidingError` and
of a standard Python / NumPy error type (``ValueError`` for bad input,
``numpy.linalg.LinAlgError`` for a numerical failure), so that generic handlers keep
working.

========================================  ===============================================
error                                     raised when
========================================  ===============================================
:class:`DimensionError`                   an array has the wrong shape for the robot
:class:`ArgumentError`                    an argument has the wrong type or value
:class:`NonFiniteError`                   data contain NaN or Inf
:class:`ModelError`                       a symbolic robot description is malformed
                                          (unknown symbols, non-symbol coordinates, an
                                          inertia matrix that is not symmetric, ...)
:class:`ParameterLinearityError`          the dynamics are not linear in the declared
                                          parameters (Property 1 fails)
:class:`OffManifoldError`                 a configuration violates the constraint
                                          ``psi(q) = 0`` (or ``J(q) q' = 0``) where a
                                          point on the constraint manifold is required
:class:`SingularPartitionError`           the block ``J2`` of the dependent coordinates is
                                          singular, so ``L = [I; -J2^-1 J1]`` does not exist
:class:`AlgebraicLoopError`               the instantaneous loop between the control law
                                          and the constraint force has no unique solution
:class:`SimulationError`                  the constrained-plant integration fails (solver
                                          failure, singular dynamics, an arithmetic error
                                          in the model's equations); ``reason`` says which
:class:`DivergenceError`                  (a :class:`SimulationError`) the closed loop
                                          diverged: a non-finite state, torque or
                                          multiplier, or joints beyond the divergence limit
:class:`SlidingWarning`                   (warning) the base of the warnings; issued
                                          itself when a simulation starts on another
                                          branch of the constraint than its reference
                                          (:func:`sliding.plant.simulate`)
:class:`AlgebraicLoopWarning`             (warning) the exact force loop met a loop gain
                                          >= 1: its solution may not be unique
========================================  ===============================================
"""

from numpy.linalg import LinAlgError

__all__ = [
    "SlidingError",
    "DimensionError",
    "ArgumentError",
    "NonFiniteError",
    "ModelError",
    "ParameterLinearityError",
    "OffManifoldError",
    "SingularPartitionError",
    "AlgebraicLoopError",
    "SimulationError",
    "DivergenceError",
    "SlidingWarning",
    "AlgebraicLoopWarning",
]


class SlidingError(Exception):
    """Base class of all errors raised on purpose by :mod:`sliding`."""


class DimensionError(SlidingError, ValueError):
    """An array whose shape does not match the robot (``n`` joints, ``m`` constraints)."""


class ArgumentError(SlidingError, ValueError):
    """An argument of the wrong type or value."""


class NonFiniteError(SlidingError, ValueError):
    """Data containing NaN or Inf."""


class ModelError(SlidingError, ValueError):
    """A symbolic robot description that cannot be turned into a model."""


class ParameterLinearityError(ModelError):
    """The dynamics are not linear (homogeneous of degree one) in the declared parameters.

    Attributes
    ----------
    term : str
        Which term fails (``"D[0, 1]"``, ``"G[1]"``, ...).
    parameter : str or None
        The parameter in which the term is not linear, when one can be named.
    """

    def __init__(self, message, *, term="", parameter=None):
        super().__init__(message)
        self.term = term
        self.parameter = parameter


class OffManifoldError(SlidingError, ValueError):
    """A configuration that is not on the constraint manifold.

    Attributes
    ----------
    residual : float
        The largest absolute constraint residual found.
    """

    def __init__(self, message, *, residual=float("nan")):
        super().__init__(message)
        self.residual = residual


class SingularPartitionError(SlidingError, LinAlgError):
    """The dependent-coordinate block ``J2`` of the constraint Jacobian is singular.

    Attributes
    ----------
    dependent : tuple of int
        The dependent coordinates whose Jacobian block is singular.
    """

    def __init__(self, message, *, dependent=()):
        super().__init__(message)
        self.dependent = tuple(dependent)


class AlgebraicLoopError(SlidingError, LinAlgError):
    """The loop ``lambda = Lambda_plant(u(lambda))`` has no unique solution.

    Attributes
    ----------
    t : float
        The time at which the loop could not be solved.
    loop_gain : float
        Spectral radius of the loop Jacobian at the last iterate (``>= 1`` means the loop is
        not a contraction there).
    """

    def __init__(self, message, *, t=float("nan"), loop_gain=float("nan")):
        super().__init__(message)
        self.t = t
        self.loop_gain = loop_gain


class SimulationError(SlidingError, LinAlgError):
    """The integration of the constrained plant failed.

    Attributes
    ----------
    t : float
        The (simulated) time of the failure, s (NaN when unknown).
    reason : str
        ``"integrator"`` (the ODE solver gave up, e.g. step size too small),
        ``"singular_dynamics"`` (the KKT matrix ``[[D, -J^T], [J, 0]]`` is singular),
        ``"arithmetic"`` (the model's equations raised an arithmetic error such as an
        overflow: the state has usually diverged), or, for :class:`DivergenceError`,
        ``"non_finite"`` and ``"limit"``.
    """

    def __init__(self, message, *, t=float("nan"), reason="integrator"):
        super().__init__(message)
        self.t = t
        self.reason = reason


class DivergenceError(SimulationError):
    """The closed loop diverged: a non-finite signal, or joints beyond the divergence limit.

    Attributes
    ----------
    t : float
        The time at which the divergence was detected, s.
    reason : str
        ``"non_finite"`` (NaN or Inf in a state, torque, multiplier or derivative) or
        ``"limit"`` (a joint position or velocity beyond ``divergence_limit`` of
        :func:`sliding.plant.simulate`).
    signal : str
        The signal that diverged: ``"q"``, ``"dq"``, ``"u"``, ``"lambda"``, ``"z"``
        (controller state), ``"z'"`` or ``"state derivative"``.
    value : float
        The largest magnitude of that signal when it was detected (``inf``/``nan`` for
        non-finite data).
    """

    def __init__(self, message, *, t=float("nan"), reason="non_finite", signal="", value=None):
        super().__init__(message, t=t, reason=reason)
        self.signal = signal
        self.value = float("nan") if value is None else float(value)


class SlidingWarning(UserWarning):
    """Base class of the warnings of :mod:`sliding`."""


class AlgebraicLoopWarning(SlidingWarning):
    """The instantaneous force loop had a gain >= 1 somewhere (solution may not be unique)."""
