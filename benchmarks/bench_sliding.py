"""Benchmark of sliding/: model construction, controller evaluation, the 5 s paper simulation.

Prints each time next to its baseline measured in the same run: real time for the
simulation (goal: at least 10x faster), the 1 ms period of a 1 kHz loop for the controller
(goal: a wide margin), the uncached construction for the cached one, numpy-only lambdified
kernels for the math-scalar ones, and the default integrator for the alternatives.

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

    per_call = _best(call, 5000)
    budget = 1e-3
    print("controller evaluation (sliding-mode law incl. reference, per call)")
    print(f"  {per_call * 1e6:7.1f} us   vs 1 kHz period 1000 us: margin {budget / per_call:6.1f}x")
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
    print("5 s paper simulation (sampled 1 kHz, ZOH, dopri5 per interval, projection)")
    print(f"  wall {best:6.3f} s   vs real time {t_real:.0f} s: {t_real / best:6.1f}x faster")
    print(f"  cpu  {cpu:6.3f} s   vs real time {t_real:.0f} s: {t_real / cpu:6.1f}x faster")
    return best


def bench_solvers(default_wall, quick):
    from sliding import paper

    print("integrator alternatives (paper run, 5 s; ratio = wall / default)")
    cases = [("sampled", m, {}) for m in ("dopri5", "dop853", "RK45", "RK23", "lsoda", "LSODA")]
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions and cases")
    args = parser.parse_args()
    from sliding import paper

    bench_construction()
    robot = paper.robot()
    bench_kernels(robot)
    bench_controller(robot)
    wall = bench_simulation(args.quick)
    bench_solvers(wall, args.quick)


if __name__ == "__main__":
    main()
