"""PD force/motion control designed on the linearized reduced model, and its realizations.

Design (:func:`design_pd`)
--------------------------
The reduced model (14) linearized at rest (:func:`sliding.linearization.linearize`,
``form="reduced"``), state ``x = (dq1, dq1', dlambda)``, is C-controllable for a
nonredundant robot with independent contact constraints: ``rank [E, B] = 2k + m`` since
``B = [0; I_n]`` covers the ``n`` dynamic rows.  So PD feedback
``u = -Kp x - Kd x' + v`` (:func:`descriptor.place_pd`) places all ``2k + m`` poles:
``2k`` for the motion on the manifold and ``m`` for the contact force, which derivative
feedback turns from an algebraic variable into a dynamic one.  Proportional feedback
alone (:func:`descriptor.place`) places only the ``rank E = 2k`` motion poles; the
multipliers stay algebraic, fixed instantaneously by the torques.

The derivative gain.  ``derivative="force_rate"`` (default) uses derivative action only
where it is needed, on the multiplier rate and through the contact-force channel
``J^T``:

.. math::

    K_d = \\begin{bmatrix} 0 & 0 & J_0^T\\,\\mathrm{diag}(1 / p_{f,i}) \\end{bmatrix},
    \\qquad p_{f,i} < 0 \\text{ the force poles},

so ``E + B Kd = [[I, 0, 0], [0, D0 L0, J0^T diag(1/p_f)]]`` is nonsingular (``[D L, J^T]``
is, because ``J L = 0`` and ``D > 0``).  Torques ``J^T w`` do not move the robot on the
manifold (``L^T J^T = 0``) and shift the multiplier by exactly ``-w`` whatever the inertia
(``-(J D^-1 J^T)^-1 J D^-1 J^T = -I``), so this ``Kd`` acts on the force alone with a
model-independent gain.  This ``Kd`` alone already puts the force mode at ``p_f``
(``eig(A, E + B Kd)`` is ``p_f`` and the open-loop motion poles, the force eigenvectors
the pure multiplier directions), so ``Kp = [K_m, 0]`` has no force column: ``K_m``
assigns the motion poles on the rows and columns that contain neither ``lambda`` nor
``lambda'`` (:func:`descriptor.place` on that standard system, with torques along
``D L`` that do not move the multiplier), and the closed-loop pencil is block triangular
with exactly the requested motion and force poles, each force pole on a force mode.  The
gains are verified and diagnosed by :func:`descriptor.pd_design_from_gains`.

``derivative="toolbox"`` keeps :func:`descriptor.place_pd`'s own choice (``kd="search"``:
the scale of ``E + B Kd`` that minimises the componentwise relative sensitivity of the
poles, the reciprocal componentwise distance of ``E + B Kd`` to singularity and the gain
norm; see :attr:`descriptor.PDDesign.singularity_distance`).  On the paper's arm it keeps
the inertia (``D L + Kd_v`` close to ``D L``) and its linear closed loop tolerates
parameter errors as well as the force-rate design's, but it may put part of the force
mode into ``Kp_lambda``:
a proportional feedback of the measured force, which closes a static loop through the
contact force, ``lambda -> u -> lambda``, of gain ``Lambda_u Kp_lambda``
(``Lambda_u = d lambda / d u``).  With an exact, instantaneous ``x'`` that loop is solved
algebraically; with a sampled or lagged force reading its gain must stay below one
(:func:`sampled_force_loop_gain`), and no derivative filter lowers the part that
``Kp_lambda`` contributes.  The comparison study (:mod:`sliding.study`) measures both
designs in the realizations below and uses the one that survives the 1 kHz realization.

Realizations on the nonlinear plant (:class:`PDController`)
-----------------------------------------------------------
Along the reference ``(q_d, q_d', q_d'', lambda_d)`` the law is

.. math::

    u = u_{ff}(t) - K_p x - K_d \\dot x, \\quad
    x = (q_1 - q_{1d},\\ \\dot q_1 - \\dot q_{1d},\\ \\lambda - \\lambda_d), \\quad
    u_{ff} = \\hat D(q_d) \\ddot q_d + \\hat B(q_d, \\dot q_d) \\dot q_d + \\hat G(q_d)
             - J(q_d)^T \\lambda_d

(inverse dynamics along the reference with the controller's nominal parameters
``hat alpha``: at the design equilibrium ``u_ff = u0``, the holding torque).  ``x'`` holds
``q1''`` and ``lambda'``, and both depend on ``u``: an algebraic loop.

``derivatives="exact"`` (ideal sensors): the loop is solved exactly at every evaluation.
With the plant's equations ``D q'' + h = u + J^T lambda`` and
``J q'' = -J' q' - 2 w J q' - w^2 psi`` (the simulator's Baumgarte-stabilised constraint),
the unknowns ``(q'', lambda', u)`` satisfy the linear system

.. math::

    \\begin{bmatrix} D + K_{d,v} S_1 & K_{d,\\lambda} \\\\ J & 0 \\end{bmatrix}
    \\begin{bmatrix} \\ddot q \\\\ \\dot\\lambda \\end{bmatrix} =
    \\begin{bmatrix} r + J^T\\lambda - h \\\\ \\gamma \\end{bmatrix}, \\qquad
    u = r - K_{d,v} S_1 \\ddot q - K_{d,\\lambda} \\dot\\lambda,

(``S1`` selects ``q1''``, ``r`` collects the known terms of the law), nonsingular near the
equilibrium because ``E + B Kd`` is.  The multiplier becomes a state of the closed loop:
the controller carries it as its state ``z`` (``z' = lambda'``) and the plant, given that
``u``, returns ``lambda = z``.  This realization models perfect measurement of ``q''``
and ``lambda'``, so it uses the *true* plant parameters (``plant_alpha``); it is the
continuous-time reference (``sample_time=None`` in :func:`sliding.plant.simulate`).

``derivatives="filter"`` (implementable): the controller sees ``q, q'`` and the measured
force only, and estimates ``lambda'`` (and ``q1''`` when ``Kd`` needs it) with a
first-order "dirty derivative" ``s / (tau s + 1)`` (states ``w' = (y - w) / tau``, estimate
``(y - w) / tau``).  Sampled at 1 kHz with the last measured force, the loop
``lambda_k = Lambda(u(lambda_{k-1}))`` through the estimate has the static gain
``|Lambda_u Kd_lambda| / tau = 1 / (|p_f| tau)`` (force-rate design), which must stay
below one: the filter time constant must be longer than the force time constant.  A force
sensor with its own low-pass (``sensor_tau`` of :func:`sliding.plant.simulate`) removes
the instantaneous loop.  Either way the measured derivative costs force bandwidth: the
study quantifies it.

References
----------
A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, "Regularization of descriptor systems by
derivative and proportional state feedback", SIAM J. Matrix Anal. Appl. 13 (1992) 46-67.
N. H. McClamroch and D. Wang, IEEE Trans. Autom. Control 33 (1988) 419-426.
G. F. Franklin, J. D. Powell, A. Emami-Naeini, *Feedback Control of Dynamic Systems*,
Sec. 4.3 (the filtered derivative).
"""

import itertools
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ._numerics import as_positive, as_vector, solve_small
from .controller import _LastEvaluation
from .exceptions import AlgebraicLoopError, ArgumentError, DimensionError, NonFiniteError
from .linearization import equilibrium, linearize
from .model import require_robot
from .reference import check_reference

__all__ = [
    "ForceMotionPD",
    "design_pd",
    "PDController",
    "filtered_loop_poles",
    "sampled_force_loop_gain",
    "DERIVATIVE_GAINS",
]

#: Choices of the derivative gain of :func:`design_pd`.
DERIVATIVE_GAINS = ("force_rate", "toolbox")


@dataclass(frozen=True, eq=False)
class ForceMotionPD:
    """A PD force/motion design on the linearized reduced model (result of :func:`design_pd`).

    Attributes
    ----------
    equilibrium : Equilibrium
        The design point (configuration, multipliers, holding torques).
    system : DescriptorStateSpace
        The linearized reduced model, state ``(dq1, dq1', dlambda)``.
    design : descriptor.PDDesign
        The toolbox's design object (gains, verified closed loop, diagnostics).
    Kp, Kd : ndarray, (n, 2k + m)
        The gains, sign convention ``u = -Kp x - Kd x' + v``.
    derivative : str
        ``"force_rate"`` or ``"toolbox"`` (see :func:`design_pd`).
    requested_poles, poles : ndarray of complex
        Requested and achieved closed-loop poles (all finite).
    motion_poles, force_poles : ndarray of complex
        The achieved poles split by their eigenvectors: the ``m`` modes whose eigenvectors
        have the largest total multiplier share are the force modes, a complex-conjugate
        pair never split between the two (the contact force is real).
    force_share : ndarray
        ``|v_lambda| / ||v||`` of each achieved pole's eigenvector (same order as
        ``poles``).
    independent : tuple of int
        The independent coordinates ``q1``.
    """

    equilibrium: object
    system: object
    design: object
    Kp: np.ndarray
    Kd: np.ndarray
    derivative: str
    requested_poles: np.ndarray
    poles: np.ndarray
    motion_poles: np.ndarray
    force_poles: np.ndarray
    force_share: np.ndarray
    independent: tuple

    @property
    def n(self):
        return self.Kp.shape[0]

    @property
    def k(self):
        return len(self.independent)

    @property
    def m(self):
        return self.n - self.k

    def closed_loop_poles(self, system):
        """Finite poles of ``system`` (another linearization, e.g. with the true
        parameters) under these gains: ``eig(A - B Kp, E + B Kd)`` (``E + B Kd`` must be
        nonsingular; ``inf`` entries mark where it is not)."""
        A, B, E = np.asarray(system.A), np.asarray(system.B), np.asarray(system.E)
        return sla.eigvals(A - B @ self.Kp, E + B @ self.Kd)

    def to_dict(self):
        """Plain data for JSON (complex numbers as ``[re, im]``)."""

        def cl(w):
            return [[float(np.real(v)), float(np.imag(v))] for v in np.asarray(w)]

        d = self.design
        return {
            "derivative": self.derivative,
            "q0": self.equilibrium.q.tolist(),
            "lambda0": self.equilibrium.lam.tolist(),
            "u0": self.equilibrium.u.tolist(),
            "Kp": self.Kp.tolist(),
            "Kd": self.Kd.tolist(),
            "requested_poles": cl(self.requested_poles),
            "poles": cl(self.poles),
            "motion_poles": cl(self.motion_poles),
            "force_poles": cl(self.force_poles),
            "Kp_norm": float(d.Kp_norm),
            "Kd_norm": float(d.Kd_norm),
            "pole_error": float(d.pole_error),
            "max_eigenvalue_condition": float(d.max_condition),
            "cond_E_plus_BKd": float(d.cond_E_cl),
            "singularity_distance": float(d.singularity_distance),
            "modes": d.modes,
            "method": d.method,
        }

    def __repr__(self):
        def fmt(w):
            return "[" + ", ".join(f"{complex(v):.4g}" for v in w) + "]"

        return (
            f"ForceMotionPD(derivative={self.derivative!r}, motion_poles={fmt(self.motion_poles)}, "
            f"force_poles={fmt(self.force_poles)}, ||Kp||={self.design.Kp_norm:.4g}, "
            f"||Kd||={self.design.Kd_norm:.4g}, cond(E+BKd)={self.design.cond_E_cl:.3g})"
        )


def _motion_gain(sys, k, motion_poles, method):
    """Proportional gain on ``(q1, q1')`` that places the motion poles, the force mode kept.

    The force-rate ``Kd`` acts along ``J^T`` only, and so does the multiplier in the
    dynamic rows of the reduced form (its ``A[k:, 2k:]``).  With ``N`` an orthonormal basis
    of the left null space of that block, the kinematic rows and ``N^T`` times the
    dynamic rows contain neither ``lambda`` nor ``lambda'``: they are a standard system in
    ``(q1, q1')`` (``E`` block nonsingular), on which :func:`descriptor.place` assigns the
    motion poles with torques along ``B_dyn^{-1} D L`` (which do not move the multiplier,
    ``Lambda_u D L = 0``).  With ``Kp = [K_m, 0]`` the closed-loop pencil is block triangular in
    those rows: its poles are the motion poles and the force poles ``p_f`` of ``Kd``, whose
    eigenvectors are the pure multiplier directions (``Kp e_lambda = 0``).
    """
    import descriptor as ds

    A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
    m = A.shape[1] - 2 * k
    # the multiplier block J^T has full column rank m (J2 is nonsingular, checked by the
    # model's partition): its left null space is the trailing left singular vectors
    N = np.linalg.svd(A[k:, 2 * k :])[0][:, m:]
    # motion torques along B_dyn^-1 D L: they accelerate the manifold coordinates and leave
    # the multiplier alone (lambda = Lambda_u u with Lambda_u D L = 0)
    W, _ = np.linalg.qr(np.linalg.solve(B[k:], E[k:, k : 2 * k]))
    rows = lambda M: np.vstack([M[:k], N.T @ M[k:]])  # noqa: E731 - the row selection
    Em, Am, Bm = rows(E)[:, : 2 * k], rows(A)[:, : 2 * k], rows(B) @ W
    motion = ds.dss(Am, Bm, np.zeros((0, 2 * k)), np.zeros((0, W.shape[1])), Em)
    return W @ np.asarray(ds.place(motion, motion_poles, method=method).K)


def _conjugate_groups(poles):
    """Indices of ``poles`` grouped into real singletons and complex-conjugate pairs."""
    scale = 1.0 + float(np.max(np.abs(poles), initial=0.0))
    tol = 1e-8 * scale
    free, groups = list(range(len(poles))), []
    while free:
        i = free.pop(0)
        if abs(poles[i].imag) <= tol:
            groups.append((i,))
            continue
        j = min(free, key=lambda jj: abs(poles[jj] - np.conj(poles[i])), default=None)
        if j is None or abs(poles[j] - np.conj(poles[i])) > tol:
            groups.append((i,))  # unpaired (cannot happen for a real design); kept alone
        else:
            free.remove(j)
            groups.append((i, j))
    return groups


def _force_modes(share, poles, m):
    """The ``m`` poles taken as the force modes: the largest total force share among the
    selections that keep every complex-conjugate pair together (the contact force is
    real, so a conjugate pair is either both force modes or both motion modes).  Falls
    back to the ``m`` largest shares when no such selection of size ``m`` exists."""
    groups = _conjugate_groups(poles)
    best, best_value = None, -np.inf
    if len(groups) <= 16:
        for r in range(1, len(groups) + 1):
            for combo in itertools.combinations(groups, r):
                idx = [i for g in combo for i in g]
                if len(idx) == m and share[idx].sum() > best_value:
                    best, best_value = idx, float(share[idx].sum())
    if best is None:
        best = np.argsort(-share, kind="stable")[:m]
    return np.sort(np.asarray(best, dtype=int))


def _split_modes(A, E, B, Kp, Kd, poles, k, m):
    """Force share of each achieved pole's eigenvector and the motion / force split."""
    w, V = sla.eig(A - B @ Kp, E + B @ Kd)
    share = np.empty(len(poles))
    free = list(range(len(w)))
    for i, p in enumerate(poles):
        j = min(free, key=lambda jj: abs(w[jj] - p))
        free.remove(j)
        v = V[:, j]
        share[i] = float(np.linalg.norm(v[2 * k :]) / np.linalg.norm(v))
    force_idx = _force_modes(share, poles, m) if m else np.zeros(0, dtype=int)
    motion_idx = np.setdiff1d(np.arange(len(poles)), force_idx)
    return share, poles[motion_idx], poles[force_idx]


def _poles(value, name):
    """``value`` as a 1-D array of finite complex poles (typed errors otherwise)."""
    try:
        w = np.atleast_1d(np.asarray(value, dtype=complex))
    except (TypeError, ValueError):
        raise ArgumentError(f"{name} must be a sequence of numbers, got {value!r}") from None
    if w.ndim != 1:
        raise DimensionError(f"{name} must be a 1-D sequence, got an array of shape {w.shape}")
    if not np.all(np.isfinite(w)):
        raise NonFiniteError(f"{name} contains NaN or Inf entries")
    return w


def _check_design(pd):
    if not isinstance(pd, ForceMotionPD):
        raise ArgumentError(f"pd must be a ForceMotionPD (from design_pd), got {type(pd).__name__}")


def design_pd(
    robot,
    *,
    q0=None,
    force,
    motion_poles,
    force_poles,
    derivative="force_rate",
    form="reduced",
    alpha=None,
    method="auto",
):
    """PD force/motion gains by descriptor pole placement on the linearized robot.

    Parameters
    ----------
    robot : ConstrainedRobot
    q0 : sequence of float, optional
        Design configuration on the manifold (default: the operating point).
    force : float or sequence of float
        Multipliers ``lambda0`` held at the design point.
    motion_poles : sequence of complex
        ``2 (n - m)`` poles for the motion on the manifold (self-conjugate).
    force_poles : sequence of float
        ``m`` poles for the contact-force dynamics (real and negative for
        ``derivative="force_rate"``, which sets ``Kd`` from them).
    derivative : {"force_rate", "toolbox"}, optional
        The derivative gain (see the module notes): ``Kd = [0, 0, J0^T diag(1 / p_f)]``
        (default) or :func:`descriptor.place_pd`'s ``kd="search"``.
    form : {"reduced", "full"}, optional
        The linearization to design on.  Only the reduced form admits it: on the full form
        ``rank [E, B] < n`` and the toolbox refuses (``InfeasiblePlacementError``).
    alpha : sequence of float, optional
        The controller's nominal parameters (default: the robot's).
    method : str, optional
        Passed to :func:`descriptor.place_pd` (``derivative="toolbox"``) or to
        :func:`descriptor.place` on the motion rows (``"force_rate"``).

    Returns
    -------
    ForceMotionPD

    Raises
    ------
    descriptor.InfeasiblePlacementError
        The form cannot take the poles (``reason="rank_EB_deficient"`` /
        ``"not_impulse_controllable"`` on the full form, ``"wrong_number_of_poles"``).
    ArgumentError
        Unknown ``derivative`` or ``form``; ``robot`` not a
        :class:`~sliding.model.ConstrainedRobot`; poles that are not numbers; force poles
        that are not real and negative for the force-rate gain; a wrong number of motion
        or force poles.
    DimensionError, NonFiniteError
        Poles not given as a 1-D sequence, or with NaN or Inf.
    OffManifoldError, SingularPartitionError
        As :func:`sliding.linearization.linearize`.

    Notes
    -----
    The closed loop ``(E + B Kd) x' = (A - B Kp) x`` is verified by the toolbox (all
    ``2k + m`` poles finite, ``E + B Kd`` nonsingular).  Which achieved pole is a force mode
    is read off the eigenvectors (``force_poles``, ``motion_poles``).  The force-rate design
    puts each force pole on a force mode by construction (module notes); with
    ``derivative="toolbox"`` pole placement assigns the set and its eigenvector choice
    decides which mode takes which pole.

    References
    ----------
    A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, "Regularization of descriptor systems
    by derivative and proportional state feedback", SIAM J. Matrix Anal. Appl. 13 (1992)
    46-67 (PD feedback assigns all ``n`` poles when ``rank [E, B] = n``).
    "Synthesis of Proportional-Plus-Derivative Feedbacks for Descriptor Systems" (the
    seed paper of :func:`descriptor.place_pd`).
    N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
    robots", IEEE Trans. Autom. Control 33 (1988) 419-426 (the reduced model).

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding import design_pd
    >>> pd = design_pd(paper.robot(), force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    >>> sorted(round(float(p.real), 6) for p in pd.poles)
    [-60.0, -50.0, -30.0]
    >>> [round(float(p.real), 6) for p in pd.force_poles], pd.design.modes
    ([-50.0], 'all_n')
    """
    import descriptor as ds

    if derivative not in DERIVATIVE_GAINS:
        raise ArgumentError(f"derivative must be one of {DERIVATIVE_GAINS}, got {derivative!r}")
    if form not in ("reduced", "full"):
        raise ArgumentError(f"form must be 'reduced' or 'full', got {form!r}")
    n, m = require_robot(robot).n, robot.m
    k = n - m
    mp = _poles(motion_poles, "motion_poles")
    fp = _poles(force_poles, "force_poles")
    eq = equilibrium(robot, q0, force, alpha=alpha)
    sys = linearize(robot, eq.q, eq.lam, form=form, alpha=eq.alpha)
    poles = np.concatenate([mp, fp])
    if form == "full":
        # the toolbox decides (and refuses: rank [E, B] = 2n < 2n + m)
        design = ds.place_pd(sys, poles, method=method)
        raise AssertionError("unreachable: place_pd accepted the full form")  # pragma: no cover
    if mp.size != 2 * k:
        raise ArgumentError(f"{2 * k} motion poles needed (2 (n - m)), got {mp.size}")
    if fp.size != m:
        raise ArgumentError(f"{m} force poles needed (one per constraint), got {fp.size}")
    if derivative == "force_rate":
        if np.any(np.abs(fp.imag) > 0) or np.any(fp.real >= 0):
            raise ArgumentError(
                f"the force-rate derivative gain needs real negative force poles, got {fp.tolist()}"
            )
        J0 = robot.jacobian(eq.q)
        Kd = np.zeros((n, 2 * k + m))
        Kd[:, 2 * k :] = J0.T @ np.diag(1.0 / fp.real)
        Kp = np.hstack([_motion_gain(sys, k, mp, method), np.zeros((n, m))])
        design = ds.pd_design_from_gains(sys, Kp, Kd, poles)
    else:
        design = ds.place_pd(sys, poles, method=method)
    Kp = np.array(design.Kp)
    Kd = np.array(design.Kd)
    achieved = np.asarray(design.poles)
    A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
    share, mpa, fpa = _split_modes(A, E, B, Kp, Kd, achieved, k, m)
    return ForceMotionPD(
        equilibrium=eq,
        system=sys,
        design=design,
        Kp=Kp,
        Kd=Kd,
        derivative=derivative,
        requested_poles=poles,
        poles=achieved,
        motion_poles=mpa,
        force_poles=fpa,
        force_share=share,
        independent=tuple(robot.independent),
    )


def filtered_loop_poles(pd, tau, system=None):
    """Poles of the linear closed loop when ``x'`` comes from dirty-derivative filters.

    The estimates ``(y - w) / tau`` with ``tau w' = y - w`` replace ``lambda'`` (and
    ``q1''`` when ``Kd`` acts on it); ``q1'`` is measured.  The closed loop is the
    descriptor system with state ``(x, w)``

    .. math::

        \\begin{bmatrix} E & 0 \\\\ 0 & \\tau I \\end{bmatrix}
        \\begin{bmatrix} \\dot x \\\\ \\dot w \\end{bmatrix} =
        \\begin{bmatrix} A - B K_p - B K_{d,q} S_v - B K_{d,f} S_f / \\tau & B K_{d,f} / \\tau
        \\\\ S_f & -I \\end{bmatrix}
        \\begin{bmatrix} x \\\\ w \\end{bmatrix}

    (``S_f`` selects the filtered signals, ``K_{d,f}`` their columns of ``Kd``), whose
    finite poles the toolbox computes (:meth:`DescriptorStateSpace.poles`).  The
    multiplier is algebraic again (``lambda'`` is not fed back any more) and the filter
    state carries the force mode: for the force-rate design it sits at about
    ``-1 / (tau + 1 / |p_f|)`` instead of ``p_f``, and tends to ``p_f`` as ``tau -> 0``.

    Parameters
    ----------
    pd : ForceMotionPD
    tau : float
        Filter time constant (s, positive).
    system : DescriptorStateSpace, optional
        The plant's linearization (default: the design model ``pd.system``).

    Returns
    -------
    ndarray of complex
        The finite poles, sorted by decreasing real part.

    Raises
    ------
    ArgumentError
        ``tau`` not positive and finite; ``pd`` not a :class:`ForceMotionPD`.
    DimensionError
        ``system`` has another state dimension than the design.

    References
    ----------
    K. J. Astrom, T. Hagglund, *PID Controllers: Theory, Design, and Tuning*, 2nd ed.,
    Instrument Society of America, 1995 (the filtered derivative).
    A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, SIAM J. Matrix Anal. Appl. 13 (1992)
    46-67 (the closed-loop pencil of PD feedback).

    Examples
    --------
    >>> from sliding import paper, design_pd, filtered_loop_poles
    >>> pd = design_pd(paper.robot(), force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    >>> [round(float(p.real), 2) for p in filtered_loop_poles(pd, 0.04)]   # -1/(0.04 + 0.02)
    [-16.67, -30.0, -60.0]
    """
    import descriptor as ds

    _check_design(pd)
    tau = as_positive(tau, "tau")
    sys = pd.system if system is None else system
    A, B, E = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.E))
    N = A.shape[0]
    k, m = pd.k, pd.m
    if A.shape != (2 * k + m, 2 * k + m) or B.shape[1] != pd.n:
        raise DimensionError(
            f"system has {A.shape[0]} states and {B.shape[1]} inputs; the design needs "
            f"{2 * k + m} states (dq1, dq1', dlambda) and {pd.n} inputs (a reduced-form "
            "linearization of the same robot)"
        )
    Kp, Kd = np.asarray(pd.Kp), np.asarray(pd.Kd)
    Sv = np.zeros((k, N))
    Sv[:, k : 2 * k] = np.eye(k)
    Sl = np.zeros((m, N))
    Sl[:, 2 * k :] = np.eye(m)
    use_acc = bool(np.any(Kd[:, k : 2 * k]))
    Sf = np.vstack([Sl, Sv]) if use_acc else Sl
    Kdf = np.hstack([Kd[:, 2 * k :], Kd[:, k : 2 * k]]) if use_acc else Kd[:, 2 * k :]
    nf = Sf.shape[0]
    Acl = A - B @ Kp - B @ Kd[:, :k] @ Sv - B @ Kdf @ Sf / tau
    Aa = np.block([[Acl, B @ Kdf / tau], [Sf, -np.eye(nf)]])
    Ea = np.block([[E, np.zeros((N, nf))], [np.zeros((nf, N)), tau * np.eye(nf)]])
    Na = N + nf
    poles = ds.dss(Aa, np.zeros((Na, 1)), np.zeros((1, Na)), 0, Ea).poles()
    return poles[np.argsort(-np.real(poles), kind="stable")]


def _force_sensitivity(sys, k):
    """``Lambda_u = -(J D^-1 J^T)^-1 J D^-1`` from a reduced-form linearization.

    ``D`` is not stored; ``Lambda_u`` only needs what the reduced model determines:
    ``[D L, -J^T] [q1''; lambda] = du`` gives ``lambda = Lambda_u du``.
    """
    DL = np.asarray(sys.E)[k:, k : 2 * k]
    Jt = np.asarray(sys.A)[k:, 2 * k :]
    M = np.hstack([DL, -Jt])
    return np.linalg.solve(M, np.eye(M.shape[0]))[k:, :]


def sampled_force_loop_gain(pd, tau, alpha=None, robot=None):
    """Gain of the force loop of the 1 kHz realization with the last measured force.

    At a sample the controller reads ``lambda(t_k^-)``, produced by the previous torque;
    the new torque changes the multiplier instantly by ``Lambda_u du`` with
    ``Lambda_u = -(J D^-1 J^T)^-1 J D^-1``.  Through the proportional force gain and the
    filter's direct term the next reading is ``lambda_k = -Lambda_u (Kp_f + Kd_f / tau)
    lambda_{k-1} + ...``: the sampled loop converges only when the spectral radius of
    ``Lambda_u (Kp_lambda + Kd_lambda / tau)`` is below one.  For the force-rate design
    (``Kd_lambda = J^T / p_f``, ``Kp_lambda = 0``) it is ``1 / (|p_f| tau)``.  As
    ``tau -> inf`` it tends to the spectral radius of ``Lambda_u Kp_lambda``: a design whose
    proportional force gain alone closes that loop with a gain above one (as
    ``derivative="toolbox"`` can) cannot be realized with the last measured force for
    any filter.

    Parameters
    ----------
    pd : ForceMotionPD
    tau : float
        Filter time constant (s).
    alpha, robot : optional
        Parameters and robot of the plant (default: the design equilibrium's; the robot
        is needed only for other parameters).

    Returns
    -------
    float
        The spectral radius; below one the sampled force loop converges.

    Raises
    ------
    ArgumentError
        ``tau`` not positive and finite; ``pd`` not a :class:`ForceMotionPD`; ``alpha``
        given without ``robot``.
    DimensionError, NonFiniteError
        ``alpha`` of the wrong length or with NaN or Inf.

    Notes
    -----
    ``lambda = Lambda_u u + ...`` follows from the KKT system
    ``[[D, -J^T], [J, 0]] [q''; lambda] = [u - h; gamma]`` (block elimination), and the
    iteration ``lambda_k = G lambda_{k-1} + c`` converges for every start exactly when the
    spectral radius of ``G`` is below one (a linear fixed-point iteration).

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    (14) for the constraint rows that fix ``lambda``; erratum 15 (the algebraic loop).
    G. F. Franklin, J. D. Powell, M. L. Workman, *Digital Control of Dynamic Systems*,
    3rd ed., Addison-Wesley, 1998 (stability of sampled loops: eigenvalues inside the
    unit circle).

    Examples
    --------
    >>> from sliding import paper, design_pd, sampled_force_loop_gain
    >>> pd = design_pd(paper.robot(), force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    >>> round(sampled_force_loop_gain(pd, 0.04), 2), round(sampled_force_loop_gain(pd, 0.01), 2)
    (0.5, 2.0)
    """
    _check_design(pd)
    tau = as_positive(tau, "tau")
    if alpha is not None and robot is None:
        raise ArgumentError(
            "other plant parameters need the robot to evaluate its inertia: pass "
            "robot=... together with alpha=..."
        )
    eq = pd.equilibrium
    sys = pd.system
    k = pd.k
    if robot is None:
        Lu = _force_sensitivity(sys, k)
    else:
        D = robot.inertia(eq.q, alpha)
        J = robot.jacobian(eq.q)
        DiJt = np.linalg.solve(D, J.T)
        Lu = -np.linalg.solve(J @ DiJt, DiJt.T)
    Kp_l = np.asarray(pd.Kp)[:, 2 * k :]
    Kd_l = np.asarray(pd.Kd)[:, 2 * k :]
    G = Lu @ (Kp_l + Kd_l / tau)
    return float(np.max(np.abs(np.linalg.eigvals(G))))


class PDController(_LastEvaluation):
    """The PD law of a :class:`ForceMotionPD` on the nonlinear plant, with feedforward.

    Parameters
    ----------
    pd : ForceMotionPD
    robot : ConstrainedRobot
        The controller's model (kinematics, partition; its nominal parameters give the
        feedforward unless ``alpha_hat`` is given).
    reference : Reference
        Desired motion and multipliers.
    derivatives : {"exact", "filter"}, optional
        ``"exact"``: ideal measurement of ``x'``, the algebraic loop solved exactly with the
        plant's equations (needs ``plant_alpha``; simulate with ``sample_time=None``).
        ``"filter"``: dirty-derivative estimates from the measured force (and ``q1'``).
    alpha_hat : sequence of float, optional
        Parameters of the feedforward (default: ``robot.nominal``).
    plant_alpha : sequence of float, optional
        True plant parameters (``"exact"`` only; what ideal sensors would reveal).
    baumgarte : float, optional
        The simulator's Baumgarte frequency (``"exact"`` only; default 20, as
        :func:`sliding.plant.simulate`).
    filter_tau : float, optional
        Time constant of the derivative filters (``"filter"`` only; default 0.04 s).
    lam0 : sequence of float, optional
        Initial multiplier of the ``"exact"`` closed loop (a state there) and initial
        filter state of ``"filter"`` (default: ``lambda_d(0)``).
    disturbance : callable, optional
        ``"exact"`` only: an input disturbance ``d(t)`` (length ``n``) that the simulation
        adds to the plant's torque; the exact loop is then solved for the plant input
        ``u + d`` (ideal sensors see its effect on ``q''`` and ``lambda'``).  The output is
        still the controller's ``u``.

    Raises
    ------
    ArgumentError
        Unknown ``derivatives``; ``"exact"`` without ``plant_alpha``; a ``disturbance``
        that is not callable or given with ``"filter"``; a nonpositive ``filter_tau``;
        ``pd`` without gains ``Kp``, ``Kd``; ``robot`` not a
        :class:`~sliding.model.ConstrainedRobot`.
    DimensionError, NonFiniteError
        A design of another robot or partition; ``alpha_hat``, ``plant_alpha`` or ``lam0``
        of the wrong length or with NaN or Inf.
    AlgebraicLoopError
        When evaluated (``"exact"``): the derivative loop
        ``[[D + Kd_v S1, Kd_lambda], [J, 0]]`` is singular at the current state.

    Notes
    -----
    See the module notes for the law and the two realizations.  The desired multiplier
    is taken as constant or slowly varying: its rate ``lambda_d'`` is not fed forward.
    ``"exact"`` needs a continuous-time simulation (``sample_time=None``): with a
    zero-order hold the plant's multiplier would drift from the controller's state.

    References
    ----------
    A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, SIAM J. Matrix Anal. Appl. 13 (1992)
    46-67 (PD feedback of descriptor systems).
    K. J. Astrom, T. Hagglund, *PID Controllers: Theory, Design, and Tuning*, 2nd ed.,
    Instrument Society of America, 1995 (the filtered derivative ``s / (tau s + 1)``).
    J.-J. E. Slotine, W. Li, *Applied Nonlinear Control*, Prentice Hall, 1991, Ch. 9
    (inverse-dynamics feedforward along the reference).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper, design_pd, PDController
    >>> robot = paper.robot()
    >>> pd = design_pd(robot, force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    >>> ctrl = PDController(pd, robot, paper.reference(robot), derivatives="exact",
    ...                     plant_alpha=paper.ALPHA_TRUE)
    >>> z0 = ctrl.initial_state(0.0, robot.operating_point, np.zeros(2))
    >>> u = ctrl.output(0.0, robot.operating_point, np.zeros(2), None, z0)
    >>> u.shape, ctrl.n_states, sorted(ctrl.feedthrough)
    ((2,), 1, [])
    """

    def __init__(
        self,
        pd,
        robot,
        reference,
        *,
        derivatives="exact",
        alpha_hat=None,
        plant_alpha=None,
        baumgarte=20.0,
        filter_tau=0.04,
        lam0=None,
        disturbance=None,
    ):
        if derivatives not in ("exact", "filter"):
            raise ArgumentError(f"derivatives must be 'exact' or 'filter', got {derivatives!r}")
        n, m = require_robot(robot).n, robot.m
        k = n - m
        if not all(hasattr(pd, a) for a in ("Kp", "Kd", "independent")):
            raise ArgumentError(
                f"pd must be a ForceMotionPD (from design_pd), got {type(pd).__name__}"
            )
        if np.shape(pd.Kp) != (n, 2 * k + m) or tuple(robot.independent) != tuple(pd.independent):
            raise DimensionError(
                f"the design does not belong to this robot or partition (gains of shape "
                f"{np.shape(pd.Kp)} for independent {tuple(pd.independent)}; the robot needs "
                f"{(n, 2 * k + m)} for independent {tuple(robot.independent)})"
            )
        self.pd = pd
        self.robot = robot
        check_reference(robot, reference)
        self.reference = reference
        self.derivatives = derivatives
        self.alpha_hat = robot._alpha(alpha_hat)
        self._ph = self.alpha_hat.tolist()
        self.Kp = np.array(pd.Kp, dtype=float)
        Kd = np.array(pd.Kd, dtype=float)
        self.Kd = Kd
        self._Kd_q = Kd[:, :k]
        self._Kd_v = Kd[:, k : 2 * k]
        self._Kd_l = Kd[:, 2 * k :]
        self._use_acc = bool(np.any(self._Kd_v))
        self._i1 = robot._i1
        self._n, self._m, self._k = n, m, k
        self._lam0 = None if lam0 is None else as_vector(lam0, m, "lam0")
        self._S1 = np.zeros((k, n))
        self._S1[np.arange(k), self._i1] = 1.0
        if derivatives == "exact":
            if plant_alpha is None:
                raise ArgumentError(
                    "derivatives='exact' models ideal sensors of q'' and lambda': give the "
                    "plant's true parameters (plant_alpha=...)"
                )
            self.plant_alpha = robot._alpha(plant_alpha)
            self._pp = self.plant_alpha.tolist()
            self.w = float(baumgarte)
            if disturbance is not None and not callable(disturbance):
                raise ArgumentError("disturbance must be a callable t -> d(t)")
            self._dist = disturbance
            self.n_states = m
            self.feedthrough = frozenset()
        else:
            if disturbance is not None:
                raise ArgumentError("disturbance is used by derivatives='exact' only")
            self.tau = as_positive(filter_tau, "filter_tau")
            self.n_states = m + (k if self._use_acc else 0)
            self.feedthrough = frozenset({"force"})

    # ---------------------------------------------------------------- helpers

    def _feedforward(self, ref):
        D, h, J, _, _ = self.robot._k_plant(ref.q, ref.dq, self._ph)
        return D @ ref.ddq + h - J.T @ ref.lam

    def initial_state(self, t0, q0, dq0):
        """``lambda(0)`` (exact) or the filter states at rest on the reference (filter)."""
        ref = self.reference(t0)
        lam0 = ref.lam if self._lam0 is None else self._lam0
        if self.derivatives == "exact":
            return np.array(lam0, dtype=float)
        z = [np.array(lam0, dtype=float)]
        if self._use_acc:
            z.append(np.asarray(dq0, dtype=float)[self._i1])
        return np.concatenate(z)

    def _compute(self, t, q, dq, lam, z):
        ref = self.reference(t)
        i1, m = self._i1, self._m
        e_q = q[i1] - ref.q1
        e_v = dq[i1] - ref.dq1
        u_ff = self._feedforward(ref)
        if self.derivatives == "exact":
            lam_c = z[:m]
            x = np.concatenate((e_q, e_v, lam_c - ref.lam))
            r = u_ff - self.Kp @ x - self._Kd_q @ e_v + self._Kd_v @ ref.ddq1
            D, h, J, c, psi = self.robot._k_plant(q, dq, self._pp)
            n = self._n
            M = np.zeros((n + m, n + m))
            M[:n, :n] = D + self._Kd_v @ self._S1
            M[:n, n:] = self._Kd_l
            M[n:, :n] = J
            gamma = -c - 2.0 * self.w * (J @ dq) - self.w**2 * psi
            d = 0.0 if self._dist is None else np.asarray(self._dist(t), dtype=float)
            rhs = np.concatenate((r + d + J.T @ lam_c - h, gamma))
            try:
                sol = solve_small(M, rhs)
            except np.linalg.LinAlgError:
                raise AlgebraicLoopError(
                    f"the PD derivative loop is singular at t = {t:g} "
                    "([[D + Kd_v S1, Kd_lambda], [J, 0]] is singular)",
                    t=t,
                ) from None
            ddq, dlam = sol[:n], sol[n:]
            u = r - self._Kd_v @ (ddq[i1]) - self._Kd_l @ dlam
            return u, dlam, {"e_m": e_q, "lam_c": lam_c.copy()}
        lam_m = np.asarray(lam, dtype=float)
        wl = z[:m]
        dlam_est = (lam_m - wl) / self.tau
        dz = [dlam_est]
        x = np.concatenate((e_q, e_v, lam_m - ref.lam))
        u = u_ff - self.Kp @ x - self._Kd_q @ e_v - self._Kd_l @ dlam_est
        if self._use_acc:
            wv = z[m:]
            ddq1_est = (dq[i1] - wv) / self.tau
            u = u - self._Kd_v @ (ddq1_est - ref.ddq1)
            dz.append(ddq1_est)
        return u, np.concatenate(dz), {"e_m": e_q}

    def __repr__(self):
        return (
            f"PDController(derivatives={self.derivatives!r}, "
            f"design={self.pd.derivative!r}, n_states={self.n_states})"
        )
