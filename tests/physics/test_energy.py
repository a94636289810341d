"""The energy of a collision: kinetic + stored elastic + dissipated = 1 at every sample, eps^2 left at separation.

The dissipated part is the solver's integral of the damping power, so the sum is a real check of the
integration (not 1 by construction); eps comes from other routes (the direct integration of
:func:`physics.collide`, the SI trace of :func:`physics.trace`).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import physics
from physics.energy import energy_fractions

MCC = dict(E=6e9, nu=0.3, rho=1560.0, D=12000.0)


#: (log10 b, criterion): the overlap criterion's creep above b = 100 takes an integration many seconds
#: (test_energy_columns' exhaustive case, b = 1e3, checks it)
GROUPS = st.one_of(st.tuples(st.floats(-4.0, 3.0), st.just("force")),
                   st.tuples(st.floats(-4.0, 2.0), st.just("overlap")))


@settings(max_examples=25, deadline=None)
@given(group=GROUPS)
def test_fractions_sum_to_one_at_every_sample(group):
    logb, criterion = group
    e = energy_fractions(10.0 ** logb, criterion=criterion)
    total = e.kinetic + e.elastic + e.dissipated
    np.testing.assert_allclose(total, 1.0, rtol=0, atol=1e-9)
    assert e.kinetic[0] == pytest.approx(1.0, abs=1e-12) and e.elastic[0] == 0.0 and e.dissipated[0] == 0.0
    assert np.all(np.diff(e.dissipated) >= -1e-12)  # the damping only takes energy out
    assert np.all(e.elastic >= 0) and np.all(e.dissipated >= 0)


@pytest.mark.parametrize("criterion", ["force", "overlap"])
@pytest.mark.parametrize("v", [1e-5, 1e-2, 1.0, 30.0])
def test_kinetic_fraction_at_separation_is_eps_squared(v, criterion):
    """MCC free spheres of 100 um: eps from physics.collide (direct integration) at the same beta."""
    r = physics.collide(np.array([v]), target="free-sphere", d=1e-4, criterion=criterion, method="direct", **MCC)
    e = energy_fractions(float(r.group[0]), criterion=criterion)
    assert e.kinetic[-1] == pytest.approx(float(r.eps[0]) ** 2, rel=0, abs=1e-9)
    if criterion == "overlap":
        assert e.elastic[-1] == pytest.approx(0.0, abs=1e-12)  # zero overlap: nothing stored
    else:
        assert e.elastic[-1] > 0  # the bodies separate still deformed (Sec. III C)


def test_fractions_match_the_si_trace():
    """Kinetic (delta'/v)^2 and elastic (4/5) F_el delta / (m_eff v^2) from physics.trace in SI units."""
    v, d = 0.05, 1e-3
    tr = physics.trace(v, target="plane", d=d, points=300, **MCC)
    col = physics.api.Collision(physics.api.Material(**MCC), d=d, target="plane")
    e = energy_fractions(float(col.group(v)), points=300)
    m_eff = physics.target_geometry("plane", d=d, E=MCC["E"], nu=MCC["nu"], rho=MCC["rho"]).m_eff
    np.testing.assert_allclose(tr.t / tr.time_unit, e.t, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose((tr.ddelta / v) ** 2, e.kinetic, rtol=0, atol=1e-9)
    np.testing.assert_allclose(0.8 * tr.F_el * tr.delta / (m_eff * v**2), e.elastic, rtol=0, atol=1e-9)
    assert e.eps == pytest.approx(tr.eps, rel=1e-12)


def test_at_holds_before_and_after_contact():
    e = energy_fractions(0.5)
    k, u, q = e.at([-1.0, 0.5 * e.t_end, e.t_end, e.t_end + 2.0])
    np.testing.assert_allclose(k + u + q, 1.0, atol=1e-9)
    assert (k[0], u[0], q[0]) == (1.0, 0.0, 0.0)
    assert k[-1] == pytest.approx(e.eps**2, abs=1e-12) and q[-1] == pytest.approx(e.dissipated[-1])


def test_points_out_of_range():
    with pytest.raises(ValueError, match="points = 1 is out of range"):
        energy_fractions(0.5, points=1)
