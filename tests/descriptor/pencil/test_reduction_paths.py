"""Both implementations of the narrow staircase steps give the same, correct reduction.

A step that compresses few columns into many ``E``-rows uses Givens rotations of adjacent
rows and an RZ factorization (``_staircase.GIVENS_COST`` decides); a wide step uses dense
QR / RQ factorizations.  The pencils of the tests are small, so the choice is forced here
both ways; reference structures come from the canonical-block constructions.
"""

import contextlib

import numpy as np
import pytest
from _pencil_cases import check_orthogonal_form, make_case
from hypothesis import given
from strategies import pencil_cases
from test_split import check_split

from descriptor.pencil import (
    _staircase,
    finite_infinite_split,
    kronecker_like_form,
    pencil_structure,
)

PATHS = pytest.mark.parametrize("cost", [0, 10**9], ids=["givens", "dense"])


@contextlib.contextmanager
def givens_cost(cost):
    saved = _staircase.GIVENS_COST, _staircase.GIVENS_MAX_WIDTH
    _staircase.GIVENS_COST = cost
    _staircase.GIVENS_MAX_WIDTH = 10**9
    try:
        yield
    finally:
        _staircase.GIVENS_COST, _staircase.GIVENS_MAX_WIDTH = saved


@PATHS
@given(case=pencil_cases(max_size=30))
def test_structure_and_form_on_both_paths(cost, case):
    with givens_cost(cost):
        check_structure_and_form(case)


def check_structure_and_form(case):
    st = pencil_structure(case.A, case.E)
    assert st.right_indices == case.right and st.left_indices == case.left
    assert st.infinite_divisors == case.infinite
    assert st.n_finite == case.eigenvalues.size
    klf = kronecker_like_form(case.A, case.E)
    check_orthogonal_form(klf, case.A, case.E)
    i = j = 0
    for nu, mu in klf.right_staircase:
        assert not klf.E[i:, j : j + mu].any()
        i += nu
        j += mu
    fA, fE = klf.finite_part
    assert np.array_equal(fE, np.triu(fE))


@PATHS
@given(case=pencil_cases(regular=True, max_size=30))
def test_split_on_both_paths(cost, case):
    with givens_cost(cost):
        for order in ("finite_first", "infinite_first"):
            sp = finite_infinite_split(case.A, case.E, order=order)
            check_split(sp, case.A, case.E, case)


@PATHS
def test_wide_rotation_steps(cost):
    # ten blocks L_2 and ten N_2 next to a finite part: steps of width 10-20, so that the
    # rotation path also runs its blocked RZ factorization (width >= 8).
    rng = np.random.default_rng(12)
    case = make_case(rng, right=(2,) * 10, infinite=(2,) * 10, finite=[(-1.0, 1), (0.5, 2)])
    with givens_cost(cost):
        check_structure_and_form(case)


@pytest.mark.parametrize("rectangular", [False, True], ids=["square", "with B"])
def test_permutation_standard_form(rectangular):
    # E with at most one nonzero in every row and column: the standard form is made of
    # permutations.  Constructed pencil: A = I_4, E = diag(2, 0.5, 0, 3) with its rows and
    # columns permuted (an orthogonal equivalence): finite eigenvalues 1/2, 2, 1/3 and one
    # Jordan block of order 1 at infinity.  With B = e_1 appended ([sE - A, -B]) the first
    # mode is controllable: L_1 instead of the eigenvalue 1/2, the others stay finite (the
    # mode with the zero of E is not reached by B: still a nondynamic mode).
    pr, pc = [2, 0, 3, 1], [1, 3, 0, 2]
    E = np.diag([2.0, 0.5, 0.0, 3.0])[np.ix_(pr, pc)]
    A = np.eye(4)[np.ix_(pr, pc)]
    if rectangular:
        b = np.zeros((4, 1))
        b[pr.index(0), 0] = 1.0
        A, E = np.hstack([A, -b]), np.hstack([E, np.zeros((4, 1))])
    st = pencil_structure(A, E)
    finite = [2.0, 1 / 3] if rectangular else [0.5, 2.0, 1 / 3]
    assert np.allclose(np.sort(st.finite_eigenvalues.real), np.sort(finite), atol=1e-14)
    assert st.infinite_divisors == (1,)
    assert st.right_indices == ((1,) if rectangular else ())
    klf = kronecker_like_form(A, E)
    check_orthogonal_form(klf, A, E)
    # the standard form itself is made of permutations: Q and Z are 0/1 matrices and the
    # transformed pencil holds the entries of the data, exactly
    A1, E1, Q, Z, r, _ = _staircase.standard_form(A, E, klf.tol, True)
    assert r == 3
    for P in (Q, Z):
        assert set(np.unique(P).tolist()) <= {0.0, 1.0}
    assert np.array_equal(Q.T @ A @ Z, A1) and np.array_equal(Q.T @ E @ Z, E1)
