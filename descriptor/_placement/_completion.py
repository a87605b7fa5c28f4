"""Free blocks of the closed-loop left eigenvector matrix, and the gain formulas.

Derivative feedback (``E + B Kd`` nonsingular)
    With the real eigenvector matrix ``V`` (admissible columns) and ``W = B^+ (A V - E V L)``
    (``L`` the real block diagonal pole matrix), every ``Z`` gives

    .. math::

        K_d = Z V^{-1}, \\quad K_p = (W - Z L) V^{-1}, \\quad
        (A - B K_p) V = (E + B K_d) V L, \\quad Y := (E + B K_d) V = E V + B Z,

    and the rows of ``Y^{-1}`` are the left eigenvectors normalised by ``y^H (E + B Kd) v = 1``.
    In the basis ``[U1, U2]`` (range of ``B`` and its complement) the rows ``U2' Y = U2' E V``
    are fixed; the rows ``U1' Y`` are free.  The construction puts the free rows orthogonal to
    the fixed ones, ``U1' Y = sigma Omega N'`` (``N`` a basis of the null space of the fixed
    rows, ``Omega`` the orthogonal polar factor of ``U1' E V N``, i.e. the rotation closest to
    the open-loop rows), so that the singular values of ``Y`` are those of the fixed rows and
    ``sigma``; the one free scale ``sigma`` (and the choice of keeping or removing the part of
    the open-loop free rows in the fixed rows' row space) is searched on the objective

    .. math::

        \\log \\max_i \\kappa_i + w_s \\log \\rho + w \\log(\\|K_p\\| + \\|K_d\\|)

    (``w = weight``, ``w_s = singularity_weight``).  Both robustness terms refer to
    *componentwise relative perturbations of the plant data* ``|dA| <= eta |A|``,
    ``|dE| <= eta |E|``, ``|dB| <= eta |B|`` with the gains fixed, which perturb the closed
    loop by ``|dA_K| <= eta W_A``, ``|dE_K| <= eta W_E``,
    ``W_A = |A| + |B| |Kp|``, ``W_E = |E| + |B| |Kd|``:

    * ``kappa_i = |y_i|^T (W_A + |lambda_i| W_E) |v_i| / |y_i^H E_K v_i|``, the first-order
      sensitivity of the pole ``lambda_i`` (``d lambda = y^H (dA_K - lambda dE_K) v /
      y^H E_K v``);
    * ``rho = rho(|E_K^{-1}| W_E)``, the spectral radius: ``1 / rho`` is a lower bound on
      the relative componentwise perturbation that makes ``E_K`` singular, i.e. sends a
      pole through infinity into the other half plane (Demmel 1992), and is within a factor
      ``(3 + 2 sqrt 2) n`` of it (Rump 1999).

    Unlike norms relative to the closed-loop matrices, these do not reward a ``Kd`` that
    cancels ``E`` (``|E| + |B| |Kd|`` stays large while ``E + B Kd`` shrinks); they are
    invariant under diagonal scaling of the states and equations (units) and leave
    structural zeros of the model unperturbed.

Proportional feedback (``E`` singular, closed loop of index one)
    With ``S`` an orthonormal basis of ``ker E`` and ``G = K S``:
    ``K = [W, G] [V, S]^{-1}``, ``Y = [E V, (A - B K) S] = [E V, A S - B G]``.  In SVD
    coordinates of ``E`` the matrix ``Y`` is block upper triangular with the algebraic block
    ``Y22 = U_E2' (A - B K) S = A22 - B2 G``; index one holds iff ``Y22`` is nonsingular.  The
    same orthogonal completion (on the rows of ``A22`` in the range of ``B2``) makes ``Y22``
    well-conditioned; its scale is searched on
    ``log max_i kappa_i + log(||A - BK|| ||Y22^{-1}||) + weight * log ||K||``: the second term
    is the reciprocal relative distance of the closed loop to a higher index.

References
----------
J. W. Demmel, "The componentwise distance to the nearest singular matrix", SIAM J. Matrix
Anal. Appl. 13 (1992) 10-19.
S. M. Rump, "Ill-conditioned matrices are componentwise near to singularity", SIAM Rev. 41
(1999) 102-112.
G. W. Stewart, J.-G. Sun, *Matrix Perturbation Theory*, Academic Press 1990, Ch. VI
(first-order perturbation of simple generalized eigenvalues).
"""

import numpy as np
import scipy.linalg as sla
from scipy.optimize import minimize_scalar

from ._knv import real_lambda

__all__ = [
    "AlgebraicPart",
    "derivative_gain_index_one",
    "derivative_gain_structural",
    "p_gains",
    "pd_gains",
    "singularity_ratio",
    "svd_split",
]

#: Half-width (in decades) of the search interval of the free scale around the range of
#: the singular values of the fixed rows.
SEARCH_DECADES = 2.0


def svd_split(M, tol):
    """``(U1, s1, V1, U2, V2)``: range/complement bases of ``M`` from one SVD.

    ``M = U1 diag(s1) V1^T`` with ``s1 > tol``; ``U2`` spans the left null space and ``V2``
    the right null space (numerically).
    """
    M = np.atleast_2d(M)
    p, q = M.shape
    if p == 0 or q == 0:
        return (np.zeros((p, 0)), np.zeros(0), np.zeros((q, 0)), np.eye(p), np.eye(q))
    U, s, Vt = sla.svd(M, full_matrices=True, lapack_driver="gesdd")
    r = int(np.count_nonzero(s > tol))
    return U[:, :r], s[:r], Vt[:r].T, U[:, r:], Vt[r:].T


def _norm2(M):
    if M.size == 0:
        return 0.0
    return float(sla.svdvals(M)[0])


def reference_scale(E, A, tol):
    """Fallback range of the free scale: the nonzero singular values of ``E`` (or ``||A||``)."""
    s = sla.svdvals(E) if E.size else np.zeros(0)
    s = s[s > tol]
    if s.size:
        return float(s.min()), float(s.max())
    a = _norm2(A)
    return (a, a) if a > 0 else (1.0, 1.0)


def _canonical_basis(X):
    """An orthonormal basis of ``span(X)`` (``X`` with orthonormal columns) that depends on
    the subspace only: the pivoted QR factorization of its orthogonal projector ``X X'``
    (unique), with the signs making the diagonal of ``R`` positive."""
    k = X.shape[1]
    if k == 0:
        return X
    Q, R, _ = sla.qr(X @ X.T, pivoting=True)
    signs = np.where(np.diag(R)[:k] < 0, -1.0, 1.0)
    return Q[:, :k] * signs


#: Largest dimension of the null space of ``C`` in :func:`_polar_factor` for which every
#: choice of signs of its completion is returned (``2^k`` candidates).
SIGN_CHOICES_UP_TO = 3


def _polar_factor(C, tol):
    """The orthonormal ``p x d`` matrices nearest to ``C`` (``p >= d``) and the singular
    values.

    ``U_r V_r'`` on the singular values above ``tol``; on the null space of ``C``, where
    any completion is equally near, the canonical bases of its right null space and of its
    left null space (:func:`_canonical_basis`), so that the choice does not depend on
    rounding errors (an SVD returns arbitrary signs and rotations of singular vectors of a
    zero singular value, and with them the completion would change with the units of
    the data).  The canonical bases are unique up to the sign of each vector, and the
    pairing of a left with a right vector changes the completion with that sign: all
    ``2^k`` sign choices are returned (``k`` the dimension of the null space, up to
    ``SIGN_CHOICES_UP_TO``; beyond, one), for the search to choose among them, so that
    the design does not depend on the signs either."""
    p, d = C.shape
    U, sv, Vh = sla.svd(C, full_matrices=True)
    r = int(np.count_nonzero(sv > tol))
    Om = U[:, :r] @ Vh[:r]
    if r == d:
        return [Om], sv
    left = _canonical_basis(U[:, r:])[:, : d - r]
    right = _canonical_basis(Vh[r:].T)
    k = d - r
    if k > SIGN_CHOICES_UP_TO:
        return [Om + left @ right.T], sv
    out = []
    for code in range(2**k):
        signs = np.array([-1.0 if code >> i & 1 else 1.0 for i in range(k)])
        out.append(Om + (left * signs) @ right.T)
    return out, sv


def orth_completion(F0, Gfix, tol, ref):
    """Data of the completion ``F(sigma, t) = sigma Omega N' + t F0 (I - N N')``.

    Returns ``(N, Omega, lo, hi, sigma_star)`` or None when the free rows cannot make the
    matrix ``[F; Gfix]`` nonsingular (null space of ``Gfix`` larger than the number of free
    rows).  ``[lo, hi]`` is the range of the nonzero singular values of ``Gfix`` (or
    ``ref`` when there are none), ``sigma_star`` the scale closest to ``F0`` (0 when
    ``F0 N`` is negligible, below ``tol``).  ``data[5]`` lists every ``Omega`` of
    :func:`_polar_factor` (the first is ``Omega``).
    """
    p, c = F0.shape
    if Gfix.shape[0] == 0:
        N = np.eye(c)
        gs = np.zeros(0)
    else:
        _, gs, _, _, N = svd_split(Gfix, tol)
    d = N.shape[1]
    if d > p:
        return None
    C = F0 @ N
    if d == 0:
        Oms = [np.zeros((p, 0))]
        sv = np.zeros(0)
    else:
        Oms, sv = _polar_factor(C, tol)
    sigma_star = float(sv.sum() / d) if d and sv.sum() / d > tol else 0.0
    if gs.size:
        lo, hi = float(gs.min()), float(gs.max())
    else:
        lo, hi = ref
    return N, Oms[0], lo, hi, sigma_star, Oms


def default_scale(data):
    """The scale closest to the open-loop rows, clipped to the fixed rows' range."""
    lo, hi, sigma_star = data[2], data[3], data[4]
    return float(np.clip(sigma_star, lo, hi)) if sigma_star > 0 else hi


def _default_derivative_rows(A, E, X, B, tol):
    """``Z`` with ``(E + B Kd) X = E X + B Z`` completed at :func:`default_scale` (rows in
    the range of ``B`` orthogonal to the fixed ones), or None if impossible."""
    U1, s1, Vb1, U2, _ = svd_split(B, tol)
    F0 = U1.T @ E @ X
    data = orth_completion(F0, U2.T @ E @ X, tol, reference_scale(E, A, tol))
    if data is None:
        return None
    F = free_rows(data, F0, default_scale(data), 0.0)
    return Vb1 @ ((F - F0) / s1[:, None])


def free_rows(data, F0, sigma, t, Om=None):
    """``sigma Omega N' + t F0 (I - N N')`` (``Omega = data[1]`` unless given)."""
    N = data[0]
    Om = data[1] if Om is None else Om
    F = sigma * (Om @ N.T)
    if t:
        F = F + t * (F0 - (F0 @ N) @ N.T)
    return F


def _search(objective, lo, hi, sigma_star, ts=(0.0, 1.0)):
    """Minimise ``objective(sigma, t)`` over ``log sigma`` for each ``t``; the best
    ``(sigma, t, value)``."""
    a = np.log(lo) - SEARCH_DECADES * np.log(10.0)
    b = np.log(hi) + SEARCH_DECADES * np.log(10.0)
    best = (np.inf, None, None)
    for t in ts:
        starts = [np.clip(np.log(sigma_star), a, b)] if sigma_star > 0 else []
        starts += [np.log(lo), np.log(hi)]
        for x in starts:
            f = objective(float(np.exp(x)), t)
            if f < best[0]:
                best = (f, float(np.exp(x)), t)
        res = minimize_scalar(
            lambda x, t=t: objective(float(np.exp(x)), t),
            bounds=(a, b),
            method="bounded",
            options={"xatol": 1e-4, "maxiter": 100},
        )
        if res.fun < best[0]:
            best = (float(res.fun), float(np.exp(res.x)), t)
    return best[1], best[2], best[0]


#: Relative difference of objective values below which two completions are equally good
#: (then the secondary criterion of :func:`_search_completions` decides).
TIE = 1e-8


#: Candidates of :func:`_search_completions` whose objective at the canonical scale is
#: within this much (in the logarithmic units of the objective) of the best are all
#: searched.
SEARCH_MARGIN = 0.1


def _search_completions(objective, data, secondary):
    """:func:`_search` of ``objective(sigma, t, Omega)`` over the ``Omega`` of ``data``;
    the best ``(sigma, t, Omega)`` (``sigma`` None when no value is finite).

    With several ``Omega`` (the sign choices of :func:`_polar_factor`) those whose
    objective at the canonical scale :func:`default_scale` (over ``t = 0, 1``) is within
    :data:`SEARCH_MARGIN` of the best are searched (the others cannot win but by a
    distant local minimum).  Final values within a relative :data:`TIE` are equally good
    (a symmetry of the problem can make two sign choices exactly equivalent); among them
    the smallest ``secondary(sigma, t, Omega)`` is taken, a quantity that does not depend
    on the signs of the bases (a gain norm), so that the choice does not either.
    """
    lo, hi, sigma_star = data[2], data[3], data[4]
    candidates = data[5]
    if len(candidates) > 1:
        s0 = default_scale(data)
        pre = [min(objective(s0, t, cand) for t in (0.0, 1.0)) for cand in candidates]
        best = min(pre)
        if np.isfinite(best):
            candidates = [
                c for c, v in zip(candidates, pre, strict=True) if v <= best + SEARCH_MARGIN
            ]
    found = []
    for Om in candidates:
        sigma, t, val = _search(lambda sg, tt, Om=Om: objective(sg, tt, Om), lo, hi, sigma_star)
        if sigma is not None and np.isfinite(val):
            found.append((val, sigma, t, Om))
    if not found:
        return None, None, data[1]
    best = min(v for v, *_ in found)
    ties = [f for f in found if f[0] <= best + TIE * abs(best)]
    _, sigma, t, Om = min(ties, key=lambda f: secondary(*f[1:])) if len(ties) > 1 else ties[0]
    return sigma, t, Om


def _row_norms_real(Yinv_rows, blocks):
    """Norms of the complex left eigenvectors from the rows of ``Y^{-1}`` (real form)."""
    out = []
    j = 0
    for _, size in blocks:
        if size == 1:
            out.append(np.linalg.norm(Yinv_rows[j]))
        else:
            v = 0.5 * np.sqrt(
                np.linalg.norm(Yinv_rows[j]) ** 2 + np.linalg.norm(Yinv_rows[j + 1]) ** 2
            )
            out.extend([v, v])
        j += size
    return np.array(out)


def kappas(Yinv_rows, blocks, poles, normA, normE):
    """Condition numbers ``(||A_K|| + |lambda| ||E_K||) ||x|| ||y||`` with ``y^H E_K x = 1``.

    The complex eigenvectors have unit norm (:mod:`._knv`), the left ones are the rows of
    ``Y_c^{-1} = P^{-1} Y^{-1}`` (``P`` the real-to-complex transform of each pair).
    """
    rn = _row_norms_real(Yinv_rows, blocks)
    return (normA + np.abs(poles) * normE) * rn


def _safe_log(x):
    """``log x`` for the objectives: ``+inf`` for non-finite ``x``, floored at the tiniest
    positive number (a zero gain, e.g. without inputs, must not give ``-inf``)."""
    if not np.isfinite(x):
        return np.inf
    return float(np.log(max(x, np.finfo(float).tiny)))


def _abs_eigenvectors(Vr, Yinv, blocks):
    """Moduli ``|v_i|`` (columns) and ``|y_i|`` (rows) of the complex right and left
    eigenvectors from the real representation (``v = a + ib`` stored as ``[a, b]``; the left
    row of ``v`` is ``(r_j - i r_{j+1}) / 2`` with ``r`` the rows of ``Y^{-1}``)."""
    X = np.abs(Vr)
    Yl = np.abs(Yinv)
    j = 0
    for _, size in blocks:
        if size == 2:
            x = np.hypot(Vr[:, j], Vr[:, j + 1])
            y = 0.5 * np.hypot(Yinv[j], Yinv[j + 1])
            X[:, j] = X[:, j + 1] = x
            Yl[j] = Yl[j + 1] = y
        j += size
    return X, Yl


def robustness(A, E, B, Kp, Kd, Vr, Yinv, blocks, poles):
    """Componentwise robustness measures of a PD closed loop (module notes).

    ``Vr`` is the real eigenvector matrix and ``Yinv`` the inverse of
    ``Y = (E + B Kd) Vr`` (its rows the left eigenvectors).  Returns ``(kappa, rho)``: the
    componentwise condition number of every pole (order of ``poles``) and
    ``rho(|(E + B Kd)^{-1}| (|E| + |B| |Kd|))``.
    """
    aB = np.abs(B)
    WA = np.abs(A) + aB @ np.abs(Kp)
    WE = np.abs(E) + aB @ np.abs(Kd)
    X, Yl = _abs_eigenvectors(Vr, Yinv, blocks)
    kappa = np.einsum("ij,ji->i", Yl, WA @ X + (WE @ X) * np.abs(poles)[None, :])
    return kappa, singularity_ratio(np.abs(Vr @ Yinv), WE)


def singularity_ratio(abs_inv, WE):
    """``rho(|M^{-1}| W_E)`` from ``|M^{-1}|``: the reciprocal of the lower bound
    ``1 / rho`` on the relative componentwise distance of ``M`` to singularity."""
    if abs_inv.size == 0:
        return 0.0
    return float(np.max(np.abs(np.linalg.eigvals(abs_inv @ WE))))


def gain_time_scale(A, E, poles):
    """The problem's own time scale ``tau`` that weights ``Kp`` against ``Kd``.

    ``Kd`` has the units of ``Kp`` times seconds (``u = -Kp x - Kd x'``), so the gain term
    of the PD search is ``||Kp|| tau + ||Kd||`` with ``tau = ||E||_2 / ||A||_2`` (the time
    scale of the open loop; ``1 / max |p|`` of the requested poles when ``A = 0``, 1 when
    both vanish).  Under a change of time unit, ``A -> a A``, ``poles -> a poles``, the
    gains become ``a Kp`` and ``Kd`` and ``tau -> tau / a``: the term, hence the chosen
    design, is unchanged (the robustness terms are invariant too).
    """
    nA, nE = _norm2(A), _norm2(E)
    if nA > 0.0 and nE > 0.0:
        return nE / nA
    size = float(np.max(np.abs(poles))) if np.size(poles) else 0.0
    return 1.0 / size if size > 0.0 else 1.0


def pd_gains(A, E, B, Vr, blocks, poles, tol, *, kd="search", weight=1.0, singularity_weight=1.0):
    """Derivative feedback design from a chosen real eigenvector matrix ``Vr`` (n x n).

    Returns ``(Kp, Kd)`` or None when ``E V`` cannot be completed (``rank [E, B] < n``).
    The gain term of the objective is ``||Kp|| tau + ||Kd||`` with the problem's own time
    scale ``tau`` (:func:`gain_time_scale`): every term of the objective is invariant
    under a change of the time unit (and of the input unit, which scales both gains).
    """
    tau = gain_time_scale(A, E, poles)
    L = real_lambda(blocks)
    U1, s1, Vb1, U2, _ = svd_split(B, tol)
    EV = E @ Vr
    W = (Vb1 / s1) @ (U1.T @ (A @ Vr - EV @ L))
    F0 = U1.T @ EV
    Gfix = U2.T @ EV
    data = orth_completion(F0, Gfix, tol, reference_scale(EV, A, tol))
    if data is None:
        return None

    def gains(sigma, t, Om=None):
        F = free_rows(data, F0, sigma, t, Om)
        Z = Vb1 @ ((F - F0) / s1[:, None])
        Kd = np.linalg.solve(Vr.T, Z.T).T
        Kp = np.linalg.solve(Vr.T, (W - Z @ L).T).T
        return Kp, Kd, EV + B @ Z

    def objective(sigma, t, Om=None):
        Kp, Kd, Y = gains(sigma, t, Om)
        gain = _safe_log(tau * _norm2(Kp) + _norm2(Kd))
        if kd == "min_norm":
            return gain
        try:
            Yinv = np.linalg.inv(Y)
        except np.linalg.LinAlgError:
            return np.inf
        kap, rho = robustness(A, E, B, Kp, Kd, Vr, Yinv, blocks, poles)
        val = _safe_log(kap.max() if kap.size else 1.0) + weight * gain
        return val + singularity_weight * _safe_log(rho) if singularity_weight else val

    Om = data[1]
    if data[0].shape[1] == 0:  # no free rows: the scale plays no role
        sigma, t = data[3], 0.0
    else:

        def secondary(sigma, t, Om):
            Kp, Kd, _ = gains(sigma, t, Om)
            return tau * np.linalg.norm(Kp) + np.linalg.norm(Kd)

        sigma, t, Om = _search_completions(objective, data, secondary)
        if sigma is None:
            return None
    Kp, Kd, _ = gains(sigma, t, Om)
    return Kp, Kd


def derivative_gain_structural(A, E, B, tol):
    """``Kd`` with ``E + B Kd`` nonsingular and well-conditioned, chosen without eigenvectors.

    The completion with ``V = I``: the rows of ``E + B Kd`` in the range of ``B`` are
    ``sigma Omega N'`` with ``sigma`` the scale closest to the open-loop rows clipped to the
    range of the singular values of the fixed rows (so ``cond(E + B Kd)`` equals the
    condition number of the fixed rows ``U2' E``).  Returns None if ``rank [E, B] < n``.
    """
    return _default_derivative_rows(A, E, np.eye(E.shape[1]), B, tol)


def derivative_gain_index_one(A, E, B, tol):
    """``Kd`` for ``rank [E, B] = q < n``: ``rank(E + B Kd) = q`` and an impulse
    controllable ``(E + B Kd, A, B)``.  Returns ``(Kd, Nker)`` or None if impossible.

    Notes
    -----
    Every ``ker(E + B Kd)`` lies in ``S_EB = {x : E x in Im B} = ker U2' E``.  The kernel
    ``Nker`` is the ``(n - q)``-dimensional subspace of ``S_EB`` whose image under ``A`` is
    best complementary to ``Im [E, B]`` (right singular vectors of ``P' A S_EB`` for the
    ``n - q`` largest singular values, ``P`` a basis of ``Im [E, B]^perp``): the closed loop
    ``(E + B Kd, A, B)`` is then impulse controllable iff ``rank [E, B, A S_EB] = n``.  On
    ``Nker``, ``Kd = -B^+ E`` (so ``(E + B Kd) Nker = 0``); on its orthogonal complement
    ``M`` the rows of ``(E + B Kd) M`` in the range of ``B`` are completed as in
    :func:`derivative_gain_structural`, giving ``rank (E + B Kd) = q``.
    """
    n = A.shape[0]
    U1, s1, Vb1, U2, _ = svd_split(B, tol)
    Bpinv = (Vb1 / s1) @ U1.T
    S_EB = svd_split(U2.T @ E, tol)[4] if U2.shape[1] else np.eye(n)
    _, _, _, P, _ = svd_split(np.hstack([E, B]), tol)
    q = n - P.shape[1]
    Mx = P.T @ A @ S_EB
    _, sm, Vm, _, _ = svd_split(Mx, tol)
    if sm.size < n - q:
        return None
    Nker = S_EB @ Vm[:, : n - q]
    Nker, _ = sla.qr(Nker, mode="economic")
    full, _ = sla.qr(Nker, mode="full")
    M = full[:, n - q :]
    Zm = _default_derivative_rows(A, E, M, B, tol)
    if Zm is None:
        return None
    Kd = -Bpinv @ E @ Nker @ Nker.T + Zm @ M.T
    return Kd, Nker


class AlgebraicPart:
    """SVD coordinates of a singular ``E`` for proportional feedback.

    ``E = U1 diag(s) V1'``, ``S = V2`` (kernel), ``UE2`` (left kernel);
    ``A22 = UE2' A S``, ``B2 = UE2' B`` and the row completion data of ``A22 - B2 G``.
    """

    def __init__(self, A, E, B, tol):
        UE1, _, _, UE2, V2 = svd_split(E, tol)
        self.S = V2
        self.UE1, self.UE2 = UE1, UE2
        self.A22 = UE2.T @ A @ V2
        self.B2 = UE2.T @ B
        Ub1, sb1, Vbb1, Ub2, _ = svd_split(self.B2, tol)
        self.Ub1, self.sb1, self.Vbb1, self.Ub2 = Ub1, sb1, Vbb1, Ub2
        self.F0 = Ub1.T @ self.A22
        self.Gfix = Ub2.T @ self.A22
        self.data = orth_completion(self.F0, self.Gfix, tol, reference_scale(self.A22, A, tol))

    @property
    def feasible(self):
        """True when some ``G`` makes ``A22 - B2 G`` nonsingular (impulse controllability)."""
        return self.data is not None

    def G(self, sigma, t, Om=None):
        F = free_rows(self.data, self.F0, sigma, t, Om)
        return self.Vbb1 @ ((self.F0 - F) / self.sb1[:, None])

    def default_G(self):
        """The completion at :func:`default_scale`."""
        return self.G(default_scale(self.data), 0.0)


def p_gains(A, E, B, Vr, blocks, poles, alg, tol, *, weight=1.0, search=True):
    """Proportional feedback design from ``Vr`` (n x N) and the kernel ``alg.S`` of ``E``.

    Returns ``K`` (m x n).
    """
    S = alg.S
    L = real_lambda(blocks)
    U1, s1, Vb1, _, _ = svd_split(B, tol)
    EV = E @ Vr
    W = (Vb1 / s1) @ (U1.T @ (A @ Vr - EV @ L))
    X = np.hstack([Vr, S])
    N = Vr.shape[1]
    if S.shape[1] == 0:
        return np.linalg.solve(X.T, W.T).T

    AS = A @ S

    def gain(G):
        return np.linalg.solve(X.T, np.hstack([W, G]).T).T

    def objective(sigma, t, Om=None):
        G = alg.G(sigma, t, Om)
        K = gain(G)
        Y = np.hstack([EV, AS - B @ G])
        try:
            Yinv = np.linalg.inv(Y)
        except np.linalg.LinAlgError:
            return np.inf
        nA = _norm2(A - B @ K)
        Y22 = alg.A22 - alg.B2 @ G
        smin = sla.svdvals(Y22)[-1]
        if smin <= 0:
            return np.inf
        val = _safe_log(nA / smin) + weight * _safe_log(_norm2(K))
        if N:
            kap = kappas(Yinv[:N], blocks, poles, nA, _norm2(E))
            val += _safe_log(kap.max())
        return val

    if not search or alg.data[0].shape[1] == 0:
        return gain(alg.default_G())
    sigma, t, Om = _search_completions(
        objective, alg.data, lambda sigma, t, Om: np.linalg.norm(gain(alg.G(sigma, t, Om)))
    )
    if sigma is None:
        return gain(alg.default_G())
    return gain(alg.G(sigma, t, Om))
