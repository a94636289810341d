"""The traced collision as an animation: the bodies of Table I drawn to scale, the overlap magnified.

Everything per frame runs in the browser (``CustomJS`` driven by ``requestAnimationFrame`` over the
embedded frame arrays); the server only replaces the frames when the traced collision changes. The
same objects work in the served dashboard and in a static page: :func:`build_animation` returns a
pure Bokeh layout.

What is drawn
-------------
The bodies are the undeformed outlines of Table I at their true relative size (sphere diameter
``d``; the free cylinder is drawn with diameter ``d`` and length ``2d/3``, the equal-mass cylinder of
the same density, Sec. III B). Their relative normal coordinate, the overlap ``delta`` (positive in
contact, minus the gap before and after), is drawn **multiplied by** :attr:`AnimationFrames.magnification`
(a round number stated in the title): a Hertzian overlap is a small fraction of ``d``. The
interpenetration of the outlines is the overlap (the usual soft-sphere picture):

* free targets (``free-sphere``, ``free-cylinder``, equal masses): both bodies move, in the
  centre-of-mass frame, each by half of the relative coordinate;
* fixed targets (``fixed-sphere``, ``plane``): only the sphere moves.

Time is the reduced time ``t/T`` of Fig. 1 (``T`` = :attr:`physics.Trace.time_unit`). Outside the
contact the relative coordinate moves at constant speed: ``delta = L t`` before first touch (``L =
v T``, the trace's slope at ``t = 0``) and with the trace's final slope (``-eps v``) after the end of
contact. With the force criterion (Sec. III C) the bodies separate while the overlap is still
positive: that residual deformation is drawn hatched, and the outline at the moment of separation
stays as a dashed ghost.

Controls: play/pause, step back/forward, speed (slow motion), loop, and a time slider. The time is a
cursor shared with a Fig. 1 figure (:class:`Animation` ``link_figure``): a vertical line and a marker
on the overlap curve. Keyboard: space plays/pauses, left/right arrows step, ``n``/``p`` click the
models named ``tour_next``/``tour_prev`` (or with the CSS classes ``tour-next``/``tour-prev``) if the document has them; keys typed into a text field or
a focused slider are left alone.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from bokeh.layouts import column, row
from bokeh.models import (
    Annotation, Arrow, Button, CheckboxGroup, ColumnDataSource, CustomJS, Div, FactorRange, Label, Range1d,
    RadioButtonGroup, Slider, Span, Toggle, VeeHead,
)
from bokeh.plotting import figure

from . import overlay_layer
from .sources import replace_data
from .theme import BLUE, COLORS, GREEN, GRID, INK, PLOT_BG, PLOT_OUTLINE, PURPLE, VERMILION

__all__ = ["AnimationFrames", "animation_frames", "Animation", "build_animation", "SPEEDS", "FLAT_TARGETS",
           "FREE_TARGETS", "nice_magnification"]

#: Playback speeds, reduced time units ``T`` per second of wall-clock time (1 = one T per second).
SPEEDS = (0.1, 0.25, 0.5, 1.0, 2.0)
DEFAULT_SPEED = 3  # index of 1.0
#: Targets with a flat face (plane, free cylinder's flat face) and targets that move (equal masses).
FLAT_TARGETS = ("plane", "free-cylinder")
FREE_TARGETS = ("free-sphere", "free-cylinder")
#: Drawn overlap at its maximum, as a fraction of d (sets the magnification, rounded down to 1-2-5).
OVERLAP_DRAWN = 0.2
#: Reduced time shown before first touch and after the end of contact.
PRE, POST = 1.5, 1.5
N_FRAMES = 400
#: Frame of the drawing [px]; the data ranges keep one length unit per pixel in x and y.
FRAME_W, FRAME_H = 600, 340
#: The label of the centre of mass (free targets), on two lines: a phone's drawing is ~350 px wide.
COM_TEXT = "centre of mass\n(frame at rest)"
#: Right end of an energy bar's percentage, where a full bar puts it (fraction of the axis): "100.0 %"
#: stays inside the plot on a phone's ~270 px wide axis.
ENERGY_TEXT_AT_MAX = 0.79
#: Height of the velocity arrows above the centre line, over the radius.
ARROW_Y = 1.35
#: Rows of text above the arrows: the clock, and the end of contact's note (two lines).
LABEL_ROWS = 3

#: The energy panel's bars (top to bottom) and their colours.
ENERGY_NAMES = ("kinetic", "stored elastic", "dissipated")
ENERGY_COLORS = (BLUE, GREEN, VERMILION)

_COL = {"sphere": BLUE, "target": COLORS["reference"][0], "contact": VERMILION, "residual": PURPLE, "ink": INK}


def nice_magnification(x: float) -> float:
    """The largest of 1, 2, 5 x 10^k not above ``x`` (at least 1)."""
    if not math.isfinite(x) or x <= 1:
        return 1.0
    k = math.floor(math.log10(x))
    for m in (5, 2, 1):
        if m * 10**k <= x * (1 + 1e-12):
            return float(m * 10**k)
    return float(10**k)


def _length_unit(d: float) -> tuple[float, str]:
    if d >= 1e-3:
        return 1e-3, "mm"
    if d >= 1e-6:
        return 1e-6, "\u00b5m"
    return 1e-9, "nm"


@dataclass(frozen=True)
class AnimationFrames:
    """The frames of one animated collision (display units: :attr:`unit_name`).

    Attributes
    ----------
    t : ndarray
        Reduced time ``t/T`` of each frame, uniform [-].
    x1 : ndarray
        Centre of the moving sphere [display unit].
    x2 : ndarray
        Centre of the target sphere, or the position of the flat face (plane, cylinder) [display unit].
    delta_n, force_n : ndarray
        Overlap over its maximum and total force over its maximum |F| (0 outside contact) [-].
    rel : ndarray
        Drawn relative coordinate ``magnification * delta`` (minus the gap) [display unit].
    t_end : float
        End of contact [-] (reduced).
    delta_end_rel : float
        Residual overlap at separation over the maximum overlap [-].
    magnification : float
        Factor applied to the overlap and gap [-].
    radius : float
        Sphere radius ``d/2`` [display unit].
    unit, unit_name : float, str
        Display length unit [m] and its symbol.
    target : str
        Table I target key.
    time_unit : float or None
        ``T`` [s] when known.
    eps : float or None
        Restitution coefficient when known.
    v1, v2 : ndarray
        Velocity of the sphere and of the target over the impact speed [-] (the target's is 0 when
        fixed; free bodies move in the centre-of-mass frame, each at half the relative speed).
    kinetic, elastic, dissipated : ndarray or None
        Energy as fractions of the initial kinetic energy at each frame (:mod:`physics.energy`),
        when an energy trace was given.
    """

    t: np.ndarray
    x1: np.ndarray
    x2: np.ndarray
    delta_n: np.ndarray
    force_n: np.ndarray
    rel: np.ndarray
    t_end: float
    delta_end_rel: float
    magnification: float
    radius: float
    unit: float
    unit_name: str
    target: str
    time_unit: float | None
    eps: float | None
    v1: np.ndarray | None = None
    v2: np.ndarray | None = None
    kinetic: np.ndarray | None = None
    elastic: np.ndarray | None = None
    dissipated: np.ndarray | None = None


def _normalised(trace, delta_max, t_end):
    """``(t/T, delta/delta_max, F/|F|max, t_end/T, delta_max [m], T or None, eps or None)``."""
    if hasattr(trace, "delta") and hasattr(trace, "time_unit") and hasattr(trace, "F_total"):
        T = float(trace.time_unit)
        t = np.asarray(trace.t, float)
        delta = np.asarray(trace.delta, float)
        F = np.asarray(trace.F_total, float)
        if hasattr(trace, "delta_max"):  # explorer.store.TraceData: already normalised, reduced time
            return t, delta, F, float(trace.t_end), float(trace.delta_max), T, float(trace.eps)
        dmax = float(np.max(delta))
        fmax = float(np.max(np.abs(F))) or 1.0
        return t / T, delta / dmax, F / fmax, float(trace.t_end) / T, dmax, T, float(trace.eps)
    if isinstance(trace, Mapping):
        if delta_max is None or t_end is None:
            raise ValueError("delta_max and t_end are required with a column mapping (columns t/T, delta/delta_max)")
        t = np.asarray(trace["t"], float)
        dn = np.asarray(trace["delta"], float)
        fn = np.asarray(trace.get("F_total", np.zeros_like(t)), float)
        return t, dn, fn, float(t_end), float(delta_max), None, None
    raise ValueError(f"trace = {type(trace).__name__} is not valid; valid: physics.Trace, "
                     f"explorer.store.TraceData or a mapping with columns t, delta")


def scene_extent(target: str, r: float, gap: float) -> tuple[float, float]:
    """The drawing's x range [display unit] for bodies of radius ``r`` and a largest drawn gap ``gap``."""
    if target in FREE_TARGETS:
        half_x = 2.25 * r + 0.5 * gap
        return -half_x, half_x
    return -2.25 * r - gap, (1.6 if target == "plane" else 2.7) * r


def radius_over_width(target: str) -> float:
    """The largest radius over the drawing's width, for ``target`` (no gap): the velocity arrows'
    height as a fraction of the width is at most :data:`ARROW_Y` times this, whatever the collision."""
    x_lo, x_hi = scene_extent(target, 1.0, 0.0)
    return 1.0 / (x_hi - x_lo)


def animation_frames(trace, target: str, *, d: float, delta_max: float | None = None, t_end: float | None = None,
                     magnification: float | None = None, n_frames: int = N_FRAMES,
                     energy=None) -> AnimationFrames:
    """Frames of the animation of one traced collision.

    Parameters
    ----------
    trace : physics.Trace, explorer.store.TraceData or mapping
        The collision. A mapping (e.g. the dashboard's ``trace`` ColumnDataSource ``data``) holds
        columns ``t`` (reduced time ``t/T``), ``delta`` (``delta/delta_max``) and optionally
        ``F_total`` (over its max); then ``delta_max`` and ``t_end`` are required.
    target : str
        Table I target (a key of :data:`physics.TARGETS`).
    d : float
        Sphere diameter [m] (sizes are drawn to scale).
    delta_max : float, optional
        Maximum overlap [m] (mapping input only).
    t_end : float, optional
        End of contact in reduced time [-] (mapping input only).
    magnification : float, optional
        Factor for the drawn overlap; default: :func:`nice_magnification` of
        ``OVERLAP_DRAWN d / delta_max``.
    n_frames : int
        Number of uniform frames.
    energy : physics.energy.EnergyTrace, optional
        The same collision's energy (same reduced time); its fractions are sampled at the frames.
    """
    import physics

    if target not in physics.TARGETS:
        raise ValueError(f"target = {target!r} is not valid; valid values: {', '.join(physics.TARGETS)}")
    if not (math.isfinite(d) and d > 0):
        raise ValueError(f"d = {d!r} is out of range; valid range: (0, inf) m")
    t, dn, fn, te, dmax, T, eps = _normalised(trace, delta_max, t_end)
    if t.size < 3 or not (dmax > 0):
        raise ValueError(f"trace has {t.size} points and delta_max = {dmax!r}; need >= 3 points and delta_max > 0")
    M = nice_magnification(OVERLAP_DRAWN * d / dmax) if magnification is None else float(magnification)
    unit, uname = _length_unit(d)
    r = 0.5 * d / unit
    s0 = (dn[1] - dn[0]) / (t[1] - t[0])        # slope at first touch: L / delta_max (x = t - ... for small t)
    s1 = (dn[-1] - dn[-2]) / (t[-1] - t[-2])    # slope at separation: -eps L / delta_max
    tf = np.linspace(-PRE, te + POST, n_frames)
    inside = (tf >= 0) & (tf <= t[-1])
    delta_f = np.where(tf < 0, s0 * tf, np.where(inside, np.interp(tf, t, dn), dn[-1] + s1 * (tf - t[-1])))
    force_f = np.where(inside, np.interp(tf, t, fn), 0.0)
    rel = M * dmax * delta_f / unit
    # relative speed over the impact speed: 1 on approach, -eps after separation (the slope of delta)
    vrel = np.gradient(delta_f, tf) / s0
    v1, v2 = (0.5 * vrel, -0.5 * vrel) if target in FREE_TARGETS else (vrel, np.zeros_like(vrel))
    kin = el = dis = None
    if energy is not None:
        kin, el, dis = energy.at(tf)
    if target in FREE_TARGETS:
        x1, x2 = -r + 0.5 * rel, (r if target == "free-sphere" else 0.0) - 0.5 * rel
    else:
        x1, x2 = -r + rel, np.full_like(rel, r if target == "fixed-sphere" else 0.0)
    return AnimationFrames(t=tf, x1=x1, x2=x2, delta_n=np.where(inside, delta_f, np.nan), force_n=force_f,
                           rel=rel, t_end=te, delta_end_rel=float(np.interp(te, t, dn)), magnification=M,
                           radius=r, unit=unit, unit_name=uname, target=target, time_unit=T, eps=eps,
                           v1=v1, v2=v2, kinetic=kin, elastic=el, dissipated=dis)


# ------------------------------------------------------------------------------------------------ JS
#: ``draw(t)``: place the bodies, the overlap lens, the ghost, the clock text and the cursor at time t.
_DRAW_JS = """
function hkk_aspect() {
  // one length unit per pixel in x and y, whatever width the frame has on this screen
  const xr = fig.x_range, yr = fig.y_range, w = fig.inner_width, h = fig.inner_height;
  if (!(w > 0 && h > 0)) { return; }
  const upx = (xr.end - xr.start) / w;  // length per pixel
  // the text rows (the clock, the end of contact's two lines) above the velocity arrows: a narrow
  // frame (a phone) is made taller for them, instead of drawing them over the arrows and the title
  const row = 1.35 * hkk_px(clock_text.glyph.text_font_size), top = LABEL_ROWS * row + 8;
  // the arrows' highest place for this target (not this collision's: a release or a drag frame that
  // changed the height would lay the whole page out again, ~150 ms)
  const rmax = meta.data.rmax ? meta.data.rmax[0] : 0, need = 2 * (ARROW_Y * rmax * w + 8 + top);
  const ow = fig.outer_width, oh = fig.outer_height;
  if (fig.sizing_mode === 'scale_width' && ow > 0 && oh > 0) {
    const want = Math.max(ow * (FRAME_H + 70) / FRAME_W, oh - h + need);
    // drawn at the new height once it is laid out (the frame's size changes: a redraw)
    if (Math.abs(want - oh) > 1.5) { fig.setv({aspect_ratio: ow / want}, {sync: false}); }
  }
  const half = 0.5 * (xr.end - xr.start) * h / w;
  // drawn for this screen only: not sent to the server (which never reads it back)
  if (Math.abs(yr.end - half) > 1e-9 * Math.abs(half)) { yr.setv({start: -half, end: half}, {sync: false}); }
  // the rows from the frame's top, the values in the top right corner
  const y0 = half - 6 * upx, x0 = xr.start + 8 * upx;
  hkk_put(clock, {x: [x0, x0], y: [y0, y0 - row * upx]});
  if (values.x !== xr.end - 6 * upx || values.y !== y0) { values.setv({x: xr.end - 6 * upx, y: y0}, {sync: false}); }
  if (com.data.y.length) { hkk_put(com, {y: [-half + 28 * upx]}); }
}
function hkk_px(size) {  // a font size ('11pt', '14px', or a value of one) in pixels
  const v = typeof size === 'object' && size !== null ? size.value : size, n = parseFloat(v);
  return String(v).endsWith('pt') ? n * 4 / 3 : (String(v).endsWith('em') ? 16 * n : n);
}
function hkk_onscreen(name) {  // is the figure of view `name` on screen (always, without a viewport)?
  if (!viewport) { return true; }
  const i = viewport.data.view.indexOf(name);
  return i < 0 || viewport.data.shown[i] === 1;
}
function hkk_put(src, cols) {
  // set the columns `cols` of `src` and repaint it, only if a value differs from what it holds: a
  // change repaints the plot and rebuilds the glyph's index and styles (a hatch draws a canvas)
  const d = src.data;
  let same = true;
  for (const k in cols) {
    const a = d[k], b = cols[k];
    if (a === undefined || a.length !== b.length) { same = false; break; }
    for (let i = 0; i < b.length && same; i++) { same = Object.is(a[i], b[i]); }
    if (!same) { break; }
  }
  if (same) { return false; }
  for (const k in cols) { d[k] = cols[k]; }
  src.change.emit();  // drawn for this screen only: an emit is not sent to the server
  return true;
}
function hkk_draw(t) {
  hkk_aspect();
  const F = frames.data, m = meta.data, n = F.t.length;
  if (n < 2) { return; }
  const t0 = F.t[0], t1 = F.t[n - 1];
  t = Math.min(Math.max(t, t0), t1);
  const u = (t - t0) / (t1 - t0) * (n - 1), i = Math.min(Math.floor(u), n - 2), w = u - i;
  const L = (a) => a[i] * (1 - w) + a[i + 1] * w;
  const x1 = L(F.x1), x2 = L(F.x2), r = m.r[0], flat = m.flat[0], tend = m.t_end[0];
  hkk_put(sph, {x: [x1]});
  if (flat) { hkk_put(box, {left: [x2], right: [x2 + m.box_len[0]]}); } else { hkk_put(tsph, {x: [x2]}); }
  // overlap of the outlines: a lens (two spheres) or a circular segment (sphere and a flat face)
  const xs = [], ys = [], K = 24;
  const o = flat ? (x1 + r - x2) : (2 * r - (x2 - x1));
  if (o > 0) {
    if (flat) {
      const a = Math.acos(Math.max(-1, Math.min(1, (x2 - x1) / r)));
      for (let k = 0; k <= K; k++) { const th = -a + 2 * a * k / K; xs.push(x1 + r * Math.cos(th)); ys.push(r * Math.sin(th)); }
    } else {
      const a = Math.acos(Math.max(-1, Math.min(1, (x2 - x1) / (2 * r))));
      for (let k = 0; k <= K; k++) { const th = -a + 2 * a * k / K; xs.push(x1 + r * Math.cos(th)); ys.push(r * Math.sin(th)); }
      for (let k = 0; k <= K; k++) { const th = Math.PI - a + 2 * a * k / K; xs.push(x2 + r * Math.cos(th)); ys.push(r * Math.sin(th)); }
    }
  }
  const after = t >= tend;
  // velocity arrows above each moving body, length proportional to its speed (the impact speed = r)
  const ay = ARROW_Y * r, xc2 = flat ? x2 + 0.5 * m.box_len[0] : x2;
  // speeds from the frames themselves (also frames computed in the browser), over the relative impact speed
  const j = Math.min(i, n - 2), dt = F.t[j + 1] - F.t[j];
  const v0 = ((F.x1[1] - F.x2[1]) - (F.x1[0] - F.x2[0])) / (F.t[1] - F.t[0]);
  const va = (F.x1[j + 1] - F.x1[j]) / dt / v0, vb = (F.x2[j + 1] - F.x2[j]) / dt / v0;
  const tip = (x, u) => Math.abs(u) > 0.02 ? x + r * u : NaN;
  // every drawn frame (60 a second while playing): kept in the browser, never sent to the server
  hkk_put(arrows, {x0: [x1, xc2], x1: [tip(x1, va), tip(xc2, vb)], y: [ay, ay]});
  if (m.energy && m.energy[0] && hkk_onscreen('energy')) {
    const later = frames._hkk_energy;  // frames of a drag whose energy waited for the bars to be in sight
    if (later) { frames._hkk_energy = null; if (later.data === F) { later.fill(); } }
    const e = [L(F.kin), L(F.el), L(F.dis)];
    hkk_put(energy, {value: e, text: e.map((x) => (100 * x).toFixed(1) + ' %'),
                     at: e.map((x) => Math.min(x, ENERGY_TEXT_AT_MAX) + 0.01)});
  }
  hkk_put(lens, {x: after ? [] : xs, y: after ? [] : ys});
  hkk_put(resid, {x: after ? xs : [], y: after ? ys : []});
  hkk_put(ghost, {x: after ? [m.ghost_x[0]] : [], y: after ? [0] : [], r: after ? [r] : []});
  const phase = t < 0 ? 'approach' : (t == 0 ? 'first touch' : (t < tend ? 'in contact' : 'separated'));
  hkk_put(clock, {t: [t, clock.data.t[1]],
                  text: ['t/T = ' + t.toFixed(3) + '   ' + phase, after ? m.sep_text[0] : '']});
  const inside = t >= 0 && t <= tend;
  if (hkk_onscreen('trace')) {
    hkk_put(cursor, {t: [t], dn: [inside ? L(F.delta_n) : NaN], fn: [inside ? L(F.force_n) : NaN]});
  }
}
"""

#: Play/pause, the clock (requestAnimationFrame), step, scrub, keyboard. ``act`` selects the action.
_CONTROL_JS = _DRAW_JS + """
const S = clock._hkk || (clock._hkk = {raf: null, last: null, syncs: 0});
const m = meta.data;
const tmin = m.tmin[0], tmax = m.tmax[0];
// {sync: false}: the clock is the browser's; the server, which never reads it, is not sent ~10 values a second
function set_slider(t) { S.internal = true; slider.setv({value: Math.min(Math.max(t, slider.start), slider.end)}, {sync: false}); S.internal = false; }
function stop() { if (S.raf !== null) { cancelAnimationFrame(S.raf); S.raf = null; } S.last = null; clock.data.playing[0] = 0; clock.change.emit(); }
function tick(ts) {
  if (!play.active) { stop(); return; }
  if (S.last === null) { S.last = ts; }
  const speed = SPEEDS[speedw.active == null ? 3 : speedw.active];
  let t = clock.data.t[0] + (ts - S.last) / 1000 * speed;
  S.last = ts;
  if (t >= tmax) {
    if (loopw.active.includes(0)) { t = tmin; } else { t = tmax; hkk_draw(t); set_slider(t); play.active = false; return; }
  }
  hkk_draw(t);
  S.syncs += 1;
  if (S.syncs % 6 == 0) { set_slider(t); }  // the slider handle follows at ~10 Hz (the drawing at frame rate)
  S.raf = requestAnimationFrame(tick);
}
function toggle() {
  play.label = play.active ? '\u275a\u275a Pause' : '\u25b6 Play';
  if (play.active) {
    if (clock.data.t[0] >= tmax - 1e-9) { hkk_draw(tmin); }
    clock.data.playing[0] = 1; clock.change.emit();
    if (S.raf === null) { S.last = null; S.raf = requestAnimationFrame(tick); }
  } else { stop(); set_slider(clock.data.t[0]); }
}
function step(k) { if (play.active) { play.active = false; } const t = Math.min(Math.max(clock.data.t[0] + k * m.step[0], tmin), tmax); hkk_draw(t); set_slider(t); }
if (act === 'toggle') { toggle(); }
else if (act === 'back') { step(-1); }
else if (act === 'fwd') { step(1); }
else if (act === 'scrub') { if (!S.internal) { hkk_draw(slider.value); } }
else if (act === 'redraw') { hkk_draw(clock.data.t[0]); }
else if (act === 'install') {
  hkk_draw(clock.data.t[0]);
  const K = window.__hkk_keys || (window.__hkk_keys = {});
  K.play = play; K.back = back; K.fwd = fwd; K.doc = play.document;
  if (!K.installed) {
    K.installed = true;
    document.addEventListener('keydown', (ev) => {
      if (ev.ctrlKey || ev.metaKey || ev.altKey || ev.defaultPrevented) { return; }
      const el = (ev.composedPath && ev.composedPath()[0]) || ev.target;
      const tag = ((el && el.tagName) || '').toLowerCase();
      if (tag === 'input' || tag === 'textarea' || tag === 'select' || (el && el.isContentEditable)) { return; }
      const role = el && el.getAttribute ? el.getAttribute('role') : null;
      const click = (model) => { const v = model && Bokeh.index.find_one(model); if (v && v.click) { v.click(); return true; } return false; };
      const k = window.__hkk_keys;
      if (ev.key === ' ' || ev.code === 'Space') {
        if (tag === 'button') { return; }  // a focused button keeps its own space key
        k.play.active = !k.play.active; ev.preventDefault();
      } else if (ev.key === 'ArrowRight' || ev.key === 'ArrowLeft') {
        if (role === 'slider') { return; }  // a focused slider handle moves itself
        click(ev.key === 'ArrowRight' ? k.fwd : k.back); ev.preventDefault();
      } else if (ev.key === 'n' || ev.key === 'p') {
        const doc = k.doc || (window.Bokeh && Bokeh.documents[0]);
        const want = ev.key === 'n' ? 'next' : 'prev';
        let model = doc && doc.get_model_by_name('tour_' + want);
        if (!model && doc) {  // a Panel button carries the CSS class tour-next / tour-prev
          for (const mm of doc.all_models) { if (mm.css_classes && mm.css_classes.includes('tour-' + want)) { model = mm; break; } }
        }
        if (model && click(model)) { ev.preventDefault(); }
      }
    });
  }
}
"""


class Animation:
    """The animation of one traced collision: Bokeh models, updated in place.

    Parameters
    ----------
    trace : physics.Trace, explorer.store.TraceData, mapping or None
        See :func:`animation_frames`; ``None`` starts empty (call :meth:`update`).
    target : str
        Table I target.
    d : float
        Sphere diameter [m].
    link_figure : bokeh figure, optional
        A Fig. 1 figure (x = t/T, y = normalised) that gets the time cursor and a marker on the
        overlap. Without it a compact one is built into :attr:`layout` (``strip=True``).
    strip : bool
        Build the compact Fig. 1 strip (overlap and total force) below the drawing.
    **kw
        Passed to :func:`animation_frames` (``delta_max``, ``t_end``, ``magnification``).
    """

    def __init__(self, trace=None, target: str = "free-sphere", *, d: float, link_figure=None, strip: bool = True,
                 **kw):
        self.frames = ColumnDataSource(data={k: [] for k in ("t", "x1", "x2", "delta_n", "force_n", "kin", "el",
                                                              "dis")},
                                       name="anim_frames")
        # the target's arrows' height from the start: the page is laid out at its final height before
        # the first trace comes (which would otherwise move what lies below the drawing)
        self.meta = ColumnDataSource(data=self._meta_data(None, target), name="anim_meta")
        self.sph = ColumnDataSource(data={"x": [0.0], "y": [0.0], "r": [1.0]}, name="anim_sphere")
        self.tsph = ColumnDataSource(data={"x": [], "y": [], "r": []}, name="anim_target_sphere")
        self.box = ColumnDataSource(data={"left": [], "right": [], "bottom": [], "top": []}, name="anim_target_box")
        self.support = ColumnDataSource(data={"left": [], "right": [], "bottom": [], "top": []}, name="anim_support")
        self.lens = ColumnDataSource(data={"x": [], "y": []}, name="anim_overlap")
        self.resid = ColumnDataSource(data={"x": [], "y": []}, name="anim_residual")
        self.ghost = ColumnDataSource(data={"x": [], "y": [], "r": []}, name="anim_ghost")
        self.com = ColumnDataSource(data={"x": [], "y": [], "text": []}, name="anim_com")
        self.clock = ColumnDataSource(data={"t": [0.0, 0.0], "playing": [0, 0], "x": [0.0, 0.0], "y": [0.0, 0.0],
                                            "text": ["", ""]}, name="anim_clock")
        self.arrows = ColumnDataSource(data={"x0": [], "x1": [], "y": []}, name="anim_arrows")
        self.energy = ColumnDataSource(data={"name": list(ENERGY_NAMES), "value": [0.0, 0.0, 0.0],
                                             "at": [0.01, 0.01, 0.01], "text": ["", "", ""],
                                             "color": list(ENERGY_COLORS)}, name="anim_energy")
        self.cursor = ColumnDataSource(data={"t": [0.0], "dn": [float("nan")], "fn": [float("nan")],
                                             "y0": [-1.15], "y1": [1.15]}, name="anim_cursor")
        self.fig = self._drawing()
        self.energy_fig = self._energy_bars()
        self.energy_fig.visible = False  # shown once frames come with an energy trace (update)
        self._energy_shown, self._energy_text = True, None  # see energy_shown
        self.play = Toggle(label="\u25b6 Play", active=False, button_type="primary", width=96, name="anim_play")
        self.back = Button(label="\u25c0 step", width=70, name="anim_back")
        self.fwd = Button(label="step \u25b6", width=70, name="anim_fwd")
        self.speed = RadioButtonGroup(labels=[f"{s:g}\u00d7" for s in SPEEDS], active=DEFAULT_SPEED, width=285,
                                      name="anim_speed")
        self.loop = CheckboxGroup(labels=["loop"], active=[0], width=60, name="anim_loop")
        # the title shows the time; a tooltip repeating it would be rebuilt whenever the range or the
        # value changes (every frame of a drag, ten times a second while playing)
        self.slider = Slider(start=-PRE, end=PRE, value=0.0, step=0.001, title="t / T", sizing_mode="stretch_width",
                             min_width=200, name="anim_time", format="0.000", tooltips=False)
        self.caption = Div(text="", sizing_mode="stretch_width", name="anim_caption",
                           styles={"color": "#52606d", "font-size": "0.92em"})
        self.strip = self._strip() if (strip and link_figure is None) else None
        self._link(link_figure if link_figure is not None else self.strip)
        self._install_js()
        # wraps onto a second line on a narrow screen (a phone) instead of running past it
        controls = row(self.play, self.back, self.fwd, Div(text="speed", styles={"margin-top": "6px"}),
                       self.speed, self.loop, styles={"flex-wrap": "wrap", "row-gap": "4px"},
                       sizing_mode="stretch_width", name="anim_controls")
        parts = [self.fig, self.energy_fig, controls, self.slider]
        if self.strip is not None:
            parts.append(self.strip)
        parts.append(self.caption)
        self.layout = column(*parts, name="anim_layout", sizing_mode="stretch_width")
        self.data: AnimationFrames | None = None
        if trace is not None:
            self.update(trace, target, d=d, **kw)

    # -------------------------------------------------------------------- models
    def _drawing(self):
        # the width follows the container, the height keeps FRAME_W : FRAME_H; the browser keeps one
        # length unit per pixel in x and y (the y range follows the frame's size, see hkk_aspect)
        f = figure(width=FRAME_W, height=FRAME_H + 70, sizing_mode="scale_width", max_width=2 * FRAME_W,
                   x_range=Range1d(-2, 2), y_range=Range1d(-1, 1),
                   tools="", toolbar_location=None, title="", name="anim_figure",
                   background_fill_color="#ffffff", border_fill_color="#ffffff", outline_line_color=PLOT_OUTLINE)
        f.grid.visible = False
        f.yaxis.visible = False
        # the frame is not aligned with the energy bars' below it: their names would take ~75 px of
        # the drawing's width (a fifth on a phone)
        f.frame_align = False
        f.xaxis.axis_label_text_font_size = "10pt"
        f.quad(left="left", right="right", bottom="bottom", top="top", source=self.support, fill_color="white",
               hatch_pattern="/", hatch_color="#52606d", hatch_scale=10, line_color=None, name="anim_support_glyph")
        moving = [
            f.quad(left="left", right="right", bottom="bottom", top="top", source=self.box, fill_color=_COL["target"],
                   line_color="#52606d", line_width=1.5, name="anim_target_box_glyph"),
            f.circle(x="x", y="y", radius="r", source=self.tsph, fill_color=_COL["target"], line_color="#52606d",
                     line_width=1.5, name="anim_target_sphere_glyph"),
            f.circle(x="x", y="y", radius="r", source=self.sph, fill_color=_COL["sphere"], fill_alpha=0.88,
                     line_color="#003f7f", line_width=1.5, name="anim_sphere_glyph"),
            f.circle(x="x", y="y", radius="r", source=self.ghost, fill_color=None, line_color=_COL["ink"],
                     line_dash="dashed", line_width=1.5, name="anim_ghost_glyph"),
            f.patch(x="x", y="y", source=self.lens, fill_color=_COL["contact"], fill_alpha=0.9, line_color="#8a3c00",
                    name="anim_overlap_glyph"),
            f.patch(x="x", y="y", source=self.resid, fill_color="white", hatch_pattern="x",
                    hatch_color=_COL["residual"], hatch_scale=6, line_color=_COL["residual"], line_width=1.5,
                    name="anim_residual_glyph"),
            f.scatter(x="x", y="y", source=self.com, marker="cross", size=14, line_color=_COL["ink"], line_width=2),
            f.text(x="x", y="y", text="text", source=self.com, text_font_size="9.5pt", text_color="#52606d",
                   x_offset=10, text_baseline="middle", name="anim_com_text")]
        self.clock_text = f.text(x="x", y="y", text="text", source=self.clock, text_font_size="11pt",
                                 text_color=_COL["ink"], text_baseline="top", name="anim_clock_text")
        # The values that change with every trace live in the canvas: a changed Div re-lays out the
        # whole page in the browser (~30 ms measured), a changed Label only repaints this plot.
        self.values_label = Label(x=0.99, y=0.98, x_units="data", y_units="data", text="",
                                  text_align="right", text_baseline="top", text_font_size="10pt",
                                  text_color="#52606d",
                                  background_fill_color="white", background_fill_alpha=0.8, name="anim_values")
        f.add_layout(self.values_label)
        # velocity arrows (over the impact speed: an arrow as long as the radius is the impact speed)
        velocity = Arrow(end=VeeHead(size=12, fill_color=_COL["ink"], line_color=_COL["ink"]), source=self.arrows,
                         x_start="x0", y_start="y", x_end="x1", y_end="y", line_width=2.5, line_color=_COL["ink"],
                         name="anim_velocity")
        f.add_layout(velocity)
        # a frame (of a drag or of the playing clock) repaints the bodies, not the hatched support and the axis
        overlay_layer.lift(f, [*moving, self.clock_text, self.values_label, velocity])
        return f

    def _energy_bars(self):
        """Kinetic, stored elastic and dissipated energy over the initial kinetic energy, at the clock's time."""
        f = figure(height=150, sizing_mode="stretch_width", min_width=260, max_width=2 * FRAME_W,
                   x_range=Range1d(0, 1.0), y_range=FactorRange(*reversed(ENERGY_NAMES)), tools="",
                   toolbar_location=None, title="Energy / initial kinetic energy", name="anim_energy_fig",
                   background_fill_color="#ffffff", border_fill_color="#ffffff", outline_line_color=PLOT_OUTLINE)
        bars = f.hbar(y="name", right="value", left=0, height=0.62, source=self.energy, fill_color="color",
                      line_color=None, name="anim_energy_bars")
        text = f.text(x="at", y="name", text="text", source=self.energy, text_baseline="middle",
                      text_font_size="10pt", text_color=_COL["ink"], name="anim_energy_text")
        self.eps2_span = Span(location=0, dimension="height", line_color=_COL["ink"], line_dash="dashed",
                              line_width=1.5, name="anim_eps2")
        f.add_layout(self.eps2_span)
        overlay_layer.lift(f, [bars, text, self.eps2_span])
        f.xaxis.axis_label = "fraction of the initial kinetic energy [-]"
        f.ygrid.visible = False
        f.title.text_font_size = "10pt"
        return f

    def _strip(self):
        f = figure(width=FRAME_W + 40, height=170, x_range=Range1d(-PRE, PRE), y_range=Range1d(-1.15, 1.15),
                   tools="", toolbar_location=None, name="anim_strip", x_axis_label="t / T",
                   background_fill_color=PLOT_BG, border_fill_color="#ffffff", outline_line_color=PLOT_OUTLINE)
        f.grid.grid_line_color = GRID
        f.line("t", "delta_n", source=self.frames, line_color=_COL["sphere"], line_width=2.5, legend_label="\u03b4/\u03b4max")
        f.line("t", "force_n", source=self.frames, line_color="#000000", line_width=2, legend_label="F/Fmax")
        f.legend.location = "top_right"
        f.legend.background_fill_alpha = 0.7
        f.legend.label_text_font_size = "9pt"
        f.legend.padding = 2
        f.legend.spacing = 0
        self.strip_end = Span(location=0, dimension="height", line_color=_COL["ink"], line_dash="dotdash",
                              line_width=1.5)
        f.add_layout(self.strip_end)
        return f

    def _link(self, fig):
        if fig is None:
            return
        line = fig.segment(x0="t", x1="t", y0="y0", y1="y1", source=self.cursor, line_color=_COL["residual"],
                           line_width=2, line_alpha=0.9, name="anim_cursor_line")
        marker = fig.scatter("t", "dn", source=self.cursor, size=12, fill_color=_COL["residual"], line_color="white",
                             line_width=2, name="anim_trace_marker")
        # the playing clock moves the cursor alone: with the annotations drawn above it (the end of
        # contact, its label), it is what a frame repaints
        overlay_layer.lift(fig, [line, marker, *(a for a in fig.center if isinstance(a, Annotation))])

    def _install_js(self):
        args = dict(fig=self.fig, values=self.values_label, com=self.com, clock_text=self.clock_text,
                    arrows=self.arrows, energy=self.energy, frames=self.frames, meta=self.meta, sph=self.sph,
                    tsph=self.tsph, box=self.box, lens=self.lens, resid=self.resid, ghost=self.ghost,
                    clock=self.clock, cursor=self.cursor, play=self.play, slider=self.slider, speedw=self.speed,
                    loopw=self.loop, back=self.back, fwd=self.fwd,
                    viewport=None)  # a page's explorer.onscreen source, if attached (attach_viewport)
        code = (f"const SPEEDS = {list(SPEEDS)}, ENERGY_TEXT_AT_MAX = {ENERGY_TEXT_AT_MAX!r}, "
                f"FRAME_W = {FRAME_W}, FRAME_H = {FRAME_H}, ARROW_Y = {ARROW_Y!r}, LABEL_ROWS = {LABEL_ROWS};\n"
                + _CONTROL_JS)

        self._callbacks = []

        def cb(act):
            c = CustomJS(args={**args, "act": act}, code=code)
            self._callbacks.append(c)
            return c

        self.play.js_on_change("active", cb("toggle"))
        self.back.js_on_event("button_click", cb("back"))
        self.fwd.js_on_event("button_click", cb("fwd"))
        self.slider.js_on_change("value", cb("scrub"))
        self.frames.js_on_change("data", cb("redraw"))
        self.meta.js_on_change("data", cb("redraw"))
        # the server's clock (a new trace) comes without the rows' places on this screen
        self.clock.js_on_change("data", cb("redraw"))
        # runs once the drawing is laid out (static page, server, notebook alike): first frame + keyboard
        self.fig.js_on_change("inner_width", cb("install"))
        self.fig.js_on_change("inner_height", cb("redraw"))

    def attach_viewport(self, source) -> None:
        """Draw only what is on screen: ``source`` is a page's :class:`explorer.onscreen.Viewport`
        source; while its view ``"energy"`` (the energy bars) or ``"trace"`` (the figure with the time
        cursor) is off screen, drawing a frame leaves that figure alone, and it is drawn once it is
        back. Without it (a static page) everything is drawn."""
        for c in self._callbacks:
            c.args = {**c.args, "viewport": source}
        redraw = next(c for c in self._callbacks if c.args["act"] == "redraw")
        source.js_on_change("data", redraw)

    def energy_shown(self, shown: bool) -> None:
        """The energy bars entered (``True``) or left (``False``) the screen (as a page's
        :class:`explorer.onscreen.Viewport` reports it). Off screen, their title and eps^2 line are left
        as they are (a change repaints the plot there); back on screen, they show the current collision."""
        self._energy_shown = shown
        if shown:
            self._show_energy_text()

    def _show_energy_text(self) -> None:
        if self._energy_text is not None:
            self.eps2_span.location, self.energy_fig.title.text = self._energy_text

    @staticmethod
    def _meta_data(fr: AnimationFrames | None, target: str = "free-sphere") -> dict:
        if fr is None:
            return {"mag": [1.0], "unit": [1.0], "r": [1.0], "flat": [0], "t_end": [0.0], "tmin": [-PRE], "tmax": [PRE], "step": [0.05],
                    "box_len": [1.0], "ghost_x": [0.0], "sep_text": [""], "energy": [0], "rmax": [radius_over_width(target)]}
        return {"mag": [fr.magnification], "unit": [fr.unit],
                "r": [fr.radius], "flat": [int(fr.target in FLAT_TARGETS)], "t_end": [fr.t_end],
                "tmin": [float(fr.t[0])], "tmax": [float(fr.t[-1])], "step": [float((fr.t[-1] - fr.t[0]) / 100)],
                "box_len": [fr.radius * (4.0 / 3.0 if fr.target == "free-cylinder" else 0.9)],
                "ghost_x": [float(np.interp(fr.t_end, fr.t, fr.x1))],
                "sep_text": [f"separated at t/T = {fr.t_end:.3f}, no force\nresidual \u03b4 = "
                             f"{fr.delta_end_rel:.2f} \u03b4max (hatched)"],
                "energy": [int(fr.kinetic is not None)],  # the frames' kin, el, dis hold an energy trace
                "rmax": [radius_over_width(fr.target)]}

    # -------------------------------------------------------------------- update
    def update(self, trace, target: str, *, d: float, send_frames: bool = True, **kw) -> AnimationFrames:
        """Replace the frames (server side, in place); the browser redraws the current time.

        ``send_frames=False``: everything but the frames' arrays, which the page computes itself (a
        trace-table lookup, :func:`explorer.clientside.trace_release_code`)."""
        fr = animation_frames(trace, target, d=d, **kw)
        self.data = fr
        r = fr.radius
        x_lo, x_hi = scene_extent(fr.target, r, float(np.max(np.abs(fr.rel))))
        span = x_hi - x_lo
        half_y = 0.5 * span * FRAME_H / FRAME_W
        self.fig.x_range.start, self.fig.x_range.end = x_lo, x_hi
        self.fig.y_range.start, self.fig.y_range.end = -half_y, half_y
        # the values label, the clock's rows and the centre of mass's label are placed in the browser,
        # from the frame's top on this screen (hkk_aspect)
        flat = fr.target in FLAT_TARGETS
        # what the browser shows already is not sent again (each change rebuilds a glyph there)
        replace_data(self.sph, {"x": [float(fr.x1[0])], "y": [0.0], "r": [r]})
        if flat:
            L = r * (4.0 / 3.0 if fr.target == "free-cylinder" else 0.9)
            h = r if fr.target == "free-cylinder" else 2 * half_y
            x2 = float(fr.x2[0])
            replace_data(self.box, {"left": [x2], "right": [x2 + L], "bottom": [-h], "top": [h]})
            replace_data(self.tsph, {"x": [], "y": [], "r": []})
        else:
            replace_data(self.box, {"left": [], "right": [], "bottom": [], "top": []})
            replace_data(self.tsph, {"x": [float(fr.x2[0])], "y": [0.0], "r": [r]})
        if fr.target == "plane":
            support = {"left": [0.9 * r], "right": [x_hi], "bottom": [-2 * half_y], "top": [2 * half_y]}
        elif fr.target == "fixed-sphere":
            support = {"left": [1.85 * r], "right": [x_hi], "bottom": [-0.45 * r], "top": [0.45 * r]}
        else:
            support = {"left": [], "right": [], "bottom": [], "top": []}
        replace_data(self.support, support)
        if fr.target in FREE_TARGETS:
            xc = float(0.5 * (fr.x1[0] + fr.x2[0] + (2 * r / 3 if fr.target == "free-cylinder" else 0.0)))
            replace_data(self.com, {"x": [xc], "y": [-0.86 * half_y], "text": [COM_TEXT]})
        else:
            replace_data(self.com, {"x": [], "y": [], "text": []})
        # every column as long as the others (NaN without an energy trace: meta's energy flag is 0)
        none = np.full(fr.t.size, np.nan)
        if send_frames:
            self.frames.data = {"t": fr.t, "x1": fr.x1, "x2": fr.x2, "delta_n": fr.delta_n, "force_n": fr.force_n,
                                **{k: (a if a is not None else none) for k, a in
                                   (("kin", fr.kinetic), ("el", fr.elastic), ("dis", fr.dissipated))}}
        self.energy_fig.visible = fr.kinetic is not None
        if fr.kinetic is not None and fr.eps is not None:
            self._energy_text = (fr.eps**2, f"Energy / initial kinetic energy\nkinetic at separation: \u03b5\u00b2 = "
                                            f"{fr.eps ** 2:.3f} (dashed)")
            if self._energy_shown:
                self._show_energy_text()
        self.meta.data = self._meta_data(fr)
        t_now = float(np.clip(self.clock.data["t"][0], fr.t[0], fr.t[-1]))
        self.clock.data = {"t": [t_now, t_now], "playing": [0, 0],
                           "x": [x_lo + 0.03 * span] * 2, "y": [0.97 * half_y, 0.86 * half_y],
                           "text": ["", ""]}
        self.slider.start, self.slider.end = float(fr.t[0]), float(fr.t[-1])
        self.slider.value = float(np.clip(self.slider.value, fr.t[0], fr.t[-1]))
        if self.strip is not None:
            self.strip.x_range.start, self.strip.x_range.end = float(fr.t[0]), float(fr.t[-1])
            self.strip_end.location = fr.t_end
        from physics import TARGETS

        tt = TARGETS[fr.target]
        who = "both bodies move in the centre-of-mass frame" if fr.target in FREE_TARGETS else "only the sphere moves"
        self.fig.title.text = (f"{tt.letter} \u00b7 {tt.label.split(' (')[0]}, d = {2 * r:.3g} {fr.unit_name}\n"
                               f"overlap and gap drawn \u00d7 {fr.magnification:g}")
        self.fig.xaxis.axis_label = f"position [{fr.unit_name}], sizes to scale"
        values = [f"T = {fr.time_unit:.3g} s" if fr.time_unit else "",
                  f"\u03b5 = {fr.eps:.3f}" if fr.eps is not None else ""]
        self.values_label.text = "   ".join(v for v in values if v)
        # the factor itself is in the title and the axis label (drawn on the canvas): a caption whose
        # text changes with it would re-render and re-lay out the page on every release that changes it
        self.caption.text = (f"Reduced time t/T{' (T: the time unit, upper right)' if fr.time_unit else ''}; "
                             f"{who}. Overlap and gap drawn magnified by the factor in the title "
                             f"(orange: in contact; hatched: the residual deformation after separation, "
                             f"dashed: outline at separation). Arrows: each body's velocity (as long as the "
                             f"radius at the impact speed). Keys: space play/pause, \u2190 \u2192 step.")
        return fr


def build_animation(trace, target: str, *, d: float, strip: bool = True, link_figure=None, **kw):
    """A pure Bokeh layout animating ``trace`` (see :class:`Animation`); for static pages and embedding.

    Parameters
    ----------
    trace : physics.Trace, explorer.store.TraceData or mapping
        The collision (see :func:`animation_frames`).
    target : str
        Table I target.
    d : float
        Sphere diameter [m].
    strip : bool
        Include the compact Fig. 1 strip with the time cursor.
    link_figure : bokeh figure, optional
        Put the cursor on this Fig. 1 figure instead of the strip.
    """
    return Animation(trace, target, d=d, strip=strip, link_figure=link_figure, **kw).layout
