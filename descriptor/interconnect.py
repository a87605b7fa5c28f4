"""Exact interconnection of descriptor systems.

Every operation here builds a descriptor realization directly from the data of its
operands: no step inverts ``E`` or ``D``, so improper systems, singular feedthrough and
algebraic loops are handled exactly.

Operand types
-------------
``DescriptorStateSpace``, ``control.StateSpace`` (``E = I``), ``control.TransferFunction``
(proper or improper: converted with :func:`descriptor.convert.tf_to_dss`), NumPy arrays
and scalars (static gains, timebase ``None``).  **A descriptor system combined with any
of them gives a** ``DescriptorStateSpace``; the functions of this module return a
``DescriptorStateSpace`` whatever their operands.  With a ``FrequencyResponseData`` the
operators return NotImplemented, so python-control's reflected method evaluates the
descriptor system at the data's frequencies (result: ``FrequencyResponseData``, as for
``StateSpace``); a ``NonlinearIOSystem`` operand raises
:class:`~descriptor.exceptions.ArgumentError`.

One combination cannot work: ``TransferFunction / DescriptorStateSpace``.  python-control's
``TransferFunction.__truediv__`` raises ``TypeError`` for an unknown right operand instead
of returning NotImplemented, so the reflected method never runs; write
``dss(tf) / sys`` or ``tf * sys.inv()``.

Broadcasting follows python-control: in ``+`` and ``-`` a SISO operand is applied to every
entry of a MIMO one (``G * ones((p, m))``); in ``*`` and ``/`` a SISO operand acts as
``G * I``.  Timebases combine by ``control.common_timebase`` (``None`` is compatible with
anything, ``True`` with any positive sampling time); mixing continuous and discrete time
raises :class:`~descriptor.exceptions.TimebaseError`.

Realizations
------------
With ``G_k = (A_k, B_k, C_k, D_k, E_k)``:

* ``G1 + G2``: ``E = diag(E1, E2)``, ``A = diag(A1, A2)``, ``B = [B1; B2]``,
  ``C = [C1, C2]``, ``D = D1 + D2``.
* ``G1 * G2`` (``G2`` first): ``E = diag(E2, E1)``, ``A = [[A2, 0], [B1 C2, A1]]``,
  ``B = [B2; B1 D2]``, ``C = [D1 C2, C1]``, ``D = D1 D2``.
* ``inv(G)``: the system-pencil realization with state ``[x; u]``,
  ``E_i = diag(E, 0)``, ``A_i = [[A, B], [C, D]]``, ``B_i = [0; -I]``, ``C_i = [0, I]``,
  ``D_i = 0``; it is regular exactly when ``G`` is invertible (normal rank of the system
  pencil ``= n + m``).  When ``D`` is well conditioned (``cond(D) <= 100``) the smaller
  realization ``(A - B D^{-1} C, B D^{-1}, -D^{-1} C, D^{-1}, E)`` is used instead.
* ``feedback(G1, G2, sign)`` (``u1 = r + sign * y2``): with ``F = I - sign D2 D1``
  well conditioned (``cond(F) <= 100``) the loop is eliminated as in python-control; else
  the loop variable ``u1`` (or ``y1``, whichever is smaller) is kept as an algebraic state
  in the singular part of ``E``, e.g. for ``u1``:
  ``E = diag(E1, E2, 0)``, ``A = [[A1, 0, B1], [B2 C1, A2, B2 D1],
  [sign D2 C1, sign C2, sign D2 D1 - I]]``, ``B = [0; 0; I]``, ``C = [C1, 0, D1]``.
  The closed loop must be regular (well-posed); otherwise
  :class:`~descriptor.exceptions.SingularPencilError`.

Regularity
----------
The results of ``+``, ``-``, ``*`` (with a regular inverse for ``/``), :func:`series`,
:func:`parallel`, :func:`append`, :func:`negate`, indexing and the conversions of
``StateSpace`` and ``TransferFunction`` operands are regular by construction: their pencils
are block triangular with the regular pencils of the operands on the diagonal, so
``det(sE - A)`` is the product of the operands' determinants.  They are built without a
regularity test.  A feedback loop or an inverse can be singular (``G = s`` in positive unit
feedback with ``1/s``, or a ``G`` of deficient normal rank), so :func:`feedback` and
:func:`inv` test the closed-loop (inverse) pencil once: a certificate first (one SVD of
``s0 E - A`` at a real point, see :class:`~descriptor.system.DescriptorStateSpace`), the
orthogonal staircase of :func:`descriptor.pencil.is_regular` only when it is inconclusive.

References
----------
L. Dai, *Singular Control Systems*, LNCIS 118, Springer (1989), Sec. 1.5 and 2.
A. Varga, DescriptorSystems.jl, "Operations on descriptor systems" (realizations of
sums, products, inverses and feedback of descriptor systems).
"""

import numbers

import numpy as np

from ._arithmetic import (
    blkdiag,
    common_dt,
    kron_identity,
    new_system,
    require,
    system_product,
    system_sum,
)
from .exceptions import (
    ArgumentError,
    DimensionError,
    NotInvertibleError,
    SingularPencilError,
)
from .pencil.regularity import is_regular_pencil

__all__ = ["feedback", "series", "parallel", "append", "inv", "negate"]

#: Largest condition number of ``D`` (inverse) or of ``I - sign D2 D1`` (feedback) for
#: which the loop or the feedthrough is eliminated explicitly; above it the exact
#: descriptor form keeps the loop equations in the singular part of ``E``.
ELIMINATION_COND_LIMIT = 1e2


# ---------------------------------------------------------------------- public functions
def _combine(fname, step, systems, names):
    """Fold ``systems`` left to right with ``step(result, next)``; then apply ``names``."""
    if not systems:
        raise ArgumentError(f"{fname} needs at least one system")
    role = f"every operand of {fname}"
    out = require(systems[0], role)
    for sys in systems[1:]:
        out = step(out, require(sys, role))
    if names:
        out.update_names(**names)
    return out


def series(*systems, **names):
    """Series connection: the product of the transfer matrices, the first system acting first.

    ``series(G1, G2, ..., Gk) = Gk * ... * G2 * G1``: the output of ``G1`` drives ``G2``,
    and so on, as in ``control.series``.  Operands may be descriptor systems,
    ``StateSpace``, ``TransferFunction`` (improper too), arrays or scalars (static gains);
    a SISO operand next to a MIMO one acts as ``g I``.

    Parameters
    ----------
    *systems : DescriptorStateSpace, StateSpace, TransferFunction, array_like or scalar
        Systems in signal-flow order (at least one).
    inputs, outputs, states, name : optional
        Names for the result (keywords, as ``control.series``).

    Returns
    -------
    DescriptorStateSpace
        ``sum n_k`` states; exact (no inversion of ``E`` or ``D``).

    Raises
    ------
    ArgumentError
        No system given, or an operand of an unsupported type.
    DimensionError
        The outputs of one system do not match the inputs of the next.
    TimebaseError
        Continuous- and discrete-time operands, or different sampling times.

    Notes
    -----
    Two factors ``G1 * G2`` (``G2`` first) are realized by ``E = diag(E2, E1)``,
    ``A = [[A2, 0], [B1 C2, A1]]``, ``B = [B2; B1 D2]``, ``C = [D1 C2, C1]``,
    ``D = D1 D2``.  The pencil is block triangular with the operands' pencils on the
    diagonal, so the result is regular (``det(sE - A)`` is the product of the operands'
    determinants) and is built without a rank decision.

    References
    ----------
    python-control documentation, ``control.series`` (argument order and names).
    L. Dai, *Singular Control Systems*, LNCIS 118, Springer (1989) (interconnections of
    descriptor systems).
    A. Varga, DescriptorSystems.jl documentation, ``series`` (``sys2 * sys1``).

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> s = ct.tf('s')
    >>> G = ds.series(1 / (s + 1), s)    # s / (s + 1)
    >>> round(abs(complex(G(1j))), 12)
    0.707106781187
    """
    return _combine("series", lambda out, sys: system_product(sys, out), systems, names)


def parallel(*systems, **names):
    """Parallel connection: the sum of the transfer matrices of all operands.

    ``parallel(G1, G2, ..., Gk) = G1 + G2 + ... + Gk``: the input is shared and the outputs
    are added, as in ``control.parallel``.  A SISO operand next to a MIMO one is applied to
    every entry (``g * ones((p, m))``, python-control's broadcasting).

    Parameters
    ----------
    *systems : DescriptorStateSpace, StateSpace, TransferFunction, array_like or scalar
        The systems (at least one); all of the same shape, except SISO operands.
    inputs, outputs, states, name : optional
        Names for the result (keywords, as ``control.parallel``).

    Returns
    -------
    DescriptorStateSpace
        ``sum n_k`` states; exact.

    Raises
    ------
    ArgumentError
        No system given, or an operand of an unsupported type.
    DimensionError
        Operands of different shapes (neither SISO).
    TimebaseError
        Continuous- and discrete-time operands, or different sampling times.

    Notes
    -----
    ``G1 + G2`` is realized by ``E = diag(E1, E2)``, ``A = diag(A1, A2)``,
    ``B = [B1; B2]``, ``C = [C1, C2]``, ``D = D1 + D2``: regular by construction.

    References
    ----------
    python-control documentation, ``control.parallel``.
    A. Varga, DescriptorSystems.jl documentation, ``parallel`` (``sys1 + sys2``).

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> s = ct.tf('s')
    >>> G = ds.parallel(s, 1)    # s + 1
    >>> complex(G(2j))
    (1+2j)
    """
    return _combine("parallel", system_sum, systems, names)


def negate(sys, **names):
    """Negation: the system with transfer matrix ``-G(s)``.

    Parameters
    ----------
    sys : DescriptorStateSpace, StateSpace, TransferFunction, array_like or scalar
        The system.
    inputs, outputs, states, name : optional
        Names for the result (keywords, as ``control.negate``).

    Returns
    -------
    DescriptorStateSpace
        ``(A, B, -C, -D, E)``: same states, regular as ``sys``.

    Raises
    ------
    ArgumentError
        ``sys`` of an unsupported type.

    References
    ----------
    python-control documentation, ``control.negate`` (same as ``-sys``).

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> G = ds.negate(ct.tf('s'))      # -s
    >>> complex(G(2j)), G.nstates
    (-2j, 2)
    """
    out = -require(sys, "sys")
    if names:
        out.update_names(**names)
    return out


def append(*systems, **names):
    """Block-diagonal append ``diag(G1, G2, ..., Gk)``: inputs and outputs stacked in order.

    Parameters
    ----------
    *systems : DescriptorStateSpace, StateSpace, TransferFunction, array_like or scalar
        The systems (at least one), of any shapes.
    inputs, outputs, states, name : optional
        Names for the result (keywords, as ``control.append``).

    Returns
    -------
    DescriptorStateSpace
        ``E = diag(E_k)``, ``A = diag(A_k)``, ``B = diag(B_k)``, ``C = diag(C_k)``,
        ``D = diag(D_k)``: ``sum m_k`` inputs, ``sum p_k`` outputs, regular by
        construction.

    Raises
    ------
    ArgumentError
        No system given, or an operand of an unsupported type.
    TimebaseError
        Continuous- and discrete-time operands, or different sampling times.

    References
    ----------
    python-control documentation, ``control.append``.
    A. Varga, DescriptorSystems.jl documentation, ``append`` (block diagonal
    concatenation of the transfer function matrices).

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> G = ds.append(ct.tf('s'), 2.0)
    >>> G.shape
    (2, 2)
    """
    if not systems:
        raise ArgumentError("append needs at least one system")
    parts = [require(sys, "every operand of append") for sys in systems]
    dt = common_dt(*parts)
    data = [G._data() for G in parts]
    A, B, C, D, E = (blkdiag(*[d[k] for d in data]) for k in range(5))
    out = new_system(A, B, C, D, E, dt)
    if names:
        out.update_names(**names)
    return out


def feedback(sys1, sys2=1, sign=-1, *, atol=None, rtol=None, **names):
    """Feedback connection: the closed loop ``(I - sign G1 G2)^{-1} G1`` of two systems.

    ``sys1`` is the forward path, ``sys2`` the feedback path: ``u1 = r + sign * y2``,
    ``y2 = sys2(y1)``, output ``y1``; ``sign = -1`` (default) is negative feedback, as in
    ``control.feedback``.  Works in either argument order with descriptor
    systems, ``StateSpace``, ``TransferFunction`` (improper too), arrays and scalars, and
    when ``I - sign D2 D1`` is singular (an algebraic loop): the loop equations are then
    kept in the singular part of ``E``.

    Parameters
    ----------
    sys1, sys2 : system, array or scalar
        A SISO or scalar ``sys2`` with a square MIMO ``sys1`` acts as ``sys2 * I``.
    sign : float, optional
        Feedback sign (default -1).
    atol, rtol : float, optional
        Tolerances of the well-posedness (regularity) test of the closed-loop pencil: one
        threshold ``max(atol, rtol * max(||A||_1, ||E||_1))`` of that pencil (see
        :mod:`descriptor.tolerance`).
    inputs, outputs, states, name : optional
        Names for the result.

    Returns
    -------
    DescriptorStateSpace

    Raises
    ------
    SingularPencilError
        The closed loop is not well-posed: ``det(sE - A)`` of the closed loop vanishes
        identically (``I - sign G2(s) G1(s)`` singular for every ``s``).
    DimensionError
        The outputs of ``sys2`` do not match the inputs of ``sys1`` (or vice versa), or a
        SISO path with a non-square MIMO one.
    TimebaseError
        Continuous- and discrete-time systems, or different sampling times.
    ArgumentError
        An operand of an unsupported type, or a ``sign`` that is not a real number.

    Notes
    -----
    See the module documentation for the realization.  With ``F = I - sign D2 D1`` and
    ``cond(F) <= ELIMINATION_COND_LIMIT`` the loop is eliminated
    (``n1 + n2`` states, as python-control); otherwise ``min(m1, p1)`` algebraic states
    carry the loop (``E`` gains a zero block), so an algebraic loop or an improper
    operand needs no inversion.  The closed loop is well-posed exactly when its pencil is
    regular, which is tested once: the certificate ``sigma_min(s0 E - A)`` of
    :class:`~descriptor.system.DescriptorStateSpace`, then the orthogonal staircase of
    :func:`descriptor.pencil.is_regular` when it is inconclusive.

    References
    ----------
    python-control documentation, ``control.feedback`` (argument order and sign).
    L. Dai, *Singular Control Systems*, LNCIS 118, Springer (1989) (feedback of
    descriptor systems and regularity of the closed loop).

    Examples
    --------
    >>> import descriptor as ds
    >>> G = ds.feedback(1.0, 1.0, sign=-1)     # 1 / (1 + 1)
    >>> float(G.dcgain())
    0.5
    >>> L = ds.feedback(1.0, 1.0, sign=1)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    descriptor.exceptions.SingularPencilError: feedback: the closed loop is not well-posed...
    """
    G1 = require(sys1, "sys1")
    G2 = require(sys2, "sys2")
    if isinstance(sign, (bool, np.bool_)) or not isinstance(sign, (numbers.Real, np.number)):
        raise ArgumentError(f"sign must be a real number, got {sign!r}")
    sign = float(sign)
    if G2.issiso() and not G1.issiso():
        if G1.ninputs != G1.noutputs:
            raise DimensionError(
                f"a SISO feedback path needs a square forward path, got shape {G1.shape}"
            )
        G2 = kron_identity(G2, G1.ninputs)
    elif G1.issiso() and not G2.issiso():
        if G2.ninputs != G2.noutputs:
            raise DimensionError(
                f"a SISO forward path needs a square feedback path, got shape {G2.shape}"
            )
        G1 = kron_identity(G1, G2.ninputs)
    m1, p1 = G1.ninputs, G1.noutputs
    if G2.ninputs != p1 or G2.noutputs != m1:
        raise DimensionError(
            f"feedback needs sys2 with {p1} inputs and {m1} outputs (sys1 has {m1} inputs "
            f"and {p1} outputs), got sys2 with {G2.ninputs} inputs and {G2.noutputs} outputs"
        )
    dt = common_dt(G1, G2)
    A1, B1, C1, D1, E1 = G1._data()
    A2, B2, C2, D2, E2 = G2._data()
    n1, n2 = A1.shape[0], A2.shape[0]
    F = np.eye(m1) - sign * D2 @ D1
    if m1 == 0 or p1 == 0 or np.linalg.cond(F) <= ELIMINATION_COND_LIMIT:
        K = (
            np.linalg.solve(F, np.hstack([D2 @ C1, C2, np.eye(m1)]))
            if m1
            else np.zeros((0, n1 + n2 + m1))
        )
        KC1, KC2, KI = K[:, :n1], K[:, n1 : n1 + n2], K[:, n1 + n2 :]
        A = np.block(
            [
                [A1 + sign * B1 @ KC1, sign * B1 @ KC2],
                [B2 @ C1 + sign * B2 @ D1 @ KC1, A2 + sign * B2 @ D1 @ KC2],
            ]
        )
        B = np.vstack([B1 @ KI, B2 @ D1 @ KI])
        C = np.hstack([C1 + sign * D1 @ KC1, sign * D1 @ KC2])
        D = D1 @ KI
        E = blkdiag(E1, E2)
    elif m1 <= p1:  # keep u1 as algebraic state
        A = np.block(
            [
                [A1, np.zeros((n1, n2)), B1],
                [B2 @ C1, A2, B2 @ D1],
                [sign * D2 @ C1, sign * C2, sign * D2 @ D1 - np.eye(m1)],
            ]
        )
        B = np.vstack([np.zeros((n1 + n2, m1)), np.eye(m1)])
        C = np.hstack([C1, np.zeros((p1, n2)), D1])
        D = np.zeros((p1, m1))
        E = blkdiag(E1, E2, np.zeros((m1, m1)))
    else:  # keep y1 as algebraic state
        A = np.block(
            [
                [A1, sign * B1 @ C2, sign * B1 @ D2],
                [np.zeros((n2, n1)), A2, B2],
                [C1, sign * D1 @ C2, sign * D1 @ D2 - np.eye(p1)],
            ]
        )
        B = np.vstack([B1, np.zeros((n2, m1)), D1])
        C = np.hstack([np.zeros((p1, n1 + n2)), np.eye(p1)])
        D = np.zeros((p1, m1))
        E = blkdiag(E1, E2, np.zeros((p1, p1)))
    nrank = _normal_rank_if_singular(A, E, atol, rtol)
    if nrank is not None:
        raise SingularPencilError(
            "feedback: the closed loop is not well-posed, I - sign*G2(s)*G1(s) is singular "
            f"for every s (the closed-loop pencil sE - A of size {A.shape[0]} has normal "
            f"rank {nrank})",
            normal_rank=nrank,
            size=A.shape[0],
        )
    out = new_system(A, B, C, D, E, dt)
    if names:
        out.update_names(**names)
    return out


def _normal_rank_if_singular(A, E, atol, rtol):
    """None when ``sE - A`` is regular (or empty), else its normal rank."""
    if is_regular_pencil(A, E, atol=atol, rtol=rtol):
        return None
    from .pencil import normal_rank

    return int(normal_rank(A, E, atol=atol, rtol=rtol))


def inv(sys, *, atol=None, rtol=None):
    """Inverse system ``G^{-1}`` as a descriptor system.

    Exists whenever the transfer matrix is square and invertible (``det G(s)`` not
    identically zero), also with ``D`` singular or zero and for improper ``G``.

    Parameters
    ----------
    sys : DescriptorStateSpace, StateSpace, TransferFunction, array or scalar
    atol, rtol : float, optional
        Tolerances of the rank decision (normal rank of the system pencil).

    Returns
    -------
    DescriptorStateSpace

    Raises
    ------
    NotInvertibleError
        ``G`` is not square, or its normal rank is smaller than its size (decided by the
        regularity of the system pencil ``[[sE - A, -B], [-C, -D]]`` in the pencil layer).
    ArgumentError
        ``sys`` of an unsupported type.

    Notes
    -----
    System-pencil realization (state ``[x; u]``, output ``u``):
    ``E_i = diag(E, 0)``, ``A_i = [[A, B], [C, D]]``, ``B_i = [0; -I]``, ``C_i = [0, I]``,
    ``D_i = 0``, since ``0 = C x + D u - y``.  When ``cond(D) <= ELIMINATION_COND_LIMIT``
    the ``n``-state realization ``(A - B D^{-1} C, B D^{-1}, -D^{-1} C, D^{-1}, E)`` is
    returned instead (same transfer matrix).

    References
    ----------
    L. M. Silverman, "Inversion of multivariable linear systems", IEEE Trans. Automat.
    Control 14 (1969); A. Varga, DescriptorSystems.jl ``ginv`` / SLICOT AG07BD (the
    system-pencil form of the inverse).

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> Gi = ds.inv(1 / (ct.tf('s') + 1))      # D = 0: the inverse is s + 1
    >>> complex(Gi(2j))
    (1+2j)
    """
    G = require(sys, "sys")
    p, m = G.shape
    if p != m:
        raise NotInvertibleError(
            f"only a square transfer matrix has an inverse, this one is {p} x {m}"
        )
    A, B, C, D, E = G._data()
    n = A.shape[0]
    if m and np.linalg.cond(D) <= ELIMINATION_COND_LIMIT:
        Di = np.linalg.inv(D)
        Ai, Bi, Ci, Dinv, Ei = A - B @ Di @ C, B @ Di, -Di @ C, Di, E
    else:
        Ai = np.block([[A, B], [C, D]])
        Ei = blkdiag(E, np.zeros((m, m)))
        Bi = np.vstack([np.zeros((n, m)), -np.eye(m)])
        Ci = np.hstack([np.zeros((m, n)), np.eye(m)])
        Dinv = np.zeros((m, m))
    nrank = _normal_rank_if_singular(Ai, Ei, atol, rtol)
    if nrank is not None:
        raise NotInvertibleError(
            f"the {m} x {m} transfer matrix is not invertible: its normal rank is "
            f"{nrank - Ai.shape[0] + m} < {m} (det G(s) vanishes identically)"
        )
    return new_system(Ai, Bi, Ci, Dinv, Ei, G.dt)
