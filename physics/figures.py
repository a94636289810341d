"""The paper's Figs. 1-6 regenerated as PNGs (``fig1.png`` ... ``fig6.png``; the checkout keeps them in ``assets/``).

Each ``figN()`` returns a Bokeh layout computed from the project's modules; :func:`build_all` renders
them with headless Chromium (:func:`explorer.render.save_png`). The paper's printed values are
marked where it prints any (open circles, stars, labelled lines). Damping: Figs. 1-3 are shapes of
the universal master curves and use the printed ``D = 12000 Pa s``; Figs. 4-5 show the curves with
``D = 12000 pi`` (the damping that reproduces the paper's numbers, see :mod:`physics.reproduce`)
and, for comparison, those with the printed ``D``.

Run: ``python -m physics reproduce --figures`` (a few tens of seconds; progress on stderr).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from .reproduce import D_EQ9, MCC, PAPER_D, TABLET_MASS, TABLET_R, V_DROP

__all__ = ["FIGURES", "fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "build_all"]

# Okabe-Ito, colour-blind safe
BLUE, ORANGE, GREEN, RED, PURPLE, SKY, YELLOW, GREY = (
    "#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442", "#666666")
W, H = 900, 560


def _fig(title, x_label, y_label, *, x_log=False, y_log=False, width=W, height=H, **kw):
    from bokeh.plotting import figure

    p = figure(title=title, width=width, height=height, toolbar_location=None,
               x_axis_type="log" if x_log else "linear", y_axis_type="log" if y_log else "linear",
               x_axis_label=x_label, y_axis_label=y_label, **kw)
    p.title.text_font_size = "15px"
    p.title.text_font_style = "bold"
    for ax in (p.xaxis, p.yaxis):
        ax.axis_label_text_font_size = "14px"
        ax.axis_label_text_font_style = "normal"
        ax.major_label_text_font_size = "12px"
    p.grid.grid_line_alpha = 0.35
    p.outline_line_color = None
    p.min_border_right = 30
    return p


def _legend(p, location="top_right"):
    p.legend.location = location
    p.legend.label_text_font_size = "12px"
    p.legend.background_fill_alpha = 0.85
    p.legend.border_line_color = "#dddddd"
    p.legend.spacing = 2
    p.legend.padding = 8


def _label(p, x, y, text, *, color=GREY, size="12px", **kw):
    from bokeh.models import Label

    p.add_layout(Label(x=x, y=y, text=text, text_color=color, text_font_size=size, **kw))


def _caption(text, width=W):
    from bokeh.models import Div

    return Div(text=f"<div style='font:13px sans-serif;color:#444;max-width:{width - 40}px;"
                    f"padding:2px 20px 8px 20px'>{text}</div>", width=width)


def _column(*items):
    from bokeh.layouts import column

    return column(*items)


# --- Fig. 1 --------------------------------------------------------------------------------------

def fig1():
    """Deformation, its rate and the total force of the eps = 0.5 collision, normalised (Fig. 1)."""
    from bokeh.models import Arrow, NormalHead, Span

    from .experiment import beta_of_eps
    from .integrate import solve_reduced

    b = beta_of_eps(0.5)
    ro = solve_reduced(b, criterion="overlap", trace_points=800)
    rf = solve_reduced(b, criterion="force")
    tr = ro.trace
    t = tr.t / ro.tau
    F = tr.f_el + tr.f_dis
    p = _fig("Fig. 1 \u2014 one viscoelastic collision with \u03b5 = 0.5 (HKK, reduced units)",
             "reduced time t* = t / (time for \u03b4 to return to 0)", "normalised by maximum value",
             y_range=(-0.75, 1.12), x_range=(0, 1.02))
    p.line(t, tr.x / tr.x.max(), line_width=3, color=BLUE, legend_label="deformation \u03b4")
    p.line(t, tr.p / np.abs(tr.p).max(), line_width=3, color=GREEN, line_dash="dashed",
           legend_label="deformation rate d\u03b4/dt")
    p.line(t, F / np.abs(F).max(), line_width=3, color=RED, line_dash="dotdash", legend_label="total force")
    ts = rf.tau / ro.tau
    p.add_layout(Span(location=ts, dimension="height", line_color="black", line_dash="dotted", line_width=2))
    p.add_layout(Span(location=0, dimension="width", line_color="#999999", line_width=1))
    _label(p, ts - 0.01, 0.93, f"total force = 0: end of contact, t* = {ts:.4f}", color="black",
           text_align="right")
    _label(p, ts - 0.01, 0.86, "paper: t* \u2248 0.80", color=RED, text_align="right")
    i = int(np.argmin(tr.p))
    p.add_layout(Arrow(end=NormalHead(size=10, fill_color=GREY, line_color=GREY), x_start=t[i] - 0.12,
                       y_start=tr.p[i] - 0.12, x_end=t[i] - 0.01, y_end=tr.p[i] - 0.01, line_color=GREY))
    _label(p, t[i] - 0.30, tr.p[i] - 0.17, "rate minimum (arrow of Fig. 1)")
    _legend(p, "bottom_left")
    cap = (f"\u03b2 = {b:.4f} gives \u03b5 = 0.5 with the total-force end of contact. The trace runs on "
           f"to \u03b4 = 0 (the incorrect criterion, which would give \u03b5 = {ro.eps:.3f}); the force "
           f"becomes attractive after t* = {ts:.3f}, where the particles actually separate still deformed.")
    return _column(p, _caption(cap))


# --- Figs. 2-3 -----------------------------------------------------------------------------------

def _fig23_data(n=400):
    from . import master
    from .api import collide

    col = _free_spheres()
    b1 = float(_beta1(col))
    beta = np.logspace(-1.6, 3, n)
    v = (beta / b1) ** 5
    kw = dict(target="free-sphere", d=1e-4, D=PAPER_D, **MCC)
    rf, ro = collide(v, criterion="force", **kw), collide(v, criterion="overlap", **kw)
    return v, beta, rf, ro, master.table()


def _free_spheres():
    from .api import Collision, Material

    return Collision(Material(D=PAPER_D, **MCC), d=1e-4, target="free-sphere")


def _beta1(col):
    from .reduced import beta

    return beta(col.geometry, col.material.D, 1.0)


def fig2():
    """eps(v) of two free 100 um MCC spheres, both end criteria, with their asymptotes (Fig. 2)."""
    from .master import K_FORCE

    v, beta, rf, ro, tab = _fig23_data()
    p = _fig("Fig. 2 \u2014 restitution of two free 100 \u00b5m MCC spheres (D = 12000 Pa s)",
             "impact velocity v [m/s]", "restitution coefficient \u03b5", x_log=True, y_log=True,
             y_range=(1e-6, 2))
    p.line(v, rf.eps, line_width=3, color=RED, legend_label="end at total force = 0 (correct)")
    p.line(v, ro.eps, line_width=3, color=GREEN, line_dash="dashed", legend_label="end at \u03b4 = 0 (incorrect)")
    C = tab.curves["overlap"].edge_hi["C"]
    va = v[beta > 3]
    ba = beta[beta > 3]
    p.line(va, K_FORCE * ba ** (-5 / 3), color="black", line_dash="dotted", line_width=2,
           legend_label="asymptotes (closed forms)")
    p.line(va, C * ba**-5.0, color="black", line_dash="dotted", line_width=2)
    x1 = float(va[len(va) // 2])
    _label(p, x1, 1.6 * K_FORCE * float(ba[len(ba) // 2]) ** (-5 / 3), "gradient \u22121/3", color=RED,
           size="14px")
    x2 = float(va[len(va) // 5])
    _label(p, x2 * 1.5, C * float(ba[len(ba) // 5]) ** -5.0, "gradient \u22121", color=GREEN, size="14px")
    _legend(p, "bottom_left")
    cap = ("Both criteria give the same \u03b5 at low v and separate where damping dominates. Asymptotes: "
           "\u03b5 \u2192 (3/2)^(2/3) \u03b2^(\u22125/3) \u221d v^(\u22121/3) (force) and \u03b5 \u2192 C \u03b2^(\u22125) "
           "\u221d v^(\u22121) (overlap); \u03b2 \u221d v^(1/5). The paper prints these gradients in the figure.")
    return _column(p, _caption(cap))


def fig3():
    """tau(v) for both criteria, eq. 4's elastic asymptote and the E x 10 curve shifted by Table II (Fig. 3)."""
    from .api import collide
    from .closed_forms import collision_time_elastic, collision_time_eq4

    v, beta, rf, ro, _ = _fig23_data()
    col = _free_spheres()
    p = _fig("Fig. 3 \u2014 collision time of two free 100 \u00b5m MCC spheres (D = 12000 Pa s)",
             "impact velocity v [m/s]", "collision time \u03c4 [s]", x_log=True, y_log=True)
    p.line(v, rf.tau, line_width=3, color=RED, legend_label="end at total force = 0 (correct)")
    p.line(v, ro.tau, line_width=3, color=GREEN, line_dash="dashed", legend_label="end at \u03b4 = 0 (incorrect)")
    p.line(v, collision_time_elastic(col.geometry, v), color="black", line_dash="dotted", line_width=2,
           legend_label="elastic (eq. 4 with 4E: free spheres), gradient \u22121/5")
    p.line(v, collision_time_eq4(v, d=1e-4, **MCC), color="#aaaaaa", line_dash="dotted", line_width=2,
           legend_label="eq. 4 as printed (2E: fixed target sphere)")
    keep = v * 1000 <= v[-1] * 10
    p.line((v * 1000)[keep], (rf.tau / 10)[keep], line_width=3, color=RED, line_dash="dotdash",
           legend_label="E \u00d7 10: solid line shifted down by 10, right by 1000 (Table II)")
    vd = np.logspace(math.log10(v[0] * 1000), math.log10(v[-1]), 9)
    rd = collide(vd, target="free-sphere", d=1e-4, D=PAPER_D, **dict(MCC, E=10 * MCC["E"]))
    p.scatter(vd, rd.tau, size=9, marker="circle", fill_color="white", line_color=RED, line_width=2,
              legend_label="E = 60 GPa computed directly")
    _legend(p, "bottom_left")
    cap = ("At low v both curves approach the elastic Hertz time (gradient \u22121/5). With the \u03b4 = 0 "
           "criterion \u03c4 grows without bound at high v. The printed eq. 4 (bracket 2E) is the fixed-sphere "
           "time, 2^(2/5) = 1.32 above the free-sphere asymptote.")
    return _column(p, _caption(cap))


# --- Fig. 4 --------------------------------------------------------------------------------------

def fig4():
    """eps(v) of the tablet, the sphere on a plane and two free spheres, 4.43 m/s line (Fig. 4)."""
    from bokeh.models import Span

    from .api import restitution
    from .experiment import tablet_correction

    tc = tablet_correction(R=TABLET_R, m_tablet=TABLET_MASS, rho=MCC["rho"])
    d = 2 * TABLET_R
    v = np.linspace(0.02, 6.0, 300)
    kw = dict(E=MCC["E"], nu=MCC["nu"], d=d)
    p = _fig("Fig. 4 \u2014 MCC tablet, sphere on a plane and two free spheres (R = 5.26 mm)",
             "impact velocity v [m/s]", "restitution coefficient \u03b5", y_range=(0.3, 1.01), x_range=(0, 6))
    curves = (("tablet as a lighter sphere (\u03c1_eff = %.0f kg/m\u00b3)" % tc.rho_eff, "plane", tc.rho_eff, BLUE, "solid"),
              ("sphere on a plane: tablet curve right by 3.62", "plane", MCC["rho"], GREEN, "dashed"),
              ("two free spheres: right by 3.62, then left by 2", "free-sphere", MCC["rho"], RED, "dashed"))
    for label, target, rho, color, dash in curves:
        pale = dict(legend_label="pale: the same three with D = 12000 Pa s as printed") if color == BLUE else {}
        p.line(v, restitution(v, target=target, rho=rho, D=PAPER_D, **kw), color=color, line_width=1.5,
               line_dash=dash, alpha=0.35, **pale)
        p.line(v, restitution(v, target=target, rho=rho, D=D_EQ9, **kw), color=color, line_width=3,
               line_dash=dash, legend_label=label)
    p.add_layout(Span(location=V_DROP, dimension="height", line_color="black", line_dash="dotted", line_width=2))
    _label(p, V_DROP + 0.05, 0.95, "v = \u221a(2gH) = 4.43 m/s, H = 1 m", color="black")
    p.scatter([V_DROP, V_DROP], [0.612, 0.574], size=13, fill_color="white", line_color="black", line_width=2,
              legend_label="paper: \u03b5 = 0.612 (plane), 0.574 (free spheres)")
    e_b = float(restitution([V_DROP], target="plane", D=D_EQ9, rho=MCC["rho"], **kw)[0])
    e_c = float(restitution([V_DROP], target="free-sphere", D=D_EQ9, rho=MCC["rho"], **kw)[0])
    s_b = float(restitution([V_DROP], target="plane", D=PAPER_D, rho=MCC["rho"], **kw)[0])
    s_c = float(restitution([V_DROP], target="free-sphere", D=PAPER_D, rho=MCC["rho"], **kw)[0])
    p.scatter([V_DROP, V_DROP], [e_b, e_c], size=5, color="black")
    _legend(p, "bottom_left")
    cap = (f"Bold: D = 12000\u03c0 Pa s, the damping that reproduces the paper's numbers (eq. 9 as transcribed "
           f"lacks the \u03c0 of eq. 7); it gives {e_b:.4f} and {e_c:.4f} at 4.43 m/s (dots in the circles). "
           f"Pale: the printed D = 12000 Pa s gives {s_b:.3f} and {s_c:.3f}. No experimental points are shipped.")
    return _column(p, _caption(cap))


# --- Fig. 5 --------------------------------------------------------------------------------------

def fig5():
    """eps(v) of 1 cm, 1 mm, 0.1 mm spheres on a plane, (a) with gravity and rebounds, (b) without."""
    from bokeh.layouts import row

    from .experiment import size_curves
    from .master import K_FORCE
    from .reduced import beta as beta_fn
    from .api import Collision, Material

    v = np.logspace(-5, 1.3, 90)
    sc = size_curves(v, D=D_EQ9, **MCC)
    colors = (BLUE, GREEN, RED)
    names = ("d = 1 cm", "d = 1 mm", "d = 0.1 mm")
    pa = _fig("(a) with gravity", "impact velocity v [m/s]", "restitution coefficient \u03b5", x_log=True,
              y_log=True, width=620, height=540, y_range=(1e-3, 1.5), x_range=(1e-5, 20))
    pb = _fig("(b) without gravity", "impact velocity v [m/s]", "restitution coefficient \u03b5", x_log=True,
              y_log=True, width=620, height=540, y_range=(1e-3, 1.5), x_range=(1e-5, 20))
    for i, (c, n) in enumerate(zip(colors, names)):
        ok = np.isfinite(sc.eps_gravity[i])
        pa.line(v[ok], sc.eps_gravity[i][ok], color=c, line_width=3, legend_label=n)
        dr = sc.drops[i]
        pa.scatter([r.v for r in dr.rebounds], [r.eps for r in dr.rebounds], size=8, fill_color="white",
                   line_color=c, line_width=2, legend_label=f"{n}: {len(dr.rebounds)} rebound(s) from 100 d")
        pb.line(v, sc.eps_no_gravity[i], color=c, line_width=3, legend_label=n)
    col = Collision(Material(D=D_EQ9, **MCC), d=1e-4, target="plane")
    b = beta_fn(col.geometry, D_EQ9, v)
    m = b > 1.5
    for p in (pa, pb):
        p.line(v[m], K_FORCE * b[m] ** (-5 / 3), color="black", line_dash="dotted", line_width=2,
               legend_label="asymptote, gradient \u22121/3")
    v01 = math.sqrt(2 * 9.80665 * 1e-2)
    pa.scatter([v01], [0.0045], marker="star", size=16, fill_color=YELLOW, line_color="black",
               legend_label="paper: single rebound, \u03b5 = 0.0045")
    _legend(pa, "bottom_left")
    _legend(pb, "bottom_left")
    pa.legend.label_text_font_size = pb.legend.label_text_font_size = "11px"
    title = _caption("<b style='font-size:15px;color:#222'>Fig. 5 \u2014 MCC spheres bouncing off a plane "
                     "(D = 12000\u03c0 Pa s)</b>", width=1240)
    from .gravity import drop

    stated = drop(d=1e-4, D=PAPER_D, **MCC).rebounds
    mine = sc.drops[2].rebounds
    cap = ("Without gravity the three curves are one curve shifted by 10^5 in v per decade of d (Table II); "
           "gravity breaks the scaling and adds a cutoff below which the sphere stays on the plane. "
           f"Circles: successive rebounds of a sphere dropped from 100 d. With the printed D = 12000 Pa s the "
           f"0.1 mm sphere rebounds {len(stated)} time(s) (first \u03b5 = {stated[0].eps:.3f}); with 12000\u03c0 "
           f"{len(mine)} time(s), \u03b5 = {mine[0].eps:.4f} (paper: once, 0.0045).")
    return _column(title, row(pa, pb), _caption(cap, width=1240))


# --- Fig. 6 --------------------------------------------------------------------------------------

def fig6(diameters=(300e-6, 400e-6, 500e-6, 650e-6), n_chi=30):
    """Maximum eps over impact velocity against surface energy for sub-mm MCC spheres (Fig. 6)."""
    from bokeh.models import Span

    from . import cohesion, jkr
    from .geometry import target_geometry

    cc = cohesion.capture_chi()
    lchi = np.linspace(math.log(1e-4), math.log(cc * (1 - 1e-9)), n_chi)
    emax = np.array([cohesion.max_restitution(math.exp(x))[0] for x in lchi])
    p = _fig("Fig. 6 \u2014 maximum restitution of free MCC spheres against surface energy (D = 12000 Pa s)",
             "surface energy \u03b3 [mJ/m\u00b2]", "maximum restitution coefficient over v", x_log=True,
             y_range=(0, 1.0), x_range=(1e-4, 3e3))
    colors = (BLUE, GREEN, ORANGE, RED)
    f = jkr.ADHESION_CONVENTIONS["surface-energy"]
    gcs = []
    for d, c in zip(diameters, colors):
        c1 = cohesion.chi(target_geometry("free-sphere", d=d, **MCC), PAPER_D, 1.0)
        gamma = (np.exp(lchi) / c1) ** 2 / f  # chi = c1 sqrt(w), w = 2 gamma
        gc = (cc / c1) ** 2 / f
        gcs.append(gc)
        p.line(np.append(gamma, gc) * 1e3, np.append(emax, 0.0), color=c, line_width=3,
               legend_label=f"d = {d * 1e6:.0f} \u00b5m (capture above {gc * 1e3:.3g} mJ/m\u00b2)")
        p.scatter([gc * 1e3], [0.0], size=9, marker="triangle", color=c)
    p.add_layout(Span(location=0.71, dimension="height", line_color=BLUE, line_dash="dotted", line_width=2))
    _label(p, 0.71 * 0.9, 0.93, "paper: 300 \u00b5m captured above 0.71 mJ/m\u00b2", color=BLUE,
           text_align="right")
    p.add_layout(Span(location=70, dimension="height", line_color="black", line_dash="dashed", line_width=2))
    _label(p, 70 * 0.9, 0.86, "MCC: \u03b3 \u2248 70 mJ/m\u00b2;", color="black", text_align="right")
    _label(p, 70 * 0.9, 0.80, "paper: d < 650 \u00b5m captured", color="black", text_align="right")
    _legend(p, "bottom_left")
    cap = ("Eq. 10 damping, contact broken at the end of the stable JKR branch, w = 2\u03b3 (physics.cohesion). "
           "The maximum is one universal function of \u03c7 = \u03b2\u00b3\u03ba \u221d D\u00b3 d^(\u22127/2) "
           "\u03b3^(1/2); capture at every velocity for \u03c7 \u2265 \u03c7_c, so \u03b3_c \u221d d^7. With the "
           f"printed D the {diameters[0] * 1e6:.0f} \u00b5m threshold is {gcs[0] * 1e3:.2f} mJ/m\u00b2 (paper: 0.71 "
           f"for 300 \u00b5m) and d_c(70 mJ/m\u00b2) = {diameters[0] * (0.07 / gcs[0]) ** (1 / 7) * 1e6:.0f} \u00b5m "
           "(paper 650).")
    return _column(p, _caption(cap))


#: ``name: (builder, viewport width, height)``.
FIGURES = {
    "fig1": (fig1, W, H + 70),
    "fig2": (fig2, W, H + 70),
    "fig3": (fig3, W, H + 70),
    "fig4": (fig4, W, H + 70),
    "fig5": (fig5, 1260, 680),
    "fig6": (fig6, W, H + 90),
}


def build_all(names=None, *, out, progress=sys.stderr) -> list[Path]:
    """Compute and render the figures (all, or ``names``) to ``out/figN.png``; progress on ``progress``."""
    from explorer.render import save_png

    names = list(FIGURES) if names is None else list(names)
    paths = []
    for k, name in enumerate(names, 1):
        if name not in FIGURES:
            raise ValueError(f"figure = {name!r} is not valid; valid values: {', '.join(FIGURES)}")
        build, w, h = FIGURES[name]
        t0 = time.perf_counter()
        if progress is not None:
            progress.write(f"[{k}/{len(names)}] {name}: computing ...")
            progress.flush()
        layout = build()
        t1 = time.perf_counter()
        path = save_png(layout, Path(out) / f"{name}.png", width=w, height=h, title=name)
        if progress is not None:
            progress.write(f" {t1 - t0:.1f} s, rendering {time.perf_counter() - t1:.1f} s -> {path}\n")
            progress.flush()
        paths.append(path)
    return paths
