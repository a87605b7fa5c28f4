"""Shared pytest configuration.

Profiles
--------
The default run keeps the whole suite within about 20 minutes on two cores.  Heavy runs
(thousands of property cases, large sizes) are enabled with ``pytest --heavy``, which also
switches hypothesis to the ``heavy`` profile.
"""

import os

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

# The default profile (the test command, CI) is derandomized: the same 100 examples per
# property on every machine, so a failure is reproducible; the heavy profile explores
# fresh random examples (``pytest --heavy``).
settings.register_profile(
    "default",
    max_examples=100,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.register_profile(
    "heavy",
    max_examples=2500,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)


def pytest_addoption(parser):
    parser.addoption(
        "--heavy",
        action="store_true",
        default=False,
        help="run heavy tests (marked 'heavy') and the heavy hypothesis profile",
    )


def pytest_configure(config):
    heavy = config.getoption("--heavy") or os.environ.get("DESCRIPTOR_HEAVY") == "1"
    settings.load_profile("heavy" if heavy else "default")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--heavy") or os.environ.get("DESCRIPTOR_HEAVY") == "1":
        return
    skip = pytest.mark.skip(reason="heavy test: run with --heavy")
    for item in items:
        if "heavy" in item.keywords:
            item.add_marker(skip)
