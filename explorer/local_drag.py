"""A slider's drag stays in the browser; its release tells the server where it ended.

The page follows a drag by itself (:mod:`explorer.clientside`: the Table II rescale, the trace and
the animation from the tables) and the server recomputes on ``value_throttled`` only. BokehJS
would still send the server every ``value`` of the drag, one message per frame: the server parses
it and Panel runs its widget machinery for it (about 5 ms of server CPU per frame measured, so a
class of students dragging at 60 frames a second would keep a core busy for nothing).

:data:`LOCAL_DRAG_JS` changes BokehJS's slider view once per page: a ``slide`` sets ``value`` in
the browser only (``{sync: false}``: every callback of the page runs as before), and the ``change``
that ends it (release, key press, click on the bar: noUiSlider ends each of them so) sends the final
``value`` and ``value_throttled`` together, in one message (the server handles one where a drag's
last frame and its release made two). The server's record of the slider is
therefore the browser's after every release. ``window.__hkk_local_slides`` counts the slides kept in
the browser, for the tests.

On every change of its ``value`` BokehJS's slider view rebuilds its noUiSlider from all of its options
(range, steps, format, pips, tooltips) and puts the handle at the value: ~0.5 ms of the frame in
which a dragged handle moves, for a handle that is there already. A value that comes from the handle
(a slide, its release) leaves the noUiSlider as it is; any other change of the value (the server's,
a preset's, a typed entry's) rebuilds it as before. Each slider view counts its rebuilds in
``__hkk_rebuilds``, for the tests. In the same way a value from the handle rewrites the text of
the value in the slider's title, where BokehJS empties the title and builds it again.
"""

from __future__ import annotations

from bokeh.models import CustomJS

__all__ = ["LOCAL_DRAG_JS", "install"]

#: JS (CustomJS body): wrap ``_slide`` and ``_change`` of BokehJS's ``AbstractSliderView`` (once per page).
LOCAL_DRAG_JS = """
const view = Bokeh.require('models/widgets/sliders/abstract_slider').AbstractSliderView.prototype;
if (!view.__hkk_local) {
  window.__hkk_local_slides = 0;
  // a value the handle sits at already: set in the browser only, with nothing of the slider rebuilt
  const from_handle = (v, attrs) => {
    v.__hkk_from_handle = true;
    try { v.model.setv(attrs, {sync: false}); } finally { v.__hkk_from_handle = false; }
  };
  view._slide = function (values) {
    window.__hkk_local_slides += 1;
    this.__hkk_slid = true;
    from_handle(this, {value: this._calc_from(values)});
  };
  const change = view._change;
  view._change = function (values) {
    if (!this.__hkk_slid) { change.call(this, values); return; }
    this.__hkk_slid = false;
    const value = this._calc_from(values);
    from_handle(this, {value, value_throttled: value});
    // the server has seen none of the drag: the value it ends on and the release, in one message
    const {properties} = this.model;
    this.model._push_changes([[properties.value, undefined, value],
                              [properties.value_throttled, undefined, value]], true);
  };
  const rebuild = view._update_slider;
  view._update_slider = function () {
    if (this.__hkk_from_handle) { return; }
    this.__hkk_rebuilds = (this.__hkk_rebuilds || 0) + 1;
    rebuild.call(this);
  };
  const title = view._update_title;
  view._update_title = function () {
    const shown = this.__hkk_from_handle && this.title_el ? this.title_el.querySelector('.bk-slider-value') : null;
    if (shown === null) { title.call(this); return; }
    shown.textContent = this._calc_to().start.map((v) => this.pretty(v)).join(' .. ');
  };
  view.__hkk_local = true;
}
"""


def install(model) -> None:
    """Run :data:`LOCAL_DRAG_JS` once ``model`` (a figure: any laid-out one of the page will do) is laid out."""
    model.js_on_change("inner_width", CustomJS(code=LOCAL_DRAG_JS))
