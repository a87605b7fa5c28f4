"""Benchmark of the pencil layer: pencil_structure against scipy's QZ and SLICOT AG08BD.

For each size ``n`` (default 50, 100, 200, 400, 800) and two pencils,

(a) a generic regular pencil (random ``A``, ``E``; ``E`` nonsingular),
(b) a square singular pencil with a nontrivial structure hidden by random orthogonal
    transformations: right blocks ``L_3, L_1``, left blocks ``L_2^T, L_0^T``, ``n/20``
    Jordan blocks at infinity of orders 1, 2, 3 (``n/10`` infinite eigenvalues) and a
    finite part ``(W U T U', W)`` with ``T`` diagonal in ``[-2, 2]``,

and (c) the single-input controllability pencil ``[sI - A, -b]`` (``n x (n+1)``, one right
block ``L_n``: ``n`` staircase steps, the worst case for the number of steps), it times
``pencil_structure`` (full structure, finite eigenvalues included), one
``scipy.linalg.qz`` of the same pencil (for (c): of ``(A, I)``; the cost floor named by the
performance goal: at most twice its time), a direct ``slycot.ag08bd`` call (structure and
the regular finite part, without its eigenvalues) and the same call followed by the QZ
eigenvalues of its finite part (``scipy.linalg.eigvals``; the baseline named by the goal,
without any validation or scaling check), and prints the ratios.
Timings are the best of ``--repeat`` interleaved rounds (more for the fast sizes, until
``MIN_SECONDS`` is spent) in the same run (the machine may be shared: compare ratios, not
seconds).

The rank decisions are recorded in every run (``PencilStructure.decisions``).  After the
table, the scaling exponent of each case: the slope of ``log(time)`` against ``log(n)``
(least squares over the sizes run, e.g. ``--sizes 100 200 400 800 1600``).

Run: ``.venv/bin/python benchmarks/bench_pencil.py [--sizes 50 100] [--repeat 3]``, or
``--quick`` for small sizes (a smoke run).
"""

import argparse
import time

import numpy as np
import scipy.linalg as sla

from descriptor.pencil import pencil_structure
from descriptor.pencil._slicot import ag08bd


def random_orthogonal(n, rng):
    Q, R = np.linalg.qr(rng.standard_normal((n, n)))
    return Q * np.sign(np.diag(R))


def generic_pencil(n, rng):
    return rng.standard_normal((n, n)), rng.standard_normal((n, n)), None


def structured_pencil(n, rng):
    """Square singular pencil of order n with known structure, hidden orthogonally."""
    blocks = []
    right, left = (3, 1), (2, 0)
    for k in right:
        blocks.append(
            (np.hstack([np.zeros((k, 1)), np.eye(k)]), np.hstack([np.eye(k), np.zeros((k, 1))]))
        )
    for k in left:
        blocks.append(
            (np.vstack([np.zeros((1, k)), np.eye(k)]), np.vstack([np.eye(k), np.zeros((1, k))]))
        )
    used = sum(k + 1 for k in right) + sum(left)
    n_blocks_inf = max(1, n // 20)
    orders = [1 + (i % 3) for i in range(n_blocks_inf)]
    for h in orders:
        blocks.append((np.eye(h), np.eye(h, k=1)))
    nf = n - used - sum(orders)
    # finite part with eigenvalues in the disc |s| <= 2 and a well-conditioned E_f: finite
    # eigenvalues of large modulus next to Kronecker blocks make the structure itself
    # ill-posed at the default tolerance (staircase noise grows like |lambda|^k)
    T = np.diag(rng.uniform(-2.0, 2.0, nf))
    Uf = random_orthogonal(nf, rng)
    W = random_orthogonal(nf, rng) @ np.diag(10.0 ** rng.uniform(-0.3, 0.3, nf)) @ Uf.T
    blocks.append((W @ Uf @ T @ Uf.T, W))
    rows = sum(b[0].shape[0] for b in blocks)
    cols = sum(b[0].shape[1] for b in blocks)
    assert rows == cols == n
    A = np.zeros((n, n))
    E = np.zeros((n, n))
    i = j = 0
    for Ab, Eb in blocks:
        p, q = Ab.shape
        A[i : i + p, j : j + q] = Ab
        E[i : i + p, j : j + q] = Eb
        i += p
        j += q
    U, V = random_orthogonal(n, rng), random_orthogonal(n, rng)
    expected = dict(
        right=tuple(sorted(right)),
        left=tuple(sorted(left)),
        infinite=tuple(sorted(orders)),
        n_finite=nf,
    )
    return U @ A @ V, U @ E @ V, expected


def single_input_pencil(n, rng):
    """[sI - A, -b] with a random (controllable) pair: one right block L_n."""
    A = rng.standard_normal((n, n)) / np.sqrt(n)
    b = rng.standard_normal((n, 1))
    M = np.hstack([A, -b])
    N = np.hstack([np.eye(n), np.zeros((n, 1))])
    return M, N, dict(right=(n,), left=(), infinite=(), n_finite=0)


#: Small sizes run more rounds (up to ``MAX_ROUNDS``) until the rounds have taken this long:
#: a millisecond run is easily disturbed on a shared machine, and its best of three is not
#: representative.
MIN_SECONDS = 0.5
MAX_ROUNDS = 50

#: Calls faster than this are timed warm (see :func:`best_times`); slower ones, whose
#: caches are refilled many times over within the call, are not worth a second call.
WARM_BELOW = 0.25


def best_times(funcs, args, repeat):
    """Best time of each function over at least ``repeat`` rounds (more for fast calls, see
    ``MIN_SECONDS``); the rounds interleave the functions so that a change of machine load
    affects all of them alike.

    A first untimed call of every function tells whether they are fast (under
    ``WARM_BELOW`` seconds); then, within a round, every timed call follows an untimed call
    of the same function on the same data, so that every function is timed warm: without
    it the baseline
    ``ag08bd + eigenvalues`` ran right after ``ag08bd`` on the same data (its code and data
    in the caches) and ``pencil_structure`` right after other code, so that at order 100
    the ratios depended on the order of the functions within a round.
    """
    # round 0: every function once (cold); fast ones are then timed warm and round 0 is
    # only their warm-up, slow ones keep it as their first round
    first, outs = [], [None] * len(funcs)
    for k, (func, a) in enumerate(zip(funcs, args, strict=True)):
        t0 = time.perf_counter()
        outs[k] = func(*a)
        first.append(time.perf_counter() - t0)
    warm = max(first) < WARM_BELOW
    best = [np.inf] * len(funcs) if warm else list(first)
    rounds, spent = (0, 0.0) if warm else (1, sum(first))
    while rounds < repeat or (spent < MIN_SECONDS and rounds < MAX_ROUNDS):
        for k, (func, a) in enumerate(zip(funcs, args, strict=True)):
            if warm:
                func(*a)
            t0 = time.perf_counter()
            outs[k] = func(*a)
            dt = time.perf_counter() - t0
            best[k] = min(best[k], dt)
            spent += dt
        rounds += 1
    return best, outs


def _ag08bd_structure(A, E):
    """The baseline: AG08BD (default tolerance) plus the QZ eigenvalues of its finite part."""
    out = ag08bd(A, E)
    Af, Ef = out["Af"], out["Ef"]
    return out, (sla.eigvals(Af, Ef, check_finite=False) if Af.size else np.zeros(0))


def run(sizes, repeat):
    rng = np.random.default_rng(2024)
    print(
        f"{'case':<13}{'n':>5}{'structure':>11}{'qz':>9}{'ag08bd':>9}{'ag08bd+eig':>12}"
        f"{'struct/qz':>11}{'struct/ag08bd':>15}{'struct/(ag08bd+eig)':>21}  check"
    )
    cases = (
        ("generic", generic_pencil),
        ("structured", structured_pencil),
        ("single-input", single_input_pencil),
    )
    times = {}
    for kind, make in cases:
        for n in sizes:
            A, E, expected = make(n, rng)
            square = (A, E) if A.shape[0] == A.shape[1] else (A[:, :n], E[:, :n])
            (t_st, t_qz, t_ag, t_age), (st, _, _, _) = best_times(
                (pencil_structure, sla.qz, ag08bd, _ag08bd_structure),
                ((A, E), square, (A, E), (A, E)),
                repeat,
            )
            if expected is None:
                check = "ok" if (st.regular and st.n_finite == n) else f"WRONG {st!r}"
            else:
                ok = (
                    st.right_indices == expected["right"]
                    and st.left_indices == expected["left"]
                    and st.infinite_divisors == expected["infinite"]
                    and st.n_finite == expected["n_finite"]
                )
                check = "ok" if ok else "WRONG structure"
            print(
                f"{kind:<13}{n:>5}{t_st:>10.3f}s{t_qz:>8.3f}s{t_ag:>8.3f}s{t_age:>11.3f}s"
                f"{t_st / t_qz:>11.2f}{t_st / t_ag:>15.2f}{t_st / t_age:>21.2f}  {check}",
                flush=True,
            )
            times.setdefault(kind, []).append((n, t_st, t_age))
    if len(sizes) > 1:
        print("scaling exponent (slope of log time vs log n), structure / ag08bd+eig:")
        for kind, rows in times.items():
            n, t, ta = (np.array(x, dtype=float) for x in zip(*rows, strict=True))
            slope = np.polyfit(np.log(n), np.log(t), 1)[0]
            slope_ag = np.polyfit(np.log(n), np.log(ta), 1)[0]
            print(f"  {kind:<13} {slope:5.2f} / {slope_ag:5.2f}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[50, 100, 200, 400, 800])
    parser.add_argument("--repeat", type=int, default=3, help="rounds (best time is kept)")
    parser.add_argument("--quick", action="store_true", help="small sizes (25, 50, 100)")
    args = parser.parse_args(argv)
    run([25, 50, 100] if args.quick else args.sizes, 1 if args.quick else args.repeat)


if __name__ == "__main__":
    main()
