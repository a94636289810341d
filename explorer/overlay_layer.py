"""What moves while a slider is dragged is drawn on its plot's overlay canvas: a frame repaints that alone.

BokehJS draws a plot on two stacked canvases: the primary one (background, grid, glyphs, axes and
their text, legends, annotations) and the overlay one above it (the tools' boxes). A changed
renderer invalidates its own layer only, and a paint repaints just the invalidated layers. A curve
drawn on the primary canvas repaints the whole plot with it on every frame of a drag, the axes'
tick labels measured and drawn again (most of a plot's paint); on the overlay canvas it repaints
the few renderers there.

BokehJS clips the glyph renderers of the overlay layer to nothing (annotations clip to the frame),
so a curve extending past the axes (the eps(v) curves do, for panning) would be drawn over them.
:data:`LIFT_JS` makes a glyph renderer on that layer clip to the frame, as the primary layer clips
every glyph, and only then moves the renderers tagged :data:`TAG` there (in the browser only: the
server's models keep their level), those of the page and any added or tagged later. Until it has
run they are drawn on the primary canvas: the same picture, repainted with the plot. The picture
does not change: within each layer the renderers keep their order, and whatever a moved renderer
was drawn beneath (the legend over a curve) moves with it.

Before each paint BokehJS also measures the plot's axes, title and side legends again (their tick
labels' text) in case one changed size. A paint of overlay renderers alone changes none of them (a
changed axis, range or title asks for the whole plot, and so does a resize): that measurement is
skipped then.
"""

from __future__ import annotations

from bokeh.models import CustomJS

__all__ = ["TAG", "LIFT_JS", "lift"]

#: The tag of a renderer drawn on its plot's overlay canvas.
TAG = "hkk-overlay"

#: JS (CustomJS body), once per page: glyph renderers on the overlay layer clip to the plot's frame,
#: a paint of overlay renderers alone re-measures no axis (``window.__hkk_measures`` counts the
#: measurements made, for the tests), and every renderer tagged :data:`TAG` goes to the overlay layer
#: (not synced to the server): those of the page now, those added or tagged later as their views are
#: built or their tags change.
LIFT_JS = f"""
const TAG = {TAG!r};
const up = (m) => {{
  if (m.tags.includes(TAG) && m.level !== 'overlay') {{ m.setv({{level: 'overlay'}}, {{sync: false}}); }}
}};
const watch = (m) => {{  // now, and when the server tags it later
  up(m);
  if (!m.__hkk_watched) {{ m.__hkk_watched = true; m.properties.tags.change.connect(() => up(m)); }}
}};
const proto = Bokeh.require('models/renderers/glyph_renderer').GlyphRendererView.prototype;
if (!proto.__hkk_overlay_clip) {{
  Object.defineProperty(proto, 'needs_clip',
                        {{configurable: true, get() {{ return this.model.level === 'overlay'; }}}});
  proto.__hkk_overlay_clip = true;
}}
const plot = Bokeh.require('models/plots/plot_canvas').PlotView.prototype;
if (!plot.__hkk_overlay_only) {{
  const measure = plot._invalidate_layout_if_needed;
  window.__hkk_measures = 0;
  plot._invalidate_layout_if_needed = function () {{
    const P = this._invalidated_painters;
    if (!this._needs_layout && !this._invalidate_all && P.size > 0
        && Array.from(P).every((v) => v.model.level === 'overlay')) {{ return; }}
    window.__hkk_measures += 1;
    return measure.call(this);
  }};
  plot.__hkk_overlay_only = true;
}}
const view = Bokeh.require('models/renderers/renderer').RendererView.prototype;
if (!view.__hkk_overlay_lift) {{
  const init = view.initialize;
  view.initialize = function () {{ watch(this.model); return init.call(this); }};
  view.__hkk_overlay_lift = true;
  for (const doc of Bokeh.documents) {{
    for (const m of doc.all_models) {{ if (m.tags && m.level !== undefined) {{ watch(m); }} }}
  }}
}}
"""


def lift(fig, renderers) -> None:
    """Draw ``renderers`` of ``fig`` on its overlay canvas in a browser (:data:`TAG`); ``fig`` installs
    :data:`LIFT_JS` once it is laid out.

    ``renderers`` must be the ones that change while a slider is dragged or the animation plays,
    with every renderer drawn above them (a legend over a curve, a law's curve added later), in their
    drawing order: the renderers left on the primary canvas are drawn beneath them all.
    """
    for r in renderers:
        if TAG not in r.tags:
            r.tags = [*r.tags, TAG]
    installed = fig.js_property_callbacks.get("change:inner_width", [])
    if not any(getattr(cb, "code", None) == LIFT_JS for cb in installed):
        fig.js_on_change("inner_width", CustomJS(code=LIFT_JS))
