"""What one frame of a slider drag costs the browser, counted (not timed) on the served dashboard.

While E is dragged the eps(v), tau(v) curves, the Fig. 1 trace and the animation follow in the
browser. A frame must repaint those plots and nothing more: no legend rebuilt (a legend rebuilds its
entries whenever a source of its renderers changes), no stylesheet rewritten with the text it holds
(each write makes the next computed-style read recompute the page's style), none of the animation's
sources that did not change re-emitted (each emit rebuilds that glyph and repaints), only the overlay
canvas of a plot whose axes stay (what moves is drawn there: ``explorer.overlay_layer``; Fig. 1's time
axis moves in steps, ``explorer.trace_axis``) and no axis measured again for it, no text of the page
changed but the dragged slider's.
"""

from __future__ import annotations

import pytest

from explorer.serving import open_all_following

pytestmark = pytest.mark.ui

FIND_E = """() => { for (const m of Bokeh.documents[0].all_models) { if (m.type === 'Slider'
  && String(m.title).startsWith('E [')) return m.id; } return null; }"""

#: Count legend rebuilds and emits of the animation's sources from now on (window.__hkk_count).
COUNT = """() => { const C = window.__hkk_count = {legend: 0};
  const proto = Bokeh.require('models/annotations/legend').LegendView.prototype;
  if (!proto.__hkk_counted) {
    const f = proto._render_items;
    proto._render_items = function () { window.__hkk_count.legend += 1; return f.call(this); };
    proto.__hkk_counted = true;
  }
  const plot = Bokeh.require('models/plots/plot_canvas').PlotView.prototype;
  if (!plot.__hkk_counted) {  // which canvas of which plot a paint draws
    for (const layer of ['_paint_primary', '_paint_overlays']) {
      const g = plot[layer];
      plot[layer] = function (ctx) {
        // a plot by its name, else by its first named renderer (eps_reference: the eps(v) plot)
        const r = this.model.renderers.find((r) => r.name);
        const C = window.__hkk_count, k = (this.model.name || (r ? r.name : this.model.id)) + layer.slice(6);
        C[k] = (C[k] || 0) + 1; return g.call(this, ctx);
      };
    }
    plot.__hkk_counted = true;
  }
  const side = Bokeh.require('core/layout/side_panel').SideLayout.prototype;
  if (!side.__hkk_counted) {  // an axis, title or side legend measured (its tick labels' text) before a paint
    const h = side.has_size_changed;
    side.has_size_changed = function () { window.__hkk_count.measures += 1; return h.call(this); };
    side.__hkk_counted = true;
  }
  C.measures = 0;
  // text changed anywhere in the page (its shadow roots included): by the nearest element with a
  // class, and the title of the slider it is part of
  const where = (n) => { let x = n.nodeType === 3 ? n.parentNode : n;
    while (x && !(x.classList && x.classList.length)) { x = x.parentNode || x.host; }
    let h = x, title = '';
    while (h && !(h.shadowRoot && h.shadowRoot.querySelector('.bk-slider-title'))) { h = h.parentNode || h.host; }
    if (h) { title = ' in ' + h.shadowRoot.querySelector('.bk-slider-title').textContent.split(':')[0]; }
    return (x ? x.classList[0] : '?') + title; };
  C.texts = [];
  const obs = new MutationObserver((l) => { for (const r of l) {
    if (r.type === 'characterData' || (r.type === 'childList' && [...r.addedNodes, ...r.removedNodes].some(
        (n) => n.nodeType === 3 || (n.textContent || '').length))) { C.texts.push(where(r.target)); } } });
  const walk = (root) => { obs.observe(root, {subtree: true, childList: true, characterData: true});
    for (const el of root.querySelectorAll('*')) { if (el.shadowRoot) walk(el.shadowRoot); } };
  walk(document);
  const doc = Bokeh.documents[0];
  C.trace_axis = 0;  // changes of Fig. 1's time axis (a moved axis repaints its plot whole)
  const trace_plot = [...doc.all_models].find((m) => m.renderers && m.renderers.includes(doc.get_model_by_name('trace_delta')));
  trace_plot.x_range.properties.end.change.connect(() => { window.__hkk_count.trace_axis += 1; });
  for (const name of ['anim_overlap', 'anim_residual', 'anim_ghost', 'anim_com', 'anim_support', 'anim_target_box',
                      'anim_clock', 'curves']) {
    C[name] = 0;
    doc.get_model_by_name(name).change.connect(() => { window.__hkk_count[name] += 1; });
  }
  return true; }"""

#: One drag frame: the handle's value set, then the next painted frame.
FRAME = """async ([id, x]) => { const m = Bokeh.documents[0].get_model_by_id(id);
  await new Promise(r => requestAnimationFrame(r)); m.setv({value: x});
  await new Promise(r => requestAnimationFrame(r)); await new Promise(r => requestAnimationFrame(r)); }"""

N = 8

#: Count every CSS-variable lookup BokehJS's visuals make from now on (window.__hkk_css_calls), on top of
#: the page's own wrapper (which counts the computed-style reads it lets through: window.__hkk_css_reads).
COUNT_CSS = """() => { const visual = Bokeh.require('core/visuals/visual').VisualProperties.prototype;
  if (!visual.__hkk_calls_counted) {
    const f = visual._get_css_value;
    visual._get_css_value = function (name) { window.__hkk_css_calls += 1; return f.call(this, name); };
    visual.__hkk_calls_counted = true;
  }
  window.__hkk_css_calls = 0; return window.__hkk_css_reads === undefined ? NaN : window.__hkk_css_reads; }"""


@pytest.fixture(scope="module")
def dragged(module_page, server_url):
    """The page at a size that shows the curves, Fig. 1 and the animation, after a drag of E by N frames
    (every test below looks at the same drag): its counts, the Chromium trace events of those frames and
    the CSS-variable lookups and reads (``calls``, ``reads``) the frames made."""
    page = module_page
    open_all_following(page, server_url)
    page.wait_for_timeout(500)
    sid = page.evaluate(FIND_E)
    x0 = page.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid)
    page.evaluate(FRAME, [sid, x0 + 0.01])  # the first frame builds what later ones reuse
    cdp = page.context.new_cdp_session(page)
    events, done = [], []
    cdp.on("Tracing.dataCollected", lambda e: events.extend(e["value"]))
    cdp.on("Tracing.tracingComplete", lambda e: done.append(1))
    page.evaluate(COUNT)
    reads0 = page.evaluate(COUNT_CSS)
    writes = "() => window.__hkk_style_writes === undefined ? NaN : window.__hkk_style_writes"
    writes0 = page.evaluate(writes)
    builds = "() => Object.assign({}, window.__hkk_index_builds)"
    builds0 = page.evaluate(builds)
    cdp.send("Tracing.start", {"categories": "devtools.timeline", "transferMode": "ReportEvents"})
    for i in range(N):
        page.evaluate(FRAME, [sid, x0 + 0.02 * (i + 1)])
    cdp.send("Tracing.end")
    while not done:
        page.wait_for_timeout(50)
    counts = page.evaluate("() => window.__hkk_count")
    counts["style_writes"] = page.evaluate(writes) - writes0  # NaN: the writes are not counted
    counts["index_builds"] = {k: v - builds0.get(k, 0) for k, v in page.evaluate(builds).items()}
    css = {"calls": page.evaluate("() => window.__hkk_css_calls"),
           # NaN: reads are not remembered
           "reads": page.evaluate("() => window.__hkk_css_reads") - reads0}
    cdp.detach()
    return counts, events, css


def test_a_drag_frame_rebuilds_no_legend_and_emits_only_what_moved(dragged):
    counts, _, _ = dragged
    assert counts["legend"] == 0, counts
    # at the clock's time (first touch) there is no overlap, no residual, no ghost: nothing to re-emit
    for name in ("anim_overlap", "anim_residual", "anim_ghost", "anim_com", "anim_support", "anim_target_box",
                 "anim_clock"):
        assert counts[name] == 0, (name, counts)
    assert counts["curves"] >= N, counts  # the curves do follow (the count sees emits)


def test_a_drag_frame_builds_no_spatial_index_of_a_line(dragged):
    counts, _, _ = dragged
    # the curves' and Fig. 1's lines get new data in every frame; no hit test or data range reads their
    # index meanwhile (the spheres' circles do: a marker is culled to the frame through it)
    assert counts["curves"] >= N and counts["index_builds"].get("Line", 0) == 0, counts["index_builds"]
    assert counts["index_builds"].get("Circle", 0) >= N, counts["index_builds"]


def test_a_drag_frame_recomputes_the_page_style_a_few_times_only(dragged):
    counts, events, _ = dragged
    recalcs = sum(1 for e in events if e.get("name") == "UpdateLayoutTree" and e.get("ph") == "X")
    # Rewriting every renderer's position stylesheet on each paint gave ~34 recalculations per frame;
    # rewriting the glyphs' own (empty) elements with the moving curves' extents ~12, each forced
    # by the next legend measuring itself. What is left: the frame's own style update, the sliders'.
    assert recalcs <= 4 * N, recalcs / N
    assert 0 <= counts["style_writes"] <= 2 * N, counts["style_writes"] / N


#: Opaque pixels of each lifted plot's overlay canvas outside its frame (its curves run past the axes).
OUTSIDE_FRAME = """() => { const out = {};
  for (const name of ['eps_curve', 'tau_curve']) {
    const r = Bokeh.documents[0].get_model_by_name(name);
    const pv = Bokeh.index.query_one((v) => v.model.renderers !== undefined && v.model.renderers.includes(r));
    const cv = pv.canvas_view, canvas = cv.overlays.canvas, k = canvas.width / cv.bbox.width, f = pv.frame.bbox;
    const px = cv.overlays.ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    let n = 0;
    for (let y = 0; y < canvas.height; y++) {
      for (let x = 0; x < canvas.width; x++) {
        const inside = x >= f.left * k - 1 && x <= f.right * k + 1 && y >= f.top * k - 1 && y <= f.bottom * k + 1;
        if (!inside && px[4 * (y * canvas.width + x) + 3] > 0) { n += 1; }
      }
    }
    out[name] = [r.level, n];
  }
  return out; }"""


def test_a_drag_frame_repaints_only_the_overlay_canvas_of_plots_whose_axes_stay(dragged, module_page):
    counts, _, _ = dragged
    # eps(v), tau(v) (their axes are fixed; tau's is kept while the curves stay inside it), the
    # animation, Fig. 1 (its time axis ends at a step past the end of contact: it stays while the end
    # moves within the step): what moves is on the overlay canvas, so the primary one (axes, grid,
    # title) is not repainted. Fig. 1 is repainted whole in the frames whose step changes.
    for fig in ("eps_reference", "tau_reference", "anim_figure", "trace_delta"):
        assert counts.get(f"{fig}_overlays", 0) >= N, (fig, counts)
    for fig in ("eps_reference", "tau_reference", "anim_figure"):
        assert counts.get(f"{fig}_primary", 0) == 0, (fig, counts)
    assert counts["trace_axis"] < N, counts  # the drag has frames in which the axis stays
    assert counts.get("trace_delta_primary", 0) <= counts["trace_axis"], counts
    # no axis is measured again but in those frames (Fig. 1's side panels: axes, title, toolbar,
    # legend: 6); ~30 per frame when every plot's were
    assert counts["measures"] <= 8 * counts["trace_axis"], (counts["measures"], counts["trace_axis"])
    # the curves extend past the velocity window (for panning): clipped to the frame as on the primary
    # canvas, they are not drawn over the axes
    for name, (level, outside) in module_page.evaluate(OUTSIDE_FRAME).items():
        assert level == "overlay" and outside == 0, (name, level, outside)


def test_a_drag_frame_changes_no_text_but_the_dragged_sliders(dragged):
    counts, _, _ = dragged
    # the slider's title shows its value; the animation's caption, the readout, every Div, the
    # animation's time slider stay as they are (a changed text re-lays out the page around it)
    where = {w.split(" in ")[-1] if " in " in w else w for w in counts["texts"]}
    assert where <= {"E [Pa]"}, sorted(set(counts["texts"]))
    assert counts["texts"].count("bk-slider-title in E [Pa]") >= N, counts["texts"]


#: An axis's line colour from CSS, read twice: the page's style sets the variable in between.
CSS_FRESH = """async () => { const axis = Bokeh.index.query_one(v => v.visuals && v.visuals.axis_line
                                                     && typeof v.visuals.axis_line._get_css_value === 'function');
  const line = axis.visuals.axis_line, read = () => line._get_css_value('line-color');
  const first = read();
  document.documentElement.style.setProperty('--bk-axis-line-color', 'rgb(255, 0, 0)');
  const same_task = read();
  await new Promise(r => setTimeout(r, 0));
  const later = read();
  document.documentElement.style.removeProperty('--bk-axis-line-color');
  await new Promise(r => setTimeout(r, 0));
  return [first, same_task, later, read()]; }"""


def test_a_drag_frame_reads_each_css_variable_once_per_paint(dragged, module_page):
    calls, reads = dragged[2]["calls"], dragged[2]["reads"]
    # each glyph's colour, alpha and width: ~115 lookups per frame on the overlay canvases that follow
    # (~460 while Fig. 1's axes and their tick labels were drawn again in every frame)
    assert calls >= 80 * N, calls / N
    assert 0 < reads <= 0.7 * calls, (reads / N, calls / N)
    # what is remembered ends with the synchronous run that read it: a CSS variable the page sets
    # takes effect from the next paint on
    first, same_task, later, back = module_page.evaluate(CSS_FRESH)
    assert first == "" and same_task == ""  # one paint sees one style
    assert later.strip() == "rgb(255, 0, 0)"
    assert back == ""
