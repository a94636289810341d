"""JKR contact mechanics (Sec. V, eqs. 11-15): landmarks, inversion, energy, conventions."""

import math

import numpy as np
import pytest

from physics import jkr

E, R, W = 3.3e9, 7.5e-5, 0.14  # a type C MCC contact with w = 2 * 70 mJ/m^2


def test_eq13_exponent_restored_zero_force_at_a0():
    # eq. 13 with the exponent 1/3: F_JKR(a0) = 0 in eq. 12 and a0 has dimension of length
    a0 = float(jkr.equilibrium_radius(W, E, R))
    assert abs(jkr.force_of_a(a0, W, E, R)) < 1e-12 * 4 * E * a0**3 / (3 * R)
    assert a0 == pytest.approx((9 * math.pi * W * R**2 / (2 * E)) ** (1 / 3), rel=1e-15)


def test_eq14_eq15_equal_eq11_eq12_without_stray_factor():
    a0 = float(jkr.equilibrium_radius(W, E, R))
    a = a0 * np.linspace(0.2, 3.0, 50)
    d14 = a**2 / R * (1 - 2 / 3 * np.sqrt(a0**3 / a**3))
    f15 = 4 * E * a**3 / (3 * R) * (1 - np.sqrt(a0**3 / a**3))
    np.testing.assert_allclose(jkr.delta_of_a(a, W, E, R), d14, rtol=1e-12, atol=1e-12 * a0**2 / R)
    np.testing.assert_allclose(jkr.force_of_a(a, W, E, R), f15, rtol=1e-12, atol=1e-9 * E * a0**3 / R)


def test_landmarks_sec_v_text():
    # Sec. V: delta = 0 at 0.76 a0; pull-off -3 pi gamma r at 0.63 a0; separation at 0.30 a0, 5/9 F_po
    lm = jkr.landmarks(W, E, R)
    a0 = lm["a0"]
    assert lm["snap_in"]["a"] / a0 == pytest.approx(0.76, abs=5e-3)
    assert abs(lm["snap_in"]["delta"]) < 1e-14 * a0**2 / R
    assert lm["pull_off"]["a"] / a0 == pytest.approx(0.63, abs=5e-3)
    assert lm["separation"]["a"] / a0 == pytest.approx(0.30, abs=5e-3)
    fpo = float(jkr.pull_off_force(W, R))
    assert fpo == pytest.approx(-3 * math.pi * (W / 2) * R, rel=1e-14)  # w = 2 gamma
    assert lm["pull_off"]["force"] == pytest.approx(fpo, rel=1e-12)
    assert lm["separation"]["force"] == pytest.approx(5 / 9 * fpo, rel=1e-12)
    assert lm["snap_in"]["force"] == pytest.approx(8 / 9 * fpo, rel=1e-12)
    # the landmarks are extrema: numerical derivatives vanish there
    h = 1e-6 * a0
    for name, fn in (("pull_off", jkr.force_of_a), ("separation", jkr.delta_of_a)):
        a = lm[name]["a"]
        der = (fn(a + h, W, E, R) - fn(a - h, W, E, R)) / (2 * h)
        scale = (fn(a0, W, E, R) - fn(0.5 * a0, W, E, R)) / (0.5 * a0) if name == "x" else None
        assert abs(der) < 1e-6 * abs(fn(2 * a0, W, E, R) / a0)


@pytest.mark.parametrize("kappa", [1e-12, 1e-3, 1.0, 7.0, 1e5])
def test_inversion_exact_to_rounding_on_stable_branch(kappa):
    ac = jkr.SEPARATION_RATIO * kappa ** (2 / 3)
    al = ac * np.concatenate([1 + np.logspace(-12, 0, 40), np.logspace(0.5, 10, 40)])
    x = jkr.x_of_alpha(al, kappa)
    back = np.array([jkr.alpha_of_x(float(xx), kappa) for xx in x])
    # backward error: residual of the quartic at rounding level
    res = np.abs(jkr.x_of_alpha(back, kappa) - x) / np.maximum(np.abs(x), al * al)
    assert res.max() < 2e-15 * 8
    # forward error where the branch is well conditioned (alpha > 1.1 alpha_c; condition number ~ 1/(alpha - alpha_c))
    good = al > 1.1 * ac
    assert np.max(np.abs(back[good] / al[good] - 1)) < 1e-13
    assert np.all(back >= ac * (1 - 1e-15))  # always on the stable branch (to rounding)


def test_inversion_limits_and_clipping():
    assert jkr.alpha_of_x(4.0, 0.0) == 2.0 and jkr.alpha_of_x(-1.0, 0.0) == 0.0
    k = 0.5
    ac, xc = jkr.reduced_landmarks(k)["delta_c"]
    assert jkr.alpha_of_x(xc - 1.0, k) == pytest.approx(ac, rel=1e-15)
    assert jkr.alpha_of_x(float("nan"), k) == pytest.approx(ac)  # never NaN
    # snap-in: x = 0 gives (4/9)^(1/3) a0
    assert jkr.alpha_of_x(0.0, k) == pytest.approx(jkr.SNAP_IN_RATIO * k ** (2 / 3), rel=1e-14)
    # SI: a(delta) with gamma = 0 is Hertz
    np.testing.assert_allclose(jkr.a_of_delta([1e-9, -1e-9], 0.0, E, R), [math.sqrt(R * 1e-9), 0.0])


def test_constants_recomputed():
    for t, p in ((jkr.SNAP_IN_RATIO, 2 / 3), (jkr.PULL_OFF_RATIO, 1 / 2), (jkr.SEPARATION_RATIO, 1 / 6)):
        assert t**1.5 == pytest.approx(p, rel=1e-14)


def test_energy_reduced_matches_independent_si_form_and_derivative():
    # reduced u(alpha) vs the Hertz + flat-punch - surface energy form, and dU/d delta = F
    a0 = float(jkr.equilibrium_radius(W, E, R))
    a = a0 * np.linspace(0.31, 2.0, 30)
    U = jkr.energy_of_a(a, W, E, R)
    # reduced with kappa = 1: unit length a0^2/R for delta, a0 for a; energy unit (4E/3R) a0^5 / R ...
    u = jkr.reduced_energy(a / a0, 1.0)
    scale = 4 * E * a0**5 / (3 * R**2)
    np.testing.assert_allclose(U, u * scale, rtol=1e-12, atol=1e-14 * scale)
    h = 1e-7 * a0
    dU = (jkr.energy_of_a(a + h, W, E, R) - jkr.energy_of_a(a - h, W, E, R))
    dd = (jkr.delta_of_a(a + h, W, E, R) - jkr.delta_of_a(a - h, W, E, R))
    np.testing.assert_allclose(dU / dd, jkr.force_of_a(a, W, E, R), rtol=1e-6,
                               atol=1e-7 * E * a0**3 / R)


def test_conventions_and_validation():
    assert jkr.work_of_adhesion(0.07, "surface-energy") == pytest.approx(0.14)
    assert jkr.work_of_adhesion(0.07, "work-of-adhesion") == pytest.approx(0.07)
    with pytest.raises(ValueError, match="gamma"):
        jkr.work_of_adhesion(-1.0)
    with pytest.raises(ValueError, match="gamma"):
        jkr.work_of_adhesion(float("inf"))
    with pytest.raises(ValueError, match="adhesion_convention"):
        jkr.work_of_adhesion(0.1, "surface")
