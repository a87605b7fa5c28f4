"""Generalized CARE/DARE with singular E (descriptor.pencil.riccati).

References: python-control's ``lqr``/``dlqr``/``care`` (E nonsingular); the explicit
elimination of index-1 cases in their known (hidden) coordinates with ``control.lqr`` on the
reduced problem with its cross term; the even (extended Hamiltonian) pencil of Van Dooren
(1981) through ``scipy.linalg.ordqz`` for index 1, 2 and 3; closed forms of small examples
derived in the docstrings (index-1 scalar, index-2 chain); the cost of a closed loop from its
finite eigenvectors (``_lqr_cases.closed_loop_cost``).
"""

import warnings

import control as ct
import numpy as np
import pytest
import scipy.linalg as sla
from _lqr_cases import Case, closed_loop_cost, even_pencil_solution, index1_reference, match
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from descriptor.exceptions import ArgumentError, DimensionError, NonFiniteError, RiccatiError
from descriptor.pencil.riccati import generalized_care, generalized_dare

METHODS = ("slycot", "scipy")

#: hypothesis examples: more with ``pytest --heavy`` (the heavy profile)
HEAVY = settings.default.max_examples > 100


def _rel(a, b):
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / max(np.abs(b).max(), 1e-300))


def _random(rng, n, m, cross):
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, m))
    G = rng.standard_normal((n, n))
    Q = G @ G.T / n + 0.1 * np.eye(n)
    R = np.eye(m) + 0.1 * np.ones((m, m))
    N = 0.1 * rng.standard_normal((n, m)) if cross else None
    return A, B, Q, R, N


# ------------------------------------------------------------------------------------------
# E nonsingular: python-control
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("cross", [False, True])
@pytest.mark.parametrize("seed", range(4))
def test_identity_E_equals_python_control(seed, cross, method):
    rng = np.random.default_rng(seed)
    A, B, Q, R, N = _random(rng, 7, 2, cross)
    args = (A, B, Q, R) if N is None else (A, B, Q, R, N)
    K, S, poles = ct.lqr(*args, method=method)
    sol = generalized_care(A, np.eye(7), B, Q, R, N, method=method)
    assert _rel(sol.K, K) < 1e-12 and _rel(sol.X, S) < 1e-12
    # python-control's sb02md path returns the poles in single precision (complex64)
    assert match(sol.poles, np.linalg.eigvals(A - B @ K)) < 1e-10
    assert match(sol.poles, poles) < 1e-6
    Kd, Sd, pd = ct.dlqr(A / 4, B, Q, R, *(() if N is None else (N,)), method=method)
    sold = generalized_dare(A / 4, np.eye(7), B, Q, R, N, method=method)
    assert _rel(sold.K, Kd) < 1e-12 and _rel(sold.X, Sd) < 1e-12
    assert match(sold.poles, pd) < 1e-10
    assert sol.riccati_residual < 1e-12 and sold.riccati_residual < 1e-12


@pytest.mark.parametrize("method", METHODS)
def test_nonsingular_E_equals_generalized_care(method):
    """MATLAB's lqr with E: A'SE + E'SA - (E'SB + N) R^-1 (B'SE + N') + Q = 0."""
    rng = np.random.default_rng(7)
    A, B, Q, R, N = _random(rng, 6, 2, True)
    E = np.eye(6) + 0.3 * rng.standard_normal((6, 6))
    X, L, G = ct.care(A, B, Q, R, N, E, method=method)
    sol = generalized_care(A, E, B, Q, R, N, method=method)
    assert _rel(sol.X, X) < 1e-10 and _rel(sol.K, G) < 1e-10
    assert match(sol.poles, L) < 1e-9
    Xd, Ld, Gd = ct.dare(A / 4, B, Q, R, N, E, method=method)
    sold = generalized_dare(A / 4, E, B, Q, R, N, method=method)
    assert _rel(sold.X, Xd) < 1e-10 and _rel(sold.K, Gd) < 1e-10


# ------------------------------------------------------------------------------------------
# index one: an independent reduction in the known coordinates
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("seed", range(6))
def test_index1_against_explicit_elimination(seed, method):
    rng = np.random.default_rng(100 + seed)
    case = Case(rng, nf=5, orders=(1, 1, 1), m=2)
    Ks, Xs, poles_s, Zi1, F = index1_reference(case)
    sol = generalized_care(*case.data, method=method)
    assert sol.rank_E == 5 and sol.index == 1
    assert match(sol.poles, poles_s) < 1e-9
    # cost of a consistent initial state: (E x0)' X (E x0) = xs' Xs xs, xs = (Z x0)_slow
    x0 = rng.standard_normal(case.n)
    xs = (case.Z @ x0)[: case.nf]
    w = case.E @ x0
    assert w @ sol.X @ w == pytest.approx(xs @ Xs @ xs, rel=1e-9)
    # the gain on the consistent subspace x = (Zi1 - F Ks) xs gives u = -Ks xs
    P = Zi1 - F @ Ks
    assert _rel(sol.K @ P, Ks) < 1e-9
    # and vanishes on ker E (index <= 1)
    assert np.abs(sol.K @ (case.Zi[:, case.nf :])).max() < 1e-10 * np.abs(sol.K).max()


def test_index1_cross_term_created_by_the_algebraic_equations():
    """N = 0 but Q weighs the algebraic variable: the reduced problem has a cross term, and
    ignoring it (control.lqr without N) gives other poles."""
    rng = np.random.default_rng(3)
    case = Case(rng, nf=4, orders=(1, 1), m=2, cross=False)
    Ks, Xs, poles_s, Zi1, F = index1_reference(case)
    sol = generalized_care(*case.data)
    assert match(sol.poles, poles_s) < 1e-9
    nf = case.nf
    Qs = Zi1.T @ case.Q @ Zi1
    Rs = F.T @ case.Q @ F + case.R
    _, _, wrong = ct.lqr(case.J, case.Bw[:nf], Qs, (Rs + Rs.T) / 2)
    assert match(sol.poles, wrong) > 1e-3


def test_index1_cost_by_integration():
    """(E x0)' S (E x0) equals the integral of the cost along the closed-loop response,
    integrated by scipy on the slow ODE eliminated in the known coordinates."""
    from scipy.integrate import solve_ivp

    rng = np.random.default_rng(11)
    case = Case(rng, nf=4, orders=(1, 1), m=2)
    sol = generalized_care(*case.data)
    K, nf = sol.K, case.nf
    B1, B2 = case.Bw[:nf], case.Bw[nf:]
    Zi1, Zi2 = case.Zi[:, :nf], case.Zi[:, nf:]
    # u = -K (Zi1 xs + Zi2 xf), xf = -B2 u  =>  (I - K Zi2 B2) u = -K Zi1 xs
    Mu = np.linalg.solve(np.eye(case.m) - K @ Zi2 @ B2, -K @ Zi1)
    Q, R, N = case.Q, case.R, case.N

    def rhs(t, z):
        xs = z[:nf]
        u = Mu @ xs
        x = Zi1 @ xs - Zi2 @ B2 @ u
        return np.r_[case.J @ xs + B1 @ u, x @ Q @ x + u @ R @ u + 2 * x @ N @ u]

    x0 = rng.standard_normal(case.n)
    xs0 = (case.Z @ x0)[:nf]
    out = solve_ivp(rhs, (0.0, 60.0), np.r_[xs0, 0.0], rtol=1e-11, atol=1e-13)
    assert np.linalg.norm(out.y[:nf, -1]) < 1e-8 * np.linalg.norm(xs0)
    w = case.E @ x0
    assert out.y[-1, -1] == pytest.approx(w @ sol.X @ w, rel=1e-7)


# ------------------------------------------------------------------------------------------
# index 1, 2, 3: the even pencil (independent method)
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("discrete", [False, True])
@pytest.mark.parametrize(
    ("orders", "seed"),
    [((1, 1), 0), ((1, 2), 1), ((2,), 2), ((3,), 3), ((2, 3), 4), ((1, 3, 2), 5), ((2, 2), 6)],
)
def test_against_even_pencil(orders, seed, discrete):
    rng = np.random.default_rng(200 + seed)
    case = Case(rng, nf=4, orders=orders, m=2 if max(orders) > 1 else 1, unstable=True)
    A, E, B, Q, R, N = case.data
    if discrete:
        A = A / 3
    kernel = generalized_dare if discrete else generalized_care
    sol = kernel(A, E, B, Q, R, N)
    X1, X2, X3, lam = even_pencil_solution(A, E, B, Q, R, N, discrete=discrete)
    # rank E = nf + sum(h - 1) dynamic modes, all finite in the impulse-free closed loop
    r = case.nf + sum(h - 1 for h in orders)
    assert sol.rank_E == r == lam.size
    assert match(sol.poles, lam) < 1e-8
    assert np.all(np.abs(sol.poles) < 1) if discrete else np.all(sol.poles.real < 0)
    # the optimal trajectories: u = -K x on the stable deflating subspace
    assert np.abs(sol.K @ X1 + X3).max() < 1e-8 * np.abs(sol.K).max() * np.abs(X1).max()
    # the cost c' X2' E X1 c = (E x0)' X (E x0) with x0 = X1 c
    c = rng.standard_normal(r) + 1j * rng.standard_normal(r)
    w = E @ X1 @ c
    ref = (c.conj() @ X2.conj().T @ E @ X1 @ c).real
    assert (w.conj() @ sol.X @ w).real == pytest.approx(ref, rel=1e-8)


@settings(max_examples=300 if HEAVY else 12)
@given(
    seed=st.integers(0, 2**31),
    nf=st.integers(1, 5),
    orders=st.sampled_from([(1,), (1, 1), (2,), (3,), (1, 2), (2, 2)]),
    m=st.integers(1, 3),
    discrete=st.booleans(),
)
def test_property_against_even_pencil(seed, nf, orders, m, discrete):
    """Random cases: poles and the cost form agree with the even pencil's stable deflating
    subspace (index 1-3, continuous and discrete time, 1-3 inputs)."""
    rng = np.random.default_rng(seed)
    m = max(m, len(orders)) if max(orders) > 1 else m  # impulse controllable generically
    case = Case(rng, nf=nf, orders=orders, m=m)
    A, E, B, Q, R, N = case.data
    if discrete:
        A = A / (1.0 + np.abs(np.linalg.eigvals(case.J)).max())
    kernel = generalized_dare if discrete else generalized_care
    sol = kernel(A, E, B, Q, R, N)
    X1, X2, X3, lam = even_pencil_solution(A, E, B, Q, R, N, discrete=discrete)
    assume(lam.size == sol.rank_E)  # the test's finite/infinite split of QZ values
    assert match(sol.poles, lam) < 1e-6
    c = rng.standard_normal(lam.size)
    w = E @ X1 @ c
    ref = (c @ X2.conj().T @ E @ X1 @ c).real
    assert (w.conj() @ sol.X @ w).real == pytest.approx(ref, rel=1e-6)


@pytest.mark.parametrize("orders", [(2,), (3,), (1, 2, 3)])
def test_high_index_loop_is_impulse_free_and_stable(orders):
    from _lqr_cases import is_impulse_free

    rng = np.random.default_rng(sum(orders))
    case = Case(rng, nf=3, orders=orders, m=2)
    sol = generalized_care(*case.data)
    A, E, B = case.A, case.E, case.B
    AK = A - B @ sol.K
    assert is_impulse_free(AK, E)
    assert sol.index == 2 and np.abs(sol.preliminary_gain).max() > 0
    assert np.all(sol.poles.real < 0) and sol.poles.size == np.linalg.matrix_rank(E)
    assert sol.riccati_residual < 1e-12 and sol.closed_loop_residual < 1e-12


# ------------------------------------------------------------------------------------------
# closed forms
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("q1", "q2", "r"), [(1.0, 1.0, 1.0), (5.0, 4.0, 4.0), (0.0, 1e-2, 3.0)])
def test_index2_chain_closed_form(q1, q2, r):
    """x1' = x2, 0 = x1 - u: u = x1 and x2 = u' on the trajectories; J = (q1 + r + q2 a^2)
    x1(0)^2 / (2a) for the pole -a, minimal at a = sqrt((q1 + r)/q2)."""
    A = np.array([[0.0, 1.0], [1.0, 0.0]])
    E = np.diag([1.0, 0.0])
    sol = generalized_care(A, E, [[0.0], [-1.0]], np.diag([q1, q2]), [[r]])
    a = np.sqrt((q1 + r) / q2)
    assert sol.poles == pytest.approx([-a], rel=1e-12)
    assert sol.X[0, 0] == pytest.approx(np.sqrt(q2 * (q1 + r)), rel=1e-12)


@pytest.mark.parametrize(("a", "q", "r"), [(1.0, 6.0, 1.0), (-2.0, 0.5, 0.1), (3.0, 1e-3, 10.0)])
def test_index1_scalar_closed_form(a, q, r):
    """x1' = a x1 + x2, 0 = -x2 + u: the cost q x1^2 + x2^2 + r u^2 is q x1^2 + (1 + r) u^2."""
    A = np.array([[a, 1.0], [0.0, -1.0]])
    sol = generalized_care(A, np.diag([1.0, 0.0]), [[0.0], [1.0]], np.diag([q, 1.0]), [[r]])
    rr = 1.0 + r
    assert sol.X[0, 0] == pytest.approx(rr * (a + np.sqrt(a * a + q / rr)), rel=1e-12)
    assert sol.poles == pytest.approx([-np.sqrt(a * a + q / rr)], rel=1e-12)
    assert sol.K[0, 1] == pytest.approx(0.0, abs=1e-14)


# ------------------------------------------------------------------------------------------
# units
# ------------------------------------------------------------------------------------------


@settings(max_examples=500 if HEAVY else 25)
@given(
    seed=st.integers(0, 2**31),
    orders=st.sampled_from([(1,), (1, 1), (2,), (1, 3)]),
    discrete=st.booleans(),
    exps=st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3),
)
def test_units_do_not_change_the_answer(seed, orders, discrete, exps):
    """Scaling states (Tx), equations (Te), inputs (Tu) and, in continuous time, time (c)
    maps the answer covariantly: K' = Tu^-1 K Tx on the consistent subspace (everywhere for
    index <= 1), E'S'E' = Tx E'SE Tx (the cost form; S itself is unique only on the range
    of E, and S' = Te^-1 S Te^-1 when E is nonsingular), poles' = c poles."""
    rng = np.random.default_rng(seed)
    case = Case(rng, nf=3, orders=orders, m=2)
    A, E, B, Q, R, N = case.data
    if discrete:
        A = A / 3
    n, m = B.shape
    Tx = np.diag(10.0 ** (exps[0] * rng.uniform(-1, 1, n)))
    Te = np.diag(10.0 ** (exps[1] * rng.uniform(-1, 1, n)))
    Tu = np.diag(10.0 ** (exps[2] * rng.uniform(-1, 1, m)))
    c = 1.0 if discrete else 10.0 ** rng.uniform(-2, 2)
    kernel = generalized_dare if discrete else generalized_care
    sol = kernel(A, E, B, Q, R, N)
    As, Es, Bs = c * Te @ A @ Tx, Te @ E @ Tx, c * Te @ B @ Tu
    Qs, Rs, Ns = c * Tx @ Q @ Tx, c * Tu @ R @ Tu, c * Tx @ N @ Tu
    sol2 = kernel(As, Es, Bs, Qs, Rs, Ns)
    assert match(sol2.poles, c * sol.poles) < 1e-7
    assert _rel(Es.T @ sol2.X @ Es, Tx @ E.T @ sol.X @ E @ Tx) < 1e-7
    # the consistent subspace of the closed loop: its finite eigenvectors
    lam, V = sla.eig(A - B @ sol.K, E)
    V = V[:, np.isfinite(lam) & (np.abs(lam) < 1e8)]
    lhs = sol2.K @ np.linalg.solve(Tx, V)
    rhs = np.linalg.solve(Tu, sol.K @ V)
    assert np.abs(lhs - rhs).max() < 1e-7 * np.abs(rhs).max()
    if max(orders) <= 1:
        assert _rel(sol2.K, np.linalg.solve(Tu, sol.K @ Tx)) < 1e-7


# ------------------------------------------------------------------------------------------
# optimality against random admissible gains (index 2 and 3)
# ------------------------------------------------------------------------------------------


@settings(max_examples=500 if HEAVY else 30)
@given(
    seed=st.integers(0, 2**31),
    orders=st.sampled_from([(2,), (3,), (1, 2), (2, 3)]),
    size=st.floats(-4.0, -1.0),
)
def test_no_random_admissible_gain_has_a_lower_cost(seed, orders, size):
    """Gains K* + eps D (random D, relative size 10^size) whose closed loop is impulse-free and
    stable cost at least (E x0)' S (E x0) from every consistent initial state."""
    from _lqr_cases import is_impulse_free

    rng = np.random.default_rng(seed)
    case = Case(rng, nf=3, orders=orders, m=2)
    A, E, B, Q, R, N = case.data
    sol = generalized_care(A, E, B, Q, R, N)
    w = E @ rng.standard_normal(case.n)
    best = w @ sol.X @ w
    opt, _ = closed_loop_cost(A, E, B, Q, R, N, sol.K, w)
    assert opt == pytest.approx(best, rel=1e-8)
    D = rng.standard_normal(sol.K.shape)
    K = sol.K + 10.0**size * np.linalg.norm(sol.K) / np.linalg.norm(D) * D
    AK = A - B @ K
    assume(is_impulse_free(AK, E))
    cost, lam = closed_loop_cost(A, E, B, Q, R, N, K, w)
    assume(lam.size == sol.rank_E and np.all(lam.real < 0))
    assert cost >= best * (1 - 1e-9)


# ------------------------------------------------------------------------------------------
# typed errors
# ------------------------------------------------------------------------------------------


def test_not_impulse_controllable():
    E = np.eye(2, k=1)
    with pytest.raises(RiccatiError, match="not impulse controllable") as info:
        generalized_care(np.eye(2), E, [[1.0], [0.0]], np.eye(2), [[1.0]])
    assert info.value.reason == "not_impulse_controllable"


@pytest.mark.parametrize("discrete", [False, True])
def test_not_stabilizable(discrete):
    # the mode 2 (|2| > 1) of the first state is not reached; index one
    A = np.diag([2.0, -0.5, -1.0])
    E = np.diag([1.0, 1.0, 0.0])
    B = np.array([[0.0], [1.0], [1.0]])
    kernel = generalized_dare if discrete else generalized_care
    with pytest.raises(RiccatiError, match="not stabilizable") as info:
        kernel(A, E, B, np.eye(3), [[1.0]])
    assert info.value.reason == "not_stabilizable"
    assert info.value.uncontrollable == pytest.approx([2.0])


def test_not_stabilizable_nonsingular_E():
    with pytest.raises(RiccatiError, match="not stabilizable") as info:
        generalized_care(np.diag([1.0, -1.0]), None, [[0.0], [1.0]], np.eye(2), [[1.0]])
    assert info.value.uncontrollable == pytest.approx([1.0])


@pytest.mark.parametrize(
    "R", [np.zeros((2, 2)), -np.eye(2), np.ones((2, 2)), np.diag([1.0, 1e-17]), np.diag([1, -1])]
)
def test_R_not_positive_definite(R):
    """Singular, indefinite, or singular relative to its norm (eigenvalue ratio 1e-17)."""
    with pytest.raises(RiccatiError, match="R must be positive definite") as info:
        generalized_care([[1.0]], None, [[1.0, 1.0]], [[1.0]], R)
    assert info.value.reason == "R_not_positive_definite"
    assert isinstance(info.value, ValueError)


def test_R_positive_definite_relative_to_its_scale():
    """A tiny but well-conditioned R is positive definite (units never change an answer)."""
    sol = generalized_care([[1.0]], None, [[1.0]], [[1e-20]], [[1e-20]])
    assert sol.poles == pytest.approx([-np.sqrt(2.0)], rel=1e-10)


def test_reduced_weight_not_positive_definite():
    """Index 2 with no weight on x2 = u': cheap control, no optimum."""
    A = np.array([[0.0, 1.0], [1.0, 0.0]])
    with pytest.raises(RiccatiError, match="reduced problem") as info:
        generalized_care(A, np.diag([1.0, 0.0]), [[0.0], [-1.0]], np.diag([1.0, 0.0]), [[1.0]])
    assert info.value.reason == "reduced_R_not_positive_definite"


def test_no_stabilizing_solution():
    """x' = u with Q = 0: the mode 0 is not seen by the cost, X = 0 does not stabilize."""
    with pytest.raises(RiccatiError, match="no stabilizing solution") as info:
        generalized_care([[0.0]], None, [[1.0]], [[0.0]], [[1.0]])
    assert info.value.reason == "no_stabilizing_solution"


def test_bad_arguments():
    with pytest.raises(ArgumentError, match="symmetric"):
        generalized_care(np.eye(2), None, np.ones((2, 1)), [[1.0, 1.0], [0.0, 1.0]], [[1.0]])
    with pytest.raises(ArgumentError, match="method"):
        generalized_care(np.eye(2), None, np.ones((2, 1)), np.eye(2), [[1.0]], method="x")
    with pytest.raises(DimensionError):
        generalized_care(np.eye(2), None, np.ones((3, 1)), np.eye(2), [[1.0]])
    with pytest.raises(DimensionError, match="at least one input"):
        generalized_care(np.eye(2), None, np.ones((2, 0)), np.eye(2), np.zeros((0, 0)))
    with pytest.raises(NonFiniteError):
        generalized_care([[np.nan]], None, [[1.0]], [[1.0]], [[1.0]])


def test_result_repr_and_no_warning_on_clean_data():
    rng = np.random.default_rng(5)
    case = Case(rng, nf=3, orders=(2,), m=2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sol = generalized_care(*case.data)
    text = repr(sol)
    assert "rank_E=4" in text and "index=>=2" in text and "care" in text
