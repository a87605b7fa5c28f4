"""Time responses of descriptor systems, impulsive behaviour included.

The functions :func:`forced_response`, :func:`step_response`, :func:`impulse_response` and
:func:`initial_response` follow the signatures and conventions of python-control 0.10
(time vectors, ``input``/``output`` selection, ``squeeze``, ``transpose``, ``return_x``,
the ``outputs x traces x time`` layout of MIMO step responses) and return a
:class:`DescriptorTimeResponseData`, a ``control.TimeResponseData`` with one more
attribute, :attr:`~DescriptorTimeResponseData.impulses`.  They accept
:class:`~descriptor.DescriptorStateSpace` systems of any index, and also
``control.StateSpace`` and (proper or improper) ``control.TransferFunction`` systems.

The response of a descriptor system
-----------------------------------
With the Weierstrass form ``P E Q = diag(I, N)``, ``P A Q = diag(J, I)`` (``N``
nilpotent of index ``nu``), ``x = Q [z1; z2]`` and ``P B = [B1; B2]``, the system
``E x' = A x + B u`` splits into the *slow* subsystem ``z1' = J z1 + B1 u`` (an ODE) and the
*fast* one ``N z2' = z2 + B2 u``, whose solution is

.. math::

    z_2(t) = -\\sum_{k=0}^{\\nu-1} N^k B_2\\, u^{(k)}(t).

The response is a distribution (Cobb 1984; Verghese, Levy and Kailath 1981): where the
smooth part of ``z2`` jumps by ``dz`` at a time ``tau``, the fast equation forces the
impulsive part ``sum_{i>=0} N^(i+1) dz delta^(i)(t - tau)`` (``delta^(i)`` the ``i``-th
derivative of the Dirac impulse; it ends at ``i = nu - 2``).  This happens at ``t = T[0]``
when the initial state ``x(T[0]-) = X0`` is not *consistent* with the input, and wherever an
input derivative that the fast part needs jumps.  ``z1`` is continuous, so the state right
after a jump is ``x(tau+) = Q1 z1(tau) + Q2 z2(tau+)``.

The input is switched on at ``T[0]`` (``u = 0`` before): the past is summarized by ``X0``, and
a step of height 1 applied to ``G(s) = s`` gives ``y = delta``.  A consistent ``X0`` (see
:func:`consistent_initial_state`) gives no jump at ``T[0]``.

What is computed
----------------
* The **smooth part** (``.outputs``, ``.states``): the slow subsystem is integrated *exactly*
  for the interpolated input by the matrix exponential of an augmented matrix (one per
  distinct time step, as python-control does for uniform grids), the fast part is evaluated
  from the derivatives of the interpolated input.  Values at ``T[0]`` are right limits, at
  ``T[-1]`` left limits; at the interior samples, where a derivative of the interpolant of
  order above its smoothness jumps (``u'`` for foh), the terms with that derivative take
  the **symmetric value**, the mean of the left and right limits (both are in the
  :class:`Impulse` record when the jump carries Dirac impulses).  For foh and equal steps
  that is the central difference ``(U[k+1] - U[k-1]) / (2 h)``: a sampled smooth input is
  differentiated to second order (zoh keeps the right limits, its natural value).
* The **impulses** (``.impulses``): a tuple of :class:`Impulse` records with the time, the
  coefficients of ``delta, delta', ...`` for the states and the outputs, and the states just
  before and after the jump.

Input interpolation (continuous time)
-------------------------------------
``interpolation="foh"`` (default, python-control's model): the input is the piecewise-linear
interpolant of the samples, extended linearly beyond ``T[-1]``.  Its first derivative is
piecewise constant and its second derivative is a sum of Dirac impulses at the interior
samples, so a system of index ``>= 3`` whose fast part needs ``u''`` has impulses at every
interior sample where the slope changes; index 2 has a jump of the smooth part there
(``-N B2 u'`` is piecewise constant) but no impulse.

``interpolation="zoh"``: the input is piecewise constant, ``u(t) = U[k]`` on
``[T[k], T[k+1])`` and ``u(T[-1]) = U[-1]``; index ``>= 2`` gives impulses at every sample
where the input changes (``T[-1]`` included).

``interpolation="hermite"`` with ``input_derivatives`` (the derivatives ``u', ..., u^(r)``
at the samples): the input is the piecewise Hermite interpolant of degree ``2r + 1``, which
is ``r`` times continuously differentiable and exact for polynomials of degree ``2r + 1``.
Its derivative of order ``r + 1`` jumps at the samples, so interior impulses arise only when
``r <= nu - 3``; with ``r >= nu - 1`` the fast part is exact at the samples (it uses the
given derivatives).  This is the right model for a smooth input of a high-index system
(foh is the case ``r = 0``).

``interpolation="hermite", input_derivatives="estimate"``: the same, with the derivatives
of orders ``1 .. max(index - 1, 1)`` estimated from the samples by repeated second-order
finite differences (``numpy.gradient``).  For a *sampled smooth input* of an improper
system, foh (the default) and ``"estimate"`` both give the first derivative to second
order at the interior samples: for ``G = s`` and ``u = sin t`` at ``h = 5 ms`` the error is
``h^2 |u'''| / 6 = 4e-6`` (with right limits it was the forward difference, error
``h |u''| / 2 = 2.5e-3``).  foh is one-sided at ``T[-1]`` (first order there) and, for index
``>= 3``, has Dirac impulses at every sample where the slope changes and no smooth part of
``u''``; ``"estimate"`` is second order at the ends too and has no interior impulse: use it
for a sampled smooth input of a system of index ``>= 3``.  foh stays the default because it
is python-control's model of the samples and an exact statement about the
piecewise-linear input.

These choices are exact statements about the interpolated input, never approximations of
the distributional derivatives.  With ``strict=True`` the functions raise instead of
carrying impulses: :class:`~descriptor.exceptions.InconsistentInitialStateError` for a
jump at ``T[0]`` and :class:`~descriptor.exceptions.InputDerivativeError` (naming the
derivative order that would be a Dirac) for impulses at later samples.

Discrete time
-------------
``E x[k+1] = A x[k] + B u[k]`` gives ``z1[k+1] = J z1[k] + B1 u[k]`` and
``z2[k] = -sum_j N^j B2 u[k+j]``: for index ``>= 2`` the response is **non-causal** (it
depends on future inputs).  Samples beyond the horizon are taken equal to the last one
(``future_input="hold"``, default) or zero (``"zero"``); the last ``nu - 1`` samples of the
response depend on that assumption.  Index ``<= 1`` is causal.  There are no Dirac impulses
in discrete time; an initial state that violates the algebraic equations is replaced by
the consistent state with the same slow part (``z1[0] = L X0``), recorded as an
:class:`Impulse` without coefficients (or refused with ``strict=True``).

Modules
-------
``responses``
    :func:`forced_response`, :func:`step_response`, :func:`impulse_response`,
    :func:`initial_response`.
``consistent``
    :func:`consistent_initial_state`.
``info``
    :func:`step_info` (step-response characteristics).
``results``
    :class:`DescriptorTimeResponseData`, :class:`Impulse`, :class:`ConsistentInitialState`.
``_arguments``, ``_engine`` (private)
    Argument checks in python-control's conventions; the cached decoupling of a system,
    the simulation of traces, default time vectors, lists of systems.
``_decoupling``, ``_simulation`` (private)
    The numerical kernels on raw arrays: the slow/fast decoupling and the simulation of
    the smooth part, the jumps and the Dirac impulses.

References
----------
D. Cobb, "Controllability, observability, and duality in singular systems", IEEE Trans.
Automat. Control 29 (1984) 1076-1082 (distributional solutions, consistent states).
G. C. Verghese, B. C. Levy and T. Kailath, "A generalized state-space for singular systems",
IEEE Trans. Automat. Control 26 (1981) 811-831.
L. Dai, *Singular Control Systems*, LNCIS 118, Springer (1989), ch. 1-2 and 8.
C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
Automat. Control 23 (1978) 395-404 (the augmented matrix exponential).
"""

from .consistent import consistent_initial_state
from .info import step_info
from .responses import forced_response, impulse_response, initial_response, step_response
from .results import ConsistentInitialState, DescriptorTimeResponseData, Impulse

__all__ = [
    "Impulse",
    "ConsistentInitialState",
    "DescriptorTimeResponseData",
    "forced_response",
    "step_response",
    "impulse_response",
    "initial_response",
    "step_info",
    "consistent_initial_state",
]
