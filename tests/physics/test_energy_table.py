"""The energy fractions as a trace-table lookup against the solver's integrated ones.

:func:`physics.energy.table_energy` reads kinetic, elastic and dissipated energy from the table's
columns (the dissipated fraction tabulated from the solver's damping work);
:func:`physics.energy.energy_fractions` integrates the motion and the damping work together (rtol
1e-13). Both are compared at the same normalised times ``t / tau``; eps comes from the master tables
(:mod:`physics.master`). The browser's quadrature of the damping power
(:func:`physics.energy.quadrature_energy_at`) is checked for convergence.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from physics import master
from physics import trace_table as TT
from physics.energy import TABLE_MAX, energy_fractions, quadrature_energy_at, table_energy, table_energy_at

#: Each fraction and their sum to 1e-9 of the impact energy (measured worst: see
#: tests/physics/test_energy_columns.py).
BOUND = 1e-9


# the overlap criterion's integrations creep (~10 s for the examples): its own CI step; the force one here
@pytest.mark.parametrize("criterion", ["force", pytest.param("overlap", marks=pytest.mark.exhaustive)])
@settings(max_examples=12, deadline=None)
@given(logb=st.floats(-8.0, 7.0))
def test_table_energy_equals_the_integrated_one(criterion, logb):
    hi = TABLE_MAX[("hkk", criterion)]
    b = min(10.0**logb, hi)
    e = energy_fractions(b, criterion=criterion, points=200)
    pt = TT.lookup(b, "hkk", criterion)
    k, u, q = table_energy_at(pt, e.t / e.t_end * pt.tau)
    assert np.max(np.abs(k - e.kinetic)) < BOUND
    assert np.max(np.abs(u - e.elastic)) < BOUND
    assert np.max(np.abs(q - e.dissipated)) < BOUND
    np.testing.assert_allclose(k + u + q, 1.0, rtol=0, atol=BOUND)
    assert np.all(np.diff(q) >= -BOUND)  # the damping only takes energy out (to the table's accuracy)


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_kinetic_at_separation_is_eps_squared_of_the_master_table(criterion):
    rng = np.random.default_rng(5)
    hi = TABLE_MAX[("hkk", criterion)]
    for b in 10.0 ** rng.uniform(-6.0, np.log10(hi), 20):
        e = table_energy(float(b), criterion=criterion)
        eps = float(master.lookup(float(b), criterion)[0])
        assert e.t[-1] == e.t_end
        assert e.kinetic[-1] == pytest.approx(eps**2, abs=1e-9)


def test_quadrature_converges():
    """The browser's dissipation: halving the Simpson panels changes it by ~16x less each time (a real
    quadrature), towards the tabulated column."""
    pt = TT.lookup(3.0, "hkk", "force")
    t = np.linspace(0.0, pt.tau, 50)
    q = [quadrature_energy_at(pt, t, panels=n)[2] for n in (8, 16, 32, 128)]
    assert np.max(np.abs(q[-1] - table_energy_at(pt, t)[2])) < 1e-7
    d1, d2 = np.max(np.abs(q[0] - q[1])), np.max(np.abs(q[1] - q[2]))
    assert d2 < d1 / 8
