"""Validation at the public boundary: one place, the parameter named in every message."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["positive", "nonnegative", "poisson", "choice", "velocities", "in_range"]


def _as_float(name: str, value) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} is not a number; expected a finite real number") from None
    return out


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float, refusing anything not finite and > 0."""
    x = _as_float(name, value)
    if not math.isfinite(x) or x <= 0.0:
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} = {value!r}{u} is out of range; valid range: 0 < {name} < inf{u}")
    return x


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float, refusing anything not finite and >= 0."""
    x = _as_float(name, value)
    if not math.isfinite(x) or x < 0.0:
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} = {value!r}{u} is out of range; valid range: 0 <= {name} < inf{u}")
    return x


def in_range(name: str, value, lo: float, hi: float, *, lo_open=False, hi_open=False, unit="") -> float:
    """Return ``value`` as a float inside [lo, hi] (open ends as requested)."""
    x = _as_float(name, value)
    ok = math.isfinite(x) and (x > lo if lo_open else x >= lo) and (x < hi if hi_open else x <= hi)
    if not ok:
        lb = "(" if lo_open else "["
        rb = ")" if hi_open else "]"
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} = {value!r}{u} is out of range; valid range: {lb}{lo}, {hi}{rb}{u}")
    return x


def poisson(name: str, value) -> float:
    """Poisson's ratio of an isotropic, stable solid used here: 0 <= nu < 0.5."""
    return in_range(name, value, 0.0, 0.5, hi_open=True)


def choice(name: str, value, options) -> str:
    """Return ``value`` if it is one of ``options``; otherwise name them all."""
    opts = list(options)
    if value not in opts:
        raise ValueError(f"{name} = {value!r} is not valid; valid values: {', '.join(map(str, opts))}")
    return value


def velocities(name: str, value, unit: str = "m/s") -> np.ndarray:
    """Impact velocities as a float array (any shape), each finite and > 0."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r} is not numeric; expected finite values > 0 {unit}") from None
    bad = ~np.isfinite(arr) | (arr <= 0.0)
    if np.any(bad):
        first = float(arr[bad].flat[0])
        raise ValueError(
            f"{name} contains {first!r} {unit}; valid range: 0 < {name} < inf {unit} (every element)"
        )
    return arr
