"""``explorer`` (explorer.cli): bad arguments end with exit code 2 and one line on stderr."""

from __future__ import annotations

import pytest


def test_cli_refuses_bad_arguments_with_exit_code_2(capsys):
    from explorer.cli import main

    with pytest.raises(SystemExit) as e:
        main(["nope"])
    assert e.value.code == 2
    assert main(["serve", "--port", "70000"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("explorer serve: error: port = 70000 is out of range")
