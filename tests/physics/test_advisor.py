"""Time-step advisor: the advised fixed leap-frog step really keeps eps within tol.

The check is independent of the advisor's own machinery: random (d, v) points of the user's box are
turned into beta and T with physics.reduced directly, the fixed-step scheme is run at dt / T, and its
eps is compared with adaptive DOP853 integration (not the master tables the advisor uses).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from physics.advisor import advise_step, fixed_step_error
from physics.geometry import TARGETS, target_geometry
from physics.integrate import solve_fixed_step, solve_reduced
from physics.reduced import beta as beta_of, time_scale

ROOT = Path(__file__).resolve().parents[2]


def _case(rng):
    """A random material, size range, velocity range, target, criterion and tolerance (moderate beta)."""
    while True:
        kw = dict(E=10 ** rng.uniform(6, 11), nu=rng.uniform(0.0, 0.49), rho=10 ** rng.uniform(2.5, 4.3),
                  D=float(rng.choice([0.0, *(10 ** rng.uniform(0, 6, 5))])))
        d_min = 10 ** rng.uniform(-5, -1)
        v_min = 10 ** rng.uniform(-2, 1)
        kw.update(d_min=d_min, d_max=d_min * 10 ** rng.uniform(0, 1), v_min=v_min, v_max=v_min * 10 ** rng.uniform(0, 2),
                  target=str(rng.choice(list(TARGETS))), criterion=str(rng.choice(["force", "overlap"])),
                  tol=float(rng.choice([1e-2, 3e-3, 1e-3])))
        g = target_geometry(kw["target"], E=kw["E"], nu=kw["nu"], rho=kw["rho"], d=kw["d_min"])
        b_hi = float(beta_of(g, kw["D"], kw["v_max"]))
        if b_hi < (300.0 if kw["criterion"] == "force" else 30.0):
            return kw


def _eps_error(kw, d, v, dt):
    g = target_geometry(kw["target"], E=kw["E"], nu=kw["nu"], rho=kw["rho"], d=d)
    b = float(beta_of(g, kw["D"], v))
    T = float(time_scale(g, v))
    ref = solve_reduced(b, criterion=kw["criterion"]).eps
    fs = solve_fixed_step(b, dt=dt / T, criterion=kw["criterion"]).eps
    return abs(fs / ref - 1.0)


@pytest.mark.parametrize("n", [20, pytest.param(50, marks=pytest.mark.exhaustive)])
def test_advice_holds_for_random_cases(n):
    rng = np.random.default_rng(20110823)
    doubled_fails = 0
    for i in range(n):
        kw = _case(rng)
        a = advise_step(**kw)
        assert a.dt > 0 and a.max_error <= kw["tol"]
        # corners and two random interior points of the (d, v) box
        pts = [(kw["d_min"], kw["v_max"]), (kw["d_max"], kw["v_min"])]
        for _ in range(2):
            pts.append((kw["d_min"] * (kw["d_max"] / kw["d_min"]) ** rng.uniform(),
                        kw["v_min"] * (kw["v_max"] / kw["v_min"]) ** rng.uniform()))
        errs = [_eps_error(kw, d, v, a.dt) for d, v in pts]
        assert max(errs) <= kw["tol"], (i, kw, a, errs)
        # not over-cautious: the stated factor (at most 2) makes the error exceed tol at the worst beta
        assert 1.0 < a.conservatism <= 2.0, (i, kw, a)
        T_w = a.steps_per_elastic_collision * a.dt / 3.2180654597190435
        assert fixed_step_error(a.worst_beta, a.conservatism * a.dt / T_w, kw["criterion"]) > kw["tol"]
        doubled_fails += fixed_step_error(a.worst_beta, 2.0 * a.dt / T_w, kw["criterion"]) > kw["tol"]
    assert doubled_fails >= 0.9 * n  # twice the advised step fails in (nearly) every case


def test_T_beta_identity():
    """T beta = 3 D / (4 E_eff) for every size, velocity and target (the advisor's reduction to beta)."""
    for target in TARGETS:
        for d, v in ((1e-6, 1e-3), (1e-2, 30.0)):
            g = target_geometry(target, E=6e9, nu=0.3, rho=1560.0, d=d)
            lhs = float(time_scale(g, v) * beta_of(g, 12000.0, v))
            assert lhs == pytest.approx(3 * 12000.0 / (4 * g.E_eff), rel=1e-13)


def test_elastic_case_uses_the_fastest_collision():
    a = advise_step(E=6e9, nu=0.3, rho=1560.0, D=0.0, d_min=1e-3, d_max=1e-2, v_min=0.1, v_max=10.0, tol=1e-3)
    assert a.beta_min == a.beta_max == 0.0
    g = target_geometry("plane", E=6e9, nu=0.3, rho=1560.0, d=1e-3)
    assert a.tau_min == pytest.approx(3.2180654597190435 * float(time_scale(g, 10.0)), rel=1e-12)
    assert _eps_error(dict(E=6e9, nu=0.3, rho=1560.0, D=0.0, target="plane", criterion="force"), 1e-3, 10.0, a.dt) <= 1e-3


def test_tighter_tolerance_needs_smaller_step():
    kw = dict(E=6e9, nu=0.3, rho=1560.0, D=12000.0, d_min=1e-3, d_max=1e-2, v_min=0.1, v_max=10.0)
    a, b = advise_step(tol=1e-2, **kw), advise_step(tol=1e-4, **kw)
    assert b.dt < a.dt / 10  # order ~1.5: a factor 100 in tol costs ~ 100^(1/1.5) = 22 in dt


@pytest.mark.parametrize("bad,name", [
    (dict(tol=0.5), "tol"), (dict(tol=1e-9), "tol"), (dict(d_max=1e-5), "d_max"), (dict(v_max=0.01), "v_max"),
    (dict(E=0.0), "E"), (dict(D=-1.0), "D"), (dict(nu=0.5), "nu"), (dict(target="wall"), "target"),
    (dict(criterion="overlap", D=1e9), "beta"),
])
def test_bad_input_refused(bad, name):
    kw = dict(E=6e9, nu=0.3, rho=1560.0, D=12000.0, d_min=1e-4, d_max=1e-3, v_min=0.1, v_max=1.0)
    kw.update(bad)
    with pytest.raises(ValueError, match=name):
        advise_step(**kw)


CLI = [sys.executable, "-m", "physics", "advise-step", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--D", "12000",
       "--d-min", "1e-3", "--d-max", "1e-2", "--v-min", "0.1", "--v-max", "10", "--target", "plane"]


def test_cli_json_matches_api():
    out = subprocess.run(CLI + ["--tol", "1e-3", "--json"], cwd=ROOT, capture_output=True, text=True, check=True)
    got = json.loads(out.stdout)
    a = advise_step(E=6e9, nu=0.3, rho=1560.0, D=12000.0, d_min=1e-3, d_max=1e-2, v_min=0.1, v_max=10.0, tol=1e-3)
    assert got["dt"] == pytest.approx(a.dt, rel=1e-12)
    assert got["steps_per_collision"] == pytest.approx(a.steps_per_collision, rel=1e-12)


def test_cli_bad_input_one_line_exit_2():
    out = subprocess.run(CLI + ["--tol", "2"], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "tol" in lines[0] and "valid range" in lines[0]
