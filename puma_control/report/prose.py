"""Notes and conclusions of the studies: Markdown templates filled from metrics.

Each study's notes are a Markdown list in ``puma_control/report/notes/<name>.md``, one
``- `` item per note (an item may continue on indented lines). Placeholders are
:class:`string.Template` names (``$rms`` or ``${rms}``); the study's ``notes`` function fills
them with numbers formatted from its metrics or with its named inputs, so a template holds no
number that no run computed. Every placeholder must be filled (a missing one is an error).
"""

from __future__ import annotations

import string
from collections.abc import Mapping, Sequence
from importlib import resources

from puma_control.errors import InvalidInputError


def template_text(name: str) -> str:
    """The text of the notes template ``name`` (``notes/<name>.md`` in the package).

    Args:
        name: The study's name.
    """
    return resources.files("puma_control.report.notes").joinpath(f"{name}.md").read_text(encoding="utf-8")


def template_items(text: str) -> list[str]:
    """The items of a Markdown list, each joined into one line (text outside items is ignored).

    Args:
        text: Markdown with ``- `` items; continuation lines are indented.
    """
    items: list[str] = []
    for line in text.splitlines():
        if line.startswith("- "):
            items.append(line[2:].strip())
        elif line.startswith(" ") and items and line.strip():
            items[-1] += " " + line.strip()
    return items


def render_notes(name: str, values: Mapping[str, object], *, sections: Sequence[str] | None = None) -> list[str]:
    """Fill the notes template ``name`` with ``values``.

    Args:
        name: The template (the study's name).
        values: Placeholder -> value (strings already formatted, or numbers shown with ``str``).
        sections: If given, only the items of these ``## `` sections, in this order (a study
            with optional notes); by default every item.

    Raises:
        InvalidInputError: A placeholder of the template has no value.
    """
    text = template_text(name)
    if sections is not None:
        chunks = {}
        for chunk in text.split("\n## ")[1:]:
            title, _, body = chunk.partition("\n")
            chunks[title.strip()] = body
        text = "\n".join(chunks[section] for section in sections)
    try:
        return [string.Template(item).substitute(values) for item in template_items(text)]
    except KeyError as exc:
        raise InvalidInputError(f"notes template {name!r}: no value for placeholder {exc.args[0]!r}") from None


def joined(values: Sequence[float], spec: str, unit: str = "") -> str:
    """``[1.234, 5.6]`` -> ``"1.23, 5.60"`` with ``spec`` ``".2f"``; each with ``unit`` if given.

    Args:
        values: The numbers.
        spec: Format spec of each.
        unit: Appended to each (``"%"``, ``" s"``).
    """
    return ", ".join(format(value, spec) + unit for value in values)
