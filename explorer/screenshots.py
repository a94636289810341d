"""``python3 -m explorer.screenshots``: write the dashboard's pictures in ``assets/``.

``dashboard.png``, ``dashboard-projector.png`` (projector mode), ``dashboard-physics.png`` (the
ball-drop and cohesion views on, 1 mm spheres, gamma = 10 mJ/m^2), ``animation.png`` (the
animated collision, paused just after separation), ``tour-fig3.png`` and ``tour-table3.png`` (two
guided-tour steps), and the first screen at each size of :data:`SCREENS` (``screen-WxH.png``;
``--screens`` writes only those). Serves the dashboard on a free localhost port and photographs it with Debian's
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


#: The screens a lecture or a student uses: (width, height, query, file name); the first screen only.
SCREENS = ((1920, 1080, "", "screen-1920x1080.png"), (1366, 768, "", "screen-1366x768.png"),
           (1280, 720, "", "screen-1280x720.png"), (1024, 768, "", "screen-1024x768.png"),
           (1024, 768, "?projector=true", "screen-1024x768-projector.png"), (390, 844, "", "screen-390x844.png"))


def screens(url: str, browser, out) -> None:
    """The dashboard's first screen at each of :data:`SCREENS` (the default view)."""
    for w, h, query, name in SCREENS:
        page = browser.new_page(viewport={"width": w, "height": h}, device_scale_factor=1)
        page.goto(url + query)
        wait_for_curves(page)
        page.wait_for_timeout(1500)
        page.screenshot(path=str(out / name))
        print(out / name)
        page.close()


def main(argv=None) -> int:
    import argparse

    from playwright.sync_api import sync_playwright

    ap = argparse.ArgumentParser(prog="python3 -m explorer.screenshots",
                                 description="Write the dashboard's pictures in assets/ (serves the dashboard on a "
                                             "free localhost port, photographs it with Debian's Chromium).")
    ap.add_argument("--screens", action="store_true", help="only the first screen at each supported size")
    args = ap.parse_args(argv)
    if args.screens:
        out = ROOT / "assets"
        with served(timeout=240) as url, sync_playwright() as p:
            browser = launch_chromium(p)
            screens(url, browser, out)
            browser.close()
        return 0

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
        screens(url, browser, out)
        browser.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
