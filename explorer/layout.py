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
           "served_template", "WRAP"]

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
