"""``explorer`` console script (also ``python -m explorer``): ``serve`` the dashboard, ``export`` a page,
draw the paper's ``figures``.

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
    p.add_argument("--num-procs", type=int, default=1, metavar="N",
                   help="server processes sharing the port (default 1; 0: one per core); each has its own "
                        "sessions and worker pool")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes per server process for the integrations (default 2)")
    p.add_argument("--allow-websocket-origin", action="append", default=[], metavar="HOST[:PORT]",
                   help="also accept pages served under this host (behind a reverse proxy); repeatable")
    p.add_argument("--use-xheaders", action="store_true",
                   help="trust X-Real-Ip / X-Forwarded-For / X-Scheme from a reverse proxy")


def _run_serve(args: argparse.Namespace) -> int:
    import os

    from . import pool
    from .memory import serve_with_system_malloc

    if not 0 <= args.port <= 65535:
        return cliparse.fail("explorer serve", f"port = {args.port} is out of range; valid range: [0, 65535]")
    if not 0 <= args.num_procs <= 64:
        return cliparse.fail("explorer serve", f"num-procs = {args.num_procs} is out of range; valid range: [0, 64]")
    if args.num_procs != 1 and args.port == 0:
        return cliparse.fail("explorer serve", f"num-procs = {args.num_procs} needs a fixed --port (the processes "
                                               "share it)")
    if args.workers is not None:
        try:
            pool.configure(args.workers)
        except ValueError as exc:
            return cliparse.fail("explorer serve", str(exc))
    # before the heavy imports: a closed session's memory goes back to the system (see explorer.memory)
    serve_with_system_malloc("serve")

    import panel as pn

    from .app import create_app, warm_up
    from .csp import ContentSecurityPolicy
    from .transport import configure

    configure()  # process-wide websocket tuning: only a serving process applies it

    origins = [f"{h}:{args.port}" for h in {args.address, "localhost", "127.0.0.1"}]
    origins += args.allow_websocket_origin
    # with N processes the server forks inside pn.serve: from here on this is one of them
    server = pn.serve({"/": create_app}, port=args.port, address=args.address, show=args.show,
                      websocket_origin=origins, title="HKK collision explorer", print_url=True,
                      transforms=[ContentSecurityPolicy], num_procs=args.num_procs or os.cpu_count() or 1,
                      use_xheaders=args.use_xheaders, start=False)
    pool.start(wait=False)  # this process's workers start now, with the server, not on the first request
    warm_up()  # the first visitor's page costs what every other one does; connections wait in the backlog
    server.start()
    server.io_loop.start()
    return 0


def _configure_export(p: argparse.ArgumentParser) -> None:
    from .export import add_arguments

    add_arguments(p)


def _run_export(args: argparse.Namespace) -> int:
    from .export import run_cli

    return run_cli(args)


def _configure_figures(p: argparse.ArgumentParser) -> None:
    from .paper_figures import FIGURES

    p.add_argument("--out", default="assets", metavar="DIR",
                   help="existing directory for fig1.png ... fig6.png (default assets, relative to the current "
                        "directory: the checkout's pictures)")
    p.add_argument("--only", action="append", default=None, metavar="NAME",
                   help=f"only this figure (repeatable): {', '.join(FIGURES)}")


def _run_figures(args: argparse.Namespace) -> int:
    from .paper_figures import build_all

    try:
        build_all(args.only, out=args.out, progress=sys.stderr)
    except ValueError as exc:
        return cliparse.fail("explorer figures", exc)
    return 0


#: Subcommands: name -> (help, configure(parser), run(args) -> exit code, example).
COMMANDS = {
    "serve": ("serve the dashboard at / (localhost by default)", _configure_serve, _run_serve,
              "explorer serve --port 5006 --show"),
    "export": ("write the dashboard as one self-contained, offline, interactive HTML file", _configure_export,
               _run_export, "explorer export mcc.html --preset mcc --d 3e-4"),
    "figures": ("regenerate the paper's Figs. 1-6 as PNGs (progress on stderr; about a minute)", _configure_figures,
                _run_figures, "explorer figures --out assets --only fig2"),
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
