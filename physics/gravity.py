"""A sphere dropped onto a plane under gravity: rebounds, cutoff and settling (Sec. IV B, Fig. 5a).

Gravity adds a constant term to the HKK equation of motion (eq. 7, overlap ``delta`` positive into
the plane, a positive force repels)

.. math:: \\ddot\\delta = -k\\,\\delta^{3/2} - c\\,\\sqrt{\\delta}\\,\\dot\\delta + g,
          \\qquad \\delta(0) = 0,\\ \\dot\\delta(0) = v,

with ``k = 4 E_eff sqrt(r_eff)/(3 m_eff)`` and ``c = D sqrt(r_eff)/m_eff``
(:class:`physics.geometry.ContactGeometry`). In the velocity-dependent units of
:mod:`physics.reduced` (``L = (v^2/k)^(2/5)``, ``T = L/v``) it reads

.. math:: x'' = -x^{3/2} - \\beta\\sqrt{x}\\,x' + G, \\qquad
          \\beta = c\\,k^{-3/5} v^{1/5}, \\qquad G = g\\,T^2/L = g\\,k^{-2/5} v^{-6/5}.

Check of ``G``: ``[k^-2/5] = m^1/5 s^4/5``, ``[v^-6/5] = m^-6/5 s^6/5``, times ``[g] = m s^-2``:
a pure number. ``G = x_0^{3/2}``, where ``x_0 = delta_0 / L`` is the reduced equilibrium overlap
(the force balance ``m g = (4/3) E_eff sqrt(r_eff) delta_0^{3/2}``, i.e. ``delta_0 = (g/k)^{2/3}``).
Gravity is the second dimensionless group: ``eps`` now depends on ``(beta, G)``, and because
``beta ~ v^{1/5}`` while ``G ~ v^{-6/5}`` the two cannot be folded into one rescaling of ``v``:
Table II no longer holds and the Fig. 5a curves change shape with ``d``.

The end of contact is the force criterion of Sec. III C: the *contact* force (elastic plus
dissipative, gravity excluded) returns to zero, ``x^{3/2} + beta sqrt(x) x' = 0`` with ``x' < 0``.
The sphere then flies freely. It may separate while still overlapped (``x_end > 0``); it clears the
surface (``delta = 0``) only if ``eps^2 > 2 G x_end`` (energy in flight: ``v_clear^2 = (eps v)^2 -
2 g delta_end``), and it then lands again at ``v_next = v_clear``. A bounce therefore has two
restitution coefficients: ``eps`` at separation (force zero, still deformed) and ``eps_rebound =
v_clear / v`` from the rebound, what a drop test measures (``sqrt(h/H)``); they differ by tens of per
cent on the late bounces of a small sphere, where ``2 G x_end`` is comparable to ``eps^2``.
Between separation and clearing the contact force stays zero (``x' + x/beta`` is convex in time during flight and starts at zero,
so it stays negative if the sphere clears). If the force has not returned to zero by the time the energy
falls to zero or below, the sphere can never clear the surface and stays in contact for good: in
contact ``E = x'^2/2 + (2/5) x^{5/2} - G x`` only decreases (``dE/dt = -beta sqrt(x) x'^2``), and
clearing needs ``eps^2 > 2 G x_end``, i.e. ``E > (2/5) x_end^{5/2} >= 0`` at separation. The motion is
then a damped oscillation (or, for large ``beta``, a creep) towards ``x_0``, where
``E = -(3/5) x_0^{5/2} < 0``, so this event always comes.

Every damping law of :mod:`physics.laws` (``F_dis = K delta^alpha ddelta``) gets the same treatment:
divided by ``m_eff`` and by the acceleration scale ``L/T^2 = k^(2/5) v^(6/5)`` of the collision,

.. math:: x'' = -x^{3/2} - b\\,x^{\\alpha}x' + G, \\qquad
          b = \\frac{K}{m_\\mathrm{eff}}\\,k^{-2(1+\\alpha)/5}\\,v^{(4\\alpha-1)/5}, \\qquad
          G = g\\,k^{-2/5} v^{-6/5},

(the no-gravity reduction of :mod:`physics.laws` plus the weight): ``G`` is the same group for every
law, since gravity does not touch the contact force. The force criterion is
``x^{3/2-alpha} + b x' = 0``, the energy ``x'^2/2 + (2/5) x^{5/2} - G x`` decreases at the rate
``b x^alpha x'^2`` and clearing needs ``eps^2 > 2 G x_end`` as above; with ``eps = x_end^{3/2-alpha}/b``
at separation, clearing needs ``x_end > X_c = (2 G b^2)^{1/(2 - 2 alpha)}`` (``2 G b^2`` for HKK), which
sets the sharper sticking barrier of :func:`_integrate`. The first touch is analytic in ``s`` with
``t = s^m`` (:attr:`physics.laws.ReducedForm.m`). A law carries ``gravity=True`` in the registry when
this is defined for it (:func:`gravity_laws`).

Direct integration is used, not a 2-D table in ``(beta, G)``: one contact costs ~3 ms at
``rtol = 1e-10`` (2-core machine; bound checked in ``tests/physics/test_gravity.py``). A whole drop
(1-33 rebounds for MCC, d = 0.1-10 mm) takes 0.08-0.18 s, a 100-point Fig. 5a curve 0.27-0.5 s;
a 30-point curve is ~0.1 s. A table would have to resolve the rebound/stick boundary
``G_c(beta)``, where ``eps`` falls steeply to the cutoff; not done (measurements in
``assets/findings-sec4.md``).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from . import _validate as V
from . import laws as _laws
from .api import Collision, Material
from .geometry import ContactGeometry
from .reduced import length_scale, time_scale

__all__ = [
    "STANDARD_GRAVITY",
    "GravityContact",
    "Rebound",
    "DropResult",
    "SettleTrace",
    "GravityCurve",
    "gravity_group",
    "equilibrium_overlap",
    "solve_contact_gravity",
    "drop",
    "DropCost",
    "drop_cost",
    "bounce_series",
    "DROP_MAX_REBOUNDS",
    "V_SEARCH_MAX",
    "cutoff_velocity",
    "restitution_with_gravity",
    "settle",
    "gravity_laws",
    "check_gravity_law",
]

#: Default bound on the rebounds :func:`drop` integrates one by one: one contact costs ~4 ms on an
#: idle 2-core machine (~30 ms when it is shared seven-fold), so ~1 s (~6 s); beyond it the rest of
#: the series is summed on the master curve (:func:`bounce_series`) and reported as the remainder.
DROP_MAX_REBOUNDS = 200
#: The cutoff search gives up above this impact velocity [m/s] (``v_cutoff = inf`` then: no rebound
#: at any velocity up to it; far beyond it neither a Hertz contact nor Newtonian mechanics apply).
V_SEARCH_MAX = 1e8

#: Standard gravity [m/s^2] (CGPM 1901, exact). The paper's ``sqrt(2 g H) = 4.43 m/s`` at
#: ``H = 1 m`` holds for any ``g`` between 9.79 and 9.83.
STANDARD_GRAVITY = 9.80665


def gravity_laws() -> tuple[str, ...]:
    """The registered damping laws for which the ball drop is defined (``gravity=True``)."""
    return tuple(n for n, lw in _laws.LAWS.items() if lw.gravity)


def check_gravity_law(damping: str) -> "_laws.DampingLaw":
    """The law ``damping``, or ``ValueError`` naming it and the laws the ball drop supports."""
    lw = _laws.get(damping)
    if not lw.gravity:
        raise ValueError(f"damping = {damping!r} has no ball drop with gravity; valid: "
                         f"{', '.join(gravity_laws())}")
    return lw


def gravity_group(geom: ContactGeometry, v, g: float = STANDARD_GRAVITY):
    """The gravity group ``G = g k^(-2/5) v^(-6/5)`` [-] (``= (delta_0 / L)^(3/2)``).

    Parameters
    ----------
    geom : ContactGeometry
    v : array_like
        Impact velocity [m/s].
    g : float
        Gravitational acceleration [m/s^2].
    """
    v = np.asarray(v, dtype=float)
    return g * geom.k**-0.4 * v**-1.2


def equilibrium_overlap(geom: ContactGeometry, g: float = STANDARD_GRAVITY) -> float:
    """Static overlap ``delta_0`` [m] of a sphere resting on the target under gravity.

    .. math:: m_\\mathrm{eff} g = \\tfrac43 E_\\mathrm{eff}\\sqrt{r_\\mathrm{eff}}\\,\\delta_0^{3/2}
              \\;\\Rightarrow\\; \\delta_0 = (g/k)^{2/3}

    (eq. 2 balanced against the weight; for the plane ``m_eff = m``).
    """
    return (g / geom.k) ** (2.0 / 3.0)


@dataclass(frozen=True)
class GravityContact:
    """One contact of a sphere with a plane under gravity, reduced units (unit ``L``, ``T``, ``v``).

    Attributes
    ----------
    beta, G : float
        The two groups (``beta``: the law's damping group ``b``).
    separates : bool
        True if the contact force returned to zero (force criterion) while the energy was still
        positive.
    clears : bool
        True if, after separating, the sphere also clears the surface (``eps^2 > 2 G x_end``):
        a genuine rebound.
    eps : float
        ``-x'`` at separation (``nan`` if it does not separate): eps *at separation*, where the contact
        force is zero and the bodies are still deformed.
    eps_rebound : float
        ``sqrt(eps^2 - 2 G x_end)``: eps *from the rebound*, the speed back at ``delta = 0`` after the
        climb against gravity over the impact speed; the ratio of the next impact velocity to this
        one, ``sqrt(h/H)`` of a ball drop: what a drop test measures (``nan`` if it does not clear).
    tau : float
        Reduced contact time: to separation, or to the moment sticking became certain (0 when the
        energy barrier proves it at first touch).
    x_max, x_end : float
        Maximum overlap (``nan`` when sticking is proven at first touch and nothing is integrated);
        overlap at separation (``nan`` if none).
    work : float
        Dissipated work per unit mass, ``int b x^alpha x'^2 dt`` (unit ``v^2``).
    law : str
        The damping law (:data:`physics.laws.LAWS`).
    """

    beta: float
    G: float
    separates: bool
    clears: bool
    eps: float
    eps_rebound: float
    tau: float
    x_max: float
    x_end: float
    work: float
    law: str = "hkk"

    @property
    def energy_residual(self) -> float:
        """Energy balance ``1/2 - W - (eps^2/2 + (2/5) x_end^(5/2) - G x_end)`` (0 up to the tolerance)."""
        if not self.separates:
            return float("nan")
        e = 0.5 * self.eps**2 + 0.4 * self.x_end**2.5 - self.G * self.x_end
        return 0.5 - self.work - e


def _integrate(b: float, G: float, *, rtol: float, settle: bool = False, s_end: float | None = None,
               dense: bool = False, form: "_laws.ReducedForm | None" = None):
    """Integrate ``x'' = -x^{3/2} - b x^alpha x' + G`` with ``t = s^m`` and the scaling of integrate.py.

    ``form`` is the law's :class:`physics.laws.ReducedForm` (default HKK's). Events (unless
    ``settle``): 0 the contact force returns to zero (terminal), 1 the turning point, 2 the energy
    ``x'^2/2 + (2/5) x^{5/2} - G x`` falls below the sticking barrier (terminal: the sphere can no
    longer clear the surface). With ``settle`` the contact force is clamped at zero and nothing stops
    it. Returns ``(solution, q, m)``: the scaled state is ``X = q x`` at ``S = q t = s^m``.
    """
    form = _laws.FORMS["sqrt"] if form is None else form
    al, m = form.alpha, form.m
    q = max(1.0, b) ** (1.0 / (1.0 + al))
    a = q**-2.5
    bb = b * q ** (-1.0 - al)
    Gq = G / q
    ex = 1.5 - al

    kernel = form.kernel  # the law's reduced kernel (physics.laws), with gravity added

    def rhs(s, y):
        p = y[1]
        ts = m * s ** (m - 1)
        fe, fd = kernel(y[0], p, a, bb)
        f = fe + fd
        if settle and f < 0.0:
            f = 0.0
        return [ts * p, ts * (Gq - f), ts * fd * p]

    if b > 0.0:
        def end(s, y):
            # contact force divided by x^alpha: positive at first touch (x = 0, p = 1)
            x = y[0] if y[0] > 0.0 else 0.0
            return a * x**ex + bb * y[1]
    else:
        def end(s, y):
            # undamped: the force vanishes only with the overlap; X / S is 1 at first touch, 0 at the end
            sm = s**m
            return y[0] / sm if sm > 0.0 else 1.0

    end.terminal = True
    end.direction = -1

    def turn(s, y):
        return y[1]

    turn.direction = -1

    # Clearing needs eps^2 > 2 G x_end at a separation, where x^(3/2 - alpha) + b x' = 0, so
    # x_end > X_c = (2 G b^2)^(1/(2 - 2 alpha)). Once x < X_c and the energy is below the potential
    # U(X_c) = (2/5) X_c^(5/2) - G X_c, the overlap can never again reach X_c: the sphere sticks for
    # good. With L = max(0, U(X_c)) this sharpens the plain "energy <= 0" test, which alone would
    # follow the overdamped creep of large b (a stiff crawl lasting ~ b ln b) to the end.
    X_c = (2.0 * G * b * b) ** (1.0 / (2.0 - 2.0 * al))
    L = max(0.0, 0.4 * X_c * X_c * math.sqrt(X_c) - G * X_c)

    def energy(s, y):
        x = (y[0] if y[0] > 0.0 else 0.0) / q
        # E <= 0 proves sticking anywhere; below X_c the sharper barrier L applies. The function
        # jumps where x crosses X_c, and a root found there is a genuine proof too (E < L, x < X_c).
        return 0.5 * y[1] * y[1] + 0.4 * x * x * math.sqrt(x) - G * x - (L if x < X_c else 0.0)

    energy.terminal = True
    energy.direction = -1
    if L >= 0.5 and not settle:
        return None, q, m  # below the barrier at first touch (E = 1/2): stuck from the start

    if s_end is None:
        # Generous bound on the scaled duration; the energy event always ends a sticking contact
        # (the energy tends to -(3/5) x_0^(5/2) < 0), reaching the bound is an error.
        s_end = (400.0 + 40.0 * math.log1p(b) + 200.0 * q * (1.0 + b) * max(G, 1e-300) ** -0.5) ** (1.0 / m)
    # Settling, the rate decays exponentially for ever: a pure relative tolerance would chase it into
    # subnormal numbers (a strong dashpot reaches them within ten periods); 1e-15 of the impact scale
    # ends that without touching the contact's own accuracy.
    sol = solve_ivp(rhs, (0.0, s_end), [0.0, 1.0, 0.0], method="DOP853", rtol=rtol, atol=1e-15 if settle else 1e-40,
                    events=None if settle else [end, turn, energy], dense_output=dense)
    return sol, q, m


def solve_contact_gravity(beta: float, G: float, *, rtol: float = 1e-10, law: str = "hkk") -> GravityContact:
    """One reduced contact under gravity with the force criterion (see the module docstring).

    Parameters
    ----------
    beta : float
        The law's damping group ``b`` [-], ``>= 0`` (HKK: ``c k^(-3/5) v^(1/5)``; 0: no damping, the
        contact ends with the overlap and conserves energy).
    G : float
        Gravity group ``g k^(-2/5) v^(-6/5)`` [-], ``>= 0``.
    rtol : float
        Relative tolerance of the DOP853 integration.
    law : str
        A damping law of :data:`physics.laws.LAWS` with ``gravity=True`` (:func:`gravity_laws`).
    """
    form = check_gravity_law(law).form
    b = V.nonnegative("beta", beta)
    G = V.nonnegative("G", G)
    rtol = V.in_range("rtol", rtol, 1e-14, 1e-3)
    sol, q, m = _integrate(b, G, rtol=rtol, form=form)
    if sol is None:  # proven stuck at first touch (see _integrate); nothing to integrate
        nan = float("nan")
        return GravityContact(beta=b, G=G, separates=False, clears=False, eps=nan, eps_rebound=nan, tau=0.0,
                              x_max=nan, x_end=nan, work=0.0, law=law)
    if sol.status != 1:
        raise RuntimeError(f"contact under gravity did not end (beta={b!r}, G={G!r}): {sol.message}")
    turn = sol.y_events[1]
    x_max = float(turn[0][0] / q) if len(turn) else float("nan")
    if len(sol.t_events[0]):
        s = sol.t_events[0][0]
        x, p, w = sol.y_events[0][0]
        x_end = max(x, 0.0) / q
        # At the zero of the force x^(3/2 - alpha) + b x' = 0: with strong damping eps = x_end^(3/2 - alpha) / b
        # is tiny (~b^-5/3 for HKK) and the integrated velocity's absolute error (~1e-55 of the impact
        # speed) swamps it above b ~ 1e25, even in sign; the overlap stays accurate to rtol. As in
        # physics.integrate for b > 1.
        eps = x_end ** (1.5 - form.alpha) / b if b > 1.0 else -p
        disc = eps * eps - 2.0 * G * x_end
        clears = disc > 0.0
        return GravityContact(
            beta=b, G=G, separates=True, clears=bool(clears), eps=float(eps),
            eps_rebound=float(math.sqrt(disc)) if clears else float("nan"), tau=float(s**m / q),
            x_max=x_max, x_end=float(x_end), work=float(w), law=law,
        )
    s = sol.t_events[2][0]
    w = sol.y_events[2][0][2]
    nan = float("nan")
    return GravityContact(beta=b, G=G, separates=False, clears=False, eps=nan, eps_rebound=nan,
                          tau=float(s**m / q), x_max=x_max, x_end=nan, work=float(w), law=law)


def _plane_collision(E, nu, rho, d, D, damping="hkk", eps0=None, eta0=None, *, damped=True) -> Collision:
    """The sphere on a plane with the damping law ``damping`` (which must have a ball drop). With
    ``damped`` a law without losses (its parameter at the no-loss value) is refused: it would bounce
    for ever."""
    lw = check_gravity_law(damping)
    lw.check({"D": D, "eps0": eps0, "eta0": eta0})
    col = Collision(Material(E=E, nu=nu, rho=rho, D=0.0 if D is None else D), d=d, target="plane",
                    damping=damping, eps0=eps0, eta0=eta0)
    if damped and not float(col.group(1.0)) > 0.0:
        vals = ", ".join(f"{k} = {v!r}" for k, v in col.values.items())
        raise ValueError(f"{vals} is out of range for a ball drop (damping = {damping!r}): without damping the "
                         "sphere never comes to rest; valid: a damping parameter with losses (D > 0, eta0 > 0 "
                         "or eps0 < 1)")
    return col


@dataclass(frozen=True)
class Rebound:
    """One rebound of a drop, SI units.

    Attributes
    ----------
    v : float
        Impact velocity [m/s].
    eps : float
        Restitution coefficient at separation (force criterion: total contact force zero, the
        sphere still deformed by ``delta_end``) [-].
    eps_rebound : float
        Restitution coefficient from the rebound: the speed back at ``delta = 0`` (after the climb
        against gravity through ``delta_end``) over the impact speed, ``v_next / v = sqrt(h/H)``:
        what a drop test measures from heights or successive impact speeds [-]. Always below ``eps``;
        the two differ most on the late, slow bounces of a small sphere.
    delta_end : float
        Overlap at separation [m].
    tau : float
        Contact time [s].
    beta, G : float
        The reduced groups of this impact.
    """

    v: float
    eps: float
    eps_rebound: float
    delta_end: float
    tau: float
    beta: float
    G: float


@dataclass(frozen=True)
class DropResult:
    """A ball drop onto a plane (Fig. 5a circles), SI units.

    Attributes
    ----------
    H : float
        Drop height [m] (first impact at ``sqrt(2 g H)``).
    rebounds : tuple of Rebound
        Every impact after which the sphere left the plane.
    v_final : float
        The impact velocity [m/s] after which the sphere stayed in contact.
    v_cutoff : float
        Cutoff impact velocity [m/s]: below it the sphere never leaves the plane (``inf``: no rebound
        at any impact velocity up to :data:`V_SEARCH_MAX`).
    delta_0 : float
        Equilibrium overlap [m] about which the sphere finally oscillates.
    energy_dissipated : float
        Work of the dissipative force per unit mass over the rebounds (not the final contact)
        [J/kg]. With the elastic energy ``(2/5) k delta_end^(5/2)`` left behind at each separation it
        accounts for ``g H - v_final^2 / 2``.
    g : float
        Gravitational acceleration used [m/s^2].
    stopped : str
        Why the rebound list ends: ``"rest"`` (the impact at ``v_final`` stays in contact: the whole
        series), ``"max_rebounds"`` or ``"h_min"`` (the stated bound was reached; ``v_final`` is then
        the next impact velocity and ``remaining`` estimates the rest).
    remaining : float
        Rebounds still to come after the list, an upper estimate on the master curve
        (:func:`bounce_series`; 0 when at rest).
    remaining_time : float
        Their total flight time [s] (estimate, as ``remaining``; the series converges).
    """

    H: float
    rebounds: tuple
    v_final: float
    v_cutoff: float
    delta_0: float
    energy_dissipated: float
    g: float
    stopped: str = "rest"
    remaining: float = 0.0
    remaining_time: float = 0.0

    @property
    def complete(self) -> bool:
        """True if every rebound was integrated (the sphere came to rest)."""
        return self.stopped == "rest"

    def to_dict(self) -> dict:
        """The CLI's JSON object: ``{"rebounds": [{"v", "eps", "eps_rebound"}, ...], "v_cutoff", ...}`` (SI).

        Per bounce, ``eps`` is at separation and ``eps_rebound`` from the rebound (:class:`Rebound`).

        Strict JSON: a cutoff above :data:`V_SEARCH_MAX` is ``null`` with ``v_cutoff_above``.
        """
        out = {
            "rebounds": [{"v": r.v, "eps": r.eps, "eps_rebound": r.eps_rebound} for r in self.rebounds],
            "n_rebounds": len(self.rebounds),
            "v_cutoff": self.v_cutoff if math.isfinite(self.v_cutoff) else None,
            "delta_0": self.delta_0,
            "v_final": self.v_final,
            "H": self.H,
            "g": self.g,
            "stopped": self.stopped,
            "remaining": self.remaining if math.isfinite(self.remaining) else None,
            "remaining_time": self.remaining_time if math.isfinite(self.remaining_time) else None,
        }
        if not math.isfinite(self.v_cutoff):
            out["v_cutoff_above"] = V_SEARCH_MAX
        return out


def _contact_at(col: Collision, v: float, g: float, rtol: float) -> GravityContact:
    geom = col.geometry
    return solve_contact_gravity(float(col.group(v)), float(gravity_group(geom, v, g)), rtol=rtol,
                                 law=col.damping)


def cutoff_velocity(*, E: float, nu: float, rho: float, d: float, D: float | None = None,
                    g: float = STANDARD_GRAVITY, rtol: float = 1e-10, xtol: float = 1e-6,
                    damping: str = "hkk", eps0: float | None = None, eta0: float | None = None) -> float:
    """The impact velocity [m/s] below which a sphere dropped on a plane does not rebound.

    Found by bisection in ``ln v`` on "clears the surface" (:class:`GravityContact`), to relative
    precision ``xtol``; at most ~100 contact integrations. ``inf`` if the sphere does not rebound at
    any impact velocity up to :data:`V_SEARCH_MAX` (a tiny or strongly damped sphere).
    Parameters as :func:`drop`.
    """
    col = _plane_collision(E, nu, rho, d, D, damping, eps0, eta0, damped=False)
    g = V.positive("g", g, "m/s^2")
    xtol = V.in_range("xtol", xtol, 1e-12, 0.1)
    if float(col.group(1.0)) == 0.0:
        return 0.0
    # bracket: low enough that it sticks, high enough that it rebounds
    lo = hi = math.sqrt(g * equilibrium_overlap(col.geometry, g))
    while _contact_at(col, lo, g, rtol).clears:
        lo /= 4.0
        if lo < 1e-30:
            return 0.0
    while not _contact_at(col, hi, g, rtol).clears:
        if hi >= V_SEARCH_MAX:
            return math.inf
        lo, hi = hi, min(4.0 * hi, V_SEARCH_MAX)
    while hi / lo - 1.0 > xtol:
        mid = math.sqrt(lo * hi)
        if _contact_at(col, mid, g, rtol).clears:
            hi = mid
        else:
            lo = mid
    return math.sqrt(lo * hi)


#: Per-bounce loss ``-ln eps`` below which :func:`bounce_series` sums by an integral: the
#: trapezoidal sum over bounces then differs from the integral by O(rate) relative.
_CONTINUUM_RATE = 1e-2


def bounce_series(*, E: float, nu: float, rho: float, d: float, D: float | None = None, v_from: float, v_to: float,
                  g: float = STANDARD_GRAVITY, points: int = 400,
                  damping: str = "hkk", eps0: float | None = None, eta0: float | None = None) -> tuple[float, float]:
    """Estimated rebounds and flight time [s] from an impact at ``v_from`` down to ``v_to`` [m/s].

    Between impacts ``v_{n+1} = eps(beta(v_n)) v_n`` with ``eps`` from the master curve without
    gravity (``-ln eps`` from ``1 - eps`` at full precision); the flight after an impact at ``v``
    lasts ``2 eps v / g``. While the loss per bounce ``-ln eps`` exceeds 1e-2 the map is iterated
    bounce by bounce; below it (and it only falls as ``v`` does, since ``eps`` decreases with
    ``beta ~ v^(1/5)``) the rest is the integral

    .. math:: n = \\int_{\\ln v_\\mathrm{to}}^{\\ln v}
              \\frac{\\mathrm d\\ln v'}{-\\ln\\varepsilon(\\beta(v'))}, \\qquad
              t = \\int \\frac{2 v'}{g}\\,\\mathrm dn,

    (trapezoidal rule on ``points`` points in ``ln v``). Gravity inside the contact (group ``G``) is
    left out. It only lowers the clearing ratio (measured with :func:`solve_contact_gravity` at
    ``beta = 1e-3 .. 1``, ``G = 1e-8 .. 1e-2``: by ``(1.3 .. 2) beta G``, against a loss
    ``1 - eps ~ 1.15 beta`` per bounce), so the count is an upper estimate: the rebounds near the
    cutoff, where ``G`` is no longer small, end sooner than the map says. Against :func:`drop` for
    a 0.1 mm MCC sphere from 1 cm (tests/physics/test_edge_answers.py): 3, 11, 36, 134 estimated for 3, 10,
    29, 95 rebounds (D = 12000, 3000, 1000, 300 Pa s); the flight time, dominated by the early
    bounces, agrees to 0.2 %.
    ``v_to = 0`` gives ``inf``.
    """
    from .api import collide

    col = _plane_collision(E, nu, rho, d, D, damping, eps0, eta0)
    if v_to <= 0.0:
        return math.inf, math.inf

    def rate(v):
        ome = collide(np.atleast_1d(np.asarray(v, dtype=float)), target="plane", E=E, nu=nu, rho=rho, d=d,
                      D=col.material.D, damping=col.damping, eps0=col.eps0, eta0=col.eta0).one_minus_eps
        return -np.log1p(-np.minimum(ome, 1.0 - 1e-16)).reshape(np.shape(v))

    n = t = 0.0
    v = float(v_from)
    while v > v_to:
        r = float(rate(v))
        if r < _CONTINUUM_RATE:
            break
        v *= math.exp(-r)
        n += 1.0
        t += 2.0 * v / g
    if not v > v_to:
        return n, t
    u = np.linspace(math.log(v_to), math.log(v), int(points))
    vv = np.exp(u)
    dn = 1.0 / rate(vv)
    return n + float(np.trapezoid(dn, u)), t + float(np.trapezoid(2.0 * vv / g * dn, u))


@dataclass(frozen=True)
class DropCost:
    """What a :func:`drop` will cost, known before it starts.

    Attributes
    ----------
    rebounds : float
        Estimated rebounds until the sphere rests, an upper estimate (:func:`bounce_series`; ``inf``
        if ``v_cutoff = 0``).
    contacts : int
        Upper bound on the contact integrations :func:`drop` does with ``max_rebounds`` (the rebounds
        it follows, the final contact and the cutoff search, which is bounded by
        :data:`CUTOFF_MAX_CONTACTS`); ~4 ms each on a 2-core machine.
    truncated : bool
        True if ``max_rebounds`` stops the series before the sphere rests.
    v_cutoff : float
        Cutoff impact velocity [m/s] (already computed; :func:`drop` reuses it).
    """

    rebounds: float
    contacts: int
    truncated: bool
    v_cutoff: float


#: Bound on the contact integrations of :func:`cutoff_velocity` at its default ``xtol`` (bracketing
#: down by 4x to 1e-30 m/s, up by 4x to V_SEARCH_MAX, then bisection in ln v).
CUTOFF_MAX_CONTACTS = 160


@functools.lru_cache(maxsize=256)
def _cutoff_cached(E, nu, rho, d, D, g, rtol, damping="hkk", eps0=None, eta0=None):
    return cutoff_velocity(E=E, nu=nu, rho=rho, d=d, D=D, g=g, rtol=rtol, damping=damping, eps0=eps0, eta0=eta0)


def drop_cost(*, E: float, nu: float, rho: float, d: float, D: float | None = None, H: float | None = None,
              g: float = STANDARD_GRAVITY, max_rebounds: int = DROP_MAX_REBOUNDS,
              rtol: float = 1e-10,
              damping: str = "hkk", eps0: float | None = None, eta0: float | None = None) -> DropCost:
    """A-priori cost of :func:`drop` with the same arguments (one cutoff search, ~0.1-0.5 s).

    A caller with a time budget calls this first and refuses, or lowers ``max_rebounds``, before
    starting the drop: the drop's rebound list then ends at that bound and reports the remainder.
    """
    col = _plane_collision(E, nu, rho, d, D, damping, eps0, eta0)
    H = 100.0 * col.d if H is None else V.positive("H", H, "m")
    g = V.positive("g", g, "m/s^2")
    m = _check_max_rebounds(max_rebounds)
    m_ = col.material
    vc = _cutoff_cached(m_.E, m_.nu, m_.rho, col.d, m_.D, g, float(rtol), col.damping, col.eps0, col.eta0)
    v0 = math.sqrt(2.0 * g * H)
    n = 0.0 if vc >= v0 else bounce_series(E=E, nu=nu, rho=rho, d=d, D=D, v_from=v0, v_to=vc, g=g,
                                                    damping=damping, eps0=eps0, eta0=eta0)[0]
    follow = m if not math.isfinite(n) else min(m, int(math.ceil(n)) + 1)
    return DropCost(rebounds=n, contacts=int(follow + 1 + CUTOFF_MAX_CONTACTS), truncated=bool(n > m),
                    v_cutoff=vc)


#: Largest ``max_rebounds`` accepted (~1 hour of integration).
MAX_REBOUNDS_LIMIT = 1_000_000


def _check_max_rebounds(max_rebounds) -> int:
    if not (isinstance(max_rebounds, (int, np.integer)) and 0 <= max_rebounds <= MAX_REBOUNDS_LIMIT):
        raise ValueError(f"max_rebounds = {max_rebounds!r} is out of range; valid range: integers in "
                         f"[0, {MAX_REBOUNDS_LIMIT}]")
    return int(max_rebounds)


def drop(*, E: float, nu: float, rho: float, d: float, D: float | None = None, H: float | None = None,
         g: float = STANDARD_GRAVITY, max_rebounds: int = DROP_MAX_REBOUNDS, h_min: float | None = None,
         rtol: float = 1e-10, progress=None,
         damping: str = "hkk", eps0: float | None = None, eta0: float | None = None) -> DropResult:
    """Drop a sphere on a plane of the same material from height ``H`` and follow its rebounds.

    Each impact is one :func:`solve_contact_gravity`; between impacts the flight is ballistic, so the
    next impact velocity is ``v_{n+1} = sqrt(eps_n^2 v_n^2 - 2 g delta_end,n)``. The cost is bounded
    before it starts (:func:`drop_cost`): at most ``max_rebounds`` rebounds are integrated; if the
    sphere still bounces then (a nearly elastic sphere bounces thousands of times), or its rebound
    height falls below ``h_min``, the list stops there and the result states it
    (``DropResult.stopped``) with the rest of the series estimated (``remaining``,
    :func:`bounce_series`). A sphere that does not rebound at all is a result with no rebounds.

    Parameters
    ----------
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio [-].
    rho : float
        Density [kg/m^3].
    d : float
        Sphere diameter [m].
    D : float, optional
        Damping constant of eq. 5 [Pa s], ``> 0`` (read by ``damping="hkk"``).
    damping : str
        The damping law (:data:`physics.laws.LAWS`; one with a ball drop, :func:`gravity_laws`).
    eps0, eta0 : float, optional
        The law's own parameter where it reads one instead of ``D`` (see :class:`physics.api.Collision`).
    H : float, optional
        Drop height [m] of the lowest point of the sphere above the plane; default ``100 d``
        (Sec. IV B).
    g : float
        Gravitational acceleration [m/s^2].
    max_rebounds : int
        Rebounds integrated at most (default :data:`DROP_MAX_REBOUNDS`).
    h_min : float, optional
        Stop once a rebound rises less than this height [m].
    progress : callable, optional
        Called as ``progress(n, v)`` after each rebound ``n`` with the next impact velocity ``v``.
    """
    col = _plane_collision(E, nu, rho, d, D, damping, eps0, eta0)
    H = 100.0 * col.d if H is None else V.positive("H", H, "m")
    g = V.positive("g", g, "m/s^2")
    m = _check_max_rebounds(max_rebounds)
    h_min = None if h_min is None else V.positive("h_min", h_min, "m")
    geom = col.geometry
    v = math.sqrt(2.0 * g * H)
    out = []
    work = 0.0
    stopped = "rest"
    while True:
        if len(out) >= m:
            stopped = "max_rebounds"
            break
        r = _contact_at(col, v, g, rtol)
        if not r.clears:
            break
        work += r.work * v * v
        L = float(length_scale(geom, v))
        T = float(time_scale(geom, v))
        out.append(Rebound(v=v, eps=r.eps, eps_rebound=r.eps_rebound, delta_end=r.x_end * L, tau=r.tau * T,
                           beta=r.beta, G=r.G))
        v = r.eps_rebound * v
        if progress is not None:
            progress(len(out), v)
        if h_min is not None and v * v / (2.0 * g) < h_min:
            stopped = "h_min"
            break
    m_ = col.material
    vc = _cutoff_cached(m_.E, m_.nu, m_.rho, col.d, m_.D, g, float(rtol), col.damping, col.eps0, col.eta0)
    rem = rem_t = 0.0
    if stopped != "rest" and v > vc:
        rem, rem_t = bounce_series(E=E, nu=nu, rho=rho, d=d, D=D, v_from=v, v_to=vc, g=g, damping=damping,
                                   eps0=eps0, eta0=eta0)
    return DropResult(H=H, rebounds=tuple(out), v_final=v, v_cutoff=vc,
                      delta_0=equilibrium_overlap(geom, g), energy_dissipated=work, g=g, stopped=stopped,
                      remaining=rem, remaining_time=rem_t)


@dataclass(frozen=True)
class GravityCurve:
    """``eps(v)`` of a sphere on a plane with gravity (Fig. 5a lines), SI units.

    Attributes
    ----------
    v : ndarray
        Impact velocities [m/s].
    eps : ndarray
        Restitution coefficient (force criterion); ``nan`` where the sphere does not rebound.
    eps_rebound : ndarray
        From the rebound: ``v_next / v`` (``sqrt(h/H)``), the speed back at ``delta = 0`` over the
        impact speed; ``nan`` where it does not rebound.
    rebounds : ndarray of bool
        Where the sphere leaves the plane.
    beta, G : ndarray
        The two reduced groups.
    """

    v: np.ndarray
    eps: np.ndarray
    eps_rebound: np.ndarray
    rebounds: np.ndarray
    beta: np.ndarray
    G: np.ndarray


def restitution_with_gravity(v, *, E: float, nu: float, rho: float, d: float, D: float | None = None,
                             g: float = STANDARD_GRAVITY, rtol: float = 1e-10,
                             damping: str = "hkk", eps0: float | None = None, eta0: float | None = None) -> GravityCurve:
    """``eps(v)`` of single impacts on a plane with gravity (Fig. 5a curves). Parameters as :func:`drop`."""
    v = V.velocities("v", v)
    col = _plane_collision(E, nu, rho, d, D, damping, eps0, eta0)
    g = V.positive("g", g, "m/s^2")
    flat = v.ravel()
    res = [_contact_at(col, float(vi), g, rtol) for vi in flat]
    sh = v.shape
    arr = lambda f: np.array([f(r) for r in res], dtype=float).reshape(sh)  # noqa: E731
    return GravityCurve(
        v=v, eps=np.where(arr(lambda r: r.clears) > 0, arr(lambda r: r.eps), np.nan),
        eps_rebound=arr(lambda r: r.eps_rebound), rebounds=np.array([r.clears for r in res]).reshape(sh),
        beta=arr(lambda r: r.beta), G=arr(lambda r: r.G),
    )


@dataclass(frozen=True)
class SettleTrace:
    """The damped oscillation of a sphere that stays in contact, SI units.

    Attributes
    ----------
    t : ndarray
        Time since the impact [s].
    delta : ndarray
        Overlap [m].
    F_contact : ndarray
        Contact force per unit weight, ``(F_el + F_dis) / (m g)`` [-] (tends to 1).
    delta_0 : float
        Equilibrium overlap [m].
    """

    t: np.ndarray
    delta: np.ndarray
    F_contact: np.ndarray
    delta_0: float


def settle(v: float, *, E: float, nu: float, rho: float, d: float, D: float | None = None, g: float = STANDARD_GRAVITY,
           periods: float = 20.0, points: int = 2000, rtol: float = 1e-10,
           damping: str = "hkk", eps0: float | None = None, eta0: float | None = None) -> SettleTrace:
    """Follow an impact at ``v`` [m/s] below the cutoff as it settles towards ``delta_0``.

    The duration is ``periods`` small-oscillation periods ``2 pi / sqrt((3/2) k sqrt(delta_0))``.
    If the sphere separates (``v`` above the cutoff) a ``ValueError`` names ``v``.
    """
    vv = V.velocity("v", v)
    col = _plane_collision(E, nu, rho, d, D, damping, eps0, eta0)
    g = V.positive("g", g, "m/s^2")
    geom = col.geometry
    form = col.law.form
    b = float(col.group(vv))
    G = float(gravity_group(geom, vv, g))
    r = solve_contact_gravity(b, G, rtol=rtol, law=col.damping)
    if r.separates and r.clears:
        raise ValueError(f"v = {vv!r} m/s is out of range; valid range: below the cutoff "
                         f"(the sphere rebounds at this velocity)")
    d0 = equilibrium_overlap(geom, g)
    L = float(length_scale(geom, vv))
    T = float(time_scale(geom, vv))
    omega = math.sqrt(1.5 * geom.k * math.sqrt(d0))
    t_total = periods * 2.0 * math.pi / omega / T + r.tau
    # the contact force is clamped at zero: it acts only if the sphere separates without clearing
    q = max(1.0, b) ** (1.0 / (1.0 + form.alpha))  # the scaling of _integrate: S = q t = s^m
    m = form.m
    sol, _, _ = _integrate(b, G, rtol=rtol, settle=True, s_end=(t_total * q) ** (1.0 / m), dense=True, form=form)
    s = np.linspace(0.0, (t_total * q) ** (1.0 / m), int(points))
    X = np.maximum(sol.sol(s)[0], 0.0) / q
    P = sol.sol(s)[1]
    f = np.maximum(form.force(X, P, b), 0.0)
    return SettleTrace(t=s**m / q * T, delta=X * L, F_contact=f / G, delta_0=d0)
