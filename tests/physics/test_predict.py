"""``python -m physics predict`` and :func:`physics.experiment.size_prediction` (Sec. IV B, Table III).

Table III: a ball drop from H = 100 d with eps measured at d predicts eps at 0.01 d. Rows 2-5 of the
paper come out to their printed digits (row 2 truncated rather than rounded); row 1 is printed 0.0002
where the model gives 0.0023 (assets/reproduction.md, claim table3-0.5: an erratum, a dropped digit).
"""

from __future__ import annotations

import json
import math

import pytest

from physics import experiment as ex
from physics.cli import main
from physics.experiment import TABLE_III_INPUT, TABLE_III_PAPER

MCC = ["--E", "6e9", "--nu", "0.3", "--rho", "1560"]
STEEL = ["--E", "2e11", "--nu", "0.28", "--rho", "7800"]


def _predict(capsys, *args):
    rc = main(["predict", *args, "--json"])
    out = capsys.readouterr()
    assert rc == 0, out.err
    return json.loads(out.out)


@pytest.mark.parametrize("row", range(5))
def test_table_iii_every_row_through_the_cli(capsys, row):
    e_in, printed = TABLE_III_INPUT[row], TABLE_III_PAPER[row]
    got = _predict(capsys, "--eps", str(e_in), "--d", "0.01", "--d-new", "1e-4", *MCC, "--height-rule")
    steel = _predict(capsys, "--eps", str(e_in), "--d", "0.003", "--d-new", "3e-5", *STEEL, "--height-rule")
    assert steel["eps_out"] == pytest.approx(got["eps_out"], rel=1e-9)  # the map is the same for every material
    assert got["beta_out"] / got["beta_in"] == pytest.approx(100 ** 0.9, rel=1e-12)  # beta ~ d^-1 v^(1/5)
    assert got["v_new"] / got["v"] == pytest.approx(0.1, rel=1e-12)  # v = sqrt(2 g 100 d)
    api = ex.table_iii((e_in,), E=6e9, nu=0.3, rho=1560.0)[0]
    assert api.eps_out == got["eps_out"]  # one code path
    e = got["eps_out"]
    if row == 0:  # erratum: 0.0023 printed as 0.0002
        assert round(e, 4) == 0.0023 and abs(e - printed) > 1e-3
    elif row == 1:  # printed truncated: 0.004166 -> 0.0041
        assert math.floor(e * 1e4) / 1e4 == pytest.approx(printed, abs=1e-12)
    else:
        assert round(e, 4) == pytest.approx(printed, abs=1e-12)


def test_fixed_velocity_shifts_beta_by_the_diameter_ratio(capsys):
    got = _predict(capsys, "--eps", "0.7", "--d", "0.01", "--d-new", "1e-3", *MCC, "--v", "2", "--target",
                   "free-sphere")
    assert got["v"] == got["v_new"] == 2.0 and not got["height_rule"]
    assert got["beta_out"] / got["beta_in"] == pytest.approx(10.0, rel=1e-12)
    # the D found reproduces the input at d and gives the output at d_new (direct integration)
    import physics

    kw = dict(target="free-sphere", E=6e9, nu=0.3, rho=1560.0, D=got["D"], method="direct")
    assert float(physics.restitution([2.0], d=0.01, **kw)[0]) == pytest.approx(0.7, rel=1e-8)
    assert float(physics.restitution([2.0], d=1e-3, **kw)[0]) == pytest.approx(got["eps_out"], rel=1e-8)


def test_prescribed_law_is_size_independent_and_gravity_negligible(capsys):
    got = _predict(capsys, "--eps", "0.7", "--d", "0.01", "--d-new", "1e-4", *MCC, "--v", "1",
                   "--damping", "prescribed")
    assert got["eps_out"] == 0.7 and got["D"] is None
    a = ex.size_prediction(0.7, d=0.01, d_new=1e-4, E=6e9, nu=0.3, rho=1560.0)
    g = ex.size_prediction(0.7, d=0.01, d_new=1e-4, E=6e9, nu=0.3, rho=1560.0, gravity=True)
    assert g.eps_out == pytest.approx(a.eps_out, rel=1e-3) and g.eps_out != a.eps_out


def test_material_is_required_and_bad_input_is_one_line(capsys):
    with pytest.raises(TypeError):
        ex.size_prediction(0.7, d=0.01, d_new=1e-4)  # no silent default material
    for args in (["--eps", "1.2", "--d", "0.01", "--d-new", "1e-4", *MCC, "--v", "1"],
                 ["--eps", "0.5", "--d", "0.01", "--d-new", "-1e-4", *MCC, "--v", "1"],
                 ["--eps", "0.5", "--d", "0.01", "--d-new", "1e-4", *MCC, "--v", "1", "--height-rule"],
                 ["--eps", "0.5", "--d", "0.01", "--d-new", "1e-4", *MCC, "--v", "1", "--gravity",
                  "--target", "free-sphere"]):
        try:
            rc = main(["predict", *args])
        except SystemExit as stop:  # argparse's own errors (e.g. --v with --height-rule)
            rc = stop.code
        err = capsys.readouterr().err
        assert rc == 2 and err.count("\n") == 1 and "error:" in err


def test_csv_of_the_table_printing_subcommands_parses_to_the_json(capsys):
    """--csv on restitution and drop: the same numbers as --json, full precision, units in the header."""
    import csv
    import io

    def rows(args):
        assert main(args) == 0
        return [r for r in csv.reader(io.StringIO(capsys.readouterr().out)) if r and not r[0].startswith("#")]

    base = ["restitution", *MCC, "--d", "1e-4", "--D", "12000", "--v", "0.1", "1", "7"]
    got = rows([*base, "--csv"])
    assert got[0] == ["v [m/s]", "eps [-]", "tau [s]"]
    assert main([*base, "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    assert [float(r[1]) for r in got[1:]] == js["eps"] and [float(r[2]) for r in got[1:]] == js["tau"]
    drop = ["drop", *MCC, "--d", "1e-4", "--D", "12000"]
    got = rows([*drop, "--csv"])
    assert main([*drop, "--json"]) == 0
    js = json.loads(capsys.readouterr().out)
    assert got[0] == ["n", "v [m/s]", "eps [-]", "eps_rebound [-]", "tau [s]"]
    assert [float(r[3]) for r in got[1:]] == [b["eps_rebound"] for b in js["rebounds"]]
