"""Fuzzing the physics CLI, the API's keyword values and CSV files (Hypothesis).

Every case ends in one of two ways: a result with finite physical values (0 <= eps <= 1, tau > 0),
or a clear refusal: a ``ValueError`` that names a parameter (API), exit code 2 with one line on
stderr (CLI). Never a traceback, an "internal error" or a NumPy repr in a message. The cost of every
case is bounded by the code's own limits (drop rebounds, fixed steps, the advisor's steps); the
Hypothesis deadline (``BUDGET``) is the stated budget per case, generous for a shared machine.

``FUZZ_EXAMPLES`` scales the number of cases (default: a few dozen per test, seconds in all); the
recorded run is in ``tests/benchmarks/results/fuzz.md``.
"""

from __future__ import annotations

import datetime
import json
import math
import os
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, event, example, given, settings
from hypothesis import strategies as st

import physics
from physics import cli
from physics.fitting import fit_csv

N = int(os.environ.get("FUZZ_EXAMPLES", "25"))
#: Budget per case [s] (a drop is at most 20 rebounds here, a fixed-step call 2e6 steps).
BUDGET = datetime.timedelta(seconds=float(os.environ.get("FUZZ_BUDGET", "30")))
FUZZ = settings(max_examples=N, deadline=BUDGET, suppress_health_check=list(HealthCheck), derandomize=False)

#: Parameter names a refusal may start with.
NAMES = ("v", "E", "nu", "rho", "d", "D", "target", "criterion", "method", "damping", "eps0", "dt", "beta",
         "group", "g", "H", "h_min", "max_rebounds", "tol", "d_min", "d_max", "v_min", "v_max", "confidence",
         "sigma", "eps", "tablet_mass", "gamma", "points", "rtol", "xtol", "per_decade", "mass", "radius")

EDGE = [0.0, -0.0, -1.0, 1.0, math.nan, math.inf, -math.inf, 5e-324, 1e-310, 1e-300, 1e-200, 1e-30, 1e30, 1e200,
        1e300, 1.7e308, 0.5, 0.49999999, 2.0]


def plausible(lo, hi):
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda x: 10.0**x)


def numbers(lo, hi, *, none=True):
    """Mostly plausible values (log-uniform in [lo, hi]), often edge floats or other types."""
    p = plausible(lo, hi)
    others = [st.sampled_from(EDGE), st.floats(allow_nan=True), st.integers(-3, 3), p.map(np.float64),
              st.just("abc")] + ([st.none()] if none else [])
    return st.one_of(p, p, p, *others)


def cases(*, choices=None, none=True, **ranges):
    """Keyword dictionaries: half of them all plausible (results), half with any value (refusals).

    ``choices`` maps a keyword to ``(valid options, invalid options)``.
    """
    choices = choices or {}
    clean = {k: plausible(*r) for k, r in ranges.items()} | {k: st.sampled_from(ok) for k, (ok, _) in choices.items()}
    dirty = ({k: numbers(*r, none=none) for k, r in ranges.items()}
             | {k: st.sampled_from(ok + bad) for k, (ok, bad) in choices.items()})
    return st.one_of(st.fixed_dictionaries(clean), st.fixed_dictionaries(dirty))


def _refusal_ok(msg: str) -> None:
    assert msg.split(" ", 1)[0] in NAMES, msg
    assert "np." not in msg and "float64" not in msg and "Traceback" not in msg, msg


def _check_collision(r, method, warned=False):
    for name in ("eps", "tau", "delta_max", "one_minus_eps"):
        assert np.all(np.isfinite(getattr(r, name))), (name, getattr(r, name))
    assert np.all(r.eps >= 0.0), r.eps
    # the fixed-step scheme's error: within 1e-3 unless the call warned that it is not (a coarse dt
    # near the elastic limit can then give eps a little above 1, and says so)
    if not (method == "verlet" and warned):
        slack = 1e-3 if method == "verlet" else 0.0
        assert np.all(r.eps <= 1.0 + slack), r.eps
    assert np.all(r.tau > 0.0) and np.all(r.delta_max >= 0.0)


@FUZZ
@given(v=st.one_of(st.lists(plausible(1e-6, 1e3), min_size=1, max_size=4), st.lists(numbers(1e-6, 1e3), max_size=4)),
       m=cases(E=(1e3, 1e12), nu=(0.01, 0.49), rho=(1.0, 2e4), d=(1e-9, 1.0), D=(1e-3, 1e9), eps0=(0.01, 1.0),
               dt=(1e-3, 1.0), choices=dict(
                   target=(["plane", "free-sphere", "fixed-sphere", "free-cylinder"], ["moon"]),
                   criterion=(["force", "overlap"], ["never"]),
                   method=(["table", "table", "direct", "verlet"], ["bogus"]),
                   damping=(["hkk", "hkk", "prescribed"], ["none"]))))
# a coarse step near the elastic limit: eps = 1.0049, off by 1.2 % and said so
@example(v=[1.0], m={"E": 1e4, "nu": 0.1, "rho": 1.0, "d": 1.0, "D": 1.0, "eps0": 1.0, "dt": 10.0 ** -0.25,
                     "target": "plane", "criterion": "force", "method": "verlet", "damping": "hkk"})
def test_api_keyword_values(v, m):
    target, criterion, method, damping = m["target"], m["criterion"], m["method"], m["damping"]
    E, nu, rho, d, D, eps0, dt = (m[k] for k in ("E", "nu", "rho", "d", "D", "eps0", "dt"))
    if method == "direct" and (criterion == "overlap" or len(v) > 2):
        method = "table"  # direct overlap integration near beta = 3e3 takes tens of seconds per velocity
    kw = dict(E=E, nu=nu, rho=rho, d=d, D=D, target=target, criterion=criterion, method=method, damping=damping,
              eps0=eps0, dt=dt)
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always", RuntimeWarning)  # verlet's error and direct tau at huge beta: said
        try:
            r = physics.collide(v, **kw)
        except ValueError as err:
            _refusal_ok(str(err))
            event(f"refused: {str(err).split(' ', 1)[0]}")
            return
    warned = any(str(w.message).startswith(f"method = 'verlet' with dt = {dt:g} T: eps = ") for w in said)
    _check_collision(r, method, warned)
    event(f"result ({r.eps.size} velocities)")


@FUZZ
@given(m=cases(v=(1e-6, 1e3), E=(1e3, 1e12), rho=(1.0, 2e4), d=(1e-9, 1.0), D=(1e-3, 1e9)),
       as_list=st.sampled_from([None, None, None, 0, 1, 2]))
def test_api_trace_values(m, as_list):
    v, E, rho, d, D = (m[k] for k in ("v", "E", "rho", "d", "D"))
    vv = v if as_list is None else [v] * as_list
    try:
        t = physics.trace(vv, E=E, nu=0.3, rho=rho, d=d, D=D)
    except ValueError as err:
        _refusal_ok(str(err))
        event("refused")
        return
    event("result")
    assert 0.0 <= t.eps <= 1.0 and t.t_end > 0.0 and np.all(np.isfinite(t.delta))


def _cli(argv, capsys):
    try:
        rc = cli.main(argv)
    except SystemExit as ex:  # argparse's own refusals
        rc = ex.code
    out = capsys.readouterr()
    return rc, out.out, out.err


def _arg(x) -> str:
    return x if isinstance(x, str) else repr(float(x)) if isinstance(x, (float, np.floating)) else str(x)


def _cli_refusal_ok(rc, err):
    event("exit 2")
    assert rc == 2, (rc, err)
    lines = [ln for ln in err.splitlines() if "warning:" not in ln]
    assert len(lines) == 1 and "internal error" not in err and "Traceback" not in err, err
    assert "np." not in err and "float64" not in err, err


def cli_numbers(lo, hi):
    return numbers(lo, hi, none=False)


@FUZZ
@given(m=cases(E=(1e3, 1e12), nu=(0.01, 0.49), rho=(1.0, 2e4), d=(1e-9, 1.0), D=(1e-3, 1e9), none=False),
       v=st.one_of(st.lists(plausible(1e-6, 1e3), min_size=1, max_size=3),
                   st.lists(cli_numbers(1e-6, 1e3), min_size=1, max_size=3)),
       extra=st.sampled_from([[], [], ["--criterion", "overlap"], ["--method", "verlet", "--dt", "0.01"],
                              ["--method", "verlet", "--dt", "0.2"], ["--damping", "prescribed", "--eps0", "0.5"],
                              ["--target", "free-sphere"], ["--method", "verlet", "--dt", "5"],
                              ["--method", "verlet"], ["--dt", "0.1"]]))
def test_cli_restitution(m, v, extra, capsys):
    E, nu, rho, d, D = (m[k] for k in ("E", "nu", "rho", "d", "D"))
    argv = ["restitution", "--E", _arg(E), "--nu", _arg(nu), "--rho", _arg(rho), "--d", _arg(d), "--D", _arg(D),
            "--v", *map(_arg, v), *extra, "--json"]
    rc, out, err = _cli(argv, capsys)
    if rc != 0:
        _cli_refusal_ok(rc, err)
        return
    res = json.loads(out)
    event("exit 0")
    slack = 1e-3 if "verlet" in extra else 0.0
    assert all(0.0 <= e <= 1.0 + slack for e in res["eps"]) and all(t > 0 for t in res["tau"]), res


@FUZZ
@given(m=cases(E=(1e6, 1e12), rho=(100.0, 2e4), d=(1e-9, 1e-1), D=(1e-2, 1e6), none=False), H=st.one_of(st.none(), plausible(1e-6, 10.0), cli_numbers(1e-6, 10.0)),
       n=st.one_of(st.integers(0, 20), st.integers(0, 20), st.sampled_from([-1, 10**9])),
       h_min=st.one_of(st.none(), st.none(), plausible(1e-8, 1e-2), cli_numbers(1e-6, 1.0)))
def test_cli_drop(m, H, n, h_min, capsys):
    E, rho, d, D = (m[k] for k in ("E", "rho", "d", "D"))
    argv = ["drop", "--E", _arg(E), "--nu", "0.3", "--rho", _arg(rho), "--d", _arg(d), "--D", _arg(D),
            "--max-rebounds", str(n), "--json"]
    if H is not None:
        argv += ["--H", _arg(H)]
    if h_min is not None:
        argv += ["--h-min", _arg(h_min)]
    rc, out, err = _cli(argv, capsys)
    if rc != 0:
        _cli_refusal_ok(rc, err)
        return
    res = json.loads(out)
    event(f"exit 0, stopped at {res['stopped']}")
    assert res["n_rebounds"] <= n and res["stopped"] in ("rest", "max_rebounds", "h_min")
    assert all(0.0 <= b["eps"] <= 1.0 and b["v"] > 0 for b in res["rebounds"]), res
    assert res["remaining"] is None or res["remaining"] >= 0.0


cell = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr), st.floats(0.0, 1.0).map(repr),
                 st.floats(0.01, 10.0).map(repr), st.text(max_size=6), st.just(""), st.just("1,5"))


@FUZZ
@given(header=st.sampled_from(["v,eps", "v,eps,sigma", "H,h", "H,h,sigma", "velocity;epsilon", "x,y", "", "v"]),
       rows=st.lists(st.lists(cell, min_size=0, max_size=4), max_size=12),
       sep=st.sampled_from([",", ";", "\t"]), bom=st.booleans(), encoding=st.sampled_from(["utf-8", "latin-1", "utf-16"]),
       good=st.lists(st.tuples(st.floats(0.05, 10.0), st.floats(0.0, 1.0)), max_size=8), clean=st.booleans())
def test_csv_files(header, rows, sep, bom, encoding, good, clean, tmp_path_factory, capsys):
    if clean:  # a well-formed file (any encoding, BOM or not): the fit answers or names why not
        header, rows = "v,eps", []
    lines = [header.replace(",", sep)] + [sep.join(r) for r in rows] + [f"{a!r}{sep}{b!r}" for a, b in good]
    text = "\n".join(lines) + "\n"
    try:
        raw = text.encode(encoding)
    except UnicodeEncodeError:
        raw = text.encode("utf-8")
    if bom:
        raw = b"\xef\xbb\xbf" + raw
    p = tmp_path_factory.mktemp("csv") / "data.csv"
    p.write_bytes(raw)
    try:
        r = fit_csv(p, E=6e9, nu=0.3, rho=1560.0, d=0.01)
    except ValueError as err:
        event("refused")
        msg = str(err)
        assert str(p) in msg or msg.split(" ", 1)[0] in NAMES, msg
        assert "np." not in msg and "float64" not in msg and len(msg) < 2000, msg
    else:
        event(f"fit: {r.optimum}" + (", no interval" if r.no_interval else ""))
        assert math.isfinite(r.D) and r.D >= 0.0 and r.optimum in ("interior", "elastic", "upper-edge")
        assert (r.D_low is None) == (r.D_high is None) == (r.no_interval is not None)
        if r.D_low is not None:
            assert 0.0 <= r.D_low <= r.D <= r.D_high
    rc, out, err = _cli(["fit", str(p), "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "0.01", "--json"], capsys)
    if rc == 0:
        json.loads(out)
    else:
        _cli_refusal_ok(rc, err)


@FUZZ
@given(m=cases(E=(1e6, 1e12), D=(1e-2, 1e6), d1=(1e-6, 1e-1), d2=(1e-6, 1e-1), v1=(1e-3, 1e2), v2=(1e-3, 1e2),
               tol=(1e-5, 0.1), none=False),
       criterion=st.sampled_from(["force", "force", "overlap"]))
def test_cli_advise_step(m, criterion, capsys, monkeypatch):
    from physics import advisor

    def ordered(a, b):
        return (a, b) if not all(isinstance(x, float) and math.isfinite(x) for x in (a, b)) else tuple(sorted((a, b)))

    E, D, tol = m["E"], m["D"], m["tol"]
    d, v = ordered(m["d1"], m["d2"]), ordered(m["v1"], m["v2"])
    # a smaller cost bound keeps each case within the budget; a refusal is an answer too
    monkeypatch.setattr(advisor, "ADVICE_MAX_STEPS", 300_000)
    argv = ["advise-step", "--E", _arg(E), "--nu", "0.3", "--rho", "1560", "--D", _arg(D), "--d-min", _arg(d[0]),
            "--d-max", _arg(d[1]), "--v-min", _arg(v[0]), "--v-max", _arg(v[1]), "--tol", _arg(tol),
            "--criterion", criterion, "--json"]
    rc, out, err = _cli(argv, capsys)
    if rc != 0:
        _cli_refusal_ok(rc, err)
        return
    a = json.loads(out)
    event("exit 0")
    assert a["dt"] > 0 and math.isfinite(a["dt"]) and a["max_error"] <= a["tol"], a


def test_direct_integration_beyond_the_resolvable_group_is_refused_by_name():
    # beta ~ 5e32: the adaptive solver missed the turning point here (found by the fuzz test above)
    with pytest.raises(ValueError, match=r"^beta = .* does not resolve the turning point"):
        physics.collide([6.434941841826954e171], E=1e3, nu=0.1, rho=1.0, d=1.0, D=1.0, target="plane",
                        criterion="force", method="direct")
    r = physics.collide([6.434941841826954e171], E=1e3, nu=0.1, rho=1.0, d=1.0, D=1.0, target="plane")
    assert 0.0 < r.eps[0] < 1e-50  # the table's strong-damping asymptote answers
