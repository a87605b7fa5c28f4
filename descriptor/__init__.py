"""Descriptor (singular) control systems for Python.

The package models ``E x' = A x + B u, y = C x + D u`` (and its discrete-time
counterpart) with a possibly singular ``E``, and works alongside python-control.

Layers
------
:mod:`descriptor.pencil`
    Pencil algorithms on raw matrices: regularity, Kronecker and Weierstrass structure,
    staircase reductions, the finite/infinite split.  Knows nothing about systems.
:mod:`descriptor.system`
    :class:`DescriptorStateSpace` and the factory :func:`dss`.
:mod:`descriptor.interconnect`, :mod:`descriptor.convert`
    Exact interconnections and conversions.
:mod:`descriptor.analysis`
    Controllability and observability notions, zeros, reports.
:mod:`descriptor.design`
    Proportional and proportional-plus-derivative pole placement.
:mod:`descriptor.timeresp`
    Time responses, impulsive behaviour included.

Conventions
-----------
Pencils are written ``sE - A``.  Feedback is ``u = -Kp x - Kd x' + v`` (python-control's
sign), so the closed loop is ``(E + B Kd) x' = (A - B Kp) x + B v``.  All rank decisions
follow the tolerance policy documented in :mod:`descriptor.tolerance`.
"""

from . import exceptions, tolerance
from .analysis import *  # noqa: F403
from .analysis import __all__ as _analysis_all
from .convert import *  # noqa: F403
from .convert import __all__ as _convert_all
from .design import *  # noqa: F403
from .design import __all__ as _design_all
from .exceptions import *  # noqa: F403
from .exceptions import __all__ as _exceptions_all
from .freqplot import *  # noqa: F403
from .freqplot import __all__ as _freqplot_all
from .interconnect import *  # noqa: F403
from .interconnect import __all__ as _interconnect_all
from .io import list_examples, load_example, load_model, save_model
from .pencil import *  # noqa: F403
from .pencil import __all__ as _pencil_all
from .system import *  # noqa: F403
from .system import __all__ as _system_all
from .timeresp import *  # noqa: F403
from .timeresp import __all__ as _timeresp_all

__version__ = "0.1.0"

__all__ = [
    "exceptions",
    "tolerance",
    *_exceptions_all,
    *_pencil_all,
    *_system_all,
    *_interconnect_all,
    *_convert_all,
    *_freqplot_all,
    *_analysis_all,
    *_design_all,
    *_timeresp_all,
    "load_model",
    "save_model",
    "list_examples",
    "load_example",
]

# norms, Gramians and balanced reduction (issue 14)
from .norms import h2norm, linfnorm, norm, system_norm  # noqa: E402
from .reduction import balanced_reduction, gram, hsvd, lyap  # noqa: E402

__all__ += ["linfnorm", "h2norm", "system_norm", "norm", "lyap", "gram", "hsvd"]
__all__ += ["balanced_reduction"]
