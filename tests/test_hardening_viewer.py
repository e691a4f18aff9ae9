"""Catalogue: bad input to the viewer's public functions (checked before any scene is built)."""

from __future__ import annotations

import numpy as np
import pytest
from test_hardening_catalogue import Case, case_ids, check_case

from puma_control import PinocchioModel, load_puma
from puma_control.errors import UnsupportedOperationError, URDFFileNotFoundError
from puma_control.simulation.result import SimulationResult


def result(metadata: dict) -> SimulationResult:
    rows = 3
    return SimulationResult(
        t=np.arange(rows) * 1e-3,
        **{name: np.zeros((rows, 3)) for name in ("q", "v", "tau", "tau_command", "ee_position", "ee_velocity")},
        external_wrench=np.zeros((rows, 6)),
        contact_force=np.zeros((rows, 3)),
        metadata=metadata,
    )


def save_html(metadata: dict):
    def action(tmp_path):
        from puma_control.viz import save_result_html

        return save_result_html(result(metadata), tmp_path / "view.html")

    return action


def viewer_of_a_model_without_urdf(tmp_path):
    from puma_control.viz import MeshcatViewer

    return MeshcatViewer(PinocchioModel(load_puma().pinocchio_model))


CASES = [
    Case(
        "result without a plant URDF",
        save_html({"plant": {"name": "arm"}}),
        UnsupportedOperationError,
        "names no URDF file",
        remedy="draw it with MeshcatViewer(plant_model).show_result(result) and the plant's model",
    ),
    Case(
        "result whose URDF file is gone",
        save_html({"plant": {"urdf": "/nonexistent/arm.urdf"}}),
        URDFFileNotFoundError,
        "not found",
        remedy="check the path (relative paths start at",
    ),
    Case(
        "viewer of a model built without a URDF file",
        viewer_of_a_model_without_urdf,
        UnsupportedOperationError,
        "URDF",
        remedy="load it with PinocchioModel.from_urdf or load_puma",
    ),
]


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_bad_viewer_input(case, tmp_path):
    check_case(case, tmp_path)
