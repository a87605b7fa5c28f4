"""Tests of descriptor.interconnect: +, -, *, /, feedback, series, parallel, append, inv.

References: exact sympy transfer functions of small integer systems (the operation is
applied to the exact rational functions), and the operands evaluated separately at random
complex points and combined with numpy (an independent route to the same value).
"""

import control as ct
import numpy as np
import pytest
import sympy as sp
from _references import S, exact_tf

import descriptor as ds
from descriptor.exceptions import (
    ArgumentError,
    DimensionError,
    NotInvertibleError,
    SingularPencilError,
    TimebaseError,
    UnsupportedOperationError,
)

s_tf = ct.tf("s")
PTS = np.array([0.4 + 1.3j, -2.2 + 0.7j, 3j, 1.7 - 0.2j])


def values(G, pts=PTS):
    """(k, p, m) values of a system (any LTI) or a sympy matrix at the points."""
    if isinstance(G, sp.MatrixBase):
        f = sp.lambdify(S, G, "numpy")
        return np.array([np.array(f(z), dtype=complex) for z in pts])
    out = np.asarray(G(pts, squeeze=False))
    return np.moveaxis(out, -1, 0)


def naive(G, pts=PTS):
    A, B, C, D, E = G.A, G.B, G.C, G.D, G.E
    return np.array([C @ np.linalg.solve(z * E - A, B) + D for z in pts])


# G(s) = s (task statement) and an index-3 chain G(s) = s^2
G_S = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])
G_S2 = ds.dss(np.eye(3), [[0], [0], [-1]], [[1, 0, 0]], 0, np.eye(3, k=1))
# index 1, finite pole -1, feedthrough through the algebraic part: 1/(s+1) + 1
G_1 = ds.dss([[-1, 0], [0, 1]], [[1], [1]], [[1, -1]], 0, [[1, 0], [0, 0]])


def mimo(seed, n=4, m=2, p=2, rank_e=2):
    rng = np.random.default_rng(seed)
    E = rng.standard_normal((n, rank_e)) @ rng.standard_normal((rank_e, n))
    return ds.dss(
        rng.standard_normal((n, n)),
        rng.standard_normal((n, m)),
        rng.standard_normal((p, n)),
        rng.standard_normal((p, m)),
        E,
    )


def test_reference_systems_are_what_they_claim():
    assert sp.simplify(exact_tf(G_S.A, G_S.E, G_S.B, G_S.C, G_S.D)[0, 0] - S) == 0
    assert sp.simplify(exact_tf(G_S2.A, G_S2.E, G_S2.B, G_S2.C, G_S2.D)[0, 0] - S**2) == 0
    g1 = exact_tf(G_1.A, G_1.E, G_1.B, G_1.C, G_1.D)[0, 0]
    assert sp.simplify(g1 - (1 / (S + 1) + 1)) == 0


# ---------------------------------------------------------------------- sums and products
@pytest.mark.parametrize("op", ["add", "sub", "mul"])
def test_binary_operations_exact(op):
    f = {"add": lambda a, b: a + b, "sub": lambda a, b: a - b, "mul": lambda a, b: a * b}[op]
    result = f(G_S, G_1)
    g = f(S, 1 / (S + 1) + 1)
    assert isinstance(result, ds.DescriptorStateSpace)
    np.testing.assert_allclose(
        values(result)[:, 0, 0], [complex(g.subs(S, z)) for z in PTS], rtol=1e-12
    )
    np.testing.assert_allclose(values(result), naive(result), rtol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_mimo_products_and_sums_against_operand_values(seed):
    G1, G2 = mimo(seed), mimo(seed + 100)
    V1, V2 = values(G1), values(G2)
    np.testing.assert_allclose(values(G1 * G2), V1 @ V2, rtol=1e-9)
    np.testing.assert_allclose(values(G1 + G2), V1 + V2, rtol=1e-9)
    np.testing.assert_allclose(values(G1 - G2), V1 - V2, rtol=1e-9)
    np.testing.assert_allclose(values(-G1), -V1, rtol=1e-12)
    # dimensions: (p1 x m1) (p2 x m2), state count of the realizations
    assert (G1 * G2).nstates == G1.nstates + G2.nstates


def test_siso_broadcasting_follows_python_control():
    M = mimo(5, m=3, p=2)
    VM = values(M)
    g = values(G_1)[:, 0, 0]
    np.testing.assert_allclose(values(G_1 + M), g[:, None, None] + VM, rtol=1e-10)
    np.testing.assert_allclose(values(M - G_1), VM - g[:, None, None], rtol=1e-10)
    np.testing.assert_allclose(values(G_1 * M), g[:, None, None] * VM, rtol=1e-10)
    np.testing.assert_allclose(values(M * G_1), VM * g[:, None, None], rtol=1e-10)
    assert (G_1 + M).nstates == G_1.nstates + M.nstates  # broadcast without copies
    # a SISO system times a gain matrix: g K realized with min(rows, cols) copies of g
    K = np.arange(6.0).reshape(3, 2)
    GK = G_1 * K
    assert GK.shape == (3, 2) and GK.nstates == 2 * G_1.nstates
    np.testing.assert_allclose(values(GK), g[:, None, None] * K, rtol=1e-12)
    KG = K * G_1
    np.testing.assert_allclose(values(KG), g[:, None, None] * K, rtol=1e-12)


def test_scalars_and_arrays_on_either_side():
    g = values(G_S)[:, 0, 0]
    for k in (2, 2.5, np.float64(-1.5), np.int64(3)):
        np.testing.assert_allclose(values(k * G_S)[:, 0, 0], k * g, rtol=1e-14)
        np.testing.assert_allclose(values(G_S * k)[:, 0, 0], k * g, rtol=1e-14)
        np.testing.assert_allclose(values(k + G_S)[:, 0, 0], k + g, rtol=1e-14)
        np.testing.assert_allclose(values(G_S - k)[:, 0, 0], g - k, rtol=1e-14)
        np.testing.assert_allclose(values(k - G_S)[:, 0, 0], k - g, rtol=1e-14)
    M = mimo(1)
    K = np.array([[1.0, 2.0], [0.0, -1.0]])
    np.testing.assert_allclose(values(K @ np.eye(2) * M), K @ values(M), rtol=1e-10)
    np.testing.assert_allclose(values(M * K), values(M) @ K, rtol=1e-10)
    np.testing.assert_allclose(values(M + K), values(M) + K, rtol=1e-10)
    np.testing.assert_allclose(values(K - M), K - values(M), rtol=1e-10)
    np.testing.assert_allclose(values(2.0 * M), 2.0 * values(M), rtol=1e-12)


def test_dimension_mismatch():
    with pytest.raises(DimensionError, match=r"cannot add systems of shapes"):
        mimo(1, p=2, m=2) + mimo(2, p=3, m=2)
    with pytest.raises(DimensionError, match="the left factor has 2 inputs, the right factor 3"):
        mimo(1) * mimo(2, p=3)
    with pytest.raises(DimensionError, match="cannot add"):
        mimo(1) + np.ones((3, 3))


def test_mixing_timebases():
    Gd = ds.dss([[0.5]], [[1]], [[1]], [[0]], [[1]], dt=0.1)
    with pytest.raises(TimebaseError, match="cannot interconnect systems with timebases"):
        G_1 + Gd
    with pytest.raises(TimebaseError, match="dt=0 and dt=0.1"):
        ds.feedback(G_1, Gd)
    with pytest.raises(TimebaseError):
        Gd * ct.tf([1], [1, 1])
    assert (Gd * ds.dss(ct.tf([1], [1, 0.2], True))).dt == 0.1  # True adopts 0.1
    assert (2.0 * Gd).dt == 0.1 and (Gd + np.ones((1, 1))).dt == 0.1  # gains: dt None


def test_unsupported_operand_types():
    with pytest.raises(TypeError):
        G_S + "a"
    with pytest.raises(TypeError):
        G_S * [1, 2]
    with pytest.raises(ArgumentError, match="sys2 must be a DescriptorStateSpace"):
        ds.feedback(G_S, "loop")


def test_series_parallel_append_negate():
    P = ct.tf([1], [1, 2])
    g, p = values(G_S)[:, 0, 0], values(P)[:, 0, 0]
    for series in (ds.series, ct.series):
        H = series(P, G_S)  # P first: G_S * P
        assert isinstance(H, ds.DescriptorStateSpace)
        np.testing.assert_allclose(values(H)[:, 0, 0], g * p, rtol=1e-12)
    for parallel in (ds.parallel, ct.parallel):
        H = parallel(G_S, P, 1.0)
        np.testing.assert_allclose(values(H)[:, 0, 0], g + p + 1, rtol=1e-12)
    H = ds.append(G_S, P, 3.0, name="blk")
    assert H.shape == (3, 3) and H.name == "blk"
    V = values(H)
    np.testing.assert_allclose(V[:, 0, 0], g, rtol=1e-12)
    np.testing.assert_allclose(V[:, 1, 1], p, rtol=1e-12)
    np.testing.assert_allclose(V[:, 2, 2], 3.0)
    np.testing.assert_allclose(V[:, 0, 1], 0, atol=0)
    np.testing.assert_allclose(values(ds.negate(G_S))[:, 0, 0], -g)
    np.testing.assert_allclose(values(G_S.append(P)), values(H)[:, :2, :2], rtol=1e-12)
    assert isinstance(ds.series(P, P), ds.DescriptorStateSpace)  # always descriptor
    with pytest.raises(ArgumentError, match="at least one system"):
        ds.series()
    for combine in (ds.parallel, ds.append):
        with pytest.raises(ArgumentError, match="at least one system"):
            combine()
        with pytest.raises(ArgumentError, match=f"every operand of {combine.__name__}"):
            combine(G_S, "x")
    with pytest.raises(ArgumentError, match="every operand of series"):
        ds.series(G_S, None)
    with pytest.raises(TimebaseError):
        ds.parallel(G_S, ct.tf([1], [1, 2], 0.1))
    N = ds.negate(P, name="minus P")
    assert N.name == "minus P" and N.nstates == 1
    np.testing.assert_allclose(values(N)[:, 0, 0], -p, rtol=1e-12)
    with pytest.raises(ArgumentError, match="sys must be"):
        ds.negate("P")


# ---------------------------------------------------------------------- indexing
def test_indexing_keeps_matrices_and_names():
    M = ds.dss(mimo(3, m=3, p=2), inputs=["a", "b", "c"], outputs=["y", "z"], name="M")
    V = values(M)
    sub = M[1, 0]
    assert sub.shape == (1, 1) and sub.name == "M$indexed"
    assert sub.input_labels == ["a"] and sub.output_labels == ["z"]
    np.testing.assert_array_equal(sub.E, M.E)
    np.testing.assert_allclose(values(sub)[:, 0, 0], V[:, 1, 0], rtol=1e-12)
    sl = M[:, 1:]
    assert sl.input_labels == ["b", "c"]
    np.testing.assert_allclose(values(sl), V[:, :, 1:], rtol=1e-12)
    named = M["z", ["c", "a"]]
    np.testing.assert_allclose(values(named), V[:, 1:2, [2, 0]], rtol=1e-12)
    with pytest.raises(ArgumentError, match="pair"):
        M[0]


# ---------------------------------------------------------------------- feedback
def test_feedback_matches_python_control_for_e_identity():
    P = ct.rss(4, 2, 2, strictly_proper=False)
    K = ct.rss(3, 2, 2, strictly_proper=False)
    for sign in (-1, 1):
        want = ct.feedback(P, K, sign=sign)
        for got in (
            ds.feedback(P, K, sign=sign),
            ds.dss(P).feedback(K, sign),
            ct.feedback(ds.dss(P), K, sign=sign),
        ):
            assert isinstance(got, ds.DescriptorStateSpace)
            np.testing.assert_allclose(values(got), values(want), rtol=1e-8, atol=1e-10)


def test_feedback_either_argument_order():
    P = ct.tf([1], [1, 1])
    g, p = values(G_S)[:, 0, 0], values(P)[:, 0, 0]
    np.testing.assert_allclose(values(ds.feedback(P, G_S))[:, 0, 0], p / (1 + p * g), rtol=1e-12)
    np.testing.assert_allclose(values(ds.feedback(G_S, P))[:, 0, 0], g / (1 + g * p), rtol=1e-12)
    np.testing.assert_allclose(values(ds.feedback(G_S))[:, 0, 0], g / (1 + g), rtol=1e-12)
    np.testing.assert_allclose(
        values(ds.feedback(2.0, G_S, sign=1))[:, 0, 0], 2 / (1 - 2 * g), rtol=1e-12
    )


def test_python_control_nonlinear_path_names_the_descriptor_function():
    """control.feedback(StateSpace, DescriptorStateSpace) and control.interconnect fall back
    to python-control's nonlinear interconnection, which would ignore E: a typed error that
    names ds.feedback (and still an AttributeError, so hasattr behaves as before)."""
    P = ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])
    with pytest.raises(UnsupportedOperationError, match="descriptor.feedback"):
        ct.feedback(P, G_S)
    with pytest.raises(UnsupportedOperationError, match="ignore E"):
        ct.interconnect([G_S, P], inplist=["u[0]"], outlist=["y[0]"])
    assert not hasattr(G_S, "params")
    with pytest.raises(AttributeError):
        _ = G_S.params


def test_feedback_with_singular_loop_feedthrough_exact():
    # G1 = 1 + 1/(s+1) (D1 = 1), G2 = -1 (D2 = -1), sign -1: I - sign D2 D1 = 0.
    # The closed loop G1 / (1 + G1 G2) = G1 / (1 - G1) = -(s + 2): improper.
    G1 = ds.dss(ct.tf([1, 2], [1, 1]))
    T = ds.feedback(G1, -1.0)
    g1 = (S + 2) / (S + 1)
    ref = sp.cancel(g1 / (1 + g1 * (-1)))
    assert sp.simplify(ref + S + 2) == 0
    np.testing.assert_allclose(values(T)[:, 0, 0], -(PTS + 2), rtol=1e-12)
    np.testing.assert_allclose(values(T), naive(T), rtol=1e-12)
    tf = ds.to_tf(T)
    np.testing.assert_allclose(
        np.asarray(tf.num_array[0, 0], float) / tf.den_array[0, 0][0], [-1, -2], atol=1e-12
    )


def test_feedback_with_singular_loop_mimo_both_forms():
    rng = np.random.default_rng(7)
    for m1, p1 in ((1, 2), (2, 1), (2, 2)):
        n1, n2 = 3, 2
        D1 = np.zeros((p1, m1))
        D1[0, 0] = 1.0
        D2 = np.zeros((m1, p1))
        D2[0, 0] = 1.0  # sign +1: I - D2 D1 is singular
        G1 = ds.dss(
            np.diag([-1.0, -2, -3]),
            rng.standard_normal((n1, m1)),
            rng.standard_normal((p1, n1)),
            D1,
            np.eye(n1),
        )
        G2 = ds.dss(
            np.diag([-4.0, -5]),
            rng.standard_normal((n2, p1)),
            rng.standard_normal((m1, n2)),
            D2,
            np.eye(n2),
        )
        assert np.linalg.matrix_rank(np.eye(m1) - D2 @ D1) < m1
        T = ds.feedback(G1, G2, sign=1)
        assert T.nstates == n1 + n2 + min(m1, p1)  # loop kept as algebraic states
        V1, V2 = values(G1), values(G2)
        want = np.linalg.solve(np.eye(p1) - V1 @ V2, V1)
        np.testing.assert_allclose(values(T), want, rtol=1e-8)


def test_feedback_not_well_posed():
    with pytest.raises(SingularPencilError, match="closed loop is not well-posed"):
        ds.feedback(1.0, 1.0, sign=1)
    # G1 = s, G2 = 1/s, sign +1: 1 - G2 G1 = 0 for all s although I - D2 D1 = I
    with pytest.raises(SingularPencilError, match="singular for every s") as info:
        ds.feedback(G_S, ct.tf([1], [1, 0]), sign=1)
    assert info.value.normal_rank is not None and info.value.normal_rank < info.value.size


def test_feedback_dimension_errors():
    with pytest.raises(DimensionError, match="sys2 with 2 inputs and 2 outputs"):
        ds.feedback(mimo(1), mimo(2, p=3, m=2))
    with pytest.raises(DimensionError, match="square forward path"):
        ds.feedback(mimo(1, p=3), 1.0)
    with pytest.raises(ArgumentError, match="sign must be a real number"):
        ds.feedback(G_S, 1.0, sign="-")


# ---------------------------------------------------------------------- inverse and division
def test_inverse_of_a_system_with_zero_feedthrough_exact():
    A, B, C, D, E = [[0, 1], [-2, -3]], [[0], [1]], [[1, 0]], [[0]], np.eye(2)
    G = ds.dss(A, B, C, D, E)
    assert sp.simplify(exact_tf(A, E, B, C, D)[0, 0] - 1 / (S**2 + 3 * S + 2)) == 0
    Gi = G.inv()
    np.testing.assert_allclose(values(Gi)[:, 0, 0], PTS**2 + 3 * PTS + 2, rtol=1e-12)
    tf = ds.to_tf(Gi)  # exactly the polynomial s^2 + 3 s + 2
    num = np.asarray(tf.num_array[0, 0], float) / tf.den_array[0, 0][0]
    np.testing.assert_allclose(num, [1, 3, 2], atol=1e-10)


def test_inverse_of_improper_and_mimo_singular_d():
    np.testing.assert_allclose(values(G_S.inv())[:, 0, 0], 1 / PTS, rtol=1e-12)
    np.testing.assert_allclose(values(G_S2**-1)[:, 0, 0], 1 / PTS**2, rtol=1e-12)
    M = mimo(11)
    M = ds.dss(M.A, M.B, M.C, np.array([[1.0, 0], [0, 0]]), M.E)  # singular D
    Mi = ds.inv(M)
    np.testing.assert_allclose(values(Mi), np.linalg.inv(values(M)), rtol=1e-8)
    np.testing.assert_allclose(
        values(M * Mi), np.broadcast_to(np.eye(2), (len(PTS), 2, 2)), atol=1e-8
    )
    # well-conditioned D: n-state realization
    P = ds.dss(ct.tf([1, 3], [1, 1]))
    assert P.inv().nstates == P.nstates
    np.testing.assert_allclose(values(P.inv())[:, 0, 0], (PTS + 1) / (PTS + 3), rtol=1e-12)


def test_not_invertible():
    with pytest.raises(NotInvertibleError, match="only a square transfer matrix"):
        mimo(1, p=3).inv()
    g = ct.tf([1], [1, 1])
    singular = ds.append(g, g) * np.ones((2, 2))  # [[g, g], [g, g]]: normal rank 1
    with pytest.raises(NotInvertibleError, match=r"normal rank is 1 < 2"):
        singular.inv()
    with pytest.raises(NotInvertibleError, match="not invertible"):
        ds.inv(0.0)
    with pytest.raises(NotInvertibleError):
        1 / (G_S - G_S)


def test_powers():
    np.testing.assert_allclose(values(G_S**3)[:, 0, 0], PTS**3, rtol=1e-12)
    np.testing.assert_allclose(values(G_S**0)[:, 0, 0], 1.0)
    np.testing.assert_allclose(values(G_1**-2)[:, 0, 0], (1 / (PTS + 1) + 1) ** -2, rtol=1e-12)
    with pytest.raises(ArgumentError, match="exponent must be an integer"):
        G_S**0.5
    with pytest.raises(DimensionError, match="square system"):
        mimo(1, p=3) ** 2


def test_division():
    g, g1 = values(G_S)[:, 0, 0], values(G_1)[:, 0, 0]
    np.testing.assert_allclose(values(G_1 / G_S)[:, 0, 0], g1 / g, rtol=1e-12)
    np.testing.assert_allclose(values(2 / G_S)[:, 0, 0], 2 / g, rtol=1e-12)
    np.testing.assert_allclose(values(G_S / 4)[:, 0, 0], g / 4, rtol=1e-14)
    np.testing.assert_allclose(values(np.array([[3.0]]) / G_1)[:, 0, 0], 3 / g1, rtol=1e-12)
    M = mimo(4)
    np.testing.assert_allclose(values(M / G_1), values(M) / g1[:, None, None], rtol=1e-9)
    # P C / (1 + P C) with state-space objects (an open python-control request)
    P, Cc = ct.ss(ct.tf([1], [1, 1, 0])), ct.ss(ct.tf([2, 1], [1, 3]))
    L = ds.dss(P) * Cc
    T = L / (1 + L)
    lv = values(P)[:, 0, 0] * values(Cc)[:, 0, 0]
    np.testing.assert_allclose(values(T)[:, 0, 0], lv / (1 + lv), rtol=1e-10)


def test_regularity_is_tested_only_where_it_can_fail(monkeypatch):
    """Sums, products, series, parallel, append, negation, indexing and conversions are
    regular by construction (block triangular pencils of regular blocks) and run no test;
    feedback and inv test their result once (the module documentation says which)."""
    import descriptor.interconnect as interconnect
    import descriptor.system as system

    G = mimo(1)  # built (and tested) before counting
    calls = []
    original = system.is_regular_pencil

    def counting(A, E, **kw):
        calls.append(A.shape[0])
        return original(A, E, **kw)

    monkeypatch.setattr(system, "is_regular_pencil", counting)
    monkeypatch.setattr(interconnect, "is_regular_pencil", counting)
    for build in (
        lambda: G * G + G - 2.0,
        lambda: ds.series(G, G, np.eye(2)),
        lambda: ds.parallel(G, G),
        lambda: ds.append(G, G_S, 1.0),
        lambda: -G[0, :],
        lambda: ds.dss(s_tf**2 / (s_tf + 1)) * G_S,
        lambda: G_S * ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]),
    ):
        build()
    assert calls == []
    ds.feedback(G, np.eye(2))
    assert len(calls) == 1
    ds.inv(G)
    assert len(calls) == 2
    with pytest.raises(SingularPencilError):
        ds.feedback(G_S, 1 / s_tf, sign=1)  # 1 - s * (1/s) = 0: not well-posed
