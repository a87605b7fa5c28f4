"""Partial stabilization ("stabilize only") by proportional state feedback (private kernel).

For ``E x' = A x + B u`` (or ``E x[k+1] = ...``) and a stability degree ``sdeg``,
:func:`stabilizing_gain` computes ``K`` (``u = -K x``) such that the closed loop
``(E, A - B K)`` is regular and impulse-free (causal) and its finite eigenvalues are

* the finite eigenvalues of the (impulse-free) open loop with ``Re lambda <= sdeg``
  (``|lambda| <= sdeg`` in discrete time), unchanged, and
* the others ("bad"), moved to targets: given ``poles``, or by default their reflections
  across the boundary, ``2 sdeg - Re lambda + i Im lambda`` (``sdeg^2 / conj(lambda)`` in
  discrete time).

Method (Varga 1995; DSTOOLS ``gsfstab``)
    1. If the open loop has impulsive modes (index >= 2), a preliminary feedback ``K0``
       acting on ``ker E`` only makes the algebraic block nonsingular (the completion of
       :class:`descriptor._placement._completion.AlgebraicPart`, the one :func:`descriptor.
       place` uses); the impulsive modes become finite eigenvalues, which count as bad when
       they are.  Index <= 1: ``K0 = 0``.
    2. The orthogonal finite/infinite split ``Q' (sE - A + B K0) Z = [[sEi - Ai, *],
       [0, sEf - Af]]`` (:func:`descriptor.pencil.finite_infinite_split`); a feedback
       ``Kf Zf'`` changes only the finite block ``Af - Bf Kf`` and keeps the form.
    3. An ordered generalized real Schur form of ``(Af, Ef)`` puts the good eigenvalues
       first; a feedback acting on the trailing (bad) columns only keeps the good ones and
       places the bad ones by Varga's Schur method (one minimum-norm rank-one or rank-two
       update per eigenvalue or pair, :func:`descriptor._placement._schur.schur_place`).

    The gain is thus zero on the good part of the deflating subspaces: it is the
    minimum-norm gain of each elementary step (not a global minimum over all stabilizing
    gains).

Sign: ``u = -K x`` (DSTOOLS returns ``F = -K`` for ``A + B F``).

References
----------
A. Varga, "On stabilization methods of descriptor systems", Systems & Control Letters 24
(1995) 133-138.
A. Varga, DSTOOLS, ``gsfstab``.
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..exceptions import ArgumentError, InfeasiblePlacementError
from ..pencil import finite_infinite_split
from ..pencil.controllability import separate_uncontrollable
from ..tolerance import numerical_rank, svd
from ._completion import AlgebraicPart
from ._poles import fmt_poles
from ._schur import SchurBreakdown, schur_place

__all__ = ["Stabilization", "stabilizing_gain"]


@dataclass(frozen=True, eq=False, repr=False)
class Stabilization:
    """Result of :func:`stabilizing_gain`.

    Attributes
    ----------
    K : (m, n) ndarray
        The gain, ``u = -K x``.
    preliminary_gain : (m, n) ndarray
        ``K0`` (zero for index <= 1), included in ``K``.
    kept : ndarray
        Finite eigenvalues of ``(E, A - B K0)`` left where they are.
    moved : ndarray
        Finite eigenvalues of ``(E, A - B K0)`` that were moved.
    targets : ndarray
        Where they were moved to.
    """

    K: np.ndarray
    preliminary_gain: np.ndarray
    kept: np.ndarray
    moved: np.ndarray
    targets: np.ndarray

    def __repr__(self):
        return (
            f"Stabilization(kept={self.kept.size}, moved={self.moved.size}, "
            f"|K|={np.linalg.norm(self.K, 2) if self.K.size else 0.0:.3g})"
        )


def _bad(lam, sdeg, discrete):
    lam = np.asarray(lam, dtype=complex)
    return np.abs(lam) > sdeg if discrete else lam.real > sdeg


def _reflect(lam, sdeg, discrete):
    lam = np.asarray(lam, dtype=complex)
    if discrete:
        return sdeg**2 / lam.conj() if sdeg > 0 else np.zeros_like(lam)
    return 2 * sdeg - lam.real + 1j * lam.imag


def _self_conjugate(targets):
    t = np.asarray(targets, dtype=complex)
    pos, neg = np.sort_complex(t[t.imag > 0]), np.sort_complex(t[t.imag < 0].conj())
    return pos.size == neg.size and np.allclose(pos, neg, rtol=1e-12, atol=0)


def stabilizing_gain(A, E, B, sdeg, tol, *, discrete=False, poles=None, time=1.0):
    """The "stabilize only" gain of the module notes.

    Parameters
    ----------
    A, E : (n, n) ndarray
        A regular pencil ``sE - A`` (validated float arrays).
    B : (n, m) ndarray
        Input matrix.
    sdeg : float
        Stability degree: continuous time, eigenvalues with ``Re lambda > sdeg`` are moved;
        discrete time (``discrete=True``), those with ``|lambda| > sdeg`` (``0 <= sdeg``).
    tol : float
        Rank threshold of the problem (:func:`descriptor.tolerance.rank_tolerance` on
        ``A, E, B``).
    poles : array_like, optional
        Targets for the moved eigenvalues (self-conjugate, as many as are moved, each with
        ``Re <= sdeg`` / ``|.| <= sdeg``); default the reflections.
    time : float, optional
        The factor of the time unit of the data: ``A`` and ``E`` are ``(time A_u, E_u)``
        of the user's ``A_u`` (a power of two, :class:`descriptor.design._problem.Scaling`),
        while ``sdeg`` and ``poles`` are in the user's units (scaled by ``time`` here).

    Returns
    -------
    Stabilization
        ``kept``, ``moved`` and ``targets`` in the user's units; ``K`` the gain of the data.

    Raises
    ------
    InfeasiblePlacementError
        ``reason="not_impulse_controllable"`` (no proportional feedback removes the
        impulsive modes), ``"not_stabilizable"`` (a bad eigenvalue is uncontrollable; its
        value in ``uncontrollable``), ``"wrong_number_of_poles"``,
        ``"not_self_conjugate"``.
    ArgumentError
        ``sdeg`` not finite (or negative in discrete time), targets on the wrong side.
    """
    try:
        sdeg = float(sdeg)
    except (TypeError, ValueError):
        raise ArgumentError(f"sdeg must be a real number, got {sdeg!r}") from None
    if not np.isfinite(sdeg) or (discrete and sdeg < 0):
        raise ArgumentError(f"sdeg must be a finite number (>= 0 in discrete time), got {sdeg}")
    time = float(time)
    sdeg = sdeg * time  # in the units of the data (exact: a power of two)
    if poles is not None:
        poles = np.asarray(poles, dtype=complex) * time
    n, m = B.shape
    K0 = np.zeros((m, n))
    U, s, Vt = svd(E)
    r = int(np.count_nonzero(s > tol))
    if r < n:
        U2, V2 = U[:, r:], Vt[r:].T
        if numerical_rank(np.hstack([U2.T @ A @ V2, U2.T @ B]), tol) < n - r:
            raise InfeasiblePlacementError(
                "the system is not impulse controllable: rank [U2' A V2, U2' B] < n - rank E, "
                "so no proportional feedback makes the closed loop impulse-free",
                reason="not_impulse_controllable",
            )
        if numerical_rank(U2.T @ A @ V2, tol) < n - r:
            alg = AlgebraicPart(A, E, B, tol)
            K0 = alg.default_G() @ alg.S.T
    sp = finite_infinite_split(A - B @ K0, E, atol=tol, rtol=0.0, order="infinite_first")
    ni = sp.n_infinite
    if sp.n_finite != r:
        raise InfeasiblePlacementError(
            f"internal verification failed: {sp.n_finite} finite eigenvalues after the "
            f"impulse-eliminating feedback, rank E = {r} expected",
            reason="verification_failed",
        )
    Af, Ef = sp.Af, sp.Ef
    Bf = (sp.Q.T @ B)[ni:]
    Zf = sp.Z[:, ni:]
    if r == 0:
        return Stabilization(K0, K0, *(np.zeros(0, dtype=complex),) * 3)  # nothing finite

    def good(alpha, beta):
        return ~_bad(np.asarray(alpha) / np.asarray(beta), sdeg, discrete)

    SS, TT, alpha, beta, Qs, Zs = sla.ordqz(Af, Ef, sort=good, output="real")
    lam = alpha / beta
    keep = ~_bad(lam, sdeg, discrete)
    k = int(np.count_nonzero(keep))
    kept, moved = lam[:k], lam[k:]
    targets = _reflect(moved, sdeg, discrete) if poles is None else np.asarray(poles, complex)
    targets = np.ravel(targets)
    if targets.size != moved.size:
        raise InfeasiblePlacementError(
            f"{moved.size} eigenvalues are moved, {targets.size} target poles given",
            reason="wrong_number_of_poles",
        )
    if not _self_conjugate(targets):
        raise InfeasiblePlacementError(
            "the target poles are not a self-conjugate set", reason="not_self_conjugate"
        )
    if np.any(_bad(targets, sdeg, discrete)):
        raise ArgumentError("every target pole must lie in the region defined by sdeg")
    K = K0
    if moved.size:
        B2 = (Qs.T @ Bf)[k:]
        unc = separate_uncontrollable(SS[k:, k:], TT[k:, k:], B2, tol).uncontrollable
        if unc.size:
            raise InfeasiblePlacementError(
                "the system is not stabilizable by state feedback: the uncontrollable "
                f"finite modes {fmt_poles(unc / time)} lie outside the region of sdeg",
                reason="not_stabilizable",
                uncontrollable=unc / time,
            )
        try:
            K2 = schur_place(SS[k:, k:], TT[k:, k:], B2, targets)
        except SchurBreakdown:
            raise InfeasiblePlacementError(
                "the system is not stabilizable by state feedback: an eigenvalue to move is "
                f"uncontrollable (among {fmt_poles(moved / time)})",
                reason="not_stabilizable",
                uncontrollable=moved / time,
            ) from None
        K = K0 + K2 @ (Zf @ Zs[:, k:]).T
    return Stabilization(
        K=K,
        preliminary_gain=K0,
        kept=kept.astype(complex) / time,
        moved=moved.astype(complex) / time,
        targets=targets.astype(complex) / time,
    )
