"""Bokeh's stylesheets are written only when their text changes: a drag frame recomputes no page style.

BokehJS positions every annotation of a plot (legend, title, label, toolbar) with a small inline
stylesheet that it rewrites on every paint, most often with the very same text. Each write marks the
style of the plot's shadow tree dirty, and the paint goes on to read computed styles (every line,
fill and text colour asks for a CSS variable): each of those reads then recomputes the style, about
thirty recomputations per frame of a slider drag across the four plots that follow it. Writing a
stylesheet only when its text differs leaves the DOM exactly as before and the style clean.

:data:`STEADY_STYLES_JS` does that once per page (BokehJS's ``InlineStyleSheet`` is shared by every
view); :func:`install` runs it when a figure is first laid out, in the served page and the static
export alike.
"""

from __future__ import annotations

from bokeh.models import CustomJS

__all__ = ["STEADY_STYLES_JS", "install"]

#: JS (CustomJS body): wrap ``InlineStyleSheet._update`` of BokehJS's ``core/dom`` so that a write of
#: the text the stylesheet already holds is skipped (once per page; ``window.__hkk_style_writes``
#: counts the writes made, for the tests).
STEADY_STYLES_JS = """
const proto = Bokeh.require('core/dom').InlineStyleSheet.prototype;
if (!proto.__hkk_steady) {
  const write = proto._update;
  window.__hkk_style_writes = 0;
  proto._update = function (css) {
    if (this.el.textContent !== css) { window.__hkk_style_writes += 1; write.call(this, css); }
  };
  proto.__hkk_steady = true;
}
"""


def install(fig) -> None:
    """Run :data:`STEADY_STYLES_JS` once ``fig`` is laid out (any figure of the page will do)."""
    fig.js_on_change("inner_width", CustomJS(code=STEADY_STYLES_JS))
