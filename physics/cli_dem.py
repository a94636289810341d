"""``python -m physics dem``: the DEM engine input that reproduces a collision, its time step, its eps.

Registered by :mod:`physics.cli`. See :mod:`physics.dem` for the mapping. Bad input, or an engine
without an exact mapping (the message says what differs): exit code 2, one line on stderr.
"""

from __future__ import annotations

import json

from . import laws
from .advisor import TOL_RANGE
from .dem import D_LAWS, DEM_TARGETS, ENGINES, lammps_laws
from .reduced import CRITERIA

__all__ = ["register", "table"]

#: LAMMPS damping models of the law registry.
DAMPINGS = lammps_laws()


def table(r) -> dict:
    """The eps(v) table of a :class:`physics.dem.DemRun` as CSV columns."""
    return {"v [m/s]": r.v, "eps model [-]": r.eps_v, "eps engine [-]": r.eps_engine_v,
            "error bound [-]": r.error_v}


def _dem(args) -> int:
    from .dem import dem_run, engine_note
    from .tabular import to_csv

    r = dem_run(engine=args.engine, target=args.target, E=args.E, nu=args.nu, rho=args.rho, d=args.d, D=args.D,
                eps=args.eps, v_at=args.v_at, v_range=args.v_range, tol=args.tol, criterion=args.criterion,
                damping=args.damping)
    if args.json:
        print(json.dumps(r.to_dict()))
        return 0
    if args.csv:
        D = "" if r.D is None else f" D={r.D:.10g} Pa s"
        print(to_csv(table(r), comments=[f"{r.engine} target={r.target} damping={r.damping}{D} {r.coeff_name}="
                                         f"{r.coeff:.10g} {r.coeff_unit} dt={r.dt:.10g} s tol={r.tol:g}"]), end="")
        return 0
    print(r.input, end="")
    print(f"# engine: {engine_note(r.engine)}")
    src = f"calibrated from eps = {args.eps:g} at {r.v_at:g} m/s" if r.calibrated else "given"
    unit = f" {r.coeff_unit}" if r.coeff_unit else ""
    if r.D is not None:
        print(f"# D = {r.D:.10g} Pa s ({src}); damping {r.damping}: coefficient D/m_eff = {r.coeff:.10g}{unit}; "
              f"E_eff = {r.E_eff:.10g} Pa")
    else:
        print(f"# damping {r.damping} ({laws.get(r.damping).doc}): {r.coeff_name} = {r.coeff:.10g}{unit} ({src} "
              f"on its own eps curve); E_eff = {r.E_eff:.10g} Pa")
    print(f"# dt = {r.dt:.6g} s, {r.steps_per_collision:.4g} steps in the shortest collision of "
          f"{r.v[0]:.4g}..{r.v[-1]:.4g} m/s: |eps_engine/eps - 1| <= {r.tol:g} for every start phase")
    print(f"# at {r.v_at:g} m/s: eps = {r.eps:.10g} (model), {r.eps_engine:.10g} (engine at dt), "
          f"error bound {r.error_bound:.3g}")
    print(f"# {'v [m/s]':>12} {'eps model':>14} {'eps engine':>14} {'error bound':>12}")
    for v, a, b, e in zip(r.v, r.eps_v, r.eps_engine_v, r.error_v):
        print(f"# {v:>12.6g} {a:>14.10g} {b:>14.10g} {e:>12.3g}")
    print(f"# {r.size_note}")
    return 0


def register(subparsers) -> None:
    """Add ``dem`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    p = subparsers.add_parser("dem", help="the DEM engine input (LAMMPS) that reproduces a collision, "
                                          "its time step and the eps it gives")
    p.add_argument("--engine", choices=list(ENGINES), default="lammps",
                   help="DEM code (mercurydpm: says why no exact mapping exists)")
    p.add_argument("--target", choices=list(DEM_TARGETS), default="plane", help="Table I collision type")
    p.add_argument("--E", type=float, required=True, help="Young's modulus [Pa]")
    p.add_argument("--nu", type=float, required=True, help="Poisson's ratio [-], 0 <= nu < 0.5")
    p.add_argument("--rho", type=float, required=True, help="density [kg/m^3]")
    p.add_argument("--d", type=float, required=True, help="sphere diameter [m]")
    how = p.add_mutually_exclusive_group(required=True)
    how.add_argument("--D", type=float, default=None,
                     help=f"damping constant D of eq. 5 [Pa s] (--damping {'/'.join(D_LAWS)} only)")
    how.add_argument("--eps", type=float, default=None,
                     help="measured eps at --v-at: calibrates the law's coefficient (D, eta0 or eps0)")
    p.add_argument("--v-at", type=float, default=None, help="impact velocity of interest [m/s]")
    p.add_argument("--v-range", type=float, nargs=2, default=None, metavar=("VMIN", "VMAX"),
                   help="velocities [m/s] the time step must hold for (default v-at/10 .. 10 v-at)")
    p.add_argument("--damping", choices=DAMPINGS, default="viscoelastic",
                   help="the engine's damping model (viscoelastic is eq. 5; velocity, mass_velocity: eta0; "
                        "tsuji, coeff_restitution: eps0)")
    p.add_argument("--tol", type=float, default=1e-3,
                   help=f"relative error allowed on eps ({TOL_RANGE[0]:g} .. {TOL_RANGE[1]:g})")
    p.add_argument("--criterion", choices=CRITERIA, default="force",
                   help="end of contact: force (limit_damping) or overlap")
    out = p.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true",
                     help="print input, D, coeff, dt, steps_per_collision, eps, ... as a JSON object (SI)")
    out.add_argument("--csv", action="store_true", help="print the eps(v) table as CSV")
    p.set_defaults(func=_dem)
