"""Consistent initial states: :func:`consistent_initial_state`."""

import numpy as np

from ..exceptions import DimensionError, InconsistentInitialStateError, InputDerivativeError
from ._arguments import initial_state, numeric
from ._engine import frozen, prepare
from ._simulation import initial_jump
from .results import ConsistentInitialState, Impulse

__all__ = ["consistent_initial_state"]


def consistent_initial_state(
    sys, x0, u0=None, *, du0=None, strict=False, consistency_tol=None, atol=None, rtol=None
):
    """The consistent initial state nearest to ``x0``, and the jump that ``x0`` implies.

    A state is *consistent* with an input at ``0+`` when the response starting there has no
    jump: ``R x = z2(0+) = -sum_j N^j B2 u^(j)(0+)`` (the fast coordinates fixed by the
    input and its derivatives).  The consistent states form the affine set
    ``x_p + range(Q1)``, with ``x_p = -sum_j Q2 N^j B2 u^(j)(0+)`` and ``range(Q1)`` the
    right deflating subspace of the finite eigenvalues.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
    x0 : (n,) array_like
        The given state, ``x(0-)``.
    u0 : (m,) array_like, optional
        ``u(0+)`` (default 0).  Discrete time: ``u[0]``.
    du0 : (k, m) array_like, optional
        ``u'(0+), ..., u^(k)(0+)`` (one row per order; a 1-D array for one input is one
        row per order).  Default: the input is constant right after 0 (all derivatives
        zero).  Discrete time: the next samples ``u[1], ..., u[k]``.
    strict : bool, optional
        Raise :class:`~descriptor.exceptions.InconsistentInitialStateError` when ``x0`` is
        not consistent.
    consistency_tol : float, optional
        Threshold on ``||x(0+) - x0||_2`` (see :func:`forced_response`).
    atol, rtol : float, optional
        Tolerances of the rank decisions of the slow/fast decoupling (one threshold for
        the pencil, see :mod:`descriptor.tolerance`).

    Returns
    -------
    ConsistentInitialState
        ``nearest`` (the orthogonal projection of ``x0`` on the consistent set),
        ``state_after`` (the state actually reached from ``x(0-) = x0``: same slow part,
        an oblique projection), ``impulse`` (the jump with its Dirac coefficients),
        ``consistent``, ``distance``.

    Raises
    ------
    InconsistentInitialStateError
        ``strict=True`` and ``x0`` not consistent.
    InputDerivativeError
        ``du0`` given with fewer orders than the fast part of the system needs.
    DimensionError
        ``x0``, ``u0`` or ``du0`` of the wrong size.

    Notes
    -----
    ``nearest = x_p + W W^T (x0 - x_p)`` with ``W`` an orthonormal basis of ``range(Q1)``
    (the first columns of the orthogonal ``Z`` of :func:`descriptor.pencil.finite_infinite_split`
    or a QR factorization for index <= 1).  ``state_after = Q1 L x0 + x_p`` (``z1 = L x0``
    is continuous); the Dirac coefficients are ``Q2 N^(i+1) (z2(0+) - R x0)`` (Cobb 1984).

    Examples
    --------
    ``x1' = -x1 + u, 0 = x1 - x2`` (index 1): consistent states have ``x2 = x1``.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss([[-1, 0], [1, -1]], [[1], [0]], [[0, 1]], 0, [[1, 0], [0, 0]])
    >>> c = ds.consistent_initial_state(G, [1.0, 0.0])
    >>> c.consistent, c.nearest.round(12).tolist(), c.state_after.round(12).tolist()
    (False, [0.5, 0.5], [1.0, 1.0])
    """
    sys, dec = prepare(sys, "consistent_initial_state", atol, rtol)
    n, m = sys.nstates, sys.ninputs
    x0 = initial_state(x0, n)
    u0v = np.zeros(m) if u0 is None else numeric(u0, "u0").reshape(-1)
    if u0v.size != m:
        raise DimensionError(f"u0 must have {m} entries (one per input), got {u0v.size}")
    rows = []
    if du0 is not None:
        d = numeric(du0, "du0")
        if d.ndim <= 1 and m == 1:
            d = d.reshape(-1, 1)
        elif d.ndim == 1:
            d = d.reshape(1, -1)
        if d.ndim != 2 or d.shape[1] != m:
            raise DimensionError(
                f"du0 must have shape (k, {m}) (one row per derivative order), got {d.shape}"
            )
        rows = list(d)
        need = dec.input_order - 1
        missing = [j for j in range(len(rows) + 1, need + 1) if np.any(dec.F[j])]
        if missing:
            what = "sample u[{}]" if not sys.isctime(strict=True) else "derivative of order {}"
            raise InputDerivativeError(
                f"the fast part of the system (index {dec.index}) depends on the input "
                f"{what.format(missing[0])} (N^{missing[0]} B_f != 0), but du0 gives only "
                f"{len(rows)} order(s); give du0 with {need} rows"
            )
    derivs = [u0v] + rows
    continuous = sys.isctime(strict=True)
    x_after, Xc, Yc, jumped, xtol = initial_jump(
        dec, x0, derivs, consistency_tol=consistency_tol, continuous=continuous
    )
    xp = np.zeros(n)
    for j, dj in enumerate(derivs[: dec.input_order]):
        xp += dec.F[j] @ dj
    W = dec.finite_basis()
    nearest = xp + W @ (W.T @ (x0 - xp))
    distance = float(np.linalg.norm(x0 - nearest))
    if strict and jumped:
        raise InconsistentInitialStateError(
            f"x0 is not consistent with the input at 0+: its distance to the consistent "
            f"states is {distance:.3g} (threshold on the jump {xtol:.3g}); the nearest "
            "consistent state is the attribute .nearest of the non-strict result"
        )
    imp = Impulse(
        time=0.0,
        state_coefficients=frozen(Xc),
        output_coefficients=frozen(Yc),
        state_before=frozen(x0),
        state_after=frozen(x_after if jumped else x0),
    )
    return ConsistentInitialState(
        x0=frozen(x0),
        nearest=frozen(nearest),
        state_after=frozen(x_after),
        impulse=imp,
        consistent=not jumped,
        distance=distance,
        tol=float(xtol),
    )
