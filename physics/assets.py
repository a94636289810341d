"""Generated data files in ``assets/``: written with a provenance sidecar, verified when read.

Every cached table is an ``.npz`` file next to a ``.json`` sidecar holding the generator command,
parameters, versions and the file's SHA-256. :func:`read` refuses a file that is missing, altered
or built with other parameters (:class:`StaleAssetError`), so a caller can rebuild it.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
from pathlib import Path

import numpy as np

__all__ = ["ASSETS", "StaleAssetError", "sidecar", "sha256", "write", "read"]

ASSETS = Path(__file__).resolve().parent.parent / "assets"


class StaleAssetError(RuntimeError):
    """The asset is missing, corrupt, or was built with other parameters."""


def sidecar(path: Path) -> Path:
    """The provenance file of ``path``: same name, ``.json``."""
    return Path(path).with_suffix(".json")


def sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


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
    full["sha256"] = sha256(path)
    sidecar(path).write_text(json.dumps(full, indent=2) + "\n")
    return full


def read(path: Path, expect: dict, columns) -> tuple[dict, dict]:
    """Read and verify an asset.

    Parameters
    ----------
    path : Path
    expect : dict
        Sidecar entries that must match exactly (format version, grid parameters).
    columns : iterable of str
        Arrays that must be present and finite.
    """
    path = Path(path)
    side = sidecar(path)
    if not path.exists() or not side.exists():
        raise StaleAssetError(f"{path} or its sidecar is missing")
    meta = json.loads(side.read_text())
    for key, want in expect.items():
        if meta.get(key) != want:
            raise StaleAssetError(f"{path}: {key} is {meta.get(key)!r}, expected {want!r}")
    if sha256(path) != meta.get("sha256"):
        raise StaleAssetError(f"{path} does not match the SHA-256 in {side.name}")
    with np.load(path) as z:
        data = {k: z[k] for k in z.files}
    for col in columns:
        arr = data.get(col)
        if arr is None or not np.all(np.isfinite(arr)):
            raise StaleAssetError(f"{path}: column {col} missing or not finite")
    return data, meta
