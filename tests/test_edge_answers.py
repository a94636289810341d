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


# ---- drop ------------------------------------------------------------------------------------------

def test_a_sphere_that_does_not_rebound_is_a_result(capsys):
    from physics.gravity import drop

    r = drop(d=1e-9, D=12000.0, **MCC)
    assert r.rebounds == () and r.stopped == "rest" and r.v_cutoff == math.inf
    rc, out, err = _run(["drop", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-9", "--D", "12000"],
                        capsys)
    assert rc == 0 and "0 rebound(s)" in out and "no rebound at any impact velocity" in out, err
    rc, out, _ = _run(["drop", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-9", "--D", "12000",
                       "--json"], capsys)
    d = json.loads(out)
    assert rc == 0 and d["n_rebounds"] == 0 and d["v_cutoff"] is None and d["v_cutoff_above"] == 1e8


def _count_contacts(monkeypatch):
    from physics import gravity

    calls = [0]
    real = gravity._contact_at

    def counting(*a, **k):
        calls[0] += 1
        return real(*a, **k)

    monkeypatch.setattr(gravity, "_contact_at", counting)
    gravity._cutoff_cached.cache_clear()
    return calls


def test_nearly_elastic_drop_is_bounded_and_reports_the_remainder(monkeypatch, capsys):
    from physics.gravity import drop, drop_cost

    calls = _count_contacts(monkeypatch)
    cost = drop_cost(d=1e-4, D=1.0, max_rebounds=40, **MCC)
    assert cost.truncated and cost.rebounds > 1e4 and cost.contacts <= 40 + 1 + 160
    assert calls[0] <= 160  # the cutoff search only
    calls[0] = 0
    seen = []
    r = drop(d=1e-4, D=1.0, max_rebounds=40, progress=lambda n, v: seen.append(n), **MCC)
    assert calls[0] == 40  # the cutoff came from the cost estimate's cache
    assert r.stopped == "max_rebounds" and len(r.rebounds) == 40 and seen == list(range(1, 41))
    # the series converges: the estimate of what remains continues the one from the start
    assert r.remaining == pytest.approx(cost.rebounds - 40, rel=1e-3)
    assert 0 < r.remaining_time < math.inf
    rc, out, err = _run(["drop", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-4", "--D", "1",
                         "--max-rebounds", "20", "--json"], capsys)
    d = json.loads(out)
    assert rc == 0 and d["stopped"] == "max_rebounds" and d["n_rebounds"] == 20 and d["remaining"] > 1e4


def test_the_default_drop_bound_holds_for_the_cli_case(monkeypatch):
    """The issue's case (D = 1 Pa s, ~7.5e4 bounces) integrates at most DROP_MAX_REBOUNDS contacts."""
    from physics.gravity import CUTOFF_MAX_CONTACTS, DROP_MAX_REBOUNDS, drop_cost

    cost = drop_cost(d=1e-4, D=1.0, **MCC)
    assert cost.truncated and cost.contacts == DROP_MAX_REBOUNDS + 1 + CUTOFF_MAX_CONTACTS


def test_cutoff_search_stays_within_its_stated_bound(monkeypatch):
    from physics.gravity import CUTOFF_MAX_CONTACTS, cutoff_velocity

    calls = _count_contacts(monkeypatch)
    for d, D in ((1e-9, 12000.0), (1e-4, 1.0), (1e-2, 1e6)):
        calls[0] = 0
        cutoff_velocity(d=d, D=D, **MCC)
        assert calls[0] <= CUTOFF_MAX_CONTACTS, (d, D, calls[0])


@pytest.mark.parametrize("D", [12000.0, 1000.0])
def test_bounce_series_bounds_the_integrated_count(D):
    from physics.gravity import bounce_series, drop

    r = drop(d=1e-4, D=D, **MCC)
    assert r.stopped == "rest"
    n, t = bounce_series(d=1e-4, D=D, v_from=math.sqrt(2 * r.g * r.H), v_to=r.v_cutoff, **MCC)
    flight = sum(2.0 * b.eps_clear * b.v / r.g for b in r.rebounds)
    assert len(r.rebounds) <= n <= 1.3 * len(r.rebounds) + 1
    assert t == pytest.approx(flight, rel=0.01)


def test_drop_stops_below_a_stated_height(capsys):
    from physics.gravity import drop

    r = drop(d=1e-4, D=300.0, h_min=1e-4, **MCC)
    assert r.stopped == "h_min" and r.v_final**2 / (2 * r.g) < 1e-4 < r.rebounds[-1].v ** 2 / (2 * r.g)
    assert r.remaining > 0
    rc, out, _ = _run(["drop", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-4", "--D", "300",
                       "--h-min", "1e-4"], capsys)
    assert rc == 0 and "--h-min" in out and "remainder" in out
