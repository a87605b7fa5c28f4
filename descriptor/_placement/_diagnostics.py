"""Verification and diagnostics of a closed-loop pencil ``s E_K - A_K``.

Structure (regularity, number of finite eigenvalues, index) comes from the orthogonal
finite/infinite split of the pencil layer, i.e. from rank decisions; QZ is applied to the
finite part only.  For a simple finite eigenvalue ``lambda`` with right and left
eigenvectors ``x``, ``y`` the normwise (absolute) condition number is

.. math::

    \\kappa(\\lambda) = \\frac{(\\lVert A_K\\rVert_2 + |\\lambda| \\lVert E_K\\rVert_2)
    \\lVert x\\rVert_2 \\lVert y\\rVert_2}{|y^H E_K x|}

(Higham and Higham 1998): a perturbation of relative size ``eta`` in ``A_K`` and ``E_K``
moves ``lambda`` by at most ``kappa eta`` to first order.  The backward error of an
approximate eigenpair ``(lambda, x)`` is
``||(A_K - lambda E_K) x|| / ((||A_K|| + |lambda| ||E_K||) ||x||)`` and that of an
approximate eigenvalue alone ``sigma_min(A_K - lambda E_K) / (||A_K|| + |lambda| ||E_K||)``
(Higham and Higham 1998; Frayssé and Toumazou 1998).
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..exceptions import InfeasiblePlacementError, SingularPencilError
from ..pencil import finite_infinite_split
from ._poles import match

__all__ = ["analyse"]


@dataclass(frozen=True)
class ClosedLoopReport:
    poles: np.ndarray
    condition: np.ndarray
    eigen_residual: float
    pole_backward_error: float
    n_finite: int
    index: int
    infinite_divisors: tuple
    norm_A: float
    norm_E: float


def _norm2(M):
    return float(sla.svdvals(M)[0]) if M.size else 0.0


def analyse(A_K, E_K, requested, *, atol=None, rtol=None, time=1.0, rows=None, states=None):
    """Verify a closed loop and compute its diagnostics.

    ``requested`` (the poles the design promises, uncontrollable ones included) fixes the
    order of the returned achieved poles (optimal assignment).  The rank decisions are
    made on the pencil in the units of the design (:class:`descriptor.design._problem.Scaling`):
    ``time Dl A_K Dr``, ``Dl E_K Dr`` with ``Dl = diag(rows)``, ``Dr = diag(states)``
    (identities when None), so that they do not depend on the units of time (nor, with
    the diagonal scalings of a balanced design, on those of the states and equations);
    the poles, their condition numbers, the residual and the backward errors are those of
    ``(A_K, E_K)`` itself, in the original units (the eigenvectors of the scaled pencil
    are mapped back: ``x = Dr x_s``, ``y = Dl y_s``).

    Raises
    ------
    InfeasiblePlacementError
        ``reason="verification_failed"`` if the closed-loop pencil is singular by the
        pencil layer's rank decisions.
    """
    A_K, E_K = np.asarray(A_K), np.asarray(E_K)
    n = A_K.shape[0]
    nA, nE = _norm2(A_K), _norm2(E_K)
    if n == 0:
        z = np.zeros(0)
        return ClosedLoopReport(z.astype(complex), z, 0.0, 0.0, 0, 0, (), nA, nE)
    dl = np.ones(n) if rows is None else np.asarray(rows, dtype=float)
    dr = np.ones(n) if states is None else np.asarray(states, dtype=float)
    A_s = time * ((dl[:, None] * A_K) * dr[None, :])
    E_s = (dl[:, None] * E_K) * dr[None, :]
    try:
        sp = finite_infinite_split(A_s, E_s, atol=atol, rtol=rtol, order="finite_first")
    except SingularPencilError as exc:
        raise InfeasiblePlacementError(
            "internal verification failed: the computed closed-loop pencil is singular "
            f"(normal rank {exc.normal_rank} < {n}); no gains are returned",
            reason="verification_failed",
        ) from None
    nf = sp.n_finite
    index = max(sp.infinite_divisors, default=0)
    if nf == 0:
        lam = np.zeros(0, dtype=complex)
        kap = np.zeros(0)
        resid = 0.0
    else:
        w_s, X_s, Y_s = _eigenvectors(sp, n)
        lam = w_s / time
        X, Y = dr[:, None] * X_s, dl[:, None] * Y_s
        denom = np.abs(np.einsum("ij,ij->j", Y.conj(), E_K @ X))
        scale = nA + np.abs(lam) * nE
        with np.errstate(divide="ignore"):
            kap = np.where(
                denom > 0,
                scale * np.linalg.norm(X, axis=0) * np.linalg.norm(Y, axis=0) / denom,
                np.inf,
            )
        R = A_K @ X - (E_K @ X) * lam[None, :]
        resid = float(np.max(np.linalg.norm(R, axis=0) / (scale * np.linalg.norm(X, axis=0))))
    requested = np.asarray(requested, dtype=complex)
    if requested.size == nf and nf:
        perm = match(lam, requested)
        lam, kap = lam[perm], kap[perm]
    pbe = 0.0
    for z in requested:
        sv = sla.svdvals(A_K - z * E_K)[-1]
        pbe = max(pbe, float(sv / (nA + abs(z) * nE)))
    return ClosedLoopReport(lam, kap, resid, pbe, nf, index, sp.infinite_divisors, nA, nE)


def _eigenvectors(sp, n):
    """Finite eigenvalues and right/left eigenvectors (columns) of the split pencil ``sp``
    (:func:`~descriptor.pencil.finite_infinite_split`, finite part first), in the
    coordinates of the pencil that was split."""
    nf = sp.n_finite
    w, vl, vr = sla.eig(sp.Af, sp.Ef, left=True, right=True)
    w = np.asarray(w, dtype=complex)
    X = sp.Z[:, :nf] @ vr
    Yt = np.zeros((n, nf), dtype=complex)
    Yt[:nf] = vl
    if nf < n:
        for i in range(nf):
            rhs = (sp.A12 - w[i] * sp.E12).conj().T @ vl[:, i]
            Yt[nf:, i] = -np.linalg.solve((sp.Ai - w[i] * sp.Ei).conj().T, rhs)
    return w, X, sp.Q @ Yt
