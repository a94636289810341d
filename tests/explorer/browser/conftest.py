"""Browser-test fixtures: Debian's Chromium (never downloaded) on the served dashboard (``server_url``)."""

from __future__ import annotations

import pytest

from explorer.serving import CHROMIUM, CHROMIUM_ARGS


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    """pytest-playwright: launch the system Chromium with the offline-friendly flags."""
    return {**browser_type_launch_args, "executable_path": CHROMIUM, "args": CHROMIUM_ARGS, "headless": True}


def watched(page, server_url):
    """``page`` with console errors, page errors and non-local requests recorded (the latter aborted)."""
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


@pytest.fixture
def app_page(page, server_url):
    """A fresh page (its own browser context), watched."""
    return watched(page, server_url)


@pytest.fixture(scope="module")
def module_page(browser, browser_context_args, server_url):
    """One watched page for the tests of a module that only look at what one shared action did (a page
    load costs a few seconds: the server builds a session for it)."""
    context = browser.new_context(**browser_context_args)
    try:
        yield watched(context.new_page(), server_url)
    finally:
        context.close()


@pytest.fixture(scope="session")
def export_page_file(tmp_path_factory):
    """One static export (the MCC preset's defaults), written once for every test that opens it."""
    from explorer.export import export_html

    path = tmp_path_factory.mktemp("export-page") / "hkk.html"
    export_html(path)
    return path
