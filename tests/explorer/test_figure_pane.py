"""The page's figures are placed without Panel's per-page walk of their models, and nothing else changes."""

import pytest
from bokeh.document import Document
from bokeh.model import Model
from bokeh.models import CustomJS
from panel.io.state import set_curdoc

from explorer import figure_pane
from explorer.app import create_app
from explorer.figure_pane import FigurePane


def test_building_a_page_walks_no_figure_for_its_callbacks(monkeypatch):
    walks = []
    select = Model.select

    def counted(self, selector):
        if isinstance(selector, dict) and selector.get("type") is CustomJS:
            walks.append(type(self).__name__)
        return select(self, selector)

    monkeypatch.setattr(Model, "select", counted)
    doc = Document()
    with set_curdoc(doc):
        root = create_app()
        doc.add_root(root.get_root(doc))
    dash = root.dashboard
    assert walks == []
    panes = root.select(FigurePane)
    assert {id(p.object) for p in panes} >= {id(dash.eps_fig), id(dash.tau_fig), id(dash.trace_fig),
                                             id(dash.animation.layout)}
    for fig in (dash.eps_fig, dash.tau_fig, dash.trace_fig):  # the figures themselves are the page's models
        assert doc.get_model_by_id(fig.id) is fig
    # the drag callbacks still reach their models through their args, inside this document
    js = [m for m in doc.models if isinstance(m, CustomJS)]
    assert js and all(a.document is doc for cb in js for a in cb.args.values() if isinstance(a, Model))


def test_panel_never_picks_the_pane_for_an_object_it_wraps():
    import panel as pn

    assert type(pn.panel(create_app().dashboard.eps_fig)) is pn.pane.Bokeh


def test_a_changed_panel_pane_fails_loudly(monkeypatch):
    figure_pane.check()  # this Panel: as assumed
    monkeypatch.setattr(figure_pane.inspect, "getsource", lambda _obj: "if root is None:")
    with pytest.raises(RuntimeError, match="js.code.replace"):
        figure_pane.check()
