"""The guided tour and the animation frames, without a browser.

References: Fig. 1's eps = 0.5 and Table III's input eps = 0.7 are checked with
:func:`physics.restitution` (direct integration); the drop velocity is ``sqrt(2 g H)`` with
``H = 100 d`` (Sec. IV B); frame geometry against Table I's fixed/free targets.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import physics
from explorer import animation, tour
from explorer.state import URL_PARAMETERS, DashboardState


def _eps(s):
    p = s.settings
    return float(physics.restitution([p["v"]], target=p["target"], E=p["E"], nu=p["nu"], rho=p["rho"], d=p["d"],
                                     D=p["D"], criterion=p["criterion"], method="direct")[0])


def test_one_step_per_figure_and_table_and_url_name():
    assert set(tour.STEP_KEYS) == {f"fig{i}" for i in range(1, 7)} | {"table1", "table2", "table3"}
    assert "tour" in URL_PARAMETERS and set(DashboardState.param.tour.objects) == {""} | set(tour.STEP_KEYS)


@pytest.mark.parametrize("key", tour.STEP_KEYS)
def test_step_settings_are_valid_dashboard_states(key):
    s = tour.step(key)
    st = DashboardState()
    tour.apply_step(st, key)  # raises if a value is outside a parameter's bounds
    for name, value in s.settings.items():
        assert getattr(st, name) == value
    st.param.update(**s.try_settings)
    assert s.caption and s.try_text and s.claims


def test_apply_step_keeps_named_parameters():
    st = DashboardState(E=6e10)
    tour.apply_step(st, "fig4", keep={"E"})
    assert st.E == 6e10 and st.target == "plane" and st.v == 4.43


def test_fig1_step_is_an_eps_half_collision():
    """Fig. 1 caption: eps = 0.5 (velocity rounded to 3 figures, so eps to ~1e-3)."""
    assert _eps(tour.step("fig1")) == pytest.approx(0.5, abs=2e-3)


def test_table3_step_is_a_100d_drop_with_eps_0_7():
    s = tour.step("table3").settings
    assert s["v"] == pytest.approx(math.sqrt(2 * 9.80665 * 100 * s["d"]), rel=2e-3)
    assert _eps(tour.step("table3")) == pytest.approx(0.7, abs=3e-3)
    t = tour.step("table3").try_settings
    assert t["d"] == pytest.approx(s["d"] / 100, rel=2e-3) and t["v"] == pytest.approx(s["v"] / 10, rel=2e-3)


def test_comparison_rows_come_from_the_reproduction_report():
    from physics import reproduce

    names = set(reproduce.claim_names())
    for key in tour.STEP_KEYS:
        assert set(tour.step(key).claims) <= names, key
    rows = tour.comparison("fig3")
    assert len(rows) == 3 and all(set(r) == {"claim", "source", "paper", "project", "status"} for r in rows)
    assert rows[2]["paper"] == "down by 10, right by 1000" and rows[2]["status"] == "reproduced"
    html = tour.comparison_html(rows)
    assert html.count("<tr>") == 4 and "reproduced" in html


def test_bad_step_is_refused():
    with pytest.raises(ValueError, match="tour = 'fig9' is not valid"):
        tour.step("fig9")


# --- animation frames ------------------------------------------------------------------------------

def _trace(target, v=0.1, d=1e-3):
    return physics.trace(v, target=target, E=6e9, nu=0.3, rho=1560.0, d=d, D=12000.0)


@pytest.mark.parametrize("x,m", [(0.5, 1.0), (1.0, 1.0), (3.0, 2.0), (49.0, 20.0), (50.0, 50.0), (7e4, 5e4)])
def test_magnification_is_a_round_number_not_above(x, m):
    assert animation.nice_magnification(x) == m


@pytest.mark.parametrize("target", list(physics.TARGETS))
def test_frames_draw_the_overlap_magnified_by_the_stated_factor(target):
    tr = _trace(target)
    fr = animation.animation_frames(tr, target, d=1e-3)
    r = fr.radius
    assert r == pytest.approx(0.5)  # d = 1 mm in mm
    # drawn overlap of the outlines = M * delta (in the display unit)
    gap_closed = (fr.x1 + r - fr.x2) if target in animation.FLAT_TARGETS else (2 * r - (fr.x2 - fr.x1))
    np.testing.assert_allclose(gap_closed, fr.rel, atol=1e-12)
    inside = (fr.t >= 0) & (fr.t <= tr.t[-1] / tr.time_unit)
    delta = np.interp(fr.t[inside], tr.t / tr.time_unit, tr.delta)
    np.testing.assert_allclose(fr.rel[inside], fr.magnification * delta / 1e-3, rtol=1e-9, atol=1e-12)
    assert 0.1 * 1.0 < fr.magnification * tr.delta.max() / 1e-3 <= animation.OVERLAP_DRAWN * 1.0 + 1e-12
    if target in animation.FREE_TARGETS:  # centre-of-mass frame: equal masses move symmetrically
        np.testing.assert_allclose(np.diff(fr.x1), -np.diff(fr.x2), atol=1e-12)
    else:  # fixed target: only the sphere moves
        assert np.ptp(fr.x2) == 0 and np.ptp(fr.x1) > 0
    # before first touch the gap closes at the impact speed: d(delta)/dt = v T = L
    pre = fr.t < 0
    slope = np.polyfit(fr.t[pre], fr.rel[pre], 1)[0]
    assert slope == pytest.approx(fr.magnification * 0.1 * tr.time_unit / 1e-3, rel=1e-3)
    assert fr.t_end == pytest.approx(tr.t_end / tr.time_unit) and 0 < fr.delta_end_rel < 1


def test_frames_accept_the_dashboards_column_data():
    tr = _trace("plane")
    T, dmax = tr.time_unit, float(tr.delta.max())
    cols = {"t": tr.t / T, "delta": tr.delta / dmax, "F_total": tr.F_total / np.abs(tr.F_total).max()}
    a = animation.animation_frames(cols, "plane", d=1e-3, delta_max=dmax, t_end=tr.t_end / T)
    b = animation.animation_frames(tr, "plane", d=1e-3)
    np.testing.assert_allclose(a.x1, b.x1, rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="delta_max and t_end are required"):
        animation.animation_frames(cols, "plane", d=1e-3)


def test_bad_animation_input_is_refused():
    tr = _trace("plane")
    with pytest.raises(ValueError, match="target = 'wall' is not valid"):
        animation.animation_frames(tr, "wall", d=1e-3)
    with pytest.raises(ValueError, match="d = -1"):
        animation.animation_frames(tr, "plane", d=-1.0)


def test_build_animation_is_a_pure_bokeh_layout():
    from bokeh.embed import file_html
    from bokeh.models import LayoutDOM
    from bokeh.resources import INLINE

    lay = animation.build_animation(_trace("free-cylinder"), "free-cylinder", d=1e-3)
    assert isinstance(lay, LayoutDOM)
    html = file_html(lay, INLINE, "a")
    assert "anim_frames" in html and "requestAnimationFrame" in html
