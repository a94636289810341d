"""The gravity (Fig. 5a) and cohesion (Fig. 6) views without a browser.

Reference numbers come straight from the backend (:mod:`physics.gravity`, :mod:`physics.cohesion`,
:func:`physics.restitution`) at a few of the plotted points, never from the views themselves.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import physics
from physics import cohesion, gravity
from explorer import store
from explorer.physics_views import CohesionView, GravityView
from explorer.state import DashboardState

MCC = dict(E=6e9, nu=0.3, rho=1560.0, D=12000.0, d=1e-4)


def test_gravity_view_data_are_the_backends_fig5a_numbers():
    st = DashboardState(gravity=True, target="free-sphere")  # the drop is sphere-on-plane regardless
    view = GravityView(st)
    v = np.array(view.src.data["v"])
    eps = np.array(view.src.data["eps"])
    assert len(v) >= 30 and np.all(np.isfinite(eps))
    idx = [0, len(v) // 2, len(v) - 1]
    ref = gravity.restitution_with_gravity(v[idx], **MCC)
    np.testing.assert_allclose(eps[idx], ref.eps, rtol=1e-12)
    dr = gravity.drop(**MCC, H=100 * MCC["d"])  # Sec. IV B: H = 100 d
    np.testing.assert_allclose(view.drop_src.data["v"], [r.v for r in dr.rebounds], rtol=1e-12)
    np.testing.assert_allclose(view.drop_src.data["eps"], [r.eps for r in dr.rebounds], rtol=1e-12)
    # both meanings of a bounce's eps are drawn and named: at separation and from the rebound
    np.testing.assert_allclose(view.drop_src.data["eps_rebound"], [r.eps_rebound for r in dr.rebounds],
                               rtol=1e-12)
    assert "at separation" in view.caption.object and "h/H" in view.caption.object
    assert "rebound" in view.readout.object and "separation" in view.readout.object
    assert view.cutoff.visible and view.cutoff.location == pytest.approx(dr.v_cutoff, rel=1e-12)
    assert v[0] >= dr.v_cutoff  # the curve starts at the cutoff
    # no-gravity curve: master table of a sphere on a plane, force criterion
    v0 = np.array(view.src0.data["v"])[[0, -1]]
    np.testing.assert_allclose(np.array(view.src0.data["eps"])[[0, -1]],
                               physics.restitution(v0, target="plane", **MCC, method="direct"), rtol=1e-8)
    # far above the cutoff gravity no longer matters: the two curves meet
    assert eps[-1] == pytest.approx(float(physics.restitution(v[-1:], target="plane", **MCC,
                                                              method="direct")[0]), rel=1e-3)
    txt = view.readout.object
    assert "nan" not in txt.lower() and "m/s" in txt and "\u03b4\u2080" in txt
    assert "plane" in view.caption.object and "Table II" in view.caption.object


def test_cohesion_view_data_are_the_backends_numbers():
    d = 1e-3  # gamma_c ~ d^7: at d = 1 mm, gamma = 0.01 J/m^2 rebounds at some velocities, captured at others
    st = DashboardState(d=d, gamma=0.01)
    view = CohesionView(st)
    v = np.array(view.src.data["v"])
    cap_v = np.array(view.cap_src.data["v"])
    assert len(cap_v) > 0 and np.all(np.array(view.cap_src.data["eps"]) == 0.0)
    ref = cohesion.cohesive_collide(v, target="free-sphere", **{**MCC, "d": d}, gamma=0.01)
    np.testing.assert_array_equal(np.isin(v, cap_v), ref.captured)
    shown = np.array(view.src.data["eps"])
    ok = ~ref.captured
    assert ok.sum() > 0
    np.testing.assert_allclose(shown[ok], ref.eps[ok], rtol=1e-12)
    assert np.all(np.isnan(shown[ref.captured]))  # gaps in the line, markers at the bottom
    # Fig. 6 curve: the table method at a few gammas
    g = np.array(view.fig6_src.data["gamma"])
    kw = dict(target="free-sphere", E=MCC["E"], nu=MCC["nu"], rho=MCC["rho"], D=MCC["D"])
    e_ref, _ = cohesion.fig6(g[[0, 50, -1]], d=d, method="table", **kw)
    np.testing.assert_allclose(np.array(view.fig6_src.data["eps_max"])[[0, 50, -1]], e_ref, rtol=1e-12)
    e_now, _ = cohesion.fig6(np.array([0.01]), d=d, method="table", **kw)
    assert view.now_src.data["eps_max"][0] == pytest.approx(float(e_now[0]), rel=1e-12)
    gc = float(cohesion.capture_gamma(d, **kw))
    assert view.gamma_c_span.location == pytest.approx(gc, rel=1e-12)
    dc = cohesion.capture_diameter(0.01, **kw)
    assert view.data[2][2] == pytest.approx(dc, rel=1e-12)
    txt = view.readout.object
    assert "nan" not in txt.lower() and "J/m\u00b2" in txt and "captured" in txt
    assert "w = 2&gamma;" in view.caption.object and "eq. 10" in view.caption.object


def test_hidden_views_do_not_compute(monkeypatch):
    calls = []

    def spy(name, real):
        def f(**kw):
            calls.append(name)
            return real(**kw)
        return f

    for n in ("gravity_view", "cohesion_curve", "fig6_curve", "fig6_point"):
        monkeypatch.setattr(store, n, spy(n, getattr(store, n)))
    st = DashboardState()
    gv, cv = GravityView(st), CohesionView(st)
    st.E, st.d, st.target = 7e9, 2e-4, "plane"
    assert calls == [] and not gv.panel.visible and not cv.panel.visible
    st.gravity = True
    assert gv.panel.visible and calls == ["gravity_view"] and not cv.panel.visible
    st.gravity = False
    st.E = 8e9  # hidden again: stale, no work
    assert calls == ["gravity_view"]
    st.gravity = True  # shown again: recomputes for the new E
    assert calls == ["gravity_view"] * 2
    st.gamma = 1e-3
    assert cv.panel.visible and {"cohesion_curve", "fig6_curve", "fig6_point"} <= set(calls)


def test_backend_error_keeps_last_good_view_and_shows_message(monkeypatch):
    st = DashboardState(gravity=True, gamma=0.01)
    gv, cv = GravityView(st), CohesionView(st)
    g_before, c_before = gv.src.data["v"], cv.cap_src.data["v"]

    def boom(**kw):
        raise RuntimeError("backend exploded")

    monkeypatch.setattr(store, "gravity_view", boom)
    monkeypatch.setattr(store, "cohesion_curve", boom)
    st.E = 7e9
    for view, before, src in ((gv, g_before, gv.src), (cv, c_before, cv.cap_src)):
        assert view.alert.visible and "backend exploded" in view.alert.object
        key = "v"
        assert src.data[key] is before
    monkeypatch.undo()
    st.E = 6e9
    assert not gv.alert.visible and not cv.alert.visible


def test_app_wires_both_views_and_notes_say_where_they_are():
    from explorer.app import create_app

    root = create_app()
    dash = root.dashboard
    assert not root.gravity_view.panel.visible and not root.cohesion_view.panel.visible
    dash.gravity.value = True  # the checkbox
    assert root.gravity_view.panel.visible and len(root.gravity_view.src.data["v"]) > 0
    assert "ball-drop view" in dash.physics_notes.object
    assert "not wired" not in dash.physics_notes.object
    dash.state.reset()  # gravity off, gamma 0: both hidden
    assert not root.gravity_view.panel.visible and not root.cohesion_view.panel.visible
    assert math.isfinite(root.gravity_view.cutoff.location)


def test_gravity_view_of_a_sphere_that_never_rebounds():
    """A tiny, strongly damped sphere: no rebound up to the search's top velocity is a readout, not an error."""
    st = DashboardState(gravity=True, d=1e-7, D=1e7)
    view = GravityView(st)
    g = view.data
    assert g is not None and g.v_cutoff == float("inf") and len(g.drop_v) == 0
    assert not view.alert.visible and not view.cutoff.visible
    assert "no rebound up to" in view.readout.object and "inf" not in view.readout.object.lower()


def test_a_view_never_switched_on_is_never_built():
    """A session that never turns gravity or cohesion on makes neither view's figures; switched on, the
    view is built, placed in its slot and computed, as if it had been there all along."""
    st = DashboardState()
    gv, cv = GravityView(st), CohesionView(st)
    st.E, st.d, st.target = 7e9, 2e-4, "plane"
    assert not gv.slot.objects and not cv.slot.objects
    assert not hasattr(gv, "fig") and not hasattr(cv, "fig")  # no figure was made
    st.gamma = 0.01
    assert cv.slot.objects == [cv.panel] and cv.panel.visible and cv.panel.name == "cohesion_view"
    assert len(cv.src.data["v"]) > 0 and not hasattr(gv, "fig")
    st.gravity = True
    assert gv.slot.objects == [gv.panel] and gv.panel.name == "gravity_view"
    np.testing.assert_allclose(gv.src0.data["eps"][-1:], physics.restitution(
        np.array(gv.src0.data["v"][-1:]), target="plane", **{**MCC, "E": 7e9, "d": 2e-4}, method="direct"),
        rtol=1e-8)


def test_weak_damping_below_the_fig6_table_gets_its_point_directly_and_says_why_there_is_no_curve():
    # D = 0.1 Pa s: chi < 1e-9 (the table's start) for every gamma of the view; it once failed with
    # "chi below the table range"
    st = DashboardState(d=1e-4, D=0.1, gamma=10.0)
    view = CohesionView(st)
    c, f6, (e_now, v_star, d_c) = view.data
    assert len(f6.gamma) == 0 and "No Fig. 6 curve" in view.alert.object
    direct, _ = cohesion.fig6(np.array([10.0]), d=1e-4, target=st.target, E=st.E, nu=st.nu, rho=st.rho, D=0.1)
    assert e_now == pytest.approx(float(direct[0]), abs=1e-12) and 0.997 < e_now < 1.0
