"""Where one frame of a slider drag goes in the browser: ``python3 tests/benchmarks/profile_drag.py``.

The served dashboard in headless Chromium at the latency benchmark's size (1500 x 1100; ``--size WxH``
for another), ``N`` drag frames of the E slider as ``bench_latency.py`` makes them (the handle's value
set, then the next painted frame). Two views of the same frames:

* performance marks: the synchronous slider callbacks (the CustomJS rescale, the trace and the
  animation's frames) and each Bokeh plot's repaint (``PlotView.repaint``: its measurement of axes and its paint), by plot;
* a Chrome trace (``devtools.timeline`` and the disabled-by-default timeline categories): the
  renderer's main thread per frame by kind (script, style, layout, paint, commit), the raster
  tasks and the compositor threads (the page's layers drawn in software: Chromium here runs
  without a GPU).

``--tree DIR`` serves another checkout's ``explorer/app.py`` (``panel serve``) instead of this tree.
Prints a table (milliseconds per frame, medians over the frames); writes nothing.
"""

from __future__ import annotations

import argparse
import collections
import json
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from bench_latency import dashboard_page  # noqa: E402

#: Time each plot's paint (by the plot's name, else its title) into window.__hkk_prof.
INSTRUMENT = """() => {
  const P = window.__hkk_prof = {paints: [], frames: [], layers: {}};
  const proto = Bokeh.require('models/plots/plot_canvas').PlotView.prototype;
  const name = (v) => { const m = v.model, t = m.title; return m.name || (t && t.text ? t.text.slice(0, 24) : m.id); };
  if (!proto.__hkk_prof) {
    const f = proto.repaint;
    proto.repaint = function () {
      const t0 = performance.now(); const r = f.call(this); const t1 = performance.now();
      window.__hkk_prof.paints.push([name(this), t0, t1 - t0]);
      return r;
    };
    for (const layer of ['_paint_primary', '_paint_overlays']) {
      const g = proto[layer];
      proto[layer] = function (ctx) {
        const L = window.__hkk_prof.layers, k = name(this) + ' ' + layer.slice(7);
        L[k] = (L[k] || 0) + 1; return g.call(this, ctx);
      };
    }
    proto.__hkk_prof = true;
  }
  return true; }"""

FRAME = """async ([id, x]) => { const m = Bokeh.documents[0].get_model_by_id(id);
  await new Promise(r => requestAnimationFrame(r));
  performance.mark('hkk-frame-start');
  const t0 = performance.now(); m.setv({value: x}); const t1 = performance.now();
  await new Promise(r => requestAnimationFrame(r));
  const t2 = performance.now();
  performance.mark('hkk-frame-end');
  window.__hkk_prof.frames.push([t0, t1 - t0, t2 - t0]);
  await new Promise(r => setTimeout(r, 40));  // the frame's paint, commit and raster run before the next
}"""

KINDS = {
    "script": ("FunctionCall", "EvaluateScript", "FireAnimationFrame", "TimerFire", "EventDispatch",
               "RunMicrotasks", "v8.callFunction", "V8.Execute"),
    "style": ("UpdateLayoutTree", "RecalculateStyles", "ParseAuthorStyleSheet"),
    "layout": ("Layout", "UpdateLayerTree", "PrePaint"),
    "paint": ("Paint", "PaintImage", "Layerize", "UpdateLayer"),
    "commit": ("Commit", "CompositeLayers", "ProxyMain::BeginMainFrame::commit", "ScheduleStyleRecalculation"),
}


def _kind(name: str) -> str | None:
    for k, names in KINDS.items():
        if name in names:
            return k
    return None


def _main_thread_summary(events: list[dict], frames: list[tuple[float, float]]) -> dict[str, list[float]]:
    """Per frame window (trace microseconds), the renderer main thread's top-level time by kind [ms]."""
    names = {}
    for e in events:
        if e.get("ph") == "M" and e.get("name") == "thread_name":
            names[(e["pid"], e["tid"])] = e["args"]["name"]
    main = {k for k, n in names.items() if n == "CrRendererMain"}
    compositor = {k for k, n in names.items() if n in ("Compositor", "VizCompositorThread")}
    out = collections.defaultdict(list)
    spans = [e for e in events if e.get("ph") == "X" and "dur" in e]
    for lo, hi in frames:
        per = collections.Counter()
        # nested events: count each kind once at its outermost level on the main thread
        stack: list[tuple[float, str]] = []
        for e in sorted((e for e in spans if (e["pid"], e["tid"]) in main and lo <= e["ts"] < hi),
                        key=lambda e: (e["ts"], -e["dur"])):
            while stack and stack[-1][0] <= e["ts"]:
                stack.pop()
            k = _kind(e["name"])
            if k is not None and not any(s[1] == k for s in stack):
                per[k] += e["dur"] / 1000
            if k is not None:
                stack.append((e["ts"] + e["dur"], k))
        inside = [e for e in spans if lo <= e["ts"] < hi]
        per["raster (worker threads)"] = sum(e["dur"] for e in inside if e["name"] == "RasterTask") / 1000
        # their tasks (drawing the page's layers in software, committing, scheduling tiles)
        per["compositor and display threads"] = sum(
            e["dur"] for e in inside if (e["pid"], e["tid"]) in compositor and e["name"] == "ThreadControllerImpl::RunTask"
        ) / 1000
        for k in (*KINDS, "raster (worker threads)", "compositor and display threads"):
            out[k].append(per[k])
    return out


def profile(p, tree: Path | None, size: tuple[int, int], n: int, dump: Path | None = None, exp=None) -> list[str]:
    with dashboard_page(p, tree, size, settle_ms=1500) as (page, sid, x0):
        if exp:
            page.evaluate(exp)
        page.evaluate(INSTRUMENT)
        for i in range(5):  # warm: the first frames build what later ones reuse
            page.evaluate(FRAME, [sid, x0 + 0.02 * ((i % 10) - 5)])
        page.evaluate(INSTRUMENT)
        cdp = page.context.new_cdp_session(page)
        events, done = [], []
        cdp.on("Tracing.dataCollected", lambda e: events.extend(e["value"]))
        cdp.on("Tracing.tracingComplete", lambda e: done.append(1))
        cats = ",".join(["devtools.timeline", "disabled-by-default-devtools.timeline", "blink.user_timing",
                         "disabled-by-default-devtools.timeline.frame", "toplevel", "cc", "viz", "v8.execute"])
        cdp.send("Tracing.start", {"categories": cats, "transferMode": "ReportEvents"})
        for i in range(n):
            page.evaluate(FRAME, [sid, x0 + 0.02 * ((i % 10) - 5)])
        cdp.send("Tracing.end")
        while not done:
            page.wait_for_timeout(50)
        prof = page.evaluate("() => window.__hkk_prof")
    if dump is not None:
        dump.write_text(json.dumps({"traceEvents": events, "prof": prof}))
    starts = sorted(e["ts"] for e in events if e.get("name") == "hkk-frame-start")
    ends = sorted(e["ts"] for e in events if e.get("name") == "hkk-frame-end")
    # each frame's window: from its start mark to the next frame's start (its paint, commit, raster)
    windows = [(s, starts[i + 1] if i + 1 < len(starts) else s + 80_000) for i, s in enumerate(starts)]
    main = _main_thread_summary(events, windows)
    paints = collections.defaultdict(list)
    for t0, _sync, _total in prof["frames"]:
        per = collections.Counter()
        for name, t, dur in prof["paints"]:
            if t0 <= t < t0 + 60:
                per[name] += dur
        for name in {q[0] for q in prof["paints"]}:
            paints[name].append(per[name])
    med = statistics.median
    lines = [f"{len(prof['frames'])} frames at {size[0]} x {size[1]} ({tree or 'this tree'}); medians [ms]", "",
             "| what | per frame [ms] |", "|---|---|",
             f"| slider value -> next rAF (bench_latency's 'next frame') | {med(f[2] for f in prof['frames']):.1f} |",
             f"| synchronous callbacks of the value change | {med(f[1] for f in prof['frames']):.1f} |"]
    for name, xs in sorted(paints.items(), key=lambda kv: -med(kv[1])):
        lines.append(f"| paint of plot {name} ({sum(1 for x in xs if x > 0)} of {len(xs)} frames) | {med(xs):.2f} |")
    for k, c in sorted(prof["layers"].items()):
        lines.append(f"| {k} layer painted, times per frame | {c / len(prof['frames']):.2f} |")
    lines.append(f"| mark to mark (trace) | {med(e - s for s, e in zip(starts, ends)) / 1000:.1f} |")
    for k, xs in main.items():
        lines.append(f"| main thread, frame to next frame: {k} | {med(xs):.2f} |")
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tree", type=Path, help="serve this checkout's explorer/app.py instead of this tree")
    ap.add_argument("--size", default="1500x1100", help="viewport WxH [px]")
    ap.add_argument("-n", type=int, default=30, help="drag frames profiled")
    ap.add_argument("--exp", help="JS run in the page before profiling (an experiment)")
    ap.add_argument("--dump", type=Path, help="write the Chrome trace here (JSON, for chrome://tracing or Perfetto)")
    a = ap.parse_args()
    size = tuple(int(x) for x in a.size.lower().split("x"))
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        print("\n".join(profile(p, a.tree.resolve() if a.tree else None, size, a.n, a.dump, a.exp)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
