"""The curves' store (explorer.store) against the backend: the canonical grid's range in beta and
Table II's rule for ``E x alpha`` (``s = alpha^3``, ``u = 1/alpha``, derived in :mod:`physics.scaling`)."""

from __future__ import annotations

import numpy as np

from explorer import store
from explorer.presets import PRESETS


def test_canonical_grid_covers_beta_from_1e_minus_3_to_100():
    """The canonical velocities of the MCC preset span beta = 1e-3 ... 100 (through the backend's beta)."""
    b = store.canonical_collision().group(np.array(store.CANONICAL_V))
    np.testing.assert_allclose(b, [1e-3, 1e2], rtol=1e-9)


def test_store_E_x10_shifts_every_point_by_1000_table_II():
    p = {k: v for k, v in PRESETS["mcc"].parameters().items() if k != "v"}
    base = store.curves(**p)
    new = store.curves(**{**p, "E": 10 * p["E"]})
    np.testing.assert_allclose(new.v / base.v, 10.0**3, rtol=1e-12)  # Table II: s = alpha^3
    np.testing.assert_allclose(new.eps, base.eps, rtol=1e-9)
    np.testing.assert_allclose(new.tau / base.tau, 0.1, rtol=1e-9)  # u = 1/alpha
    assert np.all(np.isfinite(base.eps)) and np.all((base.eps > 0) & (base.eps <= 1))
    assert np.all(np.isfinite(base.tau_el)) and np.all(base.tau_el > 0)
