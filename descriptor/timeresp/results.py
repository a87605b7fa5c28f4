"""The results of the time responses: :class:`DescriptorTimeResponseData` (a
``control.TimeResponseData`` with the impulses of the response), :class:`Impulse` (one jump
with its Dirac impulses) and :class:`ConsistentInitialState`."""

from dataclasses import dataclass

import numpy as np
from control import TimeResponseData

from ..exceptions import ArgumentError

__all__ = ["Impulse", "ConsistentInitialState", "DescriptorTimeResponseData"]


def _delta_name(i):
    return "delta" + ("'" * i if i <= 3 else f"^({i})")


@dataclass(frozen=True, eq=False, repr=False)
class Impulse:
    """The jump of a descriptor-system response at one time, with its Dirac impulses.

    The response contains, at time :attr:`time`, the distribution

    .. math::

        \\sum_{i=0}^{k-1} c_i\\, \\delta^{(i)}(t - \\tau)

    with ``c_i = state_coefficients[i]`` for the state and ``output_coefficients[i]`` for
    the output (``delta^(i)`` is the ``i``-th derivative of the Dirac impulse), and the
    smooth part of the state jumps from :attr:`state_before` to :attr:`state_after`.

    Attributes
    ----------
    time : float
        The time ``tau`` of the jump.
    state_coefficients : (k, n) ndarray, read-only
        Row ``i`` multiplies ``delta^(i)(t - tau)`` in ``x``.  ``k = 0`` for a jump without
        impulses (index <= 1, discrete time).
    output_coefficients : (k, p) ndarray, read-only
        The same for the outputs reported by the response (``C`` times the state
        coefficients, plus ``D`` for the ``delta`` of an impulse input).
    state_before, state_after : (n,) ndarray, read-only
        ``x(tau-)`` and ``x(tau+)`` (at ``T[0]``: the given ``X0`` and the consistent state
        the response continues from).
    trace : int or None
        Index of the trace of a multi-trace response (step or impulse response of a
        MIMO system), None for a single-trace response.
    """

    time: float
    state_coefficients: np.ndarray
    output_coefficients: np.ndarray
    state_before: np.ndarray
    state_after: np.ndarray
    trace: object = None

    @property
    def order(self):
        """Highest derivative order of the Dirac impulse present (-1 if none)."""
        return self.state_coefficients.shape[0] - 1

    @property
    def impulsive(self):
        """True when the record contains Dirac impulses (not only a jump)."""
        return bool(
            self.state_coefficients.shape[0]
            and (np.any(self.state_coefficients) or np.any(self.output_coefficients))
        )

    @property
    def jump(self):
        """``state_after - state_before``."""
        return self.state_after - self.state_before

    def __repr__(self):
        terms = ", ".join(_delta_name(i) for i in range(self.state_coefficients.shape[0]))
        trace = "" if self.trace is None else f", trace={self.trace}"
        return (
            f"Impulse(time={self.time:g}{trace}, terms=[{terms}], "
            f"|jump|={np.linalg.norm(self.jump):.3g})"
        )


@dataclass(frozen=True, eq=False, repr=False)
class ConsistentInitialState:
    """Nearest consistent state and the jump from ``x0`` (see :func:`consistent_initial_state`).

    Attributes
    ----------
    x0 : (n,) ndarray
        The given state.
    nearest : (n,) ndarray
        The consistent state nearest to ``x0`` in the 2-norm.
    state_after : (n,) ndarray
        The state the response actually continues from when started at ``x(0-) = x0``
        (same slow part ``z1``; it differs from :attr:`nearest` in general).
    impulse : Impulse
        The jump from ``x0`` to :attr:`state_after` and its Dirac impulses (no rows when
        ``x0`` is consistent).
    consistent : bool
        Whether ``x0`` is consistent (to the threshold :attr:`tol`).
    distance : float
        ``||x0 - nearest||_2``.
    tol : float
        The consistency threshold on ``||state_after - x0||_2``.
    """

    x0: np.ndarray
    nearest: np.ndarray
    state_after: np.ndarray
    impulse: Impulse
    consistent: bool
    distance: float
    tol: float

    def __repr__(self):
        imp = self.impulse
        if imp.impulsive:
            terms = ", ".join(_delta_name(i) for i in range(imp.state_coefficients.shape[0]))
            impulse = f"impulse=[{terms}]"
        else:
            impulse = "no impulse"
        return (
            f"ConsistentInitialState(consistent={self.consistent}, "
            f"distance={self.distance:.3g}, |jump|={np.linalg.norm(imp.jump):.3g}, {impulse})"
        )


class DescriptorTimeResponseData(TimeResponseData):
    """``control.TimeResponseData`` of a descriptor system, with its impulses.

    The response of ``E x' = A x + B u`` is a distribution: a smooth part plus Dirac
    impulses ``sum_i c_i delta^(i)(t - tau)`` and jumps at isolated times.  Everything of
    ``control.TimeResponseData`` works (``.time``, ``.outputs``, ``.states``, ``.inputs``,
    signal-name indexing, ``t, y = response``, ``.plot()``, ``.to_pandas()``) and holds the
    *smooth part*; the impulses and jumps are in :attr:`impulses`.  The response functions
    of :mod:`descriptor.timeresp` build these objects; the constructor is public for code
    that assembles responses itself.

    Parameters
    ----------
    *args, **kwargs
        The arguments of ``control.TimeResponseData``: ``time``, ``outputs``, ``states``,
        ``inputs`` and the keywords (``issiso``, signal labels, ``title``, ``transpose``,
        ``return_x``, ``squeeze``, ``trace_labels``, ``trace_types``, ``sysname``, ...).
    impulses : sequence of Impulse, optional
        The jump records of the response (default none).

    Attributes
    ----------
    impulses : tuple of Impulse
        The jumps of the response with their Dirac impulses, sorted by trace and time: one
        record at ``T[0]`` when the initial state is inconsistent (or for an impulse
        input), one at every later sample where input derivatives jump in a way that
        creates Dirac impulses.  Jumps of the smooth part alone at later samples (index 2
        with foh inputs) are not recorded: ``.states`` holds the symmetric values (the
        mean of the left and right limits) there.  Coefficient
        arrays are not affected by ``squeeze`` or ``transpose``.

    Raises
    ------
    ArgumentError
        An element of ``impulses`` is not an :class:`Impulse`.
    ValueError
        Raised by ``control.TimeResponseData`` for arrays of inconsistent shapes.

    References
    ----------
    python-control documentation, ``control.TimeResponseData``.
    D. Cobb, "Controllability, observability, and duality in singular systems", IEEE
    Trans. Automat. Control 29 (1984) 1076-1082 (the distributional response).

    Examples
    --------
    The step response of ``G(s) = s`` is a Dirac impulse at 0 with a zero smooth part:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])
    >>> r = ds.step_response(G, [0.0, 0.5, 1.0])
    >>> isinstance(r, ds.DescriptorTimeResponseData), r.impulse_times.tolist()
    (True, [0.0])
    >>> t, y = r
    >>> y.tolist()
    [0.0, 0.0, 0.0]

    Built directly, from arrays and records:

    >>> d = ds.DescriptorTimeResponseData(r.time, r.outputs, issiso=True, impulses=r.impulses)
    >>> len(d.impulses), d.impulses[0].output_coefficients.tolist()
    (1, [[1.0]])
    """

    def __init__(self, *args, impulses=(), **kwargs):
        impulses = tuple(impulses)
        for imp in impulses:
            if not isinstance(imp, Impulse):
                raise ArgumentError(f"impulses must be Impulse records, got a {type(imp).__name__}")
        super().__init__(*args, **kwargs)
        self.impulses = impulses

    @property
    def impulse_times(self):
        """Sorted distinct times of the records in :attr:`impulses`."""
        return np.array(sorted({imp.time for imp in self.impulses}), dtype=float)

    def plot(self, *args, impulse_markers=True, **kwargs):
        """Plot as ``control.TimeResponseData.plot``, marking the output impulses.

        With the default layout (no ``transpose``, ``overlay_signals`` or
        ``overlay_traces``), a triangle marks each output with a nonzero Dirac part at the
        time of the impulse (pointing up or down with the sign of its leading
        coefficient); ``impulse_markers=False`` turns this off.
        """
        cplt = super().plot(*args, **kwargs)
        default_layout = not any(
            kwargs.get(key) for key in ("transpose", "overlay_signals", "overlay_traces")
        ) and kwargs.get("plot_outputs", True)
        if not (impulse_markers and default_layout and self.impulses):
            return cplt
        axes = np.atleast_2d(cplt.axes)
        y = self.y.reshape(self.noutputs, max(self.ntraces, 1), -1)
        labelled = False
        for imp in self.impulses:
            col = 0 if imp.trace is None else imp.trace
            k = int(np.argmin(np.abs(self.t - imp.time)))
            for i in range(min(self.noutputs, imp.output_coefficients.shape[1])):
                c = imp.output_coefficients[:, i]
                nz = np.flatnonzero(c)
                if not nz.size or i >= axes.shape[0] or col >= axes.shape[1]:
                    continue
                lead = c[nz[-1]]
                axes[i, col].plot(
                    [imp.time],
                    [y[i, col, k]],
                    linestyle="none",
                    color="tab:red",
                    marker="^" if lead > 0 else "v",
                    markersize=8,
                    zorder=5,
                    label=None if labelled else "impulse (see .impulses)",
                )
                labelled = True
        return cplt

    def __repr__(self):
        name = self.sysname or ""
        return (
            f"<DescriptorTimeResponseData {name}: {self.t.size} time points, "
            f"{self.noutputs} outputs, {max(self.ntraces, 1)} trace(s), "
            f"{len(self.impulses)} impulse record(s)>"
        )
