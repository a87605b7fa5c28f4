"""Norms and balanced reduction of index-1 descriptor systems (n = 120 and 400).

Baselines measured in the same run, on the exact proper reduction (``descriptor.to_ss``,
whose time is included in the baseline):

* ``control.linfnorm`` (SLICOT AB13DD, ``tol=1e-10``) against :func:`descriptor.linfnorm`;
* ``control.system_norm(p=2)`` against :func:`descriptor.h2norm` (strictly proper systems);
* ``control.balanced_reduction`` (SLICOT AB09AD) against
  :func:`descriptor.balanced_reduction` (n = 400, order 20).

Accuracy of the L-infinity norms against a certified reference: the descriptor result is
checked against ``sigma_max`` at its frequency (a lower bound) and a dense sweep, and
AB13DD's value against the same.  Prints times and ratios (descriptor time / baseline time;
the goal is <= 1.5).

BLAS runs single-threaded (``OPENBLAS_NUM_THREADS=1`` unless set): on a shared machine
multithreaded LAPACK calls on matrices of a few hundred rows were measured 5-10x slower
than single-threaded ones, which would make the ratios meaningless.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import control as ct  # noqa: E402
import numpy as np  # noqa: E402
import scipy.linalg as sla  # noqa: E402
from _common import best_of  # noqa: E402

import descriptor as ds  # noqa: E402


def index1_system(n, rng, m=2, p=2):
    """Stable index-1 system with n/3 algebraic variables, hidden by orthogonal transforms."""
    nalg = n // 3
    r = n - nalg
    blocks, k = [], 0
    while k < r:
        if k + 1 < r:
            a, b = -rng.uniform(0.05, 2.0), rng.uniform(0.2, 20.0)
            blocks.append(np.array([[a, b], [-b, a]]))
            k += 2
        else:
            blocks.append(np.array([[-1.0]]))
            k += 1
    V = np.linalg.qr(rng.standard_normal((r, r)))[0]
    A = rng.standard_normal((n, n)) * 0.1
    A[:r, :r] = V @ sla.block_diag(*blocks) @ V.T
    A[:r, r:] = 0.0
    A[r:, r:] = rng.standard_normal((nalg, nalg)) + 4 * np.eye(nalg)
    B = rng.standard_normal((n, m))
    C = rng.standard_normal((p, n))
    E = np.diag([1.0] * r + [0.0] * nalg)
    U = np.linalg.qr(rng.standard_normal((n, n)))[0]
    W = np.linalg.qr(rng.standard_normal((n, n)))[0]
    G = ds.dss(U @ A @ W, U @ B, C @ W, np.zeros((p, m)), U @ E @ W)
    return G


def baseline_linf(G):
    """python-control's L-infinity norm on the exact proper reduction (included)."""
    P = ds.to_ss(G)
    return P, ct.linfnorm(P, 1e-10)


def sweep_max(P, w):
    return max(np.linalg.svd(P(1j * x), compute_uv=False)[0] for x in w)


def main():
    rng = np.random.default_rng(14)
    for n in (120, 400):
        G = index1_system(n, rng)
        t_base, (P, ref) = best_of(lambda G=G: baseline_linf(G))
        t_ds, (g, w) = best_of(lambda G=G: ds.linfnorm(G))
        # strictly proper version for H2: G(inf) = D0 cancelled
        D0 = P.D
        G2 = ds.dss(G.A, G.B, G.C, G.D - D0, G.E)
        t_base2, h_ref = best_of(lambda G2=G2: ct.system_norm(ds.to_ss(G2), 2))
        t_ds2, h = best_of(lambda G2=G2: ds.h2norm(G2))
        at_peak = np.linalg.svd(P(1j * w), compute_uv=False)[0]
        wsw = np.concatenate([np.linspace(0.0, 2 * max(w, 1.0), 4000)])
        sw = max(sweep_max(P, wsw), at_peak)
        print(f"n = {n}")
        print(
            f"  linfnorm: descriptor {t_ds:.3f} s, AB13DD on to_ss {t_base:.3f} s, "
            f"ratio {t_ds / t_base:.2f}"
        )
        print(
            f"    value {g:.15g} at w = {w:.6g} (sigma_max there {at_peak:.15g}); "
            f"AB13DD {ref[0]:.15g} at {ref[1]:.6g}; sweep max {sw:.15g}"
        )
        print(
            f"    relative error vs certified lower bound: descriptor "
            f"{abs(g - max(at_peak, sw)) / g:.2e}, AB13DD {abs(ref[0] - max(at_peak, sw)) / g:.2e}"
        )
        print(
            f"  h2norm:   descriptor {t_ds2:.3f} s, python-control on to_ss {t_base2:.3f} s, "
            f"ratio {t_ds2 / t_base2:.2f}, relative difference {abs(h - h_ref) / h_ref:.2e}"
        )
    n = 400
    G = index1_system(n, rng)
    r = 20
    t_base, Pr = best_of(lambda: ct.balanced_reduction(ds.to_ss(G), r), repeat=1)
    t_ds, Gr = best_of(lambda: ds.balanced_reduction(G, r), repeat=1)
    pts = 1j * np.logspace(-2, 2, 50)
    diff = max(np.abs(Pr(s) - Gr(s)).max() for s in pts) / max(np.abs(G(s)).max() for s in pts)
    print(
        f"balanced_reduction n = {n} -> {r}: descriptor {t_ds:.3f} s, AB09AD on to_ss "
        f"{t_base:.3f} s, ratio {t_ds / t_base:.2f}; max relative difference of the reduced "
        f"models {diff:.2e}"
    )


if __name__ == "__main__":
    main()
