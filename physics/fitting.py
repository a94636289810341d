"""Fit the damping constant ``D`` of eq. 5 to ball-drop data (Sec. IV A, Fig. 4).

Model. For a sphere (or a tablet treated as a lighter sphere, :func:`physics.experiment.tablet_correction`)
of diameter ``d`` hitting a Table I target, ``eps_i = f(beta_i)`` with the universal master curve ``f``
and ``beta_i = D b_i``, ``b_i = beta(geom, D=1, v_i)`` (:func:`physics.reduced.beta` is linear in
``D``). So the fit is one-dimensional in ``u = ln D``:

.. math:: S(u) = \\sum_i w_i\\,[\\varepsilon_i - f(e^u b_i)]^2,

with ``w_i = 1/sigma_i^2`` when standard deviations are given and ``w_i = 1`` otherwise. ``S`` is
scanned on a grid over the whole range the master table covers, then minimised by bounded Brent in
the best cell, so a flat or multi-modal ``S`` cannot trap the minimiser far from the optimum.

Confidence interval (profile likelihood in ``u``): with given ``sigma`` (taken as absolute), the set
``S(u) <= S_min + chi2_1(conf)``; without, the variance is estimated from the residuals and the set is
``S(u) <= S_min (1 + F_{1,n-1}(conf)/(n-1))``. The bounds are roots of ``S`` found by Brent; the
interval is reported in ``D`` (asymmetric, since it is symmetric-ish in ``ln D``).

Gravity is neglected in the fit (its group ``G`` is ~1e-5 for centimetre drops,
:mod:`physics.gravity`), as in the paper. Which restitution coefficient the data are: heights
``H, h`` give ``eps_rebound = sqrt(h/H)``, the speed back at ``delta = 0`` over the impact speed
(:class:`physics.gravity.Rebound`); without gravity it equals ``eps`` at separation, so the fit's
model is both. With gravity they differ (``eps_rebound^2 = eps^2 - 2 g delta_end / v^2``), negligibly
for centimetre drops and by tens of per cent on the slow bounces of sub-millimetre spheres, where
the fit does not apply. A ``v, eps`` file should hold ``eps_rebound`` too (``v_next / v`` of a drop
test); the result says which one its input is (:attr:`FitResult.eps_input`).

Data (:func:`read_drop_csv`): a CSV file with a header naming the columns, either ``v, eps`` with an
optional ``sigma`` (impact velocity [m/s], restitution coefficient, its standard deviation), or ``H, h``
(drop and rebound heights [m], ``eps = sqrt(h/H)``, ``v = sqrt(2 g H)``), again with an optional
``sigma`` of ``eps``. Blank lines and lines starting with ``#`` are comments. Every other row must be
valid; invalid rows are all reported by line number (:class:`DataError`, whose message names the first
few and counts the rest), never dropped. The file is UTF-8, with or without the byte-order mark that
Excel's "CSV UTF-8" writes; other encodings are refused with the line of the first undecodable byte.
Cells are separated by ``,``, or by ``;`` or a tab (then a decimal comma is accepted), as the
header line shows.
"""

from __future__ import annotations

import csv
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import brentq, minimize_scalar
from scipy.stats import chi2 as _chi2, f as _fdist

from . import _validate as V
from .experiment import eps_of_beta, tablet_correction
from .geometry import TARGETS, target_geometry
from .gravity import STANDARD_GRAVITY
from .reduced import beta as _beta

__all__ = ["DataError", "DropData", "read_drop_csv", "FitResult", "fit_damping", "fit_csv"]

#: Column names accepted in a CSV header (case-insensitive except ``H`` and ``h``).
COLUMNS = {"v": ("v", "velocity", "v_impact"), "eps": ("eps", "epsilon", "e"),
           "sigma": ("sigma", "std", "sd", "eps_std")}

#: The beta range the fit scans (that of the master table for the force criterion). Below it the
#: search continues analytically down to D = 0; above it the optimum or an interval end is reported
#: as lying on the edge (``FitResult.optimum``, ``FitResult.high_at_edge``).
_BETA_RANGE = (1e-7, 1e6)
#: Accuracy of the master curve (tables against direct integration, tests require 1e-9): residuals
#: below it carry no information about the scatter of the data.
_MODEL_ACCURACY = 1e-9


#: A message names this many invalid rows, then counts the rest (all are in ``DataError.problems``).
MAX_LISTED = 5


class DataError(ValueError):
    """Invalid rows in a data file; ``problems`` is a list of ``(line_number, reason)``."""

    def __init__(self, source: str, problems: list[tuple[int, str]]):
        self.source = source
        self.problems = problems
        lines = "; ".join(f"line {n}: {why}" for n, why in problems[:MAX_LISTED])
        more = len(problems) - MAX_LISTED
        tail = f"; and {more} more invalid row(s)" if more > 0 else ""
        super().__init__(f"{source}: {len(problems)} invalid row(s), none used: {lines}{tail}")


@dataclass(frozen=True)
class DropData:
    """Ball-drop measurements, SI units.

    Attributes
    ----------
    v : ndarray
        Impact velocity [m/s].
    eps : ndarray
        Restitution coefficient [-].
    sigma : ndarray or None
        Standard deviation of ``eps`` [-].
    lines : ndarray of int
        Line number of each row in the source file (1-based, header included).
    kind : str
        ``"v-eps"`` or ``"H-h"``.
    """

    v: np.ndarray
    eps: np.ndarray
    sigma: np.ndarray | None
    lines: np.ndarray
    kind: str


def _header_map(header: list[str], source: str) -> dict[str, int]:
    idx: dict[str, int] = {}
    for j, raw in enumerate(header):
        name = raw.strip()
        if name in ("H", "h"):
            key = name
        else:
            low = name.lower()
            key = next((k for k, al in COLUMNS.items() if low in al), None)
        if key is None:
            raise DataError(source, [(1, f"unknown column {raw.strip()!r}; expected v, eps[, sigma] "
                                         f"or H, h[, sigma]")])
        if key in idx:
            raise DataError(source, [(1, f"column {key!r} appears twice")])
        idx[key] = j
    if {"v", "eps"} <= idx.keys() and not {"H", "h"} & idx.keys():
        return idx
    if {"H", "h"} <= idx.keys() and not {"v", "eps"} & idx.keys():
        return idx
    raise DataError(source, [(1, f"header {','.join(h.strip() for h in header)!r} must name either "
                                 f"v and eps, or H and h (plus an optional sigma)")])


def _number(cell: str | None, name: str):
    if cell is None or cell.strip() == "":
        return None, f"missing {name}"
    try:
        x = float(cell)
    except ValueError:
        return None, f"{name} = {cell.strip()!r} is not a number"
    if not math.isfinite(x):
        return None, f"{name} = {cell.strip()!r} is not finite"
    return x, None


def read_drop_csv(path, *, g: float = STANDARD_GRAVITY) -> DropData:
    """Read ball-drop data from a CSV file (format in the module docstring).

    Raises
    ------
    DataError
        Listing every invalid row by line number: missing or non-numeric cells, ``v <= 0``,
        ``eps`` outside ``[0, 1]``, ``sigma <= 0``, ``H <= 0``, ``h < 0``, ``h > H``.
    """
    g = V.positive("g", g, "m/s^2")
    path = Path(path)
    source = str(path)
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise ValueError(f"data = {source!r} cannot be read: {err.strerror}") from None
    try:
        # "utf-8-sig" drops the byte-order mark that Excel's "CSV UTF-8" writes before the header
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = raw.count(b"\n", 0, err.start) + 1
        col = err.start - (raw.rfind(b"\n", 0, err.start) + 1) + 1
        raise DataError(source, [(line, f"not UTF-8 text (byte 0x{raw[err.start]:02x} at column {col}); "
                                        "save the file as UTF-8 (Excel: 'CSV UTF-8')")]) from None
    if "\x00" in text:
        line = text.count("\n", 0, text.index("\x00")) + 1
        raise DataError(source, [(line, "contains NUL characters (binary or UTF-16 file); save it as UTF-8 CSV")])
    lines = text.splitlines()
    first = next((ln for ln in lines if ln.strip() and not ln.lstrip().startswith("#")), "")
    # Spreadsheets in locales with a decimal comma separate cells by ";" (or a tab)
    delim = next((c for c in (";", "\t") if c in first and "," not in first), ",")
    rows = list(csv.reader(lines, delimiter=delim))
    body = [(n, r) for n, r in enumerate(rows, 1) if r and "".join(r).strip() and not r[0].lstrip().startswith("#")]
    if not body:
        raise DataError(source, [(1, "no header and no data")])
    (hline, header), data = body[0], body[1:]
    idx = _header_map(header, source)
    kind = "v-eps" if "v" in idx else "H-h"
    problems: list[tuple[int, str]] = []
    out_v, out_e, out_s, out_n = [], [], [], []
    for n, r in data:
        why = []
        vals = {}
        if len(r) > len(header):
            why.append(f"{len(r)} cells for {len(header)} columns")
        for key, j in idx.items():
            cell = r[j] if j < len(r) else None
            if cell is not None and delim != ",":
                cell = cell.replace(",", ".")
            x, err = _number(cell, key)
            if err:
                why.append(err)
            vals[key] = x
        if not why:
            if kind == "v-eps":
                if vals["v"] <= 0.0:
                    why.append(f"v = {vals['v']!r} m/s must be > 0")
                if not 0.0 <= vals["eps"] <= 1.0:
                    why.append(f"eps = {vals['eps']!r} outside [0, 1]")
            else:
                H, h = vals["H"], vals["h"]
                if H <= 0.0:
                    why.append(f"H = {H!r} m must be > 0")
                if h < 0.0:
                    why.append(f"h = {h!r} m must be >= 0")
                elif H > 0.0 and h > H:
                    why.append(f"h = {h!r} m > H = {H!r} m (eps > 1)")
            if "sigma" in vals and vals["sigma"] <= 0.0:
                why.append(f"sigma = {vals['sigma']!r} must be > 0")
        if why:
            problems.append((n, ", ".join(why)))
            continue
        if kind == "v-eps":
            out_v.append(vals["v"])
            out_e.append(vals["eps"])
        else:
            out_v.append(math.sqrt(2.0 * g * vals["H"]))
            out_e.append(math.sqrt(vals["h"] / vals["H"]))
        out_s.append(vals.get("sigma"))
        out_n.append(n)
    if problems:
        raise DataError(source, problems)
    if not out_v:
        raise DataError(source, [(hline, "header but no data rows")])
    sigma = np.array(out_s, dtype=float) if "sigma" in idx else None
    return DropData(v=np.array(out_v), eps=np.array(out_e), sigma=sigma, lines=np.array(out_n), kind=kind)


@dataclass(frozen=True)
class FitResult:
    """Weighted least-squares fit of ``D`` (SI units).

    Attributes
    ----------
    D : float
        Best-fit damping constant [Pa s].
    D_low, D_high : float
        Confidence interval of ``D`` [Pa s] (profile likelihood, see the module docstring).
    confidence : float
        Its confidence level.
    A : float
        ``D (1 - nu^2) / E`` [s] (Sec. VI; equals ``0.5 D / E_eff`` of Brilliantov et al. for equal
        materials).
    chi2 : float
        ``S`` at the optimum (weighted sum of squares).
    dof : int
        ``n - 1``.
    weighted : bool
        Whether standard deviations were given.
    residuals : ndarray
        ``eps_i - f(beta_i)``.
    target : str
    d : float
        Diameter of the (equivalent) sphere [m].
    rho_eff : float
        Density used [kg/m^3] (corrected for a tablet).
    v : ndarray
        The data's impact velocities [m/s].
    eps : ndarray
        The data's restitution coefficients [-].
    sigma : ndarray or None
    curve_v, curve_eps : ndarray
        The fitted ``eps(v)`` curve on a log grid spanning the data (for plotting).
    optimum : str
        ``"interior"``; ``"elastic"``: every eps is 1 and ``D = 0`` is the exact best fit;
        ``"upper-edge"``: ``S`` still decreases at the largest ``D`` searched (``D_edge``), so ``D`` is
        only a lower bound (e.g. eps = 0 everywhere, reached only as ``D -> inf``).
    high_at_edge : bool
        ``D_high`` is the search range's edge ``D_edge``, not a root: the interval extends beyond it.
    D_edge : float
        The largest ``D`` searched [Pa s] (``beta = 1e6`` at the largest velocity).
    no_interval : str or None
        Why no interval exists (``D_low`` and ``D_high`` are then ``None``): identical rows, or an
        unweighted fit without scatter.
    eps_input : str
        What the input eps is: ``"eps_rebound"`` (from drop and rebound heights, ``sqrt(h/H)``) or
        ``"eps as given"`` (a ``v, eps`` table; a drop test's ``v_next / v`` is ``eps_rebound``).
    """

    D: float
    D_low: float | None
    D_high: float | None
    confidence: float
    A: float
    chi2: float
    dof: int
    weighted: bool
    residuals: np.ndarray
    target: str
    d: float
    rho_eff: float
    v: np.ndarray
    eps: np.ndarray
    sigma: np.ndarray | None
    curve_v: np.ndarray
    curve_eps: np.ndarray
    optimum: str = "interior"
    high_at_edge: bool = False
    D_edge: float = math.inf
    no_interval: str | None = None
    eps_input: str = "eps as given"

    def notes(self) -> list[str]:
        """Plain sentences: which eps the input is, and where the answer stands against the search range."""
        if self.eps_input == "eps_rebound":
            out = ["input eps = sqrt(h/H) is eps_rebound (speed back at delta = 0 over the impact speed); "
                   "the model neglects gravity, where it equals eps at separation"]
        else:
            out = ["input eps taken as given; the model neglects gravity, where eps at separation and "
                   "eps_rebound (v_next/v of a drop test) coincide"]
        if self.optimum == "elastic":
            out.append("every eps is 1: the best fit is D = 0 (no dissipation), exactly")
        elif self.optimum == "upper-edge":
            out.append(f"the optimum lies on the upper edge of the search range (D = {self.D_edge:.6g} Pa s, "
                       "beta = 1e6 at the largest v): the data ask for at least this much damping; "
                       "D is a lower bound, not a fit")
        if self.high_at_edge:
            out.append(f"the interval's upper end is the search range's edge: D_high >= {self.D_edge:.6g} Pa s")
        if self.no_interval:
            out.append(f"no confidence interval: {self.no_interval}")
        return out

    def to_dict(self) -> dict:
        return {
            "D": self.D, "D_low": self.D_low, "D_high": self.D_high, "confidence": self.confidence,
            "optimum": self.optimum, "high_at_edge": self.high_at_edge, "D_edge": self.D_edge,
            "no_interval": self.no_interval, "notes": self.notes(), "eps_input": self.eps_input,
            "A": self.A, "chi2": self.chi2, "dof": self.dof, "weighted": self.weighted,
            "target": self.target, "d": self.d, "rho_eff": self.rho_eff, "n": int(self.v.size),
            "curve": {"v": self.curve_v.tolist(), "eps": self.curve_eps.tolist()},
        }


def fit_damping(v, eps, sigma=None, *, E: float, nu: float, rho: float, d: float, target: str = "plane",
                tablet_mass: float | None = None, confidence: float = 0.95, criterion: str = "force",
                method: str = "table", curve_points: int = 200) -> FitResult:
    """Fit ``D`` [Pa s] to restitution data ``eps(v)`` (Sec. IV A).

    Parameters
    ----------
    v : array_like
        Impact velocities [m/s].
    eps : array_like
        Measured restitution coefficients [-], in ``[0, 1]``.
    sigma : array_like, optional
        Standard deviations of ``eps`` [-], ``> 0``; weights ``1/sigma^2``.
    E, nu, rho : float
        Young's modulus [Pa], Poisson's ratio [-], density [kg/m^3].
    d : float
        Sphere diameter [m]; for a tablet ``2 R``, twice the curvature radius of its faces.
    target : str
        Table I target type (``plane`` for a ball drop).
    tablet_mass : float, optional
        Tablet mass [kg]: the tablet is treated as a sphere of diameter ``d`` and density
        ``rho m_tablet / m_sphere`` (Sec. IV A).
    confidence : float
        Confidence level of the interval, in ``(0, 1)``.
    method : {"table", "direct"}
        Master-curve lookup (fast) or direct integration.
    """
    v = V.velocities("v", v)
    e = np.asarray(eps, dtype=float)
    if e.shape != v.shape or v.ndim != 1:
        raise ValueError(f"eps has shape {e.shape}; valid: one value per impact velocity, shape {v.shape}")
    if np.any(~np.isfinite(e) | (e < 0) | (e > 1)):
        raise ValueError(f"eps contains {V.num(e[~((e >= 0) & (e <= 1))][0])}; valid range: [0, 1]")
    if sigma is not None:
        s = np.asarray(sigma, dtype=float)
        if s.shape != v.shape or np.any(~np.isfinite(s) | (s <= 0)):
            raise ValueError("sigma must hold one finite value > 0 per impact velocity")
        w = 1.0 / s**2
    else:
        s, w = None, np.ones_like(v)
    n = v.size
    if n < 2:
        raise ValueError(f"v has {n} value(s); valid: at least 2 data points for a fit with an interval")
    conf = V.in_range("confidence", confidence, 0.0, 1.0, lo_open=True, hi_open=True)
    V.choice("target", target, TARGETS)
    rho_eff = V.material("rho", rho)
    if tablet_mass is not None:
        rho_eff = tablet_correction(R=d / 2.0, m_tablet=tablet_mass, rho=rho).rho_eff
    geom = target_geometry(target, E=E, nu=nu, rho=rho_eff, d=d)
    b = np.asarray(_beta(geom, 1.0, v), dtype=float)

    def model(u):
        return eps_of_beta(math.exp(u) * b, criterion=criterion, method=method)

    def S(u):
        r = e - model(u)
        return float(np.sum(w * r * r))

    u_lo = math.log(_BETA_RANGE[0] / b.min())
    u_hi = math.log(_BETA_RANGE[1] / b.max())
    D_edge = math.exp(u_hi)  # the largest D searched: beyond it beta leaves the master table

    def S_of_D(D):
        return float(np.sum(w * (e - eps_of_beta(D * b, criterion=criterion, method=method)) ** 2))

    grid = np.linspace(u_lo, u_hi, 121)
    Sg = np.array([S(u) for u in grid])
    k = int(np.argmin(Sg))
    optimum = "interior"
    if k == 0:
        # Below the grid the master curve continues analytically (eps = 1 - C1 beta as beta -> 0), so
        # S is a smooth function of D down to D = 0 (eps = 1 exactly): a physical value, not a search
        # bound. If every eps_i = 1, S(0) = 0 < S(D) for every D > 0 (eps < 1 whenever beta > 0): the
        # optimum is D = 0 exactly. Otherwise dS/dD(0) = 2 C1 sum w_i (e_i - 1) b_i < 0 and the
        # optimum is a positive D, found on [0, first grid point].
        if np.all(e == 1.0):
            D0, S0, optimum = 0.0, S_of_D(0.0), "elastic"
        else:
            res = minimize_scalar(S_of_D, bounds=(0.0, math.exp(grid[1])), method="bounded",
                                  options={"xatol": 1e-12 * math.exp(grid[1])})
            D0, S0 = float(res.x), float(res.fun)
            if S0 > Sg[0]:
                D0, S0 = math.exp(grid[0]), float(Sg[0])
    else:
        a_, b_ = grid[k - 1], grid[min(k + 1, grid.size - 1)]
        res = minimize_scalar(S, bounds=(a_, b_), method="bounded", options={"xatol": 1e-10})
        u0, S0 = float(res.x), float(res.fun)
        if S0 > Sg[k]:
            u0, S0 = float(grid[k]), float(Sg[k])
        D0 = math.exp(u0)
        if k == grid.size - 1 and u0 >= u_hi - 1e-9:
            optimum = "upper-edge"  # S still falls at the edge: the data ask for more damping

    no_interval = None
    rms = math.sqrt(S0 / n)
    distinct = {(float(x), float(y)) for x, y in zip(v, e)}
    if sigma is None and len(distinct) < 2:
        x, y = next(iter(distinct))
        no_interval = (f"all {n} rows are the same measurement (v = {x:g} m/s, eps = {y:g}): without sigma "
                       "there is no scatter to estimate the variance from; give sigma or distinct rows")
    elif sigma is None and rms <= _MODEL_ACCURACY:
        no_interval = (f"the residuals (rms {rms:.1g}) are below the master curve's accuracy "
                       f"{_MODEL_ACCURACY:g}: without sigma there is no scatter to estimate the variance from; "
                       "give sigma")
    if sigma is not None:
        thr = S0 + float(_chi2.ppf(conf, 1))
    else:
        thr = S0 * (1.0 + float(_fdist.ppf(conf, 1, n - 1)) / (n - 1))

    def bound(direction):
        """(end of the interval [Pa s], whether it is the search range's edge rather than a root)."""
        if no_interval:
            return None, False
        if D0 == 0.0 and direction < 0:
            return 0.0, False
        u = math.log(D0) if D0 > 0.0 else u_lo
        step = 0.01
        while True:
            u_new = u + direction * step
            if direction > 0 and u_new > u_hi:
                if S(u_hi) <= thr:
                    return D_edge, True  # interval open beyond the table's edge
                u_new = u_hi
            if direction < 0 and u_new < u_lo:
                # D = 0 is a physical end: the interval reaches it or has a root in (0, e^u)
                if S_of_D(0.0) <= thr:
                    return 0.0, False
                hi_D = math.exp(u)
                return brentq(lambda x: S_of_D(x) - thr, 0.0, hi_D, xtol=1e-12 * hi_D), False
            if S(u_new) > thr:
                lo_, hi_ = sorted((u, u_new))
                return math.exp(brentq(lambda x: S(x) - thr, lo_, hi_, xtol=1e-10)), False
            u, step = u_new, step * 2.0

    (D_lo, _), (D_hi, hi_edge) = bound(-1), bound(+1)
    cv = np.geomspace(v.min() / 3.0, v.max() * 3.0, int(curve_points))
    ce = eps_of_beta(D0 * np.asarray(_beta(geom, 1.0, cv)), criterion=criterion, method=method)
    return FitResult(
        D=D0, D_low=D_lo, D_high=D_hi, confidence=conf, A=D0 * (1.0 - nu**2) / E, chi2=S0,
        dof=n - 1, weighted=sigma is not None, residuals=e - eps_of_beta(D0 * b, criterion=criterion,
                                                                         method=method),
        target=target, d=float(d), rho_eff=rho_eff, v=v, eps=e, sigma=s, curve_v=cv,
        curve_eps=np.asarray(ce), optimum=optimum, high_at_edge=bool(hi_edge), D_edge=D_edge,
        no_interval=no_interval,
    )


def fit_csv(path, *, E: float, nu: float, rho: float, d: float, target: str = "plane",
            tablet_mass: float | None = None, confidence: float = 0.95, criterion: str = "force",
            method: str = "table", curve_points: int = 200, g: float = STANDARD_GRAVITY) -> FitResult:
    """:func:`read_drop_csv` (``g`` [m/s^2] converts drop heights) then :func:`fit_damping`
    (parameters as there)."""
    data = read_drop_csv(path, g=g)
    r = fit_damping(data.v, data.eps, data.sigma, E=E, nu=nu, rho=rho, d=d, target=target,
                    tablet_mass=tablet_mass, confidence=confidence, criterion=criterion, method=method,
                    curve_points=curve_points)
    return dataclasses.replace(r, eps_input="eps_rebound" if data.kind == "H-h" else "eps as given")
