"""The overlay of the other damping laws, each calibrated to the selected law's eps at the traced (v, d).

Calibrated at one point, the laws agree there and nowhere else: their eps(v) curves (thin, dashed,
one colour per law) show how differently they extrapolate in velocity, and the table beside them
how each predicts a sphere ten times smaller at the same v, the question of the paper's Table III
asked of every law. Everything comes from :func:`explorer.law_store.overlay` (table lookups and 1-D
root finds; in a server session in the worker pool, since a flat law beyond its trace table
integrates). Switched off (the default) it computes and sends nothing.
"""

from __future__ import annotations

import html
import math

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Legend, LegendItem

from physics import laws

from . import law_store, overlay_layer
from .state import DashboardState, format_html, format_si
from .views import Dashboard, bokeh_edit, card, html_pane, param_text, pool, served_doc

__all__ = ["LawOverlay", "PALETTE", "DASHES"]

BOLD = " style='font-weight:700'"

#: Colours of the overlay curves, by registry position (colour-blind safe, none of the main curves').
PALETTE = ("#E69F00", "#56B4E9", "#882255", "#117733", "#000000", "#AA4499", "#999933", "#44AA99", "#661100")
#: Dash patterns, cycled with the colours (a second cue besides colour).
DASHES = ("dashed", "dotdash", "dotted", "dashdot", (6, 2), (2, 2, 6, 2))


class LawOverlay:
    """The overlay curves on the eps(v) figure, their legend, the toggle and the Table III readout."""

    def __init__(self, state: DashboardState, dash: Dashboard):
        self.state, self.dash = state, dash
        # the curves and their legend join the eps(v) figure when first shown: until then the figure is
        # exactly the default view's
        self.sources: dict[str, ColumnDataSource] = {}
        self.renderers = {}
        self.legend: Legend | None = None
        self.toggle = pn.widgets.Checkbox(label="overlay the other laws at the same \u03b5 (traced v, d)",
                                          value=state.overlay, margin=(6, 8), css_classes=["overlay-toggle"])
        self.toggle.link(state, value="overlay", bidirectional=True)
        self.table = html_pane("", sizing_mode="stretch_width", margin=(4, 8), css_classes=["overlay-table"])
        self.panel = card(self.table, title="Every law calibrated to the same \u03b5 (Table III for every law)",
                          visible=state.overlay, css_classes=["overlay-card"])
        self._job: pool.Latest | None = None
        self.data: law_store.Overlay | None = None
        state.param.watch(lambda *_e: self.update(), ["overlay", "damping", "E", "nu", "rho", "d", "target",
                                                      "criterion", "v", *laws.PARAMETER_NAMES])
        self.update()

    def _kw(self) -> dict:
        st = self.state
        return dict(damping=st.damping, criterion=st.criterion, E=st.E, nu=st.nu, rho=st.rho, d=st.d,
                    target=st.target, values=st.law_values(), v=st.v)

    def update(self) -> None:
        """Recompute (if shown): at once outside a server session, in the worker pool inside one."""
        on = self.state.overlay
        self.panel.visible = on
        if not on:
            self._hide()
            return
        kw = self._kw()
        if served_doc() is None:
            try:
                ov = law_store.overlay(**kw)
            except Exception as exc:  # noqa: BLE001 - the message goes to the page, the last state stays
                self._failed(exc)
                return
            self.show(ov)
            return
        if self._job is None:
            self._job = pool.Latest(pn.state.curdoc, self.show, self._failed, self._busy, "The law overlay")
        self._job.start(law_store.overlay, **law_store.pool_kw(kw))

    def _busy(self, flag: bool):
        self.table.loading = flag

    def _failed(self, exc: Exception):
        self.dash._error("The law overlay", exc, kind="overlay")

    def _draw(self) -> None:
        """Add one (hidden) line per registered law and the overlay's legend to the eps(v) figure."""
        fig = self.dash.eps_fig
        for i, name in enumerate(laws.LAWS):
            if name in self.renderers:
                continue
            src = ColumnDataSource(data={"v": [], "eps": []}, name=f"overlay_{name}")
            r = fig.line("v", "eps", source=src, line_color=PALETTE[i % len(PALETTE)], line_width=1.6,
                         line_dash=DASHES[i % len(DASHES)], line_alpha=0.95, name=f"overlay_line_{name}", visible=False)
            self.sources[name], self.renderers[name] = src, r
        if self.legend is None:
            self.legend = Legend(items=[], location="top_right", background_fill_alpha=0.85,
                                 label_text_font_size="8.5pt", spacing=0, padding=4, visible=False, name="overlay_legend")
            fig.add_layout(self.legend)
            # drawn above the current curve and its legend, as added: on the overlay canvas with them
            overlay_layer.lift(fig, [*self.renderers.values(), self.legend])

    @bokeh_edit
    def _hide(self):
        if self.legend is not None and self.legend.visible:
            self.legend.visible = False
        for r in self.renderers.values():
            if r.visible:
                r.visible = False

    @bokeh_edit
    def show(self, ov: law_store.Overlay) -> None:
        """Draw ``ov`` (the overlay of the current state) and fill the table."""
        st = self.state
        if not st.overlay or ov.damping != st.damping:
            return
        if "overlay" in self.dash._notices:
            self.dash._notice("overlay", "")
        self.data = ov
        self._draw()
        items = []
        drawn = {o.name: o for o in ov.others if not o.message}
        for name, r in self.renderers.items():
            o = drawn.get(name)
            if o is None:
                r.visible = False
                continue
            self.sources[name].data = {"v": np.asarray(o.v), "eps": np.asarray(o.eps)}
            r.visible = True
            items.append(LegendItem(label=f"{o.name}: {param_text(o.param, o.value, o.unit)}", renderers=[r]))
        self.legend.items = items
        self.legend.visible = bool(items)
        self.table.object = self._table(ov)

    def _table(self, ov: law_store.Overlay) -> str:
        st = self.state
        sel = laws.get(ov.damping)
        d_small = ov.d * law_store.SIZE_RATIO
        head = (f"<div class='hkk-note'>Each law calibrated so that \u03b5 = {format_html(ov.eps, 4)} at v = "
                f"{format_si(ov.v)} m/s and d = {format_si(ov.d)} m ({html.escape(sel.label)}'s value there); "
                f"what each then predicts for d = {format_si(d_small)} m at the same v:</div>")
        own = "" if math.isfinite(ov.eps_small) else f"for d = {format_si(d_small)} m its group is beyond its tables"
        rows = [(sel.label, ", ".join(param_text(p.name, getattr(st, p.name), p.unit) for p in sel.params),
                 ov.eps_small, own, True)]
        for o in ov.others:
            if o.message:
                rows.append((o.label, "\u2014", math.nan, o.message, False))
            else:
                rows.append((o.label, param_text(o.param, o.value, o.unit), o.eps_small, o.note, False))
        dash = "\u2014"
        body = "".join(
            f"<tr{BOLD if bold else ''}><td>{html.escape(label)}</td>"
            f"<td class='unit'>{html.escape(par)}</td>"
            f"<td class='val'>{format_html(e, 4) if math.isfinite(e) else dash}</td>"
            f"<td class='unit'>{html.escape(why)}</td></tr>"
            for label, par, e, why, bold in rows)
        return (head + "<table class='hkk-readout'><tr><td><b>law</b></td><td><b>calibrated parameter</b></td>"
                f"<td><b>\u03b5 at d = {format_si(d_small)} m</b></td><td></td></tr>{body}</table>")

    def close(self):
        if self._job is not None:
            self._job.close()
