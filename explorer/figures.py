"""The dashboard's figures, built once for the served page and the static export alike.

:func:`eps_figure` (restitution coefficient, eq. 1), :func:`tau_figure` (collision time) and
:func:`trace_figure` (Fig. 1: overlap, rate and forces of the traced collision) draw from
ColumnDataSources the caller owns and updates (the server in :mod:`explorer.views`, the browser in
:mod:`explorer.export`); the glyphs carry names (``eps_curve``, ``tau_reference``, ``trace_delta``
...) that the update code and the tests look up. :func:`plot_frame` is the frame of every
interactive plot (also the gravity and cohesion views'), :func:`dress` its text sizes and colours
in normal and projector mode, :func:`legend` the legend style. Colours and sizes come from
:mod:`explorer.theme`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bokeh.models import Arrow, CDSView, ColumnDataSource, HoverTool, Label, Legend, NormalHead, Range1d, Span
from bokeh.plotting import figure

from physics.closed_forms import TAU_ELASTIC

from . import local_drag, overlay_layer, steady_glyphs, steady_styles, trace_axis
from .layout import PLOT_BASIS, dodge_legend, flex_item
from .theme import COLORS, GRID, GRID_PROJECTOR, INK, PLOT_BG, PLOT_OUTLINE, TEXT_SIZES

__all__ = ["renderer", "legend_key", "keyed_legend",
           "V_WINDOW", "REF_WIDTH", "PLOT_HEIGHT", "TRACE_HEIGHT", "CurveFigure", "TraceFigure", "plot_frame",
           "dress", "legend", "eps_figure", "tau_figure", "trace_figure", "target_icon", "TRACE_LINES"]

#: Visible velocity window [m/s] of the eps(v), tau(v) plots (the curves extend beyond; pan or zoom).
V_WINDOW = (1e-6, 1e3)
#: Line width [px] of the reference (preset) curve, normal and projector mode: about three times the
#: current curve's, so that a current curve lying on it leaves a visible band on either side.
REF_WIDTH = (9, 14)
#: Heights [px] of the eps/tau plots and of the trace plot (their widths follow the page).
PLOT_HEIGHT, TRACE_HEIGHT = 360, 300
#: The trace plot's lines: column (and colour role), legend label, dash.
TRACE_LINES = (("delta", "\u03b4", "solid"), ("ddelta", "d\u03b4/dt", "solid"), ("F_total", "F total", "solid"),
               ("F_el", "F elastic", "dashed"), ("F_dis", "F dissipative", "dashed"))


@dataclass(frozen=True)
class CurveFigure:
    """An eps(v) or tau(v) plot and its legend (whose labels the caller may update)."""

    fig: object
    legend: object


@dataclass(frozen=True)
class TraceFigure:
    """The Fig. 1 trace plot, its legend, the end-of-contact line and its label."""

    fig: object
    legend: object
    end_span: object
    end_label: object


def plot_frame(**kw):
    """A Bokeh figure in the dashboard's frame: tools, fills, outline, grid, text (``kw`` as for ``figure``)."""
    kw = {"tools": "pan,wheel_zoom,box_zoom,reset,save", "toolbar_location": "above", **kw}
    f = figure(background_fill_color=PLOT_BG, border_fill_color="#ffffff", outline_line_color=PLOT_OUTLINE, **kw)
    f.toolbar.logo = None
    f.title.text_color = INK
    dress(f)
    steady_styles.install(f)  # its paints rewrite no unchanged stylesheet (the page's style stays clean)
    steady_glyphs.install(f)  # a data change updates the glyph views a paint draws; legend icons stay
    local_drag.install(f)  # the page's slider drags reach the server at their release only
    return f


def renderer(f, name: str):
    """The renderer of figure ``f`` named ``name``.

    A scan of ``f.renderers``: ``Model.select_one`` walks the whole model graph, which made building a
    session's page a third slower.
    """
    for r in f.renderers:
        if r.name == name:
            return r
    raise KeyError(f"figure {f.name or f.id} has no renderer named {name!r}")


def dress(f, big: bool = False) -> None:
    """Text sizes, axis and grid of ``f`` in normal or projector (``big``) mode."""
    k = 1 if big else 0
    f.title.text_font_size = TEXT_SIZES["title"][k]
    for ax in (f.xaxis, f.yaxis):
        ax.axis_label_text_font_size = TEXT_SIZES["axis_label"][k]
        ax.major_label_text_font_size = TEXT_SIZES["tick"][k]
        ax.axis_line_width = 2 if big else 1
    f.background_fill_color = "#ffffff" if big else PLOT_BG
    f.grid.grid_line_color = GRID_PROJECTOR if big else GRID
    for lg in f.legend:
        lg.label_text_font_size = TEXT_SIZES["legend"][k]


def legend(items, location: str = "bottom_left", **kw):
    """A legend in the dashboard's style (``items`` as for ``bokeh.models.Legend``)."""
    kw = {"background_fill_alpha": 0.85, "label_text_font_size": TEXT_SIZES["legend"][0], "spacing": 0,
          "padding": 6, **kw}
    return Legend(items=items, location=location, **kw)


def legend_key(f, r, source, view):
    """A stand-in for renderer ``r`` of figure ``f`` in a legend: ``r``'s glyph over one row of NaN.

    A Bokeh legend rebuilds its entries (their DOM and a canvas each) whenever a model it references
    changes, the data sources of its renderers included: an entry naming a drawn curve would be
    rebuilt on every frame of a drag. The stand-in shares ``r``'s glyph (the same key, projector
    mode included), draws nothing in the plot (NaN) and never changes. Named ``<r.name>_key``.
    ``source`` holds a row of NaN in every column the glyph reads, ``view`` is a ``CDSView`` of it:
    both shared by the stand-ins of one legend (:func:`keyed_legend`).
    """
    return f.add_glyph(source, r.glyph, name=f"{r.name}_key", view=view)


def keyed_legend(f, items, location: str = "bottom_left", **kw):
    """:func:`legend` of ``items`` (label, [renderer]) drawn from :func:`legend_key` stand-ins that
    share one source and one view (five models fewer for each entry after the first, for the server and
    the page to build)."""
    rs = [r for _, group in items for r in group]
    src, view = ColumnDataSource(data={k: [math.nan] for r in rs for k in r.data_source.data}), CDSView()
    return legend([(label, [legend_key(f, r, src, view) for r in group]) for label, group in items], location, **kw)


def _curve_frame(**kw):
    # the width follows the page (explorer.layout): two plots side by side or one per line
    return plot_frame(height=PLOT_HEIGHT, sizing_mode="stretch_width", min_width=280, styles=flex_item(PLOT_BASIS),
                      x_axis_type="log", y_axis_type="log", x_axis_label="impact velocity v [m/s]", **kw)


def _arrow(source, name):
    """The Table II shift arrow, reference -> current (columns x0, y0, x1, y1 of ``source``)."""
    return Arrow(end=NormalHead(size=11, fill_color=INK, line_color=INK), source=source, x_start="x0", y_start="y0",
                 x_end="x1", y_end="y1", line_width=2, line_color=INK, name=name)


def _marker(f, marker, y, name):
    return f.scatter("v", y, source=marker, size=13, fill_color=COLORS["marker"][0], line_color="white",
                     line_width=2, name=name)


def _reference(f, reference, x, y, name):
    # drawn wide beneath the current curve: it stays visible where the two coincide
    return f.line(x, y, source=reference, line_color=COLORS["reference"][0], line_width=REF_WIDTH[0],
                  line_alpha=0.45, name=name)


def eps_figure(curves, reference, marker, arrows, *, ref_x: str = "v", large_label: str,
               marker_label: str = "traced v") -> CurveFigure:
    """eps(v) (eq. 1): current curve, wide reference, small/large-v guides, traced point, shift arrow.

    Parameters
    ----------
    curves : ColumnDataSource
        Columns ``v`` [m/s], ``eps``, ``eps_small``, ``eps_large`` [-], ``tau`` [s], ``beta`` [-].
    reference : ColumnDataSource
        The preset's curve: columns ``ref_x`` [m/s] and ``eps``.
    marker : ColumnDataSource
        The traced point: ``v``, ``eps``.
    arrows : ColumnDataSource
        The shift arrow: ``x0, y0, x1, y1``.
    large_label, marker_label : str
        Legend labels of the large-v guide and the traced point.
    """
    f = _curve_frame(x_range=Range1d(*V_WINDOW), y_range=Range1d(3e-4, 1.6),
                     title="Restitution coefficient \u03b5(v)  (eq. 1)", y_axis_label="\u03b5 [-]")
    ref = _reference(f, reference, ref_x, "eps", "eps_reference")
    small = f.line("v", "eps_small", source=curves, line_color=COLORS["guide"][0], line_dash="dashed",
                   line_width=2, name="eps_small_guide")
    large = f.line("v", "eps_large", source=curves, line_color=COLORS["guide"][0], line_dash="dotted",
                   line_width=2.5, name="eps_large_guide")
    cur = f.line("v", "eps", source=curves, line_color=COLORS["current"][0], line_width=3, name="eps_curve")
    mk = _marker(f, marker, "eps", "eps_marker")
    arrow = _arrow(arrows, "eps_arrow")
    f.add_layout(arrow)
    f.add_tools(HoverTool(renderers=[cur], mode="vline", tooltips=[
        ("v", "@v{0.000e} m/s"), ("\u03b5", "@eps{0.0000}"), ("\u03c4", "@tau{0.000e} s"),
        ("\u03b2", "@beta{0.000e}")]))
    lg = keyed_legend(f, [("current", [cur]), ("reference (preset)", [ref]),
                 ("small v: 1\u2212\u03b5 \u2248 C\u2081\u03b2 \u221d v^1/5", [small]), (large_label, [large]),
                 (marker_label, [mk])])
    f.add_layout(lg)
    dodge_legend(f, lg, marker, "v", "eps")  # never over the traced point
    # what a drag moves, and what is drawn above it: a drag frame repaints neither axes nor grid
    overlay_layer.lift(f, [small, large, cur, mk, arrow, lg])
    return CurveFigure(f, lg)


def tau_figure(curves, reference, marker, arrows, *, x_range, ref_x: str = "v", ref_y: str = "tau") -> CurveFigure:
    """tau(v): current curve, wide reference, the elastic time (eq. 4), traced point, shift arrow.

    The y range is fixed (:func:`explorer.views.tau_axis_range` on the server, the same rule in the
    browser): an auto-range would be recomputed in the browser after every change and sent back.
    Columns as for :func:`eps_figure`, and ``tau``, ``tau_el`` [s] in ``curves``; ``x_range`` is
    shared with the eps plot.
    """
    f = _curve_frame(x_range=x_range, y_range=Range1d(1e-9, 1e-3), title="Collision time \u03c4(v)",
                     y_axis_label="\u03c4 [s]")
    ref = _reference(f, reference, ref_x, ref_y, "tau_reference")
    el = f.line("v", "tau_el", source=curves, line_color=COLORS["elastic"][0], line_dash="dashed", line_width=2,
                name="tau_elastic")
    cur = f.line("v", "tau", source=curves, line_color=COLORS["current"][0], line_width=3, name="tau_curve")
    mk = _marker(f, marker, "tau", "tau_marker")
    arrow = _arrow(arrows, "tau_arrow")
    f.add_layout(arrow)
    f.add_tools(HoverTool(renderers=[cur], mode="vline", tooltips=[
        ("v", "@v{0.000e} m/s"), ("\u03c4", "@tau{0.000e} s"), ("\u03b5", "@eps{0.0000}")]))
    lg = keyed_legend(f, [("current", [cur]), ("reference (preset)", [ref]),
                 ("elastic (eq. 4, this target): \u03c4 \u221d v^\u22121/5", [el]), ("traced v", [mk])])
    f.add_layout(lg)
    dodge_legend(f, lg, marker, "v", "tau")
    overlay_layer.lift(f, [el, cur, mk, arrow, lg])
    return CurveFigure(f, lg)


def trace_figure(trace, trace_end, *, title: str) -> TraceFigure:
    """Fig. 1: overlap, its rate and the forces of one collision, each over its maximum, against t/T.

    ``trace`` has the columns ``t`` [-] and those of :data:`TRACE_LINES`; ``trace_end`` the residual
    overlap at separation (``t``, ``y``). The x range is fixed, set with each trace to
    :func:`explorer.trace_axis.end` of its end of contact; what moves is drawn on the overlay canvas.
    """
    f = plot_frame(height=TRACE_HEIGHT, sizing_mode="stretch_width", min_width=280, title=title,
                   x_axis_label="reduced time t / T", y_axis_label="normalised [-]",
                   x_range=Range1d(0.0, trace_axis.end(TAU_ELASTIC)), y_range=Range1d(-1.15, 1.15))
    f.toolbar_location = "below"  # above, it runs into the title on a narrow screen
    items = []
    for key, label, dash in TRACE_LINES:
        r = f.line("t", key, source=trace, line_color=COLORS[key][0], line_width=2.5, line_dash=dash,
                   name=f"trace_{key}")
        items.append((label, [r]))
    end_span = Span(location=0, dimension="height", line_color=INK, line_dash="dotdash", line_width=1.5,
                    name="trace_end_span")
    f.add_layout(end_span)
    residual = f.scatter("t", "y", source=trace_end, size=10, fill_color=COLORS["delta"][0], line_color="white",
                         name="trace_residual")
    end_label = Label(x=8, x_units="screen", y=-1.1, text="", text_font_size=TEXT_SIZES["legend"][0],
                      text_color=INK, background_fill_color="white", background_fill_alpha=0.8, text_align="left",
                      name="trace_end_label")
    f.add_layout(end_label)
    lg = keyed_legend(f, items, "top_left", background_fill_alpha=0.0, spacing=2, padding=4, border_line_alpha=0)
    f.add_layout(lg, "right")
    # the legend is beside the frame: nothing is drawn over the moving lines but the label
    overlay_layer.lift(f, [*(r for _, (r,) in items), residual, end_span, end_label])
    return TraceFigure(f, lg, end_span, end_label)


def target_icon(key: str, size: int = 46, color: str = COLORS["current"][0]) -> str:
    """A small inline SVG of a Table I collision type (no external resources)."""
    sph = f'<circle cx="13" cy="20" r="9" fill="{color}"/>' \
          '<path d="M1 20 h-0" stroke="#333"/>'
    arrow = '<path d="M2 8 l8 0 m-3 -3 l3 3 l-3 3" fill="none" stroke="#333" stroke-width="1.4"/>'
    grey = COLORS["reference"][0]
    tgt = {
        "fixed-sphere": f'<circle cx="31" cy="20" r="9" fill="{grey}"/>'
                        '<path d="M31 29 v8 M25 37 h12 M26 37 l-2 3 M30 37 l-2 3 M34 37 l-2 3" '
                        'stroke="#333" stroke-width="1.4"/>',
        "plane": f'<rect x="23" y="4" width="5" height="34" fill="{grey}"/>'
                 '<path d="M28 6 l5 -3 M28 14 l5 -3 M28 22 l5 -3 M28 30 l5 -3 M28 38 l5 -3" '
                 'stroke="#333" stroke-width="1.2"/>',
        "free-sphere": f'<circle cx="31" cy="20" r="9" fill="{grey}"/>'
                       '<path d="M42 20 l-0 0" stroke="#333"/>',
        "free-cylinder": f'<rect x="22" y="11" width="20" height="18" rx="2" fill="{grey}"/>',
    }[key]
    return (f'<svg width="{size}" height="{int(size * 0.9)}" viewBox="0 0 44 40" '
            f'xmlns="http://www.w3.org/2000/svg" role="img" aria-label="{key}">{arrow}{sph}{tgt}</svg>')
