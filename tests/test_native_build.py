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


def _project(root: Path, sources: dict[str, str]) -> Path:
    """A project folder whose native/ holds ``sources`` (file name -> text)."""
    (root / "native").mkdir(parents=True)
    for name, text in sources.items():
        (root / "native" / name).write_text(text)
    return root


@pytest.fixture()
def compiler(hook, monkeypatch, tmp_path):
    pytest.importorskip("pybind11")
    if hook._compiler() is None:
        pytest.skip("no C++ compiler here")
    monkeypatch.setattr(hook, "_cmeel_include", lambda: tmp_path)  # these sources need no header


def test_a_failing_compile_builds_without_the_extension(hook, compiler, tmp_path, capsys):
    root = _project(tmp_path / "project", {"good.cpp": "int good() { return 1; }\n", "bad.cpp": "this is not C++\n"})
    out = tmp_path / "out"
    out.mkdir()
    assert hook.compile_native(root, out) is None
    assert list(out.iterdir()) == []
    assert "did not build; using the Python step" in capsys.readouterr().err


def test_the_object_cache_recompiles_only_what_changed(hook, compiler, tmp_path):
    header = "#pragma once\ninline int shared() { return 2; }\n"
    root = _project(
        tmp_path / "project",
        {"shared.hpp": header, "user.cpp": '#include "shared.hpp"\nint user() { return shared(); }\n',
         "alone.cpp": "int alone() { return 3; }\n"},
    )  # fmt: skip
    out, cache = tmp_path / "out", tmp_path / "cache"
    out.mkdir()
    assert hook.compile_native(root, out, cache) is not None
    first = {path.name for path in cache.glob("*.o")}
    assert len(first) == 2
    assert hook.compile_native(root, out, cache) is not None
    assert {path.name for path in cache.glob("*.o")} == first  # nothing recompiled
    (root / "native" / "shared.hpp").write_text(header.replace("2", "4"))
    assert hook.compile_native(root, out, cache) is not None
    new = {path.name for path in cache.glob("*.o")} - first
    assert [name.split("-")[0] for name in new] == ["user"]  # the header's user only
