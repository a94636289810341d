"""A guided tour of the paper: one step per figure and table (Figs. 1-6, Tables I-III).

Each :class:`TourStep` sets the dashboard to the paper's parameters, says in plain words what the
figure shows, puts the paper's printed values next to the explorer's, and suggests what to try next
(with a button that makes that change). Steps are addressable by URL: ``?tour=fig3``.

The printed-vs-explorer rows come from the reproduction report, :func:`physics.reproduce.run`
(its rows carry ``claim, source, paper, project, status``; :func:`comparison`). Settings that are not typed into the paper
but follow from it (the impact velocity of Fig. 1's ``eps = 0.5`` collision, the diameter whose
100 d drop gives Table III's ``eps = 0.7``) are computed from the physics API when first asked for.
"""

from __future__ import annotations

import functools
import html
import math
from dataclasses import dataclass, field

from .presets import DEFAULT_PRESET, PRESETS
from .theme import CSS, MUTED

__all__ = ["TourStep", "STEP_KEYS", "step", "steps", "apply_step", "comparison", "comparison_html", "TourPanel"]

#: Step keys in the paper's order (Table I comes before Fig. 1 in Sec. III).
STEP_KEYS = ("table1", "fig1", "fig2", "fig3", "table2", "fig4", "fig5", "table3", "fig6")
#: Standard gravity [m/s^2] for ``v = sqrt(2 g H)`` (the value :mod:`physics.gravity` uses).
G = 9.80665
#: Sphere of the tablet's curvature radius R = 5.26 mm (Sec. IV A): d = 2R [m].
TABLET_D = 2 * 5.26e-3
#: Sphere diameter of the tour's Fig. 1 collision [m] (see :func:`_fig1_velocity`).
FIG1_D = 1e-3


@dataclass(frozen=True)
class TourStep:
    """One stop of the tour.

    Attributes
    ----------
    key : str
        URL name (``?tour=<key>``).
    title : str
        Figure or table and what it is about.
    caption : str
        The figure's message in plain words (HTML).
    settings : dict
        Dashboard state for this step (SI units; keys of :class:`explorer.state.DashboardState`).
    claims : tuple of str
        Names of the matching rows of :mod:`physics.reproduce`.
    try_text : str
        What to try next (HTML).
    try_settings : dict
        The change the "Try it" button makes.
    """

    key: str
    title: str
    caption: str
    settings: dict
    claims: tuple
    try_text: str
    try_settings: dict = field(default_factory=dict)


def _mcc(**over) -> dict:
    p = PRESETS[DEFAULT_PRESET].parameters()
    p.update(preset=DEFAULT_PRESET, gamma=0.0, gravity=False, criterion="force")
    p.update(over)
    return p


def _sig(x: float, n: int = 3) -> float:
    return float(f"{x:.{n}g}")


@functools.lru_cache(maxsize=1)
def _fig1_velocity() -> float:
    """Impact velocity [m/s] of two free MCC spheres of d = :data:`FIG1_D` with eps = 0.5 (force criterion).

    ``eps`` depends on ``beta = c k^(-3/5) v^(1/5)`` only (Sec. III D): ``v = (beta_0.5 / beta(1 m/s))^5``.
    Fig. 1 is a generic sample collision; for 100 um spheres eps = 0.5 needs v = 3.8e-7 m/s, below the
    dashboard's range, so the tour uses 1 mm spheres (Table II: d x 10 moves the curve right by 1e5).
    """
    import physics
    from physics.experiment import beta_of_eps
    from physics.reduced import beta

    p = _mcc(d=FIG1_D)
    geom = physics.target_geometry("free-sphere", E=p["E"], nu=p["nu"], rho=p["rho"], d=p["d"])
    return _sig((beta_of_eps(0.5) / float(beta(geom, p["D"], 1.0))) ** 5)


@functools.lru_cache(maxsize=1)
def _table3_drop() -> tuple[float, float]:
    """``(d, v)``: the MCC sphere whose drop from H = 100 d onto a plane gives eps = 0.7 (Table III input).

    With ``v = sqrt(2 g 100 d)`` and ``beta ~ d^-1 v^(1/5)`` (Table II), ``beta ~ d^(-9/10)``.
    """
    import physics
    from physics.experiment import beta_of_eps
    from physics.reduced import beta

    p = _mcc()
    d0 = 1e-3
    geom = physics.target_geometry("plane", E=p["E"], nu=p["nu"], rho=p["rho"], d=d0)
    b0 = float(beta(geom, p["D"], math.sqrt(2 * G * 100 * d0)))
    d = _sig(d0 * (b0 / beta_of_eps(0.7)) ** (1 / 0.9))
    return d, _sig(math.sqrt(2 * G * 100 * d))


def _build(key: str) -> TourStep:
    if key == "table1":
        return TourStep(key, "Table I \u2014 four kinds of collision",
                        "The same sphere can hit a <b>fixed sphere</b> (A), a <b>plane</b> (B), a <b>free sphere</b> "
                        "(C) or the flat face of a <b>free cylinder</b> (D). Only the effective mass and radius "
                        "change, and with them the paper's E* and D*. Watch the animation: for fixed targets only "
                        "the sphere moves; for free ones both move about their common centre of mass.",
                        _mcc(target="fixed-sphere"), ("table1-A", "table1-B", "table1-C", "table1-D"),
                        "Now switch the target to <b>D \u00b7 free cylinder</b>: the \u03b5(v) curve slides left "
                        "(D dissipates most, A least).", {"target": "free-cylinder"})
    if key == "fig1":
        v = _fig1_velocity()
        return TourStep(key, "Fig. 1 \u2014 one collision in time",
                        f"Two free 1 mm MCC spheres at v = {v:g} m/s, where half the speed comes back "
                        f"(\u03b5 = 0.5). The overlap rises and falls lopsided; the total force turns from push to "
                        f"pull <i>before</i> the overlap is gone, so the spheres fly apart still deformed: the "
                        f"residual deformation (hatched in the animation).",
                        _mcc(d=FIG1_D, v=v), ("fig1-end",),
                        "Now switch the end of the collision to <b>\u03b4 = 0 (paper)</b>: the contact lasts "
                        "longer, the pull slows the sphere and \u03b5 drops.", {"criterion": "overlap"})
    if key == "fig2":
        return TourStep(key, "Fig. 2 \u2014 restitution coefficient \u03b5(v)",
                        "Faster impacts lose a larger share of their energy: \u03b5 falls with v. At large v it "
                        "falls as v<sup>\u22121/3</sup> when the collision ends at zero force (correct) and as "
                        "v<sup>\u22121</sup> if it is held until zero overlap (the paper's incorrect criterion).",
                        _mcc(), ("fig2-force-slope", "fig2-overlap-slope"),
                        "Now switch the end criterion to <b>\u03b4 = 0</b> and watch the right end of the curve "
                        "steepen.", {"criterion": "overlap"})
    if key == "fig3":
        return TourStep(key, "Fig. 3 \u2014 collision time \u03c4(v)",
                        "The contact gets shorter as the impact gets faster, as v<sup>\u22121/5</sup> at low v "
                        "(the elastic time of eq. 4, dashed). A stiffer material collides faster: making E ten "
                        "times larger moves the whole curve down by 10 and right by 1000 (Table II).",
                        _mcc(), ("fig3-slope", "fig3-asymptote", "fig3-E10"),
                        "Now make <b>E ten times larger</b> (6e10 Pa): \u03c4(v) moves down by 10 and right by "
                        "1000.", {"E": 6e10})
    if key == "table2":
        return TourStep(key, "Table II \u2014 change a parameter, slide the curve",
                        "Without gravity or cohesion \u03b5 depends on one number, \u03b2 \u221d v<sup>1/5</sup>. "
                        "Changing E, D, d or \u03c1 never changes the shape of \u03b5(v) or \u03c4(v), it only "
                        "slides them: E \u00d7\u03b1 right by \u03b1\u00b3, D \u00d7\u03b1 left by "
                        "\u03b1\u2075, d \u00d7\u03b1 right by \u03b1\u2075, \u03c1 \u00d7\u03b1 right by "
                        "\u03b1\u00b2.", _mcc(), ("table2-E", "table2-D", "table2-d", "table2-rho", "left-shift-2"),
                        "Now <b>double the diameter</b> (d = 2e-4 m): the curves move right by 2\u2075 = 32.",
                        {"d": 2e-4})
    if key == "fig4":
        return TourStep(key, "Fig. 4 \u2014 from a tablet drop to free spheres",
                        "A 1 cm MCC tablet dropped 1 m hits at 4.43 m/s. Treated as a sphere of the same "
                        "curvature (d = 10.52 mm) hitting a plane, the fitted model gives its \u03b5; two free "
                        "spheres of that size would rebound less: their curve is the plane's moved left by 2.",
                        _mcc(target="plane", d=TABLET_D, v=4.43),
                        ("sphere-mass", "density-shift", "v-drop", "eps-0.612", "eps-0.574", "type-D-6pct"),
                        "Now switch the target to <b>C \u00b7 free sphere</b>: read \u03b5 at 4.43 m/s in the "
                        "readout.", {"target": "free-sphere"})
    if key == "fig5":
        v = _sig(math.sqrt(2 * G * 100 * 1e-4))
        return TourStep(key, "Fig. 5 \u2014 small spheres dropped onto a plane",
                        f"A 0.1 mm MCC sphere dropped from 100 diameters (v = {v:g} m/s). Smaller spheres lose "
                        f"far more of their energy; with gravity they soon stop bouncing. Without gravity the "
                        f"curves for 1 cm, 1 mm and 0.1 mm are the same curve shifted by five decades in v. "
                        f"(The dashboard's curves are without gravity.)",
                        _mcc(target="plane", d=1e-4, v=v, gravity=True),
                        ("fig5a-rebounds", "fig5a-eps", "fig5b-shift"),
                        "Now make the sphere <b>ten times larger</b> (d = 1e-3 m): the curve moves right by "
                        "10\u2075.", {"d": 1e-3})
    if key == "table3":
        d, v = _table3_drop()
        return TourStep(key, "Table III \u2014 the same drop, 100 times smaller",
                        f"An MCC sphere of d = {d:g} m dropped from 100 d onto a plane (v = {v:g} m/s) rebounds "
                        f"with \u03b5 \u2248 0.7. Shrink it by 100 and drop it from 100 of its new diameters: the "
                        f"table says \u03b5 falls to about 0.008, for any material.",
                        _mcc(target="plane", d=d, v=v), tuple(f"table3-{e}" for e in (0.5, 0.6, 0.7, 0.8, 0.9)),
                        f"Now divide <b>d by 100</b> and <b>v by 10</b> (H = 100 d): read \u03b5 in the readout.",
                        {"d": _sig(d / 100), "v": _sig(v / 10)})
    if key == "fig6":
        return TourStep(key, "Fig. 6 \u2014 sticky spheres",
                        "With cohesion (surface energy \u03b3) the best possible \u03b5 falls as \u03b3 grows, "
                        "and small spheres can be captured at every speed: damping takes so much energy that weak "
                        "adhesion holds them. 300 \u00b5m MCC spheres with \u03b3 = 70 mJ/m\u00b2 (MCC's measured "
                        "value) are in that regime. (The dashboard's curves are without cohesion.)",
                        _mcc(d=3e-4, gamma=0.07), ("fig6-gamma", "fig6-diameter", "jkr-0.63"),
                        "Now make the sphere <b>larger</b> (d = 1e-3 m) and compare \u03b5 in the readout.",
                        {"d": 1e-3})
    raise ValueError(f"tour = {key!r} is not valid; valid values: {', '.join(STEP_KEYS)}")


@functools.lru_cache(maxsize=None)
def step(key: str) -> TourStep:
    """The tour step ``key`` (one of :data:`STEP_KEYS`); built on first use."""
    return _build(key)


def steps() -> tuple[TourStep, ...]:
    return tuple(step(k) for k in STEP_KEYS)


def apply_step(state, key: str, *, keep=()) -> None:
    """Set ``state`` to step ``key``'s parameters, except those named in ``keep`` (e.g. explicit URL values)."""
    s = step(key)
    values = {k: v for k, v in s.settings.items() if k not in set(keep)}
    if "preset" in values:
        state.preset = values.pop("preset")
    state.param.update(**values)


def _fmt(x, unit: str = "") -> str:
    if isinstance(x, str):
        return x
    if x is None or not math.isfinite(float(x)):
        return "\u2014"
    x = float(x)
    txt = f"{x:.4g}" if 1e-3 <= abs(x) < 1e5 or x == 0 else f"{x:.3e}"
    return txt + (f" {unit}" if unit else "")


@functools.lru_cache(maxsize=None)
def comparison(key: str) -> tuple[dict, ...]:
    """Printed vs explorer rows of step ``key``: dicts with ``claim, source, paper, project, status``.

    From :func:`physics.reproduce.run` (``paper`` as printed, ``project`` with its unit).
    """
    from physics import reproduce

    s = step(key)
    known = set(reproduce.claim_names())
    out = []
    for r in reproduce.run([n for n in s.claims if n in known]):
        d = r.to_dict()
        paper = _fmt(r.paper_text) + (f" {r.unit}" if r.unit and not isinstance(d["paper"], str) else "")
        out.append({"claim": d["claim"], "source": d["source"], "paper": paper,
                    "project": _fmt(d["project"], r.unit), "status": d["status"]})
    return tuple(out)


_STATUS_STYLE = {"reproduced": ("#006b4d", "\u2713 reproduced"), "differs-explained": ("#a86f00", "\u2248 explained"),
                 "differs-unexplained": ("#b00020", "\u2717 differs")}


def comparison_html(rows) -> str:
    """The rows as a small HTML table (paper | explorer | status)."""
    if not rows:
        return ""
    body = []
    for r in rows:
        col, word = _STATUS_STYLE.get(r["status"], (MUTED, html.escape(r["status"])))
        body.append(f"<tr><td>{html.escape(r['claim'])}<br><span class='hkk-note'>{html.escape(r['source'])}"
                    f"</span></td><td class='val'>{html.escape(r['paper'])}</td>"
                    f"<td class='val'>{html.escape(r['project'])}</td>"
                    f"<td style='color:{col};font-weight:600;white-space:nowrap'>{word}</td></tr>")
    return ("<table class='hkk-readout hkk-tour-table'><tr><th align='left'>claim</th><th>paper</th>"
            "<th>explorer</th><th>status</th></tr>" + "".join(body) + "</table>")


class TourPanel:
    """The tour's card: step selector, previous/next, caption, printed vs explorer, what to try next.

    Writes only ``state.tour`` and, through :func:`apply_step` and the "Try it" button, the step's
    parameters. The previous/next buttons carry the CSS classes ``tour-prev``/``tour-next`` (the
    keyboard's ``p``/``n`` click them, :mod:`explorer.animation`).
    """

    def __init__(self, state):
        import panel as pn

        self.state = state
        opts = {"\u2014 choose a step \u2014": ""}
        opts.update({_short(k): k for k in STEP_KEYS})
        self.select = pn.widgets.Select(options=opts, value=state.tour, width=250, margin=(4, 6))
        self.select.link(state, value="tour", bidirectional=True)
        # no fixed widths: the buttons take their label's width at any font size (projector mode)
        self.prev = pn.widgets.Button(label="\u25c0 previous (p)", width=None, margin=(4, 4), css_classes=["tour-prev"])
        self.next = pn.widgets.Button(label="next (n) \u25b6", width=None, margin=(4, 4), color="primary",
                                      css_classes=["tour-next"])
        self.prev.on_click(lambda _e: self.move(-1))
        self.next.on_click(lambda _e: self.move(+1))
        self.try_it = pn.widgets.Button(label="Try it", width=None, margin=(4, 8), color="success",
                                        css_classes=["tour-try"])
        self.try_it.on_click(lambda _e: self.try_next())
        kw = dict(stylesheets=[CSS])
        self.title = pn.pane.HTML("", margin=(4, 8), sizing_mode="stretch_width", css_classes=["tour-title"], **kw)
        # flex rows that wrap: side by side on a wide screen, stacked on a phone
        grow = {"flex": "1 1 300px", "min-width": "0"}
        self.caption = pn.pane.HTML("", margin=(0, 8), sizing_mode="stretch_width", css_classes=["tour-caption"], **kw)
        self.table = pn.pane.HTML("", margin=(0, 8), sizing_mode="stretch_width", styles=grow,
                                  css_classes=["tour-table"], **kw)
        self.try_text = pn.pane.HTML("", margin=(4, 8), sizing_mode="stretch_width", styles=grow,
                                     css_classes=["tour-try-text"], **kw)
        self.body = pn.FlexBox(
            pn.Column(self.caption, pn.FlexBox(self.try_text, self.try_it, margin=0, align_items="center"),
                      margin=0, sizing_mode="stretch_width", styles=grow),
            self.table, margin=0, flex_wrap="wrap", sizing_mode="stretch_width")
        self.title.styles = grow
        self.panel = pn.Column(pn.FlexBox(self.title, self.select, self.prev, self.next, margin=0, flex_wrap="wrap",
                                          align_items="center", sizing_mode="stretch_width"),
                               self.body, margin=0, sizing_mode="stretch_width")
        state.param.watch(self._on_tour, "tour")
        self.render()

    def move(self, k: int) -> None:
        keys = STEP_KEYS
        cur = self.state.tour
        i = keys.index(cur) if cur in keys else (-1 if k > 0 else len(keys))
        self.state.tour = keys[(i + k) % len(keys)]

    def try_next(self) -> None:
        if self.state.tour:
            self.state.param.update(**step(self.state.tour).try_settings)

    def _on_tour(self, event):
        if event.new:
            apply_step(self.state, event.new)
        self.render()

    def render(self) -> None:
        key = self.state.tour
        self.body.visible = bool(key)
        if not key:
            self.title.object = ("<b>Guided tour</b> <span class='hkk-note'>one step per figure and table of the "
                                 "paper; keys n / p</span>")
            return
        s = step(key)
        n = STEP_KEYS.index(key) + 1
        self.title.object = (f"<b>Tour {n}/{len(STEP_KEYS)}: {html.escape(s.title)}</b> "
                             f"<span class='hkk-note'>link: ?tour={key}</span>")
        self.caption.object = f"<div style='line-height:1.45'>{s.caption}</div>"
        self.try_text.object = f"<div style='line-height:1.4'><b>Try next:</b> {s.try_text}</div>"
        try:
            self.table.object = comparison_html(comparison(key))
        except Exception as exc:  # noqa: BLE001 - the report failing must not break the tour
            self.table.object = f"<span class='hkk-err'>Comparison unavailable: {html.escape(str(exc))}</span>"


def _short(key: str) -> str:
    kind, num = ("Table", key[5:]) if key.startswith("table") else ("Fig.", key[3:])
    roman = {"1": "I", "2": "II", "3": "III"}
    return f"{kind} {roman[num] if kind == 'Table' else num}"
