"""Physical plants for the sweep: link masses, lengths, centres of mass and a payload.

The paper's model (:func:`sliding.models.two_link_on_circle`) is written in the grouped
parameters ``alpha, beta, eta`` with ``e1 = g / l1``.  A two-link arm with link masses
``m1, m2``, centres of mass at ``lc1, lc2`` from the joints, a rotational inertia
``I2 = m2 k2^2`` of link 2 about its centre of mass and a point payload ``m_p`` at the tip
has the Lagrangian of the model with

.. math::

    \\alpha = m_1 l_{c1} l_1 + (m_2 + m_p) l_1^2, \\qquad
    \\beta = m_2 (l_{c2}^2 + k_2^2) + m_p l_2^2, \\qquad
    \\eta = (m_2 l_{c2} + m_p l_2)\\, l_1,

provided link 1's inertia about the shoulder is ``m1 lc1 l1`` (its inertia about its own
centre of mass ``I1 = m1 lc1 (l1 - lc1)``: the mass of a link whose mass sits at its two
joints, motor at the elbow, or any distribution with that second moment).  That is the
one condition under which the gravity term of the model, ``alpha e1 sin q1`` with
``e1 = g / l1``, equals the physical ``g (m1 lc1 + (m2 + m_p) l1) sin q1``; a general
``I1`` would need a fourth parameter the paper's model does not have.  The paper's
physical set is ``lc1 = l1``, ``lc2 = l2``, ``k2 = 0``, ``m_p = 0``.

Every such plant is a rigid two-link arm: ``alpha beta >= eta^2`` holds by construction
(Cauchy-Schwarz: ``eta^2 = l1^2 (m2 lc2 + m_p l2)^2 <= l1^2 (m2 + m_p)(m2 lc2^2 + m_p
l2^2) <= alpha beta``), so the inertia matrix is positive definite at every
configuration.  The tests check this and compare the derived ``D(q)`` and ``G(q)`` with
an independent sympy Lagrangian of the rigid bodies.

The environment: the contact stiffness is Cartesian (N/m, drawn log-uniformly: it spans
decades) and acts in the sweep through the compliant one-sided contact of
:mod:`sliding.contact` (:func:`environment_contact`: ``k = k_x / |grad_p phi|^2`` in the
units of ``psi``, damping ratio :data:`CONTACT_DAMPING_RATIO` on each sample's own arm);
``inf`` is the paper's rigid contact.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import ArgumentError
from ..models import PAPER_PHYSICAL

__all__ = [
    "PHYSICAL_COLUMNS",
    "IMPLEMENTATION_COLUMNS",
    "CONTACT_DAMPING_RATIO",
    "PhysicalRanges",
    "DEFAULT_RANGES",
    "PhysicalSample",
    "grouped_parameters",
    "nominal_parameters",
    "draw_physical",
    "bound_ratio",
    "environment_contact",
]

#: The physical columns of the sweep table (SI units: m, kg, N m s/rad, N m, N/m, s).
PHYSICAL_COLUMNS = ("l1", "l2", "m1", "m2", "lc1", "lc2", "k2", "payload")
#: Implementation and environment columns: sampled and recorded; all act on the sweep's
#: sampled runs (both engines): ``contact_stiffness`` (N/m) through the compliant contact
#: of :func:`environment_contact` (the continuous exact PD, whose law solves the rigid
#: plant's algebraic loop, keeps the rigid contact).
IMPLEMENTATION_COLUMNS = (
    "viscous_friction",
    "coulomb_friction",
    "contact_stiffness",
    "sample_time",
    "epsilon",
    "sensor_tau",
)


@dataclass(frozen=True)
class PhysicalRanges:
    """Uniform ranges ``(low, high)`` of the physical quantities of the sweep.

    Attributes
    ----------
    l1, l2 : tuple of float
        Link lengths (m).
    m1, m2 : tuple of float
        Link masses (kg).
    lc1_ratio, lc2_ratio : tuple of float
        Centre-of-mass offsets as fractions of the link lengths (``lc_i = ratio l_i``).
    k2_ratio : tuple of float
        Radius of gyration of link 2 about its centre of mass, as a fraction of ``l2``.
    payload : tuple of float
        Point mass at the tip (kg).
    viscous_friction, coulomb_friction : tuple of float
        Joint friction (N m s/rad, N m).
    contact_stiffness : tuple of float
        Cartesian environment stiffness (N/m), drawn log-uniformly (the others are drawn
        uniformly); ``inf`` is the rigid contact of the paper.  Default ``(1e4, 1e6)``: a
        soft (rubber, foam) to a stiff environment seen through a light arm and its force
        sensor (contact frequencies of about 130 to 1300 rad/s on the paper's arm).  The
        range stops at 1e6 N/m for the sweep's cost, not the engine's: the batched
        fixed step needs about ``Ts sqrt(k / m) / 0.5`` steps per period
        (:mod:`sliding.batch_contact`), up to 4 here and 10-16 at 1e7 N/m.
    sample_time : tuple of float
        Controller period (s), drawn from the octaves ``low 2^k <= high`` (``k = 0, 1,
        ...``, equally likely): a few periods, so the batched engine runs a few groups.
        Default ``(5e-4, 2e-3)``: 2 kHz, the paper's 1 kHz and 500 Hz.
    epsilon : tuple of float
        Boundary layer of the SMC, drawn log-uniformly.  Default ``(0.025, 0.1)``: half
        to twice the paper's 0.05.
    sensor_tau : tuple of float
        Time constant of the first-order force sensor (s), uniform.  Default ``(1e-4,
        2e-3)``: a force sensor's filter of about 1.6 kHz down to 80 Hz.  The floor is
        for the per-sample reference path (:func:`sliding.plant.simulate` steps the lag
        with ``h <= tau / 4``: ``4 Ts / tau`` steps a period); the batched engine
        integrates the lag exactly at any ``tau``.  Equal ends hold any of them at one
        value (the paper's reproduction: 1 kHz, 0.05 and no lag, ``(0, 0)``).
    """

    l1: tuple = (0.8, 1.2)
    l2: tuple = (0.64, 0.96)
    m1: tuple = (0.15, 0.6)
    m2: tuple = (0.25, 1.0)
    lc1_ratio: tuple = (0.5, 1.0)
    lc2_ratio: tuple = (0.5, 1.0)
    k2_ratio: tuple = (0.0, 0.3)
    payload: tuple = (0.0, 0.3)
    viscous_friction: tuple = (0.0, 0.05)
    coulomb_friction: tuple = (0.0, 0.05)
    contact_stiffness: tuple = (1e4, 1e6)
    sample_time: tuple = (5e-4, 2e-3)
    epsilon: tuple = (0.025, 0.1)
    sensor_tau: tuple = (1e-4, 2e-3)

    def __post_init__(self):
        for name in self.__dataclass_fields__:
            lo, hi = getattr(self, name)
            if not (lo <= hi) or lo < 0 or math.isnan(lo) or math.isnan(hi):
                raise ArgumentError(f"range {name} must be 0 <= low <= high, got {(lo, hi)}")
        for name in ("l1", "l2", "sample_time", "epsilon"):
            if getattr(self, name)[0] <= 0:
                raise ArgumentError(f"{name} must be positive, got {getattr(self, name)}")
        for name in ("lc1_ratio", "lc2_ratio"):
            lo, hi = getattr(self, name)
            if not (0 < lo and hi <= 1):
                raise ArgumentError(f"{name} must lie in (0, 1], got {getattr(self, name)}")


#: Damping ratio of the sweep's environments along the normal (as the comparison's
#: compliant run), at each sample's own effective mass.
CONTACT_DAMPING_RATIO = 0.5

#: The ranges of the study's sweep (about +-20 % lengths, half to double masses, 0.5 to
#: 2 ms periods, half to twice the paper's epsilon, up to 2 ms of force-sensor lag).
DEFAULT_RANGES = PhysicalRanges()


@dataclass(frozen=True)
class PhysicalSample:
    """One physical plant and its implementation settings.

    Attributes
    ----------
    values : dict of str to float
        :data:`PHYSICAL_COLUMNS` and :data:`IMPLEMENTATION_COLUMNS`.
    alpha : tuple of 3 floats
        ``(alpha, beta, eta)`` derived by :func:`grouped_parameters`.
    """

    values: dict
    alpha: tuple


def grouped_parameters(l1, l2, m1, m2, lc1, lc2, k2=0.0, payload=0.0):
    """``(alpha, beta, eta)`` of a two-link arm with centres of mass and a tip payload.

    Parameters
    ----------
    l1, l2 : float
        Link lengths (m, positive).
    m1, m2 : float
        Link masses (kg, nonnegative).
    lc1, lc2 : float
        Distances of the centres of mass from the shoulder and the elbow (m, in
        ``(0, l_i]``).
    k2 : float, optional
        Radius of gyration of link 2 about its centre of mass (m).
    payload : float, optional
        Point mass at the tip (kg).

    Returns
    -------
    tuple of 3 floats
        ``alpha = m1 lc1 l1 + (m2 + m_p) l1^2``, ``beta = m2 (lc2^2 + k2^2) + m_p l2^2``,
        ``eta = (m2 lc2 + m_p l2) l1`` (module notes; link 1 has the inertia
        ``m1 lc1 l1`` about the shoulder).

    Raises
    ------
    ArgumentError
        A nonpositive length, a negative mass, or a centre of mass outside its link.

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006,
    Sec. 7.4 (the two-link arm with distributed links).
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV (the grouped parameters).

    Examples
    --------
    The paper's point masses (``lc = l``, no payload):

    >>> from sliding.study.physical import grouped_parameters
    >>> [round(v, 12) for v in grouped_parameters(1.0, 0.8, 0.3, 0.5, 1.0, 0.8)]
    [0.8, 0.32, 0.4]
    """
    vals = [float(v) for v in (l1, l2, m1, m2, lc1, lc2, k2, payload)]
    if not all(math.isfinite(v) for v in vals):
        raise ArgumentError(f"physical parameters must be finite, got {vals}")
    l1, l2, m1, m2, lc1, lc2, k2, mp = vals
    if l1 <= 0 or l2 <= 0:
        raise ArgumentError(f"link lengths must be positive, got {l1}, {l2}")
    if min(m1, m2, mp, k2) < 0:
        raise ArgumentError("masses, payload and radius of gyration must be nonnegative")
    if not (0 < lc1 <= l1 and 0 < lc2 <= l2):
        raise ArgumentError(f"centres of mass must lie on their links, got {lc1}, {lc2}")
    alpha = m1 * lc1 * l1 + (m2 + mp) * l1**2
    beta = m2 * (lc2**2 + k2**2) + mp * l2**2
    eta = (m2 * lc2 + mp * l2) * l1
    return (alpha, beta, eta)


def nominal_parameters(l1, l2):
    """The nominal model on the measured kinematics: the paper's masses at the link ends.

    ``paper_parameters(l1, l2, 0.3, 0.5)`` = ``(0.8 l1^2, 0.5 l2^2, 0.5 l1 l2)``: what a
    designer who knows the lengths and the catalogue masses would use.

    Examples
    --------
    >>> from sliding.study.physical import nominal_parameters
    >>> [round(v, 12) for v in nominal_parameters(1.0, 0.8)]
    [0.8, 0.32, 0.4]
    """
    m1, m2 = PAPER_PHYSICAL["m1"], PAPER_PHYSICAL["m2"]
    return grouped_parameters(l1, l2, m1, m2, l1, l2)


def _draw(rng, lo_hi, log=False, octaves=False):
    lo, hi = lo_hi
    if lo == hi:
        return float(lo)
    if octaves:  # lo 2^k <= hi, equally likely
        top = int(math.floor(math.log2(hi / lo) + 1e-9))
        return float(lo * 2.0 ** int(rng.integers(0, top + 1)))
    if log and 0.0 < lo and math.isfinite(hi):
        return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
    return float(rng.uniform(lo, hi))


def draw_physical(rng, ranges=DEFAULT_RANGES):
    """Draw one :class:`PhysicalSample` from ``rng`` (a ``numpy.random.Generator``).

    The quantities are drawn in a fixed order (the order of :class:`PhysicalRanges`), so
    a sample depends only on the generator's state.

    Examples
    --------
    >>> import numpy as np
    >>> from sliding.study.physical import draw_physical
    >>> s = draw_physical(np.random.default_rng(0))
    >>> a, b, e = s.alpha
    >>> bool(a * b >= e * e), sorted(s.values)[:3]
    (True, ['contact_stiffness', 'coulomb_friction', 'epsilon'])
    """
    v = {}
    v["l1"] = _draw(rng, ranges.l1)
    v["l2"] = _draw(rng, ranges.l2)
    v["m1"] = _draw(rng, ranges.m1)
    v["m2"] = _draw(rng, ranges.m2)
    v["lc1"] = _draw(rng, ranges.lc1_ratio) * v["l1"]
    v["lc2"] = _draw(rng, ranges.lc2_ratio) * v["l2"]
    v["k2"] = _draw(rng, ranges.k2_ratio) * v["l2"]
    v["payload"] = _draw(rng, ranges.payload)
    for name in IMPLEMENTATION_COLUMNS:
        log = name in ("contact_stiffness", "epsilon")
        v[name] = _draw(rng, getattr(ranges, name), log=log, octaves=name == "sample_time")
    alpha = grouped_parameters(
        v["l1"], v["l2"], v["m1"], v["m2"], v["lc1"], v["lc2"], v["k2"], v["payload"]
    )
    return PhysicalSample(values=v, alpha=tuple(alpha))


def bound_ratio(alpha, bound):
    """``max_i alpha_i / bar alpha_i`` (``< 1``: within the SMC's bounds)."""
    return float(np.max(np.asarray(alpha, dtype=float) / np.asarray(bound, dtype=float)))


def environment_contact(robot, stiffness, *, alpha=None, q=None, ratio=CONTACT_DAMPING_RATIO):
    """The compliant contact of a Cartesian stiffness, or ``None`` for ``inf`` (rigid).

    Parameters
    ----------
    robot : ConstrainedRobot
        With forward kinematics (the normal scale ``|grad_p phi|``).
    stiffness : float
        Cartesian stiffness ``k_x`` (N/m, positive; ``inf``: the rigid contact).
    alpha : sequence of float, optional
        The true plant's parameters (its effective mass along the normal; default
        ``robot.nominal``).
    q : sequence of float, optional
        Configuration of the normal scale and the effective mass (default the operating
        point).
    ratio : float, optional
        Damping ratio along the normal.

    Returns
    -------
    sliding.contact.Compliant or None
        ``k_i = k_x / |grad_p phi_i|^2`` (``psi = -|grad_p phi| delta_x`` for a
        penetration ``delta_x`` m, :mod:`sliding.contact`) and
        ``d_i = 2 ratio sqrt(k_i m_i)`` (:meth:`~sliding.contact.Compliant.critically_damped`).

    Examples
    --------
    The paper's circle (``|grad phi| = 2 r``, ``r = 1.385`` m):

    >>> from sliding import paper
    >>> from sliding.study.physical import environment_contact
    >>> c = environment_contact(paper.robot(), 1e5)
    >>> round(c.stiffness, 3)
    13035.518
    >>> environment_contact(paper.robot(), float("inf")) is None
    True
    """
    from ..contact import Compliant
    from ..task_space import normal_force

    stiffness = float(stiffness)
    if math.isinf(stiffness) and stiffness > 0:
        return None
    if not (stiffness > 0 and math.isfinite(stiffness)):
        raise ArgumentError(f"stiffness must be positive (N/m) or inf, got {stiffness!r}")
    q = robot.operating_point if q is None else q
    scale = normal_force(robot, q, np.ones(robot.m))
    k = stiffness / scale**2
    k = float(k[0]) if robot.m == 1 else tuple(k.tolist())
    return Compliant.critically_damped(robot, k, q=q, alpha=alpha, ratio=ratio)
