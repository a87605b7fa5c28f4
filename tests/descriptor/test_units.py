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


# --------------------------------------------------------------------------------------------
# designs in the units of the states and of the equations (balanced design units)
# --------------------------------------------------------------------------------------------

# The reduced linearization of the two-link arm of the robot paper (Section IV) at
# q1 = 15 deg, lambda = 10 N: sliding.linearize(paper.robot(), q, 10.0, form="reduced"),
# rounded to 8 digits; states (q1, q1', lambda), inputs the two joint torques.
ROBOT_E = np.array([[1.0, 0, 0], [0, 1.25891854, 0], [0, 0.38945927, 0]])
ROBOT_A = np.array([[0, 1.0, 0], [5.94027986, 0, 0], [3.909068, 0, -1.5756924]])
ROBOT_B = np.array([[0, 0], [1.0, 0], [0, 1.0]])
ROBOT_POLES = [-30.0, -60.0, -50.0]


def _robot_design(rows, states, balance=True):
    P, T = np.diag(rows), np.diag(states)
    G = ds.dss(P @ ROBOT_A @ T, P @ ROBOT_B, np.eye(3) @ T, 0, P @ ROBOT_E @ T)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        d = ds.place_pd(G, ROBOT_POLES, balance=balance)
    # the gains of the original states (x = T x_new)
    return d, d.Kp @ np.linalg.inv(T), d.Kd @ np.linalg.inv(T)


@pytest.mark.parametrize(
    "rows, states",
    [((1, 1e3, 1e3), (1, 1, 1)), ((1, 1e6, 1e6), (1, 1, 1)), ((1, 1, 1), (1, 1e-3, 3)),
     ((1e-4, 1, 1), (1e6, 1, 1e-6))],
)  # fmt: skip
def test_place_pd_on_the_robot_does_not_depend_on_the_units(rows, states):
    """The same equations multiplied by 1e3 or 1e6, or the states in other units, give the
    same closed loop: before, ``Kp[0]`` went from 2260 to 20 to 6 and the componentwise
    distance of ``E + B Kd`` to singularity from 0.64 to 3e-3 to 3e-6 (reported by a
    review of the robot study).  Reference: the design in the units as given."""
    d0, Kp0, Kd0 = _robot_design((1, 1, 1), (1, 1, 1))
    d1, Kp1, Kd1 = _robot_design(rows, states)
    assert _rel_pole_error(d1.poles, ROBOT_POLES) < 1e-6
    assert d1.singularity_distance == pytest.approx(d0.singularity_distance, rel=1e-4)
    # the same gains, up to the sign of the completion of E + B Kd, which two exactly
    # equivalent designs of this system differ by (the Kp, Kd of the force state)
    assert np.abs(np.abs(Kp1) - np.abs(Kp0)).max() <= 0.02 * np.abs(Kp0).max()
    assert np.abs(np.abs(Kd1) - np.abs(Kd0)).max() <= 0.02 * np.abs(Kd0).max()


def test_place_pd_on_the_robot_in_bad_units_without_balancing_is_another_design():
    """The contrast that shows the test above can fail: computed in the units of the
    data (``balance=False``), the design with the equations scaled by 1e6 is close to
    singular (its distance to singularity falls by orders of magnitude)."""
    d0 = _robot_design((1, 1, 1), (1, 1, 1), balance=False)[0]
    d1 = _robot_design((1, 1e6, 1e6), (1, 1, 1), balance=False)[0]
    assert d1.singularity_distance < 1e-3 * d0.singularity_distance


@FEW
@given(
    st.integers(0, 2**31 - 1),
    st.integers(1, 8),
    st.integers(0, 8),
    st.floats(-6, 6),
    st.floats(-6, 6),
    st.lists(st.floats(-6, 6), min_size=16, max_size=16),
)
def test_balancing_scaling_is_equivariant(seed, n, m, ea, eb, exps):
    """:func:`balancing_scaling` of ``(a Dl A Dr, Dl E Dr, b Dl B)`` gives the same scaled
    data as that of ``(A, E, B)``, for every change of units (the least-squares problem
    absorbs the units exactly; reference: the data in their own units).  Drawn changes
    that put an entry within a factor 1e3 of ``BALANCE_NOISE`` times the largest of its
    matrix are left out: below that spread an entry cannot be told from rounding noise
    (it is left out of the balancing, by design)."""
    from hypothesis import assume

    from descriptor.design._problem import BALANCE_NOISE, balancing_scaling

    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n)) * (rng.random((n, n)) < 0.7)
    E = rng.standard_normal((n, n)) * (rng.random((n, n)) < 0.5)
    B = rng.standard_normal((n, m))
    a, b = 10.0**ea, 10.0**eb
    dl, dr = 10.0 ** np.array(exps[:n]), 10.0 ** np.array(exps[8 : 8 + n])
    scaled = (a * dl[:, None] * A * dr, dl[:, None] * E * dr, b * dl[:, None] * B)
    for M in (A, E, B, *scaled):
        nz = np.abs(M[M != 0])
        assume(nz.size == 0 or nz.min() > 1e3 * BALANCE_NOISE * nz.max())
    s0 = balancing_scaling(A, E, B, pole_scale=1.0)
    s1 = balancing_scaling(*scaled, pole_scale=a)
    for M0, M1 in zip(s0.data(A, E, B), s1.data(*scaled), strict=True):
        assert np.allclose(M1, M0, rtol=1e-8, atol=0.0)


@FEW
@given(
    st.integers(0, 2**31 - 1),
    st.integers(1, 8),
    st.integers(1, 2),
    st.floats(-3, 3),
    st.lists(st.floats(-3, 3), min_size=16, max_size=16),
)
def test_pd_designs_are_as_good_in_every_unit_of_states_and_equations(seed, nc, rho, ea, exps):
    """``place_pd`` on ``(a Dl A Dr, Dl E Dr, Dl B)`` (units of time, equations and states
    changed by up to 1e3) assigns the poles ``a p`` with gains that are equivalent to the
    design in the original units: the distance of ``E + B Kd`` to singularity (a
    componentwise measure, the same for equivalent gains) agrees within a factor 10.
    Reference: the hidden-structure systems of ``test_design_cases`` with a nonsingular
    ``E`` (C-controllable).  Measured on 150 such draws (units up to 1e+-3): the same
    distance to 1e-6 in 105, within a factor 3.7 in all (the robust eigenvectors are a
    local optimum, which the coordinates of the separation can change); without balancing
    60 differed by more than 2 times, 27 by more than 10 times and one design was
    singular."""
    from hypothesis import assume

    from descriptor.exceptions import SingularPencilError

    case = make_case(seed, nc, rho + 1, nc, rho)
    n = case.n
    assume(case.rank_EB == n)
    a = 10.0**ea
    dl, dr = 10.0 ** np.array(exps[:n]), 10.0 ** np.array(exps[8 : 8 + n])
    poles = random_poles(seed, n)
    C = np.ones((1, n))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        try:
            d0 = ds.place_pd(ds.dss(case.A, case.B, C, 0, case.E), poles)
            G1 = ds.dss(a * dl[:, None] * case.A * dr, dl[:, None] * case.B, C / dr, 0,
                        dl[:, None] * case.E * dr)  # fmt: skip
            d1 = ds.place_pd(G1, a * np.asarray(poles))
        except (InfeasiblePlacementError, SingularPencilError):
            assume(False)  # verdicts taken in bad units (not what is tested here)
    # the poles as accurate as in the original units (nearly repeated requested poles of a
    # single-input system are ill-conditioned in every unit: the design's own accuracy)
    e0 = _rel_pole_error(d0.poles, poles)
    assert _rel_pole_error(d1.poles, a * np.asarray(poles)) < max(1e-6, 100 * e0)
    ratio = d1.singularity_distance / d0.singularity_distance
    assert 0.1 <= ratio <= 10.0, ratio


def test_gains_do_not_depend_on_the_unit_of_each_input():
    """The second input in other units (``B -> B diag(1, 1e3)``): the gains are those of
    the original inputs, ``diag(1, 1e3) K_new = K``, to rounding (reported by a review
    when the balancing had one factor for all inputs: 12 % apart).  Reference: the design
    in the units as given."""
    rng = np.random.default_rng(7)
    n = 5
    E = rng.standard_normal((n, 3)) @ rng.standard_normal((3, n))
    A, B = rng.standard_normal((n, n)), rng.standard_normal((n, 2))
    for s2 in (1e3, 1e-3):
        S = np.diag([1.0, s2])
        K0 = ds.place(ds.dss(A, B, np.eye(n), np.zeros((n, 2)), E), [-1.0, -2.0, -3.0]).K
        K1 = ds.place(ds.dss(A, B @ S, np.eye(n), np.zeros((n, 2)), E), [-1.0, -2.0, -3.0]).K
        assert np.linalg.norm(S @ K1 - K0) <= 1e-9 * np.linalg.norm(K0)
        poles = [-1.0, -2.0, -3.0, -4.0, -5.0]
        G0 = ds.dss(A - np.eye(n), B, np.eye(n), np.zeros((n, 2)), np.eye(n))
        G1 = ds.dss(A - np.eye(n), B @ S, np.eye(n), np.zeros((n, 2)), np.eye(n))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", IllConditionedWarning)
            d0, d1 = ds.place_pd(G0, poles), ds.place_pd(G1, poles)
        assert np.linalg.norm(S @ d1.Kp - d0.Kp) <= 1e-9 * np.linalg.norm(d0.Kp)
        assert np.linalg.norm(S @ d1.Kd - d0.Kd) <= 1e-9 * max(np.linalg.norm(d0.Kd), 1.0)
