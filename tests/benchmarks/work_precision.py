"""Work-precision benchmark: run time against error for every way of computing one collision.

Run (not part of the default test run; ~5-8 minutes on the shared 2-core machine)::

    python3 tests/benchmarks/work_precision.py            # writes results/work_precision.md
                                                           # and assets/work_precision.png
    python3 tests/benchmarks/work_precision.py --no-png    # table only

Methods compared, for ``eps`` and ``tau*`` of the reduced HKK problem (:mod:`physics.reduced`) at a
near-elastic, a moderate and an extreme ``beta``, for both end criteria (Sec. III C):

* the paper's fixed-step velocity Verlet / leap-frog, :func:`physics.integrate.solve_fixed_step`,
  at ``dt = TAU_ELASTIC / N`` for a ladder of ``N`` (steps per *elastic* collision);
* SciPy's adaptive ``RK45``, ``DOP853``, ``LSODA`` and ``Radau`` through
  :func:`physics.integrate.solve_reduced` at a ladder of ``rtol``;
* the cached master curves, :func:`physics.master.lookup`.

Reference: DOP853 at ``rtol = 1e-13``. Its accuracy is shown independently of itself by (a) Radau
(implicit collocation, a different family) at ``rtol = 1e-12`` and (b) near the elastic limit, the
series ``1 - eps = C1 beta + C2 beta^2 + ...`` with ``C1`` the closed form
:data:`physics.closed_forms.C1_SMALL_DAMPING`: ``g(beta) = ((1-eps)/(C1 beta) - 1)/beta`` must be a
straight line in ``beta`` (``C2/C1 + (C3/C1) beta``); the line through ``beta = 1e-6, 1e-5`` predicts
``1 - eps`` at ``1e-4``.

Also measured: orders of convergence (slope of ``log err`` against ``log`` work), the cheapest
method for ``1e-6`` and ``1e-10`` relative error in ``eps``, and the fixed step needed to reproduce
the Fig. 2 asymptotic slopes ``d ln eps / d ln v`` (``-1/3`` force, ``-1`` overlap) to one part
per million, as the paper claims its leap-frog runs were verified (Sec. III C).
Times are the best of a few repeats in one process on a shared machine: ratios are meaningful,
absolute values are indicative only.
"""

from __future__ import annotations

import argparse
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from physics import master  # noqa: E402
from physics.closed_forms import C1_SMALL_DAMPING, TAU_ELASTIC  # noqa: E402
from physics.integrate import solve_fixed_step, solve_reduced  # noqa: E402

OUT_MD = ROOT / "tests" / "benchmarks" / "results" / "work_precision.md"
OUT_PNG = ROOT / "assets" / "work_precision.png"

#: beta of the three regimes per criterion. The overlap criterion's extreme is 1e2, not 1e3: its
#: collision lasts tau* ~ beta ln beta (21000 reduced units at 1e3), which makes one reference
#: solve take ~6 s and a fixed-step run tens of seconds.
CASES = {"force": (1e-4, 0.7, 1e3), "overlap": (1e-4, 0.7, 1e2)}
REF_RTOL = 1e-13
RTOLS = {
    "RK45": [10.0**-k for k in range(3, 12)],
    "DOP853": [10.0**-k for k in range(3, 14)],
    "LSODA": [10.0**-k for k in range(3, 13)],
    "Radau": [10.0**-k for k in range(3, 13)],
}
#: Fixed-step ladder in steps per *actual* collision n = tau*/dt (reported as N = TAU_ELASTIC/dt):
#: ratio sqrt(2), so both phases of the end-of-contact interpolation are sampled.
N_LADDER = [2.0 ** (k / 2) for k in range(8, 35)]
FIG2 = {"force": 1e4, "overlap": 1e2}  # beta1 of the slope pair (beta1, beta1 * 10^(1/5))
COLORS = {"verlet": "#d62728", "RK45": "#1f77b4", "DOP853": "#2ca02c", "LSODA": "#9467bd",
          "Radau": "#ff7f0e", "table": "#000000"}


def timed(fn, *, budget=0.3, max_repeat=5):
    """(result, best time [s]) over repeats until ``budget`` seconds are spent (at least 1 run)."""
    best, out, spent, k = math.inf, None, 0.0, 0
    while k < max_repeat and (k == 0 or spent < budget):
        t0 = time.perf_counter()
        out = fn()
        dt = time.perf_counter() - t0
        best, spent, k = min(best, dt), spent + dt, k + 1
    return out, best


def rel(a, b):
    return abs(a / b - 1.0)


def run_case(crit, beta, ref):
    """All method runs of one (criterion, beta): a list of dict rows."""
    rows = []

    def add(method, setting, r, t, work):
        rows.append(dict(method=method, setting=setting, time=t, work=work,
                         err_eps=rel(r[0], ref.eps), err_ome=rel(r[1], ref.one_minus_eps),
                         err_tau=rel(r[2], ref.tau)))

    for n in N_LADDER:
        dt = ref.tau / n
        if ref.tau / dt > 3e5:
            continue
        try:
            f, t = timed(lambda: solve_fixed_step(beta, dt=dt, criterion=crit), budget=0.05, max_repeat=2)
        except RuntimeError:
            continue
        add("verlet", TAU_ELASTIC / dt, (f.eps, f.one_minus_eps, f.tau), t, f.nfev)
    for m, rtols in RTOLS.items():
        for rt in rtols:
            try:
                r, t = timed(lambda: solve_reduced(beta, criterion=crit, method=m, rtol=rt), budget=0.2, max_repeat=3)
            except RuntimeError:
                continue
            add(m, rt, (r.eps, r.one_minus_eps, r.tau), t, r.nfev)
    master.lookup(beta, crit)
    (e, o, ta, _), t = timed(lambda: master.lookup(beta, crit), budget=0.05, max_repeat=200)
    add("table", "scalar", (float(e), float(o), float(ta)), t, 1)
    bb = np.full(1000, beta)
    _, tv = timed(lambda: master.lookup(bb, crit), budget=0.05, max_repeat=50)
    rows[-1]["time_vec"] = tv / 1000
    return rows


def fit_order(rows, method, key="err_eps", floor=3e-13):
    """Slope of -log(err) against log(work) over the points above the reference floor."""
    pts = [(r["work"], r[key]) for r in rows if r["method"] == method and floor < r[key] < 1e-2]
    if len(pts) < 3:
        return float("nan")
    w, e = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(-np.polyfit(w, e, 1)[0])


def reference_checks():
    """Independent accuracy of the reference: Radau agreement and the small-beta series."""
    out = {}
    for crit, betas in CASES.items():
        for b in betas:
            ref = solve_reduced(b, criterion=crit, rtol=REF_RTOL)
            rad = solve_reduced(b, criterion=crit, method="Radau", rtol=1e-12)
            out[(crit, b)] = dict(ref=ref, d_eps=rel(rad.eps, ref.eps), d_ome=rel(rad.one_minus_eps, ref.one_minus_eps),
                                  d_tau=rel(rad.tau, ref.tau))
    # Overlap criterion: 1 - eps is a power series in beta. Force criterion: it ends earlier, at
    # x_end ~ beta, and misses the last stretch of the overlap path (x from beta to 0 at x' ~ -1),
    # over which x'' = -x^(3/2) + beta x^(1/2) changes x' by (2/3 - 2/5) beta^(5/2) = (4/15) beta^(5/2):
    # 1 - eps_force = (1 - eps_overlap) - (4/15) beta^(5/2) + O(beta^(7/2)).
    series = {}
    g = {}
    for b in (1e-5, 3e-5, 1e-4):
        r = solve_reduced(b, criterion="overlap", rtol=REF_RTOL)
        g[b] = (r.one_minus_eps / (C1_SMALL_DAMPING * b) - 1.0) / b
    slope = (g[3e-5] - g[1e-5]) / (3e-5 - 1e-5)
    g_pred = g[1e-5] + slope * (1e-4 - 1e-5)
    ome_pred = C1_SMALL_DAMPING * 1e-4 * (1.0 + 1e-4 * g_pred)
    for crit in CASES:
        pred = ome_pred - (4.0 / 15.0) * 1e-4**2.5 * (crit == "force")
        series[crit] = dict(g=g, C2_over_C1=g[1e-5] - slope * 1e-5, C3_over_C1=slope, pred=pred,
                            d_ome=rel(pred, out[(crit, 1e-4)]["ref"].one_minus_eps))
    return out, series


def fig2_steps(crit):
    """Smallest fixed step reproducing the reference slope d ln eps / d ln v to 1e-6 (relative)."""
    b1 = FIG2[crit]
    b2 = b1 * 10.0**0.2  # one decade in v, since beta ~ v^(1/5)
    r1, r2 = (solve_reduced(b, criterion=crit, rtol=REF_RTOL) for b in (b1, b2))
    s_ref = math.log(r2.eps / r1.eps) / math.log(10.0)
    s_inf = -1.0 / 3.0 if crit == "force" else -1.0
    hist = []
    ok_run = 0
    for k in range(8, 46):
        n = 2.0 ** (k / 2)  # steps per collision at beta1
        dt = r1.tau / n
        if r1.tau / dt > 4e6 or r2.tau / dt > 4e6:
            break
        f1 = solve_fixed_step(b1, dt=dt, criterion=crit)
        f2 = solve_fixed_step(b2, dt=dt, criterion=crit)
        s = math.log(f2.eps / f1.eps) / math.log(10.0)
        err = abs(s / s_ref - 1.0)
        hist.append((n, dt, err))
        ok_run = ok_run + 1 if err <= 1e-6 else 0
        if ok_run == 3:  # three consecutive ladder steps pass: the first of them is the answer
            n_ok, dt_ok, _ = hist[-3]
            return dict(beta=(b1, b2), s_ref=s_ref, s_inf=s_inf, n=n_ok, dt=dt_ok,
                        N=TAU_ELASTIC / dt_ok, hist=hist, tau=(r1.tau, r2.tau))
    return dict(beta=(b1, b2), s_ref=s_ref, s_inf=s_inf, n=None, dt=None, N=None, hist=hist,
                tau=(r1.tau, r2.tau))


def fmt(x, p=2):
    return "n/a" if x is None or not np.isfinite(x) else f"{x:.{p}e}"


def cheapest(rows, target):
    ok = [r for r in rows if r["err_eps"] <= target]
    if not ok:
        return None
    return min(ok, key=lambda r: r["time"])


def setting_str(r):
    if r["method"] == "verlet":
        return f"N = {r['setting']:.3g}"
    if r["method"] == "table":
        return "lookup"
    return f"rtol = {r['setting']:.0e}"


def make_png(results, path):
    from bokeh.layouts import column, gridplot
    from bokeh.models import Div, Legend, LegendItem
    from bokeh.plotting import figure

    from explorer.render import save_png

    figs, items = [], {}
    for crit, betas in CASES.items():
        for key, qname in (("err_eps", "ε"), ("err_tau", "τ")):
            row = []
            for b in betas:
                rows = results[(crit, b)]
                f = figure(width=400, height=300, x_axis_type="log", y_axis_type="log",
                           toolbar_location=None, title=f"{crit} criterion, β = {b:g}: error in {qname}",
                           x_axis_label="run time per collision [s]", x_range=(5e-8, 20),
                           y_axis_label=f"relative error in {qname} [-]", y_range=(1e-16, 1.0))
                f.title.text_font_size = "11pt"
                for m, color in COLORS.items():
                    pts = [(r["time"], max(r[key], 1e-16)) for r in rows if r["method"] == m and r[key] < 1.0]
                    if not pts:
                        continue
                    xs, ys = zip(*pts)
                    if m == "table":
                        g = f.scatter(xs, ys, size=12, marker="star", color=color)
                    else:
                        ln = f.line(xs, ys, color=color, line_width=2, alpha=0.8)
                        g = f.scatter(xs, ys, size=5, color=color)
                        items.setdefault(m, [ln, g])
                    if m == "table":
                        items.setdefault(m, [g])
                        tv = [r["time_vec"] for r in rows if r["method"] == "table"]
                        gv = f.scatter(tv, [ys[0]], size=12, marker="star", fill_color="white", color=color)
                        items.setdefault("table-vec", [gv])
                f.line([1e-7, 1e2], [1e-6, 1e-6], color="gray", line_dash="dashed")
                f.line([1e-7, 1e2], [1e-10, 1e-10], color="gray", line_dash="dotted")
                row.append(f)
            figs.append(row)
    labels = {"verlet": "fixed-step Verlet (paper)", "RK45": "SciPy RK45",
              "DOP853": "SciPy DOP853", "LSODA": "SciPy LSODA", "Radau": "SciPy Radau",
              "table": "table, one scalar", "table-vec": "table, per element of 1000"}
    leg_fig = figure(width=1200, height=70, toolbar_location=None, outline_line_color=None)
    leg_fig.axis.visible = False
    leg_fig.grid.visible = False
    renderers = []
    for m in list(COLORS) + ["table-vec"]:
        if m in items:
            rr = leg_fig.scatter([0], [0], color=COLORS.get(m, "#000000"), size=8, visible=False,
                                 marker="star" if m.startswith("table") else "circle",
                                 fill_color="white" if m == "table-vec" else COLORS.get(m, "#000000"))
            renderers.append(LegendItem(label=labels[m], renderers=[rr]))
    leg = Legend(items=renderers, orientation="horizontal", location="center", label_text_font_size="11pt",
                 border_line_color=None)
    leg_fig.add_layout(leg, "center")
    head = Div(text="<b>Work-precision of one HKK collision</b> (reduced problem; reference DOP853 at "
                    "rtol 1e-13). Gray lines: 1e-6 (dashed) and 1e-10 (dotted) relative error. "
                    "Errors below 1e-16 are drawn at 1e-16; unstable runs (error ≥ 1) are left out.",
               width=1200, styles={"font-size": "12pt"})
    grid = gridplot(figs, toolbar_location=None)
    save_png(column(head, leg_fig, grid), path, width=1240, height=1380, title="work precision")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--no-png", action="store_true")
    args = ap.parse_args(argv)
    t_start = time.perf_counter()
    checks, series = reference_checks()
    results = {}
    for crit, betas in CASES.items():
        for b in betas:
            results[(crit, b)] = run_case(crit, b, checks[(crit, b)]["ref"])
            print(f"  {crit} beta={b:g} done ({time.perf_counter() - t_start:.0f} s)", file=sys.stderr)
    slopes = {c: fig2_steps(c) for c in CASES}
    print(f"  Fig. 2 slopes done ({time.perf_counter() - t_start:.0f} s)", file=sys.stderr)

    md = [f"# Work-precision benchmark ({time.strftime('%Y-%m-%d')}, {platform.machine()}, "
          f"Python {platform.python_version()}, numpy {np.__version__})", "",
          "Command: `python3 tests/benchmarks/work_precision.py` (see its docstring). Reduced HKK problem; "
          "errors are relative to DOP853 at rtol 1e-13; times are per collision, best of a few repeats on "
          "a shared 2-core machine. `N` = steps per elastic collision (`dt = TAU_ELASTIC / N`), "
          "`steps` = right-hand-side evaluations (adaptive) or steps taken (fixed step).", ""]
    md += ["## Accuracy of the reference", "",
           "| criterion | beta | eps (ref) | 1-eps (ref) | tau* (ref) | Radau 1e-12 vs ref: eps | 1-eps | tau |",
           "|---|---|---|---|---|---|---|---|"]
    for (crit, b), c in checks.items():
        r = c["ref"]
        md.append(f"| {crit} | {b:g} | {r.eps:.15g} | {r.one_minus_eps:.12e} | {r.tau:.13g} | "
                  f"{fmt(c['d_eps'])} | {fmt(c['d_ome'])} | {fmt(c['d_tau'])} |")
    md += ["", "Small-damping series (an independent check of the reference at beta = 1e-4): "
           "`g(beta) = ((1-eps)/(C1 beta) - 1)/beta` of the overlap criterion, with `C1 = "
           f"{C1_SMALL_DAMPING:.15g}` (closed form), is a straight line `C2/C1 + (C3/C1) beta`; the line "
           "through beta = 1e-5 and 3e-5 predicts 1 - eps at 1e-4. The force criterion ends earlier "
           "(at x_end ~ beta) and misses `(4/15) beta^(5/2)` of the overlap path's velocity change "
           "(derivation in `reference_checks`), so `1 - eps_force = 1 - eps_overlap - (4/15) beta^(5/2)`.", "",
           "| criterion | g(1e-5) | g(3e-5) | g(1e-4) | C2/C1 | C3/C1 | 1-eps at 1e-4 predicted | vs reference |",
           "|---|---|---|---|---|---|---|---|"]
    for crit, s in series.items():
        g = s["g"]
        md.append(f"| {crit} | {g[1e-5]:.9f} | {g[3e-5]:.9f} | {g[1e-4]:.9f} | {s['C2_over_C1']:.9f} | "
                  f"{s['C3_over_C1']:.5f} | {s['pred']:.12e} | {fmt(s['d_ome'])} |")
    md += ["", "## Measured orders of convergence", "",
           "Slope of `-log(err eps)` against `log(work)` (work = steps for the fixed-step scheme, "
           "right-hand-side evaluations for the adaptive solvers), over the points with "
           "3e-13 < err < 1e-2. Classical orders: Verlet 2, RK45 5, DOP853 8, Radau 5 (stiffly accurate), "
           "LSODA variable (1-12).", "",
           "| criterion | beta | Verlet (eps) | Verlet (tau) | RK45 | DOP853 | LSODA | Radau |", "|---|---|---|---|---|---|---|---|"]
    for (crit, b), rows in results.items():
        md.append(f"| {crit} | {b:g} | {fit_order(rows, 'verlet'):.2f} | {fit_order(rows, 'verlet', 'err_tau'):.2f} | "
                  + " | ".join(f"{fit_order(rows, m):.1f}" for m in ("RK45", "DOP853", "LSODA", "Radau")) + " |")

    md += ["", "## Cheapest method for a given relative error in eps", "",
           "The master table (error <= 1.3e-10 everywhere, 3e-12 for the force criterion) beats every "
           "integrator at both targets whenever more than one velocity is needed; for a single scalar call "
           "its NumPy overhead (~0.1 ms) is comparable to a coarse fixed-step run. Among integrators:", "",
           "| criterion | beta | integrator, err <= 1e-6 | time | integrator, err <= 1e-10 | time | table lookup (scalar / per element of 1000) | table error |",
           "|---|---|---|---|---|---|---|---|"]
    for (crit, b), rows in results.items():
        cells = []
        for target in (1e-6, 1e-10):
            ch = cheapest([r for r in rows if r["method"] != "table"], target)
            cells += ["none"] if ch is None else [f"{ch['method']} {setting_str(ch)}"]
            cells += [fmt(ch["time"]) + " s" if ch else "-"]
        tab = [r for r in rows if r["method"] == "table"][0]
        md.append(f"| {crit} | {b:g} | " + " | ".join(cells) + f" | {tab['time'] * 1e6:.1f} us / "
                  f"{tab['time_vec'] * 1e9:.0f} ns | {fmt(tab['err_eps'])} |")

    md += ["", "## Fixed step for one part per million on the Fig. 2 slopes", "",
           "Slope `s = d ln eps / d ln v` between `beta1` and `beta2 = beta1 10^(1/5)` (one decade of v, "
           "since `beta ~ v^(1/5)`). The answer is the largest step of a sqrt(2) ladder from which three "
           "consecutive ladder steps reproduce the reference slope to 1e-6 (relative).", "",
           "| criterion | beta1 | s (reference) | asymptote | s - asymptote | steps per collision at beta1 | N = TAU_ELASTIC/dt | dt (reduced) |",
           "|---|---|---|---|---|---|---|---|"]
    for crit, s in slopes.items():
        md.append(f"| {crit} | {s['beta'][0]:g} | {s['s_ref']:.10f} | {s['s_inf']:.6f} | "
                  f"{s['s_ref'] - s['s_inf']:.2e} | {fmt(s['n'], 3)} | {fmt(s['N'], 3)} | {fmt(s['dt'], 3)} |")
    for crit, s in slopes.items():
        md += ["", f"Slope error against steps per collision ({crit}): " + ", ".join(
            f"{n:.0f}: {e:.1e}" for n, _, e in s["hist"])]

    md += ["", "## All runs", ""]
    for (crit, b), rows in results.items():
        md += [f"### {crit} criterion, beta = {b:g}", "", "| method | setting | time [s] | steps | err eps | err 1-eps | err tau |",
               "|---|---|---|---|---|---|---|"]
        for r in rows:
            md.append(f"| {r['method']} | {setting_str(r)} | {r['time']:.2e} | {r['work']} | {fmt(r['err_eps'])} | "
                      f"{fmt(r['err_ome'])} | {fmt(r['err_tau'])} |")
        md.append("")
    md.append(f"Total benchmark time: {time.perf_counter() - t_start:.0f} s.")
    OUT_MD.parent.mkdir(parents=True, exist_ok=True)
    OUT_MD.write_text("\n".join(md) + "\n")
    if not args.no_png:
        make_png(results, OUT_PNG)
    print("\n".join(md[: md.index("## All runs")]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
