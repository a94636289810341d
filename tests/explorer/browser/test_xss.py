"""No script from a link or a typed entry, in a real browser; the served page's Content-Security-Policy.

One page load carries payloads in every link parameter at once (and as keys); one page takes
every payload in a typed entry. Each time: no dialog opens, no element of the payload is in
the DOM (shadow roots included), no inline script was even attempted (the policy reports none: the
text was escaped, not merely blocked), and the banner or the message under the entry shows the
text literally.
"""

from __future__ import annotations

import math
import random
import urllib.request
from urllib.parse import urlencode

import pytest
from playwright.sync_api import expect as expect_ui

from explorer.serving import CURVE_JS, wait_for_curves
from explorer.state import URL_PARAMETERS, DashboardState, format_si, read_link, shown

from tests.explorer.test_links import PAYLOADS

pytestmark = pytest.mark.ui

#: The payloads every test run loads: the reported one, a script tag and an attribute breakout, in one
#: page load, spread over the link parameters; each payload alone in every parameter is an exhaustive case
#: (every payload is still refused by name in every parameter in tests/explorer/test_links.py).
REPRESENTATIVE = (PAYLOADS[0], PAYLOADS[2], PAYLOADS[4])
LINK_CASES = [pytest.param(REPRESENTATIVE, id="representative")] + [
    pytest.param((p,), marks=pytest.mark.exhaustive, id=p) for p in PAYLOADS]

#: Elements or attributes a payload could leave behind, searched through every shadow root.
INJECTED_JS = """() => { const found = [];
  const walk = (root) => { for (const e of root.querySelectorAll('*')) {
      const t = e.tagName.toLowerCase();
      if (['img', 'iframe', 'details', 'object', 'embed'].includes(t)) found.push(t);
      if (t === 'svg' && e.getAttribute('onload') !== null) found.push('svg onload');
      if (t === 'a' && (e.getAttribute('href') || '').toLowerCase().startsWith('javascript')) found.push('a js');
      if (t === 'script' && (e.textContent || '').includes('alert(')) found.push('script');
      for (const a of e.attributes) if (a.name.startsWith('on')) found.push(t + ' ' + a.name);
      if (e.shadowRoot) walk(e.shadowRoot); } };
  walk(document); return found; }"""

#: Every piece of text on the page, shadow roots included (inner_text stops at them).
TEXT_JS = """() => { const out = [];
  const walk = (root) => { for (const e of root.querySelectorAll('*')) {
      if (e.shadowRoot) walk(e.shadowRoot);
      for (const n of e.childNodes) if (n.nodeType === 3) out.push(n.textContent); } };
  walk(document); return out.join(' '); }"""


@pytest.fixture
def guarded(app_page):
    """app_page recording dialogs (dismissed) and Content-Security-Policy violations."""
    app_page.dialogs = []
    app_page.on("dialog", lambda d: (app_page.dialogs.append(d.message), d.dismiss()))
    app_page.add_init_script("window.__csp = []; document.addEventListener('securitypolicyviolation',"
                             " e => window.__csp.push(e.violatedDirective + ' ' + e.blockedURI));")
    return app_page


def _banner_text(page, needle):
    page.wait_for_function(f"(n) => ({TEXT_JS})().includes(n)", arg=needle, timeout=20_000)
    return page.evaluate(TEXT_JS)


def _assert_clean(page):
    page.wait_for_timeout(150)  # a handler on a broken image would fire by now
    assert page.dialogs == []
    assert page.evaluate(INJECTED_JS) == []
    assert page.evaluate("() => window.__csp") == []
    assert not [e for e in page.errors if "Content Security Policy" in e]


@pytest.mark.parametrize("payloads", LINK_CASES)
def test_payloads_in_the_link_parameters_run_nothing_and_are_shown_as_text(guarded, server_url, payloads):
    """One page load: the payloads in turn in every link parameter, each also as a key."""
    given = {k: payloads[i % len(payloads)] for i, k in enumerate(URL_PARAMETERS)}
    query = urlencode({**given, "teaching": payloads[0], **{p: "1" for p in payloads}})
    guarded.goto(server_url + "?" + query)
    data = wait_for_curves(guarded)
    text = _banner_text(guarded, "Some link parameters were refused")
    for key, payload in given.items():  # each parameter named, its value shown as the text it is
        assert f"{key} = {shown(payload)}" in text or f"{key} = {shown(payload.strip(), quote=False)}" in text
    for payload in payloads:
        assert f"{shown(payload)} is not a link parameter" in text
    assert all(math.isfinite(x) for x in data["eps"])  # the page keeps working on its defaults
    _assert_clean(guarded)


@pytest.mark.parametrize("payloads", [REPRESENTATIVE, pytest.param(PAYLOADS, marks=pytest.mark.exhaustive)],
                         ids=["representative", "all"])
def test_payloads_typed_into_every_entry_run_nothing_and_are_shown_as_text(guarded, server_url, payloads):
    """Each payload into the E box, and each into one other box (every payload into every box:
    tests/explorer/test_links.py, without a browser)."""
    guarded.goto(server_url)
    before = wait_for_curves(guarded)
    others = ("D", "d", "rho", "gamma", "v")
    typed = [("E", p) for p in payloads] + [(others[i % len(others)], p) for i, p in enumerate(payloads)]
    for name in dict.fromkeys(n for n, _ in typed):
        box = guarded.locator(f".entry-{name} input")
        for payload in (p for n, p in typed if n == name):
            box.fill(payload)
            box.press("Enter")
            _banner_text(guarded, f"{name} = {shown(payload)} is not a number")
    _assert_clean(guarded)
    assert guarded.evaluate(CURVE_JS)["v"] == before["v"]  # nothing applied
    box = guarded.locator(".entry-E input")  # a valid entry applies and the address bar follows
    box.fill("2e10")
    box.press("Enter")
    guarded.wait_for_function("() => location.search.includes('E=20000000000.0')")
    assert read_link(guarded.evaluate("() => location.search")).values["E"] == 2e10


def test_served_page_has_a_policy_that_blocks_inline_handlers_and_still_renders(guarded, server_url):
    response = guarded.goto(server_url)
    csp = response.headers["content-security-policy"]
    assert "'unsafe-inline'" not in csp.split("script-src")[1].split(";")[0] and "'nonce-" in csp
    assert "object-src 'none'" in csp
    data = wait_for_curves(guarded)
    assert len(data["v"]) > 50 and guarded.errors == []
    # markup that did reach the page could not run: the handler is refused and reported
    guarded.evaluate("() => document.body.insertAdjacentHTML('beforeend',"
                     " '<img src=x onerror=\"window.__ran = 1\">')")
    guarded.wait_for_function("() => window.__csp.length > 0")
    assert guarded.evaluate("() => window.__ran") is None
    assert any(v.startswith("script-src") for v in guarded.evaluate("() => window.__csp"))
    guarded.errors.clear()  # the console reports that refusal too
    # another answer for the page (a request, as a second load makes it) gets another nonce
    with urllib.request.urlopen(server_url, timeout=120) as again:  # noqa: S310 - localhost
        assert again.headers["content-security-policy"] != csp


def _random_link(rng: random.Random):
    """A mix of valid, invalid, repeated and very long parameters, and the values that must apply."""
    pairs, expect = [], {}
    for name in rng.sample(sorted(URL_PARAMETERS), 8):
        p = DashboardState.param[name]
        if hasattr(p, "bounds") and p.bounds and name not in ("gravity", "projector", "overlay"):
            lo, hi = p.bounds
            good = float(format_si(lo + (hi - lo) * rng.random() ** 6))
            good = min(max(good, lo), hi)
            bad = rng.choice([repr(hi * 10 + 1), "9" * 4000, rng.choice(PAYLOADS), "nan"])
        elif name in ("gravity", "projector", "overlay"):
            good, bad = rng.choice([True, False]), rng.choice(["maybe", "<b>x</b>" * 500])
        else:
            opts = [o for o in p.objects if o != ""]
            good, bad = rng.choice(opts), rng.choice(PAYLOADS) + "x" * rng.choice([0, 5000])
        text = str(good).lower() if isinstance(good, bool) else repr(good) if isinstance(good, float) else good
        if rng.random() < 0.5:
            pairs.append((name, text))
            expect[name] = good
        else:
            pairs.append((name, bad))
        if rng.random() < 0.3:  # repeated: the last one counts
            pairs.append((name, text))
            expect[name] = good
    return pairs, expect


# every random link is read as the state reads it in tests/explorer/test_links.py (no browser); in a page, exhaustive
@pytest.mark.parametrize("seed", [pytest.param(1, marks=pytest.mark.exhaustive), pytest.param(2, marks=pytest.mark.exhaustive)])
def test_random_links_render_apply_the_valid_and_name_the_invalid(guarded, server_url, seed):
    pairs, expect = _random_link(random.Random(seed))
    query = urlencode(pairs)
    reading = read_link("?" + query)
    assert reading.values == expect  # the state-level reading agrees with the construction
    guarded.goto(server_url + "?" + query)
    data = wait_for_curves(guarded)
    assert all(math.isfinite(x) for x in data["eps"])
    for name in ("E", "D", "d", "rho", "v"):  # the entries show the applied values
        if name in expect and name != "tour":
            expect_ui(guarded.locator(f".entry-{name} input")).to_have_value(format_si(expect[name]))
    if reading.refused:
        text = _banner_text(guarded, "Some link parameters were refused")
        assert all(m in text for m in reading.refused)
    _assert_clean(guarded)
