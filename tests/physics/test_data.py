"""Run-time data files: shipped in the package, verified, rebuilt into the user's cache only."""

import io
import time
from pathlib import Path

import numpy as np
import pytest

import physics
from physics import cohesion, data, master

PACKAGE = Path(physics.__file__).resolve().parent


def _toy_build(path, progress):
    vals = data.run_pool(_square, [1.0, 2.0, 3.0], label="toy", workers=2, progress=progress)
    data.write(path, {"x": np.array(vals)}, {"format": 7, "generator": "test"})


def _square(x):
    return x * x


def _slow(x):
    time.sleep(x)
    return x


TOY = data.Spec(name="toy_table", expect={"format": 7}, columns=("x",), build=_toy_build, what="the toy table",
                cpu_seconds=1.0)


def test_cache_dir_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv(data.CACHE_ENV, str(tmp_path / "c"))
    assert data.cache_dir() == tmp_path / "c"
    monkeypatch.delenv(data.CACHE_ENV)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert data.cache_dir() == tmp_path / "xdg" / "hkk-explorer"


def test_every_registered_file_ships_in_the_package_and_verifies():
    for sp in data.specs():
        got = data.read(sp, data.shipped())
        assert Path(got.source).parent == PACKAGE / "data"
        assert got.meta["generator"].startswith("python -m physics tables --rebuild")
    assert master.table().source.startswith(str(PACKAGE / "data"))


def test_a_stale_file_is_rebuilt_into_the_cache_never_the_package(monkeypatch, tmp_path):
    monkeypatch.setenv(data.CACHE_ENV, str(tmp_path))
    err = io.StringIO()
    got = data.load(TOY, progress=err)  # nothing shipped under this name: built into the cache
    assert got.source == f"{tmp_path}/toy_table.npz"
    np.testing.assert_array_equal(got.arrays["x"], [1.0, 4.0, 9.0])
    assert "the toy table need rebuilding" in err.getvalue() and "3/3" in err.getvalue()
    assert not (PACKAGE / "data" / "toy_table.npz").exists()
    again = io.StringIO()
    assert data.load(TOY, progress=again).source == got.source and again.getvalue() == ""  # cached: no rebuild
    (tmp_path / "toy_table.npz").unlink()
    with pytest.raises(data.StaleDataError, match="missing"):
        data.load(TOY, rebuild=False, progress=None)


def test_a_cached_copy_with_other_parameters_is_refused(monkeypatch, tmp_path):
    monkeypatch.setenv(data.CACHE_ENV, str(tmp_path))
    data.write(tmp_path / "toy_table.npz", {"x": np.ones(3)}, {"format": 6})
    with pytest.raises(data.StaleDataError, match="format is 6, expected 7"):
        data.load(TOY, rebuild=False)
    data.write(tmp_path / "toy_table.npz", {"x": np.array([1.0, np.nan])}, {"format": 7})
    with pytest.raises(data.StaleDataError, match="column x missing or not finite"):
        data.load(TOY, rebuild=False)


def test_pool_progress_starts_before_the_first_job_ends():
    class Clock(io.StringIO):
        stamps: list

        def write(self, s):
            self.stamps.append((time.perf_counter(), s))
            return super().write(s)

    out = Clock()
    out.stamps = []
    assert data.run_pool(_slow, [1.5, 1.5], label="slow", workers=2, progress=out, every=0.2) == [1.5, 1.5]
    assert "0/2" in out.stamps[0][1]  # shown at once, before any job has finished ...
    ticks = [s for t, s in out.stamps if "0/2" in s]
    assert len(ticks) >= 2  # ... and refreshed while none has
    assert "2/2" in out.getvalue()


def test_unknown_table_name_names_the_valid_ones():
    with pytest.raises(ValueError, match="data file = 'nope' is not valid; valid values: master_tables"):
        data.spec("nope")


def test_fig6_table_reads_the_shipped_file_and_refuses_bad_names():
    t = cohesion.fig6_table("eq16", "max-tension")
    assert t.damping == "eq16" and np.isfinite(t.chi_c)
    with pytest.raises(ValueError, match="damping = 'eq99'"):
        cohesion.fig6_table("eq99")
