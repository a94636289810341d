"""Layers: nothing under ``physics/`` imports the explorer, Bokeh, Panel or HoloViews.

Checked on the source (every ``import`` and ``from ... import`` anywhere in a module, also inside a
function, ``importlib.import_module("...")`` and ``__import__("...")`` with a literal name, and
relative imports that climb out of the package), and at run time (importing every physics module
loads none of them). No module is exempt.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BANNED = ("explorer", "bokeh", "panel", "holoviews")


def imported_names(tree: ast.AST, package: str = "physics", module_depth: int = 1):
    """(line, top-level name) of every import in ``tree``, wherever it stands.

    ``module_depth`` is how deep the module sits below the top-level package (``physics/x.py``: 1),
    so a relative import with more leading dots than that leaves the package.
    """
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name.split(".")[0]) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                out.append((node.lineno, (node.module or "").split(".")[0]))
            elif node.level > module_depth:  # climbs above physics/
                first = (node.module or "").split(".")[0] or (node.names[0].name if node.names else "")
                out.append((node.lineno, first))
            else:
                out.append((node.lineno, package))
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant) \
                and isinstance(node.args[0].value, str):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
            if name in ("import_module", "__import__"):
                out.append((node.lineno, node.args[0].value.lstrip(".").split(".")[0]))
    return out


def _violations(folder: Path, base: Path):
    bad = []
    for p in sorted(folder.rglob("*.py")):
        rel = p.relative_to(base)
        depth = len(rel.parts) - 1
        for line, name in imported_names(ast.parse(p.read_text(encoding="utf-8")), module_depth=depth):
            if name in BANNED:
                bad.append(f"{rel}:{line}: imports {name}")
    return bad


def test_no_physics_module_imports_the_explorer_or_a_drawing_library():
    modules = list((ROOT / "physics").rglob("*.py"))
    assert len(modules) > 20  # the walk sees the package
    bad = _violations(ROOT / "physics", ROOT)
    assert not bad, "\n".join(bad)


def test_importing_every_physics_module_loads_none_of_them():
    code = ("import importlib, pkgutil, sys, physics\n"
            "for m in pkgutil.walk_packages(physics.__path__, 'physics.'):\n"
            "    if m.name != 'physics.__main__':\n"
            "        importlib.import_module(m.name)\n"
            f"print(sorted(k for k in sys.modules if k.split('.')[0] in {list(BANNED)!r}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert out.stdout.strip() == "[]"


def test_the_source_check_sees_lazy_and_indirect_imports(tmp_path):
    """Each way of importing a banned package is caught (in a scratch copy of the layout)."""
    pkg = tmp_path / "physics"
    (pkg / "sub").mkdir(parents=True)
    cases = {
        "a.py": "def f():\n    from bokeh.plotting import figure\n",
        "b.py": "import importlib\n\ndef g():\n    return importlib.import_module('panel')\n",
        "c.py": "def h():\n    return __import__('holoviews.core')\n",
        "d.py": "from ..explorer import render\n",
        "sub/e.py": "def k():\n    import explorer.render as r\n",
        "ok.py": "from . import reduced\nfrom .sub import e\nimport numpy\n",
    }
    for name, text in cases.items():
        (pkg / name).write_text(text, encoding="utf-8")
    bad = _violations(pkg, tmp_path)
    hit = {b.split(":")[0] for b in bad}
    assert hit == {"physics/a.py", "physics/b.py", "physics/c.py", "physics/d.py", "physics/sub/e.py"}, bad
