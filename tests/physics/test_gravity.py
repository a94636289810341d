"""Ball drop with gravity (Sec. IV B, Fig. 5a): physics/gravity.py.

Reference values are derived independently: an SI integration of eq. 7 plus gravity that shares no
code with the reduced solver, the static force balance for delta_0, energy bookkeeping.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import physics
from physics import gravity as gr
from physics.geometry import sphere_mass

MCC = dict(E=6e9, nu=0.3, rho=1560.0)
G0 = gr.STANDARD_GRAVITY


def _si_contact(v, d, D, g, E=6e9, nu=0.3, rho=1560.0):
    """Independent SI integration of m x'' = m g - F_el - F_dis for a sphere on a plane (eqs. 2, 5, 7)."""
    m = math.pi * d**3 * rho / 6.0
    E_eff = E / (2.0 * (1.0 - nu**2))  # 1/E_eff = 2 (1 - nu^2)/E for equal materials
    r = d / 2.0

    def F(x, p):
        x = max(x, 0.0)
        return 4.0 / 3.0 * E_eff * math.sqrt(r) * x**1.5 + D * math.sqrt(r) * math.sqrt(x) * p

    def rhs(t, y):
        return [y[1], g - F(y[0], y[1]) / m]

    def end(t, y):
        return F(y[0], y[1]) / max(math.sqrt(max(y[0], 0.0)), 1e-300) if t > 0 else 1.0

    end.terminal, end.direction = True, -1
    t_el = 3.22 * (15 * m / (16 * E_eff * math.sqrt(r)) / v) ** 0.4
    sol = solve_ivp(rhs, (0, 10 * t_el), [0.0, v], method="DOP853", rtol=1e-12, atol=1e-30,
                    events=end, first_step=t_el * 1e-6)
    x, p = sol.y_events[0][0]
    return -p / v, x


@pytest.mark.parametrize("d,D,v", [(0.01, 12000.0, 4.43), (1e-3, 12000.0, 0.05), (1e-4, 3000.0, 0.01)])
def test_reduced_gravity_contact_matches_si_integration(d, D, v):
    """x'' = -x^{3/2} - beta sqrt(x) x' + G with G = g k^(-2/5) v^(-6/5) is eq. 7 plus gravity."""
    eps_si, xend_si = _si_contact(v, d, D, G0)
    c = gr.restitution_with_gravity([v], d=d, D=D, g=G0, **MCC)
    assert c.rebounds[0]
    assert c.eps[0] == pytest.approx(eps_si, rel=1e-7)
    col = physics.Collision(physics.Material(D=D, **MCC), d=d, target="plane")
    L = (v * v / col.geometry.k) ** 0.4
    r = gr.solve_contact_gravity(float(c.beta[0]), float(c.G[0]))
    assert r.x_end * L == pytest.approx(xend_si, rel=1e-6)


def test_gravity_group_is_reduced_equilibrium_overlap():
    """G = (delta_0 / L)^(3/2): a second, independent route to the same number."""
    col = physics.Collision(physics.Material(D=12000, **MCC), d=1e-3, target="plane")
    v = 0.7
    L = (v * v / col.geometry.k) ** 0.4
    assert float(gr.gravity_group(col.geometry, v)) == pytest.approx(
        (gr.equilibrium_overlap(col.geometry) / L) ** 1.5, rel=1e-12)


def test_vanishing_gravity_gives_the_master_curve():
    v = np.array([0.1, 1.0, 4.43])
    c = gr.restitution_with_gravity(v, d=0.01, D=12000, g=1e-12, **MCC)
    ref = physics.restitution(v, target="plane", d=0.01, D=12000, method="direct", **MCC)
    np.testing.assert_allclose(c.eps, ref, rtol=1e-8)


def test_gravity_breaks_the_size_scaling():
    """Fig. 5: without gravity d -> d/10 shifts eps(v) left by 1e5 exactly; with gravity it does not."""
    kw = dict(D=12000.0, **MCC)
    v = 1e-3
    big = gr.restitution_with_gravity([v * 1e5], d=0.01, **kw)
    small = gr.restitution_with_gravity([v], d=1e-3, **kw)
    assert big.beta[0] == pytest.approx(small.beta[0], rel=1e-12)  # same beta ...
    assert small.G[0] / big.G[0] == pytest.approx(10 ** 5.0, rel=1e-9)  # ... G 1e5 larger
    assert abs(small.eps[0] - big.eps[0]) > 1e-3


def test_energy_balance_of_one_contact():
    """1/2 = W + eps^2/2 + (2/5) x_end^(5/2) - G x_end at separation."""
    for beta, G in [(0.15, 3e-5), (2.0, 1e-3), (0.01, 0.05)]:
        r = gr.solve_contact_gravity(beta, G)
        assert r.separates
        assert abs(r.energy_residual) < 1e-9


def test_rebound_sequence_bookkeeping():
    """Flight: v_{n+1}^2 = eps_n^2 v_n^2 - 2 g delta_end; overall g H - v_f^2/2 = W + elastic left behind."""
    d, D = 1e-3, 12000.0
    r = gr.drop(d=d, D=D, **MCC)
    assert r.H == pytest.approx(100 * d)
    assert len(r.rebounds) > 3
    assert r.rebounds[0].v == pytest.approx(math.sqrt(2 * G0 * 0.1))
    vs = [b.v for b in r.rebounds] + [r.v_final]
    for b, v_next in zip(r.rebounds, vs[1:]):
        assert v_next**2 == pytest.approx(b.eps**2 * b.v**2 - 2 * G0 * b.delta_end, rel=1e-12)
    k = physics.Collision(physics.Material(D=D, **MCC), d=d).geometry.k
    left = sum(0.4 * k * b.delta_end**2.5 for b in r.rebounds)
    assert G0 * r.H - 0.5 * r.v_final**2 == pytest.approx(r.energy_dissipated + left, rel=1e-8)


def test_cutoff_velocity_separates_rebound_from_contact():
    kw = dict(d=1e-3, D=12000.0, **MCC)
    r = gr.drop(**kw)
    vc = r.v_cutoff
    c = gr.restitution_with_gravity([vc * 1.001, vc / 1.001], **kw)
    assert c.rebounds.tolist() == [True, False]
    assert np.isnan(c.eps[1])
    assert r.rebounds[-1].v > vc > r.v_final
    # below the cutoff every impact stays; a decade above, every impact rebounds
    c = gr.restitution_with_gravity(np.geomspace(vc / 100, vc / 1.01, 5), **kw)
    assert not c.rebounds.any()
    c = gr.restitution_with_gravity(np.geomspace(vc * 1.01, vc * 10, 5), **kw)
    assert c.rebounds.all()


def test_delta0_from_force_balance_and_settling():
    """m g = (4/3) E_eff sqrt(r_eff) delta_0^(3/2), and the damped oscillation tends to it."""
    d, D = 1e-3, 12000.0
    m = sphere_mass(d, MCC["rho"])
    E_eff = MCC["E"] / (2 * (1 - MCC["nu"] ** 2))
    delta0 = (m * G0 / (4 / 3 * E_eff * math.sqrt(d / 2))) ** (2 / 3)
    r = gr.drop(d=d, D=D, **MCC)
    assert r.delta_0 == pytest.approx(delta0, rel=1e-12)
    tr = gr.settle(r.v_final, d=d, D=D, periods=40, **MCC)
    assert tr.delta_0 == pytest.approx(delta0, rel=1e-12)
    assert tr.delta[-1] == pytest.approx(delta0, rel=1e-3)
    assert tr.F_contact[-1] == pytest.approx(1.0, rel=1e-3)
    assert tr.delta.max() > 1.2 * delta0  # it did oscillate on the way
    with pytest.raises(ValueError, match="v = "):
        gr.settle(10 * r.v_cutoff, d=d, D=D, **MCC)


def test_fig5a_one_rebound_of_the_01mm_sphere_needs_the_pi_convention():
    """Sec. IV B: 'the smallest particle experiences only one rebound' (0.1 mm, H = 100 d).

    With D = 12000 Pa s read literally in eq. 5 it rebounds three times; with the damping pi times
    larger (the paper's eq. 9 without its pi, see assets/findings-sec4.md) exactly once. The
    printed eps = 0.0045 is not reproduced (0.0041 here).
    """
    assert len(gr.drop(d=1e-4, D=12000.0, **MCC).rebounds) == 3
    once = gr.drop(d=1e-4, D=12000.0 * math.pi, **MCC)
    assert len(once.rebounds) == 1
    assert once.rebounds[0].eps == pytest.approx(0.0041, abs=1e-4)
    assert len(gr.drop(d=1e-3, D=12000.0 * math.pi, **MCC).rebounds) > 1


def test_one_contact_is_cheap_enough_to_integrate_directly(monkeypatch):
    """A work budget, not a clock: each contact costs at most 2000 right-hand-side evaluations (about
    600 measured; ~30 ms on this machine), so a drop of many rebounds stays interactive."""
    nfev = []
    real = gr.solve_ivp

    def counting(*a, **kw):
        sol = real(*a, **kw)
        nfev.append(sol.nfev)
        return sol

    monkeypatch.setattr(gr, "solve_ivp", counting)
    for b in (0.01, 0.15, 1.0, 10.0):
        nfev.clear()
        gr.solve_contact_gravity(b, 1e-4)
        assert 0 < sum(nfev) <= 2000, (b, nfev)


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="D = 0"):
        gr.drop(d=1e-3, D=0.0, **MCC)
    with pytest.raises(ValueError, match="H = -1"):
        gr.drop(d=1e-3, D=1.0, H=-1.0, **MCC)
    with pytest.raises(ValueError, match="beta"):
        gr.solve_contact_gravity(-1.0, 0.1)


def test_cli_drop_json(capsys):
    import json

    from physics.cli import main

    rc = main(["drop", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-4", "--D", "12000", "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) >= {"rebounds", "v_cutoff", "delta_0"}
    assert out["rebounds"][0]["v"] == pytest.approx(math.sqrt(2 * G0 * 0.01))
    assert all(set(r) == {"v", "eps", "eps_rebound"} for r in out["rebounds"])
    rc = main(["drop", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-4", "--D", "-1"])
    assert rc == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "D = -1" in err
