"""Integration of one collision in reduced units, with an explicit end of contact (Sec. III C).

The problem (see :mod:`physics.reduced`) is

.. math:: x'' = -x^{3/2} - b\\,x^{\\alpha}\\,x', \\qquad x(0) = 0,\\; x'(0) = 1,

with the exponent ``alpha`` of the law's reduced form (:class:`physics.laws.ReducedForm`: 1/2 for
HKK, eq. 5; 1/4 for eq. 6; 0 for a constant dashpot). The end of the collision is a named choice,
recorded in every result (:data:`CRITERIA`):

``force``
    the total force returns to zero on unloading, ``x^(3/2) + b x^alpha x' = 0`` (Sec. III C, after
    Schwager & Poeschel 2008). After it the force would be attractive, which the model does not allow,
    so the bodies separate with ``eps = -x'`` while still deformed.
``overlap``
    the overlap returns to zero, ``x = 0``: the paper's "incorrect" criterion of Figs. 2 and 3, kept
    for comparison. The damping force acts as an attraction until then.

Numerics (measured in ``tests/physics/test_integrate.py`` and ``tests/benchmarks``):

* The force is not smooth in ``t`` at first touch (``x ~ t - (4/15) b t^(5/2)`` for HKK); with
  ``t = s^m`` (:attr:`physics.laws.ReducedForm.m`: the least ``m`` making ``m alpha`` and ``3m/2``
  integers, so 2 for HKK and for the constant dashpot, 4 for eq. 6) the solution is analytic in
  ``s``, so high-order solvers keep their order. The dashpot's force jumps to ``b`` at first touch
  (``x'' = -b`` there) but is smooth in ``x'``; only Hertz's ``x^(3/2)`` needs the substitution.
* Large damping shrinks the collision: with ``q = max(1, b)^(1/(1+alpha))`` the state is integrated as
  ``X = q x``, ``S = q t``, which keeps every quantity of order one (for HKK the pressed depth is
  ``(3/(2b))^(2/3)``).
* ``1 - eps`` for near-elastic collisions is computed from the energy balance
  ``1 - eps^2 = 2 W + (4/5) x_end^(5/2)``, with the dissipated work ``W`` integrated alongside, so it
  keeps full relative precision where ``1 - eps`` itself would cancel.
* The end is located by the solver's event detection (root of the dense output), not by the nearest
  step.

The paper's own scheme, a fixed-step velocity Verlet (leap-frog), is :func:`solve_fixed_step`; its end
of contact is interpolated linearly between the two steps that bracket the sign change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp

from . import _validate as V
from . import laws as _laws
from .closed_forms import TAU_ELASTIC, X_MAX_ELASTIC
from .reduced import ADAPTIVE_METHODS, CRITERIA

__all__ = [
    "CRITERIA",
    "ADAPTIVE_METHODS",
    "ReducedTrace",
    "ReducedCollision",
    "solve_reduced",
    "solve_fixed_step",
    "check_fixed_step",
    "DT_STABLE",
    "MIN_STEPS_PER_COLLISION",
    "MAX_FIXED_STEPS",
    "NeverSeparates",
    "TAU_ELASTIC",
]

#: Leap-frog is stable for ``dt omega < 2``. The stiffest point of a collision is the largest
#: overlap, where ``omega^2 = d(x^(3/2))/dx = (3/2) sqrt(x_max)``, and damping only lowers ``x_max``
#: below the elastic ``(5/4)^(2/5)`` (eq. 3), so every collision of either law is stable below
#: ``2 / sqrt((3/2) (5/4)^(1/5)) = 1.597`` (the damping half-kick is solved implicitly: no bound).
DT_STABLE = 2.0 / math.sqrt(1.5 * math.sqrt(X_MAX_ELASTIC))
#: Fewer steps per collision do not resolve it at all (the step advisor's coarsest step,
#: :mod:`physics.advisor`): at 4 steps the error of eps is already 1-20 %.
MIN_STEPS_PER_COLLISION = 4
#: Cost bound of one fixed-step call (all velocities together): ~1 s per 1e6 steps in Python.
MAX_FIXED_STEPS = 2_000_000




@dataclass(frozen=True)
class ReducedTrace:
    """Time series of one collision in reduced units (Fig. 1).

    Attributes
    ----------
    t : ndarray
        Reduced time (unit ``T``).
    x, p : ndarray
        Reduced overlap (unit ``L``) and its rate (unit ``v``).
    f_el, f_dis : ndarray
        Elastic and dissipative force per unit mass (unit ``L / T^2``), repulsive positive.
    t_end : float
        Reduced end time.
    w : ndarray or None
        Work done by the damping force per unit mass since first touch (unit ``v^2``), integrated
        alongside the motion (``w' = b x^alpha x'^2``); the initial kinetic energy is ``1/2``.
    """

    t: np.ndarray
    x: np.ndarray
    p: np.ndarray
    f_el: np.ndarray
    f_dis: np.ndarray
    t_end: float
    w: np.ndarray | None = None

    @property
    def f_total(self) -> np.ndarray:
        return self.f_el + self.f_dis


@dataclass(frozen=True)
class ReducedCollision:
    """The outcome of one reduced collision.

    Attributes
    ----------
    group : float
        The dimensionless group ``b`` (``beta`` for HKK).
    law, criterion, method : str
        What was solved, with which end criterion and which method.
    eps : float
        Restitution coefficient ``-x'(t_end)``.
    one_minus_eps : float
        ``1 - eps`` to full relative precision (from the energy balance when ``eps > 1/2``).
    tau : float
        Reduced collision time.
    x_max, t_max : float
        Maximum reduced overlap and when it occurs.
    x_end : float
        Residual reduced overlap at separation (0 for the ``overlap`` criterion).
    nfev : int
        Right-hand-side evaluations (steps for the fixed-step scheme).
    trace : ReducedTrace or None
        The sampled time series (``trace_points > 0``).
    at : callable or None
        With ``dense=True``: ``at(t) -> (x, x')`` at reduced times ``0 <= t <= tau`` (array), the
        solver's dense output (same order as the steps); ``at(t, work=True) -> (x, x', w)`` adds the
        damping work ``w`` of :class:`ReducedTrace`.
    """

    group: float
    law: str
    criterion: str
    method: str
    eps: float
    one_minus_eps: float
    tau: float
    x_max: float
    t_max: float
    x_end: float
    nfev: int
    trace: ReducedTrace | None = field(default=None, repr=False)
    at: object = field(default=None, repr=False, compare=False)


class NeverSeparates(ValueError):
    """The overlap never returns to zero (criterion ``overlap``): the damping holds the bodies."""


def _check(group, law, criterion, form=None):
    g = V.nonnegative("group", group)
    V.choice("criterion", criterion, CRITERIA)
    if form is not None:
        V.choice("form", form, _laws.FORMS)
        return g, _laws.FORMS[form]
    V.choice("law", law, _laws.LAWS)
    return g, _laws.LAWS[law].form


def solve_reduced(
    group: float,
    *,
    law: str = "hkk",
    criterion: str = "force",
    method: str = "DOP853",
    rtol: float = 1e-13,
    trace_points: int = 0,
    dense: bool = False,
    form: str | None = None,
) -> ReducedCollision:
    """Integrate one reduced collision with an adaptive SciPy solver and event location.

    Parameters
    ----------
    group : float
        ``b >= 0`` (``beta`` of :func:`physics.reduced.beta` for HKK).
    law : str
        A name of :data:`physics.laws.LAWS`; its reduced form is integrated.
    criterion : {"force", "overlap"}
    method : {"DOP853", "RK45", "LSODA", "Radau"}
    rtol : float
        Relative tolerance handed to the solver.
    trace_points : int
        If positive, also return a :class:`ReducedTrace` sampled at this many times.
    dense : bool
        Also return the continuous solution ``at(t)`` (:attr:`ReducedCollision.at`).
    form : str, optional
        A key of :data:`physics.laws.FORMS` to integrate instead of ``law``'s (the table builder's
        way: a form is shared by several laws).
    """
    b, lw = _check(group, law, criterion, form)
    if form is not None:
        law = form
    V.choice("method", method, ADAPTIVE_METHODS)
    if b == 0.0:
        criterion_eff = "overlap"  # with no damping both criteria are the same event
    else:
        criterion_eff = criterion
    al, m = lw.alpha, lw.m
    q = max(1.0, b) ** (1.0 / (1.0 + al))
    a = q**-2.5  # elastic coefficient in scaled units
    bb = b * q ** (-1.0 - al)  # damping coefficient in scaled units

    # For strong damping the end condition x + b x' = 0 is a near-cancellation (x' -> -x/b), which
    # makes tau ill-conditioned. With G = x' + (a/bb) X as a state variable (HKK, force criterion)
    # the end is G = 0 exactly and eps = (a/bb) X_end carries no cancellation.
    gform = lw.linear_end and criterion_eff == "force" and b > 1.0
    mu = a / bb if gform else 0.0
    # The same for any alpha <= 1/2 with an explicit solver: G = x' + (a/bb) X^(3/2 - alpha), the
    # force over bb X^alpha, obeys G' = -bb X^alpha G + (a/bb)(3/2 - alpha) X^(1/2 - alpha) x'.
    hform = (not gform and criterion_eff == "force" and b > 1.0 and al <= 0.5
             and method in ("DOP853", "RK45"))
    if hform:
        mu = a / bb
        ex = 1.5 - al
        kernel = lw.kernel

        def rhs(s, y):
            x, G = y[0], y[1]
            xp = x if x > 0.0 else 0.0
            ts = m * s ** (m - 1)
            p = G - mu * xp**ex
            _, d = kernel(xp, 1.0, 0.0, bb)  # bb X^alpha
            return [ts * p, ts * (mu * ex * xp ** (0.5 - al) * p - d * G), ts * d * p * p]

        def end(s, y):
            return y[1]

        def turn(s, y):
            x = y[0] if y[0] > 0.0 else 0.0
            return y[1] - mu * x**ex

        jac = None
    elif gform:
        def rhs(s, y):
            x, G = y[0], y[1]
            xp = x if x > 0.0 else 0.0
            ts = m * s ** (m - 1)
            p = G - mu * x
            r = math.sqrt(xp)
            return [ts * p, ts * (mu * p - bb * r * G), ts * bb * r * p * p]

        def jac(s, y):
            x, G = y[0], y[1]
            ts = m * s ** (m - 1)
            p = G - mu * x
            if x <= 0.0:
                return [[-ts * mu, ts, 0.0], [-ts * mu * mu, ts * mu, 0.0], [0.0, 0.0, 0.0]]
            r = math.sqrt(x)
            return [
                [-ts * mu, ts, 0.0],
                [ts * (-mu * mu - 0.5 * bb * G / r), ts * (mu - bb * r), 0.0],
                [ts * bb * (0.5 * p * p / r - 2.0 * mu * r * p), 2.0 * ts * bb * r * p, 0.0],
            ]

        def end(s, y):
            return y[1]

        def turn(s, y):
            return y[1] - mu * y[0]
    else:
        kernel = lw.kernel

        def rhs(s, y):
            p = y[1]
            ts = m * s ** (m - 1)
            fe, d = kernel(y[0], p, a, bb)
            return [ts * p, -ts * (fe + d), ts * d * p]

        def jac(s, y):
            x, p = y[0], y[1]
            ts = m * s ** (m - 1)
            if x <= 0.0:
                return [[0.0, ts, 0.0], [0.0, -ts * bb if al == 0.0 else 0.0, 0.0],
                        [0.0, 2.0 * ts * bb * p if al == 0.0 else 0.0, 0.0]]
            xa = x**al
            return [
                [0.0, ts, 0.0],
                [-ts * (1.5 * a * math.sqrt(x) + bb * al * xa / x * p), -ts * bb * xa, 0.0],
                [ts * bb * al * xa / x * p * p, 2.0 * ts * bb * xa * p, 0.0],
            ]

        if criterion_eff == "force":
            def end(s, y):
                x = y[0] if y[0] > 0.0 else 0.0
                return a * x ** (1.5 - al) + bb * y[1]
        else:
            def end(s, y):
                # x / t is 1 at first touch and 0 at separation: no spurious root at s = 0.
                sm = s**m
                return y[0] / sm if sm > 0.0 else 1.0

        def turn(s, y):
            return y[1]

    end.terminal = True
    end.direction = -1
    turn.direction = -1

    # Generous bounds on the scaled duration; reaching them is reported, never silently accepted.
    if criterion_eff == "force":
        S_max = 200.0 + 20.0 * math.log1p(b)
    else:
        S_max = 200.0 + 50.0 * q * max(b, 1.0) ** 2 * (1.0 + math.log1p(b))
    kwargs = dict(method=method, rtol=rtol, atol=1e-40, events=(end, turn),
                  dense_output=trace_points > 0 or dense)
    if method in ("Radau", "LSODA"):
        kwargs["jac"] = jac
        kwargs["atol"] = 1e-30
    sol = solve_ivp(rhs, (0.0, S_max ** (1.0 / m)), [0.0, 1.0, 0.0], **kwargs)
    if sol.status == 0 and criterion_eff == "overlap" and sol.y[1, -1] < 0.0 and sol.y[0, -1] > 0.0:
        raise NeverSeparates(
            f"group = {b!r} with criterion = 'overlap' and damping = {law!r}: the overlap does not return "
            f"to zero (the damping holds the bodies, x = {sol.y[0, -1] / q:.3g} L still creeping at the "
            f"bound t = {S_max / q:.3g} T); valid: criterion = 'force', or a smaller group"
        )
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        raise RuntimeError(
            f"collision did not end within the integration bound (group={b!r}, law={law}, "
            f"criterion={criterion}, method={method}): {sol.message}"
        )
    s_end = sol.t_events[0][0]
    x_end, p_end, w_end = sol.y_events[0][0]
    if gform:
        p_end = -mu * x_end
    elif hform:
        p_end = -mu * max(x_end, 0.0) ** ex
    if criterion_eff == "overlap":
        x_end = 0.0
    x_end = max(x_end, 0.0)
    eps = -p_end
    if len(sol.t_events[1]):
        s_turn = sol.t_events[1][0]
        x_max = sol.y_events[1][0][0] / q
        t_max = s_turn**m / q
    else:  # pragma: no cover - missed only above the form's direct_max, which physics.api refuses by name
        raise RuntimeError("no turning point found")
    if eps > 0.5:
        one_minus = (2.0 * w_end + 0.8 * a * x_end**2.5) / (1.0 + eps)
        # eps from the same energy balance, not from the integrated velocity: the dissipated work
        # W >= 0 (its integrand b sqrt(x) x'^2 is never negative) and x_end >= 0, so 1 - eps >= 0
        # and eps <= 1 by construction; without damping W is identically 0 (the integrand is
        # multiplied by b = 0) and x_end = 0, so eps = 1 exactly, where the solver's velocity would
        # carry its own truncation error (1 + 2e-13 for DOP853). The two agree to that error.
        eps = 1.0 - one_minus
    else:
        one_minus = 1.0 - eps
    tr = None
    if trace_points > 0:
        ss = np.linspace(0.0, s_end**m, int(trace_points)) ** (1.0 / m)
        ys = sol.sol(ss)
        X = np.maximum(ys[0], 0.0)
        P = ys[1] - mu * ys[0] if gform else (ys[1] - mu * np.maximum(ys[0], 0.0) ** ex if hform else ys[1])
        W = np.array(ys[2], dtype=float)
        X[-1], P[-1], W[-1] = x_end, p_end, w_end
        # forces per unit mass in reduced (unscaled) units: x^(3/2) and b x^alpha x'
        x = X / q
        tr = ReducedTrace(
            t=ss**m / q, x=x, p=P, f_el=x**1.5, f_dis=lw.dissipative(x, P, b), t_end=s_end**m / q, w=W
        )
    at = None
    if dense:
        dsol = sol.sol

        def at(t, work=False):
            ss = np.clip(q * np.asarray(t, dtype=float), 0.0, s_end**m) ** (1.0 / m)
            ys = dsol(np.ravel(ss))
            P = ys[1] - mu * ys[0] if gform else (ys[1] - mu * np.maximum(ys[0], 0.0) ** ex if hform else ys[1])
            out = np.maximum(ys[0], 0.0).reshape(ss.shape) / q, P.reshape(ss.shape)
            return (*out, ys[2].reshape(ss.shape)) if work else out
    return ReducedCollision(
        group=b, law=law, criterion=criterion, method=method, eps=float(eps),
        one_minus_eps=float(one_minus), tau=float(s_end**m / q), x_max=float(x_max),
        t_max=float(t_max), x_end=float(x_end / q), nfev=int(sol.nfev), trace=tr, at=at,
    )


def check_fixed_step(dt: float, tau: np.ndarray) -> None:
    """Refuse a reduced step ``dt`` the scheme cannot take for collisions of reduced length ``tau``.

    Raises ``ValueError`` naming ``dt`` if it exceeds the stability bound :data:`DT_STABLE`, if it
    gives fewer than :data:`MIN_STEPS_PER_COLLISION` steps in the shortest collision, or if all
    collisions together need more than :data:`MAX_FIXED_STEPS` steps (the cost bound).
    """
    tau = np.asarray(tau, dtype=float).ravel()
    if tau.size == 0:
        return
    hi = min(DT_STABLE, float(tau.min()) / MIN_STEPS_PER_COLLISION)
    lo = float(tau.sum()) / MAX_FIXED_STEPS
    if dt > hi:
        why = ("the leap-frog stability bound 2/omega_max" if hi == DT_STABLE else
               f"{MIN_STEPS_PER_COLLISION} steps in the shortest collision (tau* = {tau.min():.4g} T)")
        raise ValueError(f"dt = {dt:g} T is too coarse for method = 'verlet'; valid range: dt <= {hi:.4g} T "
                         f"({why})")
    if dt < lo:
        raise ValueError(f"dt = {dt:g} T needs {tau.sum() / dt:.3g} fixed steps; valid range: dt >= {lo:.3g} T "
                         f"(at most {MAX_FIXED_STEPS:g} steps per call); use method = 'table' or 'direct' "
                         "for accuracy")
    return


def solve_fixed_step(
    group: float,
    *,
    dt: float,
    law: str = "hkk",
    criterion: str = "force",
    max_steps: int = 50_000_000,
) -> ReducedCollision:
    """The paper's scheme: velocity Verlet (leap-frog) with a fixed reduced step ``dt`` (Sec. II).

    The damping force is linear in the velocity, so the closing half-kick is solved exactly for the
    new velocity (the usual semi-implicit treatment; the scheme stays explicit in position). The end
    of contact is the linear interpolation between the two steps that bracket the sign change of the
    end function; ``eps`` and ``tau`` are interpolated the same way.

    Parameters
    ----------
    group : float
        ``b >= 0``.
    dt : float
        Reduced time step (unit ``T``); ``TAU_ELASTIC / dt`` steps span an elastic collision.
    """
    b, lw = _check(group, law, criterion)
    dt = V.positive("dt", dt)
    crit = "overlap" if b == 0.0 else criterion
    al = lw.alpha
    x, p, t = 0.0, 1.0, 0.0
    x_max, t_max = 0.0, 0.0

    def acc_parts(x):
        # the kernel at unit rate: the damping is linear in the rate, so (f_el, coefficient)
        return lw.kernel(x, 1.0, 1.0, b)

    def endf(x, p):
        xp = x if x > 0.0 else 0.0
        return xp ** (1.5 - al) + b * p if crit == "force" else x

    fe, cd = acc_parts(x)
    a_n = -(fe + cd * p)
    # The overlap's end function is 0 at first touch; any positive start value keeps that root out.
    g_old = endf(x, p) if crit == "force" else 1.0
    for n in range(1, max_steps + 1):
        p_half = p + 0.5 * dt * a_n
        x_new = x + dt * p_half
        fe, cd = acc_parts(x_new)
        p_new = (p_half - 0.5 * dt * fe) / (1.0 + 0.5 * dt * cd)
        a_n = -(fe + cd * p_new)
        g_new = endf(x_new, p_new)
        if x_new > x_max:
            x_max, t_max = x_new, t + dt
        if g_new <= 0.0 < g_old:
            th = g_old / (g_old - g_new)
            t_end = t + th * dt
            p_end = p + th * (p_new - p)
            x_end = 0.0 if crit == "overlap" else max(x + th * (x_new - x), 0.0)
            eps = -p_end
            return ReducedCollision(
                group=b, law=law, criterion=criterion, method="verlet", eps=float(eps),
                one_minus_eps=float(1.0 - eps), tau=float(t_end), x_max=float(x_max),
                t_max=float(t_max), x_end=float(x_end), nfev=n,
            )
        x, p, t, g_old = x_new, p_new, t + dt, g_new
    raise RuntimeError(f"fixed-step collision did not end within max_steps = {max_steps}")
