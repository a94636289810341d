"""A page shared by the browser tests of a module that start on the same view (a page load costs
seconds; the page's own reset a fraction of one)."""

from __future__ import annotations


class SharedPage:
    """One page for the tests of a module that start on the same view: opened once, then brought
    back between tests by the page's own reset (a button), to exactly what it showed when opened.

    ``open_page(page)`` opens the view on a new page and returns it; ``shown_js`` reads what the
    view shows, ``same_js(want)`` is true when it shows ``want`` again; ``reset`` names the button;
    ``clean(page)`` is false once the page recorded an error (it is then opened anew, as it is when
    the reset does not bring it back within 10 s: a test changed what the reset keeps, or navigated).
    """

    def __init__(self, context, open_page, shown_js, same_js, reset, clean):
        self.context, self.open_page, self.shown_js, self.same_js = context, open_page, shown_js, same_js
        self.reset, self.clean, self.page = reset, clean, None

    def get(self):
        page = self.page
        if page is not None and self._restored(page):
            return page
        if page is not None:
            page.close()
        self.page = self.open_page(self.context.new_page())
        self.viewport, self.shown = self.page.viewport_size, self.page.evaluate(self.shown_js)
        return self.page

    def _restored(self, page):
        if page.is_closed() or not self.clean(page):
            return False
        if page.viewport_size != self.viewport:
            page.set_viewport_size(self.viewport)
        if not page.evaluate(self.same_js, self.shown):
            page.get_by_text(self.reset, exact=True).click()
            try:
                page.wait_for_function(self.same_js, arg=self.shown, timeout=10_000)
            except Exception:  # noqa: BLE001 - the reset does not bring it back: a new page does
                return False
        return self.clean(page)
