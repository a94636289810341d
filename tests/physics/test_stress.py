"""Numerical stability stress test over extreme valid inputs.

Domain (SI): E 1 kPa .. 1 TPa, D 0 .. 1e9 Pa s, d 1 nm .. 1 m, rho 1 .. 2e4 kg/m^3,
v 1e-9 .. 1e4 m/s, nu 0 .. 0.49, every Table I target, both end criteria (Sec. III C). This spans
beta = 0 and 2e-17 .. 2e17, far beyond the master tables' knots (1e-7 .. 1e7 force, 1e-7 .. 1e3
overlap), so the asymptotic branches of :mod:`physics.master` are exercised too.

Invariants:

* every output finite; ``0 <= eps <= 1``; ``tau > 0``; ``delta_max > 0``;
* ``eps(v)`` non-increasing without gravity or cohesion (``beta ~ v^(1/5)`` and ``eps(beta)`` decreases);
* Table II invariance: ``eps`` depends on ``beta`` only, so ``d -> l d``, ``v -> l^5 v`` (``beta ~
  d^-1 v^(1/5)``) leaves ``eps`` unchanged and multiplies ``tau`` by ``T ~ d v^(-1/5)``, i.e. by 1,
  and :func:`physics.scaling.shift` predicts the same;
* the table and direct DOP853 integration agree on a sample (eps to 1e-9; tau to 1e-8 only up to
  ``beta = 1e9``: beyond it the force criterion's ``tau`` is ill-conditioned for direct integration,
  see ``test_direct_tau_ill_conditioned_at_huge_beta``);
* gravity (:mod:`physics.gravity`) and cohesion (:mod:`physics.cohesion`, skipped if absent):
  finite, ``0 <= eps <= 1``, capture or no rebound reported as such.
"""

from __future__ import annotations

import itertools
import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import physics
from physics import TARGETS
from physics.reduced import CRITERIA

E_RANGE = (1e3, 1e12)
D_RANGE = (0.0, 1e9)
d_RANGE = (1e-9, 1.0)
RHO_RANGE = (1.0, 2e4)
V_RANGE = (1e-9, 1e4)


def loguniform(lo, hi):
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda x: 10.0**x)


materials = st.fixed_dictionaries({
    "E": loguniform(*E_RANGE),
    "nu": st.floats(0.0, 0.49),
    "rho": loguniform(*RHO_RANGE),
    "d": loguniform(*d_RANGE),
    "D": st.one_of(st.just(0.0), loguniform(1e-6, D_RANGE[1])),
    "target": st.sampled_from(list(TARGETS)),
    "criterion": st.sampled_from(CRITERIA),
})


def check_result(r):
    for name in ("eps", "one_minus_eps", "tau", "delta_max", "group"):
        arr = getattr(r, name)
        assert np.all(np.isfinite(arr)), (name, arr)
    assert np.all((r.eps >= 0.0) & (r.eps <= 1.0)), r.eps
    assert np.all(r.tau > 0.0) and np.all(r.delta_max > 0.0)
    # 1 - eps (own spline, full relative precision) must agree with eps to the tables' accuracy
    assert np.allclose(1.0 - r.eps, r.one_minus_eps, rtol=1e-9, atol=2e-11)  # table accuracy ~3e-12


V_SWEEP = np.logspace(-9, 4, 27)


def test_fixed_corner_sweep():
    """Every corner of the domain (plus D = 1e-6), every target and criterion, 27 velocities."""
    n = 0
    for E, D, d, rho, nu in itertools.product(E_RANGE, (0.0, 1e-6, 1e3, D_RANGE[1]), d_RANGE, RHO_RANGE,
                                              (0.0, 0.49)):
        for target, crit in itertools.product(TARGETS, CRITERIA):
            with warnings.catch_warnings():
                warnings.simplefilter("error")  # no overflow / invalid-value warnings either
                r = physics.collide(V_SWEEP, target=target, E=E, nu=nu, rho=rho, d=d, D=D, criterion=crit)
            check_result(r)
            assert np.all(np.diff(r.eps) <= 0.0), (E, D, d, rho, target, crit)
            n += V_SWEEP.size
    assert n == 2 * 4 * 2 * 2 * 2 * 4 * 2 * V_SWEEP.size  # 27648 collisions


@settings(max_examples=200, deadline=None)
@given(m=materials, lv=st.lists(st.floats(math.log10(V_RANGE[0]), math.log10(V_RANGE[1])), min_size=1, max_size=30))
def test_random_inputs_invariants(m, lv):
    v = np.sort(10.0 ** np.array(lv))
    crit = m.pop("criterion")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = physics.collide(v, criterion=crit, **m)
    check_result(r)
    assert np.all(np.diff(r.eps) <= 0.0)


@settings(max_examples=100, deadline=None)
@given(m=materials, lv=st.floats(-9.0, 4.0), ll=st.floats(-0.6, 0.6))
def test_table_II_invariance(m, lv, ll):
    """d -> l d with v -> l^5 v keeps beta, hence eps and tau (Table II with the size row)."""
    from physics.scaling import shift

    crit = m.pop("criterion")
    lam = 10.0**ll
    v = 10.0**lv
    if not (V_RANGE[0] <= v * lam**5 <= V_RANGE[1] and d_RANGE[0] <= m["d"] * lam <= d_RANGE[1]):
        return
    a = physics.collide([v], criterion=crit, **m)
    m2 = dict(m, d=m["d"] * lam)
    b = physics.collide([v * lam**5], criterion=crit, **m2)
    np.testing.assert_allclose(b.group, a.group, rtol=1e-12)
    np.testing.assert_allclose(b.eps, a.eps, rtol=1e-11, atol=1e-300)
    np.testing.assert_allclose(b.tau, a.tau, rtol=1e-11)
    np.testing.assert_allclose(b.delta_max, a.delta_max * lam**5, rtol=1e-11)  # L = (v^2/k)^(2/5), k ~ d^(-5/2)
    mat = physics.Material(E=m["E"], nu=m["nu"], rho=m["rho"], D=m["D"])
    s = shift(physics.Collision(mat, d=m["d"], target=m["target"]), physics.Collision(mat, d=m2["d"], target=m["target"]))
    if m["D"] > 0.0:  # for D = 0 the velocity axis does not shift (eps = 1 everywhere)
        assert s.v_factor == pytest.approx(lam**5, rel=1e-12)


# Table vs direct on a sample of beta across the whole table range and the asymptotes that direct
# integration can still reach in well under a second.
SAMPLE = [("force", b) for b in (0.0, 1e-9, 3e-7, 1e-3, 0.37, 2.0, 55.0, 4e3, 2e6, 3e8, 1e9)] + [
    ("overlap", b) for b in (1e-9, 3e-7, 1e-3, 0.37, 2.0, 55.0)]


@pytest.mark.parametrize("crit,beta", SAMPLE)
def test_table_agrees_with_direct(crit, beta):
    from physics import master
    from physics.integrate import solve_reduced

    eps, ome, tau, xm = (float(x) for x in master.lookup(beta, crit))
    r = solve_reduced(beta, criterion=crit)
    assert eps == pytest.approx(r.eps, rel=1e-9)
    assert ome == pytest.approx(r.one_minus_eps, rel=1e-8, abs=1e-300)
    assert tau == pytest.approx(r.tau, rel=1e-8)
    assert xm == pytest.approx(r.x_max, rel=1e-8)


def test_direct_tau_ill_conditioned_at_huge_beta():
    """Documented limit: force criterion, beta >> 1e9. The contact force stays ~0 during the final
    creep (x' ~ -x/beta is exactly the force-zero condition), so the end time is a nearly tangential
    root: DOP853 at rtol 1e-13 and 1e-10 disagree on tau by > 1e-3 at beta = 1e13 while eps agrees
    to 1e-14. The table's asymptote (matched at beta = 1e7) is the reliable tau there."""
    from physics import master
    from physics.integrate import solve_reduced

    b = 1e13
    a, c = solve_reduced(b, rtol=1e-13), solve_reduced(b, rtol=1e-10)
    assert a.eps == pytest.approx(c.eps, rel=1e-12)
    assert abs(a.tau / c.tau - 1.0) > 1e-3
    eps_t = float(master.lookup(b, "force")[0])
    assert eps_t == pytest.approx(a.eps, rel=1e-12)


#: This test found that above beta ~ 500 a sticking contact under gravity used to creep towards
#: equilibrium on the time scale beta (> 5 s per velocity); physics.gravity now proves sticking by an
#: energy barrier as soon as it is certain. The bound is kept far out, where eps < 1e-12.
GRAVITY_BETA_MAX = 1e6


@settings(max_examples=25, deadline=None)
@given(E=loguniform(1e6, 1e12), rho=loguniform(100.0, 2e4), d=loguniform(1e-6, 1e-1),
       D=loguniform(1e-3, 1e7), lv=st.floats(-3.0, 2.0))
def test_gravity_invariants(E, rho, d, D, lv):
    gravity = pytest.importorskip("physics.gravity")
    v = np.array([10.0**lv])
    beta = physics.collide(v, target="plane", E=E, nu=0.3, rho=rho, d=d, D=D).group
    if beta.max() > GRAVITY_BETA_MAX:
        return  # see GRAVITY_BETA_MAX
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = gravity.restitution_with_gravity(v, E=E, nu=0.3, rho=rho, d=d, D=D)
    assert np.all(np.isfinite(res.beta)) and np.all(np.isfinite(res.G))
    rb = np.asarray(res.rebounds)
    assert np.all(np.isnan(res.eps[~rb]))  # no rebound: no number, said so
    e = res.eps[rb]
    assert np.all(np.isfinite(e) & (e >= 0.0) & (e <= 1.0))
    ec = res.eps_rebound[rb]
    assert np.all(np.isfinite(ec) & (ec >= 0.0) & (ec <= e + 1e-12))


@settings(max_examples=12, deadline=None)
@given(E=loguniform(1e6, 1e11), d=loguniform(1e-6, 1e-2), D=loguniform(1.0, 1e5),
       gamma=loguniform(1e-3, 1.0), lv=st.floats(-2.0, 1.0), target=st.sampled_from(["free-sphere", "plane"]))
def test_cohesion_invariants(E, d, D, gamma, lv, target):
    cohesion = pytest.importorskip("physics.cohesion")
    if not hasattr(cohesion, "cohesive_collide"):
        pytest.skip("physics.cohesion has no cohesive_collide yet")
    v = np.array([10.0**lv])
    try:
        res = cohesion.cohesive_collide(v, target=target, E=E, nu=0.3, rho=1500.0, d=d, D=D, gamma=gamma)
    except ValueError as err:  # a refused regime must say which quantity is out of range, and its range
        assert "valid range" in str(err) and ("beta" in str(err) or "v" in str(err)), err
        return
    assert np.all(np.isfinite(res.eps)) and np.all((res.eps >= 0.0) & (res.eps <= 1.0))
    assert np.all(res.eps[np.asarray(res.captured)] == 0.0)
    assert np.all(np.isfinite(res.delta_max))


@pytest.mark.parametrize("bad", [dict(E=0.0), dict(E=math.inf), dict(d=-1.0), dict(rho=math.nan), dict(D=-1e-9),
                                 dict(nu=0.5), dict(v=[0.0]), dict(v=[math.inf]), dict(target="wall")])
def test_invalid_inputs_refused_with_name(bad):
    kw = dict(v=[1.0], target="plane", E=6e9, nu=0.3, rho=1560.0, d=1e-3, D=1e4)
    kw.update(bad)
    name = next(iter(bad))
    with pytest.raises(ValueError, match=name):
        physics.collide(kw.pop("v"), **kw)
