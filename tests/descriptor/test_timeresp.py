"""descriptor's time responses against python-control, the result object, and bad input.

References: for ``E = I`` python-control's own ``forced_response`` / ``step_response`` /
``impulse_response`` / ``initial_response`` on the same ``StateSpace`` and time grid (same
algorithm: the relative agreement is at the level of rounding, asserted to 1e-12); for
impulse-free descriptor systems the same functions on the exactly equal ``to_ss()``
(asserted to 1e-10 relative: the two use different state coordinates); for zero-order hold
the discrete-time response of ``control.sample_system(sys, h, 'zoh')``.
"""

import warnings

import control as ct
import matplotlib.pyplot as plt
import numpy as np
import pytest
from _references import orthogonal
from hypothesis import given
from hypothesis import strategies as st

import descriptor as ds
from descriptor.exceptions import (
    ArgumentError,
    ComplexDataError,
    DimensionError,
    InconsistentInitialStateError,
    NonFiniteError,
    SingularPencilError,
    TimebaseError,
)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def stable_ss(rng, n, m, p, dt=0):
    A = rng.standard_normal((n, n)) / np.sqrt(n) - 1.2 * np.eye(n)
    if dt:
        A = 0.5 * A / max(1.0, np.max(np.abs(np.linalg.eigvals(A))))
    return ct.ss(
        A, rng.standard_normal((n, m)), rng.standard_normal((p, n)), rng.standard_normal((p, m)), dt
    )


def index1_pair(rng, n=7, r=4, m=2, p=3, dt=0):
    """Random index-1 system in random orthogonal coordinates, and its to_ss()."""
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    A0 = rng.standard_normal((n, n)) / np.sqrt(n)
    A0[:r, :r] -= 1.5 * np.eye(r)
    if dt:
        A0[:r, :r] *= 0.3
    A0[r:, r:] += 3 * np.eye(n - r)
    E0 = np.diag(np.r_[np.ones(r), np.zeros(n - r)])
    G = ds.dss(
        U @ A0 @ V,
        U @ rng.standard_normal((n, m)),
        rng.standard_normal((p, n)) @ V,
        rng.standard_normal((p, m)),
        U @ E0 @ V,
        dt=dt,
    )
    return G, G.to_ss()


def index2_impulse_free(rng):
    """Index 2 (a Jordan block of size 2 at infinity) that the input cannot excite
    impulsively (N B2 = 0): a proper transfer matrix, hidden by random transformations."""
    n = 5
    A0 = np.eye(n)
    A0[:3, :3] = rng.standard_normal((3, 3)) / 2 - 1.5 * np.eye(3)
    E0 = np.zeros((n, n))
    E0[:3, :3] = np.eye(3)
    E0[3, 4] = 1.0
    B0 = rng.standard_normal((n, 2))
    B0[4] = 0.0  # N [b3; b4] = [b4; 0] = 0
    C0 = rng.standard_normal((2, n))
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    Vi = V.T
    G = ds.dss(U @ A0 @ Vi, U @ B0, C0 @ Vi, np.zeros((2, 2)), U @ E0 @ Vi)
    return G


# --------------------------------------------------------------------------- E = I
@pytest.fixture
def pair():
    rng = np.random.default_rng(3)
    P = stable_ss(rng, 5, 2, 3)
    return P, ds.dss(P)


def test_forced_response_matches_python_control_for_identity_E(pair):
    P, G = pair
    rng = np.random.default_rng(4)
    T = np.linspace(0, 4, 201)
    U = rng.standard_normal((2, T.size))
    X0 = rng.standard_normal(5)
    a = ct.forced_response(P, T, U, X0, return_x=True)
    b = ds.forced_response(G, T, U, X0, return_x=True)
    assert rel(b.outputs, a.outputs) < 1e-12 and rel(b.states, a.states) < 1e-12
    np.testing.assert_array_equal(b.time, a.time)
    np.testing.assert_array_equal(b.inputs, a.inputs)
    assert b.impulses == ()
    # python-control's long parameter names
    c = ds.forced_response(G, timepts=T, inputs=U, initial_state=X0, return_states=True)
    assert rel(c.outputs, a.outputs) < 1e-12 and c.return_x


def test_step_response_matches_python_control_for_identity_E(pair):
    P, G = pair
    a, b = ct.step_response(P), ds.step_response(G)
    np.testing.assert_allclose(b.time, a.time, rtol=1e-13)  # same automatic time vector
    assert b.outputs.shape == a.outputs.shape == (3, 2, a.time.size)
    assert rel(b.outputs, a.outputs) < 1e-12 and rel(b.states, a.states) < 1e-12
    np.testing.assert_array_equal(b.inputs, a.inputs)
    assert b.trace_labels == a.trace_labels and b.trace_types == a.trace_types
    for kw in (
        {"input": 1},
        {"output": 2},
        {"input": 1, "output": 0},
        {"T": 3.0},
        {"T": 2.0, "T_num": 50},
        {"X0": [1, 0, 2, 0, -1]},
    ):
        a, b = ct.step_response(P, **kw), ds.step_response(G, **kw)
        assert a.outputs.shape == b.outputs.shape and rel(b.outputs, a.outputs) < 1e-12, kw
        assert a.issiso == b.issiso and b.output_labels == a.output_labels
    b = ds.step_response(G, input="u[1]", output="y[2]")
    assert rel(b.outputs, ct.step_response(P, input=1, output=2).outputs) < 1e-12


def test_impulse_and_initial_response_match_python_control_for_identity_E(pair):
    P, G = pair
    T = np.linspace(0, 5, 301)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # python-control warns about D != 0
        a = ct.impulse_response(P, T)
    b = ds.impulse_response(G, T)
    assert rel(b.outputs, a.outputs) < 1e-12 and rel(b.states, a.states) < 1e-12
    # python-control drops D delta; here it is the output coefficient of delta
    assert [imp.trace for imp in b.impulses] == [0, 1]
    for imp, i in zip(b.impulses, range(2), strict=True):
        np.testing.assert_array_equal(imp.output_coefficients, P.D[:, [i]].T)
        np.testing.assert_array_equal(imp.state_after, P.B[:, i])
        assert not np.any(imp.state_coefficients)
    X0 = np.arange(5.0)
    for kw in ({}, {"output": 1}):
        a, b = ct.initial_response(P, T, X0, **kw), ds.initial_response(G, T, X0, **kw)
        assert rel(b.outputs, a.outputs) < 1e-12 and b.impulses == ()
        assert b.inputs is None and a.issiso == b.issiso


def test_nonsingular_E_is_the_state_space_system():
    """dss(E^-1 ... ) with a nonsingular, non-identity E: same response as ss(A, B, C, D)."""
    rng = np.random.default_rng(5)
    P = stable_ss(rng, 4, 1, 1)
    M = orthogonal(rng, 4) @ np.diag([1.0, 2.0, 0.5, 3.0])
    G = ds.dss(M @ P.A, M @ P.B, P.C, P.D, M)
    T = np.linspace(0, 3, 101)
    U = np.sin(3 * T)
    assert (
        rel(ds.forced_response(G, T, U, 1.0).outputs, ct.forced_response(P, T, U, 1.0).outputs)
        < 1e-12
    )


def test_discrete_identity_E_matches_python_control():
    rng = np.random.default_rng(6)
    P = stable_ss(rng, 4, 2, 2, dt=0.1)
    G = ds.dss(P)
    U = rng.standard_normal((2, 30))
    X0 = rng.standard_normal(4)
    a, b = ct.forced_response(P, U=U, X0=X0), ds.forced_response(G, U=U, X0=X0)
    assert rel(b.outputs, a.outputs) < 1e-12
    np.testing.assert_allclose(b.time, a.time)
    T = np.arange(0, 3.0, 0.3)  # steps of 3 sampling periods
    U = rng.standard_normal((2, T.size))
    # python-control 0.10.2 fails on such grids ("Output vector does not match time
    # vector"); the reference is its response on the fine grid to the input linearly
    # interpolated there (scipy.signal.dlsim's rule, which python-control means to apply)
    b = ds.forced_response(G, T, U, X0)
    assert b.outputs.shape == (2, T.size)
    c = ds.forced_response(G, T, U, X0, interpolate=True)
    tf = np.arange(28) * 0.1
    Uf = np.array([np.interp(tf, T, u) for u in U])
    np.testing.assert_allclose(c.time, tf, atol=1e-12)
    assert rel(c.outputs, ct.forced_response(P, tf, Uf, X0).outputs) < 1e-12
    assert rel(c.outputs[:, ::3], b.outputs) < 1e-12
    for f in (ct.step_response, ct.impulse_response):
        a, b = f(P), getattr(ds, f.__name__)(G)
        np.testing.assert_allclose(b.time, a.time)
        assert rel(b.outputs, a.outputs) < 1e-12


# --------------------------------------------------------------------------- to_ss()
@pytest.mark.filterwarnings("ignore:System has direct feedthrough")  # python-control's
def test_index1_matches_to_ss():
    rng = np.random.default_rng(7)
    G, P = index1_pair(rng)
    T = np.linspace(0, 6, 241)
    U = rng.standard_normal((2, T.size))
    assert rel(ds.forced_response(G, T, U).outputs, ct.forced_response(P, T, U).outputs) < 1e-10
    assert rel(ds.step_response(G, T).outputs, ct.step_response(P, T).outputs) < 1e-10
    assert rel(ds.impulse_response(G, T).outputs, ct.impulse_response(P, T).outputs) < 1e-10
    # the automatic time vector comes from the same finite poles
    np.testing.assert_allclose(ds.step_response(G).time, ct.step_response(P).time, rtol=1e-9)
    # index 1: the impulse input only has a delta in the states and outputs (no delta')
    for imp in ds.impulse_response(G, T).impulses:
        assert imp.order <= 0


def test_index1_discrete_matches_to_ss():
    rng = np.random.default_rng(8)
    G, P = index1_pair(rng, dt=0.5)
    U = rng.standard_normal((2, 40))
    assert rel(ds.forced_response(G, U=U).outputs, ct.forced_response(P, U=U).outputs) < 1e-10
    assert rel(ds.step_response(G).outputs, ct.step_response(P).outputs) < 1e-10


def test_index2_impulse_free_matches_to_ss():
    G = index2_impulse_free(np.random.default_rng(9))
    assert ds.pencil_structure(G.A, G.E).infinite_divisors == (2,)
    P = G.to_ss()
    T = np.linspace(0, 5, 201)
    U = np.vstack([np.sin(T), np.cos(2 * T)])
    b = ds.forced_response(G, T, U)
    assert rel(b.outputs, ct.forced_response(P, T, U).outputs) < 1e-10
    assert all(not imp.impulsive for imp in b.impulses)  # only the jump at T[0]
    s = ds.step_response(G, T)
    assert rel(s.outputs, ct.step_response(P, T).outputs) < 1e-10
    assert all(not np.any(imp.output_coefficients) for imp in s.impulses)


def test_zoh_matches_sampled_system():
    rng = np.random.default_rng(10)
    G, P = index1_pair(rng, m=1, p=1)
    h = 0.05
    T = np.arange(60) * h
    U = rng.standard_normal(T.size)
    Pd = ct.sample_system(P, h, "zoh")
    a = ct.forced_response(Pd, U=U)
    b = ds.forced_response(G, T, U, interpolation="zoh")
    assert rel(b.outputs, a.outputs) < 1e-10


@given(st.integers(0, 10_000), st.integers(2, 4))
def test_step_impulses_are_the_polynomial_part(seed, h):
    """Step response of a hidden Jordan block of size h at infinity plus a finite part: the
    output coefficient of delta^(i) is the coefficient of s^(i+1) of the polynomial part of
    G (from descriptor.to_tf, an independent conversion)."""
    rng = np.random.default_rng(seed)
    nf = 2
    n = nf + h
    A0 = np.eye(n)
    A0[:nf, :nf] = -np.diag([1.0, 2.0])
    E0 = np.zeros((n, n))
    E0[:nf, :nf] = np.eye(nf)
    for k in range(h - 1):
        E0[nf + k, nf + k + 1] = 1.0
    B0 = rng.integers(-2, 3, (n, 1)).astype(float)
    B0[-1] = 1.0 + rng.integers(0, 2)
    C0 = rng.integers(-2, 3, (1, n)).astype(float)
    C0[0, nf] = 1.0
    U, V = orthogonal(rng, n), orthogonal(rng, n)
    G = ds.dss(U @ A0 @ V, U @ B0, C0 @ V.T, 0, U @ E0 @ V.T)
    r = ds.step_response(G, np.linspace(0, 1, 5))
    (imp,) = r.impulses
    num = ds.to_tf(G).num_array[0, 0]
    den = ds.to_tf(G).den_array[0, 0]
    quot, _ = np.polydiv(num, den)  # polynomial part, highest power first
    poly = quot[::-1]  # poly[k] multiplies s^k
    expected = np.zeros(max(h - 1, 1))
    expected[: max(poly.size - 1, 0)] = poly[1:]
    got = np.zeros_like(expected)
    got[: imp.output_coefficients.shape[0]] = imp.output_coefficients[:, 0]
    np.testing.assert_allclose(got, expected, atol=1e-9 * max(1, np.abs(expected).max()))


# --------------------------------------------------------------------------- other inputs
def test_transfer_functions_and_lists():
    s = ct.tf("s")
    H = 1 / (s + 1)
    T = np.linspace(0, 3, 31)
    assert rel(ds.step_response(H, T).outputs, ct.step_response(H, T).outputs) < 1e-12
    Himp = (s**2 + 2 * s + 3) / (s + 1)  # = s + 1 + 2/(s + 1)
    r = ds.step_response(Himp, T)
    np.testing.assert_allclose(r.impulses[0].output_coefficients, [[1.0]], atol=1e-12)
    np.testing.assert_allclose(r.outputs, 1 + 2 * (1 - np.exp(-T)), atol=1e-12)
    resp = ds.step_response([H, ds.dss(ct.ss(H))], T)
    assert isinstance(resp, ct.TimeResponseList) and len(resp) == 2
    resp = ds.impulse_response([H, Himp])
    assert resp[0].time[-1] == resp[1].time[-1]
    with pytest.warns(ds.DescriptorWarning, match="initial condition"):
        ds.initial_response(H, T, 1.0)


# --------------------------------------------------------------------------- result object
def named_index2():
    E = np.array([[1.0, 0, 0], [0, 0, 1], [0, 0, 0]])
    return ds.dss(
        np.diag([-1.0, 1, 1]),
        [[1], [0], [-1]],
        [[1, 1, 0]],
        0,
        E,
        inputs=["f"],
        outputs=["pos"],
        states=["a", "b", "c"],
        name="plant",
    )


def test_time_response_data_behaviour():
    G = named_index2()
    T = np.linspace(0, 2, 21)
    r = ds.step_response(G, T)
    assert isinstance(r, ct.TimeResponseData) and isinstance(r, ds.DescriptorTimeResponseData)
    assert r.output_labels == ["pos"] and r.input_labels == ["f"]
    assert r.state_labels == ["a", "b", "c"] and r.sysname == "plant"
    assert r.title == "Step response for plant"
    t, y = r
    assert y.shape == (T.size,)
    t, y, x = r(return_x=True)
    assert x.shape == (3, T.size)
    assert r(squeeze=False).outputs.shape == (1, 1, T.size)
    assert r(transpose=True).outputs.shape == (T.size,)
    assert r(squeeze=False).impulses == r.impulses  # the copy keeps the records
    np.testing.assert_array_equal(r.outputs["pos"], r.outputs)
    np.testing.assert_array_equal(r.impulse_times, [0.0])
    assert "1 impulse record" in repr(r)
    imp = r.impulses[0]
    assert "delta" in repr(imp) and imp.impulsive
    with pytest.raises(ValueError):
        imp.state_coefficients[0, 0] = 1.0  # read-only
    with pytest.raises(AttributeError):
        imp.time = 1.0  # frozen
    f = ds.forced_response(G, T, np.sin(T), transpose=True)
    assert f.outputs.shape == (T.size,) and f.inputs.shape == (T.size,)
    f = ds.forced_response(G, T[:, None], np.sin(T)[:, None], transpose=True, squeeze=False)
    assert f.outputs.shape == (T.size, 1)


def test_plot_marks_impulses():
    G = named_index2()
    r = ds.step_response(G, np.linspace(0, 2, 21))
    cplt = r.plot()
    ax = np.atleast_2d(cplt.axes)[0, 0]
    assert ax.get_ylabel() == "pos"
    markers = [ln for ln in ax.get_lines() if ln.get_marker() == "^"]
    assert len(markers) == 1 and markers[0].get_xdata()[0] == 0.0
    plt.close("all")
    cplt = r.plot(impulse_markers=False)
    assert not [ln for ln in np.atleast_2d(cplt.axes)[0, 0].get_lines() if ln.get_marker() == "^"]
    # MIMO, forced, initial responses plot too
    rng = np.random.default_rng(11)
    Gm, _ = index1_pair(rng)
    for resp in (
        ds.step_response(Gm),
        ds.forced_response(Gm, [0, 1, 2], 1.0),
        ds.initial_response(Gm, 2.0, 1.0),
    ):
        assert resp.plot().figure is not None
        plt.close("all")


def test_to_pandas_if_available():
    pytest.importorskip("pandas")
    df = ds.forced_response(named_index2(), [0.0, 1.0, 2.0], 1.0).to_pandas()
    assert list(df.columns) == ["time", "f", "pos", "a", "b", "c"]


# --------------------------------------------------------------------------- bad input
def test_singular_pencil_names_the_normal_rank():
    # regular at the default tolerance; with atol = 1e-6 the entry 1e-9 counts as zero and
    # the pencil [[s, 0], [0, -1e-9]] becomes singular (normal rank 1)
    G = ds.dss([[0.0, 0], [0, 1e-9]], [[1], [1]], [[1, 1]], 0, [[1.0, 0], [0, 0]])
    ds.step_response(G, [0.0, 1.0])
    with pytest.raises(SingularPencilError, match="normal rank is 1") as info:
        ds.step_response(G, [0.0, 1.0], atol=1e-6)
    assert info.value.normal_rank == 1
    with pytest.raises(SingularPencilError):
        ds.consistent_initial_state(G, [0, 0], atol=1e-6)


@pytest.mark.parametrize(
    "T, err, match",
    [
        ([0.0, 1.0, 1.0, 2.0], ArgumentError, "strictly increasing"),
        ([0.0, 2.0, 1.0], ArgumentError, "strictly increasing"),
        (np.zeros((2, 3)), DimensionError, "Wrong shape"),
        ([0.0, np.nan, 1.0], NonFiniteError, "NaN"),
        ([0.0, np.inf], NonFiniteError, "NaN or Inf"),
        ([1.0], ArgumentError, "at least 2"),
        (["a", "b"], ArgumentError, "data type"),
        ([0, 1j], ComplexDataError, "complex"),
    ],
)
def test_bad_time_vector(T, err, match):
    with pytest.raises(err, match=match):
        ds.forced_response(named_index2(), T, 0.0)


def test_bad_signals_and_options():
    G = named_index2()
    T = np.linspace(0, 1, 5)
    with pytest.raises(DimensionError, match=r"Parameter `U`: Wrong shape .*\(2, 5\).*\(5,\)"):
        ds.forced_response(G, T, np.zeros((2, 5)))
    with pytest.raises(DimensionError, match="Parameter `U`"):
        ds.forced_response(G, T, np.zeros(4))
    with pytest.raises(DimensionError, match=r"Parameter `X0`: Wrong shape .*\(2,\)"):
        ds.forced_response(G, T, 0.0, [1.0, 2.0])
    with pytest.raises(DimensionError, match="X0"):
        ds.step_response(G, T, X0=np.zeros(4))
    with pytest.raises(NonFiniteError):
        ds.forced_response(G, T, [0, 1, np.nan, 0, 0])
    with pytest.raises(ArgumentError, match="mandatory"):
        ds.forced_response(G, U=np.zeros(5))
    with pytest.raises(ArgumentError, match="interpolation"):
        ds.forced_response(G, T, 0.0, interpolation="cubic")
    with pytest.raises(ArgumentError, match="hermite"):
        ds.forced_response(G, T, 0.0, input_derivatives=[T])
    with pytest.raises(ArgumentError, match="hermite"):
        ds.forced_response(G, T, 0.0, interpolation="hermite")
    with pytest.raises(DimensionError, match="input_derivatives"):
        ds.forced_response(G, T, 0.0, interpolation="hermite", input_derivatives=np.zeros(3))
    with pytest.raises(ArgumentError, match="future_input"):
        ds.forced_response(G, T, 0.0, future_input="extrapolate")
    with pytest.raises(TypeError, match="unrecognized"):
        ds.forced_response(G, T, 0.0, bogus=1)
    with pytest.raises(TypeError, match="together"):
        ds.forced_response(G, T, 0.0, timepts=T)
    with pytest.raises(ArgumentError, match="out of range"):
        ds.step_response(G, T, input=1)
    with pytest.raises(ArgumentError, match="unknown output"):
        ds.step_response(G, T, output="speed")
    with pytest.raises(ArgumentError, match="only one"):
        ds.step_response(G, T, input=[0, 0])
    with pytest.raises(ArgumentError, match="DescriptorStateSpace"):
        ds.step_response(np.eye(2), T)
    with pytest.raises(ArgumentError, match="final time"):
        ds.step_response(G, -1.0)
    with pytest.raises(InconsistentInitialStateError, match="X0 is not consistent"):
        ds.step_response(G, T, strict=True)
    with pytest.raises(DimensionError, match="u0"):
        ds.consistent_initial_state(G, np.zeros(3), [1.0, 2.0])
    with pytest.raises(DimensionError, match="du0"):
        ds.consistent_initial_state(G, np.zeros(3), [1.0], du0=np.zeros((2, 2)))


def test_bad_discrete_grid():
    G = ds.dss(np.eye(2) * 0.5, [[1], [1]], [[1, 0]], 0, np.eye(2), dt=0.1)
    with pytest.raises(TimebaseError, match="multiples"):
        ds.forced_response(G, np.arange(5) * 0.15, 0.0)
    with pytest.raises(TimebaseError, match="match sampling"):
        ds.forced_response(G, np.arange(5) * 0.05, 0.0)
    with pytest.raises(ArgumentError, match="equally spaced"):
        ds.forced_response(G, [0.0, 0.1, 0.3], 0.0)
    with pytest.raises(ArgumentError, match="can't both be zero"):
        ds.forced_response(G)
    with pytest.raises(ArgumentError, match="continuous-time"):
        ds.forced_response(
            G, U=np.zeros(3), interpolation="hermite", input_derivatives=[np.zeros(3)]
        )


# --------------------------------------------------------------------------- more behaviour
def test_nonuniform_grid_equals_python_control_per_segment(pair):
    """Two step sizes: the same as python-control on each uniform segment, chained."""
    P, G = pair
    T1, T2 = np.linspace(0, 1, 11), np.linspace(1, 3, 41)
    T = np.r_[T1, T2[1:]]
    rng = np.random.default_rng(12)
    U = rng.standard_normal((2, T.size))
    X0 = rng.standard_normal(5)
    a1 = ct.forced_response(P, T1, U[:, :11], X0, return_x=True)
    a2 = ct.forced_response(P, T2, U[:, 10:], a1.states[:, -1])
    b = ds.forced_response(G, T, U, X0)
    assert rel(b.outputs, np.hstack([a1.outputs, a2.outputs[:, 1:]])) < 1e-12


def test_step_groups_merge_rounding_differences():
    from descriptor.timeresp._simulation import step_groups

    hs, gid = step_groups(np.linspace(0, 7, 1001))  # steps differ in the last bits
    assert hs.size == 1 and hs[0] == pytest.approx(0.007, rel=1e-14)
    hs, gid = step_groups(np.r_[0.0, 0.1, 0.2, 0.4, 0.6, 0.7])
    assert hs.size == 2 and gid.tolist() == [0, 0, 1, 1, 0]


@given(st.integers(0, 10_000))
def test_index1_property_matches_to_ss(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 7))
    r = int(rng.integers(1, n))
    G, P = index1_pair(rng, n=n, r=r, m=1, p=2)
    T = np.linspace(0, 3, 61)
    U = np.cos(T * rng.uniform(0.5, 3))
    assert rel(ds.forced_response(G, T, U).outputs, ct.forced_response(P, T, U).outputs) < 1e-9


def test_zoh_strict_and_consistent_steps():
    E = np.array([[1.0, 0, 0], [0, 0, 1], [0, 0, 0]])
    G = ds.dss(np.diag([-1.0, 1, 1]), [[1], [0], [-1]], [[1, 1, 0]], 0, E)
    T = np.arange(4.0)
    with pytest.raises(ds.InputDerivativeError, match="order 1"):
        ds.forced_response(G, T, [0.0, 1.0, 1.0, 0.0], interpolation="zoh", strict=True)
    # X0 consistent with a unit step (x3 = 1, x2 = u' = 0): strict passes, no impulse
    r = ds.step_response(G, T, X0=[0.0, 0.0, 1.0], strict=True)
    assert r.impulses == ()
    np.testing.assert_allclose(r.outputs, 1 - np.exp(-T), atol=1e-14)


def test_consistent_initial_state_discrete_and_identity():
    G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]], dt=1)
    c = ds.consistent_initial_state(G, [0.0, 0.0], [2.0], du0=[[5.0]])  # u[0], u[1]
    np.testing.assert_allclose(c.nearest, [5.0, 2.0])  # x1[0] = u[1], x2[0] = u[0]
    assert c.impulse.state_coefficients.shape == (0, 2) and not c.consistent
    with pytest.raises(ds.InputDerivativeError, match=r"sample u\[1\]"):
        ds.consistent_initial_state(G, [0.0, 0.0], [2.0], du0=np.zeros((0, 1)))
    P = ct.ss([[-1.0]], [[1.0]], [[1.0]], 0)
    c = ds.consistent_initial_state(P, [3.0], [1.0])
    assert c.consistent and c.distance == 0.0 and "consistent=True" in repr(c)


def test_forced_response_of_a_list():
    s = ct.tf("s")
    resp = ds.forced_response([1 / (s + 1), s + 1], [0.0, 0.5, 1.0], 1.0)
    assert isinstance(resp, ct.TimeResponseList) and len(resp) == 2
    assert resp[0].impulses == ()  # proper, x(0-) = 0 consistent
    (imp,) = resp[1].impulses  # s + 1 applied to a unit step switched on at 0: delta
    np.testing.assert_allclose(imp.output_coefficients, [[1.0]], atol=1e-14)
    np.testing.assert_allclose(resp[1].outputs, [1.0, 1.0, 1.0], atol=1e-14)


def test_lists_equal_the_single_responses_with_long_keyword_names():
    """A list gives one response per system, as the single calls with the same arguments."""
    s = ct.tf("s")
    systems = [1 / (s + 1), (s**2 + 1) / (s + 2)]  # proper, and improper (a delta)
    T = np.linspace(0, 2, 9)
    for func, kw in (
        (ds.step_response, {"timepts": T, "initial_state": 0.0}),
        (ds.impulse_response, {"timepts": T, "output_indices": 0}),
        (ds.initial_response, {"timepts": T}),
        (ds.forced_response, {"timepts": T, "inputs": np.sin(T)}),
    ):
        resp = func(systems, **kw)
        assert isinstance(resp, ct.TimeResponseList) and len(resp) == 2
        for sys, r in zip(systems, resp, strict=True):
            one = func(sys, **kw)
            np.testing.assert_array_equal(r.time, one.time)
            np.testing.assert_array_equal(r.outputs, one.outputs)
            assert len(r.impulses) == len(one.impulses)
    # a final time: one common vector (python-control's rule), ending there
    resp = ds.step_response(systems, 3.0)
    assert resp[0].time[-1] == resp[1].time[-1] == 3.0
    with pytest.raises(TypeError, match="unrecognized keyword"):
        ds.step_response(systems, T, bogus=1)
    with pytest.raises(TypeError, match="together"):
        ds.step_response(systems, T, timepts=T)


def test_response_data_refuses_foreign_impulse_records():
    t = np.linspace(0, 1, 3)
    with pytest.raises(ArgumentError, match="Impulse records"):
        ds.DescriptorTimeResponseData(t, np.zeros(3), issiso=True, impulses=[(0.0, 1.0)])


def test_mimo_step_impulse_markers_by_trace():
    """Two inputs; only the second feeds the index-2 chain: the marker is in column 1."""
    E = np.array([[1.0, 0, 0], [0, 0, 1], [0, 0, 0]])
    G = ds.dss(np.diag([-1.0, 1, 1]), [[1, 0], [0, 0], [0, -1]], [[1, 1, 0]], 0, E)
    r = ds.step_response(G, np.linspace(0, 2, 11))
    assert [(imp.trace, imp.impulsive) for imp in r.impulses] == [(1, True)]
    np.testing.assert_allclose(r.impulses[0].output_coefficients, [[1.0]])
    axes = np.atleast_2d(r.plot().axes)
    marked = [[any(ln.get_marker() in "^v" for ln in ax.get_lines()) for ax in row] for row in axes]
    assert marked == [[False, True]]


def test_consistent_initial_state_repr_is_readable():
    """A jump without Dirac impulse (index 1) says "no impulse", not ``impulse_order=-1``;
    an index-2 chain (E = N_2, A = I) started inconsistently shows its delta term."""
    G = ds.dss([[-1, 0], [1, -1]], [[1], [0]], [[0, 1]], 0, [[1, 0], [0, 0]])
    c = ds.consistent_initial_state(G, [1.0, 0.0])
    text = repr(c)
    assert not c.consistent and "no impulse" in text and "-1" not in text
    assert c.impulse.order == -1 and not c.impulse.impulsive  # documented meanings kept
    H = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])
    c = ds.consistent_initial_state(H, [1.0, 1.0])
    assert c.impulse.impulsive and "impulse=[delta]" in repr(c)
