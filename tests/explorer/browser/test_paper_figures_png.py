"""``explorer figures`` renders a real PNG with Debian's Chromium, with its provenance inside."""

from __future__ import annotations

import struct
import subprocess
import sys
from pathlib import Path

import physics
from explorer.paper_figures import FIGURES
from explorer.render import png_text

ROOT = Path(__file__).resolve().parents[3]


def test_explorer_figures_writes_fig1_with_its_provenance(tmp_path):
    r = subprocess.run([sys.executable, "-m", "explorer", "figures", "--only", "fig1", "--out", str(tmp_path)],
                       capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "[1/1] fig1: computing" in r.stderr  # progress on stderr
    png = tmp_path / "fig1.png"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig1.png"]
    head = png.read_bytes()[:24]
    w, h = struct.unpack(">II", head[16:24])
    _, vw, vh, what = FIGURES["fig1"]
    # the full page at device pixel ratio 2: the viewport, and the body's margin beside the plot
    assert 2 * vw <= w <= 2 * (vw + 40) and h >= 2 * vh
    text = png_text(png)
    assert text["Title"] == what
    assert text["Source"] == "explorer figures --only fig1"
    assert text["Software"] == f"hkk-explorer physics {physics.__version__}"
