"""Shared fixtures and Hypothesis profiles."""

import os

import pytest
from hypothesis import settings

settings.register_profile("ci", max_examples=30, deadline=None, derandomize=True)
settings.register_profile("dev", max_examples=15, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))

MCC = dict(E=6e9, nu=0.3, rho=1560.0)


def pytest_addoption(parser):
    parser.addoption("--exhaustive", action="store_true",
                     help="also run the cases marked exhaustive (their own .ci/run step)")


def pytest_collection_modifyitems(config, items):
    """Cases marked ``exhaustive`` repeat a check over a long list (every payload, say), or are one
    integration of many seconds; the README's test command runs a representative few of them,
    ``--exhaustive`` all."""
    if config.getoption("--exhaustive"):
        return
    skip = pytest.mark.skip(reason="exhaustive case: python3 -m pytest --exhaustive (its own CI step)")
    for item in items:
        if item.get_closest_marker("exhaustive") is not None:
            item.add_marker(skip)
