"""Table I and the effective-parameter conventions of Sec. III A."""

import math

import pytest

from physics.geometry import TARGETS, Body, pair, reduced_coefficients, sphere, target_geometry

E, NU, RHO, D_, d = 6e9, 0.3, 1560.0, 12000.0, 1e-4

# Table I as printed: (m_eff / m, r_eff / d, E*/E, D*/D). Checked against the derivation, not used by it.
TABLE_I = {
    "fixed-sphere": (1.0, 0.25, 2.0, 3.0),
    "plane": (1.0, 0.5, 2.0 * math.sqrt(2), 3.0 * math.sqrt(2)),
    "free-sphere": (0.5, 0.25, 4.0, 6.0),
    "free-cylinder": (0.5, 0.5, 4.0 * math.sqrt(2), 6.0 * math.sqrt(2)),
}


@pytest.mark.parametrize("target", list(TABLE_I))
def test_table_I_rows_follow_from_the_pair_conventions(target):
    m = math.pi * d**3 * RHO / 6
    g = target_geometry(target, E=E, nu=NU, rho=RHO, d=d)
    me, re_, es, ds = TABLE_I[target]
    assert g.m_eff == pytest.approx(me * m, rel=1e-14)
    assert g.r_eff == pytest.approx(re_ * d, rel=1e-14)
    assert g.E_eff == pytest.approx(E / (2 * (1 - NU**2)), rel=1e-14)
    E_star, D_star = reduced_coefficients(target, E=E, nu=NU, rho=RHO, d=d, D=D_)
    assert E_star == pytest.approx(es * E, rel=1e-13)
    assert D_star == pytest.approx(ds * D_, rel=1e-13)


def test_registry_letters_and_order():
    assert [t.letter for t in TARGETS.values()] == ["A", "B", "C", "D"]


def test_general_pair_of_different_materials():
    b1 = Body(radius=1e-3, mass=2e-6, E=1e9, nu=0.2)
    b2 = Body(radius=3e-3, mass=6e-6, E=3e9, nu=0.4)
    g = pair(b1, b2)
    assert g.r_eff == pytest.approx(0.75e-3)
    assert g.m_eff == pytest.approx(1.5e-6)
    assert 1 / g.E_eff == pytest.approx((1 - 0.04) / 1e9 + (1 - 0.16) / 3e9)
    assert pair(b2, b1) == g  # swapping the bodies changes nothing (text after eq. 2)


def test_two_planes_or_two_fixed_bodies_are_refused():
    plane = Body(radius=math.inf, mass=math.inf, E=E, nu=NU)
    with pytest.raises(ValueError, match="radius"):
        pair(Body(radius=math.inf, mass=1.0, E=E, nu=NU), plane)
    with pytest.raises(ValueError, match="mass"):
        pair(Body(radius=1.0, mass=math.inf, E=E, nu=NU), plane)


@pytest.mark.parametrize(
    "kw, name",
    [
        (dict(E=0.0), "E"), (dict(E=float("nan")), "E"), (dict(E=-1.0), "E"),
        (dict(nu=0.5), "nu"), (dict(nu=-0.1), "nu"), (dict(rho=0.0), "rho"),
        (dict(d=-1e-3), "d"), (dict(d=float("inf")), "d"),
    ],
)
def test_bad_material_inputs_name_the_parameter(kw, name):
    args = dict(E=E, nu=NU, rho=RHO, d=d) | kw
    with pytest.raises(ValueError, match=rf"^{name} = .*valid range"):
        target_geometry("plane", **args)


def test_unknown_target_lists_the_valid_ones():
    with pytest.raises(ValueError, match="target = 'wall'.*fixed-sphere, plane, free-sphere, free-cylinder"):
        target_geometry("wall", E=E, nu=NU, rho=RHO, d=d)


def test_sphere_mass():
    assert sphere(0.02, 1000.0, E, NU).mass == pytest.approx(4 / 3 * math.pi * 0.01**3 * 1000.0)
