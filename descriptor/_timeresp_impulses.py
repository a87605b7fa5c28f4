"""Numerical kernels of :mod:`descriptor.timeresp` (private).

Nothing here is public API.  The module works on raw arrays:

* :func:`decouple` separates a regular descriptor system into its slow part (an ODE) and
  its fast part (a finite sum of input derivatives), in the coordinates ``x = Q1 z1 + Q2 z2``
  of the Weierstrass form, or of a cheaper orthogonal elimination when the index is <= 1;
* :func:`simulate_continuous` and :func:`simulate_discrete` compute the smooth part of the
  response on a time grid and the Dirac impulses at the jump times;
* :func:`initial_jump` computes the jump at ``t = 0`` caused by an initial state that is
  inconsistent with the input (used by :func:`descriptor.consistent_initial_state`).

Fast part and impulses
----------------------
With ``P E Q = diag(I, N)``, ``P A Q = diag(J, I)``, ``P B = [B1; B2]``, ``x = Q [z1; z2]``:
``z1' = J z1 + B1 u`` and ``N z2' = z2 + B2 u``, so that away from the jumps
``z2 = -sum_j N^j B2 u^(j)``.  If the smooth ``z2`` jumps by ``dz`` at ``tau`` (an
inconsistent initial state, a jump of an input derivative), the equation ``N z2' = z2 + ...``
forces the impulsive part ``sum_{i>=0} N^(i+1) dz delta^(i)(t - tau)`` (match the
coefficients of ``delta^(i)``), which ends at ``i = index - 2``.  ``z1`` is continuous.
"""

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ._elimination import eliminate_index1
from .exceptions import InconsistentInitialStateError, InputDerivativeError
from .pencil._scaling import check_scaling
from .tolerance import EPS, default_rtol, rank_tolerance, svd

__all__ = [
    "Decoupled",
    "decouple",
    "simulate_continuous",
    "simulate_discrete",
    "initial_jump",
    "JumpRecord",
    "step_groups",
]


# ------------------------------------------------------------------------------ decoupling
@dataclass(frozen=True, eq=False)
class Decoupled:
    """Slow/fast decoupling ``x = Q1 z1 + Q2 z2`` of a regular system (internal).

    ``z1' = J z1 + B1 u`` (slow), ``N z2' = z2 + B2 u`` (fast, ``N`` nilpotent),
    ``z1 = L x``, ``z2 = R x``.  ``F[j] = -Q2 N^j B2`` (``F[j]`` with ``j >= 1`` set to
    zero when negligible; trailing zeros dropped) gives the fast part
    ``x_f = sum_j F[j] u^(j)``; ``G[j] = C F[j]`` likewise for the output.
    """

    n: int
    nf: int
    J: np.ndarray
    B1: np.ndarray
    Q1: np.ndarray
    L: np.ndarray
    Q2: np.ndarray
    R: np.ndarray
    N: np.ndarray
    B2: np.ndarray
    C: np.ndarray
    D: np.ndarray
    F: tuple
    G: tuple
    index: int
    cond: float
    method: str
    finite_basis: object  # callable returning an orthonormal basis of range(Q1)
    rtol: float

    @property
    def ni(self):
        return self.n - self.nf

    @property
    def input_order(self):
        """Number of input derivatives (order 0 included) the fast part depends on."""
        return len(self.F)


def _trim(F, G):
    F, G = list(F), list(G)
    while len(F) > 1 and not np.any(F[-1]) and not np.any(G[-1]):
        F.pop()
        G.pop()
    return tuple(F), tuple(G)


def decouple(A, B, C, D, E, *, atol=None, rtol=None):
    """Slow/fast decoupling of ``(A, B, C, D, E)`` (see :class:`Decoupled`).

    Three methods, chosen by rank decisions with one threshold
    ``tol = rank_tolerance(A, E, atol, rtol)``:

    * ``"identity"``: ``E`` is exactly the identity (``J = A``, no transformation);
    * ``"svd"``: index <= 1.  ``E = U diag(s, 0) V^T``; with ``U^T A V = [[A11, A12],
      [A21, A22]]`` and ``A22`` nonsingular (``rank E = n`` included): ``z1 = V1^T x``,
      ``x2 = V2^T x = -A22^{-1} (A21 z1 + B2 u)``, ``J = S^{-1} (A11 - A12 A22^{-1} A21)``.
      Orthogonal, one solve with ``A22``, no QZ (the elimination of
      :func:`descriptor._elimination.eliminate_index1`, shared with :func:`descriptor.to_ss`);
    * ``"weierstrass"``: otherwise, :func:`descriptor.pencil.weierstrass` (which raises
      :class:`~descriptor.exceptions.SingularPencilError` for a singular pencil).
    """
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    rtol_d = default_rtol(n) if rtol is None else float(rtol)
    atol_d = 0.0 if atol is None else float(atol)
    empty = np.zeros((n, 0))
    if n == 0 or np.array_equal(E, np.eye(n)):

        def basis():
            return np.eye(n)

        return Decoupled(
            n=n,
            nf=n,
            J=A.copy(),
            B1=B.copy(),
            Q1=np.eye(n),
            L=np.eye(n),
            Q2=empty,
            R=np.zeros((0, n)),
            N=np.zeros((0, 0)),
            B2=np.zeros((0, m)),
            C=C,
            D=D,
            F=(np.zeros((n, m)),),
            G=(np.zeros((p, m)),),
            index=0,
            cond=1.0,
            method="identity",
            finite_basis=basis,
            rtol=rtol_d,
        )
    tol = rank_tolerance(A, E, atol=atol, rtol=rtol)
    svd_E = svd(E)
    check_scaling(A, E, tol, atol=atol, rtol=rtol, svd_E=svd_E, what="time response")
    el = eliminate_index1(A, B, E, tol, svd_E=svd_E)
    if el is not None:
        r = el.r
        Q1 = el.Q1
        F0 = el.F0
        normX = float(np.linalg.norm(el.XA)) if el.XA.size else 0.0  # Frobenius: a bound

        def basis():
            return np.linalg.qr(Q1)[0] if r else np.zeros((n, 0))

        return Decoupled(
            n=n,
            nf=r,
            J=el.Ar / el.s[:, None],
            B1=el.Br / el.s[:, None],
            Q1=Q1,
            L=el.V1.T.copy(),
            Q2=el.V2,
            R=el.V2.T + el.XA @ el.V1.T,
            N=np.zeros((n - r, n - r)),
            B2=el.XB,
            C=C,
            D=D,
            F=(F0,),
            G=(C @ F0,),
            index=0 if r == n else 1,
            cond=(1.0 + normX) ** 2,
            method="svd",
            finite_basis=basis,
            rtol=rtol_d,
        )

    from .pencil import weierstrass

    W = weierstrass(A, E, atol=tol, rtol=0.0)  # the threshold above (diagnosed once)
    nf = int(W.n_finite)
    P, Q = np.asarray(W.P), np.asarray(W.Q)
    Qinv = np.linalg.inv(Q)
    PB = P @ B
    N = np.asarray(W.N).reshape(n - nf, n - nf)
    Q2 = Q[:, nf:]
    B2 = PB[nf:]
    scale = W.condition.norm_P * W.condition.norm_Q
    normB, normC = np.linalg.norm(B, 1), np.linalg.norm(C, 1)
    F, G = [], []
    V = B2
    for j in range(max(W.infinite_blocks, default=0)):
        if j:
            V = N @ V
        Fj = -Q2 @ V
        Gj = C @ Fj
        if j:
            if np.linalg.norm(Fj, 1) <= max(atol_d, rtol_d * normB * scale):
                Fj = np.zeros_like(Fj)
            if np.linalg.norm(Gj, 1) <= max(atol_d, rtol_d * normC * normB * scale):
                Gj = np.zeros_like(Gj)
        F.append(Fj)
        G.append(Gj)
    if not F:
        F, G = [np.zeros((n, m))], [np.zeros((p, m))]
    F, G = _trim(F, G)
    split_Z = np.asarray(W.split.Z)

    def basis():
        return split_Z[:, :nf].copy()

    return Decoupled(
        n=n,
        nf=nf,
        J=np.asarray(W.J).reshape(nf, nf),
        B1=PB[:nf],
        Q1=Q[:, :nf],
        L=Qinv[:nf],
        Q2=Q2,
        R=Qinv[nf:],
        N=N,
        B2=B2,
        C=C,
        D=D,
        F=F,
        G=G,
        index=int(W.index),
        cond=float(W.condition.cond_Q),
        method="weierstrass",
        finite_basis=basis,
        rtol=rtol_d,
    )


# ------------------------------------------------------------------------------ jumps
@dataclass(frozen=True, eq=False)
class JumpRecord:
    """Raw data of one jump (turned into a public ``Impulse`` by the caller)."""

    time: float
    trace: int
    state_coefficients: np.ndarray  # (k, n)
    output_coefficients: np.ndarray  # (k, p)
    state_before: np.ndarray
    state_after: np.ndarray


def _clean_rows(X, Y, C, dec, xtol):
    """Zero negligible coefficient rows, drop trailing zero rows; X (k, n), Y (k, p)."""
    X = X.copy()
    Y = Y.copy()
    normC = np.linalg.norm(C, np.inf) if C.size else 0.0
    for i in range(X.shape[0]):
        nx = np.linalg.norm(X[i], np.inf) if X.shape[1] else 0.0
        if nx <= xtol:
            X[i] = 0.0
            Y[i] = 0.0
            continue
        if Y.shape[1] and np.linalg.norm(Y[i], np.inf) <= dec.rtol * normC * nx * dec.cond:
            Y[i] = 0.0
    k = X.shape[0]
    while k and not np.any(X[k - 1]) and not np.any(Y[k - 1]):
        k -= 1
    return X[:k], Y[:k]


def _consistency_tol(dec, x0, x_after, consistency_tol):
    if consistency_tol is not None:
        return float(consistency_tol)
    size = max(np.linalg.norm(x0), np.linalg.norm(x_after))
    return dec.rtol * dec.cond * size


def initial_jump(dec, x0, derivs, *, consistency_tol=None, continuous=True):
    """Jump at ``t = 0`` from ``x(0-) = x0`` for an input with derivatives ``derivs`` at 0+.

    Parameters
    ----------
    dec : Decoupled
    x0 : (n,) array
    derivs : sequence of (m,) arrays
        ``u(0+), u'(0+), ...`` (missing orders are zero).  In discrete time, the samples
        ``u[0], u[1], ...``.

    Returns
    -------
    x_after : (n,) array
        ``x(0+) = Q1 L x0 + sum_j F_j u^(j)(0+)``.
    coeffs : (k, n) array
        Coefficients of ``delta, delta', ...`` (``Q2 N^(i+1) (z2(0+) - R x0)``); ``k = 0`` in
        discrete time and for index <= 1.
    out_coeffs : (k, p) array
    jumped : bool
        Whether ``x(0+)`` differs from ``x0`` by more than the consistency threshold.
    xtol : float
        That threshold.
    """
    n = dec.n
    z1 = dec.L @ x0
    xp = np.zeros(n)
    for j, d in enumerate(derivs[: dec.input_order]):
        xp += dec.F[j] @ d
    z2p = np.zeros(dec.ni)
    if dec.ni:  # z2(0+) = -sum_j N^j B2 u^(j)(0+), by Horner's rule
        acc = np.zeros(dec.ni)
        for d in reversed(list(derivs[: max(dec.index, 1)])):
            acc = dec.N @ acc + dec.B2 @ d
        z2p = -acc
    x_after = dec.Q1 @ z1 + xp
    xtol = _consistency_tol(dec, x0, x_after, consistency_tol)
    jumped = bool(np.linalg.norm(x_after - x0) > xtol)
    k = max(dec.index - 1, 0) if (continuous and jumped) else 0
    X = np.zeros((k, n))
    if k:
        dz = z2p - dec.R @ x0
        v = dz
        for i in range(k):
            v = dec.N @ v
            X[i] = dec.Q2 @ v
    Y = X @ dec.C.T
    X, Y = _clean_rows(X, Y, dec.C, dec, xtol)
    return x_after, X, Y, jumped, xtol


# ------------------------------------------------------------------------------ grids
def step_groups(T):
    """Group the steps of ``T`` that are equal up to the rounding of the time stamps.

    Returns ``(hs, gid)``: the representative step of each group (the mean of its members)
    and the group of each step.  Two steps are in one group when they differ by at most
    ``16 eps max(|T|)``: the time stamps carry that uncertainty anyway.
    """
    h = np.diff(T)
    if h.size == 0:
        return np.zeros(0), np.zeros(0, dtype=int)
    tol = 16 * EPS * max(abs(T[0]), abs(T[-1]), h.max())
    order = np.argsort(h, kind="stable")
    hs_sorted = h[order]
    breaks = np.flatnonzero(np.diff(hs_sorted) > tol) + 1
    labels_sorted = np.zeros(h.size, dtype=int)
    labels_sorted[breaks] = 1
    labels_sorted = np.cumsum(labels_sorted)
    gid = np.empty(h.size, dtype=int)
    gid[order] = labels_sorted
    ngroups = int(labels_sorted[-1]) + 1
    if ngroups == 1:
        hs = np.array([(T[-1] - T[0]) / h.size])
    else:
        hs = np.array([h[gid == g].mean() for g in range(ngroups)])
    return hs, gid


def _hermite_matrices(r):
    """Constant matrices of the Hermite interpolation of degree ``2r + 1`` on ``[0, 1]``.

    With ``p(tau) = sum_j a_j tau^j / j!`` and the scaled data ``uL_i = p^(i)(0)``,
    ``uR_i = p^(i)(1)`` (``i <= r``): ``a_{0..r} = uL`` and
    ``a_{r+1..2r+1} = H^{-1} (uR - T uL)``, ``T[i, j] = 1/(j - i)!``,
    ``H[i, l] = 1/(r + 1 + l - i)!``.
    """
    Tm = np.zeros((r + 1, r + 1))
    Hm = np.zeros((r + 1, r + 1))
    for i in range(r + 1):
        for j in range(i, r + 1):
            Tm[i, j] = 1.0 / math.factorial(j - i)
        for lidx in range(r + 1):
            Hm[i, lidx] = 1.0 / math.factorial(r + 1 + lidx - i)
    return Tm, np.linalg.inv(Hm)


def _augmented_expm(J, B1, h, npoly):
    """``expm`` of ``[[hJ, hB1, 0..], [0, 0, I, ..], ..., [0 ... 0]]`` (npoly input blocks).

    Returns ``Phi`` (nf x nf) and ``Gam`` (npoly, nf, m): over a step ``h`` with input
    ``u(t0 + h tau) = sum_j a_j tau^j / j!``, ``z(t0 + h) = Phi z(t0) + sum_j Gam_j a_j``.
    """
    nf, m = B1.shape
    size = nf + npoly * m
    M = np.zeros((size, size))
    M[:nf, :nf] = J * h
    M[:nf, nf : nf + m] = B1 * h
    for j in range(npoly - 1):
        r0 = nf + j * m
        M[r0 : r0 + m, r0 + m : r0 + 2 * m] = np.eye(m)
    expM = sla.expm(M)
    Phi = np.ascontiguousarray(expM[:nf, :nf])  # a strided view makes every product 3x slower
    Gam = expM[:nf, nf:].reshape(nf, npoly, m).transpose(1, 0, 2)
    return Phi, Gam


def _apply(M, arr):
    """``M`` applied to the first axis of a 3-D array (one BLAS product)."""
    k, a, b = arr.shape
    out = M @ np.reshape(arr, (k, a * b))
    return out.reshape(M.shape[0], a, b)


def _apply_steps(M, Z):
    """``M`` applied to states stored by step, ``Z`` (nT, nf, ntr) -> (rows, ntr, nT)."""
    if Z.shape[2] == 1:
        return (M @ Z[:, :, 0].T)[:, None, :]
    return np.tensordot(M, Z, axes=([1], [1])).transpose(0, 2, 1)


def _forcing(Gam, a):
    """``f[k] = sum_j Gam_j a_j[k]``: Gam (npoly, nf, m), a (npoly, m, ntr, K) -> (K, nf, ntr)."""
    npoly, nf, m = Gam.shape
    _, _, ntr, K = a.shape
    G2 = Gam.transpose(1, 0, 2).reshape(nf, npoly * m)
    if ntr == 1:
        return (a.reshape(npoly * m, K).T @ G2.T)[:, :, None]
    f = G2 @ a.reshape(npoly * m, ntr * K)
    return np.ascontiguousarray(f.reshape(nf, ntr, K).transpose(2, 0, 1))


def _recurrence(Phis, gid, z0, forcing):
    """``z[k+1] = Phis[gid[k]] z[k] + forcing[k]``; z0 (nf, ntr), forcing (K, nf, ntr).

    Returns ``Z`` of shape ``(K + 1, nf, ntr)``.  The forcing is stored first and the
    products added in place (no allocation per step).  (A blocked variant with
    matrix-matrix products was measured: no faster, the loop is compute-bound.)
    """
    nsteps = forcing.shape[0]
    nf, ntr = z0.shape
    Z = np.empty((nsteps + 1, nf, ntr))
    Z[0] = z0
    Z[1:] = forcing
    if nf == 0:
        return Z
    dot = np.dot
    if ntr == 1:
        out = Z[:, :, 0]
        if len(Phis) == 1:
            Phi = Phis[0]
            for k in range(nsteps):
                out[k + 1] += dot(Phi, out[k])
        else:
            for k in range(nsteps):
                out[k + 1] += dot(Phis[gid[k]], out[k])
        return Z
    for k in range(nsteps):
        Z[k + 1] += dot(Phis[gid[k] if len(Phis) > 1 else 0], Z[k])
    return Z


# ------------------------------------------------------------------------------ continuous
def simulate_continuous(
    dec, T, derivs, X0, *, interpolation, z1_0=None, strict=False, consistency_tol=None
):
    """Smooth response and impulses of a continuous-time system on the grid ``T``.

    Parameters
    ----------
    dec : Decoupled
    T : (nT,) array, strictly increasing, nT >= 2
    derivs : (r + 1, m, ntr, nT) array
        The input (row 0) and, for ``interpolation="hermite"``, its derivatives of orders
        ``1..r`` at the samples, for ``ntr`` traces.
    X0 : (n, ntr) array
        ``x(T[0]-)``.
    interpolation : {"foh", "zoh", "hermite"}
    z1_0 : (nf, ntr) array, optional
        Slow initial coordinates (overrides ``L X0`` and skips the jump at ``T[0]``; used by
        the impulse response).
    strict : bool
        Raise instead of carrying a jump at ``T[0]`` (InconsistentInitialStateError) or
        Dirac impulses at later samples (InputDerivativeError).

    Returns
    -------
    X : (n, ntr, nT) smooth state (right limits; the left limit at ``T[-1]``)
    Y : (p, ntr, nT) smooth output
    records : list of JumpRecord, sorted by trace and time
    """
    n, nf = dec.n, dec.nf
    m, ntr, nT = derivs.shape[1:]
    t0 = float(T[0])
    hs, gid = step_groups(T)
    h = np.diff(T)
    nu = dec.input_order  # the fast part needs u^(0..nu-1)
    if interpolation == "zoh":
        r, npoly = -1, 1
        a = derivs[0][None, :, :, :-1]  # (1, m, ntr, nT-1)
    else:
        r = derivs.shape[0] - 1
        npoly = 2 * r + 2
        Tm, Hinv = _hermite_matrices(r)
        scale = h[None, :] ** np.arange(r + 1)[:, None]  # (r+1, nT-1)
        uL = derivs[:, :, :, :-1] * scale[:, None, None, :]
        uR = derivs[:, :, :, 1:] * scale[:, None, None, :]
        a = np.empty((npoly, m, ntr, nT - 1))
        a[: r + 1] = uL
        a[r + 1 :] = np.einsum("il,l...->i...", Hinv, uR - np.einsum("ij,j...->i...", Tm, uL))
    # slow part: exact for the interpolated input, one matrix exponential per distinct step
    Phis, forcing = [], np.empty((nT - 1, nf, ntr))
    for g, hg in enumerate(hs):
        Phi, Gam = _augmented_expm(dec.J, dec.B1, hg, npoly)
        Phis.append(Phi)
        sel = np.flatnonzero(gid == g) if len(hs) > 1 else slice(None)
        forcing[sel] = _forcing(Gam, a[:, :, :, sel])
    z0 = dec.L @ X0 if z1_0 is None else z1_0
    Z = _recurrence(Phis, gid, z0, forcing)  # (nT, nf, ntr)
    X = _apply_steps(dec.Q1, Z) if nf else np.zeros((n, ntr, nT))
    # fast part from the right derivatives of the interpolant (left limit at T[-1])
    jmax = min(nu - 1, npoly - 1)
    dright = np.zeros((jmax + 1, m, ntr, nT))
    if interpolation == "zoh":
        dright[0] = derivs[0]
    else:
        for j in range(jmax + 1):
            dright[j, :, :, :-1] = a[j] / h**j
            tail = sum(a[q, :, :, -1] / math.factorial(q - j) for q in range(j, npoly))
            dright[j, :, :, -1] = tail / h[-1] ** j
    for j in range(jmax + 1):
        if np.any(dec.F[j]):
            X += _apply(dec.F[j], dright[j])
    Y = _apply(dec.C, X) + _apply(dec.D, dright[0])

    records = []
    if z1_0 is None:
        for tr in range(ntr):
            x0 = X0[:, tr]
            dz0 = [dright[j, :, tr, 0] for j in range(jmax + 1)]
            x_after, Xc, Yc, jumped, _ = initial_jump(
                dec, x0, dz0, consistency_tol=consistency_tol, continuous=True
            )
            if not jumped:
                continue
            if strict:
                raise InconsistentInitialStateError(
                    f"the initial state X0 is not consistent with the input at t = {t0:g}+: "
                    f"the state jumps to x({t0:g}+) at distance "
                    f"{np.linalg.norm(x_after - x0):.3g} from X0"
                    + (
                        f" and the response has Dirac impulses up to delta^({Xc.shape[0] - 1})"
                        if Xc.shape[0]
                        else ""
                    )
                    + "; start from descriptor.consistent_initial_state(sys, X0, u0, "
                    "du0=...).nearest, or pass strict=False to carry the jump"
                )
            records.append(JumpRecord(t0, tr, Xc, Yc, x0.copy(), x_after.copy()))
    records.extend(_interior_impulses(dec, T, a, h, r, npoly, derivs, X, interpolation, strict))
    records.sort(key=lambda rec: (rec.trace, rec.time))
    return X, Y, records


def _interior_impulses(dec, T, a, h, r, npoly, derivs, X, interpolation, strict):
    """Jumps of input derivatives at the samples after ``T[0]`` and the Diracs they cause.

    The interpolant is ``C^r`` (``r = -1`` for zoh): its derivatives of orders
    ``j = r+1 .. 2r+1`` jump at the samples (at ``T[1:-1]``; also at ``T[-1]`` for zoh,
    whose value there is ``U[-1]``).  A jump ``d`` of ``u^(j)`` makes ``u^(j+1+i)`` contain
    ``d delta^(i)``, hence the state impulse ``sum_j F[i+1+j] d_j delta^(i)``.
    """
    nT = T.size
    nu = dec.input_order
    if interpolation == "zoh":
        ks = np.arange(1, nT)
        jorders = [0] if nu >= 1 else []
        jumps = {0: derivs[0][:, :, 1:] - derivs[0][:, :, :-1]}  # exact differences
    else:
        ks = np.arange(1, nT - 1)
        jorders = list(range(r + 1, min(npoly - 1, nu - 1) + 1))
        jumps = {}
        if ks.size and jorders:
            tmax = max(abs(T[0]), abs(T[-1]))
            sigma_int = np.max(np.abs(a), axis=0)  # (m, ntr, nT-1)
            sigma = np.maximum(sigma_int[:, :, :-1], sigma_int[:, :, 1:])
            hmin = np.minimum(h[:-1], h[1:])
            for j in jorders:
                right = a[j][:, :, 1:] / h[1:] ** j
                left = sum(a[q][:, :, :-1] / math.factorial(q - j) for q in range(j, npoly))
                d = right - left / h[:-1] ** j
                # rounding level of the differences of the samples and of the time stamps
                noise = 32 * EPS * sigma * (1.0 + tmax / hmin) / hmin**j
                d[np.abs(d) <= noise] = 0.0
                jumps[j] = d
    dirac = [j for j in jorders if j <= nu - 2 and any(np.any(dec.F[i]) for i in range(j + 1, nu))]
    if not ks.size or not dirac:
        return []
    mask = np.zeros((derivs.shape[2], ks.size), dtype=bool)
    for j in dirac:
        mask |= np.any(jumps[j] != 0, axis=0)
    if not mask.any():
        return []
    if strict:
        j0 = min(j for j in dirac if np.any(jumps[j] != 0))
        _, k_bad = np.nonzero(mask)
        what = {"zoh": "piecewise-constant (zoh)", "foh": "piecewise-linear (foh)"}.get(
            interpolation, f"C^{r} Hermite"
        )
        raise InputDerivativeError(
            f"the fast part of the system (index {dec.index}) depends on the input derivative "
            f"of order {j0 + 1} (N^{j0 + 1} B_f != 0), but the {what} interpolant of the "
            f"samples has jumps in its derivative of order {j0} at {int(mask.sum())} sample "
            f"time(s) (first t = {T[ks[k_bad.min()]]:g}), so its derivative of order "
            f"{j0 + 1} contains Dirac impulses there; give the input derivatives up to order "
            f"{nu - 1} (interpolation='hermite', input_derivatives=...), or pass strict=False "
            "to carry the impulses"
        )
    kmax = nu - 1 - min(dirac)  # number of delta orders that can occur
    n = dec.n
    records = []
    for tr, kk in zip(*np.nonzero(mask), strict=True):
        k = ks[kk]
        Xc = np.zeros((kmax, n))
        jump_x = np.zeros(n)
        for j in jorders:
            dj = jumps[j][:, tr, kk]
            if not np.any(dj):
                continue
            jump_x += dec.F[j] @ dj
            if j in dirac:
                for i in range(kmax):
                    if i + 1 + j < nu:
                        Xc[i] += dec.F[i + 1 + j] @ dj
        Xc, Yc = _clean_rows(Xc, Xc @ dec.C.T, dec.C, dec, 0.0)
        if Xc.shape[0] == 0:
            continue
        after = X[:, tr, k].copy()
        records.append(JumpRecord(float(T[k]), int(tr), Xc, Yc, after - jump_x, after))
    return records


# ------------------------------------------------------------------------------ discrete
def simulate_discrete(dec, U, X0, *, t0=0.0, future="hold", strict=False, consistency_tol=None):
    """Response of ``E x[k+1] = A x[k] + B u[k]`` for ``U`` (m, ntr, nT), ``X0`` (n, ntr).

    ``x[k] = Q1 z1[k] - sum_j Q2 N^j B2 u[k + j]`` with ``z1[k+1] = J z1[k] + B1 u[k]``,
    ``z1[0] = L X0``.  Samples beyond the horizon are the last one held (``"hold"``) or
    zero (``"zero"``).  Returns ``X, Y, records`` (records: the jump at ``k = 0`` only).
    """
    n, nf = dec.n, dec.nf
    m, ntr, nT = U.shape
    nu = dec.input_order
    extra = nu - 1
    if extra > 0:
        tail = U[:, :, -1:] if future == "hold" else np.zeros((m, ntr, 1))
        Uext = np.concatenate([U, np.repeat(tail, extra, axis=2)], axis=2)
    else:
        Uext = U
    z0 = dec.L @ X0
    forcing = (
        np.ascontiguousarray(_apply(dec.B1, U[:, :, :-1]).transpose(2, 0, 1))
        if nT > 1
        else np.zeros((0, nf, ntr))
    )
    Z = _recurrence([dec.J], np.zeros(max(nT - 1, 0), dtype=int), z0, forcing)
    X = _apply_steps(dec.Q1, Z) if nf else np.zeros((n, ntr, nT))
    for j in range(nu):
        if np.any(dec.F[j]):
            X += _apply(dec.F[j], Uext[:, :, j : j + nT])
    Y = _apply(dec.C, X) + _apply(dec.D, U)
    records = []
    for tr in range(ntr):
        x0 = X0[:, tr]
        x_after = X[:, tr, 0]
        xtol = _consistency_tol(dec, x0, x_after, consistency_tol)
        if np.linalg.norm(x_after - x0) > xtol:
            if strict:
                raise InconsistentInitialStateError(
                    "the initial state X0 is not consistent with the inputs u[0], u[1], ...: "
                    "the algebraic (fast) part of x[0] is fixed by the inputs, at distance "
                    f"{np.linalg.norm(x_after - x0):.3g} from X0; start from "
                    "descriptor.consistent_initial_state(sys, X0, u0, du0=...).nearest"
                )
            records.append(
                JumpRecord(
                    float(t0),
                    tr,
                    np.zeros((0, n)),
                    np.zeros((0, dec.C.shape[0])),
                    x0.copy(),
                    x_after.copy(),
                )
            )
    return X, Y, records
