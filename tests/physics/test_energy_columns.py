"""The energy panel's table path to 1e-9: each fraction from its own column, the sum as a check.

Kinetic ``x'^2``, elastic ``(4/5) x^(5/2)`` and dissipated ``q`` (the solver's damping work,
tabulated) are each compared with a direct integration at equal normalised times; their sum with 1
at every frame of the dashboard's energy; the kinetic share at separation with eps^2 of the master
table. Below the table's first knot (b < 1e-7, down to D = 0) the fractions are extrapolated in b.
"""

from __future__ import annotations

import numpy as np
import pytest

from physics import master
from physics import trace_table as TT
from physics.energy import TABLE_MAX, energy_fractions, in_table, table_energy, table_energy_at

TOL = 1e-9


def _worst(law: str, criterion: str, b: float) -> dict:
    e = energy_fractions(b, criterion=criterion, law=law, points=300)
    pt = TT.lookup(b, law, criterion)
    k, u, q = table_energy_at(pt, e.t / e.t_end * pt.tau)
    return {"kinetic": np.max(np.abs(k - e.kinetic)), "elastic": np.max(np.abs(u - e.elastic)),
            "dissipated": np.max(np.abs(q - e.dissipated)), "sum": np.max(np.abs(k + u + q - 1.0))}


#: Groups where the table is hardest: below its first knot (extrapolated), between knots where the
#: trace changes fastest (b ~ 0.3 and, for the overlap criterion, the creeping end near b = 3), the
#: force criterion's boundary layer at 1e7, and the ends of each range.
CASES = [("hkk", "force", b) for b in (1e-9, 1.2e-7, 0.31, 0.97, 13.3, 2.2e4, 1e5)] + \
        [("hkk", "overlap", b) for b in (3e-8, 0.55, 1.9, 2.75, 3.3, 3.6, 47.0, 1e3)] + \
        [("prescribed", "force", b) for b in (2e-6, 0.013, 0.41, 0.66, 0.7)]


#: One integration of the overlap criterion's long creep each (~15 s): the exhaustive step's.
SLOW = {("hkk", "overlap", 1e3)}


@pytest.mark.parametrize("law, criterion, b", [pytest.param(*c, marks=pytest.mark.exhaustive) if c in SLOW else c
                                               for c in CASES])
def test_each_fraction_and_their_sum_against_direct_integration(law, criterion, b):
    w = _worst(law, criterion, b)
    assert all(x < TOL for x in w.values()), w


def test_table_range_is_where_the_fractions_keep_1e9():
    assert all(hi <= TT.RANGES[key][1] for key, hi in TABLE_MAX.items())
    assert in_table(1e5, "hkk", "force") and not in_table(1.01e5, "hkk", "force")
    assert not in_table(0.1, "prescribed", "overlap")
    with pytest.raises(ValueError, match=r"group = 200000.0 is out of range for the hkk/force energy table; "
                                         r"valid range: 0 <= group <= 100000"):
        table_energy(2e5)


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_without_damping_nothing_is_dissipated_and_the_rest_sums_to_one(criterion):
    pt = TT.lookup(0.0, "hkk", criterion)
    t = np.linspace(0.0, pt.tau, 101)
    k, u, q = table_energy_at(pt, t)
    assert np.max(np.abs(q)) < 1e-13  # rounding of the extrapolation from the first knots
    np.testing.assert_allclose(k + u, 1.0, rtol=0, atol=TOL)
    assert k[-1] == pytest.approx(1.0, abs=TOL) and k[50] < 0.5  # compressed halfway, released at the end


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_kinetic_share_at_separation_is_eps_squared_of_the_master_table(criterion):
    for b in np.concatenate([[0.0, 3e-9], np.geomspace(1e-7, TABLE_MAX[("hkk", criterion)], 23)]):
        e = table_energy(float(b), criterion=criterion, points=40)
        eps = 1.0 if b == 0.0 else float(master.lookup(float(b), criterion)[0])
        assert e.kinetic[-1] == pytest.approx(eps**2, abs=TOL), b


def test_dashboard_energy_frames_sum_to_one():
    """The animation's bars (explorer.store.energy, the table path) at every frame of a few states."""
    from explorer import store

    for beta, crit in ((0.0, "force"), (2e-8, "overlap"), (0.7, "force"), (2.75, "overlap"), (9e4, "force"),
                       (5e6, "force")):
        e = store.energy(beta=beta, criterion=crit)
        k, u, q = e.at(np.linspace(-0.2 * e.t_end, 1.2 * e.t_end, 240))
        np.testing.assert_allclose(k + u + q, 1.0, rtol=0, atol=TOL)
        assert np.all(np.diff(q) >= -TOL)  # the damping only takes energy out (to the table's accuracy)
