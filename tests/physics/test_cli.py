"""``python -m physics``: the documented commands, their JSON, and one-line errors with exit code 2."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import physics

ROOT = Path(__file__).resolve().parents[2]
BASE = ["restitution", "--target", "plane", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "0.01052",
        "--D", "12000"]


def run(*args):
    return subprocess.run([sys.executable, "-m", "physics", *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=120)


def test_restitution_json_matches_the_api():
    p = run(*BASE, "--v", "1", "4.43", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert set(out) == {"v", "eps", "tau"}
    ref = physics.collide([1.0, 4.43], target="plane", E=6e9, nu=0.3, rho=1560, d=0.01052, D=12000)
    np.testing.assert_allclose(out["eps"], ref.eps, rtol=1e-15)
    np.testing.assert_allclose(out["tau"], ref.tau, rtol=1e-15)


def test_overlap_criterion_and_prescribed_damping():
    a = json.loads(run(*BASE, "--v", "4.43", "--criterion", "overlap", "--json").stdout)
    b = json.loads(run(*BASE, "--v", "4.43", "--json").stdout)
    assert a["eps"][0] < b["eps"][0]
    c = json.loads(run(*BASE, "--v", "1", "10", "--damping", "prescribed", "--eps0", "0.5",
                       "--criterion", "overlap", "--json").stdout)
    np.testing.assert_allclose(c["eps"], [0.5, 0.5], rtol=1e-9)


def test_plain_output_is_a_table():
    p = run(*BASE, "--v", "1", "4.43")
    assert p.returncode == 0
    assert "eps [-]" in p.stdout and "tau [s]" in p.stdout and len(p.stdout.splitlines()) == 4


@pytest.mark.parametrize(
    "swap, needle",
    [
        (("--E", "-6e9"), "E = -6000000000.0"),
        (("--E", "nan"), "E = nan"),
        (("--rho", "0"), "rho = 0.0"),
        (("--d", "inf"), "d = inf"),
        (("--nu", "0.5"), "nu = 0.5"),
        (("--D", "-1"), "D = -1.0"),
        (("--target", "wall"), "invalid choice: 'wall'"),
    ],
)
def test_bad_input_exits_2_with_one_line(swap, needle):
    args = list(BASE) + ["--v", "1"]
    i = args.index(swap[0])
    args[i + 1] = swap[1]
    p = run(*args)
    assert p.returncode == 2
    assert p.stdout == ""
    assert len(p.stderr.strip().splitlines()) == 1 and needle in p.stderr


def test_bad_velocity_exits_2():
    p = run(*BASE, "--v", "1", "-3")
    assert p.returncode == 2 and "v contains -3.0" in p.stderr and len(p.stderr.splitlines()) == 1


def test_tables_command_prints_provenance():
    p = run("tables")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    from physics.data import REGISTRY

    assert set(out) == set(REGISTRY) >= {"master_tables", "fig6_tables"}
    assert "dashpot_tables" in out  # one per tabulated law form
    for meta in out.values():
        assert meta["generator"].startswith("python -m physics tables --rebuild")
        assert "physics/data/" in meta["source"]  # the shipped copies, not a rebuild


def test_cohesive_restitution_json_has_captured():
    args = ["restitution", "--target", "free-sphere", "--E", "6e9", "--nu", "0.3", "--rho", "1560", "--d", "3e-4",
            "--D", "12000", "--v", "1e-4", "1", "--gamma", "0.07", "--json"]
    p = run(*args)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert set(out) == {"v", "eps", "tau", "captured"}
    assert out["captured"] == [True, True]  # 300 um MCC at 70 mJ/m^2: dissipative capture (Sec. V)
    assert out["eps"] == [0.0, 0.0] and out["tau"] == [None, None]
    args[args.index("--gamma") + 1] = "0.0001"
    weak = json.loads(run(*args).stdout)
    assert weak["captured"] == [True, False] and weak["eps"][1] > 0


@pytest.mark.parametrize("extra, needle", [(["--gamma", "-1"], "gamma = -1.0"),
                                           (["--gamma", "0.01", "--criterion", "force"], "does not apply"),
                                           (["--gamma", "0.01", "--break-at", "never"], "invalid choice")])
def test_cohesive_bad_input_exits_2(extra, needle):
    p = run(*BASE, "--v", "1", *extra)
    assert p.returncode == 2 and needle in p.stderr and len(p.stderr.splitlines()) == 1
