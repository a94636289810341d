"""A bounce's two restitution coefficients: at separation (force zero) and from the rebound (delta = 0).

The reference is an independent SI integration of eq. 7 plus gravity that follows the sphere past
separation (contact force zero, still deformed) through its free climb to ``delta = 0``.
"""

from __future__ import annotations

import json
import math

import pytest
from scipy.integrate import solve_ivp

from physics import gravity as gr
from physics.cli import main
from physics.fitting import fit_csv

MCC = dict(E=6e9, nu=0.3, rho=1560.0)
G0 = gr.STANDARD_GRAVITY


def _si_bounce(v, d, D, g=G0, E=6e9, nu=0.3, rho=1560.0):
    """(speed at separation, speed back at delta = 0) / v by direct SI integration."""
    m = math.pi * d**3 * rho / 6.0
    E_eff = E / (2.0 * (1.0 - nu**2))
    r = d / 2.0

    def F(x, p):
        x = max(x, 0.0)
        return 4.0 / 3.0 * E_eff * math.sqrt(r) * x**1.5 + D * math.sqrt(r) * math.sqrt(x) * p

    def end(t, y):  # contact force over sqrt(delta): changes sign when the total force does
        return F(y[0], y[1]) / max(math.sqrt(max(y[0], 0.0)), 1e-300) if t > 0 else 1.0

    end.terminal, end.direction = True, -1
    t_el = 3.22 * (15 * m / (16 * E_eff * math.sqrt(r)) / v) ** 0.4
    sol = solve_ivp(lambda t, y: [y[1], g - F(y[0], y[1]) / m], (0, 10 * t_el), [0.0, v], method="DOP853",
                    rtol=1e-12, atol=1e-30, events=end, first_step=t_el * 1e-6)
    x, p = sol.y_events[0][0]

    def clear(t, y):
        return y[0]

    clear.terminal, clear.direction = True, -1
    fly = solve_ivp(lambda t, y: [y[1], g], (0, 10 * t_el), [x, p], method="DOP853", rtol=1e-12, atol=1e-30,
                    events=clear)  # free flight: the contact force stays zero (physics.gravity)
    return -p / v, -fly.y_events[0][0][1] / v


def test_cli_drop_json_reports_both_eps_per_bounce(capsys):
    d, D = 1e-4, 3000.0
    assert main(["drop", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", str(d), "--D", str(D),
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    bounces = out["rebounds"]
    assert len(bounces) >= 5
    vs = [b["v"] for b in bounces] + [out["v_final"]]
    for b, v_next in zip(bounces, vs[1:]):
        assert b["eps_rebound"] == pytest.approx(v_next / b["v"], rel=1e-12)  # what a drop test measures
        assert b["eps_rebound"] < b["eps"]
    for b in (bounces[0], bounces[-1]):
        sep, reb = _si_bounce(b["v"], d, D)
        assert b["eps"] == pytest.approx(sep, rel=1e-7)
        assert b["eps_rebound"] == pytest.approx(reb, rel=1e-7)
    # the first (fast) bounce hardly tells them apart; the last (slow) one by more than 10 %
    assert 1 - bounces[0]["eps_rebound"] / bounces[0]["eps"] < 1e-3
    assert 1 - bounces[-1]["eps_rebound"] / bounces[-1]["eps"] > 0.1


def test_cli_drop_table_names_both(capsys):
    assert main(["drop", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-3", "--D", "12000"]) == 0
    out = capsys.readouterr().out
    assert "eps_rebound" in out and "at separation" in out and "sqrt(h/H)" in out


def test_fit_says_which_eps_its_input_is(tmp_path):
    hh = tmp_path / "hh.csv"
    hh.write_text("H,h\n1,0.36\n0.5,0.19\n0.2,0.08\n")
    ve = tmp_path / "ve.csv"
    ve.write_text("v,eps\n4.43,0.6\n3.13,0.63\n1.98,0.66\n")
    kw = dict(E=6e9, nu=0.3, rho=1560.0, d=0.01)
    r = fit_csv(hh, **kw)
    assert r.eps_input == "eps_rebound" and r.to_dict()["eps_input"] == "eps_rebound"
    assert any("sqrt(h/H) is eps_rebound" in n for n in r.notes())
    r2 = fit_csv(ve, **kw)
    assert r2.eps_input == "eps as given" and any("as given" in n for n in r2.notes())
