"""The browser's trace lookup (explorer.clientside.TRACE_JS, run by node) against physics.trace_table."""

import json
import shutil
import subprocess

import numpy as np
import pytest

from explorer import clientside
from physics import trace_table as TT

pytestmark = pytest.mark.skipif(shutil.which("node") is None, reason="node (to run the page's JavaScript) not installed")


def _run_js(criterion: str, betas, points: int, dtype=np.float64) -> list:
    cols = clientside.trace_columns("hkk", criterion, dtype=dtype)
    tab = {k: v.ravel().tolist() for k, v in cols.items()}
    js = (clientside.TRACE_JS + f"const TAB = {json.dumps(tab)};\nconst SPEC = {json.dumps(clientside.trace_spec('hkk', criterion))};\n"
          f"const out = [];\nfor (const b of {json.dumps(list(map(float, betas)))}) {{\n"
          f"  const P = hkk_trace_point(TAB, SPEC, b);\n  const c = hkk_trace_sample(P, {points});\n"
          "  const o = {tau: P.tau, eps: P.eps, xm: P.xm, x_end: P.nodes[2 * (P.N + 1) + P.N]};\n"
          "  for (const k in c) o[k] = Array.from(c[k]);\n  out.push(o);\n}\n"
          "process.stdout.write(JSON.stringify(out));\n")
    res = subprocess.run(["node"], input=js, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr[-2000:]
    return json.loads(res.stdout)


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_js_lookup_equals_python_on_the_same_points(criterion):
    lo, hi = TT.RANGES[("hkk", criterion)]
    rng = np.random.default_rng(11)
    betas = np.concatenate([10 ** rng.uniform(np.log10(lo), np.log10(hi), 60), [0.0, 1e-9, lo, hi, 1.0]])
    out = _run_js(criterion, betas, 400)
    tab = TT.table()
    worst = 0.0
    for b, o in zip(betas, out):
        pt = tab.point(float(b), "hkk", criterion)
        t, c = pt.sample(400)
        assert o["tau"] == pytest.approx(pt.tau, rel=1e-13)
        assert o["eps"] == pytest.approx(pt.eps, rel=1e-13)
        assert o["xm"] == pytest.approx(pt.x_max, rel=1e-13)
        worst = max(worst, np.max(np.abs(np.array(o["t"]) - t)) / pt.tau)
        for js_key, py_key in (("delta", "x"), ("ddelta", "p"), ("F_el", "f_el"), ("F_dis", "f_dis"),
                               ("F_total", "f_total")):
            worst = max(worst, float(np.max(np.abs(np.array(o[js_key]) - c[py_key]))))
    assert worst < 1e-12, worst  # the same arithmetic: rounding only


@pytest.mark.parametrize("target", ["free-sphere", "plane", "fixed-sphere", "free-cylinder"])
def test_js_frames_equal_python_animation_frames(target):
    from explorer import animation, store

    tr = store.trace(E=6e9, nu=0.3, rho=1560.0, D=12000.0, d=1e-4, target=target, criterion="force", v=1.7)
    fr = animation.animation_frames(tr, target, d=1e-4)
    g = {"te": tr.t_end, "dmax": tr.delta_max, "d": 1e-4, "target": target, "mag": fr.magnification,
         "unit": fr.unit, "pre": animation.PRE, "post": animation.POST, "n": animation.N_FRAMES}
    cols = {"t": tr.t.tolist(), "delta": tr.delta.tolist(), "F_total": tr.F_total.tolist()}
    js = (clientside.FRAMES_JS + f"const F = hkk_frames({json.dumps(cols)}, {json.dumps(g)});\n"
          "const o = {r: F.r, ghost_x: F.ghost_x, delta_end_rel: F.delta_end_rel};\n"
          "for (const k of ['t', 'x1', 'x2', 'delta_n', 'force_n']) o[k] = Array.from(F[k], (x) => isNaN(x) ? null : x);\n"
          "process.stdout.write(JSON.stringify(o));\n")
    res = subprocess.run(["node"], input=js, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr[-2000:]
    o = json.loads(res.stdout)
    meta = animation.Animation._meta_data(fr)
    assert o["r"] == pytest.approx(fr.radius, rel=1e-15)
    assert o["ghost_x"] == pytest.approx(meta["ghost_x"][0], rel=1e-12, abs=1e-12)
    assert o["delta_end_rel"] == pytest.approx(fr.delta_end_rel, abs=1e-13)
    for k in ("t", "x1", "x2", "force_n"):
        assert np.max(np.abs(np.array(o[k], float) - getattr(fr, k))) < 1e-12 * max(1.0, np.max(np.abs(getattr(fr, k))))
    dn = np.array([np.nan if x is None else x for x in o["delta_n"]])
    assert np.array_equal(np.isnan(dn), np.isnan(fr.delta_n))
    assert np.nanmax(np.abs(dn - fr.delta_n)) < 1e-12


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_js_energy_equals_python_on_the_same_points(criterion):
    """The static page's energy bars (clientside.ENERGY_JS) against physics.energy.quadrature_energy_at."""
    from physics.energy import PANELS, quadrature_energy_at

    lo, hi = TT.RANGES[("hkk", criterion)]
    rng = np.random.default_rng(23)
    betas = np.concatenate([10 ** rng.uniform(np.log10(lo), np.log10(hi), 25), [0.0, lo, hi, 1.0]])
    cols = clientside.trace_columns("hkk", criterion)
    tab = {k: v.ravel().tolist() for k, v in cols.items()}
    tabl = TT.table()
    times = []
    for b in betas:
        pt = tabl.point(float(b), "hkk", criterion)
        times.append((np.concatenate([[-0.3], rng.uniform(0.0, pt.tau, 40), [0.0, pt.t_max, pt.tau,
                                                                              pt.tau + 0.5]])).tolist())
    js = (clientside.TRACE_JS + clientside.ENERGY_JS + f"const TAB = {json.dumps(tab)};\n"
          f"const SPEC = {json.dumps(clientside.trace_spec('hkk', criterion))};\n"
          f"const B = {json.dumps(list(map(float, betas)))}, TS = {json.dumps(times)};\nconst out = [];\n"
          f"for (let i = 0; i < B.length; i++) {{\n  const e = hkk_energy(hkk_trace_point(TAB, SPEC, B[i]), TS[i], {PANELS});\n"
          "  out.push({kin: Array.from(e.kin), el: Array.from(e.el), dis: Array.from(e.dis)});\n}\n"
          "process.stdout.write(JSON.stringify(out));\n")
    res = subprocess.run(["node"], input=js, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr[-2000:]
    worst = 0.0
    for b, ts, o in zip(betas, times, json.loads(res.stdout)):
        pt = tabl.point(float(b), "hkk", criterion)
        ts = np.array(ts)
        inside = ts[1:-1]
        k, u, q = quadrature_energy_at(pt, inside)
        for key, py in (("kin", k), ("el", u), ("dis", q)):
            worst = max(worst, float(np.max(np.abs(np.array(o[key][1:-1]) - py))))
        assert (o["kin"][0], o["el"][0], o["dis"][0]) == (1.0, 0.0, 0.0)  # approach
        assert [o[key][-1] for key in ("kin", "el", "dis")] == pytest.approx([k[-1], u[-1], q[-1]], abs=1e-12)  # after separation
    assert worst < 1e-12, worst  # the same arithmetic: rounding only
