"""The compliant one-sided contact in the batched engine (sliding.batch_contact).

References of the checks: the contact law of :class:`sliding.contact.Compliant` (its
docstring: ``lambda = max(0, k delta + d delta')``, never negative); the adaptive
per-sample simulation with the same contact (``simulate(..., contact=Compliant(...))``,
``LSODA`` at ``rtol`` 1e-10, its events located by Brent's method) as the independent
reference of every batched run; the rigid DAE as the stiff limit (singular perturbation,
order 1 in ``1/k`` once the contact's time constant is short against the sample, as
measured per sample in tests/sliding/test_contact.py); Hooke's law for the penetration;
the stability region of the classical Runge-Kutta method (its polynomial
``R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24``, Hairer and Wanner, Vol. II, Sec. IV.2).
"""

import dataclasses
import math

import numpy as np
import pytest

from sliding import paper
from sliding.batch import simulate_batch
from sliding.batch_contact import (
    CONTACT_STEP_RATIO,
    contact_rate,
    contact_substeps,
)
from sliding.batch_control import batch_controller
from sliding.contact import Compliant, compliant_guard, compliant_multiplier
from sliding.exceptions import ArgumentError
from sliding.plant import OpenLoop, simulate
from sliding.study.physical import environment_contact
from sliding.task_space import normal_force

ADAPTIVE = dict(rtol=1e-10, atol=1e-12)


@pytest.fixture(scope="module")
def robot():
    return paper.robot()


@pytest.fixture(scope="module")
def reference(robot):
    return paper.reference(robot)


def _smc(robot, reference, count):
    ctrls = []
    for _ in range(count):
        c = paper.controller(robot)
        c.reference = reference
        ctrls.append(c)
    return ctrls


def _coefficients(contacts):
    return (
        np.array([[c.stiffness] for c in contacts]),
        np.array([[c.damping] for c in contacts]),
    )


def test_the_force_law_is_shared_and_never_pulls():
    rng = np.random.default_rng(3)
    psi = rng.normal(scale=1e-3, size=(1, 50))
    dpsi = rng.normal(scale=0.1, size=(1, 50))
    k = rng.uniform(1e3, 1e6, size=(1, 50))
    d = rng.uniform(0.0, 100.0, size=(1, 50))
    lam = compliant_multiplier(psi, dpsi, k, d)
    assert np.all(lam >= 0.0)
    for s in range(50):  # the same numbers as the per-sample object, sample by sample
        c = Compliant(stiffness=float(k[0, s]), damping=float(d[0, s]))
        assert lam[0, s] == c.force([psi[0, s]], [dpsi[0, s]])[0]
    # pushing exactly where the guard is positive
    g = compliant_guard(psi, dpsi, k, d)
    np.testing.assert_array_equal(lam > 0.0, g > 0.0)


def test_step_rule_keeps_rk4_inside_its_stability_region():
    # the bound of the module notes: |R(z)| < 1 for |z| <= 2.6 in every left-half-plane
    # direction; the rule's h rho <= 0.5 is well inside
    def R(z):
        return abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)

    for phi in np.radians(np.linspace(90.5, 180.0, 60)):
        assert R(2.6 * np.exp(1j * phi)) < 1.0
        assert R(CONTACT_STEP_RATIO * np.exp(1j * phi)) < 1.0
    # the rates: underdamped sqrt(k/m); overdamped the fast root
    m, k = 0.08, 1e5
    for zeta in (0.0, 0.5, 1.0, 3.0):
        d = 2 * zeta * math.sqrt(k * m)
        fast = max(abs(r) for r in np.roots([m, d, k]))
        # (np.roots of the double root at zeta = 1 is accurate to sqrt(eps) only)
        assert math.isclose(float(contact_rate(k, d, 1.0 / m)), fast, rel_tol=1e-6)
    assert contact_substeps(1e-3, [999.0]) == 2 and contact_substeps(1e-3, [1001.0]) == 3


def test_substeps_follow_the_fastest_contact_mode(robot, reference):
    q = robot.operating_point
    D, J = robot.inertia(q, paper.ALPHA_TRUE), robot.jacobian(q)
    inv_m = (J @ np.linalg.solve(D, J.T)).item()
    contacts = [environment_contact(robot, kx, alpha=paper.ALPHA_TRUE) for kx in (1e5, 1e7)]
    k, d = _coefficients(contacts)
    res = simulate_batch(
        robot, batch_controller(_smc(robot, reference, 2)), t_final=0.01, q0=paper.Q0,
        alpha=paper.ALPHA_TRUE, contact_stiffness=k, contact_damping=d,
    )  # fmt: skip
    rho = max(float(contact_rate(c.stiffness, c.damping, inv_m)) for c in contacts)
    assert res.info["contact"] == "compliant"
    assert math.isclose(res.info["contact_rate_max"], rho, rel_tol=1e-9)
    assert res.info["substeps"] == math.ceil(1e-3 * rho / CONTACT_STEP_RATIO)
    assert 1e-3 / res.info["substeps"] * rho <= CONTACT_STEP_RATIO
    # each sample its own steps, from its own mode
    own = [math.ceil(1e-3 * float(contact_rate(c.stiffness, c.damping, inv_m)) / 0.5)
           for c in contacts]  # fmt: skip
    assert res.info["substeps_per_sample"].tolist() == own


def test_a_compliant_sample_does_not_depend_on_the_batch(robot, reference):
    """The engine's contract (tests/sliding/test_batch.py for the rigid contact), bit for
    bit, with samples of other stiffness (other numbers of steps) in the batch."""
    contacts = [environment_contact(robot, kx, alpha=paper.ALPHA_TRUE) for kx in (1e4, 1e6)]
    k, d = _coefficients(contacts)
    kw = dict(t_final=0.1, q0=paper.Q0, alpha=paper.ALPHA_TRUE)
    both = simulate_batch(robot, batch_controller(_smc(robot, reference, 2)),
                          contact_stiffness=k, contact_damping=d, **kw)  # fmt: skip
    alone = simulate_batch(robot, batch_controller(_smc(robot, reference, 1)),
                           contact_stiffness=k[:1], contact_damping=d[:1], **kw)  # fmt: skip
    assert both.info["substeps_per_sample"][0] < both.info["substeps_per_sample"][1]
    for name, v in alone.metrics.items():
        assert both.metrics[name][0] == v[0], name


def test_batched_compliant_agrees_with_the_adaptive_per_sample_runs(robot, reference):
    """The paper's SMC on plants whose sampled loop does not chatter, 1e5 .. 1e7 N/m.

    Observed (T = 0.5 s): at most about 1e-8 rad (1e-9 at 1e5 N/m); the assertion is 1e-6
    rad.  The force: within 4e-3 (the unloaded start's first milliseconds, each sample at
    its own steps); asserted 1e-3 lambda_d.  (On the plants where the SMC's sampled
    boundary layer is a limit cycle no two integrators agree that well: LSODA at rtol
    1e-10 and 1e-12 and DOP853 differ there by 3e-5 .. 3e-4 rad, so those are not a test
    of the engine.)
    """
    T = 0.5
    alphas = np.array(paper.ALPHA_TRUE) * np.array([[1.0], [1.2], [1.0]])
    kx = (1e5, 1e6, 1e7)
    contacts = [environment_contact(robot, v, alpha=a) for v, a in zip(kx, alphas, strict=True)]
    k, d = _coefficients(contacts)
    lam0 = np.asarray(reference(0.0).lam)
    res = simulate_batch(
        robot, batch_controller(_smc(robot, reference, 3)), t_final=T, alpha=alphas,
        q0=paper.Q0, lam0_measured=lam0, contact_stiffness=k, contact_damping=d, record=True,
    )  # fmt: skip
    assert not res.failed.any()
    assert np.all(res.lam >= 0.0)
    for s, c in enumerate(contacts):
        ctrl = _smc(robot, reference, 1)[0]
        ref = simulate(
            robot, ctrl, t_final=T, alpha=alphas[s], q0=paper.Q0, sample_time=1e-3,
            contact=c, lam0_measured=lam0, **ADAPTIVE,
        )  # fmt: skip
        assert np.max(np.abs(res.q[s] - ref.q)) < 1e-6
        assert np.max(np.abs(res.lam[s] - ref.lam)) < 1e-3 * paper.LAMBDA_D
        assert res.metrics["contact_switches"][s] == ref.info["contact_switches"]
        assert res.metrics["contact_losses"][s] == 0.0


def test_batched_compliant_converges_to_the_batched_rigid_run(robot, reference):
    """Stiff limit of the batch: the same orders as the per-sample runs of
    tests/sliding/test_contact.py (there 2.2 then 1.0 per decade of ``k`` for the
    tracking error; 1/k is singular perturbation's order once the contact is fast)."""
    T = 0.2
    rigid = simulate_batch(
        robot, batch_controller(_smc(robot, reference, 1)), t_final=T, q0=paper.Q0,
        record=True,
    )  # fmt: skip
    ks = (1e6, 1e7, 1e8)
    contacts = [Compliant.critically_damped(robot, v) for v in ks]
    k, d = _coefficients(contacts)
    comp = simulate_batch(
        robot, batch_controller(_smc(robot, reference, 3)), t_final=T, q0=paper.Q0,
        contact_stiffness=k, contact_damping=d, record=True,
    )  # fmt: skip
    e_rigid = comp.q_d[:, 0] - rigid.q[0][:, 0]
    eq = [np.max(np.abs((comp.q_d[:, 0] - comp.q[s][:, 0]) - e_rigid)) for s in range(3)]
    order = np.log10(np.array(eq[:-1]) / np.array(eq[1:]))
    assert order[0] > 1.5
    assert 0.8 < order[1] < 1.3
    assert eq[-1] < 1e-7


def _hold(robot, lam):
    q0 = robot.operating_point
    return robot.gravity(q0) - robot.jacobian(q0).T @ np.atleast_1d(lam)


class _BatchedTorque:
    """A batched open loop (the interface of sliding.batch_control): ``u = torque(t_k)``."""

    continuous = False
    n_states = 0
    feedforward = False
    lam0_measured = None

    def __init__(self, robot, reference, torque, samples, sample_time):
        self.robot, self.reference = robot, reference
        self.torque, self.samples, self.Ts = torque, samples, sample_time

    def initial_state(self, q0, dq0):
        return np.zeros((0, self.samples))

    def update(self, ref, k, q, dq, lam, z, kern, c):
        u = np.repeat(np.asarray(self.torque(k * self.Ts))[:, None], self.samples, axis=1)
        return u, np.zeros((0, self.samples))


def test_contact_loss_is_counted_as_per_sample(robot, reference):
    """Lift-off and touch-down (the scenario of tests/sliding/test_contact.py): the batch
    counts the same switches and one loss, and its force never pulls.

    Observed: the same 4 switches (lift-off, touch-down, a bounce) and 2 losses; the
    angles agree with the adaptive runs to 4e-5 and 9e-5 rad only: the engine does not
    locate the switches, and its step across a touch-down, where the damper's force
    jumps by ``d delta'``, is first order (16 steps per sample: 1.2e-5 rad; the adaptive
    runs at rtol 1e-10 and 1e-12 agree to 1.4e-9).  Asserted 2e-4 rad.
    """
    hold, pull = _hold(robot, 10.0), _hold(robot, -3.0)

    def torque(t):
        return pull if 0.05 <= t < 0.07 else hold

    contacts = [Compliant.critically_damped(robot, v, ratio=0.5) for v in (1e5, 3e5)]
    k, d = _coefficients(contacts)
    T = 0.2
    res = simulate_batch(
        robot, _BatchedTorque(robot, reference, torque, 2, 1e-3), t_final=T,
        q0=robot.operating_point, contact_stiffness=k, contact_damping=d, record=True,
    )  # fmt: skip
    assert np.all(res.lam >= 0.0)
    off = (res.t > 0.055) & (res.t < 0.075)
    assert np.all(res.lam[:, off] == 0.0)
    for s, c in enumerate(contacts):
        ref = simulate(
            robot, OpenLoop(torque), t_final=T, sample_time=1e-3, contact=c,
            q0=robot.operating_point, **ADAPTIVE,
        )  # fmt: skip
        switches = ref.info["contact_switches"]
        assert switches >= 2
        assert res.metrics["contact_switches"][s] == switches
        assert res.metrics["contact_losses"][s] == (switches + int(ref.lam[0, 0] > 0)) // 2
        assert res.metrics["contact_losses"][s] >= 1
        assert np.max(np.abs(res.q[s] - ref.q)) < 2e-4


def test_compliant_contact_errors(robot, reference):
    ctrl = batch_controller(_smc(robot, reference, 1))
    kw = dict(t_final=0.01, q0=paper.Q0)
    with pytest.raises(ArgumentError):
        simulate_batch(robot, ctrl, contact_stiffness=0.0, **kw)
    with pytest.raises(ArgumentError):
        simulate_batch(robot, ctrl, contact_stiffness=1e5, contact_damping=-1.0, **kw)
    with pytest.raises(ArgumentError):
        simulate_batch(robot, ctrl, contact_damping=1.0, **kw)


def test_environment_contact_is_the_cartesian_stiffness(robot):
    kx = 2e5
    c = environment_contact(robot, kx, alpha=paper.ALPHA_TRUE)
    g = normal_force(robot, robot.operating_point, [1.0])[0]  # |grad_p phi| (= 2 r)
    # Hooke's law in N/m: a penetration delta_x m has psi = -g delta_x, F = g lambda
    assert math.isclose(g * (c.stiffness * g * 1e-4), kx * 1e-4, rel_tol=1e-12)
    r = {sym.name: float(v) for sym, v in robot.constants.items()}["r"]
    assert math.isclose(g, 2.0 * r, rel_tol=1e-12)
    with pytest.raises(ArgumentError):
        environment_contact(robot, -1.0)


# ----------------------------------------------------------------------------- the sweep


#: The paper's 1 kHz, epsilon and ideal force reading (the default ranges sample them;
#: these tests are about the contact).
PAPER_RATE = dict(sample_time=(1e-3, 1e-3), epsilon=(0.05, 0.05), sensor_tau=(0.0, 0.0))


def _config(**ranges):
    from sliding import design_pd
    from sliding.study._sweep import SweepConfig
    from sliding.study.physical import PhysicalRanges

    robot = paper.robot()
    pd = design_pd(robot, q0=robot.complete([math.radians(15.0)]), force=10.0,
                   motion_poles=[-30, -60], force_poles=[-50])  # fmt: skip
    return SweepConfig(
        seed=0, designs=("smc_force_loop", "pd"), alpha_nominal=paper.ALPHA_TRUE,
        alpha_bound=paper.ALPHA_BOUND, scale_low=0.5, scale_high=2.0,
        pd_Kp=tuple(map(tuple, pd.Kp)), pd_Kd=tuple(map(tuple, pd.Kd)), pd_filter_tau=0.04,
        k_f=50.0, t_final=0.3,
        ranges=PhysicalRanges(**{**PAPER_RATE, **ranges}),
    )  # fmt: skip


def test_sweep_engines_agree_with_the_compliant_contact():
    """The batched sweep and its per-sample adaptive path (``LSODA``, ``rtol`` 1e-8, the
    sweep's default) on the same physical plants with their sampled stiffness.

    Observed: tracking errors within about 5e-8 rad, the same contact counts."""
    from sliding.study._sweep import run_chunk

    cfg = _config()
    idx = [1, 2, 3]
    _, B = run_chunk(cfg, idx, "batch")
    _, P = run_chunk(cfg, idx, "per-sample")
    cols = cfg.columns()
    k = B[:, cols.index("contact_stiffness")]
    lo, hi = cfg.ranges.contact_stiffness
    assert np.all((k >= lo) & (k <= hi)) and np.all(np.isfinite(k))
    for d in cfg.designs:
        j = cols.index(f"{d}.max_tracking_error_rad")
        assert np.all(np.abs(B[:, j] - P[:, j]) < 1e-6)
        for name in ("contact_switches", "contact_losses", "failed"):
            j = cols.index(f"{d}.{name}")
            np.testing.assert_array_equal(B[:, j], P[:, j])


def test_the_sampled_stiffness_acts_in_the_sweep():
    """Same plants, three environments: the penetration follows Hooke's law (``1/k`` at
    the same force) and the force errors change by far more than the engines differ."""
    from sliding.study._sweep import run_chunk

    idx = [0, 1]
    tabs = {}
    for kx in (1e5, 1e7, math.inf):
        cfg = _config(contact_stiffness=(kx, kx))
        _, tabs[kx] = run_chunk(cfg, idx, "batch")
    cols = cfg.columns()
    # the physical plants themselves are the same (the draw does not depend on kx)
    for name in ("alpha", "beta", "eta", "m1", "payload"):
        j = cols.index(name)
        np.testing.assert_array_equal(tabs[1e5][:, j], tabs[math.inf][:, j])
    for d in cfg.designs:
        drift = {kx: t[:, cols.index(f"{d}.max_constraint_drift")] for kx, t in tabs.items()}
        assert np.all(drift[math.inf] < 1e-9)
        ratio = drift[1e5] / drift[1e7]
        assert np.all((ratio > 50.0) & (ratio < 200.0))  # 100 for the same peak force
        # the force the designs hold (observed 0.05 .. 2: the soft contact changes the
        # force transients), far beyond the engines' agreement
        fe = {kx: t[:, cols.index(f"{d}.max_force_error")] for kx, t in tabs.items()}
        assert np.all(np.abs(fe[1e5] - fe[math.inf]) > 1e-2)
        # a preloaded start: no first-sample force error of lambda_d (the unloaded start's)
        assert np.all(fe[1e5] < 0.5 * paper.LAMBDA_D)


def test_physical_sampler_draws_the_stiffness_log_uniformly():
    from sliding.study.physical import PhysicalRanges, draw_physical

    rng = np.random.default_rng(1)
    ranges = dataclasses.replace(PhysicalRanges(), contact_stiffness=(1e5, 1e7))
    ks = np.array([draw_physical(rng, ranges).values["contact_stiffness"] for _ in range(400)])
    assert np.all((ks >= 1e5) & (ks <= 1e7))
    # log-uniform: half the draws below the geometric mean 1e6 (binomial, 400 draws)
    assert 160 < np.sum(ks < 1e6) < 240
