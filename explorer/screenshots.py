"""``python3 -m explorer.screenshots``: write the dashboard's pictures in ``assets/``.

``dashboard.png``, ``dashboard-projector.png`` (projector mode), ``dashboard-physics.png`` (the
ball-drop and cohesion views on, 1 mm spheres, gamma = 10 mJ/m^2), ``animation.png`` (the
animated collision, paused just after separation), ``tour-fig3.png`` and ``tour-table3.png`` (two
guided-tour steps). Serves the dashboard on a free localhost port and photographs it with Debian's
Chromium.
"""

from __future__ import annotations

import sys

from .serving import ROOT, launch_chromium, served, wait_for_curves

VIEWPORT = {"width": 1500, "height": 1180}
#: JS: the animation is ready (frames loaded, first frame drawn).
ANIM_READY = ("() => window.__hkk_keys && Bokeh.documents[0].get_model_by_name('anim_frames').data.t.length > 10")


def _card(page, title: str):
    """The Panel card whose header reads ``title``."""
    return page.locator(".card").filter(has=page.get_by_text(title, exact=False)).last


def main() -> int:
    from playwright.sync_api import sync_playwright

    out = ROOT / "assets"
    out.mkdir(exist_ok=True)
    with served() as url, sync_playwright() as p:
        browser = launch_chromium(p)
        page = browser.new_page(viewport=VIEWPORT, device_scale_factor=1)
        shots = (("?E=6e10&v=0.1", "dashboard.png", False),
                 ("?E=6e10&v=0.1&projector=true", "dashboard-projector.png", False),
                 ("?gravity=true&gamma=0.01&d=0.001", "dashboard-physics.png", False))
        for query, name, open_help in shots:
            page.goto(url + query)
            wait_for_curves(page)
            if open_help:
                page.get_by_text("What am I seeing?").click()
            page.wait_for_timeout(1500)
            page.screenshot(path=str(out / name), full_page=True)
            print(out / name)
        # the animation of Fig. 1's eps = 0.5 collision, just after the bodies separate
        page.goto(url + "?tour=fig1")
        wait_for_curves(page)
        page.wait_for_function(ANIM_READY)
        page.evaluate("() => { const d = Bokeh.documents[0]; const m = d.get_model_by_name('anim_meta').data;"
                      " d.get_model_by_name('anim_time').value = m.t_end[0] + 0.06; }")
        page.wait_for_timeout(800)
        _card(page, "Animation").screenshot(path=str(out / "animation.png"))
        print(out / "animation.png")
        for key in ("fig3", "table3"):
            page.goto(url + f"?tour={key}")
            wait_for_curves(page)
            page.get_by_text("Try next").wait_for()
            page.wait_for_timeout(1500)
            page.screenshot(path=str(out / f"tour-{key}.png"), clip={"x": 0, "y": 0, "width": 1500, "height": 1000})
            print(out / f"tour-{key}.png")
        browser.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
