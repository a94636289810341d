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
