"""Data out: CSV and JSON downloads of the current curves, the readout and the traced collision.

Each button is a Panel ``FileDownload`` whose callback asks the backend (:mod:`explorer.store`, the
same cached calls the plots use) for the current state at the moment of the click, so a download is
exactly what the page shows, at full precision (:func:`physics.tabular.to_csv`). Nothing is computed
until a button is pressed.
"""

from __future__ import annotations

import html
import io
import json

import numpy as np
import panel as pn

from physics.tabular import to_csv

from . import store
from .state import DashboardState
from .theme import CSS
from .views import card, html_pane

__all__ = ["DataDownloads", "curves_table", "readout_table", "trace_table", "everything"]


def _params(st: DashboardState) -> dict:
    return {**st.physical(), "criterion": st.criterion, "v": st.v}


def _comment(st: DashboardState) -> str:
    p = _params(st)
    return "hkk-explorer: " + " ".join(f"{k}={v!r}" if isinstance(v, float) else f"{k}={v}"
                                       for k, v in p.items()) + " (SI units)"


def curves_table(st: DashboardState) -> dict:
    """eps(v), tau(v), the elastic time and beta of the current state (the plotted curves)."""
    c = store.curves(**st.physical(), criterion=st.criterion)
    return {"v [m/s]": c.v, "eps [-]": c.eps, "tau [s]": c.tau, "tau_elastic [s]": c.tau_el, "beta [-]": c.beta}


def readout_table(st: DashboardState) -> dict:
    """The readout at the traced velocity: one row."""
    p = store.point(**st.physical(), criterion=st.criterion, v=st.v)
    return {"v [m/s]": [p.v], "beta [-]": [p.beta], "eps [-]": [p.eps], "tau [s]": [p.tau],
            "delta_max [m]": [p.delta_max]}


def trace_table(st: DashboardState) -> dict:
    """The traced collision (Fig. 1) in SI units: time, overlap, its rate and the forces."""
    tr = store.trace(**st.physical(), criterion=st.criterion, v=st.v)
    T = tr.time_unit
    return {"t [s]": np.asarray(tr.t) * T, "t/T [-]": tr.t, "delta/delta_max [-]": tr.delta,
            "ddelta/max [-]": tr.ddelta, "F_el/F_max [-]": tr.F_el, "F_dis/F_max [-]": tr.F_dis,
            "F_total/F_max [-]": tr.F_total}


def everything(st: DashboardState) -> dict:
    """One JSON object: the parameters, the curves, the readout and the trace (lists, SI)."""
    def plain(cols):
        return {k: np.asarray(v, dtype=float).tolist() for k, v in cols.items()}

    tr = store.trace(**st.physical(), criterion=st.criterion, v=st.v)
    return {"parameters": _params(st), "curves": plain(curves_table(st)), "readout": plain(readout_table(st)),
            "trace": {**plain(trace_table(st)), "time_unit [s]": tr.time_unit, "delta_max [m]": tr.delta_max,
                      "F_max [N]": tr.F_max}}


class DataDownloads:
    """The "Data out" card: CSV of the curves, the readout and the trace, and everything as JSON."""

    def __init__(self, state: DashboardState):
        self.state = state
        self.message = html_pane("", visible=False, sizing_mode="stretch_width", margin=(0, 8))

        def csv_of(table, name):
            def cb():
                return self._file(lambda: to_csv(table(self.state), comments=[_comment(self.state)]), name)
            return cb

        def mk(label, cb, filename):
            return pn.widgets.FileDownload(callback=cb, filename=filename, label=label, color="default",
                                           width=190, margin=(4, 6))

        self.buttons = [
            mk("curves (CSV)", csv_of(curves_table, "curves"), "hkk-curves.csv"),
            mk("readout (CSV)", csv_of(readout_table, "readout"), "hkk-readout.csv"),
            mk("trace (CSV)", csv_of(trace_table, "trace"), "hkk-trace.csv"),
            mk("all (JSON)", lambda: self._file(lambda: json.dumps(everything(self.state), indent=1), "data"),
               "hkk-data.json"),
        ]
        self.panel = card(
            html_pane("<span class='hkk-note'>The current state's numbers at full precision (SI units; "
                      "the first CSV line names the parameters).</span>", sizing_mode="stretch_width", margin=(0, 8)),
            pn.FlexBox(*self.buttons, flex_wrap="wrap", margin=0, sizing_mode="stretch_width"), self.message,
            title="Data out \u2014 CSV and JSON", collapsed=False, stylesheets=[CSS], name="data_out")

    def _file(self, text_of, what):
        try:
            text = text_of()
        except Exception as exc:  # noqa: BLE001 - any backend failure: say so, send nothing
            self.message.object = (f"<div class='hkk-alert'><b>The {what} download failed.</b> "
                                   f"{html.escape(type(exc).__name__)}: {html.escape(str(exc))}</div>")
            self.message.visible = True
            return io.StringIO("")
        self.message.visible = False
        return io.StringIO(text)
