"""Force/motion control of constrained robots by sliding mode.

A robot whose end-effector is held on a surface, ``D(q) q'' + B(q, q') q' + G(q) = u +
J(q)^T lambda`` with ``psi(q) = 0``, is built from its energy and its constraint
(:class:`ConstrainedRobot`), driven by a controller (the sliding-mode law of the seed paper,
"Force/Motion Control of Constrained Robots Using Sliding Mode": :class:`SlidingModeController`)
and simulated on the constrained dynamics (:func:`simulate`); linearized at rest it is a
descriptor system of :mod:`descriptor` (:func:`linearize`) on which PD feedback is designed
by pole placement (:func:`design_pd`).

Quick start (the paper's Section IV example, :mod:`sliding.paper`):

>>> from sliding import paper
>>> result = paper.run(t_final=0.2)        # the paper's run is 5 s: paper.run()
>>> bool(result.metrics.max_tracking_error[0] < 0.06), result.q.shape
(True, (201, 2))

Where things are:

* the model: :class:`ConstrainedRobot`, the examples in :mod:`sliding.models`;
* the reference and the controllers: :class:`Reference`, :class:`SlidingModeController`,
  :class:`ForceLoopSlidingController`, :class:`PDController`, :class:`OpenLoop` (the
  interface: :class:`Controller`);
* the simulation: :func:`simulate` (sampled or continuous controller, the algebraic force
  loop, the solvers: module notes of :mod:`sliding.plant`), :class:`ClosedLoop`; real
  hardware (:class:`Actuator`, :class:`Sensors`, :class:`Friction`, the preset
  :data:`REALISTIC`: :mod:`sliding.hardware`) and a compliant contact (:class:`Compliant`:
  :mod:`sliding.contact`); many
  samples at once: :func:`simulate_batch` with the batched laws of
  :mod:`sliding.batch_control` (:func:`batch_controller`), rigid or with the compliant
  contact (:mod:`sliding.batch_contact`);
* the descriptor side: :func:`equilibrium`, :func:`linearize`, :func:`feedback_analysis`,
  :func:`design_pd`;
* the paper's example: :mod:`sliding.paper`; the comparison study: :mod:`sliding.study`
  (loaded on first use, ``sliding.study.run_study`` or ``descriptor study``);
* the errors: :mod:`sliding.exceptions` (every error is a :class:`~sliding.exceptions.SlidingError`
  and a ``ValueError`` or ``numpy.linalg.LinAlgError``; a diverging simulation raises
  :class:`~sliding.exceptions.DivergenceError` with the time and the signal).

The function :func:`linearize` shadows its module here: ``sliding.linearize`` is the
function, and the module's other names are imported from it
(``from sliding.linearization import FORMS, OUTPUTS``).  :mod:`sliding` uses :mod:`descriptor`
only through its public API.
"""

import importlib

from . import contact, exceptions, hardware, models, paper
from .bandwidth import *  # noqa: F403
from .bandwidth import __all__ as _bandwidth_all
from .batch import *  # noqa: F403
from .batch import __all__ as _batch_all
from .batch_contact import *  # noqa: F403
from .batch_contact import __all__ as _batch_contact_all
from .batch_control import *  # noqa: F403
from .batch_control import __all__ as _batch_control_all
from .contact import *  # noqa: F403
from .contact import __all__ as _contact_all
from .controller import *  # noqa: F403
from .controller import __all__ as _controller_all
from .derivation import *  # noqa: F403
from .derivation import __all__ as _derivation_all
from .force_loop import *  # noqa: F403
from .force_loop import __all__ as _force_loop_all
from .hardware import *  # noqa: F403
from .hardware import __all__ as _hardware_all
from .hybrid import *  # noqa: F403
from .hybrid import __all__ as _hybrid_all
from .linearization import Equilibrium, FeedbackAnalysis, equilibrium, feedback_analysis, linearize
from .model import *  # noqa: F403
from .model import __all__ as _model_all
from .optimal import *  # noqa: F403
from .optimal import __all__ as _optimal_all
from .pd import *  # noqa: F403
from .pd import __all__ as _pd_all
from .pd_integral import *  # noqa: F403
from .pd_integral import __all__ as _pd_integral_all
from .plant import *  # noqa: F403
from .plant import __all__ as _plant_all
from .protocol import *  # noqa: F403
from .protocol import __all__ as _protocol_all
from .reference import *  # noqa: F403
from .reference import __all__ as _reference_all
from .results import *  # noqa: F403
from .results import __all__ as _results_all

__all__ = [
    "exceptions",
    "models",
    "paper",
    *_model_all,
    *_derivation_all,
    *_reference_all,
    *_controller_all,
    *_plant_all,
    *_results_all,
    "linearize",
    "equilibrium",
    "feedback_analysis",
    "Equilibrium",
    "FeedbackAnalysis",
    *_pd_all,
    *_force_loop_all,
    *_protocol_all,
    *_pd_integral_all,
    *_hybrid_all,
    *_optimal_all,
    *_bandwidth_all,
    "hardware",
    "contact",
    *_hardware_all,
    *_contact_all,
    *_batch_all,
    *_batch_control_all,
    *_batch_contact_all,
]


def __getattr__(name):
    """Import :mod:`sliding.study` on first use (it pulls in the sweep machinery)."""
    if name == "study":
        return importlib.import_module(".study", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


from .task_space import *  # noqa: E402, F403
from .task_space import __all__ as _task_space_all  # noqa: E402

__all__ += [*_task_space_all]
