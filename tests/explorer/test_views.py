"""explorer.views' pure helpers: the tau(v) axis range fitted to the visible curves."""

from __future__ import annotations

import numpy as np
import pytest


def test_tau_axis_range_fits_the_visible_curves_padded():
    from explorer.views import tau_axis_range

    v = np.array([1e-9, 1e-3, 1.0, 1e5])
    tau = np.array([1.0, 2e-6, 1e-6, 9.0])  # outside the window: ignored
    el = np.array([np.nan, 3e-6, np.inf, 1.0])
    assert tau_axis_range(v, tau, el) == pytest.approx((1e-6 / 3, 3e-6 * 3))
    assert tau_axis_range(v[[0, 3]], tau[[0, 3]], el[[0, 3]]) is None
    # kept while the curves are inside and fill half its decades; refitted otherwise
    assert tau_axis_range(v, tau, el, current=(1e-7, 3e-5)) == (1e-7, 3e-5)  # fit: 1.43 of 2.48 decades
    assert tau_axis_range(v, tau, el, current=(1e-8, 1e-3)) == pytest.approx((1e-6 / 3, 9e-6))  # too wide
    assert tau_axis_range(v, tau, el, current=(1.5e-6, 1e-4)) == pytest.approx((1e-6 / 3, 9e-6))  # outside
