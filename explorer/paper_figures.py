"""The paper's Figs. 1-6 drawn from :mod:`physics.figure_data` and rendered as PNGs (``explorer figures``).

Each ``figN()`` returns a Bokeh layout; :func:`build_all` computes and renders them with headless
Chromium (:func:`explorer.render.save_png`) to ``fig1.png`` ... ``fig6.png`` (the checkout keeps
them in ``assets/``), each PNG carrying its provenance (the command, the physics version, what it
shows) in its text chunks. The paper's printed values are marked where it prints any (open
circles, stars, labelled lines). Colours and fonts come from :mod:`explorer.theme`.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from physics import figure_data as FD

from .theme import BLUE, FONT_STACK, GREEN, GREY, INK, ORANGE, TEXT, VERMILION, YELLOW

__all__ = ["FIGURES", "fig1", "fig2", "fig3", "fig4", "fig5", "fig6", "build_all", "W", "H"]

#: Size [px] of one figure's plot.
W, H = 900, 560


def _fig(title, x_label, y_label, *, x_log=False, y_log=False, width=W, height=H, **kw):
    """A static plot frame (no toolbar) with the paper figures' text sizes."""
    from bokeh.plotting import figure

    p = figure(title=title, width=width, height=height, toolbar_location=None,
               x_axis_type="log" if x_log else "linear", y_axis_type="log" if y_log else "linear",
               x_axis_label=x_label, y_axis_label=y_label, **kw)
    p.title.text_font_size = "15px"
    p.title.text_font_style = "bold"
    p.title.text_color = INK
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

    font = FONT_STACK.replace('"', "'")  # inside a double-quoted attribute
    return Div(text=f'<div style="font:13px {font};color:{TEXT};max-width:{width - 40}px;'
                    f'padding:2px 20px 8px 20px">{text}</div>', width=width)


def _column(*items):
    from bokeh.layouts import column

    return column(*items)


# --- Fig. 1 --------------------------------------------------------------------------------------

def fig1(data: FD.Fig1Data | None = None):
    """Deformation, its rate and the total force of the eps = 0.5 collision, normalised (Fig. 1)."""
    from bokeh.models import Arrow, NormalHead, Span

    d = data or FD.fig1_data()
    t = d.t
    p = _fig("Fig. 1 \u2014 one viscoelastic collision with \u03b5 = 0.5 (HKK, reduced units)",
             "reduced time t* = t / (time for \u03b4 to return to 0)", "normalised by maximum value",
             y_range=(-0.75, 1.12), x_range=(0, 1.02))
    p.line(t, d.delta, line_width=3, color=BLUE, legend_label="deformation \u03b4")
    p.line(t, d.rate, line_width=3, color=GREEN, line_dash="dashed", legend_label="deformation rate d\u03b4/dt")
    p.line(t, d.force, line_width=3, color=VERMILION, line_dash="dotdash", legend_label="total force")
    ts = d.t_end
    p.add_layout(Span(location=ts, dimension="height", line_color="black", line_dash="dotted", line_width=2))
    p.add_layout(Span(location=0, dimension="width", line_color="#999999", line_width=1))
    _label(p, ts - 0.01, 0.93, f"total force = 0: end of contact, t* = {ts:.4f}", color="black",
           text_align="right")
    _label(p, ts - 0.01, 0.86, "paper: t* \u2248 0.80", color=VERMILION, text_align="right")
    i = int(np.argmin(d.rate))
    p.add_layout(Arrow(end=NormalHead(size=10, fill_color=GREY, line_color=GREY), x_start=t[i] - 0.12,
                       y_start=d.rate[i] - 0.12, x_end=t[i] - 0.01, y_end=d.rate[i] - 0.01, line_color=GREY))
    _label(p, t[i] - 0.30, d.rate[i] - 0.17, "rate minimum (arrow of Fig. 1)")
    _legend(p, "bottom_left")
    cap = (f"\u03b2 = {d.beta:.4f} gives \u03b5 = 0.5 with the total-force end of contact. The trace runs on "
           f"to \u03b4 = 0 (the incorrect criterion, which would give \u03b5 = {d.eps_overlap:.3f}); the force "
           f"becomes attractive after t* = {ts:.3f}, where the particles actually separate still deformed.")
    return _column(p, _caption(cap))


# --- Figs. 2-3 -----------------------------------------------------------------------------------

def fig2(data: FD.Fig23Data | None = None):
    """eps(v) of two free 100 um MCC spheres, both end criteria, with their asymptotes (Fig. 2)."""
    d = data or FD.fig23_data()
    p = _fig("Fig. 2 \u2014 restitution of two free 100 \u00b5m MCC spheres (D = 12000 Pa s)",
             "impact velocity v [m/s]", "restitution coefficient \u03b5", x_log=True, y_log=True,
             y_range=(1e-6, 2))
    p.line(d.v, d.eps_force, line_width=3, color=VERMILION, legend_label="end at total force = 0 (correct)")
    p.line(d.v, d.eps_overlap, line_width=3, color=GREEN, line_dash="dashed",
           legend_label="end at \u03b4 = 0 (incorrect)")
    va = d.v[d.asymptote]
    p.line(va, d.eps_force_asymptote, color="black", line_dash="dotted", line_width=2,
           legend_label="asymptotes (closed forms)")
    p.line(va, d.eps_overlap_asymptote, color="black", line_dash="dotted", line_width=2)
    i, j = len(va) // 2, len(va) // 5
    _label(p, float(va[i]), 1.6 * float(d.eps_force_asymptote[i]), "gradient \u22121/3", color=VERMILION,
           size="14px")
    _label(p, float(va[j]) * 1.5, float(d.eps_overlap_asymptote[j]), "gradient \u22121", color=GREEN, size="14px")
    _legend(p, "bottom_left")
    cap = ("Both criteria give the same \u03b5 at low v and separate where damping dominates. Asymptotes: "
           "\u03b5 \u2192 (3/2)^(2/3) \u03b2^(\u22125/3) \u221d v^(\u22121/3) (force) and "
           "\u03b5 \u2192 C \u03b2^(\u22125) \u221d v^(\u22121) (overlap); \u03b2 \u221d v^(1/5). "
           "The paper prints these gradients in the figure.")
    return _column(p, _caption(cap))


def fig3(data: FD.Fig23Data | None = None):
    """tau(v) for both criteria, eq. 4's elastic asymptote and the E x 10 curve shifted by Table II (Fig. 3)."""
    d = data or FD.fig23_data()
    e = FD.fig3_extra(d)
    p = _fig("Fig. 3 \u2014 collision time of two free 100 \u00b5m MCC spheres (D = 12000 Pa s)",
             "impact velocity v [m/s]", "collision time \u03c4 [s]", x_log=True, y_log=True)
    p.line(d.v, d.tau_force, line_width=3, color=VERMILION, legend_label="end at total force = 0 (correct)")
    p.line(d.v, d.tau_overlap, line_width=3, color=GREEN, line_dash="dashed",
           legend_label="end at \u03b4 = 0 (incorrect)")
    p.line(d.v, d.tau_elastic, color="black", line_dash="dotted", line_width=2,
           legend_label="elastic (eq. 4 with 4E: free spheres), gradient \u22121/5")
    p.line(d.v, d.tau_eq4, color="#aaaaaa", line_dash="dotted", line_width=2,
           legend_label="eq. 4 as printed (2E: fixed target sphere)")
    p.line(e.v_shifted, e.tau_shifted, line_width=3, color=VERMILION, line_dash="dotdash",
           legend_label="E \u00d7 10: solid line shifted down by 10, right by 1000 (Table II)")
    p.scatter(e.v_direct, e.tau_direct, size=9, marker="circle", fill_color="white", line_color=VERMILION,
              line_width=2, legend_label="E = 60 GPa computed directly")
    _legend(p, "bottom_left")
    cap = ("At low v both curves approach the elastic Hertz time (gradient \u22121/5). With the \u03b4 = 0 "
           "criterion \u03c4 grows without bound at high v. The printed eq. 4 (bracket 2E) is the fixed-sphere "
           "time, 2^(2/5) = 1.32 above the free-sphere asymptote.")
    return _column(p, _caption(cap))


# --- Fig. 4 --------------------------------------------------------------------------------------

def fig4(data: FD.Fig4Data | None = None):
    """eps(v) of the tablet, the sphere on a plane and two free spheres, 4.43 m/s line (Fig. 4)."""
    from bokeh.models import Span

    d = data or FD.fig4_data()
    p = _fig("Fig. 4 \u2014 MCC tablet, sphere on a plane and two free spheres (R = 5.26 mm)",
             "impact velocity v [m/s]", "restitution coefficient \u03b5", y_range=(0.3, 1.01), x_range=(0, 6))
    styles = ((f"tablet as a lighter sphere (\u03c1_eff = {d.rho_eff:.0f} kg/m\u00b3)", BLUE, "solid"),
              ("sphere on a plane: tablet curve right by 3.62", GREEN, "dashed"),
              ("two free spheres: right by 3.62, then left by 2", VERMILION, "dashed"))
    for k, (c, (label, color, dash)) in enumerate(zip(d.curves, styles)):
        pale = dict(legend_label="pale: the same three with D = 12000 Pa s as printed") if k == 0 else {}
        p.line(d.v, c.eps_printed_d, color=color, line_width=1.5, line_dash=dash, alpha=0.35, **pale)
        p.line(d.v, c.eps, color=color, line_width=3, line_dash=dash, legend_label=label)
    p.add_layout(Span(location=d.v_drop, dimension="height", line_color="black", line_dash="dotted", line_width=2))
    _label(p, d.v_drop + 0.05, 0.95, f"v = \u221a(2gH) = {d.v_drop:.2f} m/s, H = 1 m", color="black")
    p.scatter([d.v_drop] * 2, list(FD.FIG4_POINTS), size=13, fill_color="white", line_color="black", line_width=2,
              legend_label="paper: \u03b5 = %.3f (plane), %.3f (free spheres)" % FD.FIG4_POINTS)
    p.scatter([d.v_drop] * 2, list(d.eps_drop), size=5, color="black")
    _legend(p, "bottom_left")
    (e_b, e_c), (s_b, s_c) = d.eps_drop, d.eps_drop_printed_d
    cap = (f"Bold: D = 12000\u03c0 Pa s, the damping that reproduces the paper's numbers (eq. 9 as transcribed "
           f"lacks the \u03c0 of eq. 7); it gives {e_b:.4f} and {e_c:.4f} at {d.v_drop:.2f} m/s (dots in the "
           f"circles). Pale: the printed D = 12000 Pa s gives {s_b:.3f} and {s_c:.3f}. No experimental points "
           "are shipped.")
    return _column(p, _caption(cap))


# --- Fig. 5 --------------------------------------------------------------------------------------

def _size_name(d: float) -> str:
    return f"d = {d * 100:g} cm" if d >= 1e-2 else f"d = {d * 1e3:g} mm"


def fig5(data: FD.Fig5Data | None = None):
    """eps(v) of 1 cm, 1 mm, 0.1 mm spheres on a plane, (a) with gravity and rebounds, (b) without."""
    from bokeh.layouts import row

    d = data or FD.fig5_data()
    sc = d.sizes
    v = sc.v
    kw = dict(x_log=True, y_log=True, width=620, height=540, y_range=(1e-3, 1.5), x_range=(1e-5, 20))
    pa = _fig("(a) with gravity", "impact velocity v [m/s]", "restitution coefficient \u03b5", **kw)
    pb = _fig("(b) without gravity", "impact velocity v [m/s]", "restitution coefficient \u03b5", **kw)
    for i, (c, diameter) in enumerate(zip((BLUE, GREEN, VERMILION), sc.diameters)):
        n = _size_name(diameter)
        ok = np.isfinite(sc.eps_gravity[i])
        pa.line(v[ok], sc.eps_gravity[i][ok], color=c, line_width=3, legend_label=n)
        dr = sc.drops[i]
        pa.scatter([r.v for r in dr.rebounds], [r.eps for r in dr.rebounds], size=8, fill_color="white",
                   line_color=c, line_width=2, legend_label=f"{n}: {len(dr.rebounds)} rebound(s) from 100 d")
        pb.line(v, sc.eps_no_gravity[i], color=c, line_width=3, legend_label=n)
    for p in (pa, pb):
        p.line(v[d.asymptote], d.eps_asymptote, color="black", line_dash="dotted", line_width=2,
               legend_label="asymptote, gradient \u22121/3")
    pa.scatter([FD.FIG5_STAR[0]], [FD.FIG5_STAR[1]], marker="star", size=16, fill_color=YELLOW, line_color="black",
               legend_label=f"paper: single rebound, \u03b5 = {FD.FIG5_STAR[1]}")
    _legend(pa, "bottom_left")
    _legend(pb, "bottom_left")
    pa.legend.label_text_font_size = pb.legend.label_text_font_size = "11px"
    title = _caption(f"<b style='font-size:15px;color:{INK}'>Fig. 5 \u2014 MCC spheres bouncing off a plane "
                     "(D = 12000\u03c0 Pa s)</b>", width=1240)
    stated = d.printed_d_drop.rebounds
    mine = sc.drops[-1].rebounds
    cap = ("Without gravity the three curves are one curve shifted by 10^5 in v per decade of d (Table II); "
           "gravity breaks the scaling and adds a cutoff below which the sphere stays on the plane. "
           f"Circles: successive rebounds of a sphere dropped from 100 d. With the printed D = 12000 Pa s the "
           f"0.1 mm sphere rebounds {len(stated)} time(s) (first \u03b5 = {stated[0].eps:.3f}); with 12000\u03c0 "
           f"{len(mine)} time(s), \u03b5 = {mine[0].eps:.4f} (paper: once, {FD.FIG5_STAR[1]}).")
    return _column(title, row(pa, pb), _caption(cap, width=1240))


# --- Fig. 6 --------------------------------------------------------------------------------------

def fig6(data: FD.Fig6Data | None = None):
    """Maximum eps over impact velocity against surface energy for sub-mm MCC spheres (Fig. 6)."""
    from bokeh.models import Span

    d = data or FD.fig6_data()
    p = _fig("Fig. 6 \u2014 maximum restitution of free MCC spheres against surface energy (D = 12000 Pa s)",
             "surface energy \u03b3 [mJ/m\u00b2]", "maximum restitution coefficient over v", x_log=True,
             y_range=(0, 1.0), x_range=(1e-4, 3e3))
    for diameter, gamma, gc, c in zip(d.diameters, d.gamma, d.gamma_c, (BLUE, GREEN, ORANGE, VERMILION)):
        p.line(np.append(gamma, gc) * 1e3, np.append(d.eps_max, 0.0), color=c, line_width=3,
               legend_label=f"d = {diameter * 1e6:.0f} \u00b5m (capture above {gc * 1e3:.3g} mJ/m\u00b2)")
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
           f"printed D the {d.diameters[0] * 1e6:.0f} \u00b5m threshold is {d.gamma_c[0] * 1e3:.2f} mJ/m\u00b2 "
           f"(paper: 0.71 for 300 \u00b5m) and d_c(70 mJ/m\u00b2) = {d.d_c(0.07) * 1e6:.0f} \u00b5m (paper 650).")
    return _column(p, _caption(cap))


#: ``name: (builder, viewport width, height, what it shows)``.
FIGURES = {
    "fig1": (fig1, W, H + 70, "Fig. 1: one viscoelastic collision with eps = 0.5"),
    "fig2": (fig2, W, H + 70, "Fig. 2: eps(v) of two free 100 um MCC spheres, both end criteria"),
    "fig3": (fig3, W, H + 70, "Fig. 3: tau(v) of two free 100 um MCC spheres, both end criteria"),
    "fig4": (fig4, W, H + 70, "Fig. 4: MCC tablet, sphere on a plane and two free spheres"),
    "fig5": (fig5, 1260, 680, "Fig. 5: MCC spheres bouncing off a plane, with and without gravity"),
    "fig6": (fig6, W, H + 90, "Fig. 6: maximum restitution of free MCC spheres against surface energy"),
}


def build_all(names=None, *, out, progress=sys.stderr) -> list[Path]:
    """Compute and render the figures (all, or ``names``) to ``out/figN.png``; progress on ``progress``.

    Raises
    ------
    ValueError
        An unknown figure name (before anything is computed) or a missing output directory.
    """
    import physics

    from .render import save_png

    names = list(FIGURES) if names is None else list(names)
    for name in names:
        if name not in FIGURES:
            raise ValueError(f"figure = {name!r} is not valid; valid values: {', '.join(FIGURES)}")
    out = Path(out)
    if not out.is_dir():
        raise ValueError(f"out = {str(out)!r} is not a directory")
    paths = []
    for k, name in enumerate(names, 1):
        build, w, h, what = FIGURES[name]
        t0 = time.perf_counter()
        if progress is not None:
            progress.write(f"[{k}/{len(names)}] {name}: computing ...")
            progress.flush()
        layout = build()
        t1 = time.perf_counter()
        text = {"Title": what, "Software": f"hkk-explorer physics {physics.__version__}",
                "Source": f"explorer figures --only {name}",
                "Description": "Antypov, Elliott & Hancock, Phys. Rev. E 84, 021303 (2011), regenerated from "
                               "the project's physics (physics.figure_data)"}
        path = save_png(layout, out / f"{name}.png", width=w, height=h, title=name, text=text)
        if progress is not None:
            progress.write(f" {t1 - t0:.1f} s, rendering {time.perf_counter() - t1:.1f} s -> {path}\n")
            progress.flush()
        paths.append(path)
    return paths
