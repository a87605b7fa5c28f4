"""System balancing (:func:`descriptor.balance`) and the scaling diagnosis of the threshold.

Reference values: the series RLC circuit below, whose pencil determinant and transfer
function are computed exactly by sympy (``det(sE - A) = -(L C s^2 + R C s + 1)`` and
``G(s) = 1 / (L C s^2 + R C s + 1)``); random systems compare the balanced transfer
function with the original one (a diagonal scaling is a strict equivalence).
"""

import warnings

import numpy as np
import pytest
import scipy.linalg as sla
import sympy as sp

import descriptor as ds
from descriptor.exceptions import DescriptorError, IllConditionedWarning

R, L, C = 50.0, 1e-9, 1e-12  # ohm, henry, farad: E = diag(L, C, 0) tiny next to A


def _rlc_matrices():
    # states: current i, capacitor voltage v_C, resistor voltage v_R; input the source u
    # L i' = u - v_C - v_R,  C v_C' = i,  0 = v_R - R i;  output v_C
    A = np.array([[0.0, -1, -1], [1, 0, 0], [-R, 0, 1]])
    B = np.array([[1.0], [0], [0]])
    Cm = np.array([[0.0, 1, 0]])
    E = np.diag([L, C, 0.0])
    return A, B, Cm, E


def _rlc():
    A, B, Cm, E = _rlc_matrices()
    return ds.dss(A, B, Cm, 0, E)


def _exact_rlc():
    """The exact characteristic polynomial and transfer function (sympy, rational data)."""
    s = sp.symbols("s")
    r, ell, c = sp.Rational(50), sp.Rational(1, 10**9), sp.Rational(1, 10**12)
    A = sp.Matrix([[0, -1, -1], [1, 0, 0], [-r, 0, 1]])
    E = sp.diag(ell, c, 0)
    B = sp.Matrix([1, 0, 0])
    Cm = sp.Matrix([[0, 1, 0]])
    M = s * E - A
    det = sp.Poly(sp.expand(M.det()), s)
    G = sp.simplify((Cm * M.LUsolve(B))[0])
    return [float(k) for k in det.all_coeffs()], sp.lambdify(s, G, "numpy")


def _quiet(fn, *args, **kwargs):
    """Call ``fn`` with every IllConditionedWarning turned into an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        return fn(*args, **kwargs)


def test_exact_reference_is_the_rlc_polynomial():
    coeffs, G = _exact_rlc()
    assert np.allclose(coeffs, [-L * C, -R * C, -1.0], rtol=1e-15, atol=0)
    s0 = 1e10j
    assert abs(G(s0) - 1.0 / (L * C * s0**2 + R * C * s0 + 1)) < 1e-14


def test_structure_of_the_unbalanced_rlc_is_right_without_warning():
    """The default threshold of the structure decides on the time-normalized pencil
    (``c A, E`` with ``c = |E| / |A|``), so the RLC's tiny ``E`` (a time unit of 1e-10 s)
    is judged against its own norm: index 1, the two exact poles, no warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        G = _rlc()
    coeffs, _ = _exact_rlc()
    roots = np.sort_complex(np.roots(coeffs))
    assert _quiet(ds.index, G) == 1
    st = _quiet(ds.pencil_structure, G.A, G.E)
    assert st.index == 1 and st.n_finite == 2 and st.regular
    assert _quiet(ds.structure, G).index == 1
    poles = np.sort_complex(_quiet(G.poles))
    assert np.all(np.abs(poles - roots) <= 1e-12 * np.abs(roots))
    # and the same in any time unit: A -> a A scales the poles by a
    for a in (1e-9, 1e9):
        st = _quiet(ds.pencil_structure, a * G.A, G.E)
        assert st.index == 1 and st.n_finite == 2
        eig = np.sort_complex(st.finite_eigenvalues)
        assert np.all(np.abs(eig - a * roots) <= 1e-12 * np.abs(a * roots))


def _rlc_quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        return _rlc()


def _close(got, want, rel):
    """Same multiset of eigenvalues to the relative accuracy ``rel`` (sorted by imaginary
    part: the real parts of a conjugate pair differ by rounding)."""
    got, want = np.asarray(got, dtype=complex), np.asarray(want, dtype=complex)
    got, want = got[np.argsort(got.imag)], want[np.argsort(want.imag)]
    return got.shape == want.shape and bool(np.all(np.abs(got - want) <= rel * np.abs(want)))


_POINTS = np.array([1e9j, 1e10j, 3e10j, -1e10 + 5e9j, 2e8])


def _check_tf(H, G_exact):
    got = np.array([complex(np.squeeze(H(x))) for x in _POINTS])
    want = G_exact(_POINTS)
    return bool(np.all(np.abs(got - want) <= 1e-9 * np.abs(want)))


def test_unbalanced_rlc_is_right_everywhere_without_warning():
    """Every default-tolerance rank decision on the unbalanced RLC is made on the
    time-normalized pencil: index 1, proper, the exact poles and transfer function (sympy
    reference above), and no warning, from every function that used to warn."""
    G = _rlc_quiet()
    coeffs, G_exact = _exact_rlc()
    roots = np.roots(coeffs)
    assert _quiet(ds.is_impulse_free, G)
    assert _quiet(ds.is_proper, G)
    ips = _quiet(ds.infinite_pole_structure, G)
    assert ips.infinite_divisors == (1,) and ips.proper and ips.n_impulsive == 0
    S = _quiet(ds.to_ss, G)
    assert S.nstates == 2
    assert _close(np.linalg.eigvals(S.A), roots, 1e-10)
    assert _check_tf(S, G_exact)
    assert _check_tf(_quiet(ds.to_tf, G), G_exact)
    sp = _quiet(ds.finite_infinite_split, G.A, G.E)
    assert sp.n_finite == 2 and sp.infinite_divisors == (1,)
    # the blocks are in the units of the data (the power of two undone exactly)
    assert np.allclose(sp.Q.T @ G.A @ sp.Z, sp.A, rtol=0, atol=1e-13 * np.abs(G.A).max())
    assert _close(sla.eigvals(sp.Af, sp.Ef), roots, 1e-10)
    W = _quiet(ds.weierstrass, G.A, G.E)
    assert W.n_finite == 2 and W.infinite_blocks == (1,)
    assert _close(np.linalg.eigvals(W.J), roots, 1e-10)
    for M, canonical in ((G.E, W.E_canonical), (G.A, W.A_canonical)):
        scale = np.linalg.norm(W.P, 2) * np.linalg.norm(M, 2) * np.linalg.norm(W.Q, 2)
        assert np.linalg.norm(W.P @ M @ W.Q - canonical, 2) <= 1e-12 * scale
    rep = _quiet(ds.structure_report, G)
    assert rep.index == 1 and rep.impulse_free and rep.proper
    assert _close(rep.structure.finite_eigenvalues, roots, 1e-10)
    # G = 1 / (LC s^2 + RC s + 1) has no cancellation: R-controllable and R-observable;
    # index 1: impulse controllable and observable; rank [E, B] = rank [E; C] = 2 < 3
    assert _quiet(ds.is_r_controllable, G) and _quiet(ds.is_r_observable, G)
    assert _quiet(ds.is_impulse_controllable, G) and _quiet(ds.is_impulse_observable, G)
    assert not _quiet(ds.is_c_controllable, G) and not _quiet(ds.is_c_observable, G)
    z = _quiet(ds.system_zeros, G)
    assert z.invariant_zeros.size == 0


@pytest.mark.parametrize(
    "call",
    [
        lambda G, rtol: ds.is_impulse_free(G, rtol=rtol),
        lambda G, rtol: ds.to_tf(G, rtol=rtol),
        lambda G, rtol: ds.finite_infinite_split(G.A, G.E, rtol=rtol),
        lambda G, rtol: ds.weierstrass(G.A, G.E, rtol=rtol),
        lambda G, rtol: ds.pencil_structure(G.A, G.E, rtol=rtol),
    ],
)
def test_explicit_rtol_on_the_unbalanced_rlc_still_warns(call):
    """An explicit ``rtol`` is used as given, on the data as given (one threshold
    ``rtol max ||M_k||_1``): at ``rtol = 1e-12`` it exceeds the singular value ``1e-12`` of
    E, and the scaling diagnosis says so."""
    G = _rlc_quiet()
    with pytest.warns(IllConditionedWarning, match=r"singular value.*of E.*descriptor\.balance"):
        try:
            call(G, 1e-12)
        except DescriptorError:
            pass  # a wrong structure at that threshold may also be refused: the warning came


def test_kronecker_like_form_of_the_unbalanced_rlc_is_right_without_warning():
    """``kronecker_like_form`` decides on the time-normalized pencil too: the RLC's tiny
    ``E`` gives one infinite eigenvalue (``rows[0] = cols[0] = 1``) and the two finite
    ones, with the transformations exact in the units of the data, and no warning."""
    G = _rlc_quiet()
    A, E = np.asarray(G.A), np.asarray(G.E)
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        k = ds.kronecker_like_form(A, E)
    assert (k.rows, k.cols) == ((1, 2, 0), (1, 2, 0))
    assert np.linalg.norm(k.Q.T @ A @ k.Z - k.A) <= 1e-13 * np.linalg.norm(A)
    assert np.linalg.norm(k.Q.T @ E @ k.Z - k.E) <= 1e-13 * np.linalg.norm(E)


def test_warning_points_at_the_caller():
    G = _rlc_quiet()
    with pytest.warns(IllConditionedWarning) as record:
        ds.to_tf(G, rtol=1e-12)
    assert [w.filename for w in record] == [__file__]


def test_balanced_rlc_is_right():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        G = _rlc()
    Gb = _quiet(ds.balance, G)
    coeffs, G_exact = _exact_rlc()
    assert _quiet(ds.index, Gb) == 1
    poles = np.sort_complex(_quiet(Gb.poles))
    roots = np.sort_complex(np.roots(coeffs))
    assert poles.size == 2
    assert np.all(np.abs(poles - roots) <= 1e-12 * np.abs(roots))
    H = _quiet(ds.to_tf, Gb)
    points = np.array([1e9j, 1e10j, 3e10j, -1e10 + 5e9j, 2e8])
    got = np.array([complex(H(x)) for x in points])
    want = G_exact(points)
    assert np.all(np.abs(got - want) <= 1e-9 * np.abs(want))
    assert _quiet(ds.is_proper, Gb)
    # the pencil functions with balance=True agree and do not warn either
    st = _quiet(ds.pencil_structure, G.A, G.E, balance=True)
    assert st.index == 1 and st.n_finite == 2


def test_balance_data_names_and_scaling():
    A, B, Cm, E = _rlc_matrices()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        G = ds.dss(A, B, Cm, [[0.5]], E, inputs=["u"], outputs=["vC"], states=["i", "vC", "vR"])
    Gb, dl, dr = G.balance(scaling=True)
    assert np.allclose(Gb.A, dl[:, None] * A * dr[None, :], rtol=1e-15, atol=0)
    assert np.allclose(Gb.E, dl[:, None] * E * dr[None, :], rtol=1e-15, atol=0)
    assert np.allclose(Gb.B, dl[:, None] * B, rtol=1e-15, atol=0)
    assert np.allclose(Gb.C, Cm * dr[None, :], rtol=1e-15, atol=0)
    assert np.array_equal(Gb.D, G.D) and Gb.dt == G.dt
    assert Gb.input_labels == ["u"] and Gb.output_labels == ["vC"]
    assert Gb.state_labels == ["i", "vC", "vR"]
    # the scaling is not the identity here (the data are badly scaled)
    assert not np.allclose(dr, 1.0)


def test_balance_discrete_and_empty():
    G = ds.dss([[0.5, 0], [0, 0.1]], [[1.0], [1]], [[1.0, 1]], 0, np.eye(2), dt=0.1)
    Gb = ds.balance(G)
    assert Gb.dt == 0.1
    assert abs(Gb(0.3) - G(0.3)) < 1e-14
    S = ds.dss(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[2.0]], np.zeros((0, 0)))
    Sb = ds.balance(S)
    assert Sb.nstates == 0 and np.array_equal(Sb.D, [[2.0]])


@pytest.mark.parametrize("seed", range(6))
def test_balance_keeps_the_transfer_function(seed):
    """Random systems with singular E, made badly scaled by diagonal row and column
    scalings over eight decades: the balanced system has at points the G of the unscaled,
    well-conditioned system (the scaling is a strict equivalence, so both G are equal)."""
    rng = np.random.default_rng(seed)
    n, m, p = int(rng.integers(3, 7)), int(rng.integers(1, 3)), int(rng.integers(1, 3))
    r = int(rng.integers(1, n))
    E = rng.standard_normal((n, r)) @ rng.standard_normal((r, n))
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, m))
    Cm = rng.standard_normal((p, n))
    D = rng.standard_normal((p, m))
    dl = 10.0 ** rng.uniform(-4, 4, n)
    dr = 10.0 ** rng.uniform(-4, 4, n)
    G0 = ds.dss(A, B, Cm, D, E)
    A, E, B, Cm = dl[:, None] * A * dr, dl[:, None] * E * dr, dl[:, None] * B, Cm * dr
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        G = ds.dss(A, B, Cm, D, E)
    Gb = ds.balance(G)
    points = np.array([0.3j, 1.7 + 0.2j, -0.4 + 2j, 5j])
    got, want = Gb(points), G0(points)
    assert np.all(np.abs(got - want) <= 1e-8 * (1 + np.abs(want)))


def test_well_scaled_system_does_not_warn():
    """The same circuit with R = 2, L = 1, C = 1/2 (the built-in example's values)."""
    A = np.array([[0.0, -1, -1], [1, 0, 0], [-2.0, 0, 1]])
    E = np.diag([1.0, 0.5, 0.0])
    G = _quiet(ds.dss, A, [[1.0], [0], [0]], [[0.0, 1, 0]], 0, E)
    assert _quiet(ds.index, G) == 1
    assert _quiet(G.poles).size == 2
    _quiet(ds.to_tf, G)
    _quiet(ds.to_ss, G)
    _quiet(ds.is_proper, G)
    _quiet(ds.step_response, G, np.linspace(0.0, 1.0, 5))
    _quiet(ds.weierstrass, A, E)
    # a high-index well-scaled chain does not warn either
    H = _quiet(ds.dss, np.eye(3), [[0.0], [0], [-1]], [[1.0, 0, 0]], 0, np.eye(3, k=1))
    assert _quiet(ds.index, H) == 3


def test_absolute_tolerance_alone_is_not_diagnosed():
    """With atol given alone the threshold is absolute: E and the pencil get the same one,
    so no decision depends on the relative scale (this is also how the package's internal
    calls pass the threshold of a whole problem)."""
    A, _, _, E = _rlc_matrices()
    st = _quiet(ds.pencil_structure, A, E, atol=1e-20)
    assert st.index == 1 and st.n_finite == 2


def test_tiny_a_on_the_null_space_of_e_warns():
    """``A`` tiny next to ``E``: the block ``U2' A V2`` that decides regularity is below the
    threshold; the pencil diag(1, 0) s - 1e-14 I is regular (det = -1e-14 (s - 1e-14)),
    with index 1 and the finite eigenvalue 1e-14 (constructed pencil of known structure)."""
    A, E = 1e-14 * np.eye(2), np.diag([1.0, 0.0])
    with pytest.warns(IllConditionedWarning, match=r"singular value.*of A on the null spaces"):
        ds.kronecker_like_form(A, E, rtol=1e-10)
    with warnings.catch_warnings():  # the default decides on (1e14 A, E): right, no warning
        warnings.simplefilter("error", IllConditionedWarning)
        k = ds.kronecker_like_form(A, E)
    assert (k.rows, k.cols) == ((1, 1, 0), (1, 1, 0))
    # an explicit rtol decides on the data as given: pencil_structure diagnoses the block
    # too (from the standard form of its staircase, whose null spaces are those of E)
    with pytest.warns(IllConditionedWarning, match=r"singular value.*of A on the null spaces"):
        ds.pencil_structure(A, E, rtol=1e-10)
    # the structure decides on the time-normalized pencil (1e14 A, E): right, no warning
    st = _quiet(ds.pencil_structure, A, E)
    assert st.regular and st.index == 1
    st = _quiet(ds.pencil_structure, A, E, balance=True)
    assert st.regular and st.index == 1
    assert abs(st.finite_eigenvalues[0] - 1e-14) <= 1e-12 * 1e-14
    # small A alone, with E nonsingular, decides nothing by rank: QZ, no warning
    st = _quiet(ds.pencil_structure, 1e-14 * np.eye(2), np.eye(2))
    assert st.n_finite == 2


def test_tg01ad_result_is_checked_and_replaced_when_it_breaks_the_data():
    """SLICOT TG01AD on ``A = 0``, ``E = -d``, ``B = -2 dl``, ``C = 2 dr`` (the 1 x 1
    case found by the state-scaling property test, dl = 1446.8, dr = 4.146e-5) returns
    factors near 1e-303 that flush E to zero; the result is rejected and the rows and
    columns are equilibrated by powers of two instead: E stays nonzero, the scaling is
    exact (powers of two) and the entries are within a factor 8 of each other."""
    from descriptor.pencil import balance_pencil

    dl, dr = 1446.83826523, 4.14601188e-05
    A, E, B, C = (
        np.zeros((1, 1)),
        np.array([[-dl * dr]]),
        np.array([[-2 * dl]]),
        np.array([[2 * dr]]),
    )
    (Ab, Eb, Bb, Cb), ls, rs = balance_pencil(A, E, B, C)
    assert Eb[0, 0] != 0 and np.all(np.isfinite([ls, rs]))
    assert np.all(np.log2(np.concatenate([ls, rs])) % 1 == 0)  # powers of two: exact
    assert np.array_equal(Eb, ls[:, None] * E * rs) and np.array_equal(Bb, ls[:, None] * B)
    vals = np.abs([Eb[0, 0], Bb[0, 0], Cb[0, 0]])
    assert vals.max() / vals.min() <= 8.0
    G = ds.balance(ds.dss(A, B, C, 0, E))
    assert ds.structure(G).regular and ds.index(G) == 0
