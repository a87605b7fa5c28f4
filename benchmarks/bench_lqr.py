"""Descriptor LQR: ``descriptor.lqr`` against python-control's ``lqr`` on the exact reduction.

Index-1 systems of order n = 50 and 200 (``rank E = n - k`` with ``k = n / 10`` algebraic
equations, ``m = n / 10`` inputs) are built in Weierstrass coordinates
(``E_w = diag(I, 0)``, ``A_w = diag(J, I)``, ``J = G / sqrt(n) - 0.7 I`` with ``G``
Gaussian: about 5-10 % unstable modes and a moderate ``||S||``, 1e2-1e3)
and hidden by random transformations with singular values in ``[1, 10]``; the weight
``[[Q, N], [N', R]]`` is a random positive definite matrix.

* ``descriptor.lqr(sys, Q, R, N)`` works on the descriptor data: rank decision on ``E``,
  reduction with the cross term, SG02AD on the reduced problem, the gain mapped back and
  the verification (closed-loop poles, residuals).
* The baseline is ``control.lqr(A_s, B_s, Q_s, R_s, N_s)`` on the exact proper reduction
  ``x_s' = J x_s + B1 u`` with the weights of ``(x_s, u)``, eliminated in the known
  coordinates outside the timing (python-control calls SG02AD there too, because of the
  cross term).

Printed per size: the median time of each over the systems (best of 7 (n = 50) or 3
(n = 200) interleaved runs per system), their ratio (goal <= 1.5), the largest relative
distance between the closed-loop poles of the two, the relative difference of the costs
``(E x0)' S (E x0)`` and ``xs' S_s xs`` of random consistent initial states, and the
relative Riccati residuals (``descriptor``'s own reduced residual, and that of the
baseline's equation).  A baseline
gain whose closed loop is not stable is counted (python-control does not check; with
``J + 0.3 I``, many unstable and nearly uncontrollable modes, SG02AD returned destabilizing
gains, which ``descriptor.lqr`` detects and replaces by scipy's solution).

Run: ``python benchmarks/bench_lqr.py`` (``--quick``: 2 systems per size, about 1.5
minutes; the full run, 5 systems per size, about 4 minutes on a shared core).
"""

import argparse

import control as ct
import numpy as np
import scipy.linalg as sla
from _common import best_of_interleaved

import descriptor as ds

SIZES = (50, 200)


def well_conditioned(rng, n, cond=10.0):
    U = sla.qr(rng.standard_normal((n, n)))[0]
    V = sla.qr(rng.standard_normal((n, n)))[0]
    return U @ np.diag(np.geomspace(1.0, cond, n)) @ V.T


def problem(rng, n):
    k = n // 10
    nf, m = n - k, max(2, n // 10)
    J = rng.standard_normal((nf, nf)) / np.sqrt(nf) - 0.7 * np.eye(nf)
    Bw = rng.standard_normal((n, m))
    P, Z = well_conditioned(rng, n), well_conditioned(rng, n)
    E = P @ sla.block_diag(np.eye(nf), np.zeros((k, k))) @ Z
    A = P @ sla.block_diag(J, np.eye(k)) @ Z
    B = P @ Bw
    F = rng.standard_normal((n + m, n + m))
    W = F @ F.T / (n + m) + sla.block_diag(0.1 * np.eye(n), 0.5 * np.eye(m))
    Q, R, N = W[:n, :n], W[n:, n:], W[:n, n:]
    # the exact proper reduction: x = Zi1 xs + Fu u, xs' = J xs + B1 u
    Zi = np.linalg.inv(Z)
    Zi1, Fu = Zi[:, :nf], -Zi[:, nf:] @ Bw[nf:]
    Qs = Zi1.T @ Q @ Zi1
    Ns = Zi1.T @ (Q @ Fu + N)
    Rs = Fu.T @ Q @ Fu + Fu.T @ N + N.T @ Fu + R
    red = (J, Bw[:nf], (Qs + Qs.T) / 2, (Rs + Rs.T) / 2, Ns)
    return (A, B, E, Q, R, N), red, Z, nf


def pole_distance(a, b):
    """Largest relative distance between two eigenvalue sets (greedy matching)."""
    b = list(np.asarray(b, complex))
    worst = 0.0
    for z in np.asarray(a, complex):
        j = int(np.argmin([abs(z - y) for y in b]))
        worst = max(worst, abs(z - b.pop(j)) / abs(z))
    return worst


def care_residual(A, B, Q, R, N, X):
    K = np.linalg.solve(R, B.T @ X + N.T)
    t1 = A.T @ X
    res = t1 + t1.T - (X @ B + N) @ K + Q
    den = 2 * np.linalg.norm(t1) + np.linalg.norm((X @ B + N) @ K) + np.linalg.norm(Q)
    return float(np.linalg.norm(res) / den)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="2 systems per size instead of 5")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    count = 2 if args.quick else 5
    rng = np.random.default_rng(args.seed)
    print(f"Descriptor LQR on index-1 systems, {count} per size (seed {args.seed})")
    print(
        f"{'n':>4} {'rank E':>6} {'m':>3} {'ds.lqr [s]':>10} {'ct.lqr [s]':>10} "
        f"{'ratio':>6} {'pole diff':>9} {'cost diff':>9} {'res ds':>8} {'res ct':>8} "
        f"{'ct unstable':>11}"
    )
    for n in SIZES:
        rows = []
        for _ in range(count):
            (A, B, E, Q, R, N), red, Z, nf = problem(rng, n)
            sys = ds.dss(A, B, np.eye(n), 0, E)
            (t_ds, (K, S, poles)), (t_ct, (Ks, Ss, poles_s)) = best_of_interleaved(
                [lambda: ds.lqr(sys, Q, R, N), lambda: ct.lqr(*red)],  # noqa: B023
                repeat=7 if n <= 50 else 3,
            )
            sol = ds.pencil.riccati.generalized_care(A, E, B, Q, R, N)
            x0 = rng.standard_normal((n, 3))
            xs = (Z @ x0)[:nf]
            w = E @ x0
            c_ds = np.einsum("ij,ik,kj->j", w, S, w)
            c_ct = np.einsum("ij,ik,kj->j", xs, Ss, xs)
            # python-control returns the poles in single precision: use eig(J - B1 Ks)
            ps = np.linalg.eigvals(red[0] - red[1] @ Ks)
            rows.append(
                (
                    t_ds,
                    t_ct,
                    pole_distance(poles, ps),
                    float(np.max(np.abs(c_ds - c_ct) / np.abs(c_ct))),
                    max(sol.riccati_residual, sol.closed_loop_residual),
                    care_residual(*red, Ss),
                    float(np.any(np.linalg.eigvals(red[0] - red[1] @ Ks).real >= 0)),
                )
            )
        a = np.array(rows)
        med = np.median(a, axis=0)
        print(
            f"{n:>4} {nf:>6} {B.shape[1]:>3} {med[0]:>10.4f} {med[1]:>10.4f} "
            f"{med[0] / med[1]:>6.2f} {a[:, 2].max():>9.1e} {a[:, 3].max():>9.1e} "
            f"{a[:, 4].max():>8.1e} {a[:, 5].max():>8.1e} {int(a[:, 6].sum()):>11d}"
        )


if __name__ == "__main__":
    main()
