"""What a drag frame allocates in the page: ``python3 tests/benchmarks/profile_heap.py [--frames N]``.

The served dashboard in headless Chromium at the latency benchmark's size (1500 x 1100), ``N`` drag
frames of the E slider as ``bench_latency.py`` makes them (the handle's value set, then the frame
painted), under Chromium's sampling heap profiler (one sample per KB allocated, objects freed by minor
and major collections included). Prints the bytes allocated per frame, in all and by allocating
function (its two callers beside it); writes nothing.
"""

from __future__ import annotations

import argparse
import collections
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from bench_latency import CLIENT_PAINTED, dashboard_page  # noqa: E402


def _frame_name(cf: dict) -> str:
    url = re.sub(r"\?.*$", "", cf["url"].rsplit("/", 1)[-1]) or "(page)"
    return f"{cf['functionName'] or '(anonymous)'} ({url}:{cf['lineNumber']})"


def main() -> int:
    from playwright.sync_api import sync_playwright

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--top", type=int, default=15)
    a = ap.parse_args()
    with sync_playwright() as p, dashboard_page(p, settle_ms=1500) as (page, sid, x0):
        xs = [x0 + 0.02 * ((i % 10) - 5) for i in range(a.frames)]
        for x in xs[:10]:  # warm: the first frames build what later ones reuse
            page.evaluate(CLIENT_PAINTED, [sid, x])
        cdp = page.context.new_cdp_session(page)
        cdp.send("HeapProfiler.enable")
        cdp.send("HeapProfiler.collectGarbage")
        cdp.send("HeapProfiler.startSampling", {"samplingInterval": 1024, "includeObjectsCollectedByMajorGC": True,
                                                "includeObjectsCollectedByMinorGC": True})
        for x in xs:
            page.evaluate(CLIENT_PAINTED, [sid, x])
        head = cdp.send("HeapProfiler.stopSampling")["profile"]["head"]
    by, total, todo = collections.Counter(), 0, [(head, ())]
    while todo:
        node, stack = todo.pop()
        stack = (*stack, _frame_name(node["callFrame"]))
        total += node.get("selfSize", 0)
        by[" < ".join(reversed(stack[-3:]))] += node.get("selfSize", 0)
        todo += [(c, stack) for c in node.get("children", [])]
    print(f"{a.frames} drag frames at 1500 x 1100: {total / a.frames / 1024:.0f} KB allocated per frame\n")
    print("| KB per frame | allocated in (< its callers) |\n|---|---|")
    for name, size in by.most_common(a.top):
        print(f"| {size / a.frames / 1024:.1f} | {name} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
