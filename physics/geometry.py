"""Geometry of a head-on collision: effective modulus, radius and mass (Sec. III A, Table I).

Every collision reduces to one body of effective mass ``m_eff`` pressed by a Hertzian contact of
effective modulus ``E_eff`` and effective radius ``r_eff``:

.. math::

    \\frac{1}{E_\\mathrm{eff}} = \\frac{1-\\nu_1^2}{E_1} + \\frac{1-\\nu_2^2}{E_2},\\qquad
    \\frac{1}{r_\\mathrm{eff}} = \\frac{1}{r_1} + \\frac{1}{r_2},\\qquad
    \\frac{1}{m_\\mathrm{eff}} = \\frac{1}{m_1} + \\frac{1}{m_2}

(text after eq. 2 of Antypov, Elliott & Hancock, PRE 84, 021303 (2011)). A plane has infinite radius
and mass, a fixed body infinite mass. This module is the only place these conventions are defined.

The four target types of Table I (a sphere of diameter ``d`` and density ``rho`` hitting a target of
the same material) are a registry, :data:`TARGETS`; their reduced coefficients ``E*`` and ``D*``
(eq. 9) follow from :func:`reduced_coefficients`, they are never typed in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from . import _validate as V

__all__ = [
    "Body",
    "ContactGeometry",
    "Target",
    "TARGETS",
    "pair",
    "sphere",
    "target_geometry",
    "reduced_coefficients",
    "sphere_mass",
]

INF = math.inf


def sphere_mass(d: float, rho: float) -> float:
    """Mass of a sphere, ``pi d^3 rho / 6`` [kg], from diameter ``d`` [m] and density ``rho`` [kg/m^3]."""
    return math.pi * d**3 * rho / 6.0


@dataclass(frozen=True)
class Body:
    """One colliding body, as the contact sees it.

    Parameters
    ----------
    radius : float
        Curvature radius at the contact [m]; ``inf`` for a plane or a flat face.
    mass : float
        Mass [kg]; ``inf`` for a fixed body or a plane.
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio [-], ``0 <= nu < 0.5``.
    """

    radius: float
    mass: float
    E: float
    nu: float

    def __post_init__(self):
        for name in ("radius", "mass"):
            val = getattr(self, name)
            if not (isinstance(val, (int, float)) and (val == INF or (math.isfinite(val) and val > 0))):
                raise ValueError(f"{name} = {val!r} is out of range; valid range: 0 < {name} <= inf")
        V.positive("E", self.E, "Pa")
        V.poisson("nu", self.nu)

    @property
    def compliance(self) -> float:
        """``(1 - nu^2) / E`` [1/Pa], this body's share of ``1/E_eff``."""
        return (1.0 - self.nu**2) / self.E


def sphere(d: float, rho: float, E: float, nu: float) -> Body:
    """A free sphere of diameter ``d`` [m] and density ``rho`` [kg/m^3]."""
    d = V.material("d", d)
    rho = V.material("rho", rho)
    V.material("E", E)
    return Body(radius=d / 2.0, mass=sphere_mass(d, rho), E=E, nu=nu)


@dataclass(frozen=True)
class ContactGeometry:
    """Effective parameters of a two-body contact (Sec. III A).

    Attributes
    ----------
    E_eff : float
        Effective modulus [Pa].
    r_eff : float
        Effective radius [m].
    m_eff : float
        Effective mass [kg].
    """

    E_eff: float
    r_eff: float
    m_eff: float

    @property
    def k(self) -> float:
        """Hertz stiffness per unit mass, ``4 E_eff sqrt(r_eff) / (3 m_eff)`` [m^-1/2 s^-2] (eq. 2)."""
        return 4.0 * self.E_eff * math.sqrt(self.r_eff) / (3.0 * self.m_eff)

    def c(self, D: float) -> float:
        """Kuwabara-Kono damping per unit mass, ``D sqrt(r_eff) / m_eff`` [m^-1/2 s^-1] (eq. 5)."""
        return D * math.sqrt(self.r_eff) / self.m_eff


def pair(body1: Body, body2: Body) -> ContactGeometry:
    """Effective modulus, radius and mass of two bodies in contact (Sec. III A).

    At least one body must have a finite radius and one a finite mass (two planes never touch at a
    point; two fixed bodies never move).
    """
    inv_r = (0.0 if body1.radius == INF else 1.0 / body1.radius) + (
        0.0 if body2.radius == INF else 1.0 / body2.radius
    )
    inv_m = (0.0 if body1.mass == INF else 1.0 / body1.mass) + (
        0.0 if body2.mass == INF else 1.0 / body2.mass
    )
    if inv_r == 0.0:
        raise ValueError("radius = inf for both bodies; at least one body must be curved (0 < radius < inf)")
    if inv_m == 0.0:
        raise ValueError("mass = inf for both bodies; at least one body must be free (0 < mass < inf)")
    E_eff = 1.0 / (body1.compliance + body2.compliance)
    return ContactGeometry(E_eff=E_eff, r_eff=1.0 / inv_r, m_eff=1.0 / inv_m)


@dataclass(frozen=True)
class Target:
    """One collision type of Table I: a sphere against a target of the same material.

    Attributes
    ----------
    name : str
        Registry key, as used by the API, the CLI and the dashboard.
    letter : str
        The paper's label (A-D).
    label : str
        Human-readable name.
    make : callable
        ``make(projectile: Body) -> Body``, the target body.
    """

    name: str
    letter: str
    label: str
    make: Callable[[Body], Body]


def _fixed_sphere(p: Body) -> Body:
    return Body(radius=p.radius, mass=INF, E=p.E, nu=p.nu)


def _plane(p: Body) -> Body:
    return Body(radius=INF, mass=INF, E=p.E, nu=p.nu)


def _free_sphere(p: Body) -> Body:
    return p


def _free_cylinder(p: Body) -> Body:
    # The sphere meets the flat face of a cylinder of equal mass (Sec. III B, after Weir & Tallon).
    return Body(radius=INF, mass=p.mass, E=p.E, nu=p.nu)


#: The single registry of target types (Table I). Order: least to most dissipative (Sec. III D).
TARGETS: dict[str, Target] = {
    t.name: t
    for t in (
        Target("fixed-sphere", "A", "Fixed sphere", _fixed_sphere),
        Target("plane", "B", "Plane", _plane),
        Target("free-sphere", "C", "Free sphere", _free_sphere),
        Target("free-cylinder", "D", "Free cylinder (flat face)", _free_cylinder),
    )
}


def target_geometry(target: str, *, E: float, nu: float, rho: float, d: float) -> ContactGeometry:
    """Contact geometry of a sphere (``d`` [m], ``rho`` [kg/m^3], ``E`` [Pa], ``nu``) hitting ``target``.

    Parameters
    ----------
    target : str
        One of :data:`TARGETS` (``fixed-sphere``, ``plane``, ``free-sphere``, ``free-cylinder``).
    """
    V.choice("target", target, TARGETS)
    proj = sphere(d, rho, E, nu)
    return pair(proj, TARGETS[target].make(proj))


def reduced_coefficients(target: str, *, E: float, nu: float, rho: float, d: float, D: float):
    """The paper's ``E*`` [Pa] and ``D*`` [Pa s] of eq. 9 for a Table I collision type.

    Eq. 9 writes the reduced equation of motion (length unit ``d``, time unit ``sqrt(d/g)``) as

    .. math::

        \\ddot\\delta^* = \\frac{E^*\\,\\delta^{*3/2}}{g\\rho\\pi d(1-\\nu^2)}
                       + \\frac{D^*\\sqrt{\\delta^*}\\,\\dot\\delta^*}{\\pi\\rho\\sqrt{g}\\,d^{3/2}}.

    (The transcription's ``sqrt(g rho)`` in the damping term is dimensionally wrong; ``pi rho sqrt(g)``
    is what eq. 7 gives.) Matching eq. 7 term by term with ``m = pi d^3 rho / 6``:

    .. math::

        E^* = 8E_\\mathrm{eff}(1-\\nu^2)\\sqrt{r_\\mathrm{eff}/d}\\;m/m_\\mathrm{eff},\\qquad
        D^* = 6D\\sqrt{r_\\mathrm{eff}/d}\\;m/m_\\mathrm{eff}.

    Returns
    -------
    (E_star, D_star) : tuple of float
    """
    g = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    D = V.material("D", D)
    m = sphere_mass(d, rho)
    root = math.sqrt(g.r_eff / d) * (m / g.m_eff)
    return 8.0 * g.E_eff * (1.0 - nu**2) * root, 6.0 * D * root
