"""Table II: how the eps(v) and tau(v) curves shift when a parameter changes (Sec. III D).

Without gravity or cohesion, ``eps = f(beta)`` and ``tau = T(v) g(beta)`` with
``beta = c k^(-3/5) v^(1/5)`` and ``T = k^(-2/5) v^(-1/5)`` (:mod:`physics.reduced`). Changing the
parameters from a base set (``k, c``) to a new one (``k', c'``) therefore maps every curve onto the
other exactly:

.. math::

    \\varepsilon'(v) = \\varepsilon(v/s), \\qquad \\tau'(v) = u\\,\\tau(v/s), \\qquad
    \\delta'_\\mathrm{max}(v) = w\\,\\delta_\\mathrm{max}(v/s),

    s = \\left(\\frac{c\\,k'^{3/5}}{c'\\,k^{3/5}}\\right)^5, \\qquad
    u = \\left(\\frac{k}{k'}\\right)^{2/5} s^{-1/5}, \\qquad
    w = \\left(\\frac{k}{k'}\\right)^{2/5} s^{4/5}.

``s > 1`` moves a curve right along ``v``; ``u > 1`` moves ``tau`` up. For ``E* -> alpha E*`` this
gives ``s = alpha^3, u = 1/alpha``; ``D* -> alpha D*``: ``s = alpha^-5, u = alpha``; ``d``:
``s = alpha^5, u = 1``; ``rho``: ``s = alpha^2, u = 1``: every row of Table II, derived rather than
typed in. Every law of :mod:`physics.laws` maps the same way through its own group
``b ~ v^n`` (``n = (4 alpha - 1)/5``): ``s = (b(1)/b'(1))^(1/n)``; a law with ``n = 0`` (eq. 6 and
its kin) has flat eps(v) curves, and a change of its parameter is no shift. The plane-to-free-sphere change multiplies ``E*`` and ``D*`` by ``sqrt 2`` (Table I):
``s = 2^(3/2) 2^(-5/2) = 1/2``, the "left shift by 2" of Sec. III D.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from .api import Collision

__all__ = ["CurveShift", "shift", "shift_by_parameter", "describe_factor", "PARAMETERS"]

#: The parameters a shift is broken down by, in display order, with their units.
PARAMETERS = {"E": "Pa", "D": "Pa s", "eta0": "", "eps0": "", "d": "m", "rho": "kg/m^3", "nu": "", "target": ""}


def describe_factor(f: float, *, axis: str = "h") -> str:
    """``"right by 1000"`` / ``"left by 32"`` / ``"down by 10"``; ``"unchanged"`` for 1."""
    if abs(math.log(f)) < 1e-12:
        return "unchanged"
    if axis == "h":
        word = "right" if f > 1 else "left"
    else:
        word = "up" if f > 1 else "down"
    mag = f if f > 1 else 1.0 / f
    return f"{word} by {_num(mag)}"


def _num(x: float) -> str:
    if abs(x - round(x)) < 1e-9 * max(1.0, x):
        return f"{round(x):,}".replace(",", "\u2009") if x >= 1e4 else str(round(x))
    return f"{x:.4g}"


@dataclass(frozen=True)
class CurveShift:
    """Exact shift of the eps(v), tau(v) and delta_max(v) curves from a base to a new collision.

    Attributes
    ----------
    v_factor : float
        ``s``: the curves move along ``v`` by this factor (> 1: right).
    tau_factor : float
        ``u``: the tau curve moves vertically by this factor (> 1: up).
    delta_factor : float
        ``w``: the delta_max curve moves vertically by this factor.
    rule : str
        The shift in words, e.g. ``"E x10: eps(v) right by 1000; tau(v) down by 10, right by 1000"``.
    """

    v_factor: float
    tau_factor: float
    delta_factor: float
    rule: str

    @property
    def eps_words(self) -> str:
        return describe_factor(self.v_factor)

    @property
    def tau_words(self) -> str:
        parts = [describe_factor(self.tau_factor, axis="v"), describe_factor(self.v_factor)]
        parts = [p for p in parts if p != "unchanged"]
        return ", ".join(parts) if parts else "unchanged"


def _factors(base: Collision, new: Collision):
    law = base.law
    if new.damping != base.damping:
        raise ValueError(f"damping = {base.damping!r} and {new.damping!r}: curves of different laws are not "
                         "shifts of each other")
    gb, gn = base.geometry, new.geometry
    bb = float(law.group(gb, base.values, 1.0))
    bn = float(law.group(gn, new.values, 1.0))
    if (bb == 0.0) != (bn == 0.0):
        names = "/".join(law.param_names)
        raise ValueError(f"{names} = 0 on one side only: an elastic and a damped curve are not shifts of each other")
    kb, kn = gb.k, gn.k
    n = law.v_exponent
    if n == 0.0:
        # a group free of v: eps(v) is flat; only an unchanged group leaves it in place
        if abs(bb - bn) > 1e-12 * max(bb, bn):
            raise ValueError(f"damping = {law.name!r}: its eps(v) is flat at a level set by "
                             f"{', '.join(law.param_names)}; a change of level is no Table II shift")
        s = 1.0
    else:
        # eps'(v) = eps(v/s) needs b'(v) = b(v/s): s^n = b(1)/b'(1). Elastic: no horizontal change.
        s = (bb / bn) ** (1.0 / n) if bb > 0.0 else 1.0
    u = (kb / kn) ** 0.4 * s**-0.2
    w = (kb / kn) ** 0.4 * s**0.8
    return s, u, w


def _label(base: Collision, new: Collision) -> str:
    mb, mn = base.material, new.material
    bits = []
    vb, vn = base.values, new.values
    pairs = [("E", mb.E, mn.E)] + [(p, vb[p], vn[p]) for p in base.law.param_names]
    for name, b, n in pairs + [("d", base.d, new.d), ("rho", mb.rho, mn.rho)]:
        if b != n:
            bits.append(f"{name} x{_num(n / b)}" if b > 0 else f"{name} {n:g}")
    if mb.nu != mn.nu:
        bits.append(f"nu {mb.nu:g}->{mn.nu:g}")
    if base.target != new.target:
        bits.append(f"target {base.target}->{new.target}")
    return ", ".join(bits) if bits else "no change"


def shift(base: Collision, new: Collision) -> CurveShift:
    """The exact Table II shift that maps the base collision's curves onto the new one's."""
    s, u, w = _factors(base, new)
    cs = CurveShift(s, u, w, "")
    rule = f"{_label(base, new)}: eps(v) {cs.eps_words}; tau(v) {cs.tau_words}"
    return replace(cs, rule=rule)


def shift_by_parameter(base: Collision, new: Collision) -> dict[str, CurveShift]:
    """The shift broken down by parameter, changing one at a time (the factors multiply exactly).

    Returns a dict keyed by the names of :data:`PARAMETERS` that differ, in that order, plus
    ``"combined"``.
    """
    out: dict[str, CurveShift] = {}
    cur = base
    mb, mn = base.material, new.material
    law_steps = {
        "D": ("D", lambda c: replace(c, material=replace(c.material, D=mn.D)), mb.D != mn.D),
        "eta0": ("eta0", lambda c: replace(c, eta0=new.eta0), base.eta0 != new.eta0),
        "eps0": ("eps0", lambda c: replace(c, eps0=new.eps0), base.eps0 != new.eps0),
    }
    steps = [
        ("E", lambda c: replace(c, material=replace(c.material, E=mn.E)), mb.E != mn.E),
        *(law_steps[p] for p in base.law.param_names),
        ("d", lambda c: replace(c, d=new.d), base.d != new.d),
        ("rho", lambda c: replace(c, material=replace(c.material, rho=mn.rho)), mb.rho != mn.rho),
        ("nu", lambda c: replace(c, material=replace(c.material, nu=mn.nu)), mb.nu != mn.nu),
        ("target", lambda c: replace(c, target=new.target), base.target != new.target),
    ]
    for name, step, changed in steps:
        if changed:
            nxt = step(cur)
            out[name] = shift(cur, nxt)
            cur = nxt
    out["combined"] = shift(base, new)
    return out
