"""The numeric linearization at rest and the general n-link arm (sliding.linearization,
sliding.models).

Reference values: the general symbolic Jacobians of the residual
(``sliding.linearization._jacobian_functions``, differentiated at any state, themselves
checked against finite differences in test_linearization.py) evaluated at rest; the
three-link model of :func:`sliding.models.three_link_on_line` (the same arm written for
three links); the defining property ``J L = 0`` of the reduced model and the equilibrium
``G = u0 + J^T lambda0``.
"""

import numpy as np
import pytest

from sliding import design_pd, linearize
from sliding.exceptions import ArgumentError
from sliding.linearization import _jacobian_functions
from sliding.models import planar_arm_on_line, three_link_on_line

LAM0 = {"paper": [10.0], "line": [5.0], "point": [3.0, -2.0]}


@pytest.fixture(scope="module", params=["paper", "line", "point"])
def case(request, paper_robot, line_robot, point_robot):
    robot = {"paper": paper_robot, "line": line_robot, "point": point_robot}[request.param]
    return request.param, robot


def test_rest_kernel_matches_the_general_jacobians_at_rest(case, states):
    """``dG/dq - d(J^T lam)/dq`` is the general ``F_q`` at ``q' = q'' = 0``, ``F_q' = 0``."""
    name, robot = case
    alpha = (robot.nominal * 1.2).tolist()
    full = _jacobian_functions(robot, "full")
    red = _jacobian_functions(robot, "reduced")
    k = robot.n - robot.m
    rng = np.random.default_rng(5)
    for q, _ in states(robot, 3, seed=6):
        lam = rng.standard_normal(robot.m).tolist()
        dG, Hf = robot._f["rest"](q.tolist(), lam, alpha, robot._cl)
        Fq, Fdq, D, J, Hf_full = full(q.tolist(), [0.0] * robot.n, [0.0] * robot.n, lam,
                                      alpha, robot._cl)  # fmt: skip
        scale = np.max(np.abs(Fq)) + np.max(np.abs(Hf))
        np.testing.assert_allclose(dG - Hf, Fq, rtol=0, atol=1e-13 * scale)
        np.testing.assert_allclose(Hf, Hf_full, rtol=0, atol=1e-13 * scale)
        assert np.all(Fdq == 0.0)
        Fq_r, Fv, DL, _, L, _ = red(q.tolist(), [0.0] * k, [0.0] * k, lam, alpha, robot._cl)
        np.testing.assert_allclose(dG - Hf, Fq_r, rtol=0, atol=1e-13 * scale)
        assert np.all(Fv == 0.0)


def test_linearize_is_the_general_jacobians_at_rest(case):
    """Both forms built from the rest kernel equal the ones built from the general
    Jacobians evaluated at the equilibrium."""
    name, robot = case
    lam = LAM0[name]
    for form in ("full", "reduced"):
        sys = linearize(robot, force=lam, form=form, outputs=("q", "dq", "force", "joint_force"))
        n, m = robot.n, robot.m
        q0 = robot.operating_point.tolist()
        p = robot.nominal.tolist()
        if form == "full":
            Fq, _, D, J, Hf = _jacobian_functions(robot, "full")(
                q0, [0.0] * n, [0.0] * n, lam, p, robot._cl
            )
            A_dyn = np.asarray(sys.A)[n : 2 * n, :n]
            E_dyn = np.asarray(sys.E)[n : 2 * n, n : 2 * n]
            np.testing.assert_allclose(A_dyn, -Fq, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(E_dyn, D, rtol=1e-12, atol=1e-12)
        else:
            k = n - m
            Fq, _, DL, J, L, Hf = _jacobian_functions(robot, "reduced")(
                q0, [0.0] * k, [0.0] * k, lam, p, robot._cl
            )
            np.testing.assert_allclose(np.asarray(sys.A)[k:, :k], -Fq @ L, rtol=1e-12,
                                       atol=1e-12)  # fmt: skip
            np.testing.assert_allclose(np.asarray(sys.E)[k:, k : 2 * k], DL, rtol=1e-12,
                                       atol=1e-12)  # fmt: skip


def test_planar_arm_with_three_links_is_the_three_link_arm():
    """Same symbols, same derivation: the cached model is shared and the numbers agree."""
    a = planar_arm_on_line(lengths=(1.0, 0.8, 0.6), masses=(1.0, 0.8, 0.5),
                           operating_point=np.radians([-60.0, 70.0, 40.0]))  # fmt: skip
    b = three_link_on_line()
    assert a.symbolic is b.symbolic
    q = b.operating_point
    np.testing.assert_allclose(a.inertia(q), b.inertia(q), rtol=1e-15)
    np.testing.assert_allclose(a.constraint(q), b.constraint(q), atol=1e-15)


def test_planar_arm_four_links_design_is_numeric():
    """A four-link arm: the linearization holds the equilibrium, J L = 0, and the PD
    design places the requested poles (all numeric after the construction)."""
    robot = planar_arm_on_line(lengths=(1.0, 0.8, 0.6, 0.5), masses=(1.0, 0.8, 0.5, 0.4))
    assert (robot.n, robot.m) == (4, 1)
    q0 = robot.operating_point
    np.testing.assert_allclose(robot.jacobian(q0) @ robot.L(q0), 0.0, atol=1e-14)
    poles = -10.0 * np.arange(1.0, 7.0)
    pd = design_pd(
        robot, force=5.0, motion_poles=poles, force_poles=[-70.0]
    )  # apart from -50: a double pole is sqrt(eps)-sensitive
    got = np.sort(pd.poles.real)
    np.testing.assert_allclose(got, np.sort(np.r_[poles, -70.0]), rtol=1e-8)
    eq = pd.equilibrium
    np.testing.assert_allclose(
        robot.gravity(eq.q), eq.u + robot.jacobian(eq.q).T @ eq.lam, atol=1e-12
    )


def test_planar_arm_needs_two_links():
    with pytest.raises(ArgumentError):
        planar_arm_on_line(lengths=(1.0,), masses=(1.0,), operating_point=(0.3,))
    with pytest.raises(ArgumentError):
        planar_arm_on_line(lengths=5)
