"""Monte Carlo robustness sweep of the study: designs, sampling, chunked parallel runs.

Sampling
--------
Sample ``i`` draws its true parameters from its own generator
``numpy.random.default_rng(SeedSequence(seed, spawn_key=(i,)))`` (the ``i``-th child of
``SeedSequence(seed)``), so every result depends only on ``(seed, i)``, never on the
number of workers, the chunking or the completion order.  Even samples lie *within* the
sliding-mode bounds (``alpha_i = s_i alpha_nom_i`` with ``s_i`` uniform in
``[s_low, bar alpha_i / alpha_nom_i)``, so ``|alpha_i| < bar alpha_i``, the hypothesis of
the paper's theorem), odd samples *beyond* them (``s_i`` uniform in ``[s_low, s_high]``,
redrawn until at least one bound is violated).  ``bound_ratio = max_i alpha_i / bar
alpha_i`` (``< 1`` within) is the abscissa of the break-down plots.

Execution
---------
Samples are grouped in chunks; each chunk is one task, ``run_chunk(config, indices)``,
which simulates every design on every sample of the chunk and returns only a small table
of scalar metrics (no time series leave the worker).  Tasks go to a
``concurrent.futures`` executor (a ``ProcessPoolExecutor`` by default: the Fortran
integrators of :mod:`scipy.integrate` keep global state, so processes, not threads) or to
a Dask ``distributed`` client (imported lazily; optional dependency ``dask``); results are
written into the table by sample index as they arrive, and a progress callback is called
per chunk.  Memory is ``O(samples x metrics)``: 100,000 samples of three designs take
about 30 MB.  Within a chunk the designs that have a batched realization
(:mod:`sliding.batch`: the sampled sliding-mode, force-loop and filtered PD laws, and the
continuous exact PD) are simulated for all the chunk's samples together
(``engine="batch"``, the default; fixed-step RK4, agreeing with the adaptive per-sample
runs to about 1e-13 rad for the sampled designs and 5e-7 rad for the exact PD, below 1e-6
rad with a lagging force sensor, whose filter the engine integrates exactly, so a short
lag needs no shorter steps); the others run one
adaptive simulation per sample (``engine="per-sample"`` for all).  The physical sampler is
batched too: every sample keeps its own link lengths (the constants of the plant, of the
controllers' kernels and of the PD's feedforward; the joint reference is the same for
every length, ``q2_d = q2*`` on the circle of radius ``r(l1, l2)``), its friction, its
``epsilon``, its sensor lag and its environment: the sampled contact stiffness acts
through the compliant one-sided contact of :mod:`sliding.contact` (both engines: the
batched one in :mod:`sliding.batch_contact`, each sample's Runge-Kutta steps from its own
contact mode and lag, so that its result does not depend on the chunk; every run starts
preloaded with ``lambda_d(0)``, see :func:`make_controller`);
samples are grouped by sampling period, by lag and by the kind of contact, and
:func:`run_sweep` gives each task the samples of one group (a batch costs about its
number of steps, whatever its width).  The default ranges
(:data:`~sliding.study.physical.DEFAULT_RANGES`) draw the period from 0.5, 1 and 2 ms,
``epsilon`` log-uniformly in 0.025 .. 0.1 and the lag uniformly in 0.1 .. 2 ms.  The table
reports per sample ``contact_switches`` and ``contact_losses``.
"""

import math
import os
import time
from dataclasses import dataclass

import numpy as np

from ..exceptions import ArgumentError, SlidingError
from .physical import (
    CONTACT_DAMPING_RATIO,
    DEFAULT_RANGES,
    IMPLEMENTATION_COLUMNS,
    PHYSICAL_COLUMNS,
    PhysicalRanges,
    bound_ratio,
    draw_physical,
    nominal_parameters,
)

__all__ = [
    "DESIGNS",
    "SWEEP_METRICS",
    "SweepConfig",
    "SweepResult",
    "SAMPLERS",
    "sample_parameters",
    "sample_plant",
    "make_controller",
    "simulate_design",
    "run_chunk",
    "run_sweep",
]

#: The designs a sweep can run (``pd_toolbox*``: the second pair of PD gains of the config).
DESIGNS = ("smc", "smc_force_loop", "pd", "pd_exact", "pd_toolbox", "pd_toolbox_exact")
#: The scalar metrics kept per sample and design.
SWEEP_METRICS = (
    "max_tracking_error_rad",
    "rms_tracking_error_rad",
    "final_force_error",
    "max_force_error",
    "rms_force_error",
    "control_energy",
    "chattering",
    "max_constraint_drift",
    "contact_switches",
    "contact_losses",
    "failed",
)
_PARAM_COLUMNS = ("index", "within_bounds", "bound_ratio", "alpha", "beta", "eta")
_PLANT_COLUMNS = (*PHYSICAL_COLUMNS, *IMPLEMENTATION_COLUMNS)
#: How the true plants are drawn: ``"physical"`` (masses, lengths, centres of mass,
#: payload; :mod:`sliding.study.physical`) or ``"scale"`` (``alpha_i = s_i alpha_nom,i``,
#: the earlier sampler, which also produces ``alpha beta < eta^2``: no rigid arm).
SAMPLERS = ("physical", "scale")
_MAX_REDRAWS = 100_000


@dataclass(frozen=True)
class SweepConfig:
    """Everything a worker needs to rebuild the designs and draw the samples (picklable).

    Attributes
    ----------
    seed : int
    designs : tuple of str
        Subset of :data:`DESIGNS`.
    alpha_nominal, alpha_bound : tuple of float
        Nominal parameters (the PD feedforward) and the sliding-mode bounds ``bar alpha``.
    scale_low, scale_high : float
        Range of the scale factors ``s_i`` (see the module notes).
    pd_Kp, pd_Kd : tuple of tuple of float
        The PD gains of ``"pd"`` and ``"pd_exact"`` (from :func:`sliding.design_pd`).
    pd_filter_tau : float
        Time constant of the PD derivative filter (s).
    k_f : float
        Gain of the force loop of ``"smc_force_loop"`` (1/s).
    t_final : float
        Length of each simulation (s; the paper's 5 s by default).
    pd_toolbox_Kp, pd_toolbox_Kd : tuple of tuple of float, optional
        The second pair of PD gains, run by ``"pd_toolbox"`` (1 kHz, filtered derivative)
        and ``"pd_toolbox_exact"`` (exact loop); the study passes the design with
        :func:`descriptor.place_pd`'s default derivative gain.  Required by those designs.
    """

    seed: int
    designs: tuple
    alpha_nominal: tuple
    alpha_bound: tuple
    scale_low: float
    scale_high: float
    pd_Kp: tuple
    pd_Kd: tuple
    pd_filter_tau: float
    k_f: float
    t_final: float = 5.0
    pd_toolbox_Kp: tuple = None
    pd_toolbox_Kd: tuple = None
    sampler: str = "physical"
    ranges: object = None

    def __post_init__(self):
        designs = tuple(self.designs)
        bad = [d for d in designs if d not in DESIGNS]
        if bad or not designs or len(set(designs)) != len(designs):
            raise ArgumentError(
                f"unknown design(s) {bad} or repeated/empty designs {designs}; choose from "
                f"{DESIGNS}"
            )
        object.__setattr__(self, "designs", designs)
        if self.sampler not in SAMPLERS:
            raise ArgumentError(f"sampler must be one of {SAMPLERS}, got {self.sampler!r}")
        if self.ranges is None:
            object.__setattr__(self, "ranges", DEFAULT_RANGES)
        elif not isinstance(self.ranges, PhysicalRanges):
            raise ArgumentError(f"ranges must be a PhysicalRanges, got {self.ranges!r}")
        if any(d.startswith("pd_toolbox") for d in designs) and (
            self.pd_toolbox_Kp is None or self.pd_toolbox_Kd is None
        ):
            raise ArgumentError(
                "the designs 'pd_toolbox' and 'pd_toolbox_exact' need the gains "
                "pd_toolbox_Kp and pd_toolbox_Kd"
            )
        if not 0 < self.scale_low < self.scale_high:
            raise ArgumentError(
                f"need 0 < scale_low < scale_high, got {self.scale_low}, {self.scale_high}"
            )
        for name in ("pd_filter_tau", "k_f", "t_final"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ArgumentError(f"{name} must be positive, got {v!r}")

    def columns(self):
        """Names of the columns of the result table."""
        cols = list(_PARAM_COLUMNS) + list(_PLANT_COLUMNS)
        for d in self.designs:
            cols += [f"{d}.{m}" for m in SWEEP_METRICS]
        return tuple(cols)


@dataclass(frozen=True, eq=False)
class SweepResult:
    """The table of a sweep and its summary.

    Attributes
    ----------
    config : SweepConfig
    table : ndarray, (samples, columns)
        One row per sample, columns :meth:`SweepConfig.columns` (``index``,
        ``within_bounds``, ``bound_ratio``, ``alpha``, ``beta``, ``eta``, then
        ``<design>.<metric>``).
    summary : dict
        Per design: worst, mean, median, 95th percentile and spread of each metric, over
        all samples, within and beyond the bounds, and the failure count.
    wall_time : float
    backend : str
        ``"serial"``, ``"processes (N workers)"``, ``"dask (<address>)"`` or the
        executor's class name.
    """

    config: SweepConfig
    table: np.ndarray
    summary: dict
    wall_time: float
    backend: str

    def column(self, name):
        """One column of :attr:`table` by name."""
        return self.table[:, self.config.columns().index(name)]

    def __repr__(self):
        return (
            f"SweepResult(samples={self.table.shape[0]}, designs={self.config.designs}, "
            f"backend={self.backend!r}, wall_time={self.wall_time:.3g} s)"
        )


# --------------------------------------------------------------------------- sampling


def sample_plant(config, index):
    """The true plant of sample ``index`` (deterministic in ``(config.seed, index)``).

    Returns
    -------
    values : dict of str to float
        The physical and implementation columns (:mod:`sliding.study.physical`); with the
        ``"scale"`` sampler the paper's physical set and implementation values.
    alpha : numpy.ndarray
        ``(alpha, beta, eta)``.
    within : bool
        ``alpha_i < bar alpha_i`` for every ``i`` (even samples are drawn within the
        bounds, odd samples beyond them, by redrawing).
    ratio : float
        ``max_i alpha_i / bar alpha_i``.
    """
    rng = np.random.default_rng(np.random.SeedSequence(config.seed, spawn_key=(int(index),)))
    bound = np.asarray(config.alpha_bound, dtype=float)
    within = index % 2 == 0
    if config.sampler == "scale":
        alpha, within, ratio = _scaled_parameters(config, rng, within)
        values = _paper_values(config)
        return values, alpha, within, ratio
    for _ in range(_MAX_REDRAWS):
        smp = draw_physical(rng, config.ranges)
        alpha = np.asarray(smp.alpha, dtype=float)
        ok = bool(np.all(alpha < bound))
        if ok == within:
            return dict(smp.values), alpha, bool(within), bound_ratio(alpha, bound)
    raise ArgumentError(
        f"the physical ranges give no plant {'within' if within else 'beyond'} the bounds "
        f"{tuple(bound)} in {_MAX_REDRAWS} draws"
    )


def _paper_values(config):
    from ..models import PAPER_PHYSICAL

    P = PAPER_PHYSICAL
    r = config.ranges
    v = {"l1": P["l1"], "l2": P["l2"], "m1": P["m1"], "m2": P["m2"], "lc1": P["l1"],
         "lc2": P["l2"], "k2": 0.0, "payload": 0.0}  # fmt: skip
    for name in IMPLEMENTATION_COLUMNS:
        v[name] = float(getattr(r, name)[0])
    return v


def _scaled_parameters(config, rng, within):
    nom = np.asarray(config.alpha_nominal, dtype=float)
    bound = np.asarray(config.alpha_bound, dtype=float)
    limit = bound / nom
    if within:
        s = rng.uniform(config.scale_low, np.minimum(limit, config.scale_high))
    else:
        if not np.any(limit < config.scale_high):
            raise ArgumentError("scale_high does not reach beyond the bounds")
        while True:
            s = rng.uniform(config.scale_low, config.scale_high, size=nom.size)
            if np.any(s >= limit):
                break
    alpha = s * nom
    return alpha, bool(within), float(np.max(alpha / bound))


def sample_parameters(config, index):
    """``(alpha_true, within_bounds, bound_ratio)`` of sample ``index`` (deterministic).

    The grouped parameters of :func:`sample_plant` (which also gives the physical values).
    """
    _, alpha, within, ratio = sample_plant(config, index)
    return alpha, within, ratio


# --------------------------------------------------------------------------- designs


class _MemoReference:
    """A :class:`~sliding.reference.Reference` that remembers every point it computed.

    The sampled simulations of all designs and samples ask for the same instants
    ``k Ts``; the Newton solve for ``q2_d`` is done once per instant and process (at most
    ``maxsize`` points are kept).
    """

    def __init__(self, reference, maxsize=50_000):
        self._ref = reference
        self.robot = reference.robot
        self._memo = {}
        self._maxsize = maxsize

    def __call__(self, t):
        t = float(t)
        p = self._memo.get(t)
        if p is None:
            p = self._ref(t)
            if len(self._memo) < self._maxsize:
                self._memo[t] = p
        return p


@dataclass(frozen=True)
class _Gains:
    """The PD gains as the controller needs them (a :class:`ForceMotionPD` stand-in)."""

    Kp: np.ndarray
    Kd: np.ndarray
    independent: tuple
    derivative: str = "force_rate"


_WORKER = {}
#: The environments of the samples, keyed by lengths, stiffness and true parameters (the
#: designs of a sample share one; bounded).
_ENVIRONMENTS = {}


def _setup():
    """The paper's robot and a memoizing reference, built once per process."""
    st = _WORKER.get("setup")
    if st is None:
        from .. import paper

        robot = paper.robot()
        st = (robot, _MemoReference(paper.reference(robot)))
        _WORKER["setup"] = st
    return st


def _plant_setup(values):
    """The robot with the lengths of ``values`` and its memoizing reference (cached)."""
    from .. import paper

    key = ("robot", float(values["l1"]), float(values["l2"]))
    st = _WORKER.get(key)
    if st is None:
        robot = paper.robot(l1=float(values["l1"]), l2=float(values["l2"]))
        st = (robot, _MemoReference(paper.reference(robot)))
        if len(_WORKER) > 64:  # one robot per sample: keep the cache small
            for k in [k for k in _WORKER if k != "setup"]:
                del _WORKER[k]
        _WORKER[key] = st
    return st


def _environment(plant, robot, k_x, alpha_true, lam_d0):
    """``(contact, q0)`` of a compliant sample: its environment on its own arm and its
    preloaded start (memoized: every design of the sample gets the same)."""
    from .. import paper
    from .physical import environment_contact

    lengths = (float(plant["l1"]), float(plant["l2"])) if "l1" in plant else None
    key = (lengths or id(robot), k_x, tuple(map(float, alpha_true)))
    out = _ENVIRONMENTS.get(key)
    if out is None:
        arm = _plant_setup(plant)[0] if lengths is not None else robot
        contact = environment_contact(arm, k_x, alpha=alpha_true, ratio=CONTACT_DAMPING_RATIO)
        q0 = contact.pressed_configuration(arm, paper.Q0, lam_d0, alpha=alpha_true)
        if len(_ENVIRONMENTS) > 4096:
            _ENVIRONMENTS.clear()
        out = _ENVIRONMENTS[key] = (contact, q0)
    return out[0], out[1].copy()


def make_controller(
    name, config, alpha_true, *, robot=None, reference=None, alpha_hat=None, plant=None
):
    """The controller of design ``name`` and the keywords of its simulation.

    Parameters
    ----------
    name : str
        One of :data:`DESIGNS`.
    config : SweepConfig
    alpha_true : sequence of float
        The plant's parameters (used only by the exact-loop PD, which needs the plant's
        model to solve its algebraic loop).
    robot, reference : optional
        The robot (its kinematics are known to every design) and the reference; default
        the paper's.
    alpha_hat : sequence of float, optional
        The nominal model the model-based designs use (default ``config.alpha_nominal``).
    plant : dict, optional
        The implementation columns of the sample (``sample_time``, ``epsilon``,
        ``sensor_tau``); default the paper's 1 kHz, ``epsilon = 0.05``, no lag.

    Returns
    -------
    controller, dict
        The second item holds the :func:`sliding.plant.simulate` keywords of the design's
        realization (``sample_time``, ``lam0_measured``, ``sensor_tau``, ``friction``: the
        sample's viscous and Coulomb joint friction, sampled designs only).  Every sampled
        design starts with the same force reading, ``lambda_d(0)`` (the force it is asked
        to hold), so that no design gets a first-sample torque kick the others do not.
        With a finite ``contact_stiffness`` (N/m) the sampled designs also get the
        compliant ``contact`` of :func:`sliding.study.physical.environment_contact` (the
        sample's own arm and true parameters, damping ratio
        :data:`~sliding.study.physical.CONTACT_DAMPING_RATIO`) and start preloaded, at
        rest and pressed in with ``lambda_d(0)`` (``q0``: the paper's start moved along
        the normal, :meth:`~sliding.contact.Compliant.pressed_configuration`), as the
        rigid runs start with that force; the continuous exact PD keeps the rigid contact
        (its law solves the rigid plant's algebraic loop).
    """
    from .. import paper
    from ..controller import SlidingModeController
    from ..force_loop import ForceLoopSlidingController
    from ..pd import PDController

    if robot is None or reference is None:
        robot, reference = _setup()
    plant = {} if plant is None else plant
    alpha_hat = config.alpha_nominal if alpha_hat is None else tuple(map(float, alpha_hat))
    Ts = float(plant.get("sample_time", 1e-3))
    eps = float(plant.get("epsilon", paper.EPSILON))
    lag = float(plant.get("sensor_tau", 0.0))
    smc_kw = dict(
        Lambda1=paper.LAMBDA1,
        alpha_bound=config.alpha_bound,
        epsilon=eps,
        switching="sat",
        force_error="multiplier",
    )
    lam_d0 = np.asarray(reference(0.0).lam, dtype=float)
    sampled = {"sample_time": Ts, "lam0_measured": lam_d0}
    if lag > 0:
        sampled["sensor_tau"] = lag
    fv = float(plant.get("viscous_friction", 0.0))
    fc = float(plant.get("coulomb_friction", 0.0))
    if fv > 0 or fc > 0:  # acts on the sampled runs (the plant's friction, unknown to all)
        from ..hardware import Friction

        sampled["friction"] = Friction(coulomb=fc, viscous=fv)
    k_x = float(plant.get("contact_stiffness", math.inf))
    if math.isfinite(k_x):  # the compliant contact on the sample's own arm
        # preloaded: pressed in with lambda_d(0), at rest
        sampled["contact"], sampled["q0"] = _environment(plant, robot, k_x, alpha_true, lam_d0)
    if name == "smc":
        ctrl = SlidingModeController(robot, reference, Lambda2=paper.LAMBDA2, **smc_kw)
        return ctrl, dict(sampled)
    if name == "smc_force_loop":
        smc = SlidingModeController(robot, reference, Lambda2=0.0, **smc_kw)
        return ForceLoopSlidingController(smc, k_f=config.k_f), dict(sampled)
    if name not in DESIGNS:
        raise ArgumentError(f"unknown design {name!r}; choose from {DESIGNS}")
    toolbox = name.startswith("pd_toolbox")
    if toolbox and (config.pd_toolbox_Kp is None or config.pd_toolbox_Kd is None):
        raise ArgumentError(f"design {name!r} needs pd_toolbox_Kp and pd_toolbox_Kd in the config")
    gains = _Gains(
        Kp=np.asarray(config.pd_toolbox_Kp if toolbox else config.pd_Kp, dtype=float),
        Kd=np.asarray(config.pd_toolbox_Kd if toolbox else config.pd_Kd, dtype=float),
        independent=tuple(robot.independent),
        derivative="toolbox" if toolbox else "force_rate",
    )
    if name in ("pd", "pd_toolbox"):
        ctrl = PDController(
            gains, robot, reference, derivatives="filter", alpha_hat=alpha_hat,
            filter_tau=config.pd_filter_tau,
        )  # fmt: skip
        return ctrl, dict(sampled)
    # "pd_exact", "pd_toolbox_exact"
    ctrl = PDController(
        gains, robot, reference, derivatives="exact", alpha_hat=alpha_hat,
        plant_alpha=alpha_true,
    )  # fmt: skip
    return ctrl, {"sample_time": None}


def simulate_design(
    name, config, alpha_true, *, robot=None, reference=None, t_final=None, alpha_hat=None,
    plant=None,
):  # fmt: skip
    """Simulate design ``name`` on the plant with the true parameters ``alpha_true``
    (keywords as :func:`make_controller`)."""
    from .. import paper
    from ..plant import simulate

    if robot is None or reference is None:
        robot, reference = _setup()
    ctrl, kw = make_controller(
        name, config, alpha_true, robot=robot, reference=reference, alpha_hat=alpha_hat,
        plant=plant,
    )  # fmt: skip
    t_final = config.t_final if t_final is None else t_final
    kw.setdefault("q0", paper.Q0)
    return simulate(robot, ctrl, t_final=t_final, alpha=alpha_true, dq0=(0.0, 0.0), **kw)


def scalar_metrics(result):
    """The :data:`SWEEP_METRICS` of one :class:`~sliding.results.SimulationResult`.

    ``contact_switches`` is the per-sample integrator's count of mode changes (0 with the
    rigid contact); ``contact_losses`` the changes from pushing to free, ``(switches +
    pushing at t = 0) // 2`` (modes alternate: exact for one contact, as the paper's).
    """
    m = result.metrics
    switches = int(result.info.get("contact_switches", 0))
    pushing0 = int(np.sum(np.asarray(result.lam[0]) > 0.0)) if switches else 0
    return {
        "max_tracking_error_rad": float(np.max(m.max_tracking_error)),
        "rms_tracking_error_rad": float(np.sqrt(np.sum(m.rms_tracking_error**2))),
        "final_force_error": float(np.max(m.final_force_error)),
        "max_force_error": float(np.max(m.max_force_error)),
        "rms_force_error": float(np.sqrt(np.sum(m.rms_force_error**2))),
        "control_energy": float(m.control_energy),
        "chattering": float(np.sum(m.chattering)),
        "max_constraint_drift": float(m.constraint_drift),
        "contact_switches": float(switches),
        "contact_losses": float((switches + pushing0) // 2),
        "failed": 0.0,
    }


#: Simulation keywords that the batched engine takes from :func:`make_controller`.
_BATCH_KEYWORDS = frozenset(
    {"sample_time", "lam0_measured", "sensor_tau", "friction", "contact", "q0"}
)


def _sample_robots(config, values):
    """Per sample: the robot constants (the sample's lengths) and the nominal model on its
    measured kinematics (physical sampler); ``(None, [None] * S)`` for the scale sampler."""
    if config.sampler != "physical":
        return None, [None] * len(values)
    consts = np.array([_plant_setup(v)[0]._cl for v in values], dtype=float)
    ahats = [nominal_parameters(v["l1"], v["l2"]) for v in values]
    return consts, ahats


def _batch_group_key(kw):
    """Samples simulated together: same period, same kind of force reading, same kind of
    contact."""
    return (kw.get("sample_time"), "sensor_tau" in kw, "contact" in kw)


def _run_batched(config, draws):
    """``{design: rows}`` of the designs that have a batched realization
    (:mod:`sliding.batch`): their samples stepped together.

    Every sample keeps its own plant: parameters ``alpha``, robot constants (its link
    lengths: plant, controller kernels and the PD's feedforward), joint friction, the
    SMC's ``epsilon``, the force-sensor lag and the sampling rate.  Samples are grouped by
    sampling period and by whether their force sensor lags (one batch per group, the
    sampled designs of a group stacked in one batch; a continuous design alone).  A
    design without a batched law (or with other simulation keywords) is left out and runs
    sample by sample.
    """
    from .. import paper
    from ..batch import simulate_batch
    from ..batch_control import batch_controller

    robot, reference = _setup()
    values = [d[0] for d in draws]
    alphas = np.array([d[1] for d in draws], dtype=float)
    S, n, m = alphas.shape[0], robot.n, robot.m
    consts, ahats = _sample_robots(config, values)
    groups = {}  # (continuous, Ts, lag) -> list of (name, sample indices, controllers, kws)
    for name in config.designs:
        made = [
            make_controller(name, config, alphas[s], robot=robot, reference=reference,
                            alpha_hat=ahats[s], plant=values[s])
            for s in range(S)
        ]  # fmt: skip
        if any(set(kw) - _BATCH_KEYWORDS for _, kw in made):
            continue
        by_key = {}
        for s, (_, kw) in enumerate(made):
            by_key.setdefault(_batch_group_key(kw), []).append(s)
        parts = []
        for key, idx in by_key.items():
            ctrl = batch_controller([made[s][0] for s in idx])
            if ctrl is None:
                break
            parts.append((key, idx, ctrl, [made[s][1] for s in idx]))
        else:
            for key, idx, ctrl, kws in parts:
                cont = key[0] is None
                gk = (name, *key) if cont else (None, *key)
                groups.setdefault(gk, []).append((name, idx, ctrl, kws))
    out = {}
    common = dict(t_final=config.t_final, dq0=(0.0, 0.0))
    for key, group in groups.items():
        Ts, lag = key[1], key[2]
        idx = np.concatenate([np.asarray(g[1], dtype=int) for g in group])
        kws = [kw for g in group for kw in g[3]]
        fr = [kw.get("friction") for kw in kws]
        kw_batch = {}
        if any(f is not None for f in fr):
            co = [f.coefficients(n) if f is not None else (np.zeros(n), np.zeros(n), None)
                  for f in fr]  # fmt: skip
            widths = {float(w_) for c_ in co if c_[2] is not None for w_ in c_[2]}
            if len(widths) != 1:
                raise ArgumentError(f"one Coulomb width per batch, got {sorted(widths)}")
            kw_batch.update(
                friction_coulomb=np.array([c_[0] for c_ in co]),
                friction_viscous=np.array([c_[1] for c_ in co]),
                coulomb_velocity=widths.pop(),
            )  # fmt: skip
        if lag:  # integrated exactly by the engine: no shorter steps for a short lag
            kw_batch["sensor_tau"] = np.array([kw["sensor_tau"] for kw in kws])
        if key[3]:  # the compliant contact: each sample's own stiffness and damping
            kd = [kw["contact"].coefficients(m) for kw in kws]
            kw_batch["contact_stiffness"] = np.array([v[0] for v in kd])
            kw_batch["contact_damping"] = np.array([v[1] for v in kd])
            kw_batch["q0"] = np.array([kw["q0"] for kw in kws])
        else:
            kw_batch["q0"] = paper.Q0
        if consts is not None:
            kw_batch["constants"] = consts[idx]
        lam0 = np.array([kw.get("lam0_measured", np.zeros(m)) for kw in kws], dtype=float)
        res = simulate_batch(
            robot, [g[2] for g in group], alpha=alphas[idx], lam0_measured=lam0,
            sample_time=Ts or 1e-3, **kw_batch, **common,
        )  # fmt: skip
        a = 0
        for name, gidx, *_ in group:
            sl = slice(a, a + len(gidx))
            a += len(gidx)
            zero = np.zeros(len(gidx))  # no contact counts with the rigid contact
            rows = np.column_stack(
                [res.metrics[k][sl] if k in res.metrics else zero for k in SWEEP_METRICS[:-1]]
            )
            failed = res.failed[sl] | ~np.all(np.isfinite(rows), axis=1)
            rows[failed] = np.nan
            table = out.setdefault(name, np.full((S, len(SWEEP_METRICS)), np.nan))
            table[gidx] = np.column_stack([rows, failed.astype(float)])
    return out


def run_chunk(config, indices, engine="batch"):
    """Run every design of ``config`` on the samples ``indices``.

    ``engine="batch"`` (default) steps the samples of the designs that have a batched
    realization together (:func:`sliding.batch.simulate_batch`; the others, and every
    design with ``engine="per-sample"``, run one :func:`sliding.plant.simulate` per
    sample).

    Returns
    -------
    indices : ndarray of int
    table : ndarray, (len(indices), len(config.columns()))
        A failed simulation (a typed error of :mod:`sliding` -- most often a
        :class:`~sliding.exceptions.DivergenceError` of an unstable closed loop -- or
        non-finite results) gives NaN metrics and ``failed = 1``; any other exception is a
        bug and propagates.
    """
    import warnings

    indices = np.asarray(indices, dtype=int)
    cols = config.columns()
    out = np.full((indices.size, len(cols)), np.nan)
    nm = len(SWEEP_METRICS)
    n0 = len(_PARAM_COLUMNS) + len(_PLANT_COLUMNS)
    draws = [sample_plant(config, i) for i in indices]
    if engine not in ("batch", "per-sample"):
        raise ArgumentError(f"engine must be 'batch' or 'per-sample', got {engine!r}")
    batched = _run_batched(config, draws) if engine == "batch" else {}
    for row, i in enumerate(indices):
        values, alpha, within, ratio = draws[row]
        out[row, :6] = (i, float(within), ratio, *alpha)
        out[row, 6:n0] = [values[c] for c in _PLANT_COLUMNS]
        if config.sampler == "physical":
            robot, reference = _plant_setup(values)
            alpha_hat = nominal_parameters(values["l1"], values["l2"])
        else:
            robot, reference = _setup()
            alpha_hat = None
        for j, name in enumerate(config.designs):
            start = n0 + j * nm
            if name in batched:
                out[row, start : start + nm] = batched[name][row]
                continue
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    res = simulate_design(
                        name, config, alpha, robot=robot, reference=reference,
                        alpha_hat=alpha_hat, plant=values,
                    )  # fmt: skip
                vals = scalar_metrics(res)
                if not all(math.isfinite(v) for v in vals.values()):
                    raise SlidingError("non-finite result")
                out[row, start : start + nm] = [vals[k] for k in SWEEP_METRICS]
            except (SlidingError, ArithmeticError, np.linalg.LinAlgError):
                # a diverging plant (DivergenceError), a failing integration
                # (SimulationError), an unsolvable force loop (AlgebraicLoopError), ...
                out[row, start + nm - 1] = 1.0
    return indices, out


# --------------------------------------------------------------------------- execution


def _chunks(n, size):
    return [list(range(a, min(n, a + size))) for a in range(0, n, size)]


def _group_chunks(config, n, size):
    """Chunks of at most ``size`` samples of one batch group each (the batched engine
    runs one batch per sampling period, kind of force reading and kind of contact, and a
    batch costs about its number of steps whatever its width, so a chunk holding one
    group costs one batch); the shortest periods (the most steps) first."""
    groups = {}
    for i in range(n):
        v = sample_plant(config, i)[0]
        key = (
            float(v.get("sample_time", 1e-3)),
            float(v.get("sensor_tau", 0.0)) > 0,
            math.isfinite(float(v.get("contact_stiffness", math.inf))),
        )
        groups.setdefault(key, []).append(i)
    out = []
    for key in sorted(groups):
        idx = groups[key]
        pieces = math.ceil(len(idx) / size)
        out += [p.tolist() for p in np.array_split(np.asarray(idx, dtype=int), pieces)]
    return out


def _default_chunk_size(n, workers, engine="per-sample"):
    if engine == "batch":  # few large batches: the per-step cost is shared by the samples
        return int(max(1, min(500, math.ceil(n / max(1, workers)))))
    return int(max(1, min(50, math.ceil(n / (16 * max(1, workers))))))


def _dask_client(client, scheduler):
    if client is not None:
        try:
            address = client.scheduler.address
        except AttributeError:  # pragma: no cover - a client without a scheduler handle
            address = "client"
        return client, False, f"dask ({address})"
    try:
        from dask.distributed import Client
    except ImportError:  # pragma: no cover - dask is installed in the test environment
        raise ArgumentError(
            "the Dask path needs the optional dependency dask[distributed] "
            "(pip install 'descriptor-toolbox[dask]')"
        ) from None
    return Client(scheduler), True, f"dask ({scheduler})"


def run_sweep(
    config,
    samples,
    *,
    executor=None,
    client=None,
    scheduler=None,
    chunk_size=None,
    max_workers=None,
    progress=None,
    engine="batch",
):
    """Run ``samples`` Monte Carlo samples of ``config`` and summarize them.

    Parameters
    ----------
    config : SweepConfig
    samples : int
        Number of samples (0 gives an empty table).
    executor : concurrent.futures.Executor or "serial", optional
        Where the chunks run.  Default: a ``ProcessPoolExecutor`` with ``max_workers``
        processes (default: the CPU count), created and shut down here.  ``"serial"``
        runs them in this process.
    client : dask.distributed.Client, optional
        Run on a Dask cluster (takes precedence over ``executor``).
    scheduler : str, optional
        Address of a Dask scheduler to connect to (a client is created and closed here).
    chunk_size : int, optional
        Samples per task (default: about sixteen tasks per worker, at most 50 samples; with
        the batched engine about ``samples / workers``, at most 500, and every task holds
        the samples of one batch group, :func:`run_chunk`: one sampling period, kind of
        force reading and kind of contact, the shortest periods first).
    progress : callable, optional
        ``progress(done, total)`` after every chunk.
    engine : {"batch", "per-sample"}, optional
        How a chunk is simulated (:func:`run_chunk`): the batched engine for the designs
        that have it (default; chunks of about ``samples / workers``), or one adaptive
        simulation per sample and design.

    Returns
    -------
    SweepResult
    """
    from concurrent.futures import ProcessPoolExecutor, as_completed

    if client is None and type(executor).__module__.split(".")[0] == "distributed":
        client, executor = executor, None  # a dask Client passed as the executor
    samples = int(samples)
    if samples < 0:
        raise ArgumentError(f"samples must be >= 0, got {samples}")
    t0 = time.perf_counter()
    cols = config.columns()
    table = np.full((samples, len(cols)), np.nan)
    use_dask = client is not None or scheduler is not None
    if max_workers is None:
        max_workers = os.cpu_count() or 1
    if use_dask:
        workers = max_workers
    elif executor == "serial":
        workers = 1
    elif executor is None:
        workers = max_workers
    else:
        workers = getattr(executor, "_max_workers", max_workers)
    if engine not in ("batch", "per-sample"):
        raise ArgumentError(f"engine must be 'batch' or 'per-sample', got {engine!r}")
    size = int(chunk_size) if chunk_size else _default_chunk_size(samples, workers, engine)
    if size < 1:
        raise ArgumentError(f"chunk_size must be positive, got {chunk_size}")
    chunks = _group_chunks(config, samples, size) if engine == "batch" else _chunks(samples, size)
    done = 0

    def collect(idx, rows):
        nonlocal done
        table[idx] = rows
        done += len(idx)
        if progress is not None:
            progress(done, samples)

    if progress is not None:
        progress(0, samples)
    if not chunks:
        backend = "none"
    elif use_dask:
        cl, own, backend = _dask_client(client, scheduler)
        try:
            from dask.distributed import as_completed as dask_as_completed

            futures = [cl.submit(run_chunk, config, c, engine, pure=False) for c in chunks]
            for fut in dask_as_completed(futures):
                collect(*fut.result())
        finally:
            if own:
                cl.close()
    elif executor == "serial":
        backend = "serial"
        for c in chunks:
            collect(*run_chunk(config, c, engine))
    else:
        own = executor is None
        ex = ProcessPoolExecutor(max_workers=min(workers, len(chunks))) if own else executor
        backend = f"processes ({min(workers, len(chunks))} workers)" if own else type(ex).__name__
        try:
            futures = [ex.submit(run_chunk, config, c, engine) for c in chunks]
            for fut in as_completed(futures):
                collect(*fut.result())
        finally:
            if own:
                ex.shutdown()
    wall = time.perf_counter() - t0
    return SweepResult(
        config=config, table=table, summary=summarize(config, table), wall_time=wall,
        backend=backend,
    )  # fmt: skip


def _stats(x):
    x = x[np.isfinite(x)]
    if x.size == 0:
        return {"worst": None, "mean": None, "median": None, "p95": None, "min": None,
                "std": None}  # fmt: skip
    return {
        "worst": float(np.max(x)),
        "mean": float(np.mean(x)),
        "median": float(np.median(x)),
        "p95": float(np.percentile(x, 95)),
        "min": float(np.min(x)),
        "std": float(np.std(x)),
    }


def _contact_summary(config, table):
    """The sweep's environment: compliant or rigid, the stiffness range (N/m)."""
    k = table[:, config.columns().index("contact_stiffness")] if table.size else np.zeros(0)
    finite = np.isfinite(k)
    model = "compliant" if finite.all() else ("rigid" if not finite.any() else "mixed")
    return {
        "model": model if k.size else None,
        "stiffness_N_per_m_range": [float(np.min(k)), float(np.max(k))] if k.size else None,
        "damping_ratio": CONTACT_DAMPING_RATIO if finite.any() else None,
        "start": "preloaded with lambda_d(0), at rest" if finite.any() else None,
    }


def summarize(config, table):
    """Summary statistics of a sweep table (see :class:`SweepResult`)."""
    cols = config.columns()
    within = table[:, cols.index("within_bounds")] == 1.0
    beyond = table[:, cols.index("within_bounds")] == 0.0
    out = {
        "samples": int(table.shape[0]),
        "within_bounds": int(np.sum(within)),
        "beyond_bounds": int(np.sum(beyond)),
        "bound_ratio_range": [
            float(np.min(table[:, 2])) if table.size else None,
            float(np.max(table[:, 2])) if table.size else None,
        ],
        "contact": _contact_summary(config, table),
    }
    for d in config.designs:
        ds_ = {}
        failed = table[:, cols.index(f"{d}.failed")]
        ds_["failures"] = int(np.nansum(failed))
        ds_["failures_within_bounds"] = int(np.nansum(failed[within]))
        losses = table[:, cols.index(f"{d}.contact_losses")]
        ds_["contact_loss_samples"] = int(np.sum(losses > 0))
        for metric in SWEEP_METRICS[:-1]:
            x = table[:, cols.index(f"{d}.{metric}")]
            ds_[metric] = {"all": _stats(x), "within": _stats(x[within]),
                           "beyond": _stats(x[beyond])}  # fmt: skip
        te = ds_["max_tracking_error_rad"]
        ds_["worst_tracking_error_rad"] = te["all"]["worst"]
        ds_["worst_tracking_error_rad_within_bounds"] = te["within"]["worst"]
        ds_["worst_tracking_error_rad_beyond_bounds"] = te["beyond"]["worst"]
        fe = ds_["final_force_error"]
        ds_["worst_final_force_error"] = fe["all"]["worst"]
        ds_["worst_final_force_error_within_bounds"] = fe["within"]["worst"]
        out[d] = ds_
    return out
