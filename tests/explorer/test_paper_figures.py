"""The paper's figures drawn by the explorer (explorer.paper_figures, ``explorer figures``).

Layouts from :mod:`physics.figure_data` (cheap sizes for Figs. 5-6), names and directories checked
before any work, the command line's one-line refusals, the old ``python -m physics reproduce
--figures`` pointing at the new command, and the PNG provenance chunks. Rendering a real PNG is in
``tests/explorer/browser/test_paper_figures_png.py``.
"""

from __future__ import annotations

import struct
import subprocess
import sys
import zlib
from pathlib import Path

import pytest

from explorer import paper_figures as PF
from explorer.render import png_text, write_png_text
from physics import figure_data as FD

ROOT = Path(__file__).resolve().parents[2]


def _walk(model):
    yield model
    for child in getattr(model, "children", []) or []:
        yield from _walk(child[0] if isinstance(child, tuple) else child)


def _plots(layout):
    from bokeh.plotting import figure

    return [m for m in _walk(layout) if isinstance(m, figure)]


def _texts(layout):
    return " ".join(str(m.text) for m in _walk(layout) if hasattr(m, "text"))


@pytest.fixture(scope="module")
def layouts():
    d23 = FD.fig23_data(n=80)
    return {"fig1": PF.fig1(FD.fig1_data(points=200)), "fig2": PF.fig2(d23), "fig3": PF.fig3(d23),
            "fig4": PF.fig4(FD.fig4_data(n=60)), "fig5": PF.fig5(FD.fig5_data(n=12)),
            "fig6": PF.fig6(FD.fig6_data(n_chi=2))}


@pytest.mark.parametrize("name", ["fig1", "fig2", "fig3", "fig4", "fig5", "fig6"])
def test_figure_layouts(layouts, name):
    plots = _plots(layouts[name])
    assert plots
    for p in plots:
        assert p.toolbar_location is None
        assert p.xaxis[0].axis_label and p.yaxis[0].axis_label
        assert p.legend and len(p.legend[0].items) >= (3 if name != "fig6" else 4)
    if name in ("fig2", "fig3", "fig4", "fig5"):
        assert all("[m/s]" in p.xaxis[0].axis_label for p in plots)
    assert f"Fig. {name[-1]}" in (plots[0].title.text + _texts(layouts[name]))


def test_captions_quote_the_data_they_draw():
    """The numbers in the captions are the data's, not typed in."""
    d1 = FD.fig1_data(points=200)
    assert f"after t* = {d1.t_end:.3f}" in _texts(PF.fig1(d1))
    d4 = FD.fig4_data(n=60)
    assert f"{d4.eps_drop[0]:.4f} and {d4.eps_drop[1]:.4f}" in _texts(PF.fig4(d4))
    d6 = FD.fig6_data(n_chi=2)
    text = _texts(PF.fig6(d6))
    assert f"{d6.gamma_c[0] * 1e3:.2f} mJ/m" in text and "0.71" in text


def test_figures_take_their_colours_from_the_theme(layouts):
    from bokeh.models import GlyphRenderer

    from explorer import theme

    palette = {theme.BLUE, theme.GREEN, theme.VERMILION, theme.ORANGE}
    colours = {r.glyph.line_color for p in _plots(layouts["fig6"]) for r in p.select({"type": GlyphRenderer})
               if hasattr(r.glyph, "line_color")}
    assert palette <= colours


def test_figure_names_and_directory_are_checked_before_any_work(tmp_path, monkeypatch):
    def boom():
        raise AssertionError("computed although the request was refused")

    monkeypatch.setitem(PF.FIGURES, "fig1", (boom, 10, 10, "x"))
    with pytest.raises(ValueError, match="figure = 'fig9' is not valid; valid values: fig1, fig2"):
        PF.build_all(["fig1", "fig9"], out=tmp_path, progress=None)
    with pytest.raises(ValueError, match="out = .*missing.* is not a directory"):
        PF.build_all(["fig1"], out=tmp_path / "missing", progress=None)


def _run(*args, cwd=ROOT):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=cwd, timeout=120)


def test_explorer_figures_refuses_bad_input_with_one_line(tmp_path):
    r = _run("-m", "explorer", "figures", "--only", "fig9", "--out", str(tmp_path))
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and "figure = 'fig9' is not valid" in r.stderr
    r = _run("-m", "explorer", "figures", "--out", str(tmp_path / "nope"))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "is not a directory" in r.stderr
    r = _run("-m", "explorer", "figures", "--help")
    assert r.returncode == 0 and "fig1.png" in r.stdout and "explorer figures --out assets" in r.stdout


def test_physics_reproduce_figures_points_to_the_explorer(tmp_path):
    r = _run("-m", "physics", "reproduce", "--figures", str(tmp_path))
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and "explorer figures" in r.stderr
    assert list(tmp_path.iterdir()) == []


def _tiny_png(path):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    ihdr = struct.pack(">IIBBBBB", 1, 1, 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"\x00\x00"))
                     + chunk(b"IEND", b""))
    return path


def test_png_provenance_chunks_round_trip_with_valid_crcs(tmp_path):
    p = _tiny_png(tmp_path / "a.png")
    write_png_text(p, {"Title": "Fig. 1", "Source": "explorer figures --only fig1"})
    write_png_text(p, {"Source": "explorer figures --only fig2", "Software": "hkk-explorer"})  # replaces Source
    assert png_text(p) == {"Title": "Fig. 1", "Source": "explorer figures --only fig2", "Software": "hkk-explorer"}
    data = p.read_bytes()
    i, kinds = 8, []
    while i < len(data):  # every chunk's CRC holds, IHDR first, IEND last
        (n,) = struct.unpack(">I", data[i:i + 4])
        kind, body = data[i + 4:i + 8], data[i + 8:i + 8 + n]
        assert struct.unpack(">I", data[i + 8 + n:i + 12 + n])[0] == zlib.crc32(kind + body)
        kinds.append(kind)
        i += 12 + n
    assert kinds[0] == b"IHDR" and kinds[-1] == b"IEND" and kinds.count(b"tEXt") == 3
    with pytest.raises(ValueError, match="key = ''"):
        write_png_text(p, {"": "x"})
