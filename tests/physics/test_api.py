"""The SI API: shapes, the elastic limit for every target type, traces (Fig. 1) in SI."""

import numpy as np
import pytest

import physics
from physics.closed_forms import collision_time_elastic, delta_max_elastic
from physics.geometry import target_geometry

MCC = dict(E=6e9, nu=0.3, rho=1560.0)


@pytest.mark.parametrize("target", list(physics.TARGETS))
@pytest.mark.parametrize("method", ["table", "direct"])
def test_elastic_limit_every_target(target, method):
    v = np.array([1e-3, 1.0, 100.0])
    r = physics.collide(v, target=target, d=1e-4, D=0.0, method=method, **MCC)
    g = target_geometry(target, d=1e-4, **MCC)
    np.testing.assert_allclose(r.eps, 1.0, atol=1e-12)
    np.testing.assert_allclose(r.tau, collision_time_elastic(g, v), rtol=1e-10)
    np.testing.assert_allclose(r.delta_max, delta_max_elastic(g, v), rtol=1e-10)


def test_shapes_are_preserved():
    v = np.ones((2, 3))
    assert physics.restitution(v, target="plane", d=1e-3, D=10.0, **MCC).shape == (2, 3)
    assert physics.restitution(2.0, target="plane", d=1e-3, D=10.0, **MCC).shape == ()


def test_trace_in_si_units():
    kw = dict(target="free-sphere", d=1e-4, D=12000.0, **MCC)
    tr = physics.trace(1.0, points=801, **kw)
    r = physics.collide([1.0], **kw)
    assert tr.eps == pytest.approx(r.eps[0], rel=1e-9)
    assert tr.t_end == pytest.approx(r.tau[0], rel=1e-9)
    assert tr.delta.max() == pytest.approx(r.delta_max[0], rel=1e-5)
    assert tr.ddelta[0] == pytest.approx(1.0)
    assert tr.F_total[-1] == pytest.approx(0.0, abs=1e-9 * tr.F_total.max())
    assert tr.delta_end > 0
    np.testing.assert_allclose(tr.F_total, tr.F_el + tr.F_dis, atol=1e-14 * tr.F_el.max())
    # Forces from the SI kernels of forces.py agree with the trace's reduced-unit ones.
    g = target_geometry("free-sphere", d=1e-4, **MCC)
    np.testing.assert_allclose(tr.F_el, physics.forces.hertz(tr.delta, g.E_eff, g.r_eff), rtol=1e-12)
    np.testing.assert_allclose(
        tr.F_dis, physics.forces.kuwabara_kono(tr.delta, tr.ddelta, 12000.0, g.r_eff), rtol=1e-9,
        atol=1e-12 * tr.F_el.max(),
    )


@pytest.mark.parametrize("v", [1e-4, 1.0, 300.0])
def test_trace_display_tolerance_changes_nothing_shown(v):
    """The dashboard's rtol = 1e-10 against the engine's 1e-13: every shown quantity to < 1e-9."""
    kw = dict(target="free-sphere", d=1e-4, D=12000.0, **MCC)
    fine, coarse = physics.trace(v, **kw), physics.trace(v, rtol=1e-10, **kw)
    for name in ("eps", "t_end", "delta_end"):
        assert getattr(coarse, name) == pytest.approx(getattr(fine, name), rel=1e-9), name
    np.testing.assert_allclose(coarse.delta, fine.delta, rtol=0, atol=1e-9 * fine.delta.max())


def test_trace_refuses_the_slow_overlap_regime_with_a_message():
    kw = dict(target="plane", d=1e-4, D=1e7, criterion="overlap", **MCC)
    beta = float(physics.Collision(physics.Material(E=MCC["E"], nu=MCC["nu"], rho=MCC["rho"], D=1e7),
                                   d=1e-4, target="plane").group(100.0))
    assert beta > physics.api.OVERLAP_DIRECT_MAX
    with pytest.raises(ValueError, match=r"beta = .*criterion = 'overlap'.*valid: a smaller v"):
        physics.trace(100.0, **kw)
    with pytest.raises(ValueError, match="rtol"):
        physics.trace(1.0, rtol=0.5, **{**kw, "criterion": "force"})


def test_eq6_si_kernel_matches_its_reduced_form():
    from physics.forces import prescribed_damping
    from physics.reduced import prescribed_group

    kw = dict(target="plane", d=1e-3, damping="prescribed", eps0=0.4, **MCC)
    tr = physics.trace(2.0, points=201, **kw)
    g = target_geometry("plane", d=1e-3, **MCC)
    np.testing.assert_allclose(
        tr.F_dis, prescribed_damping(tr.delta, tr.ddelta, 0.4, g.E_eff, g.r_eff, g.m_eff), rtol=1e-9,
        atol=1e-12 * tr.F_el.max(),
    )
    assert prescribed_group(0.4) > 0


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(E=0.0), r"E = 0.0 Pa is out of range"),
        (dict(rho=-1.0), r"rho = -1.0"),
        (dict(d=float("nan")), r"d = nan"),
        (dict(nu=0.7), r"nu = 0.7"),
        (dict(D=float("inf")), r"D = inf"),
        (dict(target="ball"), r"target = 'ball'"),
        (dict(damping="prescribed"), r"eps0 = None"),
        (dict(damping="prescribed", eps0=1.5), r"eps0 = 1.5"),
        (dict(damping="prescribed", eps0=0.0, criterion="overlap"), r"eps0 = 0.0 with criterion"),
        (dict(method="verlet"), r"dt = None with method = 'verlet'"),
    ],
)
def test_bad_inputs_name_parameter_value_and_range(kw, match):
    args = dict(target="plane", d=1e-3, D=10.0, **MCC) | kw
    with pytest.raises(ValueError, match=match):
        physics.collide([1.0], **args)


def test_verlet_method_through_the_api():
    kw = dict(target="plane", d=1e-3, D=1000.0, **MCC)
    a = physics.restitution([1.0], method="verlet", dt=3.218 / 20000, **kw)
    b = physics.restitution([1.0], **kw)
    assert a[0] == pytest.approx(b[0], rel=1e-6)


def test_direct_integration_refuses_or_flags_regimes_it_cannot_compute():
    kw = dict(target="plane", E=6e9, nu=0.3, rho=1560.0)
    # beta ~ 1e4 for the overlap criterion: refused with the reason and the alternative
    with pytest.raises(ValueError, match="impractically slow.*method = 'table'"):
        physics.collide([1.0], d=1e-9, D=1e5, criterion="overlap", method="direct", **kw)
    assert physics.collide([1.0], d=1e-9, D=1e5, criterion="overlap", **kw).eps[0] > 0  # the table answers
    with pytest.warns(RuntimeWarning, match="tau from method = 'direct' is ill-conditioned"):
        physics.collide([1.0], d=1e-9, D=1e12, method="direct", **kw)
