"""The ``reproduce`` subcommand of ``python -m physics``: the paper, number by number (issue 8).

``python -m physics reproduce``
    prints the report of :mod:`physics.reproduce` (a Markdown table: claim, source, paper,
    project, difference, status; then one note per claim).
``--json``
    prints the rows as a list of objects with keys ``claim, source, paper, project, status, note``.
``--figures``
    also regenerates ``assets/fig1.png`` ... ``assets/fig6.png`` (:mod:`physics.figures`), with
    progress on stderr.
``--claim NAME``
    only the named claims (repeatable).
``--write``
    also writes the table to ``assets/reproduction.md``.

:func:`register` adds the subcommand to an ``argparse`` subparsers object.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

__all__ = ["register", "REPORT"]

#: Where ``--write`` puts the Markdown report.
REPORT = Path(__file__).resolve().parent.parent / "assets" / "reproduction.md"


def _reproduce(args) -> int:
    from . import reproduce

    rows = reproduce.run(args.claim, progress=sys.stderr if args.verbose else None)
    if args.json:
        print(json.dumps(reproduce.to_json_rows(rows), indent=1, ensure_ascii=False))
    else:
        print(reproduce.to_markdown(rows), end="")
    if args.write:
        REPORT.write_text(reproduce.to_markdown(rows), encoding="utf-8")
        sys.stderr.write(f"wrote {REPORT}\n")
    if args.figures:
        from . import figures

        figures.build_all(progress=sys.stderr)
    return 0


def register(subparsers) -> None:
    """Add ``reproduce`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    p = subparsers.add_parser("reproduce", help="recompute every quantitative claim of the paper")
    p.add_argument("--json", action="store_true",
                   help="print a list of {claim, source, paper, project, status, note} objects")
    p.add_argument("--figures", action="store_true", help="also regenerate assets/fig1.png ... fig6.png")
    p.add_argument("--claim", action="append", default=None, metavar="NAME",
                   help="only this claim (repeatable; names as in the notes, e.g. eps-0.612)")
    p.add_argument("--write", action="store_true", help="also write the table to assets/reproduction.md")
    p.add_argument("--verbose", action="store_true", help="time each claim on stderr")
    p.set_defaults(func=_reproduce)
