"""The design problem shared by :func:`~descriptor.place`, :func:`~descriptor.place_pd` and
:func:`~descriptor.pd_design_from_gains`: option checks, feasibility, and the verification
that turns gains into a design object.

Every design ends in :func:`finish`, which verifies the closed loop by the pencil layer's
rank decisions (:func:`descriptor._placement._diagnostics.analyse`) against the
:class:`DesignProblem` (number of finite poles and index designed) and builds the
:class:`~descriptor.PlacementDesign` or :class:`~descriptor.PDDesign`.
"""

import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from .._placement._completion import singularity_ratio
from .._placement._diagnostics import analyse
from .._placement._poles import CONJ_TOL, fmt_poles, pole_floor, split_kept, validate_poles
from .._validation import nonnegative_number
from ..exceptions import (
    ArgumentError,
    DescriptorError,
    IllConditionedWarning,
    InfeasiblePlacementError,
)
from ..pencil._scaling import log_balance, time_normalization
from ..pencil.controllability import separate_uncontrollable
from ..pencil.infinity import infinite_structure
from ..tolerance import EPS, rank_tolerance
from .results import PDDesign, PlacementDesign

__all__ = [
    "DesignProblem",
    "Scaling",
    "balancing_scaling",
    "design_units",
    "check_options",
    "feasibility",
    "poles_to_place",
    "mode_name",
    "finish",
]

_METHODS = ("auto", "knv", "schur")
_EIGENVECTORS = ("robust", "any")
_FEEDBACKS = ("proportional", "pd")


def _read_only(M, dtype=float):
    a = np.array(M, dtype=dtype)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class DesignProblem:
    """What a design was asked to achieve, checked by :func:`finish`.

    Attributes
    ----------
    sys : DescriptorStateSpace
        The open-loop system.
    feedback : {"proportional", "pd"}
        ``u = -K x + v`` (a :class:`~descriptor.PlacementDesign`) or
        ``u = -Kp x - Kd x' + v`` (a :class:`~descriptor.PDDesign`).
    requested : ndarray of complex
        The validated requested poles.
    uncontrollable : ndarray of complex
        The uncontrollable finite eigenvalues of the system.
    auto_kept : bool
        Whether ``uncontrollable`` were left out of the request and are kept automatically
        (the achieved poles are then matched to ``requested`` followed by them).
    n_finite, max_index : int
        The designed number of finite closed-loop poles and the largest admissible
        closed-loop index.
    modes : str
        ``"all_n"``, ``"finite_and_dynamic"`` or ``"rank_EB"`` (see :func:`mode_name`).
    tol : float
        The rank threshold of the design problem.
    atol, rtol : float or None
        The user's tolerances, applied again to the closed loop's own data.
    scaling : Scaling
        The units the gains were computed in (:func:`design_units`: balanced, or those of
        :meth:`Scaling.of`), in which the verification of the closed loop makes its rank
        decisions; :attr:`time` is its time factor.
    """

    sys: object = field(repr=False)
    feedback: str
    requested: np.ndarray
    uncontrollable: np.ndarray
    auto_kept: bool
    n_finite: int
    max_index: int
    modes: str
    tol: float
    atol: object = None
    rtol: object = None
    scaling: object = None

    @property
    def time(self):
        """The time factor of :attr:`scaling` (1 without one)."""
        return 1.0 if self.scaling is None else self.scaling.time

    def __post_init__(self):
        if self.feedback not in _FEEDBACKS:
            raise ValueError(f"feedback must be one of {_FEEDBACKS}, got {self.feedback!r}")

    @property
    def target(self):
        """The poles the achieved ones are matched to."""
        if self.auto_kept:
            return np.concatenate([self.requested, self.uncontrollable])
        return self.requested


def check_options(method, eigenvectors, maxiter, weight):
    """Check the options shared by :func:`~descriptor.place` and :func:`~descriptor.place_pd`;
    the validated ``weight``."""
    if method not in _METHODS:
        raise ArgumentError(f"method must be one of {_METHODS}, got {method!r}")
    if eigenvectors not in _EIGENVECTORS:
        raise ArgumentError(f"eigenvectors must be one of {_EIGENVECTORS}, got {eigenvectors!r}")
    if not isinstance(maxiter, (int, np.integer)) or isinstance(maxiter, bool) or maxiter < 0:
        raise ArgumentError(f"maxiter must be an integer >= 0, got {maxiter!r}")
    return nonnegative_number(weight, "weight")


def poles_to_place(p, N, unc, what, floor=0.0):
    """The poles to assign on the controllable part (uncontrollable policy); ``floor`` is the
    problem's eigenvalue resolution (:func:`descriptor._placement._poles.pole_floor`)."""
    nu = unc.size
    if p.size == N:
        to_place, missing = split_kept(p, unc, floor)
        if missing.size:
            raise InfeasiblePlacementError(
                f"the system has the uncontrollable finite eigenvalues {fmt_poles(unc)}, "
                f"which no feedback can move, and the requested poles do not include "
                f"{fmt_poles(missing)}; include them in the request to keep them, or request "
                f"only the {N - nu} controllable poles",
                reason="not_r_controllable",
                uncontrollable=unc,
            )
        return validate_poles(to_place, floor), False
    if nu and p.size == N - nu:
        return p, True
    expected = f"{N}" if not nu else f"{N} (or {N - nu}, the uncontrollable {fmt_poles(unc)} kept)"
    raise InfeasiblePlacementError(
        f"{p.size} poles requested, but {what} assigns exactly {expected}",
        reason="wrong_number_of_poles",
        uncontrollable=unc,
    )


def _power_of_two(ratio):
    """The power of two nearest below a positive ``ratio`` (1 for 0, inf or nan)."""
    if not np.isfinite(ratio) or ratio <= 0.0:
        return 1.0
    return float(2.0 ** np.floor(np.log2(ratio)))


@dataclass(frozen=True, eq=False)
class Scaling:
    """The units in which a design is computed.

    ``A_s = time * Dl A Dr``, ``E_s = Dl E Dr``, ``B_s = Dl B Du`` with the diagonal
    scalings ``Dl = diag(rows)`` of the equations and ``Dr = diag(states)`` of the states
    (the identity when ``rows``/``states`` are None) and ``Du = input`` (one factor for
    all inputs, or one per input).

    From :meth:`of`, both factors are powers of two
    (exact scalings) and there is no diagonal scaling: ``time`` is the factor of the rule
    of the pencil layer (:func:`~descriptor.pencil._scaling.time_normalization`,
    ``||A_s||_1`` within a factor ``sqrt 2`` of ``s = ||E||_1``), and ``||B_s||_1`` in
    ``(s/2, s]`` with ``s = max(||A_s||_1, ||E||_1)``.  So the rank decisions of the design
    do not depend on the units of time and of the inputs: a large ``B`` does not raise the
    threshold of the decisions on ``sE - A``, and a fast time scale (large ``A``) does not
    raise the threshold of the decisions on ``E``-data (``E V`` in the derivative
    completion).  The one criterion that depended on these units, the gain term
    ``||Kp|| tau + ||Kd||`` of the PD search, is made invariant by its own time scale
    ``tau = ||E|| / ||A||``.  The design then depends on the units of the states and of the
    equations, since the robust eigenvectors, the completion of ``E + B Kd`` and the gain
    norms are Euclidean.

    The gains of :func:`~descriptor.place` and :func:`~descriptor.place_pd` are computed
    by default in the units of :func:`balancing_scaling` instead (see
    :func:`design_units`), which is exactly equivariant under every change of units: the
    balanced data, hence the design computed from them, are the same (up to rounding)
    whatever the units of time, inputs, states and equations; the gains map back by
    :meth:`gains`.  With a user ``atol`` (an absolute threshold in the units of the data)
    there is no scaling at all.
    """

    time: float = 1.0
    input: object = 1.0  # a float, or one factor per input (balanced)
    rows: np.ndarray | None = None
    states: np.ndarray | None = None

    @classmethod
    def of(cls, A, E, B, atol):
        if atol is not None and float(atol) > 0:
            return cls()
        nA = float(np.linalg.norm(A, 1)) if A.size else 0.0
        nE = float(np.linalg.norm(E, 1)) if E.size else 0.0
        nB = float(np.linalg.norm(B, 1)) if B.size else 0.0
        t = time_normalization(A, E)  # the rule of the pencil layer
        s = max(nE, t * nA)
        b = _power_of_two(s / nB) if nB > 0 and s > 0 else 1.0
        return cls(time=t, input=b)

    def equations_states(self, M):
        """``Dl M Dr`` (``M`` itself without a diagonal scaling)."""
        M = np.asarray(M)
        if self.rows is None:
            return M
        return (self.rows[:, None] * M) * self.states[None, :]

    def data(self, A, E, B):
        """``(A_s, E_s, B_s)``."""
        B = np.asarray(B)
        if self.rows is not None:
            B = self.rows[:, None] * B
        # B Du: one factor per input (a vector) or for all of them
        return self.time * self.equations_states(A), self.equations_states(E), B * self.input

    def gains(self, Kp, Kd):
        """Gains of the original data from those of the scaled data:
        ``A_s - B_s Kp_s = time Dl (A - B Kp) Dr`` with ``Kp = Du Kp_s Dr^-1 / time``,
        and ``E_s + B_s Kd_s = Dl (E + B Kd) Dr`` with ``Kd = Du Kd_s Dr^-1`` (``Du`` the
        input factor, one per input when balanced)."""
        u = np.asarray(self.input, dtype=float)
        u = u[:, None] if u.ndim else u
        Kp, Kd = Kp * (u / self.time), Kd * u
        if self.states is not None:
            Kp = Kp / self.states[None, :] if np.ndim(Kp) == 2 else Kp
            Kd = Kd / self.states[None, :] if np.ndim(Kd) == 2 else Kd
        return Kp, Kd


#: Entries of ``A``, ``E`` or ``B`` at most this many times the largest of their matrix are
#: left out of the balancing (rounding noise next to the data's own entries).
BALANCE_NOISE = EPS


def balancing_scaling(A, E, B, pole_scale=None):
    """The :class:`Scaling` that makes the magnitudes of the entries of the design data
    as close to 1 as possible, in the least-squares sense of their logarithms.

    With ``r_i``, ``c_j``, ``g``, ``b_k`` the base-2 logarithms of the row and column
    scalings, of the time factor and of the factor of input ``k``, it minimises

    .. math::

        \\sum_{e_{ij} \\ne 0} (\\log_2|e_{ij}| + r_i + c_j)^2
        + \\sum_{a_{ij} \\ne 0} (\\log_2|a_{ij}| + r_i + c_j + g)^2
        + \\sum_{b_{ik} \\ne 0} (\\log_2|b_{ik}| + r_i + b_k)^2

    (:func:`~descriptor.pencil._scaling.log_balance`; entries below
    ``BALANCE_NOISE`` times the largest of their matrix are left out).  A change of the
    units of the equations, states, time and of each input (``Dl E Dr``, ``a Dl A Dr``,
    ``Dl B Du``) adds to every logarithm a term that the unknowns absorb exactly, so the
    scaled data are the same in every unit (this is Ward's balancing objective for
    ``A - lambda E`` (Ward 1981, SLICOT TG01AD) with the time and input factors and without
    its rounding to powers of two, which would leave a factor up to 2 of the units in the
    scaled data).  The null space of the normal equations (a uniform scaling of the rows
    against the columns and the inputs, and disconnected blocks) leaves the scaled data
    unchanged, except for one that moves ``g`` when no entry of ``E`` ties the magnitude
    of ``A`` to a time unit (``E = 0``, or a block of ``A`` without ``E``): then the time
    factor is ``1 / pole_scale`` (the largest requested pole modulus, which scales with
    the time unit; 1 without it) and the others are solved with it fixed.

    References
    ----------
    R. C. Ward, "Balancing the generalized eigenvalue problem", SIAM J. Sci. Stat.
    Comput. 2 (1981) 141-152.
    """
    A, E, B = (np.asarray(M, dtype=float) for M in (A, E, B))
    m, n = A.shape
    if m == 0 or n == 0:
        return Scaling(rows=np.ones(m), states=np.ones(n))
    time = -np.log2(pole_scale) if pole_scale and np.isfinite(pole_scale) else 0.0
    # the columns of B are the inputs: one factor each; one free factor, the time (of A)
    r, c, (g,) = log_balance(
        m, n + B.shape[1], [(E, 0, 0, None), (A, 0, 0, 0), (B, 0, n, None)], n_free=1,
        fallback=(time,), noise=BALANCE_NOISE,
    )  # fmt: skip
    return Scaling(time=float(2.0**g), input=2.0 ** c[n:], rows=2.0**r, states=2.0 ** c[:n])


def feasibility(A, E, B, atol, rtol, what=None, scaling=None):
    """``(tol, separation, infinite structure, scaling)`` of ``(A, E, B)``: the computations of
    :func:`descriptor.controllability_report` (one threshold for the whole problem), on the
    data in the units of :class:`Scaling` (the separation's ``uncontrollable`` in these
    units too; divide by ``scaling.time``).  The regularity of ``sE - A`` is decided at the
    pencil's own threshold ``rank_tolerance(A, E, atol=atol, rtol=rtol)`` (the user's
    ``atol`` included); with ``what`` (the caller's name) a singular pencil raises
    :class:`~descriptor.exceptions.SingularPencilError`.  ``scaling`` is the
    :class:`Scaling` to use (by default that of :meth:`Scaling.of`, without balancing)."""
    sc = Scaling.of(A, E, B, atol) if scaling is None else scaling
    As, Es, Bs = sc.data(A, E, B)
    tol = rank_tolerance(As, Es, Bs, atol=atol, rtol=rtol)
    sep = separate_uncontrollable(
        As, Es, Bs, tol, what, pencil_tol=rank_tolerance(As, Es, atol=atol, rtol=rtol)
    )
    return tol, sep, infinite_structure(As, Es, Bs, tol), sc


def design_units(A, E, B, atol, rtol, verdicts, balance, poles=(), keys=("rank_E", "rank_EB")):
    """The output of :func:`feasibility` that a design computes its gains from.

    ``verdicts`` is :func:`feasibility` of the data in their own units: its rank decisions
    are the verdicts of the design (feasibility, number of poles, uncontrollable modes; a
    tiny entry of the data may be rounding noise, so they are never taken on rescaled
    data).  With ``balance``, the same computations on the data balanced by
    :func:`balancing_scaling` are returned when they reach the same verdicts (ranks of
    ``E`` and ``[E, B]``, impulse controllability, the PD index-one condition and the
    number of uncontrollable modes): the gains computed from them do not depend on the
    units of the states, equations, time and inputs (``poles``, the requested ones, set
    the time unit when the data do not).  Otherwise (or with a user ``atol``,
    an absolute threshold in the units of the data), ``verdicts`` itself.
    """
    if not balance or (atol is not None and float(atol) > 0):
        return verdicts
    try:
        size = float(np.max(np.abs(poles))) if np.size(poles) else 0.0
        scaling = balancing_scaling(A, E, B, pole_scale=size)
        out = feasibility(A, E, B, atol, rtol, scaling=scaling)
    except (DescriptorError, np.linalg.LinAlgError):
        return verdicts
    return out if _same_verdicts(out, verdicts, keys) else verdicts


def _same_verdicts(a, b, keys):
    """Whether two outputs of :func:`feasibility` agree on the ranks ``keys`` of their
    :class:`~descriptor.pencil.infinity.InfiniteStructure` and on the dimensions of the
    controllable part and of the uncontrollable modes."""
    (_, sep_a, inf_a, _), (_, sep_b, inf_b, _) = a, b
    same = all(getattr(inf_a, k) == getattr(inf_b, k) for k in keys)
    return (
        same
        and sep_a.A.shape == sep_b.A.shape
        and sep_a.uncontrollable.size == sep_b.uncontrollable.size
    )


def mode_name(n_finite, n, rank_E):
    """The ``modes`` label of a design with ``n_finite`` finite poles."""
    if n_finite == n:
        return "all_n"
    if n_finite == rank_E:
        return "finite_and_dynamic"
    return "rank_EB"


def closed_loop(sys, Kp, Kd):
    """The closed loop of ``u = -Kp x - Kd x' + v`` as a :class:`DescriptorStateSpace`."""
    from ..system import DescriptorStateSpace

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


def finish(problem, Kp, Kd, method):
    """Verify the gains ``(Kp, Kd)`` computed by ``method`` for ``problem``; the design object.

    The closed loop ``(A - B Kp, E + B Kd)`` must have ``problem.n_finite`` finite poles
    and index ``<= problem.max_index`` by the pencil layer's rank decisions (at the user's
    ``atol, rtol`` on the closed loop's own data), otherwise
    :class:`~descriptor.exceptions.InfeasiblePlacementError` with
    ``reason="verification_failed"`` is raised and no gains are returned.
    """
    sys, requested, unc = problem.sys, problem.requested, problem.uncontrollable
    atol, rtol = problem.atol, problem.rtol
    A, B, _, _, E = (np.asarray(M) for M in sys._data())
    A_K = A - B @ Kp
    E_K = E + B @ Kd
    target = problem.target
    sc = problem.scaling if problem.scaling is not None else Scaling()
    rep = analyse(
        A_K, E_K, target, atol=atol, rtol=rtol, time=sc.time, rows=sc.rows, states=sc.states
    )
    if rep.n_finite != problem.n_finite or rep.index > problem.max_index:
        if method == "given":
            # the user's gains: say what they do, not that the problem is ill-conditioned
            raise InfeasiblePlacementError(
                f"the given gains assign {rep.n_finite} finite closed-loop poles (index "
                f"{rep.index}), but {requested.size} poles were given"
                + (
                    f" (with {problem.n_finite} < n finite poles the closed loop must have "
                    f"index <= {problem.max_index})"
                    if rep.n_finite == problem.n_finite
                    else ""
                )
                + f"; the finite closed-loop poles are {fmt_poles(rep.poles)}",
                reason="verification_failed",
            )
        raise InfeasiblePlacementError(
            "internal verification failed: the closed loop has "
            f"{rep.n_finite} finite poles and index {rep.index} by the rank decisions of the "
            f"pencil layer, {problem.n_finite} finite poles and index <= {problem.max_index} "
            "were designed (the problem is too ill-conditioned at this tolerance)",
            reason="verification_failed",
        )
    poles = rep.poles
    floor = pole_floor(A, E)
    err = float(np.max(np.abs(poles - target))) if target.size else 0.0
    cerr = _cluster_error(poles, target, floor)
    if cerr > np.sqrt(EPS) * _pole_size(target) + floor:
        warnings.warn(
            f"the achieved closed-loop poles differ from the requested ones by up to {err:.3g} "
            f"(cluster means by {cerr:.3g}); the largest eigenvalue condition number is "
            f"{float(np.max(rep.condition)) if rep.condition.size else 0.0:.3g}",
            IllConditionedWarning,
            stacklevel=3,
        )
    n = A.shape[0]
    # the rank of E + B Kd decided in the units of the design, its condition in the data's
    A_Ks, E_Ks, _ = sc.data(A_K, E_K, B)
    sv_s = sla.svdvals(E_Ks) if n else np.zeros(0)
    rank_cl = int(np.count_nonzero(sv_s > rank_tolerance(A_Ks, E_Ks, atol=atol, rtol=rtol)))
    sv = sla.svdvals(E_K) if n else np.zeros(0)
    cond_cl = float(sv[0] / sv[-1]) if n and rank_cl == n else (np.inf if n else 1.0)
    common = dict(
        closed_loop=closed_loop(sys, Kp, Kd),
        requested_poles=_read_only(requested, complex),
        poles=_read_only(poles, complex),
        uncontrollable_poles=_read_only(unc, complex),
        modes=problem.modes,
        n_finite=int(rep.n_finite),
        index=int(rep.index),
        method=method,
        eigenvalue_condition=_read_only(rep.condition),
        eigen_residual=float(rep.eigen_residual),
        pole_backward_error=float(rep.pole_backward_error),
        pole_error=err,
        rank_E_cl=rank_cl,
        cond_E_cl=cond_cl,
        tol=float(problem.tol),
        decisions=_decisions(A, E, B, atol, rtol),
    )
    if problem.feedback == "proportional":
        return PlacementDesign(K=_read_only(Kp), **common)
    dist = 0.0
    if n and rank_cl == n:
        WE = np.abs(E) + np.abs(B) @ np.abs(Kd)
        rho = singularity_ratio(np.abs(np.linalg.inv(E_K)), WE)
        dist = 1.0 / rho  # rho >= rho(|E_K^{-1} E_K|) = 1
    return PDDesign(
        Kp=_read_only(Kp), Kd=_read_only(Kd), singularity_distance=float(dist), **common
    )


def _decisions(A, E, B, atol, rtol):
    """The rank decisions of the feasibility checks of ``(A, E, B)`` (:func:`feasibility`)."""
    try:
        _, sep, inf, _ = feasibility(A, E, B, atol, rtol)
    except Exception:  # pragma: no cover - the design itself succeeded on these data
        return ()
    return tuple(sep.decisions) + tuple(inf.decisions)


def _pole_size(target):
    """The scale of a pole set (its largest modulus, 0 for none)."""
    return float(np.max(np.abs(target))) if target.size else 0.0


def _cluster_error(poles, target, floor=0.0):
    """Largest ``|mean(achieved matched to a value) - value|`` over the distinct requested
    values: the mean of the computed eigenvalues of a multiple eigenvalue is well
    conditioned although each of them is perturbed like ``eps^(1/k)``.  Requested values
    are equal within :data:`CONJ_TOL` relative, with the problem's resolution ``floor``."""
    if target.size == 0:
        return 0.0
    worst = 0.0
    done = np.zeros(target.size, dtype=bool)
    for i, z in enumerate(target):
        if done[i]:
            continue
        same = np.abs(target - z) <= CONJ_TOL * np.maximum(np.abs(target), abs(z)) + floor
        done |= same
        worst = max(worst, float(abs(np.mean(poles[same]) - z)))
    return worst
