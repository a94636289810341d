"""The public SI API: restitution coefficient, collision time, maximum overlap and traces.

All functions take impact velocities as NumPy arrays (any shape) and keyword parameters in SI units;
they validate once here and hand the unit-free problem to the reduced core.

Example
-------
>>> import physics
>>> physics.restitution([1.0, 4.43], target="plane", E=6e9, nu=0.3, rho=1560, d=0.01052, D=12000)
... # doctest: +SKIP
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from . import _validate as V
from . import laws as _laws
from .geometry import TARGETS, ContactGeometry, target_geometry
from .reduced import ADAPTIVE_METHODS, CRITERIA, length_scale, time_scale

__all__ = [
    "Material",
    "Collision",
    "CollisionResult",
    "Trace",
    "METHODS",
    "DAMPINGS",
    "collide",
    "restitution",
    "collision_time",
    "max_deformation",
    "trace",
]

#: ``table``: cached master curves (default); ``direct``: adaptive DOP853 integration; the SciPy
#: names select that adaptive solver; ``verlet`` is the paper's fixed-step scheme (needs ``dt``).
METHODS = ("table", "direct") + ADAPTIVE_METHODS + ("verlet",)


def __getattr__(name):
    # The registered damping laws, read when asked (a law registered later is included).
    if name == "DAMPINGS":
        return _laws.names()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@dataclass(frozen=True)
class Material:
    """An isotropic viscoelastic material.

    Attributes
    ----------
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio [-], ``0 <= nu < 0.5``.
    rho : float
        Density [kg/m^3].
    D : float
        Kuwabara-Kono damping constant [Pa s] (eq. 5), ``D >= 0``.
    """

    E: float
    nu: float
    rho: float
    D: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "E", V.material("E", self.E))
        object.__setattr__(self, "nu", V.poisson("nu", self.nu))
        object.__setattr__(self, "rho", V.material("rho", self.rho))
        object.__setattr__(self, "D", V.material("D", self.D))


@dataclass(frozen=True)
class Collision:
    """A sphere of diameter ``d`` [m] of ``material`` hitting a Table I ``target``.

    ``damping`` names the dissipative law of :data:`physics.laws.LAWS`; the law reads its own
    parameters: ``material.D`` (``hkk``), ``eta0`` (``velocity`` [kg/s], ``mass_velocity`` [1/s],
    ``viscoelastic`` [1/(m s)], LAMMPS's coefficients) or ``eps0`` (``prescribed``, ``tsuji``,
    ``coeff_restitution``).
    """

    material: Material
    d: float
    target: str = "plane"
    damping: str = "hkk"
    eps0: float | None = None
    eta0: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "d", V.material("d", self.d))
        V.choice("target", self.target, TARGETS)
        law = _laws.get(self.damping)
        vals = law.check(self.values_given)
        for name in ("eps0", "eta0"):
            if name in vals:
                object.__setattr__(self, name, vals[name])

    @property
    def values_given(self) -> dict:
        """Every damping parameter by its API name (``None`` where not given)."""
        return {"D": self.material.D, "eps0": self.eps0, "eta0": self.eta0}

    @property
    def law(self) -> "_laws.DampingLaw":
        """The damping law (:class:`physics.laws.DampingLaw`)."""
        return _laws.get(self.damping)

    @property
    def values(self) -> dict:
        """The law's own parameters by name, validated."""
        return self.law.check(self.values_given)

    @functools.cached_property
    def geometry(self) -> ContactGeometry:
        m = self.material
        return target_geometry(self.target, E=m.E, nu=m.nu, rho=m.rho, d=self.d)

    def group(self, v):
        """The law's dimensionless group at impact velocity ``v`` [m/s] (``beta`` for HKK)."""
        return np.broadcast_to(self.law.group(self.geometry, self.values, v), np.shape(v)).astype(float)


@dataclass(frozen=True)
class CollisionResult:
    """Collision properties at each impact velocity (arrays shaped like ``v``), SI units.

    Attributes
    ----------
    v : ndarray
        Impact velocity [m/s].
    eps : ndarray
        Restitution coefficient [-] (eq. 1).
    one_minus_eps : ndarray
        ``1 - eps`` to full relative precision [-].
    tau : ndarray
        Collision time [s], ending at the chosen criterion.
    delta_max : ndarray
        Maximum overlap [m].
    group : ndarray
        The dimensionless group (``beta`` for HKK) [-].
    criterion, method, damping : str
    """

    v: np.ndarray
    eps: np.ndarray
    one_minus_eps: np.ndarray
    tau: np.ndarray
    delta_max: np.ndarray
    group: np.ndarray
    criterion: str
    method: str
    damping: str


def _collision(target, E, nu, rho, d, D, damping, eps0, eta0=None) -> Collision:
    return Collision(Material(E=E, nu=nu, rho=rho, D=D), d=d, target=target, damping=damping, eps0=eps0,
                     eta0=eta0)


@functools.lru_cache(maxsize=4096)
def _solve_cached(group: float, law: str, criterion: str, method: str, dt: float | None):
    from .integrate import solve_fixed_step, solve_reduced  # SciPy's integrators load on first use

    if method == "verlet":
        return solve_fixed_step(group, dt=dt, law=law, criterion=criterion)
    return solve_reduced(group, law=law, criterion=criterion, method="DOP853" if method == "direct" else method)


def _reduced_arrays(group: np.ndarray, law: str, criterion: str, method: str, dt):
    """(eps, 1-eps, tau*, x_max*) arrays for the groups."""
    from .integrate import NeverSeparates

    try:
        return _reduced_arrays_unchecked(group, law, criterion, method, dt)
    except NeverSeparates as err:
        raise ValueError(f"damping = {law!r} with criterion = 'overlap': the overlap does not return to zero at "
                         f"the largest group here ({float(np.max(group)):.6g}; the damping holds the bodies); "
                         "valid: criterion = 'force', or velocities with a smaller group") from err


def _reduced_arrays_unchecked(group: np.ndarray, law: str, criterion: str, method: str, dt):
    if method == "table":
        from . import master  # loaded lazily: the first call reads the asset once per process

        form = _laws.get(law).form
        if form.table is not None:
            if form.table != master.SPEC.name:  # beyond a generic form's table its groups are integrated
                _check_direct_regime(group.ravel(), law, criterion, method)
            return master.lookup(group, criterion, form=form.name)
        method = "direct"  # a group free of v: one cached solve answers all
    flat = group.ravel()
    _check_direct_regime(flat, law, criterion, method)
    exact = _verlet_precheck(flat, law, criterion, dt) if method == "verlet" else None
    out = np.empty((4, flat.size))
    for i, b in enumerate(flat):
        r = _solve_cached(float(b), law, criterion, method, dt)
        out[:, i] = (r.eps, r.one_minus_eps, r.tau, r.x_max)
    if exact is not None:
        _verlet_warn(out[0], exact, dt)
    return tuple(o.reshape(group.shape) for o in out)


#: A fixed-step eps further than this (relative) from the converged one is returned with a warning.
VERLET_WARN_ERROR = 1e-3


def _verlet_precheck(flat, law, criterion, dt):
    """Converged eps for the groups (to measure the scheme's error), after refusing a bad ``dt``."""
    from .integrate import check_fixed_step

    form = _laws.get(law).form
    if form.table is not None:
        from . import master

        eps, _, tau, _ = master.lookup(flat, criterion, form=form.name)
    else:  # a group free of v (eq. 6 and its kin): the cache answers repeated groups
        rs = [_solve_cached(float(b), law, criterion, "direct", None) for b in flat]
        eps = np.array([r.eps for r in rs], dtype=float)
        tau = np.array([r.tau for r in rs], dtype=float)
    check_fixed_step(dt, tau)
    return np.asarray(eps, dtype=float)


def _verlet_warn(eps, exact, dt) -> None:
    err = np.abs(eps / exact - 1.0)
    if err.size and float(err.max()) > VERLET_WARN_ERROR:
        import warnings

        i = int(np.argmax(err))
        warnings.warn(
            f"method = 'verlet' with dt = {dt:g} T: eps = {eps[i]:.6g} is off by {err[i]:.2g} (relative) from the "
            f"converged {exact[i]:.6g}; a smaller dt (physics.advisor.advise_step) or method = 'table' is exact",
            RuntimeWarning, stacklevel=5)


#: Above these groups direct integration is refused or flagged (measured in tests/physics/test_stress.py):
#: the overlap criterion's attractive creep lasts ~beta ln beta (5.6 s per velocity at beta = 1e3,
#: 41 s at 3e3); the force criterion's tau becomes a nearly tangent root (DOP853 at rtol 1e-13 and
#: 1e-10 differ by 1.4e-4 at beta = 1e12; LSODA and Radau by 3e-7 already at 1e8).
OVERLAP_DIRECT_MAX = 3e3
TAU_DIRECT_MAX = {"DOP853": 1e10, "direct": 1e10, "RK45": 1e10, "LSODA": 1e7, "Radau": 1e7, "verlet": 1e7}
#: Above this group the adaptive solver no longer resolves the turning point of HKK's force criterion
#: (first missed at beta = 5.6e32): :attr:`physics.laws.ReducedForm.direct_max` of its form, where every
#: form has its own.
FORCE_DIRECT_MAX = _laws.FORMS["sqrt"].direct_max


def _check_direct_regime(flat: np.ndarray, law: str, criterion: str, method: str, *,
                         alternative: str | None = None) -> None:
    if flat.size == 0:
        return
    form = _laws.get(law).form
    top = float(np.max(flat))
    if alternative is None:
        from . import master

        alternative = ("method = 'table' (exact asymptote eps = 5.158 beta^-5)" if form.table == master.SPEC.name
                       else f"parameters giving a group of at most {form.direct_max:g} (a weaker damping "
                            "parameter, a larger sphere or another impact velocity)")
    if criterion == "force" and top > form.direct_max:
        raise ValueError(
            f"{'beta' if law == _laws.DEFAULT else 'group'} = {top:.3g} (damping = {law!r}) with method = "
            f"{method!r}: direct integration does not resolve the turning point above {form.direct_max:g}; "
            f"valid: {alternative}"
        )
    if form.name != "sqrt":
        return
    if criterion == "overlap" and top > OVERLAP_DIRECT_MAX:
        raise ValueError(
            f"beta = {top:.3g} with criterion = 'overlap' and method = {method!r}: direct integration is "
            f"impractically slow above beta = {OVERLAP_DIRECT_MAX:g} (the attractive creep lasts ~beta ln beta); "
            f"valid: {alternative}"
        )
    if criterion == "force" and top > TAU_DIRECT_MAX.get(method, 1e10):
        import warnings

        warnings.warn(
            f"beta = {top:.3g}: tau from method = {method!r} is ill-conditioned above beta = "
            f"{TAU_DIRECT_MAX.get(method, 1e10):g} (the contact force stays ~0 in the final creep); eps is "
            "accurate; use method = 'table' for tau",
            RuntimeWarning,
            stacklevel=4,
        )


def _smaller_group(col: Collision) -> str:
    """How to lower the group of ``col``, from the law's Table II exponents (for a refusal's "valid:")."""
    ex = col.law.exponents()
    v = ex.get("v", 0.0)
    hints = ([f"a {'smaller' if v > 0 else 'larger'} v"] if v else []) + [
        f"a {'smaller' if ex[p] > 0 else 'larger'} {p}" for p in col.law.param_names if ex.get(p, 0.0)]
    return " or ".join(hints) if hints else "other material parameters"


def _refuse_never_separating(col: Collision, criterion: str) -> None:
    if col.law.never_separates(col.values, criterion):
        vals = ", ".join(f"{k} = {v!r}" for k, v in col.values.items())
        raise ValueError(
            f"{vals} with criterion = 'overlap' (damping = {col.damping!r}): the overlap never returns to "
            "zero (a critically damped spring); valid: a less damped parameter for 'overlap', or "
            "criterion = 'force'"
        )


def collide(
    v,
    *,
    target: str = "plane",
    E: float,
    nu: float,
    rho: float,
    d: float,
    D: float = 0.0,
    criterion: str = "force",
    method: str = "table",
    damping: str = "hkk",
    eps0: float | None = None,
    eta0: float | None = None,
    dt: float | None = None,
) -> CollisionResult:
    """Restitution coefficient, collision time and maximum overlap of head-on collisions.

    Parameters
    ----------
    v : array_like
        Impact velocities [m/s], each finite and > 0.
    target : str
        Table I collision type: ``fixed-sphere`` (A), ``plane`` (B), ``free-sphere`` (C),
        ``free-cylinder`` (D).
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio [-], ``0 <= nu < 0.5``.
    rho : float
        Density [kg/m^3].
    d : float
        Sphere diameter [m].
    D : float
        Kuwabara-Kono damping constant [Pa s] (eq. 5), read by ``damping="hkk"``.
    criterion : {"force", "overlap"}
        End of the collision (Sec. III C): total force zero (correct) or overlap zero.
    method : str
        One of :data:`METHODS`. ``table`` uses the cached master curves (HKK); ``direct`` integrates.
    damping : str
        A law of :data:`physics.laws.LAWS`: ``hkk`` (eq. 5), ``prescribed`` (eq. 6), or LAMMPS's
        ``velocity``, ``mass_velocity``, ``viscoelastic``, ``tsuji``, ``coeff_restitution``.
    eps0 : float, optional
        The restitution coefficient the law is built for (``prescribed``, ``tsuji``,
        ``coeff_restitution``), ``0 <= eps0 <= 1``.
    eta0 : float, optional
        LAMMPS's damping coefficient in SI units: [kg/s] (``velocity``), [1/s] (``mass_velocity``),
        [1/(m s)] (``viscoelastic``).
    dt : float, optional
        Reduced fixed time step for ``method="verlet"`` (unit ``T = k^(-2/5) v^(-1/5)``).
    """
    v = V.velocities("v", v)
    V.choice("criterion", criterion, CRITERIA)
    V.choice("method", method, METHODS)
    if method == "verlet":
        if dt is None:
            raise ValueError("dt = None with method = 'verlet'; valid range: 0 < dt <= 1.597 (reduced "
                             "step, unit T = k^(-2/5) v^(-1/5))")
        dt = V.positive("dt", dt)
    col = _collision(target, E, nu, rho, d, D, damping, eps0, eta0)
    _refuse_never_separating(col, criterion)
    group = np.asarray(col.group(v), dtype=float)
    eps, ome, tau_r, xm_r = _reduced_arrays(group, damping, criterion, method, dt)
    geom = col.geometry
    return CollisionResult(
        v=v, eps=eps, one_minus_eps=ome, tau=tau_r * time_scale(geom, v),
        delta_max=xm_r * length_scale(geom, v), group=group, criterion=criterion, method=method,
        damping=damping,
    )


def restitution(
    v,
    *,
    target: str = "plane",
    E: float,
    nu: float,
    rho: float,
    d: float,
    D: float = 0.0,
    criterion: str = "force",
    method: str = "table",
    damping: str = "hkk",
    eps0: float | None = None,
    eta0: float | None = None,
    dt: float | None = None,
) -> np.ndarray:
    """Restitution coefficient ``eps(v)`` [-] (eq. 1). Parameters as :func:`collide`."""
    return collide(v, target=target, E=E, nu=nu, rho=rho, d=d, D=D, criterion=criterion, method=method,
                   damping=damping, eps0=eps0, eta0=eta0, dt=dt).eps


def collision_time(
    v,
    *,
    target: str = "plane",
    E: float,
    nu: float,
    rho: float,
    d: float,
    D: float = 0.0,
    criterion: str = "force",
    method: str = "table",
    damping: str = "hkk",
    eps0: float | None = None,
    eta0: float | None = None,
    dt: float | None = None,
) -> np.ndarray:
    """Collision time ``tau(v)`` [s], ending at ``criterion``. Parameters as :func:`collide`."""
    return collide(v, target=target, E=E, nu=nu, rho=rho, d=d, D=D, criterion=criterion, method=method,
                   damping=damping, eps0=eps0, eta0=eta0, dt=dt).tau


def max_deformation(
    v,
    *,
    target: str = "plane",
    E: float,
    nu: float,
    rho: float,
    d: float,
    D: float = 0.0,
    criterion: str = "force",
    method: str = "table",
    damping: str = "hkk",
    eps0: float | None = None,
    eta0: float | None = None,
    dt: float | None = None,
) -> np.ndarray:
    """Maximum overlap ``delta_max(v)`` [m]. Parameters as :func:`collide`."""
    return collide(v, target=target, E=E, nu=nu, rho=rho, d=d, D=D, criterion=criterion, method=method,
                   damping=damping, eps0=eps0, eta0=eta0, dt=dt).delta_max


@dataclass(frozen=True)
class Trace:
    """One collision in time (Fig. 1), SI units.

    Attributes
    ----------
    t : ndarray
        Time since first touch [s].
    delta, ddelta : ndarray
        Overlap [m] and its rate [m/s].
    F_el, F_dis, F_total : ndarray
        Elastic, dissipative and total normal force [N], repulsive positive.
    t_end : float
        End of contact [s].
    time_unit : float
        The reduced time unit ``T`` [s] (``t / time_unit`` is Fig. 1's reduced time).
    eps, delta_end : float
        Restitution coefficient and residual overlap at separation [m].
    criterion, damping : str
    """

    t: np.ndarray
    delta: np.ndarray
    ddelta: np.ndarray
    F_el: np.ndarray
    F_dis: np.ndarray
    F_total: np.ndarray
    t_end: float
    time_unit: float
    eps: float
    delta_end: float
    criterion: str
    damping: str


def trace(
    v: float,
    *,
    target: str = "plane",
    E: float,
    nu: float,
    rho: float,
    d: float,
    D: float = 0.0,
    criterion: str = "force",
    damping: str = "hkk",
    eps0: float | None = None,
    eta0: float | None = None,
    points: int = 400,
    rtol: float = 1e-13,
) -> Trace:
    """Integrate one collision at impact velocity ``v`` [m/s] and return its time series (Fig. 1).

    ``rtol`` is the solver's relative tolerance (default: the engine's 1e-13; the dashboard draws
    with 1e-10, which changes eps, the end time and the residual overlap by < 1e-10 and halves the
    cost). Direct integration is refused where it is impractically slow (criterion ``'overlap'``
    above ``beta = OVERLAP_DIRECT_MAX``), as for :func:`collide`.
    """
    vv = V.velocity("v", v)
    V.choice("criterion", criterion, CRITERIA)
    if not (isinstance(points, (int, np.integer)) and 2 <= points <= 100_000):
        raise ValueError(f"points = {points!r} is out of range; valid range: integers in [2, 100000]")
    col = _collision(target, E, nu, rho, d, D, damping, eps0, eta0)
    _refuse_never_separating(col, criterion)
    group = float(np.asarray(col.group(vv)))
    if not (isinstance(rtol, (float, int)) and 1e-14 <= rtol <= 1e-3):
        raise ValueError(f"rtol = {rtol!r} is out of range; valid range: [1e-14, 1e-3]")
    _check_direct_regime(np.array([group]), damping, criterion, "DOP853", alternative=_smaller_group(col))
    from .integrate import solve_reduced

    from .integrate import NeverSeparates

    try:
        r = solve_reduced(group, law=damping, criterion=criterion, rtol=float(rtol), trace_points=int(points))
    except NeverSeparates as err:
        raise ValueError(f"v = {vv!r} m/s with damping = {damping!r} and criterion = 'overlap': the overlap does "
                         "not return to zero (the damping holds the bodies); valid: criterion = 'force', or "
                         "another v") from err
    geom = col.geometry
    L = float(length_scale(geom, vv))
    T = float(time_scale(geom, vv))
    tr = r.trace
    F = geom.m_eff * L / T**2  # reduced force per unit mass -> N
    return Trace(
        t=tr.t * T, delta=tr.x * L, ddelta=tr.p * vv, F_el=tr.f_el * F, F_dis=tr.f_dis * F,
        F_total=(tr.f_el + tr.f_dis) * F, t_end=tr.t_end * T, time_unit=T, eps=r.eps,
        delta_end=r.x_end * L, criterion=criterion, damping=damping,
    )
