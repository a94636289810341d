"""The "Use in a DEM code" card in a real browser: its lines are what ``physics.dem`` prints for the state."""

from __future__ import annotations

import pytest

from explorer.dem_card import DEM_TOL
from explorer.serving import wait_for_curves
from explorer.state import DashboardState
from physics.dem import dem_run

pytestmark = pytest.mark.ui

# Panel renders widgets inside shadow roots: walk them for the card's text area
CODE_JS = """() => { const out = []; const walk = (n) => { if (n.shadowRoot) {
  n.shadowRoot.querySelectorAll('textarea').forEach(t => out.push(t.value));
  n.shadowRoot.querySelectorAll('*').forEach(walk); } };
  document.querySelectorAll('*').forEach(walk);
  return out.find(v => v.includes('hertz/material')) || null; }"""


def _expected(d):
    st = DashboardState()
    return dem_run(engine="lammps", target=st.target, E=st.E, nu=st.nu, rho=st.rho, d=d, D=st.D, v_at=st.v,
                   tol=DEM_TOL, criterion=st.criterion).lines


@pytest.mark.parametrize("d", [2e-3, pytest.param(5e-4, marks=pytest.mark.exhaustive)])
def test_dem_card_lines_follow_the_linked_diameter(app_page, server_url, d):
    want = _expected(d)
    assert want != _expected(1e-3)  # the coefficient D/m_eff and the step depend on d
    app_page.goto(f"{server_url}?d={d:g}")
    wait_for_curves(app_page)
    header = app_page.get_by_text("Use in a DEM code", exact=False).first
    header.scroll_into_view_if_needed()
    header.click()  # collapsed until opened: it computes only while open
    app_page.wait_for_function(f"(w) => ({CODE_JS})() === w", arg=want, timeout=60_000)
    assert "pair_style granular" in want or "fix wall" in want
    assert app_page.errors == [] and app_page.foreign == []
