"""Cached data store: the dashboard's only door to the physics backend.

Every function here calls :mod:`physics` (``collide``, ``trace``, ``scaling.shift``,
``closed_forms``) and packs the answer for the views; nothing is computed here that the backend
does not compute. Results are cached (LRU, bounded, shared by all sessions of the process) under
keys quantised to 12 significant figures. The module imports no Panel: the dashboard's worker
processes (:mod:`explorer.pool`) run these functions too.

The eps(v) curve grid
---------------------
Without gravity or cohesion every curve is a Table II shift of every other (``eps = f(beta)``,
``beta ∝ v^(1/5)``). The grid is therefore fixed for one canonical collision (the MCC preset,
:data:`CANONICAL_V`, covering ``beta`` from 1e-3 to 100) and carried to any other parameter set by the
backend's exact shift factor ``s`` (:func:`physics.scaling.shift`): ``v_i = s v_canonical_i``. Every
point keeps its ``beta_i``, so a change of ``E`` by 10 moves each point by exactly ``10^3`` and the
browser's in-drag rescaling (:mod:`explorer.clientside`) lands on the server's exact answer.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

import physics
from physics import closed_forms, laws, reduced, scaling, trace_table
from physics.api import Collision, Material
from physics.energy import EnergyTrace, energy_fractions, table_energy, in_table as energy_in_table

from .presets import DEFAULT_PRESET, PRESETS

__all__ = [
    "CurveData", "PointData", "TraceData", "CANONICAL_V", "curves", "point", "trace", "trace_from_table", "trace_data",
    "curve_shift", "quantise", "energy", "ENERGY_RTOL", "gravity_view", "cohesion_curve", "fig6_curve",
    "fig6_point", "cohesion_view", "clear_caches", "cached_entries", "lru_entries", "clear_lru",
]

#: Canonical impact velocities [m/s] of the MCC preset (free sphere, d = 100 um): beta from 1e-3 to 100
#: (``tests/explorer/test_store.py`` checks the range through the backend).
CANONICAL_V = (2.2771729071294e-21, 2.2771729071294e4)
#: Points per curve (master-table lookups).
N_TABLE = 400
#: Points of a drawn Fig. 1 trace.
TRACE_POINTS = 400
#: Solver tolerance of the drawn traces: the readout's end time, residual overlap and delta at separation
#: (4 significant figures at most) change by < 1e-10 against the engine's 1e-13, at half the cost
#: (``tests/physics/test_api.py::test_trace_display_tolerance_changes_nothing_shown``).
TRACE_RTOL = 1e-10
#: Slope-guide ranges in beta: small-v guide below, large-v guide above.
SMALL_BETA, LARGE_BETA = 0.3, 3.0



def quantise(x: float) -> float:
    """Round to 12 significant figures: cache keys for values that differ only by float noise."""
    return float(f"{float(x):.12g}")


def _collision(E, nu, rho, D, d, target) -> Collision:
    return Collision(Material(E=E, nu=nu, rho=rho, D=D), d=d, target=target)


def canonical_collision() -> Collision:
    p = PRESETS[DEFAULT_PRESET]
    return _collision(p.E, p.nu, p.rho, p.D, p.d, p.target)


@dataclass(frozen=True)
class CurveData:
    """eps(v), tau(v) and their guides on the shifted canonical grid (SI units).

    Attributes
    ----------
    v, eps, tau, beta : ndarray
        Impact velocity [m/s], restitution coefficient [-], collision time [s], group beta [-].
    tau_el : ndarray
        Elastic collision time (eq. 4 generalised to the target, ``physics.closed_forms``) [s].
    eps_small : ndarray
        ``1 - C1 beta`` for ``beta <= SMALL_BETA`` (``1 - eps ∝ v^(1/5)``), NaN elsewhere [-].
    eps_large : ndarray
        Guide ``eps_N (v/v_N)^(-1/3)`` (force) or ``^(-1)`` (overlap) through the last point, for
        ``beta >= LARGE_BETA``, NaN elsewhere [-].
    slope_large : str
        The large-v slope as text.
    method : str
        Backend method used.
    """

    v: np.ndarray
    eps: np.ndarray
    tau: np.ndarray
    beta: np.ndarray
    tau_el: np.ndarray
    eps_small: np.ndarray
    eps_large: np.ndarray
    slope_large: str
    method: str


@functools.lru_cache(maxsize=64)
def _curves(E, nu, rho, D, d, target, criterion) -> CurveData:
    method, n = "table", N_TABLE
    col = _collision(E, nu, rho, D, d, target)
    s = scaling.shift(canonical_collision(), col).v_factor
    v = np.geomspace(*CANONICAL_V, n) * s
    r = physics.collide(v, target=target, E=E, nu=nu, rho=rho, d=d, D=D, criterion=criterion, method=method)
    beta = np.asarray(r.group, dtype=float)
    tau_el = np.asarray(closed_forms.collision_time_elastic(col.geometry, v), dtype=float)
    small = np.where(beta <= SMALL_BETA, 1.0 - closed_forms.one_minus_eps_small_damping(beta), np.nan)
    p = -1.0 / 3.0 if criterion == "force" else -1.0
    large = np.where(beta >= LARGE_BETA, r.eps[-1] * (v / v[-1]) ** p, np.nan)
    slope = "\u22121/3" if criterion == "force" else "\u22121"
    return CurveData(v=v, eps=np.asarray(r.eps, float), tau=np.asarray(r.tau, float), beta=beta,
                     tau_el=tau_el, eps_small=small, eps_large=large, slope_large=slope, method=method)


def curves(*, E, nu, rho, D, d, target, criterion="force") -> CurveData:
    """eps(v) and tau(v) of one parameter set (cached)."""
    q = quantise
    return _curves(q(E), q(nu), q(rho), q(D), q(d), target, criterion)


@dataclass(frozen=True)
class PointData:
    """The readout at one impact velocity: beta [-], eps [-], tau [s], delta_max [m]."""

    v: float
    beta: float
    eps: float
    tau: float
    delta_max: float


@functools.lru_cache(maxsize=256)
def _point(E, nu, rho, D, d, target, criterion, v) -> PointData:
    r = physics.collide(np.array([v]), target=target, E=E, nu=nu, rho=rho, d=d, D=D, criterion=criterion,
                        method="table")
    return PointData(v=v, beta=float(r.group[0]), eps=float(r.eps[0]), tau=float(r.tau[0]),
                     delta_max=float(r.delta_max[0]))


def point(*, E, nu, rho, D, d, target, criterion="force", v) -> PointData:
    """beta, eps, tau and delta_max at impact velocity ``v`` [m/s] (cached)."""
    q = quantise
    return _point(q(E), q(nu), q(rho), q(D), q(d), target, criterion, q(v))


@dataclass(frozen=True)
class TraceData:
    """One collision in time, normalised as in Fig. 1.

    Attributes
    ----------
    t : ndarray
        Reduced time ``t / T`` [-] (``T`` = backend ``Trace.time_unit``).
    delta, ddelta, F_el, F_dis, F_total : ndarray
        Each divided by the maximum of its absolute value [-].
    t_end : float
        End of contact in reduced time [-].
    delta_end_rel : float
        Residual overlap at separation over the maximum overlap [-].
    delta_end, delta_max, time_unit, F_max : float
        [m], [m], [s], [N].
    eps : float
    """

    t: np.ndarray
    delta: np.ndarray
    ddelta: np.ndarray
    F_el: np.ndarray
    F_dis: np.ndarray
    F_total: np.ndarray
    t_end: float
    delta_end_rel: float
    delta_end: float
    delta_max: float
    time_unit: float
    F_max: float
    eps: float


def _norm(a: np.ndarray) -> np.ndarray:
    m = float(np.max(np.abs(a))) if a.size else 0.0
    return a / m if m > 0 and math.isfinite(m) else np.zeros_like(a)


def _table_trace(col: Collision, criterion: str, v: float, points: int) -> TraceData | None:
    """The trace from the cached trace tables (:mod:`physics.trace_table`), or None beyond them."""
    geom = col.geometry
    b = float(reduced.beta(geom, col.material.D, v))
    if not trace_from_table(criterion=criterion, beta=b):
        return None
    pt = trace_table.lookup(b, "hkk", criterion)
    t, c = pt.sample(points)
    L = float(reduced.length_scale(geom, v))
    T = float(reduced.time_scale(geom, v))
    return TraceData(
        t=t, delta=c["x"], ddelta=c["p"], F_el=c["f_el"], F_dis=c["f_dis"], F_total=c["f_total"], t_end=pt.tau,
        delta_end_rel=pt.x_end / pt.x_max, delta_end=pt.x_end * L, delta_max=pt.x_max * L, time_unit=T,
        F_max=pt.f_total_max * geom.m_eff * L / T**2, eps=pt.eps,
    )


@functools.lru_cache(maxsize=32)
def _trace(E, nu, rho, D, d, target, criterion, v, points) -> TraceData:
    tab = _table_trace(_collision(E, nu, rho, D, d, target), criterion, v, points)
    if tab is not None:
        return tab
    return trace_data(physics.trace(v, target=target, E=E, nu=nu, rho=rho, d=d, D=D, criterion=criterion,
                                    points=points, rtol=TRACE_RTOL))


def trace_data(tr: physics.Trace) -> TraceData:
    """An integrated :class:`physics.Trace` (any damping law) normalised as in Fig. 1."""
    T = tr.time_unit
    dmax = float(np.max(tr.delta))
    return TraceData(
        t=tr.t / T, delta=_norm(tr.delta), ddelta=_norm(tr.ddelta), F_el=_norm(tr.F_el),
        F_dis=_norm(tr.F_dis), F_total=_norm(tr.F_total), t_end=tr.t_end / T,
        delta_end_rel=tr.delta_end / dmax if dmax > 0 else 0.0, delta_end=tr.delta_end, delta_max=dmax,
        time_unit=T, F_max=float(np.max(np.abs(tr.F_total))), eps=tr.eps,
    )


def trace_from_table(*, criterion: str, beta: float) -> bool:
    """Are the trace at ``beta`` and its energy table lookups (else :func:`trace` and :func:`energy`
    integrate them)? The energy's table keeps 1e-9 over a shorter range than the trace's
    (:data:`physics.energy.TABLE_MAX`)."""
    return 0.0 <= beta <= trace_table.RANGES[("hkk", criterion)][1] and energy_in_table(beta, "hkk", criterion)


def trace(*, E, nu, rho, D, d, target, criterion="force", v, points=TRACE_POINTS) -> TraceData:
    """One collision at ``v`` [m/s], normalised as in Fig. 1 (cached).

    Without gravity or cohesion the normalised trace depends on ``beta`` alone: it is looked up in
    the trace tables (:mod:`physics.trace_table`, the same interpolation the browser runs while a
    slider is dragged, :data:`explorer.clientside.TRACE_JS`). Beyond the tables' range it is
    integrated (one backend call, ~10-50 ms).
    """
    q = quantise
    return _trace(q(E), q(nu), q(rho), q(D), q(d), target, criterion, q(v), int(points))


def curve_shift(base: Collision, new: Collision) -> scaling.CurveShift:
    """The backend's exact Table II shift from ``base`` to ``new``."""
    return scaling.shift(base, new)


#: Solver tolerance of the animation's energy panel beyond the trace tables' range: its three
#: fractions then sum to 1 to ~1e-10 (drawn as bars), at a tenth of the cost of the engine's 1e-13.
ENERGY_RTOL = 1e-10


@functools.lru_cache(maxsize=32)
def _energy(beta, criterion, points) -> EnergyTrace:
    if trace_from_table(criterion=criterion, beta=beta):
        return table_energy(beta, criterion=criterion, points=points)
    return energy_fractions(beta, criterion=criterion, points=points, rtol=ENERGY_RTOL)


def energy(*, beta: float, criterion: str = "force", points: int = 400) -> EnergyTrace:
    """Kinetic, stored elastic and dissipated energy in time at the reduced group ``beta`` (cached).

    Where the table keeps 1e-9 a lookup (:func:`physics.energy.table_energy`, ~1 ms), beyond it
    an integration (:func:`physics.energy.energy_fractions`, ~15 ms): in a server session that one
    runs in the worker pool with the trace, :func:`trace_with_energy`.
    """
    return _energy(quantise(beta), criterion, int(points))


def trace_with_energy(*, E, nu, rho, D, d, target, criterion="force", v, points=TRACE_POINTS):
    """``(trace, energy)`` of one collision at ``v`` [m/s]: :func:`trace` and :func:`energy` in one
    call, so that a worker-pool job computes both off the server's event loop."""
    beta = float(_collision(quantise(E), quantise(nu), quantise(rho), quantise(D), quantise(d), target)
                 .group(quantise(v)))
    return (trace(E=E, nu=nu, rho=rho, D=D, d=d, target=target, criterion=criterion, v=v, points=points),
            energy(beta=beta, criterion=criterion))


# --- gravity (Fig. 5a) and cohesion (Fig. 6) views -------------------------------------------------
# The two modules are imported lazily (inside the functions): nothing is imported at import time.

#: Points of the Fig. 5a eps(v) curve with gravity (~3 ms each, physics.gravity).
N_GRAVITY = 40
#: The Fig. 5a range ends this factor above the cutoff velocity (G ~ v^(-6/5) is then ~1e-5 of its
#: value at the cutoff: gravity no longer matters there).
GRAVITY_SPAN = 1e4
#: Drop height of the rebound sequence, in diameters (Sec. IV B: H = 100 d).
DROP_HEIGHT_D = 100.0
#: Rebounds of that drop the dashboard integrates (~5 ms each): with the cutoff search and the
#: N_GRAVITY impacts of the curve this bounds the view's cost before it starts (about a second on one
#: core at most). A nearly elastic sphere (small D) bounces thousands of times: the list then ends
#: here and the rest of the series is estimated (:func:`physics.gravity.drop`).
DROP_MAX_REBOUNDS = 60
#: Points of the cohesive eps(v) curve (~ms to tens of ms each, physics.cohesion).
N_COHESION = 40
#: Velocity window [m/s] of the cohesive eps(v) curve (the eps(v) plot's window), cut at BETA_MAX.
COHESION_V = (1e-6, 1e3)
#: Surface-energy range [J/m^2] of the Fig. 6 curve, and its points (table lookup: fast).
FIG6_GAMMA = (1e-6, 10.0)
N_FIG6 = 200


@dataclass(frozen=True)
class GravityViewData:
    """Fig. 5a for the current sphere dropped on a plane of its material (SI units).

    Attributes
    ----------
    v, eps : ndarray
        Impact velocities [m/s] where the sphere rebounds and eps there, with gravity (force criterion,
        :func:`physics.gravity.restitution_with_gravity`).
    v0, eps0 : ndarray
        The same range, denser, without gravity (master table, sphere on a plane) [m/s], [-].
    drop_v, drop_eps, drop_eps_rebound : ndarray
        Rebound sequence of a drop from ``H`` (:func:`physics.gravity.drop`) [m/s], [-]: each bounce's
        eps at separation and from the rebound (``sqrt(h/H)``).
    H, v_first, v_cutoff, delta_0 : float
        Drop height [m], first impact velocity ``sqrt(2 g H)`` [m/s], cutoff velocity [m/s],
        equilibrium overlap [m].
    drop_stopped : str
        Why the rebound list ends (:class:`physics.gravity.DropResult`): ``"rest"`` (the whole
        series) or ``"max_rebounds"`` (:data:`DROP_MAX_REBOUNDS` reached).
    drop_remaining, drop_remaining_time : float
        Rebounds still to come after the list and their flight time [s] (estimates; 0 at rest).
    """

    v: np.ndarray
    eps: np.ndarray
    v0: np.ndarray
    eps0: np.ndarray
    drop_v: np.ndarray
    drop_eps: np.ndarray
    drop_eps_rebound: np.ndarray
    H: float
    v_first: float
    v_cutoff: float
    delta_0: float
    drop_stopped: str
    drop_remaining: float
    drop_remaining_time: float


@functools.lru_cache(maxsize=32)
def _gravity_view(E, nu, rho, D, d, law: tuple = ()) -> GravityViewData:
    from physics import gravity

    lk = dict(law)  # damping and the law's own parameter; HKK with D when empty
    H = DROP_HEIGHT_D * d
    dr = gravity.drop(E=E, nu=nu, rho=rho, d=d, D=D, H=H, max_rebounds=DROP_MAX_REBOUNDS, **lk)
    vc = dr.v_cutoff
    v_first = math.sqrt(2.0 * dr.g * H)
    if math.isfinite(vc):
        hi = max(GRAVITY_SPAN * vc, 2.0 * v_first)
        lo = vc * (1.0 + 1e-4) if vc > 0 else hi / GRAVITY_SPAN
    else:  # no rebound at any impact velocity up to gravity.V_SEARCH_MAX: span the drop's own velocity
        hi = 2.0 * v_first
        lo = hi / GRAVITY_SPAN
    v = np.geomspace(lo, hi, N_GRAVITY)
    gc = gravity.restitution_with_gravity(v, E=E, nu=nu, rho=rho, d=d, D=D, **lk)
    ok = np.asarray(gc.rebounds, bool) & np.isfinite(gc.eps)
    v0 = np.geomspace(lo, hi, 200)
    r0 = physics.collide(v0, target="plane", E=E, nu=nu, rho=rho, d=d, D=D, criterion="force",
                         method="table", **lk)
    return GravityViewData(
        v=v[ok], eps=np.asarray(gc.eps, float)[ok], v0=v0, eps0=np.asarray(r0.eps, float),
        drop_v=np.array([r.v for r in dr.rebounds], float), drop_eps=np.array([r.eps for r in dr.rebounds], float),
        drop_eps_rebound=np.array([r.eps_rebound for r in dr.rebounds], float),
        H=H, v_first=v_first, v_cutoff=float(vc), delta_0=float(dr.delta_0), drop_stopped=dr.stopped,
        drop_remaining=float(dr.remaining), drop_remaining_time=float(dr.remaining_time))


def gravity_view(*, E, nu, rho, D, d, damping: str = laws.DEFAULT, **law_values) -> GravityViewData:
    """Fig. 5a data of the current sphere on a plane with gravity (0.3-1 s, bounded by
    :data:`DROP_MAX_REBOUNDS`; cached). ``damping`` and its parameters (``eps0``, ``eta0``) as
    :func:`physics.gravity.drop`; HKK reads ``D``."""
    q = quantise
    law = () if damping == laws.DEFAULT else (("damping", damping),
                                              *sorted((k, q(x)) for k, x in law_values.items() if k != "D"))
    return _gravity_view(q(E), q(nu), q(rho), q(D), q(d), law)


@dataclass(frozen=True)
class CohesionCurveData:
    """eps(v) with cohesion (JKR + eq. 10 damping, break at delta_c), SI units.

    Attributes
    ----------
    v, eps : ndarray
        Impact velocity [m/s], restitution coefficient [-] (0 where captured).
    captured : ndarray of bool
    """

    v: np.ndarray
    eps: np.ndarray
    captured: np.ndarray


@functools.lru_cache(maxsize=32)
def _cohesion_curve(E, nu, rho, D, d, target, gamma) -> CohesionCurveData:
    from physics import cohesion, jkr
    from physics.geometry import target_geometry

    geom = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    v = np.geomspace(*COHESION_V, N_COHESION)
    beta, _ = cohesion.groups(geom, D, jkr.work_of_adhesion(gamma), v)
    v = v[np.asarray(beta) <= cohesion.BETA_MAX]
    eps, captured = cohesion.restitution_curve(v, target=target, E=E, nu=nu, rho=rho, d=d, D=D, gamma=gamma)
    return CohesionCurveData(v=v, eps=np.asarray(eps, float), captured=np.asarray(captured, bool))


def cohesion_curve(*, E, nu, rho, D, d, target, gamma) -> CohesionCurveData:
    """eps(v) with cohesion at surface energy ``gamma`` [J/m^2] (cached): one integration per velocity
    (seconds in all), none when every velocity is captured (:func:`physics.cohesion.restitution_curve`)."""
    q = quantise
    return _cohesion_curve(q(E), q(nu), q(rho), q(D), q(d), target, q(gamma))


@dataclass(frozen=True)
class Fig6Data:
    """Fig. 6 for the current diameter: max over v of eps against gamma (table method), SI units.

    Attributes
    ----------
    gamma, eps_max, v_star : ndarray
        Surface energy [J/m^2], maximum restitution [-], velocity of the maximum [m/s] (nan if captured).
    gamma_c : float
        Capture threshold gamma_c(d) [J/m^2]: above it captured at every velocity.
    """

    gamma: np.ndarray
    eps_max: np.ndarray
    v_star: np.ndarray
    gamma_c: float


@functools.lru_cache(maxsize=32)
def _fig6(E, nu, rho, D, d, target) -> Fig6Data:
    from physics import cohesion

    kw = dict(target=target, E=E, nu=nu, rho=rho, D=D)
    gc = float(cohesion.capture_gamma(d, **kw))
    lo, hi = FIG6_GAMMA
    if math.isfinite(gc) and gc > 0:
        # start the curve well below gamma_c, but not below the table (chi ~ sqrt(gamma))
        tab = cohesion.fig6_table()
        g_tab = gc * (math.exp(tab.log_chi[0]) / tab.chi_c) ** 2 * 1.001
        lo = max(min(lo, 1e-4 * gc), g_tab)
        if lo >= hi:  # weak damping: chi stays below the table over the whole range; no curve
            return Fig6Data(gamma=np.empty(0), eps_max=np.empty(0), v_star=np.empty(0), gamma_c=gc)
    g = np.geomspace(lo, hi, N_FIG6)
    e, vs = cohesion.fig6(g, d=d, method="table", **kw)
    return Fig6Data(gamma=g, eps_max=np.asarray(e, float), v_star=np.asarray(vs, float), gamma_c=gc)


def fig6_curve(*, E, nu, rho, D, d, target) -> Fig6Data:
    """The Fig. 6 curve eps_max(gamma) and gamma_c for the current sphere (table; cached)."""
    q = quantise
    return _fig6(q(E), q(nu), q(rho), q(D), q(d), target)


@functools.lru_cache(maxsize=256)
def _fig6_point(E, nu, rho, D, d, target, gamma) -> tuple:
    from physics import cohesion

    kw = dict(target=target, E=E, nu=nu, rho=rho, D=D)
    e, vs = cohesion.fig6(np.array([gamma]), d=d, method="table", **kw)
    return float(e[0]), float(vs[0]), float(cohesion.capture_diameter(gamma, **kw))


def fig6_point(*, E, nu, rho, D, d, target, gamma) -> tuple:
    """``(eps_max [-], v_star [m/s], d_c [m])`` at the current surface energy (cached)."""
    q = quantise
    return _fig6_point(q(E), q(nu), q(rho), q(D), q(d), target, q(gamma))


def cohesion_view(*, E, nu, rho, D, d, target, gamma) -> tuple:
    """Everything the cohesion view draws: ``(cohesion_curve, fig6_curve, fig6_point)`` (cached)."""
    kw = dict(E=E, nu=nu, rho=rho, D=D, d=d, target=target)
    return cohesion_curve(**kw, gamma=gamma), fig6_curve(**kw), fig6_point(**kw, gamma=gamma)


#: This module's result caches (the LRU functions above), for :func:`clear_caches`.
_CACHES = (_curves, _point, _trace, _energy, _gravity_view, _cohesion_curve, _fig6, _fig6_point)


def clear_caches() -> int:
    """Empty this module's result caches; returns the number of entries dropped.

    A serving process calls it once its last session is gone (:func:`explorer.memory.release`):
    entries made during the sessions would otherwise pin the heap pages around them.
    """
    return clear_lru(_CACHES)


def cached_entries() -> int:
    """Entries held in this module's result caches."""
    return lru_entries(_CACHES)


def lru_entries(functions) -> int:
    """Entries held in the caches of these ``functools.lru_cache`` functions."""
    return sum(f.cache_info().currsize for f in functions)


def clear_lru(functions) -> int:
    """Empty the caches of these ``functools.lru_cache`` functions; returns the entries dropped."""
    n = lru_entries(functions)
    for f in functions:
        f.cache_clear()
    return n
