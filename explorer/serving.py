"""Run the dashboard in a subprocess on a free localhost port, and drive Chromium (tests, screenshots,
benchmarks). Not imported by the app itself."""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

__all__ = ["free_port", "served", "CHROMIUM", "CHROMIUM_ARGS", "launch_chromium", "wait_for_curves"]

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
    proc = subprocess.Popen(argv, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}/"
    try:
        t0 = time.monotonic()
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"server exited: {proc.stdout.read().decode(errors='replace')[-2000:]}")
            try:
                urllib.request.urlopen(url + "liveness", timeout=1)  # noqa: S310 - localhost
                break
            except Exception:  # noqa: BLE001
                try:
                    urllib.request.urlopen(url + ready_path, timeout=5)  # noqa: S310
                    break
                except Exception:  # noqa: BLE001
                    pass
            if time.monotonic() - t0 > timeout:
                raise RuntimeError("server did not start")
            time.sleep(0.3)
        yield (url, proc) if with_process else url
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()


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
