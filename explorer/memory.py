"""Memory a closed session leaves behind: collected, and the freed heap handed back to the system.

A destroyed session's models form reference cycles (Bokeh models, Panel watchers): only the cyclic
collector frees them. Even then CPython's allocator and glibc's ``malloc`` keep the freed pages, so
the server's resident memory would stay at its peak; ``malloc_trim(0)`` returns them. Several
sessions closing together cost one release, a little after the last of them (the session is removed
from the server only after its destroy hooks have run).
"""

from __future__ import annotations

import ctypes
import gc
import platform
import sys

__all__ = ["RELEASE_DELAY_S", "release", "release_soon"]

#: Delay [s] from a session's destroy hook to the release: sessions closing together share one.
RELEASE_DELAY_S = 1.0

_PENDING = {"handle": None}


def _trims() -> bool:
    """Whether this process's C library has ``malloc_trim`` (glibc on Linux)."""
    return sys.platform.startswith("linux") and platform.libc_ver()[0] == "glibc"


def release() -> None:
    """Collect unreachable cycles now and return the freed heap to the system (glibc)."""
    _PENDING["handle"] = None
    gc.collect()
    if _trims():
        ctypes.CDLL(None).malloc_trim(0)


def release_soon() -> None:
    """Schedule :func:`release` on the running event loop (one pending release at a time)."""
    from tornado.ioloop import IOLoop

    if _PENDING["handle"] is None:
        _PENDING["handle"] = IOLoop.current().call_later(RELEASE_DELAY_S, release)
