"""The address bar and the dashboard state, both ways: a link opens its view, the view writes its link.

A link is read one parameter at a time (:func:`explorer.state.read_link`): the valid parameters
apply, each refused one is reported, and the address bar then holds the state shown. Panel's
``Location.sync`` is not used for reading: it applies a query as a whole, so one bad value
dropped the good ones with it.
"""

from __future__ import annotations

from .state import URL_PARAMETERS, DashboardState, LinkReading, read_link

__all__ = ["bind_location", "URL_DELAY_MS"]

#: Delay [ms] from a change to the address bar's update in a served page. The browser answers a new
#: address with a message of its own, which the server must read (about 10 ms with this page's
#: models): later, it no longer holds up the curves and the trace of a slider release.
URL_DELAY_MS = 300


def _session_doc():
    """The current document if it belongs to a server session, else None."""
    import panel as pn

    doc = pn.state.curdoc
    return doc if doc is not None and doc.session_context is not None else None


def bind_location(state: DashboardState, location, on_reading) -> LinkReading:
    """Apply ``location.search`` to ``state`` now, then keep the address bar equal to the state.

    ``on_reading(reading)`` receives the :class:`~explorer.state.LinkReading` of the link the page
    opened with (and of any other query the browser reports later). The browser echoes the address
    it opened with once the page connects: the query read first and the one written last are not
    read again, so the echo cannot undo a change the user made meanwhile. In a served page the
    address follows a change :data:`URL_DELAY_MS` later (changes meanwhile: one update). Returns the
    first reading.
    """
    seen = ["", ""]  # [first query read, last query written]
    pending = [False]

    def apply(search: str) -> LinkReading:
        reading = read_link(search)
        changed = {k: v for k, v in reading.values.items() if getattr(state, k) != v}
        if changed:
            state.param.update(**changed)
        on_reading(reading)
        return reading

    def write_now():
        pending[0] = False
        q = state.query()
        seen[1] = q
        if location.search != q:
            location.search = q

    def write(*_events):
        doc = _session_doc()
        if doc is None:
            write_now()
        elif not pending[0]:
            pending[0] = True
            doc.add_timeout_callback(write_now, URL_DELAY_MS)

    def read(event):
        if event.new not in seen:
            apply(event.new)
        write()  # the address bar shows the state (also after the echo)

    seen[0] = location.search or ""
    first = apply(seen[0])
    location.param.watch(read, "search")
    state.param.watch(write, list(URL_PARAMETERS.values()))
    write_now()
    return first
