"""Checks of the arguments of the time responses (python-control's names, shapes and
errors): time vectors, input and state arrays, options, signal selection."""

import numpy as np

from ..exceptions import (
    ArgumentError,
    ComplexDataError,
    DimensionError,
    NonFiniteError,
    TimebaseError,
)

__all__ = [
    "aliases",
    "numeric",
    "time_vector",
    "signal",
    "initial_state",
    "derivative_data",
    "check_options",
    "selection",
    "discrete_grid",
]

_INTERPOLATIONS = ("foh", "zoh", "hermite")
_FUTURE = ("hold", "zero")
_ALIASES = {
    "T": ("timepts",),
    "U": ("inputs", "u"),
    "X0": ("initial_state", "x0"),
    "return_x": ("return_states",),
    "T_num": ("timepts_num",),
    "input": ("input_indices",),
    "output": ("output_indices",),
}


def aliases(kwargs, current, defaults, fname):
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


def numeric(value, what):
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


def time_vector(T, transpose, *, continuous):
    """Validate ``T``: 1-D (or one row), finite, strictly increasing."""
    T = numeric(T, "Parameter `T`")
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


def signal(U, m, nT, transpose, what="Parameter `U`: "):
    """Validate an input array: scalar, ``(nT,)`` / ``(1, nT)`` (m = 1) or ``(m, nT)``."""
    U = numeric(U, what.rstrip(": "))
    if transpose:
        U = U.T
    if U.ndim == 0:
        return np.full((m, nT), float(U))
    legal = [(nT,), (1, nT)] if m == 1 else [(m, nT)]
    if U.shape not in legal:
        raise _shape_error(what, U.shape, legal)
    return U.reshape(m, nT)


def initial_state(X0, n):
    X0 = numeric(X0, "Parameter `X0`")
    if X0.ndim == 0:
        return np.full(n, float(X0))
    if X0.shape not in ((n,), (n, 1)):
        raise _shape_error("Parameter `X0`: ", X0.shape, [(n,), (n, 1)])
    return X0.reshape(n)


def derivative_data(dU, m, nT, transpose):
    """``input_derivatives`` as an (r, m, nT) array."""
    if isinstance(dU, (list, tuple)):
        rows = [signal(d, m, nT, transpose, "Parameter `input_derivatives`: ") for d in dU]
        return np.stack(rows) if rows else np.zeros((0, m, nT))
    arr = numeric(dU, "Parameter `input_derivatives`")
    if transpose and arr.ndim >= 2:
        arr = np.swapaxes(arr, -1, -2)
    if m == 1 and arr.ndim == 2 and arr.shape[1] == nT:
        arr = arr[:, None, :]
    if arr.ndim != 3 or arr.shape[1:] != (m, nT):
        raise _shape_error(
            "Parameter `input_derivatives`: ", arr.shape, [("r", m, nT)] + ([("r", nT)] * (m == 1))
        )
    return arr


def estimated_derivatives(T, U, r):
    """Derivatives ``u', ..., u^(r)`` of the sampled input ``U`` (m, nT) at the times ``T``.

    Each order is the second-order finite difference of the previous one
    (``numpy.gradient`` with one-sided second-order differences at the ends, any spacing of
    ``T``; first-order differences when there are only two samples), so the first derivative
    of a sampled smooth input is accurate to ``O(h^2)``.  Returns an (r, m, nT) array.
    """
    edge = 2 if T.size >= 3 else 1
    out = np.empty((r,) + U.shape)
    d = U
    for k in range(r):
        d = np.gradient(d, T, axis=-1, edge_order=edge)
        out[k] = d
    return out


def check_options(interpolation, input_derivatives, future_input):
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
    if isinstance(input_derivatives, str) and input_derivatives != "estimate":
        raise ArgumentError(
            "input_derivatives must be an array of derivatives or 'estimate', got "
            f"{input_derivatives!r}"
        )
    if future_input not in _FUTURE:
        raise ArgumentError(f"future_input must be one of {_FUTURE}, got {future_input!r}")


def selection(index, labels, kind):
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


def discrete_grid(sys, T):
    """Check the discrete-time grid; return ``(T, sys_dt, inc)`` (``inc`` samples per step)."""
    T = time_vector(T, False, continuous=False)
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
