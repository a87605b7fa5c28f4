"""System-level optimal design: lqr, dlqr, lqe, dlqe, lqg, care, dare (descriptor.optimal).

References: python-control 0.10 (``lqr``, ``dlqr``, ``lqe``, ``dlqe``, ``care``, ``dare``) for
E = I or nonsingular E; the duality of estimation and regulation; the steady-state error
covariance from a Lyapunov equation of the error system reduced in the test; the separation
of the LQG loop (block triangular in the coordinates (x, x - x_e)); the cost of a closed
loop from its finite eigenvectors (``_lqr_cases.closed_loop_cost``) for gains designed by
``descriptor.place`` with random poles.
"""

import warnings

import control as ct
import numpy as np
import pytest
import scipy.linalg as sla
from _lqr_cases import Case, closed_loop_cost, is_impulse_free, match
from hypothesis import given, settings
from hypothesis import strategies as st

import descriptor as ds
from descriptor.exceptions import ArgumentError, TimebaseError

#: hypothesis examples: more with ``pytest --heavy`` (the heavy profile)
HEAVY = settings.default.max_examples > 100


def _rel(a, b):
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(b).max())


def _plant(rng, n=5, m=2, p=2, dt=0):
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, m))
    C = rng.standard_normal((p, n))
    return ct.ss(A if not dt else A / 3, B, C, np.zeros((p, m)), dt)


# ------------------------------------------------------------------------------------------
# E = I: python-control
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(3))
def test_lqr_equals_python_control(seed):
    rng = np.random.default_rng(seed)
    P = _plant(rng)
    Q, R = np.eye(5), np.diag([1.0, 2.0])
    N = 0.1 * rng.standard_normal((5, 2))
    K0, S0, E0 = ct.lqr(P, Q, R)
    for K, S, E in (
        ds.lqr(P, Q, R),
        ds.lqr(ds.dss(P), Q, R),
        ds.lqr(P.A, P.B, Q, R),
        ds.lqr(P.A, P.B, Q, R, E=np.eye(5)),
    ):
        assert _rel(K, K0) < 1e-12 and _rel(S, S0) < 1e-12
        assert match(E, np.linalg.eigvals(P.A - P.B @ K0)) < 1e-10
    K1, S1, _ = ct.lqr(P, Q, R, N)
    for K, S, _ in (ds.lqr(P, Q, R, N), ds.lqr(P, Q, R, N=N), ds.lqr(P.A, P.B, Q, R, N)):
        assert _rel(K, K1) < 1e-12 and _rel(S, S1) < 1e-12
    K2, S2, _ = ct.lqr(P, Q, R, method="scipy")
    K, S, _ = ds.lqr(P, Q, R, method="scipy")
    assert _rel(K, K2) < 1e-12 and _rel(S, S2) < 1e-12


@pytest.mark.parametrize("seed", range(3))
def test_dlqr_equals_python_control(seed):
    rng = np.random.default_rng(10 + seed)
    P = _plant(rng, dt=0.1)
    Q, R = np.eye(5), np.diag([1.0, 2.0])
    N = 0.1 * rng.standard_normal((5, 2))
    for args in ((Q, R), (Q, R, N)):
        K0, S0, E0 = ct.dlqr(P, *args)
        for K, S, E in (ds.dlqr(P, *args), ds.lqr(P, *args), ds.dlqr(P.A, P.B, *args)):
            assert _rel(K, K0) < 1e-12 and _rel(S, S0) < 1e-12
            assert match(E, E0) < 1e-10


@pytest.mark.parametrize("seed", range(3))
def test_lqe_and_dlqe_equal_python_control(seed):
    rng = np.random.default_rng(20 + seed)
    P = _plant(rng)
    QN, RN = np.diag([1.0, 0.5]), np.diag([0.1, 0.2])
    L0, P0, E0 = ct.lqe(P, QN, RN)
    for L, Pm, E in (ds.lqe(P, QN, RN), ds.lqe(P.A, P.B, P.C, QN, RN)):
        assert _rel(L, L0) < 1e-12 and _rel(Pm, P0) < 1e-12
        assert match(E, np.linalg.eigvals(P.A - L0 @ P.C)) < 1e-10
    Pd = _plant(rng, dt=True)
    L0, P0, E0 = ct.dlqe(Pd, QN, RN)
    for L, Pm, E in (ds.dlqe(Pd, QN, RN), ds.lqe(Pd, QN, RN)):
        assert _rel(L, L0) < 1e-12 and _rel(Pm, P0) < 1e-12
        assert match(E, E0) < 1e-10


def test_lqe_cross_covariance_is_the_dual_regulator():
    """python-control does not implement NN; duality: L' = lqr(A', C', G QN G', RN, G NN)."""
    rng = np.random.default_rng(4)
    case = Case(rng, nf=3, orders=(1, 2), m=2)
    A, E = case.A, case.E
    G, C = rng.standard_normal((case.n, 2)), rng.standard_normal((2, case.n))
    QN, RN, NN = np.eye(2), 0.5 * np.eye(2), 0.2 * rng.standard_normal((2, 2))
    L, P, poles = ds.lqe(A, G, C, QN, RN, NN, E=E)
    K, S, polesK = ds.lqr(A.T, C.T, G @ QN @ G.T, RN, G @ NN, E=E.T)
    assert _rel(L, K.T) < 1e-12 and _rel(P, S) < 1e-12 and match(poles, polesK) < 1e-12
    assert is_impulse_free(A - L @ C, E)
    lam = sla.eigvals(A - L @ C, E)
    assert match(poles, lam[np.abs(lam) < 1e8]) < 1e-8


@pytest.mark.parametrize("orders", [(), (1, 1), (2,)])
def test_lqe_P_is_the_error_covariance(orders):
    """V1' P V1 = steady-state covariance of V1' (x - x_e) (E = U1 S V1'), from the Lyapunov
    equation of the error system E e' = (A - L C) e + G w - L v reduced here; E nonsingular:
    P itself, and the generalized Riccati equation of python-control's care(E=...)."""
    rng = np.random.default_rng(len(orders))
    case = Case(rng, nf=3, orders=orders, m=2)
    A, E, n = case.A, case.E, case.n
    G, C = rng.standard_normal((n, 2)), rng.standard_normal((2, n))
    QN, RN, NN = np.eye(2), 0.5 * np.eye(2), 0.1 * rng.standard_normal((2, 2))
    L, P, _ = ds.lqe(A, G, C, QN, RN, NN, E=E)
    AL, Bn = A - L @ C, np.hstack([G, -L])
    W = np.block([[QN, NN], [NN.T, RN]])
    U, s, Vt = np.linalg.svd(E)
    r = int(np.count_nonzero(s > 1e-10 * s[0]))
    V = Vt.T
    At, Bt = U.T @ AL @ V, U.T @ Bn
    X = np.linalg.solve(At[r:, r:], np.hstack([At[r:, :r], Bt[r:]]))
    Ab = At[:r, :r] - At[:r, r:] @ X[:, :r]
    Bb = Bt[:r] - At[:r, r:] @ X[:, r:]
    Si = np.diag(1 / s[:r])
    Y = sla.solve_continuous_lyapunov(Si @ Ab, -(Si @ Bb @ W @ Bb.T @ Si))
    V1 = V[:, :r]
    assert _rel(V1.T @ P @ V1, Y) < 1e-9
    assert np.linalg.norm(P @ V[:, r:]) <= 1e-12 * np.abs(P).max()
    if not orders:
        X0, _, G0 = ct.care(A.T, C.T, G @ QN @ G.T, RN, G @ NN, E.T)
        assert _rel(P, X0) < 1e-10 and _rel(L, G0.T) < 1e-10


# ------------------------------------------------------------------------------------------
# descriptor systems
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("orders", [(1,), (1, 1), (2,), (3,), (1, 2, 3)])
def test_lqr_descriptor_closed_loop(orders):
    rng = np.random.default_rng(30 + len(orders) + max(orders))
    case = Case(rng, nf=3, orders=orders, m=2)
    sys = ds.dss(case.A, case.B, np.eye(case.n), 0, case.E)
    K, S, E = ds.lqr(sys, case.Q, case.R, case.N)
    cl = ds.dss(case.A - case.B @ K, case.B, np.eye(case.n), 0, case.E)
    assert ds.is_impulse_free(cl)
    assert match(cl.poles(), E) < 1e-8 and np.all(E.real < 0)
    assert E.size == np.linalg.matrix_rank(case.E)
    w = case.E @ rng.standard_normal(case.n)
    cost, _ = closed_loop_cost(case.A, case.E, case.B, case.Q, case.R, case.N, K, w)
    assert cost == pytest.approx(w @ S @ w, rel=1e-8)


@settings(max_examples=300 if HEAVY else 20)
@given(seed=st.integers(0, 2**31), orders=st.sampled_from([(2,), (3,), (1, 2), (2, 3)]))
def test_no_placed_gain_has_a_lower_cost(seed, orders):
    """Impulse-free stabilizing gains from descriptor.place with random stable poles cost at
    least (E x0)' S (E x0) (index 2 and 3)."""
    rng = np.random.default_rng(seed)
    case = Case(rng, nf=3, orders=orders, m=2)
    A, E, B, Q, R, N = case.data
    sys = ds.dss(A, B, np.eye(case.n), 0, E)
    _, S, poles = ds.lqr(sys, Q, R, N)
    p = -rng.uniform(0.2, 4.0, poles.size)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ds.IllConditionedWarning)
        K = ds.place(sys, p).K
    w = E @ rng.standard_normal(case.n)
    cost, lam = closed_loop_cost(A, E, B, Q, R, N, K, w)
    assert lam.size == poles.size and np.all(lam.real < 0)
    assert cost >= (w @ S @ w) * (1 - 1e-9)


def test_dlqr_descriptor_index2():
    rng = np.random.default_rng(8)
    case = Case(rng, nf=3, orders=(2, 1), m=2)
    sys = ds.dss(case.A / 3, case.B, np.eye(case.n), 0, case.E, dt=0.5)
    K, S, E = ds.dlqr(sys, case.Q, case.R)
    assert np.all(np.abs(E) < 1) and E.size == np.linalg.matrix_rank(case.E)
    assert is_impulse_free(case.A / 3 - case.B @ K, case.E)
    w = case.E @ rng.standard_normal(case.n)
    cost, _ = closed_loop_cost(case.A / 3, case.E, case.B, case.Q, case.R, 0 * case.N, K, w, True)
    assert cost == pytest.approx(w @ S @ w, rel=1e-8)


# ------------------------------------------------------------------------------------------
# LQG
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("discrete", [False, True])
@pytest.mark.parametrize("seed", range(5))
def test_lqg_separation_on_unstable_index1_plants(seed, discrete):
    rng = np.random.default_rng(40 + seed)
    case = Case(rng, nf=4, orders=(1, 1), m=2, unstable=True)
    n = case.n
    A = case.A
    C = rng.standard_normal((2, n))
    D = 0.3 * rng.standard_normal((2, 2))
    plant = ds.dss(A, case.B, C, D, case.E, dt=0.2 if discrete else 0)
    assert np.any(np.abs(plant.poles()) >= 1) if discrete else np.any(plant.poles().real > 0)
    Q, R, QN, RN = case.Q, case.R, np.eye(2), 0.1 * np.eye(2)
    ctrl = ds.lqg(plant, Q, R, QN, RN)
    K, _, pK = (ds.dlqr if discrete else ds.lqr)(plant, Q, R)
    L, _, pL = (ds.dlqe if discrete else ds.lqe)(plant, QN, RN)
    cl = ds.feedback(plant, ctrl, sign=+1)
    poles = cl.poles()
    assert match(poles, np.r_[pK, pL]) < 1e-7
    assert np.all(np.abs(poles) < 1) if discrete else np.all(poles.real < 0)
    assert ds.is_impulse_free(cl)
    assert ctrl.ninputs == 2 and ctrl.noutputs == 2 and ctrl.dt == plant.dt
    assert list(ctrl.input_labels) == list(plant.output_labels)


def test_lqg_E_identity_matches_python_control_poles():
    rng = np.random.default_rng(50)
    P = _plant(rng)
    ctrl = ds.lqg(P, np.eye(5), np.eye(2), np.eye(2), np.eye(2))
    _, _, pK = ct.lqr(P, np.eye(5), np.eye(2))
    L, _, _ = ct.lqe(P, np.eye(2), np.eye(2))
    cl = ds.feedback(P, ctrl, sign=+1)
    assert match(cl.poles(), np.r_[pK, np.linalg.eigvals(P.A - L @ P.C)]) < 1e-6


# ------------------------------------------------------------------------------------------
# care / dare
# ------------------------------------------------------------------------------------------


def test_care_dare_equal_python_control_for_nonsingular_E():
    rng = np.random.default_rng(60)
    n, m = 5, 2
    A, B = rng.standard_normal((n, n)), rng.standard_normal((n, m))
    E = np.eye(n) + 0.2 * rng.standard_normal((n, n))
    Q, R, S = np.eye(n), np.eye(m), 0.1 * rng.standard_normal((n, m))
    for ours, ref in (
        (ds.care(A, B, Q, R, S, E), ct.care(A, B, Q, R, S, E)),
        (ds.care(A, B, Q), ct.care(A, B, Q)),
        (ds.dare(A / 3, B, Q, R, S, E), ct.dare(A / 3, B, Q, R, S, E)),
    ):
        assert _rel(ours[0], ref[0]) < 1e-10 and _rel(ours[2], ref[2]) < 1e-10
        assert match(ours[1], ref[1]) < 1e-6


def test_care_singular_E_is_lqr():
    rng = np.random.default_rng(61)
    case = Case(rng, nf=3, orders=(2,), m=2)
    X, L, G = ds.care(case.A, case.B, case.Q, case.R, case.N, case.E)
    K, S, E = ds.lqr(case.A, case.B, case.Q, case.R, case.N, E=case.E)
    assert np.array_equal(X, S) and np.array_equal(G, K) and np.array_equal(L, E)


# ------------------------------------------------------------------------------------------
# typed errors and call forms
# ------------------------------------------------------------------------------------------


def test_errors_name_the_failing_test():
    E = np.eye(2, k=1)
    sys = ds.dss(np.eye(2), [[1.0], [0.0]], [[1.0, 1.0]], 0, E)
    with pytest.raises(ds.RiccatiError, match="not impulse controllable") as info:
        ds.lqr(sys, np.eye(2), [[1.0]])
    assert info.value.reason == "not_impulse_controllable"
    # the dual: C on the first state only does not see the impulsive mode
    sys = ds.dss(np.eye(2), [[0.0], [1.0]], [[0.0, 1.0]], 0, E)
    with pytest.raises(ds.RiccatiError, match="not impulse observable") as info:
        ds.lqe(sys, [[1.0]], [[1.0]])
    assert info.value.reason == "not_impulse_observable"
    A = np.diag([1.0, -1.0, -1.0])
    Ed = np.diag([1.0, 1.0, 0.0])
    sys = ds.dss(A, [[0.0], [1.0], [1.0]], [[0.0, 1.0, 1.0]], 0, Ed)
    with pytest.raises(ds.RiccatiError, match="not stabilizable") as info:
        ds.lqr(sys, np.eye(3), [[1.0]])
    assert info.value.uncontrollable == pytest.approx([1.0])
    with pytest.raises(ds.RiccatiError, match="not detectable") as info:
        ds.lqe(sys, [[1.0]], [[1.0]])
    assert info.value.reason == "not_detectable"
    assert info.value.uncontrollable == pytest.approx([1.0])
    sys = ds.dss(A, np.ones((3, 2)), np.ones((2, 3)), 0, Ed)
    with pytest.raises(ds.RiccatiError, match="R must be positive definite"):
        ds.lqr(sys, np.eye(3), np.ones((2, 2)))
    with pytest.raises(ds.RiccatiError, match="RN must be positive definite") as info:
        ds.lqe(sys, np.eye(2), np.ones((2, 2)))
    assert info.value.reason == "RN_not_positive_definite"


def test_call_forms():
    P = _plant(np.random.default_rng(70))
    with pytest.raises(TypeError):
        ds.lqr(P, np.eye(5))
    with pytest.raises(TypeError):
        ds.lqr(P.A, P.B, np.eye(5), np.eye(2), np.zeros((5, 2)), 1)
    with pytest.raises(ArgumentError, match="E is taken from the system"):
        ds.lqr(P, np.eye(5), np.eye(2), E=np.eye(5))
    with pytest.raises(ArgumentError, match="both"):
        ds.lqr(P, np.eye(5), np.eye(2), np.zeros((5, 2)), N=np.zeros((5, 2)))
    with pytest.raises(TimebaseError):
        ds.dlqr(P, np.eye(5), np.eye(2))
    with pytest.raises(TimebaseError):
        ds.dlqe(P, np.eye(2), np.eye(2))
    with pytest.raises(ArgumentError, match="stabilizing"):
        ds.care(P.A, P.B, np.eye(5), stabilizing=False)
    with pytest.raises(ArgumentError):
        ds.lqr(P, np.eye(5), np.eye(2), method="magic")


@pytest.mark.parametrize("dt", [0, 1])
def test_no_states_gives_the_empty_solution(dt, capfd):
    # n = 0: the Riccati equation is empty; the gain is m x 0, X is 0 x 0, no poles (python-
    # control 0.10 raises an IndexError here).  Before the fix: a RiccatiError that blamed
    # imaginary-axis eigenvalues, and LAPACK's "On entry to DGGES parameter number 7" on stderr.
    sys = ds.dss(
        np.zeros((0, 0)),
        np.zeros((0, 2)),
        np.zeros((3, 0)),
        np.zeros((3, 2)),
        np.zeros((0, 0)),
        dt=dt,
    )
    K, S, E = ds.lqr(sys, np.zeros((0, 0)), np.eye(2))
    assert K.shape == (2, 0) and S.shape == (0, 0) and E.shape == (0,)
    L, P, F = ds.lqe(sys, np.eye(2), np.eye(3))
    assert L.shape == (0, 3) and P.shape == (0, 0) and F.shape == (0,)
    riccati = ds.dare if dt else ds.care
    X, poles, G = riccati(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((0, 0)), np.eye(2))
    assert X.shape == (0, 0) and poles.shape == (0,) and G.shape == (2, 0)
    assert "DGGES" not in capfd.readouterr().err
    # the weights are still checked
    with pytest.raises(ds.RiccatiError, match="positive definite"):
        ds.lqr(sys, np.zeros((0, 0)), -np.eye(2))
