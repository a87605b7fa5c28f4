"""The layering rules of ``descriptor/`` (issue 12), checked on the source.

* No module imports a private (underscore) name of another module, except from the shared
  private helpers (``_validation``, ``_compat``, ``_elimination``, ``_coerce``,
  ``_arithmetic``, ``_results``) and names of the pencil layer listed in the ``__all__`` of
  their module (its shared kernels).
* The pencil layer (``descriptor/pencil/``) never imports the system layer.
* No module is longer than about 1,000 lines.

Each rule has a short list of known exceptions, with the reason; a new violation fails.
"""

import ast
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "descriptor"

#: Shared private helper modules: any of their names may be imported anywhere.
SHARED = {
    "descriptor._validation",
    "descriptor._compat",
    "descriptor._elimination",
    "descriptor._coerce",
    "descriptor._arithmetic",
    "descriptor._results",
    "descriptor.tolerance",
}

#: Modules the pencil layer may import (besides itself): no system object anywhere.
PENCIL_MAY_IMPORT = {
    "descriptor.exceptions",
    "descriptor.tolerance",
    "descriptor._validation",
    "descriptor._elimination",
    "descriptor._results",
}

#: Transitional imports of old private names (the kept aliases of the former
#: ``analysis.py`` and ``system.py``), to be replaced by the shared names.
KNOWN_PRIVATE_IMPORTS: set = set()

#: Modules over the limit, with the reason.
LINE_LIMIT = 1000
KNOWN_LONG: dict = {}


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(ROOT)
        parts = list(rel.with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        if is_package:
            parts = parts[:-1]
        yield path, rel.as_posix(), ".".join(parts), parts if is_package else parts[:-1]


def _imports(path, package):
    """``(line, target module, imported name)`` of every ``from ... import`` of the package."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if not isinstance(node, ast.ImportFrom):
            continue
        if node.level:
            base = package[: len(package) - (node.level - 1)]
            target = ".".join(base + ([node.module] if node.module else []))
        else:
            target = node.module or ""
        if target.split(".")[0] != "descriptor":
            continue
        for alias in node.names:
            yield node.lineno, target, alias.name


def _is_module(name):
    try:
        importlib.import_module(name)
    except ImportError:
        return False
    return True


MODULES = list(_modules())


def test_the_scan_sees_the_package():
    names = {modname for _, _, modname, _ in MODULES}
    assert {"descriptor.system", "descriptor.analysis", "descriptor.pencil.infinity"} <= names


def test_no_private_name_is_imported_from_another_module():
    found = []
    for path, rel, modname, package in MODULES:
        for line, target, name in _imports(path, package):
            if name.startswith("__") or not name.startswith("_"):
                continue
            if _is_module(f"{target}.{name}"):
                continue  # a module (e.g. ``from . import _compat``): its names are checked
            if target in SHARED or target == modname:
                continue
            if target.startswith("descriptor.pencil") and name in getattr(
                importlib.import_module(target), "__all__", ()
            ):
                continue
            if (rel, target, name) in KNOWN_PRIVATE_IMPORTS:
                continue
            found.append(f"{rel}:{line}: from {target} import {name}")
    assert not found, "private names imported across modules:\n" + "\n".join(found)


def test_private_modules_of_the_pencil_layer_share_only_their_all():
    """Above the pencil layer, a name from one of its private modules (``_slicot``,
    ``_scaling``, ``_staircase``) must be listed in that module's ``__all__``."""
    found = []
    for path, rel, modname, package in MODULES:
        if modname.startswith("descriptor.pencil"):
            continue
        for line, target, name in _imports(path, package):
            parts = target.split(".")
            if parts[:2] != ["descriptor", "pencil"] or not any(
                p.startswith("_") for p in parts[2:]
            ):
                continue
            if name not in getattr(importlib.import_module(target), "__all__", ()):
                found.append(f"{rel}:{line}: from {target} import {name}")
    assert not found, "\n".join(found)


@pytest.mark.parametrize(
    "module",
    [m for m in MODULES if m[2].startswith("descriptor.pencil")],
    ids=lambda m: m[1],
)
def test_the_pencil_layer_never_imports_the_system_layer(module):
    path, rel, _, package = module
    outside = [
        f"{rel}:{line}: from {target} import {name}"
        for line, target, name in _imports(path, package)
        if not target.startswith("descriptor.pencil") and target not in PENCIL_MAY_IMPORT
    ]
    assert not outside, "\n".join(outside)


def test_no_module_is_over_the_line_limit():
    long = {
        rel: n
        for path, rel, _, _ in MODULES
        if (n := len(path.read_text(encoding="utf-8").splitlines())) > LINE_LIMIT
        and rel not in KNOWN_LONG
    }
    assert not long, f"modules over {LINE_LIMIT} lines: {long}"
