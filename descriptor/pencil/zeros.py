"""Zeros of a system given by its matrices: the Kronecker structure of the system pencil
and the decoupling zeros (shared kernel of :func:`descriptor.system_zeros` and
:func:`descriptor.structure_report`).

These functions take matrices and thresholds; they are shared with the system layer (listed
in ``__all__``) but are not part of the public API of :mod:`descriptor.pencil`.

References
----------
H. H. Rosenbrock, *State-space and Multivariable Theory*, Nelson 1970.
G. Verghese, P. Van Dooren and T. Kailath, "Properties of the system matrix of a
generalized state-space system", Int. J. Control 30 (1979) 235-243.
P. Misra, P. Van Dooren and A. Varga, "Computation of structural invariants of
generalized state-space systems", Automatica 30 (1994) 1921-1936.
"""

from dataclasses import dataclass, replace

import numpy as np

from .._results import complex_list, format_values, frozen
from ..tolerance import rank_tolerance
from ._scaling import log_balance, time_normalization
from .controllability import uncontrollable_modes
from .structure import PencilStructure, pencil_structure

__all__ = ["SystemZeros", "system_pencil", "system_pencil_scaling", "zero_data", "zeros_of"]


@dataclass(frozen=True, eq=False, repr=False)
class SystemZeros:
    """Zeros of a descriptor system (result of :func:`system_zeros`).

    Attributes
    ----------
    invariant_zeros : ndarray of complex, read-only
        Finite zeros of the system pencil ``[[A - sE, B], [C, D]]`` (the points where it
        loses normal rank), with multiplicity.  They contain the decoupling zeros of a
        non-minimal realization; for a minimal one they are the transmission zeros.
    infinite_zero_orders : tuple of int
        Orders of the infinite zeros of the system pencil, sorted: ``h - 1`` for each of
        its Jordan blocks at infinity of order ``h >= 2`` (SLICOT AG08BD: ``infz[i-1]``
        is the number of entries equal to ``i``, and ``niz`` their sum).
    input_decoupling_zeros : ndarray of complex, read-only
        Finite eigenvalues of ``[sE - A, B]`` (the uncontrollable finite modes).
    output_decoupling_zeros : ndarray of complex, read-only
        Finite eigenvalues of ``[sE - A; C]`` (the unobservable finite modes).
    normal_rank : int
        Normal rank of the transfer matrix: normal rank of the system pencil minus ``n``.
    right_indices, left_indices : tuple of int
        Right and left Kronecker indices of the system pencil (for an irreducible
        realization, the minimal indices of ``G``: non-empty for non-square or
        rank-deficient transfer matrices).
    system_pencil : PencilStructure
        The full Kronecker structure of the system pencil.
    tol : float
        Rank threshold of the system pencil (data ``A, E, B, C, D``; with the default
        tolerance the time-normalized data ``c A, E`` and ``B``, ``C`` scaled by powers of
        two to their scale, see :func:`descriptor.system_zeros`); the decoupling zeros
        use the thresholds of ``A, E, B`` and ``A, E, C``, as the reports.
    """

    invariant_zeros: np.ndarray
    infinite_zero_orders: tuple
    input_decoupling_zeros: np.ndarray
    output_decoupling_zeros: np.ndarray
    normal_rank: int
    right_indices: tuple
    left_indices: tuple
    system_pencil: PencilStructure
    tol: float

    @property
    def n_infinite_zeros(self):
        """Number of infinite zeros counted with their orders (AG08BD's ``niz``)."""
        return int(sum(self.infinite_zero_orders))

    def to_dict(self):
        """JSON-serializable dictionary (complex numbers as ``{"re": x, "im": y}``)."""
        return {
            "invariant_zeros": complex_list(self.invariant_zeros),
            "infinite_zero_orders": list(self.infinite_zero_orders),
            "n_infinite_zeros": self.n_infinite_zeros,
            "input_decoupling_zeros": complex_list(self.input_decoupling_zeros),
            "output_decoupling_zeros": complex_list(self.output_decoupling_zeros),
            "normal_rank": int(self.normal_rank),
            "right_indices": list(self.right_indices),
            "left_indices": list(self.left_indices),
            "tol": float(self.tol),
        }

    def _lines(self):
        return [
            f"invariant zeros: {format_values(self.invariant_zeros)}",
            f"infinite zero orders: {list(self.infinite_zero_orders)}",
            f"input-decoupling zeros: {format_values(self.input_decoupling_zeros)}",
            f"output-decoupling zeros: {format_values(self.output_decoupling_zeros)}",
            f"normal rank of G: {self.normal_rank}; Kronecker indices of the system pencil: "
            f"right {list(self.right_indices)}, left {list(self.left_indices)}",
        ]

    def __str__(self):
        return "\n".join(
            [f"Zeros (rank tolerance {self.tol:.3g})"] + ["  " + line for line in self._lines()]
        )

    def __repr__(self):
        return (
            f"SystemZeros(invariant_zeros={format_values(self.invariant_zeros)}, "
            f"infinite_zero_orders={self.infinite_zero_orders},\n"
            f"    input_decoupling_zeros={format_values(self.input_decoupling_zeros)}, "
            f"output_decoupling_zeros={format_values(self.output_decoupling_zeros)},\n"
            f"    normal_rank={self.normal_rank}, right_indices={self.right_indices}, "
            f"left_indices={self.left_indices})"
        )


def system_pencil(A, B, C, D, E):
    n, m = B.shape
    p = C.shape[0]
    As = np.block([[A, B], [C, D]])
    Es = np.zeros((n + p, n + m))
    Es[:n, :n] = E
    return As, Es


def zeros_of(A, B, C, D, E, tol, atol, rtol, decoupling=None, time_scale=1.0):
    """The :class:`SystemZeros`; ``decoupling`` = ``(idz, odz)`` when already computed
    (with the thresholds of ``A, E, B`` and ``A, E, C``, as in :func:`descriptor.system_zeros`).

    ``(A, B, C, D, E)`` may be the time-normalized data ``(c A, c B, C, D, E)`` of a system
    (``c = time_scale``, a power of two: the system pencil is multiplied by ``diag(c, 1)``
    on the left and its variable by ``c``), on which the rank decisions are made; the zeros
    (and the finite eigenvalues of ``system_pencil``) are divided by ``c`` again, and
    ``decoupling`` is given in the units of the data.
    """
    n = A.shape[0]
    c = float(time_scale)
    As, Es = system_pencil(A, B, C, D, E)
    st = pencil_structure(As, Es, atol=tol, rtol=0.0)
    if c != 1.0:
        st = replace(st, finite_eigenvalues=frozen(st.finite_eigenvalues / c))
    if decoupling is None:
        tol_c = rank_tolerance(A, E, B, atol=atol, rtol=rtol)
        tol_o = rank_tolerance(A, E, C, atol=atol, rtol=rtol)
        idz = uncontrollable_modes(A, E, B, tol_c, "system_zeros") / c
        odz = uncontrollable_modes(A.T, E.T, C.T, tol_o, "system_zeros") / c
    else:
        idz, odz = decoupling
    return SystemZeros(
        invariant_zeros=frozen(st.finite_eigenvalues),
        infinite_zero_orders=tuple(int(h - 1) for h in st.infinite_divisors if h >= 2),
        input_decoupling_zeros=frozen(idz),
        output_decoupling_zeros=frozen(odz),
        normal_rank=int(st.normal_rank - n),
        right_indices=tuple(st.right_indices),
        left_indices=tuple(st.left_indices),
        system_pencil=st,
        tol=float(tol),
    )


def _unit_exponent(M, A, E):
    """``k`` with ``||M 2^k||_1`` in ``(s/2, s]``, ``s = max(||A||_1, ||E||_1)`` (0 for
    zero data)."""
    norm = float(np.linalg.norm(M, 1)) if M.size else 0.0
    scale = max(float(np.linalg.norm(A, 1)) if A.size else 0.0,
                float(np.linalg.norm(E, 1)) if E.size else 0.0)  # fmt: skip
    if norm == 0.0 or scale == 0.0 or not np.isfinite(norm):
        return 0
    return int(np.floor(np.log2(scale / norm)))


def system_pencil_scaling(A, B, C, D, E):
    """Base-2 exponents ``(r, c, g)`` of the log least-squares scaling of the system pencil
    ``[[A - sE, B], [C, D]]``, with the unit of time free.

    With ``r`` (``n + p``) the row, ``c`` (``n + m``) the column exponents and ``g`` that of
    the time factor ``t = 2^g`` (``A, B -> t A, t B``: the zeros times ``t``), it minimises
    Ward's objective

    .. math::

        \\sum_{e_{ij} \\ne 0} (\\log_2|e_{ij}| + r_i + c_j)^2
        + \\sum_{[A, B]_{ij} \\ne 0} (\\log_2|[A, B]_{ij}| + r_i + c_j + g)^2
        + \\sum_{[C, D]_{ij} \\ne 0} (\\log_2|[C, D]_{ij}| + r_{n+i} + c_j)^2

    (:func:`~descriptor.pencil._scaling.log_balance`), rounded to integers.  A change of the
    units of the equations, states, inputs, outputs and time (``Sl E Sr``, ``a Sl A Sr``,
    ``a Sl B Su``, ``Sy C Sr``, ``Sy D Su``) adds to every logarithm a term that the
    unknowns absorb exactly, so the scaled data are the same in every unit up to the
    rounding to powers of two (a factor below 2 per entry).  When no entry of ``E`` ties the
    magnitude of ``[A, B]`` to a unit of time (the time exponent is not determined by the
    normal equations), ``g = 0``.
    """
    n, m = B.shape
    p = C.shape[0]
    AB, CD = np.hstack([A, B]), np.hstack([C, D])
    # the entries of [A, B] carry the time exponent (free factor 0, fixed at 0 when the
    # data do not determine it)
    terms = [(E, 0, 0, None), (AB, 0, 0, 0), (CD, n, 0, None)]
    r, c, (g,) = log_balance(n + p, n + m, terms, n_free=1, fallback=(0.0,))
    return np.round(r).astype(int), np.round(c).astype(int), int(np.round(g))


def zero_data(A, B, C, D, E, atol=None, rtol=None):
    """The data on which the zeros of a system are decided, shared by
    :meth:`descriptor.DescriptorStateSpace.zeros` and :func:`descriptor.system_zeros`:
    ``(A', B', C', D', E', t)``, a system with the zeros of ``(A, B, C, D, E)`` times ``t``.

    With the default tolerance (``atol`` and ``rtol`` both None) the system pencil scaled
    by :func:`system_pencil_scaling`, exactly (powers of two): ``A' = t Dl A Dr``,
    ``B' = t Dl B Du``, ``C' = Dy C Dr``, ``D' = Dy D Du``, ``E' = Dl E Dr``, a strict
    equivalence of the system pencil in the variable ``t s``; the zeros are then the same
    in every unit of time, states, equations, inputs and outputs, and for every diagonal
    scaling of a realization.  With an explicit tolerance the data as given, with ``B``,
    ``C`` (and ``D``) scaled by powers of two to the scale of ``(A, E)`` unless ``atol``
    is given (absolute in the units of the data), and ``t = 1``; the same with the time
    normalization of the pencil layer (``t = time_normalization(A, E)``) if the scaled
    system pencil would overflow or underflow.
    """
    A, B, C, D, E = (np.asarray(M, dtype=float) for M in (A, B, C, D, E))
    n = A.shape[0]
    if atol is None and rtol is None and n:
        r, c, g = system_pencil_scaling(A, B, C, D, E)
        rl, ry, cr, cu = r[:n, None], r[n:, None], c[None, :n], c[None, n:]
        out = (
            np.ldexp(A, rl + cr + g),
            np.ldexp(B, rl + cu + g),
            np.ldexp(C, ry + cr),
            np.ldexp(D, ry + cu),
            np.ldexp(E, rl + cr),
        )
        if all(np.all(np.isfinite(M)) and np.count_nonzero(M) == np.count_nonzero(M0)
               for M, M0 in zip(out, (A, B, C, D, E), strict=True)):  # fmt: skip
            return (*out, float(2.0**g))
    if atol is not None and float(atol) > 0:
        return A, B, C, D, E, 1.0
    t = time_normalization(A, E) if atol is None and rtol is None else 1.0
    A, B = t * A, t * B  # the time normalization of the pencil layer (exact)
    kb, kc = _unit_exponent(B, A, E), _unit_exponent(C, A, E)
    return A, np.ldexp(B, kb), np.ldexp(C, kc), np.ldexp(D, kb + kc), E, t
