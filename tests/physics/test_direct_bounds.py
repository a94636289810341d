"""Direct integration is bounded per reduced form (physics.laws.ReducedForm.direct_max).

Below its bound each form's collision integrates to a positive eps on the strong-damping power law;
above it the API and the CLI refuse by name (never an internal error), with the table method
(``restitution`` defaults to it) as well as the direct ones; and the ball drop, whose contacts are
integrated directly at any group, keeps eps positive and on the no-gravity value far beyond it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import physics
from physics import gravity, laws
from physics.cli import main as cli_main
from physics.integrate import solve_reduced

#: One registered law per reduced form.
FORM_LAWS = {lw.form.name: name for name, lw in reversed(list(laws.LAWS.items()))}


@pytest.mark.parametrize("form", sorted(laws.FORMS))
def test_every_form_integrates_up_to_its_bound_on_the_strong_damping_power_law(form):
    law = FORM_LAWS[form]
    top = laws.FORMS[form].direct_max
    assert math.isfinite(top)
    bs = np.geomspace(top / 1e4, top, 5)
    eps = np.array([solve_reduced(float(b), law=law, criterion="force").eps for b in bs])
    assert np.all(eps > 0.0) and np.all(eps < 1e-10)
    # eps ~ b^-p for strong damping: the local exponent is the same on every interval up to the bound
    slopes = np.diff(np.log(eps)) / np.diff(np.log(bs))
    assert np.ptp(slopes) < 1e-6 and slopes[0] < -1.0, slopes


#: A sphere with the constant dashpot (form ``dashpot``): the group grows as v^-1/5, so a slow enough
#: impact passes the bound (group 4.8e24 at v = 1e-30 m/s).
DASHPOT = dict(E=1e6, nu=0.3, rho=100.0, d=1e-8, damping="velocity", eta0=1e6, target="plane")


@pytest.mark.parametrize("method", ["table", "direct", "DOP853"])
def test_a_group_beyond_the_bound_is_refused_by_name(method):
    with pytest.raises(ValueError, match=r"^group = 4\.82e\+24 \(damping = 'velocity'\).*above 1e\+20; valid"):
        physics.collide([1e-30], method=method, **DASHPOT)
    assert physics.collide([1e-5], method=method, **DASHPOT).eps[0] > 0.0  # group 4.8e19: answered


def test_the_cli_refuses_it_in_one_line_with_exit_2(capsys):
    argv = ["restitution", "--E", "1e6", "--nu", "0.3", "--rho", "100", "--d", "1e-8", "--damping", "velocity",
            "--eta0", "1e6", "--v", "1e-30"]
    rc = cli_main(argv)
    err = capsys.readouterr().err.strip()
    assert rc == 2 and "\n" not in err and "internal error" not in err
    assert "group = 4.82e+24" in err and "valid:" in err


@pytest.mark.parametrize("law", ["hkk", "tsuji", "velocity"])
def test_strong_damping_under_gravity_keeps_eps_positive_and_equal_to_the_no_gravity_value(law):
    # Far above the bound of the no-gravity integrator the gravity integrator still resolves the
    # contact (its own scaling), and eps comes from the overlap at the zero of the force: positive,
    # and on the no-gravity value where both integrate.
    below = laws.LAWS[law].form.direct_max / 1e4
    ref = solve_reduced(below, law=law, criterion="force").eps
    assert gravity.solve_contact_gravity(below, 0.0, law=law).eps == pytest.approx(ref, rel=1e-9)
    for b in (1e30, 1e33):
        assert gravity.solve_contact_gravity(b, 0.0, law=law).eps > 0.0


def test_the_trace_beyond_the_bound_says_which_way_to_move():
    # the dashpot's group falls with v (exponent -1/5) and rises with eta0
    with pytest.raises(ValueError, match=r"above 1e\+20; valid: a larger v or a smaller eta0$"):
        physics.trace(1e-30, **DASHPOT)
    with pytest.raises(ValueError, match=r"above 1e\+30; valid: a smaller v or a smaller D$"):
        physics.trace(1e180, E=1e3, nu=0.1, rho=1.0, d=1.0, D=1.0, target="plane")
