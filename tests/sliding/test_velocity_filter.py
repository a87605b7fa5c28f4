"""The velocity rule of the comparison protocol and its filter study
(sliding.study.velocity_filter).

References: the rule's definition in the module notes, tau_v = max(Ts, 1/(k |p_fast|))
(values worked by hand: k = 5, |p_fast| = 60 1/s gives 1/300 s); the phase lag of
1/(tau s + 1) at the frequency w is arctan(w tau), so at w = |p_fast| and
tau = 1/(k |p_fast|) it is arctan(1/k).
"""

import math

import numpy as np
import pytest

from sliding.exceptions import ArgumentError
from sliding.study.velocity_filter import (
    FILTER_SEPARATION,
    VELOCITY_FILTER_RULE,
    filter_points,
    velocity_filter_for,
)


def test_rule_values_worked_by_hand():
    assert FILTER_SEPARATION == 5.0
    assert velocity_filter_for([-30.0, -60.0, -50.0], 1e-3) == pytest.approx(1.0 / 300.0)
    # complex poles: the modulus counts
    assert velocity_filter_for([-30.0 + 40.0j, -30.0 - 40.0j], 1e-3) == pytest.approx(1 / 250)
    # a loop too fast for a sampled filter k times faster: the backward difference
    assert velocity_filter_for([-1000.0], 1e-3) == 1e-3
    assert velocity_filter_for([-60.0], 1e-3, separation=2.0) == pytest.approx(1 / 120)


def test_rule_is_the_slowest_filter_k_times_faster_than_the_loop():
    rng = np.random.default_rng(0)
    for _ in range(50):
        p = -np.exp(rng.uniform(0.0, 6.0, size=4))
        tau = velocity_filter_for(p, 1e-4)
        fast = np.max(np.abs(p))
        if tau > 1e-4:
            assert 1.0 / tau == pytest.approx(FILTER_SEPARATION * fast, rel=1e-12)
            lag = math.atan(fast * tau)  # phase lag of 1/(tau s + 1) at |p_fast|
            assert lag == pytest.approx(math.atan(1.0 / FILTER_SEPARATION), rel=1e-12)
        else:
            assert 1.0 / 1e-4 <= FILTER_SEPARATION * fast


def test_rule_does_not_depend_on_the_time_unit():
    p = np.array([-12.0, -47.0 + 3.0j, -47.0 - 3.0j])
    for scale in (1e-3, 1.0, 1e3):  # poles in 1/s -> 1/ms etc.: tau in the same unit
        assert velocity_filter_for(p * scale, 1e-3 / scale) == pytest.approx(
            velocity_filter_for(p, 1e-3) / scale, rel=1e-12
        )


@pytest.mark.parametrize(
    "poles, Ts, k",
    [([], 1e-3, 5.0), ([0.0, 0.0], 1e-3, 5.0), ([np.nan], 1e-3, 5.0), ([-1.0], 0.0, 5.0),
     ([-1.0], 1e-3, -1.0), ([-1.0], "1e-3", 5.0)],
)  # fmt: skip
def test_rule_rejects_bad_input(poles, Ts, k):
    with pytest.raises(ArgumentError):
        velocity_filter_for(poles, Ts, separation=k)


def test_rule_text_names_the_rule():
    assert "tau_v = max(Ts, 1/(k |p_fast|))" in VELOCITY_FILTER_RULE
    assert f"k = {FILTER_SEPARATION:g}" in VELOCITY_FILTER_RULE
    assert "reads no velocity" in VELOCITY_FILTER_RULE


def test_filter_points_sorted_deduplicated_failures_kept():
    calls = []

    def run(tau):
        calls.append(tau)
        if tau > 0.01:
            return {"failed": True, "error": "DivergenceError: boom"}
        return {"failed": False, "chattering": 1.0 / tau, "max_tracking_error_rad": tau,
                "ignored": 1}  # fmt: skip

    pts = filter_points(run, [0.004, 0.002, 0.02, 0.004])
    assert [p["tau_s"] for p in pts] == [0.002, 0.004, 0.02] and len(calls) == 3
    assert pts[0]["chattering"] == 500.0 and "ignored" not in pts[0]
    assert pts[2]["failed"] and "boom" in pts[2]["error"]
    with pytest.raises(ArgumentError):
        filter_points(run, [0.0])


def test_filter_study_of_two_designs_with_a_grid():
    """The path of the default study (the --quick fixture has no grid): every point of
    the grid, the rule's and the shared filter, each a run with that filter."""
    import warnings

    from sliding.study import DEFAULT_CONFIG, stages
    from sliding.study.comparison import VELOCITY_FILTER_TAU, run_comparison

    cfg = DEFAULT_CONFIG.replace(comparison_t_final=0.2, velocity_filter_grid=(8e-3,))
    ctx = stages.comparison_context(cfg, stages.setup(cfg))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rec, res = run_comparison(ctx, designs=("pd", "lqr"), tiers=("nominal_model",),
                                  hardware=("realistic",), compliant=False)  # fmt: skip
    assert rec["velocity_filter"]["grid_s"] == [8e-3]
    for name in ("pd", "lqr"):
        head = rec["nominal_model"][name]
        pts = rec["velocity_filter_study"]["nominal_model"][name]
        taus = [p["tau_s"] for p in pts]
        assert taus == sorted({head["velocity_filter_s"], VELOCITY_FILTER_TAU, 8e-3})
        assert all(not p["failed"] and math.isfinite(p["chattering"]) for p in pts)
        shared = rec["shared_filter"]["nominal_model"][name]
        assert shared["velocity_filter_s"] == VELOCITY_FILTER_TAU
        assert next(p for p in pts if p["shared"])["chattering"] == shared["chattering"]
    # the rule gives the slower loop (LQR) the slower filter
    fast = {n: abs(complex(*rec["nominal_model"][n]["fastest_pole"])) for n in ("pd", "lqr")}
    assert fast["lqr"] < fast["pd"]
    assert rec["nominal_model"]["lqr"]["velocity_filter_s"] > rec["nominal_model"]["pd"][
        "velocity_filter_s"]  # fmt: skip
    assert set(res["nominal_model"]) == {"pd", "lqr"}
