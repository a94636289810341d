"""A damping law registered in a test appears in the API, the CLI, the tables' builder and the dashboard,
with no other file changing; and no module branches on law names outside the registry."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import physics
from physics import api, data, laws, master

ROOT = Path(__file__).resolve().parents[2]
MCC = dict(E=6e9, nu=0.3, rho=1560.0)

# alpha = 3/4: the group grows as v^(2/5) (a pure shift), t = s^4 makes the first touch analytic
TOY_FORM = laws.ReducedForm("toyd", 0.75, table="toyd_tables", table_max=(("force", 10.0), ("overlap", 1.0)))
TOY = laws.DampingLaw(
    "toyd", "toy law (eta0 m_eff delta^3/4)", "a test of the registry", TOY_FORM,
    (laws.Parameter("eta0", "1/(m^0.75 s)", 0.0, math.inf, "toy coefficient per unit effective mass"),),
    lambda g, p: p["eta0"] * g.m_eff,
    doc="F_dis = eta0 m_eff delta^(3/4) ddelta",
)


@pytest.fixture
def toy(tmp_path, monkeypatch):
    """The toy law registered, its master table built small (8 knots per decade) into a cache of its own."""
    monkeypatch.setenv(data.CACHE_ENV, str(tmp_path))
    monkeypatch.setattr(master, "KNOTS_PER_DECADE", 8)
    laws.register(TOY)
    try:
        yield TOY
    finally:
        laws.unregister(TOY.name)
        master.form_table.cache_clear()
        master.form_spec.cache_clear()


def test_a_toy_law_appears_in_the_api_cli_tables_and_dashboard(toy, tmp_path):
    from explorer import clientside, law_caption, law_store
    from explorer.state import DashboardState, read_link
    from explorer.views import Dashboard
    from physics.cli import build_parser
    from physics.integrate import solve_reduced

    # the API: the law is a damping of collide/restitution
    assert "toyd" in api.DAMPINGS
    v = np.array([0.01, 1.0])
    eps = physics.restitution(v, target="plane", d=1e-3, damping="toyd", eta0=3e4, method="direct", **MCC)
    assert np.all((eps > 0) & (eps < 1)) and eps[0] > eps[1]  # group ~ v^(2/5): less bounce when faster
    # the CLI offers it
    args = build_parser().parse_args(["restitution", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-3",
                                      "--v", "1", "--damping", "toyd", "--eta0", "3e4"])
    assert args.damping == "toyd"
    # the tables' builder: a tiny table for it, built and read back, agrees with direct integration
    path = data.build(data.spec("toyd_tables"), tmp_path, progress=None)
    tab = master.load_form("toyd", tmp_path)
    assert path.exists() and tab.meta["form"] == "toyd"
    b = np.array([1e-3, 0.2, 5.0])
    e_tab = tab.lookup(b, "force")[0]
    np.testing.assert_allclose(e_tab, [solve_reduced(float(x), law="toyd").eps for x in b], rtol=2e-4)
    # the dashboard: the selector lists it, a link may ask for it, its curves are the API's
    state = DashboardState()
    assert "toyd" in state.param.damping.objects
    assert read_link("?damping=toyd").values == {"damping": "toyd"}
    dash = Dashboard(state)
    assert dash.laws.select.options[TOY.label] == "toyd"
    dash.laws.switch("toyd")  # calibrated to HKK's eps at the traced point
    assert state.damping == "toyd" and state.eta0 > 0
    vv = np.asarray(dash.src.data["v"])
    pick = np.flatnonzero((vv > 1e-6) & (vv < 1e3))[::40]
    ref = physics.restitution(vv[pick], target=state.target, d=state.d, damping="toyd", eta0=state.eta0, **MCC)
    np.testing.assert_allclose(np.asarray(dash.src.data["eps"])[pick], ref, rtol=2e-4)  # the small table's accuracy
    assert dash.controls["eta0"].panel.visible and not dash.controls["D"].panel.visible
    assert "1/(m^0.75 s)" in dash.controls["eta0"].slider.label
    # its Table II caption and its in-browser rescale come from its registry exponents
    ex = toy.exponents()
    assert ex["v"] == pytest.approx(0.4)
    assert law_caption.shift_rows("toyd") == [(q, law_caption.power(-ex[q] / ex["v"])) for q in ("E", "eta0", "d", "rho")]
    assert "Table II for toy law" in dash.rule.object
    assert clientside.shift_exponents("toyd")["ev"] == pytest.approx(0.4)
    # and the overlay of a selected HKK lists it, calibrated to the same eps
    ov = law_store.overlay(damping="hkk", criterion="force", E=6e9, nu=0.3, rho=1560.0, d=1e-4,
                           target="free-sphere", values={"D": 12000.0}, v=2e-6)
    toy_row = next(o for o in ov.others if o.name == "toyd")
    got = physics.restitution([2e-6], target="free-sphere", d=1e-4, damping="toyd", eta0=toy_row.value, **MCC)[0]
    assert got == pytest.approx(ov.eps, rel=1e-4)


def test_the_toy_law_is_gone_after_unregistering():
    from explorer.state import DashboardState, read_link

    assert "toyd" not in laws.LAWS and "toyd" not in DashboardState().param.damping.objects
    assert read_link("?damping=toyd").refused


# a comparison, membership test or choices tuple with a law's name as a string literal
_BRANCH = re.compile(r"""(==|!=|\bin)\s*\(?\s*["'](hkk|prescribed)["']|["'](hkk|prescribed)["']\s*(==|!=)"""
                     r"""|choices\s*=\s*\(\s*["']hkk""")


def test_no_module_branches_on_a_law_name():
    bad = []
    for folder in ("physics", "explorer"):
        for p in (ROOT / folder).rglob("*.py"):
            if p.name == "laws.py" and p.parent.name == "physics":
                continue
            for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1):
                if _BRANCH.search(line):
                    bad.append(f"{p.relative_to(ROOT)}:{i}: {line.strip()}")
    assert not bad, "\n".join(bad)


def test_the_branch_check_can_fail():
    assert _BRANCH.search('if damping == "hkk":') and _BRANCH.search("if 'prescribed' != law:")
    assert not _BRANCH.search("damping=laws.DEFAULT")
