"""``python -m physics dem``: the LAMMPS input reproduces the collision to the predicted step error.

LAMMPS runs the printed input (when the ``lammps`` package is installed); its eps equals the
velocity-Verlet replica of :mod:`physics.verlet` to round-off and lies within the predicted error
bound of this model's exact eps. Without LAMMPS the mapping is checked by its limits: the replica
converges to the master curve as the step shrinks, at first order.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import physics
from physics import dem, verlet
from physics.advisor import advise_step, fixed_step_error
from physics.cli import main
from physics.experiment import eps_of_beta

from tests.physics.lammps_engine import run_variable

MCC = ["--E", "6e9", "--nu", "0.3", "--rho", "1560"]
STEEL = ["--E", "2e11", "--nu", "0.28", "--rho", "7800"]
GLASS = ["--E", "6.3e10", "--nu", "0.23", "--rho", "2500"]


def _dem(capsys, *args):
    rc = main(["dem", "--engine", "lammps", *args, "--json"])
    out = capsys.readouterr()
    assert rc == 0, out.err
    return json.loads(out.out)


CASES = [  # materials, sizes, velocities, both targets, calibrated and given D, both end criteria
    (["--target", "plane", *MCC, "--d", "1e-3", "--eps", "0.6", "--v-at", "1"]),
    (["--target", "free-sphere", *MCC, "--d", "1e-4", "--D", "1500", "--v-at", "0.5"]),
    (["--target", "plane", *STEEL, "--d", "1e-2", "--eps", "0.9", "--v-at", "3", "--tol", "1e-4"]),
    (["--target", "free-sphere", *GLASS, "--d", "2e-3", "--eps", "0.8", "--v-at", "0.2"]),
    (["--target", "fixed-sphere", *STEEL, "--d", "5e-3", "--D", "3e5", "--v-at", "2"]),
    (["--target", "plane", *MCC, "--d", "1e-3", "--eps", "0.6", "--v-at", "1", "--criterion", "overlap"]),
]


@pytest.mark.parametrize("args", CASES, ids=lambda a: "-".join(a[1:2] + a[a.index("--d") + 1:a.index("--d") + 2]))
def test_lammps_gives_the_predicted_eps(capsys, args):
    r = _dem(capsys, *args)
    assert {"input", "D", "coeff", "dt", "steps_per_collision", "eps", "eps_engine", "error_bound"} <= r.keys()
    eps_lammps = run_variable(r["input"], "eps")
    assert eps_lammps == pytest.approx(r["eps_engine"], rel=1e-8)  # LAMMPS is the replica, step for step
    assert abs(eps_lammps / r["eps"] - 1.0) <= r["error_bound"] <= r["tol"]
    if "--eps" in args:  # the calibrated D gives the measured eps in the model
        assert r["eps"] == pytest.approx(float(args[args.index("--eps") + 1]), rel=1e-9)


def test_input_lines_name_the_lammps_model(capsys):
    plane = _dem(capsys, "--target", "plane", *MCC, "--d", "1e-3", "--D", "5000", "--v-at", "1")
    pair = _dem(capsys, "--target", "free-sphere", *MCC, "--d", "1e-3", "--D", "5000", "--v-at", "1")
    m = math.pi * 1e-3**3 * 1560 / 6
    assert plane["coeff"] == pytest.approx(5000 / m, rel=1e-12)  # D / m_eff, wall: m_eff = m
    assert pair["coeff"] == pytest.approx(2 * 5000 / m, rel=1e-12)  # two spheres: m_eff = m/2
    assert "fix wall all wall/gran granular hertz/material 6000000000" in plane["input"]
    assert "limit_damping zplane 0.0 NULL" in plane["input"]
    assert "pair_style granular" in pair["input"] and "damping viscoelastic" in pair["input"]
    assert f"timestep {pair['dt']:.10g}" in pair["lines"]
    assert "d^-3" in pair["size_note"] and "pair_coeff I J" in pair["size_note"]


def test_velocity_verlet_converges_to_the_model_at_first_order():
    for b in (0.7, 4.0):
        exact = float(eps_of_beta(b))
        errs = [verlet.velocity_verlet_error(b, h, exact) for h in (0.02, 0.01, 0.005)]
        assert 1.6 < errs[0] / errs[1] < 2.5 and 1.6 < errs[1] / errs[2] < 2.5  # first order
    # worse than the paper's leap-frog (second order, semi-implicit damping) at the same step
    assert fixed_step_error(0.7, 0.02, scheme="velocity-verlet") > 3 * fixed_step_error(0.7, 0.02)


def test_advice_for_velocity_verlet_holds_and_is_not_wasteful():
    a = advise_step(E=6e9, nu=0.3, rho=1560, D=12000, d_min=1e-3, d_max=1e-3, v_min=0.1, v_max=10,
                    tol=1e-3, scheme="velocity-verlet")
    assert a.scheme == "velocity-verlet" and a.max_error <= 1e-3
    assert a.conservatism <= 2.0  # twice the step breaks tol somewhere
    lf = advise_step(E=6e9, nu=0.3, rho=1560, D=12000, d_min=1e-3, d_max=1e-3, v_min=0.1, v_max=10, tol=1e-3)
    assert lf.dt > 2 * a.dt


def test_size_distribution_in_one_type_changes_eps_d():
    r = dem.dem_run(target="plane", E=6e9, nu=0.3, rho=1560.0, d=1e-3, eps=0.6, v_at=1.0)
    i = int(np.flatnonzero(r.d_sizes == 1e-3)[0])
    assert r.eps_d[i] == pytest.approx(0.6, rel=1e-9) and r.eps_d_engine[i] == pytest.approx(0.6, rel=1e-9)
    assert np.all(np.diff(r.eps_d) > 0) and np.all(np.diff(r.eps_d_engine) < 0)  # opposite trends in d


def test_engines_without_an_exact_mapping_say_what_differs(capsys):
    rc = main(["dem", "--engine", "mercurydpm", *MCC, "--d", "1e-3", "--D", "5000", "--v-at", "1"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "delta^(1/4)" in err and "eq. 6" in err
    lig = _dem_engine(capsys, "liggghts")
    assert "model hertz/stiffness" in lig["lines"] and "limitForce on" in lig["lines"]
    assert f"gamman peratomtypepair 1 {lig['coeff']:.10g}" in lig["lines"]
    with pytest.raises(ValueError, match="free-cylinder"):
        dem.dem_run(target="free-cylinder", E=6e9, nu=0.3, rho=1560.0, d=1e-3, D=1.0, v_at=1.0)
    with pytest.raises(ValueError, match="not both"):
        dem.dem_run(target="plane", E=6e9, nu=0.3, rho=1560.0, d=1e-3, D=1.0, eps=0.5, v_at=1.0)


def _dem_engine(capsys, engine):
    rc = main(["dem", "--engine", engine, "--target", "free-sphere", *MCC, "--d", "1e-3", "--D", "5000",
               "--v-at", "1", "--json"])
    out = capsys.readouterr()
    assert rc == 0, out.err
    return json.loads(out.out)


def test_csv_table_parses_to_the_json_numbers(capsys):
    import csv
    import io

    args = ["--target", "plane", *MCC, "--d", "1e-3", "--D", "5000", "--v-at", "1"]
    js = _dem(capsys, *args)
    assert main(["dem", *args, "--csv"]) == 0
    rows = [r for r in csv.reader(io.StringIO(capsys.readouterr().out)) if r and not r[0].startswith("#")]
    assert rows[0] == ["v [m/s]", "eps model [-]", "eps engine [-]", "error bound [-]"]
    got = np.array(rows[1:], float)
    np.testing.assert_array_equal(got[:, 0], js["v"])
    np.testing.assert_array_equal(got[:, 2], js["eps_engine_v"])


OTHER_LAWS = ("velocity", "mass_velocity", "tsuji", "coeff_restitution")


@pytest.mark.parametrize("target", ["plane", "free-sphere"])
@pytest.mark.parametrize("law", OTHER_LAWS)
def test_every_lammps_law_runs_in_lammps_to_the_predicted_eps(capsys, law, target):
    args = ["--target", target, *STEEL, "--d", "5e-3", "--eps", "0.8", "--v-at", "2", "--damping", law]
    r = _dem(capsys, *args)
    assert r["D"] is None and r["damping"] == law  # D is eq. 5's: not a parameter of these laws
    assert f"damping {law} " in r["input"] and "limit_damping" in r["input"]
    assert ("fix wall all wall/gran granular" in r["input"]) == (target == "plane")
    assert f"hertz/material 2e+11 {r['coeff']:.10g} 0.28 damping {law}" in r["input"]
    eps_lammps = run_variable(r["input"], "eps")
    assert eps_lammps == pytest.approx(r["eps_engine"], rel=1e-8)  # the replica at the law's exponent
    assert abs(eps_lammps / r["eps"] - 1.0) <= r["error_bound"] + 1e-9 and r["error_bound"] <= r["tol"]
    assert r["eps"] == pytest.approx(0.8, rel=1e-9)  # calibrated on the law's own curve
    ours = physics.collide([2.0], target=target, E=2e11, nu=0.28, rho=7800.0, d=5e-3, damping=law,
                           **{r["coeff_name"]: r["coeff"]})
    assert float(ours.eps[0]) == pytest.approx(0.8, rel=1e-9)
    assert r["steps_per_collision"] > 10 and r["dt"] > 0


def test_coeff_restitution_calibrates_to_eps0_at_the_overlap_end_and_tsuji_does_not():
    kw = dict(target="plane", E=6e9, nu=0.3, rho=1560.0, d=1e-3, eps=0.6, v_at=1.0)
    over = dem.dem_run(damping="coeff_restitution", criterion="overlap", **kw)
    assert over.coeff == pytest.approx(0.6, rel=1e-7)  # eq. 6: eps0 is the eps of the overlap end
    force = dem.dem_run(damping="coeff_restitution", **kw)
    assert force.coeff < 0.6  # the force end comes earlier, with less dissipated: a smaller eps0 gives 0.6
    ts = dem.dem_run(damping="tsuji", criterion="overlap", **kw)
    assert abs(ts.coeff - 0.6) > 1e-2  # Tsuji's fit of alpha(e) is not eq. 6: its own curve decides
    assert np.allclose(ts.eps_v, 0.6, rtol=1e-9) and np.allclose(ts.eps_d_engine, 0.6, rtol=1e-9)


def test_size_exponent_of_each_law_in_one_atom_type():
    # b = (K/m_eff) k^(-2(1+alpha)/5), m ~ d^3, k = (4/3) E_eff sqrt(r)/m ~ d^(-5/2):
    # velocity K = eta0 -> d^(-3+1); mass_velocity K = eta0 m -> d^1; viscoelastic K = eta0 m sqrt(r)
    # -> d^(1/2 + 3/2); tsuji, coeff_restitution K ~ sqrt(m sqrt(r)) -> d^(7/4 - 3 + 5/4) = d^0
    want = {"velocity": -2.0, "mass_velocity": 1.0, "viscoelastic": 2.0, "tsuji": 0.0, "coeff_restitution": 0.0}
    assert {n: dem.size_exponent(n) for n in dem.lammps_laws()} == want
    kw = dict(target="plane", E=6e9, nu=0.3, rho=1560.0, d=1e-3, eps=0.6, v_at=1.0)
    vel, mass = dem.dem_run(damping="velocity", **kw), dem.dem_run(damping="mass_velocity", **kw)
    assert np.all(np.diff(vel.eps_d_engine) > 0)  # b ~ d^-2: small particles damped most
    assert np.all(np.diff(mass.eps_d_engine) < 0)  # b ~ d: large particles damped most
    assert "d^-2" in vel.size_note and "d^1" in mass.size_note


def test_refusals_name_the_valid_options(capsys):
    base = ["dem", "--target", "plane", *MCC, "--d", "1e-3", "--v-at", "1"]
    for law in OTHER_LAWS:
        rc = main([*base, "--D", "5000", "--damping", law])
        err = capsys.readouterr().err
        assert rc == 2 and err.count("\n") == 1 and "'viscoelastic'" in err and "eps with v_at" in err, err
    with pytest.raises(SystemExit) as exc:  # eq. 5 itself is LAMMPS's viscoelastic
        main([*base, "--eps", "0.6", "--damping", "hkk"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "viscoelastic" in err and "tsuji" in err
    rc = main(["dem", "--engine", "liggghts", *base[1:], "--eps", "0.6", "--damping", "tsuji"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "'viscoelastic'" in err
    rc = main([*base, "--eps", "0.6", "--damping", "velocity", "--criterion", "overlap", "--v-range", "1e-8", "1"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "criterion = 'force'" in err
