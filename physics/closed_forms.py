"""Closed forms of the HKK collision (eqs. 3 and 4, and the small-damping limit).

Every constant here has a closed form and a test that recomputes it independently.
"""

from __future__ import annotations

import math

import numpy as np
from .geometry import ContactGeometry
from .reduced import length_scale, time_scale

__all__ = [
    "X_MAX_ELASTIC",
    "TAU_ELASTIC",
    "LANDAU_CONSTANT",
    "EQ4_CONSTANT",
    "C1_SMALL_DAMPING",
    "delta_max_elastic",
    "collision_time_elastic",
    "collision_time_eq4",
    "one_minus_eps_small_damping",
]

#: Reduced elastic maximum overlap ``(5/4)^(2/5)``: ``x'^2/2 + (2/5) x^(5/2) = 1/2`` at ``x' = 0``.
X_MAX_ELASTIC = 1.25**0.4

#: Reduced elastic collision time,
#: ``2 x_max int_0^1 du / sqrt(1 - u^(5/2)) = (4/5)(5/4)^(2/5) sqrt(pi) Gamma(2/5) / Gamma(9/10)``.
TAU_ELASTIC = 0.8 * X_MAX_ELASTIC * math.sqrt(math.pi) * math.gamma(0.4) / math.gamma(0.9)

#: ``tau = 2.94 delta_max / v`` (Landau & Lifshitz): ``TAU_ELASTIC / X_MAX_ELASTIC``.
LANDAU_CONSTANT = TAU_ELASTIC / X_MAX_ELASTIC

#: The printed 3.218 of eq. 4 is ``TAU_ELASTIC`` (the bracket's ``2E`` is the fixed-sphere case A).
EQ4_CONSTANT = TAU_ELASTIC

#: ``lim (1 - eps)/beta`` as ``beta -> 0``: dissipated work along the elastic path,
#: ``int sqrt(x) x'^2 dt = (4/5)(5/4)^(3/5) B(3/5, 3/2)``.
C1_SMALL_DAMPING = 0.8 * 1.25**0.6 * math.gamma(0.6) * math.gamma(1.5) / math.gamma(2.1)


def delta_max_elastic(geom: ContactGeometry, v):
    """Maximum overlap of an elastic collision (eq. 3) [m].

    .. math:: \\delta_\\mathrm{max} = \\left(\\frac{15 m_\\mathrm{eff}}{16E_\\mathrm{eff}
              \\sqrt{r_\\mathrm{eff}}}\\right)^{2/5} v^{4/5} = (5/4)^{2/5} L

    Parameters
    ----------
    geom : ContactGeometry
    v : array_like
        Impact velocity [m/s].
    """
    return X_MAX_ELASTIC * length_scale(geom, v)


def collision_time_elastic(geom: ContactGeometry, v):
    """Elastic (Hertz) collision time [s]: ``TAU_ELASTIC * T`` with ``T = k^(-2/5) v^(-1/5)``.

    For a sphere of diameter ``d`` hitting a fixed sphere of the same material (Table I, type A)
    this is exactly eq. 4, ``3.218 [pi rho (1 - nu^2) / (2E)]^(2/5) d v^(-1/5)``; for two free
    spheres (type C) the bracket holds ``4E`` instead (the time is ``2^(-2/5)`` shorter).
    """
    return TAU_ELASTIC * time_scale(geom, v)


def collision_time_eq4(v, *, E: float, nu: float, rho: float, d: float):
    """Eq. 4 exactly as printed: ``3.218 [pi rho (1-nu^2)/(2E)]^(2/5) d / v^(1/5)`` [s]."""
    v = np.asarray(v, dtype=float)
    return EQ4_CONSTANT * (math.pi * rho * (1.0 - nu**2) / (2.0 * E)) ** 0.4 * d * v**-0.2


def one_minus_eps_small_damping(beta):
    """Leading term of ``1 - eps`` for ``beta -> 0``: ``C1_SMALL_DAMPING * beta`` (both criteria)."""
    return C1_SMALL_DAMPING * np.asarray(beta, dtype=float)
