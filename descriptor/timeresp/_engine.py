"""The engine shared by the response functions: the slow/fast decoupling of a system (cached),
the simulation of traces on a time grid, default time vectors, lists of systems."""

import functools
import inspect
import warnings

import numpy as np
from control import StateSpace, TimeResponseList, TransferFunction

from .. import _compat
from .._coerce import as_descriptor
from ..exceptions import ArgumentError, DescriptorWarning
from ._arguments import aliases, discrete_grid
from ._decoupling import decouple
from ._simulation import simulate_continuous, simulate_discrete
from .results import Impulse

__all__ = [
    "frozen",
    "impulse_from_record",
    "default_T",
    "simulate",
    "prepare",
    "warn_tf_state",
    "each_system",
]


def frozen(a):
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def impulse_from_record(rec, trace=None, outputs=None):
    Y = rec.output_coefficients if outputs is None else rec.output_coefficients[:, outputs]
    return Impulse(
        time=float(rec.time),
        state_coefficients=frozen(rec.state_coefficients),
        output_coefficients=frozen(Y),
        state_before=frozen(rec.state_before),
        state_after=frozen(rec.state_after),
        trace=trace,
    )


def _slow_statespace(sys, dec):
    """The finite part as a ``control.StateSpace`` (for python-control's time heuristics)."""
    if dec.method == "identity":
        return StateSpace(sys.A, sys.B, sys.C, sys.D, sys.dt)
    D0 = sys.D + (dec.C @ dec.F[0] if dec.F else 0.0)
    return StateSpace(dec.J, dec.B1, dec.C @ dec.Q1, D0, sys.dt, remove_useless_states=False)


def default_T(sys, dec, T, T_num, is_step):
    if T is None or np.asarray(T).size == 1:
        tfinal = None if T is None else float(np.asarray(T).reshape(-1)[0])
        if tfinal is not None and not (np.isfinite(tfinal) and tfinal > 0):
            raise ArgumentError(f"Parameter `T`: a final time must be positive, got {tfinal}")
        return _compat.default_time_vector(
            _slow_statespace(sys, dec), N=T_num, tfinal=tfinal, is_step=is_step
        )
    return T


def simulate(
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
    _, sdt, inc = discrete_grid(sys, T)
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


def prepare(sys, fname, atol, rtol):
    """The system as a DescriptorStateSpace and its slow/fast decoupling.

    A Weierstrass decoupling (index >= 2, the expensive case) is kept in the system's cache
    (its matrices are read-only), so that several responses of one system compute it once.
    """
    sys = as_descriptor(sys, fname)
    cache = getattr(sys, "_cache", None)
    key = ("timeresp.decouple", atol, rtol)
    if isinstance(cache, dict) and key in cache:
        return sys, cache[key]
    A, B, C, D, E = (np.asarray(M) for M in (sys.A, sys.B, sys.C, sys.D, sys.E))
    dec = decouple(A, B, C, D, E, atol=atol, rtol=rtol)
    if isinstance(cache, dict) and dec.method == "weierstrass":
        cache[key] = dec
    return sys, dec


def warn_tf_state(sysdata, X0):
    if isinstance(sysdata, TransferFunction) and np.any(np.asarray(X0) != 0):
        warnings.warn(
            "Non-zero initial condition given for transfer function system. Internal "
            "conversion to a descriptor realization used; may not be consistent with the "
            "given X0.",
            DescriptorWarning,
            stacklevel=3,
        )


def each_system(is_step):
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
            call = aliases(extra, {**defaults, **bound}, defaults, func.__name__)
            T = call["T"]
            if is_step is not None and (T is None or np.asarray(T).size == 1):
                call["T"] = _list_time_vector(
                    sys, T, call["T_num"], is_step, call["atol"], call["rtol"]
                )
            return TimeResponseList([func(s, **call) for s in sys])

        return response

    return decorate


def _list_time_vector(systems, T, T_num, is_step, atol, rtol):
    """python-control's rule for a list of systems: the longest horizon, the most points."""
    tfinal = N = 0
    for s in systems:
        s2, dec = prepare(s, "time response", atol, rtol)
        t = default_T(s2, dec, T, T_num, is_step)
        tfinal, N = max(tfinal, t[-1]), max(N, t.size)
    return np.linspace(0, tfinal, N, endpoint=True)
