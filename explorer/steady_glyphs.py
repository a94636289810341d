"""A drag frame gives new data to the glyphs it draws, and redraws no legend icon that stays the same.

BokehJS keeps five glyph views per glyph renderer: the drawn one and those for a selection, the
rest of a selection, muting and the decimated drawing of a large interaction (and one for hover,
when set). A change of the renderer's data sets data and visuals on all of them and maps all of
them to the screen at the next paint, although without a selection, mute, hover glyph or
decimation a paint draws the first alone. A slider drag changes the data of 15 renderers per
frame: 75 glyph views updated, 60 of them for nothing (a Chromium trace puts them at ~1 ms of the
frame in which the slider moves, and ~0.3 MB of its garbage).

:data:`STEADY_GLYPHS_JS` updates the drawn glyph view alone after a data change; the others are
brought up to date, with BokehJS's own ``set_data`` and ``set_visuals``, in the first paint that
draws with one of them (a selection, a muted renderer, a hover glyph, more points than the plot's
decimation threshold), before it draws. That is synchronous for the glyphs it applies to: those
whose data and visuals BokehJS sets without waiting (no lazy data or visuals, no decorations, no
WebGL, the other views based on the drawn one); any other renderer keeps BokehJS's full update.
Hit testing, bounds and legends read the drawn glyph view only, as in BokehJS.

A legend drawn over its plot (BokehJS's HTML legend) redraws each entry's icon, a small canvas of
its own, on every paint of the plot, looking each renderer's view up in the plot's view tree: 14
icons per drag frame here, ~0.3 ms and ~0.15 MB of garbage. An icon is drawn from its renderers'
glyphs (and, for a legend by field, their data) at the legend's glyph size, and BokehJS builds the
entries anew whenever an item, a renderer, its glyph or its data changes: an icon is redrawn after
that, or when its size or the screen's pixel ratio changes, and otherwise left as it is.

A glyph view also builds a spatial index of its points whenever its data is set (a packed R-tree,
sorted along a Hilbert curve), which only a hit test, a data range's bounds or a marker's culling to
the frame read; and the next paint asks every renderer for those bounds, which only a ``DataRange1d``
uses. The dashboard's curves are lines on fixed ranges, so in a drag frame no one needs the ten
indices of the 400-point lines it rebuilt. The index is built when it is first read after a change
instead, and a plot without a ``DataRange1d`` asks for no bounds. What a drag frame no longer
builds is counted by ``tests/explorer/browser/test_drag_paint.py``: no line's index, where the lazy
index alone, without the bounds skip, still built 80 in 8 frames. Its time is within the measurement's noise on this shared machine:
``tests/benchmarks/bench_drag_work.py eager-index`` gave the animation-frame callbacks, in which
BokehJS paints, 1.0 and 0.4 ms more per frame with the eager index and bounds (of 11-13 ms), where two
identical states differed by 0.8 ms (``results/drag-work.md``).

:func:`install` runs the script once per page, in the served page and the static export alike.
"""

from __future__ import annotations

from bokeh.models import CustomJS

__all__ = ["STEADY_GLYPHS_JS", "install"]

#: JS (CustomJS body), once per page: wrap ``GlyphRendererView``'s ``set_data``, ``map_data`` and
#: ``_paint`` (``models/renderers/glyph_renderer``), ``LegendView``'s ``_render_items`` and
#: ``_paint_glyphs`` (``models/annotations/legend``) and ``GlyphView``'s ``index_data`` and ``index``
#: (``models/glyphs/glyph``) as the module says.
STEADY_GLYPHS_JS = """
const GV = Bokeh.require('models/glyphs/glyph').GlyphView.prototype;
const GR = Bokeh.require('models/renderers/glyph_renderer').GlyphRendererView.prototype;
if (!GR.__hkk_steady_glyphs) {
  const set_data = GR.set_data, map_data = GR.map_data, paint = GR._paint;
  const Indices = Bokeh.require('core/types').Indices;
  const others = (r) => [r.decimated_glyph, r.selection_glyph, r.nonselection_glyph, r.hover_glyph, r.muted_glyph]
    .filter((g) => g != null);
  // glyph views whose data and visuals are set without waiting (so within a paint)
  const prompt = (g, base) => g.glglyph == null && g.decorations.size === 0 && g._set_lazy_data === GV._set_lazy_data
    && g.after_lazy_visuals === GV.after_lazy_visuals && (base === null || g.base === base);
  const steady = (r) => r.hover_glyph == null && prompt(r.glyph, null) && others(r).every((g) => prompt(g, r.glyph));
  // may this paint draw with a glyph view other than the drawn one? (decimation: by the count alone)
  const uses_others = (r) => {
    const lod = r.plot_model.lod_threshold;
    return r.model.muted || !r.model.data_source.selected.is_empty() || (lod != null && r.all_indices.count > lod);
  };
  GR.set_data = async function (indices) {
    if (this.__hkk_others_current === undefined || !steady(this) || uses_others(this)) {
      this.__hkk_others_current = true;
      return set_data.call(this, indices);
    }
    // as BokehJS's set_data, for the drawn glyph view only
    this.__hkk_others_current = false;
    const source = this.model.data_source;
    this.all_indices = this.model.view.indices;
    const { all_indices } = this;
    await this.glyph.set_data(source, all_indices, indices);
    this.glyph.set_visuals(source, all_indices);
    this.glyph.after_visuals();
    await this.glyph.after_lazy_visuals();
    this._update_masked_indices();
    const { lod_factor } = this.plot_model, n = all_indices.count;
    this.decimated = new Indices(n);
    for (let i = 0; i < n; i += lod_factor) { this.decimated.set(i); }
    this.plot_view.invalidate_dataranges = true;
  };
  GR.map_data = function () {
    if (this.__hkk_others_current === false) { this.glyph.map_data(); } else { map_data.call(this); }
  };
  GR._paint = function (ctx) {
    if (this.__hkk_others_current === false && uses_others(this)) {
      const source = this.model.data_source, { all_indices } = this;
      for (const g of others(this)) {
        g.set_data(source, all_indices, null);  // synchronous for these glyphs (steady)
        g.set_visuals(source, all_indices);
        g.after_visuals();
      }
      this.__hkk_others_current = true;
    }
    return paint.call(this, ctx);
  };
  GR.__hkk_steady_glyphs = true;
}
const index = Object.getOwnPropertyDescriptor(GV, 'index');
// (where BokehJS has moved what is wrapped, its own behaviour stays)
if (!GV.__hkk_lazy_index && index !== undefined && typeof index.get === 'function'
    && typeof GV.index_data === 'function') {
  // built when first read after a change (a hit test, a data range, a marker's culling), not at every change
  const build = GV.index_data;
  window.__hkk_index_builds = {};  // glyph type -> indices built, for the tests
  GV.index_data = function () { this._index = null; this.__hkk_index_stale = true; };
  Object.defineProperty(GV, 'index', {configurable: true, get() {
    if (this.__hkk_index_stale) {
      this.__hkk_index_stale = false;
      const B = window.__hkk_index_builds, k = this.model.type;
      B[k] = (B[k] || 0) + 1;
      build.call(this);
    }
    return index.get.call(this);
  }});
  GV.__hkk_lazy_index = true;
}
const RM = Bokeh.require('models/plots/range_manager').RangeManager.prototype;
if (!RM.__hkk_lazy_index && typeof RM._update_dataranges === 'function') {
  // a paint after a data change asks every renderer for its bounds (from its index) for the plot's data
  // ranges; only a DataRange1d uses them (the rest of the update is for DataRange1d alone)
  const DR = Bokeh.require('models/ranges/data_range1d').DataRange1d, update = RM._update_dataranges;
  RM._update_dataranges = function (frame) {
    for (const ranges of [frame.x_ranges, frame.y_ranges]) {
      for (const [, r] of ranges) { if (r instanceof DR) { return update.call(this, frame); } }
    }
  };
  RM.__hkk_lazy_index = true;
}
const LV = Bokeh.require('models/annotations/legend').LegendView.prototype;
if (!LV.__hkk_steady_glyphs) {
  const render_items = LV._render_items, paint_glyphs = LV._paint_glyphs;
  // BokehJS builds the entries anew whenever an item, a renderer, its glyph or its data changes
  LV._render_items = function () {
    this.__hkk_icons = null;
    return render_items.call(this);
  };
  LV._paint_glyphs = function () {
    const key = `${this.model.glyph_width}x${this.model.glyph_height}@${devicePixelRatio}`;
    if (this.__hkk_icons === key) { return; }
    paint_glyphs.call(this);
    this.__hkk_icons = key;
  };
  LV.__hkk_steady_glyphs = true;
}
"""


def install(fig) -> None:
    """Run :data:`STEADY_GLYPHS_JS` once ``fig`` is laid out (any figure of the page will do)."""
    fig.js_on_change("inner_width", CustomJS(code=STEADY_GLYPHS_JS))
