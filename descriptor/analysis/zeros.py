"""Zeros of a descriptor system: invariant, infinite and decoupling zeros with the Kronecker
structure of the system pencil (thin wrapper of :mod:`descriptor.pencil.zeros`)."""

import numpy as np

from .._coerce import as_descriptor
from ..pencil._scaling import time_scale
from ..pencil.controllability import uncontrollable_modes
from ..pencil.regularity import check_regular
from ..pencil.zeros import SystemZeros, zero_data, zeros_of
from ..tolerance import rank_tolerance
from ._common import matrices, unit_exponent

__all__ = ["SystemZeros", "system_zeros"]


def system_zeros(sys, *, atol=None, rtol=None):
    """Finite and infinite zeros, decoupling zeros and Kronecker structure of the system
    pencil.

    Parameters
    ----------
    sys : DescriptorStateSpace
        A regular system, square or not.
    atol, rtol : float, optional
        Tolerances: the system pencil uses the data ``A, E, B, C, D``; the input- and
        output-decoupling zeros use ``A, E, B`` and ``A, E, C`` (as
        :func:`controllability_report` and :func:`observability_report`).

    Returns
    -------
    SystemZeros
        ``invariant_zeros``, ``infinite_zero_orders``, ``input_decoupling_zeros``,
        ``output_decoupling_zeros``, ``normal_rank`` (of ``G``), ``right_indices``,
        ``left_indices`` and the whole ``system_pencil`` structure.

    Raises
    ------
    SingularPencilError
        ``sE - A`` is singular at the threshold.

    Notes
    -----
    The system pencil ``S(s) = [[A - sE, B], [C, D]]`` has the Kronecker structure of
    ``s E_s - A_s`` with ``A_s = [[A, B], [C, D]]``, ``E_s = diag(E, 0)``; its finite
    eigenvalues are the invariant zeros, its Jordan blocks at infinity of order ``h``
    infinite zeros of order ``h - 1`` (Verghese, Van Dooren and Kailath 1979; the
    convention of SLICOT AG08BD), its normal rank is ``n + rank G``.  All are read off one
    orthogonal staircase reduction (:func:`descriptor.pencil.pencil_structure`); the finite
    zeros agree with :meth:`DescriptorStateSpace.zeros` (AG08BD) to rounding.  The
    decoupling zeros are the finite eigenvalues of ``[sE - A, B]`` and ``[sE - A; C]``
    (Rosenbrock 1970).

    References
    ----------
    H. H. Rosenbrock, *State-space and Multivariable Theory*, Nelson 1970.
    G. Verghese, P. Van Dooren and T. Kailath, Int. J. Control 30 (1979) 235-243.
    P. Misra, P. Van Dooren and A. Varga, "Computation of structural invariants of
    generalized state-space systems", Automatica 30 (1994) 1921-1936.

    Examples
    --------
    ``G(s) = (s + 2) / (s + 1)^2`` realized with an extra uncontrollable mode ``-3``:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> A = np.array([[-1.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -3.0]])
    >>> B = np.array([[0.0], [1.0], [0.0]]); C = np.array([[1.0, 1.0, 1.0]])
    >>> z = ds.system_zeros(ds.dss(A, B, C, 0, np.eye(3)))
    >>> sorted(z.invariant_zeros.real.round(8).tolist())
    [-3.0, -2.0]
    >>> z.input_decoupling_zeros.real.round(8).tolist(), z.infinite_zero_orders
    ([-3.0], (1,))
    """
    sys = as_descriptor(sys, "system_zeros")
    A, B, C, D, E = matrices(sys)
    # regularity at the pencil's own threshold, on the time-normalized pencil (c A, E)
    c = time_scale(A, E, atol, rtol)
    check_regular(c * A, E, rank_tolerance(c * A, E, atol=atol, rtol=rtol), "system_zeros")
    # the zeros on the data of zero_data, shared with DescriptorStateSpace.zeros: with the
    # default tolerance the system pencil balanced by powers of two in the units of the
    # equations, states, inputs, outputs and time (zeros times t), so that they do not
    # depend on any of these units nor on the internal scaling of the realization
    As, Bs, Cs, Ds, Es, t = zero_data(A, B, C, D, E, atol, rtol)
    tol = rank_tolerance(As, Es, Bs, Cs, Ds, atol=atol, rtol=rtol)
    # the decoupling zeros as the reports decide them: on (c A, c B 2^kb, C 2^kc, E)
    An, Bn = c * A, np.ldexp(c * B, unit_exponent(c * B, c * A, E, atol))
    Cn = np.ldexp(C, unit_exponent(C, c * A, E, atol))
    idz = uncontrollable_modes(An, E, Bn, rank_tolerance(An, E, Bn, atol=atol, rtol=rtol),
                               "system_zeros") / c  # fmt: skip
    odz = uncontrollable_modes(An.T, E.T, Cn.T, rank_tolerance(An, E, Cn, atol=atol, rtol=rtol),
                               "system_zeros") / c  # fmt: skip
    return zeros_of(As, Bs, Cs, Ds, Es, tol, atol, rtol, (idz, odz), time_scale=t)
