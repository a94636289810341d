"""What a release costs with the Fig. 1 and animation cards open, collapsed or scrolled off screen.

``python3 tests/benchmarks/bench_hidden_views.py`` builds the dashboard (``explorer.app.create_app``)
in a Bokeh document, changes E 40 times per case (each a new value, so no cache answers) and reports
the server's time per release and the size of the document patch it would send (the Bokeh protocol's
PATCH-DOC message of the changed models, header and buffers included). Off screen is what the page's
``IntersectionObserver`` reports (:mod:`explorer.onscreen`), given here as that report. Writes
``tests/benchmarks/results/hidden-views.md``.
"""

from __future__ import annotations

import datetime
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

N = 40


def _patch_bytes(doc, events) -> int:
    from bokeh.protocol import Protocol

    if not events:
        return 0
    msg = Protocol().create("PATCH-DOC", events)
    return len(msg.header_json) + len(msg.metadata_json) + len(msg.content_json) + sum(
        memoryview(b.data).nbytes for b in msg.buffers)


#: How a view is shown in each case.
OPEN, COLLAPSED, OFF_SCREEN = "open", "collapsed", "off screen"
CASES = [(OPEN, OPEN), (OPEN, COLLAPSED), (COLLAPSED, OPEN), (COLLAPSED, COLLAPSED),
         (OPEN, OFF_SCREEN), (OFF_SCREEN, OPEN), (OFF_SCREEN, OFF_SCREEN)]


def case(trace: str, anim: str) -> tuple[list[float], list[int]]:
    from bokeh.document import Document

    from explorer.app import create_app

    root = create_app()
    dash = root.dashboard
    doc = Document()
    doc.add_root(root.get_root(doc))
    dash.trace_card.collapsed = trace == COLLAPSED
    dash.anim_card.collapsed = anim == COLLAPSED
    dash.viewport.report(trace=trace != OFF_SCREEN, animation=anim != OFF_SCREEN)
    events = []
    doc.on_change(lambda e: events.append(e))
    times, sizes = [], []
    E0 = dash.state.E
    for i in range(N):
        events.clear()
        t0 = time.perf_counter()
        dash.state.E = float(f"{E0 * (1.0 + 0.013 * (i + 1)):.3g}")
        times.append(1e3 * (time.perf_counter() - t0))
        sizes.append(_patch_bytes(doc, list(events)))
    return times, sizes


def main() -> int:
    rows = []
    for trace, anim in CASES:
        t, s = case(trace, anim)
        what = f"Fig. 1 {trace}, animation {anim}"
        rows.append(f"| {what} | {statistics.median(t):.1f} | {statistics.median(s) / 1e3:.1f} |")
        print(rows[-1], flush=True)
    text = ("# Collapsed and off-screen views compute and send nothing\n\n"
            f"Measured {datetime.datetime.now().isoformat(timespec='minutes')} by "
            "`python3 tests/benchmarks/bench_hidden_views.py`: the dashboard in a Bokeh document, 40 releases of "
            "the E slider per case (a new E each time); server time of one release (curves, readout, trace, "
            "animation: whatever is shown) and the size of the patch sent to the browser. Shared machine: "
            "compare the rows with each other.\n\n"
            "| cards | server time per release, median [ms] | patch sent, median [kB] |\n|---|---|---|\n"
            + "\n".join(rows) + "\n")
    out = ROOT / "tests" / "benchmarks" / "results" / "hidden-views.md"
    out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
