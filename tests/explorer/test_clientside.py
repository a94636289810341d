"""explorer.clientside's shift factors, run in node, against the backend's :func:`physics.scaling.shift`."""

from __future__ import annotations

import json
import math
import shutil
import subprocess

import numpy as np
import pytest

import physics
from physics import scaling
from physics.api import Collision, Material
from explorer import clientside


def _random_params(rng):
    return dict(E=10 ** rng.uniform(7, 11), nu=rng.uniform(0, 0.49), rho=10 ** rng.uniform(2, 4),
                D=10 ** rng.uniform(0, 6), d=10 ** rng.uniform(-6, -1), target=str(rng.choice(list(physics.TARGETS))))


@pytest.mark.skipif(shutil.which("node") is None, reason="node not installed")
def test_browser_shift_factors_equal_the_backend_shift():
    """explorer.clientside's JS gives the same (s, u) as physics.scaling.shift for random pairs."""
    rng = np.random.default_rng(5)
    pairs = [(_random_params(rng), _random_params(rng)) for _ in range(40)]
    js = clientside.shift_factors_js() + (
        f"const pairs = {json.dumps(pairs)}; const X = {json.dumps(clientside.shift_exponents('hkk'))};\n"
        "const P = (p) => Object.assign({}, p, {P: p.D});\n"
        "console.log(JSON.stringify(pairs.map(p => law_shift(P(p[0]), P(p[1]), X))));")
    out = json.loads(subprocess.run(["node", "-e", js], capture_output=True, text=True, check=True, timeout=30).stdout)
    for (a, b), (s, u) in zip(pairs, out):
        col = lambda p: Collision(Material(E=p["E"], nu=p["nu"], rho=p["rho"], D=p["D"]), d=p["d"], target=p["target"])
        ref = scaling.shift(col(a), col(b))
        assert math.isclose(s, ref.v_factor, rel_tol=1e-9) and math.isclose(u, ref.tau_factor, rel_tol=1e-9)
