"""Linearization of a constrained robot at rest into a descriptor system.

A :class:`~sliding.model.ConstrainedRobot` obeys

.. math::

    D(q)\\,\\ddot q + B(q, \\dot q)\\,\\dot q + G(q) = u + J(q)^T \\lambda, \\qquad \\psi(q) = 0,

with ``lambda`` the Lagrange multipliers and ``f = J(q)^T lambda`` the joint-space contact
force ((7) of the paper).  At rest (``q' = 0``) on the manifold, the configuration ``q0``
holds the multiplier ``lambda0`` under the torque

.. math::

    u_0 = G(q_0) - J(q_0)^T \\lambda_0 ,

which exists for every ``lambda0`` when ``J(q0)`` has full row rank ``m``
(:func:`equilibrium`).  :func:`linearize` gives the small-signal model around that
equilibrium, with *exact* Jacobians.  At rest only two of them are not zero (see below):
the gravity stiffness ``dG/dq`` (the Hessian of ``V``) and the constraint curvature
``d(J^T lambda)/dq``; both are differentiated symbolically once, when the robot model is
built (:class:`~sliding.model.ConstrainedRobot` compiles them with the rest of its
kernels), so a linearization is numeric: it costs milliseconds whatever the number of
links.

Two forms
---------
``form="full"``: state ``x = (dq, dq', dlambda)`` (``2n + m``), the position constraint
as the algebraic equation,

.. math::

    \\begin{bmatrix} I & 0 & 0 \\\\ 0 & D_0 & 0 \\\\ 0 & 0 & 0 \\end{bmatrix} \\dot x =
    \\begin{bmatrix} 0 & I & 0 \\\\ -F_q & -F_{\\dot q} & J_0^T \\\\ J_0 & 0 & 0
    \\end{bmatrix} x + \\begin{bmatrix} 0 \\\\ I \\\\ 0 \\end{bmatrix} \\delta u,

with ``F(q, q', q'', lambda) = D q'' + B q' + G - J^T lambda`` and its Jacobians
``F_q = dF/dq`` (gravity stiffness minus the constraint curvature
``sum_i lambda0_i d^2 psi_i / dq^2``), ``F_q' = dF/dq'`` (zero at rest: the Coriolis terms
are quadratic in ``q'``; likewise ``dD/dq q'' = 0`` at ``q'' = 0``).  This is the
classical index-3 form of a mechanical system with position constraints.

``form="reduced"``: the reduced model (14) of the paper, ``q = q(q1)`` on the manifold
(``dq/dq1 = L``, ``q' = L q1'``, ``q'' = L q1'' + L' q1'``), state
``x = (dq1, dq1', dlambda)`` (``2(n - m) + m``),

.. math::

    \\begin{bmatrix} I & 0 & 0 \\\\ 0 & D_0 L_0 & 0 \\end{bmatrix} \\dot x =
    \\begin{bmatrix} 0 & I & 0 \\\\ -F^{r}_{q} L_0 & -F^{r}_{\\dot q_1} & J_0^T
    \\end{bmatrix} x + \\begin{bmatrix} 0 \\\\ I \\end{bmatrix} \\delta u,

with ``F^r(q, q1', q1'', lambda) = D L q1'' + B1(q, L q1') q1' + G - J^T lambda`` (``k``
kinematic rows and ``n`` dynamic rows, ``k + n = 2k + m`` equations).  The multiplier is
fixed algebraically by the torques through ``[D L, -J^T]`` (nonsingular because
``J L = 0`` and ``D > 0``): index 1.

Outputs (``outputs=``): ``"q"`` the joint positions ``dq`` (reduced form: ``L0 dq1``),
``"dq"`` the joint velocities, ``"force"`` the multipliers ``dlambda`` and ``"joint_force"``
the joint-space force ``df = J0^T dlambda + (d(J^T lambda0)/dq) dq``.  All signals are
deviations from the equilibrium; the inputs are the torque deviations ``du``.

References
----------
N. H. McClamroch and D. Wang, "Feedback stabilization and tracking of constrained
robots", IEEE Trans. Autom. Control 33 (1988) 419-426 (reduced model and its
linearization).  K. E. Brenan, S. L. Campbell, L. R. Petzold, *Numerical Solution of
Initial-Value Problems in Differential-Algebraic Equations*, SIAM 1996, Sec. 6.2 (index 3
of position-constrained mechanics).  The paper: Force/Motion Control of Constrained Robots
Using Sliding Mode, Sections II and IV.
"""

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ._numerics import as_positive, as_vector, rank_threshold
from .exceptions import ArgumentError, SingularPartitionError
from .model import require_robot

__all__ = [
    "Equilibrium",
    "equilibrium",
    "linearize",
    "FeedbackVerdict",
    "FeedbackAnalysis",
    "feedback_analysis",
    "FORMS",
    "OUTPUTS",
]

#: The two descriptor forms of :func:`linearize`.
FORMS = ("full", "reduced")
#: The selectable outputs of :func:`linearize`.
OUTPUTS = ("q", "dq", "force", "joint_force")

#: Compiled Jacobians, keyed by (model key, independent coordinates, form).
_JACOBIAN_CACHE = {}


@dataclass(frozen=True, eq=False)
class Equilibrium:
    """A configuration at rest on the constraint manifold with its holding torques.

    Attributes
    ----------
    q : ndarray, (n,)
        Joint configuration (``psi(q) = 0``), velocity zero.
    lam : ndarray, (m,)
        The multipliers held.
    u : ndarray, (n,)
        Holding torques ``G(q) - J(q)^T lam``.
    f : ndarray, (n,)
        Joint-space contact force ``J(q)^T lam``.
    alpha : ndarray, (r,)
        The parameters used.
    """

    q: np.ndarray
    lam: np.ndarray
    u: np.ndarray
    f: np.ndarray
    alpha: np.ndarray

    def __repr__(self):
        return (
            f"Equilibrium(q={np.round(self.q, 6).tolist()}, lam={np.round(self.lam, 6).tolist()}, "
            f"u={np.round(self.u, 6).tolist()})"
        )


def _check_form(form):
    if form not in FORMS:
        raise ArgumentError(f"form must be one of {FORMS}, got {form!r}")


def _check_outputs(outputs):
    if isinstance(outputs, str):
        outputs = (outputs,)
    try:
        outputs = tuple(outputs)
    except TypeError:
        raise ArgumentError(f"outputs must be a sequence of names from {OUTPUTS}") from None
    if not outputs:
        raise ArgumentError(f"outputs must name at least one of {OUTPUTS}")
    bad = [o for o in outputs if o not in OUTPUTS]
    if bad:
        raise ArgumentError(f"unknown outputs {bad}; choose from {OUTPUTS}")
    if len(set(outputs)) != len(outputs):
        raise ArgumentError(f"outputs repeats a name: {outputs}")
    return outputs


def equilibrium(robot, q0=None, force=None, *, alpha=None, torque_limit=None, atol=None, rtol=None):
    """The holding torques of a configuration at rest that holds the multipliers ``force``.

    Parameters
    ----------
    robot : ConstrainedRobot
    q0 : sequence of float, optional
        Configuration on the manifold (default: the robot's operating point).
    force : float or sequence of float
        The multipliers ``lambda0`` (length ``m``).  The joint-space contact force is
        ``f = J(q0)^T lambda0``; in the paper's example ``f2 = -2 l1 l2 sin(q2*) lambda``.
    alpha : sequence of float, optional
        Parameters (default: the robot's nominal ones).
    torque_limit : float or sequence of float, optional
        Largest admissible ``|u_i|`` (positive); a set-point that needs more is refused.
    atol, rtol : float, optional
        Tolerances of the rank decision on ``J(q0)`` (policy of the toolbox:
        ``max(atol, rtol * max(||J(q0)||_1, ||J(q_op)||_1))``, ``q_op`` the operating point).

    Returns
    -------
    Equilibrium

    Raises
    ------
    OffManifoldError
        ``q0`` violates ``psi(q0) = 0``.
    SingularPartitionError
        ``J(q0)`` has rank ``< m``: the contact cannot take every force (``J^T lambda``
        does not reach all multipliers), so the set-point cannot be held.
    ArgumentError
        ``robot`` not a :class:`~sliding.model.ConstrainedRobot`, ``force`` missing, or the
        holding torque exceeds ``torque_limit`` (or that limit is not positive).
    DimensionError, NonFiniteError
        Wrong lengths, NaN or Inf.

    Notes
    -----
    At rest ``q' = q'' = 0`` and (1) reduces to ``G(q0) = u0 + J(q0)^T lambda0``.  Any
    ``lambda0`` can be held when ``J(q0)`` has full row rank; ``u0`` is unique (``n``
    equations for ``n`` torques).  The rank is decided on the singular values of
    ``J(q0)`` with the toolbox's one threshold per problem.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper), (1)
    and (7) (``f = J^T lambda``), Section IV ((33): ``f2 = -2 l1 l2 sin q2* lambda``).
    N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
    robots", IEEE Trans. Autom. Control 33 (1988) 419-426 (equilibria of constrained
    robots and their holding torques).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper
    >>> from sliding.linearization import equilibrium
    >>> robot = paper.robot()
    >>> eq = equilibrium(robot, force=10.0)
    >>> bool(np.allclose(eq.u, robot.gravity(eq.q) - robot.jacobian(eq.q).T @ eq.lam))
    True
    >>> round(float(eq.f[1]), 6)   # f2 = -2 l1 l2 sin(q2*) lambda, (33)
    -15.756924
    """
    n, m = require_robot(robot).n, robot.m
    q0 = robot.operating_point if q0 is None else q0
    if q0 is None:
        raise ArgumentError("give q0 (the robot has no operating point)")
    q0 = as_vector(q0, n, "q0")
    if force is None:
        raise ArgumentError("give the multipliers to hold (force=...)")
    lam0 = as_vector(force, m, "force")
    alpha = robot._alpha(alpha)
    robot.check_on_manifold(q0)
    J = robot.jacobian(q0)
    sv = np.linalg.svd(J, compute_uv=False)
    tol = _rank_tol(robot, J, atol, rtol)
    rank = int(np.sum(sv > tol))
    if rank < m:
        raise SingularPartitionError(
            f"the constraint Jacobian J(q0) has rank {rank} < m = {m} at q0 = {q0.tolist()}: "
            "the contact cannot hold an arbitrary force there (singular configuration)",
            dependent=robot.dependent,
        )
    G = robot.gravity(q0, alpha)
    u0 = G - J.T @ lam0
    if torque_limit is not None:
        lim = (
            np.full(n, as_positive(torque_limit, "torque_limit"))
            if np.ndim(torque_limit) == 0
            else as_vector(torque_limit, n, "torque_limit")
        )
        if not np.all(np.isfinite(lim)) or np.any(lim <= 0):
            raise ArgumentError(f"torque_limit must be positive, got {torque_limit!r}")
        over = np.abs(u0) > lim
        if np.any(over):
            i = int(np.argmax(np.abs(u0) / lim))
            raise ArgumentError(
                f"the force set-point {lam0.tolist()} needs the holding torque "
                f"u0 = {np.round(u0, 6).tolist()} at q0, beyond the torque limit "
                f"{lim.tolist()} (joint {i + 1}: |u| = {abs(u0[i]):.4g} > {lim[i]:.4g})"
            )
    return Equilibrium(q=q0.copy(), lam=lam0.copy(), u=u0, f=J.T @ lam0, alpha=alpha.copy())


def _rank_tol(robot, J, atol, rtol):
    """Threshold of the rank decision on ``J(q0)``: the robot's policy, or ``atol, rtol``.

    ``max(atol, rtol * max(||J(q0)||_1, ||J(q_op)||_1))`` (``q_op`` the operating point, so
    that a Jacobian vanishing as a whole is not full rank relative to itself), with the
    robot's tolerances when none are given.
    """
    scale = max(float(np.max(np.sum(np.abs(J), axis=0))), robot._J_scale)
    if atol is None and rtol is None:
        return max(robot._tol_abs, robot._tol_rel * scale)
    return rank_threshold(np.array([[scale]]), atol, rtol) if scale else float(atol or 0.0)


# --------------------------------------------------------------------------- Jacobians


def _compile_full(sym):
    n, m = sym.n, sym.m
    q, dq = list(sym.q), list(sym.dq)
    a = [sp.Dummy(f"a{i}") for i in range(n)]
    lam = [sp.Dummy(f"lam{i}") for i in range(m)]
    p, c = list(sym.parameters), list(sym.constants)
    D, J = sp.Matrix(sym.D), sp.Matrix(sym.J)
    Jt_lam = J.T * sp.Matrix(lam)
    F = D * sp.Matrix(a) + sp.Matrix(sym.B) * sp.Matrix(dq) + sp.Matrix(sym.G) - Jt_lam
    qv, dqv = sp.Matrix(q), sp.Matrix(dq)
    out = (F.jacobian(qv), F.jacobian(dqv), D, J, Jt_lam.jacobian(qv))
    from .derivation import _lambdify

    return _lambdify([q, dq, a, lam, p, c], tuple(sp.ImmutableMatrix(M) for M in out))


def _compile_reduced(sym, red):
    n, m = sym.n, sym.m
    k = n - m
    q = list(sym.q)
    v1 = [sp.Dummy(f"v1_{i}") for i in range(k)]
    a1 = [sp.Dummy(f"a1_{i}") for i in range(k)]
    lam = [sp.Dummy(f"lam{i}") for i in range(m)]
    p, c = list(sym.parameters), list(sym.constants)
    L = sp.Matrix(red.L)
    on = dict(zip(sym.dq, L * sp.Matrix(v1), strict=True))
    D, J = sp.Matrix(sym.D), sp.Matrix(sym.J)
    B1 = sp.Matrix(red.B1).xreplace(on)
    Jt_lam = J.T * sp.Matrix(lam)
    F = D * L * sp.Matrix(a1) + B1 * sp.Matrix(v1) + sp.Matrix(sym.G) - Jt_lam
    qv = sp.Matrix(q)
    out = (F.jacobian(qv), F.jacobian(sp.Matrix(v1)), D * L, J, L, Jt_lam.jacobian(qv))
    from .derivation import _lambdify

    return _lambdify([q, v1, a1, lam, p, c], tuple(sp.ImmutableMatrix(M) for M in out))


def _jacobian_functions(robot, form):
    """Compiled exact Jacobians of the residual of ``form`` at any state (cached per model
    and partition; the general form of what :func:`linearize` evaluates at rest, where it
    needs only the robot's ``rest`` kernel -- kept as the independent check of the tests).

    ``full``: ``f(q, q', q'', lam, alpha, c) -> (F_q, F_q', D, J, d(J^T lam)/dq)``;
    ``reduced``: ``f(q, q1', q1'', lam, alpha, c) -> (F_q, F_q1', D L, J, L, d(J^T lam)/dq)``
    (``F_q`` at fixed ``q1', q1''``; the Jacobian in ``q1`` is ``F_q L``).
    """
    key = (robot._key, robot.independent if form == "reduced" else None, form)
    fn = _JACOBIAN_CACHE.get(key)
    if fn is None:
        if form == "full":
            fn = _compile_full(robot.symbolic)
        else:
            fn = _compile_reduced(robot.symbolic, robot.reduced_symbolic)
        _JACOBIAN_CACHE[key] = fn
    return fn


def _state_names(robot, form):
    qn = [s.name for s in robot.symbolic.q]
    dqn = [s.name for s in robot.symbolic.dq]
    lam = [f"lambda{i + 1}" for i in range(robot.m)]
    if form == "full":
        return qn + dqn + lam
    i1 = list(robot.independent)
    return [qn[i] for i in i1] + [dqn[i] for i in i1] + lam


def _output_names(robot, outputs):
    names = []
    for o in outputs:
        if o == "q":
            names += [s.name for s in robot.symbolic.q]
        elif o == "dq":
            names += [s.name for s in robot.symbolic.dq]
        elif o == "force":
            names += [f"lambda{i + 1}" for i in range(robot.m)]
        else:
            names += [f"f{i + 1}" for i in range(robot.n)]
    return names


def linearize(
    robot,
    q0=None,
    force=None,
    *,
    form="full",
    outputs=("q", "force"),
    alpha=None,
    torque_limit=None,
    atol=None,
    rtol=None,
):
    """Descriptor model of a constrained robot linearized at rest around ``(q0, lambda0)``.

    Parameters
    ----------
    robot : ConstrainedRobot
    q0 : sequence of float, optional
        Configuration on the manifold (default: the robot's operating point).
    force : float or sequence of float
        The multipliers ``lambda0`` held at the equilibrium (``f = J(q0)^T lambda0`` is the
        joint-space contact force); see :func:`equilibrium`.
    form : {"full", "reduced"}, optional
        ``"full"``: state ``(dq, dq', dlambda)`` with the position constraint as the
        algebraic equation (index 3); ``"reduced"``: the reduced model (14), state
        ``(dq1, dq1', dlambda)`` (index 1).  See the module notes.
    outputs : sequence of str, optional
        Any of ``"q"``, ``"dq"``, ``"force"`` (``dlambda``), ``"joint_force"`` (``df``),
        in the order given (default ``("q", "force")``).
    alpha : sequence of float, optional
        Parameters (default: the robot's nominal ones).
    torque_limit : float or sequence of float, optional
        Refuse set-points whose holding torque exceeds it.
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``J(q0)`` (and ``J2`` for the reduced form).

    Returns
    -------
    DescriptorStateSpace
        ``E x' = A x + B du``, ``y = C x``; states named after the robot's coordinates
        (``q1, q1_dot, lambda1``, deviations), inputs ``u1..un``, outputs after ``outputs``.

    Raises
    ------
    OffManifoldError
        ``q0`` is off the constraint manifold.
    SingularPartitionError
        ``J(q0)`` is rank-deficient (the force cannot be held) or, for the reduced form,
        the block ``J2`` of the dependent coordinates is singular at ``q0``.
    ArgumentError
        Unknown ``form`` or output, ``robot`` not a
        :class:`~sliding.model.ConstrainedRobot`, missing ``force``, holding torque beyond
        ``torque_limit``.
    DimensionError, NonFiniteError
        Wrong lengths, NaN or Inf.

    Notes
    -----
    The Jacobians are exact: the residuals are differentiated symbolically and evaluated
    at the equilibrium (see the module notes for the matrices).  For the reduced form the
    chain rule through ``q2 = sigma(q1)`` is ``d/dq1 = (d/dq) L`` with ``L = dq/dq1`` of
    (11), itself exact (implicit function theorem).

    References
    ----------
    N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
    robots", IEEE Trans. Autom. Control 33 (1988) 419-426 (the reduced model and its
    linearization).
    K. E. Brenan, S. L. Campbell, L. R. Petzold, *Numerical Solution of Initial-Value
    Problems in Differential-Algebraic Equations*, SIAM, 1996 (index 3 of the full form).
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section II, (14).

    Examples
    --------
    >>> import descriptor as ds
    >>> from sliding import paper
    >>> from sliding.linearization import linearize
    >>> robot = paper.robot()
    >>> full = linearize(robot, force=10.0, form="full")
    >>> red = linearize(robot, force=10.0, form="reduced")
    >>> full.nstates, ds.index(full), red.nstates, ds.index(red)
    (5, 3, 3, 1)
    >>> red.state_labels
    ['q1', 'q1_dot', 'lambda1']
    """
    _check_form(form)
    outputs = _check_outputs(outputs)
    eq = equilibrium(robot, q0, force, alpha=alpha, torque_limit=torque_limit, atol=atol, rtol=rtol)
    n, m = robot.n, robot.m
    k = n - m
    q0l = eq.q.tolist()
    p = eq.alpha.tolist()
    lam_l = eq.lam.tolist()
    # the Jacobians at rest (module notes): F_q = dG/dq - d(J^T lambda)/dq, F_q' = 0
    dG, Hf = robot._f["rest"](q0l, lam_l, p, robot._cl)
    Fq = dG - Hf
    D = robot._k_D(eq.q, p)
    J = robot.jacobian(eq.q)
    if form == "full":
        Fdq = np.zeros((n, n))
        N = 2 * n + m
        E = np.zeros((N, N))
        A = np.zeros((N, N))
        E[:n, :n] = np.eye(n)
        E[n : 2 * n, n : 2 * n] = D
        A[:n, n : 2 * n] = np.eye(n)
        A[n : 2 * n, :n] = -Fq
        A[n : 2 * n, n : 2 * n] = -Fdq
        A[n : 2 * n, 2 * n :] = J.T
        A[2 * n :, :n] = J
        B = np.zeros((N, n))
        B[n : 2 * n] = np.eye(n)
        Pq = np.hstack([np.eye(n), np.zeros((n, n + m))])
        Pdq = np.hstack([np.zeros((n, n)), np.eye(n), np.zeros((n, m))])
    else:
        robot._check_J2(J)
        L = robot.L(eq.q)
        DL = D @ L
        Fv = np.zeros((n, k))
        N = 2 * k + m
        E = np.zeros((N, N))
        A = np.zeros((N, N))
        E[:k, :k] = np.eye(k)
        E[k:, k : 2 * k] = DL
        A[:k, k : 2 * k] = np.eye(k)
        A[k:, :k] = -Fq @ L
        A[k:, k : 2 * k] = -Fv
        A[k:, 2 * k :] = J.T
        B = np.zeros((N, n))
        B[k:] = np.eye(n)
        Pq = np.hstack([L, np.zeros((n, k + m))])
        Pdq = np.hstack([np.zeros((n, k)), L, np.zeros((n, m))])
    Plam = np.hstack([np.zeros((m, N - m)), np.eye(m)])
    rows = []
    for o in outputs:
        if o == "q":
            rows.append(Pq)
        elif o == "dq":
            rows.append(Pdq)
        elif o == "force":
            rows.append(Plam)
        else:
            rows.append(J.T @ Plam + Hf @ Pq)
    C = np.vstack(rows)
    import descriptor as ds

    return ds.dss(
        A,
        B,
        C,
        np.zeros((C.shape[0], n)),
        E,
        states=_state_names(robot, form),
        inputs=[f"u{i + 1}" for i in range(n)],
        outputs=_output_names(robot, outputs),
        name=f"{robot.name} linearized ({form} form)".replace(".", ""),
    )


# --------------------------------------------------------------------------- analysis


@dataclass(frozen=True)
class FeedbackVerdict:
    """What one kind of feedback can do on a descriptor model, as the toolbox decides it.

    Attributes
    ----------
    feedback : str
        ``"P"`` (:func:`descriptor.place`, ``rank E`` poles, impulse-free), ``"PD, all n"``
        (:func:`descriptor.place_pd` with ``n`` poles) or ``"PD, rank [E, B]"``
        (:func:`descriptor.place_pd` with ``rank [E, B] < n`` poles, impulse-free).
    n_poles : int
        Number of poles requested in the trial.
    possible : bool
        The toolbox returned a verified design.
    reason : str
        ``"ok"`` or the ``reason`` of the :class:`~descriptor.InfeasiblePlacementError`.
    message : str
        The toolbox's message (or a summary of the design).
    """

    feedback: str
    n_poles: int
    possible: bool
    reason: str
    message: str

    def to_dict(self):
        """Plain data for JSON."""
        return dict(self.__dict__)


@dataclass(frozen=True, eq=False)
class FeedbackAnalysis:
    """Structure, controllability and feedback verdicts of a linearized model.

    Attributes
    ----------
    name : str
    structure : descriptor.PencilStructure
    controllability : descriptor.ControllabilityReport
    observability : descriptor.ObservabilityReport
    verdicts : tuple of FeedbackVerdict
        Proportional and PD feedback, tried with the toolbox's design functions.
    random_pd_min_index : int or None
        Smallest closed-loop index found over random PD gains (``None`` when not tried):
        evidence, not proof, for "no PD gain makes this impulse-free".
    """

    name: str
    structure: object
    controllability: object
    observability: object
    verdicts: tuple
    random_pd_min_index: object

    @property
    def index(self):
        return int(self.structure.index)

    def verdict(self, feedback):
        """The :class:`FeedbackVerdict` of ``feedback`` (``"P"``, ``"PD, all n"``, ...)."""
        for v in self.verdicts:
            if v.feedback == feedback:
                return v
        raise ArgumentError(f"no verdict for {feedback!r}")

    def to_dict(self):
        """Plain data for JSON."""
        st, c, o = self.structure, self.controllability, self.observability
        return {
            "n_states": int(st.shape[0]),
            "index": int(st.index),
            "n_finite": int(st.n_finite),
            "n_impulsive": int(st.n_impulsive),
            "n_nondynamic": int(st.n_nondynamic),
            "infinite_divisors": [int(h) for h in st.infinite_divisors],
            "finite_poles": [[float(w.real), float(w.imag)] for w in st.finite_eigenvalues],
            "rank_E": int(c.rank_E),
            "rank_EB": int(c.rank_EB),
            "r_controllable": bool(c.r_controllable),
            "impulse_controllable": bool(c.impulse_controllable),
            "controllable_at_infinity": bool(c.controllable_at_infinity),
            "c_controllable": bool(c.c_controllable),
            "stabilizable": bool(c.stabilizable),
            "r_observable": bool(o.r_observable),
            "impulse_observable": bool(o.impulse_observable),
            "observable_at_infinity": bool(o.observable_at_infinity),
            "c_observable": bool(o.c_observable),
            "feedback": {v.feedback: v.to_dict() for v in self.verdicts},
            "random_pd_min_index": self.random_pd_min_index,
        }

    def __repr__(self):
        v = ", ".join(f"{x.feedback}: {'yes' if x.possible else x.reason}" for x in self.verdicts)
        return (
            f"FeedbackAnalysis({self.name!r}, index={self.index}, "
            f"rank_E={self.controllability.rank_E}, rank_EB={self.controllability.rank_EB}, "
            f"c_controllable={self.controllability.c_controllable}, {v})"
        )


def _try(feedback, n_poles, fn):
    import descriptor as ds

    try:
        d = fn()
    except ds.InfeasiblePlacementError as exc:
        return FeedbackVerdict(feedback, n_poles, False, exc.reason or "infeasible", str(exc))
    return FeedbackVerdict(
        feedback,
        n_poles,
        True,
        "ok",
        f"{d.n_finite} finite poles assigned, closed-loop index {d.index}, modes={d.modes!r}",
    )


def feedback_analysis(sys, *, name=None, random_trials=0, seed=0, atol=None, rtol=None):
    """What proportional and PD state feedback can do on a descriptor model.

    The verdicts are the toolbox's: :func:`descriptor.place` is asked for ``rank E``
    poles, :func:`descriptor.place_pd` for ``n`` poles and, when ``rank [E, B] < n``, for
    ``rank [E, B]`` poles; each either returns a verified design or raises
    :class:`~descriptor.InfeasiblePlacementError` whose ``reason`` is recorded.  Trial
    poles are ``-1, -2, ...`` (the verdicts do not depend on them for an R-controllable
    system).

    Parameters
    ----------
    sys : DescriptorStateSpace
    name : str, optional
    random_trials : int, optional
        Also compute the closed-loop index for this many random PD gains (standard
        normal entries, seeded) and keep the smallest (``0``: skip).
    seed : int, optional
    atol, rtol : float, optional
        Tolerances of the toolbox's rank decisions.

    Returns
    -------
    FeedbackAnalysis

    Raises
    ------
    ArgumentError
        ``sys`` is not a :class:`~descriptor.DescriptorStateSpace`, or ``random_trials``
        is negative.
    descriptor.DescriptorError
        Whatever the toolbox's analysis raises on the model (bad tolerances, a singular
        pencil where a regular one is required); an infeasible placement is a verdict,
        not an error.

    Notes
    -----
    Proportional feedback ``u = -K x + v`` changes only ``A``; it can make the closed
    loop impulse-free when the system is impulse controllable (``rank [E, A Sinf, B] =
    n``, ``Sinf`` a basis of the kernel of ``E``).  Derivative feedback changes ``E`` to
    ``E + B Kd``: all ``n`` poles can be assigned when ``rank [E, B] = n`` and the system is
    R-controllable (Bunse-Gerstner, Mehrmann and Nichols 1992).

    References
    ----------
    A. Bunse-Gerstner, V. Mehrmann, N. K. Nichols, "Regularization of descriptor systems
    by derivative and proportional state feedback", SIAM J. Matrix Anal. Appl. 13 (1992)
    46-67.
    L. Dai, *Singular Control Systems*, Lecture Notes in Control and Information Sciences
    118, Springer, 1989 (impulse controllability, regularization by feedback).

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.linearization import linearize, feedback_analysis
    >>> robot = paper.robot()
    >>> full = feedback_analysis(linearize(robot, force=10.0, form="full"))
    >>> red = feedback_analysis(linearize(robot, force=10.0, form="reduced"))
    >>> full.index, full.verdict("P").reason, full.verdict("PD, all n").reason
    (3, 'not_impulse_controllable', 'rank_EB_deficient')
    >>> red.index, red.verdict("P").possible, red.verdict("PD, all n").possible
    (1, True, True)
    """
    import descriptor as ds

    if not isinstance(sys, ds.DescriptorStateSpace):
        raise ArgumentError(
            f"feedback_analysis needs a DescriptorStateSpace (see linearize), got "
            f"{type(sys).__name__}"
        )
    if isinstance(random_trials, bool) or not isinstance(random_trials, int | np.integer):
        raise ArgumentError(f"random_trials must be a nonnegative int, got {random_trials!r}")
    if random_trials < 0:
        raise ArgumentError(f"random_trials must be a nonnegative int, got {random_trials!r}")
    kw = {"atol": atol, "rtol": rtol}
    st = ds.structure(sys, **kw)
    ctrb = ds.controllability_report(sys, **kw)
    obsv = ds.observability_report(sys, **kw)
    n = sys.nstates
    trial = np.arange(1.0, n + 1.0)
    verdicts = [
        _try("P", ctrb.rank_E, lambda: ds.place(sys, -trial[: ctrb.rank_E], **kw)),
        _try("PD, all n", n, lambda: ds.place_pd(sys, -trial, **kw)),
    ]
    if ctrb.rank_EB < n:
        verdicts.append(
            _try(
                "PD, rank [E, B]",
                ctrb.rank_EB,
                lambda: ds.place_pd(sys, -trial[: ctrb.rank_EB], **kw),
            )
        )
    min_index = None
    if random_trials:
        rng = np.random.default_rng(seed)
        A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
        m = B.shape[1]
        found = []
        for _ in range(int(random_trials)):
            Kp = rng.standard_normal((m, n))
            Kd = rng.standard_normal((m, n))
            cl = ds.structure(
                ds.dss(A - B @ Kp, np.zeros((n, 1)), np.zeros((1, n)), 0, E + B @ Kd), **kw
            )
            if cl.regular:
                found.append(int(cl.index))
        min_index = min(found) if found else None
    return FeedbackAnalysis(
        name=sys.name if name is None else str(name),
        structure=st,
        controllability=ctrb,
        observability=obsv,
        verdicts=tuple(verdicts),
        random_pd_min_index=min_index,
    )
