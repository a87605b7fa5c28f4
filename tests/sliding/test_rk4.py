"""The fixed-step RK4 option of the sampled simulator (``simulate(..., method="rk4")``).

Reference values: the adaptive Dormand-Prince integrator (``dopri5``, ``rtol = 1e-8``) on
the same closed loop (the paper's Section IV run and the three-link arm on a line), and the
order of the method: the step-halving estimate of the local error of a fourth-order
method scales as ``h^5`` (Hairer, Norsett and Wanner, *Solving ODEs I*, Sec. II.4).
"""

import numpy as np
import pytest

from sliding import OpenLoop, paper, simulate
from sliding.exceptions import ArgumentError, SimulationError
from sliding.models import three_link_on_line


@pytest.fixture(scope="module")
def paper_runs():
    return paper.run(), paper.run(method="rk4")


def test_rk4_agrees_with_the_adaptive_integrator_on_the_paper_run(paper_runs):
    ref, fast = paper_runs
    assert fast.info["method"] == "rk4" and ref.info["method"] == "dopri5"
    assert np.max(np.abs(fast.q - ref.q)) < 1e-6  # rad, over the whole 5 s run
    lam_scale = np.max(np.abs(ref.lam))
    assert np.max(np.abs(fast.lam - ref.lam)) < 1e-6 * lam_scale
    assert np.max(np.abs(fast.u - ref.u)) < 1e-6 * np.max(np.abs(ref.u))
    # the paper's numbers are those of the adaptive run
    for name in ("max_tracking_error", "final_force_error", "chattering"):
        np.testing.assert_allclose(
            getattr(fast.metrics, name), getattr(ref.metrics, name), rtol=1e-6, atol=1e-9
        )
    # five plant evaluations per sample (four stages and lambda(t_k^-)), plus the checks
    assert fast.info["n_rhs"] < 0.8 * ref.info["n_rhs"]


def test_step_halving_estimate_is_reported_and_small(paper_runs):
    _, fast = paper_runs
    info = fast.info
    assert info["rk4_checks"] == 100  # every 50th of the 5000 intervals
    # the local error of one 1 ms step of this smooth motion: far below the run's 1e-6
    assert 0.0 <= info["rk4_local_error_q"] < 1e-12
    assert 0.0 <= info["rk4_local_error_dq"] < 1e-9


def test_step_halving_estimate_has_the_order_of_the_method():
    """Free motion (no torque, no gravity): the local error of one step scales as h^5."""
    robot = three_link_on_line(g=0.0)
    q0 = robot.operating_point
    dq0 = robot.L(q0) @ np.array([1.5, -2.0])  # a fast motion along the line
    est = []
    for Ts in (4e-3, 2e-3):
        res = simulate(robot, OpenLoop(np.zeros(3)), t_final=0.2, q0=q0, dq0=dq0,
                       sample_time=Ts, method="rk4")  # fmt: skip
        est.append(res.info["rk4_local_error_q"])
    ratio = est[0] / est[1]
    assert 16.0 < ratio < 64.0  # 2^5 = 32 for a fourth-order method
    ref = simulate(robot, OpenLoop(np.zeros(3)), t_final=0.2, q0=q0, dq0=dq0, sample_time=2e-3)
    assert np.max(np.abs(res.q - ref.q)) < 1e-6


def test_rk4_with_hardware_options_agrees_with_dopri5():
    from sliding.hardware import Friction

    kw = dict(t_final=0.5, friction=Friction(viscous=0.2, coulomb=0.1))
    a, b = paper.run(**kw), paper.run(method="rk4", **kw)
    assert np.max(np.abs(a.q - b.q)) < 1e-6
    assert "rk4_local_error_q" in b.info


def test_rk4_is_a_sampled_mode_option(paper_robot):
    with pytest.raises(ArgumentError, match="method"):
        simulate(paper_robot, OpenLoop([0.0, 0.0]), t_final=0.1, sample_time=None,
                 method="rk4")  # fmt: skip


def test_rk4_reports_a_failure_of_the_plant_typed(paper_robot):
    spin = OpenLoop(lambda t: [1e200 * t, 0.0])  # overflows the plant's equations
    with pytest.raises(SimulationError):
        simulate(paper_robot, spin, t_final=0.1, method="rk4")


@pytest.mark.parametrize("which", ["paper", "line"])
def test_solved_kernel_is_the_kkt_solution(which, paper_robot, line_robot):
    """The block-eliminated kernel of the fixed-step path against the pivoted solve of the
    assembled KKT system (``ConstrainedRobot.accelerations``), to rounding."""
    from sliding._kernels import plant_solution

    robot = paper_robot if which == "paper" else line_robot
    solve = plant_solution(robot)
    rng = np.random.default_rng(1)
    alpha = robot.nominal
    for _ in range(20):
        q = robot.complete(robot.operating_point[list(robot.independent)] + 0.05 * rng.normal(
            size=robot.n - robot.m))  # fmt: skip
        dq = robot.L(q) @ rng.normal(size=robot.n - robot.m)
        u = 5.0 * rng.normal(size=robot.n)
        got = solve(q.tolist(), dq.tolist(), u.tolist(), alpha.tolist(), robot._cl, 20.0)
        ddq, lam = robot.accelerations(q, dq, u, alpha, baumgarte=20.0)
        want = np.concatenate((ddq, lam))
        assert np.max(np.abs(np.array(got) - want)) < 1e-12 * (1.0 + np.max(np.abs(want)))


def test_large_robots_take_the_kkt_path():
    from sliding._kernels import plant_solution
    from sliding.models import planar_arm_on_line

    assert plant_solution(planar_arm_on_line()) is None  # five joints: no solved kernel


def test_the_kkt_path_of_the_fixed_step_agrees(monkeypatch, paper_runs):
    """The fall-back of large robots (KKT kernel and pivoted solve) gives the same run."""
    from sliding import _sampled

    monkeypatch.setattr(_sampled, "plant_solution", lambda robot: None)
    res = paper.run(method="rk4", t_final=1.0)
    ref = paper_runs[0]
    assert np.max(np.abs(res.q - ref.q[: res.q.shape[0]])) < 1e-9


@pytest.mark.parametrize("lag", [1e-3, 2.5e-4])
def test_rk4_steps_a_sensor_lag_finely_enough(lag):
    """A force-sensor lag of the order of the sample time: one RK4 step of h = tau damps
    the filter by 0.375 instead of exp(-1) = 0.368 (2 % per sample; the runs then differed
    by 3e-7 rad from dopri5).  The simulator takes h <= tau / 4 and reports the filter's
    step-halving estimate; the runs agree with dopri5 (rtol 1e-8) to 5e-8 rad."""
    from sliding import Sensors

    robot = paper.robot()
    kw = dict(t_final=1.0, sample_time=1e-3, q0=paper.Q0, dq0=(0.0, 0.0),
              sensors=Sensors(force_lag=lag))  # fmt: skip
    a = simulate(robot, paper.controller(robot), method="dopri5", **kw)
    b = simulate(robot, paper.controller(robot), method="rk4", **kw)
    assert np.max(np.abs(a.q - b.q)) < 5e-8  # dopri5's own error ~1e-8; one step: 3e-7
    assert 0.0 < b.info["rk4_local_error_sensor"] < 1e-4 * np.max(np.abs(b.lam))
