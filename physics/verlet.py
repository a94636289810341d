"""LAMMPS's velocity Verlet on the reduced HKK problem: what a DEM run gives for ``eps`` at a step.

LAMMPS (``fix nve/sphere`` with ``pair_style granular`` or ``fix wall/gran``) advances a contact by

1. half kick with the old force, ``p_half = p + (h/2) a``;
2. drift, ``x <- x + h p_half``;
3. the force at the new overlap, its damping term evaluated with ``p_half`` (the only velocity
   known when forces are computed), clipped at zero with ``limit_damping``;
4. half kick, ``p = p_half + (h/2) a``.

In the reduced units of :mod:`physics.reduced` (``x = delta/L``, time unit ``T``, ``h = dt/T``) the
HKK contact (eq. 7) is ``a = -(x^{3/2} + beta sqrt(x) p)`` for ``x > 0`` and 0 otherwise, so the
scheme's ``eps`` depends on ``(beta, h)`` and on where the first touch falls between two steps (the
*phase* ``phi``: the sphere starts ``phi h`` short of contact). This module runs that sequence
exactly as written above; :func:`eps_velocity_verlet` is the number LAMMPS prints (tested against
LAMMPS itself), and :func:`velocity_verlet_error` its worst relative error over the phases, the error
model of :func:`physics.advisor.advise_step` for ``scheme="velocity-verlet"``.

Unlike the paper's leap-frog (:func:`physics.integrate.solve_fixed_step`, semi-implicit damping and an
interpolated end of contact), the explicit damping with the half-step velocity and the end of
contact at a step make this scheme first order: the error is ``~ C(beta) h`` (measured: at
``beta = 0.5`` the worst phase gives 1.4e-3, 6.7e-4, 3.1e-4 at 80, 160, 320 steps per ``T``).

End of contact: ``criterion="force"`` is LAMMPS's ``limit_damping`` (the total force never attracts;
the sphere leaves with zero force while still deformed, the force criterion of Sec. III C);
``criterion="overlap"`` is LAMMPS without it (attraction until ``delta = 0``).
"""

from __future__ import annotations

import math

from . import _validate as V
from .reduced import CRITERIA

__all__ = ["PHASES", "eps_velocity_verlet", "velocity_verlet_error", "steps_velocity_verlet"]

#: Start phases (fraction of a step short of contact) over which the error is the worst case.
PHASES = tuple(i / 8.0 for i in range(8))
#: Bound on the steps of one run (~0.1 s in Python); beyond it the run is refused.
MAX_STEPS = 2_000_000


def _run(beta: float, h: float, criterion: str, phase: float, max_steps: int,
         alpha: float = 0.5) -> tuple[float, int]:
    limit = criterion == "force"
    x, p, a = -phase * h, 1.0, 0.0
    touched = False
    for n in range(1, max_steps + 1):
        ph = p + 0.5 * h * a
        x += h * ph
        if x > 0.0:
            touched = True
            r = math.sqrt(x)
            f = x * r + beta * (r if alpha == 0.5 else x**alpha) * ph
            if limit and f < 0.0:
                # Clipped: from here a = 0, p stays p_half < 0, x falls and x^(3/2 - alpha) + beta p
                # with it (alpha < 3/2), so the force stays clipped until delta = 0: the rebound
                # speed is final at this step.
                return -ph, n
            a = -f
        else:
            if touched:  # contact over: from here the sphere flies at p_half
                return -ph, n
            a = 0.0
        p = ph + 0.5 * h * a
    raise RuntimeError(f"the contact did not end within {max_steps} steps (beta = {beta:.3g}, h = {h:.3g})")


def _check(beta, h, criterion, phase, alpha=0.5):
    V.in_range("alpha", alpha, 0.0, 1.5, hi_open=True)
    b = V.nonnegative("beta", beta)
    h = V.in_range("h", h, 0.0, 10.0, lo_open=True)
    V.choice("criterion", criterion, CRITERIA)
    phase = V.in_range("phase", phase, 0.0, 1.0, hi_open=True)
    return b, h, phase


def eps_velocity_verlet(beta: float, h: float, *, criterion: str = "force", phase: float = 0.0,
                        max_steps: int = MAX_STEPS, alpha: float = 0.5) -> float:
    """``eps`` [-] of LAMMPS's velocity Verlet at reduced step ``h = dt/T`` (module docstring).

    Parameters
    ----------
    beta : float
        The HKK group ``c k^(-3/5) v^(1/5)`` [-], ``>= 0``.
    h : float
        Reduced step ``dt / T`` with ``T = k^(-2/5) v^(-1/5)``, ``0 < h <= 10``.
    criterion : {"force", "overlap"}
        ``limit_damping`` on (force) or off (overlap).
    phase : float
        The sphere starts ``phase * h`` (reduced length, ``0 <= phase < 1``) short of contact.
    alpha : float
        Overlap exponent of the damping force (:class:`physics.laws.ReducedForm`): ``beta`` is then the
        law's group ``b`` and the reduced force ``x^{3/2} + b x^alpha p``; 1/2 is HKK.
    """
    b, h, phase = _check(beta, h, criterion, phase, alpha)
    return _run(b, h, criterion, phase, max_steps, alpha)[0]


def steps_velocity_verlet(beta: float, h: float, *, criterion: str = "force", phase: float = 0.0,
                          alpha: float = 0.5) -> int:
    """Steps from the start to the step after which the velocity is final (force clipped, or contact over)."""
    b, h, phase = _check(beta, h, criterion, phase, alpha)
    return _run(b, h, criterion, phase, MAX_STEPS, alpha)[1]


def velocity_verlet_error(beta: float, h: float, eps_exact: float, *, criterion: str = "force",
                          alpha: float = 0.5) -> float:
    """Worst ``|eps_h / eps_exact - 1|`` over :data:`PHASES` [-] (``inf`` if a run does not end)."""
    b, h, _ = _check(beta, h, criterion, 0.0, alpha)
    worst = 0.0
    for phase in PHASES:
        try:
            e = _run(b, h, criterion, phase, MAX_STEPS, alpha)[0]
        except RuntimeError:
            return math.inf
        worst = max(worst, abs(e / eps_exact - 1.0))
    return worst if math.isfinite(worst) else math.inf
