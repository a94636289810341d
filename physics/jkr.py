"""JKR contact mechanics of an adhesive elastic sphere (Sec. V, eqs. 11-15).

With the effective modulus ``E_eff`` and radius ``r_eff`` of :mod:`physics.geometry` and the work
of adhesion ``w`` [J/m^2], the Johnson-Kendall-Roberts contact of contact radius ``a`` has

.. math::

    \\delta(a) = \\frac{a^2}{r_\\mathrm{eff}} - \\sqrt{\\frac{2\\pi w a}{E_\\mathrm{eff}}}
    \\quad (11), \\qquad
    F_\\mathrm{JKR}(a) = \\frac{4E_\\mathrm{eff}a^3}{3r_\\mathrm{eff}} - \\sqrt{8\\pi w E_\\mathrm{eff}a^3}
    \\quad (12),

and ``F_JKR(a_0) = 0`` at

.. math:: a_0 = \\left(\\frac{9\\pi w r_\\mathrm{eff}^2}{2E_\\mathrm{eff}}\\right)^{1/3} \\quad (13).

The transcription of eq. 13 drops the exponent 1/3 (without it ``a_0`` would be an area, not a length):
``4 E a^3/(3 r) = sqrt(8 pi w E a^3)`` gives ``a^3 = 9 pi w r^2 / (2E)``. With ``a_0``,
``2 pi w / E = 4 a_0^3 / (9 r^2)``, so

.. math::

    \\delta(a) = \\frac{a^2}{r_\\mathrm{eff}}\\left(1-\\frac23\\sqrt{a_0^3/a^3}\\right) \\quad (14),
    \\qquad
    F_\\mathrm{JKR}(a) = \\frac{4E_\\mathrm{eff}a^3}{3r_\\mathrm{eff}}\\left(1-\\sqrt{a_0^3/a^3}\\right)
    \\quad (15).

The transcription's eq. 14 carries a stray factor ``l`` after the root; the derivation shows there is
none.

Landmarks (``t = a/a0``; all derived here, recomputed in ``tests/physics/test_jkr.py``):

* first touch / snap-in, ``delta = 0``: ``t^(3/2) = 2/3``, ``t = (4/9)^(1/3) = 0.7631`` (paper: 0.76);
  the force there is ``(8/9) F_pull-off``.
* maximum tension (pull-off under force control), ``dF/da = 0``: ``t^(3/2) = 1/2``,
  ``t = 4^(-1/3) = 0.6300`` (paper: 0.63), ``F = -E a0^3/(3 r) = -(3/2) pi w r_eff``.
* end of the stable branch (separation under displacement control), ``d delta/da = 0``:
  ``t^(3/2) = 1/6``, ``t = 36^(-1/3) = 0.3029`` (paper: 0.30), ``F = (5/9) F_pull-off``,
  ``delta_c = -3 (a0 t)^2 / r = -3 * 6^(-4/3) a0^2 / r = -0.2752 a0^2 / r``.

Adhesion convention. The paper's pull-off force ``-3 pi gamma r_eff`` is
``-(3/2) pi w r_eff`` with ``w = 2 gamma`` (surface energy ``gamma`` of two like surfaces), while its
eqs. 11-13 are Johnson's with ``w`` written as ``gamma``. :data:`ADHESION_CONVENTIONS` makes the choice
explicit: ``surface-energy`` (``w = 2 gamma``, consistent with the printed pull-off force) or
``work-of-adhesion`` (``w = gamma``, eqs. 11-13 as printed).

Reduced form (used by :mod:`physics.cohesion`). In the HKK units ``L = (v^2/k)^(2/5)``, ``T = L/v`` of
:mod:`physics.reduced`, with ``x = delta/L`` and ``alpha = a / sqrt(r_eff L)`` (so Hertz is
``alpha = sqrt(x)``),

.. math:: x = \\alpha^2 - \\tfrac23\\kappa\\sqrt\\alpha, \\qquad
          f = \\alpha^3 - \\kappa\\,\\alpha^{3/2}, \\qquad
          \\kappa = \\left(\\frac{a_0}{\\sqrt{r_\\mathrm{eff}L}}\\right)^{3/2},

``f`` being the force per unit mass in units ``v^2/L``. The stored energy (elastic minus surface,
``U_el - pi w a^2``, zero out of contact) is, in units ``m_eff v^2``,

.. math:: u(\\alpha) = \\tfrac25\\alpha^5 - \\tfrac23\\kappa\\,\\alpha^{7/2} + \\tfrac16\\kappa^2\\alpha^2,

whose derivative along the branch is ``f dx/dalpha``. The inversion ``alpha(x)`` on the stable branch is
a quartic in ``s = sqrt(alpha / kappa^(2/3))``: ``s^4 - (2/3) s = Delta`` with
``Delta = x kappa^(-4/3)``, solved in closed form (Ferrari; its resolvent cubic
``m^3 + Delta m - 1/18 = 0`` by the hyperbolic form of Cardano, free of cancellation) and polished by
one Newton step; see :func:`alpha_of_x`.
"""

from __future__ import annotations

import math

import numpy as np

from . import _validate as V

__all__ = [
    "ADHESION_CONVENTIONS",
    "SNAP_IN_RATIO",
    "PULL_OFF_RATIO",
    "SEPARATION_RATIO",
    "SEPARATION_FORCE_RATIO",
    "work_of_adhesion",
    "equilibrium_radius",
    "delta_of_a",
    "force_of_a",
    "a_of_delta",
    "energy_of_a",
    "pull_off_force",
    "landmarks",
    "alpha_of_x",
    "x_of_alpha",
    "reduced_force",
    "reduced_energy",
    "reduced_landmarks",
]

#: ``surface-energy``: ``w = 2 gamma`` (like surfaces; matches the paper's ``F_pull-off = -3 pi gamma r``);
#: ``work-of-adhesion``: ``w = gamma`` (eqs. 11-13 as printed).
ADHESION_CONVENTIONS = {"surface-energy": 2.0, "work-of-adhesion": 1.0}

#: ``a/a0`` at ``delta = 0`` (snap-in at first touch): ``(4/9)^(1/3)`` from ``t^(3/2) = 2/3`` in eq. 14.
SNAP_IN_RATIO = (4.0 / 9.0) ** (1.0 / 3.0)
#: ``a/a0`` at maximum tension: ``4^(-1/3)`` from ``dF/da = 0`` in eq. 15.
PULL_OFF_RATIO = 4.0 ** (-1.0 / 3.0)
#: ``a/a0`` at the end of the stable branch: ``36^(-1/3)`` from ``d delta/da = 0`` in eq. 14.
SEPARATION_RATIO = 36.0 ** (-1.0 / 3.0)
#: ``F/F_pull-off`` at the end of the stable branch: ``(t^3 - t^(3/2)) / (-1/4)`` at ``t^(3/2) = 1/6``.
SEPARATION_FORCE_RATIO = 5.0 / 9.0

_S_C = 6.0 ** (-1.0 / 3.0)  # s at the end of the stable branch (s^3 = 1/6)
_DELTA_C = -3.0 * 6.0 ** (-4.0 / 3.0)  # Delta there: s^4 - (2/3)s = -3 s^4
_M0 = (1.0 / 18.0) ** (1.0 / 3.0)  # resolvent root at Delta = 0


def work_of_adhesion(gamma, adhesion_convention: str = "surface-energy") -> float:
    """Work of adhesion ``w`` [J/m^2] from ``gamma`` [J/m^2] under the chosen convention.

    ``surface-energy``: ``w = 2 gamma`` (two like surfaces of surface energy ``gamma``);
    ``work-of-adhesion``: ``w = gamma``.
    """
    V.choice("adhesion_convention", adhesion_convention, ADHESION_CONVENTIONS)
    g = V.nonnegative("gamma", gamma, "J/m^2")
    return ADHESION_CONVENTIONS[adhesion_convention] * g


def equilibrium_radius(w, E_eff, r_eff):
    """Zero-force contact radius ``a0 = (9 pi w r_eff^2 / (2 E_eff))^(1/3)`` [m] (eq. 13, exponent restored).

    Parameters
    ----------
    w : float or array_like
        Work of adhesion [J/m^2] (see :func:`work_of_adhesion`).
    E_eff, r_eff : float
        Effective modulus [Pa] and radius [m].
    """
    return np.cbrt(4.5 * math.pi * np.asarray(w, dtype=float) * r_eff**2 / E_eff)


def delta_of_a(a, w, E_eff, r_eff):
    """Overlap ``delta(a) = a^2/r - sqrt(2 pi w a / E)`` [m] (eq. 11, equivalently eq. 14)."""
    a = np.asarray(a, dtype=float)
    return a * a / r_eff - np.sqrt(2.0 * math.pi * w * a / E_eff)


def force_of_a(a, w, E_eff, r_eff):
    """JKR force ``4 E a^3/(3 r) - sqrt(8 pi w E a^3)`` [N], repulsive positive (eq. 12 = eq. 15)."""
    a = np.asarray(a, dtype=float)
    return 4.0 * E_eff * a**3 / (3.0 * r_eff) - np.sqrt(8.0 * math.pi * w * E_eff * a**3)


def energy_of_a(a, w, E_eff, r_eff):
    """Stored energy ``U_el - pi w a^2`` [J] of the JKR state of radius ``a``, zero out of contact.

    Independent form (Hertz state of radius ``a`` plus a flat-punch unloading of stiffness
    ``2 E a`` by ``sqrt(2 pi w a/E)``, minus the surface energy):

    .. math:: U = \\frac{8E a^5}{15 r^2} - \\frac{4}{3r}\\sqrt{2\\pi w E}\\,a^{7/2} + \\pi w a^2,

    with ``dU/d delta = F_JKR`` along the branch.
    """
    a = np.asarray(a, dtype=float)
    return (8.0 * E_eff * a**5 / (15.0 * r_eff**2)
            - 4.0 / (3.0 * r_eff) * np.sqrt(2.0 * math.pi * w * E_eff) * a**3.5
            + math.pi * w * a * a)


def pull_off_force(w, r_eff):
    """Maximum tension ``-(3/2) pi w r_eff`` [N] (``= -3 pi gamma r_eff`` for ``w = 2 gamma``)."""
    return -1.5 * math.pi * np.asarray(w, dtype=float) * r_eff


def landmarks(w, E_eff, r_eff) -> dict:
    """Contact radius [m], overlap [m] and force [N] at snap-in, maximum tension and separation."""
    a0 = float(equilibrium_radius(w, E_eff, r_eff))
    out = {"a0": a0}
    for name, t in (("snap_in", SNAP_IN_RATIO), ("pull_off", PULL_OFF_RATIO),
                    ("separation", SEPARATION_RATIO)):
        a = t * a0
        out[name] = {"a": a, "delta": float(delta_of_a(a, w, E_eff, r_eff)),
                     "force": float(force_of_a(a, w, E_eff, r_eff))}
    return out


# --- the reduced kernel -----------------------------------------------------------------------

def _s_of_Delta(D: float) -> float:
    """Largest root ``s >= 6^(-1/3)`` of ``s^4 - (2/3) s = D`` (``D >= -3 * 6^(-4/3)``); clipped below."""
    if not D > _DELTA_C:  # at or past the end of the stable branch (also NaN-safe)
        return _S_C
    # resolvent cubic m^3 + D m - 1/18 = 0, its single positive root (D > D_c)
    if abs(D) < 1e-3:
        m = _M0
        for _ in range(6):
            m -= (m * (m * m + D) - 1.0 / 18.0) / (3.0 * m * m + D)
    elif D > 0.0:
        r = math.sqrt(D / 3.0)
        m = 2.0 * r * math.sinh(math.asinh(1.0 / (36.0 * r**3)) / 3.0)
    else:
        r = math.sqrt(-D / 3.0)
        arg = 1.0 / (36.0 * r**3)
        m = 2.0 * r * math.cosh(math.acosh(max(arg, 1.0)) / 3.0)
    r2m = math.sqrt(2.0 * m)
    disc = (2.0 / 3.0) * math.sqrt(2.0 / m) - 2.0 * m
    s = 0.5 * (r2m + math.sqrt(disc if disc > 0.0 else 0.0))
    # one Newton polish on the quartic (its derivative 4 s^3 - 2/3 vanishes only at s_c)
    fp = 4.0 * s**3 - 2.0 / 3.0
    if fp > 1e-8:
        s -= (s**4 - (2.0 / 3.0) * s - D) / fp
    return s if s > _S_C else _S_C


def alpha_of_x(x: float, kappa: float) -> float:
    """Reduced contact radius on the stable JKR branch: root of ``alpha^2 - (2/3) kappa sqrt(alpha) = x``.

    ``kappa = 0`` is Hertz (``alpha = sqrt(max(x, 0))``). Below the end of the stable branch,
    ``x < x_c = -3 (kappa/6)^(4/3)``, the branch end ``alpha_c = (kappa/6)^(2/3)`` is returned.
    Scalar and fast (used in the right-hand side of the collision ODE).
    """
    if kappa <= 0.0:
        return math.sqrt(x) if x > 0.0 else 0.0
    k23 = kappa ** (2.0 / 3.0)
    k43 = k23 * k23
    if k43 == 0.0:  # the adhesive length underflows: Hertz to rounding
        return math.sqrt(x) if x > 0.0 else 0.0
    if x > 1e8 * k43:
        # far above the adhesive scale: Newton from the Hertz value (a simple, well-separated root)
        al = math.sqrt(x)
        for _ in range(3):
            sq = math.sqrt(al)
            al -= (al * al - (2.0 / 3.0) * kappa * sq - x) / (2.0 * al - kappa / (3.0 * sq))
        return al
    s = _s_of_Delta(x / k43)
    return k23 * s * s


def x_of_alpha(alpha, kappa):
    """Reduced overlap ``alpha^2 - (2/3) kappa sqrt(alpha)`` (eq. 14 in reduced units)."""
    al = np.asarray(alpha, dtype=float)
    return al * al - (2.0 / 3.0) * kappa * np.sqrt(al)


def reduced_force(alpha, kappa):
    """Reduced JKR force per unit mass ``alpha^3 - kappa alpha^(3/2)`` (eq. 15, unit ``v^2/L``)."""
    al = np.asarray(alpha, dtype=float)
    return al**3 - kappa * al**1.5


def reduced_energy(alpha, kappa):
    """Reduced stored energy ``(2/5) a^5 - (2/3) kappa a^(7/2) + kappa^2 a^2 / 6`` (unit ``m_eff v^2``)."""
    al = np.asarray(alpha, dtype=float)
    return 0.4 * al**5 - (2.0 / 3.0) * kappa * al**3.5 + kappa * kappa * al * al / 6.0


def reduced_landmarks(kappa: float) -> dict:
    """``alpha`` and ``x`` at snap-in, maximum tension (``pull_off``) and separation (``delta_c``).

    ``alpha = t kappa^(2/3)`` with ``t`` = :data:`SNAP_IN_RATIO`, :data:`PULL_OFF_RATIO`,
    :data:`SEPARATION_RATIO` (``alpha_0 = kappa^(2/3)``).
    """
    k23 = kappa ** (2.0 / 3.0)
    out = {}
    for name, t in (("snap_in", SNAP_IN_RATIO), ("pull_off", PULL_OFF_RATIO),
                    ("delta_c", SEPARATION_RATIO)):
        al = t * k23
        out[name] = (al, float(x_of_alpha(al, kappa)))
    return out


_alpha_vec = np.vectorize(alpha_of_x, otypes=[float])


def a_of_delta(delta, w, E_eff, r_eff):
    """Contact radius [m] on the stable branch of eq. 11 at overlap ``delta`` [m].

    Exact to rounding (closed-form root plus one Newton step, see :func:`alpha_of_x`); overlaps below
    the end of the stable branch, ``delta_c = -3 * 6^(-4/3) a0^2 / r_eff``, return the branch end
    ``36^(-1/3) a0``. With ``w = 0`` this is Hertz's ``sqrt(r_eff delta)`` (0 for ``delta <= 0``).
    """
    delta = np.asarray(delta, dtype=float)
    a0 = float(equilibrium_radius(w, E_eff, r_eff))
    if a0 == 0.0:
        return np.sqrt(np.maximum(delta, 0.0) * r_eff)
    # reduced with the length a0^2/r (so that kappa = 1 and alpha = a/a0)
    return a0 * _alpha_vec(delta * r_eff / a0**2, 1.0)
