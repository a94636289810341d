"""The example notebook (``assets/example.ipynb``) executed headless with nbclient, and the app under
``panel serve``.

The notebook computes curves with the API, shows a Table II shift, displays the dashboard and an
animation; every cell must run without an error and its printed numbers must be the API's.
"""

from __future__ import annotations

import os
import re
import sys
import urllib.request
from pathlib import Path

import numpy as np
import pytest

import physics
from explorer.serving import served
from physics import scaling

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOK = ROOT / "assets" / "example.ipynb"


def _stdout(cell) -> str:
    return "".join(o.get("text", "") for o in cell.outputs if o.output_type == "stream" and o.name == "stdout")


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")  # shipped without outputs
    env_path = os.environ.get("PYTHONPATH", "")
    os.environ["PYTHONPATH"] = str(ROOT) + (os.pathsep + env_path if env_path else "")  # the kernel: this tree
    try:
        client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                         resources={"metadata": {"path": str(tmp_path_factory.mktemp("nb"))}})
        client.execute()
    finally:
        os.environ["PYTHONPATH"] = env_path
        if not env_path:
            del os.environ["PYTHONPATH"]
    return [c for c in nb.cells if c.cell_type == "code"]


def test_every_cell_runs_without_an_error(executed):
    errors = [o for c in executed for o in c.outputs if o.output_type == "error"]
    assert errors == [], [f"{e.ename}: {e.evalue}" for e in errors]


def test_the_printed_curve_is_the_apis(executed):
    lines = _stdout(executed[0]).strip().splitlines()
    rows = np.array([[float(x) for x in ln.split()] for ln in lines[1:]])
    v = np.logspace(-2, 1, 4)
    ref = physics.collide(v, target="free-sphere", d=1e-4, E=6e9, nu=0.3, rho=1560.0, D=12000.0)
    assert rows.shape == (4, 4)
    np.testing.assert_allclose(rows[:, 1], ref.eps, atol=5e-5)  # printed to 4 decimals
    np.testing.assert_allclose(rows[:, 2], ref.tau, rtol=5e-4)
    assert rows[0, 1] > rows[-1, 1]  # eps falls with v


def test_the_table_ii_shift_is_exact(executed):
    out = _stdout(executed[2])
    base = physics.Collision(physics.MCC, d=1e-4, target="free-sphere")
    new = physics.Collision(physics.Material(E=6e10, nu=0.3, rho=1560.0, D=12000.0), d=1e-4, target="free-sphere")
    sh = scaling.shift(base, new)
    assert sh.rule in out and "right by 1000" in out and "s = 1000, u = 0.1" in out
    diff = float(re.search(r"eps\(v/s\): ([0-9.e+-]+)", out).group(1))
    assert diff < 1e-12


def test_the_dashboard_and_animation_display_in_the_notebook(executed):
    for cell in (executed[3], executed[5]):
        shown = [o for o in cell.outputs if o.output_type in ("execute_result", "display_data")]
        assert shown, cell.source
        mimes = set(shown[-1].data)
        assert "application/vnd.holoviews_exec.v0+json" in mimes or "text/html" in mimes, mimes
    rule = _stdout(executed[4])
    assert "d x10" in rule and "right by" in rule  # the page followed the state change


def test_panel_serve_runs_the_app_file():
    """``panel serve explorer/app.py`` (the second way of running it) answers with the page."""
    def command(port):
        return [sys.executable, "-m", "panel", "serve", str(ROOT / "explorer" / "app.py"), "--port", str(port),
                "--address", "127.0.0.1", "--allow-websocket-origin", f"127.0.0.1:{port}"]

    # generous limits: a busy machine slows the start and the first render, it must not fail the test
    with served(command=command, ready_path="app") as url:
        body = urllib.request.urlopen(url + "app", timeout=300).read().decode()  # noqa: S310 - localhost
    assert "HKK collision explorer" in body or "bokeh" in body.lower()
