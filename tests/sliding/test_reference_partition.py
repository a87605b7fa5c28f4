"""Controllers refuse a reference whose robot has another partition of the coordinates.

A :class:`~sliding.task_space.PathReference` chooses the independent coordinates itself
(the best-conditioned ``J2`` at the start of the path, :func:`choose_independent`) and may
carry a re-partitioned copy ``reference.robot``.  Its ``q1_d`` are then other joints than
the ``q1`` of a controller built on the original robot: every controller constructor must
refuse the pair (:func:`sliding.reference.check_reference`) and accept ``reference.robot``.
The case is the one of ``tests/sliding/test_task_space.py`` (three-link arm on a line,
a valid partition that is not the automatic one).
"""

import math

import numpy as np
import pytest

from sliding import paper
from sliding.controller import SlidingModeController
from sliding.exceptions import ArgumentError, DimensionError
from sliding.force_loop import ForceLoopSlidingController
from sliding.hybrid import ComputedTorqueForcePI
from sliding.optimal import LQGController, LQRController, design_lqg, design_lqr
from sliding.pd import PDController, design_pd
from sliding.pd_integral import PDIntegralController, design_pd_integral
from sliding.reference import check_reference
from sliding.task_space import PathReference, arc_length_path, choose_independent


@pytest.fixture(scope="module")
def mismatch(line_robot):
    """``(robot, reference)``: ``robot`` with a valid non-automatic partition, the
    reference re-partitioned to the automatic one."""
    auto = choose_independent(line_robot, line_robot.operating_point)
    other = next((i, j) for i in range(3) for j in range(i + 1, 3) if (i, j) != tuple(auto))
    robot = line_robot.with_partition(other)
    ref = PathReference(
        robot, arc_length_path(robot), lambda t: (0.05 * math.sin(2 * t), 0.1 * math.cos(2 * t),
                                                  -0.2 * math.sin(2 * t)), lam=1.0,
    )  # fmt: skip
    assert ref.robot is not robot and ref.robot.independent != robot.independent
    return robot, ref


def _smc(robot, ref):
    return SlidingModeController(
        robot, ref, Lambda1=5.0, Lambda2=1.0, alpha_bound=np.ones(robot.r), epsilon=0.05
    )


def _constructors():
    """Every controller of the toolbox, built from ``(robot, reference)``."""
    poles = dict(motion_poles=[-10.0, -20.0, -30.0, -40.0], force_poles=[-50.0])
    return {
        "smc": _smc,
        "smc_force_loop": lambda rb, ref: ForceLoopSlidingController(_smc(rb, ref), k_f=10.0),
        "pd": lambda rb, ref: PDController(
            design_pd(rb, force=1.0, **poles), rb, ref, derivatives="filter"
        ),
        "pd_integral": lambda rb, ref: PDIntegralController(
            design_pd_integral(rb, force=1.0, integral_poles=[-5.0], **poles), rb, ref
        ),
        "lqr": lambda rb, ref: LQRController(design_lqr(rb, force=1.0), rb, ref),
        "lqg": lambda rb, ref: LQGController(design_lqg(rb, force=1.0), rb, ref),
        "computed_torque_force_pi": lambda rb, ref: ComputedTorqueForcePI(
            rb, ref, motion_poles=[-10.0, -20.0, -30.0, -40.0]
        ),
    }


@pytest.mark.parametrize("name", sorted(_constructors()))
def test_every_controller_refuses_another_partition(name, mismatch):
    robot, ref = mismatch
    make = _constructors()[name]
    with pytest.raises(ArgumentError, match="reference.robot"):
        make(robot, ref)
    ctrl = make(ref.robot, ref)  # the robot the reference was built for is accepted
    u = ctrl.output(0.0, ref.robot.operating_point, np.zeros(3), np.ones(1),
                    ctrl.initial_state(0.0, ref.robot.operating_point, np.zeros(3)))  # fmt: skip
    assert np.all(np.isfinite(u))


def test_check_reference_sizes_and_types(paper_robot, line_robot):
    ref = paper.reference(paper_robot)
    assert check_reference(paper_robot, ref) is None
    assert check_reference(paper.robot(), ref) is None  # same robot rebuilt: same partition
    with pytest.raises(DimensionError, match="other sizes"):
        check_reference(line_robot, ref)
    with pytest.raises(ArgumentError, match="Reference"):
        check_reference(paper_robot, lambda t: None)  # no robot attribute
    with pytest.raises(ArgumentError):
        check_reference(object(), ref)
