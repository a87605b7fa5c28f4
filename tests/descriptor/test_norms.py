"""Tests of descriptor.norms and descriptor.reduction (issue 14).

References used: closed forms (derived in the comments), python-control 0.10 / slycot on the
same systems with E = I, exact proper reductions computed here by hand, dense frequency
sweeps (lower bounds), and the published test value of DescriptorSystems.jl
(``test/test_analysis.jl``, testset "gl2norm & gh2norm").
"""

import warnings

import control as ct
import numpy as np
import pytest

import descriptor as ds
from descriptor.exceptions import ArgumentError, InfiniteNormWarning
from descriptor.pencil.lyapunov import projected_lyapunov

RNG = np.random.default_rng(20261221)


def _hide(sys, rng, cond=10.0):
    """The same transfer matrix through random nonsingular left and right transformations."""
    n = sys.nstates

    def mat():
        U = np.linalg.qr(rng.standard_normal((n, n)))[0]
        V = np.linalg.qr(rng.standard_normal((n, n)))[0]
        return U @ np.diag(np.geomspace(1.0, cond, n)) @ V

    L, R = mat(), mat()
    return ds.dss(L @ sys.A @ R, L @ sys.B, sys.C @ R, sys.D, L @ sys.E @ R, dt=sys.dt)


def _index1_closed_form():
    """1 / ((s + 1)(s + 2)): x1' = -x1 + x2, x2' = -2 x2 + x3, 0 = -x3 + u, y = x1."""
    A = np.array([[-1.0, 1, 0], [0, -2, 1], [0, 0, -1]])
    return ds.dss(A, [[0], [0], [1]], [[1, 0, 0]], 0, np.diag([1.0, 1, 0]))


def _random_index1(n, m, p, rng, nalg=None, feedthrough=True):
    """Stable index-1 system in SVD coordinates and its exact reduction (by hand)."""
    nalg = n // 3 if nalg is None else nalg
    r = n - nalg
    A11 = _stable_ss(r, 1, 1, rng).A if r else np.zeros((0, 0))
    A = rng.standard_normal((n, n))
    A[:r, :r] = A11
    A[r:, r:] = rng.standard_normal((nalg, nalg)) + 3 * np.eye(nalg)
    # make the reduced matrix stable: shift the slow part after the elimination
    A12, A21, A22 = A[:r, r:], A[r:, :r], A[r:, r:]
    Ared = A11 - A12 @ np.linalg.solve(A22, A21)
    shift = max(np.linalg.eigvals(Ared).real.max(), 0) + 0.5
    A[:r, :r] -= shift * np.eye(r)
    B = rng.standard_normal((n, m))
    C = rng.standard_normal((p, n))
    D = rng.standard_normal((p, m)) if feedthrough else np.zeros((p, m))
    E = np.diag([1.0] * r + [0.0] * nalg)
    A11 = A[:r, :r]
    X = np.linalg.solve(A22, np.hstack([A21, B[r:]]))
    red = ct.ss(
        A11 - A12 @ X[:, :r],
        B[:r] - A12 @ X[:, r:],
        C[:, :r] - C[:, r:] @ X[:, :r],
        D - C[:, r:] @ X[:, r:],
    )
    return ds.dss(A, B, C, D, E), red


def _stable_ss(n, m, p, rng, dt=0):
    """A well-conditioned random stable state-space system (``control.rss`` can return
    state matrices of condition 1e10, whose norms no method gets to 1e-9)."""
    blocks = []
    k = 0
    while k < n:
        if k + 1 < n and rng.random() < 0.6:
            a, b = -rng.uniform(0.05, 2.0), rng.uniform(0.2, 10.0)
            blocks.append(np.array([[a, b], [-b, a]]))
            k += 2
        else:
            blocks.append(np.array([[-rng.uniform(0.1, 5.0)]]))
            k += 1
    import scipy.linalg as sla

    V = np.linalg.qr(rng.standard_normal((n, n)))[0] @ np.diag(np.geomspace(1, 3, n))
    A = V @ sla.block_diag(*blocks) @ np.linalg.inv(V)
    if dt:
        A = sla.expm(A * dt)
    return ct.ss(A, rng.standard_normal((n, m)), rng.standard_normal((p, n)),
                 rng.standard_normal((p, m)), dt)  # fmt: skip


def _sweep(sys, w):
    return np.array([np.linalg.svd(np.atleast_2d(sys(1j * x)), compute_uv=False)[0] for x in w])


# ------------------------------------------------------------------ closed forms


def test_closed_form_index1_hinf_and_h2():
    G = _index1_closed_form()
    g, w = ds.linfnorm(G)
    assert g == pytest.approx(0.5, rel=1e-14) and w == 0.0
    assert ds.h2norm(G) == pytest.approx(1 / np.sqrt(12), rel=1e-13)
    assert ds.system_norm(G, "inf") == pytest.approx(0.5, rel=1e-14)
    assert ds.norm(G, 2) == pytest.approx(1 / np.sqrt(12), rel=1e-13)
    Gh = _hide(G, np.random.default_rng(1))
    assert ds.linfnorm(Gh)[0] == pytest.approx(0.5, rel=1e-12)
    assert ds.h2norm(Gh) == pytest.approx(1 / np.sqrt(12), rel=1e-11)


def test_descriptorsystems_jl_gh2norm_value():
    # DescriptorSystems.jl test/test_analysis.jl: gh2norm(dss(a, b, c, d)) = 14.19727086450068
    # and the same after the left transformation e (Julia's dss(A, E, B, C, D) order)
    a = np.array([[-1.0, 2], [-3, -2]])
    b = np.array([[2.0, 3, 4], [1, 2, 3]])
    c = np.array([[1.0, 4], [2, 2], [1, 3]])
    d = np.zeros((3, 3))
    ref = 1.419727086450068e01
    assert ds.h2norm(ds.dss(a, b, c, d, np.eye(2))) == pytest.approx(ref, rel=1e-14)
    e = np.random.default_rng(7).random((2, 2)) + np.eye(2)
    assert ds.h2norm(ds.dss(e @ a, e @ b, c, d, e)) == pytest.approx(ref, rel=1e-12)


def test_static_and_empty_systems():
    G = ds.dss(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)), [[3.0, 4.0]], np.zeros((0, 0)))
    assert ds.linfnorm(G) == (5.0, 0.0)
    with pytest.warns(InfiniteNormWarning, match="G\\(inf\\)"):
        assert ds.h2norm(G) == np.inf


# ------------------------------------------------------------------ against python-control


@pytest.mark.parametrize("seed", range(6))
def test_state_space_against_python_control(seed):
    P = _stable_ss(10, 2, 3, np.random.default_rng(seed))
    G = ds.dss(P)
    g, w = ds.linfnorm(G)
    gref, wref = ct.linfnorm(P, 1e-13)
    assert g == pytest.approx(gref, rel=1e-9)
    # certified: the value is sigma_max at the returned frequency
    assert g == pytest.approx(np.linalg.svd(P(1j * w), compute_uv=False)[0], rel=1e-11)
    with pytest.warns(InfiniteNormWarning, match="G\\(inf\\)"):
        assert ds.system_norm(G, 2) == np.inf  # D != 0
    P0 = ct.ss(P.A, P.B, P.C, 0 * P.D)
    assert ds.system_norm(ds.dss(P0), 2) == pytest.approx(ct.system_norm(P0, 2), rel=1e-10)
    h = ct.hsvd(P).real
    assert np.allclose(ds.hsvd(G), h, rtol=0, atol=1e-8 * h[0])
    assert np.allclose(ds.gram(G, "c"), ct.gram(P, "c"), atol=1e-10 * np.abs(ct.gram(P, "c")).max())
    assert np.allclose(ds.gram(G, "o"), ct.gram(P, "o"), atol=1e-10 * np.abs(ct.gram(P, "o")).max())
    for method in ("truncate", "matchdc"):
        Pr = ct.balanced_reduction(P, 4, method=method)
        Gr = ds.balanced_reduction(G, 4, method=method)
        assert Gr.nstates == 4
        pts = 1j * np.logspace(-2, 2, 9)
        err = max(np.abs(Pr(s) - Gr(s)).max() for s in pts)
        assert err <= 1e-8 * max(np.abs(Pr(s)).max() for s in pts)


def test_discrete_state_space_against_python_control():
    P = _stable_ss(8, 2, 2, np.random.default_rng(3), dt=0.1)
    G = ds.dss(P)
    g, w = ds.linfnorm(G)
    gref, wref = ct.linfnorm(P, 1e-13)
    assert g == pytest.approx(gref, rel=1e-9)
    z = np.exp(1j * w * 0.1)
    assert g == pytest.approx(np.linalg.svd(P(z), compute_uv=False)[0], rel=1e-12)
    assert ds.h2norm(G) == pytest.approx(ct.system_norm(P, 2), rel=1e-10)
    w = np.linspace(0, np.pi / 0.1, 2001)
    sweep = max(np.linalg.svd(P(np.exp(1j * x * 0.1)), compute_uv=False)[0] for x in w)
    assert sweep <= g * (1 + 1e-10)


def test_discrete_anticausal_closed_form():
    # G(z) = z + 1 / (z - 1/2): impulse response g_{-1} = 1, g_k = 2^{1-k} (k >= 1):
    # ||G||_2^2 = 1 + 4/3; on |z| = 1 the peak is 3 at z = 1 (theta = 0)
    Gz = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]], dt=True)
    G = Gz + ds.dss([[0.5]], [[1]], [[1]], 0, [[1]], dt=True)
    assert ds.h2norm(G) == pytest.approx(np.sqrt(1 + 4 / 3), rel=1e-13)
    g, w = ds.linfnorm(G)
    assert g == pytest.approx(3.0, rel=1e-12) and w == pytest.approx(0.0, abs=1e-6)


# ------------------------------------------------------------------ index 1 vs exact reduction


@pytest.mark.parametrize("seed", range(4))
def test_index1_against_exact_reduction(seed):
    rng = np.random.default_rng(100 + seed)
    G, P = _random_index1(15, 2, 2, rng)
    G = _hide(G, rng)
    g, w = ds.linfnorm(G)
    gref, _ = ct.linfnorm(P, 1e-13)
    assert g == pytest.approx(gref, rel=1e-9)
    wsw = np.concatenate([[0.0], np.logspace(-3, 3, 400)])
    assert _sweep(G, wsw).max() <= g * (1 + 1e-10)
    # strictly proper version: finite H2 equal to python-control's
    G2, P2 = _random_index1(12, 2, 3, rng, feedthrough=False)
    D0 = P2.D
    G2 = ds.dss(G2.A, G2.B, G2.C, G2.D - D0, G2.E)  # cancel G(inf) to rounding
    P2 = ct.ss(P2.A, P2.B, P2.C, 0 * D0)
    assert ds.h2norm(_hide(G2, rng)) == pytest.approx(ct.system_norm(P2, 2), rel=1e-9)


# ------------------------------------------------------------------ infinite cases


def test_infinite_improper():
    Gs = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])  # G = s
    with pytest.warns(InfiniteNormWarning, match="degree 1"):
        assert ds.linfnorm(Gs) == (np.inf, np.inf)
    with pytest.warns(InfiniteNormWarning, match="improper"):
        assert ds.h2norm(Gs) == np.inf
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert ds.system_norm(Gs, "inf", print_warning=False) == np.inf


def test_infinite_pole_on_axis_and_unstable():
    G = ds.dss([[0.0, 1], [-4, 0]], [[0], [1]], [[1, 0]], 0, np.eye(2))
    with pytest.warns(InfiniteNormWarning, match="frequency 2"):
        g, w = ds.linfnorm(G)
    assert g == np.inf and w == pytest.approx(2.0)
    with pytest.warns(InfiniteNormWarning, match="unstable"):
        assert ds.h2norm(G) == np.inf
    # unstable without axis poles: L-infinity finite (python-control semantics)
    U = ds.dss([[1.0]], [[1.0]], [[1.0]], 0, [[1.0]])
    assert ds.linfnorm(U)[0] == pytest.approx(1.0, rel=1e-13)
    with pytest.warns(InfiniteNormWarning, match="unstable"):
        assert ds.h2norm(U) == np.inf


def test_uncontrollable_axis_pole_does_not_count():
    G = ds.dss(np.diag([-1.0, 0.0, -2.0]), [[1], [0], [1]], [[1, 1, 1]], 0, np.diag([1.0, 1, 0]))
    with warnings.catch_warnings():
        warnings.simplefilter("error", InfiniteNormWarning)
        g, _ = ds.linfnorm(G)
        assert ds.h2norm(ds.dss(G.A, G.B, G.C, [[-0.5]], G.E)) == pytest.approx(np.sqrt(0.5))
    # G = 1/(s+1) + 1/2 (0 = -2 x3 + u); the mode at 0 is not excited
    assert g == pytest.approx(1.5, rel=1e-13)


def test_h2_feedthrough_decision():
    G = _index1_closed_form()
    Gd = ds.dss(G.A, G.B, G.C, [[1e-3]], G.E)
    with pytest.warns(InfiniteNormWarning, match="G\\(inf\\)"):
        assert ds.h2norm(Gd) == np.inf
    # a G(inf) that cancels to rounding counts as zero: D = -C2 A22^{-1} B2 exactly
    A = np.array([[-1.0, 0.3], [0.7, 0.3]])
    H = ds.dss(A, [[1.0], [0.1]], [[1.0, 0.1]], [[0.1 * 0.1 / 0.3]], np.diag([1.0, 0.0]))
    with warnings.catch_warnings():
        warnings.simplefilter("error", InfiniteNormWarning)
        assert np.isfinite(ds.h2norm(H))


# ------------------------------------------------------------------ scalings


def test_state_time_io_scaling():
    rng = np.random.default_rng(5)
    G, _ = _random_index1(12, 2, 2, rng)
    g0, w0 = ds.linfnorm(G)
    h0 = ds.h2norm(ds.dss(G.A, G.B, G.C, 0 * G.D, G.E)) if False else None
    n = G.nstates
    for k in (-4, 0, 4):
        T = np.diag(np.logspace(-abs(k), abs(k), n)) if k else np.eye(n)
        S = np.diag(np.logspace(abs(k), -abs(k), n)) if k else np.eye(n)
        Gs = ds.dss(S @ G.A @ T, S @ G.B, G.C @ T, G.D, S @ G.E @ T)
        g, w = ds.linfnorm(Gs)
        assert g == pytest.approx(g0, rel=1e-9) and w == pytest.approx(w0, rel=1e-6, abs=1e-9)
    for a in (1e-4, 1e4):  # G_a(s) = G(s / a): same value, frequency a w0
        Ga = ds.dss(a * G.A, a * G.B, G.C, G.D, G.E)
        g, w = ds.linfnorm(Ga)
        assert g == pytest.approx(g0, rel=1e-9) and w == pytest.approx(a * w0, rel=1e-6)
    for b in (1e-6, 1e6):  # I/O scaling scales the value only
        g, w = ds.linfnorm(ds.dss(G.A, G.B * b, G.C, G.D * b, G.E))
        assert g == pytest.approx(b * g0, rel=1e-9) and w == pytest.approx(w0, rel=1e-6)
    del h0


def test_h2_state_scaling():
    G = _index1_closed_form()
    for k in (1e-4, 1.0, 1e4):
        T = np.diag([k, 1.0, 1 / k])
        Gs = ds.dss(G.A @ T, G.B, G.C @ T, G.D, G.E @ T)
        assert ds.h2norm(Gs) == pytest.approx(1 / np.sqrt(12), rel=1e-12)
        assert ds.linfnorm(Gs)[0] == pytest.approx(0.5, rel=1e-12)


# ------------------------------------------------------------------ Gramians, HSV, lyap


def test_improper_hsv_counts_and_gramian_equations():
    Gs = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])
    hs = ds.hsvd(Gs, part="improper")
    assert np.count_nonzero(hs > 1e-12) == 2
    # index-1 closed form: no polynomial part, M0 = 0: all improper HSVs zero
    assert np.allclose(ds.hsvd(_index1_closed_form(), part="improper"), 0)
    # proper Gramians of a hidden system satisfy the projected equations
    rng = np.random.default_rng(3)
    G = _hide(_index1_closed_form(), rng)
    A, B, C, E = G.A, G.B, G.C, G.E
    P = ds.gram(G, "c")
    Q = ds.gram(G, "o")
    Pc = projected_lyapunov(A, E, B @ B.T)
    Po = projected_lyapunov(A, E, C.T @ C, trans=True)
    assert np.allclose(P, Pc, atol=1e-10 * np.abs(P).max())
    assert np.allclose(Q, Po, atol=1e-10 * np.abs(Q).max())
    hsv = np.sqrt(np.sort(np.linalg.eigvals(P @ E.T @ Q @ E).real)[::-1][:2])
    assert np.allclose(ds.hsvd(G), hsv, rtol=1e-8)


def test_lyap_forms():
    rng = np.random.default_rng(2)
    A = rng.standard_normal((5, 5)) - 5 * np.eye(5)
    Q = np.eye(5)
    X = ds.lyap(A, Q)
    assert np.allclose(X, ct.lyap(A, Q), atol=1e-12)
    E = np.eye(5) + 0.1 * rng.standard_normal((5, 5))
    X = ds.lyap(A, Q, E=E)
    assert np.linalg.norm(A @ X @ E.T + E @ X @ A.T + Q) < 1e-12
    Es = np.diag([1.0, 1, 1, 0, 0])
    X = ds.lyap(A, Q, E=Es)
    # projected: the residual lies in the infinite deflating part only
    assert np.allclose(X, projected_lyapunov(A, Es, Q))


# Singular Lyapunov operators.  For diagonal A (and E) the operator X -> A X E^T + E X A^T
# acts entrywise: X_ij (a_i e_j + e_i a_j) = -Q_ij, singular exactly when
# lambda_i + lambda_j = 0 (discrete: lambda_i lambda_j = 1); the closed forms below are
# X_ij = -Q_ij / (a_i e_j + e_i a_j).


@pytest.mark.parametrize("a", [1e-8, 1.0, 1e8])
def test_lyap_singular_operator_raises(a):
    from descriptor.exceptions import IllPosedError
    from descriptor.pencil.lyapunov import generalized_lyapunov

    cases = [
        dict(A=np.diag([0.0, -1.0])),  # 0 + 0 = 0 (the new-user trial: X_00 = -1e292)
        dict(A=np.array([[0.0, 1.0], [-1.0, 0.0]])),  # +-i: i + conj(i) = 0
        dict(A=np.diag([1.0, -2.0]), E=np.diag([1.0, 2.0])),  # eigenvalues 1, -1
        dict(A=np.diag([1.0, -1.0, 1.0]), E=np.diag([1.0, 1.0, 0.0])),  # projected
        dict(A=np.diag([-1e-15, -1.0])),  # 2e-15 / ||A||: below 100 n eps
    ]
    for case in cases:
        A = a * case["A"]
        E = case.get("E")
        with pytest.raises(IllPosedError, match="singular"):
            ds.lyap(A, np.eye(A.shape[0]), E=E)
    # discrete time: 2 * 0.5 = 1 and (-1)(-1) = 1; A and E scaled together
    for A in (np.diag([2.0, 0.5]), np.diag([-1.0, 0.3])):
        with pytest.raises(IllPosedError, match="conj"):
            generalized_lyapunov(a * A, np.eye(2), a * np.eye(2), discrete=True)
    # Sylvester form A X + X Q + C = 0: 1 + (-1) = 0
    with pytest.raises(IllPosedError, match="Sylvester"):
        ds.lyap(a * np.diag([1.0, 2.0]), a * np.diag([-1.0, 3.0]), np.ones((2, 2)))


@pytest.mark.parametrize("a", [1e-8, 1.0, 1e8])
def test_lyap_ill_conditioned_but_regular_is_solved(a):
    from descriptor.pencil.lyapunov import generalized_lyapunov

    # lambda = -1e-10, -1: the operator's smallest eigenvalue 2e-10 (relative 1.4e-10) is
    # far above 100 n eps; closed form X = diag(1 / 2e-10, 1 / 2) / a
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        X = ds.lyap(a * np.diag([-1e-10, -1.0]), np.eye(2))
    assert np.allclose(X * a, np.diag([0.5e10, 0.5]), rtol=1e-12, atol=0)
    # discrete: X_ij = Q_ij / (1 - l_i l_j) / a^2 with l = 0.9, 0.5 (A X A^T - X + Q = 0
    # for a = 1)
    X = generalized_lyapunov(a * np.diag([0.9, 0.5]), np.eye(2), a * np.eye(2), discrete=True)
    assert np.allclose(X * a**2, np.diag([1 / (1 - 0.81), 1 / (1 - 0.25)]), rtol=1e-12)
    X = ds.lyap(a * np.diag([1.0, 2.0]), a * np.diag([-1.5, 3.0]), a * np.ones((2, 2)))
    assert np.allclose(X, -1 / np.add.outer([1.0, 2.0], [-1.5, 3.0]), rtol=1e-12)


def test_lyap_residual_check_is_a_second_guard(monkeypatch):
    # with the eigenvalue test disabled, the residual of SG03AD's answer on the singular
    # equation (||R|| = 1 against ||Q||_F = sqrt(2)) still rejects it
    import descriptor.pencil.lyapunov as lyapunov
    from descriptor.exceptions import IllPosedError

    monkeypatch.setattr(lyapunov, "lyapunov_gap", lambda *args, **kwargs: 2.0)
    with pytest.raises(IllPosedError, match="residual"):
        ds.lyap(np.diag([0.0, -1.0]), np.eye(2))


# ------------------------------------------------------------------ balanced reduction


def _order50_with_polynomial_part(rng):
    P = ds.dss(_stable_ss(46, 2, 2, rng))
    # polynomial part: 2 s-terms (a Jordan block of size 2 per input) and a constant
    N = np.zeros((4, 4))
    N[0, 1] = N[2, 3] = 1.0
    Bi = np.array([[0, 0], [-1, 0], [0, 0], [0, -1.0]])
    Ci = np.array([[1.0, 0, 0.5, 0], [0, 0.3, 1, 0]])
    Pi = ds.dss(np.eye(4), Bi, Ci, 0, N)
    return _hide(P + Pi, rng, cond=5.0)


def test_balanced_truncation_error_bounds():
    rng = np.random.default_rng(11)
    G = _order50_with_polynomial_part(rng)
    hs = ds.hsvd(G)
    w = np.concatenate([[0.0], np.logspace(-2, 2, 120)])
    for r in (4, 12):
        Gr = ds.balanced_reduction(G, r)
        Err = G - Gr
        sweep = _sweep(Err, w).max()
        e, _ = ds.linfnorm(Err)
        assert sweep <= e * (1 + 1e-9)
        assert hs[r] * (1 - 1e-8) <= e <= 2 * hs[r:].sum() * (1 + 1e-8)
        # the polynomial part is kept exactly: G - Gr is proper
        assert ds.is_proper(Err)
    Gm = ds.balanced_reduction(G, 8, method="matchdc")
    assert np.allclose(Gm(0), G(0), atol=1e-8 * np.abs(G(0)).max())


def test_balanced_reduction_keeps_unstable_part():
    A = np.diag([-1.0, -10.0, -100.0, 2.0, 1.0])
    E = np.diag([1.0, 1, 1, 1, 0])
    G = ds.dss(A, np.ones((5, 1)), np.ones((1, 5)), 0, E)
    Gr = ds.balanced_reduction(G, 2)
    assert np.any(np.isclose(Gr.poles(), 2.0))
    with pytest.raises(ArgumentError, match="unstable"):
        ds.balanced_reduction(G, 0)
    with pytest.raises(ArgumentError):
        ds.hsvd(ds.dss([[0.0]], [[1.0]], [[1.0]], 0, [[1.0]]))
    assert np.isinf(ds.hsvd(G)[0])


def test_bad_arguments():
    G = _index1_closed_form()
    with pytest.raises(ArgumentError):
        ds.system_norm(G, 3)
    with pytest.raises(ArgumentError):
        ds.linfnorm(G, tol=0)
    with pytest.raises(ArgumentError):
        ds.balanced_reduction(G, 1.5)
    with pytest.raises(ArgumentError):
        ds.balanced_reduction(G, 5)
    with pytest.raises(ArgumentError):
        ds.gram(G, "x")
    with pytest.raises(ArgumentError):
        ds.hsvd(G, part="both")


def test_discrete_unit_circle_poles():
    # 1 / (z - 1/2) plus a mode at z = -1 that the input does not reach: finite norms
    G = ds.dss(np.diag([0.5, -1.0]), [[1], [0]], [[1, 1]], 0, np.eye(2), dt=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error", InfiniteNormWarning)
        g, w = ds.linfnorm(G)
        assert g == pytest.approx(2.0, rel=1e-13) and w == pytest.approx(0.0, abs=1e-9)
        assert ds.h2norm(G) == pytest.approx(np.sqrt(4 / 3), rel=1e-13)
    # reached and seen: infinite, at the frequency pi / dt
    H = ds.dss(np.diag([0.5, -1.0]), [[1], [1]], [[1, 1]], 0, np.eye(2), dt=0.5)
    with pytest.warns(InfiniteNormWarning, match="unit circle"):
        g, w = ds.linfnorm(H)
    assert g == np.inf and w == pytest.approx(np.pi / 0.5)


# ------------------------------------------------------------------ discrete time, E != I
# Reference values below do not use the Cayley transform of descriptor.norms: closed forms,
# the E = I equivalent system (python-control / slycot ab13dd), and a dense unit-circle grid
# of C (zE - A)^{-1} B + D by dense solves, refined by a bounded scalar maximization.


def _circle_peak(sys, npts=4001):
    """``(peak, theta)`` of ``sigma_max(G(e^{j theta}))`` by solves on a grid of
    ``[0, pi]`` and a bounded Brent refinement around the best grid point."""
    from scipy.optimize import minimize_scalar

    A, B, C, D, E = (np.asarray(M, dtype=float) for M in (sys.A, sys.B, sys.C, sys.D, sys.E))

    def sigma(theta):
        z = np.exp(1j * theta)
        G = C @ np.linalg.solve(z * E - A, B.astype(complex)) + D
        return np.linalg.svd(G, compute_uv=False)[0]

    grid = np.linspace(0.0, np.pi, npts)
    vals = np.array([sigma(t) for t in grid])
    k = int(np.argmax(vals))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, npts - 1)]
    res = minimize_scalar(
        lambda t: -sigma(t), bounds=(lo, hi), method="bounded", options={"xatol": 1e-12}
    )
    if -res.fun > vals[k]:
        return -res.fun, res.x
    return vals[k], grid[k]


def _singular_e_first_order():
    # E = diag(1, 0): 0 = 0.3 x1 + x2, so z x1 = 0.5 x1 + x2 + u = 0.2 x1 + u:
    # G(z) = 1 / (z - 0.2), peak 1 / 0.8 = 1.25 at z = 1 (theta = 0)
    return ds.dss(
        [[0.5, 1.0], [0.3, 1.0]], [[1.0], [0.0]], [[1.0, 0.0]], 0, np.diag([1.0, 0.0]), dt=1
    )


def test_discrete_singular_e_closed_form():
    G = _singular_e_first_order()
    g, w = ds.linfnorm(G)
    assert g == pytest.approx(1.25, rel=1e-12) and w == pytest.approx(0.0, abs=1e-6)
    assert ds.system_norm(G, np.inf) == pytest.approx(1.25, rel=1e-12)
    assert g == pytest.approx(_circle_peak(G)[0], rel=1e-10)
    # the same transfer function behind random transformations of condition 100
    H = _hide(G, np.random.default_rng(7), cond=100.0)
    assert ds.linfnorm(H)[0] == pytest.approx(1.25, rel=1e-10)


def test_discrete_nonsingular_e_equals_state_space_equivalent():
    E = np.array([[2.0, 1], [0, 1]])
    A = np.array([[0.5, 0.2], [0.1, 0.3]])
    B = np.array([[1.0], [0.5]])
    C = np.array([[1.0, 0]])
    G = ds.dss(A, B, C, 0, E, dt=1)
    P = ct.ss(np.linalg.solve(E, A), np.linalg.solve(E, B), C, 0, dt=1)
    gref, wref = ct.linfnorm(P, 1e-13)
    g, w = ds.linfnorm(G)
    assert g == pytest.approx(gref, rel=1e-9)
    assert g == pytest.approx(_circle_peak(G)[0], rel=1e-10)
    assert g == pytest.approx(ds.linfnorm(ds.dss(P))[0], rel=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_discrete_random_descriptor_against_grid(seed):
    rng = np.random.default_rng(300 + seed)
    P = _stable_ss(6, 2, 2, rng, dt=0.2)
    G = _hide(ds.dss(P), rng, cond=30.0)  # E = L R, nonsingular and far from I
    gref, _ = ct.linfnorm(P, 1e-13)
    g, w = ds.linfnorm(G)
    assert g == pytest.approx(gref, rel=1e-9)
    grid, _ = _circle_peak(G)
    assert grid <= g * (1 + 1e-10) and g == pytest.approx(grid, rel=1e-7)
    z = np.exp(1j * w * 0.2)
    assert g == pytest.approx(np.linalg.svd(P(z), compute_uv=False)[0], rel=1e-10)


def test_discrete_noncausal_singular_e():
    # G(z) = z + z^2 / 4 + 1 / (z - 0.2): a nilpotent block of index 3 (the anti-causal
    # part z + z^2 / 4) and the singular-E first-order system, hidden by transformations
    N = np.diag([1.0, 1.0], 1)  # (zN - I)^{-1} = -(I + zN + z^2 N^2)
    Gp = ds.dss(np.eye(3), [[0], [0], [-1]], [[0.25, 1, 0]], 0, N, dt=1)
    G = _hide(Gp + _singular_e_first_order(), np.random.default_rng(11), cond=10.0)
    z = np.exp(0.4j)
    assert complex(G(z)) == pytest.approx(z + z**2 / 4 + 1 / (z - 0.2), rel=1e-10)
    g, w = ds.linfnorm(G)
    ref, theta = _circle_peak(G)
    # at z = 1: 1 + 1/4 + 1.25 = 2.5, the maximum of the three moduli (triangle inequality)
    assert ref == pytest.approx(2.5, rel=1e-12)
    assert g == pytest.approx(2.5, rel=1e-10) and w == pytest.approx(0.0, abs=1e-5)


@pytest.mark.parametrize("Ts", [0.05, 1.0, 20.0])
def test_tustin_preserves_linf_norm(Ts):
    # Tustin maps the imaginary axis onto the unit circle: the L-infinity norm is invariant,
    # and the peak frequencies correspond by w_c = (2 / Ts) tan(theta / 2)
    rlc = ds.load_example("rlc")
    gc, wc = ds.linfnorm(rlc)
    Gd = ds.sample_system(rlc, Ts, "tustin")
    gd, wd = ds.linfnorm(Gd)
    assert gd == pytest.approx(gc, rel=1e-9)
    assert (2 / Ts) * np.tan(wd * Ts / 2) == pytest.approx(wc, rel=1e-4)
    # an index-1 random system with feedthrough
    G, P = _random_index1(9, 2, 2, np.random.default_rng(int(Ts * 100)))
    gref, _ = ct.linfnorm(P, 1e-13)
    assert ds.linfnorm(ds.sample_system(G, Ts, "tustin"))[0] == pytest.approx(gref, rel=1e-9)


def test_discrete_linf_invariant_under_pencil_scaling():
    # (aA, aE, aB, C, D) has the same transfer matrix: same value and the same check verdict
    G = _hide(ds.dss(_stable_ss(5, 1, 2, np.random.default_rng(5), dt=1)), np.random.default_rng(6))
    g0 = ds.linfnorm(G)[0]
    for a in (1e-8, 1e8):
        Ga = ds.dss(a * G.A, a * G.B, G.C, G.D, a * G.E, dt=1)
        assert ds.linfnorm(Ga)[0] == pytest.approx(g0, rel=1e-9)


def test_discrete_transform_check_catches_a_wrong_transform(monkeypatch):
    # the output matrix C E (A + E)^{-1} (the defect of the first version) in place of
    # 2 C (A + E)^{-1} E must be detected by the check against G on the unit circle
    import scipy.linalg as sla

    import descriptor.norms as norms
    from descriptor.exceptions import IllPosedError

    right = norms._cayley

    def wrong(A, B, C, D, E, lu):
        Ac, Bc, _, Dc = right(A, B, C, D, E, lu)
        return Ac, Bc, 2.0 * sla.lu_solve(lu, E.T @ C.T, trans=1).T, Dc

    monkeypatch.setattr(norms, "_cayley", wrong)
    with pytest.raises(IllPosedError, match="Cayley transform"):
        ds.linfnorm(_singular_e_first_order())
    with pytest.raises(IllPosedError, match="Cayley transform"):
        ds.linfnorm(ds.sample_system(ds.load_example("rlc"), 1.0, "tustin"))
