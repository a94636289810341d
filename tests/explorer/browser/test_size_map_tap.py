"""The size map in a real browser: a tap moves the traced collision to that diameter and velocity."""

from __future__ import annotations

import pytest

from explorer.serving import wait_for_curves

pytestmark = pytest.mark.ui

GEO_JS = """([fx, fy]) => {
  const fig = [...Bokeh.documents[0].all_models].find(m => m.type === 'Figure' && m.title
      && m.title.text && m.title.text.includes('the size map'));
  if (!fig) return null;
  const pv = Bokeh.index.find_one(fig); if (!pv) return null;
  pv.canvas_view.el.scrollIntoView({block: 'center'});
  const f = pv.frame.bbox; const r = pv.canvas_view.el.getBoundingClientRect();
  const px = f.x + fx * f.width, py = f.y + fy * f.height;
  return {x: r.x + px, y: r.y + py, v: pv.frame.x_scale.invert(px), d: pv.frame.y_scale.invert(py)}; }"""


def test_tap_on_the_size_map_moves_the_traced_collision(app_page, server_url):
    app_page.goto(server_url)
    wait_for_curves(app_page)
    header = app_page.get_by_text("Size map \u2014", exact=False).first
    header.scroll_into_view_if_needed()
    header.click()  # the card opens collapsed: its plot is built on first opening
    app_page.wait_for_function(f"() => ({GEO_JS})([0.5, 0.5]) !== null", timeout=60_000)
    app_page.wait_for_timeout(500)  # let the scroll settle before measuring
    geo = app_page.evaluate(GEO_JS, [0.62, 0.35])
    app_page.mouse.click(geo["x"], geo["y"])
    # the traced collision (the eps(v) plot's marker, the trace) moves to the tapped v; d to the tapped d
    app_page.wait_for_function(
        "(v) => { const d = Bokeh.documents[0].get_model_by_name('marker').data.v;"
        " return d.length && Math.abs(d[0] / v - 1) < 2e-3; }", arg=geo["v"], timeout=30_000)
    app_page.wait_for_function(
        "(d) => { const q = new URLSearchParams(window.location.search).get('d');"
        " return q !== null && Math.abs(parseFloat(q) / d - 1) < 2e-3; }", arg=geo["d"], timeout=30_000)
    assert app_page.errors == [] and app_page.foreign == []
