"""Dashboard state, store and client-side JS, without a browser.

Reference values: Table II's rule for ``E x alpha`` (``s = alpha^3``, ``u = 1/alpha``, derived in
:mod:`physics.scaling`), the backend's :func:`physics.scaling.shift`, and the preset table.
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess

import numpy as np
import pytest

import physics
from physics import scaling
from physics.api import Collision, Material
from explorer import clientside, store
from explorer.presets import PRESETS
from explorer.state import URL_PARAMETERS, DashboardState, format_si, parse_entry


def test_default_state_is_the_papers_mcc():
    st = DashboardState()
    assert (st.E, st.nu, st.rho, st.D, st.d, st.target, st.v) == (6e9, 0.3, 1560.0, 12000.0, 1e-4, "free-sphere", 2e-6)
    assert st.criterion == "force" and st.gamma == 0.0 and not st.gravity
    assert st.collision() == Collision(physics.MCC, d=1e-4, target="free-sphere")


def test_every_log_parameter_has_bounds_and_doc():
    st = DashboardState()
    for name in ("E", "D", "d", "rho", "nu", "gamma", "v"):
        p = st.param[name]
        lo, hi = p.bounds
        assert lo < getattr(st, name) <= hi or (name == "gamma" and getattr(st, name) == lo)
        assert p.doc and len(p.doc) > 10
    assert set(st.param.target.objects) == set(physics.TARGETS)
    assert set(st.param.criterion.objects) == set(physics.CRITERIA)


def test_url_names_are_the_documented_names():
    assert {"E", "D", "d", "rho", "nu", "gamma", "target", "criterion", "v"} <= set(URL_PARAMETERS)


@pytest.mark.parametrize("text,ok", [("6e10", True), ("1e13", False), ("0", False), ("nan", False),
                                     ("abc", False), (" 2.5e9 ", True), ("inf", False)])
def test_typed_entry_is_refused_out_of_range_with_named_message(text, ok):
    st = DashboardState()
    x, msg = parse_entry(st, "E", text)
    if ok:
        assert x == float(text) and msg == ""
    else:
        assert x is None and msg.startswith("E = ") and "valid range: [1e6, 1e12] Pa" in msg


def test_presets_set_everything_and_cite_a_source():
    st = DashboardState()
    for key, p in PRESETS.items():
        st.E = 1e7
        st.apply_preset(key)
        assert (st.E, st.nu, st.rho, st.D, st.d, st.target) == (p.E, p.nu, p.rho, p.D, p.d, p.target)
        assert p.source and p.D_source
        if key != "mcc":
            assert "illustrative D" in p.D_source  # no invented citation for a damping constant
        st.reference()  # valid for the backend
    st.apply_preset("mcc")
    st.E = 2e10
    st.reset()
    assert st.E == 6e9


def test_format_never_shows_nan():
    assert format_si(float("nan")) == "\u2014" and format_si(float("inf")) == "\u2014"
    assert format_si(6e9) == "6e9" and format_si(12000.0) == "12000" and format_si(1e-4) == "1e-4"


def test_canonical_grid_covers_beta_from_1e_minus_3_to_100():
    """The canonical velocities of the MCC preset span beta = 1e-3 ... 100 (through the backend's beta)."""
    b = store.canonical_collision().group(np.array(store.CANONICAL_V))
    np.testing.assert_allclose(b, [1e-3, 1e2], rtol=1e-9)


def test_store_E_x10_shifts_every_point_by_1000_table_II():
    p = {k: v for k, v in PRESETS["mcc"].parameters().items() if k != "v"}
    base = store.curves(**p)
    new = store.curves(**{**p, "E": 10 * p["E"]})
    np.testing.assert_allclose(new.v / base.v, 10.0**3, rtol=1e-12)  # Table II: s = alpha^3
    np.testing.assert_allclose(new.eps, base.eps, rtol=1e-9)
    np.testing.assert_allclose(new.tau / base.tau, 0.1, rtol=1e-9)  # u = 1/alpha
    assert np.all(np.isfinite(base.eps)) and np.all((base.eps > 0) & (base.eps <= 1))
    assert np.all(np.isfinite(base.tau_el)) and np.all(base.tau_el > 0)


def _random_params(rng):
    return dict(E=10 ** rng.uniform(7, 11), nu=rng.uniform(0, 0.49), rho=10 ** rng.uniform(2, 4),
                D=10 ** rng.uniform(0, 6), d=10 ** rng.uniform(-6, -1), target=str(rng.choice(list(physics.TARGETS))))


@pytest.mark.skipif(shutil.which("node") is None, reason="node not installed")
def test_browser_shift_factors_equal_the_backend_shift():
    """explorer.clientside's JS gives the same (s, u) as physics.scaling.shift for random pairs."""
    rng = np.random.default_rng(5)
    pairs = [(_random_params(rng), _random_params(rng)) for _ in range(40)]
    js = clientside.shift_factors_js(store.target_factors()) + (
        f"const pairs = {json.dumps(pairs)};\n"
        "console.log(JSON.stringify(pairs.map(p => hkk_shift(p[0], p[1], GT))));")
    out = json.loads(subprocess.run(["node", "-e", js], capture_output=True, text=True, check=True, timeout=30).stdout)
    for (a, b), (s, u) in zip(pairs, out):
        col = lambda p: Collision(Material(E=p["E"], nu=p["nu"], rho=p["rho"], D=p["D"]), d=p["d"], target=p["target"])
        ref = scaling.shift(col(a), col(b))
        assert math.isclose(s, ref.v_factor, rel_tol=1e-9) and math.isclose(u, ref.tau_factor, rel_tol=1e-9)


def test_dashboard_builds_and_follows_state_without_browser():
    from explorer.app import create_app

    root = create_app()
    dash = root.dashboard
    v0 = np.array(dash.src.data["v"])
    dash.state.E = 6e10
    np.testing.assert_allclose(np.array(dash.src.data["v"]) / v0, 1e3, rtol=1e-12)
    assert "E x10: eps(v) right by 1000" in dash.rule.object
    dash.state.v = 0.01
    assert dash.marker_src.data["v"] == [0.01]
    assert "nan" not in dash.readout.object.lower()
    dash.preset.value = "glass"  # batched update of every parameter
    g = PRESETS["glass"]
    assert (dash.state.E, dash.state.target) == (g.E, g.target) and "no change" in dash.rule.object
    np.testing.assert_allclose(dash.ref_src.data["v"], dash.src.data["v"])
    dash.state.param.update(E=2 * g.E, d=2 * g.d)  # Table II: s = 2^3 * 2^5, u = 1/2
    s = np.array(dash.src.data["v"]) / np.array(dash.ref_src.data["v"])
    np.testing.assert_allclose(s, 2.0**8, rtol=1e-12)


def test_backend_error_keeps_last_good_view_and_shows_message(monkeypatch):
    from explorer.app import create_app

    dash = create_app().dashboard
    before = dict(dash.src.data)

    def boom(**kw):
        raise RuntimeError("backend exploded")

    monkeypatch.setattr(store, "curves", boom)
    dash.state.E = 6e10
    assert dash.alert.visible and "backend exploded" in dash.alert.object
    assert dash.src.data["v"] is before["v"]
    monkeypatch.undo()
    dash.state.E = 7e10
    assert not dash.alert.visible


def test_cohesion_and_gravity_say_when_they_are_on():
    from explorer.app import create_app

    dash = create_app().dashboard
    assert "Cohesion is <b>not active</b>" in dash.physics_notes.object  # gamma = 0
    assert "Gravity" not in dash.physics_notes.object
    dash.state.gamma = 0.05
    assert "Cohesion is <b>on</b> (\u03b3 = 0.05 J/m\u00b2)" in dash.physics_notes.object
    dash.state.gravity = True
    assert "Gravity is <b>on</b>" in dash.physics_notes.object


def test_typed_entry_widget_refuses_and_keeps_state():
    from explorer.app import create_app

    dash = create_app().dashboard
    c = dash.controls["E"]
    c.text.value = "1e13"
    assert c.error.visible and "out of range" in c.error.object and dash.state.E == 6e9
    c.text.value = "6e10"
    assert not c.error.visible and dash.state.E == 6e10 and c.slider.value == pytest.approx(math.log10(6e10))


def test_cli_refuses_bad_arguments_with_exit_code_2(capsys):
    from explorer.cli import main

    with pytest.raises(SystemExit) as e:
        main(["nope"])
    assert e.value.code == 2
    assert main(["serve", "--port", "70000"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("explorer serve: error: port = 70000 is out of range")


def test_tau_axis_range_fits_the_visible_curves_padded():
    from explorer.views import tau_axis_range

    v = np.array([1e-9, 1e-3, 1.0, 1e5])
    tau = np.array([1.0, 2e-6, 1e-6, 9.0])  # outside the window: ignored
    el = np.array([np.nan, 3e-6, np.inf, 1.0])
    assert tau_axis_range(v, tau, el) == pytest.approx((1e-6 / 3, 3e-6 * 3))
    assert tau_axis_range(v[[0, 3]], tau[[0, 3]], el[[0, 3]]) is None
    # kept while the curves are inside and fill half its decades; refitted otherwise
    assert tau_axis_range(v, tau, el, current=(1e-7, 3e-5)) == (1e-7, 3e-5)  # fit: 1.43 of 2.48 decades
    assert tau_axis_range(v, tau, el, current=(1e-8, 1e-3)) == pytest.approx((1e-6 / 3, 9e-6))  # too wide
    assert tau_axis_range(v, tau, el, current=(1.5e-6, 1e-4)) == pytest.approx((1e-6 / 3, 9e-6))  # outside
