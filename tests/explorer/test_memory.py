"""Releasing a closed session's memory: unreachable cycles are collected and the heap trimmed."""

import gc
import weakref

import threading

import pytest

from explorer import memory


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


def test_release_soon_schedules_one_release_for_many_sessions():
    tornado = pytest.importorskip("tornado.ioloop")
    loop = tornado.IOLoop(make_current=False)
    calls = []
    real = memory.release

    def counted():
        calls.append(1)
        real()

    async def close_many():
        for _ in range(5):
            memory.release_soon()
        await __import__("asyncio").sleep(memory.RELEASE_DELAY_S + 0.5)

    def run():  # in a thread of its own: the browser tests' loop may be marked running in this one
        try:
            loop.run_sync(close_many, timeout=30)
        except BaseException as exc:  # noqa: BLE001 - re-raised below, in the test's thread
            errors.append(exc)
        finally:
            loop.close()

    errors = []
    memory.release, saved = counted, memory.release
    try:
        worker = threading.Thread(target=run)
        worker.start()
        worker.join(60)
    finally:
        memory.release = saved
    if errors:
        raise errors[0]
    assert calls == [1]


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
