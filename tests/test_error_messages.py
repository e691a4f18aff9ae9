"""The message convention (what was wrong; what to do) beyond the catalogue's rows: every
``raise`` of a package error with a written message, in the packages listed here, has a
``"; "`` before a what-to-do clause in its text (or builds its remedy with a helper that
does). A static check of the source, so that new raise sites keep the convention; the
catalogue (``tests/test_hardening_*.py``) checks the messages users actually get."""

from __future__ import annotations

import ast
from pathlib import Path

import puma_control.errors as errors

PACKAGE = Path(errors.__file__).resolve().parent

CHECKED = (
    "controllers",
    "environment",
    "robots",
    "simulation",
    "trajectories",
    "viz",
    "model/urdf_checks.py",
    "model/urdf_elements.py",
    "model/urdf_inertia.py",
    "model/urdf_io.py",
    "model/pinocchio_inertials.py",
    "validation.py",
)
"""Packages and modules whose raise sites follow the convention (the rest of the package is
not checked yet: analysis, report, sweeps and the other model modules)."""

ERROR_NAMES = {
    name for name, value in vars(errors).items() if isinstance(value, type) and issubclass(value, BaseException)
} | {"fail", "_fail"}
"""Package error classes and the local helpers that build them from a message (``unknown_name``
is not one: it always ends with the known names to use)."""

ADDS_A_REMEDY = {("simulation/result_file.py", "fail")}
"""``(module, helper)``: helpers that end the message with a what-to-do of their own."""

REMEDY_BUILDERS = {"_with_remedy", "hint", "remedy", "_REWRITE", "_PLAIN_NUMBER", "again"}
"""Names whose value, inserted into a message, is its what-to-do part."""


def _files() -> list[Path]:
    files: list[Path] = []
    for entry in CHECKED:
        path = PACKAGE / entry
        files += sorted(path.rglob("*.py")) if path.is_dir() else [path]
    return files


def _message_parts(node: ast.expr) -> tuple[str, set[str]]:
    """The literal text of a message expression and the names it uses."""
    text = "".join(n.value for n in ast.walk(node) if isinstance(n, ast.Constant) and isinstance(n.value, str))
    names = {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}
    names |= {n.func.id for n in ast.walk(node) if isinstance(n, ast.Call) and isinstance(n.func, ast.Name)}
    return text, names


def violations() -> list[str]:
    """``file:line: message`` of each package error raised without a what-to-do part."""
    found = []
    for file in _files():
        for node in ast.walk(ast.parse(file.read_text())):
            if not (isinstance(node, ast.Raise) and isinstance(node.exc, ast.Call) and node.exc.args):
                continue
            func = node.exc.func
            name = func.id if isinstance(func, ast.Name) else func.attr if isinstance(func, ast.Attribute) else ""
            where = str(file.relative_to(PACKAGE))
            if name not in ERROR_NAMES or (where, name) in ADDS_A_REMEDY or len(node.exc.args) >= 2:
                continue  # a helper given (problem, remedy), or one that adds its own
            text, names = _message_parts(node.exc.args[0])
            if text and "; " not in text and not names & REMEDY_BUILDERS:
                found.append(f"{where}:{node.lineno}: {text[:80]}")
    return found


def test_every_package_error_raised_in_the_checked_modules_says_what_to_do():
    assert violations() == []


def test_the_check_finds_a_message_without_what_to_do(tmp_path, monkeypatch):
    bad = tmp_path / "bad.py"
    bad.write_text('from puma_control.errors import InvalidInputError\nraise InvalidInputError(f"x is {1}")\n')
    monkeypatch.setattr(f"{__name__}._files", lambda: [bad])
    monkeypatch.setattr(f"{__name__}.PACKAGE", tmp_path)
    assert violations() == ["bad.py:2: x is "]
