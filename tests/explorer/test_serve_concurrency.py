"""A served dashboard holds a class: one session's most expensive request does not hold up another's.

Bokeh client sessions (:class:`explorer.serving.BokehClient`: the browser's protocol, no rendering)
against a real ``explorer serve`` subprocess.
"""

from __future__ import annotations

import math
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


def _release(b, series, i):
    """B releases E once (value ``i`` of ``series``: new to the store's cache) and waits for the
    server's curves. Returns its start and end (``time.perf_counter``, s)."""
    s, base = b.slider("E ["), b.doc.get_model_by_name("curve_base")
    E = float(f"{6e9 * 10 ** (0.005 * (40 * series + i + 1)):.3g}")
    t0 = time.perf_counter()
    BokehClient.release(s, math.log10(E))
    assert b.run_until(lambda: abs(base.data["E"][0] / E - 1) < 1e-12, 30.0)
    return t0, time.perf_counter()


def _round(a, b, D, series):
    """A releases D; B releases E, one release after another, until A has its answer. Returns A's
    times from its release [s] (``message``: the pool's "taking longer" message, if one came;
    ``done``: the answer) and B's releases as (start, end) from A's release [s]."""
    a.run_until(lambda: "is taking longer than" not in a.alerts(), 60.0)  # A's previous request done
    refusal = f"D = {format_si(D)} Pa s"
    seen = {}
    t0 = time.perf_counter()

    def session_a():
        BokehClient.release(a.slider("D ["), math.log10(D))

        def answered():
            now = a.alerts()
            if "is taking longer than" in now and "message" not in seen:
                seen["message"] = time.perf_counter() - t0
            return "is followed for its first" in now and refusal in now

        seen["ok"] = a.run_until(answered, 60.0)
        seen["done"], seen["alerts"] = time.perf_counter() - t0, a.alerts()

    ta = threading.Thread(target=session_a)
    ta.start()
    releases = []
    while ta.is_alive() and len(releases) < 40:
        s, e = _release(b, series, len(releases))
        releases.append((s - t0, e - t0))
        b.run_until(lambda: False, 0.1)  # a pupil's pace, not a flood
    ta.join(60)
    assert seen.get("ok"), seen
    return seen, releases


def test_costly_request_does_not_block_another_session(server_url):
    """While A's costliest request computes (seconds, in the pool), B's releases are answered one
    after another, each in a fraction of A's wait: a blocked event loop would hold the one that comes
    in during A's integration until A's answer. When A's answer takes longer than the pool's
    deadline, A is told so first. No absolute time bound: this machine's speed, shared with other
    jobs, is not the test's subject."""
    a = BokehClient(server_url, COSTLY)
    b = BokehClient(server_url)
    try:
        a.run_until(lambda: all(len(a.doc.get_model_by_name(n).data["v"]) > 0
                                for n in ("gravity_curve", "cohesion_curve")), 60.0)
        a.run_until(lambda: not a.alerts(), 10.0)
        assert not a.alerts()
        rounds = []
        for k, D in enumerate((0.1, 0.13, 0.16)[:ROUNDS]):
            seen, releases = _round(a, b, D, series=k)
            inside = [e - s for s, e in releases if e < seen["done"]]
            told = seen["done"] < DEADLINE_S + 1.0 or seen.get("message", math.inf) < seen["done"]
            rounds.append(dict(answer_s=round(seen["done"], 2), message_s=seen.get("message"),
                               b_answered_meanwhile=len(inside), b_ms=[round(x * 1e3) for x in sorted(inside)]))
            assert "Raise the damping or d" in seen["alerts"] or "is taking longer than" in seen["alerts"], seen
            # a blocked loop holds the release that comes in during A's integration until A's answer
            if len(inside) >= 3 and max(inside) < 0.5 * seen["done"] and told:
                break
        else:
            pytest.fail(f"per round: {rounds}")
    finally:
        a.close()
        b.close()
