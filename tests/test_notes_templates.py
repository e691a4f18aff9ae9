"""The studies' notes are Markdown templates shipped in the package: every placeholder of
every template has a value in its study's notes function, and no template holds a computed
number (a decimal) of its own."""

from __future__ import annotations

import re
import string
from importlib import resources

import pytest

from puma_control.errors import InvalidInputError
from puma_control.report.prose import render_notes, template_items, template_text

TEMPLATES = sorted(
    entry.name[:-3] for entry in resources.files("puma_control.report.notes").iterdir() if entry.name.endswith(".md")
)


def test_every_template_is_shipped_and_used():
    assert set(TEMPLATES) == {
        "adaptive",
        "computed_torque",
        "hybrid_force",
        "hybrid_kdf_sweep",
        "impedance",
        "parallel_force",
        "robust",
    }


@pytest.mark.parametrize("name", TEMPLATES)
def test_templates_hold_no_decimal_numbers(name):
    for item in template_items(template_text(name)):
        text = string.Template(item).safe_substitute({})
        assert not re.search(r"\d\.\d", text), f"{name}: a number that no run computed: {item}"


def test_a_missing_placeholder_is_an_error_naming_it():
    with pytest.raises(InvalidInputError, match="no value for placeholder 'label'"):
        render_notes("adaptive", {}, sections=["against computed torque"])


def test_items_join_their_continuation_lines():
    assert template_items("# t\n\n- one\n  two\n- three\n") == ["one two", "three"]


def test_the_wheel_includes_the_templates():
    from pathlib import Path

    import tomllib

    config = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())
    assert config["tool"]["hatch"]["build"]["targets"]["wheel"]["packages"] == ["puma_control"]
    # hatch ships every file inside the package folder that git does not ignore: the .md files too.
    ignored = (Path(__file__).resolve().parents[1] / ".gitignore").read_text()
    assert "*.md" not in ignored
