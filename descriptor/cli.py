"""The ``descriptor`` console script.

Subcommands
-----------
``descriptor analyze MODEL [--json] [--atol X] [--rtol Y] [--require-regular]``
    Structure, controllability, observability and zeros of a model file (``.npz``,
    ``.mat`` or ``.json``, see :mod:`descriptor.io`).  ``--example NAME`` analyzes a
    built-in model instead, ``--list-examples`` lists them.  For a model whose pencil
    ``sE - A`` is singular the report is its Kronecker structure (exit code 0);
    ``--require-regular`` refuses such a model instead (exit code 2, one line that states the
    structure).

Exit codes: 0 success, 1 a numerical failure, 2 bad input (malformed or unreadable model
file, bad option), 141 (``128 + SIGPIPE``, as a process killed by ``SIGPIPE``) when the
reader of the standard output closed the pipe early (``descriptor analyze M --json | head``),
which ends the command quietly.  Every error is reported on one line of standard error,
never with a traceback.

Adding a subcommand
-------------------
A subcommand is a function ``register(subparsers)`` that creates its parser with
``subparsers.add_parser("<name>", help=...)``, adds its arguments and sets the handler with
``parser.set_defaults(func=handler)``; ``handler(args)`` returns the exit code.  Raise
:class:`~descriptor.exceptions.DescriptorError` subclasses for bad input (or report the
error on one line of standard error and return the exit code).

The built-in subcommands are listed in :data:`SUBCOMMANDS`.  Another package adds one
without :mod:`descriptor` knowing it: it declares the register function in the
entry-point group :data:`ENTRY_POINT_GROUP` of its ``pyproject.toml``::

    [project.entry-points."descriptor.commands"]
    hello = "mypackage.cli:register"

and ``descriptor hello`` works once the package is installed (``pip install -e .`` again
after editing the entry points).  The entry points are read with :mod:`importlib.metadata`;
a plugin is imported only when its subcommand runs (or for ``descriptor <name> --help``),
so ``descriptor --help`` stays fast and lists it by name.  A plugin that cannot be loaded
(missing module, error at import, no such function) gives a one-line error naming the
entry point and exit code 1, never a traceback; an unknown subcommand gives a one-line
error and exit code 2.  Data flows one way: :mod:`descriptor` never imports the packages
that extend it.
"""

import argparse
import importlib.metadata
import json
import os
import sys

from numpy.linalg import LinAlgError

from .exceptions import ArgumentError, DescriptorError, ModelFileError, SingularPencilError

__all__ = [
    "main",
    "build_parser",
    "register_analyze",
    "SUBCOMMANDS",
    "ENTRY_POINT_GROUP",
    "plugin_commands",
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
    p.add_argument(
        "--require-regular",
        action="store_true",
        help=(
            "refuse a model whose pencil sE - A is singular (exit code 2) instead of "
            "reporting its Kronecker structure (normal rank, right and left Kronecker "
            "indices, finite eigenvalues, infinite elementary divisors)"
        ),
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
        try:
            sys_ = load_model(args.model)
        except ModelFileError as exc:
            if not isinstance(exc.__cause__, SingularPencilError):
                raise
            return _analyze_singular(args, exc)
        source = args.model
    report = structure_report(sys_, atol=args.atol, rtol=args.rtol)
    if args.json:
        doc = {"model": {"source": source, "name": sys_.name}, **report.to_dict()}
        print(json.dumps(doc, indent=2, allow_nan=False))
    else:
        print(f"Model: {source} ({sys_.name})")
        print(report)
    return EXIT_OK


def _singular_structure(args):
    """Kronecker structure of the pencil of the model file ``args.model`` (not regular)."""
    from .io import load_model_matrices
    from .pencil import pencil_structure

    m = load_model_matrices(args.model)
    try:
        st = pencil_structure(m["A"], m["E"], atol=args.atol, rtol=args.rtol)
    except DescriptorError as exc:
        raise ModelFileError(f"{args.model}: {_one_line(exc)}") from exc
    return m, st


def _structure_summary(st):
    from ._results import format_values

    return (
        f"normal rank {st.normal_rank} of {st.shape[0]}, right Kronecker indices "
        f"{list(st.right_indices)}, left Kronecker indices {list(st.left_indices)}, "
        f"finite eigenvalues {format_values(st.finite_eigenvalues)}, infinite elementary "
        f"divisors {list(st.infinite_divisors)}"
    )


def _analyze_singular(args, exc):
    """A model whose pencil ``sE - A`` is singular: its Kronecker structure.

    The structure is the report (exit code 0); with ``--require-regular`` the model is
    refused (exit code 2) with one line that gives the structure in short.
    """
    from ._results import complex_list, format_values

    m, st = _singular_structure(args)
    if args.require_regular:
        raise ModelFileError(
            f"{_one_line(exc)}; Kronecker structure of sE - A: {_structure_summary(st)} "
            "(without --require-regular, descriptor analyze prints it as the report)"
        ) from exc
    name = m["name"] or None
    if args.json:
        doc = {
            "model": {"source": args.model, "name": name},
            "regular": bool(st.regular),
            "structure": {
                "shape": list(st.shape),
                "normal_rank": int(st.normal_rank),
                "regular": bool(st.regular),
                "finite_eigenvalues": complex_list(st.finite_eigenvalues),
                "infinite_divisors": [int(h) for h in st.infinite_divisors],
                "right_indices": [int(k) for k in st.right_indices],
                "left_indices": [int(k) for k in st.left_indices],
                "tol": float(st.tol),
            },
        }
        print(json.dumps(doc, indent=2, allow_nan=False))
        return EXIT_OK
    n = st.shape[0]
    print(f"Model: {args.model}" + (f" ({name})" if name else ""))
    print(
        f"Singular model: det(sE - A) vanishes identically (normal rank {st.normal_rank} "
        f"< {n}), so there is no transfer matrix and no controllability, observability or "
        "zero report."
    )
    print("Kronecker structure of sE - A:")
    print(f"  shape                          {n} x {st.shape[1]}")
    print(f"  normal rank                    {st.normal_rank}")
    print(f"  right Kronecker indices        {list(st.right_indices)}  (blocks L_k)")
    print(f"  left Kronecker indices         {list(st.left_indices)}  (blocks L_k^T)")
    print(f"  finite eigenvalues             {format_values(st.finite_eigenvalues)}")
    print(f"  infinite elementary divisors   {list(st.infinite_divisors)}")
    print(f"  rank threshold                 {st.tol:.3g}")
    return EXIT_OK


#: Register functions of the built-in subcommands, in the order of ``descriptor --help``.
SUBCOMMANDS = [register_analyze]

#: Entry-point group in which other packages register subcommands (see the module notes).
ENTRY_POINT_GROUP = "descriptor.commands"


# --------------------------------------------------------------------------------------------
# subcommands of other packages (entry points)
# --------------------------------------------------------------------------------------------


def _entry_points():
    """The installed entry points of :data:`ENTRY_POINT_GROUP` (a seam for the tests)."""
    return importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)


def plugin_commands():
    """The subcommands that installed packages register, by name.

    Returns
    -------
    dict of str to importlib.metadata.EntryPoint
        One entry point per subcommand name, in the order of their names; a second entry
        point with the same name (a package installed twice) is ignored.  A name that a
        built-in subcommand (:data:`SUBCOMMANDS`) uses stays the built-in one.

    Examples
    --------
    >>> from descriptor.cli import plugin_commands
    >>> all(isinstance(name, str) for name in plugin_commands())
    True
    """
    found = {}
    for ep in sorted(_entry_points(), key=lambda e: e.name):
        found.setdefault(ep.name, ep)
    return found


def _one_line(exc):
    return " ".join(str(exc).split()) or type(exc).__name__


def _broken_plugin(ep, exc):
    """A handler that reports the plugin ``ep`` that could not be loaded."""
    message = (
        f"cannot load this subcommand (entry point '{ep.name} = {ep.value}' of the group "
        f"'{ENTRY_POINT_GROUP}'): {type(exc).__name__}: {_one_line(exc)}"
    )

    def handler(args):
        print(f"descriptor {ep.name}: error: {message}", file=sys.stderr)
        return EXIT_FAILURE

    return handler


def _add_plugin(subparsers, ep, load):
    """Add the subcommand of entry point ``ep``: its own parser when ``load`` is true, else
    a placeholder that names it in ``descriptor --help`` without importing it."""
    if ep.name in subparsers.choices:  # a built-in subcommand keeps its name
        return
    if not load:
        subparsers.add_parser(
            ep.name,
            help=f"provided by {ep.module} (see: descriptor {ep.name} --help)",
            add_help=False,
        )
        return
    try:
        register = ep.load()
        if not callable(register):
            raise TypeError(f"{ep.value} is not a function")
        register(subparsers)
    except Exception as exc:  # any failure of a plugin: import, missing name, its register
        if ep.name not in subparsers.choices:
            subparsers.add_parser(ep.name, add_help=False)
        # its arguments are not parsed: the handler reports the plugin
        subparsers.choices[ep.name].set_defaults(func=_broken_plugin(ep, exc), _broken=True)


# --------------------------------------------------------------------------------------------
# the command
# --------------------------------------------------------------------------------------------


def build_parser(load=None):
    """Return the argument parser of the ``descriptor`` command.

    Parameters
    ----------
    load : collection of str, optional
        The subcommands of other packages (:func:`plugin_commands`) whose plugin is
        imported to build their parser; the others get a placeholder that only names them.
        Default: all of them.

    Returns
    -------
    argparse.ArgumentParser
    """
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="descriptor",
        description="Descriptor systems and constrained-robot control toolbox.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for register in SUBCOMMANDS:
        register(subparsers)
    for name, ep in plugin_commands().items():
        _add_plugin(subparsers, ep, load is None or name in load)
    parser.set_defaults(_commands=tuple(subparsers.choices))
    return parser


def _command_of(argv):
    """The subcommand named in ``argv`` (its first argument that is not an option)."""
    for arg in argv:
        if not arg.startswith("-"):
            return arg
    return None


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
    argv = sys.argv[1:] if argv is None else list(argv)
    command = _command_of(argv)
    parser = build_parser(load=() if command is None else (command,))
    known = parser.get_default("_commands")
    if command is not None and command not in known:
        print(
            f"descriptor: error: unknown command {command!r} (commands: {', '.join(known)}; "
            f"other packages add commands through the entry-point group "
            f"'{ENTRY_POINT_GROUP}': is the package that provides it installed?)",
            file=sys.stderr,
        )
        return EXIT_USAGE
    args, extra = parser.parse_known_args(argv)
    if extra and not getattr(args, "_broken", False):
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
