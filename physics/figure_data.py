"""The numbers behind the paper's Figs. 1-6, as arrays (the explorer draws them: ``explorer figures``).

One pure function per figure, each returning a frozen dataclass of arrays in SI units (reduced
units for Fig. 1). Nothing here draws. Damping: Figs. 1-3 are shapes of the universal master
curves and use the printed ``D = 12000 Pa s``; Figs. 4-5 show the curves with ``D = 12000 pi``
(the damping that reproduces the paper's numbers, see :mod:`physics.reproduce`) and, for
comparison, those with the printed ``D``; Fig. 6 uses the printed ``D``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .reproduce import D_EQ9, MCC, PAPER_D, TABLET_MASS, TABLET_R, V_DROP

__all__ = ["Fig1Data", "Fig23Data", "Fig3Extra", "Fig4Curve", "Fig4Data", "Fig5Data", "Fig6Data", "fig1_data",
           "fig23_data", "fig3_extra", "fig4_data", "fig5_data", "fig6_data", "FREE_SPHERE_D", "FIG4_POINTS",
           "FIG5_STAR", "FIG6_DIAMETERS"]

#: Diameter [m] of the two free MCC spheres of Figs. 2-3.
FREE_SPHERE_D = 1e-4
#: Fig. 4's printed values at 4.43 m/s: sphere on a plane, two free spheres.
FIG4_POINTS = (0.612, 0.574)
#: Fig. 5a's single rebound of the 0.1 mm sphere dropped from 1 cm: (v [m/s], eps).
FIG5_STAR = (math.sqrt(2 * 9.80665 * 1e-2), 0.0045)
#: Diameters [m] of Fig. 6's curves.
FIG6_DIAMETERS = (300e-6, 400e-6, 500e-6, 650e-6)


# --- Fig. 1 --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Fig1Data:
    """The eps = 0.5 collision in reduced units (Fig. 1).

    Attributes
    ----------
    beta : float
        The group giving eps = 0.5 with the total-force end (Sec. III D).
    t : ndarray
        Reduced time over the overlap-criterion duration (the paper's t*).
    delta, rate, force : ndarray
        Deformation, its rate and the total force (eq. 7), each over its largest magnitude.
    t_end : float
        t* where the total force vanishes (the end of contact).
    eps_overlap : float
        eps if the contact were kept until the overlap returns to zero.
    """

    beta: float
    t: np.ndarray
    delta: np.ndarray
    rate: np.ndarray
    force: np.ndarray
    t_end: float
    eps_overlap: float


def fig1_data(points: int = 800) -> Fig1Data:
    """Trace of the eps = 0.5 collision on ``points`` samples (Fig. 1)."""
    from .experiment import beta_of_eps
    from .integrate import solve_reduced

    b = beta_of_eps(0.5)
    ro = solve_reduced(b, criterion="overlap", trace_points=points)
    rf = solve_reduced(b, criterion="force")
    tr = ro.trace
    F = tr.f_el + tr.f_dis
    return Fig1Data(beta=float(b), t=tr.t / ro.tau, delta=tr.x / tr.x.max(), rate=tr.p / np.abs(tr.p).max(),
                    force=F / np.abs(F).max(), t_end=float(rf.tau / ro.tau), eps_overlap=float(ro.eps))


# --- Figs. 2-3 -----------------------------------------------------------------------------------

@dataclass(frozen=True)
class Fig23Data:
    """eps(v) and tau(v) of two free 100 um MCC spheres, both end criteria (Figs. 2, 3), D = 12000 Pa s.

    Attributes
    ----------
    v : ndarray
        Impact velocity [m/s].
    beta : ndarray
        The group at ``v`` [-].
    eps_force, eps_overlap : ndarray
        Restitution coefficient, end at total force = 0 and at delta = 0 [-].
    tau_force, tau_overlap : ndarray
        Collision time [s].
    tau_elastic : ndarray
        Elastic Hertz time of free spheres (eq. 4 with 4E) [s].
    tau_eq4 : ndarray
        Eq. 4 as printed (bracket 2E: the fixed-sphere time) [s].
    asymptote : ndarray
        Where ``beta > 3``: the large-beta asymptotes below hold there (boolean mask).
    eps_force_asymptote, eps_overlap_asymptote : ndarray
        (3/2)^(2/3) beta^(-5/3) and C beta^(-5) on ``v[asymptote]`` (closed forms).
    """

    v: np.ndarray
    beta: np.ndarray
    eps_force: np.ndarray
    eps_overlap: np.ndarray
    tau_force: np.ndarray
    tau_overlap: np.ndarray
    tau_elastic: np.ndarray
    tau_eq4: np.ndarray
    asymptote: np.ndarray
    eps_force_asymptote: np.ndarray
    eps_overlap_asymptote: np.ndarray


def _free_spheres():
    from .api import Collision, Material

    return Collision(Material(D=PAPER_D, **MCC), d=FREE_SPHERE_D, target="free-sphere")


def fig23_data(n: int = 400) -> Fig23Data:
    """Figs. 2-3 on ``n`` velocities spanning beta = 10^-1.6 ... 10^3."""
    from . import master
    from .api import collide
    from .closed_forms import collision_time_elastic, collision_time_eq4
    from .master import K_FORCE
    from .reduced import beta as beta_fn

    col = _free_spheres()
    b1 = float(beta_fn(col.geometry, col.material.D, 1.0))
    beta = np.logspace(-1.6, 3, n)
    v = (beta / b1) ** 5
    kw = dict(target="free-sphere", d=FREE_SPHERE_D, D=PAPER_D, **MCC)
    rf, ro = collide(v, criterion="force", **kw), collide(v, criterion="overlap", **kw)
    C = master.table().curves["overlap"].edge_hi["C"]
    m = beta > 3
    return Fig23Data(v=v, beta=beta, eps_force=rf.eps, eps_overlap=ro.eps, tau_force=rf.tau, tau_overlap=ro.tau,
                     tau_elastic=np.asarray(collision_time_elastic(col.geometry, v), float),
                     tau_eq4=np.asarray(collision_time_eq4(v, d=FREE_SPHERE_D, **MCC), float), asymptote=m,
                     eps_force_asymptote=K_FORCE * beta[m] ** (-5 / 3), eps_overlap_asymptote=C * beta[m] ** -5.0)


@dataclass(frozen=True)
class Fig3Extra:
    """Table II in Fig. 3: the E x 10 curve, shifted and computed directly.

    Attributes
    ----------
    v_shifted, tau_shifted : ndarray
        The force-criterion tau(v) moved right by 1000 and down by 10 (Table II for E x 10) [m/s], [s].
    v_direct, tau_direct : ndarray
        tau(v) of E = 60 GPa computed directly [m/s], [s].
    """

    v_shifted: np.ndarray
    tau_shifted: np.ndarray
    v_direct: np.ndarray
    tau_direct: np.ndarray


def fig3_extra(d23: Fig23Data, n_direct: int = 9) -> Fig3Extra:
    """The E x 10 comparison of Fig. 3 from the Figs. 2-3 data."""
    from .api import collide

    v = d23.v
    keep = v * 1000 <= v[-1] * 10
    vd = np.logspace(math.log10(v[0] * 1000), math.log10(v[-1]), n_direct)
    rd = collide(vd, target="free-sphere", d=FREE_SPHERE_D, D=PAPER_D, **dict(MCC, E=10 * MCC["E"]))
    return Fig3Extra(v_shifted=(v * 1000)[keep], tau_shifted=(d23.tau_force / 10)[keep], v_direct=vd,
                     tau_direct=rd.tau)


# --- Fig. 4 --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Fig4Curve:
    """One curve of Fig. 4: ``target`` with density ``rho`` [kg/m^3]; eps at D = 12000 pi and 12000 Pa s."""

    target: str
    rho: float
    eps: np.ndarray
    eps_printed_d: np.ndarray


@dataclass(frozen=True)
class Fig4Data:
    """eps(v) of the MCC tablet, the sphere on a plane and two free spheres (R = 5.26 mm, Fig. 4).

    Attributes
    ----------
    v : ndarray
        Impact velocity [m/s].
    rho_eff : float
        Density of the lighter sphere that stands for the tablet [kg/m^3].
    curves : tuple of Fig4Curve
        Tablet (plane, ``rho_eff``), sphere on a plane, two free spheres.
    v_drop : float
        sqrt(2 g H) for H = 1 m [m/s].
    eps_drop, eps_drop_printed_d : tuple of float
        (plane, free spheres) at ``v_drop`` with D = 12000 pi and with 12000 Pa s.
    """

    v: np.ndarray
    rho_eff: float
    curves: tuple
    v_drop: float
    eps_drop: tuple
    eps_drop_printed_d: tuple


def fig4_data(n: int = 300) -> Fig4Data:
    """Fig. 4 on ``n`` velocities in [0.02, 6] m/s."""
    from .api import restitution
    from .experiment import tablet_correction

    tc = tablet_correction(R=TABLET_R, m_tablet=TABLET_MASS, rho=MCC["rho"])
    kw = dict(E=MCC["E"], nu=MCC["nu"], d=2 * TABLET_R)
    v = np.linspace(0.02, 6.0, n)
    curves = tuple(Fig4Curve(target=t, rho=rho, eps=restitution(v, target=t, rho=rho, D=D_EQ9, **kw),
                             eps_printed_d=restitution(v, target=t, rho=rho, D=PAPER_D, **kw))
                   for t, rho in (("plane", tc.rho_eff), ("plane", MCC["rho"]), ("free-sphere", MCC["rho"])))

    def at_drop(target, D):
        return float(restitution([V_DROP], target=target, D=D, rho=MCC["rho"], **kw)[0])

    return Fig4Data(v=v, rho_eff=float(tc.rho_eff), curves=curves, v_drop=V_DROP,
                    eps_drop=(at_drop("plane", D_EQ9), at_drop("free-sphere", D_EQ9)),
                    eps_drop_printed_d=(at_drop("plane", PAPER_D), at_drop("free-sphere", PAPER_D)))


# --- Fig. 5 --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Fig5Data:
    """MCC spheres of 1 cm, 1 mm, 0.1 mm on a plane, with and without gravity (Fig. 5), D = 12000 pi.

    Attributes
    ----------
    sizes : physics.experiment.SizeCurves
        The curves and the drops from 100 d.
    asymptote : ndarray
        Where beta > 1.5 for the 0.1 mm sphere (boolean mask on ``sizes.v``).
    eps_asymptote : ndarray
        (3/2)^(2/3) beta^(-5/3) on ``sizes.v[asymptote]``.
    printed_d_drop : physics.gravity.DropResult
        The 0.1 mm sphere dropped from 100 d with the printed D = 12000 Pa s.
    """

    sizes: object
    asymptote: np.ndarray
    eps_asymptote: np.ndarray
    printed_d_drop: object


def fig5_data(n: int = 90) -> Fig5Data:
    """Fig. 5 on ``n`` velocities in [1e-5, 10^1.3] m/s."""
    from .api import Collision, Material
    from .experiment import size_curves
    from .gravity import drop
    from .master import K_FORCE
    from .reduced import beta as beta_fn

    v = np.logspace(-5, 1.3, n)
    sc = size_curves(v, D=D_EQ9, **MCC)
    col = Collision(Material(D=D_EQ9, **MCC), d=1e-4, target="plane")
    b = beta_fn(col.geometry, D_EQ9, v)
    m = b > 1.5
    return Fig5Data(sizes=sc, asymptote=m, eps_asymptote=K_FORCE * b[m] ** (-5 / 3),
                    printed_d_drop=drop(d=1e-4, D=PAPER_D, **MCC))


# --- Fig. 6 --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Fig6Data:
    """Largest eps over impact velocity against surface energy, free MCC spheres (Fig. 6), D = 12000 Pa s.

    Attributes
    ----------
    diameters : tuple of float
        [m].
    gamma : ndarray
        Shape ``(len(diameters), n)``: surface energy [J/m^2] (w = 2 gamma).
    eps_max : ndarray
        Shape ``(n,)``: the largest eps over v, one universal function of chi (the same for every d).
    gamma_c : ndarray
        Capture threshold per diameter [J/m^2]: captured at every v above it.
    """

    diameters: tuple
    gamma: np.ndarray
    eps_max: np.ndarray
    gamma_c: np.ndarray

    def d_c(self, gamma: float) -> float:
        """The diameter [m] below which spheres are captured at every v for ``gamma`` [J/m^2] (gamma_c ~ d^7)."""
        return float(self.diameters[0] * (gamma / self.gamma_c[0]) ** (1 / 7))


def fig6_data(diameters=FIG6_DIAMETERS, n_chi: int = 30) -> Fig6Data:
    """Fig. 6 on ``n_chi`` values of chi from 1e-4 up to the capture value."""
    from . import cohesion, jkr
    from .geometry import target_geometry

    cc = cohesion.capture_chi()
    lchi = np.linspace(math.log(1e-4), math.log(cc * (1 - 1e-9)), n_chi)
    emax = np.array([cohesion.max_restitution(math.exp(x))[0] for x in lchi])
    f = jkr.ADHESION_CONVENTIONS["surface-energy"]
    gammas, gcs = [], []
    for d in diameters:
        c1 = cohesion.chi(target_geometry("free-sphere", d=d, **MCC), PAPER_D, 1.0)
        gammas.append((np.exp(lchi) / c1) ** 2 / f)  # chi = c1 sqrt(w), w = 2 gamma
        gcs.append((cc / c1) ** 2 / f)
    return Fig6Data(diameters=tuple(diameters), gamma=np.array(gammas), eps_max=emax, gamma_c=np.array(gcs))
