"""Reduced units: the one universal ODE of a collision without gravity or cohesion (Sec. III B, D).

With ``k = 4 E_eff sqrt(r_eff) / (3 m_eff)`` and ``c = D sqrt(r_eff) / m_eff`` (see
:class:`physics.geometry.ContactGeometry`), the HKK equation of motion (eq. 7, signs written so that
a positive force repels)

.. math:: \\ddot\\delta = -k\\,\\delta^{3/2} - c\\,\\sqrt{\\delta}\\,\\dot\\delta,
          \\qquad \\delta(0)=0,\\ \\dot\\delta(0)=v

becomes, with the velocity-dependent length and time units

.. math:: L = (v^2/k)^{2/5}, \\qquad T = L/v = k^{-2/5} v^{-1/5},

the parameter-free-but-one problem

.. math:: x'' = -x^{3/2} - \\beta\\sqrt{x}\\,x', \\qquad x(0)=0,\\ x'(0)=1,
          \\qquad \\beta = c\\,k^{-3/5}\\,v^{1/5}.

So ``eps`` depends on ``beta`` alone and ``tau = T tau*(beta)``, ``delta_max = L x_max(beta)``. In the
paper's notation ``beta`` is proportional to ``D* E*^(-3/5) v^(1/5) d^(-1) rho^(-2/5)`` (Secs. III D
and VI); :func:`beta` carries the exact prefactor. Dimensions: ``[c] = m^-1/2 s^-1``,
``[k^-3/5] = m^3/10 s^6/5``, ``[v^1/5] = m^1/5 s^-1/5``: the product is a pure number.

The prescribed-restitution law of eq. 6 reduces the same way to
``x'' = -x^{3/2} - b x^{1/4} x'`` with ``b = (sqrt(5)/2) C(eps0)``, independent of ``v``, size and
material. Every damping law, with its reduced form and group, is a unit of :mod:`physics.laws`.

This module owns the scales; nothing else converts between reduced and SI units.
"""

from __future__ import annotations

import math
import numpy as np

from .forces import prescribed_damping_coefficient
from .geometry import ContactGeometry

__all__ = ["CRITERIA", "ADAPTIVE_METHODS", "beta", "length_scale", "time_scale", "prescribed_group"]


#: End-of-contact criteria (Sec. III C): total force zero (correct) or overlap zero (Figs. 2, 3).
CRITERIA = ("force", "overlap")
#: SciPy adaptive solvers usable for one collision (see :mod:`physics.integrate`).
ADAPTIVE_METHODS = ("DOP853", "RK45", "LSODA", "Radau")


def length_scale(geom: ContactGeometry, v):
    """Reduced length unit ``L = (v^2/k)^(2/5)`` [m]; eq. 3 is ``delta_max = (5/4)^(2/5) L``."""
    v = np.asarray(v, dtype=float)
    return v**0.8 * geom.k**-0.4  # not (v^2/k)^(2/5): v^2 would overflow above 1e154 m/s


def time_scale(geom: ContactGeometry, v):
    """Reduced time unit ``T = L / v = k^(-2/5) v^(-1/5)`` [s]."""
    v = np.asarray(v, dtype=float)
    return geom.k**-0.4 * v**-0.2


def beta(geom: ContactGeometry, D: float, v):
    """The HKK group ``beta = c k^(-3/5) v^(1/5)`` [-] (Secs. III B, III D).

    Parameters
    ----------
    geom : ContactGeometry
    D : float
        Damping constant [Pa s].
    v : array_like
        Impact velocity [m/s].
    """
    v = np.asarray(v, dtype=float)
    return geom.c(D) * geom.k**-0.6 * v**0.2


def prescribed_group(eps0) -> float:
    """The eq. 6 group ``b = (sqrt(5)/2) (-2 ln eps0) / sqrt(ln^2 eps0 + pi^2)`` [-].

    Derivation: ``sqrt(E_eff m_eff sqrt(r_eff delta)) / m_eff = sqrt(3 k / 4) delta^(1/4)``; with the
    units ``L, T`` of :func:`length_scale` the factors of ``k`` and ``v`` cancel, leaving
    ``sqrt(5/3) sqrt(3/4) = sqrt(5)/2``.
    """
    return float(math.sqrt(5.0) / 2.0 * prescribed_damping_coefficient(eps0))
