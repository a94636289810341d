"""From a collision of this model to a DEM run: the LAMMPS input, its time step, and what it will give.

LAMMPS's ``pair_style granular`` with ``hertz/material E damp nu`` and ``damping viscoelastic`` is
the HKK law term by term (LAMMPS documentation of ``pair_style granular``; the normal force of
``src/GRANULAR``):

* elastic: ``(4/3) E_mix sqrt(R delta) delta`` with ``1/E_mix = (1-nu^2)/E + (1-nu^2)/E`` for two
  particles and ``2 (1-nu^2)/E`` for a wall (the wall has the particle's material), ``R`` the
  effective radius (the particle's own for a flat wall): Hertz with the ``E_eff, r_eff`` of
  :mod:`physics.geometry` (eq. 2);
* damping: ``damp * m_eff * a * d(delta)/dt`` with ``a = sqrt(R delta)`` and ``m_eff`` the reduced
  mass (the particle's mass on a wall or a frozen partner), against eq. 5's ``D sqrt(r_eff delta)
  d(delta)/dt``: so ``damp = D / m_eff`` [1/(m s)]. The coefficient LAMMPS reads is **not** a
  material constant: it falls as ``d^-3``.
* ``limit_damping`` keeps the total force from attracting, so the contact ends when the force
  first vanishes: the force criterion (Sec. III C). Without it the contact lasts until
  ``delta = 0`` (the overlap criterion).

Targets: ``plane`` is ``fix wall/gran ... granular ...`` with a flat ``zplane`` wall; ``free-sphere``
two particles of one type; ``fixed-sphere`` the same with the partner frozen (``fix freeze``, which
LAMMPS's pair styles treat as infinite mass). ``free-cylinder`` (a flat face of a free body) has no
LAMMPS counterpart: LAMMPS's granular particles are spheres.

The time step: LAMMPS integrates with velocity Verlet (:mod:`physics.verlet`), first order in the
step for this force; the step is the largest that keeps ``eps`` within ``tol`` over the velocity
range for every start phase (:func:`physics.advisor.advise_step` with ``scheme="velocity-verlet"``),
and ``eps_engine`` is what LAMMPS will print at that step (phase 0: the printed input's start).

Size distributions: LAMMPS takes one coefficient per type pair. With ``damp`` fixed at its value for
diameter ``d0``, a particle of diameter ``d`` gets the damping of ``D (d/d0)^3``, so its ``beta`` is
``(d/d0)^3`` times the model's: ``beta_LAMMPS ~ d^2 v^(1/5)`` against HKK's ``d^-1 v^(1/5)``; small
particles become nearly elastic where HKK makes them dissipate most (:attr:`DemRun.eps_d_engine`).
Exact for a distribution: one atom type per size class, and for two types ``I, J`` an explicit
``pair_coeff I J`` with ``damp = D (1/m_I + 1/m_J)`` (LAMMPS's default mixing, the geometric mean of
the two types' ``damp``, is below it by the AM-GM inequality for unequal sizes).

The other damping models of LAMMPS (``velocity``, ``mass_velocity``, ``tsuji``, ``coeff_restitution``,
the laws of :mod:`physics.laws` with LAMMPS's own coefficient) are not eq. 5: the coefficient is
calibrated on the law's own eps curve (root of ``eps(v_at) = eps``), ``D`` does not apply, and the
eps(d) of one atom type follows the law's group ``b ~ d^e`` (:func:`size_exponent`).

Other engines (:data:`ENGINES`): LIGGGHTS's ``model hertz/stiffness`` is the same force (``kn =
(4/3) E_eff`` [Pa], ``gamman = D / m_eff``, ``limitForce on``, the same velocity Verlet); MercuryDPM's
``HertzianViscoelasticNormalSpecies`` damps with ``dissipation * sqrt(m_eff (4/3) E* sqrt(R delta))``,
proportional to ``delta^(1/4)``: the constant-restitution law of eq. 6, not eq. 5, so no coefficient
reproduces HKK (its ``eps`` does not depend on velocity or size).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _validate as V
from . import laws
from .experiment import beta_of_eps, eps_of_beta
from .geometry import TARGETS, target_geometry
from .reduced import CRITERIA, beta as _beta, time_scale

__all__ = ["ENGINES", "DEM_TARGETS", "D_LAWS", "DemRun", "dem_run", "damping_coefficient", "check_damping", "engine_note",
           "lammps_laws", "size_exponent"]

#: Engines and whether this model maps onto one of their documented normal force models exactly.
ENGINES = {
    "lammps": ("pair_style granular, hertz/material with damping viscoelastic (eq. 5), velocity, mass_velocity, "
               "tsuji or coeff_restitution: exact"),
    "liggghts": "pair_style gran model hertz/stiffness (kn, gamman per type pair): exact",
    "mercurydpm": ("no exact mapping: HertzianViscoelasticNormalSpecies damps with dissipation * "
                   "sqrt(m_eff k_n), k_n = (4/3) E* sqrt(R delta), a force ~ delta^(1/4) d(delta)/dt: eq. 6's "
                   "constant-restitution law, whose eps depends on neither velocity nor size; eq. 5 damps with "
                   "D sqrt(r_eff delta) d(delta)/dt, ~ delta^(1/2), and needs a coefficient that is not in it"),
}
#: Targets a DEM engine can hold, and how (Table I name -> description).
DEM_TARGETS = {
    "plane": "fix wall/gran on a flat zplane wall of the particle's material",
    "free-sphere": "two free particles of one type",
    "fixed-sphere": "two particles of one type, the partner frozen (fix freeze: infinite mass)",
}
#: Velocity span (each side of --v-at) of the eps(v) table when no range is given.
V_SPAN = 10.0


def engine_note(engine: str) -> str:
    """What ``engine`` does with this model (:data:`ENGINES`)."""
    V.choice("engine", engine, ENGINES)
    return ENGINES[engine]


def _check_target(target: str) -> None:
    V.choice("target", target, TARGETS)
    if target not in DEM_TARGETS:
        raise ValueError(f"target = {target!r} has no DEM counterpart; valid: {', '.join(DEM_TARGETS)} "
                         "(granular particles in LAMMPS and LIGGGHTS are spheres: no flat face of a free body)")


def lammps_laws() -> tuple[str, ...]:
    """The registered laws (:mod:`physics.laws`) that are LAMMPS damping models, by their LAMMPS names."""
    return tuple(n for n in laws.names() if laws.get(n).reference.startswith("LAMMPS"))


#: Laws whose coefficient follows from eq. 5's ``D`` (the same force): ``D`` may be given for them.
D_LAWS = ("viscoelastic",)


def check_damping(damping: str, *, given_D: bool = False) -> None:
    """Refuse a name that is not a LAMMPS damping model of the registry, or ``D`` for a law that is not eq. 5."""
    V.choice("damping", damping, lammps_laws())
    if given_D and damping not in D_LAWS:
        law = laws.get(damping)
        raise ValueError(f"D (eq. 5's damping constant) is not a parameter of damping = {damping!r} ({law.doc}); "
                         f"valid: D with damping = {', '.join(map(repr, D_LAWS))}, or eps with v_at to calibrate "
                         f"{law.params[0].name} of {damping!r}")


def size_exponent(damping: str) -> float:
    """Exponent ``e`` of ``d`` in the law's group at a fixed LAMMPS coefficient (measured by
    :meth:`physics.laws.DampingLaw.exponents`): one atom type holding several sizes gives ``b ~ d^e``
    (velocity -2, mass_velocity 1, viscoelastic 2, tsuji and coeff_restitution 0), against eq. 5's
    ``beta ~ d^-1`` with a material ``D``."""
    return float(laws.get(damping).exponents()["d"])


def damping_coefficient(*, target: str, E: float, nu: float, rho: float, d: float, D: float,
                        damping: str = "viscoelastic") -> float:
    """The coefficient LAMMPS reads for ``damping`` (``damp`` of ``viscoelastic``, LIGGGHTS's ``gamman``)
    that gives eq. 5's force with ``D`` [Pa s].

    Both kernels come from the law registry (:mod:`physics.laws`) and are linear in their parameter, so
    the coefficient is their ratio: for ``viscoelastic`` ``D / m_eff`` [1/(m s)], with ``m_eff`` the
    sphere's mass on a wall or a frozen partner and half of it for two free spheres of one size.
    """
    _check_target(target)
    check_damping(damping, given_D=True)
    geom = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    D = V.nonnegative("D", D, "Pa s")
    law = laws.get(damping)
    return laws.get("hkk").coefficient(geom, {"D": D}) / law.coefficient(geom, {law.params[0].name: 1.0})


@dataclass(frozen=True)
class DemRun:
    """A collision of this model as a DEM engine runs it, SI units.

    Attributes
    ----------
    engine, target, criterion : str
    E, nu, rho, d : float
        Material and diameter [Pa, -, kg/m^3, m].
    damping : str
        The LAMMPS damping model (:func:`lammps_laws`).
    D : float or None
        Damping constant of eq. 5 [Pa s], given or calibrated from ``eps`` at ``v_at``; ``None`` for a
        law that is not eq. 5.
    calibrated : bool
        Whether the coefficient was calibrated.
    coeff : float
        The damping coefficient as the engine reads it: the law's parameter (:mod:`physics.laws`),
        ``D / m_eff`` [1/(m s)] for ``viscoelastic``, ``eta0`` [kg/s] for ``velocity``, [1/s] for
        ``mass_velocity``, ``eps0`` [-] for ``tsuji`` and ``coeff_restitution``.
    coeff_name, coeff_unit : str
    size_exponent : float
        ``b ~ d^size_exponent`` at a fixed ``coeff`` (:func:`size_exponent`).
    E_eff : float
        The engine's mixed modulus [Pa] (equal to this model's).
    dt : float
        Time step [s] keeping ``|eps_engine / eps - 1| <= tol`` over ``v`` for every start phase.
    steps_per_collision : float
        Steps in the shortest collision of the velocity range [-].
    tol : float
    v_at : float
        The velocity of interest [m/s].
    eps : float
        This model's ``eps`` at ``v_at``.
    eps_engine : float
        What the engine prints at ``v_at`` and ``dt`` (the printed input's start phase).
    error_bound : float
        Worst ``|eps_engine / eps - 1|`` over start phases at ``v_at`` and ``dt`` [-] (``<= tol``).
    v, eps_v, eps_engine_v, error_v : ndarray
        The velocity range [m/s], the model's ``eps``, the engine's at ``dt`` and the worst-phase
        relative error bound.
    d_sizes, eps_d, eps_d_engine : ndarray
        Diameters [m] around ``d`` at ``v_at``: eq. 5's ``eps`` (its material ``D``, calibrated to
        ``eps`` at ``v_at`` and ``d`` for a law that is not eq. 5) and the engine's with the
        coefficient fixed at its value for ``d`` (one atom type holding every size).
    lines : str
        The model lines to put into an input (pair style or wall fix, time step).
    input : str
        A complete input that runs this one head-on collision at ``v_at`` and prints ``eps``.
    """

    engine: str
    target: str
    criterion: str
    damping: str
    E: float
    nu: float
    rho: float
    d: float
    D: float | None
    calibrated: bool
    coeff: float
    coeff_name: str
    coeff_unit: str
    size_exponent: float
    E_eff: float
    dt: float
    steps_per_collision: float
    tol: float
    v_at: float
    eps: float
    eps_engine: float
    error_bound: float
    v: np.ndarray
    eps_v: np.ndarray
    eps_engine_v: np.ndarray
    error_v: np.ndarray
    d_sizes: np.ndarray
    eps_d: np.ndarray
    eps_d_engine: np.ndarray
    lines: str
    input: str

    @property
    def size_note(self) -> str:
        """One paragraph: how the coefficient depends on size and what that does to eps(d)."""
        i_lo, i_hi = 0, len(self.d_sizes) - 1
        e = self.size_exponent
        unit = f" {self.coeff_unit}" if self.coeff_unit else ""
        trend = ("so eps does not depend on size (nor on velocity)" if e == 0.0 else
                 f"so its group grows as d^{e:g} where eq. 5's falls as d^-1")
        if self.damping == "viscoelastic":
            keep = ("Eq. 5 with a material D needs the coefficient D/m_eff, which scales as d^-3: use one atom "
                    "type per size class and, for types I, J, pair_coeff I J with damp = "
                    "D (1/m_I + 1/m_J) (the default mixing, a geometric mean, is smaller for unequal sizes).")
        else:
            keep = (f"No {self.coeff_name} of {self.damping!r} follows eq. 5 over sizes and velocities (another "
                    "eps(v) shape); one atom type per size class, each calibrated at its own size, matches eps "
                    "at v_at only.")
        return (f"The coefficient {self.coeff_name} = {self.coeff:.6g}{unit} of {self.damping!r} holds for one "
                f"atom type; with it fixed, a particle of diameter d gets the group b ~ d^{e:g}, {trend}. At v = "
                f"{self.v_at:g} m/s a {self.d_sizes[i_lo]:g} m particle gets eps = {self.eps_d_engine[i_lo]:.4g} "
                f"(eq. 5 {self.eps_d[i_lo]:.4g}) and a {self.d_sizes[i_hi]:g} m one "
                f"{self.eps_d_engine[i_hi]:.4g} (eq. 5 {self.eps_d[i_hi]:.4g}). " + keep)

    def to_dict(self) -> dict:
        out = {}
        for k in self.__dataclass_fields__:
            x = getattr(self, k)
            out[k] = x.tolist() if isinstance(x, np.ndarray) else x
        out["size_note"] = self.size_note
        out["engine_note"] = engine_note(self.engine)
        return out


def _g(x: float) -> str:
    return f"{x:.10g}"


def _lines(engine, target, criterion, E, nu, coeff, E_eff, dt, damping="viscoelastic") -> str:
    limit = criterion == "force"
    if engine == "lammps":
        model = (f"hertz/material {_g(E)} {_g(coeff)} {_g(nu)} damping {damping} "
                 f"tangential linear_nohistory 0 0{' limit_damping' if limit else ''}")
        if target == "plane":
            body = f"fix wall all wall/gran granular {model} zplane 0.0 NULL"
        else:
            body = f"pair_style granular\npair_coeff * * {model}"
        return f"{body}\ntimestep {_g(dt)}\n"
    kn = 4.0 / 3.0 * E_eff
    model = f"model hertz/stiffness tangential no_history limitForce {'on' if limit else 'off'}"
    props = (f"fix kn all property/global kn peratomtypepair 1 {_g(kn)}\n"
             "fix kt all property/global kt peratomtypepair 1 0\n"
             f"fix gn all property/global gamman peratomtypepair 1 {_g(coeff)}\n"
             "fix gt all property/global gammat peratomtypepair 1 0\n")
    body = (f"fix wall all wall/gran {model} primitive type 1 zplane 0.0" if target == "plane"
            else f"pair_style gran {model}\npair_coeff * *")
    return f"{props}{body}\ntimestep {_g(dt)}\n"


def _lammps_input(target, criterion, rho, d, v, lines, steps) -> str:
    r = d / 2.0
    L = 4.0 * d
    head = (f"# one head-on collision (target {target}, v = {_g(v)} m/s); prints eps\n"
            "units si\natom_style sphere\natom_modify map array\ncomm_modify vel yes\nnewton off\n"
            f"neighbor {_g(0.5 * d)} bin\n")
    if target == "plane":
        atoms = (f"boundary p p f\nregion box block {_g(-L)} {_g(L)} {_g(-L)} {_g(L)} 0 {_g(2 * L)}\n"
                 "create_box 1 box\n"
                 f"create_atoms 1 single 0 0 {_g(r)} units box\n"
                 f"set atom 1 diameter {_g(d)} density {_g(rho)}\n"
                 f"velocity all set 0 0 {_g(-v)} units box\n"
                 "pair_style zero " f"{_g(2 * d)}\npair_coeff * *\n")
        measure = f"variable eps equal vz[1]/{_g(v)}\n"
        integrate = "fix move all nve/sphere\n"
    else:
        atoms = (f"boundary p p p\nregion box block {_g(-L)} {_g(L)} {_g(-L)} {_g(L)} {_g(-L)} {_g(L)}\n"
                 "create_box 1 box\n"
                 f"create_atoms 1 single 0 0 {_g(-r)} units box\n"
                 f"create_atoms 1 single 0 0 {_g(r)} units box\n"
                 f"set type 1 diameter {_g(d)} density {_g(rho)}\n"
                 "group one id 1\ngroup two id 2\n")
        if target == "fixed-sphere":
            atoms += f"velocity one set 0 0 {_g(v)} units box\nvelocity two set 0 0 0 units box\n"
            integrate = "fix move one nve/sphere\nfix hold two freeze\n"
            measure = f"variable eps equal -vz[1]/{_g(v)}\n"
        else:
            atoms += (f"velocity one set 0 0 {_g(v / 2)} units box\n"
                      f"velocity two set 0 0 {_g(-v / 2)} units box\n")
            integrate = "fix move all nve/sphere\n"
            measure = f"variable eps equal (vz[2]-vz[1])/{_g(v)}\n"
    return (head + atoms + lines + integrate + "thermo 0\n" + f"run {steps}\n" + measure
            + 'print "eps = ${eps}"\n')


def _law_eps(damping, target, E, nu, rho, d, coeff, v, criterion) -> np.ndarray:
    """The law's exact eps at ``v`` [m/s] with the LAMMPS coefficient ``coeff`` (its master curve)."""
    from .api import collide

    name = laws.get(damping).params[0].name
    return np.asarray(collide(np.atleast_1d(v), target=target, E=E, nu=nu, rho=rho, d=d, damping=damping,
                              criterion=criterion, **{name: coeff}).eps, float)


def _calibrate(damping, target, E, nu, rho, d, eps, v_at, criterion) -> float:
    """The law's LAMMPS coefficient that gives ``eps`` at ``v_at``: a root of its own eps curve.

    ``eps0`` laws: root in ``(0, 1)`` (``coeff_restitution`` gives ``eps0`` itself at the overlap end;
    at the force end and for Tsuji's fit the law's eps differs from ``eps0``). ``eta0`` laws: eps falls
    monotonically with ``eta0`` (the group is linear in it), a root in ``log eta0`` bracketed by decades.
    """
    from scipy.optimize import brentq

    law = laws.get(damping)
    f = lambda c: float(_law_eps(damping, target, E, nu, rho, d, c, v_at, criterion)[0]) - eps  # noqa: E731
    p = law.params[0]
    if p.name == "eps0":
        lo, hi = 1e-9, 1.0 - 1e-12
        if not f(lo) < 0.0 < f(hi):
            raise ValueError(f"eps = {eps!r} is out of reach of damping = {damping!r} with criterion = {criterion!r}; "
                             f"valid range: {f(lo) + eps:.6g} < eps < {f(hi) + eps:.6g}")
        return float(brentq(f, lo, hi, xtol=1e-15, rtol=1e-13))
    # eta0: from the group that gives eps (the same group at any eta0 of the same law), bracket in decades
    geom = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    c = 1.0 / float(law.group(geom, {p.name: 1.0}, v_at))  # the coefficient of b = 1
    g = lambda x: f(c * math.exp(x))  # noqa: E731
    lo = 0.0
    for _ in range(60):  # down to a group where eps is above the target (eps -> 1 as b -> 0)
        if g(lo) > 0.0:
            break
        lo -= 2.0
    # up in steps that halve where the law refuses the group (the overlap end of a dashpot captures the
    # sphere above a critical group): the first group below the target eps brackets the root
    capture = criterion == "overlap" and law.form is laws.FORMS["dashpot"]
    x_cap = math.log(laws.DASHPOT_CAPTURE) if capture else math.inf  # b = exp(x): the dashpot's capture
    step, hi = 0.5, None
    while hi is None:
        try:
            if lo + step >= x_cap:
                raise ValueError("beyond capture")
            if g(lo + step) < 0.0:
                hi = lo + step
            else:
                lo += step
        except (ValueError, RuntimeError):
            step /= 2.0
        if step < 1e-9 or lo > 60.0:
            raise ValueError(f"eps = {eps!r} is out of reach of damping = {damping!r} with criterion = "
                             f"{criterion!r} (the contact captures the sphere before eps falls that low); "
                             "valid: a larger eps or criterion = 'force'")
    return float(c * math.exp(brentq(g, lo, hi, xtol=1e-13, rtol=1e-13)))


def _measured_step(alpha, b, T, tau, eps, tol, criterion) -> float:  # T, tau [s]
    """The largest step [s] whose velocity-Verlet eps (worst start phase, :mod:`physics.verlet` with the
    law's overlap exponent) stays within ``tol`` at every velocity of the table: the error is first order
    (``~ C(b) h``), so one run at 16 steps per collision predicts the step, then it shrinks by
    ``2^(1/8)`` until every velocity passes."""
    from .verlet import velocity_verlet_error

    def err(i, step):
        return velocity_verlet_error(float(b[i]), step / float(T[i]), float(eps[i]), criterion=criterion,
                                     alpha=alpha)

    steps = []
    for i in range(len(b)):
        h0 = float(tau[i]) / 16.0
        e0 = err(i, h0)
        steps.append(h0 * min(1.0, 0.9 * tol / e0) if math.isfinite(e0) and e0 > 0.0 else h0)
    dt = min(steps)
    floor = float(np.min(tau)) / 2.0**18
    while not all(err(i, dt) <= tol for i in range(len(b))):
        dt /= 2.0 ** 0.125
        if dt < floor:
            raise ValueError(f"tol = {tol:g} is out of reach within 2^18 steps per collision; valid: a larger tol")
    return dt


def dem_run(*, engine: str = "lammps", target: str, E: float, nu: float, rho: float, d: float,
            D: float | None = None, eps: float | None = None, v_at: float | None = None,
            v_range: tuple | None = None, tol: float = 1e-3, criterion: str = "force",
            damping: str = "viscoelastic") -> DemRun:
    """The engine's input for this collision, its time step and the eps it will give.

    Parameters
    ----------
    engine : {"lammps", "liggghts"}
        :data:`ENGINES`; one without an exact mapping raises ``ValueError`` saying what differs.
    target : str
        ``plane``, ``free-sphere`` or ``fixed-sphere`` (:data:`DEM_TARGETS`).
    E, nu, rho, d : float
        Material and diameter [Pa, -, kg/m^3, m].
    D : float, optional
        Damping constant of eq. 5 [Pa s] (``damping="viscoelastic"`` only, :data:`D_LAWS`); or give
        ``eps`` and ``v_at`` to calibrate the law's coefficient.
    eps : float, optional
        Measured restitution coefficient at ``v_at`` (``0 < eps < 1``).
    v_at : float, optional
        Impact velocity of interest [m/s]; with ``D`` alone the geometric middle of ``v_range``.
    v_range : (float, float), optional
        Velocities [m/s] the time step must hold for; default ``v_at / 10 .. 10 v_at``.
    tol : float
        Bound on ``|eps_engine / eps - 1|`` (:data:`physics.advisor.TOL_RANGE`).
    criterion : {"force", "overlap"}
        ``limit_damping`` on (the force criterion) or off.
    damping : str
        The LAMMPS damping model (:func:`lammps_laws`): ``viscoelastic`` is eq. 5; ``velocity``,
        ``mass_velocity`` (``eta0``), ``tsuji``, ``coeff_restitution`` (``eps0``) are calibrated to
        ``eps`` at ``v_at`` on their own eps curves.

    Notes
    -----
    The time step: for ``viscoelastic`` (eq. 7's form) :func:`physics.advisor.advise_step` with
    ``scheme="velocity-verlet"``; for the other forms the same first-order error measured with
    :mod:`physics.verlet` at the law's overlap exponent over the velocity table.
    """
    from .advisor import advise_step, TOL_RANGE
    from .verlet import eps_velocity_verlet, steps_velocity_verlet, velocity_verlet_error

    V.choice("engine", engine, ENGINES)
    if engine == "mercurydpm":
        raise ValueError(f"engine = 'mercurydpm' has {ENGINES['mercurydpm']}")
    _check_target(target)
    check_damping(damping, given_D=D is not None)
    if engine == "liggghts" and damping != "viscoelastic":
        raise ValueError(f"damping = {damping!r} with engine = 'liggghts' has no exact mapping here; valid: "
                         "damping = 'viscoelastic' (hertz/stiffness with gamman = D/m_eff)")
    law = laws.get(damping)
    E = V.material("E", E)
    nu = V.poisson("nu", nu)
    rho = V.material("rho", rho)
    d = V.material("d", d)
    V.choice("criterion", criterion, CRITERIA)
    tol = V.in_range("tol", tol, *TOL_RANGE)
    if (D is None) == (eps is None):
        raise ValueError("give D (the damping constant [Pa s]) or eps with v_at (a measured restitution "
                         "coefficient), not both and not neither")
    if v_range is not None:
        lo, hi = (V.velocity("v_range", x) for x in v_range)
        if hi < lo:
            raise ValueError(f"v_range = ({lo!r}, {hi!r}) m/s is out of range; valid: v_min <= v_max")
    if v_at is None:
        if eps is not None:
            raise ValueError("eps needs v_at, the impact velocity [m/s] it was measured at")
        if v_range is None:
            raise ValueError("give v_at (the impact velocity of interest [m/s]) or v_range")
        v_at = math.sqrt(lo * hi)
    v_at = V.velocity("v_at", v_at)
    if v_range is None:
        lo, hi = v_at / V_SPAN, v_at * V_SPAN
    lo, hi = min(lo, v_at), max(hi, v_at)
    geom = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    if eps is not None:
        eps = V.in_range("eps", eps, 0.0, 1.0, lo_open=True, hi_open=True)
        D_hkk = float(beta_of_eps(eps, criterion=criterion)) / float(_beta(geom, 1.0, v_at))
    if damping == "viscoelastic":
        D = D_hkk if D is None else D
        D = V.material("D", D)
        if D == 0.0:
            raise ValueError("D = 0.0 is out of range; valid range: D > 0 Pa s (an elastic contact needs no damping)")
        D_hkk = D
        coeff = damping_coefficient(target=target, E=E, nu=nu, rho=rho, d=d, D=D, damping=damping)
    else:
        D = None
        coeff = _calibrate(damping, target, E, nu, rho, d, eps, v_at, criterion)
    pname = law.params[0].name
    values = {pname: coeff}

    v = np.geomspace(lo, hi, 13)
    v = np.unique(np.append(v, v_at))
    betas = np.asarray(law.group(geom, values, v), float) * np.ones_like(v)
    Ts = np.asarray(time_scale(geom, v), float)
    if criterion == "overlap" and law.form is laws.FORMS["dashpot"] and betas.max() >= laws.DASHPOT_CAPTURE:
        # known before any integration: a constant dashpot holds the bodies above the capture group
        raise ValueError(f"v_range = ({lo:g}, {hi:g}) m/s is out of range for damping = {damping!r} with criterion "
                         f"= 'overlap': at {v[int(np.argmax(betas))]:g} m/s the group {betas.max():.4g} exceeds "
                         f"{laws.DASHPOT_CAPTURE:g}, where the damping holds the bodies; valid: criterion = 'force' "
                         "or higher velocities")
    if damping == "viscoelastic":
        adv = advise_step(E=E, nu=nu, rho=rho, D=D, d_min=d, d_max=d, v_min=lo, v_max=hi, target=target, tol=tol,
                          criterion=criterion, scheme="velocity-verlet")
        dt, steps_coll = adv.dt, adv.steps_per_collision
        eps_v = np.asarray(eps_of_beta(betas, criterion=criterion), float)
    else:
        from .api import collide

        res = collide(v, target=target, E=E, nu=nu, rho=rho, d=d, damping=damping, criterion=criterion, **values)
        eps_v, taus = np.asarray(res.eps, float), np.asarray(res.tau, float)
        dt = _measured_step(law.alpha, betas, Ts, taus, eps_v, tol, criterion)
        steps_coll = float(taus.min() / dt)
    h = dt / Ts
    eng = np.array([eps_velocity_verlet(float(b), float(x), criterion=criterion, alpha=law.alpha)
                    for b, x in zip(betas, h)])
    err = np.array([velocity_verlet_error(float(b), float(x), float(e), criterion=criterion, alpha=law.alpha)
                    for b, x, e in zip(betas, h, eps_v)])
    i = int(np.flatnonzero(v == v_at)[0])

    d_sizes = d * np.array([0.1, 0.3, 1.0, 3.0, 10.0])
    eps_d = np.array([float(eps_of_beta(float(_beta(target_geometry(target, E=E, nu=nu, rho=rho, d=x), D_hkk, v_at)),
                                        criterion=criterion)) for x in d_sizes])
    capture = criterion == "overlap" and law.form is laws.FORMS["dashpot"]

    def eps_size(x):  # a size whose group the dashpot captures does not rebound: eps = 0
        g = target_geometry(target, E=E, nu=nu, rho=rho, d=x)
        if capture and float(law.group(g, values, v_at)) >= laws.DASHPOT_CAPTURE:
            return 0.0
        return float(_law_eps(damping, target, E, nu, rho, x, coeff, v_at, criterion)[0])

    eps_d_eng = np.array([eps_size(x) for x in d_sizes])
    lines = _lines(engine, target, criterion, E, nu, coeff, geom.E_eff, dt, damping)
    steps = steps_velocity_verlet(float(betas[i]), float(h[i]), criterion=criterion, alpha=law.alpha)
    text = _lammps_input(target, criterion, rho, d, v_at, lines, int(math.ceil(1.5 * steps)) + 10)
    if engine == "liggghts":
        text = "# LIGGGHTS: the model lines above go into a LIGGGHTS input (not run here)\n" + lines
    p = law.params[0]
    return DemRun(
        engine=engine, target=target, criterion=criterion, damping=damping, E=E, nu=nu, rho=rho, d=d,
        D=None if D is None else float(D), calibrated=eps is not None, coeff=float(coeff), coeff_name=p.name,
        coeff_unit=p.unit, size_exponent=size_exponent(damping), E_eff=float(geom.E_eff), dt=float(dt),
        steps_per_collision=float(steps_coll), tol=tol, v_at=v_at, eps=float(eps_v[i]),
        eps_engine=float(eng[i]), error_bound=float(err[i]), v=v, eps_v=eps_v, eps_engine_v=eng, error_v=err,
        d_sizes=d_sizes, eps_d=eps_d, eps_d_engine=eps_d_eng, lines=lines, input=text,
    )
