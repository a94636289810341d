"""hkk-explorer's dashboard: a served Panel app over the :mod:`physics` backend.

Layers, each reading only the one before:

* :mod:`explorer.state`  -- one ``param.Parameterized`` class holding every control (bounds, docs);
* :mod:`explorer.store`  -- cached calls into the physics backend, nothing else;
* :mod:`explorer.theme`, :mod:`explorer.figures` -- the one look (colours, fonts, card, stylesheet) and
  the figure builders shared by the served page and the static export (:mod:`explorer.export`);
* :mod:`explorer.views`  -- Bokeh figures updated in place, plus the widgets;
* :mod:`explorer.clientside` -- the one piece of JavaScript (Table II rescaling while a slider moves);
* :mod:`explorer.app`    -- ``create_app()``; ``panel serve explorer/app.py`` works;
* :mod:`explorer.cli`    -- ``explorer serve``, ``explorer export``, ``explorer figures``
  (:mod:`explorer.paper_figures`: the paper's Figs. 1-6 from :mod:`physics.figure_data`);
* :mod:`explorer.serving`, :mod:`explorer.screenshots` -- a served subprocess + Chromium for tests,
  benchmarks and ``python3 -m explorer.screenshots``.

Nothing is built at import time.
"""
