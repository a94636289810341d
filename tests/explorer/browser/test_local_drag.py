"""A slider dragged with the mouse: the page follows every frame, the server hears of the release only.

The drag's frames are drawn in the browser (the curves rescale, the trace follows); the server
recomputes on the release. So the websocket carries nothing while the handle moves, and at the
release one message with the slider's final ``value`` and its ``value_throttled``; the server's
curves then are those of the released value. A playing animation sends nothing at all.
"""

from __future__ import annotations

import json
import math

import pytest

from explorer.serving import E_HANDLE_JS, open_all_following, wait_for_curves

pytestmark = pytest.mark.ui


def _sent_slider_changes(frames, slider_id):
    """The page's sent websocket messages that change the slider: one list of (attr, value) per message."""
    out = []
    for text in frames:
        try:
            msg = json.loads(text)
        except (TypeError, ValueError):
            continue
        evs = [(ev["attr"], ev["new"]) for ev in (msg.get("events", []) if isinstance(msg, dict) else [])
               if ev.get("kind") == "ModelChanged" and ev.get("model", {}).get("id") == slider_id]
        if evs:
            out.append(evs)
    return out


def test_a_mouse_drag_is_sent_at_its_release_only_and_a_playing_animation_never(app_page, server_url):
    sent, received = [], []

    def on_ws(ws):
        ws.on("framesent", lambda f: sent.append(f))
        ws.on("framereceived", lambda f: received.append(f))

    app_page.on("websocket", on_ws)
    app_page.set_viewport_size({"width": 1500, "height": 2400})  # the animation on screen too
    app_page.goto(server_url)
    wait_for_curves(app_page)
    app_page.wait_for_timeout(500)
    h = app_page.evaluate(E_HANDLE_JS)
    curves0 = app_page.evaluate("() => Array.from(Bokeh.documents[0].get_model_by_name('curves').data.v)")
    sent.clear()
    received.clear()
    app_page.mouse.move(h["x"], h["y"])
    app_page.mouse.down()
    steps = 12
    for i in range(1, steps + 1):
        app_page.mouse.move(h["x"] + 0.25 * h["w"] * i / steps, h["y"])
        app_page.wait_for_timeout(30)
    moved = app_page.evaluate("""() => [window.__hkk_local_slides,
        Array.from(Bokeh.documents[0].get_model_by_name('curves').data.v)]""")
    during = _sent_slider_changes(sent, h["id"])
    app_page.mouse.up()
    # the server answers the release with the exact curves of the rounded value (base source: E)
    app_page.wait_for_function("""([E0]) => { const b = Bokeh.documents[0].get_model_by_name('curve_base');
        return b && Math.abs(b.data.E[0] / E0 - 1) > 1e-3; }""", arg=[10 ** h["value"]])
    after = _sent_slider_changes(sent, h["id"])
    slides, curves_moved = moved
    assert during == [], during  # the server heard nothing while the handle moved
    assert curves_moved != curves0  # ... and the page followed it
    assert slides >= steps // 2, slides  # ... frame by frame
    assert len(after) == 1 and [a for a, _ in after[0]] == ["value", "value_throttled"], after  # one message
    released = after[0][1][1]
    assert after[0][0][1] == released and released > h["value"] + 0.05
    E = app_page.evaluate("() => Bokeh.documents[0].get_model_by_name('curve_base').data.E[0]")
    assert math.isclose(E, float(f"{10 ** released:.3g}"), rel_tol=1e-12)
    # the server's record is the released value: the rounded E (within half a step) moves no handle back
    app_page.wait_for_timeout(300)
    assert _sent_slider_changes(received, h["id"]) == []

    # the animation's clock runs in the browser; its time slider follows it there (~10 Hz) and the
    # websocket stays quiet, so a class watching the animation costs the server nothing
    doc = "Bokeh.documents[0].get_model_by_name"
    t0 = app_page.evaluate(f"() => {doc}('anim_time').value")
    sent.clear()
    app_page.evaluate(f"() => {{ {doc}('anim_play').active = true; }}")
    app_page.wait_for_timeout(1500)
    assert app_page.evaluate(f"() => {doc}('anim_time').value") != t0  # the handle follows the clock
    app_page.evaluate(f"() => {{ {doc}('anim_play').active = false; }}")
    app_page.wait_for_timeout(300)
    assert _sent_slider_changes(sent, app_page.evaluate(f"() => {doc}('anim_time').id")) == []
    assert not app_page.errors, app_page.errors



#: Count animation frames (``P.frame``: frames begun so far) and record, for each pointer move, the
#: frame that draws after it (``P.frame + 1`` when it is handled: the next rendering opportunity) and,
#: for each plot's repaint, the frame it runs in, by the plot's first named renderer.
FRAMES = """() => { const P = window.__hkk_frames = {frame: 0, moves: [], paints: []};
  const loop = () => { P.frame += 1; requestAnimationFrame(loop); };
  requestAnimationFrame(loop);
  window.addEventListener('pointermove', () => P.moves.push(P.frame + 1), true);
  const proto = Bokeh.require('models/plots/plot_canvas').PlotView.prototype;
  const repaint = proto.repaint;
  proto.repaint = function () {
    const r = this.model.renderers.find((r) => r.name);
    P.paints.push([this.model.name || (r ? r.name : this.model.id), P.frame]);
    return repaint.call(this);
  };
  return true; }"""


def test_each_move_of_a_mouse_drag_is_drawn_in_the_frame_it_arrives_in(app_page, server_url):
    open_all_following(app_page, server_url)
    app_page.wait_for_timeout(500)
    h = app_page.evaluate(E_HANDLE_JS)
    app_page.mouse.move(h["x"], h["y"])
    app_page.mouse.down()
    app_page.evaluate(FRAMES)
    for i in range(1, 25):
        app_page.mouse.move(h["x"] + 0.2 * h["w"] * i / 24, h["y"])
    app_page.wait_for_timeout(100)
    P = app_page.evaluate("() => window.__hkk_frames")
    app_page.mouse.up()
    plots = ("eps_reference", "tau_reference", "trace_delta", "anim_figure")
    painted = {name: {f for n, f in P["paints"] if n == name} for name in plots}
    moves = P["moves"][1:]  # the first may come before the counting began
    assert len(moves) >= 20, P["moves"]
    # input is handled at the start of a frame, before its animation-frame callbacks: the slide's
    # callbacks ask for the repaints there, and they run in that frame, not one later
    for name in plots:
        late = [f for f in moves if f not in painted[name]]
        assert not late, (name, late, sorted(painted[name]))


#: The E slider's handle: its value by noUiSlider, its position [% of the bar], the view's rebuilds.
HANDLE = """() => { const m = [...Bokeh.documents[0].all_models].find((m) => m.type === 'Slider'
    && String(m.title).startsWith('E ['));
  const v = Bokeh.index.query_one((w) => w.model === m);
  const origin = v.slider_el.querySelector('.noUi-origin');
  const shift = Number(/translate\\(([-0-9.e]+)%/.exec(origin.style.transform)[1]);
  return {id: m.id, value: m.value, start: m.start, end: m.end, get: Number(v._noUiSlider.get()),
          position: 100 + shift, rebuilds: v.__hkk_rebuilds || 0, title: v.title_el.textContent,
          pretty: v.pretty(m.value)}; }"""


def test_a_drag_moves_the_handle_without_rebuilding_the_slider_and_other_values_rebuild_it(app_page, server_url):
    app_page.goto(server_url)
    wait_for_curves(app_page)
    h0 = app_page.evaluate(HANDLE)
    x = h0["start"] + 0.6 * (h0["end"] - h0["start"])  # a value from elsewhere (the server, a preset)
    app_page.evaluate("([id, x]) => Bokeh.documents[0].get_model_by_id(id).setv({value: x}, {sync: false})",
                      [h0["id"], x])
    h1 = app_page.evaluate(HANDLE)
    assert h1["rebuilds"] == h0["rebuilds"] + 1  # rebuilt, as BokehJS does, and the handle drawn at the value
    assert h1["get"] == pytest.approx(x, abs=1e-9) and h1["position"] == pytest.approx(60, abs=1e-3)
    e = app_page.evaluate(E_HANDLE_JS)
    app_page.mouse.move(e["x"], e["y"])
    app_page.mouse.down()
    for k in range(1, 9):
        app_page.mouse.move(e["x"] - 0.02 * e["w"] * k, e["y"])
        app_page.wait_for_timeout(30)
    app_page.mouse.up()
    app_page.wait_for_timeout(300)
    h2 = app_page.evaluate(HANDLE)
    assert h2["value"] < x - 0.1 * (h0["end"] - h0["start"])  # dragged, slide by slide and released
    assert h2["rebuilds"] == h1["rebuilds"]  # a value from the handle: the handle stays where it was put
    assert h2["position"] == pytest.approx(100 * (h2["value"] - h2["start"]) / (h2["end"] - h2["start"]), abs=1e-3)  # % of the bar
    assert h2["get"] == pytest.approx(h2["value"], abs=1e-9)
    assert h2["title"] == h1["title"].split(": ")[0] + ": " + h2["pretty"] != h1["title"]  # the title shows it
    assert not app_page.errors
