"""Seconds-long smoke version of ``work_precision.py`` for CI: exits non-zero on any failure.

Run: ``python3 tests/benchmarks/smoke_work_precision.py``. Checks, at beta = 0.7 for both criteria:
the reference (DOP853, rtol 1e-13) agrees with Radau (rtol 1e-10) to 1e-9; the fixed-step scheme
converges with a measured order between 1.2 and 2.2 (1.5 expected: the sqrt(x) damping at first touch);
each adaptive solver's error falls as rtol falls; the master table agrees with the reference to 1e-9;
and one table lookup of 1000 velocities is faster than one DOP853 solve.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from physics import master  # noqa: E402
from physics.closed_forms import TAU_ELASTIC  # noqa: E402
from physics.integrate import solve_fixed_step, solve_reduced  # noqa: E402


def main() -> int:
    failures = []

    def check(ok, what):
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    b = 0.7
    for crit in ("force", "overlap"):
        ref = solve_reduced(b, criterion=crit, rtol=1e-13)
        rad = solve_reduced(b, criterion=crit, method="Radau", rtol=1e-10)
        check(abs(rad.eps / ref.eps - 1) < 1e-9, f"{crit}: Radau 1e-10 vs DOP853 1e-13, eps diff {abs(rad.eps / ref.eps - 1):.1e}")
        errs = [abs(solve_fixed_step(b, dt=TAU_ELASTIC / n, criterion=crit).eps / ref.eps - 1) for n in (200, 800, 3200)]
        order = -math.log(errs[-1] / errs[0]) / math.log(16.0)
        check(1.2 < order < 2.2, f"{crit}: fixed-step order {order:.2f} (errors {', '.join(f'{e:.1e}' for e in errs)})")
        for m in ("RK45", "DOP853", "LSODA", "Radau"):
            e1, e2 = (abs(solve_reduced(b, criterion=crit, method=m, rtol=rt).eps / ref.eps - 1) for rt in (1e-4, 1e-8))
            check(e2 < e1 and e2 < 1e-6, f"{crit}: {m} err {e1:.1e} at rtol 1e-4 -> {e2:.1e} at 1e-8")
        tab = float(master.lookup(b, crit)[0])
        check(abs(tab / ref.eps - 1) < 1e-9, f"{crit}: table vs reference {abs(tab / ref.eps - 1):.1e}")
    bb = np.full(1000, b)
    master.lookup(bb)
    t0 = time.perf_counter()
    master.lookup(bb)
    t_tab = time.perf_counter() - t0
    t0 = time.perf_counter()
    solve_reduced(b)
    t_dir = time.perf_counter() - t0
    check(t_tab < t_dir, f"1000-element table lookup {t_tab * 1e3:.2f} ms < one DOP853 solve {t_dir * 1e3:.1f} ms")
    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    raise SystemExit(main())
