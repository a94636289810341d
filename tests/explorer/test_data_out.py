"""The dashboard's data downloads and its "Use in a DEM code" card, without a browser.

Reference numbers come from the backend (:mod:`explorer.store`, :mod:`physics.dem`), never from the views.
"""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest

from explorer import store
from explorer.app import create_app
from explorer.dem_card import DemCard
from explorer.downloads import DataDownloads
from explorer.state import DashboardState
from physics.dem import damping_coefficient, dem_run


def _rows(text):
    return [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")]


def test_csv_downloads_are_the_backends_numbers():
    st = DashboardState(d=1e-3, D=5000.0, target="plane", v=0.7)
    dl = DataDownloads(st)
    by = {b.filename: b for b in dl.buttons}
    curves = _rows(by["hkk-curves.csv"].callback().read())
    ref = store.curves(**st.physical(), criterion=st.criterion)
    assert curves[0][:3] == ["v [m/s]", "eps [-]", "tau [s]"]
    got = np.array(curves[1:], float)
    np.testing.assert_array_equal(got[:, 0], ref.v)  # full precision: the same floats
    np.testing.assert_array_equal(got[:, 1], ref.eps)
    np.testing.assert_array_equal(got[:, 2], ref.tau)
    pt = store.point(**st.physical(), criterion=st.criterion, v=0.7)
    assert [float(x) for x in _rows(by["hkk-readout.csv"].callback().read())[1]] == [
        pt.v, pt.beta, pt.eps, pt.tau, pt.delta_max]
    tr = _rows(by["hkk-trace.csv"].callback().read())
    ref_tr = store.trace(**st.physical(), criterion=st.criterion, v=0.7)
    np.testing.assert_array_equal(np.array(tr[1:], float)[:, 2], ref_tr.delta)
    js = json.loads(by["hkk-data.json"].callback().read())
    assert js["parameters"]["d"] == 1e-3 and js["curves"]["eps [-]"] == ref.eps.tolist()
    st.d = 2e-3  # the next click gives the new state
    assert np.array(_rows(by["hkk-curves.csv"].callback().read())[1:], float)[0, 0] != got[0, 0]


def test_dem_card_follows_the_state():
    st = DashboardState(d=1e-3, D=5000.0, target="plane", v=1.0)
    card = DemCard(st)
    assert card.computed == 0  # closed: nothing computed
    card.panel.collapsed = False
    ref = dem_run(target="plane", E=st.E, nu=st.nu, rho=st.rho, d=1e-3, D=5000.0, v_at=1.0, tol=1e-3)
    assert card.code.value == ref.lines and "fix wall all wall/gran granular hertz/material" in card.code.value
    st.d = 2e-3
    assert f"{damping_coefficient(target='plane', E=st.E, nu=st.nu, rho=st.rho, d=2e-3, D=5000.0):.10g}" in card.code.value
    st.target = "free-sphere"
    assert "pair_style granular" in card.code.value and "d^-3" in card.summary.object
    lines = card.code.value
    st.target = "free-cylinder"  # no DEM counterpart: a message, the last good lines stay
    assert card.message.visible and "no DEM counterpart" in card.message.object and card.code.value == lines
    card.engine.value = "liggghts"
    st.target = "plane"
    assert "model hertz/stiffness" in card.code.value and not card.message.visible


def test_the_app_holds_both_cards():
    root = create_app(DashboardState())
    names = {getattr(o, "name", "") for o in root.select()}
    assert {"data_out", "dem_card"} <= names
    assert root.dem_card.panel.collapsed and root.dem_card.computed == 0
