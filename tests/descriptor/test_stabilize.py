"""The "stabilize only" kernel (descriptor._placement._stabilize.stabilizing_gain).

References: systems of known structure (``_lqr_cases.Case``: Weierstrass form hidden by
random transformations), so the open-loop finite eigenvalues (those of ``J``) and the
number of impulsive modes are known; the closed loop is checked by its own eigenvalues and
the textbook impulse-freeness rank test.
"""

import numpy as np
import pytest
import scipy.linalg as sla
from _lqr_cases import Case, is_impulse_free, match
from hypothesis import given, settings
from hypothesis import strategies as st

import descriptor as ds
from descriptor._placement._stabilize import stabilizing_gain
from descriptor.exceptions import ArgumentError, InfeasiblePlacementError
from descriptor.tolerance import rank_tolerance

HEAVY = settings.default.max_examples > 100


def _finite(A, E):
    lam = sla.eigvals(A, E)
    return lam[np.isfinite(lam) & (np.abs(lam) < 1e8)]


def _run(case, sdeg, discrete=False, **kw):
    A, E, B = case.A, case.E, case.B
    tol = rank_tolerance(A, E, B)
    st_ = stabilizing_gain(A, E, B, sdeg, tol, discrete=discrete, **kw)
    return st_, _finite(A - B @ st_.K, E)


@pytest.mark.parametrize("sdeg", [0.0, -0.5, 0.3])
@pytest.mark.parametrize("seed", range(4))
def test_index1_keeps_the_good_eigenvalues(seed, sdeg):
    rng = np.random.default_rng(seed)
    case = Case(rng, nf=5, orders=(1, 1), m=2)
    st_, lam = _run(case, sdeg)
    J = np.linalg.eigvals(case.J)
    good, bad = J[J.real <= sdeg], J[J.real > sdeg]
    assert st_.preliminary_gain.any() == False  # noqa: E712 - index one: no K0
    assert match(st_.kept, good) < 1e-9 and match(st_.moved, bad) < 1e-9
    assert match(lam, np.r_[good, 2 * sdeg - bad.real + 1j * bad.imag]) < 1e-7
    assert is_impulse_free(case.A - case.B @ st_.K, case.E)
    if bad.size == 0:
        assert np.abs(st_.K).max() == 0.0


@pytest.mark.parametrize("orders", [(2,), (3,), (1, 2)])
def test_impulsive_modes_are_removed_and_stabilized(orders):
    rng = np.random.default_rng(sum(orders))
    case = Case(rng, nf=3, orders=orders, m=2)
    st_, lam = _run(case, -0.2)
    assert is_impulse_free(case.A - case.B @ st_.K, case.E)
    assert lam.size == np.linalg.matrix_rank(case.E)
    assert np.all(lam.real <= -0.2 + 1e-9)
    assert np.abs(st_.preliminary_gain).max() > 0


@pytest.mark.parametrize("seed", range(3))
def test_discrete_time(seed):
    rng = np.random.default_rng(10 + seed)
    case = Case(rng, nf=5, orders=(1,), m=2)
    st_, lam = _run(case, 0.9, discrete=True)
    J = np.linalg.eigvals(case.J)
    good, bad = J[np.abs(J) <= 0.9], J[np.abs(J) > 0.9]
    assert match(lam, np.r_[good, 0.81 / bad.conj()]) < 1e-7
    assert np.all(np.abs(lam) <= 0.9 + 1e-9)


def test_given_targets():
    rng = np.random.default_rng(3)
    case = Case(rng, nf=5, orders=(1,), m=2)
    st0, _ = _run(case, 0.0)
    targets = -1.0 - np.arange(st0.moved.size)
    st_, lam = _run(case, 0.0, poles=targets)
    assert match(lam, np.r_[st0.kept, targets]) < 1e-7
    with pytest.raises(InfeasiblePlacementError, match="target poles"):
        _run(case, 0.0, poles=targets[:-1] if targets.size else [-1.0])
    with pytest.raises(ArgumentError, match="region"):
        _run(case, 0.0, poles=-targets)


@settings(max_examples=200 if HEAVY else 15)
@given(seed=st.integers(0, 2**31), orders=st.sampled_from([(1,), (1, 1), (2,), (3,)]))
def test_property_closed_loop_stable_and_minimal_change(seed, orders):
    """Random systems: impulse-free closed loop, every finite pole left of sdeg, and the
    good open-loop eigenvalues (index <= 1) unchanged."""
    rng = np.random.default_rng(seed)
    case = Case(rng, nf=4, orders=orders, m=2)
    sdeg = -0.1
    st_, lam = _run(case, sdeg)
    # gains up to 1e5 (impulsive modes reflected from far right): the toolbox's rank test
    cl = ds.dss(case.A - case.B @ st_.K, case.B, np.eye(case.n), 0, case.E)
    assert ds.is_impulse_free(cl)
    assert lam.size == np.linalg.matrix_rank(case.E)
    assert np.all(lam.real <= sdeg + 1e-8 * max(1.0, np.abs(lam).max()))
    if max(orders) <= 1:
        J = np.linalg.eigvals(case.J)
        assert match(st_.kept, J[J.real <= sdeg]) < 1e-8


def test_errors():
    # impulsive mode not reachable
    E = np.eye(2, k=1)
    with pytest.raises(InfeasiblePlacementError, match="not impulse controllable") as info:
        stabilizing_gain(np.eye(2), E, np.array([[1.0], [0.0]]), 0.0, 1e-12)
    assert info.value.reason == "not_impulse_controllable"
    # unstable uncontrollable mode 2
    A, E = np.diag([2.0, -1.0, -1.0]), np.diag([1.0, 1.0, 0.0])
    B = np.array([[0.0], [1.0], [1.0]])
    with pytest.raises(InfeasiblePlacementError, match="not stabilizable") as info:
        stabilizing_gain(A, E, B, 0.0, 1e-12)
    assert info.value.reason == "not_stabilizable"
    assert info.value.uncontrollable == pytest.approx([2.0])
    # ... but with sdeg = 3 nothing needs to move
    st_ = stabilizing_gain(A, E, B, 3.0, 1e-12)
    assert st_.moved.size == 0 and np.abs(st_.K).max() == 0.0
    with pytest.raises(ArgumentError):
        stabilizing_gain(A, E, B, np.nan, 1e-12)
    with pytest.raises(ArgumentError):
        stabilizing_gain(A, E, B, -0.5, 1e-12, discrete=True)


# ------------------------------------------------------------------------------------------
# place(sys, sdeg=...): the kernel through the public function, verified by finish
# ------------------------------------------------------------------------------------------


def _finite_eigs(A, E):
    w = sla.eigvals(A, E)
    return np.sort_complex(w[np.isfinite(w)])


def _index1_plant(b=1.0):
    """Finite eigenvalues 1 (unstable), -2, -0.5 and one non-dynamic mode (constructed)."""
    A, E = np.diag([1.0, -2.0, -0.5, 1.0]), np.diag([1.0, 1.0, 1.0, 0.0])
    return A, E, b * np.ones((4, 1))


@pytest.mark.parametrize("b", [1e-6, 1.0, 1e6])
def test_place_sdeg_moves_only_the_bad_eigenvalue(b):
    A, E, B = _index1_plant(b)
    design = ds.place(ds.dss(A, B, np.ones((1, 4)), 0, E), sdeg=-0.1)
    # reference: the kept eigenvalues -2, -0.5 stay; 1 is reflected across -0.1 to -1.2
    assert np.allclose(_finite_eigs(A - B @ design.K, E), [-2.0, -1.2, -0.5], rtol=1e-10)
    assert design.index <= 1 and design.method == "stabilize"


def test_place_sdeg_accepts_targets_for_the_moved_eigenvalues():
    A, E, B = _index1_plant()
    design = ds.place(ds.dss(A, B, np.ones((1, 4)), 0, E), [-7.0], sdeg=-0.1)
    assert np.allclose(_finite_eigs(A - B @ design.K, E), [-7.0, -2.0, -0.5], rtol=1e-10)


def test_place_sdeg_makes_an_index_two_system_impulse_free_and_stable():
    # x1' = x2, 0 = x1 - u: index 2, impulse controllable (rank [E, A S, B] = 2)
    sys = ds.dss([[0.0, 1.0], [1.0, 0.0]], [[0.0], [-1.0]], np.eye(2), 0, np.diag([1.0, 0.0]))
    design = ds.place(sys, sdeg=-1.0)
    assert ds.index(design.closed_loop) <= 1
    assert np.all(design.poles.real <= -1.0)


def test_place_sdeg_discrete_time():
    A, E, B = np.diag([1.5, 0.2, 1.0]), np.diag([1.0, 1.0, 0.0]), np.ones((3, 1))
    design = ds.place(ds.dss(A, B, np.ones((1, 3)), 0, E, dt=0.1), sdeg=0.9)
    w = _finite_eigs(A - B @ design.K, E)
    assert np.all(np.abs(w) <= 0.9 + 1e-12) and np.any(np.isclose(w, 0.2))


def test_place_sdeg_typed_errors():
    A, E, B = _index1_plant()
    B[0] = 0.0  # the unstable eigenvalue 1 is uncontrollable
    sys = ds.dss(A, B, np.ones((1, 4)), 0, E)
    with pytest.raises(InfeasiblePlacementError) as err:
        ds.place(sys, sdeg=-0.1)
    assert err.value.reason == "not_stabilizable"
    with pytest.raises(ArgumentError, match="sdeg"):
        ds.place(sys)
