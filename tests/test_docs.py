"""The documentation: runnable pages and a complete API reference.

* Every ``>>>`` snippet of the user-guide pages and of the README runs (doctest with the
  suite's option flags).
* Every public name of ``descriptor`` and ``sliding`` appears in the API reference pages.
* The tables of the errata and verification pages agree with the test files they describe.

The Sphinx build itself (warnings as errors) is the last step of ``make test``.
"""

import doctest
import importlib
import inspect
import re
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
#: Pages whose ``>>>`` examples are executed.
DOCTEST_PAGES = sorted(
    p for p in DOCS.glob("*.rst") if re.search(r"(?m)^\s*>>> ", p.read_text(encoding="utf-8"))
)
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def test_the_tour_is_a_doctest_page():
    assert DOCS / "tour.rst" in DOCTEST_PAGES


@pytest.mark.parametrize("page", DOCTEST_PAGES, ids=[p.name for p in DOCTEST_PAGES])
def test_page_snippets_run(page):
    result = doctest.testfile(str(page), module_relative=False, optionflags=FLAGS, verbose=False)
    assert result.attempted > 0
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed"


def test_readme_snippets_run():
    """The README's "A first look" example (its quick start is checked by CI itself)."""
    readme = ROOT / "README.md"
    result = doctest.testfile(str(readme), module_relative=False, optionflags=FLAGS, verbose=False)
    assert result.attempted > 0
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed"


def _api_text():
    return "\n".join(p.read_text(encoding="utf-8") for p in (DOCS / "api").glob("*.rst"))


@pytest.mark.parametrize("package", ["descriptor", "sliding"])
def test_every_public_name_is_in_the_api_reference(package):
    text = _api_text()
    mod = importlib.import_module(package)
    missing = []
    for name in mod.__all__:
        obj = getattr(mod, name)
        if inspect.ismodule(obj):
            ok = f"automodule:: {obj.__name__}" in text
        else:
            home = importlib.import_module(getattr(obj, "__module__", package) or package)
            ok = (
                re.search(rf"(?m)^ +{re.escape(name)} *$", text) is not None  # autosummary
                or re.search(rf"auto(data|function|class):: {re.escape(name)}\b", text) is not None
                or (  # documented with its module
                    f"automodule:: {home.__name__}\n   :members:" in text
                    and name in getattr(home, "__all__", ())
                )
            )
        if not ok:
            missing.append(name)
    assert not missing, f"not in docs/api/*.rst: {missing}"


def test_errata_page_lists_every_erratum_test():
    page = (DOCS / "errata.rst").read_text(encoding="utf-8")
    tests = (ROOT / "tests" / "sliding" / "test_errata.py").read_text(encoding="utf-8")
    numbers = sorted({int(n) for n in re.findall(r"def test_erratum(\d\d)_", tests)})
    assert numbers, "no erratum tests found"
    for n in numbers:
        name = re.search(rf"def (test_erratum{n:02d}_\w+)", tests).group(1)
        assert name in page, f"erratum {n}: {name} not on the errata page"


def test_verification_page_counts_match_the_readme():
    page = (DOCS / "verification.rst").read_text(encoding="utf-8")
    readme = (ROOT / "tests" / "verification" / "README.md").read_text(encoding="utf-8")
    headline = re.search(r"\*\*(\d+) cases on (\d+) models from (\d+) source families\*\*", readme)
    assert headline, "the verification README lost its headline"
    cases, models, families = headline.groups()
    assert f"{cases} cases on {models} models from {families} source families" in page
