"""Render Bokeh layouts to PNG files with Debian's headless Chromium (figures, screenshots).

The project's figures are Bokeh documents, so the PNGs in ``assets/`` are rendered by the same
browser that the tests drive: no extra plotting library. The page is written with inline resources
and every network request is refused, so rendering works offline.
"""

from __future__ import annotations

import struct
import tempfile
import zlib
from pathlib import Path

from .serving import launch_chromium

__all__ = ["save_png", "html_to_png", "BOKEH_READY", "png_text", "write_png_text"]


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


_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _chunks(data: bytes):
    """(type, body, start, end) of every chunk of a PNG file's bytes."""
    if not data.startswith(_PNG_SIGNATURE):
        raise ValueError("not a PNG file")
    i = len(_PNG_SIGNATURE)
    while i < len(data):
        (n,) = struct.unpack(">I", data[i:i + 4])
        kind = data[i + 4:i + 8]
        yield kind, data[i + 8:i + 8 + n], i, i + 12 + n
        i += 12 + n


def write_png_text(path, text: dict) -> Path:
    """Add ``text`` (keyword -> value, Latin-1) to the PNG at ``path`` as ``tEXt`` chunks after its header.

    PNG keywords are 1-79 Latin-1 characters; the standard ones include ``Title``, ``Software``,
    ``Source`` and ``Description``. Existing ``tEXt`` chunks with the same keywords are replaced.
    """
    path = Path(path)
    data = path.read_bytes()
    chunks = list(_chunks(data))
    keys = {k.encode("latin-1") for k in text}
    new = b""
    for key, value in text.items():
        k = key.encode("latin-1")
        if not 1 <= len(k) <= 79 or b"\0" in k:
            raise ValueError(f"key = {key!r} is not a PNG keyword; valid: 1 to 79 Latin-1 characters, no NUL")
        body = k + b"\0" + str(value).encode("latin-1", "replace")
        new += struct.pack(">I", len(body)) + b"tEXt" + body + struct.pack(">I", zlib.crc32(b"tEXt" + body))
    out = bytearray(_PNG_SIGNATURE)
    for kind, body, start, end in chunks:
        if kind == b"tEXt" and body.split(b"\0", 1)[0] in keys:
            continue
        out += data[start:end]
        if kind == b"IHDR":
            out += new
    path.write_bytes(bytes(out))
    return path


def png_text(path) -> dict:
    """The ``tEXt`` chunks of the PNG at ``path`` as keyword -> value."""
    out = {}
    for kind, body, _start, _end in _chunks(Path(path).read_bytes()):
        if kind == b"tEXt":
            k, _, v = body.partition(b"\0")
            out[k.decode("latin-1")] = v.decode("latin-1")
    return out


def save_png(obj, path, *, width: int = 900, height: int = 600, scale: float = 2.0, title: str = "figure",
             text: dict | None = None) -> Path:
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
    text : dict, optional
        Provenance written into the PNG's ``tEXt`` chunks (:func:`write_png_text`).
    """
    from bokeh.embed import file_html
    from bokeh.resources import INLINE

    html = file_html(obj, INLINE, title)
    with tempfile.TemporaryDirectory() as tmp:
        page_file = Path(tmp) / "figure.html"
        page_file.write_text(html, encoding="utf-8")
        png = html_to_png(page_file, path, width=width, height=height, scale=scale)
    return write_png_text(png, text) if text else png
