"""Teaching features in a real browser: the animation, the cursor, tour links, keyboard, projector mode.

Reference values come from the page's own trace data (the Fig. 1 renderer's columns, which the server
computed with :func:`physics.trace`) or from the tour definitions, never from the animation itself.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from playwright.sync_api import expect

from explorer import tour
from explorer.serving import wait_for_curves

pytestmark = pytest.mark.ui

MODEL = "(name) => Bokeh.documents[0].get_model_by_name(name)"
CLOCK = "() => { const c = Bokeh.documents[0].get_model_by_name('anim_clock').data; return [c.t[0], c.playing[0]]; }"
READY = ("() => window.__hkk_keys && Bokeh.documents.length && "
         "Bokeh.documents[0].get_model_by_name('anim_frames').data.t.length > 10")


def _open(page, url):
    page.goto(url)
    wait_for_curves(page)
    page.wait_for_function(READY)


def _clock(page):
    return page.evaluate(CLOCK)


def _entry(page, name):
    return page.locator(f".entry-{name} input")


def test_animation_plays_then_pauses(dashboard):
    """Play: the time advances at about 1 T per second (speed 1x); pause: it stops."""
    dashboard.wait_for_function(READY)
    t0, playing = _clock(dashboard)
    assert playing == 0
    dashboard.get_by_role("button", name="\u25b6 Play").click()
    dashboard.wait_for_timeout(800)
    t1, playing = _clock(dashboard)
    assert playing == 1 and 0.2 < t1 - t0 < 2.0  # ~0.8 T in 0.8 s, with slack for a loaded machine
    dashboard.get_by_role("button", name="\u275a\u275a Pause").click()
    dashboard.wait_for_timeout(100)
    t2, playing = _clock(dashboard)
    dashboard.wait_for_timeout(500)
    t3, _ = _clock(dashboard)
    assert playing == 0 and t3 == t2 and t2 >= t1
    # the slider follows on pause; the sphere was drawn where the frames put it at that time
    slider = dashboard.evaluate(f"() => ({MODEL})('anim_time').value")
    assert slider == pytest.approx(t3, abs=1e-9)
    fr = dashboard.evaluate(f"() => {{ const f = ({MODEL})('anim_frames').data;"
                            " return [Array.from(f.t), Array.from(f.x1)]; }")
    x_drawn = dashboard.evaluate(f"() => ({MODEL})('anim_sphere').data.x[0]")
    assert x_drawn == pytest.approx(float(np.interp(t3, fr[0], fr[1])), rel=1e-9, abs=1e-9)
    assert dashboard.errors == []


def test_cursor_moves_the_trace_marker(dashboard):
    """The time slider puts the Fig. 1 marker on the overlap curve the server traced."""
    dashboard.set_viewport_size({"width": 1280, "height": 2400})  # both on screen (an off-screen one is not drawn)
    dashboard.wait_for_function(READY)
    tr = dashboard.evaluate("() => { const d = Bokeh.documents[0].get_model_by_name('trace').data;"
                            " return [Array.from(d.t), Array.from(d.delta)]; }")
    t_trace, delta = np.array(tr[0]), np.array(tr[1])
    for frac in (0.3, 0.7):
        t = float(frac * t_trace[-1])
        dashboard.evaluate(f"(t) => {{ ({MODEL})('anim_time').value = t; }}", t)
        mk = dashboard.evaluate(f"() => {{ const c = ({MODEL})('anim_cursor').data; return [c.t[0], c.dn[0]]; }}")
        assert mk[0] == pytest.approx(t, abs=1e-12)
        assert mk[1] == pytest.approx(float(np.interp(t, t_trace, delta)), abs=5e-3)
    assert dashboard.evaluate(f"() => ({MODEL})('anim_trace_marker').visible")


def test_tour_step_url_opens_its_state(app_page, server_url):
    """``?tour=fig4``: the tablet's sphere (d = 2 x 5.26 mm) on a plane at 4.43 m/s, and the paper's 0.612."""
    s = tour.step("fig4").settings
    _open(app_page, server_url + "?tour=fig4")
    expect(_entry(app_page, "d")).to_have_value("0.0105")
    expect(_entry(app_page, "v")).to_have_value("4.43")
    assert s["target"] == "plane" and "Plane" in str(app_page.locator(".bk-btn.bk-active").all_inner_texts())
    app_page.get_by_text("Tour 6/9: Fig. 4").wait_for()
    table = app_page.locator(".hkk-tour-table").inner_text()
    assert "0.612" in table and "0.574" in table


@pytest.mark.exhaustive  # the rule itself, without a browser: tests/explorer/test_tour.py
def test_a_link_parameter_wins_over_the_tour_steps_own(app_page, server_url):
    _open(app_page, server_url + "?tour=fig3&E=6e10")
    expect(_entry(app_page, "E")).to_have_value("6e10")
    app_page.get_by_text("Tour 4/9: Fig. 3").wait_for()


def test_keyboard_shortcuts_and_text_fields(app_page, server_url):
    """Space plays/pauses, arrows step by one step, n/p move the tour; typing in a text box does neither."""
    _open(app_page, server_url + "?tour=table1")
    app_page.get_by_text("Tour 1/9").wait_for()
    app_page.locator("body").click(position={"x": 5, "y": 5})
    app_page.keyboard.press(" ")
    app_page.wait_for_function(f"() => ({CLOCK})()[1] === 1")
    app_page.keyboard.press(" ")
    app_page.wait_for_function(f"() => ({CLOCK})()[1] === 0")
    t0, _ = _clock(app_page)
    step = app_page.evaluate(f"() => ({MODEL})('anim_meta').data.step[0]")
    app_page.keyboard.press("ArrowRight")
    app_page.wait_for_function(f"(t) => Math.abs(({CLOCK})()[0] - t) > 1e-12", arg=t0)
    assert _clock(app_page)[0] == pytest.approx(t0 + step, abs=1e-9)
    app_page.keyboard.press("ArrowLeft")
    app_page.wait_for_function(f"(t) => Math.abs(({CLOCK})()[0] - t) < 1e-9", arg=t0)
    # typing into a text entry: no play, no tour step
    box = _entry(app_page, "E")
    box.click()
    box.press("End")
    box.type(" n")
    app_page.wait_for_timeout(400)
    assert _clock(app_page)[1] == 0
    expect(app_page.get_by_text("Tour 1/9")).to_be_visible()
    box.fill("6e9")
    app_page.locator("body").click(position={"x": 5, "y": 5})
    app_page.keyboard.press("n")
    app_page.get_by_text("Tour 2/9: Fig. 1").wait_for()
    expect(_entry(app_page, "v")).to_have_value(f"{tour.step('fig1').settings['v']:g}")
    app_page.keyboard.press("p")
    app_page.get_by_text("Tour 1/9").wait_for()
    assert app_page.errors == []


PROJECTOR_SIZE = "() => ({MODEL})('anim_figure').title.text_font_size".replace("{MODEL}", MODEL)


def test_projector_mode_applies(dashboard):
    toolbar = ("() => [...Bokeh.documents[0].all_models].find(m => m.type === 'Figure' && "
               "m.title.text.startsWith('Restitution')).toolbar_location")
    dashboard.wait_for_function(READY)
    assert dashboard.evaluate(PROJECTOR_SIZE) == "11pt" and dashboard.evaluate(toolbar) == "above"
    dashboard.locator(".projector-switch").click()
    dashboard.wait_for_function(f"() => ({PROJECTOR_SIZE})() === '16pt'")
    assert dashboard.evaluate(toolbar) is None
    expect(dashboard.get_by_text("What am I seeing?")).to_be_hidden()
    lw = dashboard.evaluate("() => Bokeh.documents[0].get_model_by_name('trace_delta').glyph.line_width.value")
    assert lw >= 4


@pytest.mark.exhaustive  # read as the state reads it without a browser: tests/explorer/test_links.py
def test_the_old_teaching_link_opens_projector_mode(app_page, server_url):
    _open(app_page, server_url + "?teaching=true")
    app_page.wait_for_function(f"() => ({PROJECTOR_SIZE})() === '16pt'")


def test_static_animation_plays_without_a_server(page, tmp_path):
    """``build_animation`` alone, saved as a static page with inline resources: plays offline."""
    from bokeh.embed import file_html
    from bokeh.resources import INLINE

    import physics
    from explorer.animation import build_animation

    tr = physics.trace(0.1, target="plane", E=6e9, nu=0.3, rho=1560.0, d=1e-3, D=12000.0)
    f = tmp_path / "anim.html"
    f.write_text(file_html(build_animation(tr, "plane", d=1e-3), INLINE, "animation"), encoding="utf-8")
    blocked = []
    page.route("**/*", lambda r: r.continue_() if r.request.url.startswith(("file:", "data:"))
               else (blocked.append(r.request.url), r.abort()))
    page.goto(f.as_uri())
    page.wait_for_function(READY)
    t0 = _clock(page)[0]
    page.get_by_role("button", name="\u25b6 Play").click()
    page.wait_for_timeout(500)
    assert _clock(page)[0] > t0 + 0.1 and blocked == []
    assert math.isfinite(page.evaluate(f"() => ({MODEL})('anim_sphere').data.x[0]"))
