"""The one place where :mod:`descriptor` touches private helpers of python-control.

python-control (0.10.x) keeps its signal-name processing, its ``squeeze`` handling of
frequency responses and its indexing helpers in private functions.  They may change
between releases, so every use of them goes through the thin wrappers of this module:
when python-control changes, only this file has to follow.

Each wrapper states which private helper it calls.  Nothing here is public API.
"""

import numpy as np
from control import config
from control.iosys import (
    NamedSignal,
    _extended_system_name,
    _process_iosys_keywords,
    _process_subsys_index,
)
from control.lti import _process_frequency_response

__all__ = [
    "process_iosys_keywords",
    "process_frequency_response",
    "is_generic_name",
    "extended_name",
    "subsystem_indices",
    "label_repr",
    "info_repr",
    "latex_settings",
    "default_time_vector",
    "control_caller",
    "unsupported_entry_point_message",
    "EntryPointGuards",
    "E_BLIND_MODULES",
    "guard_e_blind_read",
]


def process_iosys_keywords(keywords, defaults, *, static=False):
    """Names and timebase from keyword arguments, python-control style.

    Wraps ``control.iosys._process_iosys_keywords``.  ``keywords`` is a dict (consumed),
    ``defaults`` a dict or an I/O system whose names and ``dt`` are the defaults.

    Returns
    -------
    name, inputs, outputs, states, dt
    """
    return _process_iosys_keywords(keywords, defaults, static=static, end=True)


def process_frequency_response(sys, x, out, squeeze=None):
    """Apply python-control's ``squeeze`` rules to an ``(p, m, len(x))`` response.

    Wraps ``control.lti._process_frequency_response``.
    """
    return _process_frequency_response(sys, x, out, squeeze=squeeze)


def is_generic_name(sys):
    """True when ``sys.name`` is python-control's generic ``sys[k]`` name.

    Wraps ``InputOutputSystem._generic_name_check``.
    """
    return sys._generic_name_check()


def extended_name(name, kind):
    """``name`` with python-control's prefix and suffix for ``kind``.

    ``kind`` is one of ``"converted"``, ``"indexed"``, ``"duplicate"`` (the keys
    ``config.defaults['iosys.<kind>_system_name_prefix/suffix']``).  Wraps
    ``control.iosys._extended_system_name``.
    """
    return _extended_system_name(name, prefix_suffix_name=kind)


def subsystem_indices(sys, key):
    """Output and input indices (and labels) selected by ``sys[key]``.

    Accepts what python-control's ``StateSpace.__getitem__`` accepts: a pair of
    integers, slices, lists of integers or signal names.  Wraps
    ``NamedSignal._parse_key`` and ``control.iosys._process_subsys_index``.

    Returns
    -------
    out_idx, out_labels, in_idx, in_labels : list of int, list of str, ...
    """
    iomap = NamedSignal(np.empty(sys.shape), sys.output_labels, sys.input_labels)
    rows, cols = iomap._parse_key(key, level=1)
    out_idx, out_labels = _process_subsys_index(rows, sys.output_labels, slice_to_list=True)
    in_idx, in_labels = _process_subsys_index(cols, sys.input_labels, slice_to_list=True)
    return list(out_idx), list(out_labels), list(in_idx), list(in_labels)


def label_repr(sys):
    """The ``name=..., states=..., outputs=..., inputs=...`` part of an eval repr.

    Wraps ``InputOutputSystem._label_repr``.
    """
    return sys._label_repr()


def info_repr(sys, html=False):
    """python-control's one-line ``<Class name: [inputs] -> [outputs]>`` summary.

    Wraps ``InputOutputSystem._repr_info_``.
    """
    return sys._repr_info_(html=html)


def latex_settings():
    """python-control's LaTeX settings: ``(number_format, maxsize)`` (public config keys)."""
    return (
        config.defaults.get("statesp.latex_num_format", ".3g"),
        config.defaults.get("statesp.latex_maxsize", 10),
    )


def default_time_vector(sys, N=None, tfinal=None, is_step=True):
    """python-control's automatic time vector for the response of ``sys``.

    ``sys`` is a ``control.StateSpace`` (for a descriptor system: its finite part).  Wraps
    ``control.timeresp._default_time_vector``.
    """
    from control.timeresp import _default_time_vector

    return _default_time_vector(sys, N=N, tfinal=tfinal, is_step=is_step)


#: python-control functions that cannot take a descriptor system, and the function of
#: :mod:`descriptor` to call instead.
_REPLACEMENTS = {
    "step_response": "descriptor.step_response(sys, T)",
    "impulse_response": "descriptor.impulse_response(sys, T)",
    "initial_response": "descriptor.initial_response(sys, T, X0)",
    "forced_response": "descriptor.forced_response(sys, T, U)",
    "step_info": "descriptor.step_info(sys)",
    "bode_plot": "descriptor.bode_plot(sys) or control.bode_plot(control.frequency_response(sys))",
    "nyquist_plot": "descriptor.nyquist_plot(sys) or control.nyquist_response(sys).plot()",
    "balanced_reduction": "descriptor.balanced_reduction(sys, orders)",
    "balred": "descriptor.balanced_reduction(sys, orders)",
    "modred": "descriptor.balanced_reduction(sys, orders, method='matchdc')",
    "h2syn": "control.h2syn(descriptor.to_ss(P), ...) for an impulse-free plant",
    "hinfsyn": "control.hinfsyn(descriptor.to_ss(P), ...) for an impulse-free plant",
    "mixsyn": "control.mixsyn on StateSpace weights and descriptor.to_ss(G)",
    "augw": "control.augw on descriptor.to_ss(G) for an impulse-free plant",
}

#: python-control modules that read ``sys.A ... sys.D`` of any object without a type check
#: (and so would silently treat ``E`` as the identity).
E_BLIND_MODULES = frozenset({"control.modelsimp", "control.robust"})


def control_caller(default, depth=12):
    """Name of the public python-control function that called into the system.

    Walks up to ``depth`` frames of the call stack and returns the first function name of
    a ``control`` module that appears in the table of replacements, or ``default`` when
    there is none (python-control reads attributes such as ``_isstatic`` or
    ``plot_phase`` from its public functions, which have no hook of their own).
    """
    import sys

    frame = sys._getframe(1)
    for _ in range(depth):
        if frame is None:
            break
        module = frame.f_globals.get("__name__", "")
        name = frame.f_code.co_name
        if module.startswith("control.") and name in _REPLACEMENTS:
            return name
        frame = frame.f_back
    return default


def unsupported_entry_point_message(default):
    """Message for a python-control entry point that cannot take a descriptor system.

    ``default`` is the python-control function assumed when none is found on the call
    stack; with ``default=None`` and no such caller the message is about the conversion of
    the system to an array.
    """
    name = control_caller(default)
    if name is None:
        return (
            "a descriptor system is not an array: evaluate it with sys(s) or "
            "sys.frequency_response(omega), or take its matrices sys.A, sys.B, sys.C, "
            "sys.D, sys.E"
        )
    return (
        f"control.{name} cannot take a descriptor system (it handles StateSpace and "
        f"TransferFunction objects only and would ignore E); use {_REPLACEMENTS[name]} instead"
    )


class _EntryPointGuard:
    """An attribute that python-control reads where it cannot take a descriptor system.

    Reading it raises :class:`~descriptor.exceptions.UnsupportedOperationError` (an
    ``AttributeError`` too, so ``hasattr`` is False as for a missing attribute) with a
    message naming the python-control function that asked and the function of
    :mod:`descriptor` to call instead; ``default`` is the function assumed when the caller
    cannot be identified from the call stack.
    """

    def __init__(self, default):
        self.default = default

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        from .exceptions import UnsupportedOperationError

        raise UnsupportedOperationError(unsupported_entry_point_message(self.default))


class EntryPointGuards:
    """Mixin of :class:`~descriptor.DescriptorStateSpace`: typed errors where python-control
    0.10 reads an attribute that only its own classes have.

    * ``_isstatic``: read by the automatic time vector of ``control.step_response``,
      ``impulse_response`` and ``initial_response`` (``timeresp._ideal_tfinal_and_dt``);
    * ``plot_phase``: ``control.bode_plot`` takes a list without a ``StateSpace`` or
      ``TransferFunction`` for response data and reads it first;
    * ``response``, ``count``, ``contour``: the same in ``control.nyquist_plot``;
    * ``__array__``: ``control.step_info`` takes anything that is not a ``StateSpace`` or
      ``TransferFunction`` for an array of samples (``np.array(sys, dtype=float)``; a
      ``TypeError`` is not caught there).

    Without them the user gets a bare ``AttributeError`` (or a ``ValueError`` about
    shapes); with them an ``UnsupportedOperationError`` that names the function to use.
    """

    _isstatic = _EntryPointGuard("step_response")
    plot_phase = _EntryPointGuard("bode_plot")
    response = _EntryPointGuard("nyquist_plot")
    count = _EntryPointGuard("nyquist_plot")
    contour = _EntryPointGuard("nyquist_plot")

    def __array__(self, dtype=None, copy=None):
        from .exceptions import UnsupportedOperationError

        raise UnsupportedOperationError(unsupported_entry_point_message(None))


def guard_e_blind_read(E):
    """Raise when the caller of the ``A`` property is a python-control module that reads
    ``sys.A ... sys.D`` without ``E`` (``balanced_reduction``, ``modred``, ``h2syn``,
    ``hinfsyn``, ...) and ``E`` is not the identity: their answer would be silently wrong.

    Called by ``DescriptorStateSpace.A``; costs one frame lookup on every other read.
    """
    import sys

    caller = sys._getframe(2).f_globals.get("__name__", "")
    if caller in E_BLIND_MODULES and not np.array_equal(E, np.eye(E.shape[0])):
        from .exceptions import UnsupportedOperationError

        raise UnsupportedOperationError(unsupported_entry_point_message("balanced_reduction"))
