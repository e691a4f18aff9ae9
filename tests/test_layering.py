"""The package's layering: no import cycle, the core never imports the report layer, and the
sub-package rules of tools/import_graph.py (controllers see robots only through the protocol)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

TOOLS = Path(__file__).resolve().parent.parent / "tools"


def _tool(name: str):
    spec = importlib.util.spec_from_file_location(name, TOOLS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


import_graph = _tool("import_graph")


def test_the_checker_sees_every_module_and_a_planted_cycle():
    graph = import_graph.import_graph()
    assert "puma_control.model.pinocchio_model" in graph
    assert "puma_control.errors" in graph["puma_control.model.pinocchio_model"]
    planted = {"puma_control.a": {"puma_control.b"}, "puma_control.b": {"puma_control.a"}}
    assert import_graph.cycles(planted) == [["puma_control.a", "puma_control.b", "puma_control.a"]]


def test_the_checker_flags_a_core_module_importing_the_report_layer():
    planted = {"puma_control.model.x": {"puma_control.report.studies"}, "puma_control.report.studies": set()}
    assert any("imports the report layer" in line for line in import_graph.violations(planted))
    planted = {
        "puma_control.controllers.x": {"puma_control.model.pinocchio_model"},
        "puma_control.model.pinocchio_model": set(),
    }
    assert any("must not import model.pinocchio_model" in line for line in import_graph.violations(planted))


def test_package_has_no_cycle_and_keeps_its_layers():
    assert import_graph.violations(import_graph.import_graph()) == []


def test_the_checker_flags_a_module_over_the_line_limit(tmp_path):
    package = tmp_path / "puma_control"
    (package / "core").mkdir(parents=True)
    (package / "core" / "long.py").write_text("x = 1\n" * (import_graph.MAX_MODULE_LINES + 1))
    (package / "core" / "short.py").write_text("x = 1\n" * import_graph.MAX_MODULE_LINES)
    found = import_graph.oversized(import_graph.module_lengths(package))
    assert found == [
        f"module puma_control.core.long has {import_graph.MAX_MODULE_LINES + 1} lines "
        f"(more than {import_graph.MAX_MODULE_LINES}): split it by concept"
    ]


def test_no_module_is_over_300_lines():
    assert import_graph.MAX_MODULE_LINES == 300
    assert import_graph.oversized(import_graph.module_lengths()) == []
