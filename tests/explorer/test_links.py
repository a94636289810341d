"""Links and typed text, without a browser: a query string is read one parameter at a time, every
message shows the user's text as text, ``explorer export`` never loses a file.

The fuzz test builds each query from values whose validity it knows by construction (a float drawn
inside or outside the parameter's bounds, an option or a non-option, text that cannot be a number),
never by asking the parser.
"""

from __future__ import annotations

import html
import math
import re
from urllib.parse import urlencode

import param
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from panel.io.location import Location

from explorer import cli, export
from explorer.links import bind_location
from explorer.state import SHOWN_MAX, URL_ALIASES, URL_PARAMETERS, DashboardState, read_link, shown

#: Common XSS payloads (the issue's own first): tags with handlers, script, javascript: URLs,
#: attribute and element breakouts, HTML entities, Markdown links.
PAYLOADS = (
    "<img src=x onerror=alert(document.domain)>",
    "<svg onload=alert(1)>",
    "<script>alert(2)</script>",
    "javascript:alert(3)",
    "\"><img src=x onerror=alert(4)>",
    "'><svg/onload=alert(5)>",
    "</div><img src=x onerror=alert(6)>",
    "&lt;img src=x onerror=alert(7)&gt;",
    "<iframe src=\"javascript:alert(8)\"></iframe>",
    "[x](javascript:alert(9)) **b**",
    "<details open ontoggle=alert(10)>",
    "<a href=javascript:alert(11)>link</a>",
)

NUMERIC = [n for n in URL_PARAMETERS if isinstance(DashboardState.param[n], param.Number)]
BOOLEAN = ("gravity", "projector")
CHOICE = ("preset", "target", "criterion", "tour")
TRUE_WORDS, FALSE_WORDS = ("true", "1", "yes", "on"), ("false", "0", "no", "off")


def _bounds(name):
    return DashboardState.param[name].bounds


# ------------------------------------------------------------------------------ reading a link
def test_the_issue_link_keeps_the_valid_parameters():
    r = read_link("?E=-1&d=0.001&gravity=true")
    assert r.values == {"d": 0.001, "gravity": True}
    assert r.refused == ("E = -1 Pa is out of range; valid range: [1e6, 1e12] Pa",)


@pytest.mark.parametrize("payload", PAYLOADS)
@pytest.mark.parametrize("key", ["target", "preset", "E", "criterion", "tour", "gravity"])
def test_a_hostile_value_is_refused_by_name_and_quoted(key, payload):
    r = read_link("?" + urlencode({key: payload, "v": "0.5"}))
    assert r.values == {"v": 0.5}
    (msg,) = r.refused
    assert msg.startswith(f"{key} = {shown(payload)} is not ") and ("valid" in msg)


def test_repeated_key_the_last_counts_and_is_said_once():
    r = read_link("?E=1e9&E=2e9&E=3e9&d=0.001&d=0.002")
    assert r.values == {"E": 3e9, "d": 0.002}
    assert r.notes == ("E was given 3 times; the last one counts (E = '3e9')",
                       "d was given 2 times; the last one counts (d = '0.002')")
    assert read_link("?E=1e9&E=bad").values == {}  # the last one counts even when it is refused


def test_very_long_values_are_cut_with_an_ellipsis():
    long = "<" + "x" * 100_000
    r = read_link("?" + urlencode({"target": long, long: "1", "E": "9" * 5000}))
    assert len(r.refused) == 3 and all(len(m) < 400 for m in r.refused)
    assert all("\u2026" in m for m in r.refused)
    assert shown("a" * (SHOWN_MAX + 1)) == "'" + "a" * SHOWN_MAX + "\u2026'"


def test_old_name_teaching_opens_projector_unless_projector_is_given():
    assert read_link("?teaching=true").values == {"projector": True}
    assert read_link("?teaching=true&projector=false").values == {"projector": False}


# ------------------------------------------------------------------------------ URL fuzz
def _number(name):
    lo, hi = _bounds(name)
    inside = st.floats(lo, hi, allow_nan=False).flatmap(
        lambda x: st.sampled_from([repr(x), f"{x:.6e}", f"{x:g}" if lo <= float(f"{x:g}") <= hi else repr(x)]))
    span = max(hi - lo, 1.0)
    outside = st.one_of(st.floats(hi + span * 1e-6, hi * 1e6 + span, allow_nan=False),
                        st.floats(-1e30, lo - span * 1e-6, allow_nan=False) if lo > -1e30 else st.nothing(),
                        st.sampled_from([math.inf, -math.inf, math.nan])).map(repr)
    words = st.tuples(st.text(max_size=12), st.sampled_from("xyz<>&\"'"), st.text(max_size=12)).map("".join)
    long = st.integers(200, 3000).map(lambda n: "9" * n)  # 1e200 ... 1e3000: out of every range
    return st.one_of(inside.map(lambda t: (t, float(t))), st.one_of(outside, words, long, st.just("")).map(
        lambda t: (t, None)))


def _choice(name):
    opts = DashboardState.param[name].objects
    return st.one_of(st.sampled_from(opts).map(lambda t: (t, t)),
                     st.one_of(st.sampled_from(PAYLOADS), st.text(max_size=30)).filter(
                         lambda t: t not in opts).map(lambda t: (t, None)))


def _boolean(name):
    good = st.sampled_from(TRUE_WORDS + FALSE_WORDS + ("True", "FALSE")).map(
        lambda t: (t, t.lower() in TRUE_WORDS))
    bad = st.one_of(st.sampled_from(PAYLOADS), st.text(max_size=20)).filter(
        lambda t: t.strip().lower() not in TRUE_WORDS + FALSE_WORDS).map(lambda t: (t, None))
    return st.one_of(good, bad)


_KIND = {**{n: _number for n in NUMERIC}, **{n: _boolean for n in BOOLEAN}, **{n: _choice for n in CHOICE}}
_VALID_NAMES = set(URL_PARAMETERS) | set(URL_ALIASES)
_TEXT = st.text(st.characters(exclude_categories=("Cs",)), max_size=30)


@st.composite
def _link(draw):
    """A list of (key, text, expected value or None) and the query string built from it."""
    items = []
    for _ in range(draw(st.integers(0, 14))):
        key = draw(st.one_of(st.sampled_from(sorted(_KIND) + ["teaching"]),
                             _TEXT.filter(lambda k: k not in _VALID_NAMES), st.sampled_from(PAYLOADS)))
        name = URL_ALIASES.get(key, key)
        text, value = draw(_KIND[name](name)) if name in _KIND else (draw(_TEXT), None)
        items.append((key, text, value))
        if draw(st.integers(0, 5)) == 0:  # a repeated key
            text2, value2 = draw(_KIND[name](name)) if name in _KIND else (draw(_TEXT), None)
            items.append((key, text2, value2))
    items = [(k, t.replace("\x00", ""), v) for k, t, v in items]
    return items, "?" + urlencode([(k, t) for k, t, _ in items])


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_link())
def test_fuzz_every_valid_parameter_applies_and_every_invalid_one_is_named(link):
    items, query = link
    last = {}
    for key, text, value in items:
        last.pop(key, None)
        last[key] = (text, value)
    r = read_link(query)  # never raises
    expected = {}
    for key, (text, value) in last.items():
        name = URL_ALIASES.get(key, key)
        if key in URL_ALIASES and name in last:
            continue
        if value is not None:
            expected[name] = value
    assert r.values == expected
    # every refused key has exactly one message naming it and quoting (the start of) its value
    refused = [k for k, (t, v) in last.items() if v is None and not (k in URL_ALIASES and URL_ALIASES[k] in last)]
    assert len(r.refused) == len(refused)
    for msg, key in zip(r.refused, refused):
        text = last[key][0]
        head = shown(key) if key not in URL_PARAMETERS and key not in URL_ALIASES else f"{URL_ALIASES.get(key, key)} = "
        assert msg.startswith(head), (msg, key)
        if key in _VALID_NAMES:
            assert shown(text) in msg or shown(text.strip(), quote=False) in msg
            assert "valid" in msg
        assert len(msg) < 400 and "np.float64" not in msg and "Traceback" not in msg
    counts = {k: sum(1 for kk, _, _ in items if kk == k) for k in last}
    assert len(r.notes) == sum(1 for c in counts.values() if c > 1)
    # the accepted values apply to a state, each exactly
    state = DashboardState()
    state.param.update(**r.values)
    assert all(getattr(state, k) == v for k, v in r.values.items())


# ------------------------------------------------------------------------------ the address bar
def test_bind_location_applies_the_valid_ones_and_writes_the_state_back():
    state, seen = DashboardState(), []
    loc = Location(search="?E=-1&d=0.001&gravity=true&target=plane&foo=1")
    first = bind_location(state, loc, seen.append)
    assert (state.d, state.gravity, state.target, state.E) == (0.001, True, "plane", 6e9)
    assert [m.split(" ")[0] for m in first.refused] == ["E", "'foo'"]
    assert loc.search == state.query()  # the address bar holds the state shown
    assert read_link(loc.search).values == {k: getattr(state, k) for k in URL_PARAMETERS}
    # the browser's echo of the address it opened with does not undo a later change
    state.E = 2e10
    loc.search = "?E=-1&d=0.001&gravity=true&target=plane&foo=1"
    assert state.E == 2e10 and loc.search == state.query() and len(seen) == 1
    # a new query from the browser is read, one parameter at a time
    loc.search = "?v=0.25&nu=0.9"
    assert state.v == 0.25 and state.nu == 0.3 and seen[-1].refused[0].startswith("nu = 0.9")


# ------------------------------------------------------------------------------ text on the page
_TAG = re.compile(r"<\s*(img|svg|script|iframe|details|a)\b", re.I)


def _no_payload_markup(markup: str, payload: str):
    """``markup`` carries ``payload`` only as escaped text."""
    allowed = re.sub(r"<(/?)(div|b|ul|li|br)( class='hkk-alert')?>", "", markup)
    assert not _TAG.search(allowed), markup
    assert html.escape(shown(payload)) in markup or html.escape(payload) in markup


@pytest.fixture(scope="module")
def dash():
    from explorer.app import create_app

    return create_app().dashboard


@pytest.mark.parametrize("payload", PAYLOADS)
def test_link_banner_shows_hostile_values_as_text(dash, payload):
    dash.show_link_reading(read_link("?" + urlencode({k: payload for k in ("target", "E", "preset")})))
    assert dash.alert.visible and "Some link parameters were refused" in dash.alert.object
    _no_payload_markup(dash.alert.object, payload)


@pytest.mark.parametrize("payload", PAYLOADS)
def test_typed_entries_show_hostile_text_as_text(dash, payload):
    for name, c in dash.controls.items():
        before = getattr(dash.state, name)
        c.text.value = payload
        assert c.error.visible and getattr(dash.state, name) == before
        assert c.error.object.startswith(f"{name} = ") and "is not a number" in c.error.object
        _no_payload_markup(c.error.object, payload)
        c.text.value = "1"  # a change, so the next payload is an event again (refused or not)


def test_a_link_with_thousands_of_keys_gives_a_short_banner(dash):
    from explorer.views import BANNER_ITEMS

    dash.show_link_reading(read_link("?" + "&".join(f"k{i}=1&k{i}=2" for i in range(5000))))
    assert dash.alert.object.count("<li>") == 2 * (BANNER_ITEMS + 1)
    assert f"and {5000 - BANNER_ITEMS} more" in dash.alert.object and len(dash.alert.object) < 20_000


def test_a_backend_message_is_shown_as_text(dash, monkeypatch):
    from explorer import store

    def boom(**kw):
        raise RuntimeError("<img src=x onerror=alert(1)>")

    monkeypatch.setattr(store, "curves", boom)
    dash.state.E = 3e10
    assert "&lt;img src=x onerror=alert(1)&gt;" in dash.alert.object and "<img" not in dash.alert.object


# ------------------------------------------------------------------------------ export files
@pytest.fixture
def no_render(monkeypatch):
    """Fail the test if the (seconds-long) render starts."""
    def render(**kw):
        raise AssertionError("rendered before the file checks")

    monkeypatch.setattr(export, "_render", render)


def _export(argv, capsys):
    code = cli.main(["export", *map(str, argv)])
    err = capsys.readouterr().err
    return code, err.strip()


def test_export_refuses_an_existing_file_before_rendering(tmp_path, capsys, no_render):
    notes = tmp_path / "notes.html"
    notes.write_text("my notes")
    code, err = _export([notes], capsys)
    assert code == 2 and "\n" not in err and "exists" in err and "--force" in err
    assert notes.read_text() == "my notes"


def test_export_refuses_other_suffixes_unless_told(tmp_path, capsys, no_render):
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes")
    for name in (notes, tmp_path / "page", tmp_path / "page.html.bak"):
        code, err = _export([name], capsys)
        assert code == 2 and "\n" not in err and ".html or .htm" in err and "--any-suffix" in err
    assert notes.read_text() == "my notes"
    code, err = _export([notes, "--any-suffix"], capsys)  # then it is the existing-file check
    assert code == 2 and "exists" in err


@pytest.mark.parametrize("where, word", [("missing/x.html", "does not exist"), ("file.html/x.html", "not a directory")])
def test_export_refuses_a_bad_directory_before_rendering(tmp_path, capsys, no_render, where, word):
    (tmp_path / "file.html").write_text("")
    code, err = _export([tmp_path / where], capsys)
    assert code == 2 and "\n" not in err and word in err


def test_export_refuses_an_unwritable_directory_before_rendering(capsys, no_render):
    code, err = _export(["/proc/hkk-export.html"], capsys)  # not writable, not even by root
    assert code == 2 and "\n" not in err and "not writable" in err


def test_export_force_replaces_and_a_failed_render_loses_nothing(tmp_path, monkeypatch):
    page = tmp_path / "page.HTM"
    page.write_text("old page")
    monkeypatch.setattr(export, "_render", lambda **kw: ("<html>new</html>", type("P", (), {"parameters": {}})()))
    export.export_html(page, force=True)
    assert page.read_text() == "<html>new</html>"

    def broken(**kw):
        raise RuntimeError("render failed")

    monkeypatch.setattr(export, "_render", broken)
    with pytest.raises(RuntimeError):
        export.export_html(page, force=True)
    assert page.read_text() == "<html>new</html>" and sorted(p.name for p in tmp_path.iterdir()) == ["page.HTM"]


@settings(max_examples=100, deadline=None)
@given(st.fixed_dictionaries({
    **{n: st.floats(*_bounds(n)) for n in NUMERIC}, **{n: st.booleans() for n in BOOLEAN},
    **{n: st.sampled_from(DashboardState.param[n].objects) for n in CHOICE}}))
def test_a_state_s_own_link_reopens_it_exactly(values):
    state = DashboardState()
    state.param.update(**values)
    r = read_link(state.query())
    assert r.refused == () and r.notes == () and r.values == {k: getattr(state, k) for k in URL_PARAMETERS}
