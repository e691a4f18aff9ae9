"""docs/controllers.md is the controllers' docstrings as tools/controller_docs.py writes them,
every controller the package exports has its section, and every section the report's notes
name exists."""

from __future__ import annotations

import importlib.util
import inspect
import re
from importlib import resources
from pathlib import Path

import puma_control.controllers as controllers

TOOLS = Path(__file__).resolve().parent.parent / "tools"
_spec = importlib.util.spec_from_file_location("controller_docs", TOOLS / "controller_docs.py")
controller_docs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(controller_docs)

NOTE_REFERENCE = re.compile(r"`([A-Za-z-]+)` in docs/controllers\.md")
"""How a note names a controller's section: ``the Lyapunov function of `SlidingAdaptive` in docs/controllers.md``."""


def _notes() -> dict[str, str]:
    files = resources.files("puma_control.report.notes")
    return {entry.name: entry.read_text() for entry in files.iterdir() if entry.name.endswith(".md")}


def test_the_page_is_what_the_docstrings_give():
    assert controller_docs.PAGE.read_text() == controller_docs.page(), (
        "docs/controllers.md is out of date: run python tools/controller_docs.py"
    )


def test_every_exported_controller_has_its_section():
    documented = {name for _, _, classes in controller_docs.CONTROLLERS for name in classes}
    exported = {
        name
        for name in controllers.__all__
        if inspect.isclass(getattr(controllers, name))
        and callable(getattr(getattr(controllers, name), "update", None))
        and not inspect.isabstract(getattr(controllers, name))
        and name != "Controller"
    }
    assert exported - documented == set()


def test_the_page_states_each_law_with_its_units():
    text = controller_docs.page()
    for _, title, _ in controller_docs.CONTROLLERS:
        section = text.split(f"## {title}\n", 1)[1].split("\n## ", 1)[0]
        assert "[" in section and "]" in section, f"{title}: no unit in [brackets]"
    assert "tau = Y_SL â - K s" in text  # the adaptive law, from the module docstring


def test_every_section_the_notes_name_exists():
    titles = {title for _, title, _ in controller_docs.CONTROLLERS}
    named = {name for text in _notes().values() for name in NOTE_REFERENCE.findall(" ".join(text.split()))}
    assert named, "the notes name no controller section"
    assert named - titles == set()


def test_the_notes_do_not_restate_the_control_laws():
    laws = [
        "dV/dt = -s'Ks",  # SlidingAdaptive's Lyapunov derivative
        "V = 1/2 s'Hs",  # its Lyapunov function
        "f_d + K_f (f_d - f) = f",  # HybridForceMotion at rest
        "K_A f'' + K_V f' + k_e f",  # ParallelForceMotion's force loop
        "K (p - p_d) = f_ext",  # TaskSpaceImpedance at rest
    ]
    for name, text in _notes().items():
        flat = " ".join(text.split())
        for law in laws:
            assert law not in flat, f"{name} restates {law!r}; name the controller's section instead"
