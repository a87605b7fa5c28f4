"""Every public function and class of ``descriptor`` and ``sliding`` has a complete docstring.

"Public" means the names of ``descriptor.__all__`` and ``sliding.__all__`` and of the
``__all__`` of the public modules they export (``descriptor.exceptions``,
``sliding.exceptions``, ``sliding.models``, ``sliding.paper``) and of ``sliding.study``
(imported on demand).  The sections are parsed with ``numpydoc.docscrape``; the rules
(docs/develop.rst, "Docstrings"):

* every object: a one-line summary;
* functions: ``Parameters`` (when the signature has any), ``Returns`` (or ``Yields``),
  ``Raises``, ``References`` (or a dated citation in ``Notes``), ``Examples``;
* classes built by the user: the same, ``Parameters`` describing the constructor and no
  ``Returns``;
* result structures (dataclasses): ``Attributes`` naming every field (a line may name several,
  ``a, b : float``) -- the function that builds them carries the references and examples;
* exceptions and warnings, ``typing.Protocol`` interfaces, constants: the summary only.

Known gaps are listed in :data:`KNOWN_GAPS` (object -> missing sections).  A listed object
must still have every section not listed, and a test whose gaps are all fixed fails until
its entry is removed: empty the list as the docstrings are completed.
"""

import dataclasses
import importlib
import inspect
import re
import typing
import warnings

import pytest

numpydoc_docscrape = pytest.importorskip("numpydoc.docscrape")

MODULES = {
    "descriptor": None,
    "descriptor.exceptions": None,
    "sliding": None,
    "sliding.exceptions": None,
    "sliding.models": None,
    "sliding.paper": None,
    "sliding.study": None,
}

#: Dated citation in Notes (a year 1900-2099) or a numbered reference ``[1]``.
_CITATION = re.compile(r"\b(19|20)\d\d\b|\[\d+\]")

#: Missing sections of the current docstrings (to be emptied).
KNOWN_GAPS = {}


def _public_objects():
    seen, out = set(), []
    for modname in MODULES:
        mod = importlib.import_module(modname)
        for name in mod.__all__:
            obj = getattr(mod, name)
            if inspect.ismodule(obj):
                continue
            key = id(obj)
            if key in seen:
                continue
            seen.add(key)
            out.append((f"{modname}.{name}", obj))
    return out


OBJECTS = _public_objects()


def _kind(obj):
    if inspect.isclass(obj):
        if issubclass(obj, BaseException):
            return "exception"
        if getattr(obj, "_is_protocol", False) or typing.Protocol in obj.__mro__:
            return "protocol"
        if dataclasses.is_dataclass(obj):
            return "dataclass"
        return "class"
    if callable(obj):
        return "function"
    return "constant"


def _has_parameters(obj):
    target = obj.__init__ if inspect.isclass(obj) else obj
    try:
        sig = inspect.signature(target)
    except (TypeError, ValueError):
        return True
    params = [p for p in sig.parameters.values() if p.name not in ("self", "cls")]
    return bool(params)


def _names_in(section):
    names = set()
    for item in section:
        names.update(n.strip().lstrip("*") for n in item.name.split(","))
    return names


def missing_sections(obj):
    """The sections the rules require and the docstring of ``obj`` lacks (sorted)."""
    kind = _kind(obj)
    if kind == "constant":  # documented by ``#:`` comments in the module (autodoc reads them)
        return []
    raw = inspect.getdoc(obj) or ""
    if not raw.strip():
        return ["Summary"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        doc = (
            numpydoc_docscrape.ClassDoc(obj, config={"show_class_members": False})
            if inspect.isclass(obj)
            else numpydoc_docscrape.FunctionDoc(obj)
        )
    missing = []
    if not doc["Summary"]:
        missing.append("Summary")
    if kind in ("exception", "protocol"):
        return missing
    if kind == "dataclass":
        fields = {f.name for f in dataclasses.fields(obj) if not f.name.startswith("_")}
        undocumented = fields - _names_in(doc["Attributes"]) - _names_in(doc["Parameters"])
        if undocumented:
            missing.append("Attributes")
        return missing
    if _has_parameters(obj) and not doc["Parameters"]:
        missing.append("Parameters")
    if kind == "function" and not (doc["Returns"] or doc["Yields"]):
        missing.append("Returns")
    if not doc["Raises"]:
        missing.append("Raises")
    if not doc["References"] and not _CITATION.search("\n".join(doc["Notes"])):
        missing.append("References")
    if not doc["Examples"]:
        missing.append("Examples")
    return missing


def test_every_public_name_is_checked():
    names = {n for n, _ in OBJECTS}
    assert "descriptor.place_pd" in names and "sliding.paper.run" in names
    assert set(KNOWN_GAPS) <= names, sorted(set(KNOWN_GAPS) - names)


@pytest.mark.parametrize("name, obj", OBJECTS, ids=[n for n, _ in OBJECTS])
def test_docstring_sections(name, obj):
    missing = missing_sections(obj)
    known = KNOWN_GAPS.get(name, [])
    new = sorted(set(missing) - set(known))
    assert not new, f"{name}: missing {new}"
    if known:
        fixed = sorted(set(known) - set(missing))
        assert not fixed, f"{name}: {fixed} now present: remove them from KNOWN_GAPS"
        pytest.xfail(f"known docstring gaps: {', '.join(known)}")
