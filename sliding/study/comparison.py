"""The comparison protocol of the study, enforced in code: equal information, equal
implementation, matched bandwidth, one registry of designs.

The protocol (:data:`PROTOCOL`, written into ``metrics.json`` and the report)
-----------------------------------------------------------------------------
1. **Information tiers** (:data:`sliding.protocol.INFORMATION_TIERS`).  ``bounds_only``:
   every design knows only the box ``0 < alpha_i <= bar alpha_i``
   (:data:`sliding.paper.ALPHA_BOUND`); a model-based design uses its centre
   ``bar alpha / 2`` (:func:`sliding.protocol.tier_alpha`), the paper's SMC its own
   ``hat alpha = 0`` with the bounds ``bar alpha`` (the same information).
   ``nominal_model``: every design gets ``alpha_nom``, the SMC as ``alpha_nominal``.
2. **Same implementation**: the same plant, 1 kHz zero-order hold, first force reading
   ``lambda_d(0)`` and hardware for all designs: :func:`hardware_keywords` (the
   :data:`sliding.hardware.REALISTIC` preset; the velocity a design reads is
   :class:`sliding.protocol.EstimatedVelocity` of the quantized angles, its time constant
   chosen for each design by one rule, :func:`sliding.study.velocity_filter.velocity_filter_for`,
   from the design's own fastest pole) in the headline tables, the same runs with one
   shared filter :data:`VELOCITY_FILTER_TAU` (``shared_filter``) and a filter study
   (``velocity_filter_study``) beside them, ideal sensors in the second set
   (``HARDWARE``), and one short run on a compliant one-sided contact
   (:func:`compliant_contact`).
3. **Matched bandwidth, one tuning rule for the sampling rate**: every design's fastest
   closed-loop pole of its linearization at the final set point satisfies
   ``Ts |p| <= r`` with ``r`` the PD's own ``Ts max |p|`` (0.06 at 1 kHz, its poles
   ``-30, -60, -50``); the SMC's only free implementation parameter, the boundary layer
   ``epsilon``, is chosen per tier so that its fastest pole inside the layer meets the
   rule (the paper's ``epsilon = 0.05`` gives ``Ts |p| = 1.64``).  The dominant poles of every
   design are reported; they are the design's own.  The realistic hardware adds its
   dynamics to every loop (:func:`hardware_poles`: the design's velocity filter's pole
   ``-1/tau_v``, the force-sensor lag's, one sample of delay), reported per run.
   Force errors of the realistic runs: the RMS over the last :data:`FORCE_WINDOW_S`
   (``force_error_window_rms``), besides the final value; their floor is the force
   sensor's bias (an integral loop regulates the *measured* force).
4. **A Pareto view** besides the numbers: accuracy against peak torque, chattering
   (total variation of ``u`` per second) and peak force.

Adding a design is one entry of :data:`REGISTRY`: a label, a builder ``(context, tier) ->
(controller, simulate keywords)`` and a function giving its linear closed-loop poles; a
builder raises :class:`NotAvailable` with the reason when a design cannot run in a tier
or in this build.
"""

import math
import time
from dataclasses import dataclass, field

import numpy as np

from .. import paper
from ..exceptions import SlidingError
from .config import COMPLIANT_T_FINAL
from .velocity_filter import (
    FILTER_SEPARATION,
    VELOCITY_FILTER_GRID,
    VELOCITY_FILTER_RULE,
    filter_points,
    velocity_filter_for,
)

__all__ = [
    "PROTOCOL",
    "COMPARISON_DESIGNS",
    "TIERS",
    "NotAvailable",
    "DesignEntry",
    "REGISTRY",
    "ComparisonContext",
    "comparison_metrics",
    "run_comparison",
    "HARDWARE",
    "VELOCITY_FILTER_TAU",
    "hardware_keywords",
    "limit_fractions",
    "hardware_poles",
    "FORCE_WINDOW_S",
    "compliant_contact",
    "record_of",
    "manifold_poles",
    "epsilon_for_rate",
    "INTEGRATOR",
]

#: The designs of the comparison, in the order of the tables.
COMPARISON_DESIGNS = (
    "smc",
    "smc_force_loop",
    "pd",
    "pd_integral",
    "lqr",
    "computed_torque_force_pi",
    "lqg",
)
TIERS = ("bounds_only", "nominal_model")

PROTOCOL = (
    "Information: two tiers. bounds_only - every design knows only the box "
    "0 < alpha_i <= bar alpha_i (bar alpha = (1, 0.5, 0.5)); model-based designs "
    "(PD feedforward and design model, PD with integral force, computed torque, and the "
    "design models of LQR and LQG) use its centre bar alpha / 2, the paper's SMC its own "
    "hat alpha = 0 with the bounds bar "
    "alpha. nominal_model - every design gets the nominal alpha_nom = (0.8, 0.32, 0.4), "
    "the SMC as alpha_nominal (hat alpha = alpha_nom, bounds unchanged). "
    "Implementation: the same plant (true alpha = alpha_nom on the paper's trajectory), "
    "the same 1 kHz zero-order hold, the same first force reading lambda_d(0) = 10 N/m and "
    "the same hardware for every design: realistic (sliding.hardware.REALISTIC: 30 N m "
    "torque limit, 1.5e4 N m/s rate limit, encoder of 2^16 counts per revolution, "
    "force-sensor noise, bias and 1 ms lag, one sample of computation delay, Coulomb and "
    "viscous joint friction; "
    "the velocity a design reads is the filtered derivative of the quantized angles, its "
    "time constant by the velocity rule below) in the headline tables, ideal sensors (q, "
    "q' and the last sampled multiplier lambda in N/m, no limits) in the second set; one short run "
    "with a compliant one-sided contact (1e5 N/m) for every design. "
    "Bandwidth: every design is tuned for the sampling rate by one rule, Ts |p_fast| <= r "
    "with p_fast the fastest pole of its closed loop linearized at the final set point "
    "and r the PD's own Ts max|p| (poles -30, -60, -50: r = 0.06); the SMC's boundary "
    "layer epsilon is chosen to meet it (the paper's epsilon = 0.05 gives 1.64), every "
    "design's dominant poles are reported. Ts |p_fast| refers to the design's own poles: "
    "with realistic hardware the design's velocity filter (pole -1/tau_v), the "
    "force-sensor lag (pole -1000 1/s, Ts |p| = 1) and the one-sample delay are in its loop "
    "(reported per design as hardware_poles). " + VELOCITY_FILTER_RULE + " "
    "A Pareto view (max tracking error against peak "
    "torque, chattering and peak force) accompanies the table. Chattering is the total "
    "variation of the torques, sum_i sum_k |u_i(t_k+1) - u_i(t_k)|, divided by the run "
    "length (N m/s). Force errors: the realistic tables report the RMS of lambda - lambda_d "
    "over the last 0.5 s (force_error_window_rms; with encoder quantization the single "
    "final sample is not robust), the final value is kept (final_force_error); with the "
    "force-sensor bias an integral force loop drives the measured force to lambda_d, so "
    "the true force is off by the bias (0.05 N/m). Forces are given as lambda (N/m) and "
    "as the Cartesian normal force |grad psi| lambda (N; |grad psi| = 2r on the circle). "
    "A design that cannot run in a tier says why instead of numbers."
)


class NotAvailable(Exception):
    """A design that cannot run in a tier (or in this build); the message says why."""


@dataclass(frozen=True)
class DesignEntry:
    """One design of the comparison.

    Attributes
    ----------
    label : str
    build : callable
        ``build(context, tier) -> (controller, simulate_kwargs, info)``; raises
        :class:`NotAvailable`.
    poles : callable
        ``poles(context, tier, controller) -> ndarray`` of the linear closed loop at the
        final set point (without the plant's Baumgarte modes).
    reads_velocity : bool
        Whether the law reads ``q'`` (then, with realistic hardware, it gets the velocity
        estimate of :func:`sliding.study.velocity_filter.velocity_filter_for`).
    """

    label: str
    build: object
    poles: object
    reads_velocity: bool = True


@dataclass(frozen=True, eq=False)
class ComparisonContext:
    """What every design of the comparison is given (one object: equal for all).

    Attributes
    ----------
    robot, reference : the paper's robot and trajectory
    alpha_nominal, alpha_bound : tuple of float
    q_design : ndarray
        The final set point (``q1 = 15 deg`` on the circle).
    lam0 : float
        ``lambda_d`` (N/m).
    sample_time : float
    pd_filter_tau, k_f : float
    motion_poles, force_poles : tuple
    integral_pole : float
        The integral pole of the PD with integral force action (1/s).
    rate_rule : float or None
        ``r`` of the protocol (set by :func:`run_comparison` from the PD).
    velocity_filter_grid : tuple of float
        The time constants of the filter study (s; besides the rule's and the shared one;
        empty: no study).
    compliant_t_final : float
        Length of the compliant-contact runs (s; at most ``t_final``).
    cache : dict
        Designs computed once (PD gains per tier, the SMC's epsilon per design).
    """

    robot: object
    reference: object
    alpha_nominal: tuple
    alpha_bound: tuple
    q_design: np.ndarray
    lam0: float
    sample_time: float = 1e-3
    pd_filter_tau: float = 0.04
    k_f: float = 50.0
    motion_poles: tuple = (-30.0, -60.0)
    force_poles: tuple = (-50.0,)
    integral_pole: float = -10.0
    t_final: float = paper.T_FINAL
    velocity_filter_grid: tuple = VELOCITY_FILTER_GRID
    compliant_t_final: float = COMPLIANT_T_FINAL
    cache: dict = field(default_factory=dict)

    def alpha_hat(self, tier):
        """The model a model-based design may use in ``tier``."""
        from ..protocol import tier_alpha

        return tuple(
            float(v)
            for v in tier_alpha(
                tier, alpha_bound=self.alpha_bound, alpha_nominal=self.alpha_nominal
            )
        )

    def sampled(self):
        """The simulate keywords every sampled design gets."""
        lam_d0 = np.asarray(self.reference(0.0).lam, dtype=float)
        return {"sample_time": self.sample_time, "lam0_measured": lam_d0}

    @property
    def rate_rule(self):
        """``r = Ts max|p|`` of the PD's placed poles (the protocol's rule)."""
        p = np.abs(np.concatenate((self.motion_poles, self.force_poles)))
        return float(self.sample_time * np.max(p))


# --------------------------------------------------------------------------- SMC poles


def manifold_poles(robot, A, n):
    """Eigenvalues of a closed-loop Jacobian ``A`` without the constraint (Baumgarte) modes.

    A mode whose eigenvector moves the configuration off the manifold (``J v_q != 0``) is
    a mode of the simulator's constraint stabilisation, not of the controller.
    """
    w, V = np.linalg.eig(A)
    J = robot.jacobian(robot.operating_point)
    keep = []
    for k in range(w.size):
        vq = V[:n, k]
        scale = np.linalg.norm(J) * max(np.linalg.norm(vq), 1e-300)
        keep.append(np.linalg.norm(J @ vq) <= 1e-6 * scale or np.linalg.norm(vq) == 0)
    w = w[np.array(keep, dtype=bool)]
    return w[np.argsort(np.abs(w))]


def _smc_state(ctx, ctrl):
    """The closed-loop state at the final set point (an equilibrium with the exact model)."""
    from scipy.optimize import least_squares

    from ..plant import ClosedLoop

    loop = ClosedLoop(ctx.robot, ctrl, alpha=ctx.alpha_nominal)
    y0 = loop.initial_state(ctx.q_design, np.zeros(ctx.robot.n))
    sol = least_squares(lambda y: loop(4.0, y), y0, xtol=1e-14, ftol=1e-14, gtol=1e-14)
    return sol.x


def _smc_poles(ctx, ctrl):
    y = _smc_state(ctx, ctrl)
    A = paper.closed_loop_jacobian(ctx.robot, ctrl, 4.0, y, alpha=ctx.alpha_nominal)
    w = manifold_poles(ctx.robot, A, ctx.robot.n)
    return w[np.abs(w) > 1e-9 * np.max(np.abs(w))]  # the e_f integrator of Lambda2 = 0


def epsilon_for_rate(make, ctx, target):
    """The boundary layer ``epsilon`` whose fastest closed-loop pole has ``Ts |p| = target``.

    ``make(epsilon)`` builds the controller; it is linearized at its equilibrium near the
    final set point (inside the layer) on the nominal plant; the fastest pole falls
    monotonically with ``epsilon`` over the range searched (about as ``1 / epsilon``,
    which gives the first step); a secant search on ``log |p|`` against ``log epsilon``.
    Returns ``(epsilon, Ts |p_fast|)``.
    """

    def rate(eps):
        return ctx.sample_time * float(np.max(np.abs(_smc_poles(ctx, make(eps)))))

    e0 = paper.EPSILON
    r0 = rate(e0)
    if r0 <= target:
        return e0, r0
    # the layer's fast pole is about bar alpha |L^T Y1|^2 / (epsilon L^T D L): 1/epsilon
    # gives the first step, the secant the rest (two or three linearizations)
    e1 = e0 * r0 / target
    r1 = rate(e1)
    for _ in range(8):
        if abs(math.log(r1 / target)) < 2e-3:
            break
        slope = (math.log(r1) - math.log(r0)) / (math.log(e1) - math.log(e0))
        e2 = math.exp(math.log(e1) + (math.log(target) - math.log(r1)) / slope)
        e0, r0 = e1, r1
        e1, r1 = e2, rate(e2)
    return e1, r1


# --------------------------------------------------------------------------- builders


def _smc_kwargs(ctx, tier, eps):
    kw = dict(
        Lambda1=paper.LAMBDA1,
        alpha_bound=ctx.alpha_bound,
        epsilon=eps,
        switching="sat",
        force_error="multiplier",
    )
    if tier == "nominal_model":
        kw["alpha_nominal"] = ctx.alpha_nominal
    return kw


def _smc_make(ctx, tier, lambda2, force_loop):
    from ..controller import SlidingModeController
    from ..force_loop import ForceLoopSlidingController

    def make(eps):
        smc = SlidingModeController(
            ctx.robot, ctx.reference, Lambda2=lambda2, **_smc_kwargs(ctx, tier, eps)
        )
        return ForceLoopSlidingController(smc, k_f=ctx.k_f) if force_loop else smc

    return make


def _smc_builder(lambda2, force_loop):
    def build(ctx, tier):
        key = ("epsilon", lambda2, force_loop, tier)
        if key not in ctx.cache:  # the rule, per tier (the linearization depends on it)
            ctx.cache[key] = epsilon_for_rate(
                _smc_make(ctx, tier, lambda2, force_loop), ctx, ctx.rate_rule
            )
        eps, rate = ctx.cache[key]
        ctrl = _smc_make(ctx, tier, lambda2, force_loop)(eps)
        info = {"epsilon": eps, "epsilon_paper": paper.EPSILON,
                "alpha_hat": list(ctx.alpha_nominal) if tier == "nominal_model"
                else [0.0] * len(ctx.alpha_bound),
                "alpha_bound": list(ctx.alpha_bound)}  # fmt: skip
        return ctrl, ctx.sampled(), info

    return build


def _smc_pole_fn(ctx, tier, ctrl):
    return _smc_poles(ctx, ctrl)


def _pd_design(ctx, tier):
    from ..pd import design_pd

    key = ("pd", tier)
    if key not in ctx.cache:
        ctx.cache[key] = design_pd(
            ctx.robot, q0=ctx.q_design, force=ctx.lam0, motion_poles=ctx.motion_poles,
            force_poles=ctx.force_poles, derivative="force_rate", alpha=ctx.alpha_hat(tier),
        )  # fmt: skip
    return ctx.cache[key]


def _pd_build(ctx, tier):
    from ..pd import PDController

    d = _pd_design(ctx, tier)
    ctrl = PDController(
        d, ctx.robot, ctx.reference, derivatives="filter", alpha_hat=ctx.alpha_hat(tier),
        filter_tau=ctx.pd_filter_tau,
    )  # fmt: skip
    return ctrl, ctx.sampled(), {"alpha_hat": list(ctx.alpha_hat(tier)),
                                 "filter_tau_s": ctx.pd_filter_tau}  # fmt: skip


def _pd_poles(ctx, tier, ctrl):
    from ..linearization import linearize
    from ..pd import filtered_loop_poles

    sys_true = linearize(ctx.robot, ctx.q_design, ctx.lam0, form="reduced", alpha=ctx.alpha_nominal)
    return filtered_loop_poles(_pd_design(ctx, tier), ctx.pd_filter_tau, system=sys_true)


def _pdi_design(ctx, tier):
    from .. import design_pd_integral

    key = ("pd_integral", tier)
    if key not in ctx.cache:
        ctx.cache[key] = design_pd_integral(
            ctx.robot, q0=ctx.q_design, force=ctx.lam0, motion_poles=ctx.motion_poles,
            force_poles=ctx.force_poles, integral_poles=[ctx.integral_pole],
            alpha=ctx.alpha_hat(tier),
        )  # fmt: skip
    return ctx.cache[key]


def _pdi_build(ctx, tier):
    from .. import PDIntegralController

    d = _pdi_design(ctx, tier)
    lam_d0 = ctx.sampled()["lam0_measured"]
    ctrl = PDIntegralController(
        d, ctx.robot, ctx.reference, alpha_hat=ctx.alpha_hat(tier),
        filter_tau=ctx.pd_filter_tau, lam0_measured=lam_d0,
    )  # fmt: skip
    return ctrl, ctx.sampled(), {"alpha_hat": list(ctx.alpha_hat(tier)),
                                 "integral_pole": ctx.integral_pole,
                                 "filter_tau_s": ctx.pd_filter_tau}  # fmt: skip


def _pdi_poles(ctx, tier, ctrl):
    from ..linearization import linearize

    sys_true = linearize(ctx.robot, ctx.q_design, ctx.lam0, form="reduced", alpha=ctx.alpha_nominal)
    return _pdi_design(ctx, tier).closed_loop_poles(ctx.pd_filter_tau, system=sys_true)


def _ct_build(ctx, tier):
    from .. import ComputedTorqueForcePI

    lam_d0 = ctx.sampled()["lam0_measured"]
    ctrl = ComputedTorqueForcePI(
        ctx.robot, ctx.reference, motion_poles=ctx.motion_poles,
        force_pole=ctx.force_poles[0], alpha_hat=ctx.alpha_hat(tier), lam0_measured=lam_d0,
    )  # fmt: skip
    return ctrl, ctx.sampled(), {"alpha_hat": list(ctx.alpha_hat(tier)), "kp_f": ctrl.kp_f,
                                 "ki_f": ctrl.ki_f}  # fmt: skip


def _ct_poles(ctx, tier, ctrl):
    """The designed error dynamics (exact with the exact model; the placed poles)."""
    return np.concatenate((np.asarray(ctx.motion_poles, complex), [complex(ctx.force_poles[0])]))


def _scale_for_rate(rate_of, s0, target, grow=4.0):
    """The smallest scale ``s >= s0`` (to the secant's accuracy) with ``rate_of(s) <=
    target``, for a rate that falls with ``s`` (a design made slower by a larger noise or
    torque scale).  Returns ``(s, rate)``; ``s0`` when it already meets the rule."""
    r0 = rate_of(s0)
    if r0 <= target:
        return s0, r0
    e0, e1 = s0, grow * s0
    r1 = rate_of(e1)
    for _ in range(10):
        if abs(math.log(r1 / target)) < 2e-3:
            break
        if r1 == r0:
            break
        slope = (math.log(r1) - math.log(r0)) / (math.log(e1) - math.log(e0))
        e2 = math.exp(math.log(e1) + (math.log(target) - math.log(r1)) / slope)
        e0, r0 = e1, r1
        e1, r1 = e2, rate_of(e2)
    if r1 > target * (1 + 5e-3):  # the last secant step from above: one safe step up
        e1 = e1 * (r1 / target) ** 2
        r1 = rate_of(e1)
    return e1, r1


def _true_reduced(ctx):
    from ..linearization import linearize

    key = ("true_reduced",)
    if key not in ctx.cache:
        ctx.cache[key] = linearize(
            ctx.robot, ctx.q_design, ctx.lam0, form="reduced", alpha=ctx.alpha_nominal
        )
    return ctx.cache[key]


def _lqr_design(ctx, tier):
    """Bryson's LQR (:func:`sliding.design_lqr`) on the tier's model; its torque scale
    raised, if needed, until the fastest pole on the true plant meets the rule."""
    from .. import design_lqr

    key = ("lqr", tier)
    if key not in ctx.cache:
        sys_true = _true_reduced(ctx)

        def make(ts):
            return design_lqr(ctx.robot, q0=ctx.q_design, force=ctx.lam0,
                              alpha=ctx.alpha_hat(tier), torque_scale=ts)  # fmt: skip

        def rate(ts):
            p = make(ts).closed_loop_poles(system=sys_true)
            return ctx.sample_time * float(np.max(np.abs(p)))

        ts, _ = _scale_for_rate(rate, 2.0, ctx.rate_rule)
        ctx.cache[key] = (make(ts), ts)
    return ctx.cache[key]


def _lqr_build(ctx, tier):
    from .. import LQRController

    d, ts = _lqr_design(ctx, tier)
    lam_d0 = ctx.sampled()["lam0_measured"]
    ctrl = LQRController(d, ctx.robot, ctx.reference, alpha_hat=ctx.alpha_hat(tier),
                         lam0_measured=lam_d0)  # fmt: skip
    info = {"alpha_hat": list(ctx.alpha_hat(tier)), "torque_scale": ts,
            "weights": "Bryson: 1 mrad, 0.1 N/m, torque_scale N m"}  # fmt: skip
    return ctrl, ctx.sampled(), info


def _lqr_poles(ctx, tier, ctrl):
    return _lqr_design(ctx, tier)[0].closed_loop_poles(system=_true_reduced(ctx))


def _lqg_design(ctx, tier):
    """Sampled LQG (:func:`sliding.design_lqg`, measured ``q1`` and ``lambda``); its
    measurement-noise scales raised together, if needed, until the fastest pole (regulator
    and estimator, ``ln(z) / Ts``) meets the rule."""
    from .. import design_lqg

    key = ("lqg", tier)
    if key not in ctx.cache:

        def make(f):
            return design_lqg(ctx.robot, q0=ctx.q_design, force=ctx.lam0,
                              sample_time=ctx.sample_time, alpha=ctx.alpha_hat(tier),
                              position_noise=1e-4 * f, force_noise=0.01 * f)  # fmt: skip

        def rate(f):
            return ctx.sample_time * float(np.max(np.abs(make(f).closed_loop_poles())))

        f, _ = _scale_for_rate(rate, 1.0, ctx.rate_rule)
        ctx.cache[key] = (make(f), f)
    return ctx.cache[key]


def _lqg_build(ctx, tier):
    from .. import LQGController

    d, f = _lqg_design(ctx, tier)
    lam_d0 = ctx.sampled()["lam0_measured"]
    ctrl = LQGController(d, ctx.robot, ctx.reference, alpha_hat=ctx.alpha_hat(tier),
                         lam0_measured=lam_d0)  # fmt: skip
    return ctrl, ctx.sampled(), {"alpha_hat": list(ctx.alpha_hat(tier)),
                                 "measurement_noise_scale": f,
                                 "measured": "q1 and lambda (no velocity)"}  # fmt: skip


def _lqg_poles(ctx, tier, ctrl):
    return _lqg_design(ctx, tier)[0].closed_loop_poles()


def _none_poles(ctx, tier, ctrl):
    return np.zeros(0, complex)


REGISTRY = {
    "smc": DesignEntry("SMC (eps by the rate rule; paper's law, Lambda2 = 1)",
                       _smc_builder(paper.LAMBDA2, False), _smc_pole_fn),
    "smc_force_loop": DesignEntry("SMC + J^T force loop (eps by the rate rule; Lambda2 = 0, "
                                  "k_f = 50)",
                                  _smc_builder(0.0, True), _smc_pole_fn),
    "pd": DesignEntry("descriptor PD (force-rate Kd, filtered)", _pd_build, _pd_poles),
    "pd_integral": DesignEntry("descriptor PD + integral force", _pdi_build, _pdi_poles),
    "lqr": DesignEntry("LQR on the reduced descriptor model (Bryson weights)", _lqr_build,
                       _lqr_poles),
    "computed_torque_force_pi": DesignEntry("computed torque + force PI (McClamroch-Wang)",
                                            _ct_build, _ct_poles),
    "lqg": DesignEntry("sampled LQG (measures q1 and lambda, Kalman estimate)", _lqg_build,
                       _lqg_poles, reads_velocity=False),
}  # fmt: skip


# --------------------------------------------------------------------------- runs


#: The window of the force-error statistics at the end of a run (s): with encoder
#: quantization the realistic runs are chaotic at the 1e-9 rad level (a change of the
#: integrator flips quantization levels and changes the final force error by 2x), so the
#: realistic tables report the RMS over this window, not the final sample.
FORCE_WINDOW_S = 0.5


def comparison_metrics(result, robot=None, window=FORCE_WINDOW_S):
    """The comparison's metrics of one run.

    ``max_tracking_error_rad`` (``max_t max_i |q_i - q_d,i|``), ``final_force_error``
    (``|lambda(T) - lambda_d|``, N/m), ``max_force_error`` (N/m), ``peak_force``
    (``max_t |lambda|``, N/m), ``max_torque`` (``max_t max_i |u_i|``, N m),
    ``chattering`` (``sum_i TV(u_i) / T``, N m/s: total variation per second),
    ``rms_tracking_error_rad``, ``control_energy`` (``int u^T u dt``, N^2 m^2 s);
    over the last ``window`` seconds (:data:`FORCE_WINDOW_S`): ``force_error_window_rms``
    (``sqrt(mean |lambda - lambda_d|^2)``, N/m) and ``force_error_window_mean_abs``
    (``mean |lambda - lambda_d|``), ``window_torque_peak_to_peak`` (per joint, N m) and
    ``window_chattering_share`` (the window's share of ``sum_i TV(u_i)``).  With ``robot``
    (forward kinematics), the Cartesian normal force ``f = |grad psi| lambda`` (N,
    :func:`sliding.normal_force`) of the same quantities: ``final_normal_force_error_N``,
    ``force_error_window_rms_N``, ``peak_normal_force_N`` and the factor
    ``normal_force_per_lambda_m`` at the end (``2r`` on the paper's circle).
    """
    t, u = result.t, result.u
    T = float(t[-1] - t[0]) if t.size > 1 else float("nan")
    ef = result.lam - result.lam_d
    m = result.metrics
    last = t >= t[-1] - window
    efw = np.max(np.abs(ef[last]), axis=1)
    out = {
        "max_tracking_error_rad": float(np.max(np.abs(result.q - result.q_d))),
        "rms_tracking_error_rad": float(np.sqrt(np.sum(m.rms_tracking_error**2))),
        "final_force_error": float(np.max(np.abs(ef[-1]))),
        "max_force_error": float(np.max(np.abs(ef))),
        "peak_force": float(np.max(np.abs(result.lam))),
        "max_torque": float(np.max(np.abs(u))),
        "chattering": float(np.sum(np.abs(np.diff(u, axis=0))) / T),
        "control_energy": float(m.control_energy),
        "units": {
            "tracking": "rad",
            "force": "N/m (multiplier of psi = x^2 + y^2 - r^2)",
            "torque": "N m",
            "chattering": "N m/s",
            "normal_force": "N (|grad psi| lambda)",
        },  # fmt: skip
        "force_window_s": float(window),
        "force_error_window_rms": float(np.sqrt(np.mean(efw**2))),
        "force_error_window_mean_abs": float(np.mean(efw)),
        "window_torque_peak_to_peak": [float(v) for v in np.ptp(u[last], axis=0)],
        "window_chattering_share": _window_share(u, last),
    }
    if robot is not None:
        from ..task_space import normal_force

        def fn(k, lam):
            return float(np.max(np.abs(normal_force(robot, result.q[k], lam))))

        k_peak = int(np.argmax(np.max(np.abs(result.lam), axis=1)))
        idx = np.flatnonzero(last)
        efn = np.array([fn(k, ef[k]) for k in idx])
        out.update({
            "final_normal_force_error_N": fn(-1, ef[-1]),
            "force_error_window_rms_N": float(np.sqrt(np.mean(efn**2))),
            "peak_normal_force_N": fn(k_peak, result.lam[k_peak]),
            "normal_force_per_lambda_m": fn(-1, np.ones(result.lam.shape[1])),
        })  # fmt: skip
    return out


def _window_share(u, last):
    """The share of the total variation of ``u`` that falls in the window ``last``."""
    tv = np.abs(np.diff(u, axis=0))
    total = float(np.sum(tv))
    return float(np.sum(tv[last[1:]]) / total) if total > 0 else 0.0


def _poles_record(w, Ts):
    w = np.asarray(w, dtype=complex)
    if w.size == 0:
        return {"dominant_poles": [], "fastest_pole": None, "Ts_times_fastest": None}
    w = w[np.argsort(np.abs(w))]
    return {
        "dominant_poles": [[float(v.real), float(v.imag)] for v in w[:3]],
        "all_poles": [[float(v.real), float(v.imag)] for v in w],
        "fastest_pole": [float(w[-1].real), float(w[-1].imag)],
        "Ts_times_fastest": float(Ts * abs(w[-1])),
    }


#: The hardware variants of the comparison: ``"realistic"`` (the headline tables,
#: ``comparison.<tier>``) and ``"ideal"`` (``comparison.ideal.<tier>``).
HARDWARE = ("realistic", "ideal")
#: Time constant of the *shared* velocity estimate (s): every design reading ``q'`` with
#: the same filter (the ``shared_filter`` tables); the headline tables give each design its
#: own (:func:`sliding.study.velocity_filter.velocity_filter_for`).
VELOCITY_FILTER_TAU = 4e-3
#: The integrator of the ideal-hardware runs (rigid contact): one fixed RK4 step per
#: sample interval (:func:`sliding.plant.simulate`, ``method="rk4"``); its step-halving
#: estimate of the local error (``rk4_local_error_q``, rad, about 1e-15) is recorded with
#: every run, and these runs agree with ``dopri5`` to about 1e-13 rad.  The realistic
#: runs keep the adaptive ``dopri5``: with the hardware options the fixed-step runs'
#: final force error differed from ``dopri5``'s (0.008 against 0.018 N/m for the PD,
#: while ``dopri5`` at ``rtol`` 1e-8 and 1e-11 agree), and so does the compliant run
#: (the contact's fast mode).
INTEGRATOR = "rk4"
#: The compliant-contact run: Cartesian stiffness of the environment (N/m), damping ratio
#: (its length: ``ComparisonContext.compliant_t_final``, default
#: :data:`~sliding.study.config.COMPLIANT_T_FINAL`).
COMPLIANT_STIFFNESS_N_PER_M = 1e5
COMPLIANT_DAMPING_RATIO = 0.5


def hardware_keywords(variant):
    """The :func:`sliding.plant.simulate` hardware keywords of ``variant`` (the same for
    every design): ``{}`` for ``"ideal"``; for ``"realistic"`` the
    :data:`sliding.hardware.REALISTIC` actuator and friction and its sensors with the
    velocity channel handed to the protocol's estimate (``velocity="exact"`` in the
    sensor record, replaced by :class:`sliding.protocol.EstimatedVelocity` of the
    quantized angles around every controller, :data:`VELOCITY_FILTER_TAU`)."""
    import dataclasses

    from ..hardware import REALISTIC

    if variant == "ideal":
        return {}
    if variant != "realistic":
        raise ValueError(f"unknown hardware variant {variant!r}")
    return {
        "actuator": REALISTIC["actuator"],
        "sensors": dataclasses.replace(REALISTIC["sensors"], velocity="exact"),
        "friction": REALISTIC["friction"],
    }


def hardware_poles(variant, sample_time, velocity_filter=VELOCITY_FILTER_TAU):
    """The hardware's own dynamics in a design's loop: the velocity filter's pole
    ``-1/tau`` (``velocity_filter`` s; none when ``None``, a design that reads no
    velocity), the force-sensor lag's ``-1/tau_f`` and the computation delay in samples
    (the same for all), each pole with its ``Ts |p|``; ``{}`` for ``"ideal"``."""
    kw = hardware_keywords(variant)
    if not kw:
        return {}
    sensors = kw["sensors"]
    poles = []
    if velocity_filter is not None:
        poles.append({"what": "velocity filter", "pole": -1.0 / float(velocity_filter)})
    lag = getattr(sensors, "force_lag", None)
    if lag:
        poles.append({"what": "force-sensor lag", "pole": -1.0 / float(np.max(lag))})
    for p in poles:
        p["Ts_times_pole"] = float(sample_time * abs(p["pole"]))
    bias = getattr(sensors, "force_bias", 0.0)
    step = sensors.encoder_step(2) if sensors.encoder_counts is not None else None
    return {
        "poles": poles,
        "encoder_step_rad": float(np.max(step)) if step is not None else None,
        "delay_samples": int(sensors.delay_split(sample_time)[0]),
        "force_bias": float(np.max(np.abs(bias))) if bias is not None else 0.0,
        "Ts_times_fastest": max(p["Ts_times_pole"] for p in poles),
    }


def limit_fractions(u, actuator, sample_time):
    """How often the actuator's limits bind in a run: ``torque_limit_fraction`` (the
    fraction of samples ``k`` and joints ``i`` with ``|u_i(t_k)|`` at the saturation,
    within 1e-9 relative), ``rate_limit_fraction`` (the fraction of steps with
    ``|u_i(t_(k+1)) - u_i(t_k)|`` at ``rate_limit Ts``, within 1e-6 relative), the limits
    themselves and the peak ``|u|`` as a fraction of the torque limit."""
    u = np.asarray(u, dtype=float)
    out = {}
    lim = getattr(actuator, "torque_limit", None)
    if lim is not None:
        lim = np.broadcast_to(np.asarray(lim, dtype=float), u.shape[1:])
        out["torque_limit_Nm"] = float(np.min(lim))
        out["torque_limit_fraction"] = float(np.mean(np.abs(u) >= (1.0 - 1e-9) * lim))
        out["peak_torque_over_limit"] = float(np.max(np.abs(u) / lim))
    rate = getattr(actuator, "rate_limit", None)
    if rate is not None and u.shape[0] > 1:
        step = np.broadcast_to(np.asarray(rate, dtype=float), u.shape[1:]) * sample_time
        out["rate_limit_Nm_per_s"] = float(np.min(step) / sample_time)
        out["rate_limit_fraction"] = float(
            np.mean(np.abs(np.diff(u, axis=0)) >= (1.0 - 1e-6) * step)
        )
    return out


def _with_hardware(ctrl, tau):
    if tau is None:  # ideal sensors, or a design that reads no velocity
        return ctrl
    from ..protocol import EstimatedVelocity

    return EstimatedVelocity(ctrl, tau=tau)


#: How the velocity filter of a realistic run was chosen (``velocity_filter`` of a record).
_FILTER_HOW = {
    "rule": f"rule: tau_v = max(Ts, 1/(k |p_fast|)), k = {FILTER_SEPARATION:g}",
    "shared": "shared: one filter for every design",
    "study": "filter study: a grid point",
}


def _velocity_filter(ctx, entry, rec, variant, how):
    """``(tau or None, description)`` of a run: ``how`` is ``"rule"``, ``"shared"`` or a
    time constant (the filter study)."""
    if variant == "ideal":
        return None, "ideal: exact q'"
    if not entry.reads_velocity:
        return None, "none: the design reads no velocity"
    if how == "shared":
        return VELOCITY_FILTER_TAU, _FILTER_HOW["shared"]
    if how == "rule":
        poles = [complex(*z) for z in rec.get("all_poles", [])]
        if not poles:  # no linearization: the shared filter, said so
            return VELOCITY_FILTER_TAU, "shared (no poles for the rule: " + rec.get(
                "poles_error", "none"
            ) + ")"
        return velocity_filter_for(poles, ctx.sample_time), _FILTER_HOW["rule"]
    return float(how), _FILTER_HOW["study"]


def compliant_contact(ctx):
    """The environment of the compliant run: ``k = k_x / (4 r^2)`` (``psi`` units: the
    circle's ``|grad psi| = 2 r``), damping ratio :data:`COMPLIANT_DAMPING_RATIO` at the
    final set point."""
    from ..contact import Compliant

    r = {sym.name: float(v) for sym, v in ctx.robot.constants.items()}["r"]
    k = COMPLIANT_STIFFNESS_N_PER_M / (4.0 * r * r)
    return Compliant.critically_damped(ctx.robot, k, q=ctx.q_design, alpha=ctx.alpha_nominal,
                                       ratio=COMPLIANT_DAMPING_RATIO)  # fmt: skip


def _start(ctx, contact):
    """The initial configuration: the paper's ``q(0)``; with a compliant contact, at rest
    pressed into the surface with ``lambda_d(0)``
    (:meth:`sliding.contact.Compliant.pressed_configuration`), so that the true force
    starts at the common first reading."""
    if contact is None:
        return paper.Q0
    lam0 = np.asarray(ctx.reference(0.0).lam, dtype=float)
    return contact.pressed_configuration(ctx.robot, paper.Q0, lam0, alpha=ctx.alpha_nominal)


def _run_one(ctx, tier, name, variant, *, contact=None, t_final=None, velocity_filter="rule"):
    """Build, linearize and simulate one design: its record and result (or None).

    ``velocity_filter`` (realistic hardware, a design that reads ``q'``): ``"rule"`` (the
    protocol's, from the design's poles), ``"shared"`` (:data:`VELOCITY_FILTER_TAU`) or a
    time constant (s)."""
    import warnings

    from ..plant import simulate

    entry = REGISTRY[name]
    rec = {"label": entry.label, "tier": tier, "hardware": variant}
    try:
        ctrl, kw, info = entry.build(ctx, tier)
    except NotAvailable as exc:
        return {**rec, "available": False, "reason": str(exc)}, None
    rec.update({"available": True, **info})
    key = ("poles", tier, name)  # the design's own poles: the same for every run of it
    if key not in ctx.cache:
        try:
            ctx.cache[key] = _poles_record(entry.poles(ctx, tier, ctrl), ctx.sample_time)
        except (SlidingError, ArithmeticError, np.linalg.LinAlgError) as exc:
            ctx.cache[key] = {"poles_error": f"{type(exc).__name__}: {exc}"}
    rec.update(ctx.cache[key])
    tau, how = _velocity_filter(ctx, entry, rec, variant, velocity_filter)
    if variant != "ideal":
        rec["velocity_filter_s"] = tau
        rec["velocity_filter"] = how
    kw = {**kw, **hardware_keywords(variant)}
    if contact is not None:
        kw["contact"] = contact
    elif variant == "ideal" and kw.get("sample_time") is not None:
        kw["method"] = INTEGRATOR  # ideal sensors, rigid contact: the fixed step
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = simulate(
                ctx.robot, _with_hardware(ctrl, tau),
                t_final=ctx.t_final if t_final is None else t_final,
                alpha=ctx.alpha_nominal, q0=_start(ctx, contact), dq0=np.zeros(ctx.robot.n),
                **kw,
            )  # fmt: skip
    except (SlidingError, ArithmeticError, np.linalg.LinAlgError) as exc:
        rec.update({"failed": True, "failed_at_s": getattr(exc, "t", None),
                    "error": f"{type(exc).__name__}: {exc}"})  # fmt: skip
        return rec, None
    rec["failed"] = False
    rec.update(comparison_metrics(res, robot=ctx.robot))
    hw = hardware_poles(variant, ctx.sample_time, tau)
    if hw:
        rec["hardware_poles"] = hw
        if rec.get("Ts_times_fastest") is not None:
            rec["loop_Ts_times_fastest"] = max(rec["Ts_times_fastest"], hw["Ts_times_fastest"])
    if kw.get("actuator") is not None:
        rec.update(limit_fractions(res.u, kw["actuator"], ctx.sample_time))
    rec["integrator"] = kw.get("method", "dopri5" if kw.get("sample_time") else "LSODA")
    for key in ("rk4_local_error_q", "rk4_local_error_dq", "rk4_checks"):
        if key in res.info:
            rec[key] = res.info[key]
    if contact is not None:
        lost = res.lam[:, 0] <= 0.0
        rec["contact_lost_fraction"] = float(np.mean(lost))
        rec["contact_lost_samples"] = int(np.sum(lost))
        rec["contact_switches"] = int(res.info.get("contact_switches", 0))
        rec["initial_force"] = float(np.max(np.abs(res.lam[0])))
        rec["initial_force_desired"] = float(np.max(np.abs(res.lam_d[0])))
    return rec, res


def record_of(records, key, name):
    """The record of design ``name`` for a key of the ``results`` of
    :func:`run_comparison` (``tier``, ``"<variant>_<tier>"`` or ``"compliant"``)."""
    if key == "compliant":
        return records["compliant"]["designs"][name]
    if key in records and isinstance(records[key], dict) and name in records[key]:
        return records[key][name]
    variant, tier = key.split("_", 1)
    return records[variant][tier][name]


def _filter_runs(ctx, tier, name, rec, records):
    """The shared-filter run of a design (``records["shared_filter"][tier][name]``) and its
    filter study (``records["velocity_filter_study"][tier][name]``: the points of
    :func:`~sliding.study.velocity_filter.filter_points` over the grid, the rule's and the
    shared time constant, with ``chosen_by_rule`` and ``shared`` flags)."""
    shared_t = records.setdefault("shared_filter", {}).setdefault(tier, {})
    if not rec.get("available") or rec.get("velocity_filter_s") is None:
        shared_t[name] = dict(rec)  # no filter in its loop (or not run): the same record
        return
    shared, _ = _run_one(ctx, tier, name, "realistic", velocity_filter="shared")
    shared_t[name] = shared
    done = {float(rec["velocity_filter_s"]): rec, float(VELOCITY_FILTER_TAU): shared}

    def run(tau):
        if tau in done:
            return done[tau]
        return _run_one(ctx, tier, name, "realistic", velocity_filter=tau)[0]

    pts = filter_points(run, (*ctx.velocity_filter_grid, *done))
    for p in pts:
        p["chosen_by_rule"] = p["tau_s"] == float(rec["velocity_filter_s"])
        p["shared"] = p["tau_s"] == float(VELOCITY_FILTER_TAU)
    records.setdefault("velocity_filter_study", {}).setdefault(tier, {})[name] = pts


def run_comparison(ctx, designs=COMPARISON_DESIGNS, tiers=TIERS, progress=None,
                   hardware=HARDWARE, compliant=True):  # fmt: skip
    """Run every design of ``designs`` in every tier on the paper's trajectory, with every
    hardware variant, and the compliant-contact run.

    Returns
    -------
    records : dict
        ``records[tier][design]`` (realistic hardware, or the first variant of
        ``hardware``): the metrics (:func:`comparison_metrics`), the design's information
        and its poles, or ``{"available": False, "reason": ...}``;
        ``records[variant][tier][design]`` for the other variants (``"ideal"``);
        ``records["compliant"]`` (``stiffness_N_per_m``, ``damping_ratio``, ``t_final``,
        ``designs``: per design, realistic hardware, tier ``nominal_model``, with
        ``contact_lost_fraction``); plus ``records["protocol"]`` and ``"hardware"``.
        With realistic hardware the headline records have each design's own velocity
        filter (``velocity_filter_s``, by the rule of
        :func:`~sliding.study.velocity_filter.velocity_filter_for`); the same runs with the
        shared :data:`VELOCITY_FILTER_TAU` are ``records["shared_filter"][tier][design]``,
        the filter study ``records["velocity_filter_study"][tier][design]`` (a list of
        points) and the rule ``records["velocity_filter"]``.
    results : dict
        ``results[key][design]``: the :class:`~sliding.results.SimulationResult`, ``key``
        ``tier`` (headline variant), ``"<variant>_<tier>"`` or ``"compliant"``.
    """
    records = {"protocol": PROTOCOL, "rate_rule": ctx.rate_rule, "t_final_s": ctx.t_final,
               "plant_alpha": [float(v) for v in ctx.alpha_nominal]}  # fmt: skip
    paper_smc = _smc_make(ctx, "bounds_only", paper.LAMBDA2, False)(paper.EPSILON)
    rec = _poles_record(_smc_poles(ctx, paper_smc), ctx.sample_time)
    records["smc_paper_epsilon"] = {
        "epsilon": paper.EPSILON,
        "poles": rec.get("all_poles", []),
        "Ts_times_fastest": rec["Ts_times_fastest"],
    }
    records["velocity_filter"] = {
        "rule": VELOCITY_FILTER_RULE,
        "separation": FILTER_SEPARATION,
        "shared_tau_s": VELOCITY_FILTER_TAU,
        "grid_s": [float(t) for t in ctx.velocity_filter_grid],
        "lower_bound_s": ctx.sample_time,
    }
    records["hardware"] = {
        "variants": list(hardware),
        "realistic": "sliding.hardware.REALISTIC for every design: actuator 30 N m, "
        "1.5e4 N m/s; encoder of 2^16 counts per revolution (one count 9.6e-5 rad); force "
        "sensor: white noise of standard deviation 0.02 N/m per sample, bias 0.05 N/m, lag "
        "1 ms; one sample of computation delay; friction 0.3 N m Coulomb, 0.1 N m s/rad "
        "viscous. Velocity: the filtered derivative s/(tau s + 1) of the quantized angles "
        "(sliding.protocol.EstimatedVelocity), tau per design by the protocol's rule "
        f"(velocity_filter_s of each record); tau = {VELOCITY_FILTER_TAU} s for every design "
        "in the shared-filter tables",
        "velocity_filter_tau_s": VELOCITY_FILTER_TAU,
        "ideal": "exact q, q', lambda(t_k^-); no limits, delay or friction",
    }
    results = {}
    t0 = time.perf_counter()
    spent = dict.fromkeys(tiers, 0.0)  # wall time of the shared-filter runs and the study
    for vi, variant in enumerate(hardware):
        for tier in tiers:
            key = tier if vi == 0 else f"{variant}_{tier}"
            target = records.setdefault(tier, {}) if vi == 0 else (
                records.setdefault(variant, {}).setdefault(tier, {}))  # fmt: skip
            results[key] = {}
            for name in designs:
                if progress is not None:
                    progress(f"comparison: {variant} hardware, {tier}, {REGISTRY[name].label}")
                rec, res = _run_one(ctx, tier, name, variant)
                target[name] = rec
                if res is not None:
                    results[key][name] = res
                if variant == "realistic":
                    t1 = time.perf_counter()
                    _filter_runs(ctx, tier, name, rec, records)
                    spent[tier] += time.perf_counter() - t1
    if compliant:
        contact = compliant_contact(ctx)
        k, d = (float(v[0]) for v in contact.coefficients(ctx.robot.m))
        variant = hardware[0] if hardware else "ideal"
        comp = {"stiffness_N_per_m": COMPLIANT_STIFFNESS_N_PER_M, "stiffness_psi": k,
                "damping_psi": d, "damping_ratio": COMPLIANT_DAMPING_RATIO,
                "t_final": min(ctx.compliant_t_final, ctx.t_final), "tier": "nominal_model",
                "hardware": variant,
                "designs": {}}  # fmt: skip
        results["compliant"] = {}
        for name in designs:
            if progress is not None:
                progress(f"comparison: compliant contact, {REGISTRY[name].label}")
            rec, res = _run_one(ctx, "nominal_model", name, variant, contact=contact,
                                t_final=min(ctx.compliant_t_final, ctx.t_final))  # fmt: skip
            comp["designs"][name] = rec
            if res is not None:
                results["compliant"][name] = res
        records["compliant"] = comp
    records["timing_s"] = {
        tier: {"total": time.perf_counter() - t0, "shared_filter_and_filter_study": spent[tier]}
        for tier in tiers
    }  # per tier (each tier runs as its own task in the study)
    return records, results
