"""Block diagonalization of block triangular pencils by a generalized Sylvester equation.

Two splits of a system ``(A, E, B, C)`` into independent subsystems, matrices in and matrices
out:

:func:`decouple_finite_infinite`
    the finite and infinite parts of a regular pencil (from the orthogonal
    :func:`~descriptor.pencil.finite_infinite_split`), so that
    ``G = Cf (sEf - Af)^{-1} Bf + Ci (sEi - Ai)^{-1} Bi + D``;
:func:`decouple_stable_unstable`
    the stable and unstable parts of a pencil with nonsingular ``E`` (ordered real QZ).

Both remove the coupling block of a block upper triangular pencil
``[[sE11 - A11, sE12 - A12], [0, sE22 - A22]]`` with the solution ``(R, L)`` of

.. math::

    A_{11} R - L A_{22} = -A_{12}, \\qquad E_{11} R - L E_{22} = -E_{12}

(LAPACK ``tgsyl``, Kågström and Poromaa 1996), which gives
``[[I, -L], [0, I]] (sE - A) [[I, R], [0, I]] = diag(sE11 - A11, sE22 - A22)``.  The
equation is uniquely solvable exactly when the two parts have no common eigenvalue; its
conditioning is reported by LAPACK's estimate of ``Dif``.
"""

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..exceptions import IllConditionedWarning, IllPosedError
from .split import finite_infinite_split

__all__ = [
    "DecoupledSystem",
    "decouple_finite_infinite",
    "decouple_stable_unstable",
    "sylvester_decouple",
    "schur_eigenvalues",
]


def sylvester_decouple(A11, E11, A12, E12, A22, E22):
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

    Returns
    -------
    R, L : ndarray
        The solution.
    dif : float
        LAPACK's estimate of ``Dif[(A11, E11), (A22, E22)]`` (``inf`` for an empty part).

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
        warnings.warn(
            "the two parts of the pencil have (nearly) common eigenvalues: the generalized "
            "Sylvester equation that decouples them is ill-conditioned (LAPACK tgsyl "
            "perturbed it)",
            IllConditionedWarning,
            stacklevel=3,
        )
        dif = 0.0
    return R / scale, L / scale, float(dif)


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
        First part (finite, resp. stable); ``(A1, E1)`` in real generalized Schur form.
    A2, E2, B2, C2 : ndarray
        Second part (infinite, resp. unstable).
    T1, T2, W1, W2 : ndarray
        The right and left bases above (``n x n1`` and ``n x n2``).
    dif : float
        LAPACK's estimate of the separation of the two parts.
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

    @property
    def n1(self):
        return self.A1.shape[0]

    @property
    def n2(self):
        return self.A2.shape[0]

    def __repr__(self):
        return f"DecoupledSystem(n1={self.n1}, n2={self.n2}, dif={self.dif:.3g})"


def _assemble(Q, Z, At, Et, k, R, L, B, C):
    """Decoupled data from ``Q^T (A, E) Z`` block triangular (``k`` leading states)."""
    Q1, Q2, Z1, Z2 = Q[:, :k], Q[:, k:], Z[:, :k], Z[:, k:]
    W1 = Q1 - Q2 @ L.T
    T2 = Z2 + Z1 @ R
    return DecoupledSystem(
        A1=At[:k, :k],
        E1=Et[:k, :k],
        B1=W1.T @ B,
        C1=C @ Z1,
        A2=At[k:, k:],
        E2=Et[k:, k:],
        B2=Q2.T @ B,
        C2=C @ T2,
        T1=Z1,
        T2=T2,
        W1=W1,
        W2=Q2,
        dif=np.inf,
    )


def decouple_finite_infinite(A, E, B, C, *, atol=None, rtol=None, split=None):
    """Split ``(A, E, B, C)`` into decoupled finite and infinite subsystems.

    With the orthogonal finite-first split ``Q^T (sE - A) Z`` (:func:`finite_infinite_split`),
    the real QZ ``(Af, Ef) = Qf (S, T) Zf^T`` of its finite part and the solution of the
    generalized Sylvester equation that removes the coupling,

    .. math::

        G(s) = C (sE - A)^{-1} B
             = C_f (sT - S)^{-1} B_f + C_i (sE_i - A_i)^{-1} B_i ,

    where ``T`` is nonsingular and ``Ai^{-1} Ei`` nilpotent, so that the first term is
    proper and the second a polynomial ``-sum_k Ci (Ai^{-1} Ei)^k Ai^{-1} Bi s^k``.

    Parameters
    ----------
    A, E : (n, n) ndarray
        A regular pencil.
    B : (n, m) ndarray
    C : (p, n) ndarray
    atol, rtol : float, optional
        Tolerances of the split (see :func:`finite_infinite_split`).
    split : FiniteInfiniteSplit, optional
        A finite-first split of ``(A, E)`` already computed.

    Returns
    -------
    DecoupledSystem
        Part 1 is the finite part (in real generalized Schur form), part 2 the infinite one.

    Raises
    ------
    IllPosedError
        LAPACK's estimate of the separation of the two parts is not above the rank threshold
        of the split (finite eigenvalues of enormous modulus that a perturbation within the
        tolerance moves to infinity).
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
    if nf:
        S, T, Qf, Zf = sla.qz(At[:nf, :nf], Et[:nf, :nf], output="real", check_finite=False)
        Q[:, :nf] = Q[:, :nf] @ Qf
        Z[:, :nf] = Z[:, :nf] @ Zf
        At[:nf, :nf], Et[:nf, :nf] = S, T
        At[:nf, nf:] = Qf.T @ At[:nf, nf:]
        Et[:nf, nf:] = Qf.T @ Et[:nf, nf:]
    R, L, dif = sylvester_decouple(
        At[:nf, :nf], Et[:nf, :nf], At[:nf, nf:], Et[:nf, nf:], At[nf:, nf:], Et[nf:, nf:]
    )
    if nf and nf < n and not dif > sp.tol:
        raise IllPosedError(
            "the finite and the infinite eigenvalues of sE - A are not separated at the rank "
            f"threshold {sp.tol:.3g}: LAPACK tgsyl estimates their separation Dif = {dif:.3g}, "
            "so finite eigenvalues of enormous modulus cannot be told from infinite ones; "
            "rescale the system (descriptor.balance) or pass an atol"
        )
    out = _assemble(Q, Z, At, Et, nf, R, L, B, C)
    return _with_dif(out, dif)


def schur_eigenvalues(S, T):
    """Eigenvalues of a pencil in real generalized Schur form, in the order of its blocks."""
    n = S.shape[0]
    out = np.empty(n, dtype=complex)
    i = 0
    while i < n:
        if i + 1 < n and S[i + 1, i] != 0:
            out[i : i + 2] = sla.eigvals(S[i : i + 2, i : i + 2], T[i : i + 2, i : i + 2])
            i += 2
        else:
            out[i] = S[i, i] / T[i, i] if T[i, i] != 0 else np.inf
            i += 1
    return out


def _with_dif(d, dif):
    return DecoupledSystem(**{**d.__dict__, "dif": float(dif)})


def decouple_stable_unstable(A, E, B, C, *, discrete=False, offset=0.0):
    """Split a system with nonsingular ``E`` into decoupled stable and unstable parts.

    The real QZ of ``(A, E)`` is reordered (LAPACK ``tgsen`` through ``scipy.linalg.ordqz``)
    so that the eigenvalues with ``Re(lambda) < -offset`` (continuous time) or
    ``|lambda| < 1 - offset`` (discrete time) come first, and the coupling is removed by
    :func:`sylvester_decouple`.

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

    Examples
    --------
    >>> import numpy as np
    >>> A = np.array([[-1.0, 3], [0, 2]])
    >>> d = decouple_stable_unstable(A, np.eye(2), np.ones((2, 1)), np.ones((1, 2)))
    >>> d.n1, d.n2, float(d.A1[0, 0] / d.E1[0, 0]), float(d.A2[0, 0] / d.E2[0, 0])
    (1, 1, -1.0, 2.0)
    """
    n = A.shape[0]
    if n == 0:
        z = np.zeros((0, 0))
        return DecoupledSystem(z, z, B[:0], C[:, :0], z, z, B[:0], C[:, :0], z, z, z, z, np.inf)

    if discrete:

        def select(alpha, beta):
            return np.abs(alpha) < (1.0 - offset) * np.abs(beta)

    else:

        def select(alpha, beta):
            with np.errstate(divide="ignore", invalid="ignore"):
                return (beta != 0) & (np.real(alpha / beta) < -offset)

    S, T, _, _, Q, Z = sla.ordqz(A, E, sort=select, output="real", check_finite=False)
    ev = schur_eigenvalues(S, T)
    sel = select(ev, np.ones_like(ev))
    k = int(np.argmin(sel)) if not sel.all() else n  # the selected ones lead
    R, L, dif = sylvester_decouple(S[:k, :k], T[:k, :k], S[:k, k:], T[:k, k:], S[k:, k:], T[k:, k:])
    return _with_dif(_assemble(Q, Z, S, T, k, R, L, B, C), dif)
