"""Pencil algorithms on raw matrices (the lower layer of :mod:`descriptor`).

For the pencil ``sE - A`` (MatrixPencils.jl writes ``A - λE``); functions take ``(A, E)``.

========================================  ===============================================
function                                  computes
========================================  ===============================================
:func:`pencil_structure`                  Kronecker structure of any pencil: finite
                                          eigenvalues, infinite elementary divisors, right
                                          and left Kronecker indices, normal rank
:func:`is_regular`, :func:`normal_rank`   the cheap parts of it (right staircase only)
:func:`kronecker_like_form`               the orthogonal Kronecker-like form behind it
:func:`finite_infinite_split`             orthogonal finite/infinite split of a regular
                                          pencil
:func:`weierstrass`                       Weierstrass form ``P E Q = diag(I, N)``,
                                          ``P A Q = diag(J, I)`` with a conditioning report
:func:`balance_pencil`                    diagonal balancing by SLICOT TG01AD
:func:`row_compression`,                  orthogonal rank-revealing compressions with a
:func:`column_compression`                given threshold
========================================  ===============================================

This subpackage never imports the system layer.  Every rank decision uses one threshold per
problem (:mod:`descriptor.tolerance`).
"""

from .balance import balance_pencil
from .compression import column_compression, row_compression
from .split import FiniteInfiniteSplit, finite_infinite_split
from .structure import (
    KroneckerLikeForm,
    PencilStructure,
    is_regular,
    kronecker_like_form,
    normal_rank,
    pencil_structure,
    sort_eigenvalues,
)
from .weierstrass import (
    WeierstrassCondition,
    WeierstrassForm,
    nilpotent_jordan_form,
    weierstrass,
)

__all__ = [
    "PencilStructure",
    "pencil_structure",
    "is_regular",
    "normal_rank",
    "KroneckerLikeForm",
    "kronecker_like_form",
    "FiniteInfiniteSplit",
    "finite_infinite_split",
    "WeierstrassForm",
    "WeierstrassCondition",
    "weierstrass",
    "nilpotent_jordan_form",
    "balance_pencil",
    "row_compression",
    "column_compression",
    "sort_eigenvalues",
]
