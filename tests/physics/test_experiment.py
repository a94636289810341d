"""Sec. IV: tablet density correction, target conversions, Table III, Fig. 4/5 numbers.

Paper numbers are compared where they come out; where they do not, the test records the erratum
and the evidence (see assets/findings-sec4.md).
"""

import math

import numpy as np
import pytest

import physics
from physics import experiment as ex
from physics.scaling import shift

MCC = dict(E=6e9, nu=0.3, rho=1560.0)
R_TAB, M_TAB = 5.26e-3, 500e-6  # Sec. II
V_FIG4 = 4.43  # Fig. 4: sqrt(2 g H), H = 1 m


def test_tablet_correction_sec_iva_numbers():
    """(4/3) pi R^3 rho = 951 mg and the shift (951/500)^2 = 3.62 (Sec. IV A)."""
    tc = ex.tablet_correction(R=R_TAB, m_tablet=M_TAB, rho=1560.0)
    assert round(tc.m_sphere * 1e6) == 951
    assert round(tc.v_shift, 2) == 3.62
    assert tc.rho_eff == pytest.approx(M_TAB / (4 / 3 * math.pi * R_TAB**3), rel=1e-12)
    assert tc.d == pytest.approx(2 * R_TAB)


def test_tablet_curve_is_the_sphere_curve_shifted_by_the_mass_ratio_squared():
    tc = ex.tablet_correction(R=R_TAB, m_tablet=M_TAB, rho=1560.0)
    v = np.array([0.3, 1.0, 4.43])
    kw = dict(target="plane", E=6e9, nu=0.3, d=tc.d, D=12000.0)
    tablet = physics.restitution(v, rho=tc.rho_eff, **kw)
    sphere = physics.restitution(v * tc.v_shift, rho=1560.0, **kw)
    np.testing.assert_allclose(tablet, sphere, rtol=1e-9)
    s = shift(physics.Collision(physics.Material(D=1.0, E=6e9, nu=0.3, rho=tc.rho_eff), d=tc.d),
              physics.Collision(physics.Material(D=1.0, **MCC), d=tc.d))
    assert s.v_factor == pytest.approx(tc.v_shift, rel=1e-12)


def test_tablet_heavier_than_sphere_is_refused():
    with pytest.raises(ValueError, match="m_tablet"):
        ex.tablet_correction(R=R_TAB, m_tablet=2e-3, rho=1560.0)


@pytest.mark.parametrize("params", [dict(E=6e9, nu=0.3, rho=1560.0, d=0.01), dict(E=2e11, nu=0.0, rho=7800.0, d=1e-4)])
def test_target_factor_is_material_independent(params):
    """Table I: plane -> free sphere and free sphere -> free cylinder both multiply beta by 2^(1/5)."""
    for a, b in [("plane", "free-sphere"), ("free-sphere", "free-cylinder"), ("fixed-sphere", "plane")]:
        ga = physics.target_geometry(a, **params)
        gb = physics.target_geometry(b, **params)
        ratio = (gb.c(5.0) / ga.c(5.0)) * (gb.k / ga.k) ** -0.6
        assert ex.target_beta_factor(a, b) == pytest.approx(ratio, rel=1e-12)
    assert ex.target_beta_factor("plane", "free-sphere") == pytest.approx(2**0.2, rel=1e-12)
    assert ex.target_beta_factor("free-sphere", "free-cylinder") == pytest.approx(2**0.2, rel=1e-12)


def test_fig4_0612_plane_gives_0574_free_spheres():
    """Sec. IV A: 0.612 (sphere-plane) and 0.574 (free spheres) at 4.43 m/s: the pair is consistent.

    The mapping is universal (no D, E, d needed): it checks the paper's left shift by 2.
    """
    assert round(ex.convert_target(0.612), 3) == 0.574


def test_free_cylinder_is_about_six_percent_below_free_spheres():
    """Sec. IV A: type D ~6% below type C. At the Fig. 4 point (eps_C = 0.574) we get 6.9%."""
    e_d = ex.convert_target(0.574, from_target="free-sphere", to_target="free-cylinder")
    drop = 1 - e_d / 0.574
    assert 0.05 < drop < 0.08
    # with D = 12000 Pa s read literally (eps_C = 0.825 at 4.43 m/s) it would be only 2.7%
    e_c = float(physics.restitution([V_FIG4], target="free-sphere", d=2 * R_TAB, D=12000.0, **MCC)[0])
    e_d2 = float(physics.restitution([V_FIG4], target="free-cylinder", d=2 * R_TAB, D=12000.0, **MCC)[0])
    assert 1 - e_d2 / e_c < 0.03


def test_fig4_eps_0612_is_not_reproduced_with_D_12000_but_with_pi_times_it():
    """Erratum evidence: D = 12000 Pa s gives 0.845 for the R = 5.26 mm sphere at 4.43 m/s; the
    printed 0.612 needs D = 37650 Pa s = 3.138 x 12000, i.e. pi x 12000 to 0.13%."""
    kw = dict(target="plane", d=2 * R_TAB, **MCC)
    assert float(physics.restitution([V_FIG4], D=12000.0, **kw)[0]) == pytest.approx(0.8453, abs=1e-4)
    geom = physics.target_geometry("plane", d=2 * R_TAB, **MCC)
    from physics.reduced import beta

    D_needed = ex.beta_of_eps(0.612) / float(beta(geom, 1.0, V_FIG4))
    assert D_needed / (12000.0 * math.pi) == pytest.approx(1.0, abs=0.005)
    pi_kw = dict(D=12000.0 * math.pi, **kw)
    assert round(float(physics.restitution([V_FIG4], **pi_kw)[0]), 3) == 0.612
    assert round(float(physics.restitution([V_FIG4], **{**pi_kw, "target": "free-sphere"})[0]), 3) == 0.574


def test_A_of_sec_vi():
    """A = D (1 - nu^2)/E = 1.8e-6 s for D = 12000 Pa s (Sec. VI): the printed D, not pi D."""
    assert round(12000.0 * (1 - 0.3**2) / 6e9, 7) == 1.8e-6


def test_table_iii_reproduced_except_first_entry():
    """Table III (H = 100 d, d -> 0.01 d). Entries 2-5 agree to the printed digits; the first is
    0.0023, printed 0.0002 (erratum: a dropped digit; 0.0002 would break the monotone trend of the
    master curve's eps ~ beta^(-5/3) tail, see findings)."""
    rows = ex.table_iii(**MCC)
    got = [r.eps_out for r in rows]
    for g_, p_ in list(zip(got, ex.TABLE_III_PAPER))[1:]:
        assert abs(g_ - p_) < 1e-4
    assert got[0] == pytest.approx(0.00234, abs=2e-5)
    assert abs(got[0] - ex.TABLE_III_PAPER[0]) > 1e-3


def test_table_iii_is_material_independent_and_gravity_negligible():
    a = ex.size_prediction(0.7, d=0.01, d_new=1e-4, **MCC)
    b = ex.size_prediction(0.7, d=0.01, d_new=1e-4, E=2e11, nu=0.28, rho=7800.0)
    assert a.eps_out == pytest.approx(b.eps_out, rel=1e-9)
    assert a.beta_out / a.beta_in == pytest.approx(100**0.9, rel=1e-12)
    g = ex.size_prediction(0.7, d=0.01, d_new=1e-4, gravity=True, **MCC)
    assert g.eps_out == pytest.approx(a.eps_out, rel=1e-3)


def test_size_prediction_round_trip():
    """Predicting back from d_new to d returns the input eps."""
    fwd = ex.size_prediction(0.8, d=0.01, d_new=1e-3, **MCC)
    back = ex.size_prediction(fwd.eps_out, d=1e-3, d_new=0.01, **MCC)
    assert back.eps_out == pytest.approx(0.8, rel=1e-9)


def test_fig5b_curves_shift_five_decades_per_decade_of_d():
    v = np.logspace(-6, 1, 8)
    c = ex.size_curves(v, diameters=(1e-2, 1e-3, 1e-4), gravity=False)
    # eps_{d/10}(v) = eps_d(1e5 v): compare on the overlapping grid points
    np.testing.assert_allclose(c.eps_no_gravity[1][:3], c.eps_no_gravity[0][5:], rtol=1e-9)
    np.testing.assert_allclose(c.eps_no_gravity[2][:3], c.eps_no_gravity[1][5:], rtol=1e-9)


def test_fig5a_curves_with_gravity():
    v = np.geomspace(1e-4, 4.43, 12)
    c = ex.size_curves(v, diameters=(1e-2, 1e-3), D=12000.0 * math.pi)
    assert c.eps_gravity.shape == (2, 12)
    for dr, row in zip(c.drops, c.eps_gravity):
        below = v < dr.v_cutoff
        assert np.all(np.isnan(row[below])) and np.all(np.isfinite(row[~below]))
    # the gravity curve has a maximum at moderate v (Fig. 5a), the no-gravity curve does not
    row = c.eps_gravity[0]
    k = int(np.nanargmax(row))
    assert 0 < k < v.size - 1 and np.all(np.diff(c.eps_no_gravity[0]) < 0)
