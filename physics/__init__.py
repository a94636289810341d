"""hkk-explorer's physics engine: viscoelastic (and cohesive) sphere collisions.

Antypov, Elliott & Hancock, "Effect of particle size on energy dissipation in viscoelastic granular
collisions", Phys. Rev. E 84, 021303 (2011). SI units at every public boundary.
"""

from .api import (
    DAMPINGS,
    METHODS,
    Collision,
    CollisionResult,
    Material,
    Trace,
    collide,
    collision_time,
    max_deformation,
    restitution,
    trace,
)
from .geometry import TARGETS, Body, ContactGeometry, pair, reduced_coefficients, target_geometry
from .reduced import CRITERIA

__version__ = "0.1.0"

#: The paper's MCC material (Sec. II, IV A): E = 6 GPa, nu = 0.3, rho = 1560 kg/m^3, D = 12000 Pa s.
MCC = Material(E=6e9, nu=0.3, rho=1560.0, D=12000.0)

__all__ = [
    "DAMPINGS", "METHODS", "CRITERIA", "TARGETS", "MCC", "Body", "Collision", "CollisionResult",
    "ContactGeometry", "Material", "Trace", "collide", "collision_time", "max_deformation", "pair",
    "reduced_coefficients", "restitution", "target_geometry", "trace",
]
