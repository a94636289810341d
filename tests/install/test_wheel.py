"""The package as a user gets it: a wheel installed in a fresh virtualenv, used from another directory.

Builds the wheel from a copy of the source tree (``pip wheel . --no-deps``), installs it with
``--no-deps`` into a virtualenv that sees this interpreter's numpy/scipy/panel (the project itself
comes from the wheel only: ``physics.__file__`` must be inside the venv), runs the API and both
command lines from an empty temporary directory, and checks that nothing was rebuilt, nothing was
written into the installed package (every file hashed before and after), and that ``pip uninstall``
leaves site-packages as it found it.

About a minute; its own step in ``.ci/run`` (``python3 -m pytest tests/install``).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.wheel, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[2]
IGNORE = shutil.ignore_patterns(".git", "build", "dist", "*.egg-info", "__pycache__", ".pytest_cache",
                                ".hypothesis", "test-results")


def _run(argv, *, cwd, env, timeout=600):
    p = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert p.returncode == 0, f"{argv}: exit {p.returncode}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}"
    return p


def _tree(top: Path) -> dict:
    """Every file under ``top``: relative path -> SHA-256."""
    return {str(f.relative_to(top)): hashlib.sha256(f.read_bytes()).hexdigest()
            for f in sorted(top.rglob("*")) if f.is_file()}


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    base = tmp_path_factory.mktemp("wheel")
    src = base / "src"
    shutil.copytree(ROOT, src, ignore=IGNORE)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    _run([sys.executable, "-m", "pip", "wheel", ".", "--no-deps", "-w", str(base / "dist"), "-q"], cwd=src, env=env)
    (wheel,) = (base / "dist").glob("hkk_explorer-*.whl")
    venv = base / "venv"
    _run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], cwd=base, env=env)
    py = venv / "bin" / "python"
    site = Path(_run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                     cwd=base, env=env).stdout.strip())
    before_install = sorted(p.name for p in site.iterdir())
    # --ignore-installed: a development checkout may be installed (editable) in the base interpreter;
    # the venv gets its own copy from the wheel and never touches the base one.
    _run([str(py), "-m", "pip", "install", "--no-deps", "--ignore-installed", "-q", str(wheel)], cwd=base, env=env)
    work = base / "elsewhere"
    work.mkdir()
    cache = base / "cache"
    env = {**env, "PATH": f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}", "HKK_EXPLORER_CACHE": str(cache)}
    return dict(py=py, site=site, env=env, work=work, cache=cache, before_install=before_install, bin=venv / "bin")


def test_the_wheel_works_from_any_directory_without_rebuilding_or_writing(venv):
    py, site, env, work = venv["py"], venv["site"], venv["env"], venv["work"]
    packages = [site / "physics", site / "explorer"]
    before = {str(p): _tree(p) for p in packages}
    assert any(k.startswith("data/master_tables.") for k in before[str(site / "physics")])

    code = ("import physics, json; r = physics.restitution([0.1, 1.0], target='free-sphere', E=6e9, nu=0.3, "
            "rho=1560, d=1e-4, D=12000); print(json.dumps({'file': physics.__file__, 'eps': list(map(float, r))}))")
    p = _run([str(py), "-c", code], cwd=work, env=env)
    out = json.loads(p.stdout)
    assert Path(out["file"]).resolve().is_relative_to(site.resolve())  # from the wheel, not the checkout
    assert 0.0 < out["eps"][1] < out["eps"][0] < 1.0  # eps falls with v (Sec. III)
    assert "rebuild" not in p.stderr

    p = _run([str(py), "-m", "physics", "restitution", "--target", "free-sphere", "--E", "6e9", "--nu", "0.3",
              "--rho", "1560", "--d", "1e-4", "--D", "12000", "--v", "0.1", "1", "--json"], cwd=work, env=env)
    assert json.loads(p.stdout)["eps"] == pytest.approx(out["eps"], rel=1e-12)

    p = _run([str(py), "-m", "physics", "tables"], cwd=work, env=env)
    tables = json.loads(p.stdout)
    from physics.data import REGISTRY

    assert set(tables) == set(REGISTRY) >= {"master_tables", "fig6_tables"}
    for meta in tables.values():
        assert Path(meta["source"]).resolve().is_relative_to((site / "physics" / "data").resolve())
    assert p.stderr == ""

    p = _run([str(venv["bin"] / "explorer"), "--version"], cwd=work, env=env)
    meta = _run([str(py), "-c", "import importlib.metadata as m, physics; print(m.version('hkk-explorer'), "
                 "physics.__version__)"], cwd=work, env=env).stdout.split()
    assert p.stdout.strip() == f"hkk-explorer {meta[0]}" and meta[0] == meta[1]

    p = _run([str(venv["bin"] / "explorer"), "export", "page.html", "--d", "2e-4"], cwd=work, env=env)
    page = work / "page.html"
    assert page.stat().st_size > 100_000 and "wrote" in p.stdout
    assert "<html" in page.read_text(encoding="utf-8")[:2000].lower()

    assert not venv["cache"].exists() or not any(venv["cache"].iterdir())  # nothing rebuilt
    after = {str(p): _tree(p) for p in packages}
    for p in packages:  # only bytecode may appear; no file changed, none added elsewhere
        b, a = before[str(p)], after[str(p)]
        assert {k: v for k, v in a.items() if "__pycache__" not in k} == {k: v for k, v in b.items()
                                                                            if "__pycache__" not in k}
    assert not (site / "assets").exists()


def test_uninstall_leaves_nothing_behind(venv):
    py, site = venv["py"], venv["site"]
    _run([str(py), "-m", "pip", "uninstall", "-y", "-q", "hkk-explorer"], cwd=venv["work"], env=venv["env"])
    assert sorted(p.name for p in site.iterdir()) == venv["before_install"]
