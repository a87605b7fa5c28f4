"""Pole placement by proportional and proportional-plus-derivative state feedback.

For the descriptor system ``E x' = A x + B u``, ``y = C x + D u`` and the feedback

.. math::

    u = -K_p x - K_d \\dot x + v, \\qquad (E + B K_d)\\,\\dot x = (A - B K_p)\\,x + B v

(python-control's sign; MatrixPencils.jl and DSTOOLS write ``A + BF - lambda (E + BG)``,
so ``Kp = -F`` and ``Kd = -G``):

* :func:`place` (``Kd = 0``) assigns the ``rank E`` finite poles of an R-controllable,
  impulse controllable system and makes the closed loop impulse-free (index <= 1) at the
  same time; the other ``n - rank E`` modes stay infinite and non-dynamic.
* :func:`place_pd` assigns all ``n`` poles (finite, ``E + B Kd`` nonsingular) of a
  C-controllable system; when ``rank [E, B] = q < n`` it gives the most a PD feedback can:
  an impulse-free closed loop with ``q`` assigned poles, when ``rank [E, B, A S_EB] = n``.

Both return a frozen design object with the gains, the verified closed loop and its
diagnostics.  In discrete time (``E x[k+1] = A x[k] + B u[k]``) the algebra is the same:
poles are the finite generalized eigenvalues, and the "derivative" term of
:func:`place_pd` is the forward shift, ``u[k] = -Kp x[k] - Kd x[k+1] + v[k]`` (an implicit
law that the descriptor closed loop realizes).
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ._placement._completion import (
    AlgebraicPart,
    derivative_gain_index_one,
    derivative_gain_structural,
    p_gains,
    pd_gains,
    singularity_ratio,
    svd_split,
)
from ._placement._diagnostics import analyse
from ._placement._knv import admissible_basis, knv
from ._placement._poles import (
    CONJ_TOL,
    blocks_to_poles,
    fmt_poles,
    max_multiplicity,
    pole_blocks,
    split_kept,
    validate_poles,
)
from ._placement._schur import SchurBreakdown, schur_place
from ._validation import as_matrix, nonnegative_number
from .analysis import _infinite_structure, _separate_uncontrollable
from .exceptions import ArgumentError, IllConditionedWarning, InfeasiblePlacementError
from .system import _as_descriptor
from .tolerance import EPS, default_rtol, numerical_rank, rank_tolerance

__all__ = ["PlacementDesign", "PDDesign", "place", "place_pd", "pd_design_from_gains"]

_METHODS = ("auto", "knv", "schur")
_EIGENVECTORS = ("robust", "any")


# ------------------------------------------------------------------------------------------
# design objects
# ------------------------------------------------------------------------------------------


def _ro(M, dtype=float):
    a = np.array(M, dtype=dtype)
    a.setflags(write=False)
    return a


def _norm2(M):
    return float(sla.svdvals(M)[0]) if M.size else 0.0


@dataclass(frozen=True, eq=False, repr=False)
class _Design:
    closed_loop: object
    requested_poles: np.ndarray
    poles: np.ndarray
    uncontrollable_poles: np.ndarray
    modes: str
    n_finite: int
    index: int
    method: str
    eigenvalue_condition: np.ndarray
    eigen_residual: float
    pole_backward_error: float
    pole_error: float
    rank_E_cl: int
    cond_E_cl: float
    tol: float

    @property
    def max_condition(self):
        """Largest closed-loop eigenvalue condition number (0 without finite poles)."""
        c = self.eigenvalue_condition
        return float(c.max()) if c.size else 0.0

    def _summary(self):
        return (
            f"method={self.method!r}, modes={self.modes!r}, n_finite={self.n_finite}, "
            f"index={self.index},\n    poles={fmt_poles(self.poles)},\n"
            f"    pole_error={self.pole_error:.3g}, max_condition={self.max_condition:.3g}, "
            f"eigen_residual={self.eigen_residual:.3g}, "
            f"pole_backward_error={self.pole_backward_error:.3g}"
        )


@dataclass(frozen=True, eq=False, repr=False)
class PlacementDesign(_Design):
    """Result of :func:`place` (proportional feedback ``u = -K x + v``).

    Attributes
    ----------
    K : (m, n) ndarray, read-only
        The gain.
    closed_loop : DescriptorStateSpace
        ``E x' = (A - B K) x + B v``, ``y = (C - D K) x + D v``.
    requested_poles : ndarray of complex
        The validated request (conjugate pairs made exact).
    poles : ndarray of complex
        The achieved finite closed-loop poles, matched in order to ``requested_poles``
        followed by the uncontrollable eigenvalues kept automatically (if any).
    uncontrollable_poles : ndarray of complex
        The uncontrollable finite eigenvalues of the system (kept by every feedback).
    modes : str
        ``"finite_and_dynamic"``: the ``rank E`` finite and dynamic (impulsive) modes were
        assigned and the closed loop is impulse-free; ``"all_n"`` when ``E`` is
        nonsingular (both readings of "all modes" coincide).
    n_finite, index : int
        Number of finite closed-loop poles and closed-loop index, by the pencil layer's
        rank decisions.
    method : str
        ``"knv"`` (robust eigenvectors) or ``"schur"`` (Varga's Schur method).
    eigenvalue_condition : ndarray
        Condition number of each achieved pole (same order as ``poles``):
        ``(||A_K|| + |lambda| ||E_K||) ||x|| ||y|| / |y^H E_K x|``.
    eigen_residual : float
        Largest backward error of the achieved eigenpairs.
    pole_backward_error : float
        Largest backward error of the *requested* poles as eigenvalues of the closed loop,
        ``sigma_min(A_K - lambda E_K) / (||A_K|| + |lambda| ||E_K||)``.
    pole_error : float
        ``max |poles - requested|`` (absolute).
    rank_E_cl, cond_E_cl : int, float
        Rank and 2-norm condition number of the closed-loop ``E`` (``inf`` when singular).
    tol : float
        Rank threshold of the design problem.
    """

    K: np.ndarray = None

    @property
    def gain_norm(self):
        """``||K||_2``."""
        return _norm2(self.K)

    def __repr__(self):
        return f"PlacementDesign({self._summary()},\n    ||K||={self.gain_norm:.3g})"


@dataclass(frozen=True, eq=False, repr=False)
class PDDesign(_Design):
    """Result of :func:`place_pd` (``u = -Kp x - Kd x' + v``).

    Attributes
    ----------
    Kp, Kd : (m, n) ndarray, read-only
        Proportional and derivative gains.
    closed_loop : DescriptorStateSpace
        ``(E + B Kd) x' = (A - B Kp) x + B v`` with output ``y = (C - D Kp) x - D Kd x' + D v``;
        when ``D Kd != 0`` the derivative term is realized exactly by the ``2n``-state
        descriptor system with states ``(x, z)``, ``z = x'`` (see :func:`place_pd`).
    modes : str
        ``"all_n"`` (all ``n`` generalized eigenvalues finite and assigned),
        ``"finite_and_dynamic"`` (``rank E`` poles, impulse-free) or ``"rank_EB"``
        (``rank [E, B] < n`` poles, impulse-free: more than proportional feedback can).
    rank_E_cl, cond_E_cl : int, float
        Rank and condition number of ``E + B Kd``.
    singularity_distance : float
        ``1 / rho(|(E + B Kd)^{-1}| (|E| + |B| |Kd|))`` (0 when ``E + B Kd`` is singular):
        no relative componentwise perturbation of ``E`` and ``B`` smaller than this
        (``|dE| <= eta |E|``, ``|dB| <= eta |B|``, ``eta <`` it) makes ``E + B Kd``
        singular, i.e. sends a closed-loop pole through infinity (see :func:`place_pd`).
        A value far below the expected relative errors of the model means a fragile
        design.
    requested_poles, poles, uncontrollable_poles : ndarray of complex
        The validated request, the achieved finite poles (matched to it) and the
        uncontrollable finite eigenvalues, as in :class:`PlacementDesign`.
    n_finite, index : int
        Number of finite closed-loop poles and closed-loop index.
    method : str
        ``"knv"`` (robust eigenvectors), ``"schur"`` (Varga's Schur method) or ``"given"``
        (gains from :func:`pd_design_from_gains`).
    eigenvalue_condition : ndarray
        Condition number of each achieved pole (same order as ``poles``).
    eigen_residual, pole_backward_error, pole_error : float
        Backward errors of the achieved eigenpairs and of the requested poles, and
        ``max |poles - requested|``, as in :class:`PlacementDesign`.
    tol : float
        Rank threshold of the design problem.
    """

    Kp: np.ndarray = None
    Kd: np.ndarray = None
    singularity_distance: float = 0.0

    @property
    def Kp_norm(self):
        """``||Kp||_2``."""
        return _norm2(self.Kp)

    @property
    def Kd_norm(self):
        """``||Kd||_2``."""
        return _norm2(self.Kd)

    def __repr__(self):
        return (
            f"PDDesign({self._summary()},\n    ||Kp||={self.Kp_norm:.3g}, "
            f"||Kd||={self.Kd_norm:.3g}, rank(E+BKd)={self.rank_E_cl}, "
            f"cond(E+BKd)={self.cond_E_cl:.3g}, "
            f"singularity_distance={self.singularity_distance:.3g})"
        )


# ------------------------------------------------------------------------------------------
# input handling
# ------------------------------------------------------------------------------------------


def _check_options(method, eigenvectors, maxiter, weight):
    if method not in _METHODS:
        raise ArgumentError(f"method must be one of {_METHODS}, got {method!r}")
    if eigenvectors not in _EIGENVECTORS:
        raise ArgumentError(f"eigenvectors must be one of {_EIGENVECTORS}, got {eigenvectors!r}")
    if not isinstance(maxiter, (int, np.integer)) or isinstance(maxiter, bool) or maxiter < 0:
        raise ArgumentError(f"maxiter must be an integer >= 0, got {maxiter!r}")
    return nonnegative_number(weight, "weight")


def _poles_to_place(p, N, unc, what):
    """The poles to assign on the controllable part (uncontrollable policy)."""
    nu = unc.size
    if p.size == N:
        to_place, missing = split_kept(p, unc)
        if missing.size:
            raise InfeasiblePlacementError(
                f"the system has the uncontrollable finite eigenvalues {fmt_poles(unc)}, "
                f"which no feedback can move, and the requested poles do not include "
                f"{fmt_poles(missing)}; include them in the request to keep them, or request "
                f"only the {N - nu} controllable poles",
                reason="not_r_controllable",
                uncontrollable=unc,
            )
        return validate_poles(to_place), False
    if nu and p.size == N - nu:
        return p, True
    expected = f"{N}" if not nu else f"{N} (or {N - nu}, the uncontrollable {fmt_poles(unc)} kept)"
    raise InfeasiblePlacementError(
        f"{p.size} poles requested, but {what} assigns exactly {expected}",
        reason="wrong_number_of_poles",
        uncontrollable=unc,
    )


def _pd_advice(inf, n, unc):
    """What :func:`place_pd` can do instead of :func:`place` (the decisions of place_pd)."""
    q = inf.rank_EB
    if not inf.pd_index_one:
        return (
            f"; derivative feedback (place_pd) cannot either (rank [E, B] = {q} < n = {n} "
            "and rank [E, B, A S_EB] < n: no impulse-free closed loop)"
        )
    # not impulse controllable implies rank [E, B] < n (rank [E, A S, B] >= rank [E, B])
    kept = f", the uncontrollable {fmt_poles(unc)} included" if unc.size else ""
    return (
        f"; derivative feedback can: rank [E, B] = {q} < n = {n}, so place_pd assigns {q} "
        f"finite pole{'s' * (q != 1)} with an impulse-free closed loop (request {q}{kept}; "
        f"{n - q} mode{'s' * (n - q != 1)} stay{'s' * (n - q == 1)} non-dynamic at infinity)"
    )


def _feasibility(A, E, B, atol, rtol):
    """``(tol, separation, infinite structure)`` of ``(A, E, B)``: the computations of
    :func:`descriptor.controllability_report` (one threshold for the whole problem)."""
    tol = rank_tolerance(A, E, B, atol=atol, rtol=rtol)
    return tol, _separate_uncontrollable(A, E, B, tol), _infinite_structure(A, E, B, tol)


def _nonsingular(X):
    """Rank decision (default relative tolerance) on a matrix with unit columns."""
    n = X.shape[1]
    if n == 0:
        return True
    s = sla.svdvals(X)
    return bool(s[-1] > default_rtol(n) * np.linalg.norm(X, 1))


# ------------------------------------------------------------------------------------------
# cores (on the controllable part)
# ------------------------------------------------------------------------------------------


def _p_core(A, E, B, poles, tol, method, eigenvectors, maxiter, weight):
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
    mult = max_multiplicity(poles)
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
    from .pencil import finite_infinite_split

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


def _pd_core(A, E, B, poles, tol, method, kd, eigenvectors, maxiter, weight, singularity_weight):
    """Derivative feedback for a C-controllable ``(A, E, B)``: ``(Kp, Kd, method)``."""
    n, m = B.shape
    if n == 0:
        return np.zeros((m, 0)), np.zeros((m, 0)), "knv" if method != "schur" else "schur"
    blocks = pole_blocks(poles)
    U1, _, _, U2, _ = svd_split(B, tol)
    rho = U1.shape[1]
    mult = max_multiplicity(poles)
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


# ------------------------------------------------------------------------------------------
# assembly and verification
# ------------------------------------------------------------------------------------------


def _closed_loop(sys, Kp, Kd):
    from .system import DescriptorStateSpace

    A, B, C, D, E = (np.asarray(M) for M in sys._data())
    n, m = B.shape
    A_K = A - B @ Kp
    E_K = E + B @ Kd
    names = {"inputs": sys.input_labels, "outputs": sys.output_labels}
    DKd = D @ Kd
    if not np.any(DKd):
        names["states"] = sys.state_labels
        return DescriptorStateSpace._from_arrays(
            A_K, B, C - D @ Kp, D, E_K, sys.dt, check_regular=False, names=names
        )
    # y = (C - D Kp) x - D Kd x' + D v: states (x, z) with z = x' (exact, 2n states)
    Ea = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), np.zeros((n, n))]])
    Aa = np.block([[np.zeros((n, n)), np.eye(n)], [A_K, -E_K]])
    Ba = np.vstack([np.zeros((n, m)), B])
    Ca = np.hstack([C - D @ Kp, -DKd])
    return DescriptorStateSpace._from_arrays(
        Aa, Ba, Ca, D, Ea, sys.dt, check_regular=False, names=names
    )


def _finish(
    cls,
    sys,
    Kp,
    Kd,
    requested,
    unc,
    auto_kept,
    method_used,
    expect_finite,
    expect_max_index,
    modes,
    tol,
    atol,
    rtol,
):
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    A_K = A - B @ Kp
    E_K = E + B @ Kd
    target = np.concatenate([requested, unc]) if auto_kept else requested
    rep = analyse(A_K, E_K, target, atol=atol, rtol=rtol)
    if rep.n_finite != expect_finite or rep.index > expect_max_index:
        raise InfeasiblePlacementError(
            "internal verification failed: the closed loop has "
            f"{rep.n_finite} finite poles and index {rep.index} by the rank decisions of the "
            f"pencil layer, {expect_finite} finite poles and index <= {expect_max_index} "
            "were designed (the problem is too ill-conditioned at this tolerance)",
            reason="verification_failed",
        )
    poles = rep.poles
    err = float(np.max(np.abs(poles - target))) if target.size else 0.0
    scale = max(1.0, float(np.max(np.abs(target)))) if target.size else 1.0
    cerr = _cluster_error(poles, target)
    if cerr > np.sqrt(EPS) * scale:
        import warnings

        warnings.warn(
            f"the achieved closed-loop poles differ from the requested ones by up to {err:.3g} "
            f"(cluster means by {cerr:.3g}); the largest eigenvalue condition number is "
            f"{float(np.max(rep.condition)) if rep.condition.size else 0.0:.3g}",
            IllConditionedWarning,
            stacklevel=3,
        )
    n = A.shape[0]
    sv = sla.svdvals(E_K) if n else np.zeros(0)
    tolE = rank_tolerance(A_K, E_K, atol=atol, rtol=rtol)
    rank_cl = int(np.count_nonzero(sv > tolE))
    cond_cl = float(sv[0] / sv[-1]) if n and rank_cl == n else (np.inf if n else 1.0)
    common = dict(
        closed_loop=_closed_loop(sys, Kp, Kd),
        requested_poles=_ro(requested, complex),
        poles=_ro(poles, complex),
        uncontrollable_poles=_ro(unc, complex),
        modes=modes,
        n_finite=int(rep.n_finite),
        index=int(rep.index),
        method=method_used,
        eigenvalue_condition=_ro(rep.condition),
        eigen_residual=float(rep.eigen_residual),
        pole_backward_error=float(rep.pole_backward_error),
        pole_error=err,
        rank_E_cl=rank_cl,
        cond_E_cl=cond_cl,
        tol=float(tol),
    )
    if cls is PlacementDesign:
        return PlacementDesign(K=_ro(Kp), **common)
    dist = 0.0
    if n and rank_cl == n:
        WE = np.abs(E) + np.abs(B) @ np.abs(Kd)
        rho = singularity_ratio(np.abs(np.linalg.inv(E_K)), WE)
        dist = 1.0 / rho  # rho >= rho(|E_K^{-1} E_K|) = 1
    return PDDesign(Kp=_ro(Kp), Kd=_ro(Kd), singularity_distance=float(dist), **common)


def _cluster_error(poles, target):
    """Largest ``|mean(achieved matched to a value) - value|`` over the distinct requested
    values: the mean of the computed eigenvalues of a multiple eigenvalue is well
    conditioned although each of them is perturbed like ``eps^(1/k)``."""
    if target.size == 0:
        return 0.0
    worst = 0.0
    done = np.zeros(target.size, dtype=bool)
    for i, z in enumerate(target):
        if done[i]:
            continue
        same = np.abs(target - z) <= CONJ_TOL * max(1.0, abs(z))
        done |= same
        worst = max(worst, float(abs(np.mean(poles[same]) - z)))
    return worst


def _modes(n_finite, n, rank_E):
    if n_finite == n:
        return "all_n"
    if n_finite == rank_E:
        return "finite_and_dynamic"
    return "rank_EB"


# ------------------------------------------------------------------------------------------
# public functions
# ------------------------------------------------------------------------------------------


def place(
    sys,
    poles,
    *,
    method="auto",
    eigenvectors="robust",
    maxiter=30,
    weight=1.0,
    atol=None,
    rtol=None,
):
    """Proportional state feedback ``u = -K x + v`` assigning the finite poles.

    Assigns the ``rank E`` finite poles of an R-controllable, impulse controllable
    descriptor system and makes the closed loop ``E x' = (A - B K) x + B v`` impulse-free
    (index <= 1) at the same time; the other ``n - rank E`` modes stay infinite and
    non-dynamic.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
        The system (continuous or discrete time; the algebra is the same).
    poles : array_like of complex
        ``rank E`` requested poles, a self-conjugate set (within a relative ``sqrt(eps)``:
        see Notes).  With uncontrollable finite eigenvalues, either include them (matched
        within a relative ``1e-6``) or give only the ``rank E - n_u`` others.
    method : {"auto", "knv", "schur"}, optional
        ``"knv"``: robust eigenvector assignment (Kautsky-Nichols-Van Dooren on the
        pencil); ``"schur"``: Varga's Schur method (any multiplicity); ``"auto"`` (default):
        ``"knv"``, or ``"schur"`` when a pole is repeated more often than the rank of
        ``B`` modulo ``ker E`` or the eigenvector matrix is numerically singular.
    eigenvectors : {"robust", "any"}, optional
        ``"robust"`` (default) runs the KNV sweeps; ``"any"`` keeps generic admissible
        eigenvectors (faster, worse conditioned).
    maxiter : int, optional
        Maximum number of KNV sweeps (default 30).
    weight : float, optional
        Weight of ``log ||K||`` against the log of the largest eigenvalue condition number
        in the choice of the algebraic gain (default 1; 0 ignores the gain size).
    atol, rtol : float, optional
        Tolerances of all rank decisions (see :mod:`descriptor.tolerance`); the data of
        the problem are ``A``, ``E`` and ``B``.  The closed loop is verified with the same
        ``atol, rtol`` on its own data.

    Returns
    -------
    PlacementDesign
        The gain ``K``, the verified closed loop and its diagnostics (achieved poles, their
        condition numbers, backward errors, index, ``modes="finite_and_dynamic"``).

    Raises
    ------
    InfeasiblePlacementError
        ``reason="not_impulse_controllable"`` (proportional feedback cannot remove the
        impulsive modes; see :func:`place_pd`), ``"not_r_controllable"`` (an uncontrollable
        eigenvalue is missing from the request; attribute ``uncontrollable``),
        ``"wrong_number_of_poles"`` (the message gives the number expected),
        ``"not_self_conjugate"``, or ``"verification_failed"`` (the computed closed loop
        failed the rank-decision check; no gains are returned).
    ArgumentError
        Bad options, or ``method="knv"`` with a pole of too high multiplicity.
    DimensionError, NonFiniteError
        Malformed poles.

    Warns
    -----
    IllConditionedWarning
        If the mean of the achieved poles matched to a requested value differs from it by
        more than ``sqrt(eps) * max(1, max |p|)`` (an ill-conditioned placement; the mean
        is used because the computed eigenvalues of a requested multiple pole spread like
        ``eps^(1/k)`` even for exact gains).

    Notes
    -----
    *Feasibility.*  With ``E = U diag(Sigma, 0) V'`` and ``S`` = the last columns of ``V``
    (``ker E``), a gain with ``G = K S`` gives an index-one closed loop iff
    ``A22 - B2 G`` is nonsingular (``A22 = U2' A S``, ``B2 = U2' B``), possible iff
    ``[A22, B2]`` has full row rank, i.e. iff the system is impulse controllable
    (``rank [E, A S, B] = n``).  Eliminating the algebraic variables then leaves a standard
    system of order ``rank E`` whose poles ``K`` places (Fletcher, Kautsky and Nichols
    1986; Dai 1989).  Uncontrollable finite modes (finite eigenvalues of ``[sE - A, B]``)
    are separated first by an orthogonal transformation and kept; the separation, the
    ranks and the impulse test are those of :func:`descriptor.controllability_report`
    (one implementation in :mod:`descriptor.analysis`), so the two never disagree.

    *Robust assignment* (``method="knv"``).  A closed-loop eigenvector for ``lambda`` lies
    in ``S(lambda) = {v : (A - lambda E) v in Im B}``, independently of ``K``.  One vector
    per pole is chosen by the KNV sweeps (Kautsky, Nichols and Van Dooren 1985) so that
    ``X = [V, S]`` is well-conditioned (Kautsky, Nichols and Chu 1989 study robust
    assignment for singular systems; the construction below, with the kernel of ``E`` as
    fixed columns and a searched algebraic gain, is this module's); with
    ``W = B^+ (A V - E V L)`` the gain is ``K = [W, G] X^{-1}``.  The free ``G`` fixes the
    left eigenvectors, the rows of ``Y^{-1}`` with ``Y = [E V, A S - B G]``; it is chosen by
    an orthogonal completion of
    ``A22 - B2 G`` and a one-parameter search that trades the largest eigenvalue condition
    number, the distance to a higher index ``||A - BK|| ||(A22 - B2 G)^{-1}||`` and
    ``||K||`` (weight ``weight``).

    *Schur method.*  ``G`` is fixed first (the completion with the scale nearest to the
    open loop), the finite part of the index-one pencil is separated orthogonally, and its
    poles are assigned one block at a time in the generalized real Schur form (Varga 1981,
    1995): any multiplicity, no eigenvector freedom used.

    *Verification.*  The closed loop ``(A - BK, E)`` is checked by the orthogonal
    finite/infinite split of the pencil layer (rank decisions, never thresholds on QZ):
    it must be regular with ``rank E`` finite poles and index <= 1.

    *Conjugate pairs.*  A pole with ``|Im p| <= sqrt(eps) max(1, |p|)`` is taken as real;
    two poles within ``sqrt(eps) max(1, |p|)`` of being conjugate are made exactly
    conjugate; anything else is not self-conjugate.

    References
    ----------
    J. Kautsky, N. K. Nichols, P. Van Dooren, "Robust pole assignment in linear state
    feedback", Int. J. Control 41 (1985) 1129-1155.
    J. Kautsky, N. K. Nichols, E. K.-W. Chu, "Robust pole assignment in singular control
    systems", Linear Algebra Appl. 121 (1989) 9-37.
    L. R. Fletcher, J. Kautsky, N. K. Nichols, "Eigenstructure assignment in descriptor
    systems", IEEE Trans. Autom. Control 31 (1986) 1138-1141.
    A. Varga, "A Schur method for pole assignment", IEEE Trans. Autom. Control 26 (1981)
    517-519; "On stabilization methods of descriptor systems", Systems Control Lett. 24
    (1995) 133-138.
    D. J. Higham, N. J. Higham, "Structured backward error and condition of generalized
    eigenvalue problems", SIAM J. Matrix Anal. Appl. 20 (1998) 493-512.

    Examples
    --------
    The regularity trap of the theory notes: ``E = [[0, 1], [0, 0]]``, ``A = I``,
    ``B = [0; 1]`` has ``rank E = 1``, so proportional feedback assigns one pole:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss(np.eye(2), [[0.0], [1.0]], np.eye(2), 0, [[0.0, 1.0], [0.0, 0.0]])
    >>> d = ds.place(sys, [-2.0])
    >>> d.poles.real.round(10).tolist(), d.index, d.modes
    ([-2.0], 1, 'finite_and_dynamic')
    >>> try:
    ...     ds.place(sys, [-1.0, -2.0])
    ... except ds.InfeasiblePlacementError as exc:
    ...     print(exc.reason)
    wrong_number_of_poles
    """
    sys = _as_descriptor(sys, "place")
    weight = _check_options(method, eigenvectors, maxiter, weight)
    p = validate_poles(poles)
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    n, m = B.shape
    tol, ctrl, inf = _feasibility(A, E, B, atol, rtol)
    unc = ctrl.uncontrollable
    if not inf.impulse_controllable:
        raise InfeasiblePlacementError(
            "the system is not impulse controllable (rank [E, A S, B] < n, S a basis of "
            "ker E): no proportional feedback makes the closed loop impulse-free, so the "
            f"{inf.rank_E} finite and dynamic modes cannot all be assigned"
            + _pd_advice(inf, n, unc),
            reason="not_impulse_controllable",
            uncontrollable=unc,
        )
    to_place, auto_kept = _poles_to_place(p, inf.rank_E, unc, "proportional feedback")
    K1, used = _p_core(ctrl.A, ctrl.E, ctrl.B, to_place, tol, method, eigenvectors, maxiter, weight)
    K = K1 @ ctrl.Z1.T
    return _finish(
        PlacementDesign,
        sys,
        K,
        np.zeros((m, n)),
        p,
        unc,
        auto_kept,
        used,
        inf.rank_E,
        1 if inf.rank_E < n else 0,
        _modes(inf.rank_E, n, inf.rank_E),
        tol,
        atol,
        rtol,
    )


def place_pd(
    sys,
    poles,
    *,
    method="auto",
    kd="search",
    eigenvectors="robust",
    maxiter=30,
    weight=1.0,
    singularity_weight=1.0,
    atol=None,
    rtol=None,
):
    """Proportional-plus-derivative feedback ``u = -Kp x - Kd x' + v`` assigning the poles.

    For a C-controllable system all ``n`` closed-loop poles are finite, at the requested
    locations, with ``E + B Kd`` nonsingular (so the closed loop is regular by
    construction).  When ``rank [E, B] = q < n``, the most PD feedback allows: an
    impulse-free closed loop with ``q`` assigned finite poles, possible iff
    ``rank [E, B, A S_EB] = n`` with ``S_EB`` a basis of ``{x : E x in Im B}``.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
        The system (continuous or discrete time).
    poles : array_like of complex
        ``n`` (or ``q = rank [E, B]`` when ``q < n``) requested poles, a self-conjugate
        set; uncontrollable finite eigenvalues as in :func:`place`.
    method : {"auto", "knv", "schur"}, optional
        As in :func:`place` (``"auto"`` falls back to the Schur method for poles repeated
        more often than ``rank B``).
    kd : {"search", "min_norm"} or array_like, optional
        Choice of the derivative gain.  ``"search"`` (default): the free scale of
        ``(E + B Kd) V`` is searched for robustness to relative perturbations of the data
        and for small gains, on ``log max kappa_i + singularity_weight log rho +
        weight log(||Kp|| + ||Kd||)`` (see Notes); ``"min_norm"``: on the gain norm alone
        (this tends to cancel ``E`` and is fragile; see Notes).  An ``m x n`` array: that
        ``Kd`` is used, and ``Kp`` assigns the ``rank(E + B Kd)`` finite poles of
        ``(E + B Kd, A, B)`` by :func:`place`'s algorithm.  The Schur method uses the
        structural choice described in the Notes whatever the value.
    eigenvectors, maxiter, weight, atol, rtol
        As in :func:`place`.
    singularity_weight : float, optional
        Weight (default 1, ``>= 0``) of ``log rho``, the reciprocal componentwise distance of
        ``E + B Kd`` to singularity, in ``kd="search"``.  0 drops the term; then, with the
        default ``weight``, the search is free to trade robustness for a smaller gain.

    Returns
    -------
    PDDesign
        ``Kp``, ``Kd``, the verified closed loop and its diagnostics, with
        ``modes="all_n"`` (all ``n`` finite), ``"rank_EB"`` or ``"finite_and_dynamic"``.

    Raises
    ------
    InfeasiblePlacementError
        ``reason="rank_EB_deficient"`` (``n`` poles requested but ``rank [E, B] < n``;
        the message says how many can be assigned), ``"not_impulse_controllable"``
        (``rank [E, B] < n`` and ``rank [E, B, A S_EB] < n``: no PD feedback gives an
        impulse-free closed loop with ``rank [E, B]`` poles), ``"not_r_controllable"``,
        ``"wrong_number_of_poles"``, ``"not_self_conjugate"``, ``"verification_failed"``.
    ArgumentError, DimensionError, NonFiniteError
        Bad options or a malformed ``kd``.

    Warns
    -----
    IllConditionedWarning
        As in :func:`place`.

    Notes
    -----
    *Invariants.*  ``[s(E + BKd) - (A - BKp), B] = [sE - A, B] [[I, 0], [sKd + Kp, I]]``
    and ``[E + BKd, B] = [E, B] [[I, 0], [Kd, I]]``: uncontrollable finite modes never
    move and ``rank(E + BKd) <= rank [E, B]`` bounds the number of finite poles.

    *The regularity trap.*  Gains that satisfy the eigenvector equations
    ``(A - BKp) V = (E + BKd) V L`` with a singular ``E + BKd`` give a singular pencil
    (``E = [[0, 1], [0, 0]]``, ``A = I``, ``B = [0; 1]``, ``Kd = 0``).  Here ``Kd`` is fixed
    by the infinite structure before ``Kp``, and every returned closed loop is verified by
    the pencil layer's rank decisions (regularity, number of finite poles, index).

    *C-controllable, robust* (``method="knv"``).  The admissible eigenvectors
    ``{v : (A - lambda E) v in Im B}`` do not depend on ``Kd``; the KNV sweeps choose a
    well-conditioned ``V``, ``W = B^+ (A V - E V L)``, and for any ``Z``

    .. math::

        K_d = Z V^{-1},\\quad K_p = (W - Z L) V^{-1},\\quad (E + BK_d) V = E V + B Z =: Y.

    The rows of ``Y^{-1}`` are the left eigenvectors (``y^H (E + BKd) v = 1``).
    The rows of ``Y`` in the complement of ``Im B`` are fixed (``U2' E V``, full row rank
    iff ``rank [E, B] = n``); the others are set orthogonal to them, ``sigma Omega N'``
    (``N`` the null space of the fixed rows, ``Omega`` the rotation nearest to the open
    loop), which makes ``Y`` as well-conditioned as its fixed rows allow, and ``sigma``
    (with or without the open-loop component along the fixed rows) is searched on

    .. math::

        \\log \\max_i \\kappa_i + w_s \\log \\rho + w \\log(\\|K_p\\| + \\|K_d\\|)

    (``w_s = singularity_weight``, ``w = weight``).  The robustness terms measure the
    sensitivity of the closed loop to *componentwise relative perturbations of the plant
    data* (``|dA| <= eta |A|``, ``|dE| <= eta |E|``, ``|dB| <= eta |B|``, gains fixed;
    parameter errors of a physical model), which perturb ``A_K`` and ``E_K`` by at most
    ``eta W_A`` and ``eta W_E``, ``W_A = |A| + |B||Kp|``, ``W_E = |E| + |B||Kd|``:
    ``kappa_i = |y_i|' (W_A + |lambda_i| W_E) |v_i| / |y_i^H E_K v_i|`` is the first-order
    sensitivity of pole ``i``, and ``1 / rho``, ``rho = rho(|E_K^{-1}| W_E)`` (spectral
    radius), bounds from below the relative perturbation that makes ``E + BKd``
    singular (Demmel 1992; within a factor ``(3 + 2 sqrt 2) n``, Rump 1999), i.e. sends a
    closed-loop pole through infinity into the other half plane.  Kautsky, Nichols and
    Chu (1989) ask of a robust singular design both insensitive poles and a
    well-conditioned ``E + BKd`` (a closed loop far from losing finite poles), as do
    Bunse-Gerstner, Mehrmann and Nichols (1992) of their regularizing derivative
    feedbacks; the two terms are a componentwise, units-invariant form of those two
    requirements (the measures and their weighting are this module's choice).

    *Why componentwise.*  A ``Kd`` that nearly cancels ``E`` (``E + BKd`` small in the
    directions of the motion: acceleration feedback cancelling inertia) needs only a small
    ``Kp`` for fast poles, so a gain term favours it; condition numbers relative to the
    closed-loop matrices (``||A_K|| + |lambda| ||E_K||``) do not see the cancellation,
    since they scale with the small ``E_K``, and neither do normwise measures of
    ``E + BKd``, which depend on the units of the states.  Such a design goes unstable
    for parameter errors of a fraction of a percent (the pole that ``E_K``'s near
    singularity puts far out crosses infinity).  ``W_E`` keeps ``|E|`` however small
    ``E + BKd`` is, so both terms grow like ``1 / sigma`` as ``sigma -> 0`` while the gain
    falls like ``sigma``; with both terms the search leaves the cancelling region (each
    term alone, with ``weight = 1``, balances the gain term to first order).  The gains are
    then larger (median ``||Kp|| + ||Kd||`` 1.05 and 1.45 times those of the former
    gain-favouring objective on the random systems of ``benchmarks/bench_place.py`` with
    ``n = 10`` and ``40``, still 45 and 120 times below the baseline there); on the
    two-link arm of the sliding-mode study they grow by a factor of about 600, to those of
    a design that keeps the inertia (``||D L + Kd_v|| / ||D L||`` about 1), which stays
    stable for parameter scalings from 0.5 to 2.

    *C-controllable, Schur method.*  ``Kd`` is the same completion with ``V = I`` (rows of
    ``E + BKd`` orthogonal to the fixed rows ``U2' E``, scale nearest to the open loop
    clipped to their singular values, so ``cond(E + BKd) = cond(U2' E)``), then Varga's
    generalized Schur method assigns all ``n`` poles of ``(A, E + BKd, B)``.

    *rank [E, B] = q < n.*  Any ``ker(E + BKd)`` lies in ``S_EB``.  For an
    ``(n - q)``-dimensional ``N`` in ``S_EB``, ``Kd = -B^+ E`` on ``N`` plus a completion on
    its complement gives ``rank(E + BKd) = q`` and ``ker(E + BKd) = N``; then
    ``(E + BKd, A, B)`` is impulse controllable iff ``A N + Im [E, B] = R^n``, which some
    ``N`` achieves iff ``rank [E, B, A S_EB] = n`` (this derivation; compare
    Bunse-Gerstner, Mehrmann and Nichols 1992, where the regularizing derivative feedback
    is built from the same null spaces).  ``N`` is chosen from the dominant right singular
    vectors of ``P' A S_EB`` (``P`` a basis of ``Im [E, B]^perp``), and :func:`place`'s
    algorithm assigns the ``q`` finite poles.

    *Output.*  ``y = (C - D Kp) x - D Kd x' + D v``: when ``D Kd = 0`` the closed loop is
    ``(E + BKd, A - BKp, B, C - DKp, D)``; otherwise it is realized exactly with the states
    ``(x, z)``, ``z = x'``: ``E_a = diag(I, 0)``, ``A_a = [[0, I], [A - BKp, -(E + BKd)]]``,
    ``B_a = [0; B]``, ``C_a = [C - DKp, -DKd]``, ``D_a = D``.

    References
    ----------
    A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, "Regularization of descriptor systems
    by derivative and proportional state feedback", SIAM J. Matrix Anal. Appl. 13 (1992)
    46-67.
    J. Kautsky, N. K. Nichols, P. Van Dooren, Int. J. Control 41 (1985) 1129-1155.
    J. Kautsky, N. K. Nichols, E. K.-W. Chu, Linear Algebra Appl. 121 (1989) 9-37.
    A. Varga, IEEE Trans. Autom. Control 26 (1981) 517-519; Systems Control Lett. 24
    (1995) 133-138.

    Examples
    --------
    The regularity trap closed by derivative feedback: both poles finite and assigned.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss(np.eye(2), [[0.0], [1.0]], np.eye(2), 0, [[0.0, 1.0], [0.0, 0.0]])
    >>> d = ds.place_pd(sys, [-1.0, -2.0])
    >>> sorted(d.poles.real.round(8).tolist()), d.modes, d.rank_E_cl
    ([-2.0, -1.0], 'all_n', 2)
    """
    sys = _as_descriptor(sys, "place_pd")
    weight = _check_options(method, eigenvectors, maxiter, weight)
    singularity_weight = nonnegative_number(singularity_weight, "singularity_weight")
    p = validate_poles(poles)
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    n, m = B.shape
    if not isinstance(kd, str):
        Kd_user = as_matrix(kd, "kd", shape=(m, n))
        E_K = E + B @ Kd_user
        tol, ctrl, inf = _feasibility(A, E_K, B, atol, rtol)
        unc = ctrl.uncontrollable
        if not inf.impulse_controllable:
            raise InfeasiblePlacementError(
                "with the given kd, (E + B kd, A, B) is not impulse controllable: no "
                "proportional gain makes the closed loop impulse-free",
                reason="not_impulse_controllable",
                uncontrollable=unc,
            )
        to_place, auto_kept = _poles_to_place(p, inf.rank_E, unc, "PD feedback with this kd")
        K1, used = _p_core(
            ctrl.A, ctrl.E, ctrl.B, to_place, tol, method, eigenvectors, maxiter, weight
        )
        Kp = K1 @ ctrl.Z1.T
        mode = _modes(inf.rank_E, n, numerical_rank(E, tol))
        return _finish(
            PDDesign,
            sys,
            Kp,
            Kd_user,
            p,
            unc,
            auto_kept,
            used,
            inf.rank_E,
            1 if inf.rank_E < n else 0,
            mode,
            tol,
            atol,
            rtol,
        )
    if kd not in ("search", "min_norm"):
        raise ArgumentError(f"kd must be 'search', 'min_norm' or an m x n array, got {kd!r}")
    tol, ctrl, inf = _feasibility(A, E, B, atol, rtol)
    unc = ctrl.uncontrollable
    q = inf.rank_EB
    if q < n and p.size == n:
        raise InfeasiblePlacementError(
            f"rank [E, B] = {q} < n = {n}: PD feedback leaves {n - q} modes infinite, so at "
            f"most {q} finite poles can be assigned"
            + (
                f"; request {q} poles for an impulse-free closed loop"
                if inf.pd_index_one
                else " and, since rank [E, B, A S_EB] < n, not even that impulse-free"
            ),
            reason="rank_EB_deficient",
            uncontrollable=unc,
        )
    if q < n and not inf.pd_index_one:
        raise InfeasiblePlacementError(
            f"rank [E, B] = {q} < n and rank [E, B, A S_EB] < n (S_EB a basis of "
            "{x : E x in Im B}): no PD feedback makes the closed loop impulse-free with "
            f"{q} finite poles",
            reason="not_impulse_controllable",
            uncontrollable=unc,
        )
    to_place, auto_kept = _poles_to_place(p, q, unc, "PD feedback")
    if q == n:
        Kp1, Kd1, used = _pd_core(
            ctrl.A,
            ctrl.E,
            ctrl.B,
            to_place,
            tol,
            method,
            kd,
            eigenvectors,
            maxiter,
            weight,
            singularity_weight,
        )
    else:
        out = derivative_gain_index_one(ctrl.A, ctrl.E, ctrl.B, tol)
        if out is None:
            raise InfeasiblePlacementError(
                "internal rank decisions are inconsistent on the controllable part "
                "(rank [E, B, A S_EB] < n there)",
                reason="verification_failed",
            )
        Kd1 = out[0]
        Kp1, used = _p_core(
            ctrl.A,
            ctrl.E + ctrl.B @ Kd1,
            ctrl.B,
            to_place,
            tol,
            method,
            eigenvectors,
            maxiter,
            weight,
        )
    Kp = Kp1 @ ctrl.Z1.T
    Kd = Kd1 @ ctrl.Z1.T
    mode = _modes(q, n, inf.rank_E)
    return _finish(
        PDDesign, sys, Kp, Kd, p, unc, auto_kept, used, q, 0 if q == n else 1, mode, tol, atol, rtol
    )


def pd_design_from_gains(sys, Kp, Kd, poles, *, atol=None, rtol=None):
    """The :class:`PDDesign` of given gains: closed loop, achieved poles and diagnostics.

    For gains computed elsewhere (a structured design, a hand calculation, another
    toolbox), the same verification and diagnostics as :func:`place_pd`: the closed loop
    ``(E + B Kd) x' = (A - B Kp) x + B v`` as a :class:`DescriptorStateSpace`, its finite
    poles matched to ``poles``, eigenvalue condition numbers, eigen-residual, rank,
    condition number and componentwise distance to singularity of ``E + B Kd``.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
        The open-loop system.
    Kp, Kd : (m, n) array_like
        Proportional and derivative gains (``u = -Kp x - Kd x' + v``).
    poles : array_like of complex
        The poles the gains are meant to assign (a self-conjugate set); the achieved finite
        poles are matched to them and ``pole_error`` is the largest distance.
    atol, rtol : float, optional
        Tolerances of the rank decisions on the closed loop (see :mod:`descriptor.tolerance`).

    Returns
    -------
    PDDesign
        With ``method="given"``.

    Raises
    ------
    DimensionError, NonFiniteError, ComplexDataError
        Gains of the wrong shape or with bad entries.
    ArgumentError
        ``sys`` is not a system, or ``poles`` is not a self-conjugate set.
    InfeasiblePlacementError
        ``reason="verification_failed"``: the closed loop does not have ``len(poles)``
        finite poles, or has index above 1 when some poles are infinite.

    Notes
    -----
    The closed loop is analysed by the pencil layer's rank decisions, never by
    thresholding QZ eigenvalues; the diagnostics are those of :class:`PDDesign`.

    References
    ----------
    N. J. Higham and D. J. Higham, "Structured backward error and condition of generalized
    eigenvalue problems", SIAM J. Matrix Anal. Appl. 20 (1998) 493-512 (the condition
    numbers).

    Examples
    --------
    >>> import numpy as np
    >>> import descriptor as ds
    >>> sys = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])  # G(s) = s
    >>> d = ds.place_pd(sys, [-1, -2])
    >>> again = ds.pd_design_from_gains(sys, d.Kp, d.Kd, [-1, -2])
    >>> again.method, bool(again.pole_error < 1e-12), again.modes
    ('given', True, 'all_n')
    """
    sys = _as_descriptor(sys, "pd_design_from_gains")
    p = validate_poles(poles)
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    n, m = B.shape
    Kp = as_matrix(Kp, "Kp", shape=(m, n))
    Kd = as_matrix(Kd, "Kd", shape=(m, n))
    tol = rank_tolerance(A, E, B, atol=atol, rtol=rtol)  # the design problem's threshold
    rank_E = numerical_rank(E, tol)
    return _finish(
        PDDesign,
        sys,
        Kp,
        Kd,
        p,
        np.zeros(0, dtype=complex),
        False,
        "given",
        p.size,
        0 if p.size == n else 1,
        _modes(p.size, n, rank_E),
        tol,
        atol,
        rtol,
    )
