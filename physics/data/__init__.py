"""Data files the package reads at run time, each with a provenance sidecar, verified when read.

Every table is ``NAME.npz`` next to ``NAME.json``: the generator command, parameters, versions and
the ``.npz`` file's SHA-256. A file is described by a :class:`Spec` (its name, the sidecar entries
that must match, the arrays that must be finite, the function that builds it) and registered in
:data:`REGISTRY`, so ``python -m physics tables`` verifies and rebuilds every one of them.

Where a named file is looked for, in order (:func:`load`):

1. the copy shipped in this package (``physics/data/``, read with :mod:`importlib.resources`, so it
   works from a wheel in any directory);
2. the copy in the user's cache directory (:func:`cache_dir`);
3. if neither verifies, the file is rebuilt into the cache directory, with progress on stderr from
   the first second, using every core (:func:`run_pool`).

Nothing is ever written into the installed package. To regenerate the shipped copies from a
checkout: ``python -m physics tables --rebuild --out physics/data``.
"""

from __future__ import annotations

import hashlib
import importlib
import io
import json
import os
import platform
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

__all__ = ["CACHE_ENV", "REGISTRY", "Loaded", "Spec", "StaleDataError", "build", "cache_dir", "load", "read",
           "run_pool", "shipped", "sidecar", "spec", "specs", "write"]

#: Environment variable that overrides the cache directory.
CACHE_ENV = "HKK_EXPLORER_CACHE"

#: Every data file read at run time: name -> ``"module:attribute"`` of its :class:`Spec`, or of a
#: function ``name -> Spec`` (imported when asked for, so a module can register a file without this
#: package importing it). The damping laws add their forms' master tables (:mod:`physics.laws`).
REGISTRY = {
    "master_tables": "physics.master:SPEC",
    "fig6_tables": "physics.cohesion:FIG6_SPEC",
    "trace_tables": "physics.trace_table:SPEC",
}


class StaleDataError(RuntimeError):
    """The data file is missing, corrupt, or was built with other parameters."""


@dataclass(frozen=True)
class Spec:
    """What a data file must be, and how to build it.

    Attributes
    ----------
    name : str
        File stem: the data are ``name.npz``, the sidecar ``name.json``.
    expect : dict
        Sidecar entries that must match exactly (format version, grid parameters).
    columns : tuple of str
        Arrays that must be present and finite.
    build : callable
        ``build(path, progress)`` integrates the table and writes it (with :func:`write`) at
        ``path``; ``progress`` is a text stream or ``None``.
    what : str
        Human name for messages ("the master tables").
    cpu_seconds : float
        Approximate cost of a build in CPU-seconds (said before a rebuild starts).
    """

    name: str
    expect: dict
    columns: tuple
    build: Callable
    what: str
    cpu_seconds: float = field(default=60.0)


@dataclass(frozen=True)
class Loaded:
    """A verified data file: its arrays, its sidecar and where it was read from."""

    arrays: dict
    meta: dict
    source: str


def spec(name: str) -> Spec:
    """The registered :class:`Spec` called ``name``."""
    if name not in REGISTRY:
        raise ValueError(f"data file = {name!r} is not valid; valid values: {', '.join(REGISTRY)}")
    module, attr = REGISTRY[name].split(":")
    got = getattr(importlib.import_module(module), attr)
    # a factory serves several files (one master table per reduced form): it is called with the name
    return got if isinstance(got, Spec) else got(name)


def specs() -> list[Spec]:
    """Every registered :class:`Spec`, in registry order."""
    return [spec(n) for n in REGISTRY]


def cache_dir() -> Path:
    """The per-user cache directory: ``$HKK_EXPLORER_CACHE``, else ``$XDG_CACHE_HOME/hkk-explorer``
    (``~/.cache/hkk-explorer`` on Linux, ``~/Library/Caches/hkk-explorer`` on macOS,
    ``%LOCALAPPDATA%/hkk-explorer`` on Windows)."""
    env = os.environ.get(CACHE_ENV)
    if env:
        return Path(env).expanduser()
    if sys.platform == "win32":
        base = Path(os.environ.get("LOCALAPPDATA") or Path.home() / "AppData" / "Local")
    elif sys.platform == "darwin":
        base = Path.home() / "Library" / "Caches"
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "hkk-explorer"


def shipped():
    """The package's own data directory (an :mod:`importlib.resources` traversable; read only)."""
    return resources.files(__name__)


def sidecar(path: Path) -> Path:
    """The provenance file of ``path``: same name, ``.json``."""
    return Path(path).with_suffix(".json")


def write(path: Path, arrays: dict, meta: dict) -> dict:
    """Write ``arrays`` to ``path`` atomically and ``meta`` (plus versions and SHA-256) beside it."""
    import scipy

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, **arrays)
    os.replace(tmp, path)
    full = dict(meta)
    full["versions"] = {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__}
    full["sha256"] = hashlib.sha256(path.read_bytes()).hexdigest()
    sidecar(path).write_text(json.dumps(full, indent=2) + "\n")
    return full


def read(sp: Spec, directory) -> Loaded:
    """Read and verify ``sp.name`` in ``directory`` (a :class:`~pathlib.Path` or a traversable).

    Raises :class:`StaleDataError` if the file or its sidecar is missing, the sidecar's entries differ
    from ``sp.expect``, the SHA-256 differs, or a column is missing or not finite.
    """
    npz, side = directory / f"{sp.name}.npz", directory / f"{sp.name}.json"
    where = f"{directory}/{sp.name}.npz"
    if not npz.is_file() or not side.is_file():
        raise StaleDataError(f"{where} or its sidecar is missing")
    meta = json.loads(side.read_text(encoding="utf-8"))
    for key, want in sp.expect.items():
        if meta.get(key) != want:
            raise StaleDataError(f"{where}: {key} is {meta.get(key)!r}, expected {want!r}")
    raw = npz.read_bytes()
    if hashlib.sha256(raw).hexdigest() != meta.get("sha256"):
        raise StaleDataError(f"{where} does not match the SHA-256 in {sp.name}.json")
    with np.load(io.BytesIO(raw)) as z:
        arrays = {k: z[k] for k in z.files}
    for col in sp.columns:
        arr = arrays.get(col)
        if arr is None or not np.all(np.isfinite(arr)):
            raise StaleDataError(f"{where}: column {col} missing or not finite")
    return Loaded(arrays, meta, where)


def load(sp: Spec, *, rebuild: bool = True, progress=sys.stderr) -> Loaded:
    """The verified data file ``sp``: shipped copy, else cached copy, else (``rebuild``) a new build.

    A rebuild is announced on ``progress`` with its expected cost and goes to :func:`cache_dir`.
    With ``rebuild=False`` a file that does not verify raises :class:`StaleDataError` naming both
    places.
    """
    reasons = []
    for directory in (shipped(), cache_dir()):
        try:
            return read(sp, directory)
        except StaleDataError as err:
            reasons.append(str(err))
    if not rebuild:
        raise StaleDataError("; ".join(reasons))
    if progress is not None:
        cores = os.cpu_count() or 1
        progress.write(f"hkk-explorer: {sp.what} need rebuilding ({reasons[0]}); about "
                       f"{max(1, round(sp.cpu_seconds / cores))} s on {cores} cores, into {cache_dir()}\n")
        progress.flush()
    build(sp, progress=progress)
    return read(sp, cache_dir())


def build(sp: Spec, directory: Path | None = None, *, progress=sys.stderr) -> Path:
    """Build ``sp`` into ``directory`` (default: the cache directory); returns the ``.npz`` path."""
    path = Path(directory or cache_dir()) / f"{sp.name}.npz"
    sp.build(path, progress)
    return path


def run_pool(fn, jobs, *, label: str, workers: int | None = None, progress=sys.stderr,
             every: float = 1.0) -> list:
    """``[fn(job) for job in jobs]`` in a process pool of ``workers`` (default: every core).

    Progress (``label [####  ] done/total, elapsed s``) goes to ``progress`` at once and then at
    least every ``every`` seconds until the last job is done, so a long build is never silent.
    """
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    jobs = list(jobs)
    n = len(jobs)
    t0 = time.perf_counter()
    results = [None] * n

    def show(done: int) -> None:
        if progress is not None:
            bar = "#" * int(30 * done / max(n, 1))
            progress.write(f"\r  {label} [{bar:<30}] {done}/{n}, {time.perf_counter() - t0:5.0f} s")
            progress.flush()

    show(0)
    workers = max(1, min(workers or os.cpu_count() or 1, n or 1))
    with ProcessPoolExecutor(max_workers=workers) as ex:
        index = {ex.submit(fn, job): i for i, job in enumerate(jobs)}
        pending = set(index)
        last = time.perf_counter()
        while pending:
            done, pending = wait(pending, timeout=every, return_when=FIRST_COMPLETED)
            for f in done:
                results[index[f]] = f.result()
            if not pending or time.perf_counter() - last >= every:
                show(n - len(pending))
                last = time.perf_counter()
    if progress is not None:
        progress.write("\n")
        progress.flush()
    return results
