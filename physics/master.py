"""Cached universal master curves: eps, 1 - eps, tau* and x_max* against the HKK group beta.

Without gravity or cohesion every HKK collision is the one reduced problem of
:mod:`physics.reduced`, so one table per end criterion answers every material, size and target by
rescaling (``tau = T tau*(beta)``, ``delta_max = L x_max*(beta)``). Slider moves cost a lookup.

Tabulated, on a uniform grid in ``u = ln beta`` (100 knots per decade), are the logarithms of
``1 - eps``, ``eps``, ``tau*`` and ``x_max*``: each is smooth in ``u`` and its absolute error is the
relative error of the quantity, so near-elastic collisions keep ``1 - eps`` to full relative
precision and strongly damped ones keep ``eps``. Interpolation is by quintic splines.

Beyond the table the asymptotic forms take over, each matched to the last knot (so the curves are
continuous) and each with a measured error (``tests/physics/test_master.py``):

* ``beta < BETA_MIN = 1e-7``: ``1 - eps = C1 beta (1 + c beta)``, with ``C1`` the closed form of
  :data:`physics.closed_forms.C1_SMALL_DAMPING`; ``tau*`` and ``x_max*`` linear in ``beta`` from
  their elastic values.
* force criterion, ``beta > 1e7``: ``eps = (3/2)^(2/3) beta^(-5/3) (1 + r (beta_hi/beta)^(5/3))``
  (the pressed depth ``(3/(2 beta))^(2/3)`` relaxing at rate ``1/beta``), ``tau* = beta^(-2/3)
  (A ln beta + B)`` with ``A = (10/3)(2/3)^(1/3)``.
* overlap criterion, ``beta > 1e3``: ``eps = C beta^(-5)`` (inertia, elasticity and damping balance
  at ``x ~ beta^-4``, ``t ~ beta``), ``tau* = beta ((10/3) ln beta + B)``.

The table ships in the package as ``physics/data/master_tables.npz`` with a provenance sidecar
``master_tables.json`` (generator command, tolerances, versions, SHA-256), read through
:mod:`physics.data`. It is loaded once per process, verified on load and, if missing or stale,
rebuilt into the user's cache directory with a message and progress on stderr. Rebuild with::

    python -m physics tables --rebuild
"""

from __future__ import annotations

import functools
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import data
from .closed_forms import C1_SMALL_DAMPING, TAU_ELASTIC, X_MAX_ELASTIC

__all__ = ["Table", "lookup", "load", "build", "SPEC", "BETA_MIN", "BETA_MAX", "FORMAT"]

FORMAT = 2
BETA_MIN = 1e-7
BETA_MAX = {"force": 1e7, "overlap": 1e3}
KNOTS_PER_DECADE = 100
RTOL = 1e-13
SPLINE_ORDER = 5
GENERATOR = "python -m physics tables --rebuild"

#: Large-beta constants (force criterion): pressed depth and the logarithmic growth of tau*.
K_FORCE = 1.5 ** (2.0 / 3.0)
A_TAU_FORCE = (10.0 / 3.0) * (2.0 / 3.0) ** (1.0 / 3.0)

_FIELDS = ("ln_ome", "ln_eps", "ln_tau", "ln_xmax")


def _grid(criterion: str) -> np.ndarray:
    lo, hi = math.log10(BETA_MIN), math.log10(BETA_MAX[criterion])
    n = int(round((hi - lo) * KNOTS_PER_DECADE)) + 1
    return np.linspace(lo, hi, n) * math.log(10.0)


def _solve_knot(args):
    from .integrate import solve_reduced

    u, criterion = args
    r = solve_reduced(math.exp(u), criterion=criterion, rtol=RTOL)
    return math.log(r.one_minus_eps), math.log(r.eps), math.log(r.tau), math.log(r.x_max)


def build(path: Path, progress=sys.stderr, *, workers: int | None = None) -> Path:
    """Integrate every knot of both tables and write the table and its provenance sidecar at ``path``.

    About two CPU-minutes, spread over ``workers`` processes (default: every core); the overlap
    criterion is slow near ``beta = 1e3``, where the attractive creep lasts ``~ beta ln beta``.
    Progress goes to ``progress`` (a text stream) from the first second.
    """
    t0 = time.perf_counter()
    jobs = [(u, c) for c in ("force", "overlap") for u in _grid(c)]
    # Expensive knots first, so the pool stays balanced.
    order = sorted(range(len(jobs)), key=lambda i: -(jobs[i][0] if jobs[i][1] == "overlap" else -99))
    solved = data.run_pool(_solve_knot, [jobs[i] for i in order], label="master tables, knots",
                           workers=workers, progress=progress)
    results = [None] * len(jobs)
    for i, r in zip(order, solved):
        results[i] = r
    values = {}
    k = 0
    for c in ("force", "overlap"):
        n = _grid(c).size
        values[c] = np.array(results[k : k + n])
        k += n
    write(values, path, seconds=time.perf_counter() - t0)
    return path


def write(values: dict, path: Path, *, seconds: float | None = None) -> dict:
    """Fit the quintic splines to the knot values and write the asset (piecewise-polynomial form).

    ``values[criterion]`` is an ``(n, 4)`` array of ``ln(1-eps), ln eps, ln tau*, ln x_max*`` at the
    knots of :func:`_grid`. The splines are stored as Taylor coefficients on each knot interval, so
    a lookup is a Horner evaluation in NumPy and loading needs no SciPy.
    """
    arrays = _spline_arrays({c: _grid(c) for c in ("force", "overlap")}, values)
    return data.write(path, arrays, {
        "format": FORMAT,
        "what": "HKK master curves: ln(1-eps), ln eps, ln tau*, ln x_max* vs u = ln beta",
        "paper": "Antypov, Elliott & Hancock, Phys. Rev. E 84, 021303 (2011), Sec. III",
        "generator": GENERATOR,
        "solver": f"scipy.integrate.solve_ivp DOP853, rtol={RTOL}, atol=1e-40, t = s^2 substitution",
        "beta_min": BETA_MIN,
        "beta_max": BETA_MAX,
        "knots_per_decade": KNOTS_PER_DECADE,
        "spline_order": SPLINE_ORDER,
        "seconds": None if seconds is None else round(seconds, 1),
    })


def _spline_arrays(grids: dict, values: dict) -> dict:
    """Knot values and the quintic splines' Taylor coefficients per interval, per criterion."""
    from scipy.interpolate import make_interp_spline

    arrays = {}
    for c, u in grids.items():
        vals = values[c]
        arrays[f"{c}_u"] = u
        for j, f in enumerate(_FIELDS):
            arrays[f"{c}_{f}"] = vals[:, j]
            spl = make_interp_spline(u, vals[:, j], k=SPLINE_ORDER)
            coef = np.empty((SPLINE_ORDER + 1, u.size - 1))
            fact = 1.0
            for kk in range(SPLINE_ORDER + 1):
                if kk:
                    fact *= kk
                coef[kk] = spl.derivative(kk)(u[:-1]) / fact if kk else spl(u[:-1])
            arrays[f"{c}_{f}_poly"] = coef
    return arrays


@dataclass(frozen=True)
class _Curve:
    criterion: str
    u_lo: float
    u_hi: float
    splines: dict
    edge_lo: dict
    edge_hi: dict


def _interior(cv: _Curve, beta, name: str):
    """Validate ``beta`` and fill the tabulated interval of a curve: returns ``(b, (eps, 1 - eps, tau*,
    x_max*), below, above)``, the last two masks of the groups each table's own asymptotes answer."""
    b = np.asarray(beta, dtype=float)
    if np.any(~np.isfinite(b) | (b < 0.0)):
        raise ValueError(f"{name} contains {float(b[~np.isfinite(b) | (b < 0)].flat[0])!r}; valid range: "
                         f"0 <= {name} < inf")
    out = tuple(np.empty_like(b) for _ in range(4))
    with np.errstate(divide="ignore"):
        u = np.log(b)
    lo = u < cv.u_lo
    hi = u > cv.u_hi
    mid = ~(lo | hi)
    if np.any(mid):
        um = u[mid]
        for a, key in zip(out, ("ln_eps", "ln_ome", "ln_tau", "ln_xmax")):
            a[mid] = np.exp(cv.splines[key](um))
    return b, out, lo, hi


@dataclass(frozen=True)
class Table:
    """The loaded master curves of both criteria, with their provenance and where they were read."""

    curves: dict
    meta: dict
    source: str = ""

    def lookup(self, beta, criterion: str = "force"):
        """``(eps, one_minus_eps, tau*, x_max*)`` arrays at ``beta`` (any shape, ``beta >= 0``)."""
        cv = self.curves[criterion]
        b, (eps, ome, tau, xm), lo, hi = _interior(cv, beta, "beta")
        if np.any(lo):
            bl = b[lo]
            e = cv.edge_lo
            ome[lo] = C1_SMALL_DAMPING * bl * (1.0 + e["c2"] * bl)
            eps[lo] = 1.0 - ome[lo]
            tau[lo] = TAU_ELASTIC + e["dtau"] * bl
            xm[lo] = X_MAX_ELASTIC + e["dx"] * bl
        if np.any(hi):
            bh = b[hi]
            e = cv.edge_hi
            ratio = (e["beta"] / bh) ** (5.0 / 3.0)
            if criterion == "force":
                eps[hi] = K_FORCE * bh ** (-5.0 / 3.0) * (1.0 + e["r_eps"] * ratio)
                tau[hi] = bh ** (-2.0 / 3.0) * (A_TAU_FORCE * np.log(bh) + e["B"])
            else:
                eps[hi] = e["C"] * bh**-5.0
                tau[hi] = bh * ((10.0 / 3.0) * np.log(bh) + e["B"])
            ome[hi] = 1.0 - eps[hi]
            if criterion == "force":
                xm[hi] = K_FORCE * bh ** (-2.0 / 3.0) * (1.0 + e["r_x"] * ratio)
            else:  # x_max is reached before either end criterion acts: the force table holds it
                xm[hi] = self.lookup(bh, "force")[3]
        return eps, ome, tau, xm


class _Poly:
    """A piecewise quintic on a uniform grid, stored as Taylor coefficients per interval."""

    def __init__(self, u: np.ndarray, coef: np.ndarray):
        self.u0 = float(u[0])
        self.h = float(u[1] - u[0])
        self.n = coef.shape[1]
        self.coef = coef

    def __call__(self, x: np.ndarray) -> np.ndarray:
        i = np.clip(np.floor((x - self.u0) / self.h).astype(np.intp), 0, self.n - 1)
        dx = x - (self.u0 + i * self.h)
        c = self.coef
        out = c[-1, i]
        for k in range(c.shape[0] - 2, -1, -1):
            out = out * dx + c[k, i]
        return out


def _make_curve(criterion: str, data) -> _Curve:
    u = data[f"{criterion}_u"]
    spl = {f: _Poly(u, data[f"{criterion}_{f}_poly"]) for f in _FIELDS}
    b_lo, b_hi = math.exp(u[0]), math.exp(u[-1])
    first = {f: float(data[f"{criterion}_{f}"][0]) for f in _FIELDS}
    last = {f: float(data[f"{criterion}_{f}"][-1]) for f in _FIELDS}
    ome_lo = math.exp(first["ln_ome"])
    edge_lo = {
        "c2": (ome_lo / (C1_SMALL_DAMPING * b_lo) - 1.0) / b_lo,
        "dtau": (math.exp(first["ln_tau"]) - TAU_ELASTIC) / b_lo,
        "dx": (math.exp(first["ln_xmax"]) - X_MAX_ELASTIC) / b_lo,
    }
    eps_hi, tau_hi, x_hi = (math.exp(last[f]) for f in ("ln_eps", "ln_tau", "ln_xmax"))
    edge_hi = {"beta": b_hi, "r_x": x_hi * b_hi ** (2.0 / 3.0) / K_FORCE - 1.0}
    if criterion == "force":
        edge_hi["r_eps"] = eps_hi * b_hi ** (5.0 / 3.0) / K_FORCE - 1.0
        edge_hi["B"] = tau_hi * b_hi ** (2.0 / 3.0) - A_TAU_FORCE * math.log(b_hi)
    else:
        edge_hi["C"] = eps_hi * b_hi**5
        edge_hi["B"] = tau_hi / b_hi - (10.0 / 3.0) * math.log(b_hi)
    return _Curve(criterion, float(u[0]), float(u[-1]), spl, edge_lo, edge_hi)


StaleTableError = data.StaleDataError

_COLUMNS = tuple(f"{c}_{f}" for c in ("force", "overlap")
                 for f in ("u",) + _FIELDS + tuple(x + "_poly" for x in _FIELDS))

#: The data file: verified against the format and the grid, built by :func:`build`.
SPEC = data.Spec(name="master_tables", expect={"format": FORMAT, "knots_per_decade": KNOTS_PER_DECADE,
                                               "beta_max": BETA_MAX},
                 columns=_COLUMNS, build=build, what="the master tables", cpu_seconds=140.0)


def load(directory=None, *, rebuild: bool = True) -> Table:
    """Read and verify the master tables.

    ``directory=None`` looks where :func:`physics.data.load` looks (shipped, then cached) and
    rebuilds into the cache if ``rebuild``; a ``directory`` reads only that directory.
    """
    got = data.read(SPEC, Path(directory)) if directory is not None else data.load(SPEC, rebuild=rebuild)
    curves = {c: _make_curve(c, got.arrays) for c in ("force", "overlap")}
    return Table(curves=curves, meta=got.meta, source=got.source)


@functools.lru_cache(maxsize=1)
def table() -> Table:
    """The process-wide table, loaded on first use."""
    return load()


def lookup(beta, criterion: str = "force", *, form: str = "sqrt"):
    """``(eps, one_minus_eps, tau*, x_max*)`` at the group ``beta`` of reduced form ``form``
    (:data:`physics.laws.FORMS`; default HKK's) from the process-wide table of that form.

    Beyond a generic form's table the groups are integrated directly (:func:`FormTable.lookup`).
    """
    from . import _validate as V
    from . import laws

    V.choice("criterion", criterion, ("force", "overlap"))
    V.choice("form", form, laws.FORMS)
    name = laws.FORMS[form].table
    if name is None:
        raise ValueError(f"form = {form!r} has no master table; valid: "
                         f"{', '.join(k for k, f in laws.FORMS.items() if f.table)}")
    if name == SPEC.name:
        return table().lookup(beta, criterion)
    return form_table(form).lookup(beta, criterion)


# ------------------------------------------------------------------ the other reduced forms
#
# A form of :mod:`physics.laws` with a ``table`` gets the same grid (100 knots per decade in
# ``ln b``, quintic splines of the logarithms) from ``BETA_MIN`` to its ``table_max``. Below the table
# the small-damping limit ``1 - eps = C1(alpha) b (1 + c b^p)`` takes over (``p`` from
# :meth:`physics.laws.ReducedForm.small_damping_exponent`) (``C1`` in closed form:
# :attr:`physics.laws.ReducedForm.small_damping`); above it each group is integrated directly
# (DOP853, rtol 1e-13, bounded by the integrator), so no asymptote is assumed where none is derived.


def _form(form_or_table: str):
    from . import laws

    for f in laws.FORMS.values():
        if form_or_table in (f.name, f.table):
            return f
    raise ValueError(f"table = {form_or_table!r} is not a reduced form's table; valid: "
                     f"{', '.join(f.table for f in laws.FORMS.values() if f.table)}")


def _form_grid(form, criterion: str) -> np.ndarray:
    lo, hi = math.log10(BETA_MIN), math.log10(form.group_max(criterion))
    n = int(round((hi - lo) * KNOTS_PER_DECADE)) + 1
    return np.linspace(lo, hi, n) * math.log(10.0)


def _solve_form_knot(args):
    from .integrate import solve_reduced

    u, criterion, form = args
    r = solve_reduced(math.exp(u), form=form, criterion=criterion, rtol=RTOL)
    return math.log(r.one_minus_eps), math.log(r.eps), math.log(r.tau), math.log(r.x_max)


def build_form(form_name: str, path: Path, progress=sys.stderr, *, workers: int | None = None) -> Path:
    """Integrate every knot of ``form_name``'s tables and write them, with provenance, at ``path``."""
    t0 = time.perf_counter()
    form = _form(form_name)
    grids = {c: _form_grid(form, c) for c in ("force", "overlap")}
    jobs = [(u, c, form.name) for c in grids for u in grids[c]]
    solved = data.run_pool(_solve_form_knot, jobs, label=f"{form.table}, knots", workers=workers,
                           progress=progress)
    values, k = {}, 0
    for c, u in grids.items():
        values[c] = np.array(solved[k: k + u.size])
        k += u.size
    return write_form(form, values, path, seconds=time.perf_counter() - t0)


def write_form(form, values: dict, path: Path, *, seconds: float | None = None) -> Path:
    """Write a generic form's table (the layout of :func:`write`)."""
    arrays = _spline_arrays({c: _form_grid(form, c) for c in ("force", "overlap")}, values)
    data.write(path, arrays, {
        "format": FORMAT,
        "what": f"master curves of x'' = -x^(3/2) - b x^{form.alpha:g} x': ln(1-eps), ln eps, ln tau*, "
                "ln x_max* vs u = ln b",
        "form": form.name,
        "alpha": form.alpha,
        "generator": GENERATOR,
        "solver": f"scipy.integrate.solve_ivp DOP853, rtol={RTOL}, atol=1e-40, t = s^{form.m} substitution",
        "beta_min": BETA_MIN,
        "beta_max": dict(form.table_max),
        "knots_per_decade": KNOTS_PER_DECADE,
        "spline_order": SPLINE_ORDER,
        "seconds": None if seconds is None else round(seconds, 1),
    })
    return path


@functools.lru_cache(maxsize=None)
def form_spec(name: str) -> data.Spec:
    """The :class:`physics.data.Spec` of the master table called ``name`` (a form's ``table``)."""
    form = _form(name)
    return data.Spec(
        name=form.table, expect={"format": FORMAT, "knots_per_decade": KNOTS_PER_DECADE, "form": form.name,
                                 "alpha": form.alpha, "beta_max": dict(form.table_max)},
        columns=_COLUMNS, build=functools.partial(build_form, form.name),
        what=f"the master tables of the {form.name} form", cpu_seconds=60.0)


@dataclass(frozen=True)
class FormTable:
    """The loaded master curves of a generic reduced form (see above)."""

    form: object
    curves: dict
    meta: dict
    source: str = ""

    def lookup(self, beta, criterion: str = "force"):
        """``(eps, one_minus_eps, tau*, x_max*)`` arrays at the groups ``beta`` (``>= 0``)."""
        from .integrate import solve_reduced

        cv = self.curves[criterion]
        b, (eps, ome, tau, xm), lo, hi = _interior(cv, beta, "group")
        if np.any(lo):
            bl = b[lo]
            e = cv.edge_lo
            ome[lo] = self.form.small_damping * bl * (1.0 + e["c2"] * bl ** e["p"])
            eps[lo] = 1.0 - ome[lo]
            tau[lo] = TAU_ELASTIC + e["dtau"] * bl ** e["p"]  # the end moves as the cut does
            xm[lo] = X_MAX_ELASTIC + e["dx"] * bl
        if np.any(hi):
            idx = np.flatnonzero(hi.ravel())
            for i in idx:
                r = solve_reduced(float(b.flat[i]), form=self.form.name, criterion=criterion, rtol=RTOL)
                eps.flat[i], ome.flat[i], tau.flat[i], xm.flat[i] = r.eps, r.one_minus_eps, r.tau, r.x_max
        return eps, ome, tau, xm


def load_form(form_name: str, directory=None, *, rebuild: bool = True) -> FormTable:
    """Read and verify a generic form's table (where :func:`load` looks)."""
    form = _form(form_name)
    sp = form_spec(form.table)
    got = data.read(sp, Path(directory)) if directory is not None else data.load(sp, rebuild=rebuild)
    curves = {}
    for c in ("force", "overlap"):
        arr = got.arrays
        uu = arr[f"{c}_u"]
        spl = {f: _Poly(uu, arr[f"{c}_{f}_poly"]) for f in _FIELDS}
        b_lo = math.exp(uu[0])
        first = {f: float(arr[f"{c}_{f}"][0]) for f in _FIELDS}
        p = form.small_damping_exponent(c)
        edge_lo = {
            "p": p,
            "c2": (math.exp(first["ln_ome"]) / (form.small_damping * b_lo) - 1.0) / b_lo**p,
            "dtau": (math.exp(first["ln_tau"]) - TAU_ELASTIC) / b_lo**p,
            "dx": (math.exp(first["ln_xmax"]) - X_MAX_ELASTIC) / b_lo,
        }
        curves[c] = _Curve(c, float(uu[0]), float(uu[-1]), spl, edge_lo, {})
    return FormTable(form=form, curves=curves, meta=got.meta, source=got.source)


@functools.lru_cache(maxsize=None)
def form_table(form_name: str) -> FormTable:
    """The process-wide table of a generic form, loaded on first use."""
    return load_form(form_name)


def sample(criterion: str = "force", per_decade: int = 20, beta_range=(1e-7, None)):
    """A dense sample ``(beta, eps, tau*, x_max*)`` of the master curve, for embedding in a page."""
    lo = beta_range[0]
    hi = beta_range[1] or BETA_MAX[criterion]
    n = int(round(math.log10(hi / lo) * per_decade)) + 1
    b = np.logspace(math.log10(lo), math.log10(hi), n)
    eps, _, tau, xm = lookup(b, criterion)
    return b, eps, tau, xm
