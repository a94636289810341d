"""Render Bokeh layouts to PNG files with Debian's headless Chromium (figures, screenshots).

The project's figures are Bokeh documents, so the PNGs in ``assets/`` are rendered by the same
browser that the tests drive: no extra plotting library. The page is written with inline resources
and every network request is refused, so rendering works offline.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from .serving import launch_chromium

__all__ = ["save_png", "html_to_png", "BOKEH_READY"]


#: JS: a Bokeh document is on the page and laid out.
BOKEH_READY = ("() => window.Bokeh && Bokeh.documents.length > 0 && "
               "document.querySelectorAll('.bk-Canvas, canvas, .bk-root, div').length > 0")


def html_to_png(html_path, png_path, *, width: int = 900, height: int = 600, scale: float = 2.0,
                ready: str = BOKEH_READY, settle_ms: int = 400) -> Path:
    """Photograph a local HTML file (full page) with every non-``file:``/``data:`` request refused.

    Parameters
    ----------
    html_path, png_path : str or Path
        The page and the PNG to write.
    width, height : int
        Viewport in CSS pixels.
    scale : float
        Device pixel ratio (2 gives crisp text).
    ready : str
        JS predicate that is true once the page has drawn what is to be photographed.
    settle_ms : int
        Extra wait after ``ready`` for the last paint.
    """
    from playwright.sync_api import sync_playwright

    png_path = Path(png_path)
    png_path.parent.mkdir(parents=True, exist_ok=True)
    with sync_playwright() as p:
        browser = launch_chromium(p)
        try:
            page = browser.new_page(viewport={"width": width, "height": height}, device_scale_factor=scale)
            page.route("**/*", lambda r: r.continue_() if r.request.url.startswith(("file:", "data:"))
                       else r.abort())
            page.goto(Path(html_path).resolve().as_uri())
            page.wait_for_function(ready)
            page.wait_for_timeout(settle_ms)
            page.screenshot(path=str(png_path), full_page=True)
        finally:
            browser.close()
    return png_path


def save_png(obj, path, *, width: int = 900, height: int = 600, scale: float = 2.0, title: str = "figure") -> Path:
    """Write ``obj`` (a Bokeh model or layout) to ``path`` as a PNG (see :func:`html_to_png`).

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

    html = file_html(obj, INLINE, title)
    with tempfile.TemporaryDirectory() as tmp:
        page_file = Path(tmp) / "figure.html"
        page_file.write_text(html, encoding="utf-8")
        return html_to_png(page_file, path, width=width, height=height, scale=scale)
