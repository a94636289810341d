"""Low-latency transport between the browser and the server: two fixed delays removed.

Measured on this machine by ``python3 tests/benchmarks/bench_latency.py --floor`` (the smallest app
with the dashboard's update path, ``tests/benchmarks/floor_app.py``; slider release -> new data in
the page, p50; ``tests/benchmarks/results/latency-floor.md``):

* **Nagle's algorithm.** Bokeh writes each protocol message as several websocket frames (header,
  metadata, content, buffers). Without ``TCP_NODELAY`` the kernel holds the second small write until
  the first is acknowledged, and the browser delays that ACK by ~40 ms. A plain Bokeh app: 47 ms ->
  6 ms with ``TCP_NODELAY``.
* **Panel's change debounce.** Panel waits ``Syncable._debounce`` = 50 ms before it processes a
  property change from the browser (to coalesce bursts). The dashboard's sliders send their value to
  Python only on release (``value_throttled``), so there is no burst to coalesce; changes arriving in
  one message are still processed together. A Panel app: 58 ms -> 18 ms with both fixes.

A third cost is CPU, not delay: Bokeh's ``PATCH-DOC`` message (every change the server sends)
starts its serializer from a table of every model the browser already has (model -> reference),
built anew for each message: work in proportion to the page's ~600 models whatever the message
carries, and ~600 short-lived objects for the collector each time. :func:`configure` has the
serializer look a model up in the document when the message meets it instead (the same references,
the same message). Measured: 20 Bokeh client sessions, 800 E-slider releases against one server
process: server CPU 56 -> 47 s, release p50 1.19 -> 0.66 s (side by side, load average 4).

One more cost is each new session's: Bokeh checks the integrity of every document it serves (each of
the page's ~700 models and their references) before the first answer, ~0.2 s of the ~1 s a page
takes to build. The dashboard's pages are the same models for every pupil, so :func:`configure`
turns the per-session check off; ``tests/explorer/test_transport.py`` runs it on the pages the
dashboard builds. Measured by ``tests/benchmarks/bench_page_build.py --against`` the previous
revision: the page's request, median of 12 per server, 0.84 and 0.87 s -> 0.64 and 0.69 s.

:func:`configure` applies these, process-wide, so only the commands that serve the dashboard call
it: ``explorer serve`` and ``panel serve explorer/app.py`` (the app module, when a Bokeh server runs
it). Importing the package or calling ``create_app()`` (in a notebook, say) changes nothing. It is
idempotent and relies on private Panel/Bokeh/Tornado attributes: :func:`check` verifies that each is
still where it was and raises, naming the one that moved, instead of silently doing nothing.

A last delay is Panel's: a callback that runs while the server is still writing its reply to the
browser's last message finds the socket's write lock taken and retries 10 ms later. Callbacks that
edit many models at once (the dashboard's recompute) first ``await`` :func:`wait_writable`.
"""

from __future__ import annotations

import inspect

__all__ = ["check", "configure", "configured", "wait_writable"]

_STATE = {"done": False}


def check() -> None:
    """Raise ``RuntimeError`` if a private attribute this module relies on has moved.

    Checked: ``panel.reactive.Syncable._debounce`` (an int), ``bokeh.server.views.ws.WSHandler.open``
    and its ``write_lock``, Tornado's ``set_nodelay``, the session/connection attributes read by
    :func:`wait_writable` (``ServerSession._subscribed_connections``, ``ServerConnection._socket``),
    and what the ``PATCH-DOC`` serializer replaces (``patch_doc.create`` building its serializer from
    ``synced_references``; ``DocumentModelManager._models`` and ``_new_models``; the serializer's
    ``has_ref`` and ``get_ref``).
    """
    from bokeh.core.serialization import Serializer
    from bokeh.document.models import DocumentModelManager
    from bokeh.protocol.messages import patch_doc
    from bokeh.server.connection import ServerConnection
    from bokeh.server.session import ServerSession
    from bokeh.server.views.ws import WSHandler
    from panel.reactive import Syncable

    moved = []
    create = getattr(patch_doc.create, "__wrapped__", patch_doc.create)
    if "Serializer(references=doc.models.synced_references)" not in inspect.getsource(create):
        moved.append("bokeh.protocol.messages.patch_doc.create: Serializer(references=synced_references)")
    if not all(a in inspect.getsource(DocumentModelManager.__init__) for a in ("self._models", "self._new_models")):
        moved.append("bokeh.document.models.DocumentModelManager: _models / _new_models")
    if not all(callable(getattr(Serializer, a, None)) for a in ("has_ref", "get_ref", "add_ref")):
        moved.append("bokeh.core.serialization.Serializer: has_ref / get_ref / add_ref")
    if not isinstance(getattr(Syncable, "_debounce", None), int):
        moved.append("panel.reactive.Syncable._debounce")
    if not callable(getattr(WSHandler, "open", None)) or not callable(getattr(WSHandler, "set_nodelay", None)):
        moved.append("bokeh.server.views.ws.WSHandler.open / set_nodelay")
    for cls, init_attr in ((WSHandler, "self.write_lock"), (ServerSession, "self._subscribed_connections"),
                           (ServerConnection, "self._socket")):
        if init_attr not in inspect.getsource(cls.__init__):
            moved.append(f"{cls.__module__}.{cls.__name__}: {init_attr.removeprefix('self.')}")
    if moved:
        raise RuntimeError("the websocket tuning relies on private attributes that have moved in this "
                           f"Panel/Bokeh/Tornado version: {', '.join(moved)}")


def configure() -> None:
    """Enable ``TCP_NODELAY`` on every Bokeh websocket, process browser changes without delay and skip
    the integrity check of each new session's document.

    Process-wide: call it only in a process that serves the dashboard.
    """
    if _STATE["done"]:
        return
    check()
    from bokeh.server.views.ws import WSHandler
    from bokeh.settings import settings
    from panel.reactive import Syncable

    original_open = WSHandler.open

    def open(self, *args, **kwargs):  # noqa: A001 - the Tornado handler's method name
        # set before Bokeh's first write on this connection (the ACK of the pull-doc reply)
        self.set_nodelay(True)
        return original_open(self, *args, **kwargs)

    open.__wrapped__ = original_open
    open._hkk_nodelay = True
    WSHandler.open = open
    Syncable._debounce = 0
    settings.perform_document_validation.set_value(False)
    _install_patch_serializer()
    _STATE["done"] = True


def _install_patch_serializer() -> None:
    """``PATCH-DOC`` messages built by Bokeh's own code, with :class:`_SyncedRefs` as serializer."""
    import sys

    from bokeh.core.serialization import Serializer
    from bokeh.model import Model
    from bokeh.protocol.messages import patch_doc

    PatchJson = sys.modules[patch_doc.__module__].PatchJson

    class _SyncedRefs(Serializer):
        """A serializer whose known references are the document's synced models, looked up (by id,
        then identity, then not new) when the message meets one, not tabulated for every message."""

        def __init__(self, models):
            super().__init__()
            self._doc_models = models

        def _synced(self, obj) -> bool:
            return (isinstance(obj, Model) and self._doc_models._models.get(obj.id) is obj
                    and obj not in self._doc_models._new_models)

        def has_ref(self, obj) -> bool:
            return super().has_ref(obj) or self._synced(obj)

        def get_ref(self, obj):
            ref = super().get_ref(obj)
            return obj.ref if ref is None and self._synced(obj) else ref

    original = patch_doc.create

    def create(cls, events, **metadata):
        # Bokeh's patch_doc.create, but for the serializer
        header = cls.create_header()
        if not events:
            raise ValueError("PATCH-DOC message requires at least one event")
        docs = {event.document for event in events}
        if len(docs) != 1:
            raise ValueError("PATCH-DOC message configured with events for more than one document")
        [doc] = docs
        serializer = _SyncedRefs(doc.models)
        patch_json = PatchJson(events=serializer.encode(events))
        doc.models.flush_synced(lambda model: not serializer.has_ref(model))
        msg = cls(header, metadata, patch_json)
        msg.add_buffers(*serializer.buffers)
        return msg

    create.__wrapped__ = original
    patch_doc.create = classmethod(create)


def configured() -> bool:
    """Has :func:`configure` run in this process?"""
    return _STATE["done"]


async def wait_writable(doc) -> None:
    """Return once no message is being written to the websockets of ``doc``'s session.

    Outside a server session it returns at once. Uses the session's connections and each socket's
    ``write_lock`` (the lock Bokeh's handler takes per message, and the one Panel checks).
    """
    session = getattr(getattr(doc, "session_context", None), "session", None)
    for conn in list(getattr(session, "_subscribed_connections", ()) or ()):
        lock = getattr(getattr(conn, "_socket", None), "write_lock", None)
        if lock is not None:
            async with lock:
                pass
