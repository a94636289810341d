"""``explorer`` console script (also ``python -m explorer``): ``serve`` the dashboard, ``export`` a page.

Subcommands are a name -> (help, configure, run, example) table (:data:`COMMANDS`). The parser
convention is the physics command line's (:mod:`physics.cliparse`): ``--version``, a description,
defaults and an example in each subcommand's help; bad input exits with code 2 and one line on stderr.
"""

from __future__ import annotations

import argparse
import sys

from physics import cliparse

__all__ = ["main", "COMMANDS"]


def _configure_serve(p: argparse.ArgumentParser) -> None:
    p.add_argument("--port", type=int, default=5006, help="TCP port (default 5006; 0 picks a free one)")
    p.add_argument("--address", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    p.add_argument("--show", action="store_true", help="open a browser tab")


def _run_serve(args: argparse.Namespace) -> int:
    import panel as pn

    from .app import create_app
    from .csp import ContentSecurityPolicy
    from .transport import configure

    configure()  # process-wide websocket tuning: only a serving process applies it

    if not 0 <= args.port <= 65535:
        return cliparse.fail("explorer serve", f"port = {args.port} is out of range; valid range: [0, 65535]")
    origins = [f"{h}:{args.port}" for h in {args.address, "localhost", "127.0.0.1"}]
    pn.serve({"/": create_app}, port=args.port, address=args.address, show=args.show,
             websocket_origin=origins, title="HKK collision explorer", print_url=True,
             transforms=[ContentSecurityPolicy])
    return 0


def _configure_export(p: argparse.ArgumentParser) -> None:
    from .export import add_arguments

    add_arguments(p)


def _run_export(args: argparse.Namespace) -> int:
    from .export import run_cli

    return run_cli(args)


#: Subcommands: name -> (help, configure(parser), run(args) -> exit code, example).
COMMANDS = {
    "serve": ("serve the dashboard at / (localhost by default)", _configure_serve, _run_serve,
              "explorer serve --port 5006 --show"),
    "export": ("write the dashboard as one self-contained, offline, interactive HTML file", _configure_export,
               _run_export, "explorer export mcc.html --preset mcc --d 3e-4"),
}


def build_parser() -> argparse.ArgumentParser:
    parser, sub = cliparse.top("explorer", "HKK collision explorer (Antypov et al., PRE 84, 021303)")
    for name, (help_, configure, run, _example) in COMMANDS.items():
        p = sub.add_parser(name, help=help_)
        configure(p)
        p.set_defaults(func=run)
    cliparse.describe(sub, {name: c[3] for name, c in COMMANDS.items()})
    return parser


def main(argv: list[str] | None = None) -> int:
    return cliparse.run(build_parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
