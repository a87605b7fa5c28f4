"""The design objects returned by :func:`~descriptor.place`, :func:`~descriptor.place_pd`
and :func:`~descriptor.pd_design_from_gains`: the gains, the verified closed loop and its
diagnostics."""

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .._placement._poles import fmt_poles

__all__ = ["PlacementDesign", "PDDesign"]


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
    decisions: tuple = ()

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
        Rank threshold of the design problem, on its data in the design's units (``A`` and
        ``B`` scaled by powers of two to the norm of ``E``, so that the decisions do not
        depend on the units of time and inputs; unscaled with a user ``atol``).
    decisions : tuple of RankDecision
        The rank decisions of the structure and controllability checks of the design (the
        split of ``sE - A``, the staircase of ``[sE - A, B]``, the ranks at infinity; see
        :mod:`descriptor.pencil.decisions`), in the design's units.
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
        Rank threshold of the design problem, on its data in the design's units (``A`` and
        ``B`` scaled by powers of two to the norm of ``E``, so that the decisions do not
        depend on the units of time and inputs; unscaled with a user ``atol``).
    decisions : tuple of RankDecision
        The rank decisions of the structure and controllability checks of the design (the
        split of ``sE - A``, the staircase of ``[sE - A, B]``, the ranks at infinity; see
        :mod:`descriptor.pencil.decisions`), in the design's units.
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
