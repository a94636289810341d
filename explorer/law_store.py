"""Cached data of every damping law for the dashboard: curves, the readout point, the trace, and the
other laws calibrated to the same eps (the overlay and its Table III question).

The default law (HKK) keeps its own specialised path in :mod:`explorer.store` (its canonical grid and
trace tables). Every other law of :data:`physics.laws.LAWS` is answered here from the registry
alone: its curves on a grid fixed in its group ``b`` (so that a Table II shift moves every point
along ``v`` and keeps its ``b``, as the browser's in-drag rescale assumes), looked up in the master
table of its reduced form. A law whose form has no master table (eq. 6 and its kin) has a group free
of ``v``: one reduced collision answers every velocity (:func:`physics.calibration.reduced_eps_tau`,
a trace-table lookup within its range, one integration beyond). :func:`is_lookup` says beforehand
whether an answer integrates: in a server session such answers come from the worker pool.

Like :mod:`explorer.store`, nothing here imports Panel (the pool's workers run these functions).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

import physics
from physics import calibration, closed_forms, laws
from physics.geometry import target_geometry

from .store import TRACE_RTOL, CurveData, PointData, TraceData, clear_lru, lru_entries, quantise, trace_data

__all__ = ["GROUP_GRID", "N_LAW", "FLAT_V", "SMALL_GROUP", "SIZE_RATIO", "curves", "point", "is_lookup",
           "trace", "trace_with_energy", "OverlayLaw", "Overlay", "overlay", "values_key", "calibrated", "pool_kw", "check_tabulated",
           "clear_caches", "cached_entries"]

#: Group range of a law's curve grid: from deep in the small-damping regime up to the top of its
#: master table (capped), where eps has fallen to a few per cent or less.
GROUP_GRID = (1e-5, 1e3)
#: Points per curve (table lookups).
N_LAW = 600
#: Velocity range [m/s] of a flat law's curve (its eps is the same at every v).
FLAT_V = (1e-9, 1e6)
#: Groups below this get the small-damping guide ``1 - C1 b``.
SMALL_GROUP = 0.3
#: The overlay's readout: each law's eps for a sphere this many times smaller, at the same v (Table III).
SIZE_RATIO = 0.1


def values_key(values) -> tuple:
    """A law's parameters (a dict, or ``(name, value)`` pairs) as a hashable, quantised cache key."""
    return tuple(sorted((k, quantise(v)) for k, v in dict(values).items()))


def pool_kw(kw: dict) -> dict:
    """Keywords of a function here with ``values`` as ``(name, value)`` pairs: hashable, as a worker-pool
    request's key needs (every function here accepts either form)."""
    return {**kw, "values": tuple(sorted(dict(kw["values"]).items()))}


def check_tabulated(law: laws.DampingLaw, group: float, criterion: str) -> None:
    """``ValueError`` if ``group`` lies beyond the master table of ``law``'s form (HKK's answers every
    group): there an integration can take seconds to minutes (a dashpot's creep near capture), so the
    dashboard asks for another point instead of starting one."""
    from physics import master

    if law.form.table is None or law.form.table == master.SPEC.name:
        return
    hi = calibration.lookup_range(law, criterion)[1]
    if not group <= hi:
        names = ", ".join(p.name for p in law.params)
        raise ValueError(f"b = {group:.4g} is out of range for damping = {law.name!r} with criterion = "
                         f"{criterion!r} (its group at the traced v and d); valid range: b <= {hi:g} "
                         f"(its tables): another v, d or {names}")


def _grid_groups(law: laws.DampingLaw, criterion: str) -> np.ndarray:
    rng = calibration.lookup_range(law, criterion)
    hi = min(GROUP_GRID[1], rng[1]) if rng is not None else GROUP_GRID[1]
    return np.geomspace(GROUP_GRID[0], hi, N_LAW)


def is_lookup(*, damping: str, criterion: str, E, nu, rho, d, target, values: dict, v: float | None = None) -> bool:
    """Are this law's curves (and its readout point at ``v`` [m/s], if given) table lookups, or do
    they integrate? Invalid parameters count as a lookup: they fail at once, without integrating."""
    law = laws.get(damping)
    values = dict(values)
    rng = calibration.lookup_range(law, criterion)
    if rng is None:
        return False
    if law.pure_shift and v is None:
        return law.form.table is not None
    try:
        g = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
        b = float(law.group(g, law.check(values), 1.0 if v is None else v))
    except ValueError:
        return True
    return rng[0] <= b <= rng[1]


@functools.lru_cache(maxsize=64)
def _curves(damping, criterion, E, nu, rho, d, target, vkey, _law) -> CurveData:
    law = laws.get(damping)
    values = law.check(dict(vkey))
    g = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    if law.pure_shift:
        b = _grid_groups(law, criterion)
        b1 = float(law.group(g, values, 1.0))
        v = (b / b1) ** (1.0 / law.v_exponent)
        order = np.argsort(v)
        v, b = v[order], b[order]
        eps, tau_r = calibration.reduced_eps_tau(law, b, criterion)
    else:
        v = np.geomspace(*FLAT_V, N_LAW)
        b = np.full(v.shape, float(law.group(g, values, 1.0)))
        e, t = calibration.reduced_eps_tau(law, b[:1], criterion)
        eps, tau_r = np.full(v.shape, e[0]), np.full(v.shape, t[0])
    T = (g.k ** -0.4) * v ** -0.2  # the time unit of every law's reduced problem
    tau = tau_r * T
    small = np.where(b <= SMALL_GROUP, 1.0 - law.form.small_damping * b, np.nan)
    return CurveData(v=v, eps=np.asarray(eps, float), tau=np.asarray(tau, float), beta=b,
                     tau_el=np.asarray(closed_forms.collision_time_elastic(g, v), float), eps_small=small,
                     eps_large=np.full(v.shape, np.nan), slope_large="", method="table")


def curves(*, damping: str, criterion: str = "force", E, nu, rho, d, target, values: dict) -> CurveData:
    """eps(v) and tau(v) of any registered law (cached); ``values`` its parameters by name (SI)."""
    q = quantise
    return _curves(damping, criterion, q(E), q(nu), q(rho), q(d), target, values_key(values), laws.get(damping))


@functools.lru_cache(maxsize=256)
def _point(damping, criterion, E, nu, rho, d, target, vkey, v, _law) -> PointData:
    law = laws.get(damping)
    kw = dict(vkey)
    D = kw.pop("D", 0.0)
    if not law.pure_shift and is_lookup(damping=damping, criterion=criterion, E=E, nu=nu, rho=rho, d=d,
                                        target=target, values=dict(vkey)):
        # a flat law within its trace table: the readout from the table (no integration)
        from physics import reduced, trace_table as TT

        g = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
        b = float(law.group(g, law.check(dict(vkey)), v))
        other = calibration._trace_table_law(law, criterion)
        pt = TT.lookup(b, other, criterion)
        return PointData(v=v, beta=b, eps=float(pt.eps), tau=float(pt.tau * reduced.time_scale(g, v)),
                         delta_max=float(pt.x_max * reduced.length_scale(g, v)))
    g = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    check_tabulated(law, float(law.group(g, law.check(dict(vkey)), v)), criterion)
    r = physics.collide(np.array([v]), target=target, E=E, nu=nu, rho=rho, d=d, D=D, criterion=criterion,
                        method="table", damping=damping, **kw)
    return PointData(v=v, beta=float(r.group[0]), eps=float(r.eps[0]), tau=float(r.tau[0]),
                     delta_max=float(r.delta_max[0]))


def point(*, damping: str, criterion: str = "force", E, nu, rho, d, target, values: dict, v) -> PointData:
    """The readout of any law at impact velocity ``v`` [m/s] (cached)."""
    q = quantise
    return _point(damping, criterion, q(E), q(nu), q(rho), q(d), target, values_key(values), q(v), laws.get(damping))




@functools.lru_cache(maxsize=32)
def _trace(damping, criterion, E, nu, rho, d, target, vkey, v, points, _law) -> TraceData:
    kw = dict(vkey)
    D = kw.pop("D", 0.0)
    law = laws.get(damping)
    g = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    check_tabulated(law, float(law.group(g, law.check(dict(vkey)), v)), criterion)
    return trace_data(physics.trace(v, target=target, E=E, nu=nu, rho=rho, d=d, D=D, criterion=criterion,
                                    points=points, rtol=TRACE_RTOL, damping=damping, **kw))


def trace(*, damping: str, criterion: str = "force", E, nu, rho, d, target, values: dict, v,
          points: int = 400) -> TraceData:
    """One collision of any law at ``v`` [m/s], normalised as in Fig. 1 (integrated, ~10-50 ms; cached)."""
    q = quantise
    return _trace(damping, criterion, q(E), q(nu), q(rho), q(d), target, values_key(values), q(v), int(points),
                  laws.get(damping))


def trace_with_energy(*, damping: str, criterion: str = "force", E, nu, rho, d, target, values: dict, v,
                      points: int = 400):
    """``(trace, energy)`` of one collision of any law: one worker-pool job, off the event loop."""
    from physics.energy import energy_fractions

    law = laws.get(damping)
    g = target_geometry(target, E=quantise(E), nu=quantise(nu), rho=quantise(rho), d=quantise(d))
    b = float(law.group(g, law.check(dict(values)), quantise(v)))
    tr = trace(damping=damping, criterion=criterion, E=E, nu=nu, rho=rho, d=d, target=target, values=values, v=v,
               points=points)
    return tr, energy_fractions(b, criterion=criterion, law=damping, points=points, rtol=TRACE_RTOL)


# ------------------------------------------------------------------ the overlay: every other law, same eps

@dataclass(frozen=True)
class OverlayLaw:
    """One other law calibrated to the selected law's eps at the traced (v, d).

    Attributes
    ----------
    name, label : str
        Registry name and label.
    param, unit : str
        The calibrated parameter's name and unit.
    value : float
        Its calibrated value (SI), nan if the law cannot reach that eps (``message`` says why).
    v, eps : ndarray
        Its eps(v) curve [m/s], [-] (empty if not calibrated).
    eps_small : float
        Its eps for a sphere :data:`SIZE_RATIO` times the diameter, at the same v [-] (nan if not calibrated).
    message : str
        Why the law has no calibration here ("" if it has one).
    note : str
        Why ``eps_small`` is not given although the law is calibrated ("" if it is).
    """

    name: str
    label: str
    param: str
    unit: str
    value: float
    v: np.ndarray
    eps: np.ndarray
    eps_small: float
    message: str = ""
    note: str = ""


@dataclass(frozen=True)
class Overlay:
    """The selected law's eps at the traced point, its own prediction for the smaller sphere, and the
    other laws calibrated to that eps (:class:`OverlayLaw`, registry order)."""

    damping: str
    eps: float
    eps_small: float
    v: float
    d: float
    others: tuple


def _eps_at(law: laws.DampingLaw, geom, values: dict, v: float, criterion: str) -> float:
    return float(calibration.reduced_eps_tau(law, float(law.group(geom, values, v)), criterion)[0][0])


@functools.lru_cache(maxsize=32)
def _overlay(damping, criterion, E, nu, rho, d, target, vkey, v, _registry) -> Overlay:
    sel = laws.get(damping)
    vals = sel.check(dict(vkey))
    g = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    g_small = target_geometry(target, E=E, nu=nu, rho=rho, d=d * SIZE_RATIO)
    check_tabulated(sel, float(sel.group(g, vals, v)), criterion)
    eps = _eps_at(sel, g, vals, v, criterion)
    out = []
    for name, law in laws.LAWS.items():
        if name == damping or len(law.params) != 1:
            continue
        p = law.params[0]
        try:
            cal = calibration.calibrate(name, eps, g, v, criterion)
        except ValueError as exc:
            out.append(OverlayLaw(name, law.label, p.name, p.unit, math.nan, np.array([]), np.array([]), math.nan,
                                  str(exc)))
            continue
        cv = curves(damping=name, criterion=criterion, E=E, nu=nu, rho=rho, d=d, target=target, values=cal.values)
        small = _eps_at(law, g_small, cal.values, v, criterion)
        why = "" if math.isfinite(small) else (
            f"for d = {d * SIZE_RATIO:.3g} m its group (b = {float(law.group(g_small, cal.values, v)):.4g}) is "
            "beyond its tables")
        out.append(OverlayLaw(name, law.label, p.name, p.unit, float(cal.values[p.name]), cv.v, cv.eps, small,
                              note=why))
    # the selected law's own prediction for the smaller sphere; nan (the table says why) beyond its tables
    return Overlay(damping=damping, eps=eps, eps_small=_eps_at(sel, g_small, vals, v, criterion), v=v, d=d,
                   others=tuple(out))


def overlay(*, damping: str, criterion: str = "force", E, nu, rho, d, target, values: dict, v) -> Overlay:
    """Every other law calibrated to the selected law's eps at ``(v, d)``, with its eps(v) curve and
    its eps at ``SIZE_RATIO d`` (cached). A calibration is two 1-D root finds on the tables; a flat
    law whose eps lies beyond its trace table integrates (bounded: :data:`physics.calibration.MAX_SOLVES`)."""
    q = quantise
    return _overlay(damping, criterion, q(E), q(nu), q(rho), q(d), target, values_key(values), q(v),
                    tuple(laws.LAWS.values()))


def calibrated(*, name: str, damping: str, criterion: str = "force", E, nu, rho, d, target, values, v) -> dict:
    """Law ``name``'s parameters calibrated to the eps of law ``damping`` at ``(v, d)`` (SI, by name);
    ``ValueError`` saying why if ``name`` cannot reach that eps. One calibration (two 1-D root finds
    on the tables), not the whole overlay."""
    law, src = laws.get(name), laws.get(damping)
    if name == damping:
        raise ValueError(f"name = {name!r} is the law calibrated to; valid: another law of {', '.join(laws.names())}")
    q = quantise
    g = target_geometry(target, E=q(E), nu=q(nu), rho=q(rho), d=q(d))
    eps = _eps_at(src, g, src.check(dict(values)), q(v), criterion)
    return dict(calibration.calibrate(law.name, eps, g, q(v), criterion).values)


#: This module's result caches (the LRU functions above), for :func:`clear_caches`.
_CACHES = (_curves, _point, _trace, _overlay)


def clear_caches() -> int:
    """Empty this module's result caches; returns the number of entries dropped (as
    :func:`explorer.store.clear_caches`)."""
    return clear_lru(_CACHES)


def cached_entries() -> int:
    """Entries held in this module's result caches."""
    return lru_entries(_CACHES)
