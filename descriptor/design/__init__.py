"""Pole placement by proportional and proportional-plus-derivative state feedback.

For the descriptor system ``E x' = A x + B u``, ``y = C x + D u`` and the feedback

.. math::

    u = -K_p x - K_d \\dot x + v, \\qquad (E + B K_d)\\,\\dot x = (A - B K_p)\\,x + B v

(python-control's sign; MatrixPencils.jl and DSTOOLS write ``A + BF - lambda (E + BG)``,
so ``Kp = -F`` and ``Kd = -G``):

* :func:`place` (``Kd = 0``) assigns the ``rank E`` finite poles of an R-controllable,
  impulse controllable system and makes the closed loop impulse-free (index <= 1) at the
  same time; the other ``n - rank E`` modes stay infinite and non-dynamic.
* :func:`place_pd` assigns all ``n`` poles (finite, ``E + B Kd`` nonsingular) of a
  C-controllable system; when ``rank [E, B] = q < n`` it gives the most a PD feedback can:
  an impulse-free closed loop with ``q`` assigned poles, when ``rank [E, B, A S_EB] = n``.

Both return a frozen design object with the gains, the verified closed loop and its
diagnostics.  In discrete time (``E x[k+1] = A x[k] + B u[k]``) the algebra is the same:
poles are the finite generalized eigenvalues, and the "derivative" term of
:func:`place_pd` is the forward shift, ``u[k] = -Kp x[k] - Kd x[k+1] + v[k]`` (an implicit
law that the descriptor closed loop realizes).

Modules
-------
``placement``
    :func:`place`.
``pd``
    :func:`place_pd` and :func:`pd_design_from_gains`.
``results``
    The design objects :class:`PlacementDesign` and :class:`PDDesign`.
``_problem`` (private)
    The design problem shared by the three functions: option checks, feasibility (the
    computations of :func:`descriptor.controllability_report`) and the verification of the
    closed loop that builds the design object.

The gain computations on the controllable part and their building blocks (robust
eigenvectors, Schur method, completions, diagnostics) are in :mod:`descriptor._placement`.
"""

from .pd import pd_design_from_gains, place_pd
from .placement import place
from .results import PDDesign, PlacementDesign

__all__ = ["PlacementDesign", "PDDesign", "place", "place_pd", "pd_design_from_gains"]
