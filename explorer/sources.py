"""ColumnDataSource updates that send nothing when nothing changed.

Bokeh sends every assignment of ``source.data`` to the browser, equal or not, and the browser then
re-indexes the source's glyphs, rebuilds their styles (a hatch pattern draws a canvas of its own) and
repaints the plot. A view updated after each release (the animation's bodies, its support, the
centre-of-mass mark) mostly receives what it already shows: :func:`replace_data` leaves those alone.
"""

from __future__ import annotations

import numpy as np

__all__ = ["replace_data"]


def _same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype.kind != b.dtype.kind:
        return False
    if a.dtype.kind == "f":
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.array_equal(a, b))


def replace_data(source, data: dict) -> bool:
    """Set ``source.data = data`` unless it holds exactly that already (same columns, equal values,
    NaN equal to NaN). Returns whether it was set."""
    old = source.data
    if set(old) == set(data) and all(_same(old[k], v) for k, v in data.items()):
        return False
    source.data = data
    return True
