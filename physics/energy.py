"""Where the energy of one collision goes: kinetic, stored elastic and dissipated, in time.

In the reduced units of :mod:`physics.reduced` (eq. 7 divided by the effective mass, lengths in
``L = (v^2/k)^(2/5)``, times in ``T = L/v``) the motion is

.. math:: x'' = -x^{3/2} - b\\,x^{\\alpha}\\,x', \\qquad x(0) = 0,\\; x'(0) = 1 .

Multiplying by ``x'`` and integrating from first touch gives the energy balance per unit mass

.. math:: \\tfrac12 x'^2 + \\tfrac25 x^{5/2} + w = \\tfrac12, \\qquad w(t) = \\int_0^t b\\,x^{\\alpha} x'^2\\,dt',

the Hertz potential ``(2/5) k delta^(5/2)`` of the elastic force ``k delta^(3/2)`` (eq. 2) being
``(2/5) x^(5/2)`` in these units (``k L^(5/2) = v^2``). As fractions of the initial kinetic energy
``1/2``:

* kinetic ``K = x'^2`` (at separation ``eps^2``, eq. 1);
* stored elastic ``U = (4/5) x^(5/2)`` (with the force criterion the bodies separate still
  deformed, so ``U > 0`` remains at separation, Sec. III C);
* dissipated ``Q = 2 w``, integrated by the solver alongside the motion (the damping power, eq. 5),
  **not** computed as ``1 - K - U``: ``K + U + Q = 1`` is then a check of the integration.

Before first touch the bodies approach at constant speed (``K = 1``); after separation ``K``,
``U`` and ``Q`` keep their values at separation.

Without gravity and cohesion the same fractions are a lookup: :func:`table_energy` reads ``K``,
``U`` and ``Q`` from the trace table's columns (:mod:`physics.trace_table`: ``x' = p``,
``x = x_max y^m`` and the dissipated fraction ``q = 2 w``, tabulated from the solver's integrated
damping work), each interpolated on its own, so each is accurate to the table's 1e-9 and
``K + U + Q = 1`` remains a check (``K`` is the square of an interpolated value, not a column: the
sum holds only where every fraction does). Below the table's first knot (``b < 1e-7``) the damping
acts to first order in ``b``: the fractions at equal normalised time ``t / tau`` follow by linear
extrapolation in ``b`` from the two lowest knots (at ``b = 0`` exactly ``Q = 0``, ``K + U = 1``).

The browser's copy of the table drops ``q`` (smaller pages); it integrates the damping power
``dQ/dt = 2 b x^alpha x'^2`` of the drawn ``y, p`` by Simpson panels instead
(:func:`quadrature_energy_at`, the arithmetic it runs).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import trace_table as TT
from .integrate import solve_reduced
from .laws import LAWS

__all__ = ["EnergyTrace", "energy_fractions", "table_energy", "table_energy_at", "quadrature_energy_at",
           "PANELS", "TABLE_MAX", "in_table"]

#: Largest group per (law, criterion) up to which :func:`table_energy` keeps every fraction to 1e-9
#: of the impact energy (measured in ``tests/physics/test_energy_columns.py``). Beyond it, and for a
#: pair not listed, the fractions are integrated (:func:`energy_fractions`): for HKK's force criterion
#: above ``b = 1e5`` the dissipated column's boundary layer at first touch is resolved by the 41
#: Chebyshev nodes only to 4e-10 .. 5e-9; eq. 6's overlap criterion keeps its elastic share only to
#: 5e-9 (the overlap is ``y^4`` of the tabulated ``y``).
TABLE_MAX = {("hkk", "force"): 1e5, ("hkk", "overlap"): 1e3, ("prescribed", "force"): 0.7}


def in_table(group: float, law: str = "hkk", criterion: str = "force") -> bool:
    """Does :func:`table_energy` answer the group ``b`` of ``law`` and ``criterion`` to 1e-9?"""
    hi = TABLE_MAX.get((law, criterion))
    return hi is not None and 0.0 <= group <= hi


#: Simpson panels per contact phase of :func:`quadrature_energy_at` (the browser's dissipation quadrature).
PANELS = 128


@dataclass(frozen=True)
class EnergyTrace:
    """The energy of one collision as fractions of the initial kinetic energy.

    Attributes
    ----------
    t : ndarray
        Reduced time ``t/T`` from first touch to separation [-].
    kinetic, elastic, dissipated : ndarray
        Kinetic ``x'^2``, stored elastic ``(4/5) x^(5/2)`` and dissipated ``2 w`` energy [-].
    t_end : float
        Separation (end of contact), reduced [-].
    eps : float
        Restitution coefficient; ``kinetic[-1] = eps^2``.
    group : float
        The reduced group ``b`` (``beta`` for HKK).
    criterion, law : str
    """

    t: np.ndarray
    kinetic: np.ndarray
    elastic: np.ndarray
    dissipated: np.ndarray
    t_end: float
    eps: float
    group: float
    criterion: str
    law: str

    def at(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(kinetic, elastic, dissipated)`` at reduced times ``t`` (any, also before or after contact).

        Linear interpolation between the samples, which keeps the sum of the three at 1.
        """
        t = np.asarray(t, float)
        inside = np.clip(t, 0.0, self.t[-1])
        out = [np.interp(inside, self.t, a) for a in (self.kinetic, self.elastic, self.dissipated)]
        before = t < 0
        out[0] = np.where(before, 1.0, out[0])
        out[1] = np.where(before, 0.0, out[1])
        out[2] = np.where(before, 0.0, out[2])
        return out[0], out[1], out[2]


def energy_fractions(group: float, *, criterion: str = "force", law: str = "hkk", points: int = 400,
                     rtol: float = 1e-13) -> EnergyTrace:
    """Kinetic, stored elastic and dissipated energy of the reduced collision ``group`` in time.

    Parameters
    ----------
    group : float
        ``b >= 0``: ``beta`` of :func:`physics.reduced.beta` (``Collision.group(v)``) for HKK.
    criterion : {"force", "overlap"}
        End of contact (Sec. III C).
    law : {"hkk", "prescribed"}
        Damping law (eq. 5, or eq. 6's ``x^(1/4)``).
    points : int
        Samples from first touch to separation.
    rtol : float
        Solver tolerance (the three fractions sum to 1 to about this, see the module docstring).
    """
    if not (isinstance(points, (int, np.integer)) and 2 <= points <= 100_000):
        raise ValueError(f"points = {points!r} is out of range; valid range: integers in [2, 100000]")
    r = solve_reduced(group, law=law, criterion=criterion, rtol=rtol, trace_points=int(points))
    tr = r.trace
    return EnergyTrace(t=tr.t, kinetic=tr.p**2, elastic=0.8 * tr.x**2.5, dissipated=2.0 * tr.w,
                       t_end=float(tr.t_end), eps=float(r.eps), group=float(r.group), criterion=criterion,
                       law=law)


def _dissipation_rate(point: TT.TracePoint, phase: int, c: np.ndarray) -> np.ndarray:
    """``dQ/dc = 2 b x_max^alpha y p^2 dt/dc`` on the coordinate ``c`` of a contact phase (0: compression)."""
    m = LAWS[point.law].m
    y, p = TT.barycentric(point.nodes[phase][:2], c)  # the drawn fields y, p (the browser has no q)
    y = np.maximum(y, 0.0)
    if phase == 0:  # t = t_max w^m
        dt = m * point.t_max * c ** (m - 1)
    else:  # t = t_max + t_max (exp(lam h) - 1), h = 1 - (1 - z_F z)^m
        lam, zF = TT.map_params(point.t_max, point.tau - point.t_max, point.t_v - point.t_max, m)
        h = 1.0 - (1.0 - zF * c) ** m
        dt = point.t_max * lam * np.exp(lam * h) * m * zF * (1.0 - zF * c) ** (m - 1)
    return 2.0 * point.group * point.x_max ** LAWS[point.law].alpha * y * p**2 * dt


def _dissipated_knots(point: TT.TracePoint, panels: int):
    """Per phase, ``(Q, dQ/dc)`` at the panel ends ``c = k/panels``: composite Simpson, cumulative."""
    c = np.arange(panels + 1) / panels
    mid = (np.arange(panels) + 0.5) / panels
    out, q0 = [], 0.0
    for phase in (0, 1):
        g, gm = _dissipation_rate(point, phase, c), _dissipation_rate(point, phase, mid)
        q = q0 + np.concatenate([[0.0], np.cumsum((g[:-1] + 4.0 * gm + g[1:]) / (6.0 * panels))])
        out.append((q, g))
        q0 = float(q[-1])
    return out


def quadrature_energy_at(point: TT.TracePoint, t, *, panels: int = PANELS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(kinetic, elastic, dissipated)`` of a table trace at reduced times ``0 <= t <= tau`` from its
    drawn fields alone: the dissipation by composite Simpson quadrature of the damping power, cubic
    Hermite between panel ends (the browser's arithmetic; accurate to about 1e-7).

    Parameters
    ----------
    point : physics.trace_table.TracePoint
        The looked-up trace (:func:`physics.trace_table.lookup`), with at least the fields
        :data:`physics.trace_table.DRAWN_FIELDS`.
    t : array_like
        Reduced times ``t/T`` [-] within the contact.
    panels : int
        Simpson panels per phase (the quadrature's error falls as ``panels^-4``).
    """
    m = LAWS[point.law].m
    t = np.asarray(t, float)
    cur = point.at(t)
    a, c = TT.phase_coordinates(t.ravel(), point.t_max, point.tau - point.t_max, point.t_v - point.t_max, m)
    knots = _dissipated_knots(point, panels)
    q = np.empty(c.size)
    for phase, sel in ((0, a), (1, ~a)):
        Q, g = knots[phase]
        cc = c[sel] * panels
        k = np.minimum(np.floor(cc).astype(int), panels - 1)
        s = cc - k
        hh = 1.0 / panels
        # cubic Hermite: the values and slopes of Q at both panel ends
        q[sel] = ((2 * s**3 - 3 * s**2 + 1) * Q[k] + (s**3 - 2 * s**2 + s) * hh * g[k]
                  + (-2 * s**3 + 3 * s**2) * Q[k + 1] + (s**3 - s**2) * hh * g[k + 1])
    x = point.x_max * cur["x"]
    return cur["p"] ** 2, 0.8 * x**2.5, q.reshape(t.shape)


def _columns_energy_at(point: TT.TracePoint, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(x'^2, (4/5) x^(5/2), q)`` from the three tabulated fields at reduced times ``t`` in the contact."""
    m = LAWS[point.law].m
    a, c = TT.phase_coordinates(t.ravel(), point.t_max, point.tau - point.t_max, point.t_v - point.t_max, m)
    out = np.empty((3, c.size))
    for phase, sel in ((0, a), (1, ~a)):
        if np.any(sel):
            out[:, sel] = TT.barycentric(point.nodes[phase], c[sel])
    x = point.x_max * np.maximum(out[0], 0.0) ** m
    return (out[1] ** 2).reshape(t.shape), (0.8 * x**2.5).reshape(t.shape), out[2].reshape(t.shape)


def table_energy_at(point: TT.TracePoint, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(kinetic, elastic, dissipated)`` of a table trace at reduced times ``0 <= t <= tau``.

    Each fraction is interpolated from its own table column (see the module docstring), to 1e-9 of
    the impact energy against direct integration (``tests/physics/test_energy_columns.py``). Below
    the table (``point.group`` under its first knot) the fractions at the normalised times
    ``t / point.tau`` are extrapolated linearly in ``b`` from the two lowest knots.

    Parameters
    ----------
    point : physics.trace_table.TracePoint
        The looked-up trace (:func:`physics.trace_table.lookup`).
    t : array_like
        Reduced times ``t/T`` [-] within the contact.
    """
    t = np.asarray(t, float)
    k0, k1 = TT.first_knots(point.law, point.criterion)
    if point.group >= k0.group:
        return _columns_energy_at(point, t)
    s = t / point.tau
    e0, e1 = _columns_energy_at(k0, s * k0.tau), _columns_energy_at(k1, s * k1.tau)
    r = (point.group - k0.group) / (k1.group - k0.group)
    return tuple(a + r * (b - a) for a, b in zip(e0, e1))


def table_energy(group: float, *, criterion: str = "force", law: str = "hkk", points: int = 400) -> EnergyTrace:
    """:func:`energy_fractions` of the reduced collision ``group`` as a trace-table lookup (no integration).

    Sampled at the times of :meth:`physics.trace_table.TracePoint.sample` (ending at separation
    exactly). Valid where :func:`in_table` holds (:data:`TABLE_MAX`); there every fraction agrees with
    :func:`energy_fractions` to 1e-9 of the impact energy.
    """
    if not (isinstance(points, (int, np.integer)) and 4 <= points <= 100_000):
        raise ValueError(f"points = {points!r} is out of range; valid range: integers in [4, 100000]")
    if not in_table(group, law, criterion):
        hi = TABLE_MAX.get((law, criterion))
        where = f"0 <= group <= {hi:g}" if hi is not None else "none (integrate: energy_fractions)"
        raise ValueError(f"group = {group!r} is out of range for the {law}/{criterion} energy table; "
                         f"valid range: {where}")
    pt = TT.lookup(group, law, criterion)
    t, _ = pt.sample(int(points))
    k, u, q = table_energy_at(pt, t)
    return EnergyTrace(t=t, kinetic=k, elastic=u, dissipated=q, t_end=float(pt.tau), eps=float(pt.eps),
                       group=float(group), criterion=criterion, law=law)
