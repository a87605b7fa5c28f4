"""python-control's frequency-domain functions on DescriptorStateSpace, and descriptor's plots.

For ``E = I`` every function is checked against the same function on the equivalent
``control.StateSpace`` (the reference).  For singular ``E`` the reference is the exactly
equal ``StateSpace`` of an impulse-free system (``to_ss``) or direct evaluation.
"""

import warnings

import control as ct
import matplotlib.pyplot as plt
import numpy as np
import pytest

import descriptor as ds
from descriptor.exceptions import ArgumentError, DescriptorWarning, DimensionError


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture
def pair():
    """A stable SISO StateSpace and the same system as a descriptor system (E = I)."""
    P = ct.ss([[-1, 2, 0], [-2, -1, 0], [0, 1, -5]], [[1], [0], [1]], [[1, 0, 1]], [[0]])
    return P, ds.dss(P)


def index1():
    """Index-1 system: finite poles -1 +- 2j and -0.5, one algebraic state."""
    A = np.array([[-1, 2, 0, 0], [-2, -1, 0, 1], [0, 0, -0.5, 0], [1, 0, 1, -1.0]])
    E = np.diag([1.0, 1, 1, 0])
    return ds.dss(A, [[1], [0], [1], [1]], [[1, 1, 0, 1]], [[0]], E, name="G1")


def test_evalfr(pair):
    P, G = pair
    for x in (1j, 0.3 + 2j, np.array([1j, 2j])):
        np.testing.assert_allclose(ct.evalfr(G, x), ct.evalfr(P, x), rtol=1e-12)


def test_frequency_response_default_range_and_values(pair):
    P, G = pair
    rG, rP = ct.frequency_response(G), ct.frequency_response(P)
    np.testing.assert_array_equal(rG.omega, rP.omega)  # same finite poles and zeros
    np.testing.assert_allclose(rG.frdata, rP.frdata, rtol=1e-11)
    mag, phase, omega = ct.frequency_response(G, [0.1, 1.0, 10.0])
    np.testing.assert_allclose(mag * np.exp(1j * phase), P(1j * omega), rtol=1e-12)


def test_frequency_range_uses_only_finite_poles_and_zeros():
    G = index1()
    P = G.to_ss()
    assert np.all(np.isfinite(G.poles())) and np.all(np.isfinite(G.zeros()))
    rG, rP = ct.frequency_response(G), ct.frequency_response(P)
    assert np.all(np.isfinite(rG.omega))
    np.testing.assert_allclose(rG.omega, rP.omega)
    np.testing.assert_allclose(rG.frdata, rP.frdata, rtol=1e-10)
    # a system without finite poles (G = s): python-control's default decades
    Gs = ds.dss(ct.tf("s"))
    r = ct.frequency_response(Gs)
    assert np.all(np.isfinite(r.omega)) and r.omega.size > 0
    np.testing.assert_allclose(r.frdata[0, 0], 1j * r.omega, rtol=1e-13)


def test_frd(pair):
    P, G = pair
    w = np.logspace(-1, 1, 7)
    np.testing.assert_allclose(ct.frd(G, w).frdata, ct.frd(P, w).frdata, rtol=1e-12)


def test_bode_plot_with_a_list_and_response_plot(pair):
    P, G = pair
    cplt = ct.bode_plot([G, P], omega=np.logspace(-1, 1, 20))
    lines = cplt.lines
    mags = [line.get_ydata() for line in lines[0, 0]]
    np.testing.assert_allclose(mags[0], mags[1], rtol=1e-11)
    assert isinstance(ct.frequency_response(G).plot(), ct.ControlPlot)


def test_python_control_bode_plot_needs_a_statespace_in_the_list(pair):
    # the gap that descriptor.bode_plot closes (python-control 0.10.2)
    _, G = pair
    with pytest.raises(AttributeError):
        ct.bode_plot(G)
    with pytest.raises(AttributeError):
        ct.bode_plot([G])


def test_descriptor_bode_plot(pair):
    P, G = pair
    w = np.logspace(-1, 1, 15)
    single = ds.bode_plot(G, w)
    ref = ct.bode_plot(P, w)
    np.testing.assert_allclose(
        single.lines[0, 0][0].get_ydata(), ref.lines[0, 0][0].get_ydata(), rtol=1e-11
    )
    plt.close("all")
    mixed = ds.bode_plot([G, P, ct.tf([1], [1, 1]), index1()], omega_limits=[0.1, 10], omega_num=30)
    assert len(mixed.lines[0, 0]) == 4
    plt.close("all")
    only = ds.bode_plot([index1(), ds.dss(ct.tf("s"))], Hz=True)
    assert len(only.lines[0, 0]) == 2
    plt.close("all")
    data = ds.bode_plot(ct.frequency_response(G, w))  # response data pass through
    assert len(data.lines[0, 0]) == 1


def test_nyquist_response(pair):
    P, G = pair
    rG, rP = ct.nyquist_response(G), ct.nyquist_response(P)
    assert rG.count == rP.count == 0
    np.testing.assert_allclose(rG.response, rP.response, rtol=1e-10)


def test_descriptor_nyquist_plot_uses_the_equal_statespace():
    # L = 2 / (s - 1): one unstable pole, closed loop 1 + L stable -> count -1 (CCW)
    L = ds.dss([[1, 0], [0, 1]], [[1], [1]], [[2, 0]], [[0]], [[1, 0], [0, 0]])  # index 1
    ref = ct.tf([2], [1, -1])
    assert ct.nyquist_response(ref).count == -1
    assert ct.nyquist_response(L.to_ss()).count == -1
    got = ds.nyquist_plot(L)
    want = ct.nyquist_plot(ref)
    x_got, x_want = (c.lines[0, 0][0].get_xdata() for c in (got, want))
    np.testing.assert_allclose(x_got, x_want, rtol=1e-10, atol=1e-12)


@pytest.mark.filterwarnings("ignore:number of encirclements was a non-integer:UserWarning")
def test_descriptor_nyquist_plot_warns_for_improper_systems():
    L = ds.dss([[1, 0], [0, 1]], [[1], [1]], [[2, 0]], [[0]], [[1, 0], [0, 0]])
    with pytest.warns(DescriptorWarning, match="improper transfer function"):
        cplt = ds.nyquist_plot([ds.dss(ct.tf([1, 1, 0], [1, 2])), L])  # s (s + 1) / (s + 2)
    assert isinstance(cplt, ct.ControlPlot)


def test_plots_refuse_bad_data_with_typed_errors(pair):
    # python-control fails deep inside (AttributeError, IndexError) on these
    _, G = pair
    for plot in (ds.bode_plot, ds.nyquist_plot):
        with pytest.raises(ArgumentError, match="got str"):
            plot("G")
        with pytest.raises(ArgumentError, match="got NoneType"):
            plot([G, None])
        with pytest.raises(ArgumentError, match="empty list"):
            plot([])
    mimo = ds.dss(ct.rss(3, 2, 2))
    with pytest.raises(DimensionError, match="SISO"):
        ds.nyquist_plot(mimo)
    with pytest.raises(DimensionError, match="SISO"):
        ds.nyquist_plot([G, ct.rss(2, 2, 1)])


def test_damp_bandwidth_dcgain(pair):
    P, G = pair
    for got, want in zip(ct.damp(G, doprint=False), ct.damp(P, doprint=False), strict=True):
        np.testing.assert_allclose(
            np.sort_complex(np.asarray(got, complex)),
            np.sort_complex(np.asarray(want, complex)),
            rtol=1e-10,
        )
    assert ct.bandwidth(G) == pytest.approx(ct.bandwidth(P), rel=1e-8)
    np.testing.assert_allclose(ct.dcgain(G), ct.dcgain(P), rtol=1e-12)
    G1 = index1()
    assert ct.bandwidth(G1) == pytest.approx(ct.bandwidth(G1.to_ss()), rel=1e-8)


def test_series_parallel_functions(pair):
    P, G = pair
    K = ct.tf([1, 2], [1, 5])
    w = 1j * np.logspace(-1, 1, 5)
    np.testing.assert_allclose(ct.series(G, K)(w), ct.series(P, K)(w), rtol=1e-11)
    np.testing.assert_allclose(ct.parallel(K, G)(w), ct.parallel(K, P)(w), rtol=1e-11)
    np.testing.assert_allclose(ct.feedback(G, K)(w), ct.feedback(P, K)(w), rtol=1e-10)


def test_discrete_frequency_response():
    Pd = ct.ss([[0.5, 0.1], [0, -0.3]], [[1], [1]], [[1, 0]], [[0]], dt=0.1)
    Gd = ds.dss(Pd)
    rG, rP = ct.frequency_response(Gd), ct.frequency_response(Pd)
    np.testing.assert_allclose(rG.omega, rP.omega)
    np.testing.assert_allclose(rG.frdata, rP.frdata, rtol=1e-11)


def test_many_frequencies_large_system_matches_statespace():
    rng = np.random.default_rng(0)
    n = 40
    A = rng.standard_normal((n, n)) - 8 * np.eye(n)
    P = ct.ss(A, rng.standard_normal((n, 2)), rng.standard_normal((2, n)), np.zeros((2, 2)))
    G = ds.dss(P)
    w = np.logspace(-2, 2, 400)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(G(1j * w), P(1j * w), rtol=1e-9, atol=1e-13)


# --------------------------------------------- evaluation under a diagonal equivalence


def _rescaled(G, dl, dr):
    """``(Dl A Dr, Dl B, C Dr, D, Dl E Dr)``: the same transfer matrix in other units of
    the states (``Dr``) and of the equations (``Dl``)."""
    dl, dr = np.asarray(dl, float), np.asarray(dr, float)
    return ds.dss(dl[:, None] * G.A * dr, dl[:, None] * G.B, G.C * dr, G.D, dl[:, None] * G.E * dr)


@pytest.mark.parametrize("k", [0, 2, 4, 6])
@pytest.mark.parametrize("which", ["both", "equations", "states"])
def test_evaluation_is_invariant_under_a_diagonal_equivalence(k, which):
    # constructed system: E = diag(1, 0), A = -I, B = [1; 1], C = [1, 1] is
    # G(s) = 1/(s+1) + 1 = (s+2)/(s+1) (closed form); the new-user reproducer is
    # k = 4, dl = dr = [1e-4, 1e4] ("both"), where G(1j) and dcgain gave inf+nanj
    d, one = np.array([10.0**-k, 10.0**k]), np.ones(2)
    dl, dr = {"both": (d, d), "equations": (d, one), "states": (one, d)}[which]
    G0 = ds.dss(-np.eye(2), [[1.0], [1.0]], [[1.0, 1.0]], 0, np.diag([1.0, 0.0]))
    G = _rescaled(G0, dl, dr)
    x = np.array([1j, 0, -3, 10j, 1e3j, -0.5 + 2j])
    exact = (x + 2) / (x + 1)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "singular matrix" RuntimeWarning
        values = G(x)
        dc = G.dcgain()
        r = ct.frequency_response(G, np.array([1.0, 10.0]))
    np.testing.assert_allclose(values, exact, rtol=1e-12)
    assert dc == pytest.approx(2.0, rel=1e-12)
    jw = 1j * np.array([1.0, 10.0])
    np.testing.assert_allclose(r.complex, (jw + 2) / (jw + 1), rtol=1e-12)


@pytest.mark.parametrize("k", [0, 4, 8])
def test_rlc_evaluation_under_state_scalings_and_at_its_poles(k):
    # rlc example: G(s) = [2; s] / (s^2 + 2 s + 2) (sympy: C (sE - A)^{-1} B of its integer
    # data); states and equations rescaled over 1e+-k/2; before the fix evaluation failed
    # (inf+nanj) from k = 4.  Over 1e+-6 the QZ form of the data loses 5 digits (its
    # backward error is normwise): such a system is to be balanced (descriptor.balance);
    # the evaluation balances only to decide whether a point is a pole, since balancing
    # a realization with rounding noise (a minimal realization) can cost more digits
    G0 = ds.load_example("rlc")
    rng = np.random.default_rng(k)
    d = 10.0 ** np.linspace(-k / 2, k / 2, G0.nstates)
    G = _rescaled(G0, rng.permutation(d), rng.permutation(d)[::-1])

    def exact(x):
        return np.array([2 / (x**2 + 2 * x + 2), x / (x**2 + 2 * x + 2)])

    w = np.logspace(-2, 2, 9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        values = G(1j * w)[:, 0, :]
        near = G(-1 + 1j + 1e-6)[:, 0]
    np.testing.assert_allclose(values, exact(1j * w), rtol=1e-9)
    np.testing.assert_allclose(near, exact(-1 + 1j + 1e-6), rtol=1e-7)  # |G| ~ 1e6 there
    np.testing.assert_allclose(G.dcgain().ravel(), [1.0, 0.0], atol=1e-12)
    # a genuine pole stays a pole: inf and the documented RuntimeWarning
    with pytest.warns(RuntimeWarning, match="singular matrix"):
        at_pole = G(-1 + 1j)
    assert np.all(np.isinf(at_pole.real))


@pytest.mark.parametrize("k", [0, 6])
def test_integrator_under_a_diagonal_equivalence_is_infinite_at_the_origin(k):
    # G(s) = 1/s + 1 (E = diag(1, 0), A = diag(0, -1), closed form): a pole at s = 0
    dl = np.array([10.0**-k, 10.0**k])
    G0 = ds.dss(np.diag([0.0, -1.0]), [[1.0], [1.0]], [[1.0, 1.0]], 0, np.diag([1.0, 0.0]))
    G = _rescaled(G0, dl, 3 * dl[::-1])
    assert np.isinf(G.dcgain())
    assert G(1e-9) == pytest.approx(1e9 + 1, rel=1e-12)
    assert G(1j) == pytest.approx(1 - 1j, rel=1e-12)
