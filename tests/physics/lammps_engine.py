"""Run a LAMMPS input in-process and read one variable (the ``lammps`` package, ``[dem]`` extra).

The wheel's library links ``libmpi.so.12`` from the MPICH wheel in ``<prefix>/lib``, which the
loader does not search: it is loaded first, globally, so ``import lammps`` can resolve it.
"""

from __future__ import annotations

import ctypes
import os
import sys

import pytest


def lammps_module():
    """The ``lammps`` module, or skip the test when the package is not installed."""
    lib = os.path.join(sys.prefix, "lib", "libmpi.so.12")
    if os.path.exists(lib):
        ctypes.CDLL(lib, mode=ctypes.RTLD_GLOBAL)
    return pytest.importorskip("lammps")


def run_variable(text: str, name: str) -> float:
    """Run the input ``text`` in a fresh LAMMPS instance (no log, no screen) and return variable ``name``."""
    lmp = lammps_module().lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    try:
        lmp.commands_string(text)
        return float(lmp.extract_variable(name))
    finally:
        lmp.close()
