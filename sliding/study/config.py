"""The configuration of the comparison study: every choice in one frozen object.

:class:`StudyConfig` holds the design point, the poles, the filter and the force-loop gain,
the experiments' settings, the number of sweep samples and the labels of the designs;
:data:`DEFAULT_CONFIG` is the study of the documentation (``descriptor study``).  The
module constants (:data:`MOTION_POLES`, :data:`DESIGN_LABELS`, ...) are its fields, kept
under their names for the code that reads them.  Why these values: the module notes of
:mod:`sliding.study` and the study page of the documentation.
"""

import math
from dataclasses import dataclass, field, replace
from types import MappingProxyType

from .velocity_filter import VELOCITY_FILTER_GRID

__all__ = [
    "StudyConfig",
    "COMPLIANT_T_FINAL",
    "DEFAULT_CONFIG",
    "DESIGN_LABELS",
    "REALIZATIONS",
    "RUN_DESIGNS",
    "SWEEP_DESIGNS",
    "MOTION_POLES",
    "FORCE_POLES",
    "PD_FILTER_TAU",
    "FORCE_LOOP_GAIN",
    "DESIGN_Q1_DEG",
    "DEFAULT_SAMPLES",
    "QUICK_SAMPLES",
    "QUICK_CHANGES",
    "SCALE_RANGE",
]

#: Final set point of the paper's trajectory, where the PD design linearizes (deg).
DESIGN_Q1_DEG = 15.0
#: PD poles (1/s): motion on the manifold, contact force.
MOTION_POLES = (-30.0, -60.0)
FORCE_POLES = (-50.0,)
#: Time constant of the PD derivative filter of the 1 kHz realization (s).
PD_FILTER_TAU = 0.04
#: Gain of the integral force loop of the sliding-mode variant (1/s).
FORCE_LOOP_GAIN = 50.0
#: Range of the scale factors of the true parameters in the sweep.
SCALE_RANGE = (0.5, 2.0)
DEFAULT_SAMPLES = 200
#: Default length of the protocol comparison's compliant-contact runs (s).
COMPLIANT_T_FINAL = 1.5
QUICK_SAMPLES = 8
#: What ``--quick`` changes (a smoke test of the whole pipeline, not the study's numbers):
#: the fields of :class:`StudyConfig` it replaces, besides ``samples = QUICK_SAMPLES``.
QUICK_CHANGES = MappingProxyType(
    {
        "comparison_t_final": 1.0,
        "disturbance_max_t_final": 1.25,
        "random_draws": 20,
        "figure_dpi": 60,
        "velocity_filter_grid": (),
        "comparison_compliant_t_final": 0.25,
    }
)
#: The designs and their names in the report.
DESIGN_LABELS = MappingProxyType(
    {
        "smc": "SMC (paper eps = 0.05, 1 kHz)",
        "smc_force_loop": "SMC + J^T force loop (paper eps = 0.05, 1 kHz)",
        "pd": "PD (1 kHz, filtered derivative)",
        "pd_exact": "PD (exact loop, ideal sensors)",
        "pd_toolbox": "PD, toolbox-default Kd (1 kHz, filtered derivative)",
        "pd_toolbox_exact": "PD, toolbox-default Kd (exact loop, ideal sensors)",
    }
)
#: How each design is realized (the ``realization`` field of its metrics).
REALIZATIONS = MappingProxyType(
    {
        "smc": "sampled 1 kHz, last measured force (the paper's law, multiplier reading)",
        "smc_force_loop": (
            "sampled 1 kHz; Lambda2 = 0 surface plus k_f J^T int(lambda - lambda_d)"
        ),
        "pd": "sampled 1 kHz, dirty-derivative filter on the measured force",
        "pd_exact": "continuous time, algebraic loop solved exactly (ideal q'' and lambda')",
        "pd_toolbox": "as pd, with the gains of place_pd's default derivative gain",
        "pd_toolbox_exact": "as pd_exact, with the gains of place_pd's default derivative gain",
    }
)
#: The designs simulated on the paper's trajectory (time series saved).
RUN_DESIGNS = ("smc", "smc_force_loop", "pd", "pd_exact", "pd_toolbox_exact")
#: The designs of the Monte Carlo sweep.
SWEEP_DESIGNS = ("smc", "smc_force_loop", "pd")

#: The realizations of the realization check: key, description, controller, simulate
#: keywords.
REALIZATION_CHECKS = (
    ("exact", "exact loop, ideal q'' and λ' (continuous)", "exact", {"sample_time": None}),
    ("filter_continuous", "filtered derivative, instantaneous force reading (continuous)",
     "filter", {"sample_time": None}),
    ("filter_sensor_lag_1ms", "filtered derivative, 1 ms force-sensor lag (continuous)",
     "filter", {"sample_time": None, "sensor_tau": 1e-3}),
    ("filter_1kHz", "filtered derivative, 1 kHz, last measured force", "filter",
     {"sample_time": 1e-3}),
    ("filter_10kHz", "filtered derivative, 10 kHz, last measured force", "filter",
     {"sample_time": 1e-4}),
)  # fmt: skip


@dataclass(frozen=True)
class StudyConfig:
    """Every choice of the comparison study (frozen; change one with :meth:`replace`).

    Attributes
    ----------
    design_q1_deg : float
        Joint 1 at the design point (deg); the force there is the paper's ``lambda_d``.
    motion_poles, force_poles : tuple of float
        The PD poles (1/s).
    pd_filter_tau : float
        Time constant of the dirty-derivative filter of the 1 kHz PD (s).
    force_loop_gain : float
        ``k_f`` of the sliding-mode variant's integral force loop (1/s).
    scale_range : tuple of float
        Range of the scale factors of the true parameters (sweep, uniform scalings).
    samples : int
        Monte Carlo samples of the sweep.
    seed : int
        Seed of the sweep and of the random experiments.
    quick : bool
        The ``--quick`` run (recorded in ``metrics.json``).
    sample_time : float
        Sampling period of the 1 kHz realizations (s).
    random_errors : tuple of float
        Relative parameter errors of the random linear robustness scan.
    random_draws : int
        Draws per level of that scan.
    disturbance, disturbance_t : tuple of float
        Step input disturbance (N m) and (step time, shortest final time) of its
        experiment (s).
    disturbance_time_constants : float
        A design with a known slow mode (the SMC's erratum-9 mode, 12 s) runs until this
        many of its time constants have passed after the step, so that its final values
        are settled ones.
    filter_scan : tuple of float
        Filter time constants of the filter scan (s).
    realization_window : float
        Length of the realization check on the paper's trajectory (s).
    comparison_t_final : float or None
        Length of the protocol comparison's runs (s; ``None``: the paper's 5 s).
    comparison_compliant_t_final : float
        Length of the comparison's compliant-contact runs (s; at most the length of its
        runs; default :data:`COMPLIANT_T_FINAL`).
    velocity_filter_grid : tuple of float
        The velocity-filter time constants of the comparison's filter study (s), besides
        the rule's and the shared one (:mod:`sliding.study.velocity_filter`; ``()``: only
        those two).
    disturbance_max_t_final : float or None
        Upper bound on the length of the disturbance experiment's runs (s; ``None``: none,
        the SMC runs its five slow time constants).
    figure_dpi : int
        Resolution of the figures.
    analysis_trials : int
        Random PD gains tried by :func:`sliding.feedback_analysis`.
    run_designs, sweep_designs, disturbance_designs : tuple of str
        The designs run on the paper's trajectory, in the sweep and in the disturbance
        experiment.
    labels, realizations : mapping of str to str
        Name and realization of each design in the report and the metrics.
    """

    design_q1_deg: float = DESIGN_Q1_DEG
    motion_poles: tuple = MOTION_POLES
    force_poles: tuple = FORCE_POLES
    pd_filter_tau: float = PD_FILTER_TAU
    force_loop_gain: float = FORCE_LOOP_GAIN
    scale_range: tuple = SCALE_RANGE
    samples: int = DEFAULT_SAMPLES
    seed: int = 0
    quick: bool = False
    sample_time: float = 1e-3
    random_errors: tuple = (0.01, 0.05, 0.10)
    random_draws: int = 200
    disturbance: tuple = (1.0, 1.0)
    disturbance_t: tuple = (0.25, 0.75)
    disturbance_time_constants: float = 5.0
    filter_scan: tuple = (0.01, 0.015, 0.025, 0.04, 0.08)
    realization_window: float = 0.5
    comparison_t_final: float = None
    comparison_compliant_t_final: float = COMPLIANT_T_FINAL
    velocity_filter_grid: tuple = VELOCITY_FILTER_GRID
    disturbance_max_t_final: float = None
    figure_dpi: int = 110
    analysis_trials: int = 20
    run_designs: tuple = RUN_DESIGNS
    sweep_designs: tuple = SWEEP_DESIGNS
    disturbance_designs: tuple = RUN_DESIGNS
    labels: MappingProxyType = field(default_factory=lambda: DESIGN_LABELS, repr=False)
    realizations: MappingProxyType = field(default_factory=lambda: REALIZATIONS, repr=False)

    @property
    def design_q1(self):
        """Joint 1 at the design point (rad)."""
        return math.radians(self.design_q1_deg)

    def replace(self, **changes):
        """A copy with some fields changed.

        Examples
        --------
        >>> from sliding.study import DEFAULT_CONFIG
        >>> DEFAULT_CONFIG.replace(samples=16, quick=True).samples
        16
        """
        return replace(self, **changes)


#: The study of the documentation.
DEFAULT_CONFIG = StudyConfig()
