"""Cohesive collisions (Sec. V): JKR + viscous damping, energy bookkeeping, limits, capture, Fig. 6."""

import math

import numpy as np
import pytest

from physics import cohesion as C
from physics import jkr
from physics.integrate import solve_reduced
from physics.reduced import prescribed_group

MCC = dict(E=6e9, nu=0.3, rho=1560.0, D=12000.0)


@pytest.mark.parametrize("beta", [0.0, 0.3, 3.0])
@pytest.mark.parametrize("damping", ["eq10", "eq16"])
def test_gamma_zero_is_hkk_with_overlap_criterion(beta, damping):
    # gamma -> 0 limit of either law: HKK ended at delta = 0 (Sec. III C's "incorrect" criterion)
    ref = solve_reduced(beta, criterion="overlap")
    r0 = C.solve_cohesive_reduced(beta, 0.0, damping=damping)
    assert r0.eps == pytest.approx(ref.eps, rel=1e-9, abs=1e-12)
    r_tiny = C.solve_cohesive_reduced(beta, 1e-10, damping=damping)
    assert r_tiny.eps == pytest.approx(r0.eps, rel=1e-8, abs=1e-12)
    assert not r_tiny.captured


def test_gamma_to_zero_converges_linearly_in_kappa():
    e0 = C.solve_cohesive_reduced(1.0, 0.0).eps
    d1 = e0 - C.solve_cohesive_reduced(1.0, 1e-4).eps
    d2 = e0 - C.solve_cohesive_reduced(1.0, 1e-5).eps
    assert d1 > 0 and d2 > 0
    assert d1 / d2 == pytest.approx(10.0, rel=0.05)


def test_force_criterion_is_not_the_limit():
    # the force-criterion HKK eps is larger: cohesion keeps the damping attraction to delta = 0
    assert C.solve_cohesive_reduced(1.0, 1e-10).eps < solve_reduced(1.0, criterion="force").eps - 0.05


@pytest.mark.parametrize("damping", ["eq10", "eq16", "critical"])
@pytest.mark.parametrize("break_at", ["delta-c", "max-tension"])
@pytest.mark.parametrize("beta,kappa", [(0.0, 0.3), (0.5, 0.2), (2.0, 0.05), (1.0, 0.7), (5.0, 0.1)])
def test_energy_balance_1e8(damping, break_at, beta, kappa):
    r = C.solve_cohesive_reduced(beta, kappa, damping=damping, break_at=break_at)
    assert abs(r.residual) < 1e-8
    total = r.kinetic + r.stored + r.viscous + r.snap_in_loss + r.break_loss
    assert total == pytest.approx(0.5, abs=1e-8)
    assert 0.0 <= r.eps <= 1.0 and math.isfinite(r.eps)
    if r.captured:
        assert r.eps == 0.0 and "captured" in r.reason
    else:
        assert r.kinetic == pytest.approx(0.5 * r.eps**2, rel=1e-12)


def test_hysteresis_constants():
    # JKR losses: u(snap) = -0.0581 kappa^(10/3), u(delta_c) = +0.0061 kappa^(10/3)
    r = C.solve_cohesive_reduced(0.0, 1.0)
    assert r.snap_in_loss == pytest.approx(-float(jkr.reduced_energy(jkr.SNAP_IN_RATIO, 1.0)))
    assert r.snap_in_loss == pytest.approx(0.0582, abs=1e-4)
    assert r.break_loss == pytest.approx(0.0061, abs=1e-4)
    # with no damping: eps^2 = 1 - 2 (losses), from energy conservation alone
    assert r.eps**2 == pytest.approx(1 - 2 * (r.snap_in_loss + r.break_loss), rel=1e-10)


def test_capture_at_low_velocity_and_first_touch():
    res = C.cohesive_collide([1e-4, 1e-2, 1.0], target="free-sphere", d=300e-6, gamma=0.07, **MCC)
    assert res.captured[0] and res.eps[0] == 0.0 and "captured" in res.reason[0]
    huge = C.cohesive_collide(1e-3, target="free-sphere", d=300e-6, gamma=10.0, **MCC)
    assert huge.captured and "hysteresis" in str(huge.reason)
    np.testing.assert_allclose(res.residual, 0.0, atol=1e-8 * 1.1e-8 * 1.0)  # [J], m_eff v^2 ~ 1e-8


def test_high_velocity_tail_self_similar():
    # large beta: eps -> c(chi) beta^-5, the HKK-overlap tail times a chi-dependent constant
    chi = 0.1
    ratios = []
    for b in (5.0, 10.0, 20.0):
        e = C.solve_cohesive_reduced(b, chi / b**3).eps
        e0 = solve_reduced(b, criterion="overlap").eps
        ratios.append(e / e0)
    assert ratios[1] == pytest.approx(ratios[2], rel=1e-3)
    assert 0.9 < ratios[2] < 1.0
    # and it tends to HKK as chi -> 0 at fixed beta
    b = 10.0
    assert C.solve_cohesive_reduced(b, 1e-6 / b**3).eps == pytest.approx(
        solve_reduced(b, criterion="overlap").eps, rel=1e-4)


def test_eq16_divergence_handled_finite():
    for k in (0.01, 0.1, 0.4):
        for b in (0.0, 0.1, 1.0):
            r = C.solve_cohesive_reduced(b, k, damping="eq16")
            assert math.isfinite(r.eps) and abs(r.residual) < 1e-8
    # eq. 16 dissipates less than eq. 10 (factor 0.6 at a = a0)
    assert (C.solve_cohesive_reduced(0.5, 0.2, damping="eq16").eps
            > C.solve_cohesive_reduced(0.5, 0.2, damping="eq10").eps)


def test_critical_option_completely_inelastic():
    # eq. 6 with eps = 0 (group sqrt(5) = prescribed_group(0)) with the force criterion gives
    # e^-2, as the linear critically damped spring x = t e^-t does (force zero at t = 2) ...
    assert prescribed_group(0.0) == pytest.approx(math.sqrt(5.0))
    ref = solve_reduced(prescribed_group(0.0), law="prescribed", criterion="force")
    assert ref.eps == pytest.approx(math.exp(-2.0), rel=1e-9)
    # ... and ending at delta = 0 (the gamma -> 0 limit) it never comes out: eps = 0
    r = C.solve_cohesive_reduced(1.0, 0.0, damping="critical")
    assert r.eps == 0.0 and "inelastic" in r.reason and abs(r.residual) < 1e-8
    assert C.solve_cohesive_reduced(1.0, 0.1, damping="critical").captured


def test_chi_is_velocity_free_and_groups():
    from physics.geometry import target_geometry

    g = target_geometry("free-sphere", E=6e9, nu=0.3, rho=1560, d=3e-4)
    b, k = C.groups(g, 12000.0, 0.14, np.array([0.01, 1.0, 100.0]))
    np.testing.assert_allclose(b**3 * k, C.chi(g, 12000.0, 0.14), rtol=1e-13)
    # kappa = (a0 / sqrt(r L))^(3/2)
    L = (1.0 / g.k) ** 0.4
    a0 = float(jkr.equilibrium_radius(0.14, g.E_eff, g.r_eff))
    assert k[1] == pytest.approx((a0 / math.sqrt(g.r_eff * L)) ** 1.5, rel=1e-13)


def test_si_trace_bookkeeping():
    tr = C.cohesive_trace(0.05, target="free-sphere", d=300e-6, gamma=0.0007, points=200, **MCC)
    from physics.geometry import target_geometry

    m = target_geometry("free-sphere", E=6e9, nu=0.3, rho=1560, d=300e-6).m_eff
    tot = tr.kinetic + tr.stored + tr.viscous + tr.snap_in_loss
    np.testing.assert_allclose(tot, 0.5 * m * 0.05**2, rtol=1e-7)
    assert tr.a[0] > 0 and tr.delta[0] == 0.0  # snap-in at first touch


def test_validation():
    kw = dict(target="free-sphere", d=300e-6, **MCC)
    for bad in (-1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="gamma"):
            C.cohesive_collide(1.0, gamma=bad, **kw)
    with pytest.raises(ValueError, match="damping"):
        C.cohesive_collide(1.0, gamma=0.1, damping="eq5", **kw)
    with pytest.raises(ValueError, match="break_at"):
        C.cohesive_collide(1.0, gamma=0.1, break_at="zero", **kw)
    with pytest.raises(ValueError, match="adhesion_convention"):
        C.cohesive_collide(1.0, gamma=0.1, adhesion_convention="x", **kw)
    with pytest.raises(ValueError, match="v "):
        C.cohesive_collide(0.0, gamma=0.1, **kw)


def test_stress_gamma_and_velocity_extremes():
    kw = dict(target="free-sphere", d=300e-6, **MCC)
    for g in (0.0, 1e-9, 0.07, 10.0):
        r = C.cohesive_collide([1e-6, 1e-2, 1e2, 1e4], gamma=g, **kw)
        assert np.all(np.isfinite(r.eps)) and np.all((r.eps >= 0) & (r.eps <= 1))
        assert np.all(np.isfinite(r.tau))
    with pytest.raises(ValueError, match="beta"):
        C.cohesive_collide(1e12, gamma=0.07, **kw)


def test_capture_kappa_monotone_break_rule():
    # max-tension separates earlier (less hysteresis to climb) ... but at a higher-energy point
    kd = C.capture_kappa(3.0, break_at="delta-c", rel_tol=1e-5)
    km = C.capture_kappa(3.0, break_at="max-tension", rel_tol=1e-5)
    assert kd != km
    # just above kappa_c: captured; just below: escapes
    assert C.solve_cohesive_reduced(3.0, kd * 1.001).captured
    assert not C.solve_cohesive_reduced(3.0, kd * 0.999).captured


@pytest.mark.slow
def test_fig6_capture_scaling_d7_and_values():
    # gamma_c ~ d^7 (chi ~ d^(-7/2) sqrt(w)); checked against direct collisions, not the formula
    g300 = float(C.capture_gamma(300e-6, target="free-sphere", **MCC))
    g600 = float(C.capture_gamma(600e-6, target="free-sphere", **MCC))
    assert g600 / g300 == pytest.approx(2.0**7, rel=1e-6)
    v = np.logspace(-3, 3, 13)
    above = C.cohesive_collide(v, target="free-sphere", d=300e-6, gamma=g300 * 1.01, **MCC)
    assert np.all(above.captured)
    below = C.cohesive_collide(v, target="free-sphere", d=300e-6, gamma=g300 * 0.8, **MCC)
    assert not np.all(below.captured)
    d_c = C.capture_diameter(0.07, target="free-sphere", **MCC)
    assert float(C.capture_gamma(d_c, target="free-sphere", **MCC)) == pytest.approx(0.07, rel=1e-6)


@pytest.mark.parametrize("beta", [10.0, *(pytest.param(b, marks=pytest.mark.exhaustive)
                                         for b in (0.3, 3.0, C.BETA_ASYMPTOTIC, 100.0))])
def test_the_capture_boundary_lies_below_chi_c_at_every_beta(beta):
    # the premise of captured_at_every_velocity: capture at beta is chi >= beta^3 kappa_c(beta), which
    # rises towards chi_c and stays below it, here to 1e-7 (10x inside CAPTURE_MARGIN; bisection to 1e-8).
    # From beta = 10 on it is within ~2e-8 of chi_c: the case that could cross it; below, far under it.
    cc = C.capture_chi()
    assert beta**3 * C.capture_kappa(beta, rel_tol=1e-8) <= cc * (1.0 + 0.1 * C.CAPTURE_MARGIN)


def test_the_stored_chi_c_is_the_capture_boundary_to_within_the_margin():
    # at the beta chi_c was evaluated at, the margin separates captured from escaping
    b, cc = C.BETA_ASYMPTOTIC, C.capture_chi()
    assert C.solve_cohesive_reduced(b, cc * (1.0 + 2 * C.CAPTURE_MARGIN) / b**3).captured
    assert not C.solve_cohesive_reduced(b, cc * (1.0 - 10 * C.CAPTURE_MARGIN) / b**3).captured


def test_restitution_curve_skips_the_integrations_only_where_capture_is_proven(monkeypatch):
    v = np.logspace(-3, 3, 7)
    kw = dict(target="free-sphere", d=300e-6, **MCC)
    g_c = float(C.capture_gamma(300e-6, target="free-sphere", **MCC))
    direct = {f: C.cohesive_collide(v, gamma=g_c * f, **kw) for f in (1.01, 0.999)}
    assert np.all(direct[1.01].captured) and not np.all(direct[0.999].captured)
    calls = []
    solve = C._solve_cached
    monkeypatch.setattr(C, "_solve_cached", lambda *a: calls.append(a) or solve(*a))
    eps, cap = C.restitution_curve(v, gamma=g_c * 1.01, **kw)  # chi = 1.005 chi_c: nothing integrated
    assert calls == [] and np.array_equal(eps, direct[1.01].eps) and np.array_equal(cap, direct[1.01].captured)
    eps, cap = C.restitution_curve(v, gamma=g_c * 0.999, **kw)  # just below chi_c: integrated, as before
    assert len(calls) == v.size
    assert np.array_equal(eps, direct[0.999].eps) and np.array_equal(cap, direct[0.999].captured)
    assert not C.captured_at_every_velocity(math.nan)  # a law whose chi depends on v
    assert not C.captured_at_every_velocity(10.0, damping="critical")  # no stored chi_c
    with pytest.raises(ValueError, match="gamma"):
        C.restitution_curve(v, gamma=-1.0, **kw)


@pytest.mark.slow
def test_fig6_table_matches_direct():
    tab = C.fig6_table()
    for c in (1e-4, 0.05, 0.9, 1.5, 1.64):
        e_t, b_t = tab(c)
        e_d, b_d = C.max_restitution(c)
        assert float(e_t) == pytest.approx(e_d, abs=2e-4)
        assert float(b_t) == pytest.approx(b_d, rel=1e-3)
