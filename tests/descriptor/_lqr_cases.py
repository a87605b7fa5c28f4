"""Descriptor LQ problems of known structure, and independent evaluations of their costs.

Systems are built in Weierstrass coordinates (``E_w = diag(I, N)``, ``A_w = diag(J, I)``,
``N`` a direct sum of nilpotent shifts of chosen orders) and hidden by random nonsingular
transformations ``E = P E_w Z``, ``A = P A_w Z``, ``B = P B_w``: the index, the number of
finite modes and (for a generic ``B_w``) impulse controllability are known by construction.

The reference computations here use neither the toolbox's reduction nor its Riccati
kernel: the explicit elimination in the known coordinates, python-control's ``lqr``, the
even (extended Hamiltonian) pencil of Van Dooren (1981) through ``scipy.linalg.ordqz``, and
the cost of a given closed loop from its finite eigenvectors.
"""

import control as ct
import numpy as np
import scipy.linalg as sla


def well_conditioned(rng, n, cond=10.0):
    """A random ``n x n`` matrix with singular values in ``[1, cond]``."""
    U = sla.qr(rng.standard_normal((n, n)))[0]
    V = sla.qr(rng.standard_normal((n, n)))[0]
    return U @ np.diag(np.geomspace(1.0, cond, n)) @ V.T


def nilpotent(orders):
    """Direct sum of the shifts (ones on the superdiagonal) of the given orders."""
    blocks = [np.eye(h, k=1) for h in orders]
    return sla.block_diag(*blocks) if blocks else np.zeros((0, 0))


class Case:
    """``(A, E, B, Q, R, N)`` with its hidden coordinates ``x_w = Z x``."""

    def __init__(self, rng, nf, orders, m, *, unstable=True, cross=True, cond=10.0):
        self.nf, self.orders, self.m = nf, tuple(orders), m
        ni = sum(orders)
        n = nf + ni
        self.n = n
        J = rng.standard_normal((nf, nf))
        if unstable and nf:
            J = J + 0.5 * np.eye(nf)  # usually some unstable modes
        self.J = J
        Ew = sla.block_diag(np.eye(nf), nilpotent(orders))
        Aw = sla.block_diag(J, np.eye(ni))
        Bw = rng.standard_normal((n, m))
        self.Bw = Bw
        P = well_conditioned(rng, n, cond)
        Z = well_conditioned(rng, n, cond)
        self.P, self.Z, self.Zi = P, Z, np.linalg.inv(Z)
        self.E, self.A, self.B = P @ Ew @ Z, P @ Aw @ Z, P @ Bw
        # [[Q, N], [N', R]] positive definite (a stabilizing solution exists)
        F = rng.standard_normal((n + m, n + m))
        W = F @ F.T / (n + m) + sla.block_diag(0.1 * np.eye(n), 0.5 * np.eye(m))
        self.Q, self.R = W[:n, :n], W[n:, n:]
        self.N = W[:n, n:] if cross else np.zeros((n, m))
        self.index = max(orders, default=0)

    @property
    def data(self):
        return self.A, self.E, self.B, self.Q, self.R, self.N


def index1_reference(case):
    """The reduced LQ problem of an index-1 case, eliminated in its known coordinates.

    With ``x_w = [xs; xf] = Z x``: ``xs' = J xs + B1 u``, ``0 = xf + B2 u``, so
    ``x = Zi1 xs - Zi2 B2 u``.  Returns ``(Ks, Xs, poles, Zi1, F)`` from ``control.lqr``
    on ``(J, B1)`` with the weights of ``(xs, u)``.
    """
    assert case.index <= 1
    nf = case.nf
    B1, B2 = case.Bw[:nf], case.Bw[nf:]
    Zi1, Zi2 = case.Zi[:, :nf], case.Zi[:, nf:]
    F = -Zi2 @ B2
    Q, R, N = case.Q, case.R, case.N
    Qs = Zi1.T @ Q @ Zi1
    Ns = Zi1.T @ (Q @ F + N)
    Rs = F.T @ Q @ F + F.T @ N + N.T @ F + R
    Ks, Xs, poles = ct.lqr(case.J, B1, Qs, (Rs + Rs.T) / 2, Ns)
    return Ks, Xs, np.asarray(poles), Zi1, F


def even_pencil_solution(A, E, B, Q, R, N, discrete=False):
    """Stable finite deflating subspace of the even (extended Hamiltonian) pencil.

    Continuous time: ``s [[E, 0, 0], [0, E', 0], [0, 0, 0]] - [[A, 0, B], [-Q, -A', -N],
    [N', B', R]]`` (Van Dooren 1981); the basis ``[X1; X2; X3]`` of the stable finite
    eigenvalues gives the optimal trajectories ``x = X1 c``, costate ``X2 c``, input
    ``X3 c`` and the cost ``c' X2' E X1 c``.  The finite eigenvalues are those with
    ``|beta| > 1e-8 |alpha|`` (test data: well separated from infinity).  Discrete time:
    the symplectic pencil ``z [[E, 0, 0], [0, A', 0], [0, -B', 0]] - [[A, 0, B],
    [-Q, E', -N], [N', 0, R]]`` (costate shifted), the cost ``(E x0)' l0`` the same.

    Returns ``(X1, X2, X3, poles)``.
    """
    n, m = B.shape
    Z = np.zeros
    if discrete:
        # x+ : E x[k+1] = A x + B u ; E' l[k+1]... symplectic form (shifted costate):
        # z [[E, 0, 0], [0, A', 0], [0, -B', 0]] - [[A, 0, B], [-Q, E', -N], [N', 0, R]]
        M = np.block([[A, Z((n, n)), B], [-Q, E.T, -N], [N.T, Z((m, n)), R]])
        L = np.block(
            [[E, Z((n, n)), Z((n, m))], [Z((n, n)), A.T, Z((n, m))], [Z((m, n)), -B.T, Z((m, m))]]
        )
    else:
        M = np.block([[A, Z((n, n)), B], [-Q, -A.T, -N], [N.T, B.T, R]])
        L = sla.block_diag(E, E.T, Z((m, m)))

    def stable(alpha, beta):
        alpha, beta = np.asarray(alpha), np.asarray(beta)
        finite = np.abs(beta) > 1e-8 * np.abs(alpha)
        lam = np.where(finite, alpha / np.where(finite, beta, 1.0), np.inf)
        # discrete time: the reciprocals of the infinite eigenvalues (z = 0) belong to the
        # algebraic part, not to the closed-loop dynamics (test data have no pole near 0)
        ok = (np.abs(lam) < 1.0) & (np.abs(lam) > 1e-8) if discrete else lam.real < 0
        return finite & ok

    AA, BB, alpha, beta, _, Zq = sla.ordqz(M, L, sort=stable, output="complex")
    k = int(np.count_nonzero(stable(alpha, beta)))
    U = Zq[:, :k]
    return U[:n], U[n : 2 * n], U[2 * n :], alpha[:k] / beta[:k]


def closed_loop_cost(A, E, B, Q, R, N, K, w, discrete=False):
    """Cost of ``u = -K x`` from the consistent initial state with ``E x0 = w``.

    From the finite eigenvectors ``V`` of ``(A - B K, E)`` (assumed impulse-free, stable and
    diagonalizable): ``x(t) = V exp(L t) c`` with ``E V c = w``, and
    ``J = c^H Y c``, ``Y_ij = -M_ij / (conj(l_i) + l_j)`` (``1 - conj(l_i) l_j`` in discrete
    time), ``M = V^H (Q - N K - K' N' + K' R K) V``.
    """
    AK = A - B @ K
    lam, V = sla.eig(AK, E)
    fin = np.isfinite(lam) & (np.abs(lam) < 1e8)
    lam, V = lam[fin], V[:, fin]
    c = np.linalg.lstsq(E @ V, w.astype(complex), rcond=None)[0]
    QK = Q - N @ K - K.T @ N.T + K.T @ R @ K
    M = V.conj().T @ QK @ V
    if discrete:
        Y = M / (1.0 - lam.conj()[:, None] * lam[None, :])
    else:
        Y = -M / (lam.conj()[:, None] + lam[None, :])
    return float((c.conj() @ Y @ c).real), lam


def is_impulse_free(A, E, tol=1e-9):
    """``rank [[E, 0], [A, E]] = n + rank E`` (the textbook test, for the test data)."""
    n = A.shape[0]
    s = sla.svdvals(E)
    r = int(np.count_nonzero(s > tol * s[0]))
    T = np.block([[E, np.zeros((n, n))], [A, E]])
    st = sla.svdvals(T)
    return int(np.count_nonzero(st > tol * st[0])) == n + r


def match(a, b):
    """Largest distance between two sets of eigenvalues of equal size (greedy matching)."""
    a, b = list(np.asarray(a, complex)), list(np.asarray(b, complex))
    assert len(a) == len(b), (a, b)
    worst = 0.0
    for z in a:
        j = int(np.argmin([abs(z - y) for y in b]))
        worst = max(worst, abs(z - b[j]) / max(1.0, abs(z)))
        b.pop(j)
    return worst
