"""The comparison study: sliding mode (paper) against PD descriptor feedback.

:func:`run_study` runs the whole study on the paper's example and writes its output
folder; :func:`main` (``descriptor study``) is its command line.

What it does
------------
1. **Sliding-mode reproduction**: the paper's law (Section IV, sampled at 1 kHz; see
   :mod:`sliding.paper`), Figs. 2-7, the paper's two numbers next to ours, and the slow
   mode of erratum 9.
2. **Linearization and analysis** at the final set point (``q1 = 15 deg``,
   ``lambda = lambda_d = 10``): the full index-3 form and the reduced form (14)
   (:func:`sliding.linearization.linearize`), their structure and every controllability
   notion, and what proportional and PD feedback can do on each, as the toolbox's rank
   tests decide (:func:`sliding.linearization.feedback_analysis`).
3. **PD design** on the reduced form (:func:`sliding.design_pd`): motion poles
   ``-30, -60`` (the dominant ``-30`` equals the sliding-mode surface gain
   ``Lambda1 = 30``, so both designs ask for the same tracking bandwidth; ``-60``
   separates the second motion mode), force pole ``-50`` (a 20 ms force time constant,
   between the two motion modes, well below the 1 kHz sampling and above the trajectory's
   1.26 rad/s), with two derivative gains side by side: the force-rate gain
   ``Kd = [0, 0, J0^T / p_f]`` and :func:`descriptor.place_pd`'s default
   (``kd="search"``).  Both are compared on the linear closed loop under parameter errors
   (uniform scalings, random relative errors, the sweep's plants), on their gains, their
   input-disturbance-to-force gain and their realizations (exact loop, measured force
   with and without a sensor lag, sampled at 1 and 10 kHz).  The headline ``pd`` is the
   design that survives the 1 kHz realization: the force-rate gain (the toolbox default's
   proportional force gain closes the measured-force loop with a gain far above one, see
   :func:`sliding.sampled_force_loop_gain`).
4. **Implementation** on the nonlinear plant with the feedforward
   ``u_ff = hat D(q_d) q_d'' + hat B q_d' + hat G(q_d) - J(q_d)^T lambda_d`` (nominal
   parameters): the exact loop with ideal derivative measurements (continuous time) and
   the 1 kHz realization with dirty-derivative filters (``tau = 40 ms``: the sampled force
   loop has gain ``1 / (|p_f| tau) = 0.5 < 1``); the cost of the filter (force-disturbance
   experiment, filter scan).
5. **The sliding-mode variant** that fixes erratum 9: a pure motion surface
   (``Lambda2 = 0``) plus an integral force loop through ``J^T`` with ``k_f = 50 1/s``
   (:class:`sliding.ForceLoopSlidingController`).
6. **Comparison** of all designs on the paper's trajectory and force set-point, and a
   **Monte Carlo sweep** over the true parameters within and beyond the sliding-mode
   bounds (:mod:`sliding.study._sweep`: chunked tasks on processes or Dask, seeded per sample),
   with the toolbox-default PD in both realizations (``pd_toolbox``, ``pd_toolbox_exact``).

Output folder
-------------
``report.md`` (the account, linking the figures), ``metrics.json``, the figures
(``paper_fig2.png`` ... ``paper_fig7.png``, ``compare_*.png``, ``disturbance.png``,
``pd_filter_scan.png``, ``pd_linear_robustness.png``, ``robustness_*.png``),
``<design>_timeseries.npz`` for ``smc``, ``smc_force_loop``, ``pd``, ``pd_exact`` and
``pd_toolbox_exact`` (arrays
``t, q, dq, lam, u, q_d, lam_d, psi``, one row per sample: for the sampled designs row
``k`` is the state at ``t_k`` with the torque ``u_k`` applied from ``t_k`` on and
``lam = lambda(t_k^+)``), and ``robustness_samples.npz`` (the sweep table).

``metrics.json`` is nested: a dotted name such as ``smc.max_tracking_error_rad`` means
``metrics["smc"]["max_tracking_error_rad"]``.  Tracking errors are in rad (maximum over
the joints), force errors in multiplier units (``lambda``, as the paper's Fig. 4;
``f2 = -2 l1 l2 sin(q2*) lambda``).
"""

from .cli import add_study_arguments, main, register, run_study_cli
from .config import (
    DEFAULT_CONFIG,
    DEFAULT_SAMPLES,
    DESIGN_LABELS,
    DESIGN_Q1_DEG,
    FORCE_LOOP_GAIN,
    FORCE_POLES,
    MOTION_POLES,
    PD_FILTER_TAU,
    QUICK_CHANGES,
    QUICK_SAMPLES,
    SCALE_RANGE,
    StudyConfig,
)
from .metrics import design_metrics
from .run import StudyResult, run_study

__all__ = [
    "StudyResult",
    "run_study",
    "design_metrics",
    "add_study_arguments",
    "run_study_cli",
    "main",
    "register",
    "StudyConfig",
    "DEFAULT_CONFIG",
    "DESIGN_LABELS",
    "MOTION_POLES",
    "FORCE_POLES",
    "PD_FILTER_TAU",
    "FORCE_LOOP_GAIN",
    "DESIGN_Q1_DEG",
    "DEFAULT_SAMPLES",
    "QUICK_CHANGES",
    "QUICK_SAMPLES",
    "SCALE_RANGE",
]
