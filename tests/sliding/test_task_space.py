"""The task-space interface (issue 16, item 3): paths along the constraint, the normal force.

Reference values: the paper's circle and its radius (29) ``r^2 = l1^2 + l2^2 + 2 l1 l2 cos
q2*``, its joint reference (34) (:func:`sliding.paper.reference`), the line of
:func:`sliding.models.three_link_on_line` (through the tip at the operating point, along
``line_angle``), and an independent statics computation with a hand-written planar two-link
Jacobian and the gravity vector of erratum 2.  Finite differences check the derivatives.
"""

import math

import numpy as np
import pytest
import sympy as sp

from sliding import (
    CirclePath,
    ConstrainedRobot,
    LinePath,
    PathPoint,
    PathReference,
    Reference,
    SlidingModeController,
    arc_length_path,
    choose_independent,
    constraint_normals,
    contact_force,
    lambda_from_normal_force,
    normal_force,
    paper,
    simulate,
)
from sliding.exceptions import (
    ArgumentError,
    DimensionError,
    OffManifoldError,
    SingularPartitionError,
)
from sliding.models import (
    PAPER_PHYSICAL,
    three_link_on_line,
    three_link_tip_fixed,
    two_link_on_circle,
)

EPS = np.finfo(float).eps
L1, L2, G = PAPER_PHYSICAL["l1"], PAPER_PHYSICAL["l2"], PAPER_PHYSICAL["g"]
R_PAPER = math.sqrt(L1**2 + L2**2 + 2 * L1 * L2 * math.cos(paper.Q0[1]))  # (29)


def _paper_path_s(t):
    """The paper's (34) as an arc length on its circle: ``s = r (q1_d - q1_d(0))``."""
    q1, dq1, ddq1 = paper.desired_q1(t)
    return R_PAPER * (q1 - paper.Q0[0]), R_PAPER * dq1, R_PAPER * ddq1


def _scaled_circle_robot(c):
    """The paper's arm with the constraint ``c (x^2 + y^2 - r^2)`` (same T, V, H)."""
    q1, q2, dq1, dq2 = sp.symbols("q1 q2 q1_dot q2_dot")
    alpha, beta, eta = sp.symbols("alpha beta eta")
    l1, l2, g, r, cs = sp.symbols("l1 l2 g r cscale")
    x, y = sp.symbols("x y")
    T = alpha * dq1**2 / 2 + beta * (dq1 + dq2) ** 2 / 2 + eta * sp.cos(q2) * dq1 * (dq1 + dq2)
    V = (alpha * sp.sin(q1) + eta * sp.sin(q1 + q2)) * g / l1
    H = [l1 * sp.cos(q1) + l2 * sp.cos(q1 + q2), l1 * sp.sin(q1) + l2 * sp.sin(q1 + q2)]
    return ConstrainedRobot(
        [q1, q2], [alpha, beta, eta], velocities=[dq1, dq2], kinetic_energy=T,
        potential_energy=V, kinematics=H, position=[x, y],
        constraint=[cs * (x**2 + y**2 - r**2)],
        constants={l1: L1, l2: L2, g: G, r: R_PAPER, cs: c},
        nominal=paper.ALPHA_TRUE, operating_point=paper.Q0,
    )  # fmt: skip


def _tip_jacobian(q):
    """Hand-written ``dH/dq`` of the planar two-link arm (independent of the model)."""
    s1, c1 = math.sin(q[0]), math.cos(q[0])
    s12, c12 = math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
    return np.array([[-L1 * s1 - L2 * s12, -L2 * s12], [L1 * c1 + L2 * c12, L2 * c12]])


def _tip(q):
    return np.array(
        [
            L1 * math.cos(q[0]) + L2 * math.cos(q[0] + q[1]),
            L1 * math.sin(q[0]) + L2 * math.sin(q[0] + q[1]),
        ]
    )


def _gravity(q):
    """``G(q)`` of Section IV with erratum 2 (``alpha e1 cos q1 + eta e1 cos(q1 + q2)``)."""
    a, _, e = paper.ALPHA_TRUE
    e1 = G / L1
    return np.array(
        [a * e1 * math.cos(q[0]) + e * e1 * math.cos(q[0] + q[1]), e * e1 * math.cos(q[0] + q[1])]
    )


# --------------------------------------------------------------------------- paths


def test_arc_length_path_of_the_paper_is_its_circle(paper_robot):
    path = arc_length_path(paper_robot)
    assert isinstance(path, CirclePath)
    assert abs(path.radius - R_PAPER) <= 8 * EPS * R_PAPER
    assert np.max(np.abs(path.center)) <= 8 * EPS * R_PAPER
    p0 = _tip(paper.Q0)
    assert np.allclose(path(0.0)[0], p0, rtol=0, atol=8 * EPS * R_PAPER)
    # s grows counter-clockwise (the tip moves so when q1 grows at fixed q2)
    assert not path.clockwise


def test_arc_length_path_of_the_line_robot_is_its_line(line_robot):
    path = arc_length_path(line_robot)
    assert isinstance(path, LinePath)
    q0 = line_robot.operating_point
    assert np.allclose(path.point, line_robot.forward_kinematics(q0), rtol=0, atol=1e-14)
    # the default line_angle is 90 degrees: a vertical line
    assert abs(path.direction[0]) <= 1e-14 and abs(abs(path.direction[1]) - 1.0) <= 1e-14


def test_arc_length_path_refuses_what_is_not_a_curve(point_robot):
    with pytest.raises(ArgumentError, match="one constraint in the plane"):
        arc_length_path(point_robot)


def test_arc_length_path_refuses_a_curve_that_is_no_line_or_circle():
    q1, q2, dq1, dq2, m, x, y = sp.symbols("q1 q2 dq1 dq2 m x y")
    H = [sp.cos(q1) + sp.cos(q1 + q2), sp.sin(q1) + sp.sin(q1 + q2)]
    q0 = [-0.3, 1.2]
    p0 = [math.cos(q0[0]) + math.cos(q0[0] + q0[1]), math.sin(q0[0]) + math.sin(q0[0] + q0[1])]
    robot = ConstrainedRobot(
        [q1, q2], [m], velocities=[dq1, dq2], kinetic_energy=m * (dq1**2 + dq2**2) / 2,
        kinematics=H, position=[x, y], constraint=[y - p0[1] - (x - p0[0]) ** 3 - (x - p0[0]) ** 2],
        operating_point=q0,
    )  # fmt: skip
    with pytest.raises(ArgumentError, match="neither a line nor a circle"):
        arc_length_path(robot)


def test_paths_are_unit_speed():
    for path in (LinePath([0.2, -1.0], [3.0, 4.0]), CirclePath([0.5, 0.1], 0.7, 1.0, True)):
        for s in (-0.4, 0.0, 0.9):
            p, ps, pss = path(s)
            h = 1e-5
            fd = (path(s + h)[0] - path(s - h)[0]) / (2 * h)
            fd2 = (path(s + h)[1] - path(s - h)[1]) / (2 * h)
            assert abs(np.linalg.norm(ps) - 1.0) <= 4 * EPS
            assert np.allclose(fd, ps, rtol=0, atol=1e-9)
            assert np.allclose(fd2, pss, rtol=0, atol=1e-9)


def test_path_arguments_are_checked():
    with pytest.raises(ArgumentError):
        LinePath([0.0, 0.0], [0.0, 0.0])
    with pytest.raises(DimensionError):
        LinePath([0.0, 0.0], [1.0, 0.0, 0.0])
    with pytest.raises(ArgumentError):
        CirclePath([0.0, 0.0], -1.0)
    with pytest.raises(DimensionError):
        CirclePath([0.0, 0.0, 0.0], 1.0)


# --------------------------------------------------------------------------- the reference


TIMES = (0.0, 0.37, 1.1, 2.0, paper.T_SWITCH + 0.5)


def test_the_paper_reference_as_a_path_reproduces_the_joint_reference(paper_robot):
    """(34) rewritten as an arc length on the circle gives the joint reference to rounding."""
    ref_joint = paper.reference(paper_robot)
    ref_path = PathReference(
        paper_robot, arc_length_path(paper_robot), _paper_path_s, lam=paper.LAMBDA_D
    )
    assert ref_path.robot is paper_robot  # the automatic partition is the paper's q1
    for t in TIMES:
        a, b = ref_joint(t), ref_path(t)
        assert isinstance(b, PathPoint)
        for name, scale in (("q", 1.0), ("dq", 1.0), ("ddq", 1.0), ("q1", 1.0), ("f", 10.0)):
            assert np.allclose(getattr(b, name), getattr(a, name), rtol=0, atol=32 * EPS * scale), (
                name,
                t,
            )
        assert b.lam.tolist() == a.lam.tolist()
        assert np.allclose(b.dq1, a.dq1, rtol=0, atol=32 * EPS)
        assert np.allclose(b.ddq1, a.ddq1, rtol=0, atol=64 * EPS)


def test_a_normal_force_reference_gives_the_paper_multiplier(paper_robot):
    force = 2 * R_PAPER * paper.LAMBDA_D  # |grad phi| = 2 r on the circle
    ref = PathReference(paper_robot, arc_length_path(paper_robot), _paper_path_s, force=force)
    for t in TIMES:
        p = ref(t)
        assert abs(p.lam[0] - paper.LAMBDA_D) <= 8 * EPS * paper.LAMBDA_D
        assert p.force.tolist() == [force]


def test_the_path_controller_reproduces_the_paper_run(paper_robot):
    """The closed loop with the path reference is the paper's run (0.3 s, 1 kHz)."""
    gains = dict(
        Lambda1=paper.LAMBDA1, Lambda2=paper.LAMBDA2, alpha_bound=paper.ALPHA_BOUND,
        epsilon=paper.EPSILON,
    )  # fmt: skip
    ref = PathReference(paper_robot, arc_length_path(paper_robot), _paper_path_s, force=27.7)
    ref_joint = Reference(paper_robot, lambda t: paper.desired_q1(t), lam=ref(0.0).lam)
    runs = [
        simulate(ref.robot, SlidingModeController(ref.robot, r, **gains), t_final=0.3)
        for r in (ref, ref_joint)
    ]
    assert np.max(np.abs(runs[0].q - runs[1].q)) <= 1e-10
    assert np.max(np.abs(runs[0].lam - runs[1].lam)) <= 1e-8 * np.max(np.abs(runs[1].lam))


def _line_reference(robot, **kwargs):
    path = arc_length_path(robot)
    return PathReference(
        robot, path, lambda t: (0.05 * math.sin(2 * t), 0.1 * math.cos(2 * t),
                                -0.2 * math.sin(2 * t)), **kwargs
    )  # fmt: skip


@pytest.mark.parametrize("which", ["paper", "line"])
def test_the_reference_is_consistent_with_the_constraint(which, paper_robot, line_robot):
    """psi(q_d) = 0, J q_d' = 0, J q_d'' + J' q_d' = 0 to rounding; derivatives by FD."""
    if which == "paper":
        robot = paper_robot
        ref = PathReference(robot, arc_length_path(robot), _paper_path_s, force=5.0)
        times = (0.3, 1.0, 2.2)
    else:
        robot = line_robot
        ref = _line_reference(robot, force=5.0)
        times = (0.1, 0.8, 1.9)
    for t in times:
        p = ref(t)
        J = robot.jacobian(p.q)
        Jn = np.linalg.norm(J)
        assert abs(robot.constraint(p.q)[0]) <= 16 * EPS * Jn
        assert np.max(np.abs(J @ p.dq)) <= 16 * EPS * Jn * np.linalg.norm(p.dq)
        acc = J @ p.ddq + robot.jacobian_dot(p.q, p.dq) @ p.dq
        assert np.max(np.abs(acc)) <= 64 * EPS * Jn * (np.linalg.norm(p.ddq) + 1.0)
        # the tip is on the path: H(q_d) = p(s)
        assert np.allclose(robot.forward_kinematics(p.q), p.p, rtol=0, atol=16 * EPS)
        # central differences of the reference itself (error O(h^2) ~ 1e-8)
        h = 1e-5
        ref_fd = PathReference(robot, ref.path, ref._s, force=5.0, independent=None)
        before, after = ref_fd(t - h), ref_fd(t + h)
        assert np.allclose((after.q - before.q) / (2 * h), p.dq, rtol=0, atol=1e-8)
        assert np.allclose((after.dq - before.dq) / (2 * h), p.ddq, rtol=0, atol=1e-7)


def test_the_redundant_arm_holds_a_joint(line_robot):
    ref = _line_reference(line_robot, lam=2.0)
    assert len(ref.held) == 1
    j = ref.held[0]
    values = {round(float(ref(t).q[j]), 14) for t in (0.0, 0.5, 1.0)}
    assert len(values) == 1
    assert ref(0.5).dq[j] == pytest.approx(0.0, abs=1e-14)


def test_scalars_where_one_coordinate_is_meant(paper_robot):
    path = arc_length_path(paper_robot)
    ref = PathReference(paper_robot, path, 0.2, lam=10.0)  # a constant s: at rest
    p = ref(3.0)
    assert p.dq.tolist() == [0.0, 0.0] and p.ddq.tolist() == [0.0, 0.0]
    assert p.s == 0.2 and p.lam.tolist() == [10.0]
    ref = PathReference(paper_robot, path, lambda t: ([0.1 * t], [0.1], [0.0]), force=lambda t: 3.0)
    assert ref(1.0).force.tolist() == [3.0]


# --------------------------------------------------------------------------- partition


def test_choose_independent_is_the_model_rule(paper_robot, line_robot):
    assert choose_independent(paper_robot, paper.Q0) == paper_robot.independent == (0,)
    assert choose_independent(line_robot, line_robot.operating_point) == line_robot.independent


def test_the_partition_is_chosen_at_the_start_of_the_path(line_robot):
    auto = choose_independent(line_robot, line_robot.operating_point)
    other = next(
        (i, j) for i in range(3) for j in range(i + 1, 3) if (i, j) != tuple(auto)
    )  # a valid but not the best-conditioned partition
    robot = line_robot.with_partition(other)
    ref = _line_reference(robot, lam=1.0)
    assert ref.robot.independent == auto and ref.robot is not robot
    assert _line_reference(robot, lam=1.0, independent=None).robot is robot
    assert _line_reference(robot, lam=1.0, independent=other).robot is robot
    # the two partitions describe the same reference
    a, b = ref(0.7), _line_reference(robot, lam=1.0, independent=None)(0.7)
    assert np.allclose(a.q, b.q, rtol=0, atol=1e-14)
    assert np.allclose(a.ddq, b.ddq, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------- forces


@pytest.mark.parametrize("q", [list(paper.Q0), [0.3, paper.Q0[1]], [1.2, paper.Q0[1]]])
def test_normal_force_matches_statics(paper_robot, q):
    """At rest, u = G - J_H^T (f n): the model's multiplier gives back f (J^T F = tau)."""
    f = 15.0
    p = _tip(q)
    n_out = p / np.linalg.norm(p)  # grad of x^2 + y^2 - r^2 points outward
    u = _gravity(q) - _tip_jacobian(q).T @ (f * n_out)
    ddq, lam = paper_robot.accelerations(q, [0.0, 0.0], u)
    assert np.max(np.abs(ddq)) <= 1e-12
    assert normal_force(paper_robot, q, lam)[0] == pytest.approx(f, rel=1e-13)
    assert np.allclose(contact_force(paper_robot, q, lam), f * n_out, rtol=0, atol=1e-13 * f)
    assert lambda_from_normal_force(paper_robot, q, f)[0] == pytest.approx(lam[0], rel=1e-13)
    assert lambda_from_normal_force(paper_robot, q, f)[0] == pytest.approx(f / (2 * R_PAPER))
    # (33), erratum 16: the joint-space force is (0, -2 l1 l2 sin q2* lambda)
    fj = lam @ paper_robot.jacobian(q)
    assert fj[0] == pytest.approx(0.0, abs=1e-14 * f)
    assert fj[1] == pytest.approx(-2 * L1 * L2 * math.sin(q[1]) * lam[0], rel=1e-14)


@pytest.mark.parametrize("c", [1e-3, 1.0, 250.0, -2.0])
def test_the_normal_force_does_not_depend_on_the_scaling_of_psi(paper_robot, c):
    scaled = _scaled_circle_robot(c)
    q = [0.4, paper.Q0[1]]
    u = [3.0, -1.5]
    _, lam_ref = paper_robot.accelerations(q, [0.1, 0.0], u)
    _, lam = scaled.accelerations(q, [0.1, 0.0], u)
    assert lam[0] == pytest.approx(lam_ref[0] / c, rel=1e-12)  # the multiplier scales
    F_ref = contact_force(paper_robot, q, lam_ref)
    assert np.allclose(contact_force(scaled, q, lam), F_ref, rtol=1e-12, atol=0)
    f_ref = normal_force(paper_robot, q, lam_ref)[0]
    sign = math.copysign(1.0, c)  # c < 0 reverses the normal n
    assert normal_force(scaled, q, lam)[0] == pytest.approx(sign * f_ref, rel=1e-12)
    lam_d = lambda_from_normal_force(scaled, q, math.copysign(10.0, c))
    assert lam_d[0] == pytest.approx(lambda_from_normal_force(paper_robot, q, 10.0)[0] / c)


def test_the_line_normal_is_a_unit_vector(line_robot):
    q = line_robot.operating_point
    N = constraint_normals(line_robot, q)
    a = math.radians(90.0)  # the default line_angle: phi = -sin(a) x + cos(a) y - d
    assert np.allclose(N[0], [-math.sin(a), math.cos(a)], rtol=0, atol=1e-14)
    assert normal_force(line_robot, q, 4.0)[0] == pytest.approx(4.0, rel=1e-14)


def test_the_pinned_tip_has_one_normal_per_constraint(point_robot):
    q = point_robot.operating_point
    N = constraint_normals(point_robot, q)
    assert np.allclose(N, np.eye(2), rtol=0, atol=1e-14)  # phi = (x - x0, y - y0)
    assert normal_force(point_robot, q, [1.0, -2.0]).tolist() == pytest.approx([1.0, -2.0])


# --------------------------------------------------------------------------- errors


def test_errors(paper_robot):
    x, y, dx, dy, mass, g = sp.symbols("x y dx dy mass g")
    no_kinematics = ConstrainedRobot(
        [x, y], [mass], velocities=[dx, dy], kinetic_energy=mass * (dx**2 + dy**2) / 2,
        potential_energy=mass * g * y, constraint=[x - y], constants={g: 9.81},
        operating_point=[0.0, 0.0],
    )  # fmt: skip
    with pytest.raises(ArgumentError, match="without forward kinematics"):
        normal_force(no_kinematics, [0.0, 0.0], 1.0)
    path = arc_length_path(paper_robot)
    with pytest.raises(ArgumentError, match="exactly one"):
        PathReference(paper_robot, path, 0.0)
    with pytest.raises(ArgumentError, match="exactly one"):
        PathReference(paper_robot, path, 0.0, lam=1.0, force=1.0)
    with pytest.raises(ArgumentError):
        PathReference(paper_robot, "circle", 0.0, lam=1.0)
    with pytest.raises(ArgumentError):
        PathReference(paper_robot, path, 0.0, lam=1.0, independent="best")
    with pytest.raises(DimensionError):
        PathReference(paper_robot, path, 0.0, lam=[1.0, 2.0])
    with pytest.raises(DimensionError):
        normal_force(paper_robot, paper.Q0, [1.0, 2.0])
    off = CirclePath([0.0, 0.0], 0.9 * R_PAPER, path.start_angle)  # reachable, not the circle
    with pytest.raises(OffManifoldError, match="off the constraint"):
        PathReference(paper_robot, off, 0.0, lam=1.0)
    far = CirclePath([0.0, 0.0], 3.0 * R_PAPER)  # out of reach
    with pytest.raises(OffManifoldError):
        PathReference(paper_robot, far, 0.0, lam=1.0)
    bad = PathReference(paper_robot, path, lambda t: (0.0, 0.0, 0.0), lam=lambda t: [1.0, 2.0])
    with pytest.raises(DimensionError):
        bad(0.5)
    with pytest.raises(DimensionError):
        PathReference(paper_robot, path, lambda t: (0.0, 0.0), lam=1.0)


def test_the_circle_can_be_followed_for_many_turns(paper_robot):
    # Regression (review of the task-space interface): the inverse kinematics stopped at
    # 8 eps max(l, |p|), below the rounding eps |q1| l of sin/cos at q1 ~ 15 rad, and
    # raised OffManifoldError after ~2.6 turns.  On the circle q2 = q2* stays fixed and
    # the tip angle is q1 + const, so q1(s) = q1(0) + s / r exactly, with r from (29).
    path = arc_length_path(paper_robot)
    speed = 1.0  # m/s: 200 s are 200 / (2 pi r) ~ 23 turns, q1 up to ~ 146 rad
    ref = PathReference(paper_robot, path, lambda t: (speed * t, speed, 0.0), force=20.0)
    for t in np.arange(0.0, 200.0, 0.05):
        p = ref(t)
    q1_exact = paper.Q0[0] + speed * t / R_PAPER
    assert q1_exact > 140.0
    # the angles carry a rounding error of a few eps |q1| per step of the continuation
    assert abs(p.q[0] - q1_exact) <= 1e-12 * q1_exact
    assert abs(p.q[1] - paper.Q0[1]) <= 64 * EPS * q1_exact
    assert abs(paper_robot.constraint(p.q)[0]) <= 64 * EPS * q1_exact * R_PAPER**2
    assert np.allclose(p.force, 20.0, rtol=1e-12, atol=0)


def test_a_jump_along_the_path_longer_than_the_continuation_is_refused(paper_robot):
    # 10 000 steps of l / 20 cover ~ 360 turns of the paper's circle (l = |J_H| ~ 1.6 m):
    # a longer jump from one call to the next could land on the mirror elbow branch.
    path = arc_length_path(paper_robot)
    ref = PathReference(paper_robot, path, lambda t: (t, 1.0, 0.0), force=20.0)
    with pytest.raises(ArgumentError, match="intermediate times"):
        ref(5e4)
    assert ref(500.0).q[1] == pytest.approx(paper.Q0[1], rel=1e-9)  # ~ 57 turns: fine


def test_kinematic_singularity_is_refused():
    robot = three_link_tip_fixed()
    stretched = [0.0, 0.0, 0.0]
    with pytest.raises(SingularPartitionError):
        constraint_normals(robot, stretched)
    with pytest.raises(DimensionError):
        PathReference(three_link_on_line(), LinePath([0.0, 0.0], [0.0, 1.0]), 0.0, lam=1.0,
                      held=[0, 1])  # fmt: skip


@pytest.mark.parametrize("angle_deg", [0.0, 30.0, 145.0])
def test_arc_length_path_finds_lines_at_any_angle(angle_deg):
    a = math.radians(angle_deg)
    path = arc_length_path(three_link_on_line(line_angle=a))
    assert isinstance(path, LinePath)
    # parallel to the model's line direction (cos a, sin a)
    assert abs(path.direction[0] * math.sin(a) - path.direction[1] * math.cos(a)) <= 1e-14


@pytest.mark.parametrize("q2_deg", [30.0, -60.0])
def test_arc_length_path_finds_circles_of_other_arms(q2_deg):
    l1, l2 = 0.7, 0.3
    robot = two_link_on_circle(l1=l1, l2=l2, q2_star=math.radians(q2_deg))
    path = arc_length_path(robot)
    r = math.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * math.cos(math.radians(q2_deg)))  # (29)
    assert isinstance(path, CirclePath)
    assert abs(path.radius - r) <= 16 * EPS * r
    assert np.max(np.abs(path.center)) <= 16 * EPS * r
