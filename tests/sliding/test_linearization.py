"""Linearization of constrained robots, the descriptor analysis, the PD design and its
realizations (sliding.linearization, sliding.pd).

Reference values: finite differences of the nonlinear model evaluated through the robot's
own compiled numerics (an independent path from the symbolic Jacobians); the index of
position-constrained mechanics (3; Brenan, Campbell and Petzold 1996, Sec. 6.2) and of a
semi-explicit system whose algebraic block [D L, -J^T] is nonsingular (1); the rank
arguments of the theory notes (rank [E, B] invariant under PD feedback); Baumgarte's
constraint dynamics psi'' + 2 w psi' + w^2 psi = 0 (a double eigenvalue -w).
"""

import math

import numpy as np
import pytest
import scipy.linalg as sla
import sympy as sp

import descriptor as ds
from sliding import (
    ConstrainedRobot,
    PDController,
    design_pd,
    equilibrium,
    feedback_analysis,
    filtered_loop_poles,
    linearize,
    paper,
    sampled_force_loop_gain,
)
from sliding.exceptions import (
    ArgumentError,
    DimensionError,
    DivergenceError,
    NonFiniteError,
    OffManifoldError,
    SingularPartitionError,
)
from sliding.linearization import _jacobian_functions
from sliding.plant import ClosedLoop, simulate
from sliding.reference import Reference

LAM0 = {"paper": [10.0], "line": [5.0], "point": [3.0, -2.0]}


def fd_jacobian(f, x, h=1e-6):
    x = np.asarray(x, dtype=float)
    f0 = np.asarray(f(x))
    out = np.empty((f0.size, x.size))
    for j in range(x.size):
        step = h * (1.0 + abs(x[j]))
        xp, xm = x.copy(), x.copy()
        xp[j] += step
        xm[j] -= step
        out[:, j] = (np.asarray(f(xp)) - np.asarray(f(xm))).ravel() / (2 * step)
    return out


def residual_full(robot, alpha):
    """F(q, q', q'', lam) = D q'' + B q' + G - J^T lam via the robot's numerics."""

    def F(q, dq, ddq, lam):
        return robot.inertia(q, alpha) @ ddq + robot.bias(q, dq, alpha) - robot.jacobian(q).T @ lam

    return F


@pytest.fixture(scope="module", params=["paper", "line", "point"])
def case(request, paper_robot, line_robot, point_robot):
    robot = {"paper": paper_robot, "line": line_robot, "point": point_robot}[request.param]
    return request.param, robot


# ------------------------------------------------------------------ Jacobians


def test_full_jacobians_match_finite_differences(case, states):
    name, robot = case
    alpha = robot.nominal * 1.1
    fn = _jacobian_functions(robot, "full")
    F = residual_full(robot, alpha)
    rng = np.random.default_rng(1)
    for q, dq in states(robot, 3, seed=2):
        ddq = rng.standard_normal(robot.n)
        lam = rng.standard_normal(robot.m)
        Fq, Fdq, D, J, Hf = fn(q.tolist(), dq.tolist(), ddq.tolist(), lam.tolist(),
                               alpha.tolist(), robot._cl)  # fmt: skip
        fq = fd_jacobian(lambda x, dq=dq, ddq=ddq, lam=lam: F(x, dq, ddq, lam), q)
        fdq = fd_jacobian(lambda x, q=q, ddq=ddq, lam=lam: F(q, x, ddq, lam), dq)
        fh = fd_jacobian(lambda x, lam=lam: robot.jacobian(x).T @ lam, q)
        np.testing.assert_allclose(Fq, fq, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(Fdq, fdq, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(D, robot.inertia(q, alpha), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(Hf, fh, rtol=1e-6, atol=1e-6)


def test_reduced_jacobians_match_finite_differences(case, states):
    """d/dq1 through q = complete(q1) (the implicit sigma of (10)) and d/dq1'."""
    name, robot = case
    alpha = robot.nominal * 0.9
    fn = _jacobian_functions(robot, "reduced")
    i1 = list(robot.independent)
    rng = np.random.default_rng(3)
    k = robot.n - robot.m
    for q, _ in states(robot, 3, seed=4):
        v1 = rng.standard_normal(k)
        a1 = rng.standard_normal(k)
        lam = rng.standard_normal(robot.m)

        def Fr(q_, v1_, a1=a1, lam=lam):
            L = robot.L(q_)
            dq = L @ v1_
            ddq = L @ a1 + robot.L_dot(q_, dq) @ v1_
            return residual_full(robot, alpha)(q_, dq, ddq, lam)

        Fq, Fv, DL, J, L, Hf = fn(q.tolist(), v1.tolist(), a1.tolist(), lam.tolist(),
                                  alpha.tolist(), robot._cl)  # fmt: skip

        def along_manifold(x, q=q, v1=v1, Fr=Fr):
            return Fr(robot.complete(x, guess=q), v1)

        np.testing.assert_allclose(Fq @ L, fd_jacobian(along_manifold, q[i1]),
                                   rtol=1e-6, atol=1e-6)  # fmt: skip
        fv = fd_jacobian(lambda x, q=q, Fr=Fr: Fr(q, x), v1)
        np.testing.assert_allclose(Fv, fv, rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(DL, robot.inertia(q, alpha) @ robot.L(q), rtol=1e-12,
                                   atol=1e-12)  # fmt: skip


def _nonlinear_residual_full(robot, alpha):
    """R(x, x', u) with E x' - A x - B du ~ R for the full form, x = (q, q', lam)."""
    n = robot.n

    def R(x, xd, u):
        q, v, lam = x[:n], x[n : 2 * n], x[2 * n :]
        return np.concatenate(
            (
                xd[:n] - v,
                robot.inertia(q, alpha) @ xd[n : 2 * n] + robot.bias(q, v, alpha)
                - robot.jacobian(q).T @ lam - u,
                -robot.constraint(q),
            )
        )  # fmt: skip

    return R


def _nonlinear_residual_reduced(robot, alpha, q_guess):
    k = robot.n - robot.m

    def R(x, xd, u):
        q = robot.complete(x[:k], guess=q_guess)
        v1, lam = x[k : 2 * k], x[2 * k :]
        L = robot.L(q)
        dq = L @ v1
        ddq = L @ xd[k : 2 * k] + robot.L_dot(q, dq) @ v1
        dyn = robot.inertia(q, alpha) @ ddq + robot.bias(q, dq, alpha) - robot.jacobian(q).T @ lam
        return np.concatenate((xd[:k] - v1, dyn - u))

    return R


@pytest.mark.parametrize("form", ["full", "reduced"])
def test_linearized_matrices_are_the_jacobians_of_the_nonlinear_model(case, form):
    """E = dR/dx', A = -dR/dx, B = -dR/du at the equilibrium, by finite differences."""
    name, robot = case
    alpha = robot.nominal
    eq = equilibrium(robot, force=LAM0[name])
    sys = linearize(robot, force=LAM0[name], form=form)
    n, m = robot.n, robot.m
    if form == "full":
        R = _nonlinear_residual_full(robot, alpha)
        x0 = np.concatenate((eq.q, np.zeros(n), eq.lam))
    else:
        R = _nonlinear_residual_reduced(robot, alpha, eq.q)
        k = n - m
        x0 = np.concatenate((eq.q[list(robot.independent)], np.zeros(k), eq.lam))
    xd0 = np.zeros(x0.size)
    np.testing.assert_allclose(R(x0, xd0, eq.u), 0.0, atol=1e-12)
    E = fd_jacobian(lambda y: R(x0, y, eq.u), xd0)
    A = -fd_jacobian(lambda y: R(y, xd0, eq.u), x0)
    B = -fd_jacobian(lambda y: R(x0, xd0, y), eq.u)
    np.testing.assert_allclose(sys.E, E, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(sys.A, A, rtol=1e-6, atol=2e-6)
    np.testing.assert_allclose(sys.B, B, rtol=1e-9, atol=1e-9)


def test_equilibrium_holds_the_force(case):
    """At rest with u0 the constrained dynamics give q'' = 0 and lambda = lambda0."""
    name, robot = case
    for scale in (1.0, 1.3):
        alpha = robot.nominal * scale
        eq = equilibrium(robot, force=LAM0[name], alpha=alpha)
        ddq, lam = robot.accelerations(eq.q, np.zeros(robot.n), eq.u, alpha)
        np.testing.assert_allclose(ddq, 0.0, atol=1e-10)
        np.testing.assert_allclose(lam, LAM0[name], rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(eq.f, robot.jacobian(eq.q).T @ eq.lam)


def test_index_and_structure_of_both_forms(case):
    """Full form: index 3 (position constraints); reduced: index 1; the same finite poles
    (the motion on the manifold), 2 (n - m) of them."""
    name, robot = case
    full = linearize(robot, force=LAM0[name], form="full")
    red = linearize(robot, force=LAM0[name], form="reduced")
    k = robot.n - robot.m
    assert ds.index(full) == 3
    assert ds.index(red) == 1
    sf, sr = ds.structure(full), ds.structure(red)
    assert sf.n_finite == sr.n_finite == 2 * k
    assert sf.infinite_divisors == (3,) * robot.m
    assert sr.infinite_divisors == (1,) * robot.m
    wf = np.sort_complex(sf.finite_eigenvalues)
    wr = np.sort_complex(sr.finite_eigenvalues)
    np.testing.assert_allclose(wf, wr, rtol=1e-8, atol=1e-8)


def test_outputs_and_names(paper_robot):
    sys = linearize(paper_robot, force=10.0, form="reduced",
                    outputs=("force", "q", "dq", "joint_force"))  # fmt: skip
    assert sys.output_labels == ["lambda1", "q1", "q2", "q1_dot", "q2_dot", "f1", "f2"]
    assert sys.input_labels == ["u1", "u2"]
    assert sys.state_labels == ["q1", "q1_dot", "lambda1"]
    full = linearize(paper_robot, force=10.0)
    assert full.state_labels == ["q1", "q2", "q1_dot", "q2_dot", "lambda1"]
    assert full.output_labels == ["q1", "q2", "lambda1"]
    # the joint-force rows: df = J0^T dlambda + d(J^T lambda0)/dq dq (finite differences)
    q0 = paper_robot.operating_point
    full_f = linearize(paper_robot, force=10.0, outputs=("joint_force",))
    Hq = fd_jacobian(lambda x: paper_robot.jacobian(x).T @ [10.0], q0)
    np.testing.assert_allclose(full_f.C[:, :2], Hq, atol=1e-6)
    np.testing.assert_allclose(full_f.C[:, 4], paper_robot.jacobian(q0)[0], atol=1e-12)


# ------------------------------------------------------------------ bad input


def _saddle_robot():
    """A point mass on the union of the axes, psi = x y: J = [y, x] vanishes at 0."""
    x, y, dx, dy, mass = sp.symbols("x y dx dy mass")
    return ConstrainedRobot(
        [x, y], [mass], velocities=[dx, dy], kinetic_energy=mass * (dx**2 + dy**2) / 2,
        constraint=[x * y], nominal=[1.0], independent=[0],
    )  # fmt: skip


def test_bad_inputs(paper_robot):
    q0 = paper_robot.operating_point
    with pytest.raises(OffManifoldError):
        linearize(paper_robot, q0 + [0.0, 0.1], 10.0)
    with pytest.raises(ArgumentError, match="force"):
        linearize(paper_robot, q0)
    with pytest.raises(DimensionError):
        linearize(paper_robot, q0, [1.0, 2.0])
    with pytest.raises(NonFiniteError):
        linearize(paper_robot, q0, float("nan"))
    with pytest.raises(ArgumentError, match="form"):
        linearize(paper_robot, q0, 10.0, form="index1")
    with pytest.raises(ArgumentError, match="unknown outputs"):
        linearize(paper_robot, q0, 10.0, outputs=("q", "tau"))
    with pytest.raises(ArgumentError, match="torque limit"):
        linearize(paper_robot, q0, 10.0, torque_limit=5.0)
    # below the limit it passes
    linearize(paper_robot, q0, 10.0, torque_limit=100.0)


def test_singular_contact_cannot_hold_a_force():
    robot = _saddle_robot()
    sys = linearize(robot, [1.0, 0.0], 2.0, form="full")  # J = [0, 1]: fine
    assert ds.index(sys) == 3
    with pytest.raises(SingularPartitionError, match="rank 0"):
        linearize(robot, [0.0, 0.0], 2.0)
    with pytest.raises(SingularPartitionError):
        equilibrium(robot, [0.0, 0.0], 2.0)


# ------------------------------------------------------------------ analysis


def test_feedback_verdicts_of_the_two_forms(paper_robot):
    """Full form: B has zero rows in the constraint equation, so rank [E, B] = rank E < n
    and no P or PD gain gives index <= 1; reduced form: C-controllable."""
    full = feedback_analysis(linearize(paper_robot, force=10.0, form="full"), random_trials=5)
    red = feedback_analysis(linearize(paper_robot, force=10.0, form="reduced"))
    n = 5
    assert full.controllability.rank_EB == full.controllability.rank_E == n - 1
    assert not full.controllability.impulse_controllable
    assert full.controllability.r_controllable
    assert full.verdict("P").reason == "not_impulse_controllable"
    assert full.verdict("PD, all n").reason == "rank_EB_deficient"
    assert full.verdict("PD, rank [E, B]").reason == "not_impulse_controllable"
    assert full.random_pd_min_index is not None and full.random_pd_min_index >= 2
    assert red.controllability.c_controllable
    assert red.verdict("P").possible and red.verdict("PD, all n").possible
    d = full.to_dict()
    assert d["index"] == 3 and d["feedback"]["P"]["possible"] is False
    with pytest.raises(ArgumentError):
        red.verdict("PID")


# ------------------------------------------------------------------ PD design


@pytest.fixture(scope="module")
def pd_design(paper_robot):
    q0 = paper_robot.complete([math.radians(15.0)])
    return design_pd(paper_robot, q0=q0, force=10.0, motion_poles=[-30.0, -60.0],
                     force_poles=[-50.0])  # fmt: skip


def _tolerance(design):
    """Pole tolerance from the conditioning of the placement."""
    return 1e3 * np.finfo(float).eps * max(1.0, design.design.max_condition) * 60.0


def test_design_places_the_poles_on_the_linear_model(pd_design):
    sys = pd_design.system
    A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
    w = np.sort(sla.eigvals(A - B @ pd_design.Kp, E + B @ pd_design.Kd).real)
    np.testing.assert_allclose(w, [-60.0, -50.0, -30.0], atol=_tolerance(pd_design))
    # the toolbox's verified closed loop has the same finite poles, and E + B Kd is regular
    cl = pd_design.design.closed_loop
    assert ds.index(cl) == 0
    np.testing.assert_allclose(np.sort(cl.poles().real), [-60.0, -50.0, -30.0],
                               atol=_tolerance(pd_design))  # fmt: skip
    # the force-rate gain: derivative action only on lambda' along J^T
    assert np.all(pd_design.Kd[:, :2] == 0)
    assert np.real(pd_design.force_poles[0]) == pytest.approx(-50.0, abs=1e-6)


@pytest.mark.parametrize("force_pole", [-10.0, -50.0, -100.0])
def test_force_pole_lands_on_the_force_mode(paper_robot, force_pole):
    """The force-rate design keeps the requested force pole on the contact-force mode for
    any pole order (a new-user review found -10 assigned to a motion mode): Kp has no
    multiplier column, so e_lambda stays the eigenvector at p_f (constructed exactly:
    (p_f (E + B Kd) - A) e_lambda = 0 by the choice of Kd)."""
    pd = design_pd(paper_robot, force=10.0, motion_poles=[-30, -60], force_poles=[force_pole])
    k = pd.k
    np.testing.assert_array_equal(pd.Kp[:, 2 * k :], 0.0)
    np.testing.assert_allclose(pd.force_poles, [force_pole], atol=_tolerance(pd))
    np.testing.assert_allclose(np.sort(pd.motion_poles.real), [-60.0, -30.0],
                               atol=_tolerance(pd))  # fmt: skip
    sys = pd.system
    A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
    e = np.zeros(A.shape[0])
    e[2 * k] = 1.0
    r = (force_pole * (E + B @ pd.Kd) - (A - B @ pd.Kp)) @ e
    assert np.linalg.norm(r) <= 1e-12 * (np.linalg.norm(A) + abs(force_pole) * np.linalg.norm(E))


def test_complex_motion_pair_is_not_split(paper_robot):
    """A conjugate pair of motion poles stays together: the contact force is real, so the
    force mode is the real pole (found by a new-user review: the pair's equal shares once
    split it)."""
    pd = design_pd(paper_robot, force=10.0, motion_poles=[-30 + 5j, -30 - 5j],
                   force_poles=[-50.0])  # fmt: skip
    np.testing.assert_allclose(pd.force_poles, [-50.0], atol=_tolerance(pd))
    pair = sorted(pd.motion_poles, key=lambda p: p.imag)  # equal real parts: sort by imag
    np.testing.assert_allclose(pair, [-30 - 5j, -30 + 5j], atol=_tolerance(pd))


def test_pd_feedback_moves_no_uncontrollable_rank(pd_design):
    """rank [E + B Kd, B] = rank [E, B] (theory notes: [E + BKd, B] = [E, B] [[I, 0], [Kd, I]])."""
    sys = pd_design.system
    E, B = np.asarray(sys.E), np.asarray(sys.B)
    r0 = np.linalg.matrix_rank(np.hstack([E, B]))
    r1 = np.linalg.matrix_rank(np.hstack([E + B @ pd_design.Kd, B]))
    assert r0 == r1 == 3


def test_design_refuses_what_the_form_cannot_take(paper_robot):
    with pytest.raises(ds.InfeasiblePlacementError) as info:
        design_pd(paper_robot, force=10.0, motion_poles=[-30, -60], force_poles=[-50],
                  form="full")  # fmt: skip
    # rank [E, B] = 4 < 5 and rank [E, B, A S_EB] < 5: the toolbox refuses any request
    assert info.value.reason in ("rank_EB_deficient", "not_impulse_controllable")
    with pytest.raises(ArgumentError, match="motion poles"):
        design_pd(paper_robot, force=10.0, motion_poles=[-30], force_poles=[-50])
    with pytest.raises(ArgumentError, match="force poles"):
        design_pd(paper_robot, force=10.0, motion_poles=[-30, -60], force_poles=[-50, -51])
    with pytest.raises(ArgumentError, match="real negative"):
        design_pd(paper_robot, force=10.0, motion_poles=[-30, -60], force_poles=[5.0])
    with pytest.raises(ArgumentError, match="derivative"):
        design_pd(paper_robot, force=10.0, motion_poles=[-30, -60], force_poles=[-50],
                  derivative="magic")  # fmt: skip


@pytest.fixture(scope="module")
def pd_toolbox(paper_robot):
    q0 = paper_robot.complete([math.radians(15.0)])
    return design_pd(paper_robot, q0=q0, force=10.0, motion_poles=[-30.0, -60.0],
                     force_poles=[-50.0], derivative="toolbox")  # fmt: skip


def test_toolbox_default_gain_also_places_the_poles(pd_toolbox):
    d = pd_toolbox
    w = np.sort(d.closed_loop_poles(d.system).real)
    np.testing.assert_allclose(w, [-60.0, -50.0, -30.0], atol=_tolerance(d))
    assert d.to_dict()["singularity_distance"] == d.design.singularity_distance > 0


def test_force_rate_gain_alone_puts_the_force_mode_at_its_pole(pd_design):
    """eig(A, E + B Kd) with Kp = 0: the force pole and the open-loop motion poles (the
    J^T channel moves lambda by a model-independent amount, not the motion)."""
    sys = pd_design.system
    A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
    w = sla.eigvals(A, E + B @ pd_design.Kd)
    motion = np.sort(ds.structure(sys).finite_eigenvalues.real)
    np.testing.assert_allclose(np.sort(w.real), np.sort([-50.0, *motion]), rtol=1e-10)


@pytest.mark.parametrize("derivative", ["force_rate", "toolbox"])
def test_linear_loop_tolerates_uniform_parameter_scalings(paper_robot, pd_design, pd_toolbox,
                                                          derivative):  # fmt: skip
    """The place_pd notes: the default derivative gain on this arm keeps the inertia and
    stays stable for parameter scalings 0.5 to 2 (as the force-rate gain does)."""
    d = pd_design if derivative == "force_rate" else pd_toolbox
    q0, lam0 = d.equilibrium.q, d.equilibrium.lam
    for s in (0.5, 0.9, 0.99, 1.01, 1.1, 2.0):
        true = linearize(paper_robot, q0, lam0, form="reduced", alpha=s * paper_robot.nominal)
        assert np.max(d.closed_loop_poles(true).real) < 0, s
    k = d.k
    E, B = np.asarray(d.system.E), np.asarray(d.system.B)
    kept = np.linalg.norm((E + B @ d.Kd)[k:, k : 2 * k]) / np.linalg.norm(E[k:, k : 2 * k])
    assert 0.5 < kept < 2.0  # no cancellation of the inertia by acceleration feedback


@pytest.mark.parametrize("derivative", ["force_rate", "toolbox"])
def test_sampled_force_loop_diverges_exactly_when_its_gain_exceeds_one(
    paper_robot, pd_design, pd_toolbox, derivative
):
    """The 1 kHz realization with the last measured force is the iteration
    lambda_k = G lambda_(k-1) + ...: it diverges iff rho(G) > 1, whatever the design; as
    tau -> inf rho(G) tends to rho(Lambda_u Kp_lambda) (Lambda_u from D and J directly)."""
    d = pd_design if derivative == "force_rate" else pd_toolbox
    robot = paper_robot
    q0 = d.equilibrium.q
    D, J = robot.inertia(q0), robot.jacobian(q0)
    DiJt = np.linalg.solve(D, J.T)
    Lu = -np.linalg.solve(J @ DiJt, DiJt.T)
    static = np.max(np.abs(np.linalg.eigvals(Lu @ d.Kp[:, 2 * d.k :])))
    # rho(Lu (Kp_l + Kd_l / tau)) differs from rho(Lu Kp_l) by at most ||Lu Kd_l|| / tau
    slack = np.linalg.norm(Lu @ d.Kd[:, 2 * d.k :], 2) / 1e6
    assert sampled_force_loop_gain(d, 1e6) == pytest.approx(static, rel=1e-4, abs=slack + 1e-12)
    tau = 0.04
    gain = sampled_force_loop_gain(d, tau)
    assert abs(gain - 1.0) > 0.2  # away from the boundary, so the test can decide
    q_start = robot.complete(q0[robot._i1] + 1e-3, guess=q0)
    ctrl = PDController(d, robot, _set_point(robot, q0), derivatives="filter", filter_tau=tau)
    try:
        res = simulate(robot, ctrl, t_final=0.2, q0=q_start, lam0_measured=[10.0])
        diverged = not np.all(np.abs(res.force_error) < 1.0)
    except DivergenceError:
        diverged = True
    assert diverged == (gain > 1.0)
    # the exact loop (ideal sensors, continuous time) of either design is stable
    exact = PDController(d, robot, _set_point(robot, q0), derivatives="exact",
                         plant_alpha=robot.nominal)  # fmt: skip
    res = simulate(robot, exact, t_final=0.2, q0=q_start, sample_time=None)
    assert abs(res.motion_error[-1, 0]) < 1e-4 and np.max(np.abs(res.force_error)) < 1.0


# ------------------------------------------------------------------ realizations


def _set_point(robot, q):
    q1 = float(q[robot._i1][0])
    return Reference(robot, lambda t: ([q1], [0.0], [0.0]), lam=10.0, guess=q)


def test_exact_loop_closed_loop_has_the_placed_poles(paper_robot, pd_design):
    """Jacobian of the nonlinear closed loop (exact derivative loop) at the equilibrium:
    the placed poles plus the Baumgarte constraint modes (double -w, w = 20)."""
    robot = paper_robot
    q0 = pd_design.equilibrium.q
    ctrl = PDController(pd_design, robot, _set_point(robot, q0), derivatives="exact",
                        plant_alpha=robot.nominal, baumgarte=20.0)  # fmt: skip
    loop = ClosedLoop(robot, ctrl, baumgarte=20.0)
    y0 = loop.initial_state(q0, np.zeros(2))
    np.testing.assert_allclose(loop(0.0, y0), 0.0, atol=1e-9)
    Jac = fd_jacobian(lambda y: loop(0.0, y), y0, h=1e-7)
    w = np.linalg.eigvals(Jac)
    for p in (-30.0, -50.0, -60.0):
        assert np.min(np.abs(w - p)) < 1e-4 * abs(p)
    rest = sorted(w, key=lambda z: min(abs(z - p) for p in (-30.0, -50.0, -60.0)))[3:]
    np.testing.assert_allclose(np.real(rest), -20.0, rtol=1e-2)


def test_nonlinear_loop_behaves_like_the_linear_one_near_the_equilibrium(paper_robot, pd_design):
    robot = paper_robot
    q0 = pd_design.equilibrium.q
    sys = pd_design.system
    A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
    M = np.linalg.solve(E + B @ pd_design.Kd, A - B @ pd_design.Kp)
    dq1, dlam = 1e-4, 1e-3
    q_start = robot.complete(q0[robot._i1] + dq1, guess=q0)
    ctrl = PDController(pd_design, robot, _set_point(robot, q0), derivatives="exact",
                        plant_alpha=robot.nominal, lam0=[10.0 + dlam])  # fmt: skip
    res = simulate(robot, ctrl, t_final=0.2, q0=q_start, sample_time=None, rtol=1e-10,
                   atol=1e-12)  # fmt: skip
    x0 = np.array([dq1, 0.0, dlam])
    lin = np.array([sla.expm(M * t) @ x0 for t in res.t])
    np.testing.assert_allclose(res.q[:, 0] - q0[0], lin[:, 0], atol=2e-2 * dq1)
    np.testing.assert_allclose(res.lam[:, 0] - 10.0, lin[:, 2], atol=2e-2 * dlam + 1e-6)
    # the plant's multiplier is the controller's state (the exact loop is consistent)
    assert res.info["mode"] == "continuous"


def test_filter_realization_and_its_loop_gain(paper_robot, pd_design):
    """Stable when the sampled force-loop gain is < 1, divergent when it is > 1."""
    robot = paper_robot
    q0 = pd_design.equilibrium.q
    ref = _set_point(robot, q0)
    pf = 50.0
    g_fast = sampled_force_loop_gain(pd_design, 0.5 / pf)
    g_slow = sampled_force_loop_gain(pd_design, 2.0 / pf)
    assert g_fast > 1.5 and g_slow < 0.6
    assert sampled_force_loop_gain(pd_design, 0.04, robot=robot) == pytest.approx(
        sampled_force_loop_gain(pd_design, 0.04), rel=1e-10
    )
    q_start = robot.complete(q0[robot._i1] + 1e-3, guess=q0)
    ok = PDController(pd_design, robot, ref, derivatives="filter", filter_tau=2.0 / pf)
    res = simulate(robot, ok, t_final=0.3, q0=q_start, lam0_measured=[10.0])
    assert np.max(np.abs(res.force_error)) < 1.0
    assert abs(res.motion_error[-1, 0]) < 1e-4
    bad = PDController(pd_design, robot, ref, derivatives="filter", filter_tau=0.5 / pf)
    diverged = False
    try:
        res = simulate(robot, bad, t_final=0.3, q0=q_start, lam0_measured=[10.0])
        diverged = not np.all(np.abs(res.force_error) < 1.0)
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):
        diverged = True
    assert diverged


def test_filtered_loop_poles_tend_to_the_design(pd_design):
    w = filtered_loop_poles(pd_design, 1e-7)
    np.testing.assert_allclose(np.sort(w.real), [-60.0, -50.0, -30.0], rtol=1e-4)
    # the force pole slows down to about -1 / (tau + 1 / |p_f|)
    tau = 0.04
    w = filtered_loop_poles(pd_design, tau)
    assert np.min(np.abs(w - (-1.0 / (tau + 1 / 50.0)))) < 0.02 * 1 / (tau + 1 / 50.0)
    with pytest.raises(ArgumentError):
        filtered_loop_poles(pd_design, 0.0)


def test_controller_bad_inputs(paper_robot, pd_design, line_robot):
    ref = paper.reference(paper_robot)
    with pytest.raises(ArgumentError, match="plant_alpha"):
        PDController(pd_design, paper_robot, ref, derivatives="exact")
    with pytest.raises(ArgumentError, match="derivatives"):
        PDController(pd_design, paper_robot, ref, derivatives="oracle")
    with pytest.raises(ArgumentError, match="filter_tau"):
        PDController(pd_design, paper_robot, ref, derivatives="filter", filter_tau=-1.0)
    with pytest.raises(DimensionError):
        PDController(pd_design, line_robot, ref, derivatives="filter")
