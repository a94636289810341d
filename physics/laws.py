"""The damping laws: one registry, each law a unit (Sec. III A, and the normal damping models of DEM codes).

Every law here is a Hertz elastic force plus a dissipative force linear in the overlap rate:

.. math:: F = \\tfrac43 E_\\mathrm{eff}\\sqrt{r_\\mathrm{eff}}\\,\\delta^{3/2}
          + K\\,\\delta^{\\alpha}\\,\\dot\\delta ,

with a law-specific exponent ``alpha`` and prefactor ``K`` [kg m^-alpha s^-1] (the two parts compose
by summation: :func:`force`). Divided by ``m_eff`` and written in the velocity-dependent units
``L = (v^2/k)^(2/5)``, ``T = L/v`` of :mod:`physics.reduced`, every such law becomes

.. math:: x'' = -x^{3/2} - b\\,x^{\\alpha}x', \\qquad x(0)=0,\\ x'(0)=1,

.. math:: b = \\frac{K}{m_\\mathrm{eff}}\\,k^{-2(1+\\alpha)/5}\\,v^{(4\\alpha-1)/5}

(the damping term ``(K/m_eff) (L x)^alpha (L/T) x'`` divided by ``L/T^2``). So a law is fully
described by its reduced form (``alpha``: :class:`ReducedForm`) and its group ``b``; ``eps`` depends
on ``b`` alone, ``tau = T tau*(b)``, ``delta_max = L x_max*(b)``. HKK (``alpha = 1/2``) gives
``b = c k^(-3/5) v^(1/5)``, the paper's ``beta``; eq. 6 (``alpha = 1/4``) a group free of ``v``;
a constant dashpot (``alpha = 0``) ``b = (eta/m_eff) k^(-2/5) v^(-1/5)``: damping grows at *low*
velocity.

Contract for a new law
----------------------
A law is a frozen :class:`DampingLaw` registered with :func:`register`; nothing else changes. It
must provide:

``name``
    The registry key, as typed in the API (``damping=``), the CLI (``--damping``) and the dashboard.
``label``, ``reference``
    A human name, and the equation number of the paper or the documentation it implements.
``form``
    Its :class:`ReducedForm` (the exponent ``alpha`` of the overlap in the damping force). The form
    decides the integration (the substitution ``t = s^m`` that makes the first touch analytic), the
    small-damping limit, and which master table (if any) answers it.
``params``
    The :class:`Parameter` objects it reads, by their API names (``D``, ``eta0``, ``eps0``), each
    with its unit and valid range (checked by :meth:`DampingLaw.check`).
``coefficient(geom, values) -> K``
    The SI prefactor ``K`` of ``F_dis = K delta^alpha ddelta`` for a contact geometry
    (:class:`physics.geometry.ContactGeometry`) and the parameter values (a dict by name). ``K``
    must be a monomial in the material parameters, the size and the density: the Table II exponents
    are *measured* from it (:meth:`DampingLaw.exponents`), never typed in.

and may set ``gravity`` (the ball drop of :mod:`physics.gravity` is defined for it), ``cohesion``
(the JKR dissipations of :mod:`physics.cohesion` that pair with it, the first the default: ``own``,
its own force summed with the JKR force, is defined for every law of this form; empty if none is) and
``never_separates(values, criterion)`` (a parameter set for which the overlap never returns to zero).

The group, the SI force, the Table II exponents and ``pure_shift`` follow from these; the
integrator (:mod:`physics.integrate`), the tables (:mod:`physics.master`), :mod:`physics.scaling`,
the API and the CLI read them from here.

The registered laws: ``hkk`` (eq. 5), ``prescribed`` (eq. 6) and the normal damping models of
LAMMPS ``pair_style granular`` with ``hertz/material`` (``velocity``, ``mass_velocity``,
``viscoelastic``, ``tsuji``, ``coeff_restitution``), each mapped to LAMMPS's own coefficient.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
from scipy.special import beta as _beta_fn

from . import _validate as V
from .closed_forms import TAU_ELASTIC, X_MAX_ELASTIC
from .geometry import ContactGeometry

__all__ = ["Parameter", "ReducedForm", "DampingLaw", "FORMS", "LAWS", "register", "unregister", "get",
           "names", "force", "DEFAULT", "tsuji_alpha", "log_damping_coefficient", "PARAMETER_NAMES"]

#: The law the API, the CLI and the dashboard start from.
DEFAULT = "hkk"

#: Every parameter name a law may read (the API's keyword arguments for damping).
PARAMETER_NAMES = ("D", "eta0", "eps0")


@dataclass(frozen=True)
class Parameter:
    """A parameter of a damping law, in SI units, with its valid range ``lo <= value <= hi``.

    ``lo_open`` / ``hi_open`` exclude the end points.
    """

    name: str
    unit: str
    lo: float
    hi: float
    doc: str
    lo_open: bool = False
    hi_open: bool = False

    @property
    def range_text(self) -> str:
        lb = "(" if self.lo_open else "["
        rb = ")" if self.hi_open or self.hi == math.inf else "]"
        hi = "inf" if self.hi == math.inf else f"{self.hi:g}"
        return f"{lb}{self.lo:g}, {hi}{rb}"

    def check(self, value) -> float:
        """``value`` as a float, or ``ValueError`` naming the parameter, the value and the range."""
        unit = f" {self.unit}" if self.unit else ""
        try:
            x = float(value)
        except (TypeError, ValueError):
            x = float("nan")
        ok = math.isfinite(x) and (x > self.lo if self.lo_open else x >= self.lo) and (
            x < self.hi if (self.hi_open or self.hi == math.inf) else x <= self.hi)
        if not ok:
            raise ValueError(f"{self.name} = {value!r}{unit if value is not None else ''} is out of range; "
                             f"valid range: {self.range_text}{unit}")
        return x


@dataclass(frozen=True)
class ReducedForm:
    """The reduced problem ``x'' = -x^{3/2} - b x^alpha x'`` shared by every law with this ``alpha``.

    Attributes
    ----------
    name : str
        Key (``sqrt`` for ``alpha = 1/2``, ``quarter`` for 1/4, ``dashpot`` for 0).
    alpha : float
        Exponent of the overlap in the damping force, ``0 <= alpha < 3/2``.
    table : str or None
        Name of the master-table data file of this form (:mod:`physics.master`), or ``None``: the
        group of every law of this form is free of ``v`` (one integration answers every velocity) or
        the form is integrated directly.
    table_max : tuple of (criterion, group)
        Upper end of the tabulated group per criterion (the lower end is ``physics.master.BETA_MIN``,
        below which the small-damping limit :attr:`small_damping` takes over).
    direct_max : float
        Largest group integrated directly with the force criterion. Beyond it the first-touch phase is
        shorter than the adaptive solver's smallest step relative to the contact and the turning point
        is missed; the bound is at most a hundredth of the first group where that happened (see
        :data:`FORMS`).
    """

    name: str
    alpha: float
    table: str | None = None
    table_max: tuple[tuple[str, float], ...] = ()
    direct_max: float = math.inf

    def group_max(self, criterion: str) -> float:
        """The largest group of this form's master table for ``criterion`` (beyond it: direct)."""
        return dict(self.table_max)[criterion]

    @property
    def m(self) -> int:
        """The substitution ``t = s^m`` that makes the solution analytic at first touch.

        Near ``t = 0``, ``x ~ t``: the right-hand side holds ``t^(3/2)`` and ``t^alpha``, which are
        analytic in ``s`` when ``m (3/2)`` and ``m alpha`` are integers. ``m`` is the least such
        integer: 2 for ``alpha = 1/2`` and for the constant dashpot ``alpha = 0`` (only Hertz's
        ``x^(3/2)`` is singular there), 4 for ``alpha = 1/4``.
        """
        f = Fraction(self.alpha).limit_denominator(64)
        den = f.denominator
        return math.lcm(2, den)

    @property
    def linear_end(self) -> bool:
        """True if the force criterion, divided by ``x^alpha``, is linear in the state
        (``x + b x' = 0`` for ``alpha = 1/2``): the integrator can then carry it as a state variable."""
        return self.alpha == 0.5

    @property
    def small_damping(self) -> float:
        """``lim (1 - eps)/b`` as ``b -> 0``: the work of the damping force along the elastic path.

        With ``x'^2 = 1 - (4/5) x^(5/2)`` and ``x = x_m u^(2/5)``, ``x_m = (5/4)^(2/5)``:
        ``1 - eps ~ W = 2 b int_0^x_m x^alpha sqrt(1 - (4/5) x^(5/2)) dx
        = (4/5) b x_m^(1+alpha) B(2(1+alpha)/5, 3/2)`` (HKK: ``1.1534488581``).
        """
        a = self.alpha
        return 0.8 * X_MAX_ELASTIC ** (1.0 + a) * float(_beta_fn(2.0 * (1.0 + a) / 5.0, 1.5))

    def small_damping_exponent(self, criterion: str) -> float:
        """``p`` of the first correction in ``1 - eps = C1 b (1 + c b^p)`` as ``b -> 0``.

        The path's own correction is ``O(b)``. The force criterion also cuts the path where
        ``x^(3/2 - alpha) = b eps``, i.e. at ``x_end ~ b^(1/(3/2 - alpha))``, and the work not done
        below it is ``b x_end^(1 + alpha)``: relative order ``b^((1 + alpha)/(3/2 - alpha))``, which
        leads for the dashpot (``b^(2/3)``) and ties for eq. 6 (``b^1``); HKK's ``b^(3/2)`` follows.
        """
        if criterion == "overlap":
            return 1.0
        return min(1.0, (1.0 + self.alpha) / (1.5 - self.alpha))

    def kernel(self, x: float, p: float, a: float, b: float) -> tuple[float, float]:
        """The one scalar kernel every integrator calls: ``(a x^(3/2), b x^alpha p)``, the elastic and
        dissipative reduced forces per unit mass (``x`` clipped at 0; ``a = 1`` unscaled, ``q^(-5/2)``
        in the large-damping scaling of :mod:`physics.integrate`)."""
        xp = x if x > 0.0 else 0.0
        al = self.alpha
        if al == 0.5:
            r = math.sqrt(xp)
            return a * xp * r, b * r * p
        return a * xp * math.sqrt(xp), (b * p if al == 0.0 else b * xp**al * p)

    def force(self, x, p, b):
        """Reduced contact force per unit mass ``x^(3/2) + b x^alpha x'`` (repulsive positive): the
        kernel every integrator of this form evaluates (``x`` clipped at 0)."""
        xp = np.maximum(x, 0.0)
        return xp * np.sqrt(xp) + b * xp**self.alpha * p

    def dissipative(self, x, p, b):
        """Reduced dissipative force per unit mass ``b x^alpha x'``."""
        return b * np.maximum(x, 0.0) ** self.alpha * p


#: The reduced forms of the registered laws. ``direct_max``: DOP853 at rtol 1e-13 (physics.integrate)
#: first missed the turning point at b = 5.6e32 (sqrt, found by the fuzz test; 6.3e32 on the scan),
#: 1.0e27 (quarter) and 7.9e21 (dashpot) on a scan of 31 groups over the decades below those
#: (tests/physics/test_direct_bounds.py checks each bound).
FORMS: dict[str, ReducedForm] = {
    "sqrt": ReducedForm("sqrt", 0.5, table="master_tables", direct_max=1e30),
    "quarter": ReducedForm("quarter", 0.25, direct_max=1e25),
    # overlap: the dashpot holds the bodies above b = DASHPOT_CAPTURE, where eps -> 0 steeply; tabulated up
    # to b = 0.5 (eps = 0.357), where the quintic spline still keeps 1e-9; integrated beyond
    "dashpot": ReducedForm("dashpot", 0.0, table="dashpot_tables", table_max=(("force", 1e4), ("overlap", 0.5)),
                           direct_max=1e20),
}


#: Constant dashpot, criterion ``overlap``: above this group the overlap never returns to zero (the
#: near-zero Hertz stiffness ~ x^(1/2) is overdamped by any constant dashpot, so a slow approach never
#: crosses); measured by bisection in ``tests/physics/test_laws.py``.
DASHPOT_CAPTURE = 1.12799


def _never(values, criterion) -> bool:
    return False


@dataclass(frozen=True)
class DampingLaw:
    """One damping law: see the module docstring for what each field must provide."""

    name: str
    label: str
    reference: str
    form: ReducedForm
    params: tuple[Parameter, ...]
    coefficient: Callable[[ContactGeometry, dict], float]
    gravity: bool = False
    cohesion: tuple[str, ...] = ()
    never_separates: Callable[[dict, str], bool] = field(default=_never)
    doc: str = ""

    @property
    def alpha(self) -> float:
        return self.form.alpha

    @property
    def m(self) -> int:
        return self.form.m

    @property
    def param_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.params)

    def check(self, values: dict) -> dict:
        """The law's parameters from ``values`` (a dict by name), validated; ``ValueError`` if one is
        missing or out of range."""
        out = {}
        for p in self.params:
            val = values.get(p.name)
            if val is None:
                raise ValueError(f"{p.name} = None is not valid with damping = {self.name!r}; "
                                 f"valid range: {p.range_text}{' ' + p.unit if p.unit else ''}")
            out[p.name] = p.check(val)
        return out

    def group(self, geom: ContactGeometry, values: dict, v):
        """The dimensionless group ``b = (K/m_eff) k^(-2(1+alpha)/5) v^((4 alpha - 1)/5)`` [-]."""
        v = np.asarray(v, dtype=float)
        a = self.alpha
        K = self.coefficient(geom, values)
        return K / geom.m_eff * geom.k ** (-0.4 * (1.0 + a)) * v ** (0.2 * (4.0 * a - 1.0))

    def force(self, geom: ContactGeometry, values: dict, delta, ddelta):
        """The SI force [N] of this law, Hertz plus damping (see :func:`force`)."""
        return force(delta, ddelta, geom, self.alpha, self.coefficient(geom, values))

    @property
    def v_exponent(self) -> float:
        """Exponent of ``v`` in the group: ``(4 alpha - 1)/5``."""
        return 0.2 * (4.0 * self.alpha - 1.0)

    @property
    def pure_shift(self) -> bool:
        """True if a change of material, size or damping parameter moves the eps(v) and tau(v)
        curves by a pure shift along ``v`` (and ``tau`` vertically): the group depends on ``v``.
        A law whose group is free of ``v`` has a flat eps(v); a change of its parameter moves the
        level, which no shift reproduces, so such curves are recomputed."""
        return self.v_exponent != 0.0

    def exponents(self) -> dict[str, float]:
        """Exponents of the group in ``E``, each law parameter, ``d``, ``rho`` and ``v``, measured from
        :meth:`group` (exact for a monomial: ``ln(b(2 P)/b(P)) / ln 2``).

        These are Table II's: a parameter ``P -> a P`` moves eps(v) along ``v`` by
        ``a^(-e_P / e_v)`` (see :mod:`physics.scaling`).
        """
        from .geometry import target_geometry

        base = {"E": 6e9, "nu": 0.3, "rho": 1560.0, "d": 1e-3}
        vals = {p.name: (0.5 if p.name == "eps0" else 1.0) for p in self.params}

        def b(mat, vv, v=1.0):
            g = target_geometry("plane", **mat)
            return float(self.group(g, vv, v))

        ref = b(base, vals)
        out = {}
        for name in ("E", "d", "rho"):
            out[name] = math.log(b({**base, name: 2.0 * base[name]}, vals) / ref) / math.log(2.0)
        for p in self.params:
            if p.name == "eps0":
                continue  # not a power law: eps0 sets the level of a flat curve
            out[p.name] = math.log(b(base, {**vals, p.name: 2.0}) / ref) / math.log(2.0)
        out["v"] = math.log(b(base, vals, 2.0) / ref) / math.log(2.0)
        return {k: (0.0 if abs(x) < 1e-12 else round(x, 12)) for k, x in out.items()}


LAWS: dict[str, DampingLaw] = {}


def register(law: DampingLaw) -> DampingLaw:
    """Add ``law`` to :data:`LAWS` (replacing one of the same name) and return it.

    A form with a master table registers its data file too (:data:`physics.data.REGISTRY`), so
    ``python -m physics tables`` verifies and rebuilds it.
    """
    from . import data

    if not isinstance(law, DampingLaw):
        raise TypeError("register() takes a DampingLaw")
    known = FORMS.get(law.form.name)
    if known is not None and known != law.form:
        raise ValueError(f"form {law.form.name!r} of law {law.name!r} differs from the registered form of that name")
    FORMS[law.form.name] = law.form
    if law.form.table is not None and law.form.table not in data.REGISTRY:
        data.REGISTRY[law.form.table] = "physics.master:form_spec"
    for p in law.params:
        if p.name not in PARAMETER_NAMES:
            raise ValueError(f"parameter {p.name!r} of law {law.name!r} is not an API name; valid: "
                             f"{', '.join(PARAMETER_NAMES)}")
    LAWS[law.name] = law
    return law


def unregister(name: str) -> None:
    """Remove a law, and its form and table if no other law uses them (tests register toy laws)."""
    from . import data

    law = LAWS.pop(name, None)
    if law is None or any(lw.form.name == law.form.name for lw in LAWS.values()):
        return
    FORMS.pop(law.form.name, None)
    if law.form.table is not None and data.REGISTRY.get(law.form.table) == "physics.master:form_spec":
        data.REGISTRY.pop(law.form.table)


def get(name: str) -> DampingLaw:
    """The registered law ``name``; ``ValueError`` listing the valid names otherwise."""
    V.choice("damping", name, LAWS)
    return LAWS[name]


def names() -> tuple[str, ...]:
    """The registered laws' names, in registration order."""
    return tuple(LAWS)


def force(delta, ddelta, geom: ContactGeometry, alpha: float, K: float):
    """Hertz plus damping, ``(4/3) E_eff sqrt(r_eff) delta^(3/2) + K delta^alpha ddelta`` [N].

    Parameters
    ----------
    delta, ddelta : array_like
        Overlap [m] (zero force where ``delta <= 0``) and its rate [m/s] (positive on approach).
    geom : ContactGeometry
    alpha : float
        Overlap exponent of the damping force.
    K : float
        Damping prefactor [kg m^-alpha s^-1].
    """
    from .forces import hertz

    x = np.maximum(np.asarray(delta, dtype=float), 0.0)
    dis = np.where(x > 0.0, K * x**alpha * np.asarray(ddelta, dtype=float), 0.0)
    return hertz(x, geom.E_eff, geom.r_eff) + dis


# ---------------------------------------------------------------- the laws

def log_damping_coefficient(eps0):
    """``-2 ln(eps0) / sqrt(ln^2 eps0 + pi^2)`` [-]: eq. 6's prefactor (2 at ``eps0 = 0``)."""
    from .forces import prescribed_damping_coefficient

    return prescribed_damping_coefficient(eps0)


#: Tsuji, Tanaka & Ishida (1992) as fitted by Marshall (2009, eq. 53): the Hertzian damping ratio
#: ``alpha(e)`` for a restitution coefficient ``e``, the polynomial LAMMPS evaluates.
_TSUJI_POLY = (1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218)


def tsuji_alpha(eps0) -> float:
    """Tsuji's ``alpha(e) = 1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3 + 27.467 e^4 - 18.022 e^5
    + 4.8218 e^6`` [-] (Marshall 2009, eq. 53), as used by LAMMPS's ``tsuji`` damping."""
    e = float(eps0)
    return float(sum(c * e**i for i, c in enumerate(_TSUJI_POLY)))


def _hertz_root(geom: ContactGeometry) -> float:
    # sqrt(m_eff (4/3) E_eff sqrt(r_eff)): LAMMPS's sqrt(m_eff F_ne / delta) without delta^(1/4).
    return math.sqrt(geom.m_eff * 4.0 / 3.0 * geom.E_eff * math.sqrt(geom.r_eff))


_D = Parameter("D", "Pa s", 0.0, math.inf, "Kuwabara-Kono damping constant of eq. 5 (a viscosity)")
_EPS0 = Parameter("eps0", "", 0.0, 1.0, "the restitution coefficient the law is built for")
_EPS0_POS = Parameter("eps0", "", 0.0, 1.0, "the restitution coefficient the law is built for", lo_open=True)


def _critical_eq6(values, criterion) -> bool:
    # eq. 6 at eps0 = 0 is the critically damped spring: its overlap never returns to zero.
    return criterion == "overlap" and values["eps0"] == 0.0



#: Factor on Tsuji's alpha(e): 1 in the LAMMPS release this law is checked against (2025.7.22, ``alpha sqrt(m_eff k_n)``;
#: later development sources multiply by sqrt 2 for Tsuji's particle-mass convention). Measured in the LAMMPS tests.
TSUJI_MASS_FACTOR = 1.0

for _law in (
    DampingLaw(
        "hkk", "HKK (Kuwabara-Kono)", "eq. 5", FORMS["sqrt"], (_D,),
        lambda g, p: p["D"] * math.sqrt(g.r_eff),
        gravity=True, cohesion=("eq10", "eq16", "own"),
        doc="F_dis = D sqrt(r_eff delta) ddelta",
    ),
    DampingLaw(
        "prescribed", "prescribed eps (eq. 6)", "eq. 6", FORMS["quarter"], (_EPS0,),
        lambda g, p: float(log_damping_coefficient(p["eps0"])) * math.sqrt(5.0 / 3.0)
        * math.sqrt(g.E_eff * g.m_eff * math.sqrt(g.r_eff)),
        cohesion=("own", "critical"), never_separates=_critical_eq6,
        gravity=True,
        doc="F_dis = C(eps0) sqrt(5/3) sqrt(E_eff m_eff sqrt(r_eff delta)) ddelta",
    ),
    DampingLaw(
        "velocity", "LAMMPS velocity (constant eta)", "LAMMPS pair_style granular, damping velocity",
        FORMS["dashpot"], (Parameter("eta0", "kg/s", 0.0, math.inf, "the constant damping coefficient eta_n0"),),
        lambda g, p: p["eta0"],
        gravity=True, cohesion=("own",),
        doc="F_dis = eta0 ddelta",
    ),
    DampingLaw(
        "mass_velocity", "LAMMPS mass_velocity (eta = eta0 m_eff)",
        "LAMMPS pair_style granular, damping mass_velocity", FORMS["dashpot"],
        (Parameter("eta0", "1/s", 0.0, math.inf, "eta_n0: damping per unit effective mass"),),
        lambda g, p: p["eta0"] * g.m_eff,
        gravity=True, cohesion=("own",),
        doc="F_dis = eta0 m_eff ddelta",
    ),
    DampingLaw(
        "viscoelastic", "LAMMPS viscoelastic (eta = eta0 m_eff a)",
        "LAMMPS pair_style granular, damping viscoelastic (HKK with D = eta0 m_eff)", FORMS["sqrt"],
        (Parameter("eta0", "1/(m s)", 0.0, math.inf, "eta_n0: damping per unit effective mass and contact radius"),),
        lambda g, p: p["eta0"] * g.m_eff * math.sqrt(g.r_eff), gravity=True, cohesion=("own",),
        doc="F_dis = eta0 m_eff sqrt(r_eff delta) ddelta",
    ),
    DampingLaw(
        "tsuji", "LAMMPS tsuji (eta from eps0 by Tsuji's fit)", "LAMMPS pair_style granular, damping tsuji",
        FORMS["quarter"], (_EPS0,),
        lambda g, p: TSUJI_MASS_FACTOR * tsuji_alpha(p["eps0"]) * _hertz_root(g),
        gravity=True, cohesion=("own",),
        doc="F_dis = alpha(eps0) sqrt(m_eff (4/3) E_eff sqrt(r_eff delta)) ddelta",
    ),
    DampingLaw(
        "coeff_restitution", "LAMMPS coeff_restitution (eq. 6's log form)",
        "LAMMPS pair_style granular, damping coeff_restitution", FORMS["quarter"], (_EPS0_POS,),
        # LAMMPS: sqrt(3/2) 2 sqrt(5/6) (-ln e)/sqrt(pi^2 + ln^2 e) sqrt(m_eff (4/3) E_eff a): the
        # constants multiply to sqrt(5/3) times eq. 6's C(e), so this is eq. 6 exactly.
        lambda g, p: math.sqrt(1.5) * 2.0 * math.sqrt(5.0 / 6.0) * float(log_damping_coefficient(p["eps0"]))
        / 2.0 * _hertz_root(g),
        gravity=True, cohesion=("own",),
        doc="F_dis = sqrt(3/2) 2 sqrt(5/6) (-ln eps0)/sqrt(pi^2 + ln^2 eps0) sqrt(m_eff (4/3) E_eff sqrt(r_eff delta)) ddelta",
    ),
):
    register(_law)
del _law
