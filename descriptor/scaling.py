"""Diagonal scaling of descriptor systems (the system-level face of
:func:`descriptor.pencil.balance_pencil`)."""

import numpy as np

from ._coerce import as_descriptor, converted_names
from .pencil import balance_pencil
from .system import DescriptorStateSpace

__all__ = ["balance"]


def balance(sys, *, thresh=0.0, scaling=False):
    """Diagonally balanced, strictly equivalent system (SLICOT TG01AD).

    Returns ``Dl E Dr x_b' = Dl A Dr x_b + Dl B u``, ``y = C Dr x_b + D u`` with positive
    diagonal ``Dl``, ``Dr`` chosen by TG01AD so that the rows and columns of the system
    pencil ``[[A - sE, B], [C, 0]]`` have norms as close as possible.  Use it on badly
    scaled systems (physical units far apart), whose rank decisions at the one threshold
    of the tolerance policy can otherwise lose finite poles: the pencil functions then
    warn with :class:`~descriptor.exceptions.IllConditionedWarning`.

    Parameters
    ----------
    sys : DescriptorStateSpace
        The system (a ``control.StateSpace`` or ``TransferFunction`` is converted).
    thresh : float, optional
        Entries of magnitude at most ``thresh`` are ignored by the balancing (TG01AD's
        ``THRESH``, default 0).
    scaling : bool, optional
        Also return the diagonals of ``Dl`` and ``Dr`` (default False).

    Returns
    -------
    DescriptorStateSpace
        The balanced system, with the same ``D``, timebase, input, output and state names
        (the name follows python-control's rule for converted systems).
    lscale, rscale : ndarray
        The diagonals of ``Dl`` (``n``) and ``Dr`` (``n``); only when ``scaling`` is True.

    Raises
    ------
    ArgumentError
        ``sys`` is not a system, or ``thresh`` is not a finite number ``>= 0``.
    SlycotError
        If TG01AD fails.

    Notes
    -----
    A diagonal scaling is a strict equivalence ``(A, E, B, C) -> (Dl A Dr, Dl E Dr, Dl B,
    C Dr)``: the Kronecker structure of ``sE - A``, the finite poles and the transfer
    matrix ``C (sE - A)^{-1} B + D`` are unchanged in exact arithmetic; what changes is the
    relative size of the entries, hence which singular values the one rank threshold
    ``tol = max(atol, rtol * max(||A||_1, ||E||_1))`` treats as zero.  The state is
    rescaled, ``x = Dr x_b`` (each state keeps its identity, so the state names are
    kept); an initial state ``x0`` of ``sys`` is ``x0_b = x0 / rscale`` for the balanced
    system.  The balancing is never applied automatically to the data
    (:func:`descriptor.dss` uses it only to tell a badly scaled regular pencil from a
    singular one).

    References
    ----------
    R. C. Ward, "Balancing the generalized eigenvalue problem", SIAM J. Sci. Stat. Comput.
    2 (1981) 141-152.  SLICOT Library, routine TG01AD (its result is checked, see
    :func:`descriptor.pencil.balance_pencil`).  MATLAB ``prescale``;
    DescriptorSystems.jl ``gbalance``.

    Examples
    --------
    A series RLC circuit (``R = 50``, ``L = 1e-9``, ``C = 1e-12``, SI units) with states
    the current, the capacitor voltage and the resistor voltage: ``E = diag(L, C, 0)`` is
    tiny compared with ``A``, and the default threshold treats the capacitance as zero
    (index 2, no finite pole, with a warning).  After balancing: index 1 and the two poles
    of ``1 / (L C s^2 + R C s + 1)``.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> R, L, C = 50.0, 1e-9, 1e-12
    >>> A = np.array([[0, -1, -1], [1, 0, 0], [-R, 0, 1.0]])
    >>> G = ds.dss(A, [[1.0], [0], [0]], [[0, 1.0, 0]], 0, np.diag([L, C, 0.0]))
    >>> Gb = ds.balance(G)
    >>> ds.index(Gb)
    1
    >>> p = np.sort_complex(Gb.poles())
    >>> bool(np.allclose(p, np.sort_complex(np.roots([L * C, R * C, 1])), rtol=1e-12))
    True
    """
    sys = as_descriptor(sys, "balance")
    A, B, C, D, E = sys._data()
    if sys.nstates == 0:
        lscale = rscale = np.ones(0)
        Ab, Eb, Bb, Cb = A, E, B, C
    else:
        (Ab, Eb, Bb, Cb), lscale, rscale = balance_pencil(A, E, B, C, thresh=thresh)
    out = DescriptorStateSpace._from_arrays(
        Ab, Bb, Cb, D.copy(), Eb, sys.dt, check_regular=False, names=converted_names(sys)
    )
    if scaling:
        return out, np.asarray(lscale, dtype=float), np.asarray(rscale, dtype=float)
    return out
