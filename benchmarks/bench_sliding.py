"""Benchmark of sliding/: the speed goals of issue 16, model construction, the controller,
the 5 s paper simulation and the integrator alternatives.

The three goals, each against a baseline measured in the same run:

1. ``design_pd`` on a five-link arm (:func:`sliding.models.planar_arm_on_line`) under 3 s;
   baseline: the symbolic path it replaced (the general Jacobians of the reduced residual
   differentiated and compiled, ``sliding.linearization._jacobian_functions``; skipped
   with ``--quick``, it takes minutes).
2. a 5 s paper simulation (1 kHz SMC, ZOH) at least 30x faster than real time, with the
   adaptive default integrator and with ``method="rk4"`` (one fixed step per sample, the
   fast path); beside real time, the ratio against the general sampled loop (numpy per
   sample, the path of a controller without the list interface) measured in the same run.
3. a 200-sample sweep of the study's designs at least 10x faster with the batched engine
   (``run_chunk(..., engine="batch")``) than with the per-sample path
   (``engine="per-sample"``), both in this process; the per-sample path is timed on a
   subset of the samples and extrapolated linearly (its cost is per sample).  The sweep's
   contact is compliant (each sample its stiffness); the same plants with the rigid
   contact are timed too (the cost of the compliant contact).

Then: real time for the simulation, the 1 ms period of a 1 kHz loop for the controller
(goal: a wide margin), the uncached construction for the cached one, numpy-only
lambdified kernels for the math-scalar ones, and the default integrator for the
alternatives.

Run: ``.venv/bin/python benchmarks/bench_sliding.py [--quick]``.
"""

import argparse
import itertools
import time
import timeit

import numpy as np
import sympy as sp


def _best(stmt, number, repeat=5):
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def bench_construction():
    from sliding import model as model_mod
    from sliding.models import three_link_on_line, two_link_on_circle

    rows = []
    for name, make in (
        ("two-link on circle", two_link_on_circle),
        ("three-link on line", three_link_on_line),
    ):
        model_mod._MODEL_CACHE.clear()
        model_mod._PARTITION_CACHE.clear()
        t0 = time.perf_counter()
        make()
        cold = time.perf_counter() - t0
        t0 = time.perf_counter()
        make()
        warm = time.perf_counter() - t0
        rows.append((name, cold, warm))
    print("model construction (derive + lambdify; cached rebuild)")
    for name, cold, warm in rows:
        print(
            f"  {name:22s} cold {cold * 1e3:8.1f} ms   cached {warm * 1e3:6.2f} ms   "
            f"ratio {cold / warm:6.0f}x"
        )


def bench_kernels(robot):
    from sliding.derivation import _row

    sym = robot.symbolic
    q, dq = robot.operating_point, np.array([0.3, 0.0])
    pl, cl = list(robot.nominal), robot._cl
    f_default = robot._f["plant"]
    h = sym.B * sp.Matrix(sym.dq) + sym.G
    jdq = sym.Jdot * sp.Matrix(sym.dq)
    args = [list(sym.q), list(sym.dq), list(sym.parameters), list(sym.constants)]
    exprs = (sym.D, _row(h), sym.J, _row(jdq), _row(sym.psi))
    f_numpy = sp.lambdify(args, exprs, modules="numpy", cse=True)
    t_def = _best(lambda: f_default(q.tolist(), dq.tolist(), pl, cl), 20000)
    t_np = _best(lambda: f_numpy(q, dq, np.array(pl), np.array(cl)), 20000)
    print("plant kernel (D, Bq'+G, J, J'q', psi in one call)")
    print(f"  numpy-only lambdify, array args  {t_np * 1e6:7.2f} us   (baseline)")
    print(f"  math scalars, list args (used)   {t_def * 1e6:7.2f} us   ratio {t_np / t_def:5.2f}x")


def bench_controller(robot):
    from sliding import paper

    ctrl = paper.controller(robot)
    q, dq = robot.operating_point, np.array([0.3, 0.0])
    lam, z = np.array([9.0]), np.array([0.01])
    counter = itertools.count()

    def call():
        # a new t each call (wrapping within the run): no cache hit, reference recomputed
        ctrl((next(counter) % 5000) * 1e-3, q, dq, lam, z)

    def call_update():
        ctrl.update((next(counter) % 5000) * 1e-3, q, dq, lam, z)

    per_call = _best(call, 5000)
    per_update = _best(call_update, 5000)
    budget = 1e-3
    print("controller evaluation (sliding-mode law incl. reference, per call)")
    print(f"  output (all signals)   {per_call * 1e6:7.1f} us   vs 1 kHz period 1000 us: margin "
          f"{budget / per_call:6.1f}x")  # fmt: skip
    print(f"  update (the simulator) {per_update * 1e6:7.1f} us   vs 1 kHz period 1000 us: margin "
          f"{budget / per_update:6.1f}x")  # fmt: skip
    return per_call


def bench_simulation(quick):
    from sliding import paper

    paper.run(t_final=0.2)  # warm-up (model cache)
    reps = 2 if quick else 5  # best of N: the timing of one run varies by tens of per cent
    t_real = paper.T_FINAL
    walls, cpus = [], []
    for _ in range(reps):
        c0 = time.process_time()
        walls.append(paper.run().info["wall_time"])
        cpus.append(time.process_time() - c0)
    best, cpu = min(walls), min(cpus)
    print("5 s paper simulation (sampled 1 kHz, ZOH, default integrator, projection)")
    print(f"  wall {best:6.3f} s   vs real time {t_real:.0f} s: {t_real / best:6.1f}x faster")
    print(f"  cpu  {cpu:6.3f} s   vs real time {t_real:.0f} s: {t_real / cpu:6.1f}x faster")
    return best


def bench_solvers(default_wall, quick):
    from sliding import paper

    print("integrator alternatives (paper run, 5 s; ratio = wall / default)")
    cases = [
        ("sampled", m, {}) for m in ("dopri5", "rk4", "dop853", "RK45", "RK23", "lsoda", "LSODA")
    ]
    if not quick:
        cases += [("sampled", m, {}) for m in ("Radau", "BDF")]
    cases += [
        ("continuous, 1 ms sensor", m, {"sample_time": None, "sensor_tau": 1e-3})
        for m in ("LSODA", "BDF", "Radau", "RK45")
    ]
    cases += [("continuous, exact loop", "LSODA", {"sample_time": None})]
    ref = paper.run(rtol=1e-12, atol=1e-13)
    for label, method, kw in cases:
        res = paper.run(method=method, **kw)
        err = np.max(np.abs(res.q[:, 0] - ref.q[:, 0]))
        print(
            f"  {label:24s} {method:7s} wall {res.info['wall_time']:6.2f} s  "
            f"ratio {res.info['wall_time'] / default_wall:5.2f}  rhs {res.info['n_rhs']:7d}  "
            f"|q1 - q1_ref| {err:8.1e}  TV(u1) {res.metrics.chattering[0]:6.1f}"
        )


def goal_design_pd(quick):
    """Goal 1: design_pd on a five-link arm (the symbolic work done at construction)."""
    from sliding import design_pd
    from sliding.linearization import _JACOBIAN_CACHE, _jacobian_functions
    from sliding.models import planar_arm_on_line

    t0 = time.perf_counter()
    robot = planar_arm_on_line()
    construct = time.perf_counter() - t0
    poles = -10.0 * np.arange(1.0, 2 * (robot.n - robot.m) + 1)
    walls = []
    for _ in range(2 if quick else 3):
        t0 = time.perf_counter()
        pd = design_pd(robot, force=5.0, motion_poles=poles, force_poles=[-50.0])
        walls.append(time.perf_counter() - t0)
    wall = min(walls)
    err = float(np.max(np.abs(np.sort(pd.poles.real) - np.sort(np.r_[poles, -50.0]))))
    print(f"goal 1: design_pd on a {robot.n}-link arm on a line (goal < 3 s)")
    print(f"  model construction (sympy, once, cached)  {construct:7.2f} s")
    print(f"  design_pd                                 {wall:7.3f} s   pole error {err:.1e}")
    if quick:
        print("  baseline (symbolic Jacobians of the reduced residual): skipped (--quick)")
        return wall
    _JACOBIAN_CACHE.clear()
    t0 = time.perf_counter()
    k = robot.n - robot.m
    _jacobian_functions(robot, "reduced")(
        robot.operating_point.tolist(), [0.0] * k, [0.0] * k, [5.0], robot.nominal.tolist(),
        robot._cl,
    )  # fmt: skip
    base = time.perf_counter() - t0 + wall
    print(f"  baseline: symbolic Jacobians + design     {base:7.1f} s   ratio {base / wall:6.0f}x")
    return wall


class _GeneralLoop:
    """The paper's controller without its list interface (``_update_lists``): simulated by
    the general sampled loop (numpy arrays per sample, the KKT kernel and a pivoted solve
    per evaluation), the baseline of goal 2."""

    def __init__(self, ctrl):
        self._ctrl = ctrl

    def __getattr__(self, name):
        if name == "_update_lists":
            raise AttributeError(name)
        return getattr(self._ctrl, name)


def goal_simulation(quick):
    """Goal 2: the 5 s paper simulation against real time, for both integrators.

    The adaptive ``dopri5`` (the default, the paper's reference runs) and the fixed-step
    ``method="rk4"`` (the fast path), interleaved in the same run with the baseline, the
    general sampled loop with ``dopri5`` (:class:`_GeneralLoop`; best of N; wall and
    process time, the latter less sensitive to other processes on the machine), with the
    agreement of the runs and the step-halving estimate of the fixed step.
    """
    from sliding import paper, simulate

    def general():
        rb = paper.robot()
        ctrl = _GeneralLoop(paper.controller(rb))
        return simulate(rb, ctrl, t_final=paper.T_FINAL, alpha=paper.ALPHA_TRUE, q0=paper.Q0,
                        dq0=(0.0, 0.0))  # fmt: skip

    paper.run(t_final=0.2)  # warm-up (model cache, kernels)
    paper.run(t_final=0.2, method="rk4")
    reps = 3 if quick else 7
    cases = {
        "general": general,
        "dopri5": paper.run,
        "rk4": lambda: paper.run(method="rk4"),
    }
    runs = {}
    walls = {name: [] for name in cases}
    cpus = {name: [] for name in cases}
    for _ in range(reps):
        for name, run in cases.items():
            c0 = time.process_time()
            res = run()
            cpus[name].append(time.process_time() - c0)
            walls[name].append(res.info["wall_time"])
            runs[name] = res
    T = paper.T_FINAL
    base_w, base_c = min(walls["general"]), min(cpus["general"])
    print("goal 2: 5 s paper simulation, 1 kHz SMC (goal: >= 30x faster than real time)")
    for name, label in (
        ("general", "baseline: general loop"),
        ("dopri5", "adaptive dopri5 (default)"),
        ("rk4", 'fixed-step "rk4" (fast)'),
    ):
        w, c = min(walls[name]), min(cpus[name])
        print(f"  {label:26s} wall {w:6.3f} s: {T / w:5.1f}x real time   "
              f"cpu {c:6.3f} s: {T / c:5.1f}x   vs baseline {base_w / w:4.2f}x wall, "
              f"{base_c / c:4.2f}x cpu   (best of {reps})")  # fmt: skip
    a, b, g = runs["dopri5"], runs["rk4"], runs["general"]
    print(f"  rk4 / dopri5 wall ratio {min(walls['rk4']) / min(walls['dopri5']):5.2f};  "
          f"|q_rk4 - q_dopri5| {np.max(np.abs(a.q - b.q)):.1e} rad;  |q_dopri5 - q_general| "
          f"{np.max(np.abs(a.q - g.q)):.1e} rad;  step-halving estimate "
          f"{b.info['rk4_local_error_q']:.1e} rad per step")  # fmt: skip
    return min(walls["rk4"])


def _sweep_config(t_final):
    import math

    from sliding import design_pd, paper
    from sliding.study._sweep import DESIGNS, SweepConfig, _setup

    robot, _ = _setup()
    q0 = robot.complete([math.radians(15.0)])
    kw = dict(q0=q0, force=10.0, motion_poles=[-30, -60], force_poles=[-50])
    pd, pdt = design_pd(robot, **kw), design_pd(robot, derivative="toolbox", **kw)
    try:
        from sliding.study.config import SWEEP_DESIGNS as designs
    except ImportError:  # pragma: no cover - the study's config moved
        designs = DESIGNS
    return SweepConfig(
        seed=0, designs=tuple(designs), alpha_nominal=paper.ALPHA_TRUE,
        alpha_bound=paper.ALPHA_BOUND, scale_low=0.5, scale_high=2.0,
        pd_Kp=tuple(map(tuple, pd.Kp)), pd_Kd=tuple(map(tuple, pd.Kd)), pd_filter_tau=0.04,
        k_f=50.0, t_final=t_final, pd_toolbox_Kp=tuple(map(tuple, pdt.Kp)),
        pd_toolbox_Kd=tuple(map(tuple, pdt.Kd)),
    )  # fmt: skip


def goal_sweep(quick):
    """Goal 3: a 200-sample sweep, batched against per sample (one process each)."""
    import dataclasses

    from sliding.study._sweep import run_chunk

    samples = 50 if quick else 200  # --quick: a 50-sample sweep
    subset = 2 if quick else 4
    cfg = _sweep_config(5.0)
    run_chunk(cfg, [0], engine="batch")  # warm-up: kernels, reference memo
    t0 = time.perf_counter()
    _, batched = run_chunk(cfg, list(range(samples)), engine="batch")
    t_batch = time.perf_counter() - t0
    # the same plants with the rigid contact (the sweep before the compliant contact acted)
    rigid = dataclasses.replace(cfg, ranges=dataclasses.replace(
        cfg.ranges, contact_stiffness=(float("inf"), float("inf"))))  # fmt: skip
    t0 = time.perf_counter()
    run_chunk(rigid, list(range(samples)), engine="batch")
    t_rigid = time.perf_counter() - t0
    k = cfg.ranges.contact_stiffness
    print(f"goal 3 (cost of the contact): batched sweep of {samples} samples, compliant "
          f"{k[0]:.0e}..{k[1]:.0e} N/m {t_batch:7.1f} s, rigid {t_rigid:7.1f} s, "
          f"ratio {t_batch / t_rigid:5.1f}x")  # fmt: skip
    t0 = time.perf_counter()
    _, per = run_chunk(cfg, list(range(subset)), engine="per-sample")
    t_per = (time.perf_counter() - t0) * samples / subset
    diff = np.nanmax(np.abs(batched[:subset] - per) / (1e-9 + np.abs(per)))
    cols = cfg.columns()
    track = [j for j, c in enumerate(cols) if c.endswith(".max_tracking_error_rad")]
    d_track = np.nanmax(np.abs(batched[:subset, track] - per[:, track]))
    worst = cols[int(np.nanargmax(np.nanmax(np.abs(batched[:subset] - per)
                                            / (1e-9 + np.abs(per)), axis=0)))]  # fmt: skip
    print(f"goal 3: sweep of {samples} samples x {len(cfg.designs)} designs, 5 s each "
          f"(goal: >= 10x; {', '.join(cfg.designs)})")  # fmt: skip
    print(f"  batched engine (one process)       {t_batch:7.1f} s")
    print(f"  per-sample path (one process)      {t_per:7.1f} s   (timed on {subset} samples, "
          f"x {samples // subset})   ratio {t_per / t_batch:5.1f}x")  # fmt: skip
    print(
        f"  on those samples: max tracking error agrees to {d_track:.1e} rad; largest "
        f"relative difference of any metric {diff:.1e} ({worst}; the force errors of a "
        "plant in the SMC's sampled limit cycle depend on the integrator, see docs/study.rst)"
    )
    return t_batch, t_per


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions and cases")
    args = parser.parse_args()
    from sliding import paper

    goal_design_pd(args.quick)
    goal_simulation(args.quick)
    goal_sweep(args.quick)
    print()
    bench_construction()
    robot = paper.robot()
    bench_kernels(robot)
    bench_controller(robot)
    wall = bench_simulation(args.quick)
    bench_solvers(wall, args.quick)


if __name__ == "__main__":
    main()
