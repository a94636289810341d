"""Cached universal Fig. 1 traces: overlap, rate and forces over reduced time against the group.

Without gravity or cohesion a collision's time series in reduced units (:mod:`physics.reduced`)
depends on the group ``b`` alone (``beta`` for HKK, eq. 5; ``b`` of eq. 6 for the prescribed law).
This table holds, per damping law and end criterion, the normalised trace of Fig. 1

* ``y = (x / x_max)^alpha`` (the overlap's power in the damping force; ``alpha = 1/2`` for eq. 5,
  ``1/4`` for eq. 6) and ``x'`` (the rate; its maximum is the impact value 1),
* ``q``, the dissipated fraction of the impact energy, ``2 w`` with ``w = int b x^alpha x'^2 dt`` the
  damping work per unit mass integrated by the solver alongside the motion (eq. 5's damping power;
  :mod:`physics.energy` reads it so that kinetic, elastic and dissipated energy are each accurate
  and their sum is a check),

from which the normalised overlap ``X = y^m`` (``m = 1/alpha``), elastic force ``X^(3/2)``,
dissipative force ``b x_max^alpha y x' / max|F_dis|`` and total force follow without cancellation
or a square root of an interpolated value near zero, so that a slider move costs a lookup instead of an integration, in Python and, with the same
arithmetic, in the browser (:data:`LOOKUP_JS` is generated from the same constants).

Representation
--------------
Time is split at the turning point ``t_max`` into two phases, each with its own coordinate on
``[0, 1]`` in which the solution is analytic, sampled at the ``N + 1`` Chebyshev-Lobatto points and
evaluated by barycentric interpolation:

* compression, ``t = t_max w^m`` (``m = 1/alpha``): the first touch, ``x ~ t - (4/15) b t^(5/2)``
  for HKK, is a power series in ``w`` (the substitution of :mod:`physics.integrate`);
* restitution, ``t = t_max + t_max (exp(lam (1 - (1 - z_F z)^m)) - 1)``. The inner power removes the
  square root of the overlap where it returns to zero: at ``t_v = tau + x_end / eps``, the end of
  contact for the overlap criterion and the (virtual) zero of the overlap, linearly continued, for
  the force criterion, whose end ``tau`` is then at ``z = 1`` (``z_F < 1``). The exponential grades
  the time from the fast relaxation after the turning point (time scale ``t_max``) to the slow creep
  of strong damping (``lam = ln(1 + (t_v - t_max) / t_max)``).

In ``u = ln b`` the node values and the scalars (``ln t_max``, ``ln(tau - t_max)``,
``ln(t_v - t_max)``, ``ln x_max``, ``ln eps``, ``ln max|F_dis|``, ``ln max|F_total|``) are
interpolated by Lagrange polynomials through :data:`ORDER` neighbouring knots of a uniform grid
(:data:`KNOTS_PER_DECADE`). The trace is drawn over its contact ``[0, tau]`` of the same ``b``, so it
is compared with direct integration at equal normalised times ``t / tau``: near a square-root end an
error ``d tau`` of the end would otherwise show as ``sqrt(d tau)``. Below the first knot (``b < B_MIN``) the first knot's trace is used
(the trace changes by ``O(b)`` there). The end of contact ``tau`` is a tabulated scalar: the last
point of a trace is its end exactly, not a sample near it.

The worst errors against direct integration are measured in ``tests/physics/test_trace_table.py``. The table
ships as ``physics/data/trace_tables.npz`` with a provenance sidecar (:mod:`physics.data`), is
verified on load and, if missing or stale, rebuilt into the user's cache with progress on stderr.
Regenerate the shipped copy with::

    python -m physics tables --rebuild --only trace_tables --out physics/data
"""

from __future__ import annotations

import functools
import math
import os
import sys
import time
from dataclasses import dataclass

import numpy as np

from . import data
from .laws import LAWS
from .reduced import CRITERIA

__all__ = ["TraceTable", "TracePoint", "load", "build", "table", "lookup", "map_params", "phase_times",
           "phase_coordinates", "barycentric", "SPEC", "FORMAT", "RANGES",
           "KNOTS_PER_DECADE", "NODES", "ORDER", "FIELDS", "DRAWN_FIELDS", "CURVES", "SCALARS", "first_knots"]

FORMAT = 2
GENERATOR = "python -m physics tables --rebuild --only trace_tables --out physics/data"
RTOL = 1e-13
#: Lowest tabulated group; below it the first knot's trace is used.
B_MIN = 1e-7
#: Tabulated range of the group per (law, criterion): the master curves' range for HKK; for eq. 6
#: ``b = (sqrt(5)/2) C(eps0) < sqrt(5)``; ``b <= 0.7`` is ``eps0 >= 0.36``. Above, the largest total
#: force moves from the elastic to the damping peak (a kink in ``max|F_total|`` near ``b = 0.8`` that
#: the stencil would smear to 6e-6) and towards ``sqrt(5)`` the overlap criterion's creep never ends.
RANGES = {
    ("hkk", "force"): (B_MIN, 1e7),
    ("hkk", "overlap"): (B_MIN, 1e3),
    ("prescribed", "force"): (B_MIN, 0.7),
    ("prescribed", "overlap"): (B_MIN, 0.7),
}
#: Knots per decade of ``b``: the overlap criterion's end, where the attraction nearly stops the
#: separation (HKK ``b`` ~ 1 to 10, eq. 6 towards its upper end), needs three times the density
#: for the energy fractions' 1e-9 (at 40 the trace moves by 5e-9 between knots near HKK's b = 3).
KNOTS_PER_DECADE = {("hkk", "force"): 20, ("hkk", "overlap"): 60, ("prescribed", "force"): 20,
                    ("prescribed", "overlap"): 40}
#: Chebyshev-Lobatto intervals per phase (``NODES + 1`` points): 40 keeps the compression's
#: boundary layer at ``b = 1e7`` to 2e-10 in ``x'^2`` (32 gave 2e-8).
NODES = 40
#: Knots of the Lagrange stencil in ``ln b``: between knots the energy fractions of
#: :mod:`physics.energy` move by up to 3e-9 with 8 (HKK's overlap criterion near ``b = 3``, eq. 6
#: near its upper end), 4e-10 with 10 and 6e-11 with 12.
ORDER = 12
#: Tabulated trace fields: ``(x / x_max)^alpha``, ``x'`` and the dissipated fraction ``q = 2 w``.
FIELDS = ("y", "p", "q")
#: The fields the browser reads (:mod:`physics.energy`'s quadrature of the damping power replaces ``q``
#: there, which keeps the embedded tables small).
DRAWN_FIELDS = ("y", "p")
#: Normalised curves of :meth:`TracePoint.at` (each over the maximum of its absolute value).
CURVES = ("x", "p", "f_el", "f_dis", "f_total")
#: Tabulated scalars (natural logarithms, reduced units).
SCALARS = ("ln_tmax", "ln_dB", "ln_dV", "ln_xmax", "ln_eps", "ln_fdis", "r_fdis", "ln_ftot", "r_ftot")


def _key(law: str, criterion: str) -> str:
    return f"{law}_{criterion}"


def _grid(law: str, criterion: str) -> np.ndarray:
    lo, hi = RANGES[(law, criterion)]
    k = KNOTS_PER_DECADE[(law, criterion)]
    n = int(math.ceil(math.log10(hi / lo) * k - 1e-9)) + 1
    return math.log(lo) + np.arange(n) * (math.log(10.0) / k)


def lobatto(n: int = NODES) -> np.ndarray:
    """Chebyshev-Lobatto points on ``[0, 1]``, ascending."""
    return 0.5 * (1.0 - np.cos(np.pi * np.arange(n + 1) / n))


def _bary_weights(n: int = NODES) -> np.ndarray:
    w = np.where(np.arange(n + 1) % 2 == 0, 1.0, -1.0)
    w[0] *= 0.5
    w[-1] *= 0.5
    return w


def barycentric(values: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Interpolate node values ``(..., NODES + 1)`` at points ``x`` in ``[0, 1]`` -> ``(..., len(x))``."""
    nodes = lobatto(values.shape[-1] - 1)
    w = _bary_weights(values.shape[-1] - 1)
    d = np.asarray(x, float)[:, None] - nodes[None, :]
    hit = d == 0.0
    d[hit] = 1.0
    c = w / d
    c[np.any(hit, axis=1)] = hit[np.any(hit, axis=1)].astype(float)
    c /= c.sum(axis=1, keepdims=True)
    return values @ c.T


def map_params(tmax: float, dB: float, dV: float, m: int) -> tuple[float, float]:
    """``(lam, z_F)`` of the restitution coordinate from ``t_max``, ``tau - t_max``, ``t_v - t_max``."""
    lam = math.log1p(dV / tmax)
    H = math.log1p(dB / tmax) / lam
    zF = 1.0 - max(1.0 - H, 0.0) ** (1.0 / m)
    return lam, zF


def phase_times(tmax: float, dB: float, dV: float, m: int, w: np.ndarray, z: np.ndarray):
    """Reduced times of compression coordinates ``w`` and restitution coordinates ``z``."""
    lam, zF = map_params(tmax, dB, dV, m)
    tA = tmax * np.asarray(w, float) ** m
    h = 1.0 - (1.0 - zF * np.asarray(z, float)) ** m
    tB = tmax + tmax * np.expm1(lam * h)
    return tA, tB


def phase_coordinates(t: np.ndarray, tmax: float, dB: float, dV: float, m: int):
    """``(in_compression, coordinate)`` of reduced times ``t`` in ``[0, tau]`` (inverse of :func:`phase_times`)."""
    lam, zF = map_params(tmax, dB, dV, m)
    t = np.asarray(t, float)
    a = t <= tmax
    w = np.clip(t / tmax, 0.0, 1.0) ** (1.0 / m)
    h = np.log1p(np.maximum(t - tmax, 0.0) / tmax) / lam
    z = (1.0 - np.maximum(1.0 - h, 0.0) ** (1.0 / m)) / zF
    return a, np.where(a, w, np.clip(z, 0.0, 1.0))


# --------------------------------------------------------------------------------------- build
def _fields(r, b: float, alpha: float, t: np.ndarray) -> np.ndarray:
    """Unnormalised ``x, x', F_dis, F_total, 2 w`` (per unit mass, reduced) at times ``t``."""
    x, p, w = r.at(t, work=True)
    fd = b * x**alpha * p
    return np.array([x, p, fd, x**1.5 + fd, 2.0 * w])


def _abs_max(f, t_lo: float, t_hi: float) -> float:
    """``max |f(t)|`` on ``[t_lo, t_hi]``: a dense sample refined by a bounded scalar search."""
    from scipy.optimize import minimize_scalar

    tt = np.linspace(t_lo, t_hi, 4001)
    y = np.abs(f(tt))
    i = int(np.argmax(y))
    lo, hi = tt[max(i - 1, 0)], tt[min(i + 1, tt.size - 1)]
    if hi <= lo:
        return float(y[i])
    res = minimize_scalar(lambda s: -abs(float(f(np.array([s]))[0])), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-14 * max(1.0, abs(hi))})
    return float(max(y[i], -res.fun))


def knot(args) -> tuple[np.ndarray, np.ndarray]:
    """``(scalars, nodes)`` of one knot: :data:`SCALARS` and ``(2, len(FIELDS), NODES + 1)`` node values."""
    from .integrate import solve_reduced

    u, law, criterion = args
    b = math.exp(u)
    lw = LAWS[law]
    r = solve_reduced(b, law=law, criterion=criterion, rtol=RTOL, dense=True)
    tmax, tau = r.t_max, r.tau
    dV = (tau - tmax) + (r.x_end / r.eps if criterion == "force" else 0.0)
    nd = lobatto()
    tA, tB = phase_times(tmax, tau - tmax, dV, lw.m, nd, nd)
    tB[-1] = tau
    raw = np.stack([_fields(r, b, lw.alpha, tA), _fields(r, b, lw.alpha, tB)])  # (2, 5, N+1)
    if criterion == "overlap":
        # x(tau) = 0 by definition; the dense output's rounding there, raised to the power alpha,
        # would be noise of order 1e-4 (eq. 6) that no interpolation in b could follow
        q_end = raw[1, 4, -1]
        raw[1, :, -1] = 0.0
        raw[1, 1, -1] = -r.eps
        raw[1, 4, -1] = q_end
    # Maxima of the positive (repulsive) and the negative part of each force, over each phase's own
    # coordinate: each is smooth in b, while their larger one switches branch (the attraction at the
    # end of the overlap criterion overtakes the damping's push) and would not be.
    fmax = []
    for j in (2, 3):
        for sign in (1.0, -1.0):
            best = 0.0
            for ph in (0, 1):
                def f(c, ph=ph, j=j, sign=sign):
                    ta, tb = phase_times(tmax, tau - tmax, dV, lw.m, c, c)
                    return np.maximum(sign * _fields(r, b, lw.alpha, ta if ph == 0 else tb)[j], 0.0)
                best = max(best, _abs_max(f, 0.0, 1.0))
            fmax.append(best)
    nodes = np.stack([(raw[:, 0] / r.x_max) ** lw.alpha, raw[:, 1], raw[:, 4]], axis=1)  # (2, 3, N+1)
    scal = np.array([math.log(tmax), math.log(tau - tmax), math.log(dV), math.log(r.x_max), math.log(r.eps),
                     math.log(fmax[0]), fmax[1] / fmax[0], math.log(fmax[2]), fmax[3] / fmax[2]])
    return scal, nodes


def build(path, progress=sys.stderr, *, workers: int | None = None):
    """Integrate every knot of every (law, criterion) and write the table and its sidecar at ``path``.

    About three CPU-minutes (the overlap criterion's creep near ``b = 1e3`` dominates), spread over
    every core; progress goes to ``progress`` from the first second.
    """
    t0 = time.perf_counter()
    jobs = [(u, law, c) for (law, c) in RANGES for u in _grid(law, c)]
    # expensive knots first, so the pool stays balanced
    order = sorted(range(len(jobs)), key=lambda i: -(jobs[i][0] if jobs[i][2] == "overlap" else -99))
    solved = data.run_pool(knot, [jobs[i] for i in order], label="trace tables, knots", workers=workers,
                           progress=progress)
    results = [None] * len(jobs)
    for i, r in zip(order, solved):
        results[i] = r
    arrays = {}
    k = 0
    for law, c in RANGES:
        u = _grid(law, c)
        chunk = results[k:k + u.size]
        k += u.size
        arrays[f"{_key(law, c)}_u"] = u
        arrays[f"{_key(law, c)}_scalars"] = np.array([s for s, _ in chunk])
        arrays[f"{_key(law, c)}_nodes"] = np.array([n for _, n in chunk])
    data.write(path, arrays, _meta(seconds=time.perf_counter() - t0))
    return path


def _meta(seconds=None) -> dict:
    return {
        "format": FORMAT,
        "what": "normalised reduced Fig. 1 traces (x/x_max)^alpha, x' and the dissipated fraction 2w vs "
                "(ln b, phase coordinate), with t_max, tau, x_max, eps and the force maxima",
        "paper": "Antypov, Elliott & Hancock, Phys. Rev. E 84, 021303 (2011), Secs. III B-C, Fig. 1",
        "generator": GENERATOR,
        "solver": f"scipy.integrate.solve_ivp DOP853 dense output, rtol={RTOL}, atol=1e-40, t = s^m substitution",
        "ranges": {_key(*k): list(v) for k, v in RANGES.items()},
        "knots_per_decade": {_key(*k): v for k, v in KNOTS_PER_DECADE.items()},
        "nodes": NODES,
        "order": ORDER,
        "fields": list(FIELDS),
        "scalars": list(SCALARS),
        "seconds": None if seconds is None else round(seconds, 1),
    }


# --------------------------------------------------------------------------------------- lookup
def _stencil(u0: float, h: float, n: int, u: float) -> tuple[int, np.ndarray]:
    """First knot and Lagrange weights of the :data:`ORDER`-point stencil around ``u`` (clamped grid)."""
    x = (min(max(u, u0), u0 + (n - 1) * h) - u0) / h
    i = min(max(int(math.floor(x)) - (ORDER // 2 - 1), 0), n - ORDER)
    w = np.ones(ORDER)
    for j in range(ORDER):
        for k in range(ORDER):
            if k != j:
                w[j] *= (x - (i + k)) / (j - k)
    return i, w


@dataclass(frozen=True)
class TracePoint:
    """The interpolated trace at one group ``b`` (reduced units).

    Attributes
    ----------
    group : float
    law, criterion : str
    t_max, tau, t_v : float
        Turning point, end of contact, and the restitution coordinate's end (``tau`` for the overlap
        criterion).
    x_max, eps, f_dis_max, f_total_max : float
        Maximum overlap, restitution coefficient, maxima of ``|F_dis|`` and ``|F_total|`` (per unit
        mass).
    nodes : ndarray
        ``(2, len(FIELDS), NODES + 1)`` node values of both phases (compression, restitution).
    """

    group: float
    law: str
    criterion: str
    t_max: float
    tau: float
    t_v: float
    x_max: float
    eps: float
    f_dis_max: float
    f_total_max: float
    nodes: np.ndarray

    @property
    def x_end(self) -> float:
        """Residual reduced overlap at separation (0 for the overlap criterion)."""
        m = LAWS[self.law].m
        return 0.0 if self.criterion == "overlap" else float(self.nodes[1, 0, -1]) ** m * self.x_max

    def sample(self, points: int = 400) -> tuple[np.ndarray, dict]:
        """``(t, curves)`` at ``points`` reduced times: half uniform in the compression coordinate
        (so the square-root start is drawn), half uniform in the restitution coordinate, ending at
        ``tau`` exactly. ``curves`` as in :meth:`at`."""
        if not (isinstance(points, (int, np.integer)) and 4 <= points <= 100_000):
            raise ValueError(f"points = {points!r} is out of range; valid range: integers in [4, 100000]")
        nA = points // 2
        nB = points - nA
        w = np.arange(nA) / nA
        z = np.arange(nB) / (nB - 1)
        m = LAWS[self.law].m
        tA, tB = phase_times(self.t_max, self.tau - self.t_max, self.t_v - self.t_max, m, w, z)
        tB[-1] = self.tau
        t = np.concatenate([tA, tB])
        return t, self._curves(np.concatenate([barycentric(self.nodes[0], w), barycentric(self.nodes[1], z)],
                                              axis=1), t.shape)

    def _curves(self, out: np.ndarray, shape) -> dict:
        m = LAWS[self.law].m
        y = np.maximum(out[0], 0.0).reshape(shape)
        p = out[1].reshape(shape)
        al = LAWS[self.law].alpha
        f_el = self.x_max**1.5 * y ** (1.5 * m)
        f_dis = self.group * self.x_max**al * y * p
        return {"x": y**m, "p": p, "f_el": y ** (1.5 * m), "f_dis": f_dis / self.f_dis_max,
                "f_total": (f_el + f_dis) / self.f_total_max}

    def at(self, t) -> dict:
        """Normalised ``x, p, f_el, f_dis, f_total`` at reduced times ``0 <= t <= tau`` (arrays)."""
        t = np.asarray(t, float)
        m = LAWS[self.law].m
        a, c = phase_coordinates(t.ravel(), self.t_max, self.tau - self.t_max, self.t_v - self.t_max, m)
        out = np.empty((self.nodes.shape[1], c.size))
        if np.any(a):
            out[:, a] = barycentric(self.nodes[0], c[a])
        if np.any(~a):
            out[:, ~a] = barycentric(self.nodes[1], c[~a])
        return self._curves(out, t.shape)


@dataclass(frozen=True)
class TraceTable:
    """The loaded trace tables of every (law, criterion), with their provenance."""

    data: dict
    meta: dict

    def point(self, group: float, law: str = "hkk", criterion: str = "force") -> TracePoint:
        """The trace at group ``b`` (``0 <= b <=`` the table's upper end for this law and criterion)."""
        from . import _validate as V

        V.choice("law", law, LAWS)
        V.choice("criterion", criterion, CRITERIA)
        lo, hi = RANGES[(law, criterion)]
        b = float(group)
        if not (math.isfinite(b) and 0.0 <= b <= hi * (1 + 1e-12)):
            raise ValueError(f"group = {b!r} is out of range for the {law}/{criterion} trace table; "
                             f"valid range: 0 <= group <= {hi:g}")
        key = _key(law, criterion)
        u = self.data[f"{key}_u"]
        i, w = _stencil(float(u[0]), float(u[1] - u[0]), u.size, math.log(max(b, lo)))
        s = w @ self.data[f"{key}_scalars"][i:i + ORDER]
        nodes = np.tensordot(w, self.data[f"{key}_nodes"][i:i + ORDER], axes=1)
        tmax, dB, dV, xm, eps = np.exp(s[:5])
        fd = math.exp(s[5]) * max(1.0, s[6])
        ft = math.exp(s[7]) * max(1.0, s[8])
        return TracePoint(group=b, law=law, criterion=criterion, t_max=tmax, tau=tmax + dB, t_v=tmax + dV,
                          x_max=xm, eps=eps, f_dis_max=fd, f_total_max=ft, nodes=nodes)

    def arrays(self, law: str, criterion: str, fields: tuple[str, ...] = FIELDS) -> dict:
        """The raw grid, scalars and node values of one (law, criterion), e.g. to embed in a page.

        ``fields`` selects the node fields (in :data:`FIELDS` order; :data:`DRAWN_FIELDS` for the
        browser's copy)."""
        key = _key(law, criterion)
        nodes = self.data[f"{key}_nodes"]
        if tuple(fields) != FIELDS:
            nodes = nodes[:, :, [FIELDS.index(f) for f in fields]]
        return {"u": self.data[f"{key}_u"], "scalars": self.data[f"{key}_scalars"], "nodes": nodes}

    def first_knots(self, law: str = "hkk", criterion: str = "force") -> tuple[TracePoint, TracePoint]:
        """The traces at the two lowest knots (``b = B_MIN`` and the next): below the table the
        damping acts to first order in ``b``, so quantities at equal normalised time ``t / tau``
        follow from these two by linear extrapolation in ``b`` (:mod:`physics.energy`)."""
        u = self.data[f"{_key(law, criterion)}_u"]
        return self.point(math.exp(u[0]), law, criterion), self.point(math.exp(u[1]), law, criterion)


_META = _meta()
#: The data file: verified against the format, ranges, grid and representation; built by :func:`build`.
SPEC = data.Spec(
    name="trace_tables",
    expect={k: v for k, v in _META.items() if k in ("format", "ranges", "knots_per_decade", "nodes", "order",
                                                   "fields", "scalars")},
    columns=tuple(f"{_key(*k)}_{c}" for k in RANGES for c in ("u", "scalars", "nodes")),
    build=build, what="the trace tables", cpu_seconds=200.0)


def load(directory=None, *, rebuild: bool = True) -> TraceTable:
    """Read and verify the trace tables.

    ``directory=None`` looks where :func:`physics.data.load` looks (shipped, then cached) and
    rebuilds into the cache if ``rebuild``; a ``directory`` reads only that directory.
    """
    from pathlib import Path

    got = data.read(SPEC, Path(directory)) if directory is not None else data.load(SPEC, rebuild=rebuild)
    return TraceTable(data=got.arrays, meta=got.meta)


@functools.lru_cache(maxsize=1)
def table() -> TraceTable:
    """The process-wide table, loaded on first use."""
    return load()


def lookup(group: float, law: str = "hkk", criterion: str = "force") -> TracePoint:
    """The interpolated trace at group ``b`` from the process-wide table."""
    return table().point(group, law, criterion)


@functools.lru_cache(maxsize=16)
def first_knots(law: str = "hkk", criterion: str = "force") -> tuple[TracePoint, TracePoint]:
    """:meth:`TraceTable.first_knots` of the process-wide table."""
    return table().first_knots(law, criterion)
