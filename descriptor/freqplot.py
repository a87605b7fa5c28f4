"""Bode and Nyquist plots that accept descriptor systems.

python-control's ``bode_plot`` computes frequency responses only when its list contains a
``StateSpace`` or ``TransferFunction``; a single ``DescriptorStateSpace`` (or a list of
them only) is mistaken for response data and fails.  Its ``nyquist_response`` evaluates a
descriptor system but indents the contour around imaginary-axis poles and checks the
encirclement count only for ``StateSpace`` and ``TransferFunction``.  The two functions
here close these gaps and otherwise pass every keyword to python-control.
"""

import warnings

import control

from .exceptions import (
    ArgumentError,
    DescriptorWarning,
    DimensionError,
    IllPosedError,
    ImpulsiveSystemError,
)
from .system import DescriptorStateSpace

__all__ = ["bode_plot", "nyquist_plot", "stability_margins"]


def _items(data, fname):
    """``data`` as a non-empty list of LTI systems or response data (else ArgumentError)."""
    items = list(data) if isinstance(data, (list, tuple)) else [data]
    if not items:
        raise ArgumentError(f"{fname}: no system given (an empty list)")
    for item in items:
        if not isinstance(item, control.LTI):  # FrequencyResponseData is an LTI too
            raise ArgumentError(
                f"{fname}: expected a DescriptorStateSpace, control.StateSpace, "
                "control.TransferFunction or control.FrequencyResponseData (or a list of "
                f"them), got {type(item).__name__}"
            )
    return items


def bode_plot(data, omega=None, *fmt, omega_limits=None, omega_num=None, Hz=None, **kwargs):
    """Bode plot: gain and phase of the frequency responses ``G(jw)`` of descriptor systems.

    Accepts a single ``DescriptorStateSpace`` or a list of them, mixed with other LTI
    systems and with response data, which ``control.bode_plot`` (0.10) alone does not.

    Parameters
    ----------
    data : system, FrequencyResponseData, or list of them
        ``DescriptorStateSpace``, ``StateSpace``, ``TransferFunction`` or response data.
    omega, omega_limits, omega_num, Hz
        Frequency grid, as in ``control.frequency_response`` (a common grid chosen from
        the finite poles and zeros of all systems when not given).
    *fmt, **kwargs
        Passed to ``control.bode_plot``.

    Returns
    -------
    control.ControlPlot

    Raises
    ------
    ArgumentError
        ``data`` is empty, or an item is neither an LTI system nor response data.
    NonFiniteError
        A frequency of ``omega`` is not finite (raised where a descriptor system is
        evaluated).

    Notes
    -----
    The responses are computed by ``control.frequency_response``, which evaluates each
    system with its own ``__call__`` (for a descriptor system: one real QZ decomposition of
    ``(A, E)`` and a triangular solve per frequency, see
    :class:`~descriptor.system.DescriptorStateSpace`), and plotted by ``control.bode_plot``.
    An improper system (``G(s) = s``, say) has a gain that grows without bound with the
    frequency, and its Bode plot shows it.  Errors of python-control for its own keywords
    are not translated.

    References
    ----------
    python-control documentation, ``control.bode_plot`` and
    ``control.frequency_response``.

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> G = ds.dss(ct.tf('s') / (ct.tf('s') + 1)**2)
    >>> cplt = ds.bode_plot(G)
    >>> type(cplt).__name__
    'ControlPlot'
    """
    items = _items(data, "bode_plot")
    systems = [
        d
        for d in items
        if isinstance(d, control.LTI) and not isinstance(d, control.FrequencyResponseData)
    ]
    if systems:
        items = control.frequency_response(
            list(items), omega=omega, omega_limits=omega_limits, omega_num=omega_num, Hz=Hz
        )
    elif omega is not None:
        kwargs["omega"] = omega
    if Hz is not None:
        kwargs["Hz"] = Hz
    return control.bode_plot(list(items), *fmt, **kwargs)


_NYQUIST_RESPONSE_KEYWORDS = (
    "omega_limits",
    "omega_num",
    "return_contour",
    "warn_encirclements",
    "warn_nyquist",
    "indent_radius",
    "indent_direction",
    "indent_points",
    "encirclement_threshold",
)


def nyquist_plot(data, omega=None, **kwargs):
    """Nyquist plot: the curve ``G(jw)`` of SISO descriptor systems, with the encirclements.

    A descriptor system with a proper transfer function is replaced by its exactly equal
    ``StateSpace`` (:meth:`DescriptorStateSpace.to_ss`, same name), so that
    python-control indents the contour around imaginary-axis poles and checks the
    encirclement count.  An impulsive (improper) system is evaluated as it is and a
    :class:`~descriptor.exceptions.DescriptorWarning` says that the count ignores the
    contour at infinity, where ``|G|`` grows without bound.

    Parameters
    ----------
    data : system or list of systems
        SISO ``DescriptorStateSpace``, ``StateSpace``, ``TransferFunction`` or response
        data.
    omega : array_like, optional
        Frequencies (see ``control.nyquist_response``).
    **kwargs
        The keywords of ``control.nyquist_response`` (``omega_limits``, ``omega_num``,
        ``indent_radius``, ...) go to it, the others to ``control.nyquist_plot``.

    Returns
    -------
    control.ControlPlot

    Raises
    ------
    ArgumentError
        ``data`` is empty, or an item is neither an LTI system nor response data.
    DimensionError
        A system is not SISO (select an entry, ``sys[i, j]``).

    Warns
    -----
    DescriptorWarning
        For an improper system, or one whose properness is not decided at the rank
        tolerance (:class:`~descriptor.exceptions.IllPosedError` of :func:`~descriptor.to_ss`).

    Notes
    -----
    Properness is decided by :func:`~descriptor.to_ss` with the default tolerances of the
    tolerance policy (:mod:`descriptor.tolerance`).  The encirclement count is that of
    python-control: the number of clockwise encirclements of ``-1`` by the curve ``L(s)``
    along the Nyquist contour, with ``Z = N + P`` closed-loop poles in the right half plane
    for negative unit feedback.

    References
    ----------
    H. Nyquist, "Regeneration theory", Bell System Technical Journal 11 (1932) 126-147.
    python-control documentation, ``control.nyquist_response`` and
    ``control.nyquist_plot``.

    Examples
    --------
    >>> import control as ct
    >>> import descriptor as ds
    >>> G = ds.dss(2 / (ct.tf('s') + 1)**2)
    >>> cplt = ds.nyquist_plot(G)
    >>> type(cplt).__name__
    'ControlPlot'
    """
    items = _items(data, "nyquist_plot")
    for sys in items:
        if not sys.issiso():
            raise DimensionError(
                f"nyquist_plot: {sys.name} has {sys.ninputs} inputs and {sys.noutputs} "
                "outputs; a Nyquist plot needs a SISO system (select an entry, sys[i, j])"
            )
    converted = []
    for sys in items:
        if isinstance(sys, DescriptorStateSpace):
            try:
                equal = sys.to_ss()
            except ImpulsiveSystemError:
                warnings.warn(
                    f"{sys.name} has an improper transfer function: the Nyquist curve is "
                    "unbounded and the encirclement count ignores the contour at infinity",
                    DescriptorWarning,
                    stacklevel=2,
                )
                converted.append(sys)
                continue
            except IllPosedError as exc:
                warnings.warn(
                    f"{sys.name}: whether the transfer function is proper is not determined at "
                    f"the rank tolerance ({exc}); the Nyquist curve is computed from the "
                    "descriptor system and the count may ignore a contour at infinity",
                    DescriptorWarning,
                    stacklevel=2,
                )
                converted.append(sys)
                continue
            equal.name = sys.name
            converted.append(equal)
        else:
            converted.append(sys)
    response_kw = {k: kwargs.pop(k) for k in _NYQUIST_RESPONSE_KEYWORDS if k in kwargs}
    responses = control.nyquist_response(converted, omega=omega, **response_kw)
    return control.nyquist_plot(list(responses), **kwargs)


def stability_margins(sys, returnall=False, epsw=0.0, method="best", *, atol=None, rtol=None):
    """Gain, phase and stability margins of a SISO loop transfer function.

    python-control's ``stability_margins`` converts its argument with its own transfer-
    function conversion, which knows no descriptor system (it reports a ``ValueError``).
    This function converts the loop ``L(s) = C (sE - A)^{-1} B + D`` *exactly* to a
    ``control.TransferFunction`` (:meth:`~descriptor.DescriptorStateSpace.to_tf`, improper
    loops included) and passes it to ``control.stability_margins``.

    Parameters
    ----------
    sys : DescriptorStateSpace, control.StateSpace or control.TransferFunction
        The loop transfer function (one input, one output).
    returnall, epsw, method
        As ``control.stability_margins``.
    atol, rtol : float, optional
        Tolerances of the rank decisions of the conversion (see :mod:`descriptor.tolerance`).

    Returns
    -------
    tuple
        ``(gm, pm, sm, wpc, wgc, wms)`` as ``control.stability_margins`` (lists of all
        crossings with ``returnall=True``).

    Raises
    ------
    ArgumentError
        ``sys`` is not a system.
    DimensionError
        ``sys`` is not SISO.
    SingularPencilError
        The pencil ``sE - A`` is singular at the threshold.

    Notes
    -----
    The margins are read from the exact transfer function (python-control's polynomial
    method for ``method="best"`` or ``"poly"``), not from a sampled frequency response, so
    they carry no sampling error.

    References
    ----------
    K. J. Astrom and R. M. Murray, *Feedback Systems*, 2nd ed., Princeton (2021), Sec. 10.3
    (stability margins).

    Examples
    --------
    ``L(s) = 4 / (s^2 + 3 s + 2)``: ``|L(jw)| = 1`` at ``w^2 = (sqrt(73) - 5) / 2``.

    >>> import numpy as np
    >>> import descriptor as ds
    >>> L = ds.dss([[0, 1], [-2, -3]], [[0], [1]], [[4, 0]], 0, np.eye(2))
    >>> gm, pm, sm, wpc, wgc, wms = ds.stability_margins(L)
    >>> round(float(wgc), 6), round(float(np.sqrt((np.sqrt(73) - 5) / 2)), 6)
    (1.331166, 1.331166)
    """
    from ._coerce import as_descriptor

    G = as_descriptor(sys, "stability_margins")
    if G.ninputs != 1 or G.noutputs != 1:
        raise DimensionError(
            f"stability_margins: the loop must have one input and one output, got "
            f"{G.noutputs} x {G.ninputs}"
        )
    loop = G.to_tf(atol=atol, rtol=rtol)
    return control.stability_margins(loop, returnall=returnall, epsw=epsw, method=method)
