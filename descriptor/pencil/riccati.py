"""Generalized algebraic Riccati equations with a possibly singular ``E`` (matrices in and out).

For ``E x' = A x + B u`` (continuous time) or ``E x[k+1] = A x[k] + B u[k]`` (discrete time)
and the cost

.. math::

    J = \\int_0^\\infty \\begin{bmatrix} x \\\\ u \\end{bmatrix}^T
        \\begin{bmatrix} Q & N \\\\ N^T & R \\end{bmatrix}
        \\begin{bmatrix} x \\\\ u \\end{bmatrix} dt
    \\qquad \\Bigl(\\text{or } \\sum_{k \\ge 0}\\Bigr),

:func:`generalized_care` and :func:`generalized_dare` compute the optimal state feedback
``u = -K x`` over the feedbacks whose closed loop ``(E, A - B K)`` is regular, impulse-free
(causal in discrete time) and stable, together with a symmetric ``X`` from which the
optimal cost follows: ``J = (E x0)^T X (E x0)`` for a consistent initial state ``x0``.

Nonsingular ``E``
    ``X`` is the stabilizing solution of the generalized Riccati equation

    .. math::

        A^T X E + E^T X A - (E^T X B + N) R^{-1} (B^T X E + N^T) + Q = 0,
        \\qquad K = R^{-1} (B^T X E + N^T)

    (discrete: ``A^T X A - E^T X E - (A^T X B + N)(R + B^T X B)^{-1}(B^T X A + N^T) + Q = 0``,
    ``K = (R + B^T X B)^{-1} (B^T X A + N^T)``), solved as it stands.

Singular ``E`` (the reduction of Cobb 1983 and Bender and Laub 1987)
    0. Unless an absolute ``atol`` is given, the data are first scaled by powers of two
       (exactly): the inputs by ``diag(R)^(-1/2)``, the equations and states by SLICOT TG01AD
       on ``(A, E, B, diag(Q)^(1/2))``; the steps below and their rank decisions (threshold
       of the scaled data) then do not depend on the units, and the results are scaled back.
       Without it, a reduction of index 3 lost up to five digits on data scaled by
       ``10^(+-2)``; with it, it agrees with the unscaled problem to about ``1e-12``.
    1. SVD ``E = U diag(Sigma, 0) V^T`` (rank ``r`` decided with the threshold of the problem),
       ``x = V1 x1 + V2 x2``.  In these coordinates ``U2^T (A - B K) V2`` is the algebraic
       block; the closed loop is impulse-free exactly when it is nonsingular.
    2. A preliminary feedback ``u = -K0 x + v``, ``K0 = G V2^T``, makes the algebraic block
       ``A22 - B2 G`` nonsingular: ``G = 0`` when ``A22`` already is (index <= 1); otherwise
       (index >= 2) ``G`` is the minimum-norm gain that changes ``A22`` on its null space
       only, with a scale that balances, in the reduced input weight, the cost of the state
       components moved by the input against ``R``.  It
       exists iff ``rank [A22, B2] = n - r``: impulse controllability (Dai 1989).
    3. The algebraic equations ``0 = A21 x1 + (A22 - B2 G) x2 + B2 v`` give
       ``x2 = -(XA x1 + XB v)``, so the state and the input are linear in ``(x1, v)``,
       ``x = (V1 - V2 XA) x1 - V2 XB v``, ``u = G XA x1 + (I + G XB) v``; the dynamic part
       ``Sigma x1' = Ar x1 + Br v`` and the weights ``[[Qr, Nr], [Nr^T, Rr]] = Z^T W Z``
       (``Z`` the map ``(x1, v) -> (x, u)``) form a problem with nonsingular ``Sigma`` and a
       cross term ``Nr`` created by the algebraic equations even when ``N = 0``.
    4. Its stabilizing solution ``Xr`` and gain ``Kr`` give ``K = K0 + Kr V1^T`` and
       ``X = U1 Xr U1^T``.  ``K`` keeps the algebraic block ``A22 - B2 G``, so the closed loop
       is impulse-free, and its finite poles are those of ``(Sigma, Ar - Br Kr)``.

    Every impulse-free trajectory of every admissible closed loop is a trajectory of the
    reduced system (with ``v = u + K0 x``), and conversely, so the reduced optimum is the
    optimum over the admissible feedbacks, whatever ``K0``.  The gain on ``ker E`` is not
    unique (any ``G`` with ``A22 - B2 G`` nonsingular gives the same closed-loop
    trajectories): for index <= 1 the returned ``K`` vanishes on ``ker E``, which makes it
    covariant under changes of units; for index >= 2 it is ``K0`` there.

Only orthogonal transformations, one solve with the algebraic block and a solver for the
reduced (nonsingular) problem are used: SLICOT SG02AD through slycot (the method of
deflating subspaces on the extended pencil, no inversion of ``Rr``; SB02MT/SB02MD, as
python-control, when ``E = I`` and ``N = 0``) or :func:`scipy.linalg.solve_continuous_are` /
:func:`scipy.linalg.solve_discrete_are` (balanced; used by default when the SLICOT solution
fails the verification).  The result is verified before it is returned:
the closed-loop finite poles must be stable, and the relative residuals of the reduced
Riccati equation, of the closed-loop dynamics on the consistent subspace and of the cost
identity in the original data are reported (an :class:`~descriptor.exceptions.
IllConditionedWarning` above ``1e-10``, an error above ``1e-4``).

References
----------
D. J. Cobb, "Descriptor variable systems and optimal state regulation", IEEE Trans. Automat.
Control 28 (1983) 601-611.
D. J. Bender and A. J. Laub, "The linear-quadratic optimal regulator for descriptor systems",
IEEE Trans. Automat. Control 32 (1987) 672-688.
L. Dai, *Singular Control Systems*, LNCIS 118, Springer 1989.
P. Van Dooren, "A generalized eigenvalue approach for solving Riccati equations", SIAM J. Sci.
Stat. Comput. 2 (1981) 121-135.
W. F. Arnold and A. J. Laub, "Generalized eigenproblem algorithms and software for algebraic
Riccati equations", Proc. IEEE 72 (1984) 1746-1754.
"""

import warnings
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as sla

from .._validation import as_matrix
from ..exceptions import (
    ArgumentError,
    DimensionError,
    IllConditionedWarning,
    RiccatiError,
)
from ..tolerance import default_rtol, numerical_rank, rank_tolerance, svd, svd_values
from . import _slicot
from ._scaling import time_scale
from .controllability import separate_uncontrollable
from .structure import sort_eigenvalues

__all__ = ["RiccatiError", "RiccatiSolution", "generalized_care", "generalized_dare"]

_METHODS = (None, "slycot", "scipy")

#: Relative residual above which the result is reported with an IllConditionedWarning:
#: well-conditioned problems give 1e-16 - 1e-13 (n up to 200); with an earlier, poorly
#: scaled choice of the algebraic gain, a closed-loop residual of 1e-8 on a random index-2
#: problem came with a relative error of 6e-7 in ``X``.
WARN_RESIDUAL = 1e-10
#: Relative residual above which the result is rejected (it solves no nearby problem).
MAX_RESIDUAL = 1e-4


@dataclass(frozen=True, eq=False, repr=False)
class RiccatiSolution:
    """Result of :func:`generalized_care` / :func:`generalized_dare`.

    Attributes
    ----------
    X : (n, n) ndarray
        Symmetric; the optimal cost of a consistent initial state is ``(E x0)^T X (E x0)``.
        For nonsingular ``E`` the stabilizing solution of the generalized Riccati equation;
        for singular ``E`` only ``E^T X E`` is determined (the cost form), and ``X`` is
        ``U1 Xr U1^T``, zero on the orthogonal complement of the range of ``E``.
    K : (m, n) ndarray
        Optimal gain, ``u = -K x``.
    poles : (r,) ndarray
        Finite poles of the closed loop ``(E, A - B K)`` (sorted).
    rank_E : int
        Rank of ``E`` (number of finite closed-loop poles).
    index : int
        1 when ``E`` is singular and ``U2^T A V2`` nonsingular, 0 when ``E`` is
        nonsingular, 2 for "at least 2" (a preliminary feedback was needed).
    preliminary_gain : (m, n) ndarray
        ``K0``, zero unless the open loop has index >= 2.
    riccati_residual : float
        Relative residual of the (reduced) Riccati equation.
    closed_loop_residual : float
        Relative residuals of the closed-loop dynamics ``(A - B K) P = E P Acl`` on the
        consistent subspace ``P`` and of the cost identity (Lyapunov equation of ``K``) in
        the original data (0 for nonsingular ``E``).
    discrete : bool
    method : str
        Solver of the nonsingular problem: ``"slycot"`` or ``"scipy"`` (``"none"`` for a
        system without states, ``n = 0``: ``X`` is ``0 x 0``, ``K`` is ``m x 0`` and there
        are no poles).
    tol : float
        Rank threshold used.
    """

    X: np.ndarray
    K: np.ndarray
    poles: np.ndarray
    rank_E: int
    index: int
    preliminary_gain: np.ndarray
    riccati_residual: float
    closed_loop_residual: float
    discrete: bool
    method: str
    tol: float

    def __repr__(self):
        kind = "dare" if self.discrete else "care"
        return (
            f"RiccatiSolution({kind}, n={self.X.shape[0]}, m={self.K.shape[0]}, "
            f"rank_E={self.rank_E}, index={'>=2' if self.index >= 2 else self.index}, "
            f"method={self.method!r}, riccati_residual={self.riccati_residual:.2g}, "
            f"closed_loop_residual={self.closed_loop_residual:.2g})"
        )


# ------------------------------------------------------------------------------------------
# validation
# ------------------------------------------------------------------------------------------


def _symmetric(M, name):
    scale = np.linalg.norm(M, 1)
    if np.linalg.norm(M - M.T, 1) > default_rtol(M.shape[0]) * scale:
        raise ArgumentError(f"{name} must be symmetric")
    return (M + M.T) / 2


def _positive_definite(M, name, reason, extra=""):
    """Raise RiccatiError unless the symmetric ``M`` is positive definite relative to its
    scale: ``lambda_min > RTOL_FACTOR * m * eps * ||M||_2``."""
    if M.size == 0:
        return
    w = np.linalg.eigvalsh(M)
    thr = default_rtol(M.shape[0]) * max(abs(w[0]), abs(w[-1]))
    if not w[0] > thr:
        raise RiccatiError(
            f"{name} must be positive definite: its smallest eigenvalue is {w[0]:.3g} "
            f"(threshold {thr:.3g}, relative to its norm){extra}",
            reason=reason,
        )


def _validate(A, E, B, Q, R, N):
    A = as_matrix(A, "A")
    n = A.shape[0]
    A = as_matrix(A, "A", shape=(n, n))
    E = np.eye(n) if E is None else as_matrix(E, "E", shape=(n, n))
    B = as_matrix(B, "B", shape=(n, None))
    m = B.shape[1]
    if m == 0:
        raise DimensionError("the problem needs at least one input (B has no columns)")
    Q = _symmetric(as_matrix(Q, "Q", shape=(n, n)), "Q")
    R = _symmetric(as_matrix(R, "R", shape=(m, m)), "R")
    N = np.zeros((n, m)) if N is None else as_matrix(N, "N", shape=(n, m))
    _positive_definite(R, "R", "R_not_positive_definite")
    return A, E, B, Q, R, N


# ------------------------------------------------------------------------------------------
# the nonsingular problem
# ------------------------------------------------------------------------------------------


def _slycot_solve(discrete, A, E, B, Q, R, N, identity_E, zero_N):
    if not discrete and identity_E and zero_N:
        return _slicot.sb02md(A, B, Q, R)
    return _slicot.sg02ad(A, E, B, Q, R, N, discrete=discrete)


def _scipy_solve(discrete, A, E, B, Q, R, N, identity_E, zero_N):
    e = None if identity_E else E
    s = None if zero_N else N
    if discrete:
        return sla.solve_discrete_are(A, B, Q, R, e=e, s=s)
    return sla.solve_continuous_are(A, B, Q, R, e=e, s=s)


def _gain(discrete, A, E, B, R, N, X):
    if discrete:
        XB = X @ B
        return sla.solve(R + B.T @ XB, XB.T @ A + N.T, assume_a="sym")
    return sla.solve(R, B.T @ X @ E + N.T, assume_a="sym")


def _riccati_residual(discrete, A, E, B, Q, R, N, X, K):
    """Relative residual of the (generalized) Riccati equation at ``(X, K)``."""
    if discrete:
        t1, t2 = A.T @ X @ A, E.T @ X @ E
        t3 = (A.T @ X @ B + N) @ K
        res = t1 - t2 - t3 + Q
        den = np.linalg.norm(t1) + np.linalg.norm(t2) + np.linalg.norm(t3) + np.linalg.norm(Q)
    else:
        t1 = A.T @ X @ E
        t3 = (E.T @ X @ B + N) @ K
        res = t1 + t1.T - t3 + Q
        den = 2 * np.linalg.norm(t1) + np.linalg.norm(t3) + np.linalg.norm(Q)
    return float(np.linalg.norm(res) / den) if den > 0 else 0.0


def _solve_nonsingular(discrete, A, E, B, Q, R, N, method):
    """``(X, K)`` of the problem with nonsingular ``E`` by ``method``, or None on failure."""
    identity_E = bool(np.array_equal(E, np.eye(E.shape[0])))
    zero_N = not np.any(N)
    solver = _slycot_solve if method == "slycot" else _scipy_solve
    try:
        X = solver(discrete, A, E, B, Q, R, N, identity_E, zero_N)
    except Exception:  # noqa: BLE001 - LinAlgError, SlycotArithmeticError, warnings as errors
        return None
    if not np.all(np.isfinite(X)):
        return None
    X = (X + X.T) / 2
    return X, _gain(discrete, A, E, B, R, N, X)


def _methods(method):
    """The solvers to try: the one asked for, or slycot then scipy (default)."""
    if method is not None:
        return (method,)
    try:
        import slycot  # noqa: F401
    except ImportError:  # pragma: no cover - slycot is a hard dependency
        return ("scipy",)
    return ("slycot", "scipy")


# ------------------------------------------------------------------------------------------
# the reduction of a singular E
# ------------------------------------------------------------------------------------------


def _algebraic_gain(A22, B2, V2, Q, R, A, tol):
    """``G`` with ``A22 - B2 G`` nonsingular (zero when ``A22`` is), see the module notes.

    With the SVD ``A22 = Ua diag(sa, 0) Va'`` (``d`` zero singular values at ``tol``;
    ``Ua2``, ``Va2`` the null vectors) and ``M = Ua2' B2`` (``d x m``, of full row rank
    exactly when the system is impulse controllable), ``G = -tau M^+ Va2'`` changes ``A22``
    on its null space only, by the minimum-norm gain: in the bases ``(Ua1, Ua2)``,
    ``(Va1, Va2)`` the algebraic block becomes ``[[diag(sa), *], [0, tau I]]``.  The reduced
    input ``v`` then moves the state by ``-P2 v / tau`` with ``P2 = V2 Va2 M`` (the components
    that the chains of index >= 2 turn into inputs), and ``tau`` balances the weight of that
    move against the input weight, ``tau^2 = ||P2' Q P2|| / ||Vm' R Vm||`` (``Vm`` an
    orthonormal basis of the row space of ``M``), so that the input weight ``Rr`` of the
    reduced problem is as well conditioned as the weights allow.  The closed-loop
    trajectories do not depend on ``tau``.
    """
    k, m = B2.shape
    if k == 0:
        return np.zeros((m, 0))
    Ua, sa, Vat = svd(A22)
    d = k - int(np.count_nonzero(sa > tol))
    if d == 0:
        return np.zeros((m, k))
    Ua2, Va2 = Ua[:, k - d :], Vat[k - d :].T
    M = Ua2.T @ B2
    Um, sm, Vmt = svd(M)
    Vm = Vmt[:d].T
    Mp = Vm @ (Um.T / sm[:d, None])
    P2 = V2 @ Va2 @ M
    wq = float(svd_values(P2.T @ Q @ P2)[0])
    wr = float(svd_values(Vm.T @ R @ Vm)[0])
    tau = np.sqrt(wq / wr) if wq > 0 else float(svd_values(A)[0]) or 1.0
    return -tau * Mp @ Va2.T


@dataclass(frozen=True, eq=False)
class _Reduction:
    U1: np.ndarray
    V1: np.ndarray
    V2: np.ndarray
    sigma: np.ndarray
    G: np.ndarray
    Ar: np.ndarray
    Br: np.ndarray
    Qr: np.ndarray
    Rr: np.ndarray
    Nr: np.ndarray
    Z: np.ndarray  # (x1, v) -> (x, u)
    index: int


def _reduce(A, E, B, Q, R, N, tol, svd_E):
    n, m = B.shape
    U, s, Vt = svd_E
    r = int(np.count_nonzero(s > tol))
    V = Vt.T
    At, Bt = U.T @ A @ V, U.T @ B
    A22, B2 = At[r:, r:], Bt[r:]
    if numerical_rank(np.hstack([A22, B2]), tol) < n - r:
        raise RiccatiError(
            "the system is not impulse controllable: rank [U2' A V2, U2' B] < n - rank E "
            f"= {n - r} (U2, V2 null bases of E' and E; rank threshold {tol:.3g}), so no "
            "state feedback makes the closed loop impulse-free",
            reason="not_impulse_controllable",
        )
    G = _algebraic_gain(A22, B2, V[:, r:], Q, R, A, tol)
    index = 1 if not np.any(G) else 2
    A12 = At[:r, r:] - Bt[:r] @ G
    A22g = A22 - B2 @ G
    if svd_values(A22g)[-1] <= tol:  # pragma: no cover - only at the rank boundary
        raise RiccatiError(
            "the impulse controllability test is ill-posed at the rank threshold "
            f"{tol:.3g}: no well-defined impulse-eliminating feedback",
            reason="not_impulse_controllable",
        )
    X = np.linalg.solve(A22g, np.hstack([At[r:, :r], B2]))
    XA, XB = X[:, :r], X[:, r:]
    V1, V2 = V[:, :r], V[:, r:]
    Z = np.block([[V1 - V2 @ XA, -V2 @ XB], [G @ XA, np.eye(m) + G @ XB]])
    W = np.block([[Q, N], [N.T, R]])
    Wr = Z.T @ W @ Z
    Wr = (Wr + Wr.T) / 2
    return _Reduction(
        U1=U[:, :r],
        V1=V1,
        V2=V2,
        sigma=s[:r],
        G=G,
        Ar=At[:r, :r] - A12 @ XA,
        Br=Bt[:r] - A12 @ XB,
        Qr=Wr[:r, :r],
        Rr=Wr[r:, r:],
        Nr=Wr[:r, r:],
        Z=Z,
        index=index,
    )


def _closed_loop_residual(discrete, A, B, Q, R, N, K, red, Xr, Kr):
    """Residuals of ``(A - B K) P = U1 (Ar - Br Kr)`` and of the cost identity."""
    Sg = np.diag(red.sigma)
    Acl = red.Ar - red.Br @ Kr
    XU = red.Z @ np.vstack([np.eye(Acl.shape[0]), -Kr])
    P, KP = XU[: A.shape[0]], -XU[A.shape[0] :]
    AK = A - B @ K
    d = AK @ P - red.U1 @ Acl
    den1 = (np.linalg.norm(A) + np.linalg.norm(B) * np.linalg.norm(K)) * np.linalg.norm(P)
    QK = P.T @ Q @ P - P.T @ N @ KP - KP.T @ N.T @ P + KP.T @ R @ KP
    if discrete:
        t1, t2 = Acl.T @ Xr @ Acl, Sg @ Xr @ Sg
        lyap = t1 - t2 + QK
        den2 = np.linalg.norm(t1) + np.linalg.norm(t2) + np.linalg.norm(QK)
    else:
        t1 = Acl.T @ Xr @ Sg
        lyap = t1 + t1.T + QK
        den2 = 2 * np.linalg.norm(t1) + np.linalg.norm(QK)
    r1 = np.linalg.norm(d) / den1 if den1 > 0 else 0.0
    r2 = np.linalg.norm(lyap) / den2 if den2 > 0 else 0.0
    return float(max(r1, r2))


# ------------------------------------------------------------------------------------------
# diagnosis and verification
# ------------------------------------------------------------------------------------------


def _unstable(w, discrete):
    w = np.asarray(w, dtype=complex)
    return np.abs(w) >= 1.0 if discrete else w.real >= 0.0


def _fmt(w):
    return "[" + ", ".join(f"{complex(z).real:.4g}{complex(z).imag:+.4g}j" for z in w) + "]"


def _no_solution(discrete, Ar, Er, Br, tol, detail, *, inaccurate=None, tried=""):
    """The RiccatiError for a failed solve: not stabilizable, an inaccurate solution, or no
    stabilizing solution."""
    tol_r = max(tol, rank_tolerance(Ar, Er, Br))
    modes = separate_uncontrollable(Ar, Er, Br, tol_r, "lqr").uncontrollable
    bad = modes[_unstable(modes, discrete)]
    region = "|z| >= 1" if discrete else "Re s >= 0"
    if bad.size:
        raise RiccatiError(
            f"the system is not stabilizable: the uncontrollable finite modes {_fmt(bad)} "
            f"lie in {region} (finite eigenvalues of [sE - A, B]), so no feedback makes the "
            "closed loop stable",
            reason="not_stabilizable",
            uncontrollable=bad,
        )
    if inaccurate is not None:
        raise RiccatiError(
            f"the computed solution is inaccurate: relative residual {inaccurate:.3g} > "
            f"{MAX_RESIDUAL:g} with the {tried} solver (the problem is too ill-conditioned: "
            "nearly uncontrollable unstable modes or a Hamiltonian pencil with eigenvalues "
            "close to the imaginary axis give a huge or ill-conditioned solution)",
            reason="inaccurate",
        )
    curve = "unit circle" if discrete else "imaginary axis"
    raise RiccatiError(
        f"no stabilizing solution: {detail}; the system is stabilizable, so the "
        f"Hamiltonian (extended) pencil has eigenvalues on or too close to the {curve} "
        "(a mode there that the cost does not weigh, i.e. (Q, A) not detectable, or "
        "indefinite weights)",
        reason="no_stabilizing_solution",
    )


def _verified(discrete, attempt, methods, Ar, Er, Br, tol):
    """The first result of ``attempt(method)`` (None or ``(..., poles, residual)``) that has
    stable finite poles and a residual <= MAX_RESIDUAL; a RiccatiError naming the failed
    test otherwise."""
    inaccurate = None
    for method in methods:
        out = attempt(method)
        if out is None:
            continue
        poles, res = out[-2], out[-1]
        if np.any(_unstable(poles, discrete)) or not np.all(np.isfinite(poles)):
            continue
        if res > MAX_RESIDUAL:
            inaccurate = res if inaccurate is None else min(inaccurate, res)
            continue
        if res > WARN_RESIDUAL:
            warnings.warn(
                f"Riccati solution with a relative residual {res:.3g} > {WARN_RESIDUAL:g}: "
                "ill-conditioned problem or reduction, digits may be lost",
                IllConditionedWarning,
                stacklevel=4,
            )
        return method, out
    tried = " and ".join(methods)
    if inaccurate is not None:
        _no_solution(discrete, Ar, Er, Br, tol, "", inaccurate=inaccurate, tried=tried)
    _no_solution(discrete, Ar, Er, Br, tol, f"the {tried} solver found none")


def _finite_poles(Acl, Ecl):
    if Acl.shape[0] == 0:
        return np.zeros(0, dtype=complex)
    return np.asarray(sort_eigenvalues(sla.eigvals(Acl, Ecl)), dtype=complex)


# ------------------------------------------------------------------------------------------
# public kernels
# ------------------------------------------------------------------------------------------


def _pow2(x):
    return 2.0 ** np.round(np.log2(x))


def _balance(A, E, B, Q, R, N):
    """Diagonal scalings by powers of two (exact): inputs by ``diag(R)^(-1/2)``, equations
    and states by SLICOT TG01AD on ``(A, E, B Du, diag(Q)^(1/2))``.  Returns the scaled data
    and ``(dl, dr, du)``: ``Ab = Dl A Dr``, ``Eb = Dl E Dr``, ``Bb = Dl B Du``,
    ``Qb = Dr Q Dr``, ``Rb = Du R Du``, ``Nb = Dr N Du``."""
    from .balance import balance_pencil

    du = _pow2(1.0 / np.sqrt(np.diag(R)))
    Bu = B * du
    C = np.diag(np.sqrt(np.abs(np.diag(Q))))
    _, dl, dr = balance_pencil(A, E, Bu, C)
    dl, dr = _pow2(dl), _pow2(dr)
    data = (
        dl[:, None] * A * dr,
        dl[:, None] * E * dr,
        dl[:, None] * Bu,
        dr[:, None] * Q * dr,
        du[:, None] * R * du,
        dr[:, None] * N * du,
    )
    return data, (dl, dr, du)


def _direct(discrete, A, E, B, Q, R, N, tol, methods):
    """The nonsingular-E problem as it stands: ``(X, K, poles, res, cl, index, K0, used)``."""
    n, m = B.shape

    def attempt(how):
        out = _solve_nonsingular(discrete, A, E, B, Q, R, N, how)
        if out is None:
            return None
        X, K = out
        poles = _finite_poles(A - B @ K, E)
        return X, K, poles, _riccati_residual(discrete, A, E, B, Q, R, N, X, K)

    used, (X, K, poles, res) = _verified(discrete, attempt, methods, A, E, B, tol)
    return X, K, poles, res, 0.0, 0, np.zeros((m, n)), used


def _reduced(discrete, A, E, B, Q, R, N, tol, methods, svd_E):
    """The singular-E problem by the reduction: the fields of :func:`_direct`."""
    m = B.shape[1]
    red = _reduce(A, E, B, Q, R, N, tol, svd_E)
    r = red.sigma.size
    Er = np.diag(red.sigma)
    _positive_definite(
        red.Rr,
        "the input weight of the reduced problem",
        "reduced_R_not_positive_definite",
        extra=(
            ": the cost does not weigh the directions in which the algebraic equations "
            "move the state without a cost (for index >= 2, the components of x that act "
            "as derivatives of the input need a weight in Q)"
        ),
    )

    def attempt(how):
        if r == 0:
            Xr, Kr = np.zeros((0, 0)), np.zeros((m, 0))
        else:
            out = _solve_nonsingular(discrete, red.Ar, Er, red.Br, red.Qr, red.Rr, red.Nr, how)
            if out is None:
                return None
            Xr, Kr = out
        K = red.G @ red.V2.T + Kr @ red.V1.T
        poles = _finite_poles(red.Ar - red.Br @ Kr, Er)
        if r == 0:
            return Xr, K, 0.0, 0.0, poles, 0.0
        res = _riccati_residual(discrete, red.Ar, Er, red.Br, red.Qr, red.Rr, red.Nr, Xr, Kr)
        cl = _closed_loop_residual(discrete, A, B, Q, R, N, K, red, Xr, Kr)
        return Xr, K, res, cl, poles, max(res, cl)

    used, (Xr, K, res, cl, poles, _) = _verified(
        discrete, attempt, methods, red.Ar, Er, red.Br, tol
    )
    X = red.U1 @ Xr @ red.U1.T
    return (X + X.T) / 2, K, poles, res, cl, red.index, red.G @ red.V2.T, used


def _units(discrete, A, E, B, atol, rtol):
    """``(c, beta)``: the time factor ``c`` (:func:`~descriptor.pencil._scaling.time_scale`;
    1 in discrete time, where ``A -> c A`` is not a change of unit) and the input factor
    ``beta``, a power of two with ``||c beta B||_1`` at the scale of ``(c A, E)`` (1 for a
    user ``atol``, which is absolute in the units of the data).

    The problem ``(c A, E, c beta B, c Q, c beta^2 R, c beta N)`` is the given one in the
    time unit ``c`` and the input unit ``beta``: the same ``X``, the gain ``K / beta`` and
    the closed-loop poles ``c`` times; every factor is exact.
    """
    c = 1.0 if discrete else time_scale(A, E, atol, rtol)
    if atol is not None and float(atol) > 0:
        return c, 1.0
    nB = float(np.linalg.norm(B, 1)) if B.size else 0.0
    scale = max(c * float(np.linalg.norm(A, 1)) if A.size else 0.0,
                float(np.linalg.norm(E, 1)) if E.size else 0.0)  # fmt: skip
    if not (nB > 0 and scale > 0 and np.isfinite(nB)):
        return c, 1.0
    return c, float(2.0 ** round(np.log2(scale / (c * nB))))


def _empty_solution(discrete, m):
    """The problem without states (``n = 0``): nothing to solve, ``K`` is ``m x 0``.

    The Riccati equation is empty, so its (stabilizing) solution is the empty ``X`` and
    the closed loop has no poles; ``R`` has been checked as for any ``n``."""
    return RiccatiSolution(
        X=np.zeros((0, 0)),
        K=np.zeros((m, 0)),
        poles=np.zeros(0, dtype=complex),
        rank_E=0,
        index=0,
        preliminary_gain=np.zeros((m, 0)),
        riccati_residual=0.0,
        closed_loop_residual=0.0,
        discrete=discrete,
        method="none",
        tol=0.0,
    )


def _solve(discrete, A, E, B, Q, R, N, atol, rtol, method):
    if method not in _METHODS:
        raise ArgumentError(f"method must be one of {_METHODS}, got {method!r}")
    A, E, B, Q, R, N = _validate(A, E, B, Q, R, N)
    if A.shape[0] == 0:
        return _empty_solution(discrete, B.shape[1])
    c, beta = _units(discrete, A, E, B, atol, rtol)
    if c == 1.0 and beta == 1.0:
        return _solve_in_units(discrete, A, E, B, Q, R, N, atol, rtol, method)
    try:
        sol = _solve_in_units(
            discrete, c * A, E, (c * beta) * B, c * Q, (c * beta * beta) * R,
            (c * beta) * N, atol, rtol, method,
        )  # fmt: skip
    except RiccatiError as exc:
        if exc.reason != "not_stabilizable" or c == 1.0:
            raise
        bad = exc.uncontrollable / c  # the modes in the units of the data
        raise RiccatiError(
            f"the system is not stabilizable: the uncontrollable finite modes {_fmt(bad)} "
            "lie in Re s >= 0 (finite eigenvalues of [sE - A, B]), so no feedback makes the "
            "closed loop stable",
            reason="not_stabilizable",
            uncontrollable=bad,
        ) from None
    return replace(
        sol,
        K=sol.K * beta,
        preliminary_gain=sol.preliminary_gain * beta,
        poles=sol.poles / c,
    )


def _solve_in_units(discrete, A, E, B, Q, R, N, atol, rtol, method):
    n = A.shape[0]
    tol = rank_tolerance(A, E, B, atol=atol, rtol=rtol)
    svd_E = svd(E)
    r = int(np.count_nonzero(svd_E[1] > tol))
    methods = _methods(method)
    if r == n:
        out = _direct(discrete, A, E, B, Q, R, N, tol, methods)
    elif atol is not None:
        # an absolute tolerance refers to the units of the data: no balancing
        out = _reduced(discrete, A, E, B, Q, R, N, tol, methods, svd_E)
    else:
        data, (dl, dr, du) = _balance(A, E, B, Q, R, N)
        tol = rank_tolerance(*data[:3], rtol=rtol)
        svd_b = svd(data[1])
        if int(np.count_nonzero(svd_b[1] > tol)) == n:  # pragma: no cover - rank boundary
            out = _direct(discrete, *data, tol, methods)
        else:
            out = _reduced(discrete, *data, tol, methods, svd_b)
        X, K, poles, res, cl, index, K0, used = out
        # only E'XE is determined: the representative zero on range(E)^perp (U1 U1' X U1 U1')
        U1 = svd_E[0][:, :r]
        X = U1 @ (U1.T @ (dl[:, None] * X * dl) @ U1) @ U1.T
        X = (X + X.T) / 2
        K = du[:, None] * K / dr
        K0 = du[:, None] * K0 / dr
        out = (X, K, poles, res, cl, index, K0, used)
    X, K, poles, res, cl, index, K0, used = out
    return RiccatiSolution(
        X=X,
        K=K,
        poles=poles,
        rank_E=poles.size if r < n else n,
        index=index,
        preliminary_gain=K0,
        riccati_residual=res,
        closed_loop_residual=cl,
        discrete=discrete,
        method=used,
        tol=tol,
    )


def generalized_care(A, E, B, Q, R, N=None, *, atol=None, rtol=None, method=None):
    """Optimal feedback and Riccati solution of ``E x' = A x + B u`` with ``E`` possibly singular.

    Minimizes ``J = int_0^inf x'Qx + u'Ru + 2 x'Nu dt`` over the state feedbacks
    ``u = -K x`` whose closed loop ``(E, A - B K)`` is regular, impulse-free and stable.
    Nonsingular ``E``: ``X`` is the stabilizing solution of
    ``A'XE + E'XA - (E'XB + N) R^{-1} (B'XE + N') + Q = 0`` and ``K = R^{-1}(B'XE + N')``.
    Singular ``E``: the reduction of the module notes (:mod:`descriptor.pencil.riccati`).
    In both cases the optimal cost of a consistent initial state is
    ``J = (E x0)' X (E x0)``.

    Parameters
    ----------
    A, E : (n, n) array_like
        The pencil ``sE - A``; ``E=None`` means the identity.
    B : (n, m) array_like
        Input matrix (``m >= 1``).
    Q : (n, n) array_like
        Symmetric state weight.
    R : (m, m) array_like
        Symmetric positive definite input weight.
    N : (n, m) array_like, optional
        Cross weight (default 0).
    atol, rtol : float, optional
        Tolerances of the rank decisions on ``A, E, B`` (:mod:`descriptor.tolerance`):
        ``rank E``, impulse controllability, the index of the algebraic block (for singular
        ``E`` on the balanced data of step 0, unless ``atol`` is given).
    method : {None, "slycot", "scipy"}, optional
        Solver of the nonsingular (reduced) problem: SLICOT SG02AD (SB02MD for ``E = I``,
        ``N = 0``) or scipy's ``solve_continuous_are``.  Default (None): slycot, and scipy
        when slycot's solution fails the verification (stable poles, residual).

    Returns
    -------
    RiccatiSolution
        ``X``, ``K``, the closed-loop finite ``poles`` and the verification residuals.

    Raises
    ------
    RiccatiError
        ``reason`` ``"R_not_positive_definite"``, ``"not_impulse_controllable"``,
        ``"not_stabilizable"`` (with the unstable uncontrollable modes),
        ``"reduced_R_not_positive_definite"``, ``"no_stabilizing_solution"`` or
        ``"inaccurate"``.
    DimensionError, NonFiniteError, ArgumentError
        Bad shapes or entries, non-symmetric ``Q`` or ``R``, unknown ``method``.

    Examples
    --------
    Index one: ``x1' = a x1 + x2``, ``0 = -x2 + u``; the cost ``q x1^2 + x2^2 + u^2`` is
    ``q x1^2 + 2 u^2`` on the trajectories, so ``X11 = 2 (a + sqrt(a^2 + q/2))``.

    >>> import numpy as np
    >>> from descriptor.pencil.riccati import generalized_care
    >>> a, q = 1.0, 6.0
    >>> A = np.array([[a, 1.0], [0.0, -1.0]]); E = np.diag([1.0, 0.0])
    >>> sol = generalized_care(A, E, [[0.0], [1.0]], np.diag([q, 1.0]), [[1.0]])
    >>> bool(np.isclose(sol.X[0, 0], 2 * (a + np.sqrt(a**2 + q / 2))))
    True
    >>> sol.K.round(12), sol.poles.round(12)
    (array([[3., 0.]]), array([-2.+0.j]))
    """
    return _solve(False, A, E, B, Q, R, N, atol, rtol, method)


def generalized_dare(A, E, B, Q, R, N=None, *, atol=None, rtol=None, method=None):
    """Optimal feedback and Riccati solution of ``E x[k+1] = A x[k] + B u[k]``, ``E`` possibly
    singular.

    Minimizes ``J = sum_k x'Qx + u'Ru + 2 x'Nu`` over the state feedbacks ``u = -K x`` with a
    regular, causal (impulse-free) and stable closed loop ``(E, A - B K)``.  Nonsingular
    ``E``: ``X`` is the stabilizing solution of
    ``A'XA - E'XE - (A'XB + N)(R + B'XB)^{-1}(B'XA + N') + Q = 0`` and
    ``K = (R + B'XB)^{-1}(B'XA + N')``.  Singular ``E``: the reduction of the module notes
    (the algebraic equations hold at every step, so the reduced problem is the same as in
    continuous time).  The optimal cost of a consistent initial state is
    ``(E x0)' X (E x0)``.

    Parameters and results are those of :func:`generalized_care` (the scipy solver is
    ``solve_discrete_are``; slycot always uses SG02AD).

    Examples
    --------
    >>> import numpy as np
    >>> from descriptor.pencil.riccati import generalized_dare
    >>> A = np.array([[1.2, 1.0], [0.0, -1.0]]); E = np.diag([1.0, 0.0])
    >>> sol = generalized_dare(A, E, [[0.0], [1.0]], np.eye(2), [[1.0]])
    >>> bool(abs(sol.poles[0]) < 1), sol.rank_E
    (True, 1)
    """
    return _solve(True, A, E, B, Q, R, N, atol, rtol, method)
