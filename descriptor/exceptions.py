"""Error and warning types of the :mod:`descriptor` package.

Every error raised on purpose by the package is an instance of :class:`DescriptorError`
and of one of the standard Python / NumPy error types, so that generic handlers
(``except ValueError``, ``except numpy.linalg.LinAlgError``) keep working.

========================================  ===============================================
error                                     raised when
========================================  ===============================================
:class:`DimensionError`                   matrices of incompatible shapes are combined
:class:`NonFiniteError`                   data contain NaN or Inf
:class:`ComplexDataError`                 complex data are given where real data are needed
:class:`ArgumentError`                    an argument has the wrong type or value
:class:`TimebaseError`                    continuous and discrete systems (or two sampling
                                          times) are mixed
:class:`SingularPencilError`              a regular pencil is needed and the pencil is
                                          singular (carries the normal rank)
:class:`ImpulsiveSystemError`             a proper (impulse-free) system is needed
:class:`NotInvertibleError`               a system inverse is requested that does not exist
:class:`InfeasiblePlacementError`         requested closed-loop poles cannot be assigned
:class:`InconsistentInitialStateError`    an initial state violates the algebraic equations
                                          where a consistent one is required
:class:`InputDerivativeError`             the input samples lack the derivatives that the
                                          response of a higher-index system needs
:class:`ModelFileError`                   a model file cannot be read
:class:`SlycotError`                      a SLICOT routine reports a numerical failure
:class:`IllPosedError`                    a structural decision is ill-posed at the rank
                                          tolerance (perturbations below the threshold
                                          change the answer)
:class:`UnsupportedOperationError`        a python-control function that cannot take a
                                          descriptor system (it would ignore ``E``)
:class:`UnsupportedAttributeError`        the same, raised on reading an attribute (also
                                          an ``AttributeError``: ``hasattr`` is False)
========================================  ===============================================
"""

from numpy.linalg import LinAlgError

__all__ = [
    "DescriptorError",
    "DimensionError",
    "NonFiniteError",
    "ComplexDataError",
    "ArgumentError",
    "TimebaseError",
    "SingularPencilError",
    "ImpulsiveSystemError",
    "NotInvertibleError",
    "InfeasiblePlacementError",
    "InconsistentInitialStateError",
    "InputDerivativeError",
    "ModelFileError",
    "SlycotError",
    "IllPosedError",
    "RiccatiError",
    "UnsupportedOperationError",
    "UnsupportedAttributeError",
    "DescriptorWarning",
    "IllConditionedWarning",
    "InfiniteNormWarning",
]


class DescriptorError(Exception):
    """Base class of all errors raised on purpose by :mod:`descriptor`."""


class DimensionError(DescriptorError, ValueError):
    """Matrices or signals of incompatible shapes."""


class NonFiniteError(DescriptorError, ValueError):
    """Data containing NaN or Inf."""


class ComplexDataError(DescriptorError, ValueError):
    """Complex data where real data are required."""


class ArgumentError(DescriptorError, ValueError):
    """An argument of the wrong type or value."""


class TimebaseError(DescriptorError, ValueError):
    """Continuous- and discrete-time systems, or different sampling times, mixed."""


class SingularPencilError(DescriptorError, LinAlgError):
    """A regular pencil is required but ``det(sE - A)`` vanishes identically.

    Attributes
    ----------
    normal_rank : int or None
        The normal rank of the pencil, when it is known.
    size : int or None
        The number of rows (= columns) of the pencil.
    """

    def __init__(self, message, *, normal_rank=None, size=None):
        super().__init__(message)
        self.normal_rank = normal_rank
        self.size = size


class ImpulsiveSystemError(DescriptorError, ValueError):
    """A proper (impulse-free, index <= 1) system is required."""


class NotInvertibleError(DescriptorError, ValueError):
    """The requested inverse system does not exist."""


class InfeasiblePlacementError(DescriptorError, ValueError):
    """The requested closed-loop poles cannot be assigned.

    Attributes
    ----------
    uncontrollable : numpy.ndarray
        Finite open-loop eigenvalues that no feedback can move (may be empty).
    reason : str
        A short machine-readable reason, such as ``"not_r_controllable"``,
        ``"not_impulse_controllable"``, ``"rank_EB_deficient"``, ``"wrong_number_of_poles"``
        or ``"not_self_conjugate"``.
    """

    def __init__(self, message, *, reason="", uncontrollable=()):
        super().__init__(message)
        import numpy as np

        self.reason = reason
        self.uncontrollable = np.asarray(uncontrollable, dtype=complex)


class InconsistentInitialStateError(DescriptorError, ValueError):
    """An initial state that violates the algebraic part of the system."""


class InputDerivativeError(DescriptorError, ValueError):
    """The input lacks the derivatives that the response of a high-index system needs."""


class ModelFileError(DescriptorError, ValueError):
    """A model file that cannot be read or has malformed content."""


class SlycotError(DescriptorError, LinAlgError):
    """A SLICOT routine (called through slycot) reported a numerical failure."""


class RiccatiError(DescriptorError, LinAlgError):
    """An optimal control or estimation problem without a (stabilizing) solution.

    ``numpy.linalg.LinAlgError`` (and so ``ValueError``) too.

    Attributes
    ----------
    reason : str
        ``"R_not_positive_definite"``, ``"not_impulse_controllable"``,
        ``"not_stabilizable"``, ``"reduced_R_not_positive_definite"`` (the cost does not
        weigh the variables that the algebraic equations turn into inputs),
        ``"no_stabilizing_solution"`` or ``"inaccurate"``; for the estimation problems the
        duals ``"RN_not_positive_definite"``, ``"not_impulse_observable"``,
        ``"not_detectable"``.
    uncontrollable : numpy.ndarray
        The unstable uncontrollable (or, for estimation, unobservable) finite modes, for
        ``reason="not_stabilizable"`` / ``"not_detectable"``.
    """

    def __init__(self, message, *, reason="", uncontrollable=()):
        import numpy as np

        super().__init__(message)
        self.reason = reason
        self.uncontrollable = np.asarray(uncontrollable, dtype=complex)


class IllPosedError(DescriptorError, LinAlgError):
    """A structural decision that is ill-posed at the rank tolerance.

    Raised when perturbations of the data smaller than the threshold of the tolerance
    policy change the answer so much that no meaningful result can be returned (for
    example finite eigenvalues so close to infinity that a transfer matrix cannot be split
    into its proper and polynomial parts).  The message names the quantity and the
    threshold.
    """


class UnsupportedOperationError(DescriptorError, TypeError):
    """A python-control operation that cannot take a descriptor system.

    Raised when a python-control function is given a descriptor system where it handles
    ``StateSpace`` and ``TransferFunction`` objects only and would ignore ``E`` (its time
    responses, conversions, ``lqr``, the nonlinear interconnection of ``control.feedback``
    and ``control.interconnect`` with a ``StateSpace`` or ``TransferFunction`` first, ...).
    The message names the python-control function and the function of :mod:`descriptor` to
    call instead.  Raised on reading an attribute, it is an
    :class:`UnsupportedAttributeError`.
    """


class UnsupportedAttributeError(UnsupportedOperationError, AttributeError):
    """An :class:`UnsupportedOperationError` raised on reading an attribute that only
    python-control's own classes have (``_isstatic``-like hooks, ``plot_phase``,
    ``params``): an ``AttributeError`` too, so ``hasattr`` is False as for a missing
    attribute."""


class DescriptorWarning(UserWarning):
    """Base class of the warnings of :mod:`descriptor`."""


class IllConditionedWarning(DescriptorWarning):
    """A result that is usable but computed from ill-conditioned data."""


class InfiniteNormWarning(DescriptorWarning):
    """A system norm is infinite; the message says why (polynomial part, pole on the
    stability boundary, unstable poles, or a nonzero ``G(inf)`` for the H2 norm)."""
