"""Admissible closed-loop eigenvectors of the pencil and robust (KNV) selection.

For a feedback ``u = -Kp x - Kd x'`` a vector ``v`` is a closed-loop eigenvector for the
finite eigenvalue ``lambda`` exactly when

.. math::

    (A - \\lambda E) v = B (K_p + \\lambda K_d) v \\in \\operatorname{Im} B,

so the admissible eigenvectors form the subspace ``S(lambda) = ker U2' (A - lambda E)`` with
``U2`` an orthonormal basis of ``(Im B)^perp``; it does not depend on the gains.  For a
controllable ``lambda`` its dimension is ``rank B``.

The Kautsky-Nichols-Van Dooren method 0 (1985) chooses one vector per requested pole in its
subspace, column after column, as the projection onto ``S(lambda)`` of the direction
orthogonal to all other columns, which increases ``|det V|`` for unit columns and so drives
``V`` towards a well-conditioned matrix.  Fixed columns (the kernel of ``E`` for
proportional feedback) take part in the orthogonality but are never changed.  A complex
pair ``v, conj(v)`` is updated together: with ``y1, y2`` a real orthonormal basis of the
complement of the other columns, the ideal pair is ``y1 +- i y2`` (orthogonal to the others
and with ``v^T v = 0``, i.e. ``v`` orthogonal to ``conj(v)``), and ``v`` is the projection
of the better of the two onto ``S(lambda)``.  All of this works on the real representation
``[Re v, Im v]`` of a pair.
"""

import numpy as np
import scipy.linalg as sla

__all__ = ["admissible_basis", "knv", "real_lambda"]


def admissible_basis(A, E, U2, lam, dim):
    """Orthonormal basis (``n x dim``) of ``ker U2' (A - lam E)``.

    ``dim`` is ``rank B``; the basis consists of the right singular vectors of the ``dim``
    smallest singular values (exactly the kernel for a controllable ``lam``).
    """
    n = A.shape[0]
    if U2.shape[1] == 0:
        return np.eye(n, dtype=complex if lam.imag else float)
    if lam.imag == 0:
        M = U2.T @ (A - lam.real * E)
    else:
        M = U2.T @ (A - lam * E)
    _, _, vh = sla.svd(M, full_matrices=True, lapack_driver="gesdd")
    return vh[n - dim :].conj().T


def real_lambda(blocks):
    """Real block diagonal ``Lambda_r`` of the real representation of the pole blocks."""
    N = sum(size for _, size in blocks)
    L = np.zeros((N, N))
    j = 0
    for lam, size in blocks:
        if size == 1:
            L[j, j] = lam.real
        else:
            a, b = lam.real, lam.imag
            L[j : j + 2, j : j + 2] = [[a, b], [-b, a]]
        j += size
    return L


def _log_det(X):
    if X.shape[1] == 0:
        return 0.0
    sign, logdet = np.linalg.slogdet(X)
    return logdet if sign != 0 else -np.inf


def knv(bases, blocks, fixed, *, maxiter=30, rtol=1e-3, robust=True, seed=0):
    """Robust choice of the real eigenvector matrix ``Vr`` (one column or pair per block).

    Parameters
    ----------
    bases : list of ndarray
        ``bases[k]`` an orthonormal basis of the admissible subspace of block ``k``
        (complex for a pair, for its member with positive imaginary part).
    blocks : list of (complex, int)
        The pole blocks.
    fixed : (n, f) ndarray
        Fixed orthonormal columns (may be empty); ``N + f = n`` with ``N`` the number of
        poles.
    maxiter : int
        Maximum number of sweeps.
    rtol : float
        Stop when a sweep increases ``log|det|`` of the unit-column matrix by less than
        ``rtol``.
    robust : bool
        False: return the (generic, random) starting vectors without sweeps.
    seed : int
        Seed of the generic starting vectors (the result is deterministic).

    Returns
    -------
    Vr : (n, N) ndarray
        Real representation, unit complex columns (``|Re v|^2 + |Im v|^2 = 1``).
    sweeps : int
        Number of sweeps performed.
    """
    n = fixed.shape[0]
    N = sum(size for _, size in blocks)
    rng = np.random.default_rng(seed)
    Vr = np.zeros((n, N))
    j = 0
    for S, (_lam, size) in zip(bases, blocks, strict=True):
        d = S.shape[1]
        if size == 1:
            v = S @ rng.standard_normal(d)
            v = v.real
            Vr[:, j] = v / np.linalg.norm(v)
        else:
            v = S @ (rng.standard_normal(d) + 1j * rng.standard_normal(d))
            v = v / np.linalg.norm(v)
            Vr[:, j], Vr[:, j + 1] = v.real, v.imag
        j += size
    if not robust or N == 0:
        return Vr, 0
    X = np.hstack([Vr, fixed])
    best = _log_det(X)
    sweeps = 0
    for _ in range(int(maxiter)):
        sweeps += 1
        j = 0
        for S, (_lam, size) in zip(bases, blocks, strict=True):
            cols = list(range(j, j + size))
            others = np.delete(X, cols, axis=1)
            Q, _ = sla.qr(others, mode="full")
            Y = Q[:, n - size :]
            if size == 1:
                c = S.T @ Y[:, 0] if not np.iscomplexobj(S) else (S.conj().T @ Y[:, 0]).real
                v = S @ c
                v = np.real(v)
                nv = np.linalg.norm(v)
                if nv > 1e-12:
                    X[:, j] = v / nv
            else:
                y1, y2 = Y[:, 0], Y[:, 1]
                best_c, best_norm = None, 0.0
                for w in (y1 + 1j * y2, y1 - 1j * y2):
                    c = S.conj().T @ w
                    nc = np.linalg.norm(c)
                    if nc > best_norm:
                        best_c, best_norm = c, nc
                if best_c is not None and best_norm > 1e-12:
                    v = S @ best_c
                    v = v / np.linalg.norm(v)
                    X[:, j], X[:, j + 1] = v.real, v.imag
            j += size
        cur = _log_det(X)
        if cur - best < rtol and np.isfinite(best):
            best = max(best, cur)
            break
        best = cur
    return X[:, :N].copy(), sweeps
