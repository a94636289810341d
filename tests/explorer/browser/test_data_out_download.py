"""Data out in a real browser: the downloaded CSV parses and equals the backend's curve."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest

from explorer import store
from explorer.serving import wait_for_curves

pytestmark = pytest.mark.ui


def test_downloaded_curve_csv_is_the_backends_curve(app_page, server_url):
    app_page.goto(server_url + "?d=0.002&D=4000&target=plane")
    wait_for_curves(app_page)
    button = app_page.get_by_role("button", name="curves (CSV)")
    button.scroll_into_view_if_needed()
    with app_page.expect_download(timeout=60_000) as info:
        button.click()
    path = info.value.path()
    text = open(path, encoding="utf-8").read()
    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")]
    assert rows[0][:3] == ["v [m/s]", "eps [-]", "tau [s]"]
    got = np.array(rows[1:], float)
    ref = store.curves(E=6e9, nu=0.3, rho=1560.0, D=4000.0, d=0.002, target="plane", criterion="force")
    np.testing.assert_array_equal(got[:, 0], ref.v)
    np.testing.assert_array_equal(got[:, 1], ref.eps)
    np.testing.assert_array_equal(got[:, 2], ref.tau)
    assert "d=0.002" in text.splitlines()[0] and info.value.suggested_filename == "hkk-curves.csv"
    assert app_page.errors == [] and app_page.foreign == []
