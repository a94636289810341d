"""A view the page reports off screen computes and sends nothing; back on screen it updates at once."""

import numpy as np
from bokeh.document import Document

from explorer import store
from explorer.app import create_app


def _served_like():
    root = create_app()
    doc = Document()
    doc.add_root(root.get_root(doc))
    events = []
    doc.on_change(events.append)
    return root.dashboard, events


def _changed_models(events):
    return {getattr(e, "model", None).name for e in events if getattr(e, "model", None) is not None}


def test_offscreen_animation_is_sent_nothing_then_catches_up():
    dash, events = _served_like()
    frames0 = np.array(dash.animation.frames.data["x1"], float)
    dash.viewport.report(animation=False)
    assert dash.trace_base.data["anim_on"] == [0]  # the browser's drag code leaves the frames alone
    events.clear()
    dash.state.D = dash.state.D * 5.0
    changed = _changed_models(events)
    assert "curves" in changed and "trace" in changed  # what is on screen follows
    assert not changed & {"anim_frames", "anim_meta", "anim_clock", "anim_sphere"}  # the animation: nothing
    assert np.array_equal(np.array(dash.animation.frames.data["x1"], float), frames0)
    dash.viewport.report(animation=True)  # scrolled back in: the current collision at once
    st = dash.state
    tr = store.trace(**st.physical(), criterion=st.criterion, v=st.v)
    assert dash.animation.meta.data["t_end"] == [tr.t_end]
    assert not np.array_equal(np.array(dash.animation.frames.data["x1"], float), frames0)
    assert dash.trace_base.data["anim_on"] == [1]


def test_offscreen_trace_leaves_the_shown_animation_current():
    dash, events = _served_like()
    trace0 = np.array(dash.trace_src.data["delta"], float)
    dash.viewport.report(trace=False)
    assert dash.trace_base.data["trace_on"] == [0] and dash.trace_base.data["anim_on"] == [1]
    events.clear()
    dash.state.E = dash.state.E * 2.0
    changed = _changed_models(events)
    assert "trace" not in changed and "trace_end" not in changed  # Fig. 1 off screen: sent nothing
    assert "anim_frames" in changed  # the animation on screen shows the new collision
    st = dash.state
    tr = store.trace(**st.physical(), criterion=st.criterion, v=st.v)
    assert dash.animation.meta.data["t_end"] == [tr.t_end]
    assert np.array_equal(np.array(dash.trace_src.data["delta"], float), trace0)
    dash.viewport.report(trace=True)
    np.testing.assert_array_equal(np.array(dash.trace_src.data["delta"], float), tr.delta)
    assert dash.trace_base.data["trace_on"] == [1]


def test_nothing_shown_computes_no_trace_and_keeps_the_table_readout():
    dash, events = _served_like()
    dash.viewport.report(trace=False, animation=False)
    assert dash.trace_base.data["trace_on"] == [0] and dash.trace_base.data["anim_on"] == [0]
    events.clear()
    dash.state.rho = dash.state.rho * 1.5
    changed = _changed_models(events)
    assert not changed & {"trace", "trace_end", "anim_frames", "anim_meta"}
    assert "\u03b5" in dash.readout.object and "time unit" not in dash.readout.object


def test_scrolling_out_and_back_without_a_change_sends_nothing():
    dash, events = _served_like()
    dash.viewport.report(trace=False, animation=False)
    events.clear()
    dash.viewport.report(trace=True, animation=True)  # nothing changed meanwhile: nothing to redraw
    assert not _changed_models(events) & {"trace", "trace_end", "anim_frames", "anim_meta", "anim_clock"}
    assert dash.trace_base.data["trace_on"] == [1] and dash.trace_base.data["anim_on"] == [1]
