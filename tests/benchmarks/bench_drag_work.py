"""What one frame of a continuous drag costs the browser, with one part of the page switched off and on:
``python3 tests/benchmarks/bench_drag_work.py EXPERIMENT [--blocks 6]``.

The served dashboard at 1500 x 1100 in headless Chromium, E dragged by one change per animation frame
(as a real drag makes them; ``bench_latency.py`` times single changes). On one page, blocks of 40 such
frames alternate between the page as served and the page with the experiment applied, each block
under a Chrome trace: the renderer's main-thread work per frame, its animation-frame callbacks (in
which BokehJS paints), its commit's layer update (the canvases' deferred raster), and the time
between frames. Experiments (``EXPERIMENTS``; each a JS function of ``on``, undone with ``false``):

* ``none``: nothing (the method's noise);
* ``eager-index``: every glyph's spatial index built at each data change and every renderer's bounds
  computed at each paint, as BokehJS does without ``explorer.steady_glyphs``;
* ``fig1-hidden``: Fig. 1 not drawn; ``spheres-hidden``: the animation's spheres not drawn;
* ``anim-800``: the animation at most 800 px wide; ``solid``: Fig. 1's dashed lines drawn solid;
* ``layers``: the legends' icon canvases hidden and the sliders' ``will-change`` layers removed.

Appends a row to ``tests/benchmarks/results/drag-work.md``.
"""

from __future__ import annotations

import argparse
import collections
import datetime
import os
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from bench_latency import VIEW, dashboard_page, pct  # noqa: E402

#: ``n`` drag frames around ``x``, one change per animation frame: the time from each change to the next.
LOOP = f"""async ([id, x, n]) => {{ const m = Bokeh.documents[0].get_model_by_id(id); const view = ({VIEW})(m);
  const out = []; await new Promise(r => requestAnimationFrame(r));
  for (let i = 0; i < n; i++) {{ const t0 = performance.now(); view._slide([x + 0.02 * ((i % 10) - 5)]);
    await new Promise(r => requestAnimationFrame(r)); out.push(performance.now() - t0); }}
  return out; }}"""

_FIG1 = ("const d = Bokeh.documents[0], r = d.get_model_by_name('trace_delta');"
         " const f = [...d.all_models].find(m => Array.isArray(m.renderers) && m.renderers.includes(r));")

EXPERIMENTS = {
    "none": "(on) => true",
    "eager-index": """(on) => { const GV = Bokeh.require('models/glyphs/glyph').GlyphView.prototype;
  const RM = Bokeh.require('models/plots/range_manager').RangeManager.prototype;
  if (!GV.__hkk_eager) { GV.__hkk_eager = true;
    const lazy = GV.index_data; GV.index_data = function () { lazy.call(this); if (window.__hkk_eager) { void this.index; } };
    const skip = RM._update_dataranges; RM._update_dataranges = function (frame) {
      if (window.__hkk_eager) { for (const r of this.parent.auto_ranged_renderers) { r.bounds(this.parent.model.window_axis); } }
      return skip.call(this, frame); }; }
  window.__hkk_eager = on; return true; }""",
    "fig1-hidden": f"(on) => {{ {_FIG1} f.visible = !on; return true; }}",
    "spheres-hidden": """(on) => { const d = Bokeh.documents[0];
  for (const n of ['anim_sphere_glyph', 'anim_target_sphere_glyph', 'anim_ghost_glyph']) { d.get_model_by_name(n).visible = !on; }
  return true; }""",
    "anim-800": """(on) => { Bokeh.documents[0].get_model_by_name('anim_figure').setv({max_width: on ? 800 : 1200}); return true; }""",
    "solid": """(on) => { for (const n of ['trace_F_el', 'trace_F_dis']) {
  Bokeh.documents[0].get_model_by_name(n).glyph.line_dash = on ? 'solid' : 'dashed'; } return true; }""",
    "layers": """(on) => { const walk = (root) => { for (const e of root.querySelectorAll('*')) {
  if (e.tagName === 'CANVAS' && e.classList.contains('bk-glyph')) { e.style.display = on ? 'none' : ''; }
  if (e.classList && ['noUi-connect', 'noUi-handle', 'noUi-origin'].some((c) => e.classList.contains(c))) {
    e.style.willChange = on ? 'auto' : ''; e.style.backfaceVisibility = on ? 'visible' : ''; }
  if (e.shadowRoot) { walk(e.shadowRoot); } } }; walk(document); return true; }""",
}

N = 40


def _block(page, cdp, sid, x0) -> dict[str, float]:
    """One traced block of N drag frames: per-frame medians and the frame times."""
    page.evaluate(LOOP, [sid, x0, 5])
    events, done = [], []

    def collect(e):
        events.extend(e["value"])

    def finish(_e):
        done.append(1)

    cdp.on("Tracing.dataCollected", collect)
    cdp.on("Tracing.tracingComplete", finish)
    cdp.send("Tracing.start", {"categories": "devtools.timeline,disabled-by-default-devtools.timeline,toplevel,cc",
                               "transferMode": "ReportEvents"})
    frames = page.evaluate(LOOP, [sid, x0, N])
    cdp.send("Tracing.end")
    while not done:
        page.wait_for_timeout(20)
    cdp.remove_listener("Tracing.dataCollected", collect)
    cdp.remove_listener("Tracing.tracingComplete", finish)
    names = {(e["pid"], e["tid"]): e["args"]["name"] for e in events
             if e.get("ph") == "M" and e.get("name") == "thread_name"}

    def per_frame(name):
        return sum(e["dur"] for e in events if e.get("ph") == "X" and "dur" in e and e["name"] == name
                   and names.get((e["pid"], e["tid"])) == "CrRendererMain") / 1000 / N

    return {"main": per_frame("ThreadControllerImpl::RunTask"), "raf": per_frame("FireAnimationFrame"),
            "layers": per_frame("LayerTreeHost::DoUpdateLayers"), "frames": frames}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiment", choices=sorted(EXPERIMENTS))
    ap.add_argument("--blocks", type=int, default=6, help="blocks per state, alternating (default 6)")
    a = ap.parse_args()
    if not 1 <= a.blocks <= 50:
        print(f"error: --blocks = {a.blocks} is out of range; valid range: 1..50", file=sys.stderr)
        return 2
    from playwright.sync_api import sync_playwright

    toggle = EXPERIMENTS[a.experiment]
    res = {False: collections.defaultdict(list), True: collections.defaultdict(list)}
    with sync_playwright() as p, dashboard_page(p) as (page, sid, x0):
        cdp = page.context.new_cdp_session(page)
        for b in range(a.blocks):
            for on in ((False, True) if b % 2 == 0 else (True, False)):
                page.evaluate(toggle, on)
                page.wait_for_timeout(400)
                for k, v in _block(page, cdp, sid, x0).items():
                    res[on][k] += v if k == "frames" else [v]
        page.evaluate(toggle, False)
    avg = os.getloadavg()
    out = ROOT / "tests" / "benchmarks" / "results" / "drag-work.md"
    if not out.exists():
        out.write_text("# One frame of a continuous drag, with one part of the page switched off and on\n\n"
                       "By `python3 tests/benchmarks/bench_drag_work.py EXPERIMENT --blocks B` (its docstring says "
                       "what each experiment switches): the served dashboard at 1500 x 1100, E dragged by one change "
                       "per animation frame, blocks of 40 frames alternating on one page; medians over the blocks "
                       "of the renderer's main-thread work per frame, of its animation-frame callbacks and of its "
                       "commit's layer update [ms], and the time between frames p50 / p95 [ms].\n\n"
                       "| measured | experiment | blocks | state | main thread | rAF callbacks | layer update "
                       "| frame p50 / p95 |\n|---|---|---|---|---|---|---|---|\n")
    rows = []
    for on in (False, True):
        r = res[on]
        rows.append(f"| {datetime.datetime.now().isoformat(timespec='minutes')} (load {avg[0]:.2f}) | {a.experiment} "
                    f"| {a.blocks} | {'on' if on else 'as served'} | {statistics.median(r['main']):.2f} "
                    f"| {statistics.median(r['raf']):.2f} | {statistics.median(r['layers']):.2f} "
                    f"| {pct(r['frames'], 0.5):.1f} / {pct(r['frames'], 0.95):.1f} |")
    with out.open("a") as f:
        f.write("\n".join(rows) + "\n")
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
