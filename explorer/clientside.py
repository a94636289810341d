"""The dashboard's only JavaScript: Table II rescaling of the eps(v) and tau(v) curves in the browser.

While a slider is dragged the server does nothing (it recomputes on ``value_throttled``, drag end);
the browser moves the curves at frame rate with the exact factors of :mod:`physics.scaling`:

.. math::

    v' = s\\,v, \\qquad \\tau' = u\\,\\tau, \\qquad
    s = \\left(\\frac{c\\,k'^{3/5}}{c'\\,k^{3/5}}\\right)^5, \\qquad u = (k/k')^{2/5} s^{-1/5}.

With ``k ∝ a_E d^(-5/2)/rho`` and ``c ∝ a_D d^(-5/2)/rho`` where ``a_E = g_t E/(1 - nu^2)`` and
``a_D = g_t D`` (``g_t = sqrt(r_eff/d) m/m_eff``, the Table I factor of ``E*`` and ``D*``), these are

.. math:: s = r_E^3\\, r_D^{-5}\\, r_d^5\\, r_\\rho^2, \\qquad u = r_D / r_E,

with ``r_X`` the ratio new/base: the rows of Table II (``E x alpha: s = alpha^3, u = 1/alpha``;
``D: s = alpha^-5, u = alpha``; ``d: s = alpha^5, u = 1``; ``rho: s = alpha^2, u = 1``). The target
factors ``g_t`` are not typed in here: :func:`explorer.store.target_factors` reads them from the
backend and they are passed in as data. This module is shared by the served app and a static export.
"""

from __future__ import annotations

import json

__all__ = ["SHIFT_JS", "TAU_AXIS_JS", "TAU_PAD", "TAU_FILL", "rescale_code", "shift_factors_js"]

#: ``hkk_shift(base, cur, gt) -> [s, u]``; ``base``/``cur`` hold ``E, nu, rho, d, D, target``.
SHIFT_JS = """
function hkk_shift(base, cur, gt) {
  const aE = (p) => gt[p.target] * p.E / (1.0 - p.nu * p.nu);
  const aD = (p) => gt[p.target] * p.D;
  const rE = aE(cur) / aE(base), rD = aD(cur) / aD(base);
  const rd = cur.d / base.d, rr = cur.rho / base.rho;
  const s = Math.pow(rE, 3) * Math.pow(rD, -5) * Math.pow(rd, 5) * Math.pow(rr, 2);
  const u = rD / rE;
  return [s, u];
}
"""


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


def shift_factors_js(target_factors: dict[str, float]) -> str:
    """JS defining ``GT`` (the target factors), ``hkk_shift`` and ``hkk_tau_axis``."""
    return f"const GT = {json.dumps(target_factors)};\n{SHIFT_JS}{TAU_AXIS_JS}"


def rescale_code(target_factors: dict[str, float], v_window: tuple[float, float]) -> str:
    """Body of the ``CustomJS`` run on every slider ``value`` change.

    Arguments expected in the callback's ``args``:

    ``src``
        the curves' ColumnDataSource (columns ``v0, tau0, tau_el0`` = server's exact base data,
        ``v, tau, tau_el`` = what is drawn);
    ``base``
        one-row ColumnDataSource with the base parameters ``E, nu, rho, d, D, target``;
    ``arrows_eps``, ``arrows_tau``
        ColumnDataSources of the shift arrows (``x1_0, y1_0, tau_scaled``: 1 if ``y1`` scales with ``u``);
    ``sE, sD, sd, srho``
        the log10 sliders; ``snu`` the linear nu slider;
    ``tau_y``
        the tau axis' Range1d, fitted to the visible curves (``v_window`` [m/s]) as the server fits it.

    The arrays are changed in place and ``change.emit()`` re-renders without a server round trip.
    """
    return shift_factors_js(target_factors) + f"const VWIN = {json.dumps(list(v_window))};" + """
const b = base.data;
const bp = {E: b.E[0], nu: b.nu[0], rho: b.rho[0], d: b.d[0], D: b.D[0], target: b.target[0]};
const cur = {E: Math.pow(10, sE.value), D: Math.pow(10, sD.value), d: Math.pow(10, sd.value),
             rho: Math.pow(10, srho.value), nu: snu.value, target: bp.target};
const f = hkk_shift(bp, cur, GT);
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
