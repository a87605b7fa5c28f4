"""The Monte Carlo sweep (sliding.study._sweep): seeding, chunking, executors, Dask, failures.

Reference: the sweep's contract (results depend only on the seed and the sample index)
and the sliding-mode bounds of the paper (|alpha_i| < bar alpha_i, Section IV).
"""

import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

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
    assert len(config.columns()) == 6 + len(config.designs) * len(SWEEP_METRICS)
    empty = run_sweep(config, 0, executor="serial")
    assert empty.table.shape == (0, len(config.columns()))
    assert empty.summary[config.designs[0]]["worst_tracking_error_rad"] is None


def test_failed_runs_are_recorded_not_raised(config):
    """A filter so fast that the sampled force loop has gain 4 > 1 diverges (a
    DivergenceError, gain from :func:`sliding.sampled_force_loop_gain`): failed = 1."""
    bad = SweepConfig(**{**config.__dict__, "designs": ("pd",), "pd_filter_tau": 0.005,
                         "t_final": 0.5})  # fmt: skip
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
    n_pd = 6 + len(SWEEP_METRICS)  # the parameter columns and those of "pd"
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
