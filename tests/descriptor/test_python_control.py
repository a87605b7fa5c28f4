"""python-control's own entry points given a descriptor system (issue 17, "Edges").

Where python-control dispatches through a method or protocol of the system
(``sys.sample``, ``sys.minreal``, ``sys.feedback``, ``sys.frequency_response`` / ``sys(s)``,
``sys._isstatic``, the reflected operators), the answer must be the exact one of the
descriptor system, compared here with the toolbox's own functions and with closed forms;
everywhere else the call must end in a typed
:class:`~descriptor.exceptions.UnsupportedOperationError` that names the python-control
function and the toolbox function to call (never python-control computing with ``A`` and
ignoring ``E``, never a bare ``AttributeError: _isstatic``, never a dropped impulse).

Reference systems (closed forms by hand):

* ``G1 = dss(-I, [1; 1], [1, 1], 0, diag(1, 0))`` is ``(s + 2) / (s + 1)``;
* ``Gs = dss(I, [0; -1], [1, 0], 0, [[0, 1], [0, 0]])`` is ``G(s) = s`` (improper: the step
  response has a Dirac impulse at ``t = 0``);
* ``G3``: the index-3 chain ``N x' = x + [0; 0; -1] u``, ``y = x1``: ``G(s) = s^2``;
* ``Gm = dss(diag(-1, -2, 1), [1; 1; 1], [1, 0, 1], 0, diag(1, 1, 0))`` is
  ``1 / (s + 1) - 1`` (the mode -2 is unobservable, ``x3 = -u``): minimal order 1;
* zoh of ``1 / (s + 1)`` with period ``h`` is ``(1 - e^-h) / (z - e^-h)``; Tustin of ``s``
  is ``(2 / h) (z - 1) / (z + 1)``.
"""

import copy
import pickle

import control as ct
import numpy as np
import pytest

import descriptor as ds
from descriptor.exceptions import UnsupportedAttributeError, UnsupportedOperationError


def index1():
    return ds.dss(-np.eye(2), [[1.0], [1.0]], [[1.0, 1.0]], 0, np.diag([1.0, 0.0]))


def differentiator():
    return ds.dss(np.eye(2), [[0.0], [-1.0]], [[1.0, 0.0]], 0, [[0.0, 1.0], [0.0, 0.0]])


def second_derivative():
    return ds.dss(np.eye(3), [[0.0], [0.0], [-1.0]], [[1.0, 0.0, 0.0]], 0, np.diag([1.0, 1.0], 1))


def nonminimal():
    A, E = np.diag([-1.0, -2.0, 1.0]), np.diag([1.0, 1.0, 0.0])
    return ds.dss(A, np.ones((3, 1)), [[1.0, 0.0, 1.0]], 0, E)


def discrete_index1():
    return ds.dss(0.5 * np.eye(2), [[1.0], [1.0]], [[1.0, 1.0]], 0, np.diag([1.0, 0.0]), dt=0.1)


SYSTEMS = {
    "index 1": index1,
    "G = s": differentiator,
    "G = s^2": second_derivative,
    "discrete": discrete_index1,
}
T = np.linspace(0.0, 3.0, 31)

TIME_RESPONSES = {
    # python-control call -> (its name, the toolbox function the error must name)
    "step_response(G)": (lambda G: ct.step_response(G), "step_response"),
    "step_response(G, T)": (lambda G: ct.step_response(G, T), "step_response"),
    "step_response(G, 5.0)": (lambda G: ct.step_response(G, 5.0), "step_response"),
    "impulse_response(G)": (lambda G: ct.impulse_response(G), "impulse_response"),
    "impulse_response(G, T)": (lambda G: ct.impulse_response(G, T), "impulse_response"),
    "initial_response(G)": (lambda G: ct.initial_response(G), "initial_response"),
    "initial_response(G, T, X0)": (
        lambda G: ct.initial_response(G, T, np.ones(G.nstates)),
        "initial_response",
    ),
    "forced_response(G, T, U)": (lambda G: ct.forced_response(G, T, np.sin(T)), "forced_response"),
    "step_info(G)": (lambda G: ct.step_info(G), "step_info"),
    "step_info(G, T)": (lambda G: ct.step_info(G, T), "step_info"),
}


@pytest.mark.parametrize("system", sorted(SYSTEMS))
@pytest.mark.parametrize("call", sorted(TIME_RESPONSES))
def test_time_responses_raise_a_typed_error_naming_the_toolbox_function(call, system):
    """With or without a time vector: never python-control's own TypeError, never
    ``AttributeError: _isstatic``, never a response computed from A alone (which would drop
    the impulse of G = s and the algebraic part of G1)."""
    G = SYSTEMS[system]()
    run, name = TIME_RESPONSES[call]
    with pytest.raises(UnsupportedOperationError) as info:
        run(G)
    message = str(info.value)
    assert f"control.{name} cannot take a descriptor system" in message, message
    assert f"descriptor.{name}" in message, message
    assert "_isstatic" not in message


def test_the_toolbox_functions_named_give_the_exact_responses():
    """(s + 2) / (s + 1): step 2 - e^-t, impulse delta(t) + e^-t (smooth part e^-t);
    G = s: step = a Dirac impulse at t = 0 (smooth part 0)."""
    t, y = ds.step_response(index1(), T)
    assert np.max(np.abs(y - (2.0 - np.exp(-t)))) < 1e-12
    r = ds.impulse_response(index1(), T)
    assert np.max(np.abs(r.outputs - np.exp(-T))) < 1e-12
    assert [imp.time for imp in r.impulses] == [0.0]
    r = ds.step_response(differentiator(), T)
    assert np.max(np.abs(r.outputs)) == 0.0 and [imp.time for imp in r.impulses] == [0.0]


@pytest.mark.parametrize(
    "call, name, replacement",
    [
        (lambda G: ct.ss(G), "ss", "descriptor.to_ss"),
        (lambda G: ct.tf(G), "tf", "descriptor.to_tf"),
        (lambda G: ct.lqr(G, np.eye(2), np.eye(1)), "lqr", "descriptor.lqr"),
        (lambda G: ct.lqe(G, np.eye(1), np.eye(1)), "lqe", "descriptor.lqe"),
        (lambda G: ct.root_locus_map(G), "root_locus_map", "descriptor.to_tf"),
        (lambda G: ct.norm(G), "system_norm", "descriptor.norm(sys, p)"),
        (lambda G: ct.system_norm(G, "inf"), "system_norm", "descriptor.system_norm"),
        (lambda G: ct.feedback(ct.tf([1.0], [1.0, 3.0]), G), "feedback", "descriptor.feedback"),
        (lambda G: ct.feedback(1.0, G), "feedback", "descriptor.feedback"),
        (lambda G: ct.bode_plot(G), "bode_plot", "descriptor.bode_plot"),
        (lambda G: ct.nyquist_plot(G), "nyquist_plot", "descriptor.nyquist_plot"),
    ],
)
@pytest.mark.parametrize("system", ["index 1", "G = s"])
def test_conversions_and_state_space_designs_raise_typed_errors(call, name, replacement, system):
    G = SYSTEMS[system]()
    with pytest.raises(UnsupportedOperationError) as info:
        call(G)
    message = str(info.value)
    assert f"control.{name}" in message and replacement in message, message


def test_stability_margins_prints_the_typed_message(capsys):
    """control.stability_margins catches every exception, prints its message and raises its
    own ValueError: the printed message names descriptor.stability_margins, which gives the
    margins of the exact transfer function (L = 4 / (s^2 + 3 s + 2) with an algebraic state:
    |L(jw)| = 1 at w^2 = (-5 + sqrt(73)) / 2)."""
    E = np.diag([1.0, 1.0, 0.0])
    A = np.array([[0.0, 1.0, 0.0], [-2.0, -3.0, 0.0], [1.0, 0.0, -1.0]])
    L = ds.dss(A, [[0.0], [1.0], [0.0]], [[0.0, 0.0, 4.0]], 0, E)
    with pytest.raises(ValueError):
        ct.stability_margins(L)
    assert "descriptor.stability_margins(sys)" in capsys.readouterr().out
    wgc = ds.stability_margins(L)[4]
    assert abs(wgc - np.sqrt((-5 + np.sqrt(73.0)) / 2)) < 1e-10


def test_type_tests_are_unchanged_by_the_guard():
    G = index1()
    assert G.__class__ is ds.DescriptorStateSpace and type(G) is ds.DescriptorStateSpace
    assert isinstance(G, ds.DescriptorStateSpace) and isinstance(G, ct.LTI)
    assert not isinstance(G, (ct.StateSpace, ct.TransferFunction))
    for H in (copy.copy(G), copy.deepcopy(G), pickle.loads(pickle.dumps(G))):
        assert type(H) is ds.DescriptorStateSpace
        assert abs(complex(H(1j)) - complex(G(1j))) == 0.0
    with pytest.raises(UnsupportedAttributeError):
        G.plot_phase  # noqa: B018
    assert issubclass(UnsupportedAttributeError, UnsupportedOperationError)
    assert issubclass(UnsupportedAttributeError, AttributeError)
    assert not issubclass(UnsupportedOperationError, AttributeError)


# --------------------------------------------------------------------------------------------
# entry points that dispatch through the system's own methods: exact answers
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["zoh", "tustin", "euler"])
def test_sample_system_dispatches_to_the_descriptor_method(method):
    G = index1()
    h = 0.1
    mine, theirs = ds.sample_system(G, h, method), ct.sample_system(G, h, method)
    assert isinstance(theirs, ds.DescriptorStateSpace) and theirs.dt == h
    z = np.exp(1j * np.linspace(0.1, 3.0, 7))
    assert np.max(np.abs(theirs(z) - mine(z))) == 0.0
    if method == "zoh":  # 1 + zoh(1 / (s + 1))
        a = np.exp(-h)
        assert np.max(np.abs(theirs(z) - (1.0 + (1.0 - a) / (z - a)))) < 1e-12


def test_sample_system_of_an_improper_system():
    """Tustin of G = s is (2 / h) (z - 1) / (z + 1); zoh of an impulsive system is refused
    with the toolbox's typed error (a step input gives a Dirac impulse)."""
    h = 0.1
    D = ct.sample_system(differentiator(), h, "tustin")
    z = np.exp(1j * np.linspace(0.1, 3.0, 7))
    exact = 2.0 / h * (z - 1) / (z + 1)
    assert np.max(np.abs(D(z) - exact)) < 1e-12 * np.max(np.abs(exact))
    with pytest.raises(ds.ImpulsiveSystemError):
        ct.sample_system(differentiator(), h, "zoh")


def test_minimal_realization_dispatches_to_the_descriptor_method():
    G = nonminimal()
    M = ct.minimal_realization(G)
    R = ds.minimal_realization(G)
    assert isinstance(M, ds.DescriptorStateSpace) and M.nstates == R.nstates == 1
    assert np.allclose(M.poles(), [-1.0], atol=1e-12)
    s = 1j * np.logspace(-1, 1, 5)
    assert np.max(np.abs(M(s) - (1.0 / (s + 1.0) - 1.0))) < 1e-12


@pytest.mark.parametrize("system", ["index 1", "G = s", "G = s^2"])
def test_frequency_response_and_evalfr_are_exact(system):
    G = SYSTEMS[system]()
    omega = np.logspace(-1, 1, 9)
    s = 1j * omega
    exact = {"index 1": (s + 2) / (s + 1), "G = s": s, "G = s^2": s**2}[system]
    frd = ct.frequency_response(G, omega)
    assert np.max(np.abs(frd.complex.ravel() - exact)) < 1e-12 * np.max(np.abs(exact))
    assert abs(complex(ct.evalfr(G, s[3])) - exact[3]) < 1e-12 * abs(exact[3])
    mag, phase, w = ct.frequency_response(G, omega)
    assert np.allclose(mag, np.abs(exact), rtol=1e-12)


@pytest.mark.parametrize("system", ["index 1", "G = s"])
def test_feedback_with_the_descriptor_system_first_and_reflected_operators(system):
    """control.feedback(G, P) calls G.feedback(P): the exact loop G / (1 + G P); the
    reflected operators (P * G, P + G, array * G) reach the descriptor class."""
    G = SYSTEMS[system]()
    P = ct.tf([1.0], [1.0, 3.0])
    s = 1j * np.logspace(-1, 1, 7)
    g, p = G(s), P(s)
    loops = {
        "ct.feedback(G, P)": (ct.feedback(G, P), g / (1 + g * p)),
        "ct.feedback(G, P, +1)": (ct.feedback(G, P, sign=1), g / (1 - g * p)),
        "ds.feedback(P, G)": (ds.feedback(P, G), p / (1 + p * g)),
        "P * G": (P * G, p * g),
        "P + G": (P + G, p + g),
        "ss(P) * G": (ct.ss(P) * G, p * g),
        "G * P": (G * P, g * p),
        "array * G": (np.array([[2.0]]) * G, 2.0 * g),
        "series(P, G)": (ct.series(P, G), g * p),
        "parallel(P, G)": (ct.parallel(P, G), p + g),
    }
    for label, (H, want) in loops.items():
        assert isinstance(H, ds.DescriptorStateSpace), label
        assert np.max(np.abs(H(s) - want)) < 1e-12 * np.max(np.abs(want)), label


def test_poles_zeros_dcgain_damp_through_python_control():
    G = index1()  # (s + 2) / (s + 1)
    assert np.allclose(ct.poles(G), [-1.0]) and np.allclose(ct.zeros(G), [-2.0])
    assert abs(ct.dcgain(G) - 2.0) < 1e-14
    wn, zeta, _ = ct.damp(G, doprint=False)
    assert np.allclose(wn, [1.0]) and np.allclose(zeta, [1.0])


def test_a_control_system_divided_by_a_descriptor_system_names_the_exact_way():
    """``TransferFunction / DescriptorStateSpace``: python-control converts the divisor
    before Python can try ``__rtruediv__``; the error named ``control.tf`` (which the user
    did not call).  It now names ``descriptor.dss(P) / G``, whose value is checked against
    the quotient of the values (reference: P(jw) / G(jw))."""
    from descriptor.exceptions import UnsupportedOperationError

    s = ct.tf("s")
    P, G = ct.tf(1, [1, 1]), ds.dss(2 + 0.5 * s)
    with pytest.raises(UnsupportedOperationError, match=r"descriptor\.dss\(P\) / G"):
        P / G
    Q = ds.dss(P) / G
    for w in (0.1, 1.0, 10.0):
        assert complex(Q(1j * w)) == pytest.approx(complex(P(1j * w)) / complex(G(1j * w)))
