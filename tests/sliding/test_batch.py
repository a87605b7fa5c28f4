"""The batched engine (sliding.batch, sliding.batch_control) against the per-sample path.

Reference values: the adaptive per-sample simulations of the sweep
(:func:`sliding.study._sweep.simulate_design`, ``dopri5`` with ``rtol = 1e-8`` for the
sampled designs, ``LSODA`` for the continuous exact PD) and of :func:`sliding.simulate`
(the sensor lag); an independent integration of the plant (``solve_ivp``, ``rtol = 1e-11``,
the model's public :meth:`ConstrainedRobot.accelerations`) under the batch's own torques
for the friction; the batch's contract that a sample's numbers do not depend on the other
samples.
"""

import dataclasses
import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from sliding import design_pd, paper
from sliding.batch import BATCH_METRICS, simulate_batch
from sliding.batch_control import BatchSlidingModeController, batch_controller
from sliding.exceptions import ArgumentError, DimensionError, DivergenceError
from sliding.plant import simulate
from sliding.study._sweep import (
    SWEEP_METRICS,
    SweepConfig,
    _setup,
    make_controller,
    run_sweep,
    sample_parameters,
    simulate_design,
)
from sliding.study.physical import PhysicalRanges

#: The rigid engine's plants (the compliant contact: tests/sliding/test_batch_contact.py)
#: at the paper's 1 kHz, epsilon and ideal force reading (the sampled period, epsilon and
#: lag of the default ranges: the tests that say so).
RIGID = PhysicalRanges(
    contact_stiffness=(math.inf, math.inf),
    sample_time=(1e-3, 1e-3),
    epsilon=(0.05, 0.05),
    sensor_tau=(0.0, 0.0),
)
T = 1.0  # s: long enough for the boundary layer and the force transients
T_ACROSS = 2.6  # s: past the jump of the reference acceleration at pi / 1.26 = 2.49 s


@pytest.fixture(scope="module")
def setup():
    robot, reference = _setup()
    q0 = robot.complete([math.radians(15.0)])
    kw = dict(q0=q0, force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    pd, pdt = design_pd(robot, **kw), design_pd(robot, derivative="toolbox", **kw)
    config = SweepConfig(
        seed=7,
        designs=("smc", "smc_force_loop", "pd", "pd_toolbox", "pd_toolbox_exact"),
        alpha_nominal=paper.ALPHA_TRUE, alpha_bound=paper.ALPHA_BOUND,
        scale_low=0.5, scale_high=2.0,
        pd_Kp=tuple(map(tuple, pd.Kp)), pd_Kd=tuple(map(tuple, pd.Kd)),
        pd_filter_tau=0.04, k_f=50.0, t_final=T,
        pd_toolbox_Kp=tuple(map(tuple, pdt.Kp)), pd_toolbox_Kd=tuple(map(tuple, pdt.Kd)),
        ranges=RIGID,
    )  # fmt: skip
    return robot, reference, config


def _batch(name, config, alphas, robot, reference, **kw):
    made = [make_controller(name, config, a, robot=robot, reference=reference) for a in alphas]
    lam0 = np.array([k.get("lam0_measured", np.zeros(robot.m)) for _, k in made])
    ctrl = batch_controller([c for c, _ in made])
    return simulate_batch(
        robot, ctrl, t_final=config.t_final, alpha=alphas, q0=paper.Q0, lam0_measured=lam0, **kw
    )


@pytest.mark.parametrize("name", ["smc", "smc_force_loop", "pd", "pd_toolbox_exact"])
def test_batched_sweep_agrees_with_the_adaptive_per_sample_runs(setup, name):
    """On 4 samples (2 within, 2 beyond the bounds) the tracking error agrees to 1e-6 rad
    at every sample instant, and the step-halving estimate says so too."""
    robot, reference, config = setup
    config = SweepConfig(**{**config.__dict__, "t_final": T_ACROSS})
    alphas = np.array([sample_parameters(config, i)[0] for i in range(4)])
    res = _batch(name, config, alphas, robot, reference, record=True, error_estimate=True)
    assert not res.failed.any()
    for s, a in enumerate(alphas):
        ref_run = simulate_design(name, config, a, robot=robot, reference=reference)
        e_ref = ref_run.q - ref_run.q_d
        e_batch = res.q[s] - res.q_d
        assert np.max(np.abs(e_batch - e_ref)) < 1e-6
        m = ref_run.metrics
        assert res.metrics["max_tracking_error_rad"][s] == pytest.approx(
            float(np.max(m.max_tracking_error)), abs=1e-6
        )
        # the total variation of u: sensitive, for the continuous law, to the torque's jump
        # with the reference acceleration at 2.49 s (within 0.3 %); sampled laws 1e-5
        rel = 3e-3 if name.endswith("exact") else 1e-5
        assert res.metrics["chattering"][s] == pytest.approx(float(np.sum(m.chattering)), rel=rel)
    assert np.all(res.error_estimate >= 0) and np.all(res.error_estimate < 1e-6)


def test_a_sample_does_not_depend_on_the_batch(setup):
    robot, reference, config = setup
    alphas = np.array([sample_parameters(config, i)[0] for i in range(3)])
    together = _batch("smc", config, alphas, robot, reference)
    alone = _batch("smc", config, alphas[1:2], robot, reference)
    for k in BATCH_METRICS:
        assert together.metrics[k][1] == alone.metrics[k][0]


def test_failed_samples_are_marked_and_the_others_go_on(setup):
    """The toolbox-gain PD diverges at 1 kHz (the per-sample run raises); stacked with the
    paper's SMC in one batch, the SMC samples are unaffected."""
    robot, reference, config = setup
    alphas = np.array([sample_parameters(config, i)[0] for i in range(2)])
    with pytest.raises(DivergenceError):
        simulate_design("pd_toolbox", config, alphas[0], robot=robot, reference=reference)
    parts, lam0 = [], []
    for name in ("pd_toolbox", "smc"):
        made = [make_controller(name, config, a, robot=robot, reference=reference) for a in alphas]
        parts.append(batch_controller([c for c, _ in made]))
        lam0 += [k.get("lam0_measured", np.zeros(1)) for _, k in made]
    res = simulate_batch(robot, parts, t_final=T, alpha=np.tile(alphas, (2, 1)), q0=paper.Q0,
                         lam0_measured=np.array(lam0))  # fmt: skip
    assert res.failed.tolist() == [True, True, False, False]
    assert np.all(np.isnan(res.metrics["max_tracking_error_rad"][:2]))
    assert np.all(res.failure_time[:2] < T)
    alone = _batch("smc", config, alphas, robot, reference)
    np.testing.assert_array_equal(res.metrics["chattering"][2:], alone.metrics["chattering"])


def test_sensor_lag_agrees_with_the_simulator(setup):
    robot, reference, config = setup
    alphas = np.array([sample_parameters(config, i)[0] for i in range(2)])
    taus = np.array([1e-3, 5e-3])
    res = _batch("pd", config, alphas, robot, reference, sensor_tau=taus, record=True)
    for s in range(2):
        ctrl, kw = make_controller("pd", config, alphas[s], robot=robot, reference=reference)
        run = simulate(robot, ctrl, t_final=T, alpha=alphas[s], q0=paper.Q0, dq0=(0.0, 0.0),
                       sensor_tau=taus[s], **kw)  # fmt: skip
        assert np.max(np.abs(run.q - res.q[s])) < 1e-6


@pytest.mark.parametrize("name", ["smc", "pd"])
def test_short_sensor_lag_at_a_slow_rate_agrees_with_the_simulator(setup, name):
    """500 Hz and lags of 0.1 and 1.5 ms (``Ts / tau`` = 20 and 1.3): one batched step
    per period (the lag integrated exactly, :func:`sliding.batch._lag_weights`) against
    the per-sample simulator's RK4 at ``h <= tau / 4`` (:func:`sliding.plant.simulate`),
    to 1e-6 rad; the lag acts (an ideal reading gives other errors)."""
    robot, reference, config = setup
    alphas = np.array([sample_parameters(config, i)[0] for i in range(2)])
    taus = np.array([1e-4, 1.5e-3])
    plant = {"sample_time": 2e-3}
    made = [make_controller(name, config, a, robot=robot, reference=reference, plant=plant)
            for a in alphas]  # fmt: skip
    lam0 = np.array([k["lam0_measured"] for _, k in made])
    kw = dict(t_final=T, alpha=alphas, q0=paper.Q0, lam0_measured=lam0, sample_time=2e-3)
    ctrl = batch_controller([c for c, _ in made])
    res = simulate_batch(robot, ctrl, sensor_tau=taus, record=True, **kw)
    assert res.info["substeps"] == 1
    ideal = simulate_batch(robot, batch_controller([c for c, _ in made]), **kw)
    for s in range(2):
        ctrl_s, kw_s = make_controller(name, config, alphas[s], robot=robot,
                                       reference=reference, plant=plant)  # fmt: skip
        run = simulate(robot, ctrl_s, t_final=T, alpha=alphas[s], q0=paper.Q0,
                       dq0=(0.0, 0.0), sensor_tau=taus[s], **kw_s)  # fmt: skip
        assert np.max(np.abs(run.q - res.q[s])) < 1e-6
        assert res.metrics["max_tracking_error_rad"][s] == pytest.approx(
            float(np.max(run.metrics.max_tracking_error)), abs=1e-6
        )
        assert abs(res.metrics["chattering"][s] - ideal.metrics["chattering"][s]) > 1e-9


def test_lag_weights_are_exact_for_a_quadratic_force():
    """Reference: the closed-form response of ``tau f' = lambda - f`` to ``lambda(s) = 1 +
    2 s - 3 s^2`` (integrated by sympy), for ``h / tau`` from 1e-3 to 50 (both branches of
    the moments)."""
    import sympy as sp

    from sliding.batch import _lag_weights

    s_, a_ = sp.symbols("s a", positive=True)
    lam = 1 + 2 * s_ - 3 * s_**2
    f = sp.Rational(7, 10) * sp.exp(-a_) + sp.integrate(
        a_ * sp.exp(-a_ * (1 - s_)) * lam, (s_, 0, 1)
    )
    a = np.array([1e-3, 0.5, 1.0, 1.0 + 1e-9, 3.0, 50.0])
    exact = [float(sp.N(f.subs(a_, sp.Float(x, 40)), 30)) for x in a]  # no cancellation
    e, w0, wm, w1 = (np.ravel(w) for w in _lag_weights(a, np.ones((1, 1))))
    got = 0.7 * e + w0 * 1.0 + wm * 1.25 + w1 * 0.0
    np.testing.assert_allclose(got, exact, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(e + w0 + wm + w1, 1.0, rtol=0, atol=1e-15)


def test_friction_matches_an_independent_integration(setup):
    """Viscous and smooth Coulomb friction: the batch's trajectory is the plant's response
    to the batch's own (held) torques, integrated independently."""
    robot, reference, config = setup
    alpha = np.array([paper.ALPHA_TRUE])
    bv, bc, vc = np.array([0.3, 0.2]), np.array([0.5, 0.1]), 0.05
    t_end = 0.2
    made = [make_controller("smc", config, alpha[0], robot=robot, reference=reference)]
    res = simulate_batch(robot, batch_controller([made[0][0]]), t_final=t_end, alpha=alpha,
                         q0=paper.Q0, friction_viscous=bv, friction_coulomb=bc,
                         coulomb_velocity=vc, record=True)  # fmt: skip
    u = res.u[0]

    def f(t, y, uk):
        q, dq = y[:2], y[2:]
        tau = uk - bv * dq - bc * np.tanh(dq / vc)
        ddq, _ = robot.accelerations(q, dq, tau, alpha[0], baumgarte=20.0)
        return np.concatenate((dq, ddq))

    y = np.concatenate((paper.Q0, np.zeros(2)))
    Ts = 1e-3
    for k in range(int(round(t_end / Ts))):
        sol = solve_ivp(f, (k * Ts, (k + 1) * Ts), y, args=(u[k],), rtol=1e-11, atol=1e-13)
        y = sol.y[:, -1]
        assert np.max(np.abs(y[:2] - res.q[0, k + 1])) < 1e-8
    frictionless = simulate_batch(robot, batch_controller([made[0][0]]), t_final=t_end,
                                  alpha=alpha, q0=paper.Q0, record=True)  # fmt: skip
    assert np.max(np.abs(frictionless.u[0] - u)) > 1e-3  # the friction did act


def test_per_sample_controller_parameters(setup):
    """Two epsilons in one batch: each sample is its own law (the per-sample simulator)."""
    robot, reference, _ = setup
    ctrls = [paper.controller(robot, epsilon=e) for e in (0.05, 0.2)]
    for c in ctrls:
        c.reference = reference
    res = simulate_batch(robot, batch_controller(ctrls), t_final=0.5,
                         alpha=[paper.ALPHA_TRUE] * 2, q0=paper.Q0)  # fmt: skip
    for s, c in enumerate(ctrls):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            run = simulate(robot, c, t_final=0.5, alpha=paper.ALPHA_TRUE, q0=paper.Q0)
        assert res.metrics["chattering"][s] == pytest.approx(
            float(np.sum(run.metrics.chattering)), rel=1e-6
        )


def test_run_sweep_engines_agree(setup):
    robot, reference, config = setup
    cfg = SweepConfig(**{**config.__dict__, "t_final": 0.2})
    batch = run_sweep(cfg, 3, executor="serial")
    per = run_sweep(cfg, 3, executor="serial", engine="per-sample")
    np.testing.assert_array_equal(np.isnan(batch.table), np.isnan(per.table))
    ok = ~np.isnan(per.table)
    np.testing.assert_allclose(batch.table[ok], per.table[ok], rtol=1e-6, atol=1e-9)
    failed = [f"{d}.failed" for d in cfg.designs]
    assert [batch.column(c).tolist() for c in failed] == [per.column(c).tolist() for c in failed]
    with pytest.raises(ArgumentError):
        run_sweep(cfg, 1, executor="serial", engine="fast")
    # the batch's metrics, the contact counts (0 with the rigid contact) and the failure
    assert set(SWEEP_METRICS) == {*BATCH_METRICS, "contact_switches", "contact_losses", "failed"}


def test_bad_input_is_refused(setup):
    robot, reference, _ = setup
    c = BatchSlidingModeController(robot, reference, 2, Lambda1=30.0, Lambda2=1.0,
                                   alpha_bound=paper.ALPHA_BOUND)  # fmt: skip
    with pytest.raises(DimensionError):
        simulate_batch(robot, c, t_final=0.1, alpha=np.ones((3, 3)))
    with pytest.raises(ArgumentError):
        simulate_batch(robot, c, t_final=0.1005)
    with pytest.raises(ArgumentError):
        simulate_batch(robot, c, t_final=0.1, substeps=0)
    with pytest.raises(ArgumentError):
        simulate_batch(robot, object(), t_final=0.1)
    with pytest.raises(ArgumentError):
        simulate_batch(robot, c, t_final=0.1, friction_viscous=-1.0)
    with pytest.raises(DimensionError):
        BatchSlidingModeController(robot, reference, 2, Lambda1=30.0, Lambda2=1.0,
                                   alpha_bound=np.ones((3, 3)))  # fmt: skip


def test_physical_sweep_batched_per_sample_robots(setup):
    """The physical sampler batched: every sample its own link lengths (plant, controller
    kernels, PD feedforward), friction, epsilon, sampling period (0.5 .. 2 ms) and
    force-sensor lag (0.1 .. 2 ms), against the adaptive per-sample runs on each sample's
    own robot (reference: ``engine="per-sample"``, which builds ``paper.robot(l1=...,
    l2=...)`` per sample) to 1e-6 rad (the SMCs' limit cycle: 5e-5 rad)."""
    from sliding.study._sweep import run_chunk
    from sliding.study.physical import PhysicalRanges

    _, _, config = setup
    ranges = PhysicalRanges(sensor_tau=(1e-4, 2e-3), epsilon=(0.03, 0.1),
                            sample_time=(5e-4, 2e-3),
                            contact_stiffness=RIGID.contact_stiffness)  # fmt: skip
    cfg = SweepConfig(**{**config.__dict__, "designs": ("smc", "smc_force_loop", "pd",
                         "pd_exact"), "ranges": ranges})  # fmt: skip
    idx = [0, 2, 3]  # periods 0.5 and 1 ms (2 ms: the slow-rate lag test above)
    _, A = run_chunk(cfg, idx, "batch")
    _, B = run_chunk(cfg, idx, "per-sample")
    cols = cfg.columns()
    lengths = A[:, cols.index("l1")]
    assert len(set(lengths.tolist())) == 3  # three robots
    assert np.all(A[:, cols.index("viscous_friction")] > 0)
    for d in cfg.designs:
        j = cols.index(f"{d}.max_tracking_error_rad")
        assert np.all(A[:, cols.index(f"{d}.failed")] == 0)
        # the SMCs: sample 2 (2 kHz, eps 0.031, a 1.3 ms lag) is in the sampled limit cycle
        # (max error 0.03 rad; the batched value itself moves 4e-6 rad between 1 and 16
        # steps per period; observed 1.5e-5 rad against the per-sample run)
        tol = 1e-6 if d.startswith("pd") else 5e-5
        np.testing.assert_allclose(A[:, j], B[:, j], rtol=0, atol=tol)
        if d.startswith("pd"):  # the SMCs' sampled limit cycles: see docs/study.rst
            k = cols.index(f"{d}.final_force_error")
            np.testing.assert_allclose(A[:, k], B[:, k], rtol=1e-4, atol=1e-6)
    # periods other than 1 ms and lags act in the runs
    assert len(set(A[:, cols.index("sample_time")].tolist())) >= 2
    assert np.all(A[:, cols.index("sensor_tau")] > 0)
    # the friction acts: without it the tracking errors change
    still = dataclasses.replace(ranges, viscous_friction=(0.0, 0.0), coulomb_friction=(0.0, 0.0))
    _, C = run_chunk(SweepConfig(**{**cfg.__dict__, "ranges": still}), idx, "batch")
    j = cols.index("pd.max_tracking_error_rad")
    assert np.all(np.abs(C[:, j] - A[:, j]) > 1e-9)
