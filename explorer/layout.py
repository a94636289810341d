"""Responsive page layout shared by the served dashboard and the static export.

Every screen a lecture or a student uses: a 1920 x 1080 monitor, a 1366 x 768 laptop, a 1280 x 720
or 1024 x 768 projector and a 390 x 844 phone. The layout is plain CSS flexbox (Panel's ``FlexBox``,
Bokeh's ``Row``/``Column`` with ``flex-wrap``), not a Panel template: the templates load web fonts
or CDN stylesheets, and the page must not make a single request outside its own server (or, for
the static export, outside its file).

How it adapts
-------------
* Two flex items side by side, the controls (:data:`SIDEBAR_BASIS` px) and the plots
  (:data:`MAIN_BASIS` px). Narrower than their sum, the controls wrap above the plots and fill the
  width; their sections then flow in columns of :data:`SECTION_WIDTH` px.
* Plots stretch to their container's width (``sizing_mode="stretch_width"``) and wrap in pairs of
  :data:`PLOT_BASIS` px: side by side on a laptop, one above the other on a phone.
* A ``<meta name="viewport">`` tag, so that a phone lays the page out at its own width instead of
  shrinking a desktop page.
"""

from __future__ import annotations

__all__ = ["VIEWPORT_META", "SIDEBAR_BASIS", "MAIN_BASIS", "PLOT_BASIS", "SECTION_WIDTH", "flex_item",
           "served_template", "WRAP", "dodge_legend", "LEGEND_DODGE_JS"]

#: The viewport tag of every page.
VIEWPORT_META = '<meta name="viewport" content="width=device-width, initial-scale=1">'
#: Width [px] of the controls when they are a sidebar.
SIDEBAR_BASIS = 360
#: Smallest width [px] of the plot column beside the sidebar (narrower: the controls go on top).
MAIN_BASIS = 700
#: Smallest width [px] of one curve plot beside another (narrower: one per line).
PLOT_BASIS = 440
#: Width [px] of one section of the controls.
SECTION_WIDTH = 330
#: Styles of a wrapping flex row.
WRAP = {"display": "flex", "flex-wrap": "wrap", "align-items": "flex-start"}


def flex_item(basis: int, grow: float = 1, shrink: float = 1) -> dict:
    """CSS styles of one flex item: ``flex: grow shrink basis`` and no minimum content width.

    ``min-width: 0`` lets an item shrink below its content's natural width (a wide plot inside), so
    the item, not the page, decides the width.
    """
    return {"flex": f"{grow:g} {shrink:g} {basis}px", "min-width": "0"}


def served_template():
    """The served page's HTML template: Panel's own page with the viewport tag in its head."""
    from panel.io.resources import BASE_TEMPLATE

    return BASE_TEMPLATE.environment.from_string(
        "{% extends base %}{% block preamble %}{{ super() }}" + VIEWPORT_META + "{% endblock %}")


#: JS: put ``legend`` in the first frame corner (``corners``, in order of preference) where it does not
#: cover the traced point (``src``'s first row, columns ``x`` and ``y``). The legend's size, the frame
#: and the scales are read from the plot's view, so it holds at any width and font size.
LEGEND_DODGE_JS = """
// the plot's view, found once (a search walks every view of the page: ~1 ms on each move)
let view = fig.__hkk_view;
if (!view || view.model !== fig || !view.el.isConnected) { view = fig.__hkk_view = Bokeh.index.find_one(fig); }
if (!view || !src.data[x] || src.data[x].length === 0) { return; }
const lv = view.renderer_views.get(legend);
if (!lv || !lv.bbox || !(lv.bbox.width > 0)) { return; }
const fr = view.frame, fb = fr.bbox;
const px = fr.x_scale.compute(src.data[x][0]), py = fr.y_scale.compute(src.data[y][0]);
if (!isFinite(px) || !isFinite(py)) { return; }
const w = lv.bbox.width, h = lv.bbox.height, m = legend.margin, r = pad;
const at = {top_left: [fb.x + m, fb.y + m], top_right: [fb.x + fb.width - w - m, fb.y + m],
            bottom_left: [fb.x + m, fb.y + fb.height - h - m], bottom_right: [fb.x + fb.width - w - m, fb.y + fb.height - h - m]};
const covers = (c) => { const [x0, y0] = at[c]; return px > x0 - r && px < x0 + w + r && py > y0 - r && py < y0 + h + r; };
let best = corners.find((c) => !covers(c));
if (best === undefined) { best = corners[0]; }
if (legend.location !== best) { legend.location = best; }
"""


def dodge_legend(fig, legend, src, x: str, y: str, corners=("bottom_left", "top_right", "bottom_right", "top_left"),
                 pad: float = 9.0) -> None:
    """Keep ``legend`` off the traced point of ``fig`` (the first row of ``src``), in the browser.

    Runs when the point moves, the plot is resized, or the axes change; ``pad`` [px] is the point's
    radius plus a margin.
    """
    from bokeh.models import CustomJS

    cb = CustomJS(args=dict(fig=fig, legend=legend, src=src, x=x, y=y, corners=list(corners), pad=pad),
                  code=LEGEND_DODGE_JS)
    src.js_on_change("data", cb)
    for attr in ("inner_width", "inner_height"):
        fig.js_on_change(attr, cb)
    for rng in (fig.x_range, fig.y_range):
        rng.js_on_change("start", cb)
        rng.js_on_change("end", cb)
