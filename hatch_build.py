"""Build hook: compile the plant step ``puma_control._native`` (``native/plant_step.cpp``).

One translation unit, -O2, against Pinocchio's header-only algorithms (the ``libpinocchio``
headers), Eigen (``cmeel-eigen``) and pybind11, all build requirements of ``pyproject.toml``.
Where no C++ compiler is found, or the compile fails, the wheel is built without the
extension and the package runs its pure-Python plant step (``puma-control info`` says which);
``PUMA_CONTROL_BUILD_NATIVE=0`` skips the compile.

A standard build also places the module next to the sources (ignored by git), so that tests
run from the checkout (``python -m pytest``) use it; for development, ``python hatch_build.py``
compiles it there alone.
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

SOURCE = Path("native") / "plant_step.cpp"
FLAGS = [
    "-O2",
    "-std=c++17",
    "-shared",
    "-fPIC",
    "-fvisibility=hidden",
    "-DNDEBUG",
    "-ffp-contract=off",  # no fused multiply-add: the Python step's roundings
    "-DBOOST_VARIANT_USE_RELAXED_GET_BY_DEFAULT",  # the short joint list has no mimic joint
    "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",  # as Pinocchio's own CMake target sets it
]


def _cmeel_include() -> Path | None:
    """The ``cmeel.prefix/include`` folder on ``sys.path`` that holds Pinocchio and Eigen."""
    for entry in sys.path:
        include = Path(entry) / "cmeel.prefix" / "include"
        if (include / "pinocchio").is_dir() and (include / "eigen3").is_dir():
            return include
    return None


def _compiler() -> list[str] | None:
    """The C++ compiler command: ``$CXX``, Python's own, or ``c++``/``g++``/``clang++``."""
    for candidate in (os.environ.get("CXX"), sysconfig.get_config_var("CXX"), "c++", "g++", "clang++"):
        if candidate:
            command = shlex.split(candidate)
            if command and shutil.which(command[0]):
                return command
    return None


def compile_native(root: Path, out_dir: Path) -> Path | None:
    """Compile the extension into ``out_dir``; None (with a notice on stderr) if it cannot be built.

    Args:
        root: The project folder (holds ``native/plant_step.cpp``).
        out_dir: Folder for the compiled module.
    """
    if os.environ.get("PUMA_CONTROL_BUILD_NATIVE", "1") == "0":
        print("puma-control: PUMA_CONTROL_BUILD_NATIVE=0, the compiled plant step is not built", file=sys.stderr)
        return None
    compiler, include = _compiler(), _cmeel_include()
    try:
        import pybind11
    except ImportError:
        pybind11 = None  # type: ignore[assignment]
    missing = [
        name
        for name, found in (("a C++ compiler", compiler), ("pybind11", pybind11), ("Pinocchio/Eigen headers", include))
        if not found
    ]
    if missing:
        print(f"puma-control: missing {', '.join(missing)}; building without the compiled plant step", file=sys.stderr)
        return None
    assert compiler is not None and include is not None and pybind11 is not None
    target = out_dir / f"_native{sysconfig.get_config_var('EXT_SUFFIX')}"
    command = [
        *compiler,
        *FLAGS,
        f"-I{pybind11.get_include()}",
        f"-I{sysconfig.get_paths()['include']}",
        f"-I{include}",
        f"-I{include / 'eigen3'}",
        str(root / SOURCE),
        "-o",
        str(target),
    ]
    started = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        print(
            f"puma-control: the compiled plant step did not build; using the Python step:\n{done.stderr[-3000:]}",
            file=sys.stderr,
        )
        return None
    print(f"puma-control: compiled {target.name} in {time.perf_counter() - started:.0f} s", file=sys.stderr)
    return target


def _place_in_source_tree(built: Path, root: Path) -> None:
    """Copy the module next to the sources too (git ignores it), so that code run from the
    checkout, such as ``python -m pytest`` there, uses the same compiled step as the installed
    package; by a rename, so that a process that has an older copy loaded keeps it intact."""
    target = root / "puma_control" / built.name
    if target.parent.is_dir():
        staged = target.with_name(f".{os.getpid()}.{built.name}")
        shutil.copy2(built, staged)
        os.replace(staged, target)


try:
    from hatchling.builders.hooks.plugin.interface import BuildHookInterface
except ImportError:  # run as a script outside a build
    BuildHookInterface = object  # type: ignore[assignment,misc]


class NativeBuildHook(BuildHookInterface):  # type: ignore[misc,valid-type]
    """Adds the compiled extension to the wheel (or, for an editable install, next to the sources)."""

    def initialize(self, version: str, build_data: dict) -> None:
        """Compile before the wheel is assembled.

        Args:
            version: ``"standard"`` or ``"editable"``.
            build_data: Hatch's build data; gets the extension and a platform tag.
        """
        if self.target_name != "wheel":
            return
        root = Path(self.root)
        if version == "editable":
            built = compile_native(root, root / "puma_control")
        else:
            built = compile_native(root, Path(tempfile.mkdtemp(prefix="puma-native-")))
            if built is not None:
                build_data["force_include"][str(built)] = f"puma_control/{built.name}"
                _place_in_source_tree(built, root)
        if built is not None:
            build_data["pure_python"] = False
            build_data["infer_tag"] = True


if __name__ == "__main__":
    here = Path(__file__).resolve().parent
    built = compile_native(here, Path(tempfile.mkdtemp(prefix="puma-native-")))
    if built is not None:
        _place_in_source_tree(built, here)
    sys.exit(0 if built is not None else 1)
