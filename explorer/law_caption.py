"""The Table II caption of a damping law, written from the registry's exponents (never typed in).

Every law's group is a monomial ``b ~ E^e_E P^e_P d^e_d rho^e_rho v^n``
(:meth:`physics.laws.DampingLaw.exponents`), so ``X -> a X`` moves eps(v) along ``v`` by
``a^(-e_X/n)`` (:mod:`physics.scaling`). A law with ``n = 0`` (eq. 6 and its kin) has a flat eps(v):
a change of its parameter changes the level, which is no shift, and the caption says so.
"""

from __future__ import annotations

import html
from fractions import Fraction

from physics import laws

__all__ = ["power", "table_ii", "shift_rows", "small_damping_label"]

#: The quantities a caption names, with their symbols (the law's own parameter is added).
_SYMBOLS = {"E": "E", "d": "d", "rho": "\u03c1", "D": "D", "eta0": "\u03b7\u2080", "eps0": "\u03b5\u2080"}


def power(x: float) -> str:
    """An exponent as a short fraction: ``-5``, ``3/2``, ``\u22121/3`` (a true minus sign)."""
    f = Fraction(x).limit_denominator(60)
    text = str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}"
    return text.replace("-", "\u2212")


def shift_rows(name: str) -> list[tuple[str, str]]:
    """``(quantity, factor)`` per row of Table II for law ``name``: ``X x a`` moves eps(v) by ``a^factor``
    along ``v`` (empty for a law whose curves do not shift)."""
    law = laws.get(name)
    if not law.pure_shift:
        return []
    ex = law.exponents()
    n = ex["v"]
    order = ["E", *(p.name for p in law.params if p.name in ex), "d", "rho"]
    return [(q, power(-ex[q] / n)) for q in order if q in ex]


def table_ii(name: str) -> str:
    """The caption (HTML, every piece escaped) of law ``name``'s Table II row, for the dashboard."""
    law = laws.get(name)
    ex = law.exponents()
    label = html.escape(law.label)
    ref = html.escape(law.reference)
    group = " ".join(_SYMBOLS.get(q, html.escape(q)) + (f"<sup>{power(e)}</sup>" if e != 1.0 else "")
                     for q, e in ex.items() if e != 0.0 and q != "v")
    if law.pure_shift:
        rows = ", ".join(f"{_SYMBOLS.get(q, html.escape(q))} \u00d7 a: a<sup>{f}</sup>" for q, f in shift_rows(name))
        return (f"<b>Table II for {label}</b> <span class='hkk-note'>({ref})</span>: \u03b5 depends only on the "
                f"group b \u221d {group} v<sup>{power(ex['v'])}</sup>, so a change slides \u03b5(v) along v: "
                f"{rows}. The curves follow a drag in the browser.")
    pnames = ", ".join(_SYMBOLS.get(p.name, html.escape(p.name)) for p in law.params)
    free = f"b \u221d {group}" if group else f"b set by {pnames} alone"
    return (f"<b>{label}</b> <span class='hkk-note'>({ref})</span>: its group is free of v "
            f"({free}), so \u03b5(v) is flat at a level "
            f"set by {pnames}; a change of it is no Table II shift. <b>This law's curves do not rescale by a "
            f"shift: they are recomputed when a slider is released.</b>")


def small_damping_label(name: str) -> str:
    """The eps(v) legend's small-damping guide ``1 - eps ~ C1 b`` for law ``name``, with the power of
    ``v`` its group grows with (HKK: the figure's own ``v^1/5``, where the group is small: small v)."""
    law = laws.get(name)
    n = law.exponents()["v"]
    if n == 0.0:
        return "small damping: 1\u2212\u03b5 \u2248 C\u2081b (b free of v)"
    where = "small v" if n > 0 else "large v"
    sym = "\u03b2" if name == laws.DEFAULT else "b"
    return f"{where}: 1\u2212\u03b5 \u2248 C\u2081{sym} \u221d v^{power(n)}"
