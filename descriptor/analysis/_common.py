"""Helpers of the system-level wrappers of :mod:`descriptor.analysis` (private to the
package): the matrices of a system, its timebase, the stability region and the problem of a
controllability (or, on the dual, observability) question.
"""

import functools
import math
from dataclasses import dataclass

import numpy as np

from .._coerce import as_descriptor
from .._validation import nonnegative_number
from ..exceptions import ArgumentError
from ..pencil._scaling import time_scale
from ..pencil.controllability import uncontrollable_modes
from ..pencil.regularity import check_regular
from ..tolerance import EPS, default_rtol, rank_tolerance

__all__ = [
    "DEFAULT_OFFSET",
    "matrices",
    "is_discrete",
    "unstable_mask",
    "check_offset",
    "unit_exponent",
    "mode_floor",
    "CtrbProblem",
    "prepare_ctrb",
    "system_only",
]

#: Default stability-boundary offset ``beta``.  Discrete time: a mode is stable when
#: ``|lambda| < 1 - beta`` (DescriptorSystems.jl's ``sqrt(eps)``, ``isstable``).  Continuous
#: time, the default is relative (an absolute offset would depend on the time unit): stable
#: when ``Re lambda < -(beta |lambda| + floor)``, ``floor = RTOL_FACTOR n eps ||A||_1 /
#: ||E||_1`` the eigenvalue resolution of the problem; both terms scale with the time unit.
#: A user's ``offset`` is absolute (``Re lambda < -offset``), in the units of the data.
DEFAULT_OFFSET = math.sqrt(EPS)


def matrices(sys):
    """``A, B, C, D, E`` of a system as float arrays."""
    A, B, C, D, E = sys.A, sys.B, sys.C, sys.D, sys.E
    return (np.asarray(M, dtype=float) for M in (A, B, C, D, E))


def is_discrete(sys):
    """True for a discrete-time system (``dt`` True or positive; ``None`` is continuous)."""
    return bool(sys.isdtime(strict=True))


def unstable_mask(eigs, discrete, offset, floor=0.0):
    """Boolean mask of the modes that are not strictly inside the stability region.

    ``offset`` is a float (absolute: ``Re lambda >= -offset`` is unstable) or None for
    the relative default (``Re lambda >= -(DEFAULT_OFFSET |lambda| + floor)``, see
    :data:`DEFAULT_OFFSET`; ``floor`` the problem's resolution, :func:`mode_floor`).
    """
    eigs = np.asarray(eigs, dtype=complex)
    if discrete:
        return np.abs(eigs) >= 1.0 - (DEFAULT_OFFSET if offset is None else offset)
    if offset is None:
        return eigs.real >= -(DEFAULT_OFFSET * np.abs(eigs) + floor)
    return eigs.real >= -offset


def mode_floor(A, E):
    """``RTOL_FACTOR n eps ||A||_1 / ||E||_1``: the resolution of the finite eigenvalues of
    ``sE - A`` at the problem's own scale (0 without finite eigenvalues)."""
    A, E = np.asarray(A), np.asarray(E)
    # 1- and inf-norms: the same floor for a problem and its dual (transposed) data
    nE = max(float(np.linalg.norm(E, 1)), float(np.linalg.norm(E, np.inf))) if E.size else 0.0
    if nE == 0.0:
        return 0.0
    nA = max(float(np.linalg.norm(A, 1)), float(np.linalg.norm(A, np.inf))) if A.size else 0.0
    return default_rtol(A.shape[0]) * nA / nE


def check_offset(offset):
    """None (the relative default, see :data:`DEFAULT_OFFSET`) or a checked number."""
    return None if offset is None else nonnegative_number(offset, "offset")


def unit_exponent(M, A, E, atol=None):
    """``k`` with ``||M 2^k||_1`` in ``(s/2, s]``, ``s = max(||A||_1, ||E||_1)`` (0 for zero
    data or a user ``atol``, which is absolute in the units of the data).

    Scaling the inputs ``B`` (or the outputs ``C``) by a power of two is exact and changes
    no controllability (observability) property, so the rank decisions on ``[sE - A, B]``
    are made on ``B 2^k``: they do not depend on the units of the inputs (outputs), and a
    large ``B`` does not raise the threshold of the decisions on ``sE - A``.
    """
    if atol is not None and float(atol) > 0:
        return 0
    M = np.asarray(M)
    norm = float(np.linalg.norm(M, 1)) if M.size else 0.0
    scale = max(
        float(np.linalg.norm(np.asarray(A), 1)) if np.size(A) else 0.0,
        float(np.linalg.norm(np.asarray(E), 1)) if np.size(E) else 0.0,
    )
    if norm == 0.0 or scale == 0.0 or not np.isfinite(norm):
        return 0
    return int(np.floor(np.log2(scale / norm)))


@dataclass(frozen=True, eq=False)
class CtrbProblem:
    """The data of a controllability question (result of :func:`prepare_ctrb`).

    ``A`` is the time-normalized ``c A`` (``c = time_scale``, a power of two; 1 for an
    explicit tolerance), ``B`` the input matrix scaled by a power of two to the scale of
    ``(c A, E)`` (for observability: the dual data ``(c A^T, E^T, C^T 2^k)``); ``tol``
    decides the ranks of ``[sE - c A, B]``, ``pencil_tol`` those of ``sE - c A`` alone.
    """

    sys: object
    A: np.ndarray
    E: np.ndarray
    B: np.ndarray
    tol: float
    pencil_tol: float
    time_scale: float = 1.0

    @property
    def user_A(self):
        """``A`` in the units of the data (``A / time_scale``, exact)."""
        return self.A / self.time_scale

    def modes(self, what):
        """The uncontrollable finite modes, in the units of the data."""
        modes = uncontrollable_modes(self.A, self.E, self.B, self.tol, what, self.pencil_tol)
        return modes / self.time_scale


def prepare_ctrb(sys, atol, rtol, what, dual=False, check=False):
    """The :class:`CtrbProblem` of a controllability question (or, ``dual``, of the
    observability question on ``(A^T, E^T, C^T)``).

    With the default tolerance the decisions are made in the time-normalized unit:
    ``A -> c A`` with ``c = ||E||_1 / ||A||_1`` a power of two
    (:func:`~descriptor.pencil._scaling.time_normalization`), so that a decision on ``E``
    is relative to ``E`` and one on ``A`` relative to ``A`` in every unit of time; the
    modes are divided by ``c`` again.  ``B`` (``C^T``) is then scaled by ``2^k``
    (:func:`unit_exponent`); ``tol`` is the threshold of ``c A, E`` and the scaled ``B``
    (``C``), computed on the original orientation (the transposition changes 1-norms), and
    ``pencil_tol = rank_tolerance(c A, E)`` decides the regularity and the finite/infinite
    split of ``sE - A`` alone.  Every step is exact (powers of two), so no verdict depends
    on the units of time, inputs or outputs.
    """
    sys = as_descriptor(sys, what)
    A, B, C, _, E = matrices(sys)
    c = time_scale(A, E, atol, rtol)
    if c != 1.0:
        A = c * A
    M = C if dual else B
    M = np.ldexp(M, unit_exponent(M, A, E, atol))
    tol = rank_tolerance(A, E, M, atol=atol, rtol=rtol)
    pencil_tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    if dual:
        A, E, B = A.T, E.T, M.T
    else:
        B = M
    if check:
        check_regular(A, E, pencil_tol, what)
    return CtrbProblem(sys, A, E, B, tol, pencil_tol, float(c))


def system_only(system_function):
    """Decorate ``system_function(sys, ...)`` so that a pair of matrices given instead of a
    system raises an :class:`ArgumentError` that names the pencil function to call."""

    @functools.wraps(system_function)
    def wrapper(sys, *matrices, **keywords):
        if matrices:
            name = system_function.__name__
            raise ArgumentError(
                f"{name} takes one system, {name}(sys), got {1 + len(matrices)} positional "
                f"arguments; for the pencil of two matrices use "
                f"descriptor.pencil_structure(A, E)" + (".index" if name == "index" else "")
            )
        return system_function(sys, **keywords)

    return wrapper
