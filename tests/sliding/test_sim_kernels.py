"""The compiled pieces of the simulator's list loop against independent evaluations.

Reference values: the sliding-mode law's smooth part (``sliding_law``) with the
saturation (24) and the torque (20) applied on lists (``SlidingModeController.
_switching``), for the fused kernel; the first-order RK4 of ``_RK4Integrator`` on the
concatenated state, for the second-order stepping; the position and velocity residuals
``psi(q)`` and ``J(q) q'`` evaluated state by state with the model's ``psi_jacobian``
kernel, for the trajectory kernel; a fresh :class:`~sliding.reference.Reference`, for a
held set point's reuse of the previous point.
"""

import math
from operator import mul

import numpy as np
import pytest

from sliding import paper
from sliding._integration import _RK4Integrator, _RK4Mechanical
from sliding._kernels import (
    constraint_residuals,
    plant_solution,
    psi_jacobian,
    sliding_law,
    sliding_law_sat,
)


@pytest.mark.parametrize("force_error", ["multiplier", "joint"])
def test_fused_law_is_the_smooth_part_with_the_saturation(force_error, paper_robot):
    """In the boundary layer, beyond it (both signs) and on its edge: the torque, e_f', s1
    and e_m of one kernel call equal the law's smooth part with sat applied outside."""
    ctrl = paper.controller(paper_robot, force_error=force_error)
    joint = force_error == "joint"
    fused, o = sliding_law_sat(paper_robot, joint)
    smooth, os_ = sliding_law(paper_robot, joint)
    cl = paper_robot._cl
    seen = set()
    p = ctrl.reference(0.7)
    for scale in (0.0, 1e-4, 1e-3, 1e-2, 0.1, 1.0, -0.1, -1.0):
        # from the reference itself (sigma = 0) out to far beyond the layer, both signs
        dq = p.dq + scale * paper_robot.L(p.q) @ np.ones(1)
        lam, z = [p.lam[0] + 50.0 * scale], [0.3 * scale] * ctrl.n_states
        lam_d, f_d, q1, dq1, ddq1 = ctrl._reference_lists(0.7)
        args = (p.q.tolist(), dq.tolist(), lam, z, lam_d, f_d, q1, dq1, ddq1, ctrl._L1f,
                ctrl._L2f)  # fmt: skip
        flat = smooth(*args, cl)
        phi, u = ctrl._switching(flat, os_)
        sig = np.array(flat[os_[3] : os_[4]]) * ctrl._inv_eps
        seen.update(np.sign(np.where(np.abs(sig) > 1, sig, 0.0)).tolist())
        got = fused(*args, ctrl._neg_bound_l, ctrl._inv_eps_l, ctrl._alpha_nominal_l, cl)
        u_scale = 1.0 + max(map(abs, u))
        assert np.max(np.abs(np.array(got[: o[1]]) - u)) < 1e-13 * u_scale
        np.testing.assert_allclose(got[o[1] : o[2]], flat[os_[5] : os_[6]], rtol=0, atol=1e-14)
        np.testing.assert_allclose(got[o[2] : o[3]], flat[os_[6] : os_[7]], rtol=0, atol=1e-13)
        np.testing.assert_allclose(got[o[3] : o[4]], flat[os_[7] : os_[8]], rtol=0, atol=0)
    assert seen >= {-1.0, 0.0, 1.0}  # inside the layer and saturated both ways


def test_fused_law_keeps_nan(paper_robot):
    """A NaN state gives a NaN torque (sat(NaN) is NaN, as on lists), not a saturated one."""
    ctrl = paper.controller(paper_robot)
    fused, o = sliding_law_sat(paper_robot, False)
    lam_d, f_d, q1, dq1, ddq1 = ctrl._reference_lists(0.7)
    q = paper_robot.operating_point.tolist()
    got = fused(q, [math.nan, 0.0], [9.0], [0.0], lam_d, f_d, q1, dq1, ddq1, ctrl._L1f,
                ctrl._L2f, ctrl._neg_bound_l, ctrl._inv_eps_l, ctrl._alpha_nominal_l,
                paper_robot._cl)  # fmt: skip
    assert all(math.isnan(v) for v in got[: o[1]])


def test_update_and_evaluate_give_the_same_torque(paper_robot):
    ctrl = paper.controller(paper_robot)
    q, dq = paper_robot.operating_point, np.array([0.4, -0.2])
    for t in (0.0, 1.1, 3.0):
        u, dz, diag = ctrl.update(t, q, dq, np.array([8.0]), np.array([0.05]))
        ev = ctrl.evaluate(t, q, dq, [8.0], [0.05])
        np.testing.assert_array_equal(u, ev.u)
        np.testing.assert_array_equal(dz, ev.de_f)
        np.testing.assert_array_equal(diag["s"], ev.s)


@pytest.mark.parametrize("which", ["paper", "line"])
def test_second_order_rk4_is_the_first_order_rk4(which, paper_robot, line_robot, states):
    """Stepping (q, q') directly gives the first-order RK4 of the concatenated state, step
    halving included (the same arithmetic: equal to rounding)."""
    robot = paper_robot if which == "paper" else line_robot
    n = robot.n
    solved = plant_solution(robot)
    pl, cl = robot.nominal.tolist(), robot._cl

    def solve(ql, dql, ul, t):
        return solved(ql, dql, ul, pl, cl, 20.0)

    def rhs(t, yl, ul):
        return yl[n:] + solve(yl[:n], yl[n:], ul, t)[:n]

    first, second = _RK4Integrator(rhs, 2 * n), _RK4Mechanical(solve, n)
    for q, dq in states(robot, 4, seed=5):
        u = (3.0 * np.sin(np.arange(1.0, n + 1.0))).tolist()
        ql, dql = q.tolist(), (4.0 * dq).tolist()
        want = first(0.1, 0.102, ql + dql, u)
        got_q, got_dq = second(0.1, 0.102, ql, dql, u, solve(ql, dql, u, 0.1))
        np.testing.assert_allclose(got_q + got_dq, want, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(second.local_error, first.local_error, rtol=1e-9, atol=1e-18)
    assert second.n_checks == first.n_checks == 1


def test_trajectory_residuals_are_those_of_each_state(any_robot, states):
    robot = any_robot
    m, n = robot.m, robot.n
    Q, dQ = map(np.array, zip(*states(robot, 6, seed=7), strict=True))
    Q = Q + 1e-3 * np.arange(Q.size).reshape(Q.shape)  # off the manifold: psi != 0
    psi, jdq = constraint_residuals(robot)(Q, dQ)
    kern = psi_jacobian(robot)
    for k, (q, dq) in enumerate(zip(Q.tolist(), dQ.tolist(), strict=True)):
        flat = kern(q, robot._cl)
        want_jdq = [sum(map(mul, flat[m + i * n : m + (i + 1) * n], dq)) for i in range(m)]
        np.testing.assert_allclose(psi[k], flat[:m], rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(jdq[k], want_jdq, rtol=1e-13, atol=1e-14)


def test_held_set_point_is_the_fresh_reference(paper_robot):
    """After the half cosine (t > pi / 1.26) the reference is held: the reused point is the
    one a new Reference computes there."""
    ref = paper.reference(paper_robot)
    for t in np.arange(2.0, 3.0, 1e-3):
        ref._lists(float(t))
    for t in (2.6, 3.0, 4.5):
        got, fresh = ref(t), paper.reference(paper_robot)(t)
        np.testing.assert_allclose(got.q, fresh.q, rtol=0, atol=1e-13)
        np.testing.assert_allclose(got.dq, fresh.dq, rtol=0, atol=1e-13)
        np.testing.assert_array_equal(got.lam, fresh.lam)
        assert got.t == t
