"""One look for every page the explorer draws: colours, fonts, the card style and the stylesheet.

The served dashboard (:mod:`explorer.app`, :mod:`explorer.views` and the cards beside them), the
static export (:mod:`explorer.export`) and the paper figures (:mod:`explorer.paper_figures`) read
their colours and text styles from here, so a figure or a card looks the same in all of them and a
change is made once. Plain data: nothing here imports Bokeh or Panel.

Colours are Okabe and Ito's palette (distinguishable with every common colour-vision deficiency);
each role of :data:`COLORS` has a normal and a projector-mode (darker, higher-contrast) shade.
"""

from __future__ import annotations

__all__ = ["BLUE", "ORANGE", "GREEN", "VERMILION", "PURPLE", "SKY", "YELLOW", "GREY", "INK", "TEXT", "MUTED",
           "RULE", "PAGE_BG", "PLOT_BG", "PLOT_OUTLINE", "GRID", "GRID_PROJECTOR", "FONT_STACK", "COLORS",
           "TEXT_SIZES", "CARD", "CSS", "CODE_CSS", "PAGE_STYLE", "PROJECTOR_PAGE_STYLE"]

# --- Okabe-Ito ------------------------------------------------------------------------------------
BLUE, ORANGE, GREEN, VERMILION, PURPLE, SKY, YELLOW = (
    "#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442")
#: Annotation grey of the paper figures.
GREY = "#666666"

# --- ink and paper --------------------------------------------------------------------------------
#: Headings, values, arrows and end-of-contact marks.
INK = "#14213d"
#: Body text.
TEXT = "#1f2933"
#: Notes, units, secondary text.
MUTED = "#52606d"
#: Thin rules under headings and between table rows.
RULE = "#e4e7eb"
#: Page background behind the cards.
PAGE_BG = "#eef1f4"
#: Plot area, frame outline and grid lines of the dashboard's figures.
PLOT_BG, PLOT_OUTLINE, GRID, GRID_PROJECTOR = "#fbfcfd", "#d9dee3", "#e6e9ed", "#c4cad1"
#: System fonts only: a page must not load a web font.
FONT_STACK = 'system-ui, -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif'

#: Role -> (normal, projector) line colour of the dashboard's curves.
COLORS = {
    "current": (BLUE, "#003f7f"), "reference": ("#9aa5b1", "#555555"),
    "guide": (VERMILION, "#b34700"), "marker": (PURPLE, "#a0005f"), "elastic": (GREEN, "#006b4d"),
    "delta": (BLUE, "#003f7f"), "ddelta": (ORANGE, "#a86f00"), "F_total": ("#000000", "#000000"),
    "F_el": (GREEN, "#006b4d"), "F_dis": (VERMILION, "#b34700"),
}

#: Text sizes of the dashboard's figures, (normal, projector): title, axis label, tick label, legend.
TEXT_SIZES = {"title": ("12pt", "17pt"), "axis_label": ("11pt", "16pt"), "tick": ("9.5pt", "14pt"),
              "legend": ("9.5pt", "13pt")}

#: Styles of a card (a white panel on the page background).
CARD = {"background": "#ffffff", "border-radius": "10px", "box-shadow": "0 1px 4px rgba(20,33,61,0.12)",
        "padding": "6px 10px"}

#: Page-wide fonts: CSS custom properties inherit into every component's shadow root.
PAGE_STYLE = {"background": PAGE_BG, "--bokeh-font-size": "13px", "font-size": "13px",
              "--bokeh-base-font": FONT_STACK.replace('"', "'")}
PROJECTOR_PAGE_STYLE = {**PAGE_STYLE, "background": "#ffffff", "--bokeh-font-size": "19px", "font-size": "19px",
                        "color": "#000000"}

#: The one stylesheet of every text component (Panel pane or Bokeh ``Div``).
CSS = f"""
:host {{ font-family: {FONT_STACK}; color: {TEXT}; }}
.hkk-title {{ font-size: 1.45em; font-weight: 650; margin: 0; color: {INK}; }}
.hkk-sub {{ color: {MUTED}; margin: 2px 0 0 0; font-size: 0.92em; }}
.hkk-sec {{ font-weight: 650; color: {INK}; border-bottom: 1px solid {RULE}; margin: 4px 0 2px 0; }}
.hkk-rule {{ font-size: 1.02em; color: {INK}; }}
.hkk-rule b {{ color: {BLUE}; }}
.hkk-note {{ color: {MUTED}; font-size: 0.88em; line-height: 1.4; }}
.hkk-err {{ color: #b00020; font-size: 0.85em; min-height: 0; }}
.hkk-alert {{ background: #fdecea; color: #611a15; border: 1px solid #f1b0ab; border-radius: 6px;
             padding: 8px 12px; margin: 4px 0; overflow-wrap: anywhere; }}
.hkk-alert ul {{ margin: 4px 0 0 0; padding-left: 20px; }}
.hkk-warn {{ background: #fff7e6; border-left: 4px solid {ORANGE}; padding: 6px 10px; border-radius: 6px; }}
.hkk-badge {{ display: inline-block; background: #e6f1fa; color: #0b4f80; border-radius: 999px;
             padding: 1px 9px; font-size: 0.85em; font-weight: 600; margin-right: 6px; }}
code {{ background: #f0f2f5; padding: 0 4px; border-radius: 4px; font-size: 0.95em; }}
table.hkk-readout {{ border-collapse: collapse; width: 100%; font-variant-numeric: tabular-nums; }}
table.hkk-readout td {{ padding: 5px 8px; border-bottom: 1px solid {RULE}; white-space: nowrap; }}
table.hkk-readout td.val {{ text-align: right; font-weight: 600; color: {INK}; }}
table.hkk-readout td.unit {{ color: {MUTED}; }}
table.hkk-readout td:last-child {{ white-space: normal; }}
table.hkk-params td {{ padding: 1px 10px 1px 0; white-space: nowrap; }}
table.hkk-tour-table {{ table-layout: fixed; width: 100%; }}
table.hkk-tour-table td, table.hkk-tour-table th {{ white-space: normal; padding: 3px 6px; vertical-align: top; }}
table.hkk-tour-table th {{ color: {MUTED}; font-weight: 600; font-size: 0.9em;
                          border-bottom: 1px solid {GRID_PROJECTOR}; }}
table.hkk-tour-table td.val {{ width: 19%; }}
table.hkk-tour-table td:first-child {{ width: 46%; }}
"""

#: A read-only text area that shows code (the DEM card's input lines).
CODE_CSS = ":host textarea { font-family: ui-monospace, monospace; font-size: 12px; opacity: 1; }"
