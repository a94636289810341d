"""The paper, number by number: every quantitative claim recomputed by the project.

Each claim is a small function that computes the project's value **with the parameters the paper
states** (MCC: ``E = 6 GPa``, ``nu = 0.3``, ``rho = 1560 kg/m^3``, ``D = 12000 Pa s``; Secs. II, IV A),
sets it beside the printed value and judges it:

``reproduced``
    the project's value agrees with the printed one within the printed precision (half a unit in
    the last printed digit, unless the claim states another tolerance);
``differs-explained``
    it does not, but a named alternative reading, *computed live* in the same function (a
    convention, a factor, a typo), gives the printed value; the note shows that computation;
``differs-unexplained``
    neither.

The status is never typed in: :func:`_judge` derives it from the numbers. The model is never
changed to hit a number; alternatives appear only in the notes. The recurring alternative is the
damping ``pi D`` (``D_EQ9 = pi * 12000 Pa s``): the transcribed eq. 9 has no ``pi`` in its damping
term, while eq. 7 divided by ``m g / d`` has one, so a code built on eq. 9 damps ``pi`` times harder
than eq. 5 with the printed ``D`` (``assets/findings-sec4.md``).

Run time is kept small (cached master curves, :mod:`physics.master`; a few gravity drops and one
cohesive threshold): ``python -m physics reproduce`` takes a few seconds. The report for people is
``assets/reproduction.md``, written by ``python -m physics reproduce --write``.
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np

__all__ = [
    "STATUSES",
    "PAPER_D",
    "D_EQ9",
    "MCC",
    "Row",
    "CLAIMS",
    "claim_names",
    "run",
    "to_markdown",
    "to_json_rows",
    "printed_tolerance",
]

STATUSES = ("reproduced", "differs-explained", "differs-unexplained")
#: The paper's damping constant (Sec. IV A), used for every "project" value.
PAPER_D = 12000.0
#: The damping that eq. 9 as transcribed (no ``pi`` in its damping term) implies in eq. 5 terms.
D_EQ9 = math.pi * PAPER_D
#: The paper's MCC elastic constants and density (Secs. II, III).
MCC = dict(E=6e9, nu=0.3, rho=1560.0)
#: Tablet face curvature radius [m] and tablet mass [kg] (Sec. II).
TABLET_R = 5.26e-3
TABLET_MASS = 500e-6
#: Impact velocity of the 1 m drop as printed (Sec. IV A, Fig. 4) [m/s].
V_DROP = 4.43



def printed_tolerance(text: str) -> float:
    """Half a unit in the last printed digit of ``text`` (``"0.612"`` -> 5e-4, ``"1.8e-6"`` -> 5e-8).

    Integers count their trailing zeros as not significant (``"650"`` -> 5).
    """
    t = text.strip().replace("\u2212", "-")
    m = re.fullmatch(r"[-+]?(\d*)(?:\.(\d+))?(?:[eE]([-+]?\d+))?", t)
    if not m:
        raise ValueError(f"text = {text!r} is not a printed number")
    intpart, frac, exp = m.group(1), m.group(2), int(m.group(3) or 0)
    if frac:
        unit = 10.0 ** (-len(frac))
    else:
        stripped = intpart.rstrip("0")
        unit = 10.0 ** (len(intpart) - len(stripped)) if stripped else 1.0
    return 0.5 * unit * 10.0**exp


@dataclass(frozen=True)
class Row:
    """One claim of the paper and its reproduction.

    Attributes
    ----------
    name : str
        Short identifier (stable; used by the tests).
    claim : str
        What the paper says.
    source : str
        Section, figure or table, and equation.
    paper : float or str
        The printed value (a number where the paper prints one).
    project : float or str
        The project's value with the parameters the paper states.
    status : str
        One of :data:`STATUSES`, derived by :func:`_judge`.
    note : str
        How the value was computed; for a difference, the investigation and its evidence.
    tolerance : float
        The agreement window used for ``reproduced`` (absolute, in the claim's unit).
    paper_text : str
        The printed value as it appears in the paper.
    unit : str
        Unit of ``paper`` and ``project`` ("" for pure numbers).
    """

    name: str
    claim: str
    source: str
    paper: float | str
    project: float | str
    status: str
    note: str
    tolerance: float
    paper_text: str
    unit: str = ""

    def __post_init__(self):
        if self.status not in STATUSES:
            raise ValueError(f"status = {self.status!r} is not valid; valid values: {', '.join(STATUSES)}")

    @property
    def difference(self) -> float | None:
        """``project - paper`` where both are numbers, else ``None``."""
        if isinstance(self.paper, (int, float)) and isinstance(self.project, (int, float)):
            return float(self.project) - float(self.paper)
        return None

    def to_dict(self) -> dict:
        """The ``--json`` object: ``claim, source, paper, project, status, note``."""
        d = asdict(self)
        return {k: d[k] for k in ("claim", "source", "paper", "project", "status", "note")}


def _judge(paper: float, project: float, tol: float, alternatives=()) -> tuple[str, str]:
    """Status and a sentence on the alternatives, from numbers only.

    ``alternatives`` is a sequence of ``(value, description)``: a reading other than the stated
    parameters, computed by the caller. The first one inside ``tol`` of the printed value explains
    the difference.
    """
    if abs(project - paper) <= tol:
        return "reproduced", ""
    tried = []
    for value, desc in alternatives:
        if abs(value - paper) <= tol:
            return "differs-explained", f"{desc} gives {_fmt(value)}, the printed value."
        tried.append(f"{desc} gives {_fmt(value)}")
    return "differs-unexplained", ("; ".join(tried) + ": none gives the printed value.") if tried else ""


#: A difference below this is floating-point rounding: its digits change with the CPU's vector
#: instructions and the builds of NumPy and SciPy, so the report gives the bound, not the digits.
ROUNDING = 1e-12


def _dev(x: float, spec: str = ".1e", equals: str = "") -> str:
    """A difference as the report prints it: ``equals`` and ``x`` in ``spec``, or ``< 1e-12`` at
    rounding level."""
    return f"< {ROUNDING:.0e}" if abs(x) < ROUNDING else equals + format(x, spec)


def _fmt(x, digits: int = 4) -> str:
    if isinstance(x, str):
        return x
    x = float(x)
    if x == 0.0 or not math.isfinite(x):
        return f"{x:g}"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def _row(name, claim, source, paper_text, project, note, *, paper=None, tol=None, alternatives=(),
         unit="", status=None, explanation="") -> Row:
    paper_v = float(paper_text) if paper is None else paper
    tol = printed_tolerance(paper_text) if tol is None else tol
    if status is None:
        status, why = _judge(paper_v, project, tol, alternatives)
    else:
        why = explanation
    full = note if not why else f"{note} {why}"
    return Row(name=name, claim=claim, source=source, paper=paper_v, project=project, status=status,
               note=full.strip(), tolerance=tol, paper_text=paper_text, unit=unit)


# --- helpers -----------------------------------------------------------------------------------

def _eps(v, *, target, d, D, criterion="force", rho=None):
    from .api import restitution

    kw = dict(MCC)
    if rho is not None:
        kw["rho"] = rho
    return float(np.asarray(restitution([v], target=target, d=d, D=D, criterion=criterion, **kw))[0])


def _collision(target="free-sphere", d=1e-4, **changes):
    from .api import Collision, Material

    mat = dict(MCC, D=PAPER_D)
    mat.update({k: v for k, v in changes.items() if k in mat})
    return Collision(Material(**mat), d=changes.get("d", d), target=target)


def _local_slope(criterion: str, beta: float, field: int = 0, h: float = 1e-3) -> float:
    """``d ln q / d ln v`` of a master-curve field at ``beta`` (``beta ~ v^(1/5)``), central difference."""
    from . import master

    lo = master.lookup(beta * math.exp(-h), criterion)[field]
    hi = master.lookup(beta * math.exp(h), criterion)[field]
    return float((math.log(hi) - math.log(lo)) / (2.0 * h) / 5.0)


def _sphere_d():
    return 2.0 * TABLET_R


# --- Sec. III A: eqs. 3, 4, Table I --------------------------------------------------------------

def eq3_factor():
    from .closed_forms import delta_max_elastic
    from .geometry import target_geometry

    kw = dict(MCC, d=1e-4)
    ratio = float(delta_max_elastic(target_geometry("fixed-sphere", **kw), 1.0)
                  / delta_max_elastic(target_geometry("free-sphere", **kw), 1.0))
    from .integrate import solve_reduced

    return _row("eq3-factor", "Max. deformation of two identical elastic spheres grows by 2^(2/5) if one is fixed",
                "Sec. III A, eq. 3", "1.32", ratio,
                f"delta_max(fixed sphere A) / delta_max(free sphere C) from eq. 3 = {ratio:.6f} "
                f"(2^(2/5) = {2 ** 0.4:.6f}); the reduced elastic solve gives x_max = "
                f"{solve_reduced(0.0).x_max:.10f} = (5/4)^(2/5).")


def eq4_constant():
    from .closed_forms import TAU_ELASTIC
    from .integrate import solve_reduced

    tau = solve_reduced(0.0).tau
    return _row("eq4-constant", "Constant of the elastic collision time", "Sec. III A, eq. 4", "3.218", tau,
                f"Elastic collision integrated (DOP853, rtol 1e-13) in the units L = (v^2/k)^(2/5), T = L/v: "
                f"tau/T = {tau:.10f}; closed form (4/5)(5/4)^(2/5) sqrt(pi) Gamma(2/5)/Gamma(9/10) = "
                f"{TAU_ELASTIC:.10f}.")


def _eq4_coefficient(target: str) -> float:
    """``tau_elastic / ([pi rho (1-nu^2)/(2E)]^(2/5) d v^(-1/5))`` for ``target``: eq. 4's constant."""
    from .closed_forms import collision_time_elastic
    from .geometry import target_geometry

    d, v = 1e-4, 1.0
    tau = float(collision_time_elastic(target_geometry(target, d=d, **MCC), v))
    E, nu, rho = MCC["E"], MCC["nu"], MCC["rho"]
    return tau / ((math.pi * rho * (1 - nu**2) / (2 * E)) ** 0.4 * d * v**-0.2)


def eq4_bracket():
    c_free = _eq4_coefficient("free-sphere")
    c_fixed = _eq4_coefficient("fixed-sphere")
    return _row("eq4-bracket", "Eq. 4 (bracket 2E) is the collision time of two identical (free) elastic spheres",
                "Sec. III A, eq. 4", "3.218", c_free,
                f"The elastic time of two free spheres (type C) written in eq. 4's form has constant "
                f"{c_free:.4f} = 3.218 x 2^(-2/5): with 2E in the bracket the printed formula is "
                f"2^(2/5) = 1.32 too long for free spheres (their bracket holds 4E).",
                alternatives=[(c_fixed, "A sphere hitting a fixed sphere (type A, m_eff = m)")])


_TABLE_I = {  # the printed rows: m_eff/m, d/r_eff, E*/E, D*/D
    "fixed-sphere": ("m", "d/4", "2E", "3D", 1.0, 4.0, 2.0, 3.0),
    "plane": ("m", "d/2", "2\u221a2E", "3\u221a2D", 1.0, 2.0, 2 * math.sqrt(2), 3 * math.sqrt(2)),
    "free-sphere": ("m/2", "d/4", "4E", "6D", 0.5, 4.0, 4.0, 6.0),
    "free-cylinder": ("m/2", "d/2", "4\u221a2E", "6\u221a2D", 0.5, 2.0, 4 * math.sqrt(2), 6 * math.sqrt(2)),
}


def _table_i(target: str):
    from .geometry import TARGETS, reduced_coefficients, sphere_mass, target_geometry

    def f():
        E, nu, rho, d, D = MCC["E"], MCC["nu"], MCC["rho"], 1e-4, PAPER_D
        g = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
        Es, Ds = reduced_coefficients(target, E=E, nu=nu, rho=rho, d=d, D=D)
        m = sphere_mass(d, rho)
        got = (g.m_eff / m, d / g.r_eff, Es / E, Ds / D)
        pm, pr, pe, pd, *want = _TABLE_I[target]
        dev = max(abs(a / b - 1.0) for a, b in zip(got, want))
        letter = TARGETS[target].letter
        text = (f"m_eff = {got[0]:.4g} m, r_eff = d/{got[1]:.4g}, E* = {got[2]:.6g} E, D* = {got[3]:.6g} D")
        return _row(f"table1-{letter}", f"Table I, type {letter} ({TARGETS[target].label}): "
                    f"m_eff = {pm}, r_eff = {pr}, E* = {pe}, D* = {pd}", f"Table I, eq. 9", f"{pm}, {pr}, {pe}, {pd}",
                    text, f"Derived from the pair geometry (physics.geometry.pair) and eq. 7 matched to eq. 9 "
                    f"term by term (physics.geometry.reduced_coefficients); largest relative deviation "
                    f"from the printed row {_dev(dev)}.", paper=f"{pm}, {pr}, {pe}, {pd}", tol=0.0,
                    status="reproduced" if dev < 1e-12 else "differs-unexplained")

    f.__name__ = f"table1_{target.replace('-', '_')}"
    return f


# --- Sec. III D: Table II, left shift by 2, Fig. 3's E x 10 ------------------------------------

_TABLE_II = {  # parameter: (printed eps shift exponent of alpha, printed tau vertical exponent, text)
    "E": (3, -1, "right by \u03b1^3; down by \u03b1 and right by \u03b1^3", "Elasticity, E*"),
    "D": (-5, 1, "left by \u03b1^5; up by \u03b1 and left by \u03b1^5", "Damping, D*"),
    "d": (5, 0, "right by \u03b1^5; right by \u03b1^5", "Diameter, d"),
    "rho": (2, 0, "right by \u03b1^2; right by \u03b1^2", "Density, rho"),
}


def _shift_words(ps: float, pu: float) -> str:
    def h(p):
        return f"{'right' if p > 0 else 'left'} by \u03b1^{abs(p):.6f}"

    tau = ([f"{'down' if pu < 0 else 'up'} by \u03b1^{abs(pu):.6f}"] if abs(pu) > 1e-9 else []) + [h(ps)]
    return f"{h(ps)}; {' and '.join(tau)}"


def _table_ii(param: str):
    def f():
        from dataclasses import replace

        from . import api
        from .scaling import shift

        alpha = 10.0
        base = _collision()
        if param == "d":
            new = replace(base, d=alpha * base.d)
        else:
            new = replace(base, material=replace(base.material, **{param: alpha * getattr(base.material, param)}))
        cs = shift(base, new)
        ps, pu = math.log(cs.v_factor) / math.log(alpha), math.log(cs.tau_factor) / math.log(alpha)
        want_s, want_u, text, label = _TABLE_II[param]
        dev = max(abs(ps - want_s), abs(pu - want_u))
        # the shift is exact: check it on the curves themselves (cached master table)
        v = np.logspace(-3, 2, 11)
        kw = lambda c: dict(target=c.target, E=c.material.E, nu=c.material.nu, rho=c.material.rho,  # noqa: E731
                            d=c.d, D=c.material.D)
        r_new = api.collide(v, **kw(new))
        r_old = api.collide(v / cs.v_factor, **kw(base))
        de = float(np.max(np.abs(r_new.eps - r_old.eps)))
        dt = float(np.max(np.abs(r_new.tau / (cs.tau_factor * r_old.tau) - 1.0)))
        return _row(f"table2-{param}", f"Table II, {label} x \u03b1: shifts of eps(v); tau(v)", "Sec. III D, Table II",
                    text, _shift_words(ps, pu),
                    f"physics.scaling.shift with \u03b1 = 10 (s = (c k'^(3/5)/(c' k^(3/5)))^5, u = (k/k')^(2/5) s^(-1/5)); "
                    f"on the curves (10 velocities, 1e-3..1e2 m/s): "
                    f"max |eps'(v) - eps(v/s)| {_dev(de, equals='= ')}, "
                    f"max |tau'(v)/(u tau(v/s)) - 1| {_dev(dt, equals='= ')}.", paper=text, tol=0.0,
                    status="reproduced" if dev < 1e-9 and de < 1e-8 and dt < 1e-8 else "differs-unexplained")

    f.__name__ = f"table2_{param}"
    return f


def fig3_stiffer():
    from dataclasses import replace

    from . import api
    from .scaling import shift

    base = _collision()
    new = replace(base, material=replace(base.material, E=10 * base.material.E))
    cs = shift(base, new)
    v = np.logspace(-2, 2, 9)
    r1 = api.collide(v, target="free-sphere", d=1e-4, D=PAPER_D, **dict(MCC, E=10 * MCC["E"]))
    r0 = api.collide(v / cs.v_factor, target="free-sphere", d=1e-4, D=PAPER_D, **MCC)
    dev = float(np.max(np.abs(r1.tau / (cs.tau_factor * r0.tau) - 1.0)))
    ok = abs(cs.v_factor / 1000 - 1) < 1e-12 and abs(cs.tau_factor * 10 - 1) < 1e-12 and dev < 1e-8
    return _row("fig3-E10", "Collision time of a 10x stiffer material: tau(v) down by 10 and right by 1000",
                "Sec. III D, Fig. 3, Table II", "down by 10, right by 1000",
                f"down by {1 / cs.tau_factor:.6g}, right by {cs.v_factor:.6g}",
                f"physics.scaling.shift; the curve computed directly with E = 60 GPa equals the shifted "
                f"MCC curve to {_dev(dev)} (relative).", paper="down by 10, right by 1000", tol=0.0,
                status="reproduced" if ok else "differs-unexplained")


def left_shift_two():
    from dataclasses import replace

    from .scaling import shift

    base = _collision(target="plane", d=_sphere_d())
    cs = shift(base, replace(base, target="free-sphere"))
    v = np.logspace(-1, 1.5, 6)
    dev = max(abs(_eps(x, target="free-sphere", d=_sphere_d(), D=PAPER_D)
                  - _eps(x / cs.v_factor, target="plane", d=_sphere_d(), D=PAPER_D)) for x in v)
    return _row("left-shift-2", "Ball drop (B) to free spheres (C): eps(v) and tau(v) shift left by \u03b1^(5-3) = 2",
                "Sec. III D, Tables I-II", "2", 1.0 / cs.v_factor,
                f"physics.scaling.shift(plane -> free sphere): E* and D* both x sqrt(2) (Table I), "
                f"s = 2^(3/2) 2^(-5/2); eps_C(v) = eps_B(2v) to {_dev(dev)}.", tol=1e-9)


# --- Sec. III C: Fig. 1, Fig. 2 slopes, Fig. 3 asymptote -----------------------------------------

def fig1_end():
    from .experiment import beta_of_eps
    from .integrate import solve_reduced

    b = beta_of_eps(0.5)
    rf = solve_reduced(b, criterion="force")
    ro = solve_reduced(b, criterion="overlap")
    t = rf.tau / ro.tau
    return _row("fig1-end", "Eps = 0.5 collision: the total force changes sign (end of contact) at t* = 0.80",
                "Sec. III C, Fig. 1", "0.80", t,
                f"beta = {b:.6f} gives eps = 0.5 with the force criterion; the total force vanishes at "
                f"{rf.tau:.4f} T and the overlap returns to zero at {ro.tau:.4f} T (eps = {ro.eps:.4f} if the "
                f"contact is kept until then): Fig. 1's time axis is normalised by that overlap-criterion "
                f"duration (its maximum time), t* = {t:.4f}. Normalised by the force-criterion duration it "
                f"would be 1; by the elastic time, {rf.tau / 3.2180654597:.3f}.")


def _v_of_beta_fig2(beta: float) -> float:
    from .reduced import beta as beta_fn

    col = _collision()
    return (beta / float(beta_fn(col.geometry, PAPER_D, 1.0))) ** 5


def fig2_force_slope():
    from scipy.optimize import brentq

    s_inf = _local_slope("force", 1e6)
    b331 = math.exp(brentq(lambda u: _local_slope("force", math.exp(u)) + 0.331, math.log(3.0), math.log(1e3)))
    s100 = _local_slope("force", 1e2)
    return _row("fig2-force-slope", "Asymptotic gradient of eps(v), total-force criterion (printed in Fig. 2)",
                "Sec. III C, Fig. 2", "-1/3", s_inf, paper=-1.0 / 3.0, tol=1e-6 / 3.0,
                note=(f"Local gradient d ln eps/d ln v of the master curve at beta = 1e6: {s_inf:.9f} (1 ppm "
                      f"window). Exact: eps -> (3/2)^(2/3) beta^(-5/3) and beta ~ v^(1/5), so -1/3. The "
                      f"approach is slow: {s100:.4f} at beta = 100, and the local gradient is -0.331 at "
                      f"beta = {b331:.1f}, i.e. v = {_v_of_beta_fig2(b331):.3g} m/s for Fig. 2's 100 um "
                      f"spheres. Reading of '(cf. -0.331 instead of -1/3 in Ref. [14])': Ref. [14] has -0.331 "
                      f"where the exact value is -1/3, as a gradient fitted where eps(v) still bends gives; "
                      f"the paper's own gradient, verified to 1 ppm, is -1/3 (the other reading, the paper "
                      f"printing -0.331, contradicts both its 1 ppm claim and the closed form)."))


def fig2_overlap_slope():
    s = _local_slope("overlap", 1e3)
    return _row("fig2-overlap-slope", "Asymptotic gradient of eps(v), overlap (delta = 0) criterion (Fig. 2)",
                "Sec. III C, Fig. 2", "-1", s, tol=1e-6,
                note=(f"Local gradient at beta = 1e3 (end of the tabulated range): {s:.12f}. Exact: with the "
                      f"contact held until delta = 0, eps -> C beta^(-5), i.e. v^(-1)."))


def fig3_slope():
    s = _local_slope("force", 1e-6, field=2) - 0.2
    return _row("fig3-slope", "Collision time at low v: gradient -1/5 (elastic asymptote, eq. 4)",
                "Sec. III C, Fig. 3, eq. 4", "-1/5", s, paper=-0.2, tol=1e-6,
                note=f"d ln tau/d ln v = -1/5 + (1/5) d ln tau*/d ln beta at beta = 1e-6: {s:.9f}.")


def fig3_asymptote():
    from . import api
    from .closed_forms import collision_time_eq4
    from .reduced import beta as beta_fn

    def ratio(target):
        col = _collision(target=target)
        v = (1e-7 / float(beta_fn(col.geometry, PAPER_D, 1.0))) ** 5  # beta = 1e-7: elastic to 1e-7
        kw = dict(d=1e-4, D=PAPER_D, **MCC)
        return float(api.collision_time([v], target=target, **kw)[0] / collision_time_eq4(v, d=1e-4, **MCC))

    r, r_a = ratio("free-sphere"), ratio("fixed-sphere")
    return _row("fig3-asymptote", "At low v, tau(v) of the two free 100 um spheres tends to eq. 4",
                "Sec. III C, Fig. 3, eq. 4", "1", r,
                f"tau / eq. 4 as printed at beta = 1e-7 = {r:.6f} = 2^(-2/5): the printed bracket (2E) is "
                f"the fixed-sphere case; for Fig. 3's free spheres it holds 4E (the curve's shape and "
                f"gradient are unaffected).", tol=0.005,
                alternatives=[(r_a, "The same ratio for a fixed target sphere (type A)")])


# --- Sec. IV A: tablet, 4.43 m/s, 0.612, 0.574, type D, A ---------------------------------------

def tablet_mass():
    from .geometry import sphere_mass

    m = sphere_mass(_sphere_d(), MCC["rho"]) * 1e6
    return _row("sphere-mass", "MCC sphere with the tablet's curvature (R = 5.26 mm): m = 4/3 pi R^3 rho = 951 mg",
                "Sec. IV A", "951", m, "physics.geometry.sphere_mass(2R, rho).", unit="mg")


def tablet_shift():
    from dataclasses import replace

    from .experiment import tablet_correction
    from .scaling import shift

    tc = tablet_correction(R=TABLET_R, m_tablet=TABLET_MASS, rho=MCC["rho"])
    base = _collision(target="plane", d=_sphere_d())
    s = shift(replace(base, material=replace(base.material, rho=tc.rho_eff)), base).v_factor
    return _row("density-shift", "Tablet to sphere of the same curvature: eps(v) right by (951/500)^2 = 3.62",
                "Sec. IV A, Fig. 4, Table II", "3.62", tc.v_shift,
                f"The tablet is a sphere of density rho_eff = {tc.rho_eff:.1f} kg/m^3 (mass ratio "
                f"{tc.mass_ratio:.4f}); Table II's density row (physics.scaling.shift) gives {s:.4f}.")


def drop_velocity():
    from .gravity import STANDARD_GRAVITY

    v = math.sqrt(2 * STANDARD_GRAVITY * 1.0)
    return _row("v-drop", "Impact velocity of a 1 m drop, v = sqrt(2 g H)", "Sec. IV A, Fig. 4", "4.43", v,
                "g = 9.80665 m/s^2.", unit="m/s")


def _D_for(eps_target: float, *, v: float, target: str, d: float) -> float:
    from scipy.optimize import brentq

    return math.exp(brentq(lambda u: math.log(_eps(v, target=target, d=d, D=math.exp(u)) / eps_target),
                           math.log(100.0), math.log(1e7), xtol=1e-12))


def eps_sphere_plane():
    d = _sphere_d()
    e = _eps(V_DROP, target="plane", d=d, D=PAPER_D)
    e_pi = _eps(V_DROP, target="plane", d=d, D=D_EQ9)
    from .experiment import tablet_correction

    rho_t = tablet_correction(R=TABLET_R, m_tablet=TABLET_MASS, rho=MCC["rho"]).rho_eff
    e_tab = _eps(V_DROP, target="plane", d=d, D=PAPER_D, rho=rho_t)
    D_fit = _D_for(0.612, v=V_DROP, target="plane", d=d)
    alts = [(e_tab, "The tablet (rho_eff) with D = 12000"),
            (_eps(V_DROP, target="plane", d=d, D=2 * PAPER_D), "D x 2"),
            (_eps(V_DROP, target="plane", d=d, D=math.sqrt(math.pi) * PAPER_D), "D x sqrt(pi)"),
            (e_pi, "D = 12000 pi (eq. 9 as transcribed, no pi in its damping term)")]
    return _row("eps-0.612", "Sphere-plane eps at 4.43 m/s (sphere of the tablet's curvature, d = 10.52 mm)",
                "Sec. IV A, Fig. 4", "0.612", e,
                f"With D = 12000 Pa s the model gives {e:.4f}. The D that gives 0.612 is {D_fit:.0f} Pa s = "
                f"{D_fit / PAPER_D:.4f} x 12000 (pi = 3.1416).", alternatives=alts)


def eps_free_spheres():
    from .experiment import convert_target

    d = _sphere_d()
    e = _eps(V_DROP, target="free-sphere", d=d, D=PAPER_D)
    e_pi = _eps(V_DROP, target="free-sphere", d=d, D=D_EQ9)
    conv = convert_target(0.612, from_target="plane", to_target="free-sphere")
    return _row("eps-0.574", "Free sphere-sphere eps at 4.43 m/s (Fig. 4's open circle)", "Sec. IV A, Fig. 4",
                "0.574", e,
                f"With D = 12000 Pa s: {e:.4f}. Independent of D, the paper's own 0.612 maps to "
                f"{conv:.4f} (beta x 2^(1/5), physics.experiment.convert_target): the pair 0.612/0.574 is "
                f"self-consistent.", alternatives=[(e_pi, "D = 12000 pi (eq. 9 as transcribed)")])


def type_d_six_percent():
    from scipy.optimize import brentq

    d = _sphere_d()

    def drop_pct(D, v=V_DROP):
        c = _eps(v, target="free-sphere", d=d, D=D)
        return 100.0 * (1.0 - _eps(v, target="free-cylinder", d=d, D=D) / c)

    p, p_pi = drop_pct(PAPER_D), drop_pct(D_EQ9)
    lo, lo_pi = drop_pct(PAPER_D, 0.5), drop_pct(D_EQ9, 0.5)
    v6 = math.exp(brentq(lambda u: drop_pct(D_EQ9, math.exp(u)) - 6.0, math.log(0.05), math.log(V_DROP)))
    bc = 100 * (1 - 0.574 / 0.612)
    return _row("type-D-6pct", "Free sphere-cylinder (D) eps about 6 % below free spheres (C)",
                "Sec. IV A, Table I", "6", p,
                f"1 - eps_D/eps_C at 4.43 m/s: {p:.2f} % with D = 12000 Pa s ({lo:.2f} % at 0.5 m/s). With "
                f"D = 12000 pi the drop is {lo_pi:.1f} % at 0.5 m/s, 6.0 % at {v6:.2f} m/s and {p_pi:.1f} % at "
                f"4.43 m/s: 'approximately 6 %' fits pi D over the drop velocities but the paper names no "
                f"velocity, so this is not counted as explained. The paper's own B -> C step (0.612 -> "
                f"0.574, the same beta factor 2^(1/5) as C -> D) is {bc:.1f} %.",
                unit="%", alternatives=[(p_pi, "D = 12000 pi at 4.43 m/s")])


def damping_A():
    A = PAPER_D * (1 - MCC["nu"] ** 2) / MCC["E"]
    return _row("A-1.8e-6", "A = D (1 - nu^2)/E of the fitted D", "Sec. VI (Sec. IV A fit)", "1.8e-6", A,
                f"12000 x 0.91 / 6e9. A is computed from the printed D, so it inherits the same factor as D: "
                f"with the eq. 5 damping that reproduces 0.612 (D = 12000 pi), A = "
                f"{D_EQ9 * (1 - MCC['nu'] ** 2) / MCC['E']:.2e} s. (0.5 D/E_eff = D(1 - nu^2)/E for equal "
                f"materials.)", unit="s")


# --- Sec. IV B: Fig. 5, Table III ---------------------------------------------------------------

def _first_drop(D, d=1e-4):
    from .gravity import drop

    return drop(d=d, D=D, **MCC)


def fig5a_rebounds():
    n = len(_first_drop(PAPER_D).rebounds)
    n_pi = [len(_first_drop(D_EQ9, d).rebounds) for d in (1e-4, 1e-3, 1e-2)]
    return _row("fig5a-rebounds", "A 0.1 mm sphere dropped from 100 d rebounds only once (larger ones more)",
                "Sec. IV B, Fig. 5a", "1", float(n),
                f"physics.gravity.drop (force criterion, g = 9.80665): {n} rebounds with D = 12000 Pa s. "
                f"With D = 12000 pi: {n_pi[0]}, {n_pi[1]}, {n_pi[2]} rebounds for d = 0.1 mm, 1 mm, 1 cm.",
                unit="rebound(s)", alternatives=[(float(n_pi[0]), "D = 12000 pi")])


def fig5a_eps():
    from scipy.optimize import brentq

    from .gravity import STANDARD_GRAVITY
    from .integrate import solve_fixed_step
    from .reduced import beta as beta_fn

    r = _first_drop(PAPER_D).rebounds[0]
    r_pi = _first_drop(D_EQ9).rebounds[0]
    v = math.sqrt(2 * STANDARD_GRAVITY * 100 * 1e-4)
    geom = _collision(target="plane").geometry
    b_pi = float(beta_fn(geom, D_EQ9, v))
    lf = {dt: solve_fixed_step(b_pi, dt=dt).eps for dt in (0.05, 0.1, 0.2)}
    D45 = math.exp(brentq(lambda u: math.log(_eps(v, target="plane", d=1e-4, D=math.exp(u)) / 0.0045),
                          math.log(1e3), math.log(1e6)))
    e443 = _eps(V_DROP, target="plane", d=_sphere_d(), D=D45)
    return _row("fig5a-eps", "That single rebound has eps = 0.0045", "Sec. IV B, Fig. 5a", "0.0045", r.eps,
                f"First rebound of physics.gravity.drop with D = 12000 Pa s: {r.eps:.4f}. D = 12000 pi gives "
                f"{r_pi.eps:.5f} (no gravity: the same to 3 digits). The paper's leap-frog with a coarse "
                f"fixed step moves it (physics.integrate.solve_fixed_step, no gravity, D = 12000 pi): "
                f"{lf[0.05]:.5f}, {lf[0.1]:.5f}, {lf[0.2]:.5f} at dt = 0.05, 0.1, 0.2 T; 0.0045 needs "
                f"D = {D45:.0f} Pa s, which gives {e443:.3f} instead of 0.612 at 4.43 m/s: no single D "
                f"gives both, so a discretisation error near dt ~ 0.1 T is the likely cause, not provable "
                f"from the paper.",
                alternatives=[(r_pi.eps, "D = 12000 pi")])


def fig5b_shift():
    from dataclasses import replace

    from .scaling import shift

    base = _collision(target="plane", d=1e-2)
    s = shift(base, replace(base, d=1e-3)).v_factor
    v = np.logspace(-3, 0, 7)
    dev = max(abs(_eps(x, target="plane", d=1e-3, D=PAPER_D) - _eps(x / s, target="plane", d=1e-2, D=PAPER_D))
              for x in v)
    return _row("fig5b-shift", "Without gravity the curves of d = 1 cm, 1 mm, 0.1 mm are shifted by five decades in v",
                "Sec. IV B, Fig. 5b, Table II", "5", math.log10(1.0 / s),
                f"physics.scaling.shift for d -> d/10: left by {1 / s:.6g}; eps_1mm(v) = eps_1cm(1e5 v) to "
                f"{_dev(dev)}.", unit="decades", tol=1e-9)


def _table_iii(i: int):
    def f():
        from .experiment import TABLE_III_INPUT, TABLE_III_PAPER, table_iii

        preds = table_iii(**MCC)  # universal (no D, E or rho): no gravity, cached master curves
        out = [p.eps_out for p in preds]
        e_in, printed = TABLE_III_INPUT[i], TABLE_III_PAPER[i]
        text = f"{printed:.4f}"  # every entry is printed with four decimals
        val = out[i]
        tol = printed_tolerance(text)
        note = (f"eps at 0.01 d from eps = {e_in} at d (H = 100 d, v = sqrt(2 g H)): beta x 100^(9/10) = "
                f"{100 ** 0.9:.2f} on the master curve (physics.experiment.table_iii); the map is the same "
                f"for every material (Sec. IV B).")
        trunc = math.floor(val / (2 * tol) + 1e-9) * (2 * tol)
        others_ok = sum(abs(out[j] - TABLE_III_PAPER[j]) <= 2 * printed_tolerance(f"{TABLE_III_PAPER[j]:.4f}")
                        for j in range(len(out)) if j != i)
        if abs(val - printed) <= tol:
            status, why = "reproduced", ""
        elif abs(trunc - printed) < 1e-12:
            status, why = "differs-explained", (f"Truncated rather than rounded: {val:.5f} cut to "
                                                f"{len(text.split('.')[1])} decimals is {trunc:.4f}.")
        elif i == 0 and others_ok == len(out) - 1:
            ratios = [out[j + 1] / out[j] for j in range(len(out) - 1)]
            why = (f"Probable erratum: entries 2-5 come out within a unit of their last digit, so the paper's "
                   f"map is this one; it cannot give 0.0002 here (printed col.2/col.1 = "
                   f"{TABLE_III_PAPER[1] / TABLE_III_PAPER[0]:.1f}, computed ratios of neighbours "
                   f"{', '.join(f'{r:.2f}' for r in ratios)}); the overlap criterion gives "
                   f"{_overlap_table_iii(e_in):.1e}. Most likely a dropped digit of 0.0023.")
            status = "differs-explained"
        else:
            status, why = "differs-unexplained", ""
        return _row(f"table3-{e_in}", f"Table III: eps = {e_in} at d predicts eps at 0.01 d", "Sec. IV B, Table III",
                    text, val, f"{note} {why}", status=status)

    f.__name__ = f"table3_{i}"
    return f


def _overlap_table_iii(e_in: float) -> float:
    from .experiment import beta_of_eps, eps_of_beta

    b = beta_of_eps(e_in, criterion="overlap")
    return float(eps_of_beta(b * 100 ** 0.9, criterion="overlap"))


# --- Sec. V: JKR landmarks, Fig. 6 ---------------------------------------------------------------

def _jkr_ratio(kind: str) -> float:
    from scipy.optimize import brentq, minimize_scalar

    from . import jkr

    w, E, r = 1.0, 1.0, 1.0
    a0 = float(jkr.equilibrium_radius(w, E, r))
    if kind == "delta0":
        return brentq(lambda t: float(jkr.delta_of_a(t * a0, w, E, r)), 0.3, 0.99, xtol=1e-14)
    if kind == "pulloff":
        return minimize_scalar(lambda t: float(jkr.force_of_a(t * a0, w, E, r)), bounds=(0.1, 1.0),
                               method="bounded", options={"xatol": 1e-12}).x
    if kind == "separation":
        return minimize_scalar(lambda t: float(jkr.delta_of_a(t * a0, w, E, r)), bounds=(0.05, 1.0),
                               method="bounded", options={"xatol": 1e-12}).x
    raise ValueError(kind)


def jkr_delta0():
    t = _jkr_ratio("delta0")
    return _row("jkr-0.76", "JKR: delta(a) = 0 at a = 0.76 a0", "Sec. V, eq. 14", "0.76", t,
                f"Root of eq. 11 (physics.jkr.delta_of_a): a/a0 = {t:.6f} = (4/9)^(1/3).")


def jkr_pulloff():
    from . import jkr

    t = _jkr_ratio("pulloff")
    return _row("jkr-0.63", "JKR: maximum tension (pull-off) at a = 0.63 a0", "Sec. V, eq. 15", "0.63", t,
                f"Minimum of eq. 12 (physics.jkr.force_of_a): a/a0 = {t:.6f} = 4^(-1/3); the force there is "
                f"{float(jkr.force_of_a(t * float(jkr.equilibrium_radius(2.0, 1.0, 1.0)), 2.0, 1.0, 1.0)) / (3 * math.pi):.6f}"
                f" x 3 pi gamma r_eff with w = 2 gamma (surface-energy convention; 'F_pull-off = -3 pi gamma "
                f"r_eff' needs w = 2 gamma, eq. 11 as printed has w = gamma).")


def jkr_separation():
    from . import jkr

    t = _jkr_ratio("separation")
    a0 = float(jkr.equilibrium_radius(1.0, 1.0, 1.0))
    f_ratio = float(jkr.force_of_a(t * a0, 1.0, 1.0, 1.0) / jkr.pull_off_force(1.0, 1.0))
    return _row("jkr-0.30", "JKR: contact is lost at a = 0.30 a0, where F = 5/9 F_pull-off", "Sec. V, eqs. 14-15",
                "0.30", t, f"End of the stable branch (minimum of eq. 11): a/a0 = {t:.6f} = 36^(-1/3); there "
                f"F/F_pull-off = {f_ratio:.6f} (5/9 = {5 / 9:.6f}).")


def eq16_forty():
    zeta = 1.0
    pct = 100.0 * (2.0 / (6.0 * zeta - 1.0))
    return _row("eq16-40pct", "Eq. 16 at equilibrium (a = a0) dissipates 40 % less than eq. 10", "Sec. V, eq. 16",
                "40", pct, "1 - (1 - 2/(6 zeta - 1)) at zeta = 1 (the eq. 16 factor of physics.cohesion).",
                unit="%")


def _capture_gamma(d, D, convention="surface-energy", *, target="free-sphere", damping="eq10"):
    from . import jkr
    from .geometry import target_geometry

    from . import cohesion as co
    cc = co.capture_chi(damping=damping)
    c1 = co.chi(target_geometry(target, d=d, **MCC), D, 1.0)
    return (cc / c1) ** 2 / jkr.ADHESION_CONVENTIONS[convention]


def fig6_gamma():
    claim = "300 um MCC spheres are captured at every velocity above gamma = 0.71 mJ/m^2"
    from . import cohesion

    g = _capture_gamma(3e-4, PAPER_D) * 1e3
    alts = [(_capture_gamma(3e-4, PAPER_D, "work-of-adhesion") * 1e3, "w = gamma (eq. 11 as printed)"),
            (_capture_gamma(3e-4, PAPER_D, target="free-cylinder") * 1e3, "a free-cylinder target (D)"),
            (_capture_gamma(3e-4, PAPER_D, damping="eq16") * 1e3, "eq. 16 damping"),
            (_capture_gamma(3e-4, D_EQ9) * 1e3, "D = 12000 pi")]
    D_need = PAPER_D * (g / 0.71) ** (1 / 6)
    from .geometry import target_geometry

    chi071 = cohesion.chi(target_geometry("free-sphere", d=3e-4, **MCC), PAPER_D, 2 * 0.71e-3)
    e071 = cohesion.max_restitution(chi071)[0]
    return _row("fig6-gamma", claim, "Sec. V, Fig. 6", "0.71", g,
                f"Free spheres, eq. 10 damping, break at the end of the stable JKR branch, w = 2 gamma "
                f"(physics.cohesion: capture for chi >= chi_c = {cohesion.capture_chi():.6f}, "
                f"chi ~ D^3 d^(-7/2) gamma^(1/2), so gamma_c ~ D^(-6) d^7): {g:.3f} mJ/m^2 with D = 12000. "
                f"0.71 would need D = {D_need:.0f} Pa s. At 0.71 mJ/m^2 the maximum eps of 300 um spheres is "
                f"{e071:.3f} (chi = {chi071:.3f}): small but not zero; on a linear plot it may look like "
                f"capture (a hypothesis, assets/findings-sec5.md).", unit="mJ/m^2", alternatives=alts)


def fig6_diameter():
    claim = "With gamma = 70 mJ/m^2, MCC spheres smaller than about 650 um are always captured"
    g300 = _capture_gamma(3e-4, PAPER_D)

    def d_c(D, conv="surface-energy"):  # gamma_c ~ d^7 exactly (chi ~ d^(-7/2))
        return 3e-4 * (0.070 / _capture_gamma(3e-4, D, conv)) ** (1 / 7) * 1e6

    d = d_c(PAPER_D)
    d_paper = 300 * (70 / 0.71) ** (1 / 7)
    expo = math.log(70 / 0.71) / math.log(650 / 300)
    return _row("fig6-diameter", claim, "Sec. V, Fig. 6", "650", d,
                f"d with gamma_c(d) = 70 mJ/m^2 (gamma_c = {g300 * 1e3:.3f} mJ/m^2 at 300 um, x d^7): "
                f"{d:.0f} um with D = 12000. The paper's two numbers are not consistent with each other "
                f"under the model's exact gamma_c ~ d^7: from 0.71 mJ/m^2 at 300 um it gives {d_paper:.0f} um; "
                f"0.71 -> 70 mJ/m^2 between 300 and 650 um is an exponent of {expo:.2f}.",
                unit="um", tol=25.0,
                alternatives=[(d_c(PAPER_D, "work-of-adhesion"), "w = gamma"), (d_c(D_EQ9), "D = 12000 pi")])


# --- eq. 6 -------------------------------------------------------------------------------------

def eq6_overlap():
    from .integrate import solve_reduced
    from .reduced import prescribed_group

    vals = {e0: solve_reduced(prescribed_group(e0), law="prescribed", criterion="overlap").eps for e0 in (0.3, 0.5, 0.9)}
    dev = max(abs(v - k) for k, v in vals.items())
    return _row("eq6-overlap", "Eq. 6 gives the prescribed eps (here 0.5), whatever v, size or material",
                "Sec. III A, eq. 6", "0.5", vals[0.5],
                f"Reduced eq. 6 (group (sqrt 5/2) C(eps0), no v, d or E left), contact kept until delta = 0: "
                f"eps0 = 0.3, 0.5, 0.9 come back to {_dev(dev, '.0e')}.", tol=1e-9)


def eq6_force():
    from .integrate import solve_reduced
    from .reduced import prescribed_group

    ef = solve_reduced(prescribed_group(0.5), law="prescribed", criterion="force").eps
    eo = solve_reduced(prescribed_group(0.5), law="prescribed", criterion="overlap").eps
    return _row("eq6-force", "Eq. 6 with the (correct) total-force end of contact also gives eps0 = 0.5",
                "Sec. III A, eq. 6; Sec. III C", "0.5", ef,
                f"With the force criterion the contact ends earlier and eps = {ef:.4f} > eps0; eq. 6's "
                f"prefactor is built for the delta = 0 end.", tol=1e-9,
                alternatives=[(eo, "The delta = 0 (overlap) criterion")])


def eq6_zero():
    from .integrate import solve_reduced
    from .reduced import prescribed_group

    e = solve_reduced(prescribed_group(0.0), law="prescribed", criterion="force").eps
    small = solve_reduced(prescribed_group(1e-4), law="prescribed", criterion="overlap").eps
    return _row("eq6-zero", "Eq. 6 with eps = 0 (critically damped Hertzian spring) is completely inelastic",
                "Sec. V, eq. 6", "0", e,
                f"With the force criterion eps0 = 0 gives {e:.10f} = e^-2 (difference {e - math.exp(-2):.0e}): "
                f"the critically damped spring ends contact at zero force with finite speed. It reaches "
                f"eps = 0 only under the delta = 0 criterion, where eq. 6 returns eps0 and, at eps0 = 0, "
                f"the overlap never returns to zero.",
                tol=5e-4, alternatives=[(small, "The delta = 0 criterion with eps0 = 1e-4 (-> 0)")])


# --- registry ----------------------------------------------------------------------------------

#: Every claim, in the paper's order: ``(name, function)``.
CLAIMS: tuple[tuple[str, Callable[[], Row]], ...] = tuple(
    [("eq3-factor", eq3_factor), ("eq4-constant", eq4_constant), ("eq4-bracket", eq4_bracket)]
    + [(f"table1-{k}", _table_i(t)) for k, t in zip("ABCD", _TABLE_I)]
    + [("eq6-overlap", eq6_overlap), ("eq6-force", eq6_force), ("fig1-end", fig1_end),
       ("fig2-force-slope", fig2_force_slope), ("fig2-overlap-slope", fig2_overlap_slope),
       ("fig3-slope", fig3_slope), ("fig3-asymptote", fig3_asymptote), ("fig3-E10", fig3_stiffer)]
    + [(f"table2-{p}", _table_ii(p)) for p in _TABLE_II]
    + [("left-shift-2", left_shift_two), ("sphere-mass", tablet_mass), ("density-shift", tablet_shift),
       ("v-drop", drop_velocity), ("eps-0.612", eps_sphere_plane), ("eps-0.574", eps_free_spheres),
       ("type-D-6pct", type_d_six_percent), ("fig5a-rebounds", fig5a_rebounds), ("fig5a-eps", fig5a_eps),
       ("fig5b-shift", fig5b_shift)]
    + [(f"table3-{e}", _table_iii(i)) for i, e in enumerate((0.5, 0.6, 0.7, 0.8, 0.9))]
    + [("jkr-0.76", jkr_delta0), ("jkr-0.63", jkr_pulloff), ("jkr-0.30", jkr_separation),
       ("eq16-40pct", eq16_forty), ("fig6-gamma", fig6_gamma), ("fig6-diameter", fig6_diameter),
       ("eq6-zero", eq6_zero), ("A-1.8e-6", damping_A)]
)


def claim_names() -> tuple[str, ...]:
    return tuple(n for n, _ in CLAIMS)


def run(names=None, *, progress=None) -> tuple[Row, ...]:
    """Compute the rows (all, or those named), in the paper's order.

    Parameters
    ----------
    names : iterable of str, optional
        Subset of :func:`claim_names`.
    progress : text stream, optional
        Receives one line per claim with its time.
    """
    known = dict(CLAIMS)
    if names is not None:
        names = list(names)
        bad = [n for n in names if n not in known]
        if bad:
            raise ValueError(f"claim = {bad[0]!r} is not valid; valid values: {', '.join(known)}")
    rows = []
    for name, fn in CLAIMS:
        if names is not None and name not in names:
            continue
        t0 = time.perf_counter()
        row = fn()
        if progress is not None:
            progress.write(f"  {name:<20} {row.status:<20} {time.perf_counter() - t0:6.2f} s\n")
        rows.append(row)
    return tuple(rows)


def _cell(x, unit="") -> str:
    if isinstance(x, str):
        return x
    if not math.isfinite(x):
        return "n/a"
    return _fmt(x) + (f" {unit}" if unit else "")


def to_markdown(rows) -> str:
    """The report: one table (claim, source, paper, project, difference, status) and numbered notes."""
    head = ("| # | claim | source | paper | project | difference | status |\n"
            "|---|---|---|---|---|---|---|\n")
    lines = []
    for i, r in enumerate(rows, 1):
        diff = r.difference
        dtext = "—" if diff is None or not math.isfinite(diff) else _dev(diff, "+.3g")
        paper = r.paper_text + (f" {r.unit}" if r.unit and not isinstance(r.paper, str) else "")
        lines.append(f"| {i} | {r.claim} | {r.source} | {paper} | {_cell(r.project, r.unit)} | {dtext} | "
                     f"{r.status} |")
    counts = {s: sum(r.status == s for r in rows) for s in STATUSES}
    summary = ", ".join(f"{n} {s}" for s, n in counts.items())
    notes = "\n".join(f"{i}. **{r.name}**: {r.note}" for i, r in enumerate(rows, 1))
    return (f"{len(rows)} claims: {summary}. Project values use the parameters the paper states "
            f"(E = 6 GPa, nu = 0.3, rho = 1560 kg/m^3, D = 12000 Pa s); regenerate with "
            f"`python -m physics reproduce`.\n\n{head}" + "\n".join(lines) + "\n\nNotes\n\n" + notes + "\n")


def to_json_rows(rows) -> list[dict]:
    """Rows as JSON-ready dicts (``nan`` becomes ``None``)."""
    out = []
    for r in rows:
        d = r.to_dict()
        for k in ("paper", "project"):
            if isinstance(d[k], float) and not math.isfinite(d[k]):
                d[k] = None
        out.append(d)
    return out
