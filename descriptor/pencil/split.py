"""Orthogonal separation of the finite and infinite parts of a regular pencil ``sE - A``."""

from dataclasses import dataclass

import numpy as np

from .._validation import as_square_pencil
from ..exceptions import ArgumentError, SingularPencilError
from ..tolerance import rank_tolerance
from ._scaling import check_scaling, time_scale
from ._staircase import infinite_divisors_from, reduce_pencil, right_indices_from

__all__ = ["FiniteInfiniteSplit", "finite_infinite_split"]

_ORDERS = ("finite_first", "infinite_first")


@dataclass(frozen=True, eq=False, repr=False)
class FiniteInfiniteSplit:
    """Orthogonal finite/infinite split of a regular pencil (see :func:`finite_infinite_split`).

    Attributes
    ----------
    Q, Z : (n, n) ndarray
        Orthogonal matrices.
    A, E : (n, n) ndarray
        ``Q.T @ A @ Z`` and ``Q.T @ E @ Z``, block upper triangular.  With
        ``order="finite_first"``::

            A = [[Af, A12], [0, Ai]],     E = [[Ef, E12], [0, Ei]]

        and with ``order="infinite_first"``::

            A = [[Ai, A12], [0, Af]],     E = [[Ei, E12], [0, Ef]].

    n_finite : int
        Order of the finite part (number of finite eigenvalues).
    infinite_divisors : tuple of int
        Sorted orders of the Jordan blocks at infinity.
    infinite_staircase : tuple of int
        Sizes of the diagonal blocks of the staircase ``(Ai, Ei)``, in the order in which
        they appear: ``(nu_1, nu_2, ...)`` with ``nu_k`` the number of Jordan blocks at
        infinity of order ``>= k`` for ``"infinite_first"``, the reverse for
        ``"finite_first"``.
    order : str
        ``"finite_first"`` or ``"infinite_first"``.
    tol : float
        The rank threshold used, on the pencil ``(time_scale * A, E)``.
    decisions : tuple of RankDecision
        The rank decisions of the staircase (see :mod:`descriptor.pencil.decisions`), made
        on the pencil ``(time_scale * A, E)``.
    time_scale : float
        The power of two ``c`` of the time normalization on which the decisions were made
        (:func:`descriptor.pencil._scaling.time_normalization`; 1 for an explicit
        tolerance).  ``A`` (and every block of it) is in the units of the data: the
        transformed ``c A`` is multiplied back by ``1 / c``, exactly.

    Notes
    -----
    ``Ef`` is upper triangular and nonsingular; ``Af`` is a full matrix (the finite
    eigenvalues are those of ``s Ef - Af``).  ``Ai`` is upper triangular and nonsingular;
    ``Ei`` is strictly block upper triangular for the partition ``infinite_staircase`` (its
    diagonal blocks are zero), so ``Ai^{-1} Ei`` is nilpotent of index ``max(h_i)``.
    """

    Q: np.ndarray
    Z: np.ndarray
    A: np.ndarray
    E: np.ndarray
    n_finite: int
    infinite_divisors: tuple
    infinite_staircase: tuple
    order: str
    tol: float
    decisions: tuple = ()
    time_scale: float = 1.0

    @property
    def n(self):
        """Order of the pencil."""
        return self.A.shape[0]

    @property
    def n_infinite(self):
        """Order of the infinite part, ``sum(h_i)``."""
        return self.n - self.n_finite

    def _sl(self, part):
        nf, n = self.n_finite, self.n
        ni = n - nf
        if self.order == "finite_first":
            f, i = slice(0, nf), slice(nf, n)
        else:
            i, f = slice(0, ni), slice(ni, n)
        return f if part == "f" else i

    @property
    def Af(self):
        """Finite part of ``A``."""
        f = self._sl("f")
        return self.A[f, f]

    @property
    def Ef(self):
        """Finite part of ``E`` (upper triangular, nonsingular)."""
        f = self._sl("f")
        return self.E[f, f]

    @property
    def Ai(self):
        """Infinite part of ``A`` (upper triangular, nonsingular)."""
        i = self._sl("i")
        return self.A[i, i]

    @property
    def Ei(self):
        """Infinite part of ``E`` (``Ai^{-1} Ei`` is nilpotent)."""
        i = self._sl("i")
        return self.E[i, i]

    @property
    def A12(self):
        """Upper right (coupling) block of ``A``."""
        k = self.n_finite if self.order == "finite_first" else self.n_infinite
        return self.A[:k, k:]

    @property
    def E12(self):
        """Upper right (coupling) block of ``E``."""
        k = self.n_finite if self.order == "finite_first" else self.n_infinite
        return self.E[:k, k:]

    def __repr__(self):
        return (
            f"FiniteInfiniteSplit(n={self.n}, n_finite={self.n_finite}, "
            f"infinite_divisors={self.infinite_divisors}, order={self.order!r})"
        )


def finite_infinite_split(A, E, *, atol=None, rtol=None, order="finite_first"):
    """Orthogonal block triangularization of a regular pencil into finite and infinite parts.

    Computes orthogonal ``Q``, ``Z`` such that (with the default ``order="finite_first"``)

    .. math::

        Q^T (sE - A) Z = \\begin{bmatrix} sE_f - A_f & sE_{12} - A_{12} \\\\
                                          0 & sE_i - A_i \\end{bmatrix}

    where ``s Ef - Af`` (``n_f x n_f``, ``Ef`` upper triangular nonsingular) carries the
    finite eigenvalues and ``s Ei - Ai`` (``Ai`` upper triangular nonsingular,
    ``Ai^{-1} Ei`` nilpotent) the infinite ones.

    Parameters
    ----------
    A, E : (n, n) array_like
        A regular pencil ``sE - A``.
    atol, rtol : float, optional
        Tolerances of the rank decisions (see :func:`pencil_structure`).  With the default
        (both None) the decisions are made on the time-normalized pencil ``(c A, E)``,
        ``c = ||E||_1 / ||A||_1`` rounded to a power of two (``time_scale`` of the result),
        so that they do not depend on the unit of time; an explicit ``atol`` or ``rtol``
        is used exactly as given, on ``(A, E)``.
    order : {"finite_first", "infinite_first"}, optional
        Which part comes first.  ``"infinite_first"`` is the right staircase of the pencil
        itself (the infinite part in the leading rows and columns, with its staircase
        blocks in decreasing size); ``"finite_first"`` (default) is obtained by applying
        the same reduction to the pertransposed pencil ``J (sE - A)^T J``.

    Returns
    -------
    FiniteInfiniteSplit
        ``Q``, ``Z``, the transformed ``A``, ``E`` (blocks as properties ``Af``, ``Ef``,
        ``Ai``, ``Ei``, ``A12``, ``E12``), ``n_finite`` and ``infinite_divisors``.

    Raises
    ------
    SingularPencilError
        If the pencil is not regular; the message and the attribute ``normal_rank`` give
        the normal rank.
    DimensionError, NonFiniteError, ComplexDataError
        For a non-square pencil or bad entries.

    Notes
    -----
    Only orthogonal transformations are used (SVD, QR, RQ and RZ factorizations, Givens
    rotations), and every
    block declared negligible by a rank decision is set to zero, so the result is the
    exact split of a pencil within about ``tol`` of the data: backward stable.  The
    infinite part is in staircase form: with ``nu_k`` the number of Jordan blocks at
    infinity of order ``>= k``, ``Ei`` is zero on and below the block diagonal of the
    partition ``infinite_staircase``, and its blocks ``(k, k+1)`` (``"infinite_first"``)
    have full column rank.  A non-regular pencil is detected by the same rank decisions
    (a right Kronecker block appears in the staircase).

    References
    ----------
    P. Van Dooren, "The computation of Kronecker's canonical form of a singular pencil",
    Linear Algebra Appl. 27 (1979) 103-140.
    T. Beelen and P. Van Dooren, Linear Algebra Appl. 105 (1988) 9-65.

    Examples
    --------
    >>> import numpy as np
    >>> from descriptor.pencil import finite_infinite_split
    >>> A = np.array([[1.0, 2, 0], [0, 1, 0], [0, 0, 1]])
    >>> E = np.array([[1.0, 0, 0], [0, 0, 1], [0, 0, 0]])
    >>> sp = finite_infinite_split(A, E)
    >>> sp.n_finite, sp.infinite_divisors
    (1, (2,))
    >>> bool(np.allclose(sp.Q.T @ A @ sp.Z, sp.A)) and bool(np.allclose(sp.A[1:, :1], 0))
    True
    """
    if order not in _ORDERS:
        raise ArgumentError(f"order must be one of {_ORDERS}, got {order!r}")
    A, E = as_square_pencil(A, E)
    n = A.shape[0]
    c = time_scale(A, E, atol, rtol)
    if c != 1.0:
        A = c * A  # exact: c is a power of two
    tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    check_scaling(A, E, tol, atol=atol, rtol=rtol, what="finite_infinite_split")
    red = reduce_pencil(
        A,
        E,
        tol,
        accumulate=True,
        left=False,
        order="right_first" if order == "infinite_first" else "finite_first",
    )
    blocks = red.right_blocks
    nonreg = len(right_indices_from(blocks))
    if nonreg or not red.left_done:
        nrank = n - nonreg
        raise SingularPencilError(
            f"the pencil sE - A is singular: its normal rank is {nrank} < {n}, so "
            "det(sE - A) vanishes identically; a regular pencil is required",
            normal_rank=nrank,
            size=n,
        )
    n_inf = sum(nu for nu, _ in blocks)
    n_f = n - n_inf
    # exact zeros in the (2,1) block (they are exact already, by construction)
    sizes = tuple(int(nu) for nu, _ in blocks if nu > 0)
    if order == "finite_first":
        sizes = sizes[::-1]
        Aout, Eout = red.A, red.E
        Aout[n_f:, :n_f] = 0.0
        Eout[n_f:, :n_f] = 0.0
    else:
        Aout, Eout = red.A, red.E
        Aout[n_inf:, :n_inf] = 0.0
        Eout[n_inf:, :n_inf] = 0.0
    if c != 1.0:
        Aout = Aout / c  # back in the units of the data (exact)
    for M in (red.Q, red.Z, Aout, Eout):
        M.setflags(write=False)
    return FiniteInfiniteSplit(
        Q=red.Q,
        Z=red.Z,
        A=Aout,
        E=Eout,
        n_finite=int(n_f),
        infinite_divisors=infinite_divisors_from(blocks),
        infinite_staircase=sizes,
        order=order,
        tol=float(tol),
        decisions=tuple(red.decisions or ()),
        time_scale=float(c),
    )
