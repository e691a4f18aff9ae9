"""A seeded fuzz of the URDF loader: mutations of the shipped PUMA 560 file each either load
into a model with a finite, positive-definite mass matrix, or raise the package's error, whose
message ends with what to do (the catalogue's convention). No other exception, crash or hang
(each load runs under a guard).

Run ``python tests/test_urdf_fuzz.py`` for the outcome counts of the fuzz.
"""

from __future__ import annotations

import sys
import warnings
from collections import Counter
from pathlib import Path

import numpy as np

from puma_control import PinocchioModel
from puma_control.errors import PumaControlError
from puma_control.robots.puma560 import puma_urdf_path

MUTATIONS = 400
"""Mutated files per run."""

SEED = 20261215
"""Seed of the mutations (a fixed seed: every CI run tries the same files)."""

LOAD_GUARD_SECONDS = 10
"""Longest time one load may take before it counts as a hang, in [s]."""

_NUMBERS = ["nan", "inf", "-inf", "-1", "0", "1e308", "-1e308", "", "x", "1e999", "0x10", "1,5", "  ", "1 2"]
_WORDS = ["link1", "link2", "base_link", "joint1", "joint3", "ee", "robot", "revolute", "fixed", "continuous"]
_TAGS = ["link", "joint", "robot", "inertial", "origin", "mass", "inertia", "limit", "axis", "parent", "child"]


def _number_spans(text: str) -> list[tuple[int, int]]:
    import re

    return [match.span() for match in re.finditer(r"-?\d+(\.\d+)?(e-?\d+)?", text)]


def mutate(text: str, rng: np.random.Generator) -> tuple[str, bytes]:
    """One random edit of ``text``: ``(description, new file content)``.

    Args:
        text: The URDF text.
        rng: The random generator.
    """
    kind = int(rng.integers(10))
    n = len(text)
    lines = text.splitlines(keepends=True)
    if kind == 0:
        spans = _number_spans(text)
        start, end = spans[int(rng.integers(len(spans)))]
        new = _NUMBERS[int(rng.integers(len(_NUMBERS)))]
        return f"number at {start} -> {new!r}", (text[:start] + new + text[end:]).encode()
    if kind == 1:
        start = int(rng.integers(n))
        length = int(rng.integers(1, 60))
        return f"delete {length} chars at {start}", (text[:start] + text[start + length :]).encode()
    if kind == 2:
        cut = int(rng.integers(n))
        return f"truncate at {cut}", text[:cut].encode()
    if kind == 3:
        i = int(rng.integers(len(lines)))
        return f"duplicate line {i}", "".join(lines[: i + 1] + lines[i:]).encode()
    if kind == 4:
        i = int(rng.integers(len(lines)))
        return f"delete line {i}", "".join(lines[:i] + lines[i + 1 :]).encode()
    if kind == 5:
        i, j = (int(x) for x in rng.integers(len(lines), size=2))
        lines[i], lines[j] = lines[j], lines[i]
        return f"swap lines {i} and {j}", "".join(lines).encode()
    if kind == 6:
        old, new = (_WORDS[int(x)] for x in rng.integers(len(_WORDS), size=2))
        return f"first {old!r} -> {new!r}", text.replace(f'"{old}"', f'"{new}"', 1).encode()
    if kind == 7:
        at = int(rng.integers(n))
        junk = bytes(int(x) for x in rng.integers(0, 256, size=int(rng.integers(1, 8))))
        return f"insert bytes {junk!r} at {at}", text[:at].encode() + junk + text[at:].encode()
    if kind == 8:
        at = int(rng.integers(n))
        char = chr(int(rng.integers(32, 127)))
        return f"char at {at} -> {char!r}", (text[:at] + char + text[at + 1 :]).encode()
    old, new = (_TAGS[int(x)] for x in rng.integers(len(_TAGS), size=2))
    return f"first <{old} -> <{new}", text.replace(f"<{old}", f"<{new}", 1).encode()


def load_outcome(path: Path, *, strict_inertia: bool) -> str:
    """``"loaded"`` or the package error's class name; any other exception propagates.

    Args:
        path: The mutated file.
        strict_inertia: Passed to ``PinocchioModel.from_urdf``.
    """
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = PinocchioModel.from_urdf(path, strict_inertia=strict_inertia)
    except PumaControlError as exc:
        from test_hardening_catalogue import REMEDY_VERBS

        assert exc.remedy.split(" ", 1)[0] in REMEDY_VERBS, f"no what-to-do in: {exc}"
        return type(exc).__name__
    mass = model.mass_matrix(np.zeros(model.nq))
    assert np.isfinite(mass).all() and np.linalg.eigvalsh(mass).min() > 0, path.read_bytes()
    return "loaded"


def run_fuzz(folder: Path, mutations: int = MUTATIONS, seed: int = SEED) -> Counter:
    """Load ``mutations`` mutated PUMA files; return how often each outcome happened.

    Args:
        folder: Where the mutated files are written.
        mutations: How many.
        seed: Seed of the mutations.
    """
    from test_hardening_catalogue import hang_guard

    rng = np.random.default_rng(seed)
    text = puma_urdf_path("true").read_text()
    outcomes: Counter = Counter()
    for i in range(mutations):
        description, content = mutate(text, rng)
        path = folder / f"mutant_{i}.urdf"
        path.write_bytes(content)
        try:
            with hang_guard(LOAD_GUARD_SECONDS):
                outcomes[load_outcome(path, strict_inertia=bool(i % 2))] += 1
        except Exception as exc:
            raise AssertionError(f"mutation {i} ({description}) raised {type(exc).__name__}: {exc}") from exc
    return outcomes


def test_mutated_puma_files_load_or_raise_the_package_error(tmp_path):
    outcomes = run_fuzz(tmp_path)
    assert sum(outcomes.values()) == MUTATIONS
    assert outcomes["loaded"] > 0 and outcomes["URDFError"] > 0  # the fuzz reaches both ends


def test_the_unmutated_file_loads():
    assert load_outcome(puma_urdf_path("true"), strict_inertia=True) == "loaded"


if __name__ == "__main__":
    import tempfile
    import time

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    with tempfile.TemporaryDirectory() as folder:
        started = time.perf_counter()
        counts = run_fuzz(Path(folder), mutations=int(sys.argv[1]) if len(sys.argv) > 1 else MUTATIONS)
        print(dict(counts), f"in {time.perf_counter() - started:.1f} s")
