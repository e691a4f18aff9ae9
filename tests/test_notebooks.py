"""Every notebook runs top to bottom (executed with nbclient in a temporary folder), its figures
come out as images and its 3-D views as embedded scenes.

Cells tagged ``figure`` must yield an ``image/png`` output, cells tagged ``3d`` an embedded
Meshcat scene; no cell may print a figure's text repr instead of drawing it. Each study
notebook states its law, shows figures and a 3-D view, and ends with a "Try this" exercise.
"""

from __future__ import annotations

import time
from pathlib import Path

import nbclient
import nbformat
import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.ipynb"))
STUDY_NOTEBOOKS = [p for p in NOTEBOOKS if not p.stem.startswith("00_")]
NO_SCENE = {"08_sweeps"}  # a table of runs: figures, no single run to draw in 3-D


def _outputs(cell) -> list:
    return cell.get("outputs", []) if cell.cell_type == "code" else []


def _tagged(notebook, tag: str) -> list:
    return [cell for cell in notebook.cells if tag in cell.get("metadata", {}).get("tags", [])]


def test_there_are_notebooks():
    names = {p.stem for p in NOTEBOOKS}
    assert {"06_write_your_own_controller", "07_another_arm", "08_sweeps"} <= names
    assert len(NOTEBOOKS) >= 9


@pytest.mark.parametrize("path", STUDY_NOTEBOOKS, ids=[p.stem for p in STUDY_NOTEBOOKS])
def test_notebook_teaches(path):
    notebook = nbformat.read(path, as_version=4)
    markdown = "\n".join(cell.source for cell in notebook.cells if cell.cell_type == "markdown")
    assert "$$" in markdown  # the law, as equations
    assert _tagged(notebook, "figure")
    assert _tagged(notebook, "3d") or path.stem in NO_SCENE
    assert notebook.cells[-1].cell_type == "markdown" and "Try this" in notebook.cells[-1].source


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs_and_draws(path, tmp_path):
    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        notebook, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    started = time.perf_counter()
    client.execute()
    elapsed = time.perf_counter() - started
    outputs = [output for cell in notebook.cells for output in _outputs(cell)]
    errors = [output for output in outputs if output.output_type == "error"]
    assert not errors, errors[0].get("evalue") if errors else ""
    for cell in _tagged(notebook, "figure"):
        assert any("image/png" in output.get("data", {}) for output in _outputs(cell)), cell.source
    for cell in _tagged(notebook, "3d"):
        html = "".join(output.get("data", {}).get("text/html", "") for output in _outputs(cell))
        assert "<iframe srcdoc=" in html and "MeshCat.Viewer" in html, cell.source
    undrawn = [
        output
        for output in outputs
        if output.get("data", {}).get("text/plain", "").startswith("<Figure size")
        and "image/png" not in output.get("data", {})
    ]
    assert not undrawn  # a figure printed as text, not drawn
    images = sum("image/png" in output.get("data", {}) for output in outputs)
    views = sum("MeshCat.Viewer" in output.get("data", {}).get("text/html", "") for output in outputs)
    print(f"\n{path.name}: {elapsed:.1f} s, {images} images, {views} 3-D views")
