"""Latency of the served dashboard in Chromium: ``python3 tests/benchmarks/bench_latency.py``.

Each row over 50 changes of the E slider (p50 / p95, milliseconds). The slider is driven as noUiSlider
drives it when a handle is dragged: its view's ``_slide`` for a move, ``_change`` for the release
(whatever the page does with them, in this tree or another).

* client-side follow: slider ``value`` set -> CustomJS Table II rescale -> next animation frame
  (what a user sees while dragging; no server round trip), and -> the end of the frame after it,
  in which BokehJS paints the plots (the whole cost of a drag frame to the page); the same with Fig. 1
  and the animation collapsed (the curves alone follow); and a real mouse drag of the handle: from a
  pointer move's handler to the end of the frame that draws it (input is handled at the start of a
  frame, so this is the frame's whole work: the callbacks, every plot's paint, layout, commit);
* server recompute: as in a drag, the handle moves to its value first (the browser rescales and
  paints), then it is released, and the clock starts: the server recomputes eps(v),
  tau(v) (a master-table lookup), sends them, then the trace with the readout and the animation
  (a trace-table lookup: the server sends the collision, ``trace_base``, and the page draws the
  trace and the frames) -> the frame that paints each, both watched at once (a trace that arrives
  before the curves' frame is painted in it). Every change is a new E, so the store's cache does
  not answer.

``--load N``: N busy processes (one Python loop each, at the benchmark's priority) compete for the
machine's cores while it runs, a load of its own on top of whatever the machine already carries: the
same stress for both trees of an ``--against`` run.

Writes ``tests/benchmarks/results/latency.md``. Not part of the test run.
"""

from __future__ import annotations

import contextlib
import datetime
import os
import platform
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from explorer.serving import E_HANDLE_JS, launch_chromium, served, wait_for_curves  # noqa: E402

N = 50

FIND = """() => { for (const m of Bokeh.documents[0].all_models) { if (m.type === 'Slider'
  && String(m.title).startsWith('E [')) return m.id; } return null; }"""

#: The slider's view, looked up once per page: a lookup walks every view of the page, and its garbage
#: (~0.3 MB a call) would add collections to the frames measured, which a real drag does not make.
VIEW = """(m) => { const c = window.__hkk_views || (window.__hkk_views = new Map());
  if (!c.has(m.id)) c.set(m.id, Bokeh.index.query_one(w => w.model === m)); return c.get(m.id); }"""

CLIENT = f"""async ([id, x]) => {{ const m = Bokeh.documents[0].get_model_by_id(id);
  const view = ({VIEW})(m);  // driven as noUiSlider drives it in a drag
  await new Promise(r => requestAnimationFrame(r));
  const t0 = performance.now(); view._slide([x]); const t1 = performance.now();
  await new Promise(r => requestAnimationFrame(r));
  return [t1 - t0, performance.now() - t0]; }}"""

#: The same change, until the frame that shows it is painted: BokehJS paints the plots in animation
#: frame callbacks queued after the value change, so in the frame after the one ``CLIENT`` waits for;
#: a task queued from that frame's first callback runs once the frame (every plot's paint, the
#: page's layout, paint and commit) is done.
CLIENT_PAINTED = f"""async ([id, x]) => {{ const m = Bokeh.documents[0].get_model_by_id(id);
  const view = ({VIEW})(m);
  await new Promise(r => requestAnimationFrame(r));
  const t0 = performance.now(); view._slide([x]);
  await new Promise(r => requestAnimationFrame(r)); await new Promise(r => setTimeout(r, 0));
  return performance.now() - t0; }}"""

#: A real mouse drag (Playwright's mouse, as a user's): for each pointer move, the time from its
#: handler (the start of the frame that draws it: input is handled before the frame's animation
#: callbacks, in which BokehJS paints) to a task queued from an animation callback registered after
#: the paints, which runs once that frame is rendered (paints, layout, commit).
MOUSE_FRAMES = """() => { const P = window.__hkk_mouse = [];
  window.addEventListener('pointermove', () => { const t0 = performance.now();
    requestAnimationFrame(() => setTimeout(() => P.push(performance.now() - t0), 0)); });
  return true; }"""

#: Baseline: a cheap server round trip (a refused typed entry -> its message under the widget).
ROUNDTRIP = """async (i) => { const doc = Bokeh.documents[0];
  const box = [...doc.all_models].find(m => m.type === 'panel.models.widgets.TextInput'
                                       && m.css_classes.includes('entry-v'));
  const err = [...doc.all_models].find(m => m.type === 'panel.models.markup.HTML' && m.css_classes.includes('error-v'));
  const old = err.text; const t0 = performance.now(); box.setv({value: 'x' + i});
  while (err.text === old) { await new Promise(r => setTimeout(r, 1)); if (performance.now() - t0 > 20000) return -1; }
  await new Promise(r => requestAnimationFrame(r));
  return performance.now() - t0; }"""


#: A release, timed to the frame that paints the exact curves and to the frame that paints the trace,
#: readout and animation (each: its data arrived, then the next animation frame; the two are watched
#: at once, so a trace that lands before the curves' frame is painted in that frame).
SERVER = f"""async ([id, x, E]) => {{ const doc = Bokeh.documents[0]; const m = doc.get_model_by_id(id);
  const base = doc.get_model_by_name('curve_base'); const tb = doc.get_model_by_name('trace_base');
  const oldTrace = tb.data;  // the trace's message sets it last (and, in a tree that sends no
  // arrays for a lookup, the page draws the trace and the frames from it in the same task)
  // as in a drag: the handle reaches x (the browser rescales), then the release is sent
  const view = ({VIEW})(m);
  view._slide([x]); await new Promise(r => requestAnimationFrame(r)); await new Promise(r => setTimeout(r, 20));
  const t0 = performance.now(); view._change([x]);
  const painted = async (arrived) => {{
    while (!arrived()) {{
      await new Promise(r => setTimeout(r, 1));
      if (performance.now() - t0 > 20000) return -1; }}
    await new Promise(r => requestAnimationFrame(r));
    return performance.now() - t0; }};
  return await Promise.all([painted(() => Math.abs(base.data.E[0] / E - 1) < 1e-12),
                            painted(() => tb.data !== oldTrace)]); }}"""


#: The same, waiting only for the exact eps(v), tau(v) curves (the Fig. 1 card collapsed: no trace).
SERVER_CURVES = f"""async ([id, x, E]) => {{ const doc = Bokeh.documents[0]; const m = doc.get_model_by_id(id);
  const base = doc.get_model_by_name('curve_base');
  const view = ({VIEW})(m);
  view._slide([x]); await new Promise(r => requestAnimationFrame(r)); await new Promise(r => setTimeout(r, 20));
  const t0 = performance.now(); view._change([x]);
  while (!(Math.abs(base.data.E[0] / E - 1) < 1e-12)) {{
    await new Promise(r => setTimeout(r, 1));
    if (performance.now() - t0 > 20000) return -1; }}
  await new Promise(r => requestAnimationFrame(r));
  return performance.now() - t0; }}"""

#: Collapse (or open) the Fig. 1 card, whose trace is computed only while it is open.
FIG1_CARD = """(collapsed) => { const doc = Bokeh.documents[0];
  // the Fig. 1 card: the Card that holds the trace figure
  const card = [...doc.all_models].find(m => String(m.type).endsWith('Card') && !m.collapsed
    && m.children.some(c => c.renderers && c.renderers.some(r => r.name === 'trace_delta')));
  if (!card) return false; card.setv({collapsed}); return true; }"""

#: Collapse the open card that holds the plot named ``name`` (at any depth); false if there is none.
COLLAPSE_CARD = """(name) => { const doc = Bokeh.documents[0];
  const holds = (m) => m !== null && typeof m === 'object' && (m.name === name
    || (Array.isArray(m) ? m.some(holds) : Array.isArray(m.children) && m.children.some(holds)));
  const card = [...doc.all_models].find(m => String(m.type).endsWith('Card') && !m.collapsed && holds(m));
  if (!card) return false; card.setv({collapsed: true}); return true; }"""


def pct(xs, q):
    xs = sorted(xs)
    k = (len(xs) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (k - lo)


def _serve_tree(tree: Path):
    """``served(command=...)``: ``panel serve TREE/explorer/app.py`` (that tree's code first on sys.path)."""
    return lambda port: [sys.executable, "-m", "panel", "serve", str(tree / "explorer" / "app.py"), "--port",
                         str(port), "--liveness", "--allow-websocket-origin", f"127.0.0.1:{port}"]


@contextlib.contextmanager
def dashboard_page(p, tree: Path | None = None, size: tuple[int, int] = (1500, 1100), settle_ms: int = 1000):
    """A fresh server and a Chromium page on the dashboard, settled: yields ``(page, sid, x0)``, the E
    slider's model id and value. ``tree``: serve that checkout's ``explorer/app.py`` with ``panel
    serve`` instead of ``explorer serve``."""
    with served(command=_serve_tree(tree) if tree else None, timeout=180) as url:
        browser = launch_chromium(p)
        try:
            page = browser.new_page(viewport={"width": size[0], "height": size[1]})
            page.goto(url + "app" if tree else url)
            wait_for_curves(page)
            page.wait_for_timeout(settle_ms)
            sid = page.evaluate(FIND)
            yield page, sid, page.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid)
        finally:
            browser.close()


def measure(p, tree: Path | None = None) -> dict[str, list[float]]:
    """One run: a fresh server and page, N changes per path. Returns name -> latencies [ms].

    ``tree``: serve that checkout's ``explorer/app.py`` with ``panel serve`` instead of ``explorer serve``.
    """
    with dashboard_page(p, tree) as (page, sid, x0):

        def follow(x):
            """N drag frames around ``x``: (callback times, -> next frame, -> that frame painted)."""
            pairs = [page.evaluate(CLIENT, [sid, x + 0.02 * ((i % 10) - 5)]) for i in range(N)]
            painted = [page.evaluate(CLIENT_PAINTED, [sid, x + 0.02 * ((i % 10) - 5)]) for i in range(N)]
            return [a for a, _ in pairs], [b for _, b in pairs], painted

        callback, client, painted = follow(x0)
        page.evaluate(CLIENT, [sid, x0])
        h = page.evaluate(E_HANDLE_JS)
        page.evaluate(MOUSE_FRAMES)
        page.mouse.move(h["x"], h["y"])
        page.mouse.down()
        for i in range(N + 1):  # back and forth over a tenth of the bar
            k = i % 20
            page.mouse.move(h["x"] + 0.1 * h["w"] * (k if k < 10 else 20 - k) / 10, h["y"])
        page.wait_for_timeout(200)
        mouse = page.evaluate("() => window.__hkk_mouse")[1:]  # the first move only grabs the handle
        page.mouse.move(h["x"], h["y"])
        page.mouse.up()
        page.wait_for_timeout(1000)  # the release's recompute
        roundtrip = [page.evaluate(ROUNDTRIP, i) for i in range(N)]
        server_curves, server = [], []
        for i in range(N):
            x = x0 + 0.013 * (i + 1) * (1 if i % 2 else -1)
            E = float(f"{10 ** x:.3g}")
            c, t = page.evaluate(SERVER, [sid, x, E])
            server_curves.append(c)
            server.append(t)
        curves_only, client_curves, painted_curves = [], [], []
        if page.evaluate(FIG1_CARD, True):
            page.wait_for_timeout(1000)
            for i in range(N):
                x = x0 + 0.011 * (i + 1) * (1 if i % 2 else -1)
                E = float(f"{10 ** x:.3g}")
                curves_only.append(page.evaluate(SERVER_CURVES, [sid, x, E]))
            if page.evaluate(COLLAPSE_CARD, "anim_figure"):  # the drag follows with the curves alone
                page.wait_for_timeout(1000)
                _, client_curves, painted_curves = follow(
                    page.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid))
    return dict([
        ("client-side follow: CustomJS rescale alone (synchronous)", callback),
        ("client-side follow: slider value -> next frame", client),
        ("client-side follow: slider value -> that frame painted (every plot, layout, commit)", painted),
        ("client-side follow, a real mouse drag: pointer move handled -> the frame drawing it rendered", mouse),
        ("client-side follow, Fig. 1 and the animation collapsed (the curves alone): -> next frame", client_curves),
        ("client-side follow, Fig. 1 and the animation collapsed (the curves alone): -> frame painted",
         painted_curves),
        ("server recompute: value_throttled -> exact eps(v), tau(v) painted (Fig. 1 card open)", server_curves),
        ("server recompute: value_throttled -> then trace + readout painted (Fig. 1 card open)", server),
        ("server recompute, Fig. 1 card collapsed: exact eps(v), tau(v) + readout, next frame", curves_only),
        ("baseline: small server round trip (refused typed entry -> its message), next frame", roundtrip)])


#: --floor: release -> the new data applied in the page (no paint), in the minimal floor_app.
FLOOR = """async ([id, x, E]) => { const doc = Bokeh.documents[0]; const m = doc.get_model_by_id(id);
  const base = doc.get_model_by_name('curve_base'); let t1 = null;
  const h = () => { if (t1 === null) t1 = performance.now(); };
  base.connect(base.properties.data.change, h);
  const t0 = performance.now(); m.setv({value: x, value_throttled: x});
  while (t1 === null) { await new Promise(r => setTimeout(r, 1)); if (performance.now() - t0 > 20000) return -1; }
  base.disconnect(base.properties.data.change, h); return t1 - t0; }"""


def floor(p) -> int:
    """The transport's fixed delays in the smallest app (``floor_app.py``), without and with the fixes."""
    app = Path(__file__).with_name("floor_app.py")
    lines = ["# Latency floor: the smallest app, release -> new data in the page", "",
             f"Measured {datetime.datetime.now().isoformat(timespec='minutes')} by "
             "`python3 tests/benchmarks/bench_latency.py --floor`: one slider, one 400-point line "
             "(`floor_app.py`), 40 releases each, headless Chromium; no paint included.", "",
             "| app | transport | p50 [ms] | p95 [ms] |", "|---|---|---|---|"]
    for kind in ("bokeh", "panel"):
        for fix in ("0", "1"):
            os.environ.update(HKK_FLOOR_KIND=kind, HKK_FLOOR_FIX=fix)

            def command(port, kind=kind):
                return [sys.executable, "-m", kind, "serve", str(app), "--port", str(port),
                        "--allow-websocket-origin", f"127.0.0.1:{port}"]

            with served(command=command, ready_path="floor_app") as url:
                browser = launch_chromium(p)
                page = browser.new_page()
                page.goto(url + "floor_app")
                page.wait_for_function("() => window.Bokeh && Bokeh.documents[0]"
                                       " && Bokeh.documents[0].get_model_by_name('curve_base')")
                page.wait_for_timeout(1000)
                sid = page.evaluate(FIND)
                x0 = page.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid)
                xs = [page.evaluate(FLOOR, [sid, x0 + 0.013 * (i + 1) * (1 if i % 2 else -1),
                                            float(f"{10 ** (x0 + 0.013 * (i + 1) * (1 if i % 2 else -1)):.3g}")])
                      for i in range(40)]
                browser.close()
            what = "TCP_NODELAY, no debounce (`explorer.transport`)" if fix == "1" else "as installed"
            lines.append(f"| {kind} | {what} | {statistics.median(xs):.1f} | {pct(xs, 0.95):.1f} |")
    text = "\n".join(lines) + "\n"
    (ROOT / "tests" / "benchmarks" / "results" / "latency-floor.md").write_text(text)
    print(text)
    return 0


@contextlib.contextmanager
def busy(n: int):
    """``n`` processes that spin until the block ends (the benchmark's ``--load``)."""
    procs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(n)]
    try:
        yield
    finally:
        for q in procs:
            q.kill()
            q.wait()


def _load_words(load: int) -> str:
    """The end of a results header's command line: the ``--load`` flag, the closing backtick and what it means."""
    return f" --load {load}` ({load} busy processes competing)" if load else "`"


def against(p, checkout: Path, repeat: int, out: str = "latency-layout.md", load: int = 0) -> int:
    """This tree and another checkout (e.g. the previous layout), runs alternating, in one run.

    Writes ``results/<out>``: the same paths as the main table, side by side.
    """
    runs = {"this tree": [], str(checkout): []}
    with busy(load):
        for _ in range(repeat):  # both served the same way: panel serve TREE/explorer/app.py
            runs["this tree"].append(measure(p, ROOT))
            runs[str(checkout)].append(measure(p, checkout))
        names = list(runs["this tree"][0])
        avg = os.getloadavg()
    lines = ["# Dashboard latency, two layouts in one run", "",
             f"Measured {datetime.datetime.now().isoformat(timespec='minutes')}, {os.cpu_count()} cores shared "
             f"(load average {avg[0]:.2f} at the end), by `python3 tests/benchmarks/bench_latency.py --against "
             f"OTHER --repeat {repeat}{'' if out == 'latency-layout.md' else ' --out ' + out}"
             f"{_load_words(load)}: runs alternate "
             "between this tree and OTHER (a checkout of the previous revision), each a fresh server and page at "
             "1500 x 1100, 50 changes per path and run, pooled.", "",
             "| path | this tree p50 / p95 [ms] | p95 of each run | other p50 / p95 [ms] | p95 of each run |",
             "|---|---|---|---|---|"]
    for name in names:
        cells = []
        for key in runs:
            xs = [t for r in runs[key] for t in r[name]]
            each = ", ".join(f"{pct(r[name], 0.95):.1f}" for r in runs[key] if r[name])
            cells += [f"{statistics.median(xs):.1f} / {pct(xs, 0.95):.1f}", each] if xs else ["not measured", ""]
        lines.append(f"| {name} | {' | '.join(cells)} |")
    text = "\n".join(lines) + "\n"
    (ROOT / "tests" / "benchmarks" / "results" / out).write_text(text)
    print(text)
    return 0


def main() -> int:
    from playwright.sync_api import sync_playwright

    if "--floor" in sys.argv:
        with sync_playwright() as p:
            return floor(p)
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 1
    load = int(sys.argv[sys.argv.index("--load") + 1]) if "--load" in sys.argv else 0
    if "--against" in sys.argv:
        with sync_playwright() as p:
            out = sys.argv[sys.argv.index("--out") + 1] if "--out" in sys.argv else "latency-layout.md"
            return against(p, Path(sys.argv[sys.argv.index("--against") + 1]).resolve(), repeat, out, load)
    with sync_playwright() as p, busy(load):
        runs = [measure(p) for _ in range(repeat)]
    if any(t < 0 for r in runs for xs in r.values() for t in xs):
        print("server recompute timed out", file=sys.stderr)
        return 1
    rows = [(name, [t for r in runs for t in r[name]], [pct(r[name], 0.95) for r in runs if r[name]])
            for name in runs[0]]
    avg = os.getloadavg()
    lines = [
        "# Dashboard latency (Chromium, headless)",
        "",
        f"Measured {datetime.datetime.now().isoformat(timespec='minutes')} on {platform.machine()}, "
        f"{os.cpu_count()} cores shared with other jobs (load average {avg[0]:.2f} at the end), "
        f"Python {platform.python_version()}, by "
        f"`python3 tests/benchmarks/bench_latency.py{f' --repeat {repeat}' if repeat > 1 else ''}"
        f"{_load_words(load)}: "
        f"{repeat} run(s), each a fresh server and page, 50 changes of the E slider per path and run "
        "(pooled below); time from the "
        "change to the next animation frame after the new data arrived (headless Chromium's frame clock).",
        "The curves (a master-table lookup) are sent first; the trace with the readout and the animation "
        "follows in its own message (`Dashboard._schedule_trace`): for a trace-table lookup the collision, "
        "from which the page draws the trace and the frames; beyond the table, an integration in the "
        "worker pool. The release's two rows are watched at once, each to the frame that paints it. The "
        "baseline is a small round trip: a refused typed entry and the message under its widget.",
        "",
        "| path | p50 [ms] | p95 [ms] | max [ms] | p95 of each run [ms] |",
        "|---|---|---|---|---|",
    ]
    for name, xs, p95s in rows:
        if not xs:
            lines.append(f"| {name} | not measured (card not found) | | | |")
            continue
        each = ", ".join(f"{q:.0f}" for q in p95s)
        lines.append(f"| {name} | {statistics.median(xs):.1f} | {pct(xs, 0.95):.1f} | {max(xs):.1f} | {each} |")
    text = "\n".join(lines) + "\n"
    out = ROOT / "tests" / "benchmarks" / "results" / "latency.md"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
