"""The rank of ``E`` certified by its pivoted QR factor (``descriptor.pencil._rank_e``).

References: the singular values of every ``E`` here are known by construction
(``U diag(s) V'`` with random orthogonal ``U``, ``V`` and chosen ``s``), so the exact rank
decision at any threshold is known; the bounds are those of the module notes (interlacing
of singular values, Golub and Van Loan, Sec. 8.6; Weyl's inequality for the dropped
block).  Kahan's matrix (Golub and Van Loan, Sec. 5.4.3) is the classic case where column
pivoting does not reveal the rank.
"""

import math

import numpy as np
import pytest
from _pencil_cases import make_case, random_orthogonal
from hypothesis import given, settings
from hypothesis import strategies as st

from descriptor.pencil import pencil_structure
from descriptor.pencil._rank_e import decide_rank_E, rank_of_E, triangular_pencil
from descriptor.pencil.decisions import DROP_MARGIN, FLIP_FACTOR, decide

FEW = settings(max_examples=min(settings.default.max_examples, 60), deadline=None)


def _with_values(s, m, n, rng):
    S = np.zeros((m, n))
    S[np.arange(len(s)), np.arange(len(s))] = s
    return random_orthogonal(m, rng) @ S @ random_orthogonal(n, rng).T


@FEW
@given(
    seed=st.integers(0, 2**31 - 1),
    n=st.integers(2, 40),
    extra=st.integers(-3, 3),
    nullity=st.integers(0, 5),
    spread=st.floats(0.0, 8.0),
    gap=st.floats(-16.0, -1.0),
    scale=st.sampled_from([1e-9, 1e-3, 1.0, 1e4, 1e9]),
)
def test_decision_equals_the_singular_value_decision_and_bounds_hold(
    seed, n, extra, nullity, spread, gap, scale
):
    """Certified or not, the rank is the one the singular values give, and a certified
    decision's bounds bracket the true values (kept bound <= sigma_r, dropped bound >=
    sigma_{r+1}, up to the rounding of the factorization, ``10 max(m, n) eps ||E||_2``),
    at every scale of E."""
    rng = np.random.default_rng(seed)
    m = max(1, n + extra)
    k = min(m, n)
    nullity = min(nullity, k)
    r = k - nullity
    s = np.sort(10.0 ** rng.uniform(-spread, 0.0, r))[::-1].tolist()
    s += (10.0**gap * rng.uniform(0.1, 1.0, nullity)).tolist()
    s = scale * np.array(s)
    E = _with_values(s, m, n, rng)
    true = np.linalg.svd(E, compute_uv=False)
    t = 100 * max(m, n) * np.finfo(float).eps * np.linalg.norm(E, 1)
    got_r, dec = decide_rank_E(rank_of_E(E), t)
    want_r, want = decide(true, t, "rank E", 0)
    assert got_r == want_r
    if dec.bounds:
        slack = 10 * max(m, n) * np.finfo(float).eps * true[0]
        assert not dec.fragile and not want.fragile
        assert dec.smallest_kept <= want.smallest_kept + slack
        assert dec.largest_dropped >= want.largest_dropped - slack
        assert dec.smallest_kept > FLIP_FACTOR * t and dec.largest_dropped <= t / DROP_MARGIN
    else:
        assert dec == want or np.isclose(dec.smallest_kept, want.smallest_kept, rtol=1e-8)


def test_well_conditioned_E_is_certified_without_an_svd(monkeypatch):
    """A well-conditioned E (singular values in [0.5, 2]) is decided by the factor alone:
    no SVD is computed (an SVD would raise here)."""
    import descriptor.pencil._rank_e as rank_module

    rng = np.random.default_rng(3)
    E = _with_values(np.linspace(2.0, 0.5, 30), 30, 30, rng)
    monkeypatch.setattr(rank_module, "svd_values", lambda M: pytest.fail("an SVD was computed"))
    r, dec = decide_rank_E(rank_of_E(E), 1e-12)
    assert r == 30 and dec.bounds and dec.largest_dropped == 0.0
    # the bound is within sqrt(n) of sigma_min = 0.5 (Frobenius norm of the inverse)
    assert 0.5 / math.sqrt(30) <= dec.smallest_kept <= 0.5


def test_near_threshold_falls_back_to_the_singular_values():
    """A singular value within FLIP_FACTOR of the threshold is not certified: the record
    holds the singular values themselves (not bounds) and flags the fragile decision."""
    rng = np.random.default_rng(4)
    t = 1e-10
    E = _with_values([1.0, 0.5, 10 * t, 0.0], 4, 4, rng)
    r, dec = decide_rank_E(rank_of_E(E), t)
    assert r == 3 and not dec.bounds and dec.fragile_kept
    assert dec.smallest_kept == pytest.approx(10 * t, rel=1e-6)


def test_kahan_matrix_where_pivoting_hides_the_rank():
    """Kahan's matrix: column pivoting leaves every diagonal entry of R far above
    sigma_min, so the factor cannot certify it; the decision is made on the singular
    values (the smallest is below the threshold: rank n - 1)."""
    n, c = 90, 0.285
    sn = math.sqrt(1 - c * c)
    K = np.diag(sn ** np.arange(n)) @ (np.eye(n) - c * np.triu(np.ones((n, n)), 1))
    true = np.linalg.svd(K, compute_uv=False)
    t = true[-1] * 10
    r, dec = decide_rank_E(rank_of_E(K), t)
    assert r == n - 1 and not dec.bounds
    assert np.abs(np.diagonal(rank_of_E(K).R)).min() > t  # the factor alone would say n


def test_partial_permutation_is_exact():
    E = np.zeros((3, 4))
    E[0, 2], E[2, 0] = 3.0, -1e-20
    r, dec = decide_rank_E(rank_of_E(E), 1e-12)
    assert r == 1 and not dec.bounds and dec.largest_dropped == 1e-20


def test_triangular_pencil_is_an_orthogonal_equivalence():
    rng = np.random.default_rng(5)
    A, E = rng.standard_normal((12, 12)), rng.standard_normal((12, 12))
    info = rank_of_E(E)
    H, R = triangular_pencil(info, A)
    assert not np.tril(R, -1).any()
    want = np.sort_complex(np.linalg.eigvals(np.linalg.solve(E, A)))
    got = np.sort_complex(np.linalg.eigvals(np.linalg.solve(R, H)))
    assert np.allclose(got, want, rtol=1e-10)


@pytest.mark.parametrize("scale", [1e-8, 1.0, 1e8])
def test_structure_records_a_certified_decision_in_every_unit(scale):
    """A hidden pencil with a well-conditioned E: pencil_structure records the rank of E
    as certified bounds, the structure is the constructed one, and the same in every
    scale of E (time unit) and of the whole pencil."""
    rng = np.random.default_rng(6)
    case = make_case(rng, right=(2,), left=(1,), infinite=(1, 2), finite=[(-1.0, 1), (3.0, 1)])
    for A, E in ((case.A, scale * case.E), (scale * case.A, scale * case.E)):
        st = pencil_structure(A, E)
        assert st.right_indices == case.right and st.left_indices == case.left
        assert st.infinite_divisors == case.infinite
        rank_E = [d for d in st.decisions if d.stage == "rank E"]
        assert len(rank_E) == 1 and rank_E[0].bounds
