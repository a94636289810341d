"""The dashboard built by explorer.app, driven without a browser: it follows the state by Table II's
rules, keeps its last good view and shows the message when the backend fails, says when cohesion and
gravity are on, and refuses a typed entry out of range without changing the state."""

from __future__ import annotations

import math

import numpy as np
import pytest

from explorer import store
from explorer.presets import PRESETS


def test_dashboard_builds_and_follows_state_without_browser():
    from explorer.app import create_app

    root = create_app()
    dash = root.dashboard
    v0 = np.array(dash.src.data["v"])
    dash.state.E = 6e10
    np.testing.assert_allclose(np.array(dash.src.data["v"]) / v0, 1e3, rtol=1e-12)
    assert "E x10: eps(v) right by 1000" in dash.rule.object
    dash.state.v = 0.01
    assert dash.marker_src.data["v"] == [0.01]
    assert "nan" not in dash.readout.object.lower()
    dash.preset.value = "glass"  # batched update of every parameter
    g = PRESETS["glass"]
    assert (dash.state.E, dash.state.target) == (g.E, g.target) and "no change" in dash.rule.object
    np.testing.assert_allclose(dash.ref_src.data["v"], dash.src.data["v"])
    dash.state.param.update(E=2 * g.E, d=2 * g.d)  # Table II: s = 2^3 * 2^5, u = 1/2
    s = np.array(dash.src.data["v"]) / np.array(dash.ref_src.data["v"])
    np.testing.assert_allclose(s, 2.0**8, rtol=1e-12)


def test_backend_error_keeps_last_good_view_and_shows_message(monkeypatch):
    from explorer.app import create_app

    dash = create_app().dashboard
    before = dict(dash.src.data)

    def boom(**kw):
        raise RuntimeError("backend exploded")

    monkeypatch.setattr(store, "curves", boom)
    dash.state.E = 6e10
    assert dash.alert.visible and "backend exploded" in dash.alert.object
    assert dash.src.data["v"] is before["v"]
    monkeypatch.undo()
    dash.state.E = 7e10
    assert not dash.alert.visible


def test_cohesion_and_gravity_say_when_they_are_on():
    from explorer.app import create_app

    dash = create_app().dashboard
    assert "Cohesion is <b>not active</b>" in dash.physics_notes.object  # gamma = 0
    assert "Gravity" not in dash.physics_notes.object
    dash.state.gamma = 0.05
    assert "Cohesion is <b>on</b> (\u03b3 = 0.05 J/m\u00b2)" in dash.physics_notes.object
    dash.state.gravity = True
    assert "Gravity is <b>on</b>" in dash.physics_notes.object


def test_typed_entry_widget_refuses_and_keeps_state():
    from explorer.app import create_app

    dash = create_app().dashboard
    c = dash.controls["E"]
    c.text.value = "1e13"
    assert c.error.visible and "out of range" in c.error.object and dash.state.E == 6e9
    c.text.value = "6e10"
    assert not c.error.visible and dash.state.E == 6e10 and c.slider.value == pytest.approx(math.log10(6e10))
