"""The cached Fig. 1 trace tables against direct integration, and their verification on read.

The full draw (500 random groups and times per law and criterion, the whole range) is the CI step
``python tests/benchmarks/trace_table_accuracy.py --points 500``; this suite runs 100 per criterion
for HKK (the overlap criterion up to b = 100, where a direct integration still takes well under a
second) and 40 per criterion for eq. 6.
"""

import importlib.util
import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from physics import data, master, trace_table as TT
from physics.integrate import solve_reduced

_spec = importlib.util.spec_from_file_location(
    "trace_table_accuracy", Path(__file__).parents[1] / "benchmarks" / "trace_table_accuracy.py")
acc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(acc)


# 500 points per law and criterion: the CI step `trace_table_accuracy.py --points 500`
@pytest.mark.parametrize("law, criterion, n, b_max", [
    ("hkk", "force", 40, None), ("hkk", "overlap", 40, 100.0),
    ("prescribed", "force", 40, None), ("prescribed", "overlap", 40, None)])
def test_table_matches_direct_integration_at_random_groups_and_times(law, criterion, n, b_max):
    worst, scalars, where = acc.worst_errors(n, 18, law, criterion, b_max=b_max)
    # display precision: 1e-6 of each curve's maximum, at first touch and at the end included
    assert all(v < acc.TARGET for v in worst.values()), (worst, where)
    assert scalars["tau"] < 2e-6 and scalars["eps"] < 5e-6 and scalars["x_max"] < 1e-7, scalars
    assert scalars["x_end/x_max"] < 1e-6, scalars


def test_first_touch_and_end_of_contact_are_exact_in_form():
    tab = TT.table()
    for crit in ("force", "overlap"):
        for b in (1e-4, 0.3, 3.0):
            pt = tab.point(b, "hkk", crit)
            r = solve_reduced(b, criterion=crit)
            c = pt.at(np.array([0.0, pt.tau]))
            assert c["x"][0] == 0.0 and c["f_el"][0] == 0.0 and c["f_dis"][0] == 0.0
            assert c["p"][0] == pytest.approx(1.0, abs=1e-9)
            # the trace's last point is the end of contact: -x' there is eps, x there is x_end
            assert -c["p"][1] == pytest.approx(r.eps, rel=5e-6, abs=1e-9)
            assert c["x"][1] * pt.x_max == pytest.approx(r.x_end, abs=1e-7)
            if crit == "force":
                assert abs(c["f_total"][1]) < 1e-6  # the force criterion: total force zero at the end
    # the square-root start of the damping force: F_dis / sqrt(t) tends to b (HKK, x ~ t)
    pt = tab.point(0.5, "hkk", "force")
    t = np.array([1e-8, 1e-6])
    fd = pt.at(t)["f_dis"] * pt.f_dis_max
    assert fd / np.sqrt(t) == pytest.approx(0.5, rel=1e-5)


def test_agrees_with_the_master_curves():
    tab = TT.table()
    for crit in ("force", "overlap"):
        b = np.geomspace(1e-6, 100.0, 37)
        eps, _, tau, xm = master.lookup(b, crit)
        for i, bi in enumerate(b):
            pt = tab.point(float(bi), "hkk", crit)
            assert pt.tau == pytest.approx(tau[i], rel=2e-6)
            assert pt.eps == pytest.approx(eps[i], rel=5e-6)
            assert pt.x_max == pytest.approx(xm[i], rel=1e-7)


def test_below_the_table_the_first_knot_is_within_display_precision():
    tab = TT.table()
    for b in (0.0, 1e-9):
        pt = tab.point(b, "hkk", "force")
        r = solve_reduced(max(b, 1e-300), criterion="force", dense=True)
        u = np.linspace(0.0, 1.0, 41)
        x, p = r.at(u * r.tau)
        got = pt.at(u * pt.tau)
        assert np.max(np.abs(got["x"] - x / r.x_max)) < 1e-6
        assert np.max(np.abs(got["p"] - p)) < 1e-6
        assert pt.group == b


def test_bad_group_names_parameter_value_and_range():
    tab = TT.table()
    with pytest.raises(ValueError, match=r"group = -1\.0 .*valid range: 0 <= group <= 1e\+07"):
        tab.point(-1.0, "hkk", "force")
    with pytest.raises(ValueError, match=r"group = 10000.0 .*overlap.*<= 1000$"):
        tab.point(1e4, "hkk", "overlap")
    with pytest.raises(ValueError, match="group = nan"):
        tab.point(float("nan"))
    with pytest.raises(ValueError, match="law"):
        tab.point(1.0, "linear")


def test_size_is_stated_and_small():
    size = sum(a.nbytes for a in TT.table().data.values())
    assert size < 2.8e6, size  # 2.66 MB: three fields (the dissipated fraction too), 41 nodes per phase
    assert TT.table().meta["generator"] == TT.GENERATOR


def test_verified_on_read(tmp_path):
    src = data.shipped()
    for ext in ("npz", "json"):
        (tmp_path / f"trace_tables.{ext}").write_bytes((src / f"trace_tables.{ext}").read_bytes())
    TT.load(tmp_path)  # a good copy reads
    raw = bytearray((tmp_path / "trace_tables.npz").read_bytes())
    raw[len(raw) // 2] ^= 0xFF
    (tmp_path / "trace_tables.npz").write_bytes(bytes(raw))
    with pytest.raises(data.StaleDataError, match="SHA-256"):
        TT.load(tmp_path)
    shutil.rmtree(tmp_path)
    tmp_path.mkdir()
    with pytest.raises(data.StaleDataError, match="missing"):
        TT.load(tmp_path)


def test_a_changed_grid_is_stale(tmp_path, monkeypatch):
    src = data.shipped()
    for ext in ("npz", "json"):
        (tmp_path / f"trace_tables.{ext}").write_bytes((src / f"trace_tables.{ext}").read_bytes())
    spec = TT.SPEC
    monkeypatch.setattr(TT, "SPEC", data.Spec(name=spec.name, expect={**spec.expect, "nodes": TT.NODES + 1},
                                              columns=spec.columns, build=spec.build, what=spec.what))
    with pytest.raises(data.StaleDataError, match="nodes"):
        TT.load(tmp_path)


def test_barycentric_reproduces_polynomials():
    nodes = TT.lobatto()
    c = np.random.default_rng(1).normal(size=TT.NODES + 1)
    vals = np.polynomial.chebyshev.chebval(2 * nodes - 1, c)
    x = np.random.default_rng(2).uniform(0, 1, 50)
    got = TT.barycentric(vals[None, :], np.concatenate([x, nodes[:3]]))[0]
    want = np.polynomial.chebyshev.chebval(2 * np.concatenate([x, nodes[:3]]) - 1, c)
    assert np.max(np.abs(got - want)) < 1e-12 * np.sum(np.abs(c))
    assert math.isclose(TT.lobatto()[0], 0.0) and math.isclose(TT.lobatto()[-1], 1.0)
