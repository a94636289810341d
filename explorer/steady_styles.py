"""Bokeh's stylesheets are written only when their text changes: a drag frame recomputes no page style.

BokehJS positions every annotation of a plot (legend, title, label, toolbar) with a small inline
stylesheet that it rewrites on every paint, most often with the very same text. Each write marks the
style of the plot's shadow tree dirty, and the paint goes on to read computed styles (every line,
fill and text colour asks for a CSS variable): each of those reads then recomputes the style, about
thirty recomputations per frame of a slider drag across the four plots that follow it. Writing a
stylesheet only when its text differs leaves the DOM exactly as before and the style clean.

The same paint reads each glyph's CSS variables (``--bk-line-color``, ``--bk-text-color``, ...: a
page may style glyphs by CSS) once per use, not once per glyph: a tick label's colour alone is
asked for three times per label set. Counted by ``tests/explorer/browser/test_drag_paint.py`` at
1500 x 2400 px: ~1,650 lookups per drag frame while whole plots repainted, ~460 once the frame
repainted the overlay canvases only (:mod:`explorer.overlay_layer`) but Fig. 1 whole, ~115 since
Fig. 1's axis moves in steps (:mod:`explorer.trace_axis`). The reads of one synchronous paint are
remembered and forgotten at its end (a microtask) and at every stylesheet write: within one paint
nothing else can change a style, so every read gives what ``getComputedStyle`` would.

:data:`STEADY_STYLES_JS` does both once per page (BokehJS's ``InlineStyleSheet`` and
``VisualProperties`` are shared by every view); :func:`install` runs it when a figure is first laid
out, in the served page and the static export alike.

A glyph renderer's own element holds nothing (the glyph is drawn on the canvas), yet BokehJS
rewrites its position with the glyph's extent on every paint: a curve that moves rewrites it in
every frame, and the next layout read (a legend measures itself as it paints) recomputes the
page's style and layout. That element is left where it is.
"""

from __future__ import annotations

from bokeh.models import CustomJS

__all__ = ["STEADY_STYLES_JS", "install"]

#: JS (CustomJS body), once per page: wrap ``InlineStyleSheet._update`` of BokehJS's ``core/dom`` so
#: that a write of the text the stylesheet already holds is skipped, and ``VisualProperties.
#: _get_css_value`` of ``core/visuals/visual`` so that one paint reads each CSS variable of each view
#: once. ``window.__hkk_style_writes`` and ``window.__hkk_css_reads`` count the writes made and the
#: computed-style reads made, for the tests.
STEADY_STYLES_JS = """
const proto = Bokeh.require('core/dom').InlineStyleSheet.prototype;
const visual = Bokeh.require('core/visuals/visual').VisualProperties.prototype;
if (!proto.__hkk_steady) {
  const memo = new Map();  // view element -> (CSS variable -> value), for one synchronous paint
  let pending = false;
  const forget = () => { memo.clear(); pending = false; };
  const write = proto._update;
  window.__hkk_style_writes = 0;
  window.__hkk_css_reads = 0;
  proto._update = function (css) {
    if (this.el.textContent !== css) { window.__hkk_style_writes += 1; memo.clear(); write.call(this, css); }
  };
  const read = visual._get_css_value;
  visual._get_css_value = function (name) {
    const el = this.obj.el, key = this.css_prefix + name;
    let seen = memo.get(el);
    if (seen === undefined) { seen = new Map(); memo.set(el, seen); }
    let value = seen.get(key);
    if (value === undefined) {
      window.__hkk_css_reads += 1;
      value = read.call(this, name);
      seen.set(key, value);
      if (!pending) { pending = true; queueMicrotask(forget); }
    }
    return value;
  };
  proto.__hkk_steady = true;
}
const glyph = Bokeh.require('models/renderers/glyph_renderer').GlyphRendererView.prototype;
if (!glyph.__hkk_steady) {
  glyph.update_position = function () {};  // an empty element: where it sits changes nothing drawn
  glyph.__hkk_steady = true;
}
"""


def install(fig) -> None:
    """Run :data:`STEADY_STYLES_JS` once ``fig`` is laid out (any figure of the page will do)."""
    fig.js_on_change("inner_width", CustomJS(code=STEADY_STYLES_JS))
