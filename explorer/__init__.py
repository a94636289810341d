"""hkk-explorer's dashboard: a served Panel app over the :mod:`physics` backend.

Layers, each reading only the one before:

* :mod:`explorer.state`  -- one ``param.Parameterized`` class holding every control (bounds, docs);
* :mod:`explorer.store`  -- cached calls into the physics backend, nothing else;
* :mod:`explorer.views`  -- Bokeh figures updated in place, plus the widgets;
* :mod:`explorer.clientside` -- the one piece of JavaScript (Table II rescaling while a slider moves);
* :mod:`explorer.app`    -- ``create_app()``; ``panel serve explorer/app.py`` works;
* :mod:`explorer.cli`    -- ``explorer serve``;
* :mod:`explorer.serving`, :mod:`explorer.screenshots` -- a served subprocess + Chromium for tests,
  benchmarks and ``python3 -m explorer.screenshots``.

Nothing is built at import time.
"""
