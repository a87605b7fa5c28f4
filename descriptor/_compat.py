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
    "TYPE_TEST_REFUSALS",
    "guard_type_test",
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
    "nyquist_plot": (
        "descriptor.nyquist_plot(sys) (control.nyquist_response indents the contour around "
        "imaginary-axis poles only for StateSpace and TransferFunction: give it "
        "descriptor.to_ss(sys) for an impulse-free system)"
    ),
    "balanced_reduction": "descriptor.balanced_reduction(sys, orders)",
    "balred": "descriptor.balanced_reduction(sys, orders)",
    "modred": "descriptor.balanced_reduction(sys, orders, method='matchdc')",
    "h2syn": "control.h2syn(descriptor.to_ss(P), ...) for an impulse-free plant",
    "hinfsyn": "control.hinfsyn(descriptor.to_ss(P), ...) for an impulse-free plant",
    "mixsyn": "control.mixsyn on StateSpace weights and descriptor.to_ss(G)",
    "augw": "control.augw on descriptor.to_ss(G) for an impulse-free plant",
    "feedback": (
        "descriptor.feedback(sys1, sys2) (exact for any mix of descriptor, StateSpace and "
        "TransferFunction systems), or put the descriptor system first: G.feedback(P)"
    ),
    "stability_margins": "descriptor.stability_margins(sys)",
    "tf": "descriptor.to_tf(sys) (exact, improper transfer functions included)",
    "ss": "descriptor.to_ss(sys) (exact for an impulse-free system) or descriptor.dss(sys)",
    "ss2tf": "descriptor.to_tf(sys)",
    "tf2ss": "descriptor.to_ss(sys)",
    "lft": "descriptor.feedback / descriptor.series / descriptor.append",
    "lqr": "descriptor.lqr(sys, Q, R)",
    "dlqr": "descriptor.dlqr(sys, Q, R)",
    "lqe": "descriptor.lqe(sys, QN, RN)",
    "dlqe": "descriptor.dlqe(sys, QN, RN)",
    "gram": "descriptor.gram(sys, type)",
    "system_norm": (
        "descriptor.norm(sys, p) or descriptor.system_norm(sys, p) (control.norm is "
        "control.system_norm; H2: descriptor.h2norm, L-infinity: descriptor.linfnorm)"
    ),
    "root_locus": "control.root_locus(descriptor.to_tf(sys)) (the exact transfer function)",
    "root_locus_map": "control.root_locus_map(descriptor.to_tf(sys)) (the exact transfer function)",
    "root_locus_plot": "control.root_locus_plot(descriptor.to_tf(sys))",
}

#: python-control modules that read ``sys.A ... sys.D`` of any object without a type check
#: (and so would silently treat ``E`` as the identity).
E_BLIND_MODULES = frozenset({"control.modelsimp", "control.robust"})

#: python-control functions that test ``isinstance(sys, StateSpace)`` (or
#: ``TransferFunction``) and, for any other LTI object, fail with a generic ``TypeError``,
#: ``ValueError`` or ``ControlArgument``: module -> {function: the public function assumed
#: when no caller of the table is on the stack}.
TYPE_TEST_REFUSALS = {
    "control.timeresp": {"forced_response": "forced_response"},
    "control.xferfcn": {"_convert_to_transfer_function": "tf", "tf": "tf"},
    "control.statesp": {"_convert_to_statespace": "ss", "ss": "ss"},
    "control.statefbk": {"lqr": "lqr", "dlqr": "dlqr", "gram": "gram"},
    "control.stochsys": {"lqe": "lqe", "dlqe": "dlqe"},
    "control.sysnorm": {"system_norm": "system_norm"},
}


def control_caller(default, depth=16):
    """Name of the public python-control function that the user called.

    Walks up to ``depth`` frames of the call stack and returns the outermost function
    name of a ``control`` module that appears in the table of replacements (python-control's
    public functions call each other: ``step_info`` calls ``step_response``, which calls
    ``forced_response``; the user called the outermost one), or ``default`` when there is
    none.
    """
    import sys

    frame = sys._getframe(1)
    found = default
    for _ in range(depth):
        if frame is None:
            break
        module = frame.f_globals.get("__name__", "")
        name = frame.f_code.co_name
        if module.startswith("control.") and name in _REPLACEMENTS:
            found = name
        frame = frame.f_back
    return found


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

    Reading it raises :class:`~descriptor.exceptions.UnsupportedAttributeError` (an
    ``UnsupportedOperationError`` and an ``AttributeError``, so ``hasattr`` is False as
    for a missing attribute) with a message naming the python-control function that asked
    and the function of :mod:`descriptor` to call instead; ``default`` is the function
    assumed when the caller cannot be identified from the call stack.
    """

    def __init__(self, default):
        self.default = default

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        from .exceptions import UnsupportedAttributeError

        raise UnsupportedAttributeError(unsupported_entry_point_message(self.default))


def guard_type_test(obj):
    """The class of ``obj`` for ``obj.__class__``, or a typed error where python-control
    tests the type of a descriptor system only to refuse it.

    ``isinstance(obj, cls)`` reads ``obj.__class__`` when ``type(obj)`` is not a subclass
    of ``cls``; an exception other than ``AttributeError`` raised there propagates out of
    ``isinstance``.  When the function calling ``isinstance`` is one of
    :data:`TYPE_TEST_REFUSALS` (``control.forced_response``, the conversions
    ``_convert_to_statespace`` / ``_convert_to_transfer_function``, ``lqr``, ...), which
    would go on to raise a generic ``TypeError`` (or compute with ``A`` alone), this raises
    :class:`~descriptor.exceptions.UnsupportedOperationError` naming the public function
    the user called and the function of :mod:`descriptor` to call instead.  Everywhere
    else it returns ``type(obj)``: the answer of every type test is unchanged.
    """
    import sys

    frame = sys._getframe(2)  # guard_type_test <- __class__ getter <- caller of isinstance
    table = TYPE_TEST_REFUSALS.get(frame.f_globals.get("__name__", ""))
    if table is not None and frame.f_code.co_name in table:
        from .exceptions import UnsupportedOperationError

        outer = frame.f_back
        if outer is not None and outer.f_code.co_name == "__truediv__":
            # TransferFunction / DescriptorStateSpace: python-control converts the divisor
            # before Python could try DescriptorStateSpace.__rtruediv__
            raise UnsupportedOperationError(
                "a python-control system divided by a descriptor system: python-control "
                "converts the divisor to its own type first, which cannot hold E; write "
                "descriptor.dss(P) / G (exact) or P * descriptor.inv(G)"
            )
        raise UnsupportedOperationError(
            unsupported_entry_point_message(table[frame.f_code.co_name])
        )
    return type(obj)


class EntryPointGuards:
    """Mixin of :class:`~descriptor.DescriptorStateSpace`: typed errors where python-control
    0.10 cannot take a descriptor system and has no hook of its own.

    * ``__class__`` (read by ``isinstance``, see :func:`guard_type_test`): the type tests
      of ``control.forced_response`` (so also ``step_response``, ``impulse_response``,
      ``initial_response`` with a time vector), of the conversions to ``StateSpace`` and
      ``TransferFunction`` (``control.ss``, ``control.tf``, ``control.feedback(tf, sys)``,
      ``control.stability_margins``, ``root_locus_map``) and of ``lqr``, ``lqe``,
      ``gram``, ``system_norm`` (``control.norm``);
    * ``plot_phase``: ``control.bode_plot`` takes a list without a ``StateSpace`` or
      ``TransferFunction`` for response data and reads it first;
    * ``response``, ``count``, ``contour``: the same in ``control.nyquist_plot``;
    * ``__array__``: ``control.step_info`` takes anything that is not a ``StateSpace`` or
      ``TransferFunction`` for an array of samples (``np.array(sys, dtype=float)``; a
      ``TypeError`` is not caught there).

    Without them the user gets a bare ``AttributeError``, ``TypeError`` or ``ValueError``;
    with them an ``UnsupportedOperationError`` that names the function to use.
    (``control.stability_margins`` catches every exception and prints its message before
    raising its own ``ValueError``: there the message is printed.)
    """

    plot_phase = _EntryPointGuard("bode_plot")
    response = _EntryPointGuard("nyquist_plot")
    count = _EntryPointGuard("nyquist_plot")
    contour = _EntryPointGuard("nyquist_plot")

    @property
    def __class__(self):
        return guard_type_test(self)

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
        from .exceptions import UnsupportedAttributeError

        raise UnsupportedAttributeError(unsupported_entry_point_message("balanced_reduction"))
