"""``python -m physics advise-step``: the largest fixed leap-frog step for a DEM simulation.

Registered by :mod:`physics.cli` (it calls :func:`register` with its subparsers). See
:func:`physics.advisor.advise_step` for the method. Bad input: exit code 2, one line on stderr.
"""

from __future__ import annotations

import json

from .geometry import TARGETS
from .reduced import CRITERIA

__all__ = ["register"]


def _advise(args) -> int:
    from .advisor import advise_step

    a = advise_step(E=args.E, nu=args.nu, rho=args.rho, D=args.D, d_min=args.d_min, d_max=args.d_max,
                    v_min=args.v_min, v_max=args.v_max, target=args.target, tol=args.tol,
                    criterion=args.criterion)
    if args.json:
        print(json.dumps(a.as_dict()))
        return 0
    print(f"# target={a.target} criterion={a.criterion} tol={a.tol:g} (relative error of eps)")
    print(f"dt                          {a.dt:.4g} s")
    print(f"steps per collision         {a.steps_per_collision:.4g} (shortest collision, tau_min = {a.tau_min:.4g} s)")
    print(f"steps per elastic collision {a.steps_per_elastic_collision:.4g} (the paper's N, at the worst beta)")
    print(f"beta range                  {a.beta_min:.4g} .. {a.beta_max:.4g} ({a.betas_checked} checked), "
          f"limiting beta {a.worst_beta:.4g}")
    print(f"max error at dt             {a.max_error:.3g}; a step {a.conservatism:.3g}x larger exceeds tol")
    return 0


def register(subparsers) -> None:
    """Add ``advise-step`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    p = subparsers.add_parser("advise-step", help="largest fixed leap-frog time step for a given accuracy of eps")
    p.add_argument("--E", type=float, required=True, help="Young's modulus [Pa]")
    p.add_argument("--nu", type=float, required=True, help="Poisson's ratio [-], 0 <= nu < 0.5")
    p.add_argument("--rho", type=float, required=True, help="density [kg/m^3]")
    p.add_argument("--D", type=float, required=True, help="damping constant D of eq. 5 [Pa s]")
    p.add_argument("--d-min", type=float, required=True, help="smallest sphere diameter [m]")
    p.add_argument("--d-max", type=float, required=True, help="largest sphere diameter [m]")
    p.add_argument("--v-min", type=float, required=True, help="smallest impact velocity [m/s]")
    p.add_argument("--v-max", type=float, required=True, help="largest impact velocity [m/s]")
    p.add_argument("--target", choices=list(TARGETS), default="plane", help="Table I collision type")
    p.add_argument("--tol", type=float, default=1e-3, help="relative error allowed on eps (1e-7 .. 0.1)")
    p.add_argument("--criterion", choices=CRITERIA, default="force", help="end of contact (Sec. III C)")
    p.add_argument("--json", action="store_true", help="print the advice as a JSON object (SI)")
    p.set_defaults(func=_advise)
