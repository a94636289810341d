"""The animation's energy panel and velocity arrows, frame by frame (no browser).

The fractions come from :mod:`physics.energy` (dissipated = the integral of the damping power); eps
comes from :func:`physics.collide`'s direct integration.
"""

from __future__ import annotations

import numpy as np
import pytest

import physics
from explorer import store
from explorer.animation import animation_frames
from physics.energy import energy_fractions

MCC = dict(E=6e9, nu=0.3, rho=1560.0, D=12000.0)


@pytest.mark.parametrize("target,criterion,v", [("free-sphere", "force", 2e-6), ("plane", "overlap", 0.05),
                                                ("free-cylinder", "force", 1.0)])
def test_energy_fractions_at_every_frame(target, criterion, v):
    d = 1e-4
    tr = store.trace(**MCC, d=d, target=target, criterion=criterion, v=v)
    r = physics.collide(np.array([v]), target=target, d=d, criterion=criterion, method="direct", **MCC)
    e = energy_fractions(float(r.group[0]), criterion=criterion)
    fr = animation_frames(tr, target, d=d, energy=e)
    total = fr.kinetic + fr.elastic + fr.dissipated
    np.testing.assert_allclose(total, 1.0, rtol=0, atol=1e-9)
    after = fr.t >= fr.t_end
    assert after.any() and (fr.t < 0).any()
    np.testing.assert_allclose(fr.kinetic[after], float(r.eps[0]) ** 2, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fr.kinetic[fr.t < 0], 1.0)
    # velocities over the impact speed: 1 (relative) on approach, -eps after separation
    rel = fr.v1 - fr.v2
    np.testing.assert_allclose(rel[fr.t < -0.1], 1.0, atol=1e-9)
    # (the drawn rebound uses the trace's last slope, a finite difference: 1e-3 is the drawing's accuracy)
    np.testing.assert_allclose(rel[fr.t > fr.t_end + 0.1], -float(r.eps[0]), rtol=1e-3)
    if target.startswith("free"):
        np.testing.assert_allclose(fr.v1, -fr.v2)  # centre-of-mass frame, equal masses
    else:
        assert np.all(fr.v2 == 0)


def test_dashboard_energy_matches_the_engine():
    """The dashboard's energy: a trace-table lookup within the table's range, an integration
    (tolerance 1e-10) beyond it; both against the engine's 1e-13 integration."""
    inside = store.energy(beta=0.7, criterion="force")
    b = energy_fractions(0.7, criterion="force")
    np.testing.assert_allclose(inside.kinetic + inside.elastic + inside.dissipated, 1.0, atol=5e-7)
    np.testing.assert_allclose(inside.kinetic[-1], b.kinetic[-1], atol=3e-8)
    np.testing.assert_allclose(inside.t[-1], inside.t_end)
    _beyond_the_table("force")


@pytest.mark.exhaustive
def test_dashboard_energy_beyond_the_overlap_table_matches_the_engine():
    """As above with the overlap criterion (its creep makes the integration ~40 s)."""
    _beyond_the_table("overlap")


def _beyond_the_table(criterion):
    from physics import trace_table

    beyond = 2.0 * trace_table.RANGES[("hkk", criterion)][1]
    a = store.energy(beta=beyond, criterion=criterion)
    b = energy_fractions(beyond, criterion=criterion)
    np.testing.assert_allclose(a.kinetic + a.elastic + a.dissipated, 1.0, atol=1e-9)
    np.testing.assert_allclose(a.kinetic[-1], b.kinetic[-1], rtol=1e-6, atol=1e-300)
    np.testing.assert_allclose(a.dissipated[-1], b.dissipated[-1], atol=1e-9)


def test_served_trace_job_brings_its_energy():
    """The worker-pool job computes the trace and its energy together (nothing integrates in the session)."""
    kw = dict(MCC, d=1e-4, target="plane", criterion="overlap")
    v = 0.05
    tr, e = store.trace_with_energy(**kw, v=v)
    beta = float(physics.Collision(material=physics.Material(**MCC), d=1e-4, target="plane").group(v))
    assert e.group == pytest.approx(beta, rel=1e-9)
    assert e.t_end == pytest.approx(tr.t_end, rel=1e-6)
    assert e.kinetic[-1] == pytest.approx(tr.eps**2, abs=1e-7)
