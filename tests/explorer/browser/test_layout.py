"""Every screen a lecture or a student uses: the dashboard and the static export at five viewport sizes.

At each size (and in projector mode at 1024 x 768) the page must have no horizontal scrollbar, no
two visible pieces of text drawn over each other, nothing cut by the viewport's right edge, and in
projector mode at 1024 x 768 both curve plots on the first screen.

Text is collected where it is drawn: every visible DOM text node (one box per line fragment, through
the shadow roots Panel and Bokeh render into) and, inside each Bokeh canvas, the boxes of plot
titles, legends, labels, axis labels, text glyphs and arrows from the plot's own views; text in a
canvas must also lie inside that canvas. One page per size keeps the run short.
"""

from __future__ import annotations

import pytest

from explorer.serving import wait_for_curves

pytestmark = pytest.mark.ui

SIZES = {"1920x1080": (1920, 1080), "1366x768": (1366, 768), "1280x720": (1280, 720),
         "1024x768": (1024, 768), "390x844": (390, 844)}

#: JS: every visible text box on the page, as [left, top, right, bottom, label] in CSS pixels, and the
#: labels of text cut by an ancestor that hides its overflow (a label wider than its button).
BOXES_JS = r"""() => {
  const boxes = [];
  const visible = (el) => {
    for (let e = el; e; e = e.parentElement || (e.getRootNode && e.getRootNode().host)) {
      const cs = getComputedStyle(e);
      if (cs.display === 'none' || cs.visibility === 'hidden' || cs.visibility === 'collapse' || Number(cs.opacity) === 0) return false;
    }
    return true;
  };
  // the nearest ancestor that hides what overflows it horizontally (a button cutting its label)
  const clipper = (el) => {
    for (let e = el; e; e = e.parentElement || (e.getRootNode && e.getRootNode().host)) {
      const o = getComputedStyle(e).overflowX;
      if (o === 'hidden' || o === 'clip') return e.getBoundingClientRect();
    }
    return null;
  };
  const clipped = [], controls = [], cut_by_canvas = [];
  const walk = (root) => {
    const it = document.createTreeWalker(root, NodeFilter.SHOW_ELEMENT | NodeFilter.SHOW_TEXT);
    for (let n = it.currentNode; n; n = it.nextNode()) {
      if (n.nodeType === Node.TEXT_NODE) {
        const p = n.parentElement;
        if (!n.textContent.trim() || !p) continue;
        const tag = p.tagName.toLowerCase();
        if (tag === 'style' || tag === 'script' || tag === 'option' || tag === 'title') continue;
        if (!visible(p)) continue;
        const r = document.createRange(); r.selectNodeContents(n);
        const clip = clipper(p);
        for (const q of r.getClientRects()) {
          if (!(q.width > 0.5 && q.height > 0.5)) continue;
          const label = n.textContent.trim().slice(0, 40);
          boxes.push([q.left, q.top, q.right, q.bottom, label]);
          if (clip && (q.right > clip.right + 1 || q.left < clip.left - 1)) clipped.push(label);
        }
      } else if (n.nodeType === Node.ELEMENT_NODE) {
        const tag = n.tagName.toLowerCase();
        if ((tag === 'button' || tag === 'input' || tag === 'select' || tag === 'textarea') && visible(n)) {
          const q = n.getBoundingClientRect();
          if (q.width > 0.5 && q.height > 0.5) controls.push([q.left, q.top, q.right, q.bottom, tag + ': ' + (n.textContent || n.value || '').trim().slice(0, 30)]);
        }
        if (n.shadowRoot) walk(n.shadowRoot);
      }
    }
  };
  walk(document.body);
  // what is drawn inside Bokeh canvases (their views know their boxes)
  const doc = window.Bokeh && Bokeh.documents[0];
  if (doc) {
    for (const m of doc.all_models) {
      if (!m.renderers || !m.toolbar) continue;  // plots only
      const v = Bokeh.index.find_one(m);
      if (!v || !v.el.isConnected || !visible(v.el)) continue;
      const o = v.el.getBoundingClientRect();
      if (o.width === 0) continue;
      // in the canvas's pixels; text reaching past the canvas is cut by it
      const put = (x0, y0, x1, y1, label) => {
        boxes.push([o.left + x0, o.top + y0, o.left + x1, o.top + y1, label]);
        if (x0 < -0.5 || x1 > o.width + 0.5 || y0 < -0.5 || y1 > o.height + 0.5) cut_by_canvas.push(label);
      };
      for (const rv of v.renderer_views.values()) {
        const t = rv.model.type;
        if (!rv.model.visible) continue;
        if ((t === 'Title' || t === 'Label') && rv.model.text && rv._rect && rv._rect.width > 0) {
          const {sx, sy, width, height, anchor} = rv._rect;  // the text's own box, not its panel's
          const x0 = sx - anchor.x * width, y0 = sy - anchor.y * height;
          put(x0, y0, x0 + width, y0 + height, t + ': ' + String(rv.model.text).slice(0, 30));
        } else if (t === 'Legend' && rv.bbox && rv.bbox.width > 0 && rv.model.items.length) {
          const b = rv.bbox;
          put(b.x, b.y, b.x + b.width, b.y + b.height, 'Legend');
        } else if (t === 'GlyphRenderer' && rv.glyph && rv.glyph.labels && rv.glyph.swidth) {
          const g = rv.glyph;  // a text glyph: one box per drawn text
          for (let i = 0; i < g.labels.length; i++) {
            const text = rv.model.data_source.data.text ? rv.model.data_source.data.text[i] : '';
            if (g.labels[i] == null || !text || !isFinite(g.sx[i] + g.sy[i])) continue;
            const a = g.anchor_.get(i), x0 = g.sx[i] + g.x_offset.get(i) - a.x * g.swidth[i];
            const y0 = g.sy[i] + g.y_offset.get(i) - a.y * g.sheight[i];
            put(x0, y0, x0 + g.swidth[i], y0 + g.sheight[i], 'Text: ' + String(text).slice(0, 30));
          }
        } else if (t === 'Arrow' && rv._sx_start) {
          for (let i = 0; i < rv._sx_start.length; i++) {  // a drawn arrow, with its head
            const xs = [rv._sx_start[i], rv._sx_end[i]], ys = [rv._sy_start[i], rv._sy_end[i]];
            if (!isFinite(xs[0] + xs[1] + ys[0] + ys[1])) continue;
            put(Math.min(...xs) - 1, Math.min(...ys) - 6, Math.max(...xs) + 1, Math.max(...ys) + 6, 'Arrow ' + i);
          }
        } else if (t.endsWith('Axis') && rv.model.axis_label && rv._axis_label_view && rv.layout) {
          const gr = rv._axis_label_view.graphics();  // an axis label, centred on its axis
          gr.visuals = rv.visuals.axis_label_text.values();
          gr.base_font_size = rv.plot_view.base_font_size;
          gr.angle = rv.panel.get_label_angle_heuristic(rv.panel.side);
          const size = gr.size(), b = rv.layout.bbox;
          if (rv.panel.side === 'below' || rv.panel.side === 'above') {
            put(b.hcenter - size.width / 2, b.bottom - size.height, b.hcenter + size.width / 2, b.bottom,
                'Axis label: ' + String(rv.model.axis_label).slice(0, 30));
          }
        }
      }
    }
  }
  return {boxes, clipped, controls, cut_by_canvas};
}"""

#: JS: the eps(v) and tau(v) plots' boxes (the plots that hold the named curves).
CURVE_PLOTS_JS = r"""() => {
  const doc = Bokeh.documents[0], out = {};
  for (const name of ['eps_curve', 'tau_curve']) {
    const r = doc.get_model_by_name(name);
    const p = Array.from(doc.all_models).find((m) => m.renderers && m.toolbar && m.renderers.includes(r));
    const b = Bokeh.index.find_one(p).el.getBoundingClientRect();
    out[name] = [b.left, b.top, b.right, b.bottom];
  }
  return out;
}"""

EXPORT_READY = ("() => window.Bokeh && Bokeh.documents.length > 0 && "
                "Bokeh.documents[0].get_model_by_name('trace').data.t.length > 0")


def _inside(a, b, tol=1.0):
    return a[0] >= b[0] - tol and a[1] >= b[1] - tol and a[2] <= b[2] + tol and a[3] <= b[3] + tol


def _overlaps(boxes, tol=1.0):
    """Pairs of boxes whose interiors intersect by more than ``tol`` px in both directions.

    A legend's own item labels (DOM text inside the legend's box) are part of it, not an overlap.
    """
    bad = []
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            if (b[4].startswith("Legend") and _inside(a, b)) or (a[4].startswith("Legend") and _inside(b, a)):
                continue
            w = min(a[2], b[2]) - max(a[0], b[0])
            h = min(a[3], b[3]) - max(a[1], b[1])
            if w > tol and h > tol:
                bad.append((a[4], b[4], round(w), round(h)))
    return bad


def _check(page, where):
    page.wait_for_timeout(700)  # let the layout settle (fonts, the last re-layout)
    meta = page.evaluate("() => (document.querySelector('meta[name=viewport]') || {}).content || ''")
    assert "width=device-width" in meta, f"{where}: no viewport meta tag"
    sw, iw = page.evaluate("() => [document.scrollingElement.scrollWidth, window.innerWidth]")
    assert sw <= iw, f"{where}: horizontal scrollbar (scrollWidth {sw} > innerWidth {iw})"
    found = page.evaluate(BOXES_JS)
    boxes = found["boxes"]
    assert not found["clipped"], f"{where}: text cut by its own box: {found['clipped'][:8]}"
    assert not found["cut_by_canvas"], f"{where}: text cut by its plot's canvas: {found['cut_by_canvas'][:8]}"
    assert len(boxes) > 30, f"{where}: too few text boxes found ({len(boxes)})"
    cut = [(b[4], round(b[2])) for b in boxes if b[2] > iw + 0.5 or b[0] < -0.5]
    assert not cut, f"{where}: cut by the viewport's edge (width {iw}): {cut[:8]}"
    bad = _overlaps(boxes)
    assert not bad, f"{where}: overlapping text: {bad[:8]}"
    # a control (button, entry, menu) drawn over text that is not its own
    over = [(t[4], c[4]) for c in found["controls"] for t in boxes
            if not _inside(t, c) and _overlaps([t, c])]
    assert not over, f"{where}: a control covers text: {over[:8]}"
    # two controls drawn over each other (a button group wider than its box, over the next widget);
    # the buttons of one group share a border (1 px)
    cs = found["controls"]
    crowded = [(a[4], b[4]) for i, a in enumerate(cs) for b in cs[i + 1:]
               if min(a[2], b[2]) - max(a[0], b[0]) > 2 and min(a[3], b[3]) - max(a[1], b[1]) > 2]
    assert not crowded, f"{where}: controls drawn over each other: {crowded[:8]}"


@pytest.fixture
def sized(browser):
    pages = []

    def make(w, h):
        ctx = browser.new_context(viewport={"width": w, "height": h})
        pg = ctx.new_page()
        pg.foreign = []
        pg.route("**/*", lambda r: r.continue_() if r.request.url.startswith(("http://127.0.0.1", "file:", "data:", "blob:"))
                 else (pg.foreign.append(r.request.url), r.abort()))
        pg.set_default_timeout(40_000)
        pages.append(ctx)
        return pg

    yield make
    for ctx in pages:
        ctx.close()


#: Every run checks the dashboard on a phone, on a 1024 x 768 projector in projector mode and on one laptop,
#: and the static page on the phone; the other sizes are exhaustive cases (``--exhaustive``, their own CI step).
EVERY_RUN = {("390x844", False), ("1024x768", True), ("1366x768", False)}
CASES = [(k, False) for k in SIZES] + [("1024x768", True)]
DASHBOARD_CASES = [pytest.param(k, p, marks=() if (k, p) in EVERY_RUN else pytest.mark.exhaustive,
                                id=k + ("-projector" if p else "")) for k, p in CASES]
EXPORT_CASES = [pytest.param(k, marks=() if k == "390x844" else pytest.mark.exhaustive, id=k)
                for k in SIZES]


@pytest.mark.parametrize("size,projector", DASHBOARD_CASES)
def test_dashboard_fits_the_screen(sized, server_url, size, projector):
    w, h = SIZES[size]
    page = sized(w, h)
    page.goto(server_url + ("?projector=true" if projector else ""))
    wait_for_curves(page)
    _check(page, f"dashboard {size}{' projector' if projector else ''}")
    if size == "390x844":  # after separation the animation writes its end of contact under the clock
        page.evaluate("() => { const s = Bokeh.documents[0].get_model_by_name('anim_time'); s.value = s.end; }")
        page.wait_for_function("() => Bokeh.documents[0].get_model_by_name('anim_clock').data.text[1] !== ''")
        _check(page, f"dashboard {size} after separation")
    if projector and size == "1024x768":
        plots = page.evaluate(CURVE_PLOTS_JS)
        for name, (left, top, right, bottom) in plots.items():
            assert top >= 0 and bottom <= h and right <= w, f"{name} plot not on the first screen: {plots}"
    assert page.foreign == []


@pytest.mark.parametrize("size", EXPORT_CASES)
def test_export_fits_the_screen(sized, export_page_file, size):
    w, h = SIZES[size]
    page = sized(w, h)
    page.goto(export_page_file.as_uri())
    page.wait_for_function(EXPORT_READY)
    _check(page, f"export {size}")
    assert page.foreign == []


#: JS: for the eps and tau plots, the traced point's canvas position and its legend's box.
LEGEND_JS = r"""() => {
  const doc = Bokeh.documents[0], out = {};
  for (const [name, col] of [['eps_curve', 'eps'], ['tau_curve', 'tau']]) {
    const r = doc.get_model_by_name(name);
    const p = Array.from(doc.all_models).find((m) => m.renderers && m.toolbar && m.renderers.includes(r));
    const v = Bokeh.index.find_one(p);
    const mk = doc.get_model_by_name(name.replace('curve', 'marker')).data_source.data;
    const lg = p.center.find((m) => m.type === 'Legend');
    const b = v.renderer_views.get(lg).bbox;
    out[name] = {x: v.frame.x_scale.compute(mk.v[0]), y: v.frame.y_scale.compute(mk[col][0]),
                 box: [b.x, b.y, b.x + b.width, b.y + b.height], location: lg.location};
  }
  return out;
}"""


# every run: the point in the legends' corner (they have to move); the default page, where they stay, and
# projector mode with the moved legend (projector layout: test_dashboard_fits_the_screen) are exhaustive cases
@pytest.mark.parametrize("query", [pytest.param("", marks=pytest.mark.exhaustive), "?d=1e-6&v=1e-5",
                                   pytest.param("?d=1e-6&v=1e-5&projector=true", marks=pytest.mark.exhaustive)])
def test_legends_keep_off_the_traced_point(sized, server_url, query):
    """At v = 10 um/s a 1 um sphere's point sits in the lower left corner, where the legends start."""
    page = sized(1366, 768)
    page.goto(server_url + query)
    wait_for_curves(page)
    page.wait_for_timeout(800)
    for name, g in page.evaluate(LEGEND_JS).items():
        x0, y0, x1, y1 = g["box"]
        assert not (x0 - 7 < g["x"] < x1 + 7 and y0 - 7 < g["y"] < y1 + 7), f"{name}: legend covers the point {g}"
    if query:
        assert page.evaluate(LEGEND_JS)["eps_curve"]["location"] != "bottom_left"  # it had to move

