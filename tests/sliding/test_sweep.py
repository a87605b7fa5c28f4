"""The Monte Carlo sweep (sliding.study._sweep): seeding, chunking, executors, Dask, failures.

Reference: the sweep's contract (results depend only on the seed and the sample index)
and the sliding-mode bounds of the paper (|alpha_i| < bar alpha_i, Section IV).
"""

import dataclasses
import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sliding import design_pd, paper
from sliding.exceptions import ArgumentError, DivergenceError
from sliding.study._sweep import (
    SWEEP_METRICS,
    SweepConfig,
    run_chunk,
    run_sweep,
    sample_parameters,
    simulate_design,
    summarize,
)
from sliding.study.physical import (
    IMPLEMENTATION_COLUMNS,
    PHYSICAL_COLUMNS,
    PhysicalRanges,
    draw_physical,
    grouped_parameters,
)


@pytest.fixture(scope="module")
def config(paper_robot):
    q0 = paper_robot.complete([math.radians(15.0)])
    pd = design_pd(paper_robot, q0=q0, force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    return SweepConfig(
        seed=7,
        designs=("smc", "smc_force_loop", "pd"),
        alpha_nominal=paper.ALPHA_TRUE,
        alpha_bound=paper.ALPHA_BOUND,
        scale_low=0.5,
        scale_high=2.0,
        pd_Kp=tuple(map(tuple, pd.Kp)),
        pd_Kd=tuple(map(tuple, pd.Kd)),
        pd_filter_tau=0.04,
        k_f=50.0,
        t_final=0.05,  # short runs: the contract, not the physics, is tested here
    )


def test_samples_are_deterministic_and_classified(config):
    bound = np.asarray(paper.ALPHA_BOUND)
    draws = [sample_parameters(config, i) for i in range(40)]
    again = [sample_parameters(config, i) for i in reversed(range(40))][::-1]
    for (a, w, r), (b, w2, r2) in zip(draws, again, strict=True):
        np.testing.assert_array_equal(a, b)
        assert w == w2 and r == r2
    for i, (alpha, within, ratio) in enumerate(draws):
        assert within == (i % 2 == 0)
        assert np.all(alpha > 0)
        assert ratio == pytest.approx(np.max(alpha / bound))
        if within:
            assert np.all(np.abs(alpha) < bound)
        else:
            assert np.any(alpha >= bound)
    other = sample_parameters(SweepConfig(**{**config.__dict__, "seed": 8}), 0)[0]
    assert not np.array_equal(other, draws[0][0])
    scaled = SweepConfig(**{**config.__dict__, "sampler": "scale"})
    for i in range(10):
        alpha, within, _ = sample_parameters(scaled, i)
        assert within == (i % 2 == 0) and np.all(alpha > 0)
    with pytest.raises(ArgumentError, match="sampler"):
        SweepConfig(**{**config.__dict__, "sampler": "guess"})


@settings(max_examples=300, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), index=st.integers(0, 10_000))
def test_physical_sampler_gives_rigid_arms(seed, index):
    """alpha beta >= eta^2 for every physical sample (Cauchy-Schwarz, module notes of
    sliding.study.physical): the inertia matrix of the model is positive definite at every
    configuration, det D = alpha beta - eta^2 cos^2 q2 + ... >= alpha beta - eta^2."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))
    a, b, e = draw_physical(rng).alpha
    assert a * b >= e * e * (1 - 1e-14)
    assert min(a, b, e) > 0


def test_sweep_samples_are_rigid_arms_within_or_beyond_the_bounds(config):
    bound = np.asarray(paper.ALPHA_BOUND)
    for i in range(200):
        alpha, within, ratio = sample_parameters(config, i)
        assert alpha[0] * alpha[1] >= alpha[2] ** 2
        assert bool(np.all(alpha < bound)) == within == (i % 2 == 0)
    with pytest.raises(ArgumentError):
        PhysicalRanges(l1=(1.0, 0.5))


def test_grouped_parameters_against_a_rigid_body_lagrangian():
    """Reference: an independent sympy Lagrangian of the rigid two-link arm (link masses at
    their centres of mass, rotational inertias I1 = m1 lc1 (l1 - lc1) and I2 = m2 k2^2,
    a point payload at the tip, gravity along -y), its D(q) = d^2 T / dq'^2 and
    G(q) = dV/dq, against the paper's model (sliding.models.two_link_on_circle) evaluated
    with the derived (alpha, beta, eta) at one physical sample, at several configurations."""
    import sympy as sp

    values = draw_physical(np.random.default_rng(12345)).values
    v = values
    q1, q2, w1, w2 = sp.symbols("q1 q2 w1 w2")
    l1, l2, lc1, lc2 = (sp.Float(v[k]) for k in ("l1", "l2", "lc1", "lc2"))
    m1, m2, mp, k2, g = sp.Float(v["m1"]), sp.Float(v["m2"]), sp.Float(v["payload"]), \
        sp.Float(v["k2"]), sp.Float(9.81)  # fmt: skip
    th1, th2 = q1, q1 + q2
    c1 = sp.Matrix([lc1 * sp.cos(th1), lc1 * sp.sin(th1)])
    elbow = sp.Matrix([l1 * sp.cos(th1), l1 * sp.sin(th1)])
    c2 = elbow + sp.Matrix([lc2 * sp.cos(th2), lc2 * sp.sin(th2)])
    tip = elbow + sp.Matrix([l2 * sp.cos(th2), l2 * sp.sin(th2)])
    qs, ws = sp.Matrix([q1, q2]), sp.Matrix([w1, w2])

    def vel(p):
        return p.jacobian(qs) * ws

    I1 = m1 * lc1 * (l1 - lc1)
    I2 = m2 * k2**2
    T = (m1 * vel(c1).dot(vel(c1)) + I1 * w1**2 + m2 * vel(c2).dot(vel(c2))
         + I2 * (w1 + w2) ** 2 + mp * vel(tip).dot(vel(tip))) / 2  # fmt: skip
    V = g * (m1 * c1[1] + m2 * c2[1] + mp * tip[1])
    D = sp.hessian(T, (w1, w2))
    G = sp.Matrix([V]).jacobian(qs).T
    alpha = grouped_parameters(v["l1"], v["l2"], v["m1"], v["m2"], v["lc1"], v["lc2"],
                               v["k2"], v["payload"])  # fmt: skip
    robot = paper.robot(l1=v["l1"], l2=v["l2"])
    for q in ((0.3, 1.2), (-1.0, 0.4), (2.0, -2.5)):
        sub = {q1: q[0], q2: q[1]}
        D_ref = np.array(D.subs(sub), dtype=float)
        G_ref = np.array(G.subs(sub), dtype=float).ravel()
        np.testing.assert_allclose(robot.inertia(q, alpha), D_ref, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(robot.gravity(q, alpha).ravel(), G_ref, rtol=1e-12,
                                   atol=1e-13)  # fmt: skip


def test_results_do_not_depend_on_chunking_or_executor(config):
    serial = run_sweep(config, 5, executor="serial", chunk_size=2)
    one = run_sweep(config, 5, executor="serial", chunk_size=5)
    np.testing.assert_array_equal(serial.table, one.table)
    with ProcessPoolExecutor(max_workers=2) as ex:
        par = run_sweep(config, 5, executor=ex, chunk_size=1)
    np.testing.assert_array_equal(serial.table, par.table)
    own = run_sweep(config, 5, max_workers=2, chunk_size=3)
    np.testing.assert_array_equal(serial.table, own.table)
    assert own.backend.startswith("processes")
    # rows are in sample order
    np.testing.assert_array_equal(serial.column("index"), np.arange(5))


def test_default_sweep_samples_rate_epsilon_and_lag_chunk_independently(config):
    """The default ranges draw several periods, epsilons and lags (all acting), and a
    sample's result is the same in any chunk, with the compliant and with the rigid
    contact (the rigid engine's lag steps no longer come from the chunk's shortest lag)."""
    idx = list(range(8))
    _, whole = run_chunk(config, idx)
    cols = config.columns()
    ts = whole[:, cols.index("sample_time")]
    assert len(set(ts.tolist())) >= 2 and set(ts.tolist()) <= {5e-4, 1e-3, 2e-3}
    assert np.all(whole[:, cols.index("sensor_tau")] > 0)
    assert len(set(whole[:, cols.index("epsilon")].tolist())) == len(idx)
    for cfg in (config, dataclasses.replace(config, ranges=dataclasses.replace(
            config.ranges, contact_stiffness=(math.inf, math.inf)))):  # fmt: skip
        _, whole = run_chunk(cfg, idx)
        parts = np.vstack([run_chunk(cfg, c)[1] for c in ([0, 5], [1, 2, 7], [3], [4, 6])])
        order = np.argsort(parts[:, 0])
        np.testing.assert_array_equal(parts[order], whole)


def test_summary_and_progress(config):
    calls = []
    res = run_sweep(config, 4, executor="serial", chunk_size=3,
                    progress=lambda d, n: calls.append((d, n)))  # fmt: skip
    assert calls[0] == (0, 4) and calls[-1] == (4, 4)
    s = res.summary
    assert s["samples"] == 4 and s["within_bounds"] == 2 and s["beyond_bounds"] == 2
    for d in config.designs:
        col = res.column(f"{d}.max_tracking_error_rad")
        assert s[d]["worst_tracking_error_rad"] == pytest.approx(np.max(col))
        within = res.column("within_bounds") == 1
        assert s[d]["worst_tracking_error_rad_within_bounds"] == pytest.approx(np.max(col[within]))
        assert s[d]["failures"] == 0
    n_plant = 6 + len(PHYSICAL_COLUMNS) + len(IMPLEMENTATION_COLUMNS)
    assert len(config.columns()) == n_plant + len(config.designs) * len(SWEEP_METRICS)
    empty = run_sweep(config, 0, executor="serial")
    assert empty.table.shape == (0, len(config.columns()))
    assert empty.summary[config.designs[0]]["worst_tracking_error_rad"] is None


def test_failed_runs_are_recorded_not_raised(config):
    """A filter so fast that the sampled force loop has gain 4 > 1 diverges (a
    DivergenceError, gain from :func:`sliding.sampled_force_loop_gain`): failed = 1."""
    rigid = PhysicalRanges(contact_stiffness=(math.inf, math.inf))  # the gain's contact
    bad = SweepConfig(**{**config.__dict__, "designs": ("pd",), "pd_filter_tau": 0.005,
                         "t_final": 0.5, "ranges": rigid})  # fmt: skip
    with pytest.raises(DivergenceError, match="diverged"):  # typed, not scipy's ValueError
        simulate_design("pd", bad, np.asarray(paper.ALPHA_TRUE))
    idx, table = run_chunk(bad, [0])
    cols = bad.columns()
    assert table[0, cols.index("pd.failed")] == 1.0
    assert np.isnan(table[0, cols.index("pd.max_tracking_error_rad")])
    assert summarize(bad, table)["pd"]["failures"] == 1


def test_bad_arguments(config):
    with pytest.raises(ArgumentError):
        run_sweep(config, -1, executor="serial")
    with pytest.raises(ArgumentError, match="unknown design"):
        SweepConfig(**{**config.__dict__, "designs": ("lqr",)})
    with pytest.raises(ArgumentError, match="scale_low"):
        SweepConfig(**{**config.__dict__, "scale_low": 2.5})
    with pytest.raises(ArgumentError, match="pd_filter_tau"):
        SweepConfig(**{**config.__dict__, "pd_filter_tau": 0.0})


def test_second_pd_gain_pair_is_routed_like_the_first(config):
    """``pd_toolbox``/``pd_toolbox_exact`` run the second gain pair in the realizations of
    ``pd``/``pd_exact``: with the same gains in both pairs the metrics are identical, and
    with other gains they differ."""
    designs = ("pd", "pd_toolbox", "pd_exact", "pd_toolbox_exact")
    same = SweepConfig(**{**config.__dict__, "designs": designs, "pd_toolbox_Kp": config.pd_Kp,
                          "pd_toolbox_Kd": config.pd_Kd})  # fmt: skip
    _, table = run_chunk(same, [1])
    cols = same.columns()
    for a, b in (("pd", "pd_toolbox"), ("pd_exact", "pd_toolbox_exact")):
        for metric in SWEEP_METRICS:
            assert table[0, cols.index(f"{a}.{metric}")] == table[0, cols.index(f"{b}.{metric}")]
    # another second pair (Kp scaled by 1.5: still stabilizing) changes only its designs
    Kp2 = tuple(tuple(1.5 * v for v in row) for row in config.pd_Kp)
    other = SweepConfig(**{**same.__dict__, "pd_toolbox_Kp": Kp2})
    _, table2 = run_chunk(other, [1])
    n_plant = 6 + len(PHYSICAL_COLUMNS) + len(IMPLEMENTATION_COLUMNS)
    n_pd = n_plant + len(SWEEP_METRICS)  # the plant columns and those of "pd"
    np.testing.assert_array_equal(table2[0, :n_pd], table[0, :n_pd])
    i = cols.index("pd_toolbox_exact.control_energy")
    assert table2[0, i] != table[0, i]


def test_second_pd_gain_pair_is_required(config):
    with pytest.raises(ArgumentError, match="pd_toolbox_Kp"):
        SweepConfig(**{**config.__dict__, "designs": ("pd", "pd_toolbox")})
    with pytest.raises(ArgumentError, match="pd_toolbox_Kp"):
        simulate_design("pd_toolbox_exact", config, np.asarray(paper.ALPHA_TRUE))


def test_dask_local_cluster_gives_the_same_results(config):
    distributed = pytest.importorskip("dask.distributed")
    local = run_sweep(config, 4, executor="serial", chunk_size=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:  # fmt: skip
        with distributed.Client(cluster) as client:
            res = run_sweep(config, 4, client=client, chunk_size=1)
            assert res.backend.startswith("dask")
            np.testing.assert_array_equal(local.table, res.table)
            by_address = run_sweep(config, 4, scheduler=cluster.scheduler_address,
                                   chunk_size=2)  # fmt: skip
            np.testing.assert_array_equal(local.table, by_address.table)
