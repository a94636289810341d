"""``explorer export`` without a browser: the file, its self-containment, its data, bad input.

Reference values come from the backend (``physics.restitution``, ``physics.collision_time``,
``physics.scaling.shift``, ``physics.master.sample``), never from the export module itself.
"""

from __future__ import annotations

import datetime as dt
import html.parser
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import physics
from physics import master, scaling
from physics.api import Collision, Material
from explorer import cli, clientside, store
from explorer.export import PAGE_JS, SAMPLE_PER_DECADE, build_document, export_html, trace_tables
from explorer.state import format_si

ROOT = Path(__file__).resolve().parents[2]
NOW = dt.datetime(2026, 1, 2, 3, 4, tzinfo=dt.timezone.utc)
#: Models that would make the page load something at view time.
REMOTE_MODELS = {"AjaxDataSource", "ServerSentDataSource", "WebDataSource", "ImageURL", "WMTSTileSource",
                 "TMSTileSource", "QUADKEYTileSource", "BBoxTileSource", "ImportedStyleSheet", "GlobalImportedStyleSheet"}
#: An external reference: a scheme-ful or protocol-relative URL.
EXTERNAL = re.compile(r"^\s*(?:[a-z][a-z0-9+.-]*:|//)", re.I)


@pytest.fixture(scope="module")
def page_html(tmp_path_factory):
    path = tmp_path_factory.mktemp("export") / "page.html"
    res = export_html(path, now=NOW, E=6e10, d=1e-3, target="plane")
    return path, path.read_text(encoding="utf-8"), res


class _Tags(html.parser.HTMLParser):
    """Collects every tag with its attributes, and the text of <script>/<style> elements."""

    def __init__(self):
        super().__init__()
        self.tags, self.scripts, self.styles, self._in = [], [], [], None

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        self._in = tag if tag in ("script", "style") else None

    def handle_data(self, data):
        if self._in == "script":
            self.scripts.append((self.tags[-1][1], data))
        elif self._in == "style":
            self.styles.append(data)

    def handle_endtag(self, tag):
        self._in = None


def _external_attributes(markup: str) -> list:
    """(tag, attribute, value) of every attribute that points outside the page (xmlns is a name, not a fetch)."""
    p = _Tags()
    p.feed(markup)
    bad = []
    for tag, attrs in p.tags:
        for k, v in attrs.items():
            if v is None or k == "xmlns" or k.startswith("xmlns:"):
                continue
            if k in ("src", "href", "srcset", "poster", "data", "action", "formaction", "background") and \
                    v.strip() and not v.strip().startswith(("#", "data:")):
                bad.append((tag, k, v))
            elif re.search(r"https?://", v) or (k == "style" and "url(" in v):
                bad.append((tag, k, v))
        if tag in ("link", "iframe", "embed", "object", "base"):
            bad.append((tag, "", ""))
    return bad


def _strings(obj):
    if isinstance(obj, str):
        yield obj
    elif isinstance(obj, dict):
        for k, v in obj.items():
            yield from _strings(k)
            yield from _strings(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _strings(v)


def _doc_json(text: str) -> dict:
    p = _Tags()
    p.feed(text)
    (data,) = [d for a, d in p.scripts if a.get("type") == "application/json"]
    return json.loads(data)


def test_cli_writes_one_small_file_and_says_so(tmp_path):
    out = tmp_path / "cli.html"
    r = subprocess.run([sys.executable, "-m", "explorer.cli", "export", str(out), "--preset", "glass",
                        "--D", "5000", "--criterion", "overlap"], cwd=ROOT, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert out.exists() and out.stat().st_size < 3e6  # a page small enough to mail
    assert f"{out.stat().st_size / 1e6:.2f} MB" in r.stdout
    assert list(tmp_path.iterdir()) == [out]  # one file, nothing beside it


def test_no_external_resource_in_the_page(page_html):
    _, text, _ = page_html
    p = _Tags()
    p.feed(text)
    assert _external_attributes(text) == []
    assert all("src" not in a for a, _ in p.scripts)  # every script inline
    assert not any(re.search(r"@import|url\(", css) for css in p.styles)
    doc = _doc_json(text)
    types = {m for s in [json.dumps(doc)] for m in re.findall(r'"name":\s*"([A-Za-z0-9]+)"', s)}
    assert not (types & REMOTE_MODELS)
    for s in _strings(doc):  # Div texts, stylesheets and the CustomJS code inside the document
        if "<" in s and ">" in s:
            assert _external_attributes(s) == [], s[:200]
        assert not re.search(r"@import|url\(\s*['\"]?(?:https?:)?//", s)
    codes = [s for s in _strings(doc) if "law_shift" in s or "fmt_si" in s]
    assert codes
    for code in codes:  # our JavaScript never asks the network for anything
        assert not re.search(r"fetch\(|XMLHttpRequest|WebSocket|import\(|https?://|sendBeacon", code)


def test_the_checker_catches_external_references():
    """The self-containment check must be able to fail."""
    assert _external_attributes('<script src="https://cdn.example/x.js"></script>')
    assert _external_attributes('<link rel="stylesheet" href="x.css">')
    assert _external_attributes('<img src="//example.org/a.png">')
    assert _external_attributes('<div style="background: url(a.png)"></div>')
    assert not _external_attributes('<svg xmlns="http://www.w3.org/2000/svg"><circle r="1"/></svg>')


def test_page_says_what_it_is(page_html):
    _, text, res = page_html
    doc = json.dumps(_doc_json(text))
    assert "2026-01-02 03:04 UTC" in doc and f"physics {physics.__version__}" in doc
    assert "explorer serve" in doc and "explorer export" in doc
    assert "no network request" in doc
    assert "6e10 Pa" in doc and "0.001 m" in doc and "plane" in doc  # the exported parameters
    assert "gravity and cohesion" in doc.lower()  # what is left out, and why
    assert res.parameters["E"] == 6e10 and res.parameters["preset"] == "mcc"
    assert "<title>HKK collision explorer (static export)</title>" in text


def test_embedded_master_curve_is_the_backend_at_the_reference_velocities():
    """bank v0_i = (beta_i / (c k^-3/5))^5 for the preset: physics.restitution(v0_i) = eps_i (1e-9)."""
    page = build_document(now=NOW, preset="steel")
    doc = page.document
    p = physics.restitution  # noqa: F841
    pre = dict(target="plane", E=207e9, nu=0.30, rho=7850.0, d=1e-3, D=3000.0)
    for crit in ("force", "overlap"):
        b = doc.get_model_by_name(f"bank_{crit}").data
        beta, eps, _, _ = master.sample(crit, per_decade=SAMPLE_PER_DECADE)
        np.testing.assert_array_equal(b["beta"], beta)
        np.testing.assert_array_equal(b["eps"], eps)
        np.testing.assert_allclose(physics.restitution(b["v0"], **pre, criterion=crit), b["eps"], rtol=1e-9, atol=0)
        np.testing.assert_allclose(physics.collision_time(b["v0"], **pre, criterion=crit), b["tau0"], rtol=1e-9,
                                   atol=0)
    assert doc.get_model_by_name("eps_curve") is not None and doc.get_model_by_name("tau_curve") is not None


def test_embedded_trace_tables_are_the_physics_tables_to_float32():
    from physics import trace_table as TT

    doc = build_document(now=NOW).document
    tab = TT.table()
    for crit in ("force", "overlap"):
        d = doc.get_model_by_name(f"trace_table_{crit}").data
        a = tab.arrays("hkk", crit, fields=TT.DRAWN_FIELDS)  # the page's copy: the drawn fields
        np.testing.assert_array_equal(np.asarray(d["scalars"]).ravel(), a["scalars"].ravel())
        nodes = np.asarray(d["nodes"], float).reshape(a["nodes"].shape)
        assert np.max(np.abs(nodes - a["nodes"])) <= 6e-8 * np.max(np.abs(a["nodes"]))
        # what the rounding does to a drawn trace: < 2e-7 of its maximum
        rounded = TT.TraceTable(data={**tab.data, f"hkk_{crit}_nodes": nodes}, meta=tab.meta)
        worst = 0.0
        for b in np.geomspace(1e-6, TT.RANGES[("hkk", crit)][1], 25):
            c0 = tab.point(float(b), "hkk", crit).sample(400)[1]
            c1 = rounded.point(float(b), "hkk", crit).sample(400)[1]
            worst = max(worst, max(float(np.max(np.abs(c0[k] - c1[k]))) for k in c0))
        assert worst < 2e-7, worst


def test_export_size_under_3_mb_with_the_trace_tables(tmp_path):
    res = export_html(tmp_path / "x.html", now=NOW)
    assert res.size_bytes < 3_000_000, res.size_bytes


NODE = shutil.which("node")
_NUM = re.compile(r"\d[\d\u2009]*(?:\.\d+)?(?:e[+-]?\d+)?")


def _same_rule(js: str, py: str) -> None:
    """Same words; same numbers to 1e-12 (a factor of 1.4e16 printed in full carries float noise in its
    last digits, which the two computation paths need not share)."""
    assert _NUM.sub("#", js) == _NUM.sub("#", py), (js, py)
    a = [float(x.replace("\u2009", "")) for x in _NUM.findall(js)]
    b = [float(x.replace("\u2009", "")) for x in _NUM.findall(py)]
    assert a == pytest.approx(b, rel=1e-12), (js, py)


@pytest.mark.skipif(NODE is None, reason="node (to run the page's JavaScript without a browser) not installed")
def test_page_javascript_reproduces_backend_shift_rule_and_formats():
    """The JS ports (law_shift, rule text, fmt_si) against physics.scaling.shift and format_si."""
    rng = np.random.default_rng(20260102)
    base = dict(E=6e9, nu=0.3, rho=1560.0, d=1e-4, D=12000.0, target="free-sphere")
    cases = []
    for _ in range(25):
        cur = dict(E=float(f"{10 ** rng.uniform(6, 12):.3g}"), nu=float(rng.choice([0.3, 0.2, 0.45])),
                   rho=float(f"{10 ** rng.uniform(1, 4.4):.3g}"), d=float(f"{10 ** rng.uniform(-7, 0):.3g}"),
                   D=float(f"{10 ** rng.uniform(-1, 7):.3g}"), target=str(rng.choice(list(physics.TARGETS))))
        cases.append(cur)
    cases.append(dict(base, E=6e10))  # E x10
    cases.append(dict(base))  # no change
    numbers = [float(x) for x in 10 ** rng.uniform(-12, 12, 40)] + [1.0, 12000.0, 6e9, 0.3, 1e-3, 99999.0]
    js = (clientside.shift_factors_js() + "const C1 = 0, TAU_EL = 0, X_EL = 0;\n" + PAGE_JS
          + f"const X = {json.dumps(clientside.shift_exponents('hkk'))};\n"
          + f"const base = {json.dumps(base)}; const cases = {json.dumps(cases)}; const nums = {json.dumps(numbers)};\n"
          + "const P = (p) => Object.assign({}, p, {P: p.D});\n"
          + "const out = cases.map((c) => { const f = law_shift(P(base), P(c), X); return [f[0], f[1], "
            "shift_rule(base, c, f[0], f[1])]; });\n"
          + "console.log(JSON.stringify({out: out, fmt: nums.map((x) => fmt_si(x, 3)), fmt4: nums.map((x) => fmt_si(x, 4))}));")
    r = subprocess.run([NODE, "-e", js], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)

    def col(p):
        return Collision(Material(E=p["E"], nu=p["nu"], rho=p["rho"], D=p["D"]), d=p["d"], target=p["target"])

    for cur, (s, u, rule) in zip(cases, res["out"]):
        sh = scaling.shift(col(base), col(cur))
        assert s == pytest.approx(sh.v_factor, rel=1e-12)
        assert u == pytest.approx(sh.tau_factor, rel=1e-12)
        _same_rule(rule, sh.rule)
    assert res["fmt"] == [format_si(x, 3) for x in numbers]
    assert res["fmt4"] == [format_si(x, 4) for x in numbers]


@pytest.mark.parametrize("args, word", [
    (["--E", "1e20"], "E = "), (["--nu", "0.6"], "nu = "), (["--d", "-1"], "d = "),
    (["--target", "moon"], "target = "), (["--criterion", "never"], "criterion = "),
    (["--preset", "unobtainium"], "preset = "), (["--E", "abc"], "--E"),
])
def test_bad_input_exits_2_with_one_line_naming_the_parameter(args, word, tmp_path, capsys):
    out = tmp_path / "x.html"
    with pytest.raises(SystemExit) as ex:
        sys.exit(cli.main(["export", str(out), *args]))
    assert ex.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and word in err, err
    assert "range" in err or "valid" in err or "invalid" in err
    assert not out.exists()


def test_missing_directory_is_refused(tmp_path, capsys):
    assert cli.main(["export", str(tmp_path / "no" / "x.html")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_python_api_names_the_parameter_and_range():
    with pytest.raises(ValueError, match=r"E = 1e\+?20 Pa is out of range; valid range: \[1e6, 1e12\] Pa"):
        build_document(E=1e20)
    with pytest.raises(TypeError, match="unknown parameter"):
        build_document(gamma=1.0)
