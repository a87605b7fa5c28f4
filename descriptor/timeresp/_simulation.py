"""Simulation of the smooth part of a response and of its jumps and Dirac impulses, the
numerical kernel of :mod:`descriptor.timeresp` (private).

:func:`simulate_continuous` and :func:`simulate_discrete` compute the smooth part of the
response on a time grid and the Dirac impulses at the jump times, from the decoupling of
:mod:`descriptor.timeresp._decoupling`; :func:`initial_jump` computes the jump at ``t = 0``
caused by an initial state that is inconsistent with the input (used by
:func:`descriptor.consistent_initial_state`).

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

from ..exceptions import InconsistentInitialStateError, InputDerivativeError
from ..tolerance import EPS

__all__ = ["JumpRecord", "initial_jump", "step_groups", "simulate_continuous", "simulate_discrete"]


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
    Phi = np.ascontiguousarray(expM[:nf, :nf])  # a strided view slows every product down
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
    products added in place (no allocation per step).  Why the loop is not blocked: see
    ``docs/design_notes.rst``.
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
    X : (n, ntr, nT) smooth state (right limits at ``T[0]``, the left limit at ``T[-1]``;
        at the interior samples the symmetric value of the terms with input derivatives that
        jump there, see :func:`_symmetric_correction`)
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
    if interpolation != "zoh" and nT > 2 and jmax > r:
        X = X + _symmetric_correction(dec, a, h, r, npoly, jmax, dright)
        Y = _apply(dec.C, X) + _apply(dec.D, dright[0])
    return X, Y, records


def _symmetric_correction(dec, a, h, r, npoly, jmax, dright):
    """Change of the fast part at the interior samples from right limits to symmetric values.

    The interpolant is ``C^r``: its derivatives of orders ``j = r+1 .. jmax`` jump at
    ``T[1:-1]``.  There the fast part ``sum_j F_j u^(j)`` takes the mean of the left and the
    right derivative, ``(u^(j)(t_k-) + u^(j)(t_k+)) / 2``: for foh and equal steps the
    central difference ``(U[k+1] - U[k-1]) / (2 h)``, second order in ``h`` for a sampled
    smooth input (the right limit alone is the forward difference, first order).  Returns
    the ``(n, ntr, nT)`` correction (zero at ``T[0]`` and ``T[-1]``).
    """
    corr = np.zeros((dec.n,) + dright.shape[2:])
    for j in range(r + 1, jmax + 1):
        if not np.any(dec.F[j]):
            continue
        left = sum(a[q][:, :, :-1] / math.factorial(q - j) for q in range(j, npoly))
        left = left / h[:-1] ** j  # (m, ntr, nT-2): derivative at t_k- of segment k-1
        right = dright[j][:, :, 1:-1]
        corr[:, :, 1:-1] += _apply(dec.F[j], 0.5 * (left - right))
    return corr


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
