"""What a pupil's page costs the server: ``python3 tests/benchmarks/bench_page_build.py [--against OTHER]``.

One dashboard server (``panel serve TREE/explorer/app.py``, as ``explorer serve`` tuned), then ``--gets``
page requests one after another, each timed from the request to the last byte of the page: the server
builds a session's document for each (the models, their JSON), on one core. Three requests warm it
first. With ``--against OTHER`` (a checkout of another revision) the two trees alternate, ``--repeat``
servers each, in one run. Writes ``tests/benchmarks/results/page-build.md``.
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

from explorer.serving import served  # noqa: E402


def gets(tree: Path, n: int) -> list[float]:
    """``n`` timed page requests [s] to a fresh server of ``tree``."""
    with served(command=_serve_tree(tree), ready_path="app", timeout=180) as url:
        for _ in range(3):
            urllib.request.urlopen(url + "app", timeout=120).read()
        out = []
        for _ in range(n):
            t0 = time.perf_counter()
            urllib.request.urlopen(url + "app", timeout=120).read()
            out.append(time.perf_counter() - t0)
        return out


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
    for _ in range(a.repeat):
        for k, tree in trees.items():
            runs[k].append(gets(tree, a.gets))
            print(f"{k}: median {statistics.median(runs[k][-1]):.3f} s", file=sys.stderr)
    avg = os.getloadavg()
    lines = ["# What a page costs the server to build", "",
             f"Measured {datetime.datetime.now().isoformat(timespec='minutes')}, {os.cpu_count()} cores shared "
             f"(load average {avg[0]:.2f} at the end), by `python3 tests/benchmarks/bench_page_build.py"
             f"{' --against OTHER' if a.against else ''} --gets {a.gets} --repeat {a.repeat}`"
             f"{' (OTHER: a checkout of the previous revision; the trees alternate)' if a.against else ''}: "
             "each a fresh server, three warm-up requests, then requests one at a time, each timed from the "
             "request to the page's last byte.", "",
             "| tree | median of each server [s] | min [s] |", "|---|---|---|"]
    for k, rs in runs.items():
        lines.append(f"| {k} | {', '.join(f'{statistics.median(r):.3f}' for r in rs)} | "
                     f"{min(min(r) for r in rs):.3f} |")
    text = "\n".join(lines) + "\n"
    (ROOT / "tests" / "benchmarks" / "results" / "page-build.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
