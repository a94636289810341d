"""A served dashboard holds a class: one session's most expensive request does not hold up another's.

Bokeh client sessions (:class:`explorer.serving.BokehClient`: the browser's protocol, no rendering)
against a real ``explorer serve`` subprocess.
"""

from __future__ import annotations

import math
import os
import statistics
import threading
import time

import pytest

from explorer.pool import DEADLINE_S
from explorer.serving import BokehClient
from explorer.state import format_si

#: The costliest parameters a link can ask for: gravity and cohesion on (at the largest surface
#: energy); session A then lets the D slider go near its left end: a nearly elastic sphere whose drop
#: would rebound thousands of times.
COSTLY = {"gravity": "true", "d": "1e-4", "gamma": "10"}
#: Rounds tried: on a machine shared with other jobs one round can be slow for reasons of its own; a
#: blocked event loop makes every round slow (B then waits as long as A's integration: seconds, and
#: A's answer is as late).
ROUNDS = 3


def _releases(b, series):
    """B releases E ten times, each awaited; returns B's latencies [s], sorted. Each ``series`` (0, 1,
    ...) has E values of its own: the store's cache answers none of them."""
    s, base = b.slider("E ["), b.doc.get_model_by_name("curve_base")
    lat = []
    for i in range(10):
        E = float(f"{6e9 * 10 ** (0.01 * (10 * series + i + 1)):.3g}")
        t0 = time.perf_counter()
        BokehClient.release(s, math.log10(E))
        assert b.run_until(lambda: abs(base.data["E"][0] / E - 1) < 1e-12, 30.0)
        lat.append(time.perf_counter() - t0)
        b.run_until(lambda: False, 0.1)
    return sorted(lat)


def _round(a, b, D, series):
    """A releases D; B releases E ten times meanwhile. Returns (B's latencies [s], A's wait [s], A's alerts)."""
    result = {}
    # A's previous request done: the message it shows now is the settled one, and a new one differs
    a.run_until(lambda: "is taking longer than" not in a.alerts(), 60.0)
    before = a.alerts()
    refusal = f"D = {format_si(D)} Pa s"

    def answered():
        now = a.alerts()
        return ("is followed for its first" in now and refusal in now) or ("is taking longer than" in now and now != before)

    def session_a():
        t0 = time.perf_counter()
        BokehClient.release(a.slider("D ["), math.log10(D))
        ok = a.run_until(answered, 30.0)
        result["a"] = (ok, time.perf_counter() - t0, a.alerts())

    ta = threading.Thread(target=session_a)
    ta.start()
    lat = _releases(b, series)
    ta.join(60)
    ok, t_a, alerts = result["a"]
    assert ok, alerts
    return lat, t_a, alerts


def _p95(lat):
    return lat[min(len(lat) - 1, round(0.95 * (len(lat) - 1)))]


def test_costly_request_does_not_block_another_session(server_url):
    """B's releases while A's costliest request computes take about as long as B's releases alone
    (a blocked event loop makes B wait out A's whole integration: seconds), and A gets its answer or
    the pool's message on time. Bounds relative to B alone, measured first: this machine's speed,
    shared with other jobs, is not the test's subject."""
    a = BokehClient(server_url, COSTLY)
    b = BokehClient(server_url)
    try:
        a.run_until(lambda: all(len(a.doc.get_model_by_name(n).data["v"]) > 0
                                for n in ("gravity_curve", "cohesion_curve")), 60.0)
        a.run_until(lambda: not a.alerts(), 10.0)
        assert not a.alerts()
        alone = _releases(b, 0) + _releases(b, 1)
        p50, p95_alone = statistics.median(alone), _p95(alone)
        # B: p95 within twice its own p95 alone and 100 ms; A: the pool's deadline, then the
        # message's way back (a few of B's round trips)
        b_bound, a_bound = 2 * p95_alone + 0.1, DEADLINE_S + 0.5 + 4 * p50
        seen = []
        for k, D in enumerate((0.1, 0.13, 0.16)[:ROUNDS]):
            lat, t_a, alerts = _round(a, b, D, series=2 + k)
            seen.append(([round(x * 1e3) for x in lat], round(t_a, 2)))
            assert "Raise the damping or d" in alerts or "is taking longer than" in alerts, alerts
            if _p95(lat) < b_bound and t_a < a_bound:
                break
        else:
            msg = (f"B alone p50 / p95 {p50 * 1e3:.0f} / {p95_alone * 1e3:.0f} ms; B's release latencies [ms] "
                   f"while A computes (p95 bound {b_bound * 1e3:.0f} ms) and A's wait [s] (bound {a_bound:.2f}), "
                   f"per round: {seen}")
            load = os.getloadavg()[0]
            if load > 3 * (os.cpu_count() or 1):  # other jobs hold the cores: the bounds are not measurable
                pytest.skip(f"load average {load:.1f} on {os.cpu_count()} cores; {msg}")
            pytest.fail(msg)
    finally:
        a.close()
        b.close()
