"""The static export (``explorer export``) opened from ``file://`` in headless Chromium, fully offline.

Every request that is not ``file:`` or ``data:`` is aborted and recorded. Reference values come from
the backend: ``physics.restitution`` / ``physics.collision_time`` / ``physics.collide`` at the page's
own velocities and parameters, and ``physics.scaling.shift`` for the Table II factors and the rule
text; for ``E x alpha`` Table II itself (``s = alpha^3``, ``u = 1/alpha``).
"""

from __future__ import annotations

import datetime as dt
import math

import numpy as np
import pytest

import physics
from physics import scaling
from physics.api import Collision, Material
from explorer import animation, clientside, store
from explorer.export import TRACE_POINTS, export_html, trace_tables
from physics import trace_table as TT
from physics.energy import quadrature_energy_at
from physics.reduced import length_scale, time_scale
from explorer.presets import PRESETS
from tests.explorer.browser.shared import SharedPage

pytestmark = pytest.mark.ui

#: The example: MCC preset (the reference) with E, d and the target changed.
EXPORTED = dict(E=6e10, d=1e-3, target="plane")

STATE_JS = """() => { const s = Bokeh.documents[0].get_model_by_name('state').data; const o = {};
  for (const k in s) o[k] = s[k][0]; return o; }"""
CURVES_JS = """() => { const doc = Bokeh.documents[0];
  const e = doc.get_model_by_name('eps_curve').data_source.data;
  const t = doc.get_model_by_name('tau_curve').data_source.data;
  return {v: Array.from(e.v), eps: Array.from(e.eps), tv: Array.from(t.v), tau: Array.from(t.tau)}; }"""
SET_JS = """([name, prop, x]) => { const m = Bokeh.documents[0].get_model_by_name(name);
  const o = {}; o[prop] = x; m.setv(o); return true; }"""
READY_JS = "() => window.Bokeh && Bokeh.documents.length > 0 && " \
           "Bokeh.documents[0].get_model_by_name('trace').data.t.length > 0"


@pytest.fixture(scope="module")
def export_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("export") / "hkk.html"
    export_html(path, now=dt.datetime(2026, 1, 2, 3, 4, tzinfo=dt.timezone.utc), **EXPORTED)
    return path


#: JS: what the page shows, and whether it shows ``want`` again (after its reset): the state exactly,
#: the curves to 1e-12 (the page draws them from the master tables after a change, the export embeds
#: Python's).
SHOWN_JS = f"() => [({STATE_JS})(), ({CURVES_JS})()]"
SAME_JS = f"""([state, curves]) => {{ const [st, now] = ({SHOWN_JS})();
  for (const k in state) {{ if (st[k] !== state[k]) return false; }}
  return ['v', 'eps', 'tau'].every((k) => now[k].length === curves[k].length
    && now[k].every((x, i) => Math.abs(x - curves[k][i]) <= 1e-12 * Math.abs(curves[k][i]))); }}"""


def _open_offline(page, export_file):
    """The exported page, opened from file:// with everything but file:/data: blocked."""
    page.errors, page.blocked = [], []
    page.on("console", lambda m: page.errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: page.errors.append(str(e)))

    def route(r):
        if r.request.url.startswith(("file:", "data:")):
            r.continue_()
        else:
            page.blocked.append(r.request.url)
            r.abort()

    page.route("**/*", route)
    page.set_default_timeout(20_000)
    page.goto(export_file.as_uri())
    page.wait_for_function(READY_JS)
    return page


@pytest.fixture(scope="module")
def _offline_shared(browser, browser_context_args, export_file):
    context = browser.new_context(**browser_context_args)
    try:
        yield SharedPage(context, lambda page: _open_offline(page, export_file), SHOWN_JS, SAME_JS,
                         "Reset to the exported state", lambda p: not (p.errors or p.blocked))
    finally:
        context.close()


@pytest.fixture
def offline(_offline_shared):
    """The exported page, offline, shared by this module's tests (``SharedPage``: a new page of 2.6 MB
    costs the browser seconds, its reset a fraction of one). Errors and blocked requests are recorded
    from its opening on."""
    return _offline_shared.get()


def _curves(page) -> dict:
    """The drawn curves as float arrays (Playwright hands whole-number floats over as Python ints)."""
    return {k: np.asarray(v, dtype=float) for k, v in page.evaluate(CURVES_JS).items()}


def _params(st):
    return dict(target=st["target"], E=st["E"], nu=st["nu"], rho=st["rho"], d=st["d"], D=st["D"])


def _collision(st):
    return Collision(Material(E=st["E"], nu=st["nu"], rho=st["rho"], D=st["D"]), d=st["d"], target=st["target"])


def _check_against_backend(page, rtol=1e-9):
    """eps_curve and tau_curve equal physics.restitution / collision_time at the page's own v."""
    st = page.evaluate(STATE_JS)
    c = _curves(page)
    v = c["v"]
    assert np.array_equal(v, c["tv"])
    eps = physics.restitution(v, **_params(st), criterion=st["criterion"])
    tau = physics.collision_time(v, **_params(st), criterion=st["criterion"])
    np.testing.assert_allclose(c["eps"], eps, rtol=rtol, atol=0)
    np.testing.assert_allclose(c["tau"], tau, rtol=rtol, atol=0)
    return st, c


def test_opens_offline_from_file_without_console_errors(offline):
    offline.wait_for_timeout(300)
    assert offline.errors == []
    assert offline.blocked == []
    st, c = _check_against_backend(offline)
    assert len(c["v"]) > 400
    assert {k: st[k] for k in EXPORTED} == EXPORTED
    pre = PRESETS["mcc"]
    ref = Collision(Material(E=pre.E, nu=pre.nu, rho=pre.rho, D=pre.D), d=pre.d, target=pre.target)
    assert st["rule"] == scaling.shift(ref, _collision(st)).rule  # the JS port of the rule text
    body = offline.locator("table.hkk-readout").inner_text()
    assert "nan" not in body.lower() and "m/s" in body
    assert offline.locator(".hkk-badge").inner_text() == "static export"  # CSS selectors pierce shadow roots
    assert "explorer serve" in offline.get_by_text("Live dashboard").locator("..").inner_text()


def test_E_slider_moves_eps_curve_by_the_table_II_factor(offline):
    """Keyboard step on the E slider, then E x10: s = 10^3, u = 1/10 (Table II), exact data."""
    st0, c0 = offline.evaluate(STATE_JS), _curves(offline)
    handle = offline.get_by_role("slider").first  # the first slider of the page is E
    handle.focus()
    handle.press("ArrowRight")
    offline.wait_for_function(f"() => ({STATE_JS})().E !== {st0['E']!r}")
    st1, c1 = _check_against_backend(offline)
    x = offline.evaluate("() => Bokeh.documents[0].get_model_by_name('slider_E').value")
    assert 0 < x - math.log10(st0["E"]) <= 0.02 + 1e-9  # one step of 0.01 (snapped to the step grid)
    assert st1["E"] == float(f"{10 ** x:.3g}")  # the slider's value, to 3 figures (as on the server)
    assert {k: st1[k] for k in ("D", "d", "rho", "nu", "target")} == {k: st0[k] for k in ("D", "d", "rho", "nu", "target")}
    np.testing.assert_allclose(c1["v"] / c0["v"], (st1["E"] / st0["E"]) ** 3, rtol=1e-12)

    offline.evaluate(SET_JS, ["slider_E", "value", math.log10(st0["E"]) + 1.0])
    offline.wait_for_function("() => Math.abs(Bokeh.documents[0].get_model_by_name('state').data.E[0] - 6e11) < 1")
    st2, c2 = _check_against_backend(offline)
    np.testing.assert_allclose(c2["v"] / c0["v"], 1e3, rtol=1e-12)
    np.testing.assert_allclose(c2["tau"] / c0["tau"], 0.1, rtol=1e-12)
    base = Collision(Material(E=6e10, nu=0.3, rho=1560.0, D=12000.0), d=1e-3, target="plane")
    assert scaling.shift(base, _collision(st2)).v_factor == pytest.approx(1e3, rel=1e-12)
    pre = PRESETS["mcc"]
    ref = Collision(Material(E=pre.E, nu=pre.nu, rho=pre.rho, D=pre.D), d=pre.d, target=pre.target)
    assert st2["rule"] == scaling.shift(ref, _collision(st2)).rule
    assert "right by" in offline.evaluate(
        "() => Bokeh.documents[0].get_model_by_name('eps_shift_label').text")
    assert offline.errors == [] and offline.blocked == []


def test_target_selector_rescales_to_the_backend(offline):
    st0, c0 = offline.evaluate(STATE_JS), _curves(offline)
    for key, label in (("fixed-sphere", "A \u00b7 Fixed sphere"), ("free-cylinder", "D \u00b7 Free cylinder")):
        offline.get_by_text(label, exact=True).click()
        offline.wait_for_function(f"() => ({STATE_JS})().target === '{key}'")
        st, c = _check_against_backend(offline)
        s = scaling.shift(_collision(st0), _collision(st)).v_factor
        np.testing.assert_allclose(c["v"] / c0["v"], s, rtol=1e-12)
        assert s != pytest.approx(1.0)
    assert offline.errors == []


def test_criterion_switch_uses_the_overlap_master_curve(offline):
    offline.get_by_text("\u03b4 = 0 (paper)", exact=True).click()
    offline.wait_for_function(f"() => ({STATE_JS})().criterion === 'overlap'")
    st, c = _check_against_backend(offline)
    assert st["criterion"] == "overlap" and len(c["v"]) > 300


TRACE_JS_READ = """() => { const doc = Bokeh.documents[0]; const o = {};
  const t = doc.get_model_by_name('trace').data; for (const k in t) o[k] = Array.from(t[k]);
  const f = doc.get_model_by_name('anim_frames').data;
  for (const k in f) o['frame_' + k] = Array.from(f[k], (x) => isNaN(x) ? null : x);
  o.magnification = doc.get_model_by_name('anim_meta').data.mag[0];
  o.anim_title = doc.get_model_by_name('anim_figure').title.text;
  o.readout = doc.get_model_by_name('readout').text;
  const ef = doc.get_model_by_name('anim_energy_fig');
  o.energy_title = ef.title.text; o.energy_visible = ef.visible;
  o.eps2 = doc.get_model_by_name('anim_eps2').location; return o; }"""


def _embedded_table():
    """The table as the page embeds it (float32 node values): what its JavaScript interpolates."""
    tab = TT.table()
    data = dict(tab.data)
    for crit, cols in trace_tables().items():
        data[f"hkk_{crit}_nodes"] = np.asarray(cols["nodes"], float).reshape(
            tab.arrays("hkk", crit, fields=TT.DRAWN_FIELDS)["nodes"].shape)
    return TT.TraceTable(data=data, meta=tab.meta)


def _check_trace_against_table(page):
    st = page.evaluate(STATE_JS)
    got = page.evaluate(TRACE_JS_READ)
    r = physics.collide(np.array([st["v"]]), **_params(st), criterion=st["criterion"])
    beta = float(r.group[0])
    assert st["beta"] == pytest.approx(beta, rel=1e-12)
    pt = _embedded_table().point(beta, "hkk", st["criterion"])
    t, c = pt.sample(TRACE_POINTS)
    np.testing.assert_allclose(got["t"], t, rtol=1e-12, atol=0)
    for js_key, py_key in (("delta", "x"), ("ddelta", "p"), ("F_el", "f_el"), ("F_dis", "f_dis"), ("F_total", "f_total")):
        assert np.max(np.abs(np.asarray(got[js_key], float) - c[py_key])) < 1e-12, js_key
    # the readout's values are the table's (eps, tau, delta_max: with T and L of the exact shift)
    assert st["eps"] == pytest.approx(pt.eps, rel=1e-12)
    geom = _collision(st).geometry
    T, L = float(time_scale(geom, st["v"])), float(length_scale(geom, st["v"]))
    assert st["tau"] == pytest.approx(T * pt.tau, rel=1e-12)
    assert st["delta_max"] == pytest.approx(L * pt.x_max, rel=1e-12)
    assert st["delta_end"] == pytest.approx(L * pt.x_end, rel=1e-9, abs=1e-12 * L)
    assert st["eps"] == pytest.approx(float(r.eps[0]), rel=5e-6)  # and the master table agrees
    assert st["tau"] == pytest.approx(float(r.tau[0]), rel=2e-6)
    assert st["delta_max"] == pytest.approx(float(r.delta_max[0]), rel=1e-7)
    # the animation's frames: explorer.animation.animation_frames of this trace
    tr = store.TraceData(t=t, delta=c["x"], ddelta=c["p"], F_el=c["f_el"], F_dis=c["f_dis"], F_total=c["f_total"],
                         t_end=pt.tau, delta_end_rel=pt.x_end / pt.x_max, delta_end=0.0, delta_max=st["delta_max"],
                         time_unit=1.0, F_max=1.0, eps=pt.eps)
    fr = animation.animation_frames(tr, st["target"], d=st["d"])
    assert got["magnification"] == fr.magnification
    assert got["anim_title"].endswith(f"\u00d7 {fr.magnification:g}")  # written as the served page writes it
    for k in ("t", "x1", "x2", "force_n"):
        np.testing.assert_allclose(np.asarray(got["frame_" + k], float), getattr(fr, k), rtol=1e-9, atol=1e-9 * fr.radius)
    # the energy bars: physics.energy.quadrature_energy_at of the same table trace at the frames' times
    tf = np.asarray(got["frame_t"], float)
    kin, el, dis = (np.asarray(got["frame_" + k], float) for k in ("kin", "el", "dis"))
    k, u, q = quadrature_energy_at(pt, np.clip(tf, 0.0, pt.tau))
    before = tf < 0
    np.testing.assert_allclose(kin, np.where(before, 1.0, k), rtol=0, atol=1e-12)
    np.testing.assert_allclose(el, np.where(before, 0.0, u), rtol=0, atol=1e-12)
    np.testing.assert_allclose(dis, np.where(before, 0.0, q), rtol=0, atol=1e-12)
    np.testing.assert_allclose(kin + el + dis, 1.0, rtol=0, atol=5e-7)
    np.testing.assert_allclose(kin[tf >= pt.tau], float(r.eps[0]) ** 2, rtol=0, atol=2e-5)
    assert got["eps2"] == pytest.approx(pt.eps**2, rel=1e-12)
    assert f"{pt.eps ** 2:.3f}" in got["energy_title"] and got["energy_visible"]
    return st, got


def test_traced_trace_readout_and_animation_are_the_tables_at_the_exact_beta(offline):
    offline.evaluate(SET_JS, ["slider_v", "value", -2.0])
    offline.wait_for_function(f"() => ({STATE_JS})().v === 0.01")
    _check_trace_against_table(offline)
    assert "trace table" in offline.evaluate("() => Bokeh.documents[0].get_model_by_name('trace_note').text")
    assert offline.errors == []


def test_dragging_D_moves_the_trace_and_the_frames_to_the_table_values(offline):
    """Offline (file://, network blocked): each step of a D drag redraws trace and frames exactly."""
    st0, got0 = _check_trace_against_table(offline)
    x0 = math.log10(st0["D"])
    for dx in (0.37, 1.21, 2.05):  # a drag: `value` changes only (no release)
        offline.evaluate(SET_JS, ["slider_D", "value", x0 + dx])
        want = float(f"{10 ** (x0 + dx):.3g}")
        offline.wait_for_function(f"() => Math.abs(({STATE_JS})().D - {want!r}) < 1e-9 * {want!r}")
        st, got = _check_trace_against_table(offline)
        assert st["beta"] > st0["beta"] and got["t"][-1] != got0["t"][-1]
    assert offline.errors == [] and offline.blocked == []


def test_reset_returns_to_the_exported_state(offline):
    offline.evaluate(SET_JS, ["slider_d", "value", -5.0])
    offline.get_by_text("C \u00b7 Free sphere", exact=True).click()
    offline.wait_for_function(f"() => ({STATE_JS})().target === 'free-sphere'")
    offline.get_by_text("Reset to the exported state").click()
    offline.wait_for_function(f"() => ({STATE_JS})().target === 'plane'")
    st, _ = _check_against_backend(offline)
    assert {k: st[k] for k in EXPORTED} == EXPORTED
