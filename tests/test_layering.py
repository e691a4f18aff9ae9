"""The package's layering: no import cycle, the core never imports the report layer, and the
sub-package rules of tools/import_graph.py (controllers see robots only through the protocol)."""

from __future__ import annotations

import importlib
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


# Where users import from, before the modules over 300 lines were split by concept.
PUBLIC_PATHS = {
    "puma_control": ("load_puma", "PinocchioModel", "RobotModel"),
    "puma_control.model.pinocchio_model": ("PinocchioModel",),
    "puma_control.model.protocol": (
        "RobotModel",
        "FrameDynamicsTerms",
        "frame_dynamics_terms",
        "frame_pose_and_jacobian",
        "without_input_checks",
    ),
    "puma_control.controllers": ("SlidingAdaptive", "slotine_li_regressor", "HybridForceMotion"),
    "puma_control.controllers.sliding_adaptive": ("SlidingAdaptive", "slotine_li_regressor", "REGRESSOR_METHODS"),
    "puma_control.analysis": ("step_response", "StepResponseMetrics", "tracking_errors"),
    "puma_control.analysis.metrics": ("step_response", "StepResponseMetrics", "rms", "steady_state_error"),
    "puma_control.trajectories.profiles": ("Constant", "Profile", "ProfileLike", "Ramp", "Step", "Steps", "as_profile"),
    "puma_control.environment": ("PenaltyWall", "PenaltyContact", "SpringWall", "Steps"),
    "puma_control.sweeps": ("Grid", "RandomDesign", "Uniform", "LogUniform", "IntegerRange", "Choice", "Point"),
    "puma_control.report.arm_table": ("STUDIES", "arm_table", "markdown_table", "impedance_hold", "hybrid_force"),
}


def test_split_modules_keep_their_public_import_paths():
    missing = [
        f"{module}.{name}"
        for module, names in PUBLIC_PATHS.items()
        for name in names
        if not hasattr(importlib.import_module(module), name)
    ]
    assert missing == []


def test_a_derived_pinocchio_model_keeps_its_class():
    from puma_control import PinocchioModel, load_puma

    model = load_puma()
    for derived in (model.with_payload(1.0), model.perturbed(0.1, seed=0), model.without_input_checks()):
        assert type(derived) is PinocchioModel
        assert derived.frame_names == model.frame_names
