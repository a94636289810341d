"""Memory a closed session leaves behind: collected, and the freed heap handed back to the system.

A destroyed session's models form reference cycles (Bokeh models, Panel watchers): only the cyclic
collector frees them. Even then CPython's allocator and glibc's ``malloc`` keep the freed pages, so
the server's resident memory would stay at its peak; ``malloc_trim(0)`` returns them. Several
sessions closing together cost one release, a second after the last of them.

Trimming returns what glibc holds, not what CPython's own small-object allocator holds: that one
takes memory in 1 MiB arenas and gives an arena back only when every object in it is gone, and the
few objects a session leaves for good (cache entries, interned names) keep most arenas of a closed
session's garbage. Measured on a served dashboard: 10 sessions closed, 48 of those arenas stayed
(+50 MB). So ``explorer serve`` runs its server process with ``PYTHONMALLOC=malloc``
(:func:`serve_with_system_malloc`): every object comes from glibc, whose free pages the trim hands
back wherever they lie (the same 10 sessions: +6 % of the idle memory).

The result caches the sessions of a process share (:data:`RESULT_CACHES`) serve their hits while
any session is open; once the last one is gone they serve nobody, and their entries, made among the
sessions' now freed memory, would keep the pages around them. So the release that follows the last
session's destroy hook empties them too (:func:`release`), and the process's memory returns to
what it held before its first session: a class keeps its cache hits for as long as it stays.
Measured (10 sessions releasing sliders for 30 s, then closed): +15 % of the idle memory left with
the caches kept, +2 % with them emptied. What is left then is not objects (``tracemalloc``, idle
against released: < 0.1 MB more) but heap the allocator keeps (109 -> 112 MB of ``[heap]``). Tried
and not kept: a fixed ``malloc`` mmap threshold (``MALLOC_MMAP_THRESHOLD_``) and two arenas at most
(``MALLOC_ARENA_MAX``): the same +2 % (+15 % with the caches kept). The arrays here, a few kB, lie
far below any mmap threshold, and the heap outside the main arena stays at 3-5 MB.
"""

from __future__ import annotations

import ctypes
import gc
import importlib
import os
import platform
import sys

__all__ = ["RELEASE_DELAY_S", "RESULT_CACHES", "release", "release_soon", "settle", "serve_with_system_malloc",
           "session_opened", "session_closed", "open_sessions", "cached_result_entries",
           "clear_result_caches"]

#: Quiet time [s] after the last session's destroy hook before the release: sessions closing
#: together share one release, after the last of them (a release in the middle of them returns
#: little: the pages of the freed sessions are interleaved with those of the sessions still alive).
RELEASE_DELAY_S = 1.0
#: Sessions that keep closing postpone the release by at most this long [s].
RELEASE_MAX_WAIT_S = 10.0
#: A second release this long after the first [s]: part of a closed session (its connection's
#: buffers, Panel's deferred clean-ups) is freed only after its destroy hooks, and a release that
#: comes too early returns nothing of it (measured: 30 sessions closed, RSS unchanged a second
#: after the last hook, back near idle after a release some seconds later).
RELEASE_AGAIN_S = 8.0

#: Modules holding result caches shared by a process's sessions, each with ``clear_caches() -> int``
#: (entries dropped) and ``cached_entries() -> int``: emptied by the release after the last session
#: of the process is gone.
RESULT_CACHES = ("explorer.store", "explorer.law_store", "explorer.pool")

_PENDING = {"handle": None, "since": 0.0, "again": None}
_SESSIONS = {"open": 0}


def session_opened() -> None:
    """A served session's page is built (its destroy hook will call :func:`session_closed`)."""
    _SESSIONS["open"] += 1


def session_closed() -> None:
    """A served session is destroyed: its memory is released soon (:func:`release_soon`)."""
    _SESSIONS["open"] -= 1
    release_soon()


def open_sessions() -> int:
    """Served sessions of this process whose destroy hook has not run yet."""
    return _SESSIONS["open"]


def cached_result_entries() -> int:
    """Entries held in the caches of :data:`RESULT_CACHES`."""
    return sum(importlib.import_module(name).cached_entries() for name in RESULT_CACHES)


def clear_result_caches() -> int:
    """Empty every cache of :data:`RESULT_CACHES`; returns the number of entries dropped."""
    return sum(importlib.import_module(name).clear_caches() for name in RESULT_CACHES)


def _trims() -> bool:
    """Whether this process's C library has ``malloc_trim`` (glibc on Linux)."""
    return sys.platform.startswith("linux") and platform.libc_ver()[0] == "glibc"


def release() -> None:
    """Collect unreachable cycles now and return the freed heap to the system (glibc); with no
    session open in this process, empty the shared result caches first (:data:`RESULT_CACHES`)."""
    _PENDING["handle"] = None
    _PENDING["again"] = None
    if _SESSIONS["open"] == 0:
        clear_result_caches()
    gc.collect()
    if _trims():
        ctypes.CDLL(None).malloc_trim(0)


def settle() -> None:
    """Once a serving process holds everything it keeps (modules, tables, caches, and no page):
    collect, move what is alive to the collector's permanent generation, and trim.

    ``gc.freeze()``: the cyclic collector no longer scans these objects (about 200 000 for a warmed
    dashboard process, against ~40 000 per open session), so each full collection while sessions
    open and close costs only the sessions' own objects. Frozen objects are still freed by
    reference counting; only a cycle among them would stay.
    """
    gc.collect()
    gc.freeze()
    if _trims():
        ctypes.CDLL(None).malloc_trim(0)


def release_soon() -> None:
    """Schedule :func:`release` on the running event loop, :data:`RELEASE_DELAY_S` after the last
    call of a burst (one pending release at a time, postponed by at most :data:`RELEASE_MAX_WAIT_S`),
    and once more :data:`RELEASE_AGAIN_S` after it."""
    from tornado.ioloop import IOLoop

    loop = IOLoop.current()
    now = loop.time()
    if _PENDING["handle"] is None:
        _PENDING["since"] = now
    elif now - _PENDING["since"] < RELEASE_MAX_WAIT_S:
        loop.remove_timeout(_PENDING["handle"])
    else:
        return
    if _PENDING["again"] is not None:
        loop.remove_timeout(_PENDING["again"])

    def first():
        release()
        _PENDING["again"] = loop.call_later(RELEASE_AGAIN_S, release)

    _PENDING["handle"] = loop.call_later(RELEASE_DELAY_S, first)


def serve_with_system_malloc(command: str) -> None:
    """Restart this process with ``PYTHONMALLOC=malloc`` unless it already runs so (glibc only).

    Called by a server command before it serves: ``command`` is its subcommand name, and the restart
    happens only when this process was started as that command (``sys.argv[1] == command``), with
    the same interpreter arguments (``sys.orig_argv``); never in a process that merely calls it.
    Processes started later (the worker pool) inherit CPython's allocator again: they hold no
    sessions, and their integrations make many small floats, where it is the faster one.
    """
    if not _trims() or sys.argv[1:2] != [command]:
        return
    if os.environ.get("PYTHONMALLOC") == "malloc":
        del os.environ["PYTHONMALLOC"]
        return
    sys.stdout.flush()
    sys.stderr.flush()
    os.execve(sys.executable, [sys.executable, *sys.orig_argv[1:]], {**os.environ, "PYTHONMALLOC": "malloc"})
