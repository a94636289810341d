"""A served dashboard holds a class: one session's most expensive request does not hold up another's.

Bokeh client sessions (:class:`explorer.serving.BokehClient`: the browser's protocol, no rendering)
against a real ``explorer serve`` subprocess.
"""

from __future__ import annotations

import math
import os
import threading
import time

import pytest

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


def _round(a, b, D):
    """A releases D; B releases E ten times meanwhile. Returns (B's latencies [s], A's wait [s], A's alerts)."""
    result = {}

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
    s, base = b.slider("E ["), b.doc.get_model_by_name("curve_base")
    lat = []
    for i in range(10):
        E = float(f"{6e9 * 10 ** (0.05 * (i + 1) * (1 if D < 0.12 else -1)):.3g}")
        t0 = time.perf_counter()
        BokehClient.release(s, math.log10(E))
        assert b.run_until(lambda: abs(base.data["E"][0] / E - 1) < 1e-12, 30.0)
        lat.append(time.perf_counter() - t0)
        b.run_until(lambda: False, 0.1)
    ta.join(60)
    ok, t_a, alerts = result["a"]
    assert ok, alerts
    return sorted(lat), t_a, alerts


def test_costly_request_does_not_block_another_session(server_url):
    a = BokehClient(server_url, COSTLY)
    b = BokehClient(server_url)
    try:
        a.run_until(lambda: all(len(a.doc.get_model_by_name(n).data["v"]) > 0
                                for n in ("gravity_curve", "cohesion_curve")), 60.0)
        a.run_until(lambda: not a.alerts(), 10.0)
        assert not a.alerts()
        seen = []
        for D in (0.1, 0.13, 0.16)[:ROUNDS]:
            lat, t_a, alerts = _round(a, b, D)
            p95 = lat[min(len(lat) - 1, round(0.95 * (len(lat) - 1)))]
            seen.append(([round(x * 1e3) for x in lat], round(t_a, 2)))
            assert "Raise the damping or d" in alerts or "is taking longer than" in alerts, alerts
            # A: an answer or a clear message within 2 s; B: p95 under 300 ms meanwhile
            if p95 < 0.3 and t_a < 2.0:
                break
        else:
            msg = f"B's release latencies [ms] while A computes, and A's wait [s], per round: {seen}"
            load = os.getloadavg()[0]
            if load > 3 * (os.cpu_count() or 1):  # other jobs hold the cores: the bounds are not measurable
                pytest.skip(f"load average {load:.1f} on {os.cpu_count()} cores; {msg}")
            pytest.fail(msg)
    finally:
        a.close()
        b.close()
