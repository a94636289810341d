"""What a slider drag costs the server: ``python3 tests/benchmarks/bench_drag_server.py [--against OTHER]``.

A real mouse drag of the E handle in headless Chromium (Playwright: press, 200 moves back and forth,
30 ms apart; release), on a fresh server and page per tree. Measured: the server process's CPU time
(user + system, from ``/proc``) from just before the press to 1 s after the release, per drag
frame; and the websocket messages the page sent meanwhile. The release's own recompute is included
(once per drag). With ``--against OTHER`` (a checkout of another revision) the trees alternate, 3
runs each. Writes ``tests/benchmarks/results/drag-server.md``. Linux only (``/proc``).
"""

from __future__ import annotations

import datetime
import os
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_latency import _serve_tree  # noqa: E402
from bench_load import server_cpu  # noqa: E402 - the sibling benchmark's server CPU (user + system, not the pool)
from explorer.serving import E_HANDLE_JS, launch_chromium, served, wait_for_curves  # noqa: E402

MOVES = 200


def one_drag(p, tree: Path) -> tuple[float, int]:
    """(server CPU ms per drag frame, messages the page sent during the drag) for ``tree``."""
    with served(command=_serve_tree(tree), timeout=180, with_process=True) as (url, proc):
        browser = launch_chromium(p)
        page = browser.new_page(viewport={"width": 1500, "height": 1100})
        sent = []
        page.on("websocket", lambda ws: ws.on("framesent", lambda f: sent.append(f)))
        page.goto(url + "app")
        wait_for_curves(page)
        page.wait_for_timeout(2000)
        h = page.evaluate(E_HANDLE_JS)
        sent.clear()
        c0 = server_cpu(proc)
        page.mouse.move(h["x"], h["y"])
        page.mouse.down()
        for i in range(MOVES):  # back and forth over a fifth of the bar
            k = i % 40
            page.mouse.move(h["x"] + 0.2 * h["w"] * (k if k < 20 else 40 - k) / 20, h["y"])
            page.wait_for_timeout(30)
        page.mouse.up()
        page.wait_for_timeout(1000)
        c1 = server_cpu(proc)
        messages = sum(1 for f in sent if isinstance(f, str) and f.startswith('{"events"'))
        browser.close()
    return (c1 - c0) * 1000.0 / MOVES, messages


def main() -> int:
    from playwright.sync_api import sync_playwright

    trees = {"this tree": ROOT}
    if "--against" in sys.argv:
        other = Path(sys.argv[sys.argv.index("--against") + 1]).resolve()
        trees["OTHER"] = other
    runs = {k: [] for k in trees}
    with sync_playwright() as p:
        for _ in range(3):
            for name, tree in trees.items():
                runs[name].append(one_drag(p, tree))
    load = os.getloadavg()[0]
    lines = ["# What a slider drag costs the server", "",
             f"Measured {datetime.datetime.now().isoformat(timespec='minutes')}, {os.cpu_count()} cores shared "
             f"(load average {load:.2f} at the end), by `python3 tests/benchmarks/bench_drag_server.py"
             f"{' --against OTHER' if len(trees) > 1 else ''}`: a mouse drag of the E handle, {MOVES} moves 30 ms "
             "apart, then the release; server CPU (user + system) from the press to 1 s after the release, "
             "per move; 3 runs per tree, alternating.", "",
             "| tree | server CPU per drag frame [ms], median (runs) | messages sent during the drag (runs) |",
             "|---|---|---|"]
    for name, rs in runs.items():
        cpu = [c for c, _ in rs]
        lines.append(f"| {name} | {statistics.median(cpu):.2f} ({', '.join(f'{c:.2f}' for c in cpu)}) | "
                     f"{', '.join(str(m) for _, m in rs)} |")
    text = "\n".join(lines) + "\n"
    out = ROOT / "tests" / "benchmarks" / "results" / "drag-server.md"
    out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
