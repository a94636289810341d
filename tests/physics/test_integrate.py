"""The reduced collision engine: elastic limit, convergence, independent checks, Figs. 1-3, eq. 6."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from physics.closed_forms import TAU_ELASTIC, X_MAX_ELASTIC
from physics.integrate import solve_fixed_step, solve_reduced


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_elastic_collision_is_exact(criterion):
    r = solve_reduced(0.0, criterion=criterion, trace_points=500)
    assert abs(r.eps - 1.0) < 1e-12
    assert r.tau == pytest.approx(TAU_ELASTIC, rel=1e-11)
    assert r.x_max == pytest.approx(X_MAX_ELASTIC, rel=1e-12)
    # Energy p^2/2 + (2/5) x^(5/2) = 1/2 along the whole path (conservation at D = 0).
    tr = r.trace
    energy = 0.5 * tr.p**2 + 0.4 * tr.x**2.5
    assert np.max(np.abs(energy - 0.5)) < 1e-12


# The overlap criterion stops at beta = 10 here: beyond it the attractive creep lasts ~beta ln beta
# (see tests/physics/test_master.py for its asymptote).
@pytest.mark.parametrize(
    "beta, criterion",
    [(b, "force") for b in (1e-6, 1e-2, 0.7, 10.0, 1e3, 1e6)] + [(b, "overlap") for b in (1e-6, 1e-2, 0.7, 10.0)],
)
def test_tightening_the_tolerance_changes_little(beta, criterion):
    a = solve_reduced(beta, criterion=criterion, rtol=1e-13)
    b = solve_reduced(beta, criterion=criterion, rtol=1e-12)
    assert abs(a.eps / b.eps - 1) < 1e-10
    assert abs(a.one_minus_eps / b.one_minus_eps - 1) < 1e-10
    assert abs(a.tau / b.tau - 1) < 1e-10


@pytest.mark.parametrize("beta", [1e-3, 0.5, 5.0, 200.0])
def test_independent_implicit_solver_agrees(beta):
    # Radau (implicit, order 5, numerical machinery unrelated to DOP853's) as the independent check.
    a = solve_reduced(beta, method="DOP853")
    b = solve_reduced(beta, method="Radau", rtol=1e-12)
    assert b.eps == pytest.approx(a.eps, rel=1e-9)
    assert b.tau == pytest.approx(a.tau, rel=1e-9)


def test_paper_fixed_step_scheme_converges_to_the_adaptive_answer():
    ref = solve_reduced(0.7)
    errs = []
    for n in (200, 800, 3200, 12800):
        r = solve_fixed_step(0.7, dt=TAU_ELASTIC / n)
        errs.append(abs(r.eps - ref.eps))
    assert errs[-1] < 1e-6  # measured: 2.5e-7 at 12800 steps per elastic collision
    # Measured order 1.5: the sqrt non-smoothness at first touch limits the second-order scheme.
    order = math.log(errs[0] / errs[-1]) / math.log(64)
    assert 1.3 < order < 2.1


def test_energy_balance_with_damping():
    # 1 - eps^2 = 2 W + (4/5) x_end^(5/2): the work done by the damping force along the trace.
    r = solve_reduced(0.3, trace_points=20001)
    tr = r.trace
    work = np.trapezoid(tr.f_dis * tr.p, tr.t)  # f_dis * x' is the dissipated power
    lhs = 1 - r.eps**2
    rhs = 2 * work + 0.8 * r.x_end**2.5
    # The power grows as sqrt(t) from first touch, so the trapezoid rule converges as h^(3/2):
    # 20001 points leave ~5e-7.
    assert rhs == pytest.approx(lhs, rel=2e-6)


def test_fig1_contact_ends_while_still_deformed():
    beta = brentq(lambda b: solve_reduced(b).eps - 0.5, 0.3, 1.5, xtol=1e-14)
    r = solve_reduced(beta, trace_points=4001)
    assert r.eps == pytest.approx(0.5, abs=1e-12)
    assert r.x_end > 0.4 * r.x_max  # residual deformation at separation
    tr = r.trace
    # The end is where the separation speed peaks (the arrow of Fig. 1) and the total force is zero.
    assert tr.t[np.argmin(tr.p)] == pytest.approx(r.tau, rel=1e-3)
    assert abs(r.x_end**1.5 + beta * math.sqrt(r.x_end) * -r.eps) < 1e-12
    # Fig. 1 plots time normalised by the time delta itself returns to zero: t* = 0.80.
    t_star = r.tau / solve_reduced(beta, criterion="overlap").tau
    assert round(t_star, 2) == 0.80


@pytest.mark.parametrize("criterion, slope, beta", [("force", -1 / 3, 1e6), ("overlap", -1.0, 80.0)])
def test_fig2_large_velocity_slopes_to_one_ppm(criterion, slope, beta):
    # d ln eps / d ln v = (1/5) d ln eps / d ln beta, by central differences.
    h = 1e-3
    e1 = solve_reduced(beta * math.exp(-h), criterion=criterion).eps
    e2 = solve_reduced(beta * math.exp(h), criterion=criterion).eps
    s = (math.log(e2) - math.log(e1)) / (2 * h) / 5
    assert abs(s - slope) < 1e-6


def test_fig3_overlap_criterion_overestimates_the_collision_time():
    for beta in (0.1, 1.0, 10.0):
        f = solve_reduced(beta, criterion="force")
        o = solve_reduced(beta, criterion="overlap")
        assert o.tau > f.tau
        assert o.eps < f.eps  # the attractive tail slows the bodies
    assert solve_reduced(30.0, criterion="overlap").tau > 100 * solve_reduced(30.0).tau


def test_prescribed_damping_eq6_eps_actual():
    # The eq. 6 group b does not depend on v, size or material, so each eps0 yields one eps per
    # criterion. Measured: the overlap criterion returns eps0 itself (the law's prefactor is
    # calibrated for delta = 0), the force criterion a larger eps, because the attractive tail that
    # the calibration counts on is cut off.
    from physics.reduced import prescribed_group

    for eps0 in (0.05, 0.2, 0.5, 0.9, 0.99):
        b = prescribed_group(eps0)
        f = solve_reduced(b, law="prescribed", criterion="force")
        o = solve_reduced(b, law="prescribed", criterion="overlap")
        assert o.eps == pytest.approx(eps0, rel=1e-9)
        assert f.eps > eps0 + 1e-6
    assert solve_reduced(prescribed_group(0.5), law="prescribed").eps == pytest.approx(0.55028, abs=1e-5)
    assert solve_reduced(prescribed_group(1.0), law="prescribed").eps == pytest.approx(1.0, abs=1e-10)


def test_bad_inputs():
    with pytest.raises(ValueError, match="group"):
        solve_reduced(-1.0)
    with pytest.raises(ValueError, match="criterion = 'delta'"):
        solve_reduced(1.0, criterion="delta")
    with pytest.raises(ValueError, match="method"):
        solve_reduced(1.0, method="Euler")
    with pytest.raises(ValueError, match="dt"):
        solve_fixed_step(1.0, dt=0.0)
