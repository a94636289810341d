"""The smallest app with the dashboard's update path, for ``bench_latency.py --floor``.

One log slider and one 400-point line whose data the server replaces on release. Environment:
``HKK_FLOOR_KIND`` = ``bokeh`` (a plain Bokeh document, run by ``bokeh serve``) or ``panel`` (a Panel
slider, run by ``panel serve``); ``HKK_FLOOR_FIX`` = ``1`` applies :func:`explorer.transport.configure`.
"""

import os

import numpy as np
from bokeh.models import ColumnDataSource
from bokeh.plotting import figure

if os.environ.get("HKK_FLOOR_FIX") == "1":
    from explorer.transport import configure

    configure()

V = np.geomspace(1e-6, 1e3, 400)
src = ColumnDataSource(data={"v": V, "eps": np.ones(400)}, name="curves")
base = ColumnDataSource(data={"E": [6e9]}, name="curve_base")
fig = figure(width=540, height=360, x_axis_type="log", y_axis_type="log")
fig.tags = [base]  # in the document without a renderer
fig.line("v", "eps", source=src, name="eps_curve")


def update(x):
    E = float(f"{10 ** x:.3g}")
    src.data = {"v": V * E / 6e9, "eps": np.linspace(0.1, 1.0, 400)}
    base.data = {"E": [E]}


if os.environ.get("HKK_FLOOR_KIND", "panel") == "bokeh":
    from bokeh.io import curdoc
    from bokeh.layouts import row
    from bokeh.models import Slider

    slider = Slider(title="E [Pa]", start=6, end=12, value=9.78, step=0.01)
    slider.on_change("value_throttled", lambda _a, _o, new: update(new))
    curdoc().add_root(row(slider, fig))
else:
    import panel as pn

    pn.extension()
    slider = pn.widgets.FloatSlider(name="E [Pa]", start=6, end=12, value=9.78, step=0.01)

    def on_release(event):
        with pn.io.hold():
            update(event.new)

    slider.param.watch(on_release, "value_throttled")
    pn.Row(slider, pn.pane.Bokeh(fig)).servable()
