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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .integrate import solve_reduced

__all__ = ["EnergyTrace", "energy_fractions"]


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
