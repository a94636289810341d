"""The served dashboard in a real browser (Playwright + Debian Chromium).

Reference numbers come from the backend (:func:`physics.scaling.shift`) or from Table II's rule for
``E x alpha`` (``s = alpha^3``, ``u = 1/alpha``), never from the dashboard itself.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from playwright.sync_api import expect

import physics
from physics import scaling
from physics.api import Collision, Material
from explorer.serving import CURVE_JS, wait_for_curves
from explorer.state import format_si
from explorer.views import tau_axis_range

pytestmark = pytest.mark.ui

MCC = dict(E=6e9, nu=0.3, rho=1560.0, D=12000.0, d=1e-4, target="free-sphere")

#: Find a slider model by the start of its title and return it (window.__slider).
FIND_SLIDER = """(title) => { const doc = Bokeh.documents[0];
  for (const m of doc.all_models) { if (m.type === 'Slider' && typeof m.title === 'string'
      && m.title.startsWith(title)) { return m.id; } } return null; }"""

SET_SLIDER = """([id, prop, x]) => { const m = Bokeh.documents[0].get_model_by_id(id);
  const o = {}; o[prop] = x; m.setv(o); return m.value; }"""

TRACE_JS = """() => { const r = Bokeh.documents[0].get_model_by_name('trace_delta');
  return r ? Array.from(r.data_source.data.delta) : null; }"""


def _open(page, url):
    page.goto(url)
    return wait_for_curves(page)


def _entry(page, name):
    return page.locator(f".entry-{name} input")


def test_page_loads_without_console_errors_or_foreign_requests(dashboard):
    data = dashboard.evaluate(CURVE_JS)
    dashboard.wait_for_timeout(500)
    assert len(data["v"]) > 50 and all(math.isfinite(x) for x in data["eps"])
    assert dashboard.errors == []
    assert dashboard.foreign == []  # no CDN, no web font
    # Readout: numbers with units, never a NaN
    body = dashboard.locator("table.hkk-readout").inner_text()  # CSS selectors pierce shadow roots
    assert "nan" not in body.lower() and "m" in body


def test_E_x10_moves_eps_curve_right_by_1000_in_browser_then_on_server(dashboard):
    """Table II, E -> 10 E: s = 10^3 (right by 1000), u = 1/10. Client-side first, then the server's exact answer."""
    before = dashboard.evaluate(CURVE_JS)
    sid = dashboard.evaluate(FIND_SLIDER, "E [")
    assert sid is not None
    x0 = dashboard.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid)
    dashboard.evaluate(SET_SLIDER, [sid, "value", x0 + 1.0])  # drag: `value` only
    during = dashboard.evaluate(CURVE_JS)
    v0, v1 = np.array(before["v"]), np.array(during["v"])
    np.testing.assert_allclose(v1 / v0, 1e3, rtol=1e-9)
    np.testing.assert_array_equal(during["eps"], before["eps"])
    np.testing.assert_allclose(np.array(during["tau"]) / np.array(before["tau"]), 0.1, rtol=1e-9)
    # drag end: the server recomputes exactly and the typed entry follows
    dashboard.evaluate(SET_SLIDER, [sid, "value_throttled", x0 + 1.0])
    expect(_entry(dashboard, "E")).to_have_value("6e10")
    dashboard.wait_for_function(  # the server's exact data carries its parameters
        "() => Bokeh.documents[0].get_model_by_name('curve_base').data.E[0] === 6e10")
    after = dashboard.evaluate(CURVE_JS)
    np.testing.assert_allclose(np.array(after["v"]) / v0, 1e3, rtol=1e-9)
    np.testing.assert_allclose(after["eps"], before["eps"], rtol=1e-9, atol=1e-12)
    dashboard.get_by_text("E x10: eps(v) right by 1000; tau(v) down by 10, right by 1000").wait_for()
    assert dashboard.errors == []


TAU_RANGE_JS = """() => { const f = [...Bokeh.documents[0].all_models].find(m => m.type === 'Figure'
  && m.title && String(m.title.text).startsWith('Collision time')); return [f.y_range.start, f.y_range.end]; }"""


def test_tau_axis_follows_the_drag_and_the_server_lands_on_the_same_range(dashboard):
    """E / 1000 (Table II: left by 1e9, up by 1000). The browser refits the tau axis while dragging by the
    rule the server applies on release (views.tau_axis_range); both must agree, and contain the curve."""
    r0 = dashboard.evaluate(TAU_RANGE_JS)
    sid = dashboard.evaluate(FIND_SLIDER, "E [")
    x0 = dashboard.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid)
    dashboard.evaluate(SET_SLIDER, [sid, "value", x0 + 0.3])
    assert dashboard.evaluate(TAU_RANGE_JS) == r0  # a small move keeps the axis (hysteresis)
    dashboard.evaluate(SET_SLIDER, [sid, "value", x0 - 3.0])
    r1 = dashboard.evaluate(TAU_RANGE_JS)
    cur = dashboard.evaluate("() => { const d = Bokeh.documents[0].get_model_by_name('curves').data;"
                             " return [Array.from(d.v), Array.from(d.tau), Array.from(d.tau_el)]; }")
    np.testing.assert_allclose(r1, tau_axis_range(*cur, current=r0), rtol=1e-12)  # the rule, in the browser
    assert abs(math.log10(r1[1] / r0[1])) > 0.1  # ... which refitted: the curve left the old axis
    dashboard.evaluate(SET_SLIDER, [sid, "value_throttled", x0 - 3.0])
    dashboard.wait_for_function(
        "() => Bokeh.documents[0].get_model_by_name('curve_base').data.E[0] === 6e6")
    dashboard.wait_for_timeout(300)
    r2 = dashboard.evaluate(TAU_RANGE_JS)
    np.testing.assert_allclose(r2, r1, rtol=1e-6)  # the same rule on both sides
    tau = np.array(dashboard.evaluate(CURVE_JS)["tau"])
    v = np.array(dashboard.evaluate(CURVE_JS)["v"])
    inside = (v >= 1e-6) & (v <= 1e3)
    assert r2[0] < tau[inside].min() and tau[inside].max() < r2[1]
    assert dashboard.errors == []


def test_out_of_range_entry_is_refused_with_message(dashboard):
    before = dashboard.evaluate(CURVE_JS)
    box = _entry(dashboard, "E")
    box.fill("1e13")
    box.press("Enter")
    msg = dashboard.get_by_text("E = 1e13 Pa is out of range")
    msg.wait_for(state="visible")
    assert "valid range: [1e6, 1e12] Pa" in msg.inner_text()
    dashboard.wait_for_timeout(300)
    assert dashboard.evaluate(CURVE_JS)["v"] == before["v"]  # state unchanged
    box.fill("abc")
    box.press("Enter")
    dashboard.get_by_text("E = 'abc' is not a number").wait_for(state="visible")
    box.fill("6e10")  # a valid value clears the message
    box.press("Enter")
    dashboard.get_by_text("is not a number").wait_for(state="hidden")


def test_traces_update_when_v_changes(dashboard):
    dashboard.wait_for_function(f"() => {{ const t = ({TRACE_JS})(); return t && t.length > 10; }}")
    t0 = dashboard.evaluate(TRACE_JS)
    box = _entry(dashboard, "v")
    box.fill("1e-5")
    box.press("Enter")
    dashboard.wait_for_function(f"(old) => {{ const t = ({TRACE_JS})(); return t && t.join() !== old.join(); }}",
                                arg=t0)
    t1 = dashboard.evaluate(TRACE_JS)
    assert max(t1) == pytest.approx(1.0) and all(math.isfinite(x) for x in t1)
    dashboard.get_by_text("At v = 1e-5 m/s").wait_for()
    assert dashboard.errors == []


def test_clicking_eps_plot_selects_that_velocity(dashboard):
    """A click on eps(v) at pixel x selects v = x_scale^-1(x), rounded to 3 figures, for the trace and readout."""
    geo = dashboard.evaluate("""() => {
      const fig = [...Bokeh.documents[0].all_models].find(m => m.type === 'Figure' && m.title.text.startsWith('Restitution'));
      const pv = Bokeh.index.find_one(fig); const f = pv.frame.bbox; const r = pv.canvas_view.el.getBoundingClientRect();
      const px = f.x + 0.3 * f.width, py = f.y + 0.5 * f.height;
      return {x: r.x + px, y: r.y + py, v: pv.frame.x_scale.invert(px)}; }""")
    dashboard.mouse.click(geo["x"], geo["y"])
    dashboard.wait_for_function(
        "(v) => { const d = Bokeh.documents[0].get_model_by_name('marker').data.v;"
        " return d.length && Math.abs(d[0] / v - 1) < 6e-3; }", arg=geo["v"])
    expect(_entry(dashboard, "v")).to_have_value(format_si(float(f"{geo['v']:.3g}")))


def test_url_query_opens_that_state(dashboard, server_url):
    """A link with E, target, v, criterion opens exactly that view; the curve is the backend's shift of MCC."""
    base = dashboard.evaluate(CURVE_JS)
    data = _open(dashboard, server_url + "?E=2e10&target=plane&v=0.5&criterion=overlap&d=0.002")
    assert _entry(dashboard, "E").input_value() == "2e10"
    assert _entry(dashboard, "v").input_value() == "0.5"
    assert _entry(dashboard, "d").input_value() == "0.002"
    s = scaling.shift(
        Collision(Material(E=6e9, nu=0.3, rho=1560.0, D=12000.0), d=1e-4, target="free-sphere"),
        Collision(Material(E=2e10, nu=0.3, rho=1560.0, D=12000.0), d=0.002, target="plane"),
    ).v_factor
    np.testing.assert_allclose(np.array(data["v"]) / np.array(base["v"]), s, rtol=1e-9)
    # overlap criterion: eps from the backend at the first grid point
    ref = physics.restitution(data["v"][:3], **{**MCC, "E": 2e10, "d": 0.002, "target": "plane"},
                              criterion="overlap", method="direct")
    np.testing.assert_allclose(data["eps"][:3], ref, rtol=1e-8)
    assert "Plane" in dashboard.locator(".bk-btn.bk-active").all_inner_texts().__str__()


def test_link_with_out_of_range_value_shows_message_and_keeps_working(app_page, server_url):
    data = _open(app_page, server_url + "?E=1e20")
    app_page.get_by_text("Some link parameters were refused").wait_for(state="visible")
    assert _entry(app_page, "E").input_value() == "6e9" and all(math.isfinite(x) for x in data["eps"])
    assert app_page.errors == []
