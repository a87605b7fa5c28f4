"""Actuator, sensor and friction models of ``simulate`` (sliding.hardware).

References of the checks: the models' own definitions (docstrings of
:mod:`sliding.hardware`: saturation ``clip``, slew ``rate_limit * Ts``, encoder step
``2 pi / counts``, the first-order lag ``lam_f = lam (1 - exp(-t / tau))`` for a constant
force, white Gaussian noise of the stated std, a delay of whole samples), the energy
balance of a frictional mechanical system (``dE/dt = q'^T tau_f`` for a constraint that
does no work), and a static configuration held by the exact torque ``u = G - J^T lambda*``
(``q'' = 0``, ``lambda = lambda*``: the equations of motion of sliding.model).
"""

import math

import numpy as np
import pytest

from sliding import paper
from sliding.exceptions import ArgumentError, DimensionError
from sliding.hardware import REALISTIC, Actuator, Friction, Sensors
from sliding.models import two_link_on_circle
from sliding.plant import OpenLoop, simulate

TS = 1e-3
LAM_STAR = 10.0


@pytest.fixture(scope="module")
def robot():
    return paper.robot()


@pytest.fixture(scope="module")
def free_robot():
    return two_link_on_circle(g=0.0)


def _hold(robot, lam=LAM_STAR):
    """The torque that holds the arm at rest at its operating point with ``lambda = lam``."""
    q0 = robot.operating_point
    return robot.gravity(q0) - robot.jacobian(q0).T @ np.atleast_1d(lam)


class Spy:
    """An open-loop controller that records what it reads."""

    n_states = 0
    feedthrough = frozenset()

    def __init__(self, torque):
        self.torque = torque
        self.seen = []

    def initial_state(self, t0, q0, dq0):
        return np.zeros(0)

    def output(self, t, q, dq, lam, z, ddq=None):
        self.seen.append((t, np.array(q), np.array(dq), np.array(lam)))
        return np.asarray(self.torque(t), dtype=float)

    def state_derivative(self, t, q, dq, lam, z, ddq=None):
        return np.zeros(0)


# ------------------------------------------------------------------ defaults and ideal


def test_default_result_has_commanded_equal_applied():
    res = paper.run(t_final=0.05)
    np.testing.assert_array_equal(res.u_commanded, res.u)
    np.testing.assert_array_equal(res.q_measured, res.q)
    assert "contact" not in res.info  # the ideal loop ran


def test_ideal_hardware_records_reproduce_the_ideal_loop():
    """All-zero options run the hardware loop; it must give the ideal loop's numbers."""
    base = paper.run(t_final=0.2)
    res = paper.run(t_final=0.2, actuator=Actuator(), sensors=Sensors(), friction=Friction())
    assert res.info["contact"] == "rigid"
    for name in ("q", "dq", "u", "lam", "lam_measured"):
        a, b = getattr(res, name), getattr(base, name)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * (1.0 + np.max(np.abs(b))))


# ------------------------------------------------------------------ actuator


def test_saturation_caps_the_applied_torque_and_passes_smaller_commands(robot):
    limit = np.array([9.0, 21.0])  # below the paper run's peaks (10.1 and 22.4 N m)
    res = paper.run(t_final=0.5, actuator=Actuator(torque_limit=limit.tolist()))
    u, uc = res.u, res.u_commanded
    assert np.all(np.abs(u) <= limit)
    below = np.abs(uc) <= limit
    np.testing.assert_array_equal(u[below], uc[below])
    above = ~below
    assert above.any(), "the test must saturate somewhere"
    np.testing.assert_array_equal(u[above], (np.sign(uc) * limit)[above])


def test_rate_limit_slews_a_step_by_rate_times_ts(free_robot):
    rate = np.array([1000.0, 2000.0])  # 1 and 2 N m per sample
    step = np.array([5.0, -3.0])
    ctrl = OpenLoop(lambda t: step if t > 0.0095 else np.zeros(2))
    res = simulate(free_robot, ctrl, t_final=0.03, actuator=Actuator(rate_limit=rate.tolist()))
    du = np.diff(res.u, axis=0)
    assert np.all(np.abs(du) <= rate * TS * (1 + 1e-12))
    k0 = 10  # first sample of the step (t = 0.010)
    np.testing.assert_allclose(res.u[k0 : k0 + 5, 0], [1.0, 2.0, 3.0, 4.0, 5.0], rtol=1e-12)
    np.testing.assert_allclose(res.u[k0 : k0 + 2, 1], [-2.0, -3.0], rtol=1e-12)
    np.testing.assert_array_equal(res.u[k0 + 5 :], res.u_commanded[k0 + 5 :])


def test_actuator_apply_is_rate_then_saturation():
    act = Actuator(torque_limit=2.0, rate_limit=10.0)
    out = act.apply(np.array([5.0, -5.0, 1.9]), np.array([1.5, -1.5, 1.9]), 0.1)
    np.testing.assert_allclose(out, [2.0, -2.0, 1.9])


# ------------------------------------------------------------------ encoders


def test_encoder_reading_is_a_whole_number_of_counts(free_robot):
    counts = 1000
    delta = 2.0 * math.pi / counts
    spy = Spy(lambda t: [0.5, 0.0])
    res = simulate(free_robot, spy, t_final=0.3, sensors=Sensors(encoder_counts=counts))
    qm = res.q_measured
    ticks = qm / delta
    np.testing.assert_allclose(ticks, np.round(ticks), rtol=0, atol=1e-9)
    assert np.all(np.abs(qm - res.q) <= delta / 2 * (1 + 1e-12))
    jumps = np.round(np.diff(qm[:, 0]) / delta)
    assert np.any(jumps != 0) and np.all(jumps >= 0)  # the shoulder turns one way
    # the velocity read is the backward difference of the read angles (dq0 first)
    np.testing.assert_allclose(res.dq_measured[1:], np.diff(qm, axis=0) / TS, rtol=1e-12, atol=0)
    np.testing.assert_array_equal(res.dq_measured[0], np.zeros(2))
    # ... and it is what the controller saw
    seen_q = np.array([s[1] for s in spy.seen[1:]])  # the first call is simulate's shape check
    np.testing.assert_array_equal(seen_q, qm)


def test_exact_velocity_keeps_the_quantized_angles(free_robot):
    res = simulate(
        free_robot,
        OpenLoop([0.5, 0.0]),
        t_final=0.05,
        sensors=Sensors(encoder_counts=4096, velocity="exact"),
    )
    np.testing.assert_array_equal(res.dq_measured, res.dq)
    assert not np.array_equal(res.q_measured, res.q)


# ------------------------------------------------------------------ force sensor


def test_force_noise_is_seeded_and_of_the_stated_std(robot):
    sigma, bias, N = 0.05, 0.2, 2000
    sens = Sensors(force_noise=sigma, force_bias=bias, seed=7)
    ctrl = OpenLoop(_hold(robot))
    res = simulate(robot, ctrl, t_final=N * TS, sensors=sens)
    np.testing.assert_allclose(res.lam, LAM_STAR, rtol=1e-9)  # the arm is held at rest
    w = (res.lam_measured[1:, 0] - LAM_STAR - bias) / sigma
    # exactly the generator's draws (row k draws m = 1 value)
    draws = np.random.default_rng(7).standard_normal(N + 1)
    np.testing.assert_allclose(w, draws[1:], rtol=0, atol=1e-7)
    # statistics: the sample std of N standard normals has relative spread 1/sqrt(2N)
    assert abs(np.std(w) - 1.0) < 4.0 / math.sqrt(2 * N)
    assert abs(np.mean(w)) < 4.0 / math.sqrt(N)
    again = simulate(robot, ctrl, t_final=N * TS, sensors=sens)
    np.testing.assert_array_equal(again.lam_measured, res.lam_measured)
    other = simulate(robot, ctrl, t_final=N * TS, sensors=Sensors(force_noise=sigma, seed=8))
    assert not np.allclose(other.lam_measured[1:], res.lam_measured[1:] - bias)


def test_force_lag_is_a_first_order_step_response(robot):
    tau, bias = 5e-3, -0.1
    res = simulate(
        robot,
        OpenLoop(_hold(robot)),
        t_final=0.03,
        sensors=Sensors(force_lag=tau, force_bias=bias),
        lam0_measured=[0.0],
    )
    expected = LAM_STAR * (1.0 - np.exp(-res.t / tau)) + bias
    np.testing.assert_allclose(res.lam_measured[:, 0], expected, rtol=0, atol=1e-6 * LAM_STAR)


# ------------------------------------------------------------------ delay


@pytest.mark.parametrize("d", [1, 3])
def test_delay_shifts_the_command_by_whole_samples(free_robot, d):
    ctrl = OpenLoop(lambda t: [math.sin(50.0 * t), t])
    res = simulate(free_robot, ctrl, t_final=0.05, sensors=Sensors(delay_samples=d))
    uc, u = res.u_commanded, res.u
    np.testing.assert_array_equal(u[d:], uc[:-d])
    np.testing.assert_array_equal(u[:d], np.repeat(uc[:1], d, axis=0))


def test_delay_in_seconds(free_robot):
    ctrl = OpenLoop(lambda t: [math.sin(50.0 * t), t])
    whole = simulate(free_robot, ctrl, t_final=0.05, sensors=Sensors(delay=2e-3))
    np.testing.assert_array_equal(whole.u[2:], whole.u_commanded[:-2])
    part = simulate(free_robot, ctrl, t_final=0.05, sensors=Sensors(delay=2.5e-3))
    assert part.info["delay_samples"] == 2 and math.isclose(part.info["delay_fraction"], 5e-4)
    # at t_k^+ the drive still holds its previous value: the command of three samples ago
    np.testing.assert_array_equal(part.u[3:], part.u_commanded[:-3])
    three = simulate(free_robot, ctrl, t_final=0.05, sensors=Sensors(delay_samples=3))
    # ... but for half of each interval the plant already has the newer one
    assert np.max(np.abs(part.q - three.q)) > 1e-9
    assert np.max(np.abs(part.q - whole.q)) > 1e-9


# ------------------------------------------------------------------ friction


def _power(fric, dq):
    fc, fv, w = fric.coefficients(dq.shape[1])
    return np.sum(fc * np.tanh(dq / w) * dq + fv * dq**2, axis=1)


def test_friction_dissipates_the_energy_it_should(free_robot):
    dq0 = [1.0, 0.0]  # J = [0, -2 l1 l2 sin q2]: the shoulder moves along the circle
    kw = dict(t_final=0.5, dq0=dq0, rtol=1e-10, atol=1e-12)
    free = simulate(free_robot, OpenLoop([0.0, 0.0]), **kw)
    E_free = np.array([sum(free_robot.energy(q, v)) for q, v in zip(free.q, free.dq, strict=True)])
    assert np.ptp(E_free) < 1e-8 * E_free[0]
    fric = Friction(coulomb=0.05, viscous=0.02, width=0.01)
    res = simulate(free_robot, OpenLoop([0.0, 0.0]), friction=fric, **kw)
    E = np.array([sum(free_robot.energy(q, v)) for q, v in zip(res.q, res.dq, strict=True)])
    assert np.all(np.diff(E) < 0)
    P = _power(fric, res.dq)
    dissipated = np.sum(0.5 * (P[1:] + P[:-1]) * np.diff(res.t))  # trapezoid, O(Ts^2)
    assert abs((E[0] - E[-1]) - dissipated) < 1e-4 * dissipated
    assert (E[0] - E[-1]) > 0.01 * E[0]


def test_friction_torque_opposes_the_motion():
    rng = np.random.default_rng(0)
    fric = Friction(coulomb=[0.3, 0.1], viscous=[0.1, 0.0], width=[1e-2, 1e-3])
    for dq in rng.standard_normal((50, 2)):
        tau = fric.torque(dq)
        assert np.all(tau * dq <= 0.0)


# ------------------------------------------------------------------ preset and errors


def test_realistic_preset_runs_the_paper_with_everything_on(robot):
    res = paper.run(t_final=0.3, **REALISTIC)
    assert np.all(np.abs(res.u) <= 30.0)
    assert res.info["delay_samples"] == 1
    step = 2 * math.pi / 2**16
    ticks = res.q_measured / step
    np.testing.assert_allclose(ticks, np.round(ticks), rtol=0, atol=1e-6)
    assert not np.array_equal(res.lam_measured, res.lam)
    with pytest.raises(TypeError):
        REALISTIC["actuator"] = None


@pytest.mark.parametrize(
    "make",
    [
        lambda: Actuator(torque_limit=-1.0),
        lambda: Actuator(torque_limit="big"),
        lambda: Actuator(rate_limit=[1.0, 0.0]),
        lambda: Sensors(encoder_counts=0),
        lambda: Sensors(encoder_counts=1.5),
        lambda: Sensors(force_noise=-0.1),
        lambda: Sensors(force_lag=0.0),
        lambda: Sensors(delay=-1e-3),
        lambda: Sensors(delay=1e-3, delay_samples=1),
        lambda: Sensors(delay_samples=1.0),
        lambda: Sensors(velocity="tacho"),
        lambda: Sensors(seed="abc"),
        lambda: Friction(coulomb=-1.0),
        lambda: Friction(width=0.0),
    ],
)
def test_bad_models_are_argument_errors(make):
    with pytest.raises(ArgumentError):
        make()


def test_bad_simulate_options(free_robot):
    ctrl = OpenLoop([0.0, 0.0])
    with pytest.raises(ArgumentError, match="actuator"):
        simulate(free_robot, ctrl, t_final=0.01, actuator={"torque_limit": 1.0})
    with pytest.raises(ArgumentError, match="sampled"):
        simulate(free_robot, ctrl, t_final=0.01, sample_time=None, friction=Friction(0.1))
    with pytest.raises(ArgumentError, match="once"):
        simulate(free_robot, ctrl, t_final=0.01, sensor_tau=1e-3, sensors=Sensors(force_lag=1e-3))
    with pytest.raises(DimensionError):
        simulate(free_robot, ctrl, t_final=0.01, actuator=Actuator(torque_limit=[1.0, 2.0, 3.0]))
    with pytest.raises(DimensionError):
        simulate(free_robot, ctrl, t_final=0.01, sensors=Sensors(force_noise=[0.1, 0.1]))
