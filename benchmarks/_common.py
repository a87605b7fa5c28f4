"""Helpers shared by the benchmark scripts: timing and random orthogonal matrices.

The scripts run as ``python benchmarks/bench_*.py``, so this folder is on ``sys.path`` and
they import these helpers as ``from _common import ...``.
"""

import time

import numpy as np

__all__ = ["best_of", "best_of_interleaved", "orthogonal"]


def best_of_interleaved(funcs, repeat):
    """``[(best time, last result), ...]`` of each of ``funcs`` over ``repeat`` rounds.

    In each round every function runs once, in turn: the machine load changes during a run
    (the machine may be shared), and interleaving exposes all of them to the same load.
    """
    best = [np.inf] * len(funcs)
    out = [None] * len(funcs)
    for _ in range(repeat):
        for k, f in enumerate(funcs):
            t0 = time.perf_counter()
            out[k] = f()
            best[k] = min(best[k], time.perf_counter() - t0)
    return list(zip(best, out, strict=True))


def best_of(f, repeat=2):
    """``(best time, last result)`` of ``f()`` over ``repeat`` runs."""
    return best_of_interleaved([f], repeat)[0]


def orthogonal(n, rng):
    """A random orthogonal ``n x n`` matrix (Haar distributed: QR of a Gaussian matrix with
    the signs of ``diag(R)`` moved into ``Q``)."""
    Q, R = np.linalg.qr(rng.standard_normal((n, n)))
    return Q * np.sign(np.diag(R))
