"""The dashboard's only JavaScript: Table II rescaling of the eps(v) and tau(v) curves in the browser.

While a slider is dragged the server does nothing and hears nothing (it recomputes on
``value_throttled``, drag end; :mod:`explorer.local_drag` keeps the drag's values in the page); the
browser moves the curves at frame rate with the exact factors of :mod:`physics.scaling`. Every
damping law of :mod:`physics.laws` has a group ``b = K/m_eff k^(-2(1+alpha)/5) v^n``, a monomial in
the material, the size and its parameter ``P``: with the ratios ``r_X`` new/base,

.. math::

    \\frac{b'(1)}{b(1)} = g_b\\, r_{E'}^{e_E}\\, r_P^{e_P}\\, r_d^{e_d}\\, r_\\rho^{e_\\rho}, \\qquad
    s = \\left(\\frac{b(1)}{b'(1)}\\right)^{1/n}, \\qquad
    u = \\left(\\frac{k}{k'}\\right)^{2/5} s^{-1/5},

with ``E' = E/(1 - nu^2)`` (every law reads ``E`` and ``nu`` only through ``E_eff``, which is
proportional to it) and ``g_b`` the ratio of the Table I target factors of the group. The exponents
``e_X`` and ``n`` are the registry's own (:meth:`physics.laws.DampingLaw.exponents`, Table II measured
from the law's coefficient), the exponents of ``k`` and both target factors are measured from
:mod:`physics.geometry` (:func:`shift_exponents`): none is typed in here. For HKK this is
``s = r_E^3 r_D^-5 r_d^5 r_rho^2``, ``u = r_D / r_E``: the rows of Table II. A law whose group is
free of ``v`` (``pure_shift`` false: eq. 6 and its kin) has no shift: its curves are recomputed on
release. This module is shared by the served app and a static export.
"""

from __future__ import annotations

import functools
import json
import math

import numpy as np

from . import trace_axis

__all__ = ["SHIFT_JS", "TAU_AXIS_JS", "TAU_PAD", "TAU_FILL", "TRACE_JS", "rescale_code", "shift_factors_js", "trace_spec",
           "trace_columns", "FRAMES_JS", "ENERGY_JS", "FOLLOW_JS", "FOLLOW_MODELS", "trace_drag_code",
           "trace_release_code", "shift_exponents", "shift_json", "LAW_SLIDERS"]

#: ``law_shift(base, cur, X) -> [s, u]``; ``base``/``cur`` hold ``E, nu, rho, d, P, target`` (``P``: the
#: law's parameter), ``X`` is :func:`shift_exponents` of the law.
SHIFT_JS = """
function law_shift(base, cur, X) {
  const aE = (p) => p.E / (1.0 - p.nu * p.nu);
  const rE = aE(cur) / aE(base), rd = cur.d / base.d, rr = cur.rho / base.rho;
  const rP = X.eP === 0 ? 1.0 : cur.P / base.P;
  const rb = (X.gb[cur.target] / X.gb[base.target]) * Math.pow(rE, X.eE) * Math.pow(rP, X.eP)
    * Math.pow(rd, X.ed) * Math.pow(rr, X.erho);
  const rk = (X.gk[cur.target] / X.gk[base.target]) * Math.pow(rE, X.kE) * Math.pow(rd, X.kd) * Math.pow(rr, X.krho);
  const s = Math.pow(1.0 / rb, 1.0 / X.ev);
  const u = Math.pow(1.0 / rk, 0.4) * Math.pow(s, -0.2);
  return [s, u];
}
"""


#: The law parameters with a log slider whose drag moves the curves by a shift (``eps0`` sets the level
#: of a flat curve: no shift).
LAW_SLIDERS = ("D", "eta0")


def _measured_exponent(f, base: dict, name: str) -> float:
    x = math.log(f({**base, name: 2.0 * base[name]}) / f(base)) / math.log(2.0)
    return 0.0 if abs(x) < 1e-12 else round(x, 12)


@functools.lru_cache(maxsize=None)
def _shift_exponents(name: str, _law) -> dict:
    from physics import TARGETS
    from physics.geometry import target_geometry
    from physics.laws import LAWS

    law = LAWS[name]
    ex = law.exponents()
    pname = next((p.name for p in law.params if p.name in ex), None)
    vals = {p.name: (0.5 if p.hi == 1.0 else 1.0) for p in law.params}
    base = {"E": 6e9, "nu": 0.3, "rho": 1560.0, "d": 1e-3}
    k = lambda m, t="plane": target_geometry(t, **m).k  # noqa: E731
    b = lambda t: float(law.group(target_geometry(t, **base), vals, 1.0))  # noqa: E731
    return {
        "law": name, "pure": bool(law.pure_shift), "pname": pname, "eE": ex["E"], "eP": ex.get(pname, 0.0),
        "ed": ex["d"], "erho": ex["rho"], "ev": ex["v"],
        "kE": _measured_exponent(k, base, "E"), "kd": _measured_exponent(k, base, "d"),
        "krho": _measured_exponent(k, base, "rho"),
        "gb": {t: b(t) / b("plane") for t in TARGETS}, "gk": {t: k(base, t) / k(base) for t in TARGETS},
    }


def shift_exponents(name: str) -> dict:
    """What the browser's :data:`SHIFT_JS` needs to rescale law ``name``'s curves (plain numbers).

    ``eE, eP, ed, erho, ev``: the group's exponents in ``E``, the law's parameter ``pname``, ``d``,
    ``rho`` and ``v`` (:meth:`physics.laws.DampingLaw.exponents`); ``kE, kd, krho``: those of
    ``k``; ``gb``, ``gk``: per target, the group's and ``k``'s factor relative to the plane;
    ``pure``: :attr:`physics.laws.DampingLaw.pure_shift`.
    """
    from physics.laws import LAWS

    return dict(_shift_exponents(name, LAWS[name]))


def shift_json(name: str) -> str:
    """:func:`shift_exponents` as JSON (a ColumnDataSource cell the browser parses)."""
    return json.dumps(shift_exponents(name), sort_keys=True)


#: Padding factor of the tau axis around the visible curves (log axis), and the least share of the
#: axis' decades the padded curves must fill for the axis to be kept (``explorer.views.tau_axis_range``).
TAU_PAD, TAU_FILL = 3.0, 0.5

#: ``hkk_tau_axis(v, tau, tau_el, vwin, range, keep)``: fit the Range1d ``range`` to the curves visible
#: in ``vwin`` [m/s], padded by TAU_PAD; with ``keep`` the range stays while they lie inside it and fill
#: TAU_FILL of its decades. The rule of :func:`explorer.views.tau_axis_range`, for the browser.
TAU_AXIS_JS = f"""
function hkk_tau_axis(v, tau, tau_el, vwin, range, keep) {{
  let lo = Infinity, hi = 0;
  for (let i = 0; i < v.length; i++) {{
    if (v[i] < vwin[0] || v[i] > vwin[1]) continue;
    for (const y of [tau[i], tau_el[i]]) {{ if (y > 0 && isFinite(y)) {{ lo = Math.min(lo, y); hi = Math.max(hi, y); }} }}
  }}
  if (!(hi > 0)) return;
  const fit = [lo / {TAU_PAD!r}, hi * {TAU_PAD!r}];
  if (keep && lo >= range.start && hi <= range.end
      && Math.log(fit[1] / fit[0]) >= {TAU_FILL!r} * Math.log(range.end / range.start)) return;
  range.start = fit[0]; range.end = fit[1];
}}
"""


def shift_factors_js() -> str:
    """JS defining ``law_shift`` and ``hkk_tau_axis``."""
    return f"{SHIFT_JS}{TAU_AXIS_JS}"


def rescale_code(v_window: tuple[float, float]) -> str:
    """Body of the ``CustomJS`` run on every slider ``value`` change.

    Arguments expected in the callback's ``args``:

    ``src``
        the curves' ColumnDataSource (columns ``v0, tau0, tau_el0`` = server's exact base data,
        ``v, tau, tau_el`` = what is drawn);
    ``base``
        one-row ColumnDataSource with the base parameters ``E, nu, rho, d, P, target`` and ``shift``
        (:func:`shift_json` of the law shown: nothing moves for a law whose curves are no shift);
    ``arrows_eps``, ``arrows_tau``
        ColumnDataSources of the shift arrows (``x1_0, y1_0, tau_scaled``: 1 if ``y1`` scales with ``u``);
    ``sE, sd, srho``
        the log10 sliders; ``snu`` the linear nu slider; ``sP_D``, ``sP_eta0``: the log10 sliders of
        the laws' parameters that shift their curves (:data:`LAW_SLIDERS`);
    ``tau_y``
        the tau axis' Range1d, fitted to the visible curves (``v_window`` [m/s]) as the server fits it.

    The arrays are changed in place and ``change.emit()`` re-renders without a server round trip.
    """
    sliders = ", ".join(f"{n}: sP_{n}" for n in LAW_SLIDERS)
    return shift_factors_js() + f"const VWIN = {json.dumps(list(v_window))};\nconst sP = {{{sliders}}};" + """
const b = base.data;
if (!b.shift || !b.shift.length) { return; }
const X = JSON.parse(b.shift[0]);
if (!X.pure) { return; }  // a law whose curves are no shift: the server recomputes them on release
const bp = {E: b.E[0], nu: b.nu[0], rho: b.rho[0], d: b.d[0], P: b.P[0], target: b.target[0]};
const cur = {E: Math.pow(10, sE.value), P: X.eP === 0 ? bp.P : Math.pow(10, sP[X.pname].value),
             d: Math.pow(10, sd.value), rho: Math.pow(10, srho.value), nu: snu.value, target: bp.target};
const f = law_shift(bp, cur, X);
const s = f[0], u = f[1];
if (!(isFinite(s) && isFinite(u) && s > 0 && u > 0)) { return; }
const d = src.data;
for (let i = 0; i < d.v0.length; i++) {
  d.v[i] = d.v0[i] * s; d.tau[i] = d.tau0[i] * u; d.tau_el[i] = d.tau_el0[i] * u;
}
src.change.emit();
// tau axis kept while the curves stay inside it (a steady axis to read while dragging, and no axis
// re-measure in every frame), refitted otherwise
hkk_tau_axis(d.v, d.tau, d.tau_el, VWIN, tau_y, true);
for (const arrows of [arrows_eps, arrows_tau]) {
  const a = arrows.data;
  for (let i = 0; i < a.x1_0.length; i++) {
    a.x1[i] = a.x1_0[i] * s;
    a.y1[i] = a.tau_scaled[i] ? a.y1_0[i] * u : a.y1_0[i];
  }
  arrows.change.emit();
}
"""


# ------------------------------------------------------------------------------------------ trace
#: The Fig. 1 trace from the trace tables, in the browser: the arithmetic of
#: :meth:`physics.trace_table.TraceTable.point` and :meth:`physics.trace_table.TracePoint.sample`
#: step by step (``tests/explorer/test_trace_js.py`` runs both on the same points). ``tab`` holds the
#: columns ``scalars`` and ``nodes`` of one law and criterion, flattened per knot; ``spec`` its grid
#: (:func:`trace_spec`).
TRACE_JS = """
function hkk_trace_point(tab, spec, b) {
  const K = spec.order, n = spec.n, NS = spec.ns, NV = 4 * (spec.nodes + 1);
  const u = Math.log(Math.max(b, spec.lo));
  const x = (Math.min(Math.max(u, spec.u0), spec.u0 + (n - 1) * spec.h) - spec.u0) / spec.h;
  const i = Math.min(Math.max(Math.floor(x) - (Math.floor(K / 2) - 1), 0), n - K);
  const w = new Float64Array(K);
  for (let j = 0; j < K; j++) {
    w[j] = 1.0;
    for (let k = 0; k < K; k++) { if (k !== j) { w[j] *= (x - (i + k)) / (j - k); } }
  }
  const S = tab.scalars, V = tab.nodes, s = new Float64Array(NS), nodes = new Float64Array(NV);
  for (let j = 0; j < K; j++) {
    for (let c = 0; c < NS; c++) { s[c] += w[j] * S[(i + j) * NS + c]; }
    for (let c = 0; c < NV; c++) { nodes[c] += w[j] * V[(i + j) * NV + c]; }
  }
  const tmax = Math.exp(s[0]);
  return {b: b, tmax: tmax, tau: tmax + Math.exp(s[1]), tv: tmax + Math.exp(s[2]), xm: Math.exp(s[3]),
          eps: Math.exp(s[4]), fd: Math.exp(s[5]) * Math.max(1.0, s[6]), ft: Math.exp(s[7]) * Math.max(1.0, s[8]),
          nodes: nodes, N: spec.nodes, m: spec.m, alpha: spec.alpha};
}
function hkk_cheb(N) {
  // the Chebyshev-Lobatto points of [0, 1], their barycentric weights and a scratch row, made once per
  // page and N: a drag frame interpolates ~1500 times (a cosine per node and a new row each cost ~2 ms)
  const cache = globalThis.__hkk_cheb || (globalThis.__hkk_cheb = {});
  let C = cache[N];
  if (!C) {
    C = cache[N] = {x: new Float64Array(N + 1), w: new Float64Array(N + 1), q: new Float64Array(N + 1),
                    out: new Float64Array(2)};
    for (let k = 0; k <= N; k++) {
      C.x[k] = 0.5 * (1.0 - Math.cos(Math.PI * k / N));
      C.w[k] = ((k % 2 === 0) ? 1.0 : -1.0) * ((k === 0 || k === N) ? 0.5 : 1.0);
    }
  }
  return C;
}
function hkk_bary(nodes, off, N, c) {
  // barycentric interpolation on the Chebyshev-Lobatto points of [0, 1]: [y, p], in a row reused by
  // the next call (read it before)
  const C = hkk_cheb(N), q = C.q, out = C.out;
  let den = 0.0;
  for (let k = 0; k <= N; k++) {
    const d = c - C.x[k];
    if (d === 0.0) { out[0] = nodes[off + k]; out[1] = nodes[off + N + 1 + k]; return out; }
    q[k] = C.w[k] / d;
    den += q[k];
  }
  let y = 0.0, p = 0.0;
  for (let k = 0; k <= N; k++) { const qk = q[k] / den; y += nodes[off + k] * qk; p += nodes[off + N + 1 + k] * qk; }
  out[0] = y; out[1] = p;
  return out;
}
function hkk_trace_sample(P, npts) {
  const nA = Math.floor(npts / 2), nB = npts - nA, N = P.N, m = P.m, tmax = P.tmax;
  const dB = P.tau - tmax, dV = P.tv - tmax;
  const lam = Math.log1p(dV / tmax), H = Math.log1p(dB / tmax) / lam;
  const zF = 1.0 - Math.pow(Math.max(1.0 - H, 0.0), 1.0 / m);
  const t = new Float64Array(npts), x = new Float64Array(npts), p = new Float64Array(npts),
        f_el = new Float64Array(npts), f_dis = new Float64Array(npts), f_total = new Float64Array(npts);
  const ka = P.b * Math.pow(P.xm, P.alpha), ke = Math.pow(P.xm, 1.5);
  for (let i = 0; i < npts; i++) {
    let yp;
    if (i < nA) {
      const w = i / nA;
      t[i] = tmax * Math.pow(w, m);
      yp = hkk_bary(P.nodes, 0, N, w);
    } else {
      const z = (i - nA) / (nB - 1);
      t[i] = tmax + tmax * Math.expm1(lam * (1.0 - Math.pow(1.0 - zF * z, m)));
      yp = hkk_bary(P.nodes, 2 * (N + 1), N, z);
    }
    const y = Math.max(yp[0], 0.0), e = Math.pow(y, 1.5 * m), fd = ka * y * yp[1];
    x[i] = Math.pow(y, m); p[i] = yp[1]; f_el[i] = e; f_dis[i] = fd / P.fd; f_total[i] = (ke * e + fd) / P.ft;
  }
  t[npts - 1] = P.tau;
  return {t: t, delta: x, ddelta: p, F_el: f_el, F_dis: f_dis, F_total: f_total};
}
"""


def trace_spec(law: str = "hkk", criterion: str = "force") -> dict:
    """The grid of one trace table as the browser's :data:`TRACE_JS` reads it (plain numbers)."""
    from physics import trace_table as TT
    from physics.laws import LAWS

    u = TT.table().arrays(law, criterion)["u"]
    return {"u0": float(u[0]), "h": float(u[1] - u[0]), "n": int(u.size), "order": TT.ORDER, "nodes": TT.NODES,
            "ns": len(TT.SCALARS), "lo": TT.RANGES[(law, criterion)][0], "hi": TT.RANGES[(law, criterion)][1],
            "m": LAWS[law].m, "alpha": LAWS[law].alpha}


def trace_columns(law: str = "hkk", criterion: str = "force", dtype=np.float64) -> dict:
    """``{"scalars", "nodes"}`` of one trace table flattened per knot, for a ColumnDataSource."""
    from physics import trace_table as TT

    a = TT.table().arrays(law, criterion, fields=TT.DRAWN_FIELDS)
    n = a["u"].size
    return {"scalars": np.ascontiguousarray(a["scalars"], dtype=np.float64).reshape(n, -1),
            "nodes": np.ascontiguousarray(a["nodes"], dtype=dtype).reshape(n, -1)}


#: The energy of a table trace in the browser: :func:`physics.energy.table_energy_at` step by step
#: (``tests/explorer/test_trace_js.py`` runs both on the same points). ``hkk_energy(P, ts, panels)`` with ``P``
#: of ``hkk_trace_point`` returns ``{kin, el, dis}`` at reduced times ``ts``: before first touch
#: ``(1, 0, 0)``, after separation the values at separation (as :meth:`physics.energy.EnergyTrace.at`).
ENERGY_JS = """
function hkk_energy(P, ts, panels) {
  const N = P.N, m = P.m, tmax = P.tmax, dB = P.tau - tmax, dV = P.tv - tmax;
  const lam = Math.log1p(dV / tmax), H = Math.log1p(dB / tmax) / lam;
  const zF = 1.0 - Math.pow(Math.max(1.0 - H, 0.0), 1.0 / m);
  const ka = 2.0 * P.b * Math.pow(P.xm, P.alpha);
  const rate = (ph, c) => {  // dQ/dc = 2 b x_max^alpha y p^2 dt/dc
    const yp = hkk_bary(P.nodes, ph * 2 * (N + 1), N, c), y = Math.max(yp[0], 0.0);
    const dt = ph === 0 ? m * tmax * Math.pow(c, m - 1)
      : tmax * lam * Math.exp(lam * (1.0 - Math.pow(1.0 - zF * c, m))) * m * zF * Math.pow(1.0 - zF * c, m - 1);
    return ka * y * yp[1] * yp[1] * dt;
  };
  const Q = [], G = [];
  let q0 = 0.0;
  for (let ph = 0; ph < 2; ph++) {  // composite Simpson, cumulative, per phase
    const q = new Float64Array(panels + 1), g = new Float64Array(panels + 1);
    for (let k = 0; k <= panels; k++) g[k] = rate(ph, k / panels);
    q[0] = q0;
    for (let k = 0; k < panels; k++) q[k + 1] = q[k] + (g[k] + 4.0 * rate(ph, (k + 0.5) / panels) + g[k + 1]) / (6.0 * panels);
    q0 = q[panels];
    Q.push(q); G.push(g);
  }
  const n = ts.length, kin = new Float64Array(n), el = new Float64Array(n), dis = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    if (ts[i] < 0) { kin[i] = 1.0; continue; }
    const t = Math.min(ts[i], P.tau), ph = t <= tmax ? 0 : 1;
    let c;
    if (ph === 0) c = Math.pow(Math.min(Math.max(t / tmax, 0.0), 1.0), 1.0 / m);
    else {
      const h = Math.log1p(Math.max(t - tmax, 0.0) / tmax) / lam;
      c = Math.min(Math.max((1.0 - Math.pow(Math.max(1.0 - h, 0.0), 1.0 / m)) / zF, 0.0), 1.0);
    }
    const yp = hkk_bary(P.nodes, ph * 2 * (N + 1), N, c), x = P.xm * Math.pow(Math.max(yp[0], 0.0), m);
    const cc = c * panels, k = Math.min(Math.floor(cc), panels - 1), s = cc - k, hh = 1.0 / panels;
    const q = Q[ph], g = G[ph];
    kin[i] = yp[1] * yp[1];
    el[i] = 0.8 * Math.pow(x, 2.5);
    dis[i] = (2 * s * s * s - 3 * s * s + 1) * q[k] + (s * s * s - 2 * s * s + s) * hh * g[k]
           + (-2 * s * s * s + 3 * s * s) * q[k + 1] + (s * s * s - s * s) * hh * g[k + 1];
  }
  return {kin: kin, el: el, dis: dis};
}
"""


#: The animation's frames of a trace (:func:`explorer.animation.animation_frames`, same steps) and
#: ``np.interp``. ``tr`` holds the trace columns ``t, delta, F_total``; ``g`` the geometry
#: ``{te, dmax, d, target, mag, unit, pre, post, n}``.
FRAMES_JS = """
function hkk_interp(x, xp, fp) {   // numpy.interp: linear, clamped to the end values
  const n = xp.length;
  if (x <= xp[0]) return fp[0];
  if (x >= xp[n - 1]) return fp[n - 1];
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (xp[mid] <= x) lo = mid; else hi = mid; }
  const w = (x - xp[lo]) / (xp[hi] - xp[lo]);
  return fp[lo] + w * (fp[hi] - fp[lo]);
}
function hkk_frames(tr, g) {
  const t = tr.t, dn = tr.delta, fn = tr.F_total, n = t.length, N = g.n;
  const r = 0.5 * g.d / g.unit, M = g.mag;
  const s0 = (dn[1] - dn[0]) / (t[1] - t[0]), s1 = (dn[n - 1] - dn[n - 2]) / (t[n - 1] - t[n - 2]);
  const free = g.target === "free-sphere" || g.target === "free-cylinder";
  const F = {t: new Float64Array(N), x1: new Float64Array(N), x2: new Float64Array(N),
             delta_n: new Float64Array(N), force_n: new Float64Array(N)};
  const a = -g.pre, bnd = g.te + g.post;
  for (let i = 0; i < N; i++) {
    const tf = a + (bnd - a) * i / (N - 1);
    const inside = tf >= 0 && tf <= t[n - 1];
    const df = tf < 0 ? s0 * tf : (inside ? hkk_interp(tf, t, dn) : dn[n - 1] + s1 * (tf - t[n - 1]));
    const rel = M * g.dmax * df / g.unit;
    F.t[i] = tf;
    F.force_n[i] = inside ? hkk_interp(tf, t, fn) : 0.0;
    F.delta_n[i] = inside ? df : NaN;
    if (free) { F.x1[i] = -r + 0.5 * rel; F.x2[i] = (g.target === "free-sphere" ? r : 0.0) - 0.5 * rel; }
    else { F.x1[i] = -r + rel; F.x2[i] = g.target === "fixed-sphere" ? r : 0.0; }
  }
  F.t[N - 1] = bnd;
  F.r = r;
  F.delta_end_rel = hkk_interp(g.te, t, dn);
  F.ghost_x = hkk_interp(g.te, F.t, F.x1);
  return F;
}
"""


#: ``hkk_trace_follow(A, beta, T, d, target, fresh)``: the Fig. 1 trace and the animation's frames at
#: ``beta`` (time unit ``T`` [s], sphere diameter ``d`` [m] on ``target``) from the trace table, for the
#: views ``A.trace_base`` marks as followed. ``A`` holds the models of :func:`trace_drag_code`. A drag
#: frame (``fresh`` false) writes into the shown arrays in place and moves the end of contact, the time
#: axis, the bodies and the time slider with them; a server's release (``fresh`` true) replaces the
#: trace and the frames only (new arrays, the dashboard's sizes): everything else came in its message.
FOLLOW_JS = """
function hkk_trace_follow(A, beta, T, d, target, fresh) {
  const B = A.trace_base.data;
  // each view follows while it is shown (the server sets the flags: 0 while collapsed or off screen)
  const follow_trace = B.trace_on.length && B.trace_on[0], follow_anim = B.anim_on.length && B.anim_on[0];
  if (!(follow_trace || follow_anim) || !A.trace_tab.data.scalars.length) { return; }
  const spec = TSPECS[B.criterion[0]];
  if (!spec || !(beta <= spec.hi)) { return; }
  const P = hkk_trace_point(A.trace_tab.data, spec, beta);
  const c = hkk_trace_sample(P, fresh ? ANIM.points : A.trace_src.data.t.length);
  // {sync: false}: what the browser draws for itself is not sent to the server
  if (follow_trace && fresh) {
    A.trace_src.setv({data: c}, {sync: false});
  } else if (follow_trace) {
    const td = A.trace_src.data;
    for (const k in c) { for (let i = 0; i < c[k].length; i++) { td[k][i] = c[k][i]; } }
    A.trace_src.change.emit();
    const xe = c.delta[c.delta.length - 1];
    A.trace_end.data.t[0] = P.tau; A.trace_end.data.y[0] = xe; A.trace_end.change.emit();
    A.end_span.setv({location: P.tau}, {sync: false});
    // the axis stays while the end of contact moves within a step (a moved axis repaints the plot
    // whole); setv changes, and repaints, nothing for the values it already holds
    A.trace_x.setv({start: 0, end: hkk_trace_axis_end(P.tau)}, {sync: false});
  }
  const md = A.meta.data, frames = A.frames;
  if (!(follow_anim && md.mag && md.mag.length && (fresh || frames.data.t.length))) { return; }
  const F = hkk_frames(c, {te: P.tau, dmax: B.v[0] * T * P.xm, d: d, target: target, mag: md.mag[0],
                           unit: md.unit[0], pre: ANIM.pre, post: ANIM.post, n: fresh ? ANIM.n : frames.data.t.length});
  const n = F.t.length;
  let fd = frames.data;
  if (fresh) {  // every column as long as the others (NaN without an energy trace, as the server sends)
    fd = {t: F.t, x1: F.x1, x2: F.x2, delta_n: F.delta_n, force_n: F.force_n, kin: new Float64Array(n).fill(NaN),
          el: new Float64Array(n).fill(NaN), dis: new Float64Array(n).fill(NaN)};
  } else {
    for (const k of ["t", "x1", "x2", "delta_n", "force_n"]) { for (let i = 0; i < n; i++) { fd[k][i] = F[k][i]; } }
  }
  // the energy bars follow too (same table trace); while they are off screen, when they come back in
  // sight (the animation's draw runs the fill, unless newer frames replaced these meanwhile)
  const energy = md.energy && md.energy[0], iv = A.viewport ? A.viewport.data.view.indexOf('energy') : -1;
  const now = energy && (iv < 0 || A.viewport.data.shown[iv] === 1);
  const fill = (D) => {
    const E = hkk_energy(P, F.t, ANIM.energy_panels);
    for (let i = 0; i < n; i++) { D.kin[i] = E.kin[i]; D.el[i] = E.el[i]; D.dis[i] = E.dis[i]; }
  };
  if (now) { fill(fd); }
  if (fresh) { frames.setv({data: fd}, {sync: false}); } else { frames.change.emit(); }
  frames._hkk_energy = energy && !now ? {data: frames.data, fill: () => fill(frames.data)} : null;
  if (fresh) { return; }
  // the radius moves with d only (a repaint each otherwise)
  if (A.sph.data.r.length && A.sph.data.r[0] !== F.r) { A.sph.data.r[0] = F.r; A.sph.change.emit(); }
  if (A.tsph.data.r.length && A.tsph.data.r[0] !== F.r) { A.tsph.data.r[0] = F.r; A.tsph.change.emit(); }
  A.aslider.setv({start: F.t[0], end: F.t[n - 1]}, {sync: false});
  A.meta.setv({data: Object.assign({}, md, {r: [F.r], t_end: [P.tau], tmin: [F.t[0]], tmax: [F.t[n - 1]],
    step: [(F.t[n - 1] - F.t[0]) / 100], ghost_x: [F.ghost_x],
    box_len: [F.r * (target === "free-cylinder" ? 4.0 / 3.0 : 0.9)],
    sep_text: ["separated at t/T = " + P.tau.toFixed(3) + ", no force\\nresidual \\u03b4 = "
               + F.delta_end_rel.toFixed(2) + " \\u03b4max (hatched)"]})}, {sync: false});
}
"""

#: The models :data:`FOLLOW_JS` reads and writes, by the names of the callbacks' arguments.
FOLLOW_MODELS = ("trace_tab", "trace_base", "trace_src", "trace_end", "end_span", "trace_x", "frames", "meta", "sph",
                 "tsph", "aslider", "viewport")


def _follow_prelude(specs: dict, anim: dict) -> str:
    return (TRACE_JS + trace_axis.JS + FRAMES_JS + ENERGY_JS + FOLLOW_JS
            + f"const TSPECS = {json.dumps(specs)}, ANIM = {json.dumps(anim)};\n"
            + f"const A = {{{', '.join(FOLLOW_MODELS)}}};\n")


def trace_drag_code(specs: dict, anim: dict) -> str:
    """JS appended to :func:`rescale_code`: the Fig. 1 trace and the animation follow a drag.

    With ``s, u`` of the in-drag shift, the traced ``v`` keeps ``beta = beta_0 s^(-1/5)`` and
    ``T = T_0 u s^(1/5)`` (``beta_0, T_0``: the server's values at ``v``, in ``trace_base``, with
    ``v``, ``d``, ``target``, ``criterion``, ``trace_on`` and ``anim_on``, 0 while that view is
    collapsed or off screen); the trace is :data:`TRACE_JS` at that ``beta``, the frames
    :data:`FRAMES_JS` at the animation's magnification (:data:`FOLLOW_JS`).
    Arguments (:data:`FOLLOW_MODELS`): ``trace_tab`` (the current criterion's table), ``trace_src``,
    ``trace_end``, ``end_span``, ``trace_x``, the animation's ``frames``, ``meta``, ``sph``, ``tsph``,
    ``aslider`` and ``viewport`` (:class:`explorer.onscreen.Viewport`'s source, or ``None``: the
    energy of frames whose bars are off screen is computed when the animation draws them in sight).
    ``specs`` maps criterion to :func:`trace_spec`; ``anim`` holds ``pre, post, n`` of the frames,
    ``points`` of the trace and ``energy_panels`` of :data:`ENERGY_JS`.
    """
    return _follow_prelude(specs, anim) + """
const B = trace_base.data;
if (B.beta.length) {
  hkk_trace_follow(A, B.beta[0] * Math.pow(s, -X.ev), B.T[0] * u * Math.pow(s, 0.2), cur.d, bp.target, false);
}
"""


def trace_release_code(specs: dict, anim: dict) -> str:
    """``CustomJS`` on a server change of ``trace_base`` or ``trace_tab``: the trace and the frames at
    the server's ``beta``, ``T``, ``d`` and ``target`` (a lookup needs no arrays from the server).

    It runs once per message, after all of it is applied (a microtask): the animation's ``meta``
    (magnification, energy flag) and the table may come in the same message, in any order.
    Arguments as :func:`trace_drag_code`.
    """
    return _follow_prelude(specs, anim) + """
if (!trace_base._hkk_due) {
  trace_base._hkk_due = true;
  queueMicrotask(() => {
    trace_base._hkk_due = false;
    const B = trace_base.data;
    if (B.beta.length && B.d && B.d.length) { hkk_trace_follow(A, B.beta[0], B.T[0], B.d[0], B.target[0], true); }
  });
}
"""
