"""Cohesive viscoelastic collisions: JKR contact plus viscous damping, dissipative capture (Sec. V).

Equation of motion (positive forces repel, ``delta`` the overlap, ``a = a(delta)`` on the stable JKR
branch of :mod:`physics.jkr`):

.. math:: m_\\mathrm{eff}\\ddot\\delta = -F_\\mathrm{JKR}(a) - F_\\mathrm{dis}

with the dissipative laws of :data:`DAMPINGS`:

``eq10`` (the paper's choice)
    ``F_dis = D a ddelta`` (eq. 10; HKK's eq. 5 rewritten with ``a = sqrt(r_eff delta)``).
``eq16`` (Brilliantov et al. 2007)
    ``F_dis = D a (1 - 2/(6 zeta - 1)) ddelta``, ``zeta = (a/a0)^(3/2)`` (eq. 16). It equals
    ``A dF_JKR/dt`` with ``A = D/(2 E_eff)``: derived from ``F_dis = A a_dot dF/da`` with
    ``dF/da = (4 E a^2/r)(1 - 1/(2 zeta))`` and ``d delta/da = (2a/r)(1 - 1/(6 zeta))``, whose ratio
    is ``(D/(2E))(2E a)(1-1/(2 zeta))/(1-1/(6 zeta)) = D a (6 zeta-3)/(6 zeta-1)``. Its coefficient
    diverges at the end of the stable branch (``zeta = 1/6``, where ``d delta/da = 0``) and is
    negative (energy is *gained*) for ``1/6 < zeta < 1/2``. The divergence is handled exactly by
    integrating the momentum ``P = m ddelta + A F_JKR``, for which ``dP/dt = -F_JKR``: no singular
    term is ever evaluated. Near the end ``ddelta`` stays finite (``y' = y'_0 + 2K(sqrt y - sqrt y_0)``
    for ``y = delta - delta_c``), so eps is finite; the anti-damping shows up as a negative share of
    the dissipated work.
``critical``
    the "completely inelastic" option of Sec. V: the critically damped Hertzian spring, eq. 6 with
    ``eps = 0`` (prefactor 2), ``F_dis = 2 sqrt(5/3) sqrt(E_eff m_eff a) ddelta`` with ``a`` the JKR
    radius in place of ``sqrt(r_eff delta)`` (identical to eq. 6 when ``gamma = 0``).
``own``
    the damping law's own force (:mod:`physics.laws`), ``F_dis = K delta^alpha ddelta``, added to the
    JKR force: defined for every law, since the two forces simply sum. In the JKR neck (``delta < 0``)
    the overlap power is taken at 0 (the laws' kernel clips the overlap), so a law with ``alpha > 0``
    does not damp there and the constant dashpot (``alpha = 0``) does. Reduced, ``b x^alpha x'`` with
    the law's group ``b`` (:meth:`physics.laws.DampingLaw.group`) and ``t = s^m`` of its form. A law
    lists the dissipations it pairs with in its registry entry (``cohesion``); the API and the CLI
    refuse any other pair, naming the law and the supported ones (:func:`check_pair`).

Reduced units (the HKK units of :mod:`physics.reduced`, ``L = (v^2/k)^(2/5)``, ``T = L/v``,
``x = delta/L``, ``alpha = a/sqrt(r_eff L)``):

.. math:: x'' = -(\\alpha^3 - \\kappa\\alpha^{3/2}) - \\beta\\,g(\\alpha)\\,x',\\qquad
          x(0) = 0,\\ x'(0) = 1,\\ \\alpha(0) = (2\\kappa/3)^{2/3},

with ``g = alpha`` (eq. 10), ``alpha (1 - 2/(6 zeta - 1))`` (eq. 16), ``b = sqrt(5)``, ``g = sqrt(alpha)``
(critical); ``own`` has ``b x^alpha x'`` in place of ``beta g x'``. Two groups: HKK's ``beta = c k^(-3/5) v^(1/5)`` and the JKR group

.. math:: \\kappa = \\left(\\frac{a_0}{\\sqrt{r_\\mathrm{eff}L}}\\right)^{3/2}
          = \\sqrt{\\frac{9\\pi w}{2E_\\mathrm{eff}}}\\;r_\\mathrm{eff}^{1/4}k^{3/10}v^{-3/5}.

``kappa^(10/3)`` is the adhesive energy scale ``E_eff a0^5/r_eff^2`` over the kinetic energy
``m_eff v^2``. Their velocity-free combination

.. math:: \\chi = \\beta^3\\kappa
          = \\left(\\tfrac34\\right)^{3/2}\\sqrt{\\tfrac{9\\pi}{2}}\\,
            \\frac{D^3\\,r_\\mathrm{eff}\\,w^{1/2}}{E_\\mathrm{eff}^2\\,m_\\mathrm{eff}^{3/2}}

labels a material/size/target; varying ``v`` moves along ``kappa = chi/beta^3``. Hence the maximum of
``eps`` over ``v`` (Fig. 6) is a universal function ``eps_max(chi)`` and capture at every velocity is
``chi >= chi_c``, a pure number; for Table I targets ``chi ~ d^(-7/2)``, so ``gamma_c ~ d^7``.

Snap-in and separation (JKR hysteresis). Contact starts at ``delta = 0`` with ``a = (4/9)^(1/3) a0``:
the stored energy jumps from 0 to ``u_snap = -0.0581 kappa^(10/3)`` (released, counted as a loss).
At separation (``break_at``) the stored ``u`` there (``+0.0061 kappa^(10/3)`` at ``delta_c``) is lost.
Energy bookkeeping, in units ``m_eff v^2``:
``1/2 = kinetic + stored + viscous + snap_in_loss + break_loss``.

End of contact (:data:`BREAK_RULES`): ``delta-c`` (end of the stable branch, displacement control,
the paper's) or ``max-tension`` (``a = 4^(-1/3) a0``, where a force-controlled contact would fail).
With ``gamma = 0`` both become ``delta = 0``: the limit of either model is **HKK with the overlap
criterion** (the damping force acts as an attraction until ``delta = 0``), not the force criterion.

Capture (eps = 0) is declared, rigorously, when the mechanical energy ``kinetic + stored`` falls below
the stored energy at the break point while the dissipation ahead cannot be negative: for ``eq10`` and
``critical`` that level is ``u(break)``; for ``eq16`` it is ``u`` at maximum tension (``zeta = 1/2``),
the edge of the region where eq. 16 can inject energy.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

from . import _validate as V
from . import data
from . import jkr
from .geometry import ContactGeometry, target_geometry
from .reduced import beta as _beta, length_scale, time_scale

__all__ = [
    "DAMPINGS",
    "BREAK_RULES",
    "ReducedCohesive",
    "CohesiveTrace",
    "CohesiveResult",
    "groups",
    "chi",
    "solve_cohesive_reduced",
    "cohesive_collide",
    "restitution_curve",
    "captured_at_every_velocity",
    "cohesive_trace",
    "max_restitution",
    "capture_chi",
    "capture_kappa",
    "capture_gamma",
    "capture_diameter",
    "fig6",
    "Fig6Table",
    "fig6_table",
    "check_pair",
    "cohesion_laws",
]

DAMPINGS = ("eq10", "eq16", "critical", "own")
BREAK_RULES = ("delta-c", "max-tension")

#: (3/4)^(3/2) sqrt(9 pi / 2): the prefactor of chi = beta^3 kappa (module docstring).
#: Largest HKK group accepted at the SI boundary: a solve costs ~0.1 s at beta = 100 and ~5 s at
#: beta = 1000 (eps there is ~1e-15 anyway, on the self-similar tail eps = c(chi) beta^-5).
BETA_MAX = 1e3

CHI_PREFACTOR = 0.75**1.5 * math.sqrt(4.5 * math.pi)
_SQRT5 = math.sqrt(5.0)  # eq. 6 group at eps0 = 0: (sqrt 5 / 2) * 2 (physics.reduced.prescribed_group)


# --- pairs with the damping laws ---------------------------------------------------------------

def cohesion_laws() -> tuple[str, ...]:
    """The registered damping laws that pair with at least one JKR dissipation."""
    from . import laws

    return tuple(n for n, lw in laws.LAWS.items() if lw.cohesion)


def check_pair(law: str, damping: str | None = None) -> str:
    """The JKR dissipation for damping law ``law`` (``damping``, or the law's first pairing).

    ``ValueError`` naming the law and what it supports if the pair is not registered
    (:attr:`physics.laws.DampingLaw.cohesion`).
    """
    from . import laws

    lw = laws.get(law)
    if not lw.cohesion:
        raise ValueError(f"damping = {law!r} has no cohesive (JKR) pairing defined; valid with cohesion: "
                         f"{', '.join(cohesion_laws())}")
    if damping is None:
        return lw.cohesion[0]
    V.choice("jkr_damping", damping, DAMPINGS)
    if damping not in lw.cohesion:
        raise ValueError(f"jkr_damping = {damping!r} does not pair with damping = {law!r}; valid: "
                         f"{', '.join(lw.cohesion)}")
    return damping


# --- groups -----------------------------------------------------------------------------------

def groups(geom: ContactGeometry, D: float, w: float, v):
    """``(beta, kappa)`` [-] of a cohesive collision at impact velocity ``v`` [m/s].

    Parameters
    ----------
    geom : ContactGeometry
    D : float
        Damping constant [Pa s].
    w : float
        Work of adhesion [J/m^2] (:func:`physics.jkr.work_of_adhesion`).
    """
    v = np.asarray(v, dtype=float)
    kappa = math.sqrt(4.5 * math.pi * w / geom.E_eff) * geom.r_eff**0.25 * geom.k**0.3 * v**-0.6
    return _beta(geom, D, v), kappa


def chi(geom: ContactGeometry, D: float, w: float) -> float:
    """Velocity-free group ``chi = beta^3 kappa = C D^3 r_eff w^(1/2) / (E_eff^2 m_eff^(3/2))`` [-]."""
    return CHI_PREFACTOR * D**3 * geom.r_eff * math.sqrt(w) / (geom.E_eff**2 * geom.m_eff**1.5)


# --- the reduced collision --------------------------------------------------------------------

@dataclass(frozen=True)
class ReducedCohesive:
    """Outcome of one reduced cohesive collision (energies in units ``m_eff v^2``).

    Attributes
    ----------
    beta, kappa : float
        The groups.
    damping, break_at : str
    eps : float
        Restitution coefficient (0 when captured).
    captured : bool
    reason : str
        Why the collision ended.
    tau : float
        Reduced time to separation, or to the moment capture became certain.
    x_max : float
        Maximum reduced overlap.
    kinetic, stored, viscous, snap_in_loss, break_loss : float
        Energy shares at the end; ``stored`` is 0 after a separation.
    residual : float
        ``1/2 - (kinetic + stored + viscous + snap_in_loss + break_loss)``: the integration error.
    nfev : int
    """

    beta: float
    kappa: float
    damping: str
    break_at: str
    eps: float
    captured: bool
    reason: str
    tau: float
    x_max: float
    kinetic: float
    stored: float
    viscous: float
    snap_in_loss: float
    break_loss: float
    residual: float
    nfev: int
    trace: dict | None = field(default=None, repr=False)


def _levels(kappa: float, damping: str, break_at: str):
    lm = jkr.reduced_landmarks(kappa)
    a_brk, x_brk = lm["delta_c"] if break_at == "delta-c" else lm["pull_off"]
    a_cap = lm["pull_off"][0] if damping == "eq16" else a_brk
    return lm["snap_in"][0], a_brk, x_brk, float(jkr.reduced_energy(a_cap, kappa))


def solve_cohesive_reduced(
    beta: float,
    kappa: float,
    *,
    damping: str = "eq10",
    break_at: str = "delta-c",
    rtol: float = 1e-12,
    trace_points: int = 0,
    law: str = "hkk",
) -> ReducedCohesive:
    """Integrate one reduced cohesive collision (DOP853, event location).

    Parameters
    ----------
    beta : float
        HKK group ``>= 0`` (ignored by ``critical``, whose group is ``sqrt(5)``); with ``own`` the
        group ``b`` of ``law``.
    kappa : float
        JKR group ``>= 0``; 0 is the damping law with the overlap end criterion.
    damping : {"eq10", "eq16", "critical", "own"}
    break_at : {"delta-c", "max-tension"}
    rtol : float
        Relative tolerance of DOP853.
    trace_points : int
        If positive, return a trace (dict of arrays) with this many samples.
    law : str
        The damping law whose force ``own`` adds (:data:`physics.laws.LAWS`).
    """
    beta = V.nonnegative("beta", beta)
    kappa = V.nonnegative("kappa", kappa)
    V.choice("damping", damping, DAMPINGS)
    V.choice("break_at", break_at, BREAK_RULES)
    own = None
    if damping == "own":
        from . import laws

        own = laws.get(law).form
    a_snap, a_brk, x_brk, level = _levels(kappa, damping, break_at)
    u_snap = float(jkr.reduced_energy(a_snap, kappa))
    u_brk = float(jkr.reduced_energy(a_brk, kappa))
    alpha_of_x = jkr.alpha_of_x
    k = kappa
    if damping == "critical":
        b, mexp, gfun = _SQRT5, 4, (lambda al: math.sqrt(al))
    elif own is not None:
        b, mexp, gfun = beta, max(2, own.m), None
        own_kernel = own.kernel
    else:
        b, mexp, gfun = beta, 2, (lambda al: al)
    A = 2.0 * b / 3.0  # eq. 16 in reduced form: f_dis = (2/3) beta df/dt
    P_form = damping == "eq16"

    def force(al):
        return al * al * al - k * al * math.sqrt(al)

    # state: x, p (or P = p + A f for eq. 16), and W (viscous work) or Q = int f^2 dt (eq. 16)
    def rhs(s, y):
        x = y[0]
        al = alpha_of_x(x, k)
        f = force(al)
        ts = mexp * s ** (mexp - 1)
        if P_form:
            return [ts * (y[1] - A * f), -ts * f, ts * f * f]
        d = own_kernel(x, y[1], 0.0, b)[1] if gfun is None else b * gfun(al) * y[1]
        return [ts * y[1], -ts * (f + d), ts * d * y[1]]

    f_snap = force(a_snap)
    y0 = [0.0, 1.0 + A * f_snap if P_form else 1.0, 0.0]

    def velocity(y):
        if P_form:
            return y[1] - A * force(alpha_of_x(y[0], k))
        return y[1]

    def viscous(y):
        if not P_form:
            return y[2]
        # W = A [P f]_0^t + A Q - (A^2/2) [f^2]_0^t  (integration by parts, see module docstring)
        f = force(alpha_of_x(y[0], k))
        return A * (y[1] * f - y0[1] * f_snap) + A * y[2] - 0.5 * A * A * (f * f - f_snap * f_snap)

    if kappa > 0.0:
        def brk(s, y):
            return y[0] - x_brk
    else:
        def brk(s, y):
            sm = s**mexp
            return y[0] / sm if sm > 0.0 else 1.0
    brk.terminal, brk.direction = True, -1

    def cap(s, y):
        p = velocity(y)
        return 0.5 * p * p + float(jkr.reduced_energy(alpha_of_x(y[0], k), k)) - level
    cap.terminal, cap.direction = True, -1

    def turn(s, y):
        return velocity(y)
    turn.direction = -1

    if 0.5 + u_snap <= level:  # not even the impact energy covers the JKR hysteresis
        return ReducedCohesive(beta, kappa, damping, break_at, 0.0, True,
                               "captured at first touch: impact energy below the JKR hysteresis",
                               0.0, 0.0, 0.5, u_snap, 0.0, -u_snap, 0.0, 0.0, 0)
    bb = max(b, 1.0)
    t_max = 200.0 + 50.0 * bb * bb * (1.0 + math.log1p(bb))
    sol = solve_ivp(rhs, (0.0, t_max ** (1.0 / mexp)), y0, method="DOP853", rtol=rtol, atol=1e-40,
                    events=(brk, cap, turn), dense_output=trace_points > 0)
    if sol.status == 0 and damping in ("critical", "own") and kappa == 0.0:
        # the critically damped Hertzian spring (or a law's damping that holds the bodies, physics.laws'
        # never_separates) creeps towards delta = 0 and never comes out: completely inelastic (Sec. V),
        # eps = 0 without adhesion
        y_end = sol.y[:, -1]
        kin, st = 0.5 * y_end[1] ** 2, 0.4 * max(y_end[0], 0.0) ** 2.5
        who = "the critically damped spring" if damping == "critical" else f"the {law} damping"
        return ReducedCohesive(beta, kappa, damping, break_at, 0.0, False,
                               f"completely inelastic: {who} creeps to "
                               f"delta = 0 (residual speed {abs(y_end[1]):.3g} v at t* = {t_max:g})",
                               t_max, float(sol.y_events[2][0][0]), kin, st, y_end[2], 0.0, 0.0,
                               0.5 - (kin + st + y_end[2]), int(sol.nfev))
    if sol.status != 1:
        raise RuntimeError(
            f"cohesive collision neither separated nor was captured by reduced time {t_max:g} "
            f"(beta={beta!r}, kappa={kappa!r}, damping={damping}, break_at={break_at}): {sol.message}")
    broke = len(sol.t_events[0]) > 0
    ev = 0 if broke else 1
    s_end = sol.t_events[ev][0]
    y_end = sol.y_events[ev][0]
    p_end = velocity(y_end)
    W = viscous(y_end)
    x_max = float(sol.y_events[2][0][0]) if len(sol.t_events[2]) else float(y_end[0])
    if broke:
        # |p| <= 1 up to the integration error (~rtol); clipped so that 0 <= eps <= 1 exactly
        p_end = max(p_end, -1.0)
        eps, kin, stored, brk_loss = -p_end, 0.5 * p_end**2, 0.0, u_brk
        reason = f"separated at {break_at}"
    else:
        al = alpha_of_x(y_end[0], k)
        eps, kin, stored, brk_loss = 0.0, 0.5 * p_end**2, float(jkr.reduced_energy(al, k)), 0.0
        reason = ("captured: mechanical energy fell below the stored energy at "
                  + ("maximum tension (eq. 16 cannot inject energy beyond)" if damping == "eq16"
                     else f"the break point ({break_at})"))
    resid = 0.5 - (kin + stored + W - u_snap + brk_loss)
    tr = None
    if trace_points > 0:
        ss = np.linspace(0.0, s_end**mexp, int(trace_points)) ** (1.0 / mexp)
        ys = sol.sol(ss)
        ys[:, -1] = y_end
        al = np.array([alpha_of_x(xx, k) for xx in ys[0]])
        p = np.array([velocity(yy) for yy in ys.T])
        Wt = np.array([viscous(yy) for yy in ys.T])
        tr = dict(t=ss**mexp, x=ys[0], p=p, alpha=al, f_jkr=jkr.reduced_force(al, k),
                  kinetic=0.5 * p * p, stored=jkr.reduced_energy(al, k), viscous=Wt,
                  snap_in_loss=np.full_like(Wt, -u_snap))
    return ReducedCohesive(
        beta=beta, kappa=kappa, damping=damping, break_at=break_at, eps=float(eps),
        captured=not broke, reason=reason, tau=float(s_end**mexp), x_max=x_max, kinetic=float(kin),
        stored=float(stored), viscous=float(W), snap_in_loss=float(-u_snap),
        break_loss=float(brk_loss), residual=float(resid), nfev=int(sol.nfev), trace=tr)


@functools.lru_cache(maxsize=8192)
def _solve_cached(beta: float, kappa: float, damping: str, break_at: str, rtol: float, law: str = "hkk"):
    return solve_cohesive_reduced(beta, kappa, damping=damping, break_at=break_at, rtol=rtol, law=law)


# --- SI boundary ------------------------------------------------------------------------------

@dataclass(frozen=True)
class CohesiveResult:
    """Cohesive collisions at each impact velocity (arrays shaped like ``v``), SI units.

    Attributes
    ----------
    v : ndarray
        Impact velocity [m/s].
    eps : ndarray
        Restitution coefficient [-], 0 where captured.
    captured : ndarray of bool
        The particles stay together.
    reason : ndarray of str
        Why each collision ended.
    tau : ndarray
        Contact time to separation, or to the moment capture became certain [s].
    delta_max : ndarray
        Maximum overlap [m].
    beta, kappa : ndarray
        The dimensionless groups [-].
    kinetic, stored, viscous, snap_in_loss, break_loss : ndarray
        Energy bookkeeping at the end [J]; they sum to ``m_eff v^2 / 2`` (``residual``).
    residual : ndarray
        ``m_eff v^2/2`` minus the sum [J] (integration error).
    chi : float
        Velocity-free group ``beta^3 kappa`` [-] (nan where ``b^3 kappa`` depends on ``v``: with
        ``own``, a law whose group is not ``~ v^(1/5)``).
    w, a0 : float
        Work of adhesion [J/m^2] and zero-force JKR radius [m].
    damping, break_at, adhesion_convention : str
    """

    v: np.ndarray
    eps: np.ndarray
    captured: np.ndarray
    reason: np.ndarray
    tau: np.ndarray
    delta_max: np.ndarray
    beta: np.ndarray
    kappa: np.ndarray
    kinetic: np.ndarray
    stored: np.ndarray
    viscous: np.ndarray
    snap_in_loss: np.ndarray
    break_loss: np.ndarray
    residual: np.ndarray
    chi: float
    w: float
    a0: float
    damping: str
    break_at: str
    adhesion_convention: str


def _setup(target, E, nu, rho, d, D, gamma, adhesion_convention, break_at, damping, law=None, eps0=None,
           eta0=None):
    """``(geom, D, w, jkr_damping, group)``: the checked pair and ``group(v)``, the damping group of
    the pair (HKK's ``beta`` from ``D`` for eq. 10/16 and critical, the law's own for ``own``).
    Without a ``law`` the dissipation is one of the paper's (eq. 10 by default), read from ``D``."""
    from .api import Collision, Material

    if law is None:
        damping = "eq10" if damping is None else damping
        V.choice("damping", damping, DAMPINGS[:3])
    else:
        damping = check_pair(law, damping)
    V.choice("break_at", break_at, BREAK_RULES)
    w = jkr.work_of_adhesion(gamma, adhesion_convention)
    geom = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    if damping == "own":
        col = Collision(Material(E=E, nu=nu, rho=rho, D=0.0 if D is None else D), d=d, target=target,
                        damping=law, eps0=eps0, eta0=eta0)
        D = float(col.material.D)
        return geom, D, w, damping, col.group
    D = V.material("D", 0.0 if D is None and damping == "critical" else D)
    return geom, D, w, damping, (lambda v: _beta(geom, D, v))


def _chi_of_pair(geom: ContactGeometry, D: float, w: float, damping: str, group) -> float:
    """``chi = b^3 kappa`` where it is free of ``v`` (a group ``~ v^(1/5)``, i.e. ``alpha = 1/2``), else nan."""
    if damping != "own":
        return chi(geom, D, w)
    b1, k1 = float(group(1.0)), float(groups(geom, D, w, 1.0)[1])
    b2, k2 = float(group(2.0)), float(groups(geom, D, w, 2.0)[1])
    return b1**3 * k1 if math.isclose(b1**3 * k1, b2**3 * k2, rel_tol=1e-12) else math.nan


def cohesive_collide(
    v,
    *,
    target: str = "free-sphere",
    E: float,
    nu: float,
    rho: float,
    d: float,
    D: float | None = None,
    gamma: float,
    adhesion_convention: str = "surface-energy",
    break_at: str = "delta-c",
    damping: str | None = None,
    rtol: float = 1e-12,
    law: str | None = None,
    eps0: float | None = None,
    eta0: float | None = None,
) -> CohesiveResult:
    """Restitution coefficient or capture of cohesive viscoelastic spheres (Sec. V).

    Parameters
    ----------
    v : array_like
        Impact velocities [m/s], each finite and > 0.
    target : str
        Table I collision type (``fixed-sphere``, ``plane``, ``free-sphere``, ``free-cylinder``).
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio [-].
    rho : float
        Density [kg/m^3].
    d : float
        Sphere diameter [m].
    D : float, optional
        Damping constant of eq. 5/10 [Pa s], ``>= 0`` (read by eq. 10/16 and by ``law = "hkk"``).
    gamma : float
        Surface energy (or work of adhesion, see ``adhesion_convention``) [J/m^2], ``>= 0``.
    adhesion_convention : {"surface-energy", "work-of-adhesion"}
        ``w = 2 gamma`` or ``w = gamma`` (:func:`physics.jkr.work_of_adhesion`).
    break_at : {"delta-c", "max-tension"}
        Separation at the end of the stable JKR branch (paper) or at maximum tension.
    damping : {"eq10", "eq16", "critical", "own"}, optional
        JKR dissipation (module docstring). With ``law``: one that pairs with it (its registry
        entry's ``cohesion``), by default the law's first; without: eq. 10, 16 or critical (default
        eq. 10).
    rtol : float
        DOP853 relative tolerance.
    law : str, optional
        The damping law (:data:`physics.laws.LAWS`) whose pairings apply.
    eps0, eta0 : float, optional
        The law's own parameter where it reads one instead of ``D`` (:class:`physics.api.Collision`).
    """
    v = V.velocities("v", v)
    geom, D, w, damping, group = _setup(target, E, nu, rho, d, D, gamma, adhesion_convention, break_at, damping,
                                        law, eps0, eta0)
    rtol = V.in_range("rtol", rtol, 1e-14, 1e-3)
    _, kappa = groups(geom, D, w, v)
    beta = group(v)
    beta, kappa = np.broadcast_to(beta, v.shape), np.broadcast_to(kappa, v.shape)
    if beta.size and np.max(beta) > BETA_MAX:
        i = int(np.argmax(beta))
        raise ValueError(f"v = {V.num(v.flat[i])} m/s gives beta = {beta.flat[i]:.4g} > {BETA_MAX:g}; valid "
                         f"range: beta <= {BETA_MAX:g} (eps ~ beta^-5 < 1e-15 beyond)")
    names = ("eps", "tau", "x_max", "kinetic", "stored", "viscous", "snap_in_loss", "break_loss",
             "residual")
    out = {n: np.empty(v.shape) for n in names}
    cap = np.empty(v.shape, dtype=bool)
    reason = np.empty(v.shape, dtype=object)
    for idx in np.ndindex(v.shape):
        r = _solve_cached(float(beta[idx]), float(kappa[idx]), damping, break_at, rtol, law or "hkk")
        for n in names:
            out[n][idx] = getattr(r, n)
        cap[idx], reason[idx] = r.captured, r.reason
    L, T, Eu = length_scale(geom, v), time_scale(geom, v), geom.m_eff * v * v
    return CohesiveResult(
        v=v, eps=out["eps"], captured=cap, reason=reason, tau=out["tau"] * T,
        delta_max=out["x_max"] * L, beta=np.array(beta), kappa=np.array(kappa),
        kinetic=out["kinetic"] * Eu, stored=out["stored"] * Eu, viscous=out["viscous"] * Eu,
        snap_in_loss=out["snap_in_loss"] * Eu, break_loss=out["break_loss"] * Eu,
        residual=out["residual"] * Eu, chi=_chi_of_pair(geom, D, w, damping, group), w=w,
        a0=float(jkr.equilibrium_radius(w, geom.E_eff, geom.r_eff)), damping=damping,
        break_at=break_at, adhesion_convention=adhesion_convention)


#: How far above ``chi_c`` (relative) a ``chi`` must lie for :func:`captured_at_every_velocity`: the
#: stored ``chi_c`` carries the bisection's 1e-7 (in ``ln kappa``) and the ~1e-8 of its ``beta``.
CAPTURE_MARGIN = 1e-6


def captured_at_every_velocity(chi_: float, *, damping: str = "eq10", break_at: str = "delta-c") -> bool:
    """Whether ``chi`` is captured at every impact velocity, known without integrating (Sec. V).

    Capture at HKK group ``beta`` is ``kappa >= kappa_c(beta)``, that is ``chi >= beta^3 kappa_c(beta)``,
    and ``beta^3 kappa_c(beta)`` rises with ``beta`` towards ``chi_c`` (:func:`capture_chi`). So
    ``chi >= chi_c`` is captured at every ``beta``, i.e. every velocity. True only ``CAPTURE_MARGIN``
    above the stored ``chi_c`` and for a tabulated variant (``eq10`` or ``eq16``); False otherwise,
    including ``chi`` = nan (a law whose ``chi`` depends on ``v``).
    """
    if (damping, break_at) not in FIG6_VARIANTS or not math.isfinite(chi_):
        return False
    return chi_ >= capture_chi(damping=damping, break_at=break_at) * (1.0 + CAPTURE_MARGIN)


def restitution_curve(v, *, target: str = "free-sphere", E: float, nu: float, rho: float, d: float,
                      D: float | None = None, gamma: float, adhesion_convention: str = "surface-energy",
                      break_at: str = "delta-c", damping: str | None = None, rtol: float = 1e-12,
                      law: str | None = None, eps0: float | None = None, eta0: float | None = None):
    """``(eps, captured)`` over impact velocities ``v`` [m/s]: :func:`cohesive_collide`'s two arrays,
    without its integrations where :func:`captured_at_every_velocity` holds (then eps = 0 and every
    velocity captured, as integrating finds: each solve there takes up to ~0.5 s, in the creep of the
    captured sphere). Parameters as for :func:`cohesive_collide`.
    """
    kw = dict(target=target, E=E, nu=nu, rho=rho, d=d, D=D, gamma=gamma, adhesion_convention=adhesion_convention,
              break_at=break_at, damping=damping, rtol=rtol, law=law, eps0=eps0, eta0=eta0)
    vv = V.velocities("v", v)
    geom, D_, w, jd, group = _setup(target, E, nu, rho, d, D, gamma, adhesion_convention, break_at, damping, law,
                                    eps0, eta0)
    V.in_range("rtol", rtol, 1e-14, 1e-3)
    beta = np.broadcast_to(group(vv), vv.shape)
    if beta.size and np.max(beta) <= BETA_MAX and captured_at_every_velocity(
            _chi_of_pair(geom, D_, w, jd, group), damping=jd, break_at=break_at):
        return np.zeros(vv.shape), np.ones(vv.shape, dtype=bool)
    r = cohesive_collide(vv, **kw)
    return r.eps, r.captured


@dataclass(frozen=True)
class CohesiveTrace:
    """Time series of one cohesive collision, SI units.

    Attributes
    ----------
    t : ndarray [s]; delta : ndarray [m]; ddelta : ndarray [m/s]; a : ndarray [m];
    force : ndarray
        JKR force [N] (repulsive positive).
    kinetic, stored, viscous, snap_in_loss : ndarray
        Energies [J]; ``kinetic + stored + viscous + snap_in_loss = m_eff v^2/2``.
    result : ReducedCohesive
    """

    t: np.ndarray
    delta: np.ndarray
    ddelta: np.ndarray
    a: np.ndarray
    force: np.ndarray
    kinetic: np.ndarray
    stored: np.ndarray
    viscous: np.ndarray
    snap_in_loss: np.ndarray
    result: ReducedCohesive


def cohesive_trace(v: float, *, points: int = 400, target: str = "free-sphere", E: float, nu: float,
                   rho: float, d: float, D: float | None = None, gamma: float,
                   adhesion_convention: str = "surface-energy", break_at: str = "delta-c",
                   damping: str | None = None, law: str | None = None, eps0: float | None = None,
                   eta0: float | None = None) -> CohesiveTrace:
    """One cohesive collision at impact velocity ``v`` [m/s] sampled at ``points`` times (SI).
    Parameters as :func:`cohesive_collide`."""
    vv = float(V.velocities("v", v).ravel()[0]) if np.ndim(v) == 0 else None
    if vv is None:
        raise ValueError(f"v = {v!r} must be a single velocity for a trace")
    points = int(V.in_range("points", points, 2, 1e6))
    geom, D, w, damping, group = _setup(target, E, nu, rho, d, D, gamma, adhesion_convention, break_at, damping,
                                        law, eps0, eta0)
    _, k = groups(geom, D, w, vv)
    b = group(vv)
    r = solve_cohesive_reduced(float(b), float(k), damping=damping, break_at=break_at,
                               trace_points=points, law=law or "hkk")
    tr = r.trace
    L, T, Eu = float(length_scale(geom, vv)), float(time_scale(geom, vv)), geom.m_eff * vv * vv
    return CohesiveTrace(
        t=tr["t"] * T, delta=tr["x"] * L, ddelta=tr["p"] * vv,
        a=tr["alpha"] * math.sqrt(geom.r_eff * L), force=tr["f_jkr"] * geom.m_eff * vv * vv / L,
        kinetic=tr["kinetic"] * Eu, stored=tr["stored"] * Eu, viscous=tr["viscous"] * Eu,
        snap_in_loss=tr["snap_in_loss"] * Eu, result=r)


# --- Fig. 6: maximum restitution, capture thresholds ------------------------------------------

def _eps_at(log_beta: float, chi_: float, damping: str, break_at: str, rtol: float) -> float:
    b = math.exp(log_beta)
    return _solve_cached(b, chi_ / b**3, damping, break_at, rtol).eps


def max_restitution(chi_: float, *, damping: str = "eq10", break_at: str = "delta-c",
                    log_beta_range=(-14.0, 3.5), rtol: float = 1e-10):
    """Universal ``(eps_max, beta_star)``: the maximum over velocity of eps at fixed ``chi`` (Fig. 6).

    A scan of ``ln beta`` over ``log_beta_range`` (natural logs, 41 points) brackets the maximum,
    then a bounded Brent search refines it (``xatol = 1e-6`` in ``ln beta``). ``(0, nan)`` when every
    scanned velocity is captured.
    """
    chi_ = V.nonnegative("chi", chi_)
    if chi_ == 0.0:
        return 1.0, 0.0
    grid = np.linspace(log_beta_range[0], log_beta_range[1], 41)
    e = np.array([_eps_at(g, chi_, damping, break_at, rtol) for g in grid])
    i = int(np.argmax(e))
    if e[i] <= 0.0:
        return 0.0, math.nan
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    res = minimize_scalar(lambda g: -_eps_at(g, chi_, damping, break_at, rtol), bounds=(lo, hi),
                          method="bounded", options={"xatol": 1e-6})
    if -res.fun >= e[i]:
        return float(-res.fun), float(math.exp(res.x))
    return float(e[i]), float(math.exp(grid[i]))


@functools.lru_cache(maxsize=512)
def capture_kappa(beta: float, *, damping: str = "eq10", break_at: str = "delta-c",
                  rel_tol: float = 1e-7, rtol: float = 1e-11) -> float:
    """Smallest ``kappa`` captured at HKK group ``beta`` (bisection in ``ln kappa``).

    Above it the particles stay together. The upper bracket is where the impact energy no longer
    covers the JKR hysteresis (``1/2 + u_snap = level``, a closed form).
    """
    beta = V.nonnegative("beta", beta)
    _, _, _, lev1 = _levels(1.0, damping, break_at)
    hyst = lev1 - float(jkr.reduced_energy(jkr.SNAP_IN_RATIO, 1.0))  # (level - u_snap)/kappa^(10/3)
    hi = math.log((0.5 / hyst) ** 0.3) + 1e-12
    lo = hi - 5.0
    while not _solve_cached(beta, math.exp(lo), damping, break_at, rtol).captured is False:
        lo -= 5.0
        if lo < -700:
            return 0.0
    while hi - lo > rel_tol:
        mid = 0.5 * (lo + hi)
        if _solve_cached(beta, math.exp(mid), damping, break_at, rtol).captured:
            hi = mid
        else:
            lo = mid
    return math.exp(0.5 * (lo + hi))


#: beta at which chi_c is evaluated when the tables are built (converged to ~1e-8 by beta = 10).
BETA_ASYMPTOTIC = 30.0


def capture_chi(*, damping: str = "eq10", break_at: str = "delta-c", beta_asymptotic: float | None = None):
    """``chi_c``: above it particles are captured at every velocity.

    With ``beta_asymptotic=None`` the value stored with the Fig. 6 tables is used (computed at
    :data:`BETA_ASYMPTOTIC`; integrating it again costs minutes of bisection in the attractive creep).

    ``beta^3 kappa_c(beta)`` increases with ``beta`` (velocity) and tends to a constant: at large
    ``beta`` both the HKK rebound energy (``eps ~ beta^-5`` with the overlap end) and the JKR
    hysteresis (``~ kappa^(10/3) = chi^(10/3) beta^-10``) scale alike. ``chi_c`` is that limit,
    evaluated at ``beta_asymptotic`` (converged to ~1e-8 relative already at ``beta = 10``; see the notes).
    """
    if beta_asymptotic is None:
        return fig6_table(damping, break_at).chi_c
    b = float(beta_asymptotic)
    return b**3 * capture_kappa(b, damping=damping, break_at=break_at)


def capture_gamma(d, *, target: str = "free-sphere", E: float, nu: float, rho: float, D: float,
                  adhesion_convention: str = "surface-energy", damping: str = "eq10",
                  break_at: str = "delta-c"):
    """``gamma_c`` [J/m^2] above which spheres of diameter ``d`` [m] are captured at any velocity."""
    d = V.velocities("d", d, "m")
    cc = capture_chi(damping=damping, break_at=break_at)
    factor = jkr.ADHESION_CONVENTIONS[V.choice("adhesion_convention", adhesion_convention,
                                                  jkr.ADHESION_CONVENTIONS)]
    out = np.empty(d.shape)
    for idx in np.ndindex(d.shape):
        geom = target_geometry(target, E=E, nu=nu, rho=rho, d=float(d[idx]))
        c1 = chi(geom, D, 1.0)  # chi at w = 1 J/m^2; chi ~ sqrt(w)
        out[idx] = (cc / c1) ** 2 / factor if c1 > 0 else math.inf
    return out


def capture_diameter(gamma, *, target: str = "free-sphere", E: float, nu: float, rho: float, D: float,
                     adhesion_convention: str = "surface-energy", damping: str = "eq10",
                     break_at: str = "delta-c"):
    """Diameter [m] below which spheres of surface energy ``gamma`` [J/m^2] are always captured.

    Root of ``chi(d) = chi_c`` in ``ln d`` (``chi ~ d^(-7/2)`` for every Table I target).
    """
    w = jkr.work_of_adhesion(gamma, adhesion_convention)
    D = V.material("D", D)
    if w == 0.0 or D == 0.0:
        return 0.0
    cc = capture_chi(damping=damping, break_at=break_at)

    def g(ld):
        return math.log(chi(target_geometry(target, E=E, nu=nu, rho=rho, d=math.exp(ld)), D, w) / cc)

    return math.exp(brentq(g, math.log(1e-12), math.log(1e6), xtol=1e-12))


@dataclass(frozen=True)
class Fig6Table:
    """Universal ``eps_max(chi)`` and ``beta_star(chi)`` on a grid in ``ln chi`` (cached).

    Attributes
    ----------
    log_chi, eps_max, log_beta_star : ndarray
    chi_c : float
        Capture at every velocity for ``chi >= chi_c``.
    damping, break_at : str
    """

    log_chi: np.ndarray
    eps_max: np.ndarray
    log_beta_star: np.ndarray
    chi_c: float
    damping: str
    break_at: str

    def __call__(self, chi_):
        """Interpolated ``(eps_max, beta_star)``: cubic in ``ln chi`` over the table, linear in ``chi``
        to ``eps_max = 0`` between the last tabulated point and ``chi_c``; 0 and nan at ``chi >= chi_c``.
        Below the table (weak damping: ``1 - eps_max`` < 2.6e-3 there, with no clean power law to
        extrapolate: its local exponent still drifts, 0.314 at 1e-9 and 0.310 at 1e-11) each point is
        maximised directly by :func:`max_restitution` (about 0.6 s each).
        """
        from scipy.interpolate import CubicSpline

        c = np.asarray(chi_, dtype=float)
        lc = np.log(np.maximum(c, 1e-300))
        below = lc < self.log_chi[0]
        if np.any(below):
            e_out, b_out = np.empty(c.shape), np.empty(c.shape)
            if not np.all(below):
                e_out[~below], b_out[~below] = self(c[~below])
            for idx in zip(*np.nonzero(below)):
                e_out[idx], b_out[idx] = max_restitution(float(c[idx]), damping=self.damping, break_at=self.break_at)
            return e_out, b_out
        ok = self.eps_max > 0
        lx, ex, bx = self.log_chi[ok], self.eps_max[ok], self.log_beta_star[ok]
        inside = lc <= lx[-1]
        e = CubicSpline(lx, ex)(np.minimum(lc, lx[-1]))
        b = CubicSpline(lx, bx)(np.minimum(lc, lx[-1]))
        c_last = math.exp(lx[-1])
        tail = ex[-1] * (self.chi_c - c) / (self.chi_c - c_last)
        e = np.where(inside, e, tail)
        cap = c >= self.chi_c
        return np.where(cap, 0.0, np.maximum(e, 0.0)), np.where(cap, np.nan, np.exp(b))


def _build_fig6_table(damping: str, break_at: str, n: int = 22, n_edge: int = 12,
                      log10_chi_min: float = -9.0) -> Fig6Table:
    """Integrate the universal Fig. 6 table (about 15 s).

    ``n`` points uniform in ``ln chi`` from ``10^log10_chi_min`` to ``chi_c/2``, then ``n_edge``
    points ``chi_c (1 - q)`` with ``q`` geometric from 1/2 down to 1e-4 (``eps_max`` falls steeply
    to 0 at ``chi_c``).
    """
    cc = capture_chi(damping=damping, break_at=break_at, beta_asymptotic=BETA_ASYMPTOTIC)
    lc = np.concatenate([np.linspace(log10_chi_min * math.log(10.0), math.log(0.5 * cc), n)[:-1],
                         np.log(cc * (1.0 - np.geomspace(0.5, 1e-4, n_edge)))])
    em, lb = np.empty(lc.size), np.empty(lc.size)
    for i, l in enumerate(lc):
        e, b = max_restitution(math.exp(l), damping=damping, break_at=break_at)
        em[i], lb[i] = e, (math.log(b) if b > 0 and math.isfinite(b) else math.nan)
    return Fig6Table(lc, em, lb, cc, damping, break_at)


FIG6_FORMAT = 1
FIG6_VARIANTS = tuple((dm, br) for dm in ("eq10", "eq16") for br in ("delta-c", "max-tension"))


def _fig6_variant(variant) -> Fig6Table:
    return _build_fig6_table(*variant)


def build_fig6_tables(path, progress=None, *, workers: int | None = None) -> dict:
    """Build every Fig. 6 table variant (one process each, up to every core) and store them with
    provenance at ``path`` (``python -m physics tables --rebuild``)."""
    import time

    t0 = time.perf_counter()
    tables = data.run_pool(_fig6_variant, FIG6_VARIANTS, label="Fig. 6 tables, variants", workers=workers,
                           progress=progress)
    arrays = {}
    for (dm, br), t in zip(FIG6_VARIANTS, tables):
        key = f"{dm}_{br}"
        # log_beta_star is nan where eps_max = 0 (capture); store a finite marker and the mask
        arrays[f"{key}_log_chi"] = t.log_chi
        arrays[f"{key}_eps_max"] = t.eps_max
        arrays[f"{key}_log_beta_star"] = np.nan_to_num(t.log_beta_star, nan=0.0)
        arrays[f"{key}_chi_c"] = np.array([t.chi_c])
    return data.write(path, arrays, {
        "format": FIG6_FORMAT,
        "what": "Fig. 6 universal curves: max over v of eps, and beta at that max, vs chi = beta^3 kappa",
        "paper": "Antypov, Elliott & Hancock, Phys. Rev. E 84, 021303 (2011), Sec. V, Fig. 6",
        "generator": "python -m physics tables --rebuild",
        "variants": [list(v) for v in FIG6_VARIANTS],
        "seconds": round(time.perf_counter() - t0, 1),
    })


#: The data file of the Fig. 6 tables (:mod:`physics.data`).
FIG6_SPEC = data.Spec(
    name="fig6_tables", expect={"format": FIG6_FORMAT, "variants": [list(v) for v in FIG6_VARIANTS]},
    columns=tuple(f"{dm}_{br}_{c}" for dm, br in FIG6_VARIANTS for c in ("log_chi", "eps_max", "log_beta_star",
                                                                           "chi_c")),
    build=build_fig6_tables, what="the Fig. 6 tables", cpu_seconds=80.0)


@functools.lru_cache(maxsize=8)
def fig6_table(damping: str = "eq10", break_at: str = "delta-c") -> Fig6Table:
    """The universal Fig. 6 table of one variant, from the verified data file ``fig6_tables``.

    Measured error against direct maximisation: <= 6e-6 in ``eps_max``, <= 5e-3 relative in the
    velocity of the maximum (``tests/physics/test_cohesion.py``). Loading costs milliseconds; a missing or
    stale file is rebuilt into the user's cache directory (about 40 s on two cores, progress on
    stderr). A variant that is not tabulated (``damping="critical"``) is integrated (about 15 s).
    """
    V.choice("damping", damping, DAMPINGS)
    V.choice("break_at", break_at, BREAK_RULES)
    if (damping, break_at) not in FIG6_VARIANTS:
        return _build_fig6_table(damping, break_at)
    arrays = data.load(FIG6_SPEC).arrays
    key = f"{damping}_{break_at}"
    em = arrays[f"{key}_eps_max"]
    lb = np.where(em > 0, arrays[f"{key}_log_beta_star"], np.nan)
    return Fig6Table(arrays[f"{key}_log_chi"], em, lb, float(arrays[f"{key}_chi_c"][0]), damping, break_at)


def fig6(gamma, *, d: float, target: str = "free-sphere", E: float, nu: float, rho: float, D: float,
         adhesion_convention: str = "surface-energy", damping: str = "eq10", break_at: str = "delta-c",
         method: str = "direct"):
    """Maximum restitution over velocity and the velocity of that maximum (Fig. 6), SI.

    Parameters
    ----------
    gamma : array_like
        Surface energies [J/m^2], ``>= 0``.
    d : float
        Diameter [m].
    method : {"direct", "table"}
        ``direct`` maximises for each gamma; ``table`` interpolates :func:`fig6_table`.

    Returns
    -------
    (eps_max, v_star) : ndarrays shaped like ``gamma`` (``v_star`` [m/s] is nan where captured).
    """
    V.choice("method", method, ("direct", "table"))
    g = np.asarray(gamma, dtype=float)
    for x in g.ravel():
        jkr.work_of_adhesion(x, adhesion_convention)
    geom = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    D = V.material("D", D)
    factor = jkr.ADHESION_CONVENTIONS[adhesion_convention]
    chis = np.vectorize(lambda gg: chi(geom, D, factor * gg))(g)
    if method == "table":
        e, b = fig6_table(damping, break_at)(chis)
    else:
        pairs = [max_restitution(float(c), damping=damping, break_at=break_at) for c in chis.ravel()]
        e = np.array([p[0] for p in pairs]).reshape(g.shape)
        b = np.array([p[1] for p in pairs]).reshape(g.shape)
    # beta = c k^(-3/5) v^(1/5)  =>  v = (beta / (c k^(-3/5)))^5
    with np.errstate(invalid="ignore"):
        v_star = (b / (geom.c(D) * geom.k**-0.6)) ** 5 if D > 0 else np.full(g.shape, np.nan)
    return e, v_star
