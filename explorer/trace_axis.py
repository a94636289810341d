"""Where Fig. 1's time axis ends: the first step of a fixed ladder past the end of contact.

The axis shows the whole collision, so it ends just past the end of contact ``t_end / T``. Ending
it exactly there moved the axis with every frame of a drag, and a moved axis repaints its plot
whole (ticks measured and drawn again) where a moved curve repaints the overlay canvas alone
(:mod:`explorer.overlay_layer`). The axis ends instead at the smallest value of the E24 series
(1.0, 1.1, 1.2, 1.3, 1.5, ... 9.1 times a power of ten: steps of 8-15 %) at least :data:`PAD` times
``t_end / T``: it stays put while the end of contact moves within a step, and the moving end of
contact is seen against a still axis. The server (:func:`end`) and the browser's drag
(:data:`JS`, ``hkk_trace_axis_end``) apply the same rule in the same floating-point operations,
so a release lands on the axis the drag showed.
"""

from __future__ import annotations

import math

__all__ = ["STEPS", "PAD", "end", "JS"]

#: The E24 series (IEC 60063) in units of a tenth of a decade: 10 <= m < 100.
STEPS = (10, 11, 12, 13, 15, 16, 18, 20, 22, 24, 27, 30, 33, 36, 39, 43, 47, 51, 56, 62, 68, 75, 82, 91)

#: The least ratio of the axis' end to the end of contact (the end-of-contact line stays clear of
#: the frame's edge).
PAD = 1.02


def _rung(m: int, e: int) -> float:
    # m 10^e with exact operations only: a product by, or a quotient by, an exact power of ten
    p = float(10 ** abs(e))
    return m * p if e >= 0 else m / p


def end(t_end: float) -> float:
    """The end of Fig. 1's time axis [-] for the end of contact ``t_end`` (in units of ``T``, > 0)."""
    need = float(t_end) * PAD
    if not (math.isfinite(need) and need > 0):
        raise ValueError(f"t_end = {t_end!r} is out of range; valid range: finite and > 0")
    e = math.floor(math.log10(need)) - 2  # a decade below: log10's rounding cannot skip a step
    while True:
        for m in STEPS:
            r = _rung(m, e)
            if r >= need:
                return r
        e += 1


#: ``hkk_trace_axis_end(t_end)``: :func:`end` for the browser.
JS = f"""
function hkk_trace_axis_end(t_end) {{
  const S = {list(STEPS)!r}, need = t_end * {PAD!r};
  if (!(isFinite(need) && need > 0)) return NaN;
  for (let e = Math.floor(Math.log10(need)) - 2; ; e++) {{
    let p = 1; for (let i = 0; i < Math.abs(e); i++) p *= 10;
    for (const m of S) {{ const r = e >= 0 ? m * p : m / p; if (r >= need) return r; }}
  }}
}}
"""
