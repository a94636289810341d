"""Eqs. 3 and 4 and the small-damping limit, each recomputed independently by quadrature."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from physics import closed_forms as cf
from physics.geometry import target_geometry
from physics.integrate import solve_reduced

MCC = dict(E=6e9, nu=0.3, rho=1560.0)


def test_elastic_time_constant_by_quadrature():
    # tau* = 2 int_0^xm dx / sqrt(1 - (4/5) x^(5/2)); substitute x = xm (1 - w^2) to remove the
    # endpoint singularity.
    xm = cf.X_MAX_ELASTIC
    f = lambda w: 2 * xm * 2 * w / math.sqrt(1 - (1 - w * w) ** 2.5)
    val, _ = quad(f, 0, 1, epsabs=1e-13, epsrel=1e-13)
    assert cf.TAU_ELASTIC == pytest.approx(val, rel=1e-12)
    assert round(cf.TAU_ELASTIC, 3) == 3.218  # eq. 4's printed constant
    assert round(cf.LANDAU_CONSTANT, 2) == 2.94  # Landau & Lifshitz, tau = 2.94 delta_max / v


def test_small_damping_coefficient_by_quadrature():
    # 1 - eps ~ beta int sqrt(x) x'^2 dt over the elastic path = 2 beta int_0^xm sqrt(x) x' dx
    xm = cf.X_MAX_ELASTIC
    val, _ = quad(lambda x: 2 * math.sqrt(x) * math.sqrt(max(1 - 0.8 * x**2.5, 0.0)), 0, xm, epsrel=1e-13)
    assert cf.C1_SMALL_DAMPING == pytest.approx(val, rel=1e-9)


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_small_damping_limit_is_approached_linearly(criterion):
    # (1 - eps)/beta = C1 + C2 beta + ...: the deviation must shrink tenfold per decade of beta.
    dev = []
    for b in (1e-5, 1e-4, 1e-3):
        r = solve_reduced(b, criterion=criterion)
        dev.append(r.one_minus_eps / b - cf.C1_SMALL_DAMPING)
    assert abs(dev[0]) < 1e-4
    assert dev[1] / dev[0] == pytest.approx(10.0, rel=0.02)
    assert dev[2] / dev[1] == pytest.approx(10.0, rel=0.02)


def test_eq3_two_to_the_two_fifths():
    # Eq. 3: fixing one of two identical spheres doubles m_eff, so delta_max grows by 2^(2/5).
    free = target_geometry("free-sphere", d=1e-4, **MCC)
    fixed = target_geometry("fixed-sphere", d=1e-4, **MCC)
    ratio = cf.delta_max_elastic(fixed, 1.0) / cf.delta_max_elastic(free, 1.0)
    assert ratio == pytest.approx(2**0.4, rel=1e-14)
    assert round(2**0.4, 2) == 1.32


def test_eq3_matches_the_printed_form():
    g = target_geometry("plane", d=1e-3, **MCC)
    v = np.array([0.1, 1.0, 10.0])
    printed = (15 * g.m_eff / (16 * g.E_eff * math.sqrt(g.r_eff))) ** 0.4 * v**0.8
    np.testing.assert_allclose(cf.delta_max_elastic(g, v), printed, rtol=1e-14)


def test_eq4_as_printed_holds_for_the_fixed_sphere_type_A():
    v = np.array([0.01, 1.0, 100.0])
    printed = cf.collision_time_eq4(v, d=1e-4, **MCC)
    gA = target_geometry("fixed-sphere", d=1e-4, **MCC)
    gC = target_geometry("free-sphere", d=1e-4, **MCC)
    np.testing.assert_allclose(cf.collision_time_elastic(gA, v), printed, rtol=1e-14)
    # For two free spheres (the text's "two identical elastic spheres") it is 2^(-2/5) shorter.
    np.testing.assert_allclose(cf.collision_time_elastic(gC, v), printed * 2**-0.4, rtol=1e-14)
