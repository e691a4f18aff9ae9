"""Run mutation testing (mutmut) on the groups of ``scripts/mutation_groups.toml``.

Each group mutates its source files and runs only its targeted tests, in a temporary copy of
the repository (so no ``mutants/`` folder lands in the work tree). Prints, per group, the
number of mutants, how many the tests killed, the kill rate and the surviving mutants, and
writes the same as JSON.

Usage::

    python scripts/mutation_test.py [--groups claims metrics] [--jobs 2] [--out mutation.json]

Needs ``pip install mutmut``. It is slow (minutes to hours per group on two cores); it is
not part of CI.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
COPIED = ("puma_control", "tests", "urdf", "pyproject.toml", "README.md", "notebooks", "benchmarks")
KILLED = {"killed", "timeout", "segfault", "suspicious"}


def _copy_repository(target: Path) -> None:
    for name in COPIED:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(source, target / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        elif source.exists():
            shutil.copy2(source, target / name)
    # mutmut reads setup.cfg when pyproject.toml has no [tool.mutmut]
    text = (target / "pyproject.toml").read_text()
    if "[tool.mutmut]" in text:
        raise SystemExit("pyproject.toml has a [tool.mutmut] section; this script writes its own setup.cfg")


def _environment() -> dict[str, str]:
    """This process's environment without PYTHONPATH: the tests must import the mutated copy."""
    return {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}


def run_group(group: dict, jobs: int) -> dict:
    """Run mutmut on one group; return its counts and survivors.

    Args:
        group: ``name``, ``source`` (files to mutate) and ``tests`` (targeted tests).
        jobs: mutmut's ``--max-children``.
    """
    with tempfile.TemporaryDirectory(prefix=f"mutation-{group['name']}-") as folder:
        work = Path(folder)
        _copy_repository(work)
        # The whole package is copied (so the tests import the mutated copy, not an installed
        # one); only the group's files are mutated.
        lines = ["[mutmut]", "source_paths=", "    puma_control", "only_mutate="] + [
            f"    {p}" for p in group["source"]
        ]
        lines += ["pytest_add_cli_args_test_selection="] + [f"    {path}" for path in group["tests"]]
        lines += [
            "also_copy=",
            "    urdf",
            "    tests",
            "pytest_add_cli_args=",
            "    -q",
            "    -x",
            "    -p",
            "    no:cacheprovider",
        ]
        (work / "setup.cfg").write_text("\n".join(lines) + "\n")
        run = subprocess.run(
            [sys.executable, "-m", "mutmut", "run", "--max-children", str(jobs)],
            cwd=work,
            capture_output=True,
            text=True,
            env=_environment(),
        )
        listing = subprocess.run(
            [sys.executable, "-m", "mutmut", "results", "--all", "true"],
            cwd=work,
            capture_output=True,
            text=True,
            env=_environment(),
        )
        statuses = {}
        for line in listing.stdout.splitlines():
            name, _, status = line.strip().rpartition(": ")
            if name:
                statuses[name] = status.strip()
        survivors = sorted(name for name, status in statuses.items() if status == "survived")
        diffs = {}
        for name in survivors:
            shown = subprocess.run(
                [sys.executable, "-m", "mutmut", "show", name],
                cwd=work,
                capture_output=True,
                text=True,
                env=_environment(),
            )
            diffs[name] = shown.stdout
        total = len(statuses)
        killed = sum(status in KILLED for status in statuses.values())
        return {
            "group": group["name"],
            "mutants": total,
            "killed": killed,
            "kill_rate_percent": round(100.0 * killed / total, 1) if total else float("nan"),
            "statuses": {s: sum(v == s for v in statuses.values()) for s in sorted(set(statuses.values()))},
            "survivors": diffs,
            "mutmut_exit_code": run.returncode,
            "mutmut_tail": run.stdout[-2000:] + run.stderr[-2000:],
        }


def main() -> int:
    """Parse the command line and run the chosen groups."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--groups", nargs="*", default=None, help="group names (default: all)")
    parser.add_argument("--jobs", type=int, default=2, help="parallel mutants (mutmut --max-children)")
    parser.add_argument("--out", default="mutation.json", help="JSON summary")
    args = parser.parse_args()
    groups = tomllib.loads((ROOT / "scripts" / "mutation_groups.toml").read_text())["group"]
    chosen = [g for g in groups if args.groups is None or g["name"] in args.groups]
    summaries = []
    for group in chosen:
        summary = run_group(group, args.jobs)
        summaries.append(summary)
        print(
            f"{summary['group']}: {summary['killed']} of {summary['mutants']} killed "
            f"({summary['kill_rate_percent']} %); {summary['statuses']}",
            flush=True,
        )
        for name in summary["survivors"]:
            print(f"  survived: {name}")
    Path(args.out).write_text(json.dumps(summaries, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
