"""The responses :func:`forced_response`, :func:`step_response`, :func:`impulse_response` and
:func:`initial_response` (python-control's signatures; the method is described in
:mod:`descriptor.timeresp`)."""

import numpy as np
from control import config

from ..exceptions import ArgumentError
from ._arguments import (
    aliases,
    check_options,
    derivative_data,
    discrete_grid,
    estimated_derivatives,
    initial_state,
    selection,
    signal,
    time_vector,
)
from ._engine import (
    default_T,
    each_system,
    frozen,
    impulse_from_record,
    prepare,
    simulate,
    warn_tf_state,
)
from .results import DescriptorTimeResponseData, Impulse

__all__ = ["forced_response", "step_response", "impulse_response", "initial_response"]


@each_system(None)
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
    input_derivatives : array_like or "estimate", optional
        With ``interpolation="hermite"``: ``(r, m, len(T))`` (or ``(r, len(T))`` for one
        input, or a list of ``r`` arrays shaped like ``U``), the derivatives
        ``u', ..., u^(r)`` at the samples; or ``"estimate"``: the derivatives of orders
        ``1 .. max(index - 1, 1)`` (all that the fast part needs) estimated from the samples
        by repeated second-order finite differences (``numpy.gradient``, one-sided at the
        ends; ``O(h^2)`` everywhere for ``u'``, at the interior samples for higher orders).
        This is the model to use for a *sampled smooth input* of a system of index
        ``>= 3``: with the default ``"foh"`` its fast part has Dirac impulses at every sample
        where the slope changes, with ``"estimate"`` no interior impulse arises.  For the
        first derivative (``G = s``) both are second order at the interior samples, where
        foh takes the symmetric value of ``u'`` (the central difference); foh is one-sided,
        first order, at ``T[-1]``.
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
    >>> r.states[1].tolist()      # x2 = u' (the mean of both slopes at t = 2)
    [1.0, 1.0, 0.5, 0.0, 0.0]
    """
    cur = aliases(
        kwargs,
        {"T": T, "U": U, "X0": X0, "return_x": return_x},
        {"T": None, "U": 0.0, "X0": 0.0, "return_x": None},
        "forced_response",
    )
    T, U, X0, return_x = cur["T"], cur["U"], cur["X0"], cur["return_x"]
    check_options(interpolation, input_derivatives, future_input)
    sysdata = sys
    sys, dec = prepare(sys, "forced_response", atol, rtol)
    warn_tf_state(sysdata, X0)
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
    T = time_vector(T, transpose_T, continuous=continuous)
    if not continuous:
        discrete_grid(sys, T)
    nT = T.size
    Uarr = signal(U, m, nT, transpose)
    X0v = initial_state(X0, n)
    if interpolation == "hermite":
        if isinstance(input_derivatives, str):  # "estimate" (checked by check_options)
            dU = estimated_derivatives(T, Uarr, max(dec.input_order - 1, 1))
        else:
            dU = derivative_data(input_derivatives, m, nT, transpose)
        derivs = np.concatenate([Uarr[None], dU])[:, :, None, :]
    else:
        derivs = Uarr[None, :, None, :]
    if not continuous and interpolation == "hermite":
        raise ArgumentError("interpolation='hermite' applies to continuous-time systems only")
    tout, X, Y, Uout, recs = simulate(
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
        impulses=[impulse_from_record(rec) for rec in recs],
    )


@each_system(is_step=True)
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
    cur = aliases(
        kwargs,
        {"T": T, "X0": X0, "input": input, "output": output, "T_num": T_num, "return_x": return_x},
        {"T": None, "X0": 0.0, "input": None, "output": None, "T_num": None, "return_x": False},
        "step_response",
    )
    T, X0, input, output = cur["T"], cur["X0"], cur["input"], cur["output"]
    T_num, return_x = cur["T_num"], cur["return_x"]
    sysdata = sys
    sys, dec = prepare(sys, "step_response", atol, rtol)
    warn_tf_state(sysdata, X0)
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


@each_system(is_step=False)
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
    cur = aliases(
        kwargs,
        {"T": T, "input": input, "output": output, "T_num": T_num, "return_x": return_x},
        {"T": None, "input": None, "output": None, "T_num": None, "return_x": False},
        "impulse_response",
    )
    T, input, output, T_num, return_x = (
        cur[k] for k in ("T", "input", "output", "T_num", "return_x")
    )
    sys, dec = prepare(sys, "impulse_response", atol, rtol)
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


@each_system(is_step=False)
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
    cur = aliases(
        kwargs,
        {"T": T, "X0": X0, "output": output, "T_num": T_num, "return_x": return_x},
        {"T": None, "X0": 0.0, "output": None, "T_num": None, "return_x": False},
        "initial_response",
    )
    T, X0, output, T_num, return_x = (cur[k] for k in ("T", "X0", "output", "T_num", "return_x"))
    sysdata = sys
    sys, dec = prepare(sys, "initial_response", atol, rtol)
    warn_tf_state(sysdata, X0)
    T = default_T(sys, dec, T, T_num, is_step=False)
    continuous = sys.isctime(strict=True)
    T = time_vector(T, False, continuous=continuous)
    out = selection(output, sys.output_labels, "output")
    X0v = initial_state(X0, sys.nstates)
    derivs = np.zeros((1, sys.ninputs, 1, T.size))
    tout, X, Y, _, recs = simulate(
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
        impulses=[impulse_from_record(rec, None, None if out is None else [out]) for rec in recs],
    )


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
    T = default_T(sys, dec, T, T_num, is_step=kind == "step")
    continuous = sys.isctime(strict=True)
    T = time_vector(T, False, continuous=continuous)
    n, m = sys.nstates, sys.ninputs
    inp = selection(input, sys.input_labels, "input")
    out = selection(output, sys.output_labels, "output")
    X0v = initial_state(X0, n)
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
    tout, X, Y, U, recs = simulate(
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
    impulses = [impulse_from_record(rec, rec.trace, outs) for rec in recs]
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
        state_coefficients=frozen(Xc),
        output_coefficients=frozen(Yc),
        state_before=frozen(X0v),
        state_after=frozen(x_after),
        trace=trace,
    )
