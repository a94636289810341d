"""The size map: eps over impact velocity and diameter for the current material, target and criterion.

A HoloViews ``QuadMesh`` (rendered with Bokeh) on log axes, v across and d up, coloured by
:func:`physics.restitution` on a 121 x 101 grid: master-table lookups, ~0.1 s per recompute (no
integration). Without gravity eps depends on ``beta = c k^(-3/5) v^(1/5)`` alone, and at fixed
material and target ``c = D sqrt(r_eff)/m_eff ~ d^(-5/2)``, ``k = 4 E_eff sqrt(r_eff)/(3 m_eff) ~
d^(-5/2)``, so ``beta ~ d^(-5/2) d^(3/2) v^(1/5) = v^(1/5)/d``: a line of constant eps is ``d ~ v^(1/5)``: the Table II rows "d x alpha: right by alpha^5" drawn as
straight lines of slope 1/5, each labelled with its eps (computed from the master curve, not fitted
to the map). The paper's Fig. 5b curves (d = 1 cm, 1 mm, 0.1 mm) are the three dashed horizontal
cuts. A tap (``hv.streams.Tap``) sets d and v of the traced collision; the ring marks them. The
card opens collapsed and builds its plot when first opened.
"""

from __future__ import annotations

import html
import math

import holoviews as hv
import numpy as np
import panel as pn

import physics
from physics.experiment import beta_of_eps
from physics.geometry import target_geometry
from physics.reduced import beta as _beta

from .state import DashboardState
from .theme import CSS
from .views import apply_soon, card, html_pane

__all__ = ["SizeMap", "map_data", "constant_eps_line", "V_RANGE", "D_RANGE", "LEVELS", "FIG5B_DIAMETERS"]

hv.extension("bokeh", logo=False)

#: The map's axes [m/s] and [m].
V_RANGE = (1e-4, 1e2)
D_RANGE = (1e-6, 1e-1)
N_V, N_D = 121, 101
#: eps of the drawn constant-eps lines.
LEVELS = (0.1, 0.3, 0.5, 0.7, 0.9, 0.99)
#: The three diameters of the paper's Fig. 5b [m].
FIG5B_DIAMETERS = (1e-2, 1e-3, 1e-4)

CAPTION = (
    "<b>The size map.</b> &epsilon; over impact velocity v and diameter d for the current material, target "
    "and end criterion (no gravity). Lines of constant &epsilon; are straight, d &prop; v<sup>1/5</sup>: "
    "&beta; &prop; v<sup>1/5</sup>/d (Table II: d &times; &alpha; moves &epsilon;(v) right by &alpha;<sup>5</sup>). "
    "Dashed: the three curves of Fig. 5b (d = 1 cm, 1 mm, 0.1 mm) are horizontal cuts. "
    "<b>Tap the map</b> to trace the collision at that d and v.")


def map_data(st: DashboardState):
    """``(v, d, eps)``: the grid [m/s], [m] and eps [-] with shape ``(len(d), len(v))``."""
    v = np.geomspace(*V_RANGE, N_V)
    d = np.geomspace(*D_RANGE, N_D)
    p = st.physical()
    p.pop("d")
    eps = np.array([physics.restitution(v, d=x, criterion=st.criterion, **p) for x in d])
    return v, d, eps


def constant_eps_line(st: DashboardState, level: float):
    """The line of constant ``eps = level`` as ``(v, d)`` arrays across the map, or ``None`` if off it.

    ``beta(d, v) = beta(d_1, 1) (d/d_1)^-1 v^(1/5)``; the line is ``d = d_1 beta(d_1, 1) v^(1/5) / beta*``
    with ``beta*`` the master curve's value for ``level``.
    """
    b_star = beta_of_eps(level, criterion=st.criterion)
    d1 = 1.0
    b1 = float(_beta(target_geometry(st.target, E=st.E, nu=st.nu, rho=st.rho, d=d1), st.D, 1.0))
    v = np.geomspace(*V_RANGE, 40)
    d = d1 * b1 * v**0.2 / b_star
    ok = (d >= D_RANGE[0]) & (d <= D_RANGE[1])
    return (v[ok], d[ok]) if ok.sum() >= 2 else None


class SizeMap:
    """The collapsible size-map card; a tap moves the traced collision."""

    depends = ("E", "nu", "rho", "D", "target", "criterion")

    def __init__(self, state: DashboardState):
        self.state = state
        self.computed = 0
        self.message = html_pane("", visible=False, sizing_mode="stretch_width", margin=(0, 8))
        params = hv.streams.Params(state, list(self.depends))
        self.image = hv.DynamicMap(self._mesh, streams=[params])
        self.lines = hv.DynamicMap(self._lines, streams=[hv.streams.Params(state, list(self.depends))])
        self.here = hv.DynamicMap(self._here, streams=[hv.streams.Params(state, ["d", "v"])])
        cuts = hv.Overlay([hv.HLine(x).opts(color="white", line_dash="dashed", line_width=1.5)
                           for x in FIG5B_DIAMETERS])
        cut_labels = hv.Overlay([hv.Text(V_RANGE[0] * 1.6, x * 1.25, f"Fig. 5b, d = {x * 1e3:g} mm")
                                 .opts(text_color="white", text_font_size="9pt", text_align="left")
                                 for x in FIG5B_DIAMETERS])
        self.tap = hv.streams.Tap(source=self.image, x=None, y=None)
        self.tap.add_subscriber(self._on_tap)
        self.overlay = (self.image * cuts * cut_labels * self.lines * self.here).opts(
            hv.opts.Overlay(responsive=True, height=420, logx=True, logy=True, toolbar="above",
                            xlabel="impact velocity v [m/s]", ylabel="diameter d [m]",
                            title="\u03b5(v, d): the size map", xlim=V_RANGE, ylim=D_RANGE))
        self.pane = None
        # Empty until first opened: the plot (~2 s to build and render) costs a page nothing until wanted.
        self.slot = pn.Column(margin=0, sizing_mode="stretch_width")
        caption = html_pane(CAPTION, css_classes=["hkk-note"], sizing_mode="stretch_width", margin=(0, 10))
        self.panel = card(self.message, self.slot, caption, title="Size map \u2014 \u03b5 over v and d (tap to trace)",
                          collapsed=True, stylesheets=[CSS], name="size_map")
        self.panel.param.watch(lambda e: self.open() if not e.new else None, "collapsed")

    def open(self):
        """Build the plot on first opening (the DynamicMaps then follow the state by themselves)."""
        if self.pane is None:
            self.pane = pn.pane.HoloViews(self.overlay, backend="bokeh", sizing_mode="stretch_width", margin=0)
            self.slot.objects = [self.pane]

    def _mesh(self, **_kw):
        try:
            v, d, eps = map_data(self.state)
            self.message.visible = False
        except Exception as exc:  # noqa: BLE001 - shown; the map keeps its last good data
            self.message.object = (f"<div class='hkk-alert'><b>The size map failed; showing the last good one."
                                   f"</b> {html.escape(str(exc))}</div>")
            self.message.visible = True
            v, d, eps = self._last
        self._last = (v, d, eps)
        self.computed += 1
        return hv.QuadMesh((v, d, eps), kdims=["v", "d"], vdims=["eps"]).opts(
            cmap="viridis", clim=(0.0, 1.0), colorbar=True, clabel="\u03b5 [-]", tools=["hover", "tap"],
            logx=True, logy=True)

    def _lines(self, **_kw):
        parts = []
        for level in LEVELS:
            line = constant_eps_line(self.state, level)
            if line is None:
                continue
            v, d = line
            parts.append(hv.Curve((v, d), "v", "d").opts(color="white", line_width=1.2, alpha=0.9))
            k = len(v) // 2
            parts.append(hv.Text(float(v[k]), float(d[k]) * 1.15, f"\u03b5 = {level:g}").opts(
                text_color="white", text_font_size="9pt"))
        return hv.Overlay(parts) if parts else hv.Overlay([hv.Curve([])])

    def _here(self, **_kw):
        st = self.state
        return hv.Points([(st.v, st.d)], ["v", "d"]).opts(marker="circle", size=14, fill_alpha=0.0,
                                                           line_color="#ff3d7f", line_width=3)

    def _on_tap(self, x=None, y=None):
        if x is None or y is None or not (math.isfinite(x) and math.isfinite(y)):
            return
        if not (V_RANGE[0] <= x <= V_RANGE[1] and D_RANGE[0] <= y <= D_RANGE[1]):
            return
        st = self.state
        apply_soon(lambda: st.param.update(v=float(f"{x:.4g}"), d=float(f"{y:.4g}")))
