"""The models behind a cheap repaint: what the server sends after a release, what a legend refers to.

Every assignment of a ColumnDataSource's data reaches the browser and rebuilds its glyphs there;
every change of a source a legend's renderer draws from rebuilds the legend's entries. These tests
count the changes the models make (no browser, no clock).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from bokeh.document import Document
from bokeh.models import ColumnDataSource, Div, GlyphRenderer
from bokeh.util.warnings import BokehUserWarning

import physics
from explorer import animation
from explorer.sources import replace_data


def _events(*models):
    """Attach ``models`` to a document; returns the list its change events land in (model, attr)."""
    doc, seen = Document(), []
    for m in models:
        doc.add_root(m)
    doc.callbacks.on_change(lambda e: seen.append((getattr(e, "model", None), getattr(e, "attr", None))))
    return seen


def _trace(target="plane", v=0.1, d=1e-3, D=12000.0):
    return physics.trace(v, target=target, E=6e9, nu=0.3, rho=1560.0, d=d, D=D)


def test_replace_data_sends_a_change_only():
    src = ColumnDataSource(data={"x": [1.0, np.nan], "t": ["a", "b"]})
    seen = _events(src)
    assert not replace_data(src, {"x": [1.0, np.nan], "t": ["a", "b"]})  # NaN equals NaN here
    assert not replace_data(src, {"x": np.array([1.0, np.nan]), "t": ["a", "b"]})
    assert seen == []
    for new in ({"x": [1.0, 2.0], "t": ["a", "b"]}, {"x": [1.0, 2.0], "t": ["a", "c"]}, {"x": [1.0], "t": ["a"]},
                {"x": [1.0], "t": ["a"], "y": [0.0]}, {"x": [1], "t": ["a"], "y": [0.0]}):
        assert replace_data(src, new)
        assert list(src.data["x"]) == list(new["x"])
    assert len(seen) == 5


def test_an_update_with_the_same_bodies_resends_none_of_them():
    an = animation.Animation(_trace("plane"), "plane", d=1e-3)
    models = {n: getattr(an, n) for n in ("sph", "box", "tsph", "support", "com", "frames")}
    seen = _events(an.layout)
    an.update(_trace("plane"), "plane", d=1e-3)
    changed = {m.name for m, attr in seen if attr == "data"}
    assert models["frames"].name in changed  # the frames are replaced (the count sees them)
    for n in ("sph", "box", "tsph", "support", "com"):
        assert models[n].name not in changed, n
    seen.clear()
    an.update(_trace("fixed-sphere"), "fixed-sphere", d=1e-3)  # another target: the bodies change
    changed = {m.name for m, attr in seen if attr == "data"}
    assert {"anim_sphere", "anim_target_sphere", "anim_target_box", "anim_support"} <= changed


@pytest.mark.parametrize("with_energy", [False, True])
def test_the_frames_columns_have_one_length(with_energy):
    tr = _trace("plane")
    energy = None
    if with_energy:
        from explorer import store

        _, energy = store.trace_with_energy(E=6e9, nu=0.3, rho=1560.0, D=12000.0, d=1e-3, target="plane",
                                            criterion="force", v=0.1)
    an = animation.Animation(tr, "plane", d=1e-3, energy=energy)
    lengths = {k: len(v) for k, v in an.frames.data.items()}
    assert len(set(lengths.values())) == 1, lengths
    assert an.meta.data["energy"] == [int(with_energy)]
    assert np.isnan(an.frames.data["kin"]).all() != with_energy
    from bokeh.embed import file_html
    from bokeh.resources import INLINE

    with warnings.catch_warnings():
        warnings.simplefilter("error", BokehUserWarning)  # e.g. columns of different lengths
        file_html(an.layout, INLINE, "animation")


def test_the_dashboard_legends_draw_from_stand_ins_that_never_change():
    from explorer.views import Dashboard

    dash = Dashboard()
    for fig in (dash.eps_fig, dash.tau_fig, dash.trace_fig):
        drawn = {r.name: r for r in fig.renderers if isinstance(r, GlyphRenderer) and not r.name.endswith("_key")}
        sources = {id(r.data_source) for r in drawn.values()}
        items = [r for lg in fig.legend for it in lg.items for r in it.renderers]
        assert items
        for r in items:
            assert r.name.endswith("_key") and r.glyph is drawn[r.name[:-4]].glyph  # the same look
            assert id(r.data_source) not in sources
            assert all(np.isnan(c).all() and len(c) == 1 for c in r.data_source.data.values())
        for lg in fig.legend:  # one source and one view for a legend's stand-ins: fewer models to build
            keyed = [r for it in lg.items for r in it.renderers]
            assert len({id(r.data_source) for r in keyed}) == 1 and len({id(r.view) for r in keyed}) == 1
    # a release changes the curves and the trace, none of the legends' sources
    keys = [r.data_source for fig in (dash.eps_fig, dash.tau_fig, dash.trace_fig)
            for lg in fig.legend for it in lg.items for r in it.renderers]
    seen = _events(dash.eps_fig, dash.tau_fig, dash.trace_fig)
    dash.state.E = dash.state.E * 2
    dash.update_trace()
    touched = {id(m) for m, _ in seen}
    assert id(dash.src) in touched and id(dash.trace_src) in touched
    assert not touched & {id(k) for k in keys}


def test_the_energy_bars_off_screen_keep_their_title_until_they_are_back():
    from explorer.views import Dashboard

    dash = Dashboard()
    an = dash.animation
    dash.update_trace()
    title0 = an.energy_fig.title.text
    dash.viewport.report(energy=False)
    seen = _events(an.layout)
    dash.state.E = dash.state.E * 4
    dash.update_trace()
    assert an.energy_fig.title.text == title0  # off screen: no repaint of the bars' plot
    assert not any(m is an.eps2_span or m is an.energy_fig.title for m, _ in seen)
    dash.viewport.report(energy=True)
    eps = float(an.data.eps)
    assert an.energy_fig.title.text != title0 and f"{eps ** 2:.3f}" in an.energy_fig.title.text
    assert an.eps2_span.location == pytest.approx(eps**2)


def test_a_new_magnification_changes_the_canvas_texts_only():
    """The overlap's drawing factor changes with the collision: the title (drawn on the canvas) says it;
    no HTML text of the animation changes with it (a Div whose text changes is rendered
    again and lays out the page again)."""
    an = animation.Animation(_trace("plane", v=0.1), "plane", d=1e-3)
    m0 = an.data.magnification
    seen = _events(an.layout)
    an.update(_trace("plane", v=3.0), "plane", d=1e-3)  # a larger overlap: a smaller factor
    assert an.data.magnification != m0
    assert f"\u00d7 {an.data.magnification:g}" in an.fig.title.text
    assert an.fig.xaxis[0].axis_label == "position [mm], sizes to scale"
    divs = {m for m in an.layout.select({"type": Div})}
    assert divs, "the animation has its caption"
    assert not [(m.name, attr) for m, attr in seen if m in divs], seen
