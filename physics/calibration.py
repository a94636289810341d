"""One damping law calibrated to another: the parameter that gives a stated eps at one size and velocity.

Every law of :mod:`physics.laws` answers ``eps = f_form(b)`` through its reduced form and its group
``b(geometry, parameter, v)``. Calibrating a law to ``eps`` at ``(d, v)`` is therefore two 1-D
root finds, both cheap: the group ``b*`` with ``f_form(b*) = eps`` on the form's master table (or
its trace table), then the parameter value whose group at ``(d, v)`` is ``b*`` (a closed form per
evaluation). The calibrated laws agree at that one point and differ everywhere else: how each
predicts a sphere of another size at the same ``v`` is the question of the paper's Table III
(Sec. IV B) asked of every law.

Cost bound: where the form has a table (or a trace table) every evaluation is a lookup; a form with
neither (none of the registered laws beyond the trace tables' range) integrates one reduced
collision per evaluation, at most :data:`MAX_SOLVES` of them (cached).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from . import laws as _laws
from .geometry import ContactGeometry

__all__ = ["Calibrated", "calibrate", "reduced_eps_tau", "lookup_range", "parameter_for_group", "group_range",
           "MAX_SOLVES", "GROUP_RANGE_DIRECT"]

#: Most reduced integrations one calibration may run (forms without any table only).
MAX_SOLVES = 60
#: Group range searched for a form without a master table when its parameter does not bound it.
GROUP_RANGE_DIRECT = (1e-7, 1e3)
#: Relative tolerance of the calibrated group (far below the 4 figures any readout shows).
XTOL = 1e-13


def _trace_table_law(law: _laws.DampingLaw, criterion: str) -> str | None:
    """The registered law whose trace table answers ``law``'s reduced form (the same form), or None."""
    from . import trace_table as TT

    for (name, crit) in TT.RANGES:
        other = _laws.LAWS.get(name)
        if crit == criterion and other is not None and other.form == law.form:
            return name
    return None


def lookup_range(law: _laws.DampingLaw, criterion: str) -> tuple[float, float] | None:
    """Groups ``(lo, hi)`` where :func:`reduced_eps_tau` is a table lookup for ``law``, or None.

    A master table answers any group up to its upper end (below it the small-damping limit is
    exact); otherwise a trace table of the same form answers within its range.
    """
    from . import master, trace_table as TT

    if law.form.table is not None:
        if law.form.table == master.SPEC.name:
            return 0.0, float(master.BETA_MAX[criterion])
        # a hair inside the last knot: its group, rounded through ln and exp, may land just outside
        return 0.0, float(law.form.group_max(criterion)) * (1.0 - 1e-9)
    other = _trace_table_law(law, criterion)
    if other is None:
        return None
    return 0.0, float(TT.RANGES[(other, criterion)][1])


def reduced_eps_tau(law: _laws.DampingLaw, group, criterion: str = "force"):
    """``(eps, tau*)`` [-] of ``law``'s reduced problem at the groups ``group`` (arrays).

    A lookup within :func:`lookup_range`. Beyond it: HKK's master table answers every group (its
    asymptotes); another form's master table answers nothing (NaN: integrating there can take seconds
    to minutes, e.g. a dashpot's overlap creep near capture); a form without a master table (a group
    free of ``v``) integrates each distinct group once (cached, ~10-20 ms).
    """
    from . import api, master, trace_table as TT
    from .integrate import NeverSeparates

    b = np.atleast_1d(np.asarray(group, dtype=float))
    rng = lookup_range(law, criterion)
    eps, tau = np.empty_like(b), np.empty_like(b)
    inside = np.zeros(b.shape, bool) if rng is None else (b >= rng[0]) & (b <= rng[1])
    if law.form.table == master.SPEC.name:
        e, _, t, _ = master.lookup(b, criterion, form=law.form.name)
        return np.asarray(e, float), np.asarray(t, float)
    if law.form.table is not None:
        eps[:], tau[:] = np.nan, np.nan
        if np.any(inside):
            e, _, t, _ = master.lookup(b[inside], criterion, form=law.form.name)
            eps[inside], tau[inside] = e, t
        return eps, tau
    if np.any(inside):
        other = _trace_table_law(law, criterion)
        for i in np.flatnonzero(inside):
            pt = TT.lookup(float(b[i]), other, criterion)
            eps[i], tau[i] = pt.eps, pt.tau
    for i in np.flatnonzero(~inside):
        try:
            r = api._solve_cached(float(b[i]), law.name, criterion, "direct", None)
        except NeverSeparates:  # the damping holds the bodies: no rebound, no end of contact
            eps[i], tau[i] = 0.0, math.inf
            continue
        eps[i], tau[i] = r.eps, r.tau
    return eps, tau


def group_range(law: _laws.DampingLaw, geom: ContactGeometry, v: float, criterion: str) -> tuple[float, float]:
    """The groups a calibration of ``law`` searches at ``(geom, v)``: those its parameter reaches,
    within the law's lookup range where it has one."""
    p = law.params[0]
    lo_p = p.lo if not p.lo_open else p.lo + 1e-12 * max(1.0, abs(p.lo))
    ends = [float(law.group(geom, {p.name: x}, v)) for x in (lo_p, p.hi) if math.isfinite(x)]
    # a master table bounds the search (beyond it eps is negligible); a trace table does not: beyond
    # its range each evaluation integrates (bounded by MAX_SOLVES)
    rng = lookup_range(law, criterion) if law.form.table is not None else GROUP_RANGE_DIRECT
    lo, hi = max(rng[0], GROUP_RANGE_DIRECT[0]), rng[1]
    if len(ends) == 2:
        lo, hi = max(lo, min(ends)), min(hi, max(ends))
    return lo, hi


def parameter_for_group(law: _laws.DampingLaw, geom: ContactGeometry, v: float, group: float) -> float:
    """The value of ``law``'s parameter whose group at ``(geom, v)`` is ``group``.

    A law whose group is a power of its parameter (``D``, ``eta0``) is solved in closed form from
    two evaluations; otherwise (``eps0``) by bisection on the parameter's range (the group is
    monotonic in it). ``ValueError`` if no value of the range gives ``group``.
    """
    p = law.params[0]
    g = lambda x: float(law.group(geom, {p.name: x}, v))  # noqa: E731
    if p.hi == math.inf:
        g1, g2 = g(1.0), g(2.0)
        if g1 > 0.0 and g2 > 0.0:
            e = math.log(g2 / g1) / math.log(2.0)
            if abs(e) > 1e-9:
                x = (group / g1) ** (1.0 / e)
                if math.isfinite(x) and p.lo <= x:
                    return x
        raise ValueError(f"group = {group:.6g} is not reached by {p.name} of damping = {law.name!r}; "
                         f"valid range of {p.name}: {p.range_text}")
    lo = p.lo if not p.lo_open else p.lo + 1e-15
    f = lambda x: g(x) - group  # noqa: E731
    flo, fhi = f(lo), f(p.hi)
    if flo == 0.0:
        return lo
    if fhi == 0.0:
        return p.hi
    if flo * fhi > 0.0:
        raise ValueError(f"group = {group:.6g} is not reached by {p.name} of damping = {law.name!r}; "
                         f"valid range of {p.name}: {p.range_text}")
    return float(brentq(f, lo, p.hi, xtol=1e-15, rtol=1e-15))


@dataclass(frozen=True)
class Calibrated:
    """A law calibrated to ``eps`` at one size and velocity.

    Attributes
    ----------
    law : str
        Registry name.
    values : dict
        The law's parameter(s) by name, SI (:attr:`physics.laws.Parameter.unit`).
    group : float
        Its group at the calibration point [-].
    eps : float
        The eps it gives there [-] (the target, to the root finder's tolerance).
    """

    law: str
    values: dict
    group: float
    eps: float


@functools.lru_cache(maxsize=512)
def _calibrate(name: str, eps: float, geom: ContactGeometry, v: float, criterion: str, _law) -> Calibrated:
    law = _laws.get(name)
    lo, hi = group_range(law, geom, v, criterion)
    count = [0]

    def f(u):
        count[0] += 1
        if count[0] > MAX_SOLVES + 4:
            raise ValueError(f"damping = {name!r}: no calibration within {MAX_SOLVES} evaluations")
        return math.log(max(float(reduced_eps_tau(law, math.exp(u), criterion)[0][0]), 1e-300)) - math.log(eps)

    ulo, uhi = math.log(lo), math.log(hi)
    rng = lookup_range(law, criterion)
    if rng is not None and law.form.table is not None and rng[0] <= lo and hi <= rng[1]:
        # all lookups: one vectorised scan narrows the bracket to one grid step (fewer scalar steps)
        u = np.linspace(ulo, uhi, 65)
        e = reduced_eps_tau(law, np.exp(u), criterion)[0]
        k = int(np.searchsorted(-e, -eps))  # eps(b) decreases along the grid
        if 0 < k < u.size:
            ulo, uhi = float(u[k - 1]), float(u[k])
    flo, fhi = f(ulo), f(uhi)
    if flo < 0.0 or fhi > 0.0:  # eps(b) decreases from ~1 at small b
        e_hi = math.exp(flo) * eps
        e_lo = math.exp(fhi) * eps
        raise ValueError(f"eps = {eps:.6g} is out of range for damping = {name!r} at this size and velocity; "
                         f"valid range: [{e_lo:.4g}, {e_hi:.4g}] (the groups its parameter reaches)")
    b = math.exp(brentq(f, ulo, uhi, xtol=XTOL, rtol=1e-15, maxiter=MAX_SOLVES))
    value = parameter_for_group(law, geom, v, b)
    vals = {law.params[0].name: value}
    return Calibrated(law=name, values=vals, group=b, eps=float(reduced_eps_tau(law, b, criterion)[0][0]))


def calibrate(law: str, eps: float, geom: ContactGeometry, v: float, criterion: str = "force") -> Calibrated:
    """Calibrate ``law`` so that its eps at ``(geom, v)`` is ``eps``.

    Parameters
    ----------
    law : str
        A name of :data:`physics.laws.LAWS` (a law with one parameter).
    eps : float
        Target restitution coefficient [-], ``0 < eps < 1``.
    geom : physics.geometry.ContactGeometry
        The contact (material, size, target: Table I).
    v : float
        Impact velocity [m/s].
    criterion : {"force", "overlap"}
        End of contact (Sec. III C).

    Returns
    -------
    Calibrated

    Raises
    ------
    ValueError
        ``eps`` outside ``(0, 1)``, or not reached by the law's parameter range (the message gives
        the range of eps it reaches at this point).
    """
    from . import _validate as V

    lw = _laws.get(law)
    e = V.in_range("eps", eps, 0.0, 1.0, lo_open=True, hi_open=True)
    vv = V.velocity("v", v)
    V.choice("criterion", criterion, ("force", "overlap"))
    if len(lw.params) != 1:
        raise ValueError(f"damping = {law!r} has {len(lw.params)} parameters; a calibration to one eps "
                         "needs exactly one")
    # the law object is part of the key: a law registered again under its name is calibrated anew
    return _calibrate(law, float(f"{e:.15g}"), geom, float(f"{vv:.15g}"), criterion, lw)
