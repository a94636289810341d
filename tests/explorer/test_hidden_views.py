"""A collapsed view computes and sends nothing; opened again, it catches up."""

import numpy as np

from explorer.app import create_app


def test_collapsed_animation_and_trace_are_left_alone_then_catch_up():
    root = create_app()
    dash = root.dashboard
    frames0 = np.array(dash.animation.frames.data["x1"], float)
    trace0 = np.array(dash.trace_src.data["delta"], float)
    dash.anim_card.collapsed = True
    dash.state.D = dash.state.D * 7.0
    assert np.array_equal(np.array(dash.animation.frames.data["x1"], float), frames0)  # not recomputed
    assert not np.array_equal(np.array(dash.trace_src.data["delta"], float), trace0)  # the trace is shown
    assert dash.trace_base.data["anim_on"] == [0]  # and the browser's drag code leaves the frames alone
    dash.anim_card.collapsed = False
    assert not np.array_equal(np.array(dash.animation.frames.data["x1"], float), frames0)
    assert dash.trace_base.data["anim_on"] == [1]
    trace1 = np.array(dash.trace_src.data["delta"], float)
    dash.trace_card.collapsed = True
    dash.state.D = dash.state.D * 3.0
    assert np.array_equal(np.array(dash.trace_src.data["delta"], float), trace1)
    assert dash.trace_base.data["trace_on"] == [0]
    dash.trace_card.collapsed = False
    assert not np.array_equal(np.array(dash.trace_src.data["delta"], float), trace1)
