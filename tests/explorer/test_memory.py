"""Releasing a closed session's memory: unreachable cycles are collected and the heap trimmed."""

import asyncio
import gc
import importlib
import threading
import weakref

import pytest

from explorer import law_store, memory, pool, store


class _Node:
    pass


def test_release_collects_unreachable_cycles():
    a, b = _Node(), _Node()
    a.other, b.other = b, a  # a cycle: reference counting alone never frees it
    gone = weakref.ref(a)
    gc.disable()
    try:
        del a, b
        assert gone() is not None
        memory.release()
        assert gone() is None
    finally:
        gc.enable()


def _on_a_loop(coroutine_fn):
    """Run ``coroutine_fn()`` to completion on a Tornado loop of its own, in a thread of its own (the
    browser tests' loop may be marked running in this one); re-raises what it raised."""
    tornado = pytest.importorskip("tornado.ioloop")
    loop = tornado.IOLoop(make_current=False)
    errors = []

    def run():
        try:
            loop.run_sync(coroutine_fn, timeout=30)
        except BaseException as exc:  # noqa: BLE001 - re-raised below, in the test's thread
            errors.append(exc)
        finally:
            loop.close()

    worker = threading.Thread(target=run)
    worker.start()
    worker.join(60)
    if errors:
        raise errors[0]


def test_release_soon_schedules_one_release_for_many_sessions():
    calls = []
    real = memory.release

    def counted():
        calls.append(1)
        real()

    async def close_many():
        for _ in range(5):
            memory.release_soon()
        await asyncio.sleep(memory.RELEASE_DELAY_S + 0.5)

    memory.release, saved = counted, memory.release
    try:
        _on_a_loop(close_many)
    finally:
        memory.release = saved
    assert calls == [1]


def _cached_entries() -> int:
    return memory.cached_result_entries()


def _fill_caches(E: float) -> None:
    kw = dict(E=E, nu=0.3, rho=1560.0, D=1e-5, d=1e-4, target="plane")
    store.curves(**kw)
    store.point(**kw, v=1.0)
    pool._RESULTS[("probe", E)] = object()


def test_result_caches_are_kept_while_a_session_is_open_and_emptied_after_the_last():
    """The shared result caches keep their hits for as long as any session of the process is open; the
    release after the last session's destroy hook empties them (their entries would pin the pages of
    the freed sessions' memory)."""
    base = memory.open_sessions()
    seen = {}

    async def two_sessions():
        memory.session_opened()
        memory.session_opened()
        _fill_caches(6.1e9)
        memory.session_closed()
        await asyncio.sleep(memory.RELEASE_DELAY_S + 0.5)  # the release has run: one session still open
        seen["one open"] = _cached_entries()
        _fill_caches(6.2e9)  # the session still open keeps using them
        memory.session_closed()
        seen["at the last close"] = _cached_entries()
        await asyncio.sleep(memory.RELEASE_DELAY_S + 0.5)
        seen["after the release"] = _cached_entries()

    assert base == 0
    _on_a_loop(two_sessions)
    assert memory.open_sessions() == 0
    assert seen["one open"] >= 3
    assert seen["at the last close"] >= 6  # a destroy hook alone clears nothing: the release does
    assert seen["after the release"] == 0


def test_clear_result_caches_empties_every_module_listed():
    _fill_caches(6.3e9)
    law_store.curves(damping="viscoelastic", E=6e9, nu=0.3, rho=1560.0, d=1e-4, target="plane",
                     values={"eta0": 1e-3})
    dropped = memory.clear_result_caches()
    assert dropped >= 4
    assert memory.cached_result_entries() == 0
    for name in memory.RESULT_CACHES:
        assert importlib.import_module(name).clear_caches() == 0, name


WARM_UP_PROBE = """
import gc, weakref
from explorer import app, views
made = []
init = views.Dashboard.__init__
def counted(self, *args, **kw):
    made.append(weakref.ref(self))
    init(self, *args, **kw)
views.Dashboard.__init__ = counted
app.warm_up()
gc.collect()
print(len(made), sum(r() is not None for r in made), gc.get_freeze_count())
"""


def test_warm_up_builds_a_page_and_leaves_none_behind():
    """A serving process builds one page before its first session and keeps nothing of it: what is
    left (modules, tables, caches) is frozen out of the collector's way. In a process of its own:
    freezing is for the life of a process."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", WARM_UP_PROBE], capture_output=True, text=True, timeout=300,
                         check=True).stdout.split()
    made, alive, frozen = map(int, out[-3:])
    assert made == 1 and alive == 0
    assert frozen > 10_000  # the imports and tables, now permanent
