"""Block diagonalization of block triangular pencils by generalized Sylvester equations.

The one kernel behind :func:`descriptor.additive_decomposition`, the norms, the Gramians
and the balanced reduction: matrices in, matrices out.

:func:`sylvester_decouple`
    the one wrapper of LAPACK ``dtgsyl`` (blocks in real generalized Schur form), with
    LAPACK's estimate of ``Dif``; :func:`sylvester_residual` its relative backward error;
:func:`block_diagonalize`
    the same for general diagonal blocks (QZ of both first);
:func:`decouple_finite_infinite`
    the finite and infinite parts of a regular pencil (from the orthogonal
    :func:`~descriptor.pencil.finite_infinite_split`), so that
    ``G = Cf (sEf - Af)^{-1} Bf + Ci (sEi - Ai)^{-1} Bi + D``; with ``select``, the selected
    finite eigenvalues against all the others (finite and infinite);
:func:`decouple_stable_unstable`
    the stable and unstable parts of a pencil with nonsingular ``E`` (ordered real QZ,
    :func:`ordered_finite_schur`).

All remove the coupling block of a block upper triangular pencil
``[[sE11 - A11, sE12 - A12], [0, sE22 - A22]]`` with the solution ``(R, L)`` of

.. math::

    A_{11} R - L A_{22} = -A_{12}, \\qquad E_{11} R - L E_{22} = -E_{12}

(LAPACK ``tgsyl``, Kågström and Poromaa 1996), which gives
``[[I, -L], [0, I]] (sE - A) [[I, R], [0, I]] = diag(sE11 - A11, sE22 - A22)``.  The
equation is uniquely solvable exactly when the two parts have no common eigenvalue (finite
or infinite); its conditioning is reported by LAPACK's estimate of ``Dif``.

References
----------
B. Kågström and L. Westin, "Generalized Schur methods with condition estimators for
solving the generalized Sylvester equation", IEEE Trans. Automat. Control 34 (1989)
745-751.  B. Kågström and P. Poromaa, "LAPACK-style algorithms and software for solving
the generalized Sylvester equation and estimating the separation between regular matrix
pairs", ACM Trans. Math. Software 22 (1996) 78-103.
"""

import warnings
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla

from ..exceptions import IllConditionedWarning, IllPosedError
from ..tolerance import EPS
from .evaluation import diagonal_blocks
from .split import finite_infinite_split
from .weierstrass import real_qz

__all__ = [
    "DecoupledSystem",
    "block_diagonalize",
    "decouple_finite_infinite",
    "decouple_stable_unstable",
    "ordered_finite_schur",
    "schur_eigenvalues",
    "sylvester_decouple",
    "sylvester_residual",
]


def sylvester_decouple(A11, E11, A12, E12, A22, E22, *, warn=True):
    """Solve ``A11 R - L A22 = -A12``, ``E11 R - L E22 = -E12`` for ``(R, L)``.

    Parameters
    ----------
    A11, E11 : (k, k) ndarray
        A pencil in real generalized Schur form (``A11`` upper quasi-triangular, ``E11``
        upper triangular).
    A22, E22 : (l, l) ndarray
        Idem.
    A12, E12 : (k, l) ndarray
        The coupling blocks.
    warn : bool, optional
        Warn when ``tgsyl`` had to perturb the problem (default True; callers that raise
        on a small ``dif`` pass False).

    Returns
    -------
    R, L : ndarray
        The solution.
    dif : float
        LAPACK's estimate of the separation ``Dif[(A11, E11), (A22, E22)]`` (the smallest
        singular value of the Kronecker-product operator of the equations), ``inf`` for an
        empty part, 0 when ``tgsyl`` had to perturb the problem (common eigenvalues).

    Warns
    -----
    IllConditionedWarning
        ``tgsyl`` reports common or very close eigenvalues (it perturbs the problem).

    Examples
    --------
    >>> import numpy as np
    >>> R, L, dif = sylvester_decouple(np.array([[-1.0]]), np.eye(1), np.array([[2.0]]),
    ...                                np.zeros((1, 1)), np.array([[1.0]]), np.eye(1))
    >>> float(R[0, 0]), float(L[0, 0])
    (1.0, 1.0)
    """
    k, l = A12.shape
    if k == 0 or l == 0:
        return np.zeros((k, l)), np.zeros((k, l)), np.inf
    R, L, scale, dif, info = sla.lapack.dtgsyl(
        np.asfortranarray(A11),
        np.asfortranarray(A22),
        np.asfortranarray(-A12),
        np.asfortranarray(E11),
        np.asfortranarray(E22),
        np.asfortranarray(-E12),
        trans="N",
        ijob=1,
    )
    if info < 0:  # pragma: no cover - an argument error would be a bug here
        raise np.linalg.LinAlgError(f"LAPACK dtgsyl: argument {-info} had an illegal value")
    if info > 0:
        if warn:
            warnings.warn(
                "the two parts of the pencil have (nearly) common eigenvalues: the generalized "
                "Sylvester equation that decouples them is ill-conditioned (LAPACK tgsyl "
                "perturbed it)",
                IllConditionedWarning,
                stacklevel=3,
            )
        dif = 0.0
    return R / scale, L / scale, float(dif)


def sylvester_residual(A11, E11, A12, E12, A22, E22, R, L):
    """Relative backward error of a solution ``(R, L)`` of :func:`sylvester_decouple`.

    ``(||A11 R - L A22 + A12||_F + ||E11 R - L E22 + E12||_F)`` divided by
    ``(sum of the norms of the six blocks) (1 + ||L||_F + ||R||_F)``; 0 for an empty part.
    """
    if R.size == 0:
        return 0.0
    res = np.linalg.norm(A11 @ R - L @ A22 + A12) + np.linalg.norm(E11 @ R - L @ E22 + E12)
    nrm = sum(np.linalg.norm(M) for M in (A11, A22, A12, E11, E22, E12))
    return float(res / (max(nrm, EPS) * (1.0 + np.linalg.norm(L) + np.linalg.norm(R))))


def block_diagonalize(A11, E11, A22, E22, A12, E12):
    """Solve ``A11 R - L A22 = -A12``, ``E11 R - L E22 = -E12`` for general blocks.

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
        As in :func:`sylvester_decouple` (``inf`` when a block is empty, 0 when ``tgsyl``
        had to perturb the problem).
    residual : float
        :func:`sylvester_residual` of the solution on the given blocks.

    Notes
    -----
    Both diagonal pencils are reduced to real generalized Schur form by the QZ algorithm,
    the transformed equations solved by :func:`sylvester_decouple` and the solution
    transformed back.

    References
    ----------
    Kågström and Westin 1989; Kågström and Poromaa 1996 (see the module).

    Examples
    --------
    >>> import numpy as np
    >>> L, R, dif, res = block_diagonalize(np.array([[-1.0]]), np.eye(1), np.array([[1.0]]),
    ...                                    np.eye(1), np.array([[2.0]]), np.zeros((1, 1)))
    >>> float(R[0, 0]), float(L[0, 0]), res < 1e-15
    (1.0, 1.0, True)
    """
    n1, n2 = A11.shape[0], A22.shape[0]
    if n1 == 0 or n2 == 0:
        return np.zeros((n1, n2)), np.zeros((n1, n2)), float("inf"), 0.0
    S1, T1, Q1, Z1 = real_qz(A11, E11)
    S2, T2, Q2, Z2 = real_qz(A22, E22)
    Rt, Lt, dif = sylvester_decouple(S1, T1, Q1.T @ A12 @ Z2, Q1.T @ E12 @ Z2, S2, T2, warn=False)
    R = Z1 @ Rt @ Z2.T
    L = Q1 @ Lt @ Q2.T
    return L, R, dif, sylvester_residual(A11, E11, A12, E12, A22, E22, R, L)


def schur_eigenvalues(S, T):
    """Eigenvalues of a pencil in real generalized Schur form, in the order of its blocks."""
    out = np.empty(S.shape[0], dtype=complex)
    for i, size in diagonal_blocks(S):
        if size == 2:
            out[i : i + 2] = sla.eigvals(S[i : i + 2, i : i + 2], T[i : i + 2, i : i + 2])
        else:
            out[i] = S[i, i] / T[i, i] if T[i, i] != 0 else np.inf
    return out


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
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.asarray(select(np.asarray(alpha) / np.asarray(beta)), dtype=bool)

    AA, EE, _, _, Q, Z = sla.ordqz(A, E, sort=sort, output="real", check_finite=False)
    with np.errstate(divide="ignore", invalid="ignore"):
        sel = np.asarray(select(schur_eigenvalues(AA, EE)), dtype=bool)
    k = n if sel.all() else int(np.argmin(sel))  # the selected ones lead
    return AA, EE, Q, Z, k


@dataclass(frozen=True, eq=False, repr=False)
class DecoupledSystem:
    """Two decoupled subsystems of ``(A, E, B, C)`` (result of the ``decouple_*`` functions).

    ``G(s) = C1 (sE1 - A1)^{-1} B1 + C2 (sE2 - A2)^{-1} B2 (+ D)``.  The state of the
    original system is ``x = T1 x1 + T2 x2``; the equations are ``W1^T (E x' - A x - B u)``
    and ``W2^T (...)``, i.e. ``W1^T A T1 = A1``, ``W1^T E T1 = E1``, ``W1^T B = B1``,
    ``C T1 = C1``, ``W1^T A T2 = 0`` and the same for part 2.

    Attributes
    ----------
    A1, E1, B1, C1 : ndarray
        First part (finite, selected, resp. stable); ``(A1, E1)`` in real generalized
        Schur form.
    A2, E2, B2, C2 : ndarray
        Second part (infinite, the others, resp. unstable).
    T1, T2, W1, W2 : ndarray
        The right and left bases above (``n x n1`` and ``n x n2``).
    dif : float
        LAPACK's estimate of the separation of the two parts.
    R, L : ndarray
        The solution of the generalized Sylvester equation (``n1 x n2``).
    residual : float
        Its relative backward error (:func:`sylvester_residual`).
    """

    A1: np.ndarray
    E1: np.ndarray
    B1: np.ndarray
    C1: np.ndarray
    A2: np.ndarray
    E2: np.ndarray
    B2: np.ndarray
    C2: np.ndarray
    T1: np.ndarray
    T2: np.ndarray
    W1: np.ndarray
    W2: np.ndarray
    dif: float
    R: np.ndarray
    L: np.ndarray
    residual: float

    @property
    def n1(self):
        return self.A1.shape[0]

    @property
    def n2(self):
        return self.A2.shape[0]

    def __repr__(self):
        return f"DecoupledSystem(n1={self.n1}, n2={self.n2}, dif={self.dif:.3g})"


def _decouple(Q, Z, At, Et, k, B, C, *, warn):
    """Decouple ``Q^T (A, E) Z = (At, Et)``, block upper triangular in real generalized
    Schur form with ``k`` leading states: the one Sylvester solve and its residual."""
    i1, i2 = slice(0, k), slice(k, At.shape[0])
    blocks = (At[i1, i1], Et[i1, i1], At[i1, i2], Et[i1, i2], At[i2, i2], Et[i2, i2])
    R, L, dif = sylvester_decouple(*blocks, warn=warn)
    Q1, Q2, Z1, Z2 = Q[:, i1], Q[:, i2], Z[:, i1], Z[:, i2]
    W1 = Q1 - Q2 @ L.T
    T2 = Z2 + Z1 @ R
    return DecoupledSystem(
        A1=At[i1, i1],
        E1=Et[i1, i1],
        B1=W1.T @ B,
        C1=C @ Z1,
        A2=At[i2, i2],
        E2=Et[i2, i2],
        B2=Q2.T @ B,
        C2=C @ T2,
        T1=Z1,
        T2=T2,
        W1=W1,
        W2=Q2,
        dif=float(dif),
        R=R,
        L=L,
        residual=sylvester_residual(*blocks, R, L),
    )


def decouple_finite_infinite(
    A, E, B, C, *, atol=None, rtol=None, split=None, select=None, check=True
):
    """Split ``(A, E, B, C)`` into decoupled finite and infinite subsystems.

    With the orthogonal finite-first split ``Q^T (sE - A) Z`` (:func:`finite_infinite_split`),
    the real QZ ``(Af, Ef) = Qf (S, T) Zf^T`` of its finite part and the solution of the
    generalized Sylvester equation that removes the coupling,

    .. math::

        G(s) = C (sE - A)^{-1} B
             = C_f (sT - S)^{-1} B_f + C_i (sE_i - A_i)^{-1} B_i ,

    where ``T`` is nonsingular and ``Ai^{-1} Ei`` nilpotent, so that the first term is
    proper and the second a polynomial ``-sum_k Ci (Ai^{-1} Ei)^k Ai^{-1} Bi s^k``.

    With ``select``, the QZ of the finite part is ordered (:func:`ordered_finite_schur`)
    and part 1 holds the selected finite eigenvalues, part 2 the other finite ones and the
    infinite ones (still block upper triangular, in real generalized Schur form since
    ``(Ai, Ei)`` is triangular).

    Parameters
    ----------
    A, E : (n, n) ndarray
        A regular pencil.
    B : (n, m) ndarray
    C : (p, n) ndarray
    atol, rtol : float, optional
        Tolerances of the split (see :func:`finite_infinite_split`; with the default the
        decisions are made on the time-normalized pencil ``(c A, E)``, and so is the
        separation test below).
    split : FiniteInfiniteSplit, optional
        A finite-first split of ``(A, E)`` already computed, its ``A`` blocks in the units
        of the data (``time_scale`` the factor ``c`` on which its decisions were made).
    select : callable, optional
        ``select(lambda)`` -> boolean array: the finite eigenvalues of part 1 (default:
        all of them).
    check : bool, optional
        Raise when the parts are not separated (default True).

    Returns
    -------
    DecoupledSystem
        Part 1 is the finite (selected) part (in real generalized Schur form), part 2 the
        rest.

    Raises
    ------
    IllPosedError
        ``check`` and LAPACK's estimate of the separation of the two parts is not above the
        rank threshold of the split (finite eigenvalues of enormous modulus that a
        perturbation within the tolerance moves to infinity, or selected and other
        eigenvalues too close).
    SingularPencilError
        The pencil is singular.

    References
    ----------
    B. Kågström and P. Van Dooren, "A generalized state-space approach for the additive
    decomposition of a transfer matrix", Int. J. Numer. Linear Algebra Appl. 1 (1992)
    165-181.

    Examples
    --------
    >>> import numpy as np
    >>> A = np.array([[-1.0, 1], [0, 1]]); E = np.array([[1.0, 0], [0, 0]])
    >>> d = decouple_finite_infinite(A, E, np.array([[0.0], [1]]), np.array([[1.0, 1]]))
    >>> d.n1, d.n2
    (1, 1)
    >>> s = 2.0j; G = (np.array([[1.0, 1]]) @ np.linalg.solve(s * E - A, [[0.0], [1]]))[0, 0]
    >>> Gd = d.C1 @ np.linalg.solve(s * d.E1 - d.A1, d.B1) + d.C2 @ np.linalg.solve(
    ...     s * d.E2 - d.A2, d.B2)
    >>> bool(abs(Gd[0, 0] - G) < 1e-14)
    True
    """
    sp = split if split is not None else finite_infinite_split(A, E, atol=atol, rtol=rtol)
    if sp.order != "finite_first":  # pragma: no cover - internal misuse
        raise ValueError("a finite-first split is required")
    nf, n = sp.n_finite, sp.n
    Q, Z = np.array(sp.Q), np.array(sp.Z)
    At, Et = np.array(sp.A), np.array(sp.E)
    k = nf
    if nf:
        if select is None:
            S, T, Qf, Zf = real_qz(At[:nf, :nf], Et[:nf, :nf])
        else:
            S, T, Qf, Zf, k = ordered_finite_schur(At[:nf, :nf], Et[:nf, :nf], select)
        Q[:, :nf] = Q[:, :nf] @ Qf
        Z[:, :nf] = Z[:, :nf] @ Zf
        At[:nf, :nf], Et[:nf, :nf] = S, T
        At[:nf, nf:] = Qf.T @ At[:nf, nf:]
        Et[:nf, nf:] = Qf.T @ Et[:nf, nf:]
        At[nf:, :nf] = 0.0  # exact zeros below the diagonal blocks
        Et[nf:, :nf] = 0.0
    c = float(getattr(sp, "time_scale", 1.0))
    if c != 1.0:
        # the decisions of the split were made on (c A, E): the separation Dif is measured
        # there too (the solution (R, L) of the Sylvester equation does not change when
        # A11, A12, A22 are multiplied by c); the A blocks come back divided by c, exactly
        d = _decouple(Q, Z, c * At, Et, k, B, C, warn=False)
        A1, A2 = d.A1 / c, d.A2 / c
        d = replace(d, A1=A1, A2=A2)
    else:
        d = _decouple(Q, Z, At, Et, k, B, C, warn=False)
    if check and 0 < k < n and not d.dif > sp.tol:
        what = (
            "the finite and the infinite eigenvalues"
            if select is None
            else "the selected and the other eigenvalues"
        )
        raise IllPosedError(
            f"{what} of sE - A are not separated at the rank threshold {sp.tol:.3g}: LAPACK "
            f"tgsyl estimates their separation Dif = {d.dif:.3g}, so finite eigenvalues of "
            "enormous modulus cannot be told from infinite ones; rescale the system "
            "(descriptor.balance) or pass an atol"
        )
    return d


def decouple_stable_unstable(A, E, B, C, *, discrete=False, offset=0.0):
    """Split a system with nonsingular ``E`` into decoupled stable and unstable parts.

    The real QZ of ``(A, E)`` is reordered (:func:`ordered_finite_schur`) so that the
    eigenvalues with ``Re(lambda) < -offset`` (continuous time) or ``|lambda| < 1 - offset``
    (discrete time) come first, and the coupling is removed by :func:`sylvester_decouple`.

    Parameters
    ----------
    A, E : (n, n) ndarray
        ``E`` nonsingular.
    B : (n, m) ndarray
    C : (p, n) ndarray
    discrete : bool, optional
    offset : float, optional
        Stability margin (default 0).

    Returns
    -------
    DecoupledSystem
        Part 1 stable, part 2 the rest (both in real generalized Schur form).

    Warns
    -----
    IllConditionedWarning
        ``tgsyl`` reports common or very close eigenvalues of the two parts.

    Examples
    --------
    >>> import numpy as np
    >>> A = np.array([[-1.0, 3], [0, 2]])
    >>> d = decouple_stable_unstable(A, np.eye(2), np.ones((2, 1)), np.ones((1, 2)))
    >>> d.n1, d.n2, float(d.A1[0, 0] / d.E1[0, 0]), float(d.A2[0, 0] / d.E2[0, 0])
    (1, 1, -1.0, 2.0)
    """
    if discrete:

        def select(lam):
            return np.abs(lam) < 1.0 - offset

    else:

        def select(lam):
            return np.real(lam) < -offset

    S, T, Q, Z, k = ordered_finite_schur(A, E, select)
    return _decouple(Q, Z, S, T, k, B, C, warn=True)
