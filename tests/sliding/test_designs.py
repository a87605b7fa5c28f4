"""The comparison designs of issue 16: PD + integral force, LQR/LQG, computed torque + force
PI, the protocol helpers and the closed-loop poles (bandwidths) of each design.

Reference values: requested poles (the designs' own specification, checked by pencil
residuals), the closed-form error dynamics of computed torque (McClamroch and Wang 1988:
``e'' + Kv e' + Kp e = 0`` solved exactly), the separation principle (LQG), and the
figures of issue 16 for the sliding-mode law inside its boundary layer (-39 and -1644 1/s),
checked against the full-space linearization of :func:`sliding.paper.slow_mode`.
"""

import math

import numpy as np
import pytest
import scipy.linalg as sla

from sliding import (
    ComputedTorqueForcePI,
    EstimatedVelocity,
    LQGController,
    LQRController,
    PDController,
    PDIntegralController,
    Reference,
    design_lqg,
    design_lqr,
    design_pd,
    design_pd_integral,
    dominant_poles,
    linearized_closed_loop,
    motion_gains_from_poles,
    paper,
    simulate,
    tier_alpha,
)
from sliding.exceptions import ArgumentError

Q1_SET = math.radians(15.0)


def assert_same_poles(actual, desired, rtol):
    """The same multiset of poles to ``rtol`` (matched by distance: ``np.sort_complex`` of a
    conjugate pair orders it by the last bits of the two real parts)."""
    from scipy.optimize import linear_sum_assignment

    a, d = np.asarray(actual, dtype=complex), np.asarray(desired, dtype=complex)
    assert a.shape == d.shape, (a, d)
    cost = np.abs(a[:, None] - d[None, :])
    r, c = linear_sum_assignment(cost)
    assert np.all(cost[r, c] <= rtol * np.abs(d[c])), (a, d)


@pytest.fixture(scope="module")
def robot():
    return paper.robot()


@pytest.fixture(scope="module")
def q_set(robot):
    return robot.complete([Q1_SET])


@pytest.fixture(scope="module")
def set_point(robot, q_set):
    return Reference(robot, lambda t: ([Q1_SET], [0.0], [0.0]), lam=paper.LAMBDA_D, guess=q_set)


class _Disturbed:
    """The controller's torque plus a constant input disturbance (an experiment)."""

    def __init__(self, ctrl, d):
        self.ctrl, self.d = ctrl, np.asarray(d, dtype=float)
        self.n_states, self.feedthrough = ctrl.n_states, ctrl.feedthrough
        self.reference, self.robot = ctrl.reference, ctrl.robot

    def initial_state(self, *a):
        return self.ctrl.initial_state(*a)

    def update(self, t, q, dq, lam, z, ddq=None):
        u, dz, diag = self.ctrl.update(t, q, dq, lam, z, ddq)
        return u + self.d, dz, diag

    def output(self, *a):
        return self.update(*a)[0]

    def state_derivative(self, *a):
        return self.update(*a)[1]


def _pencil_residual(A, E, p):
    """``sigma_min(A - p E) / (||A|| + |p| ||E||)``: zero when ``p`` is a pole."""
    s = sla.svdvals(A - p * E)[-1]
    return s / (np.linalg.norm(A, 2) + abs(p) * np.linalg.norm(E, 2))


# ------------------------------------------------------------------ PD + integral force


def test_pd_integral_poles_are_the_requested_ones(robot, q_set):
    requested = {"motion_poles": [-30.0, -60.0], "force_poles": [-50.0], "integral_poles": [-10.0]}
    d = design_pd_integral(robot, q0=q_set, force=paper.LAMBDA_D, **requested)
    sys = d.system
    A, B, E = (np.asarray(M) for M in (sys.A, sys.B, sys.E))
    Acl, Ecl = A - B @ d.Kp, E + B @ d.Kd
    for p in [-30.0, -60.0, -50.0, -10.0]:
        assert _pencil_residual(Acl, Ecl, p) < 1e-12
    assert np.linalg.matrix_rank(Ecl) == Ecl.shape[0]  # all four poles finite
    np.testing.assert_allclose(
        np.sort(d.closed_loop_poles().real), [-60, -50, -30, -10], rtol=1e-10
    )


def test_pd_integral_complex_force_pair(robot, q_set):
    d = design_pd_integral(
        robot, q0=q_set, force=10.0, motion_poles=[-30, -60], force_poles=[-40 + 20j],
        integral_poles=[-40 - 20j],
    )  # fmt: skip
    got = np.sort_complex(d.closed_loop_poles())
    want = np.sort_complex(np.array([-30, -60, -40 + 20j, -40 - 20j]))
    np.testing.assert_allclose(got, want, rtol=1e-9)


def test_pd_integral_rejects_unstable_pair(robot):
    with pytest.raises(ArgumentError):
        design_pd_integral(robot, force=10.0, motion_poles=[-30, -60], force_poles=[-50],
                           integral_poles=[5.0])  # fmt: skip


def test_pd_integral_regulates_force_at_dc_pd_does_not(robot, q_set, set_point):
    """A constant torque disturbance at rest: the integral design removes the force error,
    the PD (no force feedback at DC) keeps the open-loop sensitivity's."""
    d = design_pd_integral(robot, q0=q_set, force=10.0, motion_poles=[-30, -60],
                           force_poles=[-50], integral_poles=[-10])  # fmt: skip
    pd = design_pd(robot, q0=q_set, force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    dist = [1.0, 1.0]
    kw = dict(t_final=3.0, alpha=paper.ALPHA_TRUE, q0=q_set, lam0_measured=[10.0])
    r_int = simulate(robot, _Disturbed(PDIntegralController(d, robot, set_point), dist), **kw)
    r_pd = simulate(
        robot, _Disturbed(PDController(pd, robot, set_point, derivatives="filter"), dist), **kw
    )
    # the PD's static force error: the open-loop sensitivity Lambda_u d (J^T d moves lambda
    # by -(J D^-1 J^T)^-1 J D^-1 d); nonzero for this d
    D, J = robot.inertia(q_set), robot.jacobian(q_set)
    DiJt = np.linalg.solve(D, J.T)
    Lu = -np.linalg.solve(J @ DiJt, DiJt.T)
    # the motion loop also settles at a small offset; the force error is of the order of
    # |Lambda_u d| and certainly not zero
    assert abs(r_pd.force_error[-1, 0]) > 0.1 * abs(Lu @ dist).max()
    assert abs(r_pd.force_error[-1, 0]) > 0.1
    assert abs(r_int.force_error[-1, 0]) < 1e-6


def test_pd_integral_tracks_the_paper_reference(robot, q_set):
    d = design_pd_integral(robot, q0=q_set, force=10.0, motion_poles=[-30, -60],
                           force_poles=[-50], integral_poles=[-10])  # fmt: skip
    ctrl = PDIntegralController(d, robot, paper.reference(robot))
    res = simulate(robot, ctrl, t_final=5.0, alpha=paper.ALPHA_TRUE, q0=paper.Q0,
                   lam0_measured=ctrl.lam0_measured)  # fmt: skip
    # measured: 8.1e-6 rad (nominal plant, exact feedforward; the sampling is the error)
    assert res.metrics.max_tracking_error[0] < 5e-5
    assert res.metrics.final_force_error[0] < 1e-6


def test_pd_integral_filtered_poles_match_the_nonlinear_linearization(robot, q_set, set_point):
    d = design_pd_integral(robot, q0=q_set, force=10.0, motion_poles=[-30, -60],
                           force_poles=[-50], integral_poles=[-10])  # fmt: skip
    lin = linearized_closed_loop(robot, PDIntegralController(d, robot, set_point), t=1.0)
    np.testing.assert_allclose(
        np.sort_complex(lin.poles), np.sort_complex(d.closed_loop_poles(0.04)), rtol=1e-5
    )


# ------------------------------------------------------------------ LQR / LQG


def test_lqr_closed_loop_poles_are_the_lqr_poles(robot, q_set):
    d = design_lqr(robot, q0=q_set, force=10.0)
    sys = d.system
    A, B, E = (np.asarray(M) for M in (sys.A, sys.B, sys.E))
    for p in d.poles:
        assert _pencil_residual(A - B @ d.K, E, p) < 1e-12
    assert_same_poles(d.closed_loop_poles(), d.poles, rtol=1e-10)
    assert np.all(d.K[:, 2:] == 0)  # index 1: no force column (descriptor.lqr's K on ker E)


def test_lqr_tracks_the_paper_reference(robot, q_set):
    d = design_lqr(robot, q0=q_set, force=10.0)
    ctrl = LQRController(d, robot, paper.reference(robot))
    res = simulate(robot, ctrl, t_final=5.0, alpha=paper.ALPHA_TRUE, q0=paper.Q0,
                   lam0_measured=ctrl.lam0_measured)  # fmt: skip
    # measured: 1.15e-5 rad on the nominal plant
    assert res.metrics.max_tracking_error[0] < 5e-5
    assert res.metrics.final_force_error[0] < 1e-6


def test_lqr_without_model_needs_one(robot):
    with pytest.raises(ArgumentError):
        design_lqr(robot, force=10.0, alpha=[0.0, 0.0, 0.0])


def test_lqg_separation_and_estimator_gain(robot, q_set):
    g = design_lqg(robot, q0=q_set, force=10.0)
    np.testing.assert_allclose(g.L, g.Phi @ g.M, atol=1e-12 * np.abs(g.L).max())
    ev = np.linalg.eigvals(g.closed_loop_matrix())
    ev = ev[np.abs(ev) > 1e-9]  # the stored torque's n zeros
    np.testing.assert_allclose(
        np.sort_complex(ev), np.sort_complex(g.closed_loop_poles(continuous=False)), rtol=1e-8
    )
    # the discrete regulator is close to the continuous LQR with the same weights
    lqr = design_lqr(robot, q0=q_set, force=10.0)
    assert_same_poles(g.closed_loop_poles()[:2], lqr.poles, rtol=1e-3)


def test_lqg_tracks_the_paper_reference(robot, q_set):
    g = design_lqg(robot, q0=q_set, force=10.0, sample_time=1e-3)
    ctrl = LQGController(g, robot, paper.reference(robot))
    res = simulate(robot, ctrl, t_final=5.0, alpha=paper.ALPHA_TRUE, q0=paper.Q0,
                   sample_time=g.sample_time, lam0_measured=ctrl.lam0_measured)  # fmt: skip
    # measured: 1.9e-5 rad (no velocity sensor)
    assert res.metrics.max_tracking_error[0] < 1e-4
    assert res.metrics.final_force_error[0] < 1e-6


# ------------------------------------------------------------------ computed torque + PI


def test_motion_gains_from_poles():
    Kp, Kv = motion_gains_from_poles([-2 + 1j, -2 - 1j], 1)
    assert Kp[0, 0] == pytest.approx(5.0) and Kv[0, 0] == pytest.approx(4.0)
    with pytest.raises(ArgumentError):
        motion_gains_from_poles([-1, 2], 1)


def test_computed_torque_exact_model_has_the_designed_error_dynamics(robot, q_set, set_point):
    """From rest 0.05 rad off the set point: with the exact model the motion error is the
    solution of e'' + Kv e' + Kp e = 0 (poles -10, -20), and the force error decays."""
    q0 = robot.complete([Q1_SET + 0.05], guess=q_set)
    ctrl = ComputedTorqueForcePI(robot, set_point, motion_poles=[-10, -20], force_pole=-50,
                                 alpha_hat=paper.ALPHA_TRUE)  # fmt: skip
    res = simulate(robot, ctrl, t_final=1.0, alpha=paper.ALPHA_TRUE, q0=q0, sample_time=None,
                   output_step=1e-3, rtol=1e-10, atol=1e-12, lam0_measured=[10.0])  # fmt: skip
    t, e = res.t, res.motion_error[:, 0]
    e0 = 0.05
    exact = e0 * (2.0 * np.exp(-10 * t) - np.exp(-20 * t))  # e(0) = e0, e'(0) = 0
    assert np.max(np.abs(e - exact)) < 1e-5 * e0
    # the measured decay rate of the slow mode: d ln|e| / dt late in the run
    sel = (t > 0.4) & (t < 0.8)
    rate = np.polyfit(t[sel], np.log(np.abs(e[sel])), 1)[0]
    assert rate == pytest.approx(-10.0, rel=2e-3)
    assert abs(res.force_error[-1, 0]) < 1e-8


def test_computed_torque_parameter_error_bounded(robot):
    ctrl = ComputedTorqueForcePI(robot, paper.reference(robot), alpha_hat=[0.5, 0.25, 0.25])
    res = simulate(robot, ctrl, t_final=5.0, alpha=paper.ALPHA_TRUE, q0=paper.Q0,
                   lam0_measured=ctrl.lam0_measured)  # fmt: skip
    # measured: 2.3e-3 rad with the centre of the bound box as model
    assert res.metrics.max_tracking_error[0] < 1e-2
    assert res.metrics.final_force_error[0] < 1e-3  # integral action at rest


def test_computed_torque_refuses_no_model(robot):
    with pytest.raises(ArgumentError):
        ComputedTorqueForcePI(robot, paper.reference(robot), alpha_hat=[0, 0, 0])


def test_computed_torque_sampled_force_loop_poles(robot, set_point):
    """The sampled force PI: the poles of z^2 - (1 - kp) z + (ki Ts - kp) against the
    simulated force error at rest (exact model), which obeys the same recursion."""
    ctrl = ComputedTorqueForcePI(robot, set_point, alpha_hat=paper.ALPHA_TRUE, kp_f=0.5)
    q_set = set_point(0.0).q
    res = simulate(robot, ctrl, t_final=0.2, alpha=paper.ALPHA_TRUE, q0=q_set,
                   lam0_measured=[0.0])  # fmt: skip
    z = np.exp(ctrl.closed_loop_poles(1e-3)[-2:] * 1e-3)
    slow = float(np.max(z.real))
    ef = res.force_error[:, 0]
    ratio = ef[101] / ef[100]
    assert ratio == pytest.approx(slow, rel=1e-6)


# ------------------------------------------------------------------ bandwidths, protocol


def test_smc_boundary_layer_poles_issue_16(robot):
    """Issue 16: inside the boundary layer the SMC's poles are about -39 and -1644 1/s.
    Checked on the manifold (this module) against the full-space linearization of
    paper.slow_mode (other coordinates, with the Baumgarte pair at -20)."""
    ctrl = paper.controller(robot)
    lin = linearized_closed_loop(robot, ctrl, t=4.0, alpha=paper.ALPHA_TRUE)
    assert lin.residual < 1e-10
    p = np.sort(lin.poles.real)
    assert p[0] == pytest.approx(-1644.0, abs=1.0)
    assert p[1] == pytest.approx(-39.4, abs=0.1)
    full = paper.slow_mode().eigenvalues
    full = full[np.abs(full + 20.0) > 1e-2]  # drop the Baumgarte pair
    for v in p[:2]:
        assert np.min(np.abs(full - v)) < 1e-3 * abs(v)
    assert 1.6 < 1e-3 * abs(p[0]) < 1.7  # Ts |p| at 1 kHz
    # the slow mode: issue 16's converged value -0.0831 1/s (the forward-difference value
    # -0.0787 is an artefact); the step is converged: another step agrees to 1e-5
    assert p[2] == pytest.approx(-0.0831, abs=2e-4)
    other = np.sort(linearized_closed_loop(robot, ctrl, t=4.0, alpha=paper.ALPHA_TRUE,
                                           step=3e-7).poles.real)  # fmt: skip
    np.testing.assert_allclose(other, p, rtol=1e-5)


def test_pd_poles_from_the_nonlinear_linearization(robot, q_set, set_point):
    pd = design_pd(robot, q0=q_set, force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    ctrl = PDController(pd, robot, set_point, derivatives="filter")
    lin = linearized_closed_loop(robot, ctrl, t=1.0)
    from sliding import filtered_loop_poles

    np.testing.assert_allclose(
        np.sort_complex(lin.poles), np.sort_complex(filtered_loop_poles(pd, 0.04)), rtol=1e-5
    )


def test_dominant_poles():
    assert dominant_poles([-1644, -39, -0.08], 2).real.tolist() == [-0.08, -39.0]
    with pytest.raises(ArgumentError):
        dominant_poles([-1.0], 0)


def test_tier_alpha():
    assert tier_alpha("bounds_only", alpha_bound=[1.0, 0.5]).tolist() == [0.5, 0.25]
    with pytest.raises(ArgumentError):
        tier_alpha("oracle", alpha_bound=[1.0])
    with pytest.raises(ArgumentError):
        tier_alpha("nominal_model", alpha_bound=[1.0])


def test_estimated_velocity_same_filter_for_all(robot, q_set):
    """With a fast filter the wrapped design behaves like the one with measured velocity."""
    d = design_lqr(robot, q0=q_set, force=10.0)
    ref = paper.reference(robot)
    kw = dict(t_final=1.0, alpha=paper.ALPHA_TRUE, q0=paper.Q0, lam0_measured=[10.0])
    plain = simulate(robot, LQRController(d, robot, ref), **kw)
    filt = simulate(robot, EstimatedVelocity(LQRController(d, robot, ref), tau=0.002), **kw)
    assert filt.metrics.max_tracking_error[0] < 10 * plain.metrics.max_tracking_error[0] + 1e-4
    with pytest.raises(ArgumentError):
        EstimatedVelocity(object(), tau=0.01)


def test_bad_weights_and_force_gain_are_refused(paper_robot):
    """Found by a new-user review: a negative-definite Q reached the Riccati solver (an
    error about the reduced problem), and kp_f = 5 built a controller whose sampled force
    loop has a root near -5 (force_pi_sampled_poles) and diverged in simulation."""
    import sliding

    with pytest.raises(sliding.exceptions.ArgumentError, match="positive semidefinite"):
        sliding.design_lqr(paper_robot, force=10.0, Q=-np.eye(3))
    with pytest.raises(sliding.exceptions.ArgumentError, match="positive definite"):
        sliding.design_lqr(paper_robot, force=10.0, R=np.zeros((2, 2)))
    with pytest.raises(sliding.exceptions.DimensionError):
        sliding.design_lqr(paper_robot, force=10.0, Q=np.eye(2))
    ref = sliding.paper.reference(paper_robot)
    z = sliding.force_pi_sampled_poles(5.0, 300.0, 1e-3)
    assert np.max(np.abs(z)) > 1  # the loop the check refuses is unstable
    for kp in (5.0, 1.0, -1.0):
        with pytest.raises(sliding.exceptions.ArgumentError, match="kp_f"):
            sliding.ComputedTorqueForcePI(paper_robot, ref, kp_f=kp)


def test_lqg_runs_only_at_its_sample_time(paper_robot):
    """A discrete LQG designed for Ts = 10 ms simulated at 1 ms would integrate its update
    (z_{k+1} - z_k) / Ts over the wrong interval: refused (new-user review)."""
    import sliding

    d = sliding.design_lqg(paper_robot, force=10.0, sample_time=0.01)
    ref = sliding.paper.reference(paper_robot)
    ctrl = sliding.LQGController(d, paper_robot, ref)
    for Ts in (1e-3, None):
        with pytest.raises(sliding.exceptions.ArgumentError, match="designed for sample_time"):
            sliding.simulate(paper_robot, ctrl, t_final=0.05, sample_time=Ts,
                             q0=sliding.paper.Q0, dq0=(0.0, 0.0))  # fmt: skip
    res = sliding.simulate(paper_robot, ctrl, t_final=0.05, sample_time=0.01,
                           q0=sliding.paper.Q0, dq0=(0.0, 0.0))  # fmt: skip
    assert np.all(np.isfinite(res.q))
