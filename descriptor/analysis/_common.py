"""Helpers of the system-level wrappers of :mod:`descriptor.analysis` (private to the
package): the matrices of a system, its timebase, the stability region and the problem of a
controllability (or, on the dual, observability) question.
"""

import math

import numpy as np

from .._coerce import as_descriptor
from .._validation import nonnegative_number
from ..pencil.regularity import check_regular
from ..tolerance import EPS, rank_tolerance

__all__ = [
    "DEFAULT_OFFSET",
    "matrices",
    "is_discrete",
    "unstable_mask",
    "check_offset",
    "prepare_ctrb",
]

#: Default stability-boundary offset: a finite mode ``lambda`` is stable when
#: ``Re lambda < -offset`` (continuous time) or ``|lambda| < 1 - offset`` (discrete time).
#: The value ``sqrt(eps)`` is that of DescriptorSystems.jl (``isstable``, ``gpoleinfo``).
DEFAULT_OFFSET = math.sqrt(EPS)


def matrices(sys):
    """``A, B, C, D, E`` of a system as float arrays."""
    A, B, C, D, E = sys.A, sys.B, sys.C, sys.D, sys.E
    return (np.asarray(M, dtype=float) for M in (A, B, C, D, E))


def is_discrete(sys):
    """True for a discrete-time system (``dt`` True or positive; ``None`` is continuous)."""
    return bool(sys.isdtime(strict=True))


def unstable_mask(eigs, discrete, offset):
    """Boolean mask of the modes that are not strictly inside the stability region."""
    eigs = np.asarray(eigs, dtype=complex)
    if discrete:
        return np.abs(eigs) >= 1.0 - offset
    return eigs.real >= -offset


def check_offset(offset):
    return DEFAULT_OFFSET if offset is None else nonnegative_number(offset, "offset")


def prepare_ctrb(sys, atol, rtol, what, dual=False, check=False):
    sys = as_descriptor(sys, what)
    A, B, C, _, E = matrices(sys)
    if dual:
        A, E, B = A.T, E.T, C.T
    # the tolerance is that of the original data (transposition changes the 1-norm)
    tol = rank_tolerance(sys.A, sys.E, sys.C if dual else sys.B, atol=atol, rtol=rtol)
    if check:
        check_regular(A, E, tol, what)
    return sys, A, E, B, tol
