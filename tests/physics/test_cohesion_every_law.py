"""JKR cohesion with every damping law of the registry: the law's own force summed with the JKR force.

With ``gamma -> 0`` the JKR contact becomes Hertz's and its end (delta_c -> 0) the overlap's, so the
cohesive eps must tend to the law's own no-cohesion eps with the overlap criterion. Pairs that a law
does not register are refused, naming the law and what it supports, in the API and the CLI.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import physics
from physics import cli, cohesion, laws
from physics.integrate import solve_reduced

MCC = dict(E=6e9, nu=0.3, rho=1560.0)


def _params(law: str, d: float, v: float, b: float = 0.3) -> dict:
    """The law's parameter giving the group ``b`` at ``v`` (eps0 laws: eps0 = 0.7)."""
    name = laws.LAWS[law].params[0].name
    if name == "eps0":
        return {"eps0": 0.7}
    unit = physics.Collision(physics.Material(**MCC, D=1.0 if name == "D" else 0.0), d=d, target="free-sphere",
                             damping=law, **({} if name == "D" else {name: 1.0}))
    return {name: b / float(unit.group(v))}


def test_every_law_pairs_with_its_own_force():
    assert all("own" in lw.cohesion for lw in laws.LAWS.values())
    assert set(cohesion.cohesion_laws()) == set(laws.names())


@pytest.mark.parametrize("law", laws.names())
def test_reduced_jkr_eps_tends_to_the_law_overlap_eps_as_kappa_vanishes(law):
    b = 0.3
    ref = solve_reduced(b, law=law, criterion="overlap", rtol=1e-13).eps
    r0 = cohesion.solve_cohesive_reduced(b, 0.0, damping="own", law=law)
    assert r0.eps == pytest.approx(ref, rel=1e-9)
    diffs = []
    for kappa in (1e-1, 1e-2, 1e-3):
        r = cohesion.solve_cohesive_reduced(b, kappa, damping="own", law=law)
        assert not r.captured and abs(r.residual) < 1e-9
        diffs.append(abs(r.eps - ref))
    assert diffs[0] > 1e-4  # the adhesion is felt
    assert diffs[1] < diffs[0] and diffs[2] < diffs[1] / 3 and diffs[2] < 2e-3


@pytest.mark.parametrize("law", laws.names())
def test_si_jkr_eps_tends_to_the_no_cohesion_eps_as_gamma_vanishes(law):
    d, v = 1e-3, 0.1
    p = _params(law, d, v)
    ref = float(physics.collide(np.array([v]), target="free-sphere", d=d, criterion="overlap", damping=law,
                                method="direct", **MCC, **p).eps[0])
    eps = [float(cohesion.cohesive_collide(v, target="free-sphere", d=d, gamma=g, law=law, **MCC, **p).eps)
           for g in (1e-2, 1e-5, 1e-8, 0.0)]
    assert eps[-1] == pytest.approx(ref, rel=1e-9)
    errs = [abs(e - ref) for e in eps[:-1]]
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-4 * ref


def test_own_differs_from_the_paper_eq10_only_through_the_contact_radius():
    """HKK's own force D sqrt(r delta) ddelta and eq. 10's D a ddelta agree without adhesion, not with it."""
    b = 0.5
    own0 = cohesion.solve_cohesive_reduced(b, 0.0, damping="own", law="hkk").eps
    eq0 = cohesion.solve_cohesive_reduced(b, 0.0, damping="eq10").eps
    assert own0 == pytest.approx(eq0, rel=1e-10)
    own = cohesion.solve_cohesive_reduced(b, 0.3, damping="own", law="hkk").eps
    eq = cohesion.solve_cohesive_reduced(b, 0.3, damping="eq10").eps
    assert abs(own - eq) > 1e-4


def test_a_pair_not_registered_is_refused_naming_the_law_and_the_supported_ones(capsys):
    kw = dict(target="free-sphere", d=1e-3, gamma=0.01, **MCC)
    with pytest.raises(ValueError, match=r"jkr_damping = 'eq10' does not pair with damping = 'velocity'; valid: own"):
        cohesion.cohesive_collide(0.1, law="velocity", eta0=1e-3, damping="eq10", **kw)
    toy = laws.DampingLaw("toy_dry", "toy law", "a test", laws.FORMS["sqrt"],
                          (laws.Parameter("eta0", "kg/(m^0.5 s)", 0.0, math.inf, "toy coefficient"),),
                          lambda g, p: p["eta0"], gravity=True)
    laws.register(toy)
    try:
        with pytest.raises(ValueError, match=r"damping = 'toy_dry' has no cohesive \(JKR\) pairing defined; "
                                             r"valid with cohesion: hkk, prescribed"):
            cohesion.cohesive_collide(0.1, law="toy_dry", eta0=1.0, **kw)
        code = cli.main(["restitution", "--target", "free-sphere", "--E", "6e9", "--nu", "0.3", "--rho", "1560",
                         "--d", "1e-3", "--v", "0.1", "--gamma", "0.01", "--damping", "toy_dry", "--eta0", "1"])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1 and "toy_dry" in err and "hkk" in err
    finally:
        laws.unregister("toy_dry")
    code = cli.main(["restitution", "--target", "free-sphere", "--E", "6e9", "--nu", "0.3", "--rho", "1560",
                     "--d", "1e-3", "--v", "0.1", "--gamma", "0.01", "--damping", "velocity", "--eta0", "1e-3",
                     "--jkr-damping", "eq16"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "'velocity'" in err and "valid: own" in err


def test_cli_runs_a_law_with_cohesion(capsys):
    d, v = 1e-3, 0.1
    p = _params("velocity", d, v)
    code = cli.main(["restitution", "--target", "free-sphere", "--E", "6e9", "--nu", "0.3", "--rho", "1560",
                     "--d", str(d), "--v", str(v), "--gamma", "1e-6", "--damping", "velocity",
                     "--eta0", repr(p["eta0"]), "--json"])
    import json

    out = json.loads(capsys.readouterr().out)
    want = cohesion.cohesive_collide(v, target="free-sphere", d=d, gamma=1e-6, law="velocity", **MCC, **p)
    assert code == 0 and out["eps"][0] == pytest.approx(float(want.eps), rel=1e-12)


def test_chi_is_stated_where_it_is_free_of_v():
    kw = dict(target="free-sphere", d=1e-3, gamma=0.01, **MCC)
    hkk = cohesion.cohesive_collide(0.1, law="hkk", damping="own", D=1000.0, **kw)
    assert hkk.chi == pytest.approx(cohesion.cohesive_collide(0.1, D=1000.0, **kw).chi, rel=1e-12)
    visco = cohesion.cohesive_collide(0.1, law="viscoelastic", eta0=1.0 / physics.Collision(
        physics.Material(**MCC), d=1e-3, target="free-sphere").geometry.m_eff, **kw)
    assert math.isfinite(visco.chi)
    assert math.isnan(cohesion.cohesive_collide(0.1, law="velocity", eta0=1e-3, **kw).chi)
