"""Benchmark: eps(v), tau(v) curves from the master tables vs direct integration, and the cold start.

Run: ``python3 tests/benchmarks/bench_tables.py`` (writes ``tests/benchmarks/results/tables.md``).
Ratios are measured side by side in one run; absolute times depend on this shared 2-core machine.
"""

from __future__ import annotations

import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import physics  # noqa: E402

KW = dict(target="free-sphere", E=6e9, nu=0.3, rho=1560.0, d=1e-4, D=12000.0)


def best_of(fn, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return min(ts), statistics.median(ts)


def main(n=1000, direct_points=1000):
    v = np.logspace(-4, 4, n)
    physics.collide(v, **KW)  # load the table once (cold start measured separately)
    t_tab, t_tab_med = best_of(lambda: physics.collide(v, **KW), 200)
    physics.api._solve_cached.cache_clear()
    vd = v[:: max(1, n // direct_points)]
    t0 = time.perf_counter()
    direct = physics.collide(vd, method="direct", **KW)
    t_dir = (time.perf_counter() - t0) * n / vd.size
    tab = physics.collide(vd, **KW)
    err = max(np.max(np.abs(tab.eps / direct.eps - 1)), np.max(np.abs(tab.tau / direct.tau - 1)))
    cold = []
    code = ("import time; t0=time.perf_counter(); import numpy; t1=time.perf_counter(); "
            "import physics.master as m; m.table(); t2=time.perf_counter(); print(t1-t0, t2-t1)")
    for _ in range(7):
        out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
        cold.append(tuple(map(float, out.stdout.split())))
    rows = [
        ("1000-point eps(v)+tau(v) curve, master tables", f"{t_tab * 1e3:.3f} ms (median {t_tab_med * 1e3:.3f} ms)"),
        ("same curve, direct DOP853 integration", f"{t_dir:.2f} s"),
        ("speed-up", f"{t_dir / t_tab:,.0f}x"),
        ("max relative difference table vs direct (eps, tau)", f"{err:.1e}"),
        ("cold start: import physics + load + verify tables (after numpy)",
         f"median {statistics.median(c[1] for c in cold) * 1e3:.0f} ms"),
        ("for scale: import numpy alone", f"median {statistics.median(c[0] for c in cold) * 1e3:.0f} ms"),
    ]
    md = [f"# Master-table benchmark ({time.strftime('%Y-%m-%d')}, {platform.machine()}, "
          f"{platform.python_version()}, numpy {np.__version__})", "",
          "Command: `python3 tests/benchmarks/bench_tables.py`", "", "| what | result |", "|---|---|"]
    md += [f"| {a} | {b} |" for a, b in rows]
    text = "\n".join(md) + "\n"
    out = ROOT / "tests" / "benchmarks" / "results" / "tables.md"
    out.write_text(text)
    print(text)


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    main(direct_points=20 if quick else 1000)
