"""The ``descriptor`` console script.

Subcommands
-----------
``descriptor analyze MODEL [--json] [--atol X] [--rtol Y]``
    Structure, controllability, observability and zeros of a model file (``.npz``,
    ``.mat`` or ``.json``, see :mod:`descriptor.io`).  ``--example NAME`` analyzes a
    built-in model instead, ``--list-examples`` lists them.

Exit codes: 0 success, 1 a numerical failure, 2 bad input (malformed or unreadable model
file, bad option), 141 (``128 + SIGPIPE``, as a process killed by ``SIGPIPE``) when the
reader of the standard output closed the pipe early (``descriptor analyze M --json | head``),
which ends the command quietly.  Every error is reported on one line of standard error,
never with a traceback.

Adding a subcommand
-------------------
Write a function ``register_<name>(subparsers)`` that creates the parser with
``subparsers.add_parser("<name>", help=...)``, adds its arguments and sets the handler with
``parser.set_defaults(func=handler)``; ``handler(args)`` returns the exit code.  Import
heavy modules inside the handler (so that ``descriptor --help`` stays fast and
:mod:`descriptor` never imports :mod:`sliding` at import time), raise
:class:`~descriptor.exceptions.DescriptorError` subclasses for bad input, and append the
register function to :data:`SUBCOMMANDS`.  For example::

    def register_study(subparsers):
        p = subparsers.add_parser("study", help="the sliding-mode / PD comparison study")
        p.add_argument("--out", default="study")
        p.set_defaults(func=_run_study)

    def _run_study(args):
        from sliding.study import main as study_main   # imported only when run
        return study_main(args)

    SUBCOMMANDS.append(register_study)
"""

import argparse
import json
import os
import sys

from numpy.linalg import LinAlgError

from .exceptions import ArgumentError, DescriptorError, ModelFileError, SingularPencilError

__all__ = [
    "main",
    "build_parser",
    "register_analyze",
    "register_study",
    "SUBCOMMANDS",
    "EXIT_OK",
    "EXIT_FAILURE",
    "EXIT_USAGE",
]

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_USAGE = 2
#: Exit code when standard output is a pipe closed by its reader (``128 + SIGPIPE``).
_EXIT_BROKEN_PIPE = 141

#: Errors caused by the input (file, options): exit code 2.
_INPUT_ERRORS = (ModelFileError, ArgumentError, SingularPencilError)


# --------------------------------------------------------------------------------------------
# descriptor analyze
# --------------------------------------------------------------------------------------------


def register_analyze(subparsers):
    """Add the ``analyze`` subcommand to ``subparsers``."""
    from .io import list_examples

    p = subparsers.add_parser(
        "analyze",
        help="structure and controllability/observability report of a model",
        description=(
            "Print the Kronecker structure of sE - A (poles, index, impulsive modes), "
            "properness, the controllability and observability notions with the "
            "uncontrollable / unobservable modes, and the zeros of a descriptor system "
            "E x' = A x + B u, y = C x + D u."
        ),
        epilog=(
            "Model files: .npz (numpy.savez), .mat (MATLAB save, v7 or older) or .json, "
            "with the matrices A, B, C (required), D (default 0), E (default I) and the "
            "optional dt (0 continuous, > 0 sampling time, -1 discrete) and name."
        ),
    )
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("model", nargs="?", metavar="MODEL", help="model file (.npz, .mat, .json)")
    src.add_argument(
        "--example",
        metavar="NAME",
        choices=sorted(list_examples()),
        help="analyze a built-in example instead of a file (see --list-examples)",
    )
    src.add_argument(
        "--list-examples", action="store_true", help="list the built-in examples and exit"
    )
    p.add_argument("--json", action="store_true", help="print a JSON document for machines")
    p.add_argument(
        "--atol", type=float, default=None, metavar="X", help="absolute rank tolerance (default 0)"
    )
    p.add_argument(
        "--rtol",
        type=float,
        default=None,
        metavar="Y",
        help="relative rank tolerance (default 100 n eps; 0 when --atol is given)",
    )
    p.set_defaults(func=run_analyze)
    return p


def run_analyze(args):
    """Handler of ``descriptor analyze`` (returns the exit code)."""
    from .analysis import structure_report
    from .io import list_examples, load_example, load_model

    if args.list_examples:
        examples = list_examples()
        if args.json:
            print(json.dumps(examples, indent=2))
        else:
            width = max(len(k) for k in examples)
            for name, text in examples.items():
                print(f"{name:<{width}}  {text}")
        return EXIT_OK
    if args.example is not None:
        sys_ = load_example(args.example)
        source = f"example:{args.example}"
    else:
        sys_ = load_model(args.model)
        source = args.model
    report = structure_report(sys_, atol=args.atol, rtol=args.rtol)
    if args.json:
        doc = {"model": {"source": source, "name": sys_.name}, **report.to_dict()}
        print(json.dumps(doc, indent=2, allow_nan=False))
    else:
        print(f"Model: {source} ({sys_.name})")
        print(report)
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# descriptor study
# --------------------------------------------------------------------------------------------


def register_study(subparsers):
    """Add the ``study`` subcommand (the sliding-mode / PD comparison study).

    The options are parsed by :func:`sliding.study.main`, imported only when the subcommand
    runs, so that ``descriptor --help`` stays fast and :mod:`descriptor` never imports
    :mod:`sliding` at import time (data flows from ``sliding`` to ``descriptor``).
    """
    p = subparsers.add_parser(
        "study",
        help="comparison study of the sliding-mode and PD designs on the paper's example",
        description=(
            "Run the comparison study: sliding-mode reproduction of the paper's Section IV, "
            "linearization into a descriptor system and its analysis, PD design, comparison "
            "and a Monte Carlo robustness sweep. Options: --quick, --out DIR, --samples N, "
            "--scheduler ADDRESS, --seed S, --no-progress (see 'descriptor study --help')."
        ),
        add_help=False,
    )
    p.add_argument("study_args", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
    p.set_defaults(func=_run_study)


def _run_study(args):
    from sliding.study import main as study_main  # imported only when run

    return study_main(args.study_args)


#: Register functions of the subcommands, in the order of ``descriptor --help``.
SUBCOMMANDS = [register_analyze, register_study]


# --------------------------------------------------------------------------------------------
# the command
# --------------------------------------------------------------------------------------------


def build_parser():
    """Return the argument parser of the ``descriptor`` command."""
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="descriptor",
        description="Descriptor systems and constrained-robot control toolbox.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for register in SUBCOMMANDS:
        register(subparsers)
    return parser


def _one_line(exc):
    return " ".join(str(exc).split()) or type(exc).__name__


def _discard_stdout():
    """Point the standard output at ``os.devnull`` after its reader closed the pipe.

    The Python documentation's recipe for ``SIGPIPE`` (library ``signal``, "Note on
    SIGPIPE"): the interpreter flushes ``sys.stdout`` at exit, which would raise a second
    ``BrokenPipeError`` ("Exception ignored ...") on the unwritten buffer.
    """
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # no file descriptor (captured stream)
        pass


def main(argv=None):
    """Entry point of the ``descriptor`` console script.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 0 success, 1 numerical failure, 2 bad input, 141 when the reader of
        the standard output closed the pipe.  Usage errors exit through ``argparse`` with
        code 2.
    """
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if getattr(args, "study_args", None) is not None:
        args.study_args = extra + args.study_args  # ``descriptor study`` parses its own options
    elif extra:
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
    prefix = f"descriptor {args.command}: error:"
    try:
        code = args.func(args)
        sys.stdout.flush()  # a closed pipe surfaces here, not at interpreter exit
        return code
    except BrokenPipeError:
        _discard_stdout()
        return _EXIT_BROKEN_PIPE
    except _INPUT_ERRORS as exc:
        print(f"{prefix} {_one_line(exc)}", file=sys.stderr)
        return EXIT_USAGE
    except (DescriptorError, LinAlgError) as exc:  # SlycotError, a failed QZ iteration...
        print(f"{prefix} {_one_line(exc)}", file=sys.stderr)
        return EXIT_FAILURE


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
