"""Fitting D to ball-drop data (Sec. IV A, Fig. 4): physics/fitting.py.

All data are synthesised here from a known D (no invented "experimental" data is shipped); each
random generator is local and seeded.
"""

import json
import math

import numpy as np
import pytest

import physics
from physics.experiment import tablet_correction
from physics.fitting import DataError, fit_csv, fit_damping, read_drop_csv

TABLET = dict(E=6e9, nu=0.3, rho=1560.0, d=2 * 5.26e-3)  # Sec. II: R = 5.26 mm
M_TAB = 500e-6


def _synth(D, v, sigma, seed, *, tablet=True):
    rho = tablet_correction(R=TABLET["d"] / 2, m_tablet=M_TAB, rho=1560.0).rho_eff if tablet else 1560.0
    eps = physics.restitution(v, target="plane", E=6e9, nu=0.3, rho=rho, d=TABLET["d"], D=D)
    return eps + np.random.default_rng(seed).normal(0.0, sigma, v.size)


def test_recovers_D_within_interval_weighted():
    v = np.geomspace(0.6, 4.43, 12)
    D_true = 12000.0 * math.pi
    eps = _synth(D_true, v, 0.01, seed=7)
    r = fit_damping(v, eps, np.full(v.size, 0.01), tablet_mass=M_TAB, **TABLET)
    assert r.D_low < D_true < r.D_high
    assert r.D_low < r.D < r.D_high
    assert 0.9 < r.D_low / D_true and r.D_high / D_true < 1.1
    assert r.weighted and r.dof == v.size - 1
    assert r.A == pytest.approx(r.D * (1 - 0.3**2) / 6e9)
    # returned curve passes through the model at the fitted D
    ref = physics.restitution(r.curve_v[::50], target="plane", E=6e9, nu=0.3, rho=r.rho_eff, d=r.d, D=r.D)
    np.testing.assert_allclose(r.curve_eps[::50], ref, rtol=1e-9)


def test_interval_coverage_is_close_to_nominal():
    """Over many synthetic data sets the 90% interval holds the true D about 90% of the time."""
    v = np.geomspace(0.5, 4.43, 8)
    D_true = 20000.0
    hits = 0
    n = 60
    for seed in range(n):
        eps = _synth(D_true, v, 0.02, seed=seed)
        r = fit_damping(v, eps, np.full(v.size, 0.02), tablet_mass=M_TAB, confidence=0.9, **TABLET)
        hits += r.D_low <= D_true <= r.D_high
    assert 0.75 <= hits / n <= 1.0


def test_unweighted_fit_estimates_the_scatter():
    v = np.geomspace(0.5, 4.43, 15)
    eps = _synth(8000.0, v, 0.015, seed=3, tablet=False)
    r = fit_damping(v, eps, E=6e9, nu=0.3, rho=1560.0, d=TABLET["d"])
    assert not r.weighted
    assert r.D_low < 8000.0 < r.D_high
    exact = fit_damping(v, _synth(8000.0, v, 0.0, seed=0, tablet=False), E=6e9, nu=0.3, rho=1560.0,
                        d=TABLET["d"])
    assert exact.D == pytest.approx(8000.0, rel=1e-6)


def test_tablet_mass_matters():
    """The same data give a D lower by the density shift when read as a full sphere (Sec. IV A)."""
    v = np.geomspace(0.5, 4.43, 10)
    eps = _synth(30000.0, v, 0.0, seed=0)
    tab = fit_damping(v, eps, tablet_mass=M_TAB, **TABLET)
    sph = fit_damping(v, eps, **TABLET)
    # beta ~ D rho^(-2/5): same beta needs D_sphere = D_tablet (rho / rho_eff)^(-2/5)
    ratio = tablet_correction(R=TABLET["d"] / 2, m_tablet=M_TAB, rho=1560.0).mass_ratio
    assert sph.D / tab.D == pytest.approx(ratio**0.4, rel=1e-5)


def test_csv_heights_give_sqrt_h_over_H(tmp_path):
    p = tmp_path / "drops.csv"
    p.write_text("# synthetic\nH,h\n1.0,0.36\n0.5,0.2\n\n0.2,0.1\n")
    data = read_drop_csv(p, g=9.81)
    np.testing.assert_allclose(data.eps, np.sqrt([0.36, 0.4, 0.5]))
    np.testing.assert_allclose(data.v, np.sqrt(2 * 9.81 * np.array([1.0, 0.5, 0.2])))
    assert data.lines.tolist() == [3, 4, 6]
    assert data.sigma is None and data.kind == "H-h"


def test_csv_round_trip_recovers_D(tmp_path):
    v = np.geomspace(0.6, 4.43, 10)
    eps = _synth(25000.0, v, 0.01, seed=11)
    p = tmp_path / "d.csv"
    p.write_text("v,eps,sigma\n" + "".join(f"{a:.17g},{b:.17g},0.01\n" for a, b in zip(v, eps)))
    r = fit_csv(p, tablet_mass=M_TAB, **TABLET)
    assert r.D_low < 25000.0 < r.D_high


def test_every_invalid_row_is_reported(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("H,h,sigma\n1,0.4,0.01\n1,1.2,0.01\n0.5,x,0.01\n,0.1,0.01\n-1,0.1,0.01\n1,0.3,0\n0.8,0.3,0.02\n")
    with pytest.raises(DataError) as ei:
        read_drop_csv(p)
    lines = [n for n, _ in ei.value.problems]
    assert lines == [3, 4, 5, 6, 7]
    msg = str(ei.value)
    assert "\n" not in msg and "h = 1.2 m > H = 1.0 m" in msg and "missing H" in msg


def test_eps_outside_unit_interval_and_bad_header(tmp_path):
    p = tmp_path / "e.csv"
    p.write_text("v,eps\n1,0.5\n2,-0.1\n3,1.01\n")
    with pytest.raises(DataError, match="line 3.*line 4"):
        read_drop_csv(p)
    p.write_text("speed,eps\n1,0.5\n")
    with pytest.raises(DataError, match="unknown column"):
        read_drop_csv(p)


def test_cli_fit_exit_codes(tmp_path, capsys):
    from physics.cli import main

    base = ["--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "0.01052", "--tablet-mass", "5e-4"]
    bad = tmp_path / "bad.csv"
    bad.write_text("v,eps\n1,0.5\n2,abc\n3,2\n")
    assert main(["fit", str(bad), *base]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "line 3" in err and "line 4" in err
    good = tmp_path / "good.csv"
    v = np.geomspace(0.6, 4.43, 6)
    good.write_text("v,eps\n" + "".join(f"{a:.17g},{b:.17g}\n" for a, b in zip(v, _synth(30000.0, v, 0.005, 1))))
    assert main(["fit", str(good), *base, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["D_low"] < 30000.0 < out["D_high"] and len(out["curve"]["v"]) == 200


def test_bad_api_input():
    with pytest.raises(ValueError, match="eps contains"):
        fit_damping([1.0, 2.0], [0.5, 1.5], **TABLET)
    with pytest.raises(ValueError, match="confidence"):
        fit_damping([1.0, 2.0], [0.5, 0.4], confidence=1.0, **TABLET)
