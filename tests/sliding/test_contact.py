"""The compliant one-sided contact of ``simulate`` (sliding.contact).

References of the checks: the contact law itself (``lambda = max(0, k delta + d delta')``
for ``delta = -psi > 0``, zero otherwise: the docstring of :class:`Compliant`), its static
equilibrium (a held arm at rest: ``lambda = k delta``, Hooke's law), and the rigid DAE of
sliding.plant as the stiff limit ``k -> infinity`` (singular perturbation: Tikhonov; the
observed order is measured on the paper's controller and arm, Section IV of the seed
paper).
"""

import math

import numpy as np
import pytest

from sliding import paper
from sliding.contact import Compliant
from sliding.exceptions import ArgumentError, DimensionError
from sliding.plant import OpenLoop, simulate


@pytest.fixture(scope="module")
def robot():
    return paper.robot()


def _hold(robot, lam):
    q0 = robot.operating_point
    return robot.gravity(q0) - robot.jacobian(q0).T @ np.atleast_1d(lam)


def test_force_law():
    c = Compliant(stiffness=[100.0, 50.0], damping=[2.0, 0.0])
    psi = np.array([-0.1, 0.2])
    np.testing.assert_allclose(c.force(psi, [1.0, -5.0]), [8.0, 0.0])
    np.testing.assert_allclose(c.force([-0.1, -0.1], [10.0, 0.0]), [0.0, 5.0])  # no pulling
    np.testing.assert_allclose(c.guard([-0.1, -0.1], [10.0, 0.0]), [-10.0, 0.1])


def test_critical_damping_gives_a_double_real_root(robot):
    c = Compliant.critically_damped(robot, 1e6)
    q = robot.operating_point
    D, J = robot.inertia(q), robot.jacobian(q)
    m_eff = 1.0 / (J @ np.linalg.solve(D, J.T)).item()
    # m_eff s^2 + d s + k = 0 has the discriminant d^2 - 4 m_eff k = 0
    assert math.isclose(c.damping**2, 4.0 * m_eff * c.stiffness, rel_tol=1e-12)


def test_force_never_negative_under_the_paper_controller(robot):
    res = paper.run(t_final=0.3, contact=Compliant.critically_damped(robot, 1e5))
    assert res.info["contact"] == "compliant"
    assert np.all(res.lam >= 0.0) and np.all(res.lam_measured >= 0.0)
    assert np.all(res.psi <= 0.0)  # pressed into the disc all along (lambda_d = 10)
    # tracking as in the rigid run (same controller, nearly rigid contact)
    rigid = paper.run(t_final=0.3)
    assert abs(res.metrics.max_tracking_error[0] - rigid.metrics.max_tracking_error[0]) < 1e-3


def test_static_contact_obeys_hookes_law(robot):
    k = 1e5
    c = Compliant.critically_damped(robot, k)
    res = simulate(robot, OpenLoop(_hold(robot, 10.0)), t_final=0.1, contact=c, rtol=1e-10)
    # after the impact layer the arm rests: lambda = k delta with delta = -psi
    tail = slice(-20, None)
    np.testing.assert_allclose(res.lam[tail, 0], -k * res.psi[tail, 0], rtol=1e-6)
    np.testing.assert_allclose(res.lam[tail, 0], 10.0, rtol=1e-3)
    # the controller reads the contact force of the state (no algebraic loop)
    np.testing.assert_array_equal(res.lam_measured[1:], res.lam[1:])


def test_loss_and_reestablishment_of_contact(robot):
    hold, pull = _hold(robot, 10.0), _hold(robot, -3.0)  # pull: 3 units of lambda outwards

    def torque(t):
        return pull if 0.05 <= t < 0.07 else hold

    c = Compliant.critically_damped(robot, 1e5, ratio=0.5)
    res = simulate(robot, OpenLoop(torque), t_final=0.2, contact=c)
    t, lam, psi = res.t, res.lam[:, 0], res.psi[:, 0]
    assert np.all(lam >= 0.0)
    off = (t > 0.055) & (t < 0.075)
    assert np.all(lam[off] == 0.0) and np.all(psi[off] > 0.0)  # lifted off the disc
    assert np.all(lam[(t > 0.03) & (t < 0.05)] > 9.0)  # pressed before
    again = t > 0.15
    assert np.all(lam[again] > 9.0) and np.all(psi[again] < 0.0)  # and after
    assert res.info["contact_switches"] >= 2


def test_start_off_the_surface(robot):
    """A compliant contact accepts a start off the manifold: no force until it touches."""
    q0 = np.array(robot.operating_point) + [0.0, -0.01]
    c = Compliant(stiffness=1e5, damping=100.0)
    res = simulate(robot, OpenLoop(_hold(robot, 10.0)), t_final=0.05, q0=q0, contact=c)
    assert res.psi[0, 0] > 0.0 and res.lam[0, 0] == 0.0
    assert np.all(res.lam >= 0.0)


def test_compliant_contact_converges_to_the_rigid_dae(robot):
    """The stiff limit, measured with the paper's controller on the paper's arm.

    Observed (T = 0.2 s, rtol 1e-10): the largest difference of the tracking error
    1e-6 ... 1e-8 falls 3.1e-5, 2.1e-7, 2.1e-8 rad (orders 2.2 and 1.0 per decade of k),
    of the force the controller reads 0.62, 1.2e-3, 2.3e-6 (order 2.7 and 2.7).  Up to
    ``k ~ 1e7`` the contact's time constant ``1 / sqrt(k / m_eff)`` is not short against
    the 1 ms sample, and the error falls faster than any power (the transient left at the
    next sample is ``~ exp(-sqrt(k / m_eff) Ts)``); beyond it the quasi-static penetration
    ``delta = lambda / k`` is left and the order is 1 (the ``1/k`` of singular
    perturbation).
    """
    T, tol = 0.2, dict(rtol=1e-10, atol=1e-12)
    rigid = paper.run(t_final=T, **tol)
    eq, ef = [], []
    ks = [1e6, 1e7, 1e8]
    for k in ks:
        res = paper.run(t_final=T, contact=Compliant.critically_damped(robot, k), **tol)
        eq.append(np.max(np.abs(res.motion_error[:, 0] - rigid.motion_error[:, 0])))
        ef.append(np.max(np.abs(res.lam_measured[1:] - rigid.lam_measured[1:])))
    order_q = np.log10(np.array(eq[:-1]) / np.array(eq[1:]))
    order_f = np.log10(np.array(ef[:-1]) / np.array(ef[1:]))
    assert order_q[0] > 1.5  # faster than 1/k before the stiff regime (2.2)
    assert 0.8 < order_q[1] < 1.3  # 1/k in it (1.0)
    assert np.all(order_f > 1.0)  # (2.7, 2.7)
    assert eq[-1] < 1e-7 and ef[-1] < 1e-5 * paper.LAMBDA_D


def test_contact_errors(robot):
    with pytest.raises(ArgumentError):
        Compliant(stiffness=0.0)
    with pytest.raises(ArgumentError):
        Compliant(stiffness=1.0, damping=-1.0)
    with pytest.raises(ArgumentError):
        Compliant(stiffness="stiff")
    ctrl = OpenLoop(_hold(robot, 10.0))
    with pytest.raises(DimensionError):
        simulate(robot, ctrl, t_final=0.01, contact=Compliant(stiffness=[1.0, 2.0]))
    with pytest.raises(ArgumentError, match="method"):
        simulate(robot, ctrl, t_final=0.01, contact=Compliant(1e4), method="dopri5")
    with pytest.raises(ArgumentError, match="contact"):
        simulate(robot, ctrl, t_final=0.01, contact={"stiffness": 1e4})
