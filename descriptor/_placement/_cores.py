"""The gain computations of :func:`descriptor.place` and :func:`descriptor.place_pd` on the
controllable part of the system.

:func:`p_core` computes a proportional gain for an R- and impulse controllable
``(A, E, B)`` (robust eigenvectors, or Varga's Schur method after an algebraic gain that
makes the pencil index one); :func:`pd_core` a proportional-plus-derivative pair for a
C-controllable one.  The inputs are raw arrays on the controllable part (the uncontrollable
modes are separated by the caller) and a rank threshold ``tol``; the caller verifies the
closed loop.  :mod:`descriptor.design` documents the algorithms and their references.
"""

import numpy as np
import scipy.linalg as sla

from ..exceptions import ArgumentError, InfeasiblePlacementError
from ..tolerance import default_rtol, numerical_rank
from ._completion import (
    AlgebraicPart,
    derivative_gain_structural,
    p_gains,
    pd_gains,
    svd_split,
)
from ._knv import admissible_basis, knv
from ._poles import blocks_to_poles, max_multiplicity, pole_blocks, pole_floor
from ._schur import SchurBreakdown, schur_place

__all__ = ["p_core", "pd_core"]


def _nonsingular(X):
    """Rank decision (default relative tolerance) on a matrix with unit columns."""
    n = X.shape[1]
    if n == 0:
        return True
    s = sla.svdvals(X)
    return bool(s[-1] > default_rtol(n) * np.linalg.norm(X, 1))


def p_core(A, E, B, poles, tol, method, eigenvectors, maxiter, weight):
    """Proportional feedback for an R- and impulse controllable ``(A, E, B)``: ``(K, method)``."""
    n, m = B.shape
    if n == 0:
        return np.zeros((m, 0)), "knv" if method != "schur" else "schur"
    alg = AlgebraicPart(A, E, B, tol)
    S = alg.S
    r = n - S.shape[1]
    if poles.size != r or not alg.feasible:
        raise InfeasiblePlacementError(
            "internal rank decisions on the controllable part are inconsistent "
            f"(rank E = {r}, {poles.size} poles to place)",
            reason="verification_failed",
        )
    blocks = pole_blocks(poles)
    U1, _, _, U2, _ = svd_split(B, tol)
    rho = U1.shape[1]
    d0 = S.shape[1] - numerical_rank(U2.T @ A @ S, tol) if S.shape[1] and U2.shape[1] else 0
    if S.shape[1] and not U2.shape[1]:
        d0 = S.shape[1]
    rho_eff = rho - d0
    mult = max_multiplicity(poles, pole_floor(A, E))
    if method == "knv" and mult > rho_eff:
        raise ArgumentError(
            f"method='knv' cannot assign a pole of multiplicity {mult}: eigenvector methods "
            f"allow at most {rho_eff} (the rank of B modulo ker E); use method='schur' or 'auto'"
        )
    use_schur = method == "schur" or mult > rho_eff
    if not use_schur:
        bases = [admissible_basis(A, E, U2, lam, rho) for lam, _ in blocks]
        Vr, _ = knv(bases, blocks, S, maxiter=maxiter, robust=eigenvectors == "robust")
        if _nonsingular(np.hstack([Vr, S])):
            K = p_gains(A, E, B, Vr, blocks, blocks_to_poles(blocks), alg, tol, weight=weight)
            return K, "knv"
        if method == "knv":
            raise InfeasiblePlacementError(
                "the robust eigenvector method found no nonsingular eigenvector matrix "
                "(nearly repeated poles?); use method='schur'",
                reason="verification_failed",
            )
    G = alg.default_G()
    K0 = G @ S.T
    if r == 0:
        return K0, "schur"
    from ..pencil import finite_infinite_split

    sp = finite_infinite_split(A - B @ K0, E, atol=tol, rtol=0, order="infinite_first")
    ninf = n - r
    if sp.n_finite != r:
        raise InfeasiblePlacementError(
            "internal verification failed: the algebraic gain did not give an index-one "
            f"pencil ({sp.n_finite} finite eigenvalues, {r} expected)",
            reason="verification_failed",
        )
    Bf = (sp.Q.T @ B)[ninf:]
    try:
        Kf = schur_place(sp.Af, sp.Ef, Bf, blocks_to_poles(blocks))
    except SchurBreakdown as exc:
        raise InfeasiblePlacementError(
            f"the Schur method met a numerically uncontrollable mode ({exc})",
            reason="not_r_controllable",
        ) from None
    return K0 + Kf @ sp.Z[:, ninf:].T, "schur"


def pd_core(A, E, B, poles, tol, method, kd, eigenvectors, maxiter, weight, singularity_weight):
    """Derivative feedback for a C-controllable ``(A, E, B)``: ``(Kp, Kd, method)`` (the
    design does not depend on the units of time and of the inputs, see ``pd_gains``)."""
    n, m = B.shape
    if n == 0:
        return np.zeros((m, 0)), np.zeros((m, 0)), "knv" if method != "schur" else "schur"
    blocks = pole_blocks(poles)
    U1, _, _, U2, _ = svd_split(B, tol)
    rho = U1.shape[1]
    mult = max_multiplicity(poles, pole_floor(A, E))
    if method == "knv" and mult > rho:
        raise ArgumentError(
            f"method='knv' cannot assign a pole of multiplicity {mult} with rank B = {rho}; "
            "use method='schur' or 'auto'"
        )
    use_schur = method == "schur" or mult > rho
    if not use_schur:
        bases = [admissible_basis(A, E, U2, lam, rho) for lam, _ in blocks]
        Vr, _ = knv(
            bases, blocks, np.zeros((n, 0)), maxiter=maxiter, robust=eigenvectors == "robust"
        )
        if _nonsingular(Vr):
            out = pd_gains(
                A,
                E,
                B,
                Vr,
                blocks,
                blocks_to_poles(blocks),
                tol,
                kd=kd,
                weight=weight,
                singularity_weight=singularity_weight,
            )
            if out is not None:
                return out[0], out[1], "knv"
        if method == "knv":
            raise InfeasiblePlacementError(
                "the robust eigenvector method found no nonsingular eigenvector matrix "
                "(nearly repeated poles?); use method='schur'",
                reason="verification_failed",
            )
    Kd = derivative_gain_structural(A, E, B, tol)
    if Kd is None:
        raise InfeasiblePlacementError(
            "internal rank decisions are inconsistent: rank [E, B] < n on the controllable part",
            reason="verification_failed",
        )
    try:
        Kp = schur_place(A, E + B @ Kd, B, blocks_to_poles(blocks))
    except SchurBreakdown as exc:
        raise InfeasiblePlacementError(
            f"the Schur method met a numerically uncontrollable mode ({exc})",
            reason="not_r_controllable",
        ) from None
    return Kp, Kd, "schur"
