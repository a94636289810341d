"""The "Use in a DEM code" card: the LAMMPS (or LIGGGHTS) lines for the current state, with a copy button.

The lines come from :func:`physics.dem.dem_run` for the current material, diameter, target, end
criterion and damping law at the traced velocity (time step for velocity Verlet over ``v/10 .. 10 v``,
relative error 1e-3). HKK (eq. 5) is LAMMPS's ``damping viscoelastic`` with D; a law that is itself a
LAMMPS damping model gets that model, its coefficient calibrated to the law's eps at the traced v
(the law's own parameter, found back by the root); a law with no LAMMPS model is named and refused.
The card computes only while open; in a served session the computation (a bounded velocity-Verlet
error search, ~0.5 s) runs on a worker thread and the result is applied on the document's next tick,
so a slider move never waits for it. A refused state (a target with no DEM counterpart) shows the
reason and keeps the last good lines.
"""

from __future__ import annotations

import html
import threading

import panel as pn

import physics
from physics import laws
from physics.dem import DEM_TARGETS, dem_run, engine_note, lammps_laws

from .state import DashboardState, format_html
from .theme import CODE_CSS, CSS
from .views import card, html_pane, served_doc

__all__ = ["DemCard", "DEM_TOL"]

#: Relative error of eps the advised time step keeps (the card's fixed choice; the CLI takes --tol).
DEM_TOL = 1e-3


class DemCard:
    """Card with the engine's input lines for the current state (updates with the sliders)."""

    depends = ("E", "nu", "rho", "D", "d", "target", "criterion", "v", "damping", "eta0", "eps0")

    def __init__(self, state: DashboardState):
        self.state = state
        self.computed = 0
        self._gen = 0
        self.engine = pn.widgets.RadioButtonGroup(options={"LAMMPS": "lammps", "LIGGGHTS": "liggghts"},
                                                  value="lammps", color="primary", variant="outline",
                                                  margin=(4, 8))
        self.code = pn.widgets.TextAreaInput(value="", disabled=True, height=150, sizing_mode="stretch_width",
                                             margin=(4, 8),
                                             stylesheets=[CODE_CSS])
        self.copy = pn.widgets.Button(label="Copy the lines", color="primary", width=150, margin=(4, 8))
        self.copy.js_on_click(args={"src": self.code},
                              code="navigator.clipboard && navigator.clipboard.writeText(src.value)")
        self.summary = html_pane("", sizing_mode="stretch_width", margin=(0, 8), name="dem_summary")
        self.message = html_pane("", visible=False, sizing_mode="stretch_width", margin=(0, 8))
        self.panel = card(
            pn.Row(self.engine, self.copy, margin=0), self.code, self.summary, self.message,
            title="Use in a DEM code \u2014 LAMMPS input for this collision", collapsed=True, stylesheets=[CSS],
            name="dem_card")
        state.param.watch(lambda *_e: self.refresh(), list(self.depends))
        self.engine.param.watch(lambda *_e: self.refresh(), "value")
        self.panel.param.watch(lambda e: self.refresh() if not e.new else None, "collapsed")
        self.refresh()

    def _args(self) -> dict:
        st = self.state
        args = dict(engine=self.engine.value, target=st.target, E=st.E, nu=st.nu, rho=st.rho, d=st.d, v_at=st.v,
                    tol=DEM_TOL, criterion=st.criterion)
        if st.damping == laws.DEFAULT:
            return {**args, "D": st.D}
        return {**args, "damping": st.damping, "law_kw": st.law_kw()}

    def refresh(self):
        """Recompute if open: at once outside a server, on a worker thread inside one."""
        if self.panel.collapsed:
            return
        args = self._args()
        if args["target"] not in DEM_TARGETS:
            self._fail(ValueError(f"target = {args['target']!r} has no DEM counterpart: LAMMPS and LIGGGHTS "
                                  f"particles are spheres; choose {', '.join(DEM_TARGETS)}"))
            return
        if args.get("D") == 0.0:
            self._fail(ValueError("D = 0: an elastic contact needs no damping coefficient"))
            return
        if "law_kw" in args and args["damping"] not in lammps_laws():
            law = laws.get(args["damping"])
            self._fail(ValueError(f"damping = {law.label} is not a LAMMPS damping model; valid: "
                                  f"{', '.join(laws.get(n).label for n in (laws.DEFAULT, *lammps_laws()))}"))
            return
        self._gen += 1
        gen = self._gen
        doc = served_doc()
        if doc is None:
            self._apply(gen, *self._compute(args))
            return

        def work():
            result = self._compute(args)
            doc.add_next_tick_callback(lambda: self._apply(gen, *result))

        threading.Thread(target=work, daemon=True, name="dem-card").start()

    def _compute(self, args):
        try:
            law_kw = args.pop("law_kw", None)
            if law_kw is not None:  # the LAMMPS model of the selected law, calibrated to its own eps at v
                args["eps"] = float(physics.collide([args["v_at"]], E=args["E"], nu=args["nu"], rho=args["rho"],
                                                    d=args["d"], target=args["target"], criterion=args["criterion"],
                                                    **law_kw).eps[0])
            return dem_run(**args), None
        except Exception as exc:  # noqa: BLE001 - shown in the card, the last good lines stay
            return None, exc

    def _fail(self, exc):
        self.message.object = (f"<div class='hkk-alert'><b>No DEM input for this state; showing the last good "
                               f"one.</b> {html.escape(str(exc))}</div>")
        self.message.visible = True

    @staticmethod
    def _coefficient(run) -> str:
        f = format_html
        if not run.calibrated:  # D given: only eq. 5 (LAMMPS's viscoelastic) reads it
            return f"D = {f(run.D, 6)} Pa s &rarr; damping coefficient D/m<sub>eff</sub> = {f(run.coeff, 6)} 1/(m s)"
        unit = f" {html.escape(run.coeff_unit)}" if run.coeff_unit else ""
        return (f"damping {html.escape(run.damping)} with {html.escape(run.coeff_name)} = {f(run.coeff, 6)}{unit}, "
                f"calibrated to the selected law's &epsilon; at the traced v")

    def _apply(self, gen, run, exc):
        if gen != self._gen:  # a newer state is on its way
            return
        if exc is not None:
            self._fail(exc)
            return
        self.computed += 1
        self.run = run
        self.message.visible = False
        self.code.value = run.lines
        f = format_html
        self.summary.object = (
            f"<div class='hkk-note' style='line-height:1.45'>"
            f"<b>{html.escape(engine_note(run.engine))}</b>; units si; {self._coefficient(run)}. Time step {f(run.dt, 4)} s: "
            f"{f(run.steps_per_collision, 4)} steps in the shortest collision of {f(run.v[0], 3)}&ndash;"
            f"{f(run.v[-1], 3)} m/s keep |&epsilon;<sub>DEM</sub>/&epsilon; &minus; 1| &le; {DEM_TOL:g} "
            f"(velocity Verlet, any start phase). At v = {f(run.v_at, 4)} m/s: &epsilon; = {f(run.eps, 6)} "
            f"(model), {f(run.eps_engine, 6)} (the DEM code at this step).<br>{html.escape(run.size_note)}</div>")
