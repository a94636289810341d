"""The numbers behind the paper's figures (physics.figure_data): arrays that obey the paper's physics.

Each figure's data is checked against what the figure claims: Fig. 1's end of contact where the
total force vanishes (paper t* ~ 0.80), Figs. 2-3's asymptotes and the 2^(2/5) between eq. 4 as
printed and the free-sphere time, Fig. 3's and Fig. 4's Table II shifts, Fig. 5b's collapse of the
three sizes, Fig. 6's gamma_c ~ d^7.
"""

from __future__ import annotations

import numpy as np
import pytest

from physics import figure_data as FD


def _loglog_interp(x, xp, fp):
    return np.exp(np.interp(np.log(x), np.log(xp), np.log(fp)))


@pytest.fixture(scope="module")
def d23():
    return FD.fig23_data(n=200)


def test_fig1_the_total_force_vanishes_at_the_end_of_contact():
    d = FD.fig1_data(points=800)
    for y in (d.delta, d.rate, d.force):
        assert np.max(np.abs(y)) == pytest.approx(1.0)
    assert d.delta[0] == 0.0 and d.t[0] == 0.0
    # the force-criterion duration, over the overlap one, is where the overlap trace's force changes sign
    f_at = np.interp(d.t_end, d.t, d.force)
    assert abs(f_at) < 2e-3
    i = np.searchsorted(d.t, d.t_end)
    assert d.force[i - 5] > 0 > d.force[i + 5]
    assert d.t_end == pytest.approx(0.80, abs=0.01)  # Fig. 1: t* ~ 0.8
    assert d.eps_overlap < 0.5  # kept in contact while attracting: slower rebound


def test_fig2_curves_meet_at_small_v_and_approach_their_asymptotes(d23):
    assert d23.eps_force[0] == pytest.approx(d23.eps_overlap[0], rel=1e-3)
    assert np.all(np.diff(d23.eps_force) < 0) and np.all(d23.eps_overlap <= d23.eps_force * (1 + 1e-9))
    m = d23.asymptote
    assert m.sum() > 10 and np.all(d23.beta[m] > 3)
    # relative distance to the closed-form asymptote shrinks with beta, to < 2 % at beta = 1000
    gap = np.abs(d23.eps_force_asymptote / d23.eps_force[m] - 1)
    assert gap[-1] < 0.02 and gap[-1] < gap[0]
    gap_o = np.abs(d23.eps_overlap_asymptote / d23.eps_overlap[m] - 1)
    assert gap_o[-1] < 0.02
    # gradients -1/3 (force) and -1 (overlap) on the log-log plot, beta ~ v^(1/5)
    v = d23.v[m]
    assert np.polyfit(np.log(v), np.log(d23.eps_force_asymptote), 1)[0] == pytest.approx(-1 / 3)
    assert np.polyfit(np.log(v), np.log(d23.eps_overlap_asymptote), 1)[0] == pytest.approx(-1.0)


def test_fig3_eq4_as_printed_is_the_fixed_sphere_time(d23):
    """Eq. 4's bracket 2E is the fixed-sphere time: 2^(2/5) above the free-sphere one (E* halves)."""
    assert np.allclose(d23.tau_eq4 / d23.tau_elastic, 2 ** 0.4, rtol=1e-12)
    assert d23.tau_force[0] == pytest.approx(d23.tau_elastic[0], rel=0.02)  # elastic at low v
    assert np.all(d23.tau_overlap >= d23.tau_force)


def test_fig3_table2_shift_matches_the_direct_computation(d23):
    """E x 10: tau(v) moves right by 1000 and down by 10 (Table II), checked against direct runs."""
    e = FD.fig3_extra(d23, n_direct=7)
    assert np.all(e.v_shifted <= d23.v[-1] * 10)
    inside = (e.v_direct >= e.v_shifted[0]) & (e.v_direct <= e.v_shifted[-1])
    assert inside.sum() >= 5
    shifted = _loglog_interp(e.v_direct[inside], e.v_shifted, e.tau_shifted)
    assert np.allclose(e.tau_direct[inside], shifted, rtol=2e-3)


def test_fig4_reproduces_the_printed_values_and_the_density_shift():
    d = FD.fig4_data(n=300)
    assert d.eps_drop == pytest.approx(FD.FIG4_POINTS, abs=0.002)  # with D = 12000 pi
    assert all(s > e for s, e in zip(d.eps_drop_printed_d, d.eps_drop))  # less damping, more bounce
    tablet, plane, free = d.curves
    assert tablet.target == plane.target == "plane" and tablet.rho < plane.rho
    # Table II: the heavier sphere's eps(v) is the lighter one's moved right by the density factor
    from physics import api, scaling

    def col(rho):
        return api.Collision(api.Material(E=FD.MCC["E"], nu=FD.MCC["nu"], rho=rho, D=FD.D_EQ9),
                             d=2 * FD.TABLET_R, target="plane")

    s = scaling.shift(col(tablet.rho), col(plane.rho)).v_factor
    assert s == pytest.approx(3.62, abs=0.005)  # the label's factor
    heavy = api.restitution(d.v * s, target="plane", E=FD.MCC["E"], nu=FD.MCC["nu"], rho=plane.rho, D=FD.D_EQ9,
                            d=2 * FD.TABLET_R)
    assert np.allclose(heavy, tablet.eps, rtol=1e-6)


def test_fig5_sizes_collapse_without_gravity_and_the_small_sphere_rebounds_once():
    d = FD.fig5_data(n=40)
    sc = d.sizes
    assert sc.diameters == (1e-2, 1e-3, 1e-4)
    # one curve shifted by 10^5 in v per decade of d: the larger sphere needs 10^5 times the speed
    for i in range(2):
        v = sc.v[sc.v * 1e5 <= sc.v[-1]]
        a = np.interp(np.log(v * 1e5), np.log(sc.v), sc.eps_no_gravity[i])
        b = np.interp(np.log(v), np.log(sc.v), sc.eps_no_gravity[i + 1])
        assert np.allclose(a, b, rtol=5e-3)
    assert len(sc.drops[-1].rebounds) == 1  # Fig. 5a: a single rebound of the 0.1 mm sphere
    assert sc.drops[-1].rebounds[0].eps == pytest.approx(FD.FIG5_STAR[1], rel=0.15)
    assert np.all(d.eps_asymptote > 0) and np.all(np.diff(d.eps_asymptote) < 0)


def test_fig6_capture_threshold_grows_as_d_to_the_seventh():
    d = FD.fig6_data(n_chi=2)
    ratio = d.gamma_c / d.gamma_c[0]
    assert np.allclose(ratio, (np.array(d.diameters) / d.diameters[0]) ** 7, rtol=1e-9)
    assert d.d_c(float(d.gamma_c[2])) == pytest.approx(d.diameters[2], rel=1e-9)
    assert d.gamma.shape == (len(d.diameters), 2)
    assert d.eps_max[-1] < d.eps_max[0] and 0 <= d.eps_max.min() and d.eps_max.max() <= 1
