"""Build hook: compile the plant step and laws ``puma_control._native`` (``native/*.cpp``).

Each translation unit of ``native/`` is compiled on its own (in parallel, one per core), -O2,
against Pinocchio's header-only algorithms (the ``libpinocchio`` headers), Eigen
(``cmeel-eigen``) and pybind11, all build requirements of ``pyproject.toml``, and the objects
are linked into one module. Only ``native/plant.cpp`` includes Pinocchio's algorithms; the
laws see the plant through ``native/plant.hpp`` (Eigen only), so they compile quickly.
Where no C++ compiler is found, or the compile fails, the wheel is built without the
extension and the package runs its pure-Python plant step (``puma-control info`` says which);
``PUMA_CONTROL_BUILD_NATIVE=0`` skips the compile.

A standard build also places the module next to the sources (ignored by git), so that tests
run from the checkout (``python -m pytest``) use it; for development, ``python hatch_build.py``
compiles it there alone, and keeps the objects in ``build/native`` so that the next run
recompiles only the translation units whose source (or a header of ``native/``) changed.
"""

from __future__ import annotations

import hashlib
import os
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

SOURCES = Path("native")
FLAGS = [
    "-O2",
    "-std=c++17",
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


def _local_includes(source: Path) -> set[Path]:
    """The headers of ``native/`` that ``source`` includes, directly or through another."""
    found: set[Path] = set()
    pending = [source]
    while pending:
        for line in pending.pop().read_text().splitlines():
            if line.startswith('#include "'):
                header = source.parent / line.split('"')[1]
                if header.is_file() and header not in found:
                    found.add(header)
                    pending.append(header)
    return found


def compile_native(root: Path, out_dir: Path, cache: Path | None = None) -> Path | None:
    """Compile the extension into ``out_dir``; None (with a notice on stderr) if it cannot be built.

    Args:
        root: The project folder (holds ``native/*.cpp``).
        out_dir: Folder for the compiled module.
        cache: Folder that keeps the objects between builds (keyed by the compiler, the flags,
            the source and the headers), or None to compile everything afresh.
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
    options = [
        *FLAGS,
        f"-I{pybind11.get_include()}",
        f"-I{sysconfig.get_paths()['include']}",
        f"-I{include}",
        f"-I{include / 'eigen3'}",
    ]
    sources = sorted((root / SOURCES).glob("*.cpp"))
    objects_dir = cache if cache is not None else Path(tempfile.mkdtemp(prefix="puma-native-objects-"))
    objects_dir.mkdir(parents=True, exist_ok=True)

    def compile_one(source: Path) -> tuple[Path, subprocess.CompletedProcess | None]:
        headers = b"".join(path.read_bytes() for path in sorted(_local_includes(source)))
        key = hashlib.sha256("\0".join([*compiler, *options]).encode() + headers + source.read_bytes()).hexdigest()
        obj = objects_dir / f"{source.stem}-{key[:16]}.o"
        if obj.exists():
            return obj, None
        staged = obj.with_name(f".{os.getpid()}.{obj.name}")
        done = subprocess.run(
            [*compiler, *options, "-c", str(source), "-o", str(staged)], capture_output=True, text=True, check=False
        )
        if done.returncode == 0:
            os.replace(staged, obj)
        return obj, done

    started = time.perf_counter()
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        results = list(pool.map(compile_one, sources))
    failed = [done for _, done in results if done is not None and done.returncode != 0]
    if not failed:
        objects = [str(obj) for obj, _ in results]
        failed = [
            done
            for done in [
                subprocess.run([*compiler, "-shared", *objects, "-o", str(target)], capture_output=True, text=True)
            ]
            if done.returncode != 0
        ]
    if failed:
        print(
            f"puma-control: the compiled plant step did not build; using the Python step:\n{failed[0].stderr[-3000:]}",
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
    built = compile_native(here, Path(tempfile.mkdtemp(prefix="puma-native-")), here / "build" / "native")
    if built is not None:
        _place_in_source_tree(built, here)
    sys.exit(0 if built is not None else 1)
