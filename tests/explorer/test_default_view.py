"""The first impression: the default view (the paper's MCC) traces a collision that visibly bounces."""

from __future__ import annotations

import numpy as np

import physics
from explorer.presets import DEFAULT_PRESET, PRESETS
from explorer.state import DashboardState


def test_default_traced_collision_bounces_visibly():
    st = DashboardState()
    assert st.preset == DEFAULT_PRESET == "mcc" and st.v == PRESETS["mcc"].v
    p = PRESETS["mcc"].parameters()
    v = p.pop("v")
    eps = float(physics.restitution(np.array([v]), **p, method="direct")[0])
    assert 0.3 <= eps <= 0.8
    # at 1 m/s the paper's 100 um spheres hardly bounce: why the default is slow
    assert float(physics.restitution(np.array([1.0]), **p)[0]) < 0.05


def test_every_preset_starts_with_a_visible_bounce():
    for key, pre in PRESETS.items():
        p = pre.parameters()
        v = p.pop("v")
        assert float(physics.restitution(np.array([v]), **p)[0]) >= 0.3, key


def test_preset_note_names_a_lab_sized_sphere_that_bounces_at_1_m_s():
    """The 100 um MCC default hardly bounces at 1 m/s: the note names a lab-sized MCC sphere that does."""
    from explorer.views import LAB_SPHERE_D, Dashboard

    p = PRESETS["mcc"].parameters()
    p.pop("v")
    eps = float(physics.restitution(np.array([1.0]), **{**p, "d": LAB_SPHERE_D}, method="direct")[0])
    assert 0.3 <= eps <= 0.8
    text = Dashboard._default_v_text(PRESETS["mcc"])
    assert f"\u03b5 = {eps:.2f} at 1 m/s" in text and "d = 2 mm" in text
    assert "lab-sized" not in Dashboard._default_v_text(PRESETS["glass"])  # glass bounces at 1 m/s already
