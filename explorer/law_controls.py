"""The damping-law selector and the selected law's parameter controls.

The selector lists :data:`physics.laws.LAWS` in registry order by label; the controls shown are the
selected law's :attr:`~physics.laws.DampingLaw.params` (``D`` for HKK, ``eta0`` for LAMMPS's
dashpots, ``eps0`` for the prescribed-eps laws), each labelled with its unit and tooltip from the
registry. Choosing another law keeps the eps at the traced (v, d): its parameter is calibrated to the
current law's eps there (:func:`explorer.law_store.calibrated`, in the worker pool in a server
session), so the new curve passes through the traced point and the overlay curve of that law becomes
the drawn one.
"""

from __future__ import annotations

import html
import math

import panel as pn

from physics import laws

from . import law_store
from .state import DashboardState
from .views import LABELS, Dashboard, apply_soon, html_pane, pool, served_doc

__all__ = ["LawControls", "SLIDER_DECADES"]

#: Decades either side of the calibrated value that an open-ended parameter's slider spans.
SLIDER_DECADES = 4.0


class LawControls:
    """Selector, parameter controls and the law's note, for one session's :class:`~explorer.views.Dashboard`."""

    def __init__(self, state: DashboardState, dash: Dashboard):
        self.state, self.dash = state, dash
        self.select = pn.widgets.Select(options={lw.label: n for n, lw in laws.LAWS.items()}, value=state.damping,
                                        width=260, margin=(4, 6), label="", css_classes=["damping-select"])
        self.note = html_pane("", css_classes=["hkk-note", "law-note"], width=310, margin=(0, 8))
        self.select.param.watch(self._on_select, "value")
        state.param.watch(self._on_state, "damping")
        state.param.watch(self._on_value, [n for n in laws.PARAMETER_NAMES if n in dash.controls])
        self._job: pool.Latest | None = None
        self._pending: str | None = None
        self.controls = [dash.controls[n].panel for n in laws.PARAMETER_NAMES if n in dash.controls]
        self.panel = pn.Column(self.select, *self.controls, self.note, margin=0)
        self._on_state(None)

    # ------------------------------------------------------------------ switching
    def _on_select(self, event):
        if event.new == self.state.damping or event.new is None:
            return
        self.switch(event.new)

    def _kw(self) -> dict:
        st = self.state
        return dict(damping=st.damping, criterion=st.criterion, E=st.E, nu=st.nu, rho=st.rho, d=st.d,
                    target=st.target, values=st.law_values(), v=st.v)

    def switch(self, name: str, *, source: tuple[str, dict] | None = None) -> None:
        """Select law ``name`` with its parameter calibrated to the current eps at the traced (v, d).

        ``source`` = ``(law, values)`` calibrates to that law's eps instead of the selected one's (a
        link that names a law but not its parameter: calibrated to the preset's HKK).
        """
        kw = self._kw()
        if source is not None:
            kw.update(damping=source[0], values=dict(source[1]))
        self._pending = name
        self._why = ("", "")
        if served_doc() is None:
            try:
                values = law_store.calibrated(name=name, **kw)
            except ValueError as exc:
                self._apply(name, None, str(exc))
                return
            self._apply(name, values, "")
            return
        if self._job is None:
            self._job = pool.Latest(pn.state.curdoc, lambda got: self._apply(*got), self._failed,
                                    lambda _flag: None, "Calibrating the law")
        self._job.start(_calibrate_or_say, name=name, **law_store.pool_kw(kw))

    def _failed(self, exc: Exception):
        if isinstance(exc, pool.StillComputing):
            self.note.object = f"<b>{html.escape(str(exc))}.</b>"
            return
        if self._pending is not None:
            self._apply(self._pending, None, str(exc))

    def _apply(self, name: str, values: dict | None, why: str) -> None:
        if self._pending != name:  # superseded by another choice
            return
        self._pending = None
        law = laws.get(name)
        update = {"damping": name}
        if values is not None:
            update.update({k: float(f"{x:.6g}") for k, x in values.items()})
        self._why = (name, why)  # the state's value of the law's parameter stays: the note says why
        apply_soon(lambda: self.state.param.update(**update))
        self.note.object = self._note_text(law)

    def close(self):
        if self._job is not None:
            self._job.close()

    # ------------------------------------------------------------------ showing the selected law
    _why = ("", "")  # (law, why its parameter was not calibrated on the last switch to it)

    def _note_text(self, law: laws.DampingLaw) -> str:
        text = f"{html.escape(law.label)}: {html.escape(law.reference)}. {html.escape(law.doc)}"
        name, why = self._why
        if why and name == law.name:
            text += (f"<br><b>Not calibrated to the previous law's \u03b5:</b> {html.escape(why)} "
                     "(the parameter keeps its value).")
        return text

    def _on_state(self, _event):
        st, law = self.state, self.state.law
        if self.select.value != st.damping:
            self.select.value = st.damping
        names = law.param_names
        for n in laws.PARAMETER_NAMES:
            ctl = self.dash.controls.get(n)
            if ctl is None:
                continue
            ctl.panel.visible = n in names
            if n not in names:
                continue
            p = next(q for q in law.params if q.name == n)
            sym, word = LABELS[n]
            ctl.slider.label = f"{sym} [{p.unit or '-'}]"
            ctl.tip.value = (f"{word} of {law.label}: {p.doc}. Valid range: {p.range_text}"
                             f"{' ' + p.unit if p.unit else ''}.")
            if p.hi == math.inf and n != "D":  # open-ended: the slider spans decades around the value
                self._centre(n)
        self.note.object = self._note_text(law)

    def _centre(self, n: str) -> None:
        """Let parameter ``n``'s log slider span :data:`SLIDER_DECADES` either side of its value."""
        st, ctl = self.state, self.dash.controls[n]
        x = getattr(st, n)
        lo_b, hi_b = st.param[n].bounds
        centre = math.log10(x) if x > 0 else 0.0
        lo = max(centre - SLIDER_DECADES, math.log10(lo_b) if lo_b > 0 else -30.0)
        hi = min(centre + SLIDER_DECADES, math.log10(hi_b))
        ctl._lo = lo
        ctl.slider.param.update(start=lo, end=hi)
        ctl._on_state(None)

    def _on_value(self, event):
        """A value beyond its open-ended slider's ends (a calibration, a typed entry): the slider recentres."""
        n = event.name
        ctl = self.dash.controls[n]
        p = next((q for q in self.state.law.params if q.name == n), None)
        if p is None or p.hi != math.inf or n == "D" or event.new <= 0:
            return
        pos = math.log10(event.new)
        if not (ctl.slider.start <= pos <= ctl.slider.end):
            self._centre(n)


def _calibrate_or_say(*, name: str, **kw):
    """``(name, values, "")`` or ``(name, None, why)``: a pool job's answer (no exception crosses)."""
    try:
        return name, law_store.calibrated(name=name, **kw), ""
    except ValueError as exc:
        return name, None, str(exc)
