"""Weierstrass canonical form of a regular pencil ``sE - A``."""

import operator
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .._validation import as_matrix, as_square_pencil
from ..exceptions import ArgumentError, DimensionError, IllConditionedWarning
from ..tolerance import EPS
from ._staircase import svd_full, svd_values
from .split import FiniteInfiniteSplit, finite_infinite_split
from .structure import pencil_matrices

__all__ = ["WeierstrassForm", "WeierstrassCondition", "weierstrass", "nilpotent_jordan_form"]


@dataclass(frozen=True, eq=False)
class WeierstrassCondition:
    """How ill-conditioned the (non-orthogonal) Weierstrass decoupling was.

    The residuals ``||P E Q - diag(I, N)||`` and ``||P A Q - diag(J, I)||`` are of the order
    of ``eps * norm_P * norm_Q * max(||A||, ||E||)``; :attr:`error_scale` is the factor
    ``norm_P * norm_Q`` that multiplies the unit roundoff.

    Attributes
    ----------
    cond_P, cond_Q : float
        2-norm condition numbers of ``P`` and ``Q``.
    norm_P, norm_Q : float
        2-norm of ``P`` and ``Q``.
    sylvester_norm : float
        Frobenius norm of the solution ``(R, L)`` of the generalized Sylvester equation
        that decouples the finite and infinite parts (large: strong coupling).
    dif : float
        LAPACK's estimate (``tgsyl``, an upper bound) of
        ``Dif[(Sf, Tf), (I, N)]``, the separation of the finite from the infinite part; a
        small value means finite eigenvalues of very large modulus.  ``inf`` when one part
        is empty.
    jordan_cond : float
        Condition number of the basis of Jordan chains of the nilpotent part.
    finite_cond : float
        Condition number of ``Ef`` (the finite part is normalized by ``Ef^{-1}``).
    """

    cond_P: float
    cond_Q: float
    norm_P: float
    norm_Q: float
    sylvester_norm: float
    dif: float
    jordan_cond: float
    finite_cond: float

    @property
    def error_scale(self):
        """``norm_P * norm_Q``: expected residual size in units of ``eps * ||(A, E)||``."""
        return self.norm_P * self.norm_Q


@dataclass(frozen=True, eq=False, repr=False)
class WeierstrassForm:
    """Weierstrass form ``P E Q = diag(I, N)``, ``P A Q = diag(J, I)`` (see :func:`weierstrass`).

    Attributes
    ----------
    P, Q : (n, n) ndarray
        Nonsingular transformations.
    J : (n_f, n_f) ndarray
        Finite part, upper quasi-triangular (1 x 1 and 2 x 2 diagonal blocks; a 2 x 2 block
        carries a complex conjugate pair).  Its eigenvalues are the finite eigenvalues.
    N : (n_i, n_i) ndarray
        Nilpotent Jordan matrix (ones on the superdiagonal inside each block), blocks in
        the order ``infinite_blocks``.
    n_finite : int
    infinite_blocks : tuple of int
        Sizes of the Jordan blocks of ``N`` in the order in which they appear: decreasing.
    split : FiniteInfiniteSplit
        The orthogonal ``"finite_first"`` split the form was computed from.
    condition : WeierstrassCondition
        Conditioning of the non-orthogonal steps.
    """

    P: np.ndarray
    Q: np.ndarray
    J: np.ndarray
    N: np.ndarray
    n_finite: int
    infinite_blocks: tuple
    split: FiniteInfiniteSplit
    condition: WeierstrassCondition

    @property
    def n(self):
        return self.P.shape[0]

    @property
    def index(self):
        """Index of the pencil: the largest Jordan block at infinity (0 if none)."""
        return max(self.infinite_blocks, default=0)

    @property
    def E_canonical(self):
        """``diag(I, N)``."""
        return sla.block_diag(np.eye(self.n_finite), self.N)

    @property
    def A_canonical(self):
        """``diag(J, I)``."""
        return sla.block_diag(self.J, np.eye(self.n - self.n_finite))

    def residuals(self, A, E):
        """Relative residuals ``(||P E Q - diag(I, N)||, ||P A Q - diag(J, I)||)``.

        Both are divided by ``||P|| ||Q|| max(||A||, ||E||)`` (Frobenius norms), the scale
        of the rounding errors of the products; compare with a small multiple of ``eps``.
        """
        A, E = as_square_pencil(A, E)
        if self.n == 0:
            return 0.0, 0.0
        scale = (
            np.linalg.norm(self.P)
            * np.linalg.norm(self.Q)
            * max(np.linalg.norm(A), np.linalg.norm(E), np.finfo(float).tiny)
        )
        rE = np.linalg.norm(self.P @ E @ self.Q - self.E_canonical) / scale
        rA = np.linalg.norm(self.P @ A @ self.Q - self.A_canonical) / scale
        return float(rE), float(rA)

    def __repr__(self):
        c = self.condition
        return (
            f"WeierstrassForm(n={self.n}, n_finite={self.n_finite}, "
            f"infinite_blocks={self.infinite_blocks}, cond_P={c.cond_P:.3g}, "
            f"cond_Q={c.cond_Q:.3g})"
        )


def real_qz(A, B):
    """Real generalized Schur form ``A = Q S Z'``, ``B = Q T Z'`` (LAPACK ``dgges``).

    ``dgges`` can fail to converge on very structured pencils (several Jordan blocks of one
    eigenvalue), which scipy reports only by a warning and an incomplete form; the
    decomposition is then recomputed on an orthogonally equivalent pencil ``U (A, B) V``
    (seeded, so reproducible) and mapped back.
    """
    n = A.shape[0]
    rng = np.random.default_rng(n)
    U = V = np.eye(n)
    for _ in range(4):
        with warnings.catch_warnings():
            warnings.simplefilter("error", sla.LinAlgWarning)
            try:
                S, T, Qm, Zm = sla.qz(U @ A @ V, U @ B @ V, output="real", check_finite=False)
            except sla.LinAlgWarning:
                U = np.linalg.qr(rng.standard_normal((n, n)))[0]
                V = np.linalg.qr(rng.standard_normal((n, n)))[0]
                continue
        return S, T, U.T @ Qm, V @ Zm
    raise np.linalg.LinAlgError(
        f"the QZ iteration (LAPACK dgges) failed to converge on the {n} x {n} finite part"
    )


def _cond(M):
    s = svd_values(M)
    return float(s[0] / s[-1]) if s[-1] > 0 else float("inf")


def _jordan_nilpotent(sizes):
    """Nilpotent Jordan matrix with blocks of the given sizes (superdiagonal ones)."""
    k = int(sum(sizes))
    N = np.zeros((k, k))
    pos = 0
    for h in sizes:
        for j in range(h - 1):
            N[pos + j, pos + j + 1] = 1.0
        pos += h
    return N


def nilpotent_jordan_form(N0, sizes):
    """Jordan basis of a nilpotent matrix whose Jordan block sizes are known.

    Parameters
    ----------
    N0 : (k, k) array_like
        A (numerically) nilpotent matrix.
    sizes : sequence of int
        Sizes of its Jordan blocks (from rank decisions made elsewhere, e.g. the staircase of
        a pencil); they must add up to ``k``.

    Returns
    -------
    T : (k, k) ndarray
        Nonsingular, with ``N0 @ T ~= T @ N`` where ``N`` is the nilpotent Jordan matrix with
        blocks of the sizes in decreasing order (ones on the superdiagonal).
    N : (k, k) ndarray
        That Jordan matrix.
    blocks : tuple of int
        The block sizes in the order in which they appear in ``N`` (decreasing).

    Raises
    ------
    DimensionError
        ``N0`` is not square.
    NonFiniteError, ComplexDataError
        ``N0`` has NaN/Inf or complex entries.
    ArgumentError
        ``sizes`` are not integers, or they do not add up to the order of ``N0``, or they
        are not the Jordan block sizes of ``N0``: the computed basis is verified,
        ``||N0 T - T N||_F <= sqrt(eps) ||N0||_F ||T||_F`` and ``T`` with unit columns
        numerically nonsingular (condition below ``1 / sqrt(eps)``), otherwise the sizes
        are rejected.

    Notes
    -----
    An orthogonal staircase ``U' N0 U`` is computed first: with ``nu_j`` the number of
    blocks of size ``>= j``, step ``j`` moves the right singular vectors of the ``nu_j``
    smallest singular values of the trailing block to the front, so that ``ker N^j`` is
    spanned by the first ``nu_1 + ... + nu_j`` coordinates (the dimensions are given, so
    no tolerance is involved).  The generators of the chains of length ``j`` are an
    orthonormal basis of the complement of the range of the superdiagonal block
    ``(j, j+1)`` inside block ``j``, and the chains ``N^{j-1} v, ..., N v, v`` are the only
    non-orthogonal step.

    References
    ----------
    B. Kågström and A. Ruhe, "An algorithm for numerical computation of the Jordan normal
    form of a complex matrix", ACM Trans. Math. Software 6 (1980) 398-419.

    Examples
    --------
    >>> import numpy as np
    >>> N0 = np.array([[0.0, 2.0], [0.0, 0.0]])
    >>> T, N, blocks = nilpotent_jordan_form(N0, [2])
    >>> blocks, bool(np.allclose(N0 @ T, T @ N))
    ((2,), True)
    """
    N0 = as_matrix(N0, "N0")
    k = N0.shape[0]
    if N0.shape != (k, k):
        raise DimensionError(f"N0 must be a square matrix, got shape {N0.shape}")
    try:
        blocks = tuple(sorted((operator.index(h) for h in sizes if h > 0), reverse=True))
    except TypeError:
        raise ArgumentError(f"block sizes must be integers, got {sizes!r}") from None
    if sum(blocks) != k:
        raise ArgumentError(f"block sizes {blocks} do not add up to the order {k} of N0")
    if k == 0:
        return np.zeros((0, 0)), np.zeros((0, 0)), ()
    hmax = blocks[0]
    nu = [sum(1 for h in blocks if h >= j) for j in range(1, hmax + 1)]
    M = N0.copy()
    U = np.eye(k)
    off = 0
    for j in range(hmax - 1):
        sub = M[off:, off:]
        r = sub.shape[0]
        _, _, Vt = svd_full(sub)
        V = np.vstack([Vt[r - nu[j] :], Vt[: r - nu[j]]]).T
        M[:, off:] = M[:, off:] @ V
        M[off:, :] = V.T @ M[off:, :]
        U[:, off:] = U[:, off:] @ V
        M[off:, off : off + nu[j]] = 0.0
        off += nu[j]
    M[off:, off:] = 0.0
    starts = np.concatenate([[0], np.cumsum(nu)])
    chains = []
    for j in range(hmax, 0, -1):  # generators of chains of length j, longest first
        c = nu[j - 1] - (nu[j] if j < hmax else 0)
        if c == 0:
            continue
        rows = slice(starts[j - 1], starts[j])
        if j < hmax:
            Wl, _, _ = svd_full(M[rows, starts[j] : starts[j + 1]])
            G = Wl[:, nu[j] :]
        else:
            G = np.eye(nu[j - 1])
        for g in range(c):
            v = np.zeros(k)
            v[rows] = G[:, g]
            chain = [v]
            for _ in range(j - 1):
                chain.append(M @ chain[-1])
            chains.extend(chain[::-1])
    T = U @ np.column_stack(chains)
    N = _jordan_nilpotent(blocks)
    _verify_jordan_basis(N0, T, N, blocks)
    return T, N, blocks


def _verify_jordan_basis(N0, T, N, blocks):
    """Reject block sizes that are not those of ``N0`` (residual and rank of ``T``)."""
    bound = np.sqrt(EPS)
    res = float(np.linalg.norm(N0 @ T - T @ N))
    scale = float(np.linalg.norm(N0)) * float(np.linalg.norm(T))
    cols = np.linalg.norm(T, axis=0)
    sv = sla.svdvals(T / np.where(cols > 0, cols, 1.0)) if T.size else np.ones(1)
    if not (res <= bound * scale) or not (sv[-1] > bound * sv[0]):
        raise ArgumentError(
            f"the block sizes {blocks} are not the Jordan structure of N0: the basis built "
            f"for them has the residual ||N0 T - T N|| = {res:.3g} (relative "
            f"{res / scale if scale else np.inf:.3g}) and cond(T) = "  # columns scaled
            f"{sv[0] / sv[-1] if sv[-1] > 0 else np.inf:.3g}"
        )


def weierstrass(A, E=None, *, atol=None, rtol=None, balance=False):
    """Weierstrass canonical form of a regular pencil ``sE - A``.

    Computes nonsingular ``P``, ``Q`` with

    .. math::

        P E Q = \\begin{bmatrix} I & 0 \\\\ 0 & N \\end{bmatrix}, \\qquad
        P A Q = \\begin{bmatrix} J & 0 \\\\ 0 & I \\end{bmatrix},

    ``J`` (``n_f x n_f``) upper quasi-triangular with the finite eigenvalues, ``N``
    nilpotent in Jordan form.

    Parameters
    ----------
    A, E : (n, n) array_like
        A regular pencil, or a descriptor system given alone as ``A`` (its pencil
        ``sE - A``).
    atol, rtol : float, optional
        Tolerances of the rank decisions (see :func:`pencil_structure`).
    balance : bool, optional
        Balance the pencil first by TG01AD (:func:`balance_pencil`); ``P`` and ``Q`` then
        include the scalings and refer to the original pencil.  Default False.

    Returns
    -------
    WeierstrassForm
        ``P``, ``Q``, ``J``, ``N``, ``n_finite``, ``infinite_blocks`` (sizes of the blocks of
        ``N`` in order, decreasing), the orthogonal ``split`` it came from and the
        ``condition`` report.

    Raises
    ------
    SingularPencilError
        If the pencil is not regular (the message names the normal rank).
    DimensionError, NonFiniteError, ComplexDataError
        For a non-square pencil or bad entries.

    Warns
    -----
    IllConditionedWarning
        If LAPACK's ``tgsyl`` reports that the finite and infinite spectra are too close
        (finite eigenvalues of enormous modulus) and perturbed values had to be used.

    Notes
    -----
    1. Orthogonal split (:func:`finite_infinite_split`, ``"finite_first"``):
       ``Q0' (A, E) Z0 = ([[Af, A12], [0, Ai]], [[Ef, E12], [0, Ei]])``.
    2. Real QZ of the finite part: ``Af = Qf Sf Zf'``, ``Ef = Qf Tf Zf'``.
    3. Jordan form of the nilpotent ``N0 = Ai^{-1} Ei`` (:func:`nilpotent_jordan_form`, with
       the block sizes of the staircase): ``N0 T = T N``, so ``(T^{-1} Ai^{-1}) (Ai, Ei) T =
       (I, N)``.
    4. The coupling ``(C1, C2) = Qf' (A12, E12) T`` is removed by the generalized Sylvester
       equation ``Sf R - L = -C1``, ``Tf R - L N = -C2`` (LAPACK ``tgsyl``), and the finite
       block is normalized by ``Tf^{-1}``: ``J = Tf^{-1} Sf``.

    Then ``P = diag(Tf^{-1}, I) [[I, -L], [0, I]] diag(Qf', T^{-1} Ai^{-1}) Q0'`` and
    ``Q = Z0 diag(Zf, T) [[I, R], [0, I]]``.  Steps 3 and 4 are the only non-orthogonal
    ones; :class:`WeierstrassCondition` reports their conditioning.

    References
    ----------
    B. Kågström and P. Van Dooren, "A generalized state-space approach for the additive
    decomposition of a transfer matrix", Int. J. Numer. Linear Algebra Appl. 1 (1992)
    165-181.
    B. Kågström and P. Poromaa, "LAPACK-style algorithms and software for solving the
    generalized Sylvester equation and estimating the separation between regular matrix
    pairs", ACM Trans. Math. Software 22 (1996) 78-103.
    P. Van Dooren, Linear Algebra Appl. 27 (1979) 103-140.

    Examples
    --------
    >>> import numpy as np
    >>> from descriptor.pencil import weierstrass
    >>> A = np.array([[2.0, 1, 0], [0, 1, 0], [0, 0, 1]])
    >>> E = np.array([[1.0, 0, 0], [0, 0, 1], [0, 0, 0]])
    >>> W = weierstrass(A, E)
    >>> W.n_finite, W.infinite_blocks, W.J.round(10).tolist()
    (1, (2,), [[2.0]])
    >>> bool(np.allclose(W.P @ E @ W.Q, W.E_canonical))
    True
    >>> bool(np.allclose(W.P @ A @ W.Q, W.A_canonical))
    True
    """
    A, E = as_square_pencil(*pencil_matrices(A, E, "weierstrass"))
    dl = dr = None
    if balance:
        from .balance import balance_pencil

        (A, E), dl, dr = balance_pencil(A, E)
    sp = finite_infinite_split(A, E, atol=atol, rtol=rtol, order="finite_first")
    n, nf = sp.n, sp.n_finite
    ni = n - nf
    Af, Ef, Ai, Ei = sp.Af, sp.Ef, sp.Ai, sp.Ei
    A12, E12 = sp.A12, sp.E12
    # 2. QZ of the finite part
    if nf:
        Sf, Tf, Qf, Zf = real_qz(Af, Ef)
    else:
        Sf = Tf = Qf = Zf = np.zeros((0, 0))
    # 3. Jordan form of the nilpotent part
    if ni:
        N0 = sla.solve_triangular(Ai, Ei, check_finite=False)
        T, N, blocks = nilpotent_jordan_form(N0, sp.infinite_divisors)
        T_inv = np.linalg.inv(T)
        Pi = T_inv @ sla.solve_triangular(Ai, np.eye(ni), check_finite=False)
        jordan_cond = _cond(T)
    else:
        T = N = Pi = np.zeros((0, 0))
        blocks = ()
        jordan_cond = 1.0
    # 4. decoupling
    dif = np.inf
    R = np.zeros((nf, ni))
    L = np.zeros((nf, ni))
    if nf and ni:
        C1 = Qf.T @ A12 @ T
        C2 = Qf.T @ E12 @ T
        R, L, scale, dif, info = sla.lapack.dtgsyl(
            Sf, np.eye(ni), -C1, Tf, N, -C2, trans="N", ijob=1
        )
        if info < 0:  # pragma: no cover - argument error would be a bug here
            raise np.linalg.LinAlgError(f"LAPACK dtgsyl: argument {-info} had an illegal value")
        if info > 0:
            warnings.warn(
                "the finite and infinite parts of the pencil are very close (finite "
                "eigenvalues of enormous modulus); the Weierstrass decoupling is "
                "ill-conditioned",
                IllConditionedWarning,
                stacklevel=2,
            )
        if scale != 1.0:
            R = R / scale
            L = L / scale
    if nf:
        Tf_inv = sla.solve_triangular(Tf, np.eye(nf), check_finite=False)
        J = Tf_inv @ Sf
        J[np.tril_indices(nf, -2)] = 0.0
        finite_cond = _cond(Tf)
    else:
        Tf_inv = J = np.zeros((0, 0))
        finite_cond = 1.0
    # assemble P and Q
    left = np.zeros((n, n))
    left[:nf, :nf] = Tf_inv @ Qf.T
    left[:nf, nf:] = -(Tf_inv @ L) @ Pi
    left[nf:, nf:] = Pi
    P = left @ sp.Q.T
    right = np.zeros((n, n))
    right[:nf, :nf] = Zf
    right[:nf, nf:] = Zf @ R
    right[nf:, nf:] = T
    Q = sp.Z @ right
    if balance:
        P = P * dl[None, :]
        Q = dr[:, None] * Q
    if n:
        sP = svd_values(P)
        sQ = svd_values(Q)
        norm_P, cond_P = float(sP[0]), float(sP[0] / sP[-1])
        norm_Q, cond_Q = float(sQ[0]), float(sQ[0] / sQ[-1])
    else:
        norm_P = cond_P = norm_Q = cond_Q = 1.0
    cond = WeierstrassCondition(
        cond_P=cond_P,
        cond_Q=cond_Q,
        norm_P=norm_P,
        norm_Q=norm_Q,
        sylvester_norm=float(np.sqrt(np.linalg.norm(R) ** 2 + np.linalg.norm(L) ** 2)),
        dif=float(dif),
        jordan_cond=jordan_cond,
        finite_cond=finite_cond,
    )
    for M in (P, Q, J, N):
        M.setflags(write=False)
    return WeierstrassForm(
        P=P,
        Q=Q,
        J=J,
        N=N,
        n_finite=nf,
        infinite_blocks=blocks,
        split=sp,
        condition=cond,
    )
