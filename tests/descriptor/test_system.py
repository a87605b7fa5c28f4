"""Tests of descriptor.system: DescriptorStateSpace, dss, evaluation, poles, zeros, printing.

Reference values come from
* exact sympy computations of ``C (sE - A)^{-1} B + D`` for small integer systems,
* direct evaluation with ``numpy.linalg.solve`` at random complex points,
* constructed pencils of known structure: ``A = U diag(J, I) V``, ``E = U diag(I, N) V``
  with random orthogonal ``U, V``, whose finite poles are the eigenvalues of ``J`` and whose
  transfer matrix is ``Cf (sI - J)^{-1} Bf + D - sum_k s^k Ci N^k Bi``,
* python-control's ``StateSpace`` for ``E = I``.
"""

import pickle
import warnings

import control as ct
import numpy as np
import pytest
import scipy.linalg as sla
import sympy as sp
from _references import S, exact_tf, orthogonal
from hypothesis import given
from hypothesis import strategies as st

import descriptor as ds
from descriptor.exceptions import (
    ArgumentError,
    ComplexDataError,
    DescriptorError,
    DimensionError,
    NonFiniteError,
    SingularPencilError,
)


# ---------------------------------------------------------------------- references
def exact_values(G, points):
    f = sp.lambdify(S, G, "mpmath")
    return np.array([np.array(f(complex(z)).tolist(), dtype=complex) for z in points])


def naive(sys, points):
    """``C (zE - A)^{-1} B + D`` by numpy.linalg.solve at each point: (p, m, k)."""
    A, B, C, D, E = (np.asarray(M) for M in (sys.A, sys.B, sys.C, sys.D, sys.E))
    return np.stack([C @ np.linalg.solve(z * E - A, B) + D for z in points], axis=-1)


def jordan_nilpotent(blocks):
    n = sum(blocks)
    N = np.zeros((n, n))
    k = 0
    for b in blocks:
        N[k : k + b, k : k + b] = np.eye(b, k=1)
        k += b
    return N


def structured(rng, finite, blocks, m, p, dt=0):
    """A system of known Weierstrass structure and its exact parts.

    Returns the system and a function evaluating ``G`` from the canonical form.
    """
    nf, ni = len(finite), sum(blocks)
    J = np.diag(np.asarray(finite, float))
    N = jordan_nilpotent(blocks)
    n = nf + ni
    A0 = sla.block_diag(J, np.eye(ni))
    E0 = sla.block_diag(np.eye(nf), N)
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    B0 = rng.standard_normal((n, m))
    C0 = rng.standard_normal((p, n))
    D = rng.standard_normal((p, m))
    sys = ds.dss(U @ A0 @ V, U @ B0, C0 @ V, D, U @ E0 @ V, dt=dt)
    # (sE - A)^{-1} = V^T (sE0 - A0)^{-1} U^T, so G = C0 (sE0 - A0)^{-1} B0 + D

    def reference(points):
        out = []
        for z in points:
            Gf = C0[:, :nf] @ np.linalg.solve(z * np.eye(nf) - J, B0[:nf]) if nf else 0
            Gi = (
                -sum(
                    (z**k) * C0[:, nf:] @ np.linalg.matrix_power(N, k) @ B0[nf:]
                    for k in range(max(blocks, default=0))
                )
                if ni
                else 0
            )
            out.append(Gf + Gi + D)
        return np.stack(out, axis=-1)

    return sys, reference


def random_points(rng, k=7, scale=3.0):
    return scale * (rng.standard_normal(k) + 1j * rng.standard_normal(k))


# The system G(s) = s (task statement): E = [[0,1],[0,0]], A = I, B = [0; -1], C = [1, 0].
E_S = [[0, 1], [0, 0]]
A_S = [[1, 0], [0, 1]]
B_S = [[0], [-1]]
C_S = [[1, 0]]


@pytest.fixture
def G_s():
    return ds.dss(A_S, B_S, C_S, 0, E_S)


# ---------------------------------------------------------------------- construction
def test_dss_stores_the_matrices_and_sizes():
    A = [[-1, 2], [0, -3]]
    B = [[1, 0], [0, 1]]
    C = [[1, 1]]
    D = [[0, 0.5]]
    E = [[1, 0], [0, 0]]
    G = ds.dss(A, B, C, D, E)
    for got, want in zip((G.A, G.B, G.C, G.D, G.E), (A, B, C, D, E), strict=True):
        np.testing.assert_array_equal(got, np.asarray(want, float))
        assert got.dtype == float
    assert (G.nstates, G.ninputs, G.noutputs) == (2, 2, 1)
    assert G.shape == (1, 2)
    assert G.isctime() and not G.isdtime() and not G.issiso()
    assert G.dt == 0
    assert isinstance(G, ct.LTI) and not isinstance(G, ct.StateSpace)


def test_matrices_are_read_only(G_s):
    with pytest.raises(AttributeError):
        G_s.A = np.eye(2)
    for M in (G_s.A, G_s.B, G_s.C, G_s.D, G_s.E):
        with pytest.raises(ValueError, match="read-only"):
            M[0, 0] = 5.0


def test_input_arrays_are_copied():
    A = np.eye(2)
    G = ds.dss(A, B_S, C_S, 0, E_S)
    A[0, 0] = 7.0
    assert G.A[0, 0] == 1.0


def test_copy_and_pickle_keep_data_read_only(G_s):
    H = G_s.copy()
    assert H.name == G_s.name + "$copy"
    P = pickle.loads(pickle.dumps(G_s))
    for sys in (H, P):
        np.testing.assert_array_equal(sys.E, G_s.E)
        assert not sys.E.flags.writeable
        assert complex(sys(2j)) == pytest.approx(2j)


def test_one_dimensional_b_and_c_and_scalar_zero_d():
    G = ds.dss([[-1, 0], [0, -2]], [1, 1], [1, 0], 0, np.eye(2))
    assert G.B.shape == (2, 1) and G.C.shape == (1, 2) and G.D.shape == (1, 1)


def test_signal_names_as_in_python_control():
    G = ds.dss(A_S, B_S, C_S, 0, E_S, inputs="r", outputs=["y"], states=["p", "v"], name="P")
    assert G.name == "P"
    assert G.input_labels == ["r"] and G.output_labels == ["y"]
    assert G.state_labels == ["p", "v"]
    assert G.find_input("r") == 0 and G.find_state("v") == 1
    default = ds.dss(A_S, B_S, C_S, 0, E_S)
    assert default.input_labels == ["u[0]"] and default.state_labels == ["x[0]", "x[1]"]
    assert default.name.startswith("sys[")
    default.update_names(inputs=["force"])
    assert default.input_labels == ["force"]


def test_wrong_number_of_names():
    with pytest.raises(DimensionError, match="3 states names given for a system with 2"):
        ds.dss(A_S, B_S, C_S, 0, E_S, states=["a", "b", "c"])


def test_discrete_time_and_positional_dt():
    G = ds.dss(A_S, B_S, C_S, 0, E_S, dt=0.1)
    assert G.dt == 0.1 and G.isdtime() and not G.isctime()
    H = ds.dss(A_S, B_S, C_S, 0, E_S, True)
    assert H.dt is True and H.isdtime(strict=True)
    with pytest.raises(ArgumentError, match="dt given twice"):
        ds.dss(A_S, B_S, C_S, 0, E_S, 0.1, dt=0.1)


@pytest.mark.parametrize("dt", [-1, "fast", float("nan"), float("inf"), 1j])
def test_invalid_timebase(dt):
    with pytest.raises(ArgumentError, match="invalid timebase"):
        ds.dss(A_S, B_S, C_S, 0, E_S, dt=dt)


def test_static_gain_has_unspecified_timebase():
    G = ds.dss([], [], [], [[1, 2]], [])
    assert G.nstates == 0 and G.shape == (1, 2) and G.dt is None
    np.testing.assert_array_equal(G(3j), [[1, 2]])


# ---------------------------------------------------------------------- validation
def test_errors_are_standard_exception_types():
    assert issubclass(DimensionError, ValueError) and issubclass(DimensionError, DescriptorError)
    assert issubclass(SingularPencilError, np.linalg.LinAlgError)


@pytest.mark.parametrize(
    "args, error, match",
    [
        (
            ([[1, 2, 3], [4, 5, 6]], [[1], [1]], [[1, 1]], 0, np.eye(2)),
            DimensionError,
            r"A must be square \(n x n\), got shape \(2, 3\)",
        ),
        (
            (np.eye(2), [[1], [1]], [[1, 1]], 0, np.eye(3)),
            DimensionError,
            r"E must have the shape of A, \(2, 2\), got shape \(3, 3\)",
        ),
        (
            (np.eye(2), [[1], [1], [1]], [[1, 1]], 0, np.eye(2)),
            DimensionError,
            r"B must have 2 rows \(n x m\), got shape \(3, 1\)",
        ),
        (
            (np.eye(2), [[1], [1]], [[1, 1, 1]], 0, np.eye(2)),
            DimensionError,
            r"C must have 2 columns \(p x n\), got shape \(1, 3\)",
        ),
        (
            (np.eye(2), [[1], [1]], [[1, 1]], [[1, 2]], np.eye(2)),
            DimensionError,
            r"D must have shape \(p, m\) = \(1, 1\)",
        ),
        (
            ([[np.nan, 0], [0, 1]], [[1], [1]], [[1, 1]], 0, np.eye(2)),
            NonFiniteError,
            "A contains NaN or Inf",
        ),
        (
            (np.eye(2), [[1], [1]], [[1, 1]], 0, [[np.inf, 0], [0, 1]]),
            NonFiniteError,
            "E contains NaN or Inf",
        ),
        (
            (np.eye(2), [[1j], [1]], [[1, 1]], 0, np.eye(2)),
            ComplexDataError,
            "B has complex entries",
        ),
        (
            ([[1, 2], [3]], [[1]], [[1]], 0, [[1]]),
            ArgumentError,
            "A cannot be converted to an array",
        ),
        (
            ([], [[1]], [[1]], [[0]], []),
            DimensionError,
            "B must be empty for a system without states",
        ),
        (
            (np.eye(2), [[1], [1]], [["a", "b"]], 0, np.eye(2)),
            ArgumentError,
            "C must be a numeric matrix",
        ),
    ],
)
def test_bad_matrices(args, error, match):
    with pytest.raises(error, match=match):
        ds.dss(*args)


@pytest.mark.parametrize("E", [0.1, 1, np.float64(0.5), True])
def test_scalar_where_e_belongs(E):
    # someone porting ss(A, B, C, D, dt) gets an explanation, for n = 2 and for n = 1
    with pytest.raises(ArgumentError, match="5th positional argument of dss is E"):
        ds.dss(np.eye(2), [[1], [1]], [[1, 1]], 0, E)
    with pytest.raises(ArgumentError, match="pass the timebase by keyword"):
        ds.dss([[-1]], [[1]], [[1]], 0, E)


def test_e_missing():
    with pytest.raises(ArgumentError, match="needs E"):
        ds.dss(np.eye(2), [[1], [1]], [[1, 1]], 0)
    with pytest.raises(ArgumentError, match="E is required"):
        ds.DescriptorStateSpace(np.eye(2), [[1], [1]], [[1, 1]], 0, None)


def test_wrong_argument_count_and_type():
    with pytest.raises(ArgumentError, match="got 3 positional arguments"):
        ds.dss(1, 2, 3)
    with pytest.raises(ArgumentError, match="got list"):
        ds.dss([[1.0]])


def test_singular_pencil_is_rejected():
    # det(sE - A) = 0 for E = A = diag(1, 0) (from the pencil-layer docstring)
    with pytest.raises(SingularPencilError, match=r"singular \(normal rank 1 < 2\)") as info:
        ds.dss([[1, 0], [0, 0]], [[1], [1]], [[1, 1]], 0, [[1, 0], [0, 0]])
    assert info.value.normal_rank == 1 and info.value.size == 2


def test_pencil_singular_at_the_tolerance_is_rejected():
    """det(sE - A) = -1e-17 (s - 1) is not identically zero, but the pencil is within the
    default threshold of a singular one: rejected (the certificate of regularity fails and
    the staircase decides); with atol = 1e-20 it is regular."""
    A, E = np.diag([1.0, 1e-17]), np.diag([1.0, 0.0])
    with pytest.raises(SingularPencilError, match="normal rank 1 < 2"):
        ds.dss(A, [[1.0], [1.0]], [[1.0, 1.0]], 0, E)
    G = ds.dss(A, [[1.0], [1.0]], [[1.0, 1.0]], 0, E, atol=1e-20)
    assert G.nstates == 2


@given(st.integers(0, 2**31 - 1), st.integers(2, 9), st.floats(-6, 6))
def test_regularity_certificate_agrees_with_the_staircase(seed, n, log_scale):
    """Regular pencils (random, E of random rank) are accepted and singular ones (a common
    right null vector, hidden by random orthogonal transformations) rejected, at any scale;
    the fast path answers as descriptor.pencil.is_regular."""
    from descriptor.pencil import is_regular
    from descriptor.pencil.regularity import is_regular_pencil

    rng = np.random.default_rng(seed)
    scale = 10.0**log_scale
    r = int(rng.integers(0, n))
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    E = U @ np.diag(np.r_[rng.uniform(0.5, 2.0, r), np.zeros(n - r)]) @ V
    A = scale * rng.standard_normal((n, n))
    assert is_regular_pencil(A, E) is bool(is_regular(A, E)) is True
    A[:, 0], E[:, 0] = 0.0, 0.0  # a common null vector: det(sE - A) = 0 for all s
    W = orthogonal(rng, n)
    A, E = A @ W, E @ W
    assert is_regular_pencil(A, E) is bool(is_regular(A, E)) is False
    with pytest.raises(SingularPencilError):
        ds.dss(A, np.ones((n, 1)), np.ones((1, n)), 0, E)


# ---------------------------------------------------------------------- evaluation
def test_g_equals_s_exactly(G_s):
    G = exact_tf(A_S, E_S, B_S, C_S, [[0]])
    assert sp.simplify(G[0, 0] - S) == 0  # the sympy reference itself
    pts = np.array([2j, -1.5 + 0.5j, 3.0])
    np.testing.assert_allclose(G_s(pts), pts, rtol=1e-14)


@pytest.mark.parametrize(
    "A, E, B, C, D",
    [
        # index-3 chain: G(s) = s^2
        (np.eye(3), np.eye(3, k=1), [[0], [0], [-1]], [[1, 0, 0]], [[0]]),
        # index 1 with a finite pole: G = 1/(s+1) + 2
        ([[-1, 0], [0, 1]], [[1, 0], [0, 0]], [[1], [2]], [[1, -1]], [[0]]),
        # mixed MIMO, integer data
        (
            [[-2, 1, 0], [0, 1, 0], [1, 0, 1]],
            [[1, 0, 0], [0, 0, 1], [0, 0, 0]],
            [[1, 0], [0, 1], [1, 1]],
            [[1, 0, 1], [0, 1, 0]],
            [[0, 1], [1, 0]],
        ),
    ],
)
def test_evaluation_matches_exact_sympy(A, E, B, C, D):
    sys = ds.dss(A, B, C, D, E)
    G = exact_tf(A, E, B, C, D)
    pts = np.array([0.3 + 1.1j, -2.5 + 0.1j, 4j, 0.7])
    ref = np.moveaxis(exact_values(G, pts), 0, -1)
    got = sys(pts, squeeze=False)
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", range(6))
def test_evaluation_matches_naive_solve_and_structure(seed):
    rng = np.random.default_rng(seed)
    finite = rng.uniform(-3, 1, size=rng.integers(0, 5))
    blocks = tuple(int(b) for b in rng.integers(1, 4, size=rng.integers(0, 3)))
    if not len(finite) and not blocks:
        blocks = (2,)
    m, p = int(rng.integers(1, 3)), int(rng.integers(1, 3))
    sys, reference = structured(rng, finite, blocks, m, p)
    pts = random_points(rng)
    got = sys(pts, squeeze=False)
    np.testing.assert_allclose(got, naive(sys, pts), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(got, reference(pts), rtol=1e-9, atol=1e-9)


@given(st.integers(0, 2**31 - 1))
def test_evaluation_property_random_pencils(seed):
    # random (generically regular, E of deficient rank) pencils against numpy.linalg.solve
    rng = np.random.default_rng(seed)
    n, m, p = (int(v) for v in rng.integers(1, 6, size=3))
    r = int(rng.integers(0, n + 1))
    E = rng.standard_normal((n, r)) @ rng.standard_normal((r, n))
    sys = ds.dss(
        rng.standard_normal((n, n)),
        rng.standard_normal((n, m)),
        rng.standard_normal((p, n)),
        rng.standard_normal((p, m)),
        E,
    )
    pts = random_points(rng, 5)
    ref = naive(sys, pts)
    got = sys(pts, squeeze=False)
    scale = np.max(np.abs(ref)) + 1
    cond = max(np.linalg.cond(z * sys.E - sys.A) for z in pts)
    assert np.max(np.abs(got - ref)) <= 1e-13 * cond * scale * n


def test_discrete_time_evaluation():
    rng = np.random.default_rng(3)
    sys, reference = structured(rng, [0.5, -0.2], (2,), 1, 2, dt=0.1)
    z = np.exp(1j * np.array([0.1, 1.0, 2.5]))
    np.testing.assert_allclose(sys(z), reference(z), rtol=1e-10)


def test_squeeze_rules_match_statespace():
    P_siso = ct.ss([[-1, 2], [0, -3]], [[1], [1]], [[1, 0]], [[0.5]])
    P_mimo = ct.ss([[-1, 2], [0, -3]], np.eye(2), np.eye(2), np.zeros((2, 2)))
    for P in (P_siso, P_mimo):
        G = ds.dss(P)
        for x in (1j, [1j], np.array([1j, 2j])):
            for squeeze in (None, True, False):
                want = P(x, squeeze=squeeze)
                got = G(x, squeeze=squeeze)
                assert np.shape(got) == np.shape(want)
                np.testing.assert_allclose(got, want, rtol=1e-13)
    assert isinstance(ds.dss(P_siso)(1j), complex | np.complexfloating)


def test_evaluation_at_a_pole_gives_inf_and_a_warning():
    # pole at s = 1 (E = I block) and s = 0; the point 2j is regular
    G = ds.dss(
        [[1, 0, 0], [0, 0, 0], [0, 0, 1]],
        [[1], [1], [1]],
        [[1, 1, 1]],
        0,
        [[1, 0, 0], [0, 1, 0], [0, 0, 0]],
    )
    with pytest.warns(RuntimeWarning, match="singular matrix in frequency response"):
        values = G(np.array([1.0, 2j, 0.0]))
    assert np.isinf(values[0]) and np.isinf(values[2])
    assert values[1] == pytest.approx(1 / (2j - 1) + 1 / (2j) - 1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isinf(G(1.0, warn_infinite=False))


def test_evaluation_at_complex_poles_of_a_two_by_two_block():
    # poles +-1j: a 2 x 2 diagonal block of the real Schur form; the reference is exact
    R = np.array([[1.0, 2], [3, 5]])
    G = ds.dss(R @ [[0, 1], [-1, 0]] @ R.T, R @ [[0], [1]], [[1, 0]] @ R.T, 0, R @ R.T)
    with pytest.warns(RuntimeWarning, match="singular matrix"):
        v = G(np.array([1j, 2j, -1j]))
    assert np.isinf(v[0]) and np.isinf(v[2])
    assert v[1] == pytest.approx(1 / (1 - 4), rel=1e-13)  # 1 / (s^2 + 1) at 2j


def test_evaluation_of_a_larger_system_several_panels():
    # n = 90: the blocked back substitution works on panels of 32 rows
    rng = np.random.default_rng(42)
    n, r = 90, 70
    E = rng.standard_normal((n, r)) @ rng.standard_normal((r, n)) / n
    G = ds.dss(
        rng.standard_normal((n, n)) / np.sqrt(n),
        rng.standard_normal((n, 2)),
        rng.standard_normal((3, n)),
        np.zeros((3, 2)),
        E,
    )
    assert any(size == 2 for _, size in G._schur()[4])  # complex pairs present
    pts = random_points(rng, 9, scale=1.0)
    ref = naive(G, pts)
    cond = max(np.linalg.cond(z * G.E - G.A) for z in pts)
    err = np.max(np.abs(G(pts) - ref)) / np.max(np.abs(ref))
    assert err <= 1e-14 * cond * n


def test_bad_evaluation_points(G_s):
    with pytest.raises(DimensionError, match="scalar or a 1-D array"):
        G_s(np.ones((2, 2)))
    with pytest.raises(NonFiniteError, match="must be finite"):
        G_s(np.inf)


def test_statespace_equivalent_evaluation():
    P = ct.rss(6, 2, 3, strictly_proper=False)
    G = ds.dss(P)
    pts = 1j * np.logspace(-2, 2, 30)
    np.testing.assert_allclose(G(pts), P(pts), rtol=1e-10, atol=1e-12)


# ---------------------------------------------------------------------- poles and zeros
def sorted_complex(v):
    # real parts rounded to 10 digits: a conjugate pair whose real parts differ by rounding
    # keeps its order (-imag first)
    v = np.asarray(v, complex)
    return v[np.lexsort((v.imag, np.round(v.real, 10)))]


@pytest.mark.parametrize("seed", range(4))
def test_poles_are_the_finite_eigenvalues(seed):
    rng = np.random.default_rng(10 + seed)
    finite = np.sort(rng.uniform(-4, 2, size=3))
    blocks = ((1, 2), (3,), (1,), (2, 2))[seed]
    sys, _ = structured(rng, finite, blocks, 1, 1)
    poles = sys.poles()
    assert poles.size == 3 and np.all(np.isfinite(poles))
    np.testing.assert_allclose(np.sort(poles.real), finite, atol=1e-9)
    np.testing.assert_allclose(poles.imag, 0, atol=1e-9)


def test_poles_without_finite_eigenvalues(G_s):
    assert G_s.poles().size == 0 and G_s.poles().dtype == complex


def test_poles_match_statespace():
    P = ct.rss(7, 1, 1)
    np.testing.assert_allclose(
        sorted_complex(ds.dss(P).poles()), sorted_complex(P.poles()), atol=1e-9
    )


def test_zeros_match_statespace_for_e_identity():
    for seed, (p, m) in enumerate([(1, 1), (2, 2), (3, 3)]):
        rng = np.random.default_rng(seed)
        A = rng.standard_normal((5, 5))
        B, C = rng.standard_normal((5, m)), rng.standard_normal((p, 5))
        D = rng.standard_normal((p, m))
        P = ct.ss(A, B, C, D)
        np.testing.assert_allclose(
            sorted_complex(ds.dss(P).zeros()), sorted_complex(P.zeros()), atol=1e-8
        )


def test_zeros_of_a_non_square_system():
    # both entries share the zero s = -2 (the only invariant zero of a minimal realization)
    T = ct.tf([[[1, 2]], [[1, 2]]], [[[1, 4, 3]], [[1, 5, 4]]])
    np.testing.assert_allclose(ds.dss(T).zeros(), [-2.0], atol=1e-10)
    Tt = ct.tf([[[1, 2], [1, 2]]], [[[1, 4, 3], [1, 5, 4]]])  # 1 x 2, same zero
    np.testing.assert_allclose(ds.dss(Tt).zeros(), [-2.0], atol=1e-10)


@pytest.mark.parametrize(
    "tf, zeros",
    [
        ([1, 2], [-2.0]),  # s + 2 (improper)
        ([1, 0, 1], [1j, -1j]),  # s^2 + 1
        ([1, -3, 0, 0], [0.0, 0.0, 3.0]),  # s^3 - 3 s^2
    ],
)
def test_zeros_of_improper_systems(tf, zeros):
    G = ds.dss(ct.tf(tf, [1, 5]))
    # a double zero is perturbed like sqrt(eps) by rounding, a simple one like eps
    np.testing.assert_allclose(sorted_complex(G.zeros()), sorted_complex(zeros), atol=1e-6)
    assert G.zeros().size == len(zeros)


def test_zeros_from_exact_sympy_numerator():
    A = [[-2, 1, 0], [0, 1, 0], [1, 0, 1]]
    E = [[1, 0, 0], [0, 0, 1], [0, 0, 0]]
    B, C, D = [[1], [0], [1]], [[1, 0, 1]], [[1]]
    G = exact_tf(A, E, B, C, D)
    num, _ = sp.fraction(sp.together(G[0, 0]))
    ref = [complex(r) for r in sp.Poly(num, S).nroots()]
    np.testing.assert_allclose(
        sorted_complex(ds.dss(A, B, C, D, E).zeros()), sorted_complex(ref), atol=1e-9
    )


def decoupled_system(rng, hidden, kind):
    """A system whose finite modes ``hidden`` are not reached by B (``kind="input"``) or
    not seen by C (``kind="output"``), with a controllable and observable rest (the finite
    modes -1, -2.5 and a chain of length 2 at infinity), in random orthogonal coordinates:
    a constructed pencil of known structure whose decoupling zeros are exactly ``hidden``.

    With ``x = [x1; x2]`` (``x2`` carries ``hidden``) the pencil is block triangular:
    ``x2`` drives ``x1`` but ``B = [B1; 0]`` (input), or ``x1`` drives ``x2`` but
    ``C = [C1, 0]`` (output).
    """
    k = len(hidden)
    A1 = sla.block_diag(np.diag([-1.0, -2.5]), np.eye(2))
    E1 = sla.block_diag(np.eye(2), np.eye(2, k=1))
    n1 = A1.shape[0]
    n = n1 + k
    A0 = sla.block_diag(A1, np.diag(hidden))
    E0 = sla.block_diag(E1, np.eye(k))
    coupling = rng.standard_normal((n1, k)) if kind == "input" else rng.standard_normal((k, n1))
    if kind == "input":
        A0[:n1, n1:] = coupling  # x2 drives x1, but u does not reach x2
        B0 = np.vstack([rng.standard_normal((n1, 2)), np.zeros((k, 2))])
        C0 = rng.standard_normal((2, n))
    else:
        A0[n1:, :n1] = coupling  # x1 drives x2, but y does not see x2
        B0 = rng.standard_normal((n, 2))
        C0 = np.hstack([rng.standard_normal((2, n1)), np.zeros((2, k))])
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    return U @ A0 @ V, U @ B0, C0 @ V, U @ E0 @ V


@pytest.mark.parametrize("seed", range(3))
def test_zeros_without_inputs_are_the_output_decoupling_zeros(seed):
    """SLICOT AB08ND / AG08BD with M = 0 and DescriptorSystems.jl gzero(dss(A, E, C)):
    the finite zeros of [A - sE; C], i.e. the unobservable finite modes."""
    rng = np.random.default_rng(seed)
    hidden = [0.5, -3.0]
    A, _, C, E = decoupled_system(rng, hidden, "output")
    G = ds.dss(A, np.zeros((A.shape[0], 0)), C, np.zeros((2, 0)), E)
    np.testing.assert_allclose(sorted_complex(G.zeros()), sorted_complex(hidden), atol=1e-10)
    z = ds.system_zeros(G)  # the pencil layer's staircase of the system pencil
    np.testing.assert_allclose(
        sorted_complex(G.zeros()), sorted_complex(z.invariant_zeros), atol=1e-10
    )


@pytest.mark.parametrize("seed", range(3))
def test_zeros_without_outputs_are_the_input_decoupling_zeros(seed):
    """AB08ND with P = 0: the finite zeros of [A - sE, B], the uncontrollable modes."""
    rng = np.random.default_rng(seed)
    hidden = [1.5, -0.25, -4.0]
    A, B, _, E = decoupled_system(rng, hidden, "input")
    G = ds.dss(A, B, np.zeros((0, A.shape[0])), np.zeros((0, 2)), E)
    np.testing.assert_allclose(sorted_complex(G.zeros()), sorted_complex(hidden), atol=1e-10)
    z = ds.system_zeros(G)
    np.testing.assert_allclose(
        sorted_complex(G.zeros()), sorted_complex(z.invariant_zeros), atol=1e-10
    )


def test_zeros_without_inputs_and_outputs_are_the_finite_poles():
    """The system pencil is sE - A itself: its finite zeros are the finite poles."""
    rng = np.random.default_rng(5)
    A, _, _, E = decoupled_system(rng, [2.0], "input")
    n = A.shape[0]
    G = ds.dss(A, np.zeros((n, 0)), np.zeros((0, n)), np.zeros((0, 0)), E)
    np.testing.assert_allclose(
        sorted_complex(G.zeros()), sorted_complex([-2.5, -1.0, 2.0]), atol=1e-10
    )
    np.testing.assert_allclose(sorted_complex(G.zeros()), sorted_complex(G.poles()), atol=1e-10)


def test_zeros_without_states_or_with_an_empty_side():
    assert ds.dss([], [], [], [[1.0, 2.0]], []).zeros().size == 0
    G = ds.dss([[-1.0]], np.zeros((1, 0)), [[1.0]], np.zeros((1, 0)), [[1.0]])
    assert G.zeros().size == 0  # the only mode is observable: no output decoupling zero


def test_dcgain():
    A = [[-1, 0], [0, 1]]
    E = [[1, 0], [0, 0]]
    G = ds.dss(A, [[1], [2]], [[1, -1]], [[0.5]], E)  # 1/(s+1) + 2 + 0.5
    assert float(G.dcgain()) == pytest.approx(3.5)
    P = ct.rss(4, 2, 2)
    np.testing.assert_allclose(ds.dss(P).dcgain(), P.dcgain(), rtol=1e-10)
    integrator = ds.dss([[0]], [[1]], [[1]], [[0]], [[1]])
    assert np.isinf(integrator.dcgain())
    with pytest.warns(RuntimeWarning, match="singular matrix"):
        assert np.isinf(integrator.dcgain(warn_infinite=True))
    Gd = ds.dss([[0.5]], [[1]], [[1]], [[0]], [[1]], dt=0.1)  # 1 / (z - 0.5)
    assert float(Gd.dcgain()) == pytest.approx(2.0)


# ---------------------------------------------------------------------- printing
def test_str_shows_all_matrices_and_timebase():
    G = ds.dss(A_S, B_S, C_S, 0, E_S, name="S", dt=0.1)
    text = str(G)
    for piece in (
        "<DescriptorStateSpace>: S",
        "E = [[0. 1.]",
        "A = ",
        "B = ",
        "C = ",
        "D = [[0.]]",
        "dt = 0.1 (discrete time)",
        "States (2)",
    ):
        assert piece in text
    assert "dt = 0 (continuous time)" in str(ds.dss(A_S, B_S, C_S, 0, E_S))


def test_repr_is_loadable_and_shows_e_and_dt():
    G = ds.dss(A_S, B_S, C_S, 0, E_S, name="P", inputs=["f"], dt=0.25)
    text = repr(G)
    assert "DescriptorStateSpace(" in text and "dt=0.25" in text
    H = eval(text, {"array": np.array, "DescriptorStateSpace": ds.DescriptorStateSpace})
    for a, b in zip(H._data(), G._data(), strict=True):
        np.testing.assert_array_equal(a, b)
    assert (H.name, H.input_labels, H.dt) == ("P", ["f"], 0.25)


def test_repr_formats_and_html():
    G = ds.DescriptorStateSpace(A_S, B_S, C_S, 0, E_S, name="P", repr_format="info")
    assert repr(G) == "<DescriptorStateSpace P: ['u[0]'] -> ['y[0]']>"
    html = ct.iosys_repr(G, format="latex")
    assert "E\\,\\dot x = A\\,x + B\\,u" in html and "E = \\left[" in html
    assert "&lt;DescriptorStateSpace P" in html
    Gd = ds.dss(A_S, B_S, C_S, 0, E_S, dt=True)
    assert "x[k+1]" in Gd._repr_html_()
    big = ds.dss(ct.rss(12, 1, 1))
    assert big._repr_html_() is None  # larger than statesp.latex_maxsize, as StateSpace


def test_poles_of_a_system_singular_at_the_threshold_in_its_units_are_refused():
    """The mass chain of the examples with its states and equations scaled over 1e+-5:
    accepted as regular (the regularity certificate of dss), but singular at the rank
    threshold in these units (normal rank 4 < 5 by the staircase): ``poles()`` returned an
    empty list, as if the system had no finite pole.  It now raises; balanced, the poles
    are those of the mass chain (reference: the example in its own units)."""
    import warnings

    from descriptor.exceptions import IllConditionedWarning, IllPosedError

    m = ds.load_example("mass-chain")
    dl = 1e5 ** np.linspace(-1, 1, 5)
    dr = 1e5 ** np.linspace(-1, 1, 5) * np.linspace(0.5, 2, 5)
    M = ds.dss(np.diag(dl) @ m.A @ np.diag(dr), np.diag(dl) @ m.B, m.C @ np.diag(dr), m.D,
               np.diag(dl) @ m.E @ np.diag(dr))  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        with pytest.raises(IllPosedError, match="balance"):
            M.poles()
        got = np.sort_complex(ds.balance(M).poles())
    assert np.allclose(got, np.sort_complex(m.poles()), rtol=1e-10)
