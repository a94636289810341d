"""Browser-test fixtures: Debian's Chromium (never downloaded) on the served dashboard (``server_url``)."""

from __future__ import annotations

import pytest

from explorer.serving import CHROMIUM, CHROMIUM_ARGS


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    """pytest-playwright: launch the system Chromium with the offline-friendly flags."""
    return {**browser_type_launch_args, "executable_path": CHROMIUM, "args": CHROMIUM_ARGS, "headless": True}


@pytest.fixture
def app_page(page, server_url):
    """A page with console errors, page errors and non-local requests recorded (the latter aborted)."""
    page.errors = []
    page.foreign = []
    page.on("console", lambda m: page.errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: page.errors.append(str(e)))

    def route(r):
        u = r.request.url
        if u.startswith(server_url.rstrip("/").rsplit(":", 1)[0]) or u.startswith(("data:", "blob:")):
            r.continue_()
        else:
            page.foreign.append(u)
            r.abort()

    page.route("**/*", route)
    page.set_default_timeout(60_000)  # a bound on each wait, generous for a busy machine (two test workers)
    return page


@pytest.fixture(scope="session")
def export_page_file(tmp_path_factory):
    """One static export (the MCC preset's defaults), written once for every test that opens it."""
    from explorer.export import export_html

    path = tmp_path_factory.mktemp("export-page") / "hkk.html"
    export_html(path)
    return path
