"""The served page's Content-Security-Policy: no inline event handler, no ``javascript:`` URL, no
script from another origin.

Every HTML response gets a fresh random nonce, written into each of its ``<script>`` tags and into
``script-src``. A nonce in ``script-src`` makes the browser refuse every inline event handler
(``<img onerror=...>``) and ``javascript:`` URL, whatever text reaches the page, while the page's
own scripts run: Bokeh's two inline scripts (one embeds the session's document) and the scripts
Panel's module shim inserts, which copy the nonce of the page's first script (a hash per script
would miss those). ``'unsafe-eval'`` stays: BokehJS compiles the page's ``CustomJS`` callbacks and
tick formatters with ``new Function``. Styles stay inline (Bokeh and Panel style every component
that way; a style cannot run script).
"""

from __future__ import annotations

import re
import secrets

from tornado.web import OutputTransform

__all__ = ["ContentSecurityPolicy", "add_nonce", "policy", "FIXED_DIRECTIVES"]

#: Every directive but ``script-src`` (the same for every response).
FIXED_DIRECTIVES = (
    "default-src 'self'",
    "style-src 'self' 'unsafe-inline'",
    "img-src 'self' data: blob:",
    "font-src 'self' data:",
    "connect-src 'self'",
    "object-src 'none'",
    "base-uri 'none'",
    "form-action 'self'",
)

_SCRIPT_TAG = re.compile(rb"<script\b", re.I)


def policy(nonce: str) -> str:
    """The Content-Security-Policy header value for a page whose scripts carry ``nonce``."""
    return "; ".join([f"script-src 'self' 'nonce-{nonce}' 'unsafe-eval'", *FIXED_DIRECTIVES])


def add_nonce(page: bytes, nonce: str) -> bytes:
    """``page`` with ``nonce="..."`` in every ``<script`` tag."""
    return _SCRIPT_TAG.sub(b'<script nonce="' + nonce.encode() + b'"', page)


class ContentSecurityPolicy(OutputTransform):
    """Tornado output transform: every HTML response gets a nonce in its scripts and :func:`policy`.

    Install with ``transforms=[ContentSecurityPolicy]`` (a Tornado application setting that
    ``panel.serve`` passes on). Bokeh's and Panel's pages are written in one piece, so the first
    chunk is the whole page; the scripts of any later chunk would be refused (none are sent).
    """

    def transform_first_chunk(self, status_code, headers, chunk, finishing):
        if headers.get("Content-Type", "").startswith("text/html"):
            nonce = secrets.token_urlsafe(18)
            chunk = add_nonce(chunk, nonce)
            headers["Content-Security-Policy"] = policy(nonce)
            if "Content-Length" in headers:
                headers["Content-Length"] = str(len(chunk))
        return status_code, headers, chunk
