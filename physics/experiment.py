"""From a ball-drop experiment to other shapes, targets and sizes (Sec. IV, Tables I-III, Figs. 4-5).

Everything here rests on the one fact of :mod:`physics.reduced`: without gravity ``eps`` depends on
the group ``beta = c k^(-3/5) v^(1/5)`` alone, so a measured ``eps`` fixes ``beta`` (the master curve
is monotonic) and any change of shape, target or size is a change of ``beta`` by a factor computed
from the geometry:

* **Tablet as a lighter sphere** (Sec. IV A). A tablet of mass ``m_t`` with convex faces of curvature
  radius ``R`` presents the contact of a sphere of diameter ``2R`` but is lighter. The mass enters
  eq. 7 only through ``m_eff`` (here ``m``), i.e. through ``rho``: the tablet is a sphere of density
  ``rho_eff = rho m_t / m_s = m_t / ((4/3) pi R^3)``, with ``m_s = (4/3) pi R^3 rho``. Since
  ``beta ~ rho^(-2/5)`` the true sphere's curve lies right of the tablet's by ``(m_s/m_t)^2``
  (Table II, density row: right by ``alpha^2``): ``(951/500)^2 = 3.62`` for the paper's tablet.
* **Target types** (Sec. III D). For the same material and sphere, ``beta_B / beta_A =
  (c_B/c_A) (k_B/k_A)^(-3/5)`` from Table I: plane to free sphere ``2^(1/5)`` (the "left shift by 2"),
  free sphere to free cylinder another ``2^(1/5)``.
* **Size** (Sec. IV B, Table III). A drop from ``H = h d`` hits at ``v = sqrt(2 g h d)``; with
  ``beta ~ d^-1 v^(1/5)`` a diameter ``d' = r d`` has ``beta' = r^(-9/10) beta``: the map from
  ``eps(d)`` to ``eps(r d)`` is the same for every material (what Table III tabulates). Gravity adds
  the second group ``G`` of :mod:`physics.gravity`, which depends on the material; it is ~1e-5 for
  these drops, so :func:`size_prediction` can include it (``gravity=True``) to show it does not
  matter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from . import _validate as V
from . import laws as _laws
from .api import restitution
from .geometry import TARGETS, sphere_mass, target_geometry
from .gravity import STANDARD_GRAVITY, drop, gravity_group, restitution_with_gravity, solve_contact_gravity
from .integrate import CRITERIA, solve_reduced
from .reduced import beta as _beta

__all__ = [
    "TabletCorrection",
    "tablet_correction",
    "eps_of_beta",
    "beta_of_eps",
    "target_beta_factor",
    "convert_target",
    "SizePrediction",
    "size_prediction",
    "TABLE_III_INPUT",
    "TABLE_III_PAPER",
    "table_iii",
    "SizeCurves",
    "size_curves",
]


@dataclass(frozen=True)
class TabletCorrection:
    """A tablet treated as a lighter sphere of the same curvature (Sec. IV A).

    Attributes
    ----------
    rho_eff : float
        Density [kg/m^3] of the sphere of diameter ``2R`` with the tablet's mass.
    d : float
        Diameter of that sphere, ``2R`` [m].
    m_sphere : float
        Mass of a full sphere of radius ``R`` and the tablet's density, ``(4/3) pi R^3 rho`` [kg].
    mass_ratio : float
        ``m_sphere / m_tablet`` [-].
    v_shift : float
        ``mass_ratio^2``: the full sphere's ``eps(v)`` curve lies right of the tablet's by this factor.
    """

    rho_eff: float
    d: float
    m_sphere: float
    mass_ratio: float
    v_shift: float


def tablet_correction(*, R: float, m_tablet: float, rho: float) -> TabletCorrection:
    """Density correction of Sec. IV A: ``rho_eff = rho m_tablet / ((4/3) pi R^3 rho)``.

    Parameters
    ----------
    R : float
        Curvature radius of the tablet face [m].
    m_tablet : float
        Tablet mass [kg].
    rho : float
        Tablet material density [kg/m^3].
    """
    R = V.positive("R", R, "m")
    m_t = V.positive("m_tablet", m_tablet, "kg")
    rho = V.positive("rho", rho, "kg/m^3")
    m_s = sphere_mass(2.0 * R, rho)
    if m_t > m_s:
        raise ValueError(f"m_tablet = {m_tablet!r} kg is out of range; valid range: 0 < m_tablet <= "
                         f"{m_s!r} kg (the sphere of radius R)")
    ratio = m_s / m_t
    return TabletCorrection(rho_eff=rho / ratio, d=2.0 * R, m_sphere=m_s, mass_ratio=ratio, v_shift=ratio**2)


def eps_of_beta(beta, *, criterion: str = "force", method: str = "table") -> np.ndarray:
    """The universal master curve ``eps(beta)`` [-] (no gravity): table lookup or direct solve."""
    V.choice("criterion", criterion, CRITERIA)
    V.choice("method", method, ("table", "direct"))
    b = np.asarray(beta, dtype=float)
    if method == "table":
        from . import master

        return master.lookup(b, criterion)[0]
    return np.vectorize(lambda x: solve_reduced(float(x), criterion=criterion).eps, otypes=[float])(b)


def beta_of_eps(eps: float, *, criterion: str = "force", method: str = "table") -> float:
    """Invert the master curve: the ``beta`` at which ``eps(beta) = eps``, for ``0 < eps < 1``."""
    e = V.in_range("eps", eps, 0.0, 1.0, lo_open=True, hi_open=True)

    def f(u):
        r = float(eps_of_beta(math.exp(u), criterion=criterion, method=method))
        return math.log(r) - math.log(e)

    lo, hi = math.log(1e-7), math.log(1e6 if criterion == "force" else 1e3)
    if f(lo) < 0.0 or f(hi) > 0.0:
        raise ValueError(f"eps = {eps!r} is out of range of the master curve for beta in [1e-7, "
                         f"{math.exp(hi):.0e}]")
    return math.exp(brentq(f, lo, hi, xtol=1e-13, rtol=1e-14))


def target_beta_factor(from_target: str, to_target: str) -> float:
    """``beta_to / beta_from`` for the same sphere, material and velocity (Table I).

    ``(c_to / c_from) (k_to / k_from)^(-3/5)``; independent of ``E, nu, rho, d, D`` because every
    Table I entry scales the same way with them (checked in ``tests/physics/test_experiment.py``).
    """
    V.choice("from_target", from_target, TARGETS)
    V.choice("to_target", to_target, TARGETS)
    kw = dict(E=1.0, nu=0.0, rho=1.0, d=1.0)
    ga, gb = target_geometry(from_target, **kw), target_geometry(to_target, **kw)
    return (gb.c(1.0) / ga.c(1.0)) * (gb.k / ga.k) ** -0.6


def convert_target(eps: float, *, from_target: str = "plane", to_target: str = "free-sphere",
                   criterion: str = "force", method: str = "table") -> float:
    """``eps`` at the same impact velocity for another target type (Sec. III D, no gravity).

    Example: a ball drop (``plane``) giving 0.612 predicts 0.574 for two free spheres.
    """
    b = beta_of_eps(eps, criterion=criterion, method=method)
    return float(eps_of_beta(b * target_beta_factor(from_target, to_target), criterion=criterion,
                             method=method))


@dataclass(frozen=True)
class SizePrediction:
    """``eps`` measured at one diameter predicted at another (Sec. IV B, Table III), SI units.

    Attributes
    ----------
    eps_in, eps_out : float
        ``eps`` at diameter ``d`` (input) and at ``d_new`` (prediction) [-].
    d, d_new : float
        Diameters [m].
    v, v_new : float
        Impact velocities of the two collisions [m/s]: equal for a given ``v``, ``sqrt(2 g H)`` with
        ``H = h_over_d * d`` each under the height rule.
    D : float or None
        The damping constant [Pa s] that gives ``eps_in`` at ``(d, v)`` (``None`` for eq. 6, which has
        no ``D``).
    beta_in, beta_out : float or None
        The HKK groups of the two collisions (``None`` for eq. 6, whose group is the same at every
        size: the prediction is ``eps_in``).
    target, damping, criterion : str
        Table I target, dissipative law (``hkk`` or ``prescribed``) and end of contact.
    height_rule : bool
        True if each size is dropped from ``h_over_d`` diameters (the paper's ``H = 100 d``).
    gravity : bool
        Whether gravity was included (first impact of :func:`physics.gravity.drop`).
    """

    eps_in: float
    eps_out: float
    d: float
    d_new: float
    v: float
    v_new: float
    D: float | None
    beta_in: float | None
    beta_out: float | None
    target: str
    damping: str
    criterion: str
    height_rule: bool
    gravity: bool

    def to_dict(self) -> dict:
        """The CLI's JSON object (every attribute, SI)."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def size_prediction(eps: float, *, d: float, d_new: float, E: float, nu: float, rho: float,
                    target: str = "plane", damping: str = "hkk", v: float | None = None,
                    h_over_d: float = 100.0, g: float = STANDARD_GRAVITY, gravity: bool = False,
                    criterion: str = "force", method: str = "table") -> SizePrediction:
    """Predict ``eps`` at diameter ``d_new`` from ``eps`` measured at ``d`` (Sec. IV B, Table III).

    With ``v`` both collisions are at that impact velocity; without it (the height rule of Sec. IV B)
    each sphere is dropped from ``H = h_over_d * d``, so ``v = sqrt(2 g H)`` differs with size. For
    ``damping="hkk"`` the ``D`` that gives ``eps`` at ``(d, v)`` is found on the master curve and used
    at ``(d_new, v_new)``: since ``beta ~ d^-1 v^(1/5)`` (Table II), ``beta_out = (d/d_new)
    (v_new/v)^(1/5) beta_in``, i.e. ``(d_new/d)^(-9/10) beta_in`` under the height rule, the same for
    every material (what Table III tabulates). For eq. 6 (``damping="prescribed"``) ``eps`` depends on
    neither size nor velocity: the prediction is the input. With ``gravity`` (a drop on a plane, HKK)
    the first contact of each drop is integrated with :mod:`physics.gravity` and ``D`` re-solved for it.

    Parameters
    ----------
    eps : float
        Measured restitution coefficient at ``d``, ``0 < eps < 1``.
    d, d_new : float
        Diameters [m].
    E, nu, rho : float
        Material [Pa, -, kg/m^3]: they fix ``D`` (the prediction itself does not depend on them
        without gravity).
    target : str
        Table I collision type of both collisions (:data:`physics.geometry.TARGETS`).
    damping : {"hkk", "prescribed"}
        Dissipative law: eq. 5 or eq. 6.
    v : float, optional
        Impact velocity [m/s] of both collisions; ``None``: the height rule.
    h_over_d : float
        Drop height in diameters under the height rule.
    g : float
        Gravitational acceleration [m/s^2] (height rule and ``gravity``).
    gravity : bool
        Include gravity in the contact (``target="plane"``, ``damping="hkk"`` only).
    criterion : {"force", "overlap"}
        End of contact (Sec. III C).
    """
    d = V.positive("d", d, "m")
    d_new = V.positive("d_new", d_new, "m")
    E = V.positive("E", E, "Pa")
    nu = V.poisson("nu", nu)
    rho = V.positive("rho", rho, "kg/m^3")
    V.choice("target", target, TARGETS)
    law = _laws.get(damping)
    V.choice("criterion", criterion, CRITERIA)
    e = V.in_range("eps", eps, 0.0, 1.0, lo_open=True, hi_open=True)
    h = V.positive("h_over_d", h_over_d)
    g = V.positive("g", g, "m/s^2")
    rule = v is None
    if rule:
        v, v_new = math.sqrt(2.0 * g * h * d), math.sqrt(2.0 * g * h * d_new)
    else:
        v = v_new = V.velocity("v", v)
    common = dict(eps_in=e, d=d, d_new=d_new, v=v, v_new=v_new, target=target, damping=damping,
                  criterion=criterion, height_rule=rule, gravity=bool(gravity))
    if gravity and (target != "plane" or damping != _laws.DEFAULT or criterion != "force"):
        raise ValueError(f"gravity = True is valid only with target = 'plane', damping = {_laws.DEFAULT!r} and "
                         f"criterion = 'force' (a ball drop, physics.gravity); got target = {target!r}, damping = "
                         f"{damping!r}, criterion = {criterion!r}")
    if not law.pure_shift:  # a group free of v and size: eps is the same at every size
        return SizePrediction(eps_out=e, D=None, beta_in=None, beta_out=None, **common)
    if law.form.name != "sqrt" or law.param_names != ("D",):
        valid = ", ".join(n for n, lw in _laws.LAWS.items() if not lw.pure_shift or lw.param_names == ("D",))
        raise ValueError(f"damping = {damping!r}: a size prediction is implemented for {valid}")
    b_in = beta_of_eps(e, criterion=criterion, method=method)
    geo = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    geo_new = target_geometry(target, E=E, nu=nu, rho=rho, d=d_new)
    D = b_in / float(_beta(geo, 1.0, v))
    if gravity:
        def first(geom, vv, DD):  # only the first impact matters: one contact
            rc = solve_contact_gravity(float(_beta(geom, DD, vv)), float(gravity_group(geom, vv, g)))
            return rc.eps if rc.clears else 0.0

        D = math.exp(brentq(lambda u: math.log(first(geo, v, math.exp(u))) - math.log(e),
                            math.log(D) - 0.5, math.log(D) + 0.5, xtol=1e-12))
        eps_out = first(geo_new, v_new, D)
    else:
        eps_out = float(eps_of_beta(float(_beta(geo_new, D, v_new)), criterion=criterion, method=method))
    return SizePrediction(eps_out=float(eps_out), D=D, beta_in=b_in, beta_out=float(_beta(geo_new, D, v_new)),
                          **common)


#: Table III's input row (eps at diameter d, ball drop from H = 100 d).
TABLE_III_INPUT = (0.5, 0.6, 0.7, 0.8, 0.9)
#: Table III's printed output row (eps at diameter 0.01 d), kept only to compare against.
TABLE_III_PAPER = (0.0002, 0.0041, 0.0079, 0.0174, 0.0552)


def table_iii(eps_values=TABLE_III_INPUT, *, E: float, nu: float, rho: float, ratio: float = 0.01,
              d: float = 0.01, gravity: bool = False, method: str = "table") -> tuple[SizePrediction, ...]:
    """Table III: :func:`size_prediction` (height rule, plane) for each input ``eps``, ``d_new = ratio * d``.

    Without gravity the result does not depend on ``E, nu, rho`` or ``d`` (only on ``ratio``); they
    are asked for because ``D`` does.
    """
    ratio = V.positive("ratio", ratio)
    return tuple(size_prediction(e, d=d, d_new=ratio * d, E=E, nu=nu, rho=rho, gravity=gravity, method=method)
                 for e in eps_values)


@dataclass(frozen=True)
class SizeCurves:
    """``eps(v)`` for several diameters (Fig. 5), SI units.

    Attributes
    ----------
    v : ndarray
        Impact velocities [m/s], shared by all curves.
    diameters : tuple of float
        [m].
    eps_no_gravity : ndarray
        Shape ``(len(diameters), len(v))``: Fig. 5b.
    eps_gravity : ndarray or None
        Same shape, ``nan`` where the sphere does not rebound: Fig. 5a (if requested).
    drops : tuple or None
        One :class:`physics.gravity.DropResult` per diameter (Fig. 5a circles), ``H = 100 d``.
    """

    v: np.ndarray
    diameters: tuple
    eps_no_gravity: np.ndarray
    eps_gravity: np.ndarray | None
    drops: tuple | None


def size_curves(v, *, diameters=(1e-2, 1e-3, 1e-4), E: float = 6e9, nu: float = 0.3, rho: float = 1560.0,
                D: float = 12000.0, gravity: bool = True, g: float = STANDARD_GRAVITY,
                method: str = "table") -> SizeCurves:
    """The Fig. 5 curves: a sphere of each diameter on a plane, with and without gravity.

    Without gravity the curves are shifts of one another by ``10^5`` in ``v`` per decade of ``d``
    (Table II); with gravity they change shape (two groups, :mod:`physics.gravity`).
    """
    v = V.velocities("v", v)
    ds = tuple(V.positive("d", x, "m") for x in diameters)
    kw = dict(E=E, nu=nu, rho=rho, D=D)
    ng = np.array([restitution(v, target="plane", d=x, method=method, **kw) for x in ds])
    if not gravity:
        return SizeCurves(v=v, diameters=ds, eps_no_gravity=ng, eps_gravity=None, drops=None)
    wg = np.array([restitution_with_gravity(v, d=x, g=g, **kw).eps for x in ds])
    drops = tuple(drop(d=x, g=g, **kw) for x in ds)
    return SizeCurves(v=v, diameters=ds, eps_no_gravity=ng, eps_gravity=wg, drops=drops)
