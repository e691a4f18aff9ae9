"""Catalogue: bad command lines. Each prints one line ``puma-control: error: ...`` (or
argparse's usage line) and exits with code 2, before any simulation runs."""

from __future__ import annotations

from unittest import mock

import pytest
from test_hardening_catalogue import Case, CommandFailed, case_ids, check_case, run_cli


def cli(*args: str):
    """An action that runs ``puma-control ARGS``; ``{tmp}`` in an argument is the temporary folder."""
    return lambda tmp_path: run_cli(*(arg.replace("{tmp}", str(tmp_path)) for arg in args))


def out_is_a_file(tmp_path):
    (tmp_path / "results").write_text("not a folder")
    run_cli("run", "ct-matched", "--quick", "--out", str(tmp_path / "results"))


def out_under_a_file(tmp_path):
    (tmp_path / "taken").write_text("not a folder")
    run_cli("run", "ct-matched", "--quick", "--out", str(tmp_path / "taken" / "results"))


def out_read_only(tmp_path):
    with mock.patch(
        "puma_control.cli.output_checks.os.access", return_value=False
    ):  # a read-only folder (tests may run as root)
        run_cli("run", "ct-matched", "--quick", "--out", str(tmp_path))


def urdf_out_is_a_file(tmp_path):
    (tmp_path / "urdf").write_text("not a folder")
    run_cli("urdf", "--out", str(tmp_path / "urdf"))


def nothing_written(error):
    assert "Traceback" not in error.stderr


CASES = [
    Case("no command", cli(), CommandFailed, "required: command", remedy="run `puma-control --help` for the usage"),
    Case(
        "unknown command",
        cli("simulate"),
        CommandFailed,
        "invalid choice: 'simulate'",
        remedy="run `puma-control --help` for the usage",
    ),
    Case(
        "unknown option",
        cli("info", "--verbose"),
        CommandFailed,
        "unrecognized arguments: --verbose",
        remedy="run `puma-control --help` for the usage",
    ),
    Case(
        "run without a study name",
        cli("run"),
        CommandFailed,
        "the following arguments are required: NAME",
        remedy="run `puma-control run --help` for the usage",
    ),
    Case(
        "run of an unknown study",
        cli("run", "ct-perfect", "--out", "{tmp}"),
        CommandFailed,
        "unknown scenario 'ct-perfect'",
        remedy="use one of the known scenarios",
    ),
    Case(
        "run --out pointing at a file",
        out_is_a_file,
        CommandFailed,
        "is a file",
        nothing_written,
        remedy="pass a folder",
    ),
    Case(
        "run --out inside a file",
        out_under_a_file,
        CommandFailed,
        "cannot create the --out folder",
        nothing_written,
        remedy="pass another folder",
    ),
    Case("urdf --out pointing at a file", urdf_out_is_a_file, CommandFailed, "is a file", remedy="pass a folder"),
    Case(
        "run --out into a read-only folder",
        out_read_only,
        CommandFailed,
        "is not writable",
        nothing_written,
        remedy="pass another folder",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_command_line(case, tmp_path):
    check_case(case, tmp_path)
