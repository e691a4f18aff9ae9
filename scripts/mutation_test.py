"""Run mutation testing (mutmut) on the groups of ``scripts/mutation_groups.toml``.

Each group mutates its source files (in the files of its ``only_functions`` table only the
functions named there) and runs only its targeted tests, in a copy of the repository (so no
``mutants/`` folder lands in the work tree); mutmut runs, per mutant, only the tests that reach
the mutated function. Prints, per group, the number of mutants, how many the tests killed, the
kill rate with and without the survivors explained in ``scripts/mutation_equivalent.md``, and
every other survivor with its diff, and writes the same as JSON.

Usage (ONE worker and lowest priority on a shared machine)::

    nice -n 19 python scripts/mutation_test.py --groups claims metrics --keep /tmp/mut --out mutation.json
    python scripts/mutation_test.py --groups metrics --keep /tmp/mut --summarize-only   # after editing
                                                                                        # mutation_equivalent.md

``mutmut run`` inside a kept folder (``/tmp/mut/<group>``) resumes an interrupted run. After new
tests, run only what the last run left, from its summary (``scripts/mutation_runs/<group>.json``
holds the last one of each group): its survivors, plus every mutant of the functions changed
since its commit; the mutants it killed count as killed::

    nice -n 19 python scripts/mutation_test.py --groups claims --keep /tmp/mut --out claims.json
        --rerun-survivors scripts/mutation_runs/claims.json          # (one line)

``--only 'puma_control.analysis.step_metrics.*'`` runs the mutants matching ``fnmatch`` patterns.

Needs ``pip install mutmut`` (3.x). Not part of CI; how long it takes, measured with one worker
under ``nice -n 19`` on the 2-core development machine:

- an idle machine: about 70 mutants a minute (the metrics group of 204 mutants: 3 min);
- a machine loaded by other work (load average 5-8): whole groups of the sizes below took
  metrics 1345 mutants 603 s, controllers 807 mutants 420 s, simulator 775 mutants 2983 s
  (mutmut's first pass over the simulator's tests about 1 min), claims 1021 mutants about
  50 min (load 7-10), environment (442 mutants then) 218 s with 2 jobs idle; ``--rerun-survivors`` of a kept
  summary runs only its survivors and the changed functions' mutants (seconds to minutes).
  The latest numbers are in ``scripts/mutation_results.md``.
"""

from __future__ import annotations

import argparse
import ast
import difflib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
COPIED = ("puma_control", "tests", "urdf", "pyproject.toml", "README.md", "notebooks", "benchmarks")
KILLED = {"killed", "timeout", "segfault", "suspicious"}
SURVIVED = {"survived", "no tests"}  # a mutant no selected test reaches is not killed either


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


def top_level_functions(source: str) -> list[tuple[str, ast.AST]]:
    """The module-level functions and the methods of module-level classes of a Python source,
    each with its qualified name (``function`` or ``Class.method``).

    Args:
        source: The module's text.
    """
    kinds = ast.FunctionDef | ast.AsyncFunctionDef
    found: list[tuple[str, ast.AST]] = []
    for node in ast.parse(source).body:
        if isinstance(node, kinds):
            found.append((node.name, node))
        elif isinstance(node, ast.ClassDef):
            found += [(f"{node.name}.{item.name}", item) for item in node.body if isinstance(item, kinds)]
    return found


def fence_other_functions(source: str, pattern: str) -> str:
    """``source`` with every module-level function and every method of a module-level class
    whose qualified name (``function`` or ``Class.method``) does not match ``pattern`` between
    ``# pragma: no mutate start`` and ``# pragma: no mutate end`` lines (mutmut leaves it alone);
    a class none of whose methods matches is fenced whole.

    Args:
        source: The module's text.
        pattern: Regular expression (full match) of the qualified names that stay mutated.

    Raises:
        SystemExit: No function matches (a stale pattern after a rename or a split).
    """
    if not any(re.fullmatch(pattern, name) for name, _ in top_level_functions(source)):
        raise SystemExit(f"no top-level function or method matches {pattern!r}")
    kinds = ast.FunctionDef | ast.AsyncFunctionDef
    fenced: list[tuple[ast.AST, bool]] = []  # (node, last statement of its body)
    module = ast.parse(source).body
    for node in module:
        if isinstance(node, kinds) and not re.fullmatch(pattern, node.name):
            fenced.append((node, node is module[-1]))
        elif isinstance(node, ast.ClassDef):
            methods = [item for item in node.body if isinstance(item, kinds)]
            kept = [item for item in methods if re.fullmatch(pattern, f"{node.name}.{item.name}")]
            if not kept:
                fenced.append((node, node is module[-1]))
            else:
                fenced += [(item, item is node.body[-1]) for item in methods if item not in kept]
    lines = source.splitlines(keepends=True)
    for node, last in sorted(fenced, key=lambda item: item[0].lineno, reverse=True):
        decorators = getattr(node, "decorator_list", [])
        first = min([node.lineno] + [decorator.lineno for decorator in decorators]) - 1
        indent = " " * node.col_offset
        assert node.end_lineno is not None
        if last:
            # mutmut reads a pragma from the lines before a statement; after the last one of a
            # body it would belong to the next outer statement, so fence the rest of the body
            lines.insert(first, f"{indent}# pragma: no mutate block\n")
        else:
            lines.insert(node.end_lineno, f"{indent}# pragma: no mutate end\n")
            lines.insert(first, f"{indent}# pragma: no mutate start\n")
    return "".join(lines)


def _fence_group(group: dict, work: Path) -> None:
    """In the copy at ``work``, fence off the functions the group's ``only_functions`` leaves out.

    Args:
        group: A group of ``mutation_groups.toml``.
        work: The copy of the repository.
    """
    for path, pattern in group.get("only_functions", {}).items():
        if path not in group["source"]:
            raise SystemExit(f"group {group['name']!r}: only_functions names {path}, which is not in its source")
        target = work / path
        try:
            target.write_text(fence_other_functions(target.read_text(), pattern))
        except SystemExit as exc:
            raise SystemExit(f"group {group['name']!r}, {path}: {exc}") from None


def survivor_diffs(work: Path, names: list[str]) -> dict[str, str]:
    """The changed lines of each named mutant, read from mutmut's mutated sources (one
    ``mutmut show`` per survivor would start a Python process each).

    Args:
        work: The folder mutmut ran in.
        names: Mutant names (``package.module.x_function__mutmut_3``).
    """
    sources: dict[str, dict[str, str]] = {}
    diffs = {}
    for name in names:
        module, _, function = name.rpartition(".")
        if module not in sources:
            path = work / "mutants" / (module.replace(".", "/") + ".py")
            text = path.read_text()
            sources[module] = {
                node.name: ast.get_source_segment(text, node) or ""
                for node in ast.walk(ast.parse(text))
                if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
            }
        original_name = function.rpartition("__mutmut_")[0] + "__mutmut_orig"
        original = sources[module].get(original_name, "")
        mutated = sources[module].get(function, "").replace(function, original_name, 1)
        lines = difflib.unified_diff(original.splitlines(), mutated.splitlines(), lineterm="", n=0)
        diffs[name] = "\n".join(line for line in lines if line[:1] in "+-" and line[:3] not in ("+++", "---"))
    return diffs


EQUIVALENT = ROOT / "scripts" / "mutation_equivalent.md"
_ENTRY = re.compile(
    r"^### `(?P<name>[\w.ǁ]+__mutmut_\d+)`\n+```diff\n(?P<diff>.*?)\n```\n+(?P<reason>[^\n]*)", re.MULTILINE | re.DOTALL
)
WORDING = "Wording."
"""How the reason of an entry starts when the mutant is not equivalent but changes only the text
a verdict or an error message shows: listed, but still counted as a survivor in the kill rate."""


def explained_mutants(text: str) -> dict[str, str]:
    """Mutant name -> its recorded diff, from the entries of ``mutation_equivalent.md``.

    Args:
        text: The file's text: per mutant a ``### `name``` heading, a ``diff`` code block
            with its changed lines, then why it is equivalent (or why it is left).
    """
    return {
        match["name"]: match["diff"].strip()
        for match in _ENTRY.finditer(text)
        if not match["reason"].startswith(WORDING)
    }


def wording_mutants(text: str) -> dict[str, str]:
    """Mutant name -> its recorded diff, for the entries whose reason starts with :data:`WORDING`.

    Args:
        text: The text of ``mutation_equivalent.md``.
    """
    return {
        match["name"]: match["diff"].strip() for match in _ENTRY.finditer(text) if match["reason"].startswith(WORDING)
    }


def _environment() -> dict[str, str]:
    """This process's environment without PYTHONPATH: the tests must import the mutated copy."""
    return {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}


def _commit() -> str:
    """The checked-out commit (with ``+dirty`` when the work tree has changes), for the record."""
    head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    dirty = subprocess.run(["git", "status", "--porcelain"], cwd=ROOT, capture_output=True, text=True)
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def _prepare_and_run(group: dict, work: Path, jobs: int, fresh: bool, only: list[str]) -> tuple[int, str]:
    """Copy the repository to ``work``, write mutmut's configuration and run it.

    Args:
        group: A group of ``mutation_groups.toml``.
        work: The folder to run in.
        jobs: mutmut's ``--max-children``.
        fresh: Empty ``work`` first (a kept folder from an earlier run).
        only: Mutant names to run (every mutant when empty).

    Returns:
        mutmut's exit code and the end of its output.
    """
    if fresh:
        shutil.rmtree(work, ignore_errors=True)
        work.mkdir(parents=True)
    _copy_repository(work)
    (work / "mutation_commit.txt").write_text(_commit())
    _fence_group(group, work)
    # The whole package is copied (so the tests import the mutated copy, not an installed
    # one); only the group's files are mutated.
    lines = ["[mutmut]", "source_paths=", "    puma_control", "only_mutate="] + [f"    {p}" for p in group["source"]]
    lines += ["pytest_add_cli_args_test_selection="] + [f"    {path}" for path in group["tests"]]
    lines += ["also_copy=", "    urdf", "    tests", "pytest_add_cli_args=", "    -q", "    -x", "    -p"]
    lines += ["    no:cacheprovider"]
    (work / "setup.cfg").write_text("\n".join(lines) + "\n")
    run = subprocess.run(
        [sys.executable, "-m", "mutmut", "run", "--max-children", str(jobs), *only],
        cwd=work,
        capture_output=True,
        text=True,
        env=_environment(),
    )
    return run.returncode, run.stdout[-2000:] + run.stderr[-2000:]


def mutant_key(path: str, qualified_name: str) -> str:
    """The prefix of mutmut's names for the mutants of one function or method.

    Args:
        path: The source file, relative to the repository (``puma_control/...py``).
        qualified_name: ``function`` or ``Class.method``.
    """
    module = path.removesuffix(".py").replace("/", ".")
    cls, _, name = qualified_name.rpartition(".")
    return f"{module}.xǁ{cls}ǁ{name}" if cls else f"{module}.x_{name}"


def changed_functions(commit: str, path: str) -> list[str]:
    """The qualified names of the functions and methods of ``path`` whose source differs from
    (or is not in) the file at ``commit``.

    Args:
        commit: A commit of this repository.
        path: The source file, relative to the repository.
    """
    old = subprocess.run(["git", "show", f"{commit}:{path}"], cwd=ROOT, capture_output=True, text=True)
    before_text = old.stdout if old.returncode == 0 else ""
    after_text = (ROOT / path).read_text()
    before = {name: ast.get_source_segment(before_text, node) for name, node in top_level_functions(before_text)}
    return [
        name
        for name, node in top_level_functions(after_text)
        if before.get(name) != ast.get_source_segment(after_text, node)
    ]


def earlier_survivors(summary_file: Path, group: dict) -> tuple[list[str], str]:
    """What to run again after an earlier run of the group: its survivors, and every mutant of
    the functions that changed since its commit (their mutants are new).

    Args:
        summary_file: The earlier run's JSON summary (``--out``).
        group: A group of ``mutation_groups.toml``.

    Returns:
        mutmut's mutant names and patterns (``fnmatch``), and the earlier run's commit.

    Raises:
        SystemExit: The summary has no such group.
    """
    earlier = {entry["group"]: entry for entry in json.loads(summary_file.read_text())}
    if group["name"] not in earlier:
        raise SystemExit(f"{summary_file} has no group {group['name']!r}")
    entry = earlier[group["name"]]
    if entry["statuses"].get("not checked"):
        raise SystemExit(f"{summary_file}: the group's earlier run did not check every mutant; run it whole or --only")
    commit = entry["commit"].removesuffix("+dirty")
    changed = [
        mutant_key(path, name) + "__mutmut_*" for path in group["source"] for name in changed_functions(commit, path)
    ]
    return sorted(entry["survivors"]) + changed, commit


def run_group(
    group: dict,
    jobs: int,
    keep: Path | None = None,
    summarize_only: bool = False,
    rerun: Path | None = None,
    patterns: list[str] | None = None,
) -> dict:
    """Run mutmut on one group; return its counts, survivors and wall time.

    Args:
        group: ``name``, ``source`` (files to mutate) and ``tests`` (targeted tests).
        jobs: mutmut's ``--max-children``.
        keep: folder to run in and keep (for ``mutmut show``/``apply`` afterwards); a temporary
            folder, removed at the end, when None.
        summarize_only: Read the results of the run kept under ``keep`` again (after editing
            ``mutation_equivalent.md``) instead of running mutmut.
        rerun: An earlier summary (``--out`` JSON) of the group: run only its survivors and
            the mutants of the functions changed since, and count the mutants it killed as
            killed (a function that did not change has the same mutants).
        patterns: Run only the mutants whose names match one of these ``fnmatch`` patterns
            (for example ``puma_control.analysis.step_metrics.*``); the counts are then of
            those mutants alone, and ``not_run`` says how many others the group has.
    """
    missing = [path for path in group["source"] + group["tests"] if not (ROOT / path).exists()]
    if missing:
        raise SystemExit(f"group {group['name']!r} names files that do not exist: {missing}")
    started = time.monotonic()
    if summarize_only and keep is None:
        raise SystemExit("--summarize-only reads a run kept with --keep")
    with tempfile.TemporaryDirectory(prefix=f"mutation-{group['name']}-") as folder:
        work = Path(folder) if keep is None else keep / group["name"]
        only, earlier_commit = earlier_survivors(rerun, group) if rerun is not None else (list(patterns or []), "")
        if summarize_only:
            exit_code, tail = 0, "(summarized again from the kept run)"
        else:
            exit_code, tail = _prepare_and_run(group, work, jobs, keep is not None, only)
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
        if rerun is not None:  # the mutants not re-run were killed by the earlier run
            statuses = {name: "killed" if status == "not checked" else status for name, status in statuses.items()}
        not_run = 0
        if patterns:  # count the selected mutants only
            selected = {name: status for name, status in statuses.items() if status != "not checked"}
            not_run, statuses = len(statuses) - len(selected), selected
        survivors = sorted(name for name, status in statuses.items() if status in SURVIVED)
        diffs = survivor_diffs(work, survivors)
        recorded = EQUIVALENT.read_text() if EQUIVALENT.exists() else ""
        explained, wording = explained_mutants(recorded), wording_mutants(recorded)
        total = len(statuses)
        if total == 0:
            raise SystemExit(f"group {group['name']!r}: mutmut made no mutants:\n{tail}")
        killed = sum(status in KILLED for status in statuses.values())
        equivalent = [name for name in survivors if explained.get(name) == diffs[name].strip()]
        return {
            "group": group["name"],
            "commit": (work / "mutation_commit.txt").read_text(),
            "survivors_rerun_from": earlier_commit,
            "selected": list(patterns or []),
            "not_run": not_run,
            "wall_time_s": round(time.monotonic() - started, 1),
            "mutants": total,
            "killed": killed,
            "kill_rate_percent": round(100.0 * killed / total, 1) if total else float("nan"),
            # the same without the mutants explained as equivalent
            "kill_rate_of_non_equivalent_percent": (
                round(100.0 * killed / (total - len(equivalent)), 1) if total > len(equivalent) else float("nan")
            ),
            "statuses": {s: sum(v == s for v in statuses.values()) for s in sorted(set(statuses.values()))},
            "survivors": diffs,
            # survivors explained in mutation_equivalent.md with the same diff; a recorded
            # diff that no longer matches (the code moved) is not an explanation
            "explained": sorted(equivalent),
            # survivors that change only the text shown (listed in mutation_equivalent.md as
            # "Wording."): not equivalent, still counted as survivors
            "wording": sorted(name for name in survivors if wording.get(name) == diffs[name].strip()),
            "stale_explanations": sorted(
                name for name in survivors if name in explained and explained[name] != diffs[name].strip()
            ),
            "mutmut_exit_code": exit_code,
            "mutmut_tail": tail,
        }


def main() -> int:
    """Parse the command line and run the chosen groups."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--groups", nargs="*", default=None, help="group names (default: all)")
    parser.add_argument("--jobs", type=int, default=1, help="parallel mutants (mutmut --max-children)")
    parser.add_argument("--out", default="mutation.json", help="JSON summary")
    parser.add_argument("--keep", type=Path, default=None, help="keep each group's mutmut folder under this folder")
    parser.add_argument(
        "--summarize-only", action="store_true", help="summarize the runs kept under --keep again, without running"
    )
    parser.add_argument(
        "--rerun-survivors",
        type=Path,
        default=None,
        help="an earlier --out JSON: run only its survivors and the changed functions' mutants (the rest count as killed)",
    )
    parser.add_argument("--only", nargs="*", default=None, help="fnmatch patterns of the mutant names to run")
    args = parser.parse_args()
    if args.only and args.rerun_survivors:
        parser.error("--only and --rerun-survivors exclude each other")
    groups = tomllib.loads((ROOT / "scripts" / "mutation_groups.toml").read_text())["group"]
    chosen = [g for g in groups if args.groups is None or g["name"] in args.groups]
    summaries = []
    for group in chosen:
        summary = run_group(group, args.jobs, args.keep, args.summarize_only, args.rerun_survivors, args.only)
        summaries.append(summary)
        print(
            f"{summary['group']}: {summary['killed']} of {summary['mutants']} killed "
            f"({summary['kill_rate_percent']} %; {summary['kill_rate_of_non_equivalent_percent']} % of the "
            f"{summary['mutants'] - len(summary['explained'])} not explained as equivalent); {summary['statuses']}; "
            f"{summary['wall_time_s']} s on {summary['commit']}",
            flush=True,
        )
        for name, diff in summary["survivors"].items():
            if name not in summary["explained"] and name not in summary["wording"]:
                stale = (
                    " (its entry in mutation_equivalent.md is stale)" if name in summary["stale_explanations"] else ""
                )
                print(f"  survived{stale}: {name}\n    " + diff.replace("\n", "\n    "))
    Path(args.out).write_text(json.dumps(summaries, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
