"""Descriptor (singular) control systems for Python.

The package models ``E x' = A x + B u, y = C x + D u`` (and its discrete-time
counterpart) with a possibly singular ``E``, and works alongside python-control.

Layers
------
:mod:`descriptor.pencil`
    Pencil algorithms on raw matrices: regularity, Kronecker and Weierstrass structure,
    staircase reductions, the finite/infinite split, and the kernels that the system layer
    shares (controllability staircase, decisions at infinity, zeros, evaluation).  Knows
    nothing about systems.
:mod:`descriptor.system`
    :class:`DescriptorStateSpace` and the factory :func:`dss`.
:mod:`descriptor.interconnect`, :mod:`descriptor.convert`
    Exact interconnections and conversions.
:mod:`descriptor.analysis`
    Controllability and observability notions, zeros, reports (thin wrappers of the
    pencil kernels).
:mod:`descriptor.design`
    Proportional and proportional-plus-derivative pole placement.
:mod:`descriptor.timeresp`
    Time responses, impulsive behaviour included.
:mod:`descriptor.realization`, :mod:`descriptor.decomposition`, :mod:`descriptor.discretization`
    Minimal and irreducible realizations, additive decompositions, sampling.
:mod:`descriptor.norms`, :mod:`descriptor.reduction`
    H2 and L-infinity norms, Gramians, Hankel singular values, balanced reduction.
:mod:`descriptor.optimal`
    LQR, Kalman filter, LQG and generalized Riccati equations.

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
from .decomposition import *  # noqa: F403
from .decomposition import __all__ as _decomposition_all
from .design import *  # noqa: F403
from .design import __all__ as _design_all
from .discretization import *  # noqa: F403
from .discretization import __all__ as _discretization_all
from .exceptions import *  # noqa: F403
from .exceptions import __all__ as _exceptions_all
from .freqplot import *  # noqa: F403
from .freqplot import __all__ as _freqplot_all
from .interconnect import *  # noqa: F403
from .interconnect import __all__ as _interconnect_all
from .io import list_examples, load_example, load_model, save_model
from .norms import *  # noqa: F403
from .norms import __all__ as _norms_all
from .optimal import *  # noqa: F403
from .optimal import __all__ as _optimal_all
from .pencil import *  # noqa: F403
from .pencil import __all__ as _pencil_all
from .pencil.riccati import RiccatiSolution
from .realization import *  # noqa: F403
from .realization import __all__ as _realization_all
from .reduction import *  # noqa: F403
from .reduction import __all__ as _reduction_all
from .scaling import *  # noqa: F403
from .scaling import __all__ as _scaling_all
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
    *_scaling_all,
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
    *_realization_all,
    *_decomposition_all,
    *_discretization_all,
    *_norms_all,
    *_reduction_all,
    *_optimal_all,
    "RiccatiSolution",
]
