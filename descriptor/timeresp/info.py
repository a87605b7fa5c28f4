"""Step-response characteristics of a descriptor system (:func:`step_info`)."""

import control
import numpy as np

from .._coerce import as_descriptor
from ..exceptions import ArgumentError, ImpulsiveSystemError
from .responses import step_response

__all__ = ["step_info"]


def step_info(
    sys,
    T=None,
    T_num=None,
    yfinal=None,
    SettlingTimeThreshold=0.02,
    RiseTimeLimits=(0.1, 0.9),
    *,
    atol=None,
    rtol=None,
):
    """Step-response characteristics (rise time, settling time, overshoot, ...).

    python-control's ``step_info`` simulates only ``StateSpace`` and ``TransferFunction``
    systems.  This function computes the step response with :func:`step_response` (exact
    for the piecewise-constant input, any index) and passes each output/input channel to
    ``control.step_info`` as response data, with the final value ``G(0)`` of the channel.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
        The system.
    T : array_like or float, optional
        Time vector, or the final time (default: chosen from the poles, as
        :func:`step_response` does).
    T_num : int, optional
        Number of time points when ``T`` is not a vector.
    yfinal : float or array_like, optional
        Final values, ``(p, m)`` (a number for a SISO system).  Default: the DC gain
        ``G(0)``.
    SettlingTimeThreshold, RiseTimeLimits
        As ``control.step_info``.
    atol, rtol : float, optional
        Tolerances of the rank decisions (see :mod:`descriptor.tolerance`).

    Returns
    -------
    dict or list of list of dict
        The characteristics of ``control.step_info`` (``RiseTime``, ``SettlingTime``,
        ``SettlingMin``, ``SettlingMax``, ``Overshoot``, ``Undershoot``, ``Peak``,
        ``PeakTime``, ``SteadyStateValue``); for a MIMO system ``info[i][j]`` is that of
        output ``i`` for a step at input ``j``.

    Raises
    ------
    ImpulsiveSystemError
        The step response has Dirac impulses in its output (the polynomial part of ``G``
        is not constant): peak and overshoot are not defined.
    ArgumentError
        ``sys`` is not a system, or ``yfinal`` has the wrong shape.

    Notes
    -----
    The characteristics are those of the smooth part of the response, which is then the
    whole response: a step gives a Dirac impulse in the output exactly when ``G`` has a
    polynomial part of degree ``>= 1``, and this function refuses those systems.

    References
    ----------
    K. J. Astrom and R. M. Murray, *Feedback Systems*, 2nd ed., Princeton (2021), Sec. 5.3
    (step response characteristics).

    Examples
    --------
    ``G(s) = (s + 2) / (s + 1)`` as an index-1 system: ``y = 2 - exp(-t)``, from 1 to 2.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> G = ds.dss(-np.eye(2), [[1], [1]], [[1, 1]], 0, np.diag([1.0, 0.0]))
    >>> info = ds.step_info(G, np.linspace(0, 10, 2001))
    >>> round(info["SteadyStateValue"], 6), round(info["Overshoot"], 6)
    (2.0, 0.0)
    """
    G = as_descriptor(sys, "step_info")
    r = step_response(G, T, T_num=T_num, squeeze=False, atol=atol, rtol=rtol)
    for imp in r.impulses:
        if np.any(imp.output_coefficients):
            raise ImpulsiveSystemError(
                f"step_info: the step response has Dirac impulses in its output at "
                f"t = {imp.time:g} (the transfer matrix has a polynomial part of degree >= 1), "
                "so peak, overshoot and rise time are not defined; see "
                "descriptor.step_response(sys, T).impulses"
            )
    p, m = G.noutputs, G.ninputs
    if yfinal is None:
        final = np.atleast_2d(np.real(np.asarray(G.dcgain(), dtype=complex))).reshape(p, m)
    else:
        final = np.asarray(yfinal, dtype=float)
        if final.size != p * m:
            raise ArgumentError(
                f"step_info: yfinal must have {p} x {m} values, got shape {final.shape}"
            )
        final = final.reshape(p, m)
    Y = np.asarray(r.outputs).reshape(p, m, -1)
    info = [
        [
            control.step_info(
                Y[i, j],
                r.time,
                final_output=float(final[i, j]),
                SettlingTimeThreshold=SettlingTimeThreshold,
                RiseTimeLimits=RiseTimeLimits,
            )
            for j in range(m)
        ]
        for i in range(p)
    ]
    return info[0][0] if G.issiso() else info
