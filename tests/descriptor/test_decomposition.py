"""Additive decompositions (descriptor.additive_decomposition).

References: transfer matrices built from known parts (``G = P1 + P2`` with the parts' poles
known by construction), hidden by random orthogonal transformations; ``G1 + G2 = G`` by
direct evaluation at random points; the poles of each part against the constructed ones.
"""

import control as ct
import numpy as np
import pytest
from _references import orthogonal

import descriptor as ds
from descriptor.exceptions import ArgumentError, IllPosedError

s = ct.tf("s")
PTS = np.array([0.3 + 1.2j, -0.4 + 0.5j, 2.5j])


def hidden(G, seed):
    rng = np.random.default_rng(seed)
    n = G.nstates
    Q, Z = orthogonal(rng, n), orthogonal(rng, n)
    A, B, C, D, E = (np.asarray(M) for M in G._data())
    return ds.dss(Q @ A @ Z, Q @ B, C @ Z, D, Q @ E @ Z, dt=G.dt)


def sums_to(G1, G2, G, pts=PTS):
    a = G1(pts, squeeze=False) + G2(pts, squeeze=False)
    b = G(pts, squeeze=False)
    return float(np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))) < 1e-10


@pytest.mark.parametrize("seed", range(3))
def test_finite_infinite(seed):
    P = (s + 3) / ((s + 1) * (s - 2)) + s**2 + 2 * s + 4
    G = hidden(ds.dss(P), seed)
    G1, G2, rep = ds.additive_decomposition(G, report=True)
    assert sums_to(G1, G2, G)
    np.testing.assert_allclose(np.sort(G1.poles().real), [-1.0, 2.0], atol=1e-10)
    assert G2.poles().size == 0 and not G2.is_proper()
    assert G1.is_proper() and np.all(np.asarray(G1.D) == 0)
    assert abs(complex(G1(1e6))) < 1e-5  # strictly proper
    assert rep.orders == (2, G.nstates - 2) and rep.separation > 0
    assert rep.mismatch <= 1e3 and rep.sylvester_residual < 1e-13


@pytest.mark.parametrize("seed", range(3))
def test_stable_unstable_continuous(seed):
    P = 1 / (s + 1) + 2 / (s + 4) + 1 / (s - 0.5) + s
    G = hidden(ds.dss(P), seed)
    G1, G2 = ds.additive_decomposition(G, "stable-unstable")
    assert sums_to(G1, G2, G)
    np.testing.assert_allclose(np.sort(G1.poles().real), [-4.0, -1.0], atol=1e-10)
    np.testing.assert_allclose(G2.poles().real, [0.5], atol=1e-10)
    assert G1.is_proper() and not G2.is_proper()  # the infinite poles go with G2


def test_stable_unstable_with_alpha_and_mimo():
    P = ds.append(ds.dss(1 / (s + 1)), ds.dss(1 / (s + 3) + s))
    G1, G2 = ds.additive_decomposition(P, "stable-unstable", alpha=-2.0)
    assert sums_to(G1, G2, P)
    np.testing.assert_allclose(G1.poles().real, [-3.0], atol=1e-12)
    np.testing.assert_allclose(G2.poles().real, [-1.0], atol=1e-12)


def test_stable_unstable_discrete():
    G = ds.sample_system(ds.dss(1 / (s + 1) + 1 / (s - 1)), 0.2)
    G1, G2 = ds.additive_decomposition(G, "stable-unstable")
    z = np.exp(0.3j) * np.array([0.5, 1.5, 2.0])
    assert sums_to(G1, G2, G, z)
    np.testing.assert_allclose(np.abs(G1.poles()), [np.exp(-0.2)], rtol=1e-12)
    np.testing.assert_allclose(np.abs(G2.poles()), [np.exp(0.2)], rtol=1e-12)


def test_all_on_one_side():
    G = ds.dss(1 / (s + 1))
    G1, G2 = ds.additive_decomposition(G)
    assert G1.nstates == 1 and G2.nstates == 0 and sums_to(G1, G2, G)
    G1, G2 = ds.additive_decomposition(ds.dss(s + 1))
    assert G1.nstates == 0 and sums_to(G1, G2, ds.dss(s + 1))


def test_not_separated_is_ill_posed():
    # eigenvalues -1e-15 and +1e-15 (alpha = 0 between them), strongly coupled
    A = np.array([[-1e-15, 1.0], [0.0, 1e-15]])
    G = ds.dss(A, [[0.0], [1.0]], [[1.0, 0.0]], 0, np.eye(2))
    with pytest.raises(IllPosedError, match="not separated"):
        ds.additive_decomposition(G, "stable-unstable")


def test_bad_arguments():
    G = ds.dss(1 / (s + 1))
    with pytest.raises(ArgumentError, match="kind"):
        ds.additive_decomposition(G, "left-right")
    with pytest.raises(ArgumentError, match="alpha"):
        ds.additive_decomposition(G, "stable-unstable", alpha="x")
    Gd = ds.sample_system(G, 0.1)
    with pytest.raises(ArgumentError, match="radius"):
        ds.additive_decomposition(Gd, "stable-unstable", alpha=-1.0)
