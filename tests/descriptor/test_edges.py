"""Edges of the toolbox (issue 17, "Edges"): python-control's own entry points given a
descriptor system, pencil functions given a system, typed errors for bad arguments, and the
order of accuracy of the response of an improper system to a sampled smooth input.

Reference values:

* ``G1 = dss(-I, [1; 1], [1, 1], 0, diag(1, 0))`` is ``(s + 2) / (s + 1)`` (by hand:
  ``x1 = 1/(s+1) u``, ``x2 = u``), so its unit step response is ``y = 2 - exp(-t)``;
* ``Gs = dss(I, [0; -1], [1, 0], 0, [[0, 1], [0, 0]])`` is ``G(s) = s`` (``x2 = u``,
  ``x1 = x2'``), so ``y = u'``; the index-3 chain ``N x' = x + [0; 0; -1] u`` with
  ``y = x1`` gives ``y = u''``;
* the pencil ``L1 (+) L1^T (+) (s - 2) (+) N2`` of known Kronecker structure (right index 1,
  left index 1, finite eigenvalue 2, one infinite elementary divisor of degree 2), hidden by
  random orthogonal transformations.
"""

import warnings

import control as ct
import matplotlib
import numpy as np
import pytest
import scipy.linalg as sla

import descriptor as ds
from descriptor.exceptions import ArgumentError, UnsupportedOperationError

matplotlib.use("Agg")


def index1():
    return ds.dss(-np.eye(2), [[1.0], [1.0]], [[1.0, 1.0]], 0, np.diag([1.0, 0.0]))


def differentiator():
    return ds.dss(np.eye(2), [[0.0], [-1.0]], [[1.0, 0.0]], 0, [[0.0, 1.0], [0.0, 0.0]])


def second_derivative():
    return ds.dss(np.eye(3), [[0.0], [0.0], [-1.0]], [[1.0, 0.0, 0.0]], 0, np.diag([1.0, 1.0], 1))


SYSTEMS = {"index 1": index1, "G = s": differentiator}


# --------------------------------------------------------------------------------------------
# python-control's entry points
# --------------------------------------------------------------------------------------------

ENTRY_POINTS = {
    # python-control call -> the toolbox function its error must name
    "step_response": (lambda G: ct.step_response(G), "descriptor.step_response"),
    "impulse_response": (lambda G: ct.impulse_response(G), "descriptor.impulse_response"),
    "initial_response": (lambda G: ct.initial_response(G), "descriptor.initial_response"),
    "step_info": (lambda G: ct.step_info(G), "descriptor.step_info"),
    "bode_plot": (lambda G: ct.bode_plot(G), "descriptor.bode_plot"),
    "bode_plot list": (lambda G: ct.bode_plot([G, G]), "descriptor.bode_plot"),
    "nyquist_plot": (lambda G: ct.nyquist_plot(G), "descriptor.nyquist_plot"),
}


@pytest.mark.parametrize("system", sorted(SYSTEMS))
@pytest.mark.parametrize("entry", sorted(ENTRY_POINTS))
def test_python_control_entry_points_raise_a_typed_error_naming_the_toolbox_function(entry, system):
    call, replacement = ENTRY_POINTS[entry]
    G = SYSTEMS[system]()
    with pytest.raises(UnsupportedOperationError) as info:
        call(G)
    message = str(info.value)
    assert replacement in message, message
    assert f"control.{entry.split()[0]}" in message, message
    assert "'_isstatic'" not in message and "'plot_phase'" not in message


def test_the_error_is_also_an_attribute_error_so_hasattr_is_false():
    G = index1()
    assert not hasattr(G, "plot_phase") and not hasattr(G, "params")
    # python-control's protocol _isstatic is provided (a system is static iff E = 0 or n = 0)
    assert G._isstatic() is False
    assert ds.dss(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), 0, np.zeros((2, 2)))._isstatic()
    with pytest.raises(UnsupportedOperationError, match="not an array"):
        np.array(G)


@pytest.mark.parametrize("system", sorted(SYSTEMS))
def test_the_named_toolbox_functions_work_and_return_python_control_data(system):
    G = SYSTEMS[system]()
    T = np.linspace(0.0, 3.0, 61)
    r = ds.step_response(G, T)
    assert isinstance(r, ct.TimeResponseData)
    t, y = r
    if system == "index 1":  # (s + 2) / (s + 1): y = 2 - exp(-t)
        assert np.max(np.abs(y - (2.0 - np.exp(-t)))) < 1e-12
        info = ct.step_info(r.outputs, T)
        assert abs(info["SteadyStateValue"] - (2.0 - np.exp(-3.0))) < 1e-12
    else:  # G = s: the step gives a Dirac impulse at t = 0 and a zero smooth part
        assert np.max(np.abs(y)) == 0.0
        assert [imp.time for imp in r.impulses] == [0.0]
    for call in (
        lambda: ds.impulse_response(G, T),
        lambda: ds.initial_response(G, T, np.zeros(G.nstates)),
        lambda: ds.forced_response(G, T, np.sin(T)),
    ):
        assert isinstance(call(), ct.TimeResponseData)


@pytest.mark.parametrize("system", sorted(SYSTEMS))
def test_frequency_domain_entry_points_through_the_frequency_response_protocol(system):
    G = SYSTEMS[system]()
    omega = np.logspace(-1, 1, 7)
    frd = ct.frequency_response(G, omega)
    want = np.array([complex(G(1j * w)) for w in omega])
    exact = (1j * omega + 2) / (1j * omega + 1) if system == "index 1" else 1j * omega
    assert np.max(np.abs(want - exact)) < 1e-12 * np.max(np.abs(exact))
    assert np.max(np.abs(frd.complex.ravel() - exact)) < 1e-12 * np.max(np.abs(exact))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ct.bode_plot(frd)  # the route the error message names
        ct.nyquist_response(G).plot()
        ds.bode_plot(G)
        ds.nyquist_plot(G)
    matplotlib.pyplot.close("all")
    # python-control's functions that take a descriptor system directly
    assert abs(complex(ct.evalfr(G, 2j)) - complex(G(2j))) == 0.0
    fb = ct.feedback(G, ct.tf([1.0], [1.0, 3.0]))  # the descriptor system first: exact
    assert isinstance(fb, ds.DescriptorStateSpace)


def test_stability_margins_of_the_exact_transfer_function():
    """ct.stability_margins takes no descriptor system (it converts with its own
    _convert_to_transfer_function inside a try/except): the exact conversion G.to_tf() is the
    route.  Reference: L(s) = 4 / (s^2 + 3 s + 2), |L(jw)| = 1 at w^2 = (-5 + sqrt(73)) / 2."""
    L = ds.dss([[0.0, 1.0], [-2.0, -3.0]], [[0.0], [1.0]], [[4.0, 0.0]], 0, np.eye(2))
    with pytest.raises(ValueError):
        ct.stability_margins(L)
    gm, pm, sm, wpc, wgc, wms = ct.stability_margins(L.to_tf())
    assert abs(wgc - np.sqrt((-5 + np.sqrt(73.0)) / 2)) < 1e-10
    assert gm == np.inf
    # the toolbox's function does the exact conversion itself
    assert ds.stability_margins(L)[4] == wgc
    # an index-1 loop with an algebraic state: L(s) = 4 / (s^2 + 3 s + 2) again (x3 = x1)
    E = sla.block_diag(np.eye(2), [[0.0]])
    A = np.array([[0.0, 1.0, 0.0], [-2.0, -3.0, 0.0], [1.0, 0.0, -1.0]])
    L1 = ds.dss(A, [[0.0], [1.0], [0.0]], [[0.0, 0.0, 4.0]], 0, E)
    assert abs(ds.stability_margins(L1)[4] - wgc) < 1e-10
    with pytest.raises(ds.DimensionError):
        ds.stability_margins(ds.append(L, L))


def test_step_info_of_a_descriptor_system():
    """G1 = (s + 2) / (s + 1): y = 2 - exp(-t), no overshoot, final value 2, 2 % settling at
    exp(-t) = 0.04 (t = ln 25) and a rise from 10 % to 90 % of the final value, y = 0.2 ...
    1.8, that starts at t = 0 (y(0+) = 1 > 0.2) and ends at t = ln 5."""
    T = np.linspace(0.0, 10.0, 20001)
    info = ds.step_info(index1(), T)
    assert abs(info["SteadyStateValue"] - 2.0) < 1e-12 and info["Overshoot"] == 0.0
    assert abs(info["SettlingTime"] - np.log(25.0)) < 1e-3
    assert abs(info["RiseTime"] - np.log(5.0)) < 1e-3
    # a python-control transfer function gives python-control's numbers
    P = ct.tf([1.0], [1.0, 0.4, 1.0])
    T = np.linspace(0.0, 40.0, 4001)
    mine, theirs = ds.step_info(P, T), ct.step_info(P, T)
    for key in theirs:
        assert abs(mine[key] - theirs[key]) <= 1e-9 * max(1.0, abs(theirs[key])), key
    with pytest.raises(ds.ImpulsiveSystemError, match="Dirac"):
        ds.step_info(differentiator())


# --------------------------------------------------------------------------------------------
# pencil functions given a system; typed errors at the API edge
# --------------------------------------------------------------------------------------------


def known_pencil(seed=0):
    """L1 (+) L1^T (+) (s - 2) (+) N2, 6 x 6, hidden by orthogonal Q, Z."""
    E = sla.block_diag([[1.0, 0.0]], [[1.0], [0.0]], [[1.0]], [[0.0, 1.0], [0.0, 0.0]])
    A = sla.block_diag([[0.0, 1.0]], [[0.0], [1.0]], [[2.0]], np.eye(2))
    rng = np.random.default_rng(seed)
    Q = np.linalg.qr(rng.standard_normal((6, 6)))[0]
    Z = np.linalg.qr(rng.standard_normal((6, 6)))[0]
    return Q @ A @ Z, Q @ E @ Z


def same_structure(a, b):
    keys = ("shape", "normal_rank", "infinite_divisors", "right_indices", "left_indices", "tol")
    return all(getattr(a, k) == getattr(b, k) for k in keys) and np.array_equal(
        a.finite_eigenvalues, b.finite_eigenvalues
    )


@pytest.mark.parametrize("system", sorted(SYSTEMS))
def test_pencil_functions_accept_a_system(system):
    G = SYSTEMS[system]()
    assert ds.is_regular(G) is True and ds.is_regular(G) == ds.is_regular(G.A, G.E)
    a, b, c = ds.pencil_structure(G), ds.pencil_structure(G.A, G.E), ds.structure(G)
    for st in (b, c):
        assert same_structure(a, st)
    w = ds.weierstrass(G)
    n, nf = G.nstates, w.n_finite
    PEQ, PAQ = w.P @ G.E @ w.Q, w.P @ G.A @ w.Q
    assert np.allclose(PEQ[:nf, :nf], np.eye(nf), atol=1e-12)
    assert np.allclose(PAQ[nf:, nf:], np.eye(n - nf), atol=1e-12)
    assert np.allclose(PEQ[nf:, nf:], w.N, atol=1e-12)


def test_pencil_functions_accept_a_statespace_as_the_pencil_sI_minus_A():
    P = ct.ss([[-1.0, 2.0], [0.0, -3.0]], [[1.0], [1.0]], [[1.0, 0.0]], 0)
    st = ds.pencil_structure(P)
    assert st.regular and st.index == 0
    assert np.allclose(np.sort(st.finite_eigenvalues.real), [-3.0, -1.0])


def test_a_singular_pencil_of_known_structure():
    A, E = known_pencil()
    assert not ds.is_regular(A, E)
    st = ds.pencil_structure(A, E)
    assert st.right_indices == (1,) and st.left_indices == (1,)
    assert st.infinite_divisors == (2,) and st.normal_rank == 5
    assert np.allclose(st.finite_eigenvalues, [2.0], atol=1e-10)


@pytest.mark.parametrize(
    "call",
    [
        lambda G: ds.is_regular(G.A),
        lambda G: ds.is_regular(G, G.E),
        lambda G: ds.pencil_structure(ct.tf([1.0], [1.0, 1.0])),
        lambda G: ds.weierstrass(G.A),
        lambda G: ds.index(G.A, G.E),
        lambda G: ds.structure(G.A, G.E),
        lambda G: ds.index(G, rtol="x"),
        lambda G: ds.index(G, atol=[1.0, 2.0]),
        lambda G: ds.index(G, rtol=1j),
        lambda G: ds.index(G, rtol=True),
        lambda G: ds.index(G, atol=np.nan),
        lambda G: ds.structure(G, rtol=-1e-3),
        lambda G: ds.is_regular(G, atol="big"),
        lambda G: ds.tolerance.rank_tolerance(G.A, rtol=object()),
    ],
)
def test_bad_arguments_give_argument_errors(call):
    with pytest.raises(ArgumentError) as info:
        call(index1())
    assert type(info.value) is ArgumentError
    assert str(info.value)


def test_the_error_for_two_matrices_names_the_pencil_function():
    G = index1()
    with pytest.raises(ArgumentError, match=r"pencil_structure\(A, E\)\.index"):
        ds.index(G.A, G.E)


# --------------------------------------------------------------------------------------------
# sampled smooth inputs of improper systems
# --------------------------------------------------------------------------------------------


def _errors(G, steps, exact, deriv_order, **options):
    out = []
    for h in steps:
        T = np.arange(0.0, 2.0 + h / 2, h)
        r = ds.forced_response(G, T, np.sin(T), **options)
        e = np.abs(r.outputs - exact(T))
        out.append((e.max(), e[2:-2].max(), r))
    return out


def test_foh_differentiates_sampled_smooth_inputs_to_second_order_at_interior_samples():
    """G = s, u = sin t: y = cos t (exact derivative).  With foh the output between the
    samples is the slope of the segment; at an interior sample, where the slope jumps, it
    is the symmetric value (mean of the two slopes), the central difference: error
    h^2 max|u^(3)| / 6, ratio 4 when the step halves (the issue's 2.5e-3 at h = 5 ms was the
    forward difference, first order).  The end samples are one-sided (T[-1]: the slope of
    the last segment, first order); hermite with estimated derivatives is second order
    there too."""
    G = differentiator()
    steps = [0.01, 0.005, 0.0025, 0.00125]
    foh = _errors(G, steps, np.cos, 1)
    est = _errors(G, steps, np.cos, 1, interpolation="hermite", input_derivatives="estimate")
    for k in range(len(steps) - 1):
        assert 3.9 < foh[k][1] / foh[k + 1][1] < 4.1  # interior samples
        assert 3.7 < est[k][0] / est[k + 1][0] < 4.3  # all samples
    h = steps[1]
    assert abs(foh[1][1] - h**2 / 6) < 0.01 * h**2  # max |u^(3)| = |cos 0| = 1
    # the last sample: backward difference, error h/2 |u''(2)| = h sin(2) / 2
    r = foh[1][2]
    assert abs(abs(r.outputs[-1] - np.cos(2.0)) - h * np.sin(2.0) / 2) < 0.01 * h
    assert est[1][0] < 1e-5
    for _, _, r in foh + est:  # u(0) = 0 = x(0-): only the jump of u' at t = 0
        assert [imp.time for imp in r.impulses] == [0.0]


@pytest.mark.parametrize("a", [1e-6, 1.0, 1e6])
def test_foh_symmetric_values_are_invariant_under_time_scaling(a):
    """t -> a t: u = sin(t / a), y = cos(t / a) / a: the relative error is unchanged."""
    G = differentiator()
    T = a * np.arange(0.0, 2.0 + 0.0025, 0.005)
    r = ds.forced_response(G, T, np.sin(T / a))
    err = np.max(np.abs(a * r.outputs - np.cos(T / a))[1:-1])
    assert abs(err - 0.005**2 / 6) < 1e-8


def test_estimated_derivatives_for_index_3_have_no_interior_impulses():
    """y = u'' for u = sin t: second order at the interior samples, impulses only at t = 0
    (the input is switched on there with u'(0) = 1), while foh has one at every sample."""
    G = second_derivative()
    steps = [0.01, 0.005]
    est = _errors(
        G, steps, lambda t: -np.sin(t), 2, interpolation="hermite", input_derivatives="estimate"
    )
    assert 3.7 < est[0][1] / est[1][1] < 4.3
    assert est[1][1] < 1e-5
    assert all([imp.time for imp in r.impulses] == [0.0] for _, _, r in est)
    T = np.arange(0.0, 2.0 + 0.005, 0.01)
    assert len(ds.forced_response(G, T, np.sin(T)).impulses) > 100


@pytest.mark.parametrize("a", [1e-6, 1.0, 1e6])
def test_estimated_derivatives_are_invariant_under_time_scaling(a):
    """Time t -> a t: u(t) = sin(t / a), y = u' = cos(t / a) / a (relative error unchanged)."""
    G = differentiator()
    T = a * np.arange(0.0, 2.0 + 0.0025, 0.005)
    r = ds.forced_response(
        G, T, np.sin(T / a), interpolation="hermite", input_derivatives="estimate"
    )
    err = np.max(np.abs(a * r.outputs - np.cos(T / a)))
    assert err < 1e-5


def test_estimated_derivatives_for_a_proper_system_and_bad_option():
    """A proper system gets the C^1 cubic Hermite interpolant: its slow part is exact for
    polynomial inputs of degree 3 (x' = -x + u with u = t^2: x = t^2 - 2 t + 2 - 2 e^-t)."""
    G = ds.dss([[-1.0]], [[1.0]], [[1.0]], 0, [[1.0]])
    T = np.linspace(0.0, 2.0, 41)
    r = ds.forced_response(G, T, T**2, interpolation="hermite", input_derivatives="estimate")
    assert np.max(np.abs(r.outputs - (T**2 - 2 * T + 2 - 2 * np.exp(-T)))) < 1e-12
    with pytest.raises(ArgumentError, match="estimate"):
        ds.forced_response(G, T, T, interpolation="hermite", input_derivatives="guess")
    with pytest.raises(ArgumentError, match="hermite"):
        ds.forced_response(G, T, T, input_derivatives="estimate")


def test_python_control_balanced_reduction_refuses_a_singular_E():
    # 1/((s+1)(s+2)) as an index-1 system: python-control's balanced_reduction reads A..D
    # and would ignore E (its dcgain came out 1.34 instead of 0.5)
    A = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-2.0, -3.0, -1.0]]
    G = ds.dss(A, [[0.0], [0.0], [1.0]], [[1.0, 0.0, 0.0]], 0, np.diag([1.0, 1.0, 0.0]))
    with pytest.raises(UnsupportedOperationError, match="descriptor.balanced_reduction"):
        ct.balanced_reduction(G, 1)
    # with E = I python-control's answer is right and is allowed (equal to the StateSpace's)
    Gi = ds.dss(np.diag([-1.0, -2.0]), [[1.0], [1.0]], [[1.0, 1.0]], 0, np.eye(2))
    Si = ct.ss(np.diag([-1.0, -2.0]), [[1.0], [1.0]], [[1.0, 1.0]], 0)
    assert np.isclose(
        ct.dcgain(ct.balanced_reduction(Gi, 1)), ct.dcgain(ct.balanced_reduction(Si, 1))
    )


def test_place_sdeg_of_the_wrong_type_is_an_argument_error():
    G = ds.dss(np.diag([1.0, -1.0]), np.ones((2, 1)), np.ones((1, 2)), 0, np.eye(2))
    with pytest.raises(ArgumentError, match="sdeg"):
        ds.place(G, sdeg="x")


# --------------------------------------------------------------------------------------------
# zeros under input and output scaling
# --------------------------------------------------------------------------------------------


def zero_system(seed=0):
    """G(s) = (s + 3) / ((s + 1)(s + 4)) with an algebraic state, hidden by orthogonal Q, Z.

    By hand: x2 = u / (s + 4), x1 = x2 / (s + 1), 0 = x1 - x3, y = x2 + 2 x3; one finite
    zero -3 and one infinite zero of order 1 (relative degree 1)."""
    A = np.array([[-1.0, 1.0, 0.0], [0.0, -4.0, 0.0], [1.0, 0.0, -1.0]])
    E = np.diag([1.0, 1.0, 0.0])
    B = np.array([[0.0], [1.0], [0.0]])
    C = np.array([[0.0, 1.0, 2.0]])
    rng = np.random.default_rng(seed)
    Q = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    Z = np.linalg.qr(rng.standard_normal((3, 3)))[0]
    return Q @ A @ Z, Q @ B, C @ Z, np.zeros((1, 1)), Q @ E @ Z


def improper_zero_system():
    """G(s) = s + 2 (G = s of ``differentiator`` plus D = 2): finite zero -2."""
    G = differentiator()
    return G.A, G.B, G.C, np.array([[2.0]]), G.E


@pytest.mark.parametrize("a", [1e-6, 1.0, 1e6])
@pytest.mark.parametrize("b", [1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9])
@pytest.mark.parametrize("c", [1e-6, 1.0, 1e6])
@pytest.mark.parametrize("case", ["strictly proper", "improper"])
def test_zeros_are_invariant_under_input_output_and_time_scaling(case, c, b, a):
    """u -> u / b, y -> c y (B -> bB, C -> cC, D -> bcD) leaves the zeros unchanged; time
    t -> t / a (A -> aA, B -> aB: G(s) -> G(s / a)) scales them by a.  Before the fix,
    G.zeros() returned -1 instead of -3 for a = 1e-6, b = 1e9 (AG08BD's threshold grew
    with ||B||)."""
    A, B, C, D, E = zero_system() if case == "strictly proper" else improper_zero_system()
    exact = -3.0 if case == "strictly proper" else -2.0
    G = ds.dss(a * A, a * b * B, c * C, b * c * D, E)
    z = G.zeros()
    assert z.size == 1 and abs(z[0] / a - exact) < 1e-8 * abs(exact)
    zs = ds.system_zeros(G)
    assert zs.invariant_zeros.size == 1 and abs(zs.invariant_zeros[0] / a - exact) < 1e-8 * 3
    ref = ds.system_zeros(ds.dss(A, B, C, D, E))
    assert zs.infinite_zero_orders == ref.infinite_zero_orders
    if case == "strictly proper":
        assert zs.infinite_zero_orders == (1,)


# --------------------------------------------------------------------------------------------
# place_pd: the chosen design does not depend on the time unit
# --------------------------------------------------------------------------------------------


def pd_cases():
    """(A, E, B, poles): the issue's 2 x 2 system (rank [E, B] = n) and a random 4 x 4
    system with rank E = 3 and two inputs (its free completion has a rank-deficient
    open-loop part, whose polar factor used to follow rounding errors)."""
    rng = np.random.default_rng(1)
    rng.standard_normal((2, 2))
    A4 = rng.standard_normal((4, 4))
    E4 = np.diag([1.0, 1.0, 1.0, 0.0]) @ rng.standard_normal((4, 4))
    B4 = rng.standard_normal((4, 2))
    return {
        "2x2": (np.diag([-1.0, 1.0]), np.diag([1.0, 0.0]), np.ones((2, 1)), [-1.0, -2.0]),
        "4x4": (A4, E4, B4, [-1.0, -2.0, -3.0, -4.0]),
    }


@pytest.mark.parametrize("a", [1e-6, 3.7e-3, 0.3, 1.9, 5.1e2, 1e6])
@pytest.mark.parametrize("case", ["2x2", "4x4"])
def test_place_pd_design_is_invariant_under_time_scaling(case, a):
    """A -> aA, poles -> a poles: u = -Kp x - Kd x' with Kd in the units of Kp times
    seconds, so the same design is Kp -> a Kp, Kd -> Kd (the closed loop (E + B Kd,
    a (A - B Kp)) is the original one in the new time unit).  The gain term of the search
    is ||Kp|| tau + ||Kd|| with tau = ||E|| / ||A||; before, ||Kp|| + ||Kd|| in the user's
    units chose a different design for a != 1 (Kp differing by a factor 2.6 at a = 0.3)."""
    A, E, B, p = pd_cases()[case]
    C = np.eye(A.shape[0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = ds.place_pd(ds.dss(A, B, C, 0, E), p)
        d = ds.place_pd(ds.dss(a * A, B, C, 0, E), a * np.asarray(p))
    assert np.linalg.norm(d.Kp / a - ref.Kp) < 1e-9 * np.linalg.norm(ref.Kp)
    assert np.linalg.norm(d.Kd - ref.Kd) < 1e-9 * np.linalg.norm(ref.Kd)
    assert np.allclose(np.sort_complex(d.poles / a), np.sort_complex(ref.poles), rtol=1e-9)
    # the closed loop's poles are the requested ones (residual of the generalized eigenproblem)
    lam = sla.eigvals(a * (A - B @ ref.Kp), E + B @ ref.Kd)
    assert np.allclose(np.sort(lam.real) / a, np.sort(p), rtol=1e-8)


@pytest.mark.parametrize("a", [1e-6, 1.0, 1e6])
def test_place_pd_sdeg_stabilizes_only(a):
    """place_pd(sys, sdeg=...): an impulse-controllable system gets Kd = 0 and place's
    stabilize-only gain (eigenvalue 2 reflected to -3, -1 kept; by hand); the system
    E = [[0, 1], [0, 0]], A = I, B = [1; 0] is not impulse controllable by proportional
    feedback (place refuses it) but by PD (rank [E, B] = 1, rank [E, B, A S_EB] = 2): an
    impulse-free closed loop with one finite pole left of sdeg.  Time scaling a: the same
    design in the new unit."""
    G = ds.dss(
        a * np.diag([2.0, -1.0, 1.0]), [[1.0], [0.0], [1.0]], np.eye(3), 0, np.diag([1.0, 1, 0])
    )
    d = ds.place_pd(G, sdeg=-0.5 * a)
    assert np.allclose(np.sort(d.poles.real) / a, [-3.0, -1.0], rtol=1e-10)
    assert np.all(d.Kd == 0.0) and d.index <= 1
    dp = ds.place(G, sdeg=-0.5 * a)
    assert np.allclose(d.Kp, dp.K, rtol=1e-12, atol=1e-15 * np.abs(dp.K).max())
    G2 = ds.dss(a * np.eye(2), [[1.0], [0.0]], np.eye(2), 0, [[0.0, 1.0], [0.0, 0.0]])
    with pytest.raises(ds.InfeasiblePlacementError):
        ds.place(G2, sdeg=-0.5 * a)
    d2 = ds.place_pd(G2, sdeg=-0.5 * a)
    assert d2.index <= 1 and d2.poles.size == 1 and d2.poles[0].real / a < -0.5
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lam = sla.eigvals(a * np.eye(2) - G2.B @ d2.Kp, G2.E + G2.B @ d2.Kd)
    assert np.allclose(lam[np.isfinite(lam)] / a, d2.poles / a, rtol=1e-10)
    with pytest.raises(ArgumentError, match="sdeg"):
        ds.place_pd(G, sdeg="x")
    with pytest.raises(ArgumentError, match="poles"):
        ds.place_pd(G)


def test_structure_report_prints_small_poles_and_gains_that_assign_too_few_poles():
    """The report of a system with poles -1e-9 +- 2e-9j (by hand) shows them with their
    significant digits; pd_design_from_gains with Kd = 0 on E = diag(1, 0) assigns one
    finite pole, and says so (not "ill-conditioned")."""
    G = ds.dss(1e-9 * np.array([[-1.0, 2.0], [-2.0, -1.0]]), np.ones((2, 1)), np.ones((1, 2)), 0,
               np.eye(2))  # fmt: skip
    text = str(ds.structure_report(G))
    assert "[-1e-09+2e-09j, -1e-09-2e-09j]" in text, text
    A, E, B = np.diag([-1.0, 1.0]), np.diag([1.0, 0.0]), np.ones((2, 1))
    G = ds.dss(A, B, [[1.0, 1.0]], 0, E)
    with pytest.raises(ds.InfeasiblePlacementError) as info:
        ds.pd_design_from_gains(G, np.zeros((1, 2)), np.zeros((1, 2)), [-1.0, -2.0])
    message = str(info.value)
    assert "assign 1 finite closed-loop poles" in message and "2 poles were given" in message
    assert "ill-conditioned" not in message
