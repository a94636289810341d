"""What a pupil's page costs the server: ``python3 tests/benchmarks/bench_page_build.py [--against OTHER]``.

One dashboard server (``panel serve TREE/explorer/app.py``, as ``explorer serve`` tuned), then ``--gets``
page requests one after another, each timed from the request to the last byte of the page: the server
builds a session's document for each (the models, their JSON), on one core. Three requests warm it
first. With ``--against OTHER`` (a checkout of another revision) the two trees alternate, ``--repeat``
servers each, in one run. Each request's wall time and the server process's CPU time over it (user +
system, from ``/proc``: what a class spends, and less disturbed than the wall time by other jobs on a
shared machine). Writes ``tests/benchmarks/results/page-build.md``.
"""

from __future__ import annotations

import argparse
import datetime
import os
import statistics
import sys
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from bench_latency import _serve_tree  # noqa: E402
from bench_load import server_cpu  # noqa: E402

from explorer.serving import served  # noqa: E402


def gets(tree: Path, n: int) -> tuple[list[float], list[float]]:
    """``n`` page requests to a fresh server of ``tree``: their wall times [s] and the server's CPU
    time over each [s]."""
    with served(command=_serve_tree(tree), ready_path="app", timeout=180, with_process=True) as (url, proc):
        for _ in range(3):
            urllib.request.urlopen(url + "app", timeout=120).read()
        wall, cpu = [], []
        for _ in range(n):
            c0, t0 = server_cpu(proc), time.perf_counter()
            urllib.request.urlopen(url + "app", timeout=120).read()
            wall.append(time.perf_counter() - t0)
            cpu.append(server_cpu(proc) - c0)
        return wall, cpu


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--against", type=Path, help="another checkout, measured alternately")
    ap.add_argument("--gets", type=int, default=12, help="timed requests per server (default 12)")
    ap.add_argument("--repeat", type=int, default=2, help="servers per tree (default 2)")
    a = ap.parse_args()
    if not (1 <= a.gets <= 1000 and 1 <= a.repeat <= 20):
        print(f"error: --gets = {a.gets} and --repeat = {a.repeat}; valid: 1..1000 and 1..20", file=sys.stderr)
        return 2
    trees = {"this tree": ROOT} | ({"other": a.against.resolve()} if a.against else {})
    runs = {k: [] for k in trees}
    cpus = {k: [] for k in trees}
    for _ in range(a.repeat):
        for k, tree in trees.items():
            wall, cpu = gets(tree, a.gets)
            runs[k].append(wall)
            cpus[k].append(cpu)
            print(f"{k}: median {statistics.median(wall):.3f} s, server CPU {statistics.median(cpu):.3f} s",
                  file=sys.stderr)
    avg = os.getloadavg()
    lines = ["# What a page costs the server to build", "",
             f"Measured {datetime.datetime.now().isoformat(timespec='minutes')}, {os.cpu_count()} cores shared "
             f"(load average {avg[0]:.2f} at the end), by `python3 tests/benchmarks/bench_page_build.py"
             f"{' --against OTHER' if a.against else ''} --gets {a.gets} --repeat {a.repeat}`"
             f"{' (OTHER: a checkout of the previous revision; the trees alternate)' if a.against else ''}: "
             "each a fresh server, three warm-up requests, then requests one at a time, each timed from the "
             "request to the page's last byte, and the server process's CPU time over it (user + system).", "",
             "| tree | median of each server [s] | min [s] | server CPU per page: median of each server [s] |",
             "|---|---|---|---|"]
    for k, rs in runs.items():
        lines.append(f"| {k} | {', '.join(f'{statistics.median(r):.3f}' for r in rs)} | "
                     f"{min(min(r) for r in rs):.3f} | {', '.join(f'{statistics.median(c):.3f}' for c in cpus[k])} |")
    text = "\n".join(lines) + "\n"
    (ROOT / "tests" / "benchmarks" / "results" / "page-build.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
