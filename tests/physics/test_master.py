"""The cached master curves against direct integration."""

import math

import numpy as np
import pytest

import physics
from physics import data, master
from physics.integrate import solve_reduced

MCC = dict(E=6e9, nu=0.3, rho=1560.0)


def _worst(betas, criterion):
    e, o, t, x = master.lookup(betas, criterion)
    worst = np.zeros(4)
    for i, b in enumerate(betas):
        r = solve_reduced(float(b), criterion=criterion)
        ref = (r.eps, r.one_minus_eps, r.tau, r.x_max)
        got = (e[i], o[i], t[i], x[i])
        worst = np.maximum(worst, [abs(g / rr - 1) for g, rr in zip(got, ref)])
    return worst


def _midpoints(criterion, every, upto=None):
    u = master._grid(criterion)
    mids = np.exp(0.5 * (u[1:] + u[:-1]))[::every]
    return mids if upto is None else mids[mids <= upto]


# Every midpoint of every knot interval: tests/exhaustive/test_every_knot.py (its own CI step).


@pytest.mark.parametrize("n", [30, pytest.param(500, marks=pytest.mark.exhaustive)])
def test_force_table_matches_direct_integration_at_random_groups_and_midpoints(n):
    rng = np.random.default_rng(20110808)
    betas = np.concatenate([10 ** rng.uniform(-7, 7, n), _midpoints("force", 7)])
    worst = _worst(betas, "force")
    # eps, 1 - eps, tau*, x_max*: measured worst 2.6e-12 (1 - eps, at the table's low end).
    assert np.all(worst < 1e-9), worst


@pytest.mark.parametrize("n", [60, pytest.param(200, marks=pytest.mark.exhaustive)])
def test_overlap_table_matches_direct_integration(n):
    rng = np.random.default_rng(7)
    betas = np.concatenate([10 ** rng.uniform(-7, 2, n), _midpoints("overlap", 23, upto=100.0)])
    worst = _worst(betas, "overlap")
    assert np.all(worst < 1e-9), worst  # measured worst 1.3e-10 (eps near beta = 3.4)


def test_small_damping_extrapolation_below_the_table():
    for b in (1e-8, 3e-9):
        e, o, t, x = (a[0] for a in master.lookup(np.array([b]), "force"))
        r = solve_reduced(b)
        assert o == pytest.approx(r.one_minus_eps, rel=1e-9)
        assert t == pytest.approx(r.tau, rel=1e-12)
    assert master.lookup(np.array([0.0]), "force")[0][0] == 1.0


def test_strong_damping_asymptote_above_the_force_table():
    for b in (2e7, 1e8):
        e, o, t, x = (a[0] for a in master.lookup(np.array([b]), "force"))
        r = solve_reduced(b)
        assert e == pytest.approx(r.eps, rel=1e-9)
        assert x == pytest.approx(r.x_max, rel=1e-9)
        assert t == pytest.approx(r.tau, rel=1e-5)  # tau's log asymptote converges slowly


@pytest.mark.slow
@pytest.mark.exhaustive  # one integration of the overlap criterion's creep at beta = 1.6e3: ~11 s
def test_strong_damping_asymptote_above_the_overlap_table():
    e, o, t, x = (a[0] for a in master.lookup(np.array([1.6e3]), "overlap"))
    r = solve_reduced(1.6e3, criterion="overlap")
    assert e == pytest.approx(r.eps, rel=1e-9)
    assert t == pytest.approx(r.tau, rel=1e-6)


def test_api_table_and_direct_give_the_same_numbers():
    v = np.logspace(-3, 3, 7)
    kw = dict(target="free-sphere", d=1e-4, D=12000.0, **MCC)
    for crit in ("force", "overlap"):
        a = physics.collide(v, criterion=crit, **kw)
        b = physics.collide(v, criterion=crit, method="direct", **kw)
        np.testing.assert_allclose(a.eps, b.eps, rtol=1e-9)
        np.testing.assert_allclose(a.one_minus_eps, b.one_minus_eps, rtol=1e-9)
        np.testing.assert_allclose(a.tau, b.tau, rtol=1e-9)
        np.testing.assert_allclose(a.delta_max, b.delta_max, rtol=1e-9)
        assert a.eps.shape == v.shape


def test_the_table_verifies_its_checksum(tmp_path):
    for ext in ("npz", "json"):
        (tmp_path / f"master_tables.{ext}").write_bytes((data.shipped() / f"master_tables.{ext}").read_bytes())
    master.load(tmp_path)  # an intact copy loads
    bad = tmp_path / "master_tables.npz"
    raw = bytearray(bad.read_bytes())
    raw[-100] ^= 0xFF
    bad.write_bytes(bytes(raw))
    with pytest.raises(master.StaleTableError, match="SHA-256"):
        master.load(tmp_path)
    data.sidecar(bad).unlink()
    with pytest.raises(master.StaleTableError, match="missing"):
        master.load(tmp_path)


def test_provenance_names_the_generator():
    meta = master.table().meta
    assert meta["generator"] == "python -m physics tables --rebuild"
    assert meta["beta_min"] == master.BETA_MIN and meta["versions"]["scipy"]


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(v=[1.0, -2.0]), "v contains -2.0"),
        (dict(v=[np.nan]), "v contains nan"),
        (dict(v=[1.0], D=-1.0), "D = -1.0"),
        (dict(v=[1.0], criterion="zero"), "criterion = 'zero'"),
        (dict(v=[1.0], method="magic"), "method = 'magic'"),
    ],
)
def test_invalid_inputs_get_the_engine_errors(kw, match):
    args = dict(target="plane", d=1e-3, D=100.0, **MCC) | kw
    with pytest.raises(ValueError, match=match):
        physics.collide(**args)
    with pytest.raises(ValueError, match="beta contains"):
        master.lookup(np.array([-1.0]))
    assert math.isfinite(physics.restitution([1e-300], target="plane", d=1e-3, D=1.0, **MCC)[0])
