"""Headless export: the dashboard as one self-contained, offline HTML page that stays interactive.

``explorer export OUT.html [--preset NAME] [--E 6e10 --d 1e-3 --target plane ...]`` or, from Python,
:func:`export_html`. No browser and no display are needed: the page is a pure Bokeh document
(``bokeh.embed.file_html`` with ``bokeh.resources.INLINE``), so every script and style is inside the
file and opening it makes no network request (Panel's own static export either bloats the file or
still points at a CDN).

Why the page can stay live without Python
-----------------------------------------
Without gravity or cohesion every HKK collision is the one reduced problem of
:mod:`physics.reduced`: ``eps = f(beta)``, ``tau = T(v) tau*(beta)``, ``delta_max = L(v) x*(beta)``
with ``beta = c k^(-3/5) v^(1/5)``, ``T = k^(-2/5) v^(-1/5)``, ``L = (v^2/k)^(2/5)``. The page embeds
the master curve ``(beta_i, eps_i, tau*_i, x*_i)`` of both end criteria
(:func:`physics.master.sample`) placed on the velocity axis of the *reference* collision (the
preset), ``v0_i = (beta_i / (c0 k0^(-3/5)))^5``. Any other parameter set has the same ``beta_i`` at

.. math:: v_i = s\\,v0_i, \\qquad \\tau_i = u\\,\\tau0_i,\\qquad
          \\delta_{\\max}(v) = u\\,s\\,\\delta_{\\max,0}(v/s),

with the exact Table II factors ``s, u`` computed in the browser by the same JavaScript the served
dashboard uses while a slider is dragged (:data:`explorer.clientside.SHIFT_JS`; target factors
read from :func:`physics.reduced_coefficients`). So the curves drawn are not an approximation:
``eps_curve`` at ``v_i`` equals ``physics.restitution(v_i, ...)`` to rounding. The readout at the
traced velocity, the Fig. 1 trace and the animation come from the embedded trace tables
(:mod:`physics.trace_table`, both end criteria) by the browser's copy of their interpolation
(:data:`explorer.clientside.TRACE_JS`): at the exact ``beta`` of the traced ``v``, following every
slider. Gravity and cohesion change the curve's shape, not only its position: they need the Python
backend and are left out, with a note on the page.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import html
import json
import math
import os
import secrets
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from physics.cliparse import fail

from .store import TRACE_POINTS
from .theme import BLUE, CARD, CSS, INK, PAGE_BG

__all__ = ["export_html", "render_html", "build_document", "resolve_parameters", "ExportResult",
           "TRACE_POINTS", "TRACE_DTYPE", "SAMPLE_PER_DECADE", "add_arguments", "run_cli", "screenshot",
           "PAGE_JS", "SUFFIXES", "guide_html", "GUIDE_STEPS", "trace_tables"]

#: The embedded trace tables' node values are stored as float32 (half the size; the rounding moves a
#: drawn value by < 2e-7 of its maximum, ``tests/explorer/test_export_cli.py``), their scalars as float64.
TRACE_DTYPE = "float32"
#: Master-curve points per decade of beta (both criteria).
SAMPLE_PER_DECADE = 40
#: The physical parameters a page can be exported with, in display order.
PARAMETERS = ("E", "D", "d", "rho", "nu", "target", "criterion", "v")
_NUMERIC = ("E", "D", "d", "rho", "nu", "v")
#: File name endings an export writes without ``any_suffix`` (compared in lower case).
SUFFIXES = (".html", ".htm")


# --------------------------------------------------------------------------------------- parameters
def resolve_parameters(preset: str | None = None, **overrides) -> dict:
    """The full parameter set of an export: ``preset`` (default MCC), then the given overrides.

    Same bounds and messages as the dashboard (:class:`explorer.state.DashboardState`): a value out of
    range raises ``ValueError`` naming the parameter, its value and the valid range. ``None`` means
    "take the preset's value".
    """
    from .presets import DEFAULT_PRESET, PRESETS
    from .state import UNITS, DashboardState, parse_entry

    unknown = set(overrides) - set(PARAMETERS)
    if unknown:
        raise TypeError(f"unknown parameter(s) {sorted(unknown)}; valid: {', '.join(PARAMETERS)}")
    preset = DEFAULT_PRESET if preset is None else preset
    _choice("preset", preset, PRESETS)
    state = DashboardState()
    state.apply_preset(preset)
    out = {"preset": preset, **{k: getattr(state, k) for k in PARAMETERS}}
    for name, value in overrides.items():
        if value is None:
            continue
        if name in _NUMERIC:
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
                raise ValueError(f"{name} = {value!r} is not a number; expected a real number in "
                                 f"{UNITS.get(name) or '[-]'}")
            x, msg = parse_entry(state, name, repr(float(value)))
            if x is None:
                raise ValueError(msg)
            out[name] = x
        else:
            opts = state.param[name].objects
            out[name] = _choice(name, value, opts)
    return out


def _choice(name: str, value, options):
    """``value`` if it is one of ``options``; otherwise a ValueError naming them all."""
    opts = list(options)
    if value not in opts:
        shown = repr(str(value)) if isinstance(value, str) else repr(value)
        raise ValueError(f"{name} = {shown} is not valid; valid values: {', '.join(map(str, opts))}")
    return value


# --------------------------------------------------------------------------------------- embedded data
def _bank(criterion: str, ref) -> dict:
    """The master curve of ``criterion`` on the reference collision's velocity axis (SI)."""
    from physics import closed_forms, master
    from physics.reduced import beta as beta_of, time_scale

    geom = ref.geometry
    B0 = float(beta_of(geom, ref.material.D, 1.0))  # c0 k0^(-3/5) [s^(1/5) m^(-1/5)]
    b, eps, tau_star, x_star = master.sample(criterion, per_decade=SAMPLE_PER_DECADE)
    v0 = (b / B0) ** 5
    T0 = np.asarray(time_scale(geom, v0), float)
    small = np.where(b <= 0.3, 1.0 - closed_forms.one_minus_eps_small_damping(b), np.nan)
    p = -5.0 / 3.0 if criterion == "force" else -5.0  # eps ~ beta^p  <=>  v^(-1/3) or v^(-1)
    large = np.where(b >= 3.0, eps[-1] * (b / b[-1]) ** p, np.nan)
    return {"beta": b, "eps": eps, "tau_star": tau_star, "x_star": x_star, "v0": v0, "tau0": T0 * tau_star,
            "tau_el0": closed_forms.TAU_ELASTIC * T0, "eps_small": small, "eps_large": large}


def trace_tables() -> dict:
    """The HKK trace tables of both criteria as embedded in the page: ``{criterion: columns}``."""
    from . import clientside

    return {c: clientside.trace_columns("hkk", c, dtype=TRACE_DTYPE) for c in ("force", "overlap")}


# --------------------------------------------------------------------------------------- JavaScript
#: Helpers shared by every callback (after ``explorer.clientside.shift_factors_js``): number formats
#: that mirror :func:`explorer.state.format_si` and the rule text of :func:`physics.scaling.shift`.
PAGE_JS = r"""
function fmt_g(x, p) {            // Python's f"{x:.{p}g}"
  if (x === 0) return "0";
  if (!isFinite(x)) return String(x);
  const [m, e] = x.toExponential(p - 1).split("e");
  const ex = parseInt(e, 10);
  if (ex < -4 || ex >= p) {
    let mm = m.includes(".") ? m.replace(/0+$/, "").replace(/\.$/, "") : m;
    return mm + "e" + (ex < 0 ? "-" : "+") + String(Math.abs(ex)).padStart(2, "0");
  }
  let f = x.toFixed(Math.max(0, p - 1 - ex));
  if (f.includes(".")) f = f.replace(/0+$/, "").replace(/\.$/, "");
  return f;
}
function fmt_si(x, digits) {      // explorer.state.format_si
  if (x === null || x === undefined || !isFinite(x)) return "\u2014";
  if (x === 0) return "0";
  const r = Number(x.toPrecision(digits));
  if (Math.abs(x) >= 1e-3 && Math.abs(x) < 1e5) return fmt_g(r, 12);
  let [m, e] = r.toExponential(digits - 1).split("e");
  if (m.includes(".")) m = m.replace(/0+$/, "").replace(/\.$/, "");
  return m + "e" + parseInt(e, 10);
}
function fmt_html(x, digits) {    // explorer.state.format_html
  const s = fmt_si(x, digits);
  if (!s.includes("e")) return s;
  const [m, e] = s.split("e");
  return m + "\u00d710<sup>" + e.replace("-", "\u2212") + "</sup>";
}
function num(x) {                 // physics.scaling._num
  if (Math.abs(x - Math.round(x)) < 1e-9 * Math.max(1.0, x)) {
    const r = Math.round(x);
    if (x < 1e4) return String(r);
    const digits = BigInt(r).toString();
    let out = "";
    for (let i = 0; i < digits.length; i++) {
      if (i > 0 && (digits.length - i) % 3 === 0) out += "\u2009";
      out += digits[i];
    }
    return out;
  }
  return fmt_g(x, 4);
}
function describe(f, axis) {      // physics.scaling.describe_factor
  if (Math.abs(Math.log(f)) < 1e-12) return "unchanged";
  const word = axis === "v" ? (f > 1 ? "up" : "down") : (f > 1 ? "right" : "left");
  return word + " by " + num(f > 1 ? f : 1.0 / f);
}
function shift_rule(b, n, s, u) { // physics.scaling.shift(...).rule
  const bits = [];
  for (const k of ["E", "D", "d", "rho"]) {
    if (b[k] !== n[k]) bits.push(b[k] > 0 ? k + " x" + num(n[k] / b[k]) : k + " " + fmt_g(n[k], 6));
  }
  if (b.nu !== n.nu) bits.push("nu " + fmt_g(b.nu, 6) + "->" + fmt_g(n.nu, 6));
  if (b.target !== n.target) bits.push("target " + b.target + "->" + n.target);
  const parts = [describe(u, "v"), describe(s, "h")].filter((p) => p !== "unchanged");
  return (bits.length ? bits.join(", ") : "no change") + ": eps(v) " + describe(s, "h") + "; tau(v) "
    + (parts.length ? parts.join(", ") : "unchanged");
}
function interp(bank, beta) {     // cubic Lagrange in ln(beta) on the uniform embedded grid
  const B = bank.beta, n = B.length;
  const u0 = Math.log(B[0]), h = (Math.log(B[n - 1]) - u0) / (n - 1);
  const x = (Math.log(beta) - u0) / h;
  if (x < 0) return [1.0 - C1 * beta, TAU_EL, X_EL, "below"];  // near-elastic limit, error O(beta^2)
  if (x > n - 1) return [NaN, NaN, NaN, "above"];
  const i = Math.min(Math.max(Math.floor(x) - 1, 0), n - 4);
  const out = [0, 0, 0];
  const cols = [bank.eps, bank.tau_star, bank.x_star];
  for (let j = 0; j < 4; j++) {
    let w = 1.0;
    for (let k = 0; k < 4; k++) if (k !== j) w *= (x - (i + k)) / (j - k);
    for (let c = 0; c < 3; c++) out[c] += w * Math.log(cols[c][i + j]);
  }
  return [Math.exp(out[0]), Math.exp(out[1]), Math.exp(out[2]), "inside"];
}
"""

#: ``hkk_anim_update(an, tr, g)``: the animation of a trace, as :meth:`explorer.animation.Animation.update`
#: lays it out (frames by :data:`explorer.clientside.FRAMES_JS`, magnification, ranges, bodies, texts).
ANIM_JS = r"""
function hkk_magnification(x) {   // explorer.animation.nice_magnification
  if (!isFinite(x) || x <= 1) return 1.0;
  const k = Math.floor(Math.log10(x));
  for (const m of [5, 2, 1]) { if (m * Math.pow(10, k) <= x * (1 + 1e-12)) return m * Math.pow(10, k); }
  return Math.pow(10, k);
}
function hkk_anim_update(an, tr, g) {
  const unit = g.d >= 1e-3 ? 1e-3 : (g.d >= 1e-6 ? 1e-6 : 1e-9);
  const uname = g.d >= 1e-3 ? "mm" : (g.d >= 1e-6 ? "µm" : "nm");
  const M = hkk_magnification(ANIM.overlap_drawn * g.d / g.dmax);
  const F = hkk_frames(tr, {te: g.te, dmax: g.dmax, d: g.d, target: g.target, mag: M, unit: unit,
                            pre: ANIM.pre, post: ANIM.post, n: ANIM.n});
  const r = F.r, n = F.t.length, free = ANIM.free.includes(g.target), flat = ANIM.flat.includes(g.target);
  let gap = 0;
  for (let i = 0; i < n; i++) {
    const rel = free ? 2 * (F.x1[i] + r) : F.x1[i] + r;
    gap = Math.max(gap, Math.abs(rel));
  }
  const half_x = free ? 2 * r + 0.5 * gap + 0.25 * r : 2 * r + gap + 0.25 * r;
  let x_lo = free ? -half_x : -2 * r - gap - 0.25 * r, x_hi = free ? half_x : 2 * r + 0.7 * r;
  if (g.target === "plane") x_hi = 1.6 * r;
  const span = x_hi - x_lo, half_y = 0.5 * span * ANIM.h / ANIM.w;
  an.fig.x_range.start = x_lo; an.fig.x_range.end = x_hi;
  an.fig.y_range.start = -half_y; an.fig.y_range.end = half_y;
  an.sph.data = {x: [F.x1[0]], y: [0.0], r: [r]};
  if (flat) {
    const bl = r * (g.target === "free-cylinder" ? 4.0 / 3.0 : 0.9), h = g.target === "free-cylinder" ? r : 2 * half_y;
    an.box.data = {left: [F.x2[0]], right: [F.x2[0] + bl], bottom: [-h], top: [h]};
    an.tsph.data = {x: [], y: [], r: []};
  } else {
    an.box.data = {left: [], right: [], bottom: [], top: []};
    an.tsph.data = {x: [F.x2[0]], y: [0.0], r: [r]};
  }
  if (g.target === "plane") an.support.data = {left: [0.9 * r], right: [x_hi], bottom: [-2 * half_y], top: [2 * half_y]};
  else if (g.target === "fixed-sphere") an.support.data = {left: [1.85 * r], right: [x_hi], bottom: [-0.45 * r], top: [0.45 * r]};
  else an.support.data = {left: [], right: [], bottom: [], top: []};
  an.com.data = free ? {x: [0.5 * (F.x1[0] + F.x2[0] + (g.target === "free-cylinder" ? 2 * r / 3 : 0.0))],
                        y: [-0.86 * half_y], text: [ANIM.com_text]} : {x: [], y: [], text: []};
  // the energy bars: physics.energy.table_energy_at of the same table trace, at the frames' times
  const E = hkk_energy(g.P, F.t, ANIM.energy_panels);
  an.frames.data = {t: F.t, x1: F.x1, x2: F.x2, delta_n: F.delta_n, force_n: F.force_n, kin: E.kin, el: E.el, dis: E.dis};
  an.eps2.location = g.eps * g.eps;
  an.energy_fig.title.text = "Energy / initial kinetic energy\nkinetic at separation: \u03b5\u00b2 = "
    + (g.eps * g.eps).toFixed(3) + " (dashed)";
  const t0 = an.clock.data.t[0], t_now = Math.min(Math.max(t0, F.t[0]), F.t[n - 1]);
  an.clock.data = {t: [t_now, t_now], playing: [0, 0], x: [x_lo + 0.03 * span, x_lo + 0.03 * span],
                   y: [0.97 * half_y, 0.86 * half_y], text: ["", ""]};
  an.slider.start = F.t[0]; an.slider.end = F.t[n - 1];
  an.slider.value = Math.min(Math.max(an.slider.value, F.t[0]), F.t[n - 1]);
  an.meta.data = {mag: [M], unit: [unit], r: [r], flat: [flat ? 1 : 0], t_end: [g.te], tmin: [F.t[0]],
                  tmax: [F.t[n - 1]], step: [(F.t[n - 1] - F.t[0]) / 100],
                  box_len: [r * (g.target === "free-cylinder" ? 4.0 / 3.0 : 0.9)], ghost_x: [F.ghost_x],
                  sep_text: ["separated at t/T = " + g.te.toFixed(3) + ", no force\nresidual δ = "
                             + F.delta_end_rel.toFixed(2) + " δmax (hatched)"], energy: [1], rmax: [ANIM.rmax[g.target]]};
  an.fig.title.text = ANIM.titles[g.target] + ", d = " + fmt_g(2 * r, 3) + " " + uname
    + "\noverlap and gap drawn × " + fmt_g(M, 6);  // as the served page writes it (f"{M:g}")
  an.xaxis.axis_label = "position [" + uname + "], sizes to scale";
  an.values.text = "T = " + fmt_g(g.T, 3) + " s   ε = " + g.eps.toFixed(3);
}
"""

#: Body of the one ``CustomJS`` attached to every control and to ``DocumentReady``.
UPDATE_JS = r"""
const P = state.data;
const LOGS = [["E", sE], ["D", sD], ["d", sd], ["rho", srho], ["v", sv]];
if (cb_obj === reset_w || (cb_obj && cb_obj.origin === reset_w)) {  // js_on_event hands over the ButtonClick event
  for (const k in EXPORTED) P[k][0] = EXPORTED[k];
  for (const [k, w] of LOGS) w.value = Math.log10(P[k][0]);
  snu.value = P.nu[0];
  target_w.active = TARGET_KEYS.indexOf(P.target[0]);
  crit_w.active = CRITERIA.indexOf(P.criterion[0]);
} else if (cb_obj === target_w) {
  P.target[0] = TARGET_KEYS[target_w.active];
} else if (cb_obj === crit_w) {
  P.criterion[0] = CRITERIA[crit_w.active];
} else if (cb_obj === snu) {
  if (Math.abs(P.nu[0] - snu.value) > 1e-12) P.nu[0] = Math.round(snu.value * 1000) / 1000;
} else {
  for (const [k, w] of LOGS) {  // a moved log slider: its value rounded to 3 figures, as on the server
    if (cb_obj === w && Math.abs(Math.log10(P[k][0]) - w.value) > 1e-9) {
      P[k][0] = Number(Math.pow(10, w.value).toPrecision(3));
    }
  }
}
const crit = P.criterion[0];
const bank = (crit === "force" ? bank_force : bank_overlap).data;
const cur = {E: P.E[0], nu: P.nu[0], rho: P.rho[0], d: P.d[0], D: P.D[0], P: P.D[0], target: P.target[0]};
const f = law_shift(REF, cur, X);
const s = f[0], u = f[1];
const n = bank.beta.length;
const v = new Float64Array(n), tau = new Float64Array(n), tau_el = new Float64Array(n);
for (let i = 0; i < n; i++) {
  v[i] = bank.v0[i] * s; tau[i] = bank.tau0[i] * u; tau_el[i] = bank.tau_el0[i] * u;
}
src.data = {v: v, eps: bank.eps, tau: tau, tau_el: tau_el, v0: bank.v0, tau0: bank.tau0, beta: bank.beta,
            eps_small: bank.eps_small, eps_large: bank.eps_large};
// tau axis: fitted to the visible part of the current and the elastic curve (explorer.clientside)
hkk_tau_axis(v, tau, tau_el, VWIN, tau_y, false);
// the shift arrow joins equal-beta points, reference -> current, near the middle of the window
let best = 0, bd = Infinity;
for (let i = 0; i < n; i++) {
  const dd = Math.abs(Math.log(v[i] / VMID));
  if (dd < bd) { bd = dd; best = i; }
}
const moved = Math.abs(Math.log(s)) > 1e-12 || Math.abs(Math.log(u)) > 1e-12;
arrow_eps.data = moved ? {x0: [bank.v0[best]], y0: [bank.eps[best]], x1: [v[best]], y1: [bank.eps[best]]}
                       : {x0: [], y0: [], x1: [], y1: []};
arrow_tau.data = moved ? {x0: [bank.v0[best]], y0: [bank.tau0[best]], x1: [v[best]], y1: [tau[best]]}
                       : {x0: [], y0: [], x1: [], y1: []};
const rule_text = shift_rule(REF, cur, s, u);
P.rule[0] = rule_text; P.s[0] = s; P.u[0] = u;
shift_label.x = v[best]; shift_label.y = bank.eps[best];
shift_label.text = moved ? "eps(v) " + describe(s, "h") : "";
rule.text = "<b>Table II shift from the preset (grey curves):</b> " + rule_text
  + " <span class='hkk-note'>(s = " + fmt_si(s, 4) + ", u = " + fmt_si(u, 4) + ")</span>";
// the traced collision: beta exact, eps/tau/delta_max interpolated from the embedded master curve
const vt = P.v[0];
const beta = B0 * Math.pow(vt / s, X.ev);
const q = interp(bank, beta);
const T = u * Math.pow(K0, -0.4) * Math.pow(vt / s, -0.2);
const L = u * s * Math.pow((vt / s) * (vt / s) / K0, 0.4);
P.beta[0] = beta;
// the traced collision from the trace table at this beta: trace, readout values and animation
const tspec = TSPECS[crit];
const PT = beta <= tspec.hi ? hkk_trace_point((crit === "force" ? ttab_force : ttab_overlap).data, tspec, beta) : null;
let rows;
if (PT !== null) {
  const c = hkk_trace_sample(PT, TRACE_POINTS);
  const xe = c.delta[c.delta.length - 1];
  P.eps[0] = PT.eps; P.tau[0] = T * PT.tau; P.delta_max[0] = L * PT.xm; P.delta_end[0] = L * PT.xm * xe;
  P.t_end[0] = PT.tau;
  marker.data = {v: [vt], eps: [PT.eps], tau: [T * PT.tau]};
  rows = [["v", fmt_html(vt, 4), "m/s", "traced"], ["\u03b2", fmt_html(beta, 4), "", "exact"],
          ["\u03b5", fmt_html(PT.eps, 5), "", "trace table"], ["\u03c4", fmt_html(T * PT.tau, 4), "s", "trace table"],
          ["\u03b4max", fmt_html(L * PT.xm, 4), "m", "trace table"], ["T", fmt_html(T, 4), "s", "time unit"],
          ["\u03b4 at separation", fmt_html(L * PT.xm * xe, 4), "m", "trace table"]];
  trace_src.data = c;
  trace_end.data = {t: [PT.tau], y: [xe]};
  end_span.location = PT.tau;
  trace_x.start = 0; trace_x.end = hkk_trace_axis_end(PT.tau);
  end_label.text = "end of contact (" + (crit === "force" ? "F = 0" : "\u03b4 = 0") + ") at t/T = "
    + PT.tau.toFixed(3) + "\nresidual \u03b4/\u03b4max = " + xe.toFixed(3);
  trace_note.text = "<b>Trace:</b> at \u03b2 = " + fmt_si(beta, 4) + " from the embedded trace table "
    + "(a normalised trace depends on \u03b2 only), the same interpolation as the live dashboard's.";
  if (anim_frames.data.t.length) {
    hkk_anim_update({frames: anim_frames, meta: anim_meta, sph: anim_sph, tsph: anim_tsph, box: anim_box,
                     support: anim_support, com: anim_com, clock: anim_clock, slider: anim_slider, fig: anim_fig,
                     xaxis: anim_xaxis, values: anim_values, energy_fig: anim_energy_fig, eps2: anim_eps2},
                    c, {te: PT.tau, dmax: L * PT.xm, d: cur.d, target: cur.target, T: T, eps: PT.eps, P: PT});
  }
} else {
  P.eps[0] = q[0]; P.tau[0] = T * q[1]; P.delta_max[0] = L * q[2];
  marker.data = {v: [vt], eps: [q[0]], tau: [T * q[1]]};
  rows = [["v", fmt_html(vt, 4), "m/s", "traced"], ["\u03b2", fmt_html(beta, 4), "", "exact"],
          ["\u03b5", fmt_html(q[0], 5), "", "master curve"], ["\u03c4", fmt_html(T * q[1], 4), "s", "master curve"],
          ["\u03b4max", fmt_html(L * q[2], 4), "m", "master curve"], ["T", fmt_html(T, 4), "s", "time unit"]];
  trace_note.text = "<b>No trace:</b> \u03b2 = " + fmt_si(beta, 4) + " is above the embedded trace table ("
    + fmt_si(tspec.hi, 3) + " for this end criterion); run <code>explorer serve</code>.";
}
let body = "";
for (const [a, b, c, d] of rows) {
  body += "<tr><td>" + a + "</td><td class='val'>" + b + "</td><td class='unit'>" + c
        + "</td><td class='unit'>" + d + "</td></tr>";
}
const where = q[3] === "inside" ? "" : (q[3] === "below"
  ? "<div class='hkk-note'>\u03b2 below the master curve: near-elastic limit 1\u2212\u03b5 = C\u2081\u03b2.</div>"
  : "<div class='hkk-note'>\u03b2 above the embedded table: no value (run <code>explorer serve</code>).</div>");
readout.text = "<table class='hkk-readout'>" + body + "</table>" + where
  + "<div class='hkk-note'>From the embedded trace table at the exact \u03b2 (the served dashboard's "
  + "interpolation). The curves are exact rescalings of the master curve.</div>";
"""

#: Extra page head: a description, a provenance comment and the page background (no external file).
_TEMPLATE = """
{% block preamble %}
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="description" content="{{ description | e }}">
<!-- {{ provenance }} -->
{% endblock %}
{% block postamble %}
<style>html, body { background: {{ page_bg }}; } body { padding: 10px 14px; margin: 0; }
@media (max-width: 600px) { body { padding: 4px; } }</style>
{% endblock %}
"""


#: Tour steps read out as text on the static page (the figure's first steps, in the paper's order).
GUIDE_STEPS = ("fig2", "fig3", "table1", "fig1")


def guide_html() -> str:
    """"What am I seeing?" and a guided reading of the figure, as plain text without links.

    A student opens the file without the server: the tour's first steps (:mod:`explorer.tour`)
    are written out, each with what to look at on this page.
    """
    from . import tour

    items = "".join(f"<li><b>{html.escape(tour.step(k).title)}.</b> {tour.step(k).caption}</li>" for k in GUIDE_STEPS)
    return (
        "<div class='hkk-sec'>What am I seeing?</div><div class='hkk-note' style='color:#1f2933'>"
        "A sphere hits a target and bounces back slower. The left plot, &epsilon;(v), is the rebound speed over "
        "the impact speed against the impact speed v; the right plot, &tau;(v), is how long the bodies touch. "
        "The blue curve is the collision set by the sliders, the wide grey curve beneath it the preset it "
        "started from; the pink dot is the traced collision, followed in time in Fig. 1 and the animation "
        "below. Changing a material, the size or the target only <i>slides</i> the curves (the arrow and the "
        "sentence above the plots give the shift, Table II of the paper).</div>"
        "<div class='hkk-sec'>Reading the figure, step by step</div>"
        f"<ol class='hkk-note hkk-guide' style='color:#1f2933;margin:4px 0;padding-left:1.4em'>{items}</ol>")


# --------------------------------------------------------------------------------------- document
@dataclass(frozen=True)
class _Page:
    document: object
    parameters: dict
    created: str
    version: str
    query: str
    title: str = field(default="HKK collision explorer (static export)")


def _log_slider(title, lo, hi, value, name, width=300):
    from bokeh.models import CustomJSTickFormatter, Slider

    fmt = CustomJSTickFormatter(code=PAGE_JS + "return fmt_si(Number(Math.pow(10, tick).toPrecision(3)), 3);")
    return Slider(title=title, start=math.log10(lo), end=math.log10(hi), step=0.01, value=math.log10(value),
                  format=fmt, width=width, name=name, bar_color=BLUE, margin=(2, 6, 6, 6))


def build_document(*, now: _dt.datetime | None = None, preset: str | None = None, **params) -> _Page:
    """Build the page's Bokeh document (no file written). See :func:`export_html` for the parameters."""
    from bokeh.document import Document
    from bokeh.events import DocumentReady
    from bokeh.layouts import column, row
    from bokeh.models import Button, ColumnDataSource, CustomJS, Div, InlineStyleSheet, Label, RadioButtonGroup, Slider

    import physics
    from physics import closed_forms, energy, laws, reduced, scaling
    from physics.api import Collision, Material

    from . import animation, clientside, figures, store, trace_axis
    from .presets import PRESETS
    from .state import DashboardState, format_si
    from .figures import V_WINDOW, target_icon
    from .layout import MAIN_BASIS, PLOT_BASIS, SIDEBAR_BASIS, WRAP, flex_item

    p = resolve_parameters(preset, **params)
    pre = PRESETS[p["preset"]]
    ref = Collision(Material(E=pre.E, nu=pre.nu, rho=pre.rho, D=pre.D), d=pre.d, target=pre.target)
    cur = Collision(Material(E=p["E"], nu=p["nu"], rho=p["rho"], D=p["D"]), d=p["d"], target=p["target"])
    sh = scaling.shift(ref, cur)  # also refuses parameter sets without a Table II shift
    now = now or _dt.datetime.now(_dt.timezone.utc)
    created = now.strftime("%Y-%m-%d %H:%M UTC")
    version = physics.__version__
    st = DashboardState()
    st.param.update(**{k: p[k] for k in ("preset",) + PARAMETERS})
    query = st.query()

    banks = {c: ColumnDataSource(data=_bank(c, ref), name=f"bank_{c}") for c in ("force", "overlap")}
    b0 = banks[p["criterion"]].data
    src = ColumnDataSource(data={"v": b0["v0"] * sh.v_factor, "eps": b0["eps"], "tau": b0["tau0"] * sh.tau_factor,
                                 "tau_el": b0["tau_el0"] * sh.tau_factor, "v0": b0["v0"], "tau0": b0["tau0"],
                                 "beta": b0["beta"], "eps_small": b0["eps_small"], "eps_large": b0["eps_large"]},
                           name="curves")
    state = ColumnDataSource(data={**{k: [p[k]] for k in PARAMETERS}, "rule": [sh.rule], "s": [sh.v_factor],
                                   "u": [sh.tau_factor], "beta": [math.nan], "eps": [math.nan],
                                   "tau": [math.nan], "delta_max": [math.nan], "delta_end": [math.nan],
                                   "t_end": [math.nan]},
                             name="state")
    arrow_eps = ColumnDataSource(data={k: [] for k in ("x0", "y0", "x1", "y1")}, name="arrow_eps")
    arrow_tau = ColumnDataSource(data={k: [] for k in ("x0", "y0", "x1", "y1")}, name="arrow_tau")
    marker = ColumnDataSource(data={"v": [], "eps": [], "tau": []}, name="marker")
    ttabs = {c: ColumnDataSource(data=cols, name=f"trace_table_{c}") for c, cols in trace_tables().items()}
    trace_src = ColumnDataSource(data={k: [] for k in ("t", "delta", "ddelta", "F_el", "F_dis", "F_total")},
                                 name="trace")
    trace_end = ColumnDataSource(data={"t": [], "y": []}, name="trace_end")

    # ---- figures ------------------------------------------------------------------------------
    eps_fig = figures.eps_figure(src, src, marker, arrow_eps, ref_x="v0",
                                 large_label="large v: \u03b5 \u221d v^\u22121/3 (F=0) or v^\u22121 (\u03b4=0)").fig
    shift_label = Label(x=1.0, y=1.0, text="", text_font_size="10pt", text_color=INK, y_offset=8,
                        text_align="center", background_fill_color="white", background_fill_alpha=0.8,
                        name="eps_shift_label")
    eps_fig.add_layout(shift_label)
    tau_fig = figures.tau_figure(src, src, marker, arrow_tau, x_range=eps_fig.x_range, ref_x="v0", ref_y="tau0").fig
    tf = figures.trace_figure(trace_src, trace_end, title="Fig. 1 \u2014 overlap, rate and forces\n(each over its maximum)")
    trace_fig, end_span, end_label = tf.fig, tf.end_span, tf.end_label
    trace_fig.styles = flex_item(PLOT_BASIS, 2)

    # ---- controls -----------------------------------------------------------------------------
    bounds = {k: DashboardState.param[k].bounds for k in _NUMERIC}
    sE = _log_slider("E \u2014 Young's modulus [Pa]", *bounds["E"], p["E"], "slider_E")
    sD = _log_slider("D \u2014 damping constant [Pa s]", *bounds["D"], p["D"], "slider_D")
    sd = _log_slider("d \u2014 sphere diameter [m]", *bounds["d"], p["d"], "slider_d")
    srho = _log_slider("\u03c1 \u2014 density [kg/m\u00b3]", *bounds["rho"], p["rho"], "slider_rho")
    sv = _log_slider("v \u2014 traced impact velocity [m/s]", *bounds["v"], p["v"], "slider_v")
    snu = Slider(title="\u03bd \u2014 Poisson's ratio [-]", start=0.0, end=0.49, step=0.01, value=p["nu"], width=300,
                 name="slider_nu", bar_color=BLUE, margin=(2, 6, 6, 6))
    tkeys = list(physics.TARGETS)
    tlabels = [f"{t.letter} \u00b7 {t.label.split(' (')[0]}" for t in physics.TARGETS.values()]
    target_w = RadioButtonGroup(labels=tlabels, active=tkeys.index(p["target"]), orientation="vertical",
                                width=190, name="target", margin=(4, 6))
    crits = list(physics.CRITERIA)
    crit_labels = {"force": "F = 0 (correct)", "overlap": "\u03b4 = 0 (paper)"}
    crit_w = RadioButtonGroup(labels=[crit_labels.get(c, c) for c in crits], active=crits.index(p["criterion"]),
                              width=300, name="criterion", margin=(4, 6))
    reset_w = Button(label="Reset to the exported state", width=300, name="reset", margin=(8, 6, 4, 6))

    # ---- texts --------------------------------------------------------------------------------
    sheet = InlineStyleSheet(css=CSS)  # one stylesheet model, referenced by every text

    def div(text, **kw):
        return Div(text=text, stylesheets=[sheet], **kw)

    rule = div("", name="rule", sizing_mode="stretch_width", css_classes=["hkk-rule"])
    readout = div("", name="readout", sizing_mode="stretch_width")
    trace_note = div("", name="trace_note", sizing_mode="stretch_width")

    geom = ref.geometry
    consts = {
        "REF": {"E": pre.E, "nu": pre.nu, "rho": pre.rho, "d": pre.d, "D": pre.D, "P": pre.D, "target": pre.target},
        # the page's law (the default) rescales by its registry exponents (Table II)
        "X": clientside.shift_exponents(laws.DEFAULT),
        "EXPORTED": {k: p[k] for k in PARAMETERS}, "K0": geom.k,
        "B0": float(reduced.beta(geom, pre.D, 1.0)), "C1": closed_forms.C1_SMALL_DAMPING,
        "TAU_EL": closed_forms.TAU_ELASTIC, "X_EL": closed_forms.X_MAX_ELASTIC,
        "TARGET_KEYS": tkeys, "CRITERIA": crits, "VMID": math.sqrt(V_WINDOW[0] * V_WINDOW[1]), "VWIN": list(V_WINDOW),
        "SAMPLE_PER_DECADE": SAMPLE_PER_DECADE, "TRACE_POINTS": TRACE_POINTS,
        "TSPECS": {c: clientside.trace_spec("hkk", c) for c in ("force", "overlap")},
        "ANIM": {"pre": animation.PRE, "post": animation.POST, "n": animation.N_FRAMES, "w": animation.FRAME_W,
                 "h": animation.FRAME_H, "overlap_drawn": animation.OVERLAP_DRAWN, "energy_panels": energy.PANELS,
                 "flat": list(animation.FLAT_TARGETS), "free": list(animation.FREE_TARGETS),
                 "com_text": animation.COM_TEXT, "rmax": {k: animation.radius_over_width(k) for k in physics.TARGETS}, "titles": {k: f"{t.letter} \u00b7 {t.label.split(' (')[0]}" for k, t in physics.TARGETS.items()}},
    }
    tr0, e0 = store.trace_with_energy(E=p["E"], nu=p["nu"], rho=p["rho"], D=p["D"], d=p["d"], target=p["target"],
                                      criterion=p["criterion"], v=p["v"], points=TRACE_POINTS)
    anim = animation.Animation(tr0, p["target"], d=p["d"], energy=e0)
    code = (clientside.shift_factors_js()
            + "".join(f"const {k} = {json.dumps(v)};\n" for k, v in consts.items()) + PAGE_JS
            + clientside.TRACE_JS + trace_axis.JS + clientside.FRAMES_JS + clientside.ENERGY_JS + ANIM_JS + UPDATE_JS)
    cb = CustomJS(code=code, args=dict(
        state=state, bank_force=banks["force"], bank_overlap=banks["overlap"], src=src, arrow_eps=arrow_eps,
        arrow_tau=arrow_tau, marker=marker, trace_src=trace_src, trace_end=trace_end,
        ttab_force=ttabs["force"], ttab_overlap=ttabs["overlap"], anim_frames=anim.frames, anim_meta=anim.meta,
        anim_sph=anim.sph, anim_tsph=anim.tsph, anim_box=anim.box, anim_support=anim.support, anim_com=anim.com,
        anim_clock=anim.clock, anim_slider=anim.slider, anim_fig=anim.fig, anim_xaxis=anim.fig.xaxis[0], anim_values=anim.values_label,
        anim_energy_fig=anim.energy_fig, anim_eps2=anim.eps2_span,
        end_span=end_span, end_label=end_label, shift_label=shift_label, rule=rule, readout=readout,
        trace_note=trace_note, tau_y=tau_fig.y_range, trace_x=trace_fig.x_range, sE=sE, sD=sD, sd=sd, srho=srho, snu=snu, sv=sv, target_w=target_w, crit_w=crit_w,
        reset_w=reset_w))
    for w in (sE, sD, sd, srho, snu, sv):
        w.js_on_change("value", cb)
    target_w.js_on_change("active", cb)
    crit_w.js_on_change("active", cb)
    reset_w.js_on_event("button_click", cb)

    # ---- page ---------------------------------------------------------------------------------
    def fmt(k):
        from .state import UNITS

        unit = UNITS.get(k, "")
        return f"{format_si(p[k], 6)}{(' ' + html.escape(unit)) if unit else ''}"

    sym = {"rho": "\u03c1", "nu": "\u03bd (Poisson)", "v": "v (traced)"}
    prows = "".join(f"<tr><td>{sym.get(k, k)}</td><td><b>{fmt(k)}</b></td></tr>" for k in _NUMERIC)
    prows += (f"<tr><td>target</td><td><b>{html.escape(p['target'])}</b></td></tr>"
              f"<tr><td>end</td><td><b>{html.escape(p['criterion'])}</b></td></tr>")
    header = div(
        "<p class='hkk-title'>Viscoelastic sphere collisions &mdash; the HKK model "
        "<span class='hkk-badge'>static export</span></p>"
        "<p class='hkk-sub'>Antypov, Elliott &amp; Hancock, Phys. Rev. E 84, 021303 (2011) &middot; SI units "
        f"&middot; exported {created} by <code>explorer export</code>, hkk-explorer physics {version}</p>",
        sizing_mode="stretch_width", styles={**CARD, "padding": "10px 14px"}, name="header")
    icons = "".join(f"<div style='height:31.5px;display:flex;align-items:center'>{target_icon(k, 40)}</div>"
                    for k in tkeys)
    about = div(
        "<div class='hkk-sec'>What this file is</div>"
        "<div class='hkk-note'>One self-contained HTML file: every script and style is inside it and it makes "
        "<b>no network request</b>. The sliders, the target and the end criterion rescale the embedded master "
        "curve in your browser by the exact Table II factors: without gravity or cohesion &epsilon; depends on "
        "&beta; only, so the curves are exact, not interpolated.</div>"
        f"<div class='hkk-sec'>Exported parameters</div><div class='hkk-note'>preset <b>{html.escape(pre.label)}</b>"
        f" (reference, grey)<table class='hkk-params'>{prows}</table></div>"
        "<div class='hkk-sec'>Live dashboard</div><div class='hkk-note'>For gravity and cohesion "
        "run <code>explorer serve</code> and open the address it prints with this query string:<br>"
        f"<code style='word-break:break-all'>{html.escape(query)}</code></div>",
        width=330, name="about")
    left_out = div(
        "<div class='hkk-warn hkk-note'><b>Not in this file:</b> gravity and cohesion (JKR). Each changes the "
        "<i>shape</i> of &epsilon;(v), not only its position, so no rescaling can give it: they need the Python "
        "backend (<code>explorer serve</code>).</div>", width=330, name="left_out")

    guide = div(guide_html(), name="guide", sizing_mode="stretch_width", styles={**CARD, "padding": "8px 14px"},
                 margin=(8, 6))

    def sec(t):
        return div(f"<div class='hkk-sec'>{t}</div>", width=320, margin=(6, 6, 0, 6))

    sidebar = column(
        sec("Material"), sE, sD, srho, snu, sec("Size and target (Table I)"), sd,
        row(target_w, div(icons, width=60, margin=(4, 2))), sec("End of collision (Sec. III C)"), crit_w,
        sec("Traced collision (Fig. 1, readout)"), sv, reset_w, left_out, about,
        styles={**CARD, **flex_item(SIDEBAR_BASIS, 1, 0)}, margin=(8, 6), sizing_mode="stretch_width")
    readout_card = column(div("<div class='hkk-sec'>Readout at the traced v</div>", sizing_mode="stretch_width"),
                          readout, trace_note, styles={**CARD, "flex": "1 1 340px"}, margin=(6, 6),
                          sizing_mode="stretch_width")
    wrap = dict(styles=WRAP, sizing_mode="stretch_width")
    main = column(guide, row(rule, styles=CARD, margin=(8, 6), sizing_mode="stretch_width"),
                  row(eps_fig, tau_fig, margin=(6, 6), styles={**CARD, **WRAP}, sizing_mode="stretch_width"),
                  row(trace_fig, readout_card, **wrap), sizing_mode="stretch_width",
                  styles=flex_item(MAIN_BASIS, 100, 1))
    body = [header, row(sidebar, main, **wrap), _animation_section(anim, div)]
    root = column(*body, name="root", styles={"background": PAGE_BG}, sizing_mode="stretch_width")
    doc = Document()
    doc.add_root(root)
    doc.js_on_event(DocumentReady, cb)
    doc.title = "HKK collision explorer (static export)"
    return _Page(document=doc, parameters=p, created=created, version=version, query=query)


def _animation_section(anim, div):
    """The teaching animation (:class:`explorer.animation.Animation`): its frames follow the controls."""
    from bokeh.layouts import column

    note = div("<div class='hkk-sec'>Animation of the traced collision</div><div class='hkk-note'>"
                "Its frames are computed in your browser from the embedded trace table at the traced v: they "
                "follow every slider, the target and the end criterion.</div>", sizing_mode="stretch_width")
    return column(note, anim.layout, styles=CARD, margin=(6, 6), name="animation", sizing_mode="stretch_width")


def render_html(*, now: _dt.datetime | None = None, **params) -> str:
    """The page as a string (see :func:`export_html`)."""
    return _render(now=now, **params)[0]


def _render(*, now=None, **params):
    page = build_document(now=now, **params)
    desc = (f"HKK collision explorer, static export of {page.created}, physics {page.version}; "
            f"parameters {page.query}")
    prov = (f"hkk-explorer static export | created {page.created} | physics {page.version} | "
            f"parameters {page.query} | live dashboard: explorer serve")
    text = _file_html(page.document, page.title, template=_TEMPLATE,
                      template_variables={"description": desc, "provenance": prov.replace("--", "- -"),
                                          "page_bg": PAGE_BG})
    return text, page


def _file_html(doc, title: str, **kw) -> str:
    """``bokeh.embed.file_html(doc, INLINE, ...)`` without other libraries' script and style URLs.

    Bokeh's resources list the ``__javascript__``/``__css__`` URLs of *every registered* model class,
    so once Panel is imported (the dashboard's views are) a Bokeh page gains e.g. Panel's
    ``es-module-shims`` script tag even though it uses none of Panel's models. This page holds only
    Bokeh's own models (checked), whose code is all in the inlined bundles, so every URL is dropped.
    """
    from bokeh.embed.bundle import bundle_for_objs_and_resources
    from bokeh.embed.elements import html_page_for_render_items
    from bokeh.embed.util import OutputDocumentFor, standalone_docs_json_and_render_items
    from bokeh.resources import INLINE

    foreign = sorted({type(m).__module__ for m in doc.models if not type(m).__module__.startswith("bokeh.")})
    if foreign:
        raise RuntimeError(f"the static page must hold Bokeh models only; found models from {foreign}")
    with OutputDocumentFor(doc.roots, always_new=False) as d:
        docs_json, render_items = standalone_docs_json_and_render_items(doc.roots)
        bundle = bundle_for_objs_and_resources([d], INLINE)
    bundle.js_files = []
    bundle.css_files = []
    return html_page_for_render_items(bundle, docs_json, render_items, title=title, **kw)


@dataclass(frozen=True)
class ExportResult:
    """What :func:`export_html` wrote.

    Attributes
    ----------
    path : Path
        The HTML file.
    size_bytes : int
        Its size [bytes].
    seconds : float
        Wall time of the export [s].
    parameters : dict
        The exported parameter set (SI units), including ``preset``.
    """

    path: Path
    size_bytes: int
    seconds: float
    parameters: dict


def export_html(path, *, preset: str | None = None, now: _dt.datetime | None = None, force: bool = False,
                any_suffix: bool = False, **params) -> ExportResult:
    """Write the dashboard as one self-contained, offline, interactive HTML file.

    Every check on the file comes before the render: the name ends in ``.html`` or ``.htm``, no
    file of that name exists (unless ``force``), and its directory exists and takes a new file
    (created there at once). The page is written to that new file and then renamed over ``path``:
    an export that fails leaves no half-written page and no lost file.

    Parameters
    ----------
    path : str or Path
        Output file; its directory must exist and be writable.
    preset : str, optional
        A key of :data:`explorer.presets.PRESETS` (default ``"mcc"``): sets every parameter and is the
        reference (grey) curve.
    E, D, d, rho, nu, v : float, optional
        Young's modulus [Pa], damping constant [Pa s], diameter [m], density [kg/m^3], Poisson's ratio
        [-], traced impact velocity [m/s]; override the preset. Bounds as on the dashboard.
    target : str, optional
        Table I collision type (a key of :data:`physics.TARGETS`).
    criterion : {"force", "overlap"}, optional
        End of the collision (Sec. III C).
    now : datetime, optional
        Creation time printed on the page (default: now, UTC).
    force : bool, optional
        Replace an existing file of that name (default: refuse).
    any_suffix : bool, optional
        Accept a name not ending in ``.html``/``.htm`` (default: refuse).

    Raises
    ------
    ValueError
        A parameter out of range (named, with its value and the valid range), a name without an
        HTML suffix, an existing file, a missing or unwritable directory.
    """
    t0 = time.perf_counter()
    path = Path(path)
    resolve_parameters(preset, **params)  # bad parameters first: they need no file check
    tmp = _claim(path, force=force, any_suffix=any_suffix)
    try:
        text, page = _render(now=now, preset=preset, **params)
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return ExportResult(path=path, size_bytes=path.stat().st_size, seconds=time.perf_counter() - t0,
                        parameters=page.parameters)


def _claim(path: Path, *, force: bool, any_suffix: bool) -> Path:
    """Check ``path`` can be written as asked; an empty new file beside it, to write the page into."""
    name = repr(str(path))
    if not any_suffix and path.suffix.lower() not in SUFFIXES:
        raise ValueError(f"path = {name} does not end in {' or '.join(SUFFIXES)}; "
                         "pass --any-suffix (any_suffix=True) to write it anyway")
    if path.is_dir():
        raise ValueError(f"path = {name} is a directory; give a file name")
    if path.exists() and not force:
        raise ValueError(f"path = {name} exists; pass --force (force=True) to replace it")
    parent = path.parent
    if not parent.is_dir():
        what = "is not a directory" if parent.exists() else "does not exist"
        raise ValueError(f"path = {name}: directory {str(parent)!r} {what}")
    tmp = parent / f".{path.name}.{secrets.token_hex(4)}.part"
    try:  # mode 0o666 less the umask: the page gets a new file's usual permissions
        os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except OSError as exc:
        raise ValueError(f"path = {name}: directory {str(parent)!r} is not writable "
                         f"({exc.strerror or exc})") from None
    return tmp


# --------------------------------------------------------------------------------------- CLI
def add_arguments(p: argparse.ArgumentParser) -> None:
    """Arguments of ``explorer export`` (the query-string names of the dashboard)."""
    from .state import UNITS

    p.add_argument("out", help="output HTML file (.html or .htm)")
    p.add_argument("--force", action="store_true", help="replace an existing file of that name")
    p.add_argument("--any-suffix", action="store_true", help="accept a file name not ending in .html or .htm")
    from .presets import DEFAULT_PRESET, PRESETS

    p.add_argument("--preset", default=None, metavar="NAME",
                   help=f"material preset, also the grey reference curve: {', '.join(PRESETS)} "
                        f"(default {DEFAULT_PRESET})")
    for name in _NUMERIC:
        unit = UNITS.get(name) or "-"
        p.add_argument(f"--{name}", type=float, default=None, metavar="X", help=f"{name} [{unit}] (default: the preset's)")
    p.add_argument("--target", default=None,
                   help="Table I target: fixed-sphere, plane, free-sphere, free-cylinder (default: the preset's)")
    p.add_argument("--criterion", default=None, help="end of collision: force (default) or overlap")


def run_cli(args: argparse.Namespace) -> int:
    """``explorer export``: write the page, print its path, size and time; exit 2 on bad input."""
    params = {k: getattr(args, k) for k in PARAMETERS}
    try:
        res = export_html(args.out, preset=args.preset, force=args.force, any_suffix=args.any_suffix, **params)
    except (ValueError, TypeError) as exc:
        return fail("explorer export", exc)
    except OSError as exc:
        return fail("explorer export", f"cannot write {args.out!r}: {exc.strerror or exc}")
    print(f"wrote {res.path} ({res.size_bytes / 1e6:.2f} MB, {res.seconds:.1f} s): self-contained, "
          f"no network requests; open it in any browser")
    return 0


# --------------------------------------------------------------------------------------- screenshot
def screenshot(html_path, png_path, *, width: int = 1480, height: int = 1200, scale: float = 1.5) -> Path:
    """A PNG of an exported page, rendered offline by Debian's Chromium (every request refused)."""
    from .render import html_to_png

    return html_to_png(html_path, png_path, width=width, height=height, scale=scale, settle_ms=600,
                       ready="() => window.Bokeh && Bokeh.documents.length > 0 && "
                             "Bokeh.documents[0].get_model_by_name('trace').data.t.length > 0")


if __name__ == "__main__":  # python -m explorer.export OUT.html [...]: same as `explorer export`
    from .cli import main

    sys.exit(main(["export", *sys.argv[1:]]))
