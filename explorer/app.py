"""The served dashboard: ``create_app()`` builds one session's page.

Run with ``explorer serve`` or ``panel serve explorer/app.py``. The layout is responsive CSS flexbox
(:mod:`explorer.layout`): no Panel template, no CDN stylesheet, no web font.
"""

from __future__ import annotations

import sys
from pathlib import Path

import panel as pn

if not __package__:  # `panel serve explorer/app.py` runs this file as a script, outside its package
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from physics import laws  # noqa: E402

from explorer.dem_card import DemCard  # noqa: E402
from explorer.figure_pane import FigurePane  # noqa: E402
from explorer.downloads import DataDownloads  # noqa: E402
from explorer.physics_views import CohesionView, GravityView  # noqa: E402
from explorer.size_map import SizeMap  # noqa: E402
from explorer.links import bind_location  # noqa: E402
from explorer.memory import session_closed, session_opened, settle  # noqa: E402
from explorer.state import DashboardState  # noqa: E402
from explorer.tour import TourPanel, apply_step  # noqa: E402
from explorer.transport import configure as configure_transport  # noqa: E402
from explorer.layout import MAIN_BASIS, PLOT_BASIS, SECTION_WIDTH, SIDEBAR_BASIS, flex_item, served_template  # noqa: E402
from explorer.theme import CARD, CSS, INK, PAGE_STYLE, PROJECTOR_PAGE_STYLE, RULE  # noqa: E402
from explorer.views import Dashboard, card, html_pane  # noqa: E402

__all__ = ["create_app", "close_page", "warm_up", "HELP"]

HELP = """
<div style="line-height:1.45">
<p><b>The model.</b> A sphere hits a target (Table I). The contact pushes back with the Hertz force
(eq. 2) and dissipates energy with the Kuwabara&ndash;Kono force D&radic;(r<sub>eff</sub>&delta;)&nbsp;d&delta;/dt
(eq. 5): together the HKK model (eq. 7).</p>
<p><b>&epsilon;(v)</b>, the restitution coefficient (eq. 1), is rebound speed over impact speed. Without
gravity or cohesion it depends on one number only, &beta; = c k<sup>&minus;3/5</sup> v<sup>1/5</sup>
(Sec. III D). So changing E, D, d, &rho; or the target only <i>slides</i> the curve along v: Table II.
The arrow and the sentence above the plots give that shift exactly. The grey curve is the preset.</p>
<p><b>Asymptotes.</b> Small v: 1&minus;&epsilon; &asymp; C<sub>1</sub>&beta; &prop; v<sup>1/5</sup>.
Large v: &epsilon; &prop; v<sup>&minus;1/3</sup> when the collision ends at zero force (the correct
criterion, Sec. III C), &prop; v<sup>&minus;1</sup> when it ends at zero overlap (the paper's incorrect one).</p>
<p><b>&tau;(v)</b>, the collision time; the dashed line is the elastic time of eq. 4 (&prop; v<sup>&minus;1/5</sup>).</p>
<p><b>Fig. 1</b> follows one collision at the traced v (pink dot; click a curve to move it): overlap
&delta;, its rate and the forces, each divided by its maximum, against t/T with
T = k<sup>&minus;2/5</sup>v<sup>&minus;1/5</sup>. With the force criterion the sphere leaves while still
deformed: the residual overlap.</p>
<p><b>Links.</b> The address bar holds every parameter (SI units): copy it to share this view.</p>
</div>
"""

def create_app(state: DashboardState | None = None) -> pn.viewable.Viewable:
    """Build the dashboard for one session (state synced with the URL when served)."""
    pn.extension(notifications=False)
    if pn.state.curdoc is not None and pn.state.curdoc.session_context is not None:
        pn.state.curdoc.template = served_template()  # the viewport tag
    state = state or DashboardState()
    holder: list = []
    readings: list = []

    def on_reading(reading):
        readings[:] = [reading]
        if holder:
            _url_error(holder[0], reading)

    given = set()
    if pn.state.location is not None:
        given = set(bind_location(state, pn.state.location, on_reading).values)
    if state.tour:  # ?tour=fig3 opens that step; parameters also in the link win over the step's
        apply_step(state, state.tour, keep=given - {"tour"})
    dash = Dashboard(state)
    holder.append(dash)
    law = state.law
    if "damping" in given and not given & set(law.param_names) and state.damping != laws.DEFAULT:
        # a link naming a law but not its parameter: calibrated to the preset's eps at the traced point
        dash.laws.switch(state.damping, source=(laws.DEFAULT, {"D": state.D}))
    if readings:
        _url_error(dash, readings[0])
    c = dash.controls
    header = pn.FlexBox(
        html_pane("<p class='hkk-title'>Viscoelastic sphere collisions &mdash; the HKK model</p>"
              "<p class='hkk-sub'>Antypov, Elliott &amp; Hancock, Phys. Rev. E 84, 021303 (2011) &middot; "
              "SI units throughout</p>", sizing_mode="stretch_width", styles=flex_item(300, 1)),
        pn.Row(html_pane("<span style='line-height:38px;white-space:nowrap'>projector mode</span>", margin=(0, 4)),
               dash.projector, margin=(6, 12)),
        flex_wrap="wrap", align_items="center", justify_content="space-between",
        styles={"background": "#ffffff", "border-bottom": "1px solid #d9dee3"}, sizing_mode="stretch_width",
        margin=0,
    )

    def section(title, *items):
        head = html_pane(f"<div style='font-weight:650;color:{INK};margin-top:6px;border-bottom:1px solid {RULE}'>"
                     f"{title}</div>", width=SECTION_WIDTH - 10, margin=(6, 8, 2, 8))
        return pn.Column(head, *items, width=SECTION_WIDTH, margin=0)

    sections = pn.FlexBox(
        section("Preset", pn.Row(dash.preset, dash.reset, margin=0), dash.source_note),
        section("Material", c["E"].panel, c["rho"].panel,
                pn.Row(dash.nu, pn.widgets.TooltipIcon(value=state.param.nu.doc, margin=(16, 0, 0, 0)), margin=0)),
        section("Damping law (the dissipative force)", dash.laws.panel, dash.overlay.toggle),
        section("Size and target (Table I)", c["d"].panel, pn.Row(dash.target, dash.target_pic, margin=0)),
        section("End of collision (Sec. III C)", dash.criterion),
        section("Gravity and cohesion", dash.gravity, c["gamma"].panel, dash.physics_notes),
        section("Traced collision", c["v"].panel),
        flex_wrap="wrap", align_items="flex-start", sizing_mode="stretch_width", margin=0,
    )
    # collapsible: on a projector the plots get the screen; the controls are one click away
    controls = card(sections, title="Controls", collapsed=bool(state.projector), styles={
        "padding": "4px 4px 10px 4px", **flex_item(SIDEBAR_BASIS, 1, 0)}, margin=(8, 6), css_classes=["hkk-controls"])
    plots = pn.FlexBox(FigurePane(dash.eps_fig, margin=0, sizing_mode="stretch_width"),
                       FigurePane(dash.tau_fig, margin=0, sizing_mode="stretch_width"),
                       flex_wrap="wrap", styles=CARD, margin=(6, 6), sizing_mode="stretch_width")
    readout = pn.Column(html_pane(f"<div style='font-weight:650;color:{INK}'>Readout</div>", margin=(4, 8)),
                        dash.readout, styles={**CARD, "flex": "1 1 360px"}, margin=(6, 6),  # never narrower than its table
                        sizing_mode="stretch_width")
    help_card = card(html_pane(HELP, sizing_mode="stretch_width"), title="What am I seeing?", collapsed=True)
    tour = TourPanel(state)
    anim_card = card(FigurePane(dash.animation.layout, margin=0, sizing_mode="stretch_width"),
                     title="Animation — the traced collision (space: play/pause, ← →: step)")
    dash.anim_card = anim_card  # collapsed, the animation is not updated; opened, it catches up
    anim_card.param.watch(lambda e: dash.view_toggled(not e.new), "collapsed")
    gravity_view, cohesion_view = GravityView(state), CohesionView(state)  # shown only when switched on
    downloads, dem_card = DataDownloads(state), DemCard(state)  # compute on click / while open
    size_map = SizeMap(state)
    tour_row = pn.Row(tour.panel, styles=CARD, margin=(8, 6), sizing_mode="stretch_width")
    rule_row = pn.Row(dash.rule, styles=CARD, margin=(8, 6), sizing_mode="stretch_width")
    dash.trace_card.styles = {**dash.trace_card.styles, **flex_item(PLOT_BASIS, 2, 1)}
    trace_row = pn.FlexBox(dash.trace_card, readout, flex_wrap="wrap", align_items="flex-start", margin=0,
                           sizing_mode="stretch_width")
    main = pn.Column(margin=0, sizing_mode="stretch_width", styles=flex_item(MAIN_BASIS, 100, 1))
    body = pn.FlexBox(controls, main, flex_wrap="wrap", align_items="flex-start", margin=0,
                      sizing_mode="stretch_width")
    root = pn.Column(header, body, styles=dict(PAGE_STYLE), stylesheets=[CSS], sizing_mode="stretch_width",
                     margin=0)

    def projector(_=None):
        big = state.projector
        root.styles = dict(PROJECTOR_PAGE_STYLE if big else PAGE_STYLE)
        help_card.visible = not big
        # projector: the curves first (on the first screen of a 1024 x 768 projector), the tour below them
        first = [plots, rule_row, tour_row] if big else [tour_row, rule_row, plots]
        main.objects = [dash.alert, *first, dash.overlay.panel, gravity_view.slot, cohesion_view.slot, trace_row, anim_card,
                        size_map.panel, downloads.panel, dem_card.panel, help_card]

    state.param.watch(projector, "projector")
    projector()
    root.dashboard = dash  # for tests and the screenshot command
    root.tour = tour
    root.gravity_view, root.cohesion_view = gravity_view, cohesion_view
    root.downloads, root.dem_card, root.size_map = downloads, dem_card, size_map
    if pn.state.curdoc is not None and pn.state.curdoc.session_context is not None:
        def destroyed(_ctx):
            close_page(root)
            session_closed()  # the session's models are freed, and their memory returned, once it is gone

        session_opened()
        pn.state.on_session_destroyed(destroyed)
    return root


def close_page(root: pn.viewable.Viewable) -> None:
    """A page from :func:`create_app` is done with: its pool requests still on the way are dropped
    and its browser-side callbacks unregistered (they would keep its widgets alive)."""
    for view in (root.dashboard, root.gravity_view, root.cohesion_view):
        view.close()


def warm_up() -> None:
    """Build, serialise and drop one page, then :func:`explorer.memory.settle`: called by a serving
    process before it accepts its first session.

    What the first page loads (the modules a page imports, the tables and caches pages share) is
    loaded here, so the process's idle memory is that of a server ready to serve, and settling it
    moves all of it out of the cyclic collector's way for the life of the process.
    """
    from bokeh.document import Document
    from panel.io.state import set_curdoc, state

    doc = Document()
    with set_curdoc(doc):
        root = create_app()
        model = root.get_root(doc)
        doc.add_root(model)
    doc.to_json()  # what a session's first message serialises
    close_page(root)
    # what Panel and Bokeh do for a destroyed session: the page's models and its entry among the live
    # views and locations go, and the models leave the document (Panel's per-document caches hold
    # models, which would otherwise keep the document, and through it the page)
    root._cleanup(model)
    state._views.pop(model.ref["id"], None)
    state._locations.pop(doc, None)
    doc.clear()
    del root, doc, model
    settle()


def _url_error(dash, reading):
    """The link banner: each refused parameter named with its value (as text) and what is valid."""
    dash.show_link_reading(reading)


if __name__.startswith("bokeh"):  # served by `panel serve explorer/app.py`: this process serves the page
    configure_transport()  # TCP_NODELAY, no 50 ms change debounce: see explorer.transport
    create_app().servable(title="HKK collision explorer")
