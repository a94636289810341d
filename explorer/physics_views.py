"""The gravity (Fig. 5a) and cohesion (Fig. 6) views: Bokeh figures updated in place.

Each view reads :class:`explorer.state.DashboardState` and the cached :mod:`explorer.store`
(:func:`store.gravity_view`, :func:`store.cohesion_curve`, :func:`store.fig6_curve`,
:func:`store.fig6_point`). A view is visible only when its physics is switched on (gravity checkbox;
``gamma > 0``) and computes only while visible: a parameter change while hidden marks it stale, and it
recomputes when shown. The state is written on ``value_throttled`` (drag end, :class:`views.LogControl`),
so nothing here runs while a slider is dragged. A backend failure shows a message in the view and
keeps the last good data; undefined numbers are shown as an em dash.
"""

from __future__ import annotations

import html
import math

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, DataRange1d, Range1d, Span

from physics import laws

from . import pool, store
from .figure_pane import FigurePane
from .state import DashboardState, format_html, format_si
from .figures import legend, plot_frame
from .theme import CARD, COLORS, CSS, INK
from .views import bokeh_edit, html_pane, param_text, served_doc

__all__ = ["GravityView", "CohesionView", "GRAVITY_CAPTION", "COHESION_CAPTION"]

GRAVITY_CAPTION = (
    "<b>Fig. 5a &mdash; ball drop with gravity.</b> Always a sphere dropped on a <i>plane</i> of its own "
    "material (Table I, B), whatever target is selected above; force end criterion. Line: &epsilon;(v) of "
    "single impacts with gravity; grey dashed: the same sphere on a plane without gravity (master table). "
    "Circles: the rebound sequence of a drop from H = 100 d, each bounce's &epsilon; <i>at separation</i> "
    "(contact force zero, the sphere still deformed); squares: the same bounces' &epsilon;<sub>rebound</sub>, "
    "the speed back at &delta; = 0 after the climb against gravity over the impact speed, "
    "&radic;(h/H): what a drop test measures. Below the cutoff velocity (vertical line) the "
    "sphere never leaves the plane and settles at the overlap &delta;<sub>0</sub>. Gravity adds a second "
    "dimensionless group, G = g k<sup>&minus;2/5</sup> v<sup>&minus;6/5</sup>, next to &beta; &prop; "
    "v<sup>1/5</sup>: the two cannot be folded into one rescaling of v, so the Table II scaling no longer "
    "holds and the curve changes shape with d.")

COHESION_CAPTION = (
    "<b>Fig. 6 &mdash; cohesion.</b> JKR contact (eq. 14, 15) with the eq. 10 damping "
    "F<sub>dis</sub> = D a d&delta;/dt; surface-energy convention w = 2&gamma;; the particles separate at "
    "the end of the stable JKR branch (&delta; = &delta;<sub>c</sub>). Left: &epsilon;(v) for the current "
    "sphere and target; triangles at the bottom are velocities where the particles are <b>captured</b> "
    "(&epsilon; = 0). Right: the largest &epsilon; over all velocities against &gamma; for the current d "
    "(universal table); the dot is the current &gamma;, the vertical line &gamma;<sub>c</sub>(d), above "
    "which the particles are captured at every velocity.")


def _figure(**kw):
    return plot_frame(width=540, height=330, **kw)


def _table(rows) -> str:
    body = "".join(f"<tr><td>{n}</td><td class='val'>{format_html(x, 4)}</td><td class='unit'>{u}</td>"
                   f"<td class='unit'>{w}</td></tr>" for n, x, u, w in rows)
    return f"<table class='hkk-readout'>{body}</table>"


def gravity_search_max() -> float:
    """The highest impact velocity the cutoff search tries [m/s] (a cutoff above it reads as this)."""
    from physics.gravity import V_SEARCH_MAX

    return V_SEARCH_MAX


def _finite(a) -> np.ndarray:
    return np.asarray(a, dtype=float)


class _PhysicsView:
    """Shared visibility, staleness and error handling; the view itself is built when first shown."""

    #: State parameters whose change makes the view stale.
    depends: tuple = ()
    title = ""
    #: The name of the view's column (its slot is ``NAME_slot``).
    name = ""

    def __init__(self, state: DashboardState):
        self.state = state
        self.stale = True
        self.computed = 0  # number of backend calls made (for tests)
        self._job: pool.Latest | None = None  # this session's requests to the worker pool
        self._panel: pn.Column | None = None
        #: What the page holds: empty until the view is first switched on. A view never shown is
        #: never built (its figures cost each session ~0.1 s to make) and adds no models to the
        #: session's document (each message the server sends serialises references to all of them).
        self.slot = pn.Column(margin=0, name=f"{self.name}_slot")
        self.state.param.watch(self._on_change, list(self.depends))
        self._attach()
        self.refresh()

    @property
    def panel(self) -> pn.Column:
        """The view (figures, readout, caption), built on first use."""
        if self._panel is None:
            self.alert = html_pane("", visible=False, margin=(0, 6), sizing_mode="stretch_width")
            self.readout = html_pane("", width=360, margin=(4, 8))
            self.caption = html_pane("", css_classes=["hkk-note"], sizing_mode="stretch_width", margin=(0, 10))
            self._panel = self._build()
            self._panel.visible = self.is_on()
        return self._panel

    def _build(self) -> pn.Column:
        """Make the view's sources, figures and layout (named :attr:`name`)."""
        raise NotImplementedError

    def _attach(self):
        if self.is_on() and not self.slot.objects:
            self.slot.objects = [self.panel]

    def is_on(self) -> bool:
        raise NotImplementedError

    def _on_change(self, *_events):
        self.stale = True
        on = self.is_on()
        if on or self._panel is not None:
            self.panel.visible = on
        self._attach()
        self.refresh()

    def refresh(self):
        """Recompute if visible and stale; a hidden view does no work."""
        if self._panel is not None and self._panel.visible and self.stale:
            self.update()

    def request(self) -> tuple:
        """``(store function, keyword arguments)`` of this view's data."""
        raise NotImplementedError

    def show(self, data) -> None:
        """Draw the data :meth:`request` returns."""
        raise NotImplementedError

    def update(self):
        """Recompute and draw: in a server session in the worker pool (:mod:`explorer.pool`: the
        event loop stays free, a newer request supersedes this one, the last good view stays shown
        meanwhile with a busy indicator), elsewhere at once."""
        fn, kw = self.request()
        self.computed += 1
        doc = served_doc()
        if doc is None:
            try:
                data = fn(**kw)
            except Exception as exc:  # noqa: BLE001 - any backend failure: keep the last good view
                self._error(exc)
                return
            self._show(data)
            return
        if self._job is None:
            self._job = pool.Latest(doc, self._show, self._error, self._busy, self.title[4:].capitalize())
        self._job.start(fn, **kw)

    def close(self):
        """The session is gone: drop pool requests still on the way."""
        if self._job is not None:
            self._job.close()

    def _busy(self, flag: bool):
        self.panel.loading = flag

    @bokeh_edit
    def _show(self, data):
        self.alert.visible = False
        self.stale = False
        self.show(data)

    @bokeh_edit
    def _error(self, exc: Exception):
        if isinstance(exc, pool.StillComputing):
            self._notice(f"<b>{html.escape(str(exc))}.</b>")
            return
        self._notice(f"<b>{html.escape(self.title)} failed; showing the last good view.</b> "
                     f"{html.escape(type(exc).__name__)}: {html.escape(str(exc))}")

    def _notice(self, markup: str):
        """Show a message (``markup``: escaped text only) above the view."""
        self.alert.object = f"<div class='hkk-alert'>{markup}</div>"
        self.alert.visible = True


class GravityView(_PhysicsView):
    """Fig. 5a: eps(v) of a sphere on a plane with and without gravity, a drop's rebounds, the cutoff."""

    depends = ("E", "nu", "rho", "D", "d", "gravity", "damping", "eta0", "eps0")
    title = "The gravity view"
    name = "gravity_view"

    def _build(self) -> pn.Column:
        self.src = ColumnDataSource(data={"v": [], "eps": []}, name="gravity_curve")
        self.src0 = ColumnDataSource(data={"v": [], "eps": []}, name="gravity_nograv")
        self.drop_src = ColumnDataSource(data={"v": [], "eps": [], "eps_rebound": [], "n": []},
                                         name="gravity_drop")
        f = _figure(x_axis_type="log", y_range=DataRange1d(start=0.0),
                    title="Ball drop: \u03b5(v) with gravity, sphere on a plane (Fig. 5a)",
                    x_axis_label="impact velocity v [m/s]", y_axis_label="\u03b5 [-]")
        r0 = f.line("v", "eps", source=self.src0, line_color=COLORS["reference"][1], line_dash="dashed",
                    line_width=2.5, name="gravity_nograv_line")
        r1 = f.line("v", "eps", source=self.src, line_color=COLORS["current"][0], line_width=3,
                    name="gravity_line")
        r2 = f.scatter("v", "eps", source=self.drop_src, size=11, fill_color=COLORS["marker"][0],
                       line_color="white", line_width=1.5, name="gravity_drop_markers")
        r3 = f.scatter("v", "eps_rebound", source=self.drop_src, marker="square", size=8,
                       fill_color="white", line_color=COLORS["marker"][0], line_width=2,
                       name="gravity_drop_rebound_markers")
        self.cutoff = Span(location=1.0, dimension="height", line_color=COLORS["guide"][0], line_dash="dotdash",
                           line_width=2, visible=False)
        f.add_layout(self.cutoff)
        rc = f.line([], [], line_color=COLORS["guide"][0], line_dash="dotdash", line_width=2)  # legend entry
        f.add_layout(legend([("with gravity", [r1]), ("without gravity (plane)", [r0]),
                             ("drop from H = 100 d: \u03b5 at separation", [r2]),
                             ("\u03b5 rebound, \u221a(h/H)", [r3]), ("cutoff velocity", [rc])], "top_right"))
        self.fig = f
        self.caption.object = GRAVITY_CAPTION
        return pn.Column(
            self.alert, pn.Row(FigurePane(f, margin=0), pn.Column(
                html_pane(f"<div style='font-weight:650;color:{INK}'>Ball drop (sphere on a plane)</div>",
                      margin=(4, 8)), self.readout, margin=0), margin=0),
            self.caption, styles=CARD, margin=(6, 6), width=1120, name=self.name, stylesheets=[CSS])

    def is_on(self) -> bool:
        return bool(self.state.gravity)

    @bokeh_edit
    def request(self):
        st = self.state
        return store.gravity_view, {**dict(E=st.E, nu=st.nu, rho=st.rho, D=st.D, d=st.d), **st.law_kw()}

    def _law_text(self) -> str:
        """The damping as the drop used it: the law's parameter with its unit."""
        st = self.state
        law = st.law
        vals = ", ".join(param_text(p.name, getattr(st, p.name), p.unit) for p in law.params)
        return vals if st.damping == laws.DEFAULT else f"{law.label}, {vals}"

    def show(self, g):
        self.src.data = {"v": _finite(g.v), "eps": _finite(g.eps)}
        self.src0.data = {"v": _finite(g.v0), "eps": _finite(g.eps0)}
        self.drop_src.data = {"v": _finite(g.drop_v), "eps": _finite(g.drop_eps),
                              "eps_rebound": _finite(g.drop_eps_rebound), "n": np.arange(1, len(g.drop_v) + 1)}
        ok = math.isfinite(g.v_cutoff) and g.v_cutoff > 0
        self.cutoff.visible = ok
        if ok:
            self.cutoff.location = g.v_cutoff
        self.data = g
        first = g.v_first
        if g.drop_stopped != "rest":
            st = self.state
            more = (f"about {format_si(g.drop_remaining)} more follow" if math.isfinite(g.drop_remaining)
                    else "more follow")
            self._notice(
                f"<b>The drop from H = 100 d is followed for its first {len(g.drop_v)} rebounds</b> (a nearly "
                f"elastic sphere: {html.escape(self._law_text())}, d = {html.escape(format_si(st.d))} m); "
                f"{more} (an estimate on the master curve), more than the dashboard integrates per request. "
                "Raise the damping or d to follow it to rest, or run <code>python -m physics drop</code>.")
        e1 = g.drop_eps[0] if len(g.drop_v) else float("nan")
        r1 = g.drop_eps_rebound[0] if len(g.drop_v) else float("nan")
        self.readout.object = _table([
            ("cutoff velocity", g.v_cutoff, "m/s", "no rebound below") if ok or g.v_cutoff == 0 else
            ("cutoff velocity", gravity_search_max(), "m/s", "above: no rebound up to this"),
            ("\u03b4\u2080 (rest)", g.delta_0, "m", "m g = (4/3) E r^1/2 \u03b4\u2080^3/2"),
            ("drop height H", g.H, "m", "100 d"),
            ("first impact", first, "m/s", "\u221a(2 g H)"),
            ("rebounds", float(len(g.drop_v)), "", "" if g.drop_stopped == "rest" else
             f"+ ~{format_si(g.drop_remaining, 3)} estimated"),
            ("1st bounce \u03b5 at separation", e1, "", "force zero, still deformed"),
            ("1st bounce \u03b5 rebound", r1, "", "\u221a(h/H), what a drop test measures"),
        ])


class CohesionView(_PhysicsView):
    """Cohesion: eps(v) with capture, and the Fig. 6 curve eps_max(gamma) with gamma_c and d_c."""

    depends = ("E", "nu", "rho", "D", "d", "target", "gamma")
    title = "The cohesion view"
    name = "cohesion_view"

    def _build(self) -> pn.Column:
        self.src = ColumnDataSource(data={"v": [], "eps": []}, name="cohesion_curve")
        self.cap_src = ColumnDataSource(data={"v": [], "eps": []}, name="cohesion_captured")
        self.fig6_src = ColumnDataSource(data={"gamma": [], "eps_max": []}, name="cohesion_fig6")
        self.now_src = ColumnDataSource(data={"gamma": [], "eps_max": []}, name="cohesion_fig6_now")
        f = _figure(x_axis_type="log", y_range=Range1d(-0.06, 1.05),
                    title="\u03b5(v) with cohesion (JKR, eq. 10 damping)",
                    x_axis_label="impact velocity v [m/s]", y_axis_label="\u03b5 [-]")
        r1 = f.line("v", "eps", source=self.src, line_color=COLORS["current"][0], line_width=3,
                    name="cohesion_line")
        r2 = f.scatter("v", "eps", source=self.cap_src, marker="triangle", size=10,
                       fill_color=COLORS["guide"][0], line_color="white", name="cohesion_captured_markers")
        f.add_layout(legend([("rebounds", [r1]), ("captured (\u03b5 = 0)", [r2])], "top_right"))
        g = _figure(x_axis_type="log", y_range=Range1d(-0.03, 1.05),
                    title="Fig. 6: largest \u03b5 over v against \u03b3 (this d)",
                    x_axis_label="surface energy \u03b3 [J/m\u00b2]", y_axis_label="max over v of \u03b5 [-]")
        q1 = g.line("gamma", "eps_max", source=self.fig6_src, line_color=COLORS["current"][0], line_width=3,
                    name="cohesion_fig6_line")
        q2 = g.scatter("gamma", "eps_max", source=self.now_src, size=13, fill_color=COLORS["marker"][0],
                       line_color="white", line_width=2, name="cohesion_fig6_marker")
        self.gamma_c_span = Span(location=1.0, dimension="height", line_color=COLORS["guide"][0],
                                 line_dash="dotdash", line_width=2, visible=False)
        g.add_layout(self.gamma_c_span)
        qc = g.line([], [], line_color=COLORS["guide"][0], line_dash="dotdash", line_width=2)
        g.add_layout(legend([("\u03b5 max (table)", [q1]), ("current \u03b3", [q2]),
                             ("\u03b3c(d): capture at every v", [qc])], "top_right"))
        self.fig, self.fig6_fig = f, g
        self.caption.object = COHESION_CAPTION
        return pn.Column(
            self.alert, pn.Row(FigurePane(f, margin=0), FigurePane(g, margin=0), margin=0),
            pn.Row(pn.Column(html_pane(f"<div style='font-weight:650;color:{INK}'>Capture</div>", margin=(4, 8)),
                             self.readout, margin=0), self.caption, margin=0),
            styles=CARD, margin=(6, 6), width=1120, name=self.name, stylesheets=[CSS])

    def is_on(self) -> bool:
        return self.state.gamma > 0

    @bokeh_edit
    def request(self):
        st = self.state
        return store.cohesion_view, dict(E=st.E, nu=st.nu, rho=st.rho, D=st.D, d=st.d, target=st.target,
                                         gamma=st.gamma)

    def show(self, data):
        st = self.state
        c, f6, (e_now, v_star, d_c) = data
        cap = np.asarray(c.captured, bool)
        # the line only through rebounds (NaN gaps where captured); captured points at the bottom
        self.src.data = {"v": _finite(c.v), "eps": np.where(cap, np.nan, _finite(c.eps))}
        self.cap_src.data = {"v": _finite(c.v[cap]), "eps": np.zeros(int(cap.sum()))}
        self.fig6_src.data = {"gamma": _finite(f6.gamma), "eps_max": _finite(f6.eps_max)}
        self.now_src.data = {"gamma": [float(st.gamma)], "eps_max": [e_now]}
        ok = math.isfinite(f6.gamma_c) and f6.gamma_c > 0
        self.gamma_c_span.visible = ok
        if ok:
            self.gamma_c_span.location = f6.gamma_c
        self.data = (c, f6, (e_now, v_star, d_c))
        if not len(f6.gamma):
            self._notice(
                f"<b>No Fig. 6 curve for this sphere:</b> with D = {html.escape(format_si(st.D))} Pa s its group "
                "&chi; = &beta;<sup>3</sup>&kappa; stays below the universal table (&chi; &ge; 10<sup>&minus;9</sup>, "
                "where &epsilon;<sub>max</sub> &gt; 0.997) for every &gamma; up to 10 J/m&sup2;: weak damping. The "
                "readout's max &epsilon; at the current &gamma; is maximised directly.")
        self.readout.object = _table([
            ("\u03b3", st.gamma, "J/m\u00b2", "w = 2\u03b3"),
            ("\u03b3c(d)", f6.gamma_c, "J/m\u00b2", "captured above, any v"),
            ("dc(\u03b3)", d_c, "m", "captured below, any v"),
            ("max \u03b5", e_now, "", "Fig. 6"),
            ("v at max \u03b5", v_star, "m/s", "\u2014 if captured"),
            ("captured points", float(cap.sum()), "", f"of {cap.size}"),
        ])
