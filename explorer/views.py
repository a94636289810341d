"""Views: Bokeh figures updated in place, the controls, the readout and the help.

Every view reads :class:`explorer.state.DashboardState` and the cached :mod:`explorer.store`; widgets
write the state. Plots are built once per session; a change replaces the columns of their
ColumnDataSources (never the panes). While a slider is dragged the browser rescales the curves itself
(:mod:`explorer.clientside`); the server recomputes on ``value_throttled``.
"""

from __future__ import annotations

import functools
import html
import math

import numpy as np
import panel as pn
from bokeh.events import Tap
from bokeh.models import ColumnDataSource, CustomJS, CustomJSTickFormatter, TapTool

import physics
from physics import laws
from physics.energy import PANELS as ENERGY_PANELS

from . import clientside, figures, law_caption, law_store, pool, store, trace_axis, transport
from .onscreen import Viewport
from .animation import Animation
from .figure_pane import FigurePane
from .figures import REF_WIDTH, V_WINDOW, target_icon
from .presets import PRESETS
from .state import UNITS, DashboardState, LinkReading, format_html, format_si, parse_entry
from .theme import CARD, COLORS, CSS, TEXT_SIZES

__all__ = ["Dashboard", "LogControl", "tau_axis_range", "html_pane", "card", "served_doc", "bokeh_edit", "apply_soon",
           "param_text"]

LABELS = {
    "E": ("E", "Young's modulus"), "D": ("D", "damping constant"), "d": ("d", "diameter"),
    "rho": ("\u03c1", "density"), "gamma": ("\u03b3", "surface energy"), "v": ("v", "impact velocity"),
    "nu": ("\u03bd", "Poisson's ratio"), "eta0": ("\u03b7\u2080", "damping coefficient"),
    "eps0": ("\u03b5\u2080", "prescribed restitution coefficient"),
}

def param_text(name: str, value: float, unit: str) -> str:
    """A law parameter as the page writes it: its symbol, 4 significant figures and its unit."""
    sym = LABELS.get(name, (name,))[0]
    return f"{sym} = {format_si(value, 4)}{' ' + unit if unit else ''}"


#: Delay [ms] between sending the curves and integrating the trace (see Dashboard._schedule_trace):
#: about the time the browser needs to receive and paint the curves.
TRACE_DELAY_MS = 60
#: Diameter [m] of the lab-sized sphere the preset note names when the preset's own sphere hardly
#: bounces at 1 m/s (the paper's 100 um MCC: eps = 0.016; a 2 mm MCC sphere: eps = 0.51, a 1 cm one 0.86).
LAB_SPHERE_D = 2e-3

#: Most lines the link banner lists per kind (refused, repeated) before "and N more": a link carrying
#: every parameter of the page (and the old alias) is listed whole.
BANNER_ITEMS = 24

def tau_axis_range(v, tau, tau_el, current=None, window=V_WINDOW, pad=clientside.TAU_PAD,
                   fill=clientside.TAU_FILL):
    """(lo, hi) of the tau axis [s], or None if nothing finite is visible.

    The current and elastic curves inside the visible ``window`` [m/s], padded by ``pad`` on the log
    axis; the ``current`` range is kept while the curves lie inside it and the padded fit spans at
    least ``fill`` of its decades (a steady axis while dragging). The browser's in-drag rescale
    (:mod:`explorer.clientside`) applies the same rule, so a release lands on the range it shows.
    """
    v = np.asarray(v, float)
    inside = (v >= window[0]) & (v <= window[1])
    y = np.concatenate([np.asarray(tau, float)[inside], np.asarray(tau_el, float)[inside]])
    y = y[np.isfinite(y) & (y > 0)]
    if y.size == 0:
        return None
    lo, hi = float(y.min()), float(y.max())
    fit = (lo / pad, hi * pad)
    if current is not None:
        c0, c1 = float(current[0]), float(current[1])
        if c0 > 0 and c0 <= lo and hi <= c1 and math.log(fit[1] / fit[0]) >= fill * math.log(c1 / c0):
            return c0, c1
    return fit


def html_pane(text: str, **kw) -> pn.pane.HTML:
    """An HTML pane with the page's stylesheet (:data:`explorer.theme.CSS`)."""
    return pn.pane.HTML(text, stylesheets=[CSS], **kw)


def card(*objects, title: str, **kw) -> pn.Card:
    """A collapsible card in the page's style (:data:`explorer.theme.CARD`, a white header); ``kw`` as
    for ``pn.Card`` (given ``styles`` are added to the card's)."""
    styles = {**CARD, **kw.pop("styles", {})}
    kw = {"margin": (6, 6), "header_background": "#ffffff", "sizing_mode": "stretch_width", **kw}
    return pn.Card(*objects, title=title, styles=styles, **kw)


class _Batch:
    """Set while :func:`apply_soon` runs: the dashboard then recomputes at once, inside the same hold."""

    active = False


def served_doc():
    """The current document if it belongs to a server session, else None (tests, notebooks)."""
    doc = pn.state.curdoc
    return doc if doc is not None and doc.session_context is not None else None


def apply_soon(fn) -> None:
    """Run ``fn`` (a state change) so that everything it causes reaches the browser as one message.

    Outside a server session ``fn`` runs at once. Inside one it runs on the next tick, once the reply
    to the browser's message has been written (:func:`explorer.transport.wait_writable`), inside one
    ``pn.io.hold()``: the URL, the typed entry and the recomputed curves then travel together
    instead of as three messages the browser handles one by one.
    """
    doc = served_doc()
    if doc is None:
        fn()
        return

    async def run():
        await transport.wait_writable(doc)
        with pn.io.hold():
            _Batch.active = True
            try:
                fn()
            finally:
                _Batch.active = False

    doc.add_next_tick_callback(run)


class LogControl:
    """Log-scale slider + typed entry + unit + tooltip + message for one state parameter.

    The slider holds ``log10(value)``; the server applies it on ``value_throttled`` (drag end),
    rounded to 3 significant figures. The text box takes any value inside the parameter's bounds;
    anything else is refused with a message under the widget and the state is left unchanged.
    """

    def __init__(self, state: DashboardState, name: str, *, lo: float | None = None, zero_is_off=False):
        self.state, self.name, self.zero_is_off = state, name, zero_is_off
        p = state.param[name]
        lo_b, hi_b = p.bounds
        lo = lo if lo is not None else lo_b
        sym, word = LABELS[name]
        unit = UNITS[name]
        self._syncing = False
        off = f"if (tick <= {math.log10(lo) + 1e-9}) {{ return 'off'; }}" if zero_is_off else ""
        fmt = CustomJSTickFormatter(code=off + "return Number(Math.pow(10, tick).toPrecision(3)).toExponential()"
                                    ".replace('e+', 'e').replace(/\\.0+e/, 'e');")
        self._lo = math.log10(lo)
        self.slider = pn.widgets.FloatSlider(
            label=f"{sym} [{unit}]", start=self._lo, end=math.log10(hi_b), step=0.01,
            value=self._to_slider(getattr(state, name)), format=fmt, width=210, margin=(2, 6),
        )
        self.text = pn.widgets.TextInput(value=format_si(getattr(state, name)), width=88, margin=(14, 2, 2, 2),
                                         label="", css_classes=[f"entry-{name}"])
        self.tip = pn.widgets.TooltipIcon(value=f"{word}. {p.doc}", margin=(16, 0, 0, 0))
        self.error = html_pane("", css_classes=["hkk-err", f"error-{name}"], margin=(0, 8), width=320, visible=False,
                           name=f"error-{name}")
        self.slider.param.watch(self._on_slider, "value_throttled")
        self.text.param.watch(self._on_text, "value")
        state.param.watch(self._on_state, name)
        self.panel = pn.Column(pn.Row(self.slider, self.text, self.tip, margin=0), self.error, margin=0)

    def _to_slider(self, x: float) -> float:
        """log10 of ``x``, clipped to the slider (0 -> the left end, "off")."""
        return self._lo if x <= 0 else max(self._lo, math.log10(x))

    def _on_slider(self, event):
        if self._syncing or event.new is None:
            return
        x = float(f"{10 ** event.new:.3g}")
        if self.zero_is_off and event.new <= self.slider.start + 1e-9:
            x = 0.0
        lo, hi = self.state.param[self.name].bounds
        x = min(max(x, lo), hi)
        self.error.visible = False
        if not math.isclose(x, getattr(self.state, self.name), rel_tol=1e-9):
            apply_soon(lambda: setattr(self.state, self.name, x))

    def _on_text(self, event):
        if self._syncing:
            return
        x, msg = parse_entry(self.state, self.name, event.new)
        if x is None:
            self.error.object = html.escape(msg)  # the typed text, shown as text
            self.error.visible = True
            return
        self.error.visible = False
        if x != getattr(self.state, self.name):
            apply_soon(lambda: setattr(self.state, self.name, x))
        else:
            self._on_state(None)

    def _on_state(self, _event):
        x = getattr(self.state, self.name)
        self._syncing = True
        try:
            pos = min(max(self._to_slider(x), self.slider.start), self.slider.end)
            # After a release the state holds the value rounded to 3 figures, within half a step of
            # where the handle was let go: echoing it would re-render the slider in the browser
            # (~50 ms measured) to move the handle by less than a step.
            if self.slider.value is None or abs(self.slider.value - pos) > 0.5 * self.slider.step:
                self.slider.value = pos
            self.text.value = format_si(x)
            self.error.visible = False
        finally:
            self._syncing = False


def bokeh_edit(method):
    """Run a method that edits Bokeh models directly inside ``pn.io.unlocked()``.

    Panel runs some widget callbacks (e.g. a TextInput's) as no-lock next-tick callbacks; editing a
    ColumnDataSource there without this fails with "_pending_writes should be non-None". Outside a
    server session it is a no-op.
    """
    @functools.wraps(method)
    def wrapper(self, *args, **kw):
        # hold(): the edits of one callback reach the browser as one combined message (one render
        # cycle there), not one message per property.
        with pn.io.hold():
            return method(self, *args, **kw)
    return wrapper


class Dashboard:
    """One session's dashboard: widgets, figures and the callbacks between them and the state."""

    def __init__(self, state: DashboardState | None = None):
        self.state = state or DashboardState()
        st = self.state
        self._last_ref = None
        self._trace_pending = False
        self._trace_job: pool.Latest | None = None  # the session's trace requests to the worker pool
        self._pending: set[str] = set()
        self._tau_fitted = False  # the tau axis starts as a placeholder: fitted on the first update
        # --- data sources (updated in place) --------------------------------------------------
        empty = {k: [] for k in ("v", "v0", "eps", "tau", "tau0", "tau_el", "tau_el0", "beta",
                                 "eps_small", "eps_large")}
        self.src = ColumnDataSource(data=dict(empty), name="curves")
        self.ref_src = ColumnDataSource(data={"v": [], "eps": [], "tau": []}, name="reference")
        self.base_src = ColumnDataSource(data={k: [] for k in ("E", "nu", "rho", "d", "D", "P", "target", "shift")},
                                         name="curve_base")
        arrow_cols = {k: [] for k in ("x0", "y0", "x1", "y1", "x1_0", "y1_0", "tau_scaled")}
        self.arrow_eps = ColumnDataSource(data=dict(arrow_cols), name="arrow_eps")
        self.arrow_tau = ColumnDataSource(data=dict(arrow_cols), name="arrow_tau")
        self.marker_src = ColumnDataSource(data={"v": [], "eps": [], "tau": []}, name="marker")
        self.trace_src = ColumnDataSource(
            data={k: [] for k in ("t", "delta", "ddelta", "F_el", "F_dis", "F_total")}, name="trace")
        self.trace_end = ColumnDataSource(data={"t": [], "y": []}, name="trace_end")
        # the trace table of the current criterion and the traced collision's beta_0, T_0 at v (sphere
        # diameter d on target): from them the browser draws the trace and the animation, after each
        # release and while a slider is dragged
        self.trace_tab = ColumnDataSource(data={"scalars": [], "nodes": []}, name="trace_table")
        # trace_on, anim_on: 1 while the trace is a table lookup and that view is shown (collapsed or
        # off screen, the browser leaves it alone)
        self.trace_base = ColumnDataSource(data={k: [] for k in ("beta", "T", "v", "d", "target", "criterion",
                                                                 "trace_on", "anim_on")}, name="trace_base")
        self._tab_criterion = None
        self._jobs: dict[str, pool.Latest] = {}  # another law's curves and point, when they integrate
        self._drawn: dict[str, tuple] = {}  # view -> the state it shows ("trace", "animation")
        # --- controls ------------------------------------------------------------------------
        self.controls = {n: LogControl(st, n) for n in ("E", "D", "d", "rho")}
        # the other laws' parameters (their slider ranges and units follow the law: explorer.law_controls)
        self.controls["eta0"] = LogControl(st, "eta0", lo=1e-12)
        self.controls["eps0"] = LogControl(st, "eps0", lo=1e-3)
        self.controls["gamma"] = LogControl(st, "gamma", lo=1e-3, zero_is_off=True)
        self.controls["v"] = LogControl(st, "v")
        self.nu = pn.widgets.FloatSlider(label="\u03bd [-]", start=0.0, end=0.49, step=0.01, value=st.nu,
                                         width=210, margin=(2, 6))
        self.nu.param.watch(lambda e: apply_soon(lambda: setattr(st, "nu", round(e.new, 4)))
                            if e.new is not None else None, "value_throttled")
        st.param.watch(lambda e: setattr(self.nu, "value", e.new), "nu")
        tnames = {k: f"{t.letter} \u00b7 {t.label.split(' (')[0]}" for k, t in physics.TARGETS.items()}
        self._tnames = tnames
        self.target = pn.widgets.RadioButtonGroup(
            options={v: k for k, v in tnames.items()}, value=st.target, orientation="vertical",
            color="primary", variant="outline", width=180, margin=(4, 6))
        self.target.link(st, value="target", bidirectional=True)
        self.target_pic = html_pane(self._target_svg(), width=110, margin=(4, 2))
        self.criterion = pn.widgets.RadioButtonGroup(
            options={"F = 0 (correct)": "force", "\u03b4 = 0 (paper)": "overlap"}, value=st.criterion,
            color="primary", variant="outline", width=300, margin=(4, 6))
        self.criterion.link(st, value="criterion", bidirectional=True)
        self.gravity = pn.widgets.Checkbox(label="gravity", value=st.gravity, margin=(6, 8),
                                          css_classes=["gravity-toggle"])
        self.gravity.link(st, value="gravity", bidirectional=True)
        self.preset = pn.widgets.Select(options={p.label: k for k, p in PRESETS.items()}, value=st.preset,
                                        width=200, margin=(4, 6), label="")
        self.preset.param.watch(self._on_preset, "value")
        st.param.watch(lambda e: setattr(self.preset, "value", e.new), "preset")
        self.reset = pn.widgets.Button(label="Reset", color="default", width=80, margin=(4, 6))
        self.reset.on_click(lambda _e: st.reset())
        self.projector = pn.widgets.Switch(value=st.projector, margin=(10, 4, 0, 4), width=40,
                                           css_classes=["projector-switch"])
        self.projector.link(st, value="projector", bidirectional=True)
        # --- texts ---------------------------------------------------------------------------
        # Messages quote what a user typed or linked: every piece of text is escaped (shown as
        # text, never as HTML); one pane, one notice per kind ("link", "compute")
        self.alert = html_pane("", visible=False, margin=(0, 10), sizing_mode="stretch_width", name="alert")
        self._notices: dict[str, str] = {}
        self.rule = html_pane("", css_classes=["hkk-rule"], sizing_mode="stretch_width", margin=(0, 12))
        self.readout = html_pane("", sizing_mode="stretch_width", margin=(4, 8))
        self.source_note = html_pane("", css_classes=["hkk-note"], width=310, margin=(0, 8))
        self.physics_notes = html_pane("", css_classes=["hkk-note"], width=310, margin=(0, 8))
        # --- figures -------------------------------------------------------------------------
        self.eps_fig = self._eps_figure()
        self.tau_fig = self._tau_figure()
        self.trace_fig = self._trace_figure()
        self.animation = Animation(None, st.target, d=st.d, link_figure=self.trace_fig, strip=False)
        # off screen, a view is neither recomputed nor sent; back in sight it updates at once
        an = self.animation
        self.viewport = Viewport({"trace": [self.trace_fig], "animation": [an.fig, an.energy_fig],
                                  "energy": [an.energy_fig]})
        an.attach_viewport(self.viewport.source)  # the browser draws only the figures on screen
        self.viewport.watch("trace", self.view_toggled)
        self.viewport.watch("animation", self.view_toggled)
        self.viewport.watch("energy", self._energy_toggled)
        self._install_clientside()
        self.trace_pane = FigurePane(self.trace_fig, margin=0, sizing_mode="stretch_width")
        self.trace_card = card(self.trace_pane, title="Fig. 1 \u2014 one collision at v", collapsed=False)
        self.trace_card.param.watch(lambda e: self.view_toggled(not e.new), "collapsed")
        # --- wiring --------------------------------------------------------------------------
        st.param.watch(lambda *_e: self._request("curves"), ["E", "nu", "rho", "D", "d", "target", "criterion",
                                                           "preset", "damping", "eta0", "eps0"])
        st.param.watch(lambda *_e: self._request("point"), ["v"])
        st.param.watch(lambda *_e: self.update_notes(), ["gamma", "gravity", "damping"])
        st.param.watch(lambda *_e: self.apply_projector(), ["projector"])
        st.param.watch(lambda *_e: setattr(self.target_pic, "object", self._target_svg()), ["target"])
        # the damping-law selector and the overlay of the other laws (they compose this dashboard)
        from .law_controls import LawControls
        from .law_overlay import LawOverlay

        self.laws = LawControls(st, self)
        self.overlay = LawOverlay(st, self)
        self.update_curves()
        self.update_notes()
        self.apply_projector()

    # ------------------------------------------------------------------ figures
    def _eps_figure(self):
        cf = figures.eps_figure(self.src, self.ref_src, self.marker_src, self.arrow_eps,
                                large_label="large v: \u03b5 \u221d v^\u22121/3",
                                marker_label="traced v (click a curve to move)")
        f, self._eps_legend = cf.fig, cf.legend
        f.add_tools(TapTool(renderers=[figures.renderer(f, "eps_curve")]))
        f.on_event(Tap, self._on_tap)
        return f

    def _tau_figure(self):
        cf = figures.tau_figure(self.src, self.ref_src, self.marker_src, self.arrow_tau, x_range=self.eps_fig.x_range)
        f, self._tau_legend = cf.fig, cf.legend
        f.on_event(Tap, self._on_tap)
        return f

    def _trace_figure(self):
        tf = figures.trace_figure(self.trace_src, self.trace_end, title="Overlap, rate and forces\n(each over its maximum)")
        self._trace_legend, self.end_span, self.end_label = tf.legend, tf.end_span, tf.end_label
        return tf.fig

    def _install_clientside(self):
        from .animation import N_FRAMES, POST, PRE

        specs = {c: clientside.trace_spec(laws.DEFAULT, c) for c in physics.CRITERIA}
        anim = {"pre": PRE, "post": POST, "n": N_FRAMES, "points": store.TRACE_POINTS, "energy_panels": ENERGY_PANELS}
        code = clientside.rescale_code(V_WINDOW) + clientside.trace_drag_code(specs, anim)
        c = self.controls
        an = self.animation
        args = {"src": self.src, "base": self.base_src, "arrows_eps": self.arrow_eps, "arrows_tau": self.arrow_tau,
                "tau_y": self.tau_fig.y_range,
                "sE": c["E"].slider, "sd": c["d"].slider, "srho": c["rho"].slider,
                **{f"sP_{n}": c[n].slider for n in clientside.LAW_SLIDERS},
                "snu": self.nu, "trace_tab": self.trace_tab, "trace_base": self.trace_base,
                "trace_src": self.trace_src, "trace_end": self.trace_end, "end_span": self.end_span,
                "trace_x": self.trace_fig.x_range, "frames": an.frames, "meta": an.meta, "sph": an.sph,
                "tsph": an.tsph, "aslider": an.slider, "viewport": self.viewport.source}
        # Panel's callback registry is keyed weakly by the widget, but each callback's args hold the
        # widgets themselves: only unwatching them (close) lets a closed session's page be freed
        self._js_callbacks = [w.jscallback(value=code, args=args) for w in (
            c["E"].slider, c["d"].slider, c["rho"].slider, self.nu, *(c[n].slider for n in clientside.LAW_SLIDERS))]
        # a release's lookup: the server sends trace_base (and the table when the criterion changes),
        # the page draws the trace and the frames from them
        release = CustomJS(args={k: args[k] for k in clientside.FOLLOW_MODELS},
                           code=clientside.trace_release_code(specs, anim))
        for src in (self.trace_base, self.trace_tab):
            src.js_on_change("data", release)

    def _target_svg(self):
        return "".join(
            f'<div style="display:flex;align-items:center;height:31.5px;opacity:{1 if k == self.state.target else 0.35}">'
            f'{target_icon(k, 40)}</div>' for k in physics.TARGETS)

    # ------------------------------------------------------------------ callbacks
    def _on_preset(self, event):
        if event.new != self.state.preset:
            self.state.apply_preset(event.new)

    def _on_tap(self, event):
        x = event.x
        if x is None or not math.isfinite(x) or x <= 0:
            return
        lo, hi = self.state.param["v"].bounds
        self.state.v = float(f"{min(max(x, lo), hi):.3g}")

    def _notice(self, kind: str, markup: str) -> None:
        """Set (or clear, with ``""``) the notice of ``kind``; ``markup`` holds only escaped text."""
        if markup:
            self._notices[kind] = markup
        else:
            self._notices.pop(kind, None)
        self.alert.object = "".join(f"<div class='hkk-alert'>{m}</div>" for m in self._notices.values())
        self.alert.visible = bool(self._notices)

    def show_link_reading(self, reading: LinkReading) -> None:
        """The link banner: each refused parameter with its value and what is valid, and the keys given
        more than once; nothing when the link was read whole. At most :data:`BANNER_ITEMS` lines
        per list, then how many more (a link can carry any number of unknown keys)."""
        def items(msgs):
            shown_ = "".join(f"<li>{html.escape(m)}</li>" for m in msgs[:BANNER_ITEMS])
            more = len(msgs) - BANNER_ITEMS
            return f"<ul>{shown_}{f'<li>and {more} more</li>' if more > 0 else ''}</ul>"

        parts = []
        if reading.refused:
            parts.append("<b>Some link parameters were refused</b> (the others apply; the page keeps its "
                         f"values for these):{items(reading.refused)}")
        if reading.notes:
            parts.append(f"<b>Repeated link parameters</b>:{items(reading.notes)}")
        self._notice("link", "".join(parts))

    def _error(self, where: str, exc: Exception, kind: str = "compute"):
        if isinstance(exc, pool.StillComputing):
            self._notice(kind, f"<b>{html.escape(str(exc))}.</b>")
            return
        self._notice(kind, f"<b>{html.escape(where)} failed; showing the last good state.</b> "
                           f"{html.escape(type(exc).__name__)}: {html.escape(str(exc))}")

    # ------------------------------------------------------------------ updates
    def _default_law(self) -> bool:
        """Is the default law (HKK) selected? It keeps its specialised path (canonical grid, trace tables)."""
        return self.state.damping == laws.DEFAULT

    def _law_kw(self) -> dict:
        """The selected law's collision as :mod:`explorer.law_store` takes it."""
        st = self.state
        return dict(damping=st.damping, criterion=st.criterion, E=st.E, nu=st.nu, rho=st.rho, d=st.d,
                    target=st.target, values=st.law_values())

    def _off_loop(self, kind: str, fn, kwargs: dict, apply, what: str) -> None:
        """``apply(fn(**kwargs))`` with ``fn`` run in the worker pool (the newest request of ``kind`` wins)."""
        job = self._jobs.get(kind)
        if job is None:
            job = self._jobs[kind] = pool.Latest(pn.state.curdoc, apply, lambda exc: self._error(what, exc),
                                                 lambda _flag: None, what)
        job.start(fn, **law_store.pool_kw(kwargs))

    def _reference_curves(self):
        st = self.state
        refp = PRESETS[st.preset].parameters()
        refp.pop("v")
        return store.curves(**refp, criterion=st.criterion)

    @bokeh_edit
    def update_curves(self):
        st = self.state
        if not self._default_law():
            self._update_law_curves()
            return
        try:
            cur_col, ref_col = st.collision(), st.reference()
            cur = store.curves(**st.physical(), criterion=st.criterion)
            ref = self._reference_curves()
            sh = store.curve_shift(ref_col, cur_col)
        except Exception as exc:  # noqa: BLE001 - any backend failure: keep the last good view
            self._error("Recomputing the curves", exc)
            return
        rule = (f"<b>Table II shift from the preset:</b> {sh.rule} "
                f"<span class='hkk-note'>(s = {format_si(sh.v_factor, 4)}, "
                f"u = {format_si(sh.tau_factor, 4)}; backend: {cur.method})</span>")
        self._show_curves(cur, ref, rule, arrows=True)

    def _update_law_curves(self):
        """Another law's curves: a lookup here, or (a flat law beyond its trace table) from the pool."""
        kw = self._law_kw()
        if served_doc() is not None and not law_store.is_lookup(**kw):
            self._off_loop("curves", law_store.curves, kw, self._show_law_curves, "Recomputing the curves")
            return
        try:
            cur = law_store.curves(**kw)
        except Exception as exc:  # noqa: BLE001 - any backend failure: keep the last good view
            self._error("Recomputing the curves", exc)
            return
        self._show_law_curves(cur)

    @bokeh_edit
    def _show_law_curves(self, cur):
        if self._default_law():  # an answer for a law no longer selected
            return
        try:
            ref = self._reference_curves()
        except Exception as exc:  # noqa: BLE001
            self._error("Recomputing the curves", exc)
            return
        self._show_curves(cur, ref, law_caption.table_ii(self.state.damping), arrows=False)

    def _show_curves(self, cur, ref, rule: str, *, arrows: bool):
        st = self.state
        self._notice("compute", "")
        self.src.data = {
            "v": cur.v, "v0": cur.v.copy(), "eps": cur.eps, "tau": cur.tau, "tau0": cur.tau.copy(),
            "tau_el": cur.tau_el, "tau_el0": cur.tau_el.copy(), "beta": cur.beta, "eps_small": cur.eps_small,
            "eps_large": cur.eps_large,
        }
        p = st.physical()
        shift = clientside.shift_exponents(st.damping)
        self.base_src.data = {**{k: [p[k]] for k in ("E", "nu", "rho", "d", "D", "target")},
                              "P": [float(getattr(st, shift["pname"])) if shift["pname"] else 0.0],
                              "shift": [clientside.shift_json(st.damping)]}
        yr = self.tau_fig.y_range
        rng = tau_axis_range(cur.v, cur.tau, cur.tau_el,
                             current=(yr.start, yr.end) if self._tau_fitted else None)
        self._tau_fitted = rng is not None
        # after a drag the browser has fitted the same range already (and told the server): a
        # float-noise difference would only re-measure the axis there
        if rng is not None and not (math.isclose(yr.start, rng[0], rel_tol=1e-9)
                                    and math.isclose(yr.end, rng[1], rel_tol=1e-9)):
            yr.update(start=rng[0], end=rng[1])
        if self._last_ref is not ref:  # the reference changes only with preset or criterion
            self.ref_src.data = {"v": ref.v, "eps": ref.eps, "tau": ref.tau}
            self._last_ref = ref
        if arrows:
            # the arrow joins equal-beta points: reference -> current, at the point nearest the window's middle
            mid = math.sqrt(V_WINDOW[0] * V_WINDOW[1])
            i = int(np.argmin(np.abs(np.log(cur.v / mid))))
            self.arrow_eps.data = {"x0": [ref.v[i]], "y0": [ref.eps[i]], "x1": [cur.v[i]], "y1": [cur.eps[i]],
                                   "x1_0": [cur.v[i]], "y1_0": [cur.eps[i]], "tau_scaled": [0]}
            self.arrow_tau.data = {"x0": [ref.v[i]], "y0": [ref.tau[i]], "x1": [cur.v[i]], "y1": [cur.tau[i]],
                                   "x1_0": [cur.v[i]], "y1_0": [cur.tau[i]], "tau_scaled": [1]}
        else:  # the preset's curve is another law's: no shift joins them
            empty = {k: [] for k in ("x0", "y0", "x1", "y1", "x1_0", "y1_0", "tau_scaled")}
            self.arrow_eps.data, self.arrow_tau.data = dict(empty), dict(empty)
        large = (f"large v: \u03b5 \u221d v^{cur.slope_large}" if cur.slope_large
                 else "large v: asymptote derived for HKK only")
        if getattr(self._eps_legend.items[3].label, "value", None) != large:  # re-renders the legend
            self._eps_legend.items[3].label = {"value": large}
        small = law_caption.small_damping_label(st.damping)
        if getattr(self._eps_legend.items[2].label, "value", None) != small:
            self._eps_legend.items[2].label = {"value": small}
        self.rule.object = rule
        p0 = PRESETS[st.preset]
        self.source_note.object = (f"<b>{p0.label}</b>: E, \u03bd, \u03c1 from {p0.source}. "
                                   f"D: {p0.D_source}. {self._default_v_text(p0)}")
        self.update_point()

    @staticmethod
    @functools.lru_cache(maxsize=8)
    def _default_v_text(p0) -> str:
        """What the preset's traced velocity shows: its eps (the backend's), and eps at 1 m/s."""
        par = p0.parameters()
        v0 = par.pop("v")
        eps0 = store.point(**par, criterion="force", v=v0).eps
        eps1 = store.point(**par, criterion="force", v=1.0).eps
        text = (f"Traced v at start: {format_html(v0, 3)} m/s, where \u03b5 = {eps0:.2f} (a visible bounce; "
                f"at 1 m/s \u03b5 = {format_html(eps1, 2)}).")
        if eps1 < 0.3:  # small, strongly damped spheres: say which lab-sized sphere bounces at 1 m/s
            d_lab = LAB_SPHERE_D
            eps_lab = store.point(**{**par, "d": d_lab}, criterion="force", v=1.0).eps
            text += (f" A lab-sized sphere of the same material (d = {format_html(d_lab * 1e3, 3)} mm) bounces "
                     f"with \u03b5 = {eps_lab:.2f} at 1 m/s.")
        return text

    @bokeh_edit
    def update_point(self):
        st = self.state
        try:
            if self._default_law():
                pt = store.point(**st.physical(), criterion=st.criterion, v=st.v)
            else:
                kw = {**self._law_kw(), "v": st.v}
                if served_doc() is not None and not law_store.is_lookup(**kw):
                    self._off_loop("point", law_store.point, kw, self._show_point, "The readout")
                    return
                pt = law_store.point(**kw)
        except Exception as exc:  # noqa: BLE001
            self._error("The readout", exc)
            return
        self._show_point(pt)

    @bokeh_edit
    def _show_point(self, pt):
        self.marker_src.data = {"v": [pt.v], "eps": [pt.eps], "tau": [pt.tau]}
        self._point = pt
        self._schedule_trace()

    def _request(self, what: str):
        """Recompute ``"curves"`` (and the point) or only the ``"point"``: at once outside a server
        session, on the next tick inside one.

        Inside a session the change arrives while the server is still answering the browser's message
        (its reply holds the socket's write lock, and Panel retries a locked write only after 10 ms);
        on the next tick the lock is free and the new curves are written at once. Several parameter
        changes in one tick (a preset, a link) give one recompute.
        """
        doc = served_doc()
        if _Batch.active or doc is None:
            (self.update_curves if what == "curves" else self.update_point)()
            return
        first = not self._pending
        self._pending.add(what)
        if first:
            doc.add_next_tick_callback(self._flush)

    async def _flush(self):
        await transport.wait_writable(pn.state.curdoc)
        pending, self._pending = self._pending, set()
        if "curves" in pending:
            self.update_curves()
        elif "point" in pending:
            self.update_point()

    def _schedule_trace(self):
        """Trace, animation and readout follow in their own message, after the curves have gone.

        In a server session the curves (a table lookup) reach the browser first and are drawn while
        the trace is looked up (or integrates); outside one (tests, notebooks) the trace is computed
        at once. Several requests before the next tick give one trace.
        """
        doc = served_doc()
        if doc is None:
            self.update_trace()
            return
        if self._trace_pending:
            return
        self._trace_pending = True
        pt = getattr(self, "_point", None)
        if pt is not None and self._trace_lookup(pt):
            # a table lookup, with the animation a few ms: in a message of its own, written once the
            # curves' message is. The browser applies and draws the curves meanwhile, instead of
            # receiving, applying and drawing five figures before any of them shows.
            doc.add_next_tick_callback(self._next_tick_trace)
        else:
            # Panel writes a callback's messages when the event loop is free again: a next-tick
            # callback would integrate before the curves leave. TRACE_DELAY_MS later they have
            # gone and the browser is painting them; on 2 shared cores, integrating the trace while
            # the browser paints delayed the curves (their p95: 142 ms at 16 ms delay, 121 ms at 40 ms,
            # 98 ms at 60 ms; the trace's own p95 stayed ~190-200 ms).
            doc.add_timeout_callback(self._deferred_trace, TRACE_DELAY_MS)

    async def _next_tick_trace(self):
        await transport.wait_writable(pn.state.curdoc)
        self._deferred_trace()

    def _deferred_trace(self):
        """The trace of a server session: a table lookup here, else an integration in the worker pool
        (:mod:`explorer.pool`): the event loop keeps serving every other session meanwhile, a newer
        request supersedes this one, and the last good trace stays shown until the new one arrives."""
        self._trace_pending = False
        st = self.state
        pt = getattr(self, "_point", None)
        lookup = pt is not None and self._trace_lookup(pt)
        if lookup or not (self.trace_shown() or self.animation_shown()):
            if self._trace_job is not None:
                self._trace_job.cancel()
            self.update_trace()  # a lookup, or nothing to compute (marks the views hidden)
            return
        if self._trace_job is None:
            self._trace_job = pool.Latest(pn.state.curdoc, lambda got: self._show_trace(*got), self._trace_failed,
                                          self._trace_busy, "The collision trace")
        # the animation's energy integrates in the same job: nothing integrates on the event loop
        if self._default_law():
            self._trace_job.start(store.trace_with_energy, **st.physical(), criterion=st.criterion, v=st.v)
        else:
            self._trace_job.start(law_store.trace_with_energy, **law_store.pool_kw(self._law_kw()), v=st.v)

    def _trace_lookup(self, pt) -> bool:
        """Is the trace at the readout point ``pt`` a trace-table lookup (the default law's)?"""
        return self._default_law() and store.trace_from_table(criterion=self.state.criterion, beta=pt.beta)

    def _trace_busy(self, flag: bool):
        self.trace_pane.loading = flag

    @bokeh_edit
    def _trace_failed(self, exc: Exception):
        self._error("The collision trace", exc, kind="trace")
        self._render_readout(None)

    def close(self):
        """The session is gone: drop pool requests still on the way (their results have no page) and
        the browser-side callbacks' registrations (they would keep the session's widgets alive)."""
        if self._trace_job is not None:
            self._trace_job.close()
        for job in self._jobs.values():
            job.close()
        self.laws.close()
        self.overlay.close()
        for cb in self._js_callbacks:
            cb.unwatch()

    def trace_shown(self) -> bool:
        """Is the Fig. 1 trace on screen (its card open, inside the browser's viewport)?"""
        card = getattr(self, "trace_card", None)
        return (card is None or not card.collapsed) and self.viewport.shown("trace")

    def animation_shown(self) -> bool:
        """Is the animation on screen (its card open, inside the browser's viewport)?"""
        card = getattr(self, "anim_card", None)
        return (card is None or not card.collapsed) and self.viewport.shown("animation")

    def view_toggled(self, shown: bool) -> None:
        """The trace or the animation was opened or came into sight (``shown``): it updates at once if
        it missed a change meanwhile; or it was collapsed or left the screen. Either way the
        browser's drag code follows exactly the views shown."""
        if shown and any(self._drawn.get(v) != self._trace_key() for v, on in
                         (("trace", self.trace_shown()), ("animation", self.animation_shown())) if on):
            self._schedule_trace()
            return
        base = self.trace_base.data
        if not base["trace_on"]:
            return
        pt = getattr(self, "_point", None)
        lookup = pt is not None and self._trace_lookup(pt)
        on = {"trace_on": [int(lookup and self.trace_shown())], "anim_on": [int(lookup and self.animation_shown())]}
        if any(base[k] != v for k, v in on.items()):
            with pn.io.hold():
                self.trace_base.data = {**base, **on}

    @bokeh_edit
    def _energy_toggled(self, shown: bool) -> None:
        self.animation.energy_shown(shown)

    def _trace_key(self) -> tuple:
        """What the trace and the animation depend on (the law, its parameters, the collision, v)."""
        st = self.state
        return repr(self._law_kw()), repr(sorted(st.physical().items())), st.v

    @bokeh_edit
    def update_trace(self):
        """Compute the trace here and show it: a table lookup, or an integration outside a server
        session (tests, notebooks)."""
        st = self.state
        if not (self.trace_shown() or self.animation_shown()):
            self._render_readout(None)  # only shown views compute; the readout keeps the table values
            base = self.trace_base.data
            if base["trace_on"] and (base["trace_on"] != [0] or base["anim_on"] != [0]):
                self.trace_base.data = {**base, "trace_on": [0], "anim_on": [0]}
            return
        try:
            if self._default_law():
                tr, energy = store.trace(**st.physical(), criterion=st.criterion, v=st.v), None
            else:  # outside a server session (a session integrates in the pool: _deferred_trace)
                tr, energy = law_store.trace_with_energy(**self._law_kw(), v=st.v)
        except Exception as exc:  # noqa: BLE001
            self._trace_failed(exc)
            return
        self._show_trace(tr, energy)

    @bokeh_edit
    def _show_trace(self, tr, energy=None):
        """Show a trace and its animation; ``energy`` (:func:`explorer.store.energy`) as computed with
        it in the worker pool, else looked up here (a table lookup in a server session)."""
        st = self.state
        if "trace" in self._notices:
            self._notice("trace", "")
        pt = getattr(self, "_point", None)
        lookup = pt is not None and self._trace_lookup(pt)
        if lookup and self._tab_criterion != st.criterion:
            self.trace_tab.data = clientside.trace_columns(laws.DEFAULT, st.criterion)
            self._tab_criterion = st.criterion
        trace_on = self.trace_shown()
        if trace_on:  # a collapsed or off-screen Fig. 1 is sent nothing (the animation may still be shown)
            if self._send_arrays(self.trace_src, lookup):
                self.trace_src.data = {"t": tr.t, "delta": tr.delta, "ddelta": tr.ddelta, "F_el": tr.F_el,
                                       "F_dis": tr.F_dis, "F_total": tr.F_total}
            self.trace_end.data = {"t": [tr.t_end], "y": [tr.delta_end_rel]}
            self.end_span.location = tr.t_end
            end_word = "F = 0" if st.criterion == "force" else "\u03b4 = 0"
            self.end_label.text = (f"end of contact ({end_word}) at t/T = {tr.t_end:.3f}\n"
                                   f"residual \u03b4/\u03b4max = {tr.delta_end_rel:.3f}")
            # a fixed range set here: an auto-range would be computed in the browser and sent back
            xr, x1 = self.trace_fig.x_range, trace_axis.end(tr.t_end)
            if xr.start == 0.0 and xr.end == x1:  # resent: a drag moves the browser's copy, unsynced
                xr.trigger("end", x1, x1)
            else:
                xr.update(start=0.0, end=x1)
            self._drawn["trace"] = self._trace_key()
        anim_on = self.animation_shown()
        if anim_on:  # a collapsed or off-screen animation computes and sends nothing
            try:
                if energy is None and pt is not None:
                    energy = store.energy(beta=pt.beta, criterion=st.criterion)
                self.animation.update(tr, st.target, d=st.d, energy=energy,
                                      send_frames=self._send_arrays(self.animation.frames, lookup))
                self._drawn["animation"] = self._trace_key()
            except ValueError as exc:
                self._error("The animation", exc)
        self.trace_base.data = {"beta": [pt.beta if pt is not None else math.nan], "T": [tr.time_unit],
                                "v": [st.v], "d": [st.d], "target": [st.target], "criterion": [st.criterion],
                                "trace_on": [int(lookup and trace_on)], "anim_on": [int(lookup and anim_on)]}
        self._render_readout(tr)

    @staticmethod
    def _send_arrays(source, lookup: bool) -> bool:
        """Does an update of ``source`` (the trace's, the frames') carry its arrays? Not for a lookup on
        a served page that has had them once: from ``trace_base`` the page draws the table's trace and
        frames itself (:func:`explorer.clientside.trace_release_code`, the same arithmetic as the
        server's to 1e-12), and a release's message is ~50 KB smaller. The first ones go with the page.
        Asked of the source's document, not of ``pn.state.curdoc``, which a timeout callback does not set."""
        doc = source.document
        return not (lookup and len(source.data["t"]) and doc is not None and doc.session_context is not None)

    def _render_readout(self, tr):
        pt = getattr(self, "_point", None)
        rows = []
        if pt is not None:
            group = ("\u03b2", "Sec. III D") if self._default_law() else ("b", f"group of {self.state.damping}")
            rows += [(group[0], pt.beta, "", group[1]), ("\u03b5", pt.eps, "", "eq. 1"),
                     ("\u03c4", pt.tau, "s", f"end: {self.state.criterion}"), ("\u03b4max", pt.delta_max, "m", "")]
        if tr is not None:
            rows += [("T", tr.time_unit, "s", "time unit"),
                     ("\u03b4 at separation", tr.delta_end, "m", "")]
        body = "".join(
            f"<tr><td>{n}</td><td class='val'>{format_html(x, 4)}</td><td class='unit'>{u}</td>"
            f"<td class='unit'>{w}</td></tr>" for n, x, u, w in rows)
        v = format_si(self.state.v)
        self.readout.object = (f"<div style='font-weight:600;margin-bottom:4px'>At v = {v} m/s</div>"
                               f"<table class='hkk-readout'>{body}</table>")

    @bokeh_edit
    def update_notes(self):
        st = self.state
        notes = []
        if st.gamma == 0:
            notes.append("Cohesion is <b>not active</b> (\u03b3 = 0).")
        else:
            notes.append(f"Cohesion is <b>on</b> (\u03b3 = {format_si(st.gamma)} J/m\u00b2): see the cohesion view "
                         "(Fig. 6) below; the curves above are without cohesion.")
        if st.gravity:
            notes.append("Gravity is <b>on</b>: see the ball-drop view (Fig. 5a, sphere on a plane) below; "
                         "the curves above are without gravity.")
        if not self._default_law():
            notes.append(f"The cohesion view, the size map and the downloads use "
                         f"{html.escape(laws.get(laws.DEFAULT).label)} with D; the curves and the trace use "
                         f"{html.escape(st.law.label)}.")
        self.physics_notes.object = "<br>".join(notes)

    @bokeh_edit
    def apply_projector(self):
        """Projector mode: large type, thick lines, high-contrast colours, no toolbars or side notes."""
        big = self.state.projector
        k = 1 if big else 0
        self.source_note.visible = self.physics_notes.visible = not big
        an = self.animation
        an.fig.title.text_font_size = "16pt" if big else "11pt"
        an.fig.xaxis.axis_label_text_font_size = "14pt" if big else "10pt"
        an.fig.xaxis.major_label_text_font_size = "13pt" if big else "9.5pt"
        an.clock_text.glyph.text_font_size = "16pt" if big else "11pt"
        an.values_label.text_font_size = "14pt" if big else "10pt"
        # fixed-width buttons: wide enough for their labels (the speed group's 5 need ~275 px) and for
        # the projector's larger type
        for w, (small_w, big_w) in ((an.play, (96, 130)), (an.back, (70, 100)), (an.fwd, (70, 100)),
                                    (an.speed, (285, 360)), (an.loop, (60, 90))):
            w.width = big_w if big else small_w
        for name in ("anim_sphere", "anim_target_sphere", "anim_target_box", "anim_ghost", "anim_residual"):
            name += "_glyph"
            figures.renderer(an.fig, name).glyph.line_width = 3 if big else 1.5
        figures.renderer(self.trace_fig, "anim_cursor_line").glyph.line_width = 4 if big else 2
        for f in (self.eps_fig, self.tau_fig, self.trace_fig):
            f.toolbar_location = None if big else ("below" if f is self.trace_fig else "above")
            figures.dress(f, big)
            for r in f.renderers:
                glyph = getattr(r, "glyph", None)
                if glyph is None or not hasattr(glyph, "line_width"):
                    continue
                name = r.name or ""
                key = {"eps_curve": "current", "tau_curve": "current", "eps_reference": "reference",
                       "tau_reference": "reference", "tau_elastic": "elastic", "eps_small_guide": "guide",
                       "eps_large_guide": "guide"}.get(name, name.replace("trace_", ""))
                if key in COLORS and hasattr(glyph, "line_color"):
                    glyph.line_color = COLORS[key][k]
        self.end_label.text_font_size = TEXT_SIZES["legend"][k]
        for name, w in (("current", 5 if big else 3),):
            for f, rn in ((self.eps_fig, "eps_curve"), (self.tau_fig, "tau_curve")):
                figures.renderer(f, rn).glyph.line_width = w
        for key in ("delta", "ddelta", "F_total", "F_el", "F_dis"):
            figures.renderer(self.trace_fig, f"trace_{key}").glyph.line_width = 4.5 if big else 2.5
        for rn, f in (("eps_reference", self.eps_fig), ("tau_reference", self.tau_fig)):
            figures.renderer(f, rn).glyph.update(line_alpha=0.6 if big else 0.45, line_width=REF_WIDTH[k])

