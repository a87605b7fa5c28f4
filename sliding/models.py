"""Example constrained robots: the paper's two-link arm on a circle and planar n-link arms.

All models are planar serial arms with revolute joints, ``q_k`` the angle of link ``k``
relative to link ``k - 1`` (link 1 relative to the x axis), the y axis pointing up
(gravity ``-g`` along y).  The three-link models derive their energy from point masses at
the link ends; their parameters are the masses (the dynamics are linear in them).

The paper's model (Section IV) is written in its grouped parameters
``alpha = (m1 + m2) l1^2``, ``beta = m2 l2^2``, ``eta = m2 l1 l2`` with ``e1 = g / l1``:

.. math::

    T = \\tfrac12 \\alpha \\dot q_1^2 + \\tfrac12 \\beta (\\dot q_1 + \\dot q_2)^2
        + \\eta \\cos q_2\\, \\dot q_1 (\\dot q_1 + \\dot q_2), \\qquad
    V = \\alpha e_1 \\sin q_1 + \\eta e_1 \\sin(q_1 + q_2),

which is the point-mass Lagrangian with those groupings substituted (checked symbolically
in the tests).  ``D``, ``B`` and ``G`` are derived from it.
"""

import math

import numpy as np
import sympy as sp

from ._numerics import as_positive, as_real, as_vector
from .exceptions import ArgumentError, SingularPartitionError
from .model import ConstrainedRobot

__all__ = [
    "PAPER_PHYSICAL",
    "paper_parameters",
    "two_link_on_circle",
    "planar_point_mass_energy",
    "three_link_on_line",
    "three_link_tip_fixed",
    "planar_arm_on_line",
]

_DEG = math.pi / 180.0
_EPS = float(np.finfo(float).eps)

#: A physical parameter set consistent with the paper's alpha = 0.8, beta = 0.32,
#: eta = 0.4 (erratum 10): ``(m1 + m2) l1^2 = 0.8``, ``m2 l2^2 = 0.32``, ``m2 l1 l2 = 0.4``.
PAPER_PHYSICAL = {"l1": 1.0, "l2": 0.8, "m1": 0.3, "m2": 0.5, "g": 9.81}


def paper_parameters(l1, l2, m1, m2):
    """Grouped parameters ``(alpha, beta, eta)`` of two point masses on a two-link arm.

    Parameters
    ----------
    l1, l2 : float or sympy.Expr
        Link lengths (positive).
    m1, m2 : float or sympy.Expr
        The point masses at the ends of links 1 and 2 (nonnegative).

    Returns
    -------
    tuple of float (or of sympy.Expr)
        ``(alpha, beta, eta) = ((m1 + m2) l1^2, m2 l2^2, m2 l1 l2)``; symbolic when an
        argument is a sympy expression.

    Raises
    ------
    ArgumentError
        Numeric arguments: a length that is not positive, a negative mass, or a value
        that is not a finite real number.

    Notes
    -----
    With the masses at the link ends the Lagrangian of the arm is
    ``T = (alpha q1'^2 + beta (q1' + q2')^2) / 2 + eta cos q2 q1' (q1' + q2')`` and
    ``V = (alpha sin q1 + eta sin(q1 + q2)) g / l1`` (the module notes): the dynamics are
    linear in the three groupings (Property 1).  The map is not one-to-one: the paper's
    values fix ``l2 / l1 = eta / alpha * (m1 + m2) / m2``, not ``l1`` (erratum 10).

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV (the grouped parameters ``alpha, beta, eta`` and ``e1 = g / l1``).

    Examples
    --------
    >>> from sliding.models import paper_parameters, PAPER_PHYSICAL as P
    >>> [round(x, 12) for x in paper_parameters(P["l1"], P["l2"], P["m1"], P["m2"])]
    [0.8, 0.32, 0.4]
    """
    if not any(isinstance(v, sp.Basic) for v in (l1, l2, m1, m2)):  # numbers: check them
        l1, l2 = as_positive(l1, "l1"), as_positive(l2, "l2")
        m1 = as_positive(m1, "m1", allow_zero=True)
        m2 = as_positive(m2, "m2", allow_zero=True)
    return ((m1 + m2) * l1**2, m2 * l2**2, m2 * l1 * l2)


def two_link_on_circle(
    *,
    l1=PAPER_PHYSICAL["l1"],
    l2=PAPER_PHYSICAL["l2"],
    g=PAPER_PHYSICAL["g"],
    q2_star=80.0 * _DEG,
    q1_0=-90.0 * _DEG,
    nominal=None,
    independent=None,
):
    """The two-link arm of Section IV with its tip on the circle ``x^2 + y^2 = r^2``.

    Parameters
    ----------
    l1, l2, g : float
        Link lengths and gravity (defaults: the consistent set :data:`PAPER_PHYSICAL`).
    q2_star : float
        Elbow angle on the circle (rad); fixes ``r^2 = l1^2 + l2^2 + 2 l1 l2 cos q2*``
        ((29) of the paper; default 80 degrees = ``q2(0)``).
    q1_0 : float
        Shoulder angle of the operating point (default -90 degrees = ``q1(0)``).
    nominal : sequence of 3 floats, optional
        ``(alpha, beta, eta)``; default from ``PAPER_PHYSICAL`` masses and the given lengths.
    independent : sequence of int, optional
        Default: chosen automatically (gives ``q1``, as in the paper).

    Returns
    -------
    ConstrainedRobot
        Parameters ``(alpha, beta, eta)``, constants ``l1, l2, g, r``.

    Raises
    ------
    ArgumentError
        ``l1`` or ``l2`` not positive, ``g`` not a finite number.
    SingularPartitionError
        ``q2_star`` = 0 or pi modulo 2 pi, to rounding (the arm stretched or folded: ``J =
        0``, the tip cannot push on the circle): ``1 - |cos q2*| <= 4 eps``, where ``r``
        of (29) is the reach ``l1 + l2`` or ``|l1 - l2|`` to rounding (``|sin q2*|``
        below about ``4e-8``); or ``independent=[1]`` (``q1`` cannot be the dependent
        coordinate: ``d psi / d q1 = 0`` everywhere).
    DimensionError, NonFiniteError
        ``nominal`` not three finite numbers.

    Notes
    -----
    ``psi(q) = x^2 + y^2 - r^2`` with the tip ``(x, y) = H(q)`` simplifies to
    ``2 l1 l2 (cos q2 - cos q2*)`` ((28) of the paper), so ``J = [0, -2 l1 l2 sin q2]``:
    the elbow angle is the dependent coordinate and ``L = [1, 0]^T`` on the circle.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Section IV, (26)-(33), with errata 2, 3 and 10.

    Examples
    --------
    >>> from sliding.models import two_link_on_circle
    >>> robot = two_link_on_circle()
    >>> robot.independent, robot.dependent, robot.nominal.round(6).tolist()
    ((0,), (1,), [0.8, 0.32, 0.4])
    """
    q1, q2, dq1, dq2 = sp.symbols("q1 q2 q1_dot q2_dot")
    alpha, beta, eta = sp.symbols("alpha beta eta")
    L1, L2, G_, R = sp.symbols("l1 l2 g r", positive=True)
    x, y = sp.symbols("x y")
    e1 = G_ / L1
    T = alpha * dq1**2 / 2 + beta * (dq1 + dq2) ** 2 / 2 + eta * sp.cos(q2) * dq1 * (dq1 + dq2)
    V = alpha * e1 * sp.sin(q1) + eta * e1 * sp.sin(q1 + q2)
    H = [L1 * sp.cos(q1) + L2 * sp.cos(q1 + q2), L1 * sp.sin(q1) + L2 * sp.sin(q1 + q2)]
    l1, l2 = as_positive(l1, "l1"), as_positive(l2, "l2")
    g = as_real(g, "g")
    q2_star, q1_0 = as_real(q2_star, "q2_star"), as_real(q1_0, "q1_0")
    cos2 = math.cos(q2_star)
    if 1.0 - abs(cos2) <= 4.0 * _EPS:
        # cos q2* is +-1 to rounding: r is the reach of the stretched (folded) arm, where
        # J = [0, -2 l1 l2 sin q2] vanishes on the whole circle
        raise SingularPartitionError(
            f"q2_star = {q2_star!r} rad is the {'stretched' if cos2 > 0 else 'folded'} arm "
            f"(cos q2* = {cos2!r}, |sin q2*| = {abs(math.sin(q2_star)):.3g}): the circle "
            "of radius r = |l1 + l2 e^(i q2*)| is the edge of the workspace, J = 0 there "
            "and the tip cannot push on it; choose q2_star away from 0 and pi (mod 2 pi)",
            dependent=(1,),
        )
    r = math.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * cos2)
    if nominal is None:
        nominal = paper_parameters(l1, l2, PAPER_PHYSICAL["m1"], PAPER_PHYSICAL["m2"])
    return ConstrainedRobot(
        [q1, q2],
        [alpha, beta, eta],
        velocities=[dq1, dq2],
        kinetic_energy=T,
        potential_energy=V,
        kinematics=H,
        position=[x, y],
        constraint=[x**2 + y**2 - R**2],
        constants={L1: l1, L2: l2, G_: g, R: r},
        nominal=nominal,
        operating_point=[q1_0, q2_star],
        independent=independent,
        name="two-link arm on a circle (paper, Sec. IV)",
    )


def planar_point_mass_energy(q, dq, lengths, masses, g):
    """Kinetic and potential energy of a planar arm with point masses at the link ends.

    Parameters
    ----------
    q, dq : sequences of sympy.Symbol
        Relative joint angles and their velocities.
    lengths, masses : sequences of sympy expressions
        Link lengths and the masses at the link ends.
    g : sympy expression
        Gravity (acting along -y).

    Returns
    -------
    T, V : sympy.Expr
    tip : list of sympy.Expr
        ``[x, y]`` of the end of the last link.

    Raises
    ------
    ArgumentError
        The four sequences do not have the same length.

    Notes
    -----
    With absolute link angles ``theta_i = q_1 + ... + q_i`` the mass at the end of link
    ``k`` moves with ``p_k' = sum_{i<=k} l_i theta_i' (-sin theta_i, cos theta_i)``, so
    ``|p_k'|^2 = sum_{i,j<=k} l_i l_j cos(theta_i - theta_j) theta_i' theta_j'`` (the
    identity ``cos a cos b + sin a sin b = cos(a - b)``, applied here instead of a slow
    ``trigsimp``; the tests compare with ``|d p_k / dt|^2`` computed from the positions).
    The potential is ``V = g sum_k m_k y_k`` with ``y_k = sum_{i<=k} l_i sin theta_i``.

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006
    (the Euler-Lagrange equations of planar serial arms from ``T`` and ``V``).

    Examples
    --------
    A pendulum (one link, one mass):

    >>> import sympy as sp
    >>> from sliding.models import planar_point_mass_energy
    >>> q, dq, l, m, g = sp.symbols("q dq l m g")
    >>> T, V, tip = planar_point_mass_energy([q], [dq], [l], [m], g)
    >>> T, V, tip
    (dq**2*l**2*m/2, g*l*m*sin(q), [l*cos(q), l*sin(q)])
    """
    nq = len(q)
    if not (len(dq) == len(lengths) == len(masses) == nq):
        raise ArgumentError("q, dq, lengths and masses must have the same length")
    theta = [sum(q[: i + 1], sp.Integer(0)) for i in range(nq)]
    dtheta = [sum(dq[: i + 1], sp.Integer(0)) for i in range(nq)]
    T = sp.Integer(0)
    V = sp.Integer(0)
    y = sp.Integer(0)
    for k in range(nq):
        y = y + lengths[k] * sp.sin(theta[k])
        V = V + masses[k] * g * y
        v2 = sp.Integer(0)
        for i in range(k + 1):
            for j in range(k + 1):
                rel = sp.cos(theta[i] - theta[j]) if i != j else sp.Integer(1)
                v2 = v2 + lengths[i] * lengths[j] * rel * dtheta[i] * dtheta[j]
        T = T + masses[k] * v2 / 2
    T = sp.expand(T)
    tip = [
        sum((lengths[i] * sp.cos(theta[i]) for i in range(nq)), sp.Integer(0)),
        sum((lengths[i] * sp.sin(theta[i]) for i in range(nq)), sp.Integer(0)),
    ]
    return T, V, tip


def _chain_symbols(links):
    q = sp.symbols(f"q1:{links + 1}")
    dq = sp.symbols(f"q1:{links + 1}_dot")
    masses = sp.symbols(f"m1:{links + 1}", positive=True)
    lengths = sp.symbols(f"l1:{links + 1}", positive=True)
    g = sp.Symbol("g")
    return q, dq, masses, lengths, g


def _three_link(lengths, masses, g, operating_point, independent, constraint, name, links=3):
    """A planar arm of ``links`` links with point masses whose tip obeys ``constraint``.

    ``constraint(x, y, p0) -> (phi, constants)`` gives the constraint in the tip
    coordinates and the values of its own symbols, ``p0`` the tip at ``operating_point``.
    """
    q, dq, ms, ls, gs = _chain_symbols(links)
    T, V, tip = planar_point_mass_energy(q, dq, ls, ms, gs)
    x, y = sp.symbols("x y")
    q0 = as_vector(operating_point, links, "operating_point")
    lengths = as_vector(lengths, links, "lengths")
    masses = as_vector(masses, links, "masses")
    if np.any(lengths <= 0):
        raise ArgumentError("link lengths must be positive")
    phi, extra = constraint(x, y, _three_link_tip(q0, lengths))
    consts = dict(zip(ls, lengths.tolist(), strict=True))
    consts[gs] = as_real(g, "g")
    consts.update(extra)
    return ConstrainedRobot(
        list(q),
        list(ms),
        velocities=list(dq),
        kinetic_energy=T,
        potential_energy=V,
        kinematics=tip,
        position=[x, y],
        constraint=phi,
        constants=consts,
        nominal=masses,
        operating_point=q0,
        independent=independent,
        name=name,
    )


def _three_link_tip(q0, lengths):
    ang = np.cumsum(q0)
    return np.array(
        [np.sum(np.asarray(lengths) * np.cos(ang)), np.sum(np.asarray(lengths) * np.sin(ang))]
    )


def three_link_on_line(
    *,
    lengths=(1.0, 0.8, 0.6),
    masses=(1.0, 0.8, 0.5),
    g=9.81,
    operating_point=(-60.0 * _DEG, 70.0 * _DEG, 40.0 * _DEG),
    line_angle=90.0 * _DEG,
    independent=None,
):
    """A planar three-link arm whose tip is held on a straight line (n = 3, m = 1).

    The line passes through the tip position at ``operating_point`` with direction
    ``line_angle`` (default vertical: a wall).  Constraint
    ``phi(x, y) = nx x + ny y - d`` with ``(nx, ny) = (-sin a, cos a)``.

    Parameters
    ----------
    lengths, masses : sequences of 3 floats
        Link lengths and the nominal point masses (the parameters).
    g : float
    operating_point : sequence of 3 floats
        Configuration (rad) that defines the line and the partition.
    line_angle : float
        Direction of the line (rad).
    independent : sequence of 2 ints, optional

    Returns
    -------
    ConstrainedRobot
        Parameters ``(m1, m2, m3)``; constants ``l1, l2, l3, g, nx, ny, d``.

    Raises
    ------
    ArgumentError
        Link lengths that are not positive, a ``g`` or ``line_angle`` that is not a
        finite number.
    DimensionError, NonFiniteError
        ``lengths``, ``masses`` or ``operating_point`` not three finite numbers.
    SingularPartitionError
        At ``operating_point`` the tip cannot move across the line (``J = 0``), or the
        given ``independent`` leaves a singular ``J2``.

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006
    (planar arm kinematics and Euler-Lagrange dynamics).
    N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
    robots", IEEE Trans. Autom. Control 33 (1988) 419-426 (a redundant arm on a
    constraint surface: ``n - m = 2`` independent coordinates).

    Examples
    --------
    >>> from sliding.models import three_link_on_line
    >>> robot = three_link_on_line()
    >>> robot.n, robot.m, len(robot.independent)
    (3, 1, 2)
    """
    line_angle = as_real(line_angle, "line_angle")
    nvec = np.array([-math.sin(line_angle), math.cos(line_angle)])

    def line(x, y, p0):
        nx, ny, d = sp.symbols("nx ny d")
        return [nx * x + ny * y - d], {nx: float(nvec[0]), ny: float(nvec[1]), d: float(nvec @ p0)}

    return _three_link(
        lengths, masses, g, operating_point, independent, line, "three-link arm, tip on a line"
    )


def planar_arm_on_line(
    *,
    lengths=(1.0, 0.8, 0.6, 0.5, 0.4),
    masses=(1.0, 0.8, 0.5, 0.4, 0.3),
    g=9.81,
    operating_point=None,
    line_angle=90.0 * _DEG,
    independent=None,
):
    """A planar arm of any number of links whose tip is held on a straight line (m = 1).

    The general form of :func:`three_link_on_line`: ``n = len(lengths)`` revolute joints,
    point masses at the link ends, the tip on the line through its position at
    ``operating_point`` with direction ``line_angle``,
    ``phi(x, y) = nx x + ny y - d`` with ``(nx, ny) = (-sin a, cos a)``.  The default is a
    five-link arm (the size the benchmark ``benchmarks/bench_sliding.py`` designs on).

    Parameters
    ----------
    lengths, masses : sequences of n floats
        Link lengths (positive) and the nominal point masses (the parameters).
    g : float
    operating_point : sequence of n floats, optional
        Configuration (rad) that defines the line and the partition (default: the shoulder
        at -60 degrees, the other joints sharing a 150 degree bend).
    line_angle : float
        Direction of the line (rad; default vertical, a wall).
    independent : sequence of n - 1 ints, optional

    Returns
    -------
    ConstrainedRobot
        Parameters ``(m1, ..., mn)``; constants ``l1, ..., ln, g, nx, ny, d``.

    Raises
    ------
    ArgumentError
        Fewer than two links, link lengths that are not positive, a ``g`` or
        ``line_angle`` that is not a finite number.
    DimensionError, NonFiniteError
        ``masses`` or ``operating_point`` not ``n`` finite numbers.
    SingularPartitionError
        At ``operating_point`` the tip cannot move across the line (``J = 0``), or the
        given ``independent`` leaves a singular ``J2``.

    Notes
    -----
    The symbolic derivation (energy, Christoffel symbols, ``L``, ``L'``, the regressors)
    grows quickly with ``n`` (about 10 s for five links); it is done once per symbolic
    description and cached, and other lengths, masses or lines reuse it.  Everything
    downstream (:func:`sliding.linearize`, :func:`sliding.design_pd`) is numeric.

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006
    (planar serial arms).  N. H. McClamroch, D. Wang, "Feedback stabilization and
    tracking of constrained robots", IEEE Trans. Autom. Control 33 (1988) 419-426.

    Examples
    --------
    >>> from sliding.models import planar_arm_on_line
    >>> robot = planar_arm_on_line(lengths=(1.0, 0.8), masses=(1.0, 0.5),
    ...                            operating_point=(-0.5, 1.0))
    >>> robot.n, robot.m, robot.parameters
    (2, 1, (m1, m2))
    """
    try:
        links = len(lengths)
    except TypeError:
        raise ArgumentError(f"lengths must be a sequence of numbers, got {lengths!r}") from None
    if links < 2:
        raise ArgumentError(f"the arm needs at least two links, got {links}")
    if operating_point is None:
        operating_point = [-60.0 * _DEG] + [150.0 * _DEG / (links - 1)] * (links - 1)
    line_angle = as_real(line_angle, "line_angle")
    nvec = np.array([-math.sin(line_angle), math.cos(line_angle)])

    def line(x, y, p0):
        nx, ny, d = sp.symbols("nx ny d")
        return [nx * x + ny * y - d], {nx: float(nvec[0]), ny: float(nvec[1]), d: float(nvec @ p0)}

    return _three_link(
        lengths, masses, g, operating_point, independent, line,
        f"{links}-link arm, tip on a line", links=links,
    )  # fmt: skip


def three_link_tip_fixed(
    *,
    lengths=(1.0, 0.8, 0.6),
    masses=(1.0, 0.8, 0.5),
    g=9.81,
    operating_point=(-60.0 * _DEG, 70.0 * _DEG, 40.0 * _DEG),
    independent=None,
):
    """A planar three-link arm whose tip is pinned to a point (n = 3, m = 2).

    The point is the tip position at ``operating_point``; the arm keeps one degree of
    freedom (the elbow "self-motion").  Constraint ``phi(x, y) = (x - x0, y - y0)``.

    Parameters
    ----------
    lengths, masses : sequences of 3 floats
        Link lengths and the nominal point masses (the parameters).
    g : float
    operating_point : sequence of 3 floats
        Configuration (rad) that defines the point and the partition.
    independent : sequence of 1 int, optional

    Returns
    -------
    ConstrainedRobot
        Parameters ``(m1, m2, m3)``; constants ``l1, l2, l3, g, x0, y0``.

    Raises
    ------
    ArgumentError
        Link lengths that are not positive, a ``g`` that is not a finite number.
    DimensionError, NonFiniteError
        ``lengths``, ``masses`` or ``operating_point`` not three finite numbers.
    SingularPartitionError
        ``J`` has rank < 2 at ``operating_point`` (the arm stretched: the tip cannot
        move in every direction), or the given ``independent`` leaves a singular ``J2``.

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, Wiley, 2006
    (planar arm kinematics and Euler-Lagrange dynamics).
    N. H. McClamroch, D. Wang, "Feedback stabilization and tracking of constrained
    robots", IEEE Trans. Autom. Control 33 (1988) 419-426 (``m = 2`` constraints).

    Examples
    --------
    >>> from sliding.models import three_link_tip_fixed
    >>> robot = three_link_tip_fixed()
    >>> robot.n, robot.m, len(robot.independent)
    (3, 2, 1)
    """

    def point(x, y, p0):
        x0, y0 = sp.symbols("x0 y0")
        return [x - x0, y - y0], {x0: float(p0[0]), y0: float(p0[1])}

    return _three_link(
        lengths, masses, g, operating_point, independent, point,
        "three-link arm, tip pinned to a point",
    )  # fmt: skip
