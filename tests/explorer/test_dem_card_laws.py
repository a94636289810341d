"""The DEM card follows the selected damping law (explorer.dem_card on physics.dem)."""

from __future__ import annotations

import re

import pytest

import physics
from explorer.dem_card import DemCard
from explorer.state import DashboardState
from physics import laws
from physics.dem import lammps_laws


def _card(**kw):
    st = DashboardState(d=1e-3, D=5000.0, target="plane", v=1.0, **kw)
    card = DemCard(st)
    card.panel.collapsed = False
    return st, card


@pytest.mark.parametrize("law, value", [("tsuji", {"eps0": 0.35}), ("coeff_restitution", {"eps0": 0.8}),
                                        ("velocity", {"eta0": 2e-4}), ("mass_velocity", {"eta0": 3e4})])
def test_a_lammps_law_gets_its_own_model_and_its_own_parameter_back(law, value):
    st, card = _card(damping=law, **value)
    assert not card.message.visible, card.message.object
    run = card.run
    (name, x), = value.items()
    assert run.damping == law and run.coeff_name == name
    assert run.coeff == pytest.approx(x, rel=1e-8)  # the calibration to the law's own eps finds it back
    assert f"damping {law} " in card.code.value
    # the model's eps at the traced v is the selected law's, and the printed coefficient is the run's
    eps = physics.collide([1.0], E=st.E, nu=st.nu, rho=st.rho, d=1e-3, target="plane", **st.law_kw()).eps[0]
    assert run.eps == pytest.approx(eps, rel=1e-9)
    assert re.search(rf"{name} = [0-9.]+", card.summary.object)


def test_hkk_is_lammps_viscoelastic_with_d_and_a_law_without_a_lammps_model_is_named():
    st, card = _card()
    assert card.run.damping == "viscoelastic" and not card.run.calibrated and "D = 5000 Pa s" in card.summary.object
    lines = card.code.value
    non_lammps = [n for n in laws.names() if n != laws.DEFAULT and n not in lammps_laws()]
    assert non_lammps, "the registry has a law with no LAMMPS model (eq. 6)"
    st.damping = non_lammps[0]
    assert card.message.visible and "is not a LAMMPS damping model" in card.message.object
    assert laws.get(non_lammps[0]).label.split(" ")[0] in card.message.object
    assert card.code.value == lines  # the last good lines stay
    st.damping = "tsuji"
    assert not card.message.visible and "damping tsuji" in card.code.value
