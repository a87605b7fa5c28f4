"""Section IV of the paper reproduced: runs, figures, comparison data, robustness table.

Reference values: the paper's two numbers (max tracking error of joint 1 = 0.06 rad, final
error of lambda = 0.1) are compared in the report data, not asserted (the physical set is not
given, erratum 10); the assertions are properties of the closed loop (errors bounded, the
slow mode's sign, consistency of the reported data with the runs).
"""

import numpy as np
import pytest
from matplotlib.figure import Figure

from sliding import exceptions as sliding_errors
from sliding import paper


@pytest.fixture(scope="module")
def runs():
    return {fe: paper.run(force_error=fe) for fe in ("multiplier", "joint")}


def test_paper_runs_track_and_hold_the_force(runs):
    for res in runs.values():
        m = res.metrics
        assert res.t[-1] == pytest.approx(5.0) and res.t.size == 5001
        assert m.max_tracking_error[0] < 0.1  # rad; the paper reports 0.06
        assert m.final_force_error[0] < 0.5
        assert m.constraint_drift < 1e-12
        assert np.all(np.abs(res.s[res.t > 1.0, 0]) < paper.EPSILON)  # in the boundary layer


def test_multiplier_reading_drifts_towards_the_force_equilibrium(runs):
    """The slow mode: in the multiplier reading q1 moves below q1_d = 15 deg towards 10 deg
    (where gravity gives lambda = lambda_d), in the joint reading above it."""
    em, ej = runs["multiplier"].motion_error[-1, 0], runs["joint"].motion_error[-1, 0]
    assert em < 0 < ej
    assert (
        runs["multiplier"].metrics.final_force_error[0] < runs["joint"].metrics.final_force_error[0]
    )


def test_comparison_data(runs):
    c = paper.comparison(runs)
    e, f = c["max_tracking_error_joint1"], c["final_force_error"]
    assert e["paper"] == 0.06 and f["paper"] == 0.1
    assert e["ours"] == runs["multiplier"].metrics.max_tracking_error[0]
    assert e["ours_joint_reading"] == runs["joint"].metrics.max_tracking_error[0]
    assert f["ours"] == runs["multiplier"].metrics.final_force_error[0]
    assert f["ours_max_last_second"] >= f["ours"]
    assert all(len(v["note"]) > 50 for v in (e, f, c["slow_mode"]))
    assert c["slow_mode"]["multiplier"] < 0 < c["slow_mode"]["joint"]


def test_slow_mode_equilibrium_is_where_gravity_gives_lambda_d():
    """Equilibrium of the final set point: lambda = lambda_d and q1 + q2* = 90 deg (the
    gravity term eta e1 cos(q1 + q2) of the constraint row vanishes, (32))."""
    sm = paper.slow_mode("multiplier")
    assert sm.lam == pytest.approx(paper.LAMBDA_D, abs=1e-8)
    assert np.degrees(sm.q[0] + sm.q[1]) == pytest.approx(90.0, abs=1e-3)
    assert np.max(np.real(sm.eigenvalues)) == pytest.approx(sm.slow_eigenvalue)
    assert "stable=True" in repr(sm)


def test_figures_are_matplotlib_figures_with_data(runs):
    figs = paper.figures(runs["multiplier"])
    assert sorted(figs) == [f"fig{k}" for k in range(2, 8)]
    for fig in figs.values():
        assert isinstance(fig, Figure)
        line = fig.axes[0].lines[0]
        assert line.get_xdata().size == 5001
    np.testing.assert_allclose(
        figs["fig4"].axes[0].lines[0].get_ydata(), runs["multiplier"].lam[:, 0]
    )


def test_robustness_table_short():
    table = paper.robustness(t_final=0.5)
    assert len(table.rows) == 9
    assert table.rows[0].scale == (0.0, 0.0, 0.0)
    corners = {r.scale for r in table.rows[1:]}
    assert len(corners) == 8 and all(abs(abs(v) - 0.2) < 1e-15 for c in corners for v in c)
    assert all(r.bounds_hold for r in table.rows)
    assert all(r.max_tracking_error_joint1 < 0.05 for r in table.rows)
    assert "alpha_true" in table.to_text() and len(table.as_dicts()) == 9


@pytest.mark.heavy
def test_robustness_table_full():
    table = paper.robustness()
    assert all(r.max_tracking_error_joint1 < 0.1 for r in table.rows)
    assert all(r.final_force_error < 0.5 for r in table.rows)


def _central_jacobian(loop, t, y, h):
    A = np.empty((y.size, y.size))
    for j in range(y.size):
        yp, ym = y.copy(), y.copy()
        yp[j] += h
        ym[j] -= h
        A[:, j] = (loop(t, yp) - loop(t, ym)) / (2 * h)
    return A


def _slow(A):
    ev = np.linalg.eigvals(A)
    return float(ev[np.argmin(np.abs(ev))].real)


def test_slow_mode_against_richardson_differences_of_the_numeric_loop():
    """The exact (symbolic, implicit-function) Jacobian of paper.slow_mode against an
    independent linearization: Richardson-extrapolated central differences,
    (4 A(h/2) - A(h)) / 3, of the *numeric* closed loop (sliding.plant.ClosedLoop, its
    own Newton solve of the force loop).  The extrapolated slow eigenvalue converges as h
    shrinks (h = 4e-6 ... 5e-7) to the exact one; plain central differences at h = 1e-6
    are still off in the second digit (the finite-difference artefact -0.0787 of earlier
    versions).  Reference value -0.0831 1/s (time constant 12.0 s) from the issue's
    independent converged linearization; agreement to three significant digits."""
    from sliding.plant import ClosedLoop

    sm = paper.slow_mode("multiplier")
    assert sm.slow_eigenvalue == pytest.approx(-0.0831, abs=1e-4)  # 3 significant digits
    assert 1.0 / abs(sm.slow_eigenvalue) == pytest.approx(12.0, abs=0.05)
    rb = paper.robot()
    ctrl = paper.controller(rb)
    loop = ClosedLoop(rb, ctrl, alpha=paper.ALPHA_TRUE)
    y = np.concatenate((sm.q, np.zeros(2), sm.z))
    A_exact = paper.closed_loop_jacobian(rb, ctrl, 4.0, y)
    assert _slow(A_exact) == pytest.approx(sm.slow_eigenvalue, rel=1e-12)
    errors = []
    for h in (4e-6, 2e-6, 1e-6):
        R = (4 * _central_jacobian(loop, 4.0, y, h / 2) - _central_jacobian(loop, 4.0, y, h)) / 3
        errors.append(abs(_slow(R) - sm.slow_eigenvalue))
        assert np.max(np.abs(R - A_exact)) < 1e-6 * np.max(np.abs(A_exact))
    assert errors[0] > errors[1] > errors[2]  # converging
    assert errors[-1] < 1e-6 * abs(sm.slow_eigenvalue)  # six digits
    plain = _slow(_central_jacobian(loop, 4.0, y, 1e-6))
    assert abs(plain - sm.slow_eigenvalue) > 1e-3  # why differences were wrong


def test_closed_loop_jacobian_poles_of_the_boundary_layer():
    """Inside the boundary layer the paper's loop has the poles -39.4 and -1644 1/s beside
    the slow mode and the two Baumgarte modes at -20 (the plant's constraint
    stabilisation); the force-loop variant has -k_f = -50 and about -Lambda1 = -30 (the
    surface), both properties of the laws (Lambda1 = 30, k_f = 50)."""
    from sliding import ForceLoopSlidingController

    sm = paper.slow_mode("multiplier")
    ev = np.sort(sm.eigenvalues.real)
    assert ev[0] == pytest.approx(-1644.1, rel=1e-3) and ev[1] == pytest.approx(-39.38, rel=1e-3)
    assert ev[2:4] == pytest.approx([-20.0, -20.0], abs=1e-4)
    rb = paper.robot()
    fl = ForceLoopSlidingController(paper.controller(rb, Lambda2=0.0), k_f=50.0)
    y_smc = np.concatenate((sm.q, np.zeros(2), sm.z))
    with pytest.raises(sliding_errors.ArgumentError):
        paper.closed_loop_jacobian(rb, paper.controller(rb, switching="sgn"), 4.0, y_smc)
    with pytest.raises(sliding_errors.ArgumentError, match="boundary layer"):
        paper.closed_loop_jacobian(rb, paper.controller(rb), 4.0, y_smc + [0, 0, 1.0, 0, 0])
    from scipy.optimize import least_squares

    from sliding.plant import ClosedLoop

    loop = ClosedLoop(rb, fl, alpha=paper.ALPHA_TRUE)
    y0 = loop.initial_state(rb.complete([np.radians(15.0)]), np.zeros(2))
    y = least_squares(lambda v: loop(4.0, v), y0, xtol=1e-14, ftol=1e-14, gtol=1e-14).x
    A = paper.closed_loop_jacobian(rb, fl, 4.0, y)
    w = np.linalg.eigvals(A).real
    assert np.min(np.abs(w + 50.0)) < 1e-6


def test_slow_mode_joint_reading_is_unstable():
    sj = paper.slow_mode("joint")
    assert sj.slow_eigenvalue > 0 and not sj.stable


def test_closed_loop_jacobian_compiled_equals_symbolic():
    """The compiled Jacobian (lambdified once, every number an argument) against the
    symbolic evaluation (numbers substituted, sympy evaluating) of the same exact
    derivatives: equal to rounding, for both readings of (16), the J^T force-loop variant
    and a different epsilon and reference instant (the cached kernels take them as
    arguments), at the equilibrium and at a point off it inside the boundary layer."""
    from scipy.optimize import least_squares

    from sliding import ForceLoopSlidingController
    from sliding.plant import ClosedLoop

    rb = paper.robot()
    cases = [
        (paper.controller(rb), 4.0),
        (paper.controller(rb, force_error="joint"), 4.0),
        (paper.controller(rb, epsilon=0.3), 4.0),
        (paper.controller(rb, epsilon=0.3), 1.0),  # the reference still moving
        (ForceLoopSlidingController(paper.controller(rb, Lambda2=0.0), k_f=50.0), 4.0),
    ]
    for ctrl, t in cases:
        loop = ClosedLoop(rb, ctrl, alpha=paper.ALPHA_TRUE)
        q_ref = ctrl.reference(t).q
        y0 = loop.initial_state(q_ref, np.zeros(2))
        y = least_squares(lambda v, f=loop, t=t: f(t, v), y0, xtol=1e-14, ftol=1e-14, gtol=1e-14).x
        for dy in (np.zeros_like(y), 1e-5 * np.arange(1, y.size + 1)):
            A_sym = paper.closed_loop_jacobian(rb, ctrl, t, y + dy, evaluation="symbolic")
            A_cmp = paper.closed_loop_jacobian(rb, ctrl, t, y + dy)
            assert np.max(np.abs(A_cmp - A_sym)) <= 1e-11 * np.max(np.abs(A_sym))
    with pytest.raises(sliding_errors.ArgumentError, match="evaluation"):
        paper.closed_loop_jacobian(rb, cases[0][0], 4.0, y, evaluation="fast")
