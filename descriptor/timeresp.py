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
  from the derivatives of the interpolated input.  Values at the sample times are right
  limits (at ``T[-1]``: the left limit).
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

import functools
import inspect
import warnings
from dataclasses import dataclass

import numpy as np
from control import StateSpace, TimeResponseData, TimeResponseList, TransferFunction, config

from . import _compat
from ._timeresp_impulses import (
    decouple,
    initial_jump,
    simulate_continuous,
    simulate_discrete,
)
from .exceptions import (
    ArgumentError,
    ComplexDataError,
    DescriptorWarning,
    DimensionError,
    InconsistentInitialStateError,
    InputDerivativeError,
    NonFiniteError,
    TimebaseError,
)
from .system import _as_descriptor

__all__ = [
    "Impulse",
    "ConsistentInitialState",
    "DescriptorTimeResponseData",
    "forced_response",
    "step_response",
    "impulse_response",
    "initial_response",
    "consistent_initial_state",
]

_INTERPOLATIONS = ("foh", "zoh", "hermite")
_FUTURE = ("hold", "zero")


# ------------------------------------------------------------------------------ results
def _frozen(a):
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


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


def _impulse(rec, trace=None, outputs=None):
    Y = rec.output_coefficients if outputs is None else rec.output_coefficients[:, outputs]
    return Impulse(
        time=float(rec.time),
        state_coefficients=_frozen(rec.state_coefficients),
        output_coefficients=_frozen(Y),
        state_before=_frozen(rec.state_before),
        state_after=_frozen(rec.state_after),
        trace=trace,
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
        with foh inputs) are not recorded: ``.states`` holds the right limits.  Coefficient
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


# ------------------------------------------------------------------------------ arguments
_ALIASES = {
    "T": ("timepts",),
    "U": ("inputs", "u"),
    "X0": ("initial_state", "x0"),
    "return_x": ("return_states",),
    "T_num": ("timepts_num",),
    "input": ("input_indices",),
    "output": ("output_indices",),
}


def _aliases(kwargs, current, defaults, fname):
    """Resolve python-control's long parameter names (``timepts=``, ...) into ``current``."""
    for key in list(kwargs):
        for short, longs in _ALIASES.items():
            if key in longs and short in current:
                if current[short] is not defaults[short] and not (
                    np.isscalar(current[short]) and current[short] == defaults[short]
                ):
                    raise TypeError(f"{fname}: {short} and {key} given together")
                current[short] = kwargs.pop(key)
                break
    if kwargs:
        raise TypeError(f"{fname}: unrecognized keyword(s): {', '.join(sorted(kwargs))}")
    return current


def _numeric(value, what):
    arr = np.asarray(value)
    if arr.dtype == object or arr.dtype.kind not in "biufc":
        raise ArgumentError(
            f"{what}: Wrong element data type: '{arr.dtype}'. Array elements must be numbers."
        )
    if arr.dtype.kind == "c":
        if np.any(arr.imag != 0):
            raise ComplexDataError(f"{what}: complex values; real data are required")
        arr = arr.real
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise NonFiniteError(f"{what}: contains NaN or Inf entries")
    return arr


def _shape_error(what, shape, legal):
    legal_str = " or ".join(str(s) for s in legal)
    return DimensionError(f"{what}Wrong shape (rows, columns): {shape}. Expected: {legal_str}.")


def _time_vector(T, transpose, *, continuous):
    """Validate ``T``: 1-D (or one row), finite, strictly increasing."""
    T = _numeric(T, "Parameter `T`")
    if transpose:
        T = T.T
    if T.ndim == 2 and T.shape[0] == 1:
        T = T[0]
    if T.ndim != 1:
        raise _shape_error("Parameter `T`: ", T.shape, [("any",), (1, "any")])
    if continuous and T.size < 2:
        raise ArgumentError(
            f"Parameter `T`: a continuous-time response needs at least 2 time points, got {T.size}"
        )
    if T.size == 0:
        raise ArgumentError("Parameter `T`: empty time vector")
    if T.size > 1 and not np.all(np.diff(T) > 0):
        k = int(np.flatnonzero(np.diff(T) <= 0)[0])
        raise ArgumentError(
            f"Parameter `T`: time values must be strictly increasing (T[{k}] = {T[k]:g}, "
            f"T[{k + 1}] = {T[k + 1]:g})"
        )
    return T


def _signal(U, m, nT, transpose, what="Parameter `U`: "):
    """Validate an input array: scalar, ``(nT,)`` / ``(1, nT)`` (m = 1) or ``(m, nT)``."""
    U = _numeric(U, what.rstrip(": "))
    if transpose:
        U = U.T
    if U.ndim == 0:
        return np.full((m, nT), float(U))
    legal = [(nT,), (1, nT)] if m == 1 else [(m, nT)]
    if U.shape not in legal:
        raise _shape_error(what, U.shape, legal)
    return U.reshape(m, nT)


def _initial_state(X0, n):
    X0 = _numeric(X0, "Parameter `X0`")
    if X0.ndim == 0:
        return np.full(n, float(X0))
    if X0.shape not in ((n,), (n, 1)):
        raise _shape_error("Parameter `X0`: ", X0.shape, [(n,), (n, 1)])
    return X0.reshape(n)


def _derivative_data(dU, m, nT, transpose):
    """``input_derivatives`` as an (r, m, nT) array."""
    if isinstance(dU, (list, tuple)):
        rows = [_signal(d, m, nT, transpose, "Parameter `input_derivatives`: ") for d in dU]
        return np.stack(rows) if rows else np.zeros((0, m, nT))
    arr = _numeric(dU, "Parameter `input_derivatives`")
    if transpose and arr.ndim >= 2:
        arr = np.swapaxes(arr, -1, -2)
    if m == 1 and arr.ndim == 2 and arr.shape[1] == nT:
        arr = arr[:, None, :]
    if arr.ndim != 3 or arr.shape[1:] != (m, nT):
        raise _shape_error(
            "Parameter `input_derivatives`: ", arr.shape, [("r", m, nT)] + ([("r", nT)] * (m == 1))
        )
    return arr


def _check_options(interpolation, input_derivatives, future_input):
    if interpolation not in _INTERPOLATIONS:
        raise ArgumentError(
            f"interpolation must be one of {_INTERPOLATIONS}, got {interpolation!r}"
        )
    if (interpolation == "hermite") != (input_derivatives is not None):
        raise ArgumentError(
            "input_derivatives goes with interpolation='hermite' (and it needs them): got "
            f"interpolation={interpolation!r} and input_derivatives "
            f"{'given' if input_derivatives is not None else 'not given'}"
        )
    if future_input not in _FUTURE:
        raise ArgumentError(f"future_input must be one of {_FUTURE}, got {future_input!r}")


def _selection(index, labels, kind):
    """``input``/``output`` selection: None, an int, a signal name or a one-element list."""
    if index is None:
        return None
    if isinstance(index, (list, tuple)):
        if len(index) != 1:
            raise ArgumentError(f"only one {kind} can be selected, got {index!r}")
        index = index[0]
    if isinstance(index, str):
        if index not in labels:
            raise ArgumentError(f"unknown {kind} name {index!r}; the {kind}s are {labels}")
        return labels.index(index)
    if isinstance(index, (int, np.integer)) and not isinstance(index, bool):
        if not 0 <= index < len(labels):
            raise ArgumentError(
                f"{kind} index {index} out of range for a system with {len(labels)} {kind}s"
            )
        return int(index)
    raise ArgumentError(f"{kind} must be an int or a signal name, got {index!r}")


def _slow_statespace(sys, dec):
    """The finite part as a ``control.StateSpace`` (for python-control's time heuristics)."""
    if dec.method == "identity":
        return StateSpace(sys.A, sys.B, sys.C, sys.D, sys.dt)
    D0 = sys.D + (dec.C @ dec.F[0] if dec.F else 0.0)
    return StateSpace(dec.J, dec.B1, dec.C @ dec.Q1, D0, sys.dt, remove_useless_states=False)


def _default_T(sys, dec, T, T_num, is_step):
    if T is None or np.asarray(T).size == 1:
        tfinal = None if T is None else float(np.asarray(T).reshape(-1)[0])
        if tfinal is not None and not (np.isfinite(tfinal) and tfinal > 0):
            raise ArgumentError(f"Parameter `T`: a final time must be positive, got {tfinal}")
        return _compat.default_time_vector(
            _slow_statespace(sys, dec), N=T_num, tfinal=tfinal, is_step=is_step
        )
    return T


def _discrete_grid(sys, T):
    """Check the discrete-time grid; return ``(T, sys_dt, inc)`` (``inc`` samples per step)."""
    T = _time_vector(T, False, continuous=False)
    if T.size == 1:
        return T, (1.0 if sys.dt in (True, None) else float(sys.dt)), 1
    dt = (T[-1] - T[0]) / (T.size - 1)
    if not np.allclose(np.diff(T), dt, rtol=1e-9, atol=0.0):
        raise ArgumentError("Parameter `T`: time values must be equally spaced.")
    if sys.dt is True or sys.dt is None:
        return T, dt, 1
    sdt = float(sys.dt)
    inc = dt / sdt
    if dt < sdt and not np.isclose(dt, sdt):
        raise TimebaseError(f"Time steps `T` ({dt:g}) must match sampling time ({sdt:g})")
    if not np.isclose(inc, round(inc)):
        raise TimebaseError(f"Time steps `T` ({dt:g}) must be multiples of sampling time ({sdt:g})")
    return T, sdt, int(round(inc))


# ------------------------------------------------------------------------------ engine
def _simulate(
    sys,
    dec,
    T,
    derivs,
    X0,
    *,
    interpolation,
    strict,
    consistency_tol,
    future_input,
    interpolate=False,
    z1_0=None,
):
    """Simulate traces; ``derivs`` (r+1, m, ntr, nT) at the points of ``T``, ``X0`` (n, ntr).

    Returns ``tout, X, Y, U_out, records`` with ``U_out`` the input at ``tout``.
    """
    if sys.isctime(strict=True) or sys.dt == 0:
        X, Y, recs = simulate_continuous(
            dec,
            T,
            derivs,
            X0,
            interpolation=interpolation,
            z1_0=z1_0,
            strict=strict,
            consistency_tol=consistency_tol,
        )
        return T, X, Y, derivs[0], recs
    # discrete time
    _, sdt, inc = _discrete_grid(sys, T)
    U = derivs[0]
    if inc > 1:
        tfine = T[0] + np.arange((T.size - 1) * inc + 1) * sdt
        Ufine = np.empty(U.shape[:2] + (tfine.size,))
        for i in range(U.shape[0]):
            for t in range(U.shape[1]):
                Ufine[i, t] = np.interp(tfine, T, U[i, t])
    else:
        tfine, Ufine = T, U
    X, Y, recs = simulate_discrete(
        dec,
        Ufine,
        X0,
        t0=float(T[0]),
        future=future_input,
        strict=strict,
        consistency_tol=consistency_tol,
    )
    if inc > 1 and not interpolate:
        return T, X[:, :, ::inc], Y[:, :, ::inc], U, recs
    return tfine, X, Y, Ufine, recs


def _prepare(sys, fname, atol, rtol):
    """The system as a DescriptorStateSpace and its slow/fast decoupling.

    A Weierstrass decoupling (index >= 2, the expensive case) is kept in the system's cache
    (its matrices are read-only), so that several responses of one system compute it once.
    """
    sys = _as_descriptor(sys, fname)
    cache = getattr(sys, "_cache", None)
    key = ("timeresp.decouple", atol, rtol)
    if isinstance(cache, dict) and key in cache:
        return sys, cache[key]
    A, B, C, D, E = (np.asarray(M) for M in (sys.A, sys.B, sys.C, sys.D, sys.E))
    dec = decouple(A, B, C, D, E, atol=atol, rtol=rtol)
    if isinstance(cache, dict) and dec.method == "weierstrass":
        cache[key] = dec
    return sys, dec


def _warn_tf_state(sysdata, X0):
    if isinstance(sysdata, TransferFunction) and np.any(np.asarray(X0) != 0):
        warnings.warn(
            "Non-zero initial condition given for transfer function system. Internal "
            "conversion to a descriptor realization used; may not be consistent with the "
            "given X0.",
            DescriptorWarning,
            stacklevel=3,
        )


def _each_system(is_step):
    """Decorator: a list or tuple of systems gives a ``control.TimeResponseList``.

    The response function runs once per system with the same arguments, as in
    python-control.  With ``is_step`` True or False (step, or impulse and initial
    responses), a default or final-time ``T`` is first made into one time vector common to
    all systems (:func:`_list_time_vector`); with None ``T`` is used as given
    (:func:`forced_response`).
    """

    def decorate(func):
        signature = inspect.signature(func)
        defaults = {
            name: par.default
            for name, par in signature.parameters.items()
            if par.default is not inspect.Parameter.empty
        }

        @functools.wraps(func)
        def response(sys, *args, **kwargs):
            if not isinstance(sys, (list, tuple)):
                return func(sys, *args, **kwargs)
            bound = signature.bind(sys, *args, **kwargs).arguments
            extra = dict(bound.pop("kwargs", {}))
            bound.pop("sys")
            call = _aliases(extra, {**defaults, **bound}, defaults, func.__name__)
            T = call["T"]
            if is_step is not None and (T is None or np.asarray(T).size == 1):
                call["T"] = _list_time_vector(
                    sys, T, call["T_num"], is_step, call["atol"], call["rtol"]
                )
            return TimeResponseList([func(s, **call) for s in sys])

        return response

    return decorate


# ------------------------------------------------------------------------------ public API
@_each_system(None)
def forced_response(
    sys,
    T=None,
    U=0.0,
    X0=0.0,
    *,
    transpose=False,
    interpolate=False,
    return_x=None,
    squeeze=None,
    interpolation="foh",
    input_derivatives=None,
    strict=False,
    future_input="hold",
    consistency_tol=None,
    atol=None,
    rtol=None,
    **kwargs,
):
    """Response of ``E x' = A x + B u, y = C x + D u`` to an input sampled at the times ``T``.

    ``forced_response(sys, T, U, X0)`` as python-control's, for ``E x' = A x + B u,
    y = C x + D u`` of any index (and its discrete-time counterpart).

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction, or a list
        The system (a transfer function, proper or improper, goes through ``dss(tf)``).  A
        list gives a ``control.TimeResponseList``.
    T (or timepts) : array_like
        Time points, strictly increasing (need not be equally spaced in continuous time;
        equally spaced steps share one matrix exponential).  Mandatory in continuous time;
        in discrete time ``len(U)`` steps of ``sys.dt`` when omitted.
    U (or inputs) : array_like or float, optional
        Input samples, ``(m, len(T))`` (``(len(T),)`` allowed for one input); a number is
        a constant input.  Default 0.
    X0 (or initial_state) : array_like or float, optional
        The state just before ``T[0]``, ``x(T[0]-)``.  Default 0.  An inconsistent ``X0``
        gives a jump at ``T[0]`` (with Dirac impulses when the index is >= 2).
    transpose : bool, optional
        Time along the first axis of ``T``, ``U`` and of the returned arrays
        (MATLAB / ``scipy.signal.lsim`` convention).
    interpolate : bool, optional
        Discrete time with steps of ``T`` a multiple of ``sys.dt``: return the response at
        every sampling instant (python-control's meaning).
    return_x (or return_states) : bool, optional
        ``t, y, x = response`` when True.  Default
        ``control.config.defaults['forced_response.return_x']``.
    squeeze : bool, optional
        As python-control.
    interpolation : {"foh", "zoh", "hermite"}, optional
        Continuous-time input model between the samples (see :mod:`descriptor.timeresp`);
        default "foh" (python-control's linear interpolation).
    input_derivatives : array_like, optional
        With ``interpolation="hermite"``: ``(r, m, len(T))`` (or ``(r, len(T))`` for one
        input, or a list of ``r`` arrays shaped like ``U``), the derivatives
        ``u', ..., u^(r)`` at the samples.
    strict : bool, optional
        Raise instead of carrying jumps and impulses (see Raises).  Default False.
    future_input : {"hold", "zero"}, optional
        Discrete time, index >= 2: the inputs after the last sample (the response is
        non-causal).  Default: the last sample held.
    consistency_tol : float, optional
        Absolute threshold on ``||x(T[0]+) - X0||_2`` below which ``X0`` counts as
        consistent.  Default ``rtol cond(Q) max(||X0||, ||x(T[0]+)||)`` with ``rtol`` the
        rank tolerance (``100 n eps`` by default) and ``cond(Q)`` the condition number of the
        decoupling transformation: the rounding level of ``x(T[0]+)``.
    atol, rtol : float, optional
        Tolerances of the rank decisions (see :mod:`descriptor.tolerance`).

    Returns
    -------
    DescriptorTimeResponseData
        ``.time``, ``.outputs`` (p x len(T)), ``.states`` (n x len(T)), ``.inputs``: the
        smooth part; ``.impulses``: the jumps and Dirac impulses (:class:`Impulse`).

    Raises
    ------
    SingularPencilError
        The pencil ``sE - A`` is singular (the message gives its normal rank).
    DimensionError
        ``T``, ``U``, ``X0`` or ``input_derivatives`` of the wrong shape.
    NonFiniteError, ComplexDataError, ArgumentError
        Non-finite, complex or non-numeric data; ``T`` not strictly increasing or too
        short; unknown options.
    TimebaseError
        Discrete time with steps of ``T`` that are not multiples of ``sys.dt``.
    InconsistentInitialStateError
        ``strict=True`` and ``X0`` inconsistent with the input at ``T[0]+``.
    InputDerivativeError
        ``strict=True`` and the interpolated input lacks a derivative the fast part needs
        (it would be a Dirac impulse at some sample): the message names the order.

    Notes
    -----
    Slow part: over a step ``h`` with input ``u(t_k + h tau) = sum_j a_j tau^j / j!``
    (``a_0 = U[k]``, ``a_1 = U[k+1] - U[k]`` for foh),
    ``z1(t_k + h) = Phi z1(t_k) + sum_j Gamma_j a_j`` where ``[Phi, Gamma_0, ...]`` is the
    first block row of ``expm([[hJ, hB1, 0], [0, 0, I], [0, 0, 0]])`` (Van Loan 1978); this is
    exact for the interpolated input and identical to python-control's algorithm when
    ``E = I``.  Fast part: ``x_f = -sum_k Q2 N^k B2 u^(k)`` with the one-sided derivatives
    of the interpolant.  For index <= 1 the decoupling is an orthogonal elimination
    (SVD of ``E``, one solve with the algebraic block); otherwise it is the Weierstrass form of
    :func:`descriptor.pencil.weierstrass`.

    Examples
    --------
    An index-3 chain ``N x' = x + B u`` with ``x3 = u``, ``x2 = u'``, ``x1 = u''``, driven by
    a ramp that stops at ``t = 2``:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> N = np.diag([1.0, 1.0], 1)
    >>> G = ds.dss(np.eye(3), [[0], [0], [-1]], [[1, 0, 0]], 0, N)
    >>> T = np.arange(5.0)
    >>> r = ds.forced_response(G, T, [0, 1, 2, 2, 2])
    >>> [(imp.time, imp.output_coefficients[:, 0].tolist()) for imp in r.impulses]
    [(0.0, [1.0]), (2.0, [-1.0])]
    >>> r.states[1].tolist()      # x2 = u' (right limits)
    [1.0, 1.0, 0.0, 0.0, 0.0]
    """
    cur = _aliases(
        kwargs,
        {"T": T, "U": U, "X0": X0, "return_x": return_x},
        {"T": None, "U": 0.0, "X0": 0.0, "return_x": None},
        "forced_response",
    )
    T, U, X0, return_x = cur["T"], cur["U"], cur["X0"], cur["return_x"]
    _check_options(interpolation, input_derivatives, future_input)
    sysdata = sys
    sys, dec = _prepare(sys, "forced_response", atol, rtol)
    _warn_tf_state(sysdata, X0)
    if return_x is None:
        return_x = config.defaults["forced_response.return_x"]
    n, m = sys.nstates, sys.ninputs
    continuous = sys.isctime(strict=True)
    if T is None:
        if continuous:
            raise ArgumentError("Parameter `T` is mandatory for continuous time systems.")
        Ua = np.asarray(U)
        if Ua.ndim == 0:
            raise ArgumentError(
                "Parameters `T` and `U` can't both be zero for discrete-time simulation"
            )
        nsteps = Ua.shape[0] if (Ua.ndim == 1 or transpose) else Ua.shape[1]
        dt = 1.0 if sys.dt in (True, None) else float(sys.dt)
        T = np.arange(nsteps) * dt
        transpose_T = False
    else:
        transpose_T = transpose
    T = _time_vector(T, transpose_T, continuous=continuous)
    if not continuous:
        _discrete_grid(sys, T)
    nT = T.size
    Uarr = _signal(U, m, nT, transpose)
    X0v = _initial_state(X0, n)
    if interpolation == "hermite":
        dU = _derivative_data(input_derivatives, m, nT, transpose)
        derivs = np.concatenate([Uarr[None], dU])[:, :, None, :]
    else:
        derivs = Uarr[None, :, None, :]
    if not continuous and interpolation == "hermite":
        raise ArgumentError("interpolation='hermite' applies to continuous-time systems only")
    tout, X, Y, Uout, recs = _simulate(
        sys,
        dec,
        T,
        derivs,
        X0v[:, None],
        interpolation=interpolation,
        strict=strict,
        consistency_tol=consistency_tol,
        future_input=future_input,
        interpolate=interpolate,
    )
    return DescriptorTimeResponseData(
        tout,
        Y[:, 0],
        X[:, 0],
        Uout[:, 0],
        issiso=sys.issiso(),
        output_labels=sys.output_labels,
        input_labels=sys.input_labels,
        state_labels=sys.state_labels,
        sysname=sys.name,
        plot_inputs=True,
        title="Forced response for " + sys.name,
        trace_types=["forced"],
        transpose=transpose,
        return_x=return_x,
        squeeze=squeeze,
        impulses=[_impulse(rec) for rec in recs],
    )


@_each_system(is_step=True)
def step_response(
    sys,
    T=None,
    X0=0.0,
    input=None,
    output=None,
    *,
    T_num=None,
    transpose=False,
    return_x=False,
    squeeze=None,
    strict=False,
    future_input="hold",
    consistency_tol=None,
    atol=None,
    rtol=None,
    **kwargs,
):
    """Step response of a descriptor system, impulses included.

    As python-control's ``step_response``: unit steps at ``T[0]`` applied to each input
    in turn (one trace per input), from ``x(T[0]-) = X0``.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction, or a list
    T (or timepts) : array_like or float, optional
        Time vector, or final time.  Default: python-control's heuristic applied to the
        finite (slow) part of the system.
    X0 (or initial_state) : array_like or float, optional
        ``x(T[0]-)``, default 0.
    input (or input_indices), output (or output_indices) : int or str, optional
        Simulate only this input / report only this output (index or signal name).
    T_num (or timepts_num) : int, optional
        Number of time points of the automatic time vector.
    transpose, return_x (or return_states), squeeze : optional
        As python-control.
    strict, future_input, consistency_tol, atol, rtol : optional
        As :func:`forced_response`.

    Returns
    -------
    DescriptorTimeResponseData
        ``.outputs`` of shape ``(p, m, len(T))`` (outputs x traces x time, squeezed for
        SISO), ``.states`` ``(n, m, len(T))``.  ``.impulses`` holds, per trace, the jump at
        ``T[0]`` (for index >= 2 the step makes ``-N^(i+1) B2`` appear as the coefficient of
        ``delta^(i)`` in ``z2``; the output gets the polynomial part of the transfer
        function: ``C2 N^(i+1) B2`` with a minus sign).

    Raises
    ------
    As :func:`forced_response`; ArgumentError for a bad ``input``/``output`` selection.

    Notes
    -----
    A unit step switched on at ``T[0]`` from the state ``X0`` is the input ``u = e_j``
    on ``(T[0], inf)``: the slow part ``z1`` is integrated exactly, the fast part is
    ``z2 = -B2 e_j`` after ``T[0]`` (all derivatives of the step vanish there), and the jump
    of ``z2`` from ``R X0`` to ``-B2 e_j`` at ``T[0]`` gives the impulsive part
    ``sum_i N^(i+1) dz delta^(i)`` (see :mod:`descriptor.timeresp`).

    References
    ----------
    python-control documentation, ``control.step_response`` (signature, MIMO layout).
    D. Cobb, "Controllability, observability, and duality in singular systems", IEEE
    Trans. Automat. Control 29 (1984) 1076-1082 (impulsive response to an inconsistent
    initial state).
    G. C. Verghese, B. C. Levy and T. Kailath, "A generalized state-space for singular
    systems", IEEE Trans. Automat. Control 26 (1981) 811-831.

    Examples
    --------
    The step response of ``G(s) = s`` (``E = [[0, 1], [0, 0]]``) is a Dirac impulse:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(np.eye(2), [[0], [-1]], [[1, 0]], 0, [[0, 1], [0, 0]])
    >>> r = ds.step_response(G, np.linspace(0, 1, 11))
    >>> float(np.abs(r.outputs).max()), r.impulses[0].output_coefficients.tolist()
    (0.0, [[1.0]])
    """
    cur = _aliases(
        kwargs,
        {"T": T, "X0": X0, "input": input, "output": output, "T_num": T_num, "return_x": return_x},
        {"T": None, "X0": 0.0, "input": None, "output": None, "T_num": None, "return_x": False},
        "step_response",
    )
    T, X0, input, output = cur["T"], cur["X0"], cur["input"], cur["output"]
    T_num, return_x = cur["T_num"], cur["return_x"]
    sysdata = sys
    sys, dec = _prepare(sys, "step_response", atol, rtol)
    _warn_tf_state(sysdata, X0)
    return _io_response(
        sys,
        dec,
        "step",
        T,
        X0,
        input,
        output,
        T_num,
        transpose,
        return_x,
        squeeze,
        strict,
        future_input,
        consistency_tol,
    )


@_each_system(is_step=False)
def impulse_response(
    sys,
    T=None,
    input=None,
    output=None,
    *,
    T_num=None,
    transpose=False,
    return_x=False,
    squeeze=None,
    future_input="hold",
    atol=None,
    rtol=None,
    **kwargs,
):
    """Impulse response of a descriptor system, the Dirac part included.

    As python-control's ``impulse_response``: a unit impulse ``delta(t - T[0])`` on each
    input in turn, zero initial state (discrete time: a pulse of area 1, ``1/dt`` at the
    first sample).

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction, or a list
    T (or timepts) : array_like or float, optional
        Time vector or final time (default: python-control's heuristic on the finite part).
    input (or input_indices), output (or output_indices) : int or str, optional
    T_num, transpose, return_x, squeeze : optional
        As python-control.
    future_input, atol, rtol : optional
        As :func:`forced_response`.

    Returns
    -------
    DescriptorTimeResponseData
        The smooth part ``C1 exp(J t) B1`` in ``.outputs`` (what python-control returns for
        ``E = I``), and in ``.impulses`` one record per trace at ``T[0]`` whose output
        coefficients are ``D - C2 B2`` for ``delta`` and ``-C2 N^k B2`` for ``delta^(k)``:
        the feedthrough and the polynomial part of the transfer function, which
        python-control drops (with a warning) for ``D != 0``.

    Raises
    ------
    ArgumentError
        A bad ``input``/``output`` selection, an unsupported system type, ``T`` not
        strictly increasing, too short or a non-positive final time, unknown keywords
        (``TypeError`` for keywords that are not parameters).
    NonFiniteError, ComplexDataError, DimensionError
        ``T`` with NaN/Inf, complex entries or more than one row.
    TimebaseError
        Discrete time with steps of ``T`` that are not multiples of ``sys.dt``.
    SingularPencilError
        The pencil ``sE - A`` is singular at the given tolerances.

    Notes
    -----
    In continuous time ``u = e_j delta(t - T[0])`` gives the state
    ``x = Q1 exp(J (t - T[0])) B1 e_j`` for ``t > T[0]`` (the slow part jumps by ``B1 e_j``)
    plus ``sum_k F_k e_j delta^(k)(t - T[0])`` with ``F_k = -Q2 N^k B2`` (the fast part
    driven by the impulse and its derivatives); the output adds ``D e_j delta``.

    References
    ----------
    python-control documentation, ``control.impulse_response``.
    G. C. Verghese, B. C. Levy and T. Kailath, "A generalized state-space for singular
    systems", IEEE Trans. Automat. Control 26 (1981) 811-831 (impulsive modes).
    L. Dai, *Singular Control Systems*, LNCIS 118, Springer (1989).

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> s = ct.tf('s')
    >>> r = ds.impulse_response((s**2 + 1) / (s + 1), [0.0, 0.5, 1.0])
    >>> r.impulses[0].output_coefficients.round(12).tolist()   # s - 1 + 2/(s + 1)
    [[-1.0], [1.0]]
    >>> bool(abs(r.outputs[0] - 2.0) < 1e-12)
    True
    """
    cur = _aliases(
        kwargs,
        {"T": T, "input": input, "output": output, "T_num": T_num, "return_x": return_x},
        {"T": None, "input": None, "output": None, "T_num": None, "return_x": False},
        "impulse_response",
    )
    T, input, output, T_num, return_x = (
        cur[k] for k in ("T", "input", "output", "T_num", "return_x")
    )
    sys, dec = _prepare(sys, "impulse_response", atol, rtol)
    return _io_response(
        sys,
        dec,
        "impulse",
        T,
        0.0,
        input,
        output,
        T_num,
        transpose,
        return_x,
        squeeze,
        False,
        future_input,
        None,
    )


@_each_system(is_step=False)
def initial_response(
    sys,
    T=None,
    X0=0.0,
    output=None,
    *,
    T_num=None,
    transpose=False,
    return_x=False,
    squeeze=None,
    strict=False,
    future_input="hold",
    consistency_tol=None,
    atol=None,
    rtol=None,
    **kwargs,
):
    """Free response of a descriptor system from ``x(T[0]-) = X0``, impulses included.

    As python-control's ``initial_response`` (zero input).  The part of ``X0`` that violates
    the algebraic equations is removed by a jump at ``T[0]``, with Dirac impulses for
    index >= 2 (``.impulses``).

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction, or a list
    T (or timepts) : array_like or float, optional
    X0 (or initial_state) : array_like or float, optional
    output (or output_indices) : int or str, optional
    T_num, transpose, return_x, squeeze : optional
        As python-control.
    strict, future_input, consistency_tol, atol, rtol : optional
        As :func:`forced_response`.

    Returns
    -------
    DescriptorTimeResponseData
        Without inputs.

    Raises
    ------
    InconsistentInitialStateError
        ``strict=True`` and ``X0`` violates the algebraic equations.
    DimensionError
        ``X0`` of the wrong size, ``T`` with more than one row.
    ArgumentError
        A bad ``output`` selection, an unsupported system type, ``T`` not strictly
        increasing, too short or a non-positive final time (``TypeError`` for keywords
        that are not parameters).
    NonFiniteError, ComplexDataError
        ``T`` or ``X0`` with NaN/Inf or complex entries.
    TimebaseError
        Discrete time with steps of ``T`` that are not multiples of ``sys.dt``.
    SingularPencilError
        The pencil ``sE - A`` is singular at the given tolerances.

    Notes
    -----
    With zero input the consistent states are ``range(Q1)``; from ``x(T[0]-) = X0`` the
    response continues from ``x(T[0]+) = Q1 L X0`` (``z1 = L X0`` is continuous) with the
    impulsive part ``-sum_i Q2 N^(i+1) R X0 delta^(i)(t - T[0])`` (Cobb 1984), and the
    smooth part ``Q1 exp(J (t - T[0])) L X0``.

    References
    ----------
    python-control documentation, ``control.initial_response``.
    D. Cobb, "Controllability, observability, and duality in singular systems", IEEE
    Trans. Automat. Control 29 (1984) 1076-1082.

    Examples
    --------
    ``x2' = x1, 0 = x2`` (index 2) from ``x(0-) = (0, 1)``: ``x2`` drops to 0 and
    ``x1 = x2'`` contains ``-delta``:

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(np.eye(2), [[0], [0]], [[1, 0]], 0, [[0, 1], [0, 0]])
    >>> imp = ds.initial_response(G, [0.0, 1.0], X0=[0, 1]).impulses[0]
    >>> imp.state_coefficients.tolist(), imp.state_after.tolist()
    ([[-1.0, 0.0]], [0.0, 0.0])
    """
    cur = _aliases(
        kwargs,
        {"T": T, "X0": X0, "output": output, "T_num": T_num, "return_x": return_x},
        {"T": None, "X0": 0.0, "output": None, "T_num": None, "return_x": False},
        "initial_response",
    )
    T, X0, output, T_num, return_x = (cur[k] for k in ("T", "X0", "output", "T_num", "return_x"))
    sysdata = sys
    sys, dec = _prepare(sys, "initial_response", atol, rtol)
    _warn_tf_state(sysdata, X0)
    T = _default_T(sys, dec, T, T_num, is_step=False)
    continuous = sys.isctime(strict=True)
    T = _time_vector(T, False, continuous=continuous)
    out = _selection(output, sys.output_labels, "output")
    X0v = _initial_state(X0, sys.nstates)
    derivs = np.zeros((1, sys.ninputs, 1, T.size))
    tout, X, Y, _, recs = _simulate(
        sys,
        dec,
        T,
        derivs,
        X0v[:, None],
        interpolation="foh",
        strict=strict,
        consistency_tol=consistency_tol,
        future_input=future_input,
    )
    Y = Y[:, 0] if out is None else Y[out, 0]
    return DescriptorTimeResponseData(
        tout,
        Y,
        X[:, 0],
        None,
        issiso=sys.issiso() or out is not None,
        output_labels=sys.output_labels if out is None else sys.output_labels[out],
        input_labels=None,
        state_labels=sys.state_labels,
        sysname=sys.name,
        title="Initial response for " + sys.name,
        trace_types=["initial"],
        transpose=transpose,
        return_x=return_x,
        squeeze=squeeze,
        impulses=[_impulse(rec, None, None if out is None else [out]) for rec in recs],
    )


def _list_time_vector(systems, T, T_num, is_step, atol, rtol):
    """python-control's rule for a list of systems: the longest horizon, the most points."""
    tfinal = N = 0
    for s in systems:
        s2, dec = _prepare(s, "time response", atol, rtol)
        t = _default_T(s2, dec, T, T_num, is_step)
        tfinal, N = max(tfinal, t[-1]), max(N, t.size)
    return np.linspace(0, tfinal, N, endpoint=True)


def _io_response(
    sys,
    dec,
    kind,
    T,
    X0,
    input,
    output,
    T_num,
    transpose,
    return_x,
    squeeze,
    strict,
    future_input,
    consistency_tol,
):
    """Step or impulse response, one trace per selected input (all traces at once)."""
    T = _default_T(sys, dec, T, T_num, is_step=kind == "step")
    continuous = sys.isctime(strict=True)
    T = _time_vector(T, False, continuous=continuous)
    n, m = sys.nstates, sys.ninputs
    inp = _selection(input, sys.input_labels, "input")
    out = _selection(output, sys.output_labels, "output")
    X0v = _initial_state(X0, n)
    traces = list(range(m)) if inp is None else [inp]
    ntr, nT = len(traces), T.size
    derivs = np.zeros((1, m, ntr, nT))
    z1_0 = None
    if kind == "step":
        for t, i in enumerate(traces):
            derivs[0, i, t, :] = 1.0
    elif continuous:
        z1_0 = dec.B1[:, traces] + (dec.L @ X0v)[:, None]
    else:
        dt = 1.0 if sys.dt in (True, None) else float(sys.dt)
        for t, i in enumerate(traces):
            derivs[0, i, t, 0] = 1.0 / dt
    tout, X, Y, U, recs = _simulate(
        sys,
        dec,
        T,
        derivs,
        np.repeat(X0v[:, None], ntr, axis=1),
        interpolation="foh",
        strict=strict,
        consistency_tol=consistency_tol,
        future_input=future_input,
        z1_0=z1_0,
    )
    outs = None if out is None else [out]
    impulses = [_impulse(rec, rec.trace, outs) for rec in recs]
    if kind == "impulse" and continuous:
        impulses = [
            _dirac_input_record(sys, dec, i, t, float(T[0]), X0v, X[:, t, 0], outs)
            for t, i in enumerate(traces)
        ] + impulses
        impulses.sort(key=lambda imp: (imp.trace, imp.time))
    yout = Y if out is None else Y[[out]]
    if kind == "step":
        uout = U if inp is None else U[[inp]]
    else:
        uout = np.full((ntr if inp is None else 1, ntr, tout.size), None)
    issiso = sys.issiso() or (inp is not None and out is not None)
    title = ("Step response for " if kind == "step" else "Impulse response for ") + sys.name
    return DescriptorTimeResponseData(
        tout,
        yout,
        X,
        uout,
        issiso=issiso,
        output_labels=sys.output_labels if out is None else sys.output_labels[out],
        input_labels=sys.input_labels if inp is None else sys.input_labels[inp],
        state_labels=sys.state_labels,
        title=title,
        transpose=transpose,
        return_x=return_x,
        squeeze=squeeze,
        sysname=sys.name,
        trace_labels=[f"From {sys.input_labels[i]}" for i in traces],
        trace_types=[kind] * ntr,
        plot_inputs=False,
        impulses=impulses,
    )


def _dirac_input_record(sys, dec, i, trace, t0, X0v, x_after, outs):
    """The record of ``u = e_i delta``: ``x`` gets ``F_j e_i delta^(j)``, ``y`` also ``D e_i``."""
    k = dec.input_order
    Xc = np.array([dec.F[j][:, i] for j in range(k)]).reshape(k, dec.n)
    Yc = np.array([dec.G[j][:, i] for j in range(k)]).reshape(k, sys.noutputs)
    Yc[0] += sys.D[:, i]
    while Xc.shape[0] and not np.any(Xc[-1]) and not np.any(Yc[-1]):
        Xc, Yc = Xc[:-1], Yc[:-1]
    if outs is not None:
        Yc = Yc[:, outs]
    return Impulse(
        time=t0,
        state_coefficients=_frozen(Xc),
        output_coefficients=_frozen(Yc),
        state_before=_frozen(X0v),
        state_after=_frozen(x_after),
        trace=trace,
    )


def consistent_initial_state(
    sys, x0, u0=None, *, du0=None, strict=False, consistency_tol=None, atol=None, rtol=None
):
    """The consistent initial state nearest to ``x0``, and the jump that ``x0`` implies.

    A state is *consistent* with an input at ``0+`` when the response starting there has no
    jump: ``R x = z2(0+) = -sum_j N^j B2 u^(j)(0+)`` (the fast coordinates fixed by the
    input and its derivatives).  The consistent states form the affine set
    ``x_p + range(Q1)``, with ``x_p = -sum_j Q2 N^j B2 u^(j)(0+)`` and ``range(Q1)`` the
    right deflating subspace of the finite eigenvalues.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
    x0 : (n,) array_like
        The given state, ``x(0-)``.
    u0 : (m,) array_like, optional
        ``u(0+)`` (default 0).  Discrete time: ``u[0]``.
    du0 : (k, m) array_like, optional
        ``u'(0+), ..., u^(k)(0+)`` (one row per order; a 1-D array for one input is one
        row per order).  Default: the input is constant right after 0 (all derivatives
        zero).  Discrete time: the next samples ``u[1], ..., u[k]``.
    strict : bool, optional
        Raise :class:`~descriptor.exceptions.InconsistentInitialStateError` when ``x0`` is
        not consistent.
    consistency_tol : float, optional
        Threshold on ``||x(0+) - x0||_2`` (see :func:`forced_response`).
    atol, rtol : float, optional
        Tolerances of the rank decisions of the slow/fast decoupling (one threshold for
        the pencil, see :mod:`descriptor.tolerance`).

    Returns
    -------
    ConsistentInitialState
        ``nearest`` (the orthogonal projection of ``x0`` on the consistent set),
        ``state_after`` (the state actually reached from ``x(0-) = x0``: same slow part,
        an oblique projection), ``impulse`` (the jump with its Dirac coefficients),
        ``consistent``, ``distance``.

    Raises
    ------
    InconsistentInitialStateError
        ``strict=True`` and ``x0`` not consistent.
    InputDerivativeError
        ``du0`` given with fewer orders than the fast part of the system needs.
    DimensionError
        ``x0``, ``u0`` or ``du0`` of the wrong size.

    Notes
    -----
    ``nearest = x_p + W W^T (x0 - x_p)`` with ``W`` an orthonormal basis of ``range(Q1)``
    (the first columns of the orthogonal ``Z`` of :func:`descriptor.pencil.finite_infinite_split`
    or a QR factorization for index <= 1).  ``state_after = Q1 L x0 + x_p`` (``z1 = L x0``
    is continuous); the Dirac coefficients are ``Q2 N^(i+1) (z2(0+) - R x0)`` (Cobb 1984).

    Examples
    --------
    ``x1' = -x1 + u, 0 = x1 - x2`` (index 1): consistent states have ``x2 = x1``.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss([[-1, 0], [1, -1]], [[1], [0]], [[0, 1]], 0, [[1, 0], [0, 0]])
    >>> c = ds.consistent_initial_state(G, [1.0, 0.0])
    >>> c.consistent, c.nearest.round(12).tolist(), c.state_after.round(12).tolist()
    (False, [0.5, 0.5], [1.0, 1.0])
    """
    sys, dec = _prepare(sys, "consistent_initial_state", atol, rtol)
    n, m = sys.nstates, sys.ninputs
    x0 = _initial_state(x0, n)
    u0v = np.zeros(m) if u0 is None else _numeric(u0, "u0").reshape(-1)
    if u0v.size != m:
        raise DimensionError(f"u0 must have {m} entries (one per input), got {u0v.size}")
    rows = []
    if du0 is not None:
        d = _numeric(du0, "du0")
        if d.ndim <= 1 and m == 1:
            d = d.reshape(-1, 1)
        elif d.ndim == 1:
            d = d.reshape(1, -1)
        if d.ndim != 2 or d.shape[1] != m:
            raise DimensionError(
                f"du0 must have shape (k, {m}) (one row per derivative order), got {d.shape}"
            )
        rows = list(d)
        need = dec.input_order - 1
        missing = [j for j in range(len(rows) + 1, need + 1) if np.any(dec.F[j])]
        if missing:
            what = "sample u[{}]" if not sys.isctime(strict=True) else "derivative of order {}"
            raise InputDerivativeError(
                f"the fast part of the system (index {dec.index}) depends on the input "
                f"{what.format(missing[0])} (N^{missing[0]} B_f != 0), but du0 gives only "
                f"{len(rows)} order(s); give du0 with {need} rows"
            )
    derivs = [u0v] + rows
    continuous = sys.isctime(strict=True)
    x_after, Xc, Yc, jumped, xtol = initial_jump(
        dec, x0, derivs, consistency_tol=consistency_tol, continuous=continuous
    )
    xp = np.zeros(n)
    for j, dj in enumerate(derivs[: dec.input_order]):
        xp += dec.F[j] @ dj
    W = dec.finite_basis()
    nearest = xp + W @ (W.T @ (x0 - xp))
    distance = float(np.linalg.norm(x0 - nearest))
    if strict and jumped:
        raise InconsistentInitialStateError(
            f"x0 is not consistent with the input at 0+: its distance to the consistent "
            f"states is {distance:.3g} (threshold on the jump {xtol:.3g}); the nearest "
            "consistent state is the attribute .nearest of the non-strict result"
        )
    imp = Impulse(
        time=0.0,
        state_coefficients=_frozen(Xc),
        output_coefficients=_frozen(Yc),
        state_before=_frozen(x0),
        state_after=_frozen(x_after if jumped else x0),
    )
    return ConsistentInitialState(
        x0=_frozen(x0),
        nearest=_frozen(nearest),
        state_after=_frozen(x_after),
        impulse=imp,
        consistent=not jumped,
        distance=distance,
        tol=float(xtol),
    )
