"""The size map's numbers: the backend's eps on the grid, constant-eps lines that are constant, Fig. 5b cuts."""

from __future__ import annotations

import numpy as np
import pytest

import physics
from explorer.size_map import FIG5B_DIAMETERS, LEVELS, SizeMap, constant_eps_line, map_data
from explorer.state import DashboardState
from physics.experiment import size_curves


def test_map_is_the_backends_eps_and_lines_are_constant_eps():
    st = DashboardState(target="plane", criterion="force")
    v, d, eps = map_data(st)
    j, i = 40, 70
    assert eps[j, i] == pytest.approx(float(physics.restitution([v[i]], target="plane", E=st.E, nu=st.nu,
                                                                rho=st.rho, d=d[j], D=st.D, method="direct")[0]),
                                      rel=1e-8)
    for level in LEVELS:
        line = constant_eps_line(st, level)
        assert line is not None
        lv, ld = line
        got = [float(physics.restitution([a], target="plane", E=st.E, nu=st.nu, rho=st.rho, d=b, D=st.D)[0])
               for a, b in zip(lv[::9], ld[::9])]
        np.testing.assert_allclose(got, level, rtol=1e-7)
        assert np.allclose(np.diff(np.log(ld)) / np.diff(np.log(lv)), 0.2)  # d ~ v^(1/5): Table II


def test_fig5b_curves_are_horizontal_cuts():
    st = DashboardState(target="plane", E=6e9, nu=0.3, rho=1560.0, D=12000.0)
    v = np.geomspace(1e-3, 10, 7)
    fig5 = size_curves(v, diameters=FIG5B_DIAMETERS, E=6e9, nu=0.3, rho=1560.0, D=12000.0, gravity=False)
    for x, row in zip(FIG5B_DIAMETERS, fig5.eps_no_gravity):
        cut = physics.restitution(v, target=st.target, E=st.E, nu=st.nu, rho=st.rho, d=x, D=st.D)
        np.testing.assert_array_equal(cut, row)


def test_tap_sets_d_and_v_and_the_plot_is_built_only_when_opened():
    st = DashboardState()
    m = SizeMap(st)
    assert m.pane is None
    m._on_tap(x=0.0123456, y=4.5678e-4)
    assert st.v == 0.01235 and st.d == 0.0004568
    m._on_tap(x=5e3, y=1e-3)  # off the map: ignored
    assert st.v == 0.01235
    m.panel.collapsed = False
    assert m.pane is not None
