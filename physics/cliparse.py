"""The one argument-parser convention of both command lines (``python -m physics`` and ``explorer``).

* ``--version`` prints ``hkk-explorer VERSION``.
* Every subcommand's help has a one-line description, each option's default and one example
  (:func:`describe`; a test parses every example).
* Bad input, in the arguments or found later (a ``ValueError``), exits with code 2 and one line on
  stderr: ``PROG: error: MESSAGE`` (:func:`fail`). Any other exception exits with code 1 and one line
  (``PROG: internal error: ...``), never a traceback.
"""

from __future__ import annotations

import argparse
import re
import sys

__all__ = ["Parser", "HelpFormatter", "fail", "describe", "run", "VERSION"]

from . import __version__

VERSION = f"hkk-explorer {__version__}"


def fail(prog: str, message) -> int:
    """Write ``PROG: error: MESSAGE`` (one line) on stderr; return the exit code 2."""
    text = " ".join(str(message).split())
    sys.stderr.write(f"{prog}: error: {text}\n")
    return 2


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Shows each option's default (unless it is ``None``/``False`` or the help already says it) and
    keeps the example in the epilog as written."""

    def _get_help_string(self, action):
        text = action.help or ""
        default = action.default
        if (default not in (None, False, argparse.SUPPRESS) and "default" not in text and action.option_strings
                and not isinstance(action, (argparse._HelpAction, argparse._VersionAction))):
            shown = " ".join(map(str, default)) if isinstance(default, (list, tuple)) else default
            text += f" (default: {shown})"
        return text


class Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are one line on stderr and exit code 2."""

    def __init__(self, *a, **kw):
        kw.setdefault("formatter_class", HelpFormatter)
        super().__init__(*a, **kw)
        # Let "--E -6e9" reach validation (and its clear message) instead of looking like an option.
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-inf$|^-nan$")

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(fail(self.prog, message))


def top(prog: str, description: str) -> tuple[Parser, argparse._SubParsersAction]:
    """The top-level parser (with ``--version``) and its subcommand table."""
    p = Parser(prog=prog, description=description)
    p.add_argument("--version", action="version", version=VERSION)
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser, metavar="COMMAND")
    return p, sub


def describe(sub: argparse._SubParsersAction, examples: dict) -> None:
    """Give every subcommand its one-line description and its example (``examples[name]``).

    Raises ``KeyError`` for a subcommand without an example, so none is ever added without one.
    """
    helps = {a.dest: a.help for a in sub._choices_actions}
    for name, parser in sub.choices.items():
        line = (helps.get(name) or "").rstrip(".")
        parser.description = parser.description or (line[:1].upper() + line[1:] + ".")
        parser.epilog = f"example:\n  {examples[name]}"
        parser.formatter_class = HelpFormatter


def run(parser: argparse.ArgumentParser, argv=None) -> int:
    """Parse ``argv``, call ``args.func(args)``; bad input (``ValueError``) -> exit 2, one line."""
    import warnings

    args = parser.parse_args(argv)
    prog = f"{parser.prog} {args.command}"

    def one_line(message, *_a, **_k):  # a warning is one line too, never a source excerpt
        sys.stderr.write(f"{prog}: warning: {' '.join(str(message).split())}\n")

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("always")
            warnings.showwarning = one_line
            return int(args.func(args) or 0)
    except ValueError as err:
        return fail(prog, err)
    except KeyboardInterrupt:
        sys.stderr.write(f"{prog}: interrupted\n")
        return 130
    except Exception as err:  # never a traceback to a user: one line, exit 1
        sys.stderr.write(f"{prog}: internal error: {type(err).__name__}: {' '.join(str(err).split())}\n")
        return 1
