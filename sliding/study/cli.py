"""The command line of the comparison study: ``descriptor study`` (``python -m sliding.study``).

:func:`register` is the plugin of the ``descriptor`` command: ``pyproject.toml`` declares it
in the entry-point group ``descriptor.commands`` (``study = "sliding.study.cli:register"``),
and :mod:`descriptor.cli` finds it there without importing :mod:`sliding` itself.
"""

import argparse
import sys

import numpy as np

from ..exceptions import ArgumentError, SimulationError, SlidingError
from .config import DEFAULT_SAMPLES, DESIGN_LABELS, QUICK_SAMPLES, RUN_DESIGNS
from .run import run_study

__all__ = ["register", "add_study_arguments", "run_study_cli", "main"]

DESCRIPTION = (
    "Sliding-mode force/motion control of the paper's constrained two-link arm "
    "against PD descriptor feedback: reproduction, linearization and analysis, PD "
    "design, comparison and a Monte Carlo robustness sweep."
)


def register(subparsers):
    """Add the ``study`` subcommand to the subparsers of the ``descriptor`` command.

    The plugin of the entry-point group ``descriptor.commands`` (see :mod:`descriptor.cli`).

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.

    Returns
    -------
    argparse.ArgumentParser
        The parser of ``descriptor study``.

    Raises
    ------
    argparse.ArgumentError
        ``subparsers`` already has a ``study`` subcommand.

    References
    ----------
    The study page of the documentation (``docs/study.rst``); the entry points of the
    Python packaging specification ("Entry points specification", packaging.python.org).

    Examples
    --------
    >>> import argparse
    >>> from sliding.study.cli import register
    >>> parser = argparse.ArgumentParser(prog="descriptor")
    >>> p = register(parser.add_subparsers(dest="command"))
    >>> args = parser.parse_args(["study", "--quick", "--out", "here"])
    >>> args.command, args.quick, args.out, args.func.__name__
    ('study', True, 'here', 'run_study_cli')
    """
    p = subparsers.add_parser(
        "study",
        help="comparison study of the sliding-mode and PD designs on the paper's example",
        description=DESCRIPTION,
    )
    add_study_arguments(p)
    p.set_defaults(func=run_study_cli)
    return p


def add_study_arguments(parser):
    """Add the options of ``descriptor study`` to an ``argparse`` parser.

    ``--quick``, ``--out DIR``, ``--samples N``, ``--scheduler ADDRESS``, ``--seed S``,
    ``--no-progress``.  Register the subcommand with ``add_study_arguments(sub)`` and
    ``sub.set_defaults(func=run_study_cli)``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subparser) to extend.

    Returns
    -------
    argparse.ArgumentParser
        The same parser.

    Raises
    ------
    argparse.ArgumentError
        The parser already has one of these options.

    References
    ----------
    The study page of the documentation (``docs/study.rst``): what the options control.

    Examples
    --------
    >>> import argparse
    >>> from sliding.study import add_study_arguments
    >>> p = add_study_arguments(argparse.ArgumentParser(prog="descriptor study"))
    >>> a = p.parse_args(["--quick", "--samples", "8"])
    >>> a.quick, a.samples, a.out, a.scheduler
    (True, 8, 'study-output', None)
    """
    parser.add_argument(
        "--quick",
        action="store_true",
        help=f"smoke test: {QUICK_SAMPLES} robustness samples, shortened comparison and "
        "disturbance runs, fewer random draws, low-resolution figures",
    )
    parser.add_argument("--out", default="study-output", metavar="DIR",
                        help="output folder (default: study-output)")  # fmt: skip
    parser.add_argument(
        "--samples",
        type=_nonnegative_int,
        default=None,
        metavar="N",
        help=f"robustness samples (default {DEFAULT_SAMPLES}, {QUICK_SAMPLES} with --quick)",
    )
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run the robustness sweep on this Dask scheduler (needs the 'dask' extra)",
    )
    parser.add_argument("--seed", type=int, default=0, metavar="S",
                        help="seed of the robustness sweep (default 0)")  # fmt: skip
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress messages on standard error")  # fmt: skip
    return parser


def _nonnegative_int(text):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {v}")
    return v


def run_study_cli(args):
    """Run the study from parsed arguments; print where the output went.

    Parameters
    ----------
    args : argparse.Namespace
        With the attributes of :func:`add_study_arguments` (``quick``, ``out``,
        ``samples``, ``scheduler``, ``seed``, ``no_progress``).

    Returns
    -------
    int
        0 on success, 1 on a numerical failure (the message on standard error), 2 on bad
        input.

    Raises
    ------
    AttributeError
        ``args`` lacks one of the attributes.
    KeyboardInterrupt
        Interrupted (not caught; the output folder is then incomplete).

    References
    ----------
    The study page of the documentation (``docs/study.rst``).

    Examples
    --------
    Bad input is reported on standard error with the exit status 2:

    >>> import argparse
    >>> from sliding.study import add_study_arguments, run_study_cli
    >>> parser = add_study_arguments(argparse.ArgumentParser(prog="descriptor study"))
    >>> args = parser.parse_args(["--seed", "-1", "--no-progress"])
    >>> run_study_cli(args)
    2
    """
    try:
        res = run_study(
            quick=bool(args.quick),
            out_dir=args.out,
            samples=args.samples,
            scheduler=args.scheduler,
            seed=int(args.seed),
            progress=not getattr(args, "no_progress", False),
        )
    except ArgumentError as exc:
        print(f"descriptor study: error: {exc}", file=sys.stderr)
        return 2
    except (SlidingError, SimulationError, np.linalg.LinAlgError, ArithmeticError) as exc:
        print(f"descriptor study: failed: {exc}", file=sys.stderr)
        return 1
    m = res.metrics
    print(f"study written to {res.out_dir} ({len(res.files)} files, {res.wall_time:.1f} s)")
    for name in (*RUN_DESIGNS, "pd_toolbox"):
        d = m[name]
        if d.get("failed"):
            print(
                f"  {DESIGN_LABELS[name]}: failed at t = {_fmt(d['failed_at_s'])} s ({d['error']})"
            )
            continue
        print(
            f"  {DESIGN_LABELS[name]:34s} max|e| = {d['max_tracking_error_rad']:.3g} rad, "
            f"|lambda(T) - lambda_d| = {d['final_force_error']:.3g}, "
            f"TV(u) = {d['chattering_total']:.3g}"
        )
    r = m["robustness"]
    print(
        f"  robustness: {r['samples']} samples, worst max|e| SMC "
        f"{_fmt(r['smc']['worst_tracking_error_rad'])} rad, PD "
        f"{_fmt(r['pd']['worst_tracking_error_rad'])} rad"
    )
    return 0


def _fmt(v):
    return "n/a" if v is None else f"{v:.3g}"


def main(argv=None):
    """``descriptor study`` as a standalone entry point (``python -m sliding.study``).

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status of :func:`run_study_cli` (0 success, 1 numerical failure, 2 bad
        input).

    Raises
    ------
    SystemExit
        From ``argparse`` for ``--help`` (status 0) and for malformed options (status 2,
        with the usage on standard error).

    References
    ----------
    The study page of the documentation (``docs/study.rst``).

    Examples
    --------
    >>> from sliding.study import main
    >>> try:
    ...     main(["--samples", "many"])
    ... except SystemExit as exc:
    ...     print("exit status", exc.code)
    exit status 2
    """
    parser = argparse.ArgumentParser(prog="descriptor study", description=DESCRIPTION)
    add_study_arguments(parser)
    args = parser.parse_args(argv)
    return run_study_cli(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
