"""Answers at the edge: fits, drops, fixed steps and the step advisor say what they are, or refuse why."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

import physics
from physics import cli
from physics.fitting import DataError, fit_csv, fit_damping, read_drop_csv

MCC = dict(E=6e9, nu=0.3, rho=1560.0)
SPHERE = dict(MCC, d=0.01052)
V4 = np.array([0.5, 1.0, 2.0, 4.43])


def _run(argv, capsys):
    rc = cli.main(argv)
    out = capsys.readouterr()
    return rc, out.out, out.err


def _mat_args(**kw):
    return [a for k, v in dict(SPHERE, **kw).items() for a in (f"--{k}", repr(v))]


# ---- fit -------------------------------------------------------------------------------------------

def test_elastic_data_fit_D_zero_exactly():
    r = fit_damping(V4, np.ones(4), np.full(4, 0.01), **SPHERE)
    assert r.D == 0.0 and r.optimum == "elastic" and r.D_low == 0.0
    # the interval's upper end is a root of the profile, not the search edge
    assert 0.0 < r.D_high < r.D_edge and not r.high_at_edge
    assert any("D = 0" in n for n in r.notes())


def test_nearly_elastic_data_fit_a_small_positive_D_below_the_grid():
    e = physics.restitution(V4, target="plane", D=3.0, **SPHERE)
    r = fit_damping(V4, e, np.full(4, 1e-4), **SPHERE)
    assert r.optimum == "interior" and r.D == pytest.approx(3.0, rel=1e-3)
    assert r.D_low == 0.0  # sigma 1e-4 cannot tell D = 3 from D = 0


def test_inelastic_data_optimum_on_the_upper_edge_is_said():
    r = fit_damping(V4, np.zeros(4), **SPHERE)
    assert r.optimum == "upper-edge" and r.D == pytest.approx(r.D_edge, rel=1e-9)
    assert any("upper edge" in n and "lower bound" in n for n in r.notes())


def test_identical_rows_have_no_interval_and_say_why():
    r = fit_damping(np.full(50, 1.0), np.full(50, 0.8), **SPHERE)
    assert r.D_low is None and r.D_high is None
    assert "same measurement" in r.no_interval
    # with sigma the repeated measurement does bound D
    rs = fit_damping(np.full(50, 1.0), np.full(50, 0.8), np.full(50, 0.01), **SPHERE)
    assert rs.no_interval is None and rs.D_low < rs.D < rs.D_high


def test_a_perfect_unweighted_fit_has_no_interval():
    e = physics.restitution(V4, target="plane", D=20000.0, **SPHERE)
    r = fit_damping(V4, e, **SPHERE)
    assert r.D == pytest.approx(20000.0, rel=1e-6) and r.no_interval and "scatter" in r.no_interval


def test_interval_open_at_the_upper_edge_is_flagged():
    # two nearly inelastic points with large sigma: any large D fits
    r = fit_damping([1.0, 2.0], [0.01, 0.01], [0.3, 0.3], **SPHERE)
    assert r.high_at_edge and r.D_high == r.D_edge


@pytest.mark.parametrize("rows, word", [
    ("1,1\n2,1\n3,1\n", "D = 0 "), ("1,0\n2,0\n3,0\n", "upper edge"), ("1,0.8\n" * 50, "no 95% interval"),
])
def test_cli_fit_says_where_the_answer_stands(rows, word, tmp_path, capsys):
    p = tmp_path / "d.csv"
    p.write_text("v,eps\n" + rows)
    rc, out, err = _run(["fit", str(p), *_mat_args()], capsys)
    assert rc == 0 and word in out, out + err
    rc, out, _ = _run(["fit", str(p), "--json", *_mat_args()], capsys)
    d = json.loads(out)  # strict JSON: no NaN or Infinity
    assert rc == 0 and {"optimum", "no_interval", "high_at_edge", "notes"} <= d.keys()


def test_excel_utf8_csv_with_byte_order_mark(tmp_path):
    p = tmp_path / "excel.csv"
    p.write_bytes(b"\xef\xbb\xbfv,eps\r\n1,0.8\r\n2,0.75\r\n")
    d = read_drop_csv(p)
    assert d.v.tolist() == [1.0, 2.0] and d.eps.tolist() == [0.8, 0.75]


def test_semicolon_csv_with_decimal_comma(tmp_path):
    p = tmp_path / "de.csv"
    p.write_text("v;eps\n1;0,8\n2;0,75\n")
    assert read_drop_csv(p).eps.tolist() == [0.8, 0.75]


@pytest.mark.parametrize("payload, line", [
    (b"v,eps\n1,0.8\n2,0.7\xe9\n", 3), ("v,eps\n1,0.8\n".encode("utf-16"), 1),
])
def test_other_encodings_name_the_file_and_line(payload, line, tmp_path, capsys):
    p = tmp_path / "enc.csv"
    p.write_bytes(payload)
    with pytest.raises(DataError) as ex:
        read_drop_csv(p)
    assert ex.value.problems[0][0] == line and str(p) in str(ex.value)
    rc, out, err = _run(["fit", str(p), *_mat_args()], capsys)
    assert rc == 2 and err.count("\n") == 1 and f"line {line}" in err


def test_many_bad_rows_name_the_first_few_then_count(tmp_path, capsys):
    p = tmp_path / "bad.csv"
    p.write_text("v,eps\n" + "".join(f"x{i},0.5\n" for i in range(500)))
    with pytest.raises(DataError) as ex:
        read_drop_csv(p)
    assert len(ex.value.problems) == 500
    msg = str(ex.value)
    assert "line 2:" in msg and "line 6:" in msg and "line 7:" not in msg and "495 more" in msg
    rc, out, err = _run(["fit", str(p), *_mat_args()], capsys)
    assert rc == 2 and err.count("\n") == 1 and len(err) < 600
