"""Tests of descriptor.convert: dss(StateSpace / TransferFunction), to_ss, to_tf.

References: exact sympy transfer functions (polynomial part by exact polynomial division),
python-control's own evaluation of TransferFunction objects (Horner), and constructed
pencils of known Weierstrass structure.
"""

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
from descriptor.exceptions import IllConditionedWarning, IllPosedError, ImpulsiveSystemError

s = ct.tf("s")
PTS = np.array([0.4 + 1.3j, -2.2 + 0.7j, 3j, 1.7 - 0.2j, 0.25])


def poly_part(g):
    """Exact polynomial part of a rational function (coefficients, highest first)."""
    num, den = sp.fraction(sp.cancel(g))
    q, _ = sp.div(sp.Poly(num, S), sp.Poly(den, S))
    return [float(c) for c in q.all_coeffs()]


def values(G, pts=PTS):
    return np.moveaxis(np.asarray(G(pts, squeeze=False)), -1, 0)


def tf_poly_part(T, i=0, j=0):
    q, _ = np.polydiv(np.asarray(T.num_array[i, j], float), np.asarray(T.den_array[i, j], float))
    return np.trim_zeros(q, "f")


G_S = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])  # G(s) = s


# ---------------------------------------------------------------------- dss(...)
def test_dss_of_statespace_is_exact_with_identity_e():
    P = ct.ss([[-1, 2], [0, -3]], [[1], [1]], [[1, 0]], [[0.5]], name="P", inputs="r", dt=0)
    G = ds.dss(P)
    for a, b in ((G.A, P.A), (G.B, P.B), (G.C, P.C), (G.D, P.D), (G.E, np.eye(2))):
        np.testing.assert_array_equal(a, b)
    assert G.name == "P$converted" and G.input_labels == ["r"]
    assert G.state_labels == P.state_labels and G.dt == P.dt
    Pd = ct.ss([[0.5]], [[1]], [[1]], [[0]], dt=0.1)
    assert ds.dss(Pd).dt == 0.1
    static = ds.dss(ct.ss([], [], [], [[2.0, 3.0]]))
    assert static.nstates == 0 and static.dt is None and static.shape == (1, 2)


def test_dss_copy_and_overrides():
    G = ds.dss(G_S, name="G")
    H = ds.dss(G, outputs=["v"])
    assert H.name == "G" and H.output_labels == ["v"]
    np.testing.assert_array_equal(H.E, G.E)
    assert ds.dss(G, dt=0.5).dt == 0.5


@pytest.mark.parametrize(
    "T, nstates",
    [
        (s, 2),  # minimal: one chain of length 2
        (s**2 + 1, 3),
        ((s**3 + 1) / (s + 2), 4),  # 1 finite state + chain of length 3
        (s * (s + 1) / (s + 3), 3),
        (ct.tf([2.0], [1.0]), 0),
        (1 / (s**2 + 2 * s + 5), 2),
    ],
)
def test_dss_of_siso_transfer_functions(T, nstates):
    G = ds.dss(T)
    assert G.nstates == nstates
    np.testing.assert_allclose(values(G), values(T), rtol=1e-12, atol=1e-12)
    # exact sympy check of the realization itself
    g = exact_tf(G.A, G.E, G.B, G.C, G.D)[0, 0] if G.nstates else sp.nsimplify(G.D[0, 0])
    num = sp.Poly([sp.nsimplify(c) for c in T.num_array[0, 0]], S).as_expr()
    den = sp.Poly([sp.nsimplify(c) for c in T.den_array[0, 0]], S).as_expr()
    assert sp.simplify(g - num / den) == 0


def test_dss_of_mimo_improper_transfer_function():
    T = ct.tf(
        [[[1, 0, 0], [1]], [[1, 2], [3, 1, 0]]],
        [[[1], [1, 1]], [[1, 3], [1]]],
        inputs=["a", "b"],
        outputs=["y", "z"],
        name="T",
    )
    G = ds.dss(T)
    np.testing.assert_allclose(values(G), values(T), rtol=1e-12)
    assert G.input_labels == ["a", "b"] and G.output_labels == ["y", "z"]
    assert G.name == "T$converted"
    # two proper states; chains: column degrees (2, 2) -> 3 + 3, row degrees (2, 2) -> 3 + 3
    assert G.nstates == 2 + 6


def test_dss_of_wide_polynomial_uses_the_cheaper_chains():
    T = ct.tf([[[1, 0, 0], [1, 0], [2, 0]]], [[[1], [1], [1]]])  # [s^2, s, 2 s]: 1 x 3
    G = ds.dss(T)
    assert G.nstates == 3  # one row chain instead of 3 + 2 + 2 column states
    np.testing.assert_allclose(values(G), values(T), rtol=1e-12)


def test_dss_of_discrete_improper_transfer_function():
    z = ct.tf("z")
    T = (z**2 + 0.5) / (z - 0.2)
    G = ds.dss(T)
    assert G.dt is True
    pts = np.exp(1j * np.array([0.1, 1.0, 2.0]))
    np.testing.assert_allclose(G(pts), T(pts), rtol=1e-12)


# ---------------------------------------------------------------------- to_ss
def test_to_ss_round_trip_of_statespace_is_exact():
    P = ct.rss(5, 2, 3, strictly_proper=False)
    Q = ds.dss(P).to_ss()
    for a, b in ((Q.A, P.A), (Q.B, P.B), (Q.C, P.C), (Q.D, P.D)):
        np.testing.assert_array_equal(a, b)


def test_to_ss_nonsingular_e():
    E = np.array([[2.0, 1], [0, 4]])
    G = ds.dss([[-1, 0], [1, -2]], [[1], [0]], [[1, 1]], [[0]], E)
    P = ds.to_ss(G)
    assert P.nstates == 2
    np.testing.assert_allclose(values(P), values(G), rtol=1e-13)


def test_to_ss_index_one_exact():
    # x2 algebraic: 0 = x1 - 2 x2 + u, y = x1 + x2; reference by sympy
    A = [[-1, 1], [1, -2]]
    E = [[1, 0], [0, 0]]
    B, C, D = [[1], [1]], [[1, 1]], [[0]]
    G = ds.dss(A, B, C, D, E)
    P = G.to_ss()
    assert isinstance(P, ct.StateSpace) and P.nstates == 1
    g = exact_tf(A, E, B, C, D)[0, 0]
    ref = np.array([complex(g.subs(S, z)) for z in PTS])
    np.testing.assert_allclose(values(P)[:, 0, 0], ref, rtol=1e-13)
    np.testing.assert_allclose(P.poles(), [-0.5], rtol=1e-13)


@pytest.mark.parametrize("seed", range(5))
def test_to_ss_index_one_rotated(seed):
    rng = np.random.default_rng(seed)
    nf, na, m, p = 3, 2, 2, 2
    n = nf + na
    A0 = sla.block_diag(np.diag(rng.uniform(-3, -0.5, nf)), np.eye(na))
    E0 = sla.block_diag(np.eye(nf), np.zeros((na, na)))
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    G = ds.dss(
        U @ A0 @ V,
        rng.standard_normal((n, m)),
        rng.standard_normal((p, n)),
        rng.standard_normal((p, m)),
        U @ E0 @ V,
    )
    P = ds.to_ss(G)
    assert P.nstates == nf
    np.testing.assert_allclose(values(P), values(G), rtol=1e-10, atol=1e-12)


def index2_proper(uncontrollable=True):
    """Finite pole -1 and a Jordan block of size 2 at infinity that B or C does not reach.

    ``G = 1/(s + 1) + 0.5`` exactly (sympy checks it below).
    """
    A = np.diag([-1.0, 1, 1])
    E = np.array([[1.0, 0, 0], [0, 0, 1], [0, 0, 0]])
    if uncontrollable:
        B, C = np.array([[1.0], [0], [0]]), np.array([[1.0, 1, 1]])
    else:
        B, C = np.array([[1.0], [1], [1]]), np.array([[1.0, 0, 0]])
    return A, B, C, np.array([[0.5]]), E


@pytest.mark.parametrize("uncontrollable", [True, False])
@pytest.mark.parametrize("seed", [None, 1, 2])
def test_to_ss_index_two_with_proper_transfer_function(uncontrollable, seed):
    A, B, C, D, E = index2_proper(uncontrollable)
    assert sp.simplify(exact_tf(A, E, B, C, D)[0, 0] - (1 / (S + 1) + sp.Rational(1, 2))) == 0
    if seed is not None:
        rng = np.random.default_rng(seed)
        U, V = orthogonal(rng, 3), orthogonal(rng, 3)
        A, B, C, E = U @ A @ V, U @ B, C @ V, U @ E @ V
    G = ds.dss(A, B, C, D, E)
    assert ds.pencil_structure(G.A, G.E).index == 2
    P = G.to_ss()
    assert P.nstates == 1
    np.testing.assert_allclose(values(P)[:, 0, 0], 1 / (PTS + 1) + 0.5, rtol=1e-12)


def test_to_ss_rejects_impulsive_systems():
    with pytest.raises(ImpulsiveSystemError, match="polynomial part of degree 1"):
        G_S.to_ss()
    chain = ds.dss(np.eye(3), [[0], [0], [-1]], [[1, 0, 0]], 0, np.eye(3, k=1))
    with pytest.raises(ImpulsiveSystemError, match="degree 2"):
        ds.to_ss(chain + ct.tf([1], [1, 1]))


def test_sb10jd_drops_the_polynomial_part_but_to_ss_does_not():
    # the claim of the python-control note: slycot.sb10jd returns a zero system for G = s
    from slycot import sb10jd

    A, B, C, D = sb10jd(
        2, 1, 1, G_S.A.copy(), G_S.B.copy(), G_S.C.copy(), G_S.D.copy(), G_S.E.copy()
    )
    P = ct.ss(A, B, C, D)
    assert abs(P(2j)) < 1e-12  # sb10jd: G(2j) = 0 instead of 2j
    with pytest.raises(ImpulsiveSystemError):
        G_S.to_ss()


def test_to_ss_of_index_one_matches_sb10jd():
    # the python-control note: SVD elimination agrees with SLICOT SB10JD for index <= 1
    from slycot import sb10jd

    rng = np.random.default_rng(3)
    n, r = 6, 4
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    A0 = rng.standard_normal((n, n))
    A0[r:, r:] += 3 * np.eye(n - r)
    E0 = np.diag([1.0, 2, 3, 4, 0, 0])
    A, E = U @ A0 @ V, U @ E0 @ V
    B, C, D = rng.standard_normal((n, 2)), rng.standard_normal((2, n)), rng.standard_normal((2, 2))
    P = ds.dss(A, B, C, D, E).to_ss()
    Q = ct.ss(*sb10jd(n, 2, 2, A.copy(), B.copy(), C.copy(), D.copy(), E.copy()))
    assert P.nstates == Q.nstates == r
    VP, VQ = values(P), values(Q)
    assert np.max(np.abs(VP - VQ)) <= 1e-12 * np.max(np.abs(VQ))


# ---------------------------------------------------------------------- to_tf
def test_to_tf_of_g_equals_s():
    T = G_S.to_tf()
    assert isinstance(T, ct.TransferFunction)
    np.testing.assert_allclose(tf_poly_part(T), [1.0, 0.0], atol=1e-14)
    np.testing.assert_allclose(values(T), values(G_S), rtol=1e-14)


@pytest.mark.parametrize("k", [2, 3, 4])
def test_to_tf_of_nilpotent_chains(k):
    # index k + 1 chain realizes s^k (exact: (sN - I)^{-1} = -sum s^j N^j)
    n = k + 1
    B = np.zeros((n, 1))
    B[-1, 0] = -1.0
    C = np.zeros((1, n))
    C[0, 0] = 1.0
    G = ds.dss(np.eye(n), B, C, 0, np.eye(n, k=1))
    assert sp.simplify(exact_tf(G.A, G.E, G.B, G.C, G.D)[0, 0] - S**k) == 0
    want = np.zeros(k + 1)
    want[0] = 1.0
    np.testing.assert_allclose(tf_poly_part(G.to_tf()), want, atol=1e-12)


def test_to_tf_polynomial_part_matches_exact_division():
    # index-3 infinite part coupled to a finite pole: exact reference by sympy
    A = [[-2, 1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    E = [[1, 0, 1, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]]
    B, C, D = [[1], [0], [1], [-1]], [[1, 1, 0, 2]], [[1]]
    g = exact_tf(A, E, B, C, D)[0, 0]
    T = ds.dss(A, B, C, D, E).to_tf()
    np.testing.assert_allclose(tf_poly_part(T), poly_part(g), rtol=1e-10, atol=1e-12)
    ref = np.array([complex(g.subs(S, z)) for z in PTS])
    np.testing.assert_allclose(values(T)[:, 0, 0], ref, rtol=1e-11)


def test_to_tf_mimo_round_trip():
    T = ct.tf([[[1, 0, 0], [1]], [[1, 2], [3, 1, 0]]], [[[1], [1, 1]], [[1, 3], [1]]])
    T2 = ds.dss(T).to_tf()
    np.testing.assert_allclose(values(T2), values(T), rtol=1e-11)
    np.testing.assert_allclose(tf_poly_part(T2, 0, 0), [1, 0, 0], atol=1e-10)
    np.testing.assert_allclose(tf_poly_part(T2, 1, 1), [3, 1, 0], atol=1e-10)


def test_to_tf_of_index_one_and_names():
    G = ds.dss(
        [[-1, 1], [1, -2]],
        [[1], [1]],
        [[1, 1]],
        [[0]],
        [[1, 0], [0, 0]],
        name="G",
        inputs=["u"],
        outputs=["y"],
        dt=0,
    )
    T = ds.to_tf(G)
    assert T.name == "G$converted" and T.input_labels == ["u"] and T.output_labels == ["y"]
    np.testing.assert_allclose(values(T), values(G), rtol=1e-13)
    P = ds.to_ss(G)
    assert P.name == "G$converted" and P.input_labels == ["u"]


def test_conversions_keep_discrete_timebase():
    G = ds.dss([[0.5, 0], [0, 1]], [[1], [1]], [[1, 1]], [[0]], [[1, 0], [0, 0]], dt=0.2)
    assert ds.to_ss(G).dt == 0.2 and ds.to_tf(G).dt == 0.2
    Gi = ds.dss(ct.tf([1, 0, 1], [1], dt=0.2))  # improper in z
    assert Gi.to_tf().dt == 0.2


def test_static_conversions():
    G = ds.dss([], [], [], [[1.0, 2.0]], [])
    assert ds.to_ss(G).nstates == 0
    np.testing.assert_allclose(ds.to_tf(G)(1j), [[1.0, 2.0]])


def structured(rng, nf, blocks, m, p):
    N = np.zeros((sum(blocks), sum(blocks)))
    k = 0
    for b in blocks:
        N[k : k + b, k : k + b] = np.eye(b, k=1)
        k += b
    ni = N.shape[0]
    n = nf + ni
    J = np.diag(rng.uniform(-3, 1, nf))
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    A = U @ sla.block_diag(J, np.eye(ni)) @ V
    E = U @ sla.block_diag(np.eye(nf), N) @ V
    return ds.dss(
        A, rng.standard_normal((n, m)), rng.standard_normal((p, n)), rng.standard_normal((p, m)), E
    )


@given(st.integers(0, 2**31 - 1))
def test_to_tf_equals_the_system_property(seed):
    rng = np.random.default_rng(seed)
    nf = int(rng.integers(0, 4))
    blocks = tuple(int(b) for b in rng.integers(1, 4, size=int(rng.integers(1, 3))))
    m, p = (int(v) for v in rng.integers(1, 3, size=2))
    G = structured(rng, nf, blocks, m, p)
    T = G.to_tf()
    ref = values(G, PTS[:4])
    got = values(T, PTS[:4])
    assert np.max(np.abs(got - ref)) <= 1e-8 * (1 + np.max(np.abs(ref)))
    # improper exactly when a Jordan block of size >= 2 is reached (generic B, C)
    if max(blocks) >= 2:
        with pytest.raises(ImpulsiveSystemError):
            G.to_ss()
    else:
        P = G.to_ss()
        assert P.nstates == nf
        np.testing.assert_allclose(values(P, PTS[:4]), ref, rtol=1e-8, atol=1e-10)


# ---------------------------------------------------------------------- hidden improper systems
EPS = float(np.finfo(float).eps)


def unimodular(rng, n, spread, factors):
    """Integer matrix of determinant +-1: products of permuted unit triangular factors.

    Its inverse is an integer matrix too, so ``P0 (.) Q0`` keeps integer data exact in
    floating point while ``cond(P0) cond(Q0)`` grows with ``spread`` and ``factors``.
    """
    P = np.eye(n)
    for _ in range(factors):
        L = np.tril(rng.integers(-spread, spread + 1, (n, n)), -1) + np.eye(n)
        U = np.triu(rng.integers(-spread, spread + 1, (n, n)), 1) + np.eye(n)
        P = np.eye(n)[rng.permutation(n)] @ L @ U @ P
    return P


def hidden_weierstrass_system(rng, spread, factors, m, p):
    """Exact integer system ``E = P0 diag(I, N) Q0``, ``A = P0 diag(J, I) Q0``,
    ``B = P0 b``, ``C = c Q0`` with a random Weierstrass structure (constructed pencil of
    known structure, as ``sympy-hidden-weierstrass-9-illcond`` of tests/verification).

    Chains are randomly made impulse-uncontrollable (``b`` reaches only the head) or
    impulse-unobservable (``c`` sees only the tail).  Returns the data, the exact transfer
    matrix ``G(s) = cf (sI - J)^{-1} bf - sum_k s^k ci N^k bi`` as a function, the exact
    polynomial degree of every entry and ``cond(P0) cond(Q0)``.
    """
    nf = int(rng.integers(0, 4))
    blocks = [int(h) for h in rng.integers(1, 4, size=int(rng.integers(1, 4)))]
    ni = sum(blocks)
    n = nf + ni
    N = sla.block_diag(*[np.eye(h, k=1) for h in blocks])
    J = np.diag(rng.integers(-3, 2, nf).astype(float))
    for k in range(nf - 1):  # random Jordan couplings: defective eigenvalues when equal
        J[k, k + 1] = float(rng.integers(0, 2))
    b = rng.integers(-2, 3, (n, m)).astype(float)
    c = rng.integers(-2, 3, (p, n)).astype(float)
    k = nf
    for h in blocks:
        mode = rng.integers(0, 4)
        if mode == 1:
            b[k + 1 : k + h] = 0.0
        elif mode == 2:
            c[:, k : k + h - 1] = 0.0
        k += h
    P0, Q0 = unimodular(rng, n, spread, factors), unimodular(rng, n, spread, factors)
    E = P0 @ sla.block_diag(np.eye(nf), N) @ Q0
    A = P0 @ sla.block_diag(J, np.eye(ni)) @ Q0
    B, C, D = P0 @ b, c @ Q0, rng.integers(-1, 2, (p, m)).astype(float)
    M = [-(c[:, nf:] @ np.linalg.matrix_power(N, k) @ b[nf:]) for k in range(ni)]

    def G(z):
        out = D + sum(Mk * z**k for k, Mk in enumerate(M))
        if nf:
            out = out + c[:, :nf] @ np.linalg.solve(z * np.eye(nf) - J, b[:nf])
        return out

    degrees = np.zeros((p, m), dtype=int)
    for k in range(1, ni):
        degrees[M[k] != 0] = k
    G_inf = D + M[0]  # the value at infinity when the polynomial part vanishes
    return (A, B, C, D, E), G, degrees, G_inf, np.linalg.cond(P0) * np.linalg.cond(Q0)


def relative_degree(T, i, j):
    num = np.trim_zeros(np.asarray(T.num_array[i, j], float), "f")
    den = np.trim_zeros(np.asarray(T.den_array[i, j], float), "f")
    return len(num) - len(den)


@given(st.integers(0, 2**31 - 1), st.sampled_from([(1, 1), (2, 1), (1, 2), (2, 2)]))
def test_hidden_improper_systems_convert_exactly_or_raise(seed, factors):
    """Never a dropped polynomial part: the exact degree of every entry is known.

    cond(P0) cond(Q0) ranges up to about 1e10 (the verification case
    sympy-hidden-weierstrass-9-illcond has 8e9).  to_tf keeps every polynomial term of the
    exact G (an entry's relative degree is at least its exact polynomial degree) and is
    accurate to 1e3 eps cond(P0) cond(Q0); to_ss raises for every improper G, and for a
    proper G returns it with D = G(inf) unless the data are ill-conditioned (cond > 1e6),
    where a rank decision at rounding level may judge it improper (raise, never drop).
    """
    rng = np.random.default_rng(seed)
    m, p = (int(v) for v in rng.integers(1, 3, size=2))
    data, G, degrees, G_inf, cond = hidden_weierstrass_system(rng, *factors, m, p)
    if cond > 1e10:
        return
    sys = ds.dss(*data)
    tol = 1e3 * EPS * cond
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", IllConditionedWarning)
            T = sys.to_tf()
    except IllPosedError:
        assert cond > 1e6
        with pytest.raises((IllPosedError, ImpulsiveSystemError)):
            sys.to_ss()
        return
    for i in range(p):
        for j in range(m):
            if degrees[i, j] > 0:
                assert relative_degree(T, i, j) >= degrees[i, j]
    for z in PTS[:3]:
        ref = G(z)
        got = np.asarray(T(z)).reshape(p, m)
        assert np.max(np.abs(got - ref)) <= tol * max(1.0, np.max(np.abs(ref)))
    if degrees.max() > 0:
        with pytest.raises((ImpulsiveSystemError, IllPosedError)):
            sys.to_ss()
        return
    try:
        P = sys.to_ss()
    except ImpulsiveSystemError:
        assert cond > 1e6
        return
    for z in PTS[:3]:
        ref = G(z)
        got = np.asarray(P(z)).reshape(p, m)
        assert np.max(np.abs(got - ref)) <= tol * max(1.0, np.max(np.abs(ref)))
    np.testing.assert_allclose(np.asarray(P.D), G_inf, atol=tol * max(1.0, np.abs(G_inf).max()))


def test_verification_illcond_case_exact_coefficients():
    """tests/verification sympy-hidden-weierstrass-9-illcond (cond(P0) cond(Q0) = 8e9):
    G = -s^2 - s - 1 + 1/(s + 1) exactly (sympy, in tests/verification/data); to_tf keeps
    the polynomial part and to_ss refuses the system."""
    import json
    from pathlib import Path

    path = Path(__file__).parents[1] / "verification" / "data" / "sympy_exact.json"
    model = json.loads(path.read_text())["models"]["hidden-weierstrass-9-illcond"]
    G = ds.dss(*(np.array(model[k], float) for k in "ABCDE"))
    with pytest.raises(ImpulsiveSystemError, match="degree 2"):
        G.to_ss()
    T = G.to_tf()
    z = PTS
    ref = -(z**2) - z - 1 + 1 / (z + 1)
    np.testing.assert_allclose(values(T)[:, 0, 0], ref, rtol=1e-8)
    np.testing.assert_allclose(tf_poly_part(T), [-1.0, -1.0, -1.0], rtol=1e-8)


@pytest.mark.parametrize("improper", [True, False])
def test_decisions_do_not_depend_on_the_units_of_inputs_and_outputs(improper):
    """G -> 1e12 G / 1e-9: B and C are scaled (by powers of two) to the norm of (A, E)
    before any rank decision, so the structure found is the same and G scales exactly."""
    A, B, C, D, E = index2_proper(uncontrollable=True)
    if improper:
        B = np.array([[1.0], [0.0], [-1.0]])  # reaches the chain that C sees: G = s + ...
    rng = np.random.default_rng(7)
    U, V = orthogonal(rng, 3), orthogonal(rng, 3)
    A, B, C, E = U @ A @ V, U @ B, C @ V, U @ E @ V
    G1 = ds.dss(A, B, C, D, E)
    G2 = ds.dss(A, 1e12 * B, 1e-9 * C, 1e3 * D, E)
    if improper:
        for G in (G1, G2):
            with pytest.raises(ImpulsiveSystemError, match="degree 1"):
                G.to_ss()
    else:
        P1, P2 = G1.to_ss(), G2.to_ss()
        assert P1.nstates == P2.nstates == 1
        np.testing.assert_allclose(values(P2), 1e3 * values(P1), rtol=1e-12)
    T1, T2 = G1.to_tf(), G2.to_tf()
    assert relative_degree(T1, 0, 0) == relative_degree(T2, 0, 0) == (1 if improper else 0)
    np.testing.assert_allclose(values(T2), 1e3 * values(T1), rtol=1e-12)


@given(st.integers(0, 2**31 - 1))
def test_to_ss_raises_exactly_when_is_proper_says_improper(seed):
    """Random Weierstrass structures hidden by orthogonal transformations, chains randomly
    unreachable or unobservable (exact degree known from the canonical data): is_proper
    and to_ss decide exactly the properness of the exact G, and to_ss names its degree."""
    rng = np.random.default_rng(seed)
    nf = int(rng.integers(0, 4))
    blocks = [int(h) for h in rng.integers(1, 4, size=int(rng.integers(1, 3)))]
    m, p = (int(v) for v in rng.integers(1, 3, size=2))
    ni = sum(blocks)
    n = nf + ni
    N = sla.block_diag(*[np.eye(h, k=1) for h in blocks])
    b, c = rng.standard_normal((n, m)), rng.standard_normal((p, n))
    k = nf
    for h in blocks:
        mode = rng.integers(0, 3)
        if mode == 1:
            b[k + 1 : k + h] = 0.0  # only the head of the chain is reached: no impulse
        elif mode == 2:
            c[:, k : k + h - 1] = 0.0  # only the tail is seen
        k += h
    degree = max(
        [j for j in range(1, ni) if np.any(c[:, nf:] @ np.linalg.matrix_power(N, j) @ b[nf:] != 0)],
        default=0,
    )
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    J = np.diag(rng.uniform(-3, 1, nf))
    G = ds.dss(
        U @ sla.block_diag(J, np.eye(ni)) @ V,
        U @ b,
        c @ V,
        rng.standard_normal((p, m)),
        U @ sla.block_diag(np.eye(nf), N) @ V,
    )
    assert ds.is_proper(G) is (degree == 0)
    if degree == 0:
        P = G.to_ss()
        assert P.nstates == nf
        np.testing.assert_allclose(values(P), values(G), rtol=1e-8, atol=1e-10)
    else:
        with pytest.raises(ImpulsiveSystemError, match=f"degree {degree} "):
            G.to_ss()


def near_threshold_system(rng, family):
    """A system of one of four constructed families, with the exact degree of its
    polynomial part and a flag saying that the data determine it at the default threshold.

    ``integer``: :func:`hidden_weierstrass_system` with 1 to 3 unimodular factors of spread
    1 to 3 (``cond(P0) cond(Q0)`` up to about 1e18; determined up to 1e15).  ``weight``:
    :func:`chain_seen_with_weight` with ``eps`` from 1e-16 to 1e-8, orthogonally hidden
    (about the threshold; determined above 1e-10).  ``long_chain``: a chain of order
    ``h`` (3 to 5) seen through ``c = (delta, 1, ..., 1)``, ``G = -sum_k (delta + h - 1 - k)
    s^k``, ``delta`` from 1e-12 to 1e-2 (its top coefficient ``-delta`` is determined above
    1e-9).  ``mimo_chain``: 2 or 3 chains of orders 2 to 4 whose heads the 2 or 3 outputs
    see with weights from 1e-9 to 1, integer ``b``, ``c`` (exact degree by sympy)."""
    if family == "integer":
        spread, factors = int(rng.integers(1, 4)), int(rng.integers(1, 4))
        m, p = (int(v) for v in rng.integers(1, 3, size=2))
        data, _, degrees, _, cond = hidden_weierstrass_system(rng, spread, factors, m, p)
        return data, int(degrees.max()), cond <= 1e15
    if family == "weight":
        eps = 10.0 ** rng.uniform(-16, -8)
        G = chain_seen_with_weight(eps)
        U, V = orthogonal(rng, 3), orthogonal(rng, 3)
        return (U @ G.A @ V, U @ G.B, G.C @ V, G.D, U @ G.E @ V), 1, eps > 1e-10
    if family == "long_chain":
        h, delta = int(rng.integers(3, 6)), 10.0 ** rng.uniform(-12, -2)
        c = np.ones((1, h))
        c[0, 0] = delta
        U, V = orthogonal(rng, h), orthogonal(rng, h)
        data = (U @ V, U @ np.ones((h, 1)), c @ V, np.zeros((1, 1)), U @ np.eye(h, k=1) @ V)
        return data, h - 1, delta > 1e-9
    blocks = [int(h) for h in rng.integers(2, 5, size=int(rng.integers(2, 4)))]
    n, m = sum(blocks), int(rng.integers(2, 4))
    N = sla.block_diag(*[np.eye(h, k=1) for h in blocks])
    b, c = rng.integers(-2, 3, (n, m)).astype(float), rng.integers(-2, 3, (m, n)).astype(float)
    heads = np.cumsum([0] + blocks[:-1])
    c[:, heads] *= 10.0 ** rng.uniform(-9, 0, size=len(blocks))
    Ns, bs = sp.Matrix(N.astype(int)), sp.Matrix(b.astype(int))
    cs = sp.Matrix([[sp.Rational(float(x)) for x in row] for row in c])
    degree = max([k for k in range(1, n) if any(x != 0 for x in cs * Ns**k * bs)], default=0)
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    return (U @ V, U @ b, c @ V, np.zeros((m, m)), U @ N @ V), degree, False


@given(
    st.integers(0, 2**31 - 1), st.sampled_from(["integer", "weight", "long_chain", "mimo_chain"])
)
def test_is_proper_exactly_when_to_ss_succeeds(seed, family):
    """One decision: on hidden systems near and beyond the rank threshold (see
    near_threshold_system), is_proper(sys) is True exactly when to_ss succeeds, both raise
    the same error where the data do not determine the answer (IllPosedError, or
    SingularPencilError at the threshold of the problem when dss accepted the pencil at its
    own), infinite_pole_structure reports the same properness with the degree to_ss names,
    and no polynomial part that the data determine is judged proper."""
    rng = np.random.default_rng(seed)
    data, degree, determined = near_threshold_system(rng, family)
    try:
        G = ds.dss(*data)
    except ds.SingularPencilError:  # singular at the tolerance of dss (cond ~ 1/eps)
        return
    try:
        proper = ds.is_proper(G)
    except (IllPosedError, ds.SingularPencilError) as exc:  # not determined at the threshold
        with pytest.raises(type(exc)):
            G.to_ss()
        with pytest.raises(type(exc)):
            ds.infinite_pole_structure(G)
        return
    ips = ds.infinite_pole_structure(G)
    assert ips.proper is proper
    if proper:
        P = G.to_ss()
        assert P.ninputs == G.ninputs and P.noutputs == G.noutputs
    else:
        with pytest.raises(ImpulsiveSystemError, match=f"degree {ips.polynomial_degree} "):
            G.to_ss()
    if determined and degree > 0:
        assert not proper and ips.polynomial_degree >= degree


def test_each_entry_keeps_its_own_polynomial_degree():
    """G = [[s^2 + 1, 1/(s + 1)], [s, 2]] hidden by orthogonal transformations: the
    improper entries of to_tf have relative degrees exactly 2 and 1, the proper ones no
    polynomial term (relative degree <= 0, value at infinity 0 and 2 to rounding)."""
    T = ct.tf([[[1, 0, 1], [1]], [[1, 0], [2]]], [[[1], [1, 1]], [[1], [1]]])
    G = ds.dss(T)
    rng = np.random.default_rng(4)
    n = G.nstates
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    H = ds.dss(U @ G.A @ V, U @ G.B, G.C @ V, G.D, U @ G.E @ V)
    T2 = H.to_tf()
    assert relative_degree(T2, 0, 0) == 2 and relative_degree(T2, 1, 0) == 1
    assert relative_degree(T2, 0, 1) <= 0 and relative_degree(T2, 1, 1) <= 0
    far = np.asarray(T2(1e6))  # the proper entries at s = 1e6: 1/(1e6 + 1) and 2
    assert abs(far[0, 1]) <= 2e-6 and abs(far[1, 1] - 2.0) <= 1e-9
    np.testing.assert_allclose(values(T2), values(T), rtol=1e-10, atol=1e-12)


def chain_seen_with_weight(eps):
    """G(s) = 1/(s + 1) + eps s: a finite state and a chain of length 2 (G = s) whose head
    the output sees with weight eps (exact: (sE - A)^{-1} of the chain, as G_S)."""
    A = np.diag([-1.0, 1.0, 1.0])
    E = np.zeros((3, 3))
    E[0, 0] = E[1, 2] = 1.0
    B = np.array([[1.0], [0.0], [-1.0]])
    C = np.array([[1.0, eps, 0.0]])
    return ds.dss(A, B, C, 0, E)


def test_a_polynomial_term_at_the_threshold_is_reported_not_dropped():
    """With atol = 1e-10 the weight 3e-10 is within DECISION_MARGIN of the threshold: to_ss
    raises and says so, to_tf keeps the term (3e-10 s) and warns; a weight of 1e-12 is
    below the threshold (the system is within the tolerance of a proper one)."""
    G = chain_seen_with_weight(3e-10)
    with pytest.raises(ImpulsiveSystemError, match="within a factor 10 of its rank threshold"):
        G.to_ss(atol=1e-10)
    with pytest.warns(IllConditionedWarning, match="close to the rank threshold"):
        T = G.to_tf(atol=1e-10)
    np.testing.assert_allclose(tf_poly_part(T), [3e-10, 0.0], rtol=1e-6, atol=1e-14)
    z = PTS
    np.testing.assert_allclose(values(T)[:, 0, 0], 1 / (z + 1) + 3e-10 * z, rtol=1e-12)
    P = chain_seen_with_weight(1e-12).to_ss(atol=1e-10)
    np.testing.assert_allclose(values(P)[:, 0, 0], 1 / (z + 1), rtol=1e-11)


def test_finite_eigenvalues_too_close_to_infinity_are_refused():
    """A finite eigenvalue 1/delta = 1e8 coupled to a chain of length 2 at infinity: their
    separation Dif ~ delta^2 = 1e-16 is below the threshold (atol = 1e-10), so a
    perturbation within the tolerance changes the proper/polynomial split arbitrarily;
    with atol below Dif the split is trusted and G = (s^2 - 5e7 s + 1e8)/(s - 1e8) (sympy)."""
    delta = 1e-8
    A = np.eye(3)
    A[0, 1] = 0.5
    E = np.zeros((3, 3))
    E[0, 0], E[1, 2] = delta, 1.0
    G = ds.dss(A, [[1.0], [0.0], [-1.0]], [[1.0, 1.0, 0.0]], 0, E)
    for convert in (ds.to_tf, ds.to_ss):
        with pytest.raises(IllPosedError, match="not separated at the rank threshold"):
            convert(G, atol=1e-10)
    T = G.to_tf(atol=1e-20)
    z = PTS
    ref = (z**2 - 5e7 * z + 1e8) / (z - 1e8)
    np.testing.assert_allclose(values(T)[:, 0, 0], ref, rtol=1e-7)


def test_systems_without_inputs_or_outputs():
    """An empty transfer matrix: to_ss gives a StateSpace without states (python-control
    0.10 cannot store states without inputs or outputs), to_tf a clear DimensionError
    (no empty TransferFunction), also for a higher-index pencil."""
    A, _, _, _, E = index2_proper()
    n = A.shape[0]
    for m, p in ((0, 2), (2, 0), (0, 0)):
        G = ds.dss(A, np.ones((n, m)), np.ones((p, n)), np.zeros((p, m)), E)
        P = G.to_ss()
        assert (P.nstates, P.ninputs, P.noutputs) == (0, m, p)
        with pytest.raises(ds.DimensionError, match="transfer matrix is empty"):
            G.to_tf()


@pytest.mark.parametrize("delta", [1e-4, 1e-6, 1e-8])
def test_small_markov_parameter_of_a_long_chain_is_kept(delta):
    """A chain of order 3 (N = shift, Ai = I) with b = (1, 1, 1), c = (delta, 1, 1):
    G = -(2 + delta) - (1 + delta) s - delta s^2 exactly (the Markov parameters c N^k b).
    The last pivot of the observability staircase is of order delta^3, below the threshold
    for delta <= 4e-5, but no perturbation within the tolerance removes -delta s^2: to_tf
    keeps it and to_ss refuses the system."""
    rng = np.random.default_rng(0)
    U, V = orthogonal(rng, 3), orthogonal(rng, 3)
    b, c = np.ones((3, 1)), np.array([[delta, 1.0, 1.0]])
    G = ds.dss(U @ V, U @ b, c @ V, 0, U @ np.eye(3, k=1) @ V)
    T = G.to_tf()
    np.testing.assert_allclose(
        tf_poly_part(T), [-delta, -(1 + delta), -(2 + delta)], rtol=1e-8, atol=1e-13
    )
    with pytest.raises(ImpulsiveSystemError, match="degree 2"):
        G.to_ss()


# ------------------------------------------------ to_tf: exact zeros stay exact


def test_to_tf_keeps_an_integrator_at_the_origin_and_the_gain_margin_infinite():
    """New-user reproducer: ``(2 + 0.5 s) / (s (s + 1))`` (closed form; python-control's
    ``stability_margins(tf([0.5, 2], [1, 1, 0]))`` has an infinite gain margin).  Before,
    the denominator was ``[1, 1, -5.55e-17]`` and the gain margin ``2.8e-17``."""
    s = ct.tf("s")
    L = ds.dss(2 + 0.5 * s) * ct.tf(1, [1, 1, 0])
    T = ds.to_tf(L)
    den = np.asarray(T.den[0][0], dtype=float)
    num = np.trim_zeros(np.asarray(T.num[0][0], dtype=float), "f")
    np.testing.assert_allclose(den / den[0], [1.0, 1.0, 0.0], rtol=1e-12, atol=0)
    assert den[-1] == 0.0  # exactly: the pole at the origin is structural
    np.testing.assert_allclose(num / den[0], [0.5, 2.0], rtol=1e-12)
    assert ds.stability_margins(L)[0] == np.inf
    assert ct.stability_margins(ct.tf([0.5, 2], [1, 1, 0]))[0] == np.inf


@pytest.mark.parametrize("a", [1e-9, 1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9])
def test_to_tf_keeps_a_small_genuine_pole_in_every_time_unit(a):
    """``1 / ((s + 1)(s + 1e-9))`` in seconds (closed form), in the time unit ``a``
    (``(a A, a B, C, D, E)``: denominator ``s^2 + a (1 + 1e-9) s + 1e-9 a^2``), given as
    a transfer function and as a descriptor realization with an algebraic state: the pole
    at ``1e-9`` is far above the rounding level of the polynomial's own scale and must not
    be flushed; the integrator's pole at 0 stays exactly 0 in every unit."""
    G = ds.dss(ct.tf(1, [1, 1 + 1e-9, 1e-9]))
    He = ds.dss([[-1, 0, 0], [0, -1e-9, 0], [0, 0, 1]], [[1], [1], [0]], [[1, 1, 1]], 0,
                np.diag([1.0, 1, 0]))  # fmt: skip  # 1/(s+1) + 1/(s+1e-9) - 0
    for H, want in ((G, [1.0, 1 + 1e-9, 1e-9]), (He, [1.0, 1 + 1e-9, 1e-9])):
        Ha = ds.dss(a * H.A, a * H.B, H.C, H.D, H.E)
        den = np.asarray(ds.to_tf(Ha).den[0][0], dtype=float)
        np.testing.assert_allclose(den / den[0] / a ** np.arange(3), want, rtol=1e-6)
    s = ct.tf("s")
    Li = ds.dss(2 + 0.5 * s) * ct.tf(1, [1, 1, 0])
    La = ds.dss(a * Li.A, a * Li.B, Li.C, Li.D, Li.E)
    den = np.asarray(ds.to_tf(La).den[0][0], dtype=float)
    assert den[-1] == 0.0
    np.testing.assert_allclose(den[:2] / den[0] / a ** np.arange(2), [1.0, 1.0], rtol=1e-12)


def test_to_tf_keeps_a_slow_pole_next_to_a_fast_one():
    """``1 / ((s + 1e6)(s + 1e-9))`` (closed form): the constant coefficient ``1e-3`` is
    ``1e-15`` of the polynomial's scale in the time unit of its state matrix, computed to
    about 7 digits; a flush threshold of the rank tolerance (``100 n eps``) or of a few
    ``eps`` zeroed it and made the slow pole an integrator."""
    G = ds.dss(ct.tf(1, np.polymul([1, 1e6], [1, 1e-9])))
    den = np.asarray(ds.to_tf(G).den[0][0], dtype=float)
    np.testing.assert_allclose(den / den[0], [1.0, 1e6 + 1e-9, 1e-3], rtol=1e-5)


@pytest.mark.parametrize("a", [1e-3, 1.0, 1e3])
def test_to_tf_keeps_the_coefficients_of_spread_poles(a):
    """Poles spread over 4 and 9 decades (reported by a review of the flush): the low
    coefficients of the denominator are products of many poles, far below ``rho^k`` but
    far above their rounding; a threshold relative to ``rho^k`` zeroed them (DC gain NaN,
    an integrator in a stable system).  Reference: ``np.poly`` of the poles (exact to
    rounding), the DC gain ``sum 1 / |p|``."""
    p = -np.logspace(-1, 3, 10) * a
    G = ds.dss(np.diag(p), np.ones((10, 1)), np.ones((1, 10)), [[0.0]], np.eye(10))
    T = ds.to_tf(G)
    num, den = T.num_array[0, 0], T.den_array[0, 0]
    np.testing.assert_allclose(den / den[0], np.poly(p), rtol=1e-9)
    assert ct.dcgain(ct.tf(num, den)) == pytest.approx(np.sum(-1 / p), rel=1e-9)
    q = np.array([-1e-3, -1.0, -1e3, -1e6]) * a
    H = ds.dss(np.diag(q), np.ones((4, 1)), np.ones((1, 4)), 0, np.eye(4))
    d = np.asarray(ds.to_tf(H).den[0][0], dtype=float)
    assert d[-1] / d[0] == pytest.approx(np.prod(-q), rel=1e-6)
