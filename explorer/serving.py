"""Run the dashboard in a subprocess on a free localhost port, and drive Chromium (tests, screenshots,
benchmarks). Not imported by the app itself."""

from __future__ import annotations

import asyncio
import contextlib
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

__all__ = ["free_port", "served", "CHROMIUM", "CHROMIUM_ARGS", "launch_chromium", "wait_for_curves",
           "BokehClient", "rss_mb", "OPEN_TIMEOUT_S", "wait_to_open_as_a_browser", "E_HANDLE_JS",
           "RECORD_WS_JS", "SET_LAW_JS", "open_all_following"]

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
ROOT = Path(__file__).resolve().parent.parent


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def served(port: int | None = None, timeout: float = 300.0, *, with_process: bool = False, command=None,
           ready_path: str = ""):
    """A dashboard server in a subprocess; yields the base URL ``http://127.0.0.1:PORT/``.

    ``timeout`` [s] bounds the wait for the first answer: generous, since on a busy machine the start
    (imports, the first page) can take minutes, and that must not fail a test; a server that exits
    fails at once with its output.

    By default it runs ``explorer serve``; ``command(port)`` may give another argument list (e.g.
    ``panel serve explorer/app.py``), answered at ``ready_path``. With ``with_process=True`` it
    yields ``(url, popen)`` (benchmarks read the server's memory).
    """
    port = port or free_port()
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    argv = command(port) if command else [sys.executable, "-m", "explorer.cli", "serve", "--port", str(port)]
    # its own process group: `--num-procs N` forks N servers, and all of them are stopped below
    proc = subprocess.Popen(argv, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            start_new_session=True)
    url = f"http://127.0.0.1:{port}/"
    try:
        t0 = time.monotonic()
        probe = url + (ready_path or "liveness")
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"server exited: {proc.stdout.read().decode(errors='replace')[-2000:]}")
            left = timeout - (time.monotonic() - t0)
            if left <= 0:
                raise RuntimeError(f"server did not answer within {timeout:g} s")
            try:
                # One request at a time, waited for as long as it takes: on a busy machine the first
                # answer can take many seconds, and a request given up on is still served (a page
                # builds a whole session), so short timeouts and retries would only load it further.
                urllib.request.urlopen(probe, timeout=left)  # noqa: S310 - localhost
                break
            except urllib.error.HTTPError:
                break  # any HTTP answer: the server is up
            except (urllib.error.URLError, OSError):
                time.sleep(0.3)  # not listening yet
        yield (url, proc) if with_process else url
    finally:
        _stop_group(proc)


def _stop_group(proc) -> None:
    """Stop the server and every process it forked (its process group): TERM, then KILL after 10 s."""
    try:
        os.killpg(proc.pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline:
        try:
            os.killpg(proc.pid, 0)  # anyone of the group still there?
        except ProcessLookupError:
            break
        proc.poll()  # reap the leader, so it does not linger as a zombie member
        time.sleep(0.1)
    else:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    proc.wait()


def launch_chromium(playwright):
    return playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)


#: JS: the eps_curve renderer's data (or null while the document is not there).
CURVE_JS = """() => { const d = window.Bokeh && Bokeh.documents[0];
  if (!d) return null; const r = d.get_model_by_name('eps_curve');
  if (!r) return null; const x = r.data_source.data; return {v: Array.from(x.v), eps: Array.from(x.eps),
  tau: Array.from(x.tau)}; }"""


def wait_for_curves(page, timeout: float = 30_000):
    """Wait until the eps_curve has data; returns it."""
    page.wait_for_function(f"() => {{ const c = ({CURVE_JS})(); return c && c.v.length > 0; }}", timeout=timeout)
    return page.evaluate(CURVE_JS)


def open_all_following(page, url: str) -> None:
    """Open the dashboard at ``url`` on a 1500 x 2400 viewport, which shows the curves, Fig. 1 and the
    animation, and wait until the animation follows (its view is on screen for the server)."""
    page.set_viewport_size({"width": 1500, "height": 2400})
    page.goto(url)
    wait_for_curves(page)
    page.wait_for_function("() => { const b = Bokeh.documents[0].get_model_by_name('trace_base');"
                           " return b && b.data.anim_on.length && b.data.anim_on[0] === 1; }")


#: JS: where the E slider's handle is, for a mouse to drag it: ``{id, x, y, w, value}`` (the slider
#: model's id, the handle's centre and the bar's width in CSS pixels, the slider's value), or null.
E_HANDLE_JS = """() => { for (const m of Bokeh.documents[0].all_models) { if (m.type === 'Slider'
  && String(m.title).startsWith('E [')) { const v = Bokeh.index.query_one(w => w.model === m);
    const h = v.shadow_el.querySelector('.noUi-handle').getBoundingClientRect();
    const bar = v.shadow_el.querySelector('.noUi-target').getBoundingClientRect();
    return {id: m.id, x: h.x + h.width / 2, y: h.y + h.height / 2, w: bar.width, value: m.value}; } } return null; }"""


#: JS for ``page.add_init_script``: record every text frame the page receives from the server in
#: ``window.__hkk_rx`` (installed before Bokeh connects).
RECORD_WS_JS = """(() => { window.__hkk_rx = []; const W = window.WebSocket;
  window.WebSocket = function(...a) { const ws = new W(...a);
    ws.addEventListener('message', (e) => { if (typeof e.data === 'string') window.__hkk_rx.push(e.data); });
    return ws; };
  window.WebSocket.prototype = W.prototype; Object.assign(window.WebSocket, W); })();"""

#: JS ``(name) => bool``: choose damping law ``name`` in the law selector (false if there is none).
SET_LAW_JS = """(name) => { for (const m of Bokeh.documents[0].all_models) {
  if (Array.isArray(m.options) && m.options.some(o => Array.isArray(o) && o[0] === name)) { m.value = name; return true; } }
  return false; }"""


def rss_mb(pid: int) -> float:
    """Resident memory [MB] of process ``pid`` (Linux ``/proc``)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


@contextlib.contextmanager
def _own_loop():
    """Run a client's own Tornado loop even where the calling thread already runs another one.

    Playwright's sync API (the browser tests, in the same pytest process) leaves its asyncio loop
    marked as running in the main thread, and asyncio refuses to start a second loop there; the
    client's loop is only ever run to completion inside this block, so the mark is set aside meanwhile.
    """
    outer = asyncio._get_running_loop()
    asyncio._set_running_loop(None)
    try:
        yield
    finally:
        asyncio._set_running_loop(outer)


#: How long a Bokeh client waits for the server to accept its session [s]. Bokeh's client opens its
#: websocket with Tornado's default 20 s request timeout; a saturated server (a loaded machine, or
#: every process busy with the sessions already open) takes longer to accept a new session, and the
#: client then fails with HTTP 599 "Timeout during request" (or "Connection to server was lost" when
#: the socket closes during the document pull) where a browser keeps waiting.
OPEN_TIMEOUT_S = 300.0


def wait_to_open_as_a_browser() -> None:
    """Let this process's Bokeh clients wait :data:`OPEN_TIMEOUT_S` for a session (process-wide)."""
    from tornado.httpclient import HTTPRequest

    HTTPRequest._DEFAULTS.update(connect_timeout=OPEN_TIMEOUT_S, request_timeout=OPEN_TIMEOUT_S)


class BokehClient:
    """One Bokeh client session of the served dashboard: what a browser sends, without rendering.

    Use from one thread (each client has its own Tornado loop, run only inside :meth:`run_until`).
    """

    def __init__(self, url: str, arguments: dict | None = None):
        import panel  # noqa: F401 - registers Panel's Bokeh models, which the pulled document holds
        from bokeh.client import pull_session
        from bokeh.document.events import MessageSentEvent
        from bokeh.events import DocumentReady

        wait_to_open_as_a_browser()
        with _own_loop():
            self.session = pull_session(url=url, arguments=arguments)  # arguments: the page's query
        self.doc = self.session.document
        # A browser sends DocumentReady once it has rendered; Panel holds back model updates until then.
        self.doc.callbacks.trigger_on_change(MessageSentEvent(self.doc, "bokeh_event", DocumentReady()))
        self._conn = self.session._connection  # its loop processes the server's messages
        self._waiting = False  # a message-reading coroutine left waiting by a timeout stop
        self.run_until(lambda: False, 1.0)  # let the server take DocumentReady in

    def run_until(self, pred, timeout: float) -> bool:
        """Process the server's messages until ``pred()`` or ``timeout`` seconds; returns ``pred()``.

        (ClientConnection's own ``_loop_until`` has no timeout, and a second reader must not start.)
        """
        if pred():
            return True
        conn, fired = self._conn, []

        def on_timeout():
            fired.append(1)
            conn._loop.stop()

        conn._until_predicate = pred
        stop = conn._loop.call_later(timeout, on_timeout)
        if not self._waiting:
            conn._loop.add_callback(conn._next)
        with _own_loop():
            conn._loop.start()
        conn._loop.remove_timeout(stop)
        self._waiting = bool(fired)
        return pred()

    def slider(self, label_start: str):
        """The Bokeh slider whose title starts with ``label_start`` (e.g. ``"E ["``)."""
        return next(m for m in self.doc.models
                    if type(m).__name__ == "Slider" and str(m.title).startswith(label_start))

    @staticmethod
    def release(slider, x: float) -> None:
        """What the browser sends when a slider is let go at ``x`` (``value_throttled``)."""
        slider.set_from_json("value_throttled", x)

    def alerts(self) -> str:
        """The texts of the page's visible alerts (messages), joined."""
        return "\n".join(m.text for m in self.doc.models
                         if isinstance(getattr(m, "text", None), str) and "hkk-alert" in m.text and m.visible)

    def close(self) -> None:
        self.session.close()
