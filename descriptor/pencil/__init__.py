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

Shared kernels
--------------
The system layer also calls the following modules, which take matrices and thresholds and
are not re-exported here (their ``__all__`` lists the shared names; they are internal API):

* :mod:`descriptor.pencil.controllability` -- the controllability staircase and the
  separation of the uncontrollable finite modes (analysis and design);
* :mod:`descriptor.pencil.infinity` -- rank tests at infinity and the one decision on the
  polynomial part of the transfer matrix (analysis, conversions, design);
* :mod:`descriptor.pencil.zeros` -- the system pencil and its zeros;
* :mod:`descriptor.pencil.regularity` -- the fast regularity test of a system's pencil and
  the errors for singular pencils;
* :mod:`descriptor.pencil.evaluation` -- the blocked solve on a generalized Schur form behind
  ``sys(s)``;
* :mod:`descriptor.pencil.decouple` -- block diagonalization by generalized Sylvester
  equations (the finite/infinite and stable/unstable decouplings of the additive
  decompositions, the norms, the Gramians and the balanced reduction);
* ``_slicot`` (one checked wrapper per SLICOT routine) and ``_scaling`` (the scaling
  diagnosis of a threshold).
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
