"""The dashboard's damping laws without a browser: every law's curves, the selector, the overlay and its
Table III readout, the Table II caption and the browser's rescale from the registry."""

from __future__ import annotations

import html
import json
import math
import shutil
import subprocess

import numpy as np
import pytest

import physics
from physics import laws, scaling
from physics.api import Collision, Material
from explorer import clientside, law_caption, law_store
from explorer.state import DashboardState, read_link

MCC = dict(E=6e9, nu=0.3, rho=1560.0)
KW = dict(E=6e9, nu=0.3, rho=1560.0, d=1e-4, target="free-sphere")
#: One parameter value per law, of the right size for the MCC sphere above.
VALUES = {"hkk": {"D": 12000.0}, "prescribed": {"eps0": 0.5}, "velocity": {"eta0": 9e-5},
          "mass_velocity": {"eta0": 2e5}, "viscoelastic": {"eta0": 3e13}, "tsuji": {"eps0": 0.5},
          "coeff_restitution": {"eps0": 0.5}}


def _api(name, values, v, criterion="force", **kw):
    vals = dict(values)
    D = vals.pop("D", 0.0)
    return physics.collide(np.asarray(v, float), D=D, damping=name, criterion=criterion, **{**KW, **kw}, **vals)


@pytest.mark.parametrize("name", list(VALUES))
@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_every_law_s_curves_are_the_api_s(name, criterion):
    cv = law_store.curves(damping=name, criterion=criterion, values=VALUES[name], **KW)
    pick = np.linspace(0, cv.v.size - 1, 7).astype(int)
    r = _api(name, VALUES[name], cv.v[pick], criterion)
    np.testing.assert_allclose(cv.eps[pick], r.eps, rtol=1e-8)
    np.testing.assert_allclose(cv.tau[pick], r.tau, rtol=1e-8)
    np.testing.assert_allclose(cv.beta[pick], r.group, rtol=1e-12)
    assert np.all(np.diff(cv.v) > 0) and np.all(np.isfinite(cv.eps))


def test_a_law_s_grid_keeps_each_point_s_group_under_a_shift():
    # the browser moves every point by s along v: the server's recomputed grid has the same groups
    a = law_store.curves(damping="velocity", criterion="force", values={"eta0": 1e-4}, **KW)
    b = law_store.curves(damping="velocity", criterion="force", values={"eta0": 3e-4}, **KW)
    np.testing.assert_array_equal(np.sort(a.beta), np.sort(b.beta))
    sh = scaling.shift(Collision(Material(**MCC), d=1e-4, target="free-sphere", damping="velocity", eta0=1e-4),
                       Collision(Material(**MCC), d=1e-4, target="free-sphere", damping="velocity", eta0=3e-4))
    np.testing.assert_allclose(b.v / a.v, sh.v_factor, rtol=1e-10)
    np.testing.assert_allclose(b.tau / a.tau, sh.tau_factor, rtol=1e-8)


def _random(rng, name):
    p = laws.get(name).params[0]
    return dict(E=10 ** rng.uniform(7, 11), nu=rng.uniform(0, 0.49), rho=10 ** rng.uniform(2, 4),
                d=10 ** rng.uniform(-6, -1), target=str(rng.choice(list(physics.TARGETS))),
                P=10 ** rng.uniform(-3, 3) * VALUES[name][p.name])


@pytest.mark.skipif(shutil.which("node") is None, reason="node not installed")
def test_the_browser_shift_of_every_law_equals_the_backend_shift():
    rng = np.random.default_rng(11)
    names = [n for n, lw in laws.LAWS.items() if lw.pure_shift]
    cases = [(n, _random(rng, n), _random(rng, n)) for n in names for _ in range(12)]
    X = {n: clientside.shift_exponents(n) for n in names}
    js = clientside.shift_factors_js() + (
        f"const cases = {json.dumps(cases)}; const XS = {json.dumps(X)};\n"
        "console.log(JSON.stringify(cases.map(c => law_shift(c[1], c[2], XS[c[0]]))));")
    out = json.loads(subprocess.run(["node", "-e", js], capture_output=True, text=True, check=True, timeout=30).stdout)

    def col(name, p):
        pn = laws.get(name).params[0].name
        extra = {} if pn == "D" else {pn: p["P"]}
        return Collision(Material(E=p["E"], nu=p["nu"], rho=p["rho"], D=p["P"] if pn == "D" else 0.0), d=p["d"],
                         target=p["target"], damping=name, **extra)

    for (name, a, b), (s, u) in zip(cases, out):
        ref = scaling.shift(col(name, a), col(name, b))
        assert math.isclose(s, ref.v_factor, rel_tol=1e-9), name
        assert math.isclose(u, ref.tau_factor, rel_tol=1e-9), name


def test_the_table_ii_caption_is_the_registry_s():
    # HKK: Table II's printed rows
    assert law_caption.shift_rows("hkk") == [("E", "3"), ("D", "\u22125"), ("d", "5"), ("rho", "2")]
    for name, law in laws.LAWS.items():
        text = law_caption.table_ii(name)
        if law.pure_shift:
            ex = law.exponents()
            assert f"a<sup>{law_caption.power(-ex['d'] / ex['v'])}</sup>" in text and "follow a drag" in text
        else:
            assert "do not rescale by a shift" in text and "recomputed" in text
            assert not law_caption.shift_rows(name)


def test_the_selector_switches_and_keeps_the_eps_at_the_traced_point():
    from explorer.views import Dashboard

    dash = Dashboard(DashboardState())
    st = dash.state
    assert list(dash.laws.select.options.values()) == list(laws.LAWS)  # registry order
    eps_hkk = dash.marker_src.data["eps"][0]
    assert json.loads(dash.base_src.data["shift"][0])["pure"] is True
    for name in ("velocity", "tsuji", "viscoelastic"):
        dash.laws.switch(name)
        assert st.damping == name
        assert dash.marker_src.data["eps"][0] == pytest.approx(eps_hkk, rel=1e-5)  # parameter kept to 6 figures
        p = laws.get(name).params[0]
        assert dash.controls[p.name].panel.visible
        assert all(not dash.controls[q].panel.visible for q in laws.PARAMETER_NAMES if q != p.name)
        shift = json.loads(dash.base_src.data["shift"][0])
        assert shift["pure"] is laws.get(name).pure_shift and shift["law"] == name
        assert law_caption.table_ii(name) == dash.rule.object
        r = _api(name, st.law_values(), [st.v])
        assert dash.marker_src.data["eps"][0] == pytest.approx(float(r.eps[0]), rel=1e-8)
        assert "nan" not in dash.readout.object.lower()
    assert dash.arrow_eps.data["x0"] == []  # no Table II arrow between the preset (HKK) and another law
    dash.laws.switch("hkk")
    assert st.damping == "hkk" and st.D == pytest.approx(12000.0, rel=1e-5)


def test_a_law_that_cannot_reach_the_eps_keeps_its_parameter_and_says_why():
    from explorer.views import Dashboard

    dash = Dashboard(DashboardState(v=1.0))  # HKK eps = 0.016 at 1 m/s: below what tsuji reaches
    before = dash.state.eps0
    dash.laws.switch("tsuji")
    assert dash.state.damping == "tsuji" and dash.state.eps0 == before
    assert "Not calibrated" in dash.laws.note.object and "out of range" in dash.laws.note.object


def test_the_overlay_draws_every_other_law_and_answers_table_iii():
    from explorer.views import Dashboard

    dash = Dashboard(DashboardState())
    ov = dash.overlay
    assert not ov.panel.visible and not ov.renderers and ov.legend is None  # off: nothing drawn, nothing added
    dash.state.overlay = True
    data = ov.data
    shown = [n for n, r in ov.renderers.items() if r.visible]
    assert "hkk" not in shown and set(shown) == {o.name for o in data.others if not o.message}
    assert len(ov.legend.items) == len(shown)
    for o in data.others:
        if o.message:
            continue
        # each calibrated law gives the selected law's eps at the traced point ...
        assert float(_api(o.name, {o.param: o.value}, [dash.state.v]).eps[0]) == pytest.approx(data.eps, rel=1e-7)
        # ... and its own prediction for a sphere ten times smaller (Table III's question)
        small = _api(o.name, {o.param: o.value}, [dash.state.v], d=dash.state.d * law_store.SIZE_RATIO)
        assert o.eps_small == pytest.approx(float(small.eps[0]), rel=1e-7)
        assert html.escape(o.label) in ov.table.object
    hkk_small = _api("hkk", {"D": dash.state.D}, [dash.state.v], d=dash.state.d / 10)
    assert data.eps_small == pytest.approx(float(hkk_small.eps[0]), rel=1e-9)
    dash.state.overlay = False
    assert not ov.panel.visible and not any(r.visible for r in ov.renderers.values())


def test_damping_links_are_read_one_parameter_at_a_time():
    r = read_link("?damping=velocity&eta0=2e-4&eps0=2")
    assert r.values == {"damping": "velocity", "eta0": 2e-4}
    assert len(r.refused) == 1 and r.refused[0].startswith("eps0 = 2 is out of range")
    r = read_link("?damping=nope")
    assert r.refused == (f"damping = 'nope' is not valid; valid values: {', '.join(laws.LAWS)}",)
    st = DashboardState(damping="tsuji", eps0=0.7)
    assert read_link(st.query()).values["damping"] == "tsuji" and read_link(st.query()).values["eps0"] == 0.7


def test_a_preset_or_reset_returns_to_the_preset_s_law():
    st = DashboardState(damping="velocity", eta0=1e-4)
    st.reset()
    assert st.damping == laws.DEFAULT and st.D == 12000.0
    st.damping = "tsuji"
    st.apply_preset("glass")
    assert st.damping == laws.DEFAULT


def test_beyond_a_law_s_master_table_nothing_integrates(monkeypatch):
    """Cost bound: an overlay or a readout never integrates where a master table ends (a dashpot's
    overlap creep near capture takes seconds, HKK's beyond its table minutes); only the flat laws,
    which have no master table, integrate (~10-20 ms each)."""
    from physics import integrate

    real = integrate.solve_reduced

    def guarded(group, *, law="hkk", form=None, **kw):
        f = laws.FORMS[form] if form else laws.get(law).form
        assert f.table is None, f"integrated the {f.name} form at b = {group:g}"
        return real(group, law=law, form=form, **kw)

    monkeypatch.setattr(integrate, "solve_reduced", guarded)
    for f in (law_store._overlay, law_store._point, law_store._trace):
        f.cache_clear()
    ov = law_store.overlay(damping="hkk", criterion="overlap", values={"D": 12000.0}, v=1.0, **KW)
    assert math.isfinite(ov.eps_small)  # HKK's d/10 group (b > 1e3) from the table's asymptote
    for o in ov.others:
        assert o.message or math.isfinite(o.eps_small) or "beyond its tables" in o.note
    with pytest.raises(ValueError, match=r"b = 497\.2 is out of range for damping = 'velocity' with criterion "
                                         r"= 'overlap'.*valid range: b <= 0\.5"):
        law_store.point(damping="velocity", criterion="overlap", values={"eta0": 1.0}, v=1.0, **KW)
    with pytest.raises(ValueError, match="out of range for damping = 'velocity'"):
        law_store.trace(damping="velocity", criterion="overlap", values={"eta0": 1.0}, v=1.0, **KW)
