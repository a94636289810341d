"""The ball-drop view (Fig. 5a) follows the selected damping law (explorer.physics_views, explorer.store)."""

from __future__ import annotations

import numpy as np
import pytest

import physics
from explorer.physics_views import GravityView
from explorer.state import DashboardState
from physics import gravity


@pytest.mark.parametrize("law, value", [("tsuji", {"eps0": 0.6}), ("velocity", {"eta0": 3e-3})])
def test_the_drop_and_both_curves_are_the_selected_laws(law, value):
    st = DashboardState(gravity=True)
    view = GravityView(st)
    hkk = view.data
    st.param.update(damping=law, **value)
    g = view.data
    assert g is not hkk and not view.alert.visible, view.alert.object
    kw = dict(E=st.E, nu=st.nu, rho=st.rho, d=st.d)
    dr = gravity.drop(**kw, H=g.H, damping=law, **value)
    np.testing.assert_allclose(g.drop_eps, [r.eps for r in dr.rebounds][:len(g.drop_eps)], rtol=1e-12)
    assert g.v_cutoff == pytest.approx(dr.v_cutoff, rel=1e-12)
    r0 = physics.collide(g.v0, target="plane", criterion="force", damping=law, **kw, **value)
    np.testing.assert_allclose(g.eps0, r0.eps, rtol=1e-12)
    c = gravity.restitution_with_gravity(g.v[:3], **kw, damping=law, **value)
    np.testing.assert_allclose(g.eps[:3], c.eps, rtol=1e-12)
    st.damping = "hkk"  # back to HKK with D: the first view again
    np.testing.assert_array_equal(view.data.drop_eps, hkk.drop_eps)
