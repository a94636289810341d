"""The paper, number by number (physics.reproduce, physics.cli_reproduce).

The report is run once per test session (a few seconds). A "reproduced" row must still reproduce:
its value is compared here with the paper's printed value within the printed precision, and the
reference values the tests use are recomputed independently (closed forms, not the report's code).
"""

import json
import math
from pathlib import Path

import pytest

from physics import reproduce as R

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def rows():
    return R.run()


@pytest.fixture(scope="module")
def by_name(rows):
    return {r.name: r for r in rows}


def test_every_claim_has_a_valid_status_and_a_note(rows):
    assert len(rows) == len(R.CLAIMS) >= 40
    for r in rows:
        assert r.status in R.STATUSES, r.name
        assert r.claim and r.source and r.note, r.name


def test_reproduced_rows_agree_with_the_printed_value_within_its_precision(rows):
    checked = 0
    for r in rows:
        if r.status != "reproduced" or not isinstance(r.paper, float):
            continue
        assert math.isfinite(r.project), r.name
        assert abs(r.project - r.paper) <= r.tolerance, (r.name, r.project, r.paper, r.tolerance)
        checked += 1
    assert checked >= 18  # the text-valued rows (Tables I, II) are checked below


def test_differs_rows_explain_themselves(rows):
    for r in rows:
        if r.status == "differs-explained":
            assert len(r.note) > 40, r.name
        if r.status != "reproduced" and isinstance(r.paper, float) and math.isfinite(r.project):
            assert abs(r.project - r.paper) > r.tolerance or r.name.startswith("table3"), r.name


@pytest.mark.parametrize("text, tol", [("0.612", 5e-4), ("1.8e-6", 5e-8), ("650", 5.0), ("3.218", 5e-4),
                                       ("0.0041", 5e-5), ("1", 0.5), ("-1", 0.5)])
def test_printed_tolerance(text, tol):
    assert R.printed_tolerance(text) == pytest.approx(tol)


def test_printed_tolerance_refuses_words():
    with pytest.raises(ValueError, match="text"):
        R.printed_tolerance("about six")


def test_judge_derives_status_from_numbers():
    assert R._judge(0.612, 0.6117, 5e-4)[0] == "reproduced"
    assert R._judge(0.612, 0.845, 5e-4, [(0.6117, "pi D")])[0] == "differs-explained"
    assert R._judge(0.612, 0.845, 5e-4, [(0.7, "x")])[0] == "differs-unexplained"


# --- key rows against independent references -------------------------------------------------

def test_eq3_and_eq4_constants(by_name):
    assert by_name["eq3-factor"].project == pytest.approx(2 ** 0.4, rel=1e-12)
    # eq. 4: 2 x_max int_0^1 du/sqrt(1 - u^(5/2)), x_max = (5/4)^(2/5), by quadrature here
    from scipy.integrate import quad

    I = quad(lambda s: 2 * s / math.sqrt(1 - s**5) if s < 1 else 0.0, 0, 1, limit=200)[0]  # u = s^2
    assert by_name["eq4-constant"].project == pytest.approx(2 * 1.25**0.4 * I, rel=1e-7)
    assert by_name["eq4-bracket"].status == "differs-explained"


def test_table_i_and_ii_rows_reproduced(by_name):
    for k in ("table1-A", "table1-B", "table1-C", "table1-D", "table2-E", "table2-D", "table2-d",
              "table2-rho", "fig3-E10", "left-shift-2", "fig5b-shift"):
        assert by_name[k].status == "reproduced", k


def test_fig1_end_of_contact(by_name):
    r = by_name["fig1-end"]
    assert r.status == "reproduced" and abs(r.project - 0.7988) < 1e-4


def test_fig2_gradients(by_name):
    assert by_name["fig2-force-slope"].project == pytest.approx(-1 / 3, rel=1e-6)
    assert by_name["fig2-overlap-slope"].project == pytest.approx(-1.0, rel=1e-6)
    assert "-0.331" in by_name["fig2-force-slope"].note


def test_stated_D_gives_0845_and_pi_D_explains_0612(by_name):
    r = by_name["eps-0.612"]
    assert r.project == pytest.approx(0.845, abs=5e-4)  # the stated D = 12000 Pa s
    assert r.status == "differs-explained" and "0.6117" in r.note
    assert by_name["eps-0.574"].status == "differs-explained"


def test_table_iii_rows(by_name):
    assert [by_name[f"table3-{e}"].status for e in (0.5, 0.6, 0.7, 0.8, 0.9)] == [
        "differs-explained", "differs-explained", "reproduced", "reproduced", "reproduced"]
    assert "erratum" in by_name["table3-0.5"].note


def test_eq6_force_criterion_gives_exp_minus_two(by_name):
    assert by_name["eq6-zero"].project == pytest.approx(math.exp(-2), abs=1e-9)
    assert by_name["eq6-overlap"].status == "reproduced"
    assert by_name["eq6-force"].project > 0.5


def test_fig6_rows_present(by_name):
    for k in ("fig6-gamma", "fig6-diameter"):
        r = by_name[k]
        assert r.status in R.STATUSES
        assert math.isfinite(r.project) and r.project > 0


def test_json_rows_have_exactly_the_documented_keys(rows):
    out = R.to_json_rows(rows)
    json.dumps(out)  # serialisable
    for d in out:
        assert set(d) == {"claim", "source", "paper", "project", "status", "note"}
        assert d["status"] in R.STATUSES


def test_markdown_report_has_one_line_per_claim(rows):
    md = R.to_markdown(rows)
    table = [ln for ln in md.splitlines() if ln.startswith("| ") and ln[2].isdigit()]
    assert len(table) == len(rows)
    for ln in table:
        assert ln.count("|") == 8, ln  # no stray pipes inside cells


def test_the_report_prints_rounding_as_its_bound_and_larger_differences_in_digits(rows):
    """The committed report must not change with the CPU or the NumPy build: a difference at
    floating-point rounding is printed as the bound, one above it in its digits."""
    from dataclasses import replace

    r = next(r for r in rows if isinstance(r.paper, float) and isinstance(r.project, float))
    cells = lambda row: R.to_markdown([row]).splitlines()[4].split(" | ")  # noqa: E731
    for jitter in (8.24e-14, -9.55e-14, 0.0):
        assert cells(replace(r, project=r.paper + jitter))[5] == "< 1e-12"
    assert cells(replace(r, project=r.paper + 2.5e-9))[5].startswith("+2.5")


def test_run_refuses_unknown_claims():
    with pytest.raises(ValueError, match="claim = 'nope'"):
        R.run(["nope"])


# --- CLI and README --------------------------------------------------------------------------

def _main(argv):
    from physics import cli

    return cli.main(argv)


def test_cli_json_and_errors(capsys):
    assert _main(["reproduce", "--json", "--claim", "eps-0.612", "--claim", "v-drop"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [d["status"] for d in out] == ["reproduced", "differs-explained"]
    assert _main(["reproduce", "--claim", "nope"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "claim = 'nope'" in err


def test_the_linked_report_is_what_the_command_writes(rows, tmp_path, monkeypatch, capsys):
    report = ROOT / "assets" / "reproduction.md"
    assert report.read_text(encoding="utf-8") == R.to_markdown(rows)  # regenerate: reproduce --write
    monkeypatch.chdir(tmp_path)
    (tmp_path / "assets").mkdir()
    assert _main(["reproduce", "--claim", "eps-0.612", "--write"]) == 0  # default: ./assets/reproduction.md
    assert (tmp_path / "assets" / "reproduction.md").read_text(encoding="utf-8") == capsys.readouterr().out
    assert _main(["reproduce", "--claim", "eps-0.612", "--write", str(tmp_path / "no" / "r.md")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_status_follows_the_numbers_not_a_label(monkeypatch):
    # A = D (1 - nu^2)/E reproduces 1.8e-6 s with the stated E; with E = 7 GPa it must stop reproducing.
    assert R.run(["A-1.8e-6"])[0].status == "reproduced"
    monkeypatch.setitem(R.MCC, "E", 7e9)
    r = R.run(["A-1.8e-6"])[0]
    assert r.status == "differs-unexplained" and r.project == pytest.approx(12000 * 0.91 / 7e9)
