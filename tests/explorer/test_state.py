"""Dashboard state (explorer.state) and the presets (explorer.presets), without a browser: the
default is the paper's MCC collision, every parameter has bounds, a description and a URL name, typed
entries outside the range are refused with a message naming the parameter, and no NaN is formatted."""

from __future__ import annotations

import pytest

import physics
from physics.api import Collision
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
