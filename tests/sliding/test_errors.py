"""Bad input gets a clear, typed error from sliding.exceptions."""

import math

import numpy as np
import pytest
import sympy as sp
from numpy.linalg import LinAlgError

import descriptor as ds
from sliding import (
    ClosedLoop,
    ConstrainedRobot,
    ForceLoopSlidingController,
    OpenLoop,
    PDController,
    Reference,
    SlidingModeController,
    design_pd,
    equilibrium,
    feedback_analysis,
    filtered_loop_poles,
    linearize,
    paper,
    sampled_force_loop_gain,
    simulate,
)
from sliding.exceptions import (
    ArgumentError,
    DimensionError,
    ModelError,
    NonFiniteError,
    OffManifoldError,
    ParameterLinearityError,
    SingularPartitionError,
    SlidingError,
)
from sliding.models import paper_parameters, three_link_on_line, two_link_on_circle
from sliding.study import design_metrics

x, y, dx, dy, m, k, g = sp.symbols("x y dx dy m k g")
T = m * (dx**2 + dy**2) / 2


def _robot(**kw):
    args = dict(
        velocities=[dx, dy],
        kinetic_energy=T,
        potential_energy=m * g * y,
        constraint=[x - y],
        constants={g: 9.81},
        operating_point=[0.0, 0.0],
    )
    args.update(kw)
    params = args.pop("parameters", [m])
    return ConstrainedRobot([x, y], params, **args)


def test_errors_are_value_or_linalg_errors():
    assert issubclass(OffManifoldError, ValueError) and issubclass(OffManifoldError, SlidingError)
    assert issubclass(SingularPartitionError, LinAlgError)
    assert issubclass(ParameterLinearityError, ModelError)


def test_operating_point_off_the_manifold():
    with pytest.raises(OffManifoldError, match=r"off the constraint manifold: \|psi\(q\)\|") as e:
        _robot(operating_point=[0.0, 0.5])
    assert e.value.residual == pytest.approx(0.5)
    with pytest.raises(OffManifoldError):
        two_link_on_circle(q2_star=1.0).check_on_manifold([0.0, 1.2])


def test_wrong_dimensions():
    with pytest.raises(DimensionError, match="operating_point must be a vector of length 2"):
        _robot(operating_point=[0.0, 0.0, 0.0])
    with pytest.raises(DimensionError, match="n - m = 1"):
        _robot(independent=[0, 1])
    with pytest.raises(ArgumentError, match="distinct indices"):
        two_link_on_circle(independent=[5])
    with pytest.raises(DimensionError, match="nominal"):
        _robot(nominal=[1.0, 2.0])
    robot = two_link_on_circle()
    with pytest.raises(DimensionError, match="dq must be a vector of length 2"):
        robot.bias([0.0, 1.0], [0.0])
    with pytest.raises(NonFiniteError):
        robot.inertia([np.nan, 1.0])
    with pytest.raises(ModelError, match="need 1 <= m < n"):
        _robot(constraint=[x - y, x + y - 1])


def test_singular_J2():
    """The paper's arm with q2 independent: J2 = dpsi/dq1 = 0 identically."""
    with pytest.raises(SingularPartitionError, match=r"J2 \(columns \(0,\)") as e:
        two_link_on_circle(independent=[1])
    assert e.value.dependent == (0,)
    robot = two_link_on_circle()
    with pytest.raises(SingularPartitionError):
        robot.L([0.3, 0.0])  # q2 = 0: the arm is stretched, J = 0


def test_rank_deficient_constraints_at_the_operating_point():
    z, dz = sp.symbols("z dz")
    with pytest.raises(SingularPartitionError, match="rank 1 < m = 2"):
        ConstrainedRobot(
            [x, y, z],
            [m],
            velocities=[dx, dy, dz],
            kinetic_energy=m * (dx**2 + dy**2 + dz**2) / 2,
            constraint=[x - y, 2 * x - 2 * y],
            operating_point=[0.0, 0.0, 0.0],
        )


@pytest.mark.parametrize("q2_star", [0.0, 1e-12, math.pi, math.pi - 1e-9, 2 * math.pi, -math.pi])
def test_the_paper_arm_stretched_or_folded_has_no_contact(q2_star):
    """(29): r^2 = l1^2 + l2^2 + 2 l1 l2 cos q2*; J = [0, -2 l1 l2 sin q2] (Sec. IV, (28)).

    With cos q2* = +-1 to rounding, r is the reach l1 + l2 (|l1 - l2|) of the stretched
    (folded) arm and J = 0 on the circle.  Regression: only q2* = 0.0 raised before; at
    pi the rank test was relative to ||J(q0)|| ~ 1e-16 itself.
    """
    with pytest.raises(SingularPartitionError, match="stretched|folded"):
        paper.robot(q2_star=q2_star)


def test_a_nearly_stretched_paper_arm_is_still_a_model():
    # |sin q2*| = 1e-6 is far above rounding: J = 1.6e-6 is a (badly scaled) full rank
    robot = paper.robot(q2_star=1e-6)
    J = robot.jacobian(robot.operating_point)
    assert J[0, 1] == pytest.approx(-2 * 1.0 * 0.8 * math.sin(1e-6), rel=1e-9)


def test_rank_of_J_is_relative_to_the_geometry_not_to_J_at_the_operating_point():
    # psi = 1 + cos y vanishes at y = pi with J = [0, -sin pi] ~ 1.2e-16: rank 0 relative
    # to the size |J| ~ 1 that the same constraint has a radian away
    with pytest.raises(SingularPartitionError, match="rank 0 < m = 1"):
        _robot(constraint=[1 + sp.cos(y)], operating_point=[0.0, math.pi])
    # the same constraint at a regular point is accepted (J = [0, -1] at y = pi / 2 of
    # psi = cos y)
    assert _robot(constraint=[sp.cos(y)], operating_point=[0.0, math.pi / 2]).dependent == (1,)


def test_dynamics_not_linear_in_the_parameters():
    with pytest.raises(ParameterLinearityError, match="not linear in the parameter m") as e:
        _robot(kinetic_energy=m**2 * (dx**2 + dy**2) / 2)
    assert e.value.parameter == "m" and e.value.term.startswith("D[")
    with pytest.raises(ParameterLinearityError, match="does not depend on the parameters"):
        _robot(potential_energy=m * g * y + y**2)
    with pytest.raises(ParameterLinearityError):
        _robot(potential_energy=sp.sin(k) * y, parameters=[m, k])


def test_malformed_descriptions():
    with pytest.raises(ModelError, match="quadratic form"):
        _robot(kinetic_energy=m * (dx**2 + dy**3))
    with pytest.raises(ModelError, match="symbols without a role"):
        _robot(potential_energy=m * g * y * sp.Symbol("h"))
    with pytest.raises(ModelError, match="exactly one of kinetic_energy and inertia"):
        _robot(inertia=sp.eye(2))
    with pytest.raises(ModelError, match="symmetric"):
        ConstrainedRobot(
            [x, y], [m], inertia=sp.Matrix([[m, m], [0, m]]), constraint=[x - y],
            operating_point=[0, 0],
        )  # fmt: skip
    with pytest.raises(ModelError, match="needs the velocity symbols"):
        ConstrainedRobot([x, y], [m], kinetic_energy=T, constraint=[x - y], operating_point=[0, 0])
    with pytest.raises(ModelError, match="two roles"):
        _robot(parameters=[m, x])
    with pytest.raises(ModelError, match="sympy symbols"):
        ConstrainedRobot(["x", "y"], [m], inertia=sp.eye(2), constraint=[x - y])
    with pytest.raises(ArgumentError, match="operating_point .* or independent"):
        _robot(operating_point=None)


def test_reference_and_complete_errors():
    robot = two_link_on_circle()
    with pytest.raises(ArgumentError, match="callable"):
        Reference(robot, [0.0], lam=1.0)
    with pytest.raises(DimensionError, match="lam"):
        Reference(robot, lambda t: ([0.0], [0.0], [0.0]), lam=[1.0, 2.0])
    # the circle of radius r > l1 + l2 is out of reach: no point of the manifold
    far = ConstrainedRobot(
        list(robot.symbolic.q),
        list(robot.parameters),
        inertia=robot.symbolic.D,
        constraint=[robot.symbolic.psi[0] + 10],
        constants=robot.constants,
        independent=[0],
    )
    with pytest.raises(OffManifoldError, match="no point of the manifold"):
        far.complete([0.0], guess=[0.0, 1.0])


class _Fixtures:
    """The objects the bad calls are made with (built once)."""

    def __init__(self, robot):
        self.robot = robot
        self.ref = paper.reference(robot)
        self.ctrl = paper.controller(robot)
        self.pd = design_pd(robot, force=10.0, motion_poles=[-30, -60], force_poles=[-50])
        self.full = linearize(robot, force=10.0, form="full")
        self.smc = dict(Lambda1=1.0, Lambda2=1.0, alpha_bound=[1.0, 1.0, 1.0])


#: One bad argument per public entry point: (call, error type, message fragment).
BAD_CALLS = {
    "simulate robot": (lambda f: simulate(None, f.ctrl, t_final=0.1), ArgumentError, "Constr"),
    "ClosedLoop robot": (lambda f: ClosedLoop("arm", f.ctrl), ArgumentError, "ConstrainedRobot"),
    "ClosedLoop state": (
        lambda f: ClosedLoop(f.robot, f.ctrl)(0.0, [0.0, 1.0, 0.0]),
        DimensionError,
        "5 entries",
    ),
    "Reference robot": (lambda f: Reference(None, len, lam=1.0), ArgumentError, "Constrained"),
    "Reference motion": (
        lambda f: Reference(f.robot, lambda t: 1.0, lam=1.0)(0.0),
        DimensionError,
        "motion",
    ),
    "SMC reference": (
        lambda f: SlidingModeController(f.robot, None, **f.smc),
        ArgumentError,
        "Reference",
    ),
    "SMC epsilon": (
        lambda f: SlidingModeController(f.robot, f.ref, epsilon="x", **f.smc),
        ArgumentError,
        "epsilon",
    ),
    "OpenLoop text": (lambda f: OpenLoop("abc"), ArgumentError, "torque"),
    "OpenLoop inf": (lambda f: OpenLoop([1.0, np.inf]), NonFiniteError, "torque"),
    "linearize robot": (lambda f: linearize(None, force=1.0), ArgumentError, "ConstrainedRobot"),
    "equilibrium limit": (
        lambda f: equilibrium(f.robot, force=10.0, torque_limit="a"),
        ArgumentError,
        "torque_limit",
    ),
    "check_on_manifold tol": (
        lambda f: f.robot.check_on_manifold(f.robot.operating_point, tol="x"),
        ArgumentError,
        "tol",
    ),
    "feedback_analysis sys": (lambda f: feedback_analysis(f.robot), ArgumentError, "Descriptor"),
    "feedback_analysis trials": (
        lambda f: feedback_analysis(f.full, random_trials=-1),
        ArgumentError,
        "random_trials",
    ),
    "design_pd text poles": (
        lambda f: design_pd(f.robot, force=10.0, motion_poles="ab", force_poles=[-5]),
        ArgumentError,
        "motion_poles",
    ),
    "design_pd nan poles": (
        lambda f: design_pd(f.robot, force=10.0, motion_poles=[np.nan, -1], force_poles=[-5]),
        NonFiniteError,
        "motion_poles",
    ),
    "design_pd full form": (
        lambda f: design_pd(
            f.robot, force=10.0, motion_poles=[-1, -2], force_poles=[-5], form="full"
        ),
        ds.InfeasiblePlacementError,
        "rank",
    ),
    "PDController design": (
        lambda f: PDController(None, f.robot, f.ref),
        ArgumentError,
        "ForceMotionPD",
    ),
    "filtered_loop_poles system": (
        lambda f: filtered_loop_poles(f.pd, 0.04, system=f.full),
        DimensionError,
        "states",
    ),
    "filtered_loop_poles tau": (lambda f: filtered_loop_poles(f.pd, "x"), ArgumentError, "tau"),
    "sampled_force_loop_gain alpha": (
        lambda f: sampled_force_loop_gain(f.pd, 0.04, alpha=[1, 1, 1]),
        ArgumentError,
        "robot",
    ),
    "ForceLoop smc": (lambda f: ForceLoopSlidingController(None, k_f=1.0), ArgumentError, "smc"),
    "ForceLoop k_f": (
        lambda f: ForceLoopSlidingController(f.ctrl, k_f=-1.0),
        ArgumentError,
        "k_f",
    ),
    "paper_parameters": (lambda f: paper_parameters(-1.0, 0.8, 0.3, 0.5), ArgumentError, "l1"),
    "two_link_on_circle": (lambda f: two_link_on_circle(l2=0.0), ArgumentError, "l2"),
    "three_link_on_line": (
        lambda f: three_link_on_line(line_angle="up"),
        ArgumentError,
        "line_angle",
    ),
    "paper.desired_q1": (lambda f: paper.desired_q1("now"), ArgumentError, "t must be"),
    "paper.reference": (
        lambda f: paper.reference(three_link_on_line()),
        DimensionError,
        "two-joint",
    ),
    "paper.slow_mode": (lambda f: paper.slow_mode(t=1.0), ArgumentError, "constant only"),
    "paper.robustness": (
        lambda f: paper.robustness(1.5, t_final=0.01),
        ArgumentError,
        "fraction",
    ),
    "paper.figures": (lambda f: paper.figures(None), ArgumentError, "SimulationResult"),
    "paper.comparison": (lambda f: paper.comparison({"sgn": None}), ArgumentError, "keys"),
    "design_metrics": (
        lambda f: design_metrics("run", f.robot),
        ArgumentError,
        "SimulationResult",
    ),
}


@pytest.fixture(scope="module")
def objects(paper_robot):
    return _Fixtures(paper_robot)


@pytest.mark.parametrize("case", sorted(BAD_CALLS))
def test_every_entry_point_gives_a_typed_error(objects, case):
    """One bad argument per public function: a typed error whose message names it."""
    call, error, fragment = BAD_CALLS[case]
    assert issubclass(error, (SlidingError, ds.DescriptorError))
    with pytest.raises(error, match=fragment):
        call(objects)


def test_the_controller_call_accepts_lists_and_checks_lengths():
    """Regression (review): lists raised AttributeError ('list' has no 'tolist'), a z or
    lambda of the wrong length 'too many values to unpack', a string time a bare
    ValueError."""
    ctrl = paper.controller(paper.robot())
    q0 = ctrl.robot.operating_point
    u_arrays = ctrl(0.0, q0, np.zeros(2), np.zeros(1), np.zeros(1))
    # the same numbers as lists, scalars for the length-1 vectors, an integer time
    assert ctrl(0, list(q0), [0, 0], [0.0], [0.0]).tolist() == u_arrays.tolist()
    assert ctrl(0.0, q0, (0.0, 0.0), 0.0, 0.0).tolist() == u_arrays.tolist()
    assert ctrl.state_derivative(0.0, list(q0), [0, 0], [0.0], [0.0]).shape == (1,)
    for bad, name in (
        ((q0, np.zeros(2), np.zeros(3), np.zeros(1)), "lam"),
        ((q0, np.zeros(2), np.zeros(1), np.zeros(3)), "z"),
        ((q0[:1], np.zeros(2), np.zeros(1), np.zeros(1)), "q"),
        ((q0, np.zeros((2, 1)), np.zeros(1), np.zeros(1)), "dq"),
    ):
        with pytest.raises(DimensionError, match=f"^{name} must be a vector of length"):
            ctrl(0.0, *bad)
        with pytest.raises(DimensionError, match=f"^{name} must be a vector of length"):
            ctrl.evaluate(0.0, *bad)
    with pytest.raises(ArgumentError, match="t must be a real number"):
        ctrl("a", q0, np.zeros(2), [0.0], [0.0])
    with pytest.raises(ArgumentError, match="t must be a real number"):
        ctrl.evaluate("a", q0, np.zeros(2), [0.0], [0.0])
    with pytest.raises(ArgumentError, match="dq must be a real vector"):
        ctrl.update(0.0, q0, ["x", 1.0], [0.0], [0.0])
