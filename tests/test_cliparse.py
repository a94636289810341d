"""Both command lines follow one convention (physics.cliparse): --version, a description, defaults
and a working example in every subcommand's help, and one error format (exit 2, one line)."""

import argparse
import shlex
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import physics
from explorer import cli as explorer_cli
from explorer.presets import PRESETS
from physics import cli as physics_cli

ROOT = Path(__file__).resolve().parent.parent
CLIS = {"python -m physics": physics_cli, "explorer": explorer_cli}


def _subcommands(parser):
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return sub.choices


@pytest.mark.parametrize("prog", CLIS)
def test_version(prog, capsys):
    with pytest.raises(SystemExit) as e:
        CLIS[prog].main(["--version"])
    assert e.value.code == 0 and capsys.readouterr().out.strip() == f"hkk-explorer {physics.__version__}"


def test_the_version_has_one_source():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "version" in meta["project"]["dynamic"] and "version" not in meta["project"]
    assert meta["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "physics.__version__"}


@pytest.mark.parametrize("prog", CLIS)
def test_every_subcommand_has_a_description_defaults_and_an_example_that_parses(prog):
    parser = CLIS[prog].build_parser()
    for name, sp in _subcommands(parser).items():
        text = sp.format_help()
        assert sp.description and sp.description[0].isupper() and "\n" not in sp.description, name
        example = text.split("example:\n", 1)[1].strip()
        argv = shlex.split(example)[len(prog.split()):]
        assert argv[0] == name
        args = parser.parse_args(argv)  # the example is a valid command line
        assert args.command == name and callable(args.func)
        for action in sp._actions:
            if action.option_strings and action.default not in (None, False, argparse.SUPPRESS) \
                    and action.help != argparse.SUPPRESS and not isinstance(action, argparse._HelpAction):
                assert "default" in sp._get_formatter()._get_help_string(action), \
                    f"{name} {action.option_strings}"


@pytest.mark.parametrize("prog, argv", [
    ("python -m physics", ["restitution", "--E", "6e9"]),           # argparse: required arguments missing
    ("python -m physics", ["tables", "--only", "nope"]),
    ("python -m physics", ["restitution", "--E", "-6e9", "--nu", "0.3", "--rho", "1560", "--d", "1e-4", "--v", "1"]),
    ("explorer", ["serve", "--port", "70000"]),                     # found after parsing
    ("explorer", ["serve", "--port", "x"]),
    ("explorer", ["nope"]),
])
def test_one_error_format(prog, argv, capsys):
    try:
        code = CLIS[prog].main(argv)
    except SystemExit as e:
        code = e.code
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1, err
    assert err.startswith(f"{prog}") and ": error: " in err, err


def test_python_m_explorer_is_the_explorer_command():
    p = subprocess.run([sys.executable, "-m", "explorer", "export", "--help"], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0 and p.stdout.startswith("usage: explorer export")
    for key in PRESETS:  # the presets are listed
        assert key in p.stdout
