"""Kernels of descriptor.pencil.realization and descriptor.pencil.decouple.

References: the SLICOT documentation example of TG01HD (controllability staircase, NCONT = 3,
NIUCON = 1, staircase row dimensions (2, 1)); constructed pencils of known structure
(controllable / uncontrollable blocks hidden by random orthogonal transformations); the
generalized Sylvester equation checked by its residual; for the SLICOT TB01PD path, E = g I
systems of known controllable order (constructed), compared with the staircases.
"""

import numpy as np
import pytest

from descriptor.exceptions import SlycotError
from descriptor.pencil._slicot import tb01pd
from descriptor.pencil.decouple import block_diagonalize, ordered_finite_schur
from descriptor.pencil.realization import (
    RankDecision,
    controllable_part,
    irreducible_reduction,
    observable_part,
    remove_nondynamic_modes,
    state_space_reduction,
    transfer_values,
)
from descriptor.tolerance import rank_tolerance

# SLICOT TG01HD documentation example (doc/TG01HD.html, SLICOT-Reference), JOBCON = 'C'
TG01HD_A = np.array(
    [
        [2, 0, 2, 0, -1, 3, 1],
        [0, 1, 0, 0, 1, 0, 0],
        [0, 0, 0, 1, 0, 0, 1],
        [0, 0, 2, 0, -1, 3, 1],
        [0, 0, 0, 1, 0, 0, 1],
        [0, 1, 0, 0, 1, 0, 0],
        [0, 0, 0, 1, 0, 0, 1],
    ],
    float,
)
TG01HD_E = np.array(
    [
        [0, 0, 1, 0, 0, 0, 0],
        [0, 0, 0, 0, 0, 1, 0],
        [0, 0, 0, 0, 0, 0, 1],
        [0, 0, 0, 0, 0, 0, 1],
        [0, 0, 0, 1, 0, 0, 0],
        [0, 0, 1, 0, -1, 0, 0],
        [1, 3, 0, 2, 0, 0, 0],
    ],
    float,
)
TG01HD_B = np.array(
    [[2, 1, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0], [1, 2, 3]], float
)
TG01HD_C = np.array([[1, 0, 0, 1, 0, 0, 1], [0, -1, 1, 0, -1, 1, 0]], float)


def _g(A, E, B, C, D, pts):
    return transfer_values(A, E, B, C, D, pts)[0]


PTS = np.array([0.3 + 1.1j, -0.7 + 0.4j, 1.9j])


def test_tg01hd_example_controllable_part():
    A, E, B, C = TG01HD_A, TG01HD_E, TG01HD_B, TG01HD_C
    tol = rank_tolerance(A, E, B)
    A1, E1, B1, C1, dec1 = controllable_part(A, E, B, C, tol)
    A2, E2, B2, C2, dec2 = controllable_part(A1, E1, B1, C1, tol, infinite=True)
    assert A2.shape == (3, 3)  # NCONT = 3
    assert A1.shape[0] - A2.shape[0] == 1  # NIUCON = 1
    assert [d.rank for d in dec2 if d.rank] == [2, 1]  # RTAU = (2, 1)
    D = np.zeros((2, 3))
    np.testing.assert_allclose(_g(A2, E2, B2, C2, D, PTS), _g(A, E, B, C, D, PTS), atol=1e-12)


def _hidden_controllable(rng, nc, nu, m, p):
    """(A, E, B, C) with a controllable part of order nc and an uncontrollable one of
    order nu (B = 0 there, no coupling into it), hidden by orthogonal Q, Z."""
    n = nc + nu
    A = rng.standard_normal((n, n))
    E = np.eye(n) + 0.3 * np.triu(rng.standard_normal((n, n)), 1)
    A[nc:, :nc] = 0.0
    E[nc:, :nc] = 0.0
    B = np.vstack([rng.standard_normal((nc, m)), np.zeros((nu, m))])
    C = rng.standard_normal((p, n))
    Q = np.linalg.qr(rng.standard_normal((n, n)))[0]
    Z = np.linalg.qr(rng.standard_normal((n, n)))[0]
    return Q @ A @ Z, Q @ E @ Z, Q @ B, C @ Z


@pytest.mark.parametrize("seed", range(5))
def test_hidden_uncontrollable_part_is_found(seed):
    rng = np.random.default_rng(seed)
    A, E, B, C = _hidden_controllable(rng, 5, 3, 2, 2)
    tol = rank_tolerance(A, E, B)
    A1, E1, B1, C1, dec = controllable_part(A, E, B, C, tol)
    assert A1.shape == (5, 5)
    assert all(isinstance(d, RankDecision) for d in dec)
    assert dec[-1].rank == 0 and dec[-1].largest_dropped < 1e-12
    D = np.zeros((2, 2))
    np.testing.assert_allclose(_g(A1, E1, B1, C1, D, PTS), _g(A, E, B, C, D, PTS), atol=1e-10)


@pytest.mark.parametrize("seed", range(3))
def test_observable_part_is_the_dual(seed):
    rng = np.random.default_rng(10 + seed)
    A, E, B, C = _hidden_controllable(rng, 4, 2, 2, 3)
    tol = rank_tolerance(A, E, B, C)
    # the dual system (A', E', C', B') has the hidden uncontrollable part unobservable
    Ac, Ec, Bc, Cc, _ = controllable_part(A, E, B, C, tol)
    A1, E1, B1, C1, _ = observable_part(A.T, E.T, C.T, B.T, tol)
    assert A1.shape == (4, 4)
    np.testing.assert_allclose(A1, Ac.T)
    np.testing.assert_allclose(B1, Cc.T)


def test_irreducible_reduction_removes_an_unobservable_infinite_chain():
    # G(s) = 1/(s+1) plus an infinite chain of length 2 that the output does not see
    A = np.diag([-1.0, 1.0, 1.0])
    E = np.zeros((3, 3))
    E[0, 0] = 1.0
    E[1, 2] = 1.0
    B = np.array([[1.0], [0.0], [1.0]])
    C = np.array([[1.0, 0.0, 0.0]])
    (A1, E1, B1, C1), removed, _ = irreducible_reduction(A, E, B, C, 1e-12)
    assert A1.shape == (1, 1)
    assert dict(removed)["infinite observability"] == 2
    np.testing.assert_allclose(E1[0, 0] / A1[0, 0], -1.0)


def test_remove_nondynamic_modes_residualizes_into_D():
    # x1' = -x1 + x2, 0 = -x2 + u, y = x1 + 2 x2: G = 1/(s+1) + 2
    A = np.array([[-1.0, 1.0], [0.0, -1.0]])
    E = np.diag([1.0, 0.0])
    B = np.array([[0.0], [1.0]])
    C = np.array([[1.0, 2.0]])
    D = np.zeros((1, 1))
    (A1, E1, B1, C1, D1), dec, cond = remove_nondynamic_modes(A, E, B, C, D, 1e-12)
    assert A1.shape == (1, 1) and cond >= 1.0
    np.testing.assert_allclose(D1, [[2.0]])
    np.testing.assert_allclose(_g(A1, E1, B1, C1, D1, PTS), _g(A, E, B, C, D, PTS), atol=1e-14)
    assert [d.rank for d in dec] == [1, 1]


def test_rank_decision_margins():
    d = RankDecision("s", 0, 1e-12, 1, 2, 5e-10, 1e-16)
    assert d.fragile_kept and not d.fragile_dropped and d.gap == pytest.approx(5e6)
    d = RankDecision("s", 0, 1e-12, 1, 2, 1.0, 6e-13)  # within DROP_MARGIN = 2
    assert d.fragile_dropped and not d.fragile_kept
    assert not RankDecision("s", 0, 1e-12, 1, 2, 1.0, 4e-13).fragile_dropped
    assert "dropped sigma" in d.describe()
    assert not RankDecision("s", 0, 1e-12, 1, 2, 1.0, 1e-16).fragile


@pytest.mark.parametrize("seed", range(3))
def test_block_diagonalize_residual(seed):
    rng = np.random.default_rng(seed)
    n1, n2 = 4, 3
    A11 = rng.standard_normal((n1, n1)) - 3 * np.eye(n1)
    A22 = rng.standard_normal((n2, n2)) + 3 * np.eye(n2)
    E11, E22 = np.eye(n1), np.eye(n2)
    E22[0, 0] = 0.0  # an infinite eigenvalue in the second block
    A12, E12 = rng.standard_normal((n1, n2)), rng.standard_normal((n1, n2))
    L, R, dif, res = block_diagonalize(A11, E11, A22, E22, A12, E12)
    np.testing.assert_allclose(A11 @ R - L @ A22, -A12, atol=1e-12)
    np.testing.assert_allclose(E11 @ R - L @ E22, -E12, atol=1e-12)
    assert dif > 0 and res < 1e-14


def test_ordered_finite_schur_selects():
    A = np.diag([1.0, -2.0, 3.0, -4.0])
    AA, EE, Q, Z, k = ordered_finite_schur(A, np.eye(4), lambda lam: lam.real < 0)
    assert k == 2
    np.testing.assert_allclose(np.sort(np.diag(AA)[:2] / np.diag(EE)[:2]), [-4.0, -2.0])
    np.testing.assert_allclose(Q @ AA @ Z.T, A, atol=1e-14)


def _staircase_case(rng, k, nu, m, singular_E):
    """Order ``k`` controllable part (block lower bidiagonal A with pivots 3 I, far from
    uncontrollable) plus ``nu`` unreachable modes, hidden by Q (A, E) Z; E = I when
    ``singular_E`` is False (Z = Q'), else E = Q Z (not the identity, not triangular)."""
    nb = k // m
    A = np.zeros((k + nu, k + nu))
    A[:k, :k] = 3.0 * np.kron(np.eye(nb, k=-1), np.eye(m))
    A[:k, :k] += np.kron(np.eye(nb), 0.05 * np.ones((m, m)))
    A[k:, k:] = rng.standard_normal((nu, nu)) - 2 * np.eye(nu)
    A[:k, k:] = 0.3 * rng.standard_normal((k, nu))
    A[k:, :k] = 0.0
    B = np.zeros((k + nu, m))
    B[:m] = np.eye(m)
    C = rng.standard_normal((2, k + nu))
    n = k + nu
    E = np.eye(n)
    Q, Z = orthogonal_pair(rng, n)
    if not singular_E:
        Z = Q.T  # E = I kept (the Householder kernel); otherwise E = Q Z (Givens kernel)
    return Q @ A @ Z, Q @ E @ Z, Q @ B, C @ Z


def orthogonal_pair(rng, n):
    return (
        np.linalg.qr(rng.standard_normal((n, n)))[0],
        np.linalg.qr(rng.standard_normal((n, n)))[0],
    )


@pytest.mark.parametrize("window", [8, 32, 10**9], ids=["window=8", "window=32", "dense"])
def test_identity_and_window_kernels_agree(window, monkeypatch):
    """The same system as ``(A, I, B, C)`` (the similarity kernel, E = I) and as
    ``(A Z, Z, B, C Z)`` with a random orthogonal ``Z`` (the window kernel, E = Z not
    triangular, with windows of 8 rows, of the default size, or one window: the dense
    step): same staircase ranks, same order, same transfer matrix."""
    import descriptor.pencil.realization as R

    # seed 0: the last pivot (zero in exact arithmetic) is at 0.1-0.25 times the threshold
    # for every kernel (this family is near the edge: A11 is a defective block chain)
    rng = np.random.default_rng(0)
    A, E, B, C = _staircase_case(rng, 48, 24, 4, False)
    Z = orthogonal_pair(rng, A.shape[0])[0]
    tol = rank_tolerance(A, E, B)
    monkeypatch.setattr(R, "WINDOW", window)
    results = {}
    for name, (A0, E0, C0) in {"identity": (A, E, C), "window": (A @ Z, Z, C @ Z)}.items():
        A1, E1, B1, C1, dec = R.controllable_part(A0, E0, B, C0, tol)
        # the finite stage may keep uncontrollable infinite eigenvalues (the E-null
        # states of the unreachable part): the infinite stage removes them
        results[name] = (*R.controllable_part(A1, E1, B1, C1, tol, infinite=True), dec)
    D = np.zeros((2, 4))
    g0 = _g(A, E, B, C, D, PTS)
    for A1, E1, B1, C1, _, _ in results.values():
        assert A1.shape[0] == 48
        # G carries 3^11 / s^12 terms: its evaluation has a condition of about 1e6
        np.testing.assert_allclose(_g(A1, E1, B1, C1, D, PTS), g0, rtol=1e-6 * 3**11 / 1e3)
    ranks = {k: [d.rank for d in v[-1]] for k, v in results.items()}
    assert ranks["identity"] == ranks["window"] == [4] * 12 + [0]


@pytest.mark.parametrize("window", [8, 10**9], ids=["window=8", "dense"])
def test_window_kernel_keeps_E_triangular_and_the_staircase(window, monkeypatch):
    """Structure of the windowed staircase on a pencil with singular E (constructed: the
    reachable part of order 48 known): ``E11`` block upper triangular in the partition of
    the staircase, the sub-diagonal blocks of ``A11`` of full row rank and zero below
    them, ``B1`` zero below its first block."""
    import descriptor.pencil.realization as R

    rng = np.random.default_rng(5)
    A, E, B, C = _staircase_case(rng, 48, 24, 4, True)
    tol = rank_tolerance(A, E, B)
    monkeypatch.setattr(R, "WINDOW", window)
    A1, E1, B1, C1, dec = R.controllable_part(A, E, B, C, tol)
    n1 = A1.shape[0]
    assert n1 >= 48
    sizes = [d.rank for d in dec if d.rank]
    assert sum(sizes) == n1 and sizes[:12] == [4] * 12
    edges = np.cumsum([0] + sizes)
    for k in range(len(sizes)):
        blk, below = slice(edges[k], edges[k + 1]), slice(edges[k + 1], n1)
        np.testing.assert_array_equal(E1[below, blk], 0.0)
        if k + 1 < len(sizes):
            nxt = slice(edges[k + 1], edges[k + 2])
            np.testing.assert_array_equal(A1[edges[k + 2] :, blk], 0.0)
            assert np.linalg.svd(A1[nxt, blk], compute_uv=False)[-1] > tol
    np.testing.assert_array_equal(B1[sizes[0] :], 0.0)


# ------------------------------------------------------------------ SLICOT TB01PD path
def _hidden_state_space(rng, nc, nu, m, p, g=1.0):
    """E = g I, a controllable part of order nc and an uncontrollable one of order nu
    (not reached by B), hidden by a random orthogonal Q."""
    n = nc + nu
    A = rng.standard_normal((n, n)) / np.sqrt(n) - 1.5 * np.eye(n)
    A[nc:, :nc] = 0.0
    B = np.zeros((n, m))
    B[:nc] = rng.standard_normal((nc, m))
    C = rng.standard_normal((p, n))
    Q = np.linalg.qr(rng.standard_normal((n, n)))[0]
    return Q @ A @ Q.T, g * np.eye(n), Q @ B, C @ Q.T


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("case", ["full steps", "partial steps", "dependent inputs"])
def test_state_space_reduction_has_the_staircase_decisions(seed, case):
    # constructed (order 8 by the block structure): the certified TB01PD result has the
    # order, ranks and kept singular values of the staircases (the pivots' singular
    # values are invariants of the orthogonal staircase form).  With 3 inputs the
    # controllability staircase has a step that drops part of its pivot (ranks 3, 3, 2 of
    # 3, 3, 3); with two equal input columns the first step does (rank 1 of 2): the
    # dropped parts are then measured through TB01PD's transformation
    rng = np.random.default_rng(500 + seed)
    A, E, B, C = _hidden_state_space(rng, 8, 4, 3 if case == "partial steps" else 2, 2, g=-1.7)
    if case == "dependent inputs":
        B = np.hstack([B[:, :1], B[:, :1]])
    tol = rank_tolerance(A, E, B, C)
    (Ar, Er, Br, Cr), removed, dec, kinds = state_space_reduction(A, E, B, C, tol)
    (As, Es, Bs, Cs), removed_s, dec_s, kinds_s = irreducible_reduction(A, E, B, C, tol, kinds=True)
    assert Ar.shape == As.shape == (8, 8) and removed == removed_s and kinds == kinds_s
    if case != "full steps":
        assert any(d.rank < d.size and d.largest_dropped > 0 for d in dec)
    assert [(d.stage, d.rank, d.size) for d in dec] == [(d.stage, d.rank, d.size) for d in dec_s]
    for a, b in zip(dec, dec_s, strict=True):
        assert a.smallest_kept == pytest.approx(b.smallest_kept, rel=1e-9)
        assert a.largest_dropped <= tol / 2 and b.largest_dropped <= tol / 2
    np.testing.assert_array_equal(Er, -1.7 * np.eye(Ar.shape[0]))
    D = np.zeros((C.shape[0], B.shape[1]))
    np.testing.assert_allclose(
        _g(Ar, Er, Br, Cr, D, PTS), _g(A, E, B, C, D, PTS), rtol=1e-10, atol=1e-12
    )


def test_state_space_reduction_declines_what_it_cannot_certify():
    rng = np.random.default_rng(3)
    A, E, B, C = _hidden_state_space(rng, 6, 3, 2, 2)
    tol = rank_tolerance(A, E, B, C)
    assert state_space_reduction(A, E, B, C, tol) is not None
    # E not a multiple of the identity
    E2 = E.copy()
    E2[0, 1] = 0.1
    assert state_space_reduction(A, E2, B, C, tol) is None
    # a threshold that makes a kept pivot fragile (within FLIP_FACTOR of it)
    assert state_space_reduction(A, E, B, C, 1e-4 * np.linalg.norm(A, 1)) is None
    # no input
    assert state_space_reduction(A, E, B[:, :0], C, tol) is None


def test_tb01pd_wrapper_errors():
    A, B, C = np.eye(3), np.ones((3, 1)), np.ones((1, 3))
    with pytest.raises(SlycotError, match="job"):
        tb01pd(A, B, C, job="X")
    with pytest.raises(SlycotError, match="tolerance"):
        tb01pd(A, B, C, tol=2.0)
    with pytest.raises(SlycotError, match="inconsistent"):
        tb01pd(A, B[:2], C)
    with pytest.raises(SlycotError, match="square"):
        tb01pd(A[:2], B, C)
    # constructed: a diagonal A with B reaching one mode has the controllable order 1
    Ar, Br, Cr = tb01pd(np.diag([1.0, 2.0, 3.0]), np.array([[1.0], [0], [0]]), C, job="C")
    assert Ar.shape == (1, 1) and Ar[0, 0] == 1.0
