"""Tests of descriptor.design: place and place_pd on exact small cases.

Reference values come from
* exact sympy determinants ``det(s (E + B Kd) - (A - B Kp))`` of the returned (float) gains,
  compared with the requested polynomial ``prod (s - p_i)`` up to a constant;
* the structure of hand-built systems (the regularity trap, a chain at infinity, an RLC
  circuit with an algebraic source branch, an explicitly uncontrollable mode), derived in
  the comments;
* python-control's ``place`` (Ackermann / unique single-input gain) for ``E = I``;
* two physical models (two carts joined by a rigid link; the reduced linearization of the
  two-link arm of the sliding-mode study) for the robustness of the default derivative
  gain: the asserted property is stability of the closed loop under random relative
  parameter errors.
"""

import dataclasses
import re
import warnings

import control as ct
import numpy as np
import pytest
import sympy as sp

import descriptor as ds
import descriptor._placement._cores as placement_cores
from descriptor.exceptions import (
    ArgumentError,
    DimensionError,
    IllConditionedWarning,
    InfeasiblePlacementError,
    NonFiniteError,
)
from descriptor.pencil import is_regular, pencil_structure

S = sp.Symbol("s")
EPS = np.finfo(float).eps


# ------------------------------------------------------------------------------------------
# helpers
# ------------------------------------------------------------------------------------------


def exact_charpoly(EK, AK):
    """Exact ``det(s EK - AK)`` of float matrices (read as exact binary rationals)."""
    n = EK.shape[0]
    M = sp.Matrix(
        n, n, lambda i, j: sp.Rational(float(EK[i, j])) * S - sp.Rational(float(AK[i, j]))
    )
    return sp.Poly(sp.expand(M.det(method="berkowitz")), S)


def assert_charpoly(EK, AK, poles, rtol=1e-10):
    """``det(s EK - AK) = c * prod(s - p)`` with relative coefficient error <= rtol."""
    got = exact_charpoly(EK, AK)
    want = sp.Poly(sp.expand(sp.prod([S - p for p in poles])), S)
    assert got.degree() == want.degree(), (got, want)
    gc = np.array([complex(c) for c in got.all_coeffs()])
    wc = np.array([complex(c) for c in want.all_coeffs()])
    gc = gc / gc[0]
    err = np.max(np.abs(gc - wc)) / np.max(np.abs(wc))
    assert err <= rtol, f"coefficient error {err:.3g}: {got} vs {want}"


def closed_loop_matrices(sys, d):
    A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
    if isinstance(d, ds.PDDesign):
        return E + B @ d.Kd, A - B @ d.Kp
    return E, A - B @ d.K


def trap_system(dt=0, C=((0.0, 0.0),), D=((0.0,),)):
    # E = [[0, 1], [0, 0]], A = I, B = [0; 1] (descriptor-theory note): rank E = 1,
    # rank [E, B] = 2, no finite open-loop pole, impulse controllable.
    return ds.dss(np.eye(2), [[0.0], [1.0]], C, D, [[0.0, 1.0], [0.0, 0.0]], dt=dt)


def chain_system(k=3):
    # E = N_k (nilpotent Jordan block), A = I, B = e_k: one Jordan block of order k at
    # infinity (index k), rank [E, B] = k (C-controllable), impulse controllable.
    E = np.eye(k, k=1)
    B = np.zeros((k, 1))
    B[-1, 0] = 1.0
    return ds.dss(np.eye(k), B, np.zeros((1, k)), 0, E)


def rlc_system():
    # Series RLC circuit driven by a voltage source u, plus an algebraic branch w = u:
    #   C vC' = iL,  L iL' = -vC - vR + u,  0 = -vR + R iL,  0 = -w + u
    # E = diag(C, L, 0, 0): rank E = 2, B = e2 + e4: rank [E, B] = 3 < n = 4.
    # det(sE - A) = LC s^2 + RC s + 1 (index 1).  S_EB = {x : E x in Im B} = span(e3, e4),
    # A e3 = (0, -1, -1, 0) adds e3 to Im [E, B] = span(e1, e2, e4): rank [E, B, A S_EB]
    # = 4, so PD feedback gives an impulse-free closed loop with 3 assigned poles.
    Cc, L, R = 1.0, 0.5, 2.0
    E = np.diag([Cc, L, 0.0, 0.0])
    A = np.array(
        [[0.0, 1.0, 0.0, 0.0], [-1.0, 0.0, -1.0, 0.0], [0.0, R, -1.0, 0.0], [0, 0, 0, -1.0]]
    )
    B = np.array([[0.0], [1.0], [0.0], [1.0]])
    return ds.dss(A, B, np.zeros((1, 4)), 0, E)


def undriven_chain_system():
    # A driven stage x3' = -x3 + u in series with an undriven chain at infinity
    # (x2' = x1, 0 = x2): E = [[0,1,0],[0,0,0],[0,0,1]], A = diag(1, 1, -1), B = e3.
    # rank E = 2, Im [E, B] = span(e1, e3): rank [E, B] = 2 < 3.  S_EB = span(e1, e3) and
    # A S_EB = span(e1, e3): rank [E, B, A S_EB] = 2 < 3 -- no PD feedback is impulse-free
    # with 2 poles; not impulse controllable either (A ker E = span(e1) within Im E).
    E = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    A = np.diag([1.0, 1.0, -1.0])
    B = np.array([[0.0], [0.0], [1.0]])
    return ds.dss(A, B, np.zeros((1, 3)), 0, E)


def uncontrollable_system():
    # x2' = -3 x2 is not reached by u: uncontrollable eigenvalue -3.
    # E = diag(1, 1, 0), det(sE - A) = s (s + 3), index 1, rank E = 2, rank [E, B] = 3.
    E = np.diag([1.0, 1.0, 0.0])
    A = np.array([[0.0, 1.0, 0.0], [0.0, -3.0, 0.0], [0.0, 1.0, -1.0]])
    B = np.array([[1.0], [0.0], [1.0]])
    return ds.dss(A, B, np.zeros((1, 3)), 0, E)


def integer_system(seed, n, rank_E, m):
    """Seeded integer data, ``E = diag(1, ..., 1, 0, ...)`` (rank ``rank_E``)."""
    rng = np.random.default_rng(seed)
    A = rng.integers(-3, 4, (n, n)).astype(float)
    B = rng.integers(-2, 3, (n, m)).astype(float)
    k = min(n - rank_E, m)
    B[rank_E:, :k] = np.eye(n - rank_E, k)  # [E, B] of full row rank when n - rank_E <= m
    E = np.diag([1.0] * rank_E + [0.0] * (n - rank_E))
    return ds.dss(A, B, np.zeros((1, n)), 0, E)


# ------------------------------------------------------------------------------------------
# the regularity trap
# ------------------------------------------------------------------------------------------


def test_regularity_trap_is_real():
    # Reference (descriptor-theory note): with Kd = 0, Kp = [0, 1] satisfies the eigenvector
    # equations (A - B Kp) v = lambda E v for v = (lambda, 1) and every lambda, yet the
    # closed-loop pencil is singular: det(sE - (A - B Kp)) = 0 identically.
    sys = trap_system()
    Kp = np.array([[0.0, 1.0]])
    AK = np.asarray(sys.A) - np.asarray(sys.B) @ Kp
    E = np.asarray(sys.E)
    for lam in (-1.0, -2.0):
        v = np.array([lam, 1.0])
        assert np.allclose(AK @ v, lam * E @ v)
    assert exact_charpoly(E, AK).is_zero
    assert not is_regular(AK, E)


@pytest.mark.parametrize("poles", [[-1.0, -2.0], [-1 + 2j, -1 - 2j]])
def test_place_pd_closes_the_trap(poles):
    sys = trap_system()
    d = ds.place_pd(sys, poles)
    EK, AK = closed_loop_matrices(sys, d)
    assert d.modes == "all_n" and d.n_finite == 2 and d.index == 0
    assert d.rank_E_cl == 2 and np.isfinite(d.cond_E_cl)
    assert is_regular(AK, EK)
    assert_charpoly(EK, AK, [sp.nsimplify(p) for p in poles])


def test_place_on_the_trap_assigns_rank_E_poles():
    # P feedback: K = [k1, k2] gives det(sE - A + BK) = -(k2 - 1) - s k1: one pole.
    sys = trap_system()
    d = ds.place(sys, [-2.0])
    E, AK = closed_loop_matrices(sys, d)
    assert d.n_finite == 1 and d.index == 1 and d.modes == "finite_and_dynamic"
    assert_charpoly(E, AK, [-2])
    k1, k2 = d.K[0]
    assert abs((1 - k2) / k1 - (-2.0)) <= 1e-12


def test_trap_with_zero_derivative_gain_refuses_two_poles():
    sys = trap_system()
    with pytest.raises(InfeasiblePlacementError, match="exactly 1") as info:
        ds.place_pd(sys, [-1.0, -2.0], kd=np.zeros((1, 2)))
    assert info.value.reason == "wrong_number_of_poles"
    with pytest.raises(InfeasiblePlacementError, match="exactly 1") as info:
        ds.place(sys, [-1.0, -2.0])
    assert info.value.reason == "wrong_number_of_poles"
    d = ds.place_pd(sys, [-3.0], kd=np.zeros((1, 2)))
    assert d.n_finite == 1 and d.index == 1 and d.rank_E_cl == 1


def test_verification_rejects_the_trap(monkeypatch):
    # If the gain construction ever produced the trap gains, the verification by rank
    # decisions must refuse them: no gains with a singular closed-loop pencil are returned.
    def trap_gains(*args, **kwargs):
        return np.array([[0.0, 1.0]]), np.zeros((1, 2))

    monkeypatch.setattr(placement_cores, "pd_gains", trap_gains)
    with pytest.raises(InfeasiblePlacementError, match="singular") as info:
        ds.place_pd(trap_system(), [-1.0, -2.0], method="knv")
    assert info.value.reason == "verification_failed"


# ------------------------------------------------------------------------------------------
# a chain at infinity, an RLC circuit with rank [E, B] < n
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("poles", [[-1, -2, -3], [-1, -1 + 2 * sp.I, -1 - 2 * sp.I]])
def test_chain_at_infinity_closed_by_derivative_feedback(poles):
    sys = chain_system(3)
    st = pencil_structure(sys.A, sys.E)
    assert st.index == 3 and st.n_finite == 0  # the open loop: one block of order 3
    d = ds.place_pd(sys, [complex(p) for p in poles])
    EK, AK = closed_loop_matrices(sys, d)
    assert d.modes == "all_n" and d.index == 0 and d.rank_E_cl == 3
    assert_charpoly(EK, AK, poles)


def test_chain_at_infinity_with_proportional_feedback():
    # rank E = 2 and [E, A ker E, B] = [N_3, e1, e3] has rank 3: impulse controllable.
    sys = chain_system(3)
    d = ds.place(sys, [-1.0, -2.0])
    E, AK = closed_loop_matrices(sys, d)
    assert d.n_finite == 2 and d.index == 1
    assert_charpoly(E, AK, [-1, -2])


def test_rlc_rank_EB_deficient_gives_index_one_with_rank_EB_poles():
    sys = rlc_system()
    d = ds.place_pd(sys, [-1.0, -2.0, -5.0])
    EK, AK = closed_loop_matrices(sys, d)
    assert d.modes == "rank_EB" and d.n_finite == 3 and d.index == 1
    assert d.rank_E_cl == 3
    assert_charpoly(EK, AK, [-1, -2, -5])
    st = pencil_structure(AK, EK)
    assert st.regular and st.index == 1 and st.n_finite == 3


def test_rlc_all_four_poles_is_rank_EB_deficient():
    with pytest.raises(InfeasiblePlacementError, match=r"rank \[E, B\] = 3 < n = 4") as info:
        ds.place_pd(rlc_system(), [-1.0, -2.0, -3.0, -4.0])
    assert info.value.reason == "rank_EB_deficient"
    assert "request 3 poles" in str(info.value)


def test_rlc_proportional_feedback_places_rank_E_poles():
    sys = rlc_system()
    d = ds.place(sys, [-1 + 1j, -1 - 1j])
    E, AK = closed_loop_matrices(sys, d)
    assert d.n_finite == 2 and d.index == 1
    assert_charpoly(E, AK, [-1 + sp.I, -1 - sp.I])


def test_undriven_chain_is_a_clear_error():
    sys = undriven_chain_system()
    with pytest.raises(InfeasiblePlacementError) as info:
        ds.place_pd(sys, [-1.0, -2.0])
    assert info.value.reason == "not_impulse_controllable"
    assert "rank [E, B, A S_EB] < n" in str(info.value)
    with pytest.raises(InfeasiblePlacementError) as info:
        ds.place_pd(sys, [-1.0, -2.0, -3.0])
    assert info.value.reason == "rank_EB_deficient"
    with pytest.raises(InfeasiblePlacementError, match="not impulse controllable") as info:
        ds.place(sys, [-1.0, -2.0])
    assert info.value.reason == "not_impulse_controllable"


# ------------------------------------------------------------------------------------------
# multiplicity above rank B: the Schur method
# ------------------------------------------------------------------------------------------


def test_multiplicity_n_with_single_input_pd():
    sys = integer_system(3, 5, 4, 1)
    d = ds.place_pd(sys, [-1.0] * 5)
    assert d.method == "schur" and d.modes == "all_n"
    EK, AK = closed_loop_matrices(sys, d)
    assert_charpoly(EK, AK, [-1] * 5, rtol=1e-9)
    assert d.pole_backward_error <= 100 * 5 * EPS


def test_multiplicity_rank_E_with_single_input_p():
    sys = integer_system(5, 5, 4, 1)
    d = ds.place(sys, [-2.0] * 4)
    assert d.method == "schur" and d.n_finite == 4 and d.index == 1
    E, AK = closed_loop_matrices(sys, d)
    assert_charpoly(E, AK, [-2] * 4, rtol=1e-9)


def test_repeated_complex_pair_by_schur():
    sys = integer_system(7, 5, 4, 1)
    poles = [-1 + 1j, -1 - 1j, -1 + 1j, -1 - 1j, -2.0]
    d = ds.place_pd(sys, poles)
    assert d.method == "schur"
    EK, AK = closed_loop_matrices(sys, d)
    assert_charpoly(EK, AK, [-1 + sp.I, -1 - sp.I] * 2 + [-2], rtol=1e-9)


def test_forced_schur_method_matches_request():
    sys = integer_system(11, 6, 5, 2)
    poles = [-1.0, -2.0, -3.0, -1 + 1j, -1 - 1j, -4.0]
    d = ds.place_pd(sys, poles, method="schur")
    assert d.method == "schur"
    EK, AK = closed_loop_matrices(sys, d)
    assert_charpoly(EK, AK, [-1, -2, -3, -1 + sp.I, -1 - sp.I, -4], rtol=1e-9)


def test_multiplicity_up_to_rank_B_is_nondefective_with_knv():
    sys = integer_system(13, 5, 4, 2)
    d = ds.place_pd(sys, [-1.0, -1.0, -2.0, -3.0, -3.0])
    assert d.method == "knv"
    assert np.all(np.isfinite(d.eigenvalue_condition))
    assert d.max_condition < 1e8  # two independent eigenvectors per double pole
    EK, AK = closed_loop_matrices(sys, d)
    assert_charpoly(EK, AK, [-1, -1, -2, -3, -3], rtol=1e-9)


def test_knv_refuses_multiplicity_above_rank_B():
    with pytest.raises(ArgumentError, match="multiplicity 3"):
        ds.place_pd(integer_system(3, 5, 4, 2), [-1.0] * 3 + [-2.0, -3.0], method="knv")
    with pytest.raises(ArgumentError, match="multiplicity 2"):
        ds.place(integer_system(5, 5, 4, 1), [-1.0, -1.0, -2.0, -3.0], method="knv")


# ------------------------------------------------------------------------------------------
# uncontrollable modes
# ------------------------------------------------------------------------------------------


def test_missing_uncontrollable_eigenvalue_is_named():
    sys = uncontrollable_system()
    with pytest.raises(InfeasiblePlacementError, match="uncontrollable") as info:
        ds.place(sys, [-1.0, -2.0])
    assert info.value.reason == "not_r_controllable"
    assert np.allclose(info.value.uncontrollable, [-3.0], atol=1e-12)
    with pytest.raises(InfeasiblePlacementError) as info:
        ds.place_pd(sys, [-1.0, -2.0, -4.0])
    assert info.value.reason == "not_r_controllable"


@pytest.mark.parametrize("request_", [[-1.0, -3.0], [-1.0]])
def test_uncontrollable_eigenvalue_is_kept(request_):
    sys = uncontrollable_system()
    d = ds.place(sys, request_)
    assert np.allclose(d.uncontrollable_poles, [-3.0], atol=1e-12)
    assert sorted(d.poles.real.round(9).tolist()) == [-3.0, -1.0]
    E, AK = closed_loop_matrices(sys, d)
    assert_charpoly(E, AK, [-1, -3])


def test_uncontrollable_eigenvalue_kept_with_pd():
    sys = uncontrollable_system()
    d = ds.place_pd(sys, [-1.0, -2.0])
    assert d.modes == "all_n"
    EK, AK = closed_loop_matrices(sys, d)
    assert_charpoly(EK, AK, [-1, -2, -3])


def test_wrong_number_names_both_counts():
    with pytest.raises(InfeasiblePlacementError, match=r"exactly 2 \(or 1") as info:
        ds.place(uncontrollable_system(), [-1.0, -2.0, -4.0])
    assert info.value.reason == "wrong_number_of_poles"


# ------------------------------------------------------------------------------------------
# conventions, closed loop, timebase, python-control input
# ------------------------------------------------------------------------------------------


def test_closed_loop_system_uses_the_sign_convention():
    sys = chain_system(3)
    d = ds.place_pd(sys, [-1.0, -2.0, -3.0])
    cl = d.closed_loop
    A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
    assert np.array_equal(cl.E, E + B @ d.Kd)
    assert np.array_equal(cl.A, A - B @ d.Kp)
    assert np.array_equal(cl.B, B)
    assert np.allclose(np.sort_complex(cl.poles()), [-3, -2, -1], atol=1e-10)


def test_closed_loop_with_feedthrough_realizes_the_derivative_term():
    # y = C x + D u with u = -Kp x - Kd x' + v: G_cl(s) = (C - D Kp - s D Kd)(sE_K - A_K)^{-1}B + D
    sys = trap_system(C=[[1.0, 2.0]], D=[[3.0]])
    d = ds.place_pd(sys, [-1.0, -2.0])
    cl = d.closed_loop
    assert cl.nstates == 4
    A, B, C, D, E = (np.asarray(M) for M in (sys.A, sys.B, sys.C, sys.D, sys.E))
    EK, AK = E + B @ d.Kd, A - B @ d.Kp
    for s in (0.3j, 1.0 + 2.0j, -0.5):
        want = (C - D @ d.Kp - s * D @ d.Kd) @ np.linalg.solve(s * EK - AK, B) + D
        assert np.allclose(cl(s), want.item(), rtol=1e-10)


def test_closed_loop_without_derivative_feedthrough_keeps_n_states():
    sys = trap_system(C=[[1.0, 2.0]], D=[[3.0]])
    d = ds.place(sys, [-2.0])
    cl = d.closed_loop
    assert cl.nstates == 2
    assert np.array_equal(cl.C, np.asarray(sys.C) - np.asarray(sys.D) @ d.K)


def test_discrete_time_same_algebra():
    sys = trap_system(dt=0.1)
    d = ds.place_pd(sys, [0.5, -0.25])
    assert d.closed_loop.dt == 0.1
    EK, AK = closed_loop_matrices(sys, d)
    assert_charpoly(EK, AK, [sp.Rational(1, 2), sp.Rational(-1, 4)])


def test_state_space_input_matches_python_control_single_input():
    # E = I, single input: the gain is unique (Ackermann), so it equals control.place's.
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 2.0, -3.0]])
    B = np.array([[0.0], [0.0], [1.0]])
    P = ct.ss(A, B, np.eye(3), np.zeros((3, 1)))
    poles = [-1.0, -2.0, -3.0]
    d = ds.place(P, poles)
    assert d.modes == "all_n" and d.index == 0
    assert np.allclose(d.K, ct.place(A, B, poles), rtol=1e-10, atol=1e-12)


def test_user_derivative_gain():
    sys = chain_system(3)
    Kd = np.array([[1.0, 0.0, 0.0]])  # E + B Kd = [[0,1,0],[0,0,1],[1,0,0]] nonsingular
    d = ds.place_pd(sys, [-1.0, -2.0, -3.0], kd=Kd)
    assert np.array_equal(d.Kd, Kd) and d.modes == "all_n"
    EK, AK = closed_loop_matrices(sys, d)
    assert_charpoly(EK, AK, [-1, -2, -3])


def test_min_norm_derivative_gain_is_not_larger():
    sys = integer_system(17, 6, 4, 2)
    poles = [-1.0, -2.0, -3.0, -1 + 1j, -1 - 1j, -4.0]
    d_search = ds.place_pd(sys, poles)
    d_min = ds.place_pd(sys, poles, kd="min_norm")
    # the gain measure of the search: ||Kp|| tau + ||Kd||, tau = ||E||_2 / ||A||_2 the
    # time scale of the problem (Kd has the units of Kp times seconds)
    tau = np.linalg.norm(sys.E, 2) / np.linalg.norm(sys.A, 2)
    g = tau * d_min.Kp_norm + d_min.Kd_norm
    assert g <= 1.05 * (tau * d_search.Kp_norm + d_search.Kd_norm)
    assert d_min.modes == "all_n"


def test_design_object_is_frozen_and_readable():
    d = ds.place_pd(chain_system(3), [-1.0, -2.0, -3.0])
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.Kp = None
    with pytest.raises(ValueError):
        d.Kp[0, 0] = 1.0
    text = repr(d)
    assert text.startswith("PDDesign(") and "modes='all_n'" in text and "cond(E+BKd)" in text
    assert repr(ds.place(chain_system(3), [-1.0, -2.0])).startswith("PlacementDesign(")


def test_ill_conditioned_request_warns():
    # 12 states, one input, poles far from the open loop: the placement is ill-conditioned
    # (single-input gains are unique); the achieved poles then differ visibly.
    rng = np.random.default_rng(0)
    n = 14
    A = rng.standard_normal((n, n))
    B = rng.standard_normal((n, 1))
    sys = ds.dss(A, B, np.zeros((1, n)), 0, np.eye(n))
    with pytest.warns(IllConditionedWarning, match="differ from the requested"):
        ds.place(sys, -np.linspace(0.1, 0.2, n))


# ------------------------------------------------------------------------------------------
# robustness of the default derivative gain (physical models)
# ------------------------------------------------------------------------------------------


def carts_system():
    # Two carts (masses m1 = 1, m2 = 2) on springs to the wall (k1 = 4, k2 = 1), each driven
    # by a force, joined by a rigid link p1 = p2 with the link force lambda.  The reduced
    # model on the constraint (q = p1 = p2, state (q, q', lambda)):
    #   q' = v,  m1 v' = -k1 q + lambda + u1,  m2 v' = -k2 q - lambda + u2.
    # [m1, -1; m2, 1] is nonsingular, so lambda is algebraic (index 1); B covers both
    # dynamic rows, so rank [E, B] = 3 (C-controllable).
    m1, m2, k1, k2 = 1.0, 2.0, 4.0, 1.0
    E = np.array([[1.0, 0.0, 0.0], [0.0, m1, 0.0], [0.0, m2, 0.0]])
    A = np.array([[0.0, 1.0, 0.0], [-k1, 0.0, 1.0], [-k2, 0.0, -1.0]])
    B = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    return ds.dss(A, B, np.eye(3), np.zeros((3, 2)), E)


def arm_system():
    # The reduced linearization (14) of the two-link arm of the sliding-mode study
    # (sliding.linearize(sliding.paper.robot(), q0, force=10.0, form="reduced") at the
    # operating point q0 = (-pi/2, 80 deg), rounded to 6 digits): state (dq1, dq1',
    # dlambda), E = [[1, 0, 0], [0, D0 L0, 0]], A = [[0, 1, 0], [-F_q L0, 0, J0^T]],
    # B = [0; I2]; index 1 and C-controllable.
    E = np.array([[1.0, 0.0, 0.0], [0.0, 1.258919, 0.0], [0.0, 0.389459, 0.0]])
    A = np.array([[0.0, 1.0, 0.0], [-8.529395, 0.0, 0.0], [-0.681395, 0.0, -1.575692]])
    B = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    return ds.dss(A, B, np.eye(3), np.zeros((3, 2)), E)


# poles well beyond the open-loop dynamics (sqrt(k / m) ~ 1-3 rad/s): the regime in which a
# derivative gain that cancels the inertia saves the most gain
PHYSICAL = [
    pytest.param(carts_system, [-10.0, -20.0, -30.0], id="carts"),
    pytest.param(arm_system, [-30.0, -60.0, -50.0], id="two-link-arm"),
]


def unstable_perturbations(sys, Kp, Kd, delta, count=200, seed=0):
    """Number of ``count`` random plants ``A (1 + delta U), E (1 + delta V)`` (elementwise,
    ``U, V`` uniform in [-1, 1]: relative parameter errors up to ``delta``, structural
    zeros kept) whose closed loop under the fixed gains has a pole that is infinite or not
    in the open left half plane."""
    import scipy.linalg as sla

    A, B, E = np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.E)
    rng = np.random.default_rng(seed)
    bad = 0
    for _ in range(count):
        Ap = A * (1.0 + delta * rng.uniform(-1.0, 1.0, A.shape))
        Ep = E * (1.0 + delta * rng.uniform(-1.0, 1.0, E.shape))
        w = sla.eigvals(Ap - B @ Kp, Ep + B @ Kd)
        bad += int(not np.all(np.isfinite(w)) or np.max(w.real) >= 0.0)
    return bad


@pytest.mark.parametrize("model, poles", PHYSICAL)
def test_default_pd_design_survives_relative_parameter_errors(model, poles):
    # A derivative gain that cancels most of the inertia (E + B Kd nearly singular along the
    # motion) destabilises these loops for errors well below 5 % (the previous default: 77
    # and 89 of these 200 plants unstable); the default must keep all 200 stable.
    sys = model()
    d = ds.place_pd(sys, poles)
    assert d.modes == "all_n"
    EK, AK = closed_loop_matrices(sys, d)
    assert_charpoly(EK, AK, poles, rtol=1e-8)
    assert unstable_perturbations(sys, d.Kp, d.Kd, 0.05) == 0


@pytest.mark.parametrize("model, poles", PHYSICAL)
def test_singularity_distance_certifies_the_infinite_direction(model, poles):
    # 1 / rho(|EK^-1| (|E| + |B||Kd|)) bounds the relative componentwise perturbation of E
    # and B that makes E + B Kd singular: check the definition, and that random
    # perturbations up to 0.99 of it leave E + B Kd nonsingular (sign of det unchanged).
    sys = model()
    B, E = np.asarray(sys.B), np.asarray(sys.E)
    d = ds.place_pd(sys, poles)
    EK = E + B @ d.Kd
    M = np.abs(np.linalg.inv(EK)) @ (np.abs(E) + np.abs(B) @ np.abs(d.Kd))
    assert d.singularity_distance == pytest.approx(1.0 / max(abs(np.linalg.eigvals(M))))
    assert d.singularity_distance > 0.05
    rng = np.random.default_rng(3)
    eta = 0.99 * d.singularity_distance
    sign = np.sign(np.linalg.det(EK))
    for _ in range(200):
        Ep = E * (1.0 + eta * rng.choice([-1.0, 1.0], E.shape))
        Bp = B * (1.0 + eta * rng.choice([-1.0, 1.0], B.shape))
        assert np.sign(np.linalg.det(Ep + Bp @ d.Kd)) == sign
    # the gain-only choice cancels the inertia: a tiny distance, and unstable plants
    d_min = ds.place_pd(sys, poles, kd="min_norm")
    assert d_min.singularity_distance < 0.01
    assert unstable_perturbations(sys, d_min.Kp, d_min.Kd, 0.05) > 0


def test_singularity_weight_moves_the_design_away_from_singular_E_K():
    sys = arm_system()
    poles = [-30.0, -60.0, -50.0]
    d0 = ds.place_pd(sys, poles, singularity_weight=0.0)
    d1 = ds.place_pd(sys, poles)
    d2 = ds.place_pd(sys, poles, singularity_weight=2.0)
    assert d0.singularity_distance < d1.singularity_distance <= d2.singularity_distance * 1.001
    assert "singularity_distance=" in repr(d1)


# ------------------------------------------------------------------------------------------
# bad input
# ------------------------------------------------------------------------------------------


def test_not_self_conjugate():
    with pytest.raises(InfeasiblePlacementError, match="self-conjugate") as info:
        ds.place_pd(trap_system(), [-1 + 1j, -2.0])
    assert info.value.reason == "not_self_conjugate"
    with pytest.raises(InfeasiblePlacementError, match="no conjugate partner"):
        ds.place_pd(trap_system(), [-1 + 1j, -1 - 1.1j])


def test_nearly_conjugate_pairs_are_made_exact():
    # within sqrt(eps) relative: accepted as the exact pair, the gains are real
    d = ds.place_pd(trap_system(), [-1 + 1j, -1 - (1 + 1e-12) * 1j])
    assert d.Kp.dtype == float
    assert np.allclose(np.sort_complex(d.poles), [-1 - 1j, -1 + 1j], atol=1e-12)


@pytest.mark.parametrize(
    "poles, err",
    [
        ([[-1.0, -2.0], [-3.0, -4.0]], DimensionError),
        ([np.nan, -1.0], NonFiniteError),
        (["a", "b"], ArgumentError),
    ],
)
def test_bad_poles(poles, err):
    with pytest.raises(err):
        ds.place_pd(trap_system(), poles)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"method": "qr"}, "method"),
        ({"eigenvectors": "best"}, "eigenvectors"),
        ({"maxiter": -1}, "maxiter"),
        ({"weight": -1.0}, "weight"),
        ({"singularity_weight": -1.0}, "singularity_weight"),
        ({"singularity_weight": "x"}, "singularity_weight"),
        ({"kd": "large"}, "kd"),
        ({"kd": None}, "kd must be 'search', 'min_norm' or an m x n array"),
    ],
)
def test_bad_options(kwargs, match):
    with pytest.raises(ArgumentError, match=match):
        ds.place_pd(trap_system(), [-1.0, -2.0], **kwargs)


def test_bad_kd_shape_and_system():
    with pytest.raises(DimensionError, match="kd"):
        ds.place_pd(trap_system(), [-1.0, -2.0], kd=np.zeros((2, 2)))
    with pytest.raises(ArgumentError, match="DescriptorStateSpace"):
        ds.place(np.eye(2), [-1.0])


def test_no_warning_for_well_conditioned_problem():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ds.place_pd(chain_system(4), [-1.0, -2.0, -3.0, -4.0])


# ------------------------------------------------------------------------------------------
# diagnostics
# ------------------------------------------------------------------------------------------


def test_condition_numbers_match_the_direct_formula():
    # E + B Kd nonsingular: all eigenvalues finite; left/right eigenvectors from LAPACK ggev.
    import scipy.linalg as sla

    sys = integer_system(19, 6, 5, 2)
    d = ds.place_pd(sys, [-1.0, -2.0, -3.0, -1 + 1j, -1 - 1j, -4.0])
    EK, AK = closed_loop_matrices(sys, d)
    w, vl, vr = sla.eig(AK, EK, left=True, right=True)
    nA, nE = np.linalg.norm(AK, 2), np.linalg.norm(EK, 2)
    for lam, kap in zip(d.poles, d.eigenvalue_condition, strict=True):
        i = int(np.argmin(np.abs(w - lam)))
        x, y = vr[:, i], vl[:, i]
        want = (nA + abs(lam) * nE) * np.linalg.norm(x) * np.linalg.norm(y) / abs(y.conj() @ EK @ x)
        assert abs(kap - want) <= 1e-6 * want


def test_condition_numbers_bound_perturbations_index_one():
    # First-order bound |d lambda| <= kappa * delta for perturbations of relative size delta
    # of A_K and E_K (Higham and Higham 1998); the finite eigenvalues of the perturbed
    # index-one pencil come from the pencil layer.
    sys = rlc_system()
    d = ds.place(sys, [-1 + 1j, -1 - 1j])
    E, AK = closed_loop_matrices(sys, d)
    rng = np.random.default_rng(1)
    delta = 1e-9
    for _ in range(5):
        dA, dE = rng.standard_normal(AK.shape), rng.standard_normal(E.shape)
        dA *= delta * np.linalg.norm(AK, 2) / np.linalg.norm(dA, 2)
        dE *= delta * np.linalg.norm(E, 2) / np.linalg.norm(dE, 2)
        w = pencil_structure(AK + dA, E + dE).finite_eigenvalues
        for lam, kap in zip(d.poles, d.eigenvalue_condition, strict=True):
            assert np.min(np.abs(w - lam)) <= 2 * kap * delta


def test_place_refusal_advice_on_place_pd_is_followed():
    """place refuses a system that is not impulse controllable (E = N_2, A = I, B = e1:
    the review case); the message says how many poles place_pd assigns (rank [E, B] = 1).
    Following it must succeed: the achieved finite pole is the requested one and the
    closed loop is impulse-free."""
    E, B = np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[1.0], [0.0]])
    sys = ds.dss(np.eye(2), B, [[1.0, 0.0]], 0, E)
    with pytest.raises(InfeasiblePlacementError) as info:
        ds.place(sys, [])
    assert info.value.reason == "not_impulse_controllable"
    msg = str(info.value)
    q = int(np.linalg.matrix_rank(np.hstack([E, B])))
    assert q == 1 and f"rank [E, B] = {q}" in msg and "place_pd" in msg
    count = int(re.search(r"request (\d+)", msg).group(1))
    assert count == q
    with pytest.raises(InfeasiblePlacementError):  # what the old message suggested
        ds.place_pd(sys, [-1.0, -2.0])
    d = ds.place_pd(sys, [-1.0, -2.0][:count])
    assert np.allclose(d.poles, [-1.0], atol=1e-9)
    assert d.index <= 1


def test_place_refusal_says_when_place_pd_cannot_either():
    """E = N_2, A = I and a zero input: rank [E, B, A S_EB] = 1 < 2, so no PD feedback
    gives an impulse-free loop; the message of place says so, and place_pd refuses."""
    sys = ds.dss(np.eye(2), [[0.0], [0.0]], [[1.0, 0.0]], 0, [[0.0, 1.0], [0.0, 0.0]])
    with pytest.raises(InfeasiblePlacementError, match=r"place_pd\) cannot either"):
        ds.place(sys, [])
    with pytest.raises(InfeasiblePlacementError):
        ds.place_pd(sys, [-1.0])


def test_pd_design_from_gains_reproduces_place_pd_and_rejects_bad_gains():
    """Given gains get the diagnostics of place_pd (same poles, same E + B Kd measures);
    gains of the wrong shape, or whose closed loop keeps an infinite pole, are refused."""
    sys = trap_system()
    d = ds.place_pd(sys, [-1.0, -2.0])
    again = ds.pd_design_from_gains(sys, d.Kp, d.Kd, [-1.0, -2.0])
    assert again.method == "given" and again.modes == d.modes
    np.testing.assert_allclose(np.sort(again.poles.real), [-2.0, -1.0], atol=1e-10)
    assert again.cond_E_cl == pytest.approx(d.cond_E_cl, rel=1e-12)
    assert again.singularity_distance == pytest.approx(d.singularity_distance, rel=1e-12)
    with pytest.raises(DimensionError, match="Kp"):
        ds.pd_design_from_gains(sys, np.zeros((2, 2)), d.Kd, [-1.0, -2.0])
    with pytest.raises(ds.InfeasiblePlacementError):  # Kd = 0 keeps E singular
        ds.pd_design_from_gains(sys, d.Kp, np.zeros_like(d.Kd), [-1.0, -2.0])
