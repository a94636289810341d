"""Threads or processes for the dashboard's integrations: throughput and event-loop responsiveness.

``python3 tests/benchmarks/bench_pool.py [--jobs 16] [--workers 2]`` runs the same integrations
(the Fig. 1 trace at rtol 1e-10, a cohesive eps(v) point, gravity single impacts: what the dashboard
sends to its pool) once on the event loop, once in a thread pool and once in a process pool, while
an asyncio task on the loop measures how late a 5 ms sleep wakes up (the delay every other session's
message would see). Writes ``tests/benchmarks/results/pool.md``.
"""

from __future__ import annotations

import argparse
import asyncio
import concurrent.futures as cf
import datetime
import multiprocessing
import os
import platform
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

MCC = dict(E=6e9, nu=0.3, rho=1560.0, D=12000.0)


def job(i: int) -> float:
    """One integration of the kind the dashboard's pool runs (~10-100 ms), by index."""
    import physics
    from physics import cohesion, gravity

    kind = i % 3
    if kind == 0:
        physics.trace(1.0 + 0.01 * i, target="free-sphere", d=1e-4, points=400, rtol=1e-10, **MCC)
    elif kind == 1:
        cohesion.cohesive_collide(np.array([0.5 + 0.01 * i]), target="free-sphere", d=1e-4, gamma=0.01, **MCC)
    else:
        gravity.restitution_with_gravity(np.geomspace(0.05, 5.0, 8) * (1 + 0.01 * i), d=1e-4, **MCC)
    return time.perf_counter()


def _warm(_=None):
    job(0), job(1), job(2)


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


async def measure(run_jobs, jobs):
    lag = []
    stop = asyncio.Event()

    async def probe():
        while not stop.is_set():
            t = time.perf_counter()
            await asyncio.sleep(0.005)
            lag.append((time.perf_counter() - t - 0.005) * 1e3)

    p = asyncio.create_task(probe())
    await asyncio.sleep(0.05)
    t0 = time.perf_counter()
    await run_jobs(jobs)
    wall = time.perf_counter() - t0
    stop.set()
    await p
    return wall, lag


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--jobs", type=int, default=24)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    _warm()
    ctx = multiprocessing.get_context("forkserver")
    ctx.set_forkserver_preload(["physics", "physics.gravity", "physics.cohesion"])
    threads = cf.ThreadPoolExecutor(a.workers)
    procs = cf.ProcessPoolExecutor(a.workers, mp_context=ctx, initializer=_warm)
    list(threads.map(_warm, range(a.workers)))
    list(procs.map(time.sleep, [0.5] * a.workers))  # started and warmed

    async def on_loop(n):
        for i in range(n):
            job(i)
            await asyncio.sleep(0)

    def pooled(ex):
        async def run(n):
            loop = asyncio.get_running_loop()
            await asyncio.gather(*(loop.run_in_executor(ex, job, i) for i in range(n)))
        return run

    rows = []
    for name, fn in (("on the event loop", on_loop), (f"{a.workers} threads", pooled(threads)),
                     (f"{a.workers} processes", pooled(procs)), ("on the event loop (again)", on_loop),
                     (f"{a.workers} threads (again)", pooled(threads)),
                     (f"{a.workers} processes (again)", pooled(procs))):
        wall, lag = asyncio.run(measure(fn, a.jobs))
        rows.append((name, wall, statistics.median(lag), pct(lag, 0.95), max(lag)))
        print(rows[-1], flush=True)
    threads.shutdown()
    procs.shutdown()
    lines = [
        "# Threads or processes for the dashboard's integrations",
        "",
        f"Measured {datetime.datetime.now().isoformat(timespec='minutes')} on {platform.machine()}, "
        f"{os.cpu_count()} cores (load average {os.getloadavg()[0]:.2f} at the end; the machine is shared "
        f"with other jobs: compare rows, not absolute times), by `python3 tests/benchmarks/bench_pool.py "
        f"--jobs {a.jobs} --workers {a.workers}`: {a.jobs} integrations (Fig. 1 trace, cohesive point, "
        "8 gravity impacts, in turn) while a task on the event loop sleeps 5 ms again and again; its "
        "lateness is the wait any other session's message would see.",
        "",
        "| where | wall time [s] | loop lateness p50 / p95 / max [ms] |",
        "|---|---|---|",
    ]
    lines += [f"| {n} | {w:.2f} | {p50:.1f} / {p95:.1f} / {mx:.0f} |" for n, w, p50, p95, mx in rows]
    text = "\n".join(lines) + "\n"
    out = ROOT / "tests" / "benchmarks" / "results" / "pool.md"
    out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
