"""Minimal and irreducible realizations (descriptor.minimal_realization, ...).

References, each named at its test:

* SLICOT documentation example of TG01JD (doc/TG01JD.html, SLICOT-Reference): order 9 -> 7,
  eliminated eigenvalues per phase (0, 0, 2, 0);
* constructed systems of known minimal order: a minimal part (finite modes with E = I and
  nilpotent chains realizing s^(k-1)) padded with uncontrollable finite modes, unobservable
  infinite chains and non-dynamic modes, hidden by random orthogonal transformations;
* exact transfer matrices by sympy (``_references.exact_tf``) for small integer systems;
* python-control's ``minimal_realization`` (SLICOT TB01PD) on E = I systems.
"""

import warnings

import control as ct
import numpy as np
import pytest
import sympy as sp
from _references import S, exact_tf, orthogonal
from hypothesis import given, settings
from hypothesis import strategies as st

import descriptor as ds
from descriptor.exceptions import ArgumentError, IllConditionedWarning, SingularPencilError

s = ct.tf("s")
PTS = np.array([0.37 + 1.3j, -0.8 + 0.45j, 2.1j, 0.05 - 0.9j])


def close(G1, G2, pts=PTS, rtol=1e-9):
    a, b = G1(pts, squeeze=False), G2(pts, squeeze=False)
    return bool(np.max(np.abs(a - b)) <= rtol * max(1.0, np.max(np.abs(b))))


# ------------------------------------------------------------------ constructed systems
def padded_system(rng, nf, chains, n_unc, n_unobs_chain, n_nd, m, p, *, scales=(1, 1, 1)):
    """A system of known minimal order ``nf + sum(chains)``, padded and hidden.

    Minimal part: finite modes (E = I, random A, B, C), and one nilpotent chain of size k
    per entry of ``chains`` (E = shift, A = I, driven at its last state, seen at its
    first: it realizes c b^T s^(k-1)); at most min(m, p) chains, with independent b's and
    c's.  Padding: ``n_unc`` uncontrollable finite modes (B = 0, not driven by anything),
    an unobservable infinite chain of length ``n_unobs_chain`` (C = 0, influencing
    nothing), ``n_nd`` non-dynamic modes (E = 0, driven by the others, influencing only
    the output).  Hidden by random orthogonal Q, Z; then time, inputs and outputs scaled
    by ``scales = (t, b, c)``.
    """
    assert len(chains) <= min(m, p)
    blocks_A, blocks_E = [], []
    nmin = nf + sum(chains)
    # minimal part
    Af = rng.standard_normal((nf, nf)) - 0.5 * np.eye(nf)
    blocks_A.append(Af)
    blocks_E.append(np.eye(nf))
    for k in chains:
        blocks_A.append(np.eye(k))
        blocks_E.append(np.eye(k, k, 1))
    Bmin = np.zeros((nmin, m))
    Cmin = np.zeros((p, nmin))
    Bmin[:nf] = rng.standard_normal((nf, m))
    Cmin[:, :nf] = rng.standard_normal((p, nf))
    bs = orthogonal(rng, m)[: len(chains)] if chains else np.zeros((0, m))
    cs = orthogonal(rng, p)[:, : len(chains)] if chains else np.zeros((p, 0))
    off = nf
    for i, k in enumerate(chains):
        Bmin[off + k - 1] = bs[i]
        Cmin[:, off] = cs[:, i]
        Cmin[:, off : off + k] += 0.3 * rng.standard_normal((p, k))
        off += k
    # padding
    sizes = [nmin, n_unc, n_unobs_chain, n_nd]
    n = sum(sizes)
    A = np.zeros((n, n))
    E = np.zeros((n, n))
    B = np.zeros((n, m))
    C = np.zeros((p, n))
    i0, i1, i2, i3 = np.cumsum([0] + sizes[:-1])
    mn, un, oc, nd = (slice(a, a + b) for a, b in zip((i0, i1, i2, i3), sizes, strict=True))
    import scipy.linalg as sla

    A[mn, mn] = sla.block_diag(*blocks_A) if blocks_A else np.zeros((0, 0))
    E[mn, mn] = sla.block_diag(*blocks_E) if blocks_E else np.zeros((0, 0))
    B[mn], C[:, mn] = Bmin, Cmin
    # uncontrollable finite modes: influence the minimal part and the output
    A[un, un] = rng.standard_normal((n_unc, n_unc)) - 2 * np.eye(n_unc)
    E[un, un] = np.eye(n_unc)
    A[mn, un] = rng.standard_normal((nmin, n_unc))
    C[:, un] = rng.standard_normal((p, n_unc))
    # unobservable infinite chain: driven by the input and by the minimal part
    A[oc, oc] = np.eye(n_unobs_chain)
    E[oc, oc] = np.eye(n_unobs_chain, n_unobs_chain, 1)
    A[oc, mn] = rng.standard_normal((n_unobs_chain, nmin))
    B[oc] = rng.standard_normal((n_unobs_chain, m))
    # non-dynamic modes: driven by the minimal part and the input, seen only by the output
    A[nd, nd] = np.eye(n_nd) + 0.2 * rng.standard_normal((n_nd, n_nd))
    A[nd, mn] = rng.standard_normal((n_nd, nmin))
    B[nd] = rng.standard_normal((n_nd, m))
    C[:, nd] = rng.standard_normal((p, n_nd))
    D = rng.standard_normal((p, m))
    Q, Z = orthogonal(rng, n), orthogonal(rng, n)
    t, b, c = scales
    return ds.dss(Q @ A @ Z, Q @ B * b, C @ Z * c, D * b * c, Q @ E @ Z / t), nmin


@pytest.mark.parametrize("seed", range(6))
def test_padded_systems_come_back_at_the_minimal_order(seed):
    rng = np.random.default_rng(seed)
    G, nmin = padded_system(rng, 4, [3, 2], 3, 2, 2, 2, 2)
    Gm, rep = ds.minimal_realization(G, report=True)
    assert Gm.nstates == nmin == 9
    assert rep.order_in == G.nstates and rep.order == nmin
    assert sum(k for _, k in rep.removed) == G.nstates - nmin
    assert close(Gm, G)


def test_irreducible_keeps_nondynamic_modes():
    rng = np.random.default_rng(3)
    G, nmin = padded_system(rng, 3, [2], 0, 0, 0, 1, 1)
    # add a controllable and observable non-dynamic mode: G + 5 realized by E = 0
    H = ds.append(G, ds.dss([[-1.0]], [[1.0]], [[5.0]], 0, [[0.0]]))
    H = H[[0], [0]] + H[[1], [1]]  # parallel connection, one input
    Hi = ds.irreducible_realization(H)
    Hm = ds.minimal_realization(H)
    assert Hm.nstates == nmin
    assert Hi.nstates >= nmin
    assert close(Hi, H) and close(Hm, H)


# ------------------------------------------------------------------ the orders
def test_order_of_s_is_two():
    Gm = ds.minimal_realization(ds.dss(s))
    assert Gm.nstates == 2 and close(Gm, ds.dss(s))


def test_order_of_first_order_plus_derivative_is_three():
    G = ds.dss(1 / (s + 1) + s)
    # inflate: parallel with a zero system built from cancelling parts
    H = G + ds.dss(s) - ds.dss(s)
    Gm = ds.minimal_realization(H)
    assert H.nstates > 3 and Gm.nstates == 3 and close(Gm, G)


def test_static_gain_through_nondynamic_modes_goes_into_D():
    A = -np.eye(3)
    E = np.zeros((3, 3))
    B = np.array([[1.0], [2.0], [0.0]])
    C = np.array([[1.0, 1.0, 4.0]])
    G = ds.dss(A, B, C, 0.5, E)  # G = 0.5 + 1 + 2 = 3.5
    Gm = ds.minimal_realization(G)
    assert Gm.nstates == 0
    np.testing.assert_allclose(Gm.D, [[3.5]], rtol=1e-14)


@pytest.mark.parametrize("seed", range(3))
def test_G_times_inverse_is_a_static_identity(seed):
    rng = np.random.default_rng(seed)
    G, _ = padded_system(rng, 3, [2], 1, 0, 1, 2, 2)
    H = G * G.inv()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        Hm = ds.minimal_realization(H)
    assert Hm.nstates == 0
    np.testing.assert_allclose(Hm.D, np.eye(2), atol=1e-8)


def test_SISO_improper_inverse_product():
    G = ds.dss(1 / (s + 1) + s)
    Hm = ds.minimal_realization(G * G.inv())
    assert Hm.nstates == 0
    np.testing.assert_allclose(Hm.D, [[1.0]], atol=1e-10)


# ------------------------------------------------------------------ SLICOT TG01JD
def tg01jd_example():
    A = np.zeros((9, 9))
    A[0, :2] = [-2, -3]
    A[1, 0] = 1
    A[2, 2:4] = [-2, -3]
    A[3, 2] = 1
    for i in range(4, 9):
        A[i, i] = 1
    E = np.zeros((9, 9))
    for i in range(4):
        E[i, i] = 1
    E[5, 4] = E[7, 6] = E[8, 7] = 1
    B = np.array([[1, 0], [0, 0], [0, 1], [0, 0], [-1, 0], [0, 0], [0, -1], [0, 0], [0, 0]], float)
    C = np.array([[1, 0, 1, -3, 0, 1, 0, 2, 0], [0, 1, 1, 3, 0, 1, 0, 0, 1]], float)
    return A, E, B, C


def test_slicot_tg01jd_example():
    A, E, B, C = tg01jd_example()
    G = ds.dss(A, B, C, 0, E)
    Gi, rep = ds.irreducible_realization(G, report=True)
    assert Gi.nstates == 7  # "Order of reduced system = 7"
    assert [k for _, k in rep.removed] == [0, 0, 2, 0]  # phases 1-4
    assert close(Gi, G)
    assert ds.minimal_realization(G).nstates == 7


# ------------------------------------------------------------------ exact (sympy) cases
def test_exact_transfer_matrix_sympy():
    # integer system: G(s) = s + 1/(s+2) padded with an uncontrollable mode at -1 and a
    # non-dynamic unobservable mode
    A = np.array(
        [[1, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, -2, 0, 1], [0, 0, 0, 1, 0], [0, 0, 0, 0, -1]],
        float,
    )
    E = np.diag([0.0, 0, 1, 0, 1])
    E[0, 1] = 1
    B = np.array([[0], [-1], [1], [2], [0]], float)
    C = np.array([[1, 0, 1, 0, 3]], float)
    exact = exact_tf(A, E, B, C, np.zeros((1, 1)))[0, 0]
    assert sp.simplify(exact - (S + 1 / (S + 2))) == 0
    Gm = ds.minimal_realization(ds.dss(A, B, C, 0, E))
    assert Gm.nstates == 3
    f = sp.lambdify(S, exact)
    for z in PTS:
        assert abs(complex(Gm(z)) - complex(f(z))) < 1e-12 * abs(f(z))


# ------------------------------------------------------------------ python-control
@pytest.mark.parametrize("seed", range(4))
def test_same_order_as_python_control_on_state_space_systems(seed):
    rng = np.random.default_rng(100 + seed)
    n1, n2 = 5, 3
    # controllable-observable part plus an uncontrollable part, hidden (E = I)
    A = np.block(
        [
            [rng.standard_normal((n1, n1)), rng.standard_normal((n1, n2))],
            [np.zeros((n2, n1)), rng.standard_normal((n2, n2))],
        ]
    )
    B = np.vstack([rng.standard_normal((n1, 2)), np.zeros((n2, 2))])
    C = rng.standard_normal((2, n1 + n2))
    Q = orthogonal(rng, n1 + n2)
    P = ct.ss(Q @ A @ Q.T, Q @ B, C @ Q.T, 0)
    ref = ct.minimal_realization(P, verbose=False)
    Gm = ds.minimal_realization(ds.dss(P))
    assert Gm.nstates == ref.nstates == n1
    assert close(Gm, ds.dss(ref))


def test_control_minimal_realization_calls_minreal(capsys):
    G = ds.dss(1 / (s + 1) + s) + ds.dss(s) - ds.dss(s)
    Gm = ct.minimal_realization(G, verbose=False)
    assert isinstance(Gm, ds.DescriptorStateSpace) and Gm.nstates == 3
    assert G.minreal().nstates == 3


# ------------------------------------------------------------------ decisions and warnings
def test_report_records_every_decision():
    rng = np.random.default_rng(7)
    G, nmin = padded_system(rng, 3, [2], 2, 1, 1, 2, 2)
    Gm, rep = ds.minimal_realization(G, report=True)
    assert rep.decisions and all(d.threshold == rep.threshold for d in rep.decisions)
    assert all(d.smallest_kept > d.threshold >= d.largest_dropped for d in rep.decisions)
    assert rep.mismatch <= 100
    assert "->" in repr(rep) and "removed" in str(rep)


def test_weak_coupling_warns_with_the_states_concerned():
    # a mode reached through an input of size 1e-11: kept, within 1e3 of the threshold
    A = np.diag([-1.0, -2.0])
    B = np.array([[1.0], [1e-11]])
    C = np.array([[1.0, 1.0]])
    G = ds.dss(A, B, C, 0, np.eye(2))
    with pytest.warns(IllConditionedWarning, match="states concerned"):
        Gm, rep = ds.minimal_realization(G, report=True)
    assert rep.fragile


def test_verbose_prints(capsys):
    ds.minimal_realization(ds.dss(s), verbose=True)
    assert "order 2 -> 2" in capsys.readouterr().out


# ------------------------------------------------------------------ bad input
def test_singular_at_the_threshold_is_a_typed_error():
    G = ds.dss(np.diag([1.0, 1e-8]), [[1.0], [1.0]], [[1.0, 1.0]], 0, np.diag([1.0, 1e-9]))
    with pytest.raises(SingularPencilError, match="singular"):
        ds.minimal_realization(G, atol=1e-3)


def test_bad_tolerances():
    G = ds.dss(s)
    with pytest.raises(ArgumentError):
        ds.minimal_realization(G, tol=-1)
    with pytest.raises(ArgumentError):
        ds.minimal_realization(G, tol=1e-9, rtol=1e-9)
    with pytest.raises(ArgumentError):
        ds.minimal_realization("not a system")


def test_empty_and_discrete_systems():
    G = ds.dss(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)), [[1.0, 2.0]], np.zeros((0, 0)))
    assert ds.minimal_realization(G).nstates == 0
    Gd = ds.dss([[0.5, 0], [0, 0.2]], [[1.0], [0.0]], [[1.0, 1.0]], 0, np.eye(2), dt=0.1)
    Gm = ds.minimal_realization(Gd)
    assert Gm.nstates == 1 and Gm.dt == 0.1 and close(Gm, Gd)


# ------------------------------------------------------------------ property test
N_EXAMPLES = max(settings.default.max_examples // 5, 10)


@settings(max_examples=N_EXAMPLES)
@given(
    seed=st.integers(0, 2**31 - 1),
    nf=st.integers(0, 5),
    chains=st.lists(st.integers(2, 3), max_size=2),
    n_unc=st.integers(0, 3),
    n_unobs=st.integers(0, 2),
    n_nd=st.integers(0, 2),
    exps=st.tuples(st.integers(-6, 6), st.integers(-6, 6), st.integers(-6, 6)),
)
def test_property_padded_hidden_scaled(seed, nf, chains, n_unc, n_unobs, n_nd, exps):
    rng = np.random.default_rng(seed)
    m = p = 2
    scales = tuple(10.0**e for e in exps)
    G, nmin = padded_system(rng, nf, chains, n_unc, n_unobs, n_nd, m, p, scales=scales)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        Gm = ds.minimal_realization(G)
    assert Gm.nstates == nmin
    t = scales[0]
    pts = PTS * t  # points on the time scale of the system
    a, b = Gm(pts, squeeze=False), G(pts, squeeze=False)
    assert np.max(np.abs(a - b)) <= 1e-7 * max(np.max(np.abs(b)), 1e-300)


# ------------------------------------------------------------------ unreachable mixed blocks
def chain_part(k, m, rng):
    """Minimal ``(A, B, C)`` of order ``k`` (a multiple of ``m``), far from uncontrollable
    and unobservable: block lower bidiagonal ``A`` (sub-diagonal blocks ``3 I``, small
    diagonal blocks), ``B = [I; 0]``, ``C = [0, I]`` (the staircases have pivots 3)."""
    nb = k // m
    A = 3.0 * np.kron(np.eye(nb, k=-1), np.eye(m))
    for i in range(nb):
        blk = slice(i * m, (i + 1) * m)
        A[blk, blk] = 0.05 * rng.standard_normal((m, m)) - 0.1 * np.eye(m)
    B = np.zeros((k, m))
    B[:m] = np.eye(m)
    C = np.zeros((m, k))
    C[:, k - m :] = np.eye(m)
    return A, B, C


def unreachable_mixed_system(rng, nb, m, nu_f, chains):
    """A system of minimal order ``nb * m`` plus an unreachable block with ``nu_f`` finite
    eigenvalues and infinite ones (one nilpotent chain per entry of ``chains``, length 1 =
    a non-dynamic mode), constructed block upper triangular (``B2 = 0``, ``A21 = E21 =
    0``), the unreachable block coupled into the minimal part (``A12``, ``E12``), its
    finite part driving its infinite part, all of it seen by the output; hidden once by
    random orthogonal ``Q``, ``Z``.  Known minimal order: ``nb * m`` (every state of the
    unreachable block is uncontrollable at its eigenvalue, the minimal part is a chain
    with pivots 3)."""
    k = nb * m
    A1, B1, C1 = chain_part(k, m, rng)
    ni = sum(chains)
    nu = nu_f + ni
    n = k + nu
    A = np.zeros((n, n))
    E = np.zeros((n, n))
    A[:k, :k], E[:k, :k] = A1, np.eye(k)
    f, i = slice(k, k + nu_f), slice(k + nu_f, n)
    A[f, f] = rng.standard_normal((nu_f, nu_f)) / np.sqrt(max(nu_f, 1)) - 2 * np.eye(nu_f)
    E[f, f] = np.eye(nu_f)
    A[i, i] = np.eye(ni)
    off = k + nu_f
    for c in chains:
        E[off : off + c, off : off + c] = np.eye(c, k=1)
        off += c
    A[i, f] = rng.standard_normal((ni, nu_f)) / np.sqrt(max(nu_f, 1))
    A[:k, k:] = 0.3 * rng.standard_normal((k, nu)) / np.sqrt(max(nu, 1))
    E[:k, k:] = 0.3 * rng.standard_normal((k, nu)) / np.sqrt(max(nu, 1))
    B = np.vstack([B1, np.zeros((nu, m))])
    C = np.hstack([C1, rng.standard_normal((m, nu))])
    Q, Z = orthogonal(rng, n), orthogonal(rng, n)
    return ds.dss(Q @ A @ Z, Q @ B, C @ Z, 0, Q @ E @ Z), k


@pytest.mark.parametrize("seed", range(3))
def test_unreachable_block_with_finite_and_infinite_eigenvalues(seed):
    # the case of the former known limitation (order 72 = 48 + 24 with 5 infinite
    # eigenvalues in the unreachable block): the minimal order comes back, no warning
    rng = np.random.default_rng(seed)
    G, nmin = unreachable_mixed_system(rng, 12, 4, 19, [1, 1, 1, 2])
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        Gm, rep = ds.minimal_realization(G, report=True)
    assert Gm.nstates == nmin == 48
    removed = dict(rep.removed)
    assert removed["finite controllability"] == 19  # the finite part of the block
    assert removed["infinite controllability"] == 5  # its infinite part
    assert close(Gm, G, pts=PTS * 3, rtol=1e-8)


@settings(max_examples=N_EXAMPLES, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    nb=st.integers(1, 8),
    m=st.integers(1, 4),
    nu_f=st.integers(0, 20),
    chains=st.lists(st.integers(1, 3), max_size=6),
)
def test_property_unreachable_mixed_block(seed, nb, m, nu_f, chains):
    # sizes up to 32 + 20 + 18 = 70
    rng = np.random.default_rng(seed)
    G, nmin = unreachable_mixed_system(rng, nb, m, nu_f, chains)
    Gm = ds.minimal_realization(G)
    assert Gm.nstates == nmin
    assert close(Gm, G, pts=PTS * 3, rtol=1e-8)


# ------------------------------------------------------------------ report: kinds of modes
def every_kind_system():
    """Constructed (2 inputs, 2 outputs): minimal part 1/(s+1) (1 state); removed: one
    uncontrollable finite mode (-2), an uncontrollable impulsive chain (2 states), one
    unobservable finite mode (-3), an unobservable impulsive chain (2 states, driven by
    u2) and one non-dynamic mode (0 = x8 + u1, seen by y2)."""
    import scipy.linalg as sla

    A = sla.block_diag([[-1.0]], [[-2.0]], np.eye(2), [[-3.0]], np.eye(2), [[1.0]])
    E = sla.block_diag([[1.0]], [[1.0]], np.eye(2, k=1), [[1.0]], np.eye(2, k=1), [[0.0]])
    B = np.zeros((8, 2))
    B[0, 0] = B[4, 0] = B[7, 0] = 1.0
    B[6, 1] = 1.0
    C = np.zeros((2, 8))
    C[0, 0] = C[0, 1] = 1.0
    C[1, 2] = C[1, 3] = 1.0
    C[1, 7] = 2.0
    return A, E, B, C


@pytest.mark.parametrize("hidden", [False, True], ids=["block-diagonal", "hidden"])
def test_report_names_each_kind_of_removed_mode(hidden):
    A, E, B, C = every_kind_system()
    if hidden:
        rng = np.random.default_rng(1)
        Q, Z = orthogonal(rng, 8), orthogonal(rng, 8)
        A, E, B, C = Q @ A @ Z, Q @ E @ Z, Q @ B, C @ Z
    G = ds.dss(A, B, C, 0, E)
    Gm, rep = ds.minimal_realization(G, report=True)
    assert Gm.nstates == 1 and close(Gm, G)
    assert dict(rep.modes) == {
        "uncontrollable finite": 1,
        "uncontrollable infinite": 2,  # the chain: not "finite controllability"
        "unobservable finite": 1,
        "unobservable infinite": 2,
        "non-dynamic": 1,
    }
    text = str(rep)
    for line in (
        "uncontrollable finite modes    removed 1",
        "uncontrollable infinite modes  removed 2",
        "unobservable finite modes      removed 1",
        "unobservable infinite modes    removed 2",
        "non-dynamic modes              removed 1",
    ):
        assert line in text
    assert "controllability" not in text  # kinds of modes, not names of stages
    assert "uncontrollable infinite: 2" in repr(rep)


# ------------------------------------------------------------------ units
def unit_change(G, rng):
    """``G`` in other units: time by ``t``, each input and output by its own factor, the
    states and the equations by a common factor, all in 1e-6..1e6."""
    A, B, C, D, E = (np.array(M) for M in G._data())
    q, a, t = 10.0 ** rng.uniform(-6, 6, 3)
    u = 10.0 ** rng.uniform(-6, 6, B.shape[1])
    y = 10.0 ** rng.uniform(-6, 6, C.shape[0])
    return ds.dss(q * A * a, q * B * u, C * a / y[:, None], D * u / y[:, None], q * E * a / t)


@pytest.mark.parametrize("seed", range(8))
def test_units_do_not_change_the_decisions(seed):
    rng = np.random.default_rng(seed)
    G, nmin = padded_system(rng, 4, [3, 2], 3, 2, 2, 2, 2)
    Gs = unit_change(G, rng)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        Gm, rep = ds.minimal_realization(G, report=True)
        Gsm, reps = ds.minimal_realization(Gs, report=True)
    assert Gm.nstates == Gsm.nstates == nmin
    assert rep.removed == reps.removed and rep.modes == reps.modes
    assert [d.rank for d in rep.decisions] == [d.rank for d in reps.decisions]
    assert len(rep.fragile) == len(reps.fragile)
    # with a singular E the column blocks of the staircase are not unique (any basis of
    # {z : E z in the reached rows} will do), so the kept singular values after the first
    # step depend on rounding by O(1) factors: same ranks, values of the same size
    k1 = np.array([d.smallest_kept / d.threshold for d in rep.decisions if d.rank])
    k2 = np.array([d.smallest_kept / d.threshold for d in reps.decisions if d.rank])
    assert np.all((k2 / k1 > 0.1) & (k2 / k1 < 10))


@pytest.mark.parametrize("seed", range(8))
def test_units_do_not_change_the_singular_values_for_nonsingular_E(seed):
    # E nonsingular: every block of the staircase is unique, so are its singular values;
    # the scaled data of both copies are equal up to one factor and rounding (with
    # power-of-two scalings within a factor 2 of each other they differed by up to 2)
    rng = np.random.default_rng(seed)
    G, nmin = padded_system(rng, 6, [], 3, 0, 0, 2, 2)
    Gs = unit_change(G, rng)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        Gm, rep = ds.minimal_realization(G, report=True)
        Gsm, reps = ds.minimal_realization(Gs, report=True)
    # (a random part of order 6 with 2 inputs can be nearly uncontrollable: seed 1 keeps
    # sigma ~3x the threshold in both units, order 9 in both)
    assert Gm.nstates == Gsm.nstates
    assert [d.rank for d in rep.decisions] == [d.rank for d in reps.decisions]
    assert len(rep.fragile) == len(reps.fragile)
    # up to the first fragile decision (after it the blocks depend on rounding)
    first = next((i for i, d in enumerate(rep.decisions) if d.fragile), len(rep.decisions))
    k1 = np.array([d.smallest_kept / d.threshold for d in rep.decisions[:first] if d.rank])
    k2 = np.array([d.smallest_kept / d.threshold for d in reps.decisions[:first] if d.rank])
    assert k1.size >= 3
    np.testing.assert_allclose(k2, k1, rtol=1e-6)


@pytest.mark.parametrize("seed", range(4))
def test_units_do_not_change_the_warning(seed):
    # the reviewer's case: a clean system (no decision near the threshold) does not warn
    # in any units; a weakly coupled one (kept sigma ~1e-11 of the data) warns in all
    rng = np.random.default_rng(seed)
    A, E, B, C = tg01jd_example()
    clean = ds.dss(A, B, C, 0, E)
    weak = ds.dss(np.diag([-1.0, -2.0]), [[1.0], [1e-11]], [[1.0, 1.0]], 0, np.eye(2))
    for G in (clean, unit_change(clean, rng)):
        with warnings.catch_warnings():
            warnings.simplefilter("error", IllConditionedWarning)
            assert ds.minimal_realization(G).nstates == 7
    for G in (weak, unit_change(weak, rng)):
        with pytest.warns(IllConditionedWarning, match="depends on the tolerance"):
            assert ds.minimal_realization(G).nstates == 2


# ------------------------------------------------------------------ E = g I: SLICOT TB01PD
def _hidden_state_space(rng, n1=12, n_unc=5, n_unobs=4, m=2, p=2, g=1.0):
    """``E = g I`` system with a minimal part of order ``n1``, ``n_unc`` uncontrollable and
    ``n_unobs`` unobservable (controllable) modes, hidden by a random orthogonal Q
    (constructed: the minimal order is ``n1`` by the block structure)."""
    n = n1 + n_unc + n_unobs
    A = rng.standard_normal((n, n)) / np.sqrt(n) - 1.5 * np.eye(n)
    c, o, u = slice(0, n1), slice(n1, n1 + n_unobs), slice(n1 + n_unobs, n)
    A[u, : n1 + n_unobs] = 0.0  # not reached by the input
    A[c, o] = 0.0  # the unobservable block does not drive the minimal part
    B = np.zeros((n, m))
    B[: n1 + n_unobs] = rng.standard_normal((n1 + n_unobs, m))
    C = rng.standard_normal((p, n))
    C[:, o] = 0.0
    Q = orthogonal(rng, n)
    return ds.dss(Q @ A @ Q.T, Q @ B, C @ Q.T, rng.standard_normal((p, m)), g * np.eye(n)), n1


def _staircases_only(monkeypatch):
    import descriptor.realization as R

    monkeypatch.setattr(R, "state_space_reduction", lambda *args: None)


@pytest.mark.parametrize("seed, g", [(0, 1.0), (1, -2.5), (2, 1e-3), (3, 40.0)])
@pytest.mark.parametrize("n_unobs", [4, 3])
def test_state_space_path_matches_the_staircases(seed, g, n_unobs, monkeypatch):
    # constructed E = g I systems: TB01PD's certified result has the order, the removed
    # counts and the kept decisions of the staircases, and the same transfer matrix (with
    # 3 unobservable modes the controllable part has the odd order 15 for 2 inputs: its
    # staircase ends by a step that drops part of its pivot, measured)
    G, n1 = _hidden_state_space(np.random.default_rng(300 + seed), n_unobs=n_unobs, g=g)
    Gf, rf = ds.minimal_realization(G, report=True)
    with monkeypatch.context() as mp:
        _staircases_only(mp)
        Gs, rs = ds.minimal_realization(G, report=True)
    assert Gf.nstates == Gs.nstates == n1
    assert rf.removed == rs.removed and rf.modes == rs.modes
    assert [(d.stage, d.rank, d.size) for d in rf.decisions] == [
        (d.stage, d.rank, d.size) for d in rs.decisions
    ]
    pairs = zip(rf.decisions, rs.decisions, strict=True)
    kept = [(a.smallest_kept, b.smallest_kept) for a, b in pairs]
    assert all(a == b or abs(a - b) <= 1e-9 * b for a, b in kept)
    assert all(d.largest_dropped <= d.threshold / 2 for d in rf.decisions)
    assert not rf.fragile
    assert close(Gf, G) and close(Gf, Gs)
    assert np.allclose(np.asarray(Gf.E), g * np.eye(n1), rtol=1e-14, atol=0)


def _spy_staircases(monkeypatch):
    import descriptor.realization as R

    calls = []
    real = R.irreducible_reduction

    def spy(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(R, "irreducible_reduction", spy)
    return calls


# (seed 4 gives a numerically uncontrollable random part: fragile pivots, TB01PD's result
# is not certified and the staircases warn; it is left out)
@pytest.mark.parametrize("seed", [0, 1, 2, 3, 5])
@pytest.mark.parametrize("corruption", ["entry", "state", "input"])
@pytest.mark.parametrize("n_unobs", [4, 3])
def test_a_corrupted_slicot_result_is_caught(seed, corruption, n_unobs, monkeypatch):
    # the residual check must catch a wrong reduction on the TB01PD path: the result is
    # corrupted (one entry of A changed by 1e-3 ||A||_1, a state dropped, B changed by
    # 1e-4 ||B||_1) and the system goes to the staircases, whose result is right.  (The
    # check is a first-order bound over all perturbations: a change of 1e-4 ||A||_1 in an
    # entry deep in the staircase, where the transfer matrix hardly depends on it, went
    # unnoticed for seed 5 with 3 unobservable modes; 1e-3 does not.)
    import descriptor.realization as R

    rng = np.random.default_rng(400 + seed)
    G, n1 = _hidden_state_space(rng, n_unobs=n_unobs)
    real = R.state_space_reduction
    seen = []

    def corrupted(A, E, B, C, tol):
        out = real(A, E, B, C, tol)
        assert out is not None  # the constructed systems are certified
        (Ar, Er, Br, Cr), *rest = out
        Ar, Br = Ar.copy(), Br.copy()
        if corruption == "entry":
            i, j = rng.integers(0, Ar.shape[0], 2)
            Ar[i, j] += 1e-3 * np.linalg.norm(Ar, 1)
        elif corruption == "state":
            k = Ar.shape[0] - 1
            Ar, Er, Br, Cr = Ar[:k, :k], Er[:k, :k], Br[:k], Cr[:, :k]
        else:
            Br[rng.integers(0, Br.shape[0])] += 1e-4 * np.linalg.norm(Br, 1)
        seen.append(1)
        return ((Ar, Er, Br, Cr), *rest)

    monkeypatch.setattr(R, "state_space_reduction", corrupted)
    calls = _spy_staircases(monkeypatch)
    Gm = ds.minimal_realization(G)
    assert seen and calls  # TB01PD's result was rejected, the staircases ran
    assert Gm.nstates == n1 and close(Gm, G)


def test_an_uncorrupted_slicot_result_is_used(monkeypatch):
    calls = _spy_staircases(monkeypatch)
    G, n1 = _hidden_state_space(np.random.default_rng(5))
    assert ds.minimal_realization(G).nstates == n1
    assert not calls


def test_weak_coupling_on_the_state_space_path_warns_as_the_staircases(monkeypatch):
    # a pivot of singular value ~ 10 x threshold is fragile: TB01PD's result is not
    # certified, the staircases decide and warn (the same warning with or without TB01PD)
    rng = np.random.default_rng(11)
    n = 8
    A = np.diag(-np.arange(1.0, n + 1))
    A[n - 1, n - 2] = 1e-11  # the last state is reached only through a weak coupling
    A[:-1, :-1] += np.diag(np.ones(n - 2), -1)
    B = np.zeros((n, 1))
    B[0] = 1.0
    C = np.ones((1, n))
    Q = orthogonal(rng, n)
    G = ds.dss(Q @ A @ Q.T, Q @ B, C @ Q.T, 0, np.eye(n))
    calls = _spy_staircases(monkeypatch)
    with pytest.warns(IllConditionedWarning):
        Gm, rep = ds.minimal_realization(G, report=True)
    assert calls and rep.fragile
