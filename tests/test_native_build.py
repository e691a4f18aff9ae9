"""The build hook leaves the compiled plant step out, with a one-line notice, where it cannot
be built, so that ``pip install .`` works without a C++ compiler."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture()
def hook():
    spec = importlib.util.spec_from_file_location("hatch_build", ROOT / "hatch_build.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_no_compiler_builds_without_the_extension(hook, monkeypatch, tmp_path, capsys):
    monkeypatch.delenv("CXX", raising=False)
    monkeypatch.setattr(hook.shutil, "which", lambda name: None)
    assert hook.compile_native(ROOT, tmp_path) is None
    assert list(tmp_path.iterdir()) == []
    notice = capsys.readouterr().err.strip().splitlines()
    assert len(notice) == 1 and notice[0].startswith("puma-control: missing a C++ compiler")  # and maybe more
    assert notice[0].endswith("; building without the compiled plant step")


def test_the_switch_skips_the_compile(hook, monkeypatch, tmp_path, capsys):
    monkeypatch.setenv("PUMA_CONTROL_BUILD_NATIVE", "0")
    assert hook.compile_native(ROOT, tmp_path) is None
    assert "PUMA_CONTROL_BUILD_NATIVE=0" in capsys.readouterr().err


def test_a_failing_compile_builds_without_the_extension(hook, monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(hook, "SOURCE", Path("no-such-file.cpp"))
    monkeypatch.setattr(hook, "_cmeel_include", lambda: tmp_path)  # any folder: the compile fails first
    pytest.importorskip("pybind11")
    if hook._compiler() is None:
        pytest.skip("no C++ compiler here")
    assert hook.compile_native(ROOT, tmp_path) is None
    assert "did not build; using the Python step" in capsys.readouterr().err
