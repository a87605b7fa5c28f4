"""Time responses against closed-form solutions, impulses included.

Every reference solution is derived by hand from the equations of a constructed system of
known Weierstrass structure (the derivation is in the docstring of each case) and checked
*symbolically* by sympy: the test first verifies that the hand formula satisfies
``E x' = A x + B u`` (smooth part) exactly, then compares the numbers.  The systems are hidden
by integer unimodular transformations ``(M E W, M A W, M B, C W)`` (exact in floating
point), so that the decoupling is exercised in general coordinates; states transform as
``x_hidden = W^{-1} x``.
"""

import numpy as np
import pytest
import sympy as sp

import descriptor as ds
from descriptor.exceptions import InconsistentInitialStateError, InputDerivativeError

t = sp.Symbol("t", real=True)

# integer unimodular matrices (det = 1), products of elementary matrices
M3 = np.array([[1.0, 2, 0], [0, 1, 1], [1, 2, 1]])  # det 1
W3 = np.array([[1.0, 0, 1], [1, 1, 1], [0, 1, 1]])  # det 1
M4 = np.array([[1.0, 1, 0, 0], [0, 1, 0, 2], [0, 0, 1, 1], [1, 1, 0, 1]])  # det 1
W4 = np.array([[1.0, 0, 0, 0], [2, 1, 0, 0], [0, 1, 1, 0], [1, 0, 1, 1]])  # det 1


def test_transformations_are_unimodular():
    for M in (M3, W3, M4, W4):
        assert round(float(sp.Matrix(M.astype(int)).det())) == 1


def hide(A, B, C, E, M, W):
    A, B, C, E = (np.asarray(X, float) for X in (A, B, C, E))
    return ds.dss(M @ A @ W, M @ B, C @ W, np.zeros((C.shape[0], B.shape[1])), M @ E @ W)


def check_dae(E, A, B, x_expr, u_expr):
    """sympy: the hand solution satisfies E x' = A x + B u identically."""
    x = sp.Matrix(x_expr)
    u = sp.Matrix(u_expr)
    res = sp.Matrix(E) * x.diff(t) - sp.Matrix(A) * x - sp.Matrix(B) * u
    assert all(sp.simplify(r) == 0 for r in res), res


def evaluate(expr_list, T):
    f = sp.lambdify(t, list(expr_list), "numpy")
    return np.array([np.broadcast_to(np.asarray(v, float), T.shape) for v in f(T)])


def assert_close(a, b, tol=1e-12):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(1.0, float(np.max(np.abs(b))))
    assert np.max(np.abs(a - b)) <= tol * scale, np.max(np.abs(a - b)) / scale


# --------------------------------------------------------------------------- index 1
# x1' = -x1 + x2 + u, 0 = x1 - 2 x2 + u  =>  x2 = (x1 + u)/2,  x1' = -x1/2 + 3u/2.
E1 = np.diag([1.0, 0.0])
A1 = np.array([[-1.0, 1], [1, -2]])
B1 = np.array([[1.0], [1.0]])
C1 = np.eye(2)
Wi1 = np.array([[1.0, 1], [0, 1]])
Mi1 = np.array([[1.0, 0], [2, 1]])


def index1():
    return hide(A1, B1, C1, E1, Mi1, Wi1)


def test_index1_step_closed_form_and_jump():
    """Step from x(0-) = (2, -1): x1 = 3 + (2 - 3) e^{-t/2}, x2 = (x1 + 1)/2.

    ``x2`` jumps at 0 from -1 to (2 + 1)/2 = 1.5 (index 1: a jump, no Dirac impulse).
    """
    x1 = 3 + (2 - 3) * sp.exp(-t / 2)
    x = [x1, (x1 + 1) / 2]
    check_dae(E1, A1, B1, x, [1])
    G = index1()
    T = np.linspace(0, 6, 61)
    Winv = np.linalg.inv(Wi1)
    X0 = Winv @ [2.0, -1.0]
    r = ds.step_response(G, T, X0=X0)
    xref = evaluate(x, T)
    assert r.outputs.shape == (2, 1, T.size)  # outputs x traces x time
    assert_close(r.outputs[:, 0], xref)  # C W W^{-1} x = x
    assert_close(Wi1 @ r.states[:, 0], xref)
    (imp,) = r.impulses
    assert imp.time == 0.0 and imp.order == -1 and not imp.impulsive
    assert_close(Wi1 @ imp.state_before, [2, -1])
    assert_close(Wi1 @ imp.state_after, [2, 1.5])


@pytest.mark.parametrize("grid", ["uniform", "geometric"])
def test_index1_ramp_is_exact_for_foh_on_any_grid(grid):
    """u = t: x1 = 3t - 6 + (x1(0) + 6) e^{-t/2}, x2 = (x1 + t)/2 (foh is exact for a ramp)."""
    x1 = 3 * t - 6 + (1 + 6) * sp.exp(-t / 2)
    x = [x1, (x1 + t) / 2]
    check_dae(E1, A1, B1, x, [t])
    T = np.linspace(0, 5, 41) if grid == "uniform" else np.r_[0, np.geomspace(1e-3, 5, 40)]
    r = ds.forced_response(index1(), T, T, X0=np.linalg.inv(Wi1) @ [1.0, 0.5])
    assert_close(r.outputs, evaluate(x, T))
    assert r.impulses == ()  # x(0-) = (1, 0.5) is consistent with u(0) = 0


# --------------------------------------------------------------------------- index 2
# x1' = -x1 + u, x3' = x2, 0 = x3 - u  =>  x3 = u, x2 = u' (N = [[0, 1], [0, 0]]).
E2 = np.array([[1.0, 0, 0], [0, 0, 1], [0, 0, 0]])
A2 = np.diag([-1.0, 1, 1])
B2 = np.array([[1.0], [0], [-1]])
C2 = np.array([[1.0, 1, 0]])  # y = x1 + x2


def index2(C=C2):
    return hide(A2, B2, C, E2, M3, W3)


def test_index2_structure():
    st = ds.pencil_structure(index2().A, index2().E)
    assert st.infinite_divisors == (2,) and st.finite_eigenvalues.size == 1


def test_index2_step_impulse_from_the_input_and_an_inconsistent_state():
    """Step from x(0-) = (a, b, c): x1 = 1 + (a - 1) e^{-t}, x3 = 1, x2 = 0 for t > 0.

    ``x3`` jumps from ``c`` to 1, so ``x2 = x3'`` contains ``(1 - c) delta``; ``y = x1 + x2``
    contains the same impulse.  ``x(0+) = (a, 0, 1)``.
    """
    a, b, c = 0.5, -2.0, 0.25
    x_smooth = [1 + (a - 1) * sp.exp(-t), 0, 1]
    check_dae(E2, A2, B2, x_smooth, [1])
    T = np.linspace(0, 4, 41)
    Winv = np.linalg.inv(W3)
    r = ds.step_response(index2(), T, X0=Winv @ [a, b, c])
    xref = evaluate(x_smooth, T)
    assert_close(W3 @ r.states, xref)
    assert_close(r.outputs, xref[0] + xref[1])
    (imp,) = r.impulses
    assert imp.order == 0 and imp.impulsive
    assert_close(imp.state_coefficients @ W3.T, [[0, 1 - c, 0]])
    assert_close(imp.output_coefficients, [[1 - c]])
    assert_close(W3 @ imp.state_after, [a, 0, 1])
    assert_close(W3 @ imp.state_before, [a, b, c])


def test_index2_initial_response_inconsistent_state():
    """u = 0 from x(0-) = (a, b, c): x3 drops to 0, x2 = x3' contains -c delta."""
    a, b, c = 1.0, 3.0, -2.0
    T = np.linspace(0, 3, 31)
    r = ds.initial_response(index2(), T, np.linalg.inv(W3) @ [a, b, c])
    assert_close(r.outputs, a * np.exp(-T))
    (imp,) = r.impulses
    assert_close(imp.state_coefficients @ W3.T, [[0, -c, 0]])
    assert_close(imp.output_coefficients[:, 0], [-c])


def test_index2_cubic_input_hermite_is_exact():
    """u = t^3 with u' given (cubic Hermite, exact): x1 = t^3 - 3t^2 + 6t - 6 + (a + 6) e^{-t}.

    ``x2 = u' = 3 t^2``, ``x3 = t^3``; the consistent x(0) = (a, 0, 0) gives no jump.
    """
    a = 0.5
    x = [t**3 - 3 * t**2 + 6 * t - 6 + (a + 6) * sp.exp(-t), 3 * t**2, t**3]
    check_dae(E2, A2, B2, x, [t**3])
    T = np.linspace(0, 2, 17)
    r = ds.forced_response(
        index2(),
        T,
        T**3,
        np.linalg.inv(W3) @ [a, 0, 0],
        interpolation="hermite",
        input_derivatives=[3 * T**2],
    )
    assert_close(W3 @ r.states, evaluate(x, T))
    assert r.impulses == ()


def test_index2_foh_gives_piecewise_constant_u_prime_and_no_impulse():
    """foh input: x2 = u' is the slope of each interval, x3 = u; no Dirac.  At the samples
    x2 is the right limit at T[0], the symmetric value (mean of the two slopes) at the
    interior samples, where u' jumps, and the left limit at T[-1] (extended linearly)."""
    T = np.array([0.0, 0.5, 1.0, 2.0, 2.5])
    U = np.array([0.0, 1.0, 0.0, 2.0, 1.0])
    r = ds.forced_response(index2(), T, U, strict=False)
    slopes = np.diff(U) / np.diff(T)
    x = W3 @ r.states
    assert_close(x[1], np.r_[slopes[0], (slopes[:-1] + slopes[1:]) / 2, slopes[-1]])
    assert_close(x[2], U)
    # x(0-) = 0 is inconsistent with u'(0+) = 2: a jump of x2 only, index 2: no kink impulses
    assert [imp.time for imp in r.impulses] == [0.0]
    assert r.impulses[0].order == -1 and not r.impulses[0].impulsive


@pytest.mark.parametrize("r_order, expected_order", [(1, 4)])
def test_index2_hermite_convergence_for_a_smooth_input(r_order, expected_order):
    """u = sin t with u' = cos t: fast part exact, slow part error O(h^(2r+2)) (Hermite).

    x1 = (sin t - cos t)/2 + (a + 1/2) e^{-t}, x2 = cos t, x3 = sin t.
    """
    a = 0.0
    x = [(sp.sin(t) - sp.cos(t)) / 2 + (a + sp.Rational(1, 2)) * sp.exp(-t), sp.cos(t), sp.sin(t)]
    check_dae(E2, A2, B2, x, [sp.sin(t)])
    errs = []
    for nT in (11, 21):
        T = np.linspace(0, 4, nT)
        r = ds.forced_response(
            index2(),
            T,
            np.sin(T),
            np.linalg.inv(W3) @ [a, 1, 0],
            interpolation="hermite",
            input_derivatives=[np.cos(T)],
        )
        xs = W3 @ r.states
        xref = evaluate(x, T)
        assert_close(xs[1:], xref[1:])  # the fast part is exact at the samples
        errs.append(np.max(np.abs(xs[0] - xref[0])))
        assert r.impulses == ()
    rate = np.log2(errs[0] / errs[1])
    assert rate > expected_order - 0.5, rate


# --------------------------------------------------------------------------- index 3
# x1' = -2 x1 + u;  chain N3: x3' = x2, x4' = x3, 0 = x4 - u  =>  x4 = u, x3 = u', x2 = u''.
E3 = np.zeros((4, 4))
E3[0, 0] = 1
E3[1, 2] = E3[2, 3] = 1
A3 = np.diag([-2.0, 1, 1, 1])
B3 = np.array([[1.0], [0], [0], [-1]])
C3 = np.array([[1.0, 1, 0, 0], [0, 0, 1, 0]])  # y1 = x1 + x2, y2 = x3


def index3():
    return hide(A3, B3, C3, E3, M4, W4)


def test_index3_structure():
    G = index3()
    assert ds.pencil_structure(G.A, G.E).infinite_divisors == (3,)


def test_chain_of_size_3_step_has_delta_and_delta_prime():
    """Step from x(0-) = (a, b, c, d): x4 jumps d -> 1, x3 = x4' contains (1 - d) delta,
    x2 = x3' contains -c delta + (1 - d) delta'.  Smooth part: x1 = 1/2 + (a - 1/2) e^{-2t},
    x2 = x3 = 0, x4 = 1.
    """
    a, b, c, d = 1.0, 2.0, -1.0, 0.5
    x_smooth = [sp.Rational(1, 2) + (a - sp.Rational(1, 2)) * sp.exp(-2 * t), 0, 0, 1]
    check_dae(E3, A3, B3, x_smooth, [1])
    T = np.linspace(0, 3, 31)
    r = ds.step_response(index3(), T, X0=np.linalg.inv(W4) @ [a, b, c, d])
    assert_close(W4 @ r.states[:, 0], evaluate(x_smooth, T))
    (imp,) = r.impulses
    assert imp.order == 1 and imp.trace == 0
    assert_close(imp.state_coefficients @ W4.T, [[0, -c, 1 - d, 0], [0, 1 - d, 0, 0]])
    assert_close(imp.output_coefficients, [[-c, 1 - d], [1 - d, 0]])
    assert_close(W4 @ imp.state_after, [a, 0, 0, 1])


def test_index3_foh_kinks_are_impulses_and_strict_names_the_order():
    """foh input: x2 = u'' = sum_k (slope_k - slope_{k-1}) delta(t - t_k) at the kinks."""
    T = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 5.0])
    U = np.array([0.0, 1.0, 2.0, 2.0, 0.5, 0.5])
    X0 = np.linalg.inv(W4) @ [0.0, 0.0, 1.0, 0.0]  # consistent: x3 = u'(0+) = 1, x4 = 0
    r = ds.forced_response(index3(), T, U, X0)
    slopes = np.diff(U) / np.diff(T)
    dslope = np.diff(slopes)
    expected = {T[k + 1]: dslope[k] for k in range(dslope.size) if dslope[k] != 0}
    assert {imp.time: float((W4 @ imp.state_coefficients[0])[1]) for imp in r.impulses} == (
        pytest.approx(expected, abs=1e-12)
    )
    for imp in r.impulses:
        assert imp.order == 0
        assert_close(imp.output_coefficients[0], [expected[imp.time], 0])
        # x3 = u' jumps by the change of slope at the kink
        assert_close((W4 @ imp.jump)[2], expected[imp.time])
    with pytest.raises(InputDerivativeError, match="order 2"):
        ds.forced_response(index3(), T, U, X0, strict=True)


def test_index3_zoh_jumps_give_delta_and_delta_prime():
    """zoh input: at a jump dU of u, x3 = u' gets dU delta and x2 = u'' gets dU delta'."""
    T = np.arange(4.0)
    U = np.array([0.0, 1.0, 1.0, 3.0])
    r = ds.forced_response(index3(), T, U, interpolation="zoh")
    got = {imp.time: imp.state_coefficients @ W4.T for imp in r.impulses}
    assert sorted(got) == [1.0, 3.0]  # no change at t = 2
    for tk, dU in ((1.0, 1.0), (3.0, 2.0)):
        assert_close(got[tk], [[0, 0, dU, 0], [0, dU, 0, 0]])
    assert_close((W4 @ r.states)[3], U)  # x4 = u, right-continuous


def test_index3_hermite_sine_without_interior_impulses():
    """u = sin t with u', u'' given (quintic Hermite): x2 = -sin, x3 = cos, x4 = sin at the
    samples, and no impulses after a consistent start x(0) = (0, 0, 1, 0)."""
    T = np.linspace(0, 2 * np.pi, 25)
    r = ds.forced_response(
        index3(),
        T,
        np.sin(T),
        np.linalg.inv(W4) @ [0.0, 0.0, 1.0, 0.0],
        interpolation="hermite",
        input_derivatives=[np.cos(T), -np.sin(T)],
    )
    assert r.impulses == ()
    assert_close((W4 @ r.states)[1:], [-np.sin(T), np.cos(T), np.sin(T)])
    # with only u' given, the cubic Hermite interpolant is C^1: its u'' (which x2 needs)
    # jumps at the samples, so the smooth part jumps there, but only u''' (not needed) has
    # Diracs: no impulses after T[0]; at T[0], x2 jumps to u''(0+) != 0
    r1 = ds.forced_response(
        index3(),
        T,
        np.sin(T),
        np.linalg.inv(W4) @ [0.0, 0.0, 1.0, 0.0],
        interpolation="hermite",
        input_derivatives=[np.cos(T)],
    )
    assert [imp.time for imp in r1.impulses] == [0.0] and not r1.impulses[0].impulsive
    x2 = (W4 @ r1.states)[1]
    assert 0 < np.max(np.abs(x2 + np.sin(T))) < 0.1  # u'' of the cubic pieces, not -sin


def test_impulse_response_of_the_chain_has_all_derivative_orders():
    """u = delta: x4 = delta, x3 = delta', x2 = delta''; x1 = e^{-2t} for t > 0."""
    T = np.linspace(0, 2, 21)
    r = ds.impulse_response(index3(), T)
    (imp,) = r.impulses
    assert_close(imp.state_coefficients @ W4.T, [[0, 0, 0, 1], [0, 0, 1, 0], [0, 1, 0, 0]])
    assert_close(imp.output_coefficients, [[0, 0], [0, 1], [1, 0]])
    assert_close(r.outputs[0], np.exp(-2 * T))
    assert_close(r.outputs[1], 0 * T)


# --------------------------------------------------------------------------- consistency
def test_consistent_initial_state_index2():
    """Consistent states for u(0+) = u0, u'(0+) = v: x3 = u0, x2 = v, x1 free.

    The nearest one to x0 in the 2-norm (in hidden coordinates) is the orthogonal
    projection onto that affine set; checked by its two defining properties.
    """
    G = index2()
    x0 = np.array([1.0, -2.0, 0.5])
    u0, v = 2.0, -1.0
    c = ds.consistent_initial_state(G, x0, [u0], du0=[[v]])
    assert not c.consistent
    xn = W3 @ c.nearest
    assert_close(xn[1:], [v, u0])  # consistent
    # x0 - nearest is orthogonal to the direction of the free coordinate x1 (W^{-1} e1)
    d1 = np.linalg.inv(W3)[:, 0]
    assert abs((x0 - c.nearest) @ d1) <= 1e-12 * np.linalg.norm(x0)
    assert c.distance == pytest.approx(np.linalg.norm(x0 - c.nearest))
    # the response actually continues from the same slow part
    assert_close(W3 @ c.state_after, [(W3 @ x0)[0], v, u0])
    # a response started at the nearest state has no jump
    assert ds.consistent_initial_state(G, c.nearest, [u0], du0=[[v]]).consistent
    with pytest.raises(InconsistentInitialStateError):
        ds.consistent_initial_state(G, x0, [u0], du0=[[v]], strict=True)


def test_consistent_initial_state_needs_enough_derivatives():
    G = index3()
    with pytest.raises(InputDerivativeError, match="order 2"):
        ds.consistent_initial_state(G, np.zeros(4), [1.0], du0=[[0.0]])
    x0 = np.array([1.0, 0.0, 0.0, 2.0])
    c = ds.consistent_initial_state(G, x0, [1.0], du0=[[2.0], [3.0]])
    assert_close((W4 @ c.nearest)[1:], [3, 2, 1])  # x2 = u'', x3 = u', x4 = u
    d1 = np.linalg.inv(W4)[:, 0]  # the free direction
    assert abs((x0 - c.nearest) @ d1) <= 1e-12 * np.linalg.norm(x0)
    assert c.impulse.order == 1  # x4 and x3 jump: delta and delta' in x2


# --------------------------------------------------------------------------- discrete time
def test_discrete_index2_is_noncausal():
    """x2[k] = u[k], x1[k] = x2[k+1] = u[k+1]: y = x1 predicts the input."""
    G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]], dt=0.1)
    U = np.array([1.0, 2, 4, 8, 16])
    r = ds.forced_response(G, U=U, X0=[2.0, 1.0])
    assert_close(r.outputs, np.r_[U[1:], U[-1]])  # last sample held
    assert_close(r.time, 0.1 * np.arange(5))
    assert r.impulses == ()  # X0 = (u[1], u[0]) is consistent
    r0 = ds.forced_response(G, U=U, X0=[2.0, 1.0], future_input="zero")
    assert_close(r0.outputs, np.r_[U[1:], 0])
    # inconsistent X0: replaced, recorded without Dirac terms, or refused
    r2 = ds.forced_response(G, U=U, X0=[0.0, 0.0])
    (imp,) = r2.impulses
    assert imp.state_coefficients.shape == (0, 2)
    assert_close(imp.state_after, [2, 1])
    with pytest.raises(InconsistentInitialStateError):
        ds.forced_response(G, U=U, X0=[0.0, 0.0], strict=True)


def test_discrete_slow_and_fast_parts():
    """z[k+1] = z[k]/2 + u[k] (hidden in index 2 with x2[k] = u[k+1], x3[k] = u[k])."""
    G = ds.dss(
        M3 @ np.diag([0.5, 1, 1]) @ W3,
        M3 @ B2 * [[1], [1], [1]],
        C2 @ W3,
        0,
        M3 @ E2 @ W3,
        dt=True,
    )
    U = np.array([1.0, 0, 2, 0, 0, 3])
    z = [1.0]
    for k in range(5):
        z.append(0.5 * z[-1] + U[k])
    X0 = np.linalg.inv(W3) @ [1.0, U[1], U[0]]
    r = ds.forced_response(G, np.arange(6.0), U, X0)
    x = W3 @ r.states
    assert_close(x[0], z)
    assert_close(x[1], np.r_[U[1:], U[-1]])
    assert_close(x[2], U)
