"""Browser-test fixtures: Debian's Chromium (never downloaded) on the served dashboard (``server_url``)."""

from __future__ import annotations

import pytest

from explorer.serving import CHROMIUM, CHROMIUM_ARGS, CURVE_JS, wait_for_curves
from tests.explorer.browser.shared import SharedPage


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


#: JS: what the default page shows, to compare after a Reset: the address bar (every parameter), the
#: curves, the message and the Fig. 1 trace (a function of the state: the same arrays, the same state).
_SHOWN = f"""() => {{ const c = ({CURVE_JS})(), d = Bokeh.documents[0];
  const t = d.get_model_by_name('trace_delta'), alert = d.get_model_by_name('alert');
  return {{search: location.search, v: c ? c.v.join() : '', eps: c ? c.eps.join() : '',
           alert: !!(alert && alert.visible), trace: t ? Array.from(t.data_source.data.delta) : []}}; }}"""

#: JS: is the page showing ``want`` (a ``_SHOWN``)? The trace to 1e-12 of its maximum: the page draws
#: it from the trace table, the first load from the server's own (the same values to rounding).
_SHOWS = f"""(want) => {{ const now = ({_SHOWN})();
  for (const k of ['search', 'v', 'eps', 'alert']) {{ if (now[k] !== want[k]) return false; }}
  const a = now.trace, b = want.trace; if (a.length !== b.length) return false;
  const top = Math.max(...b.map(Math.abs));
  return a.every((x, i) => Math.abs(x - b[i]) <= 1e-12 * top); }}"""


@pytest.fixture(scope="module")
def _shared_default(browser, browser_context_args, server_url):
    def open_page(page):
        page = watched(page, server_url)
        page.goto(server_url)
        wait_for_curves(page)
        page.wait_for_function("() => { const t = Bokeh.documents[0].get_model_by_name('trace_delta');"
                               " return t && t.data_source.data.delta.length > 10; }")
        return page

    context = browser.new_context(**browser_context_args)
    try:
        yield SharedPage(context, open_page, _SHOWN, _SHOWS, "Reset", lambda p: not (p.errors or p.foreign))
    finally:
        context.close()


@pytest.fixture
def dashboard(_shared_default):
    """The default dashboard (watched), shared by the tests of a module that start there
    (:class:`SharedPage`): its Reset takes ~0.5 s where a new page costs the server a session's build
    and the browser its document, seconds. What it first showed: the address bar, the curves, the
    message and the trace. Console errors and foreign requests are recorded from its load on: a test
    asserting none sees the load's too."""
    return _shared_default.get()


@pytest.fixture(scope="session")
def export_page_file(tmp_path_factory):
    """One static export (the MCC preset's defaults), written once for every test that opens it."""
    from explorer.export import export_html

    path = tmp_path_factory.mktemp("export-page") / "hkk.html"
    export_html(path)
    return path
