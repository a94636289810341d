"""Benchmark: what the dashboard's damping laws cost per request, side by side in one process.

Run: ``python3 tests/benchmarks/bench_law_overlay.py`` (writes ``tests/benchmarks/results/law_overlay.md``).
Each row is the median of repeated fresh computations (the caches cleared before each), after one
warm-up that loads the tables: a law's curves (600 lookups), one calibration per law, and the whole
overlay (every other law calibrated, its curve and its eps at d/10), against the default HKK curves.
Absolute times depend on this shared 2-core machine; the ratios are the point.
"""

from __future__ import annotations

import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from physics import api, calibration, laws  # noqa: E402
from physics.geometry import target_geometry  # noqa: E402
from explorer import law_store, store  # noqa: E402

KW = dict(E=6e9, nu=0.3, rho=1560.0, d=1e-4, target="free-sphere")
V = 2e-6


def _clear():
    for f in (law_store._curves, law_store._overlay, law_store._point, calibration._calibrate, store._curves,
              api._solve_cached):
        f.cache_clear()


def timed(fn, repeat=7):
    ts = []
    for _ in range(repeat):
        _clear()
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts) * 1e3


def main():
    g = target_geometry(KW["target"], E=KW["E"], nu=KW["nu"], rho=KW["rho"], d=KW["d"])
    hkk = dict(D=12000.0)
    law_store.overlay(damping="hkk", values=hkk, v=V, **KW)  # warm-up: every table loaded once
    eps = law_store.overlay(damping="hkk", values=hkk, v=V, **KW).eps
    rows = [("HKK curves (explorer.store, the default view)",
             timed(lambda: store.curves(**KW, D=12000.0, criterion="force")))]
    for name in laws.LAWS:
        if name == "hkk":
            continue
        try:
            vals = calibration.calibrate(name, eps, g, V).values
        except ValueError:
            continue
        rows.append((f"{name}: curves", timed(lambda: law_store.curves(damping=name, values=vals, **KW))))
        rows.append((f"{name}: calibration", timed(lambda: calibration.calibrate(name, eps, g, V))))
    rows.append(("overlay of every other law (HKK selected)",
                 timed(lambda: law_store.overlay(damping="hkk", values=hkk, v=V, **KW))))
    base = rows[0][1]
    lines = ["# Damping laws in the dashboard: cost per request", "",
             f"`python3 tests/benchmarks/bench_law_overlay.py` on {platform.node()} "
             f"({platform.python_implementation()} {platform.python_version()}), MCC d = 100 um free sphere, "
             f"traced v = {V:g} m/s, eps = {eps:.4f}. Median of 7, caches cleared each time.", "",
             "| request | median [ms] | / HKK curves |", "|---|---:|---:|"]
    lines += [f"| {what} | {ms:.1f} | {ms / base:.2f} |" for what, ms in rows]
    lines += ["", "The flat laws (prescribed, tsuji, coeff_restitution) calibrate beyond their trace table at this "
              "eps and integrate (bounded by physics.calibration.MAX_SOLVES); in a server session every "
              "calibration and the overlay run in the worker pool."]
    out = ROOT / "tests" / "benchmarks" / "results" / "law_overlay.md"
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
