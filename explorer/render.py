"""Render Bokeh layouts to PNG files with Debian's headless Chromium (figures, screenshots).

The project's figures are Bokeh documents, so the PNGs in ``assets/`` are rendered by the same
browser that the tests drive: no extra plotting library. The page is written with inline resources
and every network request is refused, so rendering works offline.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from .serving import launch_chromium

__all__ = ["save_png"]


def save_png(obj, path, *, width: int = 900, height: int = 600, scale: float = 2.0, title: str = "figure") -> Path:
    """Write ``obj`` (a Bokeh model or layout) to ``path`` as a PNG.

    Parameters
    ----------
    obj : bokeh.model.Model
        What to draw.
    path : str or Path
        Output PNG.
    width, height : int
        Viewport in CSS pixels.
    scale : float
        Device pixel ratio (2 gives crisp text).
    """
    from bokeh.embed import file_html
    from bokeh.resources import INLINE
    from playwright.sync_api import sync_playwright

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    html = file_html(obj, INLINE, title)
    with tempfile.TemporaryDirectory() as tmp:
        page_file = Path(tmp) / "figure.html"
        page_file.write_text(html, encoding="utf-8")
        with sync_playwright() as p:
            browser = launch_chromium(p)
            try:
                page = browser.new_page(viewport={"width": width, "height": height}, device_scale_factor=scale)
                page.route("**/*", lambda r: r.continue_() if r.request.url.startswith(("file:", "data:"))
                           else r.abort())
                page.goto(page_file.as_uri())
                page.wait_for_function(
                    "() => window.Bokeh && Bokeh.documents.length > 0 && "
                    "document.querySelectorAll('.bk-Canvas, canvas, .bk-root, div').length > 0"
                )
                page.wait_for_timeout(400)
                page.screenshot(path=str(path), full_page=True)
            finally:
                browser.close()
    return path
