"""The puma-control command."""

from __future__ import annotations

from puma_control.cli import main
from puma_control.robots.puma_urdf import puma_urdf_string


def test_info_prints_all_four_models(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    for name in ("puma560_true_3dof", "puma560_true_6dof", "puma560_planar_3dof", "puma560_planar_6dof"):
        assert name in out
    assert "mass matrix H(qn)" in out and "wrist_center" in out and "joint6" in out
    assert "17.400" in out  # link 2's mass


def test_urdf_writes_the_generated_files(tmp_path, capsys):
    assert main(["urdf", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "puma560.urdf").read_text() == puma_urdf_string("true")
    assert (tmp_path / "puma560_planar.urdf").read_text() == puma_urdf_string("planar")


def test_output_piped_into_a_reader_that_stops_early_ends_quietly(tmp_path):
    """``puma-control info | head -1``: the closed pipe ends the command without a traceback."""
    import subprocess
    import sys

    command = f"{sys.executable} -m puma_control.cli info | head -1"
    done = subprocess.run(command, shell=True, capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert done.stdout.startswith("puma-control"), done.stdout
    assert "Traceback" not in done.stderr, done.stderr
    assert "BrokenPipeError" not in done.stderr, done.stderr
