"""The trace tables against direct integration at random groups and normalised times.

``python tests/benchmarks/trace_table_accuracy.py [--points 500] [--seed 18] [--out FILE]`` draws, for
each (law, criterion), ``points`` groups ``b`` log-uniform over the table's range and one normalised
time ``u = t / tau`` each (a third uniform, a third within ``10^-10..1`` of first touch, a third as
close to the end), integrates each collision directly (DOP853 dense output, rtol 1e-12) and prints
the worst error of every drawn curve (over the maximum of its absolute value, found on a dense
sample refined by a bounded search) and the worst relative error of the readout scalars. Exit code 1
if any curve is worse than :data:`TARGET`. ``tests/physics/test_trace_table.py`` runs a smaller draw.
"""

from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

TARGET = 1e-6
CURVES = ("x", "p", "f_el", "f_dis", "f_total")
SCALARS = ("tau", "eps", "x_max", "x_end/x_max")


def _direct(b: float, law: str, criterion: str):
    """Raw reduced curves ``t -> dict`` and their maxima (dense sample in ``t^alpha`` and ``t``, refined)."""
    from scipy.optimize import minimize_scalar

    from physics.integrate import solve_reduced
    from physics.laws import LAWS

    lw = LAWS[law]
    r = solve_reduced(b, law=law, criterion=criterion, rtol=1e-12, dense=True)

    def raw(t):
        x, p = r.at(t)
        fd = b * x**lw.alpha * p
        return {"x": x, "p": p, "f_el": x**1.5, "f_dis": fd, "f_total": x**1.5 + fd}

    grid = np.unique(np.concatenate([np.linspace(0.0, 1.0, 20001) ** lw.m, np.linspace(0.0, 1.0, 20001)])) * r.tau
    sample = raw(grid)
    mx = {}
    for k in CURVES:
        y = np.abs(sample[k])
        i = int(np.argmax(y))
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
        best = float(y[i])
        if hi > lo:
            res = minimize_scalar(lambda s: -abs(float(raw(np.array([s]))[k][0])), bounds=(lo, hi),
                                  method="bounded", options={"xatol": 1e-15 * r.tau})
            best = max(best, -float(res.fun))
        mx[k] = best
    return r, raw, mx


def draw(n: int, seed: int, law: str, criterion: str, b_max: float | None = None):
    """``(b, u)`` pairs of one draw (fixed ``seed``)."""
    from physics import trace_table as TT

    lo, hi = TT.RANGES[(law, criterion)]
    hi = min(hi, b_max) if b_max else hi
    rng = np.random.default_rng([seed, sorted(TT.RANGES).index((law, criterion))])
    b = 10 ** rng.uniform(math.log10(lo), math.log10(hi), n)
    kind = np.arange(n) % 3
    e = 10 ** rng.uniform(-10, 0, n)
    u = np.where(kind == 0, rng.uniform(0, 1, n), np.where(kind == 1, e, 1.0 - e))
    return b, np.clip(u, 0.0, 1.0)


def worst_errors(n: int, seed: int, law: str, criterion: str, *, b_max: float | None = None, table=None):
    """Worst errors ``(curves, scalars, where)`` of the table against direct integration over one draw.

    ``curves[k]`` is ``max |table - direct| / max|direct|`` of curve ``k`` at equal ``t / tau``;
    ``scalars`` the worst relative errors of ``tau, eps, x_max`` and the absolute error of
    ``x_end / x_max``; ``where[k]`` the ``(b, u)`` of each curve's worst point.
    """
    from physics import trace_table as TT

    tab = table or TT.table()
    worst = dict.fromkeys(CURVES, 0.0)
    where = dict.fromkeys(CURVES, None)
    ws = dict.fromkeys(SCALARS, 0.0)
    for b, u in zip(*draw(n, seed, law, criterion, b_max)):
        r, raw, mx = _direct(float(b), law, criterion)
        pt = tab.point(float(b), law, criterion)
        got = pt.at(np.array([u * pt.tau]))
        ref = raw(np.array([u * r.tau]))
        for k in CURVES:
            e = abs(float(got[k][0]) - float(ref[k][0]) / mx[k])
            if e > worst[k]:
                worst[k], where[k] = e, (float(b), float(u))
        for k, g, d in (("tau", pt.tau, r.tau), ("eps", pt.eps, r.eps), ("x_max", pt.x_max, r.x_max)):
            ws[k] = max(ws[k], abs(g / d - 1.0))
        ws["x_end/x_max"] = max(ws["x_end/x_max"], abs(pt.x_end / pt.x_max - r.x_end / r.x_max))
    return worst, ws, where


def main(argv=None) -> int:
    from physics import trace_table as TT

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=500)
    ap.add_argument("--seed", type=int, default=18)
    ap.add_argument("--out", default=None, help="also write the table as Markdown here")
    a = ap.parse_args(argv)
    rows = []
    ok = True
    t0 = time.perf_counter()
    for law, crit in TT.RANGES:
        t1 = time.perf_counter()
        w, s, where = worst_errors(a.points, a.seed, law, crit)
        ok &= all(v < TARGET for v in w.values())
        k = max(w, key=w.get)
        rows.append(f"| {law} | {crit} | " + " | ".join(f"{w[c]:.1e}" for c in CURVES) + " | "
                    + " | ".join(f"{s[c]:.1e}" for c in SCALARS)
                    + f" | b = {where[k][0]:.3g}, u = {where[k][1]:.3g} | {time.perf_counter() - t1:.0f} s |")
        print(rows[-1], flush=True)
    head = ("| law | criterion | " + " | ".join(CURVES) + " | " + " | ".join(SCALARS)
            + " | worst point | time |\n|" + "---|" * (len(CURVES) + len(SCALARS) + 4))
    size = sum(v.nbytes for v in TT.table().data.values())
    text = (f"# Trace tables against direct integration\n\n`python tests/benchmarks/trace_table_accuracy.py "
            f"--points {a.points} --seed {a.seed}`: {a.points} random (b, t/tau) per law and criterion; curves: "
            f"worst |table - direct| / max|direct| (target {TARGET:g}); scalars: worst relative error "
            f"(x_end/x_max: absolute). Table arrays: {size / 1e6:.2f} MB. Total {time.perf_counter() - t0:.0f} s.\n\n"
            + head + "\n" + "\n".join(rows) + "\n")
    if a.out:
        with open(a.out, "w", encoding="utf-8") as fh:
            fh.write(text)
    print(text)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
