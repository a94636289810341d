"""One set of figure builders and one theme for the served dashboard and the static export.

The served page (:class:`explorer.views.Dashboard`) and the static page
(:func:`explorer.export.build_document`) draw eps(v), tau(v) and the Fig. 1 trace with the builders
of :mod:`explorer.figures`: the same glyphs with the same styles, the same frame and text sizes.
Every text component of both pages carries the stylesheet of :mod:`explorer.theme`, and no module
imports another module's private names.
"""

from __future__ import annotations

import ast
import datetime as dt
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: Figures both pages have, by the name of a glyph they hold.
SHARED = {"eps": "eps_curve", "tau": "tau_curve", "trace": "trace_delta"}
#: Glyph properties that make a figure's look.
GLYPH_PROPS = ("line_color", "line_width", "line_dash", "line_alpha", "fill_color", "size", "marker")
FIG_PROPS = ("height", "background_fill_color", "border_fill_color", "outline_line_color", "min_width")


def _figure_of(models, glyph_name):
    from bokeh.plotting import figure

    for m in models:
        if isinstance(m, figure) and any(r.name == glyph_name for r in m.renderers):
            return m
    raise AssertionError(f"no figure holds {glyph_name!r}")


def _look(fig):
    """What a figure looks like: frame, text sizes, and every named glyph's style."""
    from bokeh.models import GlyphRenderer

    out = {k: getattr(fig, k) for k in FIG_PROPS}
    out["title_size"] = fig.title.text_font_size
    out["title_color"] = fig.title.text_color
    out["axes"] = [(ax.axis_label, ax.axis_label_text_font_size, ax.major_label_text_font_size)
                   for ax in (*fig.xaxis, *fig.yaxis)]
    out["grid"] = [g.grid_line_color for g in fig.grid]
    out["tools"] = sorted(type(t).__name__ for t in fig.toolbar.tools if type(t).__name__ != "TapTool")
    out["legends"] = [(lg.label_text_font_size, lg.background_fill_alpha, lg.spacing, lg.padding,
                       [getattr(it.label, "value", it.label) for it in lg.items][:3]) for lg in fig.legend]
    glyphs = {}
    for r in fig.renderers:
        # the builder's glyphs (the served trace also holds the animation's cursor)
        if isinstance(r, GlyphRenderer) and r.name and r.name.split("_")[0] in SHARED:
            glyphs[r.name] = {k: getattr(r.glyph, k) for k in GLYPH_PROPS if hasattr(r.glyph, k)}
    out["glyphs"] = glyphs
    return out


@pytest.fixture(scope="module")
def pages():
    from explorer.export import build_document
    from explorer.views import Dashboard

    dash = Dashboard()
    served = {k: _figure_of([dash.eps_fig, dash.tau_fig, dash.trace_fig], g) for k, g in SHARED.items()}
    doc = build_document(now=dt.datetime(2026, 1, 1, tzinfo=dt.timezone.utc)).document
    static = {k: _figure_of(doc.models, g) for k, g in SHARED.items()}
    return dash, served, doc, static


@pytest.mark.parametrize("name", sorted(SHARED))
def test_served_and_static_figures_look_the_same(pages, name):
    _, served, _, static = pages
    a, b = _look(served[name]), _look(static[name])
    assert a["glyphs"], "the figure has no named glyphs"
    assert {k: v for k, v in a.items() if k != "legends"} == {k: v for k, v in b.items() if k != "legends"}
    # the legends have the same style and the same first entries (the large-v label differs on purpose)
    assert a["legends"] == b["legends"]


def test_projector_mode_then_back_restores_the_static_look(pages):
    """Projector mode changes text and lines through the same theme; switching back gives the look
    the static page has (one definition of the normal look)."""
    dash, served, _, static = pages
    before = _look(served["eps"])
    dash.state.projector = True
    big = _look(served["eps"])
    assert big["title_size"] != before["title_size"] and big["glyphs"] != before["glyphs"]
    dash.state.projector = False
    assert _look(served["eps"]) == before
    assert _look(served["eps"])["glyphs"] == _look(static["eps"])["glyphs"]


def test_every_text_component_carries_the_one_stylesheet(pages):
    from bokeh.models import Div, InlineStyleSheet

    from explorer.theme import CSS
    from explorer.views import html_pane

    _, _, doc, _ = pages
    divs = [m for m in doc.models if isinstance(m, Div) and m.stylesheets]
    assert divs
    sheets = {id(s) for d in divs for s in d.stylesheets if isinstance(s, InlineStyleSheet)}
    assert len(sheets) == 1, "the static page's texts should share one stylesheet model"
    sheet = next(s for d in divs for s in d.stylesheets if isinstance(s, InlineStyleSheet))
    assert sheet.css == CSS
    assert html_pane("x").stylesheets == [CSS]


def test_the_stylesheet_defines_every_class_the_pages_use():
    """Every ``hkk-*`` class the explorer writes (``class='...'`` in markup, ``css_classes=[...]``) is
    defined in the one stylesheet."""
    import re

    from explorer import theme

    used = set()
    for p in (ROOT / "explorer").glob("*.py"):
        text = p.read_text(encoding="utf-8")
        for m in re.finditer(r"class=\\?['\"]([^'\"\\]*)", text):
            used.update(c for c in m.group(1).split() if c.startswith("hkk-"))
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.keyword) and node.arg == "css_classes" and isinstance(node.value, ast.List):
                used.update(e.value for e in node.value.elts
                            if isinstance(e, ast.Constant) and str(e.value).startswith("hkk-"))
    assert {"hkk-readout", "hkk-note", "hkk-rule", "hkk-sec"} <= used  # the scan finds them
    defined = set(re.findall(r"\.(hkk-[a-z][a-z-]*[a-z])", theme.CSS))
    # hkk-controls marks the controls card for the layout tests, hkk-guide the guide's list
    missing = used - defined - {"hkk-controls", "hkk-guide"}
    assert not missing, f"classes used but not styled: {sorted(missing)}"


def test_no_stylesheet_or_card_style_is_defined_outside_the_theme():
    """One theme: no other module defines a stylesheet string or the card's styles."""
    bad = []
    for p in sorted((ROOT / "explorer").glob("*.py")):
        if p.name == "theme.py":
            continue
        tree = ast.parse(p.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                if "table.hkk-" in node.value or ".hkk-note {" in node.value or "box-shadow" in node.value:
                    bad.append(f"{p.name}:{node.lineno}")
            elif isinstance(node, ast.keyword) and node.arg == "stylesheets" and isinstance(node.value, ast.List):
                if any(isinstance(e, (ast.Constant, ast.JoinedStr, ast.BinOp)) for e in node.value.elts):
                    bad.append(f"{p.name}:{node.lineno}: a stylesheet written in place")
    assert not bad, bad


def _private_imports(root: Path, base: Path = ROOT):
    """``from m import _x`` (and ``import m._x``) where ``_x`` is private to another package, or to
    another module of the explorer (``root`` is a package folder under ``base``)."""
    out = []
    for p in sorted(root.rglob("*.py")):
        rel = p.relative_to(base)
        package = rel.parts[0]
        tree = ast.parse(p.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                if node.level:  # relative: inside the package
                    mod_pkg, mod = package, "." * node.level + (node.module or "")
                else:
                    mod_pkg, mod = (node.module or "").split(".")[0], node.module or ""
                names = [a.name for a in node.names]
                private_mod = any(part.startswith("_") and not part.startswith("__")
                                  for part in mod.lstrip(".").split(".") if part)
                for n in names:
                    private = n.startswith("_") and not n.startswith("__")
                    if mod_pkg != package and (private or private_mod):
                        out.append(f"{rel}:{node.lineno}: from {mod} import {n}")
                    elif private and mod_pkg == package and package == "explorer":
                        # inside the explorer, modules share public names only
                        out.append(f"{rel}:{node.lineno}: from {mod} import {n}")
            elif isinstance(node, ast.Import):
                for a in node.names:
                    parts = a.name.split(".")
                    if parts[0] != package and any(x.startswith("_") and not x.startswith("__") for x in parts):
                        out.append(f"{rel}:{node.lineno}: import {a.name}")
    return out


def test_no_module_imports_another_modules_private_names():
    bad = _private_imports(ROOT / "explorer") + _private_imports(ROOT / "physics")
    assert not bad, "\n".join(bad)


def test_the_private_import_check_can_fail(tmp_path):
    """The check above sees a cross-module private import (in a scratch package)."""
    pkg = tmp_path / "explorer"
    pkg.mkdir()
    (pkg / "a.py").write_text("from .views import _CARD\nfrom physics import _validate\nfrom .theme import CSS\n",
                              encoding="utf-8")
    bad = _private_imports(pkg, tmp_path)
    assert len(bad) == 2 and "_CARD" in bad[0] and "_validate" in bad[1]


def test_every_card_of_the_served_page_has_the_theme_card_look():
    import panel as pn

    from explorer.app import create_app
    from explorer.theme import CARD

    root = create_app()
    cards = list(root.select(pn.Card))
    assert len(cards) >= 6  # controls, Fig. 1, animation, size map, data out, DEM, help
    look = {k: v for k, v in CARD.items() if k != "padding"}  # the controls card pads itself
    for c in cards:
        assert {k: c.styles.get(k) for k in look} == look, c.title
        assert c.header_background == "#ffffff", c.title
