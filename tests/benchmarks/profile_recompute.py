"""Where a server recompute's time goes: ``python3 tests/benchmarks/profile_recompute.py [--py-spy]``.

For 30 releases of the E slider (each after the handle reached its value, as in a drag) it measures, in headless Chromium, the time until the exact curves
arrive and the page's long tasks (PerformanceObserver ``longtask``: layout and re-render work over
50 ms). With ``--py-spy`` (``pip install py-spy``; not a project dependency) it also samples the
server process at 200 Hz and reports the active time per release and the share of the callbacks,
the trace integration and the writing of Bokeh events. Writes
``tests/benchmarks/results/recompute_profile.md``.
"""

from __future__ import annotations

import collections
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from bench_latency import FIND, pct  # noqa: E402
from explorer.serving import launch_chromium, served, wait_for_curves  # noqa: E402

N = 30
OBSERVE = """() => { window.__lt = []; new PerformanceObserver(l => { for (const e of l.getEntries())
  window.__lt.push([e.startTime, e.duration]); }).observe({type: 'longtask', buffered: true}); }"""
RELEASE = """async ([id, x, E]) => { const doc = Bokeh.documents[0]; const m = doc.get_model_by_id(id);
  const base = doc.get_model_by_name('curve_base');
  m.setv({value: x}); await new Promise(r => requestAnimationFrame(r)); await new Promise(r => setTimeout(r, 20));
  window.__lt = []; const t0 = performance.now(); m.setv({value_throttled: x});
  while (!(Math.abs(base.data.E[0] / E - 1) < 1e-12)) { await new Promise(r => setTimeout(r, 1)); }
  const t1 = performance.now(); await new Promise(r => setTimeout(r, 400));
  return [t1 - t0, window.__lt.filter(e => e[0] >= t0 - 1).map(e => e[1])]; }"""


def _spy_summary(raw: Path, releases: int) -> list[str]:
    total = 0
    parts = collections.Counter()
    marks = {"callbacks (Dashboard updates)": "views.py", "trace integration": "solve_reduced",
             "serialising messages (Bokeh protocol)": "Protocol.create",
             "handling the browser's messages": "WSHandler.on_message"}
    for line in raw.read_text().splitlines():
        stack, cnt = line.rsplit(" ", 1)
        if stack.rsplit(";", 1)[-1].startswith(("select ", "EpollSelector.select", "poll ")):
            continue  # the event loop waiting: idle, not work
        total += int(cnt)
        for name, key in marks.items():
            if key in stack:
                parts[name] += int(cnt)
    ms = 1000.0 / 200.0 / releases
    rows = [f"| server active time per release (py-spy, 200 Hz) | {total * ms:.0f} ms |"]
    rows += [f"| of which {name} | {parts[name] * ms:.0f} ms |" for name in marks]
    return rows


def main() -> int:
    from playwright.sync_api import sync_playwright

    use_spy = "--py-spy" in sys.argv
    arrive, tasks = [], []
    with tempfile.TemporaryDirectory() as tmp, served(with_process=True) as (url, proc), sync_playwright() as p:
        raw = Path(tmp) / "spy.txt"
        browser = launch_chromium(p)
        page = browser.new_page(viewport={"width": 1500, "height": 1100})
        page.goto(url)
        wait_for_curves(page)
        page.wait_for_timeout(1500)
        page.evaluate(OBSERVE)
        sid = page.evaluate(FIND)
        x0 = page.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid)
        spy = None
        if use_spy:
            spy = subprocess.Popen(["py-spy", "record", "-p", str(proc.pid), "-o", str(raw), "-f", "raw",
                                    "-r", "200", "-d", str(int(N * 0.8) + 5)],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(1.0)
        for i in range(N):
            E = float(f"{10 ** (x0 + 0.013 * (i + 1) * (1 if i % 2 else -1)):.3g}")
            t, lt = page.evaluate(RELEASE, [sid, math.log10(E), E])
            arrive.append(t)
            tasks.append(lt)
        if spy is not None:
            spy.wait()
        browser.close()
        spy_rows = _spy_summary(raw, N) if use_spy and raw.exists() else []
    per = [sum(t) for t in tasks]
    lines = [
        "# Where a server recompute's time goes",
        "",
        f"Measured {time.strftime('%Y-%m-%d %H:%M')} by `python3 tests/benchmarks/profile_recompute.py"
        f"{' --py-spy' if use_spy else ''}`: {N} releases of the E slider, headless Chromium.",
        "",
        "| measure | value |",
        "|---|---|",
        f"| release -> exact curves arrived, p50 / p95 | {statistics.median(arrive):.0f} / {pct(arrive, 0.95):.0f} ms |",
        f"| page long tasks per release (median count, median total) | {statistics.median(len(t) for t in tasks):.0f},"
        f" {statistics.median(per):.0f} ms |",
        *spy_rows,
    ]
    text = "\n".join(lines) + "\n"
    (ROOT / "tests" / "benchmarks" / "results" / "recompute_profile.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
