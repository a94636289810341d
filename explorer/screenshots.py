"""``python3 -m explorer.screenshots``: write ``assets/dashboard.png`` and ``assets/dashboard-teaching.png``.

Serves the dashboard on a free localhost port and photographs it with Debian's Chromium.
"""

from __future__ import annotations

import sys

from .serving import ROOT, launch_chromium, served, wait_for_curves

VIEWPORT = {"width": 1500, "height": 1180}


def main() -> int:
    from playwright.sync_api import sync_playwright

    out = ROOT / "assets"
    out.mkdir(exist_ok=True)
    with served() as url, sync_playwright() as p:
        browser = launch_chromium(p)
        page = browser.new_page(viewport=VIEWPORT, device_scale_factor=1)
        shots = (("?E=6e10&v=0.1", "dashboard.png", False),
                 ("?E=6e10&v=0.1&teaching=true", "dashboard-teaching.png", True))
        for query, name, open_help in shots:
            page.goto(url + query)
            wait_for_curves(page)
            if open_help:
                page.get_by_text("What am I seeing?").click()
            page.wait_for_timeout(1500)
            page.screenshot(path=str(out / name), full_page=True)
            print(out / name)
        browser.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
