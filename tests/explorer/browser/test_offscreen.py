"""A view scrolled out of the viewport is sent nothing on a release; scrolled back in, it updates at once."""

from __future__ import annotations

import numpy as np
import pytest

from explorer import store
from physics import trace_table as TT
from physics.energy import quadrature_energy_at
from explorer.serving import RECORD_WS_JS, wait_for_curves

pytestmark = pytest.mark.ui


STATE = """() => { const d = Bokeh.documents[0]; const v = d.get_model_by_name('viewport').data;
  const b = d.get_model_by_name('trace_base').data;
  const shown = {}; Array.from(v.view).forEach((n, i) => { shown[n] = v.shown[i]; });
  return {shown, anim_on: b.anim_on[0], trace_on: b.trace_on[0],
          frames: d.get_model_by_name('anim_frames').id, meta: d.get_model_by_name('anim_meta').id,
          x1: Array.from(d.get_model_by_name('anim_frames').data.x1),
          t_end: d.get_model_by_name('anim_meta').data.t_end[0],
          criterion: b.criterion[0], v: b.v[0], base: Object.fromEntries(Object.entries(
            d.get_model_by_name('curve_base').data).map(([k, c]) => [k, c[0]]))}; }"""

#: Drag the E slider to x and let it go there (``value``, then ``value_throttled``).
RELEASE = """(x) => { const doc = Bokeh.documents[0];
  const m = [...doc.all_models].find((m) => m.type === 'Slider' && String(m.title).startsWith('E ['));
  m.setv({value: x}); m.setv({value_throttled: x}); return Math.pow(10, x); }"""

SLIDER = """() => [...Bokeh.documents[0].all_models].find((m) => m.type === 'Slider'
  && String(m.title).startsWith('E [')).value"""

SCROLL_TO_ANIMATION = """() => { const d = Bokeh.documents[0];
  const fig = [...d.all_models].find((m) => String(m.type).endsWith('Figure')
    && m.renderers.some((r) => r.name === 'anim_sphere_glyph'));
  Bokeh.index.find_one(fig).el.scrollIntoView({block: 'center'}); }"""


def test_offscreen_animation_gets_no_patch_then_updates_when_scrolled_in(app_page, server_url):
    app_page.set_viewport_size({"width": 1280, "height": 720})  # the animation starts below the fold
    app_page.add_init_script(RECORD_WS_JS)
    app_page.goto(server_url)
    wait_for_curves(app_page)
    app_page.wait_for_function(f"() => {{ const s = ({STATE})(); return s.shown.animation === 0 && s.anim_on === 0; }}")
    before = app_page.evaluate(STATE)
    assert before["shown"]["trace"] in (0, 1)
    app_page.evaluate("() => { window.__hkk_rx = []; }")
    x = app_page.evaluate(SLIDER) + 0.05
    E = float(f"{app_page.evaluate(RELEASE, x):.3g}")
    app_page.wait_for_function(f"() => Math.abs(({STATE})().base.E / {E!r} - 1) < 1e-9")
    app_page.wait_for_timeout(1500)  # anything that would follow the curves has arrived by now
    rx = app_page.evaluate("() => window.__hkk_rx")
    assert any('"curve_base"' in m or "PATCH-DOC" in m for m in rx)  # the release was answered
    for model in (before["frames"], before["meta"]):  # the off-screen animation was sent nothing
        assert not any(f'"id":"{model}"' in m.replace(" ", "") for m in rx), model
    after = app_page.evaluate(STATE)
    assert after["x1"] == before["x1"] and after["t_end"] == before["t_end"]  # nor redrawn by the drag code
    # back in sight: it updates at once, to the collision the page now traces
    app_page.evaluate(SCROLL_TO_ANIMATION)
    app_page.wait_for_function(f"() => {{ const s = ({STATE})(); return s.shown.animation === 1 && s.anim_on === 1; }}")
    shown = app_page.evaluate(STATE)
    par = {k: shown["base"][k] for k in ("E", "nu", "rho", "d", "D", "target")}
    tr = store.trace(**par, criterion=shown["criterion"], v=shown["v"])
    assert shown["base"]["E"] == E and shown["t_end"] != before["t_end"]
    assert shown["t_end"] == pytest.approx(tr.t_end, rel=1e-12)  # the end of contact of the collision now traced
    assert shown["x1"] != before["x1"]
    assert app_page.errors == []


ENERGY = """() => { const d = Bokeh.documents[0]; const v = d.get_model_by_name('viewport').data;
  const shown = {}; Array.from(v.view).forEach((n, i) => { shown[n] = v.shown[i]; });
  const e = [...d.all_models].find((m) => m.type === 'ColumnDataSource' && m.data.value && m.data.at);
  const f = d.get_model_by_name('anim_frames').data, c = d.get_model_by_name('anim_clock').data;
  return {shown, anim_on: d.get_model_by_name('trace_base').data.anim_on[0], value: Array.from(e.data.value), t: c.t[0], ft: Array.from(f.t), kin: Array.from(f.kin)}; }"""


#: The animation drawing's canvas height [px] and its frame's (inner) height.
ANIM_HEIGHT = """() => { const f = Bokeh.documents[0].get_model_by_name('anim_figure');
  return [f.outer_height, f.inner_height]; }"""


DRAG_E = """(x) => { const m = [...Bokeh.documents[0].all_models].find((m) => m.type === 'Slider'
  && String(m.title).startsWith('E [')); m.setv({value: x}); }"""


SCROLL_TO_ENERGY = """() => { const d = Bokeh.documents[0];
  const fig = [...d.all_models].find((m) => String(m.type).endsWith('Figure')
    && m.renderers.some((r) => r.name === 'anim_energy_bars'));
  Bokeh.index.find_one(fig).el.scrollIntoView({block: 'center'}); }"""


def _energy_below_the_fold(page, url) -> dict:
    """The page at 1500 x 700 with the animation at the top of the screen and its energy bars below
    the fold; returns :data:`ENERGY` then."""
    page.set_viewport_size({"width": 1500, "height": 700})
    page.goto(url)
    wait_for_curves(page)
    # the server has heard that the animation is below the fold: the flag it sets next is the
    # scroll's answer, not the page's first one (all views count as shown until the page reports)
    page.wait_for_function(f"() => {{ const s = ({ENERGY})(); return s.shown.animation === 0 && s.anim_on === 0; }}")
    page.evaluate(SCROLL_TO_ANIMATION.replace("'center'", "'start'"))
    page.wait_for_function(f"() => {{ const s = ({ENERGY})(); return s.shown.animation === 1"
                           " && s.shown.energy === 0 && s.anim_on === 1 && s.kin.length > 0; }")
    return page.evaluate(ENERGY)

def _same(a, b) -> bool:
    """Equal columns, NaN equal to NaN (a column whose energy waits is NaN)."""
    return np.array_equal(np.asarray(a, float), np.asarray(b, float), equal_nan=True)


def test_offscreen_energy_bars_are_neither_computed_nor_redrawn_while_the_animation_follows_a_drag(
        app_page, server_url):
    before = _energy_below_the_fold(app_page, server_url)
    x = app_page.evaluate(SLIDER) + 0.3
    app_page.evaluate(DRAG_E, x)  # a drag: the frames follow
    dragged = app_page.evaluate(ENERGY)
    assert dragged["ft"] != before["ft"]  # the frames followed the drag
    assert _same(dragged["kin"], before["kin"])  # their energy, for bars off screen, waits until they are in sight
    assert dragged["value"] == before["value"]  # and the bars were left alone
    app_page.evaluate(SCROLL_TO_ENERGY)
    app_page.wait_for_function(f"() => ({ENERGY})().shown.energy === 1")
    shown = app_page.evaluate(ENERGY)  # drawn at once: the kinetic share at the clock's time
    assert shown["ft"] == dragged["ft"]  # of the dragged collision
    kin = np.asarray(shown["kin"], float)
    assert np.isfinite(kin).all() and not _same(kin, before["kin"])
    assert shown["value"][0] == pytest.approx(float(np.interp(shown["t"], shown["ft"], shown["kin"])), abs=1e-9)
    # the same as computed with the bars in sight: away from x and back, on screen now
    app_page.evaluate(DRAG_E, x + 0.05)
    app_page.evaluate(DRAG_E, x)
    again = app_page.evaluate(ENERGY)
    assert again["ft"] == shown["ft"] and again["kin"] == shown["kin"]
    assert app_page.errors == []


def test_a_release_leaves_off_screen_energy_to_the_bars_coming_into_sight(app_page, server_url):
    """A release whose trace the page draws (a lookup): with the energy bars below the fold their
    columns wait, and are the table's energy once the bars come into sight."""
    before = _energy_below_the_fold(app_page, server_url)
    # the release's own trace message, not the drag's follow of the value (which moves the frames too)
    app_page.evaluate("() => { window.__hkk_tb0 = Bokeh.documents[0].get_model_by_name('trace_base').data; }")
    height = app_page.evaluate(ANIM_HEIGHT)
    E = float(f"{app_page.evaluate(RELEASE, app_page.evaluate(SLIDER) + 0.3):.3g}")
    app_page.wait_for_function(f"() => Math.abs(({STATE})().base.E / {E!r} - 1) < 1e-9"
                               " && Bokeh.documents[0].get_model_by_name('trace_base').data !== window.__hkk_tb0"
                               f" && ({ENERGY})().ft[{len(before['ft']) - 1}] !== {before['ft'][-1]!r}")
    released = app_page.evaluate(ENERGY)
    # the drawing is as tall as its target's highest arrows need, whatever the collision: a release
    # that moved its height (the new gap drawn) would lay the whole page out again (~150 ms)
    assert app_page.evaluate(ANIM_HEIGHT) == height
    assert np.isnan(np.asarray(released["kin"], float)).all()  # not computed while out of sight
    assert released["value"] == before["value"]  # and the bars were left alone
    app_page.evaluate(SCROLL_TO_ENERGY)
    app_page.wait_for_function(f"() => ({ENERGY})().shown.energy === 1")
    shown = app_page.evaluate(ENERGY)
    beta, criterion = app_page.evaluate("() => { const b = Bokeh.documents[0].get_model_by_name('trace_base').data;"
                                        " return [b.beta[0], b.criterion[0]]; }")
    pt = TT.table().point(float(beta), "hkk", criterion)
    tf = np.asarray(shown["ft"], float)
    k_, _, _ = quadrature_energy_at(pt, np.clip(tf, 0.0, pt.tau))
    np.testing.assert_allclose(np.asarray(shown["kin"], float), np.where(tf < 0, 1.0, k_), rtol=0, atol=1e-12)
    assert shown["value"][0] == pytest.approx(float(np.interp(shown["t"], tf, shown["kin"])), abs=1e-9)
    assert app_page.errors == []
