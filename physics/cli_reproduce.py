"""The ``reproduce`` subcommand of ``python -m physics``: the paper, number by number.

``python -m physics reproduce``
    prints the report of :mod:`physics.reproduce` (a Markdown table: claim, source, paper,
    project, difference, status; then one note per claim).
``--json``
    prints the rows as a list of objects with keys ``claim, source, paper, project, status, note``.
``--figures``
    refused with one line: the paper's figures are drawn by the explorer, ``explorer figures [--out DIR]``
    (their numbers come from :mod:`physics.figure_data`).
``--claim NAME``
    only the named claims (repeatable).
``--write [PATH]``
    also writes the report to ``PATH`` (default ``assets/reproduction.md``, relative to the current
    directory: the document the README links to).

:func:`register` adds the subcommand to an ``argparse`` subparsers object.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

__all__ = ["register", "REPORT", "FIGURES_MOVED"]

#: Where ``--write`` puts the Markdown report (relative to the current directory).
REPORT = Path("assets") / "reproduction.md"
#: What ``--figures`` answers: the figures are drawn outside the physics package.
FIGURES_MOVED = "--figures moved: the paper's figures are drawn by the explorer; run: explorer figures --out DIR"


def _reproduce(args) -> int:
    from . import reproduce

    if args.figures is not None:  # refused before the claims are computed (they take a while)
        raise ValueError(FIGURES_MOVED)

    rows = reproduce.run(args.claim, progress=sys.stderr if args.verbose else None)
    if args.json:
        print(json.dumps(reproduce.to_json_rows(rows), indent=1, ensure_ascii=False))
    else:
        print(reproduce.to_markdown(rows), end="")
    if args.write:
        out = Path(args.write)
        if not out.parent.is_dir():
            raise ValueError(f"write = {str(out)!r}: directory {str(out.parent)!r} does not exist")
        out.write_text(reproduce.to_markdown(rows), encoding="utf-8")
        sys.stderr.write(f"wrote {out}\n")
    return 0


def register(subparsers) -> None:
    """Add ``reproduce`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    p = subparsers.add_parser("reproduce", help="recompute every quantitative claim of the paper")
    p.add_argument("--json", action="store_true",
                   help="print a list of {claim, source, paper, project, status, note} objects")
    p.add_argument("--figures", nargs="?", const="assets", default=None, metavar="DIR",
                   help="moved: the figures are drawn by `explorer figures [--out DIR]`")
    p.add_argument("--claim", action="append", default=None, metavar="NAME",
                   help="only this claim (repeatable; names as in the notes, e.g. eps-0.612)")
    p.add_argument("--write", nargs="?", const=str(REPORT), default=None, metavar="PATH",
                   help="also write the report to PATH (PATH: assets/reproduction.md)")
    p.add_argument("--verbose", action="store_true", help="time each claim on stderr")
    p.set_defaults(func=_reproduce)
