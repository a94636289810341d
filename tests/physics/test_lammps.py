"""Each LAMMPS damping law against LAMMPS itself (``pair_style granular`` and ``fix wall/gran``).

LAMMPS integrates with velocity Verlet at a fixed step, so its eps and tau carry a time-step error;
each case runs at two steps (``N`` and ``4 N`` per elastic collision time) and the finer run must
lie closer to this project's value, or within LAMMPS's own floor (its step-to-step change), never
farther. Skipped when the optional ``lammps`` package (extra ``[dem]``) is absent.

The LAMMPS set-up: ``units si``, two atoms of diameter ``d`` and density ``rho`` (two free spheres,
moving head-on at ``+-v/2``) or one atom and a ``zplane`` wall (the plane target; LAMMPS gives the
wall the particle's material, so ``E_eff = E / (2 (1 - nu^2))`` as for this project's plane), the
normal model ``hertz/material E coeff nu damping LAW``, tangential forces off, and
``limit_damping`` for the force criterion (the total force is clipped at zero, so the bodies move
apart freely once it vanishes; without it the contact lasts until the overlap is zero: the overlap
criterion). A run stops at the step where the force first vanishes (force criterion) or the overlap
ends (overlap criterion).
"""

from __future__ import annotations

import ctypes
import math
import os
import sys

import numpy as np
import pytest

import physics
from physics.geometry import target_geometry
from physics.reduced import time_scale

_LIBMPI = os.path.join(sys.prefix, "lib", "libmpi.so.12")
if os.path.exists(_LIBMPI):  # the MPICH wheel's library, which the loader does not search by itself
    ctypes.CDLL(_LIBMPI, mode=ctypes.RTLD_GLOBAL)
lammps = pytest.importorskip("lammps")

MCC = dict(E=6e9, nu=0.3, rho=1560.0)
STEPS = (500, 2000)  # steps per elastic collision time: coarse and fine


def lammps_collision(law, coef, *, E, nu, rho, d, v, target, criterion, steps):
    """eps, tau [s] of one LAMMPS collision (``coef``: LAMMPS's damping coefficient or eps0)."""
    geom = target_geometry(target, E=E, nu=nu, rho=rho, d=d)
    dt = 3.2180654597 * float(time_scale(geom, v)) / steps
    R = d / 2.0
    box = 4.0 * d
    lim = " limit_damping" if criterion == "force" else ""
    model = f"hertz/material {E!r} {coef!r} {nu!r} damping {law} tangential linear_nohistory 0 0{lim}"
    L = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    try:
        cmds = [
            "units si", "atom_style sphere", "boundary f f f", "atom_modify map array",
            f"region box block {-box} {box} {-box} {box} {-box} {box}", "create_box 1 box",
            "comm_modify vel yes", f"neighbor {0.1 * d!r} bin", "neigh_modify every 1 delay 0 check no",
        ]
        if target == "free-sphere":  # touching at t = 0, approaching at v
            cmds += [f"create_atoms 1 single {-R!r} 0 0", f"create_atoms 1 single {R!r} 0 0",
                     f"set atom * diameter {d!r}", f"set atom * density {rho!r}",
                     f"set atom 1 vx {v / 2!r}", f"set atom 2 vx {-v / 2!r}",
                     "pair_style granular", f"pair_coeff * * {model}",
                     "variable gap equal x[2]-x[1]", "variable f equal fx[2]",
                     "variable vout equal (vx[2]-vx[1])"]
            sep = d
        else:
            cmds += [f"create_atoms 1 single 0 0 {R!r}", f"set atom * diameter {d!r}",
                     f"set atom * density {rho!r}", f"set atom 1 vz {-v!r}",
                     f"pair_style zero {d!r}", "pair_coeff * *",
                     f"fix w all wall/gran granular {model} zplane 0.0 NULL",
                     "variable gap equal z[1]", "variable f equal fz[1]", "variable vout equal vz[1]"]
            sep = R
        done = "(v_f==0)" if criterion == "force" else f"(v_gap>={sep!r})"
        cmds += [f"variable done equal (step>2)*{done}", "fix 1 all nve/sphere", f"timestep {dt!r}",
                 "fix h all halt 1 v_done > 0.5 error continue", "thermo 0", f"run {60 * steps}"]
        for c in cmds:
            L.command(c)
        n = L.get_thermo("step")
        assert n < 60 * steps, "the LAMMPS collision did not end"
        return L.extract_variable("vout") / v, n * dt
    finally:
        L.close()


def _coef(law, target):
    # damping of the order of the paper's MCC for each law, in LAMMPS's units; the same coefficient
    # at both sizes, so the size dependence each law predicts is what is compared
    m = target_geometry(target, d=1e-3, **MCC).m_eff
    return {"velocity": 2.0e4 * m, "mass_velocity": 2.0e4, "viscoelastic": 3000.0 / m,
            "tsuji": 0.6, "coeff_restitution": 0.6}[law]


LAWS = ("velocity", "mass_velocity", "viscoelastic", "tsuji", "coeff_restitution")


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize("target", ["free-sphere", "plane"])
def test_law_against_lammps(law, target):
    worst = 0.0
    for d in (1e-3, 2e-3):
        c = _coef(law, target)
        kw = {"eps0": c} if law in ("tsuji", "coeff_restitution") else {"eta0": c}
        vs = np.array([0.1, 0.7, 3.0])
        for crit in ("force", "overlap"):
            ours = physics.collide(vs, target=target, d=d, damping=law, criterion=crit, **MCC, **kw)
            for i, v in enumerate(vs):
                (ec, tc), (ef, tf) = (lammps_collision(law, c, d=d, v=float(v), target=target, criterion=crit,
                                                       steps=n, **MCC) for n in STEPS)
                e = ours.eps[i]
                # first order in the step: four times finer, at least twice closer; the overlap
                # criterion's end (the dashpot's force jumps at delta = 0) leaves an irregular floor of ~5e-5
                floor = 6e-5 if crit == "overlap" else 1e-7
                assert abs(ef - e) <= max(0.5 * abs(ec - e), floor), (d, v, crit, e, ec, ef)
                t = ours.tau[i]
                dt_f = 3.2180654597 * float(time_scale(target_geometry(target, d=d, **MCC), v)) / STEPS[1]
                # LAMMPS's end is a whole step: within one fine step (plus its first-order drift)
                assert abs(tf - t) <= max(0.5 * abs(tc - t), 1.01 * dt_f), (d, v, crit, t, tc, tf)
                worst = max(worst, abs(ef - e) / e)
    assert worst < 2e-3
