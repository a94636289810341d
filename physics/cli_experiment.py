"""The ``drop`` and ``fit`` subcommands of ``python -m physics`` (Sec. IV).

``drop``
    a sphere dropped on a plane with gravity: every rebound (impact velocity, eps), the cutoff
    velocity and the equilibrium overlap (:func:`physics.gravity.drop`).
``fit``
    fit the damping constant ``D`` to ball-drop data in a CSV file (:mod:`physics.fitting`).

:func:`register` adds both to an ``argparse`` subparsers object; each handler returns an exit code.
Bad arguments or data raise ``ValueError``, which ``physics.cli.main`` turns into exit code 2 and one
line on stderr (for a data file: every invalid line number).
"""

from __future__ import annotations

import json

from .geometry import TARGETS
from .gravity import DROP_MAX_REBOUNDS, V_SEARCH_MAX

__all__ = ["register"]


def _material(p, *, with_D: bool):
    p.add_argument("--E", type=float, required=True, help="Young's modulus [Pa]")
    p.add_argument("--nu", type=float, required=True, help="Poisson's ratio [-], 0 <= nu < 0.5")
    p.add_argument("--rho", type=float, required=True, help="density [kg/m^3]")
    p.add_argument("--d", type=float, required=True,
                   help="sphere diameter [m] (for a tablet: twice the curvature radius of its faces)")
    if with_D:
        p.add_argument("--D", type=float, default=None, help="damping constant D of eq. 5 [Pa s] (--damping hkk)")
    p.add_argument("--g", type=float, default=None, help="gravitational acceleration [m/s^2] (default 9.80665)")


#: Seconds between progress lines on stderr during a long drop.
PROGRESS_EVERY = 1.0


def _drop(args) -> int:
    import sys
    import time

    from .gravity import STANDARD_GRAVITY, drop

    g = STANDARD_GRAVITY if args.g is None else args.g
    t0 = time.monotonic()
    last = [t0]

    def progress(n, v):
        now = time.monotonic()
        if now - last[0] >= PROGRESS_EVERY:
            last[0] = now
            sys.stderr.write(f"drop: {n} of at most {args.max_rebounds} rebounds, next impact {v:.4g} m/s, "
                             f"{now - t0:.0f} s\n")

    r = drop(E=args.E, nu=args.nu, rho=args.rho, d=args.d, D=args.D, H=args.H, g=g,
             max_rebounds=args.max_rebounds, h_min=args.h_min, progress=progress, damping=args.damping,
             eps0=args.eps0, eta0=args.eta0)
    if args.json:
        print(json.dumps(r.to_dict()))
        return 0
    if args.csv:
        from .tabular import to_csv

        print(to_csv({"n": list(range(1, len(r.rebounds) + 1)), "v [m/s]": [b.v for b in r.rebounds],
                      "eps [-]": [b.eps for b in r.rebounds],
                      "eps_rebound [-]": [b.eps_rebound for b in r.rebounds],
                      "tau [s]": [b.tau for b in r.rebounds]},
                     comments=[f"drop d={args.d:g} m H={r.H:g} m g={g:g} m/s^2; eps at separation, eps_rebound "
                               "= sqrt(h/H) from the rebound", f"stopped: {r.stopped}"]), end="")
        return 0
    print(f"# sphere d={args.d:g} m dropped from H={r.H:g} m onto a plane, g={g:g} m/s^2, damping={args.damping}")
    print("# eps: at separation (contact force zero, sphere still deformed); eps_rebound: speed back at "
          "delta = 0 over the impact speed, sqrt(h/H), what a drop test measures")
    print(f"{'n':>4} {'v [m/s]':>14} {'eps [-]':>12} {'eps_rebound [-]':>16} {'tau [s]':>12}")
    for i, b in enumerate(r.rebounds, 1):
        print(f"{i:>4} {b.v:>14.6g} {b.eps:>12.6g} {b.eps_rebound:>16.6g} {b.tau:>12.4g}")
    n = len(r.rebounds)
    if r.stopped == "rest":
        print(f"# {n} rebound(s); next impact at {r.v_final:.4g} m/s stays in contact")
    else:
        why = (f"--max-rebounds {args.max_rebounds}" if r.stopped == "max_rebounds"
               else f"rebound height below --h-min {args.h_min:g} m")
        print(f"# {n} rebound(s) integrated, stopped at {why}; next impact at {r.v_final:.4g} m/s")
        print(f"# remainder (master curve estimate): at most ~{r.remaining:.4g} more rebound(s) in "
              f"~{r.remaining_time:.4g} s of flight before the sphere rests")
    if r.v_cutoff == float("inf"):
        print(f"# no rebound at any impact velocity up to {V_SEARCH_MAX:g} m/s; "
              f"equilibrium overlap delta_0 {r.delta_0:.6g} m")
    else:
        print(f"# cutoff impact velocity {r.v_cutoff:.6g} m/s; equilibrium overlap delta_0 {r.delta_0:.6g} m")
    return 0


def _fit(args) -> int:
    from .fitting import fit_csv
    from .gravity import STANDARD_GRAVITY

    g = STANDARD_GRAVITY if args.g is None else args.g
    r = fit_csv(args.data, g=g, E=args.E, nu=args.nu, rho=args.rho, d=args.d, target=args.target,
                tablet_mass=args.tablet_mass, confidence=args.confidence)
    if args.json:
        print(json.dumps(r.to_dict()))
        return 0
    pct = round(100 * r.confidence, 6)
    print(f"# {r.v.size} points, target={r.target}, d={r.d:g} m, rho_eff={r.rho_eff:.6g} kg/m^3"
          f"{' (weighted by 1/sigma^2)' if r.weighted else ' (unweighted)'}")
    if r.no_interval:
        print(f"D = {r.D:.6g} Pa s   no {pct:g}% interval")
    else:
        hi = f">= {r.D_high:.6g}" if r.high_at_edge else f"{r.D_high:.6g}"
        rel = ">=" if r.optimum == "upper-edge" else "="
        print(f"D {rel} {r.D:.6g} Pa s   {pct:g}% interval [{r.D_low:.6g}, {hi}] Pa s")
    for note in r.notes():
        print(f"# {note}")
    print(f"A = D (1 - nu^2) / E = {r.A:.4g} s   chi2 = {r.chi2:.4g} for {r.dof} dof")
    return 0


def register(subparsers) -> None:
    """Add ``drop`` and ``fit`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    p = subparsers.add_parser("drop", help="ball drop with gravity: rebounds, cutoff, delta_0 (Fig. 5a)")
    _material(p, with_D=True)
    from . import laws
    from .gravity import gravity_laws

    p.add_argument("--damping", choices=gravity_laws(), default=laws.DEFAULT,
                   help="damping law (default hkk): " + "; ".join(f"{n} ({laws.LAWS[n].reference})"
                                                                   for n in gravity_laws()))
    p.add_argument("--eps0", type=float, default=None, help="restitution coefficient the law is built for (" +
                   ", ".join(n for n in gravity_laws() if "eps0" in laws.LAWS[n].param_names) + ")")
    p.add_argument("--eta0", type=float, default=None, help="LAMMPS's damping coefficient in SI (" +
                   ", ".join(f"{n} [{q.unit}]" for n in gravity_laws() for q in laws.LAWS[n].params
                             if q.name == "eta0") + ")")
    p.add_argument("--H", type=float, default=None, help="drop height [m] (default 100 d)")
    p.add_argument("--max-rebounds", type=int, default=DROP_MAX_REBOUNDS,
                   help=f"rebounds integrated at most (default {DROP_MAX_REBOUNDS}); the rest of the series "
                   "is estimated and reported")
    p.add_argument("--h-min", type=float, default=None,
                   help="stop once a rebound rises less than this height [m]")
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--csv", action="store_true", help="print the rebound table as CSV (header with units)")
    fmt.add_argument("--json", action="store_true",
                     help='print {"rebounds": [{"v", "eps", "eps_rebound"}, ...], "v_cutoff", "delta_0", ...} (SI); '
                     'eps at separation, eps_rebound from the rebound (sqrt(h/H))')
    p.set_defaults(func=_drop)

    f = subparsers.add_parser("fit", help="fit the damping constant D to ball-drop data (Sec. IV A)")
    f.add_argument("data", help="CSV with columns v,eps[,sigma] or H,h[,sigma] (SI units)")
    _material(f, with_D=False)
    f.add_argument("--tablet-mass", type=float, default=None,
                   help="tablet mass [kg]: treat the tablet as a lighter sphere of diameter d")
    f.add_argument("--target", choices=list(TARGETS), default="plane", help="Table I target type")
    f.add_argument("--confidence", type=float, default=0.95, help="confidence level of the interval")
    f.add_argument("--json", action="store_true", help="print the fit as a JSON object (SI)")
    f.set_defaults(func=_fit)
