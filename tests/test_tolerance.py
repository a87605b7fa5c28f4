"""Tests of the tolerance policy (descriptor.tolerance)."""

import numpy as np
import pytest

from descriptor.exceptions import ArgumentError
from descriptor.tolerance import EPS, default_rtol, numerical_rank, rank_tolerance


def test_default_is_relative_to_largest_one_norm():
    A = np.array([[1.0, -3.0], [2.0, 0.0]])  # 1-norm 3
    E = np.eye(2)
    assert rank_tolerance(A, E) == pytest.approx(default_rtol(2) * 3.0)


def test_absolute_tolerance_alone_disables_relative_default():
    assert rank_tolerance(np.eye(3) * 100, atol=1e-3) == 1e-3


def test_both_tolerances_take_the_maximum():
    assert rank_tolerance(np.eye(3), atol=1e-20, rtol=1e-6) == pytest.approx(1e-6)


@pytest.mark.parametrize("bad", [-1.0, np.nan, np.inf])
def test_bad_tolerances_raise(bad):
    with pytest.raises(ArgumentError, match="atol"):
        rank_tolerance(np.eye(2), atol=bad)
    with pytest.raises(ArgumentError, match="rtol"):
        rank_tolerance(np.eye(2), rtol=bad)


def test_numerical_rank_uses_the_threshold():
    M = np.diag([1.0, 1e-3, 1e-17])
    tol = rank_tolerance(M)
    assert tol > 1e-17 and tol < 1e-3
    assert numerical_rank(M, tol) == 2
    assert default_rtol(1) > EPS
