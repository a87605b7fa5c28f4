"""The compliant one-sided contact in the batched engine: its plant and its step rule.

:func:`sliding.batch.simulate_batch` with ``contact_stiffness`` (and ``contact_damping``)
replaces the rigid constraint of every sample by the contact of :mod:`sliding.contact`,
each sample with its own ``k`` and ``d`` (in the units of :class:`sliding.contact.Compliant`:
``lambda`` per unit of ``psi``):

.. math::

    D(q)\\,\\ddot q + B(q,\\dot q)\\,\\dot q + G(q) = u + \\tau_f + J(q)^T \\lambda, \\qquad
    \\lambda = \\max(0,\\; -k \\psi - d\\, J \\dot q) \\ \\text{where}\\ \\psi < 0,
    \\ 0 \\ \\text{elsewhere},

the same formula, :func:`sliding.contact.compliant_multiplier`, as the per-sample
``simulate(..., contact=Compliant(...))``.  There is no multiplier to solve for and no
projection (the tip may leave the surface): per sample one elimination of the inertia
matrix ``D`` (:class:`CompliantBatchPlant`).

Contact modes
-------------
The per-sample integrator holds the mode (pushing or not) within a step and locates its
switches as events; a fixed-step method over many samples cannot stop at every sample's
events, so here the law ``max(0, .)`` is evaluated at every Runge-Kutta stage (the force
is continuous in the state at a loss of contact, ``k delta + d delta' -> 0``, and jumps by
``d delta'`` only at an impact with speed ``delta'``): a step across a switch loses the
order of the method in that step, the others keep it.  The modes are read at every step
point from the sign of :func:`sliding.contact.compliant_guard`, with the per-sample
integrator's hysteresis (a pushing contact is lost when the guard becomes negative, a free
one is established when it becomes positive), and counted per sample: ``contact_switches``
(every change, as ``info["contact_switches"]`` of the per-sample run) and
``contact_losses`` (pushing to free).  Two switches within one step are not seen.

Step rule
---------
The contact adds a fast mode per constraint: ``m_i s^2 + d_i s + k_i = 0`` with the
effective mass ``m_i = 1 / (J D^{-1} J^T)_{ii}`` along the normal (as in
:meth:`sliding.contact.Compliant.critically_damped`), whose largest root has the modulus
``rho_i = sqrt(k_i / m_i)`` when underdamped and ``d_i / (2 m_i) + sqrt(d_i^2 / (4 m_i^2)
- k_i / m_i)`` when overdamped (:func:`contact_rate`).  The classical fourth-order
Runge-Kutta method is stable for ``h s`` inside a region of the left half-plane whose
boundary is at least 2.62 from the origin in every direction (2.83 on the imaginary axis,
2.79 on the negative real axis, 2.62 near the direction of damping ratio 0.5); its local
relative error on the mode is about ``(h rho)^5 / 120``.  The engine takes

.. math::

    \\text{substeps}_s = \\max\\Bigl(\\text{substeps}_0,\\;
        \\Bigl\\lceil \\frac{T_s \\max_i \\rho_{s,i}}{\\theta} \\Bigr\\rceil\\Bigr),
    \\qquad \\theta = 0.5 \\ (\\text{:data:`CONTACT_STEP_RATIO`}),

for each sample ``s`` from its own modes, ``rho`` evaluated at its initial configuration
with its own parameters (:func:`contact_substeps`): every sample takes its own number of
steps of ``Ts / substeps_s`` in each period (the batch runs the largest number and a
sample holds its state through the steps it does not take), so a sample's result never
depends on the other samples of the batch; the cost of a period is that of the batch's
largest number.  ``h rho <= 0.5``, five times
inside the stability boundary (room for the configuration's change of ``m_i`` along the
motion) and about 3e-4 relative error per step on the fast mode, whose amplitude (the
penetration ``lambda / k``) is itself small.  Tests (tests/sliding/test_batch_contact.py)
check the result against the adaptive per-sample runs (``LSODA``, ``rtol`` 1e-10) and the
rigid limit.

References
----------
E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed., Springer,
1996, Sec. IV.2 (stability regions of explicit Runge-Kutta methods).  G. Gilardi,
I. Sharf, "Literature survey of contact dynamics modelling", Mech. Mach. Theory 37 (2002)
1213-1239 (the spring-damper contact).
"""

import math

import numpy as np

from .batch import _Elimination, _mv, _tmv, _vector_param
from .contact import compliant_guard, compliant_multiplier
from .exceptions import ArgumentError

__all__ = [
    "CONTACT_STEP_RATIO",
    "contact_rate",
    "contact_substeps",
    "contact_setup",
    "CompliantBatchPlant",
]

#: ``theta``: the largest ``h rho`` the step rule allows (module notes).
CONTACT_STEP_RATIO = 0.5


def contact_rate(stiffness, damping, inverse_mass):
    """Modulus of the fastest root of ``m s^2 + d s + k = 0``, ``m = 1 / inverse_mass``.

    Parameters
    ----------
    stiffness, damping, inverse_mass : array_like
        ``k > 0``, ``d >= 0`` and ``1 / m = (J D^-1 J^T)_ii`` (broadcast together).

    Returns
    -------
    ndarray
        ``sqrt(k / m)`` (underdamped) or ``d / (2 m) + sqrt(d^2 / (4 m^2) - k / m)``
        (overdamped), 1/s.

    Raises
    ------
    ValueError
        Arguments whose shapes do not broadcast (numpy's error; no other validation).

    References
    ----------
    The roots of the damped oscillator ``m s^2 + d s + k``; Gilardi and Sharf, Mech. Mach.
    Theory 37 (2002) 1213-1239 (the contact's damping ratio).

    Examples
    --------
    >>> from sliding.batch_contact import contact_rate
    >>> float(contact_rate(100.0, 0.0, 1.0)), float(contact_rate(100.0, 20.0, 1.0))
    (10.0, 10.0)
    >>> round(float(contact_rate(100.0, 101.0, 1.0)), 9)    # roots -1 and -100
    100.0
    """
    k = np.asarray(stiffness, dtype=float)
    a = 0.5 * np.asarray(damping, dtype=float) * np.asarray(inverse_mass, dtype=float)
    b = k * np.asarray(inverse_mass, dtype=float)
    disc = a * a - b
    return np.where(disc > 0.0, a + np.sqrt(np.maximum(disc, 0.0)), np.sqrt(b))


def contact_substeps(sample_time, rates, ratio=CONTACT_STEP_RATIO):
    """Runge-Kutta steps per sample period for the contact rates ``rates``: the smallest
    ``N`` with ``(sample_time / N) max(rates) <= ratio`` (module notes).

    Parameters
    ----------
    sample_time : float
        Controller period ``Ts`` (s).
    rates : array_like
        Moduli of the contact modes (1/s, :func:`contact_rate`).
    ratio : float, optional
        ``theta``, the largest ``h rho`` (default :data:`CONTACT_STEP_RATIO`).

    Returns
    -------
    int
        ``max(1, ceil(Ts max(rates) / theta))`` (1 if no rate is finite).

    Raises
    ------
    ValueError
        Empty ``rates`` (numpy's error of ``max``).

    References
    ----------
    E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, Springer, 1996,
    Sec. IV.2 (the stability region of the classical Runge-Kutta method).

    Examples
    --------
    >>> from sliding.batch_contact import contact_substeps
    >>> contact_substeps(1e-3, [400.0, 4000.0])
    8
    """
    worst = float(np.max(rates))
    if not math.isfinite(worst):
        return 1
    return max(1, math.ceil(sample_time * worst / ratio - 1e-12))


def contact_setup(stiffness, damping, kernel, alpha, constants, q0, dq0, sample_time, m, S):
    """The contact of a batch: its coefficients, the rates of its modes and each sample's
    steps (what :func:`sliding.batch.simulate_batch` does with ``contact_stiffness``).

    Parameters
    ----------
    stiffness, damping : scalar, (m,) or (S, m)
        ``k > 0`` and ``d >= 0`` (``None``: 0) per constraint, shared or per sample.
    kernel, alpha, constants
        As :class:`CompliantBatchPlant`.
    q0 : ndarray, (n, S)
        The initial configurations.
    dq0 : ndarray, (n,)
        The initial velocity.
    sample_time : float
    m, S : int
        Constraints and samples.

    Returns
    -------
    (k, d) : tuple of ndarray, (m, S) or (m, 1)
    rates : ndarray, (m, S)
        :func:`contact_rate` at the initial state, with each sample's parameters.
    steps : ndarray of int, (S,)
        :func:`contact_substeps` of each sample's own rates.

    Raises
    ------
    ArgumentError
        A nonpositive stiffness or a negative damping.
    DimensionError, NonFiniteError
        Coefficients of the wrong shape or not finite.

    References
    ----------
    Hairer and Wanner, *Solving Ordinary Differential Equations II*, Springer, 1996,
    Sec. IV.2 (the step rule, module notes).

    Examples
    --------
    >>> import numpy as np
    >>> from sliding import paper
    >>> from sliding.batch import _kernels
    >>> from sliding.batch_contact import contact_setup
    >>> robot = paper.robot()
    >>> q0 = np.repeat(np.array(paper.Q0)[:, None], 2, axis=1)
    >>> alpha = np.array(paper.ALPHA_TRUE)[:, None]
    >>> _, rates, steps = contact_setup([[1e4], [1e6]], None, _kernels(robot)["free"],
    ...                                 alpha, robot._cl, q0, np.zeros(2), 1e-3, 1, 2)
    >>> steps.tolist()
    [1, 8]
    """
    n = q0.shape[0]
    k = _vector_param(stiffness, m, S, "contact_stiffness")
    d = _vector_param(0.0 if damping is None else damping, m, S, "contact_damping")
    if np.any(k <= 0) or np.any(d < 0):
        raise ArgumentError("contact_stiffness must be positive and contact_damping >= 0")
    probe = CompliantBatchPlant(kernel, alpha, constants, k, d, None, n, m, S)
    st = probe.factor(q0, np.repeat(np.asarray(dq0, dtype=float)[:, None], S, axis=1))
    rates = contact_rate(k, d, probe.inverse_masses(st))
    steps = np.array([contact_substeps(sample_time, rates[:, s]) for s in range(S)], dtype=int)
    return (k, d), rates, steps


class _State:
    """The plant's terms at one state (all samples): ``D`` factored, ``h``, ``psi``,
    ``psi'``, ``J`` and the contact force."""

    __slots__ = ("E", "h", "psi", "dpsi", "J", "lam")


class CompliantBatchPlant:
    """The plants of a batch with the compliant contact (the engine's interface).

    Parameters
    ----------
    kernel : callable
        ``kernel(S, q, dq, alpha, c)`` -> ``(n n + n + m + m n, S)``: the entries of
        ``D``, ``h = B q' + G``, ``psi`` and ``J`` (the engine's ``"free"`` kernel).
    alpha, constants
        The plants' parameters and constants (as the engine holds them).
    stiffness, damping : ndarray, (m, S) or (m, 1)
        ``k`` and ``d`` per constraint and sample.
    joint_force : callable
        ``joint_force(u, dq)`` -> ``u + tau_f`` (the engine's friction).
    n, m, S : int

    Raises
    ------
    ValueError
        Arrays of shapes that do not broadcast (numpy's, when called).

    Notes
    -----
    Methods as the rigid plant of :mod:`sliding.batch`: :meth:`factor` evaluates the
    terms at a state, :meth:`solve` gives ``(q'', lambda)`` for a torque, :meth:`track`
    reads the contact modes at a step point and counts their switches.  Built by
    :func:`sliding.batch.simulate_batch` (``contact_stiffness``), not by hand.

    References
    ----------
    K. H. Hunt, F. R. E. Crossley, J. Appl. Mech. 42 (1975) 440-445 (the spring-damper
    contact); Hairer, Norsett and Wanner, *Solving Ordinary Differential Equations I*,
    Springer, 1993, Sec. II.1.

    Examples
    --------
    >>> from sliding import paper
    >>> from sliding.batch import simulate_batch
    >>> from sliding.batch_control import batch_controller
    >>> robot = paper.robot()
    >>> ctrl = paper.controller(robot)
    >>> ctrl.reference = paper.reference(robot)
    >>> res = simulate_batch(robot, batch_controller([ctrl]), t_final=0.01, q0=paper.Q0,
    ...                      contact_stiffness=1e4, contact_damping=30.0)
    >>> res.info["contact"], res.info["substeps"] >= 1
    ('compliant', True)
    """

    def __init__(self, kernel, alpha, constants, stiffness, damping, joint_force, n, m, S):
        self.kernel, self.alpha, self.c = kernel, alpha, constants
        self.k, self.d = stiffness, damping
        self.joint_force = joint_force
        self.n, self.m, self.S = n, m, S
        self.n_solves = 0
        self.mode = None
        self.switches = np.zeros(S)
        self.losses = np.zeros(S)

    def factor(self, q, dq):
        """The terms at ``(q, q')`` (a state object for :meth:`solve`)."""
        n, m, S = self.n, self.m, self.S
        out = self.kernel(S, q, dq, self.alpha, self.c)
        st = _State()
        st.E = _Elimination([[out[i * n + j] for j in range(n)] for i in range(n)])
        nn = n * n
        st.h = out[nn : nn + n]
        st.psi = out[nn + n : nn + n + m]
        st.J = out[nn + n + m :].reshape(m, n, S)
        st.dpsi = _mv(st.J, dq)
        st.lam = compliant_multiplier(st.psi, st.dpsi, self.k, self.d)
        return st

    def inverse_masses(self, st):
        """``(J D^-1 J^T)_ii`` per constraint and sample, ``(m, S)``."""
        out = []
        for i in range(self.m):
            x = st.E.solve(list(st.J[i]))
            out.append(sum(st.J[i][j] * x[j] for j in range(self.n)))
        return np.array(out)

    def solve(self, st, u, dq):
        """``(q'', lambda)`` with the torque ``u`` acting: ``D q'' = u + tau_f - h + J^T
        lambda``."""
        self.n_solves += 1
        f = self.joint_force(u, dq) - st.h + _tmv(st.J, st.lam)
        return np.array(st.E.solve(list(f))), st.lam

    def rhs(self, q, dq, u):
        """``(q'', lambda)`` at ``(q, q')``."""
        return self.solve(self.factor(q, dq), u, dq)

    def track(self, st):
        """Read the modes at a step point; count the switches and losses since the last."""
        g = compliant_guard(st.psi, st.dpsi, self.k, self.d)
        if self.mode is None:
            self.mode = g > 0.0
            return
        new = np.where(self.mode, g >= 0.0, g > 0.0)
        changed = new != self.mode
        if changed.any():
            self.switches += np.sum(changed, axis=0)
            self.losses += np.sum(self.mode & changed, axis=0)
            self.mode = new
