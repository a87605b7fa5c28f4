"""The L-infinity norm of a proper state-space system, certified (matrices in, numbers out).

:func:`linf_norm` computes ``||G||_inf = sup_w sigma_max(G(jw))`` of
``G(s) = C (sI - A)^{-1} B + D`` (no pole on the imaginary axis) by the quadratically
convergent level-set iteration of Boyd, Balakrishnan (1990) and Bruinsma, Steinbuch (1990):
``gamma`` is a singular value of ``G(jw)`` exactly when ``jw`` is an eigenvalue of the
extended (even) pencil

.. math::

    s \\begin{bmatrix} I & 0 & 0 \\\\ 0 & I & 0 \\\\ 0 & 0 & 0 \\end{bmatrix} -
    \\begin{bmatrix} A & 0 & B \\\\ -C^T C & -A^T & -C^T D \\\\
                     D^T C & B^T & D^T D - \\gamma^2 I \\end{bmatrix}

(for a minimal realization).  Its ``m`` trivial infinite eigenvalues are deflated by an
orthogonal compression of the last block column (a QR factorization), leaving a
``2n x 2n`` pencil; when ``gamma^2 I - D^T D`` is well conditioned the Hamiltonian matrix
obtained by eliminating ``u`` is used instead (the same eigenvalues, a standard eigenvalue
problem).

Certification: the returned value is ``sigma_max(G(j w_peak))`` evaluated at the returned
frequency (a lower bound), and the pencil at ``gamma = (1 + tol) * value`` has no eigenvalue
on the imaginary axis, so that ``value <= ||G||_inf <= (1 + tol) value``.
"""

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..exceptions import IllConditionedWarning
from ..tolerance import svd_values
from .evaluation import diagonal_blocks, shifted_schur_solve

__all__ = ["LinfNorm", "linf_norm", "frequency_evaluator"]

#: Eigenvalues ``lambda`` of the level-set pencil with ``|Re lambda| <= IMAG_TOL |lambda|``
#: are candidates for imaginary ones (a relative test: it does not depend on the time
#: unit).  The test is deliberately loose: near a sharp peak the eigenvalues that meet on
#: the axis are ill-conditioned, and rounding moves them off it by far more than ``eps``.
#: No candidate is trusted: ``sigma_max`` is evaluated at every candidate frequency and at
#: the midpoints between consecutive ones, and the level is certified when none of these
#: values exceeds it (an imaginary pair at the level brackets an interval where
#: ``sigma_max`` exceeds it, and a pair perturbed off the axis keeps its imaginary part
#: near the peak).
IMAG_TOL = 1e-4

#: Smallest relative accuracy that the imaginary-eigenvalue test can certify.
MIN_TOL = 1e-13

#: When ``gamma^2 - ||D||_2^2 >= HAMILTONIAN_MARGIN * gamma^2`` the Hamiltonian matrix is
#: used; otherwise (a peak close to ``||D||``, the value at infinity) the extended pencil.
HAMILTONIAN_MARGIN = 1e-2

MAX_ITERATIONS = 60


@dataclass(frozen=True)
class LinfNorm:
    """Result of :func:`linf_norm`.

    Attributes
    ----------
    gpeak : float
        ``sigma_max(G(j fpeak))`` (``||D||_2`` when ``fpeak`` is infinite).
    fpeak : float
        Frequency of the peak, ``>= 0`` (``inf``: the supremum is the value at infinity).
    upper : float
        Certified upper bound: the level-set pencil has no imaginary eigenvalue at it.
        ``nan`` when the iteration could not certify it (then a warning was issued).
    iterations : int
        Number of eigenvalue problems solved.
    """

    gpeak: float
    fpeak: float
    upper: float
    iterations: int

    @property
    def certified(self):
        return bool(np.isfinite(self.upper))


def frequency_evaluator(A, B, C, D):
    """A function ``w -> sigma_max(G(j w))`` for arrays of frequencies (one real Schur form).

    ``G(jw) = C (jwI - A)^{-1} B + D`` is evaluated with the real Schur form
    ``A = U T U^T`` computed once and the blocked back substitution of ``sys(s)``
    (:func:`descriptor.pencil.evaluation.shifted_schur_solve` with ``E = I``), vectorized
    over the frequencies (backward stable per frequency).  ``inf`` frequencies give ``||D||_2``.
    """
    n = A.shape[0]
    dn = float(svd_values(D)[0]) if D.size else 0.0
    if n == 0:

        def const(w):
            return np.full(np.shape(np.atleast_1d(w)), dn)

        return const
    T, U = sla.schur(A, output="real", check_finite=False)
    blocks = diagonal_blocks(T)
    eye = np.eye(n)
    Bt = U.T @ B
    Ct = C @ U

    def values(w):
        w = np.atleast_1d(np.asarray(w, dtype=float))
        out = np.full(w.shape, dn)
        fin = np.isfinite(w)
        if fin.any():
            X, _ = shifted_schur_solve(T, eye, blocks, Bt, 1j * w[fin], 0.0)
            G = np.einsum("pn,nmk->kpm", Ct, X) + D[None, :, :]
            out[fin] = np.linalg.svd(G, compute_uv=False)[:, 0]
        return out

    return values


def _modal_screen(A, B, C, D, poles, V, extra):
    """Frequencies near the peak from the (possibly ill-conditioned) modal form.

    ``G(jw) ~ Cm diag(1 / (jw - p)) Bm + D`` with ``Cm = C V``, ``Bm = V^{-1} B``: cheap
    (``O(n p m)`` per frequency) on a grid around every pole (``|Im p| + k |Re p|``, the
    width of its resonance) and a logarithmic grid; only used to choose where the accurate
    evaluation looks, never as a value.  Returns a few locally refined frequencies.
    """
    try:
        Bm = np.linalg.solve(V, B)
    except np.linalg.LinAlgError:  # pragma: no cover - defective A
        return np.asarray(extra, float)
    Cm = C @ V

    def sig(w):
        w = np.atleast_1d(w)
        R = 1.0 / (1j * w[:, None] - poles[None, :])  # (N, n)
        G = np.einsum("pn,kn,nm->kpm", Cm, R, Bm) + D[None]
        return np.linalg.svd(G, compute_uv=False)[:, 0]

    wi, wr = np.abs(poles.imag), np.abs(poles.real)
    offs = np.array([-2.0, -1.0, -0.5, -0.2, 0.0, 0.2, 0.5, 1.0, 2.0])
    grid = (wi[:, None] + wr[:, None] * offs[None, :]).ravel()
    mags = np.abs(poles)
    mags = mags[mags > 0]
    lo, hi = (mags.min() / 10, mags.max() * 10) if mags.size else (1e-3, 1e3)
    grid = np.concatenate([[0.0], grid, mags, np.geomspace(lo, hi, 60), np.asarray(extra, float)])
    grid = np.unique(grid[np.isfinite(grid) & (grid >= 0)])
    vals = sig(grid)
    if not np.isfinite(vals).all():
        return grid
    order = np.argsort(vals)[::-1][:4]
    out = [grid[k] for k in order]
    for k in order:  # golden-section refinement between the neighbours of the grid point
        a = grid[k - 1] if k > 0 else grid[k]
        b = grid[k + 1] if k + 1 < grid.size else grid[k]
        gr = (np.sqrt(5) - 1) / 2
        x1, x2 = b - gr * (b - a), a + gr * (b - a)
        f1, f2 = sig(x1)[0], sig(x2)[0]
        for _ in range(40):
            if f1 > f2:
                b, x2, f2 = x2, x1, f1
                x1 = b - gr * (b - a)
                f1 = sig(x1)[0]
            else:
                a, x1, f1 = x1, x2, f2
                x2 = a + gr * (b - a)
                f2 = sig(x2)[0]
        out.append((a + b) / 2)
    return np.array(out)


def _level_set_eigenvalues(A, B, C, D, gamma):
    """Eigenvalues of the level-set pencil at ``gamma`` (2n of them)."""
    n, m = B.shape
    dn = svd_values(D)[0] if D.size else 0.0
    if gamma**2 - dn**2 >= HAMILTONIAN_MARGIN * gamma**2:
        R = gamma**2 * np.eye(m) - D.T @ D
        L = np.linalg.cholesky(R)
        Bl = sla.solve_triangular(L, B.T, lower=True, check_finite=False).T  # B L^{-T}
        Dl = sla.solve_triangular(L, D.T, lower=True, check_finite=False).T  # D L^{-T}
        F = A + Bl @ (Dl.T @ C)
        H = np.block(
            [
                [F, Bl @ Bl.T],
                [-(C.T @ C + (C.T @ Dl) @ (Dl.T @ C)), -F.T],
            ]
        )
        return sla.eigvals(H, overwrite_a=True, check_finite=False)
    N = 2 * n + m
    M0 = np.zeros((N, N))
    M0[:n, :n] = A
    M0[:n, 2 * n :] = B
    M0[n : 2 * n, :n] = -C.T @ C
    M0[n : 2 * n, n : 2 * n] = -A.T
    M0[n : 2 * n, 2 * n :] = -C.T @ D
    M0[2 * n :, :n] = D.T @ C
    M0[2 * n :, n : 2 * n] = B.T
    M0[2 * n :, 2 * n :] = D.T @ D - gamma**2 * np.eye(m)
    Qw, _ = sla.qr(M0[:, 2 * n :], mode="full", check_finite=False)
    Q2 = Qw[:, m:]
    M1 = np.zeros((N, 2 * n))
    M1[: 2 * n, : 2 * n] = np.eye(2 * n)
    ev = sla.eigvals(Q2.T @ M0[:, : 2 * n], Q2.T @ M1, overwrite_a=True, check_finite=False)
    return ev[np.isfinite(ev)]


def _imaginary(ev):
    """Nonnegative imaginary parts of the eigenvalues judged imaginary, sorted."""
    sel = np.abs(ev.real) <= IMAG_TOL * np.abs(ev)
    w = np.abs(ev.imag[sel])
    return np.unique(np.round(w, 15)) if w.size else w


def linf_norm(A, B, C, D, *, tol=1e-10, candidates=(), eig=None):
    """Certified L-infinity norm of ``C (sI - A)^{-1} B + D`` (continuous time).

    Parameters
    ----------
    A : (n, n) ndarray
        No eigenvalue on the imaginary axis that is controllable and observable (the norm
        would be infinite; the caller decides that case).
    B, C, D : ndarray
    tol : float, optional
        Relative accuracy: ``gpeak <= ||G||_inf <= (1 + tol) gpeak`` (default 1e-10;
        values below ``MIN_TOL = 1e-13`` are raised to it).
    candidates : sequence of float, optional
        Extra frequencies where ``sigma_max`` is evaluated to start the iteration.
    eig : tuple, optional
        ``(poles, V)``, the eigenvalues and right eigenvectors of ``A``, when computed.

    Returns
    -------
    LinfNorm

    Warns
    -----
    IllConditionedWarning
        The iteration did not converge in ``MAX_ITERATIONS`` steps; the lower bound is
        returned.

    Notes
    -----
    The start value is the largest of ``||D||_2``, ``sigma_max(G(0))`` and the values at the
    moduli and imaginary parts of the poles (where resonance peaks are).  Each step takes the
    imaginary eigenvalues ``j w_1 < ... < j w_k`` of the level-set pencil at
    ``gamma = (1 + tol) gamma_lb`` and evaluates ``sigma_max`` at them and at the midpoints
    ``(w_i + w_{i+1}) / 2`` (Bruinsma and Steinbuch); the iteration stops when no value
    exceeds the level (see ``IMAG_TOL``: candidates are never trusted without an
    evaluation).  The tests are relative, so scaling time (``A -> aA``,
    ``B -> aB``) scales the frequency and leaves the value.

    References
    ----------
    S. Boyd and V. Balakrishnan, "A regularity result for the singular values of a
    transfer matrix and a quadratically convergent algorithm for computing its
    L-infinity norm", Systems Control Lett. 15 (1990) 1-7.
    N. A. Bruinsma and M. Steinbuch, "A fast algorithm to compute the H-infinity norm of a
    transfer function matrix", Systems Control Lett. 14 (1990) 287-293.
    P. Benner, V. Sima and M. Voigt, "L-infinity norm computation for continuous-time
    descriptor systems using structured matrix pencils", IEEE Trans. Automat. Control 57
    (2012) 233-238.

    Examples
    --------
    >>> import numpy as np
    >>> r = linf_norm(np.array([[-1.0]]), np.array([[1.0]]), np.array([[1.0]]), np.zeros((1, 1)))
    >>> round(r.gpeak, 12), r.fpeak, r.certified
    (1.0, 0.0, True)
    """
    A, B, C, D = (np.asarray(M, dtype=float) for M in (A, B, C, D))
    tol = max(float(tol), MIN_TOL)
    n = A.shape[0]
    dn = float(svd_values(D)[0]) if D.size else 0.0
    if n == 0 or B.shape[1] == 0 or C.shape[0] == 0 or not (B.any() and C.any()):
        return LinfNorm(dn, 0.0 if n == 0 else np.inf, dn, 0)
    sigma = frequency_evaluator(A, B, C, D)
    poles, V = sla.eig(A, check_finite=False) if eig is None else eig
    rho = float(np.linalg.norm(A, 1))
    w0 = np.concatenate([[0.0], np.abs(poles), np.abs(poles.imag), np.asarray(candidates, float)])
    w0 = np.concatenate([w0, _modal_screen(A, B, C, D, poles, V, w0)])
    w0 = np.unique(w0[np.isfinite(w0)])
    v0 = sigma(w0)
    k = int(np.argmax(v0))
    glb, fpk = float(v0[k]), float(w0[k])
    if dn >= glb:
        glb, fpk = dn, np.inf
    if glb == 0.0:  # G vanishes at all test points: probe the decades of the poles
        ws = np.geomspace(max(rho, 1e-300) * 1e-6, max(rho, 1e-300) * 1e6, 25)
        vs = sigma(ws)
        k = int(np.argmax(vs))
        glb, fpk = float(vs[k]), float(ws[k])
        if glb == 0.0:
            return LinfNorm(0.0, 0.0, 0.0, 0)
    it = 0
    upper = np.nan
    while it < MAX_ITERATIONS:
        gamma = (1.0 + tol) * glb
        it += 1
        w = _imaginary(_level_set_eigenvalues(A, B, C, D, gamma))
        if w.size == 0:
            upper = gamma
            break
        pts = np.concatenate([w, (w[1:] + w[:-1]) / 2]) if w.size > 1 else w
        vals = sigma(pts)
        j = int(np.argmax(vals))
        if vals[j] > glb:
            glb, fpk = float(vals[j]), float(pts[j])
        if vals[j] <= gamma:
            # every candidate examined, none above the level: certified
            upper = max(gamma, glb)
            break
    if not np.isfinite(upper):
        warnings.warn(
            f"linf_norm: the level-set iteration did not converge in {it} eigenvalue "
            f"problems; the value {glb:.17g} is a lower bound of the norm",
            IllConditionedWarning,
            stacklevel=3,
        )
    return LinfNorm(glb, fpk, upper, it)
