"""Private engine of :mod:`descriptor.design` (pole placement).

Modules
-------
``_poles``
    Validation of requested pole sets (self-conjugacy, multiplicities, matching).
``_knv``
    Admissible eigenvector subspaces of the pencil and the Kautsky-Nichols-Van Dooren
    robust eigenvector selection.
``_completion``
    The free blocks of the left eigenvector matrix (derivative gain, algebraic gain), the
    one-parameter robustness/gain search and its componentwise robustness measures.
``_schur``
    Varga's generalized Schur method (any multiplicity).
``_diagnostics``
    Verification of a closed loop by the pencil layer's rank decisions, eigenvalue
    condition numbers and backward errors.
``_cores``
    The proportional and the proportional-plus-derivative gain computations on the
    controllable part, assembled from the modules above.

Each module lists in ``__all__`` the names the others and :mod:`descriptor.design` use.

Feasibility (the uncontrollable finite modes and the controllable part, ranks at
infinity, impulse controllability, the PD index-one condition) is decided by the shared
kernels of the pencil layer (:mod:`descriptor.pencil.controllability`,
:mod:`descriptor.pencil.infinity`), the computations behind
:func:`descriptor.controllability_report`.

Nothing here is public API; :mod:`descriptor.design` (``placement.py``, ``pd.py``)
documents the algorithms.
"""

__all__: list[str] = []
