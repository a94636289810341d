"""Validation at the public boundary: one place, the parameter named in every message."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["positive", "nonnegative", "poisson", "choice", "velocities", "velocity", "in_range", "num",
           "MATERIAL_RANGES", "material"]

#: Valid ranges of the material and size parameters ``(low, high, unit)``: wider than any solid
#: (gels at ~1 kPa to diamond at 1.2 TPa; aerogels to osmium; nanoparticles to boulders) by many
#: decades, and narrow enough that every derived scale stays inside double precision for every
#: impact velocity a float can hold: the mass ``pi d^3 rho / 6`` in [5e-43, 5e24] kg, the stiffness
#: ``k ~ E / (rho d^(5/2))`` in [1e-24, 1e51], ``beta ~ D E^(-3/5) rho^(-2/5) d^(-1) v^(1/5)`` below
#: 1e127. Beyond them a computation would underflow or overflow (a mass of 0 kg, a NaN group) and
#: the message would name a derived quantity instead of the parameter typed.
MATERIAL_RANGES = {
    "E": (1e-3, 1e15, "Pa"),
    "rho": (1e-6, 1e6, "kg/m^3"),
    "d": (1e-12, 1e6, "m"),
    "D": (0.0, 1e15, "Pa s"),
}


def num(value) -> str:
    """A number as typed (``1e-300``, ``0.5``, ``nan``), never a NumPy repr such as ``np.float64(...)``."""
    if isinstance(value, (bool, np.bool_)):
        return repr(bool(value))
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    return repr(value)


def _as_float(name: str, value) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {num(value)} is not a number; expected a finite real number") from None
    return out


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float, refusing anything not finite and > 0."""
    x = _as_float(name, value)
    if not math.isfinite(x) or x <= 0.0:
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} = {num(value)}{u} is out of range; valid range: 0 < {name} < inf{u}")
    return x


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float, refusing anything not finite and >= 0."""
    x = _as_float(name, value)
    if not math.isfinite(x) or x < 0.0:
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} = {num(value)}{u} is out of range; valid range: 0 <= {name} < inf{u}")
    return x


def in_range(name: str, value, lo: float, hi: float, *, lo_open=False, hi_open=False, unit="") -> float:
    """Return ``value`` as a float inside [lo, hi] (open ends as requested)."""
    x = _as_float(name, value)
    ok = math.isfinite(x) and (x > lo if lo_open else x >= lo) and (x < hi if hi_open else x <= hi)
    if not ok:
        lb = "(" if lo_open else "["
        rb = ")" if hi_open else "]"
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} = {num(value)}{u} is out of range; valid range: {lb}{lo}, {hi}{rb}{u}")
    return x


def material(name: str, value, key: str | None = None) -> float:
    """A material or size parameter inside :data:`MATERIAL_RANGES` (``E``, ``rho``, ``d``, ``D``).

    ``key`` selects the range when the parameter's own name differs (``d_min`` is a ``d``).
    """
    lo, hi, unit = MATERIAL_RANGES[key or name]
    x = _as_float(name, value)
    if not (math.isfinite(x) and lo <= x <= hi):
        raise ValueError(f"{name} = {num(value)} {unit} is out of range; valid range: {lo:g} <= {name} <= {hi:g} {unit}")
    return x


def poisson(name: str, value) -> float:
    """Poisson's ratio of an isotropic, stable solid used here: 0 <= nu < 0.5."""
    return in_range(name, value, 0.0, 0.5, hi_open=True)


def choice(name: str, value, options) -> str:
    """Return ``value`` if it is one of ``options``; otherwise name them all."""
    opts = list(options)
    if value not in opts:
        raise ValueError(f"{name} = {num(value)} is not valid; valid values: {', '.join(map(str, opts))}")
    return value


def _is_number(x) -> bool:
    try:
        float(x)
    except (TypeError, ValueError):
        return False
    return True


def velocities(name: str, value, unit: str = "m/s") -> np.ndarray:
    """Impact velocities as a float array (any shape), each finite and > 0."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        bad = next((x for x in np.ravel(np.asarray(value, dtype=object)) if not _is_number(x)), value)
        raise ValueError(f"{name} contains {num(bad)[:40]}, not a number; expected finite values > 0 {unit}") from None
    bad = ~np.isfinite(arr) | (arr <= 0.0)
    if np.any(bad):
        first = float(arr[bad].flat[0])
        raise ValueError(
            f"{name} contains {num(first)} {unit}; valid range: 0 < {name} < inf {unit} (every element)"
        )
    return arr


def velocity(name: str, value, unit: str = "m/s") -> float:
    """One impact velocity: a number or a one-element array, finite and > 0."""
    arr = velocities(name, value, unit)
    if arr.size != 1:
        what = "is empty" if arr.size == 0 else f"has {arr.size} values"
        raise ValueError(f"{name} {what}; expected one impact velocity, finite and > 0 {unit}")
    return float(arr.flat[0])
