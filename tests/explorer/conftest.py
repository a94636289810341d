"""Fixtures of the explorer tests: one served dashboard for the browser tests and the Bokeh-client tests."""

from __future__ import annotations

import pytest

from explorer.serving import served


@pytest.fixture(scope="session")
def server_url():
    """Base URL of a dashboard served on a free localhost port for the whole test session (one per
    pytest worker): every test opens its own session on it, as the pupils of a class do."""
    with served() as url:
        yield url
