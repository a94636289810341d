"""The same app inside a Jupyter notebook (executed headless with nbclient) and under ``panel serve``.

The notebook is generated here (no file to keep in sync): it displays ``create_app()`` and a
stand-alone ``build_animation`` layout; every cell must run without an error output and the app cell
must produce Panel's notebook display bundle.
"""

from __future__ import annotations

import sys
import urllib.request
from pathlib import Path

import pytest

from explorer.serving import served

ROOT = Path(__file__).resolve().parent.parent

CELLS = [
    f"import sys\nsys.path.insert(0, {str(ROOT)!r})",
    "import panel as pn\npn.extension()",
    "from explorer.app import create_app\napp = create_app()\napp",
    "import physics\nfrom explorer.animation import build_animation\n"
    "tr = physics.trace(0.1, target='free-sphere', E=6e9, nu=0.3, rho=1560.0, d=1e-3, D=12000.0)\n"
    "pn.pane.Bokeh(build_animation(tr, 'free-sphere', d=1e-3))",
    "app.dashboard.state.tour = 'fig3'\nassert app.dashboard.state.E == 6e9 and app.tour.body.visible\n"
    "app.dashboard.state.projector = True",
]


def test_notebook_displays_the_app_without_errors(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(c) for c in CELLS]
    nbformat.write(nb, tmp_path / "explorer_demo.ipynb")
    client = nbclient.NotebookClient(nb, timeout=180, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    outputs = [o for c in nb.cells for o in c.outputs]
    errors = [o for o in outputs if o.output_type == "error"]
    assert errors == [], [f"{e.ename}: {e.evalue}" for e in errors]
    app_out = [o for o in nb.cells[2].outputs if o.output_type == "execute_result"]
    assert app_out, "the app cell displayed nothing"
    mimes = set(app_out[0].data)
    assert "application/vnd.holoviews_exec.v0+json" in mimes or "text/html" in mimes, mimes


def test_panel_serve_runs_the_app_file():
    """``panel serve explorer/app.py`` (the second way of running it) answers with the page."""
    def command(port):
        return [sys.executable, "-m", "panel", "serve", str(ROOT / "explorer" / "app.py"), "--port", str(port),
                "--address", "127.0.0.1", "--allow-websocket-origin", f"127.0.0.1:{port}"]

    with served(command=command, ready_path="app") as url:
        body = urllib.request.urlopen(url + "app", timeout=30).read().decode()  # noqa: S310 - localhost
    assert "HKK collision explorer" in body or "bokeh" in body.lower()
