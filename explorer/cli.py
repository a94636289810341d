"""``explorer`` console script: ``explorer serve [--port 5006] [--address 127.0.0.1] [--show]``.

Subcommands are a name -> (configure, run) table (:data:`COMMANDS`); the static ``export`` command
(another issue) plugs in there. Bad arguments exit with code 2 and one line on stderr.
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["main", "COMMANDS"]


def _configure_serve(p: argparse.ArgumentParser) -> None:
    p.add_argument("--port", type=int, default=5006, help="TCP port (default 5006; 0 picks a free one)")
    p.add_argument("--address", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    p.add_argument("--show", action="store_true", help="open a browser tab")


def _run_serve(args: argparse.Namespace) -> int:
    import panel as pn

    from .app import create_app
    from .transport import configure

    configure()  # process-wide websocket tuning: only a serving process applies it

    if not 0 <= args.port <= 65535:
        print(f"explorer: port = {args.port} is out of range; valid range: [0, 65535]", file=sys.stderr)
        return 2
    origins = [f"{h}:{args.port}" for h in {args.address, "localhost", "127.0.0.1"}]
    pn.serve({"/": create_app}, port=args.port, address=args.address, show=args.show,
             websocket_origin=origins, title="HKK collision explorer", print_url=True)
    return 0


def _configure_export(p: argparse.ArgumentParser) -> None:
    from .export import add_arguments

    add_arguments(p)


def _run_export(args: argparse.Namespace) -> int:
    from .export import run_cli

    return run_cli(args)


#: Subcommands: name -> (help, configure(parser), run(args) -> exit code).
COMMANDS = {
    "serve": ("serve the dashboard at / (localhost by default)", _configure_serve, _run_serve),
    "export": ("write the dashboard as one self-contained, offline, interactive HTML file", _configure_export,
               _run_export),
}


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line on stderr, exit code 2
        print(f"{self.prog}: {message}", file=sys.stderr)
        sys.exit(2)


def main(argv: list[str] | None = None) -> int:
    parser = _Parser(prog="explorer", description="HKK collision explorer (Antypov et al., PRE 84, 021303)")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (help_, configure, _run) in COMMANDS.items():
        configure(sub.add_parser(name, help=help_))
    args = parser.parse_args(argv)
    return COMMANDS[args.command][2](args)


if __name__ == "__main__":
    sys.exit(main())
