"""The damping-law selector and the overlay in a real browser: the curves become the chosen law's
(compared with physics.api.restitution), and the other laws, calibrated to the same eps, appear."""

from __future__ import annotations

import math
from urllib.parse import parse_qsl, urlsplit

import numpy as np
import pytest

import physics
from physics import calibration, laws
from physics.geometry import target_geometry
from explorer.serving import CURVE_JS, SET_LAW_JS, wait_for_curves

pytestmark = pytest.mark.ui

SET_OVERLAY = """() => { for (const m of Bokeh.documents[0].all_models) {
  if (m.type === 'Checkbox' && String(m.label).startsWith('overlay the other laws')) { m.active = true; return true; } }
  return false; }"""
BASE_LAW = """() => { const b = Bokeh.documents[0].get_model_by_name('curve_base').data;
  return b.shift && b.shift.length ? JSON.parse(b.shift[0]).law : null; }"""
OVERLAY_JS = """(name) => { const doc = Bokeh.documents[0]; const r = doc.get_model_by_name('overlay_line_' + name);
  if (!r || !r.visible) return null; const d = r.data_source.data; return {v: Array.from(d.v), eps: Array.from(d.eps)}; }"""
MCC = dict(E=6e9, nu=0.3, rho=1560.0)


def _query(page) -> dict:
    return dict(parse_qsl(urlsplit(page.url).query))


def test_choosing_a_law_draws_its_curves_and_the_overlay_shows_the_others(app_page, server_url):
    app_page.goto(server_url)
    before = wait_for_curves(app_page)
    assert app_page.evaluate(SET_LAW_JS, "velocity")
    app_page.wait_for_function(f"() => ({BASE_LAW})() === 'velocity'")
    app_page.get_by_text("Table II for LAMMPS velocity").wait_for()
    app_page.wait_for_function("() => new URLSearchParams(location.search).get('damping') === 'velocity'")
    q = _query(app_page)
    st = dict(E=float(q["E"]), nu=float(q["nu"]), rho=float(q["rho"]), d=float(q["d"]), target=q["target"])
    eta0, v_traced = float(q["eta0"]), float(q["v"])
    cur = app_page.evaluate(CURVE_JS)
    v, eps = np.array(cur["v"]), np.array(cur["eps"])
    assert not np.array_equal(eps, before["eps"])
    pick = np.flatnonzero((v > 1e-6) & (v < 1e3))[::25]
    ref = physics.restitution(v[pick], damping="velocity", eta0=eta0, **st)
    np.testing.assert_allclose(eps[pick], ref, rtol=1e-8)
    # the law's parameter control (its unit from the registry) replaced D's
    app_page.get_by_text("\u03b7\u2080 [kg/s]").wait_for()
    # the overlay: every other law, calibrated to the velocity law's eps at the traced (v, d)
    assert app_page.evaluate(SET_OVERLAY)
    app_page.wait_for_function(f"() => {{ const c = ({OVERLAY_JS})('hkk'); return c && c.v.length > 50; }}")
    app_page.get_by_text("Table III for every law").wait_for()
    g = target_geometry(st["target"], d=st["d"], E=st["E"], nu=st["nu"], rho=st["rho"])
    eps_sel = float(physics.restitution([v_traced], damping="velocity", eta0=eta0, **st)[0])
    D = calibration.calibrate("hkk", eps_sel, g, v_traced).values["D"]
    hk = app_page.evaluate(OVERLAY_JS, "hkk")
    hv, he = np.array(hk["v"]), np.array(hk["eps"])
    sel = np.flatnonzero((hv > 1e-6) & (hv < 1e3))[::40]
    np.testing.assert_allclose(he[sel], physics.restitution(hv[sel], D=D, **st), rtol=1e-8)
    for name in laws.LAWS:
        if name != "velocity" and name != "hkk":
            try:
                calibration.calibrate(name, eps_sel, g, v_traced)
            except ValueError:
                continue  # a law that cannot reach this eps is listed in the table, not drawn
            app_page.wait_for_function(f"() => ({OVERLAY_JS})({name!r}) !== null")
    assert app_page.evaluate(OVERLAY_JS, "velocity") is None  # the selected law is the drawn curve
    # added to a plot already shown, above the current curve and its legend: on the overlay canvas with them
    assert app_page.evaluate("""() => { const d = Bokeh.documents[0]; return ['overlay_line_hkk', 'overlay_legend',
      'eps_curve'].map((n) => d.get_model_by_name(n).level); }""") == ["overlay"] * 3
    body = app_page.locator(".overlay-table table").inner_text()
    assert "nan" not in body.lower() and "HKK" in body and math.isfinite(eps_sel)
    assert app_page.errors == []


def test_a_flat_law_says_it_is_recomputed_and_a_drag_moves_nothing(app_page, server_url):
    app_page.goto(server_url + "?damping=prescribed&eps0=0.6")
    wait_for_curves(app_page)
    app_page.wait_for_function(f"() => ({BASE_LAW})() === 'prescribed'")
    app_page.get_by_text("do not rescale by a shift").wait_for()
    before = app_page.evaluate(CURVE_JS)
    # a drag of E (value only): a flat law's curves are recomputed on release, not shifted
    sid = app_page.evaluate("""() => { for (const m of Bokeh.documents[0].all_models) {
      if (m.type === 'Slider' && String(m.title).startsWith('E [')) return m.id; } return null; }""")
    app_page.evaluate("(id) => { const m = Bokeh.documents[0].get_model_by_id(id); m.value = m.value + 1; }", sid)
    during = app_page.evaluate(CURVE_JS)
    assert during["v"] == before["v"] and during["tau"] == before["tau"]
    eps = float(physics.restitution([1.0], damping="prescribed", eps0=0.6, **MCC, d=1e-4, target="free-sphere")[0])
    np.testing.assert_allclose(before["eps"], eps, rtol=1e-8)
    assert app_page.errors == []
