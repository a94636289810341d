"""The damping-law registry (physics.laws): contract, mappings between laws, asymptotes, tables, layers."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.special import beta as beta_fn

import physics
from physics import api, data, laws, master
from physics.geometry import target_geometry
from physics.integrate import NeverSeparates, solve_reduced

ROOT = Path(__file__).resolve().parents[2]
MCC = dict(E=6e9, nu=0.3, rho=1560.0)
V = np.array([0.05, 0.4, 4.43, 30.0])


def _meff(target, d):
    return target_geometry(target, d=d, **MCC).m_eff


# ----------------------------------------------------------------- mappings to LAMMPS's coefficients

@pytest.mark.parametrize("target", ["fixed-sphere", "plane", "free-sphere", "free-cylinder"])
def test_viscoelastic_is_hkk_with_D_equal_eta0_times_m_eff(target):
    # LAMMPS: F = eta0 m_eff a ddelta, a = sqrt(r_eff delta); eq. 5: F = D sqrt(r_eff delta) ddelta
    d, D = 2e-3, 12000.0
    eta0 = D / _meff(target, d)
    for crit in ("force", "overlap"):
        h = physics.collide(V, target=target, d=d, D=D, criterion=crit, **MCC)
        w = physics.collide(V, target=target, d=d, damping="viscoelastic", eta0=eta0, criterion=crit, **MCC)
        np.testing.assert_allclose(w.group, h.group, rtol=1e-14)
        np.testing.assert_allclose(w.eps, h.eps, rtol=1e-13)
        np.testing.assert_allclose(w.tau, h.tau, rtol=1e-13)


def test_coeff_restitution_is_eq6_exactly():
    # sqrt(3/2) 2 sqrt(5/6) sqrt(4/3) = 2 sqrt(5/3): LAMMPS's constants are eq. 6's
    for e0 in (0.05, 0.3, 0.5, 0.9, 1.0):
        a = physics.collide(V, d=1e-3, damping="coeff_restitution", eps0=e0, criterion="overlap", **MCC)
        b = physics.collide(V, d=1e-3, damping="prescribed", eps0=e0, criterion="overlap", **MCC)
        np.testing.assert_allclose(a.group, b.group, rtol=1e-14)
        np.testing.assert_allclose(a.eps, e0, atol=1e-10)  # the prescribed eps, at every v


def test_coeff_restitution_refuses_eps0_zero_as_lammps_does():
    with pytest.raises(ValueError, match=r"eps0 = 0.0 is out of range; valid range: \(0, 1\]"):
        physics.collide(V, d=1e-3, damping="coeff_restitution", eps0=0.0, **MCC)


def test_tsuji_polynomial_and_its_mass_factor():
    # Marshall's fit is alpha(1) ~ 0 and alpha(0) = 1.2728; with the sqrt 2 of Tsuji's particle mass
    # it reproduces eps0 (overlap criterion) to the fit's accuracy, without it (LAMMPS 2025.7.22) not.
    assert laws.tsuji_alpha(0.0) == pytest.approx(1.2728)
    assert abs(laws.tsuji_alpha(1.0)) < 1e-3
    e0 = np.array([0.2, 0.5, 0.8])
    b_sqrt2 = [math.sqrt(2.0) * laws.tsuji_alpha(e) for e in e0]
    got = [solve_reduced(b, law="tsuji", criterion="overlap").eps for b in b_sqrt2]
    np.testing.assert_allclose(got, e0, atol=0.02)
    lam = physics.restitution([1.0], d=1e-3, damping="tsuji", eps0=0.5, criterion="overlap", **MCC)
    assert lam[0] > 0.6  # the released LAMMPS's tsuji damps less than its eps0 says


def test_velocity_and_mass_velocity_share_the_dashpot_form():
    d = 1e-3
    m = _meff("free-sphere", d)
    a = physics.collide(V, target="free-sphere", d=d, damping="velocity", eta0=3e4 * m, **MCC)
    b = physics.collide(V, target="free-sphere", d=d, damping="mass_velocity", eta0=3e4, **MCC)
    np.testing.assert_allclose(a.eps, b.eps, rtol=1e-13)
    # damping grows at low velocity: b ~ v^(-1/5), eps rises with v
    assert np.all(np.diff(a.eps) > 0)
    np.testing.assert_allclose(a.group, (3e4) * target_geometry("free-sphere", d=d, **MCC).k ** -0.4 * V**-0.2,
                               rtol=1e-14)


def test_parameters_are_checked_by_the_law():
    with pytest.raises(ValueError, match=r"eta0 = None is not valid with damping = 'velocity'; valid range: \[0, inf\) kg/s"):
        physics.restitution(V, d=1e-3, damping="velocity", **MCC)
    with pytest.raises(ValueError, match=r"eta0 = -1.0 1/s is out of range"):
        physics.restitution(V, d=1e-3, damping="mass_velocity", eta0=-1.0, **MCC)
    with pytest.raises(ValueError, match="damping = 'nope'"):
        physics.restitution(V, d=1e-3, damping="nope", **MCC)
    with pytest.raises(ValueError, match="valid values"):
        api.Collision(physics.Material(**MCC), d=1e-3, damping="eq7")


# ----------------------------------------------------------------- Table II from the group

@pytest.mark.parametrize("name", ["hkk", "velocity", "mass_velocity", "viscoelastic"])
def test_table_ii_exponents_give_the_exact_shift(name):
    from physics.scaling import shift

    law = laws.get(name)
    par = law.params[0].name
    ex = law.exponents()
    base = dict(d=1e-3, **MCC)
    val = {"D": 12000.0, "viscoelastic": 1e9, "velocity": 0.025, "mass_velocity": 3e4}.get(name if par == "eta0" else par)
    for key, factor in (("E", 10.0), ("d", 0.1), ("rho", 2.0), (par, 3.0)):
        new = dict(base)
        newval = val
        if key == par:
            newval = val * factor
        else:
            new[key] = base[key] * factor
        kb = {"D": val} if par == "D" else {"eta0": val}
        kn = {"D": newval} if par == "D" else {"eta0": newval}
        cb = api._collision("plane", base["E"], base["nu"], base["rho"], base["d"], kb.get("D", 0.0), name, None,
                            kb.get("eta0"))
        cn = api._collision("plane", new["E"], new["nu"], new["rho"], new["d"], kn.get("D", 0.0), name, None,
                            kn.get("eta0"))
        sh = shift(cb, cn)
        assert sh.v_factor == pytest.approx(factor ** (-ex[key] / ex["v"]), rel=1e-12)
        vb = np.array([0.3, 3.0])
        eb = physics.restitution(vb, damping=name, **base, **kb)
        en = physics.restitution(vb * sh.v_factor, damping=name, **new, **kn)
        np.testing.assert_allclose(en, eb, rtol=1e-9)
        tb = physics.collision_time(vb, damping=name, **base, **kb)
        tn = physics.collision_time(vb * sh.v_factor, damping=name, **new, **kn)
        np.testing.assert_allclose(tn, sh.tau_factor * tb, rtol=1e-9)


def test_hkk_exponents_are_the_papers():
    # beta ~ D E^(-3/5) d^(-1) rho^(-2/5) v^(1/5): every row of Table II
    assert laws.get("hkk").exponents() == {"E": -0.6, "d": -1.0, "rho": -0.4, "D": 1.0, "v": 0.2}
    assert laws.get("hkk").pure_shift and laws.get("velocity").pure_shift
    assert not laws.get("prescribed").pure_shift and not laws.get("tsuji").pure_shift


def test_flat_laws_have_no_shift_for_a_new_level():
    from physics.scaling import shift

    a = api._collision("plane", 6e9, 0.3, 1560.0, 1e-3, 0.0, "tsuji", 0.5)
    b = api._collision("plane", 6e10, 0.3, 1560.0, 1e-3, 0.0, "tsuji", 0.5)
    sh = shift(a, b)
    assert sh.v_factor == 1.0 and sh.tau_factor == pytest.approx(10 ** -0.4)
    with pytest.raises(ValueError, match="flat"):
        shift(a, api._collision("plane", 6e9, 0.3, 1560.0, 1e-3, 0.0, "tsuji", 0.6))


# ----------------------------------------------------------------- reduced forms: asymptotes, tables

@pytest.mark.parametrize("form", ["sqrt", "quarter", "dashpot"])
def test_small_damping_limit_closed_form(form):
    f = laws.FORMS[form]
    a = f.alpha
    c1 = 0.8 * (1.25) ** (0.4 * (1 + a)) * beta_fn(0.4 * (1 + a), 1.5)
    assert f.small_damping == pytest.approx(c1, rel=1e-15)
    law = next(n for n, lw in laws.LAWS.items() if lw.form.name == form)
    for crit in ("force", "overlap"):
        r = solve_reduced(1e-9, law=law, criterion=crit)
        assert r.one_minus_eps / 1e-9 == pytest.approx(c1, rel=2e-5)


def test_substitution_exponents():
    assert [laws.FORMS[k].m for k in ("sqrt", "quarter", "dashpot")] == [2, 4, 2]


def test_dashpot_strong_damping_asymptote_force_criterion():
    # b >> 1: the dashpot stops the body at x = 1/b within t ~ 1/b; Hertz then pushes back at
    # x' = -x^(3/2)/b, where the force vanishes: eps -> b^(-3/2) / b = b^(-5/2)
    for b in (1e2, 1e3, 1e5):
        r = solve_reduced(b, law="velocity", criterion="force")
        assert r.eps * b**2.5 == pytest.approx(1.0, abs=5e-3 * 1e2 / b)


@pytest.mark.exhaustive  # two integrations of the creep next to the capture group: ~20 s
def test_dashpot_captures_with_the_overlap_criterion():
    bc = laws.DASHPOT_CAPTURE
    below = solve_reduced(bc * (1 - 2e-4), law="velocity", criterion="overlap")
    assert 0.0 < below.eps < 2e-3
    with pytest.raises(NeverSeparates, match="overlap does not return to zero"):
        solve_reduced(bc * (1 + 2e-4), law="velocity", criterion="overlap")


@pytest.mark.exhaustive  # one creep integration of ~16 s (the capture itself is checked above, in reduced form)
def test_the_api_names_the_dashpot_capture():
    with pytest.raises(ValueError, match="damping = 'mass_velocity' with criterion = 'overlap'"):
        physics.restitution([1e-4], d=1e-3, damping="mass_velocity", eta0=1e6, criterion="overlap", **MCC)


@pytest.mark.parametrize("criterion", ["force", "overlap"])
def test_dashpot_table_matches_direct_integration(criterion):
    rng = np.random.default_rng(7)
    hi = laws.FORMS["dashpot"].group_max(criterion)
    b = np.exp(rng.uniform(math.log(1e-7), math.log(hi), 12))
    b = np.append(b, [1.5e-7 * 1.0115, hi * 0.99])  # between knots near both ends
    eps, ome, tau, xm = master.lookup(b, criterion, form="dashpot")
    for i, bi in enumerate(b):
        r = solve_reduced(float(bi), form="dashpot", criterion=criterion)
        assert eps[i] == pytest.approx(r.eps, rel=1e-9)
        assert ome[i] == pytest.approx(r.one_minus_eps, rel=1e-9)
        assert tau[i] == pytest.approx(r.tau, rel=1e-9)
        assert xm[i] == pytest.approx(r.x_max, rel=1e-9)
    # beyond the table: integrated directly, continuous at the edge
    e_in = master.lookup(np.array([hi * 0.999]), criterion, form="dashpot")[0][0]
    e_out = master.lookup(np.array([hi * 1.001]), criterion, form="dashpot")[0][0]
    assert e_out < e_in and e_out == pytest.approx(e_in, rel=1e-2)


def test_dashpot_table_below_the_grid_uses_the_small_damping_limit():
    # the force criterion's first correction is b^(2/3) (ReducedForm.small_damping_exponent): the edge
    # formula keeps 1 - eps to 1e-9 below the grid, where a correction linear in b would not
    b = np.array([1e-10, 1e-9, 3e-8])
    for crit in ("force", "overlap"):
        _, ome, tau, _ = master.lookup(b, crit, form="dashpot")
        for i, bi in enumerate(b):
            r = solve_reduced(float(bi), form="dashpot", criterion=crit)
            assert ome[i] == pytest.approx(r.one_minus_eps, rel=1e-9)
            assert tau[i] == pytest.approx(r.tau, rel=1e-9 if i < 2 else 1e-8)


def test_si_kernel_composes_hertz_and_damping():
    g = target_geometry("plane", d=1e-3, **MCC)
    law = laws.get("velocity")
    F = law.force(g, {"eta0": 2.0}, np.array([1e-6, 0.0, -1e-6]), np.array([0.5, 0.5, 0.5]))
    el = 4.0 / 3.0 * g.E_eff * math.sqrt(g.r_eff) * 1e-9
    np.testing.assert_allclose(F, [el + 1.0, 0.0, 0.0], rtol=1e-14)


# ----------------------------------------------------------------- adding a law changes no other file

def test_a_toy_law_appears_everywhere(tmp_path):
    toy_form = laws.ReducedForm("toy", 0.3, table="toy_tables", table_max=(("force", 10.0), ("overlap", 1.0)))
    toy = laws.DampingLaw(
        "toy", "toy law", "a test", toy_form,
        (laws.Parameter("eta0", "kg m^-0.3 s^-1", 0.0, math.inf, "toy coefficient"),),
        lambda g, p: p["eta0"],
    )
    laws.register(toy)
    try:
        assert "toy" in api.DAMPINGS
        r = physics.collide([1.0, 2.0], d=1e-3, damping="toy", eta0=5.0, method="direct", **MCC)
        assert np.all((r.eps > 0) & (r.eps < 1))
        # the same group and reduced problem as the registry says
        g = target_geometry("plane", d=1e-3, **MCC)
        b = 5.0 / g.m_eff * g.k ** (-0.4 * 1.3) * 2.0 ** (0.2 * (4 * 0.3 - 1))
        assert r.group[1] == pytest.approx(b, rel=1e-14)
        assert solve_reduced(b, law="toy").eps == pytest.approx(r.eps[1], rel=1e-12)
        assert toy.form.m == 10  # t = s^10 makes x^(3/10) and x^(3/2) analytic
        # the CLI offers it and runs it
        from physics.cli import build_parser, main

        act = next(a for a in build_parser()._subparsers._group_actions[0].choices["restitution"]._actions
                   if a.dest == "damping")
        assert "toy" in act.choices
        assert main(["restitution", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-3", "--v", "1",
                     "--damping", "toy", "--eta0", "5", "--method", "direct", "--json"]) == 0
        # the tables' builder knows its table
        assert "toy_tables" in [s.name for s in data.specs()]
        sp = data.spec("toy_tables")
        assert sp.build.args == ("toy",)
        assert master._form_grid(toy_form, "force").size == 801
    finally:
        laws.unregister("toy")
    assert "toy" not in api.DAMPINGS and "toy_tables" not in data.REGISTRY and "toy" not in laws.FORMS


def test_registry_contract_is_written_down():
    doc = laws.__doc__
    for word in ("Contract", "coefficient", "form", "params", "never_separates", "cohesion", "gravity"):
        assert word in doc


def test_no_string_branches_on_law_names_outside_the_registry():
    pat = re.compile(r"""(==|!=|\bin)\s*\(?\s*["'](hkk|prescribed)["']|["'](hkk|prescribed)["']\s*(==|!=)"""
                     r"""|choices\s*=\s*\(\s*["']hkk""")
    bad = []
    for folder in ("physics", "explorer"):
        for p in (ROOT / folder).rglob("*.py"):
            if p.name == "laws.py":
                continue
            for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1):
                if pat.search(line):
                    bad.append(f"{p.relative_to(ROOT)}:{i}: {line.strip()}")
    assert not bad, "\n".join(bad)
