"""Sums and products of descriptor systems and the operators of
:class:`~descriptor.DescriptorStateSpace` (shared by :mod:`descriptor.system` and
:mod:`descriptor.interconnect`).

:func:`binary` implements ``+``, ``-``, ``*`` and ``/`` of a descriptor system with another
system, an array or a scalar (:func:`as_operand`), with python-control's broadcasting of
SISO operands and timebases (:func:`common_dt`); the realizations are those listed in
:mod:`descriptor.interconnect`.
"""

import numbers

import numpy as np
from control import (
    FrequencyResponseData,
    InputOutputSystem,
    StateSpace,
    TransferFunction,
    common_timebase,
)

from ._validation import system_data
from .exceptions import ArgumentError, DimensionError, TimebaseError
from .system import DescriptorStateSpace, dss

__all__ = [
    "as_operand",
    "require",
    "common_dt",
    "new_system",
    "identity",
    "blkdiag",
    "kron_identity",
    "system_sum",
    "system_product",
    "binary",
]


# ---------------------------------------------------------------------- conversion
def as_operand(obj):
    """``obj`` as a DescriptorStateSpace, or None when the type is not supported."""
    if isinstance(obj, DescriptorStateSpace):
        return obj
    if isinstance(obj, (StateSpace, TransferFunction)):
        return dss(obj)
    if isinstance(obj, (bool, np.bool_)):
        return None
    if isinstance(obj, (numbers.Number, np.number)) or (
        isinstance(obj, np.ndarray) and obj.dtype != object
    ):
        D = np.atleast_2d(np.asarray(obj))
        if D.ndim != 2:
            raise DimensionError(f"a gain must be a scalar or a 2-D array, got shape {D.shape}")
        A, B, C, D, E = system_data([], [], [], D, [])
        return DescriptorStateSpace._from_arrays(A, B, C, D, E, None, check_regular=False)
    return None


def require(obj, role):
    sys = as_operand(obj)
    if sys is None:
        raise ArgumentError(
            f"{role} must be a DescriptorStateSpace, control.StateSpace, "
            f"control.TransferFunction, array or scalar, got {type(obj).__name__}"
        )
    return sys


def common_dt(*systems):
    dt = systems[0].dt
    for sys in systems[1:]:
        try:
            dt = common_timebase(dt, sys.dt)
        except ValueError:
            raise TimebaseError(
                f"cannot interconnect systems with timebases dt={dt!r} and dt={sys.dt!r} "
                "(0 is continuous time, True or a positive number discrete time)"
            ) from None
    return dt


def new_system(A, B, C, D, E, dt, *, check_regular=False, atol=None, rtol=None):
    return DescriptorStateSpace._from_arrays(
        A, B, C, D, E, dt, check_regular=check_regular, atol=atol, rtol=rtol
    )


def identity(m, dt=None):
    """The static gain ``I_m``."""
    z = np.zeros((0, 0))
    return new_system(z, np.zeros((0, m)), np.zeros((m, 0)), np.eye(m), z, dt)


def blkdiag(*mats):
    rows = sum(M.shape[0] for M in mats)
    cols = sum(M.shape[1] for M in mats)
    out = np.zeros((rows, cols))
    r = c = 0
    for M in mats:
        out[r : r + M.shape[0], c : c + M.shape[1]] = M
        r += M.shape[0]
        c += M.shape[1]
    return out


def kron_identity(G, q):
    """``G ⊗ I_q`` for a SISO system ``G`` (``q`` copies on the diagonal)."""
    if q == 1:
        return G
    I = np.eye(q)
    A, B, C, D, E = G._data()
    return new_system(
        np.kron(I, A), np.kron(I, B), np.kron(I, C), np.kron(I, D), np.kron(I, E), G.dt
    )


def _broadcast(G, p, m):
    """A SISO ``G`` applied to every entry: ``G * ones((p, m))`` with ``n`` states."""
    A, B, C, D, E = G._data()
    return new_system(A, B @ np.ones((1, m)), np.ones((p, 1)) @ C, D * np.ones((p, m)), E, G.dt)


# ---------------------------------------------------------------------- sums and products
def system_sum(G1, G2):
    if G1.issiso() and not G2.issiso():
        G1 = _broadcast(G1, *G2.shape)
    elif G2.issiso() and not G1.issiso():
        G2 = _broadcast(G2, *G1.shape)
    if G1.shape != G2.shape:
        raise DimensionError(
            f"cannot add systems of shapes (outputs, inputs) {G1.shape} and {G2.shape}"
        )
    dt = common_dt(G1, G2)
    A1, B1, C1, D1, E1 = G1._data()
    A2, B2, C2, D2, E2 = G2._data()
    return new_system(
        blkdiag(A1, A2), np.vstack([B1, B2]), np.hstack([C1, C2]), D1 + D2, blkdiag(E1, E2), dt
    )


def system_product(G1, G2):
    """``G1 * G2``: the output of ``G2`` drives ``G1``."""
    if G1.issiso() and not G2.issiso():
        if G1.nstates and G2.nstates == 0 and G2.ninputs < G2.noutputs:
            return system_product(G2, kron_identity(G1, G2.ninputs))  # g K = K (g I_m)
        G1 = kron_identity(G1, G2.noutputs)
    elif G2.issiso() and not G1.issiso():
        if G2.nstates and G1.nstates == 0 and G1.noutputs < G1.ninputs:
            return system_product(kron_identity(G2, G1.noutputs), G1)  # K g = (g I_p) K
        G2 = kron_identity(G2, G1.ninputs)
    if G1.ninputs != G2.noutputs:
        raise DimensionError(
            f"cannot multiply: the left factor has {G1.ninputs} inputs, the right factor "
            f"{G2.noutputs} outputs"
        )
    dt = common_dt(G1, G2)
    A1, B1, C1, D1, E1 = G1._data()
    A2, B2, C2, D2, E2 = G2._data()
    n1, n2 = A1.shape[0], A2.shape[0]
    A = np.block([[A2, np.zeros((n2, n1))], [B1 @ C2, A1]])
    return new_system(
        A, np.vstack([B2, B1 @ D2]), np.hstack([D1 @ C2, C1]), D1 @ D2, blkdiag(E2, E1), dt
    )


def binary(op, left, right):
    """The operators of DescriptorStateSpace; NotImplemented for foreign types."""
    G1, G2 = as_operand(left), as_operand(right)
    if G1 is None or G2 is None:
        other = right if G2 is None else left
        if isinstance(other, InputOutputSystem) and not isinstance(other, FrequencyResponseData):
            # a NonlinearIOSystem would try to treat the descriptor system as its own kind
            raise ArgumentError(
                f"a DescriptorStateSpace cannot be combined with a {type(other).__name__}; "
                "supported: DescriptorStateSpace, StateSpace, TransferFunction, "
                "FrequencyResponseData, arrays and scalars"
            )
        return NotImplemented  # e.g. FrequencyResponseData: its reflected method runs
    if op == "add":
        return system_sum(G1, G2)
    if op == "sub":
        return system_sum(G1, -G2)
    if op == "mul":
        return system_product(G1, G2)
    if op == "div":
        from .interconnect import inv

        return system_product(G1, inv(G2))  # a SISO inverse is promoted to g^-1 I by system_product
    raise AssertionError(op)  # pragma: no cover
