"""Time-step advice for DEM users: the largest fixed leap-frog step that keeps ``eps`` accurate.

A DEM code integrates every contact with one fixed step ``dt``. For a material, a range of sphere
diameters, a Table I target type and a range of impact velocities, :func:`advise_step` returns the
largest ``dt`` [s] for which the paper's velocity-Verlet (leap-frog) scheme,
:func:`physics.integrate.solve_fixed_step`, gives ``eps`` within a relative error ``tol`` of the exact
value everywhere in the ranges.

Why a one-dimensional search suffices
-------------------------------------
Without gravity or cohesion the reduced problem depends on ``beta = c k^(-3/5) v^(1/5)`` alone
(:mod:`physics.reduced`), and the fixed-step error depends on ``beta`` and on the reduced step
``dt / T``, with ``T = k^(-2/5) v^(-1/5)``. The product

.. math:: T\\,\\beta = \\frac{c}{k} = \\frac{D\\sqrt{r_\\mathrm{eff}}/m_\\mathrm{eff}}
          {4E_\\mathrm{eff}\\sqrt{r_\\mathrm{eff}}/(3m_\\mathrm{eff})} = \\frac{3D}{4E_\\mathrm{eff}}

does not depend on size, velocity or mass, so for ``D > 0`` the physical step allowed at ``beta`` is
``dt(beta) = (3D/(4 E_eff)) h(beta)/beta`` with ``h`` the allowed reduced step: a function of
``beta`` only. ``beta ~ d^(-1) v^(1/5)`` is monotone in both, so the ranges map to one interval
``[beta(d_max, v_min), beta(d_min, v_max)]`` and the advice is the minimum of ``dt(beta)`` over it
(found on a grid with ``per_decade`` points per decade, endpoints included). For ``D = 0``
(``beta = 0``, elastic) the allowed reduced step is one number and ``T`` is smallest at
``(d_min, v_max)``.

The allowed reduced step at one ``beta``
----------------------------------------
The fixed-step error is not monotone in ``dt``: near the elastic limit it oscillates by orders of
magnitude with the phase of the last step against the end of contact (measured in
``tests/benchmarks/results/work_precision.md``). Steps are therefore taken from a ladder
``dt_j = tau*(beta) / n_j``, ``n_j = 2^(2 + j/8)`` steps per collision, and a step is accepted only if
it *and every ladder step down to half of it* (nine runs) are within ``tol``. The advised step is then
checked again at every grid ``beta`` and reduced by ``2^(1/8)`` until all pass. The result reports
its measured conservatism: the factor by which the step can grow before the error exceeds ``tol``
at the worst ``beta`` (at most ``2`` by construction unless the error oscillates; tested).

Exact ``eps`` comes from the master tables (:func:`physics.master.lookup`, accuracy ~1e-10), which
bounds ``tol`` below at 1e-7. Every advice has a cost bound known before it starts: at most
``2^18`` steps per collision and :data:`ADVICE_MAX_STEPS` steps in all; a ``tol`` that needs more
(small ``tol`` over wide ranges) is refused with a ``ValueError`` that says which bound was hit.

Caveat: a DEM contact starts at an arbitrary phase of the step, not on a step as here; the error
envelope is the same, the oscillation is phase-averaged.

Schemes (:data:`SCHEMES`): ``leapfrog`` is the paper's (above); ``velocity-verlet`` is LAMMPS's
(:mod:`physics.verlet`: explicit damping with the half-step velocity, contact ending at a step), whose
error is first order in the step and is taken as the worst over the start phases
:data:`physics.verlet.PHASES` (each run costs one step count per phase in the cost bound).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _validate as V
from .geometry import TARGETS, target_geometry
from .reduced import CRITERIA, beta as _beta, time_scale

__all__ = ["StepAdvice", "advise_step", "allowed_reduced_step", "fixed_step_error", "TOL_RANGE", "SCHEMES"]

#: Fixed-step schemes the advice can be for: the paper's leap-frog or LAMMPS's velocity Verlet.
SCHEMES = ("leapfrog", "velocity-verlet")

#: Valid relative tolerances on eps: below 1e-7 the master tables' own accuracy (~1e-10 for the
#: overlap criterion) and the fixed-step cost (~1e6 steps per collision) make advice meaningless.
TOL_RANGE = (1e-7, 0.1)
#: The overlap criterion's collisions last ``tau* ~ beta ln beta`` and its fixed-step scheme is only
#: stable for a reduced step below ~1: beyond this beta the advice would need > 1e7 steps.
OVERLAP_BETA_MAX = 1e3
_LADDER_BASE = 2.0
_LADDER_PER_OCTAVE = 8
_J_MAX = 8 * 16  # n up to 2^18 steps per collision (~0.3 s per run)
#: Cost bound of one advice, known before it starts: leap-frog steps over all runs (0.5-1.2 us each
#: in Python on an idle 2-core machine, so 2-5 s at most; several times that under heavy load). Beyond it the advice is refused with
#: the reason. Measured for MCC, D = 12000 Pa s, d 0.1-10 mm, v 0.1-10 m/s (16 beta): tol = 1e-4
#: takes 2.5e6 steps, 1e-5 1.2e7 and 1e-6 5.2e7 (both refused: narrower ranges reach them); one
#: beta reaches 1e-6 with ~1e6.
ADVICE_MAX_STEPS = 4_000_000
_WINDOW = _LADDER_PER_OCTAVE  # accept a step only if the finer steps down to half of it pass


@dataclass(frozen=True)
class StepAdvice:
    """The largest fixed leap-frog step for a material, size, target and velocity range.

    Attributes
    ----------
    dt : float
        Advised time step [s].
    steps_per_collision : float
        ``tau_min / dt``: steps in the shortest collision of the ranges [-].
    steps_per_elastic_collision : float
        ``TAU_ELASTIC T / dt`` at the worst ``beta``: the paper's ``N`` [-].
    tau_min : float
        Shortest collision time in the ranges [s] (end by ``criterion``).
    worst_beta : float
        The ``beta`` at which the step is limited [-].
    beta_min, beta_max : float
        The interval of ``beta`` spanned by the ranges [-].
    max_error : float
        Largest relative error of ``eps`` measured at ``dt`` over the ``beta`` grid [-] (``<= tol``).
    conservatism : float
        ``dt * conservatism`` gives an error above ``tol`` at ``worst_beta`` [-]; ``inf`` if no step up
        to ``4 dt`` does.
    tol : float
        Requested bound on ``|eps_dt / eps - 1|`` [-].
    target, criterion : str
    betas_checked : int
        Number of grid points in ``[beta_min, beta_max]``.
    scheme : str
        The integrator the advice is for (:data:`SCHEMES`).
    """

    dt: float
    steps_per_collision: float
    steps_per_elastic_collision: float
    tau_min: float
    worst_beta: float
    beta_min: float
    beta_max: float
    max_error: float
    conservatism: float
    tol: float
    target: str
    criterion: str
    betas_checked: int
    scheme: str = "leapfrog"

    def as_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _exact(beta: float, criterion: str) -> tuple[float, float]:
    """(eps, tau*) at ``beta`` from the master tables (``beta = 0``: 1 and the elastic time)."""
    from . import master
    from .closed_forms import TAU_ELASTIC

    if beta == 0.0:
        return 1.0, TAU_ELASTIC
    eps, _, tau, _ = master.lookup(beta, criterion)
    return float(eps), float(tau)


class _Budget:
    """Steps left for one advice; running out raises the refusal that names ``tol``."""

    def __init__(self, steps: int, tol: float):
        self.left = steps
        self.tol = tol

    def spend(self, steps: int, beta: float) -> None:
        self.left -= steps
        if self.left < 0:
            raise ValueError(
                f"tol = {self.tol:g} is out of reach within the cost bound: the advice needs more than "
                f"{ADVICE_MAX_STEPS:g} fixed steps (reached at beta = {beta:.3g}); valid: a larger tol "
                "or narrower d and v ranges (fewer beta to check)")


def fixed_step_error(beta: float, dt: float, criterion: str = "force", *, scheme: str = "leapfrog",
                     _budget: _Budget | None = None) -> float:
    """``|eps_dt / eps - 1|`` of the fixed-step scheme at reduced step ``dt`` (unit ``T``) [-].

    For ``scheme="velocity-verlet"`` the worst over the start phases (:mod:`physics.verlet`).
    """
    from .integrate import solve_fixed_step

    V.choice("scheme", scheme, SCHEMES)
    eps, tau = _exact(beta, criterion)
    if scheme == "velocity-verlet":
        from .verlet import PHASES, velocity_verlet_error

        if _budget is not None:
            _budget.spend(len(PHASES) * (int(tau / dt) + 2), beta)
        return velocity_verlet_error(beta, dt, eps, criterion=criterion)
    if _budget is not None:
        _budget.spend(int(tau / dt) + 1, beta)
    try:
        r = solve_fixed_step(beta, dt=dt, criterion=criterion)
    except RuntimeError:
        return math.inf
    e = abs(r.eps / eps - 1.0)
    return e if math.isfinite(e) else math.inf


#: Errors of ladder steps already run, ``(beta, criterion, j) -> error`` (cleared when full).
_ERR_CACHE: dict = {}
_ERR_CACHE_MAX = 4096


def _err_j(beta: float, criterion: str, j: int, budget: _Budget | None = None, scheme: str = "leapfrog") -> float:
    key = (beta, criterion, j, scheme)
    if key not in _ERR_CACHE:
        if budget is not None:
            budget.spend((len(_phases()) if scheme == "velocity-verlet" else 1) * (int(_n(j)) + 1), beta)
        if len(_ERR_CACHE) >= _ERR_CACHE_MAX:
            _ERR_CACHE.clear()
        _, tau = _exact(beta, criterion)
        _ERR_CACHE[key] = fixed_step_error(beta, tau / _n(j), criterion, scheme=scheme)
    return _ERR_CACHE[key]


def _phases():
    from .verlet import PHASES

    return PHASES


def _n(j: int) -> float:
    return _LADDER_BASE ** (2.0 + j / _LADDER_PER_OCTAVE)


def allowed_reduced_step(beta: float, tol: float, criterion: str = "force", *, scheme: str = "leapfrog",
                         _budget: _Budget | None = None) -> float:
    """Largest ladder step (reduced, unit ``T``) whose window of finer steps keeps eps within ``tol``.

    Raises ``ValueError`` naming ``tol`` if even ``2^18`` steps per collision do not reach it.
    """
    V.choice("scheme", scheme, SCHEMES)
    ok = lambda j: _err_j(beta, criterion, j, _budget, scheme) <= tol  # noqa: E731
    if scheme == "velocity-verlet":
        return _allowed_first_order(beta, tol, criterion, ok, _budget)
    # Coarse search by octaves for a passing pair (j, j + 8).
    j = 0
    while not (ok(j) and ok(j + _WINDOW)):
        j += _WINDOW
        if j + _WINDOW > _J_MAX:
            best = min(e for (b, c, _, s), e in _ERR_CACHE.items() if b == beta and c == criterion and s == scheme)
            raise ValueError(f"tol = {tol:g} is out of reach: at beta = {beta:.3g} the {scheme}'s eps error is "
                             f"still {best:.2g} with {_n(_J_MAX):.3g} steps per collision; valid: tol >= "
                             f"{2.0 * best:.2g} here")
    # Fill the window above j, then walk to coarser steps while they pass.
    while not all(ok(i) for i in range(j, j + _WINDOW + 1)):
        j += 1
    while j > 0 and ok(j - 1):
        j -= 1
    _, tau = _exact(beta, criterion)
    return tau / _n(j)


def _allowed_first_order(beta, tol, criterion, ok, budget) -> float:
    """The ladder search for a first-order scheme whose worst-phase error is smooth in the step.

    The error of LAMMPS's velocity Verlet is ``~ C(beta) h`` and, as a maximum over start phases,
    does not oscillate: one run at 16 steps per collision predicts the ladder step for ``tol``, a walk
    of single ladder steps settles it, and the step half as large is checked too (the window of the
    leap-frog search, cut to its end points).
    """
    j0 = 2 * _LADDER_PER_OCTAVE  # 16 steps per collision
    e0 = _err_j(beta, criterion, j0, budget, "velocity-verlet")
    if math.isfinite(e0) and e0 > 0.0:
        j = max(0, j0 + int(math.floor(_LADDER_PER_OCTAVE * math.log2(e0 / tol))))
    else:
        j = j0
    while not (ok(j) and ok(j + _WINDOW)):
        j += 1
        if j + _WINDOW > _J_MAX:
            best = min(e for (b, c, _, s), e in _ERR_CACHE.items()
                       if b == beta and c == criterion and s == "velocity-verlet")
            raise ValueError(f"tol = {tol:g} is out of reach: at beta = {beta:.3g} the velocity-verlet's eps "
                             f"error is still {best:.2g} with {_n(_J_MAX):.3g} steps per collision; valid: "
                             f"tol >= {2.0 * best:.2g} here")
    while j > 0 and ok(j - 1) and ok(j - 1 + _WINDOW):
        j -= 1
    _, tau = _exact(beta, criterion)
    return tau / _n(j)


def _grid(lo: float, hi: float, per_decade: int) -> np.ndarray:
    if lo == hi:
        return np.array([lo])
    k = max(2, int(math.ceil(math.log10(hi / lo) * per_decade)) + 1)
    g = np.logspace(math.log10(lo), math.log10(hi), k)
    g[0], g[-1] = lo, hi
    return g


def advise_step(
    *,
    E: float,
    nu: float,
    rho: float,
    D: float,
    d_min: float,
    d_max: float,
    v_min: float,
    v_max: float,
    target: str = "plane",
    tol: float = 1e-3,
    criterion: str = "force",
    per_decade: int = 6,
    scheme: str = "leapfrog",
) -> StepAdvice:
    """The largest fixed leap-frog step [s] keeping ``eps`` within ``tol`` over the given ranges.

    Parameters
    ----------
    E : float
        Young's modulus [Pa].
    nu : float
        Poisson's ratio [-], ``0 <= nu < 0.5``.
    rho : float
        Density [kg/m^3].
    D : float
        Damping constant of eq. 5 [Pa s], ``D >= 0``.
    d_min, d_max : float
        Range of sphere diameters [m], ``0 < d_min <= d_max``.
    v_min, v_max : float
        Range of impact velocities [m/s], ``0 < v_min <= v_max``.
    target : str
        Table I collision type (:data:`physics.geometry.TARGETS`).
    tol : float
        Bound on the relative error ``|eps_dt / eps - 1|`` [-], in :data:`TOL_RANGE`.
    criterion : {"force", "overlap"}
        End of contact (Sec. III C) used by both the scheme and the exact value.
    per_decade : int
        Grid points per decade of ``beta`` (endpoints always included).
    scheme : {"leapfrog", "velocity-verlet"}
        The DEM code's integrator: the paper's leap-frog or LAMMPS's velocity Verlet.

    Returns
    -------
    StepAdvice
    """
    E = V.material("E", E)
    nu = V.poisson("nu", nu)
    rho = V.material("rho", rho)
    D = V.material("D", D)
    d_min = V.material("d_min", d_min, "d")
    d_max = V.material("d_max", d_max, "d")
    if d_max < d_min:
        raise ValueError(f"d_max = {d_max!r} m is out of range; valid range: d_min = {d_min!r} <= d_max < inf m")
    v_min = V.positive("v_min", v_min, "m/s")
    v_max = V.positive("v_max", v_max, "m/s")
    if v_max < v_min:
        raise ValueError(f"v_max = {v_max!r} m/s is out of range; valid range: v_min = {v_min!r} <= v_max < inf m/s")
    V.choice("target", target, TARGETS)
    tol = V.in_range("tol", tol, *TOL_RANGE)
    V.choice("criterion", criterion, CRITERIA)
    V.choice("scheme", scheme, SCHEMES)
    if not (isinstance(per_decade, (int, np.integer)) and 1 <= per_decade <= 50):
        raise ValueError(f"per_decade = {per_decade!r} is out of range; valid range: integers in [1, 50]")

    g_small = target_geometry(target, E=E, nu=nu, rho=rho, d=d_min)
    g_large = target_geometry(target, E=E, nu=nu, rho=rho, d=d_max)
    corners = [(g, v) for g in (g_small, g_large) for v in (v_min, v_max)]
    betas_c = [float(_beta(g, D, v)) for g, v in corners]
    b_lo, b_hi = min(betas_c), max(betas_c)
    if criterion == "overlap" and b_hi > OVERLAP_BETA_MAX:
        raise ValueError(
            f"beta up to {b_hi:.3g} with criterion = 'overlap' is out of range; valid range: beta <= "
            f"{OVERLAP_BETA_MAX:g} (the overlap criterion's attractive creep lasts ~beta ln beta collision "
            "times and needs > 1e7 fixed steps); use criterion = 'force' or smaller D, larger d, smaller v"
        )

    E_eff = g_small.E_eff
    if D > 0.0:
        grid = _grid(b_lo, b_hi, int(per_decade))
        T = 3.0 * D / (4.0 * E_eff) / grid  # T beta = 3 D / (4 E_eff), independent of d and v
    else:
        grid = np.array([0.0])
        T = np.array([min(float(time_scale(g, v)) for g, v in corners)])

    budget = _Budget(ADVICE_MAX_STEPS, tol)
    h = np.array([allowed_reduced_step(float(b), tol, criterion, scheme=scheme, _budget=budget) for b in grid])
    dt_each = T * h
    k = int(np.argmin(dt_each))
    dt = float(dt_each[k])

    def errors(step):
        return np.array([fixed_step_error(float(b), step / t, criterion, scheme=scheme, _budget=budget)
                         for b, t in zip(grid, T)])

    err = errors(dt)
    for _ in range(16):
        if np.all(err <= tol):
            break
        dt /= 2.0 ** (1.0 / _LADDER_PER_OCTAVE)
        err = errors(dt)
    else:  # pragma: no cover - would need an error that grows as the step shrinks
        raise RuntimeError("could not verify the advised step at every beta of the grid")
    worst_b, worst_T = float(grid[k]), float(T[k])

    conserv = math.inf
    for i in range(1, 2 * _LADDER_PER_OCTAVE + 1):
        f = 2.0 ** (i / _LADDER_PER_OCTAVE)
        if fixed_step_error(worst_b, dt * f / worst_T, criterion, scheme=scheme, _budget=budget) > tol:
            conserv = f
            break

    taus = np.array([_exact(float(b), criterion)[1] for b in grid]) * T
    from .closed_forms import TAU_ELASTIC

    return StepAdvice(
        dt=dt, steps_per_collision=float(taus.min() / dt),
        steps_per_elastic_collision=float(TAU_ELASTIC * worst_T / dt), tau_min=float(taus.min()),
        worst_beta=worst_b, beta_min=b_lo, beta_max=b_hi, max_error=float(err.max()),
        conservatism=float(conserv), tol=tol, target=target, criterion=criterion,
        betas_checked=int(grid.size), scheme=scheme,
    )
