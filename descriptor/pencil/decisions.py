"""The record of a rank decision, shared by every reduction of the pencil layer.

A rank decision compares the singular values ``s_1 >= s_2 >= ...`` of a block with an
absolute threshold ``t`` (:mod:`descriptor.tolerance`): the ``r`` values above ``t`` are
kept, the others dropped.  Its :class:`RankDecision` keeps the step, the threshold, the
smallest value kept ``s_r`` and the largest dropped ``s_{r+1}``: every threshold in the
open interval ``(s_{r+1}, s_r)`` gives the same rank, and, since the transformations of a
staircase depend on the threshold only through its rank decisions, a whole reduction gives
bit for bit the same result for every threshold in the intersection of these intervals,
its *plateau* (:func:`plateau`).

A decision is *fragile* when a threshold ``FLIP_FACTOR`` times larger, or ``DROP_MARGIN``
times smaller, would flip it (:attr:`RankDecision.fragile`); :func:`warn_fragile` names
such decisions in an :class:`~descriptor.exceptions.IllConditionedWarning`.

References
----------
G. H. Golub and C. F. Van Loan, *Matrix Computations*, 4th ed., Sec. 5.4 (numerical rank
and the gap of the singular values).
"""

import math
import os
import sys
import warnings
from dataclasses import dataclass, replace

import numpy as np

from ..exceptions import IllConditionedWarning

__all__ = [
    "RankDecision",
    "FLIP_FACTOR",
    "DROP_MARGIN",
    "decide",
    "plateau",
    "narrowest",
    "fragile_decisions",
    "warn_fragile",
    "gap_text",
    "user_stacklevel",
    "RAISE_MAX",
    "MAX_RUNS",
    "Choice",
    "widest_plateau",
    "relabel",
]

#: A kept singular value at most ``FLIP_FACTOR`` times the threshold makes a decision
#: fragile: a threshold (or a perturbation of the data) that much larger removes it.
FLIP_FACTOR = 1e3

#: A dropped singular value above ``threshold / DROP_MARGIN`` makes a decision fragile.
#: Dropped values below that are the rounding noise that the default relative tolerance
#: (``100 n eps``, see :mod:`descriptor.tolerance`) is calibrated to sit above, so a
#: factor ``FLIP_FACTOR`` on this side would flag every reduction of a singular pencil.
#: Measured on the constructed families of the realization tests (300 padded and hidden
#: systems of known minimal order, 1001 dropped values, every order right): the noise
#: reaches ``0.39`` times the threshold, ``1.4 %`` of it above ``threshold / 10``; a margin
#: of 10 flagged those at random (the rounding of an equivalent copy in other units moved
#: them across), a margin of 2 flags none of them.
DROP_MARGIN = 2.0


@dataclass(frozen=True)
class RankDecision:
    """One rank decision of a reduction: singular values against a threshold.

    Attributes
    ----------
    stage : str
        The reduction or step the decision belongs to (``"rank E"``, ``"finite
        controllability"``, ``"right staircase, columns"``, ...).
    step : int
        Step of the staircase within the stage (0 = the first compression).
    threshold : float
        The absolute threshold: singular values larger than it count.
    rank : int
        Number of singular values kept.
    size : int
        Number of singular values decided on.
    smallest_kept : float
        Smallest singular value kept (``inf`` when none was kept), or a lower bound of it
        when :attr:`bounds`.
    largest_dropped : float
        Largest singular value dropped (0 when none was dropped), or an upper bound of it
        when :attr:`bounds`.
    states : int
        Number of states (rows or columns of the reduction) whose fate hinges on this
        decision: those that a fragile decision would move from one part to another.
    bounds : bool
        ``smallest_kept`` and ``largest_dropped`` are certified bounds (a lower bound of the
        smallest kept and an upper bound of the largest dropped singular value), not the
        values themselves: the rank of ``E`` certified by its pivoted QR factor, which is
        taken only when the bounds show the decision to be far from fragile
        (:mod:`descriptor.pencil._rank_e`).  The plateau of such a decision contains the
        interval of its bounds.
    """

    stage: str
    step: int
    threshold: float
    rank: int
    size: int
    smallest_kept: float
    largest_dropped: float
    states: int = 0
    bounds: bool = False

    @property
    def gap(self):
        """``smallest_kept / largest_dropped`` (``inf`` when one side is empty; a lower
        bound of the gap when :attr:`bounds`)."""
        if self.largest_dropped == 0.0 or not np.isfinite(self.smallest_kept):
            return float("inf")
        return float(self.smallest_kept / self.largest_dropped)

    @property
    def fragile_kept(self):
        """A kept singular value within ``FLIP_FACTOR`` of the threshold."""
        return bool(self.smallest_kept <= FLIP_FACTOR * self.threshold)

    @property
    def fragile_dropped(self):
        """A dropped singular value within ``DROP_MARGIN`` of the threshold."""
        return bool(self.largest_dropped > self.threshold / DROP_MARGIN)

    @property
    def fragile(self):
        """The decision could flip for a threshold within the margins above."""
        return self.fragile_kept or self.fragile_dropped

    def describe(self):
        """One line of text for reports and warnings."""
        side = []
        if self.fragile_kept:
            side.append(f"kept sigma {self.smallest_kept:.3g}")
        if self.fragile_dropped:
            side.append(f"dropped sigma {self.largest_dropped:.3g}")
        what = " and ".join(side) if side else f"gap {'>= ' if self.bounds else ''}{self.gap:.3g}"
        return (
            f"{self.stage}, step {self.step}: rank {self.rank} of {self.size}, {what} "
            f"against the threshold {self.threshold:.3g} ({self.states} states concerned)"
        )


def decide(s, tol, stage, step, states=None):
    """Rank of the singular values ``s`` (decreasing) at ``tol`` and its :class:`RankDecision`.

    ``states`` defaults to the number of singular values in the fragile window
    ``(tol / DROP_MARGIN, FLIP_FACTOR tol]`` (the dimensions a nearby threshold would
    move).
    """
    s = np.asarray(s, dtype=float)
    r = int(np.count_nonzero(s > tol))
    kept = float(s[r - 1]) if r else math.inf
    dropped = float(s[r]) if r < s.size else 0.0
    if states is None:
        states = int(np.count_nonzero((s > tol / DROP_MARGIN) & (s <= FLIP_FACTOR * tol)))
    return r, RankDecision(stage, int(step), float(tol), r, int(s.size), kept, dropped, states)


def plateau(decisions):
    """``(lo, hi)``: the thresholds in ``(lo, hi)`` make every decision the same way.

    ``lo`` is the largest dropped and ``hi`` the smallest kept singular value over all
    decisions (``(0, inf)`` for none).
    """
    lo = max((d.largest_dropped for d in decisions), default=0.0)
    hi = min((d.smallest_kept for d in decisions), default=math.inf)
    return float(lo), float(hi)


def _margin(d):
    """Distance in decades of the threshold to the nearer side of its decision."""
    up = math.log10(d.smallest_kept / d.threshold) if math.isfinite(d.smallest_kept) else math.inf
    down = math.log10(d.threshold / d.largest_dropped) if d.largest_dropped > 0 else math.inf
    return min(up, down)


def narrowest(decisions):
    """The decision whose threshold is closest (in ratio) to a singular value, or None."""
    decisions = [d for d in decisions if d.size]
    if not decisions:
        return None
    return min(decisions, key=_margin)


def fragile_decisions(decisions):
    """The fragile decisions (see :attr:`RankDecision.fragile`)."""
    return tuple(d for d in decisions if d.fragile)


def gap_text(decisions):
    """One line on the narrowest decision (empty when there is no decision)."""
    d = narrowest(decisions)
    if d is None:
        return ""
    kept = "none" if not math.isfinite(d.smallest_kept) else f"{d.smallest_kept:.3g}"
    ge, le = (">= ", "<= ") if d.bounds else ("", "")
    return (
        f"narrowest rank decision: {d.stage}, step {d.step}: smallest kept sigma {ge}{kept}, "
        f"largest dropped {le}{d.largest_dropped:.3g}, threshold {d.threshold:.3g}"
        + (" (fragile)" if d.fragile else "")
    )


_PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def user_stacklevel():
    """Stack level (for :func:`warnings.warn` called by the caller) of the first frame
    outside the :mod:`descriptor` package."""
    frame = sys._getframe(2)
    level = 2
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(
        _PACKAGE_DIR + os.sep
    ):
        frame = frame.f_back
        level += 1
    return level


def warn_fragile(decisions, what, stacklevel=None):
    """Warn (:class:`~descriptor.exceptions.IllConditionedWarning`) about the fragile
    decisions, naming their steps and the states concerned; True when a warning was
    issued."""
    bad = fragile_decisions(decisions)
    if not bad:
        return False
    if stacklevel is None:
        stacklevel = user_stacklevel()
    shown = "; ".join(d.describe() for d in bad[:3])
    more = f" (and {len(bad) - 3} more)" if len(bad) > 3 else ""
    warnings.warn(
        f"{what}: {len(bad)} rank decision(s) would flip for a threshold within a factor "
        f"{FLIP_FACTOR:g} above or {DROP_MARGIN:g} below the one used: {shown}{more}; the "
        "result depends on the tolerance (see the decisions of the result)",
        IllConditionedWarning,
        stacklevel=stacklevel,
    )
    return True


# --------------------------------------------------------------------------------------------
# the default threshold: the widest plateau next to it
# --------------------------------------------------------------------------------------------

#: The default threshold may be raised at most this factor (to a plateau of the data).
RAISE_MAX = 1e6

#: At most this many reductions are tried by :func:`widest_plateau`.
MAX_RUNS = 6


@dataclass(frozen=True)
class Choice:
    """The outcome of :func:`widest_plateau`.

    ``result`` is the chosen run's result, ``decisions`` its decisions (labelled with the
    threshold ``tol``), ``default_tol`` the default threshold, ``plateau`` the interval of
    thresholds that give the same computation, ``runs`` the number of reductions done.
    """

    result: object
    decisions: tuple
    tol: float
    default_tol: float
    plateau: tuple
    runs: int

    @property
    def raised(self):
        """True when a threshold other than the default was taken."""
        return self.tol != self.default_tol


def _width(lo, hi, floor, cap):
    """Decades of the plateau ``(lo, hi)`` inside ``[floor, cap]``."""
    lo, hi = max(lo, floor), min(hi, cap)
    return math.log10(hi / lo) if hi > lo > 0 else -math.inf


def relabel(decisions, tol):
    """The decisions with the threshold ``tol`` (same ranks: ``tol`` in their plateau)."""
    tol = float(tol)
    out = []
    for d in decisions:
        if d.threshold != tol:
            d = replace(d, threshold=tol)
        if d.states and not d.fragile:
            d = replace(d, states=0)
        out.append(d)
    return tuple(out)


def widest_plateau(run, tol, floor):
    """The default rank decisions: the widest plateau at or above the default threshold.

    Parameters
    ----------
    run : callable
        ``run(t) -> (result, decisions)``: the reduction at the threshold ``t``.
    tol : float
        The default threshold (``rank_tolerance`` with the default ``rtol``).
    floor : float
        The rounding level of the data (``eps`` times their norm): thresholds below it
        are not counted in the width of a plateau.

    Returns
    -------
    Choice

    Notes
    -----
    The reduction at ``tol`` gives its plateau ``(lo, hi)`` (:func:`plateau`).  When
    ``hi > FLIP_FACTOR tol`` (no kept singular value near the threshold) it is taken;
    if moreover ``lo <= tol / DROP_MARGIN`` the threshold stays ``tol``, otherwise the
    threshold is moved to the geometric centre of the plateau (the same computation, with
    margins on both sides).  Otherwise the reductions at thresholds just above each
    plateau are tried, up to ``RAISE_MAX tol`` (at most ``MAX_RUNS`` reductions), and the
    one whose plateau is widest in decades within ``[floor, RAISE_MAX tol]`` is taken
    (ties: the lowest threshold), at the centre of its plateau.
    """
    cap = RAISE_MAX * tol
    first, dec = run(tol)
    runs = [(first, tuple(dec), plateau(dec))]
    lo, hi = runs[0][2]
    if hi <= FLIP_FACTOR * tol:
        while len(runs) < MAX_RUNS and math.isfinite(hi) and hi < cap:
            t = max(2.0 * hi, tol)
            res, dec = run(t)
            runs.append((res, tuple(dec), plateau(dec)))
            lo, hi = runs[-1][2]
    widths = [_width(lo, hi, floor, cap) for _, _, (lo, hi) in runs]
    k = max(range(len(runs)), key=lambda i: (widths[i], -i))
    result, dec, (lo, hi) = runs[k]
    if k == 0 and hi > FLIP_FACTOR * tol and lo <= tol / DROP_MARGIN:
        chosen = tol
    else:
        a, b = max(lo, floor), min(hi, cap)
        chosen = math.sqrt(a * b) if b > a > 0 else tol
        if not lo < chosen < hi:  # pragma: no cover - an empty plateau
            chosen = tol
    return Choice(result, relabel(dec, chosen), float(chosen), float(tol), (lo, hi), len(runs))
