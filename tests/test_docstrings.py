"""Every public function, method and class of the package documents its parameters
(tools/docstring_check.py; the conventional names q, v, a, t, frame, ... are documented once
in docs/conventions.md)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

TOOL = Path(__file__).resolve().parent.parent / "tools" / "docstring_check.py"
spec = importlib.util.spec_from_file_location("docstring_check", TOOL)
docstring_check = importlib.util.module_from_spec(spec)
spec.loader.exec_module(docstring_check)


def test_the_checker_catches_an_undocumented_parameter(tmp_path):
    module = tmp_path / "example.py"
    module.write_text(
        'def documented(x, q):\n    """Doc.\n\n    Args:\n        x: A length, in [m].\n    """\n\n'
        'def undocumented(x, y):\n    """Doc.\n\n    Args:\n        x: A length, in [m].\n    """\n'
    )
    docstring_check.ROOT = tmp_path.parent
    try:
        found = docstring_check.problems_in(module)
    finally:
        docstring_check.ROOT = TOOL.parent.parent / "puma_control"
    assert len(found) == 1 and "undocumented" in found[0] and found[0].endswith("y")


def test_every_public_parameter_is_documented():
    assert docstring_check.problems() == []
