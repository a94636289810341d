"""``python -m physics predict``: eps measured at one diameter predicted at another (Sec. IV B).

Registered by :mod:`physics.cli`. See :func:`physics.experiment.size_prediction` for the method. Bad
input: exit code 2, one line on stderr.
"""

from __future__ import annotations

import json

from . import laws
from .geometry import TARGETS
from .reduced import CRITERIA

__all__ = ["register"]


def _predict(args) -> int:
    from .experiment import size_prediction
    from .gravity import STANDARD_GRAVITY

    r = size_prediction(args.eps, d=args.d, d_new=args.d_new, E=args.E, nu=args.nu, rho=args.rho,
                        target=args.target, damping=args.damping, v=args.v, h_over_d=args.h_over_d,
                        g=STANDARD_GRAVITY if args.g is None else args.g, gravity=args.gravity,
                        criterion=args.criterion)
    if args.json:
        print(json.dumps(r.to_dict()))
        return 0
    how = (f"each dropped from H = {args.h_over_d:g} d (v = sqrt(2 g H))" if r.height_rule
           else f"both at v = {r.v:g} m/s")
    print(f"# target={r.target} damping={r.damping} criterion={r.criterion} gravity={'on' if r.gravity else 'off'}; "
          f"{how}")
    if r.D is None:
        print("# eq. 6 (prescribed) gives the same eps at every size and velocity")
    else:
        print(f"# D = {r.D:.6g} Pa s gives eps = {r.eps_in:g} at d = {r.d:g} m; beta {r.beta_in:.6g} -> "
              f"{r.beta_out:.6g}")
    print(f"{'d [m]':>12} {'v [m/s]':>12} {'eps [-]':>16}")
    print(f"{r.d:>12.6g} {r.v:>12.6g} {r.eps_in:>16.10g}")
    print(f"{r.d_new:>12.6g} {r.v_new:>12.6g} {r.eps_out:>16.10g}")
    return 0


def register(subparsers) -> None:
    """Add ``predict`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    p = subparsers.add_parser("predict", help="eps measured at diameter d predicted at d_new (Table III)")
    p.add_argument("--eps", type=float, required=True, help="measured restitution coefficient at d, 0 < eps < 1")
    p.add_argument("--d", type=float, required=True, help="diameter of the measurement [m]")
    p.add_argument("--d-new", type=float, required=True, help="diameter to predict for [m]")
    p.add_argument("--E", type=float, required=True, help="Young's modulus [Pa]")
    p.add_argument("--nu", type=float, required=True, help="Poisson's ratio [-], 0 <= nu < 0.5")
    p.add_argument("--rho", type=float, required=True, help="density [kg/m^3]")
    p.add_argument("--target", choices=list(TARGETS), default="plane", help="Table I collision type")
    p.add_argument("--damping", choices=laws.names(), default=laws.DEFAULT,
                   help="damping law (physics.laws); a law with a flat eps(v) predicts the same eps")
    p.add_argument("--criterion", choices=CRITERIA, default="force", help="end of contact (Sec. III C)")
    how = p.add_mutually_exclusive_group(required=True)
    how.add_argument("--v", type=float, default=None, help="impact velocity of both collisions [m/s]")
    how.add_argument("--height-rule", action="store_true",
                     help="each size dropped from H = h d, v = sqrt(2 g H) (the paper's H = 100 d, Sec. IV B)")
    p.add_argument("--h-over-d", type=float, default=100.0, help="drop height in diameters for --height-rule")
    p.add_argument("--g", type=float, default=None, help="gravitational acceleration [m/s^2] (default 9.80665)")
    p.add_argument("--gravity", action="store_true",
                   help="include gravity in the contact (a drop on a plane, hkk, force criterion)")
    p.add_argument("--json", action="store_true", help="print the prediction as a JSON object (SI)")
    p.set_defaults(func=_predict)
