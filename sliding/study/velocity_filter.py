"""The velocity estimate of the comparison protocol: one rule that gives every design its
own filter, and the filter study that shows what the rule chooses against.

The rule (:func:`velocity_filter_for`)
--------------------------------------
With realistic hardware a design that reads ``q'`` gets the filtered derivative
``s / (tau s + 1)`` of the quantized angles (:class:`sliding.protocol.EstimatedVelocity`).
Its time constant is chosen for each design, from the design's own linear closed loop, by
one time-scale separation rule:

.. math::

    \\tau_v = \\max\\Bigl(T_s, \\frac{1}{k\\,|p_\\text{fast}|}\\Bigr), \\qquad
    k = 5 \\;(:data:`FILTER_SEPARATION`),

the *slowest* filter whose pole ``-1/tau_v`` is at least ``k`` times faster than the
design's fastest closed-loop pole ``p_fast`` (the same poles as the bandwidth rule
``Ts |p_fast| <= r``).  Slower means less quantization noise in the estimate (the
chattering of the torque falls about as ``1/tau_v``); the bound keeps the filter's phase
lag at the loop's fastest frequency at most ``arctan(1/k) = 11.3 deg`` and its magnitude
error below 2 % (``1/sqrt(1 + 1/k^2)``), so the filter does not move the design's poles
much: the classical separation of sensor and loop bandwidths (a sensor several times
faster than the closed loop, Franklin, Powell and Emami-Naeini).  The rule is
*a priori*: it uses the design's poles, not the outcome of the runs it is judged by, and it
is the same for every design.  ``tau_v >= Ts``: at ``tau_v = Ts`` the forward-Euler filter
of the sampled loop is the backward difference (stable for ``tau_v > Ts / 2``).  A design
that reads no velocity (the LQG, its Kalman estimate from ``q1`` and ``lambda``) gets no
filter.

The filter study (:func:`filter_points`)
----------------------------------------
The same runs for a grid of time constants (:data:`VELOCITY_FILTER_GRID`, plus the rule's
and the shared :data:`~sliding.study.comparison.VELOCITY_FILTER_TAU`): tracking error,
window-RMS force error, peak torque and chattering per filter, a Pareto view of what each
design trades along its own filter axis.

References
----------
G. F. Franklin, J. D. Powell, A. Emami-Naeini, *Feedback Control of Dynamic Systems*,
Pearson (the separation of sensor and closed-loop bandwidths).  K. J. Astrom,
T. Hagglund, *PID Controllers: Theory, Design, and Tuning*, 2nd ed., ISA, 1995 (the
filtered derivative).
"""

import math

import numpy as np

from ..exceptions import ArgumentError

__all__ = [
    "FILTER_SEPARATION",
    "VELOCITY_FILTER_GRID",
    "VELOCITY_FILTER_RULE",
    "POINT_KEYS",
    "velocity_filter_for",
    "filter_points",
]

#: ``k`` of the rule: the velocity filter's pole at least this many times faster than the
#: design's fastest closed-loop pole.
FILTER_SEPARATION = 5.0
#: The time constants of the filter study (s), besides the rule's and the shared one
#: (every point is a full realistic run per design and tier: about 1.2 s of CPU each, so
#: the grid is kept short; ``StudyConfig.velocity_filter_grid`` extends it).
VELOCITY_FILTER_GRID = (2e-3, 16e-3)
#: The metrics of one point of the filter study.
POINT_KEYS = (
    "max_tracking_error_rad",
    "force_error_window_rms",
    "max_torque",
    "chattering",
    "peak_force",
)

VELOCITY_FILTER_RULE = (
    "Velocity estimate: every design that reads q' gets the filtered derivative "
    "s/(tau_v s + 1) of the quantized angles with its own tau_v = max(Ts, 1/(k |p_fast|)), "
    f"k = {FILTER_SEPARATION:g}: the slowest filter whose pole is at least k times faster "
    "than the design's own fastest closed-loop pole (phase lag at |p_fast| at most "
    f"arctan(1/k) = {math.degrees(math.atan(1.0 / FILTER_SEPARATION)):.1f} deg); chosen a "
    "priori from the design's poles, not from the runs; the LQG reads no velocity and gets "
    "no filter. The tables with one shared filter for all (tau = 4 ms) and a filter study "
    "(a grid of tau_v per design) are reported beside the headline tables."
)


def velocity_filter_for(poles, sample_time, separation=FILTER_SEPARATION):
    """The protocol's velocity-filter time constant of a design with closed-loop ``poles``.

    Parameters
    ----------
    poles : array_like of complex
        The design's linear closed-loop poles (1/s; at least one nonzero).
    sample_time : float
        ``Ts`` (s, positive).
    separation : float, optional
        ``k`` (positive; default :data:`FILTER_SEPARATION`).

    Returns
    -------
    float
        ``tau_v = max(Ts, 1 / (k max|p|))`` (s): the slowest filter whose pole
        ``-1/tau_v`` satisfies ``|-1/tau_v| >= k |p_fast|`` (or the backward difference,
        ``tau_v = Ts``, when no sampled filter is that fast).

    Raises
    ------
    ArgumentError
        No poles, only zero poles, NaN or Inf, a nonpositive ``sample_time`` or
        ``separation``.

    Notes
    -----
    See the module notes for the rule and its reasons.  The answer depends on the poles'
    own scale only: poles and ``Ts`` in other time units give the same ``tau_v`` in those
    units.

    References
    ----------
    G. F. Franklin, J. D. Powell, A. Emami-Naeini, *Feedback Control of Dynamic Systems*
    (sensor bandwidth against closed-loop bandwidth).

    Examples
    --------
    >>> from sliding.study.velocity_filter import velocity_filter_for
    >>> round(velocity_filter_for([-30.0, -60.0, -50.0], 1e-3) * 1e3, 6)  # 1/(5 * 60) s
    3.333333
    >>> velocity_filter_for([-1000.0], 1e-3)  # faster than a sampled filter can be
    0.001
    """
    p = np.asarray(poles, dtype=complex).ravel()
    if p.size == 0 or not np.all(np.isfinite(p)):
        raise ArgumentError(f"poles must be finite and not empty, got {poles!r}")
    fast = float(np.max(np.abs(p)))
    if fast == 0.0:
        raise ArgumentError("every pole is zero: the rule needs a closed-loop bandwidth")
    for value, name in ((sample_time, "sample_time"), (separation, "separation")):
        if not (isinstance(value, int | float | np.floating) and math.isfinite(value)
                and value > 0):  # fmt: skip
            raise ArgumentError(f"{name} must be a positive number, got {value!r}")
    return max(float(sample_time), 1.0 / (float(separation) * fast))


def filter_points(run, taus):
    """The filter study of one design: ``run(tau)`` for every time constant of ``taus``.

    Parameters
    ----------
    run : callable
        ``run(tau) -> record`` (a record of :func:`sliding.study.comparison.comparison_metrics`
        with ``failed``) or a ready record for that ``tau``.
    taus : iterable of float
        The time constants (s); duplicates are run once.

    Returns
    -------
    list of dict
        Sorted by ``tau_s``: ``tau_s``, ``failed`` and the :data:`POINT_KEYS` of each run
        (or its ``error``).

    Raises
    ------
    ArgumentError
        A time constant that is not positive.

    Examples
    --------
    >>> from sliding.study.velocity_filter import filter_points
    >>> pts = filter_points(lambda tau: {"failed": False, "chattering": 1.0 / tau},
    ...                     [4e-3, 2e-3, 4e-3])
    >>> [(p["tau_s"], p["chattering"]) for p in pts]
    [(0.002, 500.0), (0.004, 250.0)]
    """
    out = []
    for tau in sorted({float(t) for t in taus}):
        if not (math.isfinite(tau) and tau > 0):
            raise ArgumentError(f"filter time constants must be positive, got {tau!r}")
        rec = run(tau)
        point = {"tau_s": tau, "failed": bool(rec.get("failed", False))}
        if point["failed"]:
            point["error"] = rec.get("error", "")
        else:
            point.update({k: rec[k] for k in POINT_KEYS if k in rec})
        out.append(point)
    return out
