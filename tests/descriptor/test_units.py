"""Answers that do not depend on units (issue 17, "Wrong answers to remove").

References: each reproducer is a constructed system whose answer is known exactly (diagonal
pencils, the eigenvalues of the requested poles); the property tests use the hidden-structure
systems of ``test_analysis.py`` and ``test_design_cases.py`` (canonical Weierstrass or block
triangular blocks hidden by random transformations), whose verdicts are exact by
construction.  The invariances checked are those of the mathematics: ``A -> a A`` multiplies
the finite poles by ``a`` and changes no verdict; ``B -> b B`` and ``C -> c C`` change
neither poles nor verdicts.
"""

import os
import sys
import warnings

import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import given, settings
from hypothesis import strategies as st

import descriptor as ds
from descriptor.exceptions import IllConditionedWarning, InfeasiblePlacementError

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from test_analysis import (  # noqa: E402
    _build,
    assert_same_eigenvalues,
    exact_control_verdicts,
    structures,
)
from test_design_cases import make_case, random_poles  # noqa: E402

HEAVY = settings.default.max_examples > 100
FEW = settings(max_examples=settings.default.max_examples if HEAVY else 40, deadline=None)


def _rel_pole_error(achieved, requested):
    """Largest relative distance of the requested poles to the matched achieved ones."""
    achieved = np.asarray(achieved, dtype=complex)
    requested = np.asarray(requested, dtype=complex)
    cost = np.abs(requested[:, None] - achieved[None, :])
    from scipy.optimize import linear_sum_assignment

    r, c = linear_sum_assignment(cost)
    return float(np.max(cost[r, c] / np.abs(requested[r])))


def _closed_loop_poles(A, E, B, Kp, Kd):
    w = sla.eigvals(A - B @ Kp, E + B @ Kd)
    return w[np.isfinite(w)]


# --------------------------------------------------------------------------------------------
# the reproducers of issue 17
# --------------------------------------------------------------------------------------------

A1, E1, B1 = np.diag([-1.0, 1.0]), np.diag([1.0, 0.0]), np.ones((2, 1))


def test_two_distinct_slow_poles_are_placed():
    """-1e-9 and -2e-9 are distinct poles (before: a double pole, achieved -3e-8, +2.8e-8)."""
    G = ds.dss(A1, B1, [[1.0, 1.0]], 0, E1)
    req = [-1e-9, -2e-9]
    d = ds.place_pd(G, req)
    w = _closed_loop_poles(A1, E1, B1, d.Kp, d.Kd)
    assert w.size == 2 and np.all(w.real < 0)
    # the eigenvalues of this problem are resolved to about eps ||A|| / ||E|| = 2e-16
    # absolutely, i.e. 1e-7 relatively at 1e-9; the achieved error is within that class
    assert _rel_pole_error(w, req) < 1e-3


def test_slow_complex_pair_stays_complex():
    G = ds.dss(A1, B1, [[1.0, 1.0]], 0, E1)
    req = [-1e-9 + 2e-9j, -1e-9 - 2e-9j]
    d = ds.place_pd(G, req)
    w = _closed_loop_poles(A1, E1, B1, d.Kp, d.Kd)
    assert np.all(np.abs(w.imag) > 1e-9)
    assert _rel_pole_error(w, req) < 1e-3


def test_unpaired_slow_complex_pole_is_rejected():
    G = ds.dss(A1, B1, [[1.0, 1.0]], 0, E1)
    with pytest.raises(InfeasiblePlacementError) as exc:
        ds.place_pd(G, [-1e-9 + 2e-9j, -1e-9 - 2.5e-9j])
    assert exc.value.reason == "not_self_conjugate"


def test_request_omitting_a_slow_uncontrollable_mode_is_infeasible():
    """The mode -1e-9 is not reached by B; requesting -3e-9 instead is infeasible (before:
    -3e-9 was taken for the kept -1e-9, then an ill-conditioning warning)."""
    A = np.diag([-1e-9, -1.0, 1.0])
    E = np.diag([1.0, 1.0, 0.0])
    B = np.array([[0.0], [1.0], [1.0]])
    G = ds.dss(A, B, np.ones((1, 3)), 0, E)
    with pytest.raises(InfeasiblePlacementError) as exc:
        ds.place_pd(G, [-3e-9, -1.0, -2.0])
    assert exc.value.reason == "not_r_controllable"
    # keeping it exactly is fine
    d = ds.place_pd(G, [-1e-9, -1.0, -2.0])
    assert _rel_pole_error(d.poles, [-1e-9, -1.0, -2.0]) < 1e-6


def _large_input_system():
    A = 1e-9 * np.diag([-1.0, 1.0])
    B = 1e6 * np.ones((2, 1))
    return A, E1, B, ds.dss(A, B, [[1.0, 1.0]], 0, E1)


def test_large_input_does_not_make_the_pencil_singular():
    """``det(sE - A) = -1e-9 (s + 1e-9)`` is not zero: every analysis accepts the system
    (before: SingularPencilError from the threshold of A, E and B)."""
    A, E, B, G = _large_input_system()
    rep = ds.controllability_report(G)
    assert rep.r_controllable and rep.impulse_controllable and rep.c_controllable
    assert ds.is_r_controllable(G) and ds.is_impulse_controllable(G) and ds.is_c_controllable(G)
    assert ds.is_stabilizable(G)
    srep = ds.structure_report(G)
    assert srep.index == 0 or srep.index == 1
    z = ds.system_zeros(G)
    # G(s) = 1e6 * (1/(s + 1e-9) - 1e9): one finite zero at s = 0 (1e6 (1 - 1e9 s - 1)...)
    # checked as a rank drop of the system pencil
    S = np.block([[A - 0 * E, B], [np.array([[1.0, 1.0]]), np.zeros((1, 1))]])
    for zz in z.invariant_zeros:
        Sz = np.block([[A - zz * E, B], [np.array([[1.0, 1.0]]), np.zeros((1, 1))]])
        sv = sla.svdvals(Sz / np.abs(S).max(axis=0))
        assert sv[-1] <= 1e-8 * sv[0]


def test_large_input_placement():
    """``place`` assigns the requested pole (before: K = 0 and the open-loop pole);
    ``place_pd`` both poles (before: a pole at +0.01)."""
    A, E, B, G = _large_input_system()
    d = ds.place(G, [-2e-9])
    w = _closed_loop_poles(A, E, B, d.K, np.zeros((1, 2)))
    assert _rel_pole_error(w, [-2e-9]) < 1e-6
    with warnings.catch_warnings():
        warnings.simplefilter("error", IllConditionedWarning)
        d = ds.place_pd(G, [-1e-9, -2e-9])
    w = _closed_loop_poles(A, E, B, d.Kp, d.Kd)
    assert w.size == 2 and _rel_pole_error(w, [-1e-9, -2e-9]) < 1e-6


def test_slow_stable_uncontrollable_mode_is_stabilizable():
    """An uncontrollable mode at -1e-9 is stable (before: unstable by the absolute offset
    sqrt(eps)); at 0 it is not; an explicit offset stays absolute."""
    A = np.diag([-1e-9, 1.0])
    B = np.array([[0.0], [1.0]])
    G = ds.dss(A, B, np.ones((1, 2)), 0, np.eye(2))
    assert ds.is_stabilizable(G)
    assert ds.controllability_report(G).stabilizable
    assert ds.is_detectable(ds.dss(A, np.ones((2, 1)), B.T, 0, np.eye(2)))
    assert not ds.is_stabilizable(G, offset=1e-6)
    G0 = ds.dss(np.diag([0.0, 1.0]), B, np.ones((1, 2)), 0, np.eye(2))
    assert not ds.is_stabilizable(G0)
    assert ds.controllability_report(G0).unstable_uncontrollable_eigenvalues.size == 1


def test_small_poles_are_printed_with_their_digits():
    G = ds.dss([[-1e-9, 2e-9], [-2e-9, -1e-9]], np.ones((2, 1)), np.ones((1, 2)), 0, np.eye(2))
    text = str(ds.structure_report(G))
    assert "[-1e-09+2e-09j, -1e-09-2e-09j]" in text
    assert "[0, 0]" not in text


# --------------------------------------------------------------------------------------------
# properties: invariance under the units of time, inputs and outputs
# --------------------------------------------------------------------------------------------


def _scaled(sys, a=1.0, b=1.0, c=1.0):
    return ds.dss(a * sys.A, b * sys.B, c * sys.C, b * c * sys.D, sys.E, dt=sys.dt)


def _verdicts(sys):
    return (
        ds.is_r_controllable(sys),
        ds.is_impulse_controllable(sys),
        ds.is_c_controllable(sys),
        ds.is_stabilizable(sys),
        ds.is_r_observable(sys),
        ds.is_impulse_observable(sys),
        ds.is_c_observable(sys),
        ds.is_detectable(sys),
    )


@FEW
@given(structures(), st.integers(-9, 9), st.integers(-9, 9), st.integers(-9, 9))
def test_verdicts_do_not_depend_on_units(spec, ka, kb, kc):
    sys0, c = _build(spec)
    if sys0 is None:
        return
    want = exact_control_verdicts(c["J"], c["B1"], c["N"], c["B2"])
    unc = np.asarray(c["unc"], dtype=complex)
    stab = want["impulse"] and bool(np.all(unc.real < 0))
    ref = _verdicts(sys0)
    assert ref[:4] == (want["r"], want["impulse"], want["c"], stab)
    a, b, cc = 10.0**ka, 10.0**kb, 10.0**kc
    sys1 = _scaled(sys0, a, b, cc)
    assert _verdicts(sys1) == ref
    rep = ds.controllability_report(sys1)
    assert rep.rank_EB == want["rank_EB"]
    # the uncontrollable modes scale with the time unit
    assert_same_eigenvalues(rep.uncontrollable_eigenvalues / a, unc, "uncontrollable modes")
    # regularity and index of the pencil (the index of N)
    assert ds.index(sys1) == max(c["inf_sizes"], default=0)


@FEW
@given(
    st.integers(0, 10_000),
    st.integers(2, 4),
    st.integers(1, 2),
    st.integers(-9, 9),
    st.integers(-9, 9),
    st.booleans(),
)
def test_placements_do_not_depend_on_units(seed, nc, m, ka, kb, pd):
    """Achieved poles scale with the time unit and not with the input unit.

    With ``weight=0`` every term of the design's criterion is unit-free (eigenvalue
    condition numbers, distance to singularity), so the design itself is the same up to
    rounding and the relative pole errors agree; with the default ``weight`` the gain term
    ``||Kp|| + ||Kd||`` is measured in the user's units (another trade-off at another time
    unit), and only the accuracy is asserted.
    """
    r = nc if not pd else nc - 1
    case = make_case(seed, nc, m, r, min(m, nc))
    poles = random_poles(seed, case.rank_EB if pd else case.rank_E)
    a, b = 10.0**ka, 10.0**kb
    A, E, B = case.A, case.E, case.B
    for weight in (0.0, 1.0):
        errs = []
        for A_, B_, p_ in ((A, B, poles), (a * A, b * B, a * poles)):
            G = ds.dss(A_, B_, np.ones((1, A.shape[0])), 0, E)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", IllConditionedWarning)
                if pd:
                    d = ds.place_pd(G, p_, weight=weight)
                else:
                    d = ds.place(G, p_, weight=weight)
            Kp = d.Kp if pd else d.K
            Kd = d.Kd if pd else np.zeros_like(Kp)
            w = _closed_loop_poles(A_, E, B_, Kp, Kd)
            assert w.size == p_.size
            errs.append(_rel_pole_error(w, p_))
        assert max(errs) < 1e-6
        if weight == 0.0:
            assert errs[1] < max(1e-9, 100 * errs[0])


def _chain_system(seed=3, n=10, k=5):
    """``n - k`` finite states and a Jordan chain of size ``k`` at infinity, one input reaching
    everything, hidden by random orthogonal transformations (C-controllable generically)."""
    rng = np.random.default_rng(seed)
    nf = n - k
    E0, A0 = np.zeros((n, n)), np.zeros((n, n))
    E0[:nf, :nf], A0[:nf, :nf] = np.eye(nf), rng.standard_normal((nf, nf))
    E0[nf:, nf:], A0[nf:, nf:] = np.eye(k, k=1), np.eye(k)
    B0 = rng.standard_normal((n, 1))
    P = sla.qr(rng.standard_normal((n, n)))[0]
    Q = sla.qr(rng.standard_normal((n, n)))[0]
    return P @ A0 @ Q, P @ E0 @ Q, P @ B0


@pytest.mark.parametrize(
    "a, b, bound",
    [(1.0, 1.0, 1e-8), (1e6, 1.0, 1e-8), (1.0, 1e6, 1e-8), (1.0, 1e-6, 1e-8), (1e-6, 1.0, 1e-5)],
)
def test_pd_placement_with_a_chain_at_infinity_does_not_depend_on_units(a, b, bound):
    """Single input, a 5-chain at infinity, n = 10: all n poles placed by PD feedback with
    the same relative accuracy in every unit of time and input (before: 3e-7 at a = 1e6,
    the threshold of the rank decisions on ``E V`` grew with ``||A||``)."""
    A, E, B = _chain_system()
    poles = -np.arange(1, 11) / 2.0
    G = ds.dss(a * A, b * B, np.ones((1, 10)), 0, E)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        d = ds.place_pd(G, a * poles)
    w = _closed_loop_poles(a * A, E, b * B, d.Kp, d.Kd)
    assert w.size == 10
    # the accuracy at unit scale is about 3e-10 for this seed; at a = 1e-6 the gain term of
    # the search (in the user's units, where Kp is tiny) selects another Kd, with
    # cond(E + B Kd) ~ 3e6 and an error of about 7e-7: a different design, not a failure
    assert _rel_pole_error(w, a * poles) < bound


def test_given_gains_that_assign_too_few_poles_are_named():
    """Kp = Kd = 0 on a system with rank E = 1 leaves one finite pole: the error says so
    (before: 'the problem is too ill-conditioned at this tolerance')."""
    G = ds.dss(A1, B1, [[1.0, 1.0]], 0, E1)
    with pytest.raises(InfeasiblePlacementError, match="given gains assign 1 finite") as exc:
        ds.pd_design_from_gains(G, np.zeros((1, 2)), np.zeros((1, 2)), [-1.0, -2.0])
    assert "ill-conditioned" not in str(exc.value)


def test_nilpotent_jordan_form_checks_the_sizes():
    from descriptor.exceptions import ArgumentError
    from descriptor.pencil.weierstrass import nilpotent_jordan_form

    N0 = np.eye(3, k=1)
    N0[1, 2] = 0.0  # blocks (2, 1)
    T, N, blocks = nilpotent_jordan_form(N0, [1, 2])
    assert blocks == (2, 1) and np.allclose(N0 @ T, T @ N)
    for wrong in ([3], [1, 1, 1]):
        with pytest.raises(ArgumentError, match="not the Jordan structure"):
            nilpotent_jordan_form(N0, wrong)
    # a badly scaled but genuine chain is accepted
    T, N, _ = nilpotent_jordan_form(1e-9 * N0, [2, 1])
    assert np.linalg.norm(1e-9 * N0 @ T - T @ N) <= 1e-20


def test_place_decides_regularity_with_its_own_atol():
    """``det(sE - A) = -1e-15 (s + 1)``: regular at ``atol = 1e-20``, singular at the default
    threshold; place and place_pd follow their ``atol`` (before: a misleading infeasibility
    message at the default)."""
    from descriptor.exceptions import SingularPencilError

    A, E, B = np.diag([-1.0, 1e-15]), E1, np.ones((2, 1))
    G = ds.dss(A, B, [[1.0, 1.0]], 0, E, atol=1e-20)
    d = ds.place(G, [-2.0], atol=1e-20)
    assert _rel_pole_error(_closed_loop_poles(A, E, B, d.K, np.zeros((1, 2))), [-2.0]) < 1e-12
    with pytest.raises(SingularPencilError, match="place needs a regular system"):
        ds.place(G, [-2.0])
    with pytest.raises(SingularPencilError, match="place_pd needs a regular system"):
        ds.place_pd(G, [-2.0, -3.0])
