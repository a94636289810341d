"""A data change updates the glyph views a paint draws; what a paint draws stays BokehJS's picture.

``explorer.steady_glyphs`` gives new data to a renderer's drawn glyph view alone and brings the
others (selection, non-selection, muted, decimated) up to date in the first paint that draws with
one; a legend's icons are redrawn when their renderers, glyphs or data change. Counted on the
served dashboard during a drag; pixels read in a small page whose selection and mute glyphs are
coloured from the data, so that a glyph view left behind would draw the old colours.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from explorer.serving import open_all_following

pytestmark = pytest.mark.ui

FIND_E = """() => { for (const m of Bokeh.documents[0].all_models) { if (m.type === 'Slider'
  && String(m.title).startsWith('E [')) return m.id; } return null; }"""

#: N drag frames of slider ``id`` around ``x``, counting by glyph type the renderers given data and the
#: glyph views given data and the legend icons drawn (a renderer's ``draw_legend``).
DRAG_COUNTED = """async ([id, x, n]) => { const m = Bokeh.documents[0].get_model_by_id(id);
  const GV = Bokeh.require('models/glyphs/glyph').GlyphView.prototype;
  const GR = Bokeh.require('models/renderers/glyph_renderer').GlyphRendererView.prototype;
  const c = {renderers: {}, glyph_views: {}, icons: 0};
  const f = GV.set_data, g = GR.set_data, h = GR.draw_legend;
  const tally = (o, k) => { o[k] = (o[k] || 0) + 1; };
  GV.set_data = function (...a) { tally(c.glyph_views, this.parent.model.glyph.type); return f.apply(this, a); };
  GR.set_data = function (...a) { tally(c.renderers, this.model.glyph.type); return g.apply(this, a); };
  GR.draw_legend = function (...a) { c.icons += 1; return h.apply(this, a); };
  try {
    for (let i = 0; i < n; i++) {
      await new Promise(r => requestAnimationFrame(r)); m.setv({value: x + 0.02 * (i + 1)});
      await new Promise(r => requestAnimationFrame(r)); await new Promise(r => requestAnimationFrame(r));
    }
    await new Promise(r => setTimeout(r, 50));
  } finally { GV.set_data = f; GR.set_data = g; GR.draw_legend = h; }
  return c; }"""


def test_a_drag_frame_updates_one_glyph_view_per_changed_renderer_and_draws_no_legend_icon(app_page, server_url):
    open_all_following(app_page, server_url)
    sid = app_page.evaluate(FIND_E)
    x0 = app_page.evaluate("(id) => Bokeh.documents[0].get_model_by_id(id).value", sid)
    app_page.evaluate(DRAG_COUNTED, [sid, x0, 1])  # the first frame of each renderer takes BokehJS's full update
    c = app_page.evaluate(DRAG_COUNTED, [sid, x0 + 0.02, 4])
    # the curves, the five lines of Fig. 1, the animation's bodies and its energy bars follow
    assert c["renderers"]["Line"] == 4 * 10 and {"Circle", "Scatter", "Segment", "HBar"} <= set(c["renderers"]), c
    for kind, n in c["renderers"].items():
        # BokehJS alone sets five glyph views per renderer; a text's (lazy, for math) keeps that update
        assert c["glyph_views"][kind] == (5 * n if kind == "Text" else n), (kind, c)
    assert c["icons"] == 0, c  # 14 legend icons per frame otherwise
    assert not app_page.errors


#: A plot of 3 points with a legend, its selection and mute glyphs coloured by the data's ``sel`` and
#: ``mut``, written to ``sys.argv[1]``. Built in a fresh interpreter: with Panel imported (as other tests
#: of a worker do), Bokeh's inline resources would ask for Panel's extension files next to the page.
PAGE = """
import sys
from bokeh.embed import file_html
from bokeh.models import ColumnDataSource, Scatter
from bokeh.plotting import figure
from bokeh.resources import INLINE

from explorer import steady_glyphs

src = ColumnDataSource(data={"x": [0.0, 1.0, 2.0], "y": [0.0, 1.0, 2.0], "sel": ["red"] * 3, "mut": ["red"] * 3},
                       name="src")
f = figure(width=300, height=300, x_range=(-1, 5), y_range=(-1, 5), tools="", toolbar_location=None,
           min_border=0, name="plot")
r = f.scatter("x", "y", source=src, size=30, fill_color="green", line_color=None, legend_label="points",
              name="points")
r.selection_glyph = Scatter(size=30, fill_color="sel", line_color=None)
r.nonselection_glyph = Scatter(size=30, fill_color="green", fill_alpha=0.2, line_color=None)
r.muted_glyph = Scatter(size=30, fill_color="mut", line_color=None)
f.legend.location = "top_right"
steady_glyphs.install(f)
open(sys.argv[1], "w", encoding="utf-8").write(file_html(f, INLINE, "steady glyphs"))
"""


def _page(tmp_path):
    path = tmp_path / "steady.html"
    root = Path(__file__).resolve().parents[3]
    subprocess.run([sys.executable, "-c", PAGE, str(path)], check=True, cwd=root, timeout=120,
                   env={**os.environ, "PYTHONPATH": os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")])})
    return path


#: The colour [r, g, b] drawn at data point (x, y) of the plot, after the paints now due.
PIXEL = """async ([x, y]) => {
  await new Promise(r => requestAnimationFrame(r)); await new Promise(r => requestAnimationFrame(r));
  const doc = Bokeh.documents[0], plot = doc.get_model_by_name('plot');
  const pv = Bokeh.index.query_one((v) => v.model === plot);
  const rv = Bokeh.index.query_one((v) => v.model === doc.get_model_by_name('points'));
  const sx = rv.coordinates.x_scale.compute(x), sy = rv.coordinates.y_scale.compute(y);
  const canvas = pv.canvas_view.primary.canvas, k = canvas.width / pv.canvas_view.bbox.width;
  const d = canvas.getContext('2d').getImageData(Math.round(sx * k), Math.round(sy * k), 1, 1).data;
  return [d[0], d[1], d[2]]; }"""

#: New data (4 points, moved, selection and mute colours blue) set as a drag sets it: in the page, not synced.
NEW_DATA = """async () => { const src = Bokeh.documents[0].get_model_by_name('src');
  await new Promise(r => requestAnimationFrame(r));
  src.setv({data: {x: [0.5, 1.5, 2.5, 3.5], y: [0.5, 1.5, 2.5, 3.5], sel: Array(4).fill('blue'),
                   mut: Array(4).fill('blue')}}, {sync: false});
  return true; }"""

#: The colour of the legend's first icon at its centre.
ICON = """async () => {
  await new Promise(r => requestAnimationFrame(r)); await new Promise(r => requestAnimationFrame(r));
  const doc = Bokeh.documents[0];
  const legend = [...doc.all_models].find((m) => m.type === 'Legend');
  const lv = Bokeh.index.query_one((v) => v.model === legend);
  const c = lv.entries[0].glyph.canvas;
  const d = c.getContext('2d').getImageData(Math.floor(c.width / 2), Math.floor(c.height / 2), 1, 1).data;
  return [d[0], d[1], d[2]]; }"""


def _is(rgb, name):
    want = {"red": (255, 0, 0), "blue": (0, 0, 255), "green": (0, 128, 0), "orange": (255, 165, 0)}[name]
    return all(abs(a - b) <= 12 for a, b in zip(rgb, want))


@pytest.fixture
def steady_page(page, tmp_path):
    page.errors = []
    page.on("pageerror", lambda e: page.errors.append(str(e)))
    page.on("console", lambda m: page.errors.append(m.text) if m.type == "error" else None)
    page.on("requestfailed", lambda r: page.errors.append("failed: " + r.url))
    page.goto(_page(tmp_path).as_uri())
    page.wait_for_function("() => window.Bokeh && Bokeh.documents.length && Bokeh.index.query_one("
                           "(v) => v.model === Bokeh.documents[0].get_model_by_name('points'))"
                           " && Bokeh.require('models/renderers/glyph_renderer').GlyphRendererView"
                           ".prototype.__hkk_steady_glyphs")
    return page


def test_a_selection_after_a_data_change_draws_the_new_data_with_the_selection_glyph(steady_page):
    p = steady_page
    assert _is(p.evaluate(PIXEL, [1.0, 1.0]), "green")
    p.evaluate(NEW_DATA)
    assert _is(p.evaluate(PIXEL, [3.5, 3.5]), "green")  # the drawn glyph has the new point
    # updated by the drawn glyph view alone so far (the others wait for a paint that draws with them)
    stale = p.evaluate("() => Bokeh.index.query_one((v) => v.model === Bokeh.documents[0]"
                       ".get_model_by_name('points')).__hkk_others_current")
    assert stale is False
    p.evaluate("() => { Bokeh.documents[0].get_model_by_name('src').selected.indices = [3]; }")
    assert _is(p.evaluate(PIXEL, [3.5, 3.5]), "blue")  # the selection glyph: the new point, the new colour
    assert not p.errors


def test_muting_after_a_data_change_draws_the_new_data_with_the_muted_glyph(steady_page):
    p = steady_page
    p.evaluate(NEW_DATA)
    assert _is(p.evaluate(PIXEL, [2.5, 2.5]), "green")
    p.evaluate("() => { Bokeh.documents[0].get_model_by_name('points').muted = true; }")
    assert _is(p.evaluate(PIXEL, [2.5, 2.5]), "blue")
    assert not p.errors


def test_a_legend_icon_is_redrawn_when_its_glyph_changes_and_only_then(steady_page):
    p = steady_page
    assert _is(p.evaluate(ICON), "green")
    drawn = """() => { const GR = Bokeh.require('models/renderers/glyph_renderer').GlyphRendererView.prototype;
      if (!GR.__counted) { const h = GR.draw_legend; window.__icons = 0;
        GR.draw_legend = function (...a) { window.__icons += 1; return h.apply(this, a); }; GR.__counted = true; }
      return window.__icons; }"""
    p.evaluate(drawn)
    p.evaluate("() => { Bokeh.documents[0].get_model_by_name('plot').x_range.setv({start: -1.5}); }")
    p.evaluate(PIXEL, [0.0, 0.0])
    assert p.evaluate(drawn) == 0  # the plot repainted, its legend's icon did not change
    p.evaluate("() => { Bokeh.documents[0].get_model_by_name('points').glyph.fill_color = 'orange'; }")
    assert _is(p.evaluate(ICON), "orange")
    assert p.evaluate(drawn) == 1
    assert not p.errors
