"""The ball drop with gravity for every damping law of the registry (physics.gravity, physics.laws).

Each law's contact under gravity is ``x'' = -x^(3/2) - b x^alpha x' + G``; checked here against
energy conservation without damping, against the law's own no-gravity eps (master table or its
direct solve) as ``g -> 0``, and against a direct integration of the SI equation of motion written
here from :func:`physics.laws.force` alone.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import physics
from physics import gravity, laws
from physics.api import Collision, Material

MAT = dict(E=6e9, nu=0.3, rho=1560.0)
D_SPHERE = 1e-4

#: One parameter set per law giving a group of order 0.3 at v = V_REF (eps ~ 0.6-0.8): D [Pa s],
#: eta0 in the law's unit, or eps0.
V_REF = 0.01


def _params(law: str) -> dict:
    lw = laws.LAWS[law]
    name = lw.params[0].name
    if name == "eps0":
        return {"eps0": 0.7}
    # the group is linear in the coefficient: scale a unit coefficient to b = 0.3 at V_REF
    col = Collision(Material(**MAT, D=1.0 if name == "D" else 0.0), d=D_SPHERE, target="plane", damping=law,
                    **({} if name == "D" else {name: 1.0}))
    return {name: 0.3 / float(col.group(V_REF))}


def _collision(law: str, **p) -> Collision:
    D = p.pop("D", 0.0)
    return Collision(Material(**MAT, D=D), d=D_SPHERE, target="plane", damping=law, **p)


def test_every_registered_law_has_the_ball_drop():
    assert set(gravity.gravity_laws()) == set(laws.names())


@pytest.mark.parametrize("law", laws.names())
def test_undamped_contact_conserves_energy(law):
    """b = 0 (D = 0, eta0 = 0): the contact ends with the overlap at the impact speed, no work done."""
    for G in (1e-3, 0.1):
        r = gravity.solve_contact_gravity(0.0, G, law=law, rtol=1e-12)
        assert r.separates and r.clears and r.work == 0.0
        assert r.eps == pytest.approx(1.0, abs=1e-9)
        assert r.x_end == pytest.approx(0.0, abs=1e-9)
        assert abs(r.energy_residual) < 1e-9
    # with damping, the dissipated work closes the energy balance at separation
    r = gravity.solve_contact_gravity(0.5, 0.05, law=law, rtol=1e-12)
    assert r.separates and r.work > 0.01
    assert abs(r.energy_residual) < 1e-9


@pytest.mark.parametrize("law", [n for n in laws.names() if laws.LAWS[n].params[0].name in ("D", "eta0")])
def test_a_zero_coefficient_is_a_zero_group_and_conserves_energy(law):
    name = laws.LAWS[law].params[0].name
    col = _collision(law, **{name: 0.0})
    v = 1e-3
    b = float(col.group(v))
    G = float(gravity.gravity_group(col.geometry, v))
    assert b == 0.0 and G > 1e-3
    r = gravity.solve_contact_gravity(b, G, law=law, rtol=1e-12)
    assert r.eps_rebound == pytest.approx(1.0, abs=1e-9)
    assert gravity.cutoff_velocity(**MAT, d=D_SPHERE, damping=law, **{name: 0.0}) == 0.0


@pytest.mark.parametrize("law", laws.names())
def test_single_bounce_eps_tends_to_the_no_gravity_eps_as_g_vanishes(law):
    p = _params(law)
    v = np.array([V_REF, 3.0 * V_REF])
    eps0 = physics.collide(v, target="plane", d=D_SPHERE, damping=law, **MAT, **p).eps  # master table
    diffs = []
    for g in (10.0, 0.1, 1e-3, 1e-7):
        c = gravity.restitution_with_gravity(v, **MAT, d=D_SPHERE, damping=law, g=g, rtol=1e-12, **p)
        assert np.all(c.rebounds)
        diffs.append(np.max(np.abs(c.eps - eps0) / eps0))
    # gravity's effect falls in proportion to g (first order in G), down to the table's accuracy
    assert diffs[0] > 1e-6
    assert diffs[1] < diffs[0] / 30 and diffs[2] < diffs[1] / 30
    assert diffs[-1] < 2e-9, diffs


def _si_contact(col: Collision, v: float, g: float):
    """eps at separation, overlap there and contact time from the SI force alone."""
    geom, lw = col.geometry, col.law
    m = geom.m_eff
    vals = col.values
    L = (v * v / geom.k) ** 0.4

    def rhs(t, y):
        return [y[1], g - float(lw.force(geom, vals, y[0], y[1])) / m]

    def force_zero(t, y):
        return float(lw.force(geom, vals, y[0], y[1])) if y[1] < 0.0 else 1.0

    force_zero.terminal = True
    force_zero.direction = -1
    T = L / v
    sol = solve_ivp(rhs, (0.0, 100.0 * T), [0.0, v], method="DOP853", rtol=1e-12, atol=[1e-16 * L, 1e-16 * v],
                    events=force_zero)
    assert sol.status == 1
    delta_end, rate = sol.y_events[0][0]
    return -rate / v, delta_end, sol.t_events[0][0]


@pytest.mark.parametrize("law", laws.names())
def test_against_a_direct_si_integration_of_the_law_force(law):
    p = _params(law)
    col = _collision(law, **dict(p))
    # a slow impact, where the weight matters: G of order 0.03
    v = (gravity.STANDARD_GRAVITY * col.geometry.k ** -0.4 / 0.03) ** (1.0 / 1.2)
    eps_si, delta_end_si, tau_si = _si_contact(col, v, gravity.STANDARD_GRAVITY)
    c = gravity.restitution_with_gravity(np.array([v]), **MAT, d=D_SPHERE, damping=law, rtol=1e-12, **p)
    r = gravity.solve_contact_gravity(float(c.beta[0]), float(c.G[0]), law=law, rtol=1e-12)
    L = (v * v / col.geometry.k) ** 0.4
    assert float(c.eps[0]) == pytest.approx(eps_si, rel=1e-7)
    assert r.x_end * L == pytest.approx(delta_end_si, rel=1e-6)
    assert r.tau * L / v == pytest.approx(tau_si, rel=1e-7)
    # gravity is visible at this G: the no-gravity eps differs by far more than the tolerance
    eps_free = float(physics.collide(np.array([v]), target="plane", d=D_SPHERE, damping=law, **MAT, **p).eps[0])
    assert abs(eps_free - eps_si) > 1e-3 * eps_si


@pytest.mark.parametrize("law, p", [("velocity", {"eta0": None}), ("prescribed", {"eps0": 0.5})])
def test_a_drop_of_every_form_comes_to_rest_within_its_bound(law, p):
    """The dashpot (alpha = 0) and eq. 6 (alpha = 1/4, a flat eps(v)) from a 1 mm drop: a finite series."""
    if "eta0" in p:
        p = _params(law)
        p["eta0"] *= 3.0
    cost = gravity.drop_cost(**MAT, d=D_SPHERE, H=1e-3, damping=law, **p)
    r = gravity.drop(**MAT, d=D_SPHERE, H=1e-3, damping=law, **p)
    assert r.stopped == "rest" and 1 <= len(r.rebounds) <= cost.contacts
    assert math.isfinite(cost.rebounds) and cost.rebounds >= len(r.rebounds)  # the series' upper estimate
    vs = [b.v for b in r.rebounds] + [r.v_final]
    assert all(b < a for a, b in zip(vs, vs[1:]))
    assert all(0.0 < b.eps_rebound < b.eps < 1.0 for b in r.rebounds)
    assert r.v_final < r.v_cutoff * (1 + 1e-5)
    # the energy: g H = v_final^2 / 2 + the dissipated work + the elastic energy left at each separation
    k = _collision(law, **dict(p)).geometry.k
    left = sum(0.4 * k * b.delta_end ** 2.5 for b in r.rebounds)
    assert gravity.STANDARD_GRAVITY * 1e-3 == pytest.approx(0.5 * r.v_final**2 + r.energy_dissipated + left, rel=1e-7)


def test_a_law_without_the_ball_drop_is_refused_naming_the_supported_ones():
    toy = laws.DampingLaw("toy_nograv", "toy law", "a test", laws.FORMS["sqrt"],
                          (laws.Parameter("eta0", "kg/(m^0.5 s)", 0.0, math.inf, "toy coefficient"),),
                          lambda g, p: p["eta0"])
    laws.register(toy)
    try:
        assert "toy_nograv" not in gravity.gravity_laws()
        with pytest.raises(ValueError, match=r"damping = 'toy_nograv' has no ball drop.*valid: hkk, prescribed"):
            gravity.drop(**MAT, d=D_SPHERE, damping="toy_nograv", eta0=1.0)
        with pytest.raises(ValueError, match="toy_nograv"):
            gravity.solve_contact_gravity(0.3, 0.01, law="toy_nograv")
    finally:
        laws.unregister("toy_nograv")


def test_a_lossless_parameter_is_refused_for_a_drop():
    with pytest.raises(ValueError, match=r"eta0 = 0.0 is out of range for a ball drop \(damping = 'velocity'\)"):
        gravity.drop(**MAT, d=D_SPHERE, damping="velocity", eta0=0.0)


def _clears_without_barrier(law: str, b: float, G: float) -> bool:
    """Follow the reduced contact to its end with no sticking proof: separation (force zero), then the
    climb to delta = 0 (eps^2 > 2 G x_end); a contact whose energy stays below zero never clears."""
    form = laws.LAWS[law].form

    def rhs(t, y):
        return [y[1], G - float(form.force(y[0], y[1], b))]

    def sep(t, y):
        return float(form.force(y[0], y[1], b)) if y[1] < 0.0 else 1.0

    sep.terminal, sep.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 2000.0), [0.0, 1.0], method="DOP853", rtol=1e-11, atol=1e-14, events=sep)
    if sol.status != 1:
        return False
    x, p = sol.y_events[0][0]
    return p * p > 2.0 * G * max(x, 0.0)


@pytest.mark.parametrize("law, b", [("velocity", 0.4), ("velocity", 3.0), ("prescribed", 0.5), ("prescribed", 2.0),
                                     ("hkk", 2.0)])
def test_the_sticking_proof_agrees_with_following_the_contact_to_its_end(law, b):
    """Near the cutoff the sticking barrier (x below X_c with too little energy) decides early; it
    must agree with the contact followed without it."""
    Gs = np.geomspace(1e-3, 3.0, 14)
    got = [gravity.solve_contact_gravity(b, float(G), law=law, rtol=1e-11).clears for G in Gs]
    want = [_clears_without_barrier(law, b, float(G)) for G in Gs]
    assert got == want
    assert any(got) and not all(got)  # the scan crosses the cutoff


def test_below_the_cutoff_a_dashpot_settles_at_the_static_overlap():
    p = _params("velocity")
    vc = gravity.cutoff_velocity(**MAT, d=D_SPHERE, damping="velocity", **p)
    s = gravity.settle(0.5 * vc, **MAT, d=D_SPHERE, damping="velocity", periods=40, **p)
    assert s.delta[-1] == pytest.approx(s.delta_0, rel=1e-9)  # (g/k)^(2/3): the weight on Hertz's spring
    assert float(np.mean(s.F_contact[-50:])) == pytest.approx(1.0, rel=1e-9)
    with pytest.raises(ValueError, match=r"v = .* m/s is out of range; valid range: below the cutoff"):
        gravity.settle(2.0 * vc, **MAT, d=D_SPHERE, damping="velocity", **p)
