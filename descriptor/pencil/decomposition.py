"""Block diagonalization of block triangular pencils by generalized Sylvester equations.

Matrices in, matrices out: the kernel of :func:`descriptor.additive_decomposition`.
"""

import numpy as np
import scipy.linalg as sla

from ..tolerance import EPS
from .weierstrass import real_qz

__all__ = ["block_diagonalize", "ordered_finite_schur"]


def block_diagonalize(A11, E11, A22, E22, A12, E12):
    """Solve ``A11 R - L A22 = -A12``, ``E11 R - L E22 = -E12`` (LAPACK ``tgsyl``).

    Then

    .. math::

        \\begin{bmatrix} I & -L \\\\ 0 & I \\end{bmatrix}
        \\begin{bmatrix} sE_{11} - A_{11} & sE_{12} - A_{12} \\\\ 0 & sE_{22} - A_{22}
        \\end{bmatrix}
        \\begin{bmatrix} I & R \\\\ 0 & I \\end{bmatrix} =
        \\begin{bmatrix} sE_{11} - A_{11} & 0 \\\\ 0 & sE_{22} - A_{22} \\end{bmatrix}.

    The equations have a unique solution when the pencils ``sE11 - A11`` and
    ``sE22 - A22`` are regular and have no eigenvalue in common (finite or infinite).

    Parameters
    ----------
    A11, E11 : (n1, n1) ndarray
    A22, E22 : (n2, n2) ndarray
    A12, E12 : (n1, n2) ndarray

    Returns
    -------
    L, R : (n1, n2) ndarray
    dif : float
        LAPACK's estimate of the separation ``Dif[(A11, E11), (A22, E22)]`` (the smallest
        singular value of the Kronecker-product operator of the equations; Kågström and
        Poromaa 1996), ``inf`` when a block is empty, 0 when ``tgsyl`` had to perturb the
        problem (common eigenvalues).
    residual : float
        ``||A11 R - L A22 + A12||_F + ||E11 R - L E22 + E12||_F`` divided by
        ``(||A|| + ||E||)(1 + ||L|| + ||R||)`` (the relative backward error).

    Notes
    -----
    Both diagonal pencils are reduced to real generalized Schur form by the QZ algorithm,
    the transformed equations solved by ``dtgsyl`` (Kågström and Westin 1989, ``ijob=1``
    for the ``Dif`` estimate) and the solution transformed back.

    References
    ----------
    B. Kågström and L. Westin, "Generalized Schur methods with condition estimators for
    solving the generalized Sylvester equation", IEEE Trans. Automat. Control 34 (1989)
    745-751.  B. Kågström and P. Poromaa, "LAPACK-style algorithms and software for
    solving the generalized Sylvester equation and estimating the separation between
    regular matrix pairs", ACM Trans. Math. Software 22 (1996) 78-103.
    """
    n1, n2 = A11.shape[0], A22.shape[0]
    if n1 == 0 or n2 == 0:
        return np.zeros((n1, n2)), np.zeros((n1, n2)), float("inf"), 0.0
    S1, T1, Q1, Z1 = real_qz(A11, E11)
    S2, T2, Q2, Z2 = real_qz(A22, E22)
    Rt, Lt, scale, dif, info = sla.lapack.dtgsyl(
        np.ascontiguousarray(S1),
        np.ascontiguousarray(S2),
        -(Q1.T @ A12 @ Z2),
        np.ascontiguousarray(T1),
        np.ascontiguousarray(T2),
        -(Q1.T @ E12 @ Z2),
        trans="N",
        ijob=1,
    )
    if info < 0:  # pragma: no cover - an argument error would be a bug here
        raise np.linalg.LinAlgError(f"LAPACK dtgsyl: argument {-info} had an illegal value")
    R = Z1 @ (Rt / scale) @ Z2.T
    L = Q1 @ (Lt / scale) @ Q2.T
    res = np.linalg.norm(A11 @ R - L @ A22 + A12) + np.linalg.norm(E11 @ R - L @ E22 + E12)
    nrm = sum(np.linalg.norm(M) for M in (A11, A22, A12, E11, E22, E12))
    denom = max(nrm, EPS) * (1.0 + np.linalg.norm(L) + np.linalg.norm(R))
    return L, R, (float(dif) if info == 0 else 0.0), float(res / denom)


def ordered_finite_schur(A, E, select):
    """Real generalized Schur form of ``(A, E)`` (``E`` nonsingular) with selected
    eigenvalues first.

    Parameters
    ----------
    A, E : (n, n) ndarray
        A pencil with nonsingular ``E`` (a finite part).
    select : callable
        ``select(lambda)`` -> boolean array for an array of eigenvalues.

    Returns
    -------
    AA, EE, Q, Z : ndarray
        ``Q^T A Z = AA``, ``Q^T E Z = EE`` (quasi-) upper triangular.
    k : int
        Number of selected eigenvalues (the leading block).

    References
    ----------
    LAPACK ``dtgsen`` (through ``scipy.linalg.ordqz``); B. Kågström, "A direct method for
    reordering eigenvalues in the generalized real Schur form of a regular matrix pair
    (A, B)", in *Linear Algebra for Large Scale and Real-Time Applications*, 1993.
    """
    n = A.shape[0]
    if n == 0:
        return A, E, np.eye(0), np.eye(0), 0

    def sort(alpha, beta):
        return np.asarray(select(np.asarray(alpha) / np.asarray(beta)), dtype=bool)

    AA, EE, alpha, beta, Q, Z = sla.ordqz(A, E, sort=sort, output="real")
    k = int(np.count_nonzero(sort(alpha, beta)))
    return AA, EE, Q, Z, k
