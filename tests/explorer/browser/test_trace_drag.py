"""The served dashboard's Fig. 1 trace and animation while a slider is dragged: the trace table's
values at the dragged parameters, computed in the browser (no server round trip); Fig. 1's time axis
on the step past the end of contact, in the drag and after the release."""

from __future__ import annotations

import math

import numpy as np
import pytest

from physics import scaling, trace_table as TT
from physics.api import Collision, Material
from physics.reduced import time_scale
from explorer import animation, store, trace_axis
from explorer.serving import RECORD_WS_JS, SET_LAW_JS, wait_for_curves
from physics.energy import quadrature_energy_at

pytestmark = pytest.mark.ui

FIND_SLIDER = """(title) => { for (const m of Bokeh.documents[0].all_models) { if (m.type === 'Slider'
  && typeof m.title === 'string' && m.title.startsWith(title)) { return m.id; } } return null; }"""
SET_SLIDER = """([id, prop, x]) => { const m = Bokeh.documents[0].get_model_by_id(id);
  const o = {}; o[prop] = x; m.setv(o); return m.value; }"""
READ = """() => { const doc = Bokeh.documents[0], o = {};
  const t = doc.get_model_by_name('trace').data; for (const k in t) o[k] = Array.from(t[k]);
  const f = doc.get_model_by_name('anim_frames').data;
  for (const k in f) o['frame_' + k] = Array.from(f[k], (x) => isNaN(x) ? null : x);
  const m = doc.get_model_by_name('anim_meta').data; o.mag = m.mag[0]; o.t_end = m.t_end[0];
  const b = doc.get_model_by_name('trace_base').data; for (const k in b) o['base_' + k] = b[k][0];
  const c = doc.get_model_by_name('curve_base').data; for (const k in c) o['cur_' + k] = c[k][0];
  return o; }"""


#: Fig. 1's time axis, its end-of-contact line and the trace's last time.
AXIS = """() => { const doc = Bokeh.documents[0], r = doc.get_model_by_name('trace_delta');
  const plot = [...doc.all_models].find((m) => m.renderers && m.renderers.includes(r));
  return [plot.x_range.start, plot.x_range.end, doc.get_model_by_name('trace_end_span').location]; }"""

#: A drag of a slider's handle to ``x`` (as noUiSlider makes it), then Fig. 1's axis set to ``wrong`` in
#: the browser only (what a drag's frame may leave there), then the release; resolves once the server's
#: trace has arrived.
DRAG_RELEASE = """async ([id, x, wrong]) => { const doc = Bokeh.documents[0], m = doc.get_model_by_id(id);
  const view = Bokeh.index.query_one((w) => w.model === m), tr = doc.get_model_by_name('trace'), old = tr.data;
  view._slide([x]); await new Promise((r) => requestAnimationFrame(r));
  const r = doc.get_model_by_name('trace_delta');
  const plot = [...doc.all_models].find((p) => p.renderers && p.renderers.includes(r));
  plot.x_range.setv({end: wrong}, {sync: false});
  view._change([x]);
  const t0 = performance.now();
  while (tr.data === old) { await new Promise((r) => setTimeout(r, 5)); if (performance.now() - t0 > 20000) return false; }
  await new Promise((r) => requestAnimationFrame(r)); return true; }"""



def _col(p):
    return Collision(Material(E=p["E"], nu=p["nu"], rho=p["rho"], D=p["D"]), d=p["d"], target=p["target"])


def test_D_drag_moves_trace_frames_and_time_axis_to_the_table_values(app_page, server_url):
    app_page.set_viewport_size({"width": 1280, "height": 2400})  # Fig. 1 and the animation on screen
    app_page.goto(server_url)
    wait_for_curves(app_page)
    app_page.wait_for_function("() => { const b = Bokeh.documents[0].get_model_by_name('trace_base');"
                               " return b && b.data.trace_on.length && b.data.trace_on[0] === 1; }")
    o0 = app_page.evaluate(READ)
    assert app_page.evaluate(AXIS) == [0, trace_axis.end(o0["t_end"]), o0["t_end"]]
    base = {k: o0["cur_" + k] for k in ("E", "nu", "rho", "d", "D", "target")}
    sid = app_page.evaluate(FIND_SLIDER, "D [")
    x0 = app_page.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid)
    v = o0["base_v"]
    for dx in (0.5, 1.3):
        app_page.evaluate(SET_SLIDER, [sid, "value", x0 + dx])  # a drag: `value` only, no release
        o = app_page.evaluate(READ)
        cur = dict(base, D=10 ** (x0 + dx))
        s = scaling.shift(_col(base), _col(cur)).v_factor
        beta = o0["base_beta"] * s**-0.2
        assert float(_col(cur).group(v)) == pytest.approx(beta, rel=1e-12)  # the browser's beta is exact
        pt = TT.table().point(beta, "hkk", o0["base_criterion"])
        t, c = pt.sample(len(o["t"]))
        np.testing.assert_allclose(o["t"], t, rtol=1e-12, atol=0)
        for js_key, py_key in (("delta", "x"), ("ddelta", "p"), ("F_el", "f_el"), ("F_dis", "f_dis"),
                               ("F_total", "f_total")):
            assert np.max(np.abs(np.asarray(o[js_key], float) - c[py_key])) < 1e-12, js_key
        assert o["t_end"] == pytest.approx(pt.tau, rel=1e-14)
        T = float(time_scale(_col(cur).geometry, v))
        tr = store.TraceData(t=t, delta=c["x"], ddelta=c["p"], F_el=c["f_el"], F_dis=c["f_dis"], F_total=c["f_total"],
                             t_end=pt.tau, delta_end_rel=pt.x_end / pt.x_max, delta_end=0.0,
                             delta_max=v * T * pt.x_max, time_unit=T, F_max=1.0, eps=pt.eps)
        fr = animation.animation_frames(tr, base["target"], d=base["d"], magnification=o["mag"])
        for k in ("t", "x1", "x2", "force_n"):
            np.testing.assert_allclose(np.asarray(o["frame_" + k], float), getattr(fr, k), rtol=1e-9,
                                       atol=1e-9 * fr.radius)
        # the energy bars follow the drag: physics.energy.quadrature_energy_at of the same table trace
        tf = np.asarray(o["frame_t"], float)
        k_, u_, q_ = quadrature_energy_at(pt, np.clip(tf, 0.0, pt.tau))
        before = tf < 0
        for key, want in (("kin", np.where(before, 1.0, k_)), ("el", np.where(before, 0.0, u_)),
                          ("dis", np.where(before, 0.0, q_))):
            np.testing.assert_allclose(np.asarray(o["frame_" + key], float), want, rtol=0, atol=1e-12)
        assert not math.isclose(o["t"][-1], o0["t"][-1])
        # Fig. 1's time axis: the step past the end of contact (beta x 3.2, x 20: the end moves by steps)
        assert app_page.evaluate(AXIS) == [0, trace_axis.end(o["t_end"]), o["t_end"]]
    assert trace_axis.end(o["t_end"]) != trace_axis.end(o0["t_end"])
    # the release near the start, on the axis the server last sent: the server's axis is the page's,
    # even where the browser's copy was moved unsynced
    assert app_page.evaluate(DRAG_RELEASE, [sid, x0 + 0.01, 99.0])
    o = app_page.evaluate(READ)
    start, end, span = app_page.evaluate(AXIS)
    assert trace_axis.end(o["t_end"]) == trace_axis.end(o0["t_end"])
    assert (start, end) == (0, trace_axis.end(o["t_end"])) and span == pytest.approx(o["t_end"], rel=1e-9)
    assert app_page.errors == []


#: Release the E slider at x (``value``, then ``value_throttled``); resolves once the curves at the
#: new E and a new trace_base have arrived, and a frame has been drawn.
RELEASE_E = """async (x) => { const doc = Bokeh.documents[0];
  const m = [...doc.all_models].find((m) => m.type === 'Slider' && String(m.title).startsWith('E ['));
  const tb = doc.get_model_by_name('trace_base'), cb = doc.get_model_by_name('curve_base'), old = tb.data;
  const E = Number(Math.pow(10, x).toPrecision(3));
  m.setv({value: x}); m.setv({value_throttled: x});
  const t0 = performance.now();
  while (tb.data === old || !(Math.abs(cb.data.E[0] / E - 1) < 1e-12)) {
    await new Promise((r) => setTimeout(r, 5)); if (performance.now() - t0 > 20000) return null; }
  await new Promise((r) => requestAnimationFrame(r)); return E; }"""


IDS = """() => { const d = Bokeh.documents[0];
  return ['trace', 'anim_frames', 'trace_base'].map((n) => d.get_model_by_name(n).id); }"""


def _sent(page, model_id: str) -> bool:
    """Has the page received a change of that model since ``window.__hkk_rx`` was last emptied?"""
    return any(f'"model":{{"id":"{model_id}"}}' in m.replace(" ", "") for m in page.evaluate("() => window.__hkk_rx"))


def _table_trace_and_frames(o):
    """The trace and the frames the server's Python draws at the page's collision (its table lookup)."""
    par = {k: o["cur_" + k] for k in ("E", "nu", "rho", "d", "D", "target")}
    tr = store.trace(**par, criterion=o["base_criterion"], v=o["base_v"])
    fr = animation.animation_frames(tr, par["target"], d=par["d"], magnification=o["mag"])
    return tr, fr


def test_a_release_sends_no_trace_arrays_and_the_page_draws_the_tables_trace(app_page, server_url):
    """A release within the trace table: the server sends the collision (trace_base), not the ~50 KB of
    trace and frames; the page draws them itself, equal to the server's Python lookup to 1e-12. After
    another law's trace (integrated, sent whole) the page again draws the table's."""
    app_page.set_viewport_size({"width": 1280, "height": 2400})  # Fig. 1 and the animation on screen
    app_page.add_init_script(RECORD_WS_JS)
    app_page.goto(server_url)
    wait_for_curves(app_page)
    app_page.wait_for_function("() => { const b = Bokeh.documents[0].get_model_by_name('trace_base');"
                               " return b && b.data.trace_on.length && b.data.trace_on[0] === 1"
                               " && b.data.anim_on[0] === 1; }")
    trace_id, frames_id, base_id = app_page.evaluate(IDS)
    x0 = app_page.evaluate("""() => [...Bokeh.documents[0].all_models].find((m) => m.type === 'Slider'
      && String(m.title).startsWith('E [')).value""")

    def check_page_is_the_table(o):
        tr, fr = _table_trace_and_frames(o)
        assert len(o["t"]) == store.TRACE_POINTS and len(o["frame_t"]) == animation.N_FRAMES
        for js_key, py in (("t", tr.t), ("delta", tr.delta), ("ddelta", tr.ddelta), ("F_el", tr.F_el),
                           ("F_dis", tr.F_dis), ("F_total", tr.F_total)):
            assert np.max(np.abs(np.asarray(o[js_key], float) - py)) < 1e-12 * max(1.0, np.max(np.abs(py))), js_key
        for k in ("t", "x1", "x2", "force_n"):
            np.testing.assert_allclose(np.asarray(o["frame_" + k], float), getattr(fr, k), rtol=1e-12,
                                       atol=1e-12 * fr.radius)
        assert o["t_end"] == pytest.approx(tr.t_end, rel=1e-14)  # the server's meta: the same collision
        # the energy bars' columns: physics.energy.quadrature_energy_at of the same table trace
        assert app_page.evaluate("() => Bokeh.documents[0].get_model_by_name('anim_meta').data.energy[0]") == 1
        pt = TT.table().point(float(o["base_beta"]), "hkk", o["base_criterion"])
        tf = np.asarray(o["frame_t"], float)
        k_, u_, q_ = quadrature_energy_at(pt, np.clip(tf, 0.0, pt.tau))
        for key, want in (("kin", np.where(tf < 0, 1.0, k_)), ("el", np.where(tf < 0, 0.0, u_)),
                          ("dis", np.where(tf < 0, 0.0, q_))):
            np.testing.assert_allclose(np.asarray(o["frame_" + key], float), want, rtol=0, atol=1e-12)

    for i, dx in enumerate((0.05, -0.11)):
        app_page.evaluate("() => { window.__hkk_rx = []; }")
        E = app_page.evaluate(RELEASE_E, x0 + dx)
        assert E is not None
        app_page.wait_for_timeout(300)  # anything else the release sends has arrived
        assert _sent(app_page, base_id)  # the release was answered with the collision ...
        assert not _sent(app_page, trace_id) and not _sent(app_page, frames_id)  # ... and no arrays
        o = app_page.evaluate(READ)
        assert o["cur_E"] == pytest.approx(E, rel=1e-12)
        check_page_is_the_table(o)
    # another law: its trace integrates in the server's pool and comes whole
    app_page.evaluate("() => { window.__hkk_rx = []; }")
    assert app_page.evaluate(SET_LAW_JS, "velocity")
    app_page.wait_for_function("() => Bokeh.documents[0].get_model_by_name('trace_base').data.trace_on[0] === 0")
    app_page.wait_for_timeout(300)
    assert _sent(app_page, trace_id) and _sent(app_page, frames_id)
    other = app_page.evaluate(READ)
    # back to HKK: the page draws the table's trace again, not the other law's it was last sent
    app_page.evaluate("() => { window.__hkk_rx = []; }")
    assert app_page.evaluate(SET_LAW_JS, "hkk")
    app_page.wait_for_function("() => Bokeh.documents[0].get_model_by_name('trace_base').data.trace_on[0] === 1")
    app_page.wait_for_timeout(300)
    assert not _sent(app_page, trace_id) and not _sent(app_page, frames_id)
    o = app_page.evaluate(READ)
    assert not np.allclose(np.asarray(o["delta"], float)[: len(other["delta"])], other["delta"][: len(o["delta"])])
    check_page_is_the_table(o)
    assert app_page.errors == []
