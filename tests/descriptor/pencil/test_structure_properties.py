"""Property tests: the computed Kronecker structure equals the constructed one.

Pencils are assembled from canonical blocks of a drawn structure (right ``L_k``, left
``L_k^T``, Jordan blocks at infinity, finite Jordan blocks with multiple and complex
eigenvalues), scaled block by block by factors in ``[0.1, 10]`` and overall by
``[1e-3, 1e3]``, and hidden by random orthogonal (or nonsingular, condition 10)
transformations; sizes up to 40.  The default profile runs 100 cases per test,
``pytest --heavy`` 2,500.
"""

import numpy as np
from _pencil_cases import match_eigenvalues
from hypothesis import given
from hypothesis import strategies as hst
from strategies import pencil_cases

from descriptor.pencil import is_regular, normal_rank, pencil_structure

#: Allowed eigenvalue error: ``(EIG_FACTOR * n * eps * ||(A, E)||)^(1/k) * max(1, |lambda|)``
#: for a cluster whose largest Jordan block has size ``k`` (see ``match_eigenvalues``).
#: The factor covers the rank threshold (``100 n eps ||.||_1``, the size of the blocks the
#: reduction may discard), the block scaling (ratio up to 100) and the mixing (condition 10).
EIG_FACTOR = 1e5


def check_structure(st, case):
    assert st.shape == case.shape, case.name
    assert st.right_indices == case.right, case.name
    assert st.left_indices == case.left, case.name
    assert st.infinite_divisors == case.infinite, case.name
    assert st.normal_rank == case.normal_rank, case.name
    assert st.n_finite == case.eigenvalues.size, case.name
    m, n = case.shape
    assert st.regular == (m == n and not case.right), case.name


@given(pencil_cases())
def test_structure_matches_construction(case):
    st = pencil_structure(case.A, case.E)
    check_structure(st, case)
    ratio = match_eigenvalues(st.finite_eigenvalues, case, factor=EIG_FACTOR)
    assert ratio <= 1.0, f"{case.name}: eigenvalue error {ratio:.3g} x allowed"


@given(pencil_cases())
def test_derived_counts(case):
    st = pencil_structure(case.A, case.E)
    assert st.n_nondynamic == len(case.infinite)
    assert st.n_impulsive == sum(h - 1 for h in case.infinite)
    assert st.n_infinite == sum(case.infinite)
    if st.regular:
        assert st.index == max(case.infinite, default=0)
        # for a regular pencil: n_impulsive = rank E - n_f and n_nondynamic = n - rank E
        rank_E = np.linalg.matrix_rank(case.E, tol=st.tol)
        assert st.n_impulsive == rank_E - st.n_finite
        assert st.n_nondynamic == case.shape[0] - rank_E
    else:
        assert st.index is None


@given(pencil_cases())
def test_is_regular_and_normal_rank_agree_with_structure(case):
    st = pencil_structure(case.A, case.E)
    assert is_regular(case.A, case.E) == st.regular
    assert normal_rank(case.A, case.E) == case.normal_rank


@given(pencil_cases())
def test_eigenvalues_sorted_with_adjacent_conjugates(case):
    w = pencil_structure(case.A, case.E).finite_eigenvalues
    # documented order: by real part, then |imag| (a pair keeps its two members together,
    # even when two pairs coincide)
    key = [(z.real, abs(z.imag)) for z in w]
    assert key == sorted(key)
    i = 0
    while i < w.size:
        if w[i].imag != 0:
            assert w[i].imag > 0 and w[i + 1] == np.conj(w[i])
            i += 2
        else:
            i += 1


@given(pencil_cases(max_size=30))
def test_transposed_pencil_swaps_left_and_right(case):
    # (sE - A)^T has the left indices as right indices and the same infinite divisors.
    st = pencil_structure(case.A.T, case.E.T)
    assert st.right_indices == case.left
    assert st.left_indices == case.right
    assert st.infinite_divisors == case.infinite
    assert st.n_finite == case.eigenvalues.size


@given(
    pencil_cases(max_size=30, mixes=("orthogonal",)),
    hst.integers(0, 2**31 - 1),
    hst.floats(0.0, 6.0),
)
def test_state_scaling_with_balance_gives_the_same_structure(case, seed, decades):
    """Diagonal equivalence ``D1 (sE - A) D2`` (row and column scalings, each entry
    ``10^u`` with ``u`` uniform in ``[-decades, decades]``, up to 1e+-6: a change of the
    units of the states and of the equations): with ``balance=True`` the structure is the
    constructed one and the finite eigenvalues are those of the unscaled pencil (the
    scaling is an exact equivalence)."""
    rng = np.random.default_rng(seed)
    m, n = case.shape
    d1 = 10.0 ** rng.uniform(-decades, decades, m)
    d2 = 10.0 ** rng.uniform(-decades, decades, n)
    A, E = d1[:, None] * case.A * d2, d1[:, None] * case.E * d2
    s = pencil_structure(A, E, balance=True)
    check_structure(s, case)
    ratio = match_eigenvalues(s.finite_eigenvalues, case, factor=EIG_FACTOR)
    assert ratio <= 1.0, f"{case.name}: eigenvalue error {ratio:.3g} x allowed"
