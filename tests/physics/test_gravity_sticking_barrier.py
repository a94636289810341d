"""The sticking barrier of a contact under gravity (physics.gravity), checked where it decides.

In reduced units a contact under gravity is ``x'' = -x^(3/2) - b x^alpha x' + G`` (``x(0) = 0``,
``x'(0) = 1``). It separates when the contact force returns to zero, ``x^(3/2 - alpha) + b x' = 0``,
and the sphere clears the surface only if ``eps^2 > 2 G x_end`` (it must climb back through
``x_end`` against gravity). With ``eps = x_end^(3/2 - alpha) / b`` at separation, clearing needs
``x_end > X_c = (2 G b^2)^(1/(2 - 2 alpha))``: once the energy ``x'^2/2 + (2/5) x^(5/2) - G x`` is
below the potential at ``X_c`` while ``x < X_c``, the sphere can never clear. The engine stops
there. Checked here against a reference written from the equation of motion alone, in plain time:

* near the rebound/stick boundary ``G_c(b)`` (found by bisection on the reference with only the
  plain ``energy <= 0`` proof, no barrier) the engine clears just below ``G_c`` and sticks just
  above it: a barrier set too high would declare sticking where the sphere still clears;
* above ``G_c``, where the sphere would still reach a zero of the contact force (without clearing)
  or creep on for long, the engine's contact time is the first moment the barrier is crossed on the
  reference trajectory: a barrier set too low (or too high) moves that moment.
"""

from __future__ import annotations

import functools
import math

import pytest
from scipy.integrate import solve_ivp

from physics import gravity, laws

#: One law per exponent alpha of the dissipative force (1/2, 1/4, 0).
LAWS = ("hkk", "tsuji", "velocity")
BETAS = (1.0, 3.0)
T_MAX = 4000.0


def _reference(law: str, b: float, G: float, barrier: bool):
    """``(clears, t_stuck)`` from a direct DOP853 integration in time (``t_stuck`` None if it separates)."""
    al = laws.LAWS[law].form.alpha
    x_c = (2.0 * G * b * b) ** (1.0 / (2.0 - 2.0 * al))
    floor = max(0.0, 0.4 * x_c**2.5 - G * x_c) if barrier else 0.0

    def rhs(t, y):
        x = max(y[0], 0.0)
        return [y[1], -x**1.5 - b * x**al * y[1] + G]

    def end(t, y):
        x = max(y[0], 0.0)
        return x ** (1.5 - al) + b * y[1]

    def energy(t, y):
        x = max(y[0], 0.0)
        return 0.5 * y[1] ** 2 + 0.4 * x**2.5 - G * x - (floor if barrier and x < x_c else 0.0)

    end.terminal = energy.terminal = True
    end.direction = energy.direction = -1
    if 0.5 <= floor:
        return False, 0.0
    t0 = 1e-9  # x = t, x' = 1 to O(t^(1 + alpha)) at first touch
    sol = solve_ivp(rhs, (t0, T_MAX), [t0, 1.0], method="DOP853", rtol=1e-11, atol=1e-15, events=[end, energy])
    assert sol.status == 1, f"reference did not end: {law} b={b} G={G}"
    if len(sol.t_events[0]):
        x, p = sol.y_events[0][0]
        return p * p > 2.0 * G * max(x, 0.0), None
    return False, float(sol.t_events[1][0])


@functools.lru_cache(maxsize=None)
def _boundary(law: str, b: float) -> float:
    """``G_c(b)``: the least G at which the reference (plain energy proof) no longer clears."""
    lo, hi = 1e-7, 10.0
    assert _reference(law, b, lo, barrier=False)[0] and not _reference(law, b, hi, barrier=False)[0]
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if _reference(law, b, mid, barrier=False)[0] else (lo, mid)
        if hi / lo < 1 + 1e-5:
            break
    return math.sqrt(lo * hi)


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("b", BETAS)
def test_clears_just_below_the_boundary_and_sticks_just_above(law, b):
    G_c = _boundary(law, b)
    below = gravity.solve_contact_gravity(b, G_c * (1 - 1e-3), law=law)
    above = gravity.solve_contact_gravity(b, G_c * (1 + 1e-3), law=law)
    assert below.separates and below.clears, (law, b, G_c)
    assert not above.clears, (law, b, G_c)


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("b, factor", [(3.0, 1.5), (3.0, 2.0), (10.0, 1.5)])
def test_sticking_is_declared_when_the_barrier_is_first_crossed(law, b, factor):
    G = _boundary(law, b) * factor
    contact = gravity.solve_contact_gravity(b, G, law=law)
    clears, t_barrier = _reference(law, b, G, barrier=True)
    assert not clears and not contact.separates
    assert t_barrier > 0.0, "the barrier must decide during the contact here, not at first touch"
    _, t_plain = _reference(law, b, G, barrier=False)
    assert t_plain is None or t_barrier < 0.5 * t_plain  # here the barrier, not the plain proof, decides
    assert contact.tau == pytest.approx(t_barrier, rel=1e-6), (law, b, G)
