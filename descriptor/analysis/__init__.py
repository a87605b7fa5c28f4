"""Controllability, observability, zeros and structure reports of descriptor systems.

For a regular descriptor system ``E x' = A x + B u, y = C x + D u`` (``E, A`` of order
``n``, ``E`` possibly singular) this package decides the classical notions of Yip and
Sincovec (1981), Cobb (1984) and Dai (1989):

R-controllable (:func:`is_r_controllable`)
    the pencil ``[sE - A, B]`` has no finite eigenvalue (its finite eigenvalues are the
    uncontrollable modes);
impulse controllable (:func:`is_impulse_controllable`)
    ``rank [[E, 0, 0], [A, E, B]] = n + rank E``, decided as ``rank [A22, B2] = n - rank E``
    in the SVD coordinates of ``E``;
controllable at infinity (a field of :func:`controllability_report`)
    ``rank [E, B] = n``;
C-controllable (:func:`is_c_controllable`)
    R-controllable and ``rank [E, B] = n``;
stabilizable (:func:`is_stabilizable`)
    impulse controllable and every uncontrollable finite mode stable;
R-, impulse, C-observable, detectable (``is_*_observable``, :func:`is_detectable`)
    the duals, on ``(A^T, E^T, C^T)``;

and computes the zeros (:func:`system_zeros`), the infinite pole structure and properness
of the transfer matrix (:func:`infinite_pole_structure`, :func:`is_proper`) and combined
reports (:func:`controllability_report`, :func:`observability_report`,
:func:`structure_report`).

Terminology at infinity differs between authors: "controllable at infinity" is used here
(as in Yip and Sincovec's C-controllability and in Varga's "infinite controllability") for
``rank [E, B] = n``; Verghese, Lévy and Kailath (1981) call *controllability at infinity*
what Cobb and Dai call *impulse controllability*.

Layout
------
The functions are thin system-level wrappers, in :mod:`descriptor.analysis.structure`
(structure, index, impulse-freeness, properness, infinite poles),
:mod:`descriptor.analysis.controllability` (the ``is_*`` notions),
:mod:`descriptor.analysis.zeros` and :mod:`descriptor.analysis.reports`; the matrix
computations they share with :mod:`descriptor.convert` and :mod:`descriptor.design` are the
kernels of the pencil layer: :mod:`descriptor.pencil.controllability` (the staircase and the
uncontrollable finite modes), :mod:`descriptor.pencil.infinity` (rank tests at infinity, the
polynomial part of ``G``) and :mod:`descriptor.pencil.zeros` (the system pencil).

Tolerances
----------
Every rank decision follows :mod:`descriptor.tolerance`: one threshold per problem,
``tol = max(atol, rtol * max_k ||M_k||_1)`` over the data ``M_k`` the decided quantity
depends on, reused by every sub-step:

* structure, index, impulse-freeness: ``A, E``;
* controllability notions, uncontrollable modes, input-decoupling zeros: ``A, E, B``;
* observability notions, unobservable modes, output-decoupling zeros: ``A, E, C``;
* invariant zeros, infinite zeros: ``A, E, B, C, D``;
* properness and the infinite poles of ``G`` (the one decision that :func:`is_proper`,
  :func:`infinite_pole_structure`, :func:`descriptor.to_ss` and :func:`descriptor.to_tf`
  share): ``A, E`` and ``B, C`` scaled by powers of two to the norm of ``(A, E)``, so the
  verdict depends neither on the units of the inputs and outputs nor on ``D``, which does
  not enter the polynomial part.

So a quantity never depends on data it does not involve (scaling ``C`` does not change a
controllability verdict), and every function that reports the same quantity reports the
same value.  With an explicit ``atol`` (``rtol`` then defaults to 0) all problems use the
same absolute threshold.  Each problem first checks that ``sE - A`` is regular at its
threshold and raises :class:`~descriptor.exceptions.SingularPencilError` (with the normal
rank) otherwise.

For discrete-time systems (``dt`` True or positive) the same rank tests apply; the modes at
infinity are then the non-causal ones, and stability means ``|z| < 1``.  A system with an
unspecified timebase (``dt=None``) is treated as continuous, as python-control does.

References
----------
E. L. Yip and R. F. Sincovec, "Solvability, controllability, and observability of
continuous descriptor systems", IEEE Trans. Automat. Control 26 (1981) 702-707.
G. C. Verghese, B. C. Lévy and T. Kailath, "A generalized state-space for singular
systems", IEEE Trans. Automat. Control 26 (1981) 811-831.
D. Cobb, "Controllability, observability, and duality in singular systems", IEEE Trans.
Automat. Control 29 (1984) 1076-1082.
L. Dai, *Singular Control Systems*, Lecture Notes in Control and Information Sciences 118,
Springer 1989.
J. Y. Ishihara and M. H. Terra, "Impulse controllability and observability of rectangular
descriptor systems", IEEE Trans. Automat. Control 46 (2001) 991-994.
"""

from .controllability import (
    is_c_controllable,
    is_c_observable,
    is_detectable,
    is_impulse_controllable,
    is_impulse_observable,
    is_r_controllable,
    is_r_observable,
    is_stabilizable,
)
from .reports import (
    ControllabilityReport,
    ObservabilityReport,
    StructureReport,
    controllability_report,
    observability_report,
    structure_report,
)
from .structure import (
    InfinitePoleStructure,
    index,
    infinite_pole_structure,
    is_impulse_free,
    is_proper,
    structure,
)
from .zeros import SystemZeros, system_zeros

__all__ = [
    "structure",
    "index",
    "is_impulse_free",
    "is_proper",
    "InfinitePoleStructure",
    "infinite_pole_structure",
    "is_r_controllable",
    "is_impulse_controllable",
    "is_c_controllable",
    "is_stabilizable",
    "is_r_observable",
    "is_impulse_observable",
    "is_c_observable",
    "is_detectable",
    "ControllabilityReport",
    "controllability_report",
    "ObservabilityReport",
    "observability_report",
    "SystemZeros",
    "system_zeros",
    "StructureReport",
    "structure_report",
]
