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
    flight = sum(2.0 * b.eps_rebound * b.v / r.g for b in r.rebounds)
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


# ---- fixed step (verlet) ---------------------------------------------------------------------------

KW1 = dict(target="plane", d=1e-3, **MCC)


@pytest.mark.parametrize("dt, D", [(3.0, 0.0), (1.5, 12000.0), (0.8, 12000.0)])
def test_verlet_refuses_a_step_beyond_its_bounds(dt, D):
    from physics.integrate import DT_STABLE

    assert DT_STABLE == pytest.approx(2.0 / math.sqrt(1.5 * 1.25**0.2), rel=1e-15)
    with pytest.raises(ValueError, match=rf"dt = {dt:g} T is too coarse .*valid range: dt <= "):
        physics.restitution([1.0], method="verlet", dt=dt, D=D, **KW1)


def test_verlet_refuses_a_step_beyond_the_cost_bound():
    with pytest.raises(ValueError, match=r"dt = 1e-09 T needs .* fixed steps"):
        physics.restitution([1.0, 2.0], method="verlet", dt=1e-9, D=12000.0, **KW1)


def test_verlet_warns_with_its_error_and_is_silent_when_accurate():
    exact = physics.restitution([1.0], D=12000.0, **KW1)[0]
    with pytest.warns(RuntimeWarning, match=r"off by 0\.0\d+ \(relative\)") as rec:
        e = physics.restitution([1.0], method="verlet", dt=0.3, D=12000.0, **KW1)[0]
    err = abs(e / exact - 1.0)
    assert 1e-3 < err < 0.1 and f"{err:.2g}" in str(rec[0].message)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        e = physics.restitution([1.0], method="verlet", dt=0.005, D=12000.0, **KW1)[0]
    assert e == pytest.approx(exact, rel=1e-3)


def test_cli_verlet_with_dt(capsys):
    base = ["restitution", "--target", "plane", *_mat_args(d=1e-3), "--D", "12000", "--v", "1", "--method",
            "verlet"]
    rc, out, err = _run(base + ["--dt", "0.005", "--json"], capsys)
    exact = physics.restitution([1.0], D=12000.0, **KW1)[0]
    assert rc == 0 and json.loads(out)["eps"][0] == pytest.approx(exact, rel=1e-3), err
    rc, out, err = _run(base + ["--dt", "0.3"], capsys)
    assert rc == 0 and err.count("\n") == 1 and "warning: method = 'verlet'" in err
    rc, out, err = _run(base + ["--dt", "2"], capsys)
    assert rc == 2 and err.count("\n") == 1 and "dt = 2 T is too coarse" in err
    rc, out, err = _run(base, capsys)
    assert rc == 2 and "dt = None" in err


# ---- the step advisor ------------------------------------------------------------------------------

ADV = dict(E=6e9, nu=0.3, rho=1560.0, D=12000.0, d_min=1e-4, d_max=1e-2, v_min=0.1, v_max=10.0)


def test_advisor_refuses_beyond_its_cost_bound_with_the_reason(monkeypatch):
    from physics import advisor, integrate

    steps = [0]
    real = integrate.solve_fixed_step

    def counting(beta, *, dt, **k):
        r = real(beta, dt=dt, **k)
        steps[0] += r.nfev
        return r

    monkeypatch.setattr(integrate, "solve_fixed_step", counting)
    monkeypatch.setattr(advisor, "ADVICE_MAX_STEPS", 200_000)
    advisor._ERR_CACHE.clear()
    with pytest.raises(ValueError, match=r"tol = 1e-07 is out of reach within the cost bound"):
        advisor.advise_step(tol=1e-7, **ADV)
    # the bound is spent before each run starts: the runs done stay within it
    assert steps[0] <= 200_000


def test_cli_advise_step_at_the_bottom_of_its_range_is_one_line(monkeypatch, capsys):
    from physics import advisor

    monkeypatch.setattr(advisor, "ADVICE_MAX_STEPS", 100_000)
    advisor._ERR_CACHE.clear()
    argv = ["advise-step", *[a for k, v in ADV.items() for a in (f"--{k.replace('_', '-')}", repr(v))], "--tol",
            "1e-7"]
    rc, out, err = _run(argv, capsys)
    assert rc == 2 and err.count("\n") == 1 and "tol = 1e-07" in err and "internal error" not in err


# ---- messages name what was typed; empty and elastic inputs -----------------------------------------

@pytest.mark.parametrize("args, word", [
    (dict(d=1e-300), "d = 1e-300 m is out of range"), (dict(rho=1e-300), "rho = 1e-300 kg/m^3 is out of range"),
    (dict(E=1e-200, rho=1e200), "E = 1e-200 Pa is out of range"), (dict(D=1e300), "D = 1e+300 Pa s is out"),
])
def test_cli_names_the_parameter_typed(args, word, capsys):
    m = dict(SPHERE, **args)
    argv = ["restitution", *[a for k, v in m.items() for a in (f"--{k}", repr(v))], "--D",
            repr(args.get("D", 12000.0)), "--v", "1"]
    rc, out, err = _run(argv, capsys)
    assert rc == 2 and err.count("\n") == 1 and word in err, err
    assert "valid range" in err and "internal error" not in err


@pytest.mark.parametrize("kw", [dict(E=np.float64(-1.0)), dict(d=np.float64(1e-300)), dict(rho=np.float32(0.0)),
                                dict(D=np.float64(np.nan)), dict(nu=np.float64(0.7))])
def test_api_messages_show_numbers_plainly(kw):
    m = dict(SPHERE, D=10.0) | kw
    with pytest.raises(ValueError) as ex:
        physics.restitution(np.array([1.0]), **m)
    msg = str(ex.value)
    assert "np." not in msg and "float64" not in msg and f"{next(iter(kw))} = " in msg


def test_empty_velocities_give_empty_results_or_a_clear_error():
    from physics import gravity

    r = physics.collide([], D=10.0, **KW1)
    assert r.eps.shape == (0,) and r.tau.shape == (0,)
    assert physics.restitution([], method="verlet", dt=0.01, D=10.0, **KW1).shape == (0,)
    assert physics.restitution([], method="direct", D=10.0, **KW1).shape == (0,)
    assert gravity.restitution_with_gravity([], D=10.0, d=1e-3, **MCC).eps.shape == (0,)
    for f in (lambda: physics.trace([], D=10.0, **KW1), lambda: gravity.settle([], D=10.0, d=1e-3, **MCC)):
        with pytest.raises(ValueError, match=r"^v is empty; expected one impact velocity"):
            f()
    with pytest.raises(ValueError, match=r"^v has 2 values"):
        physics.trace([1.0, 2.0], D=10.0, **KW1)


@pytest.mark.parametrize("method", ["direct", "RK45", "LSODA", "Radau"])
def test_undamped_direct_integration_is_exactly_elastic(method):
    eps = physics.restitution([1e-3, 1.0, 100.0], method=method, D=0.0, **KW1)
    assert eps.tolist() == [1.0, 1.0, 1.0]
    from physics.integrate import solve_reduced

    for b in (1e-12, 1e-3) if method in ("direct", "RK45") else (1e-3,):  # implicit solvers are slow at rtol 1e-13
        r = solve_reduced(b, method="DOP853" if method == "direct" else method)
        assert r.eps <= 1.0 and r.eps == 1.0 - r.one_minus_eps


def test_fit_and_cohesion_messages_show_numbers_plainly():
    from physics import cohesion

    with pytest.raises(ValueError, match=r"^eps contains 1\.5; valid range") as ex:
        fit_damping(np.array([1.0, 2.0]), np.array([0.5, 1.5]), **SPHERE)
    with pytest.raises(ValueError, match=r"^v = 1000000000\.0 m/s gives beta") as ex2:
        cohesion.cohesive_collide(np.array([1e9]), gamma=0.01, D=1e7, **dict(MCC, d=1e-6))
    assert "np." not in str(ex.value) + str(ex2.value)
