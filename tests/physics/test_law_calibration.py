"""physics.calibration: each damping law calibrated to the eps of another at one size and velocity."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import physics
from physics import calibration, laws
from physics.geometry import target_geometry

MCC = dict(E=6e9, nu=0.3, rho=1560.0)


def _api_eps(name, values, *, target, d, v, criterion):
    kw = dict(values)
    D = kw.pop("D", 0.0)
    return float(physics.restitution([v], target=target, d=d, D=D, damping=name, criterion=criterion,
                                     **MCC, **kw)[0])


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(["hkk", "velocity", "mass_velocity", "viscoelastic"]),
       eps=st.floats(0.05, 0.97), log_d=st.floats(-5.0, -2.0), log_v=st.floats(-4.0, 1.0),
       target=st.sampled_from(sorted(physics.TARGETS)))
def test_a_calibrated_law_gives_the_eps_it_was_calibrated_to(name, eps, log_d, log_v, target):
    d, v = 10.0**log_d, 10.0**log_v
    g = target_geometry(target, d=d, **MCC)
    try:
        c = calibration.calibrate(name, eps, g, v)
    except ValueError as err:  # only an eps the law's tables do not reach is refused, and it says which
        assert "out of range" in str(err) and f"damping = {name!r}" in str(err)
        return
    assert c.eps == pytest.approx(eps, rel=1e-11)
    assert _api_eps(name, c.values, target=target, d=d, v=v, criterion="force") == pytest.approx(eps, rel=1e-11)


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_hkk_calibrated_to_its_own_eps_returns_its_D(criterion):
    g = target_geometry("free-sphere", d=1e-4, **MCC)
    v = 2e-6
    e = _api_eps("hkk", {"D": 12000.0}, target="free-sphere", d=1e-4, v=v, criterion=criterion)
    c = calibration.calibrate("hkk", e, g, v, criterion)
    assert c.values["D"] == pytest.approx(12000.0, rel=1e-11)


def test_eq6_with_the_overlap_criterion_prescribes_eps_itself():
    # eq. 6 is built so that eps = eps0 when the contact ends at zero overlap (Sec. III A)
    g = target_geometry("plane", d=1e-3, **MCC)
    for e in (0.2, 0.5, 0.9):
        c = calibration.calibrate("prescribed", e, g, 1.0, "overlap")
        assert c.values["eps0"] == pytest.approx(e, abs=1e-7)


def test_flat_laws_beyond_the_trace_tables_integrate_and_still_agree_with_the_api():
    g = target_geometry("plane", d=1e-3, **MCC)
    for name in ("prescribed", "tsuji", "coeff_restitution"):
        c = calibration.calibrate(name, 0.3, g, 1.0)  # eps 0.3: group beyond the trace tables (b > 0.7)
        assert c.group > calibration.lookup_range(laws.get(name), "force")[1]
        assert _api_eps(name, c.values, target="plane", d=1e-3, v=1.0, criterion="force") == pytest.approx(0.3,
                                                                                                           rel=1e-10)


def test_an_eps_the_law_cannot_reach_is_refused_with_the_reachable_range():
    g = target_geometry("free-sphere", d=1e-4, **MCC)
    with pytest.raises(ValueError, match=r"eps = 0\.01 is out of range for damping = 'tsuji'.*valid range: \[0\.26"):
        calibration.calibrate("tsuji", 0.01, g, 1.0)
    with pytest.raises(ValueError, match=r"eps = 1\.5 is out of range; valid range: \(0(\.0)?, 1(\.0)?\)"):
        calibration.calibrate("hkk", 1.5, g, 1.0)
    with pytest.raises(ValueError, match="damping"):
        calibration.calibrate("nope", 0.5, g, 1.0)


def test_parameter_for_group_inverts_the_group_of_every_law():
    g = target_geometry("fixed-sphere", d=2e-3, **MCC)
    for law in laws.LAWS.values():
        p = law.params[0]
        x = 0.37 if p.hi == 1.0 else 123.0
        b = float(law.group(g, {p.name: x}, 0.3))
        assert calibration.parameter_for_group(law, g, 0.3, b) == pytest.approx(x, rel=1e-10)


def test_reduced_eps_tau_is_a_lookup_where_a_table_exists_and_matches_integration():
    from physics.integrate import solve_reduced

    for name in ("hkk", "velocity", "prescribed"):
        law = laws.get(name)
        lo, hi = calibration.lookup_range(law, "force")
        b = np.geomspace(1e-3, min(hi, 50.0), 5)
        eps, tau = calibration.reduced_eps_tau(law, b, "force")
        ref = [solve_reduced(float(x), law=name) for x in b]
        np.testing.assert_allclose(eps, [r.eps for r in ref], rtol=1e-8)
        np.testing.assert_allclose(tau, [r.tau for r in ref], rtol=1e-8)
    assert math.isfinite(calibration.lookup_range(laws.get("hkk"), "overlap")[1])
