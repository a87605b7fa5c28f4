"""Benchmark of descriptor.minimal_realization against one QZ and python-control.

Two families of padded systems of order ``n`` (default 400) with ``m`` inputs and outputs
(default 4), hidden by random orthogonal transformations:

(a) descriptor: a minimal part of order ``0.4 n`` (finite modes with E = I plus two
    nilpotent chains of length 3 realizing ``c b' s^2``), padded with ``0.3 n``
    uncontrollable finite modes (coupled into the minimal part, seen by the output),
    unobservable infinite chains of length 3 over ``0.15 n`` states (driven by the
    uncontrollable modes) and ``0.15 n`` non-dynamic modes (driven by the uncontrollable
    modes, seen by the output).  The padding is not reached through the inputs: a
    reachable part made of a random system of order ~0.7 n with m inputs is numerically
    uncontrollable (its staircase pivots fall to the rounding level), and no tolerance
    recovers its order;
(b) state space (E = I): a minimal part of order ``0.6 n`` plus ``0.4 n`` uncontrollable
    modes, for the comparison with ``control.minimal_realization`` (SLICOT TB01PD).

It times ``minimal_realization`` (with its residual checks), one ``scipy.linalg.qz`` of the
pencil (the cost floor named by the performance goal: at most twice its time) and, for (b),
python-control.  For (b) ``minimal_realization`` runs SLICOT TB01PD twice (``job="C"``,
then ``"O"``: python-control runs it once with ``job="M"``, the same work), certifies its
staircase forms (an SVD of every pivot) and checks the transfer matrix at two real points
(two real LU factorizations of order ``n`` and two of the minimal order), so its time is
about ``1 + (checks) / (TB01PD)`` that of python-control; the line ``(b) without TB01PD``
gives the time of the staircases alone (``--staircases``).  It prints the orders found
and the accuracy ``max_k ||G_r(s_k) - G(s_k)|| / ||G(s_k)||`` at 8 points with
``|s + 0.1| = 3``.  Timings are the best of ``--repeat`` interleaved rounds in the same
run (the machine may be shared: compare ratios, not seconds).

The BLAS runs on one thread unless ``--threads=K`` is given (set before numpy is
imported): on a shared machine, threads of several processes competing for the cores make
the blocked operations erratically slower and the ratios meaningless.  Several orders can
be given (``--n 100 200 400``); the last lines then give the growth exponents of the
times, ``log(t_2 / t_1) / log(n_2 / n_1)``.

Run: ``.venv/bin/python benchmarks/bench_minreal.py [--n 400 ...] [--m 4] [--repeat 3]
[--threads=1] [--staircases]``.
"""

import os
import sys

THREADS = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--threads=")), "1")
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = THREADS

import argparse  # noqa: E402
import warnings  # noqa: E402

import control as ct  # noqa: E402
import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402
from _common import best_of_interleaved, orthogonal  # noqa: E402

import descriptor as ds  # noqa: E402
from descriptor.exceptions import IllConditionedWarning  # noqa: E402


def well_conditioned_part(k, m, rng):
    """A minimal ``(A, B, C)`` of order ``k`` (a multiple of ``m``) that is far from
    uncontrollable and unobservable: block lower bidiagonal ``A`` with sub-diagonal blocks
    ``3 I`` and small diagonal blocks, ``B = [I; 0]``, ``C = [0, I]``.  Both staircases
    then have pivots ``3`` against ``||A||_2 ~ 3.2``: rounding errors grow like
    ``(||A|| / pivot)^steps``, which stays small.  (A random system of this order with
    few inputs is numerically uncontrollable: its staircase pivots fall to the rounding
    level, and no method or tolerance recovers its order.)"""
    nb = k // m
    A = 3.0 * np.kron(np.eye(nb, k=-1), np.eye(m))
    for i in range(nb):
        blk = slice(i * m, (i + 1) * m)
        A[blk, blk] = 0.05 * rng.standard_normal((m, m)) - 0.1 * np.eye(m)
    B = np.zeros((k, m))
    B[:m] = np.eye(m)
    C = np.zeros((m, k))
    C[:, k - m :] = np.eye(m)
    return A, B, C


def descriptor_case(n, m, rng):
    nmin_f = (int(0.4 * n) - 6) // m * m
    n_unc, n_nd = int(0.3 * n), int(0.15 * n)
    n_oc = n - (nmin_f + 6) - n_unc - n_nd
    nmin = nmin_f + 6
    A = np.zeros((n, n))
    E = np.zeros((n, n))
    B = np.zeros((n, m))
    C = np.zeros((m, n))
    f = slice(0, nmin_f)
    A[f, f], B[f], C[:, f] = well_conditioned_part(nmin_f, m, rng)
    E[f, f] = np.eye(nmin_f)
    for i, off in enumerate((nmin_f, nmin_f + 3)):
        c = slice(off, off + 3)
        A[c, c] = np.eye(3)
        E[c, c] = np.eye(3, k=1)
        B[off + 2, i] = 1.0
        C[i, off] = 1.0
    u = slice(nmin, nmin + n_unc)
    A[u, u] = rng.standard_normal((n_unc, n_unc)) / np.sqrt(n_unc) - 2 * np.eye(n_unc)
    E[u, u] = np.eye(n_unc)
    A[:nmin, u] = rng.standard_normal((nmin, n_unc)) / np.sqrt(n)
    C[:, u] = rng.standard_normal((m, n_unc))
    o = slice(nmin + n_unc, nmin + n_unc + n_oc)
    A[o, o] = np.eye(n_oc)
    E[o, o] = np.kron(np.eye(n_oc // 3 + 1), np.eye(3, k=1))[:n_oc, :n_oc]
    A[o, u] = rng.standard_normal((n_oc, n_unc)) / np.sqrt(n)  # unseen, not reached
    d = slice(n - n_nd, n)
    A[d, d] = np.eye(n_nd)
    A[d, u] = rng.standard_normal((n_nd, n_unc)) / np.sqrt(n)
    C[:, d] = rng.standard_normal((m, n_nd))
    Q, Z = orthogonal(n, rng), orthogonal(n, rng)
    G = ds.dss(Q @ A @ Z, Q @ B, C @ Z, rng.standard_normal((m, m)), Q @ E @ Z)
    return G, nmin


def state_space_case(n, m, rng):
    n1 = int(0.6 * n) // m * m
    A = rng.standard_normal((n, n)) / np.sqrt(n) - 2 * np.eye(n)
    A[n1:, :n1] = 0.0
    B = np.zeros((n, m))
    C = rng.standard_normal((m, n))
    A[:n1, :n1], B[:n1], C[:, :n1] = well_conditioned_part(n1, m, rng)
    Q = orthogonal(n, rng)
    return ct.ss(Q @ A @ Q.T, Q @ B, C @ Q.T, 0), n1


def accuracy(Gr, G, pts):
    a, b = Gr(pts, squeeze=False), G(pts, squeeze=False)
    return float(np.max(np.linalg.norm(a - b, axis=(0, 1)) / np.linalg.norm(b, axis=(0, 1))))


def run(n, m, repeat, pts, staircases=False):
    """Times and accuracies of both families at order ``n``; returns the ratios."""
    rng = np.random.default_rng(0)
    G, nmin = descriptor_case(n, m, rng)
    A, E = np.asarray(G.A), np.asarray(G.E)
    (t_qz, _), (t_mr, Gm) = best_of_interleaved(
        [lambda: sla.qz(A, E, output="real"), lambda: ds.minimal_realization(G)], repeat
    )
    print(f"(a) descriptor, n = {n}, m = p = {m}, minimal order {nmin}")
    print(f"    minimal_realization: order {Gm.nstates}, {t_mr:.3f} s")
    print(f"    one QZ of (A, E):    {t_qz:.3f} s    ratio {t_mr / t_qz:.2f} (goal <= 2)")
    print(f"    accuracy: {accuracy(Gm, G, pts):.2e}")

    P, n1 = state_space_case(n, m, rng)
    Gp = ds.dss(P)
    import descriptor.realization as R

    def without_tb01pd():
        fast, R.state_space_reduction = R.state_space_reduction, lambda *args: None
        try:
            return ds.minimal_realization(Gp)
        finally:
            R.state_space_reduction = fast

    funcs = [
        lambda: sla.qz(np.asarray(P.A), np.eye(n), output="real"),
        lambda: ct.minimal_realization(P, verbose=False),
        lambda: ds.minimal_realization(Gp),
    ]
    (t_qz2, _), (t_ct, Pr), (t_mr2, Gr), *extra = best_of_interleaved(
        funcs + ([without_tb01pd] if staircases else []), repeat
    )
    print(f"(b) state space (E = I), n = {n}, m = p = {m}, minimal order {n1}")
    print(f"    minimal_realization:          order {Gr.nstates}, {t_mr2:.3f} s")
    print(f"    control.minimal_realization:  order {Pr.nstates}, {t_ct:.3f} s")
    print(
        f"    ratio to python-control {t_mr2 / t_ct:.2f} (goal <= 1.5); to one QZ "
        f"{t_mr2 / t_qz2:.2f} ({t_qz2:.3f} s)"
    )
    print(
        f"    accuracy: descriptor {accuracy(Gr, Gp, pts):.2e}, python-control "
        f"{accuracy(ds.dss(Pr), Gp, pts):.2e}"
    )
    if extra:
        ((t_st, Gs),) = extra
        print(
            f"    (b) without TB01PD (staircases): order {Gs.nstates}, {t_st:.3f} s, ratio "
            f"{t_st / t_ct:.2f}, accuracy {accuracy(Gs, Gp, pts):.2e}"
        )
    return t_mr, t_qz, t_mr2, t_ct


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, nargs="+", default=[400])
    parser.add_argument("--m", type=int, default=4)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--threads", default=THREADS, help="BLAS threads (--threads=K)")
    parser.add_argument(
        "--staircases", action="store_true", help="also time (b) without the TB01PD path"
    )
    args = parser.parse_args()
    # |s + 0.1| = 3, the gain of the chains of the test systems: there G and its
    # evaluation are well conditioned (near the origin G has entries of size 3^(n/m),
    # far out of size (3/|s|)^(n/m))
    pts = -0.1 + 3.0 * np.exp(1j * np.linspace(0.2, 2.9, 8))
    warnings.simplefilter("ignore", IllConditionedWarning)
    print(f"BLAS threads: {THREADS}")
    rows = [(n, *run(n, args.m, args.repeat, pts, args.staircases)) for n in args.n]
    if len(rows) > 1:
        print("   n   (a) t/QZ   (b) t/python-control")
        for n, t_mr, t_qz, t_mr2, t_ct in rows:
            print(f"{n:5d}   {t_mr / t_qz:8.2f}   {t_mr2 / t_ct:8.2f}")
        names = ("(a) minimal_realization", "(a) QZ", "(b) minimal_realization", "(b) control")
        for (n1, *t1), (n2, *t2) in zip(rows, rows[1:], strict=False):
            growth = ", ".join(
                f"{name} {np.log(b / a) / np.log(n2 / n1):.2f}"
                for name, a, b in zip(names, t1, t2, strict=True)
            )
            print(f"growth exponents {n1} -> {n2}: {growth}")


if __name__ == "__main__":
    main()
