"""Tables out: one CSV writer for the command line and the dashboard's downloads.

A table is an ordered mapping of column names (with their SI unit in brackets, e.g. ``"v [m/s]"``)
to equally long sequences of numbers (or strings). Numbers are written with ``repr`` precision
(17 significant digits: a float read back is the same float); an undefined value (``nan``, ``None``)
is an empty cell, never the text ``nan``.
"""

from __future__ import annotations

import csv
import io
import math
import numbers

__all__ = ["to_csv", "cell"]


def cell(x) -> str:
    """One CSV cell: an integer as such, ``repr`` of a float, empty for ``None``/``nan``, ``inf`` as ``inf``."""
    if x is None:
        return ""
    if isinstance(x, str):
        return x
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, numbers.Integral):
        return str(int(x))
    f = float(x)
    return "" if math.isnan(f) else repr(f)


def to_csv(columns: dict, *, comments=()) -> str:
    """The CSV text (``\\n`` line ends) of ``columns``, after ``# `` comment lines.

    Raises ``ValueError`` if the columns differ in length.
    """
    names = list(columns)
    cols = [list(columns[n]) for n in names]
    lengths = {len(c) for c in cols}
    if len(lengths) > 1:
        raise ValueError(f"columns have lengths {sorted(lengths)}; valid: one length for every column")
    buf = io.StringIO()
    for line in comments:
        buf.write(f"# {line}\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(names)
    for row in zip(*cols):
        w.writerow([cell(x) for x in row])
    return buf.getvalue()
