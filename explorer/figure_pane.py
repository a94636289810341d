"""A Bokeh figure (or layout of figures) in the page, without Panel's walk of its models per page.

Each time a page is built, Panel's Bokeh pane walks every model under its figure
(``select({'type': CustomJS})``) to replace the figure's id with the page root's in each CustomJS
callback's code. The dashboard's callbacks name no model by id (they reach models through their
``args``), so there is nothing to replace, and the walk is the largest single cost of building a
page's four figures (measured: 0.07 s CPU of ~0.75 s per session page). :class:`FigurePane` is
Panel's pane without that walk; :func:`check` verifies that Panel's own pane still does what this
one repeats, and raises, naming what moved, if it no longer does.
"""

from __future__ import annotations

import inspect

import panel as pn
from bokeh.models import Spacer
from panel.io import remove_root

__all__ = ["FigurePane", "check"]

#: What Panel's ``Bokeh._get_model`` does: :meth:`FigurePane._get_model` repeats all of it but the rewrite.
_PANEL_STEPS = ("if root is None:", "BkSpacer()", "self._wrap_bokeh_callbacks(root, model, doc, comm)",
                "js.code = js.code.replace(model.ref['id'], ref)", "remove_root(model, doc)",
                "self._models[ref] = (model, parent)", "self._design.apply_bokeh_theme_to_model(model, self.theme)")


def check() -> None:
    """Raise ``RuntimeError`` if Panel's Bokeh pane no longer builds its model as :class:`FigurePane` assumes."""
    source = inspect.getsource(pn.pane.Bokeh._get_model)
    moved = [step for step in _PANEL_STEPS if step not in source]
    if moved:
        raise RuntimeError(f"panel.pane.Bokeh._get_model has changed in this Panel version: {', '.join(moved)}")


class FigurePane(pn.pane.Bokeh):
    """``pn.pane.Bokeh`` for figures whose CustomJS code names no model by id."""

    #: Never chosen by Panel for an object it wraps itself: only where the page asks for it.
    priority = 0

    def _get_model(self, doc, root=None, parent=None, comm=None):
        if root is None:
            return self.get_root(doc, comm)
        model = Spacer() if self.object is None else self.object
        if comm and self.autodispatch:
            self._wrap_bokeh_callbacks(root, model, doc, comm)
        if model._document and doc is not model._document:
            remove_root(model, doc)
        self._models[root.ref["id"]] = (model, parent)
        self._design.apply_bokeh_theme_to_model(model, self.theme)
        return model


check()  # at import: a Panel whose pane works otherwise fails here, not in a page
