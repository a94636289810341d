"""The gravity (Fig. 5a) and cohesion (Fig. 6) views in a real browser."""

from __future__ import annotations

import math

import pytest

from explorer.serving import wait_for_curves

pytestmark = pytest.mark.ui

DATA_JS = """([name, col]) => { const m = Bokeh.documents[0].get_model_by_name(name);
  return m ? Array.from(m.data[col]) : null; }"""

#: JS ``(source name) => y_range.end`` of the plot drawing that source (NaN until it is laid out).
RANGE_JS = """((name) => { const d = Bokeh.documents[0], s = d.get_model_by_name(name);
  const f = [...d.all_models].find(m => Array.isArray(m.renderers) && m.renderers.some(r => r.data_source === s));
  return f && f.y_range.type === 'DataRange1d' && Number.isFinite(f.y_range.end) ? f.y_range.end : NaN; })"""


def test_gravity_checkbox_shows_gravity_plot_and_gamma_link_shows_cohesion_plot(app_page, server_url):
    app_page.goto(server_url)
    wait_for_curves(app_page)
    caption = app_page.get_by_text("Fig. 5a \u2014 ball drop with gravity")
    assert not caption.is_visible()  # hidden until gravity is on
    # the gravity checkbox by its own class: the law overlay's switch is a checkbox too
    app_page.locator(".gravity-toggle input[type=checkbox]").check()
    app_page.wait_for_function(f"() => {{ const d = ({DATA_JS})(['gravity_curve', 'eps']); return d && d.length > 10; }}")
    caption.wait_for(state="visible")
    eps = app_page.evaluate(DATA_JS, ["gravity_curve", "eps"])
    assert all(math.isfinite(x) and 0 < x < 1 for x in eps)
    assert len(app_page.evaluate(DATA_JS, ["gravity_drop", "v"])) >= 1
    # its eps axis is a data range (the page asks for renderers' bounds only for one): it takes the curve in
    app_page.wait_for_function(RANGE_JS + "('gravity_curve') >= 0", timeout=20_000)
    assert max(eps) <= app_page.evaluate(RANGE_JS + "('gravity_curve')") <= 1.5
    assert "nan" not in app_page.get_by_text("cutoff velocity").first.inner_text().lower()
    # a link with gamma > 0 opens the cohesion view (MCC at d = 100 um: captured at every velocity)
    app_page.goto(server_url + "?gamma=0.01")
    wait_for_curves(app_page)
    app_page.wait_for_function(
        f"() => {{ const d = ({DATA_JS})(['cohesion_captured', 'v']); return d && d.length > 10; }}", timeout=60_000)
    app_page.get_by_text("Fig. 6 \u2014 cohesion.").wait_for(state="visible")
    # the Fig. 6 curve arrives from the worker pool on its own, after or before the captured band
    app_page.wait_for_function(
        f"() => {{ const d = ({DATA_JS})(['cohesion_fig6', 'eps_max']); return d && d.length > 50; }}", timeout=60_000)
    assert app_page.errors == [] and app_page.foreign == []
