"""``explorer serve`` for the session-memory test: the same server, plus a count of what is alive.

Run as ``python3 tests/soak/session_memory_server.py serve --port PORT``. Two changes to the real
command, both for the test only: Bokeh checks for closed sessions every 0.5 s instead of every 17 s
(and destroys them 0.5 s after their connection went, instead of 15 s), and ``/alive`` answers with
JSON: the number of sessions the server holds, the entries of its shared result caches and, with
``?count=1``, the dashboards and Bokeh documents still alive after a garbage collection. Nothing of
this ships with the package.
"""

from __future__ import annotations

import gc
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import panel as pn  # noqa: E402
from bokeh.document import Document  # noqa: E402
from tornado.web import RequestHandler  # noqa: E402

from explorer import cli, memory  # noqa: E402
from explorer.views import Dashboard  # noqa: E402

#: Bokeh's closed-session check period and the time a session outlives its connection [ms].
CLEANUP_MS = 500


class Alive(RequestHandler):
    """``GET /alive[?count=1]``: ``{"sessions": n, "cached": n[, "dashboards": n, "documents": n]}``."""

    def get(self):
        contexts = [c for c in self.application._applications.values()]
        out = {"sessions": sum(len(list(c.sessions)) for c in contexts), "cached": memory.cached_result_entries(),
               **CALLS}
        if self.get_argument("count", ""):
            gc.collect()
            objs = gc.get_objects()
            out["dashboards"] = sum(isinstance(o, Dashboard) for o in objs)
            out["documents"] = sum(isinstance(o, Document) for o in objs)
        self.set_header("Content-Type", "application/json")
        self.write(json.dumps(out))


def _serve(*args, **kwargs):
    kwargs["extra_patterns"] = [*kwargs.get("extra_patterns", []), (r"/alive", Alive)]
    kwargs.update(check_unused_sessions_milliseconds=CLEANUP_MS, unused_session_lifetime_milliseconds=CLEANUP_MS)
    return _real_serve(*args, **kwargs)


_real_serve, pn.serve = pn.serve, _serve

#: How often the server asked for a release after a session closed, and released.
CALLS = {"release_soon": 0, "release": 0}


def _counted(name, fn):
    def counted(*args, **kwargs):
        CALLS[name] += 1
        return fn(*args, **kwargs)
    return counted


memory.release_soon = _counted("release_soon", memory.release_soon)
memory.release = _counted("release", memory.release)

if __name__ == "__main__":
    sys.exit(cli.main(sys.argv[1:]))
