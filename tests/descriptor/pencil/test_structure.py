"""Unit tests of pencil_structure, is_regular and normal_rank on constructed pencils.

Every reference value comes from a pencil assembled from canonical Kronecker blocks
(``_pencil_cases``; Gantmacher, vol. II, ch. XII) or, for the system pencils, from the
transfer function computed by hand (stated next to each case).
"""

import numpy as np
import pytest
from _pencil_cases import EPS, block_J, block_L, block_LT, block_N, direct_sum, make_case

from descriptor import pencil_structure as top_level_pencil_structure
from descriptor.pencil import PencilStructure, is_regular, normal_rank, pencil_structure


def assert_structure(st, *, shape, nrank, finite, infinite=(), right=(), left=(), rtol=1e-9):
    assert isinstance(st, PencilStructure)
    assert st.shape == shape
    assert st.normal_rank == nrank
    assert st.infinite_divisors == tuple(infinite)
    assert st.right_indices == tuple(right)
    assert st.left_indices == tuple(left)
    want = np.sort_complex(np.asarray(finite, dtype=complex))
    got = np.sort_complex(st.finite_eigenvalues)
    assert got.shape == want.shape
    assert np.allclose(got, want, rtol=rtol, atol=rtol)


def test_top_level_reexport():
    assert top_level_pencil_structure is pencil_structure


def test_generic_regular_pencil_all_fields():
    # E = I, A = diag(1, 2, 3): the finite eigenvalues are the diagonal of A.
    st = pencil_structure(np.diag([3.0, 1.0, 2.0]), np.eye(3))
    assert_structure(st, shape=(3, 3), nrank=3, finite=[1, 2, 3])
    assert st.regular is True
    assert st.index == 0
    assert st.n_finite == 3
    assert st.n_infinite == 0
    assert st.n_impulsive == 0
    assert st.n_nondynamic == 0
    assert st.finite_eigenvalues.dtype == complex
    assert st.finite_eigenvalues.tolist() == sorted(st.finite_eigenvalues.tolist(), key=abs)
    assert st.tol > 0


def test_E_zero_gives_nondynamic_modes():
    # sE - A = -I: three Jordan blocks of order 1 at infinity (non-dynamic modes).
    st = pencil_structure(np.eye(3), np.zeros((3, 3)))
    assert_structure(st, shape=(3, 3), nrank=3, finite=[], infinite=(1, 1, 1))
    assert (st.index, st.n_impulsive, st.n_nondynamic, st.n_infinite) == (1, 0, 3, 3)


def test_zero_pencil_is_zero_columns_and_rows():
    # The 2 x 3 zero pencil is 3 L_0 blocks (zero columns) and 2 L_0^T blocks (zero rows).
    st = pencil_structure(np.zeros((2, 3)), np.zeros((2, 3)))
    assert_structure(st, shape=(2, 3), nrank=0, finite=[], right=(0, 0, 0), left=(0, 0))
    assert st.regular is False
    assert st.index is None


def test_single_jordan_block_at_infinity():
    # A = I, E = N_3: one infinite elementary divisor of order 3 (index 3, two impulsive
    # modes, one non-dynamic mode).
    A, E = block_N(3)
    st = pencil_structure(A, E)
    assert_structure(st, shape=(3, 3), nrank=3, finite=[], infinite=(3,))
    assert (st.index, st.n_impulsive, st.n_nondynamic) == (3, 2, 1)


def test_A_zero_E_identity_gives_zero_eigenvalues():
    # sI - 0: the eigenvalue 0 with multiplicity 4 (a semisimple one).
    st = pencil_structure(np.zeros((4, 4)), np.eye(4))
    assert_structure(st, shape=(4, 4), nrank=4, finite=[0, 0, 0, 0])


@pytest.mark.parametrize(
    ("A", "E", "finite", "infinite", "right", "left", "nrank"),
    [
        ([[2.0]], [[1.0]], [2.0], (), (), (), 1),  # s - 2
        ([[1.0]], [[0.0]], [], (1,), (), (), 1),  # -1: infinite of order 1
        ([[0.0]], [[0.0]], [], (), (0,), (0,), 0),  # 0 = L_0 (+) L_0^T
        ([[0.0]], [[3.0]], [0.0], (), (), (), 1),  # 3s
    ],
    ids=["s-2", "constant", "zero", "3s"],
)
def test_one_by_one(A, E, finite, infinite, right, left, nrank):
    st = pencil_structure(A, E)
    assert_structure(
        st, shape=(1, 1), nrank=nrank, finite=finite, infinite=infinite, right=right, left=left
    )


@pytest.mark.parametrize("k", [0, 1, 2, 4])
def test_right_block_L_k(k):
    # L_k (k x (k+1)): one right index k, full row rank k.
    A, E = block_L(k)
    st = pencil_structure(A, E)
    assert_structure(st, shape=(k, k + 1), nrank=k, finite=[], right=(k,))


@pytest.mark.parametrize("k", [0, 1, 2, 4])
def test_left_block_L_k_transpose(k):
    A, E = block_LT(k)
    st = pencil_structure(A, E)
    assert_structure(st, shape=(k + 1, k), nrank=k, finite=[], left=(k,))


@pytest.mark.parametrize("shape", [(0, 0), (0, 3), (3, 0)])
def test_empty_pencils(shape):
    # 0 x n: n zero columns (right index 0 each); m x 0: m zero rows.
    st = pencil_structure(np.zeros(shape), np.zeros(shape))
    m, n = shape
    assert_structure(st, shape=shape, nrank=0, finite=[], right=(0,) * n, left=(0,) * m)
    assert st.regular is (m == n)
    assert st.index == (0 if m == n else None)
    assert is_regular(np.zeros(shape), np.zeros(shape)) is (m == n)
    assert normal_rank(np.zeros(shape), np.zeros(shape)) == 0


def test_mixed_structure_hidden_by_fixed_orthogonal_transformations():
    # J_2(-1) (+) J_1(2) (+) pair 1 +- 2i (+) N_2 (+) N_1 (+) L_1 (+) L_0^T (+) L_2^T, hidden by
    # random orthogonal U, V (seeded): the structure is that of the blocks.
    rng = np.random.default_rng(20240501)
    case = make_case(
        rng,
        right=(1,),
        left=(0, 2),
        infinite=(2, 1),
        finite=[(-1.0, 2), (2.0, 1), (1 + 2j, 1)],
    )
    st = pencil_structure(case.A, case.E)
    assert st.shape == case.shape == (13, 12)
    assert st.right_indices == (1,)
    assert st.left_indices == (0, 2)
    assert st.infinite_divisors == (1, 2)
    assert st.normal_rank == 11
    assert not st.regular and st.index is None
    w = st.finite_eigenvalues
    assert w.size == 5
    for lam, count, err in [(1 + 2j, 1, 1e-10), (1 - 2j, 1, 1e-10), (2, 1, 1e-10), (-1, 2, 1e-6)]:
        # the double eigenvalue -1 of J_2 is perturbed like sqrt(eps)
        close = w[abs(w - lam) < 0.1]
        assert close.size == count
        assert np.allclose(close, lam, atol=err)


def test_regular_pencil_with_jordan_structure_counts():
    # E = diag(I_3, N_3, 0), A = diag(J, I_3, 1): n = 7, rank E = 5, 3 finite eigenvalues,
    # infinite divisors (1, 3): n_impulsive = rank E - n_f = 2, n_nondynamic = n - rank E = 2.
    A, E = direct_sum([block_J(-1.0, 2), block_J(4.0, 1), block_N(3), block_N(1)])
    st = pencil_structure(A, E)
    assert_structure(st, shape=(7, 7), nrank=7, finite=[-1, -1, 4], infinite=(1, 3))
    rank_E = np.linalg.matrix_rank(E)
    assert st.n_impulsive == rank_E - st.n_finite == 2
    assert st.n_nondynamic == 7 - rank_E == 2
    assert st.index == 3


def test_finite_eigenvalue_order_conjugates_adjacent():
    # real Jordan blocks of -1 +- i, 2 +- 3i, 2 +- 1i and the real 2, -3: sorted by real part,
    # then |imag|, the positive imaginary part first.
    A, E = direct_sum(
        [
            block_J(2 + 3j, 1),
            block_J(-1 + 1j, 1),
            block_J(2.0, 1),
            block_J(2 + 1j, 1),
            block_J(-3.0, 1),
        ]
    )
    w = pencil_structure(A, E).finite_eigenvalues
    want = [-3, -1 + 1j, -1 - 1j, 2, 2 + 1j, 2 - 1j, 2 + 3j, 2 - 3j]
    assert np.allclose(w, want, atol=1e-12)
    # conjugate pairs are exact conjugates (real QZ)
    for k in (1, 4, 6):
        assert w[k] == np.conj(w[k + 1])


def test_uncontrollable_mode_of_system_pencil():
    # [sI - A, -B] with A = diag(-1, -2), B = [1; 0]: mode -2 is uncontrollable; the
    # controllable part (one state, one input) is a block L_1.
    A = np.diag([-1.0, -2.0])
    B = np.array([[1.0], [0.0]])
    st = pencil_structure(np.hstack([A, B]), np.hstack([np.eye(2), np.zeros((2, 1))]))
    assert_structure(st, shape=(2, 3), nrank=2, finite=[-2.0], right=(1,))


def test_descriptor_system_pencil_with_infinite_and_zero_column():
    # E = diag(1, 0), A = I, B = [0; 1]: [sE - A, -B] = [[s-1, 0, 0], [0, -1, -1]]: the
    # uncontrollable finite mode 1, and the constant row [-1, -1] ~ N_1 (+) L_0.
    A, E, B = np.eye(2), np.diag([1.0, 0.0]), np.array([[0.0], [1.0]])
    st = pencil_structure(np.hstack([A, B]), np.hstack([E, np.zeros((2, 1))]))
    assert_structure(st, shape=(2, 3), nrank=2, finite=[1.0], infinite=(1,), right=(0,))


@pytest.mark.parametrize(
    ("d", "zeros", "infinite"),
    [(0.0, [], (2,)), (1.0, [-2.0], (1,))],
    ids=["1/(s+1)", "(s+2)/(s+1)"],
)
def test_system_pencil_zeros(d, zeros, infinite):
    # G(s) = 1/(s+1) + d: realization A = -1, B = C = 1, D = d.  The system pencil
    # s [[1, 0], [0, 0]] - [[A, B], [C, D]] has the zeros of G as finite eigenvalues:
    # det = -(s+1) d - 1, i.e. none for d = 0 (an infinite zero of order 1: a Jordan block
    # of order 2 at infinity) and s = -2 for d = 1.
    A_sys = np.array([[-1.0, 1.0], [1.0, d]])
    E_sys = np.array([[1.0, 0.0], [0.0, 0.0]])
    st = pencil_structure(A_sys, E_sys)
    assert_structure(st, shape=(2, 2), nrank=2, finite=zeros, infinite=infinite)


def test_scaled_pencil_has_same_structure():
    # multiplying the pencil by 1e-8 or 1e8 does not change the structure (the tolerance is
    # relative to the data).
    rng = np.random.default_rng(7)
    case = make_case(rng, right=(2,), infinite=(2,), finite=[(0.5, 1)])
    ref = pencil_structure(case.A, case.E)
    for c in (1e-8, 1e8):
        st = pencil_structure(c * case.A, c * case.E)
        assert st.same_structure(ref)
        assert np.allclose(st.finite_eigenvalues, ref.finite_eigenvalues, atol=1e-8)


def test_tolerance_keywords_change_decisions():
    # E = diag(1, 1e-9): nonsingular at the default tolerance, rank 1 with atol = 1e-6.
    A, E = np.eye(2), np.diag([1.0, 1e-9])
    assert pencil_structure(A, E).infinite_divisors == ()
    st = pencil_structure(A, E, atol=1e-6)
    assert st.infinite_divisors == (1,)
    assert st.tol == 1e-6
    assert np.allclose(st.finite_eigenvalues, [1.0])
    assert pencil_structure(A, E, rtol=1e-6).infinite_divisors == (1,)


def test_is_regular_and_normal_rank():
    # [[1, 0], [0, 0]] - s[[1, 0], [0, 0]] has a zero row and a zero column: singular,
    # normal rank 1.
    A = E = np.diag([1.0, 0.0])
    assert is_regular(A, E) is False
    assert normal_rank(A, E) == 1
    assert pencil_structure(A, E).normal_rank == 1
    assert is_regular(*block_N(3)) is True
    assert normal_rank(*block_N(3)) == 3
    # a rectangular pencil is never regular; its normal rank is min(m, n) generically
    AL, EL = block_L(3)
    assert is_regular(AL, EL) is False
    assert normal_rank(AL, EL) == 3
    assert normal_rank(AL.T, EL.T) == 3


def test_singular_square_pencil_with_finite_eigenvalue():
    # L_1 (+) L_1^T (+) J_1(5): square 5 x 5, singular (normal rank 4), one finite
    # eigenvalue 5.
    A, E = direct_sum([block_L(1), block_LT(1), block_J(5.0, 1)])
    st = pencil_structure(A, E)
    assert_structure(st, shape=(4, 4), nrank=3, finite=[5.0], right=(1,), left=(1,))
    assert not is_regular(A, E)


def test_repr_is_readable():
    A, E = direct_sum([block_J(1 + 2j, 1), block_N(2), block_L(1)])
    text = repr(pencil_structure(A, E))
    assert text.startswith("PencilStructure(shape=(5, 6)")
    assert "normal_rank=5" in text and "regular=False" in text
    assert "1+2j" in text and "1-2j" in text
    assert "infinite_divisors=(2,)" in text and "right_indices=(1,)" in text


def test_result_is_immutable():
    st = pencil_structure(np.eye(2), np.eye(2))
    with pytest.raises((AttributeError, TypeError)):
        st.normal_rank = 1
    with pytest.raises(ValueError):
        st.finite_eigenvalues[0] = 3.0


def test_eigenvalue_accuracy_generic_random_pencil():
    # a random pencil with E nonsingular: the computed eigenvalues make sE - A singular to
    # working accuracy (smallest singular value relative to the data).
    rng = np.random.default_rng(3)
    A, E = rng.standard_normal((6, 6)), rng.standard_normal((6, 6))
    st = pencil_structure(A, E)
    assert st.n_finite == 6
    for lam in st.finite_eigenvalues:
        smin = np.linalg.svd(lam * E - A, compute_uv=False)[-1]
        assert smin <= 1e3 * EPS * (abs(lam) * np.linalg.norm(E, 2) + np.linalg.norm(A, 2))


@pytest.mark.parametrize("transpose", [False, True], ids=["L_40", "L_40^T"])
def test_long_kronecker_chain(transpose):
    # L_40 (+) J_1(-1) (+) J_2(0.5) (+) N_2 hidden by orthogonal transformations: 40 narrow
    # staircase steps (the structure-preserving Givens path); finite eigenvalues of modulus
    # <= 1 keep the chain well conditioned (the staircase noise grows like |lambda|^k).
    rng = np.random.default_rng(40)
    case = make_case(rng, right=(40,), infinite=(2,), finite=[(-1.0, 1), (0.5, 2)])
    A, E = (case.A.T, case.E.T) if transpose else (case.A, case.E)
    st = pencil_structure(A, E)
    assert (st.left_indices if transpose else st.right_indices) == (40,)
    assert (st.right_indices if transpose else st.left_indices) == ()
    assert st.infinite_divisors == (2,)
    assert np.allclose(np.sort(st.finite_eigenvalues.real), [-1.0, 0.5, 0.5], atol=1e-6)


def test_single_input_controllability_pencil():
    # [sI - A, -b] with A = diag(A_c, -0.5) and b = [e_1; 0], A_c the 30 x 30 shift matrix
    # (ones on the subdiagonal): (A_c, e_1) is controllable with controllability index 30,
    # the mode -0.5 is uncontrollable, so the pencil is L_30 (+) J_1(-0.5); hidden by an
    # orthogonal similarity.  (With the mode at -3 the rounding noise of the 30-step chain
    # is amplified like 3^30 and exceeds any sensible threshold: staircase methods, AG08BD
    # included, then report a controllable pair.)
    n = 31
    A = np.zeros((n, n))
    A[np.arange(1, 30), np.arange(29)] = 1.0
    A[30, 30] = -0.5
    b = np.zeros((n, 1))
    b[0, 0] = 1.0
    U = np.linalg.qr(np.random.default_rng(31).standard_normal((n, n)))[0]
    M = np.hstack([U.T @ A @ U, -(U.T @ b)])
    N = np.hstack([np.eye(n), np.zeros((n, 1))])
    st = pencil_structure(M, N)
    assert st.right_indices == (30,) and st.left_indices == () and st.infinite_divisors == ()
    assert np.allclose(st.finite_eigenvalues, [-0.5], atol=1e-10)
    assert st.normal_rank == n


def test_large_finite_part_takes_the_fast_qz_and_is_exact():
    # 520 simple real eigenvalues 1..520 / 100 (+) N_2 (+) L_1 (+) L_0^T hidden by random
    # orthogonal transformations: the finite part has order 520 >= AED_FROM, so its
    # eigenvalues come from the multishift QZ (dlaqz0 where scipy's OpenBLAS provides it).
    from descriptor.pencil._qz import AED_FROM

    eigs = np.arange(1, 521) / 100.0
    assert eigs.size >= AED_FROM
    rng = np.random.default_rng(520)
    case = make_case(rng, right=(1,), left=(0,), infinite=(2,), finite=[(x, 1) for x in eigs])
    st = pencil_structure(case.A, case.E)
    assert st.infinite_divisors == (2,) and st.right_indices == (1,) and st.left_indices == (0,)
    assert np.allclose(np.sort(st.finite_eigenvalues.real), eigs, atol=1e-8)
    assert np.all(st.finite_eigenvalues.imag == 0)


@pytest.mark.parametrize("triangular", [True, False])
@pytest.mark.parametrize("n", [7, 330])
def test_qz_routes_agree_with_dggev(n, triangular):
    # the QZ routes (dgghrd + dhgeqz, dgghrd + dlaqz0 from order AED_FROM, either after a
    # QR of a non-triangular E) give the eigenvalues of scipy's dggev on a random pencil
    # (reference: dggev; the pencil is well conditioned, E = I + strictly upper part / n,
    # hidden by an orthogonal factor when not triangular)
    import scipy.linalg as sla

    from descriptor.pencil._qz import AED_FROM, qz_eigenvalues

    assert 7 < AED_FROM <= 330  # the two orders lie on either side of the switch
    rng = np.random.default_rng(n)
    A = rng.standard_normal((n, n))
    E = np.eye(n) + np.triu(rng.standard_normal((n, n)), 1) / n
    if not triangular:
        U = np.linalg.qr(rng.standard_normal((n, n)))[0]
        A, E = U @ A, U @ E
    ar, ai, beta = qz_eigenvalues(A, E)
    got = (ar + 1j * ai) / beta
    want = sla.eigvals(A, E)
    dist = np.abs(got[:, None] - want[None, :]).min(axis=1)
    assert dist.max() <= 1e-9 * np.abs(want).max()


def test_blocked_hessenberg_route_agrees_with_dggev():
    # from order HD3_FROM the Hessenberg-triangular reduction is the blocked dgghd3 (where
    # scipy's OpenBLAS provides it): the same eigenvalues as scipy's dggev (reference) on
    # the well-conditioned random pencil of the test above, order 960
    import scipy.linalg as sla

    from descriptor.pencil._qz import HD3_FROM, qz_eigenvalues

    n = 960
    assert n >= HD3_FROM
    rng = np.random.default_rng(n)
    A = rng.standard_normal((n, n))
    E = np.eye(n) + np.triu(rng.standard_normal((n, n)), 1) / n
    ar, ai, beta = qz_eigenvalues(A, E)
    got = np.sort_complex((ar + 1j * ai) / beta)
    want = np.sort_complex(sla.eigvals(A, E))
    dist = np.abs(got[:, None] - want[None, :]).min(axis=1)
    assert dist.max() <= 1e-9 * np.abs(want).max()


def test_qz_convergence_failure_is_retried_then_reported(monkeypatch):
    # LAPACK's QZ iteration can fail to converge (info > 0) on very structured input; the
    # eigenvalues are then recomputed on an orthogonally equivalent pencil, and only a
    # persistent failure is reported, as a LinAlgError naming the routine.  (A triangular
    # E first goes to the QZ iteration without its QR step, dgghrd + dhgeqz, a large
    # pencil to dggev3; their failure is simulated here, and the driver dggev takes over.)
    import scipy.linalg.lapack as lapack

    import descriptor.pencil.structure as structure_module

    monkeypatch.setattr(structure_module, "qz_eigenvalues", lambda A, E: None)
    real_dggev = lapack.dggev
    calls = []

    def flaky(*args, **kwargs):
        calls.append(1)
        out = real_dggev(*args, **kwargs)
        return (*out[:-1], 1) if len(calls) == 1 else out

    monkeypatch.setattr(lapack, "dggev", flaky)
    st = pencil_structure(np.diag([3.0, 1.0, 2.0]), np.eye(3))
    assert np.allclose(st.finite_eigenvalues, [1, 2, 3])
    assert len(calls) == 2

    def broken(*args, **kwargs):
        return (*real_dggev(*args, **kwargs)[:-1], 2)

    monkeypatch.setattr(lapack, "dggev", broken)
    with pytest.raises(np.linalg.LinAlgError, match="dggev"):
        pencil_structure(np.diag([3.0, 1.0, 2.0]), np.eye(3))
