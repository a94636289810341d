"""``python -m physics``: restitution and collision time from the shell, and the table generator.

Subcommands
-----------
restitution   eps and tau at given impact velocities (any law of :mod:`physics.laws`, or cohesive with ``--gamma``)
tables        verify the data tables (rebuilding stale ones into the user's cache) or ``--rebuild`` them
drop, fit     ball drop with gravity and fitting D to data (see :mod:`physics.cli_experiment`)
dem           the LAMMPS input of a collision, its time step and eps (see :mod:`physics.cli_dem`)
predict       eps measured at one diameter predicted at another (see :mod:`physics.cli_predict`)

Errors in the arguments exit with code 2 and one line on stderr (:mod:`physics.cliparse`).
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys

import numpy as np

from . import cliparse
from . import laws
from .data import REGISTRY
from .geometry import TARGETS
from .reduced import CRITERIA

__all__ = ["main", "build_parser"]

#: Modules that add subcommands: each has ``register(subparsers)``.
_PLUGINS = ("physics.cli_experiment", "physics.cli_extra", "physics.cli_reproduce", "physics.cli_predict", "physics.cli_dem")

#: One example per subcommand, shown at the end of its ``--help`` (a test parses each one).
EXAMPLES = {
    "restitution": "python -m physics restitution --target free-sphere --E 6e9 --nu 0.3 --rho 1560 --d 1e-4 "
                   "--D 12000 --v 0.1 1 10",
    "tables": "python -m physics tables --rebuild --only fig6_tables",
    "drop": "python -m physics drop --E 6e9 --nu 0.3 --rho 1560 --d 1e-4 --D 12000 --H 0.01",
    "fit": "python -m physics fit drops.csv --E 6e9 --nu 0.3 --rho 1560 --d 0.01052 --tablet-mass 5e-4",
    "advise-step": "python -m physics advise-step --E 6e9 --nu 0.3 --rho 1560 --D 12000 --d-min 1e-4 "
                   "--d-max 1e-2 --v-min 0.1 --v-max 10",
    "reproduce": "python -m physics reproduce --claim eps-0.612",
    "dem": "python -m physics dem --engine lammps --target plane --E 6e9 --nu 0.3 --rho 1560 --d 1e-3 --eps 0.6 "
           "--v-at 1",
    "predict": "python -m physics predict --eps 0.6 --d 0.01 --d-new 1e-4 --E 6e9 --nu 0.3 --rho 1560 --height-rule",
}


def _add_material(p, *, with_D=True):
    p.add_argument("--E", type=float, required=True, help="Young's modulus [Pa]")
    p.add_argument("--nu", type=float, required=True, help="Poisson's ratio [-], 0 <= nu < 0.5")
    p.add_argument("--rho", type=float, required=True, help="density [kg/m^3]")
    p.add_argument("--d", type=float, required=True, help="sphere diameter [m]")
    if with_D:
        p.add_argument("--D", type=float, default=0.0, help="damping constant D of eq. 5 [Pa s] (default 0)")


def _restitution(args) -> int:
    from . import api

    common = dict(target=args.target, E=args.E, nu=args.nu, rho=args.rho, d=args.d, D=args.D)
    if args.gamma is not None:
        from . import cohesion

        if args.criterion is not None:
            raise ValueError(
                f"criterion = {args.criterion!r} does not apply with --gamma; a JKR contact ends by "
                "--break-at (delta-c or max-tension)"
            )
        res = cohesion.cohesive_collide(
            args.v, gamma=args.gamma, adhesion_convention=args.adhesion_convention,
            break_at=args.break_at, damping=args.jkr_damping, law=args.damping, eps0=args.eps0, eta0=args.eta0,
            **common,
        )
        out = {"v": list(map(float, res.v)), "eps": list(map(float, res.eps)),
               # a captured pair has no collision time: null, not the moment capture became certain
               "tau": [None if c or not np.isfinite(t) else float(t) for t, c in zip(res.tau, res.captured)],
               "captured": [bool(c) for c in res.captured]}
    else:
        if args.dt is not None and args.method != "verlet":
            raise ValueError(f"dt = {args.dt:g} applies only with --method verlet (method = {args.method!r})")
        res = api.collide(args.v, method=args.method, damping=args.damping or laws.DEFAULT, eps0=args.eps0, eta0=args.eta0,
                          criterion=args.criterion or "force", dt=args.dt, **common)
        out = {"v": list(map(float, res.v)), "eps": list(map(float, res.eps)), "tau": list(map(float, res.tau))}
    if args.json:
        print(json.dumps(out))
        return 0
    if args.csv:
        from .tabular import to_csv

        cols = {"v [m/s]": out["v"], "eps [-]": out["eps"], "tau [s]": out["tau"]}
        if "captured" in out:
            cols["captured"] = out["captured"]
        print(to_csv(cols), end="")
        return 0
    head = f"{'v [m/s]':>14} {'eps [-]':>18} {'tau [s]':>14}"
    if "captured" in out:
        head += "  captured"
    if args.gamma is not None:
        print(f"# target={args.target} JKR gamma={args.gamma:g} J/m^2 ({args.adhesion_convention}) "
              f"break-at={args.break_at} damping={args.damping or laws.DEFAULT} jkr-damping={res.damping}")
    else:
        print(f"# target={args.target} criterion={args.criterion or 'force'} damping={args.damping or laws.DEFAULT}")
    print(head)
    for i, v in enumerate(out["v"]):
        tau = out["tau"][i]
        tau_s = f"{tau:14.6g}" if tau is not None else f"{'-':>14}"
        line = f"{v:14.6g} {out['eps'][i]:18.12g} {tau_s}"
        if "captured" in out:
            line += f"  {'yes' if out['captured'][i] else 'no'}"
        print(line)
    return 0


def _tables(args) -> int:
    from . import data

    chosen = [data.spec(args.only)] if args.only else data.specs()
    if args.rebuild:
        for sp in chosen:
            path = data.build(sp, args.out, progress=sys.stderr)
            print(f"wrote {path} and {data.sidecar(path).name}")
        return 0
    out = {}
    for sp in chosen:
        got = data.load(sp, progress=sys.stderr)
        out[sp.name] = {**got.meta, "source": got.source}
    print(json.dumps(out, indent=2))
    return 0


def build_parser() -> argparse.ArgumentParser:
    p, sub = cliparse.top("python -m physics", __doc__.split("\n")[0])

    r = sub.add_parser("restitution", help="eps and tau at impact velocities")
    r.add_argument("--target", choices=list(TARGETS), default="plane", help="Table I collision type")
    _add_material(r)
    r.add_argument("--v", type=float, nargs="+", required=True, help="impact velocities [m/s]")
    r.add_argument("--criterion", choices=CRITERIA, default=None,
                   help="end of contact (Sec. III C): force (default) or overlap")
    r.add_argument("--method", default="table", help="table (default), direct, DOP853, RK45, LSODA, Radau")
    r.add_argument("--dt", type=float, default=None,
                   help="fixed step of --method verlet, reduced (unit T = k^-2/5 v^-1/5; 3.218/dt steps per "
                   "elastic collision), 0 < dt <= 1.597")
    r.add_argument("--damping", choices=laws.names(), default=None,
                   help="damping law: " + "; ".join(f"{n} ({laws.LAWS[n].reference})" for n in laws.names()))
    r.add_argument("--eps0", type=float, default=None,
                   help="restitution coefficient the law is built for (" + ", ".join(
                       n for n, lw in laws.LAWS.items() if "eps0" in lw.param_names) + ")")
    r.add_argument("--eta0", type=float, default=None,
                   help="LAMMPS's damping coefficient in SI: " + ", ".join(
                       f"{n} [{p.unit}]" for n, lw in laws.LAWS.items() for p in lw.params if p.name == "eta0"))
    r.add_argument("--gamma", type=float, default=None, help="surface energy [J/m^2]: JKR cohesion (Sec. V)")
    r.add_argument("--adhesion-convention", choices=("surface-energy", "work-of-adhesion"),
                   default="surface-energy", help="w = 2 gamma (surface-energy) or w = gamma")
    r.add_argument("--break-at", choices=("delta-c", "max-tension"), default="delta-c",
                   help="JKR separation rule")
    r.add_argument("--jkr-damping", choices=("eq10", "eq16", "critical", "own"), default=None,
                   help="dissipation with cohesion: eq. 10 (D a ddelta, the default without --damping), eq. 16, "
                   "the critically damped spring of eq. 6 with eps = 0, or own (the --damping law's force, its "
                   "default); pairs: " + "; ".join(f"{n}: {', '.join(lw.cohesion)}" for n, lw in laws.LAWS.items()
                                                   if lw.cohesion))
    fmt = r.add_mutually_exclusive_group()
    fmt.add_argument("--json", action="store_true", help='print {"v": [...], "eps": [...], "tau": [...]} (SI)')
    fmt.add_argument("--csv", action="store_true", help="print the table as CSV (header with units)")
    r.set_defaults(func=_restitution)

    t = sub.add_parser("tables", help="verify the data tables and show their provenance, or --rebuild them")
    t.add_argument("--rebuild", action="store_true",
                   help="integrate every table again (minutes, every core) into the user's cache directory")
    t.add_argument("--only", choices=list(REGISTRY), default=None, help="only this table")
    t.add_argument("--out", default=None, metavar="DIR",
                   help="with --rebuild: write here instead (physics/data regenerates the shipped copies)")
    t.set_defaults(func=_tables)

    for name in _PLUGINS:
        importlib.import_module(name).register(sub)
    cliparse.describe(sub, EXAMPLES)
    return p


def main(argv=None) -> int:
    return cliparse.run(build_parser(), argv)
