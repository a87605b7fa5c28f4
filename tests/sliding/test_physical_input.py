"""Physical consistency of the inputs: a positive definite inertia, the reference's branch,
the sign of the contact force (found by a reviewer: accepted silently before)."""

import math
import warnings

import numpy as np
import pytest

from sliding import PathReference, SlidingModeController, arc_length_path, paper, simulate
from sliding.batch import simulate_batch
from sliding.batch_control import batch_controller
from sliding.exceptions import ArgumentError, SlidingWarning
from sliding.models import two_link_on_circle

NOT_PHYSICAL = (-1.0, 0.32, 0.4)  # alpha < 0: D(q0) has the eigenvalue -0.691


# --------------------------------------------------------------------------- inertia


def test_simulate_refuses_an_alpha_with_an_indefinite_inertia(paper_robot):
    """Before: the run started and failed later with a DivergenceError (t_final = 5) or
    returned a result (t_final = 0.01)."""
    ctrl = paper.controller(paper_robot)
    with pytest.raises(ArgumentError, match=r"alpha = \[-1.0, 0.32, 0.4\].*positive definite"):
        simulate(paper_robot, ctrl, t_final=0.01, alpha=NOT_PHYSICAL)
    # alpha = 0 (D = 0): the same typed error before the run, not a SimulationError at t = 0
    with pytest.raises(ArgumentError, match="positive definite"):
        simulate(paper_robot, ctrl, t_final=0.01, alpha=(0.0, 0.0, 0.0))


def test_check_inertia_is_relative_to_the_scale_of_D(paper_robot):
    q0 = paper_robot.operating_point
    alpha = np.array(paper.ALPHA_TRUE)
    # the same arm in other units (D scaled by 1e-9 or 1e9) passes, with the same ratio
    ratios = [paper_robot.check_inertia(q0, c * alpha) for c in (1e-9, 1.0, 1e9)]
    np.testing.assert_allclose(ratios, ratios[1], rtol=1e-12)
    assert ratios[1] > 0.0
    # alpha beta = eta^2 cos^2 q2 makes det D = 0 at q0: singular at rounding level, refused
    a, b = 0.8, 0.32
    eta = math.sqrt(a * b) / abs(math.cos(q0[1]))
    with pytest.raises(ArgumentError, match="alpha"):
        paper_robot.check_inertia(q0, (a, b, eta))
    # inertia() itself evaluates D for any alpha (D is linear in alpha: unit vectors give
    # its columns), it does not judge it
    np.testing.assert_allclose(paper_robot.inertia(q0, [1.0, 0.0, 0.0]), [[1.0, 0.0], [0, 0]])


def test_model_construction_checks_the_nominal_parameters():
    with pytest.raises(ArgumentError, match="nominal"):
        two_link_on_circle(nominal=NOT_PHYSICAL)


def test_simulate_batch_names_the_samples_with_an_indefinite_inertia(paper_robot):
    ref = paper.reference(paper_robot)
    ctrls = [paper.controller(paper_robot) for _ in range(3)]
    for c in ctrls:
        c.reference = ref
    alphas = np.array([paper.ALPHA_TRUE, NOT_PHYSICAL, paper.ALPHA_TRUE])
    with pytest.raises(ArgumentError, match=r"sample\(s\) \[1\]"):
        simulate_batch(
            paper_robot, batch_controller(ctrls), t_final=0.01, alpha=alphas, q0=paper.Q0
        )


# --------------------------------------------------------------------------- branch


def test_simulate_warns_when_starting_on_the_mirror_elbow_branch(paper_robot):
    """The reference is on the +80 degree branch; starting at -80 degrees the controller
    tracks q1 with the elbow mirrored, a 2.79 rad joint-2 error that never decays."""
    ctrl = paper.controller(paper_robot)
    q0 = (paper.Q0[0], -paper.Q0[1])
    with pytest.warns(SlidingWarning, match="another branch") as rec:
        res = simulate(paper_robot, ctrl, t_final=0.01, q0=q0, dq0=(0.0, 0.0))
    assert len(rec) == 1 and "2.792527" in str(rec[0].message)
    assert rec[0].filename == __file__  # points at the caller of simulate
    assert res.metrics.max_tracking_error[1] == pytest.approx(2 * paper.Q0[1], rel=1e-6)


def test_simulate_does_not_warn_on_the_reference_branch(paper_robot):
    ctrl = paper.controller(paper_robot)
    q_off = paper_robot.complete([paper.Q0[0] + 0.3])  # an initial error in q1 only
    with warnings.catch_warnings():
        warnings.simplefilter("error", SlidingWarning)
        simulate(paper_robot, ctrl, t_final=0.01)
        simulate(paper_robot, ctrl, t_final=0.01, q0=q_off)


# --------------------------------------------------------------------------- force sign


def test_path_reference_accepts_a_pull_on_the_bilateral_rigid_contact(paper_robot):
    """Documented choice (PathReference Notes): the rigid constraint of sliding.plant is
    bilateral, so a negative normal force is a valid reference and the closed loop holds
    it; only the compliant one-sided contact refuses a pull."""
    ref = PathReference(paper_robot, arc_length_path(paper_robot), 0.0, force=-5.0)
    assert ref(0.0).lam[0] < 0.0
    ctrl = SlidingModeController(
        ref.robot, ref, Lambda1=paper.LAMBDA1, Lambda2=paper.LAMBDA2,
        alpha_bound=paper.ALPHA_BOUND, epsilon=paper.EPSILON,
    )  # fmt: skip
    res = simulate(ref.robot, ctrl, t_final=1.0, lam0_measured=ref(0.0).lam)
    assert res.lam[-1, 0] == pytest.approx(ref(0.0).lam[0], rel=1e-2)
    assert "bilateral" in PathReference.__doc__
