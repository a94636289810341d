"""The dashboard's worker pool: every integration runs in a worker process, off the server's event loop.

Why processes: SciPy's ODE solvers call the Python right-hand side at every step and hold the GIL
while they do, so two integrations in two threads run one after the other, and each takes the GIL
from the event loop too. Measured side by side (``python3 tests/benchmarks/bench_pool.py``,
``tests/benchmarks/results/pool.md``): processes finish the same integrations about twice as fast as
threads on two cores, and leave the event loop answering within a millisecond.

One server process owns one pool (created on first use, so each process of ``explorer serve
--num-procs N`` gets its own). Results are kept in a small LRU cache in the server process, so a
repeated request costs no round trip. :class:`Latest` is the per-session side: the newest request of
one kind wins (older ones are cancelled if still queued, their results dropped otherwise), a busy
indicator appears if the answer takes longer than :data:`BUSY_AFTER_S`, and a request that has not
answered within :data:`DEADLINE_S` says so in the page while the last good state stays shown. What
each request may cost is bounded before it starts by the store (e.g. the rebounds of a ball drop),
so on an idle machine every request answers within the deadline.
"""

from __future__ import annotations

import collections
import concurrent.futures as cf
import multiprocessing
import os
import threading

from . import transport

__all__ = ["DEADLINE_S", "BUSY_AFTER_S", "DEFAULT_WORKERS", "configure", "workers", "start", "submit", "shutdown",
           "Latest", "StillComputing",
           "cached_entries", "clear_caches"]

#: Every request the dashboard sends to the pool answers or is refused within this time [s] (2 s
#: from the release, with the time the release and the answer take to travel).
DEADLINE_S = 1.2
#: The busy indicator appears only for requests slower than this [s] (a 10 ms trace never flickers).
BUSY_AFTER_S = 0.15
#: Worker processes per server process unless :func:`configure` says otherwise.
DEFAULT_WORKERS = 2
#: Scheduling priority of the workers below the server process (``os.nice`` increment).
WORKER_NICENESS = 5
#: Results kept in the server process (each a few tens of kB): bounded, shared by all sessions.
RESULT_CACHE_ITEMS = 128

_STATE = {"workers": DEFAULT_WORKERS, "executor": None, "pid": None}
_LOCK = threading.Lock()
_RESULTS: collections.OrderedDict = collections.OrderedDict()


class StillComputing(Exception):
    """A request has not answered within :data:`DEADLINE_S`: the page says so and keeps its last good
    state; the answer is shown when it comes (unless a newer request supersedes it)."""


def configure(n_workers: int) -> None:
    """Set the number of worker processes (before the pool's first use in this process)."""
    if not 1 <= int(n_workers) <= 64:
        raise ValueError(f"workers = {n_workers!r} is out of range; valid range: [1, 64]")
    with _LOCK:
        if _STATE["executor"] is not None and _STATE["pid"] == os.getpid():
            raise RuntimeError("the worker pool is already running in this process")
        _STATE["workers"] = int(n_workers)


def workers() -> int:
    """Worker processes per server process."""
    return _STATE["workers"]


def _watch_parent(server_pid: int) -> None:
    """Worker initializer: exit when the server process is gone (a killed server leaves no orphans),
    run below the server's priority, load the master tables."""
    import time

    def watch():
        while True:
            time.sleep(1.0)
            try:
                os.kill(server_pid, 0)
            except ProcessLookupError:
                os._exit(0)
            except PermissionError:  # the pid was reused by someone else's process
                os._exit(0)

    threading.Thread(target=watch, daemon=True, name="parent-watch").start()
    # the event loop first: on a busy machine an integration waits, not every session's messages
    os.nice(WORKER_NICENESS)
    from . import store
    from .presets import DEFAULT_PRESET, PRESETS

    store.point(**PRESETS[DEFAULT_PRESET].parameters())  # load and verify the master tables once per worker


def _executor() -> cf.ProcessPoolExecutor:
    with _LOCK:
        ex = _STATE["executor"]
        if ex is None or _STATE["pid"] != os.getpid():  # first use, or a forked server process
            # forkserver: workers start from a clean process that has imported only the physics, never
            # from the server (forking a process that runs threads and an event loop is unsafe)
            ctx = multiprocessing.get_context("forkserver")
            ctx.set_forkserver_preload(["numpy", "scipy.integrate", "physics", "explorer.store"])
            ex = cf.ProcessPoolExecutor(_STATE["workers"], mp_context=ctx, initializer=_watch_parent,
                                        initargs=(os.getpid(),))
            _STATE["executor"], _STATE["pid"] = ex, os.getpid()
        return ex


def _ready(_=None) -> int:
    return os.getpid()


def start(wait: bool = True, timeout: float = 120.0) -> None:
    """Start this process's workers now (``explorer serve`` does, before it serves), not on the first
    request: a worker's start (imports, master tables) takes seconds, beyond any request's deadline."""
    ex = _executor()
    futs = [ex.submit(_ready) for _ in range(_STATE["workers"])]
    if wait:
        cf.wait(futs, timeout=timeout)


def _key(fn, kwargs):
    return (fn.__module__, fn.__qualname__, tuple(sorted(kwargs.items())))


def submit(fn, /, **kwargs) -> cf.Future:
    """Run ``fn(**kwargs)`` (a module-level function, picklable arguments) in the pool.

    Returns a :class:`concurrent.futures.Future`; a result cached in this process comes back as a
    future that is already done. Results are cached only on success.
    """
    key = _key(fn, kwargs)
    with _LOCK:
        if key in _RESULTS:
            _RESULTS.move_to_end(key)
            done = cf.Future()
            done.set_result(_RESULTS[key])
            return done
    fut = _executor().submit(fn, **kwargs)

    def keep(f):
        if f.cancelled() or f.exception() is not None:
            return
        with _LOCK:
            _RESULTS[key] = f.result()
            _RESULTS.move_to_end(key)
            while len(_RESULTS) > RESULT_CACHE_ITEMS:
                _RESULTS.popitem(last=False)

    fut.add_done_callback(keep)
    return fut


def cached_entries() -> int:
    """Number of results held in this process's cache (bounded by :data:`RESULT_CACHE_ITEMS`)."""
    return len(_RESULTS)


def clear_caches() -> int:
    """Empty this process's result cache; returns the number of results dropped (as
    :func:`explorer.store.clear_caches`)."""
    with _LOCK:
        n = len(_RESULTS)
        _RESULTS.clear()
    return n


def shutdown() -> None:
    """Stop this process's workers (tests; a server's workers also exit with the server)."""
    with _LOCK:
        ex, _STATE["executor"] = _STATE["executor"], None
    if ex is not None:
        ex.shutdown(wait=False, cancel_futures=True)


class Latest:
    """The newest pool request of one kind in one session.

    Parameters
    ----------
    doc : bokeh.document.Document
        The session's document: results are applied to its models in a next-tick callback there
        (under the document lock, as every Bokeh change must be).
    apply : callable
        ``apply(result)``, called in the session when the newest request succeeds.
    fail : callable
        ``fail(exc)``, called in the session when it raises, and with :class:`StillComputing` at the
        deadline (the answer may still follow).
    busy : callable
        ``busy(flag)``: show or hide the session's "computing" indicator.
    what : str
        What is computed, for the deadline message.
    """

    def __init__(self, doc, apply, fail, busy, what: str):
        self.doc, self.apply, self.fail, self.busy, self.what = doc, apply, fail, busy, what
        self.generation = 0
        self._future: cf.Future | None = None
        self._timers: list = []
        self._busy_shown = False
        self._running = False  # has the session run one of our callbacks yet (its page is built)?
        self.closed = False

    def start(self, fn, /, **kwargs) -> None:
        """Send ``fn(**kwargs)`` to the pool; any earlier request of this kind is superseded."""
        from tornado.ioloop import IOLoop

        self._supersede()
        self.generation += 1
        gen = self.generation
        loop = IOLoop.current()
        fut = self._future = submit(fn, **kwargs)
        fut.add_done_callback(lambda f: loop.add_callback(self._finished, gen, f))
        if fut.done():
            return
        if self._running:
            self._arm(gen, fut)
        else:
            # the clock starts once the session runs callbacks: a request made while the session's
            # page is still being built (the first one) is not charged for the build
            self._in_session(self._arm, gen, fut)

    def _arm(self, gen, fut):
        from tornado.ioloop import IOLoop

        self._running = True
        if gen != self.generation or fut.done():
            return
        loop = IOLoop.current()
        self._timers = [loop.call_later(BUSY_AFTER_S, self._show_busy, gen),
                        loop.call_later(DEADLINE_S, self._expire, gen, fut)]

    def _supersede(self):
        from tornado.ioloop import IOLoop

        if self._future is not None:
            self._future.cancel()  # only possible while still queued; a running one's result is dropped
        loop = IOLoop.current()
        for t in self._timers:
            loop.remove_timeout(t)
        self._timers = []

    def cancel(self) -> None:
        """Drop the request on the way (its answer came another way): it will not be applied."""
        self._supersede()
        self.generation += 1
        self._hide_busy()

    def close(self) -> None:
        """The session is gone: drop everything still on the way."""
        self.closed = True
        self._supersede()
        self.generation += 1

    def _in_session(self, fn, *args):
        if self.closed:
            return

        async def run():
            await transport.wait_writable(self.doc)  # see explorer.transport: no 10 ms write retry
            fn(*args)

        try:
            self.doc.add_next_tick_callback(run)
        except Exception:  # noqa: BLE001 - the session was destroyed meanwhile: nothing to show
            self.closed = True

    def _show_busy(self, gen):
        if gen == self.generation and not self._busy_shown:
            self._busy_shown = True
            self._in_session(self.busy, True)

    def _hide_busy(self):
        if self._busy_shown:
            self._busy_shown = False
            self.busy(False)

    def _expire(self, gen, fut):
        if gen != self.generation or fut.done():
            return

        def say():
            if gen == self.generation and not fut.done():
                self.fail(StillComputing(f"{self.what} is taking longer than {DEADLINE_S:g} s (the server "
                                         "is busy): the last good state stays shown until it is done"))

        self._in_session(say)

    def _finished(self, gen, fut):
        if gen != self.generation or fut.cancelled():
            return  # superseded: a newer request is on its way
        from tornado.ioloop import IOLoop

        loop = IOLoop.current()
        for t in self._timers:
            loop.remove_timeout(t)
        self._timers = []
        exc = fut.exception()

        def show():
            if gen != self.generation:
                return
            self._hide_busy()
            if exc is not None:
                self.fail(exc)
            else:
                self.apply(fut.result())

        self._in_session(show)
