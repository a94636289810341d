"""Table II: every rule as a property test, and the Sec. III D target-type relations."""

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import physics
from physics.scaling import shift, shift_by_parameter

BASE = dict(target="free-sphere", E=6e9, nu=0.3, rho=1560.0, d=1e-4, D=12000.0)
V = np.array([0.03, 1.0, 30.0])
alphas = st.floats(min_value=0.05, max_value=20.0).filter(lambda a: abs(a - 1) > 1e-3)

# Table II as printed, as (v factor of eps and tau, vertical factor of tau) for X -> alpha X.
TABLE_II = {
    "E": lambda a: (a**3, 1 / a),
    "D": lambda a: (a**-5, a),
    "d": lambda a: (a**5, 1.0),
    "rho": lambda a: (a**2, 1.0),
}


def _collision(p):
    m = physics.Material(E=p["E"], nu=p["nu"], rho=p["rho"], D=p["D"])
    return physics.Collision(m, d=p["d"], target=p["target"])


@pytest.mark.parametrize("name", list(TABLE_II))
@given(alpha=alphas)
def test_table_II_rule_by_direct_integration(name, alpha):
    new = dict(BASE, **{name: BASE[name] * alpha})
    s, u = TABLE_II[name](alpha)
    a = physics.collide(V, method="direct", **new)
    b = physics.collide(V / s, method="direct", **BASE)
    np.testing.assert_allclose(a.eps, b.eps, rtol=1e-9)
    np.testing.assert_allclose(a.tau, u * b.tau, rtol=1e-9)


@pytest.mark.parametrize("name", list(TABLE_II))
@given(alpha=alphas)
def test_shift_engine_reproduces_table_II(name, alpha):
    new = dict(BASE, **{name: BASE[name] * alpha})
    sh = shift(_collision(BASE), _collision(new))
    s, u = TABLE_II[name](alpha)
    assert sh.v_factor == pytest.approx(s, rel=1e-12)
    assert sh.tau_factor == pytest.approx(u, rel=1e-12)


@given(
    fE=st.floats(0.1, 10), fD=st.floats(0.1, 10), fd=st.floats(0.1, 10), frho=st.floats(0.2, 5),
    nu=st.floats(0.0, 0.49), target=st.sampled_from(list(physics.TARGETS)),
)
def test_shifted_base_curve_equals_recomputed_curve(fE, fD, fd, frho, nu, target):
    new = dict(BASE, E=BASE["E"] * fE, D=BASE["D"] * fD, d=BASE["d"] * fd, rho=BASE["rho"] * frho,
               nu=nu, target=target)
    sh = shift(_collision(BASE), _collision(new))
    v = np.logspace(-4, 4, 9)
    a = physics.collide(v, **new)
    b = physics.collide(v / sh.v_factor, **BASE)
    np.testing.assert_allclose(a.eps, b.eps, rtol=1e-9)
    np.testing.assert_allclose(a.tau, sh.tau_factor * b.tau, rtol=1e-9)
    np.testing.assert_allclose(a.delta_max, sh.delta_factor * b.delta_max, rtol=1e-9)
    parts = shift_by_parameter(_collision(BASE), _collision(new))
    prod = math.prod(p.v_factor for k, p in parts.items() if k != "combined")
    assert prod == pytest.approx(sh.v_factor, rel=1e-12)


def test_rule_in_words():
    sh = shift(_collision(BASE), _collision(dict(BASE, E=6e10)))
    assert sh.rule == "E x10: eps(v) right by 1000; tau(v) down by 10, right by 1000"


def test_ball_drop_to_free_spheres_is_a_left_shift_by_two():
    sh = shift(_collision(dict(BASE, target="plane")), _collision(BASE))
    assert sh.v_factor == pytest.approx(0.5, rel=1e-14)
    assert sh.tau_factor == pytest.approx(1.0, rel=1e-14)
    assert "left by 2" in sh.rule
    v = np.array([0.5, 4.43, 50.0])
    np.testing.assert_allclose(
        physics.restitution(v, **dict(BASE, target="free-sphere")),
        physics.restitution(2 * v, **dict(BASE, target="plane")), rtol=1e-12,
    )


@given(v=st.floats(1e-6, 1e4))
def test_target_types_order_A_B_C_D_at_equal_velocity(v):
    eps = [physics.restitution([v], **dict(BASE, target=t))[0] for t in physics.TARGETS]
    assert eps[0] > eps[1] > eps[2] > eps[3]


def test_stiffer_larger_heavier_dissipate_less():
    e0 = physics.restitution(V, **BASE)
    for name in ("E", "d", "rho"):
        assert np.all(physics.restitution(V, **dict(BASE, **{name: BASE[name] * 2})) > e0)
    assert np.all(physics.restitution(V, **dict(BASE, D=BASE["D"] * 2)) < e0)


def test_elastic_curves_shift_only_vertically():
    el = dict(BASE, D=0.0)
    sh = shift(_collision(el), _collision(dict(el, E=6e10)))
    assert sh.v_factor == 1.0
    np.testing.assert_allclose(
        physics.collision_time(V, **dict(el, E=6e10)), sh.tau_factor * physics.collision_time(V, **el), rtol=1e-12
    )
    with pytest.raises(ValueError, match="D = 0 on one side"):
        shift(_collision(el), _collision(BASE))
