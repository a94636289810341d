"""The energy fractions as a trace-table lookup against the solver's integrated ones.

:func:`physics.energy.table_energy` reads kinetic and elastic energy from the table's normalised
columns and integrates the dissipation by quadrature; :func:`physics.energy.energy_fractions`
integrates the motion and the damping work together (rtol 1e-13). Both are compared at the same
normalised times ``t / tau``; eps comes from the master tables (:mod:`physics.master`).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from physics import master
from physics import trace_table as TT
from physics.energy import energy_fractions, table_energy, table_energy_at

#: Measured worst difference over 66 random groups per criterion: 2.3e-7 (at b < 1e-7, where the
#: table uses its first knot's trace, and at b = 1e7); far below the panel's display (0.1 %).
BOUND = 5e-7


@pytest.mark.parametrize("criterion", ["force", "overlap"])
@settings(max_examples=12, deadline=None)
@given(logb=st.floats(-8.0, 7.0))
def test_table_energy_equals_the_integrated_one(criterion, logb):
    hi = TT.RANGES[("hkk", criterion)][1]
    b = min(10.0**logb, hi)
    e = energy_fractions(b, criterion=criterion, points=200)
    pt = TT.lookup(b, "hkk", criterion)
    k, u, q = table_energy_at(pt, e.t / e.t_end * pt.tau)
    assert np.max(np.abs(k - e.kinetic)) < BOUND
    assert np.max(np.abs(u - e.elastic)) < BOUND
    assert np.max(np.abs(q - e.dissipated)) < BOUND
    np.testing.assert_allclose(k + u + q, 1.0, rtol=0, atol=BOUND)
    assert np.all(np.diff(q) >= -1e-12)  # the damping only takes energy out


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_kinetic_at_separation_is_eps_squared_of_the_master_table(criterion):
    rng = np.random.default_rng(5)
    hi = TT.RANGES[("hkk", criterion)][1]
    for b in 10.0 ** rng.uniform(-6.0, np.log10(hi), 20):
        e = table_energy(float(b), criterion=criterion)
        eps = float(master.lookup(float(b), criterion)[0])
        assert e.t[-1] == e.t_end
        assert e.kinetic[-1] == pytest.approx(eps**2, abs=3e-8)  # measured worst of 400: 1.1e-8


def test_quadrature_converges():
    """Halving the Simpson panels changes the dissipation by ~16x less each time (a real quadrature)."""
    pt = TT.lookup(3.0, "hkk", "force")
    t = np.linspace(0.0, pt.tau, 50)
    q = [table_energy_at(pt, t, panels=n)[2] for n in (8, 16, 32)]
    d1, d2 = np.max(np.abs(q[0] - q[1])), np.max(np.abs(q[1] - q[2]))
    assert d2 < d1 / 8
