"""A closed session leaves nothing behind: its dashboard is freed and the server's memory returns.

A real ``explorer serve`` in a subprocess (``session_memory_server.py``: the same command, plus a count
of what is alive at ``/alive`` and Bokeh's closed-session check every 0.5 s instead of 17 s), driven
by Bokeh client sessions (:class:`explorer.serving.BokehClient`: the browser's protocol, no rendering).
Each session releases the E and v sliders, so the curves, the trace and their pool jobs run.
"""

from __future__ import annotations

import json
import math
import sys
import threading
import time
import urllib.request
from pathlib import Path

import pytest

from explorer.memory import RELEASE_DELAY_S
from explorer.serving import BokehClient, rss_mb, served

SERVER = Path(__file__).with_name("session_memory_server.py")
#: Sessions opened (all at once, in THREADS threads) and closed.
SESSIONS, THREADS = 30, 5
#: Sessions opened and closed before the idle memory is measured (imports, caches, allocator arenas).
WARM_UP = 3
#: Resident memory after the sessions close, relative to the warmed idle value, within this time [s]
#: after the server has destroyed the last of them.
RSS_TOLERANCE, RSS_WITHIN_S = 0.10, 30.0


def _alive(url: str, count: bool = False) -> dict:
    with urllib.request.urlopen(url + "alive" + ("?count=1" if count else ""), timeout=60) as r:  # noqa: S310
        return json.loads(r.read())


def _all_closed(url: str, timeout: float = 120.0) -> None:
    """Wait until the server has destroyed every session, and for the release that follows."""
    t_end = time.monotonic() + timeout
    while _alive(url)["sessions"]:
        assert time.monotonic() < t_end, f"sessions still open {timeout:g} s after their clients closed"
        time.sleep(0.25)
    time.sleep(RELEASE_DELAY_S + 1.0)


def _use(client: BokehClient, k: int) -> None:
    """Release E (the curves) and then v (the trace), waiting for each answer."""
    base = client.doc.get_model_by_name("curve_base")
    E = float(f"{6e9 * 10 ** (0.02 * (k % 40 + 1)):.3g}")
    BokehClient.release(client.slider("E ["), math.log10(E))
    assert client.run_until(lambda: abs(base.data["E"][0] / E - 1) < 1e-12, 60.0), "the curves did not arrive"
    BokehClient.release(client.slider("v ["), math.log10(0.1 + 0.01 * k))
    client.run_until(lambda: False, 0.5)


def _sessions(url: str, n: int, threads: int, during=None) -> None:
    """Open ``n`` sessions in ``threads`` threads, all open together, use each, then close them all
    (``during()`` is called once all are open and used, before they close)."""
    errors, opened = [], []
    both_open = threading.Barrier(threads)

    def run(i):
        mine = []
        try:
            for k in range(i, n, threads):
                c = BokehClient(url)
                mine.append(c)
                _use(c, k)
            opened.append(len(mine))
        except BaseException as exc:  # noqa: BLE001 - re-raised in the test's thread
            errors.append(exc)
        finally:
            try:
                if both_open.wait(180) == 0 and during is not None:
                    during()
                both_open.wait(180)
            except threading.BrokenBarrierError:
                pass
            for c in mine:
                c.close()

    workers = [threading.Thread(target=run, args=(i,)) for i in range(threads)]
    for w in workers:
        w.start()
    for w in workers:
        w.join(400)
    if errors:
        raise errors[0]
    assert sum(opened) == n


@pytest.fixture(scope="module")
def server():
    argv = lambda port: [sys.executable, str(SERVER), "serve", "--port", str(port)]  # noqa: E731
    with served(timeout=180, with_process=True, command=argv) as (url, proc):
        yield url, proc


def test_closed_sessions_free_their_dashboards_and_memory(server):
    url, proc = server
    _sessions(url, WARM_UP, WARM_UP)
    _all_closed(url)
    warm = _alive(url, count=True)
    assert warm["dashboards"] == 0, f"{warm['dashboards']} dashboards of closed warm-up sessions are alive"
    idle = rss_mb(proc.pid)
    during = []

    _sessions(url, SESSIONS, THREADS, during=lambda: during.append(_alive(url)))
    peak = rss_mb(proc.pid)
    _all_closed(url)
    t_end = time.monotonic() + RSS_WITHIN_S
    while (after := rss_mb(proc.pid)) > idle * (1 + RSS_TOLERANCE) and time.monotonic() < t_end:
        time.sleep(0.5)
    left = _alive(url, count=True)
    assert left["release"] > warm["release"], f"no release after the sessions closed: {left}"
    assert left["dashboards"] == 0, f"{left['dashboards']} of {SESSIONS} closed sessions' dashboards are alive"
    # the shared result caches serve their hits while sessions are open, and are emptied after the last
    assert during and during[0]["cached"] > 0, f"no cached results while {SESSIONS} sessions were open: {during}"
    assert left["cached"] == 0, f"{left['cached']} cached results kept after every session closed: {left}"
    assert left["documents"] <= warm["documents"], f"Bokeh documents alive: {warm['documents']} -> {left['documents']}"
    assert after <= idle * (1 + RSS_TOLERANCE), (
        f"server RSS {after:.0f} MB after {SESSIONS} sessions closed, warmed idle {idle:.0f} MB "
        f"(peak {peak:.0f} MB): more than {100 * RSS_TOLERANCE:g} % above idle {RSS_WITHIN_S:g} s after the last "
        f"closed; server: {left}")
