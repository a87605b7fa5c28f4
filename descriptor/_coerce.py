"""Coercion of arguments to descriptor systems (shared by the system-layer modules).

:func:`as_descriptor` is how every function of the package that takes a system accepts a
``DescriptorStateSpace``, a ``control.StateSpace`` or a ``control.TransferFunction``;
:func:`converted_names` gives a converted system python-control's names.
"""

from . import _compat
from .exceptions import ArgumentError

__all__ = ["as_descriptor", "converted_names"]


def as_descriptor(sys, what):
    """``sys`` as a DescriptorStateSpace: ``StateSpace`` and ``TransferFunction`` converted.

    ``what`` names the caller in the :class:`~descriptor.exceptions.ArgumentError` raised
    for any other type.
    """
    from control import StateSpace, TransferFunction

    from .system import DescriptorStateSpace, dss

    if isinstance(sys, DescriptorStateSpace):
        return sys
    if isinstance(sys, (StateSpace, TransferFunction)):
        return dss(sys)
    raise ArgumentError(
        f"{what}: the system must be a DescriptorStateSpace, control.StateSpace or "
        f"control.TransferFunction, got {type(sys).__name__}"
    )


def converted_names(sys):
    """Names of a system converted to another representation (python-control's rule)."""
    generic = _compat.is_generic_name(sys)
    return {
        "name": sys.name if generic else _compat.extended_name(sys.name, "converted"),
        "inputs": sys.input_labels,
        "outputs": sys.output_labels,
        "states": getattr(sys, "state_labels", None) if sys.nstates else None,
    }
