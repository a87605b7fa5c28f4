"""The pipeline of the comparison study: :func:`run_study` runs the stages of
:mod:`sliding.study.stages` in order, writes ``metrics.json`` once from their typed
results (:mod:`sliding.study.metrics`), the time series, the figures and the report."""

import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..exceptions import ArgumentError
from . import stages
from .comparison import record_of
from .config import DEFAULT_CONFIG, QUICK_CHANGES, QUICK_SAMPLES, StudyConfig
from .figures import write_figures
from .metrics import save_timeseries, study_metrics, write_metrics
from .report import markdown

__all__ = ["StudyResult", "run_study"]


@dataclass(frozen=True, eq=False)
class StudyResult:
    """Everything :func:`run_study` computed.

    Attributes
    ----------
    out_dir : pathlib.Path
    metrics : dict
        The content of ``metrics.json``.
    files : tuple of pathlib.Path
        The files written.
    results : dict of str to SimulationResult
        The runs on the paper's trajectory (``smc``, ``smc_joint``, ``smc_force_loop``,
        ``pd``, ``pd_exact``, ``pd_toolbox_exact``).
    sweep : SweepResult
    pd : ForceMotionPD
        The headline PD design (force-rate derivative gain).
    pd_toolbox : ForceMotionPD
        The same poles with :func:`descriptor.place_pd`'s default derivative gain.
    analysis : dict of str to FeedbackAnalysis
        The two linearized forms.
    wall_time : float
        Seconds.
    config : StudyConfig
        The configuration of the run.
    """

    out_dir: Path
    metrics: dict
    files: tuple
    results: dict
    sweep: object
    pd: object
    analysis: dict
    wall_time: float
    pd_toolbox: object = None
    config: object = None

    def __repr__(self):
        return (
            f"StudyResult(out_dir={str(self.out_dir)!r}, files={len(self.files)}, "
            f"samples={self.metrics['robustness']['samples']}, wall_time={self.wall_time:.1f} s)"
        )


# --------------------------------------------------------------------------- progress


class _Progress:
    """Stage messages and a text progress bar on standard error."""

    def __init__(self, enabled, stream=None):
        self.enabled = bool(enabled)
        self.stream = sys.stderr if stream is None else stream
        self.t0 = time.perf_counter()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last_pct = -1
        self._bar_t0 = None

    def stage(self, text):
        if self.enabled:
            elapsed = time.perf_counter() - self.t0
            print(f"[study {elapsed:6.1f} s] {text}", file=self.stream, flush=True)

    def bar(self, done, total):
        if not self.enabled or total <= 0:
            return
        if done == 0 or self._bar_t0 is None:
            self._bar_t0 = time.perf_counter()
        frac = done / total
        pct = int(100 * frac)
        if not self._tty and pct < 100 and pct - self._last_pct < 10:
            return
        self._last_pct = pct
        elapsed = time.perf_counter() - self._bar_t0
        eta = elapsed * (1 - frac) / frac if frac > 0 else float("nan")
        width = 30
        filled = int(width * frac)
        line = (
            f"  sweep [{'#' * filled}{'.' * (width - filled)}] {done}/{total} samples, "
            f"{elapsed:5.0f} s elapsed" + (f", ETA {eta:4.0f} s" if 0 < frac < 1 else "")
        )
        end = "\r" if self._tty and done < total else "\n"
        print(line, end=end, file=self.stream, flush=True)


def run_study(
    *,
    quick=False,
    out_dir="study-output",
    samples=None,
    executor=None,
    client=None,
    scheduler=None,
    seed=0,
    progress=True,
    config=None,
):
    """Run the comparison study on the paper's example and write the output folder.

    Parameters
    ----------
    quick : bool, optional
        A smoke test of the whole pipeline: every stage and every section of the report,
        with the runs on the paper's trajectory kept at 5 s, but :data:`QUICK_SAMPLES`
        robustness samples (instead of ``config.samples``, :data:`DEFAULT_SAMPLES` by
        default) and the shortenings of :data:`QUICK_CHANGES` (1 s comparison runs,
        disturbance runs of at most 1.25 s, 20 random draws per error level, figures at
        60 dpi); the report's header says so.
    out_dir : str or path-like, optional
        Output folder (created; existing files are overwritten).
    samples : int, optional
        Number of Monte Carlo samples (overrides ``quick``).
    executor : concurrent.futures.Executor or "serial", optional
        Where the sweep runs (default: a process pool over all cores).
    client : dask.distributed.Client, optional
        Run the sweep on this Dask cluster.
    scheduler : str, optional
        Address of a Dask scheduler (a client is created for the sweep).
    seed : int, optional
        Seed of the sweep (sample ``i`` uses ``SeedSequence(seed, spawn_key=(i,))``).
    progress : bool, optional
        Stage messages and a progress bar on standard error.
    config : StudyConfig, optional
        The study's choices (default :data:`DEFAULT_CONFIG`); ``quick``, ``samples`` and
        ``seed`` override its fields.

    Returns
    -------
    StudyResult

    Raises
    ------
    ArgumentError
        ``samples`` not a nonnegative integer, ``seed`` not an integer; ``dask`` missing
        for ``client``/``scheduler``.
    SimulationError
        A run on the paper's trajectory fails (none does with the study's designs).
    OSError
        ``out_dir`` cannot be created or written.

    Notes
    -----
    See the module notes for the steps, the choices and the files.  The default run takes
    about a minute and a half of two cores (the sweep: 200 plants x 3 designs x 5 s
    simulated at 1 kHz, batched), ``quick=True`` under a minute on a loaded machine.  A
    sweep sample whose simulation fails (most often a
    :class:`~sliding.exceptions.DivergenceError` beyond the bounds) is counted as a
    failure of that design, not raised.

    References
    ----------
    "Force/Motion Control of Constrained Robots Using Sliding Mode" (the seed paper),
    Sections III-IV (the sliding-mode law and the example).
    "Synthesis of Proportional-Plus-Derivative Feedbacks for Descriptor Systems" (the seed
    paper of :func:`descriptor.place_pd`) and A. Bunse-Gerstner, V. Mehrmann, N. K.
    Nichols, SIAM J. Matrix Anal. Appl. 13 (1992) 46-67 (the PD design).
    N. H. McClamroch, D. Wang, IEEE Trans. Autom. Control 33 (1988) 419-426 (the
    reduced model that is linearized).

    Examples
    --------
    >>> from sliding.study import run_study
    >>> res = run_study(quick=True, samples=2, out_dir="study-quick",
    ...                 progress=False)  # doctest: +SKIP
    >>> res.metrics["linearization"]["full"]["index"]  # doctest: +SKIP
    3
    """
    t_start = time.perf_counter()
    if samples is not None and (
        isinstance(samples, bool) or not isinstance(samples, int | np.integer) or samples < 0
    ):
        raise ArgumentError(f"samples must be a nonnegative integer, got {samples!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ArgumentError(f"seed must be a nonnegative integer, got {seed!r}")
    config = DEFAULT_CONFIG if config is None else config
    if not isinstance(config, StudyConfig):
        raise ArgumentError(f"config must be a StudyConfig, got {type(config).__name__}")
    n_samples = (
        int(samples) if samples is not None else (QUICK_SAMPLES if quick else config.samples)
    )
    config = config.replace(samples=n_samples, seed=int(seed), quick=bool(quick))
    if quick:
        config = config.replace(**QUICK_CHANGES)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    prog = _Progress(progress)
    # the comparison's two tiers are independent of the rest: they start at once in a
    # process pool (which then runs the sweep's chunks too), the rest runs here
    pool = None
    if executor is None and client is None and scheduler is None:
        from concurrent.futures import ProcessPoolExecutor

        # the workers are forked: build the robot and compile the laws' kernels here
        # first, so that every worker inherits them instead of deriving them again
        _warm_up(config)

        pool = ProcessPoolExecutor(max_workers=max(1, min(2, os.cpu_count() or 1)))
        cmp_futures = stages.submit_comparison(config, pool)
        prog.stage("the protocol comparison: both tiers started in worker processes")
    try:
        return _run(config, out, prog, pool, executor, client, scheduler, quick, t_start,
                    cmp_futures if pool is not None else None)  # fmt: skip
    finally:
        if pool is not None:
            pool.shutdown()


def _warm_up(config):
    """Derive the paper's model and compile the kernels the workers use (sliding-mode law,
    reference, closed-loop Jacobians) in this process, before the pool forks."""
    import warnings

    from .. import ForceLoopSlidingController, paper

    rb = paper.robot()
    q = rb.complete([config.design_q1])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for ctrl in (paper.controller(rb), ForceLoopSlidingController(
                paper.controller(rb, Lambda2=0.0), k_f=config.force_loop_gain)):  # fmt: skip
            y = np.concatenate((q, np.zeros(rb.n), np.zeros(ctrl.n_states)))
            try:
                paper.closed_loop_jacobian(rb, ctrl, 4.0, y)
            except ArgumentError:  # outside the layer at this point: compiled all the same
                pass
            ctrl.update(4.0, q, np.zeros(rb.n), np.asarray(ctrl.reference(4.0).lam),
                        np.zeros(ctrl.n_states))  # fmt: skip


def _run(config, out, prog, pool, executor, client, scheduler, quick, t_start, cmp_futures):
    timer = {}
    t_mark = [time.perf_counter()]

    def lap(name):
        now = time.perf_counter()
        timer[name] = now - t_mark[0]
        t_mark[0] = now

    s = stages.setup(config)

    prog.stage("linearization and analysis of both descriptor forms")
    lin = stages.linearization_stage(config, s)
    lap("linearization")
    prog.stage("PD design by descriptor pole placement")
    design = stages.pd_design_stage(config, s, prog)
    lap("pd_design")
    early = None
    if pool is not None:  # the sweep's chunks join the comparison in the pool at once; a
        # thread here waits for them while this process runs the trajectory stages
        from concurrent.futures import ThreadPoolExecutor

        from ._sweep import run_sweep

        waiter = ThreadPoolExecutor(max_workers=1)
        cfg = stages.sweep_config(config, s, design)
        prog.stage(f"robustness sweep: {config.samples} samples x {len(cfg.designs)} "
                   "designs, started in the worker processes")  # fmt: skip
        early = waiter.submit(run_sweep, cfg, config.samples, executor=pool)
        waiter.shutdown(wait=False)
    runs = stages.trajectory_stage(config, s, design, prog)
    lap("trajectory")
    prog.stage("force-disturbance experiment at the final set point")
    dist = stages.disturbance_stage(config, s, design, runs, prog)
    lap("disturbance")
    if early is not None:
        prog.stage("robustness sweep: collecting the samples")
    sweep = stages.sweep_stage(
        config, s, design, runs, prog, executor=pool if pool is not None else executor,
        client=client, scheduler=scheduler, sweep=None if early is None else early.result(),
    )  # fmt: skip
    lap("sweep")
    if cmp_futures is not None:
        prog.stage("the protocol comparison: collecting both tiers")
        cmp = stages.merge_comparison([f.result() for f in cmp_futures])
    else:
        prog.stage("the protocol comparison: every design in both information tiers")
        cmp = stages.comparison_stage(config, s, prog)
    lap("comparison (wait)")

    prog.stage("writing metrics, time series, figures and the report")
    m = study_metrics(config, s, lin, design, runs, dist, sweep)
    m["comparison"] = cmp.records
    results = runs.results
    files = []
    for name in (*config.run_designs, "pd_toolbox"):
        if name in results:
            p = out / f"{name}_timeseries.npz"
            save_timeseries(p, results[name], name, config.labels)
            files.append(p)
    for tier, by_design in cmp.results.items():
        for name, res in by_design.items():
            p = out / f"comparison_{tier}_{name}_timeseries.npz"
            rec = record_of(cmp.records, tier, name)
            extra = {k: rec[k] for k in ("velocity_filter_s", "velocity_filter", "hardware")
                     if k in rec}  # fmt: skip
            if rec.get("velocity_filter_s") is not None:
                extra["velocity_estimate"] = (
                    "sliding.protocol.EstimatedVelocity(tau="
                    f"{rec['velocity_filter_s']:.6g}) of the quantized angles (the sensors "
                    "record's velocity='exact' is the channel it replaces)"
                )
            save_timeseries(p, res, name, {name: rec["label"]}, extra=extra)
            files.append(p)
    p = out / "robustness_samples.npz"
    np.savez_compressed(p, table=sweep.sweep.table, columns=np.array(sweep.sweep.config.columns()))
    files.append(p)
    cmp_figs = None
    if pool is not None:  # the comparison's figures in a worker, the others here
        from .figures import write_comparison_figures

        cmp_figs = pool.submit(write_comparison_figures, out, cmp.records, cmp.results,
                               config.figure_dpi)  # fmt: skip
    figs = write_figures(
        out,
        labels=config.labels,
        results=results,
        dist_runs=dist.runs,
        scan_runs=dist.scan_runs,
        sweep=sweep.sweep,
        grid=design.scale_grid,
        mre=design.max_real_pole,
        t_step=dist.t_step,
        bl_gains=sweep.boundary_layer_gains,
        comparison=None if cmp_figs is not None else (cmp.records, cmp.results),
        dpi=config.figure_dpi,
    )
    if cmp_figs is not None:
        figs += cmp_figs.result()
    files += figs
    lap("writing")
    wall = time.perf_counter() - t_start
    import resource

    own, kids = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    m["timing"] = {
        "wall_time_s": wall,
        "quick": bool(quick),
        "stages_s": timer,
        "quick_changes": {k: getattr(config, k) for k in QUICK_CHANGES} if quick else None,
        "cpu_user_s": own.ru_utime + kids.ru_utime,
        "cpu_sys_s": own.ru_stime + kids.ru_stime,
        "note": "stages_s: wall time of each stage in the main process; the comparison's "
        "tiers run in worker processes from the start and the sweep's chunks join them "
        "after the PD design (sweep: the time left to wait for it and its analysis; "
        "comparison (wait): for the tiers); cpu_*: this process and its finished workers",
    }
    p = out / "report.md"
    p.write_text(markdown(m, figs, config), encoding="utf-8")
    files.append(p)
    files.append(write_metrics(out / "metrics.json", m))
    prog.stage(f"done in {wall:.1f} s: {out}")
    return StudyResult(
        out_dir=out,
        metrics=m,
        files=tuple(files),
        results=results,
        sweep=sweep.sweep,
        pd=design.pd,
        analysis=lin.analysis,
        wall_time=wall,
        pd_toolbox=design.pd_toolbox,
        config=config,
    )
