"""Which views are on screen: the browser tells the server, and a view scrolled away is left alone.

A served page is taller than a screen: on a laptop the animation sits below the fold, on a phone
the plots sit below the controls. A view out of the viewport need not be recomputed, sent or
redrawn on every change. The page watches each registered view's element with an
``IntersectionObserver`` and writes what it sees to one small ColumnDataSource (one message per
transition, none while nothing enters or leaves the screen); the server reads it
(:meth:`Viewport.shown`) and calls the view's owner back when a view enters or leaves the screen
(:meth:`Viewport.watch`): back in sight, it updates at once.

Until the page has reported (the first report comes as soon as a view is laid out), and outside a
server session (tests, notebooks), every view counts as shown.
"""

from __future__ import annotations

from bokeh.models import ColumnDataSource, CustomJS

__all__ = ["Viewport", "OBSERVE_JS"]

#: JS (CustomJS body): observe the elements of ``views`` (name -> list of Bokeh models) once each,
#: and keep ``src`` (columns ``view``, ``shown``) equal to what is inside the viewport: a view is shown
#: while any of its elements is. Runs each time a registered model is laid out or resized; one
#: observer per page.
OBSERVE_JS = """
const S = src._hkk_seen || (src._hkk_seen = {obs: null, els: new Map(), vis: new Map()});
if (S.obs === null && typeof IntersectionObserver === 'function') {
  S.obs = new IntersectionObserver((entries) => {
    for (const e of entries) { S.vis.set(e.target, e.isIntersecting); }
    const names = Array.from(src.data.view), shown = Array.from(src.data.shown);
    let changed = false;
    names.forEach((name, i) => {
      let seen = false, any = false;
      for (const [el, ns] of S.els) {
        if (ns.includes(name) && S.vis.has(el)) { seen = true; any = any || S.vis.get(el); }
      }
      const now = any ? 1 : 0;
      if (seen && shown[i] !== now) { shown[i] = now; changed = true; }
    });
    if (changed) { src.data = {view: names, shown: shown}; }  // synced: the server reads it
  });
}
if (S.obs !== null) {
  for (const [name, models] of Object.entries(views)) {
    for (const model of models) {
      const v = Bokeh.index.find_one(model);
      if (!v || !v.el) { continue; }
      if (!S.els.has(v.el)) { S.els.set(v.el, []); S.obs.observe(v.el); }
      if (!S.els.get(v.el).includes(name)) { S.els.get(v.el).push(name); }
    }
  }
}
"""


class Viewport:
    """The on-screen state of named views of one session's page.

    Parameters
    ----------
    views : dict
        View name -> the figures that make up the view (shown while any of them is on screen).
    """

    def __init__(self, views: dict):
        names = list(views)
        views = {n: list(figs) for n, figs in views.items()}
        self.source = ColumnDataSource(data={"view": names, "shown": [1] * len(names)}, name="viewport")
        self._last = dict.fromkeys(names, True)
        self._watchers: dict[str, list] = {n: [] for n in names}
        cb = CustomJS(args={"src": self.source, "views": views}, code=OBSERVE_JS)
        for figs in views.values():
            for fig in figs:
                # a figure reports its size once laid out (and on every resize): its element exists then
                fig.js_on_change("inner_width", cb)
        self.source.on_change("data", self._on_report)

    def shown(self, name: str) -> bool:
        """Is the view ``name`` inside the browser's viewport (True until the page says otherwise)?"""
        return self._last[name]

    def watch(self, name: str, callback) -> None:
        """Call ``callback(shown)`` whenever the view ``name`` enters (True) or leaves (False) the viewport."""
        self._watchers[name].append(callback)

    def report(self, **shown: bool) -> None:
        """Set what is on screen as the page reports it (the tests and benchmarks stand in for a page)."""
        names = list(self.source.data["view"])
        self.source.data = {"view": names, "shown": [int(shown.get(n, self._last[n])) for n in names]}

    def _on_report(self, _attr, _old, new) -> None:
        now = {n: bool(s) for n, s in zip(new.get("view", ()), new.get("shown", ())) if n in self._last}
        moved = [n for n, s in now.items() if s != self._last[n]]
        self._last.update(now)
        for n in moved:
            for callback in self._watchers[n]:
                callback(now[n])
