"""Recorded rank decisions and the widest-plateau default (issue 17, "Rank decisions you
can see").

References: every pencil is assembled from canonical Kronecker blocks (``_pencil_cases``;
Gantmacher, vol. II, ch. XII) and hidden by random orthogonal transformations, so its
structure is known exactly; the plateau reproducer is the one of issue 17 (L4 + L4^T + N3
with the finite eigenvalues +-10).  The single-input chain is the controllability pencil
``[sI - A, -b]`` of a pair with a known uncontrollable block (its eigenvalues given).
"""

import warnings

import numpy as np
import pytest
from _pencil_cases import make_case, random_orthogonal
from hypothesis import given, settings
from hypothesis import strategies as st

import descriptor as ds
from descriptor.exceptions import IllConditionedWarning
from descriptor.pencil import _staircase as staircase
from descriptor.pencil import kronecker_like_form, pencil_structure
from descriptor.pencil.decisions import RankDecision, plateau, widest_plateau
from descriptor.pencil.realization import RankDecision as RealizationRankDecision

FEW = settings(max_examples=min(settings.default.max_examples, 40), deadline=None)


def _plateau_case(seed):
    rng = np.random.default_rng(seed)
    return make_case(rng, right=(4,), left=(4,), infinite=(3,), finite=[(10.0, 1), (-10.0, 1)])


def _same(st, case):
    return (
        st.right_indices == case.right
        and st.left_indices == case.left
        and st.infinite_divisors == case.infinite
        and st.n_finite == len(case.eigenvalues)
    )


def test_one_record_type():
    assert RealizationRankDecision is RankDecision


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("scale", [1e-6, 1e-3, 1.0, 1e3, 1e6])
def test_plateau_reproducer_of_issue_17(seed, scale):
    """L4 + L4^T + N3 with eigenvalues +-10: right at every scale by default."""
    case = _plateau_case(seed)
    st = pencil_structure(scale * case.A, scale * case.E)
    assert _same(st, case), st
    assert np.allclose(np.sort(st.finite_eigenvalues.real), [-10.0, 10.0], rtol=1e-6)
    lo, hi = st.plateau
    assert lo < st.tol < hi
    # the plateau of the structure spans many decades around the threshold taken
    assert hi / lo > 1e6


@pytest.mark.parametrize("time", [1e-6, 1e6])
def test_plateau_reproducer_time_scaled(time):
    case = _plateau_case(0)
    st = pencil_structure(time * case.A, case.E)
    assert _same(st, case)
    assert np.allclose(np.sort(st.finite_eigenvalues.real), [-10 * time, 10 * time], rtol=1e-6)


def test_explicit_tolerance_keeps_its_meaning():
    """An explicit rtol is used as given: here 100 n eps is below the staircase noise of
    the last steps of the chains, and the structure is the one of that threshold."""
    case = _plateau_case(0)
    n = max(case.A.shape)
    rtol = 100 * n * np.finfo(float).eps
    scale = max(np.linalg.norm(case.A, 1), np.linalg.norm(case.E, 1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        st = pencil_structure(case.A, case.E, rtol=rtol)
    assert st.tol == pytest.approx(rtol * scale)
    assert st.default_tol is None
    assert all(d.threshold == st.tol for d in st.decisions)
    # and a threshold inside the plateau gives the known structure
    assert _same(pencil_structure(case.A, case.E, rtol=1e-9), case)


def test_raised_threshold_is_said():
    case = _plateau_case(0)
    st = pencil_structure(1e3 * case.A, 1e3 * case.E)
    if st.default_tol is not None:
        assert st.tol > st.default_tol
        assert "instead of the default" in st.tolerance_text()[0]


def test_fragile_decision_warns_naming_the_step():
    # E = diag(1, 1e-12): at rtol 1e-13 the kept sigma 1e-12 is within 1e3 of the threshold
    A, E = np.eye(2), np.diag([1.0, 1e-12])
    with pytest.warns(IllConditionedWarning, match="rank E, step 0"):
        st = pencil_structure(A, E, rtol=1e-13)
    assert st.n_finite == 2
    d = st.narrowest_decision
    assert d.stage == "rank E" and d.smallest_kept == pytest.approx(1e-12)


def test_decisions_of_a_known_staircase():
    """L_2 + N_2: every recorded decision is consistent with its ranks, and the plateau
    of the structure contains the threshold."""
    rng = np.random.default_rng(5)
    case = make_case(rng, right=(2,), infinite=(2,), finite=[(1.0, 1)])
    st = pencil_structure(case.A, case.E)
    assert st.decisions
    for d in st.decisions:
        assert d.largest_dropped <= d.threshold < d.smallest_kept
        assert 0 <= d.rank <= d.size
    lo, hi = plateau(st.decisions)
    assert lo < st.tol < hi
    klf = kronecker_like_form(case.A, case.E)
    assert klf.decisions and klf.structure().decisions == klf.decisions


def test_widest_plateau_prefers_the_default_when_it_is_clear():
    calls = []

    def run(t):
        calls.append(t)
        return "r", [RankDecision("s", 0, t, 1, 2, 1.0, 1e-16)]

    choice = widest_plateau(run, 1e-13, 1e-16)
    assert calls == [1e-13] and not choice.raised and choice.tol == 1e-13


@FEW
@given(
    st.integers(0, 2**31 - 1),
    st.lists(st.integers(0, 4), min_size=1, max_size=2),
    st.lists(st.integers(0, 4), max_size=2),
    st.lists(st.integers(1, 3), max_size=2),
    st.sampled_from([1e-6, 1e-3, 1.0, 1e3, 1e6]),
)
def test_hidden_structures_at_every_scale(seed, right, left, infinite, scale):
    """Pencils of known structure hidden by orthogonal transformations, finite eigenvalues
    up to 10 in modulus, multiplied by 1e-6 ... 1e6: the default gives the structure."""
    rng = np.random.default_rng(seed)
    case = make_case(rng, right=right, left=left, infinite=infinite, finite=[(10.0, 1), (-3.0, 1)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IllConditionedWarning)
        st = pencil_structure(scale * case.A, scale * case.E)
    assert _same(st, case), (st, case.name)


def test_single_input_chain_matches_the_rotations():
    """The dgghrd path of a one-column chain makes the decisions of the rotation path."""
    rng = np.random.default_rng(11)
    n, k = 60, 20
    Ad = np.zeros((n, n))
    Ad[: n - k, : n - k] = rng.standard_normal((n - k, n - k))
    Ad[n - k :, n - k :] = np.diag(np.linspace(-1.0, 1.0, k))  # the uncontrollable modes
    Ad[: n - k, n - k :] = rng.standard_normal((n - k, k))
    b = np.zeros((n, 1))
    b[: n - k] = rng.standard_normal((n - k, 1))
    U = random_orthogonal(n, rng)
    A = np.hstack([U.T @ Ad @ U, -U.T @ b])
    E = np.hstack([np.eye(n), np.zeros((n, 1))])
    fast = pencil_structure(A, E, rtol=1e-10)
    old = staircase.HESSENBERG_FROM
    try:
        staircase.HESSENBERG_FROM = 10**9
        slow = pencil_structure(A, E, rtol=1e-10)
    finally:
        staircase.HESSENBERG_FROM = old
    assert fast.right_indices == slow.right_indices == (n - k,)
    assert fast.n_finite == k
    assert np.allclose(np.sort(fast.finite_eigenvalues.real), np.linspace(-1, 1, k), atol=1e-8)
    assert len(fast.decisions) == len(slow.decisions)


def test_reports_print_the_narrowest_decision():
    A = np.diag([-1.0, -2.0, 1.0])
    E = np.diag([1.0, 1.0, 0.0])
    G = ds.dss(A, [[1.0], [0.0], [1.0]], np.ones((1, 3)), 0, E)
    rep = ds.structure_report(G)
    assert rep.controllability.decisions and rep.observability.decisions
    assert rep.structure.decisions
    assert str(rep).count("narrowest rank decision") == 3
    assert "narrowest rank decision" in str(ds.controllability_report(G))


def test_design_records_its_decisions():
    A = np.diag([-1.0, 1.0])
    G = ds.dss(A, np.ones((2, 1)), np.eye(2), 0, np.eye(2))
    d = ds.place(G, [-2.0, -3.0])
    assert d.decisions and all(isinstance(x, RankDecision) for x in d.decisions)
