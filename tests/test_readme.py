"""The README is for its users: short, its first screen says what and how, its links resolve, and its
summary numbers are the ones the commands write."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text(encoding="utf-8")


def test_under_two_thousand_words():
    assert len(re.sub(r"<!--.*?-->", "", README, flags=re.S).split()) < 2000


def test_first_screen_has_the_picture_and_the_two_commands():
    first = "\n".join(README.splitlines()[:30])
    assert "![" in first and "(assets/dashboard.png)" in first
    assert "python3 -m pip install . && explorer serve" in first  # serving needs no test extras
    assert 'python3 -m pip install ".[test]" && python3 -m pytest' in first
    assert "python3 -m pytest" in (ROOT / ".ci" / "run").read_text()


def test_every_relative_link_resolves():
    links = re.findall(r"\]\(([^)#\s]+)\)", README)
    local = [x for x in links if not re.match(r"[a-z]+://", x)]
    assert local, "no links found"
    missing = [x for x in local if not (ROOT / x).exists()]
    assert missing == []
    for doc in ("assets/reproduction.md", "assets/performance.md", "assets/model.md", "assets/example.ipynb"):
        assert f"]({doc})" in README, doc


def test_the_reproduction_summary_is_the_reports():
    head = (ROOT / "assets" / "reproduction.md").read_text(encoding="utf-8").splitlines()[0]
    n, ok, expl, unexpl = map(int, re.match(
        r"(\d+) claims: (\d+) reproduced, (\d+) differs-explained, (\d+) differs-unexplained", head).groups())
    assert f"{n} claims, {ok} reproduced, {expl} differ with an explanation" in README
    assert f"{unexpl} differ unexplained" in README


def test_performance_links_resolve():
    text = (ROOT / "assets" / "performance.md").read_text(encoding="utf-8")
    for target in re.findall(r"\]\(([^)#\s]+)\)", text):
        assert (ROOT / "assets" / target).resolve().exists(), target
